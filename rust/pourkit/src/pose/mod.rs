//! Where a container is, over time: rigid [`Pose`]s and the [`PoseTrack`] that turns a
//! tracker's or a script's timestamped samples into a pose at each of the world's step times.
//!
//! Samples arrive at their own rate (a VR controller at 90 Hz, a script at whatever it likes),
//! late, early, noisy or bad; the world steps at its own times. A track validates each sample
//! before it changes anything, optionally smooths it with the One Euro filter
//! ([`OneEuroParams`]), and answers [`PoseTrack::pose_at`] by interpolating between samples,
//! extrapolating a short while past the last one, then holding.
//!
//! ```
//! use pourkit::glam::{Quat, Vec3};
//! use pourkit::{Pose, PoseTrack, TrackParams};
//! let mut track = PoseTrack::new(Pose::IDENTITY, TrackParams::default())?;
//! track.push(0.0, Vec3::ZERO, Quat::IDENTITY)?;
//! track.push(0.1, Vec3::new(0.1, 0.0, 0.0), Quat::from_rotation_z(0.2))?;
//! let halfway = track.pose_at(0.05);
//! assert!((halfway.position.x - 0.05).abs() < 1e-6);
//! # Ok::<(), pourkit::PourError>(())
//! ```

mod one_euro;
mod rotation;
mod track;

pub use one_euro::OneEuroParams;
pub use track::{PoseTrack, TrackParams};

use glam::{Quat, Vec3, Vec4};

use crate::error::{self, PourError};

/// A rigid pose, `world_from_container`: it maps points in the container's frame to the world.
///
/// The fields are public for reading; build poses with [`Pose::try_new`] so the rotation is
/// checked and unit length (the methods assume a unit quaternion).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Pose {
    /// Where the container's origin is in the world, m.
    pub position: Vec3,
    /// How the container is turned: a unit quaternion (x, y, z, w).
    pub rotation: Quat,
}

impl Default for Pose {
    fn default() -> Self {
        Self::IDENTITY
    }
}

impl Pose {
    /// At the world origin, unrotated: container frame = world frame.
    pub const IDENTITY: Pose = Pose {
        position: Vec3::ZERO,
        rotation: Quat::IDENTITY,
    };

    /// A checked pose. A non-unit quaternion is normalised, after scaling by its largest
    /// |component| so that tiny (1e-20) and huge (1e30) but finite ones work too.
    ///
    /// ```
    /// use pourkit::glam::{Quat, Vec3};
    /// use pourkit::Pose;
    /// let pose = Pose::try_new(Vec3::Y, Quat::from_xyzw(0.0, 0.0, 0.0, 2.0))?;
    /// assert_eq!(pose.rotation, Quat::IDENTITY);
    /// # Ok::<(), pourkit::PourError>(())
    /// ```
    ///
    /// # Errors
    /// [`PourError::NotFinite`] for a NaN or infinite component (`"position"`, `"rotation"`);
    /// [`PourError::ZeroQuaternion`] for an all-zero rotation.
    pub fn try_new(position: Vec3, rotation: Quat) -> Result<Pose, PourError> {
        error::finite_vec("position", &position.to_array())?;
        let rotation = unit_quaternion("rotation", rotation)?;
        Ok(Pose { position, rotation })
    }

    /// Refuses a pose read from a saved world that [`try_new`](Self::try_new) would not have
    /// made: a position not finite, a rotation not of unit length (to 1e-4).
    pub(crate) fn check_loaded(&self) -> Result<(), PourError> {
        let made = Pose::try_new(self.position, self.rotation)?;
        if (made.rotation.dot(self.rotation) - 1.0).abs() > 1e-4 {
            return Err(PourError::BadSave {
                reason: format!("rotation {} is not a unit quaternion", self.rotation),
            });
        }
        Ok(())
    }

    /// A point given in the container's frame, in world coordinates.
    #[must_use]
    pub fn point_in_world(&self, local: Vec3) -> Vec3 {
        self.rotation * local + self.position
    }

    /// A world point, in the container's frame.
    #[must_use]
    pub fn point_in_local(&self, world: Vec3) -> Vec3 {
        self.rotation.conjugate() * (world - self.position)
    }

    /// A direction or displacement given in the container's frame, in world axes (no
    /// translation).
    #[must_use]
    pub fn vector_in_world(&self, local: Vec3) -> Vec3 {
        self.rotation * local
    }

    /// A world direction or displacement, in the container's axes (no translation).
    #[must_use]
    pub fn vector_in_local(&self, world: Vec3) -> Vec3 {
        self.rotation.conjugate() * world
    }

    /// The pose a fraction `t` of the way from `self` (0) to `other` (1): position by lerp,
    /// rotation by slerp along the shortest path (`other.rotation` and its negation give the
    /// same result). `t` outside `[0, 1]` extrapolates along the same path.
    #[must_use]
    pub fn interpolate(&self, other: &Pose, t: f32) -> Pose {
        Pose {
            position: self.position.lerp(other.position, t),
            rotation: rotation::slerp(self.rotation, other.rotation, t),
        }
    }

    /// The linear velocity (m/s) and angular velocity (rad/s, world axes) that carry `self` to
    /// `next` in `dt` seconds. The rotation takes the shortest path, so the result is exact for
    /// a constant angular velocity that turns less than π per `dt`.
    ///
    /// A `dt` that is not finite and positive gives zero velocities: no time, no motion to
    /// measure.
    #[must_use]
    pub fn velocity_to(&self, next: &Pose, dt: f64) -> (Vec3, Vec3) {
        if !(dt.is_finite() && dt > 0.0) {
            return (Vec3::ZERO, Vec3::ZERO);
        }
        let rate = (1.0 / dt) as f32;
        // next = delta · self, so delta is the turn in world axes.
        let delta = next.rotation * self.rotation.conjugate();
        (
            (next.position - self.position) * rate,
            rotation::rotation_vector(delta) * rate,
        )
    }

    /// Whether every component is finite (a guard against overflow in derived poses).
    pub(crate) fn is_finite(&self) -> bool {
        self.position.is_finite() && self.rotation.is_finite()
    }
}

/// `rotation` scaled to unit length, by its largest |component| first.
///
/// # Errors
/// A non-finite component, or all four zero.
pub(crate) fn unit_quaternion(argument: &'static str, rotation: Quat) -> Result<Quat, PourError> {
    let array = rotation.to_array();
    error::finite_vec(argument, &array)?;
    let v = Vec4::from_array(array);
    let largest = v.abs().max_element();
    if largest > 0.0 {
        // One component is now ±1, so the length is in [1, 2]: no under- or overflow.
        Ok(Quat::from_vec4((v / largest).normalize()))
    } else {
        Err(PourError::ZeroQuaternion {
            argument,
            value: array,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The angle (rad) of the rotation between two unit quaternions, either sign.
    pub(crate) fn angle_between(a: Quat, b: Quat) -> f32 {
        rotation::rotation_vector(a.conjugate() * b).length()
    }

    fn sample_pose() -> Pose {
        Pose {
            position: Vec3::new(0.3, 1.2, -0.4),
            rotation: Quat::from_axis_angle(Vec3::new(1.0, 2.0, 3.0).normalize(), 0.8),
        }
    }

    #[test]
    fn point_and_vector_round_trips() {
        let pose = sample_pose();
        let p = Vec3::new(0.1, -0.2, 0.05);
        assert!((pose.point_in_local(pose.point_in_world(p)) - p).length() < 1e-6);
        assert!((pose.vector_in_local(pose.vector_in_world(p)) - p).length() < 1e-6);
        // A quarter turn about Y takes +X to -Z (right hand, Y up), then the translation.
        let turn = Pose {
            position: Vec3::new(1.0, 2.0, 3.0),
            rotation: Quat::from_rotation_y(std::f32::consts::FRAC_PI_2),
        };
        assert!((turn.point_in_world(Vec3::X) - Vec3::new(1.0, 2.0, 2.0)).length() < 1e-6);
        assert!((turn.vector_in_world(Vec3::X) - Vec3::NEG_Z).length() < 1e-6);
    }

    #[test]
    fn try_new_normalises_scaled_quaternions() {
        let unit = sample_pose().rotation;
        for scale in [2.0_f32, 1e-20, 1e30, -3.0] {
            let pose = Pose::try_new(Vec3::ZERO, unit * scale).expect("finite, non-zero");
            assert!(angle_between(pose.rotation, unit) < 1e-6, "{scale}");
            assert!((pose.rotation.length() - 1.0).abs() < 1e-6, "{scale}");
        }
    }

    #[test]
    fn try_new_refuses_bad_components() {
        let err =
            Pose::try_new(Vec3::new(0.0, f32::NAN, 0.0), Quat::IDENTITY).expect_err("refused");
        assert!(
            matches!(err, PourError::NotFinite { argument: "position", value } if value.is_nan())
        );
        let err = Pose::try_new(Vec3::ZERO, Quat::from_xyzw(0.0, f32::INFINITY, 0.0, 1.0))
            .expect_err("refused");
        assert_eq!(
            err,
            PourError::NotFinite {
                argument: "rotation",
                value: f64::INFINITY
            }
        );
        let err =
            Pose::try_new(Vec3::ZERO, Quat::from_xyzw(0.0, 0.0, 0.0, 0.0)).expect_err("refused");
        assert_eq!(
            err,
            PourError::ZeroQuaternion {
                argument: "rotation",
                value: [0.0; 4]
            }
        );
    }

    #[test]
    fn velocity_to_matches_closed_form() {
        let start = sample_pose();
        let linear = Vec3::new(0.5, -0.25, 1.0);
        let axis = Vec3::new(-1.0, 0.5, 2.0).normalize();
        let dt = 0.04;
        // Up to 3 rad per dt: still below π, so the shortest path is the true one.
        for speed in [0.0_f32, 1e-3, 2.0, 25.0, 75.0] {
            let next = Pose {
                position: start.position + linear * dt as f32,
                rotation: Quat::from_axis_angle(axis, speed * dt as f32) * start.rotation,
            };
            let (v, w) = start.velocity_to(&next, dt);
            assert!((v - linear).length() < 1e-4, "{v}");
            assert!(
                (w - axis * speed).length() < 1e-3 * speed.max(1.0),
                "{speed}: {w}"
            );
            // The other sign of the same rotation measures the same turn.
            let flipped = Pose {
                rotation: -next.rotation,
                ..next
            };
            let (_, w_flipped) = start.velocity_to(&flipped, dt);
            assert!((w_flipped - w).length() < 1e-4);
        }
        assert_eq!(start.velocity_to(&start, 0.0), (Vec3::ZERO, Vec3::ZERO));
        assert_eq!(
            start.velocity_to(&start, f64::NAN),
            (Vec3::ZERO, Vec3::ZERO)
        );
    }

    #[test]
    fn interpolate_takes_the_short_way_for_either_sign() {
        let a = Pose::IDENTITY;
        let b = Pose {
            position: Vec3::X,
            rotation: Quat::from_rotation_y(0.4),
        };
        let minus_b = Pose {
            rotation: -b.rotation,
            ..b
        };
        let expected = Quat::from_rotation_y(0.1);
        for other in [b, minus_b] {
            let mid = a.interpolate(&other, 0.25);
            assert!(angle_between(mid.rotation, expected) < 1e-6);
            assert!((mid.position - Vec3::new(0.25, 0.0, 0.0)).length() < 1e-7);
        }
    }
}
