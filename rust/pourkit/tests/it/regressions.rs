//! Regression tests for what the properties (`properties.rs`) and the fuzz target
//! (`fuzz/fuzz_targets/step.rs`) found, each named after what broke.

use std::f32::consts::PI;
use std::sync::Arc;

use super::hard_cases::sane;
use super::*;
use pourkit::Cavity;
use pourkit::glam::Quat;

fn shapes() -> Vec<Cavity> {
    vec![
        Cavity::cup(0.04, 0.1, 32).expect("cup"),
        Cavity::beaker(0.0579, 0.0628, 0.0014, 19).expect("beaker"),
        Cavity::beaker(0.0582, 0.1473, 0.0722, 19).expect("beaker"),
        Cavity::cone(0.0, 0.05, 0.1, 16).expect("cone"),
        Cavity::cone(0.06, 0.02, 0.1, 24).expect("flask"),
        Cavity::cuboid(Vec3::new(0.2, 0.1, 0.3)).expect("box"),
    ]
}

#[test]
fn an_emptied_container_held_a_negative_volume() {
    // Upside down, capacity is 0 and a long step lets the weir pour all that is left. After
    // a few partial pours the compensated sum of the held volume has a non-zero compensation
    // term, and taking all of it away ended a rounding below zero (-7.6e-20 m³ in a beaker).
    for model in [FallingModel::KeyParticles, FallingModel::DenseParticles] {
        for cavity in shapes() {
            for partial in 1..40 {
                let mut world = World::new(WorldParams {
                    model,
                    particles_per_ml: 1.0,
                    ..WorldParams::default()
                })
                .expect("world");
                let at = Vec3::new(0.0, 0.4, 0.0);
                let id = add(&mut world, Arc::new(cavity.clone()), at, cavity.volume());
                world
                    .set_container_pose(id, at, Quat::from_rotation_z(0.3 + 0.05 * partial as f32))
                    .expect("pose");
                for _ in 0..partial {
                    world.step(1.0 / 60.0).expect("step");
                    sane(&world);
                }
                world
                    .set_container_pose(id, at, Quat::from_rotation_x(PI))
                    .expect("pose");
                for _ in 0..3 {
                    world.step(0.5).expect("step");
                    sane(&world); // the held volume is not negative
                }
            }
        }
    }
}

#[test]
fn a_step_shorter_than_the_smallest_normal_f32_was_accepted() {
    // The error named [f32::MIN_POSITIVE, f32::MAX] s, but a dt that rounds to a subnormal f32
    // passed the check (`h > 0`) and stepped the world. The smallest step is now 1 µs
    // (`limits::DT`), and every dt below it is refused.
    for model in [FallingModel::KeyParticles, FallingModel::DenseParticles] {
        let mut world = free_fall_world(model);
        world.add_tap(TapParams::default()).expect("tap");
        world.step(1.0 / 60.0).expect("step");
        let before = world.clone();
        let min = pourkit::limits::DT.min;
        let normal = f64::from(f32::MIN_POSITIVE);
        for dt in [
            normal * 0.5,
            5.877471754111438e-39,
            1e-40,
            1e-45,
            1e-39,
            1e-17,
            9.99e-7,
        ] {
            let e = world.step(dt).expect_err("a subnormal f32 step");
            assert!(
                matches!(e, pourkit::PourError::OutOfRange { argument: "dt", .. }),
                "{e}"
            );
            assert!(world == before, "dt = {dt:e} changed the world");
        }
        world.step(min).expect("the smallest step");
        sane(&world);
    }
}

#[test]
fn a_cone_with_a_tiny_bottom_radius_was_refused_as_a_bad_mesh() {
    // Found from Python (hypothesis): a bottom radius of 1.4e-45 m, valid by the docs (not
    // negative), made side triangles of no area and the mesh check refused the cone.
    let point = Cavity::cone(0.0, 0.0625, 0.125, 8).expect("a cone with a point");
    for bottom in [1.4e-45_f32, 1e-38, 1e-20, 1e-12, 1e-10] {
        for segments in [3, 8, 64, 1024] {
            let cone = Cavity::cone(bottom, 0.0625, 0.125, segments)
                .unwrap_or_else(|e| panic!("bottom {bottom:e}, {segments} segments: {e}"));
            if segments == 8 {
                assert_eq!(cone.volume(), point.volume(), "{bottom:e}");
            }
        }
    }
    // Above the threshold the bottom ring stays.
    let flat = Cavity::cone(1e-3, 0.0625, 0.125, 8).expect("a truncated cone");
    assert!(flat.volume() > point.volume());
}

#[test]
fn liquid_fell_on_under_the_ground() {
    // The fuzzer's `fuzz/regressions/liquid_falls_on_under_the_ground`, decoded: one tilted
    // five-sided cup half full, then one step of 31 s. It pours all it holds in that step,
    // each piece placed where its parabola has carried it by the step's end, down to 4785 m
    // under the ground: the step resolved falling liquid against containers and the ground
    // before the pour, so no piece's path from the lip was tested (the next step spilled them
    // all, from where they were). Key particles placed in a step are now resolved in the
    // step's second pass, as dense particles are.
    let n = |k: i16, scale: f64| (f64::from(k) / 32768.0 * scale) as f32;
    let mut world = World::new(WorldParams {
        model: FallingModel::KeyParticles,
        join_distance: n(10947, 0.1),
        particles_per_ml: f64::from(n(2303, 50.0)),
        spread: n(9689, 1.0),
        seed: 18223299962494960394,
        ..WorldParams::default()
    })
    .expect("world");
    let cavity = Arc::new(Cavity::cup(n(10875, 0.2), n(24063, 0.3), 5).expect("cup"));
    let rotation = Quat::from_array([-31355, -31355, -31356, -22139].map(|k| n(k, 1.0)));
    let position = Vec3::new(n(-9767, 1.0), n(6533, 1.0), n(-31355, 1.0));
    let volume = f64::from(16191_i16) / 32768.0 * cavity.volume();
    world
        .add_container(pourkit::ContainerParams {
            pose: pourkit::Pose { position, rotation },
            volume,
            track: pourkit::TrackParams {
                max_extrapolation: 0.00023076581375391402,
                ..pourkit::TrackParams::default()
            },
            ..pourkit::ContainerParams::new(cavity)
        })
        .expect("cup");
    // The fuzzer's one step of 31 s is now past the longest step: 31 of 1 s.
    for _ in 0..31 {
        world.step(1.0).expect("step");
    }
    // Liquid under the ground at the end of a step has been spilled.
    let under = world.segments().iter().flat_map(|s| s.particles());
    for p in under.chain(world.droplets()) {
        assert!(
            p.position().y >= world.params().ground_height,
            "key particle at {} under the ground, unspilled",
            p.position()
        );
    }
    assert!(
        (world.ledger().spilled / volume - 1.0).abs() < 1e-12,
        "{:?}",
        world.ledger()
    );
    sane(&world);
}

#[test]
fn liquid_from_a_wide_tap_mouth_was_above_the_scene() {
    // The fuzzer, with the place check: a tap pouring 6.9 L/s at 0.5 mm/s has a mouth 2 m
    // across (continuity), and the dense model places its particles across it, up to 14 cm
    // above the tap within 0.5 ms. The bound took the tap's position as the highest point
    // liquid left from; the mouth's disc is.
    let mut world = World::new(WorldParams {
        model: FallingModel::DenseParticles,
        particles_per_ml: f64::from(10940_i16) / 32768.0 * 50.0,
        spread: (f64::from(191_i16) / 32768.0) as f32,
        seed: 18377220083660111776,
        ..WorldParams::default()
    })
    .expect("world");
    let at = Vec3::splat(0.000_476_792_28);
    world
        .add_tap(TapParams {
            position: at,
            direction: at,
            speed: 0.000_476_792_28,
            flow_rate: 0.006896254595588235,
            ..TapParams::default()
        })
        .expect("tap");
    world.step(0.0004767922794117647).expect("step");
    assert!(world.dense_particle_count() > 0);
    assert!(
        world.dense_particle_positions().any(|p| p.y > at.y + 0.1),
        "a particle high on the mouth"
    );
    sane(&world);
}

#[test]
fn a_wide_spread_kicked_liquid_past_the_plausible_bound() {
    // The fuzzer: a cup 8.3 m wide and 2.8 m tall turned upside down, half full, in a world of
    // spread 9.8 m/s per √s; two steps of half a second. Liquid 0.89 m below the highest point
    // moved at 11.2 m/s, where free fall allows 4.2: not a fault of the core's but of the
    // bound, which left out the spread's kicks (up to 11.9 m/s a component in such a step).
    let near = |k: i16, scale: f64| (f64::from(k) / 32768.0 * scale) as f32;
    let mut world = World::new(WorldParams {
        join_distance: near(41, 1.0),
        particles_per_ml: f64::from(near(166, 1e3)),
        spread: near(32031, 10.0),
        seed: 11110660656198986154,
        ..WorldParams::default()
    })
    .expect("world");
    let cavity = Arc::new(Cavity::cup(near(27242, 10.0), near(9187, 10.0), 37).expect("cup"));
    let o = near(-1, 1.0);
    let id = world
        .add_container(pourkit::ContainerParams {
            pose: pourkit::Pose {
                position: Vec3::splat(o),
                rotation: Quat::from_array([near(-16385, 1.0), o, o, o]),
            },
            volume: f64::from(17727_i16) / 32768.0 * cavity.volume(),
            ..pourkit::ContainerParams::new(cavity)
        })
        .expect("container");
    sane(&world);
    let dt = f64::from(16132_i16) / 32768.0;
    world.step(dt).expect("step");
    sane(&world);
    world.step(dt).expect("step");
    let fastest = world
        .segments()
        .iter()
        .flat_map(|s| s.particles())
        .chain(world.droplets())
        .map(|p| world.key_particle_velocity(p).length())
        .fold(0.0_f32, f32::max);
    assert!(fastest > 10.0, "the kicks at work: {fastest} m/s");
    sane(&world);
    world.remove_container(id).expect("remove");
    sane(&world);
}
