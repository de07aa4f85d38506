//! Refinement of the surface by longest-edge bisection (M.-C. Rivara, "Algorithms for refining
//! triangular grids suitable for adaptive and multigrid techniques", IJNME 20, 1984): the
//! longest interior edge above √2 × the spacing is split at its midpoint and Lawson's flips
//! restore the Delaunay property around it, until none is left.

use std::collections::BinaryHeap;

use super::liquid::*;
use super::planar::*;
use super::predicates::*;

impl Planar {
    /// Lawson's flips to the constrained Delaunay triangulation, then longest-edge bisection of
    /// the interior edges longer than √2 × `spacing`, flipping after each split. Boundary
    /// edges (which the walls share) are never flipped or split; they are no longer than the
    /// spacing already. Does nothing to a triangulation that is not a manifold (only a broken
    /// ring makes one).
    pub(super) fn refine(&mut self, spacing: f64) {
        let stack: Vec<Slot> = (0..self.tris.len() as u32)
            .flat_map(|t| (0..3).map(move |k| (t, k)))
            .collect();
        self.refine_from(spacing, stack);
    }

    /// [`refine`](Self::refine) with the flips started from the slots on `stack` only: the
    /// other triangles' edges must be locally Delaunay and no longer than √2 × `spacing`
    /// already (the lattice's even triangles).
    pub(super) fn refine_from(&mut self, spacing: f64, mut stack: Vec<Slot>) {
        let Some(mut adj) = neighbours(&self.tris) else {
            return;
        };
        let mut flips_left = 64 * (self.tris.len() + 16);
        // Long edges can only be where the flips start or where they flip: the triangles on
        // the stack and those the flips touch (the others' edges are as they were given).
        let mut first = vec![false; self.tris.len()];
        stack.iter().for_each(|s| first[s.0 as usize] = true);
        let mut touched = Vec::new();
        self.legalize(&mut adj, &mut stack, &mut touched, &mut flips_left);
        touched.iter().for_each(|&t| first[t as usize] = true);
        if !spacing.is_finite() {
            return;
        }
        let limit = (LONGEST_EDGE * spacing).powi(2);
        let most_points =
            (self.pts.len() + 16 + (8.0 * 0.5 * self.area / limit) as usize).min(1 << 20);
        // One u64 per long edge: its length² as f32 bits (which order like the lengths), then
        // the slot that held it when pushed (30 bits of triangle, 2 of corner).
        // Each interior edge is kept at the slot that runs along it from its lower vertex to
        // its higher: only touched triangles change their slots, and they are pushed again.
        let key = |tris: &[[u32; 3]], pts: &[P2], t: u32, k: usize| {
            let tri = tris[t as usize];
            let (a, b) = (tri[k], tri[(k + 1) % 3]);
            let l = distance_squared(pts[a as usize], pts[b as usize]);
            (a < b && l > limit)
                .then(|| (u64::from((l as f32).to_bits()) << 32) | u64::from(t) << 2 | k as u64)
        };
        let mut heap: BinaryHeap<u64> = BinaryHeap::new();
        for t in (0..self.tris.len()).filter(|&t| first[t]) {
            for (k, &n) in adj[t].iter().enumerate() {
                if n != NONE {
                    heap.extend(key(&self.tris, &self.pts, t as u32, k));
                }
            }
        }
        while let Some(entry) = heap.pop() {
            if self.pts.len() >= most_points || self.tris.len() + 2 >= 1 << 30 {
                break;
            }
            let (t1, k1u) = ((entry >> 2) as u32 & ((1 << 30) - 1), (entry & 3) as usize);
            // Stale: the slot holds another edge now (the one it held was pushed again).
            if key(&self.tris, &self.pts, t1, k1u) != Some(entry) {
                continue;
            }
            let t1u = t1 as usize;
            let tri = self.tris[t1u];
            let (a, b) = (tri[k1u], tri[(k1u + 1) % 3]);
            let t2 = adj[t1u][k1u];
            if t2 == NONE {
                continue;
            }
            let c = tri[(k1u + 2) % 3];
            let k2 = slot_of(self.tris[t2 as usize], b, a);
            let d = self.tris[t2 as usize][(k2 + 2) % 3];
            let [n_bc, n_ca] = [adj[t1u][(k1u + 1) % 3], adj[t1u][(k1u + 2) % 3]];
            let [n_ad, n_db] = [
                adj[t2 as usize][(k2 + 1) % 3],
                adj[t2 as usize][(k2 + 2) % 3],
            ];
            let (pa, pb) = (self.pts[a as usize], self.pts[b as usize]);
            self.pts
                .push([0.5 * (pa[0] + pb[0]), 0.5 * (pa[1] + pb[1])]);
            let m = (self.pts.len() - 1) as u32;
            let (t3, t4) = (self.tris.len() as u32, self.tris.len() as u32 + 1);
            self.tris[t1u] = [a, m, c];
            self.tris[t2 as usize] = [b, m, d];
            self.tris.push([m, b, c]);
            self.tris.push([m, a, d]);
            adj[t1u] = [t4, t3, n_ca];
            adj[t2 as usize] = [t3, t4, n_db];
            adj.push([t2, n_bc, t1]);
            adj.push([t1, n_ad, t2]);
            relink(&self.tris, &mut adj, n_bc, c, b, t3);
            relink(&self.tris, &mut adj, n_ad, d, a, t4);
            touched.clear();
            touched.extend([t1, t2, t3, t4]);
            // The edges opposite the new point.
            stack.extend([(t1, 2), (t3, 1), (t2, 2), (t4, 1)]);
            self.legalize(&mut adj, &mut stack, &mut touched, &mut flips_left);
            touched.sort_unstable();
            touched.dedup();
            for &t in &touched {
                for (k, &n) in adj[t as usize].iter().enumerate() {
                    if n != NONE {
                        heap.extend(key(&self.tris, &self.pts, t, k));
                    }
                }
            }
        }
    }
}
