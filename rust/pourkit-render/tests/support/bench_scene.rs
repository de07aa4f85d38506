//! The scene and camera of the render bench (`benches/render.rs`), shared with
//! `examples/frame_cpu.rs`.

use std::sync::Arc;

use pourkit::MeshBuffers;
use pourkit::glam::{Vec3, Vec4};
use pourkit::{Cavity, ContainerParams, TapParams, World, WorldParams};
use pourkit_render::{Camera, Material, Renderer, world_meshes};

/// The background, linear RGBA.
pub const BACKGROUND: [f32; 4] = [0.8, 0.85, 0.9, 1.0];

/// A tap 30 cm above a cup of 250 mL, stepped for a third of a second so the stream has landed.
pub fn scene() -> World {
    let color = Vec4::new(0.1, 0.4, 0.9, 0.6);
    let mut world = World::new(WorldParams::default()).expect("default parameters are valid");
    world
        .add_tap(TapParams {
            position: Vec3::new(0.0, 0.3, 0.0),
            color,
            ..Default::default()
        })
        .expect("a valid tap");
    let cavity = Arc::new(Cavity::cup(0.04, 0.1, 64).expect("a valid cup"));
    let mut cup = ContainerParams::new(cavity);
    cup.volume = 250e-6;
    cup.color = color;
    world.add_container(cup).expect("a valid container");
    for _ in 0..20 {
        world.step(1.0 / 60.0).expect("the step succeeds");
    }
    world
}

/// 1280×720, 40 cm in front of the cup and 30 cm up, looking at its middle.
pub fn camera() -> Camera {
    Camera {
        position: Vec3::new(0.0, 0.3, 0.4),
        target: Vec3::new(0.0, 0.1, 0.0),
        up: Vec3::Y,
        fov_y_degrees: 40.0,
        width: 1280,
        height: 720,
    }
}

/// What the renderer draws of [`scene`] seen by `camera`, dense particles 4 mm across.
pub fn meshes(world: &World, camera: &Camera) -> Vec<(MeshBuffers, Material)> {
    world_meshes(world, camera, 0.004).expect("a valid particle size")
}

/// A renderer with the adapter's defaults, its adapter printed (quote it with every figure).
pub fn renderer() -> Renderer {
    let renderer = Renderer::new().expect("an adapter (install mesa-vulkan-drivers)");
    println!("adapter: {}", renderer.adapter_description());
    renderer
}
