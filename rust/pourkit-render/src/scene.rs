//! What the renderer draws of a [`World`]: the core's one scene ([`pourkit::scene::assemble`]),
//! its ground centred under the camera's target as a table top, each mesh's role drawn as a
//! [`Material`]; and on top of it each tap ([`pourkit::meshing::tap_nozzle`]) and a soft
//! shadow under each container ([`contact_shadow`]).

use pourkit::glam::{Vec2, Vec4};
use pourkit::meshing::tap_nozzle;
use pourkit::scene::{Role, SceneParams, assemble};
use pourkit::{MeshBuffers, World};

use crate::camera::Camera;
use crate::renderer::Material;
use crate::shadow::contact_shadow;

/// The table top's colour, linear RGBA: a pale oak.
pub const TABLE_COLOR: Vec4 = Vec4::new(0.62, 0.5, 0.37, 1.0);
/// The taps' colour, linear RGBA: steel.
pub const TAP_COLOR: Vec4 = Vec4::new(0.62, 0.64, 0.68, 1.0);

/// The scene the renderer draws for `camera`: the core's defaults, the ground centred under
/// the camera's target in the table's colour, dense particles as spheres of diameter
/// `particle_size`, m.
#[must_use]
pub fn scene_params(camera: &Camera, particle_size: f32) -> SceneParams {
    SceneParams {
        ground_centre: Vec2::new(camera.target.x, camera.target.z),
        ground_color: TABLE_COLOR,
        particle_radius: 0.5 * particle_size,
        ..SceneParams::default()
    }
}

/// How each role of the scene is drawn.
#[must_use]
pub fn material(role: Role) -> Material {
    match role {
        Role::Ground => Material::Ground,
        Role::Glass => Material::Glass,
        Role::HeldLiquid | Role::Stream | Role::Droplets => Material::Liquid,
        Role::DenseParticles => Material::Particles,
        Role::Marks => Material::Solid,
    }
}

/// Everything of a world to draw, in world coordinates, with its material: the core's scene
/// ([`assemble`]) with [`scene_params`], then each tap ([`tap_nozzle`], [`TAP_COLOR`]) and
/// the shadow of each container's glass ([`contact_shadow`]). Empty meshes are left out.
///
/// # Errors
/// `particle_size` not finite and positive (what [`SceneParams::validate`] refuses).
///
/// ```
/// use std::sync::Arc;
/// use pourkit::glam::Vec3;
/// use pourkit::{Cavity, ContainerParams, World, WorldParams};
/// use pourkit_render::{Camera, Material, world_meshes};
/// let mut world = World::new(WorldParams::default())?;
/// let mut cup = ContainerParams::new(Arc::new(Cavity::cup(0.04, 0.1, 32)?));
/// cup.volume = 100e-6;
/// world.add_container(cup)?;
/// let camera = Camera { position: Vec3::new(0.0, 0.3, 0.5), target: Vec3::ZERO, up: Vec3::Y,
///                       fov_y_degrees: 45.0, width: 320, height: 240 };
/// let meshes = world_meshes(&world, &camera, 0.004)?;
/// let materials: Vec<Material> = meshes.iter().map(|(_, m)| *m).collect();
/// assert_eq!(
///     materials,
///     [Material::Ground, Material::Glass, Material::Liquid, Material::Shadow]
/// );
/// # Ok::<(), pourkit::PourError>(())
/// ```
pub fn world_meshes(
    world: &World,
    camera: &Camera,
    particle_size: f32,
) -> Result<Vec<(MeshBuffers, Material)>, pourkit::PourError> {
    world_meshes_with(world, &scene_params(camera, particle_size))
}

/// [`world_meshes`] with the scene's parameters given: [`scene_params`] with changes (the
/// graduation marks, the meniscus).
///
/// # Errors
/// What [`assemble`] refuses.
pub fn world_meshes_with(
    world: &World,
    params: &SceneParams,
) -> Result<Vec<(MeshBuffers, Material)>, pourkit::PourError> {
    let scene = assemble(world, params)?;
    let ground = world.ground_height();
    let shadows: Vec<MeshBuffers> = scene
        .iter()
        .filter(|m| m.role == Role::Glass)
        .filter_map(|m| contact_shadow(&m.mesh, ground))
        .collect();
    let mut meshes: Vec<(MeshBuffers, Material)> = scene
        .into_iter()
        .map(|m| (m.mesh, material(m.role)))
        .collect();
    for (_, tap) in world.taps() {
        meshes.push((tap_nozzle(tap, ground, TAP_COLOR), Material::Solid));
    }
    meshes.extend(shadows.into_iter().map(|s| (s, Material::Shadow)));
    Ok(meshes)
}
