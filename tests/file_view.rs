//! `render --camera file` and `--lights file` end to end: a glTF file's camera and light
//! draw the picture; what cannot be drawn is one line on stderr, exit code 1, no output.

mod common;

use common::cli::check_render_fails;
use common::{TempDir, describe, run_in};

/// A glTF square [-1, 1]^2 at z = 0 facing +Z (its buffer in `square.bin`), a camera 3
/// above it looking down (yfov 0.8) and a white point light of 0.8 pi 4 candela 2 above
/// it: 0.8 at the centre of a white surface.
fn write_square(dir: &TempDir) {
    let floats: [f32; 18] = [
        -1., -1., 0., 1., -1., 0., 1., 1., 0., -1., -1., 0., 1., 1., 0., -1., 1., 0.,
    ];
    let bin: Vec<u8> = floats.iter().flat_map(|f| f.to_le_bytes()).collect();
    dir.write("square.bin", &bin);
    let intensity = 0.8 * std::f64::consts::PI * 4.0;
    dir.write(
        "square.gltf",
        format!(
            "{{\"asset\": {{\"version\": \"2.0\"}}, \"scene\": 0, \
             \"scenes\": [{{\"nodes\": [0, 1, 2]}}], \
             \"nodes\": [{{\"mesh\": 0}}, {{\"camera\": 0, \"translation\": [0, 0, 3]}}, \
             {{\"translation\": [0, 0, 2], \"extensions\": {{\"KHR_lights_punctual\": \
             {{\"light\": 0}}}}}}], \
             \"cameras\": [{{\"type\": \"perspective\", \"perspective\": {{\"yfov\": 0.8, \
             \"znear\": 0.1}}}}], \
             \"extensionsUsed\": [\"KHR_lights_punctual\"], \"extensions\": \
             {{\"KHR_lights_punctual\": {{\"lights\": [{{\"type\": \"point\", \
             \"intensity\": {intensity}}}]}}}}, \
             \"meshes\": [{{\"primitives\": [{{\"attributes\": {{\"POSITION\": 0}}}}]}}], \
             \"materials\": [], \
             \"buffers\": [{{\"uri\": \"square.bin\", \"byteLength\": {}}}], \
             \"bufferViews\": [{{\"buffer\": 0, \"byteLength\": {}}}], \
             \"accessors\": [{{\"bufferView\": 0, \"componentType\": 5126, \"type\": \"VEC3\", \
             \"count\": 6, \"min\": [-1, -1, 0], \"max\": [1, 1, 0]}}]}}",
            bin.len(),
            bin.len()
        ),
    );
    // White and unspecular, so the centre is the light's 0.8 alone.
    dir.write(
        "white.toml",
        "[[object]]\nprimitive = \"cube\"\n[object.material]\nambient = [1.0, 1.0, 1.0]\n\
         diffuse = [1.0, 1.0, 1.0]\nspecular = [0.0, 0.0, 0.0]\n",
    );
}

#[test]
fn the_files_camera_and_light_draw_the_picture() {
    let dir = TempDir::new("file-view");
    write_square(&dir);
    let args = [
        "render",
        "white.toml",
        "--mesh",
        "square.gltf",
        "--camera",
        "file",
        "--lights",
        "file",
        "--size",
        "64x64",
        "-o",
        "out.png",
    ];
    let out = run_in(dir.path(), &args);
    assert!(out.status.success(), "{}", describe(&args, &out));
    let img = image::open(dir.join("out.png")).unwrap().to_rgb8();
    // Straight down the axis: the centre is the square's, lit 0.8 (204).
    let c = img.get_pixel(32, 32).0;
    assert!(
        c.iter().all(|&v| v.abs_diff(204) <= 2),
        "centre {c:?}, want 204"
    );
    // The square's half side over the view's half height at 3: 1 / (3 tan 0.4) = 0.79 of
    // the image's height; the corners of the image are background.
    assert_eq!(img.get_pixel(1, 1).0, [0, 0, 0]);
    let rows = (0..64)
        .filter(|&y| img.get_pixel(32, y).0 != [0, 0, 0])
        .count();
    assert!((48..=53).contains(&rows), "{rows} rows of 64 covered");
}

/// One line on stderr naming `mentions`, exit code 1, the output untouched.
fn fails(dir: &TempDir, args: &[&str], mentions: &[&str]) {
    check_render_fails(dir, args, "out.png", mentions);
}

#[test]
fn what_the_file_cannot_give_is_refused_in_one_line() {
    let dir = TempDir::new("file-view-refusals");
    write_square(&dir);
    dir.write("t.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    let render = |extra: &[&'static str]| {
        let mut a = vec!["--size", "16x16"];
        a.extend_from_slice(extra);
        a
    };
    fails(
        &dir,
        &render(&["--mesh", "t.obj", "--camera", "file"]),
        &["t.obj has no camera", "--camera file"],
    );
    fails(
        &dir,
        &render(&["--mesh", "t.obj", "--lights", "file"]),
        &["t.obj has no lights", "--lights file"],
    );
    fails(
        &dir,
        &render(&[
            "--mesh",
            "square.gltf",
            "--camera",
            "file",
            "--view",
            "front",
        ]),
        &["--view", "--camera file"],
    );
}
