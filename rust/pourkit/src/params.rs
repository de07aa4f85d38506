//! Parameters of a world and of a tap: plain structs with `Default`, SI units in each field's
//! doc, and a `validate` that runs before anything is changed.

use glam::{DVec3, Vec3, Vec4};

use crate::error::{self, PourError};
use crate::limits;
use crate::mix::{Concentrations, MAX_SPECIES};

/// How falling liquid is represented. Both give the same ledger; they differ in cost and look.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
pub enum FallingModel {
    /// The seed's new model: a few key particles per segment, each carrying a volume.
    #[default]
    KeyParticles,
    /// The seed's old model: many particles, each carrying a fixed small volume.
    DenseParticles,
}

/// How key particles hand their volume over where a stream lands (key-particle model only).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
pub enum Delivery {
    /// The volume lies along the stream between key particles; what crosses a surface in a
    /// step is the part of the stream that crossed it (the stream is cut there), so it arrives
    /// as a flux.
    #[default]
    Continuous,
    /// The seed's: a key particle hands over its whole volume when it lands.
    Lumped,
}

/// Parameters of a [`World`](crate::World).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct WorldParams {
    /// Gravity, m/s². Default `(0, -9.81, 0)` (Y up).
    pub gravity: Vec3,
    /// Where the world's positions are measured from, absolute, m (see
    /// [`World::origin`](crate::World::origin)): `Some` fixes it; `None` (the default) lets the
    /// first tap or container placed fix it, at its absolute position rounded to whole metres
    /// (at zero for one within [`NEAR_ZERO`](crate::origin::NEAR_ZERO) m of zero).
    pub origin: Option<DVec3>,
    /// Height of the ground plane, m, absolute (like the origin, not relative to it). Liquid
    /// that reaches it is spilled. Default 0.
    pub ground_height: f32,
    /// Which representation falling liquid uses. Default key particles.
    pub model: FallingModel,
    /// D, m: while the newest key particle of a flowing outlet is within this distance of the
    /// outlet it takes the new volume; beyond it a new key particle is made. Default 0.02.
    pub join_distance: f32,
    /// Key-particle model: how a landing stream hands its volume over. Default continuous.
    pub delivery: Delivery,
    /// Dense model only: particles per millilitre of liquid. Default 250 (a 30 mL/s tap
    /// falling 0.35 m then keeps about 2000 particles in flight).
    pub particles_per_ml: f64,
    /// Random spread of falling liquid, m/s per √s (velocity diffusion; see
    /// [`spread`](crate::spread)). Default 0: off.
    pub spread: f32,
    /// Seed of the world's random stream (spread, dense-particle jitter, splashes). Default 0.
    pub seed: u64,
    /// How held liquid moves in its container (slosh, swirl) and what it weighs.
    pub liquid: LiquidParams,
    /// Droplets thrown up where falling liquid lands fast. Default on.
    pub splash: SplashParams,
    /// Falling segments no longer fed by an outlet breaking into drops. Default on.
    pub break_up: BreakUpParams,
    /// Most particles in flight (dense particles, key particles and splash droplets
    /// together), in `[1, MAX_PARTICLES]`. Default [`MAX_PARTICLES`](limits::MAX_PARTICLES)
    /// (a million). At the budget no step fails and the ledger stays exact: an outlet makes
    /// no particle the budget has no room for, and the liquid waits in the outlet (on the
    /// ledger as falling, as a dense particle's part already does) until it has; a flowing
    /// segment's newest stretch takes the new liquid instead of a new key particle; an
    /// impact throws no droplet. Not a Python keyword.
    pub max_particles: usize,
}

impl Default for WorldParams {
    fn default() -> Self {
        Self {
            gravity: Vec3::new(0.0, -9.81, 0.0),
            origin: None,
            ground_height: 0.0,
            model: FallingModel::KeyParticles,
            join_distance: 0.02,
            delivery: Delivery::Continuous,
            particles_per_ml: 250.0,
            spread: 0.0,
            seed: 0,
            liquid: LiquidParams::default(),
            splash: SplashParams::default(),
            break_up: BreakUpParams::default(),
            max_particles: limits::MAX_PARTICLES,
        }
    }
}

impl WorldParams {
    /// Checks every field.
    ///
    /// # Errors
    /// Non-finite numbers; numbers outside their [`limits`] (the length of `gravity` for it);
    /// `max_particles` outside `[1, MAX_PARTICLES]`; what [`LiquidParams::validate`],
    /// [`SplashParams::validate`] and [`BreakUpParams::validate`] refuse.
    pub fn validate(&self) -> Result<(), PourError> {
        error::finite_vec("gravity", &self.gravity.to_array())?;
        if let Some(origin) = self.origin {
            limits::POSITION.check_point("origin", origin)?;
        }
        let g = self.gravity.to_array().map(f64::from);
        limits::GRAVITY.check((g[0] * g[0] + g[1] * g[1] + g[2] * g[2]).sqrt())?;
        limits::GROUND_HEIGHT.check32(self.ground_height)?;
        limits::JOIN_DISTANCE.check32(self.join_distance)?;
        limits::PARTICLES_PER_ML.check(self.particles_per_ml)?;
        limits::SPREAD.check32(self.spread)?;
        let budget = self.max_particles;
        if !(1..=limits::MAX_PARTICLES).contains(&budget) {
            return Err(PourError::OutOfRange {
                argument: "max_particles",
                value: budget as f64,
                min: 1.0,
                max: limits::MAX_PARTICLES as f64,
            });
        }
        self.liquid.validate()?;
        self.splash.validate()?;
        self.break_up.validate()?;
        Ok(())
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
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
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
    pub const MAX_DAMPING: f64 = limits::SLOSH_DAMPING.max;

    /// The defaults with slosh and swirl off: the surface stays level in the world.
    #[must_use]
    pub fn still() -> Self {
        Self {
            slosh: false,
            swirl: false,
            ..Self::default()
        }
    }

    /// Checks every field.
    ///
    /// # Errors
    /// `slosh_damping`, `spin_up_time`, `density` or `mixing_speed` not finite or outside
    /// its [`limits`].
    pub fn validate(&self) -> Result<(), PourError> {
        limits::SLOSH_DAMPING.check(self.slosh_damping)?;
        limits::SPIN_UP_TIME.check(self.spin_up_time)?;
        limits::DENSITY.check(self.density)?;
        limits::MIXING_SPEED.check(self.mixing_speed)?;
        Ok(())
    }
}

/// Parameters of a tap: a source that emits at a set rate, speed and direction, forever.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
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
    /// Non-finite numbers, a zero direction, a speed, flow rate or concentration outside its
    /// [`limits`], a colour outside `[0, 1]`.
    pub fn validate(&self) -> Result<(), PourError> {
        error::finite_vec("position", &self.position.to_array())?;
        unit_direction("direction", self.direction)?;
        limits::SPEED.check32(self.speed)?;
        limits::FLOW_RATE.check(self.flow_rate)?;
        error::unit_interval("color", &self.color.to_array())?;
        concentrations(&self.species)
    }
}

/// Checks species concentrations: finite and in [`limits::CONCENTRATION`].
///
/// # Errors
/// `NotFinite` or `OutOfRange` for `species`.
pub(crate) fn concentrations(species: &Concentrations) -> Result<(), PourError> {
    for &c in species {
        limits::CONCENTRATION.check(c)?;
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

/// Splashes: where falling liquid moves into held liquid or the ground faster than
/// `threshold_speed`, a few droplets leave the impact point, carrying `volume_fraction` of what
/// landed, and fall back like any falling liquid ([`World::droplets`](crate::World::droplets)).
///
/// A key particle of volume `V` landing at speed `u` throws `n = f V u / (v_d u_s)` droplets
/// (`f` = `volume_fraction`, `v_d` = `droplet_volume`, `u_s` = `threshold_speed`), rounded up
/// or down at random so that the mean is right, at most `max_droplets`; none when `n` rounds to
/// 0. A dense particle landing that fast is thrown back up whole with probability `f`. The
/// README's model section says why.
///
/// Error names are the Python keywords: `splash_` and the field.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SplashParams {
    /// Whether landing liquid splashes. Default true.
    pub enabled: bool,
    /// Impact speed above which landing liquid splashes, m/s: the speed at which it moves into
    /// the surface (down, relative to the held liquid or the ground). Default 1.
    pub threshold_speed: f32,
    /// Fraction of a splashing impact's volume that the droplets carry, in `[0, 0.5]`; the rest
    /// joins as before. Default 0.03.
    pub volume_fraction: f64,
    /// Volume of one droplet thrown at the threshold speed, m³; faster impacts throw droplets
    /// smaller in proportion to `threshold_speed / speed`, so more of them. Default 5e-8 (50 µL:
    /// a drop of 2.3 mm radius; 19 µL, 1.7 mm, at the 2.6 m/s of a 35 cm fall).
    pub droplet_volume: f64,
    /// Most droplets one impact throws, in `[1, 64]`. Default 4.
    pub max_droplets: u32,
    /// Mean droplet speed over the impact speed, in `[0, 2]`; each droplet's is drawn from half
    /// to one and a half times it. Default 0.3.
    pub speed_fraction: f32,
    /// Widest droplet direction: horizontal over vertical speed, the tangent of the cone's
    /// half-angle (around up), in `[0, 10]`. Default 0.6 (31°).
    pub cone_slope: f32,
}

impl Default for SplashParams {
    fn default() -> Self {
        Self {
            enabled: true,
            threshold_speed: 1.0,
            volume_fraction: 0.03,
            droplet_volume: 5e-8,
            max_droplets: 4,
            speed_fraction: 0.3,
            cone_slope: 0.6,
        }
    }
}

impl SplashParams {
    /// The defaults, turned off: no impact splashes.
    #[must_use]
    pub fn off() -> Self {
        Self {
            enabled: false,
            ..Self::default()
        }
    }

    /// Checks every field, also when disabled.
    ///
    /// # Errors
    /// Non-finite numbers and numbers outside their [`limits`].
    pub fn validate(&self) -> Result<(), PourError> {
        limits::SPLASH_THRESHOLD_SPEED.check32(self.threshold_speed)?;
        limits::SPLASH_VOLUME_FRACTION.check(self.volume_fraction)?;
        limits::SPLASH_DROPLET_VOLUME.check(self.droplet_volume)?;
        limits::SPLASH_MAX_DROPLETS.check_count(self.max_droplets)?;
        limits::SPLASH_SPEED_FRACTION.check32(self.speed_fraction)?;
        limits::SPLASH_CONE_SLOPE.check32(self.cone_slope)?;
        Ok(())
    }
}

/// Break-up: a falling segment that no outlet feeds any more breaks between two neighbouring key
/// particles `a`, `b` at distance `d` wherever the thread of liquid between them is longer than
/// `length` times its radius `r = sqrt((V_a + V_b) / (2π d))`; volume only moves between
/// segments.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct BreakUpParams {
    /// Whether unfed segments break into drops. Default true.
    pub enabled: bool,
    /// Break-up length over the thread's radius, in `[1, 1000]`. Default 9.02: the wavelength
    /// of Rayleigh–Plateau's fastest-growing disturbance of an inviscid thread, `2π / 0.697`.
    /// (Python keyword: `break_up_length`.)
    pub length: f32,
}

impl Default for BreakUpParams {
    fn default() -> Self {
        Self {
            enabled: true,
            length: 9.02,
        }
    }
}

impl BreakUpParams {
    /// The defaults, turned off: no segment breaks.
    #[must_use]
    pub fn off() -> Self {
        Self {
            enabled: false,
            ..Self::default()
        }
    }

    /// Checks every field.
    ///
    /// # Errors
    /// A non-finite `length` or one outside `[1, 1000]`.
    pub fn validate(&self) -> Result<(), PourError> {
        limits::BREAK_UP_LENGTH.check32(self.length)?;
        Ok(())
    }
}
