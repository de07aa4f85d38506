//! `pourkit.Container` (a cavity shape) and `pourkit.OneEuroFilter` (tracker smoothing).

use std::sync::Arc;

use numpy::{PyArray1, PyArray2};
use pourkit::OneEuroParams;
use pourkit::container::{Cavity, Opening};
use pourkit::glam::Vec3;
use pyo3::prelude::*;

use crate::args::{self, Opt};
use crate::convert;
use crate::errors::{Error, Result, warn_if_unusual};

/// The shape of a container's cavity: a closed, watertight mesh in the container's frame
/// (Y up when upright) whose top faces are the opening. Make one with a constructor, then give
/// it to `World.add_container` (one shape can serve many containers).
#[pyclass(name = "Cavity", module = "pourkit._core", frozen, skip_from_py_object)]
pub(crate) struct PyCavity(pub Arc<Cavity>);

fn wrap(cavity: std::result::Result<Cavity, pourkit::PourError>) -> Result<PyCavity> {
    Ok(cavity.map(|c| PyCavity(Arc::new(c)))?)
}

impl PyCavity {
    /// The shape `value` holds (a `Cavity`, as `pourkit.Cup(...)` and the like return).
    pub(crate) fn of(value: &Bound<'_, PyAny>, argument: &str) -> Result<Arc<Cavity>> {
        let cavity = value.cast::<PyCavity>().map_err(|_| {
            Error::Type(format!(
                "{argument} must be a Cavity (pourkit.Cup(...), Beaker, Cone, Box or \
                 Cavity.from_mesh), got {}",
                args::type_name(value)
            ))
        })?;
        Ok(Arc::clone(&cavity.get().0))
    }
}

/// A size of a primitive (m), warned of when unusually large (a cm-for-m mistake).
fn size(py: Python<'_>, value: &Bound<'_, PyAny>, argument: &str) -> Result<f32> {
    let size = args::real32(value, argument)?;
    warn_if_unusual(py, argument, f64::from(size))?;
    Ok(size)
}

/// The segment count of a round primitive (the core checks its range).
fn segments_of(segments: Opt<'_, '_>) -> Result<u32> {
    Ok(args::opt_count(segments, "segments")?.unwrap_or(64))
}

#[pymethods]
impl PyCavity {
    /// A cylinder cup of `radius` and `height` (m, each in [1e-4, 10]), bottom at y = 0;
    /// `segments` in [3, 65536].
    #[staticmethod]
    #[pyo3(signature = (radius, height, segments = None), text_signature = "(radius, height, segments=64)")]
    fn cup(
        py: Python<'_>,
        radius: &Bound<'_, PyAny>,
        height: &Bound<'_, PyAny>,
        segments: Opt<'_, '_>,
    ) -> Result<Self> {
        let (radius, height) = (size(py, radius, "radius")?, size(py, height, "height")?);
        wrap(Cavity::cup(radius, height, segments_of(segments)?))
    }

    /// A beaker: a cup whose rim dips by `spout_depth` (m) toward +x, where it pours first.
    #[staticmethod]
    #[pyo3(
        signature = (radius, height, spout_depth = None, segments = None),
        text_signature = "(radius, height, spout_depth=0.005, segments=64)"
    )]
    fn beaker(
        py: Python<'_>,
        radius: &Bound<'_, PyAny>,
        height: &Bound<'_, PyAny>,
        spout_depth: Opt<'_, '_>,
        segments: Opt<'_, '_>,
    ) -> Result<Self> {
        let (radius, height) = (size(py, radius, "radius")?, size(py, height, "height")?);
        let spout_depth = args::opt_real32(spout_depth, "spout_depth")?.unwrap_or(0.005);
        wrap(Cavity::beaker(
            radius,
            height,
            spout_depth,
            segments_of(segments)?,
        ))
    }

    /// A truncated cone (a flask when `top_radius < bottom_radius`): `top_radius` and `height`
    /// in [1e-4, 10] m, `bottom_radius` in [0, 10] m.
    #[staticmethod]
    #[pyo3(
        signature = (bottom_radius, top_radius, height, segments = None),
        text_signature = "(bottom_radius, top_radius, height, segments=64)"
    )]
    fn cone(
        py: Python<'_>,
        bottom_radius: &Bound<'_, PyAny>,
        top_radius: &Bound<'_, PyAny>,
        height: &Bound<'_, PyAny>,
        segments: Opt<'_, '_>,
    ) -> Result<Self> {
        let bottom = size(py, bottom_radius, "bottom_radius")?;
        let top = size(py, top_radius, "top_radius")?;
        let height = size(py, height, "height")?;
        wrap(Cavity::cone(bottom, top, height, segments_of(segments)?))
    }

    /// An open box of `size` (m, each side in [1e-4, 10]), x and z centred, y from 0.
    #[staticmethod]
    #[pyo3(name = "box")]
    fn cuboid(py: Python<'_>, size: &Bound<'_, PyAny>) -> Result<Self> {
        let size = args::reals32::<3>(size, "size", "x, y, z")?;
        for side in size {
            warn_if_unusual(py, "size", f64::from(side))?;
        }
        wrap(Cavity::cuboid(Vec3::from_array(size)))
    }

    /// Any closed, watertight, consistently oriented mesh: `vertices` (N, 3) m (any real
    /// dtype), `faces` (F, 3) integer vertex indices; `opening` the indices of the faces that
    /// form the opening, or None for the faces at the top that face up.
    #[staticmethod]
    #[pyo3(signature = (vertices, faces, opening = None))]
    fn from_mesh(
        vertices: &Bound<'_, PyAny>,
        faces: &Bound<'_, PyAny>,
        opening: Opt<'_, '_>,
    ) -> Result<Self> {
        let vertices: Vec<Vec3> = args::points(vertices, "vertices")?
            .into_iter()
            .map(Vec3::from_array)
            .collect();
        let faces = args::triangles(faces, "faces", vertices.len())?;
        let opening = match opening {
            None => Opening::Top,
            Some(ids) => Opening::Faces(args::face_indices(ids, "opening", faces.len())?),
        };
        wrap(Cavity::from_mesh(vertices, faces, opening))
    }

    /// The same from a `trimesh.Trimesh` (its `vertices` and `faces`).
    #[staticmethod]
    #[pyo3(signature = (mesh, opening = None))]
    fn from_trimesh(mesh: &Bound<'_, PyAny>, opening: Opt<'_, '_>) -> Result<Self> {
        let attribute = |name: &str| {
            mesh.getattr(name).map_err(|_| {
                Error::Type(format!(
                    "mesh must be a trimesh.Trimesh (with vertices and faces), got {}",
                    args::type_name(mesh)
                ))
            })
        };
        Self::from_mesh(&attribute("vertices")?, &attribute("faces")?, opening)
    }

    /// Volume of the cavity, m³.
    #[getter]
    fn volume(&self) -> f64 {
        self.0.volume()
    }

    /// Graduation marks every ``every`` m³ (in [1e-9, 10]; at most 100,000 marks, else
    /// ``MemoryError``), upright: an (N, 2) float64 array of (volume m³, height m along +y in
    /// the container's frame) for each multiple of ``every`` up to the volume, each the height
    /// of the flat surface that holds it, exact for this shape.
    fn graduations<'py>(
        &self,
        py: Python<'py>,
        every: &Bound<'_, PyAny>,
    ) -> Result<Bound<'py, PyArray2<f64>>> {
        let every = args::real(every, "every")?;
        Ok(convert::pairs(py, &self.0.graduations(every)?))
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
    skip_from_py_object
)]
#[derive(Clone)]
pub(crate) struct PyOneEuro(pub OneEuroParams);

impl PyOneEuro {
    /// The filter `value` holds (a `pourkit.OneEuroFilter`).
    pub(crate) fn of(value: &Bound<'_, PyAny>, argument: &str) -> Result<OneEuroParams> {
        let filter = value.cast::<PyOneEuro>().map_err(|_| {
            Error::Type(format!(
                "{argument} must be a pourkit.OneEuroFilter or None, got {}",
                args::type_name(value)
            ))
        })?;
        Ok(filter.get().0)
    }
}

#[pymethods]
impl PyOneEuro {
    #[new]
    #[pyo3(signature = (min_cutoff = None, beta = None, derivative_cutoff = None))]
    fn new(
        min_cutoff: Opt<'_, '_>,
        beta: Opt<'_, '_>,
        derivative_cutoff: Opt<'_, '_>,
    ) -> Result<Self> {
        let d = OneEuroParams::default();
        let params = OneEuroParams {
            min_cutoff: args::opt_real32(min_cutoff, "min_cutoff")?.unwrap_or(d.min_cutoff),
            beta: args::opt_real32(beta, "beta")?.unwrap_or(d.beta),
            derivative_cutoff: args::opt_real32(derivative_cutoff, "derivative_cutoff")?
                .unwrap_or(d.derivative_cutoff),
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
