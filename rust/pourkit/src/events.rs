//! What happened, for a lesson to grade: the events of each step and the transfers between
//! sources and destinations.
//!
//! Falling liquid carries its [`Source`] (the tap or container it left) from its emission
//! through every cut, join, break-up and splash, so where it lands the volume is booked to the
//! pair (source, [`Sink`]): a container it joins, or the ground. The [`Journal`] keeps those
//! pairs' totals (compensated sums, as the ledger keeps its own), what each source let go, and
//! a log of [`Event`]s bounded by [`MAX_EVENTS`](crate::limits::MAX_EVENTS) (the oldest are
//! dropped and counted). The totals balance with the [`Ledger`](crate::Ledger): what a source
//! let go is what it has delivered plus what of it is still falling, and a container holds
//! what came in minus what it let go.

use std::collections::{BTreeMap, BTreeSet, VecDeque};

use crate::handles::{ContainerId, TapId};
use crate::ledger::Total;

/// Below this a container counts as empty, m³ (a microlitre: less than a drop), for
/// [`EventKind::Emptied`].
pub const EMPTY_VOLUME: f64 = 1e-9;

/// Where liquid came from.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, serde::Serialize, serde::Deserialize,
)]
pub enum Source {
    /// Put into a container when the scene was set up, or by
    /// [`World::add_liquid`](crate::World::add_liquid) (the ledger's `initial`).
    Initial,
    /// Emitted by a tap.
    Tap(TapId),
    /// Poured from a container (over its lip or through a hole), or held by it when it was
    /// removed.
    Container(ContainerId),
}

impl Source {
    /// How Python names [`Source::Initial`].
    pub const INITIAL: &'static str = "initial";
}

/// Where liquid went.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, serde::Serialize, serde::Deserialize,
)]
pub enum Sink {
    /// Joined the liquid held by a container.
    Container(ContainerId),
    /// Reached the ground, or left the scene with a removed container (the ledger's `spilled`).
    Spilled,
}

impl Sink {
    /// How Python names [`Sink::Spilled`].
    pub const SPILLED: &'static str = "spilled";
}

/// One thing that happened.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum EventKind {
    /// A tap was opened ([`World::set_tap_open`](crate::World::set_tap_open), or added open).
    TapOpened {
        /// The tap.
        tap: TapId,
    },
    /// A tap was closed.
    TapClosed {
        /// The tap.
        tap: TapId,
    },
    /// Falling liquid joined this container for the first time in its life.
    FirstLiquid {
        /// The container.
        container: ContainerId,
    },
    /// Falling liquid from `from` joined container `into` during the step (one event per pair
    /// and step).
    Poured {
        /// Where it came from.
        from: Source,
        /// The container it joined.
        into: ContainerId,
        /// Volume, m³.
        volume: f64,
    },
    /// Falling liquid from `from` reached the ground during the step (one event per source and
    /// step).
    Spilled {
        /// Where it came from.
        from: Source,
        /// Volume, m³.
        volume: f64,
    },
    /// Liquid left a container over its rim during a step in which liquid from elsewhere also
    /// joined it: it was filled past what it holds.
    Overflowed {
        /// The container.
        container: ContainerId,
        /// Volume that left over the rim during the step, m³.
        volume: f64,
    },
    /// The held volume crossed a mark set with [`World::add_mark`](crate::World::add_mark).
    MarkCrossed {
        /// The container.
        container: ContainerId,
        /// The mark: its index among the container's marks, in the order they were added.
        mark: usize,
        /// The mark's volume, m³.
        volume: f64,
        /// Whether the volume rose to it (from below to at or above), or fell below it.
        rising: bool,
    },
    /// A container that held at least [`EMPTY_VOLUME`] held less after the step.
    Emptied {
        /// The container.
        container: ContainerId,
    },
}

impl EventKind {
    /// The kind's name as Python's event dicts spell it (`"poured"`, `"mark_crossed"`...).
    #[must_use]
    pub fn name(&self) -> &'static str {
        match self {
            Self::TapOpened { .. } => "tap_opened",
            Self::TapClosed { .. } => "tap_closed",
            Self::FirstLiquid { .. } => "first_liquid",
            Self::Poured { .. } => "poured",
            Self::Spilled { .. } => "spilled",
            Self::Overflowed { .. } => "overflowed",
            Self::MarkCrossed { .. } => "mark_crossed",
            Self::Emptied { .. } => "emptied",
        }
    }
}

/// An event and when it happened.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Event {
    /// World time, s: the end of the step it happened in (for a tap opened or closed, the time
    /// of the call).
    pub time: f64,
    /// What happened.
    pub kind: EventKind,
}

/// A volume threshold on a container's held liquid.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
struct Mark {
    container: ContainerId,
    volume: f64,
}

/// The world's record of what happened: the transfer totals, the event log, the marks.
#[derive(Debug, Clone, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub(crate) struct Journal {
    /// Volume moved from each source to each sink since the start.
    transfers: BTreeMap<(Source, Sink), Total>,
    /// Volume each source let go since the start: emitted by a tap, poured by a container (or
    /// held when it was removed), put in at set-up.
    left: BTreeMap<Source, Total>,
    /// The newest events, oldest first.
    log: VecDeque<Event>,
    /// Events dropped from the front of the log to keep it within its limit.
    dropped: u64,
    /// The containers falling liquid has joined.
    entered: BTreeSet<ContainerId>,
    marks: Vec<Mark>,
    /// What landed during the step in progress (empty between steps).
    step: BTreeMap<(Source, Sink), Total>,
}

/// The held volume of each container as a step begins (or ends), m³.
pub(crate) type Volumes = Vec<(ContainerId, f64)>;

/// `container`'s volume in `list`.
fn volume_of(list: &Volumes, container: ContainerId) -> Option<f64> {
    list.iter().find(|(c, _)| *c == container).map(|&(_, v)| v)
}

impl Journal {
    /// Records `kind` at `time`, dropping the oldest event beyond the log's limit.
    pub fn record(&mut self, time: f64, kind: EventKind) {
        if self.log.len() >= crate::limits::MAX_EVENTS {
            self.log.pop_front();
            self.dropped += 1;
        }
        self.log.push_back(Event { time, kind });
    }

    /// Records a tap that was open (`was`) and is now `open` at `time`, if that changed it.
    pub fn tap(&mut self, time: f64, tap: TapId, (was, open): (bool, bool)) {
        if was != open {
            let kind = if open {
                EventKind::TapOpened { tap }
            } else {
                EventKind::TapClosed { tap }
            };
            self.record(time, kind);
        }
    }

    /// Books `volume` that `from` let go.
    pub fn left(&mut self, from: Source, volume: f64) {
        if volume != 0.0 {
            self.left.entry(from).or_default().add(volume);
        }
    }

    /// Books `volume` from `from` that landed in `to` during the step in progress.
    pub fn landed(&mut self, from: Source, to: Sink, volume: f64) {
        if volume != 0.0 {
            self.step.entry((from, to)).or_default().add(volume);
        }
    }

    /// Books a transfer outside a step (liquid put in, a container removed) at once: `from`
    /// lets go of `volume` and `to` receives it.
    pub fn moved(&mut self, from: Source, to: Sink, volume: f64) {
        self.left(from, volume);
        self.deliver(from, to, volume);
    }

    /// Books `volume` that `from` had already let go as delivered to `to` at once (liquid
    /// waiting in a removed container's outlet).
    pub fn deliver(&mut self, from: Source, to: Sink, volume: f64) {
        if volume != 0.0 {
            self.transfers.entry((from, to)).or_default().add(volume);
        }
    }

    /// Ends a step at `time`: books what landed during it and records its events, in this
    /// order: first liquid, pours and spills (by source, then destination), overflows, marks
    /// crossed, emptied containers (each by container). `before` is each container's volume
    /// as the step began, `now` as it ends, `over_rim` what each poured over its rim.
    pub fn end_step(
        &mut self,
        time: f64,
        before: &Volumes,
        now: &Volumes,
        over_rim: &[(ContainerId, f64)],
    ) {
        let step = core::mem::take(&mut self.step);
        // Which containers liquid reached this step, and which from another source: sets, so
        // a world of many containers asks each in log time rather than walking every landing.
        let (mut fed, mut fed_by_other) = (BTreeSet::new(), BTreeSet::new());
        for &(from, to) in step.keys() {
            if let Sink::Container(id) = to {
                fed.insert(id);
                if from != Source::Container(id) {
                    fed_by_other.insert(id);
                }
            }
        }
        for &(id, _) in now {
            if fed.contains(&id) && self.entered.insert(id) {
                self.record(time, EventKind::FirstLiquid { container: id });
            }
        }
        for (&(from, to), volume) in &step {
            let volume = volume.value();
            self.transfers.entry((from, to)).or_default().add(volume);
            let kind = match to {
                Sink::Container(into) => EventKind::Poured { from, into, volume },
                Sink::Spilled => EventKind::Spilled { from, volume },
            };
            self.record(time, kind);
        }
        for &(container, volume) in over_rim {
            if volume > 0.0 && fed_by_other.contains(&container) {
                self.record(time, EventKind::Overflowed { container, volume });
            }
        }
        self.crossings(time, before, now);
        for (&(id, was), &(_, is)) in before.iter().zip(now) {
            if was >= EMPTY_VOLUME && is < EMPTY_VOLUME {
                self.record(time, EventKind::Emptied { container: id });
            }
        }
    }

    /// Records the marks the containers' volumes crossed between `before` and `now`.
    fn crossings(&mut self, time: f64, before: &Volumes, now: &Volumes) {
        let mut counts: Vec<(ContainerId, usize)> = Vec::new();
        let mut crossed = Vec::new();
        for m in &self.marks {
            let index = match counts.iter_mut().find(|(c, _)| *c == m.container) {
                Some((_, n)) => {
                    *n += 1;
                    *n - 1
                }
                None => {
                    counts.push((m.container, 1));
                    0
                }
            };
            let (Some(was), Some(is)) =
                (volume_of(before, m.container), volume_of(now, m.container))
            else {
                continue;
            };
            let rising = was < m.volume && is >= m.volume;
            if rising || (was >= m.volume && is < m.volume) {
                crossed.push(EventKind::MarkCrossed {
                    container: m.container,
                    mark: index,
                    volume: m.volume,
                    rising,
                });
            }
        }
        for kind in crossed {
            self.record(time, kind);
        }
    }

    /// Adds a mark at `volume` to `container`; returns its index among the container's marks.
    ///
    /// # Errors
    /// [`PourError::TooLarge`](crate::PourError::TooLarge) past
    /// [`MAX_MARKS`](crate::limits::MAX_MARKS) marks on the container.
    pub fn add_mark(
        &mut self,
        container: ContainerId,
        volume: f64,
    ) -> Result<usize, crate::PourError> {
        let index = self.marks_of(container).count();
        if index >= crate::limits::MAX_MARKS {
            return Err(crate::PourError::TooLarge {
                what: "marks on a container",
                asked: index as u64 + 1,
                limit: crate::limits::MAX_MARKS as u64,
            });
        }
        self.marks.push(Mark { container, volume });
        Ok(index)
    }

    /// The volumes of `container`'s marks, m³, in the order they were added.
    pub fn marks_of(&self, container: ContainerId) -> impl Iterator<Item = f64> + '_ {
        self.marks
            .iter()
            .filter(move |m| m.container == container)
            .map(|m| m.volume)
    }

    /// Forgets the marks and first liquid of a removed container (its transfers stay).
    pub fn forget(&mut self, id: ContainerId) {
        self.marks.retain(|m| m.container != id);
        self.entered.remove(&id);
    }

    /// Every pair's total since the start, m³, in a fixed order.
    pub fn transfers(&self) -> impl Iterator<Item = (Source, Sink, f64)> + '_ {
        self.transfers
            .iter()
            .map(|(&(from, to), total)| (from, to, total.value()))
    }

    /// What each source let go since the start, m³.
    pub fn released(&self) -> impl Iterator<Item = (Source, f64)> + '_ {
        self.left.iter().map(|(&from, total)| (from, total.value()))
    }

    /// The events numbered `from` on (an event's number counts every event recorded before
    /// it, dropped ones too), oldest first: those still in the log.
    pub fn since(&self, from: u64) -> impl Iterator<Item = &Event> + '_ {
        let skip = from.saturating_sub(self.dropped);
        self.log
            .iter()
            .skip(usize::try_from(skip).unwrap_or(usize::MAX))
    }

    /// Events recorded since the start, dropped ones included: the number the next one gets.
    pub fn count(&self) -> u64 {
        self.dropped + self.log.len() as u64
    }

    /// Events dropped from the front of the log.
    pub fn dropped(&self) -> u64 {
        self.dropped
    }

    /// Refuses a journal read from a saved world that no calls make: negative totals, a log
    /// past its limit, a step in progress, marks past their limit, outside what their
    /// container holds or of a container the world has not (`holds` gives what a known
    /// container's cavity holds, m³).
    pub fn check_loaded(
        &self,
        holds: &dyn Fn(ContainerId) -> Option<f64>,
    ) -> Result<(), crate::PourError> {
        let bad = |reason: &str| crate::PourError::BadSave {
            reason: reason.into(),
        };
        for total in self.transfers.values().chain(self.left.values()) {
            total.check_loaded("a transfer")?;
        }
        if self.log.len() > crate::limits::MAX_EVENTS || !self.step.is_empty() {
            return Err(bad("the event log is past its limit or mid-step"));
        }
        let mut counts: BTreeMap<ContainerId, usize> = BTreeMap::new();
        for m in &self.marks {
            let n = counts.entry(m.container).or_default();
            *n += 1;
            let fits = holds(m.container).is_some_and(|v| (0.0..=v).contains(&m.volume));
            if !fits || *n > crate::limits::MAX_MARKS {
                return Err(bad(
                    "a mark is past its container's cavity or limit, or names none",
                ));
            }
        }
        if !self.entered.iter().all(|&c| holds(c).is_some()) {
            return Err(bad("first liquid names a container the world has not"));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_log_drops_its_oldest_past_its_limit_and_counts_them() {
        let mut journal = Journal::default();
        let tap = TapId::default();
        let limit = crate::limits::MAX_EVENTS;
        for i in 0..limit + 3 {
            journal.record(i as f64, EventKind::TapOpened { tap });
        }
        assert_eq!(journal.dropped(), 3);
        assert_eq!(journal.count(), limit as u64 + 3);
        // Numbers count the dropped ones: the oldest kept is number 3, recorded at t = 3.
        assert_eq!(journal.since(0).next().map(|e| e.time), Some(3.0));
        assert_eq!(journal.since(10).next().map(|e| e.time), Some(10.0));
        assert_eq!(journal.since(journal.count()).count(), 0);
    }
}
