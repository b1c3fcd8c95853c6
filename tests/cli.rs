//! The `blinn-phong` binary end to end, good input: the bundled scene renders to a valid
//! PNG of the requested size, and the flags and scenes here render what they say. The bad
//! input is in `cli_scene_errors.rs`, `cli_mesh_errors.rs` and `cli_output_errors.rs`, the
//! contract a failing run keeps in `common/cli.rs`.

mod common;

use std::path::Path;
use std::process::Output;

use common::cli::{OLD_OUTPUT, assert_error, assert_mentions, open_png, scene};
use common::{TempDir, describe, run_in};

// ---------------------------------------------------------------------------------------
// Good input

/// The fraction of pixels that are not black.
fn lit_fraction(image: &image::RgbImage) -> f64 {
    let lit = image
        .pixels()
        .filter(|p| p.0.iter().any(|&c| c > 8))
        .count();
    lit as f64 / f64::from(image.width() * image.height())
}

fn assert_success(args: &[&str], out: &Output) {
    assert!(
        out.status.success(),
        "expected success:\n{}",
        describe(args, out)
    );
}

#[test]
fn bundled_scene_renders_1024x768() {
    let d = TempDir::new("default");
    let args = ["render", "-o", "bunny.png"];
    let out = run_in(d.path(), &args);
    assert_success(&args, &out);
    let image = open_png(&d.join("bunny.png"));
    assert_eq!(image.dimensions(), (1024, 768));
    let lit = lit_fraction(&image);
    assert!(
        (0.05..0.95).contains(&lit),
        "the bunny should cover part of the image, lit fraction {lit}"
    );
    assert_eq!(d.listing(), ["bunny.png"], "only the output should be left");
}

#[test]
fn size_flag_is_honoured() {
    let d = TempDir::new("size");
    let args = ["render", "--size", "320x240", "-o", "small.png"];
    let out = run_in(d.path(), &args);
    assert_success(&args, &out);
    let image = open_png(&d.join("small.png"));
    assert_eq!(image.dimensions(), (320, 240));
    assert!(lit_fraction(&image) > 0.05);
}

#[test]
fn origin_flag_far_from_the_origin() {
    // The default scene moved 1e6 away: camera-relative (the default) renders the image the
    // scene renders at the origin; --origin world, the tutorial's world coordinates, does not.
    let d = TempDir::new("origin");
    let far = "[camera]\neye = [577350.0, 577350.0, 577353.0]\ntarget = [577350.0, 577350.0, \
               577350.0]\n[[light]]\nposition = [577352.1, 577351.9, 577352.3]\n\
               ambient = [0.1, 0.1, 0.1]\n[[object]]\nprimitive = \"bunny\"\n\
               translate = [577350.0, 577350.0, 577350.0]\n";
    let near = "[[light]]\nposition = [2.1, 1.9, 2.3]\nambient = [0.1, 0.1, 0.1]\n\
                [[object]]\nprimitive = \"bunny\"\n";
    let far = scene(&d, "far.toml", far);
    let near = scene(&d, "near.toml", near);
    let mut images = Vec::new();
    for (scene, origin, out) in [
        (&near, "camera", "near.png"),
        (&far, "camera", "far-camera.png"),
        (&far, "world", "far-world.png"),
    ] {
        let args = [
            "render", scene, "--origin", origin, "--size", "160x120", "-o", out,
        ];
        let run = run_in(d.path(), &args);
        assert_success(&args, &run);
        images.push(open_png(&d.join(out)));
    }
    let within_1 = |a: &image::RgbImage, b: &image::RgbImage| {
        let close = a
            .pixels()
            .zip(b.pixels())
            .filter(|(p, q)| (0..3).all(|i| p[i].abs_diff(q[i]) <= 1))
            .count();
        close as f64 / a.pixels().len() as f64
    };
    assert!(lit_fraction(&images[0]) > 0.05);
    let camera = within_1(&images[0], &images[1]);
    let world = within_1(&images[0], &images[2]);
    assert!(camera >= 0.999, "camera-relative: {camera}");
    assert!(world < 0.99, "world coordinates at 1e6: {world}");

    // A value that is not one is refused in one line, exit status 1, naming both.
    let args = ["render", &near, "--origin", "eye", "-o", "bad.png"];
    let line = assert_error(&args, &run_in(d.path(), &args));
    assert_mentions(&args, &line, &["--origin", "'eye'"]);
    assert!(!d.join("bad.png").exists());
}

#[test]
fn existing_output_is_replaced() {
    let d = TempDir::new("replace");
    d.write("out.png", OLD_OUTPUT);
    let args = ["render", "--size", "40x30", "-o", "out.png"];
    let out = run_in(d.path(), &args);
    assert_success(&args, &out);
    assert_eq!(open_png(&d.join("out.png")).dimensions(), (40, 30));
    assert_eq!(d.listing(), ["out.png"]);
}

#[test]
fn flat_shading_with_the_geometry_method() {
    let d = TempDir::new("flat-geometry");
    let flat = [
        "render",
        "--shading",
        "flat",
        "--flat-method",
        "geometry",
        "--size",
        "128x96",
        "-o",
        "flat.png",
    ];
    let out = run_in(d.path(), &flat);
    assert_success(&flat, &out);
    let phong = ["render", "--size", "128x96", "-o", "phong.png"];
    let out = run_in(d.path(), &phong);
    assert_success(&phong, &out);

    let flat = open_png(&d.join("flat.png"));
    let phong = open_png(&d.join("phong.png"));
    assert_eq!(flat.dimensions(), (128, 96));
    assert!(lit_fraction(&flat) > 0.05);
    assert_ne!(
        flat.as_raw(),
        phong.as_raw(),
        "--shading flat gave the same image as the default Phong shading"
    );
}

#[test]
fn example_scene_renders_through_the_cli() {
    let d = TempDir::new("example");
    let scene = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/scenes/textured-crate.toml");
    let scene = scene.to_str().unwrap();
    let args = ["render", scene, "--size", "64x48", "-o", "crate.png"];
    let out = run_in(d.path(), &args);
    assert_success(&args, &out);
    let image = open_png(&d.join("crate.png"));
    assert_eq!(image.dimensions(), (64, 48));
}

#[test]
fn info_prints_the_renderer() {
    let d = TempDir::new("info");
    let args = ["info"];
    let out = run_in(d.path(), &args);
    assert_success(&args, &out);
    let stdout = String::from_utf8_lossy(&out.stdout);
    let renderer = stdout
        .lines()
        .find_map(|l| l.trim().strip_prefix("GL_RENDERER:"))
        .unwrap_or_else(|| panic!("no GL_RENDERER line:\n{}", describe(&args, &out)));
    assert!(!renderer.trim().is_empty(), "empty GL_RENDERER");
    assert!(stdout.contains("GL_VERSION:"), "{}", describe(&args, &out));
}

/// `--mesh` without a scene file draws the model's own materials: a red MTL renders red
/// (the bundled bunny's material once overrode it, grey), a model without one keeps the
/// bunny's look, and a scene file's material still overrides the file's, as documented.
#[test]
fn mesh_without_a_scene_keeps_the_files_own_material() {
    let dir = TempDir::new("mesh-material");
    dir.write("r.mtl", "newmtl red\nKd 1 0 0\n");
    let triangle = "v -1 -1 0\nv 1 -1 0\nv 0 1 0\n";
    dir.write(
        "red.obj",
        format!("mtllib r.mtl\n{triangle}usemtl red\nf 1 2 3\n"),
    );
    dir.write("plain.obj", format!("{triangle}f 1 2 3\n"));
    dir.write(
        "blue.toml",
        "[[object]]\nprimitive = \"cube\"\n[object.material]\ndiffuse = [0.0, 0.0, 1.0]\n",
    );
    let centre = |args: &[&str], png: &str| {
        let mut full = vec!["render", "--size", "64x48", "-o", png];
        full.extend_from_slice(args);
        let out = run_in(dir.path(), &full);
        assert!(out.status.success(), "{}", describe(&full, &out));
        let p = *open_png(&dir.join(png)).get_pixel(32, 24);
        p.0.map(i32::from)
    };
    let [r, g, b] = centre(&["--mesh", "red.obj"], "red.png");
    assert!(r > 200 && g < 80 && b < 80, "the MTL's red: {r} {g} {b}");
    // No MTL: the bunny's warm grey (diffuse 0.75, 0.7, 0.65), not the white default.
    let [r, g, b] = centre(&["--mesh", "plain.obj"], "plain.png");
    assert!(
        r > g && g > b && r < 230 && b > 100,
        "the bunny's look: {r} {g} {b}"
    );
    // A scene's material overrides the file's.
    let [r, g, b] = centre(&["blue.toml", "--mesh", "red.obj"], "blue.png");
    assert!(b > r && b > g, "the scene's blue: {r} {g} {b}");
}
