//! Cost of one `World::step` for one tap falling 1 m, in both models: the seed's comparison
//! (its old model at 3170 particles in flight against its new one at about 9 key particles).
//!
//! `cargo bench -p pourkit --bench step`

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use pourkit::glam::Vec3;
use pourkit::{Delivery, FallingModel, TapParams, World, WorldParams};
use std::hint::black_box;

const FRAME: f64 = 1.0 / 60.0;

/// One tap 1 m above the ground, 30 mL/s at 0.5 m/s, run to a steady stream.
fn steady_world(params: WorldParams) -> World {
    let mut world = World::new(params).expect("valid params");
    world
        .add_tap(TapParams {
            position: Vec3::new(0.0, 1.0, 0.0),
            speed: 0.5,
            flow_rate: 30e-6,
            ..TapParams::default()
        })
        .expect("valid tap");
    for _ in 0..120 {
        world.step(FRAME).expect("valid step");
    }
    world
}

fn one_tap(c: &mut Criterion) {
    let mut group = c.benchmark_group("step_one_tap_1m");
    let cases = [
        (
            "key_particles_D2cm",
            WorldParams {
                join_distance: 0.02,
                ..WorldParams::default()
            },
        ),
        (
            "key_particles_D2cm_lumped",
            WorldParams {
                join_distance: 0.02,
                delivery: Delivery::Lumped,
                ..WorldParams::default()
            },
        ),
        (
            "key_particles_D3cm",
            WorldParams {
                join_distance: 0.03,
                ..WorldParams::default()
            },
        ),
        (
            "dense_261_per_mL",
            WorldParams {
                model: FallingModel::DenseParticles,
                particles_per_ml: 261.0,
                ..WorldParams::default()
            },
        ),
    ];
    for (name, params) in cases {
        let mut world = steady_world(params);
        let in_flight = world.key_particle_count() + world.dense_particle_count();
        group.bench_function(
            BenchmarkId::new(name, format!("{in_flight}_in_flight")),
            |b| {
                b.iter(|| world.step(black_box(FRAME)).expect("valid step"));
            },
        );
    }
    group.finish();
}

criterion_group!(benches, one_tap);
criterion_main!(benches);
