//! The One Euro filter on a pose: G. Casiez, N. Roussel, D. Vogel, "1€ Filter: A Simple
//! Speed-based Low-pass Filter for Noisy Input in Interactive Systems", CHI 2012.
//!
//! Each sample is low-passed with the smoothing factor `α = 1 / (1 + τ/Δt)`, `τ = 1/(2π f_c)`,
//! and the cutoff `f_c = min_cutoff + beta · speed` rises with the speed, itself a low-passed
//! (at `derivative_cutoff`) difference of consecutive samples. At rest the cutoff is low and
//! jitter is removed; when moving it is high and the lag is small.
//!
//! Choices beyond the paper:
//! - The speed is differenced from the previous *raw* sample, as in the authors' reference
//!   implementation (the paper's pseudocode differences from the previous filtered value, which
//!   overstates a steady speed by the lag over Δt). So in steady motion the speed is the true
//!   one and the lag is exactly `v / (2π (min_cutoff + beta · v))`.
//! - Position: vectors are filtered as wholes; the speed is the length of the velocity.
//! - Rotation: the speed is the angular speed (rad/s, from the rotation vector between raw
//!   samples), times [`ROTATION_LENGTH`] = 0.1 m, the distance from a hand's grip to a
//!   container's rim: one `beta` then bounds the rim's lag as it bounds the grip's. The
//!   smoothing is a slerp from the previous filtered rotation toward the sample by `α`.
//! - The derivative update is written `v += (Δx − Δt·v) / (Δt + τ_d)`, the paper's
//!   `α_d (Δx/Δt − v)` rearranged so a tiny Δt divides nothing.

use std::f64::consts::TAU;

use glam::Vec3;

use super::{Pose, rotation};
use crate::error::{self, PourError};

/// The lever arm (m) that turns an angular speed into the speed the cutoff sees: a hand's grip
/// to a container's rim.
const ROTATION_LENGTH: f32 = 0.1;

/// The One Euro filter's parameters (Casiez, Roussel, Vogel, CHI 2012, "1€ Filter: A Simple
/// Speed-based Low-pass Filter for Noisy Input in Interactive Systems"): a low-pass whose
/// cutoff rises with speed, so jitter is removed at rest and lag is small when moving.
///
/// The defaults suit a hand-held VR controller sampled at 60–120 Hz, in metres. At rest the
/// cutoff is about `min_cutoff` (a 90 Hz tracker's ±2 mm jitter drops to about a fifth). In
/// steady motion at speed `v` the filtered pose trails by `v / (2π (min_cutoff + beta·v))`:
/// 7.2 mm at 0.5 m/s, and never more than `1/(2π beta)` = 8 mm at any speed. A rotation at
/// ω rad/s is filtered as a speed of 0.1 m × ω, so a rim 0.1 m from the grip also trails by
/// at most 8 mm (0.08 rad); at 1 rad/s the rotation trails by 0.053 rad.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct OneEuroParams {
    /// The cutoff at rest, Hz: lower removes more jitter and lags more when starting to move.
    /// Default 1.0.
    pub min_cutoff: f32,
    /// How fast the cutoff rises with speed, Hz per (m/s) = 1/m (the paper's β): higher lags
    /// less when moving and lets more jitter through at speed. Default 20, for positions in
    /// metres (the paper's examples are in pixels, hence its much smaller values).
    pub beta: f32,
    /// The cutoff of the speed estimate, Hz. Default 1.0 (the paper's).
    pub derivative_cutoff: f32,
}

impl Default for OneEuroParams {
    fn default() -> Self {
        Self {
            min_cutoff: 1.0,
            beta: 20.0,
            derivative_cutoff: 1.0,
        }
    }
}

impl OneEuroParams {
    /// Checks every field.
    ///
    /// # Errors
    /// Non-finite numbers, `min_cutoff <= 0`, `derivative_cutoff <= 0`, `beta < 0`.
    pub fn validate(&self) -> Result<(), PourError> {
        error::positive("min_cutoff", f64::from(self.min_cutoff))?;
        error::non_negative("beta", f64::from(self.beta))?;
        error::positive("derivative_cutoff", f64::from(self.derivative_cutoff))?;
        Ok(())
    }
}

/// The filter's memory after one sample.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub(crate) struct OneEuroState {
    /// The sample's time, s.
    time: f64,
    /// The raw sample (rotation in the previous raw sample's hemisphere): the speed is
    /// differenced from it.
    raw: Pose,
    /// The filtered pose.
    filtered: Pose,
    /// Low-passed linear velocity, m/s.
    velocity: Vec3,
    /// Low-passed angular velocity, rad/s, world axes.
    angular_velocity: Vec3,
}

impl OneEuroState {
    /// The state after a first sample: the output is the sample, the speed zero (the paper's
    /// start).
    pub(crate) fn start(time: f64, raw: Pose) -> Self {
        Self {
            time,
            raw,
            filtered: raw,
            velocity: Vec3::ZERO,
            angular_velocity: Vec3::ZERO,
        }
    }

    /// The filtered pose.
    pub(crate) fn pose(&self) -> Pose {
        self.filtered
    }

    /// The state after the sample `raw` at `time`, which must be later than `self.time`.
    /// Should the arithmetic overflow (positions near f32::MAX), the filter restarts at the
    /// sample rather than hand out a non-finite pose.
    pub(crate) fn next(&self, params: &OneEuroParams, time: f64, raw: Pose) -> Self {
        let dt = time - self.time;
        let raw = Pose {
            rotation: rotation::same_hemisphere(raw.rotation, self.raw.rotation),
            ..raw
        };
        let tau_d = 1.0 / (TAU * f64::from(params.derivative_cutoff));
        let keep = (tau_d / (dt + tau_d)) as f32;
        let per_step = (1.0 / (dt + tau_d)) as f32;

        let moved = raw.position - self.raw.position;
        let velocity = self.velocity * keep + moved * per_step;
        let turned = rotation::rotation_vector(raw.rotation * self.raw.rotation.conjugate());
        let angular_velocity = self.angular_velocity * keep + turned * per_step;

        let position_alpha = alpha(params, velocity.length(), dt);
        let rotation_alpha = alpha(params, angular_velocity.length() * ROTATION_LENGTH, dt);
        let filtered = Pose {
            position: self.filtered.position
                + (raw.position - self.filtered.position) * position_alpha,
            rotation: rotation::slerp(self.filtered.rotation, raw.rotation, rotation_alpha),
        };
        if filtered.is_finite() && velocity.is_finite() && angular_velocity.is_finite() {
            Self {
                time,
                raw,
                filtered,
                velocity,
                angular_velocity,
            }
        } else {
            Self::start(time, raw)
        }
    }
}

/// The smoothing factor `α = Δt / (Δt + τ)`, `τ = 1/(2π f_c)`, for the cutoff at `speed` (m/s).
fn alpha(params: &OneEuroParams, speed: f32, dt: f64) -> f32 {
    let cutoff = f64::from(params.min_cutoff) + f64::from(params.beta) * f64::from(speed);
    let tau = 1.0 / (TAU * cutoff);
    (dt / (dt + tau)) as f32
}

#[cfg(test)]
mod tests {
    use glam::Quat;
    use rand::{Rng, SeedableRng};
    use rand_pcg::Pcg64Mcg;

    use super::*;
    use crate::pose::tests::angle_between;
    use crate::{PoseTrack, TrackParams};

    const RATE: f64 = 90.0;

    fn filtered() -> PoseTrack {
        let params = TrackParams {
            filter: Some(OneEuroParams::default()),
            ..Default::default()
        };
        PoseTrack::new(Pose::IDENTITY, params).expect("valid params")
    }

    fn standard_deviation(values: &[f32]) -> f64 {
        let n = values.len() as f64;
        let mean = values.iter().map(|&v| f64::from(v)).sum::<f64>() / n;
        let variance = values
            .iter()
            .map(|&v| (f64::from(v) - mean).powi(2))
            .sum::<f64>()
            / n;
        variance.sqrt()
    }

    /// The steady lag of a first-order low-pass behind a ramp at `speed`: `speed · τ`, with the
    /// One Euro cutoff at that speed (the paper's cutoff rule, the textbook ramp response).
    fn steady_lag(speed: f64) -> f64 {
        let params = OneEuroParams::default();
        let cutoff = f64::from(params.min_cutoff) + f64::from(params.beta) * speed;
        speed / (TAU * cutoff)
    }

    #[test]
    fn jitter_at_rest_is_removed() {
        let mut track = filtered();
        let mut rng = Pcg64Mcg::seed_from_u64(7);
        let rest = Vec3::new(0.1, 1.0, -0.2);
        let (mut raw, mut smooth) = (Vec::new(), Vec::new());
        for k in 0..(20.0 * RATE) as u32 {
            let t = f64::from(k) / RATE;
            let jitter = Vec3::from_array(std::array::from_fn(|_| rng.random_range(-2e-3..2e-3)));
            track
                .push(t, rest + jitter, Quat::IDENTITY)
                .expect("valid sample");
            if t >= 1.0 {
                raw.push(jitter.x);
                smooth.push(track.pose_at(t).position.x - rest.x);
            }
        }
        let (raw, smooth) = (standard_deviation(&raw), standard_deviation(&smooth));
        // Uniform ±2 mm: σ = 2 mm / √3.
        assert!((raw - 2e-3 / 3f64.sqrt()).abs() < 1e-4, "raw σ {raw}");
        // At about the 1 Hz rest cutoff, a 90 Hz white jitter keeps √(α/(2−α)) ≈ 0.2 of its σ.
        assert!(smooth < raw / 3.0, "filtered σ {smooth} vs raw {raw}");
    }

    #[test]
    fn ramp_lags_by_the_first_order_steady_lag() {
        let speed = 0.5;
        let mut track = filtered();
        let mut lag = 0.0;
        for k in 0..(3.0 * RATE) as u32 {
            let t = f64::from(k) / RATE;
            let x = (speed * t) as f32;
            track
                .push(t, Vec3::new(x, 1.0, 0.0), Quat::IDENTITY)
                .expect("valid sample");
            lag = f64::from(x - track.pose_at(t).position.x);
        }
        let expected = steady_lag(speed);
        assert!(lag < 0.01, "lag {lag} m");
        assert!(
            (lag - expected).abs() < 0.01 * expected,
            "lag {lag} m, expected {expected}"
        );
        // The defaults: 7.2 mm at 0.5 m/s.
        assert!((expected - 7.23e-3).abs() < 1e-5);
    }

    #[test]
    fn rotation_ramp_lags_like_a_rim_point() {
        // 1 rad/s is filtered as 0.1 m/s: a rim 0.1 m from the grip.
        let angular_speed = 1.0;
        let mut track = filtered();
        let mut lag = 0.0;
        for k in 0..(3.0 * RATE) as u32 {
            let t = f64::from(k) / RATE;
            let rotation = Quat::from_rotation_y((angular_speed * t) as f32);
            track.push(t, Vec3::ZERO, rotation).expect("valid sample");
            lag = f64::from(angle_between(track.pose_at(t).rotation, rotation));
        }
        let expected =
            steady_lag(angular_speed * f64::from(ROTATION_LENGTH)) / f64::from(ROTATION_LENGTH);
        assert!(
            (lag - expected).abs() < 0.01 * expected,
            "lag {lag} rad, expected {expected}"
        );
    }

    #[test]
    fn step_converges() {
        let mut track = filtered();
        let mut rng = Pcg64Mcg::seed_from_u64(11);
        let target = Vec3::new(0.1, 0.0, 0.0);
        let turned = Quat::from_rotation_z(0.5);
        let mut settled = Vec::new();
        for k in 0..(4.0 * RATE) as u32 {
            let t = f64::from(k) / RATE;
            let jitter = Vec3::from_array(std::array::from_fn(|_| rng.random_range(-2e-3..2e-3)));
            let (position, rotation) = if t < 1.0 {
                (Vec3::ZERO, Quat::IDENTITY)
            } else {
                (target, turned)
            };
            track
                .push(t, position + jitter, rotation)
                .expect("valid sample");
            let pose = track.pose_at(t);
            if t >= 3.0 {
                settled.push(pose.position.x);
                assert!(
                    (pose.position - target).length() < 2e-3,
                    "t = {t}: {}",
                    pose.position
                );
                assert!(angle_between(pose.rotation, turned) < 1e-3, "t = {t}");
            }
        }
        let mean = settled.iter().map(|&x| f64::from(x)).sum::<f64>() / settled.len() as f64;
        assert!((mean - 0.1).abs() < 5e-4, "settled at {mean}");
    }

    #[test]
    fn no_filter_reproduces_the_samples() {
        let mut track = PoseTrack::new(Pose::IDENTITY, TrackParams::default()).expect("valid");
        let mut rng = Pcg64Mcg::seed_from_u64(5);
        let mut given = Vec::new();
        for k in 0..200 {
            let t = f64::from(k) / RATE;
            let position = Vec3::from_array(std::array::from_fn(|_| rng.random_range(-1.0..1.0)));
            let axis = Vec3::from_array(std::array::from_fn(|_| rng.random_range(-1.0..1.0)));
            let rotation = Quat::from_axis_angle(axis.normalize(), rng.random_range(0.0..1.0));
            track.push(t, position, rotation).expect("valid sample");
            given.push((t, Pose::try_new(position, rotation).expect("valid")));
        }
        for pair in given.windows(2) {
            let [(t0, a), (t1, b)] = [pair[0], pair[1]];
            assert_eq!(track.pose_at(t0), a);
            assert_eq!(track.pose_at(t1), b);
            assert_eq!(track.pose_at(0.5 * (t0 + t1)), a.interpolate(&b, 0.5));
        }
    }
}
