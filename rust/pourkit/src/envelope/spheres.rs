//! Dense particles as small closed spheres: geodesic icospheres (an icosahedron whose faces are
//! split in four, `subdivisions` times, with the new vertices pushed onto the sphere).

use std::collections::HashMap;

use glam::{Vec3, Vec4};

use super::MeshBuffers;

/// Most subdivisions: 20 · 4⁶ = 81 920 triangles per sphere is already far past what a dense
/// particle needs.
const MAX_SUBDIVISIONS: u32 = 6;

/// Dense particles as small closed spheres (icosahedron subdivided `subdivisions` times, at most
/// 6) of `radius`.
///
/// Each sphere's vertices sit slightly outside `radius` (by 1 % at 2 subdivisions) so that the
/// mesh encloses exactly `4/3 π radius³`: a dense particle stands for a volume, and the drawn
/// volume should be it. Each sphere is closed and outward, with the sphere's own normals; a
/// missing colour (shorter `colors`) is white. A negative or non-finite radius counts as 0.
///
/// ```
/// use pourkit::envelope::spheres;
/// use pourkit::glam::{Vec3, Vec4};
/// let mesh = spheres(&[Vec3::ZERO], &[Vec4::ONE], 0.01, 2);
/// assert!(mesh.is_closed());
/// let sphere = 4.0 / 3.0 * std::f64::consts::PI * 1e-6;
/// assert!((mesh.enclosed_volume() / sphere - 1.0).abs() < 1e-3);
/// ```
#[must_use]
pub fn spheres(positions: &[Vec3], colors: &[Vec4], radius: f32, subdivisions: u32) -> MeshBuffers {
    let (unit, triangles) = icosphere(subdivisions.min(MAX_SUBDIVISIONS));
    let radius = if radius.is_finite() {
        radius.max(0.0)
    } else {
        0.0
    };
    let scale = radius * volume_scale(&unit, &triangles);
    let mut mesh = MeshBuffers::with_capacity(
        unit.len() * positions.len(),
        triangles.len() * positions.len(),
    );
    for (i, &p) in positions.iter().enumerate() {
        let color = colors.get(i).copied().unwrap_or(Vec4::ONE);
        let base = mesh.positions.len() as u32;
        for &v in &unit {
            mesh.positions.push(p + v * scale);
            mesh.normals.push(v);
            mesh.colors.push(color);
        }
        mesh.indices
            .extend(triangles.iter().map(|t| t.map(|j| base + j)));
    }
    mesh
}

/// The factor that makes the unit icosphere enclose the unit sphere's volume, 4π/3.
fn volume_scale(vertices: &[Vec3], triangles: &[[u32; 3]]) -> f32 {
    let six_volume: f64 = triangles
        .iter()
        .map(|t| {
            let [a, b, c] = t.map(|j| vertices[j as usize]);
            f64::from(a.dot(b.cross(c)))
        })
        .sum();
    let ratio = 4.0 / 3.0 * core::f64::consts::PI / (six_volume / 6.0);
    ratio.cbrt() as f32
}

/// Unit icosphere: vertices on the unit sphere, triangles counter-clockwise from outside,
/// vertices shared along every edge (so it is closed by index).
fn icosphere(subdivisions: u32) -> (Vec<Vec3>, Vec<[u32; 3]>) {
    let phi = (1.0 + 5.0_f32.sqrt()) / 2.0;
    let mut vertices: Vec<Vec3> = [
        (-1.0, phi, 0.0),
        (1.0, phi, 0.0),
        (-1.0, -phi, 0.0),
        (1.0, -phi, 0.0),
        (0.0, -1.0, phi),
        (0.0, 1.0, phi),
        (0.0, -1.0, -phi),
        (0.0, 1.0, -phi),
        (phi, 0.0, -1.0),
        (phi, 0.0, 1.0),
        (-phi, 0.0, -1.0),
        (-phi, 0.0, 1.0),
    ]
    .iter()
    .map(|&(x, y, z)| Vec3::new(x, y, z).normalize())
    .collect();
    let mut triangles: Vec<[u32; 3]> = vec![
        [0, 11, 5],
        [0, 5, 1],
        [0, 1, 7],
        [0, 7, 10],
        [0, 10, 11],
        [1, 5, 9],
        [5, 11, 4],
        [11, 10, 2],
        [10, 7, 6],
        [7, 1, 8],
        [3, 9, 4],
        [3, 4, 2],
        [3, 2, 6],
        [3, 6, 8],
        [3, 8, 9],
        [4, 9, 5],
        [2, 4, 11],
        [6, 2, 10],
        [8, 6, 7],
        [9, 8, 1],
    ];
    for _ in 0..subdivisions {
        // One midpoint per edge, found again from either triangle that shares the edge.
        let mut midpoints: HashMap<(u32, u32), u32> = HashMap::new();
        let mut midpoint = |a: u32, b: u32, vertices: &mut Vec<Vec3>| {
            *midpoints.entry((a.min(b), a.max(b))).or_insert_with(|| {
                let m = (vertices[a as usize] + vertices[b as usize]).normalize();
                vertices.push(m);
                (vertices.len() - 1) as u32
            })
        };
        let mut finer = Vec::with_capacity(triangles.len() * 4);
        for &[a, b, c] in &triangles {
            let ab = midpoint(a, b, &mut vertices);
            let bc = midpoint(b, c, &mut vertices);
            let ca = midpoint(c, a, &mut vertices);
            finer.extend([[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]);
        }
        triangles = finer;
    }
    (vertices, triangles)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spheres_are_closed_and_hold_the_sphere_volume() {
        let r = 2e-3_f32;
        let positions = [Vec3::ZERO, Vec3::new(0.1, 0.5, -0.2)];
        let mesh = spheres(&positions, &[Vec4::ONE; 2], r, 2);
        assert!(mesh.is_closed());
        assert_eq!(mesh.indices.len(), 2 * 320);
        let want = 2.0 * 4.0 / 3.0 * core::f64::consts::PI * f64::from(r).powi(3);
        let got = mesh.enclosed_volume();
        assert!((got / want - 1.0).abs() < 0.05, "{got} vs {want}");
        for (n, p) in mesh.normals.iter().zip(&mesh.positions) {
            assert!((n.length() - 1.0).abs() < 1e-5);
            let centre = if p.length() < 0.01 {
                positions[0]
            } else {
                positions[1]
            };
            assert!(n.dot(*p - centre) > 0.0, "outward");
        }
    }

    #[test]
    fn the_unscaled_icosphere_is_within_the_sphere_volume_it_is_scaled_to() {
        let (v, t) = icosphere(2);
        let scale = volume_scale(&v, &t);
        // The raw icosphere falls short of the sphere by a few per cent; the scale makes it up.
        assert!(scale > 1.0 && scale < 1.02, "{scale}");
    }
}
