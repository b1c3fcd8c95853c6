//! `[import] normals = "auto"` (the default): vertex normals that point into a closed mesh
//! are flipped, STL facet normals that disagree with the winding are recomputed from it, a
//! closed mesh wound inside out is turned the right way out, each warned once with its
//! share; `normals = "file"` keeps them all as given; an open mesh keeps its normals.
//!
//! The files are written here; the expected normals and windings are the fixtures' own
//! geometry (a cube's face axes, a unit sphere's positions), computed here.

use glam::Vec3;

use super::common::{TempDir, count_over, luminance};
use crate::scene::load::LoadedScene;
use crate::scene::mesh::{MeshNormals, load_mesh_file, primitives};
use crate::scene::{Scene, WarningKind};

/// A cube of side 2 as a file would store it: per face 4 vertices carrying the face's
/// outward axis, 2 triangles wound counter-clockwise seen from outside. Returns the
/// positions, each vertex's face axis (the outward normal) and the indices.
fn cube24() -> (Vec<Vec3>, Vec<Vec3>, Vec<u32>) {
    let unit = |a: usize| Vec3::AXES[a % 3];
    let (mut p, mut axis, mut idx) = (Vec::new(), Vec::new(), Vec::new());
    for a in 0..3 {
        for s in [1.0f32, -1.0] {
            // u x v = e: u, v cyclic after the axis, v negated for the negative face.
            let (e, u, v) = (s * unit(a), unit(a + 1), s * unit(a + 2));
            let base = p.len() as u32;
            p.extend([e - u - v, e + u - v, e + u + v, e - u + v]);
            axis.extend([e; 4]);
            idx.extend([0, 1, 2, 0, 2, 3].map(|k| base + k));
        }
    }
    (p, axis, idx)
}

/// `(p1 - p0) x (p2 - p0)` of each triangle, dotted with its centroid: positive for every
/// triangle of a convex mesh around the origin wound outward.
fn outward_windings(p: &[Vec3], idx: &[u32]) -> Vec<f32> {
    idx.chunks(3)
        .map(|t| {
            let [a, b, c] = [0, 1, 2].map(|k| p[t[k] as usize]);
            (b - a).cross(c - a).dot(a + b + c)
        })
        .collect()
}

/// An ASCII PLY of the vertices (with `nx ny nz` when `normals` is given) and triangles.
fn ply(p: &[Vec3], normals: Option<&[Vec3]>, idx: &[u32]) -> String {
    let mut s = format!(
        "ply\nformat ascii 1.0\nelement vertex {}\nproperty float x\nproperty float y\n\
         property float z\n",
        p.len()
    );
    if normals.is_some() {
        s += "property float nx\nproperty float ny\nproperty float nz\n";
    }
    s += &format!(
        "element face {}\nproperty list uchar int vertex_indices\nend_header\n",
        idx.len() / 3
    );
    for (i, v) in p.iter().enumerate() {
        s += &format!("{} {} {}", v.x, v.y, v.z);
        if let Some(n) = normals {
            s += &format!(" {} {} {}", n[i].x, n[i].y, n[i].z);
        }
        s += "\n";
    }
    for t in idx.chunks(3) {
        s += &format!("3 {} {} {}\n", t[0], t[1], t[2]);
    }
    s
}

/// An OBJ of the vertices and triangles, without normals.
fn obj(p: &[Vec3], idx: &[u32]) -> String {
    let mut s = String::new();
    for v in p {
        s += &format!("v {} {} {}\n", v.x, v.y, v.z);
    }
    for t in idx.chunks(3) {
        s += &format!("f {} {} {}\n", t[0] + 1, t[1] + 1, t[2] + 1);
    }
    s
}

/// A binary STL of the triangles, each with the facet normal given.
fn stl(tris: &[([Vec3; 3], Vec3)]) -> Vec<u8> {
    let mut b = vec![b' '; 80];
    b.extend((tris.len() as u32).to_le_bytes());
    for (t, n) in tris {
        for v in std::iter::once(n).chain(t) {
            for c in v.to_array() {
                b.extend(c.to_le_bytes());
            }
        }
        b.extend([0, 0]);
    }
    b
}

/// The triangles of `idx` as corners, with `(p1 - p0) x (p2 - p0)` normalized: the
/// winding's own normal, as a correct STL stores it.
fn facets(p: &[Vec3], idx: &[u32]) -> Vec<([Vec3; 3], Vec3)> {
    idx.chunks(3)
        .map(|t| {
            let c = [0, 1, 2].map(|k| p[t[k] as usize]);
            (c, (c[1] - c[0]).cross(c[2] - c[0]).normalize())
        })
        .collect()
}

fn reversed(idx: &[u32]) -> Vec<u32> {
    idx.chunks(3).flat_map(|t| [t[0], t[2], t[1]]).collect()
}

fn load(path: &std::path::Path, normals: MeshNormals) -> crate::scene::mesh::MeshFile {
    load_mesh_file(path, 100_000, normals).unwrap_or_else(|e| panic!("{e}"))
}

fn kinds(file: &crate::scene::mesh::MeshFile) -> Vec<WarningKind> {
    file.warnings.0.iter().map(|w| w.kind).collect()
}

/// The detail of the one warning of `kind`.
fn detail(file: &crate::scene::mesh::MeshFile, kind: WarningKind) -> (usize, String) {
    let w: Vec<_> = file.warnings.0.iter().filter(|w| w.kind == kind).collect();
    assert_eq!(w.len(), 1, "one {kind:?} warning: {}", file.warnings);
    (w[0].count, w[0].detail.clone())
}

#[test]
fn inward_vertex_normals_of_a_closed_ply_are_flipped_with_their_share() {
    let dir = TempDir::new("normals-inward");
    let (p, axis, idx) = cube24();
    assert!(
        outward_windings(&p, &idx).iter().all(|&d| d > 0.0),
        "fixture"
    );
    // The +X and -Y faces' normals point in (8 of 24 vertices); then all of them.
    for (what, inward_face) in [
        ("two faces", [true, false, false, true, false, false]),
        ("all faces", [true; 6]),
    ] {
        let normals: Vec<Vec3> = (0..p.len())
            .map(|i| {
                if inward_face[i / 4] {
                    -axis[i]
                } else {
                    axis[i]
                }
            })
            .collect();
        let inward = (0..p.len()).filter(|&i| inward_face[i / 4]).count();
        let path = dir.write("cube.ply", ply(&p, Some(&normals), &idx));

        let file = load(&path, MeshNormals::Auto);
        let m = &file.parts[0].mesh;
        assert_eq!(m.positions, p, "{what}");
        assert_eq!(m.indices, idx, "{what}: the winding is right as it is");
        assert_eq!(
            m.normals, axis,
            "{what}: every normal its face's outward axis"
        );
        assert_eq!(kinds(&file), [WarningKind::VertexNormalsInward], "{what}");
        let (count, text) = detail(&file, WarningKind::VertexNormalsInward);
        assert_eq!(count, inward);
        let share = format!(
            "{inward} of 24 vertex normals ({:.1}%)",
            100.0 * inward as f64 / 24.0
        );
        assert_eq!(text, share, "{what}");

        let file = load(&path, MeshNormals::File);
        assert_eq!(
            file.parts[0].mesh.normals, normals,
            "{what}: file keeps them"
        );
        assert!(file.warnings.is_empty(), "{}", file.warnings);
    }
}

#[test]
fn an_inside_out_winding_with_outward_normals_is_reversed_and_its_normals_kept() {
    let dir = TempDir::new("normals-inside-out");
    let (p, axis, idx) = cube24();
    let inside_out = reversed(&idx);
    assert!(outward_windings(&p, &inside_out).iter().all(|&d| d < 0.0));
    let path = dir.write("cube.ply", ply(&p, Some(&axis), &inside_out));
    let file = load(&path, MeshNormals::Auto);
    let m = &file.parts[0].mesh;
    assert!(
        outward_windings(&m.positions, &m.indices)
            .iter()
            .all(|&d| d > 0.0),
        "every triangle wound outward"
    );
    assert_eq!(m.normals, axis, "the normals were right: kept");
    assert_eq!(kinds(&file), [WarningKind::InsideOutWinding]);
    // The cube's volume is 2^3.
    let (count, text) = detail(&file, WarningKind::InsideOutWinding);
    assert_eq!(
        (count, text.as_str()),
        (12, "all 12 triangles; enclosed volume -8.0000e0")
    );

    let kept = load(&path, MeshNormals::File);
    assert_eq!(
        kept.parts[0].mesh.indices, inside_out,
        "file keeps the winding"
    );
    assert!(kept.warnings.is_empty(), "{}", kept.warnings);

    // Winding and normals both inside out: both turned, one warning, which says so.
    let minus: Vec<Vec3> = axis.iter().map(|&a| -a).collect();
    let path = dir.write("both.ply", ply(&p, Some(&minus), &inside_out));
    let file = load(&path, MeshNormals::Auto);
    let m = &file.parts[0].mesh;
    assert!(
        outward_windings(&m.positions, &m.indices)
            .iter()
            .all(|&d| d > 0.0)
    );
    assert_eq!(m.normals, axis);
    assert_eq!(kinds(&file), [WarningKind::InsideOutWinding]);
    assert!(
        detail(&file, WarningKind::InsideOutWinding)
            .1
            .ends_with("flipped with it")
    );

    // An OBJ without normals, inside out: the smooth normals it gets point out.
    let path = dir.write("cube.obj", obj(&p, &inside_out));
    let file = load(&path, MeshNormals::Auto);
    let m = &file.parts[0].mesh;
    assert!(
        outward_windings(&m.positions, &m.indices)
            .iter()
            .all(|&d| d > 0.0)
    );
    for t in m.indices.chunks(3) {
        // Each vertex is one face's (OBJ shares a vertex only where `v` is the same): its
        // smooth normal is the face's axis, the one its corners share a coordinate along.
        let c = [0, 1, 2].map(|k| m.positions[t[k] as usize]);
        let a = (0..3)
            .find(|&a| c[0][a] == c[1][a] && c[1][a] == c[2][a])
            .unwrap();
        let axis = c[0][a] * Vec3::AXES[a];
        for &i in t {
            assert!((m.normals[i as usize] - axis).length() < 1e-6, "{c:?}");
        }
    }
    assert_eq!(kinds(&file), [WarningKind::InsideOutWinding]);
}

#[test]
fn an_open_mesh_keeps_its_normals_and_winding() {
    let dir = TempDir::new("normals-open");
    let (p, axis, idx) = cube24();
    // The box without its +X face (its 6 first indices), every normal pointing in, and
    // the winding inside out: no outside to judge by.
    let open = reversed(&idx[6..]);
    let minus: Vec<Vec3> = axis.iter().map(|&a| -a).collect();
    let path = dir.write("box.ply", ply(&p, Some(&minus), &open));
    let file = load(&path, MeshNormals::Auto);
    assert_eq!(file.parts[0].mesh.normals, minus);
    assert_eq!(file.parts[0].mesh.indices, open);
    assert!(file.warnings.is_empty(), "{}", file.warnings);
}

#[test]
fn stl_facet_normals_against_or_across_the_winding_are_recomputed() {
    let dir = TempDir::new("normals-stl");
    let (p, axis, idx) = cube24();
    let mut tris = facets(&p, &idx);
    tris[0].1 = -tris[0].1; // against the winding
    tris[3].1 = (tris[3].0[1] - tris[3].0[0]).normalize(); // in its plane: at right angles
    tris[7].1 = (tris[7].1 + tris[7].0[1].normalize()).normalize(); // 27 degrees off: kept
    let path = dir.write("cube.stl", stl(&tris));
    let file = load(&path, MeshNormals::Auto);
    let m = &file.parts[0].mesh;
    for (k, t) in m.indices.chunks(3).enumerate() {
        let want = if k == 7 {
            tris[7].1
        } else {
            axis[idx[3 * k] as usize]
        };
        for &i in t {
            assert!(
                (m.normals[i as usize] - want).length() < 1e-6,
                "triangle {k}"
            );
        }
    }
    assert_eq!(kinds(&file), [WarningKind::FacetNormalDisagrees]);
    let (count, text) = detail(&file, WarningKind::FacetNormalDisagrees);
    assert_eq!(count, 2);
    assert_eq!(text, "2 of 12 facet normals (16.7%), first triangle 1");
    let warning = file.warnings.to_string();
    assert!(warning.contains("recomputed from the winding"), "{warning}");

    let kept = load(&path, MeshNormals::File);
    let m = &kept.parts[0].mesh;
    assert_eq!(
        m.normals[m.indices[0] as usize], tris[0].1,
        "file keeps the file's"
    );
    assert_eq!(m.normals[m.indices[9] as usize], tris[3].1);

    // Inside out with outward facet normals: the winding is reversed, the normals agree.
    let inside_out: Vec<_> = facets(&p, &idx)
        .into_iter()
        .map(|(c, n)| ([c[0], c[2], c[1]], n))
        .collect();
    let path = dir.write("inside-out.stl", stl(&inside_out));
    let file = load(&path, MeshNormals::Auto);
    let m = &file.parts[0].mesh;
    assert!(
        outward_windings(&m.positions, &m.indices)
            .iter()
            .all(|&d| d > 0.0)
    );
    for (k, t) in m.indices.chunks(3).enumerate() {
        for &i in t {
            assert_eq!(m.normals[i as usize], inside_out[k].1, "triangle {k}");
        }
    }
    assert_eq!(kinds(&file), [WarningKind::InsideOutWinding]);
    let kept = load(&path, MeshNormals::File);
    let m = &kept.parts[0].mesh;
    assert!(
        outward_windings(&m.positions, &m.indices)
            .iter()
            .all(|&d| d < 0.0)
    );
    assert!(kept.warnings.has(WarningKind::FacetNormalDisagrees));
}

/// A 64 x 64 reference rendering of the mesh file `name` in `dir` with `normals`, the
/// camera looking at it from above and in front, so that its top shows.
fn render(dir: &TempDir, name: &str, normals: &str) -> image::RgbaImage {
    let toml = format!(
        "[output]\nwidth = 64\nheight = 64\n[import]\nnormals = \"{normals}\"\n\
         [camera]\neye = [1.5, 3.0, 3.5]\n\
         [[object]]\nmesh = \"{name}\"\n[object.material]\nspecular = [0.5, 0.5, 0.5]\n"
    );
    let s = Scene::from_toml_str(&toml, dir.path(), std::path::Path::new("<normals>")).unwrap();
    let loaded = LoadedScene::load(s).unwrap_or_else(|e| panic!("{e}"));
    crate::backend::reference::render(&loaded).unwrap()
}

/// The mean luminance (0 to 255) of `img` over the pixels `right` covers.
fn mean_over(img: &image::RgbaImage, right: &image::RgbaImage) -> f64 {
    let covered: Vec<f64> = img
        .pixels()
        .zip(right.pixels())
        .filter(|(_, r)| r[0] > 0 || r[1] > 0 || r[2] > 0)
        .map(|(p, _)| luminance(p))
        .collect();
    assert!(covered.len() > 500, "{} pixels covered", covered.len());
    covered.iter().sum::<f64>() / covered.len() as f64
}

#[test]
fn a_sphere_with_inward_normals_renders_as_with_outward_ones() {
    let dir = TempDir::new("normals-render-ply");
    let s = primitives::sphere(32, 16).unwrap();
    // A unit sphere: each vertex's outward normal is its position.
    let out: Vec<Vec3> = s.positions.iter().map(|p| p.normalize()).collect();
    let inward: Vec<Vec3> = out.iter().map(|&n| -n).collect();
    dir.write("out.ply", ply(&s.positions, Some(&out), &s.indices));
    dir.write("in.ply", ply(&s.positions, Some(&inward), &s.indices));
    dir.write(
        "inside-out.ply",
        ply(&s.positions, Some(&out), &reversed(&s.indices)),
    );
    let right = render(&dir, "out.ply", "file");
    let bright = mean_over(&right, &right);
    for (name, what) in [
        ("in.ply", "inward normals"),
        ("inside-out.ply", "an inside-out winding"),
    ] {
        let auto = render(&dir, name, "auto");
        assert_eq!(
            count_over(&auto, &right, 0),
            0,
            "{what}, auto: as the right file"
        );
        let file = render(&dir, name, "file");
        let dark = mean_over(&file, &right);
        println!("{what}: mean luminance {dark:.1} as given, {bright:.1} corrected");
        assert!(
            dark < 0.5 * bright,
            "{what}, file: {dark:.1} against {bright:.1}"
        );
    }
}

#[test]
fn an_stl_with_facet_normals_at_right_angles_renders_as_a_right_one() {
    // Four triangles in five with a facet normal in the triangle's plane (as a Meshmixer
    // file had): the top of the sphere goes dark as given.
    let dir = TempDir::new("normals-render-stl");
    let s = primitives::sphere(32, 16).unwrap();
    let right = facets(&s.positions, &s.indices);
    let across: Vec<_> = right
        .iter()
        .enumerate()
        .map(|(k, &(c, n))| {
            (
                c,
                if k % 5 == 0 {
                    n
                } else {
                    (c[1] - c[0]).normalize()
                },
            )
        })
        .collect();
    dir.write("right.stl", stl(&right));
    dir.write("across.stl", stl(&across));
    let expect = render(&dir, "right.stl", "file");
    let auto = render(&dir, "across.stl", "auto");
    assert_eq!(count_over(&auto, &expect, 0), 0, "auto: as the right file");
    let file = render(&dir, "across.stl", "file");
    let (dark, bright) = (mean_over(&file, &expect), mean_over(&expect, &expect));
    println!("facet normals across: mean luminance {dark:.1} as given, {bright:.1} corrected");
    let covered = expect
        .pixels()
        .filter(|p| p[0] > 0 || p[1] > 0 || p[2] > 0)
        .count();
    let changed = count_over(&file, &expect, 2);
    assert!(
        changed * 3 > covered,
        "file: {changed} of {covered} pixels changed"
    );
    let file = load(&dir.join("across.stl"), MeshNormals::Auto);
    let share = right.len() - right.len().div_ceil(5);
    let (count, text) = detail(&file, WarningKind::FacetNormalDisagrees);
    assert_eq!(count, share);
    assert!(
        text.starts_with(&format!(
            "{share} of {} facet normals ({:.1}%)",
            right.len(),
            100.0 * share as f64 / right.len() as f64
        )),
        "{text}"
    );
}

#[test]
fn auto_is_the_default_and_file_is_named() {
    let parse = |text: &str| {
        let text = format!("{text}[[object]]\nprimitive = \"cube\"\n");
        Scene::from_toml_str(
            &text,
            std::path::Path::new("."),
            std::path::Path::new("<t>"),
        )
        .unwrap()
        .import
        .normals
    };
    assert_eq!(parse(""), MeshNormals::Auto);
    assert_eq!(parse("[import]\nnormals = \"auto\"\n"), MeshNormals::Auto);
    assert_eq!(parse("[import]\nnormals = \"file\"\n"), MeshNormals::File);
}

/// A tetrahedron of 4 shared vertices, wound outward, as CGAL's `colored_tetra.ply` is:
/// its vertex normals point out of the three faces at the origin's corner and away from
/// the slanted face `x + y + z = 1` at each of its corners.
fn tetra() -> (Vec<Vec3>, Vec<Vec3>, Vec<u32>) {
    let p = vec![Vec3::ZERO, Vec3::Z, Vec3::Y, Vec3::X];
    let n = vec![
        Vec3::new(-0.5, -0.5, -0.5),
        Vec3::new(-0.5, -0.5, 0.0),
        Vec3::new(-0.5, 0.0, -0.5),
        Vec3::new(0.0, -0.5, -0.5),
    ];
    (p, n, vec![0, 1, 2, 0, 3, 1, 1, 3, 2, 0, 2, 3])
}

#[test]
fn normals_that_light_a_closed_meshs_face_from_inside_are_recomputed_from_the_winding() {
    let dir = TempDir::new("normals-against");
    let (p, n, idx) = tetra();
    assert!(
        outward_windings(&p, &idx)
            .iter()
            .zip(idx.chunks(3))
            .all(|(&d, t)| d >= 0.0 && t.len() == 3),
        "fixture wound outward"
    );
    let path = dir.write("t.ply", ply(&p, Some(&n), &idx));
    let file = load(&path, MeshNormals::Auto);
    // The slanted face: sqrt(3)/2 of the area 3/2 + sqrt(3)/2.
    let slanted = 3f64.sqrt() / 2.0;
    let share = 100.0 * slanted / (1.5 + slanted);
    let (count, what) = detail(&file, WarningKind::VertexNormalsAgainstFaces);
    assert_eq!(count, 1);
    assert_eq!(what, format!("{share:.1}% of the surface"), "{what}");
    // Recomputed: each vertex's normal is the sum of its faces' windings, against none of
    // them (a tetrahedron's is at right angles to some), so no face is lit from inside.
    let m = &file.parts[0].mesh;
    for t in m.indices.chunks(3) {
        let [a, b, c] = [0, 1, 2].map(|k| m.positions[t[k] as usize]);
        let w = (b - a).cross(c - a);
        for &i in t {
            let d = m.normals[i as usize].dot(w);
            assert!(d >= -1e-6, "corner {i} still against its face: {d}");
        }
    }
    // `file` keeps them.
    let kept = load(&path, MeshNormals::File);
    assert!(kinds(&kept).is_empty(), "{}", kept.warnings);
    assert_eq!(kept.parts[0].mesh.normals, n);
}

#[test]
fn smooth_and_creased_normals_of_closed_meshes_are_not_recomputed() {
    let dir = TempDir::new("normals-not-against");
    // A cube of 8 shared vertices with averaged (corner) normals, 55 degrees off each
    // face, and the 24-vertex cube with its faces' normals (creases): both lit right.
    let (p24, axis, idx24) = cube24();
    let mut corners: Vec<Vec3> = Vec::new();
    let mut idx8 = Vec::new();
    for &i in &idx24 {
        let v = p24[i as usize];
        let k = corners.iter().position(|&c| c == v).unwrap_or_else(|| {
            corners.push(v);
            corners.len() - 1
        });
        idx8.push(k as u32);
    }
    let averaged: Vec<Vec3> = corners.iter().map(|c| c.normalize()).collect();
    for (name, p, n, idx) in [
        ("corners.ply", corners.clone(), averaged, idx8),
        ("creases.ply", p24, axis, idx24),
    ] {
        let path = dir.write(name, ply(&p, Some(&n), &idx));
        let file = load(&path, MeshNormals::Auto);
        assert!(kinds(&file).is_empty(), "{name}: {}", file.warnings);
        assert_eq!(file.parts[0].mesh.normals, n, "{name}");
    }
}
