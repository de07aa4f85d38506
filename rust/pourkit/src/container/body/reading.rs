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

use glam::Vec3;

use super::Container;
use crate::container::Cavity;
use crate::error::PourError;
use crate::limits;

/// Water's capillary length at 20 °C, m: `√(γ/(ρ g))` with γ = 0.0728 N/m, ρ = 998 kg/m³,
/// g = 9.81 m/s².
pub const WATER_CAPILLARY_LENGTH: f64 = 2.73e-3;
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
