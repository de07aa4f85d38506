//! What to draw of a [`World`]: the ground, each container's glass and liquid, the streams and
//! their splash droplets, and the dense particles.

use glam::{Vec3, Vec4};
use pourkit::container::{container_liquid, glass};
use pourkit::envelope::{billboards, world_droplets, world_envelopes};
use pourkit::{EnvelopeParams, MeshBuffers, World};

use crate::camera::Camera;
use crate::renderer::Material;

/// Side of the ground quad, m.
pub const GROUND_SIZE: f32 = 4.0;
/// Ground colour, linear RGBA: a neutral grey.
pub const GROUND_COLOR: Vec4 = Vec4::new(0.45, 0.45, 0.45, 1.0);
/// Glass wall thickness, m.
pub const GLASS_THICKNESS: f32 = 0.002;
/// Glass tint, linear RGBA: faintly blue and mostly clear.
pub const GLASS_TINT: Vec4 = Vec4::new(0.85, 0.92, 1.0, 0.12);
/// Spacing of the held liquid's surface triangulation, m.
pub const SURFACE_SPACING: f32 = 0.005;

/// Everything of a world to draw, in world coordinates.
///
/// - a ground quad ([`Material::Ground`], [`GROUND_SIZE`] wide, centred under the camera's
///   target, at the world's ground height);
/// - each container's glass ([`glass`] of its cavity, [`GLASS_THICKNESS`] thick, tinted
///   [`GLASS_TINT`], moved to its pose) and held liquid ([`container_liquid`]);
/// - each stream segment's envelope ([`world_envelopes`] with default parameters) and the splash
///   droplets as one mesh of closed drops ([`world_droplets`]);
/// - the dense particles as camera-facing squares of side `particle_size`, m ([`billboards`]).
///
/// Empty meshes (an empty cup, no particles) are left out.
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
/// let meshes = world_meshes(&world, &camera, 0.004);
/// let materials: Vec<Material> = meshes.iter().map(|(_, m)| *m).collect();
/// assert_eq!(materials, [Material::Ground, Material::Glass, Material::Liquid]);
/// # Ok::<(), pourkit::PourError>(())
/// ```
#[must_use]
pub fn world_meshes(
    world: &World,
    camera: &Camera,
    particle_size: f32,
) -> Vec<(MeshBuffers, Material)> {
    let mut meshes = vec![(
        ground_quad(
            Vec3::new(
                camera.target.x,
                world.params().ground_height,
                camera.target.z,
            ),
            GROUND_SIZE,
        ),
        Material::Ground,
    )];
    for (_, container) in world.containers() {
        let wall =
            glass(container.cavity(), GLASS_THICKNESS, GLASS_TINT).transformed(&container.pose());
        meshes.push((wall, Material::Glass));
        meshes.push((
            container_liquid(container, SURFACE_SPACING),
            Material::Liquid,
        ));
    }
    for (_, envelope) in world_envelopes(world, &EnvelopeParams::default()) {
        meshes.push((envelope, Material::Liquid));
    }
    meshes.push((
        world_droplets(world, &EnvelopeParams::default()),
        Material::Liquid,
    ));
    let positions: Vec<Vec3> = world.dense_particle_positions().collect();
    let colors: Vec<Vec4> = world.dense_particle_colors().collect();
    meshes.push((
        billboards(&positions, &colors, camera.position, particle_size),
        Material::Particles,
    ));
    meshes.retain(|(mesh, _)| !mesh.is_empty());
    meshes
}

/// A horizontal square of side `size`, m, centred on `centre`, facing up, [`GROUND_COLOR`].
#[must_use]
pub fn ground_quad(centre: Vec3, size: f32) -> MeshBuffers {
    let h = 0.5 * size;
    let positions = [(-h, -h), (h, -h), (h, h), (-h, h)]
        .map(|(x, z)| centre + Vec3::new(x, 0.0, z))
        .to_vec();
    MeshBuffers {
        positions,
        normals: vec![Vec3::Y; 4],
        colors: vec![GROUND_COLOR; 4],
        // Counter-clockwise seen from above (+Y).
        indices: vec![[0, 3, 2], [0, 2, 1]],
    }
}
