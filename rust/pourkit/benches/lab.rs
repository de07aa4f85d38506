//! A full step of the lab scene (one tap, a cup and a beaker on tracker tracks, the cup
//! pouring into the beaker), for both models and key particles' lumped delivery; what the held liquid's motion (slosh and swirl)
//! adds to a step (the lab scene, and one cup shaken and spun, each with it on and off); what
//! colour spread adds to a step of the lab scene (`-- step_color_spread`); the cost of
//! splashes and break-up in it, on against off; and saving and loading it whole
//! (`-- save_load_lab_scene`, its size in bytes printed and as the throughput).
//!
//! `cargo bench -p pourkit --bench lab`

use std::sync::Arc;

use criterion::{BatchSize, Criterion, criterion_group, criterion_main};
use pourkit::container::{Cavity, ContainerParams};
use pourkit::glam::{Quat, Vec3};
use pourkit::{
    BreakUpParams, Delivery, FallingModel, LiquidParams, OneEuroParams, Pose, SplashParams,
    TapParams, TrackParams, World, WorldParams,
};

const FRAME: f64 = 1.0 / 60.0;

/// Minimum-jerk blend between keyframes `(time, position, tilt in degrees)`, sampled at 90 Hz.
fn track(keys: &[(f64, Vec3, f32)]) -> Vec<[f64; 8]> {
    let mut rows = Vec::new();
    for i in 0..=900 {
        let t = f64::from(i) / 90.0;
        let k = keys
            .windows(2)
            .find(|w| t <= w[1].0)
            .unwrap_or(&keys[keys.len() - 2..]);
        let s = ((t - k[0].0) / (k[1].0 - k[0].0)).clamp(0.0, 1.0) as f32;
        let s = s * s * s * (10.0 - 15.0 * s + 6.0 * s * s);
        let p = k[0].1.lerp(k[1].1, s);
        let q = Quat::from_rotation_z(-(k[0].2 + (k[1].2 - k[0].2) * s).to_radians());
        let [x, y, z] = p.to_array().map(f64::from);
        let [qx, qy, qz, qw] = q.to_array().map(f64::from);
        rows.push([t, x, y, z, qx, qy, qz, qw]);
    }
    rows
}

/// The lab scene run to 7 s: the cup is tipped and pouring into the beaker.
fn pouring_lab(model: FallingModel, liquid: LiquidParams) -> World {
    lab_with(WorldParams {
        model,
        liquid,
        ..WorldParams::default()
    })
}

/// The lab scene with `params` (250 dense particles per mL), run to 7 s.
fn lab_with(params: WorldParams) -> World {
    let params = WorldParams {
        particles_per_ml: 250.0,
        ..params
    };
    let mut world = World::new(params).expect("valid params");
    world
        .add_tap(TapParams {
            position: Vec3::new(0.0, 0.35, 0.0),
            speed: 0.3,
            ..TapParams::default()
        })
        .expect("valid tap");
    let filtered = TrackParams {
        filter: Some(OneEuroParams::default()),
        ..TrackParams::default()
    };
    let cup = Arc::new(Cavity::cup(0.035, 0.09, 64).expect("cup"));
    let beaker = Arc::new(Cavity::beaker(0.045, 0.1, 0.008, 64).expect("beaker"));
    let under_tap = Vec3::new(0.0, 0.15, 0.0);
    let over_beaker = Vec3::new(0.25, 0.2, 0.0);
    let at_beaker = Vec3::new(0.36, 0.0, 0.0);
    let a = world
        .add_container(ContainerParams {
            pose: Pose::try_new(under_tap, Quat::IDENTITY).expect("pose"),
            track: filtered,
            ..ContainerParams::new(cup)
        })
        .expect("cup");
    let b = world
        .add_container(ContainerParams {
            pose: Pose::try_new(at_beaker, Quat::IDENTITY).expect("pose"),
            track: filtered,
            ..ContainerParams::new(beaker)
        })
        .expect("beaker");
    let cup_keys = [
        (0.0, under_tap, 0.0),
        (4.0, under_tap, 0.0),
        (5.5, over_beaker, 0.0),
        (7.5, over_beaker, 105.0),
        (10.0, over_beaker, 105.0),
    ];
    let beaker_keys = [(0.0, at_beaker, 0.0), (10.0, at_beaker, 0.0)];
    world
        .feed_container_track(a, &track(&cup_keys))
        .expect("track");
    world
        .feed_container_track(b, &track(&beaker_keys))
        .expect("track");
    while world.time() < 7.0 {
        world.step(FRAME).expect("valid step");
    }
    world
}

fn lab(c: &mut Criterion) {
    let mut group = c.benchmark_group("step_lab_scene_pouring");
    let lumped = WorldParams {
        delivery: Delivery::Lumped,
        ..WorldParams::default()
    };
    for (name, params) in [
        ("key_particles_D2cm", WorldParams::default()),
        ("key_particles_D2cm_lumped", lumped),
        (
            "dense_250_per_mL",
            WorldParams {
                model: FallingModel::DenseParticles,
                ..WorldParams::default()
            },
        ),
    ] {
        let world = lab_with(params);
        let stats = world.clone().step(FRAME).expect("valid step");
        assert!(stats.poured > 0.0, "the cup is pouring at 7 s");
        let in_flight = stats.key_particles + stats.dense_particles;
        group.bench_function(format!("{name}/{in_flight}_in_flight"), |b| {
            b.iter_batched(
                || world.clone(),
                |mut w| w.step(FRAME).expect("valid step"),
                BatchSize::SmallInput,
            );
        });
    }
    group.finish();
}

/// A 64-sided cup 60 % full, shaken (1.3 Hz, 1 cm) and spun (6 rad/s about its axis) by a
/// 90 Hz track, run to 3 s: its surface sloshes and swirls.
fn shaken_cup(liquid: LiquidParams) -> World {
    let mut world = World::new(WorldParams {
        liquid,
        ..WorldParams::default()
    })
    .expect("valid params");
    let cavity = Arc::new(Cavity::cup(0.04, 0.1, 64).expect("cup"));
    let volume = 0.6 * cavity.volume();
    let at = Vec3::new(0.0, 0.5, 0.0);
    let cup = world
        .add_container(ContainerParams {
            pose: Pose::try_new(at, Quat::IDENTITY).expect("pose"),
            volume,
            ..ContainerParams::new(cavity)
        })
        .expect("cup");
    let rows: Vec<[f64; 8]> = (0..=900)
        .map(|i| {
            let t = f64::from(i) / 90.0;
            let x = 0.01 * (std::f64::consts::TAU * 1.3 * t).sin();
            let [qx, qy, qz, qw] = Quat::from_rotation_y((6.0 * t) as f32).to_array();
            let [px, py, pz] = at.to_array().map(f64::from);
            [
                t,
                px + x,
                py,
                pz,
                qx.into(),
                qy.into(),
                qz.into(),
                qw.into(),
            ]
        })
        .collect();
    world.feed_container_track(cup, &rows).expect("track");
    while world.time() < 3.0 {
        world.step(FRAME).expect("valid step");
    }
    world
}

/// Slosh and swirl on against off, and each alone: the differences are what they cost a step.
fn liquid_motion(c: &mut Criterion) {
    let mut group = c.benchmark_group("step_liquid_motion");
    let on = LiquidParams::default();
    let slosh = LiquidParams { swirl: false, ..on };
    let swirl = LiquidParams { slosh: false, ..on };
    let mut scenes = Vec::new();
    for (name, liquid) in [("off", LiquidParams::still()), ("on", on)] {
        let world = pouring_lab(FallingModel::KeyParticles, liquid);
        scenes.push((format!("lab_key_particles/{name}"), world));
    }
    for (name, liquid) in [
        ("off", LiquidParams::still()),
        ("on", on),
        ("slosh", slosh),
        ("swirl", swirl),
    ] {
        scenes.push((
            format!("one_cup_shaken_and_spun/{name}"),
            shaken_cup(liquid),
        ));
    }
    for (name, world) in scenes {
        group.bench_function(name, |b| {
            b.iter_batched(
                || world.clone(),
                |mut w| w.step(FRAME).expect("valid step"),
                BatchSize::SmallInput,
            );
        });
    }
    group.finish();
}

/// Colour spread on against off in the lab scene while pouring (the beaker is taking in the
/// cup's liquid, so its fresh part is growing and mixing): the difference is what it costs a
/// step. Building the held-liquid mesh with the plume painted on is in the `level` bench's
/// mesh figures' order (one pass over the vertices).
fn color_spread(c: &mut Criterion) {
    let mut group = c.benchmark_group("step_color_spread");
    let on = LiquidParams::default();
    let off = LiquidParams {
        color_spread: false,
        ..on
    };
    for (name, liquid) in [("off", off), ("on", on)] {
        let world = pouring_lab(FallingModel::KeyParticles, liquid);
        group.bench_function(format!("lab_key_particles/{name}"), |b| {
            b.iter_batched(
                || world.clone(),
                |mut w| w.step(FRAME).expect("valid step"),
                BatchSize::SmallInput,
            );
        });
    }
    group.finish();
}

/// Steps per measured run of the splash group: one second of the pour, so the cost counts the
/// droplets and drops of every moment of it, not of one frame.
const SPLASH_STEPS: u32 = 60;

/// `world` stepped [`SPLASH_STEPS`] times.
fn pour_on(mut world: World) -> World {
    for _ in 0..SPLASH_STEPS {
        world.step(FRAME).expect("valid step");
    }
    world
}

/// The lab scene from 7 s to 8 s with splashes and break-up on and off: the difference per step
/// is what they cost. Each criterion run is [`SPLASH_STEPS`] steps: divide its time by that.
///
/// On a shared machine the same bench moves by tens of per cent between runs, more than the
/// features cost, so the group first prints the least time per step of many runs of each case
/// taken in turn (the least is what the code costs; noise only adds).
fn splash(c: &mut Criterion) {
    let (on, off) = (SplashParams::default(), SplashParams::off());
    let (up, whole) = (BreakUpParams::default(), BreakUpParams::off());
    let (key, dense) = (FallingModel::KeyParticles, FallingModel::DenseParticles);
    let cases = [
        ("key_particles/both_off", key, off, whole, 200),
        ("key_particles/splash_on", key, on, whole, 200),
        ("key_particles/break_up_on", key, off, up, 200),
        ("key_particles/both_on", key, on, up, 200),
        ("dense_250_per_mL/both_off", dense, off, whole, 8),
        ("dense_250_per_mL/both_on", dense, on, up, 8),
    ];
    let worlds: Vec<World> = cases
        .iter()
        .map(|&(_, model, splash, break_up, _)| {
            lab_with(WorldParams {
                model,
                splash,
                break_up,
                ..WorldParams::default()
            })
        })
        .collect();
    let mut least = vec![f64::INFINITY; cases.len()];
    for round in 0..200 {
        for (i, world) in worlds.iter().enumerate() {
            if round < cases[i].4 {
                let w = world.clone();
                let start = std::time::Instant::now();
                std::hint::black_box(pour_on(w));
                least[i] = least[i].min(start.elapsed().as_secs_f64() / f64::from(SPLASH_STEPS));
            }
        }
    }
    for (i, (name, ..)) in cases.iter().enumerate() {
        let (mut w, mut splashes, mut breaks, mut droplets) = (worlds[i].clone(), 0, 0, 0);
        for _ in 0..SPLASH_STEPS {
            let s = w.step(FRAME).expect("valid step");
            (splashes, breaks) = (splashes + s.splashes, breaks + s.break_ups);
            droplets += s.droplets;
        }
        let off = least[if i < 4 { 0 } else { 4 }];
        eprintln!(
            "{name}: least {:.2} µs a step ({:+.2} µs against both off) of {} runs; {splashes} splashes, {breaks} break-ups, {:.1} droplets in flight on average",
            least[i] * 1e6,
            (least[i] - off) * 1e6,
            cases[i].4,
            f64::from(droplets as u32) / f64::from(SPLASH_STEPS)
        );
    }
    let mut group = c.benchmark_group("lab_scene_splash_60_steps");
    group.sample_size(30);
    for ((name, ..), world) in cases.iter().zip(&worlds) {
        group.bench_function(*name, |b| {
            b.iter_batched(|| world.clone(), pour_on, BatchSize::SmallInput);
        });
    }
    group.finish();
}

/// `World::save` and `World::load` of the lab scene while pouring (key particles and dense
/// particles at 250 per mL, 7 s in), throughput in saved bytes.
fn save_load(c: &mut Criterion) {
    let mut group = c.benchmark_group("save_load_lab_scene");
    for (name, model) in [
        ("key_particles", FallingModel::KeyParticles),
        ("dense_particles", FallingModel::DenseParticles),
    ] {
        let world = pouring_lab(model, LiquidParams::default());
        let bytes = world.save();
        println!("lab scene at 7 s, {name}: {} bytes saved", bytes.len());
        group.throughput(criterion::Throughput::Bytes(bytes.len() as u64));
        group.bench_function(format!("save/{name}"), |b| b.iter(|| world.save()));
        group.bench_function(format!("load/{name}"), |b| {
            b.iter(|| World::load(&bytes).expect("loads"))
        });
        group.bench_function(format!("clone/{name}"), |b| b.iter(|| world.clone()));
    }
    group.finish();
}

criterion_group!(benches, lab, liquid_motion, color_spread, splash, save_load);
criterion_main!(benches);
