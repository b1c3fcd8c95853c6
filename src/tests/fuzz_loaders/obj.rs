//! Hand-made bad OBJ inputs, and the OBJ loader's limits.

use std::path::Path;

use crate::scene::WarningKind;
use crate::scene::mesh::{load_obj, load_obj_str};

use super::common::TempDir;
use super::inputs::{asset, garbage, utf16le};
use super::watch::{bounded, describe, must_return};

/// `load_obj_str` on `text` must fail with a message containing `needle`.
fn obj_error(text: &str, needle: &str) {
    let owned = text.to_owned();
    let r = must_return(describe(text.as_bytes()), move || {
        load_obj_str("bad.obj", &owned, 1_000_000).map(|f| f.parts.len())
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
    .parts
    .iter()
    .map(|p| p.mesh.triangle_count())
    .sum()
}

const TRI: &str = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";

/// `face` (its last line) after a good triangle is skipped with a warning of `kind`
/// naming its line.
fn obj_skipped(face: &str, kind: WarningKind) {
    let text = format!("{TRI}f 1 2 3\n{face}\n");
    let owned = text.clone();
    let file = must_return(describe(text.as_bytes()), move || {
        load_obj_str("skip.obj", &owned, 1_000_000)
    })
    .unwrap_or_else(|e| panic!("{e}"))
    .unwrap_or_else(|e| panic!("{face:?} refused: {e}"));
    let total: usize = file.parts.iter().map(|p| p.mesh.triangle_count()).sum();
    assert_eq!(total, 1, "{face:?}");
    let w = file.warnings.0.iter().find(|w| w.kind == kind);
    assert_eq!(
        w.map(|w| w.first_line),
        Some(Some(4 + face.lines().count())),
        "{face:?}: {}",
        file.warnings
    );
}

#[test]
fn obj_bad_inputs_are_clear_errors() {
    obj_error("", "no triangles");
    obj_error("# only a comment\n\n   \n", "no triangles");
    // Truncated: in a number, in a face, after the vertices.
    obj_error("v 0 0 0\nv 1 0 0\nv 0 1", "a vertex needs x y z");
    obj_error(&format!("{TRI}f 1 2"), "no triangles");
    // Vertices alone are a point cloud (src/tests/points.rs), not an error.
    let cloud = load_obj_str("cloud.obj", TRI, 1_000_000).expect("a point cloud");
    assert!(cloud.parts[0].mesh.is_points());
    // Truncated faces, indices out of range, zero, relative past the start, repeated: the
    // face is skipped with a warning.
    let invalid = WarningKind::InvalidFace;
    obj_skipped("f 1 2", invalid);
    obj_skipped("f 1 2 4", invalid);
    obj_skipped("f 0 1 2", invalid);
    obj_skipped("f -1 -2 -4", invalid);
    obj_skipped("f 1 2 1", invalid);
    obj_skipped("vt 0 0\nf 1/2 2/1 3/1", invalid);
    obj_skipped("vn 0 0 1\nf 1//1 2//1 3//-2", invalid);
    // Lines and points.
    obj_skipped("l 1 2 3", WarningKind::LinesAndPoints);
    obj_skipped("p 1", WarningKind::LinesAndPoints);
    // Tokens that are no index at all are errors.
    obj_error(
        &format!("{TRI}f 1 2 99999999999999999999\n"),
        "not an integer",
    );
    obj_error(&format!("{TRI}f 1/2/ 2 3\n"), "is not v, v/vt");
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
    obj_error(&format!("{TRI}l 1 2 3\np 1 2\n"), "only lines and points");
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
    // One face of 200 000 corners: 199 998 triangles.
    let mut huge = String::new();
    for k in 0..200_000 {
        let a = f64::from(k) * std::f64::consts::TAU / 200_000.0;
        huge.push_str(&format!("v {} {} 0\n", a.cos(), a.sin()));
    }
    huge.push('f');
    for k in 1..=200_000 {
        huge.push_str(&format!(" {k}"));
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
    let mut face = String::new();
    for k in 0..30 {
        face.push_str(&format!(
            "v {} {} 0\n",
            f64::from(k).cos(),
            f64::from(k).sin()
        ));
    }
    face.push('f');
    for k in 1..=30 {
        face.push_str(&format!(" {k}"));
    }
    let e = load_obj_str("big.obj", &face, 27).unwrap_err().to_string();
    assert!(e.contains("28 triangles exceed the limit of 27"), "{e}");
}

#[test]
fn obj_files_binary_utf16_and_oversized_are_refused() {
    let dir = TempDir::new("objfiles");
    let cases: Vec<(&str, Vec<u8>, &str)> = vec![
        ("binary.obj", garbage(4096), "binary data"),
        (
            "png.obj",
            asset("assets/textures/checker.png"),
            "binary data",
        ),
        ("empty.obj", Vec::new(), "no triangles"),
    ];
    for (name, bytes, needle) in cases {
        let path = dir.write(name, &bytes);
        let e = load_obj(&path, 1000).unwrap_err().to_string();
        assert!(e.contains(name) && e.contains(needle), "{name}: {e}");
    }
    // UTF-16 with a byte order mark is decoded (a warning); without one it is NULs and
    // ASCII, which is binary.
    let path = dir.write("utf16.obj", utf16le(&format!("{TRI}f 1 2 3\n")));
    let file = load_obj(&path, 1000).unwrap();
    assert_eq!(file.parts[0].mesh.triangle_count(), 1);
    assert!(
        file.warnings.has(WarningKind::Utf16Text),
        "{}",
        file.warnings
    );
    let no_bom = &utf16le(&format!("{TRI}f 1 2 3\n"))[2..];
    let path = dir.write("utf16-nobom.obj", no_bom);
    let e = load_obj(&path, 1000).unwrap_err().to_string();
    assert!(e.contains("binary data"), "{e}");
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
        load_obj_str("exponents.obj", &text, 10).map(|f| f.parts.len())
    })
    .unwrap_or_else(|e| panic!("{e}"));
    assert!(outcome.value.is_ok());
    assert!(
        outcome.largest_alloc <= 4 * len,
        "a {len}-byte OBJ made a {}-byte allocation",
        outcome.largest_alloc
    );
}
