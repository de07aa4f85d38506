//! Splashes: where falling liquid lands fast on held liquid or the ground, a few droplets leave
//! the impact point and fall back.
//!
//! An impact splashes when the liquid moves into the surface (down, relative to the container's
//! liquid at that point, or to the ground) faster than `u_s`
//! ([`SplashParams::threshold_speed`]), a stand-in for the splashing thresholds measured for
//! drops (Mundo, Sommerfeld & Tropea, Int. J. Multiphase Flow 21, 1995: `K = We^½ Re^¼ > 57.7`
//! on a solid surface, which for water drops of 4 to 2 mm is an impact speed of 1 to 1.5 m/s).
//! Liquid that runs into a wall does not splash; an empty container's floor does.
//!
//! A key particle of volume `V` landing at speed `u > u_s` throws droplets carrying `f V`
//! (`f` = [`SplashParams::volume_fraction`]; the rest joins as before). Faster impacts make
//! finer droplets (secondary droplets shrink and multiply with the impact's Weber number):
//! one droplet holds `v_d u_s / u` (`v_d` = [`SplashParams::droplet_volume`]), so an impact
//! throws `n = f V u / (v_d u_s)` of them, rounded up or down at random (seeded) so that the
//! mean is right, at most [`SplashParams::max_droplets`]; an impact too small for one droplet
//! does not splash. Droplets are thrown in a cone around up (its slope
//! [`SplashParams::cone_slope`]) at a speed drawn from `[½, 1½] · s u`
//! (`s` = [`SplashParams::speed_fraction`]), plus the surface's own velocity (a moving cup's
//! droplets move with it), from just above the impact point.
//!
//! A droplet is a lone key particle: it moves, is caught and is counted on the ledger (as
//! falling) like any other, and is drawn by the envelope mesher as a closed round drop. It does
//! not splash again; it lives until it lands (back in the liquid it left, in another container,
//! or on the ground). Its volume is taken from what landed in the same step, so the ledger
//! balances exactly.
//!
//! The dense model's particles are already droplet-sized: a dense particle landing faster than
//! `u_s` is, with probability `f`, thrown back up whole as one droplet instead of joining, so the
//! splashed fraction of the volume is the same as with key particles.

use glam::Vec3;
use rand::Rng;

use super::{KeyParticle, Streams};
use crate::catch::{Fate, Obstacles, Whereabouts};
use crate::events::Source;
use crate::handles::ContainerId;
use crate::integrate::Motion;
use crate::mix::Composition;
use crate::params::SplashParams;
use crate::spread::{self, WorldRng};

/// Droplets start this far above the surface they leave, m, so their first path does not start
/// on it (they would land again at once).
const LIFT: f32 = 1e-3;

/// Where a falling particle met held liquid or the ground this step.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Landing {
    /// The impact point, world, m.
    pub point: Vec3,
    /// Velocity of the surface there, m/s.
    pub surface_velocity: Vec3,
    /// Speed into the surface: down, relative to it, m/s.
    pub speed: f32,
    /// The container whose liquid it met; None for the ground.
    pub container: Option<ContainerId>,
}

impl Landing {
    /// The landing of a particle that moved by `motion` this step to meet `fate`; None for one
    /// still falling or one that ran into a wall.
    pub fn of(fate: Fate, motion: &Motion, obstacles: &Obstacles) -> Option<Self> {
        let (t, container) = match fate {
            Fate::Joins(id, Some(t)) => (t, Some(id)),
            Fate::Spilled(t) => (t, None),
            Fate::Joins(_, None) | Fate::Falling => return None,
        };
        let point = motion.previous.lerp(motion.position, t);
        let (g, h) = (obstacles.gravity, obstacles.step);
        // The velocity at the impact: the step's end velocity less gravity over the rest of it.
        let velocity = motion.velocity(g, h) - g * (h * (1.0 - t));
        let surface_velocity = container
            .and_then(|id| obstacles.by_id.get(id))
            .map_or(Vec3::ZERO, |c| c.velocity_at(point));
        Some(Self {
            point,
            surface_velocity,
            speed: (surface_velocity - velocity).y,
            container,
        })
    }
}

/// What throwing droplets needs besides the landing: the parameters, the world's gravity and
/// step (for launching), and its random stream.
pub(crate) struct Splasher<'a> {
    pub params: &'a SplashParams,
    pub gravity: Vec3,
    /// Length of the step just taken, s.
    pub step: f32,
    /// World time at the end of that step, s.
    pub time: f64,
    pub rng: &'a mut WorldRng,
    /// Droplets the world's particle budget still has room for.
    pub room: usize,
}

impl Splasher<'_> {
    /// Throws droplets into `streams` from a key particle of `volume` m³ of `composition` that landed
    /// at `landing`, if it was fast enough; returns the volume they took (0 when it did not
    /// splash).
    pub fn splash(
        &mut self,
        streams: &mut Streams,
        landing: &Landing,
        volume: f64,
        (composition, from): (&Composition, Source),
    ) -> f64 {
        if !self.splashes(landing) {
            return 0.0;
        }
        let p = self.params;
        let splashed = p.volume_fraction * volume;
        let per_droplet = p.droplet_volume * f64::from(p.threshold_speed / landing.speed);
        let count = (splashed / per_droplet + f64::from(self.rng.random::<f32>()))
            .floor()
            .min(f64::from(p.max_droplets))
            .min(self.room as f64);
        if count < 1.0 {
            return 0.0;
        }
        self.room -= count as usize;
        let each = splashed / count;
        for _ in 0..count as u32 {
            self.throw(streams, landing, each, (composition, from));
        }
        each * count
    }

    /// Dense model: throws a dense particle of `volume` m³ that landed at `landing` back up whole
    /// as one droplet, with probability `volume_fraction` if it was fast enough. Returns whether.
    pub fn splash_whole(
        &mut self,
        streams: &mut Streams,
        landing: &Landing,
        volume: f64,
        (composition, from): (&Composition, Source),
    ) -> bool {
        let thrown = self.splashes(landing)
            && f64::from(self.rng.random::<f32>()) < self.params.volume_fraction;
        if thrown {
            self.throw(streams, landing, volume, (composition, from));
        }
        thrown
    }

    /// Whether an impact is fast enough to splash, with splashes on.
    fn splashes(&self, landing: &Landing) -> bool {
        self.params.enabled && landing.speed > self.params.threshold_speed
    }

    /// One droplet of `volume` from `landing`, in a seeded direction of the cone at a seeded
    /// speed.
    fn throw(
        &mut self,
        streams: &mut Streams,
        landing: &Landing,
        volume: f64,
        (composition, from): (&Composition, Source),
    ) {
        let (a, b) = spread::in_unit_disc(self.rng);
        let slope = self.params.cone_slope;
        let direction = Vec3::new(a * slope, 1.0, b * slope).normalize();
        let speed = self.params.speed_fraction * landing.speed * (0.5 + self.rng.random::<f32>());
        let velocity = landing.surface_velocity + direction * speed;
        let start = landing.point + Vec3::Y * LIFT;
        streams.droplets.push(KeyParticle {
            motion: Motion::launch(start, velocity, self.gravity, self.step),
            volume,
            composition: *composition,
            emitted: self.time,
            flux: 0.0,
            fresh: false,
            at: Whereabouts {
                inside: landing.container,
                source: None,
                from,
            },
            fate: Fate::Falling,
        });
    }
}
