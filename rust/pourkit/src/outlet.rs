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
    /// A lip's: the sheet over its wetted crest (the crest's chord and head) as liquid last
    /// left it, for the mesher. Drawing only, not state ([`Drawn`]): a loaded world draws its
    /// stream round at the lip until its next step.
    #[serde(skip)]
    pub sheet: Drawn<Sheet>,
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
        self.sheet = Drawn(None);
        self.open_end = None;
    }
}

/// The sheet a lip hands the mesher (`envelope`'s sheet): what the outlet saw of its wetted
/// crest.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sheet {
    /// The wetted crest's chord along the rim, world, m: from where the surface meets the rim on
    /// one side of the lip to the other; the sheet's width is its length.
    pub crest: Vec3,
    /// From the outlet (the lip) to the chord's middle, world, m: on a curved rim the chord
    /// runs inside the lip, and the sheet there spans the crest from end to end.
    pub middle: Vec3,
    /// The deepest head over the crest (the held surface's height over the rim), m.
    pub head: f32,
    /// World up (unit): the sheet lies above the rim.
    pub up: Vec3,
}

impl Sheet {
    /// The sheet over a crest of chord `crest` (its middle `middle` from the lip) under `head`,
    /// with world up `up`; None where there
    /// is no crest (the rim wet all round, or dry) or no head, or `up` is zero.
    #[must_use]
    pub fn over((crest, middle): (Vec3, Vec3), head: f32, up: Vec3) -> Option<Self> {
        let sheet = Self {
            crest,
            middle,
            head,
            up: up.try_normalize()?,
        };
        (sheet.is_finite() && crest.length_squared() > 0.0 && head > 0.0).then_some(sheet)
    }

    /// Whether every field is finite.
    #[must_use]
    pub fn is_finite(&self) -> bool {
        let vectors = self.crest.is_finite() && self.middle.is_finite() && self.up.is_finite();
        vectors && self.head.is_finite()
    }
}

/// What an outlet shows the mesher beside its state: not saved, and not compared (two worlds in
/// the same state are equal whatever their lips last drew, a loaded one included).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Drawn<T>(pub Option<T>);

impl<T> Default for Drawn<T> {
    fn default() -> Self {
        Self(None)
    }
}

impl<T> PartialEq for Drawn<T> {
    fn eq(&self, _: &Self) -> bool {
        true
    }
}
