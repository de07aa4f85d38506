//! `pourkit.TapId` and `pourkit.ContainerId`: a core handle plus the tag of the world that made
//! it, so a handle given to another world is refused by name instead of silently naming
//! whatever sits in the same slot there.

use std::sync::atomic::{AtomicU64, Ordering};

use pourkit::{ContainerId, TapId};
use pyo3::prelude::*;

use crate::errors::{Error, Result};

/// Tags of worlds: each `pourkit.World` takes the next one when it is made.
static NEXT_WORLD: AtomicU64 = AtomicU64::new(1);

/// A fresh world tag, never given before in this process.
pub(crate) fn new_world_tag() -> u64 {
    NEXT_WORLD.fetch_add(1, Ordering::Relaxed)
}

/// A Python class wrapping a core handle and its world's tag: frozen, compared and hashed by
/// value.
macro_rules! py_handle {
    ($py:ident, $core:ty, $name:literal, $doc:literal, $made_by:literal) => {
        #[doc = $doc]
        #[pyclass(name = $name, module = "pourkit._core", frozen, eq, hash, skip_from_py_object)]
        #[derive(Clone, Copy, PartialEq, Eq, Hash)]
        pub(crate) struct $py {
            pub(crate) id: $core,
            pub(crate) world: u64,
        }

        #[pymethods]
        impl $py {
            fn __repr__(&self) -> String {
                self.id.to_string()
            }
        }

        impl $py {
            /// The core handle of `value`, which must be one of these made by the world tagged
            /// `world`; `argument` names it in the error.
            pub(crate) fn of(
                value: &Bound<'_, PyAny>,
                argument: &str,
                world: u64,
            ) -> Result<$core> {
                let handle = value.cast::<$py>().map_err(|_| {
                    Error::Type(format!(
                        "{argument} must be a {} (as {} returns), got {}",
                        $name,
                        $made_by,
                        crate::args::type_name(value)
                    ))
                })?;
                let handle = handle.get();
                if handle.world == world {
                    Ok(handle.id)
                } else {
                    Err(Error::Key(format!(
                        "{argument} {} belongs to another world",
                        handle.id
                    )))
                }
            }
        }
    };
}

py_handle!(
    PyTapId,
    TapId,
    "TapId",
    "A handle to a tap of a world; valid in that world until the tap is removed.",
    "World.add_tap"
);
py_handle!(
    PyContainerId,
    ContainerId,
    "ContainerId",
    "A handle to a container of a world; valid in that world until the container is removed.",
    "World.add_container"
);
