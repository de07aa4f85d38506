//! The meniscus drawn at the wall: the held body's free surface lifted (a wetting liquid,
//! concave) or lowered (a non-wetting one, convex) near its contact line by the closed-form
//! profile against a flat vertical wall ([`meniscus_height`], whose one home is the readings),
//! then the whole surface moved along its normal so the body still holds its volume
//! ([`shift_to_volume`](super::clip::shift_to_volume)).
//!
//! Each surface vertex takes the height of the profile at its distance from the nearest edge of
//! the surface's boundary (measured across the surface's normal); the contact line itself rises
//! by the profile's rise, along the wall. Where the wall is not parallel to the surface's
//! normal (a cone's side, a tilted cup), the rise is that of a flat wall leaning by the same
//! angle: the profile with the contact angle plus the lean (`θ + β`, `β > 0` for a wall that
//! leans away from the liquid), so a water meniscus flattens out as the wall turns into a floor
//! (at `θ + β ≥ 90°`), and grows to the most a wall allows (`√2 l_c`) on one overhanging the
//! liquid. This is the exact profile only for a straight wall far from corners: in a corner, or
//! where two walls are closer than a few capillary lengths, it takes the nearest wall's profile
//! and so draws the meniscus lower than it is (the volume is kept either way). Round a curved
//! wall of radius `R` the flat-wall profile holds about `l_c/R` less than the flat wall's
//! `l_c² cos θ` per length (a ring at `d` from the wall is shorter by `d/R`), so the drawn
//! middle stands that much higher than [`Container::reading`](crate::Container::reading)'s
//! mark (0.24 mm in a 12.5 mm cylinder of water, 0.013 mm in a 40 mm one: `tests/it/readings.rs`).

use super::clip::Clip;
use crate::container::cavity::Vec64;
use crate::container::{meniscus_height, meniscus_slope};
use crate::error::PourError;
use crate::limits;

/// The meniscus drawn on the held-liquid mesh (`MeshOptions`'s `meniscus` in Python).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Meniscus {
    /// The liquid's capillary length, m (in [`limits::CAPILLARY_LENGTH`]; water
    /// [`WATER_CAPILLARY_LENGTH`](crate::container::WATER_CAPILLARY_LENGTH)).
    pub capillary_length: f64,
    /// The contact angle on the wall, degrees (in [`limits::CONTACT_ANGLE`]): 0 for water on
    /// clean glass, about 140 for mercury.
    pub contact_angle: f64,
}

impl Default for Meniscus {
    /// Water on clean glass, as [`Container::reading`](crate::Container::reading) takes it.
    fn default() -> Self {
        Self {
            capillary_length: crate::container::WATER_CAPILLARY_LENGTH,
            contact_angle: 0.0,
        }
    }
}

impl Meniscus {
    /// Checks both fields.
    ///
    /// # Errors
    /// Either outside its range.
    pub fn validate(&self) -> Result<(), PourError> {
        limits::CAPILLARY_LENGTH.check(self.capillary_length)?;
        limits::CONTACT_ANGLE.check_as("contact_angle", self.contact_angle)?;
        Ok(())
    }

    /// The coarsest surface spacing that draws it, m: a quarter of the capillary length (the
    /// profile falls to a tenth of its rise in about 2.5 of them), and no finer than the
    /// finest spacing the meshes take ([`limits::SURFACE_SPACING`]).
    #[must_use]
    pub fn spacing(&self) -> f64 {
        (0.25 * self.capillary_length).max(limits::SURFACE_SPACING.min)
    }
}

impl Clip<'_> {
    /// Lifts the surface's vertices (the boundary's, the `on_plane` ones, and those from
    /// `interior` on) by the meniscus, along the wall on the boundary and along the surface's
    /// unit normal `up` inside; bends the interior's normal sums in `sums` by its slope. `edges`
    /// are the boundary's directed edges, `walls` the wall normal sums per vertex.
    pub(super) fn lift_meniscus(
        &mut self,
        meniscus: &Meniscus,
        edges: &[(u32, u32)],
        interior: usize,
        sums: &mut [Vec64],
    ) {
        let l = meniscus.capillary_length;
        let theta = meniscus.contact_angle.to_radians();
        let up = self.normal / self.normal.length();
        let across = |d: Vec64| d - up * up.dot(d);
        // Per boundary vertex, the wall's unit outward normal and the lean it gives.
        let lean = |n: Vec64| -> (Vec64, f64) {
            let n = if n.length() > 0.0 { n / n.length() } else { n };
            (n, -(up.dot(n).clamp(-1.0, 1.0)).asin())
        };
        let segments: Vec<(Vec64, Vec64, f64, f64)> = edges
            .iter()
            .map(|&(a, b)| {
                let (pa, pb) = (self.points[a as usize], self.points[b as usize]);
                (pa, pb, lean(sums[a as usize]).1, lean(sums[b as usize]).1)
            })
            .collect();
        let count = self.points.len();
        let mut lifted = self.points.clone();
        for i in 0..count {
            let p = self.points[i];
            if i < interior && !self.on_plane[i] {
                continue;
            }
            if i < interior {
                // On the contact line: up the wall by the rise.
                let (n, beta) = lean(sums[i]);
                let z = meniscus_height(0.0, l, (theta + beta).clamp(0.0, std::f64::consts::PI));
                let along = up - n * up.dot(n);
                let climb = along.dot(up);
                let step = if climb > 0.25 {
                    along * (z / climb)
                } else {
                    up * z
                };
                lifted[i] = p + step;
                continue;
            }
            // Inside: the nearest boundary edge, its lean interpolated along it.
            let mut nearest = (f64::INFINITY, Vec64::ZERO, 0.0);
            for &(a, b, ba, bb) in &segments {
                let d = across(b - a);
                let t = (across(p - a).dot(d) / d.length_squared()).clamp(0.0, 1.0);
                let away = across(p - (a + (b - a) * t));
                let distance = away.length();
                if distance.is_finite() && distance < nearest.0 {
                    nearest = (distance, away, ba + (bb - ba) * t);
                }
            }
            let (distance, away, beta) = nearest;
            if !distance.is_finite() {
                continue;
            }
            let angle = (theta + beta).clamp(0.0, std::f64::consts::PI);
            let z = meniscus_height(distance, l, angle);
            lifted[i] = p + up * z;
            if distance > 0.0 {
                let slope = meniscus_slope(z, l);
                sums[i] = sums[i] - away * (slope / distance);
            }
        }
        self.points = lifted;
    }
}
