//! The seed's generation rule: how liquid leaving an outlet becomes key particles.
//!
//! Each frame, with `f` the volume that left a flowing outlet and `p` the newest key particle
//! of the outlet's segment: if `p` is within `D` of the outlet it takes `f`; otherwise a new key
//! particle of volume `f` is made at the outlet, appended to the segment. An outlet that did
//! not flow during the previous frame starts a new segment: a broken stream is two pieces.

use glam::Vec3;

use super::{KeyParticle, Segment, Streams};
use crate::catch::{Fate, Whereabouts};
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
        if self.age == 0.0 {
            return Motion::launch(self.position, self.velocity, gravity, step);
        }
        let age = self.age + 0.5 * self.span;
        let position = self.position + self.velocity * age + 0.5 * gravity * age * age;
        let mut motion = Motion::launch(position, self.velocity + gravity * age, gravity, step);
        motion.previous = self.position;
        motion
    }
}

impl Streams {
    /// Applies the generation rule for one outlet and frame of length `step`.
    pub fn emit(
        &mut self,
        outlet: &mut OutletState,
        emission: &Emission,
        join_distance: f32,
        gravity: Vec3,
        step: f32,
    ) {
        let continuing = if outlet.flowed_last_step {
            outlet.segment
        } else {
            None
        };
        let new_particle = || KeyParticle {
            motion: emission.launch(gravity, step),
            volume: emission.volume,
            composition: emission.composition,
            at: Whereabouts {
                inside: None,
                source: emission.source,
            },
            fate: Fate::Falling,
        };
        match continuing.and_then(|id| self.segment_mut(id)) {
            Some(segment) => {
                let newest = segment.particles.last_mut();
                match newest {
                    Some(p) if p.position().distance(emission.position) <= join_distance => {
                        p.absorb(emission.volume, &emission.composition);
                    }
                    _ => segment.particles.push(new_particle()),
                }
                segment.fed = true;
            }
            None => {
                let id = self.fresh_id();
                self.segments.push(Segment {
                    id,
                    particles: vec![new_particle()],
                    fed: true,
                });
                outlet.segment = Some(id);
            }
        }
        outlet.flowed_last_step = true;
    }
}
