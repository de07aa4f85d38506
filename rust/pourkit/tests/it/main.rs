//! Integration tests of the core, as one binary. References come from outside the code under
//! test: closed-form ballistics, the generation rule worked out by hand, conservation.

mod color;
mod containers;
mod determinism;
mod envelope_shape;
mod events;
mod far;
mod generation;
mod hard_cases;
mod ledger;
mod limits;
mod liquid_motion;
mod plausible;
mod pouring;
mod properties;
mod reactions;
mod readings;
mod regressions;
mod save;
mod splash;
mod trajectory;
mod validation;

use pourkit::glam::Vec3;
use pourkit::{FallingModel, StepStats, TapParams, World, WorldParams};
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
mod continuous;
