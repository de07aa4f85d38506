//! Splashes and break-up of falling liquid: thresholds, bounds, conservation, closed meshes,
//! determinism, and the previous behaviour when both are off.

use std::sync::Arc;

use super::*;
use pourkit::container::Cavity;
use pourkit::glam::Quat;
use pourkit::scene::world_droplets;
use pourkit::{BreakUpParams, EnvelopeParams, SplashParams, StepStats};

/// A busy scene: two taps (one toggled), a cup under one of them that is tipped to pour into a
/// beaker, random frame times, spread on (seeded with `params.seed ^ 3`); `each` sees the world
/// after every step.
fn busy_scene(
    params: WorldParams,
    steps: usize,
    mut each: impl FnMut(&World, &StepStats),
) -> World {
    let mut world = World::new(WorldParams {
        spread: 0.1,
        seed: params.seed ^ 3,
        particles_per_ml: 20.0,
        ..params
    })
    .expect("world");
    let a = world
        .add_tap(tap(Vec3::new(0.0, 0.45, 0.0), Vec3::NEG_Y, 0.5, 30e-6))
        .expect("tap");
    world
        .add_tap(tap(
            Vec3::new(-0.3, 0.6, 0.1),
            Vec3::new(1.0, 0.5, 0.0),
            0.8,
            10e-6,
        ))
        .expect("tap");
    let cup = add(
        &mut world,
        Arc::new(Cavity::cup(0.04, 0.1, 48).expect("cup")),
        Vec3::new(0.0, 0.1, 0.0),
        0.0,
    );
    add(
        &mut world,
        Arc::new(Cavity::beaker(0.045, 0.1, 0.008, 48).expect("beaker")),
        Vec3::new(0.2, 0.0, 0.0),
        20e-6,
    );
    for (i, dt) in random_frames(17, steps, 1.0 / 144.0, 1.0 / 30.0)
        .into_iter()
        .enumerate()
    {
        if i % 90 == 45 {
            let open = world.tap(a).expect("tap").params().open;
            world.set_tap_open(a, !open).expect("toggle");
        }
        if i == steps / 2 {
            let tip = Quat::from_rotation_z(-100_f32.to_radians());
            world
                .set_container_pose(cup, Vec3::new(0.12, 0.16, 0.0), tip)
                .expect("pose");
        }
        let stats = world.step(dt).expect("step");
        each(&world, &stats);
    }
    world
}

/// FNV-1a over the bits of everything a read-out shows: segments, key particles, dense
/// particles, containers, the ledger.
fn fingerprint(world: &World) -> u64 {
    let mut h = 0xcbf2_9ce4_8422_2325_u64;
    let mut eat = |x: u64| {
        for b in x.to_le_bytes() {
            h ^= u64::from(b);
            h = h.wrapping_mul(0x0000_0100_0000_01b3);
        }
    };
    let vec = |v: Vec3| v.to_array().map(|c| u64::from(c.to_bits()));
    for s in world.segments() {
        eat(s.id().0);
        for p in s.particles() {
            vec(p.position()).into_iter().for_each(&mut eat);
            vec(p.previous_position()).into_iter().for_each(&mut eat);
            eat(p.volume().to_bits());
        }
    }
    for p in world.dense_particle_positions() {
        vec(p).into_iter().for_each(&mut eat);
    }
    for v in world.dense_particle_volumes() {
        eat(v.to_bits());
    }
    for p in world.droplets() {
        vec(p.position()).into_iter().for_each(&mut eat);
        eat(p.volume().to_bits());
    }
    for (_, c) in world.containers() {
        eat(c.volume().to_bits());
        eat(c.level_height().to_bits());
    }
    let l = world.ledger();
    for x in [l.initial, l.emitted, l.held, l.falling, l.spilled] {
        eat(x.to_bits());
    }
    h
}

fn with(model: FallingModel, splash: SplashParams, break_up: BreakUpParams) -> WorldParams {
    WorldParams {
        model,
        splash,
        break_up,
        ..WorldParams::default()
    }
}

const MODELS: [FallingModel; 2] = [FallingModel::KeyParticles, FallingModel::DenseParticles];

#[test]
fn with_both_off_a_busy_scene_is_what_it_is_with_both_on_but_never_firing_bit_for_bit() {
    // The features, when they do not fire, change nothing: not a bit of any state. (This once
    // compared with fingerprints from the code before splashes; the exact pour of slosh's
    // weir and the exact empty-out of `Total::take` changed pours in the last bits since.)
    for model in MODELS {
        let off = busy_scene(
            with(model, SplashParams::off(), BreakUpParams::off()),
            600,
            |_, _| {},
        );
        let idle = SplashParams {
            threshold_speed: 1e3,
            ..SplashParams::default()
        };
        let never = BreakUpParams {
            length: 1000.0,
            ..BreakUpParams::default()
        };
        let on = busy_scene(with(model, idle, never), 600, |_, s| {
            assert_eq!((s.splashes, s.break_ups, s.droplets), (0, 0, 0));
        });
        assert_eq!(fingerprint(&on), fingerprint(&off), "{model:?}");
        // and the fingerprint sees them when they fire
        let firing = busy_scene(
            with(model, SplashParams::default(), BreakUpParams::default()),
            600,
            |_, _| {},
        );
        assert_ne!(fingerprint(&firing), fingerprint(&off), "{model:?}");
    }
}

#[test]
fn ledger_balances_every_step_with_splashes_and_break_up() {
    for model in MODELS {
        let (mut worst, mut splashes, mut breaks, mut most) = (0.0_f64, 0, 0, 0);
        let world = busy_scene(
            with(model, SplashParams::default(), BreakUpParams::default()),
            1500,
            |w, s| {
                worst = worst.max(w.ledger().relative_imbalance());
                splashes += s.splashes;
                breaks += s.break_ups;
                most = most.max(s.droplets);
                let droplets: f64 = w.droplets().iter().map(|p| p.volume()).sum();
                assert!(droplets <= w.ledger().falling * (1.0 + 1e-12));
            },
        );
        eprintln!(
            "{model:?}: {splashes} splashes, {breaks} break-ups, at most {most} droplets in flight, worst imbalance {worst:e}, {:?}",
            world.ledger()
        );
        assert!(worst < 1e-12, "{model:?}: {worst:e}");
        assert!(splashes > 50, "{model:?}: {splashes} splashes");
        if model == FallingModel::KeyParticles {
            assert!(breaks > 5, "{breaks} break-ups");
        }
    }
}

/// A world with one tap at `height` pointing down at 0.5 m/s, 30 mL/s, D = 1 m (so it makes one
/// key particle per opening), and `seed`.
fn one_tap(model: FallingModel, height: f32, seed: u64) -> (World, pourkit::TapId) {
    let mut world = World::new(WorldParams {
        model,
        join_distance: 1.0,
        seed,
        ..WorldParams::default()
    })
    .expect("world");
    let id = world
        .add_tap(tap(Vec3::new(0.0, height, 0.0), Vec3::NEG_Y, 0.5, 30e-6))
        .expect("tap");
    (world, id)
}

/// Whether a droplet was thrown during the last step: it has not moved yet.
fn thrown_now(p: &pourkit::KeyParticle) -> bool {
    p.previous_position() == p.position()
}

#[test]
fn liquid_splashes_above_the_threshold_speed_and_not_below() {
    for model in MODELS {
        // From 3 cm at 0.3 m/s it lands at 0.85 m/s; from 35 cm at 2.7 m/s.
        for (height, splashes) in [(0.03_f32, false), (0.35, true)] {
            let mut world = World::new(WorldParams {
                model,
                ..WorldParams::default()
            })
            .expect("world");
            world
                .add_tap(tap(Vec3::new(0.0, height, 0.0), Vec3::NEG_Y, 0.3, 30e-6))
                .expect("tap");
            let mut count = 0;
            for _ in 0..120 {
                count += world.step(1.0 / 60.0).expect("step").splashes;
            }
            assert_eq!(count > 0, splashes, "{model:?} from {height} m: {count}");
        }
        // Into held liquid: the droplets start inside the cup, and most fall back into it.
        let mut world = World::new(WorldParams {
            model,
            ..WorldParams::default()
        })
        .expect("world");
        world
            .add_tap(tap(Vec3::new(0.0, 0.4, 0.0), Vec3::NEG_Y, 0.3, 30e-6))
            .expect("tap");
        let cup = add(
            &mut world,
            Arc::new(Cavity::cup(0.04, 0.1, 48).expect("cup")),
            Vec3::ZERO,
            100e-6,
        );
        let mut seen = 0;
        for _ in 0..120 {
            world.step(1.0 / 60.0).expect("step");
            let new: Vec<_> = world.droplets().iter().filter(|p| thrown_now(p)).collect();
            seen += new.len();
            assert!(new.iter().all(|p| p.inside() == Some(cup)), "{model:?}");
        }
        assert!(seen > 0, "{model:?}: the cup's liquid splashed");
        assert_eq!(world.ledger().spilled, 0.0, "{model:?}: all fell back in");
    }
}

#[test]
fn one_impact_throws_droplets_within_the_documented_bounds() {
    let p = SplashParams::default();
    let (height, v0, volume) = (0.5_f64, 0.5_f64, 1e-6_f64);
    let u = (v0 * v0 + 2.0 * 9.81 * height).sqrt();
    // n = f V u / (v_d u_s), rounded at random: 3.17 here, so 3 or 4.
    let mean = p.volume_fraction * volume * u / (p.droplet_volume * f64::from(p.threshold_speed));
    let mut counts = Vec::new();
    for seed in 0..200 {
        let (mut world, id) = one_tap(FallingModel::KeyParticles, height as f32, seed);
        for _ in 0..2 {
            world.step(1.0 / 60.0).expect("step");
        }
        world.set_tap_open(id, false).expect("close");
        let landed = world.segments()[0].particles()[0].volume();
        assert!((landed / volume - 1.0).abs() < 1e-12);
        let stats = loop {
            let stats = world.step(1.0 / 60.0).expect("step");
            if stats.spilled > 0.0 {
                break stats;
            }
        };
        assert_eq!(stats.splashes, 1);
        let thrown = p.volume_fraction * volume;
        assert!((stats.splashed / thrown - 1.0).abs() < 1e-12, "{stats:?}");
        assert!(
            (stats.spilled / (volume - thrown) - 1.0).abs() < 1e-12,
            "{stats:?}"
        );
        let droplets = world.droplets();
        let n = droplets.len();
        assert!((1..=p.max_droplets as usize).contains(&n), "{n} droplets");
        assert!(
            n as f64 >= mean.floor() && n as f64 <= mean.ceil(),
            "{n} vs {mean}"
        );
        for d in droplets {
            assert!((d.volume() / (thrown / n as f64) - 1.0).abs() < 1e-12);
            let v = world.key_particle_velocity(d);
            let speed = f64::from(v.length());
            let s = f64::from(p.speed_fraction) * u;
            assert!(
                speed > 0.5 * s * 0.999 && speed < 1.5 * s * 1.001,
                "{speed} vs {s}"
            );
            let across = v.x.hypot(v.z);
            assert!(v.y > 0.0 && across <= p.cone_slope * v.y * 1.0001, "{v}");
            assert!(
                (d.position().y - 1e-3).abs() < 1e-6,
                "starts just above the ground"
            );
        }
        counts.push(n as f64);
        // The droplets come down again and are spilled: nothing is lost.
        for _ in 0..60 {
            world.step(1.0 / 60.0).expect("step");
        }
        let l = world.ledger();
        assert!(world.droplets().is_empty() && l.falling == 0.0, "{l:?}");
        assert!((l.spilled / l.emitted - 1.0).abs() < 1e-12, "{l:?}");
    }
    let got = counts.iter().sum::<f64>() / counts.len() as f64;
    eprintln!(
        "one 1 mL impact at {u:.2} m/s: {got:.3} droplets on average (closed form {mean:.3}), each {:.2} µL",
        p.volume_fraction * volume / got * 1e9
    );
    assert!((got - mean).abs() < 0.1, "{got} vs {mean}");
}

#[test]
fn dense_particles_splash_the_documented_fraction_whole() {
    let mut world = World::new(WorldParams {
        model: FallingModel::DenseParticles,
        ..WorldParams::default()
    })
    .expect("world");
    world
        .add_tap(tap(Vec3::new(0.0, 0.35, 0.0), Vec3::NEG_Y, 0.3, 30e-6))
        .expect("tap");
    let (mut landed, mut thrown) = (0.0, 0.0);
    let vp = world.params().dense_particle_volume();
    for _ in 0..240 {
        let stats = world.step(1.0 / 60.0).expect("step");
        landed += stats.spilled + stats.splashed;
        thrown += stats.splashed;
        let new: Vec<_> = world.droplets().iter().filter(|p| thrown_now(p)).collect();
        assert!(
            new.iter().all(|d| d.volume() == vp),
            "each droplet is one particle"
        );
        assert_eq!(new.len(), stats.splashes);
    }
    let f = WorldParams::default().splash.volume_fraction;
    eprintln!(
        "dense: {:.4} of the landed volume splashed (f = {f})",
        thrown / landed
    );
    assert!(
        (thrown / landed / f - 1.0).abs() < 0.15,
        "{thrown} of {landed}"
    );
}

#[test]
fn droplet_meshes_are_closed_and_hold_their_volume() {
    for model in MODELS {
        let (mut world, _) = one_tap(model, 0.35, 1);
        let mut checked = 0;
        for _ in 0..90 {
            world.step(1.0 / 60.0).expect("step");
            if world.droplets().is_empty() {
                continue;
            }
            let mesh = world_droplets(&world, &EnvelopeParams::default());
            assert!(mesh.is_closed(), "{model:?}");
            let want: f64 = world.droplets().iter().map(|p| p.volume()).sum();
            let ratio = mesh.enclosed_volume() / want;
            assert!((ratio - 1.0).abs() < 0.02, "{model:?}: {ratio}");
            checked += 1;
        }
        assert!(checked > 10, "{model:?}: {checked}");
    }
}

#[test]
fn a_stream_cut_from_its_tap_breaks_into_drops_that_hold_its_volume() {
    let run = |break_up: BreakUpParams| {
        let mut world = World::new(WorldParams {
            break_up,
            ..WorldParams::default()
        })
        .expect("world");
        let id = world
            .add_tap(tap(Vec3::new(0.0, 2.0, 0.0), Vec3::NEG_Y, 0.5, 30e-6))
            .expect("tap");
        for _ in 0..25 {
            world.step(1.0 / 60.0).expect("step");
        }
        assert_eq!(world.segments().len(), 1, "a fed stream stays whole");
        world.set_tap_open(id, false).expect("close");
        let stats = world.step(1.0 / 60.0).expect("step");
        (world, stats)
    };
    let (whole, _) = run(BreakUpParams::off());
    let (broken, stats) = run(BreakUpParams::default());
    let pieces = broken.segments().len();
    eprintln!(
        "a 25-frame stream cut from its tap: {} key particles, {pieces} pieces ({} drops of one)",
        whole.key_particle_count(),
        broken
            .segments()
            .iter()
            .filter(|s| s.particles().len() == 1)
            .count()
    );
    assert_eq!(whole.segments().len(), 1);
    assert!(pieces >= 3, "{pieces} pieces");
    assert_eq!(stats.break_ups, pieces - 1);
    // The same key particles, regrouped: the ledger does not move.
    let key = |w: &World| {
        let mut all: Vec<(u32, u64)> = w
            .segments()
            .iter()
            .flat_map(|s| s.particles())
            .map(|p| (p.position().y.to_bits(), p.volume().to_bits()))
            .collect();
        all.sort_unstable();
        all
    };
    assert_eq!(key(&whole), key(&broken));
    let (a, b) = (whole.ledger(), broken.ledger());
    assert!(
        (a.falling / b.falling - 1.0).abs() < 1e-15,
        "{a:?} vs {b:?}"
    );
    assert!(b.relative_imbalance() < 1e-12);
    // What is left whole does not stretch past the break-up length: 2π d³ ≤ k² (V_a + V_b).
    let k = f64::from(BreakUpParams::default().length);
    for s in broken.segments() {
        for w in s.particles().windows(2) {
            let d = f64::from(w[0].position().distance(w[1].position()));
            let v = w[0].volume() + w[1].volume();
            assert!(2.0 * std::f64::consts::PI * d.powi(3) <= k * k * v);
        }
    }
}

#[test]
fn the_same_seed_gives_the_same_splashes_and_another_seed_others() {
    for model in MODELS {
        let run = |seed| {
            busy_scene(
                WorldParams {
                    model,
                    seed,
                    ..WorldParams::default()
                },
                400,
                |_, _| {},
            )
        };
        let (a, b) = (run(0), run(0));
        assert!(a == b, "{model:?}");
        assert_eq!(fingerprint(&a), fingerprint(&b));
        let other = run(1);
        assert_ne!(fingerprint(&a), fingerprint(&other), "{model:?}");
    }
}

#[test]
fn bad_splash_and_break_up_parameters_are_refused_by_name() {
    let splash = |f: fn(&mut SplashParams)| {
        let mut p = SplashParams::default();
        f(&mut p);
        WorldParams {
            splash: p,
            ..WorldParams::default()
        }
    };
    let cases: Vec<(WorldParams, &str)> = vec![
        (
            splash(|p| p.threshold_speed = 0.0),
            "splash_threshold_speed",
        ),
        (
            splash(|p| p.threshold_speed = f32::NAN),
            "splash_threshold_speed",
        ),
        (
            splash(|p| p.volume_fraction = -0.1),
            "splash_volume_fraction",
        ),
        (
            splash(|p| p.volume_fraction = 0.6),
            "splash_volume_fraction",
        ),
        (splash(|p| p.droplet_volume = 0.0), "splash_droplet_volume"),
        (splash(|p| p.max_droplets = 0), "splash_max_droplets"),
        (splash(|p| p.max_droplets = 65), "splash_max_droplets"),
        (splash(|p| p.speed_fraction = -1.0), "splash_speed_fraction"),
        (
            splash(|p| p.cone_slope = f32::INFINITY),
            "splash_cone_slope",
        ),
        (
            WorldParams {
                break_up: BreakUpParams {
                    length: 0.5,
                    ..BreakUpParams::default()
                },
                ..WorldParams::default()
            },
            "break_up_length",
        ),
    ];
    for (params, name) in cases {
        let e = World::new(params).expect_err(name);
        assert!(e.to_string().starts_with(name), "{name}: {e}");
    }
}
