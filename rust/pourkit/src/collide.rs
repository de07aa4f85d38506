//! The one module that calls parry3d: the path of each falling particle in a step, from its
//! old to its new position, against what it can hit (the ground, container cavities). Testing
//! the path rather than the end point is what keeps fast liquid from tunnelling at large time
//! steps; testing it in each container's moving frame is what lets a moving cup catch a stream.

use glam::Vec3;
use parry3d::bounding_volume::Aabb;
use parry3d::partitioning::{Bvh, BvhBuildStrategy};
use parry3d::query::{PointQueryWithLocation, Ray, RayCast};
use parry3d::shape::{FeatureId, HalfSpace, TriMesh, TriMeshFlags};

/// The ground: everything at or below `height` is spilled liquid.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Ground {
    height: f32,
    shape: HalfSpace,
}

impl Ground {
    pub fn new(height: f32) -> Self {
        Self {
            height,
            shape: HalfSpace::new(Vec3::Y),
        }
    }

    /// Where on the path `from -> to` the particle first touches the ground, as a fraction of
    /// the path in `[0, 1]`; `Some(0.0)` when it starts under it.
    #[inline]
    pub fn hit_fraction(&self, from: Vec3, to: Vec3) -> Option<f32> {
        if from.y > self.height && to.y > self.height {
            return None; // The common case, without building a ray.
        }
        let lift = Vec3::new(0.0, self.height, 0.0);
        let ray = Ray::new(from - lift, to - from);
        self.shape.cast_local_ray(&ray, 1.0, true)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_path_through_the_ground_hits_it_where_it_crosses() {
        let g = Ground::new(0.5);
        let t = g.hit_fraction(Vec3::new(0.0, 1.0, 0.0), Vec3::new(1.0, 0.0, 0.0));
        assert_eq!(t, Some(0.5));
        assert_eq!(
            g.hit_fraction(Vec3::new(0.0, 0.2, 0.0), Vec3::new(0.0, 0.1, 0.0)),
            Some(0.0)
        );
        assert_eq!(
            g.hit_fraction(Vec3::new(0.0, 0.7, 0.0), Vec3::new(0.0, 0.6, 0.0)),
            None
        );
    }
}

/// A container's cavity as parry sees it: the closed mesh, which faces are its opening, and
/// outward face normals, all in the container's frame.
#[derive(Debug, Clone)]
pub(crate) struct CavityCollider {
    mesh: TriMesh,
    opening: Vec<bool>,
    normals: Vec<Vec3>,
    /// The mesh's bounds, grown a little: a path that misses them needs no ray cast.
    bounds: (Vec3, Vec3),
}

/// Where a path first meets a cavity's surface.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct SurfaceHit {
    /// Fraction of the path, in `[0, 1]`.
    pub fraction: f32,
    /// The point, container frame, m.
    pub point: Vec3,
    /// Outward normal of the face hit, container frame.
    pub normal: Vec3,
    /// Whether the face is part of the opening (else it is wall).
    pub opening: bool,
    /// Whether the path goes from outside the cavity to inside it there.
    pub entering: bool,
}

impl CavityCollider {
    /// # Errors
    /// parry refuses the mesh (it was validated as a closed mesh already, so this is rare).
    pub fn new(cavity: &crate::container::Cavity) -> Result<Self, crate::PourError> {
        let solid = cavity.solid();
        let vertices = solid.vertices().to_vec();
        let triangles = solid.triangles().to_vec();
        let normals = triangles
            .iter()
            .map(|t| {
                let [a, b, c] = t.map(|i| vertices[i as usize]);
                (b - a).cross(c - a).normalize_or_zero()
            })
            .collect();
        let opening = (0..triangles.len()).map(|i| cavity.is_opening(i)).collect();
        let (lo, hi) = vertices.iter().fold(
            (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY)),
            |(lo, hi), &v| (lo.min(v), hi.max(v)),
        );
        let margin = Vec3::splat(1e-3 + 1e-4 * (hi - lo).max_element());
        // Oriented: parry keeps pseudo-normals, so it can tell a point inside the cavity.
        let mesh =
            TriMesh::with_flags(vertices, triangles, TriMeshFlags::ORIENTED).map_err(|e| {
                crate::PourError::BadMesh {
                    reason: format!("parry refused the mesh: {e:?}"),
                }
            })?;
        Ok(Self {
            mesh,
            opening,
            normals,
            bounds: (lo - margin, hi + margin),
        })
    }

    /// The cavity's bounds in the container's frame (grown by a small margin).
    pub fn bounds(&self) -> (Vec3, Vec3) {
        self.bounds
    }

    /// Whether the segment's bounding box overlaps the cavity's.
    #[inline]
    fn near(&self, from: Vec3, to: Vec3) -> bool {
        let (lo, hi) = self.bounds;
        from.min(to).cmple(hi).all() && from.max(to).cmpge(lo).all()
    }

    /// If `point` (container frame) lies inside the cavity: the nearest point of its surface,
    /// that face's outward normal, and whether the face is part of the opening.
    ///
    /// A ray cast can slip between two triangles exactly at their shared edge; this catches
    /// what did, so nothing ends a step inside a wall it did not come in through.
    pub fn inside(&self, point: Vec3) -> Option<(Vec3, Vec3, bool)> {
        if !self.near(point, point) {
            return None;
        }
        let (projection, (face, _)) = self.mesh.project_local_point_and_get_location(point, false);
        let face = (face as usize) % self.normals.len();
        projection
            .is_inside
            .then(|| (projection.point, self.normals[face], self.opening[face]))
    }

    /// The first face the path `from -> to` (container frame) crosses, if any.
    pub fn first_hit(&self, from: Vec3, to: Vec3) -> Option<SurfaceHit> {
        if !self.near(from, to) || from == to {
            return None;
        }
        let dir = to - from;
        let ray = Ray::new(from, dir);
        let hit = self.mesh.cast_local_ray_and_get_normal(&ray, 1.0, false)?;
        let FeatureId::Face(face) = hit.feature else {
            return None;
        };
        let face = (face as usize) % self.normals.len();
        let normal = self.normals[face];
        Some(SurfaceHit {
            fraction: hit.time_of_impact,
            point: from + dir * hit.time_of_impact,
            normal,
            opening: self.opening[face],
            entering: dir.dot(normal) < 0.0,
        })
    }
}

/// Which containers a particle's path may meet, so a world of many cups tests each path against
/// the few near it rather than all of them: a parry BVH over each container's bounds swept from
/// its previous to its current pose, rebuilt every step.
#[derive(Debug)]
pub(crate) struct Broadphase {
    bvh: Option<Bvh>,
    count: usize,
}

/// Below this many containers, testing each is cheaper than building a tree.
const BROADPHASE_MIN_CONTAINERS: usize = 8;

impl Broadphase {
    /// `swept` holds each container's world bounds over the step, in container order.
    pub fn new(swept: &[(Vec3, Vec3)]) -> Self {
        let bvh = (swept.len() >= BROADPHASE_MIN_CONTAINERS).then(|| {
            let leaves: Vec<Aabb> = swept.iter().map(|&(lo, hi)| Aabb::new(lo, hi)).collect();
            Bvh::from_leaves(BvhBuildStrategy::Binned, &leaves)
        });
        Self {
            bvh,
            count: swept.len(),
        }
    }

    /// Whether every container is a candidate (too few for a tree).
    pub fn is_exhaustive(&self) -> bool {
        self.bvh.is_none()
    }

    /// The indices (in container order, ascending) of containers whose bounds the path
    /// `from -> to` overlaps; every container when there are few.
    pub fn candidates(&self, from: Vec3, to: Vec3, out: &mut Vec<u32>) {
        out.clear();
        match &self.bvh {
            None => out.extend(0..self.count as u32),
            Some(bvh) => {
                let path = Aabb::new(from.min(to), from.max(to));
                out.extend(bvh.intersect_aabb(&path));
                out.sort_unstable();
            }
        }
    }
}

/// World bounds of local bounds `(lo, hi)` under `pose`.
pub(crate) fn world_bounds(pose: &crate::Pose, (lo, hi): (Vec3, Vec3)) -> (Vec3, Vec3) {
    let mut out = (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY));
    for i in 0..8 {
        let corner = Vec3::new(
            if i & 1 == 0 { lo.x } else { hi.x },
            if i & 2 == 0 { lo.y } else { hi.y },
            if i & 4 == 0 { lo.z } else { hi.z },
        );
        let p = pose.point_in_world(corner);
        out = (out.0.min(p), out.1.max(p));
    }
    out
}
