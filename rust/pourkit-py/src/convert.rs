//! numpy <-> glam at the edge: read-outs are fresh Vecs moved into numpy without a copy, never
//! views into state that the next step changes.

use numpy::ndarray::{Array1, Array2};
use numpy::{IntoPyArray, PyArray1, PyArray2, PyReadonlyArray2, PyUntypedArrayMethods};
use pourkit::glam::{Vec3, Vec4};
use pyo3::prelude::*;

use crate::errors::{Error, Result};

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

/// An (F, 3) uint32 array of triangles.
pub(crate) fn triangles<'py>(py: Python<'py>, triangles: &[[u32; 3]]) -> Bound<'py, PyArray2<u32>> {
    let flat: Vec<u32> = triangles.iter().flatten().copied().collect();
    Array2::from_shape_vec((triangles.len(), 3), flat)
        .expect("three indices a triangle")
        .into_pyarray(py)
}

fn expect_three_columns(shape: &[usize], argument: &str) -> Result<()> {
    if shape.len() == 2 && shape[1] == 3 {
        Ok(())
    } else {
        Err(Error::value(format!(
            "{argument} must have shape (N, 3), got {shape:?}"
        )))
    }
}

/// Rows of an (N, 3) array as points; any float dtype was converted by numpy on the way in.
pub(crate) fn rows3_f32(array: &PyReadonlyArray2<'_, f32>, argument: &str) -> Result<Vec<Vec3>> {
    expect_three_columns(array.shape(), argument)?;
    Ok(array
        .as_array()
        .rows()
        .into_iter()
        .map(|r| Vec3::new(r[0], r[1], r[2]))
        .collect())
}

/// Rows of an (F, 3) integer array as triangles, each index checked against `vertices`.
pub(crate) fn rows3_index(
    array: &PyReadonlyArray2<'_, i64>,
    argument: &str,
    vertices: usize,
) -> Result<Vec<[u32; 3]>> {
    expect_three_columns(array.shape(), argument)?;
    array
        .as_array()
        .rows()
        .into_iter()
        .enumerate()
        .map(|(row, r)| {
            let mut t = [0_u32; 3];
            for (k, &i) in r.iter().enumerate() {
                t[k] = u32::try_from(i)
                    .ok()
                    .filter(|&i| (i as usize) < vertices)
                    .ok_or_else(|| {
                        Error::value(format!(
                            "{argument}[{row}] names vertex {i}, but there are {vertices} vertices"
                        ))
                    })?;
            }
            Ok(t)
        })
        .collect()
}

/// Face indices, each checked against `count`.
pub(crate) fn indices(ids: &[i64], argument: &str, count: usize) -> Result<Vec<u32>> {
    ids.iter()
        .map(|&i| {
            u32::try_from(i)
                .ok()
                .filter(|&i| (i as usize) < count)
                .ok_or_else(|| {
                    Error::value(format!(
                        "{argument} names face {i}, but there are {count} faces"
                    ))
                })
        })
        .collect()
}

/// Rows of a (T, 8) float64 track, copied out of numpy (the core validates them).
pub(crate) fn rows8(track: &PyReadonlyArray2<'_, f64>) -> Result<Vec<[f64; 8]>> {
    Ok(track
        .as_array()
        .rows()
        .into_iter()
        .map(|r| core::array::from_fn(|k| r[k]))
        .collect())
}
