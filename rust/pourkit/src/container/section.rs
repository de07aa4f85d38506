//! The cross-section of a solid by a plane: its area, centroid and mean square radius, where a
//! swirl's paraboloid is centred.
//!
//! The section's boundary is where the plane cuts the solid's triangles: one segment per
//! triangle that crosses it, oriented counter-clockwise seen from the plane's normal (the
//! reverse of the triangle's own order along the cut). Green's theorem turns the area and its
//! moments into sums over those segments, each the triangle it makes with a fixed point of the
//! plane: area `½ n̂·(a × b)`, first moment that times `(a + b)/3`, second moment about the
//! point that times `(|a|² + a·b + |b|²)/6` (Steger, "On the calculation of arbitrary
//! moments of polygons", 1996). One pass over the triangles, in f64.

use glam::Vec3;

use super::cavity::narrow;
use super::cavity::{Solid, Vec64, plane_normal};

/// A plane's cross-section of a solid.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Section {
    /// Its area, m².
    pub area: f64,
    /// Its centroid, m (solid's frame; in the plane).
    pub centroid: Vec3,
    /// The mean over it of the squared distance from its centroid, m².
    pub mean_square_radius: f64,
    /// Length of its boundary, m: where the plane meets the walls (held liquid's contact line).
    pub perimeter: f64,
}

impl Solid {
    /// The cross-section `normal · x = offset` (`normal` non-zero; the distances are measured
    /// in the plane). Where faces lie in the plane the section just below it is taken, as at a
    /// full cup's opening. `None` where the plane misses the solid.
    ///
    /// ```
    /// # use pourkit::glam::Vec3;
    /// let cup = pourkit::Cavity::cup(0.04, 0.1, 256)?;
    /// let s = cup.solid().section(Vec3::Y, 0.03).expect("it cuts the cup");
    /// // A disc of radius R: area π R², centre on the axis, mean r² = R²/2.
    /// assert!((s.area / (std::f64::consts::PI * 0.0016) - 1.0).abs() < 1e-3);
    /// assert!((s.centroid - Vec3::new(0.0, 0.03, 0.0)).length() < 1e-6);
    /// assert!((s.mean_square_radius / 0.0008 - 1.0).abs() < 1e-3);
    /// # Ok::<(), pourkit::PourError>(())
    /// ```
    #[must_use]
    pub fn section(&self, normal: Vec3, offset: f64) -> Option<Section> {
        let n = plane_normal(normal);
        let length = n.length();
        if !(length > 0.0 && offset.is_finite()) {
            return None;
        }
        let unit = n / length;
        let origin = self.centre + unit * (offset / length - unit.dot(self.centre));
        let side: Vec<f64> = self.points.iter().map(|p| n.dot(*p) - offset).collect();
        let (mut twice_area, mut moment, mut second) = (0.0_f64, Vec64::ZERO, 0.0_f64);
        let mut perimeter = 0.0_f64;
        for corners in &self.corners {
            // Entering below the plane and leaving it, in the triangle's order.
            let (mut enter, mut leave) = (None, None);
            for k in 0..3 {
                let (i, j) = (corners[k], corners[(k + 1) % 3]);
                let (below_i, below_j) = (side[i as usize] < 0.0, side[j as usize] < 0.0);
                if below_i != below_j {
                    let cut = self.cut(i, j, &side) - origin;
                    if below_j {
                        enter = Some(cut);
                    } else {
                        leave = Some(cut);
                    }
                }
            }
            let (Some(a), Some(b)) = (enter, leave) else {
                continue;
            };
            // The section's boundary runs from where the triangle enters to where it leaves.
            let twice = unit.dot(a.cross(b));
            twice_area += twice;
            perimeter += (b - a).length();
            moment = moment + (a + b) * (twice / 3.0);
            second += twice * (a.length_squared() + a.dot(b) + b.length_squared()) / 6.0;
        }
        if twice_area.is_nan() || twice_area <= 0.0 {
            return None;
        }
        let offset_of_centroid = moment / twice_area;
        let mean_square_radius =
            (second / twice_area - offset_of_centroid.length_squared()).max(0.0);
        Some(Section {
            area: 0.5 * twice_area,
            centroid: narrow(origin + offset_of_centroid),
            mean_square_radius,
            perimeter,
        })
    }

    /// Where the edge between points `i` and `j` (on opposite sides) meets the plane, from the
    /// lower index, so the two triangles on the edge agree to the bit.
    fn cut(&self, i: u32, j: u32, side: &[f64]) -> Vec64 {
        let (a, b) = (i.min(j) as usize, i.max(j) as usize);
        let (sa, sb) = (side[a], side[b]);
        let (pa, pb) = (self.points[a], self.points[b]);
        pa + (pb - pa) * (sa / (sa - sb))
    }
}

#[cfg(test)]
mod tests {
    use crate::container::Cavity;
    use glam::{Quat, Vec3};

    #[test]
    fn sections_of_a_box_and_a_tilted_cylinder() {
        // A box a × b: mean r² = (a² + b²)/12.
        let b = Cavity::cuboid(Vec3::new(0.1, 0.05, 0.2)).expect("box");
        let s = b.solid().section(Vec3::Y, 0.02).expect("cut");
        assert!((s.area - 0.02).abs() < 1e-9);
        assert!((s.centroid - Vec3::new(0.0, 0.02, 0.0)).length() < 1e-7);
        assert!((s.mean_square_radius - (0.01 + 0.04) / 12.0).abs() < 1e-9);
        assert!((s.perimeter - 0.6).abs() < 1e-7, "{}", s.perimeter); // f32 sides
        // At the opening itself: the section just below (a full box's top).
        let top = b.solid().section(Vec3::Y, 0.05).expect("top");
        assert!((top.area - 0.02).abs() < 1e-9);
        assert!(b.solid().section(Vec3::Y, 0.06).is_none());
        // A cylinder cut at θ through its axis: an ellipse of semi-axes R/cosθ and R.
        let r = 0.04_f64;
        let cup = Cavity::cup(r as f32, 0.2, 512).expect("cup");
        let theta = 0.5_f64;
        let up = Quat::from_rotation_z(theta as f32) * Vec3::Y;
        let at = Vec3::new(0.0, 0.1, 0.0);
        let s = cup.solid().section(up, f64::from(up.dot(at))).expect("cut");
        let (major, minor) = (r / theta.cos(), r);
        assert!((s.area / (std::f64::consts::PI * major * minor) - 1.0).abs() < 1e-4);
        assert!((s.centroid - at).length() < 1e-6, "{}", s.centroid);
        let want = (major * major + minor * minor) / 4.0;
        assert!((s.mean_square_radius / want - 1.0).abs() < 1e-4);
    }
}
