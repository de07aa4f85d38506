//! Off-screen pictures of a world, drawn by `pourkit-render` (module functions
//! `render_image` and `renderer_adapter`).

use std::sync::Mutex;

use numpy::ndarray::Array3;
use numpy::{IntoPyArray, PyArray3};
use pourkit::MeshBuffers;
use pourkit::glam::{DVec3, Vec3};
use pourkit_render::{Camera, Material, RenderError, Renderer};
use pyo3::prelude::*;

use crate::args;
use crate::errors::{Error, Result};
use crate::world::PyWorld;

/// One renderer per process: making a device costs tens of milliseconds on lavapipe. It draws
/// with 4× multisampling on any adapter: Python's pictures are stills and videos written to
/// files, where smooth edges matter more than the frame's cost (on llvmpipe, about three times
/// a single-sampled frame's); `Renderer::new`'s choice is for a caller drawing frame after frame.
static RENDERER: Mutex<Option<Renderer>> = Mutex::new(None);

fn with_renderer<T>(
    f: impl FnOnce(&mut Renderer) -> std::result::Result<T, RenderError>,
) -> Result<T> {
    let mut guard = RENDERER.lock().map_err(|_| Error::Poisoned)?;
    if guard.is_none() {
        *guard = Some(Renderer::with_multisampling(true)?);
    }
    let renderer = guard.as_mut().expect("the renderer was just made");
    Ok(f(renderer)?)
}

/// The adapter that draws, e.g. "llvmpipe (LLVM 15.0.6, 256 bits) (Vulkan, Cpu)".
#[pyfunction]
pub(crate) fn renderer_adapter(py: Python<'_>) -> Result<String> {
    py.detach(|| with_renderer(|r| Ok(r.adapter_description())))
}

/// The world now, seen from `position` looking at `target`, as an (height, width, 4) uint8
/// RGBA array (the image's Vec moved into numpy); `graduations` (m³) draws each container's
/// marks, `meniscus` water's meniscus on the held liquid (as `World.scene_meshes`).
#[pyfunction]
#[pyo3(
    signature = (world, position, target, fov_y_degrees, width, height, particle_size, background, graduations = None, meniscus = None),
    text_signature = "(world, position, target, fov_y_degrees, width, height, particle_size, background, graduations=None, meniscus=False)"
)]
#[allow(clippy::too_many_arguments)]
pub(crate) fn render_image<'py>(
    py: Python<'py>,
    world: &Bound<'py, PyAny>,
    position: &Bound<'py, PyAny>,
    target: &Bound<'py, PyAny>,
    fov_y_degrees: &Bound<'py, PyAny>,
    width: &Bound<'py, PyAny>,
    height: &Bound<'py, PyAny>,
    particle_size: &Bound<'py, PyAny>,
    background: &Bound<'py, PyAny>,
    graduations: Option<&Bound<'py, PyAny>>,
    meniscus: Option<&Bound<'py, PyAny>>,
) -> Result<Bound<'py, PyArray3<u8>>> {
    let world = world
        .cast::<PyWorld>()
        .map_err(|_| Error::Type("world must be a pourkit.World".to_owned()))?;
    let position = DVec3::from_array(args::point(position, "position")?);
    let target = DVec3::from_array(args::point(target, "target")?);
    let fov_y_degrees = args::real32(fov_y_degrees, "fov_y_degrees")?;
    let width = args::count(width, "width")?;
    let height = args::count(height, "height")?;
    let particle_size = args::real32(particle_size, "particle_size")?;
    if !(particle_size > 0.0 && particle_size.is_finite()) {
        return Err(Error::value(format!(
            "particle_size must be finite and greater than 0, got {particle_size}"
        )));
    }
    let graduations = args::opt_real(graduations, "graduations")?;
    let meniscus = crate::world::meniscus_params(meniscus, None, None)?;
    let background = args::rgba(background, "background")?;
    pourkit::unit_interval("background", &background)?;
    if !(1..=8192).contains(&width) || !(1..=8192).contains(&height) {
        return Err(Error::value(format!(
            "size (width, height) must each lie in [1, 8192] pixels, got {width}×{height}"
        )));
    }
    if !(fov_y_degrees > 0.0 && fov_y_degrees < 180.0) {
        return Err(Error::value(format!(
            "fov_y_degrees must lie in (0, 180), got {fov_y_degrees}"
        )));
    }
    if !position.is_finite() || !target.is_finite() || position == target {
        return Err(Error::value(format!(
            "position and target (the camera) must be finite and different, got {position} and {target}"
        )));
    }
    // The camera is given absolute; the world's meshes are relative to its origin.
    let world = world.get();
    let (position, target) = {
        let state = world.lock(py)?;
        (
            state.world.checked_local("position", position)?,
            state.world.checked_local("target", target)?,
        )
    };
    let camera = Camera {
        position,
        target,
        up: Vec3::Y,
        fov_y_degrees,
        width,
        height,
    };
    let params = pourkit::SceneParams {
        graduations,
        meniscus,
        ..pourkit_render::scene_params(&camera, particle_size)
    };
    let meshes = {
        let state = world.lock(py)?;
        pourkit_render::world_meshes_with(&state.world, &params)?
    };
    let image = py.detach(|| {
        let refs: Vec<(&MeshBuffers, Material)> = meshes.iter().map(|(m, k)| (m, *k)).collect();
        with_renderer(|r| r.render(&camera, &refs, background))
    })?;
    let shape = (image.height as usize, image.width as usize, 4);
    let pixels = Array3::from_shape_vec(shape, image.rgba).expect("four bytes a pixel");
    Ok(pixels.into_pyarray(py))
}
