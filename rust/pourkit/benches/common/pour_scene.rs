//! The pour benches' scene (`pour.rs`, `pour_profile.rs`): N tilted cups 0.3 m apart, each
//! refilled by its own tap, the outflow alone switched on. Only the public API, so that the
//! benches run on older cores too.

use std::sync::Arc;

use pourkit::container::{Cavity, ContainerParams};
use pourkit::glam::{Quat, Vec3};
use pourkit::{
    BreakUpParams, FallingModel, LiquidParams, Pose, SplashParams, StepStats, TapParams, World,
    WorldParams,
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
pub fn pouring(n: usize, turning: bool) -> (World, Vec<pourkit::ContainerId>) {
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
                // Over the middle of the opening (0.1 m up the cup's axis, tilted 60°), so
                // that the cup catches the stream.
                position: Vec3::new(x + 0.1 * 60f32.to_radians().sin(), 0.5, 0.0),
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
pub fn advance(world: &mut World, cups: &[pourkit::ContainerId], turning: bool) -> StepStats {
    let t = world.time() + FRAME;
    for (i, &c) in cups.iter().enumerate() {
        let at = Vec3::new(i as f32 * 0.3, 0.2, 0.0);
        let q = Quat::from_rotation_z(-tilt(turning, t));
        world.set_container_pose(c, at, q).expect("pose");
    }
    world.step(FRAME).expect("step")
}
