//! What is drawn of a [`World`], assembled once for every output: the ground, each
//! container's glass and held liquid, the streams, the splash droplets and the dense
//! particles, as named meshes with their material roles. The renderer (`pourkit-render`) and
//! glTF export (Python, through `World.scene_meshes`) both draw what [`assemble`] returns.

use glam::{Vec2, Vec3, Vec4};

use crate::envelope::{
    EnvelopeParams, billboards, droplet_envelopes, segment_envelopes_into, spheres,
};
use crate::error::{self, PourError};
use crate::handles::SegmentId;
use crate::limits::{self, mesh_vertices};
use crate::mesh::MeshBuffers;
use crate::meshing::{MarkParams, Meniscus, container_liquid_with, glass, graduation_marks};
use crate::world::World;

/// How a mesh of the scene is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Role {
    /// The floor: opaque.
    Ground,
    /// A container's wall: mostly clear.
    Glass,
    /// The liquid a container holds.
    HeldLiquid,
    /// The envelope of one segment of falling liquid.
    Stream,
    /// Every splash droplet, one mesh of closed drops.
    Droplets,
    /// The dense particles of the baseline model, one mesh of small spheres.
    DenseParticles,
    /// A container's graduation marks, on its glass: opaque and dark.
    Marks,
}

impl Role {
    /// The role's name, as Python and glTF material names spell it.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Role::Ground => "ground",
            Role::Glass => "glass",
            Role::HeldLiquid => "held_liquid",
            Role::Stream => "stream",
            Role::Droplets => "droplets",
            Role::DenseParticles => "dense_particles",
            Role::Marks => "marks",
        }
    }
}

/// One mesh of the scene: its node name, how it is drawn and its buffers (world coordinates).
#[derive(Debug, Clone, PartialEq)]
pub struct SceneMesh {
    /// Unique within the scene: `ground`, `<container> glass`, `<container> marks`,
    /// `<container> liquid`, `stream <segment id>`, `droplets`, `particles`.
    pub name: String,
    /// How it is drawn.
    pub role: Role,
    /// The mesh.
    pub mesh: MeshBuffers,
}

/// What to draw and how (validated by [`SceneParams::validate`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SceneParams {
    /// Draw the ground quad. Default true.
    pub ground: bool,
    /// Centre of the ground quad on the ground plane, (x, z) m. Default (0, 0).
    pub ground_centre: Vec2,
    /// Side of the ground quad, m (> 0). Default 4.
    pub ground_size: f32,
    /// Ground colour, linear RGBA in [0, 1]. Default a neutral grey.
    pub ground_color: Vec4,
    /// Draw the containers' glass. Default true.
    pub glass: bool,
    /// Glass wall thickness, m (> 0). Default 0.002.
    pub glass_thickness: f32,
    /// Glass tint, linear RGBA in [0, 1]. Default faintly blue, alpha 0.18.
    pub glass_color: Vec4,
    /// Draw liquid: held bodies, streams, droplets and dense particles. Default true.
    pub liquid: bool,
    /// Edge length of the held liquid's surface triangulation, m (> 0). Default 0.005.
    pub surface_spacing: f32,
    /// Sides and rings of the streams' and droplets' envelopes.
    pub envelope: EnvelopeParams,
    /// Radius of each dense particle's sphere, m (> 0). Default 0.00125.
    pub particle_radius: f32,
    /// Draw each container's graduation marks every this many m³ ([`graduation_marks`] on a
    /// glass of `glass_thickness`, the rest [`MarkParams`]' defaults). Default `None`.
    pub graduations: Option<f64>,
    /// Draw the meniscus at the wall of the held liquid ([`container_liquid_with`]). Default
    /// `None`: the surface flat to the wall.
    pub meniscus: Option<Meniscus>,
}

impl Default for SceneParams {
    fn default() -> Self {
        Self {
            ground: true,
            ground_centre: Vec2::ZERO,
            ground_size: 4.0,
            ground_color: Vec4::new(0.45, 0.45, 0.45, 1.0),
            glass: true,
            glass_thickness: 0.002,
            glass_color: Vec4::new(0.85, 0.92, 1.0, 0.18),
            liquid: true,
            surface_spacing: 0.005,
            envelope: EnvelopeParams::default(),
            particle_radius: 0.00125,
            graduations: None,
            meniscus: None,
        }
    }
}

impl SceneParams {
    /// Checks every field.
    ///
    /// # Errors
    /// A non-finite centre; a size, thickness, spacing, radius or graduation not finite or
    /// outside its [`limits`]; a colour outside [0, 1]; what [`Meniscus::validate`] and
    /// [`EnvelopeParams::validate`] refuse.
    pub fn validate(&self) -> Result<(), PourError> {
        error::finite_vec("ground_centre", &self.ground_centre.to_array())?;
        limits::GROUND_SIZE.check32(self.ground_size)?;
        error::unit_interval("ground_color", &self.ground_color.to_array())?;
        let thickness = self.glass_thickness;
        limits::GLASS_THICKNESS.check32_as("glass_thickness", thickness)?;
        error::unit_interval("glass_color", &self.glass_color.to_array())?;
        limits::SURFACE_SPACING.check32(self.surface_spacing)?;
        let radius = self.particle_radius;
        limits::PARTICLE_SIZE.check32_as("particle_radius", radius)?;
        if let Some(every) = self.graduations {
            limits::GRADUATION.check_as("graduations", every)?;
        }
        if let Some(meniscus) = self.meniscus {
            meniscus.validate()?;
        }
        self.envelope.validate()
    }
}

/// The scene of `world` now: the ground, then for each container its glass, its graduation
/// marks (when asked) and its liquid,
/// then each segment's stream, the droplets and the dense particles. Empty meshes (an empty
/// cup, no particles) are left out.
///
/// # Errors
/// What [`SceneParams::validate`] refuses; `TooLarge` when the streams, the droplets or the
/// dense particles would take more than [`limits::MAX_MESH_VERTICES`] vertices, or the marks
/// more than [`MAX_MARKS`](crate::container::MAX_MARKS) a container.
pub fn assemble(world: &World, params: &SceneParams) -> Result<Vec<SceneMesh>, PourError> {
    params.validate()?;
    if params.liquid {
        check_envelopes(world, &params.envelope)?;
        let spheres = sphere_vertices(1) * world.dense_particle_count() as u64;
        mesh_vertices("vertices of the dense particles' spheres", spheres)?;
    }
    let mut out = Vec::new();
    let mut push = |name: String, role: Role, mesh: MeshBuffers| {
        if !mesh.is_empty() {
            out.push(SceneMesh { name, role, mesh });
        }
    };
    if params.ground {
        let c = params.ground_centre;
        let centre = Vec3::new(c.x, world.ground_height(), c.y);
        let quad = ground_quad(centre, params.ground_size, params.ground_color);
        push("ground".to_owned(), Role::Ground, quad);
    }
    for (_, container) in world.containers() {
        let name = container.name();
        if params.glass {
            let wall = glass(
                container.cavity(),
                params.glass_thickness,
                params.glass_color,
            );
            push(
                format!("{name} glass"),
                Role::Glass,
                wall.transformed(&container.pose()),
            );
        }
        if let Some(every) = params.graduations {
            let marks = MarkParams {
                every,
                glass_thickness: params.glass_thickness,
                ..MarkParams::default()
            };
            let mesh = graduation_marks(container.cavity(), &marks)?;
            push(
                format!("{name} marks"),
                Role::Marks,
                mesh.transformed(&container.pose()),
            );
        }
        if params.liquid {
            let spacing = params.surface_spacing;
            let body = container_liquid_with(container, spacing, params.meniscus);
            push(format!("{name} liquid"), Role::HeldLiquid, body);
        }
    }
    if params.liquid {
        for (id, envelope) in world_envelopes(world, &params.envelope) {
            push(format!("stream {}", id.0), Role::Stream, envelope);
        }
        push(
            "droplets".to_owned(),
            Role::Droplets,
            world_droplets(world, &params.envelope),
        );
        let positions: Vec<Vec3> = world.dense_particle_positions().collect();
        let colors: Vec<Vec4> = world.dense_particle_colors().collect();
        let cloud = spheres(&positions, &colors, params.particle_radius, 1);
        push("particles".to_owned(), Role::DenseParticles, cloud);
    }
    Ok(out)
}

/// A horizontal square of side `size`, m, centred on `centre`, facing up, of `color`.
#[must_use]
pub fn ground_quad(centre: Vec3, size: f32, color: Vec4) -> MeshBuffers {
    let h = 0.5 * size;
    let positions = [(-h, -h), (h, -h), (h, h), (-h, h)]
        .map(|(x, z)| centre + Vec3::new(x, 0.0, z))
        .to_vec();
    MeshBuffers {
        positions,
        normals: vec![Vec3::Y; 4],
        colors: vec![color; 4],
        // Counter-clockwise seen from above (+Y).
        indices: vec![[0, 3, 2], [0, 2, 1]],
    }
}

/// The envelope of every segment of `world`, in [`World::segments`] order, each with its
/// segment's id ([`segment_envelopes`](crate::envelope::segment_envelopes) with the world's velocities and flowing outlets).
#[must_use]
pub fn world_envelopes(world: &World, params: &EnvelopeParams) -> Vec<(SegmentId, MeshBuffers)> {
    let mut meshes = Vec::new();
    world_envelopes_into(world, params, &mut meshes);
    meshes
}

/// [`world_envelopes`] into `meshes` kept from the last frame, their buffers refilled
/// ([`segment_envelopes_into`](crate::envelope::segment_envelopes_into)).
pub fn world_envelopes_into(
    world: &World,
    params: &EnvelopeParams,
    meshes: &mut Vec<(SegmentId, MeshBuffers)>,
) {
    let outlets = world.outlets_for_meshes();
    let velocity = |p: &crate::stream::KeyParticle| world.key_particle_velocity(p);
    segment_envelopes_into(world.segments(), &outlets, velocity, params, meshes);
}

/// Vertices of one icosphere of `subdivisions` (`10·4ˢ + 2`).
fn sphere_vertices(subdivisions: u32) -> u64 {
    10 * 4u64.pow(subdivisions) + 2
}

/// Refuses, before anything is made, envelopes of `world`'s streams or droplets
/// ([`world_envelopes`], [`world_droplets`]) that would take more than
/// [`limits::MAX_MESH_VERTICES`] vertices (a bound: sides × rings of every key particle and cap).
///
/// # Errors
/// What [`EnvelopeParams::validate`] refuses; `TooLarge`.
pub fn check_envelopes(world: &World, params: &EnvelopeParams) -> Result<(), PourError> {
    params.validate()?;
    let (sides, between, caps) = (
        u64::from(params.sides),
        u64::from(params.rings_between) + 1,
        2 * (u64::from(params.cap_rings) + 2),
    );
    let streams: u64 = world
        .segments()
        .iter()
        .map(|s| sides * ((s.particles().len() as u64 + 1) * between + caps) + 2)
        .sum();
    mesh_vertices("vertices of the stream meshes", streams)?;
    let droplets = (sides * (between + caps) + 2) * world.droplets().len() as u64;
    mesh_vertices("vertices of the droplet mesh", droplets)
}

/// The dense particles of `world` as small closed spheres ([`spheres`]) of `radius`, m, in
/// [`limits::PARTICLE_SIZE`], icospheres of `subdivisions` in [`limits::SUBDIVISIONS`].
///
/// # Errors
/// `radius` or `subdivisions` outside their ranges; `TooLarge` when the spheres would take
/// more than [`limits::MAX_MESH_VERTICES`] vertices (checked before anything is made).
pub fn dense_particle_spheres(
    world: &World,
    radius: f32,
    subdivisions: u32,
) -> Result<MeshBuffers, PourError> {
    limits::PARTICLE_SIZE.check32(radius)?;
    limits::SUBDIVISIONS.check_count(subdivisions)?;
    let vertices = sphere_vertices(subdivisions) * world.dense_particle_count() as u64;
    mesh_vertices("vertices of dense_particle_spheres", vertices)?;
    let positions: Vec<Vec3> = world.dense_particle_positions().collect();
    let colors: Vec<Vec4> = world.dense_particle_colors().collect();
    Ok(spheres(&positions, &colors, radius, subdivisions))
}

/// The dense particles of `world` as camera-facing squares ([`billboards`]) of side `size`,
/// m, in [`limits::PARTICLE_SIZE`], facing `camera` (finite).
///
/// # Errors
/// `size` outside its range, a non-finite `camera`; `TooLarge` past
/// [`limits::MAX_MESH_VERTICES`] vertices.
pub fn dense_particle_billboards(
    world: &World,
    camera: Vec3,
    size: f32,
) -> Result<MeshBuffers, PourError> {
    limits::PARTICLE_SIZE.check32_as("size", size)?;
    error::finite_vec("camera", &camera.to_array())?;
    let vertices = 4 * world.dense_particle_count() as u64;
    mesh_vertices("vertices of dense_particle_billboards", vertices)?;
    let positions: Vec<Vec3> = world.dense_particle_positions().collect();
    let colors: Vec<Vec4> = world.dense_particle_colors().collect();
    Ok(billboards(&positions, &colors, camera, size))
}

/// Every splash droplet of `world` ([`World::droplets`]) as one mesh ([`droplet_envelopes`]).
///
/// ```
/// use pourkit::scene::world_droplets;
/// use pourkit::{EnvelopeParams, World, WorldParams};
/// let world = World::new(WorldParams::default())?;
/// assert!(world_droplets(&world, &EnvelopeParams::default()).is_empty());
/// # Ok::<(), pourkit::PourError>(())
/// ```
#[must_use]
pub fn world_droplets(world: &World, params: &EnvelopeParams) -> MeshBuffers {
    let velocity = |p: &crate::stream::KeyParticle| world.key_particle_velocity(p);
    droplet_envelopes(world.droplets(), velocity, params)
}
