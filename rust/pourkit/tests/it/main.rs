//! Integration tests of the core, as one binary. References come from outside the code under
//! test: closed-form ballistics, the generation rule worked out by hand, conservation.

mod color;
mod containers;
mod determinism;
mod generation;
mod hard_cases;
mod ledger;
mod liquid_motion;
mod pouring;
mod properties;
mod regressions;
mod splash;
mod trajectory;
mod validation;

use pourkit::glam::Vec3;
use pourkit::{FallingModel, TapParams, World, WorldParams};
use rand::{Rng, SeedableRng};

/// Gravity along y, m/s².
pub const G: f64 = -9.81;

/// A world with the ground far away, so only gravity acts.
pub fn free_fall_world(model: FallingModel) -> World {
    World::new(WorldParams {
        model,
        ground_height: -1000.0,
        ..WorldParams::default()
    })
    .expect("valid params")
}

/// `n` seeded random frame times between `lo` and `hi` seconds.
pub fn random_frames(seed: u64, n: usize, lo: f64, hi: f64) -> Vec<f64> {
    let mut rng = rand_pcg::Pcg64Mcg::seed_from_u64(seed);
    (0..n).map(|_| rng.random_range(lo..hi)).collect()
}

/// A tap pointing `direction` at `position`.
pub fn tap(position: Vec3, direction: Vec3, speed: f32, flow_rate: f64) -> TapParams {
    TapParams {
        position,
        direction,
        speed,
        flow_rate,
        ..TapParams::default()
    }
}

/// Adds an upright container of `cavity` at `position` holding `volume` m³.
pub fn add(
    world: &mut World,
    cavity: std::sync::Arc<pourkit::Cavity>,
    position: Vec3,
    volume: f64,
) -> pourkit::ContainerId {
    world
        .add_container(pourkit::ContainerParams {
            pose: pourkit::Pose::try_new(position, pourkit::glam::Quat::IDENTITY).expect("pose"),
            volume,
            ..pourkit::ContainerParams::new(cavity)
        })
        .expect("container")
}

/// Plausibility, as an invariant beside the ledger: no falling liquid is faster than free fall
/// from the highest point any liquid or source has been at, plus the fastest speed any tap or
/// container point has had, plus a margin; and none is further from the scene than that speed
/// carries it before it falls to the ground. The history is kept per test thread (each test
/// runs on its own), over every world the thread has seen: a looser bound than one world's, but
/// one the code under test did not compute.
pub mod plausible {
    use std::cell::RefCell;

    use pourkit::World;
    use pourkit::glam::Vec3;

    /// What has been seen so far on this thread.
    #[derive(Debug, Clone, Copy)]
    struct Seen {
        top: f32,
        fastest: f32,
        low: Vec3,
        high: Vec3,
    }

    thread_local! {
        static SEEN: RefCell<Option<Seen>> = const { RefCell::new(None) };
    }

    /// Margin on the speed bound: m/s added, and the fraction added (the spread term's kicks,
    /// f32 rounding of the Verlet velocity).
    const MARGIN: f32 = 0.5;
    const SLACK: f32 = 1.1;

    /// Updates the history with `world`'s sources, then checks every falling particle.
    pub fn check(world: &World) {
        let g = world.params().gravity.length().max(1e-6);
        let ground = world.params().ground_height;
        let mut seen = SEEN.with(|s| *s.borrow()).unwrap_or(Seen {
            top: f32::NEG_INFINITY,
            fastest: 0.0,
            low: Vec3::INFINITY,
            high: Vec3::NEG_INFINITY,
        });
        for (_, tap) in world.taps() {
            let p = tap.params();
            seen.top = seen.top.max(p.position.y);
            seen.fastest = seen.fastest.max(p.speed);
            seen.low = seen.low.min(p.position);
            seen.high = seen.high.max(p.position);
        }
        for (_, c) in world.containers() {
            let vertices = c.cavity().solid().vertices();
            let reach = vertices.iter().map(|v| v.length()).fold(0.0_f32, f32::max);
            let speed = c.linear_velocity().length() + c.angular_velocity().length() * reach;
            seen.fastest = seen.fastest.max(speed);
            // Held liquid stands as high as its surface (a heap over a full cavity included).
            if c.volume() > 0.0 {
                seen.top = seen.top.max(c.level_height() as f32);
            }
            for pose in [c.pose(), c.previous_pose()] {
                for &v in vertices {
                    let p = pose.point_in_world(v);
                    seen.top = seen.top.max(p.y);
                    seen.low = seen.low.min(p);
                    seen.high = seen.high.max(p);
                }
            }
        }
        SEEN.with(|s| *s.borrow_mut() = Some(seen));
        if !seen.top.is_finite() {
            return; // Nothing has poured yet.
        }
        let most = (2.0 * g * (seen.top - ground).max(0.0)).sqrt() + 3.0 * seen.fastest;
        let flight = most / g + (2.0 * (seen.top - ground).max(0.0) / g).sqrt();
        let reach = most * flight + 1.0;
        let ceiling = seen.top + 4.5 * seen.fastest * seen.fastest / g + 0.1;
        let where_ok = |p: Vec3, what: &str| {
            let outside = (seen.low - p).max(p - seen.high).max(Vec3::ZERO);
            let far = Vec3::new(outside.x, 0.0, outside.z).length();
            assert!(
                far <= reach && p.y <= ceiling,
                "t = {}: {what} at {p} is {far} m out of the scene (at most {reach}), ceiling {ceiling}",
                world.time()
            );
        };
        let keys = world.segments().iter().flat_map(|s| s.particles());
        for p in keys.chain(world.droplets()) {
            let velocity = world.key_particle_velocity(p);
            let v = velocity.length();
            let fall = (2.0 * g * (seen.top - p.position().y).max(0.0)).sqrt();
            // A wall that stops a particle gives it the wall's normal speed and leaves its
            // tangential one, which other walls or the lip may have given it: walls moving
            // every way at once (the random scenes teleport containers in 10 µs steps) can
            // stack up to three normal speeds on the one it left with.
            let bound = (fall + 3.0 * seen.fastest) * SLACK + MARGIN;
            assert!(
                v <= bound,
                "t = {}: liquid at {} moves at {velocity} ({v} m/s); free fall from {} m and sources at {} m/s allow {bound}",
                world.time(),
                p.position(),
                seen.top,
                seen.fastest
            );
            where_ok(p.position(), "key particle");
        }
        for p in world.dense_particle_positions() {
            where_ok(p, "dense particle");
        }
    }
}
