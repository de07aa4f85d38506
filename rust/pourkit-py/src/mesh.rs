//! `pourkit.Mesh`: triangle meshes the core made (streams, held liquid, glass, particles).

use numpy::PyArray2;
use pourkit::MeshBuffers;
use pyo3::prelude::*;

use crate::convert;

/// A triangle mesh: positions (m), unit normals, linear RGBA colours per vertex, and
/// outward-oriented triangles. Each read-out is a fresh numpy array.
#[pyclass(name = "Mesh", module = "pourkit._core", frozen, skip_from_py_object)]
pub(crate) struct PyMesh(pub MeshBuffers);

#[pymethods]
impl PyMesh {
    /// (N, 3) float32 positions, m.
    fn positions<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f32>> {
        convert::vec3_array(py, self.0.positions.iter().copied())
    }

    /// (N, 3) float32 unit normals.
    fn normals<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f32>> {
        convert::vec3_array(py, self.0.normals.iter().copied())
    }

    /// (N, 4) float32 linear RGBA.
    fn colors<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f32>> {
        convert::vec4_array(py, self.0.colors.iter().copied())
    }

    /// (F, 3) uint32 vertex indices.
    fn faces<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<u32>> {
        convert::triangles(py, &self.0.indices)
    }

    /// Number of vertices.
    #[getter]
    fn vertex_count(&self) -> usize {
        self.0.positions.len()
    }

    /// Number of triangles.
    #[getter]
    fn face_count(&self) -> usize {
        self.0.indices.len()
    }

    /// Enclosed volume, m³ (meaningful for closed meshes).
    #[getter]
    fn volume(&self) -> f64 {
        self.0.enclosed_volume()
    }

    /// Whether every edge is shared by two triangles of opposite orientation.
    #[getter]
    fn is_closed(&self) -> bool {
        self.0.is_closed()
    }

    fn __repr__(&self) -> String {
        format!(
            "Mesh(vertices={}, faces={})",
            self.0.positions.len(),
            self.0.indices.len()
        )
    }
}
