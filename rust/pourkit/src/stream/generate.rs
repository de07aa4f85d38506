//! The generation rule: how liquid leaving an outlet becomes key particles.
//!
//! A flowing outlet's segment ends in an **open end**: a key particle at the outlet, launched
//! with the liquid that left last, that stands for no volume yet. Each frame, with `f` the volume
//! that left and `p` the key particle before the open end: if `p` is within `D` of the open end
//! (the seed's rule, "within `D` of the outlet", for the stretch the open end closes), `f` joins
//! the stretch between `p` and the outlet and the open end moves to where the liquid left last;
//! otherwise the open end becomes a key particle holding `f` (the liquid that left after it)
//! and a new open end is made. An outlet that did not flow during the
//! previous frame starts a new segment: a broken stream is two pieces. A new segment's head is
//! launched with the first of the frame's liquid, so the stream's front is where the first
//! liquid is.
//!
//! So a key particle's volume is the liquid that left the outlet between its emission time and
//! the next key particle's (towards the outlet): the volume lies along the stream, between key
//! particles, as [`crate::stream`] says.

use glam::Vec3;

use super::{KeyParticle, Segment, Streams};
use crate::catch::{Fate, Whereabouts};
use crate::events::Source;
use crate::handles::ContainerId;
use crate::integrate::Motion;
use crate::mix::Composition;
use crate::outlet::OutletState;

/// Liquid that left an outlet during one frame.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Emission {
    /// The outlet, m.
    pub position: Vec3,
    /// Velocity of the liquid as it leaves, m/s.
    pub velocity: Vec3,
    /// Volume that left during the frame, m³ (`f`).
    pub volume: f64,
    /// Its colour and species.
    pub composition: Composition,
    /// The container whose lip it leaves (None for a tap).
    pub source: Option<ContainerId>,
    /// The tap or container it leaves, for the transfers.
    pub from: Source,
    /// Time from the end of the part of the frame it left in to the end of the frame, s (0
    /// for a tap, which flows for the whole frame).
    pub age: f32,
    /// Length of the part of the frame it left in, s (the whole frame for a tap).
    pub span: f32,
}

impl Emission {
    /// A particle of it launched at the middle of its part of the frame, carried to the end of
    /// a frame of `step` along its parabola, its path from the outlet tested this step.
    pub fn launch(&self, gravity: Vec3, step: f32) -> Motion {
        self.launch_after(self.age + 0.5 * self.span, gravity, step)
    }

    /// A particle that left `flown` seconds before the end of a frame of `step`, carried to
    /// that end along its parabola; its path from the outlet is tested this step.
    fn launch_after(&self, flown: f32, gravity: Vec3, step: f32) -> Motion {
        if flown == 0.0 {
            return Motion::launch(self.position, self.velocity, gravity, step);
        }
        let position = self.position + self.velocity * flown + 0.5 * gravity * flown * flown;
        let mut motion = Motion::launch(position, self.velocity + gravity * flown, gravity, step);
        motion.previous = self.position;
        motion
    }

    /// The outlet's flux while it flowed, m³/s.
    fn flux(&self) -> f64 {
        if self.span > 0.0 {
            self.volume / f64::from(self.span)
        } else {
            0.0
        }
    }

    /// A key particle of its liquid that left `flown` seconds before `now` (the end of a frame
    /// of `step`), standing for `volume`.
    fn particle(&self, flown: f32, volume: f64, now: f64, gravity: Vec3, step: f32) -> KeyParticle {
        KeyParticle {
            motion: self.launch_after(flown, gravity, step),
            volume,
            composition: self.composition,
            emitted: now - f64::from(flown),
            flux: self.flux(),
            fresh: flown > 0.0,
            at: Whereabouts {
                inside: None,
                source: self.source,
                from: self.from,
            },
            fate: Fate::Falling,
        }
    }
}

impl Streams {
    /// Applies the generation rule for one outlet and a frame of length `step` that ends at
    /// world time `now`, making at most `room` key particles (the world's particle budget): a
    /// flowing segment with no room puts the liquid into its newest stretch, and a new
    /// segment with no room for its two leaves it waiting in the outlet.
    pub fn emit(
        &mut self,
        outlet: &mut OutletState,
        emission: &Emission,
        (join_distance, room): (f32, usize),
        (gravity, step, now): (Vec3, f32, f64),
    ) {
        let continuing = if outlet.flowed_last_step {
            outlet.segment
        } else {
            None
        };
        let open_end = emission.particle(emission.age, 0.0, now, gravity, step);
        match continuing.and_then(|id| self.segment_mut(id)) {
            Some(segment) => {
                let n = segment.particles.len();
                // The stretch from `p` to the open end (the liquid that left at the end of the
                // last frame, as it is now): the seed's distance from `p` to its outlet, with
                // `p` one frame older than the seed's newest particle.
                let joins = n >= 2
                    && segment.particles[n - 2]
                        .position()
                        .distance(segment.particles[n - 1].position())
                        <= join_distance;
                let open = outlet.open_end == Some(segment.particles[n - 1].emitted);
                if room == 0 && !(n >= 2 && open) {
                    // No room for the open end: the newest particle takes the liquid.
                    segment.particles[n - 1].absorb(emission.volume, &emission.composition);
                    segment.fed = true;
                    outlet.flowed_last_step = true;
                    return;
                }
                if (joins || room == 0) && open {
                    // The stretch from `p` runs on to the outlet: the open end moves there.
                    segment.particles[n - 2].absorb(emission.volume, &emission.composition);
                    segment.particles[n - 1] = open_end;
                } else {
                    // The open end (or a tail that lost it) stays behind, holding what left
                    // after it.
                    let tail = &mut segment.particles[n - 1];
                    tail.absorb(emission.volume, &emission.composition);
                    segment.particles.push(open_end);
                }
                segment.fed = true;
            }
            None if room < 2 => {
                // No room for a new segment's head and open end: the liquid waits.
                (outlet.pending, outlet.pending_composition) = crate::mix::mix(
                    outlet.pending,
                    &outlet.pending_composition,
                    emission.volume,
                    &emission.composition,
                );
                return;
            }
            None => {
                let id = self.fresh_id();
                let flown = emission.age + emission.span;
                let head = emission.particle(flown, emission.volume, now, gravity, step);
                self.unresolved |= head.fresh;
                self.segments.push(Segment {
                    id,
                    particles: vec![head, open_end],
                    fed: true,
                });
                outlet.segment = Some(id);
            }
        }
        outlet.open_end = Some(open_end.emitted);
        outlet.flowed_last_step = true;
        self.unresolved |= open_end.fresh;
    }

    /// A lone particle (a droplet) of the liquid waiting in an outlet that goes away, launched
    /// at the middle of `emission`'s part of a frame of `step` ending at `now`.
    pub fn release(&mut self, emission: &Emission, (gravity, step, now): (Vec3, f32, f64)) {
        let flown = emission.age + 0.5 * emission.span;
        let mut p = emission.particle(flown, emission.volume, now, gravity, step);
        p.fresh = false;
        self.droplets.push(p);
    }
}
