//! The body of liquid held in a cavity as a closed mesh: the entry points ([`liquid_body`],
//! [`liquid_under`], [`container_liquid`]), the body's assembly from the clipped walls and the
//! triangulated surface, and its rounding to f32 keeping the volume. The algorithms are in the
//! files beside this one (see the module's notes).

use std::collections::HashMap;
use std::hash::{BuildHasherDefault, Hasher};
use std::sync::Arc;

use glam::{Vec3, Vec4};

use super::clip::*;
use super::held::held_liquid;
use super::meniscus::Meniscus;
use super::normals::*;
use crate::container::Container;
use crate::container::cavity::{Solid, Vec64, Widen, narrow, plane_normal};
use crate::container::surface::{Paraboloid, Surface};
use crate::mesh::MeshBuffers;

/// A hash map keyed by vertex indices. Its maps are only looked into, never iterated, so the
/// hasher does not touch the output; a multiply-rotate hash (as in rustc's FxHash) is several
/// times faster than the default SipHash, which guards against keys chosen by an attacker.
pub(super) type IndexMap<K, V> = HashMap<K, V, BuildHasherDefault<IndexHasher>>;

/// The hasher of [`IndexMap`].
#[derive(Debug, Clone, Copy, Default)]
pub(super) struct IndexHasher(u64);

impl Hasher for IndexHasher {
    fn finish(&self) -> u64 {
        self.0
    }

    fn write(&mut self, bytes: &[u8]) {
        bytes.iter().for_each(|&b| self.write_u64(u64::from(b)));
    }

    fn write_u32(&mut self, i: u32) {
        self.write_u64(u64::from(i));
    }

    fn write_u64(&mut self, i: u64) {
        self.0 = (self.0.rotate_left(5) ^ i).wrapping_mul(0x51_7c_c1_b7_27_22_0a_95);
    }
}

/// No vertex, in index maps.
pub(super) const NONE: u32 = u32::MAX;
/// The finest surface spacing, as a fraction of the solid's bounding-box diagonal: a finer
/// request is raised to it, so a surface has at most about 2·10⁴ vertices.
pub(super) const FINEST_SPACING: f64 = 1.0 / 128.0;
/// The longest interior edge of the free surface, in spacings. Bisection leaves edges between
/// half this and this, so √2 puts their mean at the spacing and the vertex count at that of a
/// hexagonal lattice of that spacing (one vertex per (√3/2)·spacing²), within 10 % in the tests.
pub(super) const LONGEST_EDGE: f64 = std::f64::consts::SQRT_2;
/// Most clippings of a swirl's bent surface while its offset is settled (once in a cylinder,
/// a few where the walls slope or the liquid runs dry on the axis).
pub(super) const MAX_BEND_PASSES: usize = 8;
/// Tolerance of the plane's 2-D predicates, as a fraction of the surface's size (squared for
/// areas, to the fourth power for the in-circle test): far above rounding, far below a real
/// triangle.
pub(super) const PLANAR_EPSILON: f64 = 1e-12;

/// The body of liquid held in a cavity: the part of the solid where up·x <= offset, closed by
/// the free-surface polygon. Container frame.
///
/// Empty volume (offset at or below the lowest point, or NaN) gives an empty mesh; offset above
/// the top gives the whole cavity (its own triangles). At the top exactly, faces lying in the
/// plane (a cup's opening) are replaced by a fine surface. The free surface is triangulated
/// finely: its edges average `surface_spacing`, m, none longer than √2 times it (its boundary
/// is subdivided to at most the spacing). A spacing finer than 1/128 of the solid's
/// bounding-box diagonal is raised to that; one that is not finite and positive gives the
/// coarsest surface, with no interior vertices. Its interior vertices get normal = `up`
/// (normalised); see the module's notes for the vertices it shares with the walls. Colour
/// `color` on every vertex. Closed by index and outward; its enclosed volume is
/// `solid.volume_below(up, offset)` up to the rounding of its vertices to f32. `up` is taken
/// as the half-space `up · x <= offset` as written (unit, for `offset` in m); a zero or
/// non-finite `up` puts every point at height 0.
///
/// ```
/// use pourkit::meshing::liquid_body;
/// use pourkit::glam::{Vec3, Vec4};
/// let cup = pourkit::Cavity::cup(0.04, 0.1, 64)?;
/// let up = Vec3::new(0.5f32.sin(), 0.5f32.cos(), 0.0);
/// let level = cup.solid().level_for_volume(up, 200e-6);
/// let body = liquid_body(cup.solid(), up, level.offset, Vec4::new(0.2, 0.4, 0.9, 0.6), 0.005);
/// assert!(body.is_closed());
/// assert!((body.enclosed_volume() - 200e-6).abs() < 1e-6 * 200e-6);
/// # Ok::<(), pourkit::PourError>(())
/// ```
#[must_use]
pub fn liquid_body(
    solid: &Solid,
    up: Vec3,
    offset: f64,
    color: Vec4,
    surface_spacing: f32,
) -> MeshBuffers {
    body(solid, up, offset, None, color, surface_spacing).mesh
}

/// The body of liquid under a [`Surface`]: as [`liquid_body`] for its plane, the free surface
/// bent by its swirl's paraboloid if it has one, and shifted along the normal so that the mesh
/// still encloses `solid.volume_below(surface.normal, surface.offset)` (to the rounding of its
/// vertices to f32). A spacing that is not finite and positive gives no interior vertices to
/// bend, so the surface is then drawn flat.
///
/// ```
/// use pourkit::container::{Paraboloid, Surface};
/// use pourkit::meshing::liquid_under;
/// use pourkit::glam::{Vec3, Vec4};
/// let cup = pourkit::Cavity::cup(0.04, 0.1, 64)?;
/// let level = cup.solid().level_for_volume(Vec3::Y, 200e-6);
/// let bend = Paraboloid {
///     centre: Vec3::new(0.0, level.offset as f32, 0.0),
///     curvature: 36.0 / 9.81,                       // spinning at 6 rad/s
///     mean_square_radius: level.area / std::f64::consts::TAU,
/// };
/// let surface = Surface { swirl: Some(bend), ..Surface::flat(Vec3::Y, level.offset, level.area) };
/// let body = liquid_under(cup.solid(), &surface, Vec4::ONE, 0.005);
/// assert!(body.is_closed());
/// assert!((body.enclosed_volume() - 200e-6).abs() < 1e-6 * 200e-6);
/// # Ok::<(), pourkit::PourError>(())
/// ```
#[must_use]
pub fn liquid_under(
    solid: &Solid,
    surface: &Surface,
    color: Vec4,
    surface_spacing: f32,
) -> MeshBuffers {
    let (normal, offset) = (surface.normal, surface.offset);
    body(solid, normal, offset, surface.swirl, color, surface_spacing).mesh
}

/// The same for a Container, in world coordinates: [`liquid_under`] its
/// [`surface`](Container::surface) (sloshing and swirling), moved by its pose, in its
/// [body colour](Container::body_color) with the liquid that arrived recently blended in about
/// where it came in (see [`plume`](super::plume)).
///
/// An empty container gives an empty mesh; one filled past its cavity (the heap that a weir
/// is draining) gives the whole cavity.
///
/// ```
/// use std::sync::Arc;
/// use pourkit::meshing::container_liquid;
/// use pourkit::glam::{Quat, Vec3};
/// use pourkit::{Cavity, ContainerParams, Pose, World, WorldParams};
/// let mut world = World::new(WorldParams::default())?;
/// let mut params = ContainerParams::new(Arc::new(Cavity::cup(0.04, 0.1, 64)?));
/// params.pose = Pose::try_new(Vec3::new(0.0, 0.8, 0.0), Quat::from_rotation_z(0.3))?;
/// params.volume = 150e-6;
/// let id = world.add_container(params)?;
/// let cup = world.container(id)?;
/// let body = container_liquid(cup, 0.005);
/// let top = body.positions.iter().map(|p| p.y).fold(f32::MIN, f32::max);
/// assert!((f64::from(top) - cup.level_height()).abs() < 1e-6);
/// # Ok::<(), pourkit::PourError>(())
/// ```
#[must_use]
pub fn container_liquid(container: &Container, surface_spacing: f32) -> MeshBuffers {
    container_liquid_with(container, surface_spacing, None)
}

/// [`container_liquid`] with a [`Meniscus`] drawn at the wall (see
/// [`meniscus`](super::meniscus)): the surface no coarser than [`Meniscus::spacing`], lifted by
/// the meniscus's closed form near the wall and moved along its normal so the mesh still
/// encloses the held volume. `None` draws [`container_liquid`]'s mesh, bit for bit. The
/// meniscus is not checked here ([`Meniscus::validate`]). A copy of [`held_liquid`]'s mesh:
/// made again only when something that shapes it has changed.
///
/// ```
/// use std::sync::Arc;
/// use pourkit::meshing::{Meniscus, container_liquid_with};
/// use pourkit::{Cavity, ContainerParams, World, WorldParams};
/// let mut world = World::new(WorldParams::default())?;
/// let mut params = ContainerParams::new(Arc::new(Cavity::cup(0.0125, 0.2, 64)?));
/// params.volume = 50e-6;
/// let id = world.add_container(params)?;
/// let body = container_liquid_with(world.container(id)?, 0.005, Some(Meniscus::default()));
/// assert!((body.enclosed_volume() - 50e-6).abs() < 1e-6 * 50e-6);
/// # Ok::<(), pourkit::PourError>(())
/// ```
#[must_use]
pub fn container_liquid_with(
    container: &Container,
    surface_spacing: f32,
    meniscus: Option<Meniscus>,
) -> MeshBuffers {
    Arc::unwrap_or_clone(held_liquid(container, surface_spacing, meniscus).mesh)
}

/// [`container_liquid_with`]'s mesh built afresh (what [`held_liquid`] keeps).
pub(super) fn fresh_container_liquid(
    container: &Container,
    surface_spacing: f32,
    meniscus: Option<Meniscus>,
) -> MeshBuffers {
    let body = container.body_color();
    let surface = container.surface();
    let solid = container.cavity().solid();
    let (normal, offset) = (surface.normal, surface.offset);
    let mut mesh = body_with(
        solid,
        normal,
        offset,
        surface.swirl,
        meniscus,
        body,
        surface_spacing,
    )
    .mesh;
    // Colour spread: the fresh liquid shows about where it came in.
    let plane = (surface.normal, surface.offset);
    container
        .plume()
        .paint(&mut mesh, body, container.volume(), plane);
    mesh.transformed(&container.pose())
}

/// A liquid body, and where its free surface lies in the buffers (which the tests read).
#[derive(Debug, Clone, Default)]
#[cfg_attr(not(test), allow(dead_code))]
pub(super) struct Body {
    pub(super) mesh: MeshBuffers,
    /// The surface's triangles are `mesh.indices[surface_triangles..]`.
    pub(super) surface_triangles: usize,
    /// The surface's interior vertices are `mesh.positions[surface_interior..]`.
    pub(super) surface_interior: usize,
}

pub(super) fn body(
    solid: &Solid,
    up: Vec3,
    offset: f64,
    bend: Option<Paraboloid>,
    color: Vec4,
    surface_spacing: f32,
) -> Body {
    body_with(solid, up, offset, bend, None, color, surface_spacing)
}

/// [`body`] with the meniscus drawn at the wall, if any (its surface no coarser than
/// [`Meniscus::spacing`]).
pub(super) fn body_with(
    solid: &Solid,
    up: Vec3,
    offset: f64,
    bend: Option<Paraboloid>,
    meniscus: Option<Meniscus>,
    color: Vec4,
    surface_spacing: f32,
) -> Body {
    let (low, high) = solid.extent(up);
    if offset.is_nan() {
        Body::default()
    } else if offset > high || (low == high && offset >= high) {
        // The same precedence as `Solid::volume_below`: full wins where low == high.
        whole(solid, color)
    } else if offset <= low {
        Body::default()
    } else {
        let mut at = spacing(solid, surface_spacing);
        if let Some(m) = meniscus.filter(|m| m.capillary_length > 0.0) {
            at = at.min(m.spacing());
        }
        let spacing = at;
        let normal = plane_normal(up);
        let bend = bend
            .filter(|_| spacing.is_finite())
            .and_then(|b| Bend::new(&b, normal));
        let clip = |offset: f64| {
            let mut clip = Clip::new(solid, normal, offset, spacing);
            clip.bend = bend;
            clip.meniscus = meniscus;
            clip
        };
        let target = if bend.is_some() || meniscus.is_some() {
            solid.volume_below(up, offset)
        } else {
            f64::NAN
        };
        let flat = |clip: Clip<'_>| clip.build(color, meniscus.map(|_| target)).0;
        let Some(b) = bend else {
            return flat(clip(offset));
        };
        // The bent surface over the plane's volume: raised or lowered until its clipping holds
        // that volume to 1 % of its dip (a secant on the offset, from the section's area), then
        // its vertices moved the last bit. Where no bent surface is left to move (it passes
        // over the solid between its vertices) or it will not settle, it is drawn flat.
        let area = solid.section_area(up, offset);
        let settled = 0.01 * b.half_curvature * b.mean_square_radius * normal.length();
        // A surface dipping to the floor or climbing past the top can need its plane that far
        // outside the solid.
        let (floor, ceiling) = (low - (high - low), high + (high - low));
        let (mut at, mut last) = (offset, None);
        for _ in 0..MAX_BEND_PASSES {
            let (built, volume, shifted) = clip(at).build(color, Some(target));
            let slope = match last {
                Some((a, v)) if (volume - v) / (at - a) > 0.0 => (volume - v) / (at - a),
                _ => area,
            };
            let step = (target - volume) / slope;
            if shifted && step.abs() <= settled {
                return built;
            }
            last = Some((at, volume));
            at += step;
            if !(at > floor && at < ceiling && step.is_finite()) {
                break;
            }
        }
        let mut plane = clip(offset);
        plane.bend = None;
        flat(plane)
    }
}

/// The spacing actually used, m: infinite (no subdivision) for a spacing that is not finite
/// and positive, and never finer than [`FINEST_SPACING`] of the solid's diagonal.
pub(super) fn spacing(solid: &Solid, requested: f32) -> f64 {
    let requested = f64::from(requested);
    if !(requested.is_finite() && requested > 0.0) {
        return f64::INFINITY;
    }
    let (low, high) = solid
        .points
        .iter()
        .fold((Vec64::INFINITY, Vec64::NEG_INFINITY), |(l, h), p| {
            (l.min(*p), h.max(*p))
        });
    requested.max(FINEST_SPACING * (high - low).length())
}

/// The whole solid, with its own triangles.
pub(super) fn whole(solid: &Solid, color: Vec4) -> Body {
    let normals = unit_normals(
        &angle_weighted_normals(&solid.points, &solid.corners),
        Vec64::new(0.0, 1.0, 0.0),
    );
    let count = solid.corners.len();
    Body {
        mesh: buffers(&solid.points, normals, color, solid.corners.clone()),
        surface_triangles: count,
        surface_interior: solid.points.len(),
    }
}

/// Mesh buffers from f64 points, unit normals and triangles.
pub(super) fn buffers(
    points: &[Vec64],
    normals: Vec<Vec3>,
    color: Vec4,
    indices: Vec<[u32; 3]>,
) -> MeshBuffers {
    MeshBuffers {
        positions: points.iter().map(|p| narrow(*p)).collect(),
        normals,
        colors: vec![color; points.len()],
        indices,
    }
}

/// f32 positions for the f64 points of a closed mesh, rounded so that the mesh keeps its f64
/// volume. Nearest rounding moves a flat surface by up to half a unit in the last place, all
/// its vertices the same way (they share a height): a layer 0.3 mm thick under a 6 cm disc
/// would then be off by 1e-5 of its volume. Instead, each point that is not already exact in
/// f32 takes whichever of its eight neighbouring f32 points (rounding each coordinate down or
/// up) brings the running volume error, to first order `Σ ∂V/∂p · (q − p)`, closest to zero:
/// error diffusion (R. W. Floyd & L. Steinberg, "An adaptive algorithm for spatial greyscale",
/// Proc. SID 17(2), 1976) on the volume. No point moves more than one unit in the last place;
/// the volume error left is about one vertex's share of the surface times that unit.
pub(super) fn round_keeping_volume(
    points: &[Vec64],
    exact: &[bool],
    triangles: &[[u32; 3]],
) -> Vec<Vec3> {
    let centre = points.iter().copied().sum::<Vec64>() / points.len().max(1) as f64;
    // ∂V/∂p for V = Σ (a − c)·((b − c) × (d − c)) / 6.
    let mut gradient = vec![Vec64::ZERO; points.len()];
    for tri in triangles {
        let p = tri.map(|i| points[i as usize] - centre);
        for k in 0..3 {
            let i = tri[k] as usize;
            if !exact[i] {
                gradient[i] = gradient[i] + p[(k + 1) % 3].cross(p[(k + 2) % 3]) / 6.0;
            }
        }
    }
    let mut error = 0.0f64;
    points
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let nearest = narrow(*p);
            if exact[i] {
                return nearest;
            }
            let options = [(nearest.x, p.x), (nearest.y, p.y), (nearest.z, p.z)]
                .map(|(r, x)| [r, toward(r, x)]);
            let mut best = (f64::INFINITY, f64::INFINITY, nearest);
            for x in options[0] {
                for y in options[1] {
                    for z in options[2] {
                        let q = Vec3::new(x, y, z);
                        let moved = q.widen() - *p;
                        let key = (
                            (error + gradient[i].dot(moved)).abs(),
                            moved.length_squared(),
                        );
                        if key < (best.0, best.1) {
                            best = (key.0, key.1, q);
                        }
                    }
                }
            }
            error += gradient[i].dot(best.2.widen() - *p);
            best.2
        })
        .collect()
}

/// The f32 next to `r` on the side of `x` (`r` itself when it equals `x`).
pub(super) fn toward(r: f32, x: f64) -> f32 {
    let value = f64::from(r);
    if value == x || !r.is_finite() || x.is_nan() {
        return r;
    }
    let up = x > value;
    if r == 0.0 {
        let tiny = f32::from_bits(1);
        return if up { tiny } else { -tiny };
    }
    let bits = r.to_bits();
    f32::from_bits(if (r > 0.0) == up { bits + 1 } else { bits - 1 })
}

#[cfg(test)]
pub(super) mod tests {
    use super::*;
    use crate::Pose;
    use crate::container::cavity::Widen;
    use crate::container::{Cavity, ContainerParams, Opening};
    use crate::meshing::loops::*;
    use glam::Quat;
    use rand::{Rng, SeedableRng};
    use std::sync::Arc;

    const COLOR: Vec4 = Vec4::new(0.2, 0.5, 0.9, 0.6);

    fn tilted(axis: Vec3, degrees: f32) -> Vec3 {
        Quat::from_axis_angle(axis.normalize(), degrees.to_radians()) * Vec3::Y
    }

    /// A prism: `polygon` (counter-clockwise in x–y) extruded over z in `[-depth/2, depth/2]`,
    /// its two caps triangulated by `caps` (counter-clockwise, indexing `polygon`).
    fn prism(polygon: &[[f32; 2]], caps: &[[u32; 3]], depth: f32) -> (Vec<Vec3>, Vec<[u32; 3]>) {
        let n = polygon.len() as u32;
        let mut v: Vec<Vec3> = polygon
            .iter()
            .map(|p| Vec3::new(p[0], p[1], 0.5 * depth))
            .collect();
        v.extend(polygon.iter().map(|p| Vec3::new(p[0], p[1], -0.5 * depth)));
        let mut t = Vec::new();
        for c in caps {
            t.push(*c);
            t.push([c[0] + n, c[2] + n, c[1] + n]);
        }
        for i in 0..n {
            let j = (i + 1) % n;
            t.push([j, i, i + n]);
            t.push([j, i + n, j + n]);
        }
        (v, t)
    }

    /// A solid of revolution about Y: `profile` is `[r, y]` from a pole on the axis to a pole
    /// on the axis.
    fn lathe(profile: &[[f32; 2]], segments: u32) -> (Vec<Vec3>, Vec<[u32; 3]>) {
        let n = segments;
        let rings = profile.len() as u32 - 2;
        let mut v = vec![Vec3::new(0.0, profile[0][1], 0.0)];
        for p in &profile[1..profile.len() - 1] {
            for k in 0..n {
                let phi = std::f32::consts::TAU * k as f32 / n as f32;
                v.push(Vec3::new(p[0] * phi.cos(), p[1], -p[0] * phi.sin()));
            }
        }
        let top = v.len() as u32;
        v.push(Vec3::new(0.0, profile[profile.len() - 1][1], 0.0));
        let at = |i: u32, k: u32| 1 + i * n + k % n;
        let mut t = Vec::new();
        for k in 0..n {
            t.push([0, at(0, k + 1), at(0, k)]);
        }
        for i in 0..rings - 1 {
            for k in 0..n {
                t.push([at(i, k), at(i, k + 1), at(i + 1, k + 1)]);
                t.push([at(i, k), at(i + 1, k + 1), at(i + 1, k)]);
            }
        }
        for k in 0..n {
            t.push([top, at(rings - 1, k), at(rings - 1, k + 1)]);
        }
        (v, t)
    }

    /// A torus about Y: the cross-section through its middle is an annulus (a hole).
    fn torus(major: f32, minor: f32, around: u32, tube: u32) -> Solid {
        let mut v = Vec::new();
        for i in 0..tube {
            let theta = std::f32::consts::TAU * i as f32 / tube as f32;
            for k in 0..around {
                let phi = std::f32::consts::TAU * k as f32 / around as f32;
                let r = major + minor * theta.cos();
                v.push(Vec3::new(
                    r * phi.cos(),
                    minor * theta.sin(),
                    -r * phi.sin(),
                ));
            }
        }
        let at = |i: u32, k: u32| (i % tube) * around + k % around;
        let mut t = Vec::new();
        for i in 0..tube {
            for k in 0..around {
                t.push([at(i, k), at(i + 1, k), at(i + 1, k + 1)]);
                t.push([at(i, k), at(i + 1, k + 1), at(i, k + 1)]);
            }
        }
        Solid::from_mesh(v, t).expect("valid torus")
    }

    /// A boot: an L-shaped prism, open at the top of its leg (not convex, so tilted sections
    /// are L-shaped polygons).
    pub(crate) fn boot() -> Cavity {
        let l = [
            [0.0, 0.0],
            [0.1, 0.0],
            [0.1, 0.04],
            [0.04, 0.04],
            [0.04, 0.12],
            [0.0, 0.12],
        ];
        let (v, t) = prism(&l, &[[0, 1, 2], [0, 2, 3], [0, 3, 4], [0, 4, 5]], 0.06);
        Cavity::from_mesh(v, t, Opening::Top).expect("valid boot")
    }

    /// A U-tube (two legs on a bar): half full upright, its surface is two loops.
    fn u_tube() -> Solid {
        let u = [
            [0.0, 0.0],
            [0.1, 0.0],
            [0.1, 0.03],
            [0.1, 0.1],
            [0.07, 0.1],
            [0.07, 0.03],
            [0.03, 0.03],
            [0.03, 0.1],
            [0.0, 0.1],
            [0.0, 0.03],
        ];
        let caps = [
            [0, 1, 2],
            [0, 2, 5],
            [0, 5, 6],
            [0, 6, 9],
            [9, 6, 7],
            [9, 7, 8],
            [5, 2, 3],
            [5, 3, 4],
        ];
        let (v, t) = prism(&u, &caps, 0.04);
        Solid::from_mesh(v, t).expect("valid U-tube")
    }

    /// A bottle: wide body, shoulder, narrow neck, open at the neck.
    pub(crate) fn bottle() -> Cavity {
        let profile = [
            [0.0, 0.0],
            [0.04, 0.0],
            [0.04, 0.1],
            [0.015, 0.13],
            [0.015, 0.18],
            [0.0, 0.18],
        ];
        let (v, t) = lathe(&profile, 32);
        Cavity::from_mesh(v, t, Opening::Top).expect("valid bottle")
    }

    pub(crate) fn shapes() -> Vec<(&'static str, Solid)> {
        let cavity = |c: Result<Cavity, crate::PourError>| c.expect("valid cavity").solid().clone();
        vec![
            ("cup", cavity(Cavity::cup(0.04, 0.1, 64))),
            ("flask", cavity(Cavity::cone(0.05, 0.02, 0.12, 48))),
            ("cone", cavity(Cavity::cone(0.0, 0.03, 0.08, 32))),
            ("box", cavity(Cavity::cuboid(Vec3::new(0.1, 0.05, 0.2)))),
            ("beaker", cavity(Cavity::beaker(0.04, 0.1, 0.015, 64))),
            ("boot", boot().solid().clone()),
            ("bottle", bottle().solid().clone()),
            ("U-tube", u_tube()),
            ("torus", torus(0.05, 0.02, 32, 16)),
        ]
    }

    /// What one body measures, for the checks and the report.
    struct Measured {
        volume: f64,
        area: f64,
        longest_surface_edge: f64,
    }

    /// The checks every body passes: closed, finite, unit normals, one colour, surface facing
    /// up and lying in the plane. Returns its volume and surface area.
    fn check(name: &str, solid: &Solid, up: Vec3, offset: f64, spacing: f32) -> Measured {
        let b = body(solid, up, offset, None, COLOR, spacing);
        let m = &b.mesh;
        let what = format!("{name} up {up} offset {offset}");
        assert!(!m.is_empty(), "{what}: empty");
        assert!(m.is_closed(), "{what}: not closed");
        assert_eq!(m.normals.len(), m.positions.len());
        assert_eq!(m.colors.len(), m.positions.len());
        assert!(m.colors.iter().all(|c| *c == COLOR));
        assert!(m.positions.iter().all(|p| p.is_finite()), "{what}");
        for n in &m.normals {
            assert!((n.length() - 1.0).abs() < 1e-5, "{what}: normal {n}");
        }
        let unit = up.widen() / up.widen().length();
        let size = {
            let (l, h) = solid.extent(up);
            h - l
        };
        for p in &m.positions[b.surface_interior..] {
            let h = unit.dot(p.widen()) - offset / up.widen().length();
            assert!(
                h.abs() < 1e-6 * size,
                "{what}: interior point off the plane by {h}"
            );
        }
        for n in &m.normals[b.surface_interior..] {
            assert!(
                (*n - up.normalize()).length() < 1e-6,
                "{what}: surface normal {n}"
            );
        }
        let (mut area, mut longest) = (0.0, 0.0f64);
        for tri in &m.indices[b.surface_triangles..] {
            let p = tri.map(|i| m.positions[i as usize].widen());
            for k in 0..3 {
                let h = unit.dot(p[k]) - offset / up.widen().length();
                assert!(
                    h.abs() < 1e-6 * size,
                    "{what}: surface vertex off the plane by {h}"
                );
                longest = longest.max((p[(k + 1) % 3] - p[k]).length());
            }
            let a = 0.5 * (p[1] - p[0]).cross(p[2] - p[0]).dot(unit);
            // Zero-area slivers (a plane within rounding of a vertex) may tip either way, by
            // their length times the f32 rounding of their vertices.
            let edge = (0..3)
                .map(|k| (p[(k + 1) % 3] - p[k]).length())
                .fold(0.0, f64::max);
            assert!(
                a > -1e-7 * size * edge,
                "{what}: a surface triangle faces down ({a})"
            );
            area += a;
        }
        Measured {
            volume: m.enclosed_volume(),
            area,
            longest_surface_edge: longest,
        }
    }

    #[test]
    fn held_volume_and_surface_at_every_tilt_and_fill() {
        let mut rng = rand_pcg::Pcg64Mcg::seed_from_u64(11);
        let tilts = [
            0.0, 1.0, 10.0, 30.0, 45.0, 60.0, 89.0, 90.0, 91.0, 120.0, 150.0, 179.0, 180.0,
        ];
        let fills = [0.01, 0.05, 0.2, 0.5, 0.8, 0.95, 0.99];
        let spacing = 0.01f32;
        let (mut worst_volume, mut worst_area, mut cases) = (0.0f64, 0.0f64, 0);
        for (name, solid) in shapes() {
            let mut ups: Vec<Vec3> = Vec::new();
            for axis in [Vec3::X, Vec3::Z, Vec3::new(1.0, 0.0, 0.7)] {
                ups.extend(tilts.iter().map(|&d| tilted(axis, d)));
            }
            for _ in 0..4 {
                let azimuth: f32 = rng.random_range(0.0..std::f32::consts::TAU);
                let axis = Vec3::new(azimuth.cos(), 0.0, azimuth.sin());
                ups.push(tilted(axis, rng.random_range(0.0..180.0)));
            }
            for &up in &ups {
                for &fill in &fills {
                    let want = fill * solid.volume();
                    let level = solid.level_for_volume(up, want);
                    let got = check(name, &solid, up, level.offset, spacing);
                    let volume_error = (got.volume - want).abs() / want;
                    let area_error = (got.area - level.area).abs() / level.area;
                    assert!(
                        volume_error < 1e-6,
                        "{name} {up} {fill}: volume {} vs {want}",
                        got.volume
                    );
                    assert!(
                        area_error < 1e-6,
                        "{name} {up} {fill}: area {} vs {}",
                        got.area,
                        level.area
                    );
                    let longest = LONGEST_EDGE * f64::from(spacing) * (1.0 + 1e-6);
                    assert!(got.longest_surface_edge <= longest, "{name} {up} {fill}");
                    worst_volume = worst_volume.max(volume_error);
                    worst_area = worst_area.max(area_error);
                    cases += 1;
                }
            }
        }
        eprintln!(
            "{cases} bodies: worst volume error {worst_volume:.2e}, worst area error {worst_area:.2e}"
        );
    }

    #[test]
    fn swirled_surfaces_stay_closed_and_keep_their_volume() {
        // A gentle swirl and a violent one (the axis runs dry in shallow liquid), at tilts
        // from upright to past where the bend fades out.
        let (mut worst, mut cases, mut drawn_flat) = (0.0f64, 0, 0);
        for (name, solid) in shapes() {
            for degrees in [0.0, 20.0, 50.0, 70.0] {
                let up = tilted(Vec3::new(1.0, 0.0, 0.4), degrees);
                for fill in [0.05, 0.3, 0.7, 0.95] {
                    for spin in [4.0, 25.0] {
                        let want = fill * solid.volume();
                        let level = solid.level_for_volume(up, want);
                        let flat = Surface::flat(up, level.offset, level.area);
                        let Some(section) = solid.section(up, level.offset) else {
                            continue;
                        };
                        let Some(bend) = flat.bend(spin, 9.81, Vec3::Y, &section) else {
                            continue;
                        };
                        let surface = Surface {
                            swirl: Some(bend),
                            ..flat
                        };
                        let what = format!("{name} {degrees}° {fill} {spin} rad/s");
                        let b = body(&solid, up, level.offset, surface.swirl, COLOR, 0.008);
                        let m = &b.mesh;
                        assert!(m.is_closed(), "{what}: not closed");
                        assert!(m.positions.iter().all(|p| p.is_finite()), "{what}");
                        assert!(m.normals.iter().all(|n| (n.length() - 1.0).abs() < 1e-5));
                        let error = (m.enclosed_volume() - want).abs() / want;
                        assert!(error < 1e-6, "{what}: volume {}", m.enclosed_volume());
                        // The interior lies on the paraboloid, all moved by one distance (or,
                        // where the bent surface passed between the solid's vertices, on the
                        // plane).
                        let spread = |rise: &dyn Fn(Vec3) -> f64| {
                            let (low, high) = m.positions[b.surface_interior..].iter().fold(
                                (f64::MAX, f64::MIN),
                                |(l, h), p| {
                                    let x = f64::from(up.dot(*p)) - level.offset - rise(*p);
                                    (l.min(x), h.max(x))
                                },
                            );
                            high - low
                        };
                        let bent = spread(&|p| bend.rise(up, p)) < 1e-6;
                        assert!(bent || spread(&|_| 0.0) < 1e-6, "{what}: neither");
                        drawn_flat += usize::from(!bent);
                        worst = worst.max(error);
                        cases += 1;
                    }
                }
            }
        }
        eprintln!(
            "{cases} swirled bodies ({drawn_flat} drawn flat): worst volume error {worst:.2e}"
        );
        assert!(cases > 100 && drawn_flat < cases / 10);
    }

    #[test]
    fn vertices_and_faces_lying_in_the_plane() {
        // Offsets exactly at vertex heights: vertices on the plane, faces in it (the floor of
        // an upside-down cup or box at the top of its liquid, a box on its side).
        let mut cases = 0;
        for (name, solid) in shapes() {
            let total = solid.volume();
            for up in [
                Vec3::Y,
                -Vec3::Y,
                Vec3::X,
                Vec3::Z,
                tilted(Vec3::Z, 45.0),
                tilted(Vec3::X, 90.0),
            ] {
                let n = plane_normal(up);
                let mut heights: Vec<f64> = solid.points.iter().map(|p| n.dot(*p)).collect();
                heights.sort_by(f64::total_cmp);
                heights.dedup();
                let (low, high) = (heights[0], heights[heights.len() - 1]);
                assert!(
                    body(&solid, up, low, None, COLOR, 0.02).mesh.is_empty(),
                    "{name} {up}"
                );
                let step = heights.len().div_ceil(10);
                let picks = heights[1..]
                    .iter()
                    .step_by(step)
                    .chain(std::iter::once(&high));
                for &offset in picks {
                    let want = solid.volume_below(up, offset);
                    let got = check(name, &solid, up, offset, 0.02);
                    assert!(
                        (got.volume - want).abs() < 1e-6 * total,
                        "{name} {up} at {offset}: {} vs {want}",
                        got.volume
                    );
                    let area = solid.section_area(up, offset);
                    if offset < high {
                        // Where a face lies in the plane the surface also covers it (a step's
                        // top), and section_area gives the area just above: the two agree
                        // only where no face lies there.
                        let flat = solid
                            .corners
                            .iter()
                            .any(|c| c.iter().all(|&i| n.dot(solid.points[i as usize]) == offset));
                        if !flat {
                            // Relative to the solid's mean section: tiny sections at a corner
                            // are as precise as f32 places their vertices, no more.
                            let tolerance = 1e-6 * (area + total / (high - low));
                            assert!(
                                (got.area - area).abs() < tolerance,
                                "{name} {up} at {offset}: area {} vs {area}",
                                got.area
                            );
                        }
                    }
                    cases += 1;
                }
            }
        }
        eprintln!("{cases} bodies with vertices on the plane");
    }

    #[test]
    fn empty_and_full() {
        let cup = Cavity::cup(0.04, 0.1, 64).expect("valid cup");
        let solid = cup.solid();
        let (low, high) = solid.extent(Vec3::Y);
        for offset in [low, low - 0.01, f64::NAN, f64::NEG_INFINITY] {
            let mesh = liquid_body(solid, Vec3::Y, offset, COLOR, 0.005);
            assert!(mesh.is_empty() && mesh.positions.is_empty(), "{offset}");
        }
        // Above the top: the whole cavity, as it is.
        for offset in [high + 0.01, f64::INFINITY] {
            let mesh = liquid_body(solid, tilted(Vec3::X, 40.0), offset, COLOR, 0.005);
            assert!(mesh.is_closed());
            assert_eq!(mesh.indices.len(), solid.triangles().len());
            assert!((mesh.enclosed_volume() - solid.volume()).abs() < 1e-6 * solid.volume());
        }
        // At the top exactly, upright: the opening is replaced by a fine surface.
        let full = check("cup", solid, Vec3::Y, high, 0.005);
        assert!((full.volume - solid.volume()).abs() < 1e-6 * solid.volume());
        let disk = solid.section_area(Vec3::Y, high);
        assert!((full.area - disk).abs() < 1e-6 * disk);
        let b = body(solid, Vec3::Y, high, None, COLOR, 0.005);
        assert!(b.mesh.positions.len() - b.surface_interior > 100);
        // A degenerate `up` puts everything at 0: full above, empty below.
        assert!(liquid_body(solid, Vec3::NAN, -1.0, COLOR, 0.005).is_empty());
        let all = liquid_body(solid, Vec3::ZERO, 0.0, COLOR, 0.005);
        assert!((all.enclosed_volume() - solid.volume()).abs() < 1e-6 * solid.volume());
        // An upright box with its floor at the plane holds nothing; upside down and full, its
        // floor is the surface.
        let boxy = Cavity::cuboid(Vec3::new(0.1, 0.05, 0.2)).expect("valid box");
        assert!(liquid_body(boxy.solid(), Vec3::Y, 0.0, COLOR, 0.01).is_empty());
        let down = check("box", boxy.solid(), -Vec3::Y, 0.0, 0.01);
        assert!((down.volume - boxy.volume()).abs() < 1e-6 * boxy.volume());
        assert!((down.area - 0.02).abs() < 1e-6 * 0.02);
    }

    /// Interior vertices, mean interior edge and the hexagonal-lattice estimate of a surface.
    fn spacing_figures(solid: &Solid, up: Vec3, fill: f64, spacing: f32) -> (usize, f64, f64) {
        let level = solid.level_for_volume(up, fill * solid.volume());
        let b = body(solid, up, level.offset, None, COLOR, spacing);
        let m = &b.mesh;
        let interior = m.positions.len() - b.surface_interior;
        let mut edges: Vec<(u32, u32)> = m.indices[b.surface_triangles..]
            .iter()
            .flat_map(|t| (0..3).map(move |k| (t[k].min(t[(k + 1) % 3]), t[k].max(t[(k + 1) % 3]))))
            .filter(|&(x, y)| x as usize >= b.surface_interior || y as usize >= b.surface_interior)
            .collect();
        edges.sort_unstable();
        edges.dedup();
        let mean = edges
            .iter()
            .map(|&(a, b)| f64::from((m.positions[a as usize] - m.positions[b as usize]).length()))
            .sum::<f64>()
            / edges.len() as f64;
        // A hexagonal lattice of spacing h has one vertex per (√3/2) h².
        let h = f64::from(spacing);
        let lattice = level.area / (3f64.sqrt() / 2.0 * h * h);
        (interior, mean, lattice)
    }

    #[test]
    fn surface_has_interior_vertices_at_the_spacing() {
        let cup = Cavity::cup(0.04, 0.1, 64).expect("valid cup");
        let h = 0.005;
        for (what, up) in [("upright", Vec3::Y), ("tilted 30°", tilted(Vec3::Z, 30.0))] {
            let (interior, mean, lattice) = spacing_figures(cup.solid(), up, 0.5, h);
            eprintln!(
                "cup {what}, half full, spacing 5 mm: {interior} interior vertices \
                 (hexagonal lattice at 5 mm: {lattice:.0}), mean interior edge {:.2} mm",
                mean * 1e3
            );
            let h = f64::from(h);
            assert!(
                mean > 0.85 * h && mean < 1.1 * h,
                "{what}: mean edge {mean}"
            );
            assert!(
                (interior as f64) > 0.9 * lattice && (interior as f64) < 1.15 * lattice,
                "{what}: {interior} vs {lattice}"
            );
        }
        // Coarsest: no interior vertices at all.
        let level = cup.solid().level_for_volume(Vec3::Y, 0.5 * cup.volume());
        let coarse = body(cup.solid(), Vec3::Y, level.offset, None, COLOR, 0.0);
        assert_eq!(coarse.mesh.positions.len(), coarse.surface_interior);
        assert!(coarse.mesh.is_closed());
        // A very fine request is raised to 1/128 of the diagonal, not obeyed to exhaustion.
        let fine = body(cup.solid(), Vec3::Y, level.offset, None, COLOR, 1e-9);
        assert!(fine.mesh.positions.len() < 200_000);
    }

    #[test]
    fn several_loops_and_holes() {
        // The U-tube half full: two surfaces, one per leg.
        let u = u_tube();
        let level = u.level_for_volume(Vec3::Y, 0.6 * u.volume());
        let got = check("U-tube", &u, Vec3::Y, level.offset, 0.005);
        assert!((got.area - 2.0 * 0.03 * 0.04).abs() < 1e-6 * got.area);
        let edges: Vec<(u32, u32)> = Vec::new();
        assert!(chain_loops(&edges, &[]).is_empty());
        // The torus through its middle: an annulus, every triangle facing up (no hole laid
        // over its outer disc upside down).
        let ring = torus(0.05, 0.02, 32, 16);
        for up in [Vec3::Y, tilted(Vec3::X, 20.0)] {
            let level = ring.level_for_volume(up, 0.5 * ring.volume());
            let got = check("torus", &ring, up, level.offset, 0.005);
            assert!((got.area - level.area).abs() < 1e-6 * level.area);
            assert!((got.volume - 0.5 * ring.volume()).abs() < 1e-6 * ring.volume());
        }
    }

    /// Two octahedra of radius `r` whose equators touch at the origin.
    fn touching_diamonds(r: f32) -> Solid {
        let mut v = Vec::new();
        let mut t = Vec::new();
        for centre in [Vec3::new(-r, 0.0, 0.0), Vec3::new(r, 0.0, 0.0)] {
            let base = v.len() as u32;
            for axis in [Vec3::X, Vec3::Y, Vec3::Z] {
                v.push(centre + axis * r);
                v.push(centre - axis * r);
            }
            // Vertex 2·axis + (0 for +, 1 for −); faces outward (counter-clockwise from out).
            for signs in 0..8u32 {
                let [sx, sy, sz] = [signs & 1, (signs >> 1) & 1, (signs >> 2) & 1];
                let face = [base + sx, base + 2 + sy, base + 4 + sz];
                t.push(if (sx + sy + sz) % 2 == 0 {
                    face
                } else {
                    [face[0], face[2], face[1]]
                });
            }
        }
        // The two share the origin: one vertex, so drop the second copy.
        let shared = v
            .iter()
            .position(|p| p.length() < 1e-9)
            .expect("a vertex at the origin") as u32;
        let duplicate = v.iter().rposition(|p| p.length() < 1e-9).expect("two") as u32;
        let t = t
            .iter()
            .map(|f| f.map(|i| if i == duplicate { shared } else { i }))
            .collect();
        Solid::from_mesh(v, t).expect("valid diamonds")
    }

    #[test]
    fn loops_touching_at_a_vertex() {
        // Through the equators: two squares meeting at a corner, each its own loop.
        let r = 0.05f32;
        let diamonds = touching_diamonds(r);
        let got = check("diamonds", &diamonds, Vec3::Y, 0.0, 0.01);
        let half = 0.5 * diamonds.volume();
        assert!((got.volume - half).abs() < 1e-6 * half);
        let squares = 2.0 * 2.0 * f64::from(r).powi(2);
        assert!((got.area - squares).abs() < 1e-6 * squares, "{}", got.area);
        let tilted_up = tilted(Vec3::Z, 10.0);
        let level = diamonds.level_for_volume(tilted_up, 0.3 * diamonds.volume());
        let got = check("diamonds", &diamonds, tilted_up, level.offset, 0.01);
        assert!((got.volume - 0.3 * diamonds.volume()).abs() < 1e-6 * diamonds.volume());
    }

    #[test]
    fn same_inputs_same_mesh() {
        let bottle = bottle();
        let up = tilted(Vec3::new(1.0, 0.0, 0.3), 100.0);
        let level = bottle.solid().level_for_volume(up, 0.4 * bottle.volume());
        let a = liquid_body(bottle.solid(), up, level.offset, COLOR, 0.004);
        let b = liquid_body(bottle.solid(), up, level.offset, COLOR, 0.004);
        assert_eq!(a, b);
    }

    #[test]
    fn container_liquid_is_in_the_world() {
        let cavity = Arc::new(Cavity::cup(0.04, 0.1, 64).expect("valid cup"));
        let mut params = ContainerParams::new(cavity.clone());
        params.pose = Pose::try_new(
            Vec3::new(0.3, 0.9, -0.2),
            Quat::from_axis_angle(Vec3::new(1.0, 0.0, 0.5).normalize(), 0.6),
        )
        .expect("valid pose");
        params.volume = 0.4 * cavity.volume();
        let container = Container::new(params).expect("valid container");
        let mesh = container_liquid(&container, 0.005);
        assert!(mesh.is_closed());
        let height = container.level_height();
        let top = mesh
            .positions
            .iter()
            .map(|p| f64::from(p.y))
            .fold(f64::MIN, f64::max);
        assert!((top - height).abs() < 2e-6, "top {top} vs level {height}");
        // The surface: every vertex within a few µm of the level, and its area the level's.
        let at_level: Vec<usize> = (0..mesh.positions.len())
            .filter(|&i| (f64::from(mesh.positions[i].y) - height).abs() < 5e-6)
            .collect();
        assert!(at_level.len() > 64);
        let mut area = 0.0;
        for t in &mesh.indices {
            if t.iter()
                .all(|i| at_level.binary_search(&(*i as usize)).is_ok())
            {
                let p = t.map(|i| mesh.positions[i as usize].widen());
                area += 0.5 * (p[1] - p[0]).cross(p[2] - p[0]).y;
            }
        }
        let want = container.level().area;
        assert!((area - want).abs() < 1e-4 * want, "area {area} vs {want}");
        assert!((mesh.enclosed_volume() - container.volume()).abs() < 1e-5 * container.volume());
        // Normals are world vectors: the surface's face world up.
        let ups = mesh
            .normals
            .iter()
            .filter(|n| (**n - Vec3::Y).length() < 1e-5)
            .count();
        assert!(ups > 100);
        let empty = Container::new(ContainerParams::new(cavity)).expect("valid container");
        assert!(container_liquid(&empty, 0.005).is_empty());
    }
}
