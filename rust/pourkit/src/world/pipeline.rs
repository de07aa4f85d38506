//! The step as named stages over the parts of the world's state they need: containers move
//! (and their liquid sloshes), falling liquid advances, lands (joins a container, is spilled,
//! splashes), containers pour, taps emit, unfed segments break up. One [`settle`] books the
//! fate of whatever lands, for key particles and dense particles alike.

use crate::catch::{Arrivals, Fate, Obstacles, swept_bounds};
use crate::dense::{DenseCloud, Mouth};
use crate::error::PourError;
use crate::events::{Journal, Sink, Source};
use crate::handles::ContainerId;
use crate::ledger::Total;
use crate::mix::Composition;
use crate::outlet::OutletState;
use crate::params::{Delivery, FallingModel, WorldParams};
use crate::species::{Account, Registry};
use crate::spread::{self, WorldRng};
use crate::stream::{Emission, Landing, Splasher, Streams};
use crate::tap::stream_radius;
use glam::Vec3;

use super::{StepStats, World};

/// What the landing of particles did in one pass.
#[derive(Debug, Clone, Copy, Default)]
struct Landed {
    spilled: f64,
    caught: f64,
    splashes: usize,
    splashed: f64,
}

impl Landed {
    fn add(&mut self, other: Landed) {
        self.spilled += other.spilled;
        self.caught += other.caught;
        self.splashes += other.splashes;
        self.splashed += other.splashed;
    }
}

impl World {
    /// [`World::flowing_outlets`] as the mesher hangs them, with the sheet over a lip's crest.
    #[must_use]
    pub fn outlets_for_meshes(&self) -> Vec<(crate::SegmentId, crate::envelope::Outlet)> {
        let taps = self.taps.values().map(|t| &t.outlet);
        let lips = self.containers.values().flat_map(crate::Container::outlets);
        let outlet = |o: &crate::outlet::OutletState| {
            let ((position, velocity, radius), sheet) = (o.mouth?, o.sheet.0);
            let outlet = crate::envelope::Outlet {
                position,
                velocity,
                radius,
                sheet,
            };
            Some((o.segment?, outlet))
        };
        taps.chain(lips).filter_map(outlet).collect()
    }

    /// Advances the world by `dt` seconds: falling liquid moves, liquid that reaches the
    /// ground is spilled, open taps emit.
    ///
    /// # Errors
    /// `dt` not finite or outside [`limits::DT`](crate::limits::DT), `[1e-6, 1]` s.
    pub fn step(&mut self, dt: f64) -> Result<StepStats, PourError> {
        crate::limits::DT.check(dt)?;
        let h = dt as f32;
        let mut time = self.time;
        time.add(dt);
        let end = time.value();
        let gravity = f64::from(self.params.gravity.length());
        for c in self.containers.values_mut() {
            c.move_to(end, dt, &self.params.liquid, gravity);
        }
        let before = self.held_volumes();
        let events = self.journal.count();
        self.advance(h);
        let mut landed = self.land((h, end), None);
        let placed = self.dense.len();
        let mut over_rim = Vec::new();
        let poured = self.pour((dt, h, end), &mut over_rim);
        let emitted = self.emit(dt, h, end);
        if self.dense.len() > placed || self.streams.has_unresolved() {
            // Particles placed along their first step's path: test that path too.
            landed.add(self.land((h, end), Some(placed)));
        }
        self.react(dt);
        let break_ups = self.streams.break_up(&self.params.break_up);
        self.time = time;
        self.last_step = h;
        let now = self.held_volumes();
        self.journal.end_step(end, &before, &now, &over_rim);
        Ok(StepStats {
            events: (self.journal.count() - events) as usize,
            key_particles: self.streams.particle_count(),
            segments: self.streams.segments().len(),
            dense_particles: self.dense.len(),
            emitted,
            spilled: landed.spilled,
            caught: landed.caught,
            poured,
            droplets: self.streams.droplets().len(),
            splashes: landed.splashes,
            splashed: landed.splashed,
            break_ups,
        })
    }

    /// `steps` steps of `dt` in one call, for a caller that needs nothing between them (a
    /// script, a dataset, a thread that should hold no lock between frames): the world ends
    /// bit for bit as after `steps` calls of [`step`](Self::step). Returns the steps' stats
    /// added up (volumes, splashes, break-ups), with the counts as after the last.
    ///
    /// # Errors
    /// As [`step`](Self::step); `steps` outside [`limits::STEPS`](crate::limits::STEPS). Both
    /// are checked before the first step.
    pub fn step_many(&mut self, dt: f64, steps: u32) -> Result<StepStats, PourError> {
        crate::limits::DT.check(dt)?;
        crate::limits::STEPS.check(f64::from(steps))?;
        let mut total = StepStats::default();
        for _ in 0..steps {
            total = total.then(self.step(dt)?);
        }
        Ok(total)
    }

    /// Runs the reactions in every container's held liquid over `dt` seconds.
    fn react(&mut self, dt: f64) {
        let species = &mut self.species;
        if species.rules().is_empty() {
            return;
        }
        for c in self.containers.values_mut() {
            let made = c.react(species.rules(), dt);
            species.book_reacted(&made);
        }
    }

    /// Moves every falling particle by one step of `h`.
    fn advance(&mut self, h: f32) {
        let (g, last, sigma) = (self.params.gravity, self.last_step, self.params.spread);
        let rng = &mut self.rng;
        for p in self.streams.particles_mut() {
            p.motion.advance(g, h, last, spread::kick(rng, sigma, h));
        }
        for p in &mut self.dense.particles {
            p.motion.advance(g, h, last, spread::kick(rng, sigma, h));
        }
    }

    /// Resolves particles' paths against containers and the ground: caught liquid joins its
    /// container, spilled liquid leaves, and what lands fast on either splashes (a part of it
    /// thrown back up as droplets). With `fresh_from`, only the particles placed during this
    /// step are resolved: the dense particles from that index on, and the key particles so
    /// marked. `h` is the step's length, `end` the world time it ends at.
    fn land(&mut self, (h, end): (f32, f64), fresh_from: Option<usize>) -> Landed {
        if fresh_from.is_none() {
            // The containers do not move between the two passes of a step.
            self.broadphase.update(swept_bounds(&self.containers));
        }
        let mut obstacles = Obstacles::new(
            &self.containers,
            &self.broadphase,
            &self.ground,
            self.params.gravity,
            h,
        );
        let room = self
            .params
            .max_particles
            .saturating_sub(self.particles_in_flight());
        let mut splasher = Splasher {
            params: &self.params.splash,
            gravity: self.params.gravity,
            step: h,
            time: end,
            rng: &mut self.rng,
            room,
        };
        let mut fates = Fates {
            arrivals: Arrivals::default(),
            spilled: Total::default(),
            splashes: 0,
            splashed: Total::default(),
            species: &mut self.species,
            journal: &mut self.journal,
        };
        let cut = self.params.delivery == Delivery::Continuous;
        let passes = (fresh_from.is_some(), cut);
        land_keys(
            &mut self.streams,
            &mut obstacles,
            &mut splasher,
            &mut fates,
            passes,
        );
        let dense = (&mut self.dense, &mut self.streams);
        land_dense(dense, &mut obstacles, &mut splasher, &mut fates, fresh_from);
        let Fates {
            mut arrivals,
            spilled,
            splashes,
            splashed,
            ..
        } = fates;
        let mut caught = Total::default();
        let spread = self.params.liquid.color_spread;
        for (id, volume, liquid, at) in arrivals.drain() {
            if let Some(c) = self.containers.get_mut(id) {
                c.absorb(volume, &liquid, at, spread);
                caught.add(volume);
            }
        }
        let spilled = spilled.value();
        self.spilled.add(spilled);
        Landed {
            spilled,
            caught: caught.value(),
            splashes,
            splashed: splashed.value(),
        }
    }

    /// Each container's held volume, m³, in the world's order.
    fn held_volumes(&self) -> crate::events::Volumes {
        self.containers
            .iter()
            .map(|(id, c)| (id, c.volume()))
            .collect()
    }

    /// Lets every container pour for a frame of `dt` (`h` as f32) ending at `now`; returns the
    /// volume poured, and adds to `over_rim` what each container poured over its rim. Each
    /// piece of a step's outflow leaves where the lip was at its time within the step.
    fn pour(
        &mut self,
        (dt, h, now): (f64, f32, f64),
        over_rim: &mut Vec<(ContainerId, f64)>,
    ) -> f64 {
        let gravity = f64::from(self.params.gravity.length());
        let mut poured = Total::default();
        for (id, c) in &mut self.containers {
            let pieces = c.pour(dt, gravity);
            let mut rim = Total::default();
            // The opening and each hole: whether it flowed this step (at most 1 + MAX_HOLES).
            let mut flowed = [false; 1 + crate::container::MAX_HOLES];
            for out in pieces.as_slice() {
                let Some(outlet) = c.outlet_mut(out.outlet) else {
                    continue;
                };
                flowed[out.outlet] = true;
                poured.add(out.volume);
                self.journal.left(Source::Container(id), out.volume);
                if out.outlet == 0 {
                    rim.add(out.volume);
                }
                let emission = Emission {
                    position: out.position,
                    velocity: out.velocity,
                    volume: out.volume,
                    composition: out.composition,
                    source: Some(id),
                    from: Source::Container(id),
                    age: out.age,
                    span: out.span,
                };
                let mouth = Mouth {
                    axis: out.direction,
                    radius: stream_radius(out.rate, out.speed),
                };
                let falling = (&mut self.streams, &mut self.dense);
                emit_into(
                    &self.params,
                    falling,
                    outlet,
                    &emission,
                    &mouth,
                    (h, now),
                    &mut self.rng,
                );
                let [from, to] = out.crest;
                let middle = (from + to) * 0.5 - out.position;
                let up = -self.params.gravity;
                let sheet = crate::outlet::Sheet::over((to - from, middle), out.head, up);
                outlet.sheet = crate::outlet::Drawn(sheet);
            }
            if rim.value() > 0.0 {
                over_rim.push((id, rim.value()));
            }
            for (index, flowed) in flowed.iter().enumerate() {
                if !flowed {
                    if let Some(outlet) = c.outlet_mut(index) {
                        outlet.stop();
                    }
                }
            }
        }
        poured.value()
    }

    /// Lets every open tap emit for a frame of `dt`; returns the volume emitted.
    fn emit(&mut self, dt: f64, h: f32, now: f64) -> f64 {
        let mut emitted = Total::default();
        for (id, tap) in &mut self.taps {
            let p = tap.params();
            if !p.open || p.flow_rate == 0.0 {
                tap.outlet.stop();
                continue;
            }
            let emission = Emission {
                position: p.position,
                velocity: tap.exit_velocity(),
                volume: p.flow_rate * dt,
                composition: Composition {
                    color: p.color,
                    species: p.species,
                },
                source: None,
                from: Source::Tap(id),
                age: 0.0,
                span: h,
            };
            self.journal.left(Source::Tap(id), emission.volume);
            self.species
                .book(Account::Emitted, emission.volume, &emission.composition);
            let mouth = Mouth {
                axis: p.direction,
                radius: tap.mouth_radius(),
            };
            emitted.add(emission.volume);
            let falling = (&mut self.streams, &mut self.dense);
            emit_into(
                &self.params,
                falling,
                &mut tap.outlet,
                &emission,
                &mouth,
                (h, now),
                &mut self.rng,
            );
        }
        let emitted = emitted.value();
        self.emitted.add(emitted);
        emitted
    }
}

/// Where what landed during a pass goes: arrivals for containers, spilled volume, splashes.
struct Fates<'a> {
    arrivals: Arrivals,
    spilled: Total,
    splashes: usize,
    splashed: Total,
    species: &'a mut Registry,
    journal: &'a mut Journal,
}

impl Fates<'_> {
    /// One splash that threw `volume`.
    fn splash(&mut self, volume: f64) {
        self.splashes += 1;
        self.splashed.add(volume);
    }
}

/// Resolves key particles (with `fresh`, only those placed this step) and droplets against
/// `obstacles`, cutting the stretches that crossed with `cut`: those that landed leave their
/// segments, splash (droplets do not splash again) and settle.
fn land_keys(
    streams: &mut Streams,
    obstacles: &mut Obstacles<'_>,
    splasher: &mut Splasher<'_>,
    fates: &mut Fates<'_>,
    (fresh, cut): (bool, bool),
) {
    // Cuts come out of the budget's room first, splashes get what is left.
    let mut room = splasher.room;
    streams.resolve(obstacles, fresh, (cut, &mut room));
    splasher.room = room;
    let (mut landed, mut droplets) = (Vec::new(), Vec::new());
    streams.remove_landed(&mut landed, &mut droplets);
    let splashing = landed.iter().map(|p| (p, splasher.params.enabled));
    for (p, splashing) in splashing.chain(droplets.iter().map(|p| (p, false))) {
        let landing = splashing.then(|| Landing::of(p.fate, &p.motion, obstacles));
        let thrown = landing.flatten().map_or(0.0, |at| {
            splasher.splash(streams, &at, p.volume(), (p.composition(), p.at.from))
        });
        if thrown > 0.0 {
            fates.splash(thrown);
        }
        let volume = p.volume() - thrown;
        let liquid = (p.composition(), p.at.from);
        settle(p.fate, volume, liquid, p.position(), fates);
    }
}

/// Resolves the dense particles from index `fresh_from` on (all without it; those placed this
/// step with it) against `obstacles`: one that lands fast may splash whole into droplets of
/// `streams`; the others that landed settle and leave the cloud.
fn land_dense(
    (dense, streams): (&mut DenseCloud, &mut Streams),
    obstacles: &mut Obstacles<'_>,
    splasher: &mut Splasher<'_>,
    fates: &mut Fates<'_>,
    fresh_from: Option<usize>,
) {
    let fresh = fresh_from.is_some();
    let skip = fresh_from.unwrap_or(0);
    let mut index = 0;
    dense.particles.retain_mut(|p| {
        index += 1;
        if index <= skip {
            return true;
        }
        let fate = obstacles.resolve(&mut p.motion, &mut p.at, fresh);
        let landing = splasher
            .params
            .enabled
            .then(|| Landing::of(fate, &p.motion, obstacles));
        if let Some(at) = landing.flatten() {
            let liquid = (&p.composition, p.at.from);
            if splasher.splash_whole(streams, &at, p.volume, liquid) {
                fates.splash(p.volume);
                return false;
            }
        }
        let liquid = (&p.composition, p.at.from);
        !settle(fate, p.volume, liquid, p.motion.position, fates)
    });
}

/// Books the fate of `volume` of `liquid` from `from` that ended at `at` (world, m): it joins
/// its container (added once every particle is resolved) or is spilled; the journal books it
/// to the pair. Returns whether it has left the falling liquid.
fn settle(
    fate: Fate,
    volume: f64,
    (liquid, from): (&Composition, Source),
    at: Vec3,
    fates: &mut Fates<'_>,
) -> bool {
    match fate {
        Fate::Falling => false,
        Fate::Joins(c, _) => {
            fates.arrivals.push((c, volume, *liquid, at));
            fates.journal.landed(from, Sink::Container(c), volume);
            true
        }
        Fate::Spilled(_) => {
            fates.spilled.add(volume);
            fates.journal.landed(from, Sink::Spilled, volume);
            fates.species.book(Account::Spilled, volume, liquid);
            true
        }
    }
}

/// Liquid leaving an outlet becomes falling liquid of the world's model.
fn emit_into(
    params: &WorldParams,
    (streams, dense): (&mut Streams, &mut DenseCloud),
    outlet: &mut OutletState,
    emission: &Emission,
    mouth: &Mouth,
    (h, now): (f32, f64),
    rng: &mut WorldRng,
) {
    let g = params.gravity;
    outlet.mouth = Some((emission.position, emission.velocity, mouth.radius));
    let in_flight = dense.len() + streams.particle_count() + streams.droplets().len();
    let room = params.max_particles.saturating_sub(in_flight);
    match params.model {
        FallingModel::KeyParticles => {
            let mut emission = *emission;
            if outlet.pending > 0.0 {
                // Liquid the budget held back leaves now, with this frame's.
                (emission.volume, emission.composition) = crate::mix::mix(
                    outlet.pending,
                    &outlet.pending_composition,
                    emission.volume,
                    &emission.composition,
                );
                outlet.pending = 0.0;
            }
            let rule = (params.join_distance, room);
            streams.emit(outlet, &emission, rule, (g, h, now));
        }
        FallingModel::DenseParticles => {
            let vp = (params.dense_particle_volume(), room);
            dense.emit(outlet, emission, mouth, vp, g, h, rng);
        }
    }
}
