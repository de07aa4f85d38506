//! Crossings cut the tube: volume arrives as a flux, not in lumps.
//!
//! A segment's volume lies along it, between key particles (see [`super::generate`]). Where two
//! neighbouring key particles `a` (older) and `b` met different fates this step (one joined a
//! container's liquid and the other still falls, one fell through a cup's opening and the
//! other passed beside it, one was spilled and the other caught), the liquid between them did
//! not all do the same: the step finds the emission time `τ*` between theirs at which the fate
//! changes, by bisection over the liquid that left between them, and cuts the stretch there. A
//! new key particle is made at `τ*` (where that liquid is at the end of the step, with its fate);
//! `a` keeps the part of the stretch before the cut, the new one the rest. So what lands in a
//! step is exactly the part of the tube that crossed, and the cut end stays on the surface it met
//! until the rest has drained through.
//!
//! The liquid that left between `a` and `b` is the cubic Hermite curve over emission time with
//! the tangents `dx/dτ = −v` (a parcel that left later is behind, by its own velocity): exact for
//! a steady stream from a fixed outlet, where every parcel is on one parabola and a cubic
//! reproduces the quadratic in `τ`. The stretch's volume is spread evenly over its emission
//! times (the outlet's flux is taken as constant between two key particles), and every parcel
//! of it starts the step where `a` was (inside the same container, or not): a cut puts the new
//! key particle on the far side of the boundary, so that stays true.

use glam::Vec3;

use super::{KeyParticle, Segment};
use crate::catch::{Fate, Obstacles, Whereabouts};
use crate::curve::Span;
use crate::handles::ContainerId;
use crate::integrate::Motion;

/// Bisection stops once the two sides are this close at the end of the step, m.
const RESOLUTION: f32 = 2e-4;

/// Bisection stops after this many halvings whatever the distance (2⁻²⁰ of the stretch).
const MAX_HALVINGS: usize = 20;

/// Near a container, a stretch is sampled at least this densely (along the stream, at either end
/// of the step) before bisecting, so that a cup that passes under a long stretch within one step
/// (a fast sweep at a low frame rate) is seen, m.
const SAMPLE_SPACING: f32 = 0.01;

/// A container that moves less than this in a step (m, at any corner of its bounds) is sampled
/// as one standing still: in a step it passes under no more of a stretch than a quarter of the
/// sample spacing, which the samples would not resolve either. A hand carrying a cup at
/// 0.15 m/s moves it 2.5 mm a frame at 60 Hz; a cup tipped at 30°/s, 0.9 mm at 10 cm.
const STILL: f32 = 0.25 * SAMPLE_SPACING;

/// Pieces of a parcel's path in a step, each tested against the containers where they are then.
const SUB_PATHS: usize = 4;

/// Samples per stretch at most.
const MAX_SAMPLES: usize = 64;

/// Root-finding steps on a [`Boundary`]'s height before the two parcels that confirm it.
const ROOT_STEPS: usize = 12;

/// What a parcel's fate means for the volume it carries: where it goes, or where it still is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Outcome {
    Falling(Option<ContainerId>),
    Joins(ContainerId),
    Spilled,
}

impl Outcome {
    fn of(fate: Fate, at: &Whereabouts) -> Self {
        match fate {
            Fate::Falling => Self::Falling(at.inside),
            Fate::Joins(c, _) => Self::Joins(c),
            Fate::Spilled(_) => Self::Spilled,
        }
    }
}

/// A key particle as it was after it moved this step and before its path was resolved.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Unresolved {
    motion: Motion,
    at: Whereabouts,
}

impl Unresolved {
    pub fn of(p: &KeyParticle) -> Self {
        Self {
            motion: p.motion,
            at: p.at,
        }
    }
}

/// A parcel of a stretch, resolved: its motion after, its whereabouts, its fate.
type Parcel = (Motion, Whereabouts, Fate);

/// The liquid that left between two key particles `a` and `b`, as it moved this step.
struct Stretch<'p> {
    a: &'p KeyParticle,
    b: &'p KeyParticle,
    /// Where every parcel of it was at the start of the step: `a`'s.
    at: Whereabouts,
    /// Its path at the end of the step: the Hermite span over emission time (tangents `−v Δτ`),
    /// or the chord where that would not run along it ([`monotone`]).
    end: Span,
    /// At the start of the step: the same.
    start: Span,
    displacement: (Vec3, Vec3),
}

impl<'p> Stretch<'p> {
    fn new(
        a: &'p KeyParticle,
        b: &'p KeyParticle,
        (a0, b0): (&Unresolved, &Unresolved),
        obstacles: &Obstacles<'_>,
    ) -> Self {
        let span = (b.emitted - a.emitted) as f32;
        let (g, step) = (obstacles.gravity, obstacles.step);
        let (ma, mb) = (&a0.motion, &b0.motion);
        let (va, vb) = (ma.velocity(g, step), mb.velocity(g, step));
        let drop = g * step;
        Self {
            a,
            b,
            at: a0.at,
            end: monotone((ma.position, va), (mb.position, vb), span),
            start: monotone((ma.previous, va - drop), (mb.previous, vb - drop), span),
            displacement: (ma.displacement, mb.displacement),
        }
    }

    /// The parcel at fraction `s` of the emission times from `a` to `b`, before resolving.
    fn motion(&self, s: f32) -> Motion {
        Motion {
            position: self.end.position(s),
            previous: self.start.position(s),
            displacement: self.displacement.0.lerp(self.displacement.1, s),
        }
    }

    /// The parcel at `s`, resolved along its parabola in `pieces` pieces, each against the
    /// containers' poses at its times: near a container ([`SUB_PATHS`]), a straight path
    /// across a long step would cross a moving cup's opening at the wrong time; far from every
    /// container (the ground alone, which does not move), one.
    fn parcel(&self, s: f32, pieces: usize, obstacles: &mut Obstacles<'_>) -> Parcel {
        let whole = self.motion(s);
        let (g, h) = (obstacles.gravity, obstacles.step);
        let start = whole.velocity(g, h) - g * h;
        let along = |u: f32| whole.previous + start * (u * h) + 0.5 * g * (u * h) * (u * h);
        let mut at = self.at;
        for k in 0..pieces {
            let (u0, u1) = (k as f32 / pieces as f32, (k + 1) as f32 / pieces as f32);
            let last = k + 1 == pieces;
            let piece = Motion {
                previous: along(u0),
                position: if last { whole.position } else { along(u1) },
                displacement: whole.displacement,
            };
            let mut motion = piece;
            let fate = obstacles.resolve_parcel(&mut motion, &mut at, (u0, u1));
            if fate != Fate::Falling || motion != piece || last {
                let moved = if motion == piece { whole } else { motion };
                return (moved, at, fate);
            }
        }
        unreachable!("the last piece returns")
    }

    /// How many pieces to sample it in, and in how many pieces to resolve each parcel's path:
    /// near a container that moved this step by more than [`STILL`] (other than the one the
    /// liquid left), enough for [`SAMPLE_SPACING`] and [`SUB_PATHS`]: a cup may pass under a
    /// stretch within the step. Otherwise one and one: among containers that stand still, the
    /// fate along a stretch changes where its ends say.
    fn samples(&self, obstacles: &mut Obstacles<'_>) -> (usize, usize) {
        // The spans stay within their control polygons' bounds.
        let [p0, p1, p2, p3] = self.end.control_points();
        let [q0, q1, q2, q3] = self.start.control_points();
        let corners = [p0, p1, p2, p3, q0, q1, q2, q3];
        let lo = corners.iter().fold(Vec3::INFINITY, |m, &c| m.min(c));
        let hi = corners.iter().fold(Vec3::NEG_INFINITY, |m, &c| m.max(c));
        if !obstacles.near_moving((lo, hi), self.at.source, STILL) {
            return (1, 1);
        }
        let length = p0.distance(p3).max(q0.distance(q3));
        let n = ((length / SAMPLE_SPACING).ceil() as usize).clamp(1, MAX_SAMPLES);
        (n, SUB_PATHS)
    }

    /// Pushes a cut, in order along the stretch, wherever the fate of its liquid changes: a key
    /// particle there with the fraction of the stretch before it in its `volume`.
    fn cut(&self, obstacles: &mut Obstacles<'_>, cuts: &mut Vec<KeyParticle>) {
        let (n, pieces) = self.samples(obstacles);
        let last = Outcome::of(self.b.fate, &self.b.at);
        let mut lo = (0.0_f32, Outcome::of(self.a.fate, &self.a.at));
        if n == 1 && lo.1 == last {
            return;
        }
        for k in 1..=n {
            let s = k as f32 / n as f32;
            let outcome = if k == n {
                last
            } else {
                let (_, at, fate) = self.parcel(s, pieces, obstacles);
                Outcome::of(fate, &at)
            };
            if outcome != lo.1 {
                if let Some(cut) = self.bisect(lo, (s, outcome, pieces), obstacles) {
                    cuts.push(cut);
                }
            }
            lo = (s, outcome);
        }
    }

    /// Bisects between `from` (a fraction and its outcome) and `hi`, whose outcome `to`
    /// differs, each parcel's path in `pieces`. Where a plane decides between the two outcomes
    /// (a [`Boundary`]), the bracket is first narrowed to the resolution about where the curve
    /// meets it, and two parcels confirm that (or narrow the bracket for the halvings): two
    /// paths resolved instead of a dozen. Either way the cut lies in a bracket narrower than
    /// [`RESOLUTION`] whose ends' outcomes differ.
    fn bisect(
        &self,
        (mut lo, from): (f32, Outcome),
        (mut hi, to, pieces): (f32, Outcome, usize),
        obstacles: &mut Obstacles<'_>,
    ) -> Option<KeyParticle> {
        let mut far: Option<Parcel> = None;
        // The stretch's length at the end of the step, bounding the Hermite curve's (a cubic
        // in `s` stays within its control polygon): the distance two fractions apart is at most
        // their difference times it.
        let [p0, p1, p2, p3] = self.end.control_points();
        let length = p0.distance(p1) + p1.distance(p2) + p2.distance(p3);
        let width = RESOLUTION / length;
        let guess = Boundary::between(from, to, obstacles).and_then(|boundary| {
            let height = |s: f32| boundary.height(self.end.position(s));
            root(height, (lo, hi), 0.1 * width)
        });
        let mut test = |s: f32, (lo, hi): (&mut f32, &mut f32), far: &mut Option<Parcel>| {
            let parcel = self.parcel(s, pieces, obstacles);
            if Outcome::of(parcel.2, &parcel.1) == from {
                *lo = s;
            } else {
                *hi = s;
                *far = Some(parcel);
            }
        };
        if let Some(s) = guess {
            for probe in [s - 0.4 * width, s + 0.4 * width] {
                if probe > lo && probe < hi {
                    test(probe, (&mut lo, &mut hi), &mut far);
                }
            }
        }
        for _ in 0..MAX_HALVINGS {
            if (hi - lo) * length < RESOLUTION {
                break;
            }
            test(0.5 * (lo + hi), (&mut lo, &mut hi), &mut far);
        }
        if far.is_none() && hi < 1.0 {
            // A sample's parcel: its fate is known to differ.
            far = Some(self.parcel(hi, pieces, obstacles));
        }
        let (motion, at, fate) = far?;
        let (a, b) = (self.a, self.b);
        let s = f64::from(hi);
        Some(KeyParticle {
            motion,
            volume: s,
            composition: a.composition,
            emitted: a.emitted + s * (b.emitted - a.emitted),
            flux: a.flux + s * (b.flux - a.flux),
            at,
            fate,
            fresh: false,
        })
    }
}

/// A plane (world, at the end of the step) on whose two sides a parcel's outcomes differ: the
/// surface of a container's liquid between joining it and falling in it, the ground between
/// being spilled and falling, a container's opening (the plane through its rim) between falling
/// in it and outside. Only a guess for [`Stretch::bisect`]: a wall met first, a curved opening,
/// a path that crosses within the step rather than ends across, are what the parcels then
/// resolve.
#[derive(Debug, Clone, Copy)]
struct Boundary {
    point: Vec3,
    normal: Vec3,
}

impl Boundary {
    fn between(from: Outcome, to: Outcome, obstacles: &Obstacles<'_>) -> Option<Self> {
        let level = |c: ContainerId| {
            let y = obstacles.by_id.get(c)?.level_height() as f32;
            Some(Self::horizontal(y))
        };
        let ground = || Some(Self::horizontal(obstacles.ground.height()));
        match (from, to) {
            (Outcome::Joins(c), _) | (Outcome::Falling(Some(c)), Outcome::Joins(_)) => level(c),
            (Outcome::Falling(Some(c)), _) | (Outcome::Falling(None), Outcome::Joins(c)) => {
                Self::opening(c, obstacles)
            }
            (Outcome::Falling(None), Outcome::Falling(Some(c))) => Self::opening(c, obstacles),
            (Outcome::Spilled, _) | (Outcome::Falling(None), Outcome::Spilled) => ground(),
            (Outcome::Falling(None), Outcome::Falling(None)) => None,
        }
    }

    fn horizontal(y: f32) -> Self {
        Self {
            point: Vec3::new(0.0, y, 0.0),
            normal: Vec3::Y,
        }
    }

    /// The plane through `c`'s rim ([`Cavity::opening_plane`](crate::Cavity::opening_plane)).
    fn opening(c: ContainerId, obstacles: &Obstacles<'_>) -> Option<Self> {
        let container = obstacles.by_id.get(c)?;
        let (centroid, normal) = container.cavity().opening_plane();
        let pose = container.pose();
        Some(Self {
            point: pose.point_in_world(centroid),
            normal: pose.rotation * normal,
        })
    }

    /// How far `p` is on the normal's side, m.
    fn height(&self, p: Vec3) -> f32 {
        (p - self.point).dot(self.normal)
    }
}

/// Where `f` changes sign between `a` and `b` (Illinois' false position), to within `tolerance`;
/// `None` where it takes the same sign at both (or is not finite there).
fn root(f: impl Fn(f32) -> f32, (mut a, mut b): (f32, f32), tolerance: f32) -> Option<f32> {
    let (mut fa, mut fb) = (f(a), f(b));
    if (fa * fb).partial_cmp(&0.0) != Some(core::cmp::Ordering::Less) {
        return None;
    }
    for _ in 0..ROOT_STEPS {
        let secant = b - fb * (b - a) / (fb - fa);
        let c = if secant > a.min(b) && secant < a.max(b) {
            secant
        } else {
            0.5 * (a + b)
        };
        let fc = f(c);
        if fc == 0.0 {
            return Some(c);
        }
        if (fc < 0.0) == (fb < 0.0) {
            fa *= 0.5;
        } else {
            (a, fa) = (b, fb);
        }
        (b, fb) = (c, fc);
        if (b - a).abs() < tolerance {
            break;
        }
    }
    Some(b)
}

/// The liquid between two parcels (`(position, velocity)`, emitted `span` apart): the Hermite
/// span over emission time, or, where that would not run along its chord
/// ([`Span::is_monotone`]), the chord. A stretch of liquid in free flight passes; one whose key
/// particles ran down a wall or left a moving lip may not, and its curve would swing through
/// whatever is beside it.
fn monotone(a: (Vec3, Vec3), b: (Vec3, Vec3), span: f32) -> Span {
    let curve = Span::over_emission(a, b, span);
    if curve.is_monotone() {
        curve
    } else {
        Span::straight(a.0, b.0)
    }
}

impl Segment {
    /// Cuts every stretch where the fate of its liquid changes this step. `before[i]` is
    /// particle `i` as it was before its path was resolved. Makes at most `room` key particles
    /// (less what it makes): a stretch whose cuts have no room is not cut, and lands whole.
    pub(crate) fn cut(
        &mut self,
        before: &[Unresolved],
        obstacles: &mut Obstacles<'_>,
        room: &mut usize,
    ) {
        let n = self.particles.len();
        debug_assert_eq!(before.len(), n);
        // (stretch, its cuts) for each stretch that is cut, in order.
        let mut cut: Vec<(usize, Vec<KeyParticle>)> = Vec::new();
        let mut cuts = Vec::new();
        for i in 0..n.saturating_sub(1) {
            let (a, b) = (&self.particles[i], &self.particles[i + 1]);
            if a.volume <= 0.0 || b.emitted <= a.emitted {
                continue;
            }
            Stretch::new(a, b, (&before[i], &before[i + 1]), obstacles).cut(obstacles, &mut cuts);
            if cuts.len() > *room {
                cuts.clear();
            }
            if !cuts.is_empty() {
                *room -= cuts.len();
                cut.push((i, core::mem::take(&mut cuts)));
            }
        }
        // From the last stretch back, so that inserting keeps the earlier indices. Each piece
        // of a stretch holds its share of the stretch's volume; the last one the rest, so the
        // pieces sum to the whole.
        for (i, mut pieces) in cut.into_iter().rev() {
            let whole = self.particles[i].volume;
            let mut before = whole * pieces[0].volume;
            self.particles[i].volume = before;
            let m = pieces.len();
            for k in 0..m {
                let share = if k + 1 < m {
                    whole * (pieces[k + 1].volume - pieces[k].volume)
                } else {
                    whole - before
                };
                pieces[k].volume = share;
                before += share;
            }
            self.particles.splice(i + 1..i + 1, pieces);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn false_position_finds_where_a_cubic_changes_sign() {
        // (s − 0.3)(s² + 1): one real root, at 0.3, with a slope that changes along the way.
        let f = |s: f32| (s - 0.3) * (s * s + 1.0);
        let s = root(f, (0.0, 1.0), 1e-6).expect("a sign change");
        assert!((s - 0.3).abs() < 1e-5, "{s}");
        let s = root(f, (1.0, 0.0), 1e-6).expect("either order");
        assert!((s - 0.3).abs() < 1e-5, "{s}");
        assert_eq!(root(f, (0.5, 1.0), 1e-6), None, "no change of sign");
        assert_eq!(root(|_| f32::NAN, (0.0, 1.0), 1e-6), None, "not finite");
    }
}
