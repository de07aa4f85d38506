//! `pourkit.World`: wraps the core `World`; each method extracts, calls one core method and
//! converts back.

use numpy::{PyArray1, PyArray2, PyReadonlyArray2, PyUntypedArrayMethods};
use pourkit::container::ContainerParams;
use pourkit::glam::{Quat, Vec3, Vec4};
use pourkit::{
    BreakUpParams, Composition, Concentrations, ContainerId, FallingModel, LiquidParams,
    MAX_SPECIES, SplashParams, TapId, TapParams, TrackParams, World, WorldParams,
};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::collections::HashMap;

use crate::container::{PyContainer, PyOneEuro};
use crate::convert;
use crate::errors::to_py;
use crate::ledger::PyLedger;
use crate::mesh::PyMesh;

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

/// A size argument of a mesh read-out: finite and positive.
fn positive(argument: &str, value: f32) -> PyResult<()> {
    if value > 0.0 && value.is_finite() {
        Ok(())
    } else {
        Err(PyValueError::new_err(format!(
            "{argument} must be finite and greater than 0, got {value}"
        )))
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
fn concentrations(
    world: &World,
    species: Option<HashMap<String, f64>>,
) -> PyResult<Concentrations> {
    let mut out = [0.0; MAX_SPECIES];
    for (name, value) in species.into_iter().flatten() {
        out[world.species_index(&name).map_err(to_py)?] = value;
    }
    Ok(out)
}

/// The core's array as `{name: value}` over the registered species.
fn by_name(world: &World, values: Concentrations) -> HashMap<String, f64> {
    world.species_names().iter().cloned().zip(values).collect()
}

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
        slosh = true,
        slosh_damping = 0.02,
        swirl = true,
        spin_up_time = 10.0,
        density = 1000.0,
        color_spread = true,
        mixing_speed = 0.02,
        splash = true,
        splash_threshold_speed = 1.0,
        splash_volume_fraction = 0.03,
        splash_droplet_volume = 5e-8,
        splash_max_droplets = 4,
        splash_speed_fraction = 0.3,
        splash_cone_slope = 0.6,
        break_up = true,
        break_up_length = 9.02,
    ))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        model: &str,
        gravity: [f32; 3],
        ground_height: f32,
        join_distance: f32,
        particles_per_ml: f64,
        spread: f32,
        seed: u64,
        slosh: bool,
        slosh_damping: f64,
        swirl: bool,
        spin_up_time: f64,
        density: f64,
        color_spread: bool,
        mixing_speed: f64,
        splash: bool,
        splash_threshold_speed: f32,
        splash_volume_fraction: f64,
        splash_droplet_volume: f64,
        splash_max_droplets: u32,
        splash_speed_fraction: f32,
        splash_cone_slope: f32,
        break_up: bool,
        break_up_length: f32,
    ) -> PyResult<Self> {
        let params = WorldParams {
            gravity: Vec3::from_array(gravity),
            ground_height,
            model: parse_model(model)?,
            join_distance,
            particles_per_ml,
            spread,
            seed,
            liquid: LiquidParams {
                slosh,
                slosh_damping,
                swirl,
                spin_up_time,
                density,
                color_spread,
                mixing_speed,
            },
            splash: SplashParams {
                enabled: splash,
                threshold_speed: splash_threshold_speed,
                volume_fraction: splash_volume_fraction,
                droplet_volume: splash_droplet_volume,
                max_droplets: splash_max_droplets,
                speed_fraction: splash_speed_fraction,
                cone_slope: splash_cone_slope,
            },
            break_up: BreakUpParams {
                enabled: break_up,
                length: break_up_length,
            },
        };
        let world = World::new(params).map_err(to_py)?;
        Ok(Self(world, ColorFunction::default()))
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
    fn add_species(&mut self, name: &str) -> PyResult<usize> {
        self.0.add_species(name).map_err(to_py)
    }

    /// The registered species, in index order.
    #[getter]
    fn species(&self) -> Vec<String> {
        self.0.species_names().to_vec()
    }

    fn species_concentrations(&self, container: PyContainerId) -> PyResult<HashMap<String, f64>> {
        let c = self.0.container(container.0).map_err(to_py)?;
        Ok(by_name(&self.0, c.composition().species))
    }

    fn species_amounts(&self, container: PyContainerId) -> PyResult<HashMap<String, f64>> {
        let c = self.0.container(container.0).map_err(to_py)?;
        Ok(by_name(&self.0, c.species_amounts()))
    }

    fn species_ledger(&self, name: &str) -> PyResult<PyLedger> {
        let index = self.0.species_index(name).map_err(to_py)?;
        let totals = self.0.species_ledger(index).map_err(to_py)?;
        let held_by = self
            .0
            .containers()
            .map(|(id, c)| (PyContainerId(id), c.species_amounts()[index]))
            .collect();
        Ok(PyLedger { totals, held_by })
    }

    #[pyo3(signature = (container, volume, color = [0.55, 0.75, 0.95, 0.5], species = None))]
    fn add_liquid(
        &mut self,
        container: PyContainerId,
        volume: f64,
        color: [f32; 4],
        species: Option<HashMap<String, f64>>,
    ) -> PyResult<()> {
        let liquid = Composition {
            color: Vec4::from_array(color),
            species: concentrations(&self.0, species)?,
        };
        self.0
            .add_liquid(container.0, volume, &liquid)
            .map_err(to_py)
    }

    fn fresh_volume(&self, container: PyContainerId) -> PyResult<f64> {
        let c = self.0.container(container.0).map_err(to_py)?;
        Ok(c.plume().volume)
    }

    fn shown_color<'py>(
        &self,
        py: Python<'py>,
        container: PyContainerId,
    ) -> PyResult<Bound<'py, PyArray1<f32>>> {
        let c = self.0.container(container.0).map_err(to_py)?;
        Ok(convert::vector(py, c.body_color().to_array().to_vec()))
    }

    #[pyo3(signature = (function))]
    fn set_color_function(&mut self, py: Python<'_>, function: Option<Py<PyAny>>) -> PyResult<()> {
        self.1 = ColorFunction {
            function,
            called_with: HashMap::new(),
        };
        if self.1.function.is_none() {
            let ids: Vec<ContainerId> = self.0.containers().map(|(id, _)| id).collect();
            for id in ids {
                self.0.set_shown_color(id, None).map_err(to_py)?;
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

    #[pyo3(signature = (
        position,
        direction = [0.0, -1.0, 0.0],
        speed = 0.5,
        flow_rate = 30e-6,
        color = [0.55, 0.75, 0.95, 0.5],
        open = true,
        species = None,
    ))]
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
    ) -> PyResult<PyTapId> {
        let params = TapParams {
            position: Vec3::from_array(position),
            direction: Vec3::from_array(direction),
            speed,
            flow_rate,
            color: Vec4::from_array(color),
            species: concentrations(&self.0, species)?,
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

    fn step(&mut self, py: Python<'_>, dt: f64) -> PyResult<()> {
        self.0.step(dt).map_err(to_py)?;
        self.apply_color_function(py)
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

    #[getter]
    fn droplet_count(&self) -> usize {
        self.0.droplets().len()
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

    fn droplet_positions<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f32>> {
        convert::vec3_array(py, self.0.droplets().iter().map(|p| p.position()))
    }

    fn droplet_velocities<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f32>> {
        let droplets = self.0.droplets().iter();
        convert::vec3_array(py, droplets.map(|p| self.0.key_particle_velocity(p)))
    }

    fn droplet_volumes<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        convert::vector(py, self.0.droplets().iter().map(|p| p.volume()).collect())
    }

    fn droplet_colors<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f32>> {
        convert::vec4_array(py, self.0.droplets().iter().map(|p| p.color()))
    }

    fn dense_particle_positions<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f32>> {
        convert::vec3_array(py, self.0.dense_particle_positions())
    }

    fn dense_particle_volumes<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        convert::vector(py, self.0.dense_particle_volumes().collect())
    }

    fn dense_particle_colors<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f32>> {
        convert::vec4_array(py, self.0.dense_particle_colors())
    }

    /// The envelope mesh of every segment of falling liquid: (segment id, mesh) pairs.
    #[pyo3(signature = (sides = 12, rings_between = 4, cap_rings = 3))]
    fn stream_meshes(
        &self,
        sides: u32,
        rings_between: u32,
        cap_rings: u32,
    ) -> PyResult<Vec<(u64, PyMesh)>> {
        let params = pourkit::EnvelopeParams {
            sides,
            rings_between,
            cap_rings,
        };
        params.validate().map_err(to_py)?;
        let meshes = pourkit::envelope::world_envelopes(&self.0, &params);
        Ok(meshes
            .into_iter()
            .map(|(id, m)| (id.0, PyMesh(m)))
            .collect())
    }

    /// Every splash droplet as one mesh: each a closed round drop of its volume.
    #[pyo3(signature = (sides = 12, cap_rings = 3))]
    fn droplet_mesh(&self, sides: u32, cap_rings: u32) -> PyResult<PyMesh> {
        let params = pourkit::EnvelopeParams {
            sides,
            cap_rings,
            ..pourkit::EnvelopeParams::default()
        };
        params.validate().map_err(to_py)?;
        Ok(PyMesh(pourkit::envelope::world_droplets(&self.0, &params)))
    }

    /// The liquid held by `container` as a closed mesh in world coordinates (empty when it is
    /// empty); its free surface is triangulated with edges about `surface_spacing` m.
    #[pyo3(signature = (container, surface_spacing = 0.005))]
    fn liquid_mesh(&self, container: PyContainerId, surface_spacing: f32) -> PyResult<PyMesh> {
        positive("surface_spacing", surface_spacing)?;
        let c = self.0.container(container.0).map_err(to_py)?;
        Ok(PyMesh(pourkit::container::container_liquid(
            c,
            surface_spacing,
        )))
    }

    /// The glass of `container`: a closed wall `thickness` m thick around its cavity, in world
    /// coordinates (or the container's own frame with `local=True`).
    #[pyo3(signature = (container, thickness = 0.002, color = [0.85, 0.92, 1.0, 0.18], local = false))]
    fn glass_mesh(
        &self,
        container: PyContainerId,
        thickness: f32,
        color: [f32; 4],
        local: bool,
    ) -> PyResult<PyMesh> {
        positive("thickness", thickness)?;
        let c = self.0.container(container.0).map_err(to_py)?;
        let wall = pourkit::container::glass(c.cavity(), thickness, Vec4::from_array(color));
        Ok(PyMesh(if local {
            wall
        } else {
            wall.transformed(&c.pose())
        }))
    }

    /// Dense particles as small closed spheres of `radius` (m).
    #[pyo3(signature = (radius = 0.00125, subdivisions = 1))]
    fn dense_particle_spheres(&self, radius: f32, subdivisions: u32) -> PyResult<PyMesh> {
        positive("radius", radius)?;
        let positions: Vec<Vec3> = self.0.dense_particle_positions().collect();
        let colors: Vec<Vec4> = self.0.dense_particle_colors().collect();
        Ok(PyMesh(pourkit::envelope::spheres(
            &positions,
            &colors,
            radius,
            subdivisions,
        )))
    }

    /// Dense particles as the seed's camera-facing squares of side `size` (m).
    #[pyo3(signature = (camera, size = 0.0025))]
    fn dense_particle_billboards(&self, camera: [f32; 3], size: f32) -> PyResult<PyMesh> {
        positive("size", size)?;
        let camera = Vec3::from_array(camera);
        let positions: Vec<Vec3> = self.0.dense_particle_positions().collect();
        let colors: Vec<Vec4> = self.0.dense_particle_colors().collect();
        Ok(PyMesh(pourkit::envelope::billboards(
            &positions, &colors, camera, size,
        )))
    }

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

    #[pyo3(signature = (
        container,
        *,
        position = [0.0, 0.0, 0.0],
        rotation = [0.0, 0.0, 0.0, 1.0],
        volume = 0.0,
        color = [0.55, 0.75, 0.95, 0.5],
        species = None,
        name = None,
        filter = None,
        max_extrapolation = None,
    ))]
    #[allow(clippy::too_many_arguments)]
    fn add_container(
        &mut self,
        container: &PyContainer,
        position: [f32; 3],
        rotation: [f32; 4],
        volume: f64,
        color: [f32; 4],
        species: Option<HashMap<String, f64>>,
        name: Option<String>,
        filter: Option<PyOneEuro>,
        max_extrapolation: Option<f64>,
    ) -> PyResult<PyContainerId> {
        let defaults = TrackParams::default();
        let count = self.0.containers().count();
        let params = ContainerParams {
            name: name.unwrap_or_else(|| format!("container {count}")),
            cavity: container.0.clone(),
            pose: pourkit::Pose::try_new(Vec3::from_array(position), Quat::from_array(rotation))
                .map_err(to_py)?,
            volume,
            color: Vec4::from_array(color),
            species: concentrations(&self.0, species)?,
            track: TrackParams {
                filter: filter.map(|f| f.0),
                max_extrapolation: max_extrapolation.unwrap_or(defaults.max_extrapolation),
            },
        };
        self.0
            .add_container(params)
            .map(PyContainerId)
            .map_err(to_py)
    }

    fn remove_container(&mut self, container: PyContainerId) -> PyResult<()> {
        self.0.remove_container(container.0).map_err(to_py)
    }

    fn containers(&self) -> Vec<PyContainerId> {
        self.0
            .containers()
            .map(|(id, _)| PyContainerId(id))
            .collect()
    }

    #[pyo3(signature = (container, position, rotation = [0.0, 0.0, 0.0, 1.0]))]
    fn set_pose(
        &mut self,
        container: PyContainerId,
        position: [f32; 3],
        rotation: [f32; 4],
    ) -> PyResult<()> {
        let (p, q) = (Vec3::from_array(position), Quat::from_array(rotation));
        self.0.set_container_pose(container.0, p, q).map_err(to_py)
    }

    #[pyo3(signature = (container, time, position, rotation = [0.0, 0.0, 0.0, 1.0]))]
    fn feed_pose(
        &mut self,
        container: PyContainerId,
        time: f64,
        position: [f32; 3],
        rotation: [f32; 4],
    ) -> PyResult<()> {
        let (p, q) = (Vec3::from_array(position), Quat::from_array(rotation));
        self.0
            .feed_container_pose(container.0, time, p, q)
            .map_err(to_py)
    }

    fn feed_track(
        &mut self,
        container: PyContainerId,
        track: PyReadonlyArray2<'_, f64>,
    ) -> PyResult<()> {
        let shape = track.shape();
        if shape.len() != 2 || shape[1] != 8 {
            return Err(PyValueError::new_err(format!(
                "track must have shape (T, 8) with columns t, x, y, z, qx, qy, qz, qw; got {shape:?}"
            )));
        }
        let rows = convert::rows8(&track)?;
        self.0
            .feed_container_track(container.0, &rows)
            .map_err(to_py)
    }

    fn container_name(&self, container: PyContainerId) -> PyResult<String> {
        self.0
            .container(container.0)
            .map(|c| c.name().to_owned())
            .map_err(to_py)
    }

    fn volume(&self, container: PyContainerId) -> PyResult<f64> {
        self.0
            .container(container.0)
            .map(|c| c.volume())
            .map_err(to_py)
    }

    fn level(&self, container: PyContainerId) -> PyResult<f64> {
        self.0
            .container(container.0)
            .map(|c| c.level_height())
            .map_err(to_py)
    }

    fn capacity(&self, container: PyContainerId) -> PyResult<f64> {
        self.0
            .container(container.0)
            .map(|c| c.capacity())
            .map_err(to_py)
    }

    fn mass(&self, container: PyContainerId) -> PyResult<f64> {
        self.0.liquid_mass(container.0).map_err(to_py)
    }

    fn center_of_mass<'py>(
        &self,
        py: Python<'py>,
        container: PyContainerId,
    ) -> PyResult<Option<Bound<'py, PyArray1<f32>>>> {
        let c = self.0.container(container.0).map_err(to_py)?;
        Ok(c.centre_of_mass()
            .map(|p| convert::vector(py, p.to_array().to_vec())))
    }

    fn liquid_force<'py>(
        &self,
        py: Python<'py>,
        container: PyContainerId,
    ) -> PyResult<Bound<'py, PyArray1<f32>>> {
        let force = self.0.liquid_force(container.0).map_err(to_py)?;
        Ok(convert::vector(py, force.to_array().to_vec()))
    }

    fn surface_normal<'py>(
        &self,
        py: Python<'py>,
        container: PyContainerId,
    ) -> PyResult<Bound<'py, PyArray1<f32>>> {
        let c = self.0.container(container.0).map_err(to_py)?;
        Ok(convert::vector(
            py,
            c.surface_normal_in_world().to_array().to_vec(),
        ))
    }

    fn slosh_frequency(&self, container: PyContainerId) -> PyResult<f64> {
        self.0.slosh_frequency(container.0).map_err(to_py)
    }

    fn swirl_rate(&self, container: PyContainerId) -> PyResult<f64> {
        self.0
            .container(container.0)
            .map(|c| c.swirl_rate())
            .map_err(to_py)
    }

    fn color<'py>(
        &self,
        py: Python<'py>,
        container: PyContainerId,
    ) -> PyResult<Bound<'py, PyArray1<f32>>> {
        let c = self.0.container(container.0).map_err(to_py)?;
        Ok(convert::vector(py, c.color().to_array().to_vec()))
    }

    fn pose<'py>(&self, py: Python<'py>, container: PyContainerId) -> PyResult<VectorPair<'py>> {
        let pose = self.0.container(container.0).map_err(to_py)?.pose();
        Ok((
            convert::vector(py, pose.position.to_array().to_vec()),
            convert::vector(py, pose.rotation.to_array().to_vec()),
        ))
    }

    fn velocity<'py>(
        &self,
        py: Python<'py>,
        container: PyContainerId,
    ) -> PyResult<VectorPair<'py>> {
        let c = self.0.container(container.0).map_err(to_py)?;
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
    fn apply_color_function(&mut self, py: Python<'_>) -> PyResult<()> {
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
                return Err(PyValueError::new_err(format!(
                    "the colour function must return (r, g, b, a) in [0, 1], got {rgba:?}"
                )));
            }
            shown.push((id, species, Vec4::from_array(rgba)));
        }
        for (id, species, rgba) in shown {
            self.0.set_shown_color(id, Some(rgba)).map_err(to_py)?;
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
