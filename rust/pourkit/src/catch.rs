//! What falling liquid does where its path meets a container or the ground.
//!
//! Each step, a particle's path from its old to its new position is tested against every
//! container in that container's moving frame (old pose for the old position, new pose for the
//! new one), so a cup moved into a stream catches it and nothing tunnels through a wall:
//! - through the opening, going in: the particle is inside; it joins the held liquid when it
//!   reaches the surface, or the wall (the bottom, if the container is empty);
//! - through the opening, going out: it is free again;
//! - against the outside of a wall: it does not pass; it is put back just outside, its velocity
//!   into the wall (relative to the wall) removed, so it runs down the wall and drips off.
//!   Liquid that left a container over its lip does not run back along that container's own
//!   outside (no teapot effect): a pouring stream leaves the lip;
//! - across the ground: it is spilled.

use glam::Vec3;
use slotmap::SlotMap;

use crate::collide::{Broadphase, Ground, box_corners, world_bounds};
use crate::container::Container;
use crate::events::Source;
use crate::handles::ContainerId;
use crate::integrate::Motion;
use crate::mix::Composition;

/// How far outside a wall a particle that hit it is put back, m.
const WALL_MARGIN: f32 = 5e-4;

/// What becomes of a falling particle this step.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub(crate) enum Fate {
    /// Still falling.
    #[default]
    Falling,
    /// Joins the liquid held by this container. `Some(t)`: its path met the held liquid's
    /// surface (or, empty, the floor) at fraction `t` of the step's path, where it may splash;
    /// `None`: it ran into a wall first.
    Joins(ContainerId, Option<f32>),
    /// Reached the ground at fraction `t` of the step's path.
    Spilled(f32),
}

impl Fate {
    /// Whether the container it names, if any, is one that `known` knows.
    pub fn names_known(&self, known: &dyn Fn(ContainerId) -> bool) -> bool {
        match *self {
            Fate::Joins(id, _) => known(id),
            Fate::Falling | Fate::Spilled(_) => true,
        }
    }
}

/// Where a falling particle is with respect to the containers.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub(crate) struct Whereabouts {
    /// The container it fell into through the opening and has not yet joined.
    pub inside: Option<ContainerId>,
    /// The container whose lip it left, if any: it does not run back along its outside.
    pub source: Option<ContainerId>,
    /// Where its liquid came from, kept through cuts, break-up and splashes (unlike `source`,
    /// which a splash droplet does not keep): what its landing is booked to.
    pub from: Source,
}

impl Whereabouts {
    /// Whether every container it names is one that `known` knows.
    pub fn names_known(&self, known: &dyn Fn(ContainerId) -> bool) -> bool {
        self.inside.is_none_or(known) && self.source.is_none_or(known)
    }

    /// Forgets a container that was removed.
    pub fn forget(&mut self, id: ContainerId) {
        if self.inside == Some(id) {
            self.inside = None;
        }
        if self.source == Some(id) {
            self.source = None;
        }
    }
}

/// How a path is taken: `fresh` (placed this step: both ends in the current poses), `parcel`
/// (interpolated between key particles, over this part of the step: see
/// [`Obstacles::resolve_parcel`]).
#[derive(Debug, Clone, Copy)]
struct Path {
    fresh: bool,
    parcel: Option<(f32, f32)>,
}

/// The world's parts a particle can meet.
pub(crate) struct Obstacles<'a> {
    /// Every container, in the world's order.
    pub containers: Vec<(ContainerId, &'a Container)>,
    /// The same, by id.
    pub by_id: &'a SlotMap<ContainerId, Container>,
    /// Which of them a path may meet: updated with [`swept_bounds`] for this step.
    pub broadphase: &'a Broadphase,
    /// The candidates of the path being resolved: one buffer for all paths of a step, not one
    /// allocation per path.
    near: Vec<u32>,
    /// The most any container moved this step (m, at a corner of its bounds): below a
    /// threshold, [`Obstacles::near_moving`] needs no query.
    fastest: f32,
    pub ground: &'a Ground,
    pub gravity: Vec3,
    /// Length of the step just taken, s.
    pub step: f32,
}

/// How far a corner of `c`'s bounds moved this step, m (0 standing still).
fn moved(c: &Container) -> f32 {
    let (before, now) = (c.previous_pose(), c.pose());
    if before == now {
        return 0.0;
    }
    box_corners(c.collider().bounds())
        .map(|corner| {
            before
                .point_in_world(corner)
                .distance(now.point_in_world(corner))
        })
        .fold(0.0, f32::max)
}

/// Each container's world bounds swept from its previous to its current pose, in the world's
/// order: what the broadphase is built over.
pub(crate) fn swept_bounds(
    containers: &SlotMap<ContainerId, Container>,
) -> impl Iterator<Item = (Vec3, Vec3)> + '_ {
    containers.values().map(|c| {
        let bounds = c.collider().bounds();
        let now = world_bounds(&c.pose(), bounds);
        if c.previous_pose() == c.pose() {
            return now; // Standing still: one pose to bound.
        }
        let before = world_bounds(&c.previous_pose(), bounds);
        (before.0.min(now.0), before.1.max(now.1))
    })
}

impl<'a> Obstacles<'a> {
    /// The obstacles of a world whose containers have moved for this step, `broadphase` having
    /// been updated with their [`swept_bounds`].
    pub fn new(
        containers: &'a SlotMap<ContainerId, Container>,
        broadphase: &'a Broadphase,
        ground: &'a Ground,
        gravity: Vec3,
        step: f32,
    ) -> Self {
        Self {
            containers: containers.iter().collect(),
            by_id: containers,
            broadphase,
            near: Vec::new(),
            fastest: containers.values().map(moved).fold(0.0, f32::max),
            ground,
            gravity,
            step,
        }
    }

    /// Applies the rules above to one particle after it has moved. A `fresh` particle was
    /// placed during this step (its path runs from its outlet to where it was put), so both
    /// ends of its path are taken in the containers' current frames.
    pub fn resolve(&mut self, motion: &mut Motion, at: &mut Whereabouts, fresh: bool) -> Fate {
        self.resolve_path(
            motion,
            at,
            Path {
                fresh,
                parcel: None,
            },
        )
    }

    /// [`Obstacles::resolve`] for a parcel of liquid between two key particles, at a place
    /// interpolated between theirs, over the part `during` (fractions) of the step: a path
    /// that starts inside a cavity without having come in (its neighbours were outside) is
    /// outside it, so it does not count as standing there.
    pub fn resolve_parcel(
        &mut self,
        motion: &mut Motion,
        at: &mut Whereabouts,
        during: (f32, f32),
    ) -> Fate {
        let path = Path {
            fresh: false,
            parcel: Some(during),
        };
        self.resolve_path(motion, at, path)
    }

    fn resolve_path(&mut self, motion: &mut Motion, at: &mut Whereabouts, path: Path) -> Fate {
        if self.broadphase.is_exhaustive() {
            return self.resolve_among(self.containers.iter().copied(), motion, at, path);
        }
        let mut near = std::mem::take(&mut self.near);
        self.broadphase
            .candidates(motion.previous, motion.position, &mut near);
        let fate = self.resolve_among(
            near.iter().map(|&i| self.containers[i as usize]),
            motion,
            at,
            path,
        );
        self.near = near;
        fate
    }

    /// Whether a container other than `except` that moved this step by more than `by` (m, at
    /// a corner of its bounds) may be met in the box `lo..hi` (world).
    pub fn near_moving(
        &mut self,
        (lo, hi): (Vec3, Vec3),
        except: Option<ContainerId>,
        by: f32,
    ) -> bool {
        if self.fastest <= by {
            return false;
        }
        let mut near = std::mem::take(&mut self.near);
        self.broadphase.overlapping(lo, hi, &mut near);
        let moving = near.iter().any(|&i| {
            let (id, c) = self.containers[i as usize];
            Some(id) != except && moved(c) > by
        });
        self.near = near;
        moving
    }

    fn resolve_among(
        &self,
        containers: impl Iterator<Item = (ContainerId, &'a Container)>,
        motion: &mut Motion,
        at: &mut Whereabouts,
        Path { fresh, parcel }: Path,
    ) -> Fate {
        for (id, c) in containers {
            let (start_pose, end_pose) = match parcel {
                _ if fresh => (c.pose(), c.pose()),
                Some((t0, t1)) if (t0, t1) != (0.0, 1.0) => {
                    let (before, now) = (c.previous_pose(), c.pose());
                    (before.interpolate(&now, t0), before.interpolate(&now, t1))
                }
                _ => (c.previous_pose(), c.pose()),
            };
            let from = start_pose.point_in_local(motion.previous);
            let to = end_pose.point_in_local(motion.position);
            let hit = c.collider().first_hit(from, to);
            if at.inside.is_some_and(|inside| inside != id) && !hit.is_some_and(|h| h.entering) {
                // Inside another container: only one standing in it (nested) can catch it,
                // through its opening, or turn it, with its outer wall.
                continue;
            }
            let Some(hit) = hit else {
                if at.inside == Some(id) {
                    if f64::from(motion.position.y) <= c.level_height() {
                        return Fate::Joins(id, Some(crossing(motion, c.level_height())));
                    }
                } else if at.source != Some(id) {
                    if let Some((point, normal, opening)) = c.collider().inside(to) {
                        // A path that crossed no face and starts inside too was in the cavity
                        // all along (it left a container or tap standing in it).
                        if opening || (parcel.is_none() && c.collider().inside(from).is_some()) {
                            at.inside = Some(id);
                        } else {
                            self.run_down(motion, c, point, normal);
                            return Fate::Falling;
                        }
                    }
                }
                continue;
            };
            match (hit.opening, hit.entering) {
                (true, true) => {
                    at.inside = Some(id);
                    // The rest of the path is inside: does it reach the wall or the surface?
                    let nudge = (to - from) * 1e-4;
                    let wall = c.collider().first_hit(hit.point + nudge, to);
                    let wall = wall
                        .filter(|w| !w.opening)
                        .map(|w| hit.fraction + (1.0 - hit.fraction) * w.fraction);
                    let level = c.level_height();
                    if f64::from(motion.position.y) <= level {
                        let t = crossing(motion, level).max(hit.fraction);
                        return Fate::Joins(id, surface_first(t, wall));
                    }
                    if wall.is_some() {
                        return Fate::Joins(id, None);
                    }
                    return Fate::Falling;
                }
                (true, false) => at.inside = None,
                (false, false) if parcel.is_some() && at.inside != Some(id) => {
                    // Out through a wall of a cavity it never came into: it started inside the
                    // wall only by interpolation.
                }
                (false, false) => {
                    let level = c.level_height();
                    let t = (f64::from(motion.position.y) <= level)
                        .then(|| crossing(motion, level))
                        .and_then(|t| surface_first(t, Some(hit.fraction)));
                    return Fate::Joins(id, t);
                }
                (false, true) => {
                    if at.source == Some(id) {
                        continue;
                    }
                    self.run_down(motion, c, hit.point, hit.normal);
                    return Fate::Falling;
                }
            }
        }
        match self.ground.hit_fraction(motion.previous, motion.position) {
            Some(t) => Fate::Spilled(t),
            None => Fate::Falling,
        }
    }

    /// Puts a particle that hit the outside of `c`'s wall at `point` (container frame) back just
    /// outside, moving with the wall but for its sliding along it.
    fn run_down(&self, motion: &mut Motion, c: &Container, point: Vec3, normal: Vec3) {
        let pose = c.pose();
        let normal = pose.vector_in_world(normal);
        let position = pose.point_in_world(point) + normal * WALL_MARGIN;
        let wall = c.velocity_at(position);
        let mut relative = motion.velocity(self.gravity, self.step) - wall;
        let into = relative.dot(normal);
        if into < 0.0 {
            relative -= into * normal;
        }
        *motion = Motion::launch(position, wall + relative, self.gravity, self.step);
    }
}

/// Fraction of `motion`'s path at which it comes down to `height` (world), in `[0, 1]`.
fn crossing(motion: &Motion, height: f64) -> f32 {
    let (from, to) = (f64::from(motion.previous.y), f64::from(motion.position.y));
    if from <= height || from <= to {
        return 0.0;
    }
    ((from - height) / (from - to)).clamp(0.0, 1.0) as f32
}

/// How far past a wall (as a fraction of the path) a surface crossing still counts as first: an
/// empty container's floor is both, to rounding.
const FLOOR_TOLERANCE: f32 = 1e-3;

/// `Some(surface)` when the path meets the surface (at `surface`) no later than the wall (at
/// `wall`, if any): only liquid that lands on held liquid or a floor splashes.
fn surface_first(surface: f32, wall: Option<f32>) -> Option<f32> {
    match wall {
        Some(w) if surface > w + FLOOR_TOLERANCE => None,
        Some(w) => Some(surface.min(w)),
        None => Some(surface),
    }
}

/// Liquid arriving in a container: its volume, what it is, and where it joins (world, m).
pub(crate) type Arrival = (ContainerId, f64, Composition, Vec3);

/// Volume arriving in containers during a step, to be added once every particle is resolved.
#[derive(Debug, Default)]
pub(crate) struct Arrivals(Vec<Arrival>);

impl Arrivals {
    pub fn push(&mut self, arrival: Arrival) {
        self.0.push(arrival);
    }

    pub fn drain(&mut self) -> impl Iterator<Item = Arrival> + '_ {
        self.0.drain(..)
    }
}
