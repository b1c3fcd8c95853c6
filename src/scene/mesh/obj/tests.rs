//! The OBJ/MTL loader's tests.

use glam::Vec2;

use super::super::test_util::temp_dir;
use super::*;
use crate::scene::warnings::{WarningKind, Warnings};

const MAX: usize = 1_000_000;

#[test]
fn far_vertices_are_stored_relative_to_a_local_origin() {
    // 1e6 + 0.3 is no f32 (spacing 0.0625): parsed in f64, the origin is the multiple
    // of 256 nearest the first vertex, and the f32 positions hold only the offsets.
    let parts =
        load_str("v 1000000.3 -2000000.7 5.25\nv 1000001.3 -2000000.7 5.25\nv 1000000.3 -1999999.7 5.25\nf 1 2 3\n")
            .unwrap();
    let o = parts[0].origin;
    assert_eq!(o, DVec3::new(999936.0, -2000128.0, 0.0));
    let p = parts[0].mesh.positions[0].as_dvec3() + o;
    assert!(
        (p - DVec3::new(1000000.3, -2000000.7, 5.25)).length() < 2e-5,
        "{p}"
    );
    let q = parts[0].mesh.positions[1] - parts[0].mesh.positions[0];
    assert_eq!(q, Vec3::X, "edges are exact at this scale");
    // Near zero nothing moves: positions are what f32 reads.
    let near = load_str("v 100.3 -0.7 5.25\nv 1 0 0\nv 0 1 0\nf 1 2 3\n").unwrap();
    assert_eq!(near[0].origin, DVec3::ZERO);
    assert_eq!(near[0].mesh.positions[0], Vec3::new(100.3, -0.7, 5.25));
}

fn load_str(text: &str) -> Result<Vec<MeshPart>> {
    load_obj_str("test.obj", text, MAX).map(|f| f.parts)
}

/// The warnings of loading `text`, which must load.
fn warnings_of(text: &str) -> Warnings {
    load_obj_str("test.obj", text, MAX).unwrap().warnings
}

/// The first warning of `kind`, which must be there.
fn warning(w: &Warnings, kind: WarningKind) -> &crate::scene::LoadWarning {
    w.0.iter()
        .find(|x| x.kind == kind)
        .unwrap_or_else(|| panic!("no {kind:?} in {w}"))
}

fn one(text: &str) -> Mesh {
    let mut parts = load_str(text).unwrap();
    assert_eq!(parts.len(), 1);
    parts.remove(0).mesh
}

/// The error message, checking that it is an `Error::Mesh` naming `path`.
fn mesh_err<T: std::fmt::Debug>(r: Result<T>, path: &Path) -> String {
    match r {
        Err(Error::Mesh { path: p, message }) => {
            assert_eq!(p, path, "error names {p:?}: {message}");
            message
        }
        other => panic!("expected Error::Mesh for {path:?}, got {other:?}"),
    }
}

fn str_err(text: &str) -> String {
    mesh_err(load_str(text), Path::new("test.obj"))
}

/// The triangles as position triples.
fn tri_positions(m: &Mesh) -> Vec<[Vec3; 3]> {
    m.indices
        .chunks(3)
        .map(|t| [0, 1, 2].map(|k| m.positions[t[k] as usize]))
        .collect()
}

const QUAD: &str = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n";

#[test]
fn quad_is_triangulated_as_a_fan() {
    let m = one(QUAD);
    assert_eq!(m.triangle_count(), 2);
    let (a, b, c, d) = (Vec3::ZERO, Vec3::X, Vec3::new(1.0, 1.0, 0.0), Vec3::Y);
    assert_eq!(tri_positions(&m), vec![[a, b, c], [a, c, d]]);
    assert!(m.texcoords.is_none());
}

#[test]
fn missing_normals_are_computed() {
    let m = one(QUAD);
    // A CCW quad in the XY plane seen from +Z: every smooth normal is +Z.
    assert_eq!(m.normals.len(), 4);
    assert!(m.normals.iter().all(|&n| n == Vec3::Z), "{:?}", m.normals);
}

#[test]
fn given_normals_and_texcoords_are_kept() {
    let text = "v 0 0 0\nv 1 0 0\nv 0 1 0\n\
                vt 0.25 0.5\nvt 0.75 0.5\nvt 0.5 1\n\
                vn 0 0 2\nvn 1 0 0\nvn 0 -1 0\n\
                f 1/1/3 2/2/1 3/3/2\n";
    let m = one(text);
    let tc = m.texcoords.as_ref().unwrap();
    let expect = [
        (Vec3::ZERO, Vec2::new(0.25, 0.5), Vec3::NEG_Y),
        (Vec3::X, Vec2::new(0.75, 0.5), Vec3::new(0.0, 0.0, 2.0)),
        (Vec3::Y, Vec2::new(0.5, 1.0), Vec3::X),
    ];
    for (k, &i) in m.indices.iter().enumerate() {
        let i = i as usize;
        assert_eq!((m.positions[i], tc[i], m.normals[i]), expect[k]);
    }
}

#[test]
fn relative_indices_comments_and_w_are_understood() {
    let text = "# header\n  v 4 0 0 2 # w = 2\n\tv 0 1 0\nv 0 0 1   # trailing\n\
                vt 0.5\nf -3/-1 -2/-1 -1/-1 # face\nl 1 2 3\np 1\ns off\n";
    let m = one(text);
    assert_eq!(m.triangle_count(), 1, "the l line must not become a face");
    assert_eq!(m.positions, vec![Vec3::X * 2.0, Vec3::Y, Vec3::Z]);
    // `vt u` means v = 0.
    assert_eq!(m.texcoords.unwrap(), vec![Vec2::new(0.5, 0.0); 3]);
}

#[test]
fn byte_order_mark_and_crlf_are_accepted() {
    let m = one("\u{feff}v 0 0 0\r\nv 1 0 0\r\nv 0 1 0\r\nf 1 2 3\r\n");
    assert_eq!(m.positions, vec![Vec3::ZERO, Vec3::X, Vec3::Y]);
}

#[test]
fn names_groups_and_parts() {
    let text = "v 0 0 0\nv 1 0 0\nv 0 1 0\n  o first one\nf 1 2 3\ng\nf 3 2 1\no empty\n";
    let parts = load_str(text).unwrap();
    let names: Vec<&str> = parts.iter().map(|p| p.name.as_str()).collect();
    assert_eq!(names, ["first one", "unnamed_object"]);
    assert!(parts.iter().all(|p| p.material.is_none()));
    // The second part's normals face -Z (its triangle winds the other way).
    assert!(parts[1].mesh.normals.iter().all(|&n| n == Vec3::NEG_Z));
}

#[test]
fn out_of_range_and_malformed_indices_are_errors() {
    let v = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvn 0 0 1\n";
    for (face, needle) in [
        ("f 1 2 x", "not an integer"),
        ("f 1/1/1/1 2 3", "not v, v/vt"),
        ("f 1/2/ 2 3", "not v, v/vt"),
        ("f / 2 3", "not v, v/vt"),
    ] {
        let msg = str_err(&format!("{v}{face}\n"));
        assert!(
            msg.contains("line 6") && msg.contains(needle),
            "{face}: {msg}"
        );
    }
}

#[test]
fn empty_reference_fields_read_as_the_vertex_alone_with_a_warning() {
    // Cura's meshes (hms_platform.obj) write `f 1/ 2/ 3/`.
    let v = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\n";
    let plain = one(&format!("{v}f 1 2 3\nf 2 4 3\n"));
    let text = format!("{v}f 1/ 2/ 3/\nf 2// 4// 3//\n");
    assert_eq!(one(&text).indices, plain.indices);
    let w = warnings_of(&text);
    let w = warning(&w, WarningKind::EmptyReferenceFields);
    assert_eq!((w.count, w.first_line), (6, Some(5)));
}

#[test]
fn free_form_geometry_is_skipped_with_a_warning_and_alone_is_refused() {
    // A Bezier patch as the OBJ specification writes one, beside a triangle.
    let v = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\n";
    let patch = "cstype bezier\ndeg 1 1\nsurf 0 1 0 1 1 2 3 4\nparm u 0 1\nparm v 0 1\nend\n";
    let text = format!("{v}f 1 2 3\n{patch}");
    assert_eq!(one(&text).indices, one(&format!("{v}f 1 2 3\n")).indices);
    let w = warnings_of(&text);
    let w = warning(&w, WarningKind::FreeFormGeometry);
    assert_eq!((w.count, w.first_line, &*w.detail), (6, Some(6), "cstype"));
    let e = str_err(&format!("{v}{patch}"));
    assert!(e.contains("no triangles") && e.contains("free-form"), "{e}");
}

#[test]
fn faces_referencing_nothing_are_skipped_with_a_warning() {
    let v = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvn 0 0 1\nf 1 2 3\n";
    for (face, needle) in [
        ("f 1 2 4", "vertex index 4 is out of range"),
        ("f 1 2 -4", "vertex index -4 is out of range"),
        ("f 0 1 2", "index 0"),
        ("f 1/2 2/1 3/1", "texcoord index 2"),
        ("f 1//2 2//1 3//1", "normal index 2"),
        // The next four panic inside tobj 4.0.5 in debug builds (overflow); in release the
        // last one wraps and silently reads a misaligned normal.
        ("f 1//-5 2//-5 3//-5", "normal index -5"),
        ("f 1//9000000000000000000 2//1 3//1", "out of range"),
        ("f 1/-9223372036854775808 2/1 3/1", "out of range"),
        ("f 1//6148914691236517207 2//1 3//1", "out of range"),
        ("f 1 2", "at least 3"),
        (
            "f 1 2 1",
            "vertex 1 is used twice, which leaves fewer than 3",
        ),
    ] {
        let text = format!("{v}{face}\nf 3 2 1\n");
        let w = warnings_of(&text);
        let w = warning(&w, WarningKind::InvalidFace);
        assert_eq!((w.count, w.first_line), (1, Some(7)), "{face}");
        assert!(w.detail.contains(needle), "{face}: {}", w.detail);
        assert_eq!(one(&text).triangle_count(), 2, "{face}");
    }
    // A reference to a vertex defined only later is out of range too.
    let text = "f 1 2 3\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
    assert_eq!(
        warning(&warnings_of(text), WarningKind::InvalidFace).first_line,
        Some(1)
    );
}

#[test]
fn repeated_corners_are_dropped_with_a_warning() {
    // tobj reads these; the repeated corner is dropped and the rest triangulated.
    let v = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n";
    for face in [
        "f 1 2 2 3 4",
        "f 1 2 3 4 1",
        "f 1 2 3 2 4",
        "f 1/1 2/1 3/1 1/1 4/1",
    ] {
        let text = format!("{v}vt 0 0\n{face}\n");
        let m = one(&text);
        assert_eq!(m.triangle_count(), 2, "{face}");
        let w = warnings_of(&text);
        let w = warning(&w, WarningKind::RepeatedCorner);
        assert_eq!(w.first_line, Some(6), "{face}");
        assert!(!warnings_of(&text).has(WarningKind::InvalidFace), "{face}");
    }
    let w = warnings_of(&format!("{v}f 1 2 2 3\nf 1 3 3 4\n"));
    let w = warning(&w, WarningKind::RepeatedCorner);
    assert_eq!(
        (w.count, w.first_line, &*w.detail),
        (2, Some(5), "vertex 2 is used twice")
    );
}

#[test]
fn a_sign_before_the_exponent_is_read_with_a_warning() {
    // `3.1+e2` as assimp reads it: 3.1e+2; `2-E1`: 2e-1.
    let text = "v 1 2-E1 0\nv 3.1+e2 0 0\nv 0 1 0\nvt 1+e1 0\nvn 0 0 1-e1\nf 1/1/1 2/1/1 3/1/1\n";
    let m = one(text);
    assert_eq!(m.positions[0], Vec3::new(1.0, 0.2, 0.0));
    assert_eq!(m.positions[1], Vec3::new(310.0, 0.0, 0.0));
    assert_eq!(m.texcoords.unwrap()[0], Vec2::new(10.0, 0.0));
    assert_eq!(m.normals[0], Vec3::new(0.0, 0.0, 0.1));
    let w = warnings_of(text);
    let w = warning(&w, WarningKind::SignBeforeExponent);
    assert_eq!(
        (w.count, w.first_line, &*w.detail),
        (4, Some(1), "\"2-E1\"")
    );
    for bad in [
        "v 3.1+e 0 0",
        "v 3.1e2+e2 0 0",
        "v +e2 0 0",
        "v 3.1+e2.5 0 0",
        "v 3.1++e2 0 0",
    ] {
        let msg = str_err(&format!("{bad}\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"));
        assert!(msg.contains("not a number"), "{bad}: {msg}");
    }
}

#[test]
fn exporters_number_forms_are_read() {
    let m = one("v -.5 +1 1.\nv 1e-5 0 0\nv 0 1E1 0\nf 1 2 3\n");
    assert_eq!(
        m.positions,
        vec![
            Vec3::new(-0.5, 1.0, 1.0),
            Vec3::new(1e-5, 0.0, 0.0),
            Vec3::new(0.0, 10.0, 0.0)
        ]
    );
}

#[test]
fn vertex_colours_are_read_per_vertex() {
    let m = one("v 0 0 0 1 0 0\nv 1 0 0 0 1 0\nv 0 1 0 0 0 0.5\nf 1 2 3\n");
    assert_eq!(
        m.colors,
        Some(vec![Vec3::X, Vec3::Y, Vec3::new(0.0, 0.0, 0.5)])
    );
    let text = "v 0 0 0 1 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
    assert_eq!(one(text).colors, Some(vec![Vec3::X, Vec3::ONE, Vec3::ONE]));
    warning(&warnings_of(text), WarningKind::PartialColors);
    assert!(str_err("v 0 0 0 1 -1 0\nf 1 1 1\n").contains("negative"));
    assert!(str_err("v 0 0 0 1 nan 0\nf 1 1 1\n").contains("not finite"));
    assert_eq!(one(QUAD).colors, None);
}

#[test]
fn concave_polygons_are_ear_clipped() {
    // The arrow-head of `polygon`'s test: a fan from its first corner would fold over.
    let m = one("v 2 1 0\nv 0.5 1 0\nv 0 2 0\nv 0 0 0\nf 1 2 3 4\n");
    for [a, b, c] in tri_positions(&m) {
        assert!((b - a).cross(c - a).z > 0.0, "{a} {b} {c}");
    }
}

#[test]
fn empty_and_faceless_files_are_errors() {
    for text in [
        "",
        "\n\n",
        "# nothing\n",
        "l 1 2\n",
        "v 0 0 0\nv 1 0 0\nl 1 2\n",
    ] {
        assert!(str_err(text).contains("no triangles"), "{text:?}");
    }
    // Vertices and no faces are a point cloud (src/tests/points.rs).
    let cloud = load_obj_str("cloud.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n", 100).unwrap();
    assert!(cloud.parts[0].mesh.is_points());
}

#[test]
fn non_finite_and_malformed_numbers_are_errors() {
    let face = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
    for (bad, needle) in [
        ("v nan 0 0", "not finite"),
        ("v 0 inf 0", "not finite"),
        ("v 0 0 -infinity", "not finite"),
        ("v 1e39 0 0", "not finite"),
        ("v 1e38 0 0 1e-38", "not finite"),
        ("v 1 2 3 0", "w is zero"),
        ("v 1 2", "2 numbers"),
        ("v 1 2 3 4 5", "5 numbers"),
        ("v 1 2 3 a b c", "not a number"),
        ("v 1,0 2 3", "not a number"),
        ("vt nan 0", "not finite"),
        ("vt", "0 numbers"),
        ("vn 0 NaN 1", "not finite"),
        ("vn 0 1", "2 numbers"),
    ] {
        let msg = str_err(&format!("{bad}\n{face}"));
        assert!(
            msg.contains("line 1") && msg.contains(needle),
            "{bad}: {msg}"
        );
    }
}

#[test]
fn partly_missing_normals_or_texcoords_are_warnings() {
    let v = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvt 0.5 0.5\nvn 1 0 0\n";
    let text = format!("{v}f 1//1 2//1 3\n");
    warning(&warnings_of(&text), WarningKind::PartialAttributes);
    // Smooth normals for the whole part: +Z, not the file's +X.
    assert!(one(&text).normals.iter().all(|&n| n == Vec3::Z));
    let text = format!("{v}f 1/1 2/1 3/1\nf 2 4 3\n");
    warning(&warnings_of(&text), WarningKind::PartialAttributes);
    let tc = one(&text).texcoords.unwrap();
    assert_eq!(tc[..3], [Vec2::splat(0.5); 3]);
    assert_eq!(tc[3], Vec2::ZERO);
}

#[test]
fn triangle_limit_is_enforced() {
    // A quad and a pentagon: 2 + 3 = 5 triangles.
    let text = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv -1 0.5 0\nf 1 2 3 4\nf 1 2 3 4 5\n";
    assert_eq!(
        load_obj_str("t", text, 5).unwrap().parts[0]
            .mesh
            .triangle_count(),
        5
    );
    let msg = mesh_err(load_obj_str("t", text, 4), Path::new("t"));
    assert!(
        msg.contains("5 triangles") && msg.contains("limit of 4 ([limits] max_triangles)"),
        "{msg}"
    );
    assert!(load_obj_str("t", text, 0).is_err());
}

#[test]
fn materials_in_memory_are_the_default_with_a_warning() {
    let w = warnings_of(&format!("mtllib a.mtl\n{QUAD}"));
    assert_eq!(
        warning(&w, WarningKind::MissingMaterialLibrary).first_line,
        Some(1)
    );
    let text = format!("{QUAD}usemtl red\nf 1 2 3\n");
    let w = warnings_of(&text);
    assert_eq!(warning(&w, WarningKind::UnknownMaterial).detail, "\"red\"");
    assert!(
        load_str(&text)
            .unwrap()
            .iter()
            .all(|p| p.material.is_none())
    );
}

#[test]
fn latin1_file_is_decoded_with_a_warning() {
    let dir = temp_dir("utf8");
    let path = dir.join("latin1.obj");
    let mut bytes = b"o caf\xe9\n".to_vec();
    bytes.extend(QUAD.as_bytes());
    std::fs::write(&path, bytes).unwrap();
    let file = load_obj(&path, MAX).unwrap();
    assert_eq!(file.parts[0].name, "café");
    assert_eq!(
        warning(&file.warnings, WarningKind::Latin1Text).first_line,
        Some(1)
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn missing_obj_file_is_an_io_error_naming_it() {
    let dir = temp_dir("missing");
    let path = dir.join("nope.obj");
    match load_obj(&path, MAX) {
        Err(e @ Error::Io { .. }) => {
            assert!(matches!(&e, Error::Io { path: p, .. } if *p == path));
            assert!(e.to_string().contains("nope.obj"), "{e}");
        }
        other => panic!("{other:?}"),
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn missing_mtllib_is_a_warning_naming_it() {
    let dir = temp_dir("nomtl");
    let obj = dir.join("m.obj");
    std::fs::write(&obj, format!("mtllib gone.mtl\n{QUAD}")).unwrap();
    let file = load_obj(&obj, MAX).unwrap();
    let w = warning(&file.warnings, WarningKind::MissingMaterialLibrary);
    assert_eq!(w.first_line, Some(1));
    assert!(w.detail.contains("gone.mtl"), "{}", w.detail);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn late_mtllib_and_guessed_texture_paths_are_warnings() {
    let dir = temp_dir("late");
    std::fs::create_dir_all(dir.join("tex")).unwrap();
    std::fs::write(dir.join("tex/Red.PNG"), b"").unwrap();
    std::fs::write(dir.join("Blue.png"), b"").unwrap();
    std::fs::write(
        dir.join("lib.mtl"),
        "newmtl red\nmap_Kd .\\tex\\red.png\nNi 1.5\nnewmtl blue\n\
         map_Kd C:\\Users\\someone\\Blue.png\nnewmtl gone\nmap_Kd nowhere.png\n",
    )
    .unwrap();
    let text = format!("{QUAD}usemtl red\nf 1 2 3\nmtllib lib.mtl\nusemtl blue\nf 1 3 4\n");
    std::fs::write(dir.join("m.obj"), text).unwrap();
    let file = load_obj(&dir.join("m.obj"), MAX).unwrap();
    let w = &file.warnings;
    assert_eq!(
        warning(w, WarningKind::LateMaterialLibrary).first_line,
        Some(8)
    );
    let textures: Vec<_> = file.parts[1..]
        .iter()
        .map(|p| {
            p.material
                .as_ref()
                .unwrap()
                .diffuse_texture
                .clone()
                .unwrap()
        })
        .collect();
    assert_eq!(textures, [dir.join("tex/Red.PNG"), dir.join("Blue.png")]);
    let guessed = warning(w, WarningKind::TexturePathGuessed);
    assert_eq!((guessed.count, guessed.first_line), (2, Some(2)));
    assert_eq!(warning(w, WarningKind::MissingTexture).first_line, Some(7));
    assert_eq!(warning(w, WarningKind::IgnoredStatement).detail, "Ni");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn materials_are_read_and_textures_resolved_from_the_mtl_directory() {
    let dir = temp_dir("mtl");
    std::fs::create_dir_all(dir.join("mats/tex")).unwrap();
    std::fs::write(dir.join("mats/tex/red.png"), b"").unwrap();
    std::fs::write(
        dir.join("mats/lib.mtl"),
        "# lib\nnewmtl red\nKa 0.1 0.2 0.3\nKd 0.5 # one value means grey\n\
         Ks 1 1 1\nNs 64\nillum 2\nKe 0.25 0 0\nd 1\nmap_Kd tex/red.png\n\
         newmtl plain\nKd 0 0 1\n",
    )
    .unwrap();
    let text = format!("mtllib mats/lib.mtl\n{QUAD}usemtl red\nf 1 2 3\nusemtl plain\nf 1 3 4\n");
    std::fs::write(dir.join("m.obj"), text).unwrap();
    let parts = load_obj(&dir.join("m.obj"), MAX).unwrap().parts;
    assert_eq!(parts.len(), 3);
    assert!(parts[0].material.is_none());
    assert_eq!(parts[0].mesh.triangle_count(), 2);
    let red = parts[1].material.as_ref().unwrap();
    assert_eq!(
        *red,
        ObjMaterial {
            name: "red".into(),
            ambient: Some([0.1, 0.2, 0.3]),
            diffuse: Some([0.5, 0.5, 0.5]),
            specular: Some([1.0, 1.0, 1.0]),
            shininess: Some(64.0),
            diffuse_texture: Some(dir.join("mats").join("tex/red.png")),
            emission: Some([0.25, 0.0, 0.0]),
            ..ObjMaterial::default()
        }
    );
    let plain = parts[2].material.as_ref().unwrap();
    assert_eq!(plain.name, "plain");
    assert_eq!(plain.diffuse, Some([0.0, 0.0, 1.0]));
    assert_eq!((plain.ambient, plain.shininess), (None, None));
    assert_eq!(plain.diffuse_texture, None);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn malformed_mtl_files_are_errors_naming_them() {
    let dir = temp_dir("badmtl");
    let mtl = dir.join("bad.mtl");
    let obj = dir.join("m.obj");
    std::fs::write(&obj, format!("mtllib bad.mtl\n{QUAD}")).unwrap();
    for (body, needle) in [
        // `Kd 1 1` and a bare `Ka` make tobj 4.0.5 panic (unwrap in parse_float3).
        ("newmtl a\nKd 1 1\n", "2 numbers"),
        ("newmtl a\nKa\n", "0 numbers"),
        ("newmtl a\nKs 1 nan 1\n", "not finite"),
        ("newmtl a\nKd spectral file.rfl\n", "spectral"),
        ("newmtl a\nNs\n", "Ns"),
        ("newmtl a\nNs high\n", "not a number"),
        ("Kd 1 1 1\n", "before any newmtl"),
        ("newmtl a\nmap_Kd\n", "map_Kd without"),
        ("newmtl a\nmap_d\n", "map_d without"),
    ] {
        std::fs::write(&mtl, body).unwrap();
        let msg = mesh_err(load_obj(&obj, MAX), &mtl);
        assert!(msg.contains(needle), "{body:?}: {msg}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

fn asset(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("assets/models")
        .join(name)
}

#[test]
fn bundled_crate_loads_with_its_material() {
    let path = asset("crate.obj");
    if !path.exists() {
        return;
    }
    let parts = load_obj(&path, MAX).unwrap().parts;
    assert_eq!(parts.len(), 1);
    let part = &parts[0];
    assert_eq!(part.mesh.triangle_count(), 12);
    assert!(part.mesh.texcoords.is_some());
    for t in tri_positions(&part.mesh) {
        let n = (t[1] - t[0]).cross(t[2] - t[0]);
        assert!(n.dot(t[0] + t[1] + t[2]) > 0.0, "inward face {t:?}");
    }
    let mat = part.material.as_ref().unwrap();
    assert!(mat.diffuse_texture.as_ref().unwrap().is_file(), "{mat:?}");
}

#[test]
fn bundled_bunny_loads_from_a_string() {
    let path = asset("bunny.obj");
    let Ok(text) = std::fs::read_to_string(&path) else {
        return;
    };
    let parts = load_obj_str("bunny", &text, MAX).unwrap().parts;
    let faces = text.lines().filter(|l| l.starts_with("f ")).count();
    let total: usize = parts.iter().map(|p| p.mesh.triangle_count()).sum();
    assert_eq!(total, faces);
    let m = &parts[0].mesh;
    assert!(m.normals.iter().all(|n| (n.length() - 1.0).abs() < 1e-4));
    let msg = mesh_err(load_obj_str("bunny", &text, 100), Path::new("bunny"));
    assert!(msg.contains(&format!("{faces} triangles")), "{msg}");
}
