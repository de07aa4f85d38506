//! The sheet over a lip: where a poured stream leaves a container's rim, liquid flows over the
//! wetted crest as a nappe, a sheet as wide as the crest and about as thick as the head, not a
//! round jet (a round tube of continuity's radius there would sink below the rim, a flange).
//!
//! The tube's rings near the outlet become ellipses of the circle's area (semi-axes `a = k r`
//! along the crest and `b = r / k` across, so `a b = r²` and continuity's section, hence the
//! volume, is kept), `a` half the crest's chord, the sheet resting on the rim: each ring's
//! centre is moved from the lip to the chord's middle (on a curved rim the chord runs inside
//! the lip: the sheet's ends then meet the rim where the surface does, its middle under the
//! held surface) and lifted along the short axis (towards world up) by its `b`, so its lower
//! side is on the rim's plane. Over [`RELAX_RADII`] outlet radii of arc length downstream, `k` and the lift relax
//! to round and none by a smoothstep, so the surface and its normals stay smooth. The ellipse is
//! the round ring under a linear stretch in its plane, applied to the vertices at the same angles
//! (no twist against the round rings), normals by the inverse transpose.

use glam::Vec3;

use super::Sheet;
use super::rings::Ring;
use super::tube::unit;

/// Arc length, in outlet radii, over which the sheet relaxes to round.
pub const RELAX_RADII: f32 = 3.0;

/// Most aspect `a / r` of the sheet: a crest far wider than the stream is drawn this flat.
pub const MAX_ASPECT: f32 = 8.0;

/// Lays `sheet` on the tube's last rings (`tube`, head to tail, its last ring the outlet's disc;
/// radii are polygon radii, `polygon_scale` times the circle's): aspect and lift, relaxing
/// upstream from the outlet.
pub(super) fn lay(tube: &mut [Ring], sheet: &Sheet, polygon_scale: f32) {
    let Some(outlet) = tube.last().copied() else {
        return;
    };
    let r = outlet.radius / polygon_scale;
    let k0 = (0.5 * sheet.crest.length() / r).clamp(1.0, MAX_ASPECT);
    if k0.is_nan() || r <= 0.0 {
        return;
    }
    let length = RELAX_RADII * r;
    let mut along = 0.0_f32;
    let mut downstream = outlet.centre;
    for ring in tube.iter_mut().rev() {
        along += ring.centre.distance(downstream);
        downstream = ring.centre;
        let w = (1.0 - along / length).clamp(0.0, 1.0);
        if w == 0.0 {
            break;
        }
        let w = w * w * (3.0 - 2.0 * w);
        ring.aspect = 1.0 + (k0 - 1.0) * w;
        ring.long_axis = sheet.crest;
        if let Some(ellipse) = Ellipse::of(ring) {
            let up = if ellipse.across.dot(sheet.up) < 0.0 {
                -ellipse.across
            } else {
                ellipse.across
            };
            ring.centre += up * (ring.radius / ring.aspect * w) + sheet.middle * w;
        }
    }
}

/// A ring's ellipse: its axes in the ring's plane and its aspect.
#[derive(Debug, Clone, Copy)]
pub(super) struct Ellipse {
    /// Unit long axis, perpendicular to the ring's tangent.
    long: Vec3,
    /// Unit short axis: tangent × long.
    pub(super) across: Vec3,
    aspect: f32,
}

impl Ellipse {
    /// The ellipse of `ring`; None where it is round (or its long axis runs along its tangent).
    pub(super) fn of(ring: &Ring) -> Option<Self> {
        let aspect = ring.aspect;
        if aspect == 1.0 || !(aspect.is_finite() && aspect > 0.0) {
            return None;
        }
        let t = ring.tangent;
        let long = unit(ring.long_axis - t * t.dot(ring.long_axis))?;
        Some(Self {
            long,
            across: t.cross(long),
            aspect,
        })
    }

    /// `v` (in the ring's plane) stretched by the aspect along the long axis and shrunk by it
    /// across: the circle's point on the ellipse.
    pub(super) fn stretch(&self, v: Vec3) -> Vec3 {
        let k = self.aspect;
        v + self.long * ((k - 1.0) * v.dot(self.long))
            + self.across * ((k.recip() - 1.0) * v.dot(self.across))
    }

    /// The inverse transpose of [`Ellipse::stretch`]: a circle's normal to the ellipse's.
    pub(super) fn squeeze(&self, v: Vec3) -> Vec3 {
        let k = self.aspect;
        v + self.long * ((k.recip() - 1.0) * v.dot(self.long))
            + self.across * ((k - 1.0) * v.dot(self.across))
    }
}
