//! Falling liquid as a dense cloud of particles (the seed's old model, kept as the baseline).
//!
//! Each particle carries the same small volume (`1 / particles_per_ml` mL). Volume that leaves
//! an outlet and is less than one particle waits in the outlet (on the ledger as falling). The
//! particles of one frame are spread over the frame's emission times along their parabola and
//! over the mouth of the outlet, so the cloud looks the same at any frame rate.

use glam::Vec3;

use crate::catch::Whereabouts;
use crate::integrate::Motion;
use crate::mix::Composition;
use crate::outlet::OutletState;
use crate::spread::{self, WorldRng};
use crate::stream::Emission;

/// One dense particle.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub(crate) struct DenseParticle {
    pub motion: Motion,
    pub volume: f64,
    pub composition: Composition,
    pub at: Whereabouts,
}

/// Every dense particle of a world.
#[derive(Debug, Clone, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub(crate) struct DenseCloud {
    pub particles: Vec<DenseParticle>,
}

/// The outlet's geometry that the jitter needs.
pub(crate) struct Mouth {
    /// Unit outflow direction.
    pub axis: Vec3,
    /// Radius, m.
    pub radius: f32,
}

impl DenseCloud {
    /// Refuses dense particles read from a saved world of negative volume, of liquid no mix
    /// makes, or naming a container that `known` does not know.
    pub fn check_loaded(
        &self,
        known: &dyn Fn(crate::ContainerId) -> bool,
        species: &crate::species::Registry,
    ) -> Result<(), crate::PourError> {
        for p in &self.particles {
            crate::error::non_negative("a dense particle's volume", p.volume)?;
            species.check_liquid(&p.composition)?;
            if !p.at.names_known(known) {
                return Err(crate::PourError::BadSave {
                    reason: "a dense particle names a container the world has not".into(),
                });
            }
        }
        Ok(())
    }

    pub fn len(&self) -> usize {
        self.particles.len()
    }

    pub fn volume(&self) -> f64 {
        crate::ledger::sum(self.particles.iter().map(|p| p.volume))
    }

    /// Turns the outlet's pending volume plus `emission` into whole particles of
    /// `particle_volume`, placed by their age within the frame of length `step`; at most
    /// `room` of them (the world's particle budget), the rest waits in the outlet.
    #[allow(clippy::too_many_arguments)]
    pub fn emit(
        &mut self,
        outlet: &mut OutletState,
        emission: &Emission,
        mouth: &Mouth,
        (particle_volume, room): (f64, usize),
        gravity: Vec3,
        step: f32,
        rng: &mut WorldRng,
    ) {
        // What waits in the outlet mixes with what joins it: species stay accounted.
        (outlet.pending, outlet.pending_composition) = crate::mix::mix(
            outlet.pending,
            &outlet.pending_composition,
            emission.volume,
            &emission.composition,
        );
        outlet.flowed_last_step = true;
        let count = (outlet.pending / particle_volume).floor().min(room as f64);
        if count < 1.0 {
            return;
        }
        outlet.pending -= count * particle_volume;
        let count = count as usize;
        self.particles.reserve(count);
        let (u, w) = mouth.axis.any_orthonormal_pair();
        for i in 0..count {
            // Particle i left the outlet (i + ½)/count of the way through its part of the frame.
            let age = emission.age + emission.span * (1.0 - (i as f32 + 0.5) / count as f32);
            let (a, b) = spread::in_unit_disc(rng);
            let start = emission.position + (u * a + w * b) * mouth.radius;
            let position = start + emission.velocity * age + 0.5 * gravity * age * age;
            let velocity = emission.velocity + gravity * age;
            let mut motion = Motion::launch(position, velocity, gravity, step);
            // It left the mouth at `start` during this step: that path is tested too.
            motion.previous = start;
            self.particles.push(DenseParticle {
                motion,
                volume: particle_volume,
                composition: outlet.pending_composition,
                at: Whereabouts {
                    inside: None,
                    source: emission.source,
                    from: emission.from,
                },
            });
        }
    }

    /// A last particle carrying the `volume` still waiting in an outlet that goes away.
    pub fn release(&mut self, volume: f64, emission: &Emission, gravity: Vec3, step: f32) {
        self.particles.push(DenseParticle {
            motion: emission.launch(gravity, step),
            volume,
            composition: emission.composition,
            at: Whereabouts {
                inside: None,
                source: emission.source,
                from: emission.from,
            },
        });
    }
}
