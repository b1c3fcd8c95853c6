//! Batch rendering (`crate::lab::batch`): a bad scene among good ones, the order and
//! content of what it yields against one render per scene, the shared mesh and texture
//! cache, the list of scenes, shards and output names.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use crate::backend::{Backend, Backends};
use crate::lab::batch::{self, BatchOptions, Shard};
use crate::scene::Scene;
use crate::scene::load::{LoadCache, LoadedScene};

use super::common::{ROOT, TempDir, device};

/// A 40x30 scene of the bundled crate (OBJ, MTL and texture) turned by `yaw` degrees.
fn crate_scene(yaw: f64) -> String {
    let obj = Path::new(ROOT).join("assets/models/crate.obj");
    format!(
        "[output]\nwidth = 40\nheight = 30\n[[object]]\nmesh = {:?}\nrotate_deg = [30.0, {yaw}, 0.0]\n",
        obj.display().to_string()
    )
}

/// A 40x30 scene of a sphere.
const SPHERE: &str = "[output]\nwidth = 40\nheight = 30\n[[object]]\nprimitive = \"sphere\"\nsegments = 12\nrings = 6\n";

/// Four scene files, the third not a scene at all.
fn scenes(dir: &TempDir) -> Vec<PathBuf> {
    vec![
        dir.write("a.toml", crate_scene(-40.0)),
        dir.write("b.toml", SPHERE),
        dir.write("c.toml", "this is not TOML ="),
        dir.write("d.toml", crate_scene(20.0)),
    ]
}

/// One render of `path` on its own: its own load and its own renderer.
fn single(path: &Path) -> image::RgbaImage {
    let loaded = LoadedScene::load(Scene::load(path).unwrap()).unwrap();
    Backends::new(device())
        .render(Backend::Gl, &loaded)
        .unwrap()
}

fn run(paths: &[PathBuf], jobs: usize) -> Vec<batch::Rendered> {
    let mut out = Vec::new();
    let options = BatchOptions {
        backend: Backend::Gl,
        jobs,
    };
    batch::render_scenes(paths, &device(), &options, Scene::load, |r| out.push(r))
        .unwrap_or_else(|e| panic!("no context for the batch (these tests need EGL): {e}"));
    out
}

#[test]
fn a_bad_scene_is_reported_and_the_others_match_single_renders() {
    let dir = TempDir::new("batch");
    let paths = scenes(&dir);
    for jobs in [1, 3] {
        let out = run(&paths, jobs);
        let order: Vec<usize> = out.iter().map(|r| r.index).collect();
        assert_eq!(
            order,
            [0, 1, 2, 3],
            "jobs {jobs}: in the order of the paths"
        );
        for (r, path) in out.iter().zip(&paths) {
            assert_eq!(&r.path, path);
            if path.ends_with("c.toml") {
                let e = r.image.as_ref().expect_err("c.toml is not a scene");
                assert!(e.to_string().contains("c.toml"), "{e}");
                continue;
            }
            let image = r.image.as_ref().unwrap_or_else(|e| panic!("{e}"));
            assert_eq!(image.dimensions(), (40, 30));
            assert!(
                image.as_raw() == single(path).as_raw(),
                "jobs {jobs}: {} differs from its single render",
                path.display()
            );
        }
        // The two crates differ: each scene got its own image, not the last one drawn.
        let (a, d) = (
            out[0].image.as_ref().unwrap(),
            out[3].image.as_ref().unwrap(),
        );
        assert_ne!(a.as_raw(), d.as_raw());
    }
}

#[test]
fn a_mesh_and_its_texture_are_loaded_once_for_all_scenes() {
    let dir = TempDir::new("batch-cache");
    let paths = scenes(&dir);
    let cache = LoadCache::default();
    let load = |p: &Path| LoadedScene::load_cached(Scene::load(p).unwrap(), &cache).unwrap();
    let (a, b, d) = (load(&paths[0]), load(&paths[1]), load(&paths[3]));
    assert!(Arc::ptr_eq(&a.objects[0].mesh, &d.objects[0].mesh));
    let texture = |s: &LoadedScene| s.objects[0].texture.clone().expect("the crate's texture");
    assert!(Arc::ptr_eq(&texture(&a), &texture(&d)));
    assert!(b.objects[0].texture.is_none());
    // One mesh file and one texture; the sphere is built, not cached.
    assert_eq!(cache.counts(), (1, 1));
    // The same file by another path is the same entry.
    let other = dir.write(
        "sub/e.toml",
        crate_scene(0.0).replace("models/crate.obj", "models/../models/crate.obj"),
    );
    let e = load(&other);
    assert!(Arc::ptr_eq(&a.objects[0].mesh, &e.objects[0].mesh));
    assert_eq!(cache.counts(), (1, 1));
    // And a cached load is the load without a cache.
    let plain = LoadedScene::load(Scene::load(&paths[0]).unwrap()).unwrap();
    assert_eq!(*plain.objects[0].mesh, *a.objects[0].mesh);
    assert_eq!(plain.objects[0].model, a.objects[0].model);
}

#[test]
fn shards_are_disjoint_and_together_the_whole_set() {
    let paths: Vec<PathBuf> = (0..11)
        .map(|i| PathBuf::from(format!("s{i:02}.toml")))
        .collect();
    for n in 1..=4 {
        let mut union: Vec<PathBuf> = Vec::new();
        for k in 1..=n {
            let slice = Shard { k, n }.select(&paths);
            assert!(
                slice.len() == 11 / n || slice.len() == 11 / n + 1,
                "{k}/{n}"
            );
            union.extend(slice);
        }
        union.sort();
        assert_eq!(union, paths, "the shards of {n}");
    }
    assert_eq!(Shard::parse("2/3").unwrap(), Shard { k: 2, n: 3 });
    for bad in ["0/3", "4/3", "1/0", "3", "a/b", "-1/2", ""] {
        let e = Shard::parse(bad).unwrap_err().to_string();
        assert!(e.starts_with("--shard:") && e.contains("K/N"), "{bad}: {e}");
    }
}

#[test]
fn directories_and_patterns_give_sorted_scene_files() {
    let dir = TempDir::new("batch-paths");
    for name in ["b.toml", "a.toml", "c.TOML", "notes.txt", "sub/d.toml"] {
        dir.write(name, "");
    }
    let names = |paths: Vec<PathBuf>| -> Vec<String> {
        paths
            .iter()
            .map(|p| p.strip_prefix(dir.path()).unwrap().display().to_string())
            .collect()
    };
    let listed = batch::scene_paths(&[dir.path().to_path_buf()]).unwrap();
    assert_eq!(names(listed), ["a.toml", "b.toml", "c.TOML"]);
    let pattern = batch::scene_paths(&[dir.join("?.t*"), dir.join("a.toml")]).unwrap();
    assert_eq!(names(pattern), ["a.toml", "b.toml"]);
    // A file given by name is taken as it is, even missing (its render reports it).
    let missing = batch::scene_paths(&[dir.join("zz.toml")]).unwrap();
    assert_eq!(names(missing), ["zz.toml"]);
    let e = batch::scene_paths(&[dir.join("x*.toml")]).unwrap_err();
    assert!(e.to_string().contains("no file matches"), "{e}");
    let e = batch::scene_paths(&[dir.join("sub/empty")].map(|p| {
        std::fs::create_dir_all(&p).unwrap();
        p
    }))
    .unwrap_err();
    assert!(e.to_string().contains("has no .toml files"), "{e}");
}

#[test]
fn two_scenes_with_one_stem_are_refused_before_drawing() {
    let out = Path::new("out");
    let paths = [PathBuf::from("a/x.toml"), PathBuf::from("b/y.toml")];
    assert_eq!(
        batch::output_paths(&paths, out).unwrap(),
        [out.join("x.png"), out.join("y.png")]
    );
    let clash = [PathBuf::from("a/x.toml"), PathBuf::from("b/x.toml")];
    let e = batch::output_paths(&clash, out).unwrap_err().to_string();
    assert!(
        e.contains("a/x.toml") && e.contains("b/x.toml") && e.contains("x.png"),
        "{e}"
    );
}
