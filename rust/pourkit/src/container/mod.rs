//! Containers: the cavity that holds liquid, the level of a held volume, its slosh and swirl,
//! pouring over the lip.
//!
//! Held liquid is a volume under a plane: given the cavity (a closed mesh in the container's
//! frame) and the plane's normal in that frame (world up, tilted by the slosh),
//! [`Solid::level_for_volume`] places the plane, and [`Cavity::capacity`] says how much stays in
//! before the liquid reaches the rim.
//!
//! - [`cavity`]: [`Solid`] (a validated closed mesh and its volume queries) and [`Cavity`]
//!   (a solid plus the faces of its opening and the rim around them).
//! - [`level`]: volume below a plane, cross-section area, and the level for a volume.
//! - [`primitives`]: cups, beakers, cones, boxes and spheres built to exact volumes.
//! - [`slosh`]: the first sloshing mode, a damped oscillator per horizontal axis, stepped
//!   exactly; [`surface`]: the free surface, its plane bent by the swirl.
//! - `centroid`: the centre of mass of the liquid under a plane
//!   ([`Solid::centroid_below`]); `section`: a plane's cross-section, its centroid and mean
//!   square radius ([`Solid::section`]).
//! - [`plume`]: colour spread, the fresh part of the held liquid that has not mixed in yet.
//! - `body`: [`Container`], a cavity on a pose track holding a volume (`body/pour.rs`: what
//!   leaves it, piece by piece); `pour_step`: its outflow over a step, integrated in time;
//!   `outflow`: the laws (the weir over the rim, the orifice law through a submerged opening,
//!   the draining column's speed, the flooding limit); [`hole`]: holes in its wall.

mod body;
pub mod cavity;
mod centroid;
pub mod hole;
pub mod level;
mod outflow;
pub mod plume;
mod pour_step;
pub mod primitives;
mod saved;
mod section;
pub mod slosh;
pub mod surface;

pub use body::{
    Container, ContainerParams, MAX_MARKS, WATER_CAPILLARY_LENGTH, meniscus_height, meniscus_slope,
};
pub use cavity::{Cavity, Opening, Solid};
pub use hole::{Hole, MAX_HOLES};
pub use level::Level;
pub use outflow::WEIR_COEFFICIENT;
pub use plume::Plume;
pub use section::Section;
pub use surface::{Paraboloid, Surface};
