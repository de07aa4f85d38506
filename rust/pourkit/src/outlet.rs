//! What an outlet (a tap's mouth, a container's lip) remembers between frames, and the
//! generation rule's reset: an outlet that did not flow last frame starts a new segment (the
//! seed paper's generation rule). Its own module beside `stream`, which reads it: under
//! `stream/` it would make `container` depend on `stream`, and `stream` -> `catch` ->
//! `container` would close a cycle.

use glam::Vec3;

use crate::handles::SegmentId;
use crate::mix::Composition;

/// What an outlet remembers between frames for the generation rule.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub(crate) struct OutletState {
    /// Whether liquid left the outlet during the previous frame.
    pub flowed_last_step: bool,
    /// The segment the outlet is feeding, while it flows.
    pub segment: Option<SegmentId>,
    /// Volume that has left but is not yet in a particle, m³: in the dense model less than
    /// one particle, or what the particle budget had no room for (either model).
    pub pending: f64,
    /// What that pending volume is.
    pub pending_composition: Composition,
    /// Where and how liquid last left it: (position m, velocity m/s, stream radius m). The
    /// envelope of the segment it feeds hangs from here.
    pub mouth: Option<(Vec3, Vec3, f32)>,
    /// Key particles: the emission time of the open end of the segment it feeds, s (see
    /// [`crate::stream`]'s generation rule).
    pub open_end: Option<f64>,
}

impl OutletState {
    /// Refuses an outlet read from a saved world with a negative pending volume or liquid no
    /// mix makes.
    pub(crate) fn check_loaded(
        &self,
        species: &crate::species::Registry,
    ) -> Result<(), crate::PourError> {
        crate::error::non_negative("pending volume", self.pending)?;
        species.check_liquid(&self.pending_composition)
    }

    /// Nothing left the outlet this frame: the segment it fed is no longer fed, and liquid
    /// that leaves it later starts a new segment. Dense volume still pending stays.
    pub(crate) fn stop(&mut self) {
        self.flowed_last_step = false;
        self.segment = None;
        self.mouth = None;
        self.open_end = None;
    }
}
