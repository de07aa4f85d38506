//! Rotation-minimising frames along the tube, so its polygonal rings do not twist: the double
//! reflection method of Wang, Jüttler, Zheng and Liu (2008), "Computation of rotation minimizing
//! frames", ACM Transactions on Graphics 27(1), article 2.
//!
//! From one ring to the next, the frame is reflected in the plane bisecting the two centres,
//! then in the plane that brings the reflected tangent onto the next tangent. Two reflections
//! make a rotation with no spin about the tangent to fourth order in the step, far better than
//! one-step parallel transport or a fixed "up" vector, which flips where the tube turns past it.

use glam::{Vec3, Vec3A};

/// Below this squared length a reflection plane is undefined and that reflection is skipped.
const TINY: f32 = 1e-30;

/// For rings given as (centre, unit tangent), a unit reference vector perpendicular to each
/// tangent, transported along without twist. The first is [`Vec3::any_orthonormal_vector`] of
/// the first tangent, so the result is deterministic.
pub(crate) fn rotation_minimizing_normals(
    rings: impl ExactSizeIterator<Item = (Vec3, Vec3)>,
) -> Vec<Vec3> {
    let mut normals = Vec::with_capacity(rings.len());
    // In SIMD vectors: the loop is a few dozen vector operations per ring, three times as many
    // instructions in scalar Vec3.
    let mut previous: Option<(Vec3A, Vec3A, Vec3A)> = None;
    for (x1, t1) in rings {
        let (x1, t1) = (Vec3A::from(x1), Vec3A::from(t1));
        let r = match previous {
            None => Vec3A::from(Vec3::from(t1).any_orthonormal_vector()),
            Some((x0, t0, r0)) => {
                // Reflection 1 in the plane bisecting the centres (normal v1), reflection 2 in
                // the one carrying the reflected tangent t_L onto t1 (normal v2 = t1 - t_L),
                // then the part along t1 (rounding) taken out. Expanded, that is
                // r0 - k1 (v1·r0) - k2 (v2·r0) - t1 (t1·r0), with k1 and k2 free of r0: the
                // three dots run side by side, and this loop's cost is the chain through r.
                let v1 = x1 - x0;
                let c1 = v1.length_squared();
                let f1 = if c1 > TINY { 2.0 / c1 } else { 0.0 };
                let t_l = t0 - v1 * (f1 * v1.dot(t0));
                let v2 = t1 - t_l;
                let c2 = v2.length_squared();
                let f2 = if c2 > TINY { 2.0 / c2 } else { 0.0 };
                let f12w = f1 * f2 * v2.dot(v1);
                let (a, b) = (t1.dot(v1), t1.dot(v2));
                let k1 = v1 * f1 - v2 * f12w - t1 * (f1 * a - f12w * b);
                let k2 = (v2 - t1 * b) * f2;
                let r = r0 - k1 * v1.dot(r0) - k2 * v2.dot(r0) - t1 * t1.dot(r0);
                // Reflections keep length, so only rounding drift (and tangents not quite
                // unit) can change it: normalise when it has strayed.
                if (r.length_squared() - 1.0).abs() < 1e-6 {
                    r
                } else {
                    r.try_normalize()
                        .unwrap_or_else(|| Vec3A::from(Vec3::from(t1).any_orthonormal_vector()))
                }
            }
        };
        normals.push(Vec3::from(r));
        previous = Some((x1, t1, r));
    }
    normals
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frames_stay_perpendicular_and_unit_round_a_hairpin() {
        let n = 64;
        let (centres, tangents): (Vec<Vec3>, Vec<Vec3>) = (0..n)
            .map(|k| {
                let a = core::f32::consts::PI * k as f32 / (n - 1) as f32;
                (
                    Vec3::new(a.cos(), a.sin(), 0.1 * a),
                    Vec3::new(-a.sin(), a.cos(), 0.1).normalize(),
                )
            })
            .unzip();
        let r = rotation_minimizing_normals(centres.iter().copied().zip(tangents.iter().copied()));
        for (r, t) in r.iter().zip(&tangents) {
            assert!((r.length() - 1.0).abs() < 1e-5 && r.dot(*t).abs() < 1e-5);
        }
    }

    #[test]
    fn a_straight_line_keeps_its_first_frame() {
        let centres: Vec<Vec3> = (0..5).map(|k| Vec3::Y * k as f32).collect();
        let r = rotation_minimizing_normals(centres.iter().map(|&c| (c, Vec3::Y)));
        assert!(r.iter().all(|x| x.distance(r[0]) < 1e-6));
    }
}
