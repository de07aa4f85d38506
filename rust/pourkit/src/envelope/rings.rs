//! The rings of a segment's tube between its ends: where the centre line runs between knots
//! (key particles and the outlet) and how wide the tube is along it, and what the rings hold
//! (see [`super::tube`], steps 1 and 2).

use glam::{Vec3, Vec4};

use super::radius;
use super::tube::{mitre, unit};
use crate::curve::{self, Span};

/// One ring of the tube, in coordinates local to the first key particle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Ring {
    pub centre: Vec3,
    /// Unit tangent, head to tail.
    pub tangent: Vec3,
    /// Polygon vertex radius, m.
    pub radius: f32,
    /// d radius / d arc length along the tangent, for the normals.
    pub slope: f32,
    pub color: Vec4,
    /// An ellipse of the circle's area: its semi-axes `radius · aspect` along `long_axis` (made
    /// perpendicular to the tangent when the vertices are made) and `radius / aspect` across;
    /// 1 is round (see [`super::sheet`]).
    pub aspect: f32,
    pub long_axis: Vec3,
}

impl Ring {
    /// The ring at `knot`, along `tangent`.
    fn at_knot(knot: &Knot, tangent: Vec3) -> Self {
        Self {
            centre: knot.position,
            tangent,
            radius: knot.radius,
            slope: 0.0,
            color: knot.color,
            aspect: 1.0,
            long_axis: Vec3::ZERO,
        }
    }
}

/// A key particle or the outlet, as a point the centre line passes through.
#[derive(Debug, Clone, Copy)]
pub(super) struct Knot {
    pub(super) position: Vec3,
    /// Polygon vertex radius, m.
    pub(super) radius: f32,
    pub(super) color: Vec4,
    /// A continuous segment's key particle: what its liquid left the outlet with.
    pub(super) emission: Option<Emission>,
}

/// What a key particle's liquid left its outlet with, for the centre line and the radius over
/// emission time.
#[derive(Debug, Clone, Copy)]
pub(super) struct Emission {
    /// Velocity now, m/s.
    pub(super) velocity: Vec3,
    /// Its length, m/s.
    pub(super) speed: f32,
    /// The outlet's flux when the liquid left, m³/s.
    pub(super) flux: f32,
    /// When it left, s.
    pub(super) emitted: f64,
}

/// The liquid that left between two key particles of a continuous segment: its path, the
/// Hermite span over emission time ([`Span::over_emission`]), and its radius from continuity.
#[derive(Debug, Clone, Copy)]
pub(super) struct Stretch {
    span: Span,
    /// Emission time from its start to its end, s (positive).
    duration: f32,
    /// The outlet's flux at its start and end, m³/s.
    flux: (f32, f32),
    /// Bounds on the speed read off the span, m/s: half the slower end's, twice the faster's.
    speeds: (f32, f32),
}

impl Stretch {
    /// The stretch from `a` (older) to `b`; None unless both carry emissions, `b` left after
    /// `a`, and the span runs monotonically along its chord.
    ///
    /// Monotone ([`Span::is_monotone`], Fritsch & Carlson's test). A steady stream that does not pass the top of its
    /// arc between two key particles has `α, β ≤ 2` or so (the older parcel at most twice the
    /// mean speed of the stretch); liquid from an outlet that moved while it left (a cup being
    /// tipped) can have tangents that disagree with where the key particles are, and its span
    /// would fold back: Catmull-Rom draws those.
    fn between(a: &Knot, b: &Knot) -> Option<Self> {
        let (ea, eb) = (a.emission?, b.emission?);
        let duration = (eb.emitted - ea.emitted) as f32;
        if duration.is_nan() || duration <= 0.0 || duration.is_infinite() {
            return None;
        }
        let span = Span::over_emission(
            (a.position, ea.velocity),
            (b.position, eb.velocity),
            duration,
        );
        if !span.is_monotone() {
            return None;
        }
        Some(Self {
            span,
            duration,
            flux: (ea.flux, eb.flux),
            speeds: (0.5 * ea.speed.min(eb.speed), 2.0 * ea.speed.max(eb.speed)),
        })
    }

    /// The polygon radius at fraction `u` of the emission time, as [`Stretch::ring`] has it.
    fn radius(&self, u: f32, polygon_scale: f32) -> f32 {
        self.radius_along(self.span.derivative(u), u, polygon_scale)
    }

    /// The polygon radius where the span's derivative is `d`, at fraction `u`.
    fn radius_along(&self, d: Vec3, u: f32, polygon_scale: f32) -> f32 {
        let read = d.length() / self.duration;
        let (lo, hi) = self.speeds;
        let speed = if read.is_finite() {
            read.clamp(lo, hi)
        } else {
            0.5 * (lo + hi)
        };
        let flux = self.flux.0 + (self.flux.1 - self.flux.0) * u;
        radius::continuity(flux, speed) * polygon_scale
    }

    /// Centre, unit tangent (None where the span's derivative vanishes) and polygon radius at
    /// fraction `u` of the emission time: the flux linear in `u`, the speed the span's own
    /// (`|dx/du| / Δτ`, exact on a steady stream's parabola), within [`Stretch::speeds`].
    fn ring(&self, u: f32, polygon_scale: f32) -> (Vec3, Option<Vec3>, f32) {
        let d = self.span.derivative(u);
        let radius = self.radius_along(d, u, polygon_scale);
        (self.span.position(u), unit(d), radius)
    }
}

/// How the tube is laid along its knots ([`tube_rings`]).
pub(super) struct Layout<'k> {
    pub(super) knots: &'k [Knot],
    /// The spans from knot `k` to `k + 1` for `k < key_spans` run between key particles; the
    /// one after, to the outlet.
    pub(super) key_spans: usize,
    pub(super) rings_between: u32,
    /// With a tolerance (a fraction of the local radius), each span gets only as many of its
    /// `rings_between` rings as keep the drawn surface that close to the curve ([`rings_for`]).
    pub(super) tolerance: Option<f32>,
    /// Every ring on the span to the outlet, whatever the tolerance: a sheet relaxes along it.
    pub(super) full_outlet_span: bool,
    /// The head cap's control point, and the point beyond the last knot: the end spans'
    /// tangents where they are Catmull-Rom's.
    pub(super) ends: (Vec3, Vec3),
    pub(super) head_axis: Vec3,
    pub(super) polygon_scale: f32,
}

/// The tube's rings, knot by knot: `rings_between` rings on each span from a knot to the next
/// (fewer with a [`Layout::tolerance`]), then the last knot's ring, appended to `rings`; returns
/// the index in `rings` of the last key particle's ring (knot `key_spans`). Between two key particles of a continuous
/// segment the span is the liquid's own path over emission time and the radius continuity's
/// ([`Stretch`]); elsewhere the span is centripetal Catmull-Rom (the chord from the head's
/// control point to the first knot, and from the last knot on beyond, give the end spans their
/// tangents) and the radius follows the knots' (linear in area along key spans, in radius
/// towards the outlet). A ring's tangent is the span's derivative, or a mitre where that
/// vanishes.
pub(super) fn tube_rings(layout: &Layout<'_>, rings: &mut Vec<Ring>) -> usize {
    let Layout {
        knots,
        key_spans,
        rings_between: rb,
        tolerance,
        full_outlet_span,
        ends: (head_point, after),
        head_axis,
        polygon_scale,
    } = *layout;
    let before = |k: usize| k.checked_sub(1).map_or(head_point, |i| knots[i].position);
    let beyond = |k: usize| knots.get(k + 1).map_or(after, |kn| kn.position);
    let mut previous_tangent = -head_axis;
    // The plane of a straight joint: the tangent without smoothing, and the fallback with
    // it (only where the curve's derivative vanishes), so worked out only when needed.
    let mitre_at = |k: usize, fallback: Vec3| {
        let position = knots[k].position;
        mitre(unit(position - before(k)), unit(beyond(k) - position)).unwrap_or(fallback)
    };
    let mut last_span: Option<Span> = None;
    // Knot intervals of the chords: from the head's control point to the first knot, between
    // knots, from the last knot on beyond; each Catmull-Rom span reads three. Worked out ahead
    // where every span is Catmull-Rom's, as each is needed otherwise.
    let chord = |k: usize| curve::interval(before(k), knots.get(k).map_or(after, |kn| kn.position));
    let continuous = knots.first().is_some_and(|k| k.emission.is_some());
    let intervals: Vec<f32> = if rb > 0 && !continuous {
        (0..=knots.len()).map(chord).collect()
    } else {
        Vec::new()
    };
    let intervals_at = |k: usize| match intervals.get(k..k + 3) {
        Some(&[a, b, c]) => [a, b, c],
        _ => [chord(k), chord(k + 1), chord(k + 2)],
    };
    let mut last_key_ring = rings.len();
    for k in 0..knots.len() {
        let knot = knots[k];
        if k == key_spans {
            last_key_ring = rings.len();
        }
        let Some(next) = knots.get(k + 1).copied() else {
            // The last knot: the end of the last span.
            let tangent = last_span
                .and_then(|span| unit(span.derivative(1.0)))
                .unwrap_or_else(|| mitre_at(k, previous_tangent));
            rings.push(Ring::at_knot(&knot, tangent));
            break;
        };
        let stretch = (rb > 0 && k < key_spans)
            .then(|| Stretch::between(&knot, &next))
            .flatten();
        let span = match stretch {
            Some(s) => Some(s.span),
            None if rb > 0 => {
                let points = [before(k), knot.position, next.position, beyond(k + 1)];
                Some(Span::with_intervals(points, intervals_at(k)))
            }
            None => None,
        };
        last_span = span;
        let linear_in_radius = k >= key_spans;
        let on = On {
            stretch: stretch.as_ref(),
            span: span.as_ref(),
            knots: (&knot, &next),
            linear_in_radius,
        };
        let tolerance = tolerance.filter(|_| !(full_outlet_span && linear_in_radius));
        let count = rings_for(&on, rb, tolerance, polygon_scale);
        for j in 0..=count {
            let u = j as f32 / (count + 1) as f32;
            let along = |tangent: Option<Vec3>| {
                tangent.unwrap_or_else(|| {
                    if j == 0 {
                        mitre_at(k, previous_tangent)
                    } else {
                        previous_tangent
                    }
                })
            };
            let (centre, tangent, radius) = match on.ring(u, j == 0, polygon_scale) {
                Some((centre, tangent, radius)) => (centre, along(tangent), radius),
                None => (knot.position, mitre_at(k, previous_tangent), knot.radius),
            };
            previous_tangent = tangent;
            rings.push(Ring {
                centre,
                tangent,
                radius,
                slope: 0.0,
                color: knot.color.lerp(next.color, u),
                aspect: 1.0,
                long_axis: Vec3::ZERO,
            });
        }
    }
    last_key_ring
}

/// How many of `most` rings the span `on` needs between its knots for the polyline of rings to
/// stay within `tolerance` times the smaller end radius of the curve: the centre line's chord
/// error ([`Span::sag_per_step_squared`]) plus the radius's (its midpoint's distance from the
/// straight line between the end radii, which for a smooth radius falls as the square of the
/// pieces, like the chord's) fall as `1/n²` with `n` pieces, so `n = ⌈√(error / allowed)⌉`.
/// `most` where the error is not finite, or without a tolerance; none on a straight span of
/// linear radius.
fn rings_for(on: &On<'_>, most: u32, tolerance: Option<f32>, polygon_scale: f32) -> u32 {
    let Some(tolerance) = tolerance else {
        return most;
    };
    let Some(span) = on.span else {
        return 0;
    };
    // The next knot's radius, as the ring the next span starts with has it.
    let (r0, r1) = (on.knots.0.radius, on.knots.1.radius);
    let bulge = (on.radius(0.5, polygon_scale) - 0.5 * (r0 + r1)).abs();
    let error = span.sag_per_step_squared() + bulge;
    let pieces = (error / (tolerance * r0.min(r1))).sqrt().ceil();
    if pieces.is_finite() {
        // The cast saturates: below 1 is one piece, none between.
        (pieces as u32).clamp(1, most + 1) - 1
    } else {
        most
    }
}

/// Where a ring between two knots lies: on their stretch of liquid, or on their span, or
/// (neither: straight, no rings between) at the first knot.
struct On<'a> {
    stretch: Option<&'a Stretch>,
    span: Option<&'a Span>,
    knots: (&'a Knot, &'a Knot),
    /// Towards the outlet: the radius linear in radius, not in area.
    linear_in_radius: bool,
}

impl On<'_> {
    /// Centre, tangent (None where the curve's derivative vanishes) and radius at fraction `u`
    /// from the first knot (`first`: the knot's own ring, which keeps the knot's radius); None
    /// where there is no curve.
    fn ring(&self, u: f32, first: bool, polygon_scale: f32) -> Option<(Vec3, Option<Vec3>, f32)> {
        let (knot, _) = self.knots;
        if let Some(st) = self.stretch {
            let (centre, tangent, radius) = st.ring(u, polygon_scale);
            return Some((centre, tangent, if first { knot.radius } else { radius }));
        }
        let s = self.span?;
        Some((s.position(u), unit(s.derivative(u)), self.knots_radius(u)))
    }

    /// The radius at fraction `u` where it follows the knots' (no stretch): linear in radius
    /// towards the outlet, else in area.
    fn knots_radius(&self, u: f32) -> f32 {
        let (knot, next) = self.knots;
        if self.linear_in_radius {
            knot.radius + (next.radius - knot.radius) * u
        } else {
            let (a, b) = (knot.radius * knot.radius, next.radius * next.radius);
            (a + (b - a) * u).max(0.0).sqrt()
        }
    }

    /// The radius at fraction `u` as [`On::ring`] has it, without the centre and tangent.
    fn radius(&self, u: f32, polygon_scale: f32) -> f32 {
        match self.stretch {
            Some(st) => st.radius(u, polygon_scale),
            None => self.knots_radius(u),
        }
    }
}

/// What a continuous segment's tube and caps hold as a polynomial in the factor `k` that its
/// radii are scaled by, m³: `[k³, k², k, 1]` coefficients for [`radius::scale`].
///
/// The tube between two rings of circle radii `a` and `b`, centres `d` apart and unit tangents
/// `t₁`, `t₂`, closed by their discs, holds
///
/// `π/3 (a² t₁·d + ab (t₁ + t₂)/2 · d + b² t₂·d)`
///
/// for the ruled surface that joins points of the two circles matched by the least rotation
/// from `t₁` to `t₂` (the divergence theorem over it: only the terms of second order in the
/// circles' harmonics survive, and with the rotation about `t₁ × t₂` the mixed one is
/// `(t₁ + t₂)·d`). The frames are rotation-minimising, so that is the band the mesh draws, up
/// to its polygons (of the circle's area) and their triangulation. On a straight stretch it is
/// the frustum `π h (a² + ab + b²) / 3`. Neighbouring bands share their discs, so the sum is
/// the tube (between a sheet's ellipses of equal area, the mixed term grows as the aspects
/// differ). Each rounded end holds `2/3 π a³` ([`Shape`]'s cap length). With `outlet`, the last
/// ring is the outlet's disc, which keeps its radius, and there is no tail cap.
/// `polygon_scale` turns ring radii into circle radii.
pub(super) fn held(rings: &[Ring], outlet: bool, polygon_scale: f32) -> [f64; 4] {
    use core::f64::consts::PI;
    let ps = f64::from(polygon_scale);
    let circle = |r: &Ring| f64::from(r.radius) / ps;
    let mut coefficients = [0.0; 4];
    let last = rings.len().saturating_sub(1);
    for (i, w) in rings.windows(2).enumerate() {
        let d = w[1].centre - w[0].centre;
        let third = |t: Vec3| PI * f64::from(d.dot(t)) / 3.0;
        let (h0, h1) = (third(w[0].tangent), third(w[1].tangent));
        let (a, b) = (circle(&w[0]), circle(&w[1]));
        // Between ellipses of aspects k₁ and k₂ (a sheet's), the mixed term of the section's
        // area grows by (k₁/k₂ + k₂/k₁)/2: the semi-axes interpolate, not the radius.
        let (ka, kb) = (f64::from(w[0].aspect), f64::from(w[1].aspect));
        let mixed = if ka == kb {
            1.0
        } else {
            0.5 * (ka / kb + kb / ka)
        };
        let mixed = if mixed.is_finite() { mixed } else { 1.0 };
        let (aa, ab, bb) = (a * a * h0, 0.5 * a * b * (h0 + h1) * mixed, b * b * h1);
        if outlet && i + 1 == last {
            coefficients[1] += aa;
            coefficients[2] += ab;
            coefficients[3] += bb;
        } else {
            coefficients[1] += aa + ab + bb;
        }
    }
    // A tube folded back on itself holds less than nothing in places; the solver wants
    // coefficients of one sign.
    for c in &mut coefficients {
        *c = c.max(0.0);
    }
    let cap = |r: &Ring| 2.0 / 3.0 * PI * circle(r).powi(3);
    if let Some(head) = rings.first() {
        coefficients[0] += cap(head);
    }
    if let (false, Some(tail)) = (outlet, rings.last()) {
        coefficients[0] += cap(tail);
    }
    coefficients
}
