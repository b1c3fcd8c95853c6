//! Format quirks read with a warning, or refused by name: PLY triangle strips, meshes whose
//! triangles all have zero area, and files in formats this project does not read.

use glam::Vec3;

use super::common::TempDir;
use crate::scene::WarningKind;
use crate::scene::mesh::{MeshNormals, load_mesh_file};

/// Two unit squares in the plane z = 0, side by side (x in 0..1 and 2..3), each corner's
/// normal +Z: vertex `4q + 2j + i` is the corner (2q + i, j) of square q.
fn squares() -> Vec<[f32; 6]> {
    (0..8)
        .map(|v| {
            let (q, j, i) = (v / 4, (v / 2) % 2, v % 2);
            [(2 * q + i) as f32, j as f32, 0.0, 0.0, 0.0, 1.0]
        })
        .collect()
}

/// A PLY of `vertices` (x y z nx ny nz) and one `element tristrips` row per strip
/// (`list int int vertex_indices`), in `format`.
fn strips_ply(vertices: &[[f32; 6]], strips: &[Vec<i32>], format: &str) -> Vec<u8> {
    let mut b = format!(
        "ply\nformat {format} 1.0\nelement vertex {}\nproperty float x\nproperty float y\n\
         property float z\nproperty float nx\nproperty float ny\nproperty float nz\n\
         element tristrips {}\nproperty list int int vertex_indices\nend_header\n",
        vertices.len(),
        strips.len()
    )
    .into_bytes();
    for v in vertices {
        if format == "ascii" {
            let row: Vec<String> = v.iter().map(f32::to_string).collect();
            b.extend(format!("{}\n", row.join(" ")).bytes());
        } else {
            v.iter().for_each(|c| b.extend(c.to_le_bytes()));
        }
    }
    for s in strips {
        if format == "ascii" {
            let row: Vec<String> = s.iter().map(i32::to_string).collect();
            b.extend(format!("{} {}\n", s.len(), row.join(" ")).bytes());
        } else {
            b.extend((s.len() as i32).to_le_bytes());
            s.iter().for_each(|i| b.extend(i.to_le_bytes()));
        }
    }
    b
}

/// The triangles' corners, checking that each one's winding agrees with its corners'
/// file normals (+Z here) and that each lies within one square (`x` below 1.5 or above).
fn triangles_facing_up(path: &std::path::Path) -> (Vec<[Vec3; 3]>, f64) {
    let file = load_mesh_file(path, 1000, MeshNormals::File).unwrap();
    assert!(
        file.warnings.has(WarningKind::TriangleStrips),
        "{}",
        file.warnings
    );
    assert!(
        !file.warnings.has(WarningKind::IgnoredProperty),
        "{}",
        file.warnings
    );
    let m = &file.parts[0].mesh;
    let o = file.parts[0].origin.as_vec3();
    let mut area = 0.0;
    let mut tris = Vec::new();
    for t in m.indices.chunks(3) {
        let p = [0, 1, 2].map(|k| m.positions[t[k] as usize] + o);
        let n = (p[1] - p[0]).cross(p[2] - p[0]);
        for &i in t {
            assert!(n.dot(m.normals[i as usize]) > 0.0, "{p:?} winds against +Z");
        }
        let left = p.map(|q| q.x < 1.5);
        assert!(
            left.iter().all(|&l| l == left[0]),
            "{p:?} spans both squares"
        );
        area += 0.5 * f64::from(n.length());
        tris.push(p);
    }
    (tris, area)
}

#[test]
fn a_quad_as_one_strip_gives_two_triangles_wound_as_its_normals() {
    let dir = TempDir::new("strips");
    for format in ["ascii", "binary_little_endian"] {
        let path = dir.write(
            &format!("quad-{format}.ply"),
            strips_ply(&squares()[..4], &[vec![0, 1, 2, 3]], format),
        );
        let (tris, area) = triangles_facing_up(&path);
        assert_eq!(tris.len(), 2, "{format}");
        assert!((area - 1.0).abs() < 1e-6, "{format}: area {area}");
    }
}

#[test]
fn a_restart_or_repeated_indices_split_a_strip() {
    let dir = TempDir::new("strips");
    for format in ["ascii", "binary_little_endian"] {
        for (what, strip) in [
            ("restart", vec![0, 1, 2, 3, -1, 4, 5, 6, 7]),
            // Joined by repeating 3 and 4: four degenerate triangles between, skipped.
            ("degenerate", vec![0, 1, 2, 3, 3, 4, 4, 5, 6, 7]),
        ] {
            let path = dir.write(
                &format!("{what}-{format}.ply"),
                strips_ply(&squares(), &[strip], format),
            );
            let (tris, area) = triangles_facing_up(&path);
            assert_eq!(tris.len(), 4, "{what} {format}");
            assert!((area - 2.0).abs() < 1e-6, "{what} {format}: area {area}");
        }
    }
    // Two strips, one a row each: both read, one warning counting them.
    let path = dir.write(
        "two.ply",
        strips_ply(&squares(), &[vec![0, 1, 2, 3], vec![4, 5, 6, 7]], "ascii"),
    );
    let file = load_mesh_file(&path, 1000, MeshNormals::File).unwrap();
    assert_eq!(file.parts[0].mesh.triangle_count(), 4);
    let w = file.warnings.0.iter();
    let strips = w.filter(|w| w.kind == WarningKind::TriangleStrips);
    assert_eq!(strips.map(|w| w.count).collect::<Vec<_>>(), [2]);
}

#[test]
fn a_mesh_of_zero_area_triangles_warns_with_their_count() {
    let dir = TempDir::new("zero-area");
    // Two triangles whose corners lie on one line.
    let line = "v 0 0 0\nv 1 1 1\nv 2 2 2\nv 3 3 3\nf 1 2 3\nf 2 3 4\n";
    let path = dir.write("line.obj", line);
    let file = load_mesh_file(&path, 1000, MeshNormals::File).unwrap();
    let w = file
        .warnings
        .0
        .iter()
        .find(|w| w.kind == WarningKind::ZeroAreaTriangles);
    assert_eq!(w.map(|w| w.count), Some(2), "{}", file.warnings);
    let text = file.warnings.to_string();
    assert!(
        text.contains("line.obj") && text.contains("zero area"),
        "{text}"
    );
    // The same in a PLY.
    let ply = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n\
               property float z\nelement face 1\nproperty list uchar int vertex_indices\n\
               end_header\n0 0 0\n1 0 0\n2 0 0\n3 0 1 2\n";
    let path = dir.write("flat.ply", ply);
    let file = load_mesh_file(&path, 1000, MeshNormals::File).unwrap();
    assert!(
        file.warnings.has(WarningKind::ZeroAreaTriangles),
        "{}",
        file.warnings
    );
    // One triangle with an area: nothing to say.
    let path = dir.write("some.obj", format!("{line}v 0 1 0\nf 1 2 5\n"));
    let file = load_mesh_file(&path, 1000, MeshNormals::File).unwrap();
    assert!(
        !file.warnings.has(WarningKind::ZeroAreaTriangles),
        "{}",
        file.warnings
    );
}

#[test]
fn files_in_formats_not_read_are_refused_by_name() {
    let dir = TempDir::new("foreign");
    // glTF is read now: found by the same signs, and refused by the glTF reader with its
    // own reason (`src/scene/mesh/gltf/tests.rs` has the rest).
    let gltf: &[(&str, &[u8], &str)] = &[
        (
            "m.glb",
            b"glTF\x02\x00\x00\x00\x40\x00\x00\x00",
            "a binary glTF (.glb) file that cannot be read",
        ),
        (
            "m.gltf",
            b"{\n  \"buffers\": []\n}\n",
            "not a glTF 2.0 file: missing field `asset`",
        ),
        (
            "m.json",
            b"{\"asset\": {\"version\": \"2.0\"}}",
            "no triangles: its default scene draws no mesh",
        ),
    ];
    for &(name, bytes, why) in gltf {
        let path = dir.write(name, bytes);
        let e = load_mesh_file(&path, 1000, MeshNormals::File)
            .unwrap_err()
            .to_string();
        assert!(e.contains(name) && e.contains(why), "{name}: {e}");
    }
    let cases: &[(&str, &[u8], &str)] = &[
        ("m.3ds", b"MM\x20\x00\x00\x00\x02\x00", "3DS"),
        (
            "m.fbx",
            b"Kaydara FBX Binary  \x00\x1a\x00\xe8\x1c\x00\x00",
            "FBX",
        ),
        (
            "m.dae",
            b"<?xml version=\"1.0\" encoding=\"utf-8\"?>\n<COLLADA version=\"1.4.1\">",
            "COLLADA",
        ),
        ("m.3mf", b"PK\x03\x04\x14\x00\x00\x00\x08\x00", "ZIP"),
        ("m.blend", b"BLENDER-v300REND", "Blender (.blend)"),
    ];
    for &(name, bytes, format) in cases {
        let path = dir.write(name, bytes);
        let e = load_mesh_file(&path, 1000, MeshNormals::File)
            .unwrap_err()
            .to_string();
        assert!(e.contains(name) && e.contains(format), "{name}: {e}");
        assert!(
            e.contains("reads OBJ, STL (binary and ASCII), PLY and glTF 2.0"),
            "{name}: {e}"
        );
        assert_eq!(e.lines().count(), 1, "{name}: {e}");
    }
    // "MM" without the extension is text for the OBJ reader (here, a file with no faces).
    let path = dir.write("mm.obj", b"MM\n");
    let e = load_mesh_file(&path, 1000, MeshNormals::File)
        .unwrap_err()
        .to_string();
    assert!(!e.contains("3DS"), "{e}");
}

/// Loads the scene of the one mesh `name` in `dir` plain and with `[import] strict`: the
/// plain load warns `kind` once (one entry, whatever its count), the strict one is refused
/// naming the file. Returns the plain load's warning.
fn warned_and_refused_when_strict(
    dir: &TempDir,
    name: &str,
    kind: WarningKind,
) -> crate::scene::LoadWarning {
    use crate::scene::Scene;
    use crate::scene::load::LoadedScene;
    let load = |extra: &str| {
        let toml = format!(
            "{extra}\n[[light]]\nambient = [1.0, 1.0, 1.0]\n[[object]]\nmesh = \"{name}\"\n"
        );
        Scene::from_toml_str(&toml, dir.path(), std::path::Path::new("<quirk scene>"))
            .and_then(LoadedScene::load)
    };
    let loaded = load("").unwrap_or_else(|e| panic!("{name}: {e}"));
    let w: Vec<_> = loaded
        .warnings
        .0
        .iter()
        .filter(|w| w.kind == kind)
        .collect();
    assert_eq!(w.len(), 1, "{name}: {kind:?} in {}", loaded.warnings);
    let e = load("[import]\nstrict = true\n")
        .err()
        .unwrap_or_else(|| panic!("{name}: read under strict"))
        .to_string();
    assert!(e.contains(name) && e.contains("strict"), "{name}: {e}");
    w[0].clone()
}

/// The triangles of the mesh file at `path` (read with the file's normals), each with its
/// corners (the part's origin added back) and the normal of its first corner.
fn triangles(path: &std::path::Path) -> Vec<([Vec3; 3], Vec3)> {
    let file = load_mesh_file(path, 1000, MeshNormals::File).unwrap();
    let m = &file.parts[0].mesh;
    let o = file.parts[0].origin.as_vec3();
    m.indices
        .chunks(3)
        .map(|t| {
            let p = [0, 1, 2].map(|k| m.positions[t[k] as usize] + o);
            (p, m.normals[t[0] as usize])
        })
        .collect()
}

fn area(t: &[Vec3; 3]) -> f32 {
    0.5 * (t[1] - t[0]).cross(t[2] - t[0]).length()
}

/// The unit square in z = 0 as two ASCII STL facets wound towards +Z, `normal` after each
/// `facet normal`.
fn square_stl(normal: &str) -> String {
    let facet = |a: &str, b: &str, c: &str| {
        format!(
            "facet normal{normal}\nouter loop\nvertex {a}\nvertex {b}\nvertex {c}\nendloop\n\
             endfacet\n"
        )
    };
    format!(
        "solid square\n{}{}endsolid square\n",
        facet("0 0 0", "1 0 0", "1 1 0"),
        facet("0 0 0", "1 1 0", "0 1 0")
    )
}

#[test]
fn ascii_stl_keywords_are_read_in_any_case() {
    let dir = TempDir::new("stl-case");
    // Upper case from the second facet on, as HalfDonut.stl has it.
    let text = square_stl(" 0 0 1");
    let (first, rest) = text.split_at(text.find("endfacet").unwrap() + 9);
    let path = dir.write("upper.stl", format!("{first}{}", rest.to_uppercase()));
    let tris = triangles(&path);
    assert_eq!(tris.len(), 2);
    let total: f32 = tris.iter().map(|(t, _)| area(t)).sum();
    assert!((total - 1.0).abs() < 1e-6, "area {total}");
    let w = warned_and_refused_when_strict(&dir, "upper.stl", WarningKind::StlKeywordCase);
    assert_eq!(w.first_line, Some(9), "{w}");
    assert!(w.detail == "FACET", "{w}");
    // All lower case: nothing to say.
    let path = dir.write("lower.stl", &text);
    let file = load_mesh_file(&path, 1000, MeshNormals::File).unwrap();
    assert!(file.warnings.is_empty(), "{}", file.warnings);
}

#[test]
fn a_facet_normal_without_numbers_is_the_windings() {
    let dir = TempDir::new("stl-normal");
    // The first facet's normal is missing, the second's is given (and agrees).
    let text = square_stl(" 0 0 1").replacen("facet normal 0 0 1", "facet normal", 1);
    let path = dir.write("missing.stl", &text);
    let tris = triangles(&path);
    assert_eq!(tris.len(), 2);
    for (t, n) in &tris {
        assert!((*n - Vec3::Z).length() < 1e-6, "{t:?}: {n}");
    }
    let w = warned_and_refused_when_strict(&dir, "missing.stl", WarningKind::StlFacetNormalMissing);
    assert_eq!((w.count, w.first_line), (1, Some(2)), "{w}");
    // A normal of two numbers is no normal: an error naming the line.
    let bad = square_stl(" 0 0 1").replacen("facet normal 0 0 1", "facet normal 0 0", 1);
    let path = dir.write("two.stl", bad);
    let e = load_mesh_file(&path, 1000, MeshNormals::File)
        .unwrap_err()
        .to_string();
    assert!(e.contains("two.stl") && e.contains("line 3"), "{e}");
}

#[test]
fn an_stl_loop_of_more_than_3_vertices_is_a_fan() {
    let dir = TempDir::new("stl-quad");
    let quad = "solid q\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n\
                vertex 1 1 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid q\n";
    let path = dir.write("quad.stl", quad);
    let tris = triangles(&path);
    assert_eq!(tris.len(), 2);
    let corners = |t: &[Vec3; 3]| t.map(|p| [p.x, p.y]);
    assert_eq!(corners(&tris[0].0), [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0]]);
    assert_eq!(corners(&tris[1].0), [[0.0, 0.0], [1.0, 1.0], [0.0, 1.0]]);
    let w = warned_and_refused_when_strict(&dir, "quad.stl", WarningKind::StlPolygonFacet);
    assert!(w.detail.contains("facet 1 has 4 vertices"), "{w}");
    // Fewer than 3 vertices is an error, not a guess.
    let path = dir.write("two.stl", quad.replace("vertex 1 1 0\nvertex 0 1 0\n", ""));
    let e = load_mesh_file(&path, 1000, MeshNormals::File)
        .unwrap_err()
        .to_string();
    assert!(e.contains("a facet of 2 vertices"), "{e}");
}

/// The unit square in z = 0 as a PLY of 4 vertices and two triangles, header lines
/// `extra` after the format line.
fn square_ply(extra: &str) -> String {
    format!(
        "ply\nformat ascii 1.0\n{extra}element vertex 4\nproperty float x\nproperty float y\n\
         property float z\nelement face 2\nproperty list uchar int vertex_indices\n\
         end_header\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n3 0 2 3\n"
    )
}

#[test]
fn a_ply_header_line_without_a_keyword_is_a_comment() {
    let dir = TempDir::new("ply-stray");
    let path = dir.write(
        "stray.ply",
        square_ply("Created by Blender3D 247 - www.blender.org, source file: \n"),
    );
    let tris = triangles(&path);
    assert_eq!(tris.len(), 2);
    let total: f32 = tris.iter().map(|(t, _)| area(t)).sum();
    assert!((total - 1.0).abs() < 1e-6, "area {total}");
    let w =
        warned_and_refused_when_strict(&dir, "stray.ply", WarningKind::PlyHeaderLineWithoutKeyword);
    assert_eq!(w.first_line, Some(3), "{w}");
    // With `comment`, or `obj_info`, nothing to say.
    for extra in ["comment Created by Blender\n", "obj_info by Blender\n"] {
        let path = dir.write("kept.ply", square_ply(extra));
        let file = load_mesh_file(&path, 1000, MeshNormals::File).unwrap();
        assert!(file.warnings.is_empty(), "{extra}: {}", file.warnings);
    }
}

#[test]
fn ply_rows_without_their_trailing_list_read_without_it() {
    let dir = TempDir::new("ply-rows");
    // Vertices that declare a face list they do not have (issue623.ply), and no faces.
    let text = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n\
                property float z\nproperty list uchar uint vertex_indices\nend_header\n\
                0 0 0\n1 0 0\n0 2 0\n";
    let path = dir.write("rows.ply", text);
    let file = load_mesh_file(&path, 1000, MeshNormals::File).unwrap();
    let m = &file.parts[0].mesh;
    assert!(m.is_points());
    let o = file.parts[0].origin.as_vec3();
    let got: Vec<Vec3> = m.positions.iter().map(|&p| p + o).collect();
    assert_eq!(got, [Vec3::ZERO, Vec3::X, 2.0 * Vec3::Y]);
    let w = warned_and_refused_when_strict(&dir, "rows.ply", WarningKind::PlyRowsWithoutLists);
    assert!(w.detail.contains("vertex rows lack vertex_indices"), "{w}");
    // Rows with a token missing that is not a trailing list: still an error.
    let bad = text
        .replace("0 2 0\n", "0 2\n")
        .replace("property list uchar uint vertex_indices\n", "");
    let path = dir.write("short.ply", bad);
    let e = load_mesh_file(&path, 1000, MeshNormals::File)
        .unwrap_err()
        .to_string();
    assert!(e.contains("invalid PLY vertex data"), "{e}");
}

/// A binary little-endian PLY of `points` (x y z floats) and `faces` (uchar int lists).
fn binary_ply(points: &[[f32; 3]], faces: &[[i32; 3]]) -> Vec<u8> {
    let mut b = format!(
        "ply\nformat binary_little_endian 1.0\nelement vertex {}\nproperty float x\n\
         property float y\nproperty float z\nelement face {}\n\
         property list uchar int vertex_indices\nend_header\n",
        points.len(),
        faces.len()
    )
    .into_bytes();
    points
        .iter()
        .flatten()
        .for_each(|c| b.extend(c.to_le_bytes()));
    for f in faces {
        b.push(3);
        f.iter().for_each(|i| b.extend(i.to_le_bytes()));
    }
    b
}

#[test]
fn a_truncated_binary_ply_reads_its_complete_elements() {
    let dir = TempDir::new("ply-cut");
    let square = [
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [1.0, 1.0, 0.0],
        [0.0, 1.0, 0.0],
    ];
    let whole = binary_ply(&square, &[[0, 1, 2], [0, 2, 3]]);
    // In the second face (13 bytes each): the first face read.
    let path = dir.write("face.ply", &whole[..whole.len() - 5]);
    let tris = triangles(&path);
    assert_eq!(tris.len(), 1);
    assert_eq!(tris[0].0, [0, 1, 2].map(|k| Vec3::from(square[k])));
    let w = warned_and_refused_when_strict(&dir, "face.ply", WarningKind::PlyTruncated);
    assert_eq!(w.detail, "face 1 of 2", "{w}");
    // A point cloud cut in its fourth vertex (as pond.0.ply): three points.
    let cloud = binary_ply(&square, &[]);
    let path = dir.write("cloud.ply", &cloud[..cloud.len() - 4]);
    let file = load_mesh_file(&path, 1000, MeshNormals::File).unwrap();
    assert!(file.parts[0].mesh.is_points());
    assert_eq!(file.parts[0].mesh.positions.len(), 3);
    let w = warned_and_refused_when_strict(&dir, "cloud.ply", WarningKind::PlyTruncated);
    assert_eq!(w.detail, "vertex 3 of 4", "{w}");
    // Cut in the vertices of a file that has faces: no face to draw, an error.
    let path = dir.write("vertices.ply", &whole[..whole.len() - 30]);
    let e = load_mesh_file(&path, 1000, MeshNormals::File)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("the data ends early (vertex 3 of 4, face 0 of 2), before any face"),
        "{e}"
    );
}

/// Hellbot printer beds (Debian cura) write OBJ vertex colours from 0 to 255: read as 0-255
/// with a warning, they draw the colour they name, not a saturated white. Colours from 0 to
/// 1 are left as they are.
#[test]
fn obj_vertex_colours_written_0_to_255_are_divided_by_255() {
    let dir = TempDir::new("colors-255");
    let obj = |scale: f32| {
        let c = [200.0 * scale, 100.0 * scale, 0.0];
        format!(
            "v 0 0 0 {0} {1} {2}\nv 1 0 0 {0} {1} {2}\nv 0 1 0 {0} {1} {2}\nf 1 2 3\n",
            c[0], c[1], c[2]
        )
    };
    for (name, scale, warned) in [("byte.obj", 1.0, true), ("unit.obj", 1.0 / 255.0, false)] {
        let path = dir.write(name, obj(scale));
        let file = load_mesh_file(&path, 10, MeshNormals::File).unwrap();
        let c = file.parts[0].mesh.colors.as_ref().unwrap()[0];
        assert!(
            (c - Vec3::new(200.0, 100.0, 0.0) / 255.0).length() < 1e-6,
            "{name}: {c}"
        );
        assert_eq!(
            file.warnings.has(WarningKind::VertexColors255),
            warned,
            "{name}"
        );
    }
}
