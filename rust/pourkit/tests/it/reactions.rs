//! Reactions in held liquid against the closed-form solutions of their rate laws, at any frame
//! rate, with the species' ledgers balanced at every step.

use std::sync::Arc;

use pourkit::glam::Vec3;
use pourkit::{
    Cavity, ContainerId, ContainerParams, PourError, Reaction, TapParams, World, WorldParams,
};

use super::random_frames;

/// acid + base → salt at `k`, m³/(mol·s), in a beaker of 100 mL holding `acid` and `base`
/// mol/m³.
fn neutralisation(acid: f64, base: f64, k: f64) -> (World, ContainerId, [usize; 3]) {
    let mut world = World::new(WorldParams::default()).expect("world");
    let s = ["acid", "base", "salt"].map(|n| world.add_species(n).expect("species"));
    world
        .add_reaction(Reaction {
            reactants: vec![(s[0], 1.0), (s[1], 1.0)],
            products: vec![(s[2], 1.0)],
            rate_constant: k,
            orders: None,
        })
        .expect("reaction");
    let mut beaker = ContainerParams {
        volume: 100e-6,
        ..ContainerParams::new(Arc::new(Cavity::cup(0.04, 0.1, 32).expect("cup")))
    };
    beaker.species[s[0]] = acid;
    beaker.species[s[1]] = base;
    let beaker = world.add_container(beaker).expect("beaker");
    (world, beaker, s)
}

/// The second-order rate law `da/dt = −k a b` with `b − a = b₀ − a₀`, solved.
fn second_order(a0: f64, b0: f64, k: f64, t: f64) -> f64 {
    let d = b0 - a0;
    a0 * d / (b0 * (d * k * t).exp() - a0)
}

fn run(frames: &[f64]) -> (World, ContainerId, [usize; 3], f64) {
    let (mut world, beaker, s) = neutralisation(100.0, 140.0, 1e-2);
    let mut worst: f64 = 0.0;
    for &dt in frames {
        world.step(dt).expect("step");
        for i in s {
            let ledger = world.species_ledger(i).expect("ledger");
            worst = worst.max(ledger.relative_imbalance());
        }
    }
    (world, beaker, s, worst)
}

fn frames(hz: f64, seconds: f64) -> Vec<f64> {
    vec![1.0 / hz; (seconds * hz).round() as usize]
}

#[test]
fn a_second_order_reaction_follows_its_rate_law_at_any_frame_rate() {
    let mut random = random_frames(7, 2000, 0.005, 0.05);
    let mut t = 0.0;
    random.retain(|dt| {
        t += dt;
        t <= 10.0
    });
    random.push(10.0 - random.iter().sum::<f64>());
    let runs = [
        frames(30.0, 10.0),
        frames(60.0, 10.0),
        frames(144.0, 10.0),
        random,
    ];
    let mut first = None;
    for frames in &runs {
        let (world, beaker, s, worst) = run(frames);
        let t = world.time();
        let c = world
            .container(beaker)
            .expect("beaker")
            .composition()
            .species;
        let want = second_order(100.0, 140.0, 1e-2, t);
        eprintln!(
            "{} frames: acid {:.12} against {want:.12} ({:.1e} of the start), ledger {worst:.1e}",
            frames.len(),
            c[s[0]],
            (c[s[0]] - want).abs() / 100.0
        );
        assert!((t - 10.0).abs() < 1e-9, "{t}");
        assert!((c[s[0]] - want).abs() < 1e-6 * 100.0, "{} {want}", c[s[0]]);
        // What the coefficients conserve, conserved: acid + salt and base − acid.
        assert!((c[s[0]] + c[s[2]] - 100.0).abs() < 1e-12 * 100.0);
        assert!((c[s[1]] - c[s[0]] - 40.0).abs() < 1e-12 * 140.0);
        assert!(worst < 1e-12, "{worst}");
        let held = world.container(beaker).expect("beaker").species_amounts()[s[0]];
        match first {
            None => first = Some(held),
            Some(f) => assert!((held - f).abs() < 1e-6 * f, "{held} {f}"),
        }
    }
}

#[test]
fn a_first_order_decay_and_its_reverse_reach_equilibrium() {
    // A ⇌ B with k₁ = 2/s, k₂ = 0.5/s: A(t) = A∞ + (A₀ − A∞) e^{−(k₁+k₂)t}, A∞ = A₀ k₂/(k₁+k₂).
    let mut world = World::new(WorldParams::default()).expect("world");
    let a = world.add_species("A").expect("A");
    let b = world.add_species("B").expect("B");
    for (from, to, k) in [(a, b, 2.0), (b, a, 0.5)] {
        world
            .add_reaction(Reaction {
                reactants: vec![(from, 1.0)],
                products: vec![(to, 1.0)],
                rate_constant: k,
                orders: None,
            })
            .expect("reaction");
    }
    let mut params = ContainerParams {
        volume: 50e-6,
        ..ContainerParams::new(Arc::new(Cavity::cup(0.04, 0.1, 32).expect("cup")))
    };
    params.species[a] = 10.0;
    let cup = world.add_container(params).expect("cup");
    for _ in 0..144 {
        world.step(1.0 / 144.0).expect("step");
    }
    let c = world.container(cup).expect("cup").composition().species;
    let want = 2.0 + 8.0 * (-2.5_f64).exp();
    assert!((c[a] - want).abs() < 1e-6 * 10.0, "{} {want}", c[a]);
    assert!((c[a] + c[b] - 10.0).abs() < 1e-12 * 10.0);
}

#[test]
fn acid_poured_into_base_reacts_and_every_ledger_balances() {
    // A fast neutralisation (k c = 1e7 /s) fed by a tap: stable at 60 Hz, every species'
    // ledger balanced at every step, the acid used up as it lands.
    let (mut world, beaker, s) = neutralisation(0.0, 1000.0, 1e4);
    let mut tap = TapParams {
        position: Vec3::new(0.0, 0.3, 0.0),
        flow_rate: 30e-6,
        ..TapParams::default()
    };
    tap.species[s[0]] = 500.0;
    world.add_tap(tap).expect("tap");
    for _ in 0..120 {
        world.step(1.0 / 60.0).expect("step");
        for i in s {
            let ledger = world.species_ledger(i).expect("ledger");
            assert!(ledger.relative_imbalance() < 1e-12, "{ledger:?}");
        }
    }
    let c = world
        .container(beaker)
        .expect("beaker")
        .composition()
        .species;
    let salt = world.species_ledger(s[2]).expect("ledger");
    assert!(salt.reacted > 0.0 && (salt.reacted - salt.held).abs() < 1e-12 * salt.reacted);
    assert!(
        c[s[0]] >= -1e-8 * 1000.0 && c[s[0]] < 1e-6 * c[s[2]],
        "{c:?}"
    );
}

#[test]
fn a_refused_reaction_leaves_the_world_as_it_was() {
    let (mut world, _, s) = neutralisation(1.0, 1.0, 1.0);
    let before = world.clone();
    let bad = [
        Reaction {
            reactants: vec![],
            ..Reaction::default()
        },
        Reaction {
            reactants: vec![(9, 1.0)],
            ..Reaction::default()
        },
        Reaction {
            reactants: vec![(s[0], 1.0)],
            rate_constant: -1.0,
            ..Reaction::default()
        },
        Reaction {
            reactants: vec![(s[0], 3.0), (s[1], 2.0)],
            ..Reaction::default()
        },
        Reaction {
            reactants: vec![(s[0], 1.0)],
            orders: Some(vec![(s[2], 1.0)]),
            ..Reaction::default()
        },
    ];
    for r in bad {
        assert!(matches!(
            world.add_reaction(r),
            Err(PourError::BadReaction(_)
                | PourError::UnknownSpecies(_)
                | PourError::OutOfRange { .. })
        ));
        assert!(world == before);
    }
}

#[test]
fn the_corners_of_the_ranges_stay_finite() {
    // The fastest rate constant, the highest order and the largest concentrations.
    let mut world = World::new(WorldParams::default()).expect("world");
    let a = world.add_species("A").expect("A");
    let b = world.add_species("B").expect("B");
    world
        .add_reaction(Reaction {
            reactants: vec![(a, 4.0)],
            products: vec![(b, 100.0)],
            rate_constant: 1e12,
            orders: None,
        })
        .expect("reaction");
    let mut params = ContainerParams {
        volume: 100e-6,
        ..ContainerParams::new(Arc::new(Cavity::cup(0.04, 0.1, 32).expect("cup")))
    };
    params.species[a] = 1e12;
    let cup = world.add_container(params).expect("cup");
    for dt in [1e-6, 1.0, 1.0 / 60.0] {
        world.step(dt).expect("step");
        let c = world.container(cup).expect("cup").composition().species;
        assert!(c.iter().all(|x| x.is_finite()), "{c:?}");
        for s in [a, b] {
            assert!(
                world
                    .species_ledger(s)
                    .expect("ledger")
                    .relative_imbalance()
                    < 1e-12
            );
        }
    }
}

#[test]
fn a_species_used_up_in_a_step_ends_at_zero_not_below_and_the_world_saves() {
    // k c = 1e7 /s against a 1/60 s step: the base is used up within the step. Within its
    // tolerance the integrator would end it at -1e-7 mol/m³, a state no world may hold (a saved
    // one was refused on load).
    let (mut world, beaker, s) = neutralisation(100.0, 50.0, 1e5);
    world.step(1.0 / 60.0).expect("step");
    let c = world
        .container(beaker)
        .expect("beaker")
        .composition()
        .species;
    assert!(c.iter().all(|&x| x >= 0.0), "{c:?}");
    assert!(c[s[1]] < 1e-6 && (c[s[0]] - 50.0).abs() < 1e-6, "{c:?}");
    assert!((c[s[0]] + c[s[2]] - 100.0).abs() < 1e-12 * 100.0);
    for i in s {
        assert!(
            world
                .species_ledger(i)
                .expect("ledger")
                .relative_imbalance()
                < 1e-12
        );
    }
    let loaded = World::load(&world.save()).expect("a reacting world loads");
    assert!(loaded == world);
}
