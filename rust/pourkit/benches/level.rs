//! Cost of one `Solid::level_for_volume` on a 256-triangle cup (64 segments: bottom fan, side
//! quads, top fan), cold: a new tilted normal on every call, so nothing seen along one normal
//! is reused. Also the cost of one `volume_below` for comparison, and of building the held
//! liquid's mesh (`liquid_body`: clip, surface loops, fine surface at 5 mm) for the same cup.
//!
//! `cargo bench -p pourkit --bench level`

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use pourkit::Cavity;
use pourkit::glam::{Quat, Vec3, Vec4};
use pourkit::meshing::liquid_body;
use rand::{Rng, SeedableRng};
use std::hint::black_box;

/// Normals tilted up to 80° from +Y at random azimuths, and volumes from 5 % to 95 % full.
fn cases(count: usize) -> Vec<(Vec3, f64)> {
    let mut rng = rand_pcg::Pcg64::seed_from_u64(1);
    (0..count)
        .map(|_| {
            let tilt: f32 = rng.random_range(0.0..80f32.to_radians());
            let azimuth: f32 = rng.random_range(0.0..std::f32::consts::TAU);
            let axis = Vec3::new(azimuth.cos(), 0.0, azimuth.sin());
            let fraction: f64 = rng.random_range(0.05..0.95);
            (Quat::from_axis_angle(axis, tilt) * Vec3::Y, fraction)
        })
        .collect()
}

fn level(c: &mut Criterion) {
    let cup = Cavity::cup(0.04, 0.1, 64).expect("valid cup");
    let solid = cup.solid();
    let triangles = solid.triangles().len();
    let cases = cases(1024);
    let mut group = c.benchmark_group("cup_r4cm_h10cm");
    group.bench_function(
        BenchmarkId::new(
            "level_for_volume_new_normal",
            format!("{triangles}_triangles"),
        ),
        |b| {
            let mut i = 0;
            b.iter(|| {
                let (normal, fraction) = cases[i % cases.len()];
                i += 1;
                solid.level_for_volume(black_box(normal), black_box(fraction * solid.volume()))
            });
        },
    );
    group.bench_function(
        BenchmarkId::new("volume_below_new_normal", format!("{triangles}_triangles")),
        |b| {
            let mut i = 0;
            b.iter(|| {
                let (normal, fraction) = cases[i % cases.len()];
                i += 1;
                solid.volume_below(black_box(normal), black_box(0.1 * fraction - 0.02))
            });
        },
    );
    group.finish();
}

/// The liquid body of the cup tilted 30°, half full, with its free surface at 5 mm spacing.
fn liquid(c: &mut Criterion) {
    let cup = Cavity::cup(0.04, 0.1, 64).expect("valid cup");
    let solid = cup.solid();
    let triangles = solid.triangles().len();
    let up = Quat::from_rotation_z(30f32.to_radians()) * Vec3::Y;
    let level = solid.level_for_volume(up, 0.5 * solid.volume());
    let color = Vec4::new(0.2, 0.5, 0.9, 0.6);
    let mut group = c.benchmark_group("cup_r4cm_h10cm");
    group.bench_function(
        BenchmarkId::new(
            "liquid_body_tilt30_half_spacing5mm",
            format!("{triangles}_triangles"),
        ),
        |b| {
            b.iter(|| {
                liquid_body(
                    solid,
                    black_box(up),
                    black_box(level.offset),
                    color,
                    black_box(0.005),
                )
            });
        },
    );
    // The same without interior vertices: what the clip and the loops cost by themselves.
    group.bench_function(
        BenchmarkId::new(
            "liquid_body_tilt30_half_coarse",
            format!("{triangles}_triangles"),
        ),
        |b| {
            b.iter(|| {
                liquid_body(
                    solid,
                    black_box(up),
                    black_box(level.offset),
                    color,
                    black_box(0.0),
                )
            });
        },
    );
    group.finish();
}

criterion_group!(benches, level, liquid);
criterion_main!(benches);
