//! `World`: the core's world with the Python API's names (`add_tap`, `add_container`,
//! `set_pose`, `feed_pose`, `feed_track`, `step`, `ledger`, `scene_meshes`, ...). Each method
//! converts its arguments ([`args`](crate::args)), calls one core method and converts back.
//!
//! Positions given are absolute (f64: the core's `add_tap_at`, `add_container_at` and
//! `checked_local`); arrays read out are f32, relative to `origin`, as in Python.

use std::sync::atomic::{AtomicU32, Ordering};

use glam::{DVec3, Quat, Vec2, Vec3};
use pourkit::{
    BreakUpParams, ContainerParams, Delivery, EnvelopeParams, FallingModel, LiquidParams,
    OneEuroParams, Pose, SceneParams, SplashParams, TapParams, TrackParams, WorldParams,
};
use wasm_bindgen::prelude::*;

use crate::args::{self, Options, Result, range_error};
use crate::cavity::Cavity;
use crate::readouts::{ContainerId, Ledger, SceneMesh, StepStats, TapId, floats};

const MODELS: [&str; 2] = ["key_particles", "dense_particles"];
const DELIVERIES: [&str; 2] = ["continuous", "lumped"];

const WORLD_OPTIONS: [&str; 26] = [
    "model",
    "gravity",
    "origin",
    "ground_height",
    "join_distance",
    "delivery",
    "particles_per_ml",
    "spread",
    "seed",
    "slosh",
    "slosh_damping",
    "swirl",
    "spin_up_time",
    "density",
    "color_spread",
    "mixing_speed",
    "splash",
    "splash_threshold_speed",
    "splash_volume_fraction",
    "splash_droplet_volume",
    "splash_max_droplets",
    "splash_speed_fraction",
    "splash_cone_slope",
    "break_up",
    "break_up_length",
    "max_particles",
];

/// Tags each world, so a handle of another world is refused.
static WORLDS: AtomicU32 = AtomicU32::new(1);

/// A scene of liquid: taps, containers, falling liquid and the ground.
///
/// `new World({ model: "key_particles", join_distance: 0.02, ... })`: the Python keywords as
/// options (and `max_particles`, the particle budget); any left out takes the core's default.
#[wasm_bindgen]
pub struct World {
    world: pourkit::World,
    tag: u32,
}

fn world_params(o: &Options) -> Result<WorldParams> {
    let d = WorldParams::default();
    let (dl, ds, db) = (
        LiquidParams::default(),
        SplashParams::default(),
        BreakUpParams::default(),
    );
    let model = match o.choice("model", &MODELS)? {
        Some(1) => FallingModel::DenseParticles,
        Some(_) => FallingModel::KeyParticles,
        None => d.model,
    };
    let delivery = match o.choice("delivery", &DELIVERIES)? {
        Some(1) => Delivery::Lumped,
        Some(_) => Delivery::Continuous,
        None => d.delivery,
    };
    Ok(WorldParams {
        gravity: o.with("gravity", args::vec3)?.unwrap_or(d.gravity),
        origin: o.with("origin", args::point)?,
        ground_height: o.number32("ground_height")?.unwrap_or(d.ground_height),
        model,
        join_distance: o.number32("join_distance")?.unwrap_or(d.join_distance),
        delivery,
        particles_per_ml: o.number("particles_per_ml")?.unwrap_or(d.particles_per_ml),
        spread: o.number32("spread")?.unwrap_or(d.spread),
        seed: o
            .whole("seed", 9_007_199_254_740_991.0)?
            .map_or(d.seed, |s| s as u64),
        liquid: LiquidParams {
            slosh: o.flag("slosh")?.unwrap_or(dl.slosh),
            slosh_damping: o.number("slosh_damping")?.unwrap_or(dl.slosh_damping),
            swirl: o.flag("swirl")?.unwrap_or(dl.swirl),
            spin_up_time: o.number("spin_up_time")?.unwrap_or(dl.spin_up_time),
            density: o.number("density")?.unwrap_or(dl.density),
            color_spread: o.flag("color_spread")?.unwrap_or(dl.color_spread),
            mixing_speed: o.number("mixing_speed")?.unwrap_or(dl.mixing_speed),
        },
        splash: SplashParams {
            enabled: o.flag("splash")?.unwrap_or(ds.enabled),
            threshold_speed: o
                .number32("splash_threshold_speed")?
                .unwrap_or(ds.threshold_speed),
            volume_fraction: o
                .number("splash_volume_fraction")?
                .unwrap_or(ds.volume_fraction),
            droplet_volume: o
                .number("splash_droplet_volume")?
                .unwrap_or(ds.droplet_volume),
            max_droplets: o.count("splash_max_droplets")?.unwrap_or(ds.max_droplets),
            speed_fraction: o
                .number32("splash_speed_fraction")?
                .unwrap_or(ds.speed_fraction),
            cone_slope: o.number32("splash_cone_slope")?.unwrap_or(ds.cone_slope),
        },
        break_up: BreakUpParams {
            enabled: o.flag("break_up")?.unwrap_or(db.enabled),
            length: o.number32("break_up_length")?.unwrap_or(db.length),
        },
        max_particles: o
            .count("max_particles")?
            .map_or(d.max_particles, |n| n as usize),
    })
}

/// A One Euro filter from the `filter` option: `true` for the defaults, or an object of
/// `min_cutoff`, `beta`, `derivative_cutoff`.
fn filter(value: &JsValue) -> Result<Option<OneEuroParams>> {
    let d = OneEuroParams::default();
    if let Some(on) = value.as_bool() {
        return Ok(on.then_some(d));
    }
    let o = Options::new(
        value,
        "filter",
        &["min_cutoff", "beta", "derivative_cutoff"],
    )?;
    let params = OneEuroParams {
        min_cutoff: o.number32("min_cutoff")?.unwrap_or(d.min_cutoff),
        beta: o.number32("beta")?.unwrap_or(d.beta),
        derivative_cutoff: o
            .number32("derivative_cutoff")?
            .unwrap_or(d.derivative_cutoff),
    };
    args::ok(params.validate())?;
    Ok(Some(params))
}

/// The rotation argument: identity when absent.
fn rotation(value: &JsValue) -> Result<Quat> {
    if value.is_undefined() || value.is_null() {
        Ok(Quat::IDENTITY)
    } else {
        args::quat(value, "rotation")
    }
}

#[wasm_bindgen]
impl World {
    /// An empty world (see the type's docs for the options).
    #[wasm_bindgen(constructor)]
    pub fn new(options: &JsValue) -> Result<World> {
        let o = Options::new(options, "World", &WORLD_OPTIONS)?;
        let world = args::ok(pourkit::World::new(world_params(&o)?))?;
        let tag = WORLDS.fetch_add(1, Ordering::Relaxed);
        Ok(World { world, tag })
    }

    /// `"key_particles"` or `"dense_particles"`.
    #[wasm_bindgen(getter)]
    pub fn model(&self) -> String {
        let i = usize::from(self.world.params().model == FallingModel::DenseParticles);
        MODELS[i].to_owned()
    }

    /// `"continuous"` or `"lumped"`.
    #[wasm_bindgen(getter)]
    pub fn delivery(&self) -> String {
        let i = usize::from(self.world.params().delivery == Delivery::Lumped);
        DELIVERIES[i].to_owned()
    }

    /// D, m.
    #[wasm_bindgen(getter)]
    pub fn join_distance(&self) -> f64 {
        f64::from(self.world.params().join_distance)
    }

    /// Simulated time, s.
    #[wasm_bindgen(getter)]
    pub fn time(&self) -> f64 {
        self.world.time()
    }

    /// Where local positions (every array read out) are measured from, absolute, m.
    #[wasm_bindgen(getter)]
    pub fn origin(&self) -> Vec<f64> {
        self.world.origin().to_array().to_vec()
    }

    /// Adds a tap at `position` (m, absolute). Options: `direction` (default down), `speed`
    /// (m/s, 0.5), `flow_rate` (m³/s, 3e-5), `color` (linear RGBA), `open` (true).
    pub fn add_tap(&mut self, position: &JsValue, options: &JsValue) -> Result<TapId> {
        let known = ["direction", "speed", "flow_rate", "color", "open"];
        let o = Options::new(options, "add_tap", &known)?;
        let d = TapParams::default();
        let at = args::point(position, "position")?;
        let params = TapParams {
            position: Vec3::ZERO,
            direction: o.with("direction", args::vec3)?.unwrap_or(d.direction),
            speed: o.number32("speed")?.unwrap_or(d.speed),
            flow_rate: o.number("flow_rate")?.unwrap_or(d.flow_rate),
            color: o.with("color", args::rgba)?.unwrap_or(d.color),
            open: o.flag("open")?.unwrap_or(d.open),
            ..d
        };
        let id = args::ok(self.world.add_tap_at(at, params))?;
        Ok(TapId {
            id,
            world: self.tag,
        })
    }

    /// Opens or closes `tap`.
    pub fn set_tap_open(&mut self, tap: &TapId, open: &JsValue) -> Result<()> {
        let id = self.tap(tap)?;
        let open = open
            .as_bool()
            .ok_or_else(|| args::type_error("open must be a boolean"))?;
        args::ok(self.world.set_tap_open(id, open))
    }

    /// Sets what `tap` emits, m³/s.
    pub fn set_tap_flow_rate(&mut self, tap: &TapId, flow_rate: &JsValue) -> Result<()> {
        let id = self.tap(tap)?;
        let q = args::number(flow_rate, "flow_rate")?;
        args::ok(self.world.set_tap_flow_rate(id, q))
    }

    /// Removes a tap; its falling liquid falls on.
    pub fn remove_tap(&mut self, tap: &TapId) -> Result<()> {
        let id = self.tap(tap)?;
        args::ok(self.world.remove_tap(id).map(drop))
    }

    /// Adds a container of `cavity`. Options: `position` (m, absolute), `rotation`
    /// (quaternion x, y, z, w), `volume` (m³ held at the start), `color`, `name`, `filter`
    /// (One Euro smoothing of fed poses: `true` or its parameters), `max_extrapolation` (s).
    pub fn add_container(&mut self, cavity: &Cavity, options: &JsValue) -> Result<ContainerId> {
        let known = [
            "position",
            "rotation",
            "volume",
            "color",
            "name",
            "filter",
            "max_extrapolation",
        ];
        let o = Options::new(options, "add_container", &known)?;
        let at = o.with("position", args::point)?.unwrap_or(DVec3::ZERO);
        let rotation = rotation(&o.get("rotation").unwrap_or(JsValue::UNDEFINED))?;
        let track = TrackParams {
            filter: o.get("filter").map(|f| filter(&f)).transpose()?.flatten(),
            max_extrapolation: o
                .number("max_extrapolation")?
                .unwrap_or(TrackParams::default().max_extrapolation),
        };
        let name = o.text("name")?;
        let count = self.world.containers().count();
        let params = ContainerParams {
            name: name.unwrap_or_else(|| format!("container {count}")),
            pose: args::ok(Pose::try_new(Vec3::ZERO, rotation))?,
            volume: o.number("volume")?.unwrap_or(0.0),
            color: o
                .with("color", args::rgba)?
                .unwrap_or(TapParams::default().color),
            track,
            ..ContainerParams::new(cavity.cavity.clone())
        };
        let id = args::ok(self.world.add_container_at(at, params))?;
        Ok(ContainerId {
            id,
            world: self.tag,
        })
    }

    /// Removes a container; the liquid it held counts as spilled.
    pub fn remove_container(&mut self, container: &ContainerId) -> Result<()> {
        let id = self.container(container)?;
        args::ok(self.world.remove_container(id))
    }

    /// Moves the container to `position` (m, absolute) and `rotation` during the next step.
    pub fn set_pose(
        &mut self,
        container: &ContainerId,
        position: &JsValue,
        rotation: &JsValue,
    ) -> Result<()> {
        let id = self.container(container)?;
        let p = args::point(position, "position")?;
        let q = self::rotation(rotation)?;
        let p = args::ok(self.world.checked_local("position", p))?;
        args::ok(self.world.set_container_pose(id, p, q))
    }

    /// Feeds one timestamped tracker sample (`time` s, `position` m absolute, `rotation`).
    pub fn feed_pose(
        &mut self,
        container: &ContainerId,
        time: &JsValue,
        position: &JsValue,
        rotation: &JsValue,
    ) -> Result<()> {
        let id = self.container(container)?;
        let t = args::number(time, "time")?;
        let p = args::point(position, "position")?;
        let q = self::rotation(rotation)?;
        let p = args::ok(self.world.checked_local("position", p))?;
        args::ok(self.world.feed_container_pose(id, t, p, q))
    }

    /// Feeds a recorded track: flat rows `t, x, y, z, qx, qy, qz, qw` (a `Float64Array` or an
    /// array of numbers; positions absolute).
    pub fn feed_track(&mut self, container: &ContainerId, track: &[f64]) -> Result<()> {
        let id = self.container(container)?;
        if track.len() % 8 != 0 {
            return Err(range_error(&format!(
                "track must be flat rows of 8 (t, x, y, z, qx, qy, qz, qw), got {} numbers",
                track.len()
            )));
        }
        let rows: Vec<[f64; 8]> = track
            .chunks_exact(8)
            .map(|r| std::array::from_fn(|i| r[i]))
            .collect();
        args::ok(self.world.feed_container_track(id, &rows))
    }

    /// Advances by `dt` seconds, in [1e-6, 1].
    pub fn step(&mut self, dt: &JsValue) -> Result<StepStats> {
        let dt = args::number(dt, "dt")?;
        Ok(args::ok(self.world.step(dt))?.into())
    }

    /// Where the world's liquid is now.
    pub fn ledger(&self) -> Ledger {
        self.world.ledger().into()
    }

    /// Held volume, m³.
    pub fn volume(&self, container: &ContainerId) -> Result<f64> {
        Ok(self.held(container)?.volume())
    }

    /// World height of the free surface, m (absolute).
    pub fn level(&self, container: &ContainerId) -> Result<f64> {
        let h = self.held(container)?.level_height();
        Ok(self.world.height_to_absolute(h))
    }

    /// What it can hold at its current tilt, m³.
    pub fn capacity(&self, container: &ContainerId) -> Result<f64> {
        Ok(self.held(container)?.capacity())
    }

    /// Mass of the held liquid, kg.
    pub fn mass(&self, container: &ContainerId) -> Result<f64> {
        let id = self.container(container)?;
        args::ok(self.world.liquid_mass(id))
    }

    /// The pose now: `x, y, z` (m, absolute), `qx, qy, qz, qw`.
    pub fn pose(&self, container: &ContainerId) -> Result<Vec<f64>> {
        let pose = self.held(container)?.pose();
        let at = self.world.to_absolute(pose.position).to_array();
        let q = pose.rotation.to_array().map(f64::from);
        Ok([at.as_slice(), q.as_slice()].concat())
    }

    /// The container's name.
    pub fn container_name(&self, container: &ContainerId) -> Result<String> {
        Ok(self.held(container)?.name().to_owned())
    }

    /// Key particles in flight in segments (splash droplets not counted).
    #[wasm_bindgen(getter)]
    pub fn key_particle_count(&self) -> u32 {
        u32::try_from(self.world.key_particle_count()).unwrap_or(u32::MAX)
    }

    /// Segments of falling liquid.
    #[wasm_bindgen(getter)]
    pub fn segment_count(&self) -> u32 {
        u32::try_from(self.world.segments().len()).unwrap_or(u32::MAX)
    }

    /// Dense particles in flight.
    #[wasm_bindgen(getter)]
    pub fn dense_particle_count(&self) -> u32 {
        u32::try_from(self.world.dense_particle_count()).unwrap_or(u32::MAX)
    }

    /// Splash droplets in flight.
    #[wasm_bindgen(getter)]
    pub fn droplet_count(&self) -> u32 {
        u32::try_from(self.world.droplets().len()).unwrap_or(u32::MAX)
    }

    /// Key particle positions, flat `x, y, z, ...` (m, relative to `origin`), segment by
    /// segment, head first.
    pub fn key_particle_positions(&self) -> js_sys::Float32Array {
        floats(self.keys().flat_map(|p| p.position().to_array()))
    }

    /// Key particle velocities, flat, m/s.
    pub fn key_particle_velocities(&self) -> js_sys::Float32Array {
        let w = &self.world;
        floats(
            self.keys()
                .flat_map(|p| w.key_particle_velocity(p).to_array()),
        )
    }

    /// Key particle volumes, m³ (a `Float64Array`).
    pub fn key_particle_volumes(&self) -> Vec<f64> {
        self.keys().map(pourkit::KeyParticle::volume).collect()
    }

    /// Splash droplet positions, flat, m.
    pub fn droplet_positions(&self) -> js_sys::Float32Array {
        floats(
            self.world
                .droplets()
                .iter()
                .flat_map(|p| p.position().to_array()),
        )
    }

    /// Splash droplet volumes, m³.
    pub fn droplet_volumes(&self) -> Vec<f64> {
        self.world
            .droplets()
            .iter()
            .map(pourkit::KeyParticle::volume)
            .collect()
    }

    /// Dense particle positions, flat, m.
    pub fn dense_particle_positions(&self) -> js_sys::Float32Array {
        floats(
            self.world
                .dense_particle_positions()
                .flat_map(|p| p.to_array()),
        )
    }

    /// The whole drawn scene, assembled once in the core (`pourkit::scene::assemble`): the
    /// ground, each container's glass and liquid, the streams, droplets and dense particles.
    /// Options as Python's `scene_meshes` keywords.
    pub fn scene_meshes(&self, options: &JsValue) -> Result<Vec<SceneMesh>> {
        let params = self.scene_params(options)?;
        let scene = args::ok(pourkit::scene::assemble(&self.world, &params))?;
        Ok(scene.into_iter().map(SceneMesh::from).collect())
    }
}

impl World {
    fn tap(&self, tap: &TapId) -> Result<pourkit::TapId> {
        if tap.world == self.tag {
            Ok(tap.id)
        } else {
            Err(
                js_sys::ReferenceError::new(&format!("tap {} belongs to another world", tap.id))
                    .into(),
            )
        }
    }

    fn container(&self, container: &ContainerId) -> Result<pourkit::ContainerId> {
        if container.world == self.tag {
            Ok(container.id)
        } else {
            let message = format!("container {} belongs to another world", container.id);
            Err(js_sys::ReferenceError::new(&message).into())
        }
    }

    fn held(&self, container: &ContainerId) -> Result<&pourkit::Container> {
        args::ok(self.world.container(self.container(container)?))
    }

    /// The key particles of every segment, in order.
    fn keys(&self) -> impl Iterator<Item = &pourkit::KeyParticle> {
        self.world.segments().iter().flat_map(|s| s.particles())
    }

    fn scene_params(&self, options: &JsValue) -> Result<SceneParams> {
        let known = [
            "ground",
            "glass",
            "liquid",
            "ground_centre",
            "ground_size",
            "glass_thickness",
            "glass_color",
            "surface_spacing",
            "sides",
            "rings_between",
            "cap_rings",
            "particle_radius",
        ];
        let o = Options::new(options, "scene_meshes", &known)?;
        let d = SceneParams::default();
        let e = EnvelopeParams::default();
        let ground_centre = match o.get("ground_centre") {
            Some(c) => {
                let [x, z] = args::reals::<2>(&c, "ground_centre", "x, z")?;
                let local = args::ok(
                    self.world
                        .checked_local("ground_centre", DVec3::new(x, 0.0, z)),
                )?;
                Vec2::new(local.x, local.z)
            }
            None => d.ground_centre,
        };
        Ok(SceneParams {
            ground: o.flag("ground")?.unwrap_or(d.ground),
            ground_centre,
            ground_size: o.number32("ground_size")?.unwrap_or(d.ground_size),
            glass: o.flag("glass")?.unwrap_or(d.glass),
            glass_thickness: o.number32("glass_thickness")?.unwrap_or(d.glass_thickness),
            glass_color: o.with("glass_color", args::rgba)?.unwrap_or(d.glass_color),
            liquid: o.flag("liquid")?.unwrap_or(d.liquid),
            surface_spacing: o.number32("surface_spacing")?.unwrap_or(d.surface_spacing),
            envelope: EnvelopeParams {
                sides: o.count("sides")?.unwrap_or(e.sides),
                rings_between: o.count("rings_between")?.unwrap_or(e.rings_between),
                cap_rings: o.count("cap_rings")?.unwrap_or(e.cap_rings),
                ..e
            },
            particle_radius: o.number32("particle_radius")?.unwrap_or(d.particle_radius),
            ..d
        })
    }
}
