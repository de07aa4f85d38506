//! Loop chaining: the boundary edges of the clipped walls, reversed, chained into closed loops
//! (counter-clockwise around the liquid, clockwise around holes); where loops touch at a vertex
//! each keeps to its own side (the smallest counter-clockwise turn, as in a planar map's face
//! walk).

use super::predicates::*;

/// Chains directed edges (each vertex has as many edges in as out) into closed loops. Where
/// a vertex has several ways out (two loops touching there), the walk takes the one that keeps
/// the region it is going round on its left: the smallest counter-clockwise turn from the way
/// out back to the way in.
pub(super) fn chain_loops(edges: &[(u32, u32)], pts: &[P2]) -> Vec<Vec<u32>> {
    let mut sorted = edges.to_vec();
    sorted.sort_unstable();
    let mut used = vec![false; sorted.len()];
    let mut loops = Vec::new();
    let angle = |from: P2, to: P2| (to[1] - from[1]).atan2(to[0] - from[0]);
    for first in 0..sorted.len() {
        if used[first] {
            continue;
        }
        used[first] = true;
        let (start, mut at) = sorted[first];
        let mut previous = start;
        let mut ring = vec![start];
        while at != start && ring.len() <= sorted.len() {
            ring.push(at);
            let begin = sorted.partition_point(|e| e.0 < at);
            let end = sorted.partition_point(|e| e.0 <= at);
            let mut ways = (begin..end).filter(|&e| !used[e]);
            let best = match (ways.next(), ways.next()) {
                (Some(e), None) => Some(e),
                (None, _) => None,
                (Some(_), Some(_)) => {
                    let back = angle(pts[at as usize], pts[previous as usize]);
                    let turn = |e: usize| {
                        let out = angle(pts[at as usize], pts[sorted[e].1 as usize]);
                        (back - out).rem_euclid(std::f64::consts::TAU)
                    };
                    (begin..end)
                        .filter(|&e| !used[e])
                        .min_by(|&x, &y| turn(x).total_cmp(&turn(y)))
                }
            };
            let Some(e) = best else {
                break; // Not closed: cannot happen for the boundary of a closed mesh's clip.
            };
            used[e] = true;
            previous = at;
            at = sorted[e].1;
        }
        if ring.len() >= 3 {
            loops.push(ring);
        }
    }
    loops
}
