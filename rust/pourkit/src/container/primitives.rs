//! Ready-made cavities: cup, beaker, cone and box, plus a closed sphere for tests.
//!
//! All are in the container frame: bottom at y = 0, opening at the top, axis along +Y, triangles
//! outward. A round cavity's N-gon is scaled to the circle's area (its circumradius is
//! `r·√(2π / (N sin(2π/N)))`), so it holds the round container's volume for any N: a cup holds
//! exactly π r² h. Ring vertex `k` sits at angle `2πk/N` counter-clockwise from +X seen from
//! above, at `(R cos φ, y, −R sin φ)`.

use std::f64::consts::{PI, TAU};

use glam::Vec3;

use super::cavity::{Cavity, Opening, Solid};
use crate::error::{self, PourError};
use crate::limits::{self, BOTTOM_RADIUS, SIZE};

/// Half-width of a beaker's spout, radians: the rim dips over ±20° around +X.
const SPOUT_HALF_WIDTH: f64 = 20.0 * std::f64::consts::PI / 180.0;
/// A cone's bottom ring with edges under this fraction of its size is a point.
const POINT: f64 = 1e-9;

/// A size of a ready-made shape, m, in [`limits::SIZE`].
fn size(argument: &'static str, value: f32) -> Result<(), PourError> {
    SIZE.check32_as(argument, value).map(|_| ())
}

/// The factor that gives a regular N-gon the area of its circle.
fn area_scale(segments: u32) -> f64 {
    let n = f64::from(segments);
    (TAU / (n * (TAU / n).sin())).sqrt()
}

/// Vertices of a ring of `segments` points at height `y(k)`, radius `radius` (already scaled).
fn ring(radius: f64, segments: u32, y: impl Fn(u32) -> f32) -> impl Iterator<Item = Vec3> {
    (0..segments).map(move |k| {
        let phi = TAU * f64::from(k) / f64::from(segments);
        Vec3::new(
            (radius * phi.cos()) as f32,
            y(k),
            (-radius * phi.sin()) as f32,
        )
    })
}

/// A closed tube: bottom centre (or apex), bottom ring, top ring, top centre, in that order;
/// triangles bottom fan, side quads, top fan (the last `segments`), so `4N` triangles (`2N`
/// with an apex).
fn tube(
    bottom_radius: f64,
    top_radius: f64,
    segments: u32,
    top: impl Fn(u32) -> f32,
    height: f32,
) -> (Vec<Vec3>, Vec<[u32; 3]>) {
    let n = segments;
    let mut vertices = Vec::with_capacity(2 * n as usize + 2);
    let mut triangles = Vec::with_capacity(4 * n as usize);
    let next = |k: u32| (k + 1) % n;
    let apex = bottom_radius == 0.0;
    vertices.push(Vec3::ZERO);
    // Index of bottom ring vertex k (the apex for a cone).
    let bottom = |k: u32| if apex { 0 } else { 1 + k };
    if !apex {
        vertices.extend(ring(bottom_radius, n, |_| 0.0));
    }
    let first_top = vertices.len() as u32;
    vertices.extend(ring(top_radius, n, top));
    let top_centre = vertices.len() as u32;
    vertices.push(Vec3::new(0.0, height, 0.0));
    let top_ring = |k: u32| first_top + k;
    if !apex {
        for k in 0..n {
            triangles.push([0, bottom(next(k)), bottom(k)]);
        }
    }
    for k in 0..n {
        if !apex {
            triangles.push([bottom(k), bottom(next(k)), top_ring(next(k))]);
        }
        triangles.push([bottom(k), top_ring(next(k)), top_ring(k)]);
    }
    for k in 0..n {
        triangles.push([top_centre, top_ring(k), top_ring(next(k))]);
    }
    (vertices, triangles)
}

impl Cavity {
    /// A cylindrical cup of radius `radius` and height `height`, m, as an N-gon of `segments`
    /// sides scaled to the circle's area, so it holds exactly π r² h. Its opening is the top
    /// face; `4·segments` triangles.
    ///
    /// # Errors
    /// `radius`, `height` not finite or outside [`limits::SIZE`], `[1e-4, 10]` m; `segments`
    /// outside `[3, 65536]`.
    ///
    /// ```
    /// let cup = pourkit::Cavity::cup(0.04, 0.1, 64)?;
    /// assert_eq!(cup.solid().triangles().len(), 256);
    /// assert!((cup.volume() - std::f64::consts::PI * 0.04f64.powi(2) * 0.1).abs() < 1e-9);
    /// # Ok::<(), pourkit::PourError>(())
    /// ```
    pub fn cup(radius: f32, height: f32, segments: u32) -> Result<Self, PourError> {
        size("radius", radius)?;
        size("height", height)?;
        limits::SEGMENTS.check_count(segments)?;
        let r = f64::from(radius) * area_scale(segments);
        let (vertices, triangles) = tube(r, r, segments, |_| height, height);
        Self::from_mesh(vertices, triangles, Opening::Top)
    }

    /// A beaker: a cup whose rim dips by `spout_depth`, m, in a V 40° wide centred on +X (the
    /// spout), so it pours there first. The opening is the fan from the centre of the top
    /// (at `height`) to the rim, which is not flat. `4·segments` triangles.
    ///
    /// # Errors
    /// As [`cup`](Self::cup); `spout_depth` not finite, negative, or not below `height`
    /// (reported as outside `[0, height]`).
    ///
    /// ```
    /// use pourkit::glam::Vec3;
    /// let beaker = pourkit::Cavity::beaker(0.04, 0.1, 0.01, 64)?;
    /// let (capacity, offset) = beaker.capacity(Vec3::Y);
    /// assert!((offset - 0.09).abs() < 1e-6 && capacity < beaker.volume());
    /// # Ok::<(), pourkit::PourError>(())
    /// ```
    pub fn beaker(
        radius: f32,
        height: f32,
        spout_depth: f32,
        segments: u32,
    ) -> Result<Self, PourError> {
        size("radius", radius)?;
        size("height", height)?;
        let depth = error::finite("spout_depth", f64::from(spout_depth))?;
        if !(0.0..f64::from(height)).contains(&depth) {
            return Err(PourError::OutOfRange {
                argument: "spout_depth",
                value: depth,
                min: 0.0,
                max: f64::from(height),
            });
        }
        limits::SEGMENTS.check_count(segments)?;
        let r = f64::from(radius) * area_scale(segments);
        let rim = |k: u32| {
            let phi = TAU * f64::from(k) / f64::from(segments);
            let from_spout = phi.min(TAU - phi);
            let dip = (1.0 - from_spout / SPOUT_HALF_WIDTH).max(0.0);
            (f64::from(height) - depth * dip) as f32
        };
        let (vertices, triangles) = tube(r, r, segments, rim, height);
        let fan = (3 * segments..4 * segments).collect();
        Self::from_mesh(vertices, triangles, Opening::Faces(fan))
    }

    /// A truncated cone from `bottom_radius` at y = 0 to `top_radius` at `height`, m: a flask
    /// when the top is narrower, a cone with its point at the bottom when `bottom_radius` is 0.
    /// The radii are area-scaled as for [`cup`](Self::cup), so it holds the round frustum's
    /// π h (r₀² + r₀r₁ + r₁²)/3. `4·segments` triangles (`2·segments` with a point). A bottom
    /// radius whose ring edges would be under 1e-9 of the larger of `top_radius` and `height`
    /// (about 1e-9 m for a 10 cm cone of 64 segments) is taken as 0.
    ///
    /// # Errors
    /// `bottom_radius` not finite or negative; `top_radius` (the opening) and `height` not
    /// finite or outside `[1e-4, 10]` m (`bottom_radius` in `[0, 10]`); `segments` outside
    /// `[3, 65536]`.
    pub fn cone(
        bottom_radius: f32,
        top_radius: f32,
        height: f32,
        segments: u32,
    ) -> Result<Self, PourError> {
        BOTTOM_RADIUS.check32(bottom_radius)?;
        size("top_radius", top_radius)?;
        size("height", height)?;
        limits::SEGMENTS.check_count(segments)?;
        let scale = area_scale(segments);
        let mut bottom = f64::from(bottom_radius) * scale;
        // A bottom ring whose edges are this small beside the cone's size would make side
        // triangles of no area (refused by `Solid::from_mesh`): it is a point.
        let edge = 2.0 * bottom * (PI / f64::from(segments)).sin();
        if edge < POINT * f64::from(top_radius.max(height)) {
            bottom = 0.0;
        }
        let (vertices, triangles) = tube(
            bottom,
            f64::from(top_radius) * scale,
            segments,
            |_| height,
            height,
        );
        Self::from_mesh(vertices, triangles, Opening::Top)
    }

    /// A box `size`, m: x and z centred on 0, y from 0 to `size.y`, open on top (its two top
    /// triangles). 12 triangles.
    ///
    /// # Errors
    /// A component of `size` not finite or outside `[1e-4, 10]` m.
    pub fn cuboid(size: Vec3) -> Result<Self, PourError> {
        for c in size.to_array() {
            self::size("size", c)?;
        }
        let half = Vec3::new(0.5 * size.x, 0.0, 0.5 * size.z);
        let vertices: Vec<Vec3> = (0..8)
            .map(|i| {
                Vec3::new(
                    if i & 1 == 0 { -half.x } else { half.x },
                    if i & 2 == 0 { 0.0 } else { size.y },
                    if i & 4 == 0 { -half.z } else { half.z },
                )
            })
            .collect();
        // Each face's corners go around it; a triangle is turned outward by the side of the
        // box's centre it faces (the box is convex).
        let centre = Vec3::new(0.0, 0.5 * size.y, 0.0);
        let mut triangles = Vec::with_capacity(12);
        for axis in 0..3u32 {
            let (u, v) = (1 << ((axis + 1) % 3), 1 << ((axis + 2) % 3));
            for side in [0, 1 << axis] {
                let quad = [side, side | u, side | u | v, side | v];
                for tri in [[quad[0], quad[1], quad[2]], [quad[0], quad[2], quad[3]]] {
                    let [a, b, c] = tri.map(|i| vertices[i as usize]);
                    let outward = (b - a).cross(c - a).dot(a - centre) > 0.0;
                    triangles.push(if outward {
                        tri
                    } else {
                        [tri[0], tri[2], tri[1]]
                    });
                }
            }
        }
        Self::from_mesh(vertices, triangles, Opening::Top)
    }
}

impl Solid {
    /// A closed UV sphere of radius `radius`, m, centred on the origin, with its vertices on
    /// the sphere: `rings` latitude bands between the poles on ±Y, `segments` longitudes.
    /// For tests of level from volume; `2·segments·(rings − 1)` triangles.
    ///
    /// # Errors
    /// `radius` not finite or outside `[1e-4, 10]` m; `rings` outside `[2, 65536]`; `segments`
    /// outside `[3, 65536]`; `TooLarge` past [`limits::MAX_MESH_VERTICES`] vertices.
    pub fn sphere(radius: f32, rings: u32, segments: u32) -> Result<Self, PourError> {
        size("radius", radius)?;
        limits::RINGS.check_count(rings)?;
        limits::SEGMENTS.check_count(segments)?;
        let vertices = u64::from(rings - 1) * u64::from(segments) + 2;
        limits::mesh_vertices("vertices of Solid::sphere", vertices)?;
        let r = f64::from(radius);
        let n = segments;
        let mut vertices = vec![Vec3::new(0.0, radius, 0.0)];
        for i in 1..rings {
            let theta = std::f64::consts::PI * f64::from(i) / f64::from(rings);
            let y = (r * theta.cos()) as f32;
            vertices.extend(ring(r * theta.sin(), n, |_| y));
        }
        let south = vertices.len() as u32;
        vertices.push(Vec3::new(0.0, -radius, 0.0));
        let at = |i: u32, k: u32| 1 + (i - 1) * n + k % n; // ring i (1-based), vertex k
        let mut triangles = Vec::with_capacity(2 * (n * (rings - 1)) as usize);
        for k in 0..n {
            triangles.push([0, at(1, k), at(1, k + 1)]);
        }
        for i in 1..rings - 1 {
            let (upper, lower) = (i, i + 1);
            for k in 0..n {
                triangles.push([at(lower, k), at(lower, k + 1), at(upper, k + 1)]);
                triangles.push([at(lower, k), at(upper, k + 1), at(upper, k)]);
            }
        }
        for k in 0..n {
            triangles.push([south, at(rings - 1, k + 1), at(rings - 1, k)]);
        }
        Self::from_mesh(vertices, triangles)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn volumes_are_exact_for_any_segment_count() {
        for segments in [3, 4, 7, 64, 257] {
            let cup = Cavity::cup(0.04, 0.1, segments).expect("valid cup");
            let want = PI * 0.04f64.powi(2) * f64::from(0.1f32);
            assert!((cup.volume() - want).abs() < 1e-6 * want, "cup {segments}");
            assert_eq!(cup.solid().triangles().len(), 4 * segments as usize);

            let cone = Cavity::cone(0.05, 0.02, 0.12, segments).expect("valid frustum");
            let (a, b, h) = (0.05f64, 0.02f64, f64::from(0.12f32));
            let want = PI * h / 3.0 * (a * a + a * b + b * b);
            assert!(
                (cone.volume() - want).abs() < 1e-6 * want,
                "frustum {segments}"
            );

            let point = Cavity::cone(0.0, 0.03, 0.08, segments).expect("valid cone");
            let want = PI * 0.03f64.powi(2) * f64::from(0.08f32) / 3.0;
            assert!(
                (point.volume() - want).abs() < 1e-6 * want,
                "cone {segments}"
            );
            assert_eq!(point.solid().triangles().len(), 2 * segments as usize);

            let beaker = Cavity::beaker(0.04, 0.1, 0.02, segments).expect("valid beaker");
            assert_eq!(beaker.rim().len(), segments as usize);
            assert!(beaker.volume() < cup.volume());
        }
        let cuboid = Cavity::cuboid(Vec3::new(0.1, 0.2, 0.3)).expect("valid box");
        assert!((cuboid.volume() - 0.006).abs() < 1e-9);
        assert_eq!(cuboid.rim().len(), 4);
        assert!(cuboid.rim().iter().all(|p| p.y == 0.2f32));
        let sphere = Solid::sphere(1.0, 64, 128).expect("valid sphere");
        assert!((sphere.volume() - 4.0 / 3.0 * PI).abs() < 2e-3 * 4.0);
        assert_eq!(sphere.triangles().len(), 2 * 128 * 63);
    }

    #[test]
    fn every_triangle_faces_outward() {
        // Outward: each triangle's normal points away from the axis point at its height
        // (all these shapes are convex).
        let meshes = [
            Cavity::cup(0.04, 0.1, 9).expect("cup").solid().clone(),
            Cavity::beaker(0.04, 0.1, 0.03, 9)
                .expect("beaker")
                .solid()
                .clone(),
            Cavity::cone(0.0, 0.03, 0.08, 9)
                .expect("cone")
                .solid()
                .clone(),
            Cavity::cone(0.05, 0.02, 0.12, 9)
                .expect("frustum")
                .solid()
                .clone(),
            Cavity::cuboid(Vec3::new(0.1, 0.2, 0.3))
                .expect("box")
                .solid()
                .clone(),
            Solid::sphere(1.0, 5, 7).expect("sphere"),
        ];
        for solid in meshes {
            let v = solid.vertices();
            let (low, high) = solid.extent(Vec3::Y);
            let middle = Vec3::new(0.0, (0.5 * (low + high)) as f32, 0.0);
            for t in solid.triangles() {
                let [a, b, c] = t.map(|i| v[i as usize]);
                let centroid = (a + b + c) / 3.0;
                assert!((b - a).cross(c - a).dot(centroid - middle) > 0.0, "{t:?}");
            }
        }
    }

    #[test]
    fn bad_sizes_are_refused_by_name() {
        let name = |e: PourError| match e {
            PourError::NotFinite { argument, .. }
            | PourError::NotPositive { argument, .. }
            | PourError::Negative { argument, .. }
            | PourError::OutOfRange { argument, .. } => argument,
            other => panic!("unexpected {other:?}"),
        };
        let err = |r: Result<Cavity, PourError>| name(r.expect_err("refused"));
        assert_eq!(err(Cavity::cup(0.0, 0.1, 8)), "radius");
        assert_eq!(err(Cavity::cup(f32::NAN, 0.1, 8)), "radius");
        assert_eq!(err(Cavity::cup(0.04, -1.0, 8)), "height");
        assert_eq!(err(Cavity::cup(0.04, 0.1, 2)), "segments");
        assert_eq!(err(Cavity::beaker(0.04, 0.1, -0.01, 8)), "spout_depth");
        assert_eq!(err(Cavity::beaker(0.04, 0.1, 0.1, 8)), "spout_depth");
        assert_eq!(
            err(Cavity::beaker(0.04, 0.1, f32::INFINITY, 8)),
            "spout_depth"
        );
        assert_eq!(err(Cavity::cone(-0.01, 0.03, 0.1, 8)), "bottom_radius");
        assert_eq!(err(Cavity::cone(0.03, 0.0, 0.1, 8)), "top_radius");
        assert_eq!(err(Cavity::cuboid(Vec3::new(0.1, 0.0, 0.1))), "size");
        assert_eq!(err(Cavity::cuboid(Vec3::new(0.1, f32::NAN, 0.1))), "size");
        assert_eq!(
            name(Solid::sphere(1.0, 1, 8).expect_err("refused")),
            "rings"
        );
        assert_eq!(
            name(Solid::sphere(-1.0, 4, 8).expect_err("refused")),
            "radius"
        );
        assert!(matches!(
            Cavity::cup(0.0, 0.1, 8),
            Err(PourError::OutOfRange { .. })
        ));
        assert!(matches!(
            Cavity::beaker(0.04, 0.1, 0.2, 8),
            Err(PourError::OutOfRange { .. })
        ));
    }
}
