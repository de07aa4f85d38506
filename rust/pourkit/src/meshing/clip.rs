//! The held body's walls: each triangle of the cavity's solid clipped to the half-space under
//! the free surface in f64 (I. E. Sutherland & G. W. Hodgman, "Reentrant polygon clipping",
//! CACM 17(1), 1974), with a cut point made once per mesh edge and shared, so the walls are
//! watertight by index; a swirl's paraboloid clipped the same way ([`Bend`]); the surface moved
//! along its normal to enclose the held volume exactly ([`shift_to_volume`]); and the plane's
//! 2-D frame ([`Frame`]) in which the surface is triangulated.

use glam::Vec4;

use super::liquid::*;
use super::loops::*;
use super::meniscus::Meniscus;
use super::normals::*;
use super::planar::*;
use crate::container::cavity::{Solid, Vec64, Widen};
use crate::container::surface::Paraboloid;
use crate::mesh::MeshBuffers;

/// A clipped triangle: a convex polygon of 3 or 4 output vertices, at most one of whose edges
/// lies in the plane.
#[derive(Debug, Clone, Copy)]
pub(super) struct Piece {
    pub(super) ids: [u32; 4],
    pub(super) len: usize,
    /// `k` when the edge `ids[k] -> ids[k + 1]` lies in the plane.
    pub(super) plane_edge: Option<usize>,
}

/// The clipping of one solid by one plane.
pub(super) struct Clip<'a> {
    pub(super) solid: &'a Solid,
    /// The plane's normal, as given (`normal · x <= offset` is kept).
    pub(super) normal: Vec64,
    pub(super) offset: f64,
    pub(super) spacing: f64,
    /// Per solid point, `normal · p − offset`: below (< 0), on (= 0), above (> 0).
    pub(super) side: Vec<f64>,
    /// The output vertices, f64.
    pub(super) points: Vec<Vec64>,
    /// Per output vertex, whether it lies in the plane (on the surface's boundary).
    pub(super) on_plane: Vec<bool>,
    /// Per output vertex, whether it is a vertex of the solid (exact in f32).
    pub(super) exact: Vec<bool>,
    /// Per solid point, its output vertex.
    pub(super) of_point: Vec<u32>,
    /// Per mesh edge (lower, higher point index), its cut point.
    pub(super) cuts: IndexMap<(u32, u32), u32>,
    /// The swirl's bend of the surface, if any.
    pub(super) bend: Option<Bend>,
    /// The meniscus drawn at the wall, if any.
    pub(super) meniscus: Option<Meniscus>,
}

/// A [`Paraboloid`] in f64: the surface is `n̂ · x = offset + rise(x)`.
#[derive(Debug, Clone, Copy)]
pub(super) struct Bend {
    pub(super) centre: Vec64,
    /// The plane's unit normal.
    pub(super) unit: Vec64,
    /// Half the curvature, 1/m.
    pub(super) half_curvature: f64,
    pub(super) mean_square_radius: f64,
}

impl Bend {
    pub(super) fn new(paraboloid: &Paraboloid, normal: Vec64) -> Option<Self> {
        let length = normal.length();
        let usable = length > 0.0 && paraboloid.curvature.is_finite();
        usable.then(|| Self {
            centre: paraboloid.centre.widen(),
            unit: normal / length,
            half_curvature: 0.5 * paraboloid.curvature,
            mean_square_radius: paraboloid.mean_square_radius,
        })
    }

    /// The part of `d` across the normal.
    pub(super) fn across(&self, d: Vec64) -> Vec64 {
        d - self.unit * self.unit.dot(d)
    }

    /// Height of the surface above its plane at `p`, m.
    pub(super) fn rise(&self, p: Vec64) -> f64 {
        let r = self.across(p - self.centre);
        self.half_curvature * (r.length_squared() - self.mean_square_radius)
    }

    /// Where along `pa + t (pb − pa)`, `t` in `[0, 1]`, the side function `sa + …` (which is
    /// `sa` at `pa` and `sb` at `pb`, of opposite signs) is zero: it is `sa + B t + A t²` with
    /// `B = n·d − 2h r₀·d⊥`, `A = −h |d⊥|²` (`h` half the curvature), solved stably.
    pub(super) fn cut(&self, pa: Vec64, pb: Vec64, normal: Vec64, sa: f64, sb: f64) -> f64 {
        let d = pb - pa;
        let across = self.across(d);
        let r0 = self.across(pa - self.centre);
        let a = -self.half_curvature * across.length_squared();
        let b = normal.dot(d) - 2.0 * self.half_curvature * r0.dot(across);
        let linear = sa / (sa - sb);
        let discriminant = b * b - 4.0 * a * sa;
        if a == 0.0 || discriminant.is_nan() || discriminant < 0.0 {
            return linear;
        }
        let q = -0.5 * (b + b.signum() * discriminant.sqrt());
        let roots = [q / a, if q == 0.0 { f64::NAN } else { sa / q }];
        roots
            .into_iter()
            .filter(|t| (0.0..=1.0).contains(t))
            .min_by(|x, y| (x - linear).abs().total_cmp(&(y - linear).abs()))
            .unwrap_or(linear)
    }

    /// The bent surface's normal direction at `p` (not unit): the gradient of
    /// `n̂ · x − rise(x)`.
    pub(super) fn normal_at(&self, p: Vec64) -> Vec64 {
        self.unit - self.across(p - self.centre) * (2.0 * self.half_curvature)
    }
}

impl<'a> Clip<'a> {
    pub(super) fn new(solid: &'a Solid, normal: Vec64, offset: f64, spacing: f64) -> Self {
        let side = solid
            .points
            .iter()
            .map(|p| normal.dot(*p) - offset)
            .collect();
        Self {
            solid,
            normal,
            offset,
            spacing,
            side,
            points: Vec::new(),
            on_plane: Vec::new(),
            exact: Vec::new(),
            of_point: vec![NONE; solid.points.len()],
            cuts: IndexMap::default(),
            bend: None,
            meniscus: None,
        }
    }

    /// Bends the side function by the swirl: `n · p − offset − rise(p)` per solid point.
    pub(super) fn bend_sides(&mut self) {
        if let Some(bend) = self.bend {
            for (side, p) in self.side.iter_mut().zip(&self.solid.points) {
                *side -= bend.rise(*p);
            }
        }
    }

    pub(super) fn add(&mut self, p: Vec64, on_plane: bool) -> u32 {
        self.points.push(p);
        self.on_plane.push(on_plane);
        self.exact.push(false);
        (self.points.len() - 1) as u32
    }

    pub(super) fn vertex(&mut self, i: u32) -> u32 {
        if self.of_point[i as usize] == NONE {
            let on = self.side[i as usize] == 0.0;
            let id = self.add(self.solid.points[i as usize], on);
            self.exact[id as usize] = true;
            self.of_point[i as usize] = id;
        }
        self.of_point[i as usize]
    }

    /// The cut point on the edge between points `i` and `j` (on opposite sides), computed
    /// from the lower index so that both triangles on the edge agree to the bit.
    pub(super) fn cut(&mut self, i: u32, j: u32) -> u32 {
        let key = (i.min(j), i.max(j));
        if let Some(&id) = self.cuts.get(&key) {
            return id;
        }
        let (a, b) = (key.0 as usize, key.1 as usize);
        let (sa, sb) = (self.side[a], self.side[b]);
        let (pa, pb) = (self.solid.points[a], self.solid.points[b]);
        let t = match self.bend {
            Some(bend) => bend.cut(pa, pb, self.normal, sa, sb),
            None => sa / (sa - sb),
        };
        let id = self.add(pa + (pb - pa) * t, true);
        self.cuts.insert(key, id);
        id
    }

    /// The part of triangle `t` below the plane, if it has area.
    pub(super) fn piece(&mut self, t: usize) -> Option<Piece> {
        let corners = self.solid.corners[t];
        let s = corners.map(|i| self.side[i as usize]);
        if !s.iter().any(|&x| x < 0.0) {
            // Above, touching, or lying in the plane: nothing of it bounds the liquid.
            return None;
        }
        let mut piece = Piece {
            ids: [NONE; 4],
            len: 0,
            plane_edge: None,
        };
        for k in 0..3 {
            let (p, q) = (corners[k], corners[(k + 1) % 3]);
            let (sp, sq) = (s[k], s[(k + 1) % 3]);
            if sp <= 0.0 {
                piece.ids[piece.len] = self.vertex(p);
                piece.len += 1;
            }
            if (sp < 0.0 && sq > 0.0) || (sp > 0.0 && sq < 0.0) {
                piece.ids[piece.len] = self.cut(p, q);
                piece.len += 1;
            }
        }
        piece.plane_edge = (0..piece.len).find(|&k| {
            self.on_plane[piece.ids[k] as usize]
                && self.on_plane[piece.ids[(k + 1) % piece.len] as usize]
        });
        Some(piece)
    }

    /// The body; with `target`, its free surface (boundary and interior) shifted along the
    /// normal so the mesh encloses that volume, m³. Returns the body, the volume it enclosed
    /// before that shift (f64), and whether it could be shifted (a target needs a surface).
    pub(super) fn build(mut self, color: Vec4, target: Option<f64>) -> (Body, f64, bool) {
        self.bend_sides();
        let pieces: Vec<Piece> = (0..self.solid.corners.len())
            .filter_map(|t| self.piece(t))
            .collect();

        // In-plane edges with a partner (two wall triangles meeting along the plane) are
        // inside the walls; the others bound them.
        let mut plane_edges: Vec<(u32, u32)> = pieces
            .iter()
            .filter_map(|p| p.plane_edge.map(|k| (p.ids[k], p.ids[(k + 1) % p.len])))
            .collect();
        plane_edges.sort_unstable();
        let is_boundary = |a: u32, b: u32| -> bool { plane_edges.binary_search(&(b, a)).is_err() };

        // Walls, with boundary edges subdivided to the spacing; the surface's edges, reversed.
        let mut walls: Vec<[u32; 3]> = Vec::with_capacity(2 * pieces.len());
        let mut loop_edges: Vec<(u32, u32)> = Vec::new();
        let mut ring: Vec<u32> = Vec::with_capacity(8);
        for piece in &pieces {
            ring.clear();
            match piece.plane_edge {
                Some(k) if is_boundary(piece.ids[k], piece.ids[(k + 1) % piece.len]) => {
                    let (a, b) = (piece.ids[k], piece.ids[(k + 1) % piece.len]);
                    // From the vertex after the edge (below the plane), round to the edge.
                    let apex = (k + 2) % piece.len;
                    for j in 0..piece.len - 1 {
                        ring.push(piece.ids[(apex + j) % piece.len]);
                    }
                    let (pa, pb) = (self.points[a as usize], self.points[b as usize]);
                    let length = (pb - pa).length();
                    let pieces_along = if length > self.spacing {
                        (length / self.spacing).ceil().min(1e6) as usize
                    } else {
                        1
                    };
                    let mut previous = a;
                    for j in 1..pieces_along {
                        let t = j as f64 / pieces_along as f64;
                        let id = self.add(pa + (pb - pa) * t, true);
                        ring.push(id);
                        loop_edges.push((id, previous));
                        previous = id;
                    }
                    ring.push(b);
                    loop_edges.push((b, previous));
                }
                _ => ring.extend_from_slice(&piece.ids[..piece.len]),
            }
            for j in 1..ring.len() - 1 {
                walls.push([ring[0], ring[j], ring[j + 1]]);
            }
        }

        let wall_count = walls.len();
        let interior_start = self.points.len();
        let surface = self.surface(&loop_edges);
        let up = self.normal / self.normal.length();
        let mut sums = angle_weighted_normals(&self.points, &walls);
        sums.resize(self.points.len(), Vec64::ZERO);
        for (i, s) in sums.iter_mut().enumerate().skip(interior_start) {
            *s = self.bend.map_or(up, |b| b.normal_at(self.points[i]));
        }
        walls.extend(surface);
        if let Some(meniscus) = self.meniscus {
            self.lift_meniscus(&meniscus, &loop_edges, interior_start, &mut sums);
        }
        let normals = unit_normals(&sums, up);
        let (mut volume, mut shifted) = (f64::NAN, true);
        let along = self.bend.map(|b| b.unit).or(self.meniscus.map(|_| up));
        if let (Some(unit), Some(target)) = (along, target) {
            let moved: Vec<bool> = (0..self.points.len())
                .map(|i| i >= interior_start || self.on_plane[i])
                .collect();
            let shift;
            (volume, shift) = shift_to_volume(&mut self.points, &walls, &moved, unit, target);
            shifted = shift.is_some();
            for (exact, moved) in self.exact.iter_mut().zip(&moved) {
                *exact &= !moved;
            }
        }
        let positions = round_keeping_volume(&self.points, &self.exact, &walls);
        let body = Body {
            mesh: MeshBuffers {
                positions,
                normals,
                colors: vec![color; self.points.len()],
                indices: walls,
            },
            surface_triangles: wall_count,
            surface_interior: interior_start,
        };
        (body, volume, shifted)
    }

    /// Triangulates the loops of directed surface edges (in output vertex ids), adding the
    /// surface's interior vertices to `points`; returns the surface's triangles.
    pub(super) fn surface(&mut self, edges: &[(u32, u32)]) -> Vec<[u32; 3]> {
        if edges.is_empty() {
            return Vec::new();
        }
        let plane = Frame::new(
            self.normal,
            self.offset,
            edges.iter().map(|e| self.points[e.0 as usize]),
        );
        // Local 2-D points for the boundary vertices.
        let mut local = IndexMap::with_capacity_and_hasher(edges.len(), Default::default());
        let mut ids: Vec<u32> = Vec::with_capacity(edges.len());
        let mut pts: Vec<[f64; 2]> = Vec::with_capacity(edges.len());
        let mut local_edges = Vec::with_capacity(edges.len());
        for &(a, b) in edges {
            let mut index = |id: u32| {
                *local.entry(id).or_insert_with(|| {
                    ids.push(id);
                    pts.push(plane.to_2d(self.points[id as usize]));
                    (pts.len() - 1) as u32
                })
            };
            let (la, lb) = (index(a), index(b));
            local_edges.push((la, lb));
        }
        let boundary = pts.len();
        let mut planar = Planar::new(pts);
        let loops = chain_loops(&local_edges, &planar.pts);
        let single = (loops.len() == 1).then(|| loops[0].clone());
        if !single.is_some_and(|ring| planar.lattice(&ring, self.spacing)) {
            planar.triangulate(loops);
            planar.refine(self.spacing);
        }
        for q in &planar.pts[boundary..] {
            let mut p = plane.to_3d(*q);
            if let Some(bend) = self.bend {
                p = p + bend.unit * bend.rise(p);
            }
            ids.push(self.add(p, false));
        }
        planar
            .tris
            .iter()
            .map(|t| t.map(|i| ids[i as usize]))
            .collect()
    }
}

/// Moves the `moved` points by one distance along `unit` so that the closed mesh of `points`
/// and `triangles` encloses `target` m³; returns the volume it enclosed before, m³, and that
/// distance, m. Its volume is linear in the distance, with slope `Σ unit · ∂V/∂p` over the
/// moved points; a mesh whose moved points cannot change its volume is left alone (`None`).
pub(super) fn shift_to_volume(
    points: &mut [Vec64],
    triangles: &[[u32; 3]],
    moved: &[bool],
    unit: Vec64,
    target: f64,
) -> (f64, Option<f64>) {
    let centre = points.iter().copied().sum::<Vec64>() / points.len().max(1) as f64;
    let (mut six_volume, mut six_slope) = (0.0_f64, 0.0_f64);
    for tri in triangles {
        let p = tri.map(|i| points[i as usize] - centre);
        six_volume += p[0].dot(p[1].cross(p[2]));
        for k in 0..3 {
            if moved[tri[k] as usize] {
                six_slope += unit.dot(p[(k + 1) % 3].cross(p[(k + 2) % 3]));
            }
        }
    }
    let shift = (6.0 * target - six_volume) / six_slope;
    if !(shift.is_finite() && six_slope > 0.0) {
        return (six_volume / 6.0, None);
    }
    for (p, _) in points.iter_mut().zip(moved).filter(|(_, m)| **m) {
        *p = *p + unit * shift;
    }
    (six_volume / 6.0, Some(shift))
}

/// An orthonormal frame of the plane `normal · x = offset`: `(e1, e2, n̂)` right-handed, so
/// counter-clockwise in `(u, v)` is counter-clockwise seen from above.
pub(super) struct Frame {
    pub(super) origin: Vec64,
    pub(super) e1: Vec64,
    pub(super) e2: Vec64,
}

impl Frame {
    /// The frame with its origin at the mean of `points`, projected onto the plane.
    pub(super) fn new(normal: Vec64, offset: f64, points: impl Iterator<Item = Vec64>) -> Self {
        let length = normal.length();
        let n = normal / length;
        let d = offset / length;
        let (sum, count) = points.fold((Vec64::ZERO, 0usize), |(s, c), p| (s + p, c + 1));
        let mean = sum / count.max(1) as f64;
        let origin = mean - n * (n.dot(mean) - d);
        let helper = if n.x.abs() < 0.9 {
            Vec64::new(1.0, 0.0, 0.0)
        } else {
            Vec64::new(0.0, 1.0, 0.0)
        };
        let e1 = helper.cross(n);
        let e1 = e1 / e1.length();
        Self {
            origin,
            e1,
            e2: n.cross(e1),
        }
    }

    pub(super) fn to_2d(&self, p: Vec64) -> [f64; 2] {
        let r = p - self.origin;
        [r.dot(self.e1), r.dot(self.e2)]
    }

    pub(super) fn to_3d(&self, q: [f64; 2]) -> Vec64 {
        self.origin + self.e1 * q[0] + self.e2 * q[1]
    }
}
