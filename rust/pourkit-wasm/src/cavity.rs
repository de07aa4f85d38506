//! `Cavity`: a container's shape, from the core's primitives (cup, beaker, cone, box) or from
//! vertex and face arrays, as `pourkit.Cavity` and `pourkit.Cup(...)` and the like in Python.

use std::sync::Arc;

use glam::Vec3;
use pourkit::{Cavity as CoreCavity, Opening};
use wasm_bindgen::prelude::*;

use crate::args::{self, Result, range_error, type_error};

/// A container's shape: a closed, watertight mesh with its opening faces. Sizes in metres,
/// the bottom at y = 0 and the opening on top.
#[wasm_bindgen]
#[derive(Clone)]
pub struct Cavity {
    pub(crate) cavity: Arc<CoreCavity>,
}

fn segments(value: Option<f64>) -> Result<u32> {
    match value {
        None => Ok(64),
        Some(n) if n.fract() == 0.0 && (0.0..=f64::from(u32::MAX)).contains(&n) => Ok(n as u32),
        Some(n) => Err(range_error(&format!(
            "segments must be a whole number, got {n}"
        ))),
    }
}

fn made(cavity: std::result::Result<CoreCavity, pourkit::PourError>) -> Result<Cavity> {
    Ok(Cavity {
        cavity: Arc::new(args::ok(cavity)?),
    })
}

#[wasm_bindgen]
impl Cavity {
    /// A cylinder cup of `radius` and `height`, m (`segments` sides, default 64); it holds
    /// π r² h.
    pub fn cup(radius: f64, height: f64, segments: Option<f64>) -> Result<Cavity> {
        let n = self::segments(segments)?;
        made(CoreCavity::cup(radius as f32, height as f32, n))
    }

    /// A cylinder whose rim dips by `spout_depth`, m (default 0.005), toward +x, where it
    /// pours.
    pub fn beaker(
        radius: f64,
        height: f64,
        spout_depth: Option<f64>,
        segments: Option<f64>,
    ) -> Result<Cavity> {
        let n = self::segments(segments)?;
        let depth = spout_depth.unwrap_or(0.005) as f32;
        made(CoreCavity::beaker(radius as f32, height as f32, depth, n))
    }

    /// A truncated cone from `bottom_radius` at y = 0 to `top_radius` at `height`, m.
    pub fn cone(
        bottom_radius: f64,
        top_radius: f64,
        height: f64,
        segments: Option<f64>,
    ) -> Result<Cavity> {
        let n = self::segments(segments)?;
        let (b, t, h) = (bottom_radius as f32, top_radius as f32, height as f32);
        made(CoreCavity::cone(b, t, h, n))
    }

    /// An open box: `width` along x, `height` along y, `depth` along z, m.
    #[wasm_bindgen(js_name = box)]
    pub fn cuboid(width: f64, height: f64, depth: f64) -> Result<Cavity> {
        let size = Vec3::new(width as f32, height as f32, depth as f32);
        made(CoreCavity::cuboid(size))
    }

    /// Any closed, watertight mesh: `vertices` flat `x, y, z, ...` (m), `faces` flat
    /// `a, b, c, ...` (counter-clockwise seen from outside); `opening` the indices of the
    /// opening's faces, or absent for the faces on top facing up.
    pub fn from_mesh(vertices: &[f64], faces: &[f64], opening: Option<Vec<f64>>) -> Result<Cavity> {
        if vertices.len() % 3 != 0 || faces.len() % 3 != 0 {
            return Err(range_error(&format!(
                "vertices and faces must be flat triples, got {} and {} numbers",
                vertices.len(),
                faces.len()
            )));
        }
        let index = |x: f64, what: &str| -> Result<u32> {
            if x.fract() == 0.0 && (0.0..=f64::from(u32::MAX)).contains(&x) {
                Ok(x as u32)
            } else {
                Err(type_error(&format!(
                    "{what} must hold whole numbers, got {x}"
                )))
            }
        };
        let points = vertices
            .chunks_exact(3)
            .map(|v| Vec3::new(v[0] as f32, v[1] as f32, v[2] as f32))
            .collect();
        let triangles = faces
            .chunks_exact(3)
            .map(|f| {
                Ok([
                    index(f[0], "faces")?,
                    index(f[1], "faces")?,
                    index(f[2], "faces")?,
                ])
            })
            .collect::<Result<Vec<[u32; 3]>>>()?;
        let opening = match opening {
            None => Opening::Top,
            Some(faces) => Opening::Faces(
                faces
                    .into_iter()
                    .map(|f| index(f, "opening"))
                    .collect::<Result<_>>()?,
            ),
        };
        made(CoreCavity::from_mesh(points, triangles, opening))
    }

    /// What it holds filled to its opening, m³.
    #[wasm_bindgen(getter)]
    pub fn volume(&self) -> f64 {
        self.cavity.volume()
    }
}
