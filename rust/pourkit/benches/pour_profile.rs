//! What a step of the pour bench's scene (`pour.rs`: 10 cups, each under its own tap, still at
//! 60° or swinging between 50° and 70°) costs, without criterion, for a profiler: prints the
//! best of five runs of 60 steps from 3 s, per cup and step, and the key particles in flight.
//! Counted in instructions, the figure does not depend on the machine's load:
//!
//! ```text
//! cargo bench -p pourkit --bench pour_profile --no-run    # prints the binary's path
//! valgrind --tool=callgrind --toggle-collect='*measured*' BINARY [turning]
//! ```
//!
//! `cargo bench -p pourkit --bench pour_profile -- [turning]` runs it in time.

#[path = "common/pour_scene.rs"]
mod pour_scene;
use pour_scene::{advance, pouring};

/// Cups in the scene.
const CUPS: usize = 10;
/// Steps in a run.
const STEPS: usize = 60;
/// Runs, from the same state.
const RUNS: usize = 5;

/// The measured steps (the name callgrind's `--toggle-collect` picks): returns the key
/// particles in flight, summed over the steps.
#[inline(never)]
fn measured(world: &mut pourkit::World, cups: &[pourkit::ContainerId], turning: bool) -> usize {
    (0..STEPS)
        .map(|_| advance(world, cups, turning).key_particles)
        .sum()
}

fn main() {
    let turning = std::env::args().any(|a| a == "turning");
    let (world, cups) = pouring(CUPS, turning);
    let (mut best, mut in_flight) = (f64::INFINITY, 0);
    for _ in 0..RUNS {
        let mut w = world.clone();
        let t = std::time::Instant::now();
        in_flight = measured(&mut w, &cups, turning);
        best = best.min(t.elapsed().as_secs_f64());
    }
    let per = (CUPS * STEPS) as f64;
    println!(
        "pour_profile {}: {:.1} µs per cup and step (best of {RUNS}), {:.1} key particles in flight per cup",
        if turning { "turning" } else { "still" },
        best / per * 1e6,
        in_flight as f64 / per
    );
}
