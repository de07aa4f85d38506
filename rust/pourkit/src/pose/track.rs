//! A container's pose track: timestamped samples in, a pose at any time out.
//!
//! Samples are kept in time order (strictly increasing: an equal time replaces), each already
//! filtered if a filter is set, with its rotation in the previous sample's hemisphere so that
//! interpolation never turns the long way round. Queries interpolate (lerp + slerp), extrapolate
//! briefly with the last two samples' velocity (a late tracker), then hold.

use std::collections::VecDeque;

use glam::{Quat, Vec3};

use super::one_euro::{OneEuroParams, OneEuroState};
use super::{Pose, rotation, unit_quaternion};
use crate::error::{self, PourError};

/// How a track turns samples into poses at the world's step times.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct TrackParams {
    /// `None`: samples are used as given (scripted poses). `Some`: the One Euro filter smooths
    /// position and rotation as samples arrive (a person's tracker). Default `None`.
    pub filter: Option<OneEuroParams>,
    /// How far past the last sample, s, the track extrapolates with the last velocity before
    /// holding the pose: long enough to bridge a late sample or two, short enough that a
    /// tracker that stopped does not fly the container away. Default 0.05.
    pub max_extrapolation: f64,
}

impl Default for TrackParams {
    fn default() -> Self {
        Self {
            filter: None,
            max_extrapolation: 0.05,
        }
    }
}

impl TrackParams {
    /// Checks every field.
    ///
    /// # Errors
    /// A bad filter (see [`OneEuroParams::validate`]); a non-finite or negative
    /// `max_extrapolation`.
    pub fn validate(&self) -> Result<(), PourError> {
        if let Some(filter) = &self.filter {
            filter.validate()?;
        }
        crate::limits::MAX_EXTRAPOLATION.check(self.max_extrapolation)?;
        Ok(())
    }
}

/// One stored (filtered) sample.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
struct Sample {
    /// When it was taken, s.
    time: f64,
    pose: Pose,
}

/// Timestamped pose samples of one container, filtered as they arrive, interpolated at any
/// time.
///
/// ```
/// use pourkit::glam::{Quat, Vec3};
/// use pourkit::{OneEuroParams, Pose, PoseTrack, TrackParams};
/// let params = TrackParams { filter: Some(OneEuroParams::default()), ..Default::default() };
/// let mut track = PoseTrack::new(Pose::IDENTITY, params)?;
/// track.push_rows(&[
///     [0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0],
///     [1.0 / 90.0, 0.001, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0],
/// ])?;
/// let pose = track.pose_at(0.5);
/// assert!(pose.position.x < 0.001); // smoothed toward the first sample, then held
/// # Ok::<(), pourkit::PourError>(())
/// ```
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PoseTrack {
    params: TrackParams,
    /// Held while there are no samples.
    initial: Pose,
    /// Time-ordered, times strictly increasing.
    samples: VecDeque<Sample>,
    /// The filter after the last sample; `None` with no filter or no samples yet.
    filter_after_last: Option<OneEuroState>,
    /// The filter before the last sample, so a sample at the last one's time can replace it.
    filter_before_last: Option<OneEuroState>,
}

impl PoseTrack {
    /// A track holding `initial` at all times until samples arrive. The first sample replaces
    /// it outright (the filter starts there, not from `initial`).
    ///
    /// # Errors
    /// Bad `params` (see [`TrackParams::validate`]); a bad `initial` (as [`Pose::try_new`]; a
    /// non-unit rotation is normalised).
    pub fn new(initial: Pose, params: TrackParams) -> Result<PoseTrack, PourError> {
        params.validate()?;
        let initial = Pose::try_new(initial.position, initial.rotation)?;
        Ok(PoseTrack {
            params,
            initial,
            samples: VecDeque::new(),
            filter_after_last: None,
            filter_before_last: None,
        })
    }

    /// Checks a track read from a saved world as [`new`](Self::new) and [`push`](Self::push)
    /// check theirs: its parameters, unit rotations, sample times in range and increasing.
    pub(crate) fn check_loaded(&self) -> Result<(), PourError> {
        self.params.validate()?;
        let mut last = f64::NEG_INFINITY;
        for pose in std::iter::once(&self.initial).chain(self.samples.iter().map(|s| &s.pose)) {
            pose.check_loaded()?;
        }
        for sample in &self.samples {
            crate::limits::POSE_TIME.check(sample.time)?;
            if sample.time <= last {
                return Err(PourError::TimeBackwards {
                    time: sample.time,
                    last,
                });
            }
            last = sample.time;
        }
        Ok(())
    }

    /// The parameters it was made with.
    #[must_use]
    pub fn params(&self) -> &TrackParams {
        &self.params
    }

    /// Feeds one sample, filtered (if the track has a filter) at its time with the time since
    /// the previous sample. A sample at the last sample's time replaces it (the filter is
    /// re-run from before it).
    ///
    /// # Errors
    /// [`PourError::NotFinite`] (`"time"`, `"position"`, `"rotation"`),
    /// [`PourError::TimeBackwards`] for a time before the last sample's,
    /// [`PourError::ZeroQuaternion`]. Everything is checked first: an error leaves the track
    /// exactly as it was.
    pub fn push(&mut self, time: f64, position: Vec3, rotation: Quat) -> Result<(), PourError> {
        crate::limits::POSE_TIME.check(time)?;
        self.check_after_last(time)?;
        let pose = Pose::try_new(position, rotation)?;
        self.apply(time, pose);
        Ok(())
    }

    /// Feeds many rows `(t, x, y, z, qx, qy, qz, qw)` in order, as [`push`](Self::push) would.
    /// The quaternion is scaled and normalised in f64, so rows too small or large for f32
    /// still work.
    ///
    /// # Errors
    /// [`PourError::InTrack`] with the 0-based row and why (as [`push`](Self::push), times
    /// non-decreasing across rows and from the last sample). All rows are checked before any
    /// is applied: an error leaves the track exactly as it was.
    pub fn push_rows(&mut self, rows: &[[f64; 8]]) -> Result<(), PourError> {
        let mut checked = Vec::with_capacity(rows.len());
        let mut last = self.samples.back().map(|s| s.time);
        for (row, values) in rows.iter().enumerate() {
            let sample = sample_from_row(values, last).map_err(|error| PourError::InTrack {
                row,
                error: Box::new(error),
            })?;
            last = Some(sample.time);
            checked.push(sample);
        }
        for sample in checked {
            self.apply(sample.time, sample.pose);
        }
        Ok(())
    }

    /// Replaces everything with a constant pose: a teleport or a scripted set. Samples and the
    /// filter's memory are dropped, so the next sample may have any time and is not smoothed
    /// toward the old place.
    ///
    /// # Errors
    /// A bad `pose` (as [`Pose::try_new`]; a non-unit rotation is normalised); the track is
    /// then unchanged.
    pub fn set(&mut self, pose: Pose) -> Result<(), PourError> {
        self.initial = Pose::try_new(pose.position, pose.rotation)?;
        self.samples.clear();
        self.filter_after_last = None;
        self.filter_before_last = None;
        Ok(())
    }

    /// The pose at `time`: before the first sample, the first; between samples, interpolated
    /// (lerp + slerp) between the two around it; past the last, extrapolated with the last two
    /// samples' velocity for up to `max_extrapolation` s, then held. With no samples, the
    /// initial (or last [`set`](Self::set)) pose.
    ///
    /// Never NaN: a NaN `time` gives the first sample, and should the arithmetic overflow
    /// (absurd times or positions) the nearest sample is returned.
    #[must_use]
    pub fn pose_at(&self, time: f64) -> Pose {
        let (Some(first), Some(last)) = (self.samples.front(), self.samples.back()) else {
            return self.initial;
        };
        // How many samples are at or before `time` (0 for NaN).
        let after = self.samples.partition_point(|s| s.time <= time);
        let (pose, nearest) = if after == 0 {
            return first.pose;
        } else if after == self.samples.len() {
            (self.extrapolate(time), last.pose)
        } else {
            let a = &self.samples[after - 1];
            let b = &self.samples[after];
            if a.time == time {
                return a.pose;
            }
            let t = ((time - a.time) / (b.time - a.time)) as f32;
            let nearest = if t < 0.5 { a.pose } else { b.pose };
            (a.pose.interpolate(&b.pose, t), nearest)
        };
        if pose.is_finite() { pose } else { nearest }
    }

    /// Drops samples no longer needed for queries at times >= `time`: it keeps the last sample
    /// at or before `time` (and the one before that while it is among the last two, which
    /// extrapolation needs). Call it each step with the world's time so memory stays bounded
    /// over an hour of 90 Hz tracking. Later queries before `time` get the first kept sample.
    pub fn forget_before(&mut self, time: f64) {
        let at_or_before = self.samples.partition_point(|s| s.time <= time);
        let Some(keep) = at_or_before.checked_sub(1) else {
            return;
        };
        let first_kept = keep.min(self.samples.len().saturating_sub(2));
        self.samples.drain(..first_kept);
    }

    /// Number of samples held.
    #[must_use]
    pub fn len(&self) -> usize {
        self.samples.len()
    }

    /// Whether no samples are held (the track holds its initial or set pose).
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.samples.is_empty()
    }

    /// Refuses a time before the last sample's.
    fn check_after_last(&self, time: f64) -> Result<(), PourError> {
        match self.samples.back() {
            Some(last) if time < last.time => Err(PourError::TimeBackwards {
                time,
                last: last.time,
            }),
            _ => Ok(()),
        }
    }

    /// Stores a checked sample (time not before the last), filtering it first.
    fn apply(&mut self, time: f64, raw: Pose) {
        let replaces = self.samples.back().is_some_and(|s| s.time == time);
        if replaces {
            self.samples.pop_back();
        }
        let mut pose = raw;
        if let Some(params) = &self.params.filter {
            let before = if replaces {
                self.filter_before_last
            } else {
                self.filter_after_last
            };
            let after = match &before {
                Some(state) => state.next(params, time, raw),
                None => OneEuroState::start(time, raw),
            };
            pose = after.pose();
            self.filter_before_last = before;
            self.filter_after_last = Some(after);
        }
        if let Some(previous) = self.samples.back() {
            pose.rotation = rotation::same_hemisphere(pose.rotation, previous.pose.rotation);
        }
        self.samples.push_back(Sample { time, pose });
    }

    /// Past the last sample: the last two samples' motion continued for up to
    /// `max_extrapolation`, as a fraction of their spacing (no velocity is formed, so a tiny
    /// spacing divides nothing). One sample is held.
    fn extrapolate(&self, time: f64) -> Pose {
        let n = self.samples.len();
        let last = &self.samples[n - 1];
        let ahead = (time - last.time).min(self.params.max_extrapolation);
        if n < 2 || ahead <= 0.0 {
            return last.pose;
        }
        let previous = &self.samples[n - 2];
        let steps = (ahead / (last.time - previous.time)) as f32;
        let turn =
            rotation::rotation_vector(last.pose.rotation * previous.pose.rotation.conjugate());
        Pose {
            position: last.pose.position + (last.pose.position - previous.pose.position) * steps,
            rotation: (Quat::from_scaled_axis(turn * steps) * last.pose.rotation).normalize(),
        }
    }
}

/// A row `(t, x, y, z, qx, qy, qz, qw)` checked as a sample after `last` (s).
fn sample_from_row(values: &[f64; 8], last: Option<f64>) -> Result<Sample, PourError> {
    let time = crate::limits::POSE_TIME.check(values[0])?;
    if let Some(last) = last.filter(|&last| time < last) {
        return Err(PourError::TimeBackwards { time, last });
    }
    let [x, y, z] = [values[1], values[2], values[3]];
    for value in [x, y, z] {
        error::finite("position", value)?;
    }
    let q = [values[4], values[5], values[6], values[7]];
    for value in q {
        error::finite("rotation", value)?;
    }
    // Scale by the largest |component| in f64 so that the cast to f32 neither under- nor
    // overflows; an all-zero row stays zero and is refused below.
    let largest = q.iter().fold(0.0_f64, |m, c| m.max(c.abs()));
    let scale = if largest > 0.0 { 1.0 / largest } else { 1.0 };
    let rotation = Quat::from_xyzw(
        (q[0] * scale) as f32,
        (q[1] * scale) as f32,
        (q[2] * scale) as f32,
        (q[3] * scale) as f32,
    );
    // f64 positions beyond f32's range become infinite here and are refused.
    let position = Vec3::new(x as f32, y as f32, z as f32);
    error::finite_vec("position", &position.to_array())?;
    let rotation = unit_quaternion("rotation", rotation)?;
    Ok(Sample {
        time,
        pose: Pose { position, rotation },
    })
}

#[cfg(test)]
mod tests {
    use rand::{Rng, SeedableRng};
    use rand_pcg::Pcg64Mcg;

    use super::*;
    use crate::pose::tests::angle_between;

    /// The closed-form reference: constant linear velocity and constant angular velocity about
    /// a fixed axis, computed in f64 time.
    struct Motion {
        start: Vec3,
        velocity: Vec3,
        initial_rotation: Quat,
        axis: Vec3,
        angular_speed: f64,
    }

    impl Motion {
        fn new() -> Self {
            Self {
                start: Vec3::new(0.2, 1.1, -0.3),
                velocity: Vec3::new(0.5, -0.2, 0.3),
                initial_rotation: Quat::from_axis_angle(Vec3::new(0.3, 1.0, -0.2).normalize(), 0.7),
                axis: Vec3::new(1.0, 0.4, -0.6).normalize(),
                angular_speed: 2.0,
            }
        }

        fn at(&self, t: f64) -> Pose {
            Pose {
                position: Vec3::from_array(std::array::from_fn(|i| {
                    (f64::from(self.start[i]) + f64::from(self.velocity[i]) * t) as f32
                })),
                rotation: Quat::from_axis_angle(self.axis, (self.angular_speed * t) as f32)
                    * self.initial_rotation,
            }
        }
    }

    fn assert_close(got: Pose, expected: Pose, what: &str) {
        let distance = (got.position - expected.position).length();
        let angle = angle_between(got.rotation, expected.rotation);
        assert!(distance < 1e-5, "{what}: position off by {distance} m");
        assert!(angle < 1e-4, "{what}: rotation off by {angle} rad");
    }

    fn scripted(motion: &Motion, rate: f64, until: f64, negate_odd: bool) -> PoseTrack {
        let mut track =
            PoseTrack::new(Pose::IDENTITY, TrackParams::default()).expect("default params");
        let count = (until * rate).round() as usize;
        for k in 0..=count {
            let t = k as f64 / rate;
            let pose = motion.at(t);
            let rotation = if negate_odd && k % 2 == 1 {
                -pose.rotation
            } else {
                pose.rotation
            };
            track
                .push(t, pose.position, rotation)
                .expect("valid sample");
        }
        track
    }

    #[test]
    fn interpolation_matches_constant_velocity_motion() {
        let motion = Motion::new();
        let track = scripted(&motion, 30.0, 2.0, false);
        assert_eq!(track.len(), 61);
        let mut rng = Pcg64Mcg::seed_from_u64(1);
        for _ in 0..2000 {
            let t = rng.random_range(0.0..2.0);
            assert_close(track.pose_at(t), motion.at(t), &format!("t = {t}"));
        }
        // At a sample's time, the sample itself.
        assert_eq!(
            track.pose_at(0.5),
            Pose::try_new(motion.at(0.5).position, motion.at(0.5).rotation).expect("valid")
        );
        // Before the first sample, the first.
        assert_eq!(track.pose_at(-3.0), track.pose_at(0.0));
        assert_eq!(track.pose_at(f64::NEG_INFINITY), track.pose_at(0.0));
    }

    #[test]
    fn extrapolates_then_holds() {
        let motion = Motion::new();
        let track = scripted(&motion, 30.0, 2.0, false);
        for ahead in [0.001, 0.01, 0.03, 0.05] {
            let t = 2.0 + ahead;
            assert_close(
                track.pose_at(t),
                motion.at(t),
                &format!("{ahead} s past the last"),
            );
        }
        let end = track.pose_at(2.05);
        for t in [2.051, 2.2, 100.0, 1e300, f64::INFINITY] {
            assert_eq!(track.pose_at(t), end, "held at {t}");
        }

        // No extrapolation: the last sample is held at once.
        let params = TrackParams {
            max_extrapolation: 0.0,
            ..Default::default()
        };
        let mut held = PoseTrack::new(Pose::IDENTITY, params).expect("valid params");
        for t in [0.0, 0.1] {
            let pose = motion.at(t);
            held.push(t, pose.position, pose.rotation)
                .expect("valid sample");
        }
        assert_eq!(held.pose_at(0.3), held.pose_at(0.1));

        // One sample: held everywhere. No samples: the initial pose.
        let initial = Pose::try_new(Vec3::Y, Quat::from_rotation_x(0.3)).expect("valid");
        let mut single = PoseTrack::new(initial, TrackParams::default()).expect("valid params");
        assert!(single.is_empty());
        assert_eq!(single.pose_at(5.0), initial);
        single
            .push(1.0, Vec3::X, Quat::IDENTITY)
            .expect("valid sample");
        for t in [0.0, 1.0, 1.02, 9.0] {
            assert_eq!(
                single.pose_at(t),
                Pose {
                    position: Vec3::X,
                    rotation: Quat::IDENTITY
                }
            );
        }
    }

    fn filtered_track() -> PoseTrack {
        let params = TrackParams {
            filter: Some(OneEuroParams::default()),
            ..Default::default()
        };
        let mut track = PoseTrack::new(Pose::IDENTITY, params).expect("valid params");
        let motion = Motion::new();
        for k in 0..3 {
            let t = f64::from(k) / 90.0;
            let pose = motion.at(t);
            track
                .push(t, pose.position, pose.rotation)
                .expect("valid sample");
        }
        track
    }

    #[test]
    fn bad_samples_are_refused_and_change_nothing() {
        let mut track = filtered_track();
        let before = track.clone();
        let last = 2.0 / 90.0;
        let later = 0.1;
        let q = Quat::from_rotation_y(0.2);

        let err = track.push(f64::NAN, Vec3::ZERO, q).expect_err("NaN time");
        assert!(matches!(err, PourError::NotFinite { argument: "time", value } if value.is_nan()));
        let err = track
            .push(f64::INFINITY, Vec3::ZERO, q)
            .expect_err("infinite time");
        assert_eq!(
            err,
            PourError::NotFinite {
                argument: "time",
                value: f64::INFINITY
            }
        );
        let err = track.push(0.01, Vec3::ZERO, q).expect_err("backwards");
        assert_eq!(err, PourError::TimeBackwards { time: 0.01, last });
        let err = track
            .push(later, Vec3::new(f32::NAN, 0.0, 0.0), q)
            .expect_err("NaN position");
        assert!(
            matches!(err, PourError::NotFinite { argument: "position", value } if value.is_nan())
        );
        let err = track
            .push(later, Vec3::ZERO, Quat::from_xyzw(0.0, 0.0, f32::NAN, 1.0))
            .expect_err("NaN rotation");
        assert!(
            matches!(err, PourError::NotFinite { argument: "rotation", value } if value.is_nan())
        );
        let err = track
            .push(
                later,
                Vec3::ZERO,
                Quat::from_xyzw(f32::NEG_INFINITY, 0.0, 0.0, 1.0),
            )
            .expect_err("infinite rotation");
        assert_eq!(
            err,
            PourError::NotFinite {
                argument: "rotation",
                value: f64::NEG_INFINITY
            }
        );
        let err = track
            .push(later, Vec3::ZERO, Quat::from_xyzw(0.0, 0.0, 0.0, 0.0))
            .expect_err("zero rotation");
        assert_eq!(
            err,
            PourError::ZeroQuaternion {
                argument: "rotation",
                value: [0.0; 4]
            }
        );
        assert_eq!(track, before);

        // set refuses a bad pose the same way.
        let bad = Pose {
            position: Vec3::ZERO,
            rotation: Quat::from_xyzw(0.0, 0.0, 0.0, 0.0),
        };
        assert!(track.set(bad).is_err());
        assert_eq!(track, before);
    }

    #[test]
    fn non_unit_quaternions_are_normalised() {
        let mut track = PoseTrack::new(Pose::IDENTITY, TrackParams::default()).expect("valid");
        let unit = Quat::from_axis_angle(Vec3::new(1.0, 1.0, 0.0).normalize(), 0.9);
        for (k, scale) in [2.0_f32, 1e-20, 1e30].into_iter().enumerate() {
            let t = k as f64;
            track
                .push(t, Vec3::ZERO, unit * scale)
                .expect("finite, non-zero");
            let rotation = track.pose_at(t).rotation;
            assert!(angle_between(rotation, unit) < 1e-6, "{scale}");
            assert!((rotation.length() - 1.0).abs() < 1e-6, "{scale}");
        }
        // In rows too: f64 components beyond f32's range.
        let q = unit.to_array().map(f64::from);
        track
            .push_rows(&[[
                5.0,
                0.0,
                0.0,
                0.0,
                q[0] * 1e-50,
                q[1] * 1e-50,
                q[2] * 1e-50,
                q[3] * 1e-50,
            ]])
            .expect("finite, non-zero");
        assert!(angle_between(track.pose_at(5.0).rotation, unit) < 1e-6);
    }

    fn rows(count: usize) -> Vec<[f64; 8]> {
        let motion = Motion::new();
        (0..count)
            .map(|k| {
                let t = 0.1 + k as f64 / 90.0;
                let pose = motion.at(t);
                let p = pose.position.to_array().map(f64::from);
                let q = pose.rotation.to_array().map(f64::from);
                [t, p[0], p[1], p[2], q[0], q[1], q[2], q[3]]
            })
            .collect()
    }

    #[test]
    fn push_rows_is_all_or_nothing() {
        let mut track = filtered_track();
        let before = track.clone();

        let mut bad = rows(8);
        bad[5][2] = f64::NAN;
        let err = track.push_rows(&bad).expect_err("NaN in row 5");
        assert!(matches!(
            &err,
            PourError::InTrack { row: 5, error }
                if matches!(**error, PourError::NotFinite { argument: "position", .. })
        ));
        assert_eq!(track, before);

        let mut bad = rows(8);
        bad[5][0] = bad[4][0] - 1e-3;
        let err = track.push_rows(&bad).expect_err("row 5 goes back");
        assert_eq!(
            err,
            PourError::InTrack {
                row: 5,
                error: Box::new(PourError::TimeBackwards {
                    time: bad[5][0],
                    last: bad[4][0]
                })
            }
        );
        assert_eq!(track, before);

        let mut bad = rows(8);
        bad[0][0] = 0.0;
        let err = track
            .push_rows(&bad)
            .expect_err("row 0 is before the last sample");
        assert!(
            matches!(&err, PourError::InTrack { row: 0, error } if matches!(**error, PourError::TimeBackwards { .. }))
        );
        let mut bad = rows(8);
        bad[5][1] = 1e39; // finite in f64, infinite in f32
        let err = track.push_rows(&bad).expect_err("row 5 overflows f32");
        assert!(
            matches!(&err, PourError::InTrack { row: 5, error } if matches!(**error, PourError::NotFinite { argument: "position", .. }))
        );
        let mut bad = rows(8);
        bad[5][4..].fill(0.0);
        let err = track
            .push_rows(&bad)
            .expect_err("row 5 has a zero rotation");
        assert!(
            matches!(&err, PourError::InTrack { row: 5, error } if matches!(**error, PourError::ZeroQuaternion { .. }))
        );
        assert_eq!(track, before);

        // Good rows: the same as pushing them one by one.
        let good = rows(8);
        let mut one_by_one = track.clone();
        for row in &good {
            let rotation =
                Quat::from_xyzw(row[4] as f32, row[5] as f32, row[6] as f32, row[7] as f32);
            one_by_one
                .push(
                    row[0],
                    Vec3::new(row[1] as f32, row[2] as f32, row[3] as f32),
                    rotation,
                )
                .expect("valid sample");
        }
        track.push_rows(&good).expect("valid rows");
        assert_eq!(track.len(), 11);
        assert_eq!(track, one_by_one);
    }

    #[test]
    fn equal_time_replaces_the_last_sample() {
        let motion = Motion::new();
        let mut replaced = filtered_track();
        let mut direct = replaced.clone();
        let t = 0.1;
        let wrong = motion.at(0.5);
        let right = motion.at(t);
        replaced
            .push(t, wrong.position, wrong.rotation)
            .expect("valid sample");
        replaced
            .push(t, right.position, right.rotation)
            .expect("valid sample");
        direct
            .push(t, right.position, right.rotation)
            .expect("valid sample");
        assert_eq!(replaced, direct);
        assert_eq!(replaced.len(), 4);

        // Unfiltered, even the very first sample.
        let mut track = PoseTrack::new(Pose::IDENTITY, TrackParams::default()).expect("valid");
        track
            .push(1.0, Vec3::X, Quat::IDENTITY)
            .expect("valid sample");
        track
            .push(1.0, Vec3::Y, Quat::IDENTITY)
            .expect("valid sample");
        assert_eq!(track.len(), 1);
        assert_eq!(track.pose_at(1.0).position, Vec3::Y);
    }

    #[test]
    fn set_replaces_everything() {
        let mut track = filtered_track();
        let teleport =
            Pose::try_new(Vec3::new(3.0, 0.0, 0.0), Quat::from_rotation_z(1.0)).expect("valid");
        track.set(teleport).expect("valid pose");
        assert!(track.is_empty());
        for t in [-1.0, 0.0, 10.0] {
            assert_eq!(track.pose_at(t), teleport);
        }
        // Any time may follow, and the filter starts afresh at the new sample.
        track
            .push(-5.0, Vec3::Z, Quat::IDENTITY)
            .expect("valid sample");
        assert_eq!(
            track.pose_at(-5.0),
            Pose {
                position: Vec3::Z,
                rotation: Quat::IDENTITY
            }
        );
    }

    #[test]
    fn bad_params_are_refused() {
        let cases = [
            (
                TrackParams {
                    max_extrapolation: f64::NAN,
                    ..Default::default()
                },
                "max_extrapolation",
            ),
            (
                TrackParams {
                    max_extrapolation: -1.0,
                    ..Default::default()
                },
                "max_extrapolation",
            ),
            (
                TrackParams {
                    filter: Some(OneEuroParams {
                        min_cutoff: 0.0,
                        ..Default::default()
                    }),
                    ..Default::default()
                },
                "min_cutoff",
            ),
            (
                TrackParams {
                    filter: Some(OneEuroParams {
                        beta: -1.0,
                        ..Default::default()
                    }),
                    ..Default::default()
                },
                "beta",
            ),
            (
                TrackParams {
                    filter: Some(OneEuroParams {
                        derivative_cutoff: f32::INFINITY,
                        ..Default::default()
                    }),
                    ..Default::default()
                },
                "derivative_cutoff",
            ),
        ];
        for (params, name) in cases {
            let err = PoseTrack::new(Pose::IDENTITY, params).expect_err(name);
            let argument = match err {
                PourError::NotFinite { argument, .. }
                | PourError::NotPositive { argument, .. }
                | PourError::Negative { argument, .. }
                | PourError::OutOfRange { argument, .. } => argument,
                other => panic!("{name}: unexpected {other:?}"),
            };
            assert_eq!(argument, name);
        }
        let zero = Pose {
            position: Vec3::ZERO,
            rotation: Quat::from_xyzw(0.0, 0.0, 0.0, 0.0),
        };
        assert!(matches!(
            PoseTrack::new(zero, TrackParams::default()),
            Err(PourError::ZeroQuaternion {
                argument: "rotation",
                ..
            })
        ));
    }

    #[test]
    fn double_cover_does_not_flip() {
        // Every other sample is the negated quaternion: the same rotation, the other hemisphere.
        let motion = Motion::new();
        let track = scripted(&motion, 30.0, 2.0, true);
        let mut rng = Pcg64Mcg::seed_from_u64(2);
        for _ in 0..2000 {
            let t = rng.random_range(0.0..2.05);
            assert_close(track.pose_at(t), motion.at(t), &format!("t = {t}"));
        }

        // Filtered: a still pose given with alternating signs stays still.
        let params = TrackParams {
            filter: Some(OneEuroParams::default()),
            ..Default::default()
        };
        let mut still = PoseTrack::new(Pose::IDENTITY, params).expect("valid params");
        let q = Quat::from_rotation_x(2.5);
        for k in 0..90 {
            let sign = if k % 2 == 0 { 1.0 } else { -1.0 };
            still
                .push(f64::from(k) / 90.0, Vec3::ZERO, q * sign)
                .expect("valid sample");
        }
        for k in 0..200 {
            let t = f64::from(k) / 90.0;
            assert!(
                angle_between(still.pose_at(t).rotation, q) < 1e-5,
                "t = {t}"
            );
        }
    }

    #[test]
    fn forget_before_bounds_memory_and_changes_no_answer() {
        let params = TrackParams {
            filter: Some(OneEuroParams::default()),
            ..Default::default()
        };
        let mut bounded = PoseTrack::new(Pose::IDENTITY, params).expect("valid params");
        let mut everything = bounded.clone();
        let mut rng = Pcg64Mcg::seed_from_u64(3);
        let rate = 90.0;
        let samples = 3600 * 90;
        let mut longest = 0;
        for k in 0..samples {
            let t = f64::from(k) / rate;
            // A hand wandering around a point, with tracker jitter.
            let position = Vec3::new(
                (0.3 * (0.7 * t).sin()) as f32 + rng.random_range(-2e-3..2e-3),
                1.0 + (0.1 * (1.3 * t).cos()) as f32,
                (0.2 * (0.4 * t).sin()) as f32,
            );
            let rotation = Quat::from_rotation_z((0.8 * (0.5 * t).sin()) as f32);
            bounded.push(t, position, rotation).expect("valid sample");
            everything
                .push(t, position, rotation)
                .expect("valid sample");
            bounded.forget_before(t - 0.1);
            longest = longest.max(bounded.len());
            if k % 7 == 0 {
                for query in [t - 0.1, t - 0.05, t, t + 0.02, t + 1.0] {
                    assert_eq!(
                        bounded.pose_at(query),
                        everything.pose_at(query),
                        "at {query}"
                    );
                }
            }
        }
        assert_eq!(everything.len(), samples as usize);
        assert!(longest <= 12, "kept up to {longest} samples");

        // The last two are always kept for extrapolation.
        bounded.forget_before(1e9);
        assert_eq!(bounded.len(), 2);
        let end = f64::from(samples) / rate;
        assert_eq!(bounded.pose_at(end), everything.pose_at(end));
        bounded.forget_before(f64::NAN);
        assert_eq!(bounded.len(), 2);
    }
}
