//! CPU time a frame of the bench's scene (`benches/render.rs`) costs, all threads together (a
//! software rasteriser's too), from Linux's `/proc/self/stat`: on a machine shared with other
//! work this moves less than the wall time criterion reports. Prints the adapter, the CPU
//! milliseconds a frame over N frames after a first, and the fastest and median wall times;
//! writes the last frame to `out.png` when given.
//!
//! `cargo run --release -p pourkit-render --example frame_cpu -- [N] [out.png]`

use std::time::Instant;

use pourkit::MeshBuffers;
use pourkit_render::Material;

#[path = "../tests/support/bench_scene.rs"]
mod bench_scene;

/// CPU time of this process so far (user and system, all threads), ms, in 10 ms ticks.
fn cpu_ms() -> f64 {
    let stat = std::fs::read_to_string("/proc/self/stat").expect("Linux's /proc");
    // The fields after the command's closing parenthesis; utime and stime are the 12th and
    // 13th of them.
    let rest = &stat[stat.rfind(')').expect("a command name") + 2..];
    let fields: Vec<&str> = rest.split(' ').collect();
    let ticks = |i: usize| fields[i].parse::<f64>().expect("a tick count");
    (ticks(11) + ticks(12)) * 10.0
}

fn main() {
    let mut args = std::env::args().skip(1);
    let frames: usize = args
        .next()
        .map_or(30, |s| s.parse().expect("N, a frame count"));
    let out = args.next();
    let world = bench_scene::scene();
    let camera = bench_scene::camera();
    let mut renderer = bench_scene::renderer();
    let meshes = bench_scene::meshes(&world, &camera);
    let refs: Vec<(&MeshBuffers, Material)> = meshes.iter().map(|(m, k)| (m, *k)).collect();
    let background = bench_scene::BACKGROUND;
    let mut image = renderer
        .render(&camera, &refs, background)
        .expect("a frame");
    let mut times = Vec::with_capacity(frames);
    let start = cpu_ms();
    for _ in 0..frames.max(1) {
        let t = Instant::now();
        image = renderer
            .render(&camera, &refs, background)
            .expect("a frame");
        times.push(t.elapsed().as_secs_f64() * 1e3);
    }
    let cpu = (cpu_ms() - start) / times.len() as f64;
    times.sort_by(f64::total_cmp);
    println!(
        "cpu per frame {cpu:.1} ms; wall: fastest {:.1} ms, median {:.1} ms",
        times[0],
        times[times.len() / 2]
    );
    if let Some(path) = out {
        image
            .save_png(std::path::Path::new(&path))
            .expect("the PNG is written");
    }
}
