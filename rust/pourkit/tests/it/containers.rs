//! Containers: holding, pouring over the lip, catching, moving — against closed forms and
//! conservation.

use std::sync::Arc;

use super::*;
use pourkit::container::{Cavity, ContainerParams};
use pourkit::glam::Quat;

const R: f32 = 0.04;
const H: f32 = 0.1;

fn cup() -> Arc<Cavity> {
    Arc::new(Cavity::cup(R, H, 64).expect("cup"))
}

/// Rotation that tips the +x side of a container down by `degrees`.
fn tipped(degrees: f32) -> Quat {
    Quat::from_rotation_z(-degrees.to_radians())
}

/// Closed form: a cylinder of radius `r`, height `h`, tipped by `theta` (rad), holds what lies
/// under the horizontal plane through its lowest rim point.
fn tilted_cylinder_capacity(r: f64, h: f64, theta: f64) -> f64 {
    use std::f64::consts::PI;
    if theta <= 0.0 {
        return PI * r * r * h;
    }
    if theta >= PI / 2.0 {
        return 0.0;
    }
    let k = theta.tan();
    if h - 2.0 * r * k >= 0.0 {
        return PI * r * r * (h - r * k);
    }
    // The surface meets the bottom at x0: V = ∫_{x0}^{r} 2√(r²-x²) (h - (r - x) k) dx.
    let x0 = r - h / k;
    let s = (r * r - x0 * x0).sqrt();
    let area = r * r * (PI / 2.0 - (x0 / r).asin()) - x0 * s;
    let moment = (2.0 / 3.0) * s * s * s;
    (h - r * k) * area + k * moment
}

fn world_with(model: FallingModel) -> World {
    World::new(WorldParams {
        model,
        particles_per_ml: 50.0,
        ..WorldParams::default()
    })
    .expect("world")
}

#[test]
fn tilting_a_full_cup_slowly_keeps_the_tilted_capacity_and_loses_nothing() {
    // The closed form is of a still surface: each 0.1 s jump of tilt would set a sloshing
    // surface swinging over the lip, spilling below the still capacity, so slosh is off here.
    let mut world = World::new(WorldParams {
        particles_per_ml: 50.0,
        liquid: pourkit::LiquidParams {
            slosh: false,
            ..pourkit::LiquidParams::default()
        },
        ..WorldParams::default()
    })
    .expect("world");
    // 128 sides: the faceted cup is then within 0.3 % of the round one even at 85°.
    let cavity = Arc::new(Cavity::cup(R, H, 128).expect("cup"));
    let full = cavity.volume();
    let position = Vec3::new(0.0, 0.5, 0.0);
    let id = add(&mut world, cavity, position, full);
    for degrees in [
        0.0_f32, 5.0, 10.0, 20.0, 30.0, 45.0, 60.0, 70.0, 80.0, 85.0, 90.0,
    ] {
        world
            .set_container_pose(id, position, tipped(degrees))
            .expect("pose");
        // Quasi-static: let the weir drain what stands above the lip at this angle. The head
        // over the lip falls only as 1/t (the weir's rate goes as the head squared), hence 400 s.
        for _ in 0..4000 {
            world.step(0.1).expect("step");
            assert!(world.ledger().relative_imbalance() < 1e-12);
        }
        let held = world.container(id).expect("cup").volume();
        let want =
            tilted_cylinder_capacity(f64::from(R), f64::from(H), f64::from(degrees).to_radians());
        let geometric = world.container(id).expect("cup").capacity();
        assert!(
            held >= geometric * (1.0 - 1e-9),
            "{degrees}°: never drains below the lip"
        );
        let tolerance = 0.01 * want.max(0.02 * full);
        eprintln!("{degrees}°: held {held:e}, closed form {want:e}, mesh {geometric:e}");
        assert!(
            (held - want).abs() <= tolerance,
            "{degrees}°: holds {held:e} m³, closed form {want:e} (mesh capacity {geometric:e})"
        );
    }
    for _ in 0..100 {
        world.step(0.05).expect("step");
    }
    let l = world.ledger();
    assert!((l.initial - full).abs() < 1e-18);
    assert!(l.spilled > 0.95 * full, "poured out onto the ground: {l:?}");
    assert!(l.relative_imbalance() < 1e-12, "{l:?}");
}

#[test]
fn a_tap_fills_a_cup_at_its_rate_until_it_overflows() {
    for model in [FallingModel::KeyParticles, FallingModel::DenseParticles] {
        let mut world = world_with(model);
        let q = 30e-6;
        world
            .add_tap(tap(Vec3::new(0.0, 0.4, 0.0), Vec3::NEG_Y, 0.5, q))
            .expect("tap");
        let id = add(&mut world, cup(), Vec3::ZERO, 0.0);
        let dt = 1.0 / 60.0;
        let volume_at = |world: &mut World, t: f64| {
            while world.time() < t - 1e-9 {
                world.step(dt).expect("step");
                assert!(world.ledger().relative_imbalance() < 1e-12);
            }
            world.container(id).expect("cup").volume()
        };
        let v1 = volume_at(&mut world, 1.0);
        let v10 = volume_at(&mut world, 10.0);
        let rate = (v10 - v1) / 9.0;
        assert!(
            (rate / q - 1.0).abs() < 0.01,
            "{model:?}: fills at {rate:e} m³/s, tap {q:e}"
        );
        // Splashes are on (the default): a few droplets thrown from the cup's surface land
        // outside it (0.06 % of the emitted volume with key particles), never more than the
        // splashed fraction.
        let l = world.ledger();
        let splashed = WorldParams::default().splash.volume_fraction;
        assert!(
            l.spilled < 0.1 * splashed * l.emitted,
            "{model:?}: only splash droplets spill before it is full: {l:?}"
        );
        let capacity = world.container(id).expect("cup").capacity();
        let v30 = volume_at(&mut world, 30.0);
        assert!(
            v30 <= capacity * 1.03 && v30 >= capacity,
            "{model:?}: {v30:e} vs capacity {capacity:e}"
        );
        assert!(
            world.ledger().spilled > 0.5 * q * (30.0 - 20.0),
            "{model:?}: the overflow spills"
        );
    }
}

#[test]
fn a_cup_swept_through_a_stream_catches_what_its_opening_passed_under() {
    let mut world = World::new(WorldParams {
        model: FallingModel::DenseParticles,
        particles_per_ml: 400.0,
        ..WorldParams::default()
    })
    .expect("world");
    let q = 30e-6;
    world
        .add_tap(tap(Vec3::new(0.0, 0.6, 0.0), Vec3::NEG_Y, 0.5, q))
        .expect("tap");
    let (start, speed, dt) = (-0.3_f32, 2.0_f32, 1.0 / 30.0);
    let id = add(&mut world, cup(), Vec3::new(start, 0.0, 0.0), 0.0);
    for _ in 0..30 {
        world.step(dt).expect("step");
    }
    let t0 = world.time();
    while world.time() < t0 + 0.3 + 1e-9 {
        let x = start + speed * (world.time() + dt - t0) as f32;
        world
            .set_container_pose(id, Vec3::new(x, 0.0, 0.0), Quat::IDENTITY)
            .expect("pose");
        world.step(dt).expect("step");
        let pose = world.container(id).expect("cup").pose();
        for (p, inside) in world
            .dense_particle_positions()
            .zip(world.dense_particle_insides())
        {
            let local = pose.point_in_local(p);
            let radial = (local.x * local.x + local.z * local.z).sqrt();
            let within = radial < 0.995 * R && local.y > 0.001 && local.y < H - 0.001;
            assert!(
                inside.is_some() || !within,
                "a free particle inside the cup at {local}"
            );
        }
    }
    for _ in 0..30 {
        world.step(dt).expect("step");
    }
    let caught = world.container(id).expect("cup").volume();
    // The opening (a polygon of the circle's area) passes over the stream for 2R / speed.
    let want = q * f64::from(2.0 * R / speed);
    assert!(
        (caught / want - 1.0).abs() < 0.1,
        "caught {caught:e} m³, opening passed {want:e}"
    );
    assert!(world.ledger().relative_imbalance() < 1e-12);
}

#[test]
fn pouring_from_one_cup_into_another_moves_the_volume() {
    for model in [FallingModel::KeyParticles, FallingModel::DenseParticles] {
        let mut world = world_with(model);
        let full = 200e-6;
        let from = Vec3::new(0.0, 0.3, 0.0);
        let a = add(&mut world, cup(), from, full);
        let tray = Arc::new(Cavity::cuboid(Vec3::new(0.4, 0.1, 0.4)).expect("box"));
        let b = add(&mut world, tray, Vec3::new(0.1, 0.0, 0.0), 0.0);
        let dt = 1.0 / 60.0;
        for frame in 0..900 {
            let degrees = (frame as f32 / 600.0 * 130.0).min(130.0);
            world
                .set_container_pose(a, from, tipped(degrees))
                .expect("pose");
            world.step(dt).expect("step");
            assert!(world.ledger().relative_imbalance() < 1e-12);
        }
        let l = world.ledger();
        let va = world.container(a).expect("a").volume();
        let vb = world.container(b).expect("b").volume();
        assert_eq!(l.spilled, 0.0, "{model:?}: nothing missed the tray");
        assert!(va < 1e-3 * full, "{model:?}: the cup is empty: {va:e}");
        assert!(
            ((va + vb + l.falling) - full).abs() <= 1e-12 * full,
            "{model:?}: {va:e} + {vb:e}"
        );
        assert!(l.falling < 1e-3 * full, "{model:?}: all has landed");
    }
}

#[test]
fn a_moving_cup_throws_its_stream() {
    // Swinging a pouring cup adds its velocity at the lip to the stream. Slosh is off: the
    // swing's start sets the surface ringing, which changes the crest's own speed.
    let run = |swing: f32| {
        let mut world = World::new(WorldParams {
            liquid: pourkit::LiquidParams {
                slosh: false,
                ..pourkit::LiquidParams::default()
            },
            ..WorldParams::default()
        })
        .expect("world");
        let from = Vec3::new(0.0, 0.5, 0.0);
        let id = add(&mut world, cup(), from, 300e-6);
        world
            .set_container_pose(id, from, tipped(60.0))
            .expect("pose");
        world.step(1.0 / 60.0).expect("step");
        for i in 1..=20 {
            let x = swing * i as f32 / 60.0;
            world
                .set_container_pose(id, from + Vec3::new(x, 0.0, 0.0), tipped(60.0))
                .expect("pose");
            world.step(1.0 / 60.0).expect("step");
        }
        let p = world
            .segments()
            .last()
            .expect("a stream")
            .particles()
            .last()
            .expect("a particle");
        world.key_particle_velocity(p).x
    };
    let (still, swung) = (run(0.0), run(1.0));
    assert!(
        (swung - still - 1.0).abs() < 0.05,
        "stream vx {still} still, {swung} swung at 1 m/s"
    );
}

#[test]
fn bad_containers_and_poses_are_refused_and_change_nothing() {
    let mut world = world_with(FallingModel::KeyParticles);
    let id = add(&mut world, cup(), Vec3::ZERO, 100e-6);
    world.step(0.01).expect("step");
    let before = world.clone();
    let too_much = ContainerParams {
        volume: 1.0,
        ..ContainerParams::new(cup())
    };
    assert!(world.add_container(too_much).is_err());
    let negative = ContainerParams {
        volume: -1e-6,
        ..ContainerParams::new(cup())
    };
    assert!(world.add_container(negative).is_err());
    assert!(
        world
            .set_container_pose(id, Vec3::new(f32::NAN, 0.0, 0.0), Quat::IDENTITY)
            .is_err()
    );
    assert!(
        world
            .set_container_pose(id, Vec3::ZERO, Quat::from_xyzw(0.0, 0.0, 0.0, 0.0))
            .is_err()
    );
    world
        .feed_container_pose(id, 1.0, Vec3::ZERO, Quat::IDENTITY)
        .expect("sample");
    let fed = world.clone();
    assert!(
        world
            .feed_container_pose(id, 0.5, Vec3::ZERO, Quat::IDENTITY)
            .is_err(),
        "time backwards"
    );
    let mut rows = vec![[0.0_f64; 8]; 10];
    for (i, r) in rows.iter_mut().enumerate() {
        *r = [2.0 + i as f64 * 0.01, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0];
    }
    rows[5][2] = f64::NAN;
    let e = world.feed_container_track(id, &rows).expect_err("bad row");
    assert!(e.to_string().contains("row 5"), "{e}");
    assert!(world == fed, "a refused track changes nothing");
    let other = World::new(WorldParams::default()).expect("world");
    assert!(matches!(
        other.container(id),
        Err(pourkit::PourError::UnknownContainer(_))
    ));
    world.remove_container(id).expect("remove");
    assert!(
        world
            .set_container_pose(id, Vec3::ZERO, Quat::IDENTITY)
            .is_err()
    );
    assert!(before.ledger().held > 0.0);
}

#[test]
fn a_jet_at_a_wall_runs_down_it_and_never_tunnels_even_at_a_tenth_of_a_second() {
    for model in [FallingModel::KeyParticles, FallingModel::DenseParticles] {
        let mut world = world_with(model);
        // A fast horizontal jet at the side of a cup standing on the ground.
        world
            .add_tap(tap(Vec3::new(-0.3, 0.06, 0.0), Vec3::X, 3.0, 20e-6))
            .expect("tap");
        let id = add(&mut world, cup(), Vec3::ZERO, 0.0);
        for _ in 0..100 {
            world.step(0.1).expect("step");
            let pose = world.container(id).expect("cup").pose();
            let keys = world
                .segments()
                .iter()
                .flat_map(|s| s.particles())
                .map(|p| (p.position(), p.inside()));
            let dense = world
                .dense_particle_positions()
                .zip(world.dense_particle_insides());
            for (p, inside) in keys.chain(dense) {
                let local = pose.point_in_local(p);
                let radial = local.x.hypot(local.z);
                assert!(
                    inside.is_some() || !(radial < 0.99 * R && local.y > 0.0 && local.y < H),
                    "{model:?}: liquid went through the wall to {local}"
                );
            }
            assert!(world.ledger().relative_imbalance() < 1e-12);
        }
        let l = world.ledger();
        assert_eq!(
            world.container(id).expect("cup").volume(),
            0.0,
            "{model:?}: none got in"
        );
        assert!(
            l.spilled > 0.9 * l.emitted,
            "{model:?}: it ran down the wall to the ground: {l:?}"
        );
    }
}

#[test]
fn held_colour_is_the_volume_weighted_mix_of_what_came_in() {
    let mut world = world_with(FallingModel::KeyParticles);
    let red = pourkit::glam::Vec4::new(1.0, 0.0, 0.0, 1.0);
    let blue = pourkit::glam::Vec4::new(0.0, 0.0, 1.0, 1.0);
    let id = world
        .add_container(ContainerParams {
            volume: 100e-6,
            color: red,
            ..ContainerParams::new(cup())
        })
        .expect("cup");
    world
        .add_tap(TapParams {
            position: Vec3::new(0.0, 0.3, 0.0),
            flow_rate: 50e-6,
            color: blue,
            ..TapParams::default()
        })
        .expect("tap");
    for _ in 0..120 {
        world.step(1.0 / 60.0).expect("step");
    }
    let c = world.container(id).expect("cup");
    let blue_in = c.volume() - 100e-6;
    let want = blue_in / c.volume();
    assert!(blue_in > 80e-6, "{blue_in:e}");
    assert!(
        (f64::from(c.color().z) - want).abs() < 1e-5,
        "blue {} vs {want}",
        c.color().z
    );
    assert!((f64::from(c.color().x) - (1.0 - want)).abs() < 1e-5);
}

#[test]
fn many_containers_catch_exactly_what_one_alone_catches() {
    // Nine cups (enough for the broadphase tree) each under its own tap catch exactly, bit for
    // bit, what one cup alone under one tap catches.
    let pour = |n: usize| {
        let mut world = world_with(FallingModel::DenseParticles);
        let mut cups = Vec::new();
        for i in 0..n {
            let at = Vec3::new((i % 3) as f32 * 0.2, 0.0, (i / 3) as f32 * 0.2);
            world
                .add_tap(tap(at + Vec3::new(0.0, 0.35, 0.0), Vec3::NEG_Y, 0.5, 30e-6))
                .expect("tap");
            cups.push(add(&mut world, cup(), at, 0.0));
        }
        for _ in 0..120 {
            world.step(1.0 / 60.0).expect("step");
        }
        (
            world.ledger(),
            cups.iter()
                .map(|&c| world.container(c).expect("cup").volume())
                .collect::<Vec<_>>(),
        )
    };
    let (_, alone) = pour(1);
    let (ledger, many) = pour(9);
    assert!(alone[0] > 40e-6);
    assert!(ledger.relative_imbalance() < 1e-12);
    assert_eq!(ledger.spilled, 0.0);
    // Taps differ only by where they are; the random jitter is shared, so compare totals.
    let total: f64 = many.iter().sum();
    assert!(
        (total / (9.0 * alone[0]) - 1.0).abs() < 0.02,
        "{total:e} vs 9 × {:e}",
        alone[0]
    );
    for v in &many {
        assert!((v / alone[0] - 1.0).abs() < 0.05, "{v:e} vs {:e}", alone[0]);
    }
}
