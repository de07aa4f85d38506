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

use crate::collide::{Broadphase, Ground, world_bounds};
use crate::container::Container;
use crate::handles::ContainerId;
use crate::integrate::Motion;
use crate::mix::Composition;

/// How far outside a wall a particle that hit it is put back, m.
const WALL_MARGIN: f32 = 5e-4;

/// What becomes of a falling particle this step.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub(crate) enum Fate {
    /// Still falling.
    #[default]
    Falling,
    /// Joins the liquid held by this container.
    Joins(ContainerId),
    /// Reached the ground.
    Spilled,
}

/// Where a falling particle is with respect to the containers.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub(crate) struct Whereabouts {
    /// The container it fell into through the opening and has not yet joined.
    pub inside: Option<ContainerId>,
    /// The container whose lip it left, if any.
    pub source: Option<ContainerId>,
}

impl Whereabouts {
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

/// The world's parts a particle can meet.
pub(crate) struct Obstacles<'a> {
    /// Every container, in the world's order.
    pub containers: Vec<(ContainerId, &'a Container)>,
    /// Which of them a path may meet.
    pub broadphase: Broadphase,
    pub ground: &'a Ground,
    pub gravity: Vec3,
    /// Length of the step just taken, s.
    pub step: f32,
}

impl<'a> Obstacles<'a> {
    /// The obstacles of a world whose containers have moved for this step.
    pub fn new(
        containers: &'a SlotMap<ContainerId, Container>,
        ground: &'a Ground,
        gravity: Vec3,
        step: f32,
    ) -> Self {
        let containers: Vec<(ContainerId, &Container)> = containers.iter().collect();
        let swept: Vec<(Vec3, Vec3)> = containers
            .iter()
            .map(|(_, c)| {
                let bounds = c.collider.bounds();
                let (a, b) = (
                    world_bounds(&c.previous_pose(), bounds),
                    world_bounds(&c.pose(), bounds),
                );
                (a.0.min(b.0), a.1.max(b.1))
            })
            .collect();
        Self {
            broadphase: Broadphase::new(&swept),
            containers,
            ground,
            gravity,
            step,
        }
    }

    /// Applies the rules above to one particle after it has moved. A `fresh` particle was
    /// placed during this step (its path runs from its outlet to where it was put), so both
    /// ends of its path are taken in the containers' current frames.
    pub fn resolve(&self, motion: &mut Motion, at: &mut Whereabouts, fresh: bool) -> Fate {
        if self.broadphase.is_exhaustive() {
            return self.resolve_among(self.containers.iter().copied(), motion, at, fresh);
        }
        let mut near = Vec::new();
        self.broadphase
            .candidates(motion.previous, motion.position, &mut near);
        let near = near.iter().map(|&i| self.containers[i as usize]);
        self.resolve_among(near, motion, at, fresh)
    }

    fn resolve_among(
        &self,
        containers: impl Iterator<Item = (ContainerId, &'a Container)>,
        motion: &mut Motion,
        at: &mut Whereabouts,
        fresh: bool,
    ) -> Fate {
        for (id, c) in containers {
            let start_pose = if fresh { c.pose() } else { c.previous_pose() };
            let from = start_pose.point_in_local(motion.previous);
            let to = c.pose().point_in_local(motion.position);
            let hit = c.collider.first_hit(from, to);
            if at.inside.is_some_and(|inside| inside != id) && !hit.is_some_and(|h| h.entering) {
                // Inside another container: only one standing in it (nested) can catch it,
                // through its opening, or turn it, with its outer wall.
                continue;
            }
            let Some(hit) = hit else {
                if at.inside == Some(id) {
                    if f64::from(motion.position.y) <= c.level_height() {
                        return Fate::Joins(id);
                    }
                } else if at.source != Some(id) {
                    if let Some((point, normal, opening)) = c.collider.inside(to) {
                        // A path that crossed no face and starts inside too was in the cavity
                        // all along (it left a container or tap standing in it).
                        if opening || c.collider.inside(from).is_some() {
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
                    let wall = c.collider.first_hit(hit.point + nudge, to);
                    if wall.is_some_and(|w| !w.opening)
                        || f64::from(motion.position.y) <= c.level_height()
                    {
                        return Fate::Joins(id);
                    }
                    return Fate::Falling;
                }
                (true, false) => at.inside = None,
                (false, false) => return Fate::Joins(id),
                (false, true) => {
                    if at.source == Some(id) {
                        continue;
                    }
                    self.run_down(motion, c, hit.point, hit.normal);
                    return Fate::Falling;
                }
            }
        }
        if self
            .ground
            .hit_fraction(motion.previous, motion.position)
            .is_some()
        {
            return Fate::Spilled;
        }
        Fate::Falling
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
