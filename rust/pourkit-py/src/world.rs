//! `pourkit.World`: wraps the core `World`; each method extracts, calls one core method and
//! converts back.

use numpy::{PyArray1, PyArray2, PyReadonlyArray2, PyUntypedArrayMethods};
use pourkit::container::ContainerParams;
use pourkit::glam::{Quat, Vec2, Vec3, Vec4};
use pourkit::{
    BreakUpParams, Composition, Concentrations, ContainerId, Delivery, FallingModel, LiquidParams,
    MAX_SPECIES, SceneParams, SplashParams, TapId, TapParams, TrackParams, World, WorldParams,
};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::collections::HashMap;

use crate::container::{PyCavity, PyOneEuro};
use crate::convert;
use crate::errors::{Error, Result};
use crate::ledger::PyLedger;
use crate::mesh::PyMesh;
use crate::snapshot::PyContainerState;
use crate::stats::PyStepStats;

/// Warns with `message` (a ``DeprecationWarning`` at the caller's line): an old name that
/// still works says what replaces it.
fn deprecated(py: Python<'_>, message: &std::ffi::CStr) -> Result<()> {
    let category = py.get_type::<pyo3::exceptions::PyDeprecationWarning>();
    PyErr::warn(py, category.as_any(), message, 1)?;
    Ok(())
}

/// A hole as Python gives it: `(centre, normal, radius)`, container frame (m, outward, m).
type HoleArgs = ([f32; 3], [f32; 3], f32);

/// Two small float32 vectors: (position, rotation) or (linear, angular) velocity.
type VectorPair<'py> = (Bound<'py, PyArray1<f32>>, Bound<'py, PyArray1<f32>>);

/// A Python class wrapping a core handle: frozen, compared and hashed by value.
macro_rules! py_handle {
    ($py:ident, $core:ty, $name:literal, $doc:literal) => {
        #[doc = $doc]
        #[pyclass(name = $name, module = "pourkit._core", frozen, eq, hash, from_py_object)]
        #[derive(Clone, Copy, PartialEq, Eq, Hash)]
        pub(crate) struct $py(pub $core);

        #[pymethods]
        impl $py {
            fn __repr__(&self) -> String {
                self.0.to_string()
            }
        }
    };
}

py_handle!(
    PyTapId,
    TapId,
    "TapId",
    "A handle to a tap of a world; valid until the tap is removed."
);
py_handle!(
    PyContainerId,
    ContainerId,
    "ContainerId",
    "A handle to a container of a world; valid until the container is removed."
);

/// An `f32` as the `f64` of its shortest decimal form (0.02_f32 as 0.02, not 0.0199999995…),
/// as Python writes the same default.
fn widen(x: f32) -> f64 {
    x.to_string().parse().unwrap_or(f64::from(x))
}

fn parse_model(model: &str) -> Result<FallingModel> {
    match model {
        "key_particles" => Ok(FallingModel::KeyParticles),
        "dense_particles" => Ok(FallingModel::DenseParticles),
        other => Err(Error::value(format!(
            "model must be 'key_particles' or 'dense_particles', got {other:?}"
        ))),
    }
}

fn parse_delivery(delivery: &str) -> Result<Delivery> {
    match delivery {
        "continuous" => Ok(Delivery::Continuous),
        "lumped" => Ok(Delivery::Lumped),
        other => Err(Error::value(format!(
            "delivery must be 'continuous' or 'lumped', got {other:?}"
        ))),
    }
}

fn delivery_name(delivery: Delivery) -> &'static str {
    match delivery {
        Delivery::Continuous => "continuous",
        Delivery::Lumped => "lumped",
    }
}

fn model_name(model: FallingModel) -> &'static str {
    match model {
        FallingModel::KeyParticles => "key_particles",
        FallingModel::DenseParticles => "dense_particles",
    }
}

/// A user function from species concentrations to a shown colour, and the concentrations it
/// was last called with for each container (so it is called again only when they change).
#[derive(Default)]
pub(crate) struct ColorFunction {
    function: Option<Py<PyAny>>,
    called_with: HashMap<ContainerId, Concentrations>,
}

/// A scene of liquid: taps, falling liquid and the ground. See the package docs.
#[pyclass(name = "World", module = "pourkit._core")]
pub(crate) struct PyWorld(pub(crate) World, ColorFunction);

/// `{name: concentration}` as the core's array, by the world's species indices.
fn concentrations(world: &World, species: Option<HashMap<String, f64>>) -> Result<Concentrations> {
    let mut out = [0.0; MAX_SPECIES];
    for (name, value) in species.into_iter().flatten() {
        out[world.species_index(&name)?] = value;
    }
    Ok(out)
}

/// The core's array as `{name: value}` over the registered species.
fn by_name(world: &World, values: Concentrations) -> HashMap<String, f64> {
    world.species_names().iter().cloned().zip(values).collect()
}

#[pymethods]
impl PyWorld {
    /// ``gravity`` is m/s²; ``join_distance`` is D, m; ``spread`` is the random spread, m/s
    /// per √s (0: off); ``seed`` seeds it and the splashes. Held liquid sloshes (``slosh``:
    /// its first mode, damping ratio ``slosh_damping`` in [0, 10]) and swirls when spun
    /// (``swirl``: its spin follows the container's with time constant ``spin_up_time``, s);
    /// ``density`` (kg/m³) weighs it. With ``color_spread``, arriving liquid shows where it
    /// came in and mixes in at ``mixing_speed`` (m/s). ``splash_*`` shape the splashes and
    /// ``break_up_length`` (radii) the break-up of unfed segments. Every default is the core's
    /// (``World.defaults()``). Ranges (outside one, ``ValueError`` naming the keyword and the range): ``gravity``'s
    /// length [0, 100] m/s², ``ground_height`` [-1e5, 1e5] m, ``join_distance`` [1e-4, 1] m,
    /// ``particles_per_ml`` [1e-3, 1e6], ``spread`` [0, 10], ``slosh_damping`` [0, 10],
    /// ``spin_up_time`` [1e-3, 1e6] s, ``density`` [1, 1e5] kg/m³, ``mixing_speed`` [1e-6, 100]
    /// m/s, ``splash_threshold_speed`` [1e-3, 1000] m/s, ``splash_volume_fraction`` [0, 0.5],
    /// ``splash_droplet_volume`` [1e-12, 1e-3] m³, ``splash_max_droplets`` [1, 64],
    /// ``splash_speed_fraction`` [0, 2], ``splash_cone_slope`` [0, 10], ``break_up_length``
    /// [1, 1000]. At most 1,000,000 particles are in flight: past that, liquid waits in its
    /// outlet (the ledger stays exact).
    #[new]
    #[pyo3(
        signature = (
            *,
            model = None,
            gravity = None,
            ground_height = None,
            join_distance = None,
            delivery = None,
            particles_per_ml = None,
            spread = None,
            seed = None,
            slosh = None,
            slosh_damping = None,
            swirl = None,
            spin_up_time = None,
            density = None,
            color_spread = None,
            mixing_speed = None,
            splash = None,
            splash_threshold_speed = None,
            splash_volume_fraction = None,
            splash_droplet_volume = None,
            splash_max_droplets = None,
            splash_speed_fraction = None,
            splash_cone_slope = None,
            break_up = None,
            break_up_length = None,
        ),
        text_signature = "(*, model='key_particles', gravity=(0.0, -9.81, 0.0), ground_height=0.0, \
            join_distance=0.02, delivery='continuous', particles_per_ml=250.0, spread=0.0, seed=0, slosh=True, \
            slosh_damping=0.02, swirl=True, spin_up_time=10.0, density=1000.0, \
            color_spread=True, mixing_speed=0.02, splash=True, splash_threshold_speed=1.0, \
            splash_volume_fraction=0.03, splash_droplet_volume=5e-08, splash_max_droplets=4, \
            splash_speed_fraction=0.3, splash_cone_slope=0.6, break_up=True, \
            break_up_length=9.02)"
    )]
    #[allow(clippy::too_many_arguments)]
    fn new(
        model: Option<&str>,
        gravity: Option<[f32; 3]>,
        ground_height: Option<f32>,
        join_distance: Option<f32>,
        delivery: Option<&str>,
        particles_per_ml: Option<f64>,
        spread: Option<f32>,
        seed: Option<u64>,
        slosh: Option<bool>,
        slosh_damping: Option<f64>,
        swirl: Option<bool>,
        spin_up_time: Option<f64>,
        density: Option<f64>,
        color_spread: Option<bool>,
        mixing_speed: Option<f64>,
        splash: Option<bool>,
        splash_threshold_speed: Option<f32>,
        splash_volume_fraction: Option<f64>,
        splash_droplet_volume: Option<f64>,
        splash_max_droplets: Option<u32>,
        splash_speed_fraction: Option<f32>,
        splash_cone_slope: Option<f32>,
        break_up: Option<bool>,
        break_up_length: Option<f32>,
    ) -> Result<Self> {
        // Every keyword left out is the core's default: the defaults are written once, there.
        let d = WorldParams::default();
        let (dl, ds, db) = (d.liquid, d.splash, d.break_up);
        let params = WorldParams {
            gravity: gravity.map_or(d.gravity, Vec3::from_array),
            ground_height: ground_height.unwrap_or(d.ground_height),
            model: model.map_or(Ok(d.model), parse_model)?,
            join_distance: join_distance.unwrap_or(d.join_distance),
            delivery: delivery.map_or(Ok(d.delivery), parse_delivery)?,
            particles_per_ml: particles_per_ml.unwrap_or(d.particles_per_ml),
            spread: spread.unwrap_or(d.spread),
            seed: seed.unwrap_or(d.seed),
            liquid: LiquidParams {
                slosh: slosh.unwrap_or(dl.slosh),
                slosh_damping: slosh_damping.unwrap_or(dl.slosh_damping),
                swirl: swirl.unwrap_or(dl.swirl),
                spin_up_time: spin_up_time.unwrap_or(dl.spin_up_time),
                density: density.unwrap_or(dl.density),
                color_spread: color_spread.unwrap_or(dl.color_spread),
                mixing_speed: mixing_speed.unwrap_or(dl.mixing_speed),
            },
            splash: SplashParams {
                enabled: splash.unwrap_or(ds.enabled),
                threshold_speed: splash_threshold_speed.unwrap_or(ds.threshold_speed),
                volume_fraction: splash_volume_fraction.unwrap_or(ds.volume_fraction),
                droplet_volume: splash_droplet_volume.unwrap_or(ds.droplet_volume),
                max_droplets: splash_max_droplets.unwrap_or(ds.max_droplets),
                speed_fraction: splash_speed_fraction.unwrap_or(ds.speed_fraction),
                cone_slope: splash_cone_slope.unwrap_or(ds.cone_slope),
            },
            break_up: BreakUpParams {
                enabled: break_up.unwrap_or(db.enabled),
                length: break_up_length.unwrap_or(db.length),
            },
            max_particles: d.max_particles,
        };
        let world = World::new(params)?;
        Ok(Self(world, ColorFunction::default()))
    }

    /// The core's defaults of every ``World()`` keyword (``WorldParams::default()``), by
    /// keyword: what a keyword left out takes. Returns a fresh dict.
    #[staticmethod]
    fn defaults(py: Python<'_>) -> Result<Bound<'_, PyDict>> {
        let d = WorldParams::default();
        let (l, s, b) = (d.liquid, d.splash, d.break_up);
        let out = PyDict::new(py);
        out.set_item("model", model_name(d.model))?;
        out.set_item("gravity", d.gravity.to_array().map(widen))?;
        out.set_item("ground_height", widen(d.ground_height))?;
        out.set_item("join_distance", widen(d.join_distance))?;
        out.set_item("delivery", delivery_name(d.delivery))?;
        out.set_item("particles_per_ml", d.particles_per_ml)?;
        out.set_item("spread", widen(d.spread))?;
        out.set_item("seed", d.seed)?;
        out.set_item("slosh", l.slosh)?;
        out.set_item("slosh_damping", l.slosh_damping)?;
        out.set_item("swirl", l.swirl)?;
        out.set_item("spin_up_time", l.spin_up_time)?;
        out.set_item("density", l.density)?;
        out.set_item("color_spread", l.color_spread)?;
        out.set_item("mixing_speed", l.mixing_speed)?;
        out.set_item("splash", s.enabled)?;
        out.set_item("splash_threshold_speed", widen(s.threshold_speed))?;
        out.set_item("splash_volume_fraction", s.volume_fraction)?;
        out.set_item("splash_droplet_volume", s.droplet_volume)?;
        out.set_item("splash_max_droplets", s.max_droplets)?;
        out.set_item("splash_speed_fraction", widen(s.speed_fraction))?;
        out.set_item("splash_cone_slope", widen(s.cone_slope))?;
        out.set_item("break_up", b.enabled)?;
        out.set_item("break_up_length", widen(b.length))?;
        Ok(out)
    }

    /// Whether arriving liquid shows where it came in before it mixes.
    #[getter]
    fn color_spread(&self) -> bool {
        self.0.params().liquid.color_spread
    }

    /// Speed of the mixing, m/s.
    #[getter]
    fn mixing_speed(&self) -> f64 {
        self.0.params().liquid.mixing_speed
    }

    /// Registers a species; returns its index.
    fn add_species(&mut self, name: &str) -> Result<usize> {
        Ok(self.0.add_species(name)?)
    }

    /// The registered species, in index order.
    #[getter]
    fn species(&self) -> Vec<String> {
        self.0.species_names().to_vec()
    }

    /// Concentration of each species held, amount per m³.
    fn species_concentrations(&self, container: PyContainerId) -> Result<HashMap<String, f64>> {
        let c = self.0.container(container.0)?;
        Ok(by_name(&self.0, c.composition().species))
    }

    /// Amount of each species held (concentration × volume).
    fn species_amounts(&self, container: PyContainerId) -> Result<HashMap<String, f64>> {
        let c = self.0.container(container.0)?;
        Ok(by_name(&self.0, c.species_amounts()))
    }

    /// Where the world's amount of species ``name`` is (a Ledger of amounts).
    fn species_ledger(&self, name: &str) -> Result<PyLedger> {
        let index = self.0.species_index(name)?;
        let totals = self.0.species_ledger(index)?;
        let held_by = self
            .0
            .containers()
            .map(|(id, c)| (PyContainerId(id), c.species_amounts()[index]))
            .collect();
        Ok(PyLedger { totals, held_by })
    }

    /// Puts ``volume`` m³ of liquid straight into ``container`` at its surface's middle (counted as
    /// the ledgers' ``initial``).
    #[pyo3(
        signature = (container, volume, color = [0.55, 0.75, 0.95, 0.5], species = None),
        text_signature = "($self, container, volume, color=(0.55, 0.75, 0.95, 0.5), species=None)"
    )]
    fn add_liquid(
        &mut self,
        container: PyContainerId,
        volume: f64,
        color: [f32; 4],
        species: Option<HashMap<String, f64>>,
    ) -> Result<()> {
        let liquid = Composition {
            color: Vec4::from_array(color),
            species: concentrations(&self.0, species)?,
        };
        Ok(self.0.add_liquid(container.0, volume, &liquid)?)
    }

    /// Volume of recently arrived liquid not yet mixed in, m³ (display only).
    fn fresh_volume(&self, container: PyContainerId) -> Result<f64> {
        let c = self.0.container(container.0)?;
        Ok(c.plume().volume)
    }

    /// (4,) the colour the mixed body shows: the colour function's, else the mix less the fresh
    /// part.
    fn shown_color<'py>(
        &self,
        py: Python<'py>,
        container: PyContainerId,
    ) -> Result<Bound<'py, PyArray1<f32>>> {
        let c = self.0.container(container.0)?;
        Ok(convert::vector(py, c.body_color().to_array().to_vec()))
    }

    /// Shows each container's liquid in ``function(concentrations)`` (r, g, b, a in [0, 1]) instead
    /// of its RGB mix; called now and after each step for each container holding liquid whose
    /// concentrations changed. Display only. If it raises (or returns a bad colour), ``step``
    /// raises that after the physics step completed, with no shown colour changed; the next step
    /// asks again. ``None`` shows the RGB mix again.
    #[pyo3(signature = (function))]
    fn set_color_function(&mut self, py: Python<'_>, function: Option<Py<PyAny>>) -> Result<()> {
        self.1 = ColorFunction {
            function,
            called_with: HashMap::new(),
        };
        if self.1.function.is_none() {
            let ids: Vec<ContainerId> = self.0.containers().map(|(id, _)| id).collect();
            for id in ids {
                self.0.set_shown_color(id, None)?;
            }
            return Ok(());
        }
        self.apply_color_function(py)
    }

    /// Whether held liquid sloshes.
    #[getter]
    fn slosh(&self) -> bool {
        self.0.params().liquid.slosh
    }

    /// Damping ratio of the first sloshing mode.
    #[getter]
    fn slosh_damping(&self) -> f64 {
        self.0.params().liquid.slosh_damping
    }

    /// Whether spun liquid swirls.
    #[getter]
    fn swirl(&self) -> bool {
        self.0.params().liquid.swirl
    }

    /// Time constant of the liquid's spin-up, s.
    #[getter]
    fn spin_up_time(&self) -> f64 {
        self.0.params().liquid.spin_up_time
    }

    /// Density of held liquid, kg/m³.
    #[getter]
    fn density(&self) -> f64 {
        self.0.params().liquid.density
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

    /// How a landing stream of key particles hands its volume over: ``'continuous'`` (what
    /// crosses a surface in a step is the part of the stream that crossed it) or ``'lumped'``
    /// (the seed paper's: a key particle's whole volume when it lands).
    #[getter]
    fn delivery(&self) -> &'static str {
        delivery_name(self.0.params().delivery)
    }

    /// Volume of one dense particle, m³.
    #[getter]
    fn dense_particle_volume(&self) -> f64 {
        self.0.params().dense_particle_volume()
    }

    /// Whether landing liquid splashes.
    #[getter]
    fn splash(&self) -> bool {
        self.0.params().splash.enabled
    }

    /// Whether unfed segments break into drops.
    #[getter]
    fn break_up(&self) -> bool {
        self.0.params().break_up.enabled
    }

    /// Adds a tap at ``position`` (m) emitting ``flow_rate`` (m³/s) at ``speed`` (m/s).
    ///
    /// ``direction`` (default straight down) is normalised; ``color`` is linear RGBA in [0, 1]
    /// (default pale blue, alpha 0.5); ``species`` maps registered species to their concentration,
    /// amount per m³. Ranges: ``speed`` [0, 100] m/s, ``flow_rate`` [0, 0.01] m³/s, each
    /// concentration [0, 1e12].
    #[pyo3(
        signature = (
            position,
            direction = [0.0, -1.0, 0.0],
            speed = 0.5,
            flow_rate = 30e-6,
            color = [0.55, 0.75, 0.95, 0.5],
            open = true,
            species = None,
        ),
        text_signature = "($self, position, direction=(0.0, -1.0, 0.0), speed=0.5, flow_rate=3e-05, \
            color=(0.55, 0.75, 0.95, 0.5), open=True, species=None)"
    )]
    #[allow(clippy::too_many_arguments)]
    fn add_tap(
        &mut self,
        position: [f32; 3],
        direction: [f32; 3],
        speed: f32,
        flow_rate: f64,
        color: [f32; 4],
        open: bool,
        species: Option<HashMap<String, f64>>,
    ) -> Result<PyTapId> {
        let params = TapParams {
            position: Vec3::from_array(position),
            direction: Vec3::from_array(direction),
            speed,
            flow_rate,
            color: Vec4::from_array(color),
            species: concentrations(&self.0, species)?,
            open,
        };
        Ok(self.0.add_tap(params).map(PyTapId)?)
    }

    /// Removes a tap; its falling liquid falls on, dense volume still in its outlet is released. An
    /// unknown tap raises KeyError.
    fn remove_tap(&mut self, tap: PyTapId) -> Result<()> {
        Ok(self.0.remove_tap(tap.0).map(drop)?)
    }

    /// The taps of the world, in the order they were added.
    fn taps(&self) -> Vec<PyTapId> {
        self.0.taps().map(|(id, _)| PyTapId(id)).collect()
    }

    /// Opens (``open=True``) or closes ``tap``: open, it emits ``flow_rate`` m³/s from the next
    /// step, starting a new segment; closed, what it emitted falls on.
    fn set_tap_open(&mut self, tap: PyTapId, open: bool) -> Result<()> {
        Ok(self.0.set_tap_open(tap.0, open)?)
    }

    /// Whether ``tap`` is open.
    fn is_open(&self, tap: PyTapId) -> Result<bool> {
        Ok(self.0.tap(tap.0).map(|t| t.params().open)?)
    }

    /// Sets what ``tap`` emits, m³/s, in [0, 0.01] (0 emits nothing).
    fn set_tap_flow_rate(&mut self, tap: PyTapId, flow_rate: f64) -> Result<()> {
        Ok(self.0.set_tap_flow_rate(tap.0, flow_rate)?)
    }

    /// Deprecated: ``set_tap_open(tap, True)``.
    fn open(&mut self, py: Python<'_>, tap: PyTapId) -> Result<()> {
        deprecated(
            py,
            c"World.open(tap) is deprecated: use World.set_tap_open(tap, True)",
        )?;
        self.set_tap_open(tap, true)
    }

    /// Deprecated: ``set_tap_open(tap, False)``.
    fn close(&mut self, py: Python<'_>, tap: PyTapId) -> Result<()> {
        deprecated(
            py,
            c"World.close(tap) is deprecated: use World.set_tap_open(tap, False)",
        )?;
        self.set_tap_open(tap, false)
    }

    /// Deprecated: ``set_tap_flow_rate(tap, flow_rate)``.
    fn set_flow_rate(&mut self, py: Python<'_>, tap: PyTapId, flow_rate: f64) -> Result<()> {
        deprecated(
            py,
            c"World.set_flow_rate(tap, q) is deprecated: use World.set_tap_flow_rate(tap, q)",
        )?;
        self.set_tap_flow_rate(tap, flow_rate)
    }

    /// Advances by ``dt`` seconds, in [1e-6, 1] (``ValueError`` naming ``dt`` outside; take a
    /// longer gap as several steps).
    fn step(&mut self, py: Python<'_>, dt: f64) -> Result<PyStepStats> {
        let stats = self.0.step(dt)?;
        self.apply_color_function(py)?;
        Ok(PyStepStats(stats))
    }

    /// Key particles in flight in segments (splash droplets not counted).
    #[getter]
    fn key_particle_count(&self) -> usize {
        self.0.key_particle_count()
    }

    /// Segments of falling liquid (unbroken pieces of stream).
    #[getter]
    fn segment_count(&self) -> usize {
        self.0.segments().len()
    }

    /// Dense particles in flight (the dense-particle model; 0 in the key-particle one).
    #[getter]
    fn dense_particle_count(&self) -> usize {
        self.0.dense_particle_count()
    }

    /// Splash droplets in flight (not counted in ``key_particle_count``).
    #[getter]
    fn droplet_count(&self) -> usize {
        self.0.droplets().len()
    }

    /// (K, 3) positions, m, segment by segment, head first.
    fn key_particle_positions<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f32>> {
        convert::vec3_array(py, self.key_particles().map(|p| p.position()))
    }

    /// (K, 3) velocities, m/s.
    fn key_particle_velocities<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f32>> {
        let velocities = self
            .key_particles()
            .map(|p| self.0.key_particle_velocity(p));
        convert::vec3_array(py, velocities)
    }

    /// (K,) volumes, m³.
    fn key_particle_volumes<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        convert::vector(py, self.key_particles().map(|p| p.volume()).collect())
    }

    /// (K, 4) linear RGBA.
    fn key_particle_colors<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f32>> {
        convert::vec4_array(py, self.key_particles().map(|p| p.color()))
    }

    /// (K,) id of the segment of each key particle.
    fn key_particle_segments<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<u64>> {
        let ids = self
            .0
            .segments()
            .iter()
            .flat_map(|s| s.particles().iter().map(|_| s.id().0));
        convert::vector(py, ids.collect())
    }

    /// (S,) ids of the segments, in the order their key particles are listed.
    fn segment_ids<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<u64>> {
        convert::vector(py, self.0.segments().iter().map(|s| s.id().0).collect())
    }

    /// (M, 3) positions of the splash droplets, m, oldest first.
    fn droplet_positions<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f32>> {
        convert::vec3_array(py, self.0.droplets().iter().map(|p| p.position()))
    }

    /// (M, 3) velocities, m/s.
    fn droplet_velocities<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f32>> {
        let droplets = self.0.droplets().iter();
        convert::vec3_array(py, droplets.map(|p| self.0.key_particle_velocity(p)))
    }

    /// (M,) volumes, m³ (counted as falling on the ledger).
    fn droplet_volumes<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        convert::vector(py, self.0.droplets().iter().map(|p| p.volume()).collect())
    }

    /// (M, 4) linear RGBA.
    fn droplet_colors<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f32>> {
        convert::vec4_array(py, self.0.droplets().iter().map(|p| p.color()))
    }

    /// (N, 3) positions, m.
    fn dense_particle_positions<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f32>> {
        convert::vec3_array(py, self.0.dense_particle_positions())
    }

    /// (N,) volumes, m³.
    fn dense_particle_volumes<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        convert::vector(py, self.0.dense_particle_volumes().collect())
    }

    /// (N, 4) linear RGBA.
    fn dense_particle_colors<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f32>> {
        convert::vec4_array(py, self.0.dense_particle_colors())
    }

    /// The envelope mesh of every segment of falling liquid: (segment id, mesh) pairs. ``sides``
    /// in [3, 256], ``rings_between`` and ``cap_rings`` in [0, 64]; more than 2**23 vertices
    /// raises ``MemoryError``.
    #[pyo3(signature = (sides = 12, rings_between = 4, cap_rings = 3))]
    fn stream_meshes(
        &self,
        sides: u32,
        rings_between: u32,
        cap_rings: u32,
    ) -> Result<Vec<(u64, PyMesh)>> {
        let params = pourkit::EnvelopeParams {
            sides,
            rings_between,
            cap_rings,
        };
        pourkit::scene::check_envelopes(&self.0, &params)?;
        let meshes = pourkit::scene::world_envelopes(&self.0, &params);
        Ok(meshes
            .into_iter()
            .map(|(id, m)| (id.0, PyMesh(m)))
            .collect())
    }

    /// Every splash droplet as one mesh: each a closed round drop of its volume.
    #[pyo3(signature = (sides = 12, cap_rings = 3))]
    fn droplet_mesh(&self, sides: u32, cap_rings: u32) -> Result<PyMesh> {
        let params = pourkit::EnvelopeParams {
            sides,
            cap_rings,
            ..pourkit::EnvelopeParams::default()
        };
        pourkit::scene::check_envelopes(&self.0, &params)?;
        Ok(PyMesh(pourkit::scene::world_droplets(&self.0, &params)))
    }

    /// The liquid held by `container` as a closed mesh in world coordinates (empty when it is
    /// empty); its free surface is triangulated with edges about `surface_spacing` m, in
    /// [1e-4, 10].
    #[pyo3(signature = (container, surface_spacing = 0.005))]
    fn liquid_mesh(&self, container: PyContainerId, surface_spacing: f32) -> Result<PyMesh> {
        pourkit::limits::SURFACE_SPACING.check32(surface_spacing)?;
        let c = self.0.container(container.0)?;
        Ok(PyMesh(pourkit::meshing::container_liquid(
            c,
            surface_spacing,
        )))
    }

    /// The glass of `container`: a closed wall `thickness` m (in [1e-5, 1]) thick around its cavity, in world
    /// coordinates (or the container's own frame with `local=True`).
    #[pyo3(
        signature = (container, thickness = 0.002, color = [0.85, 0.92, 1.0, 0.18], local = false),
        text_signature = "($self, container, thickness=0.002, color=(0.85, 0.92, 1.0, 0.18), local=False)"
    )]
    fn glass_mesh(
        &self,
        container: PyContainerId,
        thickness: f32,
        color: [f32; 4],
        local: bool,
    ) -> Result<PyMesh> {
        pourkit::limits::GLASS_THICKNESS.check32(thickness)?;
        let c = self.0.container(container.0)?;
        let wall = pourkit::meshing::glass(c.cavity(), thickness, Vec4::from_array(color));
        Ok(PyMesh(if local {
            wall
        } else {
            wall.transformed(&c.pose())
        }))
    }

    /// The scene now, assembled once in the core for the renderer and glTF export: (name,
    /// role, mesh) for the ground (``ground``, centred at ``ground_centre`` (x, z) m, side
    /// ``ground_size`` m), each container's glass (``<name> glass``, ``glass_thickness`` m,
    /// tinted ``glass_color``) and held liquid (``<name> liquid``, surface edges about
    /// ``surface_spacing`` m), each segment's stream (``stream <id>``), the splash droplets
    /// (``droplets``) and the dense particles (``particles``, spheres of ``particle_radius``
    /// m); roles are ``ground``, ``glass``, ``held_liquid``, ``stream``, ``droplets``,
    /// ``dense_particles``. ``ground``, ``glass`` and ``liquid`` say what to draw. World
    /// coordinates; empty meshes are left out.
    #[pyo3(
        signature = (
            *,
            ground = None,
            glass = None,
            liquid = None,
            ground_centre = None,
            ground_size = None,
            glass_thickness = None,
            glass_color = None,
            surface_spacing = None,
            sides = None,
            rings_between = None,
            cap_rings = None,
            particle_radius = None,
        ),
        text_signature = "($self, *, ground=True, glass=True, liquid=True, ground_centre=(0.0, 0.0), \
            ground_size=4.0, glass_thickness=0.002, glass_color=(0.85, 0.92, 1.0, 0.18), \
            surface_spacing=0.005, sides=12, rings_between=4, cap_rings=3, particle_radius=0.00125)"
    )]
    #[allow(clippy::too_many_arguments)]
    fn scene_meshes(
        &self,
        ground: Option<bool>,
        glass: Option<bool>,
        liquid: Option<bool>,
        ground_centre: Option<[f32; 2]>,
        ground_size: Option<f32>,
        glass_thickness: Option<f32>,
        glass_color: Option<[f32; 4]>,
        surface_spacing: Option<f32>,
        sides: Option<u32>,
        rings_between: Option<u32>,
        cap_rings: Option<u32>,
        particle_radius: Option<f32>,
    ) -> Result<Vec<(String, &'static str, PyMesh)>> {
        let d = SceneParams::default();
        let e = d.envelope;
        let params = SceneParams {
            ground: ground.unwrap_or(d.ground),
            ground_centre: ground_centre.map_or(d.ground_centre, Vec2::from_array),
            ground_size: ground_size.unwrap_or(d.ground_size),
            ground_color: d.ground_color,
            glass: glass.unwrap_or(d.glass),
            glass_thickness: glass_thickness.unwrap_or(d.glass_thickness),
            glass_color: glass_color.map_or(d.glass_color, Vec4::from_array),
            liquid: liquid.unwrap_or(d.liquid),
            surface_spacing: surface_spacing.unwrap_or(d.surface_spacing),
            envelope: pourkit::EnvelopeParams {
                sides: sides.unwrap_or(e.sides),
                rings_between: rings_between.unwrap_or(e.rings_between),
                cap_rings: cap_rings.unwrap_or(e.cap_rings),
            },
            particle_radius: particle_radius.unwrap_or(d.particle_radius),
        };
        let scene = pourkit::scene::assemble(&self.0, &params)?;
        Ok(scene
            .into_iter()
            .map(|m| (m.name, m.role.name(), PyMesh(m.mesh)))
            .collect())
    }

    /// Dense particles as small closed spheres of `radius` (m, in [1e-5, 1]), icospheres of
    /// `subdivisions` in [0, 6]; more than 2**23 vertices in all raises ``MemoryError``.
    #[pyo3(signature = (radius = 0.00125, subdivisions = 1))]
    fn dense_particle_spheres(&self, radius: f32, subdivisions: u32) -> Result<PyMesh> {
        let mesh = pourkit::scene::dense_particle_spheres(&self.0, radius, subdivisions)?;
        Ok(PyMesh(mesh))
    }

    /// Dense particles as the seed's camera-facing squares of side `size` (m, in [1e-5, 1]);
    /// more than 2**23 vertices raises ``MemoryError``.
    #[pyo3(signature = (camera, size = 0.0025))]
    fn dense_particle_billboards(&self, camera: [f32; 3], size: f32) -> Result<PyMesh> {
        let camera = Vec3::from_array(camera);
        let mesh = pourkit::scene::dense_particle_billboards(&self.0, camera, size)?;
        Ok(PyMesh(mesh))
    }

    /// Where the world's liquid is, m³: initial + emitted = held + falling + spilled.
    fn ledger(&self) -> PyLedger {
        let held_by = self
            .0
            .containers()
            .map(|(id, c)| (PyContainerId(id), c.volume()))
            .collect();
        PyLedger {
            totals: self.0.ledger(),
            held_by,
        }
    }

    /// Adds a container of ``cavity`` (a shape: ``pourkit.Cup(...)`` and the like) at
    /// ``position`` (m) and ``rotation`` (quaternion x, y, z, w; default identity) holding
    /// ``volume`` m³ of liquid of ``color``. ``filter`` smooths fed poses;
    /// ``max_extrapolation`` (s, default 0.05) is how long a late track is extrapolated.
    /// ``holes``: up to 4 round holes in its wall, each ``(centre, normal, radius)`` in the
    /// container's frame (m, outward, m), draining by the orifice law as their own streams.
    #[pyo3(
        signature = (
            cavity,
            *,
            position = [0.0, 0.0, 0.0],
            rotation = [0.0, 0.0, 0.0, 1.0],
            volume = 0.0,
            color = [0.55, 0.75, 0.95, 0.5],
            species = None,
            name = None,
            filter = None,
            max_extrapolation = None,
            holes = None,
        ),
        text_signature = "($self, cavity, *, position=(0.0, 0.0, 0.0), rotation=(0.0, 0.0, 0.0, 1.0), \
            volume=0.0, color=(0.55, 0.75, 0.95, 0.5), species=None, name=None, filter=None, \
            max_extrapolation=None, holes=None)"
    )]
    #[allow(clippy::too_many_arguments)]
    fn add_container(
        &mut self,
        cavity: &PyCavity,
        position: [f32; 3],
        rotation: [f32; 4],
        volume: f64,
        color: [f32; 4],
        species: Option<HashMap<String, f64>>,
        name: Option<String>,
        filter: Option<PyOneEuro>,
        max_extrapolation: Option<f64>,
        holes: Option<Vec<HoleArgs>>,
    ) -> Result<PyContainerId> {
        let defaults = TrackParams::default();
        let count = self.0.containers().count();
        let params = ContainerParams {
            name: name.unwrap_or_else(|| format!("container {count}")),
            cavity: cavity.0.clone(),
            pose: pourkit::Pose::try_new(Vec3::from_array(position), Quat::from_array(rotation))?,
            volume,
            color: Vec4::from_array(color),
            species: concentrations(&self.0, species)?,
            track: TrackParams {
                filter: filter.map(|f| f.0),
                max_extrapolation: max_extrapolation.unwrap_or(defaults.max_extrapolation),
            },
            holes: holes
                .unwrap_or_default()
                .into_iter()
                .map(|(centre, normal, radius)| pourkit::Hole {
                    centre: Vec3::from_array(centre),
                    normal: Vec3::from_array(normal),
                    radius,
                })
                .collect(),
        };
        Ok(self.0.add_container(params).map(PyContainerId)?)
    }

    /// Removes a container; the liquid it held counts as spilled.
    fn remove_container(&mut self, container: PyContainerId) -> Result<()> {
        Ok(self.0.remove_container(container.0)?)
    }

    /// The containers of the world, in the order they were added.
    fn containers(&self) -> Vec<PyContainerId> {
        self.0
            .containers()
            .map(|(id, _)| PyContainerId(id))
            .collect()
    }

    /// Moves the container there during the next step (fed samples are dropped).
    #[pyo3(
        signature = (container, position, rotation = [0.0, 0.0, 0.0, 1.0]),
        text_signature = "($self, container, position, rotation=(0.0, 0.0, 0.0, 1.0))"
    )]
    fn set_pose(
        &mut self,
        container: PyContainerId,
        position: [f32; 3],
        rotation: [f32; 4],
    ) -> Result<()> {
        let (p, q) = (Vec3::from_array(position), Quat::from_array(rotation));
        Ok(self.0.set_container_pose(container.0, p, q)?)
    }

    /// Feeds one timestamped tracker sample; the world interpolates to its step times.
    #[pyo3(
        signature = (container, time, position, rotation = [0.0, 0.0, 0.0, 1.0]),
        text_signature = "($self, container, time, position, rotation=(0.0, 0.0, 0.0, 1.0))"
    )]
    fn feed_pose(
        &mut self,
        container: PyContainerId,
        time: f64,
        position: [f32; 3],
        rotation: [f32; 4],
    ) -> Result<()> {
        let (p, q) = (Vec3::from_array(position), Quat::from_array(rotation));
        Ok(self.0.feed_container_pose(container.0, time, p, q)?)
    }

    /// Feeds a (T, 8) track: rows t, x, y, z, qx, qy, qz, qw (see pourkit.load_track_csv).
    fn feed_track(
        &mut self,
        container: PyContainerId,
        track: PyReadonlyArray2<'_, f64>,
    ) -> Result<()> {
        let shape = track.shape();
        if shape.len() != 2 || shape[1] != 8 {
            return Err(Error::value(format!(
                "track must have shape (T, 8) with columns t, x, y, z, qx, qy, qz, qw; got {shape:?}"
            )));
        }
        let rows = convert::rows8(&track)?;
        Ok(self.0.feed_container_track(container.0, &rows)?)
    }

    /// ``container`` now as one frozen ``ContainerState``: volume, level, capacity, mass, centre
    /// of mass, liquid force, surface normal, slosh frequency, swirl rate, colour, pose and
    /// velocity, fresh volume (each what the flat getter of that name returns).
    fn container(&self, container: PyContainerId) -> Result<PyContainerState> {
        Ok(PyContainerState::of(&self.0, container.0)?)
    }

    /// The name ``container`` was given (default ``container N``).
    fn container_name(&self, container: PyContainerId) -> Result<String> {
        Ok(self.0.container(container.0).map(|c| c.name().to_owned())?)
    }

    /// Held volume, m³.
    fn volume(&self, container: PyContainerId) -> Result<f64> {
        Ok(self.0.container(container.0).map(|c| c.volume())?)
    }

    /// World height of the free surface, m.
    fn level(&self, container: PyContainerId) -> Result<f64> {
        Ok(self.0.container(container.0).map(|c| c.level_height())?)
    }

    /// What it can hold at its current tilt, m³.
    fn capacity(&self, container: PyContainerId) -> Result<f64> {
        Ok(self.0.container(container.0).map(|c| c.capacity())?)
    }

    /// Mass of the held liquid, kg.
    fn mass(&self, container: PyContainerId) -> Result<f64> {
        Ok(self.0.liquid_mass(container.0)?)
    }

    /// (3,) centre of mass of the held liquid in the world, m (None when empty).
    fn center_of_mass<'py>(
        &self,
        py: Python<'py>,
        container: PyContainerId,
    ) -> Result<Option<Bound<'py, PyArray1<f32>>>> {
        let c = self.0.container(container.0)?;
        Ok(c.center_of_mass()
            .map(|p| convert::vector(py, p.to_array().to_vec())))
    }

    /// (3,) force the held liquid puts on its container, N, world frame: its weight less its mass
    /// times its centre of mass's acceleration over the last step (slosh included).
    fn liquid_force<'py>(
        &self,
        py: Python<'py>,
        container: PyContainerId,
    ) -> Result<Bound<'py, PyArray1<f32>>> {
        let force = self.0.liquid_force(container.0)?;
        Ok(convert::vector(py, force.to_array().to_vec()))
    }

    /// (3,) unit normal of the (sloshing) free surface in the world.
    fn surface_normal<'py>(
        &self,
        py: Python<'py>,
        container: PyContainerId,
    ) -> Result<Bound<'py, PyArray1<f32>>> {
        let c = self.0.container(container.0)?;
        Ok(convert::vector(
            py,
            c.surface_normal_in_world().to_array().to_vec(),
        ))
    }

    /// Natural frequency of the first sloshing mode now, rad/s (0 when empty).
    fn slosh_frequency(&self, container: PyContainerId) -> Result<f64> {
        Ok(self.0.slosh_frequency(container.0)?)
    }

    /// The liquid's spin about the container's axis, rad/s.
    fn swirl_rate(&self, container: PyContainerId) -> Result<f64> {
        Ok(self.0.container(container.0).map(|c| c.swirl_rate())?)
    }

    /// (4,) linear RGBA of the held liquid.
    fn color<'py>(
        &self,
        py: Python<'py>,
        container: PyContainerId,
    ) -> Result<Bound<'py, PyArray1<f32>>> {
        let c = self.0.container(container.0)?;
        Ok(convert::vector(py, c.color().to_array().to_vec()))
    }

    /// (position (3,), rotation (4,) x, y, z, w).
    fn pose<'py>(&self, py: Python<'py>, container: PyContainerId) -> Result<VectorPair<'py>> {
        let pose = self.0.container(container.0)?.pose();
        Ok((
            convert::vector(py, pose.position.to_array().to_vec()),
            convert::vector(py, pose.rotation.to_array().to_vec()),
        ))
    }

    /// (linear m/s, angular rad/s) over the last step.
    fn velocity<'py>(&self, py: Python<'py>, container: PyContainerId) -> Result<VectorPair<'py>> {
        let c = self.0.container(container.0)?;
        Ok((
            convert::vector(py, c.linear_velocity().to_array().to_vec()),
            convert::vector(py, c.angular_velocity().to_array().to_vec()),
        ))
    }

    fn __repr__(&self) -> String {
        format!(
            "World(model={:?}, time={}, taps={}, containers={}, key_particles={}, segments={}, dense_particles={}, droplets={})",
            model_name(self.0.params().model),
            self.0.time(),
            self.0.taps().count(),
            self.0.containers().count(),
            self.0.key_particle_count(),
            self.0.segments().len(),
            self.0.dense_particle_count(),
            self.0.droplets().len(),
        )
    }
}

impl PyWorld {
    /// Calls the colour function for each container holding liquid whose concentrations have
    /// changed since it was last called for it, then sets every colour it returned. A raised
    /// exception or a bad colour propagates before any colour is set, and those containers are
    /// asked again next time.
    fn apply_color_function(&mut self, py: Python<'_>) -> Result<()> {
        let Some(function) = &self.1.function else {
            return Ok(());
        };
        let mut shown = Vec::new();
        for (id, c) in self.0.containers() {
            let species = c.composition().species;
            if c.volume() <= 0.0 || self.1.called_with.get(&id) == Some(&species) {
                continue;
            }
            let argument = PyDict::new(py);
            for (name, value) in self.0.species_names().iter().zip(species) {
                argument.set_item(name, value)?;
            }
            let rgba: [f32; 4] = function.call1(py, (argument,))?.extract(py)?;
            if !rgba.iter().all(|x| (0.0..=1.0).contains(x)) {
                return Err(Error::value(format!(
                    "the colour function must return (r, g, b, a) in [0, 1], got {rgba:?}"
                )));
            }
            shown.push((id, species, Vec4::from_array(rgba)));
        }
        for (id, species, rgba) in shown {
            self.0.set_shown_color(id, Some(rgba))?;
            self.1.called_with.insert(id, species);
        }
        Ok(())
    }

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
