//! Held liquid in motion: the slosh's natural frequency against ω² = g k tanh(k h), the same
//! response at 30, 60 and 144 Hz, an hour of random shaking, the swirl's dip against Newton's
//! bucket (ω² R² / 4g), volume kept under the moving surface, and the haptic read-outs.

use std::f64::consts::PI;
use std::sync::Arc;

use super::*;
use pourkit::container::{Cavity, slosh};
use pourkit::glam::Quat;
use pourkit::meshing::container_liquid;
use pourkit::{ContainerId, LiquidParams};

const R: f32 = 0.04;
const H: f32 = 0.1;
const GRAVITY: f64 = 9.81;

fn cup(segments: u32) -> Arc<Cavity> {
    Arc::new(Cavity::cup(R, H, segments).expect("cup"))
}

fn world_with(liquid: LiquidParams) -> World {
    World::new(WorldParams {
        liquid,
        ..WorldParams::default()
    })
    .expect("world")
}

/// The volume that fills `cavity` upright to depth `h`, m³.
fn filled_to(cavity: &Cavity, h: f64) -> f64 {
    cavity.solid().volume_below(Vec3::Y, h)
}

/// Minimum-jerk blend from 0 to 1 over `[0, 1]`.
fn smooth(s: f64) -> f64 {
    let s = s.clamp(0.0, 1.0);
    s * s * s * (10.0 - 15.0 * s + 6.0 * s * s)
}

fn step(world: &mut World, dt: f64) {
    world.step(dt).expect("step");
    let l = world.ledger();
    assert!(l.relative_imbalance() < 1e-12, "{l:?}");
}

/// The natural frequency of a cylinder's first mode, the closed form.
fn cylinder_omega(r: f64, h: f64) -> f64 {
    let k = 1.841_183_8 / r;
    (GRAVITY * k * (k * h).tanh()).sqrt()
}

/// Upward zero crossings of a sampled signal, by linear interpolation, s.
fn upward_crossings(samples: &[(f64, f64)]) -> Vec<f64> {
    samples
        .windows(2)
        .filter(|w| w[0].1 < 0.0 && w[1].1 >= 0.0)
        .map(|w| w[0].0 + (w[1].0 - w[0].0) * (-w[0].1 / (w[1].1 - w[0].1)))
        .collect()
}

#[test]
fn free_slosh_of_a_cylinder_rings_at_the_closed_form_frequency() {
    let cavity = cup(128);
    let dt = 1.0 / 144.0;
    for h in [0.01, 0.03, 0.05, 0.09] {
        let mut world = world_with(LiquidParams::default());
        let at = Vec3::new(0.0, 0.5, 0.0);
        let id = add(&mut world, cavity.clone(), at, filled_to(&cavity, h));
        // A 1 mm push over 80 ms, then still: the surface rings freely.
        let mut samples = Vec::new();
        while world.time() < 6.0 {
            let t = world.time() + dt;
            let x = 0.001 * smooth(t / 0.08);
            world
                .set_container_pose(id, at + Vec3::new(x as f32, 0.0, 0.0), Quat::IDENTITY)
                .expect("pose");
            step(&mut world, dt);
            let c = world.container(id).expect("cup");
            samples.push((world.time(), f64::from(c.slosh_slope().x)));
        }
        let crossings = upward_crossings(&samples[(0.2 / dt) as usize..]);
        let periods = crossings.len() - 1;
        let period = (crossings[periods] - crossings[0]) / periods as f64;
        let measured = 2.0 * PI / period;
        // The damped oscillator rings at ω √(1 − ζ²); ζ = 0.02 moves it by 0.02 %.
        let want = cylinder_omega(f64::from(R), h);
        let error = measured / want - 1.0;
        eprintln!(
            "h = {h} m: {measured:.4} rad/s measured over {periods} periods, closed form \
             {want:.4} rad/s: {:+.3} %",
            100.0 * error
        );
        assert!(error.abs() < 0.01, "h = {h}: {measured} vs {want}");
        let c = world.container(id).expect("cup");
        assert!((c.slosh_frequency(GRAVITY) / want - 1.0).abs() < 0.01);
        let most = samples.iter().map(|s| s.1.abs()).fold(0.0, f64::max);
        assert!(most > 1e-3 && most < slosh::MAX_SLOPE, "h = {h}: {most}");
    }
}

/// A hand shaking a cup along x and z for 6 s (sub-hertz to 2 Hz, up to 1.5 cm) then holding
/// it still, as a 1 kHz track.
fn shaking_track(at: Vec3) -> Vec<[f64; 8]> {
    (0..=10_000)
        .map(|i| {
            let t = f64::from(i) / 1000.0;
            let envelope = smooth(t / 1.0) * (1.0 - smooth((t - 5.0) / 1.0));
            let x = envelope
                * (0.012 * (2.0 * PI * 1.3 * t).sin() + 0.004 * (2.0 * PI * 0.6 * t).cos());
            let z = envelope * 0.006 * (2.0 * PI * 1.9 * t + 0.4).sin();
            let p = at.to_array().map(f64::from);
            [t, p[0] + x, p[1], p[2] + z, 0.0, 0.0, 0.0, 1.0]
        })
        .collect()
}

#[test]
fn the_same_shaking_sloshes_the_same_at_30_60_and_144_hz() {
    let cavity = cup(64);
    let at = Vec3::new(0.0, 0.5, 0.0);
    let track = shaking_track(at);
    // Sampled every 1/6 s, a time that all three frame rates step on.
    let run = |rate: u32| -> Vec<[f64; 2]> {
        let mut world = world_with(LiquidParams::default());
        let id = add(&mut world, cavity.clone(), at, filled_to(&cavity, 0.05));
        world.feed_container_track(id, &track).expect("track");
        let mut samples = Vec::new();
        for frame in 1..=10 * rate {
            step(&mut world, 1.0 / f64::from(rate));
            if frame % (rate / 6) == 0 {
                let s = world.container(id).expect("cup").slosh_slope();
                samples.push([f64::from(s.x), f64::from(s.z)]);
            }
        }
        samples
    };
    let runs = [30, 60, 144].map(run);
    let amplitude = |r: &[[f64; 2]]| r.iter().map(|s| s[0].hypot(s[1])).fold(0.0, f64::max);
    let reference = amplitude(&runs[2]);
    assert!(reference > 0.02, "it sloshes: {reference}");
    for (rate, r) in [30, 60].iter().zip(&runs) {
        let a = amplitude(r);
        let worst = r
            .iter()
            .zip(&runs[2])
            .map(|(p, q)| (p[0] - q[0]).hypot(p[1] - q[1]))
            .fold(0.0, f64::max);
        eprintln!(
            "{rate} Hz: amplitude {a:.5} vs {reference:.5} at 144 Hz ({:+.3} %), worst \
             difference {:.3} % of it",
            100.0 * (a / reference - 1.0),
            100.0 * worst / reference
        );
        assert!(
            (a / reference - 1.0).abs() < 0.01,
            "{rate} Hz: {a} vs {reference}"
        );
        assert!(worst < 0.01 * reference, "{rate} Hz: differs by {worst}");
    }
}

#[test]
fn an_hour_of_random_shaking_does_not_grow() {
    use rand::{Rng, SeedableRng};
    let mut rng = rand_pcg::Pcg64Mcg::seed_from_u64(7);
    let cavity = cup(32);
    let at = Vec3::new(0.0, 0.5, 0.0);
    let mut world = world_with(LiquidParams::default());
    let volume = filled_to(&cavity, 0.04);
    let id = add(&mut world, cavity, at, volume);
    // Eight random tones from 0.2 to 8 Hz per axis (x, z, and a tilt of a few degrees), each
    // accelerating by 0.03 m/s², and a tracker's jitter of 0.05 mm on every frame.
    let tones: Vec<(f64, f64, usize)> = (0..24)
        .map(|i| {
            (
                rng.random_range(0.2..8.0),
                rng.random_range(0.0..2.0 * PI),
                i % 3,
            )
        })
        .collect();
    let dt = 1.0 / 60.0;
    let blocks = 6;
    let per_block = (600.0 / dt) as usize;
    let mut most = vec![0.0_f64; blocks];
    for block in &mut most {
        for _ in 0..per_block {
            let t = world.time() + dt;
            // Faded in over 2 s, so the first ten minutes are shaken as the last.
            let mut offset = [0.0_f64; 3];
            for &(f, phase, axis) in &tones {
                let w = 2.0 * PI * f;
                offset[axis] += smooth(t / 2.0) * 0.03 / (w * w) * (w * t + phase).sin();
            }
            let jitter = Vec3::from_array([0, 1, 2].map(|_| rng.random_range(-5e-5..5e-5)));
            let p = at + Vec3::new(offset[0] as f32, 0.0, offset[2] as f32) + jitter;
            let tilt = Quat::from_rotation_z((400.0 * offset[1]).to_radians() as f32);
            world.set_container_pose(id, p, tilt).expect("pose");
            step(&mut world, dt);
            let c = world.container(id).expect("cup");
            let s = c.slosh_slope().length();
            let rate = c.slosh_slope_rate().length() / c.slosh_frequency(GRAVITY) as f32;
            assert!(s.is_finite() && rate.is_finite());
            *block = block.max(f64::from(s.hypot(rate)));
        }
    }
    eprintln!("an hour of shaking: largest slosh per 10 minutes {most:.4?}");
    assert!(most[0] > 0.01, "it sloshes");
    assert!(
        most.iter().all(|&m| m < 0.8 * slosh::MAX_SLOPE),
        "never near the clamp, so the linear oscillator itself stays bounded"
    );
    let first = most[0];
    assert!(
        most.iter().all(|&m| m < 1.25 * first),
        "no growth: {most:?}"
    );
    let held = world.container(id).expect("cup").volume();
    assert!(
        (held - volume).abs() < 1e-12 * volume,
        "nothing spilled: {held} vs {volume}"
    );
    assert!((world.time() - 3600.0).abs() < 1e-6);
}

/// A cup nearly full (5 mm below its rim) carried 5 cm along x in 0.4 s, then held.
fn carried_nearly_full_cup(liquid: LiquidParams) -> (World, ContainerId, f64) {
    let cavity = cup(64);
    let mut world = world_with(liquid);
    let at = Vec3::new(0.0, 0.5, 0.0);
    let volume = filled_to(&cavity, f64::from(H) - 0.005);
    let id = add(&mut world, cavity, at, volume);
    let dt = 1.0 / 60.0;
    while world.time() < 3.0 {
        let x = 0.05 * smooth((world.time() + dt) / 0.4);
        world
            .set_container_pose(id, at + Vec3::new(x as f32, 0.0, 0.0), Quat::IDENTITY)
            .expect("pose");
        step(&mut world, dt);
    }
    (world, id, volume)
}

#[test]
fn a_sloshing_cup_spills_over_its_lip_sooner() {
    let still = LiquidParams {
        slosh: false,
        ..LiquidParams::default()
    };
    let (world, id, volume) = carried_nearly_full_cup(still);
    assert_eq!(world.container(id).expect("cup").volume(), volume);
    let (world, id, volume) = carried_nearly_full_cup(LiquidParams::default());
    let held = world.container(id).expect("cup").volume();
    let l = world.ledger();
    eprintln!(
        "carried 5 cm: {:.2} mL spilled over the lip",
        (volume - held) * 1e6
    );
    assert!(
        held < volume - 1e-7,
        "sloshing, it spills: {held} vs {volume}"
    );
    assert!(l.falling + l.spilled > 1e-7, "{l:?}");
}

/// The held volume, the volume under the surface's plane and the liquid mesh's agree.
fn volumes_agree(world: &World, id: ContainerId) -> f64 {
    let c = world.container(id).expect("cup");
    let held = c.volume();
    let plane = c
        .cavity()
        .solid()
        .volume_below(c.surface_normal(), c.level().offset);
    assert!((plane - held).abs() <= 1e-12 * held, "{plane} vs {held}");
    let mesh = container_liquid(c, 0.005);
    assert!(mesh.is_closed());
    let error = (mesh.enclosed_volume() - held).abs() / held;
    assert!(
        error < 1e-6,
        "mesh {} vs held {held}",
        mesh.enclosed_volume()
    );
    error
}

#[test]
fn the_volume_under_a_sloshing_swirling_surface_is_the_held_volume() {
    let cavity = cup(64);
    let liquid = LiquidParams {
        spin_up_time: 0.5,
        ..LiquidParams::default()
    };
    let mut world = world_with(liquid);
    let at = Vec3::new(0.0, 0.5, 0.0);
    let id = add(&mut world, cavity.clone(), at, filled_to(&cavity, 0.05));
    let dt = 1.0 / 60.0;
    let mut worst: f64 = 0.0;
    let (mut sloshed, mut swirled) = (0.0_f32, 0.0_f64);
    for frame in 1..=240 {
        let t = world.time() + dt;
        // Spun up to 7 rad/s about its axis, swung along x, and tipped up to 20°.
        let spin = Quat::from_rotation_y((7.0 * (t - 1.0 + (-t).exp())) as f32);
        let tip = Quat::from_rotation_z((20.0 * smooth(t / 3.0)).to_radians() as f32);
        let x = 0.02 * (2.0 * PI * 1.5 * t).sin() * smooth(t / 0.5);
        world
            .set_container_pose(id, at + Vec3::new(x as f32, 0.0, 0.0), tip * spin)
            .expect("pose");
        step(&mut world, dt);
        let c = world.container(id).expect("cup");
        sloshed = sloshed.max(c.slosh_slope().length());
        swirled = swirled.max(c.swirl_rate().abs());
        if frame % 20 == 0 {
            worst = worst.max(volumes_agree(&world, id));
            assert!(c.surface().swirl.is_some() || t < 0.5, "t = {t}: it swirls");
        }
    }
    eprintln!(
        "sloshing (slope up to {sloshed:.3}) and swirling (up to {swirled:.2} rad/s): mesh \
         volume off by {worst:.1e} of the held volume at worst"
    );
    assert!(sloshed > 0.02 && swirled > 3.0);
}

#[test]
fn a_spun_cup_dips_its_surface_as_newtons_bucket() {
    let cavity = cup(128);
    let tau = 0.5;
    let liquid = LiquidParams {
        spin_up_time: tau,
        ..LiquidParams::default()
    };
    let mut world = world_with(liquid);
    let at = Vec3::new(0.0, 0.5, 0.0);
    let h = 0.05;
    let id = add(&mut world, cavity.clone(), at, filled_to(&cavity, h));
    let (omega, dt) = (8.0_f64, 1.0 / 60.0);
    while world.time() < 12.0 * tau - 1e-9 {
        let turn = Quat::from_rotation_y((omega * (world.time() + dt)) as f32);
        world.set_container_pose(id, at, turn).expect("pose");
        step(&mut world, dt);
        if (world.time() - tau).abs() < 0.5 * dt {
            // One time constant in, the liquid has 1 − 1/e of the cup's spin.
            let spin = world.container(id).expect("cup").swirl_rate();
            assert!(
                (spin / omega - (1.0 - (-1.0_f64).exp())).abs() < 1e-3,
                "{spin}"
            );
        }
    }
    let c = world.container(id).expect("cup");
    assert!(
        (c.swirl_rate() / omega - 1.0).abs() < 1e-4,
        "{}",
        c.swirl_rate()
    );
    assert!(
        c.slosh_slope().length() < 1e-4,
        "spinning about its axis does not slosh"
    );
    let mesh = container_liquid(c, 0.003);
    let level = c.level_height();
    // Fit z = z0 + b r² over the free surface's vertices off the wall.
    let r_wall = f64::from(R) * (PI / 128.0).cos();
    let (mut n, mut sr, mut sz, mut srr, mut srz) = (0.0, 0.0, 0.0, 0.0, 0.0);
    let mut top = f64::MIN;
    for p in &mesh.positions {
        let (dx, dz) = (f64::from(p.x - at.x), f64::from(p.z - at.z));
        let y = f64::from(p.y);
        top = top.max(y);
        let r2 = dx * dx + dz * dz;
        if y > level - 0.01 && r2.sqrt() < r_wall - 1e-4 {
            n += 1.0;
            sr += r2;
            sz += y;
            srr += r2 * r2;
            srz += r2 * y;
        }
    }
    let b = (n * srz - sr * sz) / (n * srr - sr * sr);
    let z0 = (sz - b * sr) / n;
    let want = omega * omega * f64::from(R).powi(2) / (4.0 * GRAVITY);
    let dip = level - z0;
    let rise = top - level;
    eprintln!(
        "spun at {omega} rad/s: dip {:.4} mm, wall rise {:.4} mm, closed form ω²R²/4g = {:.4} \
         mm ({:+.2} %, {:+.2} %); curvature {:.4} vs ω²/g = {:.4} 1/m",
        dip * 1e3,
        rise * 1e3,
        want * 1e3,
        100.0 * (dip / want - 1.0),
        100.0 * (rise / want - 1.0),
        2.0 * b,
        omega * omega / GRAVITY
    );
    assert!((dip / want - 1.0).abs() < 0.01, "dip {dip} vs {want}");
    assert!((rise / want - 1.0).abs() < 0.02, "rise {rise} vs {want}");
    assert!((2.0 * b / (omega * omega / GRAVITY) - 1.0).abs() < 0.01);
    assert!(volumes_agree(&world, id) < 1e-6);
    // Stopped, it spins down with the same time constant.
    for _ in 0..(tau / dt).round() as usize {
        let turn = Quat::from_rotation_y((omega * 12.0 * tau) as f32);
        world.set_container_pose(id, at, turn).expect("pose");
        step(&mut world, dt);
    }
    let spin = world.container(id).expect("cup").swirl_rate();
    assert!(
        spin > 0.3 * omega && spin < 0.45 * omega,
        "spins down: {spin}"
    );
}

#[test]
fn haptic_read_outs_weigh_the_liquid_and_feel_its_slosh() {
    let cavity = cup(128);
    // Damped hard, so the surface settles within the 8 s of steady acceleration.
    let mut world = world_with(LiquidParams {
        slosh_damping: 0.3,
        ..LiquidParams::default()
    });
    let at = Vec3::new(0.0, 0.5, 0.0);
    let h = 0.05;
    let volume = filled_to(&cavity, h);
    let id = add(&mut world, cavity, at, volume);
    let density = world.params().liquid.density;
    let gravity = world.params().gravity;
    let dt = 1.0 / 60.0;
    for _ in 0..10 {
        step(&mut world, dt);
    }
    let c = world.container(id).expect("cup");
    let m = c.mass(density);
    assert!((m - 1000.0 * volume).abs() < 1e-12);
    let weight = c.liquid_force(density, gravity);
    assert!(
        (weight - gravity * m as f32).length() < 1e-6 * weight.length(),
        "{weight}"
    );
    let centre = c.center_of_mass().expect("full");
    assert!((centre - (at + Vec3::new(0.0, 0.5 * h as f32, 0.0))).length() < 1e-5);
    // Accelerated steadily along x, the surface settles square to g − a, the liquid's centre
    // moves back by (R²/4h)(a/g), and the force is m (g − a).
    let a = 1.5_f64;
    let start = world.time();
    while world.time() < start + 8.0 {
        let t = world.time() + dt - start;
        let x = 0.5 * a * t * t;
        world
            .set_container_pose(id, at + Vec3::new(x as f32, 0.0, 0.0), Quat::IDENTITY)
            .expect("pose");
        step(&mut world, dt);
    }
    let c = world.container(id).expect("cup");
    let slope = f64::from(c.slosh_slope().x);
    assert!((slope / (a / GRAVITY) - 1.0).abs() < 0.01, "slope {slope}");
    let force = c.liquid_force(density, gravity);
    let want = Vec3::new(-(m * a) as f32, gravity.y * m as f32, 0.0);
    assert!(
        (force - want).length() < 0.01 * want.length(),
        "{force} vs {want}"
    );
    let moved = c.center_of_mass().expect("full") - c.pose().position;
    let back = -f64::from(R).powi(2) / (4.0 * h) * (a / GRAVITY);
    assert!(
        (f64::from(moved.x) / back - 1.0).abs() < 0.02,
        "{} vs {back}",
        moved.x
    );
    // Empty, nothing to weigh.
    let empty = add(&mut world, cup(16), Vec3::new(1.0, 0.5, 0.0), 0.0);
    let e = world.container(empty).expect("cup");
    assert_eq!(e.liquid_force(density, gravity), Vec3::ZERO);
    assert!(e.center_of_mass().is_none());
}

/// A change that spoils a parameter, and the argument the refusal names.
type Spoilt = (fn(&mut LiquidParams), &'static str);

#[test]
fn liquid_params_are_validated_before_anything_is_made() {
    let spoilt: [Spoilt; 5] = [
        (|l| l.slosh_damping = -0.1, "slosh_damping"),
        (|l| l.slosh_damping = f64::NAN, "slosh_damping"),
        (|l| l.slosh_damping = 11.0, "slosh_damping"),
        (|l| l.spin_up_time = 0.0, "spin_up_time"),
        (|l| l.density = f64::INFINITY, "density"),
    ];
    for (spoil, argument) in spoilt {
        let mut liquid = LiquidParams::default();
        spoil(&mut liquid);
        let params = WorldParams {
            liquid,
            ..WorldParams::default()
        };
        let e = World::new(params).expect_err("refused");
        assert!(e.to_string().contains(argument), "{e}");
    }
}

#[test]
fn a_slosh_replays_bit_for_bit() {
    let run = || {
        let mut world = world_with(LiquidParams::default());
        let cavity = cup(32);
        let at = Vec3::new(0.0, 0.5, 0.0);
        let id = add(&mut world, cavity.clone(), at, filled_to(&cavity, 0.06));
        world
            .feed_container_track(id, &shaking_track(at))
            .expect("track");
        for _ in 0..300 {
            step(&mut world, 1.0 / 60.0);
        }
        world
    };
    assert_eq!(run(), run());
}

#[test]
fn a_cup_emptied_in_one_step_holds_exactly_nothing_never_less() {
    // Regression: pouring out all of a held volume summed from many arrivals (a compensated
    // sum) left −3e-25 m³ behind.
    let mut emptied = 0;
    for (rate, degrees) in [
        (144.0, 100.0_f32),
        (97.0, 135.0),
        (60.0, 180.0),
        (31.0, 120.0),
    ] {
        let mut world = world_with(LiquidParams::default());
        let at = Vec3::new(0.0, 0.0, 0.0);
        let tap = world
            .add_tap(super::tap(
                Vec3::new(0.0, 0.3, 0.0),
                Vec3::NEG_Y,
                0.5,
                31e-6,
            ))
            .expect("tap");
        let id = add(&mut world, cup(32), at, 0.0);
        while world.time() < 3.0 {
            step(&mut world, 1.0 / rate);
        }
        world.set_tap_open(tap, false).expect("tap");
        while world.time() < 4.0 {
            step(&mut world, 1.0 / rate);
        }
        let turned = Quat::from_rotation_z(-degrees.to_radians());
        world.set_container_pose(id, at, turned).expect("pose");
        for _ in 0..5 {
            step(&mut world, 0.5);
            let held = world.container(id).expect("cup").volume();
            assert!(held >= 0.0, "{rate} Hz, {degrees}°: holds {held:e}");
        }
        emptied += usize::from(world.container(id).expect("cup").volume() == 0.0);
    }
    assert_eq!(emptied, 4);
}
