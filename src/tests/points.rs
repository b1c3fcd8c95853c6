//! Point clouds: files with vertices and no faces, loaded as [`Topology::Points`] and drawn
//! as squares of `[render] point_size` pixels on every backend.
//!
//! The loaders' part needs no GL. The drawing part compares the GL renderer with the CPU
//! reference on point clouds with normals (lit, every shading model), with colours and no
//! normals and with neither (unlit): the same pixels covered, exactly, and the colours
//! within 1 LSB; and it checks the pixels a point covers against the rule of the GL
//! specification worked out here (the pixels whose centres lie inside the square), on
//! points placed exactly on a pixel corner, where the rule's boundary decides. The legacy
//! backend draws the same pixels. These tests need EGL and never skip.

use std::path::{Path, PathBuf};

use glam::{DVec3, Vec3};
use image::RgbaImage;

use super::common::{self, legacy, load, renderer};
use crate::backend::reference::{self, LinearImage};
use crate::scene::load::LoadedScene;
use crate::scene::mesh::{Mesh, Topology};
use crate::scene::warnings::WarningKind;

/// Magenta: the clear colour, which no point of these clouds has.
const BACKGROUND: [u8; 3] = [255, 0, 255];

/// Writes `bytes` to `target/test-output/points/NAME` and returns its path.
fn write(name: &str, bytes: &[u8]) -> PathBuf {
    let dir = common::output_dir().join("points");
    std::fs::create_dir_all(&dir).expect("creating the folder");
    let path = dir.join(name);
    std::fs::write(&path, bytes).expect("writing the file");
    path
}

/// `n` points spread evenly over the unit sphere (a Fibonacci lattice).
fn sphere_points(n: usize) -> Vec<DVec3> {
    let golden = std::f64::consts::PI * (3.0 - 5f64.sqrt());
    (0..n)
        .map(|i| {
            let y = 1.0 - 2.0 * (i as f64 + 0.5) / n as f64;
            let r = (1.0 - y * y).sqrt();
            let a = golden * i as f64;
            DVec3::new(r * a.cos(), y, r * a.sin())
        })
        .collect()
}

/// What a test cloud's vertices carry.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Carries {
    /// `nx ny nz`: the outward normal.
    Normals,
    /// `red green blue` (bytes) and no normals.
    Colours,
    /// Positions alone.
    Neither,
}

/// An ASCII PLY of `points` with what `carries` says, and no face element.
fn ply(points: &[DVec3], carries: Carries) -> String {
    let mut s = format!(
        "ply\nformat ascii 1.0\nelement vertex {}\nproperty float x\nproperty float y\n\
         property float z\n",
        points.len()
    );
    match carries {
        Carries::Normals => s += "property float nx\nproperty float ny\nproperty float nz\n",
        Carries::Colours => s += "property uchar red\nproperty uchar green\nproperty uchar blue\n",
        Carries::Neither => {}
    }
    s += "end_header\n";
    for p in points {
        s += &format!("{} {} {}", p.x, p.y, p.z);
        match carries {
            Carries::Normals => s += &format!(" {} {} {}", p.x, p.y, p.z),
            Carries::Colours => {
                let c = (*p * 0.5 + 0.5) * 255.0;
                s += &format!(" {} {} {}", c.x.round(), c.y.round(), c.z.round());
            }
            Carries::Neither => {}
        }
        s += "\n";
    }
    s
}

fn load_points(name: &str, text: &str) -> crate::scene::mesh::MeshFile {
    let path = write(name, text.as_bytes());
    crate::scene::mesh::load_mesh_file(&path, 1_000_000, crate::scene::MeshNormals::File)
        .unwrap_or_else(|e| panic!("{name}: {e}"))
}

fn only_mesh(file: &crate::scene::mesh::MeshFile) -> &Mesh {
    assert_eq!(file.parts.len(), 1);
    &file.parts[0].mesh
}

#[test]
fn a_ply_without_faces_is_a_point_cloud_with_its_normals_and_colours() {
    let pts = sphere_points(50);
    let file = load_points("normals.ply", &ply(&pts, Carries::Normals));
    let m = only_mesh(&file);
    assert_eq!(m.topology, Topology::Points);
    assert!(m.indices.is_empty());
    assert_eq!(
        (m.positions.len(), m.point_count(), m.triangle_count()),
        (50, 50, 0)
    );
    assert!(!m.unlit_points());
    // The normal written is the position (a unit vector), to the file's printed precision.
    let origin = file.parts[0].origin;
    for (p, n) in m.positions.iter().zip(&m.normals) {
        let world = origin + p.as_dvec3();
        assert!((n.as_dvec3() - world).length() < 1e-5, "{n} at {world}");
    }
    assert!(file.warnings.0.is_empty(), "{}", file.warnings);

    let m = load_points("colours.ply", &ply(&pts, Carries::Colours));
    let m = only_mesh(&m);
    assert!(m.is_points() && m.unlit_points(), "no normals: drawn unlit");
    assert_eq!(m.colors.as_ref().map(Vec::len), Some(50));
    assert!(m.normals.iter().all(|&n| n == Vec3::ZERO));

    // `element face 0` is a point cloud too.
    let zero = ply(&pts, Carries::Neither).replace(
        "end_header",
        "element face 0\nproperty list uchar int vertex_indices\nend_header",
    );
    let m = load_points("zero-faces.ply", &zero);
    assert!(only_mesh(&m).is_points());
}

#[test]
fn a_binary_ply_without_faces_is_read_by_the_fast_path_as_points() {
    let pts = sphere_points(20);
    let mut bytes = format!(
        "ply\nformat binary_little_endian 1.0\nelement vertex {}\nproperty float x\n\
         property float y\nproperty float z\nend_header\n",
        pts.len()
    )
    .into_bytes();
    for p in &pts {
        for c in p.as_vec3().to_array() {
            bytes.extend(c.to_le_bytes());
        }
    }
    let path = write("binary.ply", &bytes);
    let file = crate::scene::mesh::load_mesh_file(&path, 1000, crate::scene::MeshNormals::Smooth)
        .expect("loads");
    let m = only_mesh(&file);
    assert!(m.is_points() && m.unlit_points());
    assert_eq!(m.positions.len(), 20);
    // Over the budget: one point counts as one triangle.
    let e = crate::scene::mesh::load_mesh_file(&path, 19, crate::scene::MeshNormals::File)
        .unwrap_err()
        .to_string();
    assert!(e.contains("20 points exceed the limit of 19"), "{e}");
}

#[test]
fn faces_that_are_all_invalid_and_empty_files_are_still_refused() {
    let bad = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n\
        property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n\
        0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n";
    let path = write("invalid-faces.ply", bad.as_bytes());
    let e = crate::scene::mesh::load_mesh_file(&path, 100, crate::scene::MeshNormals::File)
        .unwrap_err()
        .to_string();
    assert!(e.contains("no triangles"), "{e}");
    for (name, text) in [("empty.obj", ""), ("comments.obj", "# nothing\n")] {
        let path = write(name, text.as_bytes());
        let e = crate::scene::mesh::load_mesh_file(&path, 100, crate::scene::MeshNormals::File)
            .unwrap_err()
            .to_string();
        assert!(e.contains("no triangles"), "{name}: {e}");
    }
    // An OBJ of lines is a wireframe, not a point cloud: refused as before.
    let e = crate::scene::mesh::load_obj_str("lines.obj", "v 0 0 0\nv 1 0 0\nl 1 2\n", 100)
        .unwrap_err()
        .to_string();
    assert!(e.contains("only lines and points"), "{e}");
}

#[test]
fn an_obj_of_vertices_is_a_point_cloud_with_its_vn_and_colours() {
    let text = "v 0 0 0 1 0 0\nvn 0 0 1\nv 1 0 0 0 1 0\nvn 0 1 0\nv 0 1 0 0 0 1\nvn 1 0 0\n";
    let file = crate::scene::mesh::load_obj_str("cloud.obj", text, 100).unwrap();
    let m = only_mesh(&file);
    assert!(m.is_points() && !m.unlit_points());
    assert_eq!(m.normals, vec![Vec3::Z, Vec3::Y, Vec3::X]);
    assert_eq!(m.colors, Some(vec![Vec3::X, Vec3::Y, Vec3::Z]));
    assert!(file.warnings.0.is_empty(), "{}", file.warnings);

    // `p` statements: the vertices are the points; no warning that they are not drawn.
    let text = "v 0 0 0\nv 1 0 0\nv 0 1 0\np 1 2 3\n";
    let file = crate::scene::mesh::load_obj_str("p.obj", text, 100).unwrap();
    assert!(only_mesh(&file).unlit_points());
    assert!(file.warnings.0.is_empty(), "{}", file.warnings);
    // In a file with faces, `p` is still skipped with a warning.
    let text = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\np 1\n";
    let file = crate::scene::mesh::load_obj_str("pf.obj", text, 100).unwrap();
    assert!(!only_mesh(&file).is_points());
    assert!(
        file.warnings
            .0
            .iter()
            .any(|w| w.kind == WarningKind::LinesAndPoints)
    );
    // Fewer `vn` than `v`: no normals.
    let file =
        crate::scene::mesh::load_obj_str("few.obj", "v 0 0 0\nv 1 0 0\nvn 0 0 1\n", 100).unwrap();
    assert!(only_mesh(&file).unlit_points());
}

#[test]
fn a_large_obj_of_vertices_parsed_in_chunks_gives_the_same_points() {
    // Over the 1 MiB from which the parser reads in chunks on all cores.
    let pts = sphere_points(60_000);
    let mut text = String::new();
    for p in &pts {
        text += &format!("v {:.6} {:.6} {:.6}\n", p.x, p.y, p.z);
    }
    text += "p 1 2 3\n";
    assert!(text.len() > 1 << 20);
    let file = crate::scene::mesh::load_obj_str("big.obj", &text, 1_000_000).unwrap();
    let m = only_mesh(&file);
    assert!(m.is_points());
    assert_eq!(m.positions.len(), pts.len());
    assert!(file.warnings.0.is_empty(), "{}", file.warnings);
    let origin = file.parts[0].origin;
    let last = origin + m.positions[pts.len() - 1].as_dvec3();
    assert!((last - pts[pts.len() - 1]).length() < 1e-5);
}

#[test]
fn mesh_operations_keep_a_point_cloud_a_point_cloud() {
    let pts: Vec<Vec3> = vec![Vec3::new(-3.0, 0.0, 0.0), Vec3::new(5.0, 1.0, 0.0), Vec3::Z];
    let mut m = Mesh::points(pts, Some(vec![Vec3::X; 3]), None, None);
    m.validate(Path::new("m")).unwrap();
    m.compute_smooth_normals();
    m.smooth_normals_by_position();
    assert_eq!(m.normals, vec![Vec3::X; 3], "no faces to take normals from");
    assert_eq!(m.flat_shaded(), m);
    assert!(!crate::scene::skip::is_closed(&m));
    // The bounding sphere holds every point (all of them are drawn).
    let s = crate::scene::skip::BoundingSphere::of_mesh(&m);
    for p in &m.positions {
        assert!((p.as_dvec3() - s.centre).length() <= s.radius + 1e-9);
    }
    let mut broken = m.clone();
    broken.indices = vec![0, 1, 2];
    let e = broken.validate(Path::new("m")).unwrap_err().to_string();
    assert!(e.contains("point cloud has 3 indices"), "{e}");
}

#[test]
fn point_size_is_validated_in_the_scene_and_on_the_command_line() {
    let parse = |v: &str| {
        crate::scene::Scene::from_toml_str(
            &format!("[render]\npoint_size = {v}\n[[object]]\nprimitive = \"cube\"\n"),
            Path::new(common::ROOT),
            Path::new("s.toml"),
        )
    };
    assert_eq!(parse("5.5").unwrap().render.point_size.0, 5.5);
    for bad in ["0.5", "65.0", "nan", "inf", "-2.0"] {
        let e = parse(bad).unwrap_err().to_string();
        assert!(
            e.contains("render.point_size") && e.contains("1..=64"),
            "{bad}: {e}"
        );
    }
    assert_eq!(crate::cli::values::point_size("2").unwrap(), 2.0);
    for bad in ["abc", "0", "NaN", "100", ""] {
        let e = crate::cli::values::point_size(bad).unwrap_err().to_string();
        assert!(e.contains("--point-size"), "{bad}: {e}");
    }
}

/// A scene of the cloud at `path`, 160x120 on magenta, the camera at z = 3.5.
fn cloud_scene(path: &Path, render: &str) -> LoadedScene {
    load(&format!(
        "[output]\nwidth = 160\nheight = 120\nbackground = [1.0, 0.0, 1.0]\n\
         [camera]\neye = [0.3, 0.4, 3.5]\n[render]\n{render}\n\
         [[light]]\ntype = \"point\"\nposition = [2.0, 3.0, 4.0]\n\
         [[object]]\nmesh = \"{}\"\nrotate_deg = [10.0, 20.0, 0.0]\n\
         [object.material]\nambient = [0.2, 0.2, 0.2]\ndiffuse = [0.3, 0.6, 0.9]\n\
         specular = [0.5, 0.5, 0.5]\nshininess = 32.0\n",
        path.display()
    ))
}

/// `image` against the reference's `linear`: the same pixels covered (`image`'s are those
/// not magenta) and every colour within 1 LSB; the failure images are written.
fn assert_same_points(name: &str, image: &RgbaImage, linear: &LinearImage) {
    let expected = linear.to_rgba8();
    let mut coverage = 0;
    let mut worst = 0;
    for (k, (a, b)) in image.pixels().zip(expected.pixels()).enumerate() {
        let covered =
            common::rgb(image, k as u32 % image.width(), k as u32 / image.width()) != BACKGROUND;
        if covered != linear.covered[k] {
            coverage += 1;
        }
        worst = worst.max(common::channel_diff([a[0], a[1], a[2]], [b[0], b[1], b[2]]));
    }
    common::check(
        coverage == 0 && worst <= 1,
        name,
        image,
        Some(&expected),
        || format!("{coverage} pixels covered by one only, colours up to {worst} LSB apart"),
    );
    assert!(
        linear.covered_count() > 500,
        "{name}: the cloud covers {} pixels",
        linear.covered_count()
    );
}

#[test]
fn point_clouds_match_the_reference_lit_and_unlit_on_every_shading() {
    let mut gl = renderer();
    let pts = sphere_points(400);
    for carries in [Carries::Normals, Carries::Colours, Carries::Neither] {
        let path = write(
            &format!("cloud-{carries:?}.ply"),
            ply(&pts, carries).as_bytes(),
        );
        for (shading, size) in [
            ("shading = \"phong\"", 3.0),
            ("shading = \"gouraud\"", 4.0),
            ("shading = \"flat\"", 2.5),
            ("shading = \"flat\"\nflat_method = \"geometry\"", 3.0),
        ] {
            let render = format!("{shading}\npoint_size = {size}");
            let scene = cloud_scene(&path, &render);
            let name = format!(
                "points-{carries:?}-{}",
                shading.replace(['"', '\n', ' ', '='], "")
            );
            let image = gl.render(&scene).unwrap_or_else(|e| panic!("{name}: {e}"));
            let linear = reference::render_linear(&scene).unwrap();
            assert_same_points(&name, &image, &linear);
        }
    }
}

#[test]
fn an_unlit_cloud_is_its_colours_or_the_material_diffuse() {
    let pts = sphere_points(200);
    let path = write("unlit-neither.ply", ply(&pts, Carries::Neither).as_bytes());
    let linear = reference::render_linear(&cloud_scene(&path, "")).unwrap();
    for (c, covered) in linear.pixels.iter().zip(&linear.covered) {
        if *covered {
            assert_eq!(
                *c,
                [0.3f32, 0.6, 0.9].map(f64::from),
                "the material's diffuse"
            );
        }
    }
    let path = write("unlit-colours.ply", ply(&pts, Carries::Colours).as_bytes());
    let linear = reference::render_linear(&cloud_scene(&path, "")).unwrap();
    let colours: Vec<[u8; 3]> = pts
        .iter()
        .map(|p| {
            let c = (*p * 0.5 + 0.5) * 255.0;
            [c.x, c.y, c.z].map(|v| v.round() as u8)
        })
        .collect();
    let image = linear.to_rgba8();
    for (k, covered) in linear.covered.iter().enumerate() {
        if *covered {
            let px = common::rgb(&image, k as u32 % 160, k as u32 / 160);
            assert!(
                colours.contains(&px),
                "pixel {k}: {px:?} is no point's colour"
            );
        }
    }
}

/// The pixels (image rows top first) a point covers, worked out from the rule: a square
/// of side `size` centred on the window position `(cx, cy)` (y up, `height` rows) covers
/// the pixels whose centres lie inside it, its left and bottom sides in, right and top
/// sides out.
fn expected_square(cx: f64, cy: f64, size: f64, (width, height): (u32, u32)) -> Vec<(u32, u32)> {
    let mut out = Vec::new();
    let h = size / 2.0;
    for j in 0..height {
        for i in 0..width {
            let (x, y) = (f64::from(i) + 0.5, f64::from(j) + 0.5);
            if cx - h <= x && x < cx + h && cy - h <= y && y < cy + h {
                out.push((i, height - 1 - j));
            }
        }
    }
    out
}

#[test]
fn a_point_on_a_pixel_corner_covers_the_pixels_the_rule_gives_on_every_backend() {
    // One point on the view axis projects to the image centre (40, 20), a pixel corner,
    // exactly: there the rule's boundary (which sides of the square are in) decides.
    let path = write("one.obj", b"v 0 0 0\n");
    let mut gl = renderer();
    let legacy = legacy();
    for size in [1.0, 2.0, 3.0, 4.0, 2.5] {
        let scene = load(&format!(
            "[output]\nwidth = 80\nheight = 40\nbackground = [1.0, 0.0, 1.0]\n\
             [render]\nshading = \"gouraud\"\npoint_size = {size}\n\
             [[object]]\nmesh = \"{}\"\n[object.material]\ndiffuse = [0.5, 0.5, 0.5]\n",
            path.display()
        ));
        let expected = expected_square(40.0, 20.0, size, (80, 40));
        let linear = reference::render_linear(&scene).unwrap();
        let covered: Vec<(u32, u32)> = (0..40u32)
            .flat_map(|y| (0..80u32).map(move |x| (x, y)))
            .filter(|&(x, y)| linear.covered[(y * 80 + x) as usize])
            .collect();
        let mut sorted = expected.clone();
        sorted.sort_by_key(|&(x, y)| (y, x));
        assert_eq!(covered, sorted, "reference, size {size}");
        let name = format!("points-corner-{size}");
        assert_same_points_small(&name, &gl.render(&scene).unwrap(), &linear);
        let image = legacy.render(&scene).unwrap();
        assert_same_points_small(&format!("{name}-legacy"), &image, &linear);
    }
}

/// [`assert_same_points`] without the lower bound on coverage (a single point).
fn assert_same_points_small(name: &str, image: &RgbaImage, linear: &LinearImage) {
    let expected = linear.to_rgba8();
    let differ: Vec<usize> = (0..linear.covered.len())
        .filter(|&k| {
            let (x, y) = (k as u32 % image.width(), k as u32 / image.width());
            (common::rgb(image, x, y) != BACKGROUND) != linear.covered[k]
                || common::channel_diff(common::rgb(image, x, y), common::rgb(&expected, x, y)) > 1
        })
        .collect();
    common::check(differ.is_empty(), name, image, Some(&expected), || {
        format!(
            "{} pixels differ, the first {:?}",
            differ.len(),
            differ.first()
        )
    });
}

#[test]
fn the_legacy_pipeline_draws_the_same_points_unlit_and_lit() {
    let legacy = legacy();
    let mut gl = renderer();
    let pts = sphere_points(400);
    // Unlit: the colours (or the material's diffuse) as they are, as the reference draws
    // them with the corrected set.
    for carries in [Carries::Colours, Carries::Neither] {
        let path = write(
            &format!("legacy-{carries:?}.ply"),
            ply(&pts, carries).as_bytes(),
        );
        let scene = cloud_scene(&path, "shading = \"gouraud\"");
        let image = legacy.render(&scene).unwrap();
        let linear = reference::render_linear(&scene).unwrap();
        assert_same_points(&format!("points-legacy-{carries:?}"), &image, &linear);
    }
    // Lit: OpenGL's lighting, as the fixed-function set computes it (drawn by GL; the
    // reference mirrors that set too).
    let path = write("legacy-normals.ply", ply(&pts, Carries::Normals).as_bytes());
    for shading in ["gouraud", "flat"] {
        let scene = cloud_scene(
            &path,
            &format!("shading = \"{shading}\"\nshaders = \"fixed-function\""),
        );
        let linear = reference::render_linear(&scene).unwrap();
        let name = format!("points-fixed-function-{shading}");
        assert_same_points(&name, &gl.render(&scene).unwrap(), &linear);
        assert_same_points(
            &format!("{name}-legacy"),
            &legacy.render(&scene).unwrap(),
            &linear,
        );
    }
}

#[test]
fn sets_that_only_light_refuse_a_cloud_without_normals_by_name() {
    let pts = sphere_points(10);
    let path = write("refused.ply", ply(&pts, Carries::Neither).as_bytes());
    for set in ["tutorial", "fixed-function"] {
        let scene = cloud_scene(&path, &format!("shaders = \"{set}\""));
        let e = reference::render(&scene).unwrap_err().to_string();
        assert!(
            e.contains("object[0]") && e.contains("has no normals"),
            "{set}: {e}"
        );
    }
}
