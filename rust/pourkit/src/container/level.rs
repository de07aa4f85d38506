//! Volume below a plane, the cross-section area, and the level at which a solid holds a volume.
//!
//! The volume of a closed mesh is a sum of signed cones from any fixed point over its faces
//! (the divergence theorem; Lien & Kajiya, IEEE CG&A 4(10), 1984). For the part below the plane
//! `n · x = t`, take the apex on the plane: the cap that closes the cut lies in the plane and
//! adds nothing, so only the kept part of each triangle counts. A triangle's kept part lies in
//! the triangle's plane, so its cone is `(a − p)·N / 6` times the fraction of its area below the
//! plane, `N` being twice its area vector and `p = c + r n / |n|²` the apex (the solid's centre
//! `c` projected onto the plane):
//!
//! `V(t) = Σ (D − r m) f(t) / 6`, with `D = (a − c)·N`, `m = n·N / |n|²`, `r = t − n·c`, and
//! `f` the area fraction: the distribution function of `n · x` over a flat
//! triangle with sorted vertex heights `h0 ≤ h1 ≤ h2`, a quadratic on `[h0, h1]` and another on
//! `[h1, h2]` (the triangular distribution).
//!
//! So `V` is a cubic between consecutive vertex heights and `dV/dt` is the cross-section area.
//! One pass over the triangles gives `V` and its first three derivatives at `t`, which is the
//! exact cubic of the slab around `t`. The level for a volume is found by evaluating at a guess,
//! solving that slab's cubic when the target lies in the slab (exact, confirmed by one more
//! pass), and otherwise extrapolating that cubic (or, where it does not reach the target, a
//! Newton step from the slab's end), inside a bracket that only shrinks, with bisection when
//! it stalls: two or three passes typically, five at most in the tests; from a guess near the
//! level (a container's last level carried to its new volume), two. The heights are
//! computed once per call, so a pass is a few multiplications per triangle; along the solid's
//! own +Y (an upright container) they are computed once with the solid, and a solve costs its
//! passes alone.

use std::borrow::Cow;

use glam::Vec3;

use super::cavity::{Solid, Vec64, plane_normal};

/// The plane `normal · x = offset` under which a solid holds a given volume, and the
/// cross-section area there.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Level {
    /// Offset of the plane along the normal, m (in the solid's frame).
    pub offset: f64,
    /// Area of the cross-section (the liquid's free surface), m²: [`Solid::section_area`] at
    /// `offset`.
    pub area: f64,
}

impl Solid {
    /// The level at which the solid holds `volume` m³ below the plane `normal · x = offset`,
    /// `normal` being a unit vector in the solid's frame (world up, for held liquid).
    ///
    /// Never fails and never panics. `volume <= 0` (NaN counts as 0) gives the plane through
    /// the lowest point, `volume >= self.volume()` the plane through the highest, with the
    /// area of the faces lying there (0 at a vertex or an edge). Otherwise
    /// `volume_below(normal, offset)` equals `volume` to 1e-13 of the solid's volume (unless
    /// f64 cannot place the offset that finely). A zero or non-finite normal gives offset 0.
    ///
    /// ```
    /// # use pourkit::glam::Vec3;
    /// let cup = pourkit::Cavity::cup(0.04, 0.1, 64)?;
    /// let up = Vec3::new(0.4f32.sin(), 0.4f32.cos(), 0.0);
    /// let level = cup.solid().level_for_volume(up, 100e-6);
    /// assert!((cup.solid().volume_below(up, level.offset) - 100e-6).abs() < 1e-12 * cup.volume());
    /// # Ok::<(), pourkit::PourError>(())
    /// ```
    #[must_use]
    pub fn level_for_volume(&self, normal: Vec3, volume: f64) -> Level {
        self.level_and_passes(normal, volume).0
    }

    /// [`level_for_volume`](Self::level_for_volume), and how many passes over the triangles it
    /// took (for tests of its cost).
    pub(super) fn level_and_passes(&self, normal: Vec3, volume: f64) -> (Level, u32) {
        self.level_along(&self.sweep(normal), volume, None)
    }

    /// [`level_and_passes`](Self::level_and_passes) with the solid already seen along the
    /// normal: `sweep` is [`sweep`](Self::sweep)'s for it, so that several volumes solved along
    /// one normal make it once. `near`, an offset thought close to the level (the last level
    /// carried by the change of volume over its area), is the solve's first guess where it lies
    /// inside the solid: one pass then brings the level's slab, a second confirms it.
    pub(super) fn level_along(
        &self,
        sweep: &Sweep,
        volume: f64,
        near: Option<f64>,
    ) -> (Level, u32) {
        let total = self.volume();
        if volume.is_nan() || volume <= 0.0 {
            return (level(sweep.lowest, sweep.section_area(sweep.lowest)), 1);
        }
        if volume >= total {
            return (level(sweep.highest, sweep.section_area(sweep.highest)), 1);
        }
        sweep.solve(volume, total, near)
    }

    /// The solid seen along `normal`: the sweep made with the solid when `normal` is +Y bit for
    /// bit (so every result is the same as with a new sweep), else a new one.
    pub(super) fn sweep(&self, normal: Vec3) -> Cow<'_, Sweep> {
        if normal.to_array().map(f32::to_bits) == Vec3::Y.to_array().map(f32::to_bits) {
            Cow::Borrowed(&self.upright)
        } else {
            Cow::Owned(Sweep::new(self, normal))
        }
    }
}

fn level(offset: f64, area: f64) -> Level {
    Level {
        offset,
        area: area.max(0.0),
    }
}

/// Which one-sided derivative a pass gives where a vertex lies exactly in the plane: the slab
/// above the plane, or the slab below it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Side {
    Above,
    Below,
}

/// Most passes a solve makes; far more than the bisections f64 can resolve.
const MAX_PASSES: u32 = 200;
/// A solve stops when the volume below the plane is this close to the target, as a fraction of
/// the solid's volume (rounding in a pass is about 1e-15 of it).
const TOLERANCE: f64 = 1e-13;

/// One triangle seen along a normal.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Span {
    /// Its vertex heights, sorted, m.
    h: [f64; 3],
    /// `D = (a − centre)·N`.
    moment: f64,
    /// `m = n·N / |n|²`.
    tilt: f64,
    /// `1 / ((h1 − h0)(h2 − h0))` and `1 / ((h2 − h0)(h2 − h1))`, the scales of the area
    /// fraction below and above `h1`, divided once in a sweep that many passes use
    /// ([`Sweep::reused`]); zero in a sweep made for a few passes, which divides in the pass,
    /// and only for the triangles that the plane cuts. (A pass uses one only where its gaps
    /// are not zero; elsewhere it may be infinite.)
    scale: [f64; 2],
}

/// A solid seen along one normal: the heights of its vertices and triangles, computed once so
/// that each pass over the triangles is a few multiplications per triangle.
#[derive(Debug, Clone, PartialEq, Default)]
pub(super) struct Sweep {
    heights: Vec<f64>,
    spans: Vec<Span>,
    lowest: f64,
    highest: f64,
    /// `n · centre`: `t − shift` is the plane's offset from the centre.
    shift: f64,
    /// Whether each span's `scale` is divided out (see [`Sweep::reused`]).
    divided: bool,
}

impl Sweep {
    pub(super) fn new(solid: &Solid, normal: Vec3) -> Self {
        let n: Vec64 = plane_normal(normal);
        let length_squared = n.length_squared();
        let inverse = if length_squared > 0.0 {
            1.0 / length_squared
        } else {
            0.0
        };
        let heights: Vec<f64> = solid.points.iter().map(|p| n.dot(*p)).collect();
        let (lowest, highest) = heights
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(low, high), &h| {
                (low.min(h), high.max(h))
            });
        let spans = solid
            .corners
            .iter()
            .zip(&solid.moments)
            .zip(&solid.area_vectors)
            .map(|((c, &moment), area)| {
                let [mut a, mut b, mut d] = c.map(|i| heights[i as usize]);
                if a > b {
                    std::mem::swap(&mut a, &mut b);
                }
                if b > d {
                    std::mem::swap(&mut b, &mut d);
                }
                if a > b {
                    std::mem::swap(&mut a, &mut b);
                }
                Span {
                    h: [a, b, d],
                    moment,
                    tilt: n.dot(*area) * inverse,
                    scale: [0.0; 2],
                }
            })
            .collect();
        Self {
            heights,
            spans,
            lowest,
            highest,
            shift: n.dot(solid.centre),
            divided: false,
        }
    }

    /// [`new`](Self::new), with each triangle's scales divided out once: for a sweep kept and
    /// used for many passes (the same divisions, so the same results bit for bit).
    pub(super) fn reused(solid: &Solid, normal: Vec3) -> Self {
        let mut sweep = Self::new(solid, normal);
        for span in &mut sweep.spans {
            let [h0, h1, h2] = span.h;
            span.scale = [1.0 / ((h1 - h0) * (h2 - h0)), 1.0 / ((h2 - h0) * (h2 - h1))];
        }
        sweep.divided = true;
        sweep
    }

    pub(super) fn volume_below(&self, offset: f64, total: f64) -> f64 {
        if offset.is_nan() {
            f64::NAN
        } else if offset >= self.highest {
            total
        } else if offset <= self.lowest {
            0.0
        } else {
            self.taylor(offset, Side::Above)[0].clamp(0.0, total)
        }
    }

    pub(super) fn section_area(&self, offset: f64) -> f64 {
        let side = if offset == self.highest {
            Side::Below
        } else if offset >= self.lowest && offset < self.highest {
            Side::Above
        } else {
            return 0.0;
        };
        self.taylor(offset, side)[1].max(0.0)
    }

    /// `[V, V', V''/2, V'''/6]` at `t`: the exact cubic of `V` on the slab of vertex heights
    /// that starts at `t` (`Above`) or ends there (`Below`).
    fn taylor(&self, t: f64, side: Side) -> [f64; 4] {
        if self.divided {
            self.pass::<true>(t, side)
        } else {
            self.pass::<false>(t, side)
        }
    }

    /// [`taylor`](Self::taylor), with the spans' scales taken as divided out (`DIVIDED`) or
    /// divided here: two loops, so neither tests which for every triangle.
    fn pass<const DIVIDED: bool>(&self, t: f64, side: Side) -> [f64; 4] {
        let r = t - self.shift;
        let (mut s0, mut s1, mut s2, mut s3) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
        for span in &self.spans {
            let [h0, h1, h2] = span.h;
            let (past0, past1, past2) = match side {
                Side::Above => (t >= h0, t >= h1, t >= h2),
                Side::Below => (t > h0, t > h1, t > h2),
            };
            if !past0 {
                continue;
            }
            let m = span.tilt;
            let c = span.moment - r * m;
            if past2 {
                s0 += c;
                s1 -= m;
                continue;
            }
            // The area fraction below t and its first two derivatives. Each branch uses only
            // the scale (or divides only by the gaps) that its condition makes non-zero.
            let (f, f1, f2) = if past1 {
                let u = h2 - t;
                let k = if DIVIDED {
                    span.scale[1]
                } else {
                    1.0 / ((h2 - h0) * (h2 - h1))
                };
                (1.0 - u * u * k, 2.0 * u * k, -2.0 * k)
            } else {
                let u = t - h0;
                let k = if DIVIDED {
                    span.scale[0]
                } else {
                    1.0 / ((h1 - h0) * (h2 - h0))
                };
                (u * u * k, 2.0 * u * k, 2.0 * k)
            };
            s0 += c * f;
            s1 += c * f1 - m * f;
            s2 += c * f2 - 2.0 * m * f1;
            s3 -= 3.0 * m * f2;
        }
        [s0 / 6.0, s1 / 6.0, s2 / 12.0, s3 / 36.0]
    }

    /// The slab of vertex heights around `t`: the highest height `<= t` and the lowest `> t`.
    fn slab(&self, t: f64) -> (f64, f64) {
        self.heights
            .iter()
            .fold((f64::NEG_INFINITY, f64::INFINITY), |(low, high), &h| {
                if h <= t {
                    (low.max(h), high)
                } else {
                    (low, high.min(h))
                }
            })
    }

    /// The level for `target` in `(0, total)`, and the passes it took; `near` is a first guess
    /// (used where it lies strictly between the lowest and highest points).
    fn solve(&self, target: f64, total: f64, near: Option<f64>) -> (Level, u32) {
        let tolerance = TOLERANCE * total;
        let (mut lo, mut hi) = (self.lowest, self.highest);
        let (mut v_lo, mut v_hi) = (0.0, total);
        // Exact for a prism seen along its axis (an upright cup): one pass.
        let mut guess = match near {
            Some(t) if t > lo && t < hi => t,
            _ => lo + (hi - lo) * (target / total),
        };
        let mut best = (
            f64::INFINITY,
            Level {
                offset: lo,
                area: 0.0,
            },
        );
        let mut widths = [hi - lo; 2];
        for pass in 1..=MAX_PASSES {
            let t = guess;
            let cubic = self.taylor(t, Side::Above);
            let error = cubic[0] - target;
            if error.abs() < best.0 {
                best = (error.abs(), level(t, cubic[1]));
            }
            if error.abs() <= tolerance {
                return (best.1, pass);
            }
            let (k_lo, k_hi) = self.slab(t);
            let at = |x: f64| cubic[0] + x * (cubic[1] + x * (cubic[2] + x * cubic[3]));
            let slope = |x: f64| cubic[1] + x * (2.0 * cubic[2] + x * 3.0 * cubic[3]);
            // Where to go next: into the slab's cubic if the target lies in the slab, else a
            // Newton step from the slab's end (whose value the cubic gives for free).
            let mut inside = false;
            let next = if error < 0.0 {
                lo = t;
                v_lo = cubic[0];
                let (end, v_end) = if k_hi < hi {
                    (k_hi, at(k_hi - t))
                } else {
                    (hi, v_hi)
                };
                if v_end >= target {
                    inside = true;
                    t + cubic_root(cubic, target, 0.0, end - t)
                } else {
                    lo = end;
                    v_lo = v_end;
                    if at(hi - t) >= target {
                        t + cubic_root(cubic, target, end - t, hi - t)
                    } else {
                        end + (target - v_end) / slope(end - t)
                    }
                }
            } else {
                hi = t;
                v_hi = cubic[0];
                let (end, v_end) = if k_lo > lo {
                    (k_lo, at(k_lo - t))
                } else {
                    (lo, v_lo)
                };
                if v_end <= target {
                    inside = true;
                    t + cubic_root(cubic, target, end - t, 0.0)
                } else {
                    hi = end;
                    v_hi = v_end;
                    if at(lo - t) <= target {
                        t + cubic_root(cubic, target, lo - t, end - t)
                    } else {
                        end - (v_end - target) / slope(end - t)
                    }
                }
            };
            let width = hi - lo;
            if width <= 4.0 * f64::EPSILON * lo.abs().max(hi.abs()) {
                // The bracket is as narrow as f64 allows: take its better end.
                let end = if target - v_lo <= v_hi - target {
                    lo
                } else {
                    hi
                };
                let e = (if end == lo { v_lo } else { v_hi } - target).abs();
                if e < best.0 {
                    best = (e, level(end, self.section_area(end)));
                }
                return (best.1, pass);
            }
            let stalled = !inside && pass > 3 && width > 0.5 * widths[0];
            widths = [widths[1], width];
            // Never a point already evaluated (the bracket's ends): bisect instead.
            guess = if (inside || !stalled) && next > lo && next < hi {
                next
            } else {
                lo + 0.5 * width
            };
        }
        (best.1, MAX_PASSES)
    }
}

/// The `x` in `[xa, xb]` where the cubic `c0 + c1 x + c2 x² + c3 x³` reaches `target`, for a
/// cubic that rises through it there: Newton's method kept inside a shrinking bracket.
fn cubic_root(c: [f64; 4], target: f64, xa: f64, xb: f64) -> f64 {
    let q = |x: f64| c[0] - target + x * (c[1] + x * (c[2] + x * c[3]));
    let dq = |x: f64| c[1] + x * (2.0 * c[2] + x * 3.0 * c[3]);
    let (mut a, mut b) = (xa, xb);
    let (qa, qb) = (q(a), q(b));
    if qa >= 0.0 {
        return a;
    }
    if qb <= 0.0 {
        return b;
    }
    let mut x = a + (b - a) * (-qa / (qb - qa));
    for _ in 0..100 {
        let qx = q(x);
        if qx == 0.0 {
            return x;
        }
        if qx < 0.0 {
            a = x;
        } else {
            b = x;
        }
        let newton = x - qx / dq(x);
        let step = if newton > a && newton < b {
            newton
        } else {
            0.5 * (a + b)
        };
        if step == x || b <= a {
            return step;
        }
        x = step;
    }
    x
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::container::Cavity;
    use crate::container::cavity::Widen;
    use glam::Quat;
    use rand::{Rng, SeedableRng};
    use std::f64::consts::PI;

    /// A unit normal tilted by `degrees` from +Y about `axis`.
    fn tilted(axis: Vec3, degrees: f32) -> Vec3 {
        Quat::from_axis_angle(axis.normalize(), degrees.to_radians()) * Vec3::Y
    }

    const TILTS: [f32; 10] = [0.0, 15.0, 30.0, 45.0, 60.0, 89.0, 90.0, 120.0, 179.0, 180.0];

    fn oblique() -> Vec3 {
        Vec3::new(1.0, 0.4, 0.7)
    }

    #[test]
    fn the_kept_upright_sweep_gives_what_a_new_one_gives_bit_for_bit() {
        let cup = Cavity::cup(0.04, 0.1, 64).expect("valid cup");
        let beaker = Cavity::beaker(0.045, 0.1, 0.008, 64).expect("valid beaker");
        for solid in [
            cup.solid(),
            beaker.solid(),
            &Solid::sphere(0.05, 12, 8).expect("sphere"),
        ] {
            let (kept, new) = (&solid.upright, Sweep::new(solid, Vec3::Y));
            assert!(kept.divided && !new.divided);
            let (low, high) = (new.lowest, new.highest);
            for i in 0..=100 {
                let t = low + (high - low) * f64::from(i) / 100.0;
                for side in [Side::Above, Side::Below] {
                    let bits = |c: [f64; 4]| c.map(f64::to_bits);
                    assert_eq!(bits(kept.taylor(t, side)), bits(new.taylor(t, side)), "{t}");
                }
                if i == 0 || i == 100 {
                    continue; // A solve is for volumes strictly between empty and full.
                }
                let v = solid.volume() * f64::from(i) / 100.0;
                let (a, b) = (
                    kept.solve(v, solid.volume(), None),
                    new.solve(v, solid.volume(), None),
                );
                assert_eq!(a.0.offset.to_bits(), b.0.offset.to_bits());
                assert_eq!(a.0.area.to_bits(), b.0.area.to_bits());
            }
        }
    }

    // ---- Box: slicing and polygon clipping, a method that shares nothing with the sweep ----

    /// Area of `{(u, v) in [u0, u1] × [v0, v1] : a u + b v <= e}`: the rectangle clipped by the
    /// half-plane (Sutherland–Hodgman), then the shoelace formula.
    fn rectangle_below(u: [f64; 2], v: [f64; 2], a: f64, b: f64, e: f64) -> f64 {
        let corners = [[u[0], v[0]], [u[1], v[0]], [u[1], v[1]], [u[0], v[1]]];
        let s = |p: [f64; 2]| a * p[0] + b * p[1] - e;
        let mut kept: Vec<[f64; 2]> = Vec::new();
        for i in 0..4 {
            let (p, q) = (corners[i], corners[(i + 1) % 4]);
            let (sp, sq) = (s(p), s(q));
            if sp <= 0.0 {
                kept.push(p);
            }
            if (sp < 0.0) != (sq < 0.0) && sp != 0.0 && sq != 0.0 {
                let w = sp / (sp - sq);
                kept.push([p[0] + w * (q[0] - p[0]), p[1] + w * (q[1] - p[1])]);
            }
        }
        let mut area = 0.0;
        for i in 0..kept.len() {
            let (p, q) = (kept[i], kept[(i + 1) % kept.len()]);
            area += p[0] * q[1] - q[0] * p[1];
        }
        area / 2.0
    }

    /// Volume of the box `[lo, hi]` where `n · x <= d`: the integral over the axis along which
    /// `n` is largest of the clipped rectangle's area, a quadratic between the heights at which
    /// the cutting line crosses a corner, so three-point Gauss–Legendre is exact on each piece.
    fn box_below(lo: Vec64, hi: Vec64, n: Vec64, d: f64) -> f64 {
        let k = if n.x.abs() >= n.y.abs() && n.x.abs() >= n.z.abs() {
            0
        } else if n.y.abs() >= n.z.abs() {
            1
        } else {
            2
        };
        let (i, j) = ((k + 1) % 3, (k + 2) % 3);
        let mut cuts = vec![lo[k], hi[k]];
        for ci in [lo[i], hi[i]] {
            for cj in [lo[j], hi[j]] {
                let s = (d - n[i] * ci - n[j] * cj) / n[k];
                if s > lo[k] && s < hi[k] {
                    cuts.push(s);
                }
            }
        }
        cuts.sort_by(f64::total_cmp);
        let nodes = [-(0.6f64.sqrt()), 0.0, 0.6f64.sqrt()];
        let weights = [5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0];
        let mut volume = 0.0;
        for w in cuts.windows(2) {
            let (mid, half) = (0.5 * (w[0] + w[1]), 0.5 * (w[1] - w[0]));
            for (x, wt) in nodes.iter().zip(weights) {
                let s = mid + half * x;
                volume += wt
                    * half
                    * rectangle_below([lo[i], hi[i]], [lo[j], hi[j]], n[i], n[j], d - n[k] * s);
            }
        }
        volume
    }

    #[test]
    fn box_against_slicing() {
        let size = Vec3::new(0.12, 0.2, 0.07);
        let cuboid = Cavity::cuboid(size).expect("valid box");
        let solid = cuboid.solid();
        let lo = Vec3::new(-0.5 * size.x, 0.0, -0.5 * size.z).widen();
        let hi = Vec3::new(0.5 * size.x, size.y, 0.5 * size.z).widen();
        let total = (hi - lo).x * (hi - lo).y * (hi - lo).z;
        assert!((solid.volume() - total).abs() < 1e-15 * total);
        for axis in [Vec3::X, oblique()] {
            for degrees in TILTS {
                let normal = tilted(axis, degrees);
                let n = normal.widen();
                let (low, high) = solid.extent(normal);
                for i in 0..=20 {
                    let d = low + (high - low) * f64::from(i) / 20.0;
                    let want = box_below(lo, hi, n, d);
                    let got = solid.volume_below(normal, d);
                    assert!(
                        (got - want).abs() <= 1e-9 * total,
                        "{degrees}° about {axis}, offset {d}: {got} vs {want}"
                    );
                }
                for fraction in [1e-6, 0.01, 0.25, 0.5, 0.75, 0.99, 1.0 - 1e-6] {
                    let level = solid.level_for_volume(normal, fraction * total);
                    let want = box_below(lo, hi, n, level.offset);
                    assert!(
                        (want - fraction * total).abs() <= 1e-9 * total,
                        "{degrees}° about {axis}, {fraction}: {want}"
                    );
                    // The area is the reference's derivative.
                    let room = (level.offset - low).min(high - level.offset);
                    let step = (1e-6 * (high - low)).min(0.25 * room);
                    let slope = (box_below(lo, hi, n, level.offset + step)
                        - box_below(lo, hi, n, level.offset - step))
                        / (2.0 * step);
                    assert!(
                        (level.area - slope).abs() <= 1e-5 * total / (high - low),
                        "{degrees}° about {axis}, {fraction}: area {} vs {slope}",
                        level.area
                    );
                }
            }
        }
    }

    // ---- The same mesh as tetrahedra from an inner point, each clipped in closed form ----

    fn tetrahedron(p: [Vec64; 4]) -> f64 {
        (p[1] - p[0]).dot((p[2] - p[0]).cross(p[3] - p[0])) / 6.0
    }

    /// Volume of a tetrahedron below the plane, from its corners' signed distances: a corner
    /// tetrahedron (one corner on its side), or a prism split in three (two on each side).
    fn tetrahedron_below(p: [Vec64; 4], n: Vec64, d: f64) -> f64 {
        let volume = tetrahedron(p);
        let s = p.map(|x| n.dot(x) - d);
        let below: Vec<usize> = (0..4).filter(|&i| s[i] < 0.0).collect();
        let above: Vec<usize> = (0..4).filter(|&i| s[i] >= 0.0).collect();
        let corner = |i: usize| -> f64 {
            (0..4)
                .filter(|&j| j != i)
                .map(|j| s[i] / (s[i] - s[j]))
                .product()
        };
        match below.len() {
            0 => 0.0,
            4 => volume,
            1 => volume * corner(below[0]),
            3 => volume * (1.0 - corner(above[0])),
            _ => {
                let cut = |i: usize, j: usize| p[i] + (p[j] - p[i]) * (s[i] / (s[i] - s[j]));
                let (a, b, c, e) = (below[0], below[1], above[0], above[1]);
                let (ac, ae, bc, be) = (cut(a, c), cut(a, e), cut(b, c), cut(b, e));
                let prism = tetrahedron([p[a], ac, ae, p[b]]).abs()
                    + tetrahedron([ac, ae, p[b], bc]).abs()
                    + tetrahedron([ae, p[b], bc, be]).abs();
                prism * volume.signum()
            }
        }
    }

    fn fan_below(solid: &Solid, inner: Vec64, n: Vec64, d: f64) -> f64 {
        let v = solid.vertices();
        solid
            .triangles()
            .iter()
            .map(|t| {
                let [a, b, c] = t.map(|i| v[i as usize].widen());
                tetrahedron_below([inner, a, b, c], n, d)
            })
            .sum()
    }

    fn shapes() -> Vec<(&'static str, Solid, Vec64)> {
        let cup = Cavity::cup(0.04, 0.1, 48).expect("valid cup");
        let cone = Cavity::cone(0.05, 0.02, 0.12, 40).expect("valid frustum");
        let point = Cavity::cone(0.0, 0.03, 0.08, 33).expect("valid cone");
        let sphere = Solid::sphere(0.05, 24, 32).expect("valid sphere");
        vec![
            ("cup", cup.solid().clone(), Vec64::new(0.0, 0.05, 0.0)),
            ("frustum", cone.solid().clone(), Vec64::new(0.0, 0.05, 0.0)),
            ("cone", point.solid().clone(), Vec64::new(0.0, 0.05, 0.0)),
            ("sphere", sphere, Vec64::ZERO),
        ]
    }

    #[test]
    fn curved_meshes_against_clipped_tetrahedra() {
        for (name, solid, inner) in shapes() {
            let total = solid.volume();
            assert!(
                (fan_below(&solid, inner, Vec64::new(0.0, 1.0, 0.0), 1.0) - total).abs()
                    < 1e-12 * total
            );
            for axis in [Vec3::X, Vec3::Z, oblique()] {
                for degrees in TILTS {
                    let normal = tilted(axis, degrees);
                    let (low, high) = solid.extent(normal);
                    for i in 0..=16 {
                        let d = low + (high - low) * f64::from(i) / 16.0;
                        let want = fan_below(&solid, inner, normal.widen(), d);
                        let got = solid.volume_below(normal, d);
                        assert!(
                            (got - want).abs() <= 1e-9 * total,
                            "{name} {degrees}° about {axis}, offset {d}: {got} vs {want}"
                        );
                    }
                }
            }
        }
    }

    // ---- True curved shapes, in closed form or by quadrature ----

    /// Volume of the cylinder `x² + z² <= R², 0 <= y <= H` where `x sinθ + y cosθ <= d`
    /// (`cosθ > 0`): `∫ 2√(R² − x²) clamp(a + b x, 0, H) dx` with `x = R sin φ`, in closed form
    /// on the pieces between the kinks of the clamp.
    fn cylinder_below(radius: f64, height: f64, theta: f64, d: f64) -> f64 {
        let (a, b) = (d / theta.cos(), -theta.tan());
        let linear = |p: f64| {
            2.0 * radius
                * radius
                * (a * (p / 2.0 + (2.0 * p).sin() / 4.0) - b * radius * p.cos().powi(3) / 3.0)
        };
        let full = |p: f64| 2.0 * radius * radius * height * (p / 2.0 + (2.0 * p).sin() / 4.0);
        let mut cuts = vec![-PI / 2.0, PI / 2.0];
        if b != 0.0 {
            for level in [0.0, height] {
                let s = (level - a) / (b * radius);
                if s.abs() < 1.0 {
                    cuts.push(s.asin());
                }
            }
        }
        cuts.sort_by(f64::total_cmp);
        cuts.windows(2)
            .map(|w| {
                let y = a + b * radius * (0.5 * (w[0] + w[1])).sin();
                if y <= 0.0 {
                    0.0
                } else if y >= height {
                    full(w[1]) - full(w[0])
                } else {
                    linear(w[1]) - linear(w[0])
                }
            })
            .sum()
    }

    /// Volume of the solid of revolution about +Y with radius `rho(y)` on `[y0, y1]` where
    /// `x sinθ + y cosθ <= d`: the integral over y of the area of a disk left of a line,
    /// by Gauss–Legendre on pieces split where the line is tangent to the disk, each piece
    /// smoothed at its ends by `y = y_a + (y_b − y_a)(3u² − 2u³)`.
    fn revolution_below(rho: &dyn Fn(f64) -> f64, y0: f64, y1: f64, theta: f64, d: f64) -> f64 {
        let (s, c) = theta.sin_cos();
        let slice = |y: f64| {
            let r = rho(y).max(0.0);
            if s.abs() <= 1e-15 {
                return if y * c <= d { PI * r * r } else { 0.0 };
            }
            let x = (d - y * c) / s; // the disk's part with x <= x (s > 0)
            if x <= -r {
                0.0
            } else if x >= r {
                PI * r * r
            } else {
                r * r * (-x / r).acos() + x * (r * r - x * x).sqrt()
            }
        };
        // Tangent heights, found by bisection on the sign of |x(y)| − rho(y).
        let mut cuts = vec![y0, y1];
        if s.abs() <= 1e-15 && d / c > y0 && d / c < y1 {
            cuts.push(d / c);
        }
        let samples = 4000;
        let gap = |y: f64| ((d - y * c) / s).abs() - rho(y);
        for k in 0..samples {
            let (mut a, mut b) = (
                y0 + (y1 - y0) * f64::from(k) / f64::from(samples),
                y0 + (y1 - y0) * f64::from(k + 1) / f64::from(samples),
            );
            if s.abs() > 1e-15 && (gap(a) < 0.0) != (gap(b) < 0.0) {
                for _ in 0..100 {
                    let m = 0.5 * (a + b);
                    if (gap(m) < 0.0) == (gap(a) < 0.0) {
                        a = m;
                    } else {
                        b = m;
                    }
                }
                cuts.push(0.5 * (a + b));
            }
        }
        cuts.sort_by(f64::total_cmp);
        let (nodes, weights) = gauss_legendre_16();
        let mut volume = 0.0;
        for w in cuts.windows(2) {
            let pieces = 64;
            for k in 0..pieces {
                let (u0, u1) = (
                    f64::from(k) / f64::from(pieces),
                    f64::from(k + 1) / f64::from(pieces),
                );
                for (x, wt) in nodes.iter().zip(&weights) {
                    let u = 0.5 * (u0 + u1) + 0.5 * (u1 - u0) * x;
                    let y = w[0] + (w[1] - w[0]) * (3.0 * u * u - 2.0 * u * u * u);
                    let dy = (w[1] - w[0]) * 6.0 * u * (1.0 - u);
                    volume += wt * 0.5 * (u1 - u0) * dy * slice(y);
                }
            }
        }
        volume
    }

    /// 16-point Gauss–Legendre nodes and weights on [-1, 1], by Newton on the Legendre
    /// polynomial.
    fn gauss_legendre_16() -> (Vec<f64>, Vec<f64>) {
        let n = 16;
        let mut nodes = Vec::new();
        let mut weights = Vec::new();
        for i in 1..=n {
            let mut x = (PI * (f64::from(i) - 0.25) / (f64::from(n) + 0.5)).cos();
            let mut dp = 0.0;
            for _ in 0..100 {
                let (mut p0, mut p1) = (1.0, x);
                for k in 2..=n {
                    let k = f64::from(k);
                    let p2 = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
                    p0 = p1;
                    p1 = p2;
                }
                dp = f64::from(n) * (x * p1 - p0) / (x * x - 1.0);
                let dx = p1 / dp;
                x -= dx;
                if dx.abs() < 1e-16 {
                    break;
                }
            }
            nodes.push(x);
            weights.push(2.0 / ((1.0 - x * x) * dp * dp));
        }
        (nodes, weights)
    }

    /// Error of the mesh against the curved shape, as a fraction of the curved shape's volume,
    /// worst over a sweep of offsets.
    fn worst_error(solid: &Solid, truth: &dyn Fn(f64, f64) -> f64, theta: f64, total: f64) -> f64 {
        let normal = Vec3::new(theta.sin() as f32, theta.cos() as f32, 0.0);
        let (low, high) = solid.extent(normal);
        (1..16)
            .map(|i| {
                let d = low + (high - low) * f64::from(i) / 16.0;
                (solid.volume_below(normal, d) - truth(theta, d)).abs() / total
            })
            .fold(0.0, f64::max)
    }

    #[test]
    fn quadrature_matches_closed_forms() {
        // The two references agree where both apply (a cylinder), and the frustum's.
        let (r, h) = (0.04, 0.1);
        for theta in [0.0f64, 0.2, 0.7, 1.2] {
            for d in [0.01, 0.04, 0.07, 0.09] {
                let a = cylinder_below(r, h, theta, d);
                let b = revolution_below(&|_| r, 0.0, h, theta, d);
                assert!(
                    (a - b).abs() < 1e-10 * PI * r * r * h,
                    "{theta} {d}: {a} vs {b}"
                );
            }
        }
        let frustum = revolution_below(&|y| 0.05 - 0.25 * y, 0.0, 0.12, 0.0, 0.07);
        let want = PI * 0.07 / 3.0 * (0.05f64.powi(2) + 0.05 * 0.0325 + 0.0325f64.powi(2));
        assert!((frustum - want).abs() < 1e-12 * want);
    }

    #[test]
    fn curved_meshes_against_curved_shapes() {
        let (r, h) = (0.04f64, 0.1f64);
        let cylinder = PI * r * r * h;
        let cyl = |theta: f64, d: f64| cylinder_below(r, h, theta, d);
        let (rb, rt, hc) = (0.05f64, 0.02f64, 0.12f64);
        let rho = move |y: f64| rb + (rt - rb) * y / hc;
        let frustum_volume = PI * hc / 3.0 * (rb * rb + rb * rt + rt * rt);
        let frustum = |theta: f64, d: f64| revolution_below(&rho, 0.0, hc, theta, d);
        let big = 0.05f64;
        let ball_volume = 4.0 / 3.0 * PI * big.powi(3);
        let ball = |_: f64, d: f64| {
            let k = (big + d).clamp(0.0, 2.0 * big);
            PI * k * k * (3.0 * big - k) / 3.0
        };

        for theta in [0.0f64, 0.3, 0.8, 1.3] {
            let mut previous = [f64::NAN; 3];
            for segments in [32u32, 64, 128] {
                let cup = Cavity::cup(r as f32, h as f32, segments).expect("valid cup");
                let cone =
                    Cavity::cone(rb as f32, rt as f32, hc as f32, segments).expect("valid frustum");
                let sphere =
                    Solid::sphere(big as f32, segments / 2, segments).expect("valid sphere");
                let errors = [
                    worst_error(cup.solid(), &cyl, theta, cylinder),
                    worst_error(cone.solid(), &frustum, theta, frustum_volume),
                    worst_error(&sphere, &ball, theta, ball_volume),
                ];
                // Area-scaled polygons: a horizontal cut of the cup or frustum is exact up to
                // the vertices' f32 rounding (~3e-8); tilted cuts miss the circle by a little
                // more, falling faster than 1/N². The UV sphere's vertices lie on the sphere,
                // so it misses by ~15/N² of its volume.
                let n2 = (32.0 / f64::from(segments)).powi(2);
                let bound = [
                    1e-7 + if theta == 0.0 { 0.0 } else { 1e-5 * n2 },
                    1e-7 + if theta == 0.0 { 0.0 } else { 1e-5 * n2 },
                    0.02 * n2,
                ];
                for k in 0..3 {
                    assert!(
                        errors[k] < bound[k],
                        "shape {k}, θ {theta}, N {segments}: {}",
                        errors[k]
                    );
                }
                if previous[2].is_finite() {
                    // The sphere's error falls as 1/N²: 4× per doubling.
                    let ratio = previous[2] / errors[2];
                    assert!(
                        (3.5..4.5).contains(&ratio),
                        "sphere θ {theta}: ratio {ratio}"
                    );
                }
                if segments == 64 && theta > 0.5 {
                    // Steep cuts, where the error is above the f32 floor at 32 segments: at
                    // least 4× less per doubling for the cup and the frustum too.
                    for k in 0..2 {
                        let ratio = previous[k] / errors[k];
                        assert!(ratio > 4.0, "shape {k} θ {theta}: ratio {ratio}");
                    }
                }
                previous = errors;
            }
        }
    }

    // ---- Round trip, edge cases, cost ----

    fn normals() -> Vec<Vec3> {
        let mut list = vec![
            Vec3::Y,
            -Vec3::Y,
            Vec3::X,
            -Vec3::X,
            Vec3::Z,
            -Vec3::Z,
            Vec3::new(1.0, 1.0, 0.0).normalize(),
            tilted(Vec3::X, 89.0),
            tilted(oblique(), 179.0),
        ];
        let mut rng = rand_pcg::Pcg64::seed_from_u64(7);
        for _ in 0..40 {
            let v = Vec3::new(
                rng.random_range(-1.0..1.0),
                rng.random_range(-1.0..1.0),
                rng.random_range(-1.0..1.0),
            );
            if v.length() > 0.1 {
                list.push(v.normalize());
            }
        }
        list
    }

    fn round_trip_solids() -> Vec<(&'static str, Solid)> {
        let mut list = shapes()
            .into_iter()
            .map(|(name, solid, _)| (name, solid))
            .collect::<Vec<_>>();
        list.push((
            "beaker",
            Cavity::beaker(0.04, 0.1, 0.015, 64)
                .expect("valid beaker")
                .solid()
                .clone(),
        ));
        list.push((
            "box",
            Cavity::cuboid(Vec3::new(0.1, 0.05, 0.2))
                .expect("valid box")
                .solid()
                .clone(),
        ));
        list.push((
            "small cup",
            Cavity::cup(0.04, 0.1, 3)
                .expect("valid cup")
                .solid()
                .clone(),
        ));
        list
    }

    #[test]
    fn level_round_trip() {
        let mut passes = Vec::new();
        for (name, solid) in round_trip_solids() {
            let total = solid.volume();
            let volumes = [
                0.0,
                1e-300,
                1e-15 * total,
                1e-9 * total,
                0.001 * total,
                0.3 * total,
                0.5 * total,
                0.999_999 * total,
                total,
                2.0 * total,
                -1.0,
                f64::NAN,
                f64::INFINITY,
                f64::NEG_INFINITY,
            ];
            for normal in normals() {
                let (low, high) = solid.extent(normal);
                for &volume in &volumes {
                    let (level, count) = solid.level_and_passes(normal, volume);
                    let held = if volume > 0.0 { volume.min(total) } else { 0.0 };
                    let got = solid.volume_below(normal, level.offset);
                    assert!(
                        (got - held).abs() <= 1e-12 * total,
                        "{name} {normal} {volume}: {got} at {}",
                        level.offset
                    );
                    assert!(level.offset >= low && level.offset <= high, "{name}");
                    assert_eq!(
                        level.area,
                        solid.section_area(normal, level.offset),
                        "{name}"
                    );
                    if volume.is_nan() || volume <= 0.0 {
                        assert_eq!(level.offset, low);
                    } else if volume >= total {
                        assert_eq!(level.offset, high);
                    } else {
                        passes.push(count);
                    }
                }
            }
        }
        // The cost: passes over the triangles per solve (2 to 3 typically, 5 at most when this
        // was written), so a regression in the root finder shows here and not only in timings.
        passes.sort_unstable();
        let median = passes[passes.len() / 2];
        let worst = passes[passes.len() - 1];
        assert!(
            median <= 3 && worst <= 8,
            "passes: median {median}, worst {worst}"
        );
    }

    #[test]
    fn a_solve_from_the_last_level_carried_to_the_new_volume_takes_two_passes() {
        // A step's re-level: the level of a volume, then of a little less (a pour) or more (an
        // arrival), from the first carried down or up by the change over its area.
        let mut passes = Vec::new();
        for (name, solid) in round_trip_solids() {
            let total = solid.volume();
            for normal in normals() {
                let sweep = solid.sweep(normal);
                for fill in [0.05, 0.3, 0.5, 0.9] {
                    let (level, _) = solid.level_and_passes(normal, fill * total);
                    for change in [-1e-3, -1e-6, 1e-6, 1e-3] {
                        let volume = (fill + change) * total;
                        let near = level.offset + change * total / level.area;
                        let (next, count) = solid.level_along(&sweep, volume, Some(near));
                        let got = solid.volume_below(normal, next.offset);
                        assert!(
                            (got - volume).abs() <= 1e-12 * total,
                            "{name} {normal} {volume}: {got} at {}",
                            next.offset
                        );
                        assert_eq!(next.area, solid.section_area(normal, next.offset));
                        passes.push(count);
                    }
                }
            }
        }
        passes.sort_unstable();
        let median = passes[passes.len() / 2];
        let worst = passes[passes.len() - 1];
        assert!(
            median <= 2 && worst <= 5,
            "passes: median {median}, worst {worst}"
        );
    }

    #[test]
    fn degenerate_normals_do_not_panic() {
        let cup = Cavity::cup(0.04, 0.1, 16).expect("valid cup");
        let solid = cup.solid();
        for normal in [Vec3::ZERO, Vec3::NAN, Vec3::new(f32::INFINITY, 1.0, 0.0)] {
            let level = solid.level_for_volume(normal, 0.5 * solid.volume());
            assert_eq!(level.offset, 0.0);
            assert_eq!(level.area, 0.0);
            assert_eq!(solid.volume_below(normal, 1.0), solid.volume());
            assert_eq!(solid.volume_below(normal, -1.0), 0.0);
        }
        // A non-unit normal is the half-space as written.
        let v = solid.volume_below(Vec3::Y * 2.0, f64::from(0.1f32));
        assert!((v - 0.5 * solid.volume()).abs() < 1e-12 * solid.volume());
        assert!(solid.volume_below(Vec3::Y, f64::NAN).is_nan());
    }

    #[test]
    fn volume_is_monotone_and_area_is_its_derivative() {
        for (name, solid) in round_trip_solids() {
            let total = solid.volume();
            for normal in normals().into_iter().take(12) {
                let (low, high) = solid.extent(normal);
                let mut last = 0.0;
                for i in 0..=400 {
                    let d = low + (high - low) * f64::from(i) / 400.0;
                    let v = solid.volume_below(normal, d);
                    assert!(v >= last - 1e-15 * total, "{name} {normal} at {d}");
                    last = v;
                }
                for i in 1..10 {
                    let d = low + (high - low) * (f64::from(i) / 10.0 + 0.0123);
                    let step = 1e-6 * (high - low);
                    let slope = (solid.volume_below(normal, d + step)
                        - solid.volume_below(normal, d - step))
                        / (2.0 * step);
                    let area = solid.section_area(normal, d);
                    assert!(
                        (area - slope).abs() <= 1e-5 * total / (high - low),
                        "{name} {normal} at {d}: {area} vs {slope}"
                    );
                }
            }
        }
    }

    #[test]
    fn empty_and_full_levels_report_the_faces_there() {
        let cup = Cavity::cup(0.04, 0.1, 64).expect("valid cup");
        let solid = cup.solid();
        let disk = solid.section_area(Vec3::Y, 0.05);
        let empty = solid.level_for_volume(Vec3::Y, 0.0);
        let full = solid.level_for_volume(Vec3::Y, solid.volume());
        assert_eq!((empty.offset, full.offset), (0.0, f64::from(0.1f32)));
        assert!((empty.area - disk).abs() < 1e-12 * disk);
        assert!((full.area - disk).abs() < 1e-12 * disk);
        // Upside down: the opening is lowest.
        let down = solid.level_for_volume(-Vec3::Y, 0.0);
        assert!((down.area - disk).abs() < 1e-12 * disk);
        // On its side, the lowest point is an edge: no area.
        let side = solid.level_for_volume(Vec3::X, 0.0);
        assert!(side.area < 1e-12 * disk);
        // Outside the solid, no cross-section.
        assert_eq!(solid.section_area(Vec3::Y, 0.2), 0.0);
        assert_eq!(solid.section_area(Vec3::Y, -0.2), 0.0);
    }
}
