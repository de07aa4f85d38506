//! Bad input is refused with an error that names the argument, and changes nothing.

use super::*;
use pourkit::{PourError, TapId};

fn busy_world() -> (World, TapId) {
    let mut world = World::new(WorldParams::default()).expect("world");
    let id = world.add_tap(TapParams::default()).expect("tap");
    for _ in 0..10 {
        world.step(1.0 / 60.0).expect("step");
    }
    (world, id)
}

fn argument(e: &PourError) -> &'static str {
    match e {
        PourError::NotFinite { argument, .. }
        | PourError::NotPositive { argument, .. }
        | PourError::Negative { argument, .. }
        | PourError::OutOfRange { argument, .. }
        | PourError::ZeroVector { argument, .. } => argument,
        _ => "",
    }
}

#[test]
fn bad_steps_are_refused_and_change_nothing() {
    let (mut world, _) = busy_world();
    let before = world.clone();
    for dt in [0.0, -0.01, f64::NAN, f64::INFINITY, 1e-60, 1e300] {
        let e = world.step(dt).expect_err("bad dt");
        assert_eq!(argument(&e), "dt", "{e}");
        assert!(world == before, "dt = {dt} changed the world");
    }
}

#[test]
fn bad_taps_are_refused_and_change_nothing() {
    let (mut world, _) = busy_world();
    let before = world.clone();
    let cases: Vec<(TapParams, &str)> = vec![
        (
            TapParams {
                position: Vec3::new(f32::NAN, 0.0, 0.0),
                ..Default::default()
            },
            "position",
        ),
        (
            TapParams {
                direction: Vec3::ZERO,
                ..Default::default()
            },
            "direction",
        ),
        (
            TapParams {
                direction: Vec3::new(0.0, f32::INFINITY, 0.0),
                ..Default::default()
            },
            "direction",
        ),
        (
            TapParams {
                speed: -1.0,
                ..Default::default()
            },
            "speed",
        ),
        (
            TapParams {
                flow_rate: -1e-6,
                ..Default::default()
            },
            "flow_rate",
        ),
        (
            TapParams {
                flow_rate: f64::NAN,
                ..Default::default()
            },
            "flow_rate",
        ),
        (
            TapParams {
                color: pourkit::glam::Vec4::new(2.0, 0.0, 0.0, 1.0),
                ..Default::default()
            },
            "color",
        ),
    ];
    for (params, name) in cases {
        let e = world.add_tap(params).expect_err("bad tap");
        assert_eq!(argument(&e), name, "{e}");
        assert!(world == before);
    }
    assert!(
        world
            .add_tap(TapParams {
                direction: Vec3::new(0.0, 1e-30, 0.0),
                ..Default::default()
            })
            .is_ok()
    );
}

#[test]
fn bad_world_params_are_refused() {
    let cases: Vec<(WorldParams, &str)> = vec![
        (
            WorldParams {
                join_distance: 0.0,
                ..Default::default()
            },
            "join_distance",
        ),
        (
            WorldParams {
                join_distance: -1.0,
                ..Default::default()
            },
            "join_distance",
        ),
        (
            WorldParams {
                particles_per_ml: 0.0,
                ..Default::default()
            },
            "particles_per_ml",
        ),
        (
            WorldParams {
                spread: -0.1,
                ..Default::default()
            },
            "spread",
        ),
        (
            WorldParams {
                gravity: Vec3::new(0.0, f32::NAN, 0.0),
                ..Default::default()
            },
            "gravity",
        ),
    ];
    for (params, name) in cases {
        let e = World::new(params).expect_err("bad params");
        assert_eq!(argument(&e), name, "{e}");
    }
}

#[test]
fn unknown_and_removed_taps_are_refused() {
    let (mut world, id) = busy_world();
    world.remove_tap(id).expect("remove");
    let before = world.clone();
    assert_eq!(world.set_tap_open(id, true), Err(PourError::UnknownTap(id)));
    assert_eq!(
        world.set_tap_flow_rate(id, 1e-6),
        Err(PourError::UnknownTap(id))
    );
    assert!(world.remove_tap(id).is_err());
    assert!(world.tap(TapId::from_bits(12345)).is_err());
    // A new tap reuses the slot with a new generation: the stale id still names nothing.
    let fresh = world.add_tap(TapParams::default()).expect("tap");
    assert_ne!(fresh, id);
    assert!(world.tap(id).is_err());
    world.remove_tap(fresh).expect("remove");
    assert!(world.segments() == before.segments());
}
