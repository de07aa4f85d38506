//! pourkit: liquid poured by hand, cheaply enough for every frame.
//!
//! Liquid is held or falling. Held liquid (in containers) is a volume under a plane that
//! sloshes when its container accelerates and swirls when it spins. Falling liquid, from taps, is a few *key particles* per *segment* (one unbroken
//! piece of stream), its volume lying between them: a new key particle is made only when the
//! newest one has moved `D` from its outlet (the seed paper's generation rule), and where a
//! stream crosses a surface in a step, what lands is the part of it that crossed
//! ([`Delivery`]). The seed's old
//! dense particle cloud is kept as a baseline behind the same [`World`].
//!
//! Where falling liquid lands fast on held liquid or the ground, a few seeded *droplets* (lone
//! key particles, [`World::droplets`]) splash up with a small part of its volume and fall back;
//! a segment that no outlet feeds any more breaks into drops where it has stretched past the
//! Rayleigh–Plateau length ([`SplashParams`], [`BreakUpParams`]; both on by default).
//!
//! Particles move under gravity by time-corrected position Verlet, so a trajectory does not
//! depend on the frame timing. Volumes are f64 and the [`Ledger`] balances at every step:
//! emitted = held + falling + spilled. The same calls give the same state, bit for bit.
//!
//! Positions are f32 relative to the world's [`origin`](World::origin) and f64 when absolute
//! (see [`origin`]): a lab 10 km from zero placed with [`World::add_tap_at`] and
//! [`World::add_container_at`] (or with [`WorldParams::origin`] set) gets an origin beside it
//! and computes as a lab at zero does; a lab near zero has its origin at zero, where local and
//! absolute positions are the same numbers. Read-outs (poses, particles, meshes) are local;
//! [`World::to_absolute`] and [`World::to_local`] convert.
//!
//! ```
//! use pourkit::{FallingModel, TapParams, World, WorldParams};
//! let params = WorldParams { model: FallingModel::KeyParticles, join_distance: 0.05, ..Default::default() };
//! let mut world = World::new(params)?;
//! let tap = world.add_tap(TapParams { flow_rate: 30e-6, ..Default::default() })?;
//! for _ in 0..120 {
//!     world.step(1.0 / 60.0)?;
//! }
//! world.set_tap_open(tap, false)?;
//! assert!(world.ledger().spilled > 0.0);
//! # Ok::<(), pourkit::PourError>(())
//! ```

mod catch;
mod collide;
pub mod container;
pub(crate) mod curve;
mod dense;
pub mod envelope;
mod error;
mod events;
mod handles;
mod integrate;
mod ledger;
pub mod limits;
pub mod mesh;
pub mod mesh_cache;
pub mod meshing;
mod mix;
pub mod origin;
mod outlet;
mod params;
pub mod pose;
mod react;
pub mod scene;
mod species;
pub mod spread;
mod stream;
mod tap;
mod world;

pub use container::{Cavity, Container, ContainerParams, Hole, Opening, Solid};
pub use envelope::{EnvelopeParams, Outlet, StreamPoint};
pub use error::{PourError, finite_vec, unit_interval};
pub use events::{EMPTY_VOLUME, Event, EventKind, Sink, Source};
pub use glam;
pub use handles::{ContainerId, SegmentId, TapId};
pub use ledger::Ledger;
pub use mesh::MeshBuffers;
pub use mix::{Composition, Concentrations, MAX_SPECIES};
pub use params::{
    BreakUpParams, Delivery, FallingModel, LiquidParams, SplashParams, TapParams, WorldParams,
};
pub use pose::{OneEuroParams, Pose, PoseTrack, TrackParams};
pub use react::{MAX_REACTIONS, MAX_TOTAL_ORDER, Reaction};
pub use scene::{Role, SceneMesh, SceneParams};
pub use stream::{KeyParticle, Segment};
pub use tap::Tap;
pub use world::{FORMAT_VERSION, StepStats, World};
