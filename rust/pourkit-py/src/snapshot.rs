//! `pourkit.ContainerState`: one container as `World.container` reads it now, frozen (the core's
//! `Container` read-outs, converted).

use pyo3::prelude::*;

type Triple = (f32, f32, f32);
/// An absolute position, m.
type Point = (f64, f64, f64);

/// One container now, as one frozen object: what it holds and how it moves. Every field is what
/// the flat getter of the same name on ``World`` returns, as plain floats and tuples.
#[pyclass(
    name = "ContainerState",
    module = "pourkit._core",
    frozen,
    eq,
    get_all,
    skip_from_py_object
)]
#[derive(Clone, PartialEq)]
pub(crate) struct PyContainerState {
    /// The name it was given.
    pub name: String,
    /// Held volume, m³.
    pub volume: f64,
    /// World height of the free surface, m.
    pub level: f64,
    /// What it can hold at its current tilt, m³.
    pub capacity: f64,
    /// Mass of the held liquid, kg.
    pub mass: f64,
    /// Centre of mass of the held liquid in the world, m (None when empty).
    pub center_of_mass: Option<Point>,
    /// Force the held liquid puts on it, N, world frame.
    pub liquid_force: Triple,
    /// Unit normal of the (sloshing) free surface in the world.
    pub surface_normal: Triple,
    /// Natural frequency of the first sloshing mode, rad/s (0 when empty).
    pub slosh_frequency: f64,
    /// The liquid's spin about its axis, rad/s.
    pub swirl_rate: f64,
    /// Linear RGBA of the held liquid.
    pub color: (f32, f32, f32, f32),
    /// Where it is, m.
    pub position: Point,
    /// How it is turned, quaternion (x, y, z, w).
    pub rotation: (f32, f32, f32, f32),
    /// Velocity of its origin over the last step, m/s.
    pub linear_velocity: Triple,
    /// Angular velocity over the last step, rad/s, world frame.
    pub angular_velocity: Triple,
    /// Volume that arrived and has not mixed in yet, m³.
    pub fresh_volume: f64,
}

impl PyContainerState {
    /// The state of `container` in `world`.
    pub(crate) fn of(
        world: &pourkit::World,
        id: pourkit::ContainerId,
    ) -> Result<Self, pourkit::PourError> {
        let c = world.container(id)?;
        let t = |v: pourkit::glam::Vec3| (v.x, v.y, v.z);
        let p = |v: pourkit::glam::Vec3| world.to_absolute(v).into();
        let q = c.pose().rotation;
        let [r, g, b, a] = c.color().to_array();
        Ok(Self {
            name: c.name().to_owned(),
            volume: c.volume(),
            level: world.height_to_absolute(c.level_height()),
            capacity: c.capacity(),
            mass: world.liquid_mass(id)?,
            center_of_mass: c.center_of_mass().map(p),
            liquid_force: t(world.liquid_force(id)?),
            surface_normal: t(c.surface_normal_in_world()),
            slosh_frequency: world.slosh_frequency(id)?,
            swirl_rate: c.swirl_rate(),
            color: (r, g, b, a),
            position: p(c.pose().position),
            rotation: (q.x, q.y, q.z, q.w),
            linear_velocity: t(c.linear_velocity()),
            angular_velocity: t(c.angular_velocity()),
            fresh_volume: c.plume().volume,
        })
    }
}

#[pymethods]
impl PyContainerState {
    fn __repr__(&self) -> String {
        format!(
            "ContainerState(name={:?}, volume={:e}, level={}, capacity={:e})",
            self.name, self.volume, self.level, self.capacity
        )
    }
}
