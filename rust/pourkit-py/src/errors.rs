//! The one place where errors become Python exceptions: every binding returns
//! [`Result`], and `?` converts the core's, the renderer's and Python's own errors through the
//! `From` impls here (the pattern of pyca/cryptography's and polars' bindings).

use pourkit::PourError;
use pourkit_render::RenderError;
use pyo3::exceptions::{PyKeyError, PyMemoryError, PyRuntimeError, PyTypeError, PyValueError};
use pyo3::prelude::*;

pyo3::create_exception!(
    pourkit,
    UnitWarning,
    pyo3::exceptions::PyUserWarning,
    "A value that is allowed but so unusual it is likely a unit mistake (mL/s given as m³/s, \
     cm as m). Silence with ``warnings.filterwarnings('ignore', category=pourkit.UnitWarning)``."
);

/// Warns with a [`UnitWarning`] when `value` of `argument` is unusual (the core's
/// `limits::unusual` says when, and what was likely meant).
pub(crate) fn warn_if_unusual(py: Python<'_>, argument: &str, value: f64) -> Result<()> {
    if let Some(hint) = pourkit::limits::unusual(argument, value) {
        unit_warning(
            py,
            format!("{argument} = {value} is unusually large: {hint}"),
        )?;
    }
    Ok(())
}

/// Warns with a [`UnitWarning`] saying `message`, at the caller's line.
pub(crate) fn unit_warning(py: Python<'_>, message: String) -> Result<()> {
    let message = std::ffi::CString::new(message).map_err(|e| Error::value(e.to_string()))?;
    PyErr::warn(py, &py.get_type::<UnitWarning>(), &message, 1)?;
    Ok(())
}

/// What a binding can fail with.
#[derive(Debug)]
pub(crate) enum Error {
    /// The core refused: a missing key (`KeyError`) or a bad value (`ValueError`).
    Core(PourError),
    /// The renderer failed (`RuntimeError`).
    Render(RenderError),
    /// An argument the binding checks itself before the core sees it (`ValueError`); the
    /// message names the argument.
    Value(String),
    /// An argument of the wrong type (`TypeError`); the message names the argument.
    Type(String),
    /// A handle that names nothing here (`KeyError`), e.g. one from another world.
    Key(String),
    /// The renderer's lock was poisoned by an earlier panic (`RuntimeError`).
    Poisoned,
    /// An exception raised in Python (a user's function, a failed extraction): passed on.
    Python(PyErr),
}

/// The bindings' result type.
pub(crate) type Result<T> = std::result::Result<T, Error>;

impl Error {
    /// A bad argument: `ValueError(message)`.
    pub(crate) fn value(message: impl Into<String>) -> Self {
        Self::Value(message.into())
    }
}

impl From<PourError> for Error {
    fn from(error: PourError) -> Self {
        Self::Core(error)
    }
}

impl From<RenderError> for Error {
    fn from(error: RenderError) -> Self {
        Self::Render(error)
    }
}

impl From<PyErr> for Error {
    fn from(error: PyErr) -> Self {
        Self::Python(error)
    }
}

/// `UnknownTap`, `UnknownContainer` and `UnknownSpecies` are a missing key (`KeyError`);
/// `TooLarge`, a request past a resource limit, is a `MemoryError`; every other refusal is a
/// bad value (`ValueError`). The message is the core's, which already names
/// the argument.
impl From<Error> for PyErr {
    fn from(error: Error) -> Self {
        match error {
            Error::Core(
                e @ (PourError::UnknownTap(_)
                | PourError::UnknownContainer(_)
                | PourError::UnknownSpecies(_)),
            ) => PyKeyError::new_err(e.to_string()),
            Error::Core(e @ PourError::TooLarge { .. }) => PyMemoryError::new_err(e.to_string()),
            Error::Core(
                e @ PourError::OutOfRange {
                    argument, value, ..
                },
            ) => match pourkit::limits::hint(argument, value) {
                Some(hint) => PyValueError::new_err(format!("{e} ({hint})")),
                None => PyValueError::new_err(e.to_string()),
            },
            Error::Core(e) => PyValueError::new_err(e.to_string()),
            Error::Value(message) => PyValueError::new_err(message),
            Error::Type(message) => PyTypeError::new_err(message),
            Error::Key(message) => PyKeyError::new_err(message),
            Error::Render(e) => PyRuntimeError::new_err(e.to_string()),
            Error::Poisoned => PyRuntimeError::new_err(
                "an earlier call panicked while it held this object; restart Python",
            ),
            Error::Python(e) => e,
        }
    }
}
