//! What a batch of scenes loads once: the parts of each mesh file (and of the bundled
//! bunny) and each texture, shared by every scene that names them.
//!
//! Keys are canonical paths, so `a/../m.obj` and `m.obj` are one file. Only successes are
//! kept: a file that failed to load is tried again by the next scene that names it (and
//! fails the same way, with its own message). Each key has its own lock, so two threads
//! asking for one file load it once, and threads asking for different files do not wait
//! for each other. Nothing is evicted: a batch holds every distinct mesh and texture it
//! met until it ends.

use std::collections::HashMap;
use std::hash::Hash;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex, PoisonError};

use super::SharedFile;
use crate::error::Result;
use crate::scene::MeshNormals;

/// The meshes and textures loaded so far, by file.
#[derive(Default)]
pub(crate) struct LoadCache {
    meshes: Memo<MeshKey, SharedFile>,
    textures: Memo<PathBuf, image::RgbaImage>,
    alpha_maps: Memo<PathBuf, image::GrayImage>,
}

/// A mesh file by canonical path and the normals it was loaded with, or the bundled bunny
/// (whose normals are its file's whatever the mode).
#[derive(Clone, PartialEq, Eq, Hash)]
enum MeshKey {
    File(PathBuf, MeshNormals),
    Bunny,
}

impl LoadCache {
    /// The mesh file at `path` with `normals`, loaded by `load` the first time.
    pub(crate) fn mesh(
        &self,
        path: &Path,
        normals: MeshNormals,
        load: impl FnOnce() -> Result<SharedFile>,
    ) -> Result<Arc<SharedFile>> {
        self.meshes
            .get(MeshKey::File(canonical(path), normals), load)
    }

    /// The parts of the bundled bunny, built by `load` the first time.
    pub(crate) fn bunny(
        &self,
        load: impl FnOnce() -> Result<SharedFile>,
    ) -> Result<Arc<SharedFile>> {
        self.meshes.get(MeshKey::Bunny, load)
    }

    /// The texture at `path`, decoded by `load` the first time.
    pub(crate) fn texture(
        &self,
        path: &Path,
        load: impl FnOnce() -> Result<image::RgbaImage>,
    ) -> Result<Arc<image::RgbaImage>> {
        self.textures.get(canonical(path), load)
    }

    /// The alpha map (MTL `map_d`) at `path`, decoded by `load` the first time.
    pub(crate) fn alpha_map(
        &self,
        path: &Path,
        load: impl FnOnce() -> Result<image::GrayImage>,
    ) -> Result<Arc<image::GrayImage>> {
        self.alpha_maps.get(canonical(path), load)
    }

    /// How many distinct mesh files (the bunny counted as one) and textures are held.
    #[cfg(test)]
    pub(crate) fn counts(&self) -> (usize, usize) {
        (self.meshes.len(), self.textures.len())
    }
}

/// The canonical form of `path`, or `path` itself when it has none (a missing file: its
/// load fails and nothing is kept under it).
fn canonical(path: &Path) -> PathBuf {
    std::fs::canonicalize(path).unwrap_or_else(|_| path.to_path_buf())
}

/// One key's value: empty until computed, locked while it is computed.
type Slot<V> = Arc<Mutex<Option<Arc<V>>>>;

/// Values computed once per key, each key behind its own lock.
struct Memo<K, V> {
    slots: Mutex<HashMap<K, Slot<V>>>,
}

impl<K, V> Default for Memo<K, V> {
    fn default() -> Self {
        Memo {
            slots: Mutex::new(HashMap::new()),
        }
    }
}

impl<K: Eq + Hash, V> Memo<K, V> {
    fn get(&self, key: K, compute: impl FnOnce() -> Result<V>) -> Result<Arc<V>> {
        // A panic while a lock was held leaves at worst an empty slot: recover the guard.
        let slot = {
            let mut slots = self.slots.lock().unwrap_or_else(PoisonError::into_inner);
            slots.entry(key).or_default().clone()
        };
        let mut value = slot.lock().unwrap_or_else(PoisonError::into_inner);
        if let Some(v) = value.as_ref() {
            return Ok(v.clone());
        }
        let v = Arc::new(compute()?);
        *value = Some(v.clone());
        Ok(v)
    }

    #[cfg(test)]
    fn len(&self) -> usize {
        let slots = self.slots.lock().unwrap_or_else(PoisonError::into_inner);
        slots
            .values()
            .filter(|s| s.lock().unwrap_or_else(PoisonError::into_inner).is_some())
            .count()
    }
}
