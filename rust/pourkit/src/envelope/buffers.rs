//! `MeshBuffers`: the one mesh type every mesher here returns, and the two checks that tell a
//! watertight surface from a pile of triangles (signed volume and edge pairing).

use glam::{Vec3, Vec4};

/// Triangle mesh buffers, ready for glTF or a GPU: one vertex per (position, normal, colour).
///
/// Triangles wind counter-clockwise seen from outside, so the signed
/// [`enclosed_volume`](Self::enclosed_volume) of a closed mesh is positive.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct MeshBuffers {
    /// Vertex positions, m (world frame).
    pub positions: Vec<Vec3>,
    /// Unit outward vertex normals, one per position.
    pub normals: Vec<Vec3>,
    /// Vertex colours, linear RGBA, one per position.
    pub colors: Vec<Vec4>,
    /// Triangles as three indices into the vertex buffers, counter-clockwise from outside.
    pub indices: Vec<[u32; 3]>,
}

impl MeshBuffers {
    /// Empty buffers with room for `vertices` vertices and `triangles` triangles, so a mesher
    /// that knows its counts allocates once.
    #[must_use]
    pub fn with_capacity(vertices: usize, triangles: usize) -> Self {
        Self {
            positions: Vec::with_capacity(vertices),
            normals: Vec::with_capacity(vertices),
            colors: Vec::with_capacity(vertices),
            indices: Vec::with_capacity(triangles),
        }
    }

    /// Empties the buffers but keeps their memory, for the next frame's mesh.
    pub fn clear(&mut self) {
        self.positions.clear();
        self.normals.clear();
        self.colors.clear();
        self.indices.clear();
    }

    /// Whether there is nothing to draw: no triangles (stray vertices draw nothing either).
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.indices.is_empty()
    }

    /// Appends another mesh, offsetting its indices past this mesh's vertices, so several
    /// segments can go to the GPU as one draw.
    pub fn append(&mut self, other: &MeshBuffers) {
        let offset = u32::try_from(self.positions.len()).unwrap_or(u32::MAX);
        self.positions.extend_from_slice(&other.positions);
        self.normals.extend_from_slice(&other.normals);
        self.colors.extend_from_slice(&other.colors);
        self.indices.extend(
            other
                .indices
                .iter()
                .map(|t| t.map(|i| i.saturating_add(offset))),
        );
    }

    /// Signed enclosed volume, m³, by the divergence theorem: the sum over triangles of the
    /// signed tetrahedra they span with a reference point.
    ///
    /// The reference is the first vertex and the sum runs in f64, so a small mesh far from the
    /// origin keeps its digits. Triangles with an index out of range are skipped. Positive for
    /// a closed mesh wound counter-clockwise from outside; meaningless for an open one.
    #[must_use]
    pub fn enclosed_volume(&self) -> f64 {
        let Some(&origin) = self.positions.first() else {
            return 0.0;
        };
        let local = |i: u32| {
            self.positions.get(i as usize).map(|p| {
                [
                    f64::from(p.x) - f64::from(origin.x),
                    f64::from(p.y) - f64::from(origin.y),
                    f64::from(p.z) - f64::from(origin.z),
                ]
            })
        };
        let mut six_volume = 0.0;
        for &[a, b, c] in &self.indices {
            let (Some(a), Some(b), Some(c)) = (local(a), local(b), local(c)) else {
                continue;
            };
            let cross = [
                b[1] * c[2] - b[2] * c[1],
                b[2] * c[0] - b[0] * c[2],
                b[0] * c[1] - b[1] * c[0],
            ];
            six_volume += a[0] * cross[0] + a[1] * cross[1] + a[2] * cross[2];
        }
        six_volume / 6.0
    }

    /// Whether every edge is shared by exactly two triangles with opposite orientation
    /// (closed and consistently oriented).
    ///
    /// Vertices are compared by index, not position, so a closed mesh must share vertices along
    /// its seams. False for an empty mesh, an index out of range, or a triangle that repeats a
    /// vertex.
    #[must_use]
    pub fn is_closed(&self) -> bool {
        if self.indices.is_empty() {
            return false;
        }
        let n = self.positions.len();
        let mut edges = Vec::with_capacity(self.indices.len() * 3);
        for &[a, b, c] in &self.indices {
            if a == b || b == c || c == a || [a, b, c].iter().any(|&i| i as usize >= n) {
                return false;
            }
            edges.extend([(a, b), (b, c), (c, a)]);
        }
        edges.sort_unstable();
        // Each directed edge once (no two triangles run it the same way)...
        if edges.windows(2).any(|w| w[0] == w[1]) {
            return false;
        }
        // ...and its reverse once: exactly one neighbour across it, oppositely wound.
        edges
            .iter()
            .all(|&(a, b)| edges.binary_search(&(b, a)).is_ok())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A unit right tetrahedron, outward.
    fn tetrahedron() -> MeshBuffers {
        let positions = vec![Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::Z];
        MeshBuffers {
            normals: vec![Vec3::Y; 4],
            colors: vec![Vec4::ONE; 4],
            positions,
            indices: vec![[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]],
        }
    }

    #[test]
    fn tetrahedron_is_closed_with_a_sixth_of_a_unit_cube() {
        let t = tetrahedron();
        assert!(t.is_closed());
        assert!((t.enclosed_volume() - 1.0 / 6.0).abs() < 1e-12);
    }

    #[test]
    fn a_missing_or_flipped_face_opens_the_mesh() {
        let mut open = tetrahedron();
        open.indices.pop();
        assert!(!open.is_closed());
        let mut flipped = tetrahedron();
        flipped.indices[3] = [1, 3, 2];
        assert!(!flipped.is_closed());
        assert!(!MeshBuffers::default().is_closed());
    }

    #[test]
    fn append_offsets_indices_and_adds_volumes() {
        let mut a = tetrahedron();
        let mut b = tetrahedron();
        b.positions.iter_mut().for_each(|p| *p += Vec3::splat(5.0));
        a.append(&b);
        assert_eq!(a.positions.len(), 8);
        assert_eq!(a.indices[4], [4, 6, 5]);
        assert!(a.is_closed());
        assert!((a.enclosed_volume() - 2.0 / 6.0).abs() < 1e-9);
    }
}
