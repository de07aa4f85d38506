//! `pourkit.Container` (a cavity shape) and `pourkit.OneEuroFilter` (tracker smoothing).

use std::sync::Arc;

use numpy::{AllowTypeChange, PyArray1, PyArray2, PyArrayLike2};
use pourkit::OneEuroParams;
use pourkit::container::{Cavity, Opening};
use pourkit::glam::Vec3;
use pyo3::prelude::*;

use crate::convert;
use crate::errors::Result;

/// The shape of a container's cavity: a closed, watertight mesh in the container's frame
/// (Y up when upright) whose top faces are the opening. Make one with a constructor, then give
/// it to `World.add_container` (one shape can serve many containers).
#[pyclass(name = "Cavity", module = "pourkit._core", frozen, skip_from_py_object)]
pub(crate) struct PyCavity(pub Arc<Cavity>);

fn wrap(cavity: std::result::Result<Cavity, pourkit::PourError>) -> Result<PyCavity> {
    Ok(cavity.map(|c| PyCavity(Arc::new(c)))?)
}

#[pymethods]
impl PyCavity {
    /// A cylinder cup of `radius` and `height` (m, each in [1e-4, 10]), bottom at y = 0;
    /// `segments` in [3, 65536].
    #[staticmethod]
    #[pyo3(signature = (radius, height, segments = 64))]
    fn cup(radius: f32, height: f32, segments: u32) -> Result<Self> {
        wrap(Cavity::cup(radius, height, segments))
    }

    /// A beaker: a cup whose rim dips by `spout_depth` (m) toward +x, where it pours first.
    #[staticmethod]
    #[pyo3(signature = (radius, height, spout_depth = 0.005, segments = 64))]
    fn beaker(radius: f32, height: f32, spout_depth: f32, segments: u32) -> Result<Self> {
        wrap(Cavity::beaker(radius, height, spout_depth, segments))
    }

    /// A truncated cone (a flask when `top_radius < bottom_radius`): `top_radius` and `height`
    /// in [1e-4, 10] m, `bottom_radius` in [0, 10] m.
    #[staticmethod]
    #[pyo3(signature = (bottom_radius, top_radius, height, segments = 64))]
    fn cone(bottom_radius: f32, top_radius: f32, height: f32, segments: u32) -> Result<Self> {
        wrap(Cavity::cone(bottom_radius, top_radius, height, segments))
    }

    /// An open box of `size` (m, each side in [1e-4, 10]), x and z centred, y from 0.
    #[staticmethod]
    #[pyo3(name = "box")]
    fn cuboid(size: [f32; 3]) -> Result<Self> {
        wrap(Cavity::cuboid(Vec3::from_array(size)))
    }

    /// Any closed, watertight, consistently oriented mesh: `vertices` (N, 3), `faces` (F, 3)
    /// vertex indices; `opening` the indices of the faces that form the opening, or None for
    /// the faces at the top that face up.
    #[staticmethod]
    #[pyo3(signature = (vertices, faces, opening = None))]
    fn from_mesh(
        vertices: PyArrayLike2<'_, f32, AllowTypeChange>,
        faces: PyArrayLike2<'_, i64, AllowTypeChange>,
        opening: Option<Vec<i64>>,
    ) -> Result<Self> {
        let vertices = convert::rows3_f32(&vertices, "vertices")?;
        let faces = convert::rows3_index(&faces, "faces", vertices.len())?;
        let opening = match opening {
            None => Opening::Top,
            Some(ids) => Opening::Faces(convert::indices(&ids, "opening", faces.len())?),
        };
        wrap(Cavity::from_mesh(vertices, faces, opening))
    }

    /// The same from a `trimesh.Trimesh` (its `vertices` and `faces`).
    #[staticmethod]
    #[pyo3(signature = (mesh, opening = None))]
    fn from_trimesh(mesh: &Bound<'_, PyAny>, opening: Option<Vec<i64>>) -> Result<Self> {
        let vertices = mesh.getattr("vertices")?.extract()?;
        let faces = mesh.getattr("faces")?.extract()?;
        Self::from_mesh(vertices, faces, opening)
    }

    /// Volume of the cavity, m³.
    #[getter]
    fn volume(&self) -> f64 {
        self.0.volume()
    }

    /// (N, 3) vertices, m, container frame.
    fn vertices<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f32>> {
        convert::vec3_array(py, self.0.solid().vertices().iter().copied())
    }

    /// (F, 3) vertex indices, outward oriented.
    fn faces<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<u32>> {
        convert::triangles(py, self.0.solid().triangles())
    }

    /// Indices of the faces that form the opening.
    fn opening_faces<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<u32>> {
        let n = self.0.solid().triangles().len();
        let ids = (0..n).filter(|&i| self.0.is_opening(i)).map(|i| i as u32);
        convert::vector(py, ids.collect())
    }

    /// (R, 3) the rim, in order, container frame.
    fn rim<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f32>> {
        convert::vec3_array(py, self.0.rim().iter().copied())
    }

    fn __repr__(&self) -> String {
        format!(
            "Container(volume={:.6e} m³, faces={}, rim={} points)",
            self.0.volume(),
            self.0.solid().triangles().len(),
            self.0.rim().len()
        )
    }
}

/// The One Euro filter for tracker jitter (Casiez et al., CHI 2012): a low-pass whose cutoff
/// rises with speed, so a hand at rest is steady and a moving hand is not lagged.
#[pyclass(
    name = "OneEuroFilter",
    module = "pourkit._core",
    frozen,
    from_py_object
)]
#[derive(Clone)]
pub(crate) struct PyOneEuro(pub OneEuroParams);

#[pymethods]
impl PyOneEuro {
    #[new]
    #[pyo3(signature = (min_cutoff = None, beta = None, derivative_cutoff = None))]
    fn new(
        min_cutoff: Option<f32>,
        beta: Option<f32>,
        derivative_cutoff: Option<f32>,
    ) -> Result<Self> {
        let d = OneEuroParams::default();
        let params = OneEuroParams {
            min_cutoff: min_cutoff.unwrap_or(d.min_cutoff),
            beta: beta.unwrap_or(d.beta),
            derivative_cutoff: derivative_cutoff.unwrap_or(d.derivative_cutoff),
        };
        params.validate()?;
        Ok(Self(params))
    }

    /// Cutoff at rest, Hz.
    #[getter]
    fn min_cutoff(&self) -> f32 {
        self.0.min_cutoff
    }

    /// How fast the cutoff rises with speed.
    #[getter]
    fn beta(&self) -> f32 {
        self.0.beta
    }

    /// Cutoff of the speed estimate, Hz.
    #[getter]
    fn derivative_cutoff(&self) -> f32 {
        self.0.derivative_cutoff
    }

    fn __repr__(&self) -> String {
        format!(
            "OneEuroFilter(min_cutoff={}, beta={}, derivative_cutoff={})",
            self.0.min_cutoff, self.0.beta, self.0.derivative_cutoff
        )
    }
}
