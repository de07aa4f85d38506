//! The one module that calls parry3d: the path of each falling particle in a step, from its
//! old to its new position, against what it can hit. Testing the path rather than the end
//! point is what keeps fast liquid from tunnelling at large time steps.

use glam::Vec3;
use parry3d::query::{Ray, RayCast};
use parry3d::shape::HalfSpace;

/// The ground: everything at or below `height` is spilled liquid.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Ground {
    height: f32,
    shape: HalfSpace,
}

impl Ground {
    pub fn new(height: f32) -> Self {
        Self {
            height,
            shape: HalfSpace::new(Vec3::Y),
        }
    }

    /// Where on the path `from -> to` the particle first touches the ground, as a fraction of
    /// the path in `[0, 1]`; `Some(0.0)` when it starts under it.
    #[inline]
    pub fn hit_fraction(&self, from: Vec3, to: Vec3) -> Option<f32> {
        if from.y > self.height && to.y > self.height {
            return None; // The common case, without building a ray.
        }
        let lift = Vec3::new(0.0, self.height, 0.0);
        let ray = Ray::new(from - lift, to - from);
        self.shape.cast_local_ray(&ray, 1.0, true)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_path_through_the_ground_hits_it_where_it_crosses() {
        let g = Ground::new(0.5);
        let t = g.hit_fraction(Vec3::new(0.0, 1.0, 0.0), Vec3::new(1.0, 0.0, 0.0));
        assert_eq!(t, Some(0.5));
        assert_eq!(
            g.hit_fraction(Vec3::new(0.0, 0.2, 0.0), Vec3::new(0.0, 0.1, 0.0)),
            Some(0.0)
        );
        assert_eq!(
            g.hit_fraction(Vec3::new(0.0, 0.7, 0.0), Vec3::new(0.0, 0.6, 0.0)),
            None
        );
    }
}
