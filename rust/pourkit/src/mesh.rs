//! [`MeshBuffers`]: triangle meshes in the form the renderer and the glTF export read them.
//!
//! The core builds its meshes (held liquid, glass, streams) into these buffers so that the
//! outputs never look at the model's state. A mesh is "closed" when it is watertight by vertex
//! index, not by position: a renderer welds nothing, so a crack between two vertices that sit
//! at the same place is still a crack. The enclosed volume is the divergence theorem's sum of
//! signed tetrahedra (Lien & Kajiya, IEEE CG&A 4(10), 1984), accumulated in f64.

use glam::{Vec3, Vec4};

use crate::Pose;

/// Triangle mesh buffers, ready for glTF or a GPU: one vertex per (position, normal, colour).
///
/// `positions`, `normals` and `colors` have one entry per vertex; `indices` are triangles,
/// counter-clockwise seen from the side their normals face (glTF's front face). Positions are
/// in m, normals unit, colours linear RGBA in `[0, 1]`.
///
/// ```
/// use pourkit::MeshBuffers;
/// use pourkit::glam::{Vec3, Vec4};
/// // A unit right tetrahedron, outward: 1/6 m³.
/// let tetra = MeshBuffers {
///     positions: vec![Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::Z],
///     normals: vec![Vec3::NEG_ONE.normalize(), Vec3::X, Vec3::Y, Vec3::Z],
///     colors: vec![Vec4::ONE; 4],
///     indices: vec![[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]],
/// };
/// assert!(tetra.is_closed());
/// assert!((tetra.enclosed_volume() - 1.0 / 6.0).abs() < 1e-12);
/// let mut two = tetra.clone();
/// two.append(&tetra);
/// assert_eq!(two.indices[4], [4, 6, 5]);
/// ```
#[derive(Debug, Clone, PartialEq, Default)]
pub struct MeshBuffers {
    /// Vertex positions, m.
    pub positions: Vec<Vec3>,
    /// Vertex normals, unit length.
    pub normals: Vec<Vec3>,
    /// Vertex colours, linear RGBA in `[0, 1]`.
    pub colors: Vec<Vec4>,
    /// Triangles as indices into the vertex arrays.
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

    /// Whether the mesh has no triangles (there is nothing to draw).
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.indices.is_empty()
    }

    /// Appends another mesh (indices offset).
    ///
    /// The other mesh's indices are shifted by this mesh's vertex count, so both stay as they
    /// were; the result is closed when both are.
    pub fn append(&mut self, other: &MeshBuffers) {
        let base = u32::try_from(self.positions.len()).unwrap_or(u32::MAX);
        self.positions.extend_from_slice(&other.positions);
        self.normals.extend_from_slice(&other.normals);
        self.colors.extend_from_slice(&other.colors);
        self.indices.extend(
            other
                .indices
                .iter()
                .map(|t| t.map(|i| i.saturating_add(base))),
        );
    }

    /// Signed enclosed volume (divergence theorem), m³, f64 accumulation.
    ///
    /// Positive for a closed mesh whose triangles face outward, negative for one facing
    /// inward; for a mesh that is not closed, the volume of the cone of its triangles from the
    /// mean of its vertices. The tetrahedra are taken from that mean, not from the origin, so
    /// a mesh far from the origin (a world-space body) keeps its precision. Triangles with an
    /// index out of range are ignored.
    #[must_use]
    pub fn enclosed_volume(&self) -> f64 {
        if self.positions.is_empty() {
            return 0.0;
        }
        let wide = |p: Vec3| [f64::from(p.x), f64::from(p.y), f64::from(p.z)];
        let mut centre = [0.0f64; 3];
        for p in &self.positions {
            let q = wide(*p);
            (0..3).for_each(|k| centre[k] += q[k]);
        }
        let count = self.positions.len() as f64;
        centre.iter_mut().for_each(|c| *c /= count);
        let at = |i: u32| {
            self.positions.get(i as usize).map(|p| {
                let q = wide(*p);
                [q[0] - centre[0], q[1] - centre[1], q[2] - centre[2]]
            })
        };
        let mut six = 0.0f64;
        for tri in &self.indices {
            let (Some(a), Some(b), Some(c)) = (at(tri[0]), at(tri[1]), at(tri[2])) else {
                continue;
            };
            six += a[0] * (b[1] * c[2] - b[2] * c[1])
                + a[1] * (b[2] * c[0] - b[0] * c[2])
                + a[2] * (b[0] * c[1] - b[1] * c[0]);
        }
        six / 6.0
    }

    /// Whether every edge is shared by exactly two triangles with opposite orientation (closed,
    /// consistently oriented), comparing vertices by index.
    ///
    /// An empty mesh is closed (it has no edges). A triangle that repeats a vertex, or uses an
    /// index out of range, makes the mesh not closed.
    #[must_use]
    pub fn is_closed(&self) -> bool {
        let count = self.positions.len();
        let mut edges = Vec::with_capacity(3 * self.indices.len());
        for tri in &self.indices {
            for k in 0..3 {
                let (a, b) = (tri[k], tri[(k + 1) % 3]);
                if a == b || a as usize >= count {
                    return false;
                }
                edges.push((a, b));
            }
        }
        edges.sort_unstable();
        // A directed edge used twice means two triangles run along it the same way.
        if edges.windows(2).any(|w| w[0] == w[1]) {
            return false;
        }
        edges
            .iter()
            .all(|&(a, b)| edges.binary_search(&(b, a)).is_ok())
    }

    /// The same mesh moved by a pose (positions as points, normals as vectors).
    #[must_use]
    pub fn transformed(&self, pose: &Pose) -> MeshBuffers {
        MeshBuffers {
            positions: self
                .positions
                .iter()
                .map(|&p| pose.point_in_world(p))
                .collect(),
            normals: self
                .normals
                .iter()
                .map(|&n| pose.vector_in_world(n))
                .collect(),
            colors: self.colors.clone(),
            indices: self.indices.clone(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Quat;

    fn tetra() -> MeshBuffers {
        MeshBuffers {
            positions: vec![Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::Z],
            normals: vec![Vec3::NEG_ONE.normalize(), Vec3::X, Vec3::Y, Vec3::Z],
            colors: vec![Vec4::ONE; 4],
            indices: vec![[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]],
        }
    }

    #[test]
    fn volume_sign_and_closedness() {
        let mesh = tetra();
        assert!(mesh.is_closed());
        assert!((mesh.enclosed_volume() - 1.0 / 6.0).abs() < 1e-15);
        let mut inward = mesh.clone();
        inward.indices.iter_mut().for_each(|t| t.swap(1, 2));
        assert!(inward.is_closed());
        assert!((inward.enclosed_volume() + 1.0 / 6.0).abs() < 1e-15);

        let mut open = mesh.clone();
        open.indices.pop();
        assert!(!open.is_closed());
        let mut flipped = mesh.clone();
        flipped.indices[0].swap(1, 2);
        assert!(!flipped.is_closed());
        let mut repeated = mesh.clone();
        repeated.indices[0] = [0, 0, 1];
        assert!(!repeated.is_closed());
        let mut out_of_range = mesh.clone();
        out_of_range.indices[0][2] = 9;
        assert!(!out_of_range.is_closed());
        // The bad triangle is left out of the volume, not a panic.
        assert!(out_of_range.enclosed_volume().is_finite());
        assert!(MeshBuffers::default().is_closed() && MeshBuffers::default().is_empty());
        assert_eq!(MeshBuffers::default().enclosed_volume(), 0.0);
    }

    #[test]
    fn append_and_transform_keep_volume() {
        let mut two = tetra();
        two.append(&tetra());
        assert_eq!(two.positions.len(), 8);
        assert_eq!(two.normals.len(), 8);
        assert_eq!(two.colors.len(), 8);
        assert!(two.is_closed());
        assert!((two.enclosed_volume() - 2.0 / 6.0).abs() < 1e-12);

        // Far from the origin, the volume keeps its precision (taken from the vertex mean).
        let pose = Pose {
            position: Vec3::new(1000.0, -20.0, 300.0),
            rotation: Quat::from_axis_angle(Vec3::new(1.0, 2.0, 3.0).normalize(), 0.7),
        };
        let moved = tetra().transformed(&pose);
        assert!((moved.enclosed_volume() - 1.0 / 6.0).abs() < 1e-3);
        assert!((moved.positions[1] - pose.point_in_world(Vec3::X)).length() < 1e-4);
        assert!((moved.normals[1] - pose.rotation * Vec3::X).length() < 1e-6);
        assert_eq!(moved.indices, tetra().indices);
    }
}
