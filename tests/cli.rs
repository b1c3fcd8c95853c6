//! The `blinn-phong` binary end to end.
//!
//! Bad input: every case must exit with code 1 (not 101, a panic, nor a signal), print
//! exactly one line on stderr that names the file (or flag) and the problem, and leave the
//! output directory as it was: no output file, no temporary file, and an output file that
//! existed before untouched, byte for byte.
//!
//! Good input: the bundled scene renders to a valid PNG of the requested size.

mod common;

use std::path::Path;
use std::process::Output;

use common::{TempDir, describe, run_in};

/// Bytes an existing output file holds before a failing run; they must survive it.
const OLD_OUTPUT: &[u8] = b"an existing output file that a failed run must leave alone\n";

/// Checks the shape of the error on one run: exit code 1, exactly one `blinn-phong: error:`
/// line on stderr, nothing on stdout. Returns the line.
fn assert_error(args: &[&str], out: &Output) -> String {
    let what = describe(args, out);
    match out.status.code() {
        Some(1) => {}
        Some(101) => panic!("panicked (exit code 101) instead of reporting an error:\n{what}"),
        Some(c) => panic!("exit code {c}, expected 1:\n{what}"),
        None => panic!("killed by a signal, expected exit code 1:\n{what}"),
    }
    let stderr = String::from_utf8_lossy(&out.stderr);
    let lines: Vec<&str> = stderr.lines().collect();
    assert_eq!(
        lines.len(),
        1,
        "expected exactly one line on stderr:\n{what}"
    );
    assert!(
        lines[0].starts_with("blinn-phong: error: "),
        "the line should start with `blinn-phong: error: `:\n{what}"
    );
    assert!(
        out.stdout.is_empty(),
        "nothing should go to stdout:\n{what}"
    );
    lines[0].to_owned()
}

/// Checks that the error line contains every string in `mentions` (ASCII
/// case-insensitively): the file or flag, and words that say what is wrong. An entry
/// `a|b` is satisfied by either `a` or `b`.
fn assert_mentions(args: &[&str], line: &str, mentions: &[&str]) {
    let lower = line.to_ascii_lowercase();
    let missing: Vec<&str> = mentions
        .iter()
        .copied()
        .filter(|m| {
            !m.split('|')
                .any(|alt| lower.contains(&alt.to_ascii_lowercase()))
        })
        .collect();
    assert!(
        missing.is_empty(),
        "the error should mention {missing:?}:\n  blinn-phong {}\n  stderr: {line}",
        args.join(" ")
    );
}

/// Runs a failing `render` twice in `dir`: once with no output file, once with an output file
/// already there. Each run must fail by the contract of [`assert_error`] and leave the
/// directory exactly as it was (the existing file byte for byte); then the message must
/// contain every string in `mentions` (checked last, so that the other checks run even when
/// only the wording is wrong).
///
/// `args` are the arguments before `-o`; `output` is the output path given to `-o`, relative
/// to `dir`.
fn check_render_fails(dir: &TempDir, args: &[&str], output: &str, mentions: &[&str]) {
    let mut full: Vec<&str> = vec!["render"];
    full.extend_from_slice(args);
    full.extend_from_slice(&["-o", output]);

    let before = dir.listing();
    let out = run_in(dir.path(), &full);
    let line = assert_error(&full, &out);
    assert_eq!(
        dir.listing(),
        before,
        "the failed run changed the directory (an output or temporary file was left):\n{}",
        describe(&full, &out)
    );

    // Again, over an existing output file (where the path can hold one).
    let target = dir.join(output);
    if target.parent().is_some_and(Path::is_dir) && !target.exists() {
        std::fs::write(&target, OLD_OUTPUT).unwrap();
        let before = dir.listing();
        let out = run_in(dir.path(), &full);
        assert_error(&full, &out);
        assert_eq!(
            std::fs::read(&target).unwrap(),
            OLD_OUTPUT,
            "the failed run changed the existing output file:\n{}",
            describe(&full, &out)
        );
        assert_eq!(
            dir.listing(),
            before,
            "the failed run over an existing output changed the directory:\n{}",
            describe(&full, &out)
        );
        std::fs::remove_file(&target).unwrap();
    }

    assert_mentions(&full, &line, mentions);
}

/// A scene file `name` in `dir` holding `text`.
fn scene(dir: &TempDir, name: &str, text: &str) -> String {
    dir.write(name, text);
    name.to_owned()
}

const CUBE: &str = "[[object]]\nprimitive = \"cube\"\n";

/// A scene drawing the mesh `obj` (relative to the scene file).
fn mesh_scene(obj: &str) -> String {
    format!("[[object]]\nmesh = \"{obj}\"\n")
}

/// A one-triangle OBJ with texcoords using material `m` from `mtl`.
fn obj_with_mtl(mtl: &str) -> String {
    format!(
        "mtllib {mtl}\nusemtl m\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\n\
         f 1/1 2/2 3/3\n"
    )
}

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

// ---------------------------------------------------------------------------------------
// Bad meshes, materials and textures

#[test]
fn mesh_file_missing() {
    let d = TempDir::new("mesh-missing");
    let s = scene(&d, "s.toml", &mesh_scene("absent.obj"));
    check_render_fails(&d, &[&s], "out.png", &["absent.obj", "no such file"]);
}

#[test]
fn obj_garbage_text() {
    let d = TempDir::new("obj-garbage");
    d.write(
        "garbage.obj",
        "Lorem ipsum dolor sit amet\n{ \"not\": \"an obj\" }\n<html></html>\n",
    );
    let s = scene(&d, "s.toml", &mesh_scene("garbage.obj"));
    check_render_fails(&d, &[&s], "out.png", &["garbage.obj", "no triangles"]);
}

#[test]
fn obj_garbage_in_a_statement() {
    let d = TempDir::new("obj-bad-number");
    d.write("bad.obj", "v 0 0 0\nv 1 zero 0\nv 0 1 0\nf 1 2 3\n");
    let s = scene(&d, "s.toml", &mesh_scene("bad.obj"));
    check_render_fails(&d, &[&s], "out.png", &["bad.obj", "line 2", "zero"]);
}

#[test]
fn obj_binary_bytes() {
    let d = TempDir::new("obj-binary");
    let bytes: Vec<u8> = (0..4096u32)
        .map(|i| (i.wrapping_mul(2_654_435_761) >> 13) as u8)
        .collect();
    d.write("binary.obj", &bytes);
    let s = scene(&d, "s.toml", &mesh_scene("binary.obj"));
    check_render_fails(&d, &[&s], "out.png", &["binary.obj", "binary data"]);
}

#[test]
fn obj_binary_bytes_after_valid_lines() {
    let d = TempDir::new("obj-binary-tail");
    let mut bytes = b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n".to_vec();
    bytes.extend_from_slice(&[0xff, 0x00, 0xfe, 0x80, b'\n', 0xc3]);
    d.write("tail.obj", &bytes);
    let s = scene(&d, "s.toml", &mesh_scene("tail.obj"));
    check_render_fails(&d, &[&s], "out.png", &["tail.obj", "binary data"]);
}

#[test]
fn obj_index_out_of_range() {
    let d = TempDir::new("obj-index");
    d.write("index.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n");
    let s = scene(&d, "s.toml", &mesh_scene("index.obj"));
    check_render_fails(
        &d,
        &[&s],
        "out.png",
        &["index.obj", "line 4", "out of range"],
    );
}

#[test]
fn obj_negative_normal_index_out_of_range() {
    // `tobj` 4.0.5 panicked on this one (overflow in debug builds). The face is skipped,
    // and a file with no other face has no triangles.
    let d = TempDir::new("obj-neg-index");
    d.write(
        "neg.obj",
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//-5 2//1 3//1\n",
    );
    let s = scene(&d, "s.toml", &mesh_scene("neg.obj"));
    check_render_fails(&d, &[&s], "out.png", &["neg.obj", "line 5", "out of range"]);
}

#[test]
fn obj_empty_file() {
    let d = TempDir::new("obj-empty");
    d.write("empty.obj", "");
    let s = scene(&d, "s.toml", &mesh_scene("empty.obj"));
    check_render_fails(&d, &[&s], "out.png", &["empty.obj", "no triangles"]);
}

#[test]
fn mtl_missing() {
    let d = TempDir::new("mtl-missing");
    d.write("m.obj", obj_with_mtl("absent.mtl"));
    let s = scene(&d, "s.toml", &mesh_scene("m.obj"));
    check_render_fails(
        &d,
        &[&s, "--strict"],
        "out.png",
        &["absent.mtl", "m.obj", "no such file", "strict"],
    );
}

#[test]
fn mtl_texture_missing() {
    let d = TempDir::new("mtl-texture-missing");
    d.write("m.mtl", "newmtl m\nKd 1 1 1\nmap_Kd absent.png\n");
    d.write("m.obj", obj_with_mtl("m.mtl"));
    let s = scene(&d, "s.toml", &mesh_scene("m.obj"));
    check_render_fails(
        &d,
        &[&s, "--strict"],
        "out.png",
        &["absent.png", "texture not found", "strict"],
    );
}

#[test]
fn quirky_obj_renders_with_one_warning_line_per_kind() {
    let d = TempDir::new("obj-quirks");
    d.write(
        "q.obj",
        b"mtllib absent.mtl\nusemtl m\no caf\xe9\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\n\
          f 1 2 3\nf 2 4 3\nl 1 2\nl 2 3\nf 1 2 9\n",
    );
    let args = [
        "render", "--mesh", "q.obj", "--size", "16x16", "-o", "q.png",
    ];
    let out = run_in(d.path(), &args);
    let what = describe(&args, &out);
    assert_eq!(out.status.code(), Some(0), "{what}");
    assert!(d.join("q.png").is_file(), "{what}");
    let stderr = String::from_utf8_lossy(&out.stderr);
    let lines: Vec<&str> = stderr.lines().collect();
    // Latin-1, the missing library, the unknown material, the lines, the bad face.
    assert_eq!(lines.len(), 5, "{what}");
    assert!(lines.iter().all(|l| l.starts_with("warning: ")), "{what}");
    assert!(stderr.contains("2 times, first at line 10"), "{what}");
    // The other commands that load the mesh print the same lines, once (grid loads once
    // for its six pictures).
    // `args` succeeds and prints `expected` warning lines.
    let warns = |args: &[&str], expected: usize| {
        let out = run_in(d.path(), args);
        let what = describe(args, &out);
        assert!(out.status.success(), "{what}");
        let stderr = String::from_utf8_lossy(&out.stderr);
        let warnings = stderr
            .lines()
            .filter(|l| l.starts_with("warning: "))
            .count();
        assert_eq!(warnings, expected, "{what}");
    };
    warns(
        &["grid", "--mesh", "q.obj", "--size", "16x16", "-o", "g.png"],
        5,
    );
    warns(&["compare", "--mesh", "q.obj", "--size", "16x16"], 5);
    // A batch prints each scene's warnings (the mesh is loaded once, its warnings belong to
    // both scenes).
    scene(&d, "a.toml", &mesh_scene("q.obj"));
    scene(&d, "b.toml", &mesh_scene("q.obj"));
    for jobs in ["1", "2"] {
        let args = [
            "render",
            "a.toml",
            "b.toml",
            "--size",
            "16x16",
            "--out-dir",
            "out",
            "--jobs",
            jobs,
        ];
        warns(&args, 10);
    }
    // Strict: one error line, no output.
    check_render_fails(
        &d,
        &["--mesh", "q.obj", "--size", "16x16", "--strict"],
        "strict.png",
        &["q.obj", "strict"],
    );
}

#[test]
fn stl_and_ply_render_with_mesh_and_normals() {
    let d = TempDir::new("stl-ply");
    // One triangle facing the default camera, as a binary STL and an ASCII PLY.
    let corners = [[-1.0f32, -1.0, 0.0], [1.0, -1.0, 0.0], [0.0, 1.0, 0.0]];
    let mut stl = vec![b' '; 80];
    stl.extend(1u32.to_le_bytes());
    for v in std::iter::once([0.0f32, 0.0, 1.0]).chain(corners) {
        stl.extend(v.iter().flat_map(|c| c.to_le_bytes()));
    }
    stl.extend([0, 0]);
    d.write("t.stl", &stl);
    d.write(
        "t.ply",
        "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n\
         property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n\
         -1 -1 0\n1 -1 0\n0 1 0\n3 0 1 2\n",
    );
    for (mesh, normals) in [
        ("t.stl", "file"),
        ("t.stl", "smooth"),
        ("t.ply", "faceted"),
        ("t.stl", "auto"),
        ("t.ply", "auto"),
    ] {
        let args = [
            "render",
            "--mesh",
            mesh,
            "--normals",
            normals,
            "--size",
            "16x16",
            "-o",
            "out.png",
        ];
        let out = run_in(d.path(), &args);
        assert_eq!(out.status.code(), Some(0), "{}", describe(&args, &out));
        assert!(out.stderr.is_empty(), "{}", describe(&args, &out));
        let img = open_png(&d.join("out.png"));
        assert_ne!(
            img.get_pixel(8, 8).0,
            [0, 0, 0],
            "{}",
            describe(&args, &out)
        );
    }
}

#[test]
fn inward_normals_are_warned_once_with_their_share() {
    // A closed tetrahedron wound outward, its four vertex normals pointing at its centre.
    let d = TempDir::new("inward-normals");
    d.write(
        "t.ply",
        "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n\
         property float z\nproperty float nx\nproperty float ny\nproperty float nz\n\
         element face 4\nproperty list uchar int vertex_indices\nend_header\n\
         0 0 0 1 1 1\n1 0 0 -1 1 1\n0 1 0 1 -1 1\n0 0 1 1 1 -1\n\
         3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n",
    );
    for (normals, expect) in [
        (
            "auto",
            vec!["t.ply: vertex normals point into the closed mesh; flipped"],
        ),
        ("file", vec![]),
    ] {
        let args = [
            "render",
            "--mesh",
            "t.ply",
            "--normals",
            normals,
            "--size",
            "16x16",
            "-o",
            "o.png",
        ];
        let out = run_in(d.path(), &args);
        assert_eq!(out.status.code(), Some(0), "{}", describe(&args, &out));
        let stderr = String::from_utf8_lossy(&out.stderr);
        let lines: Vec<&str> = stderr.lines().collect();
        assert_eq!(lines.len(), expect.len(), "{}", describe(&args, &out));
        for (line, want) in lines.iter().zip(&expect) {
            assert!(
                line.starts_with("warning: ") && line.contains(want),
                "{line}"
            );
            assert!(
                line.ends_with("(4 times: 4 of 4 vertex normals (100.0%))"),
                "{line}"
            );
        }
    }
}

#[test]
fn scene_texture_missing() {
    let d = TempDir::new("texture-missing");
    let s = scene(
        &d,
        "s.toml",
        &format!("{CUBE}[object.material]\ntexture = \"absent.png\"\n"),
    );
    check_render_fails(&d, &[&s], "out.png", &["absent.png", "no such file"]);
}

#[test]
fn texture_not_an_image() {
    let d = TempDir::new("texture-text");
    d.write("text.png", "this is a text file with a .png name\n");
    let s = scene(
        &d,
        "s.toml",
        &format!("{CUBE}[object.material]\ntexture = \"text.png\"\n"),
    );
    check_render_fails(&d, &[&s], "out.png", &["text.png", "png"]);
}

#[test]
fn texture_truncated_png() {
    let d = TempDir::new("texture-truncated");
    let checker =
        std::fs::read(Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/textures/checker.png"))
            .unwrap();
    d.write("cut.png", &checker[..checker.len() / 2]);
    let s = scene(
        &d,
        "s.toml",
        &format!("{CUBE}[object.material]\ntexture = \"cut.png\"\n"),
    );
    check_render_fails(&d, &[&s], "out.png", &["cut.png"]);
}

#[test]
fn mtl_texture_not_an_image() {
    let d = TempDir::new("mtl-texture-text");
    d.write("text.png", "not an image\n");
    d.write("m.mtl", "newmtl m\nKd 1 1 1\nmap_Kd text.png\n");
    d.write("m.obj", obj_with_mtl("m.mtl"));
    let s = scene(&d, "s.toml", &mesh_scene("m.obj"));
    check_render_fails(&d, &[&s], "out.png", &["text.png", "png"]);
}

#[test]
fn mtl_negative_shininess() {
    // The scene's `shininess = -1` is refused; the same value from an MTL's `Ns` must be too
    // (`pow(x, -5)` in the shader turns the whole surface white).
    let d = TempDir::new("mtl-ns-negative");
    d.write("bad-ns.mtl", "newmtl m\nKd 0.5 0.5 0.5\nKs 1 1 1\nNs -5\n");
    d.write("bad-ns.obj", obj_with_mtl("bad-ns.mtl"));
    let s = scene(&d, "s.toml", &mesh_scene("bad-ns.obj"));
    check_render_fails(
        &d,
        &[&s, "--size", "16x16"],
        "out.png",
        &["bad-ns.", "ns|shininess", ">= 0|negative"],
    );
}

#[test]
fn mtl_negative_colour() {
    // As the scene's colours, an MTL's Ka/Kd/Ks must be >= 0.
    let d = TempDir::new("mtl-kd-negative");
    d.write("bad-kd.mtl", "newmtl m\nKd -1 0.5 0.5\n");
    d.write("bad-kd.obj", obj_with_mtl("bad-kd.mtl"));
    let s = scene(&d, "s.toml", &mesh_scene("bad-kd.obj"));
    check_render_fails(
        &d,
        &[&s, "--size", "16x16"],
        "out.png",
        &["bad-kd.", "kd|diffuse", ">= 0|negative"],
    );
}

// ---------------------------------------------------------------------------------------
// Bad output paths (the scene is fine: these fail only when writing)

#[test]
fn output_directory_missing() {
    let d = TempDir::new("out-dir-missing");
    check_render_fails(
        &d,
        &["--size", "16x16"],
        "no-such-dir/out.png",
        &[
            "no-such-dir/out.png",
            "directory no-such-dir does not exist",
        ],
    );
    // Two levels: the directory named is the whole missing path, with how to make it.
    check_render_fails(
        &d,
        &["--size", "16x16"],
        "nodir/sub/a.png",
        &[
            "the directory nodir/sub does not exist",
            "mkdir -p nodir/sub",
        ],
    );
    assert!(!d.join("nodir").exists());
}

#[test]
fn output_is_a_directory() {
    let d = TempDir::new("out-is-dir");
    std::fs::create_dir(d.join("folder.png")).unwrap();
    check_render_fails(
        &d,
        &["--size", "16x16"],
        "folder.png",
        &["folder.png", "directory"],
    );
    assert!(d.join("folder.png").is_dir());
}

#[test]
fn output_is_a_directory_without_extension() {
    let d = TempDir::new("out-is-dir-noext");
    std::fs::create_dir(d.join("folder")).unwrap();
    check_render_fails(&d, &["--size", "16x16"], "folder", &["folder"]);
    assert!(d.join("folder").is_dir());
}

#[test]
fn gif_or_apng_without_frames_asks_for_frames() {
    let d = TempDir::new("out-gif");
    for output in ["a.gif", "a.apng"] {
        check_render_fails(
            &d,
            &["--size", "16x16"],
            output,
            &[output, "turntable", "--frames N"],
        );
    }
}

#[test]
fn output_without_png_extension() {
    let d = TempDir::new("out-ext");
    check_render_fails(&d, &["--size", "16x16"], "out.jpg", &["out.jpg", ".png"]);
    check_render_fails(&d, &["--size", "16x16"], "out", &["out", ".png"]);
}

// ---------------------------------------------------------------------------------------
// Command lines clap refuses: one line too, exit code 1; help and version exit 0

#[test]
fn mistyped_flag_is_one_line_with_the_suggestion() {
    let d = TempDir::new("mistyped-flag");
    check_render_fails(
        &d,
        &["--sise", "16x16"],
        "out.png",
        &["unexpected argument '--sise' (did you mean --size?); see blinn-phong render --help"],
    );
    check_render_fails(
        &d,
        &["--origin", "eye"],
        "out.png",
        &["'eye'", "--origin", "possible values: camera, world"],
    );
}

#[test]
fn mistyped_command_is_one_line() {
    let d = TempDir::new("mistyped-command");
    let args = ["rendr"];
    let line = assert_error(&args, &run_in(d.path(), &args));
    assert_mentions(&args, &line, &["'rendr'", "did you mean render?"]);
}

#[test]
fn help_and_version_exit_0_on_stdout() {
    let d = TempDir::new("help-version");
    for args in [
        &["--help"][..],
        &["render", "--help"],
        &["-V"],
        &["--version"],
    ] {
        let out = run_in(d.path(), args);
        let what = describe(args, &out);
        assert_eq!(out.status.code(), Some(0), "{what}");
        assert!(!out.stdout.is_empty() && out.stderr.is_empty(), "{what}");
    }
    let out = run_in(d.path(), &["render", "--help"]);
    let help = String::from_utf8_lossy(&out.stdout);
    assert!(
        help.contains("+y, -y, +z, -z, +x, -x"),
        "--up's values:\n{help}"
    );
}

// ---------------------------------------------------------------------------------------
// Good input

/// Opens `path` as a PNG; checks it is one by its signature, not only by what decodes.
fn open_png(path: &Path) -> image::RgbImage {
    let bytes = std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    assert!(
        bytes.starts_with(b"\x89PNG\r\n\x1a\n"),
        "{}: not a PNG",
        path.display()
    );
    image::load_from_memory_with_format(&bytes, image::ImageFormat::Png)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
        .into_rgb8()
}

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
