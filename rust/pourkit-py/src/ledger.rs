//! `pourkit.Ledger`: a frozen snapshot of where the liquid is.

use pyo3::prelude::*;

/// Where a world's liquid is, m³: initial + emitted = held + falling + spilled.
#[pyclass(
    name = "Ledger",
    module = "pourkit._core",
    frozen,
    eq,
    skip_from_py_object
)]
#[derive(Clone, PartialEq)]
pub(crate) struct PyLedger(pub pourkit::Ledger);

#[pymethods]
impl PyLedger {
    /// Put into containers at set-up, m³.
    #[getter]
    fn initial(&self) -> f64 {
        self.0.initial
    }
    /// Emitted by taps since the start, m³.
    #[getter]
    fn emitted(&self) -> f64 {
        self.0.emitted
    }
    /// Held in containers now, m³.
    #[getter]
    fn held(&self) -> f64 {
        self.0.held
    }
    /// Falling now, m³.
    #[getter]
    fn falling(&self) -> f64 {
        self.0.falling
    }
    /// Reached the ground since the start, m³.
    #[getter]
    fn spilled(&self) -> f64 {
        self.0.spilled
    }
    /// (initial + emitted) - (held + falling + spilled), m³: zero to rounding.
    #[getter]
    fn imbalance(&self) -> f64 {
        self.0.imbalance()
    }
    /// |imbalance| / (initial + emitted).
    #[getter]
    fn relative_imbalance(&self) -> f64 {
        self.0.relative_imbalance()
    }
    fn __repr__(&self) -> String {
        let l = &self.0;
        format!(
            "Ledger(initial={:e}, emitted={:e}, held={:e}, falling={:e}, spilled={:e})",
            l.initial, l.emitted, l.held, l.falling, l.spilled
        )
    }
}
