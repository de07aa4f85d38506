//! A world saved whole and loaded back: [`World::save`] and [`World::load`].
//!
//! The format: 8 bytes of magic (`pourkit\0`), the format version (`u32`, little-endian), the
//! CRC-32 (IEEE) of the payload (`u32`, little-endian), then the payload, the world's state in
//! postcard's encoding (serde derives on the state's types). What the state makes (the
//! broadphase, each cavity's parry mesh and rim measures, the containers' caches of pure
//! functions) is not saved but made again on load, as it was made the first time, so a loaded
//! world steps on bit for bit as the saved one does.
//!
//! A file is loaded only by the format version that wrote it: any change to the state's layout
//! bumps [`FORMAT_VERSION`], and a file of another version is refused by name. The checksum
//! refuses a corrupted or truncated file before it is decoded; what decodes is then checked
//! as the world's own methods check their arguments (parameters, meshes, poses, tracks, holes,
//! species, counts), so a hand-made file cannot put a world in a state that no calls could.

use super::{NOMINAL_FIRST_STEP, Origin, World, local_ground};
use crate::error::PourError;
use crate::handles::ContainerId;
use crate::limits;

/// The first bytes of every saved world.
const MAGIC: [u8; 8] = *b"pourkit\0";
/// Magic, version and checksum: the bytes before the payload.
const HEADER: usize = 16;

/// The version of the saved-world format this pourkit writes and the only one it loads. It
/// changes whenever the saved state's layout does (2: falling liquid carries its source, and
/// the world its journal of transfers, events and marks).
pub const FORMAT_VERSION: u32 = 2;

fn bad(reason: impl Into<String>) -> PourError {
    PourError::BadSave {
        reason: reason.into(),
    }
}

/// `error` of the saved `part`, as a refusal of the whole file (a refusal of the part already
/// as one gives its reason alone).
fn in_part(part: &str) -> impl FnOnce(PourError) -> PourError + '_ {
    move |error| match error {
        PourError::BadSave { reason } => bad(format!("{part}: {reason}")),
        error => bad(format!("{part}: {error}")),
    }
}

impl World {
    /// The whole state of the world as bytes that [`World::load`] turns back into it: stepped
    /// alike, the loaded world and this one stay equal bit for bit. Handles ([`TapId`],
    /// [`ContainerId`]) name the same taps and containers in the loaded world.
    ///
    /// The bytes are this version's format ([`FORMAT_VERSION`]): a pourkit of another format
    /// version refuses them.
    ///
    /// ```
    /// use pourkit::{TapParams, World, WorldParams};
    /// let mut world = World::new(WorldParams::default())?;
    /// world.add_tap(TapParams::default())?;
    /// world.step(1.0 / 60.0)?;
    /// let mut copy = World::load(&world.save())?;
    /// for _ in 0..30 {
    ///     world.step(1.0 / 60.0)?;
    ///     copy.step(1.0 / 60.0)?;
    /// }
    /// assert!(copy == world && copy.save() == world.save());
    /// # Ok::<(), pourkit::PourError>(())
    /// ```
    ///
    /// [`TapId`]: crate::TapId
    #[must_use]
    pub fn save(&self) -> Vec<u8> {
        let mut out = Vec::with_capacity(HEADER + 4096);
        out.extend_from_slice(&MAGIC);
        out.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
        out.extend_from_slice(&[0; 4]);
        // Every part of the state is plain data of known length, which postcard always encodes.
        #[allow(clippy::expect_used)]
        let mut out = postcard::to_extend(self, out).expect("a world's state always encodes");
        let crc = crc32fast::hash(&out[HEADER..]);
        out[12..HEADER].copy_from_slice(&crc.to_le_bytes());
        out
    }

    /// A world from bytes that [`World::save`] wrote.
    ///
    /// # Errors
    /// [`PourError::BadSave`], saying why, for bytes that are not a saved world (no magic),
    /// were written by another format version, are corrupted or cut short (the checksum), or
    /// decode to a state no world can be in (a parameter out of its range, a bad mesh, pose or
    /// track, a count past its limit, a handle that names nothing).
    pub fn load(data: &[u8]) -> Result<Self, PourError> {
        if data.len() < HEADER || data[..8] != MAGIC {
            return Err(bad("it does not start as a saved pourkit world does"));
        }
        let version = u32::from_le_bytes([data[8], data[9], data[10], data[11]]);
        if version != FORMAT_VERSION {
            return Err(bad(format!(
                "it was saved in format version {version}; this pourkit reads version \
                 {FORMAT_VERSION} only"
            )));
        }
        let crc = u32::from_le_bytes([data[12], data[13], data[14], data[15]]);
        let payload = &data[HEADER..];
        if crc32fast::hash(payload) != crc {
            return Err(bad(
                "its checksum does not match: it is corrupted or cut short",
            ));
        }
        // Allocation is bounded by `data`: every element decoded takes at least a byte of it, and
        // serde reserves at most 1 MiB ahead of what has decoded.
        let (mut world, rest): (Self, _) = postcard::take_from_bytes(payload)
            .map_err(|e| bad(format!("it does not decode: {e}")))?;
        if !rest.is_empty() {
            return Err(bad(format!("{} bytes follow the world", rest.len())));
        }
        world.restore()?;
        Ok(world)
    }

    /// Checks a decoded world as its methods check their arguments, and makes what is not
    /// saved.
    fn restore(&mut self) -> Result<(), PourError> {
        if let Some(at) = super::finite::first_not_finite(self) {
            return Err(bad(format!("a number is not finite: {at}")));
        }
        self.params.validate().map_err(in_part("params"))?;
        self.time.check_loaded("time").map_err(in_part("time"))?;
        if self.last_step != NOMINAL_FIRST_STEP {
            limits::DT
                .check(f64::from(self.last_step))
                .map_err(in_part("last step"))?;
        }
        let origin = self.origin.at();
        if self.origin != Origin::new(Some(origin)) && self.origin != Origin::default() {
            return Err(bad(format!("origin {origin} is not fixed")));
        }
        limits::POSITION
            .check_point("origin", origin)
            .map_err(in_part("origin"))?;
        if self.ground != super::Ground::new(local_ground(self.params.ground_height, self.origin)) {
            return Err(bad("the ground is not at the height its parameters give"));
        }
        self.species.check_loaded().map_err(in_part("species"))?;
        for (id, tap) in &self.taps {
            tap.check_loaded(&self.species)
                .map_err(in_part(&format!("tap {id}")))?;
        }
        for (id, c) in &mut self.containers {
            c.restore(&self.species)
                .map_err(in_part(&format!("container {id}")))?;
        }
        let containers = &self.containers;
        let known = |id: ContainerId| containers.contains_key(id);
        self.streams
            .check_loaded(&known, &self.species)
            .map_err(in_part("streams"))?;
        self.dense
            .check_loaded(&known, &self.species)
            .map_err(in_part("dense particles"))?;
        let holds = |id: ContainerId| containers.get(id).map(|c| c.cavity().volume());
        self.journal
            .check_loaded(&holds)
            .map_err(in_part("journal"))?;
        let flying = self.particles_in_flight();
        if flying > limits::MAX_PARTICLES {
            return Err(bad(format!(
                "{flying} particles in flight, at most {} allowed",
                limits::MAX_PARTICLES
            )));
        }
        for (what, total) in [
            ("initial", self.initial),
            ("emitted", self.emitted),
            ("spilled", self.spilled),
        ] {
            total.check_loaded(what).map_err(in_part("ledger"))?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use std::sync::Arc;

    use glam::{Quat, Vec3};

    use super::*;
    use crate::container::{Cavity, Container, ContainerParams};
    use crate::params::{TapParams, WorldParams};
    use crate::pose::Pose;

    /// A world with a tap, a cup under it and liquid falling.
    fn world() -> World {
        let mut world = World::new(WorldParams::default()).expect("params");
        world.add_tap(TapParams::default()).expect("tap");
        let cup = Arc::new(Cavity::cup(0.04, 0.1, 16).expect("cup"));
        world
            .add_container(ContainerParams {
                pose: Pose::try_new(Vec3::new(0.0, 0.05, 0.0), Quat::IDENTITY).expect("pose"),
                ..ContainerParams::new(cup)
            })
            .expect("cup");
        for _ in 0..20 {
            world.step(1.0 / 60.0).expect("step");
        }
        assert!(world.key_particle_count() > 0);
        world
    }

    /// Why `world`, saved, is refused on load.
    fn refused(world: &World) -> String {
        match World::load(&world.save()) {
            Err(PourError::BadSave { reason }) => reason,
            other => panic!("not refused as BadSave: {other:?}"),
        }
    }

    #[test]
    fn states_no_calls_reach_are_refused_by_what_is_wrong() {
        let mut nan = world();
        nan.streams
            .particles_mut()
            .next()
            .expect("one")
            .motion
            .position
            .y = f32::NAN;
        let why = refused(&nan);
        assert!(
            why.contains("not finite") && why.contains("motion.position"),
            "{why}"
        );

        let mut negative = world();
        negative.initial = crate::ledger::Total::from(-1.0);
        assert!(refused(&negative).contains("ledger"));

        let mut stray = world();
        let (id, _) = stray.containers.iter().next().expect("cup");
        stray.containers.remove(id);
        let c = Container::new(ContainerParams::new(Arc::new(
            Cavity::cup(0.04, 0.1, 16).expect("cup"),
        )))
        .expect("container");
        stray.containers.insert(c);
        for p in stray.streams.particles_mut() {
            p.at.inside = Some(id);
        }
        assert!(refused(&stray).contains("names a container"));

        let mut params = world();
        params.params.join_distance = 100.0;
        assert!(refused(&params).starts_with("params: join_distance"));

        let mut loose = world();
        loose.origin = Origin::new(Some(glam::DVec3::splat(1e9)));
        assert!(refused(&loose).starts_with("origin:"));

        let mut budget = world();
        budget.params.max_particles = 0;
        assert!(refused(&budget).starts_with("params:"));
    }
}
