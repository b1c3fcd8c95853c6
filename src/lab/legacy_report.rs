//! LEGACY.md: how the tutorial and corrected shader sets differ from the fixed-function
//! pipeline, measured on the `assets/scenes/fixed-function-*.toml` scenes, with difference
//! images; the fixed-function set's parity with the pipeline. The frame time of both, which
//! changes from run to run, is a file apart ([`frame_times`], `benchmarks/legacy-frame-time.md`),
//! so that regenerating the report with the same binary on the same driver gives the same bytes.
//!
//! `blinn-phong legacy-report` writes both (into a temporary folder unless `--out DIR`);
//! `cargo run --release --example legacy-report` runs it with `--out` the repository.

use std::fmt::Write as _;
use std::path::Path;

use crate::backend::{Backend, Backends};
use crate::error::Result;
use crate::lab::bench::{FrameStats, ms, time_frames};
use crate::lab::compare::{CompareOptions, Metrics, compare, difference_map};
use crate::scene::Scene;
use crate::scene::lighting::{ShaderSet, ShadingModel};
use crate::scene::load::LoadedScene;

/// A change to a scene, with its label for the tables.
pub(crate) type Variant = (&'static str, fn(&mut Scene));

/// One scene of the report: what it shows, and the extra comparisons that isolate the
/// difference (the scene with one fixed-function key changed, against a shader set).
pub(crate) struct Case {
    /// The file in `assets/scenes/`.
    pub file: &'static str,
    /// A heading.
    pub title: &'static str,
    /// The finding, one paragraph (Markdown).
    pub finding: &'static str,
    /// A variant of the scene that isolates the difference: its label and the change; the
    /// legacy backend and the corrected set are compared on it.
    pub variant: Option<Variant>,
}

/// The report's scenes, in order.
pub(crate) const CASES: &[Case] = &[
    Case {
        file: "fixed-function-eye-space.toml",
        title: "Eye space and world space",
        finding: "The fixed-function pipeline lights in eye space (light positions go through \
                  the view matrix when they are specified), the corrected set in world space. \
                  With a local viewer, no global ambient and colours within [0, 1] the two \
                  compute the same Gouraud image: what remains is rounding.",
        variant: None,
    },
    Case {
        file: "fixed-function-infinite-viewer.toml",
        title: "Infinite viewer",
        finding: "OpenGL's default viewer is infinitely far along +z: the half vector is \
                  normalize(L + (0, 0, 1)) in eye space. The corrected and tutorial sets use the \
                  direction to the eye, so on an object away from the centre of a wide view \
                  the highlight is elsewhere. With `local_viewer = true` the pipeline agrees \
                  with the corrected set again.",
        variant: Some(("with `local_viewer = true`", |s| {
            s.lighting.local_viewer = Some(true)
        })),
    },
    Case {
        file: "fixed-function-texture-specular.toml",
        title: "Texture on the specular term",
        finding: "Under GL_MODULATE with OpenGL's default GL_SINGLE_COLOR the texture \
                  multiplies the whole lit colour, the highlight included (as the tutorial \
                  set does); the corrected set adds the specular term after texturing, as \
                  GL_SEPARATE_SPECULAR_COLOR does: with `separate_specular = true` the \
                  pipeline agrees with it.",
        variant: Some(("with `separate_specular = true`", |s| {
            s.lighting.separate_specular = Some(true)
        })),
    },
    Case {
        file: "fixed-function-vertex-clamp.toml",
        title: "Per-vertex clamping",
        finding: "The pipeline clamps each vertex's colour to [0, 1] before interpolating; the \
                  corrected set's Gouraud shading interpolates the unclamped sums and only \
                  the framebuffer clamps. Where vertices are over-exposed the corrected image \
                  is brighter between them. With the light dimmed below saturation they agree.",
        variant: Some(("with the light at 40 %", |s| {
            for l in &mut s.lights {
                if !l.is_directional() {
                    l.diffuse = l.diffuse.map(|c| c * 0.4);
                    l.specular = l.specular.map(|c| c * 0.4);
                }
            }
        })),
    },
    Case {
        file: "fixed-function-flat.toml",
        title: "Flat shading",
        finding: "glShadeModel(GL_FLAT) lights each vertex with its own normal and gives the \
                  triangle its provoking (last) vertex's colour; the corrected set's flat \
                  shading lights the face normal. Every facet differs.",
        variant: None,
    },
    Case {
        file: "fixed-function-spot.toml",
        title: "What only the pipeline has",
        finding: "The global ambient and two-sided lighting (a back material, -N on back \
                  faces) have no counterpart in the tutorial and corrected sets, which refuse \
                  the scene naming the key; the tutorial set lacks the spot cone, distance \
                  attenuation and emission too, which the corrected set draws (C9, C10). The \
                  fixed-function set draws it all.",
        variant: None,
    },
];

/// The background as the framebuffer stores it.
fn background(scene: &Scene) -> [u8; 3] {
    scene
        .output
        .background
        .map(crate::backend::reference::to_unorm8)
}

fn metrics(a: &image::RgbaImage, b: &image::RgbaImage, bg: [u8; 3]) -> Result<Metrics> {
    compare(
        a,
        b,
        &CompareOptions {
            background: Some(bg),
            mask: None,
        },
    )
}

/// `scene` with `render.shaders` (and, for the others, `render.shading`) replaced.
fn with_set(scene: &LoadedScene, set: ShaderSet) -> Result<LoadedScene> {
    let mut s = scene.scene.clone();
    s.render.shaders = set;
    s.validate()?;
    Ok(scene.with_scene(s))
}

fn row(label: &str, m: &Metrics) -> String {
    format!(
        "| {label} | {} | {:.2} | {:.3} % | {} |\n",
        m.max_abs_lsb,
        m.rmse_lsb,
        100.0 * m.share_over_1_lsb,
        m.coverage_mismatches
    )
}

/// Where the frame times are, from the report's folder.
pub(crate) const FRAME_TIME_FILE: &str = "benchmarks/legacy-frame-time.md";

/// The steps [`report`] counts on its `progress`: one per case, and the shininess-0 section.
pub(crate) const REPORT_STEPS: u64 = CASES.len() as u64 + 1;

/// Renders every case and writes its images into `images_dir` (referred to as
/// `images_rel` from the Markdown); returns the Markdown of LEGACY.md.
pub(crate) fn report(
    backends: &mut Backends,
    scenes_dir: &Path,
    images_dir: &Path,
    images_rel: &str,
    progress: &crate::progress::Progress,
) -> Result<String> {
    std::fs::create_dir_all(images_dir).map_err(|e| crate::Error::io(images_dir, e))?;
    let gl = backends.gl()?.info();
    let legacy = backends.legacy()?.info().clone();
    let mut md = String::new();
    let _ = writeln!(
        md,
        "# The fixed-function pipeline and the shader sets\n\n\
         Generated by `blinn-phong legacy-report --out .` (or `cargo run --release --example \
         legacy-report`); do not edit by hand. The same binary on the same driver writes the \
         same bytes; the frame times, which do not repeat, are in [{FRAME_TIME_FILE}]({FRAME_TIME_FILE}).\n\
         Core profile: {} ({}); compatibility profile (the legacy backend): {}.\n\n\
         The legacy backend (`--backend legacy`) draws a scene with OpenGL's own \
         fixed-function pipeline (glLight, glMaterial, glLightModel, glShadeModel, \
         GL_MODULATE, vertex arrays) on a compatibility-profile context; the \
         `fixed-function` shader set computes the same equation (OpenGL 2.1, section 2.14.1) \
         in GLSL 3.30. Each table compares a backend or shader set with the legacy backend \
         on the scene (`compare SCENE --shaders SET --against legacy`): the largest channel \
         difference, the RMSE in 8-bit steps (LSB), the share of covered pixels more than \
         1 LSB off, and pixels covered in one image only. The images are the legacy \
         backend's, the corrected set's, and the difference map between them (magma, \
         scaled to the largest difference; cyan: coverage differs).\n",
        gl.renderer, gl.version, legacy.version
    );
    for case in CASES {
        let path = scenes_dir.join(case.file);
        let scene = LoadedScene::load(Scene::load(&path)?)?;
        let bg = background(&scene.scene);
        let want = backends.render(Backend::Legacy, &scene)?;
        let stem = case.file.trim_end_matches(".toml");
        let _ = writeln!(
            md,
            "## {}\n\n`assets/scenes/{}`. {}\n\n| against the legacy backend | max LSB | RMSE | > 1 LSB | coverage |\n|---|---:|---:|---:|---:|",
            case.title, case.file, case.finding
        );
        let ff = backends.render(Backend::Gl, &scene)?;
        md += &row("fixed-function set", &metrics(&want, &ff, bg)?);
        let mut corrected_image = None;
        for set in [ShaderSet::Corrected, ShaderSet::Tutorial] {
            let label = format!("{set} set");
            match with_set(&scene, set).and_then(|s| backends.render(Backend::Gl, &s)) {
                Ok(image) => {
                    md += &row(&label, &metrics(&want, &image, bg)?);
                    if set == ShaderSet::Corrected {
                        corrected_image = Some(image);
                    }
                }
                Err(e) => {
                    let _ = writeln!(md, "| {label} | refused: {e} | | | |");
                }
            }
        }
        if let Some((label, change)) = &case.variant {
            let mut s = scene.scene.clone();
            change(&mut s);
            let variant = scene.with_scene(s);
            let legacy = backends.render(Backend::Legacy, &variant)?;
            let corrected =
                backends.render(Backend::Gl, &with_set(&variant, ShaderSet::Corrected)?)?;
            md += &row(
                &format!("corrected set, both {label}"),
                &metrics(&legacy, &corrected, bg)?,
            );
        }
        crate::output::write_png(&images_dir.join(format!("{stem}-legacy.png")), &want)?;
        let mut pictures = format!(
            "\n| legacy backend | corrected set | difference |\n|---|---|---|\n| ![]({images_rel}/{stem}-legacy.png) |"
        );
        match &corrected_image {
            Some(c) => {
                let opts = CompareOptions {
                    background: Some(bg),
                    mask: None,
                };
                crate::output::write_png(&images_dir.join(format!("{stem}-corrected.png")), c)?;
                crate::output::write_png(
                    &images_dir.join(format!("{stem}-difference.png")),
                    &difference_map(&want, c, &opts),
                )?;
                let _ = write!(
                    pictures,
                    " ![]({images_rel}/{stem}-corrected.png) | ![]({images_rel}/{stem}-difference.png) |"
                );
            }
            None => pictures += " (refused) | |",
        }
        let _ = writeln!(md, "{pictures}\n");
        progress.step();
    }
    md += MESA_CHOICES;
    md += &shininess_zero_section(backends, scenes_dir)?;
    progress.step();
    let _ = writeln!(
        md,
        "## Frame time\n\n\
         The legacy backend against the fixed-function set on the bunny, written by the same \
         command into [{FRAME_TIME_FILE}]({FRAME_TIME_FILE}): timings differ from run to run, \
         so they live apart from the figures above.\n"
    );
    md.pop();
    Ok(md)
}

const MESA_CHOICES: &str = "## Where the specification leaves room\n\n\
The fixed-function set (`glsl/fixed-function/lighting.glsl`) does what Mesa's \
fixed-function vertex program (`src/mesa/main/ffvertex_prog.c`) does:\n\n\
- **Normalization** is `v * inversesqrt(v . v)` (Mesa's RSQ); a zero vector gives NaN, \
which the per-vertex clamp turns into 0.\n\
- **Specular** needs N . VP > 0 strictly; the dot products are clamped at 0; the exponent \
is clamped to [-128, 128] (Mesa's LIT).\n\
- **Shininess 0** gives a specular factor of 1 wherever N . VP > 0 (0^0 = 1), Mesa's \
\"shininess is zero\" program, so no driver's `pow(0, 0)` is involved.\n\
- **Spot test** is strict: `cos(cutoff) < -VP . s_d`, with `cos(cutoff)` computed as Mesa \
does (`cosf` of the cutoff in radians, clamped at 0); the spot factor is \
`pow(-VP . s_d, exponent)`; a cone applies to directional lights too.\n\
- **Attenuation** is `1 / (k_c + k_l d + k_q d^2)`, for positional lights only, and \
attenuates the light's ambient term too.\n\
- **Infinite viewer**: H = normalize(VP + (0, 0, 1)); for directional lights H is \
computed once on the CPU (Mesa's STATE_LIGHT_HALF_VECTOR). **Local viewer**: \
H = normalize(VP - normalize(eye position)).\n\
- **Two-sided lighting** lights each vertex with N and the front material and with -N \
and the back material; the fragment shader picks by `gl_FrontFacing`.\n\
- **Clamping**: each colour is clamped to [0, 1] per vertex (GL_CLAMP_VERTEX_COLOR); \
under GL_SEPARATE_SPECULAR_COLOR the primary and secondary colours apart.\n\
- **Transforms**: the modelview is `view * model` rounded to f32 once (what \
`glLoadMatrixf` receives); the clip position uses the modelview-projection product \
multiplied in f32 in the order of Mesa's `matmul4`, so coverage is the pipeline's; normals \
use the inverse-transpose of the modelview; GL_RESCALE_NORMAL's factor is \
`1 / |third row of the inverse modelview|`.\n\n";

fn shininess_zero_section(backends: &mut Backends, scenes_dir: &Path) -> Result<String> {
    let path = scenes_dir.join("fixed-function-eye-space.toml");
    let mut s = Scene::load(&path)?;
    for o in &mut s.objects {
        o.material.shininess = Some(0.0);
    }
    s.lights[0].spot_cutoff_deg = 60.0;
    s.lights[0].spot_direction = [-1.0, -1.0, -1.0];
    let scene = LoadedScene::load(s)?;
    let bg = background(&scene.scene);
    let legacy = backends.render(Backend::Legacy, &scene)?;
    let ff = backends.render(Backend::Gl, &scene)?;
    let m = metrics(&legacy, &ff, bg)?;
    let mut md = String::from(
        "## Where Mesa departs from the specification\n\n\
         With shininess 0 and a light that is attenuated or has a cone, Mesa's program runs \
         its LIT instruction on the N . VP value in every component (`dots` replicated), so \
         its specular factor is (N . VP)^(N . VP) instead of 1. The fixed-function set \
         follows the specification (and Mesa's own shininess-0 path without attenuation). \
         Measured on the eye-space scene with shininess 0 and a 60 degree cone:\n\n\
         | against the legacy backend | max LSB | RMSE | > 1 LSB | coverage |\n\
         |---|---:|---:|---:|---:|\n",
    );
    md += &row("fixed-function set", &m);
    md += "\nThe parity tests keep shininess 0 to unattenuated lights.\n\n\
           A **singular modelview** (a scale of 0 on one axis) has no inverse; Mesa's \
           `matrix_invert` (`src/mesa/math/m_matrix.c`) then stores the identity as the \
           inverse, so the pipeline lights with the untransformed object-space normals. \
           The fixed-function set, like every backend here, uses the adjugate of the \
           modelview's 3x3, which keeps the directions the flattened surface still has: \
           STABILITY.md's `singular-scale` legacy row measures the difference (about 100 LSB \
           on nearly every pixel).\n\n\
           Normals reach the pipeline as every backend uploads them, normalized on the CPU \
           in f64 (`mesh::unit_normal`), so GL_NORMALIZE and GL_RESCALE_NORMAL only undo \
           the modelview's scale.\n\n";
    Ok(md)
}

/// The frame times of the legacy backend and the fixed-function set ([`FRAME_TIME_FILE`]),
/// one `progress` step per row (four).
pub(crate) fn frame_times(
    backends: &mut Backends,
    frames: usize,
    progress: &crate::progress::Progress,
) -> Result<String> {
    let gl = backends.gl()?.info();
    let mut md = format!(
        "# Frame time: the legacy backend and the fixed-function set\n\n\
         Written by `blinn-phong legacy-report` beside LEGACY.md (whose other figures repeat \
         from run to run; these do not). {} ({}). The bundled bunny at 1024x768, median wall \
         time per frame around `glFinish` over {frames} timed frames (10 untimed first), the \
         legacy backend and the fixed-function set measured in one run; ratio = legacy / \
         shader set.\n\n\
         | shading | lights | legacy ms | fixed-function set ms | ratio |\n|---|---:|---:|---:|---:|\n",
        gl.renderer, gl.version
    );
    for shading in [ShadingModel::Flat, ShadingModel::Gouraud] {
        for lights in [1, 8] {
            let mut s = Scene::bundled_default();
            s.render.shaders = ShaderSet::FixedFunction;
            s.render.shading = shading;
            s.validate()?;
            let first = s.lights[0];
            s.lights = vec![first; lights];
            let scene = LoadedScene::load(s)?;
            let legacy =
                FrameStats::from_times(backends.legacy()?.time_frames(&scene, 10, frames)?);
            let shader = time_frames(backends.gl()?, &scene, 10, frames)?;
            let _ = writeln!(
                md,
                "| {shading} | {lights} | {:.3} | {:.3} | {:.2} |",
                ms(legacy.median),
                ms(shader.median),
                ms(legacy.median) / ms(shader.median)
            );
            progress.step();
        }
    }
    md.push('\n');
    Ok(md)
}
