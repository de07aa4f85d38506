//! The one place where core errors become Python exceptions.

use pourkit::PourError;
use pyo3::PyErr;
use pyo3::exceptions::{PyKeyError, PyValueError};

/// `UnknownTap`, `UnknownContainer` and `UnknownSpecies` are a missing key (`KeyError`); every other refusal is a bad value
/// (`ValueError`). The message is the core's, which already names the argument.
pub(crate) fn to_py(error: PourError) -> PyErr {
    match error {
        PourError::UnknownTap(_)
        | PourError::UnknownContainer(_)
        | PourError::UnknownSpecies(_) => PyKeyError::new_err(error.to_string()),
        _ => PyValueError::new_err(error.to_string()),
    }
}
