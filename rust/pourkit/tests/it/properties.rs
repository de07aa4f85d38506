//! Properties over random scenes (proptest): random worlds (both falling models, D, seed),
//! taps, containers of every primitive shape in random poses (upside down too), pose tracks fed
//! while the world runs (jumps, teleports), and frame times from 1e-5 to 0.5 s with jitter.
//!
//! - After every call the ledger balances, every read-out is finite and no volume is negative
//!   ([`sane`] and [`read_outs_are_finite`]); each step's [`StepStats`] agree with the ledger.
//! - A container holds more than its capacity at its tilt only by what it held before the step
//!   or what arrived during it: `held ≤ max(held before, capacity) + caught`. A pour never
//!   takes it below its capacity: `held ≥ min(held before, capacity)`. (How far a steady inflow
//!   heaps liquid over the rim is bounded in `hard_cases`; here the inflow is arbitrary.)
//! - A clone stepped with the same calls stays equal, and so does a replay from scratch.
//! - Bad input is refused with an error and leaves the world equal to a clone taken before.
//!
//! Determinism in CI: every run draws the same cases (a fixed RNG seed) and writes no failure
//! file (`failure_persistence: None`); a case that once failed is kept as a named regression
//! test beside its fix, not as a `proptest-regressions` file. To search wider by hand, set
//! `PROPTEST_CASES` and `PROPTEST_RNG_SEED` (a number), which then win over the defaults here.

use std::f32::consts::PI;
use std::sync::Arc;

use proptest::collection::vec;
use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed};

use super::hard_cases::sane;
use super::*;
use pourkit::glam::{Quat, Vec4};
use pourkit::meshing::container_liquid;
use pourkit::scene::world_envelopes;
use pourkit::{
    Cavity, ContainerId, ContainerParams, Delivery, EnvelopeParams, LiquidParams, MeshBuffers,
    OneEuroParams, Pose, PourError, StepStats, TapId, TrackParams,
};

/// The seed every run starts from, unless `PROPTEST_RNG_SEED` is set.
const SEED: u64 = 0x9e37_79b9_7f4a_7c15;

/// `cases` cases from the fixed seed, no failure files (see the module's docs).
fn config(cases: u32) -> Config {
    let from_env = Config::default();
    let set = |name: &str| std::env::var_os(name).is_some();
    Config {
        cases: if set("PROPTEST_CASES") {
            from_env.cases
        } else {
            cases
        },
        rng_seed: if set("PROPTEST_RNG_SEED") {
            from_env.rng_seed
        } else {
            RngSeed::Fixed(SEED)
        },
        failure_persistence: None,
        ..from_env
    }
}

// What a run is made of.

/// A primitive cavity (container/primitives.rs), sizes in m.
#[derive(Debug, Clone, Copy)]
enum Shape {
    Cup {
        radius: f32,
        height: f32,
    },
    /// `spout` is the rim's dip as a fraction of the height.
    Beaker {
        radius: f32,
        height: f32,
        spout: f32,
    },
    Cone {
        bottom: f32,
        top: f32,
        height: f32,
    },
    Box(Vec3),
}

impl Shape {
    fn cavity(self, segments: u32) -> Cavity {
        match self {
            Shape::Cup { radius, height } => Cavity::cup(radius, height, segments),
            Shape::Beaker {
                radius,
                height,
                spout,
            } => Cavity::beaker(radius, height, spout * height, segments),
            Shape::Cone {
                bottom,
                top,
                height,
            } => Cavity::cone(bottom, top, height, segments),
            Shape::Box(size) => Cavity::cuboid(size),
        }
        .expect("sizes in the valid ranges")
    }
}

#[derive(Debug, Clone)]
struct ContainerSpec {
    shape: Shape,
    segments: u32,
    /// Not normalised: the world must accept any finite, non-zero quaternion.
    pose: Pose,
    /// Fraction of the cavity's volume held at set-up.
    fill: f64,
    track: TrackParams,
}

#[derive(Debug, Clone)]
struct Scene {
    params: WorldParams,
    taps: Vec<TapParams>,
    containers: Vec<ContainerSpec>,
}

/// One call into the world. Indices pick a tap or container among those still there (modulo
/// their number); with none there, the call is skipped.
#[derive(Debug, Clone)]
enum Op {
    Step(f64),
    SetPose {
        container: usize,
        position: Vec3,
        rotation: Quat,
    },
    /// A sample `ahead` s after the world's time (not before the last sample fed). With
    /// `relative`, at the container's pose now moved by `position` and turned by `rotation`:
    /// a hand's motion rather than a jump.
    Feed {
        container: usize,
        ahead: f64,
        position: Vec3,
        rotation: Quat,
        relative: bool,
    },
    /// A recorded track, its rows `gap` s apart from `ahead` on.
    Track {
        container: usize,
        ahead: f64,
        rows: Vec<(f64, Vec3, Quat)>,
    },
    Open {
        tap: usize,
        open: bool,
    },
    FlowRate {
        tap: usize,
        rate: f64,
    },
    RemoveTap(usize),
    RemoveContainer(usize),
}

#[derive(Debug, Clone)]
struct Run {
    scene: Scene,
    ops: Vec<Op>,
}

/// The handles of a built scene, and the time of the last pose fed to each container.
#[derive(Debug, Clone, PartialEq)]
struct Ids {
    taps: Vec<TapId>,
    containers: Vec<(ContainerId, f64)>,
}

impl Scene {
    fn build(&self) -> (World, Ids) {
        let mut world = World::new(self.params.clone()).expect("valid world");
        let taps = self
            .taps
            .iter()
            .map(|t| world.add_tap(t.clone()).expect("valid tap"))
            .collect();
        let containers = self
            .containers
            .iter()
            .map(|spec| {
                let id = world.add_container(spec.params()).expect("valid container");
                (id, f64::NEG_INFINITY)
            })
            .collect();
        (world, Ids { taps, containers })
    }
}

impl ContainerSpec {
    fn params(&self) -> ContainerParams {
        let cavity = Arc::new(self.shape.cavity(self.segments));
        ContainerParams {
            pose: self.pose,
            volume: self.fill * cavity.volume(),
            track: self.track,
            ..ContainerParams::new(cavity)
        }
    }
}

fn pick<T: Copy>(items: &[T], i: usize) -> Option<(usize, T)> {
    (!items.is_empty()).then(|| (i % items.len(), items[i % items.len()]))
}

/// Applies `op`; `Ok(Some)` for a step.
fn apply(world: &mut World, ids: &mut Ids, op: &Op) -> Result<Option<StepStats>, PourError> {
    match *op {
        Op::Step(dt) => return world.step(dt).map(Some),
        Op::SetPose {
            container,
            position,
            rotation,
        } => {
            if let Some((i, (id, _))) = pick(&ids.containers, container) {
                world.set_container_pose(id, position, rotation)?;
                // Samples are dropped: the next may have any time.
                ids.containers[i].1 = f64::NEG_INFINITY;
            }
        }
        Op::Feed {
            container,
            ahead,
            position,
            rotation,
            relative,
        } => {
            if let Some((i, (id, last))) = pick(&ids.containers, container) {
                let time = (world.time() + ahead).max(last);
                let (position, rotation) = if relative {
                    let now = world.container(id)?.pose();
                    (now.position + position, rotation * now.rotation)
                } else {
                    (position, rotation)
                };
                world.feed_container_pose(id, time, position, rotation)?;
                ids.containers[i].1 = time;
            }
        }
        Op::Track {
            container,
            ahead,
            ref rows,
        } => {
            if let Some((i, (id, last))) = pick(&ids.containers, container) {
                let mut time = (world.time() + ahead).max(last);
                let rows: Vec<[f64; 8]> = rows
                    .iter()
                    .map(|&(gap, p, q)| {
                        time += gap;
                        let [x, y, z] = p.to_array().map(f64::from);
                        let [qx, qy, qz, qw] = q.to_array().map(f64::from);
                        [time, x, y, z, qx, qy, qz, qw]
                    })
                    .collect();
                world.feed_container_track(id, &rows)?;
                ids.containers[i].1 = time;
            }
        }
        Op::Open { tap, open } => {
            if let Some((_, id)) = pick(&ids.taps, tap) {
                world.set_tap_open(id, open)?;
            }
        }
        Op::FlowRate { tap, rate } => {
            if let Some((_, id)) = pick(&ids.taps, tap) {
                world.set_tap_flow_rate(id, rate)?;
            }
        }
        Op::RemoveTap(tap) => {
            if let Some((i, id)) = pick(&ids.taps, tap) {
                world.remove_tap(id)?;
                ids.taps.remove(i);
            }
        }
        Op::RemoveContainer(container) => {
            if let Some((i, (id, _))) = pick(&ids.containers, container) {
                world.remove_container(id)?;
                ids.containers.remove(i);
            }
        }
    }
    Ok(None)
}

// Strategies.

fn log_uniform(lo: f64, hi: f64) -> impl Strategy<Value = f64> {
    (lo.ln()..hi.ln()).prop_map(f64::exp)
}

fn vec3(
    x: std::ops::Range<f32>,
    y: std::ops::Range<f32>,
    z: std::ops::Range<f32>,
) -> impl Strategy<Value = Vec3> {
    (x, y, z).prop_map(|(x, y, z)| Vec3::new(x, y, z))
}

/// Around the origin, where taps pour and containers stand.
fn near() -> impl Strategy<Value = Vec3> {
    vec3(-0.3..0.3, -0.05..0.6, -0.3..0.3)
}

/// Mostly near, sometimes a jump of metres (a tracker glitch).
fn place() -> impl Strategy<Value = Vec3> {
    prop_oneof![4 => near(), 1 => vec3(-10.0..10.0, -1.0..10.0, -10.0..10.0)]
}

/// A turn by up to `most` rad about any axis.
fn turn(most: f32) -> impl Strategy<Value = Quat> {
    (vec3(-1.0..1.0, -1.0..1.0, -1.0..1.0), 0.0..most)
        .prop_filter("an axis", |(axis, _)| axis.length() > 1e-3)
        .prop_map(|(axis, angle)| Quat::from_axis_angle(axis.normalize(), angle))
}

/// Any rotation: upright, exactly upside down (two ways), tilted by up to 0.6 rad, or a random
/// quaternion of any non-zero scale (tiny, huge, negative), which the world normalises.
fn rotation() -> impl Strategy<Value = Quat> {
    let random = (
        vec3(-1.0..1.0, -1.0..1.0, -1.0..1.0),
        -1.0f32..1.0,
        prop::sample::select(vec![1.0_f32, -1.0, 1e-20, 1e30]),
    )
        .prop_filter("names a rotation", |(v, w, _)| v.length() + w.abs() > 1e-3)
        .prop_map(|(v, w, scale)| Quat::from_xyzw(v.x, v.y, v.z, w) * scale);
    prop_oneof![
        2 => Just(Quat::IDENTITY),
        1 => Just(Quat::from_rotation_x(PI)),
        1 => Just(Quat::from_xyzw(0.0, 0.0, 1.0, 0.0)),
        2 => turn(0.6),
        4 => random,
    ]
}

fn color() -> impl Strategy<Value = Vec4> {
    let unit = || 0.0f32..=1.0;
    (unit(), unit(), unit(), unit()).prop_map(|(r, g, b, a)| Vec4::new(r, g, b, a))
}

/// m³/s: shut, a picolitre a second, up to the largest flow accepted (10 L/s).
fn flow_rate() -> impl Strategy<Value = f64> {
    prop_oneof![1 => Just(0.0), 4 => log_uniform(1e-12, pourkit::limits::FLOW_RATE.max)]
}

/// Gravity: mostly Earth's, else any direction and any length up to the largest accepted.
fn gravity() -> impl Strategy<Value = Vec3> {
    let most = pourkit::limits::GRAVITY.max as f32;
    let any = (vec3(-1.0..1.0, -1.0..1.0, -1.0..1.0), 0.0f32..=1.0)
        .prop_map(move |(d, s)| d.normalize_or_zero() * s * most);
    prop_oneof![3 => Just(WorldParams::default().gravity), 1 => any]
}

fn world_params() -> impl Strategy<Value = WorldParams> {
    (
        prop::sample::select(vec![
            FallingModel::KeyParticles,
            FallingModel::DenseParticles,
        ]),
        log_uniform(
            pourkit::limits::JOIN_DISTANCE.min,
            pourkit::limits::JOIN_DISTANCE.max,
        ),
        // Few dense particles per mL keep a debug run fast; the rules do not depend on it.
        log_uniform(0.5, 20.0),
        prop_oneof![Just(0.0_f32), 0.0f32..0.5],
        any::<u64>(),
        any::<bool>(),
        prop::sample::select(vec![Delivery::Continuous, Delivery::Lumped]),
        // The whole ranges of gravity and density; a particle budget that keeps a debug run
        // fast at the largest flows and steps (and runs into it).
        (
            gravity(),
            log_uniform(1.0, pourkit::limits::DENSITY.max),
            1usize..20_000,
        ),
    )
        .prop_map(
            |(model, join_distance, particles_per_ml, spread, seed, still, delivery, more)| {
                let (gravity, density, max_particles) = more;
                let liquid = if still {
                    LiquidParams::still()
                } else {
                    LiquidParams::default()
                };
                WorldParams {
                    model,
                    join_distance: join_distance as f32,
                    delivery,
                    particles_per_ml,
                    spread,
                    seed,
                    gravity,
                    max_particles,
                    liquid: LiquidParams { density, ..liquid },
                    ..WorldParams::default()
                }
            },
        )
}

fn tap_params() -> impl Strategy<Value = TapParams> {
    let direction = prop_oneof![
        Just(Vec3::NEG_Y),
        vec3(-1.0..1.0, -1.0..1.0, -1.0..1.0).prop_filter("non-zero", |d| d.length() > 1e-3),
    ];
    (
        vec3(-0.3..0.3, 0.05..1.0, -0.3..0.3),
        direction,
        prop_oneof![3 => 0.0f32..3.0, 1 => 0.0f32..=pourkit::limits::SPEED.max as f32],
        flow_rate(),
        color(),
        prop::bool::weighted(0.8),
    )
        .prop_map(
            |(position, direction, speed, flow_rate, color, open)| TapParams {
                position,
                direction,
                speed,
                flow_rate,
                color,
                open,
                ..TapParams::default()
            },
        )
}

fn shape() -> impl Strategy<Value = Shape> {
    let radius = || 0.02f32..0.08;
    let height = || 0.05f32..0.15;
    // A point, a bottom too small to make a ring (down to f32's smallest), or a ring.
    let bottom = prop_oneof![
        Just(0.0_f32),
        log_uniform(1e-45, 1e-6).prop_map(|r| r as f32),
        0.0f32..0.08
    ];
    prop_oneof![
        (radius(), height()).prop_map(|(radius, height)| Shape::Cup { radius, height }),
        (radius(), height(), 0.0f32..0.5).prop_map(|(radius, height, spout)| Shape::Beaker {
            radius,
            height,
            spout
        }),
        (bottom, radius(), height()).prop_map(|(bottom, top, height)| Shape::Cone {
            bottom,
            top,
            height
        }),
        vec3(0.05..0.4, 0.05..0.3, 0.05..0.4).prop_map(Shape::Box),
    ]
}

fn container_spec() -> impl Strategy<Value = ContainerSpec> {
    let fill = prop_oneof![Just(0.0), Just(1.0), 0.0..1.0];
    let filter = prop_oneof![Just(None), Just(Some(OneEuroParams::default()))];
    (
        shape(),
        8u32..=24,
        near(),
        rotation(),
        fill,
        filter,
        0.0..0.2,
    )
        .prop_map(
            |(shape, segments, position, rotation, fill, filter, max_extrapolation)| {
                ContainerSpec {
                    shape,
                    segments,
                    pose: Pose { position, rotation },
                    fill,
                    track: TrackParams {
                        filter,
                        max_extrapolation,
                    },
                }
            },
        )
}

/// Mostly with the first tap open over the first container, standing nearly upright, so that
/// streams are caught.
fn scene() -> impl Strategy<Value = Scene> {
    (
        world_params(),
        vec(tap_params(), 0..=3),
        vec(container_spec(), 0..=3),
        prop::bool::weighted(0.6),
        (0.05f32..0.5, log_uniform(1e-7, 1e-4), turn(0.3)),
    )
        .prop_map(
            |(params, mut taps, mut containers, aligned, (above, q, tilt))| {
                if let (true, Some(tap), Some(c)) =
                    (aligned, taps.first_mut(), containers.first_mut())
                {
                    c.pose.rotation = tilt;
                    tap.position = c.pose.position + Vec3::new(0.0, above, 0.0);
                    tap.direction = Vec3::NEG_Y;
                    tap.flow_rate = q;
                    tap.open = true;
                }
                Scene {
                    params,
                    taps,
                    containers,
                }
            },
        )
}

/// A call between steps (never a step).
fn call() -> impl Strategy<Value = Op> {
    let index = || 0usize..8;
    prop_oneof![
        3 => (index(), place(), rotation()).prop_map(|(container, position, rotation)| {
            Op::SetPose { container, position, rotation }
        }),
        3 => (index(), -0.05..0.5, place(), rotation()).prop_map(
            |(container, ahead, position, rotation)| Op::Feed {
                container, ahead, position, rotation, relative: false
            }
        ),
        6 => (index(), 0.0..0.1, vec3(-0.02..0.02, -0.02..0.02, -0.02..0.02), turn(0.2))
            .prop_map(|(container, ahead, position, rotation)| Op::Feed {
                container, ahead, position, rotation, relative: true
            }),
        2 => (index(), -0.05..0.2, vec((0.0..0.05, place(), rotation()), 1..6)).prop_map(
            |(container, ahead, rows)| Op::Track { container, ahead, rows }
        ),
        3 => (index(), any::<bool>()).prop_map(|(tap, open)| Op::Open { tap, open }),
        2 => (index(), flow_rate()).prop_map(|(tap, rate)| Op::FlowRate { tap, rate }),
        1 => index().prop_map(Op::RemoveTap),
        1 => index().prop_map(Op::RemoveContainer),
    ]
}

/// `n` frame times, s: each anywhere in the whole range of `dt`, [1e-6, 1] (log-uniform), or a
/// steady rate (any, or a display's 30–240 Hz) jittering up to tenfold either way, clamped to
/// the same range.
fn frame_times(n: usize) -> impl Strategy<Value = Vec<f64>> {
    use pourkit::limits::DT;
    let steady = |lo: f64, hi: f64| {
        (log_uniform(lo, hi), vec(-1.0f64..1.0, n)).prop_map(|(base, jitter)| {
            jitter
                .into_iter()
                .map(|j| (base * 10f64.powf(j)).clamp(DT.min, DT.max))
                .collect()
        })
    };
    prop_oneof![
        vec(log_uniform(DT.min, DT.max), n),
        steady(DT.min, DT.max),
        steady(1.0 / 240.0, 1.0 / 30.0),
    ]
}

/// Up to `frames` frames: a few calls, then a step.
fn run(frames: usize) -> impl Strategy<Value = Run> {
    let calls = vec(vec(call(), 0..3), 1..=frames);
    (scene(), calls)
        .prop_flat_map(|(scene, calls)| {
            let n = calls.len();
            (Just(scene), Just(calls), frame_times(n))
        })
        .prop_map(|(scene, calls, dts)| {
            let ops = calls
                .into_iter()
                .zip(dts)
                .flat_map(|(mut frame, dt)| {
                    frame.push(Op::Step(dt));
                    frame
                })
                .collect();
            Run { scene, ops }
        })
}

// Checks.

fn finite_in_unit(c: Vec4, what: &str) {
    assert!(
        c.is_finite()
            && c.cmpge(Vec4::splat(-1e-6)).all()
            && c.cmple(Vec4::splat(1.0 + 1e-6)).all(),
        "{what} colour {c}"
    );
}

/// Every read-out beyond [`sane`]'s: velocities, colours, capacities, rims and outlets.
fn read_outs_are_finite(world: &World) {
    for s in world.segments() {
        for p in s.particles() {
            assert!(world.key_particle_velocity(p).is_finite(), "{p:?}");
            finite_in_unit(p.color(), "key particle");
        }
    }
    world
        .dense_particle_colors()
        .for_each(|c| finite_in_unit(c, "dense particle"));
    for (_, c) in world.containers() {
        assert!(c.linear_velocity().is_finite() && c.angular_velocity().is_finite());
        let capacity = c.capacity();
        assert!(
            capacity.is_finite()
                && capacity >= 0.0
                && capacity <= c.cavity().volume() * (1.0 + 1e-9),
            "capacity {capacity:e} of a {:e} m³ cavity",
            c.cavity().volume()
        );
        assert!(c.level().area.is_finite() && c.level().area >= 0.0);
        finite_in_unit(c.color(), "held");
        assert!(c.rim_in_world().all(|p| p.is_finite()));
    }
    for (_, position, velocity, radius) in world.flowing_outlets() {
        assert!(position.is_finite() && velocity.is_finite());
        assert!(
            radius.is_finite() && radius >= 0.0,
            "outlet radius {radius}"
        );
    }
}

fn mesh_is_sound(mesh: &MeshBuffers, what: &str) {
    assert!(
        mesh.positions
            .iter()
            .chain(&mesh.normals)
            .all(|v| v.is_finite()),
        "{what}: non-finite vertex"
    );
    assert!(mesh.is_empty() || mesh.is_closed(), "{what}: not closed");
}

/// The meshes of the state: every envelope and held body finite and closed.
fn meshes_are_sound(world: &World) {
    for (id, mesh) in world_envelopes(world, &EnvelopeParams::default()) {
        mesh_is_sound(&mesh, &format!("envelope of {id:?}"));
    }
    for (id, c) in world.containers() {
        mesh_is_sound(&container_liquid(c, 0.01), &format!("liquid of {id:?}"));
    }
}

/// What a step is checked against.
struct Before {
    ledger: pourkit::Ledger,
    /// Each container's volume and its capacity at its pose before the step.
    held: Vec<(ContainerId, f64, f64)>,
}

impl Before {
    fn of(world: &World) -> Self {
        Self {
            ledger: world.ledger(),
            held: world
                .containers()
                .map(|(id, c)| (id, c.volume(), c.capacity()))
                .collect(),
        }
    }
}

/// A step's stats agree with the ledger's change, and each container's volume stays between
/// the bounds in the module's docs.
fn step_is_accounted(before: &Before, world: &World, stats: &StepStats) {
    let (l0, l1) = (&before.ledger, world.ledger());
    let tol = 1e-12 * (l1.initial + l1.emitted);
    let near = |got: f64, want: f64, what: &str| {
        assert!(
            (got - want).abs() <= tol,
            "{what}: ledger moved {got:e}, stats say {want:e} ({stats:?})"
        );
    };
    near(l1.emitted - l0.emitted, stats.emitted, "emitted");
    near(l1.spilled - l0.spilled, stats.spilled, "spilled");
    near(l1.held - l0.held, stats.caught - stats.poured, "held");
    for v in [stats.emitted, stats.spilled, stats.caught, stats.poured] {
        assert!(v.is_finite() && v >= 0.0, "{stats:?}");
    }
    assert_eq!(stats.key_particles, world.key_particle_count());
    assert_eq!(stats.segments, world.segments().len());
    assert_eq!(stats.dense_particles, world.dense_particle_count());
    for &(id, was, could) in &before.held {
        let c = world.container(id).expect("a step removes no container");
        let (held, capacity) = (c.volume(), c.capacity());
        let slack = 1e-12 * c.cavity().volume().max(was);
        // A level surface never pours below the capacity at either end of the step (the pose
        // moves from one to the other during it); a sloshing or swirling one rises over the lip
        // on one side and spills sooner (by design), so only the bound above holds.
        let liquid = &world.params().liquid;
        let level = !(liquid.slosh || liquid.swirl);
        assert!(
            !level || held >= was.min(capacity).min(could) - slack,
            "t = {}: poured below capacity: {was:e} -> {held:e}, capacity {capacity:e}",
            world.time()
        );
        assert!(
            held <= was.max(capacity) + stats.caught + slack,
            "t = {}: {was:e} -> {held:e}, capacity {capacity:e}, caught {:e}",
            world.time(),
            stats.caught
        );
    }
}

/// Runs `run`, checking after every call.
fn run_checked(run: &Run) {
    let (mut world, mut ids) = run.scene.build();
    sane(&world);
    for op in &run.ops {
        let before = Before::of(&world);
        let stats = apply(&mut world, &mut ids, op).expect("a valid call");
        if let Some(stats) = stats {
            step_is_accounted(&before, &world, &stats);
        }
        sane(&world);
        read_outs_are_finite(&world);
    }
    meshes_are_sound(&world);
}

/// Runs the first `n` calls of `run`, checking only plausibility (which needs to have seen
/// every step's sources).
fn run_prefix(run: &Run, n: usize) -> (World, Ids) {
    let (mut world, mut ids) = run.scene.build();
    for op in run.ops.iter().take(n) {
        apply(&mut world, &mut ids, op).expect("a valid call");
        super::plausible::check(&world);
    }
    (world, ids)
}

proptest! {
    #![proptest_config(config(48))]

    #[test]
    fn random_scenes_keep_the_ledger_and_every_read_out_finite(run in run(30)) {
        run_checked(&run);
    }

    #[test]
    fn a_clone_stepped_alike_and_a_replay_stay_equal(run in run(24), split in any::<usize>()) {
        let split = split % (run.ops.len() + 1);
        let (mut a, mut ids_a) = run_prefix(&run, split);
        let (mut b, mut ids_b) = (a.clone(), ids_a.clone());
        prop_assert!(a == b);
        for op in &run.ops[split..] {
            let (ra, rb) = (apply(&mut a, &mut ids_a, op), apply(&mut b, &mut ids_b, op));
            prop_assert_eq!(ra, rb);
            prop_assert!(a == b, "the clone differs after {:?}", op);
        }
        let (c, _) = run_prefix(&run, run.ops.len());
        prop_assert!(a == c, "a replay from scratch differs");
        // Bit for bit, signs of zeros included: `{:?}` prints every f32 and f64 exactly.
        prop_assert_eq!(format!("{:?}", a), format!("{:?}", c));
        prop_assert_eq!(ids_a, ids_b);
    }
}

// Bad input.

fn non_finite() -> impl Strategy<Value = f64> {
    prop::sample::select(vec![f64::NAN, f64::INFINITY, f64::NEG_INFINITY])
}

/// A point with one component NaN or infinite.
fn bad_vec3() -> impl Strategy<Value = Vec3> {
    (near(), 0usize..3, non_finite()).prop_map(|(mut v, i, bad)| {
        v[i] = bad as f32;
        v
    })
}

/// A quaternion that names no rotation: all zero (either sign), or a component not finite.
fn bad_rotation() -> impl Strategy<Value = Quat> {
    let broken = (rotation(), 0usize..4, non_finite()).prop_map(|(q, i, bad)| {
        let mut a = q.to_array();
        a[i] = bad as f32;
        Quat::from_array(a)
    });
    prop_oneof![
        Just(Quat::from_xyzw(0.0, 0.0, 0.0, 0.0)),
        Just(Quat::from_xyzw(-0.0, 0.0, -0.0, -0.0)),
        broken,
    ]
}

/// Negative (finite) or not finite.
fn bad_non_negative() -> impl Strategy<Value = f64> {
    prop_oneof![log_uniform(1e-12, 10.0).prop_map(|x| -x), non_finite()]
}

/// Zero, negative or not finite.
fn bad_positive() -> impl Strategy<Value = f64> {
    prop_oneof![Just(0.0), Just(-0.0), bad_non_negative()]
}

/// Step lengths the world refuses: not positive, not finite, or outside f32's normal range
/// (the step runs in f32), which the error names as `[f32::MIN_POSITIVE, f32::MAX]`.
fn bad_dt() -> impl Strategy<Value = f64> {
    prop_oneof![
        bad_positive(),
        log_uniform(1e-300, 1e-39),
        Just(f64::from(f32::MIN_POSITIVE) * 0.5),
        log_uniform(1e39, 1e300),
        Just(f64::MAX),
    ]
}

/// `x` in f32, as bad as it was: a negative number that would round to -0 becomes the
/// negative normal f32 nearest 0.
fn bad_f32(x: f64) -> f32 {
    if x < 0.0 {
        (x as f32).min(-f32::MIN_POSITIVE)
    } else {
        x as f32
    }
}

fn bad_color() -> impl Strategy<Value = Vec4> {
    let out = prop_oneof![
        log_uniform(1e-6, 10.0).prop_map(|x| -x),
        log_uniform(1e-6, 10.0).prop_map(|x| 1.0 + x),
        non_finite()
    ];
    (color(), 0usize..4, out).prop_map(|(mut c, i, bad)| {
        c[i] = bad as f32;
        c
    })
}

#[derive(Debug, Clone)]
enum TapFault {
    Position(Vec3),
    Direction(Vec3),
    Speed(f64),
    FlowRate(f64),
    Color(Vec4),
}

fn bad_tap() -> impl Strategy<Value = TapParams> {
    let fault = prop_oneof![
        bad_vec3().prop_map(TapFault::Position),
        prop_oneof![Just(Vec3::ZERO), Just(Vec3::splat(-0.0)), bad_vec3()]
            .prop_map(TapFault::Direction),
        bad_non_negative().prop_map(TapFault::Speed),
        bad_non_negative().prop_map(TapFault::FlowRate),
        bad_color().prop_map(TapFault::Color),
    ];
    (tap_params(), fault).prop_map(|(mut tap, fault)| {
        match fault {
            TapFault::Position(v) => tap.position = v,
            TapFault::Direction(v) => tap.direction = v,
            TapFault::Speed(s) => tap.speed = bad_f32(s),
            TapFault::FlowRate(q) => tap.flow_rate = q,
            TapFault::Color(c) => tap.color = c,
        }
        tap
    })
}

#[derive(Debug, Clone)]
enum ContainerFault {
    /// Fraction of the cavity's volume: negative, not finite, or over 1.
    Fill(f64),
    Position(Vec3),
    Rotation(Quat),
    Color(Vec4),
    MaxExtrapolation(f64),
    Filter(OneEuroParams),
}

fn bad_filter() -> impl Strategy<Value = OneEuroParams> {
    let d = OneEuroParams::default();
    prop_oneof![
        bad_positive().prop_map(move |x| OneEuroParams {
            min_cutoff: bad_f32(x),
            ..d
        }),
        bad_non_negative().prop_map(move |x| OneEuroParams {
            beta: bad_f32(x),
            ..d
        }),
        bad_positive().prop_map(move |x| OneEuroParams {
            derivative_cutoff: bad_f32(x),
            ..d
        }),
    ]
}

fn bad_container() -> impl Strategy<Value = ContainerParams> {
    let fault = prop_oneof![
        prop_oneof![
            bad_non_negative(),
            log_uniform(1e-9, 10.0).prop_map(|x| 1.0 + x)
        ]
        .prop_map(ContainerFault::Fill),
        bad_vec3().prop_map(ContainerFault::Position),
        bad_rotation().prop_map(ContainerFault::Rotation),
        bad_color().prop_map(ContainerFault::Color),
        bad_non_negative().prop_map(ContainerFault::MaxExtrapolation),
        bad_filter().prop_map(ContainerFault::Filter),
    ];
    (container_spec(), fault).prop_map(|(spec, fault)| {
        let mut params = spec.params();
        match fault {
            ContainerFault::Fill(f) => params.volume = f * params.cavity.volume(),
            ContainerFault::Position(v) => params.pose.position = v,
            ContainerFault::Rotation(q) => params.pose.rotation = q,
            ContainerFault::Color(c) => params.color = c,
            ContainerFault::MaxExtrapolation(x) => params.track.max_extrapolation = x,
            ContainerFault::Filter(f) => params.track.filter = Some(f),
        }
        params
    })
}

/// Rows of a track, one of them bad: a non-finite number, a zero quaternion, or a time
/// before the row above.
fn bad_rows() -> impl Strategy<Value = Vec<[f64; 8]>> {
    let row = (0.0..0.05, near(), rotation()).prop_map(|(gap, p, q)| {
        let [x, y, z] = p.to_array().map(f64::from);
        let [qx, qy, qz, qw] = q.to_array().map(f64::from);
        [gap, x, y, z, qx, qy, qz, qw]
    });
    #[derive(Debug, Clone)]
    enum Fault {
        Number(usize, f64),
        ZeroQuaternion,
        Backwards(f64),
    }
    let fault = prop_oneof![
        (0usize..8, non_finite()).prop_map(|(i, x)| Fault::Number(i, x)),
        Just(Fault::ZeroQuaternion),
        log_uniform(1e-9, 1.0).prop_map(Fault::Backwards),
    ];
    (vec(row, 2..6), any::<usize>(), fault).prop_map(|(mut rows, at, fault)| {
        // Gaps to times, from 1 s on (after any sample fed before).
        let mut time = 1.0;
        for r in &mut rows {
            time += r[0];
            r[0] = time;
        }
        let at = at % rows.len();
        match fault {
            Fault::Number(i, x) => rows[at][i] = x,
            Fault::ZeroQuaternion => rows[at][4..].fill(0.0),
            Fault::Backwards(back) => {
                let at = at.max(1);
                rows[at][0] = rows[at - 1][0] - back;
            }
        }
        rows
    })
}

/// One refused call. Indices pick a tap or container as in [`Op`].
#[derive(Debug, Clone)]
enum Bad {
    Step(f64),
    AddTap(TapParams),
    AddContainer(ContainerParams),
    FlowRate(usize, f64),
    SetPose(usize, Vec3, Quat),
    Feed(usize, f64, Vec3, Quat),
    /// A sample `back` s before the one fed just before.
    FeedBackwards(usize, f64),
    Track(usize, Vec<[f64; 8]>),
    /// A call naming a tap removed just before (0 open, 1 flow rate, 2 remove, 3 read).
    StaleTap(usize, u8),
    /// A call naming a container removed just before (0 set, 1 feed, 2 track, 3 remove, 4 read).
    StaleContainer(usize, u8),
}

fn bad() -> impl Strategy<Value = Bad> {
    let index = || 0usize..8;
    let pose = prop_oneof![(bad_vec3(), rotation()), (near(), bad_rotation())];
    let sample = prop_oneof![
        (non_finite(), near(), rotation()),
        (Just(1.0), bad_vec3(), rotation()),
        (Just(1.0), near(), bad_rotation()),
    ];
    prop_oneof![
        bad_dt().prop_map(Bad::Step),
        bad_tap().prop_map(Bad::AddTap),
        bad_container().prop_map(Bad::AddContainer),
        (index(), bad_non_negative()).prop_map(|(i, q)| Bad::FlowRate(i, q)),
        (index(), pose).prop_map(|(i, (p, q))| Bad::SetPose(i, p, q)),
        (index(), sample).prop_map(|(i, (t, p, q))| Bad::Feed(i, t, p, q)),
        (index(), log_uniform(1e-12, 10.0)).prop_map(|(i, back)| Bad::FeedBackwards(i, back)),
        (index(), bad_rows()).prop_map(|(i, rows)| Bad::Track(i, rows)),
        (index(), 0u8..4).prop_map(|(i, call)| Bad::StaleTap(i, call)),
        (index(), 0u8..5).prop_map(|(i, call)| Bad::StaleContainer(i, call)),
    ]
}

impl Bad {
    /// Makes the valid changes the bad call needs (a tap or container to name, a sample to go
    /// back from, an id to go stale), then returns the call to refuse.
    fn prepare(
        &self,
        world: &mut World,
        ids: &mut Ids,
    ) -> impl FnOnce(&mut World) -> Result<(), PourError> + use<> {
        if ids.taps.is_empty() {
            ids.taps
                .push(world.add_tap(TapParams::default()).expect("tap"));
        }
        if ids.containers.is_empty() {
            let cup = Arc::new(Cavity::cup(0.04, 0.1, 16).expect("cup"));
            ids.containers
                .push((add(world, cup, Vec3::ZERO, 0.0), f64::NEG_INFINITY));
        }
        let tap = |i: usize| ids.taps[i % ids.taps.len()];
        let container = |i: usize| ids.containers[i % ids.containers.len()];
        let bad = self.clone();
        let (tap, (container, last)) = match bad {
            Bad::FlowRate(i, _) | Bad::StaleTap(i, _) => (tap(i), container(0)),
            Bad::SetPose(i, ..)
            | Bad::Feed(i, ..)
            | Bad::FeedBackwards(i, _)
            | Bad::Track(i, _)
            | Bad::StaleContainer(i, _) => (tap(0), container(i)),
            _ => (tap(0), container(0)),
        };
        // The time of the last sample fed to `container`, or later: bad tracks are dated after it.
        let mut last = last.max(world.time());
        match bad {
            Bad::StaleTap(..) => drop(world.remove_tap(tap).expect("remove")),
            Bad::StaleContainer(..) => world.remove_container(container).expect("remove"),
            Bad::FeedBackwards(..) => {
                last += 0.1;
                world
                    .feed_container_pose(container, last, Vec3::Y, Quat::IDENTITY)
                    .expect("feed");
            }
            _ => {}
        }
        move |world: &mut World| match bad {
            Bad::Step(dt) => world.step(dt).map(drop),
            Bad::AddTap(params) => world.add_tap(params).map(drop),
            Bad::AddContainer(params) => world.add_container(params).map(drop),
            Bad::FlowRate(_, q) => world.set_tap_flow_rate(tap, q),
            Bad::SetPose(_, p, q) => world.set_container_pose(container, p, q),
            Bad::Feed(_, t, p, q) => {
                let t = if t.is_finite() { world.time() + t } else { t };
                world.feed_container_pose(container, t, p, q)
            }
            Bad::FeedBackwards(_, back) => {
                world.feed_container_pose(container, last - back, Vec3::Y, Quat::IDENTITY)
            }
            Bad::Track(_, mut rows) => {
                for r in &mut rows {
                    r[0] += last;
                }
                world.feed_container_track(container, &rows)
            }
            Bad::StaleTap(_, call) => match call {
                0 => world.set_tap_open(tap, true),
                1 => world.set_tap_flow_rate(tap, 1e-6),
                2 => world.remove_tap(tap).map(drop),
                _ => world.tap(tap).map(drop),
            },
            Bad::StaleContainer(_, call) => {
                let later = last + 1.0;
                match call {
                    0 => world.set_container_pose(container, Vec3::Y, Quat::IDENTITY),
                    1 => world.feed_container_pose(container, later, Vec3::Y, Quat::IDENTITY),
                    2 => world.feed_container_track(
                        container,
                        &[[later, 0.0, 0.1, 0.0, 0.0, 0.0, 0.0, 1.0]],
                    ),
                    3 => world.remove_container(container),
                    _ => world.container(container).map(drop),
                }
            }
        }
    }
}

#[derive(Debug, Clone)]
enum WorldFault {
    Gravity(Vec3),
    GroundHeight(f64),
    JoinDistance(f64),
    ParticlesPerMl(f64),
    Spread(f64),
}

proptest! {
    #![proptest_config(config(64))]

    #[test]
    fn bad_input_is_refused_and_changes_nothing(
        run in run(12),
        split in any::<usize>(),
        bad in bad(),
    ) {
        let (mut world, mut ids) = run_prefix(&run, split % (run.ops.len() + 1));
        let call = bad.prepare(&mut world, &mut ids);
        let before = world.clone();
        let result = call(&mut world);
        prop_assert!(result.is_err(), "accepted: {:?}", bad);
        prop_assert!(world == before, "{:?} changed the world", bad);
        // And the world goes on.
        world.step(1.0 / 60.0).expect("step");
        sane(&world);
    }

    #[test]
    fn bad_world_params_are_refused(
        params in world_params(),
        fault in prop_oneof![
            bad_vec3().prop_map(WorldFault::Gravity),
            non_finite().prop_map(WorldFault::GroundHeight),
            bad_positive().prop_map(WorldFault::JoinDistance),
            bad_positive().prop_map(WorldFault::ParticlesPerMl),
            bad_non_negative().prop_map(WorldFault::Spread),
        ],
    ) {
        let mut params = params;
        match fault {
            WorldFault::Gravity(g) => params.gravity = g,
            WorldFault::GroundHeight(h) => params.ground_height = h as f32,
            WorldFault::JoinDistance(d) => params.join_distance = bad_f32(d),
            WorldFault::ParticlesPerMl(n) => params.particles_per_ml = n,
            WorldFault::Spread(s) => params.spread = bad_f32(s),
        }
        prop_assert!(World::new(params.clone()).is_err(), "accepted {:?}", params);
    }
}
