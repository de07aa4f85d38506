//! Cost of one 1280×720 frame of a small scene: a cup holding 250 mL of liquid, a tap's stream
//! falling into it, the ground. `render` is [`Renderer::render`] alone, frame after frame on
//! one renderer as a user renders a sequence (upload, draw, read-back), with the adapter's
//! default multisampling (none on a software adapter, 4× on a GPU); `render_multisampled` the
//! same with 4× multisampling; `first_frame` a new renderer and its first frame (opening the
//! device, building the pipelines, the driver compiling its shaders on first use);
//! `world_meshes` is building the meshes from the world. `lab/render` is a sequence's frame of
//! the lab-like scene of `tests/reference.rs` (a tap pouring into a tilted cup, splashes, a
//! beaker, 60 dense-particle spheres; 11 meshes, 10774 triangles) at 1280×720.
//! The adapter (lavapipe on the CPU, or a GPU) is printed first: quote it with every figure.
//!
//! `cargo bench -p pourkit-render`

use std::hint::black_box;
use std::sync::Arc;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use pourkit::glam::{Vec3, Vec4};
use pourkit::{Cavity, ContainerParams, MeshBuffers, TapParams, World, WorldParams};
use pourkit_render::{Camera, Material, Renderer, world_meshes};

/// A tap 30 cm above a cup of 250 mL, stepped for a third of a second so the stream has landed.
fn scene() -> World {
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

fn render_720p(c: &mut Criterion) {
    let world = scene();
    let camera = Camera {
        position: Vec3::new(0.0, 0.3, 0.4),
        target: Vec3::new(0.0, 0.1, 0.0),
        up: Vec3::Y,
        fov_y_degrees: 40.0,
        width: 1280,
        height: 720,
    };
    let mut renderer = Renderer::new().expect("an adapter (install mesa-vulkan-drivers)");
    println!("adapter: {}", renderer.adapter_description());
    let meshes = world_meshes(&world, &camera, 0.004).expect("a valid particle size");
    let refs: Vec<(&MeshBuffers, Material)> = meshes.iter().map(|(m, k)| (m, *k)).collect();
    let triangles: usize = meshes.iter().map(|(m, _)| m.indices.len()).sum();
    println!("scene: {} meshes, {triangles} triangles", meshes.len());
    let background = [0.8, 0.85, 0.9, 1.0];

    let mut group = c.benchmark_group("frame_1280x720");
    group.sample_size(20);
    group.measurement_time(Duration::from_secs(10));
    let mut multisampled = Renderer::with_multisampling(true).expect("an adapter");
    for (name, renderer) in [
        ("render", &mut renderer),
        ("render_multisampled", &mut multisampled),
    ] {
        group.bench_function(name, |b| {
            b.iter(|| {
                renderer
                    .render(black_box(&camera), black_box(&refs), background)
                    .expect("the frame renders")
            });
        });
    }
    group.sample_size(10);
    group.bench_function("first_frame", |b| {
        b.iter(|| {
            Renderer::new()
                .expect("an adapter")
                .render(black_box(&camera), black_box(&refs), background)
                .expect("the frame renders")
        });
    });
    group.sample_size(20);
    group.bench_function("world_meshes", |b| {
        b.iter(|| world_meshes(black_box(&world), black_box(&camera), 0.004));
    });
    group.finish();
}

#[path = "../tests/support/reference_scene.rs"]
mod reference_scene;

fn render_lab_720p(c: &mut Criterion) {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/lab_meshes.bin.gz");
    let meshes = reference_scene::decode_gz(&std::fs::read(path).expect("the lab's meshes"));
    let refs: Vec<(&MeshBuffers, Material)> = meshes.iter().map(|(m, k)| (m, *k)).collect();
    let camera = Camera {
        width: 1280,
        height: 720,
        ..reference_scene::camera()
    };
    let mut renderer = Renderer::new().expect("an adapter (install mesa-vulkan-drivers)");
    let mut group = c.benchmark_group("lab_1280x720");
    group.sample_size(20);
    group.measurement_time(Duration::from_secs(10));
    group.bench_function("render", |b| {
        b.iter(|| {
            renderer
                .render(
                    black_box(&camera),
                    black_box(&refs),
                    reference_scene::BACKGROUND,
                )
                .expect("the frame renders")
        });
    });
    group.finish();
}

criterion_group!(benches, render_720p, render_lab_720p);
criterion_main!(benches);
