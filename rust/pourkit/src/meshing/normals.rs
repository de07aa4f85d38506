//! Vertex normals of a closed mesh by index: the angle-weighted mean of the unit normals of
//! the triangles around each vertex (G. Thürmer & C. A. Wüthrich, "Computing vertex normals
//! from polygonal meshes", JGT 3(1), 1998).

use glam::Vec3;

use crate::container::cavity::{Vec64, narrow};

/// Per vertex, the sum over its triangles of the unit face normal times the triangle's angle
/// at the vertex (Thürmer & Wüthrich 1998). Unnormalised; zero for an unused vertex.
pub(super) fn angle_weighted_normals(points: &[Vec64], triangles: &[[u32; 3]]) -> Vec<Vec64> {
    let mut sums = vec![Vec64::ZERO; points.len()];
    for tri in triangles {
        let p = tri.map(|i| points[i as usize]);
        let n = (p[1] - p[0]).cross(p[2] - p[0]);
        let length = n.length();
        if length.is_nan() || length <= 0.0 {
            continue;
        }
        let unit = n / length;
        for k in 0..3 {
            let (u, v) = (p[(k + 1) % 3] - p[k], p[(k + 2) % 3] - p[k]);
            let angle = u.cross(v).length().atan2(u.dot(v));
            let i = tri[k] as usize;
            sums[i] = sums[i] + unit * angle;
        }
    }
    sums
}

/// Unit f32 normals from sums, with `fallback` where a sum is zero or not finite.
pub(super) fn unit_normals(sums: &[Vec64], fallback: Vec64) -> Vec<Vec3> {
    sums.iter()
        .map(|s| {
            let length = s.length();
            let n = if length > 0.0 && length.is_finite() {
                *s / length
            } else {
                fallback
            };
            narrow(n).normalize_or(Vec3::Y)
        })
        .collect()
}
