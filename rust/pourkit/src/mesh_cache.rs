//! [`MeshCache`]: the last mesh made for one owner (a container's held liquid), kept with the
//! key of everything that determined it, so that a frame whose inputs did not change gets the
//! same mesh back without building it again.
//!
//! The key is a list of 64-bit words that the mesher writes (each input's bits: poses, levels,
//! colours, options), so equal keys mean bit-for-bit equal inputs and hence a bit-for-bit equal
//! mesh. One entry per owner: a new key replaces the old mesh, so the memory held is one mesh
//! per container whatever the callers ask. The entry sits behind a mutex because meshers only
//! read the world (`&World`, possibly from several threads); it is held only to compare and to
//! swap, never while a mesh is built, and a contended or poisoned lock only skips the cache.

use std::sync::{Arc, Mutex};

use crate::mesh::MeshBuffers;

/// A mesh and the number of the build that made it.
#[derive(Debug, Clone)]
pub struct CachedMesh {
    /// The mesh, shared with the cache (clone the buffers to own them).
    pub mesh: Arc<MeshBuffers>,
    /// Counts the builds of this owner's mesh: unchanged from one call to the next when the
    /// mesh was reused, so a caller that keeps the last one it drew can skip an upload.
    pub generation: u64,
}

#[derive(Debug, Default)]
struct Entry {
    key: Vec<u64>,
    mesh: Option<CachedMesh>,
    /// Builds so far (the next mesh's generation less one).
    builds: u64,
}

/// The last mesh of one owner and its key (see the module's notes). Cloning copies the entry
/// (the mesh is shared, not copied); it is never part of the owner's state (not compared, not
/// saved).
#[derive(Debug, Default)]
pub struct MeshCache {
    entry: Mutex<Entry>,
}

impl Clone for MeshCache {
    fn clone(&self) -> Self {
        let entry = match self.entry.try_lock() {
            Ok(e) => Entry {
                key: e.key.clone(),
                mesh: e.mesh.clone(),
                builds: e.builds,
            },
            Err(_) => Entry::default(),
        };
        Self {
            entry: Mutex::new(entry),
        }
    }
}

impl MeshCache {
    /// The mesh for `key`: the kept one if it was made for this key, else `build()`'s, kept in
    /// its place (with the next generation).
    pub fn get_or_build(&self, key: &[u64], build: impl FnOnce() -> MeshBuffers) -> CachedMesh {
        if let Ok(entry) = self.entry.try_lock()
            && let Some(kept) = entry.mesh.as_ref().filter(|_| entry.key == key)
        {
            return kept.clone();
        }
        let mesh = Arc::new(build());
        match self.entry.try_lock() {
            Ok(mut entry) => {
                entry.builds += 1;
                let made = CachedMesh {
                    mesh,
                    generation: entry.builds,
                };
                entry.key.clear();
                entry.key.extend_from_slice(key);
                entry.mesh = Some(made.clone());
                made
            }
            // Another thread holds the entry: hand this mesh out uncached.
            Err(_) => CachedMesh {
                mesh,
                generation: 0,
            },
        }
    }

    /// Drops the kept mesh (the generation count goes on).
    pub fn clear(&self) {
        if let Ok(mut entry) = self.entry.lock() {
            entry.key.clear();
            entry.mesh = None;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;

    fn mesh(x: f32) -> MeshBuffers {
        MeshBuffers {
            positions: vec![Vec3::splat(x)],
            ..MeshBuffers::default()
        }
    }

    #[test]
    fn same_key_reuses_a_new_key_rebuilds_and_releases_the_old_mesh() {
        let cache = MeshCache::default();
        let mut builds = 0;
        let first = cache.get_or_build(&[1, 2], || {
            builds += 1;
            mesh(1.0)
        });
        let again = cache.get_or_build(&[1, 2], || {
            builds += 1;
            mesh(9.0)
        });
        assert_eq!(builds, 1);
        assert!(Arc::ptr_eq(&first.mesh, &again.mesh));
        assert_eq!(first.generation, again.generation);
        let other = cache.get_or_build(&[1, 3], || mesh(2.0));
        assert_eq!(other.mesh.positions[0], Vec3::splat(2.0));
        assert_eq!(other.generation, first.generation + 1);
        // One mesh kept: the first is held only by this test now.
        drop(again);
        assert_eq!(Arc::strong_count(&first.mesh), 1);
        let cloned = cache.clone();
        assert!(Arc::ptr_eq(
            &cloned.get_or_build(&[1, 3], || mesh(5.0)).mesh,
            &other.mesh
        ));
        cache.clear();
        assert_eq!(Arc::strong_count(&other.mesh), 2); // `other` and the clone's entry
        let rebuilt = cache.get_or_build(&[1, 3], || mesh(2.0));
        assert_eq!(rebuilt.generation, other.generation + 1);
    }
}
