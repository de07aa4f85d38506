//! glam -> numpy at the edge (what comes in is converted in `args`): read-outs are fresh Vecs moved into numpy without a copy, never
//! views into state that the next step changes.

use numpy::ndarray::{Array1, Array2};
use numpy::{IntoPyArray, PyArray1, PyArray2};
use pourkit::glam::{Vec3, Vec4};
use pyo3::prelude::*;

/// An (N, 3) float32 array of `points`.
pub(crate) fn vec3_array<'py>(
    py: Python<'py>,
    points: impl ExactSizeIterator<Item = Vec3>,
) -> Bound<'py, PyArray2<f32>> {
    let n = points.len();
    let flat: Vec<f32> = points.flat_map(|p| p.to_array()).collect();
    rows(py, flat, n, 3)
}

/// An (N, 4) float32 array of `colors`.
pub(crate) fn vec4_array<'py>(
    py: Python<'py>,
    colors: impl ExactSizeIterator<Item = Vec4>,
) -> Bound<'py, PyArray2<f32>> {
    let n = colors.len();
    let flat: Vec<f32> = colors.flat_map(|c| c.to_array()).collect();
    rows(py, flat, n, 4)
}

/// A 1-D array that takes ownership of `values`.
pub(crate) fn vector<'py, T: numpy::Element>(
    py: Python<'py>,
    values: Vec<T>,
) -> Bound<'py, PyArray1<T>> {
    Array1::from_vec(values).into_pyarray(py)
}

fn rows(py: Python<'_>, flat: Vec<f32>, n: usize, width: usize) -> Bound<'_, PyArray2<f32>> {
    Array2::from_shape_vec((n, width), flat)
        .expect("the flat buffer holds exactly n rows of `width`")
        .into_pyarray(py)
}

/// An (N, 2) float64 array of `pairs`.
pub(crate) fn pairs<'py>(py: Python<'py>, pairs: &[(f64, f64)]) -> Bound<'py, PyArray2<f64>> {
    let flat: Vec<f64> = pairs.iter().flat_map(|&(a, b)| [a, b]).collect();
    Array2::from_shape_vec((pairs.len(), 2), flat)
        .expect("two values a pair")
        .into_pyarray(py)
}

/// An (F, 3) uint32 array of triangles.
pub(crate) fn triangles<'py>(py: Python<'py>, triangles: &[[u32; 3]]) -> Bound<'py, PyArray2<u32>> {
    let flat: Vec<u32> = triangles.iter().flatten().copied().collect();
    Array2::from_shape_vec((triangles.len(), 3), flat)
        .expect("three indices a triangle")
        .into_pyarray(py)
}
