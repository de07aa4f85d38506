//! The fast path of the surface: a region bounded by one loop (no holes) is filled with a
//! fixed hexagonal lattice of the spacing instead of being ear-clipped and refined point by
//! point. The lattice's rows are cut by the loop (scanlines), the points kept a margin inside
//! it, consecutive rows zipped into triangles (equilateral in the bulk), and the strip between
//! the loop and the lattice's outline stitched by the shorter diagonal (H. Fuchs, Z. M. Kedem &
//! S. P. Uselton, "Optimal surface reconstruction from planar contours", CACM 20(10), 1977, in
//! its greedy form). Every stitched triangle must turn counter-clockwise: then, the stitch's
//! boundary being the loop less the outline, the triangles cover the strip exactly once (the
//! sum of positively oriented triangles is the winding number of their boundary). Where that
//! fails, or a scanline meets the loop more than twice, nothing is kept and the caller takes
//! the general path. Lawson's flips then mend the stitched and the uneven triangles only, and
//! the bisection splits what is still longer than the longest edge allowed.

use super::planar::*;
use super::predicates::*;

/// How far inside the loop lattice points are kept, in spacings.
const MARGIN: f64 = 0.4;

impl Planar {
    /// Fills the counter-clockwise `ring` (this planar's points) with the lattice of `spacing`,
    /// then refines as [`refine`](Planar::refine) does; false (and nothing changed) where the
    /// fast path does not apply.
    pub(super) fn lattice(&mut self, ring: &[u32], spacing: f64) -> bool {
        let (boundary, area) = (self.pts.len(), ring_area(ring, &self.pts));
        if !(spacing.is_finite() && area > 0.0 && ring.len() >= 3) {
            return false;
        }
        let Some(rows) = self.rows(ring, spacing) else {
            return false;
        };
        let mut tris = Vec::with_capacity(2 * rows.iter().map(Vec::len).sum::<usize>());
        for pair in rows.windows(2) {
            zip_rows(&self.pts, &pair[0], &pair[1], &mut tris);
        }
        let outline = outline(&rows);
        let lattice_tris = tris.len();
        if !stitch(&self.pts, ring, &outline, self.eps, &mut tris) {
            self.pts.truncate(boundary);
            return false;
        }
        // Flips to mend: the stitched triangles and the lattice's uneven ones (row ends).
        let even = spacing * spacing * (1.0 + 1e-6);
        let mut stack = Vec::new();
        for (t, tri) in tris.iter().enumerate() {
            let uneven = (0..3).any(|k| {
                distance_squared(
                    self.pts[tri[k] as usize],
                    self.pts[tri[(k + 1) % 3] as usize],
                ) > even
            });
            if t >= lattice_tris || uneven {
                stack.extend((0..3).map(|k| (t as u32, k as u8)));
            }
        }
        self.tris = tris;
        self.area = area;
        self.refine_from(spacing, stack);
        true
    }

    /// The lattice's rows inside the loop, lowest first, each left to right (their points
    /// added to `pts`); `None` where a scanline meets the loop other than twice, a row between
    /// two others is empty, or fewer than two rows hold points.
    fn rows(&mut self, ring: &[u32], spacing: f64) -> Option<Vec<Vec<u32>>> {
        let height = spacing * 3f64.sqrt() / 2.0;
        let margin = MARGIN * spacing;
        let (low, high) = ring
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &v| {
                let y = self.pts[v as usize][1];
                (l.min(y), h.max(y))
            });
        let first = ((low + margin) / height).ceil() as i64;
        let last = ((high - margin) / height).floor() as i64;
        if last < first || last.saturating_sub(first) > 1 << 16 {
            return None;
        }
        // Row r's three scanlines, y = (first + r)·height + (w − 1)·margin for w = 0, 1, 2: each
        // ring edge visits only the lines across its own height range.
        let count = (last - first + 1) as usize;
        let line =
            |r: usize, w: usize| (first + r as i64) as f64 * height + (w as f64 - 1.0) * margin;
        let mut crossings = vec![([0.0f64; 2], 0usize); 3 * count];
        for i in 0..ring.len() {
            let a = self.pts[ring[i] as usize];
            let b = self.pts[ring[(i + 1) % ring.len()] as usize];
            let (lo, hi) = (a[1].min(b[1]), a[1].max(b[1]));
            for w in 0..3 {
                let off = (w as f64 - 1.0) * margin;
                let r0 = (((lo - off) / height).floor() as i64 - 1 - first).max(0);
                let r1 = (((hi - off) / height).ceil() as i64 + 1 - first).min(count as i64 - 1);
                for r in r0..=r1 {
                    let y = line(r as usize, w);
                    if (a[1] > y) != (b[1] > y) {
                        let (xs, n) = &mut crossings[3 * r as usize + w];
                        if *n == 2 {
                            return None;
                        }
                        xs[*n] = a[0] + (y - a[1]) / (b[1] - a[1]) * (b[0] - a[0]);
                        *n += 1;
                    }
                }
            }
        }
        let mut rows: Vec<Vec<u32>> = Vec::new();
        for r in 0..count {
            let (j, y) = (first + r as i64, line(r, 1));
            let (mut left, mut right) = (f64::NEG_INFINITY, f64::INFINITY);
            for &(xs, n) in &crossings[3 * r..3 * r + 3] {
                if n != 2 {
                    return None;
                }
                left = left.max(xs[0].min(xs[1]));
                right = right.min(xs[0].max(xs[1]));
            }
            let shift = if j.rem_euclid(2) == 1 { 0.5 } else { 0.0 };
            let from = ((left + margin) / spacing - shift).ceil() as i64;
            let to = ((right - margin) / spacing - shift).floor() as i64;
            if to < from {
                if !rows.is_empty() {
                    rows.push(Vec::new()); // refused below unless only rows follow that are empty
                }
                continue;
            }
            if rows.last().is_some_and(Vec::is_empty) || to.saturating_sub(from) > 1 << 16 {
                return None;
            }
            let mut row = Vec::with_capacity((to - from + 1) as usize);
            for i in from..=to {
                self.pts.push([(i as f64 + shift) * spacing, y]);
                row.push((self.pts.len() - 1) as u32);
            }
            rows.push(row);
        }
        while rows.last().is_some_and(Vec::is_empty) {
            rows.pop();
        }
        (rows.len() >= 2).then_some(rows)
    }
}

/// Triangles between a row and the one above it (each left to right), counter-clockwise.
fn zip_rows(pts: &[P2], below: &[u32], above: &[u32], tris: &mut Vec<[u32; 3]>) {
    let (mut i, mut k) = (0, 0);
    let x = |v: u32| pts[v as usize][0];
    while i + 1 < below.len() || k + 1 < above.len() {
        let along_below =
            k + 1 == above.len() || (i + 1 < below.len() && x(below[i + 1]) < x(above[k + 1]));
        if along_below {
            tris.push([below[i], below[i + 1], above[k]]);
            i += 1;
        } else {
            tris.push([below[i], above[k + 1], above[k]]);
            k += 1;
        }
    }
}

/// The lattice's outline, counter-clockwise: the lowest row, the right ends going up, the
/// highest row backwards, the left ends going down.
fn outline(rows: &[Vec<u32>]) -> Vec<u32> {
    let mut out: Vec<u32> = rows[0].clone();
    for row in &rows[1..rows.len() - 1] {
        out.extend(row.last());
    }
    out.extend(rows[rows.len() - 1].iter().rev());
    for row in rows[1..rows.len() - 1].iter().rev() {
        out.extend(row.first());
    }
    out
}

/// Stitches the strip between the counter-clockwise `ring` and the `outline` inside it; false
/// where a triangle would not turn counter-clockwise.
fn stitch(pts: &[P2], ring: &[u32], outline: &[u32], eps: f64, tris: &mut Vec<[u32; 3]>) -> bool {
    let (n, m) = (ring.len(), outline.len());
    let p = |v: u32| pts[v as usize];
    let start = p(ring[0]);
    let j0 = (0..m)
        .min_by(|&a, &b| {
            distance_squared(start, p(outline[a]))
                .total_cmp(&distance_squared(start, p(outline[b])))
        })
        .unwrap_or(0);
    let (mut i, mut j) = (0, 0);
    let b = |i: usize| ring[i % n];
    let l = |j: usize| outline[(j0 + j) % m];
    while i < n || j < m {
        let on_ring = i < n && orient(p(b(i)), p(b(i + 1)), p(l(j))) > eps;
        let on_outline = j < m && orient(p(l(j + 1)), p(l(j)), p(b(i))) > eps;
        let take_ring = match (on_ring, on_outline) {
            (false, false) => return false,
            (true, true) => {
                distance_squared(p(b(i + 1)), p(l(j))) <= distance_squared(p(b(i)), p(l(j + 1)))
            }
            (ring_only, _) => ring_only,
        };
        if take_ring {
            tris.push([b(i), b(i + 1), l(j)]);
            i += 1;
        } else {
            tris.push([l(j + 1), l(j), b(i)]);
            j += 1;
        }
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::meshing::liquid::LONGEST_EDGE;

    /// A polygon's points (counter-clockwise) and the ring over them.
    fn planar(points: &[P2]) -> (Planar, Vec<u32>) {
        (
            Planar::new(points.to_vec()),
            (0..points.len() as u32).collect(),
        )
    }

    #[test]
    fn a_disc_is_filled_by_the_lattice_and_tiled_exactly_once() {
        let (r, spacing, n) = (0.04, 0.005, 56);
        let disc: Vec<P2> = (0..n)
            .map(|k| {
                let a = std::f64::consts::TAU * f64::from(k) / f64::from(n);
                [r * a.cos() + 0.003, 0.8 * r * a.sin() - 0.001]
            })
            .collect();
        let (mut p, ring) = planar(&disc);
        let area = 0.5 * ring_area(&ring, &p.pts);
        assert!(p.lattice(&ring, spacing));
        let mut sum = 0.0;
        let mut longest = 0.0f64;
        for t in &p.tris {
            let q = t.map(|i| p.pts[i as usize]);
            let twice = orient(q[0], q[1], q[2]);
            assert!(twice > 0.0, "a triangle turns clockwise: {t:?}");
            sum += 0.5 * twice;
            for k in 0..3 {
                longest = longest.max(distance_squared(q[k], q[(k + 1) % 3]).sqrt());
            }
        }
        // Positive triangles whose areas add up to the disc's cover it once (and the mesh
        // they make is closed: neighbours finds a manifold).
        assert!((sum - area).abs() < 1e-9 * area, "{sum} vs {area}");
        assert!(neighbours(&p.tris).is_some());
        assert!(
            longest <= LONGEST_EDGE * spacing * (1.0 + 1e-9),
            "{longest}"
        );
        // About one interior vertex per lattice cell, less the margin's strip.
        let interior = (p.pts.len() - disc.len()) as f64;
        let cells = area / (3f64.sqrt() / 2.0 * spacing * spacing);
        assert!(
            interior > 0.75 * cells && interior < 1.05 * cells,
            "{interior} vs {cells}"
        );
    }

    #[test]
    fn a_region_a_scanline_crosses_more_than_twice_is_left_to_the_general_path() {
        // A comb of three teeth: every row through the teeth meets the loop six times.
        let mut u: Vec<P2> = vec![[0.0, 0.0], [0.1, 0.0], [0.1, 0.1]];
        for x in [0.08, 0.04] {
            u.extend([[x, 0.1], [x, 0.03], [x - 0.02, 0.03], [x - 0.02, 0.1]]);
        }
        u.push([0.0, 0.1]);
        let (mut p, ring) = planar(&u);
        assert!(!p.lattice(&ring, 0.005));
        assert_eq!(p.pts.len(), u.len());
        assert!(p.tris.is_empty());
        // Too coarse a spacing (no lattice rows) or none at all: the general path too.
        assert!(!p.lattice(&ring, 1.0));
        assert!(!p.lattice(&ring, f64::INFINITY));
        assert_eq!(p.pts.len(), u.len());
    }
}
