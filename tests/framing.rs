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
fn the_up_axis_is_decided_per_model_and_said_and_up_overrides_it() {
    let d = TempDir::new("framing-auto-up");
    // A printer bed: 200 x 150 x 4 mm, Z-up, centred below 0 so that no ground plane and
    // no format rule is what decides; written as OBJ (whose convention is Y-up).
    let (x, y, z0, z1) = (100.0, 75.0, -6.0, -2.0);
    let mut obj = String::new();
    for i in 0..8 {
        let px = if i & 1 == 1 { x } else { -x };
        let py = if i & 2 == 2 { y } else { -y };
        let pz = if i & 4 == 4 { z1 } else { z0 };
        obj += &format!("v {px} {py} {pz}\n");
    }
    obj += "f 1 3 4 2\nf 5 6 8 7\nf 1 2 6 5\nf 3 7 8 4\nf 1 5 7 3\nf 2 4 8 6\n";
    d.write("bed.obj", &obj);
    let args = ["render", "--mesh", "bed.obj", "--verbose", "-o", "auto.png"];
    let stderr = ok(&args, &run_in(d.path(), &args));
    assert!(
        stderr.contains("# up: +z (decided: it lies flat"),
        "{stderr}"
    );
    assert!(stderr.contains("up = [0.0, 0.0, 1.0]"), "{stderr}");
    let args = ["info", "bed.obj"];
    let stdout = String::from_utf8_lossy(&run_in(d.path(), &args).stdout).into_owned();
    assert!(stdout.contains("up: +z (decided: it lies flat"), "{stdout}");
    // --up gives it: no decision is printed, and the picture differs.
    let args = [
        "render",
        "--mesh",
        "bed.obj",
        "--verbose",
        "--up",
        "+y",
        "-o",
        "y.png",
    ];
    let stderr = ok(&args, &run_in(d.path(), &args));
    assert!(!stderr.contains("# up:"), "{stderr}");
    assert_ne!(
        std::fs::read(d.join("auto.png")).unwrap(),
        std::fs::read(d.join("y.png")).unwrap()
    );
    // `--up auto` on a camera that is not fitted, and `up = "auto"` without `fit`, are
    // refused in one line.
    let args = ["render", "--up", "auto", "-o", "x.png"];
    let out = run_in(d.path(), &args);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("--up") && stderr.contains("--mesh"),
        "{stderr}"
    );
    d.write("s.toml", "[camera]\nup = \"auto\"\n");
    let args = ["render", "s.toml", "-o", "x.png"];
    let out = run_in(d.path(), &args);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert!(stderr.contains("fit = true"), "{stderr}");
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
        // Its lowest Y and Z are both 0; the body's quad lies in the lowest Z plane and covers
        // its whole 2 x 3 cross-section: it stands on that base.
        "up: +z (decided: it stands on a base",
        "warnings: 1",
    ] {
        assert!(stdout.contains(line), "no {line:?} in:\n{stdout}");
    }
    assert_eq!(d.listing(), ["m.mtl", "m.obj"], "info wrote a file");
}

#[test]
fn framing_reads_a_coloured_background_from_the_corners() {
    // The same fitted block on a blue background: framed without --background, as on black;
    // with the old default (black) every pixel would count as covered.
    let d = TempDir::new("framing-background");
    d.write("block.obj", L_BLOCK);
    d.write(
        "scene.toml",
        SCENE.replace(
            "height = 48\n",
            "height = 48\nbackground = [0.25, 0.5, 0.75]\n",
        ),
    );
    let args = [
        "render",
        "scene.toml",
        "--mesh",
        "block.obj",
        "-o",
        "blue.png",
    ];
    ok(&args, &run_in(d.path(), &args));
    let args = ["framing", "blue.png"];
    let out = run_in(d.path(), &args);
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        out.status.success() && stdout.contains(": framed"),
        "{stdout}{stderr}"
    );
    // 0.25, 0.5, 0.75 as the framebuffer stores them: round(255 x).
    assert!(
        stderr.contains("background 64,128,191, read from the image's corners"),
        "{stderr}"
    );
    // Given black, the blue counts as the model: 100% covered, on the border.
    let args = ["framing", "blue.png", "--background", "0,0,0"];
    let out = run_in(d.path(), &args);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(1), "{stdout}");
    assert!(stdout.contains("coverage 100.0%"), "{stdout}");
}
