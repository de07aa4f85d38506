//! `pourkit.World`: wraps the core `World`; each method extracts, calls one core method and
//! converts back.

use numpy::{PyArray1, PyArray2};
use pourkit::glam::{Vec3, Vec4};
use pourkit::{FallingModel, TapId, TapParams, World, WorldParams};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

use crate::convert;
use crate::errors::to_py;
use crate::ledger::PyLedger;

/// A handle to a tap of a world. Compare and hash it; it stays valid until the tap is removed.
#[pyclass(
    name = "TapId",
    module = "pourkit._core",
    frozen,
    eq,
    hash,
    from_py_object
)]
#[derive(Clone, Copy, PartialEq, Eq, Hash)]
pub(crate) struct PyTapId(pub TapId);

#[pymethods]
impl PyTapId {
    fn __repr__(&self) -> String {
        self.0.to_string()
    }
}

fn parse_model(model: &str) -> PyResult<FallingModel> {
    match model {
        "key_particles" => Ok(FallingModel::KeyParticles),
        "dense_particles" => Ok(FallingModel::DenseParticles),
        other => Err(PyValueError::new_err(format!(
            "model must be 'key_particles' or 'dense_particles', got {other:?}"
        ))),
    }
}

fn model_name(model: FallingModel) -> &'static str {
    match model {
        FallingModel::KeyParticles => "key_particles",
        FallingModel::DenseParticles => "dense_particles",
    }
}

/// A scene of liquid: taps, falling liquid and the ground. See the package docs.
#[pyclass(name = "World", module = "pourkit._core")]
pub(crate) struct PyWorld(World);

#[pymethods]
impl PyWorld {
    #[new]
    #[pyo3(signature = (
        *,
        model = "key_particles",
        gravity = [0.0, -9.81, 0.0],
        ground_height = 0.0,
        join_distance = 0.02,
        particles_per_ml = 250.0,
        spread = 0.0,
        seed = 0,
    ))]
    fn new(
        model: &str,
        gravity: [f32; 3],
        ground_height: f32,
        join_distance: f32,
        particles_per_ml: f64,
        spread: f32,
        seed: u64,
    ) -> PyResult<Self> {
        let params = WorldParams {
            gravity: Vec3::from_array(gravity),
            ground_height,
            model: parse_model(model)?,
            join_distance,
            particles_per_ml,
            spread,
            seed,
        };
        World::new(params).map(Self).map_err(to_py)
    }

    /// "key_particles" or "dense_particles".
    #[getter]
    fn model(&self) -> &'static str {
        model_name(self.0.params().model)
    }

    /// Simulated time, s.
    #[getter]
    fn time(&self) -> f64 {
        self.0.time()
    }

    /// Distance D of the generation rule, m.
    #[getter]
    fn join_distance(&self) -> f32 {
        self.0.params().join_distance
    }

    /// Volume of one dense particle, m³.
    #[getter]
    fn dense_particle_volume(&self) -> f64 {
        self.0.params().dense_particle_volume()
    }

    #[pyo3(signature = (
        position,
        direction = [0.0, -1.0, 0.0],
        speed = 0.5,
        flow_rate = 30e-6,
        color = [0.55, 0.75, 0.95, 0.5],
        open = true,
    ))]
    fn add_tap(
        &mut self,
        position: [f32; 3],
        direction: [f32; 3],
        speed: f32,
        flow_rate: f64,
        color: [f32; 4],
        open: bool,
    ) -> PyResult<PyTapId> {
        let params = TapParams {
            position: Vec3::from_array(position),
            direction: Vec3::from_array(direction),
            speed,
            flow_rate,
            color: Vec4::from_array(color),
            open,
        };
        self.0.add_tap(params).map(PyTapId).map_err(to_py)
    }

    fn remove_tap(&mut self, tap: PyTapId) -> PyResult<()> {
        self.0.remove_tap(tap.0).map(drop).map_err(to_py)
    }

    fn taps(&self) -> Vec<PyTapId> {
        self.0.taps().map(|(id, _)| PyTapId(id)).collect()
    }

    fn open(&mut self, tap: PyTapId) -> PyResult<()> {
        self.0.set_tap_open(tap.0, true).map_err(to_py)
    }

    fn close(&mut self, tap: PyTapId) -> PyResult<()> {
        self.0.set_tap_open(tap.0, false).map_err(to_py)
    }

    fn is_open(&self, tap: PyTapId) -> PyResult<bool> {
        self.0.tap(tap.0).map(|t| t.params().open).map_err(to_py)
    }

    fn set_flow_rate(&mut self, tap: PyTapId, flow_rate: f64) -> PyResult<()> {
        self.0.set_tap_flow_rate(tap.0, flow_rate).map_err(to_py)
    }

    fn step(&mut self, dt: f64) -> PyResult<()> {
        self.0.step(dt).map(drop).map_err(to_py)
    }

    #[getter]
    fn key_particle_count(&self) -> usize {
        self.0.key_particle_count()
    }

    #[getter]
    fn segment_count(&self) -> usize {
        self.0.segments().len()
    }

    #[getter]
    fn dense_particle_count(&self) -> usize {
        self.0.dense_particle_count()
    }

    fn key_particle_positions<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f32>> {
        convert::vec3_array(py, self.key_particles().map(|p| p.position()))
    }

    fn key_particle_velocities<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f32>> {
        let velocities = self
            .key_particles()
            .map(|p| self.0.key_particle_velocity(p));
        convert::vec3_array(py, velocities)
    }

    fn key_particle_volumes<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        convert::vector(py, self.key_particles().map(|p| p.volume()).collect())
    }

    fn key_particle_colors<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f32>> {
        convert::vec4_array(py, self.key_particles().map(|p| p.color()))
    }

    fn key_particle_segments<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<u64>> {
        let ids = self
            .0
            .segments()
            .iter()
            .flat_map(|s| s.particles().iter().map(|_| s.id().0));
        convert::vector(py, ids.collect())
    }

    fn segment_ids<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<u64>> {
        convert::vector(py, self.0.segments().iter().map(|s| s.id().0).collect())
    }

    fn dense_particle_positions<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f32>> {
        convert::vec3_array(py, self.0.dense_particle_positions())
    }

    fn dense_particle_volumes<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        convert::vector(py, self.0.dense_particle_volumes().to_vec())
    }

    fn dense_particle_colors<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f32>> {
        convert::vec4_array(py, self.0.dense_particle_colors().iter().copied())
    }

    fn ledger(&self) -> PyLedger {
        PyLedger(self.0.ledger())
    }

    fn __repr__(&self) -> String {
        format!(
            "World(model={:?}, time={}, taps={}, key_particles={}, segments={}, dense_particles={})",
            model_name(self.0.params().model),
            self.0.time(),
            self.0.taps().count(),
            self.0.key_particle_count(),
            self.0.segments().len(),
            self.0.dense_particle_count(),
        )
    }
}

impl PyWorld {
    fn key_particles(&self) -> impl ExactSizeIterator<Item = &pourkit::KeyParticle> {
        let n = self.0.key_particle_count();
        ExactLen(self.0.segments().iter().flat_map(|s| s.particles()), n)
    }
}

/// An iterator of known length (the core counts key particles; `flat_map` cannot).
struct ExactLen<I>(I, usize);

impl<I: Iterator> Iterator for ExactLen<I> {
    type Item = I::Item;
    fn next(&mut self) -> Option<I::Item> {
        let item = self.0.next()?;
        self.1 -= 1;
        Some(item)
    }
    fn size_hint(&self) -> (usize, Option<usize>) {
        (self.1, Some(self.1))
    }
}

impl<I: Iterator> ExactSizeIterator for ExactLen<I> {}
