//! Vertex colours as the ambient and diffuse reflectance (`GL_COLOR_MATERIAL`,
//! `GL_AMBIENT_AND_DIFFUSE`) on every shader set (GL and reference) and on OpenGL's own
//! pipeline (the legacy backend); `[import] vertex_colors = false` gives the material back.
//! The meshes are OBJ files written here, with `v x y z r g b` lines.

use std::path::PathBuf;

use glam::DVec3;
use image::RgbaImage;

use super::common::{self, Camera, legacy, load, ray_plane, rgb, rgb_u8};
use super::support::{BACKGROUND, OUTPUT, metrics, save, within_bounds};
use crate::backend::reference;

/// Writes `text` to `target/test-output/legacy/colors/NAME` and returns its path.
fn write_mesh(name: &str, text: &str) -> PathBuf {
    let dir = common::output_dir().join("legacy").join("colors");
    std::fs::create_dir_all(&dir).expect("creating the mesh folder");
    let path = dir.join(name);
    std::fs::write(&path, text).expect("writing the mesh");
    path
}

/// A quad in the plane z = 0 over [-4, 4]^2 facing +z, red at x = -4 and green at x = 4
/// (so the colour is linear in x), larger than the view.
const QUAD: &str = "v -4 -4 0 1 0 0\nv 4 -4 0 0 1 0\nv 4 4 0 0 1 0\nv -4 4 0 1 0 0\n\
    vn 0 0 1\nf 1//1 2//1 3//1\nf 1//1 3//1 4//1\n";

/// The same quad as an ASCII PLY with 8-bit `red green blue` (255 is 1.0).
const QUAD_PLY: &str = "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\n\
    property float y\nproperty float z\nproperty float nx\nproperty float ny\n\
    property float nz\nproperty uchar red\nproperty uchar green\nproperty uchar blue\n\
    element face 1\nproperty list uchar int vertex_indices\nend_header\n\
    -4 -4 0 0 0 1 255 0 0\n4 -4 0 0 0 1 0 255 0\n4 4 0 0 0 1 0 255 0\n-4 4 0 0 0 1 255 0 0\n\
    4 0 1 2 3\n";

/// The quad seen head-on under one directional light along -z (ambient 0.1, diffuse 0.5,
/// no specular), with a material whose ambient and diffuse differ from the colours.
/// `file` is the quad's file (one per test: the tests run at once); `shaders` the set.
fn quad_scene(file: &str, shaders: &str, shading: &str, import: &str) -> String {
    let text = if file.ends_with(".ply") {
        QUAD_PLY
    } else {
        QUAD
    };
    let path = write_mesh(file, text);
    format!(
        "[output]\nwidth = 48\nheight = 32\n[camera]\neye = [0.0, 0.0, 3.0]\n\
         target = [0.0, 0.0, 0.0]\nfovy_deg = 60.0\n\
         [render]\nshaders = \"{shaders}\"\nshading = \"{shading}\"\n{import}\
         [[light]]\ntype = \"directional\"\ndirection = [0.0, 0.0, -1.0]\n\
         ambient = [0.1, 0.1, 0.1]\ndiffuse = [0.5, 0.5, 0.5]\nspecular = [0.0, 0.0, 0.0]\n\
         [[object]]\nmesh = {:?}\n[object.material]\nambient = [0.1, 0.2, 0.9]\n\
         diffuse = [0.3, 0.6, 0.2]\nspecular = [0.0, 0.0, 0.0]\n",
        path.display().to_string()
    )
}

/// Every pixel of `image` against `expected(x)` (x: where the pixel's centre ray meets the
/// quad), within 1 LSB.
fn check_quad(name: &str, image: &RgbaImage, toml: &str, expected: impl Fn(f64) -> DVec3) {
    let camera = Camera::of(&common::scene(toml));
    let mut worst = (0u8, String::new());
    for j in 0..image.height() {
        for i in 0..image.width() {
            let p = ray_plane(camera.eye, camera.ray(i, j), DVec3::ZERO, DVec3::Z)
                .expect("the quad fills the view");
            let want = rgb_u8(expected(p.x));
            let got = rgb(image, i, j);
            let d = (0..3).map(|c| got[c].abs_diff(want[c])).max().unwrap_or(0);
            if d > worst.0 {
                worst = (d, format!("pixel ({i}, {j}): {got:?}, want {want:?}"));
            }
        }
    }
    assert!(worst.0 <= 1, "{name}: {} LSB at {}", worst.0, worst.1);
}

/// The lighting equation by hand: global ambient 0.2, the light's ambient 0.1 and diffuse
/// 0.5 with N . L = 1, no specular, no emission: `0.2 a + 0.1 a + 0.5 d`, where a = d is
/// the vertex colour, `(1 - t) red + t green` with `t = (x + 4) / 8`.
fn coloured(x: f64) -> DVec3 {
    let t = (x + 4.0) / 8.0;
    let c = (1.0 - t) * DVec3::X + t * DVec3::Y;
    0.2 * c + 0.1 * c + 0.5 * c
}

#[test]
fn vertex_colours_are_the_ambient_and_diffuse_reflectance_on_every_backend() {
    let mut gl = common::renderer();
    let legacy = legacy();
    for (file, shading) in [
        ("quad.obj", "gouraud"),
        ("quad.obj", "phong"),
        ("quad.ply", "gouraud"),
    ] {
        let toml = quad_scene(file, "fixed-function", shading, "");
        let scene = load(&toml);
        let image = gl.render(&scene).expect("fixed-function set");
        check_quad(&format!("gl {file} {shading}"), &image, &toml, coloured);
        let image = reference::render(&scene).expect("reference");
        check_quad(
            &format!("reference {file} {shading}"),
            &image,
            &toml,
            coloured,
        );
        // OpenGL's fixed-function pipeline has no per-fragment lighting.
        if shading == "gouraud" {
            let image = legacy.render(&scene).expect("legacy backend");
            check_quad(&format!("legacy {file}"), &image, &toml, coloured);
        }
    }
}

/// The tutorial and corrected sets: no global ambient (they refuse one), so
/// `0.1 a + 0.5 d` with a = d the vertex colour; the tutorial's ambient-only step
/// (`terms = "ambient"`, NO_DIFFUSE and NO_SPECULAR) gives `0.1 a`.
#[test]
fn vertex_colours_are_the_ambient_and_diffuse_reflectance_in_the_tutorial_and_corrected_sets() {
    let colour = |x: f64| {
        let t = (x + 4.0) / 8.0;
        (1.0 - t) * DVec3::X + t * DVec3::Y
    };
    let mut gl = common::renderer();
    for shaders in ["tutorial", "corrected"] {
        for (file, shading, terms) in [
            ("quad-sets.obj", "gouraud", ""),
            ("quad-sets.obj", "phong", ""),
            ("quad-sets.ply", "phong", ""),
            ("quad-sets.obj", "phong", "terms = \"ambient\"\n"),
        ] {
            if shaders == "corrected" && !terms.is_empty() {
                continue;
            }
            let toml = quad_scene(file, shaders, shading, "").replace(
                &format!("shading = \"{shading}\"\n"),
                &format!("shading = \"{shading}\"\n{terms}"),
            );
            let scene = load(&toml);
            let k = if terms.is_empty() { 0.6 } else { 0.1 };
            let expected = |x: f64| k * colour(x);
            let name = format!("{shaders} {file} {shading} {terms}");
            let image = gl.render(&scene).expect("the set draws the quad");
            check_quad(&format!("gl {name}"), &image, &toml, expected);
            let image = reference::render(&scene).expect("reference");
            check_quad(&format!("reference {name}"), &image, &toml, expected);
        }
    }
}

#[test]
fn import_vertex_colors_false_draws_the_material() {
    // 0.2 * ambient + 0.1 * ambient + 0.5 * diffuse, the material's.
    let material = |_x: f64| 0.3 * DVec3::new(0.1, 0.2, 0.9) + 0.5 * DVec3::new(0.3, 0.6, 0.2);
    let toml = quad_scene(
        "quad-off.obj",
        "fixed-function",
        "gouraud",
        "[import]\nvertex_colors = false\n",
    );
    let scene = load(&toml);
    let image = common::renderer()
        .render(&scene)
        .expect("fixed-function set");
    check_quad("gl, colours off", &image, &toml, material);
    let image = reference::render(&scene).expect("reference");
    check_quad("reference, colours off", &image, &toml, material);
    let image = legacy().render(&scene).expect("legacy backend");
    check_quad("legacy, colours off", &image, &toml, material);
}

/// A 24 x 24 height field over [-1.5, 1.5]^2 (smooth normals computed by the loader), with
/// a colour that changes across it.
fn bumpy_grid() -> String {
    let n = 24;
    let mut text = String::new();
    for j in 0..=n {
        for i in 0..=n {
            let (x, y) = (
                -1.5 + 3.0 * i as f64 / n as f64,
                -1.5 + 3.0 * j as f64 / n as f64,
            );
            let z = 0.25 * (2.0 * x).sin() * (2.0 * y).cos();
            let (r, g, b) = (
                (x + 1.5) / 3.0,
                (y + 1.5) / 3.0,
                0.5 + 0.5 * (3.0 * x).sin(),
            );
            text += &format!("v {x} {y} {z} {r} {g} {b}\n");
        }
    }
    let at = |i: usize, j: usize| j * (n + 1) + i + 1;
    for j in 0..n {
        for i in 0..n {
            let (a, b, c, d) = (at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
            text += &format!("f {a} {b} {c}\nf {a} {c} {d}\n");
        }
    }
    text
}

/// The coloured grid at `path` under a point light with a highlight, drawn by `shaders`
/// with the extra `[render]` lines `render` and the sections `lighting`.
fn grid_scene(path: &std::path::Path, shaders: &str, render: &str, lighting: &str) -> String {
    format!(
        "{OUTPUT}[camera]\neye = [0.0, -2.5, 3.0]\ntarget = [0.0, 0.0, 0.0]\n\
         [render]\nshaders = \"{shaders}\"\n{render}{lighting}\
         [[light]]\nposition = [1.5, -1.0, 2.5]\nambient = [0.1, 0.1, 0.1]\n\
         [[object]]\nmesh = {:?}\n[object.material]\nspecular = [0.6, 0.6, 0.6]\n\
         shininess = 24.0\n",
        path.display().to_string()
    )
}

/// `a` against `b` within the legacy parity bounds and 1 LSB; prints the figures and
/// records a failure (saving both images).
fn compare(name: &str, what: &str, a: &RgbaImage, b: &RgbaImage, failures: &mut Vec<String>) {
    let m = metrics(a, b);
    eprintln!(
        "{name} {what}: max {} LSB, coverage {}",
        m.max_abs_lsb, m.coverage_mismatches
    );
    if !within_bounds(&m) || m.max_abs_lsb > 1 {
        let dir = save(&format!("{name}-{what}"), a, b);
        failures.push(format!(
            "{name} {what}: {m:?} (images in {})",
            dir.display()
        ));
    }
}

/// The colours are drawn: the grid's right has more red than its left (x = 200 and 56).
fn assert_colours_drawn(name: &str, image: &RgbaImage) {
    let red = |x: u32| rgb(image, x, 128)[0];
    assert!(
        rgb(image, 128, 128) != BACKGROUND && red(200) > red(56).saturating_add(40),
        "{name}: red at x = 56 and 200: {} and {}",
        red(56),
        red(200)
    );
}

/// The coloured grid under a point light with a highlight, two-sided lighting on and off,
/// by every shading: the fixed-function set on GL and on the reference against the legacy
/// backend within the parity bounds (Phong, which the legacy backend refuses: GL against
/// the reference).
#[test]
fn coloured_mesh_matches_the_legacy_pipeline_and_the_reference() {
    let path = write_mesh("grid.obj", &bumpy_grid());
    let legacy = legacy();
    let mut gl = common::renderer();
    let mut failures = Vec::new();
    for (shading, lighting) in [
        ("gouraud", ""),
        ("flat", ""),
        (
            "gouraud",
            "[lighting]\ntwo_sided = true\nlocal_viewer = true\n",
        ),
        ("phong", ""),
    ] {
        let render = format!("shading = \"{shading}\"\n");
        let toml = grid_scene(&path, "fixed-function", &render, lighting);
        let scene = load(&toml);
        assert!(
            scene.objects[0].mesh.colors.is_some(),
            "the colours are read"
        );
        let got = gl.render(&scene).expect("fixed-function set");
        let reference = reference::render(&scene).expect("reference");
        let name = format!(
            "colors-{shading}{}",
            if lighting.is_empty() {
                ""
            } else {
                "-two-sided"
            }
        );
        let mut pairs = vec![("reference-vs-gl", &got, &reference)];
        let want;
        if shading != "phong" {
            want = legacy.render(&scene).expect("legacy backend");
            pairs.push(("gl-vs-legacy", &want, &got));
            pairs.push(("reference-vs-legacy", &want, &reference));
        }
        for (what, a, b) in pairs {
            compare(&name, what, a, b, &mut failures);
        }
        assert_colours_drawn(&name, &got);
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// The coloured grid under a point light with a highlight in the tutorial and corrected
/// sets, by every shading (flat by both methods): GL against the reference within 1 LSB,
/// and the colours drawn (red rises across the grid).
#[test]
fn coloured_mesh_in_the_tutorial_and_corrected_sets_matches_the_reference() {
    let path = write_mesh("grid-sets.obj", &bumpy_grid());
    let mut gl = common::renderer();
    let mut failures = Vec::new();
    for shaders in ["tutorial", "corrected"] {
        for (shading, method) in [
            ("gouraud", "duplicate"),
            ("phong", "duplicate"),
            ("flat", "duplicate"),
            ("flat", "geometry"),
        ] {
            let render = format!("shading = \"{shading}\"\nflat_method = \"{method}\"\n");
            let toml = grid_scene(&path, shaders, &render, "");
            let scene = load(&toml);
            assert!(
                scene.objects[0].mesh.colors.is_some(),
                "the colours are read"
            );
            let got = gl.render(&scene).expect("the set draws the grid");
            let reference = reference::render(&scene).expect("reference");
            let name = format!("colors-{shaders}-{shading}-{method}");
            compare(&name, "reference-vs-gl", &got, &reference, &mut failures);
            assert_colours_drawn(&name, &got);
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
