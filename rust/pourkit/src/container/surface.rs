//! The free surface of held liquid: a plane tilted by the slosh, bent into a paraboloid by the
//! swirl.
//!
//! **Swirl.** Liquid turning rigidly at `Ω` stands under the paraboloid `z = Ω² r²/(2g) + z₀`
//! (Newton's bucket): at the wall of a cylinder of radius `R` it is `Ω² R²/(4g)` above the still
//! level and on the axis as far below it, since the paraboloid's mean over the disc is the still
//! level. The liquid's spin about the container's axis (its Y axis, through the cavity's
//! centroid) relaxes toward the container's own spin with a time constant `τ`, exactly for the
//! step's constant spin: `Ω ← Ω_c + (Ω − Ω_c) e^{−dt/τ}` (Ekman spin-up, linearised; Greenspan &
//! Howard, J. Fluid Mech. 17, 1963). Liquid that arrives brings no spin, so it slows the rest in
//! proportion to its volume (angular momentum kept).
//!
//! The paraboloid is bent about the surface's normal, centred on the centroid of the surface's
//! plane section ([`Solid::section`](super::Solid::section)), by `(Ω²/2g)(r² − c)`, `r` the
//! distance from that centre in the plane and `c` the section's mean `r²`: so it is 0 on
//! average over the section and the volume under it is the plane's, exactly where the walls
//! are upright near the surface (a cylinder: `c = R²/2`, the closed form above), and to first
//! order elsewhere. The liquid mesh then shifts its surface so that its volume is exact. A
//! container tipped past 60° fades the bend out (gone at 75.5°): its spin no longer turns the
//! liquid about a vertical axis.

use glam::Vec3;

use super::cavity::Widen;
use super::section::Section;

/// Below this rise at the wall, m, the swirl's bend is not drawn or poured (0.1 µm).
const NEGLIGIBLE_RISE: f64 = 1e-7;
/// `normal · axis` at and above which the bend is whole, and below which it fades out, to 0 at
/// half this (the axis tipped 60° and 75.5° from the normal).
const UPRIGHT: f64 = 0.5;

/// A swirl's bend of the free surface: the paraboloid `(curvature/2)(r² − mean_square_radius)`
/// along the surface's normal, `r` the distance from the axis through `centre`.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Paraboloid {
    /// Where the axis meets the surface's plane, container frame, m.
    pub centre: Vec3,
    /// `Ω²/g`, 1/m: twice the paraboloid's height per square metre of `r²`.
    pub curvature: f64,
    /// The mean of `r²` over the free surface, m²: the rise is 0 on average.
    pub mean_square_radius: f64,
}

impl Paraboloid {
    /// Height of the bent surface above its plane (along `normal`, unit) at the point `p`
    /// (container frame), m: negative near the axis.
    #[must_use]
    pub fn rise(&self, normal: Vec3, p: Vec3) -> f64 {
        let d = (p - self.centre).widen();
        let along = normal.widen().dot(d);
        let r2 = d.length_squared() - along * along;
        0.5 * self.curvature * (r2 - self.mean_square_radius)
    }
}

/// The free surface of a container's liquid, in its frame: the held volume lies under the plane
/// `normal · x = offset` (exactly), and the surface drawn and poured over is that plane raised
/// by the swirl's [`Paraboloid`], if any.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Surface {
    /// The plane's unit normal, container frame: world up tilted by the slosh.
    pub normal: Vec3,
    /// The plane's offset along `normal`, m.
    pub offset: f64,
    /// Area of the plane's cross-section of the cavity, m².
    pub area: f64,
    /// The swirl's bend, when the liquid spins enough to show it.
    pub swirl: Option<Paraboloid>,
}

impl Surface {
    /// A plane surface.
    #[must_use]
    pub fn flat(normal: Vec3, offset: f64, area: f64) -> Self {
        Self {
            normal,
            offset,
            area,
            swirl: None,
        }
    }

    /// How far the surface stands above its plane at `p` (container frame), m.
    #[must_use]
    pub fn rise_at(&self, p: Vec3) -> f64 {
        self.swirl.map_or(0.0, |b| b.rise(self.normal, p))
    }

    /// The plane bent by a liquid spinning at `spin` rad/s under gravity `g`, the container's
    /// axis being `axis` (unit, container frame), over the plane's cross-section `section`.
    /// `None` where the bend is negligible or the axis lies too far from the normal.
    pub(crate) fn bend(
        &self,
        spin: f64,
        g: f64,
        axis: Vec3,
        section: &Section,
    ) -> Option<Paraboloid> {
        let curvature = spin * spin / g * self.upright(axis);
        let rise = 0.5 * curvature * section.mean_square_radius;
        (rise >= NEGLIGIBLE_RISE && rise.is_finite() && g > 0.0).then_some(Paraboloid {
            centre: section.centroid,
            curvature,
            mean_square_radius: section.mean_square_radius,
        })
    }

    /// Whether a liquid spinning at `spin` would bend this surface visibly, judged from its
    /// area alone (a disc's mean `r²`, `A/2π`), before its section is measured.
    pub(crate) fn may_bend(&self, spin: f64, g: f64, axis: Vec3) -> bool {
        let curvature = spin * spin / g * self.upright(axis);
        0.5 * curvature * self.area / std::f64::consts::TAU >= 0.5 * NEGLIGIBLE_RISE
    }

    /// 1 while `axis` is within 60° of the normal, fading to 0 at 75.5°.
    fn upright(&self, axis: Vec3) -> f64 {
        let cosine = self.normal.widen().dot(axis.widen());
        ((cosine - 0.5 * UPRIGHT) / (0.5 * UPRIGHT)).clamp(0.0, 1.0)
    }
}

/// The liquid's spin after a step of `dt` in which its container turned at `container_spin`
/// (rad/s, about its axis), relaxing with time constant `tau`: exact for the step's constant
/// spin.
pub(crate) fn spin_up(spin: f64, container_spin: f64, dt: f64, tau: f64) -> f64 {
    container_spin + (spin - container_spin) * (-dt / tau).exp()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spin_up_is_the_same_in_one_step_or_many() {
        let (tau, target) = (2.0, 6.0);
        let once = spin_up(0.0, target, 3.0, tau);
        let mut many = 0.0;
        for _ in 0..432 {
            many = spin_up(many, target, 3.0 / 432.0, tau);
        }
        assert!((once - many).abs() < 1e-12, "{once} vs {many}");
        assert!((once - target * (1.0 - (-1.5_f64).exp())).abs() < 1e-12);
    }

    #[test]
    fn the_bend_of_a_disc_rises_at_the_wall_as_much_as_it_dips_on_the_axis() {
        let (r, spin, g) = (0.04_f64, 6.0_f64, 9.81_f64);
        let surface = Surface::flat(Vec3::Y, 0.05, std::f64::consts::PI * r * r);
        let section = Section {
            area: surface.area,
            centroid: Vec3::new(0.0, 0.05, 0.0),
            mean_square_radius: 0.5 * r * r,
            perimeter: std::f64::consts::TAU * r,
        };
        assert!(surface.may_bend(spin, g, Vec3::Y));
        let bend = surface.bend(spin, g, Vec3::Y, &section).expect("spinning");
        let want = spin * spin * r * r / (4.0 * g);
        let dip = -bend.rise(Vec3::Y, bend.centre);
        let wall = bend.rise(Vec3::Y, Vec3::new(r as f32, 0.05, 0.0));
        assert!((dip / want - 1.0).abs() < 1e-6 && (wall / want - 1.0).abs() < 1e-6);
        assert!(surface.bend(1e-3, g, Vec3::Y, &section).is_none());
        assert!(!surface.may_bend(1e-3, g, Vec3::Y));
        assert!(surface.bend(spin, g, Vec3::X, &section).is_none());
    }
}
