//! A tap: a source of liquid at a fixed place that runs until it is closed.

use glam::Vec3;

use crate::error::PourError;
use crate::outlet::OutletState;
use crate::params::{self, TapParams};

/// Below this exit speed the outlet's stream radius (from continuity) is taken at this speed,
/// m/s, so a dripping tap still has a finite mouth.
const MIN_SPEED_FOR_RADIUS: f32 = 0.1;

/// A tap as the world keeps it.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Tap {
    params: TapParams,
    pub(crate) outlet: OutletState,
}

impl Tap {
    /// Validates `params` and normalises the direction.
    pub(crate) fn new(mut params: TapParams) -> Result<Self, PourError> {
        params.validate()?;
        params.direction = params::unit_direction("direction", params.direction)?;
        Ok(Self {
            params,
            outlet: OutletState::default(),
        })
    }

    /// Refuses a tap read from a saved world that [`new`](Self::new) would not have made.
    pub(crate) fn check_loaded(&self, species: &crate::species::Registry) -> Result<(), PourError> {
        self.params.validate()?;
        let direction = params::unit_direction("direction", self.params.direction)?;
        if direction.dot(self.params.direction) < 1.0 - 1e-5 {
            return Err(PourError::BadSave {
                reason: format!("direction {} is not of unit length", self.params.direction),
            });
        }
        species.check(&self.params.species)?;
        self.outlet.check_loaded(species)
    }

    /// The tap's parameters (direction of unit length).
    #[must_use]
    pub fn params(&self) -> &TapParams {
        &self.params
    }

    pub(crate) fn set_open(&mut self, open: bool) {
        self.params.open = open;
    }

    pub(crate) fn set_flow_rate(&mut self, flow_rate: f64) {
        self.params.flow_rate = flow_rate;
    }

    /// Velocity of the liquid leaving the outlet, m/s.
    #[must_use]
    pub fn exit_velocity(&self) -> Vec3 {
        self.params.direction * self.params.speed
    }

    /// Radius of the stream at the outlet, m, from continuity: `π r² v = Q`.
    #[must_use]
    pub fn mouth_radius(&self) -> f32 {
        stream_radius(self.params.flow_rate, self.params.speed)
    }
}

/// Radius of a stream of `rate` m³/s leaving at `speed` m/s, from continuity (`π r² v = Q`),
/// with the speed floored so a trickle still has a finite width.
pub(crate) fn stream_radius(rate: f64, speed: f32) -> f32 {
    let speed = f64::from(speed.max(MIN_SPEED_FOR_RADIUS));
    (rate / (core::f64::consts::PI * speed)).sqrt() as f32
}
