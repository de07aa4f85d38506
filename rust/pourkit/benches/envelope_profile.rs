//! What meshing the envelope bench's stream (`envelope.rs`: 50 key particles, S = 12, the
//! default parameters, into reused buffers) costs, without criterion, for a profiler: prints
//! the best of five runs of 1000 meshes, per mesh, and the mesh's vertex count. Counted in
//! instructions, the figure does not depend on the machine's load:
//!
//! ```text
//! cargo bench -p pourkit --bench envelope_profile --no-run    # prints the binary's path
//! valgrind --tool=callgrind --toggle-collect='*measured*' BINARY [dense]
//! ```
//!
//! `dense` meshes every ring (`adaptive: false`). `cargo bench -p pourkit --bench
//! envelope_profile -- [dense]` runs it in time.

#[path = "common/envelope_stream.rs"]
mod envelope_stream;
use envelope_stream::stream;

use pourkit::envelope::append_segment_envelope;
use pourkit::{EnvelopeParams, MeshBuffers, StreamPoint};
use std::hint::black_box;

/// Meshes in a run.
const MESHES: usize = 1000;
/// Runs.
const RUNS: usize = 5;

/// The measured meshes (the name callgrind's `--toggle-collect` picks).
#[inline(never)]
fn measured(mesh: &mut MeshBuffers, points: &[StreamPoint], params: &EnvelopeParams) {
    for _ in 0..MESHES {
        mesh.clear();
        append_segment_envelope(mesh, black_box(points), None, black_box(params));
        black_box(&mut *mesh);
    }
}

fn main() {
    let dense = std::env::args().any(|a| a == "dense");
    let params = EnvelopeParams {
        adaptive: !dense,
        ..EnvelopeParams::default()
    };
    let points = stream(true);
    let mut mesh = MeshBuffers::default();
    let mut best = f64::INFINITY;
    for _ in 0..RUNS {
        let t = std::time::Instant::now();
        measured(&mut mesh, &points, &params);
        best = best.min(t.elapsed().as_secs_f64() / MESHES as f64);
    }
    println!(
        "envelope of 50 key particles, S = 12, {}: best {:.2} us a mesh, {} vertices",
        if dense {
            "every ring"
        } else {
            "adaptive rings"
        },
        best * 1e6,
        mesh.positions.len()
    );
}
