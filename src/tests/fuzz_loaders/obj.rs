//! Hand-made bad OBJ inputs, and the OBJ loader's limits.

use std::path::Path;

use crate::scene::mesh::{load_obj, load_obj_str};

use super::common::TempDir;
use super::inputs::{asset, garbage, utf16le};
use super::watch::{bounded, describe, must_return};

/// `load_obj_str` on `text` must fail with a message containing `needle`.
fn obj_error(text: &str, needle: &str) {
    let owned = text.to_owned();
    let r = must_return(describe(text.as_bytes()), move || {
        load_obj_str("bad.obj", &owned, 1_000_000).map(|p| p.len())
    })
    .unwrap_or_else(|e| panic!("{e}"));
    match r {
        Ok(n) => panic!("accepted ({n} parts): {text:?}"),
        Err(e) => assert!(
            e.to_string().contains(needle),
            "{text:?}: the error {e:?} lacks {needle:?}"
        ),
    }
}

fn obj_triangles(text: &str) -> usize {
    let owned = text.to_owned();
    must_return(describe(text.as_bytes()), move || {
        load_obj_str("ok.obj", &owned, 1_000_000)
    })
    .unwrap_or_else(|e| panic!("{e}"))
    .unwrap_or_else(|e| panic!("refused: {e}"))
    .iter()
    .map(|p| p.mesh.triangle_count())
    .sum()
}

const TRI: &str = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";

#[test]
fn obj_bad_inputs_are_clear_errors() {
    obj_error("", "no triangles");
    obj_error("# only a comment\n\n   \n", "no triangles");
    // Truncated: in a number, in a face, after the vertices.
    obj_error("v 0 0 0\nv 1 0 0\nv 0 1", "a vertex needs x y z");
    obj_error(&format!("{TRI}f 1 2"), "at least 3 vertices");
    obj_error(TRI, "no triangles");
    // Indices out of range, zero, relative past the start, overflowing.
    obj_error(&format!("{TRI}f 1 2 4\n"), "out of range");
    obj_error(&format!("{TRI}f 0 1 2\n"), "index 0 is invalid");
    obj_error(&format!("{TRI}f -1 -2 -4\n"), "out of range");
    obj_error(
        &format!("{TRI}f 1 2 99999999999999999999\n"),
        "not an integer",
    );
    obj_error(&format!("{TRI}vt 0 0\nf 1/2 2/1 3/1\n"), "out of range");
    obj_error(
        &format!("{TRI}vn 0 0 1\nf 1//1 2//1 3//-2\n"),
        "out of range",
    );
    obj_error(&format!("{TRI}f 1/ 2 3\n"), "is not v, v/vt");
    // Non-finite numbers: NaN, infinity, 1e308 (infinite in f32), w = 0.
    obj_error("v nan 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "not finite");
    obj_error("v 1e308 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "not finite");
    obj_error("v -inf 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "not finite");
    obj_error("v 1 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "w is zero");
    obj_error(
        &format!("{TRI}vn nan 0 1\nf 1//1 2//1 3//1\n"),
        "not finite",
    );
    obj_error(&format!("{TRI}vt 1e308 0\nf 1/1 2/1 3/1\n"), "not finite");
    // Lines and points only.
    obj_error(&format!("{TRI}l 1 2 3\np 1 2\n"), "no triangles");
    // Mixed presence of normals within a part.
    obj_error(&format!("{TRI}vn 0 0 1\nf 1//1 2//1 3\n"), "normals");
}

#[test]
fn obj_polygons_and_huge_faces_are_triangulated() {
    assert_eq!(obj_triangles(&format!("{TRI}v 1 1 0\nf 1 2 4 3\n")), 2);
    let mut ngon = String::new();
    for k in 0..100 {
        let a = f64::from(k) * std::f64::consts::TAU / 100.0;
        ngon.push_str(&format!("v {} {} 0\n", a.cos(), a.sin()));
    }
    ngon.push('f');
    for k in 1..=100 {
        ngon.push_str(&format!(" {k}"));
    }
    assert_eq!(obj_triangles(&ngon), 98);
    // One face of 200 000 corners (all the same three vertices): 199 998 triangles.
    let mut huge = format!("{TRI}f");
    for k in 0..200_000 {
        huge.push_str([" 1", " 2", " 3"][k % 3]);
    }
    assert_eq!(obj_triangles(&huge), 199_998);
}

#[test]
fn meshes_above_the_size_limit_are_refused_with_a_message() {
    let mut text = String::from(TRI);
    for _ in 0..11 {
        text.push_str("f 1 2 3\n");
    }
    let e = load_obj_str("big.obj", &text, 10).unwrap_err().to_string();
    assert!(e.contains("11 triangles exceed the limit of 10"), "{e}");
    // A face of 30 corners is 28 triangles.
    let mut face = String::from(TRI) + "f";
    for k in 0..30 {
        face.push_str([" 1", " 2", " 3"][k % 3]);
    }
    let e = load_obj_str("big.obj", &face, 27).unwrap_err().to_string();
    assert!(e.contains("28 triangles exceed the limit of 27"), "{e}");
}

#[test]
fn obj_files_binary_utf16_and_oversized_are_refused() {
    let dir = TempDir::new("objfiles");
    let cases: Vec<(&str, Vec<u8>, &str)> = vec![
        ("binary.obj", garbage(4096), "not UTF-8"),
        ("png.obj", asset("assets/textures/checker.png"), "not UTF-8"),
        (
            "utf16.obj",
            utf16le(&format!("{TRI}f 1 2 3\n")),
            "not UTF-8",
        ),
        ("empty.obj", Vec::new(), "no triangles"),
    ];
    for (name, bytes, needle) in cases {
        let path = dir.write(name, &bytes);
        let e = load_obj(&path, 1000).unwrap_err().to_string();
        assert!(e.contains(name) && e.contains(needle), "{name}: {e}");
    }
    // UTF-16 without a byte order mark is valid UTF-8 (NULs and ASCII): no statement
    // parses, so there are no triangles.
    let no_bom = &utf16le(&format!("{TRI}f 1 2 3\n"))[2..];
    let path = dir.write("utf16-nobom.obj", no_bom);
    let e = load_obj(&path, 1000).unwrap_err().to_string();
    assert!(e.contains("no triangles"), "{e}");
    // A sparse file just over the 2 GiB limit is refused without being read.
    let path = dir.join("huge.obj");
    let f = std::fs::File::create(&path).unwrap();
    f.set_len(crate::files::MAX_MESH_FILE_BYTES + 1).unwrap();
    let e = load_obj(&path, 1000).unwrap_err().to_string();
    assert!(e.contains("exceed the limit"), "{e}");
    // A directory and a device are not files.
    assert!(load_obj(dir.path(), 1000).is_err());
    assert!(load_obj(Path::new("/dev/zero"), 1000).is_err());
}

/// The OBJ loader's normalized copy of the text stays proportionate to the file: numbers
/// are rewritten in their shortest form. Before, they were written with `{}`, which spells
/// `1e38` as 39 digits and `1e-45` as 47 characters: a file of such coordinates grew
/// tenfold in the copy (a 2 GiB OBJ, the size limit, to about 20 GB).
#[test]
fn obj_normalized_copy_is_proportionate() {
    let mut text = String::new();
    for _ in 0..50_000 {
        text.push_str("v 1e38 -1e-45 3e-39\n");
    }
    text.push_str("f 1 2 3\n");
    let len = text.len();
    let outcome = bounded("50 000 vertices of extreme exponents", move || {
        load_obj_str("exponents.obj", &text, 10).map(|p| p.len())
    })
    .unwrap_or_else(|e| panic!("{e}"));
    assert!(outcome.value.is_ok());
    assert!(
        outcome.largest_alloc <= 4 * len,
        "a {len}-byte OBJ made a {}-byte allocation",
        outcome.largest_alloc
    );
}
