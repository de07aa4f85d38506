//! Falling liquid as a dense cloud of particles (the seed's old model, kept as the baseline).
//!
//! Each particle carries the same small volume (`1 / particles_per_ml` mL). Volume that leaves
//! an outlet and is less than one particle waits in the outlet (on the ledger as falling). The
//! particles of one frame are spread over the frame's emission times along their parabola and
//! over the mouth of the outlet, so the cloud looks the same at any frame rate.

use glam::{Vec3, Vec4};

use crate::integrate::Motion;
use crate::spread::{self, WorldRng};
use crate::stream::Emission;
use crate::tap::OutletState;

/// Every dense particle of a world, as parallel arrays.
#[derive(Debug, Clone, PartialEq, Default)]
pub(crate) struct DenseCloud {
    pub motions: Vec<Motion>,
    pub volumes: Vec<f64>,
    pub colors: Vec<Vec4>,
}

/// The outlet's geometry that the jitter needs.
pub(crate) struct Mouth {
    /// Unit outflow direction.
    pub axis: Vec3,
    /// Radius, m.
    pub radius: f32,
}

impl DenseCloud {
    pub fn len(&self) -> usize {
        self.motions.len()
    }

    pub fn volume(&self) -> f64 {
        crate::ledger::sum(self.volumes.iter().copied())
    }

    /// Turns the outlet's pending volume plus `emission` into whole particles of
    /// `particle_volume`, placed by their age within the frame of length `step`.
    #[allow(clippy::too_many_arguments)]
    pub fn emit(
        &mut self,
        outlet: &mut OutletState,
        emission: &Emission,
        mouth: &Mouth,
        particle_volume: f64,
        gravity: Vec3,
        step: f32,
        rng: &mut WorldRng,
    ) {
        outlet.pending += emission.volume;
        outlet.flowed_last_step = true;
        let count = (outlet.pending / particle_volume).floor();
        if count < 1.0 {
            return;
        }
        outlet.pending -= count * particle_volume;
        let count = count as usize;
        let (u, w) = mouth.axis.any_orthonormal_pair();
        for i in 0..count {
            // Particle i left the outlet (i + ½)/count of the way through the frame.
            let age = step * (1.0 - (i as f32 + 0.5) / count as f32);
            let (a, b) = spread::in_unit_disc(rng);
            let start = emission.position + (u * a + w * b) * mouth.radius;
            let position = start + emission.velocity * age + 0.5 * gravity * age * age;
            let velocity = emission.velocity + gravity * age;
            self.motions
                .push(Motion::launch(position, velocity, gravity, step));
            self.volumes.push(particle_volume);
            self.colors.push(emission.color);
        }
    }

    /// Removes every particle for which `remove` is true; returns the volume removed.
    pub fn remove_where(&mut self, mut remove: impl FnMut(&Motion) -> bool) -> f64 {
        let mut removed = crate::ledger::Total::default();
        let mut keep = 0;
        for i in 0..self.motions.len() {
            if remove(&self.motions[i]) {
                removed.add(self.volumes[i]);
            } else {
                self.motions.swap(keep, i);
                self.volumes.swap(keep, i);
                self.colors.swap(keep, i);
                keep += 1;
            }
        }
        self.motions.truncate(keep);
        self.volumes.truncate(keep);
        self.colors.truncate(keep);
        removed.value()
    }
}
