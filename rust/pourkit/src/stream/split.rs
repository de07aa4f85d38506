//! Removing key particles (spilled, or later caught) and the segment splits that follow: a
//! segment that loses a key particle from its middle is two pieces of liquid.

use super::{KeyParticle, Segment, Streams};

impl Streams {
    /// Removes every key particle whose fate is no longer to fall, into `removed` in order.
    ///
    /// A segment broken into runs keeps its id on its last run (the one nearest its outlet);
    /// the runs before it get fresh ids, and the segments stay in id order.
    pub fn remove_landed(&mut self, removed: &mut Vec<KeyParticle>) {
        let mut remove = |p: &KeyParticle| p.fate != crate::catch::Fate::Falling;
        if !self.particles().any(&mut remove) {
            return; // Nearly every step: nothing lands.
        }
        let old = core::mem::take(&mut self.segments);
        self.segments.reserve(old.len());
        let mut split = false;
        for mut segment in old {
            let head = segment.particles.iter().take_while(|p| remove(p)).count();
            if !segment.particles[head..].iter().any(&mut remove) {
                // Nothing lands, or only a run at the head (a stream reaching its cup): the
                // segment stays one piece, so it keeps its particles' buffer and its id.
                removed.extend(segment.particles.drain(..head));
                if !segment.particles.is_empty() {
                    self.segments.push(segment);
                }
                continue;
            }
            let mut runs: Vec<Vec<KeyParticle>> = Vec::new();
            let mut run = Vec::new();
            for p in segment.particles {
                if remove(&p) {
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
            let last = runs.len().saturating_sub(1);
            split |= last > 0;
            for (i, particles) in runs.into_iter().enumerate() {
                let id = if i == last {
                    segment.id
                } else {
                    self.fresh_id()
                };
                self.segments.push(Segment { id, particles });
            }
        }
        if split {
            // Pieces cut off a head got fresh (larger) ids: restore id order.
            self.segments.sort_by_key(|s| s.id);
        }
    }
}
