//! `pourkit.World`: wraps the core `World`; each method converts its arguments (`args`), calls
//! one core method and converts back.
//!
//! The core world sits behind a mutex, locked without the GIL held (PyO3's `lock_py_attached`),
//! so `step` runs with the GIL released: separate worlds step side by side in separate threads,
//! and one world stepped from several threads takes turns. Python code (the colour function,
//! argument conversion) never runs while the world is locked.

use std::sync::{Mutex, MutexGuard};

use numpy::{PyArray1, PyArray2};
use pourkit::container::ContainerParams;
use pourkit::glam::{DVec3, Quat, Vec2, Vec3, Vec4};
use pourkit::{
    BreakUpParams, Composition, Concentrations, ContainerId, Delivery, FallingModel, LiquidParams,
    MAX_SPECIES, PourError, Reaction, SceneParams, SplashParams, TapId, TapParams, TrackParams,
    World, WorldParams,
};
use pyo3::prelude::*;
use pyo3::sync::MutexExt;
use pyo3::types::{PyBytes, PyDict};
use std::collections::HashMap;

use crate::args::{self, Opt};
use crate::color::{self, ColorFunction};
use crate::container::{PyCavity, PyOneEuro};
use crate::convert;
use crate::errors::{Error, Result, warn_if_unusual};
use crate::events::Handles;
use crate::handles::{PyContainerId, PyTapId, new_world_tag};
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

/// Two small float32 vectors: (linear, angular) velocity.
type VectorPair<'py> = (Bound<'py, PyArray1<f32>>, Bound<'py, PyArray1<f32>>);
/// An absolute position (float64) and a rotation (float32).
type PosePair<'py> = (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f32>>);

/// An `f32` as the `f64` of its shortest decimal form (0.02_f32 as 0.02, not 0.0199999995…),
/// as Python writes the same default.
fn widen(x: f32) -> f64 {
    x.to_string().parse().unwrap_or(f64::from(x))
}

const MODELS: [&str; 2] = ["key_particles", "dense_particles"];
const DELIVERIES: [&str; 2] = ["continuous", "lumped"];

fn parse_model(model: &Bound<'_, PyAny>) -> Result<FallingModel> {
    Ok(match args::choice(model, "model", &MODELS)? {
        0 => FallingModel::KeyParticles,
        _ => FallingModel::DenseParticles,
    })
}

fn parse_delivery(delivery: &Bound<'_, PyAny>) -> Result<Delivery> {
    Ok(match args::choice(delivery, "delivery", &DELIVERIES)? {
        0 => Delivery::Continuous,
        _ => Delivery::Lumped,
    })
}

fn delivery_name(delivery: Delivery) -> &'static str {
    match delivery {
        Delivery::Continuous => DELIVERIES[0],
        Delivery::Lumped => DELIVERIES[1],
    }
}

fn model_name(model: FallingModel) -> &'static str {
    match model {
        FallingModel::KeyParticles => MODELS[0],
        FallingModel::DenseParticles => MODELS[1],
    }
}

/// `{from: volume}` of `pairs`, the sources as this world's handles.
fn sources<'py>(
    py: Python<'py>,
    handles: Handles,
    pairs: impl IntoIterator<Item = (pourkit::Source, f64)>,
) -> Result<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for (from, volume) in pairs {
        d.set_item(handles.source(py, from)?, volume)?;
    }
    Ok(d)
}

/// What the mutex guards: the core world and the colour function's bookkeeping.
pub(crate) struct State {
    pub(crate) world: World,
    pub(crate) color: ColorFunction,
}

/// A scene of liquid: taps, falling liquid and the ground. See the package docs.
#[pyclass(name = "World", module = "pourkit._core", frozen)]
pub(crate) struct PyWorld {
    state: Mutex<State>,
    /// Which world this is: handles carry it, so one from another world is refused.
    tag: u64,
}

impl PyWorld {
    /// The world, locked: waits with the GIL released, so a thread stepping it can finish.
    pub(crate) fn lock(&self, py: Python<'_>) -> Result<MutexGuard<'_, State>> {
        // Free (the usual case): take it at once, keeping the GIL; else wait without it.
        match self.state.try_lock() {
            Ok(state) => Ok(state),
            Err(std::sync::TryLockError::WouldBlock) => {
                self.state.lock_py_attached(py).map_err(|_| Error::Poisoned)
            }
            Err(std::sync::TryLockError::Poisoned(_)) => Err(Error::Poisoned),
        }
    }

    /// `f` of the locked core world.
    fn read<T>(&self, py: Python<'_>, f: impl FnOnce(&World) -> T) -> Result<T> {
        Ok(f(&self.lock(py)?.world))
    }

    /// `f` of the locked core world, which it may change.
    fn write<T>(&self, py: Python<'_>, f: impl FnOnce(&mut World) -> T) -> Result<T> {
        Ok(f(&mut self.lock(py)?.world))
    }

    /// A new Python world (a fresh tag) around `world`.
    fn of(world: World, color: ColorFunction) -> Self {
        Self {
            state: Mutex::new(State { world, color }),
            tag: new_world_tag(),
        }
    }

    fn tap(&self, tap: &Bound<'_, PyAny>) -> Result<TapId> {
        PyTapId::of(tap, "tap", self.tag)
    }

    fn container_id(&self, container: &Bound<'_, PyAny>) -> Result<ContainerId> {
        PyContainerId::of(container, "container", self.tag)
    }

    /// A core container id as the Python handle of this world.
    pub(crate) fn handle(&self, id: ContainerId) -> PyContainerId {
        PyContainerId {
            id,
            world: self.tag,
        }
    }

    fn tap_handle(&self, id: TapId) -> PyTapId {
        PyTapId {
            id,
            world: self.tag,
        }
    }

    /// `{name: concentration}` as the core's array, by the world's species indices.
    fn concentrations(
        &self,
        py: Python<'_>,
        species: &HashMap<String, f64>,
    ) -> Result<Concentrations> {
        let state = self.lock(py)?;
        let mut out = [0.0; MAX_SPECIES];
        for (name, value) in species {
            out[state.world.species_index(name)?] = *value;
        }
        Ok(out)
    }
}

/// The core's array as `{name: value}` over the registered species.
fn by_name(world: &World, values: Concentrations) -> HashMap<String, f64> {
    world.species_names().iter().cloned().zip(values).collect()
}

/// A container's pose arguments: the absolute position and the rotation.
fn pose_of(py: Python<'_>, position: Opt<'_, '_>, rotation: Opt<'_, '_>) -> Result<(DVec3, Quat)> {
    let position = match position {
        Some(p) => DVec3::from_array(args::point(p, "position")?),
        None => DVec3::ZERO,
    };
    let rotation = match rotation {
        Some(r) => Quat::from_array(args::rotation(py, r, "rotation")?),
        None => Quat::IDENTITY,
    };
    Ok((position, rotation))
}

/// `holes` as Python gives them: up to 4 of `(centre, normal, radius)`, container frame.
fn holes_of(holes: Opt<'_, '_>) -> Result<Vec<pourkit::Hole>> {
    let Some(holes) = holes else {
        return Ok(Vec::new());
    };
    let expected = "a list of (centre, normal, radius) holes";
    args::each(holes, "holes", expected, |hole, name| {
        let [centre, normal, radius] =
            args::each(hole, name, "(centre, normal, radius)", |v, _| Ok(v.clone()))?
                .try_into()
                .map_err(|_| Error::value(format!("{name} must be (centre, normal, radius)")))?;
        Ok(pourkit::Hole {
            centre: Vec3::from_array(args::vec3(&centre, &format!("{name}.centre"))?),
            normal: Vec3::from_array(args::vec3(&normal, &format!("{name}.normal"))?),
            radius: args::real32(&radius, &format!("{name}.radius"))?,
        })
    })
}

#[pymethods]
impl PyWorld {
    /// ``gravity`` is m/s²; ``join_distance`` is D, m; ``spread`` is the random spread, m/s
    /// per √s (0: off); ``seed`` seeds it and the splashes. Held liquid sloshes (``slosh``:
    /// its first mode, damping ratio ``slosh_damping`` in [0, 10]) and swirls when spun
    /// (``swirl``: its spin follows the container's with time constant ``spin_up_time``, s);
    /// ``density`` (kg/m³) weighs it. With ``color_spread``, arriving liquid shows where it
    /// came in and mixes in at ``mixing_speed`` (m/s). ``splash_*`` shape the splashes and
    /// ``break_up_length`` (radii) the break-up of unfed segments. ``origin`` (m, absolute) is
    /// what the float32 read-outs are relative to (None: the first tap or container placed sets
    /// it; see ``World.origin``). Every default is the core's (``World.defaults()``).
    ///
    /// Ranges (outside one, ``ValueError`` naming the keyword and the range): ``gravity``'s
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
            origin = None,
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
        text_signature = "(*, model='key_particles', gravity=(0.0, -9.81, 0.0), origin=None, ground_height=0.0, \
            join_distance=0.02, delivery='continuous', particles_per_ml=250.0, spread=0.0, seed=0, slosh=True, \
            slosh_damping=0.02, swirl=True, spin_up_time=10.0, density=1000.0, \
            color_spread=True, mixing_speed=0.02, splash=True, splash_threshold_speed=1.0, \
            splash_volume_fraction=0.03, splash_droplet_volume=5e-08, splash_max_droplets=4, \
            splash_speed_fraction=0.3, splash_cone_slope=0.6, break_up=True, \
            break_up_length=9.02)"
    )]
    #[allow(clippy::too_many_arguments)]
    fn new(
        model: Opt<'_, '_>,
        gravity: Opt<'_, '_>,
        origin: Opt<'_, '_>,
        ground_height: Opt<'_, '_>,
        join_distance: Opt<'_, '_>,
        delivery: Opt<'_, '_>,
        particles_per_ml: Opt<'_, '_>,
        spread: Opt<'_, '_>,
        seed: Opt<'_, '_>,
        slosh: Opt<'_, '_>,
        slosh_damping: Opt<'_, '_>,
        swirl: Opt<'_, '_>,
        spin_up_time: Opt<'_, '_>,
        density: Opt<'_, '_>,
        color_spread: Opt<'_, '_>,
        mixing_speed: Opt<'_, '_>,
        splash: Opt<'_, '_>,
        splash_threshold_speed: Opt<'_, '_>,
        splash_volume_fraction: Opt<'_, '_>,
        splash_droplet_volume: Opt<'_, '_>,
        splash_max_droplets: Opt<'_, '_>,
        splash_speed_fraction: Opt<'_, '_>,
        splash_cone_slope: Opt<'_, '_>,
        break_up: Opt<'_, '_>,
        break_up_length: Opt<'_, '_>,
    ) -> Result<Self> {
        // Every keyword left out is the core's default: the defaults are written once, there.
        let d = WorldParams::default();
        let (dl, ds, db) = (d.liquid, d.splash, d.break_up);
        let params = WorldParams {
            gravity: match gravity {
                Some(g) => Vec3::from_array(args::vec3(g, "gravity")?),
                None => d.gravity,
            },
            origin: match origin {
                Some(o) => Some(DVec3::from_array(args::point(o, "origin")?)),
                None => d.origin,
            },
            ground_height: args::opt_real32(ground_height, "ground_height")?
                .unwrap_or(d.ground_height),
            model: model.map_or(Ok(d.model), parse_model)?,
            join_distance: args::opt_real32(join_distance, "join_distance")?
                .unwrap_or(d.join_distance),
            delivery: delivery.map_or(Ok(d.delivery), parse_delivery)?,
            particles_per_ml: args::opt_real(particles_per_ml, "particles_per_ml")?
                .unwrap_or(d.particles_per_ml),
            spread: args::opt_real32(spread, "spread")?.unwrap_or(d.spread),
            seed: match seed {
                Some(s) => args::whole(s, "seed", u64::MAX)?,
                None => d.seed,
            },
            liquid: LiquidParams {
                slosh: args::opt_flag(slosh, "slosh")?.unwrap_or(dl.slosh),
                slosh_damping: args::opt_real(slosh_damping, "slosh_damping")?
                    .unwrap_or(dl.slosh_damping),
                swirl: args::opt_flag(swirl, "swirl")?.unwrap_or(dl.swirl),
                spin_up_time: args::opt_real(spin_up_time, "spin_up_time")?
                    .unwrap_or(dl.spin_up_time),
                density: args::opt_real(density, "density")?.unwrap_or(dl.density),
                color_spread: args::opt_flag(color_spread, "color_spread")?
                    .unwrap_or(dl.color_spread),
                mixing_speed: args::opt_real(mixing_speed, "mixing_speed")?
                    .unwrap_or(dl.mixing_speed),
            },
            splash: SplashParams {
                enabled: args::opt_flag(splash, "splash")?.unwrap_or(ds.enabled),
                threshold_speed: args::opt_real32(
                    splash_threshold_speed,
                    "splash_threshold_speed",
                )?
                .unwrap_or(ds.threshold_speed),
                volume_fraction: args::opt_real(splash_volume_fraction, "splash_volume_fraction")?
                    .unwrap_or(ds.volume_fraction),
                droplet_volume: args::opt_real(splash_droplet_volume, "splash_droplet_volume")?
                    .unwrap_or(ds.droplet_volume),
                max_droplets: args::opt_count(splash_max_droplets, "splash_max_droplets")?
                    .unwrap_or(ds.max_droplets),
                speed_fraction: args::opt_real32(splash_speed_fraction, "splash_speed_fraction")?
                    .unwrap_or(ds.speed_fraction),
                cone_slope: args::opt_real32(splash_cone_slope, "splash_cone_slope")?
                    .unwrap_or(ds.cone_slope),
            },
            break_up: BreakUpParams {
                enabled: args::opt_flag(break_up, "break_up")?.unwrap_or(db.enabled),
                length: args::opt_real32(break_up_length, "break_up_length")?.unwrap_or(db.length),
            },
            max_particles: d.max_particles,
        };
        let world = World::new(params)?;
        Ok(Self::of(world, ColorFunction::default()))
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
        out.set_item("origin", d.origin.map(<(f64, f64, f64)>::from))?;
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
    fn color_spread(&self, py: Python<'_>) -> Result<bool> {
        self.read(py, |w| w.params().liquid.color_spread)
    }

    /// Speed of the mixing, m/s.
    #[getter]
    fn mixing_speed(&self, py: Python<'_>) -> Result<f64> {
        self.read(py, |w| w.params().liquid.mixing_speed)
    }

    /// Registers a species; returns its index.
    fn add_species(&self, py: Python<'_>, name: &Bound<'_, PyAny>) -> Result<usize> {
        let name = args::text(name, "name")?;
        Ok(self.write(py, |w| w.add_species(&name))??)
    }

    /// Adds a reaction among registered species, run from the next step on in every container's
    /// held liquid by mass-action kinetics; returns its index (at most 8).
    ///
    /// ``reactants`` and ``products`` map species names to stoichiometric coefficients
    /// ([0, 100]); the rate is ``rate_constant * prod(c[s] ** orders[s])`` over the reactants,
    /// amount per m³ per s, with ``orders`` (each [0, 4], at most 4 in all) by default the
    /// reactants' coefficients. ``rate_constant`` is in (m³/amount)^(order - 1)/s, [0, 1e12]:
    /// for concentrations in mol/m³, 1 L/(mol·s) is 1e-3. Example: ``world.add_reaction(
    /// {"acid": 1, "base": 1}, {"salt": 1}, rate_constant=1e-3)``. Raises ``KeyError`` for a
    /// species not registered, ``ValueError`` for a value outside its range or a reaction
    /// with no reactant or an order for a species that is not one; the world is unchanged.
    #[pyo3(signature = (reactants, products, rate_constant, orders = None))]
    fn add_reaction(
        &self,
        py: Python<'_>,
        reactants: &Bound<'_, PyAny>,
        products: &Bound<'_, PyAny>,
        rate_constant: &Bound<'_, PyAny>,
        orders: Opt<'_, '_>,
    ) -> Result<usize> {
        let reactants = args::species(Some(reactants), "reactants")?;
        let products = args::species(Some(products), "products")?;
        let orders = orders
            .map(|o| args::species(Some(o), "orders"))
            .transpose()?;
        let rate_constant = args::real(rate_constant, "rate_constant")?;
        Ok(self.write(py, |w| {
            let indexed = |by_name: HashMap<String, f64>| {
                by_name
                    .into_iter()
                    .map(|(name, value)| Ok((w.species_index(&name)?, value)))
                    .collect::<std::result::Result<Vec<_>, PourError>>()
            };
            let reaction = Reaction {
                reactants: indexed(reactants)?,
                products: indexed(products)?,
                rate_constant,
                orders: orders.map(indexed).transpose()?,
            };
            w.add_reaction(reaction)
        })??)
    }

    /// The registered species, in index order.
    #[getter]
    fn species(&self, py: Python<'_>) -> Result<Vec<String>> {
        self.read(py, |w| w.species_names().to_vec())
    }

    /// Concentration of each species held, amount per m³.
    fn species_concentrations(
        &self,
        py: Python<'_>,
        container: &Bound<'_, PyAny>,
    ) -> Result<HashMap<String, f64>> {
        let id = self.container_id(container)?;
        let state = self.lock(py)?;
        let c = state.world.container(id)?;
        Ok(by_name(&state.world, c.composition().species))
    }

    /// Amount of each species held (concentration × volume).
    fn species_amounts(
        &self,
        py: Python<'_>,
        container: &Bound<'_, PyAny>,
    ) -> Result<HashMap<String, f64>> {
        let id = self.container_id(container)?;
        let state = self.lock(py)?;
        let c = state.world.container(id)?;
        Ok(by_name(&state.world, c.species_amounts()))
    }

    /// Where the world's amount of species ``name`` is (a Ledger of amounts).
    fn species_ledger(&self, py: Python<'_>, name: &Bound<'_, PyAny>) -> Result<PyLedger> {
        let name = args::text(name, "name")?;
        let state = self.lock(py)?;
        let index = state.world.species_index(&name)?;
        let totals = state.world.species_ledger(index)?;
        let held_by = state
            .world
            .containers()
            .map(|(id, c)| (self.handle(id), c.species_amounts()[index]))
            .collect();
        Ok(PyLedger { totals, held_by })
    }

    /// Puts ``volume`` m³ of liquid straight into ``container`` at its surface's middle (counted as
    /// the ledgers' ``initial``).
    #[pyo3(
        signature = (container, volume, color = None, species = None),
        text_signature = "($self, container, volume, color=(0.55, 0.75, 0.95, 0.5), species=None)"
    )]
    fn add_liquid(
        &self,
        py: Python<'_>,
        container: &Bound<'_, PyAny>,
        volume: &Bound<'_, PyAny>,
        color: Opt<'_, '_>,
        species: Opt<'_, '_>,
    ) -> Result<()> {
        let id = self.container_id(container)?;
        let volume = args::real(volume, "volume")?;
        let color = match color {
            Some(c) => Vec4::from_array(args::rgba(c, "color")?),
            None => TapParams::default().color,
        };
        let species = args::species(species, "species")?;
        let liquid = Composition {
            color,
            species: self.concentrations(py, &species)?,
        };
        Ok(self.write(py, |w| w.add_liquid(id, volume, &liquid))??)
    }

    /// Volume of recently arrived liquid not yet mixed in, m³ (display only).
    fn fresh_volume(&self, py: Python<'_>, container: &Bound<'_, PyAny>) -> Result<f64> {
        let id = self.container_id(container)?;
        Ok(self.read(py, |w| w.container(id).map(|c| c.plume().volume))??)
    }

    /// (4,) the colour the mixed body shows: the colour function's, else the mix less the fresh
    /// part.
    fn shown_color<'py>(
        &self,
        py: Python<'py>,
        container: &Bound<'py, PyAny>,
    ) -> Result<Bound<'py, PyArray1<f32>>> {
        let id = self.container_id(container)?;
        let rgba = self.read(py, |w| w.container(id).map(|c| c.body_color()))??;
        Ok(convert::vector(py, rgba.to_array().to_vec()))
    }

    /// Shows each container's liquid in ``function(concentrations)`` (r, g, b, a in [0, 1]) instead
    /// of its RGB mix; called now and after each step for each container holding liquid whose
    /// concentrations changed, with the world free to read (``world.volume(c)`` inside works).
    /// Display only. ``function`` must be callable, or ``None`` to show the RGB mix again; else
    /// ``TypeError`` and the old function stays. If it raises (or returns a bad colour),
    /// ``step`` raises that after the physics step completed, with no shown colour changed; the
    /// next step asks again.
    #[pyo3(signature = (function))]
    fn set_color_function(&self, py: Python<'_>, function: &Bound<'_, PyAny>) -> Result<()> {
        let function = color::checked(function)?;
        let set = function.is_set();
        {
            let mut state = self.lock(py)?;
            state.color = function;
            if !set {
                let ids: Vec<ContainerId> = state.world.containers().map(|(id, _)| id).collect();
                for id in ids {
                    state.world.set_shown_color(id, None)?;
                }
                return Ok(());
            }
        }
        color::apply(self, py)
    }

    /// Whether held liquid sloshes.
    #[getter]
    fn slosh(&self, py: Python<'_>) -> Result<bool> {
        self.read(py, |w| w.params().liquid.slosh)
    }

    /// Damping ratio of the first sloshing mode.
    #[getter]
    fn slosh_damping(&self, py: Python<'_>) -> Result<f64> {
        self.read(py, |w| w.params().liquid.slosh_damping)
    }

    /// Whether spun liquid swirls.
    #[getter]
    fn swirl(&self, py: Python<'_>) -> Result<bool> {
        self.read(py, |w| w.params().liquid.swirl)
    }

    /// Time constant of the liquid's spin-up, s.
    #[getter]
    fn spin_up_time(&self, py: Python<'_>) -> Result<f64> {
        self.read(py, |w| w.params().liquid.spin_up_time)
    }

    /// Density of held liquid, kg/m³.
    #[getter]
    fn density(&self, py: Python<'_>) -> Result<f64> {
        self.read(py, |w| w.params().liquid.density)
    }

    /// "key_particles" or "dense_particles".
    #[getter]
    fn model(&self, py: Python<'_>) -> Result<&'static str> {
        self.read(py, |w| model_name(w.params().model))
    }

    /// Simulated time, s.
    #[getter]
    fn time(&self, py: Python<'_>) -> Result<f64> {
        self.read(py, World::time)
    }

    /// (x, y, z), m: what the float32 positions (particles, meshes) are relative to. Fixed by
    /// ``World(origin=...)`` or the first tap or container placed (its position rounded to whole
    /// metres; zero within 16 m of zero); (0, 0, 0) until then.
    #[getter]
    fn origin(&self, py: Python<'_>) -> Result<(f64, f64, f64)> {
        self.read(py, |w| w.origin().into())
    }

    /// Distance D of the generation rule, m.
    #[getter]
    fn join_distance(&self, py: Python<'_>) -> Result<f64> {
        self.read(py, |w| widen(w.params().join_distance))
    }

    /// How a landing stream of key particles hands its volume over: ``'continuous'`` (what
    /// crosses a surface in a step is the part of the stream that crossed it) or ``'lumped'``
    /// (the seed paper's: a key particle's whole volume when it lands).
    #[getter]
    fn delivery(&self, py: Python<'_>) -> Result<&'static str> {
        self.read(py, |w| delivery_name(w.params().delivery))
    }

    /// Volume of one dense particle, m³.
    #[getter]
    fn dense_particle_volume(&self, py: Python<'_>) -> Result<f64> {
        self.read(py, |w| w.params().dense_particle_volume())
    }

    /// Whether landing liquid splashes.
    #[getter]
    fn splash(&self, py: Python<'_>) -> Result<bool> {
        self.read(py, |w| w.params().splash.enabled)
    }

    /// Whether unfed segments break into drops.
    #[getter]
    fn break_up(&self, py: Python<'_>) -> Result<bool> {
        self.read(py, |w| w.params().break_up.enabled)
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
            direction = None,
            speed = None,
            flow_rate = None,
            color = None,
            open = None,
            species = None,
        ),
        text_signature = "($self, position, direction=(0.0, -1.0, 0.0), speed=0.5, flow_rate=3e-05, \
            color=(0.55, 0.75, 0.95, 0.5), open=True, species=None)"
    )]
    #[allow(clippy::too_many_arguments)]
    fn add_tap(
        &self,
        py: Python<'_>,
        position: &Bound<'_, PyAny>,
        direction: Opt<'_, '_>,
        speed: Opt<'_, '_>,
        flow_rate: Opt<'_, '_>,
        color: Opt<'_, '_>,
        open: Opt<'_, '_>,
        species: Opt<'_, '_>,
    ) -> Result<PyTapId> {
        let d = TapParams::default();
        let species = args::species(species, "species")?;
        let position = DVec3::from_array(args::point(position, "position")?);
        let params = TapParams {
            position: Vec3::ZERO,
            direction: match direction {
                Some(v) => Vec3::from_array(args::vec3(v, "direction")?),
                None => d.direction,
            },
            speed: args::opt_real32(speed, "speed")?.unwrap_or(d.speed),
            flow_rate: args::opt_real(flow_rate, "flow_rate")?.unwrap_or(d.flow_rate),
            color: match color {
                Some(c) => Vec4::from_array(args::rgba(c, "color")?),
                None => d.color,
            },
            species: self.concentrations(py, &species)?,
            open: args::opt_flag(open, "open")?.unwrap_or(d.open),
        };
        warn_if_unusual(py, "flow_rate", params.flow_rate)?;
        warn_if_unusual(py, "speed", f64::from(params.speed))?;
        let id = self.write(py, |w| w.add_tap_at(position, params))??;
        Ok(self.tap_handle(id))
    }

    /// Removes a tap; its falling liquid falls on, dense volume still in its outlet is released. An
    /// unknown tap raises KeyError.
    fn remove_tap(&self, py: Python<'_>, tap: &Bound<'_, PyAny>) -> Result<()> {
        let id = self.tap(tap)?;
        Ok(self.write(py, |w| w.remove_tap(id).map(drop))??)
    }

    /// The taps of the world, in the order they were added.
    fn taps(&self, py: Python<'_>) -> Result<Vec<PyTapId>> {
        let ids: Vec<TapId> = self.read(py, |w| w.taps().map(|(id, _)| id).collect())?;
        Ok(ids.into_iter().map(|id| self.tap_handle(id)).collect())
    }

    /// Opens (``open=True``) or closes ``tap``: open, it emits ``flow_rate`` m³/s from the next
    /// step, starting a new segment; closed, what it emitted falls on.
    fn set_tap_open(
        &self,
        py: Python<'_>,
        tap: &Bound<'_, PyAny>,
        open: &Bound<'_, PyAny>,
    ) -> Result<()> {
        let id = self.tap(tap)?;
        let open = args::flag(open, "open")?;
        Ok(self.write(py, |w| w.set_tap_open(id, open))??)
    }

    /// Where ``tap``'s mouth is: (3,) float64, m, absolute (where its stream starts).
    fn tap_position<'py>(
        &self,
        py: Python<'py>,
        tap: &Bound<'py, PyAny>,
    ) -> Result<Bound<'py, PyArray1<f64>>> {
        let id = self.tap(tap)?;
        let at = self.read(py, |w| {
            w.tap(id).map(|t| w.to_absolute(t.params().position))
        })??;
        Ok(convert::vector(py, at.to_array().to_vec()))
    }

    /// Which way ``tap`` points: (3,) float32, unit length, world frame (Y up).
    fn tap_direction<'py>(
        &self,
        py: Python<'py>,
        tap: &Bound<'py, PyAny>,
    ) -> Result<Bound<'py, PyArray1<f32>>> {
        let id = self.tap(tap)?;
        let direction = self.read(py, |w| w.tap(id).map(|t| t.params().direction))??;
        Ok(convert::vector(py, direction.to_array().to_vec()))
    }

    /// Radius of ``tap``'s stream at its mouth, m, from continuity (pi r² speed = flow_rate,
    /// the speed taken at least 0.1 m/s).
    fn tap_mouth_radius(&self, py: Python<'_>, tap: &Bound<'_, PyAny>) -> Result<f32> {
        let id = self.tap(tap)?;
        Ok(self.read(py, |w| w.tap(id).map(|t| t.mouth_radius()))??)
    }

    /// ``tap`` as it is drawn, local m (relative to ``origin``): a nozzle whose mouth is a short
    /// bore of the stream's radius around the outlet, an arm back towards -z and a post down to
    /// the ground, one ``color`` (linear RGBA in [0, 1]). The renderer's tap and the glTF
    /// export's are this mesh.
    #[pyo3(signature = (tap, color = None), text_signature = "($self, tap, color=(0.62, 0.64, 0.68, 1.0))")]
    fn tap_mesh(
        &self,
        py: Python<'_>,
        tap: &Bound<'_, PyAny>,
        color: Opt<'_, '_>,
    ) -> Result<PyMesh> {
        let id = self.tap(tap)?;
        let color = match color {
            Some(c) => Vec4::from_array(args::rgba(c, "color")?),
            None => pourkit_render::TAP_COLOR,
        };
        Ok(self.read(py, |w| {
            w.tap(id)
                .map(|t| PyMesh(pourkit::meshing::tap_nozzle(t, w.ground_height(), color)))
        })??)
    }

    /// The volume a careful reader reads off ``container``'s graduations at eye level, m³: at
    /// the flat middle of the surface, below a wetting liquid's meniscus at the wall, above a
    /// non-wetting one's. It is the held volume less ``P * capillary_length**2 *
    /// cos(contact_angle)``, P the surface's perimeter (exact for a flat wall; within 1.6 % of
    /// the exact meniscus in a 20 mm cylinder, 0.01 % in a 40 mm one). ``capillary_length`` m in
    /// [0, 0.01] (water 2.73e-3, mercury 1.9e-3); ``contact_angle`` degrees in [0, 180] (water
    /// on clean glass 0, mercury about 140).
    #[pyo3(
        signature = (container, capillary_length = None, contact_angle = None),
        text_signature = "($self, container, capillary_length=0.00273, contact_angle=0.0)"
    )]
    fn reading(
        &self,
        py: Python<'_>,
        container: &Bound<'_, PyAny>,
        capillary_length: Opt<'_, '_>,
        contact_angle: Opt<'_, '_>,
    ) -> Result<f64> {
        let id = self.container_id(container)?;
        let l = args::opt_real(capillary_length, "capillary_length")?
            .unwrap_or(pourkit::container::WATER_CAPILLARY_LENGTH);
        let theta = args::opt_real(contact_angle, "contact_angle")?.unwrap_or(0.0);
        Ok(self.read(py, |w| w.container(id).and_then(|c| c.reading(l, theta)))??)
    }

    /// Whether ``tap`` is open.
    fn is_open(&self, py: Python<'_>, tap: &Bound<'_, PyAny>) -> Result<bool> {
        let id = self.tap(tap)?;
        Ok(self.read(py, |w| w.tap(id).map(|t| t.params().open))??)
    }

    /// Sets what ``tap`` emits, m³/s, in [0, 0.01] (0 emits nothing).
    fn set_tap_flow_rate(
        &self,
        py: Python<'_>,
        tap: &Bound<'_, PyAny>,
        flow_rate: &Bound<'_, PyAny>,
    ) -> Result<()> {
        let id = self.tap(tap)?;
        let flow_rate = args::real(flow_rate, "flow_rate")?;
        warn_if_unusual(py, "flow_rate", flow_rate)?;
        Ok(self.write(py, |w| w.set_tap_flow_rate(id, flow_rate))??)
    }

    /// Deprecated: ``set_tap_open(tap, True)``.
    fn open(&self, py: Python<'_>, tap: &Bound<'_, PyAny>) -> Result<()> {
        deprecated(
            py,
            c"World.open(tap) is deprecated: use World.set_tap_open(tap, True)",
        )?;
        let id = self.tap(tap)?;
        Ok(self.write(py, |w| w.set_tap_open(id, true))??)
    }

    /// Deprecated: ``set_tap_open(tap, False)``.
    fn close(&self, py: Python<'_>, tap: &Bound<'_, PyAny>) -> Result<()> {
        deprecated(
            py,
            c"World.close(tap) is deprecated: use World.set_tap_open(tap, False)",
        )?;
        let id = self.tap(tap)?;
        Ok(self.write(py, |w| w.set_tap_open(id, false))??)
    }

    /// Deprecated: ``set_tap_flow_rate(tap, flow_rate)``.
    fn set_flow_rate(
        &self,
        py: Python<'_>,
        tap: &Bound<'_, PyAny>,
        flow_rate: &Bound<'_, PyAny>,
    ) -> Result<()> {
        deprecated(
            py,
            c"World.set_flow_rate(tap, q) is deprecated: use World.set_tap_flow_rate(tap, q)",
        )?;
        self.set_tap_flow_rate(py, tap, flow_rate)
    }

    /// Advances by ``dt`` seconds, in [1e-6, 1] (``ValueError`` naming ``dt`` outside; take a
    /// longer gap as several steps), ``steps`` times (default 1, at most 1e6): ``step(dt,
    /// steps=n)`` ends bit for bit where n calls of ``step(dt)`` do, with no Python between
    /// them. Returns what the steps did (volumes added up, counts after the last). Runs with the
    /// GIL released, so other Python threads (and other worlds) run meanwhile; the colour
    /// function, if set, is called after the last step, with the GIL.
    #[pyo3(signature = (dt, steps = None), text_signature = "($self, dt, steps=1)")]
    fn step(
        &self,
        py: Python<'_>,
        dt: &Bound<'_, PyAny>,
        steps: Opt<'_, '_>,
    ) -> Result<PyStepStats> {
        let dt = args::real(dt, "dt")?;
        let steps = args::opt_count(steps, "steps")?.unwrap_or(1);
        let (stats, events, colored) = py.detach(|| -> Result<_> {
            let mut state = self.state.lock().map_err(|_| Error::Poisoned)?;
            let seen = state.world.event_count();
            let stats = state.world.step_many(dt, steps)?;
            let events = state.world.events_since(seen).copied().collect();
            Ok((stats, events, state.color.is_set()))
        })?;
        // Without a colour function the GIL is taken back once a step, not twice.
        if colored {
            color::apply(self, py)?;
        }
        Ok(PyStepStats {
            stats,
            events,
            handles: Handles(self.tag),
        })
    }

    /// Every event the log keeps (the newest ``MAX_EVENTS``, 1,000,000), oldest first: dicts
    /// with ``kind`` (``"tap_opened"``, ``"tap_closed"``, ``"first_liquid"``, ``"poured"``,
    /// ``"spilled"``, ``"overflowed"``, ``"mark_crossed"``, ``"emptied"``), ``time`` (s) and the
    /// kind's fields (``tap``, ``container``, ``from``, ``into``, ``volume`` m³, ``mark``,
    /// ``rising``). ``from`` is a ``TapId``, a ``ContainerId`` or ``"initial"``.
    #[getter]
    fn events<'py>(&self, py: Python<'py>) -> Result<Vec<Bound<'py, PyDict>>> {
        let state = self.lock(py)?;
        Handles(self.tag).events(py, state.world.events_since(0))
    }

    /// The events numbered ``index`` on (events are numbered from 0 in the order they
    /// happened, dropped ones included): ``events_since(n)`` after reading ``event_count`` n
    /// gives what happened since.
    fn events_since<'py>(
        &self,
        py: Python<'py>,
        index: &Bound<'py, PyAny>,
    ) -> Result<Vec<Bound<'py, PyDict>>> {
        let index = args::whole(index, "index", u64::MAX)?;
        let state = self.lock(py)?;
        Handles(self.tag).events(py, state.world.events_since(index))
    }

    /// Events recorded since the world was made, dropped ones included.
    #[getter]
    fn event_count(&self, py: Python<'_>) -> Result<u64> {
        self.read(py, World::event_count)
    }

    /// Events dropped from the front of the log to keep it within its limit.
    #[getter]
    fn events_dropped(&self, py: Python<'_>) -> Result<u64> {
        self.read(py, World::events_dropped)
    }

    /// Volume moved from each source to each destination since the world was made, m³:
    /// ``{(from, to): volume}`` with ``from`` a ``TapId``, a ``ContainerId`` or ``"initial"``
    /// and ``to`` a ``ContainerId`` or ``"spilled"``. It balances with the ledger: the values
    /// into ``"spilled"`` add up to its ``spilled``, those from ``"initial"`` to its
    /// ``initial``; what each source let go (``released()``) is what it delivered here plus
    /// what of it is still falling (``falling_by_source()``).
    fn transfers<'py>(&self, py: Python<'py>) -> Result<Bound<'py, PyDict>> {
        let state = self.lock(py)?;
        let handles = Handles(self.tag);
        let d = PyDict::new(py);
        for (from, to, volume) in state.world.transfers() {
            let key = (handles.source(py, from)?, handles.sink(py, to)?);
            d.set_item(key, volume)?;
        }
        Ok(d)
    }

    /// Volume each source let go since the world was made, m³: ``{from: volume}`` (what a tap
    /// emitted, what a container poured, what was put in at set-up as ``"initial"``).
    fn released<'py>(&self, py: Python<'py>) -> Result<Bound<'py, PyDict>> {
        let state = self.lock(py)?;
        sources(py, Handles(self.tag), state.world.released())
    }

    /// Volume falling now by the source it left, m³: ``{from: volume}``, the ledger's
    /// ``falling`` split.
    fn falling_by_source<'py>(&self, py: Python<'py>) -> Result<Bound<'py, PyDict>> {
        let state = self.lock(py)?;
        sources(py, Handles(self.tag), state.world.falling_by_source())
    }

    /// Sets a mark at ``volume`` m³ on ``container`` (in [0, what its cavity holds]): each time
    /// its held volume rises to the mark or falls below it during a step, a
    /// ``"mark_crossed"`` event is recorded. Returns the mark's index among the container's
    /// marks (at most 256).
    fn add_mark(
        &self,
        py: Python<'_>,
        container: &Bound<'_, PyAny>,
        volume: &Bound<'_, PyAny>,
    ) -> Result<usize> {
        let id = self.container_id(container)?;
        let volume = args::real(volume, "volume")?;
        Ok(self.write(py, |w| w.add_mark(id, volume))??)
    }

    /// The volumes of ``container``'s marks, m³, in the order they were added.
    fn marks(&self, py: Python<'_>, container: &Bound<'_, PyAny>) -> Result<Vec<f64>> {
        let id = self.container_id(container)?;
        Ok(self.read(py, |w| w.marks(id))??)
    }

    /// Key particles in flight in segments (splash droplets not counted).
    #[getter]
    fn key_particle_count(&self, py: Python<'_>) -> Result<usize> {
        self.read(py, World::key_particle_count)
    }

    /// Segments of falling liquid (unbroken pieces of stream).
    #[getter]
    fn segment_count(&self, py: Python<'_>) -> Result<usize> {
        self.read(py, |w| w.segments().len())
    }

    /// Dense particles in flight (the dense-particle model; 0 in the key-particle one).
    #[getter]
    fn dense_particle_count(&self, py: Python<'_>) -> Result<usize> {
        self.read(py, World::dense_particle_count)
    }

    /// Splash droplets in flight (not counted in ``key_particle_count``).
    #[getter]
    fn droplet_count(&self, py: Python<'_>) -> Result<usize> {
        self.read(py, |w| w.droplets().len())
    }

    /// (K, 3) positions, m, segment by segment, head first (relative to ``origin``).
    fn key_particle_positions<'py>(&self, py: Python<'py>) -> Result<Bound<'py, PyArray2<f32>>> {
        let state = self.lock(py)?;
        Ok(convert::vec3_array(
            py,
            key_particles(&state.world).map(|p| p.position()),
        ))
    }

    /// (K, 3) velocities, m/s.
    fn key_particle_velocities<'py>(&self, py: Python<'py>) -> Result<Bound<'py, PyArray2<f32>>> {
        let state = self.lock(py)?;
        let w = &state.world;
        Ok(convert::vec3_array(
            py,
            key_particles(w).map(|p| w.key_particle_velocity(p)),
        ))
    }

    /// (K,) volumes, m³.
    fn key_particle_volumes<'py>(&self, py: Python<'py>) -> Result<Bound<'py, PyArray1<f64>>> {
        let state = self.lock(py)?;
        let volumes = key_particles(&state.world).map(|p| p.volume()).collect();
        Ok(convert::vector(py, volumes))
    }

    /// (K, 4) linear RGBA.
    fn key_particle_colors<'py>(&self, py: Python<'py>) -> Result<Bound<'py, PyArray2<f32>>> {
        let state = self.lock(py)?;
        Ok(convert::vec4_array(
            py,
            key_particles(&state.world).map(|p| p.color()),
        ))
    }

    /// (K,) id of the segment of each key particle.
    fn key_particle_segments<'py>(&self, py: Python<'py>) -> Result<Bound<'py, PyArray1<u64>>> {
        let ids = self.read(py, |w| {
            w.segments()
                .iter()
                .flat_map(|s| s.particles().iter().map(|_| s.id().0))
                .collect()
        })?;
        Ok(convert::vector(py, ids))
    }

    /// (S,) ids of the segments, in the order their key particles are listed.
    fn segment_ids<'py>(&self, py: Python<'py>) -> Result<Bound<'py, PyArray1<u64>>> {
        let ids = self.read(py, |w| w.segments().iter().map(|s| s.id().0).collect())?;
        Ok(convert::vector(py, ids))
    }

    /// (M, 3) positions of the splash droplets, m, oldest first (relative to ``origin``).
    fn droplet_positions<'py>(&self, py: Python<'py>) -> Result<Bound<'py, PyArray2<f32>>> {
        let state = self.lock(py)?;
        Ok(convert::vec3_array(
            py,
            state.world.droplets().iter().map(|p| p.position()),
        ))
    }

    /// (M, 3) velocities, m/s.
    fn droplet_velocities<'py>(&self, py: Python<'py>) -> Result<Bound<'py, PyArray2<f32>>> {
        let state = self.lock(py)?;
        let w = &state.world;
        Ok(convert::vec3_array(
            py,
            w.droplets().iter().map(|p| w.key_particle_velocity(p)),
        ))
    }

    /// (M,) volumes, m³ (counted as falling on the ledger).
    fn droplet_volumes<'py>(&self, py: Python<'py>) -> Result<Bound<'py, PyArray1<f64>>> {
        let volumes = self.read(py, |w| w.droplets().iter().map(|p| p.volume()).collect())?;
        Ok(convert::vector(py, volumes))
    }

    /// (M, 4) linear RGBA.
    fn droplet_colors<'py>(&self, py: Python<'py>) -> Result<Bound<'py, PyArray2<f32>>> {
        let state = self.lock(py)?;
        Ok(convert::vec4_array(
            py,
            state.world.droplets().iter().map(|p| p.color()),
        ))
    }

    /// (N, 3) positions, m (relative to ``origin``).
    fn dense_particle_positions<'py>(&self, py: Python<'py>) -> Result<Bound<'py, PyArray2<f32>>> {
        let state = self.lock(py)?;
        Ok(convert::vec3_array(
            py,
            state.world.dense_particle_positions(),
        ))
    }

    /// (N,) volumes, m³.
    fn dense_particle_volumes<'py>(&self, py: Python<'py>) -> Result<Bound<'py, PyArray1<f64>>> {
        let volumes = self.read(py, |w| w.dense_particle_volumes().collect())?;
        Ok(convert::vector(py, volumes))
    }

    /// (N, 4) linear RGBA.
    fn dense_particle_colors<'py>(&self, py: Python<'py>) -> Result<Bound<'py, PyArray2<f32>>> {
        let state = self.lock(py)?;
        Ok(convert::vec4_array(py, state.world.dense_particle_colors()))
    }

    /// The envelope mesh of every segment of falling liquid: (segment id, mesh) pairs. ``sides``
    /// in [3, 256], ``rings_between`` and ``cap_rings`` in [0, 64]; more than 2**23 vertices
    /// raises ``MemoryError``.
    #[pyo3(
        signature = (sides = None, rings_between = None, cap_rings = None),
        text_signature = "($self, sides=12, rings_between=4, cap_rings=3)"
    )]
    fn stream_meshes(
        &self,
        py: Python<'_>,
        sides: Opt<'_, '_>,
        rings_between: Opt<'_, '_>,
        cap_rings: Opt<'_, '_>,
    ) -> Result<Vec<(u64, PyMesh)>> {
        let params = envelope_params(sides, rings_between, cap_rings)?;
        let meshes = self.read(py, |w| {
            pourkit::scene::check_envelopes(w, &params)
                .map(|()| pourkit::scene::world_envelopes(w, &params))
        })??;
        Ok(meshes
            .into_iter()
            .map(|(id, m)| (id.0, PyMesh(m)))
            .collect())
    }

    /// Every splash droplet as one mesh: each a closed round drop of its volume.
    #[pyo3(
        signature = (sides = None, cap_rings = None),
        text_signature = "($self, sides=12, cap_rings=3)"
    )]
    fn droplet_mesh(
        &self,
        py: Python<'_>,
        sides: Opt<'_, '_>,
        cap_rings: Opt<'_, '_>,
    ) -> Result<PyMesh> {
        let params = envelope_params(sides, None, cap_rings)?;
        self.read(py, |w| pourkit::scene::check_envelopes(w, &params))??;
        Ok(PyMesh(self.read(py, |w| {
            pourkit::scene::world_droplets(w, &params)
        })?))
    }

    /// The liquid held by `container` as a closed mesh in world coordinates (empty when it is
    /// empty); its free surface is triangulated with edges about `surface_spacing` m, in
    /// [1e-4, 10]. With ``meniscus=True`` the surface curves at the wall as a liquid of
    /// ``capillary_length`` m (in [0, 0.01], water 2.73e-3) meeting it at ``contact_angle``
    /// degrees (in [0, 180]; water 0, concave; mercury about 140, convex) does, by the
    /// closed-form profile against a flat wall, its edges then no longer than half the capillary
    /// length, and the mesh still holds the volume (the mean level moves to make room).
    #[pyo3(
        signature = (container, surface_spacing = None, meniscus = None, capillary_length = None, contact_angle = None),
        text_signature = "($self, container, surface_spacing=0.005, meniscus=False, capillary_length=0.00273, contact_angle=0.0)"
    )]
    fn liquid_mesh(
        &self,
        py: Python<'_>,
        container: &Bound<'_, PyAny>,
        surface_spacing: Opt<'_, '_>,
        meniscus: Opt<'_, '_>,
        capillary_length: Opt<'_, '_>,
        contact_angle: Opt<'_, '_>,
    ) -> Result<PyMesh> {
        let id = self.container_id(container)?;
        let spacing = args::opt_real32(surface_spacing, "surface_spacing")?
            .unwrap_or(SceneParams::default().surface_spacing);
        pourkit::limits::SURFACE_SPACING.check32(spacing)?;
        let meniscus = meniscus_params(meniscus, capillary_length, contact_angle)?;
        let state = self.lock(py)?;
        let c = state.world.container(id)?;
        Ok(PyMesh(pourkit::meshing::container_liquid_with(
            c, spacing, meniscus,
        )))
    }

    /// The graduation marks of `container` every ``every`` m³ (in [1e-9, 10]; at most 100,000
    /// marks, else ``MemoryError``) as one closed mesh: a dark band ``width`` m tall on the
    /// outer surface of a glass ``thickness`` m thick (as ``glass_mesh``'s) at each mark's
    /// height, the heights of ``Cavity.graduations`` (exact for the shape); minor marks
    /// ``length`` m long along the wall (every 5th 1.5 times, every 10th twice), centred where
    /// the wall faces +z in the container's frame. World coordinates, or the container's own
    /// frame with ``local=True``; ``color`` linear RGBA in [0, 1].
    #[pyo3(
        signature = (container, every, thickness = None, length = None, width = None, color = None, local = None),
        text_signature = "($self, container, every, thickness=0.002, length=0.006, width=0.0004, color=(0.04, 0.04, 0.05, 1.0), local=False)"
    )]
    #[allow(clippy::too_many_arguments)]
    fn graduation_mesh(
        &self,
        py: Python<'_>,
        container: &Bound<'_, PyAny>,
        every: &Bound<'_, PyAny>,
        thickness: Opt<'_, '_>,
        length: Opt<'_, '_>,
        width: Opt<'_, '_>,
        color: Opt<'_, '_>,
        local: Opt<'_, '_>,
    ) -> Result<PyMesh> {
        let id = self.container_id(container)?;
        let d = pourkit::meshing::MarkParams::default();
        let params = pourkit::meshing::MarkParams {
            every: args::real(every, "every")?,
            glass_thickness: args::opt_real32(thickness, "thickness")?.unwrap_or(d.glass_thickness),
            length: args::opt_real32(length, "length")?.unwrap_or(d.length),
            width: args::opt_real32(width, "width")?.unwrap_or(d.width),
            color: match color {
                Some(c) => Vec4::from_array(args::rgba(c, "color")?),
                None => d.color,
            },
        };
        let local = args::opt_flag(local, "local")?.unwrap_or(false);
        let state = self.lock(py)?;
        let c = state.world.container(id)?;
        let marks = pourkit::meshing::graduation_marks(c.cavity(), &params)?;
        Ok(PyMesh(if local {
            marks
        } else {
            marks.transformed(&c.pose())
        }))
    }

    /// The glass of `container`: a closed wall `thickness` m (in [1e-5, 1]) thick around its cavity, in world
    /// coordinates (or the container's own frame with `local=True`); `color` is linear RGBA in
    /// [0, 1].
    #[pyo3(
        signature = (container, thickness = None, color = None, local = None),
        text_signature = "($self, container, thickness=0.002, color=(0.85, 0.92, 1.0, 0.18), local=False)"
    )]
    fn glass_mesh(
        &self,
        py: Python<'_>,
        container: &Bound<'_, PyAny>,
        thickness: Opt<'_, '_>,
        color: Opt<'_, '_>,
        local: Opt<'_, '_>,
    ) -> Result<PyMesh> {
        let id = self.container_id(container)?;
        let d = SceneParams::default();
        let thickness = args::opt_real32(thickness, "thickness")?.unwrap_or(d.glass_thickness);
        pourkit::limits::GLASS_THICKNESS.check32(thickness)?;
        let color = match color {
            Some(c) => args::rgba(c, "color")?,
            None => d.glass_color.to_array(),
        };
        pourkit::unit_interval("color", &color)?;
        let local = args::opt_flag(local, "local")?.unwrap_or(false);
        let state = self.lock(py)?;
        let c = state.world.container(id)?;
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
    /// ``dense_particles`` and ``marks``. ``ground``, ``glass`` and ``liquid`` say what to
    /// draw; ``graduations`` (m³) adds each container's marks (``<name> marks``, as
    /// ``graduation_mesh``), ``meniscus`` the meniscus on the held liquid (as ``liquid_mesh``).
    /// World coordinates; empty meshes are left out.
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
            graduations = None,
            meniscus = None,
            capillary_length = None,
            contact_angle = None,
        ),
        text_signature = "($self, *, ground=True, glass=True, liquid=True, ground_centre=(0.0, 0.0), \
            ground_size=4.0, glass_thickness=0.002, glass_color=(0.85, 0.92, 1.0, 0.18), \
            surface_spacing=0.005, sides=12, rings_between=4, cap_rings=3, particle_radius=0.00125, \
            graduations=None, meniscus=False, capillary_length=0.00273, contact_angle=0.0)"
    )]
    #[allow(clippy::too_many_arguments)]
    fn scene_meshes(
        &self,
        py: Python<'_>,
        ground: Opt<'_, '_>,
        glass: Opt<'_, '_>,
        liquid: Opt<'_, '_>,
        ground_centre: Opt<'_, '_>,
        ground_size: Opt<'_, '_>,
        glass_thickness: Opt<'_, '_>,
        glass_color: Opt<'_, '_>,
        surface_spacing: Opt<'_, '_>,
        sides: Opt<'_, '_>,
        rings_between: Opt<'_, '_>,
        cap_rings: Opt<'_, '_>,
        particle_radius: Opt<'_, '_>,
        graduations: Opt<'_, '_>,
        meniscus: Opt<'_, '_>,
        capillary_length: Opt<'_, '_>,
        contact_angle: Opt<'_, '_>,
    ) -> Result<Vec<(String, &'static str, PyMesh)>> {
        let d = SceneParams::default();
        let ground_centre = match ground_centre {
            Some(c) => {
                let [x, z] = args::reals::<2>(c, "ground_centre", "x, z")?;
                let local = self.read(py, |w| {
                    w.checked_local("ground_centre", DVec3::new(x, 0.0, z))
                })??;
                Vec2::new(local.x, local.z)
            }
            None => d.ground_centre,
        };
        let params = SceneParams {
            ground: args::opt_flag(ground, "ground")?.unwrap_or(d.ground),
            ground_centre,
            ground_size: args::opt_real32(ground_size, "ground_size")?.unwrap_or(d.ground_size),
            ground_color: d.ground_color,
            glass: args::opt_flag(glass, "glass")?.unwrap_or(d.glass),
            glass_thickness: args::opt_real32(glass_thickness, "glass_thickness")?
                .unwrap_or(d.glass_thickness),
            glass_color: match glass_color {
                Some(c) => Vec4::from_array(args::rgba(c, "glass_color")?),
                None => d.glass_color,
            },
            liquid: args::opt_flag(liquid, "liquid")?.unwrap_or(d.liquid),
            surface_spacing: args::opt_real32(surface_spacing, "surface_spacing")?
                .unwrap_or(d.surface_spacing),
            envelope: envelope_params(sides, rings_between, cap_rings)?,
            particle_radius: args::opt_real32(particle_radius, "particle_radius")?
                .unwrap_or(d.particle_radius),
            graduations: args::opt_real(graduations, "graduations")?,
            meniscus: meniscus_params(meniscus, capillary_length, contact_angle)?,
        };
        let scene = self.read(py, |w| pourkit::scene::assemble(w, &params))??;
        Ok(scene
            .into_iter()
            .map(|m| (m.name, m.role.name(), PyMesh(m.mesh)))
            .collect())
    }

    /// Dense particles as small closed spheres of `radius` (m, in [1e-5, 1]), icospheres of
    /// `subdivisions` in [0, 6]; more than 2**23 vertices in all raises ``MemoryError``.
    #[pyo3(
        signature = (radius = None, subdivisions = None),
        text_signature = "($self, radius=0.00125, subdivisions=1)"
    )]
    fn dense_particle_spheres(
        &self,
        py: Python<'_>,
        radius: Opt<'_, '_>,
        subdivisions: Opt<'_, '_>,
    ) -> Result<PyMesh> {
        let radius =
            args::opt_real32(radius, "radius")?.unwrap_or(SceneParams::default().particle_radius);
        let subdivisions = args::opt_count(subdivisions, "subdivisions")?.unwrap_or(1);
        let mesh = self.read(py, |w| {
            pourkit::scene::dense_particle_spheres(w, radius, subdivisions)
        })??;
        Ok(PyMesh(mesh))
    }

    /// Dense particles as the seed's camera-facing squares of side `size` (m, in [1e-5, 1]),
    /// facing `camera` (x, y, z, m, absolute); more than 2**23 vertices raises ``MemoryError``.
    #[pyo3(
        signature = (camera, size = None),
        text_signature = "($self, camera, size=0.0025)"
    )]
    fn dense_particle_billboards(
        &self,
        py: Python<'_>,
        camera: &Bound<'_, PyAny>,
        size: Opt<'_, '_>,
    ) -> Result<PyMesh> {
        let size = args::opt_real32(size, "size")?.unwrap_or(0.0025);
        let camera = DVec3::from_array(args::point(camera, "camera")?);
        let mesh = self.read(py, |w| {
            w.checked_local("camera", camera)
                .and_then(|camera| pourkit::scene::dense_particle_billboards(w, camera, size))
        })??;
        Ok(PyMesh(mesh))
    }

    /// Where the world's liquid is, m³: initial + emitted = held + falling + spilled.
    fn ledger(&self, py: Python<'_>) -> Result<PyLedger> {
        let state = self.lock(py)?;
        let held_by = state
            .world
            .containers()
            .map(|(id, c)| (self.handle(id), c.volume()))
            .collect();
        Ok(PyLedger {
            totals: state.world.ledger(),
            held_by,
        })
    }

    /// Adds a container of ``cavity`` (a shape: ``pourkit.Cup(...)`` and the like) at
    /// ``position`` (m) and ``rotation`` (quaternion x, y, z, w, scalar last; or a SciPy ``Rotation``; default identity) holding
    /// ``volume`` m³ of liquid of ``color``. ``filter`` smooths fed poses;
    /// ``max_extrapolation`` (s, default 0.05) is how long a late track is extrapolated.
    /// ``holes``: up to 4 round holes in its wall, each ``(centre, normal, radius)`` in the
    /// container's frame (m, outward, m), draining by the orifice law as their own streams.
    #[pyo3(
        signature = (
            cavity,
            *,
            position = None,
            rotation = None,
            volume = None,
            color = None,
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
        &self,
        py: Python<'_>,
        cavity: &Bound<'_, PyAny>,
        position: Opt<'_, '_>,
        rotation: Opt<'_, '_>,
        volume: Opt<'_, '_>,
        color: Opt<'_, '_>,
        species: Opt<'_, '_>,
        name: Opt<'_, '_>,
        filter: Opt<'_, '_>,
        max_extrapolation: Opt<'_, '_>,
        holes: Opt<'_, '_>,
    ) -> Result<PyContainerId> {
        let cavity = PyCavity::of(cavity, "cavity")?;
        let (position, rotation) = pose_of(py, position, rotation)?;
        let defaults = TrackParams::default();
        let species = args::species(species, "species")?;
        let name = name.map(|n| args::text(n, "name")).transpose()?;
        let filter = filter.map(|f| PyOneEuro::of(f, "filter")).transpose()?;
        let volume = args::opt_real(volume, "volume")?.unwrap_or(0.0);
        let max_extrapolation = args::opt_real(max_extrapolation, "max_extrapolation")?
            .unwrap_or(defaults.max_extrapolation);
        let mut params = ContainerParams {
            name: String::new(),
            cavity,
            pose: pourkit::Pose::try_new(Vec3::ZERO, rotation)?,
            volume,
            color: match color {
                Some(c) => Vec4::from_array(args::rgba(c, "color")?),
                None => TapParams::default().color,
            },
            species: self.concentrations(py, &species)?,
            track: TrackParams {
                filter,
                max_extrapolation,
            },
            holes: holes_of(holes)?,
        };
        let mut world = self.lock(py)?;
        params.name =
            name.unwrap_or_else(|| format!("container {}", world.world.containers().count()));
        let id = world.world.add_container_at(position, params)?;
        Ok(self.handle(id))
    }

    /// Removes a container; the liquid it held counts as spilled.
    fn remove_container(&self, py: Python<'_>, container: &Bound<'_, PyAny>) -> Result<()> {
        let id = self.container_id(container)?;
        Ok(self.write(py, |w| w.remove_container(id))??)
    }

    /// The containers of the world, in the order they were added.
    fn containers(&self, py: Python<'_>) -> Result<Vec<PyContainerId>> {
        let ids: Vec<ContainerId> =
            self.read(py, |w| w.containers().map(|(id, _)| id).collect())?;
        Ok(ids.into_iter().map(|id| self.handle(id)).collect())
    }

    /// Moves the container to ``position`` (m) and ``rotation`` (quaternion x, y, z, w, scalar
    /// last, or a SciPy ``Rotation``) during
    /// the next step (fed samples are dropped); ``pose()`` reads the new pose after that step.
    #[pyo3(
        signature = (container, position, rotation = None),
        text_signature = "($self, container, position, rotation=(0.0, 0.0, 0.0, 1.0))"
    )]
    fn set_pose(
        &self,
        py: Python<'_>,
        container: &Bound<'_, PyAny>,
        position: &Bound<'_, PyAny>,
        rotation: Opt<'_, '_>,
    ) -> Result<()> {
        let id = self.container_id(container)?;
        let (p, q) = pose_of(py, Some(position), rotation)?;
        Ok(self.write(py, |w| {
            w.checked_local("position", p)
                .and_then(|p| w.set_container_pose(id, p, q))
        })??)
    }

    /// Feeds one timestamped tracker sample (``time`` s, ``position`` m, ``rotation``
    /// quaternion x, y, z, w); the world interpolates to its step times.
    #[pyo3(
        signature = (container, time, position, rotation = None),
        text_signature = "($self, container, time, position, rotation=(0.0, 0.0, 0.0, 1.0))"
    )]
    fn feed_pose(
        &self,
        py: Python<'_>,
        container: &Bound<'_, PyAny>,
        time: &Bound<'_, PyAny>,
        position: &Bound<'_, PyAny>,
        rotation: Opt<'_, '_>,
    ) -> Result<()> {
        let id = self.container_id(container)?;
        let time = args::real(time, "time")?;
        let (p, q) = pose_of(py, Some(position), rotation)?;
        Ok(self.write(py, |w| {
            w.checked_local("position", p)
                .and_then(|p| w.feed_container_pose(id, time, p, q))
        })??)
    }

    /// Feeds a (T, 8) track: rows t, x, y, z, qx, qy, qz, qw (see pourkit.load_track_csv); any
    /// real dtype, a list of rows or a non-contiguous array.
    fn feed_track(
        &self,
        py: Python<'_>,
        container: &Bound<'_, PyAny>,
        track: &Bound<'_, PyAny>,
    ) -> Result<()> {
        let id = self.container_id(container)?;
        let rows = args::real_rows::<8>(track, "track", "t, x, y, z, qx, qy, qz, qw")?;
        Ok(self.write(py, |w| w.feed_container_track(id, &rows))??)
    }

    /// ``container`` now as one frozen ``ContainerState``: volume, level, capacity, mass, centre
    /// of mass, liquid force, surface normal, slosh frequency, swirl rate, colour, pose and
    /// velocity, fresh volume (each what the flat getter of that name returns).
    fn container(&self, py: Python<'_>, container: &Bound<'_, PyAny>) -> Result<PyContainerState> {
        let id = self.container_id(container)?;
        Ok(self.read(py, |w| PyContainerState::of(w, id))??)
    }

    /// The name ``container`` was given (default ``container N``).
    fn container_name(&self, py: Python<'_>, container: &Bound<'_, PyAny>) -> Result<String> {
        let id = self.container_id(container)?;
        Ok(self.read(py, |w| w.container(id).map(|c| c.name().to_owned()))??)
    }

    /// Held volume, m³.
    fn volume(&self, py: Python<'_>, container: &Bound<'_, PyAny>) -> Result<f64> {
        let id = self.container_id(container)?;
        Ok(self.read(py, |w| w.container(id).map(|c| c.volume()))??)
    }

    /// World height of the free surface, m (absolute).
    fn level(&self, py: Python<'_>, container: &Bound<'_, PyAny>) -> Result<f64> {
        let id = self.container_id(container)?;
        Ok(self.read(py, |w| {
            w.container(id)
                .map(|c| w.height_to_absolute(c.level_height()))
        })??)
    }

    /// What it can hold at its current tilt, m³.
    fn capacity(&self, py: Python<'_>, container: &Bound<'_, PyAny>) -> Result<f64> {
        let id = self.container_id(container)?;
        Ok(self.read(py, |w| w.container(id).map(|c| c.capacity()))??)
    }

    /// Mass of the held liquid, kg.
    fn mass(&self, py: Python<'_>, container: &Bound<'_, PyAny>) -> Result<f64> {
        let id = self.container_id(container)?;
        Ok(self.read(py, |w| w.liquid_mass(id))??)
    }

    /// (3,) centre of mass of the held liquid in the world, m, float64, absolute (None when
    /// empty).
    fn center_of_mass<'py>(
        &self,
        py: Python<'py>,
        container: &Bound<'py, PyAny>,
    ) -> Result<Option<Bound<'py, PyArray1<f64>>>> {
        let id = self.container_id(container)?;
        let centre = self.read(py, |w| {
            w.container(id)
                .map(|c| c.center_of_mass().map(|p| w.to_absolute(p)))
        })??;
        Ok(centre.map(|p| convert::vector(py, p.to_array().to_vec())))
    }

    /// (3,) force the held liquid puts on its container, N, world frame: its weight less its mass
    /// times its centre of mass's acceleration over the last step (slosh included).
    fn liquid_force<'py>(
        &self,
        py: Python<'py>,
        container: &Bound<'py, PyAny>,
    ) -> Result<Bound<'py, PyArray1<f32>>> {
        let id = self.container_id(container)?;
        let force = self.read(py, |w| w.liquid_force(id))??;
        Ok(convert::vector(py, force.to_array().to_vec()))
    }

    /// (3,) unit normal of the (sloshing) free surface in the world.
    fn surface_normal<'py>(
        &self,
        py: Python<'py>,
        container: &Bound<'py, PyAny>,
    ) -> Result<Bound<'py, PyArray1<f32>>> {
        let id = self.container_id(container)?;
        let normal = self.read(py, |w| w.container(id).map(|c| c.surface_normal_in_world()))??;
        Ok(convert::vector(py, normal.to_array().to_vec()))
    }

    /// Natural frequency of the first sloshing mode now, rad/s (0 when empty).
    fn slosh_frequency(&self, py: Python<'_>, container: &Bound<'_, PyAny>) -> Result<f64> {
        let id = self.container_id(container)?;
        Ok(self.read(py, |w| w.slosh_frequency(id))??)
    }

    /// The liquid's spin about the container's axis, rad/s.
    fn swirl_rate(&self, py: Python<'_>, container: &Bound<'_, PyAny>) -> Result<f64> {
        let id = self.container_id(container)?;
        Ok(self.read(py, |w| w.container(id).map(|c| c.swirl_rate()))??)
    }

    /// (4,) linear RGBA of the held liquid.
    fn color<'py>(
        &self,
        py: Python<'py>,
        container: &Bound<'py, PyAny>,
    ) -> Result<Bound<'py, PyArray1<f32>>> {
        let id = self.container_id(container)?;
        let rgba = self.read(py, |w| w.container(id).map(|c| c.color()))??;
        Ok(convert::vector(py, rgba.to_array().to_vec()))
    }

    /// (position (3,) float64, absolute, rotation (4,) x, y, z, w) as of the last step: a pose
    /// set or fed since takes effect during the next step.
    fn pose<'py>(&self, py: Python<'py>, container: &Bound<'py, PyAny>) -> Result<PosePair<'py>> {
        let id = self.container_id(container)?;
        let (position, pose) = self.read(py, |w| {
            w.container(id)
                .map(|c| (w.to_absolute(c.pose().position), c.pose()))
        })??;
        Ok((
            convert::vector(py, position.to_array().to_vec()),
            convert::vector(py, pose.rotation.to_array().to_vec()),
        ))
    }

    /// (linear m/s, angular rad/s) over the last step.
    fn velocity<'py>(
        &self,
        py: Python<'py>,
        container: &Bound<'py, PyAny>,
    ) -> Result<VectorPair<'py>> {
        let id = self.container_id(container)?;
        let (linear, angular) = self.read(py, |w| {
            w.container(id)
                .map(|c| (c.linear_velocity(), c.angular_velocity()))
        })??;
        Ok((
            convert::vector(py, linear.to_array().to_vec()),
            convert::vector(py, angular.to_array().to_vec()),
        ))
    }

    /// The whole state of the world as bytes (``path`` None), or written to the file ``path``
    /// (``str`` or ``os.PathLike``; returns None). :meth:`World.load` makes an equal world of
    /// them, which stepped alike stays equal bit for bit; :meth:`World.restore` puts this world
    /// back to them. The colour function (a Python callable) is not saved; the colours it
    /// last gave are. A file of another format version (``pourkit.FORMAT_VERSION``) is refused.
    #[pyo3(signature = (path = None))]
    fn save<'py>(
        &self,
        py: Python<'py>,
        path: Option<&Bound<'py, PyAny>>,
    ) -> Result<Option<Bound<'py, PyBytes>>> {
        let path = path.map(|p| args::path(p, "path")).transpose()?;
        let bytes = self.read(py, World::save)?;
        match path {
            None => Ok(Some(PyBytes::new(py, &bytes))),
            Some(path) => {
                std::fs::write(&path, &bytes).map_err(|e| Error::Python(e.into()))?;
                Ok(None)
            }
        }
    }

    /// A world from ``data``: bytes that :meth:`World.save` returned, or the path of a file it
    /// wrote. A new world: it has its own handles (``taps()`` and ``containers()`` list them,
    /// in the same order and equal in their ids to the saved world's) and no colour function.
    /// Bytes that are not a saved world, corrupted or cut short, or of another format version
    /// raise ``ValueError`` (``data is not a saved world ...: why``).
    #[staticmethod]
    #[pyo3(signature = (data))]
    fn load(py: Python<'_>, data: &Bound<'_, PyAny>) -> Result<Self> {
        let bytes = args::saved_world(data, "data")?;
        let world = py.detach(|| World::load(&bytes))?;
        Ok(Self::of(world, ColorFunction::default()))
    }

    /// Puts this world back to ``data`` (as :meth:`World.load` takes it): the same world, so
    /// its handles stay valid and name what they named when ``data`` was saved (give it only
    /// this world's own saves). The colour function stays set and is asked again. Bad ``data``
    /// raises as :meth:`World.load` does and leaves the world as it was.
    #[pyo3(signature = (data))]
    fn restore(&self, py: Python<'_>, data: &Bound<'_, PyAny>) -> Result<()> {
        let bytes = args::saved_world(data, "data")?;
        let world = py.detach(|| World::load(&bytes))?;
        let colored = {
            let mut state = self.lock(py)?;
            state.world = world;
            state.color.forget_calls();
            state.color.is_set()
        };
        if colored {
            color::apply(self, py)?;
        }
        Ok(())
    }

    /// An independent copy of the world (cheap: containers share their cavities), with the
    /// same colour function. A new world: its handles are its own (see :meth:`World.load`).
    fn clone(&self, py: Python<'_>) -> Result<Self> {
        let state = self.lock(py)?;
        Ok(Self::of(state.world.clone(), state.color.clone_ref(py)))
    }

    /// ``copy.copy``: :meth:`World.clone`.
    fn __copy__(&self, py: Python<'_>) -> Result<Self> {
        self.clone(py)
    }

    /// ``copy.deepcopy``: :meth:`World.clone` (the world owns all its state; the colour
    /// function, a Python callable, is shared, not copied).
    fn __deepcopy__(&self, py: Python<'_>, _memo: &Bound<'_, PyAny>) -> Result<Self> {
        self.clone(py)
    }

    /// ``pickle``: the saved bytes (:meth:`World.save`); unpickled, a new world as
    /// :meth:`World.load` makes, without a colour function.
    fn __getstate__<'py>(&self, py: Python<'py>) -> Result<Bound<'py, PyBytes>> {
        Ok(PyBytes::new(py, &self.read(py, World::save)?))
    }

    /// ``pickle``: the world put back to ``state`` (:meth:`World.restore`).
    fn __setstate__(&self, py: Python<'_>, state: &Bound<'_, PyAny>) -> Result<()> {
        let bytes = args::saved_world(state, "state")?;
        let world = py.detach(|| World::load(&bytes))?;
        let mut locked = self.lock(py)?;
        locked.world = world;
        locked.color = ColorFunction::default();
        Ok(())
    }

    fn __repr__(&self, py: Python<'_>) -> Result<String> {
        self.read(py, |w| {
            format!(
                "World(model={:?}, time={}, taps={}, containers={}, key_particles={}, segments={}, dense_particles={}, droplets={})",
                model_name(w.params().model),
                w.time(),
                w.taps().count(),
                w.containers().count(),
                w.key_particle_count(),
                w.segments().len(),
                w.dense_particle_count(),
                w.droplets().len(),
            )
        })
    }
}

/// The meniscus keywords as the core's meniscus: `None` unless `meniscus` is true, water's
/// capillary length and contact angle where left out; checked against their ranges.
pub(crate) fn meniscus_params(
    meniscus: Opt<'_, '_>,
    capillary_length: Opt<'_, '_>,
    contact_angle: Opt<'_, '_>,
) -> Result<Option<pourkit::meshing::Meniscus>> {
    let d = pourkit::meshing::Meniscus::default();
    let shape = pourkit::meshing::Meniscus {
        capillary_length: args::opt_real(capillary_length, "capillary_length")?
            .unwrap_or(d.capillary_length),
        contact_angle: args::opt_real(contact_angle, "contact_angle")?.unwrap_or(d.contact_angle),
    };
    shape.validate()?;
    Ok(args::opt_flag(meniscus, "meniscus")?
        .unwrap_or(false)
        .then_some(shape))
}

/// The envelope's keywords as the core's parameters (each left out is the core's default).
fn envelope_params(
    sides: Opt<'_, '_>,
    rings_between: Opt<'_, '_>,
    cap_rings: Opt<'_, '_>,
) -> Result<pourkit::EnvelopeParams> {
    let d = pourkit::EnvelopeParams::default();
    Ok(pourkit::EnvelopeParams {
        sides: args::opt_count(sides, "sides")?.unwrap_or(d.sides),
        rings_between: args::opt_count(rings_between, "rings_between")?.unwrap_or(d.rings_between),
        cap_rings: args::opt_count(cap_rings, "cap_rings")?.unwrap_or(d.cap_rings),
        ..d
    })
}

/// The key particles of every segment, in order.
fn key_particles(world: &World) -> impl ExactSizeIterator<Item = &pourkit::KeyParticle> {
    let n = world.key_particle_count();
    ExactLen(world.segments().iter().flat_map(|s| s.particles()), n)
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
