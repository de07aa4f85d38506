//! `World`: the one owner of all state, and `step(dt)`, the one way it changes in time.

use glam::{Vec3, Vec4};
use rand::SeedableRng;
use slotmap::SlotMap;

use crate::collide::Ground;
use crate::dense::{DenseCloud, Mouth};
use crate::error::{self, PourError};
use crate::handles::TapId;
use crate::ledger::{self, Ledger, Total};
use crate::params::{FallingModel, TapParams, WorldParams};
use crate::spread::{self, WorldRng};
use crate::stream::{Emission, KeyParticle, Segment, Streams};
use crate::tap::Tap;

/// The step length assumed before the first step, s. Any positive value gives the same
/// trajectories (particles are launched consistently with it); 1/60 s is the usual frame.
const NOMINAL_FIRST_STEP: f32 = 1.0 / 60.0;

/// What one step did, for read-outs and benchmarks.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct StepStats {
    /// Key particles in flight after the step.
    pub key_particles: usize,
    /// Segments (unbroken pieces of falling liquid) after the step.
    pub segments: usize,
    /// Dense particles in flight after the step.
    pub dense_particles: usize,
    /// Volume the taps emitted during the step, m³.
    pub emitted: f64,
    /// Volume that reached the ground during the step, m³.
    pub spilled: f64,
}

/// A scene of liquid: taps, falling liquid and the ground, advanced by [`World::step`].
///
/// Every method validates its arguments before it changes anything, so an `Err` leaves the
/// world exactly as it was.
///
/// ```
/// use pourkit::{TapParams, World, WorldParams};
/// let mut world = World::new(WorldParams::default())?;
/// world.add_tap(TapParams::default())?;
/// for _ in 0..60 {
///     world.step(1.0 / 60.0)?;
/// }
/// let ledger = world.ledger();
/// assert!(ledger.falling > 0.0 && ledger.relative_imbalance() < 1e-12);
/// # Ok::<(), pourkit::PourError>(())
/// ```
#[derive(Debug, Clone)]
pub struct World {
    params: WorldParams,
    time: f64,
    /// Length of the step that led to the current state, s (the Verlet history's `h'`).
    last_step: f32,
    taps: SlotMap<TapId, Tap>,
    streams: Streams,
    dense: DenseCloud,
    ground: Ground,
    rng: WorldRng,
    emitted: Total,
    spilled: Total,
}

/// Equal when every part of the state is equal: what the determinism tests compare.
impl PartialEq for World {
    fn eq(&self, other: &Self) -> bool {
        self.params == other.params
            && self.time == other.time
            && self.last_step == other.last_step
            && self.taps.iter().eq(other.taps.iter())
            && self.streams == other.streams
            && self.dense == other.dense
            && self.ground == other.ground
            && self.rng == other.rng
            && self.emitted == other.emitted
            && self.spilled == other.spilled
    }
}

impl World {
    /// An empty world.
    ///
    /// # Errors
    /// Whatever [`WorldParams::validate`] refuses.
    pub fn new(params: WorldParams) -> Result<Self, PourError> {
        params.validate()?;
        Ok(Self {
            time: 0.0,
            last_step: NOMINAL_FIRST_STEP,
            taps: SlotMap::with_key(),
            streams: Streams::default(),
            dense: DenseCloud::default(),
            ground: Ground::new(params.ground_height),
            rng: WorldRng::seed_from_u64(params.seed),
            emitted: Total::default(),
            spilled: Total::default(),
            params,
        })
    }

    /// The parameters the world was made with.
    #[must_use]
    pub fn params(&self) -> &WorldParams {
        &self.params
    }

    /// Simulated time, s.
    #[must_use]
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Adds a tap.
    ///
    /// # Errors
    /// Whatever [`TapParams::validate`] refuses.
    pub fn add_tap(&mut self, params: TapParams) -> Result<TapId, PourError> {
        let tap = Tap::new(params)?;
        Ok(self.taps.insert(tap))
    }

    /// Removes a tap. Its falling liquid falls on; dense volume still waiting in its outlet
    /// leaves as one last, smaller particle, so no volume is lost.
    ///
    /// # Errors
    /// `UnknownTap`.
    pub fn remove_tap(&mut self, id: TapId) -> Result<TapParams, PourError> {
        let tap = self.taps.remove(id).ok_or(PourError::UnknownTap(id))?;
        if tap.outlet.pending > 0.0 {
            let motion = crate::integrate::Motion::launch(
                tap.params().position,
                tap.exit_velocity(),
                self.params.gravity,
                self.last_step,
            );
            self.dense.motions.push(motion);
            self.dense.volumes.push(tap.outlet.pending);
            self.dense.colors.push(tap.params().color);
        }
        Ok(tap.params().clone())
    }

    /// The tap `id`.
    ///
    /// # Errors
    /// `UnknownTap`.
    pub fn tap(&self, id: TapId) -> Result<&Tap, PourError> {
        self.taps.get(id).ok_or(PourError::UnknownTap(id))
    }

    /// Every tap with its id, in a fixed order.
    pub fn taps(&self) -> impl Iterator<Item = (TapId, &Tap)> {
        self.taps.iter()
    }

    fn tap_mut(&mut self, id: TapId) -> Result<&mut Tap, PourError> {
        self.taps.get_mut(id).ok_or(PourError::UnknownTap(id))
    }

    /// Opens or closes a tap. Reopened, it starts a new segment.
    ///
    /// # Errors
    /// `UnknownTap`.
    pub fn set_tap_open(&mut self, id: TapId, open: bool) -> Result<(), PourError> {
        self.tap_mut(id)?.set_open(open);
        Ok(())
    }

    /// Sets a tap's flow rate, m³/s.
    ///
    /// # Errors
    /// `UnknownTap`; a negative or non-finite rate.
    pub fn set_tap_flow_rate(&mut self, id: TapId, flow_rate: f64) -> Result<(), PourError> {
        error::non_negative("flow_rate", flow_rate)?;
        self.tap_mut(id)?.set_flow_rate(flow_rate);
        Ok(())
    }

    /// Advances the world by `dt` seconds: falling liquid moves, liquid that reaches the
    /// ground is spilled, open taps emit.
    ///
    /// # Errors
    /// `dt` not finite, not positive, or too small or large for an f32 step.
    pub fn step(&mut self, dt: f64) -> Result<StepStats, PourError> {
        error::positive("dt", dt)?;
        let h = dt as f32;
        if !(h > 0.0 && h.is_finite()) {
            return Err(PourError::OutOfRange {
                argument: "dt",
                value: dt,
                min: f64::from(f32::MIN_POSITIVE),
                max: f64::from(f32::MAX),
            });
        }
        self.advance(h);
        let spilled = self.land();
        let emitted = self.emit(dt, h);
        self.time += dt;
        self.last_step = h;
        Ok(StepStats {
            key_particles: self.streams.particle_count(),
            segments: self.streams.segments().len(),
            dense_particles: self.dense.len(),
            emitted,
            spilled,
        })
    }

    /// Moves every falling particle by one step of `h`.
    fn advance(&mut self, h: f32) {
        let (g, last, sigma) = (self.params.gravity, self.last_step, self.params.spread);
        let rng = &mut self.rng;
        for p in self.streams.particles_mut() {
            p.motion.advance(g, h, last, spread::kick(rng, sigma, h));
        }
        for m in &mut self.dense.motions {
            m.advance(g, h, last, spread::kick(rng, sigma, h));
        }
    }

    /// Spills what crossed the ground this step; returns the volume spilled.
    fn land(&mut self) -> f64 {
        let ground = &self.ground;
        let mut landed = Vec::new();
        self.streams.remove_where(
            |p| {
                ground
                    .hit_fraction(p.motion.previous, p.motion.position)
                    .is_some()
            },
            &mut landed,
        );
        let dense = self
            .dense
            .remove_where(|m| ground.hit_fraction(m.previous, m.position).is_some());
        let spilled = ledger::sum(landed.iter().map(KeyParticle::volume)) + dense;
        self.spilled.add(spilled);
        spilled
    }

    /// Lets every open tap emit for a frame of `dt`; returns the volume emitted.
    fn emit(&mut self, dt: f64, h: f32) -> f64 {
        let g = self.params.gravity;
        let mut emitted = Total::default();
        for tap in self.taps.values_mut() {
            let p = tap.params();
            if !p.open || p.flow_rate == 0.0 {
                tap.outlet.flowed_last_step = false;
                tap.outlet.segment = None;
                continue;
            }
            let emission = Emission {
                position: p.position,
                velocity: tap.exit_velocity(),
                volume: p.flow_rate * dt,
                color: p.color,
            };
            emitted.add(emission.volume);
            match self.params.model {
                FallingModel::KeyParticles => {
                    let d = self.params.join_distance;
                    self.streams.emit(&mut tap.outlet, &emission, d, g, h);
                }
                FallingModel::DenseParticles => {
                    let mouth = Mouth {
                        axis: p.direction,
                        radius: tap.mouth_radius(),
                    };
                    let vp = self.params.dense_particle_volume();
                    let outlet = &mut tap.outlet;
                    self.dense
                        .emit(outlet, &emission, &mouth, vp, g, h, &mut self.rng);
                }
            }
        }
        let emitted = emitted.value();
        self.emitted.add(emitted);
        emitted
    }

    /// Every segment of key particles, in a fixed order.
    #[must_use]
    pub fn segments(&self) -> &[Segment] {
        self.streams.segments()
    }

    /// Number of key particles in flight.
    #[must_use]
    pub fn key_particle_count(&self) -> usize {
        self.streams.particle_count()
    }

    /// Velocity of a key particle of this world now, m/s.
    #[must_use]
    pub fn key_particle_velocity(&self, particle: &KeyParticle) -> Vec3 {
        particle
            .motion
            .velocity(self.params.gravity, self.last_step)
    }

    /// Number of dense particles in flight.
    #[must_use]
    pub fn dense_particle_count(&self) -> usize {
        self.dense.len()
    }

    /// Positions of the dense particles, m.
    pub fn dense_particle_positions(&self) -> impl ExactSizeIterator<Item = Vec3> + '_ {
        self.dense.motions.iter().map(|m| m.position)
    }

    /// Volumes of the dense particles, m³ (all equal but for a tap's last one).
    #[must_use]
    pub fn dense_particle_volumes(&self) -> &[f64] {
        &self.dense.volumes
    }

    /// Colours of the dense particles, linear RGBA.
    #[must_use]
    pub fn dense_particle_colors(&self) -> &[Vec4] {
        &self.dense.colors
    }

    /// Where the world's liquid is now.
    #[must_use]
    pub fn ledger(&self) -> Ledger {
        let pending = ledger::sum(self.taps.values().map(|t| t.outlet.pending));
        Ledger {
            initial: 0.0,
            emitted: self.emitted.value(),
            held: 0.0,
            falling: self.streams.volume() + self.dense.volume() + pending,
            spilled: self.spilled.value(),
        }
    }
}
