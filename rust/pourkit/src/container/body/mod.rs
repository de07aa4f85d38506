//! A container as the world keeps it: a rigid body on a pose track, holding a volume of liquid
//! under its free surface (a plane that the slosh tilts and the swirl bends), and pouring over
//! its lip where that surface stands above the rim.

use std::borrow::Cow;
use std::sync::Arc;

use glam::{Vec3, Vec4};

use super::cavity::{Cavity, Widen};
use super::hole::{Hole, MAX_HOLES};
use super::level::{Level, Sweep};
use super::plume::Plume;
use super::pour_step::{Drains, Rim};
use super::section::Section;
use super::slosh::{self, Slosh};
use super::surface::{self, Paraboloid, Surface};
use crate::collide::CavityCollider;
use crate::error::{self, PourError};
use crate::ledger::Total;
use crate::mesh_cache::MeshCache;
use crate::mix::{Composition, Concentrations, MAX_SPECIES};
use crate::outlet::OutletState;
use crate::params::LiquidParams;
use crate::pose::{Pose, PoseTrack, TrackParams};
use crate::react::Rule;

mod pour;
mod reading;
mod saved;

pub use reading::{MAX_MARKS, WATER_CAPILLARY_LENGTH, meniscus_height, meniscus_slope};

/// Liquid leaving a lip starts this far outside the rim, m, so its first path does not start on
/// the container's own surface.
const LIP_MARGIN: f32 = 1e-3;
/// A swirling surface's cross-section is measured again once its container has turned by more
/// than this (the cosine of 1 mrad) ...
const SAME_TURN: f32 = 0.999_999_5;
/// ... or its volume has changed by more than this fraction.
const SAME_FILL: f64 = 1e-3;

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
    /// Concentration of each species in that liquid, amount per m³, by species index (see
    /// [`World::add_species`](crate::World::add_species)). Default none.
    pub species: Concentrations,
    /// How fed poses become poses at step times (filtering, extrapolation).
    pub track: TrackParams,
    /// Holes in its wall, each draining as its own stream (at most
    /// [`MAX_HOLES`](super::hole::MAX_HOLES)). Default none.
    pub holes: Vec<Hole>,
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
            species: [0.0; MAX_SPECIES],
            track: TrackParams::default(),
            holes: Vec::new(),
        }
    }
}

/// A container in a world.
///
/// Saved whole (`World::save`) but for the fields marked `serde(skip)`: what its cavity makes
/// (the rim's measures, the centroid), pure caches keyed bit for bit and scratch, all made again
/// on load (`saved.rs`). `section_at` is saved: it is kept while the container turns less than
/// a milliradian, so a measure made afresh on load could differ.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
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
    /// Unit normal of the free surface's plane in the container's frame: `up` tilted by the
    /// slosh (equal to `up` when the surface is still).
    normal: Vec3,
    /// Volume centroid of the cavity, container frame: the container's centre, whose
    /// acceleration drives the slosh, and a point of its axis.
    #[serde(skip)]
    centroid: Vec3,
    /// Held volume, m³: a compensated sum, since thousands of small arrivals add to it.
    volume: Total,
    /// The exact volume-weighted mix of everything that came in: what it pours.
    composition: Composition,
    /// Amount of each species held: compensated sums, so thousands of arrivals and an hour of
    /// pouring book no drift (`composition.species` is these over the volume).
    amounts: [Total; MAX_SPECIES],
    /// The part of it that arrived recently and is not yet mixed in (display only).
    plume: Plume,
    /// A colour shown instead of the mix's (set from the species, e.g. by an indicator).
    shown: Option<Vec4>,
    /// The plane `normal · x = offset` under which the held volume lies, and its area.
    level: Level,
    slosh: Slosh,
    /// The liquid's spin about the container's axis, rad/s.
    spin: f64,
    /// The swirl's bend of the surface at the last re-levelling.
    bend: Option<Paraboloid>,
    /// The surface's cross-section last measured for the swirl, and the `up` and volume it was
    /// measured at: a container that has not turned or filled keeps it (it costs a pass over
    /// the cavity's triangles).
    section_at: Option<(Vec3, f64, Section)>,
    /// The surface normal and the volume, bit for bit, that `level` was solved for: a container
    /// whose surface has neither turned nor taken in or poured out liquid keeps its level (a
    /// solve is a pass or more over the cavity's triangles).
    level_at: ([u32; 3], u64),
    pub(crate) outlet: OutletState,
    /// The rim and opening as the outflow measures them (from the cavity: not compared).
    #[serde(skip)]
    rim: Rim,
    /// The liquid's speeds through the opening and the holes, m/s: the draining columns' state.
    drains: Drains,
    /// Its holes ...
    holes: Vec<Hole>,
    /// ... and the outlet each one's stream leaves from.
    pub(crate) hole_outlets: Vec<OutletState>,
    /// Each rim point's head at the start and the end of the step being poured (scratch).
    #[serde(skip)]
    heads: [Vec<f64>; 2],
    /// The least `normal · p` over the rim for the normal (bit for bit) last asked (a cache).
    #[serde(skip)]
    lowest_rim: Option<([u32; 3], f64)>,
    /// The capacity for the world up (bit for bit, container frame) last measured by a pour:
    /// the next step's start is that step's end (a cache).
    #[serde(skip)]
    capacity_at: Option<([u32; 3], f64)>,
    /// The held liquid's last mesh and its key (a cache of `meshing::container_liquid_with`).
    #[serde(skip)]
    pub(crate) held_mesh: MeshCache,
}

/// Equal when every part of the state is equal. Every field is named, so a new one cannot be
/// left out unseen.
impl PartialEq for Container {
    fn eq(&self, other: &Self) -> bool {
        let Self {
            name,
            cavity,
            track,
            pose,
            previous_pose,
            linear_velocity,
            angular_velocity,
            up,
            normal,
            // A cache: the cavity's centroid, a function of `cavity` (compared).
            centroid: _,
            volume,
            composition,
            amounts,
            plume,
            shown,
            level,
            slosh,
            spin,
            bend,
            // A cache: the cross-section last measured for the swirl, and where.
            section_at: _,
            // The normal and volume `level` was solved for: where the next pour's step starts.
            level_at,
            outlet,
            drains,
            holes,
            hole_outlets,
            // A cache: the rim as the outflow measures it, a function of `cavity`.
            rim: _,
            // Scratch: each rim point's head while a step pours.
            heads: _,
            // Caches: the rim's lowest point along a normal and a capacity, functions of
            // `cavity`.
            lowest_rim: _,
            capacity_at: _,
            // A cache: the held liquid's last mesh and its key.
            held_mesh: _,
        } = self;
        *name == other.name
            && *cavity == other.cavity
            && *track == other.track
            && *pose == other.pose
            && *previous_pose == other.previous_pose
            && *linear_velocity == other.linear_velocity
            && *angular_velocity == other.angular_velocity
            && *up == other.up
            && *normal == other.normal
            && *volume == other.volume
            && *composition == other.composition
            && *amounts == other.amounts
            && *plume == other.plume
            && *shown == other.shown
            && *level == other.level
            && *slosh == other.slosh
            && *spin == other.spin
            && *bend == other.bend
            && *level_at == other.level_at
            && *drains == other.drains
            && *holes == other.holes
            && *hole_outlets == other.hole_outlets
            && *outlet == other.outlet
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
        crate::params::concentrations(&params.species)?;
        let pose = Pose::try_new(params.pose.position, params.pose.rotation)?;
        let track = PoseTrack::new(pose, params.track)?;
        let up = pose.vector_in_local(Vec3::Y);
        let level = params.cavity.solid().level_for_volume(up, params.volume);
        let rim = Rim::new(&params.cavity);
        if params.holes.len() > MAX_HOLES {
            return Err(PourError::OutOfRange {
                argument: "holes",
                value: params.holes.len() as f64,
                min: 0.0,
                max: MAX_HOLES as f64,
            });
        }
        let holes = params
            .holes
            .iter()
            .enumerate()
            .map(|(index, h)| {
                h.validated().map_err(|error| PourError::InHole {
                    index,
                    error: Box::new(error),
                })
            })
            .collect::<Result<Vec<_>, _>>()?;
        let container = Self {
            name: params.name,
            track,
            pose,
            previous_pose: pose,
            linear_velocity: Vec3::ZERO,
            angular_velocity: Vec3::ZERO,
            up,
            normal: up,
            centroid: cavity_centre(&params.cavity),
            cavity: params.cavity,
            volume: Total::from(params.volume),
            composition: Composition {
                color: params.color,
                species: params.species,
            },
            amounts: params.species.map(|c| Total::from(c * params.volume)),
            plume: Plume::default(),
            shown: None,
            level,
            slosh: Slosh::default(),
            spin: 0.0,
            bend: None,
            section_at: None,
            level_at: level_key(up, params.volume),
            outlet: OutletState::default(),
            rim,
            drains: Drains::default(),
            hole_outlets: vec![OutletState::default(); holes.len()],
            holes,
            heads: [Vec::new(), Vec::new()],
            lowest_rim: None,
            capacity_at: None,
            held_mesh: MeshCache::default(),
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

    /// The collision mesh of its cavity (shared by every container of that shape).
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
        self.composition.color
    }

    /// Colour and species concentrations of the held liquid: the exact volume-weighted mix of
    /// what came in, which is also what it pours.
    #[must_use]
    pub fn composition(&self) -> &Composition {
        &self.composition
    }

    /// Amount of each species held, by species index (concentration × volume).
    #[must_use]
    pub fn species_amounts(&self) -> Concentrations {
        self.amounts.map(|a| a.value())
    }

    /// The recently arrived liquid not yet mixed in (display only; see
    /// [`plume`](super::plume)).
    #[must_use]
    pub fn plume(&self) -> &Plume {
        &self.plume
    }

    /// The colour set to be shown instead of the mix's, if any.
    #[must_use]
    pub fn shown_color(&self) -> Option<Vec4> {
        self.shown
    }

    pub(crate) fn set_shown_color(&mut self, color: Option<Vec4>) {
        self.shown = color;
    }

    /// The colour the mixed body of the held liquid shows: the shown colour if set, else the
    /// exact mix less the fresh part.
    #[must_use]
    pub fn body_color(&self) -> Vec4 {
        self.shown
            .unwrap_or_else(|| self.plume.body_color(self.volume(), self.composition.color))
    }

    /// The middle of the free surface in the world, m: the cavity's centroid carried along the
    /// surface's normal onto its plane.
    #[must_use]
    pub fn surface_centre_in_world(&self) -> Vec3 {
        let n = self.normal;
        let lift = self.level.offset - f64::from(n.dot(self.centroid));
        let local = if lift.is_finite() {
            self.centroid + n * lift as f32
        } else {
            self.centroid
        };
        self.pose.point_in_world(local)
    }

    /// Mean depth of the held liquid, m: its volume over its surface's area (0 when empty).
    #[must_use]
    pub fn mean_depth(&self) -> f64 {
        let area = self.level.area;
        if area > 0.0 {
            self.volume() / area
        } else {
            0.0
        }
    }

    /// The free surface's plane in the container's frame: `surface_normal() · x = offset`,
    /// under which lies exactly the held volume, and its area.
    #[must_use]
    pub fn level(&self) -> Level {
        self.level
    }

    /// World up in the container's frame.
    #[must_use]
    pub fn up(&self) -> Vec3 {
        self.up
    }

    /// Unit normal of the free surface's plane in the container's frame: [`up`](Self::up)
    /// tilted by the slosh.
    #[must_use]
    pub fn surface_normal(&self) -> Vec3 {
        self.normal
    }

    /// Unit normal of the free surface's plane in the world: straight up when it is still.
    #[must_use]
    pub fn surface_normal_in_world(&self) -> Vec3 {
        self.slosh.normal()
    }

    /// The free surface in the container's frame: the plane of [`level`](Self::level), bent by
    /// the swirl (see [`surface`](super::surface)) when the liquid spins.
    #[must_use]
    pub fn surface(&self) -> Surface {
        Surface {
            swirl: self.bend,
            ..Surface::flat(self.normal, self.level.offset, self.level.area)
        }
    }

    /// Slope of the sloshing surface: the horizontal world vector `s` such that the surface's
    /// normal is `(s_x, 1, s_z)` normalised (see [`slosh`](super::slosh)).
    #[must_use]
    pub fn slosh_slope(&self) -> Vec3 {
        self.slosh.slope()
    }

    /// Rate of change of [`slosh_slope`](Self::slosh_slope), 1/s.
    #[must_use]
    pub fn slosh_slope_rate(&self) -> Vec3 {
        self.slosh.slope_rate()
    }

    /// The liquid's spin about the container's axis (its Y axis), rad/s, right-handed.
    #[must_use]
    pub fn swirl_rate(&self) -> f64 {
        self.spin
    }

    /// Natural frequency of the first sloshing mode of what it holds now, rad/s (0 when empty;
    /// see [`natural_frequency`](super::slosh::natural_frequency)).
    #[must_use]
    pub fn slosh_frequency(&self, gravity: f64) -> f64 {
        let area = self.horizontal_area();
        slosh::natural_frequency(area, self.volume() / area, gravity)
    }

    /// The free surface's area seen from above, m²: its plane's section projected on the
    /// horizontal, so that the slosh's own tilt does not change its frequency (a tilted plane
    /// through a cylinder is an ellipse whose projection is the cylinder's disc).
    fn horizontal_area(&self) -> f64 {
        self.level.area * f64::from(self.normal.dot(self.up))
    }

    /// World height of the free surface's plane where the vertical through the cavity's
    /// centroid meets it, m: the still level when the surface is still (the lowest point of
    /// the cavity when empty).
    #[must_use]
    pub fn level_height(&self) -> f64 {
        let (n, c) = (self.normal.widen(), self.centroid.widen());
        let up = self.up.widen();
        let along = (self.level.offset - n.dot(c)) / n.dot(up);
        f64::from(self.pose.position.y) + up.dot(c) + along
    }

    /// Volume it can hold at its current tilt with its surface still, m³: what lies under the
    /// level plane through the lowest rim point.
    #[must_use]
    pub fn capacity(&self) -> f64 {
        self.cavity.capacity(self.up).0
    }

    /// Centre of mass of the held liquid in the world, m: the centroid of the cavity under the
    /// surface's plane (the swirl's bend, symmetric about the axis, is left out). `None` when
    /// empty.
    #[must_use]
    pub fn center_of_mass(&self) -> Option<Vec3> {
        if self.volume() <= 0.0 {
            return None;
        }
        let solid = self.cavity.solid();
        let local = solid.centroid_below(self.normal, self.level.offset)?;
        Some(self.pose.point_in_world(local))
    }

    /// Mass of the held liquid, kg, at `density` kg/m³.
    #[must_use]
    pub fn mass(&self, density: f64) -> f64 {
        density * self.volume()
    }

    /// The force the held liquid puts on the container, N, world frame, at `density` kg/m³ under
    /// `gravity` (m/s², world): `m (g − a)`, `a` the acceleration of the liquid's centre of mass
    /// over the last step (the container centre's, less the slosh's swing; see
    /// [`slosh`](super::slosh)). At rest it is the liquid's weight.
    #[must_use]
    pub fn liquid_force(&self, density: f64, gravity: Vec3) -> Vec3 {
        let (volume, area) = (self.volume(), self.horizontal_area());
        if !(volume > 0.0 && area > 0.0) {
            return Vec3::ZERO;
        }
        // R²/(4h) of the equivalent cylinder: R² = A/π, h = V/A.
        let arm = area * area / (4.0 * std::f64::consts::PI * volume);
        let a = self.slosh.liquid_acceleration(arm);
        let m = self.mass(density);
        let g = gravity.widen();
        Vec3::new(
            (m * (g.x - a[0])) as f32,
            (m * (g.y - a[1])) as f32,
            (m * (g.z - a[2])) as f32,
        )
    }

    /// The rim in the world, m.
    pub fn rim_in_world(&self) -> impl ExactSizeIterator<Item = Vec3> + '_ {
        self.cavity
            .rim()
            .iter()
            .map(|&p| self.pose.point_in_world(p))
    }

    /// Moves to the track's pose at `time`, the end of a step of `dt` seconds, and lets its
    /// liquid slosh and swirl for that step (under gravity `gravity`, m/s², positive).
    pub(crate) fn move_to(&mut self, time: f64, dt: f64, liquid: &LiquidParams, gravity: f64) {
        self.previous_pose = self.pose;
        self.pose = self.track.pose_at(time);
        let (linear, angular) = self.previous_pose.velocity_to(&self.pose, dt);
        let turned = angular - self.angular_velocity;
        self.linear_velocity = linear;
        self.angular_velocity = angular;
        self.up = self.pose.vector_in_local(Vec3::Y);
        // The centre's chord velocity: the path between two poses is a straight line.
        let from = self.previous_pose.point_in_world(self.centroid).widen();
        let to = self.pose.point_in_world(self.centroid).widen();
        let velocity = [
            (to.x - from.x) / dt,
            (to.y - from.y) / dt,
            (to.z - from.z) / dt,
        ];
        let omega = self.slosh_frequency(gravity);
        // The surface turns with its walls only while the opening faces up and holds the liquid
        // in; a container turned past that pours its liquid out instead.
        let holding = self.rim.normal().dot(self.up).clamp(0.0, 1.0);
        let turned = turned * holding;
        self.slosh.advance(
            velocity,
            [f64::from(turned.x), f64::from(turned.z)],
            dt,
            omega,
            liquid.slosh_damping,
            gravity,
            liquid.slosh,
        );
        self.normal = self.pose.vector_in_local(self.slosh.normal());
        self.spin = if liquid.swirl && self.volume() > 0.0 {
            let axis = self.pose.vector_in_world(Vec3::Y);
            let turning = f64::from(angular.dot(axis));
            surface::spin_up(self.spin, turning, dt, liquid.spin_up_time)
        } else {
            0.0
        };
        if liquid.color_spread {
            let depth = self.mean_depth();
            self.plume
                .mix(dt, liquid.mixing_speed, depth, self.volume());
        } else {
            self.plume = Plume::default();
        }
        self.track.forget_before(time);
    }

    /// Runs `rules` in the held liquid for `dt` seconds; returns the amount of each species
    /// they made (negative: used up), booked here exactly as returned.
    pub(crate) fn react(&mut self, rules: &[Rule], dt: f64) -> Concentrations {
        let volume = self.volume.value();
        if volume <= 0.0 {
            return [0.0; MAX_SPECIES];
        }
        let change = crate::react::change(rules, &self.composition.species, dt);
        let mut made = change.map(|dc| dc * volume);
        for ((amount, c), m) in self
            .amounts
            .iter_mut()
            .zip(&mut self.composition.species)
            .zip(&mut made)
        {
            if *m > 0.0 {
                amount.add(*m);
            } else if *m < 0.0 {
                // Used up: what is taken, never leaving less than nothing (a species used to
                // its end is exactly 0, not a rounding below it).
                *m = -amount.take(-*m);
            } else {
                continue;
            }
            *c = amount.value() / volume;
        }
        made
    }

    /// Takes in `volume` of `liquid` arriving at `at` (world, m); with `spread`, it is fresh
    /// there until it mixes in. It brings no spin: the liquid's angular momentum is shared
    /// with it.
    pub(crate) fn absorb(&mut self, volume: f64, liquid: &Composition, at: Vec3, spread: bool) {
        let before = self.volume.value();
        self.volume.add(volume);
        let after = self.volume.value();
        self.composition = crate::mix::mix(before, &self.composition, volume, liquid).1;
        for ((amount, c), &added) in self
            .amounts
            .iter_mut()
            .zip(&mut self.composition.species)
            .zip(&liquid.species)
        {
            if added != 0.0 {
                amount.add(added * volume);
                *c = if after > 0.0 {
                    amount.value() / after
                } else {
                    0.0
                };
            }
        }
        if spread {
            let entry = self.pose.point_in_local(at);
            self.plume.arrive(before, volume, liquid.color, entry);
        }
        self.spin = if after > 0.0 {
            self.spin * (before / after)
        } else {
            0.0
        };
        if before <= 0.0 {
            self.slosh.rest();
        }
    }

    /// Places the surface over the held volume, and bends it by the swirl.
    fn relevel(&mut self, gravity: f64) {
        let cavity = Arc::clone(&self.cavity);
        self.relevel_along(gravity, &cavity, &mut None);
    }

    /// [`relevel`](Self::relevel), solving along `along`: the cavity (this container's, from
    /// `cavity`) seen along the surface's normal, made here if `None` and kept for the caller's
    /// next solve along the same normal.
    fn relevel_along<'c>(
        &mut self,
        gravity: f64,
        cavity: &'c Cavity,
        along: &mut Option<Cow<'c, Sweep>>,
    ) {
        let volume = self.volume();
        let key = level_key(self.normal, volume);
        if key != self.level_at {
            // The last level carried to this volume: close, unless the surface turned far.
            let solved = f64::from_bits(self.level_at.1);
            let near = self.level.offset + (volume - solved) / self.level.area;
            self.level = self.surface_for(volume, near, cavity, along);
            self.level_at = key;
        }
        self.bend = None;
        let flat = self.surface();
        if !(volume > 0.0 && flat.may_bend(self.spin, gravity, Vec3::Y)) {
            return;
        }
        let section = match self.section_at {
            Some((up, at, section))
                if up.dot(self.up) >= SAME_TURN && (volume - at).abs() <= SAME_FILL * at =>
            {
                // Its centroid carried onto today's plane (the slosh tilts it a little).
                let n = self.normal;
                let off = self.level.offset - f64::from(n.dot(section.centroid));
                Section {
                    centroid: section.centroid + n * off as f32,
                    ..section
                }
            }
            _ => {
                let solid = self.cavity.solid();
                let Some(section) = solid.section(self.normal, self.level.offset) else {
                    return;
                };
                self.section_at = Some((self.up, volume, section));
                section
            }
        };
        self.bend = flat.bend(self.spin, gravity, Vec3::Y, &section);
    }

    /// The free surface holding `volume`, solved along `along` (see
    /// [`relevel_along`](Self::relevel_along)) from the first guess `near` (an offset; where it
    /// is not finite or not inside the cavity, the solve's own). Past a full cavity the surface stands above the
    /// opening as if its walls went on straight up (the heap that a weir then drains): over the
    /// opening's area seen along the surface's normal. That area is never taken below a tenth
    /// of the opening's, so a heap over an opening seen edge-on stands finitely high instead of
    /// without bound (a cavity filled to its top point has a section of area 0 there, which
    /// once put the heap 500 km high and threw its liquid out at 2 km/s).
    fn surface_for<'c>(
        &self,
        volume: f64,
        near: f64,
        cavity: &'c Cavity,
        along: &mut Option<Cow<'c, Sweep>>,
    ) -> Level {
        let solid = cavity.solid();
        let sweep = along.get_or_insert_with(|| solid.sweep(self.normal));
        let mut level = solid.level_along(sweep, volume, Some(near)).0;
        let over = volume - solid.volume();
        if over > 0.0 {
            let seen = f64::from(self.rim.normal().dot(self.normal)).abs().max(0.1);
            level.area = self.rim.area() * seen;
            level.offset += over / level.area;
        }
        level
    }

    /// Its holes, container frame.
    #[must_use]
    pub fn holes(&self) -> &[Hole] {
        &self.holes
    }

    /// Every outlet it pours from: its opening's, then each hole's.
    pub(crate) fn outlets(&self) -> impl Iterator<Item = &OutletState> {
        std::iter::once(&self.outlet).chain(&self.hole_outlets)
    }

    /// Outlet `index` of [`outlets`](Self::outlets).
    pub(crate) fn outlet_mut(&mut self, index: usize) -> Option<&mut OutletState> {
        match index {
            0 => Some(&mut self.outlet),
            i => self.hole_outlets.get_mut(i - 1),
        }
    }
}

/// What `level` was solved for, bit for bit: the surface normal and the volume.
/// The volume centroid of `cavity`, container frame (the origin for a cavity with none).
fn cavity_centre(cavity: &Cavity) -> Vec3 {
    cavity
        .solid()
        .centroid_below(Vec3::Y, f64::INFINITY)
        .unwrap_or(Vec3::ZERO)
}

fn level_key(normal: Vec3, volume: f64) -> ([u32; 3], u64) {
    (normal.to_array().map(f32::to_bits), volume.to_bits())
}
