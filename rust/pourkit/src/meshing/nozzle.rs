//! The tap itself, as drawn: a nozzle around the outlet, an arm back from it and a post down to
//! the floor, each a solid of revolution (a lathe of a profile) with hard edges between its
//! faces. The mouth is a short bore of the stream's radius, so the stream, which leaves the
//! outlet's centre as a flat disc of that radius, starts inside the metal and is seen leaving
//! it. One home for the renderer and the glTF export.

use core::f32::consts::TAU;

use glam::{Vec3, Vec4};

use crate::mesh::MeshBuffers;
use crate::tap::Tap;

/// Sides of each solid's cross-section.
const SIDES: usize = 24;
/// Wall of metal around the mouth's bore, m.
const WALL: f32 = 0.003;
/// Depth of the mouth's bore, m.
const BORE: f32 = 0.004;
/// Length of the nozzle along the outlet's axis, m.
const NOZZLE_LENGTH: f32 = 0.05;
/// Length of the arm from the nozzle's axis, m.
const ARM_LENGTH: f32 = 0.12;

/// The mesh of `tap` in world coordinates, of one `color`: a nozzle of the tap's mouth radius
/// ([`Tap::mouth_radius`]) around its outlet, pointing along its direction; an arm from the
/// nozzle's far end, horizontal and towards −Z (the back of a scene seen from +Z); and a
/// post from the arm's end down to the floor at height `floor`, m, with a foot, where the
/// floor is below the arm. Outward normals, counter-clockwise triangles.
///
/// ```
/// use pourkit::meshing::tap_nozzle;
/// use pourkit::glam::Vec4;
/// use pourkit::{TapParams, World, WorldParams};
/// let mut world = World::new(WorldParams::default())?;
/// let id = world.add_tap(TapParams::default())?;
/// let mesh = tap_nozzle(world.tap(id)?, 0.0, Vec4::ONE);
/// // Nothing of it hangs below the outlet: the stream leaves it from inside the mouth.
/// let lowest = mesh.positions.iter().map(|p| p.y).fold(f32::MAX, f32::min);
/// assert!(lowest >= 0.0 && mesh.positions.iter().all(|p| p.is_finite()));
/// # Ok::<(), pourkit::PourError>(())
/// ```
#[must_use]
pub fn tap_nozzle(tap: &Tap, floor: f32, color: Vec4) -> MeshBuffers {
    let params = tap.params();
    let mouth = params.position;
    // Away from the outflow: up the nozzle.
    let back = -params.direction;
    let bore = tap.mouth_radius();
    let outer = bore + WALL;
    let mut mesh = MeshBuffers::default();
    let nozzle = [
        (BORE, 0.0),
        (BORE, bore),
        (0.0, bore),
        (0.0, outer - 0.3 * WALL),
        (0.3 * WALL, outer),
        (NOZZLE_LENGTH, outer),
        (NOZZLE_LENGTH, 0.0),
    ];
    lathe(&mut mesh, (mouth, back), &nozzle, color);
    // The arm starts inside the nozzle's top, so the joint is hidden in it.
    let arm_radius = 0.85 * outer;
    let elbow = mouth + back * (NOZZLE_LENGTH - arm_radius);
    let arm_axis = horizontal_back(back);
    let arm = [
        (0.0, 0.0),
        (0.0, arm_radius),
        (ARM_LENGTH, arm_radius),
        (ARM_LENGTH, 0.0),
    ];
    lathe(&mut mesh, (elbow, arm_axis), &arm, color);
    let post_radius = 1.15 * outer;
    let top = elbow + arm_axis * (ARM_LENGTH - post_radius) + Vec3::Y * arm_radius;
    let height = top.y - floor;
    if height > 0.0 {
        let foot = 2.2 * post_radius;
        let post = [
            (0.0, 0.0),
            (0.0, foot),
            (0.006, foot),
            (0.010, post_radius),
            (height, post_radius),
            (height, 0.0),
        ];
        lathe(
            &mut mesh,
            (Vec3::new(top.x, floor, top.z), Vec3::Y),
            &post,
            color,
        );
    }
    mesh
}

/// −Z made perpendicular to `axis` (any horizontal direction perpendicular to it where `axis`
/// is along Z).
fn horizontal_back(axis: Vec3) -> Vec3 {
    let back = Vec3::NEG_Z - axis * axis.dot(Vec3::NEG_Z);
    back.try_normalize()
        .unwrap_or_else(|| axis.any_orthonormal_vector())
}

/// Appends the solid of revolution of `profile` about the axis through `base` along `axis`
/// (unit): each profile point is (distance along the axis, radius), m, in the order that keeps
/// the solid on the left going along it (outward normals). Each stretch of the profile is its
/// own band of [`SIDES`] quads with its own normals: hard edges between stretches.
fn lathe(mesh: &mut MeshBuffers, (base, axis): (Vec3, Vec3), profile: &[(f32, f32)], color: Vec4) {
    let u = axis.any_orthonormal_vector();
    let v = axis.cross(u);
    let around: Vec<Vec3> = (0..SIDES)
        .map(|j| {
            let (s, c) = (TAU * j as f32 / SIDES as f32).sin_cos();
            u * c + v * s
        })
        .collect();
    for stretch in profile.windows(2) {
        let ((t0, r0), (t1, r1)) = (stretch[0], stretch[1]);
        let (dt, dr) = (t1 - t0, r1 - r0);
        let length = dt.hypot(dr);
        if length <= 0.0 || (r0 <= 0.0 && r1 <= 0.0) {
            continue;
        }
        // Outward in the (axis, radius) plane: the profile's direction turned clockwise.
        let (nt, nr) = (-dr / length, dt / length);
        let Ok(first) = u32::try_from(mesh.positions.len()) else {
            return;
        };
        for &(t, r) in &[(t0, r0), (t1, r1)] {
            for &radial in &around {
                mesh.positions.push(base + axis * t + radial * r);
                mesh.normals
                    .push((axis * nt + radial * nr).normalize_or(axis));
                mesh.colors.push(color);
            }
        }
        let sides = SIDES as u32;
        for j in 0..sides {
            let k = (j + 1) % sides;
            let (a0, a1) = (first + j, first + k);
            let (b0, b1) = (first + sides + j, first + sides + k);
            // A stretch from or to the axis is a fan: its triangles there have no area.
            if r0 > 0.0 {
                mesh.indices.push([a0, a1, b0]);
            }
            if r1 > 0.0 {
                mesh.indices.push([a1, b1, b0]);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{TapParams, World, WorldParams};

    #[test]
    fn every_triangle_faces_the_way_its_normals_do() {
        let mut world = World::new(WorldParams::default()).expect("valid params");
        let id = world
            .add_tap(TapParams {
                direction: Vec3::new(0.3, -1.0, 0.2),
                ..TapParams::default()
            })
            .expect("a valid tap");
        let mesh = tap_nozzle(world.tap(id).expect("the tap"), 0.0, Vec4::ONE);
        assert!(mesh.indices.len() > 100);
        for &[a, b, c] in &mesh.indices {
            let p = |i: u32| mesh.positions[i as usize];
            let face = (p(b) - p(a)).cross(p(c) - p(a));
            let normal =
                mesh.normals[a as usize] + mesh.normals[b as usize] + mesh.normals[c as usize];
            assert!(
                face.dot(normal) > 0.0,
                "triangle {:?} faces inward",
                [a, b, c]
            );
        }
    }

    #[test]
    fn the_mouth_is_a_bore_of_the_streams_radius_around_the_outlet() {
        let mut world = World::new(WorldParams::default()).expect("valid params");
        let id = world.add_tap(TapParams::default()).expect("a valid tap");
        let tap = world.tap(id).expect("the tap");
        let mesh = tap_nozzle(tap, 0.0, Vec4::ONE);
        let mouth = tap.params().position;
        let r = tap.mouth_radius();
        // Within the bore's depth, no metal is nearer the axis than the stream's radius.
        let nearest = mesh
            .positions
            .iter()
            .filter(|p| p.y - mouth.y < BORE - 1e-6)
            .map(|p| (p.x - mouth.x).hypot(p.z - mouth.z))
            .fold(f32::MAX, f32::min);
        assert!((nearest - r).abs() < 1e-6, "{nearest} against {r}");
        // The post reaches the floor.
        let lowest = mesh.positions.iter().map(|p| p.y).fold(f32::MAX, f32::min);
        assert!(lowest.abs() < 1e-6);
    }
}
