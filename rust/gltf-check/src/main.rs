//! `pourkit-gltf-check FILE...`: loads each glTF file (`.glb` or `.gltf`) with the `gltf`
//! crate, which validates it against the glTF 2.0 schema and rules on load, then reads every
//! accessor a mesh or an animation uses, and checks what the loader leaves to the reader:
//! indices within their vertices, finite positions inside their accessor's min/max, morph
//! targets of the base's length, animation times that increase and outputs of the right length.
//!
//! Prints one line per file (`path: nodes=.. meshes=.. ...`) and exits with 1 after the first
//! file that fails, naming what failed; 2 for a usage error.

use std::process::ExitCode;

use gltf::Document;
use gltf::animation::util::ReadOutputs;
use gltf::buffer::Data;

fn main() -> ExitCode {
    let paths: Vec<String> = std::env::args().skip(1).collect();
    if paths.is_empty() {
        eprintln!("usage: pourkit-gltf-check FILE.glb|FILE.gltf...");
        return ExitCode::from(2);
    }
    for path in &paths {
        match check(path) {
            Ok(summary) => println!("{path}: {summary}"),
            Err(message) => {
                eprintln!("{path}: {message}");
                return ExitCode::from(1);
            }
        }
    }
    ExitCode::SUCCESS
}

/// Loads and checks one file; its counts as `key=value` pairs.
fn check(path: &str) -> Result<String, String> {
    let bytes = std::fs::read(path).map_err(|e| format!("cannot read: {e}"))?;
    // Validates on load: the schema, indices between objects, required min/max, extensions.
    let (document, buffers, _images) =
        gltf::import_slice(&bytes).map_err(|e| format!("invalid glTF: {e}"))?;
    let mut morph_targets = 0;
    for mesh in document.meshes() {
        for primitive in mesh.primitives() {
            morph_targets += check_primitive(&primitive, &buffers)
                .map_err(|e| format!("mesh {:?}: {e}", mesh.name().unwrap_or("")))?;
        }
    }
    let channels = check_animations(&document, &buffers)?;
    let lights = document.lights().map_or(0, Iterator::count);
    Ok(format!(
        "nodes={} meshes={} materials={} cameras={} lights={} animations={} channels={} \
         morph_targets={morph_targets}",
        document.nodes().count(),
        document.meshes().count(),
        document.materials().count(),
        document.cameras().count(),
        lights,
        document.animations().count(),
        channels,
    ))
}

/// Checks one primitive's data; returns its count of morph targets.
fn check_primitive(primitive: &gltf::Primitive<'_>, buffers: &[Data]) -> Result<usize, String> {
    let reader = primitive.reader(|b| buffers.get(b.index()).map(|d| &d.0[..]));
    let positions: Vec<[f32; 3]> = reader
        .read_positions()
        .ok_or("a primitive without POSITION")?
        .collect();
    let accessor = primitive
        .get(&gltf::Semantic::Positions)
        .ok_or("a primitive without POSITION")?;
    within_bounds(&positions, &accessor, "POSITION")?;
    let count = positions.len();
    if let Some(normals) = reader.read_normals() {
        for n in normals {
            let length = n.iter().map(|x| x * x).sum::<f32>().sqrt();
            if (length - 1.0).abs() >= 1e-3 || length.is_nan() {
                return Err(format!("NORMAL of length {length}, not 1"));
            }
        }
    }
    if let Some(indices) = reader.read_indices() {
        let indices: Vec<u32> = indices.into_u32().collect();
        if indices.len() % 3 != 0 {
            return Err(format!("{} indices, not triangles", indices.len()));
        }
        if let Some(&bad) = indices.iter().find(|&&i| i as usize >= count) {
            return Err(format!("index {bad} past the {count} vertices"));
        }
    }
    let targets = primitive.morph_targets().collect::<Vec<_>>();
    for (k, (target, (moved, _, _))) in targets.iter().zip(reader.read_morph_targets()).enumerate()
    {
        let moved: Vec<[f32; 3]> = moved
            .ok_or(format!("morph target {k} without POSITION"))?
            .collect();
        if moved.len() != count {
            return Err(format!(
                "morph target {k}: {} positions for {count} vertices",
                moved.len()
            ));
        }
        if let Some(accessor) = target.positions() {
            within_bounds(&moved, &accessor, &format!("morph target {k} POSITION"))?;
        }
    }
    Ok(targets.len())
}

/// Finite values inside the accessor's min/max (which the loader requires for POSITION).
fn within_bounds(
    values: &[[f32; 3]],
    accessor: &gltf::Accessor<'_>,
    what: &str,
) -> Result<(), String> {
    let bound = |v: Option<gltf::json::Value>| -> Result<Vec<f32>, String> {
        let v = v.ok_or(format!("{what} without min/max"))?;
        let list = v.as_array().ok_or(format!("{what} min/max not a list"))?;
        Ok(list
            .iter()
            .map(|x| x.as_f64().unwrap_or(f64::NAN) as f32)
            .collect())
    };
    let (min, max) = (bound(accessor.min())?, bound(accessor.max())?);
    if min.len() != 3 || max.len() != 3 {
        return Err(format!(
            "{what} min/max of {} and {} values",
            min.len(),
            max.len()
        ));
    }
    let slack = 1e-5;
    for p in values {
        for i in 0..3 {
            if !p[i].is_finite() || p[i] < min[i] - slack || p[i] > max[i] + slack {
                return Err(format!("{what} {p:?} outside min {min:?} max {max:?}"));
            }
        }
    }
    Ok(())
}

/// Each channel's times increase and its outputs match them; returns the count of channels.
fn check_animations(document: &Document, buffers: &[Data]) -> Result<usize, String> {
    let mut channels = 0;
    for animation in document.animations() {
        for channel in animation.channels() {
            channels += 1;
            let reader = channel.reader(|b| buffers.get(b.index()).map(|d| &d.0[..]));
            let times: Vec<f32> = reader
                .read_inputs()
                .ok_or("a sampler without times")?
                .collect();
            if times
                .windows(2)
                .any(|w| w[0].partial_cmp(&w[1]) != Some(std::cmp::Ordering::Less))
            {
                return Err(format!(
                    "animation channel {channels}: times do not increase"
                ));
            }
            let outputs = match reader.read_outputs().ok_or("a sampler without outputs")? {
                ReadOutputs::Translations(v) => v.count(),
                ReadOutputs::Rotations(v) => v.into_f32().count(),
                ReadOutputs::Scales(v) => v.count(),
                ReadOutputs::MorphTargetWeights(v) => {
                    let node = channel.target().node();
                    let targets = node
                        .mesh()
                        .and_then(|m| m.primitives().next())
                        .map_or(0, |p| p.morph_targets().count());
                    v.into_f32().count() / targets.max(1)
                }
            };
            let cubic =
                channel.sampler().interpolation() == gltf::animation::Interpolation::CubicSpline;
            let want = if cubic { 3 * times.len() } else { times.len() };
            if outputs != want {
                return Err(format!(
                    "animation channel {channels}: {outputs} outputs for {} times",
                    times.len()
                ));
            }
        }
    }
    Ok(channels)
}
