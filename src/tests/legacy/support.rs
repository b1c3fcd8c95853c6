//! What the legacy tests share: the scenes of the parity matrix and their pieces, the
//! parity bounds, scene changes after loading, the comparison and its failure images.

use std::path::PathBuf;

use crate::lab::compare::{CompareOptions, Metrics, compare, difference_map};
use crate::scene::Scene;
use crate::scene::lighting::ShaderSet;
use crate::scene::load::LoadedScene;
use image::RgbaImage;

use super::common;

/// A background no lit pixel of these scenes produces, so that coverage is exact.
pub(crate) const BACKGROUND: [u8; 3] = [5, 79, 18];
pub(crate) const OUTPUT: &str = "[output]\nwidth = 256\nheight = 256\nbackground = [0.0196078431, 0.3098039216, 0.0705882353]\n";

/// The parity bounds of issue 4: at least 99.9% of covered pixels within 1 LSB, none beyond
/// 2 LSB, coverage identical. Both sides run on the same driver, so anything larger is a
/// difference in the equations, not in rounding.
pub(crate) const MAX_SHARE_OVER_1: f64 = 0.001;
pub(crate) const MAX_LSB: u8 = 2;

/// `scene` with `render.shaders` replaced (validated as the CLI's `--shaders` does).
pub(crate) fn with_set(scene: &LoadedScene, set: ShaderSet) -> LoadedScene {
    let mut s = scene.scene.clone();
    s.render.shaders = set;
    s.validate()
        .unwrap_or_else(|e| panic!("switching to the {set} set: {e}"));
    scene.with_scene(s)
}

/// `scene` with a change made after validation (as a caller of the library can).
pub(crate) fn changed(scene: &LoadedScene, change: impl FnOnce(&mut Scene)) -> LoadedScene {
    let mut s = scene.scene.clone();
    change(&mut s);
    scene.with_scene(s)
}

/// An example scene of `assets/scenes/`.
pub(crate) fn asset(name: &str) -> LoadedScene {
    LoadedScene::load(common::example(name)).unwrap_or_else(|e| panic!("{name}: {e}"))
}

/// The asset scenes' background, as stored.
pub(crate) const ASSET_BACKGROUND: [u8; 3] = [5, 79, 18];

/// The comparison on [`BACKGROUND`].
pub(crate) fn metrics(a: &RgbaImage, b: &RgbaImage) -> Metrics {
    metrics_on(a, b, BACKGROUND)
}

/// `target/test-output/legacy/` (created on demand).
pub(crate) fn out_dir() -> PathBuf {
    let dir = common::output_dir().join("legacy");
    std::fs::create_dir_all(&dir).expect("creating target/test-output/legacy");
    dir
}

/// Saves both images and their difference map under `target/test-output/legacy/`.
pub(crate) fn save(name: &str, a: &RgbaImage, b: &RgbaImage) -> PathBuf {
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

/// The comparison with `background` as the uncovered colour.
pub(crate) fn metrics_on(a: &RgbaImage, b: &RgbaImage, background: [u8; 3]) -> Metrics {
    let opts = CompareOptions {
        background: Some(background),
        mask: None,
    };
    compare(a, b, &opts).expect("same size")
}

pub(crate) const SPHERE: &str = "[[object]]\nprimitive = \"sphere\"\nsegments = 32\nrings = 16\n\
    [object.material]\nambient = [0.3, 0.3, 0.3]\ndiffuse = [0.8, 0.5, 0.3]\n\
    specular = [0.7, 0.7, 0.7]\nshininess = 32.0\n";

pub(crate) const TORUS: &str = "[[object]]\nprimitive = \"torus\"\nsegments = 48\nrings = 24\n\
    rotate_deg = [60.0, 20.0, 0.0]\n[object.material]\nambient = [0.4, 0.4, 0.4]\n\
    diffuse = [0.3, 0.6, 0.8]\nspecular = [0.9, 0.9, 0.9]\nshininess = 64.0\n";

pub(crate) const BUNNY: &str = "[[object]]\nprimitive = \"bunny\"\nscale = [1.0, 1.0, 1.0]\n\
    [object.material]\nambient = [0.5, 0.5, 0.5]\ndiffuse = [0.75, 0.7, 0.65]\n\
    specular = [0.6, 0.6, 0.6]\nshininess = 48.0\n";

/// A checker plane tilted towards the camera, with a highlight on it.
pub(crate) const CHECKER: &str = "[camera]\neye = [0.0, 1.7, 2.5]\ntarget = [0.0, -0.3, 0.0]\n\
    [[light]]\nposition = [0.2, 1.2, 0.5]\nambient = [0.1, 0.1, 0.1]\ndiffuse = [0.7, 0.7, 0.7]\n\
    [[object]]\nprimitive = \"plane\"\nsegments = 8\n[object.material]\n\
    specular = [0.8, 0.8, 0.8]\nshininess = 16.0\ntexture = \"assets/textures/checker.png\"\n";

/// Two planes seen from above: the left one shows its front, the right one (turned over)
/// its back, which has its own material.
pub(crate) const TWO_PLANES: &str = "[camera]\neye = [0.0, 2.5, 2.5]\ntarget = [0.0, 0.0, 0.0]\n\
    [[object]]\nprimitive = \"plane\"\nsegments = 6\ntranslate = [-1.05, 0.0, 0.0]\n\
    [object.material]\ndiffuse = [0.8, 0.6, 0.2]\nspecular = [0.8, 0.8, 0.8]\nshininess = 24.0\n\
    [object.material.back]\ndiffuse = [0.2, 0.5, 0.9]\nambient = [0.1, 0.2, 0.3]\nshininess = 8.0\n\
    [[object]]\nprimitive = \"plane\"\nsegments = 6\ntranslate = [1.05, 0.0, 0.0]\n\
    rotate_deg = [180.0, 0.0, 0.0]\n\
    [object.material]\ndiffuse = [0.8, 0.6, 0.2]\nspecular = [0.8, 0.8, 0.8]\nshininess = 24.0\n\
    [object.material.back]\ndiffuse = [0.2, 0.5, 0.9]\nambient = [0.1, 0.2, 0.3]\nshininess = 8.0\n";

pub(crate) const POINT: &str = "[[light]]\nposition = [2.0, 2.0, 2.0]\nambient = [0.1, 0.1, 0.1]\n";
pub(crate) const DIRECTIONAL: &str = "[[light]]\ntype = \"directional\"\ndirection = [-1.0, -0.6, -0.8]\n\
    ambient = [0.1, 0.1, 0.1]\n";
pub(crate) const SPOT: &str = "[[light]]\nposition = [1.0, 1.5, 2.5]\nambient = [0.1, 0.1, 0.1]\n\
    spot_direction = [-0.45, -0.5, -1.0]\nspot_cutoff_deg = 22.0\nspot_exponent = 6.0\n";
pub(crate) const ATTENUATED: &str = "[[light]]\nposition = [1.5, 1.0, 1.5]\nambient = [0.2, 0.2, 0.2]\n\
    attenuation = [0.3, 0.4, 0.15]\n";

/// Eight lights of all three kinds, dim enough not to saturate everywhere.
pub(crate) fn eight_lights() -> String {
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
pub(crate) struct Config {
    pub(crate) name: &'static str,
    pub(crate) shading: &'static str,
    pub(crate) toml: String,
}

pub(crate) fn config(name: &'static str, shading: &'static str, parts: &[&str]) -> Config {
    Config {
        name,
        shading,
        toml: parts.concat(),
    }
}

/// Every feature on and off, the three light kinds, flat and smooth, textured and not,
/// one to eight lights.
pub(crate) fn matrix() -> Vec<Config> {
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

pub(crate) fn scene_text(c: &Config) -> String {
    format!(
        "{OUTPUT}[render]\nshaders = \"fixed-function\"\nshading = \"{}\"\n{}",
        c.shading, c.toml
    )
}

/// Whether `m` is within the parity bounds (and the comparison is not vacuous).
pub(crate) fn within_bounds(m: &Metrics) -> bool {
    m.compared_pixels > 4000
        && m.coverage_mismatches == 0
        && m.max_abs_lsb <= MAX_LSB
        && m.share_over_1_lsb <= MAX_SHARE_OVER_1
}
