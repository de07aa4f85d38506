//! Removing key particles (landed) and the segment splits that follow: a segment that loses a
//! key particle from its middle is two pieces of liquid. Break-up splits segments the same way.

use super::{KeyParticle, Segment, Streams};
use crate::catch::Fate;

impl Streams {
    /// Removes every key particle whose fate is no longer to fall: those of segments into
    /// `removed`, in order, and landed droplets into `droplets`.
    ///
    /// A segment broken into runs keeps its id on its last run (the one nearest its outlet);
    /// the runs before it get fresh ids, and the segments stay in id order.
    pub fn remove_landed(
        &mut self,
        removed: &mut Vec<KeyParticle>,
        droplets: &mut Vec<KeyParticle>,
    ) {
        let landed = |p: &KeyParticle| p.fate != Fate::Falling;
        if self.droplets.iter().any(landed) {
            self.droplets.retain(|p| {
                if landed(p) {
                    droplets.push(*p);
                }
                !landed(p)
            });
        }
        let in_segments = self.segments.iter().flat_map(|s| s.particles.iter());
        if !in_segments.clone().any(landed) {
            return; // Nearly every step: nothing lands.
        }
        self.rebuild(|segment, runs| {
            let head = segment.particles.iter().take_while(|p| landed(p)).count();
            if !segment.particles[head..].iter().any(landed) {
                // Nothing lands, or only a run at the head (a stream reaching its cup): the
                // segment stays one piece, so it keeps its particles' buffer and its id.
                removed.extend(segment.particles.drain(..head));
                return segment.particles.is_empty();
            }
            let mut run = Vec::new();
            for p in segment.particles.drain(..) {
                if landed(&p) {
                    removed.push(p);
                    if !run.is_empty() {
                        runs.push(core::mem::take(&mut run));
                    }
                } else {
                    run.push(p);
                }
            }
            if !run.is_empty() {
                runs.push(run);
            }
            true
        });
    }

    /// Rebuilds the segments: `split(segment, runs)` returns false to keep a segment whole, or
    /// true after filling `runs` with the pieces it becomes (none, if all of it went). The last
    /// piece keeps the segment's id and feeding; the ones before it get fresh ids. Segments stay
    /// in id order.
    pub(super) fn rebuild(
        &mut self,
        mut split: impl FnMut(&mut Segment, &mut Vec<Vec<KeyParticle>>) -> bool,
    ) {
        let old = core::mem::take(&mut self.segments);
        let mut runs = Vec::new();
        let mut resort = false;
        for mut segment in old {
            runs.clear();
            if !split(&mut segment, &mut runs) {
                self.segments.push(segment);
                continue;
            }
            let last = runs.len().saturating_sub(1);
            resort |= last > 0;
            for (i, particles) in runs.drain(..).enumerate() {
                let (id, fed) = if i == last {
                    (segment.id, segment.fed)
                } else {
                    (self.fresh_id(), false)
                };
                self.segments.push(Segment { id, particles, fed });
            }
        }
        if resort {
            // Pieces cut off a head got fresh (larger) ids: restore id order.
            self.segments.sort_by_key(|s| s.id);
        }
    }
}
