//! A model file's emission end to end: MTL `Ke` and glTF `emissiveFactor` are added to
//! every fragment by the corrected set (C10), and refused in one line by the tutorial set,
//! which has no emission term, as a scene file's `emission` is.

mod common;

use common::cli::check_render_fails;
use common::{TempDir, describe, run_in};

/// A unit square facing +Z with the material `m` of `name`.mtl, whose text is `mtl`.
fn square(dir: &TempDir, name: &str, mtl: &str) -> String {
    dir.write(&format!("{name}.mtl"), mtl);
    dir.write(
        &format!("{name}.obj"),
        format!(
            "mtllib {name}.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvn 0 0 1\nusemtl m\n\
             f 1//1 2//1 3//1\nf 1//1 3//1 4//1\n"
        ),
    );
    format!("{name}.obj")
}

const MATERIAL: &str = "newmtl m\nKa 0 0 0\nKd 0.2 0.2 0.2\nKs 0 0 0\n";

fn render(dir: &TempDir, args: &[&str]) -> std::process::Output {
    let mut a = vec!["render", "--size", "32x32"];
    a.extend_from_slice(args);
    run_in(dir.path(), &a)
}

#[test]
fn mtl_ke_is_added_to_every_fragment_by_the_corrected_set() {
    let dir = TempDir::new("emission-ke");
    let plain = square(&dir, "plain", &format!("{MATERIAL}Ke 0 0 0\n"));
    let glowing = square(&dir, "glowing", &format!("{MATERIAL}Ke 0.5 0.25 0\n"));
    for (obj, png) in [(&plain, "plain.png"), (&glowing, "glowing.png")] {
        let args = ["--mesh", obj.as_str(), "-o", png];
        let out = render(&dir, &args);
        assert!(out.status.success(), "{}", describe(&args, &out));
    }
    let a = image::open(dir.join("plain.png")).unwrap().to_rgb8();
    let b = image::open(dir.join("glowing.png")).unwrap().to_rgb8();
    let mut covered = 0;
    for (p, q) in a.pixels().zip(b.pixels()) {
        // The square is lit (diffuse 0.2 at most): a covered pixel is never black.
        assert_eq!(
            p.0 == [0, 0, 0],
            q.0 == [0, 0, 0],
            "{p:?} {q:?}: coverage differs"
        );
        if p.0 == [0, 0, 0] {
            continue;
        }
        covered += 1;
        // Emission (0.5, 0.25, 0) of 255 added: 127.5, 63.75 and 0, within rounding.
        let rise = [0, 1, 2].map(|c| i32::from(q.0[c]) - i32::from(p.0[c]));
        assert!(
            (rise[0] - 128).abs() <= 1 && (rise[1] - 64).abs() <= 1 && rise[2] == 0,
            "{p:?} -> {q:?}: rose by {rise:?}, want [128, 64, 0]"
        );
    }
    assert!(covered > 50, "{covered} pixels covered");
}

#[test]
fn the_tutorial_set_refuses_a_files_emission_and_draws_a_file_without() {
    let dir = TempDir::new("emission-tutorial");
    let plain = square(&dir, "plain", &format!("{MATERIAL}Ke 0 0 0\n"));
    let glowing = square(&dir, "glowing", &format!("{MATERIAL}Ke 0.5 0.25 0\n"));
    let tutorial = ["--size", "32x32", "--shaders", "tutorial"];
    // One line naming the file and the cure, exit code 1, the output untouched.
    check_render_fails(
        &dir,
        &[&["--mesh", glowing.as_str()][..], &tutorial].concat(),
        "out.png",
        &["glowing.obj", "emission", "--shaders corrected"],
    );
    // A glTF file's emissiveFactor, the same way.
    let floats: [f32; 9] = [0., 0., 0., 1., 0., 0., 0., 1., 0.];
    let bin: Vec<u8> = floats.iter().flat_map(|f| f.to_le_bytes()).collect();
    dir.write("t.bin", &bin);
    dir.write(
        "t.gltf",
        format!(
            "{{\"asset\": {{\"version\": \"2.0\"}}, \"scene\": 0, \
             \"scenes\": [{{\"nodes\": [0]}}], \"nodes\": [{{\"mesh\": 0}}], \
             \"meshes\": [{{\"primitives\": [{{\"attributes\": {{\"POSITION\": 0}}, \
             \"material\": 0}}]}}], \
             \"materials\": [{{\"emissiveFactor\": [1, 0.5, 0]}}], \
             \"buffers\": [{{\"uri\": \"t.bin\", \"byteLength\": {0}}}], \
             \"bufferViews\": [{{\"buffer\": 0, \"byteLength\": {0}}}], \
             \"accessors\": [{{\"bufferView\": 0, \"componentType\": 5126, \"type\": \"VEC3\", \
             \"count\": 3, \"min\": [0, 0, 0], \"max\": [1, 1, 0]}}]}}",
            bin.len()
        ),
    );
    check_render_fails(
        &dir,
        &[&["--mesh", "t.gltf"][..], &tutorial].concat(),
        "out.png",
        &["t.gltf", "emission", "--shaders corrected"],
    );
    // Ke 0 is no emission: drawn.
    let args = [
        &["render", "--mesh", plain.as_str(), "-o", "out.png"][..],
        &tutorial,
    ]
    .concat();
    let out = run_in(dir.path(), &args);
    assert!(out.status.success(), "{}", describe(&args, &out));
}
