//! Volume is never created or lost.

use super::*;

fn pour_for_ten_minutes(model: FallingModel) {
    let mut world = World::new(WorldParams {
        model,
        particles_per_ml: 10.0,
        spread: 0.05,
        ..WorldParams::default()
    })
    .expect("world");
    let a = world
        .add_tap(tap(Vec3::new(0.0, 0.35, 0.0), Vec3::NEG_Y, 0.5, 30e-6))
        .expect("tap");
    let b = world
        .add_tap(tap(
            Vec3::new(0.3, 0.8, 0.0),
            Vec3::new(1.0, 1.0, 0.0),
            1.2,
            7e-6,
        ))
        .expect("tap");
    let frames = random_frames(11, 40_000, 1.0 / 144.0, 1.0 / 30.0);
    let mut worst = 0.0_f64;
    for (i, dt) in frames.into_iter().enumerate() {
        if world.time() > 600.0 {
            break;
        }
        if i % 97 == 0 {
            let open = world.tap(a).expect("tap").params().open;
            world.set_tap_open(a, !open).expect("toggle");
        }
        if i % 131 == 0 {
            let open = world.tap(b).expect("tap").params().open;
            world.set_tap_open(b, !open).expect("toggle");
        }
        world.step(dt).expect("step");
        worst = worst.max(world.ledger().relative_imbalance());
    }
    let l = world.ledger();
    assert!(world.time() > 600.0);
    assert!(l.spilled > 0.5 * l.emitted, "most of it has landed: {l:?}");
    assert!(
        worst < 1e-12,
        "{model:?}: worst relative imbalance {worst:e}"
    );
}

#[test]
fn ledger_balances_over_ten_minutes_of_key_particles() {
    pour_for_ten_minutes(FallingModel::KeyParticles);
}

#[test]
fn ledger_balances_over_ten_minutes_of_dense_particles() {
    pour_for_ten_minutes(FallingModel::DenseParticles);
}

#[test]
fn both_models_emit_and_spill_the_same_volume() {
    let run = |model| {
        let mut world = World::new(WorldParams {
            model,
            ..WorldParams::default()
        })
        .expect("world");
        let id = world
            .add_tap(tap(Vec3::new(0.0, 0.35, 0.0), Vec3::NEG_Y, 0.5, 30e-6))
            .expect("tap");
        for _ in 0..120 {
            world.step(1.0 / 60.0).expect("step");
        }
        world.set_tap_open(id, false).expect("close");
        for _ in 0..120 {
            world.step(1.0 / 60.0).expect("step");
        }
        world.remove_tap(id).expect("remove");
        for _ in 0..60 {
            world.step(1.0 / 60.0).expect("step");
        }
        world.ledger()
    };
    let (k, d) = (
        run(FallingModel::KeyParticles),
        run(FallingModel::DenseParticles),
    );
    assert_eq!(k.emitted, d.emitted);
    assert!((k.emitted - 60e-6).abs() < 1e-15);
    assert_eq!(k.falling, 0.0);
    assert_eq!(
        d.falling, 0.0,
        "the dense remainder left with the removed tap and landed"
    );
    assert!((k.spilled - d.spilled).abs() < 1e-15, "{k:?} vs {d:?}");
}
