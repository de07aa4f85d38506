//! Pouring: the step of a container's outflow (see [`pour_step`](super::super::pour_step)), and
//! the liquid that leaves it, piece by piece, by its opening and its holes.

use arrayvec::ArrayVec;
use std::borrow::Cow;
use std::sync::Arc;

use glam::Vec3;

use super::super::cavity::{Cavity, Widen};
use super::super::hole::{Hole, MAX_HOLES};
use super::super::level::{Level, Sweep};
use super::super::pour_step::{self, Drains, End, Piece, Pieces, Step};
use super::super::surface::Surface;
use super::{Container, LIP_MARGIN, level_key};
use crate::ledger::Total;
use crate::mix::{Composition, MAX_SPECIES};
use crate::pose::Pose;

impl Container {
    /// Pours for a step of `dt` (see [`pour_step`](super::pour_step)): the held volume is
    /// integrated over the step as the container moves from its previous pose to its pose now,
    /// the weir over the rim where the opening faces up, the orifice law through the opening's
    /// submerged part where it faces sideways or down. Returns the liquid that left, one piece
    /// per sub-step (world frame), and re-levels the surface.
    pub(crate) fn pour(&mut self, dt: f64, gravity: f64) -> PouredPieces {
        let volume = self.volume();
        let mut out = PouredPieces::default();
        if volume.is_nan() || volume <= 0.0 {
            self.drains = Drains::default();
            self.relevel(gravity);
            return out;
        }
        // The cavity seen along the surface's normal, made once for this step's solves.
        let cavity = Arc::clone(&self.cavity);
        let mut along = None;
        let (start, start_surface) = self.start_of_step();
        self.relevel_along(gravity, &cavity, &mut along);
        let (end, end_surface) = self.end_of_step();
        if start.dry && end.dry {
            // Under the rim and every hole at both ends, so all through the step: the heads
            // move linearly in time between the ends, and only fall as liquid leaves.
            self.drains = Drains::default();
            return out;
        }
        let up_before = self.previous_pose.vector_in_local(Vec3::Y);
        self.fill_heads(0, &start_surface, up_before);
        self.fill_heads(1, &end_surface, self.up);
        let [h0, h1] = &self.heads;
        let step = Step {
            ends: [start, end],
            drains: self.drains,
            holes: &self.holes,
            heads: [h0, h1],
            rim: &self.rim,
            points: self.cavity.rim(),
            volume,
            gravity,
        };
        let centre = self.rim.centre();
        let max_piece = pour_step::max_piece(&self.previous_pose, &self.pose, centre);
        let tolerance = pour_step::tolerance(self.cavity.volume());
        let mut pieces = Pieces::default();
        let (mut left, drains) = step.integrate(dt, tolerance, max_piece, &mut pieces);
        self.drains = drains;
        let mut solved = None;
        if left < volume && self.holes.is_empty() {
            let (floor, level) = self.floor_after(volume, left, &cavity, &mut along);
            if left >= floor {
                solved = Some(level);
            }
            left = left.max(floor);
        }
        let poured = volume - left;
        if poured.is_nan() || poured <= 0.0 {
            return out;
        }
        let taken = self.take(poured);
        self.plume.drain(volume, self.volume());
        if let Some(level) = solved {
            // The level just solved for what is left: the re-level below keeps it.
            self.level = level;
            self.level_at = level_key(self.normal, self.volume());
        }
        self.leave(&pieces, taken, dt, &mut out);
        self.relevel_along(gravity, &cavity, &mut along);
        out
    }

    /// Takes `poured` out of the held volume, and its species with it; returns what was taken.
    /// All of it leaves exactly none behind (`Total::take`), and none of its species.
    fn take(&mut self, poured: f64) -> f64 {
        let taken = self.volume.take(poured);
        if self.volume() == 0.0 {
            self.amounts = [Total::default(); MAX_SPECIES];
        } else {
            for (amount, c) in self.amounts.iter_mut().zip(self.composition.species) {
                amount.add(-c * taken);
            }
        }
        taken
    }

    /// The liquid of the step's `pieces`, `taken` in all, into `out`: by the opening and each
    /// hole.
    fn leave(&self, pieces: &Pieces, taken: f64, dt: f64, out: &mut PouredPieces) {
        // The pieces' volumes, scaled to what was taken (to rounding, the same).
        let total = pieces.volume();
        let scale = if total > 0.0 { taken / total } else { 0.0 };
        for piece in pieces.as_slice() {
            let volume = piece.volume * scale;
            let rate = piece.flow.rate;
            // Shares by the flow at the piece's middle; a piece whose middle saw no flow (it
            // began or ended within it) leaves by the opening.
            let share = |part: f64| {
                if rate > 0.0 {
                    volume * (part / rate)
                } else {
                    0.0
                }
            };
            let opening = if rate > 0.0 {
                share(piece.flow.opening())
            } else {
                volume
            };
            out.push(self.leaving(piece, opening, dt));
            for (i, hole) in self.holes.iter().enumerate() {
                let (part, speed) = piece.flow.holes[i];
                out.push(self.through_hole(piece, hole, i, share(part), (part, speed), dt));
            }
        }
        // Rounding: what the shares left over goes with the largest piece.
        out.settle(taken);
    }

    /// The least volume a step that started with `volume` may leave when it would leave
    /// `left`, and the level holding `left` (solved to check it, kept for the next re-level):
    /// the integration lifts every head linearly with the volume, which a cavity whose section
    /// changes fast can carry past the rim. Where the surface holding `left` is under no rim
    /// point now, the step has drained to a rim; it may not go below the capacity at either end
    /// of the step (the pose moves between them along one path).
    fn floor_after<'c>(
        &mut self,
        volume: f64,
        left: f64,
        cavity: &'c Cavity,
        along: &mut Option<Cow<'c, Sweep>>,
    ) -> (f64, Level) {
        // The level just solved for `volume`, carried down by what left: close.
        let near = self.level.offset + (left - volume) / self.level.area;
        let level = self.surface_for(left, near, cavity, along);
        let surface = Surface {
            swirl: self.bend,
            ..Surface::flat(self.normal, level.offset, 0.0)
        };
        let n = surface.normal.widen();
        let dry = self
            .cavity
            .rim()
            .iter()
            .all(|&p| surface.offset + surface.rise_at(p) - n.dot(p.widen()) <= 0.0);
        if !dry {
            return (0.0, level);
        }
        // Each capacity is a pass over the cavity (along the normal already seen where the
        // surface is still): the second only where the first binds, and kept for the next step,
        // whose start this step's end is.
        let key = |up: Vec3| up.to_array().map(f32::to_bits);
        let kept = self.capacity_at;
        let capacity = |up: Vec3, along: &Option<Cow<'c, Sweep>>| match (kept, along) {
            (Some((at, capacity)), _) if at == key(up) => capacity,
            (_, Some(sweep)) if key(up) == key(self.normal) => cavity.capacity_along(up, sweep).0,
            _ => cavity.capacity(up).0,
        };
        let now = capacity(self.up, along);
        self.capacity_at = Some((key(self.up), now));
        if left >= now.min(volume) {
            return (0.0, level);
        }
        let before = capacity(self.previous_pose.vector_in_local(Vec3::Y), &None);
        (volume.min(before).min(now), level)
    }

    /// The surface at the start of the step, holding today's volume: the level last solved
    /// (for its normal and volume) carried to the volume held now, seen from the previous
    /// pose.
    fn start_of_step(&mut self) -> (End, Surface) {
        let (bits, volume_bits) = self.level_at;
        let normal = Vec3::from_array(bits.map(f32::from_bits));
        let solved = f64::from_bits(volume_bits);
        let up = self.previous_pose.vector_in_local(Vec3::Y);
        let mut level = self.level;
        if level.area > 0.0 {
            level.offset += (self.volume() - solved) / level.area;
        }
        let surface = Surface {
            swirl: self.bend,
            ..Surface::flat(normal, level.offset, level.area)
        };
        (self.end(&surface, up, self.previous_pose), surface)
    }

    /// The surface at the end of the step (just re-levelled).
    fn end_of_step(&mut self) -> (End, Surface) {
        let surface = self.surface();
        (self.end(&surface, self.up, self.pose), surface)
    }

    /// One end of the step under `surface`, world up `up` in the container's frame: the heads
    /// over the rim's centre and the holes, and whether every rim point is above the surface
    /// too (its rim points' heads are [`fill_heads`](Self::fill_heads)'s, made only when the
    /// step may pour).
    fn end(&mut self, surface: &Surface, up: Vec3, pose: Pose) -> End {
        let n = surface.normal.widen();
        let vertical = n.dot(up.widen()).max(1e-3);
        let head = |p: Vec3| (surface.offset + surface.rise_at(p) - n.dot(p.widen())) / vertical;
        // A plane at a cavity's extreme (full, or through a flat face) has a section of area 0
        // or of the face beside it: the liquid's area is never taken below a tenth of the
        // opening's, so the lift stays finite.
        let area = surface.area.max(0.1 * self.rim.area());
        let mut holes = [0.0; MAX_HOLES];
        let mut dry = match surface.swirl {
            // The deepest head is the lowest rim point's: subtraction and division by a
            // positive number keep the order, to rounding too.
            None => (surface.offset + 0.0 - self.lowest_rim(surface.normal)) / vertical <= 0.0,
            Some(_) => self.cavity.rim().iter().all(|&p| head(p) <= 0.0),
        };
        for (h, hole) in holes.iter_mut().zip(&self.holes) {
            *h = head(hole.centre);
            dry &= *h <= -f64::from(hole.radius);
        }
        let centre_head = head(self.rim.centre());
        End {
            centre_head,
            lift: 1.0 / (area * vertical),
            area,
            facing: f64::from(self.rim.normal().dot(up)),
            pose,
            holes,
            dry: dry && centre_head <= 0.0,
        }
    }

    /// The least `normal · p` over the rim points `p`, kept for the last normal asked (a
    /// container that does not turn asks for the same one step after step).
    fn lowest_rim(&mut self, normal: Vec3) -> f64 {
        let bits = normal.to_array().map(f32::to_bits);
        match self.lowest_rim {
            Some((at, lowest)) if at == bits => lowest,
            _ => {
                let n = normal.widen();
                let lowest = self
                    .cavity
                    .rim()
                    .iter()
                    .map(|&p| n.dot(p.widen()))
                    .fold(f64::INFINITY, f64::min);
                // A normal that is not finite has NaN heads, and none of them is dry.
                let lowest = if normal.is_finite() { lowest } else { f64::NAN };
                self.lowest_rim = Some((bits, lowest));
                lowest
            }
        }
    }

    /// Each rim point's head under `surface` (world up `up`, container frame) into
    /// `heads[index]`: 0 the step's start, 1 its end.
    fn fill_heads(&mut self, index: usize, surface: &Surface, up: Vec3) {
        let n = surface.normal.widen();
        let vertical = n.dot(up.widen()).max(1e-3);
        let heads = &mut self.heads[index];
        heads.clear();
        let rim = self.cavity.rim().iter();
        match surface.swirl {
            None => {
                let base = surface.offset + 0.0;
                heads.extend(rim.map(|&p| (base - n.dot(p.widen())) / vertical));
            }
            Some(_) => heads.extend(
                rim.map(|&p| (surface.offset + surface.rise_at(p) - n.dot(p.widen())) / vertical),
            ),
        }
    }

    /// The liquid of volume `volume` that left in `piece` of a step of `dt`: over the lip
    /// horizontally away from the body of the container (its centroid; right past 90° of tilt
    /// too, where the direction from the rim's centre to the lip turns back toward the cup) at
    /// the weir's speed, and out along the opening's normal at the jet's speed (both means by
    /// volume, see [`Flow::spread`](super::super::pour_step::Flow::spread)), each in
    /// proportion to its part of the flow, plus the container's own velocity there.
    fn leaving(&self, piece: &Piece, volume: f64, dt: f64) -> Poured {
        let (pose, flow) = (piece.pose, piece.flow);
        let (weir, jet) = (flow.weir, flow.orifice);
        let rate = weir.0 + jet.0;
        let lip = pose.point_in_world(self.cavity.rim()[flow.lip]);
        let centre = pose.point_in_world(self.centroid);
        let over = ((lip - centre) * Vec3::new(1.0, 0.0, 1.0))
            .try_normalize()
            .unwrap_or(Vec3::NEG_Y);
        let out = pose.vector_in_world(self.rim.normal());
        let window = pose.point_in_world(flow.window);
        let (w, o) = if rate > 0.0 {
            ((weir.0 / rate) as f32, (jet.0 / rate) as f32)
        } else {
            (1.0, 0.0)
        };
        let point = lip * w + window * o;
        let direction = (over * w + out * o).try_normalize().unwrap_or(over);
        let own = over * (weir.1 as f32 * w) + out * ((jet.1 * flow.spread) as f32 * o);
        let position = point + direction * LIP_MARGIN;
        let ([from, to], head) = flow.crest;
        Poured {
            crest: [pose.point_in_world(from), pose.point_in_world(to)],
            head: head as f32,
            position,
            velocity: own + self.velocity_at(point),
            direction,
            volume,
            rate,
            speed: own.length(),
            composition: self.composition,
            age: ((1.0 - piece.to) * dt) as f32,
            span: ((piece.to - piece.from) * dt) as f32,
            outlet: 0,
        }
    }

    /// The liquid of volume `volume` that left through `hole` (its index `index`) in `piece`,
    /// at `(rate, speed)`: out along the hole's normal, plus the container's velocity there.
    fn through_hole(
        &self,
        piece: &Piece,
        hole: &Hole,
        index: usize,
        volume: f64,
        (rate, speed): (f64, f64),
        dt: f64,
    ) -> Poured {
        let pose = piece.pose;
        let out = pose.vector_in_world(hole.normal);
        let point = pose.point_in_world(hole.centre);
        let own = out * speed as f32;
        Poured {
            crest: [Vec3::ZERO; 2],
            head: 0.0,
            position: point + out * LIP_MARGIN,
            velocity: own + self.velocity_at(point),
            direction: out,
            volume,
            rate,
            speed: speed as f32,
            composition: self.composition,
            age: ((1.0 - piece.to) * dt) as f32,
            span: ((piece.to - piece.from) * dt) as f32,
            outlet: index + 1,
        }
    }
}

/// Liquid that left a container during one sub-step of a step.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct Poured {
    pub position: Vec3,
    pub velocity: Vec3,
    pub direction: Vec3,
    /// The wetted crest's ends on the rim, world, m (equal where the rim is wet all round), and
    /// the deepest head over it, m; zero through a hole: for the sheet the mesher draws over
    /// the lip.
    pub crest: [Vec3; 2],
    pub head: f32,
    pub volume: f64,
    pub rate: f64,
    pub speed: f32,
    pub composition: Composition,
    /// Time from the end of its sub-step to the end of the step, s.
    pub age: f32,
    /// Length of its sub-step, s.
    pub span: f32,
    /// Which outlet it left by: 0 the opening, `i + 1` hole `i`.
    pub outlet: usize,
}

/// The liquid that left a container during one step, in time order, without allocating (an
/// empty one writes nothing but its length).
#[derive(Debug, Clone, Default)]
pub(crate) struct PouredPieces {
    items: ArrayVec<Poured, { pour_step::MAX_PIECES * (1 + MAX_HOLES) }>,
}

impl PouredPieces {
    fn push(&mut self, poured: Poured) {
        if !self.items.is_full() && poured.volume > 0.0 {
            self.items.push(poured);
        }
    }

    /// The pieces, in time order.
    pub(crate) fn as_slice(&self) -> &[Poured] {
        &self.items
    }

    /// Makes the pieces' volumes add up to `total` exactly (the shares of each sub-step's flow
    /// leave a rounding), putting the difference on the largest piece.
    fn settle(&mut self, total: f64) {
        let sum = crate::ledger::sum(self.as_slice().iter().map(|p| p.volume));
        let largest = (0..self.items.len())
            .max_by(|&a, &b| self.items[a].volume.total_cmp(&self.items[b].volume));
        if let Some(i) = largest {
            self.items[i].volume += total - sum;
        }
    }
}
