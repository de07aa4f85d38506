//! Cost of meshing one segment's envelope: a 50-key-particle stream at S = 12, along a smooth
//! curve (4 rings between key particles) and as straight tube segments (the seed's look).
//! `continuous` is the stream as a world hands it over (each point with its flux and emission
//! time: Hermite centre line over emission time, continuity radius, one volume scale per
//! segment); `lumped` the same points without flux (the seed's rule: Catmull-Rom centre line,
//! each key particle's radius from its volume), so one run compares the two models.
//! `fresh` allocates the mesh each time (`segment_envelope`); `reused` appends into buffers kept
//! from the last iteration (`append_segment_envelope`), as a renderer would from frame to frame.
//! The gap between the two is the allocator handing ~200 kB back to the kernel and faulting it
//! in again: it varies with what else runs on the machine (and, but for the large block freed
//! before the first case, with which case runs first).
//!
//! `cargo bench -p pourkit --bench envelope`

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use pourkit::envelope::{append_segment_envelope, segment_envelope};
use pourkit::{EnvelopeParams, MeshBuffers};
use std::hint::black_box;

#[path = "common/envelope_stream.rs"]
mod envelope_stream;
use envelope_stream::stream;

fn envelope_50(c: &mut Criterion) {
    // glibc raises its trim threshold only once a large (mmapped) block is freed, which
    // criterion's own analysis does after the first benchmark: without this, whichever `fresh`
    // case runs first hands its heap back to the kernel every iteration and measures ~2.5x
    // slower than the same case run second.
    drop(black_box(vec![0_u8; 8 << 20]));
    let mut group = c.benchmark_group("envelope_50_key_particles_S12");
    group.throughput(Throughput::Elements(50));
    for rings_between in [4, 0] {
        let params = EnvelopeParams {
            rings_between,
            ..EnvelopeParams::default()
        };
        for (model, points) in [("continuous", stream(true)), ("lumped", stream(false))] {
            let vertices = segment_envelope(&points, None, &params).positions.len();
            let case = format!("rings_between_{rings_between}_{vertices}_vertices");
            group.bench_function(BenchmarkId::new(format!("{model}_fresh"), &case), |b| {
                b.iter(|| segment_envelope(black_box(&points), None, black_box(&params)));
            });
            let mut mesh = MeshBuffers::default();
            group.bench_function(BenchmarkId::new(format!("{model}_reused"), &case), |b| {
                b.iter(|| {
                    mesh.clear();
                    append_segment_envelope(
                        &mut mesh,
                        black_box(&points),
                        None,
                        black_box(&params),
                    );
                    black_box(&mesh);
                });
            });
        }
    }
    group.finish();
}

criterion_group!(benches, envelope_50);
criterion_main!(benches);
