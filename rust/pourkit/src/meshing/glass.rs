//! The glass around a cavity: a closed wall of a given thickness, for drawing the container
//! (the liquid inside is [`liquid`](super::liquid)).
//!
//! The inner surface is the cavity's own surface without its opening, turned to face the
//! liquid. The outer surface is that surface offset outward: each vertex moves by the `d` that
//! best puts every face around it at distance `thickness` (the least-squares solution of
//! `d · n_f = thickness` over its faces' unit normals `n_f`, weighted by the faces' angles at
//! the vertex). On a flat face that is the vertex normal times the thickness; at an edge or a
//! corner it is the true offset corner (a cup's bottom rim moves out and down by the
//! thickness each way, not √½ of it along the bisector, which would thin the wall there by
//! 30 %); where the faces leave a direction free (along the vertical side of a cup's rim) the
//! vertex does not move along it, so a cup's rim stays level. This is the "even thickness"
//! shell of modelling tools; compare vertex-normal extrusion (offset along the normal), which
//! thins every crease. A strip across the rim joins the two surfaces, so the wall is closed
//! and consistently oriented.

use std::collections::HashSet;

use glam::Vec4;

use super::normals::{angle_weighted_normals, unit_normals};
use crate::container::Cavity;
use crate::container::cavity::{Vec64, narrow};
use crate::mesh::MeshBuffers;

/// No vertex, in index maps.
const NONE: u32 = u32::MAX;
/// Longest move of an outer vertex, in thicknesses: a needle-sharp tip would otherwise send
/// its vertex far out (1/sin of the half-angle); there the wall is thinner than asked.
const MOST_OFFSET: f64 = 3.0;
/// Regularisation of the least-squares offset, as a fraction of its matrix's trace: picks the
/// shortest solution where the faces leave a direction free, and is far too small to move a
/// constrained one.
const REGULARISATION: f64 = 1e-9;

/// The glass: the cavity offset outward by `thickness` (m) along smoothed vertex normals, as a
/// closed wall: inner surface = the cavity's surface minus the opening (normals inward, facing
/// the liquid), outer surface = the offset surface minus its opening, joined by a strip across
/// the rim. Closed and consistently oriented. Colour `color` (e.g. a transparent glass tint).
///
/// The offset is the even-thickness one described in the module's notes, capped at 3 ×
/// `thickness` per vertex. Normals: the inner surface's are its angle-weighted vertex normals
/// reversed, the outer surface's its own; the rim strip shares their vertices. A thickness that
/// is not finite and positive gives a wall of zero thickness (both surfaces in one place). The
/// enclosed volume is that of the glass itself: the offset solid's minus the cavity's.
///
/// ```
/// use pourkit::meshing::glass;
/// use pourkit::glam::Vec4;
/// let cup = pourkit::Cavity::cup(0.04, 0.1, 64)?;
/// let wall = glass(&cup, 0.003, Vec4::new(0.9, 0.95, 1.0, 0.2));
/// assert!(wall.is_closed());
/// // A wall 3 mm thick on the sides and the bottom: π((r+t)²(h+t) − r²h), to a fraction of 1 %.
/// let want = std::f64::consts::PI * (0.043f64.powi(2) * 0.103 - 0.04f64.powi(2) * 0.1);
/// assert!((wall.enclosed_volume() - want).abs() < 0.01 * want);
/// # Ok::<(), pourkit::PourError>(())
/// ```
///
/// The cavity keeps the last glass made, so asking again with the same thickness and colour
/// (every frame of a scene) copies it instead of building it again.
#[must_use]
pub fn glass(cavity: &Cavity, thickness: f32, color: Vec4) -> MeshBuffers {
    let key = [thickness.to_bits()]
        .into_iter()
        .chain(color.to_array().map(f32::to_bits))
        .map(u64::from)
        .collect::<Vec<u64>>();
    let kept = cavity
        .glass
        .get_or_build(&key, || build(cavity, thickness, color));
    MeshBuffers::clone(&kept.mesh)
}

/// [`glass`], built.
fn build(cavity: &Cavity, thickness: f32, color: Vec4) -> MeshBuffers {
    let solid = cavity.solid();
    let thickness = f64::from(thickness);
    let thickness = if thickness.is_finite() && thickness > 0.0 {
        thickness
    } else {
        0.0
    };

    // The walls (every face but the opening's), renumbered to the vertices they use.
    let source: Vec<[u32; 3]> = solid
        .corners
        .iter()
        .enumerate()
        .filter(|(t, _)| !cavity.is_opening(*t))
        .map(|(_, c)| *c)
        .collect();
    let mut renumber = vec![NONE; solid.points.len()];
    let mut points: Vec<Vec64> = Vec::new();
    for &i in source.iter().flatten() {
        if renumber[i as usize] == NONE {
            renumber[i as usize] = points.len() as u32;
            points.push(solid.points[i as usize]);
        }
    }
    let walls: Vec<[u32; 3]> = source
        .iter()
        .map(|t| t.map(|i| renumber[i as usize]))
        .collect();
    let count = points.len() as u32;

    // The rim: the walls' edges whose other side is an opening face.
    let edges = |c: &[u32; 3]| [(c[0], c[1]), (c[1], c[2]), (c[2], c[0])];
    let opening: HashSet<(u32, u32)> = solid
        .corners
        .iter()
        .enumerate()
        .filter(|(t, _)| cavity.is_opening(*t))
        .flat_map(|(_, c)| edges(c))
        .collect();
    let rim: Vec<(u32, u32)> = source
        .iter()
        .flat_map(edges)
        .filter(|&(a, b)| opening.contains(&(b, a)))
        .map(|(a, b)| (renumber[a as usize], renumber[b as usize]))
        .collect();

    // Per vertex, the angle-weighted normal and the least-squares system of its faces.
    let sums = angle_weighted_normals(&points, &walls);
    let systems = face_systems(&points, &walls);
    let mut all = points.clone();
    for (i, p) in points.iter().enumerate() {
        let s = sums[i];
        let normal = if s.length() > 0.0 {
            s / s.length()
        } else {
            Vec64::ZERO
        };
        let (m, b) = systems[i];
        all.push(*p + offset(m, b * thickness, normal, thickness));
    }

    let mut indices = Vec::with_capacity(2 * walls.len() + 2 * rim.len());
    indices.extend(walls.iter().map(|&[a, b, c]| [a, c, b]));
    let outer: Vec<[u32; 3]> = walls.iter().map(|t| t.map(|i| i + count)).collect();
    indices.extend_from_slice(&outer);
    for &(a, b) in &rim {
        // The inner surface runs b -> a here and the outer a' -> b': the strip runs back.
        indices.push([a, b, b + count]);
        indices.push([a, b + count, a + count]);
    }

    let up = Vec64::new(0.0, 1.0, 0.0);
    let mut normals: Vec<_> = unit_normals(&sums, up).into_iter().map(|n| -n).collect();
    let outer_sums = angle_weighted_normals(&all, &outer);
    normals.extend(unit_normals(&outer_sums[count as usize..], up));
    MeshBuffers {
        positions: all.iter().map(|p| narrow(*p)).collect(),
        normals,
        colors: vec![color; all.len()],
        indices,
    }
}

/// Per vertex, the least-squares system of its faces for the even-thickness offset:
/// `(Σ w n nᵀ, Σ w n)` over its faces' unit normals `n`, weighted by the faces' angles `w` at
/// the vertex; `Σ w n nᵀ` as `[xx, xy, xz, yy, yz, zz]`.
fn face_systems(points: &[Vec64], walls: &[[u32; 3]]) -> Vec<([f64; 6], Vec64)> {
    let mut systems = vec![([0.0f64; 6], Vec64::ZERO); points.len()];
    for tri in walls {
        let p = tri.map(|i| points[i as usize]);
        let n = (p[1] - p[0]).cross(p[2] - p[0]);
        let length = n.length();
        if length.is_nan() || length <= 0.0 {
            continue;
        }
        let n = n / length;
        for k in 0..3 {
            let (u, v) = (p[(k + 1) % 3] - p[k], p[(k + 2) % 3] - p[k]);
            let w = u.cross(v).length().atan2(u.dot(v));
            let (m, b) = &mut systems[tri[k] as usize];
            let outer = [
                n.x * n.x,
                n.x * n.y,
                n.x * n.z,
                n.y * n.y,
                n.y * n.z,
                n.z * n.z,
            ];
            (0..6).for_each(|j| m[j] += w * outer[j]);
            *b = *b + n * w;
        }
    }
    systems
}

/// The least-squares move `d` of a vertex: `(M + εI) d = rhs`, with `M = Σ w n nᵀ` given as
/// `[xx, xy, xz, yy, yz, zz]`. Falls back to `thickness · normal` where the solution is not
/// finite or points inward, and is capped at [`MOST_OFFSET`] thicknesses.
fn offset(m: [f64; 6], rhs: Vec64, normal: Vec64, thickness: f64) -> Vec64 {
    let fallback = normal * thickness;
    let trace = m[0] + m[3] + m[5];
    if trace.is_nan() || trace <= 0.0 {
        return fallback;
    }
    let e = REGULARISATION * trace;
    let (xx, xy, xz, yy, yz, zz) = (m[0] + e, m[1], m[2], m[3] + e, m[4], m[5] + e);
    // The inverse of the symmetric matrix by cofactors.
    let (c00, c01, c02) = (yy * zz - yz * yz, xz * yz - xy * zz, xy * yz - xz * yy);
    let (c11, c12, c22) = (xx * zz - xz * xz, xy * xz - xx * yz, xx * yy - xy * xy);
    let det = xx * c00 + xy * c01 + xz * c02;
    let d = Vec64::new(
        c00 * rhs.x + c01 * rhs.y + c02 * rhs.z,
        c01 * rhs.x + c11 * rhs.y + c12 * rhs.z,
        c02 * rhs.x + c12 * rhs.y + c22 * rhs.z,
    ) / det;
    if !(d.is_finite() && d.dot(normal) > 0.0) {
        return fallback;
    }
    let length = d.length();
    if length > MOST_OFFSET * thickness {
        d * (MOST_OFFSET * thickness / length)
    } else {
        d
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::container::cavity::Widen;
    use crate::meshing::liquid::tests::{boot, bottle};
    use glam::Vec3;
    use std::f64::consts::PI;

    const TINT: Vec4 = Vec4::new(0.9, 0.95, 1.0, 0.2);

    #[test]
    fn the_kept_glass_is_the_one_asked_for() {
        let cup = Cavity::cup(0.04, 0.1, 32).expect("cup");
        let first = glass(&cup, 0.003, TINT);
        assert_eq!(first, build(&cup, 0.003, TINT));
        assert_eq!(glass(&cup, 0.003, TINT), first, "kept");
        let thicker = glass(&cup, 0.005, TINT);
        assert_eq!(thicker, build(&cup, 0.005, TINT));
        assert_ne!(thicker, first);
        let red = Vec4::new(1.0, 0.0, 0.0, 0.5);
        assert_eq!(glass(&cup, 0.005, red), build(&cup, 0.005, red));
        assert_eq!(glass(&cup, 0.003, TINT), first, "rebuilt as it was");
    }

    fn well_formed(name: &str, mesh: &MeshBuffers) {
        assert!(mesh.is_closed(), "{name}: not closed");
        assert_eq!(mesh.normals.len(), mesh.positions.len());
        assert!(mesh.colors.iter().all(|c| *c == TINT));
        assert!(mesh.positions.iter().all(|p| p.is_finite()), "{name}");
        for n in &mesh.normals {
            assert!((n.length() - 1.0).abs() < 1e-5, "{name}: normal {n}");
        }
    }

    /// Area of the cavity's walls (all but the opening), m².
    fn wall_area(cavity: &Cavity) -> f64 {
        let solid = cavity.solid();
        (0..solid.corners.len())
            .filter(|&t| !cavity.is_opening(t))
            .map(|t| {
                let p = solid.corners[t].map(|i| solid.points[i as usize]);
                0.5 * (p[1] - p[0]).cross(p[2] - p[0]).length()
            })
            .sum()
    }

    #[test]
    fn cup_wall_is_the_offset_cup() {
        let (r, h, t, n) = (0.04f64, f64::from(0.1f32), 0.003f64, 64u32);
        let cup = Cavity::cup(r as f32, h as f32, n).expect("valid cup");
        let wall = glass(&cup, t as f32, TINT);
        well_formed("cup", &wall);
        // The polygon offset exactly: apothem a + t on the sides, t below the floor.
        let circumradius = f64::from(cup.rim()[0].x);
        let half = PI / f64::from(n);
        let apothem = circumradius * half.cos();
        let polygon = |a: f64| f64::from(n) * a * a * half.tan();
        let exact = polygon(apothem + t) * (h + t) - polygon(apothem) * h;
        let round = PI * ((r + t).powi(2) * (h + t) - r * r * h);
        let got = wall.enclosed_volume();
        eprintln!(
            "cup glass 3 mm: {got:.4e} m³; offset polygon {exact:.4e} ({:.1e} off), \
             round cup π((r+t)²(h+t) − r²h) {round:.4e} ({:.1e} off)",
            (got - exact).abs() / exact,
            (got - round).abs() / round
        );
        assert!((got - exact).abs() < 1e-5 * exact);
        assert!((got - round).abs() < 0.01 * round);
        // The rim stays level: every vertex at the top is at the rim's height.
        let top = wall.positions.iter().map(|p| p.y).fold(f32::MIN, f32::max);
        assert_eq!(top, h as f32);
        // Inner normals face the axis (the liquid), outer ones away from it.
        let count = wall.positions.len() / 2;
        for (i, (p, nrm)) in wall.positions.iter().zip(&wall.normals).enumerate() {
            let radial = Vec3::new(p.x, 0.0, p.z);
            if radial.length() > 0.5 * r as f32 && p.y > 0.01 && p.y < 0.09 {
                let facing = nrm.dot(radial.normalize());
                assert!(
                    if i < count {
                        facing < -0.99
                    } else {
                        facing > 0.99
                    },
                    "{i}: {nrm}"
                );
            }
        }
    }

    #[test]
    fn every_cavity_gives_a_closed_wall() {
        let t = 0.002f32;
        let boxy = Cavity::cuboid(Vec3::new(0.1, 0.05, 0.2)).expect("valid box");
        let cavities = [
            ("cup", Cavity::cup(0.04, 0.1, 24).expect("cup")),
            (
                "beaker",
                Cavity::beaker(0.04, 0.1, 0.015, 64).expect("beaker"),
            ),
            ("flask", Cavity::cone(0.05, 0.02, 0.12, 48).expect("flask")),
            ("cone", Cavity::cone(0.0, 0.03, 0.08, 32).expect("cone")),
            ("box", boxy.clone()),
            ("boot", boot()),
            ("bottle", bottle()),
        ];
        for (name, cavity) in &cavities {
            let wall = glass(cavity, t, TINT);
            well_formed(name, &wall);
            // About the walls' area times the thickness (more at convex creases, less at
            // concave ones).
            let shell = wall_area(cavity) * f64::from(t);
            let got = wall.enclosed_volume();
            eprintln!("{name} glass 2 mm: {got:.4e} m³, area × thickness {shell:.4e}");
            assert!(
                got > 0.8 * shell && got < 1.3 * shell,
                "{name}: {got} vs {shell}"
            );
        }
        // A box's offset is exact: corners move by (t, t, t).
        let wall = glass(&boxy, t, TINT);
        let (x, y, z, t) = (0.1f64, 0.05f64, 0.2f64, f64::from(t));
        let want = (x + 2.0 * t) * (y + t) * (z + 2.0 * t) - boxy.volume();
        assert!((wall.enclosed_volume() - want).abs() < 1e-5 * want);
        let lowest = wall
            .positions
            .iter()
            .map(|p| p.widen().y)
            .fold(f64::MAX, f64::min);
        assert!((lowest + t).abs() < 1e-7);
    }

    #[test]
    fn no_thickness_gives_a_flat_closed_wall() {
        let cup = Cavity::cup(0.04, 0.1, 16).expect("valid cup");
        for t in [0.0, -0.01, f32::NAN, f32::INFINITY] {
            let wall = glass(&cup, t, TINT);
            well_formed("cup", &wall);
            assert!(wall.enclosed_volume().abs() < 1e-12, "{t}");
        }
    }
}
