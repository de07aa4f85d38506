//! [`Camera`]: a pinhole camera, right-handed, Y up, depth 0..1 as wgpu wants it.

use glam::camera::rh;
use glam::{Mat4, Vec3};

/// Near clipping distance, m: a cup seen from 5 cm is still drawn.
pub const NEAR: f32 = 0.01;
/// Far clipping distance, m: a room.
pub const FAR: f32 = 100.0;

/// A perspective camera and the image size it renders.
///
/// ```
/// use pourkit_render::Camera;
/// use pourkit::glam::Vec3;
/// let camera = Camera { position: Vec3::new(0.0, 0.0, 2.0), target: Vec3::ZERO, up: Vec3::Y,
///                       fov_y_degrees: 60.0, width: 320, height: 240 };
/// let (x, y, _depth) = camera.project(Vec3::ZERO).expect("in front");
/// assert!((x - 160.0).abs() < 1e-3 && (y - 120.0).abs() < 1e-3);
/// assert!(camera.project(Vec3::new(0.0, 0.0, 3.0)).is_none());
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Camera {
    /// Eye position, m.
    pub position: Vec3,
    /// The point looked at, m (the image's centre).
    pub target: Vec3,
    /// Up direction in the world (need not be unit, must not be along the view).
    pub up: Vec3,
    /// Vertical field of view, degrees.
    pub fov_y_degrees: f32,
    /// Image width, pixels.
    pub width: u32,
    /// Image height, pixels.
    pub height: u32,
}

impl Camera {
    /// Width over height (1 for a zero height).
    #[must_use]
    pub fn aspect(&self) -> f32 {
        if self.height == 0 {
            1.0
        } else {
            self.width as f32 / self.height as f32
        }
    }

    /// `clip_from_world`: right-handed look-at, then a perspective with depth 0 at
    /// [`NEAR`] and 1 at [`FAR`] (wgpu's convention).
    #[must_use]
    pub fn view_projection(&self) -> Mat4 {
        let view = rh::view::look_at_mat4(self.position, self.target, self.up);
        // wgpu's clip space is Direct3D's: Y up, depth 0..1.
        let projection = rh::proj::directx::perspective(
            self.fov_y_degrees.to_radians(),
            self.aspect(),
            NEAR,
            FAR,
        );
        projection * view
    }

    /// Pixel coordinates (x right, y down, origin top-left) and depth of a world point, None if behind the camera.
    ///
    /// Pixel `(i, j)` covers `[i, i + 1) × [j, j + 1)`, so its centre projects to
    /// `(i + 0.5, j + 0.5)`. Depth is in 0..1 between [`NEAR`] and [`FAR`]. A point behind the
    /// eye (or on its plane) is None; one outside the image still gets coordinates.
    #[must_use]
    pub fn project(&self, point: Vec3) -> Option<(f32, f32, f32)> {
        let clip = self.view_projection() * point.extend(1.0);
        if clip.w <= 0.0 || !clip.w.is_finite() {
            return None;
        }
        let ndc = clip.truncate() / clip.w;
        let x = (ndc.x * 0.5 + 0.5) * self.width as f32;
        let y = (0.5 - ndc.y * 0.5) * self.height as f32;
        Some((x, y, ndc.z))
    }
}
