//! Dense particles as camera-facing squares: the seed's old look, one transparent quad each.

use glam::{Vec3, Vec4};

use super::MeshBuffers;

/// Dense particles as camera-facing squares (the seed's old look): two triangles each, facing
/// `camera`, side `size` m, normals toward the camera.
///
/// Each square is upright (its sides follow world Y where it can), so particles do not spin as
/// the camera moves. A particle at the camera, or one with a non-finite position, faces +Z; a
/// missing colour (shorter `colors`) is white. Four vertices and two triangles per particle,
/// in order.
///
/// ```
/// use pourkit::envelope::billboards;
/// use pourkit::glam::{Vec3, Vec4};
/// let mesh = billboards(&[Vec3::ZERO, Vec3::X], &[Vec4::ONE; 2], Vec3::new(0.0, 0.0, 5.0), 0.01);
/// assert_eq!((mesh.positions.len(), mesh.indices.len()), (8, 4));
/// ```
#[must_use]
pub fn billboards(positions: &[Vec3], colors: &[Vec4], camera: Vec3, size: f32) -> MeshBuffers {
    let half = if size.is_finite() {
        0.5 * size.abs()
    } else {
        0.0
    };
    let mut mesh = MeshBuffers::with_capacity(4 * positions.len(), 2 * positions.len());
    for (i, &p) in positions.iter().enumerate() {
        let facing = (camera - p).try_normalize().unwrap_or(Vec3::Z);
        // right × up = facing, so the corners below run counter-clockwise seen from the camera.
        let right = Vec3::Y
            .cross(facing)
            .try_normalize()
            .unwrap_or_else(|| facing.any_orthonormal_vector());
        let up = facing.cross(right);
        let color = colors.get(i).copied().unwrap_or(Vec4::ONE);
        let base = mesh.positions.len() as u32;
        for (x, y) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
            mesh.positions.push(p + (right * x + up * y) * half);
            mesh.normals.push(facing);
            mesh.colors.push(color);
        }
        mesh.indices.push([base, base + 1, base + 2]);
        mesh.indices.push([base, base + 2, base + 3]);
    }
    mesh
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn squares_face_the_camera_with_the_right_size_and_winding() {
        let camera = Vec3::new(1.0, 2.0, 3.0);
        let positions = [
            Vec3::ZERO,
            Vec3::new(0.5, -0.2, 0.1),
            camera,
            Vec3::new(1.0, 9.0, 3.0),
        ];
        let colors = [Vec4::X, Vec4::Y];
        let size = 0.02;
        let mesh = billboards(&positions, &colors, camera, size);
        assert_eq!(mesh.positions.len(), 4 * positions.len());
        assert_eq!(mesh.indices.len(), 2 * positions.len());
        assert_eq!(mesh.colors[0], Vec4::X);
        assert_eq!(mesh.colors[4], Vec4::Y);
        assert_eq!(mesh.colors[8], Vec4::ONE, "missing colours are white");
        for (i, &p) in positions.iter().enumerate() {
            let want = (camera - p).try_normalize().unwrap_or(Vec3::Z);
            let v = &mesh.positions[4 * i..4 * i + 4];
            for (corner, n) in v.iter().zip(&mesh.normals[4 * i..4 * i + 4]) {
                assert!(n.distance(want) < 1e-6, "normal toward the camera");
                assert!(
                    (*corner - p).dot(want).abs() < 1e-6,
                    "square in the facing plane"
                );
            }
            assert!((v[0].distance(v[1]) - size).abs() < 1e-6);
            assert!((v[1].distance(v[2]) - size).abs() < 1e-6);
            for t in &mesh.indices[2 * i..2 * i + 2] {
                let [a, b, c] = t.map(|j| mesh.positions[j as usize]);
                let face = (b - a).cross(c - a);
                assert!(face.dot(want) > 0.0, "counter-clockwise from the camera");
            }
        }
    }
}
