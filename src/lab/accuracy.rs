//! ACCURACY.md: how close the OpenGL output is to the f64 reference for every combination,
//! and how far each shading model on a tessellated sphere is from the exact surface.

use std::path::Path;

use crate::backend::analytic;
use crate::backend::{Backend, Backends};
use crate::error::Result;
use crate::lab::compare::{CompareOptions, Metrics, compare};
use crate::lab::markdown::{Align, Doc, Table};
use crate::scene::Scene;
use crate::scene::lighting::{FlatMethod, ReflectionModel, ShaderSet, ShadingModel};
use crate::scene::load::LoadedScene;

/// The shading models with the flat methods spelled out, as the tables list them.
pub(crate) const SHADINGS: [(ShadingModel, FlatMethod); 4] = [
    (ShadingModel::Flat, FlatMethod::Duplicate),
    (ShadingModel::Flat, FlatMethod::Geometry),
    (ShadingModel::Gouraud, FlatMethod::Duplicate),
    (ShadingModel::Phong, FlatMethod::Duplicate),
];

/// The models of the GL-vs-reference table: (name, object TOML, textured).
const MODELS: [(&str, &str, bool); 3] = [
    (
        "bunny",
        "primitive = \"bunny\"\nrotate_deg = [0.0, 20.0, 0.0]",
        false,
    ),
    (
        "crate",
        "mesh = \"assets/models/crate.obj\"\nrotate_deg = [25.0, -35.0, 0.0]\nscale = [0.6, 0.6, 0.6]",
        true,
    ),
    (
        "sphere",
        "primitive = \"sphere\"\nsegments = 48\nrings = 24",
        false,
    ),
];

const BACKGROUND: &str = "[0.25, 0.5, 0.75]";

fn light_toml(directional: bool) -> &'static str {
    if directional {
        "[[light]]\ntype = \"directional\"\ndirection = [-1.0, -0.8, -1.2]\nambient = [0.15, 0.15, 0.15]\n"
    } else {
        "[[light]]\ntype = \"point\"\nposition = [1.2, 1.4, 1.8]\nambient = [0.15, 0.15, 0.15]\n"
    }
}

/// A scene of the GL-vs-reference matrix, `size` pixels square; its mesh paths resolve
/// against `root` (the bundled files' folder, [`crate::bundled`]).
pub(crate) fn matrix_scene(
    object: &str,
    directional: bool,
    textured: bool,
    size: u32,
    root: &Path,
) -> Result<Scene> {
    let texture = if textured {
        ""
    } else {
        "\n[object.material]\ndiffuse = [0.8, 0.7, 0.6]\nspecular = [0.7, 0.7, 0.7]\nshininess = 48.0"
    };
    let text = format!(
        "[output]\nwidth = {size}\nheight = {size}\nbackground = {BACKGROUND}\n\
         [camera]\neye = [0.0, 0.4, 3.2]\n{}\n[[object]]\n{object}{texture}\n",
        light_toml(directional)
    );
    Scene::from_toml_str(&text, root, Path::new("accuracy matrix"))
}

/// A lit sphere of `segments` x `segments / 2` for the tessellation sweep, with a sharp
/// highlight (shininess 128) from a point light.
pub(crate) fn sphere_scene(segments: u32, shading: ShadingModel, size: u32) -> Result<Scene> {
    let text = format!(
        "[output]\nwidth = {size}\nheight = {size}\nbackground = {BACKGROUND}\n\
         [camera]\neye = [0.0, 0.0, 3.0]\nfovy_deg = 50.0\n\
         [render]\nshading = \"{shading}\"\n\
         [[light]]\nposition = [2.0, 1.5, 3.0]\nambient = [0.1, 0.1, 0.1]\n\
         [[object]]\nprimitive = \"sphere\"\nsegments = {segments}\nrings = {}\n\
         [object.material]\ndiffuse = [0.7, 0.5, 0.4]\nspecular = [1.0, 1.0, 1.0]\nshininess = 128.0\n",
        (segments / 2).max(2)
    );
    Scene::from_toml_str(&text, Path::new("."), Path::new("tessellation sweep"))
}

/// One row of the GL-vs-reference table.
#[derive(Clone, Debug)]
pub(crate) struct MatrixRow {
    /// Model name.
    pub model: &'static str,
    /// Shader set.
    pub shaders: ShaderSet,
    /// Shading model and flat method.
    pub shading: (ShadingModel, FlatMethod),
    /// Reflection model.
    pub reflection: ReflectionModel,
    /// Directional (else point) light.
    pub directional: bool,
    /// Textured model.
    pub textured: bool,
    /// GL (a) against the reference (b).
    pub metrics: Metrics,
}

/// The comparisons [`gl_vs_reference`] makes (its `progress` steps).
pub(crate) const MATRIX_STEPS: u64 = (MODELS.len() * 2 * 2 * SHADINGS.len() * 2) as u64;

/// GL against the reference for every combination, on the three models (the crate from
/// the files built into the binary).
pub(crate) fn gl_vs_reference(
    backends: &mut Backends,
    size: u32,
    progress: &crate::progress::Progress,
) -> Result<Vec<MatrixRow>> {
    let bundled = crate::bundled::Bundled::extract()?;
    let mut rows = Vec::new();
    for (model, object, textured) in MODELS {
        for directional in [false, true] {
            for shaders in [ShaderSet::Tutorial, ShaderSet::Corrected] {
                for shading in SHADINGS {
                    for reflection in [ReflectionModel::Phong, ReflectionModel::BlinnPhong] {
                        let mut scene =
                            matrix_scene(object, directional, textured, size, bundled.root())?;
                        scene.render.shaders = shaders;
                        scene.render.shading = shading.0;
                        scene.render.flat_method = shading.1;
                        scene.render.reflection = reflection;
                        let background = scene
                            .output
                            .background
                            .map(crate::backend::reference::to_unorm8);
                        let loaded = LoadedScene::load(scene)?;
                        let gl = backends.render(Backend::Gl, &loaded)?;
                        let reference = backends.render(Backend::Reference, &loaded)?;
                        let opts = CompareOptions {
                            background: Some(background),
                            mask: None,
                        };
                        let metrics = compare(&gl, &reference, &opts)?;
                        rows.push(MatrixRow {
                            model,
                            shaders,
                            shading,
                            reflection,
                            directional,
                            textured,
                            metrics,
                        });
                        progress.step();
                    }
                }
            }
        }
    }
    Ok(rows)
}

/// One row of the tessellation sweep.
#[derive(Clone, Debug)]
pub(crate) struct SweepRow {
    /// Segments around the axis (rings = segments / 2).
    pub segments: u32,
    /// Shading model (corrected set, Blinn-Phong).
    pub shading: ShadingModel,
    /// GL against the analytic sphere, silhouette masked.
    pub metrics: Metrics,
}

/// Flat, Gouraud and Phong on spheres of `segments` against the analytic sphere.
pub(crate) fn tessellation_sweep(
    backends: &mut Backends,
    segments: &[u32],
    size: u32,
    progress: &crate::progress::Progress,
) -> Result<Vec<SweepRow>> {
    let mut rows = Vec::new();
    for &s in segments {
        let exact_scene = LoadedScene::load(sphere_scene(s, ShadingModel::Phong, size)?)?;
        let hits = analytic::trace(&exact_scene)?;
        let mask = analytic::silhouette_mask(&hits, size as usize, size as usize);
        let exact = analytic::shade(&exact_scene, &hits)?;
        for shading in [
            ShadingModel::Flat,
            ShadingModel::Gouraud,
            ShadingModel::Phong,
        ] {
            let scene = sphere_scene(s, shading, size)?;
            let background = scene
                .output
                .background
                .map(crate::backend::reference::to_unorm8);
            let image = backends.render(Backend::Gl, &LoadedScene::load(scene)?)?;
            let opts = CompareOptions {
                background: Some(background),
                mask: Some(&mask),
            };
            rows.push(SweepRow {
                segments: s,
                shading,
                metrics: compare(&image, &exact, &opts)?,
            });
            progress.step();
        }
    }
    Ok(rows)
}

/// The report's Markdown.
pub(crate) fn report(
    matrix: &[MatrixRow],
    sweep: &[SweepRow],
    size: u32,
    sweep_size: u32,
    renderer: &str,
) -> String {
    let mut doc = Doc::new();
    doc.heading(1, "Accuracy")
        .paragraph(format!(
            "Produced by `cargo run --release -- accuracy -o ACCURACY.md` on {renderer}. Errors are in \
             8-bit steps (LSB). \"> 1 LSB\" is the share of pixels covered in both images with any \
             channel off by more than one step; \"coverage\" counts pixels covered in one image and \
             background in the other, reported apart from shading error."
        ))
        .heading(2, format!("OpenGL against the f64 reference ({size}x{size})"))
        .paragraph(
            "The reference (`--backend reference`) runs the same pipeline on the CPU in f64 with \
             OpenGL's rules (clipping, top-left fill rule on positions snapped to 1/256 pixel, \
             perspective-correct interpolation, provoking-vertex flat shading, GL_LINEAR/REPEAT \
             sampling).",
        )
        .table(&matrix_table(matrix))
        .paragraph(matrix_summary(matrix))
        .heading(
            2,
            format!("Shading models against the exact sphere ({sweep_size}x{sweep_size})"),
        )
        .paragraph(
            "A sphere of N segments and N/2 rings (corrected set, Blinn-Phong, shininess 128, one \
             point light) drawn by OpenGL, against `--backend analytic`: the exact sphere ray-cast \
             per pixel with exact normals. Pixels on or next to the exact silhouette are masked \
             (tessellation moves the silhouette; they are counted in \"masked\"), and pixels the \
             polygon covers but the sphere does not (or the reverse) are \"coverage\".",
        )
        .table(&sweep_table(sweep));
    doc.render()
}

/// The GL-vs-reference table, one row per combination.
fn matrix_table(matrix: &[MatrixRow]) -> Table {
    use Align::{Left, Right};
    let mut t = Table::new([
        ("model", Left),
        ("light", Left),
        ("shaders", Left),
        ("shading", Left),
        ("reflection", Left),
        ("max LSB", Right),
        ("RMSE", Right),
        ("> 1 LSB", Right),
        ("> 2 LSB", Right),
        ("coverage", Right),
    ]);
    for r in matrix {
        let shading = match r.shading {
            (ShadingModel::Flat, m) => format!("flat ({m})"),
            (s, _) => s.to_string(),
        };
        let m = &r.metrics;
        t.row([
            format!("{}{}", r.model, if r.textured { " (textured)" } else { "" }),
            if r.directional {
                "directional"
            } else {
                "point"
            }
            .to_owned(),
            r.shaders.to_string(),
            shading,
            r.reflection.to_string(),
            m.max_abs_lsb.to_string(),
            format!("{:.3}", m.rmse_lsb),
            format!("{:.4}%", 100.0 * m.share_over_1_lsb),
            format!("{:.4}%", 100.0 * m.share_over_2_lsb),
            m.coverage_mismatches.to_string(),
        ]);
    }
    t
}

/// The worst figures over the GL-vs-reference table.
fn matrix_summary(matrix: &[MatrixRow]) -> String {
    let worst = matrix
        .iter()
        .map(|r| r.metrics.max_abs_lsb)
        .max()
        .unwrap_or(0);
    let over1 = matrix
        .iter()
        .map(|r| r.metrics.share_over_1_lsb)
        .fold(0.0, f64::max);
    let cov = matrix
        .iter()
        .map(|r| r.metrics.coverage_mismatches)
        .max()
        .unwrap_or(0);
    format!(
        "Over all {} rows: max {worst} LSB, at most {:.4}% of pixels over 1 LSB, at most {cov} coverage mismatches.",
        matrix.len(),
        100.0 * over1
    )
}

/// The tessellation sweep's table, one row per segment count and shading model.
fn sweep_table(sweep: &[SweepRow]) -> Table {
    use Align::{Left, Right};
    let mut t = Table::new([
        ("segments", Right),
        ("shading", Left),
        ("RMSE", Right),
        ("max LSB", Right),
        ("PSNR dB", Right),
        ("FLIP mean", Right),
        ("> 1 LSB", Right),
        ("masked", Right),
        ("coverage", Right),
    ]);
    for r in sweep {
        let m = &r.metrics;
        t.row([
            r.segments.to_string(),
            r.shading.to_string(),
            format!("{:.3}", m.rmse_lsb),
            m.max_abs_lsb.to_string(),
            format!("{:.1}", m.psnr_db),
            format!("{:.4}", m.flip_mean),
            format!("{:.2}%", 100.0 * m.share_over_1_lsb),
            m.masked_pixels.to_string(),
            m.coverage_mismatches.to_string(),
        ]);
    }
    t
}
