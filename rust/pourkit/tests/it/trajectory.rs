//! A key particle follows the closed-form parabola whatever the frame timing.

use super::*;

/// Largest distance between the one key particle and `p0 + v0 τ + g τ²/2` over 1 s.
fn worst_error(frames: &[f64]) -> f64 {
    let mut world = free_fall_world(FallingModel::KeyParticles);
    let p0 = Vec3::new(0.2, 10.0, -0.1);
    let dir = Vec3::new(1.0, 0.5, 0.3).normalize();
    let speed = 2.0_f32;
    let id = world.add_tap(tap(p0, dir, speed, 1e-6)).expect("tap");
    world.step(frames[0]).expect("step");
    world.set_tap_open(id, false).expect("close");
    let born = world.time();
    let v0 = dir * speed;
    let mut worst = 0.0_f64;
    for &dt in &frames[1..] {
        world.step(dt).expect("step");
        let tau = world.time() - born;
        let particles = world.segments()[0].particles();
        assert_eq!(particles.len(), 1);
        let got = particles[0].position();
        let g = [0.0, G, 0.0];
        for i in 0..3 {
            let want = f64::from(p0[i]) + f64::from(v0[i]) * tau + 0.5 * g[i] * tau * tau;
            worst = worst.max((f64::from(got[i]) - want).abs());
        }
        if tau >= 1.0 {
            break;
        }
    }
    worst
}

#[test]
fn path_matches_the_parabola_at_fixed_frame_rates() {
    for hz in [30.0, 60.0, 90.0, 144.0] {
        let frames = vec![1.0 / hz; (hz as usize) + 2];
        let err = worst_error(&frames);
        assert!(err < 1e-5, "{hz} Hz: {err} m off the parabola");
    }
}

#[test]
fn path_matches_the_parabola_under_random_frame_times() {
    for seed in 0..8 {
        let frames = random_frames(seed, 1000, 0.001, 0.1);
        let err = worst_error(&frames);
        assert!(err < 1e-5, "seed {seed}: {err} m off the parabola");
    }
}

#[test]
fn velocity_read_out_matches_the_closed_form() {
    let mut world = free_fall_world(FallingModel::KeyParticles);
    let id = world
        .add_tap(tap(Vec3::ZERO, Vec3::X, 1.5, 1e-6))
        .expect("tap");
    world.step(0.01).expect("step");
    world.set_tap_open(id, false).expect("close");
    let born = world.time();
    for dt in random_frames(3, 20, 0.001, 0.05) {
        world.step(dt).expect("step");
    }
    let tau = (world.time() - born) as f32;
    let p = &world.segments()[0].particles()[0];
    let v = world.key_particle_velocity(p);
    let want = Vec3::new(1.5, -9.81 * tau, 0.0);
    assert!((v - want).length() < 1e-4, "{v} vs {want}");
}
