//! `blinn-phong render A.toml B.toml ... --out-dir DIR` end to end: a bad scene among good
//! ones, shards that together give the whole set, and outputs byte for byte those of one
//! `render` per scene; `render --timings`, and a cold start's shader cache.

mod common;

use std::path::Path;
use std::process::{Command, Output};

use common::TempDir;

const BIN: &str = env!("CARGO_BIN_EXE_blinn-phong");
const ROOT: &str = env!("CARGO_MANIFEST_DIR");

fn run(args: &[&str]) -> Output {
    Command::new(BIN)
        .args(args)
        .output()
        .expect("run blinn-phong")
}

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// The file names in `dir`, sorted.
fn listing(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

/// Five example scenes and one that is not a scene, in `dir`.
fn scenes(dir: &TempDir) -> Vec<String> {
    let mut paths = Vec::new();
    for name in [
        "default",
        "textured-crate",
        "torus",
        "flat-cube",
        "multiple-lights",
    ] {
        let text = std::fs::read_to_string(format!("{ROOT}/assets/scenes/{name}.toml")).unwrap();
        // Mesh paths are relative to the scene file: keep them resolving.
        let text = text.replace("\"../models/", &format!("\"{ROOT}/assets/models/"));
        paths.push(dir.write(&format!("{name}.toml"), text));
    }
    paths.push(dir.write("broken.toml", "[output]\nwidth = -3\n"));
    paths.iter().map(|p| p.display().to_string()).collect()
}

#[test]
fn a_bad_scene_fails_alone_and_the_pngs_are_those_of_single_renders() {
    let dir = TempDir::new("batch-cli");
    let paths = scenes(&dir);
    let out_dir = dir.join("out");
    let out_dir = out_dir.to_str().unwrap();
    let mut args: Vec<&str> = vec!["render", "--size", "64x48", "--out-dir", out_dir];
    args.extend(paths.iter().map(String::as_str));
    let out = run(&args);
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(1), "{err}");
    let errors: Vec<&str> = err
        .lines()
        .filter(|l| l.starts_with("blinn-phong: error:"))
        .collect();
    assert_eq!(errors.len(), 2, "{err}");
    assert!(
        errors[0].contains("broken.toml") && errors[0].contains("-3"),
        "{err}"
    );
    assert!(errors[1].contains("1 of 6 scenes failed"), "{err}");
    assert_eq!(
        listing(Path::new(out_dir)),
        [
            "default.png",
            "flat-cube.png",
            "multiple-lights.png",
            "textured-crate.png",
            "torus.png"
        ],
        "one PNG per good scene and no temporary file"
    );
    for scene in &paths[..5] {
        let stem = Path::new(scene).file_stem().unwrap().to_str().unwrap();
        let single = dir.join(&format!("single-{stem}.png"));
        let one = run(&[
            "render",
            scene,
            "--size",
            "64x48",
            "-o",
            single.to_str().unwrap(),
        ]);
        assert!(one.status.success(), "{}", stderr(&one));
        assert!(
            std::fs::read(&single).unwrap()
                == std::fs::read(Path::new(out_dir).join(format!("{stem}.png"))).unwrap(),
            "{stem}: the batch's PNG is not the single render's"
        );
    }
}

#[test]
fn the_shards_of_a_directory_together_render_all_of_it() {
    let dir = TempDir::new("batch-shards");
    scenes(&dir);
    std::fs::remove_file(dir.join("broken.toml")).unwrap();
    let scene_dir = dir.path().to_str().unwrap();
    let mut union = Vec::new();
    for k in 1..=3 {
        let out_dir = dir.join(&format!("shard-{k}"));
        let shard = format!("{k}/3");
        let out = run(&[
            "render",
            scene_dir,
            "--size",
            "32x24",
            "--jobs",
            "2",
            "--shard",
            &shard,
            "--out-dir",
            out_dir.to_str().unwrap(),
        ]);
        assert!(out.status.success(), "{}", stderr(&out));
        let names = listing(&out_dir);
        assert!(names.len() == 1 || names.len() == 2, "{shard}: {names:?}");
        union.extend(names);
    }
    union.sort();
    assert_eq!(
        union,
        [
            "default.png",
            "flat-cube.png",
            "multiple-lights.png",
            "textured-crate.png",
            "torus.png"
        ]
    );
}

#[test]
fn two_scenes_with_one_stem_are_refused_and_nothing_is_written() {
    let dir = TempDir::new("batch-clash");
    let a = dir.write("a/x.toml", "");
    let b = dir.write("b/x.toml", "");
    let out_dir = dir.join("out");
    let out = run(&[
        "render",
        a.to_str().unwrap(),
        b.to_str().unwrap(),
        "--out-dir",
        out_dir.to_str().unwrap(),
    ]);
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(
        err.contains("a/x.toml") && err.contains("b/x.toml"),
        "{err}"
    );
    assert!(!out_dir.exists());
    // Several scenes without --out-dir: refused, not one silently dropped.
    let out = run(&["render", a.to_str().unwrap(), b.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    assert!(stderr(&out).contains("--out-dir"), "{}", stderr(&out));
}

#[test]
fn timings_name_every_phase_of_one_render() {
    let dir = TempDir::new("timings");
    let png = dir.join("t.png");
    let out = run(&[
        "render",
        "--timings",
        "--size",
        "32x24",
        "-o",
        png.to_str().unwrap(),
    ]);
    let err = stderr(&out);
    assert!(out.status.success(), "{err}");
    for phase in [
        "context creation",
        "scene and mesh loading",
        "shader compilation",
        "upload",
        "drawing",
        "readback",
        "PNG encoding",
        "writing",
        "in all",
    ] {
        assert!(err.contains(&format!(" ms  {phase}")), "{phase}: {err}");
    }
    assert_eq!(
        image::open(&png).unwrap().into_rgb8().dimensions(),
        (32, 24)
    );
}

/// A successful command ends with `_exit` (src/main.rs), without the C exit handlers, so
/// it must not cost the next cold start Mesa's shader cache: a render with an empty cache
/// directory fills it, and a second render finds everything it needs there (a shader whose
/// entry the first run's exit lost would be compiled and written again). The default size,
/// so that encoding the PNG leaves the cache's writer thread its usual time.
#[test]
fn the_shader_cache_filled_by_one_render_serves_the_next() {
    let dir = TempDir::new("shader-cache");
    let cache = dir.join("mesa");
    let png = dir.join("c.png");
    let render = || {
        let out = Command::new(BIN)
            .args(["render", "-o", png.to_str().unwrap()])
            .env("MESA_SHADER_CACHE_DIR", &cache)
            .env_remove("MESA_SHADER_CACHE_DISABLE")
            .env_remove("MESA_DISK_CACHE_SINGLE_FILE")
            .output()
            .expect("run blinn-phong");
        assert!(out.status.success(), "{}", stderr(&out));
        // The entries (Mesa keeps them in subdirectories, beside its index file).
        let entries: Vec<String> = dir
            .listing()
            .into_iter()
            .filter(|f| f.starts_with("mesa/") && !f.ends_with("/index") && dir.join(f).is_file())
            .collect();
        entries
    };
    let first = render();
    assert!(!first.is_empty(), "the render left no shader cache entry");
    let second = render();
    assert_eq!(first, second, "the second render compiled shaders again");
}
