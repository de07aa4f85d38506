//! `pourkit.StepStats`: what one step did, as `World.step` returns it (the core's
//! `StepStats`, frozen).

use pyo3::prelude::*;

/// What one step did: particles and segments in flight after it, and the volumes (m³) it
/// emitted, spilled, caught, poured and splashed. Frozen; compared by value.
#[pyclass(
    name = "StepStats",
    module = "pourkit._core",
    frozen,
    eq,
    skip_from_py_object
)]
#[derive(Clone, Copy, PartialEq)]
pub(crate) struct PyStepStats(pub pourkit::StepStats);

#[pymethods]
impl PyStepStats {
    /// Key particles in flight after the step.
    #[getter]
    fn key_particles(&self) -> usize {
        self.0.key_particles
    }

    /// Segments (unbroken pieces of falling liquid) after the step.
    #[getter]
    fn segments(&self) -> usize {
        self.0.segments
    }

    /// Dense particles in flight after the step.
    #[getter]
    fn dense_particles(&self) -> usize {
        self.0.dense_particles
    }

    /// Splash droplets in flight after the step.
    #[getter]
    fn droplets(&self) -> usize {
        self.0.droplets
    }

    /// Volume the taps emitted during the step, m³.
    #[getter]
    fn emitted(&self) -> f64 {
        self.0.emitted
    }

    /// Volume that reached the ground during the step, m³.
    #[getter]
    fn spilled(&self) -> f64 {
        self.0.spilled
    }

    /// Volume that joined liquid held in containers during the step, m³.
    #[getter]
    fn caught(&self) -> f64 {
        self.0.caught
    }

    /// Volume that left containers over their lips during the step, m³.
    #[getter]
    fn poured(&self) -> f64 {
        self.0.poured
    }

    /// Impacts that threw droplets during the step.
    #[getter]
    fn splashes(&self) -> usize {
        self.0.splashes
    }

    /// Volume the splashes of the step threw, m³.
    #[getter]
    fn splashed(&self) -> f64 {
        self.0.splashed
    }

    /// Breaks of unfed segments into drops during the step (each adds a segment).
    #[getter]
    fn break_ups(&self) -> usize {
        self.0.break_ups
    }

    fn __repr__(&self) -> String {
        let s = self.0;
        format!(
            "StepStats(key_particles={}, segments={}, dense_particles={}, droplets={}, emitted={:e}, \
             spilled={:e}, caught={:e}, poured={:e}, splashes={}, splashed={:e}, break_ups={})",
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
            s.break_ups
        )
    }
}
