//! One mesh written as OBJ, STL (binary, ASCII) and PLY (ASCII, binary little and big
//! endian) by the writers here renders to the same image; each format's particulars
//! (colours, texcoords, faces of any size, detection by content) load as written.

use glam::Vec3;

use super::common::{TempDir, count_over, coverage, device};
use crate::backend::{Backend, Backends};
use crate::scene::load::LoadedScene;
use crate::scene::mesh::{MeshNormals, load_mesh_file, primitives};
use crate::scene::{Scene, WarningKind};

/// Triangles as corner positions: a 12 x 6 sphere, turned so no face is axis-aligned.
pub(crate) fn triangles() -> Vec<[Vec3; 3]> {
    let m = primitives::sphere(12, 6).unwrap();
    let turn = glam::Quat::from_euler(glam::EulerRot::XYZ, 0.3, 0.5, 0.1);
    m.indices
        .chunks(3)
        .map(|t| [0, 1, 2].map(|k| turn * m.positions[t[k] as usize]))
        .collect()
}

fn facet(t: &[Vec3; 3]) -> Vec3 {
    (t[1] - t[0]).cross(t[2] - t[0]).normalize_or_zero()
}

/// OBJ with a vertex and a normal per corner (the facet normal).
pub(crate) fn obj(tris: &[[Vec3; 3]]) -> Vec<u8> {
    let mut s = String::new();
    for (k, t) in tris.iter().enumerate() {
        let n = facet(t);
        for p in t {
            s += &format!("v {} {} {}\nvn {} {} {}\n", p.x, p.y, p.z, n.x, n.y, n.z);
        }
        let i = 3 * k + 1;
        s += &format!("f {i}//{i} {}//{} {}//{}\n", i + 1, i + 1, i + 2, i + 2);
    }
    s.into_bytes()
}

/// Binary STL; its header starts with `solid`, as many exporters' do.
pub(crate) fn stl_binary(tris: &[[Vec3; 3]]) -> Vec<u8> {
    let mut b = b"solid binary header".to_vec();
    b.resize(80, b' ');
    b.extend((tris.len() as u32).to_le_bytes());
    for t in tris {
        for v in std::iter::once(facet(t)).chain(t.iter().copied()) {
            for c in v.to_array() {
                b.extend(c.to_le_bytes());
            }
        }
        b.extend([0, 0]);
    }
    b
}

pub(crate) fn stl_ascii(tris: &[[Vec3; 3]]) -> Vec<u8> {
    let mut s = String::from("solid ascii\n");
    for t in tris {
        let n = facet(t);
        s += &format!("facet normal {:e} {:e} {:e}\nouter loop\n", n.x, n.y, n.z);
        for p in t {
            s += &format!("vertex {:e} {:e} {:e}\n", p.x, p.y, p.z);
        }
        s += "endloop\nendfacet\n";
    }
    s += "endsolid ascii\n";
    s.into_bytes()
}

/// PLY with a vertex (x y z nx ny nz, floats) per corner, in `format`.
pub(crate) fn ply(tris: &[[Vec3; 3]], format: &str) -> Vec<u8> {
    let mut b = format!(
        "ply\nformat {format} 1.0\ncomment written by the test\nelement vertex {}\n\
         property float x\nproperty float y\nproperty float z\nproperty float nx\n\
         property float ny\nproperty float nz\nelement face {}\n\
         property list uchar int vertex_indices\nend_header\n",
        3 * tris.len(),
        tris.len()
    )
    .into_bytes();
    let big = format.contains("big");
    let float = |b: &mut Vec<u8>, x: f32| {
        b.extend(if big {
            x.to_be_bytes()
        } else {
            x.to_le_bytes()
        })
    };
    for t in tris {
        let n = facet(t);
        for p in t {
            if format == "ascii" {
                b.extend(format!("{} {} {} {} {} {}\n", p.x, p.y, p.z, n.x, n.y, n.z).bytes());
            } else {
                for c in [p.x, p.y, p.z, n.x, n.y, n.z] {
                    float(&mut b, c);
                }
            }
        }
    }
    for k in 0..tris.len() as i32 {
        let i = [3 * k, 3 * k + 1, 3 * k + 2];
        if format == "ascii" {
            b.extend(format!("3 {} {} {}\n", i[0], i[1], i[2]).bytes());
        } else {
            b.push(3);
            for x in i {
                b.extend(if big {
                    x.to_be_bytes()
                } else {
                    x.to_le_bytes()
                });
            }
        }
    }
    b
}

fn scene(dir: &TempDir, mesh: &str, normals: &str) -> Scene {
    let toml = format!(
        "[output]\nwidth = 48\nheight = 48\n[import]\nnormals = \"{normals}\"\n\
         [[object]]\nmesh = \"{mesh}\"\n[object.material]\nspecular = [0.5, 0.5, 0.5]\n"
    );
    Scene::from_toml_str(&toml, dir.path(), std::path::Path::new("<format scene>")).unwrap()
}

fn render(backends: &mut Backends, backend: Backend, s: Scene) -> image::RgbaImage {
    let loaded = LoadedScene::load(s).unwrap_or_else(|e| panic!("{e}"));
    backends.render(backend, &loaded).unwrap()
}

#[test]
fn one_mesh_as_obj_stl_and_ply_renders_the_same() {
    let dir = TempDir::new("formats");
    let tris = triangles();
    // Names that do not say the format: it is found from the content.
    let files: [(&str, Vec<u8>); 6] = [
        ("ascii-stl.mesh", stl_ascii(&tris)),
        ("binary-stl.mesh", stl_binary(&tris)),
        ("ascii-ply.mesh", ply(&tris, "ascii")),
        ("le-ply.mesh", ply(&tris, "binary_little_endian")),
        ("be-ply.mesh", ply(&tris, "binary_big_endian")),
        ("obj.mesh", obj(&tris)),
    ];
    for (name, bytes) in &files {
        dir.write(name, bytes);
    }
    let mut backends = Backends::new(device());
    for backend in [Backend::Gl, Backend::Reference] {
        for normals in ["auto", "file", "smooth", "faceted"] {
            let expect = render(&mut backends, backend, scene(&dir, "obj.mesh", normals));
            let drawn = coverage(&expect, [0, 0, 0]).iter().filter(|&&c| c).count();
            assert!(drawn > 300, "{drawn} pixels drawn");
            for (name, _) in &files[..5] {
                let got = render(&mut backends, backend, scene(&dir, name, normals));
                let over = count_over(&expect, &got, 1);
                assert_eq!(
                    over, 0,
                    "{name}, {normals} normals, {backend}: {over} pixels over 1 LSB"
                );
            }
        }
    }
}

#[test]
fn smooth_and_file_normals_differ_for_stl() {
    // Guards the test above: the normals modes change the picture.
    let dir = TempDir::new("stl-normals");
    dir.write("s.stl", stl_binary(&triangles()));
    let mut backends = Backends::new(device());
    let file = render(
        &mut backends,
        Backend::Reference,
        scene(&dir, "s.stl", "file"),
    );
    let smooth = render(
        &mut backends,
        Backend::Reference,
        scene(&dir, "s.stl", "smooth"),
    );
    assert!(count_over(&file, &smooth, 2) > 50);
}

#[test]
fn ply_colours_texcoords_and_polygons_are_read() {
    let dir = TempDir::new("ply");
    let text = "ply\nformat ascii 1.0\nelement vertex 5\nproperty float x\nproperty float y\n\
                property float z\nproperty uchar red\nproperty uchar green\nproperty uchar blue\n\
                property float s\nproperty float t\nproperty float quality\n\
                element face 3\nproperty list uchar int vertex_indices\n\
                element edge 1\nproperty int vertex1\nproperty int vertex2\nend_header\n\
                2 1 0 255 0 0 1 0.5 0\n0.5 1 0 0 255 0 0.25 0.5 0\n0 2 0 0 0 255 0 1 0\n\
                0 0 0 51 51 51 0 0 0\n1 0 0 255 255 255 1 0 0\n\
                4 0 1 2 3\n3 0 3 9\n2 0 1\n0 1\n";
    let path = dir.write("m.ply", text);
    let file = load_mesh_file(&path, 1000, MeshNormals::File).unwrap();
    let m = &file.parts[0].mesh;
    // The concave quad (the arrow-head) is ear-clipped to 2 triangles wound as written.
    assert_eq!(m.triangle_count(), 2);
    for t in m.indices.chunks(3) {
        let [a, b, c] = [0, 1, 2].map(|k| m.positions[t[k] as usize]);
        assert!((b - a).cross(c - a).z > 0.0);
    }
    let colors = m.colors.as_ref().unwrap();
    assert_eq!(colors[0], Vec3::X);
    assert_eq!(colors[3], Vec3::splat(0.2));
    assert_eq!(m.texcoords.as_ref().unwrap()[1], glam::Vec2::new(0.25, 0.5));
    let w = &file.warnings;
    let invalid =
        w.0.iter()
            .find(|x| x.kind == WarningKind::InvalidFace)
            .unwrap();
    assert_eq!(invalid.count, 2, "{w}");
    let ignored =
        w.0.iter()
            .find(|x| x.kind == WarningKind::IgnoredProperty)
            .unwrap();
    assert_eq!(ignored.count, 2, "quality and the edge element: {w}");
}

#[test]
fn stl_and_ply_refusals_name_the_file_and_the_budget() {
    let dir = TempDir::new("refusals");
    let tris = triangles();
    for (name, bytes, needle) in [
        (
            "big.stl",
            stl_binary(&tris),
            "exceed the limit of 10 ([limits] max_triangles)",
        ),
        (
            "big.ply",
            ply(&tris, "ascii"),
            "exceed the limit of 10 ([limits] max_triangles)",
        ),
        (
            "cut.ply",
            ply(&tris[..8], "binary_little_endian")[..400].to_vec(),
            "invalid PLY",
        ),
        ("cut.stl", stl_ascii(&tris)[..700].to_vec(), "invalid STL"),
        (
            "none.ply",
            b"ply\nformat ascii 1.0\nelement vertex 0\nend_header\n".to_vec(),
            "no triangles",
        ),
    ] {
        let path = dir.write(name, &bytes);
        let e = load_mesh_file(&path, 10, MeshNormals::File)
            .unwrap_err()
            .to_string();
        assert!(e.contains(name) && e.contains(needle), "{name}: {e}");
    }
    // A zero facet normal: the triangle's own, with a warning.
    let mut b = stl_binary(&tris[..1]);
    b[84..96].fill(0);
    let path = dir.write("zero.stl", &b);
    let file = load_mesh_file(&path, 10, MeshNormals::File).unwrap();
    assert!(file.warnings.has(WarningKind::FacetNormalComputed));
    assert!((file.parts[0].mesh.normals[0] - facet(&tris[0])).length() < 1e-6);
}
