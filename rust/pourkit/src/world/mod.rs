//! `World`: the one owner of all state, and `step(dt)`, the one way it changes in time.

use std::borrow::Cow;

use glam::{DVec3, Quat, Vec3, Vec4};
use rand::SeedableRng;
use slotmap::SlotMap;

use crate::collide::{Broadphase, Ground};
use crate::container::{Container, ContainerParams};
use crate::dense::DenseCloud;
use crate::error::{self, PourError};
use crate::events::{Journal, Sink, Source};
use crate::handles::{ContainerId, SegmentId, TapId};
use crate::ledger::{self, Ledger, Total};
use crate::mix::{Composition, Concentrations};
use crate::origin::Origin;
use crate::params::{FallingModel, TapParams, WorldParams};
use crate::pose::Pose;
use crate::species::{Account, Registry};
use crate::spread::WorldRng;
use crate::stream::{Emission, KeyParticle, Segment, Streams};
use crate::tap::Tap;

mod events;
mod finite;
mod pipeline;
mod save;
mod species;
pub use save::FORMAT_VERSION;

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
    /// Volume that joined liquid held in containers during the step, m³.
    pub caught: f64,
    /// Volume that left containers over their lips during the step, m³.
    pub poured: f64,
    /// Splash droplets in flight after the step.
    pub droplets: usize,
    /// Impacts that threw droplets during the step.
    pub splashes: usize,
    /// Volume the splashes of the step threw, m³.
    pub splashed: f64,
    /// Breaks of unfed segments into drops during the step (each adds a segment).
    pub break_ups: usize,
    /// Events recorded during the step: the last this many of
    /// [`events_since`](World::events_since).
    pub events: usize,
}

impl StepStats {
    /// This step's stats followed by `next`'s: volumes and events added, counts as after `next`.
    #[must_use]
    pub fn then(self, next: Self) -> Self {
        let Self {
            key_particles,
            segments,
            dense_particles,
            emitted,
            spilled,
            caught,
            poured,
            droplets,
            splashes,
            splashed,
            break_ups,
            events,
        } = next;
        Self {
            key_particles,
            segments,
            dense_particles,
            emitted: self.emitted + emitted,
            spilled: self.spilled + spilled,
            caught: self.caught + caught,
            poured: self.poured + poured,
            droplets,
            splashes: self.splashes + splashes,
            splashed: self.splashed + splashed,
            break_ups: self.break_ups + break_ups,
            events: self.events + events,
        }
    }
}

/// A scene of liquid: taps, containers, falling liquid and the ground, advanced by
/// [`World::step`].
///
/// Every method validates its arguments before it changes anything, so an `Err` leaves the
/// world exactly as it was.
///
/// Positions: every f32 position a world takes or gives (tap and container parameters, poses,
/// particles, meshes, outlets) is *local*, relative to the world's [`origin`](Self::origin);
/// every f64 position ([`add_tap_at`](Self::add_tap_at),
/// [`add_container_at`](Self::add_container_at), the rows of
/// [`feed_container_track`](Self::feed_container_track), [`to_local`](Self::to_local)'s
/// argument, [`to_absolute`](Self::to_absolute)'s result) is *absolute*. A lab near zero has
/// its origin at zero, where the two are the same numbers; a lab 10 km away placed through the
/// f64 calls gets an origin beside it and computes exactly as one at zero would.
///
/// ```
/// use std::sync::Arc;
/// use pourkit::glam::{DVec3, Quat};
/// use pourkit::{Cavity, ContainerParams, TapParams, World, WorldParams};
/// let mut world = World::new(WorldParams { ground_height: -1.0, ..Default::default() })?;
/// let lab = DVec3::new(10_000.0, 0.0, 2_500.0);             // 10 km out
/// world.add_tap_at(lab + DVec3::new(0.0, 0.35, 0.0), TapParams::default())?;
/// let cup = ContainerParams::new(Arc::new(Cavity::cup(0.04, 0.1, 64)?));
/// let cup = world.add_container_at(lab + DVec3::new(0.0, 0.05, 0.0), cup)?;
/// assert_eq!(world.origin(), lab);                            // fixed by the first placement
/// let shaken = world.to_local(lab + DVec3::new(0.01, 0.05, 0.0));
/// world.set_container_pose(cup, shaken, Quat::IDENTITY)?;
/// world.step(1.0 / 60.0)?;
/// let at = world.to_absolute(world.container(cup)?.pose().position);
/// assert!((at - (lab + DVec3::new(0.01, 0.05, 0.0))).length() < 1e-6);
/// # Ok::<(), pourkit::PourError>(())
/// ```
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
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct World {
    params: WorldParams,
    /// Simulated time, s: the compensated sum of every step's `dt`, so it is their sum to one
    /// rounding however many steps are taken.
    time: Total,
    /// Length of the step that led to the current state, s (the Verlet history's `h'`).
    last_step: f32,
    taps: SlotMap<TapId, Tap>,
    containers: SlotMap<ContainerId, Container>,
    /// Which containers each path may meet, kept from step to step (a cache: not compared,
    /// not saved).
    #[serde(skip)]
    broadphase: Broadphase,
    streams: Streams,
    dense: DenseCloud,
    /// Where local positions are measured from (absolute, f64).
    origin: Origin,
    /// The ground, at its height relative to the origin.
    ground: Ground,
    rng: WorldRng,
    initial: Total,
    emitted: Total,
    spilled: Total,
    species: Registry,
    /// Transfers, events and marks.
    journal: Journal,
}

/// Equal when every part of the state is equal: what the determinism tests compare. Every
/// field is named, so a new one cannot be left out unseen.
impl PartialEq for World {
    fn eq(&self, other: &Self) -> bool {
        let Self {
            params,
            time,
            last_step,
            taps,
            containers,
            // A cache: which containers each path may meet, rebuilt from the poses.
            broadphase: _,
            streams,
            dense,
            origin,
            ground,
            rng,
            initial,
            emitted,
            spilled,
            species,
            journal,
        } = self;
        *params == other.params
            && *time == other.time
            && *last_step == other.last_step
            && taps.iter().eq(other.taps.iter())
            && containers.iter().eq(other.containers.iter())
            && *streams == other.streams
            && *dense == other.dense
            && *origin == other.origin
            && *ground == other.ground
            && *rng == other.rng
            && *initial == other.initial
            && *emitted == other.emitted
            && *spilled == other.spilled
            && *species == other.species
            && *journal == other.journal
    }
}

impl World {
    /// An empty world.
    ///
    /// # Errors
    /// Whatever [`WorldParams::validate`] refuses.
    pub fn new(params: WorldParams) -> Result<Self, PourError> {
        params.validate()?;
        let origin = Origin::new(params.origin);
        Ok(Self {
            time: Total::default(),
            last_step: NOMINAL_FIRST_STEP,
            taps: SlotMap::with_key(),
            containers: SlotMap::with_key(),
            broadphase: Broadphase::default(),
            streams: Streams::default(),
            dense: DenseCloud::default(),
            origin,
            ground: Ground::new(local_ground(params.ground_height, origin)),
            rng: WorldRng::seed_from_u64(params.seed),
            initial: Total::default(),
            emitted: Total::default(),
            spilled: Total::default(),
            species: Registry::default(),
            journal: Journal::default(),
            params,
        })
    }

    /// The parameters the world was made with.
    #[must_use]
    pub fn params(&self) -> &WorldParams {
        &self.params
    }

    /// Simulated time, s: the sum of every step's `dt`, kept compensated (Neumaier), so it
    /// is exact to one rounding of the total after any number of steps and every step (at
    /// least [`limits::DT`](crate::limits::DT)`.min`) moves it on.
    #[must_use]
    pub fn time(&self) -> f64 {
        self.time.value()
    }

    /// Adds a tap, its position local (relative to the [`origin`](Self::origin); the first
    /// placement fixes an origin not yet fixed at zero).
    ///
    /// # Errors
    /// Whatever [`TapParams::validate`] refuses; `UnknownSpecies` for a concentration of a
    /// species not registered.
    pub fn add_tap(&mut self, params: TapParams) -> Result<TapId, PourError> {
        let origin = self.origin.chosen_for(DVec3::ZERO);
        self.add_tap_in(origin, params)
    }

    /// Adds a tap at the absolute `position` (m; `params.position` is not used). The first
    /// placement fixes an origin not yet fixed (see [`WorldParams::origin`]).
    ///
    /// # Errors
    /// As [`add_tap`](Self::add_tap); a coordinate not finite is `NotFinite`, one outside
    /// [`limits::POSITION`](crate::limits::POSITION) `OutOfRange`.
    pub fn add_tap_at(&mut self, position: DVec3, params: TapParams) -> Result<TapId, PourError> {
        crate::limits::POSITION.check_point("position", position)?;
        let origin = self.origin.chosen_for(position);
        let position = origin.to_local(position);
        self.add_tap_in(origin, TapParams { position, ..params })
    }

    fn add_tap_in(&mut self, origin: Origin, params: TapParams) -> Result<TapId, PourError> {
        self.species.check(&params.species)?;
        let tap = Tap::new(params)?;
        self.fix_origin(origin);
        let open = tap.params().open;
        let id = self.taps.insert(tap);
        self.journal.tap(self.time(), id, (false, open));
        Ok(id)
    }

    /// The world's origin, absolute, m: what every local (f32) position is relative to. Zero
    /// until fixed (by [`WorldParams::origin`] or the first placement), and then for good.
    #[must_use]
    pub fn origin(&self) -> DVec3 {
        self.origin.at()
    }

    /// The absolute position `absolute` (m) as a local one: relative to the origin, subtracted
    /// in f64 and then rounded to f32. What to give [`set_container_pose`](Self::set_container_pose)
    /// and the like for an absolute pose.
    #[must_use]
    pub fn to_local(&self, absolute: DVec3) -> Vec3 {
        self.origin.to_local(absolute)
    }

    /// A local position (any the world gives: poses, particles, mesh vertices), absolute, m.
    /// With the origin at zero, the position widened bit for bit.
    #[must_use]
    pub fn to_absolute(&self, local: Vec3) -> DVec3 {
        self.origin.to_absolute(local)
    }

    /// `absolute` (m) as a local position, checked first: what the bindings give
    /// [`set_container_pose`](Self::set_container_pose) and the like.
    ///
    /// # Errors
    /// [`PourError::NotFinite`] or [`PourError::OutOfRange`] naming `argument` for a coordinate
    /// outside [`limits::POSITION`](crate::limits::POSITION).
    pub fn checked_local(
        &self,
        argument: &'static str,
        absolute: DVec3,
    ) -> Result<Vec3, PourError> {
        crate::limits::POSITION.check_point(argument, absolute)?;
        Ok(self.to_local(absolute))
    }

    /// A local height (e.g. [`Container::level_height`]), absolute, m.
    #[must_use]
    pub fn height_to_absolute(&self, local: f64) -> f64 {
        self.origin.height_to_absolute(local)
    }

    /// The ground's height relative to the origin, m (where local positions are spilled).
    #[must_use]
    pub fn ground_height(&self) -> f32 {
        local_ground(self.params.ground_height, self.origin)
    }

    /// Fixes the origin (the first placement's; later ones pass it unchanged) and the ground
    /// relative to it.
    fn fix_origin(&mut self, origin: Origin) {
        if origin != self.origin {
            self.origin = origin;
            self.ground = Ground::new(local_ground(self.params.ground_height, origin));
        }
    }

    /// Removes a tap. Its falling liquid falls on; volume still waiting in its outlet (dense
    /// volume less than a particle, or what the particle budget held back) leaves as one last
    /// particle (a dense particle, or in the key-particle model a droplet), so no volume is
    /// lost.
    ///
    /// # Errors
    /// `UnknownTap`.
    pub fn remove_tap(&mut self, id: TapId) -> Result<TapParams, PourError> {
        let tap = self.taps.remove(id).ok_or(PourError::UnknownTap(id))?;
        if tap.outlet.pending > 0.0 {
            let emission = Emission {
                position: tap.params().position,
                velocity: tap.exit_velocity(),
                volume: tap.outlet.pending,
                composition: tap.outlet.pending_composition,
                source: None,
                from: Source::Tap(id),
                age: 0.0,
                span: self.last_step,
            };
            let (g, h) = (self.params.gravity, self.last_step);
            match self.params.model {
                FallingModel::DenseParticles => {
                    self.dense.release(tap.outlet.pending, &emission, g, h);
                }
                FallingModel::KeyParticles => {
                    self.streams.release(&emission, (g, h, self.time.value()));
                }
            }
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

    /// Opens or closes a tap. Reopened, it starts a new segment. A change is an event
    /// ([`EventKind::TapOpened`](crate::EventKind), `TapClosed`).
    ///
    /// # Errors
    /// `UnknownTap`.
    pub fn set_tap_open(&mut self, id: TapId, open: bool) -> Result<(), PourError> {
        let tap = self.tap_mut(id)?;
        let was = tap.params().open;
        tap.set_open(open);
        self.journal.tap(self.time(), id, (was, open));
        Ok(())
    }

    /// Sets a tap's flow rate, m³/s.
    ///
    /// # Errors
    /// `UnknownTap`; a rate that is not finite or outside [`limits::FLOW_RATE`](crate::limits::FLOW_RATE).
    pub fn set_tap_flow_rate(&mut self, id: TapId, flow_rate: f64) -> Result<(), PourError> {
        crate::limits::FLOW_RATE.check(flow_rate)?;
        self.tap_mut(id)?.set_flow_rate(flow_rate);
        Ok(())
    }

    /// Adds a container, its pose local (relative to the [`origin`](Self::origin); the first
    /// placement fixes an origin not yet fixed at zero).
    ///
    /// # Errors
    /// A bad pose, colour, concentration or track parameter; a volume that is negative or more
    /// than the cavity holds; `UnknownSpecies`.
    pub fn add_container(&mut self, params: ContainerParams) -> Result<ContainerId, PourError> {
        let origin = self.origin.chosen_for(DVec3::ZERO);
        self.add_container_in(origin, params)
    }

    /// Adds a container with its origin at the absolute `position` (m; `params.pose.position`
    /// is not used, its rotation is). The first placement fixes an origin not yet fixed (see
    /// [`WorldParams::origin`]).
    ///
    /// # Errors
    /// As [`add_container`](Self::add_container).
    pub fn add_container_at(
        &mut self,
        position: DVec3,
        params: ContainerParams,
    ) -> Result<ContainerId, PourError> {
        crate::limits::POSITION.check_point("position", position)?;
        let origin = self.origin.chosen_for(position);
        let pose = Pose {
            position: origin.to_local(position),
            ..params.pose
        };
        self.add_container_in(origin, ContainerParams { pose, ..params })
    }

    fn add_container_in(
        &mut self,
        origin: Origin,
        params: ContainerParams,
    ) -> Result<ContainerId, PourError> {
        self.species.check(&params.species)?;
        let container = Container::new(params)?;
        self.fix_origin(origin);
        self.initial.add(container.volume());
        let held = (container.volume(), *container.composition());
        self.species.book(Account::Initial, held.0, &held.1);
        let id = self.containers.insert(container);
        self.journal
            .moved(Source::Initial, Sink::Container(id), held.0);
        Ok(id)
    }

    /// Removes a container. The liquid it held leaves the scene and is counted as spilled;
    /// liquid falling inside it falls on.
    ///
    /// # Errors
    /// `UnknownContainer`.
    pub fn remove_container(&mut self, id: ContainerId) -> Result<(), PourError> {
        let c = self
            .containers
            .remove(id)
            .ok_or(PourError::UnknownContainer(id))?;
        self.spilled.add(c.volume());
        self.journal
            .moved(Source::Container(id), Sink::Spilled, c.volume());
        self.journal.forget(id);
        let held = c.species_amounts();
        let n = self.species.names().len();
        for (total, amount) in self.species.spilled[..n].iter_mut().zip(held) {
            total.add(amount);
        }
        for p in self.streams.particles_mut() {
            p.at.forget(id);
        }
        for p in &mut self.dense.particles {
            p.at.forget(id);
        }
        for outlet in c.outlets() {
            if outlet.pending > 0.0 {
                self.spilled.add(outlet.pending);
                let from = Source::Container(id);
                self.journal.deliver(from, Sink::Spilled, outlet.pending);
                let pending = (outlet.pending, outlet.pending_composition);
                self.species.book(Account::Spilled, pending.0, &pending.1);
            }
        }
        Ok(())
    }

    /// The container `id`.
    ///
    /// # Errors
    /// `UnknownContainer`.
    pub fn container(&self, id: ContainerId) -> Result<&Container, PourError> {
        self.containers
            .get(id)
            .ok_or(PourError::UnknownContainer(id))
    }

    /// Every container with its id, in a fixed order.
    pub fn containers(&self) -> impl Iterator<Item = (ContainerId, &Container)> {
        self.containers.iter()
    }

    /// Mass of the liquid held by container `id`, kg (at the world's liquid density).
    ///
    /// # Errors
    /// `UnknownContainer`.
    pub fn liquid_mass(&self, id: ContainerId) -> Result<f64, PourError> {
        Ok(self.container(id)?.mass(self.params.liquid.density))
    }

    /// The force the liquid held by container `id` puts on it, N, world frame: its weight, less
    /// its mass times its centre of mass's acceleration over the last step (see
    /// [`Container::liquid_force`]). What a hand holding the container feels of its liquid.
    ///
    /// ```
    /// use std::sync::Arc;
    /// use pourkit::{Cavity, ContainerParams, World, WorldParams};
    /// let mut world = World::new(WorldParams::default())?;
    /// let mut params = ContainerParams::new(Arc::new(Cavity::cup(0.04, 0.1, 64)?));
    /// params.volume = 200e-6;                            // 200 mL of water, at rest
    /// let cup = world.add_container(params)?;
    /// world.step(1.0 / 60.0)?;
    /// let force = world.liquid_force(cup)?;
    /// assert!((force.y + 0.2 * 9.81).abs() < 1e-5 && force.x.abs() < 1e-9);
    /// # Ok::<(), pourkit::PourError>(())
    /// ```
    ///
    /// # Errors
    /// `UnknownContainer`.
    pub fn liquid_force(&self, id: ContainerId) -> Result<Vec3, PourError> {
        let (density, gravity) = (self.params.liquid.density, self.params.gravity);
        Ok(self.container(id)?.liquid_force(density, gravity))
    }

    /// Natural frequency of the first sloshing mode of the liquid in container `id` now, rad/s
    /// (0 when empty; see [`natural_frequency`](crate::container::slosh::natural_frequency)).
    ///
    /// # Errors
    /// `UnknownContainer`.
    pub fn slosh_frequency(&self, id: ContainerId) -> Result<f64, PourError> {
        let gravity = f64::from(self.params.gravity.length());
        Ok(self.container(id)?.slosh_frequency(gravity))
    }

    fn container_mut(&mut self, id: ContainerId) -> Result<&mut Container, PourError> {
        self.containers
            .get_mut(id)
            .ok_or(PourError::UnknownContainer(id))
    }

    /// Puts a container at `position`/`rotation` from the end of the next step on (dropping
    /// any fed samples): it moves there during that step, so what it sweeps through it meets.
    ///
    /// # Errors
    /// `UnknownContainer`; a non-finite position; a zero or non-finite rotation.
    pub fn set_container_pose(
        &mut self,
        id: ContainerId,
        position: Vec3,
        rotation: Quat,
    ) -> Result<(), PourError> {
        let pose = Pose::try_new(position, rotation)?;
        self.container_mut(id)?.track_mut().set(pose)
    }

    /// Feeds one timestamped pose sample (a tracker's), interpolated to the world's step times.
    ///
    /// # Errors
    /// `UnknownContainer`; a bad sample (see [`PoseTrack::push`](crate::PoseTrack::push)).
    pub fn feed_container_pose(
        &mut self,
        id: ContainerId,
        time: f64,
        position: Vec3,
        rotation: Quat,
    ) -> Result<(), PourError> {
        self.container_mut(id)?
            .track_mut()
            .push(time, position, rotation)
    }

    /// Feeds a recorded track: rows of `(t, x, y, z, qx, qy, qz, qw)`, all validated before
    /// any is applied. The positions are absolute (f64, like every f64 position of the world):
    /// the origin is subtracted from them in f64 before they are rounded to f32.
    ///
    /// # Errors
    /// `UnknownContainer`; `InTrack` naming the first bad row.
    pub fn feed_container_track(
        &mut self,
        id: ContainerId,
        rows: &[[f64; 8]],
    ) -> Result<(), PourError> {
        for (row, r) in rows.iter().enumerate() {
            crate::limits::POSITION
                .check_point("position", DVec3::new(r[1], r[2], r[3]))
                .map_err(|error| PourError::InTrack {
                    row,
                    error: Box::new(error),
                })?;
        }
        let o = self.origin.at();
        let rows = if o == DVec3::ZERO {
            Cow::Borrowed(rows)
        } else {
            let local = |[t, x, y, z, qx, qy, qz, qw]: [f64; 8]| {
                [t, x - o.x, y - o.y, z - o.z, qx, qy, qz, qw]
            };
            Cow::Owned(rows.iter().copied().map(local).collect())
        };
        self.container_mut(id)?.track_mut().push_rows(&rows)
    }

    /// Every outlet that is flowing now, with the segment it feeds: (segment, position m,
    /// velocity m/s, stream radius m). The envelope of that segment hangs from the outlet.
    pub fn flowing_outlets(&self) -> impl Iterator<Item = (SegmentId, Vec3, Vec3, f32)> + '_ {
        let outlets = self.outlets_for_meshes().into_iter();
        outlets.map(|(id, o)| (id, o.position, o.velocity, o.radius))
    }

    /// Every segment of key particles, in a fixed order.
    #[must_use]
    pub fn segments(&self) -> &[Segment] {
        self.streams.segments()
    }

    /// Number of key particles in flight in segments (splash droplets not counted).
    #[must_use]
    pub fn key_particle_count(&self) -> usize {
        self.streams.particle_count()
    }

    /// Splash droplets in flight, oldest first: lone key particles, in both models (see
    /// [`SplashParams`](crate::SplashParams)). Their velocities come from
    /// [`World::key_particle_velocity`].
    #[must_use]
    pub fn droplets(&self) -> &[KeyParticle] {
        self.streams.droplets()
    }

    /// Velocity of a key particle of this world now, m/s.
    #[must_use]
    pub fn key_particle_velocity(&self, particle: &KeyParticle) -> Vec3 {
        particle
            .motion
            .velocity(self.params.gravity, self.last_step)
    }

    /// Particles in flight: dense particles, key particles and splash droplets, what
    /// [`WorldParams::max_particles`] bounds.
    #[must_use]
    pub fn particles_in_flight(&self) -> usize {
        self.dense.len() + self.streams.particle_count() + self.streams.droplets().len()
    }

    /// Number of dense particles in flight.
    #[must_use]
    pub fn dense_particle_count(&self) -> usize {
        self.dense.len()
    }

    /// Positions of the dense particles, m.
    pub fn dense_particle_positions(&self) -> impl ExactSizeIterator<Item = Vec3> + '_ {
        self.dense.particles.iter().map(|p| p.motion.position)
    }

    /// Volumes of the dense particles, m³ (all equal but for a tap's last one).
    pub fn dense_particle_volumes(&self) -> impl ExactSizeIterator<Item = f64> + '_ {
        self.dense.particles.iter().map(|p| p.volume)
    }

    /// For each dense particle, the container it has fallen into and not yet joined.
    pub fn dense_particle_insides(
        &self,
    ) -> impl ExactSizeIterator<Item = Option<ContainerId>> + '_ {
        self.dense.particles.iter().map(|p| p.at.inside)
    }

    /// Colours of the dense particles, linear RGBA.
    pub fn dense_particle_colors(&self) -> impl ExactSizeIterator<Item = Vec4> + '_ {
        self.dense.particles.iter().map(|p| p.composition.color)
    }

    /// Puts `volume` m³ of `liquid` straight into container `id` (a dose from a pipette or a
    /// bottle), at the middle of its surface; counted as the ledgers' `initial`. With colour
    /// spread on it shows there first, then mixes in.
    ///
    /// # Errors
    /// `UnknownContainer`; a negative or non-finite volume, or one that would fill the
    /// container past its cavity; a colour outside `[0, 1]`, a bad concentration,
    /// `UnknownSpecies`.
    pub fn add_liquid(
        &mut self,
        id: ContainerId,
        volume: f64,
        liquid: &Composition,
    ) -> Result<(), PourError> {
        crate::limits::VOLUME.check(volume)?;
        error::unit_interval("color", &liquid.color.to_array())?;
        crate::params::concentrations(&liquid.species)?;
        self.species.check(&liquid.species)?;
        let c = self.container(id)?;
        let room = c.cavity().volume() - c.volume();
        if volume > room {
            return Err(PourError::OutOfRange {
                argument: "volume",
                value: volume,
                min: 0.0,
                max: room.max(0.0),
            });
        }
        let at = c.surface_centre_in_world();
        let spread = self.params.liquid.color_spread;
        self.container_mut(id)?.absorb(volume, liquid, at, spread);
        self.initial.add(volume);
        self.journal
            .moved(Source::Initial, Sink::Container(id), volume);
        self.species.book(Account::Initial, volume, liquid);
        Ok(())
    }

    /// Sets the colour container `id` shows for its mixed liquid instead of its RGB mix (e.g.
    /// an indicator's colour computed from its species), or `None` to show the mix again.
    /// Display only: what the container holds and pours keeps its RGB mix.
    ///
    /// # Errors
    /// `UnknownContainer`; a colour outside `[0, 1]`.
    pub fn set_shown_color(
        &mut self,
        id: ContainerId,
        color: Option<Vec4>,
    ) -> Result<(), PourError> {
        if let Some(color) = color {
            error::unit_interval("color", &color.to_array())?;
        }
        self.container_mut(id)?.set_shown_color(color);
        Ok(())
    }

    /// Concentrations of the species held by container `id`, amount per m³ by index.
    ///
    /// # Errors
    /// `UnknownContainer`.
    pub fn species_concentrations(&self, id: ContainerId) -> Result<Concentrations, PourError> {
        Ok(self.container(id)?.composition().species)
    }

    /// Where the world's liquid is now.
    #[must_use]
    pub fn ledger(&self) -> Ledger {
        let outlets = self.taps.values().map(|t| t.outlet.pending);
        let lips = self
            .containers
            .values()
            .flat_map(|c| c.outlets().map(|o| o.pending));
        let pending = ledger::sum(outlets.chain(lips));
        Ledger {
            initial: self.initial.value(),
            emitted: self.emitted.value(),
            held: ledger::sum(self.containers.values().map(Container::volume)),
            falling: self.streams.volume() + self.dense.volume() + pending,
            spilled: self.spilled.value(),
            reacted: 0.0,
        }
    }
}

/// The ground's absolute height `ground_height` relative to `origin`, m.
fn local_ground(ground_height: f32, origin: Origin) -> f32 {
    origin.height_to_local(f64::from(ground_height)) as f32
}
