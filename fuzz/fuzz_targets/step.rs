//! Fuzzes the core's public step and pose API: the fuzzer's bytes decode (`arbitrary`) into a
//! world and a sequence of calls (add and remove taps and containers, set and feed poses and
//! tracks, open, close, set flow rates, step), every number either any bit pattern (NaN,
//! infinities, subnormals, 1e308) or a small one where scenes live. After each call:
//!
//! - nothing panics;
//! - an `Err` leaves the world as it was (equal to a clone taken before the call);
//! - while every accepted number lies in the [`Envelope`], an `Ok` leaves the ledger balanced
//!   (relative imbalance < 1e-12), every read-out finite, no volume negative, and no liquid
//!   faster than it could be (the integration tests' plausibility bound on speeds);
//! - at the end, the same calls on a fresh world give the same world.
//!
//! The core refuses every number outside its documented range (`pourkit::limits`: dt in
//! [1e-6, 1] s, flow rates up to 1e-2 m³/s, speeds up to 100 m/s, sizes in [1e-4, 10] m, ...),
//! and the small numbers are drawn over those whole ranges, so finiteness is asserted for every
//! accepted call; only positions and poses (their magnitude is not bounded by a range) are
//! held to the envelope's 10 km.
//!
//! The dense model makes `flow · dt / particle volume` particles a step by design; the world's
//! particle budget is set to [`BUDGET`], so that an input explores behaviour (the budget's
//! policy included) rather than memory.

#![no_main]

use std::sync::Arc;

use arbitrary::Arbitrary;
use libfuzzer_sys::fuzz_target;
use pourkit::glam::{Quat, Vec3, Vec4};
use pourkit::{
    Cavity, ContainerId, ContainerParams, FallingModel, OneEuroParams, Opening, Pose, PourError,
    TapId, TapParams, TrackParams, World, WorldParams,
};

/// The world's particle budget (`WorldParams::max_particles`) in the fuzzed worlds.
const BUDGET: usize = 20_000;

/// Where finiteness is asserted: magnitudes a scene may have (10 km from the origin is a hard
/// case of the tests), well inside what f32 and f64 hold. Every other number is held to its
/// range by the core itself.
struct Envelope;

impl Envelope {
    /// Coordinates of taps, containers and poses, m.
    const COORDINATE: f64 = 1e4;
    /// How long a track is extrapolated, s (no range of the core's).
    const OTHER: f64 = 1e3;

    fn within(x: f64, most: f64) -> bool {
        x.abs() <= most
    }

    fn point(v: [Num; 3], scale: f64) -> bool {
        v.iter()
            .all(|n| Self::within(f64::from(n.get32(scale)), Self::COORDINATE))
    }
}

/// A number from the fuzzer: any f64 bit pattern, or a small one (`k / 32768 · scale`), which
/// coverage reaches more easily than the few useful values among all bit patterns.
#[derive(Arbitrary, Debug, Clone, Copy)]
enum Num {
    Raw(f64),
    Near(i16),
}

impl Num {
    fn get(self, scale: f64) -> f64 {
        match self {
            Num::Raw(x) => x,
            Num::Near(k) => f64::from(k) / 32768.0 * scale,
        }
    }

    fn get32(self, scale: f64) -> f32 {
        self.get(scale) as f32
    }
}

fn vec3(v: [Num; 3], scale: f64) -> Vec3 {
    Vec3::from_array(v.map(|n| n.get32(scale)))
}

fn vec4(v: [Num; 4], scale: f64) -> Vec4 {
    Vec4::from_array(v.map(|n| n.get32(scale)))
}

fn quat(q: [Num; 4]) -> Quat {
    Quat::from_array(q.map(|n| n.get32(1.0)))
}

#[derive(Arbitrary, Debug)]
enum Shape {
    Cup([Num; 2], u8),
    Beaker([Num; 3], u8),
    Cone([Num; 3], u8),
    Box([Num; 3]),
    /// A box whose eight corners are moved: a watertight mesh of any shape, even folded.
    Warped([Num; 3], Box<[[Num; 3]; 8]>),
}

impl Shape {
    fn cavity(&self) -> Result<Cavity, PourError> {
        let segments = |n: u8| u32::from(n % 40);
        match *self {
            Shape::Cup([r, h], n) => Cavity::cup(r.get32(SIZE), h.get32(SIZE), segments(n)),
            Shape::Beaker([r, h, d], n) => {
                Cavity::beaker(r.get32(SIZE), h.get32(SIZE), d.get32(SIZE), segments(n))
            }
            Shape::Cone([r0, r1, h], n) => {
                Cavity::cone(r0.get32(SIZE), r1.get32(SIZE), h.get32(SIZE), segments(n))
            }
            Shape::Box(size) => Cavity::cuboid(vec3(size, 0.5)),
            Shape::Warped(size, ref moves) => {
                let cube = Cavity::cuboid(vec3(size, 0.5))?;
                let solid = cube.solid();
                let vertices = solid
                    .vertices()
                    .iter()
                    .zip(moves.iter().cycle())
                    .map(|(&v, &m)| v + vec3(m, 0.05))
                    .collect();
                let opening = (0..solid.triangles().len())
                    .filter(|&t| cube.is_opening(t))
                    .map(|t| t as u32)
                    .collect();
                Cavity::from_mesh(
                    vertices,
                    solid.triangles().to_vec(),
                    Opening::Faces(opening),
                )
            }
        }
    }
}

/// Scale of the small sizes of the ready-made cavities, m: over their whole range, 10 m (a
/// drawn size `k / 32768 · 10`, so from 0.3 mm up).
const SIZE: f64 = 10.0;

#[derive(Arbitrary, Debug)]
struct Scene {
    dense: bool,
    join_distance: Num,
    particles_per_ml: Num,
    spread: Num,
    seed: u64,
}

#[derive(Arbitrary, Debug)]
struct NewContainer {
    shape: Shape,
    position: [Num; 3],
    rotation: [Num; 4],
    fill: Num,
    color: [Num; 4],
    filter: Option<[Num; 3]>,
    max_extrapolation: Num,
}

/// One call. `u8`s pick a tap or container among all ever added (removed ones too, whose
/// calls must be refused).
#[derive(Arbitrary, Debug)]
enum Call {
    /// A tap at `[x, y, z]` pointing `[dx, dy, dz]`, with `[speed, flow rate]`.
    AddTap([Num; 3], [Num; 3], [Num; 2], [Num; 4], bool),
    RemoveTap(u8),
    SetOpen(u8, bool),
    SetFlowRate(u8, Num),
    AddContainer(Box<NewContainer>),
    RemoveContainer(u8),
    SetPose(u8, [Num; 3], [Num; 4]),
    /// A sample at the world's time plus `ahead` (or the raw time).
    FeedPose(u8, Num, [Num; 3], [Num; 4]),
    FeedTrack(u8, Vec<[Num; 8]>),
    Step(Num),
}

#[derive(Arbitrary, Debug)]
struct Input {
    scene: Scene,
    calls: Vec<Call>,
}

impl Call {
    /// Whether every number of the call lies in the [`Envelope`] (NaN does not).
    fn within(&self) -> bool {
        use Envelope as E;
        match *self {
            Call::AddTap(at, ..) => E::point(at, 1.0),
            Call::AddContainer(ref c) => {
                E::point(c.position, 1.0) && E::within(c.max_extrapolation.get(0.2), E::OTHER)
            }
            Call::SetPose(_, p, _) | Call::FeedPose(_, _, p, _) => E::point(p, 1.0),
            Call::FeedTrack(_, ref rows) => rows
                .iter()
                .all(|r| r[1..4].iter().all(|n| E::within(n.get(1.0), E::COORDINATE))),
            Call::Step(_)
            | Call::SetFlowRate(..)
            | Call::RemoveTap(_)
            | Call::SetOpen(..)
            | Call::RemoveContainer(_) => true,
        }
    }
}

/// The handles of every tap and container ever added.
#[derive(Default)]
struct Ids {
    taps: Vec<TapId>,
    containers: Vec<ContainerId>,
}

fn pick<T: Copy>(items: &[T], i: u8) -> Option<T> {
    (!items.is_empty()).then(|| items[usize::from(i) % items.len()])
}

/// Makes one call; `None` where it names nothing yet.
fn call(world: &mut World, ids: &mut Ids, call: &Call) -> Option<Result<(), PourError>> {
    Some(match *call {
        Call::AddTap(at, toward, [speed, rate], color, open) => world
            .add_tap(TapParams {
                position: vec3(at, 1.0),
                direction: vec3(toward, 1.0),
                speed: speed.get32(100.0),
                flow_rate: rate.get(1e-2),
                color: vec4(color, 1.0),
                open,
                ..TapParams::default()
            })
            .map(|id| ids.taps.push(id)),
        Call::RemoveTap(i) => world.remove_tap(pick(&ids.taps, i)?).map(drop),
        Call::SetOpen(i, open) => world.set_tap_open(pick(&ids.taps, i)?, open),
        Call::SetFlowRate(i, q) => world.set_tap_flow_rate(pick(&ids.taps, i)?, q.get(1e-2)),
        Call::AddContainer(ref c) => c.shape.cavity().and_then(|cavity| {
            let cavity = Arc::new(cavity);
            let params = ContainerParams {
                pose: Pose {
                    position: vec3(c.position, 1.0),
                    rotation: quat(c.rotation),
                },
                volume: c.fill.get(1.0) * cavity.volume(),
                color: vec4(c.color, 1.0),
                track: TrackParams {
                    filter: c.filter.map(|[m, b, d]| OneEuroParams {
                        min_cutoff: m.get32(10.0),
                        beta: b.get32(100.0),
                        derivative_cutoff: d.get32(10.0),
                    }),
                    max_extrapolation: c.max_extrapolation.get(0.2),
                },
                ..ContainerParams::new(cavity)
            };
            world
                .add_container(params)
                .map(|id| ids.containers.push(id))
        }),
        Call::RemoveContainer(i) => world.remove_container(pick(&ids.containers, i)?),
        Call::SetPose(i, p, q) => {
            world.set_container_pose(pick(&ids.containers, i)?, vec3(p, 1.0), quat(q))
        }
        Call::FeedPose(i, t, p, q) => {
            let time = match t {
                Num::Raw(t) => t,
                Num::Near(_) => world.time() + t.get(0.5),
            };
            world.feed_container_pose(pick(&ids.containers, i)?, time, vec3(p, 1.0), quat(q))
        }
        Call::FeedTrack(i, ref rows) => {
            let mut time = world.time();
            let rows: Vec<[f64; 8]> = rows
                .iter()
                .map(|row| {
                    let mut r = row.map(|n| n.get(1.0));
                    if let Num::Near(_) = row[0] {
                        time += r[0].abs() * 0.1;
                        r[0] = time;
                    }
                    r
                })
                .collect();
            world.feed_container_track(pick(&ids.containers, i)?, &rows)
        }
        Call::Step(dt) => world.step(dt.get(1.0)).map(drop),
    })
}

fn finite_volume(v: f64, what: &str) {
    assert!(v.is_finite() && v >= 0.0, "{what}: {v:e}");
}

/// No liquid faster or further than it could be: the integration tests' bound.
#[path = "../../rust/pourkit/tests/it/plausible.rs"]
mod plausible;

/// What every accepted call must leave.
fn check(world: &World, plausible: &mut plausible::Plausible) {
    if let Err(e) = plausible.check(world) {
        panic!("{e}");
    }
    let l = world.ledger();
    assert!(l.relative_imbalance() < 1e-12, "ledger off: {l:?}");
    let parts = [l.initial, l.emitted, l.held, l.falling, l.spilled];
    parts.iter().for_each(|&v| finite_volume(v, "ledger"));
    for s in world.segments() {
        for p in s.particles() {
            let v = world.key_particle_velocity(p);
            assert!(
                p.position().is_finite() && v.is_finite(),
                "key particle {p:?}, v {v}"
            );
            finite_volume(p.volume(), "key particle");
            finite_volume(p.flux(), "key particle's flux");
            assert!(
                p.emitted() <= world.time() + 1e-9,
                "emitted later than now: {p:?}"
            );
        }
        let ordered = s
            .particles()
            .windows(2)
            .all(|w| w[0].emitted() <= w[1].emitted());
        assert!(ordered, "emission times out of order in {s:?}");
    }
    assert!(world.dense_particle_positions().all(|p| p.is_finite()));
    world
        .dense_particle_volumes()
        .for_each(|v| finite_volume(v, "dense particle"));
    for (id, c) in world.containers() {
        finite_volume(c.volume(), "held");
        finite_volume(c.capacity(), "capacity");
        let pose = c.pose();
        let moving = c.linear_velocity().is_finite() && c.angular_velocity().is_finite();
        assert!(
            pose.position.is_finite() && pose.rotation.is_finite() && moving,
            "{id:?}: pose {pose:?}, velocity {} {}",
            c.linear_velocity(),
            c.angular_velocity()
        );
        assert!(
            c.level_height().is_finite(),
            "{id:?}: level {}",
            c.level_height()
        );
    }
}

/// Runs `input`, checking every call; returns the final world.
fn run(input: &Input) -> Option<World> {
    let s = &input.scene;
    let params = WorldParams {
        model: if s.dense {
            FallingModel::DenseParticles
        } else {
            FallingModel::KeyParticles
        },
        join_distance: s.join_distance.get32(1.0),
        particles_per_ml: s.particles_per_ml.get(1e3),
        spread: s.spread.get32(10.0),
        seed: s.seed,
        max_particles: BUDGET,
        ..WorldParams::default()
    };
    let Ok(mut world) = World::new(params) else {
        return None;
    };
    let mut ids = Ids::default();
    let mut within = true;
    let mut plausible = plausible::Plausible::default();
    for c in &input.calls {
        let before = world.clone();
        match call(&mut world, &mut ids, c) {
            None => {}
            Some(Ok(())) => {
                within &= c.within();
                if within {
                    check(&world, &mut plausible);
                }
            }
            Some(Err(e)) => {
                assert!(!e.to_string().is_empty());
                assert!(same(&world, &before), "{e} changed the world");
            }
        }
    }
    Some(world)
}

/// Equal, or (outside the envelope, where NaN != NaN) equal in every printed bit.
fn same(a: &World, b: &World) -> bool {
    a == b || format!("{a:?}") == format!("{b:?}")
}

fuzz_target!(|input: Input| {
    if let Some(world) = run(&input) {
        let again = run(&input).expect("the same world");
        assert!(same(&world, &again), "the same calls gave another world");
    }
});
