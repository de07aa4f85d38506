//! The ranges of `pourkit::limits` and the resource limits: each known case that once went
//! non-finite or aborted is refused (naming the argument and the range, the world unchanged),
//! and lab-like scenes run at the corners of the ranges stay finite with the ledger balanced.

use std::sync::Arc;

use pourkit::glam::{Quat, Vec3};
use pourkit::limits::{self, MAX_MESH_VERTICES, MAX_PARTICLES};
use pourkit::{
    BreakUpParams, Cavity, ContainerId, ContainerParams, FallingModel, LiquidParams, Pose,
    PourError, Solid, SplashParams, TapParams, World, WorldParams,
};

use super::tap;

const MODELS: [FallingModel; 2] = [FallingModel::KeyParticles, FallingModel::DenseParticles];

/// Every read-out of `world` is finite and its ledger balances to 1e-12 of what came in.
fn all_finite(world: &World, what: &str) {
    let l = world.ledger();
    for v in [l.initial, l.emitted, l.held, l.falling, l.spilled] {
        assert!(v.is_finite() && v >= 0.0, "{what}: ledger {l:?}");
    }
    assert!(l.relative_imbalance() < 1e-12, "{what}: ledger {l:?}");
    assert!(world.time().is_finite(), "{what}: time {}", world.time());
    let keys = world
        .segments()
        .iter()
        .flat_map(pourkit::Segment::particles);
    for p in keys.chain(world.droplets()) {
        let v = world.key_particle_velocity(p);
        assert!(p.position().is_finite() && v.is_finite(), "{what}: {p:?}");
        assert!(
            p.volume().is_finite() && p.flux().is_finite(),
            "{what}: {p:?}"
        );
    }
    for p in world.dense_particle_positions() {
        assert!(p.is_finite(), "{what}: dense particle at {p}");
    }
    for v in world.dense_particle_volumes() {
        assert!(v.is_finite() && v >= 0.0, "{what}: dense volume {v}");
    }
    for (id, c) in world.containers() {
        let force = world.liquid_force(id).expect("container");
        let frequency = world.slosh_frequency(id).expect("container");
        let mass = world.liquid_mass(id).expect("container");
        assert!(force.is_finite(), "{what}: force {force}");
        assert!(
            frequency.is_finite() && mass.is_finite(),
            "{what}: {frequency} {mass}"
        );
        assert!(
            c.volume().is_finite() && c.level_height().is_finite(),
            "{what}"
        );
        assert!(
            c.swirl_rate().is_finite(),
            "{what}: swirl {}",
            c.swirl_rate()
        );
        assert!(c.surface_normal_in_world().is_finite(), "{what}");
        assert!(c.center_of_mass().is_none_or(Vec3::is_finite), "{what}");
        assert!(c.linear_velocity().is_finite() && c.angular_velocity().is_finite());
    }
}

/// The lab in small: a tap over a cup of `size` (radius, m; height 2.5 radii), a beaker beside
/// it half full; the cup is tipped toward the beaker after half the steps.
fn lab(params: WorldParams, flow_rate: f64, speed: f32, size: f32) -> (World, ContainerId) {
    let mut world = World::new(params).expect("world");
    let (r, h) = (size.min(4.0), (2.5 * size).min(10.0));
    world
        .add_tap(tap(
            Vec3::new(0.0, 3.0 * h, 0.0),
            Vec3::NEG_Y,
            speed,
            flow_rate,
        ))
        .expect("tap");
    let cup = Arc::new(Cavity::cup(r, h, 24).expect("cup"));
    let beaker = Arc::new(Cavity::beaker(r, h, 0.1 * h, 24).expect("beaker"));
    let volume = 0.5 * beaker.volume();
    let cup = world.add_container(ContainerParams::new(cup)).expect("cup");
    world
        .add_container(ContainerParams {
            pose: Pose::try_new(Vec3::new(3.0 * r, 0.0, 0.0), Quat::IDENTITY).expect("pose"),
            volume,
            ..ContainerParams::new(beaker)
        })
        .expect("beaker");
    (world, cup)
}

/// Runs `lab` for `steps` steps of `dt`, tipping the cup half-way, checking after each.
fn run_lab(params: WorldParams, (flow_rate, speed, size): (f64, f32, f32), dt: f64, steps: usize) {
    let what = format!("{params:?} q {flow_rate} v {speed} r {size} dt {dt}");
    let (mut world, cup) = lab(params, flow_rate, speed, size);
    for k in 0..steps {
        if k == steps / 2 {
            let tilt = Quat::from_rotation_z(-2.0);
            let at = Vec3::new(size, 2.0 * size, 0.0);
            world.set_container_pose(cup, at, tilt).expect("pose");
        }
        world.step(dt).expect("step");
        all_finite(&world, &what);
    }
}

fn base(model: FallingModel) -> WorldParams {
    WorldParams {
        model,
        particles_per_ml: 20.0,
        ..WorldParams::default()
    }
}

#[test]
fn lab_scenes_at_the_corners_of_the_ranges_stay_finite() {
    let (q, v) = (limits::FLOW_RATE.max, limits::SPEED.max as f32);
    let (small, large) = (limits::SIZE.min as f32, limits::SIZE.max as f32);
    let g = limits::GRAVITY.max as f32;
    for model in MODELS {
        let d = base(model);
        // The defaults' scene at the largest flow, speed, step and gravity.
        run_lab(d.clone(), (q, v, 0.04), limits::DT.max, 8);
        let heavy = WorldParams {
            gravity: Vec3::new(0.0, -g, 0.0),
            liquid: LiquidParams {
                density: limits::DENSITY.max,
                slosh_damping: 0.0,
                spin_up_time: limits::SPIN_UP_TIME.min,
                mixing_speed: limits::MIXING_SPEED.max,
                ..LiquidParams::default()
            },
            spread: limits::SPREAD.max as f32,
            ..d.clone()
        };
        run_lab(heavy.clone(), (q, 0.5, 0.04), limits::DT.max, 8);
        run_lab(heavy.clone(), (q, v, large), limits::DT.max, 6);
        // Gravity sideways and up, the lightest liquid, the slowest mixing.
        for gravity in [Vec3::new(g, 0.0, 0.0), Vec3::new(0.0, g, 0.0)] {
            let light = WorldParams {
                gravity,
                liquid: LiquidParams {
                    density: limits::DENSITY.min,
                    slosh_damping: limits::SLOSH_DAMPING.max,
                    spin_up_time: limits::SPIN_UP_TIME.max,
                    mixing_speed: limits::MIXING_SPEED.min,
                    ..LiquidParams::default()
                },
                ..d.clone()
            };
            run_lab(light, (q, v, 0.04), 0.5, 6);
        }
        // The smallest containers, the shortest steps, the finest and coarsest D.
        for join_distance in [limits::JOIN_DISTANCE.min, limits::JOIN_DISTANCE.max] {
            let p = WorldParams {
                join_distance: join_distance as f32,
                ..d.clone()
            };
            run_lab(p.clone(), (30e-6, 0.5, small), limits::DT.min, 20);
            run_lab(p, (q, v, small), 1.0 / 60.0, 20);
        }
        // Splash and break-up at their corners: the most, finest, fastest droplets.
        let splashy = WorldParams {
            splash: SplashParams {
                threshold_speed: limits::SPLASH_THRESHOLD_SPEED.min as f32,
                volume_fraction: limits::SPLASH_VOLUME_FRACTION.max,
                droplet_volume: limits::SPLASH_DROPLET_VOLUME.min,
                max_droplets: limits::SPLASH_MAX_DROPLETS.max as u32,
                speed_fraction: limits::SPLASH_SPEED_FRACTION.max as f32,
                cone_slope: limits::SPLASH_CONE_SLOPE.max as f32,
                enabled: true,
            },
            break_up: BreakUpParams {
                enabled: true,
                length: limits::BREAK_UP_LENGTH.min as f32,
            },
            ground_height: limits::GROUND_HEIGHT.min as f32,
            ..heavy
        };
        run_lab(splashy, (q, v, 0.04), 0.25, 8);
    }
}

#[test]
fn the_densest_dense_world_at_the_largest_flow_stops_at_the_budget() {
    // particles_per_ml at its largest and a 10 L/s tap would make 1.7e8 particles in a 1/60 s
    // step: the budget takes a million, the rest waits in the outlet, the ledger exact.
    let mut world = World::new(WorldParams {
        model: FallingModel::DenseParticles,
        particles_per_ml: limits::PARTICLES_PER_ML.max,
        ..WorldParams::default()
    })
    .expect("world");
    world
        .add_tap(tap(
            Vec3::new(0.0, 0.35, 0.0),
            Vec3::NEG_Y,
            0.5,
            limits::FLOW_RATE.max,
        ))
        .expect("tap");
    for _ in 0..2 {
        let stats = world.step(1.0 / 60.0).expect("step");
        assert!(stats.dense_particles <= MAX_PARTICLES, "{stats:?}");
        assert!(world.particles_in_flight() <= MAX_PARTICLES);
        all_finite(&world, "densest");
    }
    assert_eq!(world.dense_particle_count(), MAX_PARTICLES);
}

#[test]
fn at_a_small_budget_no_model_makes_more_particles_and_the_ledger_stays_exact() {
    for model in MODELS {
        for budget in [1, 2, 7, 40] {
            let params = WorldParams {
                max_particles: budget,
                splash: SplashParams {
                    threshold_speed: 0.5,
                    volume_fraction: 0.5,
                    droplet_volume: 1e-9,
                    ..SplashParams::default()
                },
                ..base(model)
            };
            let (mut world, cup) = lab(params, 1e-3, 0.5, 0.04);
            let far = tap(Vec3::new(1.0, 0.5, 0.0), Vec3::X, 1.0, 1e-4);
            let far = world.add_tap(far).expect("tap");
            for k in 0..120 {
                if k == 60 {
                    let tilt = Quat::from_rotation_z(-2.0);
                    world
                        .set_container_pose(cup, Vec3::new(0.04, 0.08, 0.0), tilt)
                        .expect("pose");
                }
                if k % 17 == 0 {
                    world.set_tap_open(far, k % 34 == 0).expect("tap");
                }
                let stats = world.step(1.0 / 60.0).expect("step");
                let counts = (stats, world.key_particle_count(), world.droplets().len());
                assert!(
                    world.particles_in_flight() <= budget,
                    "{model:?} {budget} {k}: {counts:?}"
                );
                all_finite(&world, &format!("{model:?} budget {budget}"));
            }
            // What the budget held back leaves with a removed tap, still accounted for.
            world.remove_tap(far).expect("tap");
            all_finite(&world, &format!("{model:?} budget {budget}, tap removed"));
        }
    }
}

/// The argument an error names and its range, if any.
fn named(e: &PourError) -> (&'static str, Option<(f64, f64)>) {
    match *e {
        PourError::OutOfRange {
            argument, min, max, ..
        } => (argument, Some((min, max))),
        PourError::NotFinite { argument, .. } => (argument, None),
        ref other => panic!("unexpected {other:?}"),
    }
}

#[test]
fn the_known_cases_are_refused_naming_the_argument_and_the_range() {
    for model in MODELS {
        let mut world = World::new(base(model)).expect("world");
        let id = world.add_tap(TapParams::default()).expect("tap");
        world.step(1.0).expect("step");
        let before = world.clone();
        // Steps far too long (falling particles went NaN at 1e19; dense ones aborted at 1e30)
        // or too short to move the time on (1e-17 after 1 s left it where it was).
        for dt in [1e19, 1e30, 1.0 + 1e-9, 1e-17, 0.0, -1.0] {
            let e = world.step(dt).expect_err("refused");
            assert_eq!(named(&e), ("dt", Some((1e-6, 1.0))), "{e}");
            assert!(e.to_string().contains("[0.000001, 1]"), "{e}");
            assert!(world == before, "dt {dt:e} changed the world");
        }
        for q in [1e300, 1e30, 0.0101, -1e-9] {
            let e = world.set_tap_flow_rate(id, q).expect_err("refused");
            assert_eq!(named(&e), ("flow_rate", Some((0.0, 1e-2))), "{e}");
            let e = world
                .add_tap(tap(Vec3::Y, Vec3::NEG_Y, 0.5, q))
                .expect_err("refused");
            assert_eq!(named(&e), ("flow_rate", Some((0.0, 1e-2))), "{e}");
        }
        assert!(world == before, "a refused tap changed the world");
    }
    let refused = |params: WorldParams| World::new(params).expect_err("refused");
    let d = WorldParams::default();
    for g in [1e20_f32, 100.001, f32::MAX] {
        let e = refused(WorldParams {
            gravity: Vec3::new(0.0, -g, 0.0),
            ..d.clone()
        });
        assert_eq!(named(&e), ("gravity", Some((0.0, 100.0))), "{e}");
    }
    // The length of gravity counts, not a component (f64: no overflow).
    let e = refused(WorldParams {
        gravity: Vec3::splat(60.0),
        ..d.clone()
    });
    assert_eq!(named(&e).0, "gravity");
    for density in [1e300, 0.5] {
        let liquid = LiquidParams {
            density,
            ..LiquidParams::default()
        };
        let e = refused(WorldParams {
            liquid,
            ..d.clone()
        });
        assert_eq!(named(&e), ("density", Some((1.0, 1e5))), "{e}");
    }
    for ppm in [1e9, 0.0] {
        let e = refused(WorldParams {
            model: FallingModel::DenseParticles,
            particles_per_ml: ppm,
            ..d.clone()
        });
        assert_eq!(named(&e), ("particles_per_ml", Some((1e-3, 1e6))), "{e}");
    }
    for (max_particles, ok) in [
        (0, false),
        (1, true),
        (MAX_PARTICLES, true),
        (MAX_PARTICLES + 1, false),
    ] {
        let r = World::new(WorldParams {
            max_particles,
            ..d.clone()
        });
        assert_eq!(r.is_ok(), ok, "{max_particles}");
    }
    let e = Cavity::cup(20.0, 0.1, 8).expect_err("refused");
    assert_eq!(named(&e), ("radius", Some((1e-4, 10.0))), "{e}");
    let e = Cavity::cuboid(Vec3::new(0.1, 1e-5, 0.1)).expect_err("refused");
    assert_eq!(named(&e), ("size", Some((1e-4, 10.0))), "{e}");
}

#[test]
fn time_is_the_exact_sum_of_the_steps_and_never_freezes() {
    let mut world = World::new(WorldParams::default()).expect("world");
    world.add_tap(TapParams::default()).expect("tap");
    world.step(1.0).expect("step");
    let mut last = world.time();
    for _ in 0..1000 {
        world.step(limits::DT.min).expect("the smallest step");
        assert!(world.time() > last, "time froze at {last}");
        last = world.time();
    }
    assert!((world.time() - 1.001).abs() < 1e-15, "{}", world.time());
    // An hour of 60 Hz steps sums to the hour (a plain sum is 1.8e-8 s off).
    let mut world = World::new(WorldParams::default()).expect("world");
    let mut plain = 0.0_f64;
    for _ in 0..216_000 {
        world.step(1.0 / 60.0).expect("step");
        plain += 1.0 / 60.0;
    }
    assert!((world.time() - 3600.0).abs() < 1e-12, "{}", world.time());
    assert!(
        (plain - 3600.0).abs() > 1e-10,
        "the plain sum drifts: {plain}"
    );
}

#[test]
fn meshes_past_the_vertex_limit_are_refused_before_they_are_made() {
    let mut world = World::new(WorldParams {
        model: FallingModel::DenseParticles,
        ..WorldParams::default()
    })
    .expect("world");
    world.add_tap(TapParams::default()).expect("tap");
    for _ in 0..30 {
        world.step(1.0 / 60.0).expect("step");
    }
    let n = world.dense_particle_count() as u64;
    assert!(n * 40_962 > MAX_MESH_VERTICES, "{n} particles");
    let e = pourkit::scene::dense_particle_spheres(&world, 0.00125, 6).expect_err("too large");
    assert_eq!(
        e,
        PourError::TooLarge {
            what: "vertices of dense_particle_spheres",
            asked: n * 40_962,
            limit: MAX_MESH_VERTICES
        }
    );
    let e = pourkit::scene::dense_particle_spheres(&world, 0.00125, 7).expect_err("refused");
    assert_eq!(named(&e), ("subdivisions", Some((0.0, 6.0))));
    let mesh = pourkit::scene::dense_particle_spheres(&world, 0.00125, 1).expect("spheres");
    assert_eq!(mesh.positions.len() as u64, 42 * n);
    let mesh = pourkit::scene::dense_particle_billboards(&world, Vec3::Z, 0.0025).expect("quads");
    assert_eq!(mesh.positions.len() as u64, 4 * n);
    let e = Solid::sphere(1.0, 65_536, 65_536).expect_err("too large");
    assert!(matches!(e, PourError::TooLarge { .. }), "{e}");
    assert!(
        e.to_string().contains(&MAX_MESH_VERTICES.to_string()),
        "{e}"
    );
}

#[test]
fn the_envelope_bound_is_at_least_what_is_meshed() {
    let params = WorldParams {
        splash: SplashParams {
            threshold_speed: 0.5,
            ..SplashParams::default()
        },
        ..WorldParams::default()
    };
    let (mut world, _) = lab(params, 1e-4, 0.5, 0.04);
    for _ in 0..60 {
        world.step(1.0 / 60.0).expect("step");
    }
    assert!(!world.droplets().is_empty() && !world.segments().is_empty());
    for (sides, rings_between, cap_rings) in [(3, 0, 0), (12, 4, 3), (256, 64, 64)] {
        let envelope = pourkit::EnvelopeParams {
            sides,
            rings_between,
            cap_rings,
            ..pourkit::EnvelopeParams::default()
        };
        let scene = pourkit::SceneParams {
            envelope,
            ..pourkit::SceneParams::default()
        };
        let meshed = pourkit::scene::assemble(&world, &scene).expect("scene");
        let streams: usize = meshed
            .iter()
            .filter(|m| matches!(m.role, pourkit::Role::Stream))
            .map(|m| m.mesh.positions.len())
            .sum();
        let drops: usize = meshed
            .iter()
            .filter(|m| matches!(m.role, pourkit::Role::Droplets))
            .map(|m| m.mesh.positions.len())
            .sum();
        let (s, r, c) = (
            sides as usize,
            rings_between as usize + 1,
            2 * (cap_rings as usize + 2),
        );
        let stream_bound: usize = world
            .segments()
            .iter()
            .map(|g| s * ((g.particles().len() + 1) * r + c) + 2)
            .sum();
        assert!(
            streams <= stream_bound,
            "{envelope:?}: {streams} > {stream_bound}"
        );
        let drop_bound = (s * (r + c) + 2) * world.droplets().len();
        assert!(drops <= drop_bound, "{envelope:?}: {drops} > {drop_bound}");
    }
}

/// A bound as the README writes it: plain for small integers and ordinary magnitudes, else
/// in exponent form (`1e-6`, `1e5`).
fn written(v: f64) -> String {
    let integer = v.fract() == 0.0 && v.abs() < 1e5;
    if v == 0.0 || integer || (1e-2..1e4).contains(&v.abs()) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

#[test]
fn the_readme_lists_every_range() {
    // The README's table is this one, row for row (the core is its one home).
    let mut table = String::from("| Keyword | Range | Unit | Why |\n|---|---|---|---|\n");
    for r in limits::RANGES {
        let (lo, hi) = (written(r.min), written(r.max));
        let keywords = if r.keywords.is_empty() {
            format!("`{}`", r.argument)
        } else {
            r.keywords.to_owned()
        };
        table += &format!("| {keywords} | [{lo}, {hi}] | {} | {} |\n", r.unit, r.why);
    }
    let readme = include_str!("../../../../README.md");
    assert!(
        readme.contains(&table),
        "the README's table should be:\n{table}"
    );
}
