//! pourkit's core in WebAssembly, with a JavaScript API made by wasm-bindgen.
//!
//! The names are the Python API's (`World`, `add_tap`, `add_container`, `set_pose`,
//! `feed_pose`, `feed_track`, `step`, `ledger`, `scene_meshes`, ...), keywords become an
//! options object (`new World({ model: "dense_particles", join_distance: 0.02 })`), and
//! read-outs are typed arrays, flat (`x, y, z, x, y, z, ...`). Errors are exceptions with the
//! core's message ([`args`]'s docs say which kind). `scripts/wasm` builds it into `web/pkg/`:
//!
//! ```js
//! import init, { World, Cavity } from "./pkg/pourkit_wasm.js";
//! await init();
//! const world = new World({ join_distance: 0.02 });
//! world.add_tap([0, 0.35, 0], { speed: 0.5, flow_rate: 30e-6 });
//! const cup = world.add_container(Cavity.cup(0.04, 0.1), { position: [0, 0.05, 0] });
//! for (let i = 0; i < 120; i++) world.step(1 / 60);
//! console.log(world.volume(cup), world.ledger().relative_imbalance());
//! ```

mod args;
mod cavity;
mod readouts;
mod world;

pub use cavity::Cavity;
pub use readouts::{ContainerId, Ledger, SceneMesh, StepStats, TapId};
pub use world::World;
