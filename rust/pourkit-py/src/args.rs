//! The one place where Python arguments become Rust values. Every binding takes its arguments
//! as Python objects and converts them here, so every refusal names the argument, says what was
//! expected and what came: a wrong type is a `TypeError`, a wrong value (shape, range, choice) a
//! `ValueError`. Numbers accept any real Python or numpy number (not `bool`); vectors any
//! sequence or array of them; arrays any real dtype, lists and non-contiguous arrays, converted
//! once. Ranges of physical values are the core's to check (it names the argument too).

use std::collections::HashMap;

use numpy::{PyArrayDyn, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyString};

use crate::errors::{Error, Result};

/// An optional argument: `None` in Python is left out.
pub(crate) type Opt<'a, 'py> = Option<&'a Bound<'py, PyAny>>;

/// The name of `value`'s type, for messages (`str`).
pub(crate) fn type_name(value: &Bound<'_, PyAny>) -> String {
    value
        .get_type()
        .name()
        .map_or_else(|_| "object".to_owned(), |n| n.to_string())
}

/// What a value is, for messages: its type and a short repr (`str '2cm'`).
fn describe(value: &Bound<'_, PyAny>) -> String {
    let kind = type_name(value);
    let mut shown = value
        .repr()
        .map_or_else(|_| "?".to_owned(), |r| r.to_string());
    if shown.chars().count() > 40 {
        shown = shown.chars().take(37).collect::<String>() + "...";
    }
    format!("{kind} {shown}")
}

fn wrong_type(argument: &str, expected: &str, value: &Bound<'_, PyAny>) -> Error {
    Error::Type(format!(
        "{argument} must be {expected}, got {}",
        describe(value)
    ))
}

/// A real number: a Python or numpy int or float (or anything with `__float__`), not a bool or
/// a string.
pub(crate) fn real(value: &Bound<'_, PyAny>, argument: &str) -> Result<f64> {
    if value.is_instance_of::<PyBool>() || value.is_instance_of::<PyString>() {
        return Err(wrong_type(argument, "a real number", value));
    }
    value
        .extract::<f64>()
        .map_err(|_| wrong_type(argument, "a real number", value))
}

/// A real number stored as `f32`: finite values beyond `f32`'s range are refused here (the
/// core would only see infinity); NaN and infinities pass on for the core to name.
pub(crate) fn real32(value: &Bound<'_, PyAny>, argument: &str) -> Result<f32> {
    narrow(real(value, argument)?, argument)
}

fn narrow(x: f64, argument: &str) -> Result<f32> {
    if x.is_finite() && x.abs() > f64::from(f32::MAX) {
        return Err(Error::value(format!(
            "{argument} must lie within ±3.4e38 (a float32), got {x}"
        )));
    }
    #[allow(clippy::cast_possible_truncation)] // checked just above
    Ok(x as f32)
}

/// `real` for an optional argument.
pub(crate) fn opt_real(value: Opt<'_, '_>, argument: &str) -> Result<Option<f64>> {
    value.map(|v| real(v, argument)).transpose()
}

/// `real32` for an optional argument.
pub(crate) fn opt_real32(value: Opt<'_, '_>, argument: &str) -> Result<Option<f32>> {
    value.map(|v| real32(v, argument)).transpose()
}

/// `N` real numbers from any sequence or 1-D array of them; `names` says what they are
/// (`"x, y, z"`) for the message.
pub(crate) fn reals<const N: usize>(
    value: &Bound<'_, PyAny>,
    argument: &str,
    names: &str,
) -> Result<[f64; N]> {
    let expected = format!("a sequence of {N} real numbers ({names})");
    if value.is_instance_of::<PyString>() {
        return Err(wrong_type(argument, &expected, value));
    }
    let items: Vec<Bound<'_, PyAny>> = match value.try_iter() {
        Ok(iter) => iter
            .collect::<PyResult<_>>()
            .map_err(|_| wrong_type(argument, &expected, value))?,
        Err(_) => return Err(wrong_type(argument, &expected, value)),
    };
    if items.len() != N {
        return Err(Error::value(format!(
            "{argument} must have {N} components ({names}), got {}",
            items.len()
        )));
    }
    let mut out = [0.0; N];
    for (k, item) in items.iter().enumerate() {
        out[k] = real(item, &format!("{argument}[{k}]"))?;
    }
    Ok(out)
}

/// `reals` stored as `f32` (each component checked as `real32` does).
pub(crate) fn reals32<const N: usize>(
    value: &Bound<'_, PyAny>,
    argument: &str,
    names: &str,
) -> Result<[f32; N]> {
    let wide = reals::<N>(value, argument, names)?;
    let mut out = [0.0; N];
    for (k, x) in wide.into_iter().enumerate() {
        out[k] = narrow(x, &format!("{argument}[{k}]"))?;
    }
    Ok(out)
}

/// An absolute point (x, y, z), m, as `f64`: the world measures it from its origin.
pub(crate) fn point(value: &Bound<'_, PyAny>, argument: &str) -> Result<[f64; 3]> {
    reals::<3>(value, argument, "x, y, z")
}

/// A direction or a vector relative to something (x, y, z) as `f32`.
pub(crate) fn vec3(value: &Bound<'_, PyAny>, argument: &str) -> Result<[f32; 3]> {
    reals32::<3>(value, argument, "x, y, z")
}

/// A quaternion (x, y, z, w: the scalar last) as `f32`.
pub(crate) fn quat(value: &Bound<'_, PyAny>, argument: &str) -> Result<[f32; 4]> {
    reals32::<4>(value, argument, "x, y, z, w")
}

/// A rotation: a quaternion (x, y, z, w: the scalar last, as glTF and SciPy write it) or a
/// `scipy.spatial.transform.Rotation` (anything with `as_quat()`). The quaternion (1, 0, 0, 0)
/// is a half turn about x here; written scalar-first (MuJoCo's order) it means no turn, so it
/// warns with a [`UnitWarning`](crate::errors::UnitWarning).
pub(crate) fn rotation(
    py: Python<'_>,
    value: &Bound<'_, PyAny>,
    argument: &str,
) -> Result<[f32; 4]> {
    let q = if value.hasattr("as_quat")? && !value.is_instance_of::<PyString>() {
        let q = value.call_method0("as_quat")?;
        quat(&q, argument)?
    } else {
        quat(value, argument)?
    };
    if q[0].abs() == 1.0 && q[1] == 0.0 && q[2] == 0.0 && q[3] == 0.0 {
        let message = format!(
            "{argument} = {q:?} is a half turn about x: quaternions are (x, y, z, w), scalar \
             last; no turn is (0, 0, 0, 1)"
        );
        crate::errors::unit_warning(py, message)?;
    }
    Ok(q)
}

/// A colour (r, g, b, a) as `f32`; whether it lies in [0, 1] is checked where it is used.
pub(crate) fn rgba(value: &Bound<'_, PyAny>, argument: &str) -> Result<[f32; 4]> {
    reals32::<4>(value, argument, "r, g, b, a")
}

/// A whole number in `[0, max]`: a Python or numpy integer (`operator.index`), not a bool or a
/// float.
pub(crate) fn whole(value: &Bound<'_, PyAny>, argument: &str, max: u64) -> Result<u64> {
    if value.is_instance_of::<PyBool>() {
        return Err(wrong_type(argument, "an integer", value));
    }
    let n: i128 = value
        .extract()
        .map_err(|_| wrong_type(argument, "an integer", value))?;
    u64::try_from(n)
        .ok()
        .filter(|&n| n <= max)
        .ok_or_else(|| Error::value(format!("{argument} must lie in [0, {max}], got {n}")))
}

/// `whole` as a `u32`.
pub(crate) fn count(value: &Bound<'_, PyAny>, argument: &str) -> Result<u32> {
    let n = whole(value, argument, u64::from(u32::MAX))?;
    Ok(u32::try_from(n).expect("checked against u32::MAX"))
}

/// `count` for an optional argument.
pub(crate) fn opt_count(value: Opt<'_, '_>, argument: &str) -> Result<Option<u32>> {
    value.map(|v| count(v, argument)).transpose()
}

/// `True` or `False` (a Python or numpy bool; not an int).
pub(crate) fn flag(value: &Bound<'_, PyAny>, argument: &str) -> Result<bool> {
    value
        .extract::<bool>()
        .map_err(|_| wrong_type(argument, "True or False", value))
}

/// `flag` for an optional argument.
pub(crate) fn opt_flag(value: Opt<'_, '_>, argument: &str) -> Result<Option<bool>> {
    value.map(|v| flag(v, argument)).transpose()
}

/// A string.
pub(crate) fn text(value: &Bound<'_, PyAny>, argument: &str) -> Result<String> {
    value
        .extract::<String>()
        .map_err(|_| wrong_type(argument, "a string", value))
}

/// One of `choices`, returned as the index of the choice.
pub(crate) fn choice(value: &Bound<'_, PyAny>, argument: &str, choices: &[&str]) -> Result<usize> {
    let given = text(value, argument)?;
    choices.iter().position(|c| *c == given).ok_or_else(|| {
        let list: Vec<String> = choices.iter().map(|c| format!("'{c}'")).collect();
        Error::value(format!(
            "{argument} must be one of {}, got {given:?}",
            list.join(", ")
        ))
    })
}

/// A `{species name: real}` mapping (amount per m³ of each species).
pub(crate) fn species(value: Opt<'_, '_>, argument: &str) -> Result<HashMap<String, f64>> {
    let Some(value) = value else {
        return Ok(HashMap::new());
    };
    let dict = value
        .cast::<PyDict>()
        .map_err(|_| wrong_type(argument, "a dict of species name to amount per m³", value))?;
    let mut out = HashMap::new();
    for (key, item) in dict.iter() {
        let name = text(&key, &format!("{argument} key"))?;
        let amount = real(&item, &format!("{argument}[{name:?}]"))?;
        out.insert(name, amount);
    }
    Ok(out)
}

/// numpy's `asarray(value)`: any array, list or nested sequence.
fn asarray<'py>(
    value: &Bound<'py, PyAny>,
    argument: &str,
    expected: &str,
) -> Result<Bound<'py, PyAny>> {
    let numpy = value.py().import("numpy")?;
    numpy
        .call_method1("asarray", (value,))
        .map_err(|_| wrong_type(argument, expected, value))
}

fn dtype_kind(array: &Bound<'_, PyAny>) -> Result<char> {
    let kind: String = array.getattr("dtype")?.getattr("kind")?.extract()?;
    Ok(kind.chars().next().unwrap_or('O'))
}

fn shape_of(array: &Bound<'_, PyAny>) -> Result<Vec<usize>> {
    Ok(array.getattr("shape")?.extract()?)
}

fn check_rows(shape: &[usize], argument: &str, width: usize, columns: &str) -> Result<()> {
    if shape.len() == 2 && shape[1] == width {
        Ok(())
    } else {
        Err(Error::value(format!(
            "{argument} must have shape (N, {width}) ({columns}), got shape {shape:?}"
        )))
    }
}

/// Rows of an (N, `width`) array of real numbers (any real dtype, lists, non-contiguous), as
/// `f64`; `columns` names the columns for the message.
pub(crate) fn real_rows<const W: usize>(
    value: &Bound<'_, PyAny>,
    argument: &str,
    columns: &str,
) -> Result<Vec<[f64; W]>> {
    let expected = format!("an (N, {W}) array of real numbers ({columns})");
    let array = asarray(value, argument, &expected)?;
    if !matches!(dtype_kind(&array)?, 'f' | 'i' | 'u') {
        return Err(wrong_type(argument, &expected, value));
    }
    check_rows(&shape_of(&array)?, argument, W, columns)?;
    let array = array.call_method1("astype", ("float64",))?;
    let array = array
        .cast::<PyArrayDyn<f64>>()
        .map_err(|_| wrong_type(argument, &expected, value))?;
    let read = array.readonly();
    let view = read.as_array();
    let flat: Vec<f64> = view.iter().copied().collect();
    Ok(flat
        .chunks_exact(W)
        .map(|r| core::array::from_fn(|k| r[k]))
        .collect())
}

/// `real_rows` as `f32` points (each value checked as `real32` does).
pub(crate) fn points(value: &Bound<'_, PyAny>, argument: &str) -> Result<Vec<[f32; 3]>> {
    let wide = real_rows::<3>(value, argument, "x, y, z")?;
    wide.into_iter()
        .enumerate()
        .map(|(row, p)| {
            let mut out = [0.0; 3];
            for (k, x) in p.into_iter().enumerate() {
                out[k] = narrow(x, &format!("{argument}[{row}, {k}]"))?;
            }
            Ok(out)
        })
        .collect()
}

/// The entries of an integer `array` as `dtype` (`T`), widened.
fn as_wide<T: numpy::Element + Copy + Into<i128>>(
    array: &Bound<'_, PyAny>,
    dtype: &str,
    argument: &str,
    expected: &str,
    value: &Bound<'_, PyAny>,
) -> Result<Vec<i128>> {
    let a = array.call_method1("astype", (dtype,))?;
    let a = a
        .cast::<PyArrayDyn<T>>()
        .map_err(|_| wrong_type(argument, expected, value))?;
    Ok(a.readonly().as_array().iter().map(|&i| i.into()).collect())
}

/// Every entry of an integer array (int or uint dtype; lists of ints), each an index below
/// `bound`, in order, with the array's shape.
fn index_entries(
    value: &Bound<'_, PyAny>,
    argument: &str,
    (what, of): (&str, &str),
    bound: usize,
) -> Result<(Vec<u32>, Vec<usize>)> {
    let expected = format!("an array of integer {what} indices");
    let array = asarray(value, argument, &expected)?;
    let kind = dtype_kind(&array)?;
    let shape = shape_of(&array)?;
    let wide: Vec<i128> = match kind {
        'i' => as_wide::<i64>(&array, "int64", argument, &expected, value)?,
        'u' => as_wide::<u64>(&array, "uint64", argument, &expected, value)?,
        // An empty list comes as float64 in numpy: it has no entries to be wrong.
        'f' if array.getattr("size")?.extract::<usize>()? == 0 => Vec::new(),
        _ => return Err(wrong_type(argument, &expected, value)),
    };
    let entries = wide
        .into_iter()
        .enumerate()
        .map(|(k, i)| {
            u32::try_from(i)
                .ok()
                .filter(|&i| (i as usize) < bound)
                .ok_or_else(|| {
                    Error::value(format!(
                        "{argument} entry {k} names {what} {i}, but {of} has {bound} rows \
                         (indices 0 to {})",
                        bound.saturating_sub(1)
                    ))
                })
        })
        .collect::<Result<Vec<u32>>>()?;
    Ok((entries, shape))
}

/// Rows of an (F, 3) integer array of triangles, each index below `vertices`.
pub(crate) fn triangles(
    value: &Bound<'_, PyAny>,
    argument: &str,
    vertices: usize,
) -> Result<Vec<[u32; 3]>> {
    let (entries, shape) = index_entries(value, argument, ("vertex", "vertices"), vertices)?;
    check_rows(&shape, argument, 3, "vertex indices of each triangle")?;
    Ok(entries
        .chunks_exact(3)
        .map(|t| [t[0], t[1], t[2]])
        .collect())
}

/// A 1-D list of face indices, each below `faces`.
pub(crate) fn face_indices(
    value: &Bound<'_, PyAny>,
    argument: &str,
    faces: usize,
) -> Result<Vec<u32>> {
    let (entries, shape) = index_entries(value, argument, ("face", "faces"), faces)?;
    if shape.len() != 1 {
        return Err(Error::value(format!(
            "{argument} must be a 1-D list of face indices, got shape {shape:?}"
        )));
    }
    Ok(entries)
}

/// A sequence of items, each converted by `item` with its index in the argument's name.
pub(crate) fn each<'py, T>(
    value: &Bound<'py, PyAny>,
    argument: &str,
    expected: &str,
    mut item: impl FnMut(&Bound<'py, PyAny>, &str) -> Result<T>,
) -> Result<Vec<T>> {
    if value.is_instance_of::<PyString>() {
        return Err(wrong_type(argument, expected, value));
    }
    let iter = value
        .try_iter()
        .map_err(|_| wrong_type(argument, expected, value))?;
    iter.enumerate()
        .map(|(k, v)| item(&v?, &format!("{argument}[{k}]")))
        .collect()
}

/// A saved world's bytes from `value`: `bytes`, `bytearray` or `memoryview` as they are, or a
/// path (`str` or `os.PathLike`) to read them from. Anything else is a `TypeError` naming
/// `argument`; a file that cannot be read raises Python's `OSError`.
pub(crate) fn saved_world(value: &Bound<'_, PyAny>, argument: &str) -> Result<Vec<u8>> {
    if let Ok(path) = value.extract::<std::path::PathBuf>() {
        return std::fs::read(&path).map_err(|e| Error::Python(e.into()));
    }
    if let Ok(buffer) = pyo3::buffer::PyBuffer::<u8>::get(value) {
        return Ok(buffer.to_vec(value.py())?);
    }
    Err(Error::Type(format!(
        "{argument} must be bytes (as World.save() returns) or a path to a saved world, got {}",
        type_name(value)
    )))
}

/// A path to write to: `str` or `os.PathLike`; anything else is a `TypeError` naming
/// `argument`.
pub(crate) fn path(value: &Bound<'_, PyAny>, argument: &str) -> Result<std::path::PathBuf> {
    value.extract().map_err(|_| {
        Error::Type(format!(
            "{argument} must be a str or os.PathLike path, got {}",
            type_name(value)
        ))
    })
}
