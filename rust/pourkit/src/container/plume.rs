//! Colour spread: liquid that arrives in a container shows where it came in, then mixes into
//! the held body.
//!
//! The held liquid's exact composition (the volume-weighted mix of everything that came in) is
//! kept by the container and is what it pours. For display only, that volume is split in two:
//! a *fresh* part (the recent arrivals, volume `V_f`, their mixed colour `C_f`, where they came
//! in and their mean age) and the *body*, the rest, whose colour follows from the exact mix:
//! `C_b = (V C − V_f C_f) / (V − V_f)`, so the two parts always add up to the exact mix.
//!
//! - Each step the fresh part mixes into the body by the exact exponential step
//!   `V_f ← V_f e^(−dt/τ)`, with `τ = max(h, 1 mm) / u` (`h = V/A` the mean depth, `u` the
//!   mixing speed): a deeper body takes longer to turn over. With no arrivals this is exact at
//!   any frame rate.
//! - Arrivals join the fresh part (colours, entry points and radii averaged by volume, an
//!   arrival's radius `r₀` = 5 mm). Into an empty container nothing is fresh: there is nothing
//!   to mix with.
//! - Pouring takes the exact mix out and shrinks both parts alike, so their colours stay.
//! - The display: the fresh part fills a half-ball under the surface around its entry point,
//!   whose radius grows by `u · dt` each step, volume `V_p = min(V, ⅔πr³)`. A point at
//!   distance `d` from the entry point shows `C_b` blended toward `C_f` by
//!   `φ = min(1, V_f / V_p) · exp(−d²/r²)`: the arriving colour first, near the entry (on the
//!   surface and down the sides), then a plume that widens and fades. Once `V_f` is below
//!   1e-9 of `V` it is dropped, and the body shows the exact mix, bit for bit.

use glam::{Vec3, Vec4};

use crate::mesh::MeshBuffers;

/// Radius of the fresh liquid's half-ball when it arrives, m.
const START_RADIUS: f64 = 0.005;
/// The shallowest depth that sets the mixing time, m: a film mixes in `1 mm / u`.
const MIN_DEPTH: f64 = 1e-3;
/// A fresh part smaller than this fraction of the held volume is mixed in.
const NEGLIGIBLE: f64 = 1e-9;

/// The recently arrived liquid of a container, not yet mixed into its body (display only).
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct Plume {
    /// Its volume, m³.
    pub volume: f64,
    /// Its colour, linear RGBA.
    pub color: Vec4,
    /// Where it came in, container frame, m (volume-weighted).
    pub entry: Vec3,
    /// Radius of the half-ball it fills, m: `r₀` on arrival, growing at the mixing speed.
    pub radius: f64,
}

/// The mixing time constant of a body of mean depth `depth` m, s.
#[must_use]
pub fn mixing_time(depth: f64, mixing_speed: f64) -> f64 {
    depth.max(MIN_DEPTH) / mixing_speed
}

impl Plume {
    /// Adds `volume` of `color` arriving at `entry` (container frame) into a container that held
    /// `held` before.
    pub(crate) fn arrive(&mut self, held: f64, volume: f64, color: Vec4, entry: Vec3) {
        if held <= 0.0 {
            *self = Self::default();
            return;
        }
        if volume <= 0.0 {
            return;
        }
        let total = self.volume + volume;
        let share = volume / total;
        self.color = self.color.lerp(color, share as f32);
        self.entry = self.entry.lerp(entry, share as f32);
        let r = if self.volume > 0.0 {
            self.radius
        } else {
            START_RADIUS
        };
        self.radius = START_RADIUS + (r - START_RADIUS) * (self.volume / total);
        self.volume = total;
    }

    /// Mixes for `dt` s at `mixing_speed` m/s into a body of mean depth `depth` m that holds
    /// `held` m³ in all.
    pub(crate) fn mix(&mut self, dt: f64, mixing_speed: f64, depth: f64, held: f64) {
        if self.volume == 0.0 {
            return;
        }
        self.volume *= (-dt / mixing_time(depth, mixing_speed)).exp();
        self.radius += mixing_speed * dt;
        if self.volume <= NEGLIGIBLE * held {
            *self = Self::default();
        }
    }

    /// The held volume went from `before` to `after` by pouring: both parts shrink alike.
    pub(crate) fn drain(&mut self, before: f64, after: f64) {
        if after > 0.0 && before > 0.0 {
            self.volume *= after / before;
        } else {
            *self = Self::default();
        }
    }

    /// The body's colour: what is left of the exact mix `exact` of `held` m³ without the fresh
    /// part. Exactly `exact` when nothing is fresh.
    #[must_use]
    pub fn body_color(&self, held: f64, exact: Vec4) -> Vec4 {
        let rest = held - self.volume;
        if self.volume == 0.0 || rest <= 0.0 {
            return exact;
        }
        let (v, f) = (held / rest, self.volume / rest);
        let mix = |e: f32, c: f32| ((v * f64::from(e) - f * f64::from(c)) as f32).clamp(0.0, 1.0);
        Vec4::new(
            mix(exact.x, self.color.x),
            mix(exact.y, self.color.y),
            mix(exact.z, self.color.z),
            mix(exact.w, self.color.w),
        )
    }

    /// Colours `mesh` (container frame): `body` blended toward the fresh colour by `φ` (see the
    /// module docs), about the entry point carried onto the surface `normal · x = offset`.
    pub(crate) fn paint(
        &self,
        mesh: &mut MeshBuffers,
        body: Vec4,
        held: f64,
        (normal, offset): (Vec3, f64),
    ) {
        if self.volume == 0.0 {
            mesh.colors.fill(body);
            return;
        }
        let r = self.radius;
        let ball = (2.0 / 3.0) * std::f64::consts::PI * r * r * r;
        let strength = (self.volume / ball.min(held)).min(1.0) as f32;
        let lift = offset - f64::from(normal.dot(self.entry));
        let entry = self.entry + normal * lift as f32;
        let inv_r2 = (1.0 / (r * r)) as f32;
        for (color, p) in mesh.colors.iter_mut().zip(&mesh.positions) {
            let phi = strength * (-p.distance_squared(entry) * inv_r2).exp();
            *color = body.lerp(self.color, phi);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_parts_add_up_to_the_exact_mix() {
        let (blue, red) = (Vec4::new(0.0, 0.0, 1.0, 0.5), Vec4::new(1.0, 0.0, 0.0, 0.5));
        let mut plume = Plume::default();
        plume.arrive(3.0, 1.0, red, Vec3::ZERO);
        let exact = blue.lerp(red, 0.25);
        let body = plume.body_color(4.0, exact);
        assert!((body - blue).length() < 1e-6, "{body}");
        plume.mix(1.0, 1.0, 1.0, 4.0);
        assert!((plume.volume - (-1.0f64).exp()).abs() < 1e-15);
        let body = plume.body_color(4.0, exact);
        let sum = body * (4.0 - plume.volume as f32) + red * plume.volume as f32;
        assert!((sum / 4.0 - exact).length() < 1e-6);
    }

    #[test]
    fn nothing_is_fresh_in_an_empty_container_and_a_tiny_rest_is_dropped() {
        let mut plume = Plume::default();
        plume.arrive(0.0, 1.0, Vec4::X, Vec3::ZERO);
        assert_eq!(plume, Plume::default());
        plume.arrive(1.0, 1.0, Vec4::X, Vec3::ZERO);
        plume.mix(25.0, 1.0, 1.0, 2.0);
        assert_eq!(plume, Plume::default());
        assert_eq!(plume.body_color(2.0, Vec4::Y), Vec4::Y);
    }
}
