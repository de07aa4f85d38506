//! What the world hands back to JavaScript: handles, the step's statistics, the ledger and
//! the scene's meshes (typed arrays, copied out of the world: none is a view into live state).

use pourkit::scene::SceneMesh as CoreSceneMesh;
use wasm_bindgen::prelude::*;

/// A tap of one world (`World.add_tap` returns it).
#[wasm_bindgen]
#[derive(Clone, Copy)]
pub struct TapId {
    pub(crate) id: pourkit::TapId,
    pub(crate) world: u32,
}

#[wasm_bindgen]
impl TapId {
    /// `TapId(bits)`, the core's name.
    #[wasm_bindgen(js_name = toString)]
    pub fn to_text(&self) -> String {
        self.id.to_string()
    }
}

/// A container of one world (`World.add_container` returns it).
#[wasm_bindgen]
#[derive(Clone, Copy)]
pub struct ContainerId {
    pub(crate) id: pourkit::ContainerId,
    pub(crate) world: u32,
}

#[wasm_bindgen]
impl ContainerId {
    /// `ContainerId(bits)`, the core's name.
    #[wasm_bindgen(js_name = toString)]
    pub fn to_text(&self) -> String {
        self.id.to_string()
    }
}

/// What one step did (Python's `StepStats`; volumes m³).
#[wasm_bindgen]
#[derive(Clone, Copy)]
pub struct StepStats {
    /// Key particles in flight after the step.
    pub key_particles: u32,
    /// Segments after the step.
    pub segments: u32,
    /// Dense particles in flight after the step.
    pub dense_particles: u32,
    /// Splash droplets in flight after the step.
    pub droplets: u32,
    /// Impacts that threw droplets during the step.
    pub splashes: u32,
    /// Breaks of unfed segments into drops during the step.
    pub break_ups: u32,
    /// Volume the taps emitted during the step.
    pub emitted: f64,
    /// Volume that reached the ground during the step.
    pub spilled: f64,
    /// Volume that joined held liquid during the step.
    pub caught: f64,
    /// Volume that left containers over their lips during the step.
    pub poured: f64,
    /// Volume the splashes of the step threw.
    pub splashed: f64,
}

/// A count as JavaScript's number (u32: no world holds four billion particles).
fn count(n: usize) -> u32 {
    u32::try_from(n).unwrap_or(u32::MAX)
}

impl From<pourkit::StepStats> for StepStats {
    fn from(s: pourkit::StepStats) -> Self {
        Self {
            key_particles: count(s.key_particles),
            segments: count(s.segments),
            dense_particles: count(s.dense_particles),
            droplets: count(s.droplets),
            splashes: count(s.splashes),
            break_ups: count(s.break_ups),
            emitted: s.emitted,
            spilled: s.spilled,
            caught: s.caught,
            poured: s.poured,
            splashed: s.splashed,
        }
    }
}

/// Where the world's liquid is, m³: `initial + emitted = held + falling + spilled`.
#[wasm_bindgen]
#[derive(Clone, Copy)]
pub struct Ledger {
    /// Put into containers at set-up (or by a dose).
    pub initial: f64,
    /// Emitted by taps since the start.
    pub emitted: f64,
    /// Held in containers now.
    pub held: f64,
    /// Falling now.
    pub falling: f64,
    /// Reached the ground since the start.
    pub spilled: f64,
}

#[wasm_bindgen]
impl Ledger {
    /// `(initial + emitted) - (held + falling + spilled)`: zero to rounding.
    pub fn imbalance(&self) -> f64 {
        self.core().imbalance()
    }

    /// The imbalance over the volume that entered the world.
    pub fn relative_imbalance(&self) -> f64 {
        self.core().relative_imbalance()
    }
}

impl Ledger {
    fn core(&self) -> pourkit::Ledger {
        pourkit::Ledger {
            initial: self.initial,
            emitted: self.emitted,
            held: self.held,
            falling: self.falling,
            spilled: self.spilled,
            // The volume ledger: reactions do not change volumes.
            reacted: 0.0,
        }
    }
}

impl From<pourkit::Ledger> for Ledger {
    fn from(l: pourkit::Ledger) -> Self {
        Self {
            initial: l.initial,
            emitted: l.emitted,
            held: l.held,
            falling: l.falling,
            spilled: l.spilled,
        }
    }
}

/// One mesh of the scene (`World.scene_meshes`): its name, its role (`ground`, `glass`,
/// `held_liquid`, `stream`, `droplets`, `dense_particles`) and its buffers, world
/// coordinates relative to the world's origin.
#[wasm_bindgen]
pub struct SceneMesh {
    mesh: CoreSceneMesh,
}

#[wasm_bindgen]
impl SceneMesh {
    /// Unique within the scene: `ground`, `<container> glass`, `<container> liquid`,
    /// `stream <segment>`, `droplets`, `particles`.
    #[wasm_bindgen(getter)]
    pub fn name(&self) -> String {
        self.mesh.name.clone()
    }

    /// How it is drawn.
    #[wasm_bindgen(getter)]
    pub fn role(&self) -> String {
        self.mesh.role.name().to_owned()
    }

    /// Vertex positions, flat `x, y, z, ...`, m (a new `Float32Array`).
    #[wasm_bindgen(getter)]
    pub fn positions(&self) -> js_sys::Float32Array {
        floats(self.mesh.mesh.positions.iter().flat_map(|v| v.to_array()))
    }

    /// Unit vertex normals, flat `x, y, z, ...`.
    #[wasm_bindgen(getter)]
    pub fn normals(&self) -> js_sys::Float32Array {
        floats(self.mesh.mesh.normals.iter().flat_map(|v| v.to_array()))
    }

    /// Vertex colours, linear RGBA, flat.
    #[wasm_bindgen(getter)]
    pub fn colors(&self) -> js_sys::Float32Array {
        floats(self.mesh.mesh.colors.iter().flat_map(|v| v.to_array()))
    }

    /// Triangles, flat `a, b, c, ...`, counter-clockwise seen from outside (a `Uint32Array`).
    #[wasm_bindgen(getter)]
    pub fn indices(&self) -> js_sys::Uint32Array {
        let flat: Vec<u32> = self.mesh.mesh.indices.iter().flatten().copied().collect();
        js_sys::Uint32Array::from(flat.as_slice())
    }

    /// Number of vertices.
    #[wasm_bindgen(getter)]
    pub fn vertex_count(&self) -> u32 {
        count(self.mesh.mesh.positions.len())
    }
}

impl From<CoreSceneMesh> for SceneMesh {
    fn from(mesh: CoreSceneMesh) -> Self {
        Self { mesh }
    }
}

/// `items` (components, in order) as a new `Float32Array`.
pub(crate) fn floats(items: impl Iterator<Item = f32>) -> js_sys::Float32Array {
    let flat: Vec<f32> = items.collect();
    js_sys::Float32Array::from(flat.as_slice())
}
