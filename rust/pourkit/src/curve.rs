//! The curves between key particles, one home for both their users: the liquid's own path over
//! emission time (what the step cuts where a stream crosses a surface, [`crate::stream`], and
//! what the envelope draws), and centripetal Catmull-Rom spans, a smooth curve through the key
//! particles where they carry no emission times, so a few of them still draw a round stream.
//!
//! The centripetal parameterisation (knot intervals `|P_{i+1} - P_i|^½`) is the one that never
//! forms a cusp or a self-intersection within a span, however unevenly the key particles are
//! spaced (Yuksel, Schaefer, Keyser 2011, "Parameterization and applications of Catmull-Rom
//! curves", Computer-Aided Design 43(7), 747–755). Each span is written in cubic Hermite form
//! on `u ∈ [0, 1]`, with the end tangents of the Barry–Goldman pyramid (Barry & Goldman 1988,
//! "A recursive evaluation algorithm for a class of Catmull-Rom splines", SIGGRAPH '88).
//!
//! Where the key particles carry their emission times, the centre line is not Catmull-Rom's
//! guess but the liquid's own path: [`Span::over_emission`], the Hermite span over emission
//! time with tangents from the key particles' velocities. Catmull-Rom is the fallback for
//! points without emission times (droplets, the seed's lumped points) and for the stretch from
//! a segment's open end to its outlet.

use glam::Vec3;

/// Below this knot interval (`length^½`, so lengths below about 1e-15 m) two control points
/// count as one.
const MIN_INTERVAL: f32 = 3e-8;

/// The centripetal knot interval between two control points: the square root of their
/// distance.
pub(crate) fn interval(a: Vec3, b: Vec3) -> f32 {
    (b - a).length().sqrt()
}

/// One span of the curve, from `start` to `end`, in Hermite form.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Span {
    start: Vec3,
    end: Vec3,
    /// Derivative at `u = 0`, m per unit u.
    start_tangent: Vec3,
    /// Derivative at `u = 1`.
    end_tangent: Vec3,
}

impl Span {
    /// The centripetal span from `p1` to `p2`, shaped by their neighbours `p0` and `p3`.
    ///
    /// A neighbour that coincides with its span end is replaced by the reflection of the other
    /// end (a natural end condition), and a span whose ends coincide stays at that point, so
    /// coincident key particles give no division by zero.
    #[cfg(test)]
    pub fn centripetal(p0: Vec3, p1: Vec3, p2: Vec3, p3: Vec3) -> Self {
        let intervals = [interval(p0, p1), interval(p1, p2), interval(p2, p3)];
        Self::with_intervals([p0, p1, p2, p3], intervals)
    }

    /// [`Span::centripetal`] with the knot intervals ([`interval`]) of its three chords
    /// already worked out: neighbouring spans share two of them.
    pub fn with_intervals([p0, p1, p2, p3]: [Vec3; 4], [dt0, dt1, dt2]: [f32; 3]) -> Self {
        // Written so that a NaN interval also counts as coincident.
        if dt1.is_nan() || dt1 <= MIN_INTERVAL {
            return Self {
                start: p1,
                end: p2,
                start_tangent: Vec3::ZERO,
                end_tangent: Vec3::ZERO,
            };
        }
        let chord = p2 - p1;
        let (p0, dt0) = if dt0 > MIN_INTERVAL {
            (p0, dt0)
        } else {
            (p1 - chord, dt1)
        };
        let (p3, dt2) = if dt2 > MIN_INTERVAL {
            (p3, dt2)
        } else {
            (p2 + chord, dt1)
        };
        // m1 = dt1 ((p1 - p0)/dt0 - (p2 - p0)/(dt0 + dt1) + chord/dt1), and m2 alike, with
        // each division by a knot interval written as one reciprocal (four, not eighteen).
        let (w0, w01) = (dt1 / dt0, dt1 / (dt0 + dt1));
        let (w2, w12) = (dt1 / dt2, dt1 / (dt1 + dt2));
        let m1 = (p1 - p0) * w0 - (p2 - p0) * w01 + chord;
        let m2 = chord - (p3 - p1) * w12 + (p3 - p2) * w2;
        Self {
            start: p1,
            end: p2,
            start_tangent: m1,
            end_tangent: m2,
        }
    }

    /// The span of the liquid that left between two neighbouring key particles: `a` (older, at
    /// `start`, moving at `start_velocity`) and `b` (at `end`, moving at `end_velocity`),
    /// `span` seconds of emission time apart, with `u` the fraction of that time.
    ///
    /// A parcel that left later is behind by its own velocity: over emission time `τ`,
    /// `dx/dτ = −v`, so the tangents are `−v_a Δτ` and `−v_b Δτ`. Exact for a steady stream from
    /// a fixed outlet, where every parcel is on one parabola, quadratic in `τ`, which a cubic
    /// reproduces; the same curve along which the stream is cut ([`crate::stream`]).
    pub fn over_emission(
        (start, start_velocity): (Vec3, Vec3),
        (end, end_velocity): (Vec3, Vec3),
        span: f32,
    ) -> Self {
        Self {
            start,
            end,
            start_tangent: -start_velocity * span,
            end_tangent: -end_velocity * span,
        }
    }

    /// The straight span from `start` to `end` (tangents along the chord).
    pub fn straight(start: Vec3, end: Vec3) -> Self {
        let chord = end - start;
        Self {
            start,
            end,
            start_tangent: chord,
            end_tangent: chord,
        }
    }

    /// Whether the span runs monotonically along its chord, so it does not fold back or swing
    /// out: with the tangents' projections on the chord `α |c|` and `β |c|`, `α, β ≥ 0` and
    /// `α² + β² ≤ 9` (Fritsch & Carlson 1980, "Monotone piecewise cubic interpolation", SIAM J.
    /// Numer. Anal. 17(2), 238–246). False for a span whose ends coincide or whose tangents are
    /// not finite (the test is written so that a NaN fails it).
    pub fn is_monotone(&self) -> bool {
        let chord = self.end - self.start;
        let length2 = chord.length_squared();
        let along = chord / length2;
        let (alpha, beta) = (self.start_tangent.dot(along), self.end_tangent.dot(along));
        let monotone = alpha >= 0.0 && beta >= 0.0 && alpha * alpha + beta * beta <= 9.0;
        monotone && length2 > 0.0
    }

    /// Its Bézier control points: the span stays within their convex hull.
    pub fn control_points(&self) -> [Vec3; 4] {
        [
            self.start,
            self.start + self.start_tangent / 3.0,
            self.end - self.end_tangent / 3.0,
            self.end,
        ]
    }

    /// Point at `u ∈ [0, 1]`.
    pub fn position(&self, u: f32) -> Vec3 {
        let (u2, u3) = (u * u, u * u * u);
        self.start * (2.0 * u3 - 3.0 * u2 + 1.0)
            + self.start_tangent * (u3 - 2.0 * u2 + u)
            + self.end * (3.0 * u2 - 2.0 * u3)
            + self.end_tangent * (u3 - u2)
    }

    /// How far the span strays from the polyline through its points at `n` equal steps of
    /// `u`: about this over `n²`, m. Linear interpolation's error is at most `max |x''| / 8`
    /// over `n²`, and `x''` is linear in `u` for a cubic, so largest at an end; only its part
    /// across the chord takes the curve off the polyline (the part along it, a parcel speeding
    /// up over emission time, slides the points along the curve), so that part is taken (all
    /// of it for a span whose ends coincide).
    pub fn sag_per_step_squared(&self) -> f32 {
        let chord = self.end - self.start;
        let (m0, m1) = (self.start_tangent, self.end_tangent);
        let ends = [
            chord * 6.0 - m0 * 4.0 - m1 * 2.0,
            m0 * 2.0 + m1 * 4.0 - chord * 6.0,
        ];
        // |a - ĉ (a·ĉ)|² = |a|² - (a·c)²/|c|², without normalising the chord.
        let c2 = chord.length_squared();
        let across2 = |a: Vec3| {
            let along = if c2 > 0.0 {
                a.dot(chord).powi(2) / c2
            } else {
                0.0
            };
            (a.length_squared() - along).max(0.0)
        };
        across2(ends[0]).max(across2(ends[1])).sqrt() / 8.0
    }

    /// Derivative at `u` (zero on a span whose ends coincide).
    pub fn derivative(&self, u: f32) -> Vec3 {
        let u2 = u * u;
        (self.end - self.start) * (6.0 * u - 6.0 * u2)
            + self.start_tangent * (3.0 * u2 - 4.0 * u + 1.0)
            + self.end_tangent * (3.0 * u2 - 2.0 * u)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn span_runs_from_start_to_end_and_is_c1_across_a_joint() {
        let p = [
            Vec3::ZERO,
            Vec3::new(1.0, 0.2, 0.0),
            Vec3::new(1.5, 1.0, 0.3),
            Vec3::new(3.0, 1.2, 0.1),
            Vec3::new(3.1, 3.0, 0.0),
        ];
        let a = Span::centripetal(p[0], p[1], p[2], p[3]);
        let b = Span::centripetal(p[1], p[2], p[3], p[4]);
        assert!(a.position(0.0).distance(p[1]) < 1e-6);
        assert!(a.position(1.0).distance(p[2]) < 1e-6);
        // The tangent direction is shared by both spans at p[2].
        let (ta, tb) = (a.derivative(1.0).normalize(), b.derivative(0.0).normalize());
        assert!(ta.dot(tb) > 1.0 - 1e-5, "{ta} vs {tb}");
    }

    #[test]
    fn collinear_points_stay_on_their_line_and_evenly_spaced_ones_are_linear() {
        let s = Span::centripetal(Vec3::ZERO, Vec3::X, 2.0 * Vec3::X, 3.0 * Vec3::X);
        for k in 0..=10 {
            let u = k as f32 / 10.0;
            assert!(s.position(u).distance(Vec3::X * (1.0 + u)) < 1e-6);
        }
    }

    #[test]
    fn span_over_emission_is_a_steady_stream_s_parabola() {
        // Parcels from an outlet at the origin at 0.5 m/s sideways: the one that left τ before
        // now is at v0 τ + g τ²/2 and moves at v0 + g τ. Key particles left 0.3 s and 0.1 s ago.
        let (v0, g) = (Vec3::new(0.5, 0.0, 0.0), Vec3::new(0.0, -9.81, 0.0));
        let at = |tau: f32| (v0 * tau + 0.5 * g * tau * tau, v0 + g * tau);
        let span = Span::over_emission(at(0.3), at(0.1), 0.2);
        for k in 0..=10 {
            let u = k as f32 / 10.0;
            let (want, velocity) = at(0.3 - 0.2 * u);
            assert!(span.position(u).distance(want) < 1e-6, "{u}");
            assert!((span.derivative(u) + velocity * 0.2).length() < 1e-5, "{u}");
        }
    }

    #[test]
    fn coincident_points_give_finite_spans() {
        let z = Vec3::ZERO;
        let spans = [
            Span::centripetal(z, z, z, z),
            Span::centripetal(z, z, Vec3::Y, Vec3::Y),
            Span::centripetal(Vec3::X, Vec3::X, Vec3::X, Vec3::Y),
        ];
        for s in spans {
            for k in 0..=4 {
                let u = k as f32 / 4.0;
                assert!(s.position(u).is_finite() && s.derivative(u).is_finite());
            }
        }
    }
}
