//! Lawson's edge flips to the (constrained) Delaunay triangulation (C. L. Lawson, "Software
//! for C¹ surface interpolation", Mathematical Software III, 1977): boundary edges are never
//! flipped.

use super::liquid::*;
use super::planar::*;
use super::predicates::*;

impl Planar {
    /// Flips the edges on `stack` that are not locally Delaunay, and checks again the four
    /// edges around each flip. An entry names a slot, not an edge: whatever edge the slot
    /// holds when it is popped is checked, so entries that flips made stale cost a check and
    /// never miss an edge (every edge whose triangles changed is pushed again).
    pub(super) fn legalize(
        &mut self,
        adj: &mut [[u32; 3]],
        stack: &mut Vec<Slot>,
        touched: &mut Vec<u32>,
        flips_left: &mut usize,
    ) {
        while let Some((t1, k1)) = stack.pop() {
            let (t1u, k1u) = (t1 as usize, k1 as usize);
            let t2 = adj[t1u][k1u];
            if t2 == NONE {
                continue;
            }
            let tri = self.tris[t1u];
            let (a, b, c) = (tri[k1u], tri[(k1u + 1) % 3], tri[(k1u + 2) % 3]);
            let k2 = slot_of(self.tris[t2 as usize], b, a);
            let d = self.tris[t2 as usize][(k2 + 2) % 3];
            let p = |i: u32| self.pts[i as usize];
            // The flipped pair must be two proper triangles (the quad convex).
            if !(orient(p(a), p(d), p(c)) > self.eps && orient(p(d), p(b), p(c)) > self.eps) {
                continue;
            }
            let degenerate =
                !(orient(p(a), p(b), p(c)) > self.eps && orient(p(b), p(a), p(d)) > self.eps);
            if !degenerate && incircle(p(a), p(b), p(c), p(d)) <= self.eps_circle {
                continue;
            }
            if *flips_left == 0 {
                stack.clear();
                return;
            }
            *flips_left -= 1;
            let [n_bc, n_ca] = [adj[t1u][(k1u + 1) % 3], adj[t1u][(k1u + 2) % 3]];
            let [n_ad, n_db] = [
                adj[t2 as usize][(k2 + 1) % 3],
                adj[t2 as usize][(k2 + 2) % 3],
            ];
            self.tris[t1u] = [a, d, c];
            self.tris[t2 as usize] = [d, b, c];
            adj[t1u] = [n_ad, t2, n_ca];
            adj[t2 as usize] = [n_db, n_bc, t1];
            relink(&self.tris, adj, n_ad, d, a, t1);
            relink(&self.tris, adj, n_bc, c, b, t2);
            touched.extend([t1, t2]);
            stack.extend([(t1, 0), (t1, 2), (t2, 0), (t2, 1)]);
        }
    }
}
