//! Colour spread and species: the held liquid ends at the exact volume-weighted mix (closed
//! form `(V₁c₁ + V₂c₂)/(V₁ + V₂)`), the fresh part decays as `e^(−t/τ)` at any frame rate, the
//! mesh shows arriving liquid where it came in, and species amounts are conserved through
//! every catch, pour and spill.

use std::sync::Arc;

use pourkit::container::plume::mixing_time;
use pourkit::glam::{Quat, Vec3, Vec4};
use pourkit::meshing::container_liquid;
use pourkit::{
    Cavity, Composition, ContainerId, ContainerParams, FallingModel, LiquidParams, Pose, PourError,
    SplashParams, TapParams, World, WorldParams,
};

const BLUE: Vec4 = Vec4::new(0.1, 0.2, 0.9, 0.5);
const RED: Vec4 = Vec4::new(0.9, 0.1, 0.1, 0.7);

fn world(liquid: LiquidParams, model: FallingModel) -> World {
    World::new(WorldParams {
        liquid,
        model,
        ..WorldParams::default()
    })
    .expect("valid params")
}

fn cup() -> Arc<Cavity> {
    Arc::new(Cavity::cup(0.035, 0.09, 64).expect("cup"))
}

fn add_blue(world: &mut World, at: Vec3, volume: f64) -> ContainerId {
    world
        .add_container(ContainerParams {
            pose: Pose::try_new(at, Quat::IDENTITY).expect("pose"),
            volume,
            color: BLUE,
            ..ContainerParams::new(cup())
        })
        .expect("cup")
}

#[test]
fn spread_ends_at_the_exact_volume_weighted_mix() {
    // Splashes off: the cup should catch all 30 mL, not throw a few droplets over its rim.
    let mut world = World::new(WorldParams {
        splash: SplashParams::off(),
        ..world(LiquidParams::default(), FallingModel::KeyParticles)
            .params()
            .clone()
    })
    .expect("valid params");
    let v1 = 100e-6;
    let id = add_blue(&mut world, Vec3::new(0.0, 0.15, 0.0), v1);
    let tap = world
        .add_tap(TapParams {
            color: RED,
            ..TapParams::default()
        })
        .expect("tap");
    let dt = 1.0 / 60.0;
    for _ in 0..60 {
        world.step(dt).expect("step");
    }
    world.set_tap_open(tap, false).expect("tap");
    while world.key_particle_count() > 0 {
        world.step(dt).expect("step");
    }
    let c = world.container(id).expect("cup");
    let v2 = c.volume() - v1;
    assert!((v2 - 30e-6).abs() < 1e-12, "the cup caught the 30 mL: {v2}");
    assert!(c.plume().volume > 0.0, "some is still fresh");
    let exact = (BLUE * v1 as f32 + RED * v2 as f32) / (v1 + v2) as f32;
    let tau = mixing_time(c.mean_depth(), world.params().liquid.mixing_speed);
    while world.time() < 30.0 * tau + 2.0 {
        world.step(dt).expect("step");
    }
    let c = world.container(id).expect("cup");
    let error = (c.color() - exact).abs().max_element();
    eprintln!("τ = {tau:.2} s; mix error at the end {error:.1e}");
    assert!(error < 1e-6, "{} vs {exact}", c.color());
    assert_eq!(c.plume().volume, 0.0);
    let mesh = container_liquid(c, 0.005);
    assert!(
        mesh.colors.iter().all(|&k| k == c.color()),
        "shown exactly as the mix"
    );
}

/// The fresh volume left after `seconds` at `hz` (a 20 mL dose into 100 mL, at rest).
fn fresh_after(hz: f64, seconds: &[f64]) -> (f64, Vec<f64>) {
    let liquid = LiquidParams {
        slosh: false,
        ..LiquidParams::default()
    };
    let mut world = world(liquid, FallingModel::KeyParticles);
    let id = add_blue(&mut world, Vec3::new(0.0, 0.15, 0.0), 100e-6);
    world.step(1.0 / hz).expect("step");
    let dose = Composition::of_color(RED);
    world.add_liquid(id, 20e-6, &dose).expect("dose");
    let start = world.time();
    let mut out = Vec::new();
    let mut frame = 0u32;
    for &t in seconds {
        while f64::from(frame) / hz < t - 1e-9 {
            frame += 1;
            world.step(1.0 / hz).expect("step");
        }
        assert!((world.time() - start - t).abs() < 1e-9);
        out.push(world.container(id).expect("cup").plume().volume);
    }
    let c = world.container(id).expect("cup");
    (mixing_time(c.mean_depth(), 0.02), out)
}

#[test]
fn fresh_liquid_mixes_in_as_e_to_the_minus_t_over_tau_at_any_frame_rate() {
    let times = [0.5, 1.0, 2.0, 4.0];
    let (tau, at60) = fresh_after(60.0, &times);
    for hz in [30.0, 60.0, 144.0] {
        let (t, fresh) = fresh_after(hz, &times);
        assert_eq!(t, tau);
        for (i, (&f, &s)) in fresh.iter().zip(&times).enumerate() {
            let expected = 20e-6 * (-s / tau).exp();
            let error = (f - expected).abs() / expected;
            let across = (f - at60[i]).abs() / at60[i];
            eprintln!(
                "{hz} Hz, t = {s} s: fresh {:.4} mL, e^(-t/τ) off by {error:.1e}, \
                 60 Hz off by {across:.1e} (τ = {tau:.3} s)",
                f * 1e6
            );
            assert!(error < 1e-9 && across < 1e-9);
        }
    }
}

#[test]
fn the_mesh_shows_arriving_liquid_where_it_came_in_and_the_body_far_away() {
    let mut world = world(LiquidParams::default(), FallingModel::KeyParticles);
    let id = add_blue(&mut world, Vec3::new(0.0, 0.15, 0.0), 100e-6);
    world.step(1.0 / 60.0).expect("step");
    world
        .add_liquid(id, 20e-6, &Composition::of_color(RED))
        .expect("dose");
    world.step(1.0 / 60.0).expect("step");
    let c = world.container(id).expect("cup");
    let entry = c.surface_centre_in_world();
    let mesh = container_liquid(c, 0.002);
    let nearest = (0..mesh.positions.len())
        .min_by(|&a, &b| {
            let (da, db) = (
                mesh.positions[a].distance(entry),
                mesh.positions[b].distance(entry),
            );
            da.total_cmp(&db)
        })
        .expect("vertices");
    let near = mesh.colors[nearest];
    let lowest = (0..mesh.positions.len())
        .min_by(|&a, &b| mesh.positions[a].y.total_cmp(&mesh.positions[b].y))
        .expect("vertices");
    let far = mesh.colors[lowest];
    eprintln!(
        "near the entry {near}, at the bottom {far}, body {}",
        c.body_color()
    );
    assert!((near - RED).length() < 0.15, "the dose shows first: {near}");
    assert!(
        (far - c.body_color()).length() < 1e-4,
        "the bottom is still the body: {far}"
    );
    assert!((c.body_color() - BLUE).length() < 0.01, "barely mixed yet");
    // The state is the exact mix, whatever is shown.
    let exact = (BLUE * 100.0 + RED * 20.0) / 120.0;
    assert!((c.color() - exact).length() < 1e-6);
    let split = c.body_color() * (c.volume() - c.plume().volume) as f32
        + c.plume().color * c.plume().volume as f32;
    assert!((split / c.volume() as f32 - exact).length() < 1e-6);
}

#[test]
fn turning_spread_off_shows_the_exact_mix_at_once() {
    let liquid = LiquidParams {
        color_spread: false,
        ..LiquidParams::default()
    };
    let mut world = world(liquid, FallingModel::KeyParticles);
    let id = add_blue(&mut world, Vec3::new(0.0, 0.15, 0.0), 100e-6);
    world
        .add_liquid(id, 20e-6, &Composition::of_color(RED))
        .expect("dose");
    world.step(1.0 / 60.0).expect("step");
    let c = world.container(id).expect("cup");
    assert_eq!(c.plume().volume, 0.0);
    let mesh = container_liquid(c, 0.005);
    assert!(mesh.colors.iter().all(|&k| k == c.color()));
}

/// Acid from a tap into a cup, the cup carried over a beaker of indicator and tipped, the tap
/// running on onto the ground: every species' ledger balances at every step.
fn lab_run(model: FallingModel) -> f64 {
    let mut world = world(LiquidParams::default(), model);
    let acid = world.add_species("acid").expect("acid");
    let indicator = world.add_species("indicator").expect("indicator");
    let mut tap = TapParams {
        speed: 0.3,
        ..TapParams::default()
    };
    tap.species[acid] = 100.0;
    world.add_tap(tap).expect("tap");
    let cup = add_blue(&mut world, Vec3::new(0.0, 0.15, 0.0), 0.0);
    let mut beaker = ContainerParams {
        pose: Pose::try_new(Vec3::new(0.36, 0.0, 0.0), Quat::IDENTITY).expect("pose"),
        volume: 50e-6,
        ..ContainerParams::new(Arc::new(
            Cavity::beaker(0.045, 0.1, 0.008, 64).expect("beaker"),
        ))
    };
    beaker.species[indicator] = 0.5;
    let beaker = world.add_container(beaker).expect("beaker");
    let dt = 1.0 / 60.0;
    let mut worst: f64 = 0.0;
    for frame in 0..480 {
        if frame == 180 {
            let tipped = Quat::from_rotation_z(-105f32.to_radians());
            world
                .set_container_pose(cup, Vec3::new(0.25, 0.2, 0.0), tipped)
                .expect("pose");
        }
        world.step(dt).expect("step");
        for s in [acid, indicator] {
            worst = worst.max(
                world
                    .species_ledger(s)
                    .expect("ledger")
                    .relative_imbalance(),
            );
        }
    }
    let a = world.species_ledger(acid).expect("ledger");
    let held = world.container(beaker).expect("beaker").species_amounts();
    eprintln!(
        "{model:?}: acid emitted {:.4e}, held {:.4e} (beaker {:.4e}), falling {:.4e}, \
         spilled {:.4e}; worst relative imbalance {worst:.1e}",
        a.emitted, a.held, held[acid], a.falling, a.spilled
    );
    assert!(held[acid] > 0.1 * a.emitted, "the beaker got acid");
    assert!(a.spilled > 0.0, "some acid was spilled");
    let i = world.species_ledger(indicator).expect("ledger");
    assert_eq!(i.initial, 0.5 * 50e-6);
    assert!(world.ledger().relative_imbalance() < 1e-12);
    assert!(worst < 1e-12, "{worst}");
    worst
}

#[test]
fn species_are_conserved_through_tap_cup_pour_beaker_and_spills() {
    lab_run(FallingModel::KeyParticles);
    lab_run(FallingModel::DenseParticles);
}

#[test]
fn bad_species_input_is_refused_and_changes_nothing() {
    let mut world = world(LiquidParams::default(), FallingModel::KeyParticles);
    let acid = world.add_species("acid").expect("acid");
    assert!(matches!(
        world.add_species("acid"),
        Err(PourError::BadSpecies { .. })
    ));
    let id = add_blue(&mut world, Vec3::new(0.0, 0.15, 0.0), 100e-6);
    let before = world.clone();
    let mut tap = TapParams::default();
    tap.species[acid + 1] = 1.0;
    assert!(matches!(
        world.add_tap(tap.clone()),
        Err(PourError::UnknownSpecies(_))
    ));
    tap.species = [0.0; pourkit::MAX_SPECIES];
    tap.species[acid] = -1.0;
    assert!(matches!(
        world.add_tap(tap),
        Err(PourError::OutOfRange { .. })
    ));
    let mut dose = Composition::of_color(RED);
    dose.species[acid] = f64::NAN;
    assert!(world.add_liquid(id, 1e-6, &dose).is_err());
    dose.species[acid] = 1.0;
    assert!(world.add_liquid(id, 1.0, &dose).is_err(), "more than fits");
    assert!(world.set_shown_color(id, Some(Vec4::splat(2.0))).is_err());
    assert!(world.species_ledger(acid + 1).is_err());
    assert!(world == before);
    world.add_liquid(id, 10e-6, &dose).expect("dose");
    let amounts = world.container(id).expect("cup").species_amounts();
    assert!((amounts[acid] - 10e-6).abs() < 1e-20);
}
