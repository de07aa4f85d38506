//! The envelope of falling liquid against closed forms (issue 13, "Falling liquid as continuous
//! volume"): a tap 1 m up throwing `Q` sideways at `v0`, whose every parcel is on the parabola
//! `x(T) = x0 + v0 T + g T²/2` (T the time since it left), run until its stream is steady
//! (landed on the ground) and meshed as a world draws it ([`world_envelopes`]).
//!
//! - **Radius**: each ring of the tube (the rounded head cap left out: it closes the tube to a
//!   point by design) against continuity `r = sqrt(Q / (π |v0 + g T|))` at the parcel nearest
//!   the ring's centre, within 3 % for D (WorldParams.join_distance) from 0.5 to 8 cm at
//!   30–144 Hz, the outlet's ring and the head's included. A ring's radius is that of the
//!   circle of its polygon's area, `S/2 R² sin(2π/S) = π r²` with `R` its vertices' distance
//!   from its centre.
//! - **Centre line**: each ring's centre (the mean of its vertices) within 0.1 mm of the
//!   parabola at D = 2 cm.
//! - **Volume**: each envelope's enclosed volume within 0.5 % of its segment's key particles'
//!   volume, and all the falling liquid's meshes (streams and droplets) within 0.5 % of the
//!   ledger's falling volume, while the stream is still falling and once it has landed.

use core::f64::consts::PI;

use pourkit::glam::Vec3;
use pourkit::scene::{world_droplets, world_envelopes};
use pourkit::{EnvelopeParams, MeshBuffers, World, WorldParams};

use super::tap;

/// The tap: height, m.
const Y0: f64 = 1.0;
/// Exit speed along +x, m/s.
const V0: f64 = 0.5;
/// Flow rate, m³/s.
const Q: f64 = 30e-6;
/// Gravity, m/s² (along -y).
const G: f64 = 9.81;

const JOIN_DISTANCES: [f32; 5] = [0.005, 0.01, 0.02, 0.04, 0.08];
const RATES: [f64; 4] = [30.0, 60.0, 90.0, 144.0];

/// The tap's world at D = `join_distance`, stepped at `rate` Hz for `seconds`.
fn tap_world(join_distance: f32, rate: f64, seconds: f64) -> World {
    let mut world = World::new(WorldParams {
        join_distance,
        ..WorldParams::default()
    })
    .expect("valid params");
    world
        .add_tap(tap(Vec3::new(0.0, Y0 as f32, 0.0), Vec3::X, V0 as f32, Q))
        .expect("valid tap");
    let steps = (seconds * rate).round() as usize;
    for _ in 0..steps {
        world.step(1.0 / rate).expect("valid step");
    }
    world
}

/// Where the parcel that left `t` seconds ago is, m.
fn parabola(t: f64) -> [f64; 3] {
    [V0 * t, Y0 - 0.5 * G * t * t, 0.0]
}

/// The time since leaving of the parcel nearest `p`, and its distance, m: a coarse scan over
/// the first second of flight, then golden-section search around the best sample.
fn nearest(p: [f64; 3]) -> (f64, f64) {
    let distance = |t: f64| {
        let x = parabola(t);
        ((x[0] - p[0]).powi(2) + (x[1] - p[1]).powi(2) + (x[2] - p[2]).powi(2)).sqrt()
    };
    let samples = 4000;
    let span = 1.0;
    let best = (0..=samples)
        .map(|i| span * i as f64 / samples as f64)
        .min_by(|a, b| distance(*a).total_cmp(&distance(*b)))
        .expect("samples");
    let (mut lo, mut hi) = (
        (best - span / samples as f64).max(0.0),
        best + span / samples as f64,
    );
    let phi = 0.5 * (5.0_f64.sqrt() - 1.0);
    for _ in 0..100 {
        let (a, b) = (hi - phi * (hi - lo), lo + phi * (hi - lo));
        if distance(a) < distance(b) {
            hi = b;
        } else {
            lo = a;
        }
    }
    let t = 0.5 * (lo + hi);
    (t, distance(t))
}

/// One ring of a tube mesh: its centre and the radius of the circle of its polygon's area.
struct MeasuredRing {
    centre: [f64; 3],
    radius: f64,
}

/// The rings of an envelope mesh (head pole, `sides` vertices a ring, tail pole), head first.
fn rings(mesh: &MeshBuffers, sides: usize) -> Vec<MeasuredRing> {
    let count = (mesh.positions.len() - 2) / sides;
    (0..count)
        .map(|r| {
            let ring = &mesh.positions[1 + r * sides..1 + (r + 1) * sides];
            let mut centre = [0.0; 3];
            for p in ring {
                for (c, x) in centre.iter_mut().zip(p.to_array()) {
                    *c += f64::from(x) / sides as f64;
                }
            }
            let vertex_radius = ring
                .iter()
                .map(|p| {
                    let d: f64 = (0..3).map(|i| (f64::from(p[i]) - centre[i]).powi(2)).sum();
                    d.sqrt()
                })
                .sum::<f64>()
                / sides as f64;
            let s = sides as f64;
            let area = 0.5 * s * vertex_radius * vertex_radius * (2.0 * PI / s).sin();
            MeasuredRing {
                centre,
                radius: (area / PI).sqrt(),
            }
        })
        .collect()
}

/// The tap's one segment meshed with the default parameters: its tube's rings (the head cap's
/// rings left out; the stream hangs from the tap, so it has no tail cap).
fn tube_rings(world: &World) -> Vec<MeasuredRing> {
    let params = EnvelopeParams::default();
    let meshes = world_envelopes(world, &params);
    assert_eq!(meshes.len(), 1, "one stream");
    let mut rings = rings(&meshes[0].1, params.sides as usize);
    rings.drain(..params.cap_rings as usize);
    rings
}

#[test]
fn radius_follows_continuity_along_the_whole_stream() {
    let mut worst_all = 0.0_f64;
    for d in JOIN_DISTANCES {
        for rate in RATES {
            let world = tap_world(d, rate, 1.0);
            let key_particles = world.segments()[0].particles().len();
            let rings = tube_rings(&world);
            let (mut worst, mut at) = (0.0_f64, 0.0);
            let errors: Vec<f64> = rings
                .iter()
                .map(|ring| {
                    let (t, _) = nearest(ring.centre);
                    let speed = (V0 * V0 + (G * t).powi(2)).sqrt();
                    let want = (Q / (PI * speed)).sqrt();
                    let error = ring.radius / want - 1.0;
                    if error.abs() > worst {
                        (worst, at) = (error.abs(), Y0 - ring.centre[1]);
                    }
                    error
                })
                .collect();
            let (head, outlet) = (errors[0], errors[errors.len() - 1]);
            eprintln!(
                "D {:.1} cm, {rate} Hz: {key_particles} key particles, {} rings: worst radius error {worst:.2e} ({at:.3} m down), head {head:+.2e}, outlet {outlet:+.2e}",
                d * 100.0,
                rings.len()
            );
            assert!(worst < 0.03, "D {d}, {rate} Hz: {worst} at {at} m down");
            worst_all = worst_all.max(worst);
        }
    }
    eprintln!("worst radius error against continuity over every D and rate: {worst_all:.2e}");
}

#[test]
fn centre_line_follows_the_ballistic_path() {
    for d in JOIN_DISTANCES {
        let mut worst_over_rates = 0.0_f64;
        for rate in RATES {
            let world = tap_world(d, rate, 1.0);
            let worst = tube_rings(&world)
                .iter()
                .map(|ring| nearest(ring.centre).1)
                .fold(0.0_f64, f64::max);
            worst_over_rates = worst_over_rates.max(worst);
            if d == 0.02 {
                eprintln!(
                    "D 2 cm, {rate} Hz: ring centres within {:.2e} m of the parabola",
                    worst
                );
                assert!(worst <= 1e-4, "{rate} Hz: {worst} m");
            }
        }
        eprintln!(
            "D {:.1} cm: ring centres within {worst_over_rates:.2e} m of the parabola at 30-144 Hz",
            d * 100.0
        );
    }
}

#[test]
fn envelopes_hold_the_falling_volume() {
    let mut worst = 0.0_f64;
    for d in JOIN_DISTANCES {
        for rate in RATES {
            // Still falling (the front has not reached the ground), and steady.
            for seconds in [0.1, 0.3, 1.0] {
                let world = tap_world(d, rate, seconds);
                for rings_between in [4, 0] {
                    let params = EnvelopeParams {
                        rings_between,
                        ..EnvelopeParams::default()
                    };
                    let meshes = world_envelopes(&world, &params);
                    let mut drawn = 0.0;
                    for ((id, mesh), segment) in meshes.iter().zip(world.segments()) {
                        assert_eq!(*id, segment.id());
                        assert!(mesh.is_closed());
                        let want: f64 = segment.particles().iter().map(|p| p.volume()).sum();
                        let ratio = mesh.enclosed_volume() / want;
                        worst = worst.max((ratio - 1.0).abs());
                        assert!(
                            (ratio - 1.0).abs() < 0.005,
                            "D {d}, {rate} Hz, {seconds} s, rings_between {rings_between}: {ratio}"
                        );
                        drawn += mesh.enclosed_volume();
                    }
                    drawn += world_droplets(&world, &params).enclosed_volume();
                    let falling = world.ledger().falling;
                    let ratio = drawn / falling;
                    worst = worst.max((ratio - 1.0).abs());
                    assert!(
                        (ratio - 1.0).abs() < 0.005,
                        "D {d}, {rate} Hz, {seconds} s, rings_between {rings_between}: all meshes / ledger {ratio}"
                    );
                }
            }
        }
    }
    eprintln!("enclosed volume against the falling volume: worst |ratio - 1| {worst:.2e}");
}

/// A cup 1 m up tipped over in 2 s pours from its lip, whose position, flux and exit speed
/// change from frame to frame: at 30, 60 and 144 Hz, smooth and straight, each stream's
/// envelope stays closed and holds its key particles' volume within 0.5 % (every segment of two
/// key particles or more, each frame for 3 s).
#[test]
fn a_pour_from_a_tipping_cup_holds_its_volume() {
    use pourkit::container::Cavity;
    use pourkit::glam::Quat;
    let (mut worst, mut measured) = (0.0_f64, 0);
    for rate in [30.0, 60.0, 144.0] {
        let mut world = World::new(WorldParams::default()).expect("valid params");
        let cup = std::sync::Arc::new(Cavity::cup(0.04, 0.1, 64).expect("cup"));
        let at = Vec3::new(0.0, 1.0, 0.0);
        let id = super::add(&mut world, cup, at, 300e-6);
        for frame in 0..(3.0 * rate) as usize {
            let angle = (frame as f32 / (2.0 * rate as f32)).min(1.0) * 1.9;
            world
                .set_container_pose(id, at, Quat::from_rotation_z(angle))
                .expect("pose");
            world.step(1.0 / rate).expect("step");
            for rings_between in [4, 0] {
                let params = EnvelopeParams {
                    rings_between,
                    ..EnvelopeParams::default()
                };
                let meshes = world_envelopes(&world, &params);
                for ((_, mesh), segment) in meshes.iter().zip(world.segments()) {
                    let what = format!("{rate} Hz, frame {frame}, rings_between {rings_between}");
                    assert!(mesh.is_closed(), "{what}");
                    if segment.particles().len() < 2 {
                        continue;
                    }
                    let want: f64 = segment.particles().iter().map(|p| p.volume()).sum();
                    let ratio = mesh.enclosed_volume() / want;
                    worst = worst.max((ratio - 1.0).abs());
                    measured += 1;
                    assert!((ratio - 1.0).abs() < 0.005, "{what}: {ratio}");
                }
            }
        }
    }
    eprintln!("tipping cup: {measured} envelopes, worst |enclosed / key volume - 1| {worst:.2e}");
    assert!(measured > 100, "{measured} envelopes measured");
}

/// Issue 18, the join at the lip: a cup tipped 70° pours over its lip, where the stream leaves
/// as a sheet, not a round tube. Each frame from 1.5 s to 2.5 s, the envelope's ring at the lip
/// (its outlet's): its lowest point (along the opening's normal, out of the cup) within 1.5 mm
/// of the rim's plane, where a round tube of continuity's radius sinks by most of its radius;
/// its width along the crest within 15 % of the wetted crest's, the chord where the held
/// surface (its plane, from the container) meets the rim polygon; its area continuity's
/// `Q / v = π r²` (the outlet's radius) within 0.5 %.
#[test]
fn the_stream_leaves_a_tipped_cup_as_a_sheet_on_the_rim() {
    use pourkit::container::Cavity;
    use pourkit::envelope::{Outlet, segment_envelopes};
    use pourkit::glam::Quat;
    let rate = 60.0;
    let mut world = World::new(WorldParams::default()).expect("valid params");
    let cup = std::sync::Arc::new(Cavity::cup(0.04, 0.1, 64).expect("cup"));
    let at = Vec3::new(0.0, 1.0, 0.0);
    let id = super::add(&mut world, cup, at, 300e-6);
    let params = EnvelopeParams::default();
    let sides = params.sides as usize;
    let (mut measured, mut worst) = (0, (0.0_f32, 0.0_f32, 0.0_f64));
    for frame in 0..(2.5 * rate) as usize {
        let angle = (frame as f32 / rate as f32).min(1.0) * 70f32.to_radians();
        world
            .set_container_pose(id, at, Quat::from_rotation_z(angle))
            .expect("pose");
        world.step(1.0 / rate).expect("step");
        if (frame as f64) < 1.5 * rate {
            continue;
        }
        let c = world.container(id).expect("cup");
        let rim: Vec<Vec3> = c.rim_in_world().collect();
        let (_, normal) = c.cavity().opening_plane();
        let normal = c.pose().vector_in_world(normal);
        let rim_at = rim[0];
        // The wetted crest: where the held surface's plane crosses the rim polygon.
        let (s0, sn) = (c.surface_centre_in_world(), c.surface_normal_in_world());
        let below = |p: Vec3| (p - s0).dot(sn);
        let crossings: Vec<Vec3> = (0..rim.len())
            .filter_map(|i| {
                let (a, b) = (rim[i], rim[(i + 1) % rim.len()]);
                let (ha, hb) = (below(a), below(b));
                ((ha < 0.0) != (hb < 0.0)).then(|| a.lerp(b, ha / (ha - hb)))
            })
            .collect();
        let [from, to] = crossings[..] else {
            panic!(
                "frame {frame}: the surface crosses the rim {} times",
                crossings.len()
            );
        };
        let crest = to - from;
        let outlets = world.outlets_for_meshes();
        let Some((segment, outlet)) = outlets.iter().find(|(_, o)| o.sheet.is_some()) else {
            panic!("frame {frame}: no outlet hands a sheet");
        };
        let segments: Vec<_> = world
            .segments()
            .iter()
            .filter(|s| s.id() == *segment)
            .cloned()
            .collect();
        let velocity = |p: &pourkit::KeyParticle| world.key_particle_velocity(p);
        let round = Outlet {
            sheet: None,
            ..*outlet
        };
        let lip_ring = |outlet: &Outlet| {
            let meshes = segment_envelopes(&segments, &[(*segment, *outlet)], velocity, &params);
            let mesh = &meshes[0].1;
            let n = mesh.positions.len();
            mesh.positions[n - 1 - sides..n - 1].to_vec()
        };
        let lowest = |ring: &[Vec3]| {
            ring.iter()
                .map(|p| (*p - rim_at).dot(normal))
                .fold(f32::INFINITY, f32::min)
        };
        let (sheet, tube) = (lip_ring(outlet), lip_ring(&round));
        let along = crest.normalize();
        let (lo, hi) = sheet
            .iter()
            .fold((f32::INFINITY, f32::NEG_INFINITY), |(lo, hi), p| {
                (lo.min(p.dot(along)), hi.max(p.dot(along)))
            });
        let width = (hi - lo) / crest.length();
        let centre = sheet.iter().copied().sum::<Vec3>() / sides as f32;
        let area: f32 = (0..sides)
            .map(|i| (sheet[i] - centre).cross(sheet[(i + 1) % sides] - centre))
            .sum::<Vec3>()
            .length()
            / 2.0;
        let area = f64::from(area) / (PI * f64::from(outlet.radius).powi(2));
        if frame % 15 == 0 {
            eprintln!(
                "frame {frame}: stream radius {:.1} mm, crest {:.1} mm, head {:.1} mm; lip ring's lowest point {:+.2} mm off the rim's plane (round: {:+.2} mm), width / crest {width:.3}, area / (Q/v) {area:.4}",
                outlet.radius * 1e3,
                crest.length() * 1e3,
                outlet.sheet.map_or(0.0, |s| s.head) * 1e3,
                lowest(&sheet) * 1e3,
                lowest(&tube) * 1e3,
            );
        }
        worst = (
            worst.0.max(lowest(&sheet).abs()),
            worst.1.max((width - 1.0).abs()),
            worst.2.max((area - 1.0).abs()),
        );
        measured += 1;
    }
    eprintln!(
        "sheet at the lip, {measured} frames: worst |lowest point - rim plane| {:.2} mm, |width / crest - 1| {:.3}, |area / (Q/v) - 1| {:.1e}",
        worst.0 * 1e3,
        worst.1,
        worst.2
    );
    assert!(measured > 30, "{measured}");
    assert!(worst.0 < 1.5e-3, "{:?}", worst);
    assert!(worst.1 < 0.15, "{:?}", worst);
    assert!(worst.2 < 0.005, "{:?}", worst);
}
