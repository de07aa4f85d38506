//! Fuzzes `World::load`, the reader of bytes from anywhere: a saved world of every feature
//! (taps, containers on filtered tracks holding liquid of two species, falling key particles,
//! splash droplets, a hole, random spread) is edited by the fuzzer's bytes (bytes flipped, set,
//! inserted, removed, floats overwritten, the file cut), its checksum mended so the edits
//! reach the decoder and the checks past it (or, in `raw` mode, the fuzzer's bytes handed over
//! as they are). Then:
//!
//! - nothing panics, aborts or allocates without bound (libFuzzer's RSS limit);
//! - a refusal is `PourError::BadSave` and nothing else;
//! - a world that loads saves to bytes that load to an equal world, and steps (each step an
//!   `Ok` or an `Err`, never a panic).

#![no_main]

use std::sync::{Arc, OnceLock};

use arbitrary::Arbitrary;
use libfuzzer_sys::fuzz_target;
use pourkit::glam::{Quat, Vec3};
use pourkit::{
    Cavity, ContainerParams, Hole, OneEuroParams, Pose, PourError, TapParams, TrackParams, World,
    WorldParams,
};

/// Bytes before the payload (magic, version, checksum), as `World::save` writes them.
const HEADER: usize = 16;

#[derive(Arbitrary, Debug)]
enum Edit {
    Flip { at: u32, mask: u8 },
    Set { at: u32, value: u8 },
    Insert { at: u32, bytes: Vec<u8> },
    Remove { at: u32, len: u16 },
    Float { at: u32, value: f32 },
    Double { at: u32, value: f64 },
}

#[derive(Arbitrary, Debug)]
struct Input {
    /// Hand `data` to the loader as it is instead of editing the saved world.
    raw: bool,
    data: Vec<u8>,
    edits: Vec<Edit>,
    /// Keep only this many bytes.
    cut: Option<u32>,
    /// Steps to take with a world that loads.
    steps: u8,
}

/// A small world with every feature on, stepped until liquid falls, splashes and is held.
fn saved() -> &'static [u8] {
    static SAVED: OnceLock<Vec<u8>> = OnceLock::new();
    SAVED.get_or_init(|| {
        let params = WorldParams {
            spread: 0.05,
            particles_per_ml: 20.0,
            ..WorldParams::default()
        };
        let mut world = World::new(params).expect("params");
        let acid = world.add_species("acid").expect("species");
        let mut tap = TapParams {
            position: Vec3::new(0.0, 0.3, 0.0),
            ..TapParams::default()
        };
        tap.species[acid] = 10.0;
        world.add_tap(tap).expect("tap");
        let cup = Arc::new(Cavity::cup(0.03, 0.08, 12).expect("cup"));
        let filtered = TrackParams {
            filter: Some(OneEuroParams::default()),
            ..TrackParams::default()
        };
        let id = world
            .add_container(ContainerParams {
                pose: Pose::try_new(Vec3::new(0.0, 0.1, 0.0), Quat::IDENTITY).expect("pose"),
                volume: 20e-6,
                track: filtered,
                holes: vec![Hole {
                    centre: Vec3::new(0.03, 0.01, 0.0),
                    normal: Vec3::X,
                    radius: 0.002,
                }],
                ..ContainerParams::new(cup)
            })
            .expect("cup");
        for i in 0..40 {
            let t = f64::from(i) / 60.0;
            let turn = Quat::from_rotation_y(3.0 * t as f32);
            world
                .feed_container_pose(id, t, Vec3::new(0.01 * t as f32, 0.1, 0.0), turn)
                .expect("pose");
            world.step(1.0 / 60.0).expect("step");
        }
        world.save()
    })
}

fn edited(input: &Input) -> Vec<u8> {
    if input.raw {
        return input.data.clone();
    }
    let mut bytes = saved().to_vec();
    for edit in &input.edits {
        let n = bytes.len().max(1);
        match edit {
            Edit::Flip { at, mask } => {
                if let Some(b) = bytes.get_mut(*at as usize % n) {
                    *b ^= mask;
                }
            }
            Edit::Set { at, value } => {
                if let Some(b) = bytes.get_mut(*at as usize % n) {
                    *b = *value;
                }
            }
            Edit::Insert { at, bytes: more } => {
                let at = (*at as usize % n).min(bytes.len());
                bytes.splice(at..at, more.iter().copied());
            }
            Edit::Remove { at, len } => {
                let at = (*at as usize % n).min(bytes.len());
                let end = (at + usize::from(*len)).min(bytes.len());
                bytes.drain(at..end);
            }
            Edit::Float { at, value } => write(&mut bytes, *at, &value.to_le_bytes()),
            Edit::Double { at, value } => write(&mut bytes, *at, &value.to_le_bytes()),
        }
    }
    if let Some(cut) = input.cut {
        bytes.truncate(cut as usize);
    }
    if bytes.len() >= HEADER {
        let crc = crc32fast::hash(&bytes[HEADER..]);
        bytes[12..HEADER].copy_from_slice(&crc.to_le_bytes());
    }
    bytes
}

fn write(bytes: &mut [u8], at: u32, value: &[u8]) {
    let n = bytes.len().max(1);
    let at = at as usize % n;
    if let Some(slot) = bytes.get_mut(at..at + value.len()) {
        slot.copy_from_slice(value);
    }
}

fuzz_target!(|input: Input| {
    let bytes = edited(&input);
    match World::load(&bytes) {
        Ok(mut world) => {
            let again = World::load(&world.save()).expect("a loaded world's save loads");
            assert!(
                again == world,
                "a loaded world's save loads to another world"
            );
            for _ in 0..input.steps % 16 {
                let _ = world.step(1.0 / 60.0);
            }
        }
        Err(PourError::BadSave { .. }) => {}
        Err(other) => panic!("load refused with {other:?}, not BadSave"),
    }
});
