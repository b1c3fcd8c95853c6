//! The `blinn-phong` binary end to end: bad scene files and bad flags. Each case must fail
//! by the contract of [`check_render_fails`](common::cli::check_render_fails): exit code 1,
//! one line on stderr naming the file (or flag) and the problem, the output directory as
//! it was.

mod common;

use common::TempDir;
use common::cli::{CUBE, check_render_fails, scene};

// ---------------------------------------------------------------------------------------
// Bad scene files

#[test]
fn scene_file_missing() {
    let d = TempDir::new("scene-missing");
    check_render_fails(
        &d,
        &["no-such-scene.toml"],
        "out.png",
        &["no-such-scene.toml", "no such file"],
    );
}

#[test]
fn scene_is_not_toml() {
    let d = TempDir::new("not-toml");
    let s = scene(&d, "garbage.toml", "this is [not toml at all\n");
    check_render_fails(&d, &[&s], "out.png", &["garbage.toml", "line 1"]);
}

#[test]
fn scene_is_binary() {
    let d = TempDir::new("binary-scene");
    d.write(
        "binary.toml",
        [0x89u8, b'P', b'N', b'G', 0, 0xff, 0xfe, 7, 0],
    );
    check_render_fails(&d, &["binary.toml"], "out.png", &["binary.toml", "utf-8"]);
}

#[test]
fn unknown_key_is_named() {
    let d = TempDir::new("unknown-key");
    let s = scene(
        &d,
        "unknown.toml",
        &format!("{CUBE}[object.material]\nshinyness = 3.0\n"),
    );
    check_render_fails(
        &d,
        &[&s],
        "out.png",
        &["unknown.toml", "shinyness", "unknown"],
    );
}

#[test]
fn unknown_shading_value() {
    let d = TempDir::new("smooth");
    let s = scene(
        &d,
        "smooth.toml",
        &format!("[render]\nshading = \"smooth\"\n{CUBE}"),
    );
    check_render_fails(&d, &[&s], "out.png", &["smooth.toml", "smooth", "gouraud"]);
}

#[test]
fn negative_shininess() {
    let d = TempDir::new("shininess-neg");
    let s = scene(
        &d,
        "negative.toml",
        &format!("{CUBE}[object.material]\nshininess = -1.0\n"),
    );
    check_render_fails(
        &d,
        &[&s],
        "out.png",
        &["negative.toml", "shininess", ">= 0"],
    );
}

#[test]
fn nan_shininess() {
    let d = TempDir::new("shininess-nan");
    let s = scene(
        &d,
        "nan.toml",
        &format!("{CUBE}[object.material]\nshininess = nan\n"),
    );
    check_render_fails(&d, &[&s], "out.png", &["nan.toml", "shininess", "finite"]);
}

#[test]
fn zero_width() {
    let d = TempDir::new("width-0");
    let s = scene(&d, "zero.toml", &format!("[output]\nwidth = 0\n{CUBE}"));
    check_render_fails(&d, &[&s], "out.png", &["zero.toml", "width", "got 0"]);
}

#[test]
fn tutorial_shaders_with_two_lights() {
    let d = TempDir::new("tutorial-2");
    let s = scene(
        &d,
        "two-lights.toml",
        &format!(
            "[render]\nshaders = \"tutorial\"\n\
             [[light]]\nposition = [2.0, 2.0, 2.0]\n\
             [[light]]\nposition = [-2.0, 2.0, 2.0]\n{CUBE}"
        ),
    );
    check_render_fails(
        &d,
        &[&s],
        "out.png",
        &["two-lights.toml", "tutorial", "one light"],
    );
}

#[test]
fn tutorial_flag_with_a_two_light_scene() {
    let d = TempDir::new("tutorial-flag-2");
    let s = scene(&d, "two.toml", &format!("[[light]]\n[[light]]\n{CUBE}"));
    check_render_fails(
        &d,
        &[&s, "--shaders", "tutorial", "--size", "16x16"],
        "out.png",
        &["tutorial", "one light"],
    );
}

// ---------------------------------------------------------------------------------------
// Bad flags

#[test]
fn size_zero() {
    let d = TempDir::new("size-0x0");
    check_render_fails(&d, &["--size", "0x0"], "out.png", &["size", "0x0", "is 0"]);
}

#[test]
fn size_not_a_size() {
    let d = TempDir::new("size-abc");
    check_render_fails(&d, &["--size", "abc"], "out.png", &["size", "abc"]);
}

#[test]
fn mesh_flag_file_missing() {
    let d = TempDir::new("mesh-flag-missing");
    check_render_fails(
        &d,
        &["--mesh", "absent.obj", "--size", "16x16"],
        "out.png",
        &["--mesh absent.obj", "no such file"],
    );
}
