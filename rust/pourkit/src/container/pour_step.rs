//! The exact outflow step: the held volume over a step as the ODE `dV/dt = −Q(V, pose(t))`.
//!
//! One explicit step `V −= Q(V, pose_end) · dt` pours more the longer the frame (the rate falls
//! as the surface drops), and all of it from where the lip is at the frame's end. Instead the
//! step is integrated in time:
//!
//! - **The surface along the step.** At both ends of the step the free surface holding the
//!   volume `V₀` is known exactly (the level solved at the previous step's end, carried to `V₀`,
//!   and the level solved at this step's pose), so each rim point's head is known at both
//!   ends. Between them the heads move linearly in time (the pose is interpolated between the
//!   two), and a change of volume `ΔV` lifts every head by `ΔV / (A · n̂·up)`, `A` the
//!   surface's area: the level's own derivative.
//! - **The rate** at a time and volume is the weir over the rim where the opening faces up, and
//!   the orifice law through the submerged part of the opening where it faces sideways or down
//!   (blended over ±6° about a vertical opening); see [`outflow`](super::outflow).
//! - **The integration** is Bogacki–Shampine's embedded 3(2) pair (*Appl. Math. Lett.* 2(4),
//!   1989) with error control on the volume (1e-8 of the cavity plus 1e-3 of what a sub-step
//!   pours), so the volume poured between two times is the
//!   same at any frame size to the tolerance; a fixed pose gives the exact drain of the model
//!   (e.g. Torricelli's `√h` falling linearly in time).
//! - **Where it stops and starts.** The rate has a kink where the last wet outlet comes out of
//!   the liquid (or the first goes under). Each outlet's margin (its head) is linear in the
//!   step's fraction for a held volume, and liquid leaving only lowers it, so both are events
//!   located in closed form: a sub-step ends at the stop, and the integration jumps to the onset,
//!   instead of rejecting sub-steps until one fits beside the kink.
//! - **How fast it leaves.** A stream's volume lands where its speed throws it, so it is
//!   launched at its mean speed by volume: over a crest or a window whose head varies, each
//!   piece at the speed of its own head (see `Flow::spread` and the weir's sheet in `flow`).
//! - **Where it leaves.** Each accepted sub-step is one emission, at the lip's place at the
//!   middle of that sub-step, with the flow's speed then; while the container turns or moves,
//!   sub-steps are at most 1/8 of a step of 3° or 5 mm, so a frame-long pour is spread along
//!   the lip's path as it is in time.

use arrayvec::ArrayVec;
use glam::Vec3;

use super::cavity::{Cavity, Vec64, Widen};
use super::hole::{Hole, MAX_HOLES};
use super::outflow::{self, Orifice, Window};
use crate::pose::Pose;

/// The most sub-steps (and so emissions) of one step.
pub(crate) const MAX_PIECES: usize = 8;
/// Facing `a · up` (the opening's outward normal against world up) over which the weir gives
/// way to the orifice law: ±0.1, about ±6° from a vertical opening.
const FACING_BLEND: f64 = 0.1;
/// The integration's tolerance on the volume of one sub-step: this fraction of the cavity's
/// volume ...
const TOLERANCE: f64 = 1e-8;
/// Sub-steps at most this many radians of turn ...
const TURN_PER_PIECE: f32 = 0.052;
/// ... and this many metres of travel of the opening's centre.
const TRAVEL_PER_PIECE: f32 = 0.005;
/// ... plus this fraction of the volume the sub-step pours.
const RELATIVE_TOLERANCE: f64 = 1e-3;
/// The integration gives up refining after this many tries and finishes the step at the last
/// rate it measured.
const MAX_TRIES: usize = 200;

/// The rim and the opening as the outflow measures them, in the cavity's frame: fixed for a
/// cavity, so measured once per container.
#[derive(Debug, Clone, PartialEq, Default)]
pub(crate) struct Rim {
    /// Length of the rim edge from point `i` to point `i + 1`, m.
    edges: Vec<f64>,
    /// Mean of the rim points: the apex of the opening's fan.
    centre: Vec3,
    /// Area of each fan triangle `(centre, p_i, p_{i+1})`, m².
    fan: Vec<f64>,
    /// Unit outward normal of the opening (its area vector's direction).
    normal: Vec3,
    /// Area of the opening, m².
    area: f64,
}

impl Rim {
    pub(crate) fn new(cavity: &Cavity) -> Self {
        let rim = cavity.rim();
        let n = rim.len();
        let centre = rim.iter().copied().sum::<Vec3>() / n.max(1) as f32;
        let c = centre.widen();
        let mut vector = Vec64::ZERO;
        let mut fan = Vec::with_capacity(n);
        let mut edges = Vec::with_capacity(n);
        for i in 0..n {
            let (a, b) = (rim[i].widen(), rim[(i + 1) % n].widen());
            let cross = (a - c).cross(b - c);
            vector = vector + cross * 0.5;
            fan.push(0.5 * cross.length());
            edges.push((b - a).length());
        }
        let area = vector.length();
        let normal = if area > 0.0 {
            let u = vector / area;
            Vec3::new(u.x as f32, u.y as f32, u.z as f32)
        } else {
            Vec3::Y
        };
        Self {
            edges,
            centre,
            fan,
            normal,
            area,
        }
    }

    /// Unit outward normal of the opening, cavity frame.
    pub(crate) fn normal(&self) -> Vec3 {
        self.normal
    }

    /// Area of the opening, m².
    pub(crate) fn area(&self) -> f64 {
        self.area
    }

    /// The rim's centre (the mean of its points), cavity frame.
    pub(crate) fn centre(&self) -> Vec3 {
        self.centre
    }
}

/// One end of a step: the free surface that holds the step's starting volume, seen from the
/// rim.
#[derive(Debug, Clone, Copy)]
pub(crate) struct End {
    /// Head of the fan's apex (the rim's centre), m, world vertical.
    pub centre_head: f64,
    /// Rise of every head per m³ more liquid, m/m³: `1 / (A · n̂·up)`.
    pub lift: f64,
    /// The surface's area, m².
    pub area: f64,
    /// The opening's outward normal against world up.
    pub facing: f64,
    /// The container's pose.
    pub pose: Pose,
    /// The head over each hole's centre, m, world vertical.
    pub holes: [f64; MAX_HOLES],
    /// Whether no rim point, nor the rim's centre, is under the surface, and every hole lies
    /// wholly above it.
    pub dry: bool,
}

/// What flows out at one time and volume.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct Flow {
    /// Total discharge, m³/s.
    pub rate: f64,
    /// The weir's part, m³/s, and its mean speed, m/s.
    pub weir: (f64, f64),
    /// The orifice's part, m³/s, and the speed through the opening, m/s (the draining
    /// column's state, carried to the next sub-step).
    pub orifice: (f64, f64),
    /// The rim point under the deepest head.
    pub lip: usize,
    /// The wetted crest: where the surface meets the rim on either side of the lip (cavity
    /// frame, m; both zero where the rim is wet all round or dry), and the deepest head over
    /// it, m. For the mesher: the sheet over the lip is as wide as the chord between them.
    pub crest: ([Vec3; 2], f64),
    /// The middle of the submerged part of the opening, cavity frame, m.
    pub window: Vec3,
    /// The orifice jet's mean speed by volume over the speed at its mean head (≥ 1): each part
    /// of the submerged window discharges at the speed of its own head, so the stream carries
    /// `√(2g) ∫h dA / ∫√h dA`, not `√(2g h̄)` (over the opening's fan, each triangle at its mean
    /// head). Multiplies the column's speed where the stream is launched, not the discharge.
    pub spread: f64,
    /// Each hole's discharge (m³/s) and speed through it (m/s, the state as the opening's).
    pub holes: [(f64, f64); MAX_HOLES],
}

impl Flow {
    /// The opening's part of the discharge, m³/s.
    pub(crate) fn opening(&self) -> f64 {
        self.weir.0 + self.orifice.0
    }
}

/// Where the draining columns stand at the start of a sub-step: its fraction of the step and
/// the liquid's speed through the opening and through each hole, m/s.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub(crate) struct Drains {
    pub from: f64,
    pub opening: f64,
    pub holes: [f64; MAX_HOLES],
}

/// One sub-step's outflow: the fractions of the step it spans, the volume that left, and the
/// flow at its middle.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct Piece {
    pub from: f64,
    pub to: f64,
    pub volume: f64,
    pub flow: Flow,
    /// The pose at its middle.
    pub pose: Pose,
}

/// The step being integrated: both ends, each rim point's head at both ends (for the volume
/// `volume`), the rim, gravity.
pub(crate) struct Step<'a> {
    pub ends: [End; 2],
    /// The liquid's speeds through the opening and the holes at the step's start.
    pub drains: Drains,
    /// The container's holes (the heads over them are in `ends`).
    pub holes: &'a [Hole],
    pub heads: [&'a [f64]; 2],
    pub rim: &'a Rim,
    pub points: &'a [Vec3],
    pub volume: f64,
    pub gravity: f64,
}

impl Step<'_> {
    /// The flow at fraction `s` of a step of `dt` seconds with `volume` held, the liquid having
    /// moved through the opening and holes at `drains`.
    pub(crate) fn flow(&self, s: f64, volume: f64, drains: &Drains, dt: f64) -> Flow {
        if volume.is_nan() || volume <= 0.0 {
            return Flow::default();
        }
        let [a, b] = &self.ends;
        let lerp = |x: f64, y: f64| x + (y - x) * s;
        let lift = (volume - self.volume) * lerp(a.lift, b.lift);
        let facing = lerp(a.facing, b.facing);
        let weight = orifice_weight(facing);
        let [h0, h1] = self.heads;
        let head = |i: usize| h0[i] + (h1[i] - h0[i]) * s + lift;
        let n = h0.len();
        let centre_head = lerp(a.centre_head, b.centre_head) + lift;
        let (mut flux, mut depth, mut crest, mut square) = (0.0_f64, 0.0_f64, 0.0_f64, 0.0_f64);
        let (mut deepest, mut lip) = (0.0_f64, 0);
        let (mut wet, mut moment, mut flooded) = (0.0_f64, 0.0_f64, true);
        let (mut centroid, mut weights, mut wet_ends) = (Vec3::ZERO, 0.0_f64, [Vec3::ZERO; 2]);
        let mut head_a = head(0);
        for i in 0..n {
            let j = if i + 1 == n { 0 } else { i + 1 };
            let head_b = head(j);
            if head_a > deepest {
                (deepest, lip) = (head_a, i);
            }
            wet_end(
                &mut wet_ends,
                (self.points[i], self.points[j]),
                (head_a, head_b),
            );
            flooded &= head_a > 0.0;
            if weight < 1.0 && (head_a > 0.0 || head_b > 0.0) {
                let (f, d, l) = outflow::edge_integrals(head_a, head_b, self.rim.edges[i]);
                square += square_integral(head_a, head_b, self.rim.edges[i]);
                flux += f;
                depth += d;
                crest += l;
            }
            if weight > 0.0 {
                let (part, mean) = submerged([centre_head, head_a, head_b]);
                if part > 0.0 {
                    let area = self.rim.fan[i] * part;
                    wet += area;
                    moment += area * mean;
                    let middle = (self.rim.centre + self.points[i] + self.points[j]) / 3.0;
                    let weight = area * mean.sqrt();
                    centroid += middle * weight as f32;
                    weights += weight;
                }
            }
            head_a = head_b;
        }
        let g = self.gravity;
        let weir_rate = outflow::WEIR_COEFFICIENT * (2.0 / 3.0) * (2.0 * g).sqrt() * flux;
        let surface = lerp(a.area, b.area);
        let weir = if weir_rate > 0.0 && depth > 0.0 {
            // The sheet leaves at the crest's speed plus the speed at which the body of liquid
            // comes to the crest: the discharge over the crest's length times the mean depth
            // (never more than the crest's own). The crest's speed is the mean by volume, as
            // the stream carries it: each piece of crest discharges `q ∝ H^{3/2}` at its own
            // speed `∝ √H`, so `∫H² ds / ∫H^{3/2} ds`, which is `∫H² ∫H / (∫H^{3/2})²` times
            // the mean over the sheet's section, `Q / ∫(2/3)H ds` (≥ 1, Cauchy–Schwarz; 1 where
            // the head is the same all along the crest).
            let speed = weir_rate / ((2.0 / 3.0) * depth);
            let approach = weir_rate / (crest * (volume / surface)).max(f64::MIN_POSITIVE);
            let spread = (square * depth / (flux * flux)).max(1.0);
            (
                weir_rate * (1.0 - weight),
                spread * speed + approach.min(speed),
            )
        } else {
            (0.0, 0.0)
        };
        let window = Window {
            area: wet,
            head: if wet > 0.0 { moment / wet } else { 0.0 },
            surface,
            opening: self.rim.area,
            flooded,
        };
        let time = (s - drains.from) * dt;
        let jet = outflow::drain(&window, drains.opening, time, g);
        let orifice = jet.map_or((0.0, 0.0), |Orifice { rate, speed }| (rate * weight, speed));
        let middle = if weights > 0.0 {
            centroid / weights as f32
        } else {
            self.rim.centre
        };
        let (holes, through_holes) = self.holes_flow(s, lift, window.surface, drains, time);
        let spread = ((moment * wet).sqrt() / weights).max(1.0);
        Flow {
            spread,
            rate: weir.0 + orifice.0 + through_holes,
            weir,
            orifice,
            lip,
            crest: (wet_ends, deepest),
            window: middle,
            holes,
        }
    }

    /// Each hole's `(rate, speed)` at fraction `s` with every head lifted by `lift` under a
    /// surface of area `surface`, `time` seconds after `drains`, and their total rate.
    fn holes_flow(
        &self,
        s: f64,
        lift: f64,
        surface: f64,
        drains: &Drains,
        time: f64,
    ) -> ([(f64, f64); MAX_HOLES], f64) {
        let [a, b] = &self.ends;
        let mut holes = [(0.0, 0.0); MAX_HOLES];
        let mut total = 0.0;
        for (i, hole) in self.holes.iter().enumerate().take(MAX_HOLES) {
            let head = a.holes[i] + (b.holes[i] - a.holes[i]) * s + lift;
            let (area, mean) = hole.submerged(head);
            let window = Window {
                area,
                head: mean,
                surface,
                opening: hole.area(),
                flooded: false,
            };
            if let Some(jet) = outflow::drain(&window, drains.holes[i], time, self.gravity) {
                holes[i] = (jet.rate, jet.speed);
                total += jet.rate;
            }
        }
        (holes, total)
    }

    /// Integrates the held volume over the step of `dt` seconds; returns the volume left and the
    /// liquid's speeds through the opening and holes at the end, and the pieces poured (at most
    /// [`MAX_PIECES`], consecutive ones merged past that).
    pub(crate) fn integrate(
        &self,
        dt: f64,
        tolerance: f64,
        max_piece: f64,
        pieces: &mut Pieces,
    ) -> (f64, Drains) {
        let mut s = 0.0_f64;
        let mut v = self.volume;
        let mut start = Drains {
            from: 0.0,
            ..self.drains
        };
        let mut k1 = -dt * self.flow(0.0, v, &start, dt).rate;
        let mut ds = max_piece;
        let mut tries = 0;
        // Whether the last sub-step ended where the outflow stops (see `stop`).
        let mut stopped = false;
        while s < 1.0 && v > 0.0 {
            if (k1 == 0.0 || stopped) && self.still_dry(s, v) {
                // Below the rim and the holes from here to the step's end: nothing leaves.
                start = Drains::default();
                break;
            }
            if k1 == 0.0 {
                if let Some(onset) = self.onset(s, v).filter(|&t| t > s) {
                    // Dry until a head reaches its outlet: nothing leaves before, and the
                    // sub-steps start at the kink instead of refining toward it.
                    s = onset;
                    start = Drains {
                        from: s,
                        ..Drains::default()
                    };
                    k1 = -dt * self.flow(s, v, &start, dt).rate;
                }
            }
            ds = ds.min(1.0 - s).min(max_piece);
            let stop = self.stop(s, v).filter(|&t| t > s && t < s + ds);
            if let Some(stop) = stop {
                // The outflow stops within: the sub-step ends where it does.
                ds = stop - s;
            }
            let mid = self.flow(s + 0.5 * ds, (v + 0.5 * ds * k1).max(0.0), &start, dt);
            let k2 = -dt * mid.rate;
            let third = (v + 0.75 * ds * k2).max(0.0);
            let k3 = -dt * self.flow(s + 0.75 * ds, third, &start, dt).rate;
            let next = (v + ds * (2.0 * k1 + 3.0 * k2 + 4.0 * k3) / 9.0).max(0.0);
            let end = self.flow(s + ds, next, &start, dt);
            let k4 = -dt * end.rate;
            let error = (ds * (-5.0 * k1 / 72.0 + k2 / 12.0 + k3 / 9.0 - k4 / 8.0)).abs();
            let allowed = tolerance + RELATIVE_TOLERANCE * (v - next).abs();
            tries += 1;
            let give_up = tries >= MAX_TRIES;
            if error <= allowed || give_up || ds <= 1e-9 {
                let next = if give_up {
                    // Out of tries: the rest of the step at the mean rate, never below empty.
                    let rest = 1.0 - s;
                    ds = rest;
                    (v + rest * k2).max(0.0)
                } else {
                    next
                };
                let pose = self.ends[0]
                    .pose
                    .interpolate(&self.ends[1].pose, (s + 0.5 * ds) as f32);
                pieces.push(Piece {
                    from: s,
                    to: s + ds,
                    volume: v - next,
                    flow: mid,
                    pose,
                });
                stopped = stop.is_some() && !give_up;
                s += ds;
                v = next;
                k1 = k4;
                start = Drains {
                    from: s,
                    opening: end.orifice.1,
                    holes: end.holes.map(|(_, speed)| speed),
                };
            }
            let grow = if error > 0.0 {
                (0.9 * (allowed / error).cbrt()).clamp(0.2, 5.0)
            } else {
                5.0
            };
            ds *= grow;
        }
        if v <= 0.0 {
            start = Drains::default();
        }
        (v, start)
    }

    /// How far each outlet is from pouring at fraction `t` with `volume` held, m: each rim
    /// point's head, the rim centre's, and each hole's over its top edge (head + radius), in that
    /// order; liquid leaves through an outlet while its margin is positive. Each is linear in
    /// `t` (the heads move linearly between the step's ends, and so does the lift).
    fn margin(&self, index: usize, t: f64, volume: f64) -> f64 {
        let [a, b] = &self.ends;
        let lift = (volume - self.volume) * (a.lift + (b.lift - a.lift) * t);
        let [h0, h1] = self.heads;
        let n = h0.len();
        let lerp = |x: f64, y: f64| x + (y - x) * t;
        if index < n {
            lerp(h0[index], h1[index]) + lift
        } else if index == n {
            lerp(a.centre_head, b.centre_head) + lift
        } else {
            let i = index - n - 1;
            lerp(a.holes[i], b.holes[i]) + lift + f64::from(self.holes[i].radius)
        }
    }

    /// Each outlet's margin at fraction `s` and at the step's end, `volume` held.
    fn margins(&self, s: f64, volume: f64) -> impl Iterator<Item = (f64, f64)> + '_ {
        let count = self.heads[0].len() + 1 + self.holes.len().min(MAX_HOLES);
        (0..count).map(move |i| (self.margin(i, s, volume), self.margin(i, 1.0, volume)))
    }

    /// Whether no rim point is under the surface at fraction `s`, nor at the step's end, with
    /// `volume` held, and every hole above it (margins move linearly, so then none is wet
    /// between).
    fn still_dry(&self, s: f64, volume: f64) -> bool {
        self.margins(s, volume).all(|(x, y)| x <= 0.0 && y <= 0.0)
    }

    /// Where the outflow stops, `volume` held from fraction `s` on: where the last outlet wet
    /// at `s` comes out of the liquid, when every outlet is dry at the step's end (`None` if one
    /// is wet there). Liquid leaving only lowers the heads (each lift is positive), so the
    /// outflow has stopped there at the latest: the integration ends a sub-step at it, an event
    /// located in closed form, instead of rejecting sub-steps across the kink of the rate.
    fn stop(&self, s: f64, volume: f64) -> Option<f64> {
        let mut stop = s;
        for (x, y) in self.margins(s, volume) {
            if y > 0.0 {
                return None;
            }
            if x > 0.0 {
                stop = stop.max(s + (1.0 - s) * x / (x - y));
            }
        }
        Some(stop.min(1.0))
    }

    /// Where the outflow starts, `volume` held from fraction `s` on, when every outlet is dry
    /// at `s`: where the first comes under the liquid (`None` if one is wet at `s` or none
    /// is by the step's end). Nothing leaves before it.
    fn onset(&self, s: f64, volume: f64) -> Option<f64> {
        let mut onset: Option<f64> = None;
        for (x, y) in self.margins(s, volume) {
            if x > 0.0 {
                return None;
            }
            if y > 0.0 {
                let t = s + (1.0 - s) * x / (x - y);
                onset = Some(onset.map_or(t, |o| o.min(t)));
            }
        }
        onset.map(|t| t.clamp(s, 1.0))
    }
}

/// The pieces of one step's outflow, without allocating (an empty one writes nothing but its
/// length).
#[derive(Debug, Clone, Default)]
pub(crate) struct Pieces {
    items: ArrayVec<Piece, MAX_PIECES>,
}

impl Pieces {
    fn push(&mut self, piece: Piece) {
        if piece.volume <= 0.0 {
            return;
        }
        if self.items.is_full() {
            let last = &mut self.items[MAX_PIECES - 1];
            last.to = piece.to;
            last.volume += piece.volume;
            return;
        }
        self.items.push(piece);
    }

    /// The pieces, in time order.
    pub(crate) fn as_slice(&self) -> &[Piece] {
        &self.items
    }

    /// Total volume poured, m³.
    pub(crate) fn volume(&self) -> f64 {
        crate::ledger::sum(self.as_slice().iter().map(|p| p.volume))
    }
}

/// How far to split a step that moves the container from `from` to `to`: the largest piece, as
/// a fraction of the step.
pub(crate) fn max_piece(from: &Pose, to: &Pose, centre: Vec3) -> f64 {
    let (_, angular) = from.velocity_to(to, 1.0);
    let turn = angular.length();
    let travel = from
        .point_in_world(centre)
        .distance(to.point_in_world(centre));
    let pieces = (turn / TURN_PER_PIECE)
        .max(travel / TRAVEL_PER_PIECE)
        .ceil();
    1.0 / f64::from(pieces.clamp(1.0, MAX_PIECES as f32))
}

/// Where the surface crosses the rim edge `(a, b)` whose ends have heads `(ha, hb)`, into
/// `ends`: `[0]` where the wet arc starts (dry to wet), `[1]` where it ends. (In `flow`, the
/// spread's `max(1.0)` takes the 0/0 of no wet area as 1.)
fn wet_end(ends: &mut [Vec3; 2], (a, b): (Vec3, Vec3), (ha, hb): (f64, f64)) {
    if (ha > 0.0) != (hb > 0.0) {
        ends[usize::from(ha > 0.0)] = a.lerp(b, (ha / (ha - hb)) as f32);
    }
}

/// `∫ h² ds` over an edge of length `len` whose head goes linearly from `a` to `b`, where it is
/// positive.
fn square_integral(a: f64, b: f64, len: f64) -> f64 {
    match (a > 0.0, b > 0.0) {
        (true, true) => len * (a * a + a * b + b * b) / 3.0,
        (true, false) => len * a / (a - b) * a * a / 3.0,
        (false, true) => len * b / (b - a) * b * b / 3.0,
        _ => 0.0,
    }
}

/// The tolerance of one sub-step for a cavity of `volume` m³.
pub(crate) fn tolerance(volume: f64) -> f64 {
    TOLERANCE * volume
}

/// How much of the flow the orifice law gives at `facing` (the opening's normal against up):
/// none facing up, all facing sideways or down, smoothly between.
fn orifice_weight(facing: f64) -> f64 {
    let t = ((FACING_BLEND - facing) / (2.0 * FACING_BLEND)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

/// For a flat triangle whose head varies linearly between its corners' `heads`: the fraction of
/// its area under the surface (head > 0) and the mean head there.
fn submerged(heads: [f64; 3]) -> (f64, f64) {
    let [a, b, c] = heads;
    let wet = [a > 0.0, b > 0.0, c > 0.0];
    match wet.iter().filter(|&&w| w).count() {
        0 => (0.0, 0.0),
        3 => (1.0, (a + b + c) / 3.0),
        1 => {
            // One corner under: the triangle cut off at it, heads from h to 0.
            let (h, x, y) = if wet[0] {
                (a, b, c)
            } else if wet[1] {
                (b, c, a)
            } else {
                (c, a, b)
            };
            (h * h / ((h - x) * (h - y)), h / 3.0)
        }
        _ => {
            // One corner dry: the whole less the dry triangle cut off at it.
            let (d, x, y) = if !wet[0] {
                (a, b, c)
            } else if !wet[1] {
                (b, c, a)
            } else {
                (c, a, b)
            };
            let dry = d * d / ((d - x) * (d - y));
            let part = 1.0 - dry;
            let integral = (a + b + c) / 3.0 - dry * d / 3.0;
            (part, integral / part)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn submerged_parts_of_a_triangle() {
        assert_eq!(submerged([1.0, 1.0, 1.0]), (1.0, 1.0));
        assert_eq!(submerged([-1.0, -2.0, -1.0]), (0.0, 0.0));
        // One corner 1 under, two 1 above: a quarter of the area, heads from 1 to 0.
        let (part, mean) = submerged([1.0, -1.0, -1.0]);
        assert!((part - 0.25).abs() < 1e-15 && (mean - 1.0 / 3.0).abs() < 1e-15);
        // The complement: three quarters, and the mean head makes the integral of h⁺.
        let (part, mean) = submerged([-1.0, 1.0, 1.0]);
        assert!((part - 0.75).abs() < 1e-15);
        let integral = (1.0 / 3.0) + 0.25 * (1.0 / 3.0);
        assert!((part * mean - integral).abs() < 1e-15, "{mean}");
    }

    /// A step over which the surface, holding `volume` of a cup, falls from `from` m over
    /// every rim point to `to` m: the rim's heads at both ends.
    fn falling(cavity: &Cavity, from: f64, to: f64) -> ([End; 2], [Vec<f64>; 2]) {
        let n = cavity.rim().len();
        let end = |head: f64| End {
            centre_head: head,
            lift: 1.0 / (std::f64::consts::PI * 0.04 * 0.04),
            area: std::f64::consts::PI * 0.04 * 0.04,
            facing: 1.0,
            pose: Pose::IDENTITY,
            holes: [0.0; MAX_HOLES],
            dry: head <= 0.0,
        };
        ([end(from), end(to)], [vec![from; n], vec![to; n]])
    }

    #[test]
    fn the_stop_and_the_onset_are_located_where_the_heads_cross_the_rim() {
        let cavity = Cavity::cup(0.04, 0.1, 16).expect("cup");
        let rim = Rim::new(&cavity);
        let (ends, heads) = falling(&cavity, 0.003, -0.001);
        let step = Step {
            ends,
            drains: Drains::default(),
            holes: &[],
            heads: [&heads[0], &heads[1]],
            rim: &rim,
            points: cavity.rim(),
            volume: 4e-4,
            gravity: 9.81,
        };
        // The heads fall linearly from 3 mm to -1 mm: the rim dries at three quarters.
        assert!((step.stop(0.0, 4e-4).expect("dry at the end") - 0.75).abs() < 1e-12);
        // Less liquid held, the stop comes sooner; it is never before the fraction asked.
        let less = step.stop(0.0, 4e-4 - 1e-7).expect("dry at the end");
        assert!(less < 0.75 && less > 0.7, "{less}");
        assert_eq!(step.stop(0.9, 4e-4), Some(0.9));
        assert_eq!(step.onset(0.0, 4e-4), None, "wet at the start");
        // Poured over the step, the volume left is the same as in eight fixed sub-steps, and
        // the last piece ends where the rim dries.
        let (mut one, mut eight) = (Pieces::default(), Pieces::default());
        let (left, _) = step.integrate(1.0 / 60.0, tolerance(4e-4) * 1e-3, 1.0, &mut one);
        let (fine, _) = step.integrate(1.0 / 60.0, tolerance(4e-4) * 1e-3, 0.125, &mut eight);
        assert!(
            (left - fine).abs() < 1e-3 * (4e-4 - fine),
            "{left} vs {fine}"
        );
        let last = one.as_slice().last().expect("poured");
        assert!(last.to <= 0.75 + 1e-12, "{}", last.to);
        // Rising instead, the outflow starts a quarter in.
        let (ends, heads) = falling(&cavity, -0.001, 0.003);
        let rising = Step {
            ends,
            heads: [&heads[0], &heads[1]],
            ..step
        };
        assert!((rising.onset(0.0, 4e-4).expect("wet later") - 0.25).abs() < 1e-12);
        assert_eq!(rising.stop(0.0, 4e-4), None, "wet at the end");
        let mut pieces = Pieces::default();
        rising.integrate(1.0 / 60.0, tolerance(4e-4), 1.0, &mut pieces);
        assert!(pieces.as_slice()[0].from >= 0.25 - 1e-12);
    }

    #[test]
    fn the_square_of_the_head_along_an_edge() {
        // Level: h² times the length; from 1 to 0 over its wet half: ∫₀¹ s² ds = 1/3.
        assert!((square_integral(0.5, 0.5, 2.0) - 0.5).abs() < 1e-15);
        assert!((square_integral(1.0, -1.0, 2.0) - 1.0 / 3.0).abs() < 1e-15);
        assert!((square_integral(-1.0, 1.0, 2.0) - 1.0 / 3.0).abs() < 1e-15);
        assert_eq!(square_integral(-1.0, -0.5, 2.0), 0.0);
        // A head rising from 0 to 1 along the crest: the mean speed by volume over the mean
        // over the section, ∫h²∫h/(∫h^{3/2})² = (1/3)(1/2)/(2/5)² = 25/24.
        let (flux, depth, _) = outflow::edge_integrals(0.0, 1.0, 1.0);
        let ratio = square_integral(0.0, 1.0, 1.0) * depth / (flux * flux);
        assert!((ratio - 25.0 / 24.0).abs() < 1e-12, "{ratio}");
    }

    #[test]
    fn the_orifice_takes_over_as_the_opening_turns_past_vertical() {
        assert_eq!(orifice_weight(1.0), 0.0);
        assert_eq!(orifice_weight(-1.0), 1.0);
        assert!((orifice_weight(0.0) - 0.5).abs() < 1e-15);
    }
}
