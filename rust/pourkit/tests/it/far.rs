//! A lab far from the coordinates' zero behaves as one at zero: the world measures positions
//! from an origin beside the lab (f64), so f32 resolves micrometres there, not millimetres.

use std::sync::Arc;

use pourkit::glam::{DVec3, Quat, Vec3};
use pourkit::{Cavity, ContainerParams, World, WorldParams};

use super::tap;

const HZ: f64 = 60.0;
/// Frames: 11 s at 60 Hz.
const FRAMES: usize = 660;

/// The cup's track, `(t, x, y, z, qx, qy, qz, qw)` at 1 kHz, absolute, for a lab at `at`: still
/// under the tap to 3 s, shaken (±1 cm at 3 Hz) to 4 s, spun 5 rad to 5 s, carried over the
/// beaker from 5.5 to 7 s and tipped 110° from 7.5 to 9.5 s.
fn cup_track(at: DVec3) -> Vec<[f64; 8]> {
    // Minimum jerk from 0 to 1 over `[from, from + length]`.
    let ease = |t: f64, from: f64, length: f64| {
        let s = ((t - from) / length).clamp(0.0, 1.0);
        s.powi(3) * (10.0 - 15.0 * s + 6.0 * s * s)
    };
    let shake = |t: f64| {
        let on = (3.0..4.0).contains(&t);
        f64::from(u8::from(on)) * 0.01 * (6.0 * std::f64::consts::PI * (t - 3.0)).sin()
    };
    (0..=11_000)
        .map(|i| {
            let t = f64::from(i) / 1000.0;
            let (carry, tip) = (
                ease(t, 5.5, 1.5),
                ease(t, 7.5, 2.0) * 110.0_f64.to_radians(),
            );
            let spin = 5.0 * (t - 4.0).clamp(0.0, 1.0);
            let q = Quat::from_rotation_z(-tip as f32) * Quat::from_rotation_y(spin as f32);
            let [qx, qy, qz, qw] = q.to_array().map(f64::from);
            let p = at + DVec3::new(shake(t) + 0.17 * carry, 0.05 + 0.15 * carry, 0.0);
            [t, p.x, p.y, p.z, qx, qy, qz, qw]
        })
        .collect()
}

/// What one frame of the lab shows of the cup: its volume, m³, its liquid's force, N, and its
/// surface's tilt from the vertical, rad.
struct Frame {
    volume: f64,
    force: Vec3,
    tilt: f32,
}

/// A tap (open for 3 s) fills a cup that is shaken, spun, carried and tipped into a beaker,
/// slosh and swirl on, with the lab at `at` (absolute, m): each frame, and the beaker's volume
/// at the end.
fn lab(at: DVec3) -> (Vec<Frame>, f64) {
    lab_from(at, None)
}

/// [`lab`], its world's origin fixed at `origin` (`None`: chosen by the first placement).
fn lab_from(at: DVec3, origin: Option<DVec3>) -> (Vec<Frame>, f64) {
    let params = WorldParams {
        origin,
        ground_height: at.y as f32,
        ..WorldParams::default()
    };
    let mut world = World::new(params).expect("world");
    let tap_id = world
        .add_tap_at(
            at + DVec3::new(0.0, 0.45, 0.0),
            tap(Vec3::ZERO, Vec3::NEG_Y, 0.5, 30e-6),
        )
        .expect("tap");
    let cavity = |r, h| Arc::new(Cavity::cup(r, h, 48).expect("cavity"));
    let cup = world
        .add_container_at(
            at + DVec3::new(0.0, 0.05, 0.0),
            ContainerParams::new(cavity(0.04, 0.1)),
        )
        .expect("cup");
    let beaker = world
        .add_container_at(
            at + DVec3::new(0.3, 0.0, 0.0),
            ContainerParams::new(cavity(0.07, 0.12)),
        )
        .expect("beaker");
    world
        .feed_container_track(cup, &cup_track(at))
        .expect("track");
    let frames = (0..FRAMES)
        .map(|i| {
            if i == 180 {
                world.set_tap_open(tap_id, false).expect("tap");
            }
            world.step(1.0 / HZ).expect("step");
            let c = world.container(cup).expect("cup");
            Frame {
                volume: c.volume(),
                force: world.liquid_force(cup).expect("cup"),
                tilt: c.surface_normal_in_world().angle_between(Vec3::Y),
            }
        })
        .collect();
    (frames, world.container(beaker).expect("beaker").volume())
}

/// The largest difference of the cup's liquid force between two runs, N.
fn force_difference(a: &[Frame], b: &[Frame]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(a, b)| f64::from((a.force - b.force).length()))
        .fold(0.0, f64::max)
}

/// The largest of `f` over frames.
fn most(frames: &[Frame], f: impl Fn(&Frame) -> f64) -> f64 {
    frames.iter().map(f).fold(0.0, f64::max)
}

#[test]
fn a_lab_far_from_zero_catches_shakes_and_pours_as_one_at_zero() {
    let (home, poured_home) = lab(DVec3::ZERO);
    let caught_home = most(&home, |f| f.volume);
    let force_home = most(&home, |f| f64::from(f.force.length()));
    let tilt_home = most(&home, |f| f64::from(f.tilt));
    assert!(caught_home > 80e-6 && poured_home > 0.9 * caught_home);
    assert!(
        force_home > 0.8 && tilt_home > 0.1,
        "{force_home} N, {tilt_home} rad"
    );
    // Whole kilometres (the origin lands on the lab) and not (the lab sits 0.37 m from it).
    for d in [1e4, 1e4 + 0.37, 1e5, 1e5 + 0.37] {
        let at = DVec3::new(d, 0.0, -0.5 * d);
        let (far, poured) = lab(at);
        let caught = most(&far, |f| f.volume);
        let force = force_difference(&home, &far);
        let tilt = home
            .iter()
            .zip(&far)
            .map(|(a, b)| f64::from((a.tilt - b.tilt).abs()))
            .fold(0.0, f64::max);
        eprintln!(
            "at {at}: caught {:+.2e}, poured {:+.2e} (relative); force {force:.2e} N ({:.3} % \
             of {force_home:.3} N); tilt {:.2e}° ({:.3} % of {:.2}°)",
            caught / caught_home - 1.0,
            poured / poured_home - 1.0,
            100.0 * force / force_home,
            tilt.to_degrees(),
            100.0 * tilt / tilt_home,
            tilt_home.to_degrees()
        );
        assert!(
            (caught / caught_home - 1.0).abs() < 1e-6,
            "{at}: caught {caught}"
        );
        assert!(
            (poured / poured_home - 1.0).abs() < 1e-6,
            "{at}: poured {poured}"
        );
        assert!(force <= 0.01 * force_home, "{at}: force off by {force} N");
        assert!(tilt <= 0.01 * tilt_home, "{at}: tilt off by {tilt} rad");
    }
}

#[test]
fn without_an_origin_beside_it_a_lab_10_km_out_feels_its_rounding() {
    // The test above is sensitive: with the origin held at zero, poses round to 1 mm there.
    let at = DVec3::new(1e4, 0.0, -5e3);
    let (home, _) = lab(DVec3::ZERO);
    let (rounded, _) = lab_from(at, Some(DVec3::ZERO));
    let force_home = most(&home, |f| f64::from(f.force.length()));
    let force = force_difference(&home, &rounded);
    eprintln!(
        "origin at zero, lab at {at}: force off by {force:.3} N ({:.1} %)",
        100.0 * force / force_home
    );
    assert!(force > 0.1 * force_home, "{force} N");
}
