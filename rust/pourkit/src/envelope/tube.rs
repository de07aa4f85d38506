//! The envelope of one segment: a closed tube around its key particles, rounded at its ends.
//!
//! Built as a sequence of rings, each a regular `S`-gon perpendicular to the centre line:
//!
//! 1. The centre line runs through the key particles, head to tail. Between two key particles
//!    of a **continuous** segment (every point with a flux, [`StreamPoint::flux`]) it is the
//!    liquid's own path: the cubic Hermite curve over emission time with tangents `−v Δτ`
//!    ([`Span::over_emission`]), rings at equal steps of emission time. Elsewhere (points
//!    without flux, a stretch whose emission times do not increase, the stretch from an open
//!    end to its outlet) it is straight or a centripetal Catmull-Rom curve
//!    ([`crate::curve`]); `rings_between = 0` is straight throughout. With
//!    [`adaptive`](EnvelopeParams::adaptive) rings (the default) each stretch gets only as
//!    many of its `rings_between` rings as its bend and the change of its radius need to stay
//!    within [`ADAPTIVE_TOLERANCE`](super::ADAPTIVE_TOLERANCE) of the local radius of the
//!    curve (`rings_for` in [`super::rings`]): a steady stream's straight lower stretches get
//!    none, its slow, bent top a few. Ahead of the head
//!    sits a control point along its velocity; behind the tail one against its velocity, or,
//!    while the segment hangs from an outlet, the outlet itself, where a flat disc of the
//!    outlet's radius closes the tube. A velocity more than 45° off the stream's own direction
//!    at that end (away from its neighbour) is turned to 45°, so a cap never folds back into
//!    the tube; a zero one is replaced by that direction (a lone drop at rest points down).
//! 2. The radius of a continuous segment is continuity's, `sqrt(Q / (π |v|))`, at each key
//!    particle and at each ring between two (the flux linear in emission time, the speed the
//!    Hermite curve's own, `|dx/dτ|`), towards the outlet linear in radius. Then every ring but
//!    the outlet's is scaled by one factor per segment, so that the mesh, its rounded ends
//!    included, holds the segment's volume ([`held`], [`radius::scale`]): a stretch of
//!    continuity tube holds the liquid that left between its ends, so for a steady stream the
//!    factor is within a fraction of a percent of 1, and it takes up the rounded ends, the
//!    tail's own volume where a segment broke off behind it, and the flux changing between key
//!    particles. Otherwise the radius at each key particle is the volume rule's
//!    ([`key_radii`](super::key_radii)); between two it is interpolated linearly in area (so
//!    the tube between them holds the half gaps each was given), towards the outlet linearly in
//!    radius (the frustum the tail was given).
//! 3. Each end is a quarter ellipse of rings (`cap_rings` of them; none is a cone) from the end
//!    key particle to its control point. The cap's length is set so that its mesh holds
//!    `2/3 π r³`, as the radius rules assume: about `r` for a rounded cap, `2r` for a cone.
//! 4. Every ring's vertices sit on a polygon scaled by `sqrt(2π / (S sin(2π/S)))`, so the
//!    polygon's area is that of the circle of the radius (an inscribed 12-gon alone would lose
//!    4.5 % of the volume).
//! 5. Ring frames are rotation-minimising ([`super::rotation_minimizing_frames`]): no twist.
//!
//! Normals are the ring's radial direction tilted by the slope of the radius along the tube
//! (the analytic ellipse normal in the caps, the axis at each pole). Input is taken as it
//! comes: non-finite positions are dropped, non-finite velocities are zero, bad volumes are
//! zero, and coincident key particles give zero-length (still closed) stretches of tube.

use core::f32::consts::{FRAC_1_SQRT_2, FRAC_PI_2, TAU};
use std::borrow::Cow;

use glam::{Vec3, Vec4};

use super::radius::{self, MIN_RADIUS, Mouth};
use super::rings::{Emission, Knot, Layout, Ring, held, tube_rings};
use super::rotation_minimizing_frames::rotation_minimizing_normals;
use super::{EnvelopeParams, MeshBuffers, Outlet, StreamPoint};

/// cos of the largest angle between an end's cap axis and the stream's own direction there
/// (45°): a velocity that points back into the tube would fold the cap inside it.
const MAX_CAP_TURN_COS: f32 = FRAC_1_SQRT_2;

/// Largest radius slope used for normals; beyond it the normal is the axis to f32 precision.
const MAX_SLOPE: f32 = 1e6;

/// The closed envelope around one segment (key particles head -> tail).
///
/// With `outlet`, the tube runs on from the tail to the outlet and is closed there by a flat
/// disc of the outlet's radius; without, the tail gets a rounded end like the head. One key
/// particle alone (and no outlet) is a closed round drop of its volume. The mesh is closed
/// ([`MeshBuffers::is_closed`]) and outward for any input with at least one finite position;
/// it is empty for none (or for more vertices than u32 indices reach). Parameters out of range
/// are clamped (see [`EnvelopeParams::validate`]). To mesh every frame without allocating,
/// use [`append_segment_envelope`] on buffers kept from the last frame.
///
/// ```
/// use pourkit::envelope::segment_envelope;
/// use pourkit::glam::{Vec3, Vec4};
/// use pourkit::{EnvelopeParams, StreamPoint};
/// let points: Vec<StreamPoint> = (0..5)
///     .map(|i| StreamPoint {
///         position: Vec3::new(0.0, 0.5 - 0.03 * i as f32, 0.0),
///         velocity: Vec3::new(0.0, -1.0, 0.0),
///         volume: 1e-6,
///         flux: 0.0,
///         emitted: 0.0,
///         color: Vec4::new(0.5, 0.7, 1.0, 0.5),
///     })
///     .collect();
/// let mesh = segment_envelope(&points, None, &EnvelopeParams::default());
/// assert!(mesh.is_closed());
/// assert!((mesh.enclosed_volume() / 5e-6 - 1.0).abs() < 0.05);
/// ```
#[must_use]
pub fn segment_envelope(
    points: &[StreamPoint],
    outlet: Option<&Outlet>,
    params: &EnvelopeParams,
) -> MeshBuffers {
    let mut mesh = MeshBuffers::default();
    append_segment_envelope(&mut mesh, points, outlet, params);
    mesh
}

/// [`segment_envelope`], appended to `mesh` (its indices offset past the vertices already
/// there), so buffers kept from frame to frame are reused instead of allocated and freed.
///
/// A frame's whole ~200 kB mesh freed and allocated again costs page faults that can double
/// the time to mesh it (see `benches/envelope.rs`). Appends nothing where the mesh would need
/// indices beyond u32.
///
/// ```
/// use pourkit::envelope::append_segment_envelope;
/// use pourkit::glam::{Vec3, Vec4};
/// use pourkit::{EnvelopeParams, MeshBuffers, StreamPoint};
/// let drop = StreamPoint {
///     position: Vec3::ZERO,
///     velocity: Vec3::ZERO,
///     volume: 1e-6,
///     flux: 0.0,
///     emitted: 0.0,
///     color: Vec4::ONE,
/// };
/// let mut mesh = MeshBuffers::default();
/// for _frame in 0..3 {
///     mesh.clear();
///     append_segment_envelope(&mut mesh, &[drop], None, &EnvelopeParams::default());
///     append_segment_envelope(&mut mesh, &[drop], None, &EnvelopeParams::default());
/// }
/// assert!(mesh.is_closed());
/// assert!((mesh.enclosed_volume() / 2e-6 - 1.0).abs() < 1e-3);
/// ```
pub fn append_segment_envelope(
    mesh: &mut MeshBuffers,
    points: &[StreamPoint],
    outlet: Option<&Outlet>,
    params: &EnvelopeParams,
) {
    let params = params.clamped();
    let shape = Shape::new(&params);
    if let Some(skeleton) = Skeleton::new(points, outlet, &shape) {
        skeleton.append_to(mesh, &shape);
    }
}

/// [`key_radii`](super::key_radii) of a continuous segment: the circle radius of each key
/// particle's ring in the envelope built with the default parameters and no outlet
/// ([`MIN_RADIUS`] for a point without a finite position, which the envelope leaves out).
pub(crate) fn key_ring_radii(points: &[StreamPoint]) -> Vec<f32> {
    let shape = Shape::new(&EnvelopeParams {
        adaptive: false,
        ..EnvelopeParams::default()
    });
    let Some(skeleton) = Skeleton::new(points, None, &shape) else {
        return vec![MIN_RADIUS; points.len()];
    };
    let step = shape.rings_between as usize + 1;
    let mut kept = (0..).map(|i| shape.cap.len() + i * step);
    points
        .iter()
        .map(|p| {
            if p.position.is_finite() {
                let ring = kept.next().and_then(|i| skeleton.rings.get(i));
                ring.map_or(MIN_RADIUS, |r| r.radius / shape.polygon_scale)
            } else {
                MIN_RADIUS
            }
        })
        .collect()
}

/// What is fixed by the parameters alone: the ring polygon and the cap profile.
#[derive(Debug, Clone)]
pub(crate) struct Shape {
    /// (cos, sin) of each side's angle.
    circle: Vec<(f32, f32)>,
    /// Polygon vertex radius over circle radius, for equal areas.
    polygon_scale: f32,
    /// Cap rings from the equator to the pole: (axial fraction z, radius fraction ρ, tan θ).
    cap: Vec<(f32, f32, f32)>,
    /// Cap length over the end's radius, for a cap mesh that holds `2/3 π r³`.
    cap_length: f32,
    rings_between: u32,
    /// [`ADAPTIVE_TOLERANCE`](super::ADAPTIVE_TOLERANCE) where the rings between are adaptive.
    tolerance: Option<f32>,
}

impl Shape {
    fn new(params: &EnvelopeParams) -> Self {
        let sides = params.sides as usize;
        let circle = (0..sides)
            .map(|j| {
                let (s, c) = (TAU * j as f32 / sides as f32).sin_cos();
                (c, s)
            })
            .collect();
        let s = f64::from(params.sides);
        let polygon_scale =
            (core::f64::consts::TAU / (s * (core::f64::consts::TAU / s).sin())).sqrt() as f32;
        // The cap's rings at θ_j = j/(m+1) · π/2: z = sin θ, ρ = cos θ. Its mesh is a stack of
        // frustums of equal-area polygons, holding π r² h F with F = Σ Δz (ρ² + ρρ' + ρ'²) / 3
        // (1/3 for a cone, → 2/3 as the rings grow), so h = (2/3) r / F.
        let m = params.cap_rings;
        let profile: Vec<(f64, f64)> = (0..=m + 1)
            .map(|j| {
                let theta = f64::from(j) / f64::from(m + 1) * core::f64::consts::FRAC_PI_2;
                (theta.sin(), theta.cos())
            })
            .collect();
        let fill: f64 = profile
            .windows(2)
            .map(|w| {
                (w[1].0 - w[0].0) * (w[0].1 * w[0].1 + w[0].1 * w[1].1 + w[1].1 * w[1].1) / 3.0
            })
            .sum();
        let cap = (1..=m)
            .map(|j| {
                let theta = j as f32 / (m + 1) as f32 * FRAC_PI_2;
                (theta.sin(), theta.cos(), theta.tan())
            })
            .collect();
        Self {
            circle,
            polygon_scale,
            cap,
            cap_length: (2.0 / 3.0 / fill) as f32,
            rings_between: params.rings_between,
            tolerance: params.adaptive.then_some(super::ADAPTIVE_TOLERANCE),
        }
    }

    fn sides(&self) -> usize {
        self.circle.len()
    }
}

/// A single vertex that closes an end: a cap's apex or the outlet disc's centre.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Pole {
    position: Vec3,
    normal: Vec3,
    color: Vec4,
}

/// The outlet with a finite position, its velocity made finite and its radius at least
/// [`MIN_RADIUS`]; None without a finite position.
fn finite_outlet(o: &Outlet) -> Option<Outlet> {
    o.position.is_finite().then(|| Outlet {
        position: o.position,
        velocity: finite_or_zero(o.velocity),
        sheet: o.sheet.filter(super::Sheet::is_finite),
        radius: if o.radius.is_finite() {
            o.radius.max(MIN_RADIUS)
        } else {
            MIN_RADIUS
        },
    })
}

/// The key particles as knots, relative to `origin`, with polygon radii (`scale` turns circle
/// radii into polygon ones): continuity's where the segment is `continuous` (with what each
/// particle's liquid left the outlet with), else the volume rule's, the tail running on to
/// `outlet`.
fn key_knots(
    points: &[StreamPoint],
    outlet: Option<&Outlet>,
    (origin, scale): (Vec3, f32),
    continuous: bool,
) -> Vec<Knot> {
    let mut knots: Vec<Knot> = Vec::with_capacity(points.len() + 1);
    if continuous {
        knots.extend(points.iter().map(|p| {
            let speed = p.velocity.length();
            let flux = p.flux as f32;
            Knot {
                position: p.position - origin,
                radius: radius::continuity(flux, speed) * scale,
                color: p.color,
                emission: Some(Emission {
                    velocity: p.velocity,
                    speed,
                    flux,
                    emitted: p.emitted,
                }),
            }
        }));
    } else {
        let mouth = outlet.map(|o| Mouth {
            position: o.position,
            radius: o.radius,
        });
        let radii = radius::radii(points, mouth);
        knots.extend(points.iter().zip(&radii).map(|(p, &r)| Knot {
            position: p.position - origin,
            radius: r * scale,
            color: p.color,
            emission: None,
        }));
    }
    knots
}

/// The caps' axes: along the head's velocity and against the tail's, steered towards the
/// stream's own direction at that end (away from the next key particle, or the outlet).
fn cap_axes(points: &[StreamPoint], knots: &[Knot], outlet_local: Option<Vec3>) -> (Vec3, Vec3) {
    let n = points.len();
    let at = |i: usize| knots[i].position;
    let away_head = (1..n)
        .find_map(|j| unit(at(0) - at(j)))
        .or_else(|| outlet_local.and_then(|o| unit(at(0) - o)));
    let head_axis = steer(unit(points[0].velocity), away_head).unwrap_or(Vec3::NEG_Y);
    let tail_axis = if n == 1 {
        -head_axis
    } else {
        let away_tail = (0..n - 1).rev().find_map(|j| unit(at(n - 1) - at(j)));
        steer(unit(-points[n - 1].velocity), away_tail).unwrap_or(-head_axis)
    };
    (head_axis, tail_axis)
}

/// The tail's pole: the outlet's centre while the segment hangs from it (the tube's last
/// ring is the outlet's disc), else a cap of radius `rt` appended to `rings` along
/// `tail_axis` from the last knot `last`, `tail_length` long, and its apex.
fn tail_pole(
    outlet_local: Option<Vec3>,
    rings: &mut Vec<Ring>,
    rt: f32,
    cap: &[(f32, f32, f32)],
    (last, tail_axis, tail_length): (Vec3, Vec3, f32),
    tail_color: Vec4,
) -> Pole {
    match outlet_local {
        // The outlet's disc: its centre where the last ring's is (lifted with a sheet).
        Some(_) => Pole {
            position: rings[rings.len() - 1].centre,
            normal: rings[rings.len() - 1].tangent,
            color: tail_color,
        },
        None => {
            for &(z, rho, tan) in cap {
                rings.push(Ring {
                    centre: last + tail_axis * (tail_length * z),
                    tangent: tail_axis,
                    radius: rt * rho,
                    slope: -(rt / tail_length * tan).min(MAX_SLOPE),
                    color: tail_color,
                    aspect: 1.0,
                    long_axis: Vec3::ZERO,
                });
            }
            Pole {
                position: last + tail_axis * tail_length,
                normal: tail_axis,
                color: tail_color,
            }
        }
    }
}

/// The points with a finite position, their velocity made finite and their volume sane
/// ([`radius::volume`]): the first step of [`Skeleton::new`].
fn sanitized(points: &[StreamPoint]) -> Cow<'_, [StreamPoint]> {
    let sanitized = |p: &StreamPoint| StreamPoint {
        velocity: finite_or_zero(p.velocity),
        volume: radius::volume(p.volume),
        flux: radius::volume(p.flux),
        ..*p
    };
    // Copied only when something needs mending: the common case is clean input.
    if points
        .iter()
        .all(|p| p.position.is_finite() && sanitized(p) == *p)
    {
        Cow::Borrowed(points)
    } else {
        Cow::Owned(
            points
                .iter()
                .filter(|p| p.position.is_finite())
                .map(sanitized)
                .collect(),
        )
    }
}

/// The centre line with its rings and frames, before vertices are made.
#[derive(Debug, Clone)]
pub(crate) struct Skeleton {
    /// Added back to every local position: keeps digits for streams far from the origin.
    origin: Vec3,
    pub rings: Vec<Ring>,
    /// Each ring's reference direction, perpendicular to its tangent, twist-free.
    pub references: Vec<Vec3>,
    head: Pole,
    tail: Pole,
}

impl Skeleton {
    /// The skeleton of a segment, in steps: the points made sane ([`sanitized`]); the knots
    /// (each key particle's position and radius, and the outlet's while it feeds the segment);
    /// the caps' axes ([`cap_axes`]); the tube's rings between the knots ([`tube_rings`]),
    /// scaled in a continuous segment so the mesh holds its volume ([`held`]), and their
    /// slopes; the head cap's rings; the tail's cap or the outlet's disc ([`tail_pole`]); the
    /// rotation-minimising frames. None when no point has a finite position.
    pub fn new(points: &[StreamPoint], outlet: Option<&Outlet>, shape: &Shape) -> Option<Self> {
        let points = sanitized(points);
        let origin = points.first()?.position;
        let outlet = outlet.and_then(finite_outlet);
        let n = points.len();
        let scale = shape.polygon_scale;
        let continuous = radius::is_continuous(&points);
        let mut knots = key_knots(&points, outlet.as_ref(), (origin, scale), continuous);
        let at = |i: usize| knots[i].position;
        let head_color = points[0].color;
        let tail_color = points[n - 1].color;

        let outlet_local = outlet.map(|o| o.position - origin);
        let (head_axis, tail_axis) = cap_axes(&points, &knots, outlet_local);
        // The caps' lengths follow the end radii as finally scaled; the control points of
        // Catmull-Rom's end spans are taken before.
        let cap_length = |ring_radius: f32| shape.cap_length * ring_radius / scale;
        let (first, last) = (at(0), at(n - 1));
        let head_point = first + head_axis * cap_length(knots[0].radius);
        let after = match (outlet, outlet_local) {
            (Some(o), Some(at)) => {
                knots.push(Knot {
                    position: at,
                    radius: o.radius * scale,
                    color: tail_color,
                    emission: None,
                });
                // Beyond the outlet the tube would run on up the liquid's incoming path.
                let upstream = unit(-o.velocity).or_else(|| unit(at - last));
                upstream.map_or(at, |d| at + d * (at - last).length())
            }
            _ => last + tail_axis * cap_length(knots[n - 1].radius),
        };

        let caps = shape.cap.len();
        let step = shape.rings_between as usize + 1;
        let mut rings = Vec::with_capacity(knots.len() * step + 2 * caps);
        // The head cap's rings, filled in once the head's radius is known.
        let placeholder = Ring {
            centre: first,
            tangent: -head_axis,
            radius: 0.0,
            slope: 0.0,
            color: head_color,
            aspect: 1.0,
            long_axis: Vec3::ZERO,
        };
        rings.resize(caps, placeholder);
        let layout = Layout {
            knots: &knots,
            key_spans: n - 1,
            rings_between: shape.rings_between,
            tolerance: shape.tolerance,
            full_outlet_span: outlet.is_some_and(|o| o.sheet.is_some()),
            ends: (head_point, after),
            head_axis,
            polygon_scale: scale,
        };
        let last_key_ring = tube_rings(&layout, &mut rings);
        let volume = continuous.then(|| points.iter().map(|p| p.volume).sum());
        // Not on a straight tube (no rings between), which has none to relax a sheet over.
        let sheet = outlet.and_then(|o| o.sheet.filter(|_| shape.rings_between > 0));
        let tube = (&mut rings[caps..], outlet.is_some());
        fill_tube(tube, sheet.as_ref(), volume, scale);
        // Head cap, from the pole side to the equator.
        let equator = rings[caps];
        let head_length = cap_length(equator.radius);
        let first = equator.centre;
        head_cap(
            &mut rings[..caps],
            &equator,
            (head_axis, head_length),
            &shape.cap,
        );

        let rt = rings[last_key_ring].radius;
        let tail_end = (last, tail_axis, cap_length(rt));
        let tail = tail_pole(
            outlet_local,
            &mut rings,
            rt,
            &shape.cap,
            tail_end,
            tail_color,
        );
        let head = Pole {
            position: first + head_axis * head_length,
            normal: head_axis,
            color: head_color,
        };
        let references = rotation_minimizing_normals(rings.iter().map(|r| (r.centre, r.tangent)));
        Some(Self {
            origin,
            rings,
            references,
            head,
            tail,
        })
    }

    /// Vertices and triangles: the head pole, each ring's `S` vertices, the tail pole.
    fn append_to(&self, mesh: &mut MeshBuffers, shape: &Shape) {
        let sides = shape.sides();
        let vertices = self.rings.len() * sides + 2;
        let Ok(base) = u32::try_from(mesh.positions.len()) else {
            return;
        };
        if u32::try_from(vertices).map_or(true, |v| v.checked_add(base).is_none()) {
            // Beyond what u32 indices can address: millions of key particles.
            return;
        }
        mesh.positions.reserve(vertices);
        mesh.normals.reserve(vertices);
        mesh.colors.reserve(vertices);
        mesh.indices.reserve(2 * sides * self.rings.len());
        let pole = |mesh: &mut MeshBuffers, p: &Pole| {
            mesh.positions.push(p.position + self.origin);
            mesh.normals.push(p.normal);
            mesh.colors.push(p.color);
        };
        pole(mesh, &self.head);
        for (ring, &n1) in self.rings.iter().zip(&self.references) {
            let t = ring.tangent;
            let n2 = t.cross(n1);
            let centre = ring.centre + self.origin;
            let slope = if ring.slope.is_finite() {
                ring.slope.clamp(-MAX_SLOPE, MAX_SLOPE)
            } else {
                0.0
            };
            // u = n1 cos φ + n2 sin φ is unit and ⟂ t, so |u - s t| = sqrt(1 + s²).
            let inverse = (1.0 + slope * slope).sqrt().recip();
            let (p1, p2) = (n1 * ring.radius, n2 * ring.radius);
            let (q1, q2, tilt) = (n1 * inverse, n2 * inverse, t * (slope * inverse));
            // `extend` from a slice's map knows its length: no capacity check per vertex.
            let circle = shape.circle.iter();
            // A sheet's ring is the circle stretched along the long axis: the same vertices'
            // angles, so no twist against the round rings; normals by the inverse transpose,
            // which leaves them to be made unit again.
            let ellipse = super::sheet::Ellipse::of(ring);
            let (p1, p2, q1, q2) = match &ellipse {
                Some(e) => (e.stretch(p1), e.stretch(p2), e.squeeze(q1), e.squeeze(q2)),
                None => (p1, p2, q1, q2),
            };
            mesh.positions
                .extend(circle.clone().map(|&(c, s)| centre + p1 * c + p2 * s));
            let normal = |&(c, s): &(f32, f32)| q1 * c + q2 * s - tilt;
            if ellipse.is_some() {
                let unit = |n: Vec3| n.try_normalize().unwrap_or(t);
                mesh.normals.extend(circle.map(|cs| unit(normal(cs))));
            } else {
                mesh.normals.extend(circle.map(normal));
            }
            mesh.colors.extend(core::iter::repeat_n(ring.color, sides));
        }
        pole(mesh, &self.tail);

        let s = sides as u32;
        let ring_count = self.rings.len() as u32;
        let first = base + 1;
        // (j, j + 1) round the ring, without a modulo in the loop.
        let sides_round = || (0..s).map(|j| (j, if j + 1 == s { 0 } else { j + 1 }));
        for (j, k) in sides_round() {
            mesh.indices.push([base, first + k, first + j]);
        }
        // The band between two rings is the same pattern each time, offset by a ring.
        let band: Vec<[u32; 3]> = sides_round()
            .flat_map(|(j, k)| [[j, k, s + k], [j, s + k, s + j]])
            .collect();
        for r in 0..ring_count.saturating_sub(1) {
            let here = first + r * s;
            // Copied, then offset as one flat run of u32 (which vectorises).
            let start = mesh.indices.len();
            mesh.indices.extend_from_slice(&band);
            for i in mesh.indices[start..].as_flattened_mut() {
                *i += here;
            }
        }
        let last = first + (ring_count - 1) * s;
        let tail = first + ring_count * s;
        for (j, k) in sides_round() {
            mesh.indices.push([last + j, last + k, tail]);
        }
    }
}

/// The tube's rings (`tube`, the last the outlet's disc where `outlet`) made final: `sheet` laid
/// on those by the outlet, then, for a continuous segment of `volume`, every radius but the
/// outlet's scaled so the mesh holds it ([`held`], [`radius::scale`]; after the sheet, whose
/// lifted rings are the centre line it sees), then the slopes.
fn fill_tube(
    (tube, outlet): (&mut [Ring], bool),
    sheet: Option<&super::Sheet>,
    volume: Option<f64>,
    scale: f32,
) {
    if let Some(sheet) = sheet {
        super::sheet::lay(tube, sheet, scale);
    }
    if let Some(volume) = volume {
        let k = radius::scale(held(tube, outlet, scale), volume) as f32;
        let scaled = tube.len() - usize::from(outlet);
        for ring in &mut tube[..scaled] {
            ring.radius = (ring.radius * k).clamp(MIN_RADIUS, f32::MAX);
        }
    }
    set_slopes(tube);
}

/// The head cap's rings (`cap`, pole side first) from the profile `profile` closing `equator`
/// along `axis` over `length`: a young segment's head within a sheet is as flat as the ring it
/// closes (the same volume, an affine image of the round cap).
fn head_cap(
    cap: &mut [Ring],
    equator: &Ring,
    (axis, length): (Vec3, f32),
    profile: &[(f32, f32, f32)],
) {
    let r0 = equator.radius;
    for (ring, &(z, rho, tan)) in cap.iter_mut().zip(profile.iter().rev()) {
        ring.centre = equator.centre + axis * (length * z);
        ring.radius = r0 * rho;
        ring.slope = (r0 / length * tan).min(MAX_SLOPE);
        (ring.aspect, ring.long_axis) = (equator.aspect, equator.long_axis);
    }
}

/// Slope of the radius along the tube, by central differences (one-sided at its ends).
fn set_slopes(rings: &mut [Ring]) {
    let n = rings.len();
    if n < 2 {
        return;
    }
    // The ring before, as it was before its slope was written (only radius and centre are read).
    let mut before = rings[0];
    for i in 0..n {
        let here = rings[i];
        let after = rings[(i + 1).min(n - 1)];
        let run = (after.centre - before.centre).dot(here.tangent);
        let slope = (after.radius - before.radius) / run;
        rings[i].slope = if run.abs() > 1e-30 && slope.is_finite() {
            slope.clamp(-MAX_SLOPE, MAX_SLOPE)
        } else {
            0.0
        };
        before = here;
    }
}

/// `v` scaled to unit length, or None for a zero or non-finite one. Scaling by the largest
/// component first keeps huge and tiny (but finite) vectors from over- or underflowing.
pub(super) fn unit(v: Vec3) -> Option<Vec3> {
    let length2 = v.length_squared();
    if length2 > 1e-30 && length2 < 1e30 {
        return Some(v * length2.sqrt().recip());
    }
    let largest = v.abs().max_element();
    if largest > 0.0 && largest.is_finite() {
        (v / largest).try_normalize()
    } else {
        None
    }
}

fn finite_or_zero(v: Vec3) -> Vec3 {
    if v.is_finite() { v } else { Vec3::ZERO }
}

/// The bisector of an incoming and an outgoing direction: the plane of a straight tube's joint.
pub(super) fn mitre(incoming: Option<Vec3>, outgoing: Option<Vec3>) -> Option<Vec3> {
    match (incoming, outgoing) {
        (Some(a), Some(b)) => unit(a + b).or(Some(b)),
        (a, b) => a.or(b),
    }
}

/// `travel`, turned towards `away` where the two are more than 45° apart (either may be
/// missing: a zero velocity, or no distinct neighbour).
fn steer(travel: Option<Vec3>, away: Option<Vec3>) -> Option<Vec3> {
    match (travel, away) {
        (Some(t), Some(a)) => {
            let c = t.dot(a);
            if c >= MAX_CAP_TURN_COS {
                Some(t)
            } else {
                let turned = unit(t - a * c).map_or(a, |perp| {
                    a * MAX_CAP_TURN_COS + perp * (1.0 - MAX_CAP_TURN_COS * MAX_CAP_TURN_COS).sqrt()
                });
                Some(turned)
            }
        }
        (t, a) => t.or(a),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use core::f64::consts::PI;
    use glam::Quat;
    use rand::{Rng, SeedableRng};
    use rand_pcg::Pcg64Mcg;

    fn point(position: Vec3, velocity: Vec3, volume: f64) -> StreamPoint {
        StreamPoint {
            position,
            velocity,
            volume,
            flux: 0.0,
            emitted: 0.0,
            color: Vec4::new(0.5, 0.7, 1.0, 0.5),
        }
    }

    /// A straight stream falling along -Y, `n` key particles `gap` apart.
    fn column(n: usize, top: Vec3, gap: f32, velocity: Vec3, volume: f64) -> Vec<StreamPoint> {
        let along = unit(velocity).unwrap_or(Vec3::NEG_Y);
        (0..n)
            .map(|i| point(top + along * gap * (n - 1 - i) as f32, velocity, volume))
            .collect()
    }

    fn total(points: &[StreamPoint]) -> f64 {
        points.iter().map(|p| radius::volume(p.volume)).sum()
    }

    /// What every envelope must be: closed, outward (or empty of volume), finite, unit normals,
    /// and counts that agree.
    fn assert_sound(mesh: &MeshBuffers, what: &str) {
        assert!(mesh.is_closed(), "{what}: not closed");
        assert_eq!(mesh.positions.len(), mesh.normals.len(), "{what}");
        assert_eq!(mesh.positions.len(), mesh.colors.len(), "{what}");
        for (p, n) in mesh.positions.iter().zip(&mesh.normals) {
            assert!(p.is_finite(), "{what}: position {p}");
            assert!(n.is_finite(), "{what}: normal {n}");
            assert!(
                (n.length() - 1.0).abs() < 1e-4,
                "{what}: normal {n} not unit"
            );
        }
    }

    #[test]
    fn random_segments_are_closed_outward_and_finite() {
        let mut rng = Pcg64Mcg::seed_from_u64(7);
        let (mut worst_low, mut worst_high) = (f64::INFINITY, 0.0_f64);
        let (mut continuous_low, mut continuous_high) = (f64::INFINITY, 0.0_f64);
        for case in 0..200 {
            let n = rng.random_range(1..=60);
            let mut position = Vec3::new(
                rng.random_range(-1.0..1.0),
                rng.random_range(0.0..2.0),
                rng.random_range(-1.0..1.0),
            );
            let mut heading = Vec3::NEG_Y;
            let wiggle = rng.random_range(0.0..1.5_f32);
            let points: Vec<StreamPoint> = (0..n)
                .map(|_| {
                    let kick = Vec3::new(
                        rng.random_range(-1.0..1.0),
                        rng.random_range(-1.0..1.0),
                        rng.random_range(-1.0..1.0),
                    );
                    heading = (heading + kick * wiggle).try_normalize().unwrap_or(Vec3::Y);
                    position += heading * rng.random_range(0.0..0.05);
                    let velocity = Vec3::new(
                        rng.random_range(-3.0..3.0),
                        rng.random_range(-3.0..3.0),
                        rng.random_range(-3.0..3.0),
                    );
                    StreamPoint {
                        position,
                        velocity,
                        volume: 10f64.powf(rng.random_range(-10.0..-5.0)),
                        flux: 0.0,
                        emitted: 0.0,
                        color: Vec4::new(
                            rng.random_range(0.0..1.0),
                            rng.random_range(0.0..1.0),
                            rng.random_range(0.0..1.0),
                            1.0,
                        ),
                    }
                })
                .collect();
            let outlet = rng.random_bool(0.5).then(|| Outlet {
                sheet: None,
                position: position + heading * rng.random_range(0.0..0.03),
                velocity: -heading * rng.random_range(0.0..2.0),
                radius: rng.random_range(1e-4..5e-3),
            });
            let params = EnvelopeParams {
                sides: rng.random_range(3..=24),
                rings_between: if rng.random_bool(0.5) {
                    0
                } else {
                    rng.random_range(1..=6)
                },
                cap_rings: rng.random_range(0..=4),
                adaptive: rng.random_bool(0.5),
            };
            let mesh = segment_envelope(&points, outlet.as_ref(), &params);
            let what = format!(
                "case {case}: n {n}, outlet {}, {params:?}",
                outlet.is_some()
            );
            assert_sound(&mesh, &what);
            let volume = mesh.enclosed_volume();
            assert!(volume > 0.0, "{what}: volume {volume}");
            if outlet.is_none() {
                let ratio = volume / total(&points);
                worst_low = worst_low.min(ratio);
                worst_high = worst_high.max(ratio);
            }
            // The same points with fluxes and emission times (mostly increasing from the head,
            // sometimes equal or going back): continuity radius and Hermite spans.
            let mut emitted = 0.0;
            let continuous: Vec<StreamPoint> = points
                .iter()
                .rev()
                .map(|p| {
                    emitted -= match rng.random_range(0..10) {
                        0 => 0.0,
                        1 => -0.01,
                        _ => rng.random_range(0.0..0.05),
                    };
                    StreamPoint {
                        flux: 10f64.powf(rng.random_range(-7.0..-4.0)),
                        emitted,
                        ..*p
                    }
                })
                .rev()
                .collect();
            let mesh = segment_envelope(&continuous, outlet.as_ref(), &params);
            assert_sound(&mesh, &format!("{what}, continuous"));
            let volume = mesh.enclosed_volume();
            assert!(volume > 0.0, "{what}, continuous: volume {volume}");
            if outlet.is_none() && n > 1 {
                let ratio = volume / total(&continuous);
                continuous_low = continuous_low.min(ratio);
                continuous_high = continuous_high.max(ratio);
            }
        }
        eprintln!(
            "random segments without outlet: enclosed / key volume in [{worst_low:.3}, {worst_high:.3}]; with fluxes in [{continuous_low:.3}, {continuous_high:.3}]"
        );
    }

    #[test]
    fn a_lone_key_particle_is_a_round_drop_of_its_volume() {
        let v = 1e-6;
        let drop = [point(
            Vec3::new(0.2, 0.5, 0.0),
            Vec3::new(0.3, -1.0, 0.0),
            v,
        )];
        let mesh = segment_envelope(&drop, None, &EnvelopeParams::default());
        assert_sound(&mesh, "drop");
        let got = mesh.enclosed_volume();
        eprintln!("drop: enclosed / V = {:.5}", got / v);
        assert!((got / v - 1.0).abs() < 0.03, "{got} vs {v}");
        // Round: every vertex within 10 % of the sphere radius from the centre.
        let r = (3.0 * v / (4.0 * PI)).cbrt() as f32;
        let (lo, hi) = mesh
            .positions
            .iter()
            .fold((f32::MAX, 0.0_f32), |(lo, hi), p| {
                let d = p.distance(drop[0].position) / r;
                (lo.min(d), hi.max(d))
            });
        eprintln!("drop: vertex distance / r in [{lo:.3}, {hi:.3}]");
        assert!(lo > 0.9 && hi < 1.1, "[{lo}, {hi}]");
    }

    #[test]
    fn degenerate_segments_stay_closed_and_finite() {
        let v = 1e-6;
        let down = Vec3::NEG_Y;
        let p0 = Vec3::new(0.0, 1.0, 0.0);
        let mut coincident_pairs = column(8, p0, 0.02, down, v);
        coincident_pairs[3].position = coincident_pairs[4].position;
        coincident_pairs[6].position = coincident_pairs[7].position;
        let mut nan = column(6, p0, 0.02, down, v);
        nan[2].position.x = f32::NAN;
        nan[3].velocity = Vec3::INFINITY;
        let cases: Vec<(&str, Vec<StreamPoint>, f64)> = vec![
            ("all coincident", vec![point(p0, down, v); 6], 0.0),
            ("coincident pairs", coincident_pairs, 0.05),
            ("straight up", column(10, p0, 0.02, Vec3::Y, v), 0.05),
            ("straight down", column(10, p0, 0.02, down, v), 0.05),
            ("zero velocity", column(10, p0, 0.02, Vec3::ZERO, v), 0.05),
            ("zero volume", column(10, p0, 0.02, down, 0.0), 0.0),
            ("1e-15 m³", column(10, p0, 0.02, down, 1e-15), 0.0),
            (
                "negative and NaN volume",
                {
                    let mut c = column(4, p0, 0.02, down, -1.0);
                    c[1].volume = f64::NAN;
                    c
                },
                0.0,
            ),
            ("non-finite inputs", nan, 0.0),
            // f32 spacing at 1e6 m is 6 cm: a 5.6 m radius keeps the volume to about 1 %.
            (
                "1e6 m away",
                column(10, Vec3::splat(1e6), 10.0, down, 1e3),
                0.05,
            ),
            (
                "1e6 m away, tiny",
                column(10, Vec3::splat(1e6), 0.02, down, v),
                0.0,
            ),
            ("huge volumes", column(5, p0, 0.02, down, 1e12), 0.0),
            ("zero-volume drop", vec![point(p0, Vec3::ZERO, 0.0)], 0.0),
        ];
        for params in [
            EnvelopeParams::default(),
            EnvelopeParams {
                rings_between: 0,
                cap_rings: 0,
                sides: 3,
                adaptive: false,
            },
        ] {
            for (name, points, tolerance) in &cases {
                let what = format!("{name}, {params:?}");
                let mouth = Outlet {
                    sheet: None,
                    position: points.last().map_or(p0, |p| p.position) + Vec3::Y * 0.01,
                    velocity: down,
                    radius: 3e-3,
                };
                for outlet in [None, Some(mouth)] {
                    let mesh = segment_envelope(points, outlet.as_ref(), &params);
                    assert_sound(&mesh, &what);
                    assert!(
                        mesh.enclosed_volume() >= 0.0,
                        "{what}: {}",
                        mesh.enclosed_volume()
                    );
                }
                let mesh = segment_envelope(points, None, &params);
                if *tolerance > 0.0 {
                    let ratio = mesh.enclosed_volume() / total(points);
                    eprintln!("{what}: enclosed / key volume {ratio:.4}");
                    assert!((ratio - 1.0).abs() < *tolerance, "{what}: ratio {ratio}");
                }
            }
        }
        assert!(segment_envelope(&[], None, &EnvelopeParams::default()).is_empty());
    }

    #[test]
    fn helix_frames_do_not_twist() {
        // Two turns of a helix of radius 5 cm dropping 10 cm a turn, 40 key particles.
        let points: Vec<StreamPoint> = (0..40)
            .map(|i| {
                let a = i as f32 / 40.0 * 2.0 * TAU;
                let p = Vec3::new(0.05 * a.cos(), -0.1 * a / TAU, 0.05 * a.sin());
                let v = Vec3::new(-0.05 * a.sin(), -0.1 / TAU, 0.05 * a.cos());
                // Head first: the head is the far end, moving on along the helix.
                point(p, v, 2e-7)
            })
            .rev()
            .map(|mut p| {
                p.velocity = -p.velocity;
                p
            })
            .collect();
        for rings_between in [0, 4] {
            let params = EnvelopeParams {
                rings_between,
                ..EnvelopeParams::default()
            };
            let shape = Shape::new(&params);
            let skeleton = Skeleton::new(&points, None, &shape).expect("finite points");
            let mut worst = 0.0_f32;
            for (r, w) in skeleton
                .rings
                .windows(2)
                .zip(skeleton.references.windows(2))
            {
                // The least rotation that carries one tangent onto the next carries the frame
                // with no spin; what is left between it and the next frame is twist.
                let carried = Quat::from_rotation_arc(r[0].tangent, r[1].tangent) * w[0];
                let twist = carried
                    .cross(w[1])
                    .dot(r[1].tangent)
                    .atan2(carried.dot(w[1]));
                worst = worst.max(twist.abs());
            }
            eprintln!(
                "helix, {rings_between} rings between: largest twist per ring {:.4}°",
                worst.to_degrees()
            );
            assert!(worst.to_degrees() < 0.5, "{}°", worst.to_degrees());
            let mut mesh = MeshBuffers::default();
            skeleton.append_to(&mut mesh, &shape);
            assert_sound(&mesh, "helix");
            let ratio = mesh.enclosed_volume() / total(&points);
            eprintln!("helix, {rings_between} rings between: enclosed / key volume {ratio:.4}");
        }
    }

    /// A tap's stream sideways at 0.5 m/s, 30 mL/s: key particles that left 0.3, 0.2, 0.1 and 0 s
    /// ago, each with the flux and emission time a world gives it (now is 1 s).
    fn sideways_stream() -> Vec<StreamPoint> {
        let (v0, g, q) = (Vec3::new(0.5, 0.0, 0.0), Vec3::new(0.0, -9.81, 0.0), 30e-6);
        (0..4)
            .rev()
            .map(|i| {
                let t = 0.1 * i as f32;
                StreamPoint {
                    flux: q,
                    emitted: 1.0 - f64::from(t),
                    volume: if i == 0 { 0.0 } else { q * 0.1 },
                    ..point(v0 * t + 0.5 * g * t * t, v0 + g * t, 0.0)
                }
            })
            .collect()
    }

    #[test]
    fn stretches_over_emission_time_follow_the_parabola_else_catmull_rom() {
        let params = EnvelopeParams::default();
        let shape = Shape::new(&params);
        let centres = |points: &[StreamPoint]| {
            let skeleton = Skeleton::new(points, None, &shape).expect("finite points");
            let tube = &skeleton.rings[shape.cap.len()..skeleton.rings.len() - shape.cap.len()];
            let origin = skeleton.origin;
            tube.iter().map(|r| r.centre + origin).collect::<Vec<_>>()
        };
        let points = sideways_stream();
        let step = params.rings_between as usize + 1;
        // Every ring on the parabola, at equal steps of emission time.
        for (i, c) in centres(&points).iter().enumerate() {
            let t = 0.3 - 0.1 * i as f32 / step as f32;
            let want = Vec3::new(0.5 * t, -0.5 * 9.81 * t * t, 0.0);
            assert!(c.distance(want) < 1e-6, "ring {i}: {c} vs {want}");
        }
        // Emission times that do not increase, or tangents that would fold the span back, give
        // the centripetal Catmull-Rom curve of the same positions (inner spans compared: the end
        // spans lean on the caps' control points, which follow the radius).
        let lumped: Vec<StreamPoint> = points
            .iter()
            .map(|p| StreamPoint { flux: 0.0, ..*p })
            .collect();
        let mut same_time = points.clone();
        for p in &mut same_time {
            p.emitted = 1.0;
        }
        let mut folded = points.clone();
        for p in &mut folded {
            p.velocity *= 10.0;
        }
        let want = centres(&lumped);
        for case in [same_time, folded] {
            let got = centres(&case);
            for i in step..2 * step {
                assert!(got[i].distance(want[i]) < 1e-6, "ring {i}");
            }
        }
    }

    #[test]
    fn a_continuous_stream_holds_its_volume_with_or_without_its_outlet() {
        let points = sideways_stream();
        let outlet = Outlet {
            sheet: None,
            position: points[3].position,
            velocity: points[3].velocity,
            radius: (30e-6 / (PI * 0.5)).sqrt() as f32,
        };
        for params in [
            EnvelopeParams::default(),
            EnvelopeParams {
                sides: 5,
                rings_between: 0,
                cap_rings: 0,
                adaptive: false,
            },
        ] {
            for outlet in [None, Some(&outlet)] {
                let mesh = segment_envelope(&points, outlet, &params);
                let what = format!("{params:?}, outlet {}", outlet.is_some());
                assert_sound(&mesh, &what);
                let ratio = mesh.enclosed_volume() / total(&points);
                eprintln!("sideways stream, {what}: enclosed / key volume {ratio:.6}");
                assert!((ratio - 1.0).abs() < 0.005, "{what}: {ratio}");
            }
        }
    }

    /// Each vertex of `from` (made from `skeleton` by `shape`) to the surface of `to`, over
    /// the local radius (its ring's; in a cap, the cap's equator's): the largest.
    fn farthest_over_radius(
        from: &MeshBuffers,
        (skeleton, shape): (&Skeleton, &Shape),
        to: &MeshBuffers,
    ) -> f32 {
        use parry3d::query::PointQuery;
        let surface = parry3d::shape::TriMesh::new(to.positions.clone(), to.indices.clone())
            .expect("a mesh parry takes");
        let (caps, rings) = (shape.cap.len(), skeleton.rings.len());
        let radius = |i: usize| {
            let ring = ((i - 1) / shape.sides()).clamp(caps, rings - 1 - caps);
            skeleton.rings[ring].radius
        };
        (1..from.positions.len() - 1)
            .map(|i| {
                let p = from.positions[i];
                let on = surface.project_local_point(p, false).point;
                p.distance(on) / radius(i)
            })
            .fold(0.0, f32::max)
    }

    #[test]
    fn adaptive_rings_stay_within_their_tolerance_of_every_ring() {
        // The reference is the tube with all `rings_between` rings on every stretch, which the
        // adaptive mesher does not build; the distance is measured both ways, vertex to
        // surface, over the tube's local radius.
        let bench: Vec<StreamPoint> = (0..50)
            .rev()
            .map(|i| {
                let tau = i as f32 / 60.0;
                StreamPoint {
                    flux: 30e-6,
                    emitted: -f64::from(tau),
                    ..point(
                        Vec3::new(0.5 * tau, 1.0 - 0.5 * 9.81 * tau * tau, 0.0),
                        Vec3::new(0.5, -9.81 * tau, 0.0),
                        30e-6 / 60.0,
                    )
                }
            })
            .collect();
        let lumped: Vec<StreamPoint> = bench
            .iter()
            .map(|p| StreamPoint { flux: 0.0, ..*p })
            .collect();
        let helix: Vec<StreamPoint> = (0..40)
            .map(|i| {
                let a = i as f32 / 40.0 * 2.0 * TAU;
                let p = Vec3::new(0.05 * a.cos(), -0.1 * a / TAU, 0.05 * a.sin());
                point(
                    p,
                    Vec3::new(0.05 * a.sin(), 0.1 / TAU, -0.05 * a.cos()),
                    2e-7,
                )
            })
            .rev()
            .collect();
        for (name, points) in [
            ("bench stream", &bench),
            ("lumped", &lumped),
            ("sideways", &sideways_stream()),
            ("helix", &helix),
        ] {
            let dense = EnvelopeParams {
                adaptive: false,
                ..EnvelopeParams::default()
            };
            let adaptive = EnvelopeParams::default();
            let (dense_shape, shape) = (Shape::new(&dense), Shape::new(&adaptive));
            let reference = Skeleton::new(points, None, &dense_shape).expect("finite");
            let drawn = Skeleton::new(points, None, &shape).expect("finite");
            let (mut a, mut b) = (MeshBuffers::default(), MeshBuffers::default());
            reference.append_to(&mut a, &dense_shape);
            drawn.append_to(&mut b, &shape);
            assert_sound(&b, name);
            let out = farthest_over_radius(&b, (&drawn, &shape), &a);
            let back = farthest_over_radius(&a, (&reference, &dense_shape), &b);
            let ratio = b.enclosed_volume() / a.enclosed_volume();
            eprintln!(
                "{name}: {} of {} vertices; farthest off the every-ring surface {out:.4} r, of it from the adaptive one {back:.4} r; volume ratio {ratio:.6}",
                b.positions.len(),
                a.positions.len()
            );
            assert!(b.positions.len() <= a.positions.len(), "{name}");
            assert!(
                out.max(back) <= super::super::ADAPTIVE_TOLERANCE,
                "{name}: {out}, {back}"
            );
            assert!((ratio - 1.0).abs() < 0.005, "{name}: {ratio}");
        }
    }

    #[test]
    fn colours_are_interpolated_between_key_particles() {
        let mut points = column(2, Vec3::Y, 0.1, Vec3::NEG_Y, 1e-6);
        points[0].color = Vec4::new(1.0, 0.0, 0.0, 1.0);
        points[1].color = Vec4::new(0.0, 0.0, 1.0, 1.0);
        let every_ring = EnvelopeParams {
            adaptive: false,
            ..EnvelopeParams::default()
        };
        let mesh = segment_envelope(&points, None, &every_ring);
        let blended = mesh
            .colors
            .iter()
            .filter(|c| c.x > 0.1 && c.z > 0.1)
            .count();
        assert!(blended >= 12 * 4, "rings between the two carry the blend");
        assert_eq!(mesh.colors[0], points[0].color, "head pole");
        assert_eq!(
            *mesh.colors.last().expect("vertices"),
            points[1].color,
            "tail pole"
        );
    }

    #[test]
    fn outlet_end_is_a_flat_disc_of_the_outlet_radius() {
        let points = column(5, Vec3::new(0.0, 0.9, 0.0), 0.02, Vec3::NEG_Y, 1e-6);
        let outlet = Outlet {
            sheet: None,
            position: Vec3::new(0.0, 0.91, 0.0),
            velocity: Vec3::new(0.0, -0.5, 0.0),
            radius: 4e-3,
        };
        let params = EnvelopeParams::default();
        let mesh = segment_envelope(&points, Some(&outlet), &params);
        assert_sound(&mesh, "outlet");
        let centre = *mesh.positions.last().expect("vertices");
        assert!(centre.distance(outlet.position) < 1e-6);
        assert!(mesh.normals.last().expect("vertices").dot(Vec3::Y) > 0.999);
        let rim = &mesh.positions[mesh.positions.len() - 13..mesh.positions.len() - 1];
        let scale = Shape::new(&params).polygon_scale;
        for p in rim {
            assert!((p.y - outlet.position.y).abs() < 1e-6, "flat");
            assert!((p.distance(outlet.position) - outlet.radius * scale).abs() < 1e-6);
        }
        let ratio = mesh.enclosed_volume() / total(&points);
        eprintln!("column hanging from an outlet: enclosed / key volume {ratio:.4}");
        assert!((ratio - 1.0).abs() < 0.05, "{ratio}");
    }
}
