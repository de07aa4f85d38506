//! Writes the reference scene of `tests/reference.rs`: a lab-like world's meshes
//! (`lab_meshes.bin.gz`) and, drawn by this build's renderer, the picture of them
//! (`lab_reference.png`), into the folder given (default `rust/pourkit-render/tests/data`).
//!
//! The committed files were made by the renderer before the frame was made cheaper (commit
//! 94e2a40): `cargo run -p pourkit-render --example make_reference`. The meshes are saved, not
//! rebuilt by the test, so that the test checks the renderer alone, whatever the core's meshing
//! does later.

use std::path::PathBuf;
use std::sync::Arc;

use pourkit::envelope::spheres;
use pourkit::glam::{Quat, Vec3, Vec4};
use pourkit::{Cavity, ContainerParams, MeshBuffers, Pose, TapParams, World, WorldParams};
use pourkit_render::{Material, Renderer, world_meshes};

#[path = "../tests/support/reference_scene.rs"]
mod reference_scene;
use reference_scene::{BACKGROUND, camera, encode_gz};

/// A tap 35 cm up pouring into a cup held under it, a beaker of coloured liquid beside it,
/// stepped 1.2 s (the stream has landed and splashed); a cloud of 60 dense-particle spheres
/// falling beside the stream.
fn lab() -> World {
    let mut world = World::new(WorldParams {
        seed: 11,
        ..WorldParams::default()
    })
    .expect("default parameters are valid");
    world
        .add_tap(TapParams {
            position: Vec3::new(0.0, 0.35, 0.0),
            speed: 0.3,
            color: Vec4::new(0.1, 0.4, 0.9, 0.6),
            ..TapParams::default()
        })
        .expect("a valid tap");
    let cup = ContainerParams {
        pose: Pose::try_new(Vec3::new(0.02, 0.12, 0.0), Quat::from_rotation_z(-0.15))
            .expect("a pose"),
        ..ContainerParams::new(Arc::new(Cavity::cup(0.035, 0.09, 48).expect("a cup")))
    };
    world.add_container(cup).expect("a valid cup");
    let beaker = ContainerParams {
        pose: Pose::try_new(Vec3::new(0.36, 0.0, 0.0), Quat::IDENTITY).expect("a pose"),
        volume: 120e-6,
        color: Vec4::new(0.9, 0.2, 0.1, 0.6),
        ..ContainerParams::new(Arc::new(
            Cavity::beaker(0.045, 0.1, 0.008, 48).expect("a beaker"),
        ))
    };
    world.add_container(beaker).expect("a valid beaker");
    for _ in 0..72 {
        world.step(1.0 / 60.0).expect("the step succeeds");
    }
    world
}

fn main() {
    let folder = std::env::args().nth(1).map_or_else(
        || PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data"),
        PathBuf::from,
    );
    let camera = camera();
    let world = lab();
    let mut meshes = world_meshes(&world, &camera, 0.0025).expect("a valid particle size");
    // Dense particles: a falling cloud beside the stream, as the dense model's scene has.
    let centres: Vec<Vec3> = (0..60)
        .map(|i| {
            let t = i as f32;
            Vec3::new(
                0.16 + 0.03 * (t * 0.37).sin(),
                0.05 + 0.25 * (t / 60.0),
                0.04 * (t * 0.73).cos(),
            )
        })
        .collect();
    let colors: Vec<Vec4> = (0..60)
        .map(|i| Vec4::new(0.2, 0.5, 0.3 + 0.6 * (i as f32 / 60.0), 0.8))
        .collect();
    meshes.push((spheres(&centres, &colors, 0.00125, 1), Material::Particles));
    let triangles: usize = meshes.iter().map(|(m, _)| m.indices.len()).sum();
    let refs: Vec<(&MeshBuffers, Material)> = meshes.iter().map(|(m, k)| (m, *k)).collect();
    let mut renderer = Renderer::new().expect("an adapter");
    let image = renderer
        .render(&camera, &refs, BACKGROUND)
        .expect("the frame renders");
    std::fs::write(folder.join("lab_meshes.bin.gz"), encode_gz(&refs))
        .expect("the meshes are written");
    image
        .save_png(&folder.join("lab_reference.png"))
        .expect("the picture is written");
    println!(
        "{} meshes, {triangles} triangles, drawn on {} into {}",
        meshes.len(),
        renderer.adapter_description(),
        folder.display()
    );
}
