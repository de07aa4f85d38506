//! Soft contact shadows: a dark blob on the ground under each container, the cheap stand-in
//! for a shadow map that shows where a glass stands and how high a held one is.

use core::f32::consts::TAU;

use glam::{Vec2, Vec3, Vec4};
use pourkit::MeshBuffers;

use crate::renderer::LIGHT;

/// Rings of the blob, centre excluded: the edge of the dark middle, then the penumbra's.
const RINGS: usize = 7;
/// Vertices of each ring.
const SEGMENTS: usize = 32;
/// Opacity under a glass that stands on the ground.
const DARKEST: f32 = 0.5;
/// Height above the ground, m, at which the blob is drawn (above the ground's depth).
const LIFT: f32 = 5e-4;

/// The shadow of `mesh` (a container's glass, world coordinates) on the ground at height
/// `ground`, m: a disc under its footprint (the circle around its vertices seen from above),
/// moved away from the light by its height, black, darkest under most of the footprint and
/// falling smoothly to nothing a little outside it; the higher the glass is held, the wider
/// that penumbra and the fainter the whole. None for an empty mesh or one wholly
/// below the ground.
///
/// ```
/// use pourkit::Cavity;
/// use pourkit::glam::Vec4;
/// use pourkit::meshing::glass;
/// use pourkit_render::contact_shadow;
/// let cup = Cavity::cup(0.04, 0.1, 32)?;
/// let standing = contact_shadow(&glass(&cup, 0.002, Vec4::ONE), 0.0).expect("a shadow");
/// let darkest = standing.colors.iter().map(|c| c.w).fold(0.0, f32::max);
/// assert!(darkest > 0.4 && standing.positions.iter().all(|p| p.y > 0.0 && p.y < 1e-3));
/// # Ok::<(), pourkit::PourError>(())
/// ```
#[must_use]
pub fn contact_shadow(mesh: &MeshBuffers, ground: f32) -> Option<MeshBuffers> {
    let count = mesh.positions.len();
    if count == 0 {
        return None;
    }
    let sum: Vec2 = mesh.positions.iter().map(|p| Vec2::new(p.x, p.z)).sum();
    let centre = sum / count as f32;
    let footprint = mesh
        .positions
        .iter()
        .map(|p| Vec2::new(p.x, p.z).distance(centre))
        .fold(0.0, f32::max);
    let lowest = mesh.positions.iter().map(|p| p.y).fold(f32::MAX, f32::min);
    let height = lowest - ground;
    if !(height > -footprint && footprint > 0.0 && height.is_finite()) {
        return None;
    }
    let height = height.max(0.0);
    // Dark out to most of the footprint, then a penumbra that widens (and the whole fades)
    // the higher the glass is held, as under a soft light.
    let inner = 0.8 * footprint;
    let outer = 1.3 * footprint + 0.6 * height;
    let alpha = DARKEST * footprint / (footprint + 1.5 * height);
    let light = LIGHT.normalize();
    let away = -Vec2::new(light.x, light.z) / light.y * height * 0.5;
    let middle = Vec3::new(centre.x + away.x, ground + LIFT, centre.y + away.y);

    let mut blob = MeshBuffers::with_capacity(1 + RINGS * SEGMENTS, (2 * RINGS - 1) * SEGMENTS);
    let mut vertex = |position: Vec3, a: f32| {
        blob.positions.push(position);
        blob.normals.push(Vec3::Y);
        blob.colors.push(Vec4::new(0.0, 0.0, 0.0, a));
    };
    vertex(middle, alpha);
    for ring in 1..=RINGS {
        let s = (ring - 1) as f32 / (RINGS - 1) as f32;
        // Smooth to the edge: 1 - smoothstep, zero with a zero slope at the rim.
        let a = alpha * (1.0 - s * s * (3.0 - 2.0 * s));
        let radius = inner + (outer - inner) * s;
        for j in 0..SEGMENTS {
            let (sin, cos) = (TAU * j as f32 / SEGMENTS as f32).sin_cos();
            vertex(middle + Vec3::new(cos, 0.0, sin) * radius, a);
        }
    }
    let ring_start = |ring: usize| (1 + (ring - 1) * SEGMENTS) as u32;
    let segments = SEGMENTS as u32;
    // Counter-clockwise seen from above (+Y): the angle runs from +X towards +Z, clockwise
    // seen from above, so each triangle takes the later angle first.
    for j in 0..segments {
        let k = (j + 1) % segments;
        blob.indices.push([0, ring_start(1) + k, ring_start(1) + j]);
    }
    for ring in 1..RINGS {
        let (inner, outer) = (ring_start(ring), ring_start(ring + 1));
        for j in 0..segments {
            let k = (j + 1) % segments;
            blob.indices.push([inner + j, inner + k, outer + j]);
            blob.indices.push([inner + k, outer + k, outer + j]);
        }
    }
    Some(blob)
}

#[cfg(test)]
mod tests {
    use super::*;
    use pourkit::Cavity;
    use pourkit::Pose;
    use pourkit::glam::Quat;
    use pourkit::meshing::glass;

    /// Largest alpha and radius (from the middle vertex) of a blob.
    fn extent(blob: &MeshBuffers) -> (f32, f32) {
        let alpha = blob.colors.iter().map(|c| c.w).fold(0.0, f32::max);
        let radius = blob
            .positions
            .iter()
            .map(|p| p.distance(blob.positions[0]))
            .fold(0.0, f32::max);
        (alpha, radius)
    }

    #[test]
    fn a_glass_held_higher_casts_a_larger_fainter_shadow_that_fades_to_nothing() {
        let cup = Cavity::cup(0.04, 0.1, 32).expect("a valid cup");
        let wall = glass(&cup, 0.002, Vec4::ONE);
        let lifted = |h: f32| {
            let pose = Pose::try_new(Vec3::new(0.0, h, 0.0), Quat::IDENTITY).expect("a pose");
            contact_shadow(&wall.transformed(&pose), 0.0).expect("a shadow")
        };
        let (standing, held) = (extent(&lifted(0.0)), extent(&lifted(0.15)));
        assert!(standing.0 > 2.0 * held.0, "{standing:?} against {held:?}");
        assert!(held.1 > standing.1 && standing.1 > 0.04);
        let rim_alpha = lifted(0.0).colors.last().expect("a rim").w;
        assert_eq!(rim_alpha, 0.0);
        assert!(
            contact_shadow(&wall, 0.5).is_none(),
            "a glass below the ground"
        );
        assert!(contact_shadow(&MeshBuffers::default(), 0.0).is_none());
    }
}
