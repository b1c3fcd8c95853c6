//! `render --mesh` frames the model, `--verbose` prints the fitted camera in the scene file's
//! syntax, and pasting that into a scene draws the same image; `framing` measures PNGs.

mod common;

use std::path::Path;
use std::process::{Command, Output};

use common::TempDir;

const BIN: &str = env!("CARGO_BIN_EXE_blinn-phong");

fn run_in(dir: &Path, args: &[&str]) -> Output {
    Command::new(BIN)
        .args(args)
        .current_dir(dir)
        .output()
        .expect("run blinn-phong")
}

fn ok(args: &[&str], out: &Output) -> String {
    assert!(
        out.status.success(),
        "blinn-phong {}: {:?}\n{}",
        args.join(" "),
        out.status,
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// An L-shaped block (no symmetry a view could hide), 60 units across, centred near
/// (100, 40, -30), with no normals (smooth ones are computed).
const L_BLOCK: &str = "\
v 70 10 -40\nv 130 10 -40\nv 130 30 -40\nv 90 30 -40\nv 90 70 -40\nv 70 70 -40\n\
v 70 10 -20\nv 130 10 -20\nv 130 30 -20\nv 90 30 -20\nv 90 70 -20\nv 70 70 -20\n\
f 1 6 5 4 3 2\nf 7 8 9 10 11 12\n\
f 1 2 8 7\nf 2 3 9 8\nf 3 4 10 9\nf 4 5 11 10\nf 5 6 12 11\nf 6 1 7 12\n";

/// A scene with a material and no camera or lights: `--mesh` replaces its object.
const SCENE: &str = "[output]\nwidth = 64\nheight = 48\n\
    [[object]]\nmesh = \"other.obj\"\n[object.material]\ndiffuse = [0.8, 0.5, 0.3]\n";

#[test]
fn the_printed_camera_pasted_into_a_scene_draws_the_same_image() {
    let d = TempDir::new("framing-paste");
    d.write("block.obj", L_BLOCK);
    d.write("scene.toml", SCENE);
    for extra in [&[][..], &["--view", "top", "--up", "-z"][..]] {
        let mut args = vec![
            "render",
            "scene.toml",
            "--mesh",
            "block.obj",
            "--verbose",
            "-o",
            "fitted.png",
        ];
        args.extend_from_slice(extra);
        let stderr = ok(&args, &run_in(d.path(), &args));
        assert!(
            stderr.contains("[camera]") && stderr.contains("[[light]]"),
            "{stderr}"
        );
        // The user's paste: the printed tables, then the scene's object with the mesh.
        let pasted = format!(
            "[output]\nwidth = 64\nheight = 48\n{stderr}\n\
             [[object]]\nmesh = \"block.obj\"\n[object.material]\ndiffuse = [0.8, 0.5, 0.3]\n"
        );
        d.write("pasted.toml", &pasted);
        let args = ["render", "pasted.toml", "-o", "pasted.png"];
        ok(&args, &run_in(d.path(), &args));
        let a = std::fs::read(d.join("fitted.png")).unwrap();
        let b = std::fs::read(d.join("pasted.png")).unwrap();
        assert!(
            a == b,
            "{extra:?}: the pasted camera drew another image\n{pasted}"
        );
        // And the picture is framed, as `framing` measures it from the file.
        let args = ["framing", "fitted.png"];
        let out = run_in(d.path(), &args);
        let stdout = String::from_utf8_lossy(&out.stdout);
        assert!(
            out.status.success() && stdout.contains(": framed"),
            "{stdout}"
        );
    }
}

#[test]
fn framing_fails_for_a_model_out_of_the_picture() {
    // The same block under the scene's own camera (no --mesh): off in a corner, or absent.
    let d = TempDir::new("framing-unframed");
    d.write("block.obj", L_BLOCK);
    d.write("scene.toml", SCENE.replace("other.obj", "block.obj"));
    let args = ["render", "scene.toml", "--verbose", "-o", "plain.png"];
    let stderr = ok(&args, &run_in(d.path(), &args));
    assert!(
        !stderr.contains("[camera]"),
        "a camera not fitted was printed"
    );
    let args = ["framing", "plain.png"];
    let out = run_in(d.path(), &args);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(1), "{stdout}");
    assert!(!stdout.contains(": framed"), "{stdout}");
}

#[test]
fn a_bad_up_axis_is_one_line() {
    let d = TempDir::new("framing-up");
    let args = ["render", "--up", "+w", "-o", "x.png"];
    let out = run_in(d.path(), &args);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert!(stderr.contains("+x, -x, +y, -y, +z or -z"), "{stderr}");
    assert!(!d.join("x.png").exists());
}

#[test]
fn info_model_prints_what_was_read_without_rendering() {
    let d = TempDir::new("info-model");
    d.write(
        "m.obj",
        "mtllib m.mtl\no body\nusemtl red\nv 0 0 0\nv 2 0 0\nv 2 3 0\nv 0 3 0\nf 1 2 3 4\n\
         o lid\nusemtl skin\nv 0 0 1\nv 2 0 1\nv 2 3 1\nf 5 6 7\n",
    );
    d.write(
        "m.mtl",
        "newmtl red\nKd 1 0 0\nnewmtl skin\nKd 1 1 1\nmap_Kd absent.png\n",
    );
    let args = ["info", "m.obj"];
    // No EGL device is needed: the model is read, not rendered.
    let out = Command::new(BIN)
        .args(args)
        .current_dir(d.path())
        .env("BLINN_PHONG_DEVICE", "no-such-device")
        .output()
        .unwrap();
    ok(&args, &out);
    let stdout = String::from_utf8_lossy(&out.stdout);
    for line in [
        "parts: 2",
        "m.obj:body: 2 triangles, 4 vertices, material \"red\"",
        "m.obj:lid: 1 triangles, 3 vertices, material \"skin\"",
        "triangles: 3 ",
        "materials: 2 (red, skin)",
        "textures: 0 found, 1 missing",
        "bounds: min [0, 0, 0] max [2, 3, 1]",
        "up: +y",
        "warnings: 1",
    ] {
        assert!(stdout.contains(line), "no {line:?} in:\n{stdout}");
    }
    assert_eq!(d.listing(), ["m.mtl", "m.obj"], "info wrote a file");
}
