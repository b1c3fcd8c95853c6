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
    let cases: &[(&str, &[u8], &str)] = &[
        (
            "m.glb",
            b"glTF\x02\x00\x00\x00\x40\x00\x00\x00",
            "binary glTF (.glb)",
        ),
        ("m.gltf", b"{\n  \"buffers\": []\n}\n", "glTF (.gltf)"),
        (
            "m.json",
            b"{\"asset\": {\"version\": \"2.0\"}}",
            "glTF (.gltf)",
        ),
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
            e.contains("reads OBJ, STL (binary and ASCII) and PLY"),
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
