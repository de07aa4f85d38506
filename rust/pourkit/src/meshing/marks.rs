//! Graduation marks drawn on the glass: a thin dark band on the outer surface of the glass at
//! each mark's height, for any cavity.
//!
//! The heights are the cavity's own graduations ([`Cavity::graduations`]: the flat surface
//! holding each multiple of `every`, from its volume–level curve), so the drawn marks are exact
//! for the shape. Each mark follows the glass: the outer surface of [`glass`] is sliced by the
//! horizontal plane at the mark's height (in the container's frame, upright), the slice's
//! segments chained into loops, and the band laid along the loop for the mark's length, starting
//! half a minor mark's length before the point facing +z (where the loop crosses the half-plane
//! `x = 0, z > 0`), so minor marks are centred there and the longer ones (every 5th 1.5 times,
//! every 10th twice as long) run on toward +x, as on a measuring cylinder's scale. The band
//! stands off the glass horizontally by a small gap (more where the wall slopes, so that its
//! top and bottom edges clear the glass too) and is `width` tall, centred on the mark's height.

use glam::Vec4;

use super::glass::glass;
use crate::container::Cavity;
use crate::container::cavity::{Vec64, Widen, narrow};
use crate::error::{self, PourError};
use crate::limits::{self, mesh_vertices};
use crate::mesh::MeshBuffers;

/// Gap between the glass and a mark, in mark widths (where the wall is vertical).
pub const MARK_GAP: f64 = 0.05;
/// How far a mark stands out from the glass, in mark widths.
pub const MARK_DEPTH: f64 = 0.5;
/// Most horizontal offset a sloping wall adds to the gap, in mark widths (a wall flatter than
/// this is more floor than wall).
const MOST_SLOPE_GAP: f64 = 3.0;

/// How graduation marks are drawn ([`graduation_marks`]); every length in m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MarkParams {
    /// Volume between two marks, m³ (in [`limits::GRADUATION`]). Default 10 mL.
    pub every: f64,
    /// Thickness of the glass the marks sit on (in [`limits::GLASS_THICKNESS`]); the glass
    /// drawn beside them should have the same. Default 0.002, the scene's.
    pub glass_thickness: f32,
    /// Length of a minor mark along the wall (in [`limits::MARK_SIZE`]); every 5th is 1.5
    /// times as long, every 10th twice. Default 0.006.
    pub length: f32,
    /// Height of a mark, its line width (in [`limits::MARK_SIZE`]). Default 0.0004.
    pub width: f32,
    /// Colour, linear RGBA in [0, 1]. Default near black, opaque.
    pub color: Vec4,
}

impl Default for MarkParams {
    fn default() -> Self {
        Self {
            every: 10e-6,
            glass_thickness: 0.002,
            length: 0.006,
            width: 0.0004,
            color: Vec4::new(0.04, 0.04, 0.05, 1.0),
        }
    }
}

impl MarkParams {
    /// Checks every field.
    ///
    /// # Errors
    /// A field outside its range (named as Python spells it), a colour outside [0, 1].
    pub fn validate(&self) -> Result<(), PourError> {
        limits::GRADUATION.check(self.every)?;
        let thickness = self.glass_thickness;
        limits::GLASS_THICKNESS.check32_as("thickness", thickness)?;
        limits::MARK_SIZE.check32_as("length", self.length)?;
        limits::MARK_SIZE.check32_as("width", self.width)?;
        error::unit_interval("color", &self.color.to_array())
    }
}

/// The length of the `k`-th mark (1-based): twice `length` every 10th, 1.5 times every 5th.
#[must_use]
pub fn mark_length(k: usize, length: f32) -> f64 {
    let scale = if k % 10 == 0 {
        2.0
    } else if k % 5 == 0 {
        1.5
    } else {
        1.0
    };
    scale * f64::from(length)
}

/// The graduation marks of `cavity` as one closed mesh, in the container's frame: a band on
/// the outer surface of its glass at each of [`Cavity::graduations`]' heights (see the
/// module's notes). Each mark is one closed, outward tube of four sides; its vertices' mean
/// height is the mark's height (to f32). A mark whose plane does not meet the glass (none is
/// left between its height's neighbours) is left out.
///
/// ```
/// use pourkit::meshing::marks::{MarkParams, graduation_marks};
/// let cup = pourkit::Cavity::cup(0.04, 0.1, 64)?;
/// let marks = graduation_marks(&cup, &MarkParams { every: 50e-6, ..MarkParams::default() })?;
/// assert!(marks.is_closed() && marks.enclosed_volume() > 0.0);
/// # Ok::<(), pourkit::PourError>(())
/// ```
///
/// # Errors
/// What [`MarkParams::validate`] and [`Cavity::graduations`] refuse; `TooLarge` past
/// [`limits::MAX_MESH_VERTICES`] vertices.
pub fn graduation_marks(cavity: &Cavity, params: &MarkParams) -> Result<MeshBuffers, PourError> {
    params.validate()?;
    let heights = cavity.graduations(params.every)?;
    let wall = glass(cavity, params.glass_thickness, params.color);
    let outer = OuterSurface::of(&wall);
    let width = f64::from(params.width);
    let mut mesh = MeshBuffers::default();
    for (k, &(_, height)) in heights.iter().enumerate() {
        let loops = outer.slice(height);
        let Some((ring, start)) = scale_start(&loops) else {
            continue;
        };
        let minor = f64::from(params.length);
        let length = mark_length(k + 1, params.length);
        let samples = walk(ring, start - 0.5 * minor, length);
        let vertices = mesh.positions.len() as u64 + 4 * samples.len() as u64;
        mesh_vertices("vertices of the graduation marks", vertices)?;
        band(&mut mesh, &samples, height, width, params.color);
    }
    Ok(mesh)
}

/// The outer surface of a glass mesh made by [`glass`]: its positions are the inner surface's
/// then the outer surface's (as many each), and the outer surface's triangles are those whose
/// every corner is in the second half.
struct OuterSurface {
    points: Vec<Vec64>,
    triangles: Vec<[u32; 3]>,
}

/// Where a face crosses a slicing plane: (start edge, end edge, start point, the face's unit
/// outward normal); an edge is its (lower, higher) vertex indices.
type Segment = ((u32, u32), (u32, u32), Vec64, Vec64);

/// A point of a slice of the outer surface and the unit outward normal of its face.
#[derive(Debug, Clone, Copy)]
struct Sample {
    point: Vec64,
    normal: Vec64,
}

impl OuterSurface {
    fn of(wall: &MeshBuffers) -> Self {
        let half = (wall.positions.len() / 2) as u32;
        Self {
            points: wall.positions.iter().map(|p| p.widen()).collect(),
            triangles: wall
                .indices
                .iter()
                .filter(|t| t.iter().all(|&i| i >= half))
                .copied()
                .collect(),
        }
    }

    /// The loops where the plane `y = height` cuts the surface, each a closed polyline of
    /// samples, counter-clockwise seen from above (along `Y × n`). A corner exactly at the
    /// height counts as above it, and each cut point is made from its edge's lower index, so
    /// neighbouring faces agree and the loops chain by edge.
    fn slice(&self, height: f64) -> Vec<Vec<Sample>> {
        let above = |i: u32| self.points[i as usize].y >= height;
        let cut = |a: u32, b: u32| {
            let (a, b) = (a.min(b), a.max(b));
            let (pa, pb) = (self.points[a as usize], self.points[b as usize]);
            (a, b, pa + (pb - pa) * ((height - pa.y) / (pb.y - pa.y)))
        };
        let mut segments: Vec<Segment> = Vec::new();
        for tri in &self.triangles {
            let p = tri.map(|i| self.points[i as usize]);
            let n = (p[1] - p[0]).cross(p[2] - p[0]);
            let n = n / n.length();
            let crossing: Vec<(u32, u32, Vec64)> = (0..3)
                .filter(|&k| above(tri[k]) != above(tri[(k + 1) % 3]))
                .map(|k| cut(tri[k], tri[(k + 1) % 3]))
                .collect();
            let [(a0, b0, c0), (a1, b1, c1)] = crossing[..] else {
                continue;
            };
            if !n.is_finite() {
                continue;
            }
            let along = Vec64::new(0.0, 1.0, 0.0).cross(n);
            if (c1 - c0).dot(along) >= 0.0 {
                segments.push(((a0, b0), (a1, b1), c0, n));
            } else {
                segments.push(((a1, b1), (a0, b0), c1, n));
            }
        }
        segments.sort_unstable_by_key(|s| s.0);
        let mut used = vec![false; segments.len()];
        let mut loops = Vec::new();
        for first in 0..segments.len() {
            let mut at = first;
            let mut ring = Vec::new();
            while !used[at] {
                used[at] = true;
                let (_, end, point, normal) = segments[at];
                ring.push(Sample { point, normal });
                match segments.binary_search_by_key(&end, |s| s.0) {
                    Ok(next) => at = next,
                    Err(_) => break,
                }
            }
            if ring.len() >= 3 {
                loops.push(ring);
            }
        }
        loops
    }
}

/// The loop a scale is laid on and the arc length along it where the scale is centred: where a
/// loop crosses the half-plane `x = 0, z > 0` furthest out (else the point furthest toward +z).
fn scale_start(loops: &[Vec<Sample>]) -> Option<(&[Sample], f64)> {
    let mut best: Option<(f64, usize, f64)> = None;
    let mut furthest: Option<(f64, usize, f64)> = None;
    for (l, ring) in loops.iter().enumerate() {
        let mut s = 0.0;
        for i in 0..ring.len() {
            let (a, b) = (ring[i].point, ring[(i + 1) % ring.len()].point);
            let length = (b - a).length();
            if furthest.is_none_or(|f| a.z > f.0) {
                furthest = Some((a.z, l, s));
            }
            if (a.x < 0.0) != (b.x < 0.0) && length > 0.0 {
                let t = a.x / (a.x - b.x);
                let z = a.z + (b.z - a.z) * t;
                if z > 0.0 && best.is_none_or(|b| z > b.0) {
                    best = Some((z, l, s + t * length));
                }
            }
            s += length;
        }
    }
    best.or(furthest).map(|(_, l, s)| (&loops[l][..], s))
}

/// Samples of the closed polyline `ring` from arc length `start` for `length` (at most 0.95 of
/// the loop): the two ends and every corner between, each with its face's normal (a corner
/// takes the mean of the faces on either side).
fn walk(ring: &[Sample], start: f64, length: f64) -> Vec<Sample> {
    let n = ring.len();
    let lengths: Vec<f64> = (0..n)
        .map(|i| (ring[(i + 1) % n].point - ring[i].point).length())
        .collect();
    let total: f64 = lengths.iter().sum();
    let length = length.min(0.95 * total);
    let start = start.rem_euclid(total);
    let end = start + length;
    let at = |i: usize, t: f64| {
        let (a, b) = (ring[i % n].point, ring[(i + 1) % n].point);
        Sample {
            point: a + (b - a) * t,
            normal: ring[i % n].normal,
        }
    };
    let mut samples = Vec::new();
    let mut s = 0.0;
    for i in 0..2 * n {
        let l = lengths[i % n];
        let next = s + l;
        if l > 0.0 && next > start && s < end {
            if samples.is_empty() {
                samples.push(at(i, (start - s) / l));
            }
            if next < end {
                let mut corner = at(i + 1, 0.0);
                let mean = ring[i % n].normal + ring[(i + 1) % n].normal;
                corner.normal = mean / mean.length();
                samples.push(corner);
            } else {
                samples.push(at(i, (end - s) / l));
                break;
            }
        }
        s = next;
    }
    samples
}

/// Appends one mark: a closed four-sided tube along `samples` at `height`, `width` tall.
fn band(mesh: &mut MeshBuffers, samples: &[Sample], height: f64, width: f64, color: Vec4) {
    if samples.len() < 2 {
        return;
    }
    let base = mesh.positions.len() as u32;
    for sample in samples {
        let n = sample.normal;
        let across = Vec64::new(n.x, 0.0, n.z);
        let flat = across.length().max(1e-12);
        let out = across / flat;
        let slope = (n.y.abs() / flat).min(MOST_SLOPE_GAP);
        let gap = width * (MARK_GAP + 0.5 * slope);
        let inner = Vec64::new(sample.point.x, height, sample.point.z) + out * gap;
        let outer = inner + out * (MARK_DEPTH * width);
        let half = Vec64::new(0.0, 0.5 * width, 0.0);
        for p in [inner - half, outer - half, outer + half, inner + half] {
            mesh.positions.push(narrow(p));
            mesh.normals.push(narrow(out));
            mesh.colors.push(color);
        }
    }
    let start = mesh.indices.len();
    let ring = |i: usize, j: usize| base + (4 * i + j % 4) as u32;
    for i in 0..samples.len() - 1 {
        for j in 0..4 {
            let (a, b) = (ring(i, j), ring(i, j + 1));
            let (c, d) = (ring(i + 1, j + 1), ring(i + 1, j));
            mesh.indices.push([a, b, c]);
            mesh.indices.push([a, c, d]);
        }
    }
    let last = samples.len() - 1;
    mesh.indices.push([ring(0, 0), ring(0, 2), ring(0, 1)]);
    mesh.indices.push([ring(0, 0), ring(0, 3), ring(0, 2)]);
    mesh.indices
        .push([ring(last, 0), ring(last, 1), ring(last, 2)]);
    mesh.indices
        .push([ring(last, 0), ring(last, 2), ring(last, 3)]);
    // The winding depends on which way the loop runs: turn the tube outward if it is not.
    let tube = &mut mesh.indices[start..];
    let six_volume: f64 = tube
        .iter()
        .map(|t| {
            let p = t.map(|i| mesh.positions[i as usize].widen());
            p[0].dot(p[1].cross(p[2]))
        })
        .sum();
    if six_volume < 0.0 {
        tube.iter_mut().for_each(|t| t.swap(1, 2));
    }
}
