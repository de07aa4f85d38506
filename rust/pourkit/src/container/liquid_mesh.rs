//! The body of liquid held in a cavity, as a closed mesh: the cavity's walls below the free
//! surface, and the free surface itself, finely triangulated so that it can carry waves.
//!
//! **Walls.** Each triangle of the solid is clipped to the half-space `up · x <= offset` in f64
//! (Sutherland & Hodgman, "Reentrant polygon clipping", CACM 17(1), 1974). A cut point is
//! made once per mesh edge and shared by the two triangles on that edge, so the clipped walls
//! are watertight by index. A vertex exactly on the plane is kept as it is (no cut point next
//! to it), and triangles lying in the plane are dropped: the surface replaces them (a full cup
//! whose surface is its opening), or they bound nothing below the plane (a floor at the plane).
//!
//! **Loops.** The edges of the clipped walls that lie in the plane and have no partner wall
//! are the boundary of the walls: reversed, they chain into closed loops, counter-clockwise
//! seen from above around the liquid and clockwise around holes in it (a cavity around a
//! pillar). A cavity that is not convex (a flask, a boot, a U-tube) can give several loops;
//! where two loops touch at a vertex, each keeps to its own side. Cut edges longer than the
//! spacing are subdivided, and the wall triangle they belong to is fanned to the new points,
//! so the surface's boundary is as fine as its interior.
//!
//! **Surface.** Each region (an outer loop and the holes inside it, bridged to it) is
//! triangulated by ear clipping (D. Eberly, "Triangulation by Ear Clipping", Geometric Tools,
//! 2008), made Delaunay by Lawson's edge flips (C. L. Lawson, "Software for C¹ surface
//! interpolation", Mathematical Software III, 1977), then refined by longest-edge bisection
//! (M.-C. Rivara, "Algorithms for refining triangular grids suitable for adaptive and
//! multigrid techniques", IJNME 20, 1984): the longest interior edge above √2 × the spacing
//! is split at its midpoint and the flips restore the Delaunay property around the new point,
//! until none is left. This works for any loop, star shaped or not, with or without holes.
//! The result is an unstructured, nearly equilateral mesh whose edges average the spacing, with
//! as many vertices as a hexagonal lattice of that spacing would have.
//!
//! **Swirl.** A surface bent by a swirl's [`Paraboloid`] is clipped the same way, with the
//! paraboloid for the plane: each cut point solves the quadratic that the bent surface makes
//! along its edge, the surface is triangulated in the plane's projection, and each interior
//! vertex is lifted onto the paraboloid. Then the whole free surface (its boundary on the
//! walls too) is moved by one distance along the normal so that the mesh encloses exactly the
//! volume under the plane (the held volume): the volume of a closed mesh is linear in a common
//! shift of any of its vertices (a triple product with the shift in two places vanishes), so
//! one division finds it. Where that shift is more than 1 % of the dip (the liquid runs dry on
//! the axis, or climbs over the top), the bent surface is clipped again that much higher or
//! lower first, so the contact line follows it.
//!
//! **Normals.** A closed mesh by index has one normal per vertex. The surface's interior
//! vertices get `up`. The walls' vertices, including the cut points that the surface shares,
//! get the angle-weighted mean of their wall triangles' normals (G. Thürmer & C. A. Wüthrich,
//! "Computing vertex normals from polygonal meshes", JGT 3(1), 1998), which clipping and
//! fanning leave unchanged at the cavity's own vertices. Giving the cut points `up` instead
//! would bend the shading of every wall triangle that reaches the surface (a cup's side
//! triangles run from the bottom to the cut); as it is, only the outermost ring of surface
//! triangles blends into the wall, like a meniscus.

use std::collections::{BinaryHeap, HashMap};
use std::hash::{BuildHasherDefault, Hasher};

use glam::{Vec3, Vec4};

use super::body::Container;
use super::cavity::{Solid, Vec64, Widen, plane_normal};
use super::surface::{Paraboloid, Surface};
use crate::mesh::MeshBuffers;

/// A hash map keyed by vertex indices. Its maps are only looked into, never iterated, so the
/// hasher does not touch the output; a multiply-rotate hash (as in rustc's FxHash) is several
/// times faster than the default SipHash, which guards against keys chosen by an attacker.
type IndexMap<K, V> = HashMap<K, V, BuildHasherDefault<IndexHasher>>;

/// The hasher of [`IndexMap`].
#[derive(Debug, Clone, Copy, Default)]
struct IndexHasher(u64);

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
const NONE: u32 = u32::MAX;
/// The finest surface spacing, as a fraction of the solid's bounding-box diagonal: a finer
/// request is raised to it, so a surface has at most about 2·10⁴ vertices.
const FINEST_SPACING: f64 = 1.0 / 128.0;
/// The longest interior edge of the free surface, in spacings. Bisection leaves edges between
/// half this and this, so √2 puts their mean at the spacing and the vertex count at that of a
/// hexagonal lattice of that spacing (one vertex per (√3/2)·spacing²), within 10 % in the tests.
const LONGEST_EDGE: f64 = std::f64::consts::SQRT_2;
/// Most clippings of a swirl's bent surface while its offset is settled (once in a cylinder,
/// a few where the walls slope or the liquid runs dry on the axis).
const MAX_BEND_PASSES: usize = 8;
/// Tolerance of the plane's 2-D predicates, as a fraction of the surface's size (squared for
/// areas, to the fourth power for the in-circle test): far above rounding, far below a real
/// triangle.
const PLANAR_EPSILON: f64 = 1e-12;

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
/// use pourkit::container::liquid_body;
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
/// use pourkit::container::{Paraboloid, Surface, liquid_under};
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
/// use pourkit::container::container_liquid;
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
    let body = container.body_color();
    let surface = container.surface();
    let mut mesh = liquid_under(container.cavity().solid(), &surface, body, surface_spacing);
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
    let (low, high) = solid.extent(up);
    if offset.is_nan() {
        Body::default()
    } else if offset > high || (low == high && offset >= high) {
        // The same precedence as `Solid::volume_below`: full wins where low == high.
        whole(solid, color)
    } else if offset <= low {
        Body::default()
    } else {
        let spacing = spacing(solid, surface_spacing);
        let normal = plane_normal(up);
        let bend = bend
            .filter(|_| spacing.is_finite())
            .and_then(|b| Bend::new(&b, normal));
        let clip = |offset: f64| {
            let mut clip = Clip::new(solid, normal, offset, spacing);
            clip.bend = bend;
            clip
        };
        let flat = |clip: Clip<'_>| clip.build(color, None).0;
        let Some(b) = bend else {
            return flat(clip(offset));
        };
        // The bent surface over the plane's volume: raised or lowered until its clipping holds
        // that volume to 1 % of its dip (a secant on the offset, from the section's area), then
        // its vertices moved the last bit. Where no bent surface is left to move (it passes
        // over the solid between its vertices) or it will not settle, it is drawn flat.
        let target = solid.volume_below(up, offset);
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
fn spacing(solid: &Solid, requested: f32) -> f64 {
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
fn whole(solid: &Solid, color: Vec4) -> Body {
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
fn buffers(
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
fn round_keeping_volume(points: &[Vec64], exact: &[bool], triangles: &[[u32; 3]]) -> Vec<Vec3> {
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
fn toward(r: f32, x: f64) -> f32 {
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

pub(super) fn narrow(p: Vec64) -> Vec3 {
    Vec3::new(p.x as f32, p.y as f32, p.z as f32)
}

/// Per vertex, the sum over its triangles of the unit face normal times the triangle's angle
/// at the vertex (Thürmer & Wüthrich 1998). Unnormalised; zero for an unused vertex.
pub(super) fn angle_weighted_normals(points: &[Vec64], triangles: &[[u32; 3]]) -> Vec<Vec64> {
    let mut sums = vec![Vec64::ZERO; points.len()];
    for tri in triangles {
        let p = tri.map(|i| points[i as usize]);
        let n = (p[1] - p[0]).cross(p[2] - p[0]);
        let length = n.length();
        if length.is_nan() || length <= 0.0 {
            continue;
        }
        let unit = n / length;
        for k in 0..3 {
            let (u, v) = (p[(k + 1) % 3] - p[k], p[(k + 2) % 3] - p[k]);
            let angle = u.cross(v).length().atan2(u.dot(v));
            let i = tri[k] as usize;
            sums[i] = sums[i] + unit * angle;
        }
    }
    sums
}

/// Unit f32 normals from sums, with `fallback` where a sum is zero or not finite.
pub(super) fn unit_normals(sums: &[Vec64], fallback: Vec64) -> Vec<Vec3> {
    sums.iter()
        .map(|s| {
            let length = s.length();
            let n = if length > 0.0 && length.is_finite() {
                *s / length
            } else {
                fallback
            };
            narrow(n).normalize_or(Vec3::Y)
        })
        .collect()
}

/// A clipped triangle: a convex polygon of 3 or 4 output vertices, at most one of whose edges
/// lies in the plane.
#[derive(Debug, Clone, Copy)]
struct Piece {
    ids: [u32; 4],
    len: usize,
    /// `k` when the edge `ids[k] -> ids[k + 1]` lies in the plane.
    plane_edge: Option<usize>,
}

/// The clipping of one solid by one plane.
struct Clip<'a> {
    solid: &'a Solid,
    /// The plane's normal, as given (`normal · x <= offset` is kept).
    normal: Vec64,
    offset: f64,
    spacing: f64,
    /// Per solid point, `normal · p − offset`: below (< 0), on (= 0), above (> 0).
    side: Vec<f64>,
    /// The output vertices, f64.
    points: Vec<Vec64>,
    /// Per output vertex, whether it lies in the plane (on the surface's boundary).
    on_plane: Vec<bool>,
    /// Per output vertex, whether it is a vertex of the solid (exact in f32).
    exact: Vec<bool>,
    /// Per solid point, its output vertex.
    of_point: Vec<u32>,
    /// Per mesh edge (lower, higher point index), its cut point.
    cuts: IndexMap<(u32, u32), u32>,
    /// The swirl's bend of the surface, if any.
    bend: Option<Bend>,
}

/// A [`Paraboloid`] in f64: the surface is `n̂ · x = offset + rise(x)`.
#[derive(Debug, Clone, Copy)]
struct Bend {
    centre: Vec64,
    /// The plane's unit normal.
    unit: Vec64,
    /// Half the curvature, 1/m.
    half_curvature: f64,
    mean_square_radius: f64,
}

impl Bend {
    fn new(paraboloid: &Paraboloid, normal: Vec64) -> Option<Self> {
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
    fn across(&self, d: Vec64) -> Vec64 {
        d - self.unit * self.unit.dot(d)
    }

    /// Height of the surface above its plane at `p`, m.
    fn rise(&self, p: Vec64) -> f64 {
        let r = self.across(p - self.centre);
        self.half_curvature * (r.length_squared() - self.mean_square_radius)
    }

    /// Where along `pa + t (pb − pa)`, `t` in `[0, 1]`, the side function `sa + …` (which is
    /// `sa` at `pa` and `sb` at `pb`, of opposite signs) is zero: it is `sa + B t + A t²` with
    /// `B = n·d − 2h r₀·d⊥`, `A = −h |d⊥|²` (`h` half the curvature), solved stably.
    fn cut(&self, pa: Vec64, pb: Vec64, normal: Vec64, sa: f64, sb: f64) -> f64 {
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
    fn normal_at(&self, p: Vec64) -> Vec64 {
        self.unit - self.across(p - self.centre) * (2.0 * self.half_curvature)
    }
}

impl<'a> Clip<'a> {
    fn new(solid: &'a Solid, normal: Vec64, offset: f64, spacing: f64) -> Self {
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
        }
    }

    /// Bends the side function by the swirl: `n · p − offset − rise(p)` per solid point.
    fn bend_sides(&mut self) {
        if let Some(bend) = self.bend {
            for (side, p) in self.side.iter_mut().zip(&self.solid.points) {
                *side -= bend.rise(*p);
            }
        }
    }

    fn add(&mut self, p: Vec64, on_plane: bool) -> u32 {
        self.points.push(p);
        self.on_plane.push(on_plane);
        self.exact.push(false);
        (self.points.len() - 1) as u32
    }

    fn vertex(&mut self, i: u32) -> u32 {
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
    fn cut(&mut self, i: u32, j: u32) -> u32 {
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
    fn piece(&mut self, t: usize) -> Option<Piece> {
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
    fn build(mut self, color: Vec4, target: Option<f64>) -> (Body, f64, bool) {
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
        let normals = unit_normals(&sums, up);
        let (mut volume, mut shifted) = (f64::NAN, true);
        if let (Some(bend), Some(target)) = (self.bend, target) {
            let moved: Vec<bool> = (0..self.points.len())
                .map(|i| i >= interior_start || self.on_plane[i])
                .collect();
            let shift;
            (volume, shift) = shift_to_volume(&mut self.points, &walls, &moved, bend.unit, target);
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
    fn surface(&mut self, edges: &[(u32, u32)]) -> Vec<[u32; 3]> {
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
        planar.triangulate(loops);
        planar.refine(self.spacing);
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
fn shift_to_volume(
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
struct Frame {
    origin: Vec64,
    e1: Vec64,
    e2: Vec64,
}

impl Frame {
    /// The frame with its origin at the mean of `points`, projected onto the plane.
    fn new(normal: Vec64, offset: f64, points: impl Iterator<Item = Vec64>) -> Self {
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

    fn to_2d(&self, p: Vec64) -> [f64; 2] {
        let r = p - self.origin;
        [r.dot(self.e1), r.dot(self.e2)]
    }

    fn to_3d(&self, q: [f64; 2]) -> Vec64 {
        self.origin + self.e1 * q[0] + self.e2 * q[1]
    }
}

// ---- The surface in its plane: loops, ear clipping, flips and refinement ----

type P2 = [f64; 2];

/// Twice the signed area of `a, b, c`: positive counter-clockwise.
fn orient(a: P2, b: P2, c: P2) -> f64 {
    (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
}

/// Positive when `d` lies inside the circle through the counter-clockwise `a, b, c`.
fn incircle(a: P2, b: P2, c: P2, d: P2) -> f64 {
    let (ax, ay) = (a[0] - d[0], a[1] - d[1]);
    let (bx, by) = (b[0] - d[0], b[1] - d[1]);
    let (cx, cy) = (c[0] - d[0], c[1] - d[1]);
    (ax * ax + ay * ay) * (bx * cy - cx * by)
        + (bx * bx + by * by) * (cx * ay - ax * cy)
        + (cx * cx + cy * cy) * (ax * by - bx * ay)
}

fn distance_squared(a: P2, b: P2) -> f64 {
    (a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)
}

/// Twice the signed area of a closed polygon (shoelace).
fn ring_area(ring: &[u32], pts: &[P2]) -> f64 {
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
fn inside_ring(p: P2, ring: &[u32], pts: &[P2]) -> bool {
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

/// Chains directed edges (each vertex has as many edges in as out) into closed loops. Where
/// a vertex has several ways out (two loops touching there), the walk takes the one that keeps
/// the region it is going round on its left: the smallest counter-clockwise turn from the way
/// out back to the way in.
fn chain_loops(edges: &[(u32, u32)], pts: &[P2]) -> Vec<Vec<u32>> {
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

/// Whether the segments `p1 p2` and `p3 p4` meet (touching counts), with tolerance `eps` on
/// the orientation tests.
fn segments_meet(p1: P2, p2: P2, p3: P2, p4: P2, eps: f64) -> bool {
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
fn locally_inside(prev: P2, v: P2, next: P2, q: P2) -> bool {
    if orient(prev, v, next) >= 0.0 {
        orient(prev, v, q) > 0.0 && orient(v, next, q) > 0.0
    } else {
        orient(prev, v, q) > 0.0 || orient(v, next, q) > 0.0
    }
}

/// The surface in its plane: 2-D points (the boundary first, then interior points as they are
/// added) and counter-clockwise triangles.
struct Planar {
    pts: Vec<P2>,
    tris: Vec<[u32; 3]>,
    /// Tolerances: for twice an area, and for the in-circle test.
    eps: f64,
    eps_circle: f64,
    /// Twice the area of the surface.
    area: f64,
}

impl Planar {
    fn new(pts: Vec<P2>) -> Self {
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
    fn triangulate(&mut self, loops: Vec<Vec<u32>>) {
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

    /// One ring from an outer loop and its holes: each hole, rightmost first, is joined to the
    /// nearest vertex of the ring that its rightmost vertex sees, by a bridge walked both ways.
    fn bridge(&self, outer: &[u32], mut holes: Vec<&[u32]>) -> Vec<u32> {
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
    fn ear_clip(&mut self, ring: &[u32]) {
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

    /// Lawson's flips to the constrained Delaunay triangulation, then longest-edge bisection of
    /// the interior edges longer than √2 × `spacing`, flipping after each split. Boundary
    /// edges (which the walls share) are never flipped or split; they are no longer than the
    /// spacing already. Does nothing to a triangulation that is not a manifold (only a broken
    /// ring makes one).
    fn refine(&mut self, spacing: f64) {
        let Some(mut adj) = neighbours(&self.tris) else {
            return;
        };
        let mut flips_left = 64 * (self.tris.len() + 16);
        let mut stack: Vec<Slot> = (0..self.tris.len() as u32)
            .flat_map(|t| (0..3).map(move |k| (t, k)))
            .collect();
        let mut touched = Vec::new();
        self.legalize(&mut adj, &mut stack, &mut touched, &mut flips_left);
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
        for (t, across) in adj.iter().enumerate() {
            for (k, &n) in across.iter().enumerate() {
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

    /// Flips the edges on `stack` that are not locally Delaunay, and checks again the four
    /// edges around each flip. An entry names a slot, not an edge: whatever edge the slot
    /// holds when it is popped is checked, so entries that flips made stale cost a check and
    /// never miss an edge (every edge whose triangles changed is pushed again).
    fn legalize(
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

/// A triangle's edge: `(t, k)` is the edge from corner `k` to corner `k + 1` of triangle `t`.
type Slot = (u32, u8);

/// The slot of `tri` holding the directed edge `a -> b` (0 if none, which a consistent
/// adjacency never asks for).
fn slot_of(tri: [u32; 3], a: u32, b: u32) -> usize {
    (0..3)
        .find(|&k| tri[k] == a && tri[(k + 1) % 3] == b)
        .unwrap_or(0)
}

/// Points triangle `n`'s edge `a -> b` (if `n` is a triangle) at the triangle `t`.
fn relink(tris: &[[u32; 3]], adj: &mut [[u32; 3]], n: u32, a: u32, b: u32, t: u32) {
    if n != NONE {
        adj[n as usize][slot_of(tris[n as usize], a, b)] = t;
    }
}

/// Per triangle and edge, the triangle across it ([`NONE`] on the boundary). `None` when the
/// triangles are not an oriented manifold: a directed edge used twice, a repeated vertex, or
/// an edge shared by more than two triangles.
fn neighbours(tris: &[[u32; 3]]) -> Option<Vec<[u32; 3]>> {
    // (lower vertex, higher vertex, whether it runs upward, triangle, slot)
    let mut edges: Vec<(u32, u32, bool, u32, u8)> = Vec::with_capacity(3 * tris.len());
    for (t, tri) in tris.iter().enumerate() {
        for k in 0..3 {
            let (a, b) = (tri[k], tri[(k + 1) % 3]);
            if a == b {
                return None;
            }
            edges.push((a.min(b), a.max(b), a < b, t as u32, k as u8));
        }
    }
    edges.sort_unstable();
    let mut adj = vec![[NONE; 3]; tris.len()];
    for group in edges.chunk_by(|x, y| (x.0, x.1) == (y.0, y.1)) {
        match group {
            [_] => {}
            [e, f] if e.2 != f.2 => {
                adj[e.3 as usize][e.4 as usize] = f.3;
                adj[f.3 as usize][f.4 as usize] = e.3;
            }
            _ => return None,
        }
    }
    Some(adj)
}

#[cfg(test)]
pub(super) mod tests {
    use super::*;
    use crate::Pose;
    use crate::container::cavity::Widen;
    use crate::container::{Cavity, ContainerParams, Opening};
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
    pub(in crate::container) fn boot() -> Cavity {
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
    pub(in crate::container) fn bottle() -> Cavity {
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

    pub(in crate::container) fn shapes() -> Vec<(&'static str, Solid)> {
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
