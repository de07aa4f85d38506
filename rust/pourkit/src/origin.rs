//! Where a world is: its origin, an absolute f64 point, and the one conversion pair between
//! absolute positions (f64, m) and the local f32 positions every computation of the world uses.
//!
//! f32 resolves 1 mm at 10 km and 8 mm at 100 km: a lab placed that far from the coordinates'
//! zero would have its poses rounded to millimetres, and the velocities and accelerations
//! differenced from them would be noise (at 10 km the liquid's force was off by a third and
//! its slosh tilt doubled). So a world keeps every position relative to its origin, near the
//! lab, where f32 resolves micrometres, and converts only at its edges: absolute positions in
//! (f64: [`World::add_tap_at`](crate::World::add_tap_at),
//! [`World::add_container_at`](crate::World::add_container_at),
//! [`World::feed_container_track`](crate::World::feed_container_track) rows,
//! [`World::to_local`](crate::World::to_local)), local positions out, turned absolute by
//! [`World::to_absolute`](crate::World::to_absolute).

use glam::{DVec3, Vec3};

/// An automatic origin stays at zero for a first placement closer than this to zero, m: f32
/// resolves 2 µm there, and a lab near zero keeps the arithmetic it always had.
pub const NEAR_ZERO: f64 = 16.0;

/// A world's origin: absolute, m. Not yet fixed, it counts as zero until the first tap or
/// container is placed (see [`Origin::chosen_for`]).
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub(crate) struct Origin {
    at: DVec3,
    fixed: bool,
}

impl Origin {
    /// An origin fixed at `at` (`Some`), or one to be chosen by the first placement (`None`).
    pub fn new(at: Option<DVec3>) -> Self {
        Self {
            at: at.unwrap_or(DVec3::ZERO),
            fixed: at.is_some(),
        }
    }

    /// Where it is, absolute, m (zero while not fixed).
    pub fn at(self) -> DVec3 {
        self.at
    }

    /// The origin a first placement at the absolute `position` fixes, and this one once fixed:
    /// the position rounded to whole metres, or zero for a position within [`NEAR_ZERO`] of
    /// zero (or not finite, which the placement then refuses as it always did).
    pub fn chosen_for(self, position: DVec3) -> Self {
        if self.fixed {
            return self;
        }
        let at = if position.is_finite() && position.length() >= NEAR_ZERO {
            position.round()
        } else {
            DVec3::ZERO
        };
        Self { at, fixed: true }
    }

    /// An absolute position, m, relative to the origin: subtracted in f64, then rounded to f32.
    /// With the origin at zero it is the plain rounding to f32.
    pub fn to_local(self, absolute: DVec3) -> Vec3 {
        (absolute - self.at).as_vec3()
    }

    /// A local position, absolute: added in f64 (exact). With the origin at zero it is the
    /// position widened, bit for bit (a -0.0 stays -0.0).
    pub fn to_absolute(self, local: Vec3) -> DVec3 {
        let l = local.as_dvec3();
        DVec3::new(
            shift(self.at.x, l.x),
            shift(self.at.y, l.y),
            shift(self.at.z, l.z),
        )
    }

    /// A local height (y), absolute, as [`to_absolute`](Self::to_absolute) does.
    pub fn height_to_absolute(self, local: f64) -> f64 {
        shift(self.at.y, local)
    }

    /// An absolute height (y), local: the ground's.
    pub fn height_to_local(self, absolute: f64) -> f64 {
        absolute - self.at.y
    }
}

/// `local` moved by `origin`, keeping `local` as it is (its sign of zero too) when `origin` is 0.
fn shift(origin: f64, local: f64) -> f64 {
    if origin == 0.0 { local } else { origin + local }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_far_position_keeps_its_micrometres() {
        let far = DVec3::new(10_000.123_456, 2.0, -100_000.654_321);
        let origin = Origin::new(None).chosen_for(far);
        assert_eq!(origin.at(), DVec3::new(10_000.0, 2.0, -100_001.0));
        let local = origin.to_local(far);
        assert!((origin.to_absolute(local) - far).abs().max_element() < 1e-7);
        // Without the origin, f32 rounds these to millimetres.
        assert!((far.as_vec3().as_dvec3() - far).abs().max_element() > 1e-4);
    }

    #[test]
    fn near_zero_the_origin_stays_at_zero_and_changes_nothing() {
        let origin = Origin::new(None).chosen_for(DVec3::new(3.4, 0.35, -0.2));
        assert_eq!(origin.at(), DVec3::ZERO);
        let p = Vec3::new(-0.0, 0.35, -0.2);
        let back = origin.to_absolute(p);
        assert_eq!(
            back.to_array().map(f64::to_bits),
            p.as_dvec3().to_array().map(f64::to_bits)
        );
        assert_eq!(origin.to_local(p.as_dvec3()), p);
        // Fixed once: later placements keep it.
        assert_eq!(origin.chosen_for(DVec3::splat(1e5)).at(), DVec3::ZERO);
        let fixed = Origin::new(Some(DVec3::X)).chosen_for(DVec3::splat(1e5));
        assert_eq!(fixed.at(), DVec3::X);
        assert_eq!(Origin::new(None).chosen_for(DVec3::NAN).at(), DVec3::ZERO);
    }
}
