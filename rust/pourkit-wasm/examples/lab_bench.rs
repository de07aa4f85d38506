//! The native side of the README's wasm-vs-native step figure: the lab scene with its recorded
//! tracks (what `web/lab.js`'s `benchLab` runs in the browser), 600 steps at 60 Hz, the mean
//! step time. `cargo run --release -p pourkit-wasm --example lab_bench [model]`.

use std::sync::Arc;
use std::time::Instant;

use pourkit::glam::DVec3;
use pourkit::{
    Cavity, ContainerParams, FallingModel, OneEuroParams, TapParams, TrackParams, World,
    WorldParams,
};

const STEPS: usize = 600;

/// A track CSV of the package (header `t,x,y,z,qx,qy,qz,qw`) as rows.
fn track(name: &str) -> Vec<[f64; 8]> {
    let path = format!(
        "{}/../../python/pourkit/data/{name}.csv",
        env!("CARGO_MANIFEST_DIR")
    );
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    text.lines()
        .skip(1)
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            let cells: Vec<f64> = l
                .split(',')
                .map(|c| c.trim().parse().expect("a number"))
                .collect();
            std::array::from_fn(|i| cells[i])
        })
        .collect()
}

fn lab(model: FallingModel) -> Result<(World, [pourkit::ContainerId; 2]), pourkit::PourError> {
    let mut world = World::new(WorldParams {
        model,
        ..Default::default()
    })?;
    let tap = TapParams {
        speed: 0.3,
        flow_rate: 30e-6,
        ..Default::default()
    };
    world.add_tap_at(DVec3::new(0.0, 0.35, 0.0), tap)?;
    let filtered = |cavity: Cavity, name: &str| ContainerParams {
        name: name.to_owned(),
        track: TrackParams {
            filter: Some(OneEuroParams::default()),
            ..Default::default()
        },
        ..ContainerParams::new(Arc::new(cavity))
    };
    let cup = filtered(Cavity::cup(0.035, 0.09, 64)?, "cup");
    let cup = world.add_container_at(DVec3::new(0.0, 0.15, 0.0), cup)?;
    let mut beaker = filtered(Cavity::beaker(0.045, 0.1, 0.008, 64)?, "beaker");
    beaker.color = pourkit::glam::Vec4::new(0.9, 0.5, 0.3, 0.5);
    let beaker = world.add_container_at(DVec3::new(0.36, 0.0, 0.0), beaker)?;
    world.feed_container_track(cup, &track("lab_cup"))?;
    world.feed_container_track(beaker, &track("lab_beaker"))?;
    Ok((world, [cup, beaker]))
}

fn main() -> Result<(), pourkit::PourError> {
    let model = match std::env::args().nth(1).as_deref() {
        Some("dense_particles") => FallingModel::DenseParticles,
        _ => FallingModel::KeyParticles,
    };
    let mut best = f64::INFINITY;
    let mut held = [0.0; 2];
    for _ in 0..5 {
        let (mut world, ids) = lab(model)?;
        let start = Instant::now();
        for _ in 0..STEPS {
            world.step(1.0 / 60.0)?;
        }
        best = best.min(start.elapsed().as_secs_f64() * 1e6 / STEPS as f64);
        held = [
            world.container(ids[0])?.volume(),
            world.container(ids[1])?.volume(),
        ];
    }
    println!(
        "{{\"model\": \"{model:?}\", \"steps\": {STEPS}, \"step_us\": {best:.2}, \"cup\": {}, \"beaker\": {}}}",
        held[0], held[1]
    );
    Ok(())
}
