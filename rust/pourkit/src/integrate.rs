//! Time-corrected position Verlet (the seed's integrator, made independent of frame timing).
//!
//! The seed steps `x(t+h) = 2x(t) - x(t-h) + g h²`, which is only right for a constant `h`. With
//! a previous step `h'` the time-corrected form is
//! `x(t+h) = x(t) + (x(t) - x(t-h'))·h/h' + g·h(h+h')/2`,
//! exact for constant acceleration whatever the sequence of steps. The state keeps the
//! difference `d = x(t) - x(t-h')` itself rather than `x(t-h')`: subtracting two nearby f32
//! positions would throw away most of the digits of a small step.

use glam::Vec3;

/// The Verlet state of one falling particle.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub(crate) struct Motion {
    /// Where it is now, m.
    pub position: Vec3,
    /// Where it was one step ago, m (the start of the path tested for collisions).
    pub previous: Vec3,
    /// `x(t) - x(t-h')` (plus any kick), m: the velocity history Verlet needs.
    pub displacement: Vec3,
}

impl Motion {
    /// A particle at `position` with velocity `velocity` at the end of a step of length
    /// `step`: the displacement is the exact parabola's, `v h - g h²/2`.
    pub fn launch(position: Vec3, velocity: Vec3, gravity: Vec3, step: f32) -> Self {
        Self {
            position,
            previous: position,
            displacement: velocity * step - 0.5 * gravity * step * step,
        }
    }

    /// Velocity now, m/s, given the length of the step that led here.
    pub fn velocity(&self, gravity: Vec3, last_step: f32) -> Vec3 {
        self.displacement / last_step + 0.5 * gravity * last_step
    }

    /// Advances by `step` after a previous step of `last_step`, with an optional velocity
    /// `kick` (m/s) applied at the middle of the step.
    ///
    /// A kick at mid-step moves the particle by `kick·h/2` this step and leaves its velocity
    /// changed by `kick` afterwards; the midpoint makes the spread it causes converge at second
    /// order in `h` (see [`crate::spread`]).
    #[inline]
    pub fn advance(&mut self, gravity: Vec3, step: f32, last_step: f32, kick: Vec3) {
        let ballistic =
            self.displacement * (step / last_step) + gravity * (0.5 * step * (step + last_step));
        self.previous = self.position;
        self.displacement = ballistic + kick * step;
        self.position += ballistic + kick * (0.5 * step);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Closed-form ballistic position, evaluated in f64.
    fn parabola(p0: Vec3, v0: Vec3, g: Vec3, t: f64) -> [f64; 3] {
        let c = |i: usize| f64::from(p0[i]) + f64::from(v0[i]) * t + 0.5 * f64::from(g[i]) * t * t;
        [c(0), c(1), c(2)]
    }

    fn max_error(steps: &[f32]) -> f64 {
        let g = Vec3::new(0.0, -9.81, 0.0);
        let p0 = Vec3::new(0.1, 2.0, -0.3);
        let v0 = Vec3::new(0.7, 0.4, -0.2);
        let mut m = Motion::launch(p0, v0, g, steps[0]);
        let mut last = steps[0];
        let mut t = 0.0_f64;
        let mut worst = 0.0_f64;
        for &h in &steps[1..] {
            m.advance(g, h, last, Vec3::ZERO);
            last = h;
            t += f64::from(h);
            let want = parabola(p0, v0, g, t);
            for (i, w) in want.iter().enumerate() {
                worst = worst.max((f64::from(m.position[i]) - w).abs());
            }
        }
        worst
    }

    #[test]
    fn variable_steps_follow_the_parabola() {
        // Alternating 1 ms and 100 ms steps: the uncorrected Verlet is off by metres here.
        let steps: Vec<f32> = (0..40)
            .map(|i| if i % 2 == 0 { 0.001 } else { 0.1 })
            .collect();
        let err = max_error(&steps);
        assert!(err < 1e-5, "max error {err} m");
    }

    #[test]
    fn velocity_is_recovered_from_the_displacement() {
        let g = Vec3::new(0.0, -9.81, 0.0);
        let v0 = Vec3::new(1.0, 2.0, 3.0);
        let mut m = Motion::launch(Vec3::ZERO, v0, g, 0.02);
        m.advance(g, 0.05, 0.02, Vec3::ZERO);
        let v = m.velocity(g, 0.05);
        assert!((v - (v0 + g * 0.05)).length() < 1e-5, "{v}");
    }
}
