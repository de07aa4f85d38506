//! The reference scene's camera and background, and its meshes to and from bytes: shared by
//! `tests/reference.rs` and `examples/make_reference.rs`.
//!
//! Bytes (gzipped in the file), little-endian: the mesh count (u32); then each mesh: its material (u32, the order of
//! [`MATERIALS`]), its vertex and triangle counts (u32), positions, normals (3 × f32 each),
//! colours (4 × f32) and triangles (3 × u32).

#![allow(dead_code)]

use pourkit::MeshBuffers;
use pourkit::glam::{Vec3, Vec4};
use pourkit_render::{Camera, Material};

/// The background, linear RGBA (white, as `pourkit.render` draws by default).
pub const BACKGROUND: [f32; 4] = [1.0, 1.0, 1.0, 1.0];

/// The materials by their code in the bytes.
pub const MATERIALS: [Material; 6] = [
    Material::Ground,
    Material::Solid,
    Material::Shadow,
    Material::Glass,
    Material::Liquid,
    Material::Particles,
];

/// `pourkit.render`'s default camera, at 640×360.
pub fn camera() -> Camera {
    Camera {
        position: Vec3::new(0.18, 0.4, 0.85),
        target: Vec3::new(0.18, 0.17, 0.0),
        up: Vec3::Y,
        fov_y_degrees: 38.0,
        width: 640,
        height: 360,
    }
}

/// The meshes as gzipped bytes.
pub fn encode_gz(meshes: &[(&MeshBuffers, Material)]) -> Vec<u8> {
    use std::io::Write;
    let mut gz = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::best());
    gz.write_all(&encode(meshes)).expect("writes to memory");
    gz.finish().expect("writes to memory")
}

/// The meshes [`encode_gz`] wrote.
pub fn decode_gz(bytes: &[u8]) -> Vec<(MeshBuffers, Material)> {
    use std::io::Read;
    let mut raw = Vec::new();
    flate2::read::GzDecoder::new(bytes)
        .read_to_end(&mut raw)
        .expect("gzipped meshes");
    decode(&raw)
}

/// The meshes as bytes.
pub fn encode(meshes: &[(&MeshBuffers, Material)]) -> Vec<u8> {
    let mut out = Vec::new();
    let word = |w: u32, out: &mut Vec<u8>| out.extend_from_slice(&w.to_le_bytes());
    word(meshes.len() as u32, &mut out);
    for (mesh, material) in meshes {
        let code = MATERIALS
            .iter()
            .position(|m| m == material)
            .expect("a material");
        let n = mesh.positions.len();
        assert!(
            mesh.normals.len() == n && mesh.colors.len() == n,
            "a normal and a colour a vertex"
        );
        word(code as u32, &mut out);
        word(mesh.positions.len() as u32, &mut out);
        word(mesh.indices.len() as u32, &mut out);
        let floats = mesh
            .positions
            .iter()
            .chain(&mesh.normals)
            .flat_map(|v| v.to_array())
            .chain(mesh.colors.iter().flat_map(|c| c.to_array()));
        for f in floats {
            word(f.to_bits(), &mut out);
        }
        for i in mesh.indices.iter().flatten() {
            word(*i, &mut out);
        }
    }
    out
}

/// The meshes [`encode`] wrote.
///
/// # Panics
/// On bytes that are not such meshes.
pub fn decode(bytes: &[u8]) -> Vec<(MeshBuffers, Material)> {
    let mut words = bytes
        .chunks_exact(4)
        .map(|b| u32::from_le_bytes([b[0], b[1], b[2], b[3]]));
    let mut next = || words.next().expect("the meshes' bytes end early");
    let count = next();
    let mut meshes = Vec::new();
    for _ in 0..count {
        let material = MATERIALS[next() as usize];
        let (vertices, triangles) = (next() as usize, next() as usize);
        let mut float = || f32::from_bits(next());
        let mut vec3 = |n: usize| -> Vec<Vec3> {
            (0..n)
                .map(|_| Vec3::new(float(), float(), float()))
                .collect()
        };
        let positions = vec3(vertices);
        let normals = vec3(vertices);
        let colors = (0..vertices)
            .map(|_| Vec4::new(float(), float(), float(), float()))
            .collect();
        let indices = (0..triangles).map(|_| [next(), next(), next()]).collect();
        let mesh = MeshBuffers {
            positions,
            normals,
            colors,
            indices,
        };
        meshes.push((mesh, material));
    }
    meshes
}
