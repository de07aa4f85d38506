//! Slosh: the first sloshing mode of held liquid, as a damped linear oscillator per horizontal
//! axis for the slope of its free surface, driven by the container's acceleration.
//!
//! **Mode.** Liquid of depth `h` in an upright cylinder of radius `R` sloshes first in the mode
//! whose wave number is `k = 1.841/R` (1.841 is the first zero of J₁′), at the natural
//! frequency `ω² = g k tanh(k h)` (Lamb, *Hydrodynamics*, 1932, §191; Ibrahim, *Liquid
//! Sloshing Dynamics*, 2005, §2.3). Any other cavity is taken as that cylinder: `R` is the
//! equivalent radius `√(A/π)` of its free surface (area `A`) and `h` the mean depth `V/A`. For
//! a square box of side `L` this gives `k = 3.26/L` against the exact `π/L`, 4 % high.
//!
//! **Oscillator.** The surface is kept a plane whose slope `s` (a horizontal vector, world x and
//! z: the normal is `(s_x, 1, s_z)` normalised) obeys, per axis,
//! `s″ + 2ζω s′ + ω² s = ω² a/g`, `a` being the horizontal acceleration of the container's
//! centre (its cavity's centroid, carried by the container). Under a steady acceleration the
//! surface settles square to the effective gravity `g − a` (`s = a/g`); a jerk sets it ringing
//! at `ω`, damped by `ζ`. Tilting drives it through the acceleration of that centre (a cup
//! tipped about its base swings its liquid); a cup turned about its own centre leaves its
//! surface level in the world, as still liquid in a turned cup stays level.
//!
//! **Exact step.** Between two poses the world moves the container along a straight line at
//! the chord velocity `v_n`; so the acceleration is an impulse `v_n − v_{n−1}` at the start of
//! each step, which adds `ω² (v_n − v_{n−1})/g` to `s′`, and the free oscillator is then
//! advanced by its closed-form solution over the step: exact for that path at any `dt`, and
//! unconditionally stable (it never adds energy). Seen only at the steps' ends, though, the
//! response to an impulse train lies `(θ/2) cot(θ/2)` below its mean (`θ = ω dt`; 4 % at 30 Hz
//! for a cup): so the impulse is scaled by the inverse of that factor for the damped
//! oscillator, `F = det(I − P) / (ω² dt P₁₂)` (`P` the step's propagator), which makes a steady
//! acceleration give exactly `s = a/g` at every step's end. Then 30, 60 and 144 Hz agree within
//! 0.2 % in amplitude and 0.004 rad in phase for shaking up to 5 Hz (the remaining difference is
//! the paths' own, `(Ω dt)²/12` for motion at `Ω`). Where `F` would pass 2 (steps longer than a
//! third of the slosh's period, under 10 Hz for a cup) the step's mean acceleration is held
//! over it instead (exact for a constant acceleration, half a step late).
//!
//! **Limit.** The energy `s² + (s′/ω)²` is clamped to [`MAX_SLOPE`]², so a teleport or a hard
//! glitch rings at that slope and dies away instead of tilting the surface past the walls.
//!
//! **Reaction.** A plane tilted by `s` moves the centre of mass of liquid in the equivalent
//! cylinder by `−(R²/(4h)) s`; so the liquid's centre accelerates at `a_c − (R²/(4h)) s″`, and
//! the force the liquid puts on its container is `m (g − a_c) + m (R²/(4h)) s″`. The sloshing
//! part is the classical equivalent mass of the first mode: `m (R²/(4h)) ω²/g` is within 1.3 %
//! of Abramson's `m₁ = m · 2R tanh(1.841 h/R) / (1.841 (1.841² − 1) h)` (NASA SP-106, 1966).

use glam::Vec3;

/// `k R` of the first antisymmetric sloshing mode of a cylinder: the first zero of J₁′.
pub const FIRST_MODE: f64 = 1.841_183_8;

/// Largest slope of the sloshing surface (the tangent of its tilt from level, ≈ 35°).
pub const MAX_SLOPE: f64 = 0.7;

/// Below this slope the surface is drawn level (a rise of 4 µm across a 4 cm cup), so a
/// container whose liquid has settled solves its level as a still one does (one pass over the
/// cavity for an upright cup, against two for a tilted plane).
pub const STILL_SLOPE: f64 = 1e-4;

/// The natural frequency ω, rad/s, of the first sloshing mode of liquid whose free surface has
/// area `area` (m²) over a mean depth `depth` (m), under gravity `g` (m/s²). 0 for no liquid.
///
/// ```
/// use pourkit::container::slosh::natural_frequency;
/// // A cylinder of radius 4 cm filled 5 cm deep.
/// let (r, h, g) = (0.04_f64, 0.05_f64, 9.81_f64);
/// let k = 1.841_183_8 / r;
/// let omega = natural_frequency(std::f64::consts::PI * r * r, h, g);
/// assert!((omega * omega / (g * k * (k * h).tanh()) - 1.0).abs() < 1e-12);
/// ```
#[must_use]
pub fn natural_frequency(area: f64, depth: f64, g: f64) -> f64 {
    if !(area > 0.0 && depth > 0.0 && g > 0.0 && area.is_finite() && depth.is_finite()) {
        return 0.0;
    }
    let radius = (area / std::f64::consts::PI).sqrt();
    let k = FIRST_MODE / radius;
    (g * k * (k * depth).tanh()).sqrt()
}

/// How much of a change in its container's rate of turn about a horizontal axis the surface
/// takes at once: 1, the liquid at the surface has no time to flow, so the surface first turns
/// with its walls and then swings back to level at the slosh's frequency.
pub const TURN_COUPLING: f64 = 1.0;

/// The state of a container's slosh.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub(crate) struct Slosh {
    /// Slope of the free surface along world x and z.
    slope: [f64; 2],
    /// Its rate of change, 1/s.
    rate: [f64; 2],
    /// Mean second derivative of the slope over the last step, 1/s² (impulse included).
    slope_acceleration: [f64; 2],
    /// Chord velocity of the container's centre over the last step, world, m/s.
    velocity: [f64; 3],
    /// Mean acceleration of the container's centre over the last step, world, m/s².
    acceleration: [f64; 3],
}

impl Slosh {
    /// Advances by a step of `dt` over which the container's centre moved at `velocity` (m/s,
    /// world) and its angular velocity about world x and z changed by `turned` (rad/s), with
    /// natural frequency `omega` (0: no liquid, the surface rests), damping ratio `zeta` and
    /// gravity `g`. With `driven` false the surface is not moved (slosh off), but the centre's
    /// acceleration is still measured.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn advance(
        &mut self,
        velocity: [f64; 3],
        turned: [f64; 2],
        dt: f64,
        omega: f64,
        zeta: f64,
        g: f64,
        driven: bool,
    ) {
        let change = [0, 1, 2].map(|i| velocity[i] - self.velocity[i]);
        self.acceleration = change.map(|c| c / dt);
        self.velocity = velocity;
        if !(driven && omega > 0.0 && omega.is_finite() && g > 0.0) {
            self.slope = [0.0; 2];
            self.rate = [0.0; 2];
            self.slope_acceleration = [0.0; 2];
            return;
        }
        let before = self.rate;
        // A turn about world z tips the normal toward −x, one about x toward +z: the surface's
        // slope first turns with the walls.
        let turn = [-TURN_COUPLING * turned[1], TURN_COUPLING * turned[0]];
        let propagator = Propagator::new(omega, zeta, dt);
        match propagator.impulse_gain(dt) {
            Some(gain) => {
                let kick = gain * omega * omega / g;
                for (axis, component) in [(0, 0), (1, 2)] {
                    let rate = self.rate[axis] + kick * change[component] + gain * turn[axis];
                    (self.slope[axis], self.rate[axis]) = propagator.apply(self.slope[axis], rate);
                }
            }
            None => {
                // The mean acceleration held over the step: the surface swings about a/g.
                for (axis, component) in [(0, 0), (1, 2)] {
                    let rest = change[component] / (dt * g);
                    let rate = self.rate[axis] + turn[axis];
                    let (s, r) = propagator.apply(self.slope[axis] - rest, rate);
                    (self.slope[axis], self.rate[axis]) = (s + rest, r);
                }
            }
        }
        // Clamp the energy, not the slope alone, so a clamped surface still rings smoothly.
        let energy = self.slope[0] * self.slope[0]
            + self.slope[1] * self.slope[1]
            + (self.rate[0] * self.rate[0] + self.rate[1] * self.rate[1]) / (omega * omega);
        if energy > MAX_SLOPE * MAX_SLOPE {
            let scale = MAX_SLOPE / energy.sqrt();
            self.slope = self.slope.map(|s| s * scale);
            self.rate = self.rate.map(|r| r * scale);
        }
        self.slope_acceleration = [0, 1].map(|i| (self.rate[i] - before[i]) / dt);
    }

    /// Lets the surface rest (a container emptied or refilled from nothing).
    pub(crate) fn rest(&mut self) {
        self.slope = [0.0; 2];
        self.rate = [0.0; 2];
        self.slope_acceleration = [0.0; 2];
    }

    /// The slope as a world vector `(s_x, 0, s_z)`.
    pub(crate) fn slope(&self) -> Vec3 {
        Vec3::new(self.slope[0] as f32, 0.0, self.slope[1] as f32)
    }

    /// The slope's rate, `(s′_x, 0, s′_z)`, 1/s.
    pub(crate) fn slope_rate(&self) -> Vec3 {
        Vec3::new(self.rate[0] as f32, 0.0, self.rate[1] as f32)
    }

    /// The free surface's unit normal in the world: world up tilted by the slope, or world up
    /// itself below [`STILL_SLOPE`].
    pub(crate) fn normal(&self) -> Vec3 {
        let [x, z] = self.slope;
        if x * x + z * z < STILL_SLOPE * STILL_SLOPE {
            return Vec3::Y;
        }
        let length = (1.0 + x * x + z * z).sqrt();
        Vec3::new(
            (x / length) as f32,
            (1.0 / length) as f32,
            (z / length) as f32,
        )
    }

    /// Acceleration of the liquid's centre of mass, world, m/s²: the container centre's, less
    /// the slosh's shift `(R²/(4h)) s″` (`arm` = R²/(4h), m).
    pub(crate) fn liquid_acceleration(&self, arm: f64) -> [f64; 3] {
        let [ax, ay, az] = self.acceleration;
        let [sx, sz] = self.slope_acceleration;
        [ax - arm * sx, ay, az - arm * sz]
    }
}

/// The closed-form solution of `x″ + 2ζω x′ + ω² x = 0` over one step of `dt`:
/// `x(dt) = e^{−ζω dt} (C x₀ + S (x′₀ + ζω x₀))`, `x′(dt) = e^{−ζω dt} (C x′₀ − S (ω² x₀ +
/// ζω x′₀))`, with `C = cos ω_d dt`, `S = sin(ω_d dt)/ω_d` (underdamped), their hyperbolic
/// forms (overdamped) or `1, dt` (critical). The damped products are formed directly, so
/// nothing overflows however large `dt` is.
#[derive(Debug, Clone, Copy)]
struct Propagator {
    /// `e^{−ζω dt} C`.
    c: f64,
    /// `e^{−ζω dt} S`, s.
    s: f64,
    sigma: f64,
    omega_squared: f64,
}

impl Propagator {
    fn new(omega: f64, zeta: f64, dt: f64) -> Self {
        let sigma = zeta * omega;
        let discriminant = 1.0 - zeta * zeta;
        let (c, s) = if discriminant > 0.0 {
            let damped = omega * discriminant.sqrt();
            let decay = (-sigma * dt).exp();
            let phase = damped * dt;
            let (sin, cos) = phase.sin_cos();
            let sinc = if phase.abs() < 1e-8 { dt } else { sin / damped };
            (decay * cos, decay * sinc)
        } else if discriminant < 0.0 {
            let lambda = omega * (-discriminant).sqrt();
            // e^{−σt} cosh λt and e^{−σt} sinh(λt)/λ from two decaying exponentials.
            let slow = ((lambda - sigma) * dt).exp();
            let fast = (-(lambda + sigma) * dt).exp();
            let sinh = if lambda * dt < 1e-8 {
                dt * (-sigma * dt).exp()
            } else {
                0.5 * (slow - fast) / lambda
            };
            (0.5 * (slow + fast), sinh)
        } else {
            let decay = (-sigma * dt).exp();
            (decay, decay * dt)
        };
        Self {
            c,
            s,
            sigma,
            omega_squared: omega * omega,
        }
    }

    /// The factor by which an impulse at the step's start must be scaled for a steady train of
    /// them to leave the oscillator at their mean at each step's end: `det(I − P) / (ω² dt
    /// P₁₂)`. `None` past 2 (a step too long for the impulses to stand for the motion).
    fn impulse_gain(&self, dt: f64) -> Option<f64> {
        let w2 = self.omega_squared;
        if w2 * dt * dt < 1e-8 {
            return Some(1.0);
        }
        let one_less = 1.0 - self.c;
        let det =
            one_less * one_less - self.sigma * self.sigma * self.s * self.s + w2 * self.s * self.s;
        let gain = det / (w2 * dt * self.s);
        (self.s > 0.0 && (1.0..=2.0).contains(&gain)).then_some(gain)
    }

    fn apply(&self, x: f64, v: f64) -> (f64, f64) {
        (
            self.c * x + self.s * (v + self.sigma * x),
            self.c * v - self.s * (self.omega_squared * x + self.sigma * v),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const G: f64 = 9.81;

    /// A surface released from slope 0.1 at rest.
    fn released() -> Slosh {
        Slosh {
            slope: [0.1, 0.0],
            ..Slosh::default()
        }
    }

    #[test]
    fn the_step_matches_the_closed_form_at_any_dt() {
        for zeta in [0.0, 0.02, 0.5, 1.0, 2.0] {
            let omega = 20.0;
            for dt in [1e-4, 1.0 / 144.0, 1.0 / 30.0, 0.7, 5.0] {
                let mut slosh = released();
                let steps = (3.0_f64 / dt).round().max(1.0) as usize;
                for _ in 0..steps {
                    slosh.advance([0.0; 3], [0.0; 2], dt, omega, zeta, G, true);
                }
                let t = steps as f64 * dt;
                let want = free(0.1, omega, zeta, t);
                assert!(
                    (slosh.slope[0] - want).abs() < 1e-12,
                    "ζ {zeta}, dt {dt}: {} vs {want}",
                    slosh.slope[0]
                );
            }
        }
    }

    /// x(t) of the free oscillator released from `x0` at rest.
    fn free(x0: f64, omega: f64, zeta: f64, t: f64) -> f64 {
        let sigma = zeta * omega;
        if zeta < 1.0 {
            let wd = omega * (1.0 - zeta * zeta).sqrt();
            x0 * (-sigma * t).exp() * ((wd * t).cos() + sigma / wd * (wd * t).sin())
        } else if zeta > 1.0 {
            let l = omega * (zeta * zeta - 1.0).sqrt();
            let (r1, r2) = (-sigma + l, -sigma - l);
            x0 * (r1 * (r2 * t).exp() - r2 * (r1 * t).exp()) / (r1 - r2)
        } else {
            x0 * (-omega * t).exp() * (1.0 + omega * t)
        }
    }

    #[test]
    fn a_steady_acceleration_settles_the_surface_square_to_the_effective_gravity() {
        let (omega, a) = (20.0, 2.0);
        // 144, 60, 30 Hz with impulses; 5 and 2 Hz with the held mean acceleration.
        for dt in [1.0 / 144.0, 1.0 / 60.0, 1.0 / 30.0, 0.2, 0.5] {
            let mut slosh = Slosh::default();
            let mut v = 0.0;
            for _ in 0..(100.0 / dt) as usize {
                v += a * dt;
                slosh.advance([v, 0.0, 0.0], [0.0; 2], dt, omega, 0.3, G, true);
            }
            assert!(
                (slosh.slope[0] - a / G).abs() < 1e-9,
                "dt {dt}: {:?}",
                slosh.slope
            );
            assert!(slosh.slope[1].abs() < 1e-15);
            // The normal leans toward the acceleration: the liquid piles up at the back.
            assert!(slosh.normal().x > 0.0);
        }
    }

    #[test]
    fn a_glitch_rings_at_most_at_the_largest_slope() {
        let mut slosh = Slosh::default();
        slosh.advance([600.0, 0.0, 0.0], [0.0; 2], 1.0 / 60.0, 20.0, 0.02, G, true);
        slosh.advance([0.0, 0.0, 0.0], [0.0; 2], 1.0 / 60.0, 20.0, 0.02, G, true);
        let mut most: f64 = 0.0;
        for _ in 0..600 {
            slosh.advance([0.0; 3], [0.0; 2], 1.0 / 60.0, 20.0, 0.02, G, true);
            most = most.max(slosh.slope[0].abs());
        }
        assert!(
            most <= MAX_SLOPE + 1e-12 && most > 0.5 * MAX_SLOPE,
            "{most}"
        );
    }

    #[test]
    fn natural_frequency_of_a_shallow_and_a_deep_cylinder() {
        let r = 0.05_f64;
        let area = std::f64::consts::PI * r * r;
        let k = FIRST_MODE / r;
        // Deep: ω² → g k. Shallow: ω² → g k² h (long waves).
        let deep = natural_frequency(area, 10.0, G);
        assert!((deep * deep / (G * k) - 1.0).abs() < 1e-12);
        let h = 1e-4;
        let shallow = natural_frequency(area, h, G);
        assert!((shallow * shallow / (G * k * k * h) - 1.0).abs() < 1e-4);
        assert_eq!(natural_frequency(0.0, 0.1, G), 0.0);
        assert_eq!(natural_frequency(area, 0.0, G), 0.0);
        assert_eq!(natural_frequency(f64::NAN, 0.1, G), 0.0);
    }
}
