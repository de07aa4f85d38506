//! The seed's small random term that spreads a stream (its stand-in for air drag).
//!
//! pourkit makes it a random walk of the velocity: each step adds a kick with independent
//! components of variance `σ²·h`, so after a time `T` the velocity variance is `σ²T` and the
//! position variance `σ²T³/3` per axis, whatever the frame rate. The kick is uniform (variance
//! matched) rather than Gaussian so that it needs no transcendental function: the draw is the
//! same bit for bit on every platform.

use glam::Vec3;
use rand::Rng;
use rand_pcg::Pcg64Mcg;

/// The world's one random stream: seeded, portable, consumed in a fixed order.
pub(crate) type WorldRng = Pcg64Mcg;

/// A velocity kick for a step of `step` seconds with diffusion `sigma` (m/s per √s).
#[inline]
pub(crate) fn kick(rng: &mut WorldRng, sigma: f32, step: f32) -> Vec3 {
    if sigma == 0.0 {
        return Vec3::ZERO;
    }
    let half_width = sigma * (3.0 * step).sqrt();
    Vec3::new(symmetric(rng), symmetric(rng), symmetric(rng)) * half_width
}

/// Uniform in `[-1, 1)`.
#[inline]
pub(crate) fn symmetric(rng: &mut WorldRng) -> f32 {
    rng.random::<f32>() * 2.0 - 1.0
}

/// A uniform point of the unit disc, by rejection (no sin/cos, so portable bit for bit).
pub(crate) fn in_unit_disc(rng: &mut WorldRng) -> (f32, f32) {
    loop {
        let (a, b) = (symmetric(rng), symmetric(rng));
        if a * a + b * b <= 1.0 {
            return (a, b);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::integrate::Motion;
    use rand::SeedableRng;

    /// Variance of x after `t_end` seconds of kicks at step `h`, over many particles.
    fn spread_variance(h: f32, t_end: f32, sigma: f32) -> (f64, f64) {
        let mut rng = WorldRng::seed_from_u64(7);
        let n = 20_000;
        let steps = (t_end / h).round() as usize;
        let (mut sx, mut sv) = (0.0_f64, 0.0_f64);
        for _ in 0..n {
            let mut m = Motion::launch(Vec3::ZERO, Vec3::ZERO, Vec3::ZERO, h);
            for _ in 0..steps {
                let k = kick(&mut rng, sigma, h);
                m.advance(Vec3::ZERO, h, h, k);
            }
            sx += f64::from(m.position.x).powi(2);
            sv += f64::from(m.velocity(Vec3::ZERO, h).x).powi(2);
        }
        (sx / f64::from(n), sv / f64::from(n))
    }

    #[test]
    fn spread_matches_the_random_walk_closed_form_at_any_frame_rate() {
        let (sigma, t) = (0.2_f32, 0.5_f32);
        let want_x = f64::from(sigma * sigma * t * t * t / 3.0);
        let want_v = f64::from(sigma * sigma * t);
        for hz in [30.0_f32, 144.0] {
            let (vx, vv) = spread_variance(1.0 / hz, t, sigma);
            // 20 000 samples: the sampling error of a variance is about 1 %.
            assert!(
                (vx / want_x - 1.0).abs() < 0.04,
                "{hz} Hz: position var {vx} vs {want_x}"
            );
            assert!(
                (vv / want_v - 1.0).abs() < 0.04,
                "{hz} Hz: velocity var {vv} vs {want_v}"
            );
        }
    }
}
