//! The `blinn-phong` binary end to end: bad meshes, materials and textures, each failing by
//! the contract of [`check_render_fails`](common::cli::check_render_fails) (exit code 1,
//! one line on stderr naming the file and the problem, the output directory as it was);
//! and meshes with quirks, STL and PLY, that render with their warnings.

mod common;

use std::path::Path;

use common::cli::{CUBE, check_render_fails, mesh_scene, obj_with_mtl, open_png, scene};
use common::{TempDir, describe, run_in};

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
    // A closed tetrahedron wound outward, its four vertex normals pointing at its centroid
    // (1/4, 1/4, 1/4): flipped, they point away from it, and light every face from outside.
    let d = TempDir::new("inward-normals");
    d.write(
        "t.ply",
        "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n\
         property float z\nproperty float nx\nproperty float ny\nproperty float nz\n\
         element face 4\nproperty list uchar int vertex_indices\nend_header\n\
         0 0 0 1 1 1\n1 0 0 -3 1 1\n0 1 0 1 -3 1\n0 0 1 1 1 -3\n\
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
