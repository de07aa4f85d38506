//! The envelope benches' stream, shared by `envelope.rs` (criterion) and `envelope_profile.rs`
//! (for callgrind).

use pourkit::StreamPoint;
use pourkit::glam::{Vec3, Vec4};

/// 50 key particles born every 1/60 s from a tap 1 m up throwing 30 mL/s sideways at 0.5 m/s:
/// a falling parabola, narrowing as it speeds up (positions and velocities in closed form).
/// With `flux`, each point carries the tap's flux and its emission time (now is 0).
pub fn stream(flux: bool) -> Vec<StreamPoint> {
    let (v0, g, q, period) = (0.5_f32, 9.81_f32, 30e-6_f64, 1.0_f32 / 60.0);
    (0..50)
        .rev()
        .map(|i| {
            let tau = i as f32 * period;
            StreamPoint {
                position: Vec3::new(v0 * tau, 1.0 - 0.5 * g * tau * tau, 0.0),
                velocity: Vec3::new(v0, -g * tau, 0.0),
                volume: q * f64::from(period),
                flux: if flux { q } else { 0.0 },
                emitted: -f64::from(tau),
                color: Vec4::new(0.55, 0.75, 0.95, 0.5),
            }
        })
        .collect()
}
