//! Exact-enough 2-D predicates of the surface's plane: orientation and in-circle tests (the
//! determinants of J. R. Shewchuk, "Adaptive precision floating-point arithmetic and fast robust
//! geometric predicates", DCG 18, 1997, in plain f64 with a tolerance), ring area and
//! point-in-ring (the even-odd rule), segment intersection and the "locally inside" test of
//! ear clipping.

pub(super) type P2 = [f64; 2];

/// Twice the signed area of `a, b, c`: positive counter-clockwise.
pub(super) fn orient(a: P2, b: P2, c: P2) -> f64 {
    (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
}

/// Positive when `d` lies inside the circle through the counter-clockwise `a, b, c`.
pub(super) fn incircle(a: P2, b: P2, c: P2, d: P2) -> f64 {
    let (ax, ay) = (a[0] - d[0], a[1] - d[1]);
    let (bx, by) = (b[0] - d[0], b[1] - d[1]);
    let (cx, cy) = (c[0] - d[0], c[1] - d[1]);
    (ax * ax + ay * ay) * (bx * cy - cx * by)
        + (bx * bx + by * by) * (cx * ay - ax * cy)
        + (cx * cx + cy * cy) * (ax * by - bx * ay)
}

pub(super) fn distance_squared(a: P2, b: P2) -> f64 {
    (a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)
}

/// Twice the signed area of a closed polygon (shoelace).
pub(super) fn ring_area(ring: &[u32], pts: &[P2]) -> f64 {
    (0..ring.len())
        .map(|i| {
            let (p, q) = (
                pts[ring[i] as usize],
                pts[ring[(i + 1) % ring.len()] as usize],
            );
            p[0] * q[1] - q[0] * p[1]
        })
        .sum()
}

/// Whether `p` is inside the polygon (crossing number).
pub(super) fn inside_ring(p: P2, ring: &[u32], pts: &[P2]) -> bool {
    let mut inside = false;
    for i in 0..ring.len() {
        let (a, b) = (
            pts[ring[i] as usize],
            pts[ring[(i + 1) % ring.len()] as usize],
        );
        if (a[1] > p[1]) != (b[1] > p[1]) {
            let x = a[0] + (p[1] - a[1]) / (b[1] - a[1]) * (b[0] - a[0]);
            if p[0] < x {
                inside = !inside;
            }
        }
    }
    inside
}

/// Whether the segments `p1 p2` and `p3 p4` meet (touching counts), with tolerance `eps` on
/// the orientation tests.
pub(super) fn segments_meet(p1: P2, p2: P2, p3: P2, p4: P2, eps: f64) -> bool {
    let d1 = orient(p3, p4, p1);
    let d2 = orient(p3, p4, p2);
    let d3 = orient(p1, p2, p3);
    let d4 = orient(p1, p2, p4);
    let opposite = |x: f64, y: f64| (x > eps && y < -eps) || (x < -eps && y > eps);
    if opposite(d1, d2) && opposite(d3, d4) {
        return true;
    }
    let within = |a: P2, b: P2, p: P2| {
        p[0] >= a[0].min(b[0])
            && p[0] <= a[0].max(b[0])
            && p[1] >= a[1].min(b[1])
            && p[1] <= a[1].max(b[1])
    };
    (d1.abs() <= eps && within(p3, p4, p1))
        || (d2.abs() <= eps && within(p3, p4, p2))
        || (d3.abs() <= eps && within(p1, p2, p3))
        || (d4.abs() <= eps && within(p1, p2, p4))
}

/// Whether the direction from `v` to `q` lies inside the polygon's angle at `v` (the polygon
/// counter-clockwise around its region, `prev` and `next` the neighbours of `v`).
pub(super) fn locally_inside(prev: P2, v: P2, next: P2, q: P2) -> bool {
    if orient(prev, v, next) >= 0.0 {
        orient(prev, v, q) > 0.0 && orient(v, next, q) > 0.0
    } else {
        orient(prev, v, q) > 0.0 || orient(v, next, q) > 0.0
    }
}
