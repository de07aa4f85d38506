//! Many independent streams and containers in one world: N taps on a grid 0.2 m apart, each
//! pouring 30 mL/s from 0.35 m into its own cup standing on the ground under it, run to a
//! steady state (2 s at 60 Hz); the cost of one `World::step(1/60)` for N = 1, 10, 100, 1000,
//! 10000 (key particles, with the defaults and with every feature of living liquid off: no
//! slosh, swirl, colour spread, splashes or break-up) and N = 1, 10, 100 (dense particles, 20 per
//! mL). Throughput is N, so
//! criterion also reports the cost per stream. Before benchmarking, each world's heap use is
//! printed, counted by a global allocator that tracks live bytes.
//!
//! `cargo bench -p pourkit --bench scale`

use std::alloc::System;
use std::sync::Arc;

use criterion::{BatchSize, BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use pourkit::container::{Cavity, ContainerParams};
use pourkit::glam::{Quat, Vec3};
use pourkit::{FallingModel, Pose, TapParams, World, WorldParams};
use stats_alloc::{INSTRUMENTED_SYSTEM, StatsAlloc};

const FRAME: f64 = 1.0 / 60.0;

/// The system allocator, counting what it hands out and takes back. (A wrapper written here
/// would need `unsafe impl GlobalAlloc`, and the crate's lints forbid `unsafe` in every
/// target, benches included.)
#[global_allocator]
static ALLOCATOR: &StatsAlloc<System> = &INSTRUMENTED_SYSTEM;

/// Bytes currently allocated on the heap by the whole process.
fn live_bytes() -> isize {
    let s = ALLOCATOR.stats();
    // stats_alloc books a realloc's growth or shrinkage in these two as well.
    s.bytes_allocated as isize - s.bytes_deallocated as isize
}

/// `n` taps on a square grid 0.2 m apart, each 0.35 m up pouring 30 mL/s into its own cup
/// (radius 4 cm, 10 cm tall) on the ground below it, run for 2 s.
fn steady_world((model, lively): (FallingModel, bool), n: usize) -> World {
    let mut params = WorldParams {
        model,
        particles_per_ml: 20.0,
        ..WorldParams::default()
    };
    if !lively {
        let liquid = &mut params.liquid;
        (liquid.slosh, liquid.swirl, liquid.color_spread) = (false, false, false);
        (params.splash.enabled, params.break_up.enabled) = (false, false);
    }
    let mut world = World::new(params).expect("valid params");
    let cup = Arc::new(Cavity::cup(0.04, 0.1, 64).expect("cup"));
    let side = (1..).find(|s| s * s >= n).expect("a grid side");
    for i in 0..n {
        let (x, z) = ((i % side) as f32 * 0.2, (i / side) as f32 * 0.2);
        world
            .add_tap(TapParams {
                position: Vec3::new(x, 0.35, z),
                flow_rate: 30e-6,
                ..TapParams::default()
            })
            .expect("valid tap");
        world
            .add_container(ContainerParams {
                pose: Pose::try_new(Vec3::new(x, 0.0, z), Quat::IDENTITY).expect("pose"),
                ..ContainerParams::new(Arc::clone(&cup))
            })
            .expect("cup");
    }
    for _ in 0..120 {
        world.step(FRAME).expect("valid step");
    }
    world
}

fn scale(c: &mut Criterion) {
    let mut group = c.benchmark_group("step_n_taps_into_n_cups");
    let cases = [
        (
            "key_particles",
            (FallingModel::KeyParticles, true),
            &[1, 10, 100, 1000, 10000][..],
        ),
        (
            "key_particles_all_off",
            (FallingModel::KeyParticles, false),
            &[1, 10, 100, 1000, 10000][..],
        ),
        (
            "dense_20_per_mL",
            (FallingModel::DenseParticles, true),
            &[1, 10, 100][..],
        ),
    ];
    for (name, model, sizes) in cases {
        for &n in sizes {
            let before = live_bytes();
            let world = steady_world(model, n);
            let bytes = live_bytes() - before;
            let stats = world.clone().step(FRAME).expect("valid step");
            let caught: f64 = world.containers().map(|(_, c)| c.volume()).sum();
            assert!(stats.caught > 0.0, "the cups are catching after 2 s");
            assert!(stats.spilled == 0.0, "nothing misses its cup");
            println!(
                "scale {name} N={n}: {bytes} heap bytes ({} per stream), {} key + {} dense \
                 particles in flight, {:.1} mL caught",
                bytes / n as isize,
                stats.key_particles,
                stats.dense_particles,
                caught * 1e6,
            );
            group.throughput(Throughput::Elements(n as u64));
            // Ten thousand streams take about a tenth of a second a step, and each clone holds
            // the whole world: fewer samples, and fewer clones made at a time.
            let big = n >= 10_000;
            group.sample_size(if big { 10 } else { 100 });
            let batch = if big { 4 } else { 64 };
            group.bench_with_input(BenchmarkId::new(name, n), &world, |b, world| {
                // A fresh clone each step, so the cups never fill past steady state; it is
                // made and dropped outside the timing, a bounded batch at a time.
                b.iter_batched_ref(
                    || world.clone(),
                    |w| w.step(FRAME).expect("valid step"),
                    BatchSize::NumIterations(batch),
                );
            });
        }
    }
    group.finish();
}

criterion_group!(benches, scale);
criterion_main!(benches);
