//! A container read from a saved world: checked as [`Container::new`] checks its parameters,
//! and what is made from its cavity (the rim's measures, the centroid) made again.

use glam::Vec3;

use super::{Container, cavity_centre};
use crate::container::hole::MAX_HOLES;
use crate::container::pour_step::Rim;
use crate::error::{self, PourError};
use crate::species::Registry;

fn bad(reason: String) -> PourError {
    PourError::BadSave { reason }
}

/// Refuses `v` (named `what`) unless it is of unit length to 1e-4.
fn unit(what: &str, v: Vec3) -> Result<(), PourError> {
    if (v.length() - 1.0).abs() > 1e-4 {
        return Err(bad(format!("{what} {v} is not of unit length")));
    }
    Ok(())
}

impl Container {
    /// Checks a container decoded from a saved world (its cavity was checked as it decoded)
    /// and makes again what is not saved.
    pub(crate) fn restore(&mut self, species: &Registry) -> Result<(), PourError> {
        self.track.check_loaded()?;
        self.pose.check_loaded()?;
        self.previous_pose.check_loaded()?;
        unit("up", self.up)?;
        unit("the surface normal", self.normal)?;
        // Not bounded by the cavity's volume: liquid arriving in a full container stands
        // above the rim until it has poured over it.
        crate::limits::VOLUME.check(self.volume.value())?;
        species.check_liquid(&self.composition)?;
        for amount in &self.amounts {
            amount.check_loaded("a species amount")?;
        }
        if let Some(shown) = self.shown {
            error::unit_interval("shown colour", &shown.to_array())?;
        }
        error::non_negative("plume volume", self.plume.volume)?;
        if self.holes.len() > MAX_HOLES || self.hole_outlets.len() != self.holes.len() {
            return Err(bad(format!(
                "{} holes with {} outlets (at most {MAX_HOLES}, one each)",
                self.holes.len(),
                self.hole_outlets.len()
            )));
        }
        for (index, hole) in self.holes.iter().enumerate() {
            hole.validated().map_err(|error| PourError::InHole {
                index,
                error: Box::new(error),
            })?;
            unit(&format!("holes[{index}].normal"), hole.normal)?;
        }
        for outlet in self.outlets() {
            outlet.check_loaded(species)?;
        }
        self.rim = Rim::new(&self.cavity);
        self.centroid = cavity_centre(&self.cavity);
        Ok(())
    }
}
