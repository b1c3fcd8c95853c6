//! The documented differences of the tutorial and corrected sets from the pipeline, scene
//! by scene (`assets/scenes/fixed-function-*.toml`).

use crate::scene::lighting::{ShaderSet, ShadingModel};
use crate::scene::load::LoadedScene;
use image::RgbaImage;

use super::common::{self, legacy};
use super::support::{
    ASSET_BACKGROUND, MAX_LSB, MAX_SHARE_OVER_1, asset, changed, metrics_on, save, with_set,
};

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
