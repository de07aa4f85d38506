//! A container as the world keeps it: a rigid body on a pose track, holding a volume of liquid
//! under a world-horizontal plane, and pouring over its lip when that plane stands above the
//! lowest rim point.

use std::sync::Arc;

use glam::{Vec3, Vec4};

use super::cavity::Cavity;
use super::level::Level;
use super::outflow::{self, Weir};
use crate::collide::CavityCollider;
use crate::error::{self, PourError};
use crate::ledger::Total;
use crate::pose::{Pose, PoseTrack, TrackParams};
use crate::tap::OutletState;

/// Liquid leaving a lip starts this far outside the rim, m, so its first path does not start on
/// the container's own surface.
const LIP_MARGIN: f32 = 1e-3;

/// Parameters of a container.
#[derive(Debug, Clone)]
pub struct ContainerParams {
    /// A name for read-outs and exported scenes.
    pub name: String,
    /// The cavity (shared: many containers can have one shape).
    pub cavity: Arc<Cavity>,
    /// Where it starts: world_from_container.
    pub pose: Pose,
    /// Liquid in it at set-up, m³ (counted as the ledger's `initial`). Default 0.
    pub volume: f64,
    /// Colour of that liquid, linear RGBA in `[0, 1]`.
    pub color: Vec4,
    /// How fed poses become poses at step times (filtering, extrapolation).
    pub track: TrackParams,
}

impl ContainerParams {
    /// A container of `cavity` at the origin, empty.
    #[must_use]
    pub fn new(cavity: Arc<Cavity>) -> Self {
        Self {
            name: String::from("container"),
            cavity,
            pose: Pose::IDENTITY,
            volume: 0.0,
            color: Vec4::new(0.55, 0.75, 0.95, 0.5),
            track: TrackParams::default(),
        }
    }
}

/// A container in a world.
#[derive(Debug, Clone)]
pub struct Container {
    name: String,
    cavity: Arc<Cavity>,
    track: PoseTrack,
    pose: Pose,
    previous_pose: Pose,
    linear_velocity: Vec3,
    angular_velocity: Vec3,
    /// World up in the container's frame.
    up: Vec3,
    /// Volume centroid of the cavity, container frame.
    centroid: Vec3,
    /// The capacity last computed and the up it was computed for: a container that has not
    /// turned keeps it (it costs a pass over the cavity's triangles).
    capacity_at: Option<(Vec3, f64)>,
    /// Held volume, m³: a compensated sum, since thousands of small arrivals add to it.
    volume: Total,
    color: Vec4,
    level: Level,
    /// The up and the volume, bit for bit, that `level` was solved for: a container that has
    /// neither turned nor taken in or poured out liquid keeps its level (a solve is a pass or
    /// more over the cavity's triangles).
    level_at: ([u32; 3], u64),
    pub(crate) outlet: OutletState,
}

impl PartialEq for Container {
    fn eq(&self, other: &Self) -> bool {
        self.name == other.name
            && self.cavity == other.cavity
            && self.track == other.track
            && self.pose == other.pose
            && self.previous_pose == other.previous_pose
            && self.volume == other.volume
            && self.color == other.color
            && self.level == other.level
            && self.outlet == other.outlet
    }
}

impl Container {
    pub(crate) fn new(params: ContainerParams) -> Result<Self, PourError> {
        error::non_negative("volume", params.volume)?;
        if params.volume > params.cavity.volume() {
            return Err(PourError::OutOfRange {
                argument: "volume",
                value: params.volume,
                min: 0.0,
                max: params.cavity.volume(),
            });
        }
        error::unit_interval("color", &params.color.to_array())?;
        let pose = Pose::try_new(params.pose.position, params.pose.rotation)?;
        let track = PoseTrack::new(pose, params.track)?;
        let up = pose.vector_in_local(Vec3::Y);
        let level = params.cavity.solid().level_for_volume(up, params.volume);
        let container = Self {
            name: params.name,
            track,
            pose,
            previous_pose: pose,
            linear_velocity: Vec3::ZERO,
            angular_velocity: Vec3::ZERO,
            up,
            centroid: centroid(&params.cavity),
            capacity_at: None,
            cavity: params.cavity,
            volume: Total::from(params.volume),
            color: params.color,
            level,
            level_at: level_key(up, params.volume),
            outlet: OutletState::default(),
        };
        Ok(container)
    }

    /// Its name.
    #[must_use]
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Its cavity.
    #[must_use]
    pub fn cavity(&self) -> &Arc<Cavity> {
        &self.cavity
    }

    /// Its cavity as the particle paths meet it (shared by every container of its shape).
    pub(crate) fn collider(&self) -> &CavityCollider {
        self.cavity.collider()
    }

    /// Pose now: world_from_container.
    #[must_use]
    pub fn pose(&self) -> Pose {
        self.pose
    }

    /// Pose one step ago.
    #[must_use]
    pub fn previous_pose(&self) -> Pose {
        self.previous_pose
    }

    /// The pose track fed by the user.
    #[must_use]
    pub fn track(&self) -> &PoseTrack {
        &self.track
    }

    pub(crate) fn track_mut(&mut self) -> &mut PoseTrack {
        &mut self.track
    }

    /// Velocity of its origin over the last step, m/s.
    #[must_use]
    pub fn linear_velocity(&self) -> Vec3 {
        self.linear_velocity
    }

    /// Angular velocity over the last step, rad/s, world frame.
    #[must_use]
    pub fn angular_velocity(&self) -> Vec3 {
        self.angular_velocity
    }

    /// Velocity of the world point `point` carried by the container, m/s.
    #[must_use]
    pub fn velocity_at(&self, point: Vec3) -> Vec3 {
        self.linear_velocity + self.angular_velocity.cross(point - self.pose.position)
    }

    /// Held volume, m³.
    #[must_use]
    pub fn volume(&self) -> f64 {
        self.volume.value()
    }

    /// Colour of the held liquid: the volume-weighted mix of what came in, linear RGBA.
    #[must_use]
    pub fn color(&self) -> Vec4 {
        self.color
    }

    /// The free surface in the container's frame: the plane `up · x = offset` and its area.
    #[must_use]
    pub fn level(&self) -> Level {
        self.level
    }

    /// World up in the container's frame (the free surface's normal there).
    #[must_use]
    pub fn up(&self) -> Vec3 {
        self.up
    }

    /// World height of the free surface, m (the lowest point of the cavity when empty).
    #[must_use]
    pub fn level_height(&self) -> f64 {
        self.level.offset + f64::from(self.pose.position.y)
    }

    /// Volume it can hold at its current tilt, m³: what lies under the plane through the
    /// lowest rim point.
    #[must_use]
    pub fn capacity(&self) -> f64 {
        self.cavity.capacity(self.up).0
    }

    /// The rim in the world, m.
    pub fn rim_in_world(&self) -> impl ExactSizeIterator<Item = Vec3> + Clone + '_ {
        self.cavity
            .rim()
            .iter()
            .map(|&p| self.pose.point_in_world(p))
    }

    /// Moves to the track's pose at `time`, the end of a step of `dt` seconds.
    pub(crate) fn move_to(&mut self, time: f64, dt: f64) {
        self.previous_pose = self.pose;
        self.pose = self.track.pose_at(time);
        let (linear, angular) = self.previous_pose.velocity_to(&self.pose, dt);
        self.linear_velocity = linear;
        self.angular_velocity = angular;
        self.up = self.pose.vector_in_local(Vec3::Y);
        self.track.forget_before(time);
    }

    /// Takes in `volume` of liquid of `color`.
    pub(crate) fn absorb(&mut self, volume: f64, color: Vec4) {
        self.color = crate::mix::mix(self.volume.value(), self.color, volume, color).1;
        self.volume.add(volume);
    }

    /// Pours for a step of `dt`: if the held volume stands above the lowest rim point, the weir
    /// rate over the submerged rim for `dt`, never more than the excess. Returns the liquid
    /// that left (world frame), and re-levels the surface.
    pub(crate) fn pour(&mut self, dt: f64, gravity: f64) -> Option<Poured> {
        let capacity = match self.capacity_at {
            Some((up, capacity)) if up == self.up => capacity,
            _ => {
                let (capacity, _) = self.cavity.capacity(self.up);
                self.capacity_at = Some((self.up, capacity));
                capacity
            }
        };
        let excess = self.volume() - capacity;
        let poured = if excess > 0.0 {
            self.relevel();
            outflow::weir(self.rim_in_world(), self.level_height(), gravity).map(|weir| {
                let volume = (weir.rate * dt).min(excess);
                self.volume.add(-volume);
                self.leaving(&weir, volume)
            })
        } else {
            None
        };
        self.relevel();
        poured
    }

    /// Puts the free surface where it holds the volume now, unless up and volume are those it
    /// was last solved for. Past a full cavity the surface stands above the opening as if its
    /// walls went on straight up (the heap that a weir then drains).
    fn relevel(&mut self) {
        let volume = self.volume();
        let key = level_key(self.up, volume);
        if key == self.level_at {
            return;
        }
        let solid = self.cavity.solid();
        let mut level = solid.level_for_volume(self.up, volume);
        let over = volume - solid.volume();
        if over > 0.0 && level.area > 0.0 {
            level.offset += over / level.area;
        }
        self.level = level;
        self.level_at = key;
    }

    /// The liquid of volume `volume` leaving over the lip of `weir`: horizontally away from
    /// the body of the container (its centroid), which stays right past 90° of tilt, where the
    /// direction from the rim's centre to the lip turns back toward the cup.
    fn leaving(&self, weir: &Weir, volume: f64) -> Poured {
        let centre = self.pose.point_in_world(self.centroid);
        let outward = (weir.lip - centre) * Vec3::new(1.0, 0.0, 1.0);
        let outward = outward.try_normalize().unwrap_or(Vec3::NEG_Y);
        let position = weir.lip + outward * LIP_MARGIN;
        Poured {
            position,
            velocity: outward * weir.speed as f32 + self.velocity_at(weir.lip),
            direction: outward,
            volume,
            rate: weir.rate,
            speed: weir.speed as f32,
            color: self.color,
        }
    }
}

/// The bits of an up and a volume: equal keys give the same level, bit for bit.
fn level_key(up: Vec3, volume: f64) -> ([u32; 3], u64) {
    (up.to_array().map(f32::to_bits), volume.to_bits())
}

/// Liquid that left a container over its lip during one step.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Poured {
    pub position: Vec3,
    pub velocity: Vec3,
    pub direction: Vec3,
    pub volume: f64,
    pub rate: f64,
    pub speed: f32,
    pub color: Vec4,
}

/// The volume centroid of a closed mesh: the signed tetrahedra from the origin, weighted.
fn centroid(cavity: &Cavity) -> Vec3 {
    let solid = cavity.solid();
    let v = solid.vertices();
    let (mut moment, mut volume) = ([0.0_f64; 3], 0.0_f64);
    for t in solid.triangles() {
        let [a, b, c] = t.map(|i| v[i as usize]);
        let six_v = f64::from(a.dot(b.cross(c)));
        let sum = a + b + c;
        for k in 0..3 {
            moment[k] += six_v * f64::from(sum[k]) / 4.0;
        }
        volume += six_v;
    }
    if volume.abs() < f64::MIN_POSITIVE {
        return Vec3::ZERO;
    }
    Vec3::new(
        (moment[0] / volume) as f32,
        (moment[1] / volume) as f32,
        (moment[2] / volume) as f32,
    )
}
