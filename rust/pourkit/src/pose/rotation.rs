//! Quaternion helpers shared by poses, tracks and the filter: the rotation vector (log map),
//! shortest-path slerp and the double-cover fix.
//!
//! Slerp as in K. Shoemake, "Animating rotation with quaternion curves", SIGGRAPH 1985, written
//! as `a · exp(t · log(a⁻¹ b))` with the same log map ([`rotation_vector`]) that velocities and
//! extrapolation use, so an interpolated turn and a measured angular velocity always agree. The
//! angle comes from `atan2(|v|, w)`, well conditioned at every angle, and the result is
//! renormalised.

use glam::{Quat, Vec3};

/// `q` or `-q`, whichever lies in the same hemisphere as `reference` (non-negative dot), so that
/// interpolating from `reference` goes the short way round. Both name the same rotation.
#[must_use]
pub(crate) fn same_hemisphere(q: Quat, reference: Quat) -> Quat {
    if q.dot(reference) < 0.0 { -q } else { q }
}

/// The rotation vector (axis × angle, rad) of the unit quaternion `q`, angle in `[0, π]`: the
/// shortest of the two rotations that `q` and `-q` stand for.
#[must_use]
pub(crate) fn rotation_vector(q: Quat) -> Vec3 {
    let q = if q.w < 0.0 { -q } else { q };
    let v = q.xyz();
    let sin_half = v.length();
    if sin_half > 0.0 {
        v * (2.0 * sin_half.atan2(q.w) / sin_half)
    } else {
        Vec3::ZERO
    }
}

/// Spherical interpolation from `a` (t = 0) to `b` (t = 1) by the shortest path; `t` outside
/// `[0, 1]` continues along the same great circle. Both must be unit quaternions.
#[must_use]
pub(crate) fn slerp(a: Quat, b: Quat, t: f32) -> Quat {
    let relative = a.conjugate() * same_hemisphere(b, a);
    (a * Quat::from_scaled_axis(rotation_vector(relative) * t)).normalize()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rotation_vector_inverts_from_scaled_axis() {
        let axis = Vec3::new(1.0, -2.0, 0.5).normalize();
        for angle in [0.0_f32, 1e-6, 0.01, 1.0, 3.0, 3.1] {
            let q = Quat::from_axis_angle(axis, angle);
            let got = rotation_vector(q);
            assert!((got - axis * angle).length() < 1e-6, "{angle}: {got}");
            // -q is the same rotation.
            assert!((rotation_vector(-q) - axis * angle).length() < 1e-6);
        }
    }

    #[test]
    fn slerp_follows_a_fixed_axis_turn() {
        let axis = Vec3::Z;
        let a = Quat::from_axis_angle(axis, 0.3);
        for step in [1e-4_f32, 1e-2, 1.0, 3.0] {
            let b = Quat::from_axis_angle(axis, 0.3 + step);
            for t in [0.0_f32, 0.25, 0.5, 1.0, 1.5] {
                let expected = Quat::from_axis_angle(axis, 0.3 + step * t);
                // -b is the same rotation: the same short path.
                for end in [b, -b] {
                    let got = slerp(a, end, t);
                    assert!(rotation_vector(expected.conjugate() * got).length() < 1e-6);
                    assert!((got.length() - 1.0).abs() < 1e-6);
                }
            }
        }
    }
}
