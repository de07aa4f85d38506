//! Hard cases: extreme frame times, violent motion, overflow and nesting, tiny and huge volumes,
//! a scene far from the origin and an hour of pouring. Every step must keep the ledger balanced
//! and every number finite.

use std::f32::consts::PI;
use std::sync::Arc;

use super::*;
use pourkit::ContainerId;
use pourkit::container::Cavity;
use pourkit::glam::Quat;

const R: f32 = 0.04;
const H: f32 = 0.1;
pub const MODELS: [FallingModel; 2] = [FallingModel::KeyParticles, FallingModel::DenseParticles];

/// Sharp-crested weir: Q = C_d (2/3) √(2g) L H^{3/2}, with the core's documented C_d = 0.62.
fn weir_factor() -> f64 {
    0.62 * (2.0 / 3.0) * (2.0 * 9.81_f64).sqrt()
}

/// A world of `model` with 20 dense particles per mL.
pub fn world_with(model: FallingModel) -> World {
    World::new(WorldParams {
        model,
        particles_per_ml: 20.0,
        ..WorldParams::default()
    })
    .expect("world")
}

fn cup() -> Arc<Cavity> {
    Arc::new(Cavity::cup(R, H, 32).expect("cup"))
}

/// The invariants of every step: the ledger balances, nothing is NaN or infinite, no volume is
/// negative, no liquid is faster or further than it could be ([`plausible`]), a segment's key
/// particles left their outlet in order (head first) and no later than now.
pub fn sane(world: &World) {
    plausible::check(world);
    super::events::balanced(world);
    let l = world.ledger();
    assert!(
        l.relative_imbalance() < 1e-12,
        "t = {}: ledger off by {:e}: {l:?}",
        world.time(),
        l.relative_imbalance()
    );
    for v in [l.initial, l.emitted, l.held, l.falling, l.spilled] {
        assert!(v.is_finite() && v >= 0.0, "t = {}: {l:?}", world.time());
    }
    for s in world.segments() {
        for p in s.particles() {
            assert!(
                p.position().is_finite() && p.previous_position().is_finite(),
                "t = {}: key particle at {} (was {})",
                world.time(),
                p.position(),
                p.previous_position()
            );
            assert!(
                p.volume().is_finite() && p.volume() >= 0.0,
                "{}",
                p.volume()
            );
            assert!(
                p.flux().is_finite() && p.flux() >= 0.0 && p.emitted() <= world.time() + 1e-9,
                "t = {}: flux {} emitted {}",
                world.time(),
                p.flux(),
                p.emitted()
            );
        }
        // The volume lies between key particles in the order their liquid left: head first.
        let times: Vec<f64> = s
            .particles()
            .iter()
            .map(pourkit::KeyParticle::emitted)
            .collect();
        assert!(
            times.windows(2).all(|w| w[0] <= w[1]),
            "t = {}: emission times out of order {times:?}",
            world.time()
        );
    }
    for p in world.dense_particle_positions() {
        assert!(p.is_finite(), "t = {}: dense particle at {p}", world.time());
    }
    for v in world.dense_particle_volumes() {
        assert!(v.is_finite() && v >= 0.0, "dense volume {v}");
    }
    for (_, c) in world.containers() {
        let v = c.volume();
        assert!(
            v.is_finite() && v >= 0.0,
            "t = {}: held {v:e}",
            world.time()
        );
        assert!(c.pose().position.is_finite() && c.pose().rotation.is_finite());
        assert!(c.level_height().is_finite(), "level {}", c.level_height());
    }
}

fn step(world: &mut World, dt: f64) {
    world.step(dt).expect("step");
    sane(world);
}

/// Most an upright container can hold while `inflow` m³/s comes in, in steps of `dt`: its cavity,
/// plus the heap the weir needs to carry the inflow over the whole rim (`perimeter`, m) on top of
/// the opening (`area`, m²), doubled for the approach, plus one step's inflow not yet drained.
fn heap_bound(cavity: f64, area: f64, perimeter: f64, inflow: f64, dt: f64) -> f64 {
    let head = (inflow / (weir_factor() * perimeter)).powf(2.0 / 3.0);
    cavity + 2.0 * area * head + inflow * dt
}

fn cup_bound(inflow: f64, dt: f64) -> f64 {
    let (r, h) = (f64::from(R), f64::from(H));
    let pi = std::f64::consts::PI;
    heap_bound(pi * r * r * h, pi * r * r, 2.0 * pi * r, inflow, dt)
}

/// A tap 0.3 m over a cup on the ground.
fn tap_over_cup(model: FallingModel, q: f64) -> (World, ContainerId) {
    let mut world = world_with(model);
    world
        .add_tap(tap(Vec3::new(0.0, 0.3, 0.0), Vec3::NEG_Y, 0.5, q))
        .expect("tap");
    let id = add(&mut world, cup(), Vec3::ZERO, 0.0);
    (world, id)
}

// 1. Frame times.

#[test]
fn fixed_steps_from_a_microsecond_to_a_second_keep_the_ledger() {
    let q = 30e-6;
    for model in MODELS {
        for dt in [1e-6, 1e-5, 1e-4, 1e-3, 1.0 / 60.0, 0.1, 0.25, 0.5, 1.0] {
            let (mut world, id) = tap_over_cup(model, q);
            let steps = ((3.0 / dt) as usize).clamp(20, 400);
            for _ in 0..steps {
                step(&mut world, dt);
                let held = world.container(id).expect("cup").volume();
                assert!(
                    held <= cup_bound(q, dt),
                    "{model:?} dt {dt}: holds {held:e}"
                );
            }
            if dt >= 0.1 {
                // Long enough for the stream to land: the cup caught what fell.
                let held = world.container(id).expect("cup").volume();
                assert!(held > 0.0, "{model:?} dt {dt}: nothing caught");
            }
        }
    }
}

#[test]
fn a_five_second_hitch_in_a_60_hz_run() {
    let q = 30e-6;
    for model in MODELS {
        let (mut world, id) = tap_over_cup(model, q);
        for _ in 0..60 {
            step(&mut world, 1.0 / 60.0);
        }
        // Past the longest step (1 s) a hitch is refused, the world unchanged; the caller
        // takes it in steps of at most 1 s.
        let before = world.clone();
        assert!(world.step(5.0).is_err());
        assert!(
            world == before,
            "{model:?}: a refused step changed the world"
        );
        for _ in 0..5 {
            step(&mut world, 1.0);
        }
        let held = world.container(id).expect("cup").volume();
        assert!(held <= cup_bound(q, 1.0), "{model:?}: {held:e}");
        for _ in 0..120 {
            step(&mut world, 1.0 / 60.0);
        }
        let l = world.ledger();
        // 8 s at 30 mL/s is 240 mL: the 503 mL cup holds it all but the stream in the air.
        assert_eq!(l.spilled, 0.0, "{model:?}: {l:?}");
        assert!((l.emitted - 8.0 * q).abs() < 1e-9 * q, "{model:?}: {l:?}");
    }
}

#[test]
fn frame_time_jittering_tenfold_between_frames() {
    let q = 30e-6;
    for model in MODELS {
        let (mut world, id) = tap_over_cup(model, q);
        for i in 0..600 {
            let dt = if i % 2 == 0 { 1.0 / 600.0 } else { 1.0 / 60.0 };
            step(&mut world, dt);
        }
        let l = world.ledger();
        let held = world.container(id).expect("cup").volume();
        assert_eq!(l.spilled, 0.0, "{model:?}: the stream stays on the cup");
        assert!(held > 0.8 * l.emitted, "{model:?}: {l:?}");
    }
}

// 2. Violent motion.

#[test]
fn a_full_cup_turned_upside_down_in_one_frame_empties_and_loses_nothing() {
    for model in MODELS {
        let mut world = world_with(model);
        let at = Vec3::new(0.0, 0.5, 0.0);
        let full = cup().volume();
        let id = add(&mut world, cup(), at, full);
        step(&mut world, 1.0 / 60.0);
        world
            .set_container_pose(id, at, Quat::from_rotation_x(PI))
            .expect("pose");
        for _ in 0..600 {
            step(&mut world, 1.0 / 60.0);
        }
        // The weir drains the film left on the (closed-for-levelling) opening as 1/t²: 0.1 % is
        // left after 2 s, 4.6e-5 after 10 s, 5.5e-7 after 100 s. It never quite reaches 0.
        let l = world.ledger();
        let held = world.container(id).expect("cup").volume();
        assert!(held < 1e-4 * full, "{model:?}: still holds {held:e}");
        // Dense: up to one particle (5e-8 m³) waits in the lip's outlet, counted as falling.
        assert!(l.spilled > (1.0 - 2e-4) * full, "{model:?}: {l:?}");
        assert!(
            (held + l.falling + l.spilled - full).abs() < 1e-12 * full,
            "{model:?}: {l:?}"
        );
    }
}

#[test]
fn a_cup_spun_at_50_rad_per_second_about_its_axis_and_a_horizontal_one() {
    for model in MODELS {
        for axis in [Vec3::Y, Vec3::X] {
            let mut world = world_with(model);
            let at = Vec3::new(0.0, 0.5, 0.0);
            let start = 0.5 * cup().volume();
            let id = add(&mut world, cup(), at, start);
            let dt = 1.0 / 120.0;
            for _ in 0..240 {
                let t = (world.time() + dt) as f32;
                let q = Quat::from_axis_angle(axis, 50.0 * t);
                world.set_container_pose(id, at, q).expect("pose");
                step(&mut world, dt);
                let c = world.container(id).expect("cup");
                assert!(c.volume() <= start * (1.0 + 1e-12), "{model:?} {axis}");
            }
            let held = world.container(id).expect("cup").volume();
            if axis == Vec3::Y {
                // Spinning upright about its own axis pours nothing.
                assert!(
                    (held - start).abs() < 1e-12 * start,
                    "{model:?}: {held:e} of {start:e}"
                );
            } else {
                assert!(held < start, "{model:?}: tumbling pours");
            }
        }
    }
}

#[test]
fn a_cup_teleported_ten_metres_and_back_by_a_tracker_glitch() {
    let q = 30e-6;
    for model in MODELS {
        let (mut world, id) = tap_over_cup(model, q);
        let dt = 1.0 / 60.0;
        for _ in 0..60 {
            step(&mut world, dt);
        }
        let before = world.container(id).expect("cup").volume();
        world
            .set_container_pose(id, Vec3::new(10.0, 0.0, 0.0), Quat::IDENTITY)
            .expect("pose");
        step(&mut world, dt);
        world
            .set_container_pose(id, Vec3::ZERO, Quat::IDENTITY)
            .expect("pose");
        step(&mut world, dt);
        let after = world.container(id).expect("cup").volume();
        assert!(after >= before, "{model:?}: {after:e} < {before:e}");
        for _ in 0..120 {
            step(&mut world, dt);
        }
        let held = world.container(id).expect("cup").volume();
        assert!(held > 0.5 * world.ledger().emitted, "{model:?}");
    }
}

#[test]
fn a_cup_shaken_at_20_hz_by_a_centimetre_while_a_tap_fills_it() {
    let q = 30e-6;
    for model in MODELS {
        let (mut world, id) = tap_over_cup(model, q);
        let dt = 1.0 / 240.0;
        for _ in 0..960 {
            let t = world.time() + dt;
            let x = 0.01 * (std::f64::consts::TAU * 20.0 * t).sin();
            world
                .set_container_pose(id, Vec3::new(x as f32, 0.0, 0.0), Quat::IDENTITY)
                .expect("pose");
            step(&mut world, dt);
            let held = world.container(id).expect("cup").volume();
            assert!(held <= cup_bound(q, dt), "{model:?}: {held:e}");
        }
        let l = world.ledger();
        let held = world.container(id).expect("cup").volume();
        assert!(held > 0.8 * l.emitted, "{model:?}: {l:?}");
    }
}

// 3. Overflow, pouring into itself, nesting, the ground.

#[test]
fn pouring_into_a_full_cup_overflows_to_the_ground() {
    let q = 50e-6;
    for model in MODELS {
        let (mut world, id) = tap_over_cup(model, q);
        let full = cup().volume();
        world.remove_container(id).expect("remove");
        let id = add(&mut world, cup(), Vec3::ZERO, full);
        let dt = 1.0 / 60.0;
        for _ in 0..600 {
            step(&mut world, dt);
            let held = world.container(id).expect("cup").volume();
            assert!(held >= full * (1.0 - 1e-12), "{model:?}: {held:e}");
            assert!(held <= cup_bound(q, dt), "{model:?}: {held:e}");
        }
        let l = world.ledger();
        // Ten seconds at 50 mL/s, all but the heap and the stream in the air spilled.
        assert!(l.spilled > 0.9 * 10.0 * q, "{model:?}: {l:?}");
    }
}

#[test]
fn a_cup_tipped_so_its_lip_is_over_its_own_opening() {
    // Past 90° the lip is the lowest point and the opening faces down beside it: the poured
    // stream starts beside its own opening. Hold each tilt, from 95° to 180°.
    for model in MODELS {
        for degrees in [95.0_f32, 110.0, 135.0, 160.0, 180.0] {
            let mut world = world_with(model);
            let at = Vec3::new(0.0, 0.5, 0.0);
            let full = cup().volume();
            let id = add(&mut world, cup(), at, full);
            world
                .set_container_pose(id, at, Quat::from_rotation_z(-degrees.to_radians()))
                .expect("pose");
            for _ in 0..600 {
                step(&mut world, 1.0 / 60.0);
            }
            let l = world.ledger();
            let held = world.container(id).expect("cup").volume();
            // As upside down: the weir's 1/t² tail leaves a film of less than 1e-4 after 10 s.
            assert!(held < 1e-4 * full, "{model:?} {degrees}°: holds {held:e}");
            // Dense: up to one particle (5e-8 m³) waits in the lip's outlet, counted as falling.
            assert!(
                l.spilled > (1.0 - 2e-4) * full,
                "{model:?} {degrees}°: {l:?}"
            );
            assert!(
                (held + l.falling + l.spilled - full).abs() < 1e-12 * full,
                "{model:?} {degrees}°: {l:?}"
            );
        }
    }
}

#[test]
fn a_tap_into_a_small_cup_inside_a_big_box_overflows_into_the_box() {
    // At 60 Hz the stream crosses the box's opening and the cup's in different steps.
    let q = 100e-6;
    for model in MODELS {
        let mut world = world_with(model);
        let tray = Arc::new(Cavity::cuboid(Vec3::new(0.4, 0.2, 0.4)).expect("box"));
        let outer = add(&mut world, tray, Vec3::ZERO, 0.0);
        let inner = add(&mut world, cup(), Vec3::new(0.0, 0.001, 0.0), 0.0);
        world
            .add_tap(tap(Vec3::new(0.0, 0.35, 0.0), Vec3::NEG_Y, 0.5, q))
            .expect("tap");
        let dt = 1.0 / 60.0;
        let small = cup().volume();
        for _ in 0..900 {
            step(&mut world, dt);
            let v = world.container(inner).expect("cup").volume();
            assert!(v <= cup_bound(q, dt), "{model:?}: {v:e}");
        }
        let l = world.ledger();
        let (vi, vo) = (
            world.container(inner).expect("cup").volume(),
            world.container(outer).expect("box").volume(),
        );
        assert!(
            vi >= small * (1.0 - 1e-9),
            "{model:?}: the cup is full: {vi:e}"
        );
        assert_eq!(
            l.spilled, 0.0,
            "{model:?}: the box caught the overflow: {l:?}"
        );
        assert!(
            vo > 0.5 * (l.emitted - small),
            "{model:?}: box {vo:e}, {l:?}"
        );
    }
}

#[test]
fn a_cup_standing_on_the_ground_filled_by_a_tap() {
    let q = 30e-6;
    for model in MODELS {
        let (mut world, id) = tap_over_cup(model, q);
        for _ in 0..300 {
            step(&mut world, 1.0 / 60.0);
        }
        let l = world.ledger();
        let held = world.container(id).expect("cup").volume();
        assert_eq!(l.spilled, 0.0, "{model:?}: {l:?}");
        assert!((held + l.falling - l.emitted).abs() < 1e-12 * l.emitted);
        assert!(held > 0.9 * l.emitted, "{model:?}: {l:?}");
    }
}

// 4. Tiny and huge volumes.

#[test]
fn taps_of_a_picolitre_and_a_tenth_of_a_microlitre_per_second() {
    for model in MODELS {
        for q in [1e-12, 1e-10] {
            let (mut world, id) = tap_over_cup(model, q);
            for _ in 0..600 {
                step(&mut world, 1.0 / 60.0);
            }
            let l = world.ledger();
            let held = world.container(id).expect("cup").volume();
            assert!((l.emitted - 10.0 * q).abs() < 1e-9 * q, "{model:?}: {l:?}");
            assert_eq!(l.spilled, 0.0, "{model:?} {q:e}: {l:?}");
            assert!(
                (held + l.falling - l.emitted).abs() <= 1e-12 * l.emitted,
                "{model:?} {q:e}: {l:?}"
            );
            if model == FallingModel::KeyParticles {
                assert!(held > 0.9 * l.emitted, "{q:e}: {l:?}");
            }
        }
    }
}

#[test]
fn ten_litres_a_second_into_a_box() {
    let q = 1e-2;
    for model in MODELS {
        let mut world = world_with(model);
        let size = Vec3::new(1.0, 0.5, 1.0);
        let tray = Arc::new(Cavity::cuboid(size).expect("box"));
        let id = add(&mut world, tray, Vec3::ZERO, 0.0);
        world
            .add_tap(tap(Vec3::new(0.0, 0.8, 0.0), Vec3::NEG_Y, 2.0, q))
            .expect("tap");
        let dt = 1.0 / 60.0;
        let cavity = f64::from(size.x * size.y * size.z);
        let bound = heap_bound(cavity, 1.0, 4.0, q, dt);
        let steps = if model == FallingModel::KeyParticles {
            600
        } else {
            120
        };
        for _ in 0..steps {
            step(&mut world, dt);
            let held = world.container(id).expect("box").volume();
            assert!(held <= bound, "{model:?}: {held:e}");
        }
        let l = world.ledger();
        assert_eq!(l.spilled, 0.0, "{model:?}: {l:?}");
        assert!(
            world.container(id).expect("box").volume() > 0.8 * l.emitted,
            "{model:?}: {l:?}"
        );
    }
}

// 5. Far from the origin.

/// The first key particle of a tap at `p0` (1 s of fall), and its worst distance from the
/// closed-form parabola, m.
fn fall_error(p0: Vec3) -> f64 {
    let mut world = free_fall_world(FallingModel::KeyParticles);
    let dir = Vec3::new(1.0, 0.5, 0.3).normalize();
    let speed = 2.0_f32;
    let id = world.add_tap(tap(p0, dir, speed, 1e-6)).expect("tap");
    step(&mut world, 1.0 / 60.0);
    world.set_tap_open(id, false).expect("close");
    let born = world.time();
    let v0 = dir * speed;
    let mut worst = 0.0_f64;
    for _ in 0..60 {
        step(&mut world, 1.0 / 60.0);
        let tau = world.time() - born;
        let got = world.segments()[0].particles()[0].position();
        let g = [0.0, G, 0.0];
        for i in 0..3 {
            let want = f64::from(p0[i]) + f64::from(v0[i]) * tau + 0.5 * g[i] * tau * tau;
            worst = worst.max((f64::from(got[i]) - want).abs());
        }
    }
    worst
}

#[test]
fn a_scene_ten_kilometres_from_the_origin_balances_and_falls_within_centimetres() {
    // Measured (60 Hz, 1 s of fall): at the origin the key particle stays within 7.2e-7 m of
    // the closed-form parabola; at x = 10 000 m it is off by 2.85e-2 m, centimetres rather than
    // millimetres: f32 positions there are spaced 0.98 mm apart, and position Verlet
    // (2P - P' + g h²) turns each step's rounding into a velocity error that builds up. Not
    // fixed here; the bound only records it.
    let near = fall_error(Vec3::new(0.0, 10.0, 0.0));
    let far = fall_error(Vec3::new(10_000.0, 10.0, 0.0));
    eprintln!("fall off the parabola over 1 s: {near:e} m at the origin, {far:e} m at 10 km");
    assert!(near < 1e-5, "{near}");
    assert!(far < 5e-2, "{far}");
    for model in MODELS {
        let mut world = world_with(model);
        let x = 10_000.0;
        world
            .add_tap(tap(Vec3::new(x, 0.3, 0.0), Vec3::NEG_Y, 0.5, 30e-6))
            .expect("tap");
        let id = add(&mut world, cup(), Vec3::new(x, 0.0, 0.0), 0.0);
        for _ in 0..300 {
            step(&mut world, 1.0 / 60.0);
        }
        let l = world.ledger();
        let held = world.container(id).expect("cup").volume();
        assert!(held > 0.9 * l.emitted, "{model:?}: {l:?}");
    }
}

// 6. An hour.

#[test]
fn an_hour_of_pouring_into_an_overflowing_cup_stays_bounded() {
    let mut world = world_with(FallingModel::KeyParticles);
    let q = 30e-6;
    world
        .add_tap(tap(Vec3::new(0.0, 0.3, 0.0), Vec3::NEG_Y, 0.5, q))
        .expect("tap");
    let id = add(&mut world, cup(), Vec3::ZERO, 0.0);
    let dt = 0.05;
    let (mut most_keys, mut most_segments) = (0, 0);
    for _ in 0..72_000 {
        let stats = world.step(dt).expect("step");
        sane(&world);
        most_keys = most_keys.max(stats.key_particles);
        most_segments = most_segments.max(stats.segments);
        let held = world.container(id).expect("cup").volume();
        assert!(held <= cup_bound(q, dt), "{held:e}");
    }
    eprintln!("an hour: at most {most_keys} key particles in {most_segments} segments");
    assert!(most_keys <= 16, "{most_keys} key particles");
    assert!(most_segments <= 4, "{most_segments} segments");
    let l = world.ledger();
    assert!((world.time() - 3600.0).abs() < 1e-6);
    assert!(l.relative_imbalance() < 1e-9, "{l:?}");
    assert!(l.spilled > 0.9 * (3600.0 * q - cup().volume()), "{l:?}");
}
