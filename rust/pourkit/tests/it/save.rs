//! Saved worlds: the lab scene with every feature on, saved at several steps and loaded, steps
//! on bit for bit as the original does; what is not a saved world of this version is refused by
//! name.
//!
//! "Bit for bit" is checked twice: by `World`'s `PartialEq` (an exhaustive destructuring of
//! every field) and by the saved bytes themselves, which serde's derives write for every field
//! a field added later included, with no float compared loosely (`-0.0` against `0.0`, NaN).

use std::sync::Arc;

use pourkit::glam::{Quat, Vec3, Vec4};
use pourkit::{
    Cavity, Composition, ContainerParams, FORMAT_VERSION, FallingModel, Hole, OneEuroParams, Pose,
    PourError, TapParams, TrackParams, World, WorldParams,
};

/// Minimum-jerk blend between keyframes `(time, position, tilt in degrees)`, at 90 Hz: the
/// lab scene's hand (as `benches/lab.rs` and `python/pourkit/scene.py` move it), turning
/// about the container's axis at `spin` rad/s besides.
fn track(keys: &[(f64, Vec3, f32)], spin: f32) -> Vec<[f64; 8]> {
    (0..=900)
        .map(|i| {
            let t = f64::from(i) / 90.0;
            let k = keys
                .windows(2)
                .find(|w| t <= w[1].0)
                .unwrap_or(&keys[keys.len() - 2..]);
            let s = ((t - k[0].0) / (k[1].0 - k[0].0)).clamp(0.0, 1.0) as f32;
            let s = s * s * s * (10.0 - 15.0 * s + 6.0 * s * s);
            let p = k[0].1.lerp(k[1].1, s);
            let q = Quat::from_rotation_z(-(k[0].2 + (k[1].2 - k[0].2) * s).to_radians())
                * Quat::from_rotation_y(spin * t as f32);
            let [x, y, z] = p.to_array().map(f64::from);
            let [qx, qy, qz, qw] = q.to_array().map(f64::from);
            [t, x, y, z, qx, qy, qz, qw]
        })
        .collect()
}

/// The lab scene (a tap, a cup carried under it and tipped over a beaker, both on filtered
/// tracker tracks) with every feature on: random spread, slosh, swirl, colour spread, splashes,
/// break-up, two species, a shown colour, a dose, a hole in the beaker's wall, the beaker
/// spun (its liquid swirls), a far origin.
pub fn lab(model: FallingModel) -> World {
    let origin = pourkit::glam::DVec3::new(2_000.0, 0.0, -500.0);
    let mut world = World::new(WorldParams {
        model,
        spread: 0.05,
        seed: 11,
        origin: Some(origin),
        particles_per_ml: 50.0,
        ..WorldParams::default()
    })
    .expect("params");
    let acid = world.add_species("acid").expect("acid");
    let indicator = world.add_species("indicator").expect("indicator");
    // The indicator is used up by the acid (a reaction's state and its species' totals saved).
    world
        .add_reaction(pourkit::Reaction {
            reactants: vec![(acid, 1.0), (indicator, 1.0)],
            products: vec![],
            rate_constant: 1e-3,
            orders: None,
        })
        .expect("reaction");
    let mut tap = TapParams {
        position: Vec3::new(0.0, 0.35, 0.0),
        speed: 0.3,
        ..TapParams::default()
    };
    tap.species[acid] = 100.0;
    world.add_tap(tap).expect("tap");
    let filtered = TrackParams {
        filter: Some(OneEuroParams::default()),
        ..TrackParams::default()
    };
    let under_tap = Vec3::new(0.0, 0.15, 0.0);
    let over_beaker = Vec3::new(0.25, 0.2, 0.0);
    let at_beaker = Vec3::new(0.36, 0.0, 0.0);
    let cup = world
        .add_container(ContainerParams {
            pose: Pose::try_new(under_tap, Quat::IDENTITY).expect("pose"),
            track: filtered,
            ..ContainerParams::new(Arc::new(Cavity::cup(0.035, 0.09, 48).expect("cup")))
        })
        .expect("cup");
    let mut beaker = ContainerParams {
        pose: Pose::try_new(at_beaker, Quat::IDENTITY).expect("pose"),
        track: filtered,
        volume: 40e-6,
        holes: vec![Hole {
            centre: Vec3::new(0.045, 0.01, 0.0),
            normal: Vec3::X,
            radius: 0.002,
        }],
        ..ContainerParams::new(Arc::new(
            Cavity::beaker(0.045, 0.1, 0.008, 48).expect("beaker"),
        ))
    };
    beaker.species[indicator] = 0.5;
    let beaker = world.add_container(beaker).expect("beaker");
    let dose = Composition {
        color: Vec4::new(0.9, 0.2, 0.1, 0.6),
        species: [0.0, 2.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    };
    world.add_liquid(beaker, 10e-6, &dose).expect("dose");
    world
        .set_shown_color(beaker, Some(Vec4::new(0.8, 0.1, 0.6, 0.5)))
        .expect("shown");
    let cup_keys = [
        (0.0, under_tap, 0.0),
        (3.0, under_tap, 0.0),
        (4.5, over_beaker, 0.0),
        (6.5, over_beaker, 105.0),
        (10.0, over_beaker, 105.0),
    ];
    let beaker_keys = [(0.0, at_beaker, 0.0), (10.0, at_beaker, 0.0)];
    let absolute = |rows: Vec<[f64; 8]>| -> Vec<[f64; 8]> {
        rows.into_iter()
            .map(|[t, x, y, z, qx, qy, qz, qw]| {
                [t, x + origin.x, y + origin.y, z + origin.z, qx, qy, qz, qw]
            })
            .collect()
    };
    world
        .feed_container_track(cup, &absolute(track(&cup_keys, 0.0)))
        .expect("track");
    world
        .feed_container_track(beaker, &absolute(track(&beaker_keys, 4.0)))
        .expect("track");
    world
}

/// Frame times that vary (30 to 144 Hz), seeded.
fn frames(n: usize) -> Vec<f64> {
    crate::random_frames(5, n, 1.0 / 144.0, 1.0 / 30.0)
}

/// Saves `model`'s lab scene at each of `at` (steps), loads it, and steps both 600 frames on.
fn restored_runs_on_bit_for_bit(model: FallingModel, at: &[usize]) {
    let world = restored_run_on_bit_for_bit(lab(model), at);
    // The scene did what it is there for: liquid fell, was caught and poured.
    let ledger = world.ledger();
    assert!(ledger.held > 0.0 && ledger.emitted > 0.0, "{ledger:?}");
}

/// Saves `world` at each of `at` (steps), loads it, and steps both 600 frames on; returns the
/// world at the last of `at`.
fn restored_run_on_bit_for_bit(mut world: World, at: &[usize]) -> World {
    let model = world.params().model;
    let dt = frames(at.iter().max().copied().unwrap_or(0) + 600);
    let mut done = 0;
    for &step in at {
        while done < step {
            world.step(dt[done]).expect("step");
            done += 1;
        }
        let bytes = world.save();
        let mut loaded = World::load(&bytes).expect("loads");
        assert!(loaded == world, "{model:?} at step {step}: loaded differs");
        assert_eq!(
            loaded.save(),
            bytes,
            "{model:?} at step {step}: saved again differs"
        );
        let mut original = world.clone();
        for (i, &h) in dt[step..step + 600].iter().enumerate() {
            let a = original.step(h).expect("step");
            let b = loaded.step(h).expect("step");
            assert_eq!(a, b, "{model:?} saved at {step}: step {i}'s stats differ");
        }
        assert!(
            loaded == original,
            "{model:?} saved at {step}: states differ after 600"
        );
        assert!(
            loaded.save() == original.save(),
            "{model:?} saved at {step}: bytes differ after 600 steps"
        );
    }
    world
}

#[test]
fn a_restored_lab_scene_steps_on_bit_for_bit_key_particles() {
    restored_runs_on_bit_for_bit(FallingModel::KeyParticles, &[0, 1, 250, 400]);
}

#[test]
fn a_restored_lab_scene_steps_on_bit_for_bit_dense_particles() {
    restored_runs_on_bit_for_bit(FallingModel::DenseParticles, &[0, 330]);
}

/// A cup under a tap running 0.2 L/s, saved while it overflows (held liquid above the rim,
/// more than the cavity's volume while it pours over).
#[test]
fn a_cup_saved_while_it_overflows_steps_on_bit_for_bit() {
    let mut world = World::new(WorldParams::default()).expect("params");
    world
        .add_tap(TapParams {
            position: Vec3::new(0.0, 0.3, 0.0),
            flow_rate: 2e-4,
            ..TapParams::default()
        })
        .expect("tap");
    let cavity = Arc::new(Cavity::cup(0.02, 0.04, 24).expect("cup"));
    let room = cavity.volume();
    let cup = world
        .add_container(ContainerParams {
            volume: room * 0.99,
            ..ContainerParams::new(cavity)
        })
        .expect("cup");
    let world = restored_run_on_bit_for_bit(world, &[60, 120]);
    assert!(world.ledger().spilled > 0.0, "it did not overflow");
    assert!(world.container(cup).expect("cup").volume() > 0.9 * room);
}

#[test]
fn handles_name_the_same_taps_and_containers_after_a_load() {
    let world = lab(FallingModel::KeyParticles);
    let loaded = World::load(&world.save()).expect("loads");
    let ids = |w: &World| {
        w.containers()
            .map(|(id, c)| (id, c.name().to_owned()))
            .collect::<Vec<_>>()
    };
    assert_eq!(ids(&loaded), ids(&world));
    let taps = |w: &World| w.taps().map(|(id, _)| id).collect::<Vec<_>>();
    assert_eq!(taps(&loaded), taps(&world));
    for (id, c) in world.containers() {
        assert_eq!(loaded.container(id).expect("same id").volume(), c.volume());
    }
}

fn reason(data: &[u8]) -> String {
    match World::load(data) {
        Err(PourError::BadSave { reason }) => reason,
        Ok(_) => panic!("loaded"),
        Err(e) => panic!("not BadSave: {e}"),
    }
}

#[test]
fn what_is_not_a_saved_world_of_this_version_is_refused_by_name() {
    let mut world = lab(FallingModel::KeyParticles);
    for _ in 0..120 {
        world.step(1.0 / 60.0).expect("step");
    }
    let bytes = world.save();
    assert!(reason(b"").contains("does not start"));
    assert!(reason(b"{\"json\": true}").contains("does not start"));
    let mut newer = bytes.clone();
    newer[8..12].copy_from_slice(&(FORMAT_VERSION + 1).to_le_bytes());
    let why = reason(&newer);
    assert!(
        why.contains(&format!("version {}", FORMAT_VERSION + 1)),
        "{why}"
    );
    for cut in [16, 17, bytes.len() / 2, bytes.len() - 1] {
        assert!(reason(&bytes[..cut]).contains("checksum"), "cut at {cut}");
    }
    let mut longer = bytes.clone();
    longer.push(0);
    assert!(reason(&longer).contains("checksum"));
    for at in [16, 100, bytes.len() / 3, bytes.len() - 1] {
        let mut flipped = bytes.clone();
        flipped[at] ^= 0x10;
        assert!(reason(&flipped).contains("checksum"), "bit flipped at {at}");
    }
    let message = World::load(&bytes[..20]).expect_err("refused").to_string();
    assert!(
        message.starts_with("data is not a saved world"),
        "{message}"
    );
}

/// A small world of every part (a tap of a species, a cup on a filtered, turning track, falling
/// liquid, droplets, a hole) saved by format version 2: what `tests/data/saved_v2.pourkit`
/// holds.
fn golden_world() -> World {
    let mut world = World::new(WorldParams {
        spread: 0.05,
        particles_per_ml: 20.0,
        ..WorldParams::default()
    })
    .expect("params");
    let acid = world.add_species("acid").expect("species");
    let mut tap = TapParams {
        position: Vec3::new(0.0, 0.3, 0.0),
        ..TapParams::default()
    };
    tap.species[acid] = 10.0;
    world.add_tap(tap).expect("tap");
    let cup = world
        .add_container(ContainerParams {
            pose: Pose::try_new(Vec3::new(0.0, 0.1, 0.0), Quat::IDENTITY).expect("pose"),
            volume: 20e-6,
            track: TrackParams {
                filter: Some(OneEuroParams::default()),
                ..TrackParams::default()
            },
            holes: vec![Hole {
                centre: Vec3::new(0.03, 0.01, 0.0),
                normal: Vec3::X,
                radius: 0.002,
            }],
            ..ContainerParams::new(Arc::new(Cavity::cup(0.03, 0.08, 12).expect("cup")))
        })
        .expect("cup");
    for i in 0..40 {
        let t = f64::from(i) / 60.0;
        let turn = Quat::from_rotation_y(3.0 * t as f32);
        world
            .feed_container_pose(cup, t, Vec3::new(0.01 * t as f32, 0.1, 0.0), turn)
            .expect("pose");
        world.step(1.0 / 60.0).expect("step");
    }
    world
}

/// The format's promise: what this version wrote, this version loads, exactly. A change to the
/// saved state's layout fails this test: bump `FORMAT_VERSION` and write the file anew
/// (`POURKIT_WRITE_SAVED=1 cargo test -p pourkit --test it format_version_2`, renamed for the
/// version).
#[test]
fn a_file_saved_by_format_version_2_loads_and_saves_again_unchanged() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/saved_v2.pourkit");
    if std::env::var_os("POURKIT_WRITE_SAVED").is_some() {
        std::fs::write(path, golden_world().save()).expect("write");
    }
    let bytes = std::fs::read(path).expect("tests/data/saved_v2.pourkit");
    assert_eq!(
        FORMAT_VERSION, 2,
        "a new format version: write its file and test it here"
    );
    let world = World::load(&bytes).expect("version 2 loads");
    assert!(world.save() == bytes, "saved again, the bytes differ");
    assert!(world.key_particle_count() > 0 && world.containers().count() == 1);
}
