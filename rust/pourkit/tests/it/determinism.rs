//! The same calls give the same state, bit for bit.

use super::*;

fn scripted(model: FallingModel) -> World {
    let mut world = World::new(WorldParams {
        model,
        spread: 0.2,
        seed: 42,
        ..WorldParams::default()
    })
    .expect("world");
    let id = world
        .add_tap(tap(
            Vec3::new(0.0, 0.6, 0.0),
            Vec3::new(0.3, -1.0, 0.1),
            0.8,
            40e-6,
        ))
        .expect("tap");
    for (i, dt) in random_frames(5, 400, 0.002, 0.05).into_iter().enumerate() {
        if i % 50 == 25 {
            let open = world.tap(id).expect("tap").params().open;
            world.set_tap_open(id, !open).expect("toggle");
        }
        world.step(dt).expect("step");
    }
    world
}

#[test]
fn same_calls_give_the_same_state_bit_for_bit() {
    for model in [FallingModel::KeyParticles, FallingModel::DenseParticles] {
        let (a, b) = (scripted(model), scripted(model));
        assert!(a == b, "{model:?}: two runs differ");
        let bits = |w: &World| -> Vec<u32> {
            w.segments()
                .iter()
                .flat_map(|s| s.particles())
                .map(|p| p.position())
                .chain(w.dense_particle_positions())
                .flat_map(|v| v.to_array().map(f32::to_bits))
                .collect()
        };
        assert!(!bits(&a).is_empty());
        assert_eq!(bits(&a), bits(&b));
    }
}

#[test]
fn a_different_seed_gives_a_different_spread() {
    let run = |seed| {
        let mut w = World::new(WorldParams {
            spread: 0.2,
            seed,
            ..WorldParams::default()
        })
        .expect("world");
        w.add_tap(TapParams::default()).expect("tap");
        for _ in 0..30 {
            w.step(1.0 / 60.0).expect("step");
        }
        w.segments()[0].particles()[0].position()
    };
    assert_ne!(run(1), run(2));
}

#[test]
fn many_steps_in_one_call_are_the_same_steps_one_by_one() {
    for model in [FallingModel::KeyParticles, FallingModel::DenseParticles] {
        let (mut one_by_one, mut at_once) = (scripted(model), scripted(model));
        let mut added = StepStats::default();
        for _ in 0..90 {
            added = added.then(one_by_one.step(1.0 / 90.0).expect("step"));
        }
        let stats = at_once.step_many(1.0 / 90.0, 90).expect("steps");
        assert!(one_by_one == at_once, "{model:?}: the worlds differ");
        assert_eq!(stats, added);
        let emitted = one_by_one.ledger().emitted - scripted(model).ledger().emitted;
        assert!(stats.emitted > 0.0 && (stats.emitted - emitted).abs() < 1e-12 * emitted);
        // Refused before the first step: the world is as it was.
        let before = at_once.clone();
        assert!(at_once.step_many(1.0 / 90.0, 0).is_err());
        assert!(at_once.step_many(f64::NAN, 10).is_err());
        assert!(at_once == before);
    }
}
