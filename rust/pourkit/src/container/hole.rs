//! A hole in a container's wall: a small round opening that drains by the orifice law.
//!
//! The cavity stays a closed mesh; a hole is a disc on its wall (centre, outward normal,
//! radius, in the container's frame) through which held liquid above it leaves as its own
//! stream, at the rate of [`outflow`](super::outflow)'s orifice law with the head of the free
//! surface over the disc's centre (Torricelli's `√h` draining, with Weisbach's contraction).
//! A disc partly above the surface passes only its submerged segment.

use glam::Vec3;

use crate::error::{self, PourError};

/// The most holes a container may have.
pub const MAX_HOLES: usize = 4;

/// A round hole in a container's wall, in the container's frame.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Hole {
    /// Centre of the hole on the wall, m.
    pub centre: Vec3,
    /// Outward normal of the wall there (normalised when the container is made).
    pub normal: Vec3,
    /// Radius, m.
    pub radius: f32,
}

impl Hole {
    /// Area of the hole, m².
    #[must_use]
    pub fn area(&self) -> f64 {
        std::f64::consts::PI * f64::from(self.radius) * f64::from(self.radius)
    }

    /// The hole checked, its normal of unit length.
    pub(crate) fn validated(self) -> Result<Self, PourError> {
        error::finite_vec("centre", &self.centre.to_array())?;
        crate::limits::SIZE.check32(self.radius)?;
        let normal = crate::params::unit_direction("normal", self.normal)?;
        Ok(Self { normal, ..self })
    }

    /// Of the disc under a surface whose head over its centre is `head` (m, world vertical):
    /// the submerged area (m²) and its mean head (m). The disc is taken as standing upright,
    /// as a hole in a side wall does.
    pub(crate) fn submerged(&self, head: f64) -> (f64, f64) {
        let r = f64::from(self.radius);
        if head >= r {
            return (self.area(), head);
        }
        if head <= -r || head.is_nan() {
            return (0.0, 0.0); // Dry (or a NaN head, which only a hand-made saved world gives).
        }
        // The circular segment of depth d = head + r below the surface.
        let d = head + r;
        let c = r - d;
        let area =
            r * r * (c / r).clamp(-1.0, 1.0).acos() - c * (2.0 * r * d - d * d).max(0.0).sqrt();
        // A segment's centroid lies chord³ / (12 area) from the disc's centre, on its side.
        let chord = 2.0 * (2.0 * r * d - d * d).max(0.0).sqrt();
        let below = if area > 0.0 {
            chord * chord * chord / (12.0 * area)
        } else {
            0.0
        };
        (area, (below + head).clamp(0.0, d))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_disc_under_the_surface_is_whole_and_above_it_is_dry() {
        let hole = Hole {
            centre: Vec3::ZERO,
            normal: Vec3::X,
            radius: 0.002,
        };
        assert_eq!(hole.submerged(0.01), (hole.area(), 0.01));
        assert_eq!(hole.submerged(-0.01), (0.0, 0.0));
        // Half under: half the area, its centroid 4r/3π below the centre.
        let (area, head) = hole.submerged(0.0);
        assert!((area / hole.area() - 0.5).abs() < 1e-9, "{area}");
        let want = 4.0 * 0.002 / (3.0 * std::f64::consts::PI);
        assert!((head - want).abs() < 1e-9, "{head} vs {want}");
    }
}
