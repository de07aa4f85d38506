//! Falling liquid as key particles grouped in segments (the seed's new model).
//!
//! A segment is one unbroken piece of falling liquid, its key particles ordered from the head
//! (oldest, furthest from the outlet) to the tail (newest, at the outlet). Splash droplets are
//! lone key particles kept beside the segments ([`splash`]); segments that no outlet feeds
//! break into drops ([`break_up`]).

mod break_up;
mod generate;
mod splash;
mod split;

pub(crate) use generate::Emission;
pub(crate) use splash::{Landing, Splasher};

use glam::{Vec3, Vec4};

use crate::mix::Composition;

use crate::catch::{Fate, Whereabouts};
use crate::handles::{ContainerId, SegmentId};
use crate::integrate::Motion;

/// One key particle: a point that stands for a volume of liquid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KeyParticle {
    pub(crate) motion: Motion,
    volume: f64,
    composition: Composition,
    pub(crate) at: Whereabouts,
    pub(crate) fate: Fate,
}

impl KeyParticle {
    /// Position, m.
    #[must_use]
    pub fn position(&self) -> Vec3 {
        self.motion.position
    }

    /// Position one step ago, m.
    #[must_use]
    pub fn previous_position(&self) -> Vec3 {
        self.motion.previous
    }

    /// Volume of liquid it stands for, m³.
    #[must_use]
    pub fn volume(&self) -> f64 {
        self.volume
    }

    /// Colour, linear RGBA: the volume-weighted mix of what joined it.
    #[must_use]
    pub fn color(&self) -> Vec4 {
        self.composition.color
    }

    /// Colour and species concentrations: the volume-weighted mix of what joined it.
    #[must_use]
    pub fn composition(&self) -> &Composition {
        &self.composition
    }

    /// The container it has fallen into (through the opening) and not yet joined.
    #[must_use]
    pub fn inside(&self) -> Option<ContainerId> {
        self.at.inside
    }

    /// Adds `volume` of liquid of `liquid`, mixing by volume.
    fn absorb(&mut self, volume: f64, liquid: &Composition) {
        (self.volume, self.composition) =
            crate::mix::mix(self.volume, &self.composition, volume, liquid);
    }
}

/// One unbroken piece of falling liquid.
#[derive(Debug, Clone, PartialEq)]
pub struct Segment {
    id: SegmentId,
    particles: Vec<KeyParticle>,
    /// Whether an outlet fed it during this step (set by the generation rule, read and cleared
    /// by the break-up check at the end of the step).
    fed: bool,
}

impl Segment {
    /// Stable id.
    #[must_use]
    pub fn id(&self) -> SegmentId {
        self.id
    }

    /// Key particles, head (oldest) first, tail (newest) last. Never empty.
    #[must_use]
    pub fn particles(&self) -> &[KeyParticle] {
        &self.particles
    }
}

/// Every segment of a world, in id order, and the splash droplets in flight.
#[derive(Debug, Clone, PartialEq, Default)]
pub(crate) struct Streams {
    segments: Vec<Segment>,
    next_id: u64,
    /// Splash droplets, oldest first: each a lone key particle that does not splash again.
    droplets: Vec<KeyParticle>,
}

impl Streams {
    pub fn segments(&self) -> &[Segment] {
        &self.segments
    }

    /// Key particles of segments (droplets not counted).
    pub fn particle_count(&self) -> usize {
        self.segments.iter().map(|s| s.particles.len()).sum()
    }

    /// Volume of the segments and the droplets, m³.
    pub fn volume(&self) -> f64 {
        crate::ledger::sum(self.particles().map(KeyParticle::volume))
    }

    /// Every key particle of the segments, then every droplet.
    pub fn particles(&self) -> impl Iterator<Item = &KeyParticle> {
        let segments = self.segments.iter().flat_map(|s| s.particles.iter());
        segments.chain(self.droplets.iter())
    }

    /// [`Streams::particles`], to move or resolve.
    pub fn particles_mut(&mut self) -> impl Iterator<Item = &mut KeyParticle> {
        let segments = self
            .segments
            .iter_mut()
            .flat_map(|s| s.particles.iter_mut());
        segments.chain(self.droplets.iter_mut())
    }

    /// Splash droplets in flight, oldest first.
    pub fn droplets(&self) -> &[KeyParticle] {
        &self.droplets
    }

    fn fresh_id(&mut self) -> SegmentId {
        let id = SegmentId(self.next_id);
        self.next_id += 1;
        id
    }

    /// The segment with `id`. Segments are kept in id order (new ones are pushed with the
    /// largest id; splits re-sort), so this is a binary search: a world with a thousand taps
    /// finds each tap's segment without scanning them all.
    fn segment_mut(&mut self, id: SegmentId) -> Option<&mut Segment> {
        let i = self.segments.binary_search_by_key(&id, |s| s.id).ok()?;
        self.segments.get_mut(i)
    }
}
