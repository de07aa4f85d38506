//! What pouring costs: N cups tilted 60° (and N turning, tilted from 50° to 70° and back at
//! 0.5 Hz), each refilled by its own tap at 30 mL/s so that it pours all the time, key
//! particles, slosh, swirl, splashes and break-up off so that the outflow is what differs; the cost of one
//! `World::step(1/60)` for N = 1, 10, 100 after 3 s of pouring. Throughput is N, so criterion
//! reports the cost per pouring container too. The same file runs on an older core (it uses
//! only the public API of then and now), so the outflow step's cost is measured as a
//! difference.
//!
//! `cargo bench -p pourkit --bench pour`

use std::sync::Arc;

use criterion::{BatchSize, BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use pourkit::container::{Cavity, ContainerParams};
use pourkit::glam::{Quat, Vec3};
use pourkit::{
    BreakUpParams, FallingModel, LiquidParams, Pose, SplashParams, TapParams, World, WorldParams,
};

const FRAME: f64 = 1.0 / 60.0;

/// The tilt of cup `i` at time `t`, rad: fixed at 60°, or swinging between 50° and 70°.
fn tilt(turning: bool, t: f64) -> f32 {
    let degrees = if turning {
        60.0 + 10.0 * (std::f64::consts::TAU * 0.5 * t).sin()
    } else {
        60.0
    };
    (degrees as f32).to_radians()
}

/// `n` tilted cups 0.3 m apart, each under its own tap, poured for 3 s.
fn pouring(n: usize, turning: bool) -> (World, Vec<pourkit::ContainerId>) {
    let params = WorldParams {
        model: FallingModel::KeyParticles,
        liquid: LiquidParams {
            slosh: false,
            swirl: false,
            ..LiquidParams::default()
        },
        splash: SplashParams {
            enabled: false,
            ..SplashParams::default()
        },
        break_up: BreakUpParams {
            enabled: false,
            ..BreakUpParams::default()
        },
        ..WorldParams::default()
    };
    let mut world = World::new(params).expect("valid params");
    let cup = Arc::new(Cavity::cup(0.04, 0.1, 64).expect("cup"));
    let mut cups = Vec::new();
    for i in 0..n {
        let x = i as f32 * 0.3;
        world
            .add_tap(TapParams {
                position: Vec3::new(x, 0.5, 0.0),
                flow_rate: 30e-6,
                ..TapParams::default()
            })
            .expect("valid tap");
        let pose = Pose::try_new(
            Vec3::new(x, 0.2, 0.0),
            Quat::from_rotation_z(-tilt(turning, 0.0)),
        )
        .expect("pose");
        cups.push(
            world
                .add_container(ContainerParams {
                    pose,
                    volume: 150e-6,
                    ..ContainerParams::new(Arc::clone(&cup))
                })
                .expect("cup"),
        );
    }
    for _ in 0..180 {
        advance(&mut world, &cups, turning);
    }
    (world, cups)
}

/// One frame: the cups turned to their tilt at the frame's end, then the step.
fn advance(world: &mut World, cups: &[pourkit::ContainerId], turning: bool) {
    let t = world.time() + FRAME;
    for (i, &c) in cups.iter().enumerate() {
        let at = Vec3::new(i as f32 * 0.3, 0.2, 0.0);
        let q = Quat::from_rotation_z(-tilt(turning, t));
        world.set_container_pose(c, at, q).expect("pose");
    }
    world.step(FRAME).expect("step");
}

fn bench_pour(c: &mut Criterion) {
    let mut group = c.benchmark_group("pour");
    for turning in [false, true] {
        for n in [1, 10, 100] {
            let (world, cups) = pouring(n, turning);
            group.throughput(Throughput::Elements(n as u64));
            let name = if turning { "turning" } else { "still" };
            group.bench_with_input(BenchmarkId::new(name, n), &n, |b, _| {
                b.iter_batched_ref(
                    || world.clone(),
                    |w| advance(w, &cups, turning),
                    BatchSize::SmallInput,
                );
            });
        }
    }
    group.finish();
}

criterion_group!(benches, bench_pour);
criterion_main!(benches);
