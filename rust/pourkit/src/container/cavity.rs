//! [`Solid`], a validated closed triangle mesh, and [`Cavity`], a solid whose top faces are an
//! opening with a rim around them.
//!
//! The mesh is checked once, when it is made, so that every later query can trust it: each edge
//! is shared by exactly two triangles running along it in opposite directions (a closed,
//! consistently oriented surface), so the divergence theorem turns the enclosed volume into a
//! sum over triangles of signed tetrahedra against any fixed point (Lien & Kajiya, "A symbolic
//! method for calculating the integral properties of arbitrary nonconvex polyhedra", IEEE
//! CG&A 4(10), 1984). The per-triangle terms of that sum are kept, because the volume below a
//! plane ([`level`](super::level)) reuses them.

use std::collections::{BTreeMap, BTreeSet};
use std::ops::{Add, Div, Index, Mul, Neg, Sub};

use glam::Vec3;

use super::level::Sweep;
use crate::collide::CavityCollider;
use crate::error::PourError;

/// A triangle narrower than this fraction of its longest edge has zero area: it cannot carry
/// an orientation, and it usually means two vertices were welded by mistake.
const DEGENERATE: f64 = 1e-12;
/// Smallest volume accepted, m³ (a cube 0.1 mm on a side).
const MIN_VOLUME: f64 = 1e-12;
/// Smallest volume accepted, as a fraction of the cube on the bounding box's diagonal: below
/// it the mesh is flat, or two opposite shells cancel.
const MIN_VOLUME_OF_BOX: f64 = 1e-9;

/// A closed, consistently oriented triangle mesh (outward normals), and the volume it encloses.
///
/// Coordinates are f32 in the solid's own frame, m; volumes are f64, m³.
///
/// ```
/// use pourkit::Solid;
/// use pourkit::glam::Vec3;
/// // A unit right tetrahedron: 1/6 m³.
/// let vertices = vec![Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::Z];
/// let solid = Solid::from_mesh(vertices, vec![[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]])?;
/// assert!((solid.volume() - 1.0 / 6.0).abs() < 1e-15);
/// assert!((solid.volume_below(Vec3::Y, 0.5) - (1.0 / 6.0) * (1.0 - 0.125)).abs() < 1e-15);
/// # Ok::<(), pourkit::PourError>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Solid {
    vertices: Vec<Vec3>,
    triangles: Vec<[u32; 3]>,
    volume: f64,
    /// Mean of the used vertices: the fixed point of the per-triangle terms, so that they stay
    /// small and the sum keeps its precision wherever the solid sits.
    pub(crate) centre: Vec64,
    /// The vertices that some triangle uses, in f64: an unused vertex would otherwise count as
    /// the solid's lowest or highest point.
    pub(crate) points: Vec<Vec64>,
    /// The triangles, indexing `points`.
    pub(crate) corners: Vec<[u32; 3]>,
    /// Per triangle, `(a - centre) · N`: six times the signed tetrahedron it makes with the
    /// centre.
    pub(crate) moments: Vec<f64>,
    /// Per triangle, `N = (b - a) × (c - a)`: twice its outward area vector.
    pub(crate) area_vectors: Vec<Vec64>,
    /// The solid seen along its own +Y, made once: a container stands upright most of the
    /// time, and making a sweep costs more than the pass over it that solves a level.
    pub(super) upright: Sweep,
}

fn bad(reason: String) -> PourError {
    PourError::BadMesh { reason }
}

impl Solid {
    /// Validates a closed mesh and takes it.
    ///
    /// A mesh oriented inward (negative volume) but otherwise valid is accepted and flipped,
    /// so [`triangles`](Self::triangles) may differ from the input in the order of each
    /// triangle's last two corners. Vertices that no triangle uses are kept but play no part.
    ///
    /// # Errors
    /// [`PourError::BadMesh`], with the index at fault, for: no triangles; a vertex index out of
    /// range; a non-finite vertex; a triangle of zero area; an edge not shared by exactly two
    /// triangles (not watertight); two triangles running along an edge in the same direction
    /// (inconsistent orientation); a volume under 1e-12 m³ or under 1e-9 of the cube on the
    /// bounding box's diagonal.
    pub fn from_mesh(vertices: Vec<Vec3>, mut triangles: Vec<[u32; 3]>) -> Result<Self, PourError> {
        if triangles.is_empty() {
            return Err(bad("the mesh has no triangles".into()));
        }
        let count = vertices.len();
        let mut used = vec![false; count];
        for (t, tri) in triangles.iter().enumerate() {
            for &i in tri {
                if i as usize >= count {
                    return Err(bad(format!(
                        "triangle {t} uses vertex {i}, but the mesh has only {count} vertices"
                    )));
                }
                used[i as usize] = true;
            }
        }
        if let Some(i) = (0..count).find(|&i| used[i] && !vertices[i].is_finite()) {
            return Err(bad(format!("vertex {i} is not finite: {}", vertices[i])));
        }
        let at = |i: u32| vertices[i as usize].widen();
        for (t, &[a, b, c]) in triangles.iter().enumerate() {
            let (pa, pb, pc) = (at(a), at(b), at(c));
            let longest = (pb - pa)
                .length_squared()
                .max((pc - pb).length_squared())
                .max((pa - pc).length_squared());
            if (pb - pa).cross(pc - pa).length() <= DEGENERATE * longest {
                return Err(bad(format!(
                    "triangle {t} (vertices {a}, {b}, {c}) has zero area"
                )));
            }
        }
        check_closed(&triangles)?;

        // The used vertices, renumbered, and their mean.
        let mut renumber = vec![u32::MAX; count];
        let mut points = Vec::new();
        for i in 0..count {
            if used[i] {
                renumber[i] = points.len() as u32;
                points.push(vertices[i].widen());
            }
        }
        let centre = points.iter().copied().sum::<Vec64>() / points.len() as f64;
        let (low, high) = points
            .iter()
            .fold((Vec64::INFINITY, Vec64::NEG_INFINITY), |(low, high), p| {
                (low.min(*p), high.max(*p))
            });

        let mut corners: Vec<[u32; 3]> = triangles
            .iter()
            .map(|tri| tri.map(|i| renumber[i as usize]))
            .collect();
        let mut area_vectors = Vec::with_capacity(corners.len());
        let mut moments = Vec::with_capacity(corners.len());
        for c in &corners {
            let [a, b, d] = c.map(|i| points[i as usize]);
            let n = (b - a).cross(d - a);
            area_vectors.push(n);
            moments.push((a - centre).dot(n));
        }
        let mut volume = moments.iter().sum::<f64>() / 6.0;

        let diagonal = (high - low).length();
        if !(volume.abs() >= MIN_VOLUME && volume.abs() >= MIN_VOLUME_OF_BOX * diagonal.powi(3)) {
            return Err(bad(format!(
                "the mesh encloses no volume ({volume:e} m³ inside a bounding box {diagonal:e} m \
                 across): it is flat, or made of shells that cancel"
            )));
        }
        if volume < 0.0 {
            // Inward-oriented: swap two corners of every triangle, which negates each term.
            for tri in triangles.iter_mut().chain(corners.iter_mut()) {
                tri.swap(1, 2);
            }
            area_vectors.iter_mut().for_each(|n| *n = -*n);
            moments.iter_mut().for_each(|m| *m = -*m);
            volume = -volume;
        }
        let mut solid = Self {
            vertices,
            triangles,
            volume,
            centre,
            points,
            corners,
            moments,
            area_vectors,
            upright: Sweep::default(),
        };
        solid.upright = Sweep::reused(&solid, Vec3::Y);
        Ok(solid)
    }

    /// The vertices, m, as given.
    #[must_use]
    pub fn vertices(&self) -> &[Vec3] {
        &self.vertices
    }

    /// The triangles, outward-oriented (counter-clockwise seen from outside).
    #[must_use]
    pub fn triangles(&self) -> &[[u32; 3]] {
        &self.triangles
    }

    /// The enclosed volume, m³ (> 0).
    #[must_use]
    pub fn volume(&self) -> f64 {
        self.volume
    }

    /// Volume, m³, of the part of the solid where `normal · x <= offset`.
    ///
    /// `normal` is meant to be a unit vector in the solid's frame, so that `offset` is a
    /// distance, m; any other length is taken as written (the half-space `normal · x <= offset`).
    /// A non-finite normal counts as the zero vector, which puts every point at height 0.
    /// Gives exactly 0 at and below the solid's lowest point, exactly [`volume`](Self::volume)
    /// at and above its highest, and rises monotonically between (up to rounding, 1e-15 of the
    /// volume). A NaN offset gives NaN.
    ///
    /// ```
    /// # use pourkit::glam::Vec3;
    /// let cup = pourkit::Cavity::cup(0.04, 0.1, 64)?;
    /// let half = cup.solid().volume_below(Vec3::Y, f64::from(0.1f32) / 2.0);
    /// assert!((half - 0.5 * cup.volume()).abs() < 1e-12 * cup.volume());
    /// # Ok::<(), pourkit::PourError>(())
    /// ```
    #[must_use]
    pub fn volume_below(&self, normal: Vec3, offset: f64) -> f64 {
        self.sweep(normal).volume_below(offset, self.volume)
    }

    /// Area, m², of the cross-section `normal · x = offset`: the derivative of
    /// [`volume_below`](Self::volume_below) in `offset` (for a non-unit normal, the area divided
    /// by its length).
    ///
    /// Where faces lie in the plane (a flat bottom or top), the area just above the plane is
    /// given, except at the solid's highest point, where it is the area just below: so the
    /// empty and the full level of an upright cup both report the cup's cross-section. Outside
    /// the solid it is 0.
    ///
    /// ```
    /// # use pourkit::glam::Vec3;
    /// let cup = pourkit::Cavity::cup(0.04, 0.1, 64)?;
    /// let area = cup.solid().section_area(Vec3::Y, 0.03);
    /// assert!((area - std::f64::consts::PI * 0.04f64.powi(2)).abs() < 1e-6 * area);
    /// # Ok::<(), pourkit::PourError>(())
    /// ```
    #[must_use]
    pub fn section_area(&self, normal: Vec3, offset: f64) -> f64 {
        self.sweep(normal).section_area(offset)
    }

    /// `(min, max)` of `normal · x` over the vertices that the triangles use, in f64.
    #[must_use]
    pub fn extent(&self, normal: Vec3) -> (f64, f64) {
        let n = plane_normal(normal);
        self.points
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(low, high), p| {
                let h = n.dot(*p);
                (low.min(h), high.max(h))
            })
    }
}

/// A 3-vector of f64, for the sums that need more than f32: this crate builds glam without its
/// f64 types, and the few operations below are all the queries use.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub(crate) struct Vec64 {
    pub(crate) x: f64,
    pub(crate) y: f64,
    pub(crate) z: f64,
}

impl Vec64 {
    pub(crate) const ZERO: Self = Self::new(0.0, 0.0, 0.0);
    pub(crate) const INFINITY: Self = Self::new(f64::INFINITY, f64::INFINITY, f64::INFINITY);
    pub(crate) const NEG_INFINITY: Self = Self::new(-f64::INFINITY, -f64::INFINITY, -f64::INFINITY);

    pub(crate) const fn new(x: f64, y: f64, z: f64) -> Self {
        Self { x, y, z }
    }

    pub(crate) fn dot(self, o: Self) -> f64 {
        self.x * o.x + self.y * o.y + self.z * o.z
    }

    pub(crate) fn cross(self, o: Self) -> Self {
        Self::new(
            self.y * o.z - self.z * o.y,
            self.z * o.x - self.x * o.z,
            self.x * o.y - self.y * o.x,
        )
    }

    pub(crate) fn length_squared(self) -> f64 {
        self.dot(self)
    }

    pub(crate) fn length(self) -> f64 {
        self.length_squared().sqrt()
    }

    pub(crate) fn min(self, o: Self) -> Self {
        Self::new(self.x.min(o.x), self.y.min(o.y), self.z.min(o.z))
    }

    pub(crate) fn max(self, o: Self) -> Self {
        Self::new(self.x.max(o.x), self.y.max(o.y), self.z.max(o.z))
    }

    pub(crate) fn is_finite(self) -> bool {
        self.x.is_finite() && self.y.is_finite() && self.z.is_finite()
    }
}

impl Add for Vec64 {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        Self::new(self.x + o.x, self.y + o.y, self.z + o.z)
    }
}

impl Sub for Vec64 {
    type Output = Self;
    fn sub(self, o: Self) -> Self {
        Self::new(self.x - o.x, self.y - o.y, self.z - o.z)
    }
}

impl Neg for Vec64 {
    type Output = Self;
    fn neg(self) -> Self {
        Self::new(-self.x, -self.y, -self.z)
    }
}

impl Mul<f64> for Vec64 {
    type Output = Self;
    fn mul(self, s: f64) -> Self {
        Self::new(self.x * s, self.y * s, self.z * s)
    }
}

impl Div<f64> for Vec64 {
    type Output = Self;
    fn div(self, s: f64) -> Self {
        Self::new(self.x / s, self.y / s, self.z / s)
    }
}

impl Index<usize> for Vec64 {
    type Output = f64;
    fn index(&self, i: usize) -> &f64 {
        match i {
            0 => &self.x,
            1 => &self.y,
            _ => &self.z,
        }
    }
}

impl std::iter::Sum for Vec64 {
    fn sum<I: Iterator<Item = Self>>(iter: I) -> Self {
        iter.fold(Self::ZERO, Add::add)
    }
}

/// An f32 vector's exact value in f64.
pub(crate) trait Widen {
    fn widen(self) -> Vec64;
}

impl Widen for Vec3 {
    fn widen(self) -> Vec64 {
        Vec64::new(f64::from(self.x), f64::from(self.y), f64::from(self.z))
    }
}

/// An f64 vector rounded to f32.
pub(crate) fn narrow(p: Vec64) -> Vec3 {
    Vec3::new(p.x as f32, p.y as f32, p.z as f32)
}

/// The plane normal used for heights: in f64, and zero where the input is not finite, so that
/// no NaN reaches a comparison.
pub(crate) fn plane_normal(normal: Vec3) -> Vec64 {
    let n = normal.widen();
    if n.is_finite() { n } else { Vec64::ZERO }
}

/// Checks every edge is shared by exactly two triangles that run along it in opposite
/// directions. Sorting the edges (rather than hashing them) makes the reported edge the same
/// on every run.
fn check_closed(triangles: &[[u32; 3]]) -> Result<(), PourError> {
    // (unordered edge, triangle, whether the triangle runs from the lower index to the higher)
    let mut edges: Vec<([u32; 2], u32, bool)> = Vec::with_capacity(3 * triangles.len());
    for (t, tri) in triangles.iter().enumerate() {
        for k in 0..3 {
            let (a, b) = (tri[k], tri[(k + 1) % 3]);
            edges.push(([a.min(b), a.max(b)], t as u32, a < b));
        }
    }
    edges.sort_unstable();
    for group in edges.chunk_by(|x, y| x.0 == y.0) {
        let [a, b] = group[0].0;
        if group.len() != 2 {
            let users: Vec<String> = group.iter().map(|e| e.1.to_string()).collect();
            return Err(bad(format!(
                "edge ({a}, {b}) is used by {} triangle(s) ({}), but a closed mesh uses each \
                 edge exactly twice: the mesh is not watertight",
                group.len(),
                users.join(", ")
            )));
        }
        if group[0].2 == group[1].2 {
            let (from, to) = if group[0].2 { (a, b) } else { (b, a) };
            return Err(bad(format!(
                "triangles {} and {} both run along edge {from} -> {to} in the same direction: \
                 inconsistent orientation (one of them is flipped)",
                group[0].1, group[1].1
            )));
        }
    }
    Ok(())
}

/// Which triangles of a mesh form the opening (the top face of the cavity).
#[derive(Debug, Clone, PartialEq)]
pub enum Opening {
    /// The triangles whose normal is within 1° of +Y and whose vertices all lie at the mesh's
    /// top (its highest y, within 1e-6 of its height).
    Top,
    /// These triangle indices (repeats are ignored).
    Faces(Vec<u32>),
}

/// Cosine of the largest angle between an [`Opening::Top`] face's normal and +Y (1°).
const TOP_COS: f64 = 0.999_847_695_156_391_2;
/// How far below the top, as a fraction of the mesh's height, an [`Opening::Top`] vertex may be.
const TOP_TOLERANCE: f64 = 1e-6;

/// A container's cavity: the closed [`Solid`] of the space inside it, whose opening faces close
/// it across the top, and the rim where the opening meets the walls.
///
/// ```
/// use pourkit::glam::Vec3;
/// let cup = pourkit::Cavity::cup(0.04, 0.1, 64)?;
/// let (upright, _) = cup.capacity(Vec3::Y);
/// let (tilted, _) = cup.capacity(Vec3::new(0.3f32.sin(), 0.3f32.cos(), 0.0));
/// assert!((upright - cup.volume()).abs() < 1e-15 && tilted < upright);
/// # Ok::<(), pourkit::PourError>(())
/// ```
#[derive(Debug, Clone)]
pub struct Cavity {
    solid: Solid,
    /// Per triangle, whether it is part of the opening.
    opening: Vec<bool>,
    rim: Vec<Vec3>,
    /// The rim's plane, from `rim` ([`Cavity::opening_plane`]): asked for by every cut at an
    /// opening, so made once.
    opening_plane: (Vec3, Vec3),
    /// The mesh as parry sees it, made once with the cavity: every container of this shape
    /// shares it (it is most of a container's memory).
    collider: CavityCollider,
    /// The last glass drawn around it ([`crate::meshing::glass`]), under its thickness and
    /// colour: a frame's scene draws every container's glass, which does not change in the
    /// cavity's frame.
    pub(crate) glass: crate::mesh_cache::MeshCache,
}

/// The centroid of the loop `rim` and its unit area normal (zero for a loop that encloses no
/// area): [`Cavity::opening_plane`].
fn plane_of(rim: &[Vec3]) -> (Vec3, Vec3) {
    let centroid = rim.iter().copied().sum::<Vec3>() / rim.len().max(1) as f32;
    let turns = rim.iter().zip(rim.iter().cycle().skip(1));
    let area: Vec3 = turns
        .map(|(&a, &b)| (a - centroid).cross(b - centroid))
        .sum();
    (centroid, area.normalize_or_zero())
}

/// Equal when the meshes and openings are (the rest is made from them).
impl PartialEq for Cavity {
    fn eq(&self, other: &Self) -> bool {
        self.solid == other.solid && self.opening == other.opening && self.rim == other.rim
    }
}

impl Cavity {
    /// Validates a closed mesh of the cavity and the faces of its opening.
    ///
    /// # Errors
    /// [`PourError::BadMesh`] for what [`Solid::from_mesh`] refuses, and for: no opening faces
    /// (none found by [`Opening::Top`], or an empty list); an opening index out of range; an
    /// opening whose boundary is not one simple closed loop (two loops, a loop that touches
    /// itself at a vertex, or no boundary because the opening is the whole mesh); a mesh that
    /// parry3d refuses (rare once the checks above pass).
    pub fn from_mesh(
        vertices: Vec<Vec3>,
        triangles: Vec<[u32; 3]>,
        opening: Opening,
    ) -> Result<Self, PourError> {
        let solid = Solid::from_mesh(vertices, triangles)?;
        let count = solid.triangles.len();
        let mut flags = vec![false; count];
        match opening {
            Opening::Top => {
                let (low, high) = solid.extent(Vec3::Y);
                let floor = high - TOP_TOLERANCE * (high - low);
                for (t, c) in solid.corners.iter().enumerate() {
                    let normal = solid.area_vectors[t];
                    flags[t] = normal.y >= TOP_COS * normal.length()
                        && c.iter().all(|&i| solid.points[i as usize].y >= floor);
                }
                if !flags.contains(&true) {
                    return Err(bad(format!(
                        "no opening faces: no triangle faces +Y (within 1°) with all its \
                         vertices at the top of the mesh (y = {high}); name the opening's \
                         faces (the `opening` argument: face indices)"
                    )));
                }
            }
            Opening::Faces(faces) => {
                if faces.is_empty() {
                    return Err(bad("no opening faces: the list is empty".into()));
                }
                for &t in &faces {
                    if t as usize >= count {
                        return Err(bad(format!(
                            "opening face {t} is out of range: the mesh has {count} triangles"
                        )));
                    }
                    flags[t as usize] = true;
                }
            }
        }
        let rim = rim_loop(&solid, &flags)?;
        let collider = CavityCollider::new(solid.vertices(), solid.triangles(), &flags)?;
        Ok(Self {
            solid,
            opening: flags,
            opening_plane: plane_of(&rim),
            rim,
            collider,
            glass: crate::mesh_cache::MeshCache::default(),
        })
    }

    /// The closed solid of the cavity (the opening faces included).
    #[must_use]
    pub fn solid(&self) -> &Solid {
        &self.solid
    }

    /// Whether triangle `triangle` is part of the opening (false for an index out of range).
    #[must_use]
    pub fn is_opening(&self, triangle: usize) -> bool {
        self.opening.get(triangle).copied().unwrap_or(false)
    }

    /// The rim: the boundary loop of the opening as vertex positions in order, not repeating
    /// the first point.
    ///
    /// The loop runs counter-clockwise seen from outside the opening, which is from above (+Y)
    /// for an upright container; it starts at the rim vertex of lowest index.
    #[must_use]
    pub fn rim(&self) -> &[Vec3] {
        &self.rim
    }

    /// The plane of the opening (container frame): the rim's centroid and the rim loop's unit
    /// area normal, which points out of the cavity (the loop runs counter-clockwise seen from
    /// outside); the normal is zero for a rim that encloses no area.
    #[must_use]
    pub fn opening_plane(&self) -> (Vec3, Vec3) {
        self.opening_plane
    }

    /// The cavity as the particle paths meet it.
    pub(crate) fn collider(&self) -> &CavityCollider {
        &self.collider
    }

    /// Volume of the whole cavity with the opening closed, m³.
    #[must_use]
    pub fn volume(&self) -> f64 {
        self.solid.volume
    }

    /// How much the cavity holds with world-up `up` (a unit vector in the cavity's frame)
    /// before liquid reaches the rim: the volume below the plane `up · x = offset` through the
    /// rim point lowest along `up`. Returns `(capacity m³, offset m)`.
    ///
    /// Upright, a cup's capacity is its volume; upside down, 0.
    #[must_use]
    pub fn capacity(&self, up: Vec3) -> (f64, f64) {
        self.capacity_along(up, &self.solid.sweep(up))
    }

    /// [`capacity`](Self::capacity) with the cavity already seen along `up`: `sweep` is
    /// [`Solid::sweep`]'s for it.
    pub(super) fn capacity_along(&self, up: Vec3, sweep: &Sweep) -> (f64, f64) {
        let n = plane_normal(up);
        let offset = self
            .rim
            .iter()
            .map(|p| n.dot(p.widen()))
            .fold(f64::INFINITY, f64::min);
        (sweep.volume_below(offset, self.solid.volume), offset)
    }
}

/// The boundary of the opening faces as one loop of vertex positions. An edge of an opening
/// face is on the boundary when the face across it is not in the opening; the outward
/// orientation of the faces makes the loop counter-clockwise seen from outside.
fn rim_loop(solid: &Solid, flags: &[bool]) -> Result<Vec<Vec3>, PourError> {
    let mut directed = BTreeSet::new();
    for (tri, _) in solid.triangles.iter().zip(flags).filter(|(_, f)| **f) {
        for k in 0..3 {
            directed.insert((tri[k], tri[(k + 1) % 3]));
        }
    }
    let mut next = BTreeMap::new();
    for &(a, b) in &directed {
        if !directed.contains(&(b, a)) && next.insert(a, b).is_some() {
            return Err(bad(format!(
                "the opening's boundary passes vertex {a} more than once: it must be one \
                 simple closed loop"
            )));
        }
    }
    let Some(&start) = next.keys().next() else {
        return Err(bad(
            "the opening has no boundary (it is the whole mesh): it must be bounded by one \
             closed loop"
                .into(),
        ));
    };
    let mut rim = Vec::with_capacity(next.len());
    let mut at = start;
    loop {
        rim.push(solid.vertices[at as usize]);
        match next.get(&at) {
            Some(&to) if to == start => break,
            Some(&to) if rim.len() < next.len() => at = to,
            _ => {
                return Err(bad(format!(
                    "the opening's boundary does not close into a loop at vertex {at}"
                )));
            }
        }
    }
    if rim.len() != next.len() {
        return Err(bad(format!(
            "the opening's boundary is more than one loop (the loop through vertex {start} has \
             {} of its {} edges): it must be one closed loop",
            rim.len(),
            next.len()
        )));
    }
    Ok(rim)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn the_opening_plane_is_the_rims_and_points_out() {
        let cup = Cavity::cup(0.04, 0.1, 32).expect("cup");
        let (centre, normal) = cup.opening_plane();
        assert!(centre.distance(Vec3::new(0.0, 0.1, 0.0)) < 1e-6, "{centre}");
        assert!(normal.distance(Vec3::Y) < 1e-6, "{normal}");
        let side = Cavity::from_mesh(
            box_mesh(Vec3::ZERO, Vec3::ONE).0,
            box_mesh(Vec3::ZERO, Vec3::ONE).1,
            Opening::Faces(vec![2, 3]), // the +x quad
        )
        .expect("a box open at +x");
        let (centre, normal) = side.opening_plane();
        assert!(centre.distance(Vec3::new(1.0, 0.5, 0.5)) < 1e-6, "{centre}");
        assert!(normal.distance(Vec3::X) < 1e-6, "{normal}");
    }

    /// A box from `lo` to `hi`, written out by hand (independent of the primitives): corner `i`
    /// has x from bit 0, y from bit 1, z from bit 2; faces counter-clockwise from outside.
    fn box_mesh(lo: Vec3, hi: Vec3) -> (Vec<Vec3>, Vec<[u32; 3]>) {
        let v = (0..8)
            .map(|i| {
                Vec3::new(
                    if i & 1 == 0 { lo.x } else { hi.x },
                    if i & 2 == 0 { lo.y } else { hi.y },
                    if i & 4 == 0 { lo.z } else { hi.z },
                )
            })
            .collect();
        let quads = [
            [0, 4, 6, 2], // -x
            [1, 3, 7, 5], // +x
            [0, 1, 5, 4], // -y
            [2, 6, 7, 3], // +y
            [0, 2, 3, 1], // -z
            [4, 5, 7, 6], // +z
        ];
        let t = quads
            .iter()
            .flat_map(|&[a, b, c, d]| [[a, b, c], [a, c, d]])
            .collect();
        (v, t)
    }

    fn reason(result: Result<impl std::fmt::Debug, PourError>) -> String {
        match result {
            Err(PourError::BadMesh { reason }) => reason,
            other => panic!("expected BadMesh, got {other:?}"),
        }
    }

    #[test]
    fn box_volume_and_orientation() {
        let (v, t) = box_mesh(Vec3::new(-1.0, 0.0, -2.0), Vec3::new(2.0, 0.5, 1.0));
        let solid = Solid::from_mesh(v.clone(), t.clone()).expect("valid box");
        assert!((solid.volume() - 4.5).abs() < 1e-14);
        // Inward-oriented: accepted, flipped, same positive volume.
        let inward: Vec<[u32; 3]> = t.iter().map(|&[a, b, c]| [a, c, b]).collect();
        let flipped = Solid::from_mesh(v, inward).expect("inward box is accepted");
        assert!((flipped.volume() - 4.5).abs() < 1e-14);
        assert_eq!(flipped.triangles(), solid.triangles());
    }

    #[test]
    fn refusals_name_what_is_wrong() {
        let (v, t) = box_mesh(Vec3::ZERO, Vec3::ONE);

        assert!(reason(Solid::from_mesh(v.clone(), vec![])).contains("no triangles"));

        let mut missing = t.clone();
        missing.remove(5);
        let r = reason(Solid::from_mesh(v.clone(), missing));
        assert!(
            r.contains("not watertight") && r.contains("exactly twice"),
            "{r}"
        );

        let mut flipped = t.clone();
        flipped[7].swap(0, 1);
        let r = reason(Solid::from_mesh(v.clone(), flipped));
        assert!(
            r.contains("inconsistent orientation") && r.contains('7'),
            "{r}"
        );

        let mut out_of_range = t.clone();
        out_of_range[3][1] = 99;
        let r = reason(Solid::from_mesh(v.clone(), out_of_range));
        assert!(r.contains("triangle 3") && r.contains("vertex 99"), "{r}");

        let mut nan = v.clone();
        nan[6].y = f32::NAN;
        let r = reason(Solid::from_mesh(nan, t.clone()));
        assert!(r.contains("vertex 6") && r.contains("not finite"), "{r}");

        let mut degenerate = t.clone();
        degenerate[4] = [degenerate[4][0], degenerate[4][1], degenerate[4][1]];
        let r = reason(Solid::from_mesh(v.clone(), degenerate));
        assert!(r.contains("triangle 4") && r.contains("zero area"), "{r}");

        // Two triangles back to back: closed and consistent, but flat.
        let flat = Solid::from_mesh(v.clone(), vec![[0, 1, 3], [0, 3, 1]]);
        assert!(reason(flat).contains("no volume"));

        // A mesh that is not closed around anything at the top: a sphere has a pole there.
        let sphere = Solid::sphere(1.0, 8, 8).expect("valid sphere");
        let r = reason(Cavity::from_mesh(
            sphere.vertices().to_vec(),
            sphere.triangles().to_vec(),
            Opening::Top,
        ));
        assert!(r.contains("no opening faces"), "{r}");

        let r = reason(Cavity::from_mesh(
            v.clone(),
            t.clone(),
            Opening::Faces(vec![]),
        ));
        assert!(r.contains("no opening faces"), "{r}");
        let r = reason(Cavity::from_mesh(
            v.clone(),
            t.clone(),
            Opening::Faces(vec![12]),
        ));
        assert!(r.contains("opening face 12"), "{r}");
        let all = Opening::Faces((0..12).collect());
        assert!(reason(Cavity::from_mesh(v.clone(), t.clone(), all)).contains("no boundary"));
        // Top and bottom: two loops.
        let r = reason(Cavity::from_mesh(v, t, Opening::Faces(vec![4, 5, 6, 7])));
        assert!(r.contains("more than one loop"), "{r}");
    }

    #[test]
    fn a_surface_through_itself_is_refused() {
        let (mut v, t) = box_mesh(Vec3::new(-0.5, 0.0, -0.5), Vec3::new(0.5, 0.3, 0.5));
        let top = Opening::Faces(vec![6, 7]);
        assert!(Cavity::from_mesh(v.clone(), t.clone(), top.clone()).is_ok());
        // A bottom corner pulled out through the opposite (+x) wall: closed, oriented, and the
        // signed volume still positive, but the walls cross.
        v[0] = Vec3::new(1.0, 0.1, 0.0);
        let r = reason(Cavity::from_mesh(v, t, top));
        assert!(r.contains("intersect") && r.contains("cross itself"), "{r}");
    }

    #[test]
    fn opening_touching_itself_is_refused() {
        // Two top-fan triangles of a cup that meet only at the centre vertex.
        let cup = Cavity::cup(0.04, 0.1, 8).expect("valid cup");
        let top: Vec<u32> = (0..32).filter(|&t| cup.is_opening(t as usize)).collect();
        assert_eq!(top.len(), 8);
        let r = reason(Cavity::from_mesh(
            cup.solid().vertices().to_vec(),
            cup.solid().triangles().to_vec(),
            Opening::Faces(vec![top[0], top[2]]),
        ));
        assert!(r.contains("more than once"), "{r}");
    }

    #[test]
    fn box_top_is_found() {
        let (v, t) = box_mesh(Vec3::new(-0.5, 0.0, -0.5), Vec3::new(0.5, 0.3, 0.5));
        let cavity = Cavity::from_mesh(v, t, Opening::Top).expect("valid box cavity");
        let faces: Vec<usize> = (0..12).filter(|&i| cavity.is_opening(i)).collect();
        assert_eq!(faces, vec![6, 7]);
        assert!(!cavity.is_opening(99));
        assert_eq!(cavity.rim().len(), 4);
    }

    #[test]
    fn cup_rim_is_counter_clockwise_from_above() {
        for segments in [3, 7, 64] {
            let cup = Cavity::cup(0.04, 0.1, segments).expect("valid cup");
            let rim = cup.rim();
            assert_eq!(rim.len(), segments as usize);
            assert!(rim.iter().all(|p| p.y == 0.1f32));
            for i in 0..rim.len() {
                let (p, q, r) = (rim[i], rim[(i + 1) % rim.len()], rim[(i + 2) % rim.len()]);
                // Each turn is to the left seen from +Y: (q - p) × (r - q) points up.
                assert!((q - p).cross(r - q).y > 0.0, "turn {i} of {segments}");
            }
        }
    }

    /// Area and first moments (∫x dA, ∫z dA) of a polygon in the x–z plane, by the shoelace
    /// formula, taking the sign so that counter-clockwise seen from +Y is positive.
    fn polygon_moments(rim: &[Vec3]) -> (f64, f64, f64) {
        let (mut area, mut mx, mut mz) = (0.0, 0.0, 0.0);
        for i in 0..rim.len() {
            let (p, q) = (rim[i].widen(), rim[(i + 1) % rim.len()].widen());
            // In (u, v) = (x, -z) the loop is counter-clockwise.
            let (u0, v0, u1, v1) = (p.x, -p.z, q.x, -q.z);
            let cross = u0 * v1 - u1 * v0;
            area += cross / 2.0;
            mx += (u0 + u1) * cross / 6.0;
            mz -= (v0 + v1) * cross / 6.0;
        }
        (area, mx, mz)
    }

    #[test]
    fn cup_capacity_upright_tilted_and_upside_down() {
        let (r, h) = (f64::from(0.04f32), f64::from(0.1f32));
        let cup = Cavity::cup(r as f32, h as f32, 64).expect("valid cup");
        let v = cup.volume();
        let (area, mx, _) = polygon_moments(cup.rim());
        assert!(
            (area - PI * r * r).abs() < 1e-6 * area,
            "area-scaled polygon"
        );

        let (upright, offset) = cup.capacity(Vec3::Y);
        assert!((upright - v).abs() <= 1e-15 * v && offset == h);

        // Tilted by θ toward -x (up leans to +x): the rim point at -x is lowest. Below the
        // angle that bares the bottom, the plane cuts only the walls, so the capacity is the
        // polygon's ∫∫ height dA = (offset·A − sinθ·∫x dA) / cosθ, exactly.
        let rim_radius = cup
            .rim()
            .iter()
            .map(|p| f64::from(p.x).abs())
            .fold(0.0, f64::max);
        for degrees in [5.0f64, 20.0, 45.0] {
            let theta = degrees.to_radians();
            let up = Vec3::new(theta.sin() as f32, theta.cos() as f32, 0.0);
            assert!(
                h > 2.0 * rim_radius * theta.tan(),
                "bottom covered at {degrees}°"
            );
            let (capacity, offset) = cup.capacity(up);
            let n = up.widen();
            let want = (offset * area - n.x * mx) / n.y;
            assert!(
                (capacity - want).abs() < 1e-9 * v,
                "{degrees}°: {capacity} vs {want}"
            );
            // The circle's formula, with r for the polygon's circumradius R' = r·(1 + 8e-4):
            let circle = PI * r * r * (h - r * theta.tan());
            assert!((capacity - circle).abs() < 2e-3 * circle, "{degrees}°");
            let polygon = PI * r * r * (h - rim_radius * theta.tan());
            assert!((capacity - polygon).abs() < 1e-6 * circle, "{degrees}°");
        }

        let (down, offset) = cup.capacity(-Vec3::Y);
        assert_eq!(down, 0.0);
        assert_eq!(offset, -h);
    }

    #[test]
    fn beaker_pours_from_its_spout() {
        let (r, h, depth) = (0.04f32, 0.1f32, 0.01f32);
        let cup = Cavity::cup(r, h, 64).expect("valid cup");
        let beaker = Cavity::beaker(r, h, depth, 64).expect("valid beaker");
        let (capacity, offset) = beaker.capacity(Vec3::Y);
        assert!(capacity < cup.capacity(Vec3::Y).0);
        assert_eq!(offset, f64::from(h - depth));
        // Upright, everything below the spout's lowest point is the full cross-section.
        let (area, _, _) = polygon_moments(beaker.rim());
        assert!((capacity - area * offset).abs() < 1e-9 * capacity);
        let lowest = beaker
            .rim()
            .iter()
            .min_by(|a, b| a.y.total_cmp(&b.y))
            .expect("a rim");
        let widest = beaker.rim().iter().map(|p| p.x).fold(f32::MIN, f32::max);
        assert!(
            lowest.x == widest && lowest.z.abs() < 1e-6,
            "spout at +x: {lowest}"
        );
        // Tilting toward the spout loses more than tilting away from it.
        let toward = Vec3::new(-0.2f32.sin(), 0.2f32.cos(), 0.0);
        let away = Vec3::new(0.2f32.sin(), 0.2f32.cos(), 0.0);
        assert!(beaker.capacity(toward).0 < beaker.capacity(away).0);
    }
}
