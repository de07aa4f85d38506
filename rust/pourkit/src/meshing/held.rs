//! The held liquid as drawn frame after frame: each container keeps its last mesh
//! ([`MeshCache`](crate::mesh_cache::MeshCache)) under the bits of everything that shaped it,
//! so a frame in which its surface has not moved (a cup standing still, a second caller in the
//! same frame) gets that mesh back instead of a new clipping and triangulation.
//!
//! What shapes [`fresh_container_liquid`]'s mesh, and so goes into the key: the pose, the free
//! surface (its plane's normal, offset and area, the swirl's paraboloid), the body colour and
//! the held volume, the plume (the fresh liquid's volume, colour, entry and radius), the
//! surface spacing and the meniscus. The cavity is fixed for a container's life. Each part is
//! destructured in full, so a field added to one of them cannot be left out of the key unseen.

use glam::{Quat, Vec3};

use super::liquid::fresh_container_liquid;
use super::meniscus::Meniscus;
use crate::container::Container;
use crate::container::plume::Plume;
use crate::container::surface::{Paraboloid, Surface};
use crate::mesh_cache::CachedMesh;
use crate::pose::Pose;

/// The liquid held by `container` as [`container_liquid_with`](super::container_liquid_with)
/// draws it, shared with the container's cache, and the build's generation: the same mesh
/// (and generation) as the last call's when nothing that shapes it has changed since, else a
/// fresh build that takes its place. Memory: one mesh per container.
///
/// ```
/// use std::sync::Arc;
/// use pourkit::meshing::held_liquid;
/// use pourkit::{Cavity, ContainerParams, World, WorldParams};
/// let mut world = World::new(WorldParams::default())?;
/// let mut params = ContainerParams::new(Arc::new(Cavity::cup(0.04, 0.1, 64)?));
/// params.volume = 150e-6;
/// let id = world.add_container(params)?;
/// let first = held_liquid(world.container(id)?, 0.005, None);
/// let again = held_liquid(world.container(id)?, 0.005, None);
/// assert!(Arc::ptr_eq(&first.mesh, &again.mesh));
/// assert_eq!(first.generation, again.generation);
/// # Ok::<(), pourkit::PourError>(())
/// ```
#[must_use]
pub fn held_liquid(
    container: &Container,
    surface_spacing: f32,
    meniscus: Option<Meniscus>,
) -> CachedMesh {
    let key = key(container, surface_spacing, meniscus);
    container.held_mesh.get_or_build(&key, || {
        fresh_container_liquid(container, surface_spacing, meniscus)
    })
}

/// The bits of everything that shapes the mesh (see the module's notes).
fn key(container: &Container, surface_spacing: f32, meniscus: Option<Meniscus>) -> Vec<u64> {
    let mut key = Vec::with_capacity(40);
    let mut f32s = |v: &[f32]| key.extend(v.iter().map(|x| u64::from(x.to_bits())));
    let Pose { position, rotation } = container.pose();
    f32s(&position.to_array());
    f32s(&Quat::to_array(&rotation));
    let Surface {
        normal,
        offset,
        area,
        swirl,
    } = container.surface();
    f32s(&normal.to_array());
    f32s(&container.body_color().to_array());
    f32s(&[surface_spacing]);
    let Plume {
        volume: fresh,
        color,
        entry,
        radius,
    } = *container.plume();
    f32s(&color.to_array());
    f32s(&entry.to_array());
    let swirl = swirl.map(
        |Paraboloid {
             centre,
             curvature,
             mean_square_radius,
         }| (centre, curvature, mean_square_radius),
    );
    let (centre, curvature, mean_square_radius) = swirl.unwrap_or((Vec3::ZERO, 0.0, 0.0));
    f32s(&centre.to_array());
    let meniscus = meniscus.map(
        |Meniscus {
             capillary_length,
             contact_angle,
         }| [capillary_length, contact_angle],
    );
    let f64s = [
        offset,
        area,
        container.volume(),
        fresh,
        radius,
        curvature,
        mean_square_radius,
    ];
    key.extend(f64s.iter().map(|x| x.to_bits()));
    key.extend(meniscus.unwrap_or([f64::NAN; 2]).map(f64::to_bits));
    key.push(u64::from(swirl.is_some()) | u64::from(meniscus.is_some()) << 1);
    key
}

#[cfg(test)]
mod tests {
    use std::sync::Arc;

    use glam::{Quat, Vec3, Vec4};

    use super::*;
    use crate::container::{Cavity, ContainerParams};
    use crate::mix::Composition;
    use crate::params::{LiquidParams, TapParams, WorldParams};
    use crate::world::World;
    use crate::{ContainerId, MeshBuffers};

    const SPACING: f32 = 0.005;

    fn cup_world() -> (World, ContainerId) {
        let params = WorldParams {
            liquid: LiquidParams {
                spin_up_time: 0.5,
                ..LiquidParams::default()
            },
            ..WorldParams::default()
        };
        let mut world = World::new(params).expect("world");
        let mut cup = ContainerParams::new(Arc::new(Cavity::cup(0.04, 0.1, 64).expect("cup")));
        cup.pose = Pose::try_new(Vec3::new(0.0, 0.5, 0.0), Quat::IDENTITY).expect("pose");
        cup.volume = 150e-6;
        let id = world.add_container(cup).expect("container");
        (world, id)
    }

    /// The mesh now, checked against a fresh build; and asked again, the same mesh.
    fn checked(world: &World, id: ContainerId, meniscus: Option<Meniscus>) -> CachedMesh {
        let c = world.container(id).expect("cup");
        let held = held_liquid(c, SPACING, meniscus);
        assert_eq!(*held.mesh, fresh_container_liquid(c, SPACING, meniscus));
        let again = held_liquid(c, SPACING, meniscus);
        assert!(Arc::ptr_eq(&held.mesh, &again.mesh));
        assert_eq!(held.generation, again.generation);
        held
    }

    fn fresh(world: &World, id: ContainerId, spacing: f32, m: Option<Meniscus>) -> MeshBuffers {
        fresh_container_liquid(world.container(id).expect("cup"), spacing, m)
    }

    #[test]
    fn each_change_gives_a_new_mesh_equal_to_a_fresh_build() {
        let (mut world, id) = cup_world();
        let first = checked(&world, id, None);
        let mut last = first.clone();
        let changed = |world: &World, meniscus: Option<Meniscus>, last: &mut CachedMesh| {
            let now = checked(world, id, meniscus);
            assert!(now.generation > last.generation);
            assert_ne!(*now.mesh, *last.mesh);
            *last = now;
        };
        // Pose: tipped during the step (the surface stays level in the world).
        let tipped = Quat::from_rotation_z(0.3);
        let position = Vec3::new(0.0, 0.5, 0.0);
        world
            .set_container_pose(id, position, tipped)
            .expect("pose");
        world.step(1.0 / 60.0).expect("step");
        changed(&world, None, &mut last);
        // Volume, between steps.
        let water = Composition {
            color: Vec4::new(0.2, 0.4, 0.9, 0.6),
            ..Composition::default()
        };
        world.add_liquid(id, 20e-6, &water).expect("add");
        changed(&world, None, &mut last);
        // Slosh alone: a step with the cup pushed sideways sets the surface rocking, and the
        // next, the cup held where it is, moves only the surface.
        let pushed = position + Vec3::new(0.01, 0.0, 0.0);
        world.set_container_pose(id, pushed, tipped).expect("pose");
        world.step(1.0 / 60.0).expect("step");
        changed(&world, None, &mut last);
        let (pose, slope) = {
            let c = world.container(id).expect("cup");
            (c.pose(), c.slosh_slope())
        };
        world.step(1.0 / 60.0).expect("step");
        let c = world.container(id).expect("cup");
        assert_eq!(c.pose(), pose);
        assert_ne!(c.slosh_slope(), slope);
        changed(&world, None, &mut last);
        // Options: the meniscus, the spacing; and back.
        changed(&world, Some(Meniscus::default()), &mut last);
        let c = world.container(id).expect("cup");
        let coarse = held_liquid(c, 2.0 * SPACING, None);
        assert_eq!(*coarse.mesh, fresh(&world, id, 2.0 * SPACING, None));
        assert_ne!(*coarse.mesh, *last.mesh);
        changed(&world, None, &mut last);
        // One mesh kept per container: the earlier ones are held by this test alone.
        assert_eq!(Arc::strong_count(&first.mesh), 1);
        assert_eq!(Arc::strong_count(&coarse.mesh), 1);
    }

    #[test]
    fn a_moving_filling_swirling_cup_matches_a_fresh_build_every_frame() {
        let (mut world, id) = cup_world();
        let tap = TapParams {
            position: Vec3::new(0.0, 0.75, 0.0),
            ..TapParams::default()
        };
        world.add_tap(tap).expect("tap");
        let at = Vec3::new(0.0, 0.5, 0.0);
        let dt = 1.0 / 60.0;
        let (mut swirled, mut builds, mut generation) = (false, 0, 0);
        for frame in 0..150 {
            let t = world.time() + dt;
            if frame < 90 {
                let spin = Quat::from_rotation_y((7.0 * (t - 1.0 + (-t).exp())) as f32);
                let tip = Quat::from_rotation_z((0.2 * t) as f32);
                let x = (0.02 * (9.0 * t).sin()) as f32;
                let pose = at + Vec3::new(x, 0.0, 0.0);
                world
                    .set_container_pose(id, pose, tip * spin)
                    .expect("pose");
            }
            world.step(dt).expect("step");
            let held = checked(&world, id, None);
            swirled |= world.container(id).expect("cup").surface().swirl.is_some();
            builds += usize::from(held.generation != generation);
            generation = held.generation;
        }
        assert!(swirled, "the test should reach a swirling surface");
        assert!(
            builds > 90,
            "a moving cup's mesh is built every frame ({builds})"
        );
        // Saved and loaded, the cache starts empty and builds the same mesh.
        let loaded = World::load(&world.save()).expect("load");
        let c = loaded.container(id).expect("cup");
        assert_eq!(
            *held_liquid(c, SPACING, None).mesh,
            fresh(&world, id, SPACING, None)
        );
    }
}
