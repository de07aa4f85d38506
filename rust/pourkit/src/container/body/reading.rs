//! Readings as a student takes them: graduation marks exact for the cavity's shape, and the
//! volume read at the flat middle of the surface, below a wetting liquid's meniscus (water) or
//! above a non-wetting one's (mercury).
//!
//! Against a wall, liquid climbs (or, not wetting it, dips) in a meniscus whose weight the
//! surface tension along the contact line holds: per length of contact line the meniscus holds
//! the area `l_c² cos θ` above (or below) the flat level, `l_c = √(γ/(ρg))` the capillary length
//! and `θ` the contact angle. This is exact for a flat vertical wall and any `θ` (the vertical
//! force balance on the meniscus: de Gennes, Brochard-Wyart and Quéré, *Capillarity and Wetting
//! Phenomena*, Springer 2004, §2.1). A careful reader reads the flat middle of the surface at
//! eye level; graduations mark the volume under a flat surface. So the reading is the held
//! volume less `P l_c² cos θ`, `P` the contact line's length (the surface's perimeter). In a
//! round container of radius `R` the wall's curvature adds a correction that shrinks with
//! `l_c/R`; `tests/it/readings.rs` measures it against the exact axisymmetric meniscus.
//!
//! The meniscus's shape against a flat vertical wall, which the held-liquid mesher draws
//! ([`meniscus_height`]), is the closed form of the same problem: the surface's height `z` at
//! distance `x` from the wall solves `z'' / (1 + z'²)^(3/2) = z / l_c²`, whose first integral
//! `1 − 1/√(1 + z'²) = z²/(2 l_c²)` gives the rise at the wall, `h = l_c √(2 (1 − sin θ))`, and
//! whose second gives `x / l_c = F(z/l_c) − F(h/l_c)`, `F(y) = arcosh(2/y) − √(4 − y²)` (de
//! Gennes et al., §2.1; Landau & Lifshitz, *Fluid Mechanics*, §61). Its area over the flat
//! level, `∫ z dx = l_c² cos θ`, is the meniscus that [`Container::reading`] takes off.

use glam::Vec3;

use super::Container;
use crate::container::Cavity;
use crate::error::PourError;
use crate::limits;

/// Water's capillary length at 20 °C, m: `√(γ/(ρ g))` with γ = 0.0728 N/m, ρ = 998 kg/m³,
/// g = 9.81 m/s².
pub const WATER_CAPILLARY_LENGTH: f64 = 2.73e-3;
/// The meniscus's height over the flat level, m, at `distance` m (≥ 0) from a flat vertical
/// wall that the liquid meets at `contact_angle` radians (0 wets fully; over π/2 the meniscus
/// dips: the same curve upside down), for `capillary_length` m: the closed form in the module's
/// notes, inverted by bisection on `ln z` to the last bits. At the wall it is the rise
/// `±l_c √(2 (1 − sin θ))`; it decays about as `e^(−x/l_c)`. Zero for a zero capillary length,
/// a right angle, or a non-finite argument.
///
/// ```
/// use pourkit::container::meniscus_height;
/// let l = 2.73e-3;
/// let rise = meniscus_height(0.0, l, 0.0);
/// assert!((rise - l * 2f64.sqrt()).abs() < 1e-15);
/// assert!(meniscus_height(3.0 * l, l, 0.0) < 0.1 * rise);
/// assert_eq!(meniscus_height(0.0, l, std::f64::consts::PI), -rise);
/// ```
#[must_use]
pub fn meniscus_height(distance: f64, capillary_length: f64, contact_angle: f64) -> f64 {
    let (l, x) = (capillary_length, distance.max(0.0));
    let theta = contact_angle.min(std::f64::consts::PI - contact_angle);
    let wall = (2.0 * (1.0 - theta.sin())).max(0.0).sqrt();
    if !(l > 0.0 && wall > 0.0 && l.is_finite() && x.is_finite()) {
        return 0.0;
    }
    let sign = contact_angle.cos().signum();
    if x == 0.0 {
        return sign * l * wall;
    }
    let f = |y: f64| (2.0 / y).acosh() - (4.0 - y * y).max(0.0).sqrt();
    let (at_wall, x) = (f(wall), x / l);
    // F decreases in y: bisect ln y between the wall's and 200 e-folds below it.
    let (mut low, mut high) = (wall.ln() - 200.0, wall.ln());
    for _ in 0..64 {
        let mid = 0.5 * (low + high);
        if f(mid.exp()) - at_wall > x {
            low = mid;
        } else {
            high = mid;
        }
    }
    sign * l * (0.5 * (low + high)).exp()
}

/// The meniscus's slope `dz/dx` where its height is `height` m (from [`meniscus_height`]),
/// away from the wall: `−z √(4 l_c² − z²) / (2 l_c² − z²)` (the first integral).
#[must_use]
pub fn meniscus_slope(height: f64, capillary_length: f64) -> f64 {
    let (z, l2) = (height, capillary_length * capillary_length);
    let slope = -z * (4.0 * l2 - z * z).max(0.0).sqrt() / (2.0 * l2 - z * z);
    if slope.is_finite() { slope } else { 0.0 }
}

/// Most graduation marks one call makes.
pub const MAX_MARKS: u64 = 100_000;

impl Cavity {
    /// Graduation marks every `every` m³, upright: `(volume, height)` for each multiple of
    /// `every` up to the cavity's volume, the height (m, along +Y in the cavity's frame) of the
    /// flat surface holding that volume, exact for the cavity's shape (its volume–level curve,
    /// solved to 1e-13 of the cavity's volume).
    ///
    /// ```
    /// let cup = pourkit::Cavity::cup(0.04, 0.1, 64)?;
    /// let marks = cup.graduations(50e-6)?;
    /// assert_eq!(marks.len(), (cup.volume() / 50e-6) as usize);
    /// assert!(marks.windows(2).all(|m| m[1].1 > m[0].1));
    /// # Ok::<(), pourkit::PourError>(())
    /// ```
    ///
    /// # Errors
    /// `every` outside [`limits::GRADUATION`]; [`PourError::TooLarge`] past [`MAX_MARKS`].
    pub fn graduations(&self, every: f64) -> Result<Vec<(f64, f64)>, PourError> {
        limits::GRADUATION.check(every)?;
        let count = (self.volume() / every).floor();
        if count > MAX_MARKS as f64 {
            return Err(PourError::TooLarge {
                what: "graduation marks",
                asked: count as u64,
                limit: MAX_MARKS,
            });
        }
        let solid = self.solid();
        Ok((1..=count as u64)
            .map(|k| {
                let volume = k as f64 * every;
                (volume, solid.level_for_volume(Vec3::Y, volume).offset)
            })
            .collect())
    }
}

impl Container {
    /// The volume a careful reader reads, m³: the graduation at the flat middle of the surface
    /// (the held volume less the meniscus at the wall, `P l_c² cos θ`; see the module's docs).
    /// `capillary_length` m (water: [`WATER_CAPILLARY_LENGTH`]); `contact_angle_degrees`: 0 for
    /// water on clean glass, about 140 for mercury (a convex meniscus, read at its top: the
    /// reading is then more than the volume).
    ///
    /// # Errors
    /// Either argument outside [`limits::CAPILLARY_LENGTH`] or [`limits::CONTACT_ANGLE`].
    pub fn reading(
        &self,
        capillary_length: f64,
        contact_angle_degrees: f64,
    ) -> Result<f64, PourError> {
        let l = limits::CAPILLARY_LENGTH.check(capillary_length)?;
        let theta = limits::CONTACT_ANGLE
            .check_as("contact_angle", contact_angle_degrees)?
            .to_radians();
        let volume = self.volume();
        if volume <= 0.0 {
            return Ok(0.0);
        }
        let Some(section) = self.cavity.solid().section(self.normal, self.level.offset) else {
            return Ok(volume);
        };
        let meniscus = section.perimeter * l * l * theta.cos();
        Ok((volume - meniscus).clamp(0.0, self.cavity.volume()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_meniscus_profile_holds_what_the_force_balance_says() {
        // ∫ z dx over the profile is l_c² cos θ (the vertical force balance, the reading's
        // correction): the inverted closed form, integrated by Simpson's rule to 40 l_c.
        let l = WATER_CAPILLARY_LENGTH;
        for degrees in [0.0_f64, 20.0, 60.0, 89.0, 120.0, 140.0, 180.0] {
            let theta = degrees.to_radians();
            let n = 40_000;
            let dx = 40.0 * l / f64::from(n);
            let area: f64 = (0..=n)
                .map(|i| {
                    let w = if i == 0 || i == n {
                        1.0
                    } else if i % 2 == 1 {
                        4.0
                    } else {
                        2.0
                    };
                    w * meniscus_height(f64::from(i) * dx, l, theta)
                })
                .sum::<f64>()
                * dx
                / 3.0;
            let want = l * l * theta.cos();
            // (Simpson is slow where the wall meets the surface upright, at θ = 0.)
            assert!(
                (area - want).abs() < 1e-5 * l * l,
                "{degrees}°: {area} vs {want}"
            );
            // And the slope is the derivative of the height.
            let (x, h) = (0.7 * l, 1e-7);
            let z = meniscus_height(x, l, theta);
            let numeric =
                (meniscus_height(x + h, l, theta) - meniscus_height(x - h, l, theta)) / (2.0 * h);
            assert!((meniscus_slope(z, l) - numeric).abs() < 1e-5, "{degrees}°");
        }
        assert_eq!(meniscus_height(0.0, 0.0, 0.0), 0.0);
        assert_eq!(meniscus_height(1e-3, l, f64::NAN), 0.0);
    }
}
