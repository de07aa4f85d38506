//! The free surface in its plane: its 2-D points and counter-clockwise triangles, the
//! triangulation of its regions (each outer loop with the holes inside it), and the triangles'
//! adjacency that the flips and the refinement walk. The steps live beside it: [`ear_clip`]
//! (super::ear_clip), [`lawson`](super::lawson) and [`refine`](super::refine).

use super::liquid::*;
use super::predicates::*;

/// The surface in its plane: 2-D points (the boundary first, then interior points as they are
/// added) and counter-clockwise triangles.
pub(super) struct Planar {
    pub(super) pts: Vec<P2>,
    pub(super) tris: Vec<[u32; 3]>,
    /// Tolerances: for twice an area, and for the in-circle test.
    pub(super) eps: f64,
    pub(super) eps_circle: f64,
    /// Twice the area of the surface.
    pub(super) area: f64,
}

impl Planar {
    pub(super) fn new(pts: Vec<P2>) -> Self {
        let (low, high) =
            pts.iter()
                .fold(([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]), |(l, h), p| {
                    (
                        [l[0].min(p[0]), l[1].min(p[1])],
                        [h[0].max(p[0]), h[1].max(p[1])],
                    )
                });
        let size_squared = distance_squared(low, high);
        Self {
            pts,
            tris: Vec::new(),
            eps: PLANAR_EPSILON * size_squared,
            eps_circle: PLANAR_EPSILON * size_squared * size_squared,
            area: 0.0,
        }
    }

    /// Ear-clips every region: each counter-clockwise loop with the clockwise loops inside it
    /// (holes), bridged into it. A clockwise loop inside no outer loop (which a closed mesh's
    /// clip does not make) is triangulated on its own, facing down, so the mesh stays closed.
    pub(super) fn triangulate(&mut self, loops: Vec<Vec<u32>>) {
        let areas: Vec<f64> = loops.iter().map(|l| ring_area(l, &self.pts)).collect();
        self.area = areas.iter().sum::<f64>().max(0.0);
        let mut holes_of: Vec<Vec<usize>> = vec![Vec::new(); loops.len()];
        let mut lone = Vec::new();
        for (h, hole) in loops.iter().enumerate().filter(|(h, _)| areas[*h] < 0.0) {
            // The smallest outer loop holding the hole's first vertex not on that loop.
            let owner = (0..loops.len())
                .filter(|&o| areas[o] >= 0.0)
                .filter(|&o| {
                    hole.iter()
                        .find(|v| !loops[o].contains(v))
                        .is_some_and(|&v| inside_ring(self.pts[v as usize], &loops[o], &self.pts))
                })
                .min_by(|&a, &b| areas[a].total_cmp(&areas[b]));
            match owner {
                Some(o) => holes_of[o].push(h),
                None => lone.push(h),
            }
        }
        for o in (0..loops.len()).filter(|&o| areas[o] >= 0.0) {
            let holes: Vec<&[u32]> = holes_of[o].iter().map(|&h| loops[h].as_slice()).collect();
            let ring = self.bridge(&loops[o], holes);
            self.ear_clip(&ring);
        }
        for h in lone {
            let reversed: Vec<u32> = loops[h].iter().rev().copied().collect();
            let start = self.tris.len();
            self.ear_clip(&reversed);
            self.tris[start..].iter_mut().for_each(|t| t.swap(1, 2));
        }
    }
}

/// A triangle's edge: `(t, k)` is the edge from corner `k` to corner `k + 1` of triangle `t`.
pub(super) type Slot = (u32, u8);

/// The slot of `tri` holding the directed edge `a -> b` (0 if none, which a consistent
/// adjacency never asks for).
pub(super) fn slot_of(tri: [u32; 3], a: u32, b: u32) -> usize {
    (0..3)
        .find(|&k| tri[k] == a && tri[(k + 1) % 3] == b)
        .unwrap_or(0)
}

/// Points triangle `n`'s edge `a -> b` (if `n` is a triangle) at the triangle `t`.
pub(super) fn relink(tris: &[[u32; 3]], adj: &mut [[u32; 3]], n: u32, a: u32, b: u32, t: u32) {
    if n != NONE {
        adj[n as usize][slot_of(tris[n as usize], a, b)] = t;
    }
}

/// Per triangle and edge, the triangle across it ([`NONE`] on the boundary). `None` when the
/// triangles are not an oriented manifold: a directed edge used twice, a repeated vertex, or
/// an edge shared by more than two triangles. Each vertex's outgoing edges are listed first
/// (compressed rows), so an edge's partner is looked for among a few edges, with no sort.
pub(super) fn neighbours(tris: &[[u32; 3]]) -> Option<Vec<[u32; 3]>> {
    let vertices = tris
        .iter()
        .flatten()
        .map(|&v| v as usize + 1)
        .max()
        .unwrap_or(0);
    let mut start = vec![0u32; vertices + 1];
    for tri in tris {
        if tri[0] == tri[1] || tri[1] == tri[2] || tri[2] == tri[0] {
            return None;
        }
        tri.iter().for_each(|&v| start[v as usize + 1] += 1);
    }
    for v in 0..vertices {
        start[v + 1] += start[v];
    }
    // Per outgoing edge: where it goes, and its triangle.
    let mut fill = start.clone();
    let mut out = vec![(0u32, 0u32); 3 * tris.len()];
    for (t, tri) in tris.iter().enumerate() {
        for k in 0..3 {
            let a = tri[k] as usize;
            out[fill[a] as usize] = (tri[(k + 1) % 3], t as u32);
            fill[a] += 1;
        }
    }
    let from = |v: u32| &out[start[v as usize] as usize..start[v as usize + 1] as usize];
    let mut adj = vec![[NONE; 3]; tris.len()];
    for (t, tri) in tris.iter().enumerate() {
        for k in 0..3 {
            let (a, b) = (tri[k], tri[(k + 1) % 3]);
            if from(a).iter().filter(|e| e.0 == b).count() > 1 {
                return None;
            }
            let mut across = from(b).iter().filter(|e| e.0 == a);
            match (across.next(), across.next()) {
                (Some(&(_, u)), None) => adj[t][k] = u,
                (None, _) => {}
                (Some(_), Some(_)) => return None,
            }
        }
    }
    Some(adj)
}
