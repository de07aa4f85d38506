//! A cavity in a saved world: its mesh and which faces are its opening, from which
//! [`Cavity::from_mesh`] makes the rest again on load (validating the mesh as it does for a
//! user's, so a bad one in a file is refused as a bad mesh).

use glam::Vec3;
use serde::{Deserialize, Serialize};

use super::cavity::{Cavity, Opening};

/// What of a cavity is saved (borrowed to save, owned to load).
#[derive(Serialize)]
struct MeshRef<'a> {
    vertices: &'a [Vec3],
    triangles: &'a [[u32; 3]],
    opening: Vec<u32>,
}

#[derive(Deserialize)]
struct Mesh {
    vertices: Vec<Vec3>,
    triangles: Vec<[u32; 3]>,
    opening: Vec<u32>,
}

impl Serialize for Cavity {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let solid = self.solid();
        let count = solid.triangles().len();
        MeshRef {
            vertices: solid.vertices(),
            triangles: solid.triangles(),
            opening: (0..count as u32)
                .filter(|&t| self.is_opening(t as usize))
                .collect(),
        }
        .serialize(serializer)
    }
}

impl<'de> Deserialize<'de> for Cavity {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let Mesh {
            vertices,
            triangles,
            opening,
        } = Mesh::deserialize(deserializer)?;
        crate::limits::mesh_vertices("a saved cavity's vertices", vertices.len() as u64)
            .and_then(|()| Self::from_mesh(vertices, triangles, Opening::Faces(opening)))
            .map_err(serde::de::Error::custom)
    }
}
