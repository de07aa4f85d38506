//! The one error type of the core: every variant names the argument at fault and its value, so
//! the bindings can turn it into a Python exception without adding context.

use crate::handles::{ContainerId, TapId};

/// Why a call into the world was refused. A refused call has changed nothing.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum PourError {
    /// A number was NaN or infinite.
    #[error("{argument} must be finite, got {}", Shown(*value))]
    NotFinite {
        /// The argument's name, as the Python keyword spells it.
        argument: &'static str,
        /// The offending value (a vector reports its first non-finite component).
        value: f64,
    },
    /// A number had to be strictly positive.
    #[error("{argument} must be greater than 0, got {}", Shown(*value))]
    NotPositive {
        /// The argument's name.
        argument: &'static str,
        /// The offending value.
        value: f64,
    },
    /// A number must not be negative.
    #[error("{argument} must not be negative, got {}", Shown(*value))]
    Negative {
        /// The argument's name.
        argument: &'static str,
        /// The offending value.
        value: f64,
    },
    /// A number lay outside its allowed closed range.
    #[error("{argument} must lie in [{}, {}], got {}", Shown(*min), Shown(*max), Shown(*value))]
    OutOfRange {
        /// The argument's name.
        argument: &'static str,
        /// The offending value.
        value: f64,
        /// Smallest allowed value.
        min: f64,
        /// Largest allowed value.
        max: f64,
    },
    /// A direction had zero length, so it points nowhere.
    #[error("{argument} must be a non-zero vector, got [{}, {}, {}]", value[0], value[1], value[2])]
    ZeroVector {
        /// The argument's name.
        argument: &'static str,
        /// The offending vector.
        value: [f32; 3],
    },
    /// The tap id does not name a tap of this world (never made here, or removed).
    #[error("unknown tap {0}")]
    UnknownTap(TapId),
    /// The container id does not name a container of this world.
    #[error("unknown container {0}")]
    UnknownContainer(ContainerId),
    /// No species of this name (or index) is registered in this world.
    #[error("no species named {0:?} is registered (World.add_species registers one)")]
    UnknownSpecies(String),
    /// A species could not be registered: its name is taken or empty, or the world already
    /// has [`MAX_SPECIES`](crate::MAX_SPECIES).
    #[error("species name {name:?} refused: {reason}")]
    BadSpecies {
        /// The name asked for.
        name: String,
        /// Why it was refused.
        reason: &'static str,
    },
    /// A reaction was refused: no reactant, a species twice on one side, an order for a
    /// species that is not a reactant, a total order past 4, or the world already holds
    /// [`MAX_REACTIONS`](crate::MAX_REACTIONS).
    #[error("reaction refused: {0}")]
    BadReaction(&'static str),
    /// A cavity mesh was refused: not watertight, inconsistently oriented, degenerate, or
    /// without an opening. `reason` says which and where (a vertex, edge or face index).
    #[error("bad cavity mesh (vertices, faces): {reason}")]
    BadMesh {
        /// What is wrong, with the indices involved.
        reason: String,
    },
    /// A rotation quaternion was zero (or too small to normalise), so it names no rotation.
    #[error("{argument} must be a non-zero quaternion, got [{}, {}, {}, {}]", value[0], value[1], value[2], value[3])]
    ZeroQuaternion {
        /// The argument's name.
        argument: &'static str,
        /// The offending quaternion (x, y, z, w).
        value: [f32; 4],
    },
    /// A pose sample's time was earlier than the last sample already fed.
    #[error(
        "pose time {time} s is before the last sample's {last} s: tracks must not go back in time"
    )]
    TimeBackwards {
        /// The offending sample's time, s.
        time: f64,
        /// The last accepted sample's time, s.
        last: f64,
    },
    /// A request would make more than a resource limit allows (see
    /// [`limits`](crate::limits)): refused before anything is allocated.
    #[error("{what}: {asked} asked for, at most {limit} allowed")]
    TooLarge {
        /// What was asked for (e.g. "vertices of dense_particle_spheres").
        what: &'static str,
        /// How many.
        asked: u64,
        /// The limit.
        limit: u64,
    },
    /// A hole of a container was refused (its index in `holes`); nothing was added.
    #[error("holes[{index}]: {error}")]
    InHole {
        /// The 0-based index in `holes`.
        index: usize,
        /// Why it was refused.
        error: Box<PourError>,
    },
    /// Bytes given to [`World::load`](crate::World::load) that are not a world it can load:
    /// not a pourkit save, corrupted or cut short, written by another format version, or
    /// describing a state no world can be in.
    #[error("data is not a saved world this pourkit can load: {reason}")]
    BadSave {
        /// What is wrong with them.
        reason: String,
    },
    /// A row of a recorded track was refused; nothing of the track was applied.
    #[error("track row {row}: {error}")]
    InTrack {
        /// The 0-based row.
        row: usize,
        /// Why it was refused.
        error: Box<PourError>,
    },
}

/// A value in a message as its user wrote it: one that is exactly an `f32` (an argument stored
/// as one) in `f32`'s shortest form, so `-0.04` reads `-0.04`, not `-0.03999999910593033`.
struct Shown(f64);

impl core::fmt::Display for Shown {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        #[allow(clippy::cast_possible_truncation)] // compared back just below
        let narrow = self.0 as f32;
        if self.0.is_finite() && f64::from(narrow) == self.0 {
            write!(f, "{narrow}")
        } else {
            write!(f, "{}", self.0)
        }
    }
}

/// Checks a scalar is finite.
pub(crate) fn finite(argument: &'static str, value: f64) -> Result<f64, PourError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(PourError::NotFinite { argument, value })
    }
}

/// Checks a scalar is finite and strictly positive.
pub(crate) fn positive(argument: &'static str, value: f64) -> Result<f64, PourError> {
    if finite(argument, value)? > 0.0 {
        Ok(value)
    } else {
        Err(PourError::NotPositive { argument, value })
    }
}

/// Checks a scalar is finite and not negative.
pub(crate) fn non_negative(argument: &'static str, value: f64) -> Result<f64, PourError> {
    if finite(argument, value)? >= 0.0 {
        Ok(value)
    } else {
        Err(PourError::Negative { argument, value })
    }
}

/// Checks every component of a vector is finite; used by the bindings too.
///
/// # Errors
/// [`PourError::NotFinite`] naming `argument` and the first non-finite component.
pub fn finite_vec(argument: &'static str, value: &[f32]) -> Result<(), PourError> {
    match value.iter().find(|c| !c.is_finite()) {
        Some(&bad) => Err(PourError::NotFinite {
            argument,
            value: f64::from(bad),
        }),
        None => Ok(()),
    }
}

/// Checks every component is finite and lies in `[0, 1]` (colours); the one home of that rule,
/// used by the bindings for colours that only they see.
///
/// # Errors
/// [`PourError::NotFinite`] or [`PourError::OutOfRange`] naming `argument` and the first bad
/// component.
pub fn unit_interval(argument: &'static str, value: &[f32]) -> Result<(), PourError> {
    finite_vec(argument, value)?;
    match value.iter().find(|c| !(0.0..=1.0).contains(*c)) {
        Some(&bad) => Err(PourError::OutOfRange {
            argument,
            value: f64::from(bad),
            min: 0.0,
            max: 1.0,
        }),
        None => Ok(()),
    }
}

/// Checks a scalar is finite and lies in `[min, max]`.
pub(crate) fn in_range(
    argument: &'static str,
    value: f64,
    min: f64,
    max: f64,
) -> Result<f64, PourError> {
    if (min..=max).contains(&finite(argument, value)?) {
        Ok(value)
    } else {
        Err(PourError::OutOfRange {
            argument,
            value,
            min,
            max,
        })
    }
}
