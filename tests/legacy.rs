//! The fixed-function pipeline two ways: OpenGL's own (the legacy backend, on a
//! compatibility-profile context) and the `fixed-function` shader set (GLSL 3.30 on the
//! core-profile context). They must agree; the tutorial and corrected sets must show each
//! documented difference from them; what the pipeline refuses must be refused clearly.
//!
//! Failure images (both renders and the difference map) go to
//! `target/test-output/legacy/`.

mod common;

use std::path::{Path, PathBuf};

use blinn_phong::Error;
use blinn_phong::backend::legacy::LegacyRenderer;
use blinn_phong::backend::{Backend, Backends};
use blinn_phong::gl::DeviceSelector;
use blinn_phong::lab::compare::{CompareOptions, Metrics, compare, difference_map};
use blinn_phong::pipeline::Variant;
use blinn_phong::scene::Scene;
use blinn_phong::scene::lighting::{ShaderSet, ShadingModel};
use blinn_phong::scene::load::LoadedScene;
use common::legacy;
use image::RgbaImage;

/// A background no lit pixel of these scenes produces, so that coverage is exact.
const BACKGROUND: [u8; 3] = [5, 79, 18];
const OUTPUT: &str = "[output]\nwidth = 256\nheight = 256\nbackground = [0.0196078431, 0.3098039216, 0.0705882353]\n";

/// The parity bounds of issue 4: at least 99.9% of covered pixels within 1 LSB, none beyond
/// 2 LSB, coverage identical. Both sides run on the same driver, so anything larger is a
/// difference in the equations, not in rounding.
const MAX_SHARE_OVER_1: f64 = 0.001;
const MAX_LSB: u8 = 2;

fn device() -> DeviceSelector {
    DeviceSelector::from_flag_or_env(None)
}

fn load(toml: &str) -> LoadedScene {
    LoadedScene::load(common::scene(toml)).unwrap_or_else(|e| panic!("loading: {e}\n{toml}"))
}

/// `scene` with `render.shaders` replaced (validated as the CLI's `--shaders` does).
fn with_set(scene: &LoadedScene, set: ShaderSet) -> LoadedScene {
    let mut s = scene.scene.clone();
    s.render.shaders = set;
    s.validate()
        .unwrap_or_else(|e| panic!("switching to the {set} set: {e}"));
    LoadedScene {
        scene: s,
        objects: scene.objects.clone(),
    }
}

/// `scene` with a change made after validation (as a caller of the library can).
fn changed(scene: &LoadedScene, change: impl FnOnce(&mut Scene)) -> LoadedScene {
    let mut s = scene.scene.clone();
    change(&mut s);
    LoadedScene {
        scene: s,
        objects: scene.objects.clone(),
    }
}

/// An example scene of `assets/scenes/`.
fn asset(name: &str) -> LoadedScene {
    let path = Path::new(common::ROOT).join("assets/scenes").join(name);
    let scene = Scene::load(&path).unwrap_or_else(|e| panic!("{name}: {e}"));
    LoadedScene::load(scene).unwrap_or_else(|e| panic!("{name}: {e}"))
}

/// The asset scenes' background, as stored.
const ASSET_BACKGROUND: [u8; 3] = [5, 79, 18];

fn metrics(a: &RgbaImage, b: &RgbaImage) -> Metrics {
    let opts = CompareOptions {
        background: Some(BACKGROUND),
        mask: None,
    };
    compare(a, b, &opts).expect("same size")
}

fn out_dir() -> PathBuf {
    let dir = Path::new(common::ROOT).join("target/test-output/legacy");
    std::fs::create_dir_all(&dir).expect("creating target/test-output/legacy");
    dir
}

/// Saves both images and their difference map under `target/test-output/legacy/`.
fn save(name: &str, a: &RgbaImage, b: &RgbaImage) -> PathBuf {
    let dir = out_dir();
    let opts = CompareOptions {
        background: Some(BACKGROUND),
        mask: None,
    };
    a.save(dir.join(format!("{name}-legacy.png")))
        .expect("saving");
    b.save(dir.join(format!("{name}-actual.png")))
        .expect("saving");
    difference_map(a, b, &opts)
        .save(dir.join(format!("{name}-difference.png")))
        .expect("saving");
    dir
}

// ------------------------------------------------------------------ the scenes ---

const SPHERE: &str = "[[object]]\nprimitive = \"sphere\"\nsegments = 32\nrings = 16\n\
    [object.material]\nambient = [0.3, 0.3, 0.3]\ndiffuse = [0.8, 0.5, 0.3]\n\
    specular = [0.7, 0.7, 0.7]\nshininess = 32.0\n";

const TORUS: &str = "[[object]]\nprimitive = \"torus\"\nsegments = 48\nrings = 24\n\
    rotate_deg = [60.0, 20.0, 0.0]\n[object.material]\nambient = [0.4, 0.4, 0.4]\n\
    diffuse = [0.3, 0.6, 0.8]\nspecular = [0.9, 0.9, 0.9]\nshininess = 64.0\n";

const BUNNY: &str = "[[object]]\nprimitive = \"bunny\"\nscale = [1.0, 1.0, 1.0]\n\
    [object.material]\nambient = [0.5, 0.5, 0.5]\ndiffuse = [0.75, 0.7, 0.65]\n\
    specular = [0.6, 0.6, 0.6]\nshininess = 48.0\n";

/// A checker plane tilted towards the camera, with a highlight on it.
const CHECKER: &str = "[camera]\neye = [0.0, 1.7, 2.5]\ntarget = [0.0, -0.3, 0.0]\n\
    [[light]]\nposition = [0.2, 1.2, 0.5]\nambient = [0.1, 0.1, 0.1]\ndiffuse = [0.7, 0.7, 0.7]\n\
    [[object]]\nprimitive = \"plane\"\nsegments = 8\n[object.material]\n\
    specular = [0.8, 0.8, 0.8]\nshininess = 16.0\ntexture = \"assets/textures/checker.png\"\n";

/// Two planes seen from above: the left one shows its front, the right one (turned over)
/// its back, which has its own material.
const TWO_PLANES: &str = "[camera]\neye = [0.0, 2.5, 2.5]\ntarget = [0.0, 0.0, 0.0]\n\
    [[object]]\nprimitive = \"plane\"\nsegments = 6\ntranslate = [-1.05, 0.0, 0.0]\n\
    [object.material]\ndiffuse = [0.8, 0.6, 0.2]\nspecular = [0.8, 0.8, 0.8]\nshininess = 24.0\n\
    [object.material.back]\ndiffuse = [0.2, 0.5, 0.9]\nambient = [0.1, 0.2, 0.3]\nshininess = 8.0\n\
    [[object]]\nprimitive = \"plane\"\nsegments = 6\ntranslate = [1.05, 0.0, 0.0]\n\
    rotate_deg = [180.0, 0.0, 0.0]\n\
    [object.material]\ndiffuse = [0.8, 0.6, 0.2]\nspecular = [0.8, 0.8, 0.8]\nshininess = 24.0\n\
    [object.material.back]\ndiffuse = [0.2, 0.5, 0.9]\nambient = [0.1, 0.2, 0.3]\nshininess = 8.0\n";

const POINT: &str = "[[light]]\nposition = [2.0, 2.0, 2.0]\nambient = [0.1, 0.1, 0.1]\n";
const DIRECTIONAL: &str = "[[light]]\ntype = \"directional\"\ndirection = [-1.0, -0.6, -0.8]\n\
    ambient = [0.1, 0.1, 0.1]\n";
const SPOT: &str = "[[light]]\nposition = [1.0, 1.5, 2.5]\nambient = [0.1, 0.1, 0.1]\n\
    spot_direction = [-0.45, -0.5, -1.0]\nspot_cutoff_deg = 22.0\nspot_exponent = 6.0\n";
const ATTENUATED: &str = "[[light]]\nposition = [1.5, 1.0, 1.5]\nambient = [0.2, 0.2, 0.2]\n\
    attenuation = [0.3, 0.4, 0.15]\n";

/// Eight lights of all three kinds, dim enough not to saturate everywhere.
fn eight_lights() -> String {
    let mut s = String::new();
    for i in 0..8 {
        let a = i as f32 * std::f32::consts::TAU / 8.0;
        let (x, y) = (2.5 * a.cos(), 2.5 * a.sin());
        let c = [0.2 + 0.03 * i as f32, 0.15, 0.3 - 0.03 * i as f32];
        let colours = format!(
            "ambient = [0.02, 0.02, 0.02]\ndiffuse = [{}, {}, {}]\nspecular = [0.3, 0.3, 0.3]\n",
            c[0], c[1], c[2]
        );
        s += &match i % 3 {
            0 => format!("[[light]]\nposition = [{x}, {y}, 2.0]\n{colours}"),
            1 => format!(
                "[[light]]\ntype = \"directional\"\ndirection = [{}, {}, -1.0]\n{colours}",
                -x, -y
            ),
            _ => format!(
                "[[light]]\nposition = [{x}, {y}, 2.0]\n{colours}spot_direction = [{}, {}, -2.0]\n\
                 spot_cutoff_deg = 30.0\nspot_exponent = 2.0\nattenuation = [1.0, 0.1, 0.0]\n",
                -x, -y
            ),
        };
    }
    s
}

/// One configuration of the parity matrix: a name and the scene text (without
/// `[output]` and `[render]`), plus the shading model.
struct Config {
    name: &'static str,
    shading: &'static str,
    toml: String,
}

fn config(name: &'static str, shading: &'static str, parts: &[&str]) -> Config {
    Config {
        name,
        shading,
        toml: parts.concat(),
    }
}

/// Every feature on and off, the three light kinds, flat and smooth, textured and not,
/// one to eight lights.
fn matrix() -> Vec<Config> {
    let eight = eight_lights();
    vec![
        config("point-gouraud", "gouraud", &[POINT, SPHERE]),
        config("point-flat", "flat", &[POINT, SPHERE]),
        config("directional-gouraud", "gouraud", &[DIRECTIONAL, SPHERE]),
        config("directional-flat", "flat", &[DIRECTIONAL, SPHERE]),
        config("spot-gouraud", "gouraud", &[SPOT, SPHERE]),
        config("spot-flat", "flat", &[SPOT, SPHERE]),
        config("attenuation-gouraud", "gouraud", &[ATTENUATED, TORUS]),
        config(
            "local-viewer-gouraud",
            "gouraud",
            &["[lighting]\nlocal_viewer = true\n", POINT, SPHERE],
        ),
        config(
            "local-viewer-flat",
            "flat",
            &["[lighting]\nlocal_viewer = true\n", DIRECTIONAL, TORUS],
        ),
        config(
            "infinite-viewer-explicit",
            "gouraud",
            &["[lighting]\nlocal_viewer = false\n", POINT, TORUS],
        ),
        config(
            "two-sided-gouraud",
            "gouraud",
            &["[lighting]\ntwo_sided = true\n", POINT, TWO_PLANES],
        ),
        config(
            "two-sided-flat",
            "flat",
            &[
                "[lighting]\ntwo_sided = true\nlocal_viewer = true\n",
                SPOT,
                TWO_PLANES,
            ],
        ),
        config("one-sided-back-faces", "gouraud", &[POINT, TWO_PLANES]),
        config("single-colour-texture", "gouraud", &[CHECKER]),
        config(
            "separate-specular-texture",
            "gouraud",
            &["[lighting]\nseparate_specular = true\n", CHECKER],
        ),
        config(
            "separate-specular-untextured",
            "gouraud",
            &["[lighting]\nseparate_specular = true\n", POINT, TORUS],
        ),
        config(
            "texture-flat",
            "flat",
            &["[lighting]\nseparate_specular = true\n", SPOT, CHECKER],
        ),
        config(
            "crate-mtl-texture",
            "gouraud",
            &[
                "[camera]\neye = [0.0, 1.2, 6.0]\nfovy_deg = 40.0\n",
                POINT,
                "[[object]]\nmesh = \"assets/models/crate.obj\"\nrotate_deg = [30.0, -40.0, 0.0]\n",
            ],
        ),
        config("eight-lights-gouraud", "gouraud", &[&eight, TORUS]),
        config("eight-lights-flat", "flat", &[&eight, SPHERE]),
        config(
            "emission-global-ambient",
            "gouraud",
            &[
                "[lighting]\nglobal_ambient = [0.3, 0.1, 0.05]\n",
                POINT,
                &SPHERE.replace(
                    "shininess = 32.0",
                    "shininess = 32.0\nemission = [0.1, 0.05, 0.2]",
                ),
            ],
        ),
        config(
            "no-global-ambient",
            "gouraud",
            &[
                "[lighting]\nglobal_ambient = [0.0, 0.0, 0.0]\n",
                DIRECTIONAL,
                BUNNY,
            ],
        ),
        config(
            "normalize-nonuniform-scale",
            "gouraud",
            &[
                "[lighting]\nnormals = \"normalize\"\n",
                POINT,
                &SPHERE.replace("rings = 16\n", "rings = 16\nscale = [1.2, 0.7, 0.9]\n"),
            ],
        ),
        config(
            "rescale-uniform-scale",
            "gouraud",
            &[
                "[lighting]\nnormals = \"rescale\"\n",
                POINT,
                &SPHERE.replace("rings = 16\n", "rings = 16\nscale = [0.7, 0.7, 0.7]\n"),
            ],
        ),
        config(
            "unnormalized-scale",
            "gouraud",
            &[
                POINT,
                &SPHERE.replace("rings = 16\n", "rings = 16\nscale = [0.8, 0.8, 0.8]\n"),
            ],
        ),
        config(
            "shininess-zero",
            "gouraud",
            &[
                DIRECTIONAL,
                &SPHERE.replace("shininess = 32.0", "shininess = 0.0"),
            ],
        ),
        config(
            "shininess-zero-back-faces",
            "gouraud",
            &[
                "[camera]\neye = [0.0, 2.5, 2.5]\n[[light]]\nposition = [3.0, -0.4, 0.3]\n",
                "[[object]]\nprimitive = \"plane\"\nsegments = 8\nrotate_deg = [180.0, 0.0, 0.0]\n\
               [object.material]\nspecular = [0.5, 0.5, 0.5]\nshininess = 0.0\n",
            ],
        ),
        config(
            "bunny-three-lights",
            "gouraud",
            &[POINT, DIRECTIONAL, SPOT, BUNNY],
        ),
        config("bunny-flat", "flat", &[ATTENUATED, BUNNY]),
        config(
            "saturated-per-vertex-clamp",
            "gouraud",
            &[
                "[[light]]\nposition = [2.0, 2.0, 2.0]\ndiffuse = [2.5, 2.5, 2.5]\nspecular = [2.0, 2.0, 2.0]\n",
                &SPHERE.replace("segments = 32\nrings = 16", "segments = 12\nrings = 6"),
            ],
        ),
        config(
            "everything-at-once",
            "gouraud",
            &[
                "[lighting]\ntwo_sided = true\nlocal_viewer = true\nseparate_specular = true\n\
               global_ambient = [0.1, 0.1, 0.1]\nnormals = \"normalize\"\n",
                SPOT,
                ATTENUATED,
                DIRECTIONAL,
                TWO_PLANES,
            ],
        ),
    ]
}

fn scene_text(c: &Config) -> String {
    format!(
        "{OUTPUT}[render]\nshaders = \"fixed-function\"\nshading = \"{}\"\n{}",
        c.shading, c.toml
    )
}

/// Whether `m` is within the parity bounds (and the comparison is not vacuous).
fn within_bounds(m: &Metrics) -> bool {
    m.compared_pixels > 4000
        && m.coverage_mismatches == 0
        && m.max_abs_lsb <= MAX_LSB
        && m.share_over_1_lsb <= MAX_SHARE_OVER_1
}

/// The share of compared pixels with any channel differing at all (for the report).
fn share_differing(a: &RgbaImage, b: &RgbaImage) -> f64 {
    let bg = |p: &image::Rgba<u8>| [p[0], p[1], p[2]] == BACKGROUND;
    let (mut n, mut d) = (0usize, 0usize);
    for (pa, pb) in a.pixels().zip(b.pixels()) {
        if !bg(pa) && !bg(pb) {
            n += 1;
            d += usize::from(pa.0[..3] != pb.0[..3]);
        }
    }
    d as f64 / n.max(1) as f64
}

fn row(m: &Metrics, differing: f64) -> String {
    format!(
        "max {} LSB, >0 {:.3}%, >1 {:.4}%, coverage {}",
        m.max_abs_lsb,
        100.0 * differing,
        100.0 * m.share_over_1_lsb,
        m.coverage_mismatches
    )
}

/// The matrix, three ways: OpenGL's fixed-function pipeline (the legacy backend), the
/// fixed-function shader set on OpenGL, and the same set on the f64 reference renderer.
#[test]
fn fixed_function_set_matches_the_legacy_pipeline_and_the_reference() {
    let legacy = legacy();
    let mut gl = common::renderer();
    let configs = matrix();
    assert!(configs.len() >= 20);
    let mut report = Vec::new();
    let mut failures = Vec::new();
    for c in &configs {
        let scene = load(&scene_text(c));
        let want = legacy
            .render(&scene)
            .unwrap_or_else(|e| panic!("{}: legacy backend: {e}", c.name));
        let got = gl
            .render(&scene)
            .unwrap_or_else(|e| panic!("{}: fixed-function set: {e}", c.name));
        let reference = blinn_phong::backend::reference::render(&scene)
            .unwrap_or_else(|e| panic!("{}: reference: {e}", c.name));
        let pairs = [
            ("gl-vs-legacy", &want, &got),
            ("reference-vs-legacy", &want, &reference),
            ("reference-vs-gl", &got, &reference),
        ];
        let covered = metrics(&want, &got).compared_pixels;
        let mut line = format!("{:<28} covered {covered:>6}", c.name);
        for (what, a, b) in pairs {
            let m = metrics(a, b);
            line += &format!(" | {what}: {}", row(&m, share_differing(a, b)));
            if !within_bounds(&m) {
                let dir = save(&format!("{}-{what}", c.name), a, b);
                failures.push(format!(
                    "{} {what}: {m:?} (images in {})",
                    c.name,
                    dir.display()
                ));
            }
        }
        report.push(line);
    }
    eprintln!(
        "fixed-function set (GL and reference) vs legacy backend, 256x256:\n{}",
        report.join("\n")
    );
    assert!(
        failures.is_empty(),
        "parity failed:\n{}",
        failures.join("\n")
    );
}

// ------------------------------------------------- the differences, scene by scene ---

fn metrics_on(a: &RgbaImage, b: &RgbaImage, background: [u8; 3]) -> Metrics {
    let opts = CompareOptions {
        background: Some(background),
        mask: None,
    };
    compare(a, b, &opts).expect("same size")
}

/// The centroid of the pixels within 3 of the image's brightest (summed RGB): the highlight.
fn highlight(image: &RgbaImage) -> (f64, f64) {
    let sum = |p: &image::Rgba<u8>| u32::from(p[0]) + u32::from(p[1]) + u32::from(p[2]);
    let peak = image.pixels().map(sum).max().unwrap_or(0);
    let (mut x, mut y, mut n) = (0.0, 0.0, 0.0);
    for (px, py, p) in image.enumerate_pixels() {
        if sum(p) + 3 >= peak {
            x += f64::from(px);
            y += f64::from(py);
            n += 1.0;
        }
    }
    (x / n, y / n)
}

fn total(image: &RgbaImage) -> u64 {
    image
        .pixels()
        .map(|p| u64::from(p[0]) + u64::from(p[1]) + u64::from(p[2]))
        .sum()
}

fn assert_within(what: &str, a: &RgbaImage, b: &RgbaImage) {
    let m = metrics_on(a, b, ASSET_BACKGROUND);
    if !(m.coverage_mismatches == 0
        && m.max_abs_lsb <= MAX_LSB
        && m.share_over_1_lsb <= MAX_SHARE_OVER_1)
    {
        let dir = save(what, a, b);
        panic!(
            "{what}: expected agreement, got {m:?} (images in {})",
            dir.display()
        );
    }
}

#[test]
fn with_a_local_viewer_eye_space_and_world_space_give_the_same_image() {
    let legacy = legacy();
    let mut gl = common::renderer();
    let scene = asset("fixed-function-eye-space.toml");
    let want = legacy.render(&scene).unwrap();
    for set in [ShaderSet::Corrected, ShaderSet::Tutorial] {
        let got = gl.render(&with_set(&scene, set)).unwrap();
        assert_within(&format!("eye-space-{set}"), &want, &got);
    }
}

#[test]
fn the_infinite_viewer_moves_the_highlight() {
    let legacy = legacy();
    let mut gl = common::renderer();
    let scene = asset("fixed-function-infinite-viewer.toml");
    let infinite = legacy.render(&scene).unwrap();
    let local_scene = changed(&scene, |s| s.lighting.local_viewer = Some(true));
    let local = legacy.render(&local_scene).unwrap();
    let corrected = gl.render(&with_set(&scene, ShaderSet::Corrected)).unwrap();
    let (hi, hl, hc) = (
        highlight(&infinite),
        highlight(&local),
        highlight(&corrected),
    );
    let dist = |a: (f64, f64), b: (f64, f64)| ((a.0 - b.0).powi(2) + (a.1 - b.1).powi(2)).sqrt();
    eprintln!("highlight: infinite viewer {hi:?}, local viewer {hl:?}, corrected set {hc:?}");
    assert!(
        dist(hi, hl) > 4.0,
        "the highlight should move: {hi:?} vs {hl:?}"
    );
    assert!(
        dist(hl, hc) < 1.0,
        "local viewer and corrected set: {hl:?} vs {hc:?}"
    );
    assert_within("infinite-viewer-local", &local, &corrected);
    let m = metrics_on(&infinite, &corrected, ASSET_BACKGROUND);
    assert!(m.max_abs_lsb > 50, "{m:?}");
}

#[test]
fn the_texture_multiplies_the_specular_term_unless_it_is_separate() {
    let legacy = legacy();
    let mut gl = common::renderer();
    let scene = asset("fixed-function-texture-specular.toml");
    let single = legacy.render(&scene).unwrap();
    let separate_scene = changed(&scene, |s| s.lighting.separate_specular = Some(true));
    let separate = legacy.render(&separate_scene).unwrap();
    let corrected = gl.render(&with_set(&scene, ShaderSet::Corrected)).unwrap();
    let tutorial = gl.render(&with_set(&scene, ShaderSet::Tutorial)).unwrap();
    // The corrected set adds the highlight after texturing: brighter on the dark cells.
    let m = metrics_on(&single, &corrected, ASSET_BACKGROUND);
    assert!(
        m.max_abs_lsb > 60 && total(&corrected) > total(&single),
        "{m:?}"
    );
    assert_within("texture-separate-corrected", &separate, &corrected);
    // The tutorial set textures the highlight too: nearer the pipeline's default than the
    // corrected set is (its remaining difference is the per-vertex clamp).
    let t = metrics_on(&single, &tutorial, ASSET_BACKGROUND);
    assert!(t.rmse_lsb < m.rmse_lsb, "tutorial {t:?}, corrected {m:?}");
}

#[test]
fn colours_are_clamped_per_vertex_before_interpolation() {
    let legacy = legacy();
    let mut gl = common::renderer();
    let scene = asset("fixed-function-vertex-clamp.toml");
    let clamped = legacy.render(&scene).unwrap();
    let corrected = gl.render(&with_set(&scene, ShaderSet::Corrected)).unwrap();
    let m = metrics_on(&clamped, &corrected, ASSET_BACKGROUND);
    assert!(m.max_abs_lsb > 20, "{m:?}");
    assert!(
        total(&corrected) > total(&clamped),
        "interpolating unclamped values is brighter"
    );
    // Below saturation the clamp does nothing.
    let dim = changed(&scene, |s| {
        for l in &mut s.lights {
            if !l.is_directional() {
                l.diffuse = l.diffuse.map(|c| c * 0.4);
                l.specular = l.specular.map(|c| c * 0.4);
            }
        }
    });
    let a = legacy.render(&dim).unwrap();
    let b = gl.render(&with_set(&dim, ShaderSet::Corrected)).unwrap();
    assert_within("vertex-clamp-dim", &a, &b);
}

#[test]
fn flat_shading_takes_the_provoking_vertex_colour_not_the_face_normal() {
    let legacy = legacy();
    let mut gl = common::renderer();
    let scene = asset("fixed-function-flat.toml");
    let want = legacy.render(&scene).unwrap();
    assert_within("flat-fixed-function", &want, &gl.render(&scene).unwrap());
    let corrected = gl.render(&with_set(&scene, ShaderSet::Corrected)).unwrap();
    let m = metrics_on(&want, &corrected, ASSET_BACKGROUND);
    assert!(m.max_abs_lsb > 20 && m.share_over_1_lsb > 0.5, "{m:?}");
    // The same scene smooth: the provoking vertex is one of the triangle's three colours.
    let smooth = changed(&scene, |s| s.render.shading = ShadingModel::Gouraud);
    let g = metrics_on(&want, &legacy.render(&smooth).unwrap(), ASSET_BACKGROUND);
    assert!(g.max_abs_lsb > 5, "{g:?}");
}

#[test]
fn the_global_ambient_defaults_to_opengls_0_2() {
    let legacy = legacy();
    let mut gl = common::renderer();
    let scene = asset("fixed-function-eye-space.toml");
    assert_eq!(scene.scene.lighting.global_ambient, Some([0.0; 3]));
    let none = legacy.render(&scene).unwrap();
    let default = changed(&scene, |s| s.lighting.global_ambient = None);
    let with = legacy.render(&default).unwrap();
    assert_within("global-ambient-set", &with, &gl.render(&default).unwrap());
    // The torus's ambient reflectance is 0.4: 0.2 * 0.4 = 0.08, 20 LSB where nothing
    // saturates (unlit pixels: both ambient terms only).
    let diffs: Vec<i32> = none
        .pixels()
        .zip(with.pixels())
        .filter(|(a, _)| a.0[..3] != ASSET_BACKGROUND)
        .map(|(a, b)| i32::from(b[2]) - i32::from(a[2]))
        .collect();
    let darkest_gain = diffs.iter().copied().max().unwrap_or(0);
    assert!((19..=21).contains(&darkest_gain), "gain {darkest_gain}");
}

/// Mesa departs from the specification with shininess 0 under an attenuated or spot light
/// (its specular factor is (N . VP)^(N . VP)); the fixed-function set follows the
/// specification: its shininess-0 image is the pipeline's limit of a vanishing shininess.
#[test]
fn shininess_zero_is_the_limit_of_a_vanishing_exponent() {
    let legacy = legacy();
    let mut gl = common::renderer();
    let scene = asset("fixed-function-eye-space.toml");
    // The materials are resolved when the scene is loaded: change the scene, then load it.
    let with_shininess = |s: f32| {
        let mut sc = scene.scene.clone();
        for o in &mut sc.objects {
            o.material.shininess = Some(s);
        }
        sc.lights[0].spot_cutoff_deg = 60.0;
        sc.lights[0].spot_direction = [-1.0, -1.0, -1.0];
        LoadedScene::load(sc).unwrap()
    };
    let zero = with_shininess(0.0);
    let tiny = with_shininess(1e-6);
    let got = gl.render(&zero).unwrap();
    let limit = legacy.render(&tiny).unwrap();
    // Where a vertex has N . VP > 0 >= N . H (a vertex just past the silhouette, whose
    // colour reaches the visible side of its triangles) the limit of x^s is 0 and 0^0 is
    // 1: the specification's own ambiguity, a handful of pixels. Everywhere else they agree.
    let m = metrics_on(&limit, &got, ASSET_BACKGROUND);
    if !(m.coverage_mismatches == 0 && m.share_over_1_lsb <= MAX_SHARE_OVER_1) {
        let dir = save("shininess-zero-limit", &limit, &got);
        panic!("{m:?} (images in {})", dir.display());
    }
    let mesa = metrics_on(&legacy.render(&zero).unwrap(), &got, ASSET_BACKGROUND);
    eprintln!("shininess 0 under a spot light, legacy backend vs fixed-function set: {mesa:?}");
}

#[test]
fn every_fixed_function_variant_compiles_with_its_uniforms() {
    let mut gl = common::renderer();
    let variants: Vec<Variant> = Variant::all()
        .into_iter()
        .filter(|v| v.set == ShaderSet::FixedFunction)
        .collect();
    assert_eq!(variants.len(), 12);
    let mut failures = Vec::new();
    for v in &variants {
        assert!(!v.uses_geometry_shader() && !v.needs_face_normals());
        let p = match gl.program(*v) {
            Ok(p) => p,
            Err(e) => {
                failures.push(format!("{}: {e}", v.name()));
                continue;
            }
        };
        let mut want = vec![
            "u_modelViewMat",
            "u_mvpMat",
            "u_normalMat",
            "u_normalMode",
            "u_normalScale",
            "u_lightPosition",
            "u_lightHalfVector",
            "u_lightAmbientIntensity",
            "u_lightDiffuseIntensity",
            "u_lightSpecularIntensity",
            "u_lightAttenuation",
            "u_lightSpotDirection",
            "u_lightSpotExponent",
            "u_lightSpotCutoff",
            "u_lightSpotCosCutoff",
            "u_globalAmbient",
            "u_localViewer",
            "u_twoSided",
            "u_separateSpecular",
            "u_matEmission",
            "u_matAmbientReflectance",
            "u_matDiffuseReflectance",
            "u_matSpecularReflectance",
            "u_matShininess",
            "u_backMatEmission",
            "u_backMatAmbientReflectance",
            "u_backMatDiffuseReflectance",
            "u_backMatSpecularReflectance",
            "u_backMatShininess",
        ];
        if v.textured {
            want.push("u_diffuseTexture");
        }
        let missing: Vec<&str> = want.into_iter().filter(|u| !p.has_uniform(u)).collect();
        if !missing.is_empty() || (!v.textured && p.has_uniform("u_diffuseTexture")) {
            failures.push(format!(
                "{}: missing {missing:?}; active {:?}",
                v.name(),
                p.uniform_names()
            ));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn the_legacy_backend_leaves_the_core_renderer_current() {
    // The compatibility context lives on its own thread: the core renderer, created on this
    // thread before and used after it, draws the same image.
    let mut gl = common::renderer();
    let scene = load(&scene_text(&matrix()[0]));
    let before = gl.render(&scene).unwrap();
    let mut backends = Backends::new(device());
    let legacy_image = backends.render(Backend::Legacy, &scene).unwrap();
    let gl_image = backends.render(Backend::Gl, &scene).unwrap();
    let again = backends.render(Backend::Legacy, &scene).unwrap();
    let after = gl.render(&scene).unwrap();
    assert_eq!(before, after);
    assert_eq!(before, gl_image);
    assert_eq!(legacy_image, again);
    assert!(within_bounds(&metrics(&legacy_image, &gl_image)));
}

// -------------------------------------------------------------------- bad input ---

/// `Error::Invalid`'s key and message.
fn invalid(e: Error) -> (String, String) {
    match e {
        Error::Invalid { what, message } => (what, message),
        Error::Scene { message, .. } => (String::new(), message),
        other => panic!("expected a refusal naming a key, got {other:?}"),
    }
}

fn parse(toml: &str) -> Result<Scene, Error> {
    Scene::from_toml_str(toml, Path::new(common::ROOT), Path::new("<test scene>"))
}

const CUBE: &str = "[[object]]\nprimitive = \"cube\"\n";

#[test]
fn values_the_pipeline_refuses_are_refused_naming_the_limit() {
    let ff = "[render]\nshaders = \"fixed-function\"\nshading = \"gouraud\"\n";
    let cases = [
        (
            format!("{ff}{CUBE}[object.material]\nshininess = 128.5\n"),
            "object[0].material.shininess",
            "128",
        ),
        (
            format!(
                "{ff}{CUBE}[object.material]\nshininess = 64.0\n[object.material.back]\nshininess = 200.0\n"
            ),
            "object[0].material.back.shininess",
            "128",
        ),
        (
            format!("[[light]]\nspot_exponent = 129.0\n{CUBE}"),
            "light[0].spot_exponent",
            "128",
        ),
        (
            format!("[[light]]\nspot_exponent = -1.0\n{CUBE}"),
            "light[0].spot_exponent",
            "128",
        ),
        (
            format!("[[light]]\nspot_cutoff_deg = 90.5\n{CUBE}"),
            "light[0].spot_cutoff_deg",
            "180",
        ),
        (
            format!("[[light]]\nspot_cutoff_deg = -1.0\n{CUBE}"),
            "light[0].spot_cutoff_deg",
            "0..=90",
        ),
        (
            format!("[[light]]\nspot_cutoff_deg = 179.0\n{CUBE}"),
            "light[0].spot_cutoff_deg",
            "180",
        ),
        (
            format!("[[light]]\nattenuation = [0.0, 0.0, 0.0]\n{CUBE}"),
            "light[0].attenuation",
            "zero",
        ),
        (
            format!("[[light]]\nattenuation = [1.0, -0.1, 0.0]\n{CUBE}"),
            "light[0].attenuation",
            ">= 0",
        ),
        (
            format!("[[light]]\nspot_direction = [0.0, 0.0, 0.0]\n{CUBE}"),
            "light[0].spot_direction",
            "nonzero",
        ),
        (
            format!("{ff}{}{CUBE}", "[[light]]\n".repeat(9)),
            "light",
            "8",
        ),
        (
            format!("{ff}[render]\n{CUBE}")
                .replace("[render]\n[[object]]", "[[object]]")
                .replace(
                    "shading = \"gouraud\"\n",
                    "shading = \"gouraud\"\nreflection = \"phong\"\n",
                ),
            "render.reflection",
            "Blinn-Phong",
        ),
    ];
    for (text, key, limit) in cases {
        let (what, message) = invalid(parse(&text).expect_err(&text));
        assert_eq!(what, key, "{text}");
        assert!(message.contains(limit), "{key}: {message}");
    }
    for ok in [
        "spot_cutoff_deg = 180.0",
        "spot_cutoff_deg = 90.0",
        "spot_cutoff_deg = 0.0",
        "spot_exponent = 128.0",
    ] {
        parse(&format!("{ff}[[light]]\n{ok}\n{CUBE}")).unwrap_or_else(|e| panic!("{ok}: {e}"));
    }
    parse(&format!("{ff}{CUBE}[object.material]\nshininess = 128.0\n")).unwrap();
}

#[test]
fn the_legacy_backend_refuses_what_the_pipeline_cannot_draw() {
    let legacy = legacy();
    let mut gl = common::renderer();
    // A corrected-set scene the pipeline cannot take: shininess 200, Phong shading, the
    // Phong reflection model. The legacy backend names each; the fixed-function set too.
    let base = format!(
        "{OUTPUT}[render]\nshaders = \"corrected\"\nshading = \"gouraud\"\n{POINT}{SPHERE}"
    );
    let cases = [
        (
            base.replace("shininess = 32.0", "shininess = 200.0"),
            "object[0].material.shininess",
            "128",
        ),
        (
            base.replace("shading = \"gouraud\"", "shading = \"phong\""),
            "render.shading",
            "per vertex",
        ),
        (
            base.replace(
                "shading = \"gouraud\"",
                "shading = \"gouraud\"\nreflection = \"phong\"",
            ),
            "render.reflection",
            "Blinn-Phong",
        ),
    ];
    for (text, key, limit) in cases {
        let scene = load(&text);
        let (what, message) = invalid(legacy.render(&scene).expect_err(key));
        assert_eq!(what, key);
        assert!(message.contains(limit), "{message}");
        if key != "render.shading" {
            let ff = changed(&scene, |s| s.render.shaders = ShaderSet::FixedFunction);
            let (what, _) = invalid(gl.render(&ff).expect_err(key));
            assert_eq!(what, key);
        }
    }
    // A shininess from an MTL file is checked where the mesh is loaded, naming the object.
    let dir = Path::new(common::ROOT).join("target/test-output/legacy/mtl");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(
        dir.join("shiny.mtl"),
        "newmtl shiny\nKd 0.8 0.8 0.8\nNs 500\n",
    )
    .unwrap();
    std::fs::write(
        dir.join("shiny.obj"),
        "mtllib shiny.mtl\nv -1 -1 0\nv 1 -1 0\nv 0 1 0\nvn 0 0 1\nusemtl shiny\nf 1//1 2//1 3//1\n",
    )
    .unwrap();
    let text = format!(
        "{OUTPUT}[render]\nshaders = \"fixed-function\"\nshading = \"gouraud\"\n[[object]]\nmesh = \"{}\"\n",
        dir.join("shiny.obj").display()
    );
    let scene = load(&text);
    for e in [
        gl.render(&scene).unwrap_err(),
        legacy.render(&scene).unwrap_err(),
    ] {
        let (what, message) = invalid(e);
        assert!(
            what.contains("shiny.obj") && what.contains("shininess"),
            "{what}"
        );
        assert!(
            message.contains("128") && message.contains("500"),
            "{message}"
        );
    }
}

#[test]
fn fixed_function_state_a_set_cannot_honour_is_refused_naming_the_key() {
    let cases = [
        ("[lighting]\ntwo_sided = true\n", "lighting.two_sided"),
        (
            "[lighting]\nglobal_ambient = [0.2, 0.2, 0.2]\n",
            "lighting.global_ambient",
        ),
        (
            "[lighting]\nlocal_viewer = false\n",
            "lighting.local_viewer",
        ),
        ("[lighting]\nnormals = \"none\"\n", "lighting.normals"),
        ("[lighting]\nnormals = \"rescale\"\n", "lighting.normals"),
        (
            "[[light]]\nattenuation = [1.0, 0.5, 0.0]\n",
            "light[0].attenuation",
        ),
        (
            "[[light]]\nspot_cutoff_deg = 30.0\n",
            "light[0].spot_cutoff_deg",
        ),
        (
            "[[object]]\nprimitive = \"cube\"\n[object.material]\nemission = [0.1, 0.0, 0.0]\n",
            "object[1].material.emission",
        ),
    ];
    for set in ["tutorial", "corrected"] {
        for (extra, key) in cases {
            let text = format!("[render]\nshaders = \"{set}\"\n{CUBE}{extra}");
            let (what, message) = invalid(parse(&text).expect_err(&text));
            assert_eq!(what, key, "{set}: {text}");
            assert!(
                message.contains(set) && message.contains("fixed-function"),
                "{message}"
            );
        }
    }
    let (what, _) = invalid(
        parse(&format!(
            "[render]\nshaders = \"tutorial\"\n[lighting]\nseparate_specular = true\n{CUBE}"
        ))
        .unwrap_err(),
    );
    assert_eq!(what, "lighting.separate_specular");
    let (what, _) = invalid(
        parse(&format!(
            "[render]\nshaders = \"corrected\"\n[lighting]\nseparate_specular = false\n{CUBE}"
        ))
        .unwrap_err(),
    );
    assert_eq!(what, "lighting.separate_specular");
    // What the sets compute anyway is accepted.
    for (set, ok) in [
        (
            "corrected",
            "[lighting]\nlocal_viewer = true\nglobal_ambient = [0.0, 0.0, 0.0]\nnormals = \"normalize\"\nseparate_specular = true\n",
        ),
        (
            "tutorial",
            "[lighting]\nlocal_viewer = true\nseparate_specular = false\ntwo_sided = false\n",
        ),
    ] {
        parse(&format!("[render]\nshaders = \"{set}\"\n{CUBE}{ok}"))
            .unwrap_or_else(|e| panic!("{set}: {e}"));
    }

    // A scene changed after validation is refused where it is drawn: by the GL renderer,
    // the reference and the analytic backend.
    let scene = asset("fixed-function-spot.toml");
    let corrected = changed(&scene, |s| s.render.shaders = ShaderSet::Corrected);
    let mut backends = Backends::new(device());
    for backend in [Backend::Gl, Backend::Reference, Backend::Analytic] {
        let (what, message) = invalid(backends.render(backend, &corrected).unwrap_err());
        assert_eq!(what, "lighting.two_sided", "{backend}: {message}");
    }
    let (what, message) = invalid(backends.render(Backend::Analytic, &scene).unwrap_err());
    assert_eq!(what, "render.shaders", "{message}");
}

/// Runs the test named `name` of this binary in a child process with `env` set; returns
/// its exit status and output.
fn run_child(name: &str, env: &[(&str, &str)]) -> (bool, String) {
    let exe = std::env::current_exe().expect("the test binary");
    let mut cmd = std::process::Command::new(exe);
    cmd.args(["--exact", name, "--nocapture", "--test-threads=1"])
        .env(CHILD_ENV, "1");
    for (k, v) in env {
        cmd.env(k, v);
    }
    let out = cmd.output().expect("running the test binary");
    let text = format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    (out.status.success(), text)
}

const CHILD_ENV: &str = "BLINN_PHONG_LEGACY_TEST_CHILD";

/// Mesa gives a core-profile context, with no fixed-function pipeline, whatever is asked
/// for when `MESA_GL_VERSION_OVERRIDE` names a forward-compatible core version: the legacy
/// backend must say so, not fail later with a GL error.
#[test]
fn a_missing_compatibility_profile_is_a_clear_error() {
    if std::env::var_os(CHILD_ENV).is_some() {
        match LegacyRenderer::new(&device()) {
            Ok(r) => println!("CHILD: unexpectedly got {}", r.info().version),
            Err(e) => println!("CHILD-ERROR: {e}"),
        }
        return;
    }
    let (ok, out) = run_child(
        "a_missing_compatibility_profile_is_a_clear_error",
        &[("MESA_GL_VERSION_OVERRIDE", "3.3FC")],
    );
    assert!(ok, "{out}");
    let line = out
        .lines()
        .find_map(|l| l.find("CHILD").map(|at| &l[at..]))
        .unwrap_or_else(|| panic!("no result from the child: {out}"));
    assert!(line.starts_with("CHILD-ERROR: "), "{line}");
    assert!(
        line.contains("compatibility-profile")
            && line.contains("core-profile")
            && line.contains("fixed-function"),
        "{line}"
    );
}

#[test]
fn the_legacy_pipeline_culls_what_the_other_backends_cull() {
    // A cube turned inside out (every triangle wound the other way): still closed, so with
    // the default skips every backend culls its back faces, which are now the near ones,
    // and shows the inside. The legacy pipeline must take the same decision
    // (skip::cull_decisions) and match the reference; drawing both sides looks different.
    let text = format!(
        "{OUTPUT}[render]\nshaders = \"fixed-function\"\nshading = \"gouraud\"\n\
         [camera]\neye = [2.0, 1.5, 3.0]\n{POINT}[[object]]\nprimitive = \"cube\"\n\
         rotate_deg = [10.0, 30.0, 0.0]\n"
    );
    let mut loaded = load(&text);
    let mut mesh = (*loaded.objects[0].mesh).clone();
    for t in mesh.indices.chunks_exact_mut(3) {
        t.swap(1, 2);
    }
    loaded.objects[0].mesh = std::sync::Arc::new(mesh);
    assert_eq!(
        blinn_phong::backend::reference::culled_objects(
            &loaded,
            &blinn_phong::scene::skip::Skips::default()
        ),
        [true]
    );
    let pipeline = legacy().render(&loaded).expect("legacy render");
    let culled = blinn_phong::backend::reference::render(&loaded).expect("reference");
    let both = blinn_phong::backend::reference::render_linear_with(
        &loaded,
        &blinn_phong::scene::skip::Skips::NONE,
    )
    .expect("reference")
    .to_rgba8();
    let m = metrics(&pipeline, &culled);
    assert!(within_bounds(&m), "legacy vs the culling reference: {m:?}");
    let m = metrics(&pipeline, &both);
    assert!(
        m.share_over_1_lsb > 0.2,
        "culling should change the image: {m:?}"
    );
}

#[test]
fn the_legacy_pipeline_draws_in_the_other_backends_order() {
    // Two objects share two triangles (exact depth ties); the second has a triangle behind
    // the camera that pulls its bounding sphere towards the eye, so the shared draw order
    // (skip::draw_order, nearest first) puts it first and it wins the ties (GL_LESS).
    let text = format!(
        "{OUTPUT}[render]\nshaders = \"fixed-function\"\nshading = \"gouraud\"\n{}",
        common::TIED_PLANES
    );
    let mut loaded = load(&text);
    common::pull_towards_the_eye(&mut loaded, 1);
    let pipeline = legacy().render(&loaded).expect("legacy render");
    let centre = pipeline.get_pixel(128, 128).0;
    assert!(
        centre[1] > 200 && centre[0] < 150,
        "centre {centre:?}: the green object wins"
    );
    let reference = blinn_phong::backend::reference::render(&loaded).expect("reference");
    let m = metrics(&pipeline, &reference);
    assert!(within_bounds(&m), "legacy vs reference: {m:?}");
}
