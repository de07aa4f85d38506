//! Off-screen pictures of a world, drawn by `pourkit-render` (module functions
//! `render_image` and `renderer_adapter`).

use std::sync::Mutex;

use numpy::ndarray::Array3;
use numpy::{IntoPyArray, PyArray3};
use pourkit::MeshBuffers;
use pourkit::glam::{DVec3, Vec3};
use pourkit_render::{Camera, Material, RenderError, Renderer};
use pyo3::prelude::*;

use crate::errors::{Error, Result};
use crate::world::PyWorld;

/// One renderer per process: making a device costs tens of milliseconds on lavapipe.
static RENDERER: Mutex<Option<Renderer>> = Mutex::new(None);

fn with_renderer<T>(
    f: impl FnOnce(&mut Renderer) -> std::result::Result<T, RenderError>,
) -> Result<T> {
    let mut guard = RENDERER.lock().map_err(|_| Error::Poisoned)?;
    if guard.is_none() {
        *guard = Some(Renderer::new()?);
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
/// RGBA array (the image's Vec moved into numpy).
#[pyfunction]
#[pyo3(signature = (world, position, target, fov_y_degrees, width, height, particle_size, background))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn render_image<'py>(
    py: Python<'py>,
    world: &PyWorld,
    position: [f64; 3],
    target: [f64; 3],
    fov_y_degrees: f32,
    width: u32,
    height: u32,
    particle_size: f32,
    background: [f32; 4],
) -> Result<Bound<'py, PyArray3<u8>>> {
    if !(1..=8192).contains(&width) || !(1..=8192).contains(&height) {
        return Err(Error::value(format!(
            "size must be between 1 and 8192 pixels each way, got {width}×{height}"
        )));
    }
    if !(fov_y_degrees > 0.0 && fov_y_degrees < 180.0) {
        return Err(Error::value(format!(
            "fov_y_degrees must lie in (0, 180), got {fov_y_degrees}"
        )));
    }
    // The camera is given absolute; the world's meshes are relative to its origin.
    let local = |p: [f64; 3]| world.0.to_local(DVec3::from_array(p));
    let (position, target) = (local(position), local(target));
    if !position.is_finite() || !target.is_finite() || position == target {
        return Err(Error::value(
            "camera position and target must be finite and different",
        ));
    }
    let camera = Camera {
        position,
        target,
        up: Vec3::Y,
        fov_y_degrees,
        width,
        height,
    };
    let meshes = pourkit_render::world_meshes(&world.0, &camera, particle_size)?;
    let image = py.detach(|| {
        let refs: Vec<(&MeshBuffers, Material)> = meshes.iter().map(|(m, k)| (m, *k)).collect();
        with_renderer(|r| r.render(&camera, &refs, background))
    })?;
    let shape = (image.height as usize, image.width as usize, 4);
    let pixels = Array3::from_shape_vec(shape, image.rgba).expect("four bytes a pixel");
    Ok(pixels.into_pyarray(py))
}
