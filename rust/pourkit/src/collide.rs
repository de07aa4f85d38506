//! The one module that calls parry3d: the path of each falling particle in a step, from its
//! old to its new position, against what it can hit (the ground, container cavities). Testing
//! the path rather than the end point is what keeps fast liquid from tunnelling at large time
//! steps; testing it in each container's moving frame is what lets a moving cup catch a stream.

use glam::Vec3;
use parry3d::query::{PointQueryWithLocation, Ray, RayCast};
use parry3d::shape::{FeatureId, HalfSpace, TriMesh, TriMeshFlags};

/// The first pair of triangles (by index) that cross: an edge of one passes through the inside
/// of the other, so the surface passes through itself. Triangles that share a vertex, or only
/// touch (a pinch where vertices nearly meet, as in a cone with a tiny bottom), do not count.
/// Only pairs whose boxes overlap (found by the mesh's own tree) are tested, so this is about
/// `F log F` for `F` triangles.
fn crossing(mesh: &TriMesh) -> Option<(u32, u32)> {
    let corners = mesh.indices();
    for (i, triangle) in mesh.triangles().enumerate() {
        let i = i as u32;
        let mut candidates: Vec<u32> = mesh
            .bvh()
            .intersect_aabb(&triangle.local_aabb())
            .filter(|&j| j > i)
            .collect();
        candidates.sort_unstable();
        for j in candidates {
            let shares = corners[j as usize]
                .iter()
                .any(|v| corners[i as usize].contains(v));
            let other = mesh.triangle(j);
            if !shares && (pierces(&triangle, &other) || pierces(&other, &triangle)) {
                return Some((i, j));
            }
        }
    }
    None
}

/// Whether an edge of `a` passes through `b` away from the edge's ends (by more than a
/// thousandth of the edge, so ends that merely touch `b` do not count).
fn pierces(a: &parry3d::shape::Triangle, b: &parry3d::shape::Triangle) -> bool {
    const ENDS: f32 = 1e-3;
    [(a.a, a.b), (a.b, a.c), (a.c, a.a)]
        .into_iter()
        .any(|(from, to)| {
            let ray = Ray::new(from, to - from);
            b.cast_local_ray(&ray, 1.0, true)
                .is_some_and(|t| t > ENDS && t < 1.0 - ENDS)
        })
}

/// The ground: everything at or below `height` is spilled liquid. Saved as its height.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(from = "f32", into = "f32")]
pub(crate) struct Ground {
    height: f32,
    shape: HalfSpace,
}

impl From<f32> for Ground {
    fn from(height: f32) -> Self {
        Self::new(height)
    }
}

impl From<Ground> for f32 {
    fn from(ground: Ground) -> Self {
        ground.height
    }
}

impl Ground {
    pub fn new(height: f32) -> Self {
        Self {
            height,
            shape: HalfSpace::new(Vec3::Y),
        }
    }

    /// Its height, m (world).
    pub fn height(&self) -> f32 {
        self.height
    }

    /// Where on the path `from -> to` the particle first touches the ground, as a fraction of
    /// the path in `[0, 1]`; `Some(0.0)` when it starts under it.
    #[inline]
    pub fn hit_fraction(&self, from: Vec3, to: Vec3) -> Option<f32> {
        if from.y > self.height && to.y > self.height {
            return None; // The common case, without building a ray.
        }
        let lift = Vec3::new(0.0, self.height, 0.0);
        let ray = Ray::new(from - lift, to - from);
        self.shape.cast_local_ray(&ray, 1.0, true)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_path_through_the_ground_hits_it_where_it_crosses() {
        let g = Ground::new(0.5);
        let t = g.hit_fraction(Vec3::new(0.0, 1.0, 0.0), Vec3::new(1.0, 0.0, 0.0));
        assert_eq!(t, Some(0.5));
        assert_eq!(
            g.hit_fraction(Vec3::new(0.0, 0.2, 0.0), Vec3::new(0.0, 0.1, 0.0)),
            Some(0.0)
        );
        assert_eq!(
            g.hit_fraction(Vec3::new(0.0, 0.7, 0.0), Vec3::new(0.0, 0.6, 0.0)),
            None
        );
    }

    #[test]
    fn the_grid_finds_exactly_the_boxes_a_path_overlaps() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_pcg::Pcg64Mcg::seed_from_u64(3);
        // Cups on a grid, a few far off, one tank ten times their size, a few stacked.
        let mut boxes: Vec<(Vec3, Vec3)> = (0..200)
            .map(|i| {
                let lo = Vec3::new((i % 15) as f32 * 0.2, 0.0, (i / 15) as f32 * 0.2);
                (lo, lo + Vec3::new(0.08, 0.1, 0.08))
            })
            .collect();
        boxes.push((Vec3::new(0.5, 0.0, 0.5), Vec3::new(1.5, 0.4, 1.3)));
        boxes.push((Vec3::new(50.0, 1.0, -40.0), Vec3::new(50.1, 1.1, -39.9)));
        boxes.push((Vec3::new(0.0, 0.2, 0.0), Vec3::new(0.08, 0.3, 0.08)));
        let mut broadphase = Broadphase::default();
        broadphase.update(boxes.iter().copied());
        assert!(!broadphase.is_exhaustive());
        let mut out = Vec::new();
        for _ in 0..20_000 {
            let mut point = || {
                let s = Vec3::new(rng.random(), rng.random(), rng.random());
                Vec3::new(-1.0, -0.2, -1.0) + s * Vec3::new(5.0, 0.8, 5.0)
            };
            let (from, other, far) = (point(), point(), point().x < 0.0);
            // Mostly a step's short path; now and then one across the world.
            let to = if far {
                other
            } else {
                from + (other - from) * 0.02
            };
            broadphase.candidates(from, to, &mut out);
            let path = (from.min(to), from.max(to));
            let expected: Vec<u32> = (0..boxes.len() as u32)
                .filter(|&i| overlap(boxes[i as usize], path))
                .collect();
            assert_eq!(out, expected, "{from} -> {to}");
        }
        // A path to the far cup finds it.
        let far = (
            Vec3::new(50.05, 1.5, -39.95),
            Vec3::new(50.05, 1.05, -39.95),
        );
        broadphase.candidates(far.0, far.1, &mut out);
        assert_eq!(out, vec![201]);
    }

    #[test]
    fn a_path_in_the_column_meets_the_opening_where_a_ray_cast_does() {
        use crate::container::Cavity;
        use rand::{Rng, SeedableRng};
        let mut rng = rand_pcg::Pcg64Mcg::seed_from_u64(11);
        let shapes = [
            ("cup", Cavity::cup(0.04, 0.1, 64).expect("cup"), true),
            (
                "cone",
                Cavity::cone(0.02, 0.05, 0.1, 32).expect("cone"),
                true,
            ),
            (
                "box",
                Cavity::cuboid(Vec3::new(0.1, 0.05, 0.2)).expect("box"),
                true,
            ),
            // Its rim dips at the spout: no one plane.
            (
                "beaker",
                Cavity::beaker(0.045, 0.1, 0.008, 64).expect("beaker"),
                false,
            ),
        ];
        for (name, cavity, has) in &shapes {
            let collider = cavity.collider();
            assert_eq!(collider.column.is_some(), *has, "{name}");
            let Some(column) = collider.column else {
                continue;
            };
            let top = collider.bounds().1.y + 0.05;
            let (mut met, mut left) = (0, 0);
            for _ in 0..4000 {
                let mut point = || {
                    let s = Vec3::new(rng.random(), rng.random(), rng.random());
                    let hi = Vec3::new(column.hi.x, top, column.hi.z);
                    column.lo + (hi - column.lo) * s
                };
                let (from, to) = (point(), point());
                let expected = {
                    let ray = Ray::new(from, to - from);
                    collider
                        .mesh
                        .cast_local_ray_and_get_normal(&ray, 1.0, false)
                };
                let hit = collider.first_hit(from, to);
                assert_eq!(hit.is_some(), expected.is_some(), "{name}: {from} -> {to}");
                let (Some(hit), Some(expected)) = (hit, expected) else {
                    continue;
                };
                let FeatureId::Face(face) = expected.feature else {
                    panic!("a face");
                };
                let face = face as usize % collider.normals.len();
                assert!(collider.opening[face] && hit.opening, "{name}: the opening");
                assert!(
                    (hit.fraction - expected.time_of_impact).abs() < 1e-5,
                    "{name}"
                );
                assert!(hit.normal.dot(collider.normals[face]) > 0.9999, "{name}");
                assert_eq!(hit.entering, (to - from).dot(collider.normals[face]) < 0.0);
                if hit.entering { met += 1 } else { left += 1 }
            }
            assert!(met > 200 && left > 200, "{name}: {met} in, {left} out");
        }
    }

    #[test]
    fn no_ray_cast_is_skipped_that_would_hit() {
        use crate::container::Cavity;
        use rand::{Rng, SeedableRng};
        let shapes = [
            Cavity::cup(0.04, 0.1, 64).expect("cup"),
            Cavity::beaker(0.045, 0.1, 0.008, 64).expect("beaker"),
            Cavity::cone(0.02, 0.05, 0.1, 32).expect("cone"),
            Cavity::cuboid(Vec3::new(0.1, 0.05, 0.2)).expect("box"),
        ];
        let mut rng = rand_pcg::Pcg64Mcg::seed_from_u64(7);
        for cavity in &shapes {
            let collider = cavity.collider();
            let (lo, hi) = collider.clear.expect("a clear box in the middle");
            let (b_lo, b_hi) = collider.bounds();
            // It fills most of the height (down to a beaker's spout), and some of the width
            // (a quarter of a cone's, whose faces' bounds reach in to its narrow bottom).
            assert!((hi - lo).y > 0.85 * (b_hi - b_lo).y, "{lo} {hi}");
            assert!((hi - lo).x > 0.25 * (b_hi - b_lo).x, "{lo} {hi}");
            for _ in 0..2000 {
                let mut point = || {
                    let s = Vec3::new(rng.random(), rng.random(), rng.random());
                    lo + (hi - lo) * s
                };
                let (from, to) = (point(), point());
                let ray = Ray::new(from, to - from);
                assert!(collider.mesh.cast_local_ray(&ray, 1.0, false).is_none());
                assert!(collider.first_hit(from, to).is_none());
            }
        }
    }
}

/// A container's cavity as parry sees it: the closed mesh, which faces are its opening, and
/// outward face normals, all in the container's frame.
#[derive(Debug, Clone)]
pub(crate) struct CavityCollider {
    mesh: TriMesh,
    opening: Vec<bool>,
    normals: Vec<Vec3>,
    /// The mesh's bounds, grown a little: a path that misses them needs no ray cast.
    bounds: (Vec3, Vec3),
    /// The mesh's bounds, grown only by rounding: a point outside them is not inside the
    /// cavity, without a projection on the mesh (liquid probed just above a rim).
    tight: (Vec3, Vec3),
    /// A box that no face comes near, if there is one (see [`clear_box`]): a path within it
    /// crosses no face either, so it needs no ray cast. Liquid falling through the middle of a
    /// cup toward its surface is about half the paths that a pour tests.
    clear: Option<(Vec3, Vec3)>,
    /// Where the opening is flat, the clear box's column up through it, if no wall comes near
    /// it: see [`Column`].
    column: Option<Column>,
}

/// The column over a cavity's clear box (its x and z, from its bottom up), when no wall face's
/// bounds come within the margin of it and the opening is one plane: a path in it can meet only
/// the opening, and meets it where it crosses that plane, found without a ray cast. Liquid
/// falling into a cup through its opening, the paths a pour tests most, takes this way.
#[derive(Debug, Clone, Copy)]
struct Column {
    lo: Vec3,
    /// Its top, far above the cavity: only x and z bound it.
    hi: Vec3,
    /// A point of the opening's plane, and its unit outward normal.
    point: Vec3,
    normal: Vec3,
}

impl Column {
    /// The column of `clear` in the cavity of `faces` (with their bounds and whether each is
    /// opening), if there is one (see [`Column`]). Normals are the faces' outward unit normals.
    fn new(
        clear: (Vec3, Vec3),
        faces: &[(Vec3, Vec3)],
        (opening, normals): (&[bool], &[Vec3]),
        mut corners: impl Iterator<Item = Vec3>,
        margin: f32,
    ) -> Option<Self> {
        let first = opening.iter().position(|&o| o)?;
        let normal = normals[first];
        // A corner of the first opening face: on the plane, as its bounds' corner need not be.
        let point = corners.next()?;
        let flat = opening
            .iter()
            .zip(normals)
            .all(|(&o, n)| !o || n.dot(normal) > 1.0 - 1e-6)
            && corners.all(|c| (c - point).dot(normal).abs() <= margin * 1e-2);
        let (lo, hi) = (clear.0, Vec3::new(clear.1.x, f32::MAX, clear.1.z));
        let walls_apart = faces.iter().zip(opening).all(|(&(a, b), &o)| {
            o || (a - Vec3::splat(margin)).cmpgt(hi).any()
                || (b + Vec3::splat(margin)).cmplt(lo).any()
        });
        (flat && walls_apart && normal.length() > 0.5).then_some(Self {
            lo,
            hi,
            point,
            normal,
        })
    }

    /// Whether the path `from -> to` lies in the column.
    fn holds(&self, from: Vec3, to: Vec3) -> bool {
        from.min(to).cmpge(self.lo).all() && from.max(to).cmple(self.hi).all()
    }

    /// Where the path `from -> to`, in the column, crosses the opening, if it does.
    fn hit(&self, from: Vec3, to: Vec3) -> Option<SurfaceHit> {
        let (a, b) = (
            (from - self.point).dot(self.normal),
            (to - self.point).dot(self.normal),
        );
        if a == b || (a > 0.0 && b > 0.0) || (a < 0.0 && b < 0.0) {
            return None;
        }
        let fraction = (a / (a - b)).clamp(0.0, 1.0);
        let dir = to - from;
        Some(SurfaceHit {
            fraction,
            point: from + dir * fraction,
            normal: self.normal,
            opening: true,
            entering: dir.dot(self.normal) < 0.0,
        })
    }
}

/// Where a path first meets a cavity's surface.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct SurfaceHit {
    /// Fraction of the path, in `[0, 1]`.
    pub fraction: f32,
    /// The point, container frame, m.
    pub point: Vec3,
    /// Outward normal of the face hit, container frame.
    pub normal: Vec3,
    /// Whether the face is part of the opening (else it is wall).
    pub opening: bool,
    /// Whether the path goes from outside the cavity to inside it there.
    pub entering: bool,
}

impl CavityCollider {
    /// The collider of the closed mesh of `vertices` and `triangles` (a cavity's solid) whose
    /// triangles flagged in `opening` are its opening. Built from slices, so this module needs
    /// nothing of `container`.
    ///
    /// # Errors
    /// parry refuses the mesh (it was validated as a closed mesh already, so this is rare).
    pub fn new(
        vertices: &[Vec3],
        triangles: &[[u32; 3]],
        opening: &[bool],
    ) -> Result<Self, crate::PourError> {
        let vertices = vertices.to_vec();
        let triangles = triangles.to_vec();
        let normals: Vec<Vec3> = triangles
            .iter()
            .map(|t| {
                let [a, b, c] = t.map(|i| vertices[i as usize]);
                (b - a).cross(c - a).normalize_or_zero()
            })
            .collect();
        let opening = opening.to_vec();
        let (lo, hi) = vertices.iter().fold(
            (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY)),
            |(lo, hi), &v| (lo.min(v), hi.max(v)),
        );
        let margin = Vec3::splat(1e-3 + 1e-4 * (hi - lo).max_element());
        let rounding = Vec3::splat(1e-6 * (hi - lo).max_element().max(1.0));
        let faces: Vec<(Vec3, Vec3)> = triangles
            .iter()
            .map(|t| {
                let [a, b, c] = t.map(|i| vertices[i as usize]);
                (a.min(b).min(c), a.max(b).max(c))
            })
            .collect();
        let clearance = 1e-4 * (hi - lo).max_element();
        let clear = clear_box(&faces, (lo, hi), clearance);
        let opening_corners = triangles
            .iter()
            .zip(&opening)
            .filter(|&(_, &o)| o)
            .flat_map(|(t, _)| t.map(|i| vertices[i as usize]));
        let column = clear.and_then(|clear| {
            let opening = (opening.as_slice(), normals.as_slice());
            Column::new(clear, &faces, opening, opening_corners, clearance)
        });
        // Oriented: parry keeps pseudo-normals, so it can tell a point inside the cavity.
        let mesh =
            TriMesh::with_flags(vertices, triangles, TriMeshFlags::ORIENTED).map_err(|e| {
                crate::PourError::BadMesh {
                    reason: format!("parry refused the mesh: {e:?}"),
                }
            })?;
        if let Some((a, b)) = crossing(&mesh) {
            let corners = |t: u32| mesh.indices()[t as usize];
            return Err(crate::PourError::BadMesh {
                reason: format!(
                    "triangles {a} (vertices {:?}) and {b} (vertices {:?}) intersect: a cavity's \
                     surface must not cross itself (its volume would be wrong)",
                    corners(a),
                    corners(b)
                ),
            });
        }
        Ok(Self {
            mesh,
            opening,
            normals,
            bounds: (lo - margin, hi + margin),
            tight: (lo - rounding, hi + rounding),
            clear,
            column,
        })
    }

    /// The cavity's bounds in the container's frame (grown by a small margin).
    pub fn bounds(&self) -> (Vec3, Vec3) {
        self.bounds
    }

    /// Whether the segment's bounding box overlaps the cavity's.
    #[inline]
    fn near(&self, from: Vec3, to: Vec3) -> bool {
        let (lo, hi) = self.bounds;
        from.min(to).cmple(hi).all() && from.max(to).cmpge(lo).all()
    }

    /// If `point` (container frame) lies inside the cavity: the nearest point of its surface,
    /// that face's outward normal, and whether the face is part of the opening.
    ///
    /// A ray cast can slip between two triangles exactly at their shared edge; this catches
    /// what did, so nothing ends a step inside a wall it did not come in through.
    pub fn inside(&self, point: Vec3) -> Option<(Vec3, Vec3, bool)> {
        let (lo, hi) = self.tight;
        if !(point.cmpge(lo).all() && point.cmple(hi).all()) {
            return None;
        }
        let (projection, (face, _)) = self.mesh.project_local_point_and_get_location(point, false);
        let face = (face as usize) % self.normals.len();
        projection
            .is_inside
            .then(|| (projection.point, self.normals[face], self.opening[face]))
    }

    /// The first face the path `from -> to` (container frame) crosses, if any.
    pub fn first_hit(&self, from: Vec3, to: Vec3) -> Option<SurfaceHit> {
        if !self.near(from, to) || from == to {
            return None;
        }
        if let Some((lo, hi)) = self.clear
            && from.min(to).cmpge(lo).all()
            && from.max(to).cmple(hi).all()
        {
            return None;
        }
        if let Some(column) = &self.column
            && column.holds(from, to)
        {
            return column.hit(from, to);
        }
        let dir = to - from;
        let ray = Ray::new(from, dir);
        let hit = self.mesh.cast_local_ray_and_get_normal(&ray, 1.0, false)?;
        let FeatureId::Face(face) = hit.feature else {
            return None;
        };
        let face = (face as usize) % self.normals.len();
        let normal = self.normals[face];
        Some(SurfaceHit {
            fraction: hit.time_of_impact,
            point: from + dir * hit.time_of_impact,
            normal,
            opening: self.opening[face],
            entering: dir.dot(normal) < 0.0,
        })
    }
}

/// A box inside `bounds` that keeps at least `margin` from the bounds of every face in `faces`,
/// grown from the middle of `bounds`: first across (x and z in proportion, as far as the walls
/// let it), then down and up (to the floor and the opening, for an upright container). `None`
/// when the middle itself is near a face.
///
/// A path inside it cannot cross a face: any point of a face lies in that face's bounds, which
/// stay `margin` away, far more than the rounding of a ray cast.
fn clear_box(faces: &[(Vec3, Vec3)], bounds: (Vec3, Vec3), margin: f32) -> Option<(Vec3, Vec3)> {
    let free = |lo: Vec3, hi: Vec3| {
        faces.iter().all(|&(a, b)| {
            (a - Vec3::splat(margin)).cmpgt(hi).any() || (b + Vec3::splat(margin)).cmplt(lo).any()
        })
    };
    let (middle, half) = ((bounds.0 + bounds.1) * 0.5, (bounds.1 - bounds.0) * 0.5);
    let across = |s: f32| {
        let reach = half * Vec3::new(s, 0.0, s);
        (middle - reach, middle + reach)
    };
    let s = largest(|s| {
        let (lo, hi) = across(s);
        free(lo, hi)
    })?;
    let (lo, hi) = across(s);
    let down = largest(|s| free(lo - Vec3::Y * (s * half.y), hi))?;
    let lo = lo - Vec3::Y * (down * half.y);
    let up = largest(|s| free(lo, hi + Vec3::Y * (s * half.y)))?;
    let hi = hi + Vec3::Y * (up * half.y);
    (lo.cmplt(hi).all()).then_some((lo, hi))
}

/// The largest `s` in `[0, 1]` (to about 1e-6) where `fits(s)`, for a `fits` that holds up to
/// some value and not beyond; `None` when it does not hold at 0.
fn largest(fits: impl Fn(f32) -> bool) -> Option<f32> {
    if !fits(0.0) {
        return None;
    }
    if fits(1.0) {
        return Some(1.0);
    }
    let (mut yes, mut no) = (0.0f32, 1.0f32);
    for _ in 0..20 {
        let s = 0.5 * (yes + no);
        if fits(s) { yes = s } else { no = s }
    }
    Some(yes)
}

/// Which containers a particle's path may meet, so a world of many cups tests each path against
/// the few near it rather than all of them: a grid over the ground (x and z) of each container's
/// bounds swept from its previous to its current pose. The world keeps it from step to step and
/// rebuilds it only when some bounds change, since containers mostly stand still.
///
/// A grid rather than a tree: a path's candidates are then the few containers listed in the one
/// to four cells under its box, found in constant time however many containers there are (a
/// tree's walk grows with their number, and was a sixth of a step of 1,000 taps into 1,000
/// cups), and it is rebuilt in linear time when containers move.
#[derive(Debug, Clone, Default)]
pub(crate) struct Broadphase {
    /// The bounds the grid was built over, in container order.
    swept: Vec<(Vec3, Vec3)>,
    /// The grid, when there are enough containers for one.
    grid: Option<Grid>,
}

/// Below this many containers, testing each is cheaper than building a grid.
const BROADPHASE_MIN_CONTAINERS: usize = 8;

/// Cells a grid may have, per container: a world of a few cups far apart gets coarse cells
/// rather than a large empty grid.
const CELLS_PER_CONTAINER: usize = 4;

/// Entries (a container listed in a cell) a grid may have, per container, before its cells are
/// made coarser: a container much larger than the rest is listed in few cells.
const ENTRIES_PER_CONTAINER: usize = 16;

/// Containers listed by the cells of a square grid over x and z: cell `(i, k)` covers
/// `origin + cell · (i..i+1, k..k+1)`; `starts[c]..starts[c + 1]` are cell `c`'s entries in
/// `entries` (cells row by row, `c = k · columns + i`).
#[derive(Debug, Clone)]
struct Grid {
    /// The bounds of all containers (a path outside them has no candidates).
    all: (Vec3, Vec3),
    origin: (f32, f32),
    cell: f32,
    columns: usize,
    rows: usize,
    starts: Vec<u32>,
    entries: Vec<u32>,
}

impl Grid {
    /// The grid of `swept` (at least one box), its cell the median container's width, made
    /// coarser until it is within [`CELLS_PER_CONTAINER`] and [`ENTRIES_PER_CONTAINER`].
    fn new(swept: &[(Vec3, Vec3)]) -> Self {
        let all = swept.iter().fold(
            (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY)),
            |(lo, hi), &(a, b)| (lo.min(a), hi.max(b)),
        );
        let mut widths: Vec<f32> = swept
            .iter()
            .map(|&(lo, hi)| (hi - lo).x.max((hi - lo).z))
            .collect();
        let middle = widths.len() / 2;
        let median = *widths.select_nth_unstable_by(middle, f32::total_cmp).1;
        let span = (all.1 - all.0).x.max((all.1 - all.0).z);
        // Neither finer than a millionth of the whole (so the counts fit) nor zero.
        let mut cell = median.max(span * 1e-6).max(f32::MIN_POSITIVE);
        let n = swept.len();
        loop {
            let grid = Self::with_cell(swept, all, cell, n * CELLS_PER_CONTAINER);
            if let Some(grid) = grid.filter(|g| g.entries.len() <= n * ENTRIES_PER_CONTAINER) {
                return grid;
            }
            cell *= 2.0;
        }
    }

    /// The grid of cell `cell`, or `None` if it would have more than `most` cells (or more
    /// entries than [`ENTRIES_PER_CONTAINER`] allows, counted before they are listed).
    fn with_cell(
        swept: &[(Vec3, Vec3)],
        all: (Vec3, Vec3),
        cell: f32,
        most: usize,
    ) -> Option<Self> {
        let count = |extent: f32| (extent / cell).floor() as usize + 1;
        let (columns, rows) = (count((all.1 - all.0).x), count((all.1 - all.0).z));
        if columns.checked_mul(rows).is_none_or(|cells| cells > most) {
            return None;
        }
        let mut grid = Self {
            all,
            origin: (all.0.x, all.0.z),
            cell,
            columns,
            rows,
            starts: vec![0; columns * rows + 1],
            entries: Vec::new(),
        };
        let mut listed = 0usize;
        for &(lo, hi) in swept {
            for c in grid.listing(lo, hi) {
                grid.starts[c + 1] += 1;
                listed += 1;
            }
        }
        if listed > swept.len() * ENTRIES_PER_CONTAINER {
            return None;
        }
        for c in 0..columns * rows {
            grid.starts[c + 1] += grid.starts[c];
        }
        let mut next = grid.starts.clone();
        grid.entries = vec![0; listed];
        for (index, &(lo, hi)) in swept.iter().enumerate() {
            for c in grid.listing(lo, hi) {
                grid.entries[next[c] as usize] = index as u32;
                next[c] += 1;
            }
        }
        Some(grid)
    }

    /// The cells that list a container of bounds `lo..hi`: those its box touches, row by row.
    fn listing(&self, lo: Vec3, hi: Vec3) -> impl Iterator<Item = usize> + use<> {
        let ((i0, i1), (k0, k1)) = self.cells(lo, hi);
        let columns = self.columns;
        (k0..=k1).flat_map(move |k| (i0..=i1).map(move |i| k * columns + i))
    }

    /// The columns and rows (first and last, inclusive) that the box `lo..hi` touches, clamped
    /// to the grid.
    fn cells(&self, lo: Vec3, hi: Vec3) -> ((usize, usize), (usize, usize)) {
        // Truncation is the floor of a number at least 0 (and needs no call to libm), and `as`
        // saturates: a coordinate far outside (or not a number) clamps to an edge.
        let index = |v: f32, origin: f32, last: usize| {
            (((v - origin) / self.cell).max(0.0) as usize).min(last)
        };
        let (x0, z0) = self.origin;
        (
            (
                index(lo.x, x0, self.columns - 1),
                index(hi.x, x0, self.columns - 1),
            ),
            (
                index(lo.z, z0, self.rows - 1),
                index(hi.z, z0, self.rows - 1),
            ),
        )
    }
}

impl Broadphase {
    /// Takes each container's world bounds over the step, in container order, and rebuilds the
    /// grid unless they equal those it was built over. The candidates of a path depend only on
    /// the bounds (they are sorted), not on the grid's cells, so keeping it changes nothing.
    pub fn update(&mut self, swept: impl Iterator<Item = (Vec3, Vec3)>) {
        let swept: Vec<(Vec3, Vec3)> = swept.collect();
        if swept == self.swept {
            return;
        }
        self.swept = swept;
        self.grid = (self.swept.len() >= BROADPHASE_MIN_CONTAINERS).then(|| Grid::new(&self.swept));
    }

    /// Whether every container is a candidate (too few for a grid).
    pub fn is_exhaustive(&self) -> bool {
        self.grid.is_none()
    }

    /// The indices (in container order, ascending) of containers whose bounds overlap the box
    /// `lo..hi`: [`Broadphase::candidates`] of a box, tested against each container's bounds
    /// also when there are few.
    pub fn overlapping(&self, lo: Vec3, hi: Vec3, out: &mut Vec<u32>) {
        self.candidates(lo, hi, out);
        if self.grid.is_none() {
            out.retain(|&i| overlap(self.swept[i as usize], (lo, hi)));
        }
    }

    /// The indices (in container order, ascending) of containers whose bounds the path
    /// `from -> to` overlaps; every container when there are few.
    pub fn candidates(&self, from: Vec3, to: Vec3, out: &mut Vec<u32>) {
        out.clear();
        let Some(grid) = &self.grid else {
            out.extend(0..self.swept.len() as u32);
            return;
        };
        let path = (from.min(to), from.max(to));
        if !overlap(grid.all, path) {
            return; // Far from every container (most of a stream): no cells.
        }
        let ((i0, i1), (k0, k1)) = grid.cells(path.0, path.1);
        for k in k0..=k1 {
            let row = k * grid.columns;
            let listed = grid.starts[row + i0] as usize..grid.starts[row + i1 + 1] as usize;
            let near = grid.entries[listed].iter().copied();
            out.extend(near.filter(|&i| overlap(self.swept[i as usize], path)));
        }
        if (i0, k0) != (i1, k1) {
            // A cell lists its containers in order; a container listed in more than one of the
            // cells is listed once.
            out.sort_unstable();
            out.dedup();
        }
    }
}

/// Whether the boxes `a` and `b` overlap (touching counts).
fn overlap(a: (Vec3, Vec3), b: (Vec3, Vec3)) -> bool {
    a.0.cmple(b.1).all() && b.0.cmple(a.1).all()
}

/// The eight corners of the box `(lo, hi)`: corner `i` takes x from bit 0, y from bit 1, z
/// from bit 2 (low for 0, high for 1).
pub(crate) fn box_corners((lo, hi): (Vec3, Vec3)) -> impl Iterator<Item = Vec3> {
    (0..8).map(move |i| {
        Vec3::new(
            if i & 1 == 0 { lo.x } else { hi.x },
            if i & 2 == 0 { lo.y } else { hi.y },
            if i & 4 == 0 { lo.z } else { hi.z },
        )
    })
}

/// World bounds of local bounds `(lo, hi)` under `pose`.
pub(crate) fn world_bounds(pose: &crate::Pose, bounds: (Vec3, Vec3)) -> (Vec3, Vec3) {
    let mut out = (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY));
    for corner in box_corners(bounds) {
        let p = pose.point_in_world(corner);
        out = (out.0.min(p), out.1.max(p));
    }
    out
}
