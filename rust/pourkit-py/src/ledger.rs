//! `pourkit.Ledger`: a frozen snapshot of where the liquid is.

use pyo3::prelude::*;

use crate::handles::PyContainerId;

/// Where a world's liquid is, m³: initial + emitted = held + falling + spilled.
#[pyclass(
    name = "Ledger",
    module = "pourkit._core",
    frozen,
    eq,
    skip_from_py_object
)]
#[derive(Clone, PartialEq)]
pub(crate) struct PyLedger {
    pub totals: pourkit::Ledger,
    pub held_by: Vec<(PyContainerId, f64)>,
}

#[pymethods]
impl PyLedger {
    /// Put into containers at set-up, m³.
    #[getter]
    fn initial(&self) -> f64 {
        self.totals.initial
    }
    /// Emitted by taps since the start, m³.
    #[getter]
    fn emitted(&self) -> f64 {
        self.totals.emitted
    }
    /// Held in containers now, m³.
    #[getter]
    fn held(&self) -> f64 {
        self.totals.held
    }
    /// Falling now, m³.
    #[getter]
    fn falling(&self) -> f64 {
        self.totals.falling
    }
    /// Reached the ground since the start, m³.
    #[getter]
    fn spilled(&self) -> f64 {
        self.totals.spilled
    }
    /// Made (positive) or used up (negative) by reactions since the start: a species' ledger
    /// only, always 0 in the volume ledger.
    #[getter]
    fn reacted(&self) -> f64 {
        self.totals.reacted
    }
    /// (initial + emitted + reacted) - (held + falling + spilled): zero to rounding.
    #[getter]
    fn imbalance(&self) -> f64 {
        self.totals.imbalance()
    }
    /// |imbalance| / (initial + emitted + |reacted|).
    #[getter]
    fn relative_imbalance(&self) -> f64 {
        self.totals.relative_imbalance()
    }
    /// Volume held by each container, m³.
    #[getter]
    fn held_by(&self) -> std::collections::HashMap<PyContainerId, f64> {
        self.held_by.iter().copied().collect()
    }
    fn __repr__(&self) -> String {
        let l = &self.totals;
        format!(
            "Ledger(initial={:e}, emitted={:e}, held={:e}, falling={:e}, spilled={:e}, reacted={:e})",
            l.initial, l.emitted, l.held, l.falling, l.spilled, l.reacted
        )
    }
}
