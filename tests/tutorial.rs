//! `blinn-phong tutorial` and `shaders --preprocessed` end to end: the commands
//! TUTORIAL.md quotes, and their bad input (one line on stderr, exit code 1).

mod common;

use std::path::Path;
use std::process::{Command, Output};

use common::TempDir;

const BIN: &str = env!("CARGO_BIN_EXE_blinn-phong");
const ROOT: &str = env!("CARGO_MANIFEST_DIR");

fn run(args: &[&str]) -> Output {
    Command::new(BIN)
        .args(args)
        .current_dir(ROOT)
        .output()
        .expect("run blinn-phong")
}

fn stdout(out: &Output) -> String {
    String::from_utf8_lossy(&out.stdout).into_owned()
}

fn assert_one_line_error(out: &Output, mentions: &str) {
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert!(stderr.contains(mentions), "{stderr}");
}

#[test]
fn verbatim_links_after_the_corrections_and_prints_the_diff() {
    let out = run(&["tutorial", "verbatim"]);
    let text = stdout(&out);
    assert!(out.status.success(), "{text}");
    assert!(text.contains("the corrected program links"), "{text}");
    assert!(text.contains("-> T0 ") && text.contains("-> T6 "), "{text}");
    assert!(
        text.contains("--- a/shader.frag\n+++ b/shader.frag\n"),
        "{text}"
    );
    assert!(
        text.contains("\n-    float Iamb = ambientLighting();\n"),
        "{text}"
    );
    assert!(
        text.contains("\n+    vec3 Iamb = ambientLighting();\n"),
        "{text}"
    );
}

#[test]
fn flicker_prints_a_table_and_refuses_zero_frames() {
    let out = run(&["tutorial", "flicker", "--frames", "4"]);
    let text = stdout(&out);
    assert!(out.status.success(), "{text}");
    assert_eq!(text.lines().count(), 2 + 4, "{text}");
    assert!(
        text.contains("| gouraud |") && text.contains("| phong |"),
        "{text}"
    );
    assert_one_line_error(&run(&["tutorial", "flicker", "--frames", "0"]), "--frames");
    assert_one_line_error(
        &run(&["tutorial", "flicker", "no-such-scene.toml"]),
        "no-such-scene.toml",
    );
}

#[test]
fn terms_are_refused_by_the_other_sets() {
    let dir = TempDir::new("terms");
    let png = dir.path().join("x.png");
    let out = run(&[
        "render",
        "--terms",
        "ambient",
        "--shaders",
        "corrected",
        "-o",
        png.to_str().unwrap(),
    ]);
    assert_one_line_error(&out, "render.terms");
    assert!(!png.exists(), "a refused render wrote its output");
}

#[test]
fn verbatim_gives_the_printed_lines_the_order_and_every_difference() {
    let out = run(&["tutorial", "verbatim"]);
    let text = stdout(&out);
    assert!(out.status.success(), "{text}");
    // The float = vec3 error: line 73 of the printed file, the driver's 69 after T1.
    assert!(text.contains("shader.frag:73 (the driver's 0:69"), "{text}");
    assert!(text.contains("shader.vert:28: "), "{text}");
    assert!(
        text.contains("the order the driver finds the errors"),
        "{text}"
    );
    for id in ["T3", "T4", "T7", "T8"] {
        assert!(text.contains(&format!("\n{id} (")), "{id}: {text}");
    }
    assert!(text.contains("diffuse texture too"), "{text}");
    assert!(text.contains("glsl/tutorial/"), "{text}");
}

#[test]
fn claims_measure_every_step_from_any_directory() {
    let dir = TempDir::new("claims");
    let out = Command::new(BIN)
        .args(["tutorial", "claims"])
        .current_dir(dir.path())
        .output()
        .expect("run blinn-phong");
    let text = stdout(&out);
    assert!(
        out.status.success(),
        "{text}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    for claim in [
        "<!-- claim highlight -->\nMeasured on the pictures",
        "<!-- claim match -->\n",
        "<!-- claim rule -->\n",
        "<!-- claim gouraud -->\n",
        "| 256 | 4 |",
    ] {
        assert!(text.contains(claim), "{claim}: {text}");
    }
}

#[test]
fn the_specular_guard_is_the_tutorial_sets_and_shininess_is_checked() {
    let dir = TempDir::new("guard");
    let png = dir.path().join("x.png");
    let png = png.to_str().unwrap();
    let out = run(&["render", "--no-specular-guard", "-o", png]);
    assert_one_line_error(&out, "render.specular_guard");
    for bad in ["-1", "nan", "inf", "x"] {
        let out = run(&["render", "--shininess", bad, "-o", png]);
        assert_one_line_error(&out, "--shininess");
    }
    assert!(
        !Path::new(png).exists(),
        "a refused render wrote its output"
    );
    let out = run(&[
        "render",
        "assets/scenes/tutorial/04-specular-guard.toml",
        "--no-specular-guard",
        "--shininess",
        "8",
        "--size",
        "32x24",
        "-o",
        png,
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn preprocessed_dump_writes_an_index_and_no_conditionals() {
    let dir = TempDir::new("preprocessed");
    let path = dir.path().to_str().unwrap();
    let out = run(&["shaders", "--dump", path, "--preprocessed"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let index = std::fs::read_to_string(Path::new(path).join("index.md")).unwrap();
    assert!(index.contains("[tutorial-phong-blinn-phong.frag](tutorial-phong-blinn-phong.frag)"));
    let frag =
        std::fs::read_to_string(Path::new(path).join("tutorial-phong-blinn-phong.frag")).unwrap();
    assert!(
        !frag.contains("#if") && frag.contains("void main"),
        "{frag}"
    );
}
