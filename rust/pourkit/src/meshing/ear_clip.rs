//! Ear clipping of one ring, holes bridged in first (D. Eberly, "Triangulation by Ear
//! Clipping", Geometric Tools, 2008).

use super::planar::*;
use super::predicates::*;

impl Planar {
    /// One ring from an outer loop and its holes: each hole, rightmost first, is joined to the
    /// nearest vertex of the ring that its rightmost vertex sees, by a bridge walked both ways.
    pub(super) fn bridge(&self, outer: &[u32], mut holes: Vec<&[u32]>) -> Vec<u32> {
        let pts = &self.pts;
        let right = |ring: &[u32]| -> (f64, usize) {
            ring.iter()
                .enumerate()
                .map(|(i, &v)| (pts[v as usize][0], i))
                .fold(
                    (f64::NEG_INFINITY, 0),
                    |best, x| if x.0 > best.0 { x } else { best },
                )
        };
        holes.sort_by(|a, b| right(b).0.total_cmp(&right(a).0));
        let mut ring = outer.to_vec();
        for h in 0..holes.len() {
            let hole = holes[h];
            let mi = right(hole).1;
            let m = hole[mi];
            let pm = pts[m as usize];
            let hole_prev = pts[hole[(mi + hole.len() - 1) % hole.len()] as usize];
            let hole_next = pts[hole[(mi + 1) % hole.len()] as usize];
            let mut candidates: Vec<(f64, usize)> = ring
                .iter()
                .enumerate()
                .map(|(j, &v)| (distance_squared(pm, pts[v as usize]), j))
                .collect();
            candidates.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
            let blocked = |v: u32| {
                let pv = pts[v as usize];
                let edges_of = |r: &[u32]| {
                    (0..r.len())
                        .map(move |i| (r[i], r[(i + 1) % r.len()]))
                        .collect::<Vec<_>>()
                };
                std::iter::once(ring.as_slice())
                    .chain(holes[h..].iter().copied())
                    .flat_map(edges_of)
                    .filter(|&(a, b)| a != m && b != m && a != v && b != v)
                    .any(|(a, b)| segments_meet(pm, pv, pts[a as usize], pts[b as usize], self.eps))
            };
            let chosen = candidates
                .iter()
                .find(|&&(_, j)| {
                    let n = ring.len();
                    let v = ring[j];
                    let (prev, next) = (ring[(j + n - 1) % n], ring[(j + 1) % n]);
                    v != m
                        && locally_inside(
                            pts[prev as usize],
                            pts[v as usize],
                            pts[next as usize],
                            pm,
                        )
                        && locally_inside(hole_prev, pm, hole_next, pts[v as usize])
                        && !blocked(v)
                })
                .or(candidates.first())
                .map(|&(_, j)| j);
            let Some(j) = chosen else { continue };
            let mut spliced = Vec::with_capacity(ring.len() + hole.len() + 2);
            spliced.extend_from_slice(&ring[..=j]);
            spliced.extend((0..=hole.len()).map(|k| hole[(mi + k) % hole.len()]));
            spliced.push(ring[j]);
            spliced.extend_from_slice(&ring[j + 1..]);
            ring = spliced;
        }
        ring
    }

    /// Ear clipping of one counter-clockwise ring (which may pass a vertex twice, along a
    /// bridge). An ear is a convex corner whose triangle holds no other vertex of the ring;
    /// failing any, a convex corner with no vertex strictly inside; failing that (a broken
    /// ring), a fan of what is left, which keeps the mesh closed if not pretty.
    pub(super) fn ear_clip(&mut self, ring: &[u32]) {
        let m = ring.len();
        if m < 3 {
            return;
        }
        let pts = &self.pts;
        let at = |j: usize| pts[ring[j] as usize];
        let mut prev: Vec<usize> = (0..m).map(|i| (i + m - 1) % m).collect();
        let mut next: Vec<usize> = (0..m).map(|i| (i + 1) % m).collect();
        let (mut remaining, mut i, mut misses, mut strict) = (m, 0, 0, true);
        while remaining > 3 {
            let (p, x) = (prev[i], next[i]);
            let (a, b, c) = (at(p), at(i), at(x));
            let area = orient(a, b, c);
            let mut ear = if strict { area > self.eps } else { area > 0.0 };
            if ear {
                let same =
                    |j: usize| ring[j] == ring[p] || ring[j] == ring[i] || ring[j] == ring[x];
                let tolerance = if strict { -self.eps } else { self.eps };
                let mut j = next[x];
                while j != p {
                    let q = at(j);
                    if !same(j)
                        && orient(a, b, q) > tolerance
                        && orient(b, c, q) > tolerance
                        && orient(c, a, q) > tolerance
                    {
                        ear = false;
                        break;
                    }
                    j = next[j];
                }
            }
            if ear {
                self.tris.push([ring[p], ring[i], ring[x]]);
                next[p] = x;
                prev[x] = p;
                remaining -= 1;
                (i, misses, strict) = (p, 0, true);
            } else {
                i = x;
                misses += 1;
                if misses > remaining {
                    if strict {
                        (strict, misses) = (false, 0);
                    } else {
                        let start = i;
                        let mut j = next[start];
                        while next[j] != start {
                            self.tris.push([ring[start], ring[j], ring[next[j]]]);
                            j = next[j];
                        }
                        return;
                    }
                }
            }
        }
        self.tris.push([ring[prev[i]], ring[i], ring[next[i]]]);
    }
}
