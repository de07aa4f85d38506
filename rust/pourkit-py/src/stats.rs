//! `pourkit.StepStats`: what one step did, as `World.step` returns it (the core's
//! `StepStats` and the step's events, frozen).

use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::errors::Result;
use crate::events::Handles;

/// What one step did: particles and segments in flight after it, the volumes (m³) it
/// emitted, spilled, caught, poured and splashed, and its events. Frozen; compared by value.
#[pyclass(
    name = "StepStats",
    module = "pourkit._core",
    frozen,
    eq,
    skip_from_py_object
)]
#[derive(Clone, PartialEq)]
pub(crate) struct PyStepStats {
    pub stats: pourkit::StepStats,
    /// The step's events (those the log still kept when it returned).
    pub events: Vec<pourkit::Event>,
    pub handles: Handles,
}

#[pymethods]
impl PyStepStats {
    /// Key particles in flight after the step.
    #[getter]
    fn key_particles(&self) -> usize {
        self.stats.key_particles
    }

    /// Segments (unbroken pieces of falling liquid) after the step.
    #[getter]
    fn segments(&self) -> usize {
        self.stats.segments
    }

    /// Dense particles in flight after the step.
    #[getter]
    fn dense_particles(&self) -> usize {
        self.stats.dense_particles
    }

    /// Splash droplets in flight after the step.
    #[getter]
    fn droplets(&self) -> usize {
        self.stats.droplets
    }

    /// Volume the taps emitted during the step, m³.
    #[getter]
    fn emitted(&self) -> f64 {
        self.stats.emitted
    }

    /// Volume that reached the ground during the step, m³.
    #[getter]
    fn spilled(&self) -> f64 {
        self.stats.spilled
    }

    /// Volume that joined liquid held in containers during the step, m³.
    #[getter]
    fn caught(&self) -> f64 {
        self.stats.caught
    }

    /// Volume that left containers over their lips during the step, m³.
    #[getter]
    fn poured(&self) -> f64 {
        self.stats.poured
    }

    /// Impacts that threw droplets during the step.
    #[getter]
    fn splashes(&self) -> usize {
        self.stats.splashes
    }

    /// Volume the splashes of the step threw, m³.
    #[getter]
    fn splashed(&self) -> f64 {
        self.stats.splashed
    }

    /// Breaks of unfed segments into drops during the step (each adds a segment).
    #[getter]
    fn break_ups(&self) -> usize {
        self.stats.break_ups
    }

    /// The events of the step (of all ``steps`` of one call), oldest first, as
    /// ``World.events`` gives them: dicts with ``kind``, ``time`` and the kind's fields.
    #[getter]
    fn events<'py>(&self, py: Python<'py>) -> Result<Vec<Bound<'py, PyDict>>> {
        self.handles.events(py, &self.events)
    }

    fn __repr__(&self) -> String {
        let s = self.stats;
        format!(
            "StepStats(key_particles={}, segments={}, dense_particles={}, droplets={}, emitted={:e}, \
             spilled={:e}, caught={:e}, poured={:e}, splashes={}, splashed={:e}, break_ups={}, events={})",
            s.key_particles,
            s.segments,
            s.dense_particles,
            s.droplets,
            s.emitted,
            s.spilled,
            s.caught,
            s.poured,
            s.splashes,
            s.splashed,
            s.break_ups,
            s.events
        )
    }
}
