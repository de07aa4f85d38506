//! The world's read-outs of what happened: its event log, transfers and marks (kept by
//! [`Journal`](crate::events::Journal)).

use std::collections::BTreeMap;

use super::World;
use crate::error::PourError;
use crate::events::{Event, Sink, Source};
use crate::handles::ContainerId;
use crate::ledger::Total;

impl World {
    /// The events numbered `from` on, oldest first, as far as the log still keeps them. Events
    /// are numbered from 0 in the order they happened, dropped ones included, so
    /// `events_since(n)` after reading [`event_count`](Self::event_count) `n` gives what
    /// happened since; a step's own are the last [`StepStats::events`](super::StepStats::events).
    /// The log keeps the newest [`limits::MAX_EVENTS`](crate::limits::MAX_EVENTS).
    ///
    /// ```
    /// use pourkit::{EventKind, TapParams, World, WorldParams};
    /// let mut world = World::new(WorldParams::default())?;
    /// let tap = world.add_tap(TapParams { open: false, ..Default::default() })?;
    /// let seen = world.event_count();
    /// world.set_tap_open(tap, true)?;
    /// let stats = world.step(1.0 / 60.0)?;
    /// let kinds: Vec<_> = world.events_since(seen).map(|e| e.kind).collect();
    /// assert_eq!(kinds, [EventKind::TapOpened { tap }]);
    /// assert_eq!(stats.events, 0); // nothing landed yet
    /// # Ok::<(), pourkit::PourError>(())
    /// ```
    pub fn events_since(&self, from: u64) -> impl Iterator<Item = &Event> + '_ {
        self.journal.since(from)
    }

    /// Events recorded since the world was made, dropped ones included.
    #[must_use]
    pub fn event_count(&self) -> u64 {
        self.journal.count()
    }

    /// Events dropped from the front of the log to keep it within
    /// [`limits::MAX_EVENTS`](crate::limits::MAX_EVENTS).
    #[must_use]
    pub fn events_dropped(&self) -> u64 {
        self.journal.dropped()
    }

    /// Volume moved from each source to each sink since the world was made, m³, in a fixed
    /// order; pairs that never moved anything are left out. It balances with the
    /// [`ledger`](Self::ledger): the pairs into [`Sink::Spilled`] add up to its `spilled`, those
    /// from [`Source::Initial`] to its `initial`; what each source let go
    /// ([`released`](Self::released)) is what it delivered here plus what of it is still
    /// falling ([`falling_by_source`](Self::falling_by_source)); and a container holds what came
    /// into it less what it let go.
    pub fn transfers(&self) -> impl Iterator<Item = (Source, Sink, f64)> + '_ {
        self.journal.transfers()
    }

    /// Volume each source let go since the world was made, m³: what a tap emitted, what a
    /// container poured (and held when it was removed), what was put in at set-up
    /// ([`Source::Initial`]).
    pub fn released(&self) -> impl Iterator<Item = (Source, f64)> + '_ {
        self.journal.released()
    }

    /// Volume falling now by the source it left, m³ (particles and droplets, and liquid waiting
    /// in outlets), in source order: the ledger's `falling`, split.
    #[must_use]
    pub fn falling_by_source(&self) -> Vec<(Source, f64)> {
        let mut by: BTreeMap<Source, Total> = BTreeMap::new();
        let mut add = |from: Source, volume: f64| {
            if volume != 0.0 {
                by.entry(from).or_default().add(volume);
            }
        };
        for p in self.streams.particles() {
            add(p.at.from, p.volume());
        }
        for p in &self.dense.particles {
            add(p.at.from, p.volume);
        }
        for (id, t) in &self.taps {
            add(Source::Tap(id), t.outlet.pending);
        }
        for (id, c) in &self.containers {
            for o in c.outlets() {
                add(Source::Container(id), o.pending);
            }
        }
        by.into_iter().map(|(s, t)| (s, t.value())).collect()
    }

    /// Sets a mark at `volume` m³ on container `id`: each time its held volume rises to the mark
    /// or falls below it during a step, an [`EventKind::MarkCrossed`](crate::EventKind) is
    /// recorded. Returns the mark's index among the container's marks (0 for its first).
    ///
    /// # Errors
    /// `UnknownContainer`; a volume not finite or outside `[0, what the cavity holds]`
    /// (`OutOfRange` naming `volume`); `TooLarge` past
    /// [`limits::MAX_MARKS`](crate::limits::MAX_MARKS) marks on the container.
    pub fn add_mark(&mut self, id: ContainerId, volume: f64) -> Result<usize, PourError> {
        crate::limits::VOLUME.check(volume)?;
        let holds = self.container(id)?.cavity().volume();
        if volume > holds {
            return Err(PourError::OutOfRange {
                argument: "volume",
                value: volume,
                min: 0.0,
                max: holds,
            });
        }
        self.journal.add_mark(id, volume)
    }

    /// The volumes of container `id`'s marks, m³, in the order they were added.
    ///
    /// # Errors
    /// `UnknownContainer`.
    pub fn marks(&self, id: ContainerId) -> Result<Vec<f64>, PourError> {
        self.container(id)?;
        Ok(self.journal.marks_of(id).collect())
    }
}
