//! Falling liquid as key particles grouped in segments (the seed's new model, its volume laid
//! along the stream).
//!
//! A segment is one unbroken piece of falling liquid, its key particles ordered from the head
//! (oldest, furthest from the outlet) to the tail (newest, at the outlet). Its volume lies
//! between its key particles: each stands for the liquid that left its outlet between its own
//! emission and the next one's ([`generate`]); where that liquid meets different fates in a
//! step, the stretch is cut where the fate changes ([`cut`]), so a landing stream delivers a
//! flux. Splash droplets are
//! lone key particles kept beside the segments ([`splash`]); segments that no outlet feeds
//! break into drops ([`break_up`]).

mod break_up;
mod cut;
mod generate;
mod splash;
mod split;

pub(crate) use generate::Emission;
pub(crate) use splash::{Landing, Splasher};

use glam::{Vec3, Vec4};

use crate::mix::Composition;

use crate::catch::{Fate, Obstacles, Whereabouts};
use crate::handles::{ContainerId, SegmentId};
use crate::integrate::Motion;

/// One key particle: a point of a stream's centreline, launched with the liquid that left its
/// outlet at one moment.
///
/// In a segment, its volume is the liquid that left between its emission time and that of the
/// next key particle towards the outlet: it lies along the stream behind it. A segment's last key
/// particle, while an outlet feeds it, is the open end at the outlet and stands for nothing yet.
/// A splash droplet's volume is the drop's.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct KeyParticle {
    pub(crate) motion: Motion,
    volume: f64,
    composition: Composition,
    /// World time at which its liquid left the outlet (or, for a droplet, the splash), s.
    emitted: f64,
    /// The outlet's flux when it left, m³/s (0 for a droplet).
    flux: f64,
    /// Placed during this step with a path from its outlet that is still to be resolved.
    fresh: bool,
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

    /// World time at which its liquid left the outlet (for a splash droplet, the end of the
    /// step it was thrown in), s.
    #[must_use]
    pub fn emitted(&self) -> f64 {
        self.emitted
    }

    /// The outlet's flux when its liquid left, m³/s (0 for a splash droplet).
    #[must_use]
    pub fn flux(&self) -> f64 {
        self.flux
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
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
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
#[derive(Debug, Clone, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub(crate) struct Streams {
    segments: Vec<Segment>,
    next_id: u64,
    /// Splash droplets, oldest first: each a lone key particle that does not splash again.
    droplets: Vec<KeyParticle>,
    /// Whether some key particle was placed this step with a path still to be resolved.
    unresolved: bool,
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

    /// Resolves key particles' paths against `obstacles`, setting their fates: with `fresh`,
    /// only those placed during this step (their paths from their outlets, in the containers'
    /// current poses), otherwise every other one and the droplets. With `cut`, every stretch of
    /// a segment whose ends met different fates is cut where the fate changes ([`cut`]), so
    /// what lands is the part of the tube that crossed; at most `room` new key particles in
    /// all (the particle budget), a stretch with no room for its cuts landing whole.
    pub fn resolve(
        &mut self,
        obstacles: &mut Obstacles<'_>,
        fresh: bool,
        (cut, room): (bool, &mut usize),
    ) {
        if fresh && !self.unresolved {
            return;
        }
        self.unresolved = false;
        let cutting = cut && !fresh;
        let mut before = Vec::new();
        for segment in &mut self.segments {
            if cutting {
                before.clear();
                before.extend(segment.particles.iter().map(cut::Unresolved::of));
            }
            for p in &mut segment.particles {
                if p.fresh == fresh {
                    p.fate = obstacles.resolve(&mut p.motion, &mut p.at, fresh);
                }
                p.fresh = false;
            }
            if cutting {
                segment.cut(&before, obstacles, room);
            }
        }
        if !fresh {
            for p in &mut self.droplets {
                p.fate = obstacles.resolve(&mut p.motion, &mut p.at, false);
            }
        }
    }

    /// Refuses streams read from a saved world that no steps make: segments out of id order,
    /// empty, or with ids the next one would repeat; a particle of negative volume, of liquid
    /// no mix makes, or naming a container that `known` does not know.
    pub fn check_loaded(
        &self,
        known: &dyn Fn(ContainerId) -> bool,
        species: &crate::species::Registry,
    ) -> Result<(), crate::PourError> {
        let bad = |reason: String| crate::PourError::BadSave { reason };
        let ids = self.segments.iter().map(|s| s.id.0);
        if !ids.clone().zip(ids.skip(1)).all(|(a, b)| a < b) {
            return Err(bad("segments out of id order".into()));
        }
        let last = self.segments.last().map_or(0, |s| s.id.0 + 1);
        if self.next_id < last || self.next_id == u64::MAX {
            return Err(bad(format!("next segment id {} is taken", self.next_id)));
        }
        if let Some(s) = self.segments.iter().find(|s| s.particles.is_empty()) {
            return Err(bad(format!("segment {} has no particles", s.id.0)));
        }
        for p in self.particles() {
            crate::error::non_negative("a key particle's volume", p.volume)?;
            species.check_liquid(&p.composition)?;
            if !(p.at.names_known(known) && p.fate.names_known(known)) {
                return Err(bad(
                    "a key particle names a container the world has not".into()
                ));
            }
        }
        Ok(())
    }

    /// Whether some key particle was placed this step with a path still to be resolved.
    pub fn has_unresolved(&self) -> bool {
        self.unresolved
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
