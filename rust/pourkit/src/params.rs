//! Parameters of a world and of a tap: plain structs with `Default`, SI units in each field's
//! doc, and a `validate` that runs before anything is changed.

use glam::{Vec3, Vec4};

use crate::error::{self, PourError};
use crate::mix::{Concentrations, MAX_SPECIES};

/// How falling liquid is represented. Both give the same ledger; they differ in cost and look.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum FallingModel {
    /// The seed's new model: a few key particles per segment, each carrying a volume.
    #[default]
    KeyParticles,
    /// The seed's old model: many particles, each carrying a fixed small volume.
    DenseParticles,
}

/// Parameters of a [`World`](crate::World).
#[derive(Debug, Clone, PartialEq)]
pub struct WorldParams {
    /// Gravity, m/s². Default `(0, -9.81, 0)` (Y up).
    pub gravity: Vec3,
    /// Height of the ground plane, m. Liquid that reaches it is spilled. Default 0.
    pub ground_height: f32,
    /// Which representation falling liquid uses. Default key particles.
    pub model: FallingModel,
    /// D, m: while the newest key particle of a flowing outlet is within this distance of the
    /// outlet it takes the new volume; beyond it a new key particle is made. Default 0.02.
    pub join_distance: f32,
    /// Dense model only: particles per millilitre of liquid. Default 250 (a 30 mL/s tap
    /// falling 0.35 m then keeps about 2000 particles in flight).
    pub particles_per_ml: f64,
    /// Random spread of falling liquid, m/s per √s (velocity diffusion; see
    /// [`spread`](crate::spread)). Default 0: off.
    pub spread: f32,
    /// Seed of the world's random stream (spread, dense-particle jitter). Default 0.
    pub seed: u64,
    /// How held liquid moves in its container (slosh, swirl) and what it weighs.
    pub liquid: LiquidParams,
}

impl Default for WorldParams {
    fn default() -> Self {
        Self {
            gravity: Vec3::new(0.0, -9.81, 0.0),
            ground_height: 0.0,
            model: FallingModel::KeyParticles,
            join_distance: 0.02,
            particles_per_ml: 250.0,
            spread: 0.0,
            seed: 0,
            liquid: LiquidParams::default(),
        }
    }
}

impl WorldParams {
    /// Checks every field.
    ///
    /// # Errors
    /// Non-finite numbers, `join_distance <= 0`, `particles_per_ml <= 0`, `spread < 0`, and
    /// whatever [`LiquidParams::validate`] refuses.
    pub fn validate(&self) -> Result<(), PourError> {
        error::finite_vec("gravity", &self.gravity.to_array())?;
        error::finite("ground_height", f64::from(self.ground_height))?;
        error::positive("join_distance", f64::from(self.join_distance))?;
        error::positive("particles_per_ml", self.particles_per_ml)?;
        error::non_negative("spread", f64::from(self.spread))?;
        self.liquid.validate()
    }

    /// Volume of one dense particle, m³.
    #[must_use]
    pub fn dense_particle_volume(&self) -> f64 {
        1e-6 / self.particles_per_ml
    }
}

/// How held liquid moves inside its container, how arriving liquid spreads through it, and
/// its density (see
/// [`container`](crate::container) for the models).
///
/// The free surface sloshes (its first mode, a damped oscillator per horizontal axis driven by
/// the container's acceleration) and swirls (a paraboloid when the liquid spins with its
/// container). Both are on by default; turn them off for a surface that stays still in the
/// world, as the closed forms of a level in a tilted cavity assume.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LiquidParams {
    /// Whether the free surface sloshes. Default true.
    pub slosh: bool,
    /// Damping ratio ζ of the first sloshing mode, in `[0, 10]`. Default 0.02: above the
    /// laminar boundary-layer estimate for water in a 4 cm cup (≈ 0.005; Stephens, Leonard &
    /// Perry, NASA TN D-1367, 1962), since a contact line and meniscus add most of the damping
    /// in cups. A cup then rings for seconds (amplitude 1/e after 1/(ζω) ≈ 2.4 s at 21 rad/s).
    pub slosh_damping: f64,
    /// Whether liquid spun with its container swirls (spins up, and its surface dips in the
    /// middle). Default true.
    pub swirl: bool,
    /// Time constant of the liquid's spin-up and spin-down toward the container's spin, s
    /// (> 0). Default 10: the Ekman spin-up time h/√(νΩ) (Greenspan & Howard, J. Fluid Mech.
    /// 17, 1963) for 3 cm of water (ν = 1e-6 m²/s) spun at 9 rad/s.
    pub spin_up_time: f64,
    /// Density of the held liquid, kg/m³ (> 0), for the mass and force read-outs. Default
    /// 1000 (water).
    pub density: f64,
    /// Whether liquid that arrives shows where it came in and then spreads through the held
    /// body (see [`plume`](crate::container::plume)); off, the held liquid shows its exact
    /// mix at once. Either way, what it holds and pours is the exact volume-weighted mix.
    /// Default true.
    pub color_spread: bool,
    /// Speed of the mixing, m/s (> 0): the front of arriving liquid spreads at this speed, and
    /// it mixes into the held body with time constant `τ = h / mixing_speed`, `h` the mean
    /// depth (volume over surface area, at least 1 mm). Default 0.02: a cup 8 cm deep mixes in
    /// τ = 4 s, as a pour of water into water looks (chosen by eye; a jet's entrainment
    /// stirs a cup at a few cm/s).
    pub mixing_speed: f64,
}

impl Default for LiquidParams {
    fn default() -> Self {
        Self {
            slosh: true,
            slosh_damping: 0.02,
            swirl: true,
            spin_up_time: 10.0,
            density: 1000.0,
            color_spread: true,
            mixing_speed: 0.02,
        }
    }
}

impl LiquidParams {
    /// Largest damping ratio accepted: far past critical (1), where the surface creeps back.
    pub const MAX_DAMPING: f64 = 10.0;

    /// Checks every field.
    ///
    /// # Errors
    /// `slosh_damping` outside `[0, 10]` or not finite; `spin_up_time`, `density` or
    /// `mixing_speed` not finite and positive.
    pub fn validate(&self) -> Result<(), PourError> {
        let damping = error::finite("slosh_damping", self.slosh_damping)?;
        if !(0.0..=Self::MAX_DAMPING).contains(&damping) {
            return Err(PourError::OutOfRange {
                argument: "slosh_damping",
                value: damping,
                min: 0.0,
                max: Self::MAX_DAMPING,
            });
        }
        error::positive("spin_up_time", self.spin_up_time)?;
        error::positive("density", self.density)?;
        error::positive("mixing_speed", self.mixing_speed)?;
        Ok(())
    }
}

/// Parameters of a tap: a source that emits at a set rate, speed and direction, forever.
#[derive(Debug, Clone, PartialEq)]
pub struct TapParams {
    /// Position of the outlet, m.
    pub position: Vec3,
    /// Direction of the outflow; any non-zero length (it is normalised). Default straight down.
    pub direction: Vec3,
    /// Exit speed, m/s. Default 0.5.
    pub speed: f32,
    /// Flow rate, m³/s. Default 30 mL/s.
    pub flow_rate: f64,
    /// Colour of the liquid, linear RGBA in `[0, 1]`. Default pale blue, alpha 0.5.
    pub color: Vec4,
    /// Concentration of each species of the world in the liquid, amount per m³, by species
    /// index (see [`World::add_species`](crate::World::add_species)). Default none.
    pub species: Concentrations,
    /// Whether it flows. Default true.
    pub open: bool,
}

impl Default for TapParams {
    fn default() -> Self {
        Self {
            position: Vec3::new(0.0, 0.35, 0.0),
            direction: Vec3::NEG_Y,
            speed: 0.5,
            flow_rate: 30e-6,
            color: Vec4::new(0.55, 0.75, 0.95, 0.5),
            species: [0.0; MAX_SPECIES],
            open: true,
        }
    }
}

impl TapParams {
    /// Checks every field.
    ///
    /// # Errors
    /// Non-finite numbers, a zero direction, a negative speed, flow rate or concentration, a
    /// colour outside `[0, 1]`.
    pub fn validate(&self) -> Result<(), PourError> {
        error::finite_vec("position", &self.position.to_array())?;
        unit_direction("direction", self.direction)?;
        error::non_negative("speed", f64::from(self.speed))?;
        error::non_negative("flow_rate", self.flow_rate)?;
        error::unit_interval("color", &self.color.to_array())?;
        concentrations(&self.species)
    }
}

/// Checks species concentrations: finite and not negative.
///
/// # Errors
/// `NotFinite` or `Negative` for `species`.
pub(crate) fn concentrations(species: &Concentrations) -> Result<(), PourError> {
    for &c in species {
        error::non_negative("species", c)?;
    }
    Ok(())
}

/// `value` scaled to unit length; scaling by the largest component first keeps tiny and huge
/// (but finite) vectors from under- or overflowing.
///
/// # Errors
/// A non-finite component or a zero vector.
pub(crate) fn unit_direction(argument: &'static str, value: Vec3) -> Result<Vec3, PourError> {
    error::finite_vec(argument, &value.to_array())?;
    let largest = value.abs().max_element();
    (value / largest)
        .try_normalize()
        .filter(|_| largest > 0.0)
        .ok_or(PourError::ZeroVector {
            argument,
            value: value.to_array(),
        })
}
