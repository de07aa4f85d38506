//! What pouring costs: N cups tilted 60° (and N turning, tilted from 50° to 70° and back at
//! 0.5 Hz), each refilled by its own tap at 30 mL/s over the middle of its opening, key
//! particles, slosh, swirl, splashes and break-up off so that the outflow is what differs; the
//! cost of one `World::step(1/60)` for N = 1, 10, 100 after 3 s of pouring. The still cups pour
//! all the time (about 0.34 mL a step each); the turning ones pour while they tilt forward and
//! fill while they tilt back, and the step measured, at 3 s, is the one in which they tilt back
//! past their lip and stop pouring (the dearest step of the exact outflow: the rate stops within
//! it). `pour_swing` measures the turning cups' mean step over a whole swing from there. Before
//! each case it prints what the cups pour and keep in flight over the next second. Throughput
//! is N container-steps, so criterion reports the cost per container and step too. The same
//! file runs on an older core (it uses only the public API of then and now), so the outflow
//! step's cost is measured as a difference.
//!
//! `cargo bench -p pourkit --bench pour`

use criterion::{BatchSize, BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use pourkit::StepStats;

#[path = "common/pour_scene.rs"]
mod pour_scene;
use pour_scene::{advance, pouring};

fn bench_pour(c: &mut Criterion) {
    let mut group = c.benchmark_group("pour");
    for turning in [false, true] {
        for n in [1, 10, 100] {
            let (world, cups) = pouring(n, turning);
            group.throughput(Throughput::Elements(n as u64));
            let name = if turning { "turning" } else { "still" };
            let (mut w, mut stats) = (world.clone(), Vec::new());
            for _ in 0..60 {
                stats.push(advance(&mut w, &cups, turning));
            }
            let mean = |f: &dyn Fn(&StepStats) -> f64| {
                stats.iter().map(f).sum::<f64>() / (stats.len() * n) as f64
            };
            println!(
                "pour {name} N={n}: per cup over the next second, {:.1} key particles in flight, \
                 {:.2} segments, {:.3} mL poured a step",
                mean(&|s| s.key_particles as f64),
                mean(&|s| s.segments as f64),
                mean(&|s| s.poured * 1e6),
            );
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

/// Steps in one swing of the turning cups (2 s at 60 Hz).
const SWING: usize = 120;

/// The turning cups over a whole swing from 3 s (filling as they tilt back, reaching the lip,
/// pouring as they tilt forward): a step's mean cost, where `pour` measures the one step at 3 s.
/// Throughput is N × the steps, so criterion reports the cost per container and step.
fn bench_swing(c: &mut Criterion) {
    let mut group = c.benchmark_group("pour_swing");
    group.sample_size(10);
    for n in [10, 100] {
        let (world, cups) = pouring(n, true);
        group.throughput(Throughput::Elements((n * SWING) as u64));
        group.bench_with_input(BenchmarkId::new("turning", n), &n, |b, _| {
            b.iter_batched_ref(
                || world.clone(),
                |w| {
                    for _ in 0..SWING {
                        advance(w, &cups, true);
                    }
                },
                BatchSize::LargeInput,
            );
        });
    }
    group.finish();
}

criterion_group!(benches, bench_pour, bench_swing);
criterion_main!(benches);
