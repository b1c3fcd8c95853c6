//! The GL renderer against the CPU reference renderer (`crate::backend::reference`).
//!
//! Every combination of shader set (tutorial, corrected), shading (flat by both methods,
//! Gouraud, Phong), reflection model (Phong, Blinn-Phong) and light (point, directional) is
//! drawn on the bundled bunny (untextured), the textured crate (assets/models/crate.obj, its
//! MTL's texture), a textured floor that the view volume clips, and a textured sphere, at
//! 256x256, by both backends. Per combination:
//!
//! - at most 0.01% of the pixels both cover differ by more than 1 LSB in some channel, and
//!   none by more than 2 LSB;
//! - at most 0.05% of all pixels are covered by one backend and background in the other.
//!
//! The background is magenta (255, 0, 255), a colour no lit pixel of these scenes has
//! (checked on the reference's coverage mask), so a GL pixel is "covered" where it is not
//! magenta. Statistics of every combination are printed (`cargo test --test reference --
//! --nocapture`); on a failure (or for every combination, with REFERENCE_TEST_IMAGES set)
//! the GL image, the reference image and a difference map are written under
//! target/test-output/reference/.
//!
//! Both backends take the renderer's skips: with the default ones, each culls the back faces
//! of the same closed meshes (`culling_decision_and_image_match_gl`,
//! `reference_culls_what_gl_culls`).
//!
//! These tests need an EGL OpenGL 3.3 context (llvmpipe will do) and never skip.

use crate::tests::common;

use std::path::PathBuf;

use crate::backend::opengl::Renderer;
use crate::backend::reference::{self, LinearImage};
use crate::gl::ColorFormat;
use crate::scene::lighting::{FlatMethod, ReflectionModel, ShaderSet, ShadingModel};
use crate::scene::load::LoadedScene;
use crate::scene::skip::Skips;
use image::RgbaImage;

use common::{load, renderer};

const SIZE: u32 = 256;
/// Magenta: the clear colour, which no lit pixel of the test scenes has.
const BACKGROUND: [u8; 3] = [255, 0, 255];

/// Set (to anything) to write every combination's images, not only the failures'.
const WRITE_ALL: &str = "REFERENCE_TEST_IMAGES";

/// Pass marks. The fractions are per combination.
const MAX_LSB: u8 = 2;
const MAX_OVER_1_LSB: f64 = 0.01 / 100.0;
const MAX_COVERAGE_MISMATCH: f64 = 0.05 / 100.0;

/// The objects and cameras of the comparison, as TOML.
const MODELS: [(&str, &str); 4] = [
    (
        "bunny",
        r#"
[camera]
eye = [0.0, 0.4, 3.2]
[[object]]
primitive = "bunny"
rotate_deg = [0.0, -25.0, 0.0]
[object.material]
ambient = [1.0, 1.0, 1.0]
diffuse = [0.75, 0.7, 0.65]
specular = [0.6, 0.6, 0.6]
shininess = 64.0
"#,
    ),
    (
        "crate",
        r#"
[camera]
eye = [0.0, 0.0, 5.5]
[[object]]
mesh = "assets/models/crate.obj"
rotate_deg = [25.0, -35.0, 0.0]
"#,
    ),
    (
        // A textured floor that runs behind the camera: clipped by the near plane and the
        // sides of the view volume, and seen at a grazing angle (perspective-correct
        // interpolation of the texcoords, far texels minified).
        "floor",
        r#"
[camera]
eye = [0.0, 0.6, 2.5]
target = [0.0, 0.0, 0.0]
[[object]]
primitive = "plane"
segments = 4
translate = [0.0, -0.5, 0.0]
rotate_deg = [0.0, 30.0, 0.0]
scale = [8.0, 1.0, 8.0]
[object.material]
specular = [0.4, 0.4, 0.4]
shininess = 16.0
texture = "assets/textures/checker.png"
"#,
    ),
    (
        "sphere",
        r#"
[camera]
eye = [0.0, 0.0, 3.2]
[[object]]
primitive = "sphere"
segments = 48
rings = 24
rotate_deg = [20.0, 30.0, 0.0]
[object.material]
diffuse = [0.9, 0.9, 0.9]
specular = [0.5, 0.5, 0.5]
shininess = 32.0
texture = "assets/textures/checker.png"
"#,
    ),
];

const LIGHTS: [(&str, &str); 2] = [
    (
        "point",
        "[[light]]\ntype = \"point\"\nposition = [2.0, 2.0, 2.0]\nambient = [0.1, 0.1, 0.1]\n",
    ),
    (
        "directional",
        "[[light]]\ntype = \"directional\"\ndirection = [-1.0, -1.0, -1.0]\nambient = [0.1, 0.1, 0.1]\n",
    ),
];

/// The four ways to shade: flat by both methods, Gouraud, Phong.
const SHADINGS: [(ShadingModel, FlatMethod); 4] = [
    (ShadingModel::Flat, FlatMethod::Duplicate),
    (ShadingModel::Flat, FlatMethod::Geometry),
    (ShadingModel::Gouraud, FlatMethod::Duplicate),
    (ShadingModel::Phong, FlatMethod::Duplicate),
];

/// How two 8-bit images of the same scene differ.
#[derive(Clone, Copy, Debug, Default)]
struct Stats {
    /// Pixels covered in both.
    covered: usize,
    /// The largest channel difference over the pixels covered in both, in LSB.
    max_lsb: u8,
    /// Pixels covered in both whose largest channel difference is exactly 1 LSB.
    at_1: usize,
    /// Pixels covered in both whose largest channel difference is over 1 LSB.
    over_1: usize,
    /// Pixels covered in one image and background in the other.
    coverage_mismatch: usize,
    /// All pixels.
    pixels: usize,
}

impl Stats {
    fn over_1_fraction(&self) -> f64 {
        self.over_1 as f64 / self.covered.max(1) as f64
    }

    fn coverage_fraction(&self) -> f64 {
        self.coverage_mismatch as f64 / self.pixels as f64
    }

    fn passes(&self) -> bool {
        self.max_lsb <= MAX_LSB
            && self.over_1_fraction() <= MAX_OVER_1_LSB
            && self.coverage_fraction() <= MAX_COVERAGE_MISMATCH
    }
}

impl std::fmt::Display for Stats {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "covered {:5}  max {} LSB  =1 LSB {:5} ({:5.2}%)  >1 LSB {:3} ({:.4}%)  \
             coverage mismatch {:3} ({:.4}%)",
            self.covered,
            self.max_lsb,
            self.at_1,
            100.0 * self.at_1 as f64 / self.covered.max(1) as f64,
            self.over_1,
            100.0 * self.over_1_fraction(),
            self.coverage_mismatch,
            100.0 * self.coverage_fraction()
        )
    }
}

fn compare(gl: &RgbaImage, reference: &LinearImage) -> (Stats, RgbaImage) {
    let ours = reference.to_rgba8();
    assert_eq!(gl.dimensions(), ours.dimensions());
    let mut s = Stats {
        pixels: (gl.width() * gl.height()) as usize,
        ..Stats::default()
    };
    let mut map = RgbaImage::new(gl.width(), gl.height());
    for (x, y, g) in gl.enumerate_pixels() {
        let r = ours.get_pixel(x, y);
        let gl_covered = g.0[..3] != BACKGROUND;
        let ref_covered = reference.is_covered(x, y);
        let out = if gl_covered != ref_covered {
            s.coverage_mismatch += 1;
            [255, 255, 0] // yellow: covered in one only
        } else if gl_covered {
            s.covered += 1;
            let d = (0..3).map(|c| g.0[c].abs_diff(r.0[c])).max().unwrap_or(0);
            s.max_lsb = s.max_lsb.max(d);
            match d {
                0 => {}
                1 => s.at_1 += 1,
                _ => s.over_1 += 1,
            }
            match d {
                0 => [0, 0, 0],
                1 => [90, 90, 90],
                2 => [255, 128, 0], // orange
                _ => [255, 0, 0],   // red
            }
        } else {
            [0, 0, 64] // background in both
        };
        map.put_pixel(x, y, image::Rgba([out[0], out[1], out[2], 255]));
    }
    (s, map)
}

/// Compares one GL image with the reference's, prints the figures, writes the images when
/// over the bounds (or when `WRITE_ALL` is set) and records a failure.
fn check_pair(
    name: &str,
    actual: &RgbaImage,
    linear: &LinearImage,
    failures: &mut Vec<String>,
) -> Stats {
    let (stats, diff) = compare(actual, linear);
    println!("  {name:58} {stats}");
    if !stats.passes() || std::env::var_os(WRITE_ALL).is_some() {
        write_images(name, actual, &linear.to_rgba8(), &diff);
    }
    if !stats.passes() {
        failures.push(format!("{name}: {stats}"));
    }
    stats
}

fn output_dir() -> PathBuf {
    common::output_dir().join("reference")
}

fn write_images(name: &str, gl: &RgbaImage, reference: &RgbaImage, diff: &RgbaImage) {
    let dir = output_dir();
    std::fs::create_dir_all(&dir).expect("create target/test-output/reference");
    for (suffix, img) in [("gl", gl), ("reference", reference), ("difference", diff)] {
        let path = dir.join(format!("{name}-{suffix}.png"));
        crate::output::write_png(&path, img)
            .unwrap_or_else(|e| panic!("writing {}: {e}", path.display()));
    }
}

fn scene_toml(model: &str, light: &str, set: ShaderSet, shading: ShadingModel) -> String {
    format!(
        "[output]\nwidth = {SIZE}\nheight = {SIZE}\nbackground = [1.0, 0.0, 1.0]\n\
         [render]\nshaders = \"{set}\"\nshading = \"{shading}\"\n{light}{model}"
    )
}

#[test]
fn gl_matches_reference_in_every_combination() {
    let mut gl = renderer();
    let mut failures = Vec::new();
    let mut worst = Stats::default();
    println!("GL ({}) vs reference, {SIZE}x{SIZE}:", gl.info().renderer);
    for (model_name, model) in MODELS {
        for (light_name, light) in LIGHTS {
            for set in [ShaderSet::Tutorial, ShaderSet::Corrected] {
                for (shading, method) in SHADINGS {
                    // One load per shading; the reflection model and flat method are options.
                    let mut loaded = load(&scene_toml(model, light, set, shading));
                    for reflection in [ReflectionModel::Phong, ReflectionModel::BlinnPhong] {
                        loaded.scene.render.reflection = reflection;
                        loaded.scene.render.flat_method = method;
                        let mut name = format!("{model_name}-{light_name}-{set}-{shading}");
                        if shading == ShadingModel::Flat {
                            name += &format!("-{method}");
                        }
                        name += &format!("-{reflection}");
                        let actual = gl
                            .render(&loaded)
                            .unwrap_or_else(|e| panic!("{name}: GL: {e}"));
                        let linear = reference::render_linear(&loaded)
                            .unwrap_or_else(|e| panic!("{name}: reference: {e}"));
                        let expected = linear.to_rgba8();
                        // The background must be a colour no lit pixel has, for GL's
                        // coverage to be read from the colour.
                        let lit_magenta = expected
                            .enumerate_pixels()
                            .filter(|(x, y, p)| linear.is_covered(*x, *y) && p.0[..3] == BACKGROUND)
                            .count();
                        assert_eq!(
                            lit_magenta, 0,
                            "{name}: lit pixels with the background colour"
                        );
                        let (stats, diff) = compare(&actual, &linear);
                        println!("  {name:58} {stats}");
                        worst.max_lsb = worst.max_lsb.max(stats.max_lsb);
                        worst.over_1 = worst.over_1.max(stats.over_1);
                        worst.coverage_mismatch =
                            worst.coverage_mismatch.max(stats.coverage_mismatch);
                        if !stats.passes() || std::env::var_os(WRITE_ALL).is_some() {
                            write_images(&name, &actual, &expected, &diff);
                        }
                        if !stats.passes() {
                            failures.push(format!("{name}: {stats}"));
                        }
                        assert!(
                            stats.covered > 2000,
                            "{name}: the object covers only {} pixels",
                            stats.covered
                        );
                    }
                }
            }
        }
    }
    println!(
        "worst: max {} LSB, {} pixels > 1 LSB, {} coverage mismatches",
        worst.max_lsb, worst.over_1, worst.coverage_mismatch
    );
    assert!(
        failures.is_empty(),
        "{} combinations over the bounds (images in {}):\n{}",
        failures.len(),
        output_dir().display(),
        failures.join("\n")
    );
}

/// The corrected set's light loop: three lights of both kinds and colours, every shading
/// and reflection model, on the textured sphere.
#[test]
fn several_lights_match_gl() {
    let lights = "[[light]]\ntype = \"point\"\nposition = [2.0, 2.0, 2.0]\n\
                  ambient = [0.05, 0.05, 0.05]\ndiffuse = [0.8, 0.5, 0.3]\n\
                  [[light]]\ntype = \"directional\"\ndirection = [1.0, -0.5, -1.0]\n\
                  ambient = [0.0, 0.0, 0.05]\ndiffuse = [0.2, 0.4, 0.9]\nspecular = [0.5, 0.5, 1.0]\n\
                  [[light]]\ntype = \"point\"\nposition = [-1.5, -1.0, 1.5]\n\
                  ambient = [0.0, 0.0, 0.0]\ndiffuse = [0.3, 0.8, 0.3]\n";
    let sphere = MODELS
        .iter()
        .find(|(name, _)| *name == "sphere")
        .map(|(_, toml)| *toml)
        .expect("the sphere model");
    let mut gl = renderer();
    let mut failures = Vec::new();
    for (shading, method) in SHADINGS {
        let mut loaded = load(&scene_toml(sphere, lights, ShaderSet::Corrected, shading));
        for reflection in [ReflectionModel::Phong, ReflectionModel::BlinnPhong] {
            loaded.scene.render.reflection = reflection;
            loaded.scene.render.flat_method = method;
            let mut name = format!("sphere-3-lights-{shading}");
            if shading == ShadingModel::Flat {
                name += &format!("-{method}");
            }
            name += &format!("-{reflection}");
            let actual = gl.render(&loaded).expect("GL render");
            let linear = reference::render_linear(&loaded).expect("reference render");
            check_pair(&name, &actual, &linear, &mut failures);
        }
    }
    assert!(
        failures.is_empty(),
        "over the bounds:\n{}",
        failures.join("\n")
    );
}

/// Edges through pixel centres: a plane of 2x2 quads whose every vertex projects exactly
/// onto a pixel centre (to far below the 1/256 pixel snapping grid), so its horizontal,
/// vertical and diagonal edges all pass through pixel centres, drawn flat-shaded with a
/// different colour per triangle, in both windings. GL and the reference must agree on
/// every pixel's triangle: this pins down the fill rule. Measured on llvmpipe (Mesa
/// 22.3.6): left and *bottom* edges are in, in GL's y-up window coordinates (the top-left
/// rule of the image as stored, row 0 at the top); with left and top edges in, the plane's
/// top and bottom rows and every centre on its middle horizontal edge differ (256
/// coverage mismatches, 128 pixels off by up to 101 LSB).
#[test]
fn fill_rule_matches_gl() {
    // Camera at distance 3, fovy 45: one world unit at the plane is
    // (SIZE / 2) / (3 tan 22.5 deg) pixels. Scale the plane so that its grid lines are 64
    // pixels apart, and shift it half a pixel so that they lie on pixel centres.
    let px_per_unit = f64::from(SIZE) / 2.0 / (3.0 * 22.5f64.to_radians().tan());
    let scale = 64.0 / px_per_unit;
    let shift = 0.5 / px_per_unit;
    let mut gl = renderer();
    for mirror in [1.0, -1.0] {
        let toml = format!(
            "[output]\nwidth = {SIZE}\nheight = {SIZE}\nbackground = [1.0, 0.0, 1.0]\n\
             [render]\nshading = \"flat\"\n\
             [[light]]\ntype = \"point\"\nposition = [0.4, 0.7, 0.6]\nambient = [0.05, 0.05, 0.05]\n\
             [[object]]\nprimitive = \"plane\"\nsegments = 2\nrotate_deg = [90.0, 0.0, 0.0]\n\
             translate = [{shift}, {shift}, 0.0]\nscale = [{}, 1.0, {scale}]\n\
             [object.material]\nspecular = [0.0, 0.0, 0.0]\n",
            mirror * scale
        );
        let loaded = load(&toml);
        let actual = gl.render(&loaded).expect("GL render");
        let linear = reference::render_linear(&loaded).expect("reference render");
        let (stats, diff) = compare(&actual, &linear);
        println!("fill rule, mirror {mirror}: {stats}");
        // The plane spans pixel centres 64.5 ..= 192.5 on both axes: the left and bottom
        // sides are in (y up), the right and top sides out.
        assert_eq!(linear.covered_count(), 128 * 128);
        if stats.coverage_mismatch != 0 || stats.max_lsb > 1 {
            write_images(
                &format!("fill-rule-mirror{mirror}"),
                &actual,
                &linear.to_rgba8(),
                &diff,
            );
            panic!("fill rule differs from GL (mirror {mirror}): {stats}");
        }
    }
}

// ------------------------------------------------------------------ back-face culling ---

/// One object each, its camera, and whether the default skips cull its back faces:
/// closed primitives and the bundled bunny (whose mesh is checked) are culled; a plane is
/// open; a mirrored model turns the winding around; a sphere the near plane cuts, or seen
/// from inside, shows its inside.
const CULLING: [(&str, &str, bool); 8] = [
    (
        "sphere",
        "[[object]]\nprimitive = \"sphere\"\nsegments = 32\nrings = 16\nrotate_deg = [20.0, 30.0, 0.0]\n",
        true,
    ),
    (
        "cube",
        "[[object]]\nprimitive = \"cube\"\nrotate_deg = [25.0, -35.0, 0.0]\nscale = [0.8, 0.8, 0.8]\n",
        true,
    ),
    (
        "torus",
        "[[object]]\nprimitive = \"torus\"\nrotate_deg = [60.0, 20.0, 0.0]\n",
        true,
    ),
    (
        "bunny",
        "[camera]\neye = [0.0, 0.4, 3.2]\n[[object]]\nprimitive = \"bunny\"\nrotate_deg = [0.0, -25.0, 0.0]\n",
        true,
    ),
    (
        "plane",
        "[camera]\neye = [0.0, 1.5, 2.5]\n[[object]]\nprimitive = \"plane\"\nsegments = 4\nscale = [1.5, 1.0, 1.5]\n",
        false,
    ),
    (
        "mirrored-sphere",
        "[[object]]\nprimitive = \"sphere\"\nsegments = 32\nrings = 16\nscale = [-1.0, 1.0, 1.0]\n",
        false,
    ),
    (
        "sphere-cut-by-near",
        "[camera]\neye = [0.3, 0.2, 1.02]\n[[object]]\nprimitive = \"sphere\"\nsegments = 32\nrings = 16\n",
        false,
    ),
    (
        "inside-sphere",
        "[camera]\neye = [0.0, 0.0, 0.3]\ntarget = [0.2, 0.0, -1.0]\n[[object]]\nprimitive = \"sphere\"\nsegments = 32\nrings = 16\n",
        false,
    ),
];

/// GL (through an upload, to read its culling decision) and the reference with the same
/// skips: the GL image and its number of objects drawn with back faces culled.
fn gl_with(gl: &mut Renderer, loaded: &LoadedScene, skips: Skips) -> (RgbaImage, usize) {
    gl.set_skips(skips);
    let gpu = gl.upload(loaded, ColorFormat::Rgba8).expect("GL upload");
    gl.draw(&gpu).expect("GL draw");
    let image = gpu
        .framebuffer()
        .unwrap()
        .read_rgba8()
        .expect("GL readback");
    gl.set_skips(Skips::default());
    (image, gpu.culled_count())
}

/// With the default skips, GL and the reference take the same culling decision per object
/// ([`crate::scene::skip::culls_back_faces`]) and agree within the accuracy bound; with
/// none, neither culls and they agree as well.
#[test]
fn culling_decision_and_image_match_gl() {
    let mut gl = renderer();
    let light = LIGHTS[0].1;
    let mut failures = Vec::new();
    for (name, object, culled) in CULLING {
        for shading in [ShadingModel::Flat, ShadingModel::Phong] {
            let loaded = load(&scene_toml(object, light, ShaderSet::Corrected, shading));
            for (skips_name, skips, expect) in [
                ("default", Skips::default(), culled),
                ("none", Skips::NONE, false),
            ] {
                let name = format!("culling-{name}-{shading}-{skips_name}");
                assert_eq!(
                    reference::culled_objects(&loaded, &skips),
                    [expect],
                    "{name}: the reference's decision"
                );
                let (actual, gl_culled) = gl_with(&mut gl, &loaded, skips);
                assert_eq!(gl_culled, usize::from(expect), "{name}: GL's decision");
                let linear = reference::render_linear_with(&loaded, &skips)
                    .unwrap_or_else(|e| panic!("{name}: reference: {e}"));
                let stats = check_pair(&name, &actual, &linear, &mut failures);
                assert!(stats.covered > 2000, "{name}: covers {}", stats.covered);
            }
        }
    }
    assert!(
        failures.is_empty(),
        "over the bounds:\n{}",
        failures.join("\n")
    );
    // `render_linear` is the renderer's default skips.
    let loaded = load(&scene_toml(
        CULLING[0].1,
        light,
        ShaderSet::Corrected,
        ShadingModel::Phong,
    ));
    assert_eq!(
        reference::render_linear(&loaded).unwrap(),
        reference::render_linear_with(&loaded, &gl.skips()).unwrap()
    );
}

/// The reference really culls: a cube wound inside out (every triangle clockwise seen from
/// outside) is closed, so the default skips cull what faces the camera and both backends
/// show the far faces' insides instead; with no skips both show the near faces. The two
/// reference images differ on a large part of the cube (measured: 42% of its pixels by
/// more than 2 LSB), and GL matches each.
#[test]
fn reference_culls_what_gl_culls() {
    let mut gl = renderer();
    let toml = scene_toml(
        CULLING[1].1,
        LIGHTS[0].1,
        ShaderSet::Corrected,
        ShadingModel::Phong,
    );
    let mut loaded = load(&toml);
    let mut mesh = (*loaded.objects[0].mesh).clone();
    for t in mesh.indices.chunks_exact_mut(3) {
        t.swap(1, 2);
    }
    assert!(
        crate::scene::skip::is_closed(&mesh),
        "inside out, still closed"
    );
    loaded.objects[0].mesh = std::sync::Arc::new(mesh);

    let culled = reference::render_linear_with(&loaded, &Skips::default()).unwrap();
    let both = reference::render_linear_with(&loaded, &Skips::NONE).unwrap();
    assert_eq!(culled.covered_count(), both.covered_count(), "same outline");
    let changed = culled
        .to_rgba8()
        .pixels()
        .zip(both.to_rgba8().pixels())
        .filter(|(a, b)| (0..3).any(|c| a[c].abs_diff(b[c]) > 2))
        .count();
    println!(
        "inside-out cube: culling changes {changed} of {} covered pixels",
        culled.covered_count()
    );
    assert!(
        changed * 4 > culled.covered_count(),
        "culling changes only {changed} of {} pixels",
        culled.covered_count()
    );
    for (skips_name, skips, linear, expect) in [
        ("default", Skips::default(), &culled, 1),
        ("none", Skips::NONE, &both, 0),
    ] {
        let (actual, gl_culled) = gl_with(&mut gl, &loaded, skips);
        assert_eq!(gl_culled, expect, "{skips_name}: GL's decision");
        let (stats, diff) = compare(&actual, linear);
        println!("  inside-out-cube-{skips_name:45} {stats}");
        if !stats.passes() {
            let name = format!("inside-out-cube-{skips_name}");
            write_images(&name, &actual, &linear.to_rgba8(), &diff);
            panic!("{name}: {stats}");
        }
    }
}

#[test]
fn exact_depth_ties_go_to_the_object_drawn_first_in_gls_order() {
    // Two objects share the same two triangles (bit-identical depths); the second also has
    // a triangle behind the camera (clipped away) that pulls its bounding sphere's centre
    // towards the eye. With front_to_back, GL draws it first and it wins every tie (LESS);
    // in scene order the first object wins. The reference must draw in GL's order.
    let toml = format!(
        "[output]\nwidth = {SIZE}\nheight = {SIZE}\nbackground = [1.0, 0.0, 1.0]\n\
         [render]\nshading = \"gouraud\"\n{}",
        common::TIED_PLANES
    );
    let mut loaded = load(&toml);
    common::pull_towards_the_eye(&mut loaded, 1);

    let mut gl = renderer();
    // Lit: the diffuse channel near 255, the others at the ambient 51 (the background is
    // magenta).
    let lit = |img: &RgbaImage, c: usize| {
        img.pixels()
            .filter(|p| p[c] > 200 && (0..3).all(|k| k == c || p[k] < 100))
            .count()
    };
    let green = |img: &RgbaImage| lit(img, 1);
    let red = |img: &RgbaImage| lit(img, 0);
    let mut failures = Vec::new();
    for (name, skips, winner_is_green) in [
        ("front-to-back", Skips::default(), true),
        ("scene-order", Skips::NONE, false),
    ] {
        let (actual, _) = gl_with(&mut gl, &loaded, skips);
        let linear = reference::render_linear_with(&loaded, &skips).expect("reference");
        let ours = linear.to_rgba8();
        for (who, img) in [("GL", &actual), ("reference", &ours)] {
            let (g, r) = (green(img), red(img));
            let won = if winner_is_green { g } else { r };
            assert!(
                won > 1000 && g.min(r) == 0,
                "{name}, {who}: {g} green and {r} red pixels"
            );
        }
        check_pair(
            &format!("depth-ties-{name}"),
            &actual,
            &linear,
            &mut failures,
        );
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
