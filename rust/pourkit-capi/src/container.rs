//! Cavities (the primitives and any closed mesh), containers placed in a world, their poses and
//! their read-outs.

use std::ffi::{CStr, c_char};
use std::sync::Arc;

use pourkit::glam::{Quat, Vec3, Vec4};
use pourkit::{
    Cavity, ContainerId, ContainerParams, Hole, OneEuroParams, Opening, Pose, TapParams,
    TrackParams, World,
};

use crate::live::{Live, array, out, slice};
use crate::status::{Failure, Outcome, PourkitStatus, guard};
use crate::world::{PourkitWorld, point, read, write};

/// A cavity (opaque): the shape of a container's inside, made by `pourkit_cavity_*` and freed by
/// `pourkit_cavity_destroy`. Never changed once made: any number of containers, in any worlds
/// and on any threads, may be made of it, and it may be freed as soon as they are (each keeps
/// its own reference).
pub struct PourkitCavity(Arc<Cavity>);

static CAVITIES: Live = Live::new("cavity");

/// Makes a cavity with `make` into `*cavity`.
///
/// # Safety
/// `cavity` must be NULL or point to a writable pointer.
unsafe fn new_cavity(
    cavity: *mut *mut PourkitCavity,
    make: impl FnOnce() -> Result<Cavity, Failure>,
) -> PourkitStatus {
    guard(
        || (),
        || {
            // SAFETY: the caller's promise.
            let cavity = unsafe { out(cavity, "cavity") }?;
            *cavity = CAVITIES.insert(PourkitCavity(Arc::new(make()?)));
            Ok(())
        },
    )
}

/// A cup (`Cavity::cup`): a cylinder of `radius` and `height`, m, of `segments` sides.
///
/// # Safety
/// `cavity` must be NULL or point to a writable pointer.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn pourkit_cavity_cup(
    radius: f32,
    height: f32,
    segments: u32,
    cavity: *mut *mut PourkitCavity,
) -> PourkitStatus {
    // SAFETY: passed on.
    unsafe { new_cavity(cavity, || Ok(Cavity::cup(radius, height, segments)?)) }
}

/// A beaker (`Cavity::beaker`): a cup whose rim dips by `spout_depth`, m, toward +x.
///
/// # Safety
/// `cavity` must be NULL or point to a writable pointer.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn pourkit_cavity_beaker(
    radius: f32,
    height: f32,
    spout_depth: f32,
    segments: u32,
    cavity: *mut *mut PourkitCavity,
) -> PourkitStatus {
    let make = || Ok(Cavity::beaker(radius, height, spout_depth, segments)?);
    // SAFETY: passed on.
    unsafe { new_cavity(cavity, make) }
}

/// A truncated cone (`Cavity::cone`) from `bottom_radius` at y = 0 to `top_radius` at
/// `height`, m.
///
/// # Safety
/// `cavity` must be NULL or point to a writable pointer.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn pourkit_cavity_cone(
    bottom_radius: f32,
    top_radius: f32,
    height: f32,
    segments: u32,
    cavity: *mut *mut PourkitCavity,
) -> PourkitStatus {
    let make = || Ok(Cavity::cone(bottom_radius, top_radius, height, segments)?);
    // SAFETY: passed on.
    unsafe { new_cavity(cavity, make) }
}

/// An open box (`Cavity::cuboid`) of `size`, m (3 floats: x, y, z).
///
/// # Safety
/// `size` must be NULL or point to 3 readable floats; `cavity` must be NULL or point to a
/// writable pointer.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn pourkit_cavity_box(
    size: *const f32,
    cavity: *mut *mut PourkitCavity,
) -> PourkitStatus {
    // SAFETY: the caller's promise of 3 floats; `cavity` passed on.
    unsafe {
        new_cavity(cavity, || {
            let size = Vec3::from_array(array(size, "size")?);
            Ok(Cavity::cuboid(size)?)
        })
    }
}

/// Any closed, watertight, consistently oriented mesh (`Cavity::from_mesh`): `vertex_count`
/// vertices of 3 floats (m), `face_count` triangles of 3 vertex indices; `opening` lists the
/// `opening_count` faces that form the opening, or is NULL for the faces at the top that face
/// up. The arrays are copied; the core checks the mesh and names what is wrong.
///
/// # Safety
/// Each array must be NULL or hold its count of readable entries (3 per vertex and face).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn pourkit_cavity_from_mesh(
    vertices: *const f32,
    vertex_count: usize,
    faces: *const u32,
    face_count: usize,
    opening: *const u32,
    opening_count: usize,
    cavity: *mut *mut PourkitCavity,
) -> PourkitStatus {
    // SAFETY: the caller's promises of the arrays' lengths; `cavity` passed on.
    unsafe {
        new_cavity(cavity, || {
            let vertices = slice(vertices.cast::<[f32; 3]>(), vertex_count, "vertices")?;
            let faces = slice(faces.cast::<[u32; 3]>(), face_count, "faces")?;
            let opening = if opening.is_null() {
                Opening::Top
            } else {
                Opening::Faces(slice(opening, opening_count, "opening")?.to_vec())
            };
            let vertices = vertices.iter().copied().map(Vec3::from_array).collect();
            Ok(Cavity::from_mesh(vertices, faces.to_vec(), opening)?)
        })
    }
}

/// The cavity's volume, m³.
///
/// # Safety
/// `volume` must be NULL or point to a writable double.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn pourkit_cavity_volume(
    cavity: *const PourkitCavity,
    volume: *mut f64,
) -> PourkitStatus {
    guard(
        || (),
        || {
            // SAFETY: a cavity is never changed, so any thread may read it; `volume` is the
            // caller's promise.
            let (c, volume) = unsafe { (CAVITIES.get(cavity, "cavity")?, out(volume, "volume")?) };
            *volume = c.0.volume();
            Ok(())
        },
    )
}

/// Frees a cavity (NULL: nothing happens); containers made of it keep their own.
///
/// # Safety
/// No other thread may use the cavity meanwhile.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn pourkit_cavity_destroy(cavity: *mut PourkitCavity) -> PourkitStatus {
    // SAFETY: the caller keeps other threads off it.
    guard(|| (), || unsafe { CAVITIES.remove(cavity, "cavity") })
}

/// A round hole in a container's wall, in the container's frame.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct PourkitHole {
    /// Centre on the wall, m.
    pub centre: [f32; 3],
    /// Outward normal of the wall there (any non-zero length).
    pub normal: [f32; 3],
    /// Radius, m.
    pub radius: f32,
}

/// A container's parameters (the core's `ContainerParams` and `TrackParams`; the position is
/// absolute). Fill it with `pourkit_container_params_default`.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct PourkitContainerParams {
    /// Where its origin starts, absolute, m. Default (0, 0, 0).
    pub position: [f64; 3],
    /// Its rotation, a quaternion (x, y, z, w; normalised). Default (0, 0, 0, 1).
    pub rotation: [f32; 4],
    /// Liquid in it at set-up, m³ (the ledger's `initial`). Default 0.
    pub volume: f64,
    /// That liquid's colour, linear RGBA in [0, 1].
    pub color: [f32; 4],
    /// A UTF-8 name for scenes (copied), or NULL (default) for `container <n>`, n the number of
    /// containers in the world before it.
    pub name: *const c_char,
    /// How far past the last fed pose the track extrapolates, s, in [0, 10]. Default 0.05.
    pub max_extrapolation: f64,
    /// Whether fed poses are smoothed by the One Euro filter (0: no, the default).
    pub filter: u8,
    /// The filter's cutoff at rest, Hz. Default 1.
    pub filter_min_cutoff: f32,
    /// The filter's β, 1/m. Default 20.
    pub filter_beta: f32,
    /// The cutoff of the filter's speed estimate, Hz. Default 1.
    pub filter_derivative_cutoff: f32,
    /// `hole_count` holes in its wall (at most 4), or NULL when `hole_count` is 0.
    pub holes: *const PourkitHole,
    /// How many holes `holes` points to. Default 0.
    pub hole_count: usize,
}

/// Writes the core's default container parameters into `*params`.
///
/// # Safety
/// `params` must be NULL or point to a writable `PourkitContainerParams`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn pourkit_container_params_default(
    params: *mut PourkitContainerParams,
) -> PourkitStatus {
    guard(
        || (),
        || {
            // SAFETY: the caller's promise.
            *unsafe { out(params, "params") }? = default_params();
            Ok(())
        },
    )
}

fn default_params() -> PourkitContainerParams {
    let (t, f) = (TrackParams::default(), OneEuroParams::default());
    // `ContainerParams::new`'s, which needs a cavity: identity pose, empty, a tap's colour
    // (the Python bindings' defaults too).
    let pose = Pose::IDENTITY;
    PourkitContainerParams {
        position: pose.position.as_dvec3().to_array(),
        rotation: pose.rotation.to_array(),
        volume: 0.0,
        color: TapParams::default().color.to_array(),
        name: std::ptr::null(),
        max_extrapolation: t.max_extrapolation,
        filter: u8::from(t.filter.is_some()),
        filter_min_cutoff: f.min_cutoff,
        filter_beta: f.beta,
        filter_derivative_cutoff: f.derivative_cutoff,
        holes: std::ptr::null(),
        hole_count: 0,
    }
}

/// Adds a container of `cavity` with `params` (NULL: the defaults; `World::add_container_at`);
/// `*container` receives its handle. The cavity may be freed afterwards.
///
/// # Safety
/// `params` must be NULL or point to a readable `PourkitContainerParams` whose `name` is NULL
/// or NUL-terminated and whose `holes` holds `hole_count` entries; `container` must be NULL
/// or point to a writable uint64_t.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn pourkit_world_add_container(
    world: *mut PourkitWorld,
    cavity: *const PourkitCavity,
    params: *const PourkitContainerParams,
    container: *mut u64,
) -> PourkitStatus {
    write(world, |w| {
        // SAFETY: the caller's promises (a cavity is never changed: any thread may read it).
        let (cavity, container, p) = unsafe {
            let cavity = CAVITIES.get(cavity, "cavity")?;
            (cavity, out(container, "container")?, params.as_ref())
        };
        let p = p.copied().unwrap_or_else(default_params);
        // SAFETY: the caller's promise of a NUL-terminated name and `hole_count` holes.
        let (name, holes) = unsafe {
            (
                text(p.name, "name")?,
                slice(p.holes, p.hole_count, "holes")?,
            )
        };
        let name = name.map_or_else(
            || format!("container {}", w.containers().count()),
            str::to_owned,
        );
        let filter = (p.filter != 0).then_some(OneEuroParams {
            min_cutoff: p.filter_min_cutoff,
            beta: p.filter_beta,
            derivative_cutoff: p.filter_derivative_cutoff,
        });
        let holes = holes.iter().map(|h| Hole {
            centre: Vec3::from_array(h.centre),
            normal: Vec3::from_array(h.normal),
            radius: h.radius,
        });
        let params = ContainerParams {
            name,
            pose: Pose::try_new(Vec3::ZERO, Quat::from_array(p.rotation))?,
            volume: p.volume,
            color: Vec4::from_array(p.color),
            track: TrackParams {
                filter,
                max_extrapolation: p.max_extrapolation,
            },
            holes: holes.collect(),
            ..ContainerParams::new(Arc::clone(&cavity.0))
        };
        let position = pourkit::glam::DVec3::from_array(p.position);
        *container = w.add_container_at(position, params)?.to_bits();
        Ok(())
    })
}

/// A NUL-terminated UTF-8 string, or `None` for NULL.
///
/// # Safety
/// `pointer` must be NULL or NUL-terminated.
unsafe fn text<'a>(pointer: *const c_char, argument: &str) -> Result<Option<&'a str>, Failure> {
    if pointer.is_null() {
        return Ok(None);
    }
    // SAFETY: the caller's promise of a NUL-terminated string.
    let bytes = unsafe { CStr::from_ptr(pointer) };
    bytes
        .to_str()
        .map(Some)
        .map_err(|e| Failure::bad(format!("{argument} must be UTF-8: {e}")))
}

/// Removes a container: the liquid it held counts as spilled.
#[unsafe(no_mangle)]
pub extern "C" fn pourkit_world_remove_container(
    world: *mut PourkitWorld,
    container: u64,
) -> PourkitStatus {
    write(world, |w| {
        Ok(w.remove_container(ContainerId::from_bits(container))?)
    })
}

/// The pose from the caller's absolute position (3 doubles) and rotation (4 floats, x y z w).
///
/// # Safety
/// Each pointer must be NULL or hold its count of readable values.
unsafe fn pose_of(
    w: &World,
    position: *const f64,
    rotation: *const f32,
) -> Result<(Vec3, Quat), Failure> {
    // SAFETY: the caller's promises.
    let (p, q) = unsafe { (point(position, "position")?, array(rotation, "rotation")?) };
    Ok((w.checked_local("position", p)?, Quat::from_array(q)))
}

/// Puts the container at `position` (absolute, m, 3 doubles) and `rotation` (x, y, z, w) from
/// the end of the next step on, dropping fed samples: it moves there during that step.
///
/// # Safety
/// `position` must be NULL or point to 3 readable doubles, `rotation` to 4 floats.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn pourkit_world_set_pose(
    world: *mut PourkitWorld,
    container: u64,
    position: *const f64,
    rotation: *const f32,
) -> PourkitStatus {
    write(world, |w| {
        // SAFETY: passed on.
        let (p, q) = unsafe { pose_of(w, position, rotation) }?;
        Ok(w.set_container_pose(ContainerId::from_bits(container), p, q)?)
    })
}

/// Feeds one timestamped pose sample (`time` s; a tracker's), interpolated to the step times.
///
/// # Safety
/// As `pourkit_world_set_pose`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn pourkit_world_feed_pose(
    world: *mut PourkitWorld,
    container: u64,
    time: f64,
    position: *const f64,
    rotation: *const f32,
) -> PourkitStatus {
    write(world, |w| {
        // SAFETY: passed on.
        let (p, q) = unsafe { pose_of(w, position, rotation) }?;
        Ok(w.feed_container_pose(ContainerId::from_bits(container), time, p, q)?)
    })
}

/// Feeds a recorded track of `row_count` rows of 8 doubles `t, x, y, z, qx, qy, qz, qw`
/// (positions absolute), all checked before any is applied.
///
/// # Safety
/// `rows` must be NULL or point to `8 * row_count` readable doubles.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn pourkit_world_feed_track(
    world: *mut PourkitWorld,
    container: u64,
    rows: *const f64,
    row_count: usize,
) -> PourkitStatus {
    write(world, |w| {
        // SAFETY: the caller's promise of `row_count` rows.
        let rows = unsafe { slice(rows.cast::<[f64; 8]>(), row_count, "rows") }?;
        Ok(w.feed_container_track(ContainerId::from_bits(container), rows)?)
    })
}

/// Reads one number of a container into `*value`.
fn read_container(
    world: *const PourkitWorld,
    container: u64,
    value: *mut f64,
    get: impl FnOnce(&World, ContainerId) -> Result<f64, pourkit::PourError>,
) -> PourkitStatus {
    read(world, |w| -> Outcome {
        let got = get(w, ContainerId::from_bits(container))?;
        // SAFETY: the caller's promise of a writable double.
        *unsafe { out(value, "value") }? = got;
        Ok(())
    })
}

/// The volume the container holds, m³.
///
/// # Safety
/// `volume` must be NULL or point to a writable double.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn pourkit_world_volume(
    world: *const PourkitWorld,
    container: u64,
    volume: *mut f64,
) -> PourkitStatus {
    read_container(world, container, volume, |w, c| {
        Ok(w.container(c)?.volume())
    })
}

/// The height of the container's liquid surface, absolute, m (the lowest point of the cavity
/// when empty).
///
/// # Safety
/// `level` must be NULL or point to a writable double.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn pourkit_world_level(
    world: *const PourkitWorld,
    container: u64,
    level: *mut f64,
) -> PourkitStatus {
    read_container(world, container, level, |w, c| {
        Ok(w.height_to_absolute(w.container(c)?.level_height()))
    })
}

/// The volume the container can hold at its tilt now, m³.
///
/// # Safety
/// `capacity` must be NULL or point to a writable double.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn pourkit_world_capacity(
    world: *const PourkitWorld,
    container: u64,
    capacity: *mut f64,
) -> PourkitStatus {
    read_container(world, container, capacity, |w, c| {
        Ok(w.container(c)?.capacity())
    })
}

/// The mass of the container's liquid, kg.
///
/// # Safety
/// `mass` must be NULL or point to a writable double.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn pourkit_world_mass(
    world: *const PourkitWorld,
    container: u64,
    mass: *mut f64,
) -> PourkitStatus {
    read_container(world, container, mass, World::liquid_mass)
}

/// The force the container's liquid puts on it, N (3 floats, world frame): its weight at rest.
///
/// # Safety
/// `force` must be NULL or point to 3 writable floats.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn pourkit_world_liquid_force(
    world: *const PourkitWorld,
    container: u64,
    force: *mut f32,
) -> PourkitStatus {
    read(world, |w| {
        let f = w.liquid_force(ContainerId::from_bits(container))?;
        // SAFETY: the caller's promise of 3 floats.
        *unsafe { out(force.cast::<[f32; 3]>(), "force") }? = f.to_array();
        Ok(())
    })
}

/// The container's pose now: `position` absolute, m (3 doubles), `rotation` x, y, z, w.
///
/// # Safety
/// `position` must be NULL or point to 3 writable doubles, `rotation` to 4 floats.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn pourkit_world_pose(
    world: *const PourkitWorld,
    container: u64,
    position: *mut f64,
    rotation: *mut f32,
) -> PourkitStatus {
    read(world, |w| {
        let pose = w.container(ContainerId::from_bits(container))?.pose();
        // SAFETY: the caller's promises.
        let (p, q) = unsafe {
            let p = out(position.cast::<[f64; 3]>(), "position")?;
            (p, out(rotation.cast::<[f32; 4]>(), "rotation")?)
        };
        *p = w.to_absolute(pose.position).to_array();
        *q = pose.rotation.to_array();
        Ok(())
    })
}
