//! pourkit's C ABI, for game engines and phone apps: a thin conversion over the core's API
//! (`pourkit`), which owns every rule (ranges, messages). The header is `include/pourkit.h`,
//! made by cbindgen from this crate (`tests/header.rs` checks it is up to date).
//!
//! Conventions:
//! - Every function returns a [`PourkitStatus`] (`POURKIT_STATUS_OK` = 0), but for
//!   `pourkit_last_error`, `pourkit_status_name` and `pourkit_role_name`. On any other status
//!   nothing was changed and `pourkit_last_error` copies this thread's message (the core's,
//!   naming the argument: `dt must lie in [0.000001, 1], got NaN`).
//! - A world, cavity or scene is an opaque pointer from its `_create`/constructor, freed by its
//!   `_destroy` (NULL is a no-op there). A pointer that is NULL elsewhere is
//!   `POURKIT_STATUS_NULL_POINTER`; one not live (destroyed, made up) `POURKIT_STATUS_UNKNOWN_HANDLE`.
//! - Taps and containers are `uint64_t` handles (the core's `to_bits`): a removed one is
//!   `POURKIT_STATUS_UNKNOWN_HANDLE`. A handle of another world is not told apart from this
//!   world's handle of the same slot: keep each world's handles with it.
//! - Positions given are absolute doubles; positions read out as floats (particles, mesh
//!   vertices) are relative to `pourkit_world_origin`; poses and levels read out are absolute.
//! - Arrays out are copied into the caller's buffers (with their capacity); nothing the
//!   library owns is lent out, so nothing is invalidated by a later call.
//! - No panic crosses the boundary: each entry point catches it (`POURKIT_STATUS_PANIC`); a
//!   world that panicked while changing is poisoned.
//! - Threads: one thread at a time per world or scene; separate worlds on separate threads at
//!   once; a cavity, never changed once made, from any thread.

#![deny(unsafe_op_in_unsafe_fn)]

mod container;
mod live;
mod scene;
mod status;
mod world;

pub use container::{PourkitCavity, PourkitContainerParams, PourkitHole};
pub use scene::{PourkitMeshInfo, PourkitRole, PourkitScene, PourkitSceneParams};
pub use status::PourkitStatus;
pub use world::{
    PourkitDelivery, PourkitLedger, PourkitModel, PourkitStepStats, PourkitTapParams, PourkitWorld,
    PourkitWorldParams,
};
