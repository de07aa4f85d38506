//! The drawn scene of a world (`pourkit::scene::assemble`, the one assembly the renderer and
//! the glTF export draw), kept as a snapshot whose meshes are copied into the caller's buffers.

use std::ffi::c_char;

use pourkit::glam::{DVec3, Vec2, Vec4};
use pourkit::{EnvelopeParams, Role, SceneMesh, SceneParams};

use crate::live::{Live, buffer, out};
use crate::status::{Failure, Outcome, PourkitStatus, guard};
use crate::world::{PourkitWorld, read};

/// A scene (opaque): the meshes of a world at one moment, made by `pourkit_scene_create` and
/// freed by `pourkit_scene_destroy`. It owns its meshes: stepping or freeing the world leaves
/// it as it was.
pub struct PourkitScene(Vec<SceneMesh>);

static SCENES: Live = Live::new("scene");

/// `POURKIT_ROLE_*`: how a mesh of the scene is drawn.
#[repr(u32)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PourkitRole {
    /// The floor: opaque.
    Ground = 0,
    /// A container's wall: mostly clear.
    Glass = 1,
    /// The liquid a container holds.
    HeldLiquid = 2,
    /// The envelope of one segment of falling liquid.
    Stream = 3,
    /// Every splash droplet, one mesh.
    Droplets = 4,
    /// The dense particles, one mesh of small spheres.
    DenseParticles = 5,
    /// A container's graduation marks, on its glass.
    Marks = 6,
}

impl From<Role> for PourkitRole {
    fn from(role: Role) -> Self {
        match role {
            Role::Ground => Self::Ground,
            Role::Glass => Self::Glass,
            Role::HeldLiquid => Self::HeldLiquid,
            Role::Stream => Self::Stream,
            Role::Droplets => Self::Droplets,
            Role::DenseParticles => Self::DenseParticles,
            Role::Marks => Self::Marks,
        }
    }
}

/// The core's name of a role (`"held_liquid"`, as glTF material names spell it), a static
/// NUL-terminated string; `"unknown"` for a value that is no role.
#[unsafe(no_mangle)]
pub extern "C" fn pourkit_role_name(role: u32) -> *const c_char {
    let name: &'static std::ffi::CStr = match role {
        0 => c"ground",
        1 => c"glass",
        2 => c"held_liquid",
        3 => c"stream",
        4 => c"droplets",
        5 => c"dense_particles",
        6 => c"marks",
        _ => c"unknown",
    };
    name.as_ptr()
}

/// What to draw and how (the core's `SceneParams`; `ground_centre` absolute). Fill it with
/// `pourkit_scene_params_default`.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct PourkitSceneParams {
    /// Draw the ground quad. Default 1.
    pub ground: u8,
    /// Centre of the ground quad, absolute (x, z), m. Default (0, 0).
    pub ground_centre: [f64; 2],
    /// Side of the ground quad, m. Default 4.
    pub ground_size: f32,
    /// Ground colour, linear RGBA.
    pub ground_color: [f32; 4],
    /// Draw the containers' glass. Default 1.
    pub glass: u8,
    /// Glass wall thickness, m. Default 0.002.
    pub glass_thickness: f32,
    /// Glass tint, linear RGBA.
    pub glass_color: [f32; 4],
    /// Draw liquid: held bodies, streams, droplets, dense particles. Default 1.
    pub liquid: u8,
    /// Edge length of the held liquid's surface triangles, m. Default 0.005.
    pub surface_spacing: f32,
    /// Sides of the streams' tubes. Default 12.
    pub sides: u32,
    /// Rings between key particles. Default 4.
    pub rings_between: u32,
    /// Rings in each end cap. Default 3.
    pub cap_rings: u32,
    /// Radius of each dense particle's sphere, m. Default 0.00125.
    pub particle_radius: f32,
}

/// Writes the core's default scene parameters into `*params`.
///
/// # Safety
/// `params` must be NULL or point to a writable `PourkitSceneParams`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn pourkit_scene_params_default(
    params: *mut PourkitSceneParams,
) -> PourkitStatus {
    guard(
        || (),
        || {
            let d = SceneParams::default();
            let c = d.ground_centre.as_dvec2();
            // SAFETY: the caller's promise.
            *unsafe { out(params, "params") }? = PourkitSceneParams {
                ground: u8::from(d.ground),
                ground_centre: c.to_array(),
                ground_size: d.ground_size,
                ground_color: d.ground_color.to_array(),
                glass: u8::from(d.glass),
                glass_thickness: d.glass_thickness,
                glass_color: d.glass_color.to_array(),
                liquid: u8::from(d.liquid),
                surface_spacing: d.surface_spacing,
                sides: d.envelope.sides,
                rings_between: d.envelope.rings_between,
                cap_rings: d.envelope.cap_rings,
                particle_radius: d.particle_radius,
            };
            Ok(())
        },
    )
}

/// Assembles the scene of `world` now with `params` (NULL: the defaults) into `*scene`:
/// the ground, each container's glass and liquid, each stream, the droplets and the dense
/// particles, empty meshes left out. Vertex positions are m relative to the world's origin
/// (`pourkit_world_origin`). `POURKIT_STATUS_TOO_LARGE` past 2^23 vertices.
///
/// # Safety
/// `params` must be NULL or point to a readable `PourkitSceneParams`; `scene` must be NULL or
/// point to a writable pointer.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn pourkit_scene_create(
    world: *const PourkitWorld,
    params: *const PourkitSceneParams,
    scene: *mut *mut PourkitScene,
) -> PourkitStatus {
    read(world, |w| {
        // SAFETY: the caller's promises.
        let (scene, p) = unsafe { (out(scene, "scene")?, params.as_ref()) };
        let params = match p {
            None => SceneParams::default(),
            Some(p) => {
                let [x, z] = p.ground_centre;
                let centre = w.checked_local("ground_centre", DVec3::new(x, 0.0, z))?;
                SceneParams {
                    ground: p.ground != 0,
                    ground_centre: Vec2::new(centre.x, centre.z),
                    ground_size: p.ground_size,
                    ground_color: Vec4::from_array(p.ground_color),
                    glass: p.glass != 0,
                    glass_thickness: p.glass_thickness,
                    glass_color: Vec4::from_array(p.glass_color),
                    liquid: p.liquid != 0,
                    surface_spacing: p.surface_spacing,
                    envelope: EnvelopeParams {
                        sides: p.sides,
                        rings_between: p.rings_between,
                        cap_rings: p.cap_rings,
                        ..EnvelopeParams::default()
                    },
                    particle_radius: p.particle_radius,
                    // Not in the C ABI yet: marks and the meniscus are drawn from Rust and Python.
                    graduations: None,
                    meniscus: None,
                }
            }
        };
        let meshes = pourkit::scene::assemble(w, &params)?;
        *scene = SCENES.insert(PourkitScene(meshes));
        Ok(())
    })
}

/// Frees a scene (NULL: nothing happens).
///
/// # Safety
/// No other thread may use the scene meanwhile.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn pourkit_scene_destroy(scene: *mut PourkitScene) -> PourkitStatus {
    // SAFETY: the caller keeps other threads off it.
    guard(|| (), || unsafe { SCENES.remove(scene, "scene") })
}

/// Runs `body` on the scene at `scene`.
fn read_scene(
    scene: *const PourkitScene,
    body: impl FnOnce(&[SceneMesh]) -> Outcome,
) -> PourkitStatus {
    guard(
        || (),
        || {
            // SAFETY: one thread at a time per scene (the documented rule).
            let s = unsafe { SCENES.get(scene, "scene") }?;
            body(&s.0)
        },
    )
}

/// The mesh `index` of `meshes`, refused past the end.
fn mesh(meshes: &[SceneMesh], index: usize) -> Result<&SceneMesh, Failure> {
    meshes.get(index).ok_or_else(|| {
        Failure::bad(format!(
            "index must be below the scene's {} meshes, got {index}",
            meshes.len()
        ))
    })
}

/// How many meshes the scene has.
///
/// # Safety
/// `count` must be NULL or point to a writable size_t.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn pourkit_scene_mesh_count(
    scene: *const PourkitScene,
    count: *mut usize,
) -> PourkitStatus {
    read_scene(scene, |meshes| {
        // SAFETY: the caller's promise.
        *unsafe { out(count, "count") }? = meshes.len();
        Ok(())
    })
}

/// One mesh's counts and role: what buffers `pourkit_scene_mesh_copy` needs.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct PourkitMeshInfo {
    /// How it is drawn.
    pub role: PourkitRole,
    /// Vertices (each a position, a normal and a colour).
    pub vertex_count: usize,
    /// Indices: 3 per triangle.
    pub index_count: usize,
    /// Bytes of its name, without the NUL.
    pub name_length: usize,
}

/// Mesh `index`'s role and counts.
///
/// # Safety
/// `info` must be NULL or point to a writable `PourkitMeshInfo`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn pourkit_scene_mesh_info(
    scene: *const PourkitScene,
    index: usize,
    info: *mut PourkitMeshInfo,
) -> PourkitStatus {
    read_scene(scene, |meshes| {
        let m = mesh(meshes, index)?;
        // SAFETY: the caller's promise.
        *unsafe { out(info, "info") }? = PourkitMeshInfo {
            role: m.role.into(),
            vertex_count: m.mesh.positions.len(),
            index_count: 3 * m.mesh.indices.len(),
            name_length: m.name.len(),
        };
        Ok(())
    })
}

/// Copies mesh `index`'s name (UTF-8, unique in the scene: `ground`, `<container> glass`,
/// `<container> liquid`, `stream <id>`, `droplets`, `particles`) into `name`, `length` bytes
/// with the NUL; `POURKIT_STATUS_BUFFER_TOO_SMALL` (nothing written) below
/// `name_length + 1`.
///
/// # Safety
/// `name` must be NULL or point to `length` writable bytes.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn pourkit_scene_mesh_name(
    scene: *const PourkitScene,
    index: usize,
    name: *mut c_char,
    length: usize,
) -> PourkitStatus {
    read_scene(scene, |meshes| {
        let m = mesh(meshes, index)?;
        let needed = m.name.len() + 1;
        // SAFETY: the caller's promise of `length` bytes.
        let buffer = unsafe { buffer(name.cast::<u8>(), length, needed, "name") }?
            .ok_or_else(|| Failure::null("name"))?;
        buffer[..needed - 1].copy_from_slice(m.name.as_bytes());
        buffer[needed - 1] = 0;
        Ok(())
    })
}

/// Copies mesh `index` into the caller's buffers: `positions` (3 floats a vertex, m, relative
/// to the world's origin), `normals` (3 floats a vertex, unit), `colors` (4 floats a vertex,
/// linear RGBA) with room for `vertex_capacity` vertices each, and `indices` (3 a triangle,
/// counter-clockwise seen from the front) with room for `index_capacity`. Any of the four may
/// be NULL to skip it; a capacity below the mesh's count (`pourkit_scene_mesh_info`) for a
/// buffer given is `POURKIT_STATUS_BUFFER_TOO_SMALL`, with nothing written.
///
/// # Safety
/// Each buffer must be NULL or hold its capacity of writable entries.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn pourkit_scene_mesh_copy(
    scene: *const PourkitScene,
    index: usize,
    positions: *mut f32,
    normals: *mut f32,
    colors: *mut f32,
    vertex_capacity: usize,
    indices: *mut u32,
    index_capacity: usize,
) -> PourkitStatus {
    read_scene(scene, |meshes| {
        let m = &mesh(meshes, index)?.mesh;
        let (v, i) = (m.positions.len(), m.indices.len());
        // Every capacity is checked before anything is written.
        // SAFETY: the caller's promises of each buffer's capacity.
        let (p, n, c, t) = unsafe {
            (
                buffer(
                    positions.cast::<[f32; 3]>(),
                    vertex_capacity,
                    v,
                    "positions",
                )?,
                buffer(normals.cast::<[f32; 3]>(), vertex_capacity, v, "normals")?,
                buffer(colors.cast::<[f32; 4]>(), vertex_capacity, v, "colors")?,
                buffer(indices, index_capacity, 3 * i, "indices")?,
            )
        };
        if let Some(p) = p {
            p.iter_mut()
                .zip(&m.positions)
                .for_each(|(o, x)| *o = x.to_array());
        }
        if let Some(n) = n {
            n.iter_mut()
                .zip(&m.normals)
                .for_each(|(o, x)| *o = x.to_array());
        }
        if let Some(c) = c {
            c.iter_mut()
                .zip(&m.colors)
                .for_each(|(o, x)| *o = x.to_array());
        }
        if let Some(t) = t {
            t.iter_mut()
                .zip(m.indices.iter().flatten())
                .for_each(|(o, x)| *o = *x);
        }
        Ok(())
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The C names are copies of the core's: the same, role by role.
    #[test]
    fn role_names_are_the_cores() {
        for role in [
            Role::Ground,
            Role::Glass,
            Role::HeldLiquid,
            Role::Stream,
            Role::Droplets,
            Role::DenseParticles,
            Role::Marks,
        ] {
            // SAFETY: a static NUL-terminated string.
            let name = unsafe {
                std::ffi::CStr::from_ptr(pourkit_role_name(PourkitRole::from(role) as u32))
            };
            assert_eq!(name.to_str().ok(), Some(role.name()));
        }
    }
}
