//! The volume centroid of the part of a solid below a plane: where held liquid's centre of mass
//! is.
//!
//! As for the volume ([`level`](super::level)), the divergence theorem turns the first moment
//! of a closed mesh into a sum of signed tetrahedra from a fixed apex over its faces (Lien &
//! Kajiya, IEEE CG&A 4(10), 1984), each weighted by its own centroid. With the apex on the
//! plane, the cap that closes the cut lies in the plane and its tetrahedra are flat, so only
//! the faces' parts below the plane count: each triangle is clipped to the half-space
//! (Sutherland & Hodgman, CACM 17(1), 1974) and fanned from the apex. One pass, in f64.

use glam::Vec3;

use super::cavity::narrow;
use super::cavity::{Solid, Vec64, plane_normal};

impl Solid {
    /// The centroid, m (solid's frame), of the part of the solid where `normal · x <= offset`;
    /// the whole solid's at and above its highest point. `None` when that part is empty (at or
    /// below the lowest point, or a NaN offset). `normal` is meant to be unit, as for
    /// [`volume_below`](Self::volume_below).
    ///
    /// ```
    /// # use pourkit::glam::Vec3;
    /// // A cup 10 cm tall, filled 4 cm deep: its liquid's centre is 2 cm up, on the axis.
    /// let cup = pourkit::Cavity::cup(0.04, 0.1, 64)?;
    /// let c = cup.solid().centroid_below(Vec3::Y, 0.04).expect("not empty");
    /// assert!((c - Vec3::new(0.0, 0.02, 0.0)).length() < 1e-6);
    /// # Ok::<(), pourkit::PourError>(())
    /// ```
    #[must_use]
    pub fn centroid_below(&self, normal: Vec3, offset: f64) -> Option<Vec3> {
        let n = plane_normal(normal);
        let (low, high) = self.extent(normal);
        if offset.is_nan() || offset <= low {
            return None;
        }
        let whole = offset >= high;
        let length_squared = n.length_squared();
        let apex = if whole || length_squared == 0.0 {
            self.centre
        } else {
            self.centre + n * ((offset - n.dot(self.centre)) / length_squared)
        };
        let (mut six_volume, mut moment) = (0.0_f64, Vec64::ZERO);
        let mut polygon = [Vec64::ZERO; 4];
        for corners in &self.corners {
            let p = corners.map(|i| self.points[i as usize] - apex);
            let side = p.map(|q| {
                if whole {
                    -1.0
                } else {
                    n.dot(q + apex) - offset
                }
            });
            let mut len = 0;
            for k in 0..3 {
                let j = (k + 1) % 3;
                if side[k] <= 0.0 {
                    polygon[len] = p[k];
                    len += 1;
                }
                if (side[k] < 0.0 && side[j] > 0.0) || (side[k] > 0.0 && side[j] < 0.0) {
                    let t = side[k] / (side[k] - side[j]);
                    polygon[len] = p[k] + (p[j] - p[k]) * t;
                    len += 1;
                }
            }
            for j in 1..len.saturating_sub(1) {
                let (a, b, c) = (polygon[0], polygon[j], polygon[j + 1]);
                let six = a.dot(b.cross(c));
                six_volume += six;
                moment = moment + (a + b + c) * (six / 4.0);
            }
        }
        if six_volume.is_nan() || six_volume <= 0.0 {
            return None;
        }
        Some(narrow(apex + moment / six_volume))
    }
}

#[cfg(test)]
mod tests {
    use crate::container::Cavity;
    use glam::{Quat, Vec3};

    #[test]
    fn planes_through_the_middle_of_a_cylinder_cut_mirrored_halves() {
        // A cylinder is symmetric through its middle, so any plane through the middle cuts it
        // into two halves whose centroids are mirror images through it.
        let (r, h) = (0.04_f32, 0.1_f32);
        let cup = Cavity::cup(r, h, 128).expect("cup");
        let centre = Vec3::new(0.0, 0.5 * h, 0.0);
        for degrees in [0.0_f32, 20.0, 50.0] {
            let up = Quat::from_rotation_z(degrees.to_radians()) * Vec3::Y;
            let offset = f64::from(up.dot(centre));
            let below = cup.solid().centroid_below(up, offset).expect("half");
            let above = cup.solid().centroid_below(-up, -offset).expect("half");
            assert!(
                ((below + above) * 0.5 - centre).length() < 1e-6,
                "{degrees}°"
            );
            assert!(
                below.dot(up) < up.dot(centre),
                "{degrees}°: below the plane"
            );
        }
        // Upright, filled to y: the centroid is at y/2 on the axis; the whole cup's at h/2.
        let c = cup.solid().centroid_below(Vec3::Y, 0.03).expect("filled");
        assert!((c - Vec3::new(0.0, 0.015, 0.0)).length() < 1e-6, "{c}");
        let whole = cup.solid().centroid_below(Vec3::Y, 1.0).expect("full");
        assert!((whole - centre).length() < 1e-6, "{whole}");
        assert!(cup.solid().centroid_below(Vec3::Y, 0.0).is_none());
        assert!(cup.solid().centroid_below(Vec3::Y, f64::NAN).is_none());
    }

    #[test]
    fn a_tipped_cylinder_moves_its_liquid_by_the_closed_form() {
        // Upright cylinder, surface plane y = h0 − s x (a small slope s): the liquid's centre
        // moves to x̄ = −s R² / (4 h0) (the wedge's moment over the volume).
        let (r, h0, s) = (0.04_f64, 0.05_f64, 0.1_f64);
        let cup = Cavity::cup(r as f32, 0.1, 256).expect("cup");
        let normal = Vec3::new(s as f32, 1.0, 0.0).normalize();
        let offset = h0 * f64::from(normal.y);
        let c = cup.solid().centroid_below(normal, offset).expect("filled");
        let want = -s * r * r / (4.0 * h0);
        assert!(
            (f64::from(c.x) / want - 1.0).abs() < 2e-3,
            "{} vs {want}",
            c.x
        );
    }
}
