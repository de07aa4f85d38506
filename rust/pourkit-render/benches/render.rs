//! Cost of one 1280×720 frame of a small scene: a cup holding 250 mL of liquid, a tap's stream
//! falling into it, the ground. `render` is [`Renderer::render`] alone, frame after frame on
//! one renderer as a user renders a sequence (upload, draw, read-back), with the adapter's
//! default multisampling (none on a software adapter, 4× on a GPU); `render_multisampled` the
//! same with 4× multisampling; `first_frame` a new renderer and its first frame (opening the
//! device, building the pipelines, the driver compiling its shaders on first use);
//! `world_meshes` is building the meshes from the world. `lab_1280x720/render` is a sequence's frame of
//! the lab-like scene of `tests/reference.rs` (a tap pouring into a tilted cup, splashes, a
//! beaker, 60 dense-particle spheres; 11 meshes, 10774 triangles) at 1280×720.
//! The adapter (lavapipe on the CPU, or a GPU) is printed first: quote it with every figure.
//!
//! `cargo bench -p pourkit-render`

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use pourkit::MeshBuffers;
use pourkit_render::{Camera, Material, Renderer, world_meshes};

#[path = "../tests/support/bench_scene.rs"]
mod bench_scene;

fn render_720p(c: &mut Criterion) {
    let world = bench_scene::scene();
    let camera = bench_scene::camera();
    let mut renderer = bench_scene::renderer();
    let meshes = bench_scene::meshes(&world, &camera);
    let refs: Vec<(&MeshBuffers, Material)> = meshes.iter().map(|(m, k)| (m, *k)).collect();
    let triangles: usize = meshes.iter().map(|(m, _)| m.indices.len()).sum();
    println!("scene: {} meshes, {triangles} triangles", meshes.len());
    let background = bench_scene::BACKGROUND;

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
