//! The repository files that commands read by default, built into the binary so that an
//! installed `blinn-phong` works from any directory: the tutorial's step scenes of
//! `tutorial claims`, the flicker scenes of `tutorial flicker`, the scenes (and their texture) of `legacy-report`, the textured crate of
//! `accuracy`. The files under `assets/` stay the source of truth: `include_bytes!` reads
//! them when the crate is built. (The bunny, the default scene, the frontier and the GLSL are
//! embedded where they are used.)
//!
//! Scene files name their meshes and textures by relative path, and the loaders read files,
//! so [`Bundled::extract`] writes the bundle out into a fresh temporary folder, at the
//! repository's paths, for as long as the command needs it.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU32, Ordering};

use crate::error::{Error, Result};

macro_rules! bundle {
    ($($path:literal),* $(,)?) => {
        &[$(($path, include_bytes!(concat!(env!("CARGO_MANIFEST_DIR"), "/", $path)))),*]
    };
}

/// Every bundled file: its path in the repository, and its bytes.
pub(crate) const FILES: &[(&str, &[u8])] = bundle![
    "assets/scenes/tutorial/01-ambient.toml",
    "assets/scenes/tutorial/02-diffuse.toml",
    "assets/scenes/tutorial/03-phong-specular.toml",
    "assets/scenes/tutorial/04-blinn-phong.toml",
    "assets/scenes/tutorial/04-specular-guard.toml",
    "assets/scenes/tutorial/05-combination.toml",
    "assets/scenes/tutorial/06-flat-duplicate.toml",
    "assets/scenes/tutorial/07-flat-geometry.toml",
    "assets/scenes/tutorial/08-gouraud.toml",
    "assets/scenes/tutorial/09-phong-shading.toml",
    "assets/scenes/tutorial/flicker-coarse.toml",
    "assets/scenes/tutorial/flicker-fine.toml",
    "assets/scenes/fixed-function-eye-space.toml",
    "assets/scenes/fixed-function-infinite-viewer.toml",
    "assets/scenes/fixed-function-texture-specular.toml",
    "assets/scenes/fixed-function-vertex-clamp.toml",
    "assets/scenes/fixed-function-flat.toml",
    "assets/scenes/fixed-function-spot.toml",
    "assets/textures/checker.png",
    "assets/models/crate.obj",
    "assets/models/crate.mtl",
    "assets/textures/crate.png",
];

/// The bundled files written out under a temporary folder, at their repository paths;
/// the folder is removed on drop.
pub(crate) struct Bundled {
    root: PathBuf,
}

impl Bundled {
    /// Writes every bundled file into a new folder of the temporary directory.
    pub(crate) fn extract() -> Result<Bundled> {
        static COUNTER: AtomicU32 = AtomicU32::new(0);
        let n = COUNTER.fetch_add(1, Ordering::Relaxed);
        let root =
            std::env::temp_dir().join(format!("blinn-phong-bundled-{}-{n}", std::process::id()));
        // A folder of that name is a leftover of a process that had this id.
        let _ = std::fs::remove_dir_all(&root);
        let bundled = Bundled { root };
        for (path, bytes) in FILES {
            let file = bundled.root.join(path);
            if let Some(dir) = file.parent() {
                std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
            }
            std::fs::write(&file, bytes).map_err(|e| Error::io(&file, e))?;
        }
        Ok(bundled)
    }

    /// The folder that stands for the repository's root.
    pub(crate) fn root(&self) -> &Path {
        &self.root
    }

    /// Where the bundled file at `path` (a repository path, as in [`FILES`]) lies.
    pub(crate) fn path(&self, path: &str) -> PathBuf {
        assert!(
            FILES.iter().any(|(p, _)| *p == path),
            "{path} is not bundled"
        );
        self.root.join(path)
    }
}

impl Drop for Bundled {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.root);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::Scene;
    use crate::scene::load::LoadedScene;

    #[test]
    fn every_bundled_scene_loads_from_the_bundle_alone() {
        let b = Bundled::extract().unwrap();
        let scenes: Vec<_> = FILES.iter().filter(|(p, _)| p.ends_with(".toml")).collect();
        // The ten tutorial steps, the two flicker scenes, the six fixed-function scenes.
        assert_eq!(scenes.len(), 18);
        for (path, _) in scenes {
            let scene = Scene::load(&b.path(path)).unwrap();
            // Every mesh and texture it names is in the bundle, not in the repository.
            for f in scene.objects.iter().filter_map(|o| match &o.shape {
                crate::scene::Shape::Mesh(m) => Some(m.clone()),
                _ => None,
            }) {
                assert!(f.starts_with(b.root()), "{path}: {}", f.display());
            }
            LoadedScene::load(scene).unwrap_or_else(|e| panic!("{path}: {e}"));
        }
        let root = b.root().to_path_buf();
        drop(b);
        assert!(!root.exists(), "{} left behind", root.display());
    }

    #[test]
    fn the_bundled_crate_brings_its_material_and_texture() {
        let b = Bundled::extract().unwrap();
        let text = "[[object]]\nmesh = \"assets/models/crate.obj\"\n";
        let scene = Scene::from_toml_str(text, b.root(), Path::new("crate")).unwrap();
        let loaded = LoadedScene::load(scene).unwrap();
        let texture = loaded.objects[0].texture.as_ref().expect("crate.png");
        let file = image::open(b.path("assets/textures/crate.png")).unwrap();
        assert_eq!(texture.dimensions(), (file.width(), file.height()));
    }
}
