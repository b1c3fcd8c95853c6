//! Before/after measurements of each skip of [`crate::scene::skip`], in one run: each experiment
//! draws one scene with the skip off (before) and on (after), alternating in rounds so
//! that a change in the machine's load falls on both, and checks that the images are the
//! same.

use std::fmt::Write as _;
use std::path::Path;
use std::time::{Duration, Instant};

use glam::{DMat3, DMat4, DQuat, DVec3};

use crate::backend::opengl::Renderer;
use crate::error::Result;
use crate::gl::ColorFormat;
use crate::lab::bench::{FrameStats, ms};
use crate::scene::lighting::ShadingModel;
use crate::scene::load::LoadedScene;
use crate::scene::skip::Skips;
use crate::scene::{Light, Scene};

use super::skip_scenes::{depth_stack, grid_scene, lod_scene, nested_shells, wall_scene};

/// One skip's measurement.
#[derive(Clone, Debug)]
pub(crate) struct Measurement {
    /// What is skipped.
    pub skip: String,
    /// The scene it was measured on.
    pub scene: String,
    /// Frame times with the skip off.
    pub before: FrameStats,
    /// Frame times with the skip on.
    pub after: FrameStats,
    /// Largest channel difference between the two images, LSB.
    pub max_diff: u8,
}

impl Measurement {
    /// Time saved, as a share of the time before (negative: slower).
    pub(crate) fn gain(&self) -> f64 {
        1.0 - self.after.median.as_secs_f64() / self.before.median.as_secs_f64()
    }
}

/// How an experiment's frames are drawn.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Mode {
    /// Skips before and after.
    Skips(Skips, Skips),
    /// Before: each frame is also read back; after: not.
    Readback,
    /// The default skips both ways; after: the depth pre-pass forced, where its rule
    /// declines (what the rule saves).
    ForcedPrepass,
}

/// What a side of an experiment adds to its frames.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Extra {
    None,
    /// Each frame read back.
    Readback,
    /// The depth pre-pass, whatever its rule says.
    Prepass,
}

struct Experiment {
    skip: &'static str,
    scene: String,
    loaded: LoadedScene,
    mode: Mode,
    /// The scene drawn after, where the skip changes the scene itself (level of detail);
    /// `None`: `loaded` both ways.
    after: Option<LoadedScene>,
}

/// The renderer's default skips before with `off` applied, and the default after.
fn with(off: impl Fn(&mut Skips)) -> Mode {
    let mut before = Skips::default();
    off(&mut before);
    Mode::Skips(before, Skips::default())
}

/// The default skips with one skip set off (before) and on (after), whatever its default.
fn toggle(set: impl Fn(&mut Skips, bool)) -> Mode {
    let (mut before, mut after) = (Skips::default(), Skips::default());
    set(&mut before, false);
    set(&mut after, true);
    Mode::Skips(before, after)
}

fn parse(text: &str, label: &str) -> Result<Scene> {
    Scene::from_toml_str(
        text,
        Path::new(env!("CARGO_MANIFEST_DIR")),
        Path::new(label),
    )
}

fn bunny(shading: ShadingModel, size: (u32, u32)) -> Scene {
    let mut s = Scene::bundled_default();
    s.render.shading = shading;
    s.output.width = size.0;
    s.output.height = size.1;
    s
}

fn directional(mut s: Scene) -> Scene {
    s.lights =
        vec![Light::directional([-1.0, -1.0, -1.0]).with_intensities([0.1; 3], [1.0; 3], [1.0; 3])];
    s
}

fn unspecular(mut s: Scene) -> Scene {
    for o in &mut s.objects {
        o.material.specular = Some([0.0; 3]);
    }
    s
}

/// Every experiment of the suite, in the order of the table (`quick`: smaller scenes).
fn experiments(quick: bool) -> Result<Vec<Experiment>> {
    let big = if quick { (256, 192) } else { (1024, 768) };
    let mut out = Vec::new();
    specialisation_experiments(&mut out, big)?;
    culling_experiments(&mut out, big, quick)?;
    hidden_experiments(&mut out, big, quick)?;
    lod_experiment(&mut out, big, quick)?;
    state_experiments(&mut out, big, quick)?;
    Ok(out)
}

/// Level of detail (`render --max-rmse`, [`crate::lab::quality::level_of_detail`]): a
/// sphere near the eye and a row of far ones, all with the near one's segments before,
/// and the far ones with fewer after. The image changes (within the budget the picker
/// measures; the table gives the largest channel difference).
fn lod_experiment(out: &mut Vec<Experiment>, big: (u32, u32), quick: bool) -> Result<()> {
    let (far, segments) = if quick { (4, 64) } else { (12, 128) };
    let before = parse(&lod_scene(far, segments, big), "level of detail")?;
    let each: Vec<(usize, u32)> = (0..=far).map(|i| (i, segments)).collect();
    // The segment counts the sweep measures, as `render --max-rmse` takes them.
    let grid = crate::lab::bench::sweep::SweepConfig::full().sphere_segments;
    let fewer = crate::lab::quality::level_of_detail(&before, &each, &grid)?;
    let mut after = before.clone();
    crate::lab::quality::set_each(&mut after, &fewer);
    let far_segments = fewer.get(1).map_or(segments, |&(_, n)| n);
    out.push(Experiment {
        skip: "level of detail (render --max-rmse)",
        scene: format!(
            "a sphere near the eye and {far} far ones, {segments} segments each before, the far ones {far_segments} after, phong, {}x{}",
            big.0, big.1
        ),
        loaded: LoadedScene::load(before)?,
        mode: with(|_| {}),
        after: Some(LoadedScene::load(after)?),
    });
    Ok(())
}

/// Adds one experiment to `out`.
fn push(
    out: &mut Vec<Experiment>,
    skip: &'static str,
    scene: String,
    loaded: LoadedScene,
    mode: Mode,
) {
    out.push(Experiment {
        skip,
        scene,
        loaded,
        mode,
        after: None,
    });
}

/// The control (nothing skipped either way), then each shader specialisation, at `big`.
fn specialisation_experiments(out: &mut Vec<Experiment>, big: (u32, u32)) -> Result<()> {
    let size_label = format!("{}x{}", big.0, big.1);
    let all_specialisations = |s: &mut Skips| {
        s.specialise_texture = false;
        s.specialise_specular = false;
        s.specialise_light_count = false;
        s.specialise_directional = false;
        s.specialise_falloff = false;
    };
    push(
        out,
        "none (control: the same before and after, the noise floor)",
        format!("bunny, phong, {size_label}"),
        LoadedScene::load(bunny(ShadingModel::Phong, big))?,
        Mode::Skips(Skips::default(), Skips::default()),
    );
    for shading in [ShadingModel::Phong, ShadingModel::Gouraud] {
        push(
            out,
            "specialised variant vs the general shader (no texture, no specular, 1 light)",
            format!("bunny, specular 0, {shading}, {size_label}"),
            LoadedScene::load(unspecular(bunny(shading, big)))?,
            with(all_specialisations),
        );
        push(
            out,
            "no texture: no sampler, no texcoord",
            format!("bunny, {shading}, {size_label}"),
            LoadedScene::load(bunny(shading, big))?,
            with(|s| s.specialise_texture = false),
        );
        push(
            out,
            "zero specular: NO_SPECULAR",
            format!("bunny, specular 0, {shading}, {size_label}"),
            LoadedScene::load(unspecular(bunny(shading, big)))?,
            with(|s| s.specialise_specular = false),
        );
        push(
            out,
            "one light: LIGHT_COUNT 1, not 8",
            format!("bunny, {shading}, {size_label}"),
            LoadedScene::load(bunny(shading, big))?,
            with(|s| s.specialise_light_count = false),
        );
        push(
            out,
            "directional only: LIGHTS_DIRECTIONAL",
            format!("bunny, directional light, {shading}, {size_label}"),
            LoadedScene::load(directional(bunny(shading, big)))?,
            with(|s| s.specialise_directional = false),
        );
        push(
            out,
            "no cone or attenuation: no LIGHT_FALLOFF",
            format!("bunny, {shading}, {size_label}"),
            LoadedScene::load(bunny(shading, big))?,
            with(|s| s.specialise_falloff = false),
        );
    }
    Ok(())
}

/// Back-face and frustum culling, and the front-to-back draw order.
fn culling_experiments(out: &mut Vec<Experiment>, big: (u32, u32), quick: bool) -> Result<()> {
    let size_label = format!("{}x{}", big.0, big.1);
    push(
        out,
        "back-face culling (closed mesh)",
        format!("bunny, phong, {size_label}"),
        LoadedScene::load(bunny(ShadingModel::Phong, big))?,
        with(|s| s.cull_back_faces = false),
    );
    let sphere_segments = if quick { 64 } else { 512 };
    let mut sphere =
        crate::lab::accuracy::sphere_scene(sphere_segments, ShadingModel::Gouraud, 256)?;
    sphere.output.width = big.0;
    sphere.output.height = big.1;
    push(
        out,
        "back-face culling (closed mesh)",
        format!("sphere {sphere_segments} segments, gouraud, {size_label}"),
        LoadedScene::load(sphere)?,
        with(|s| s.cull_back_faces = false),
    );
    let (cols, rows) = if quick { (6, 3) } else { (21, 9) };
    push(
        out,
        "frustum culling",
        format!(
            "{} spheres of 64 segments, {} in view, gouraud, {size_label}",
            cols * rows,
            "about half"
        ),
        LoadedScene::load(parse(
            &grid_scene(
                "primitive = \"sphere\"\nsegments = 64\nrings = 32",
                (cols, rows),
                1.1,
                0.4,
                6.0,
                big,
                ShadingModel::Gouraud,
            ),
            "frustum grid",
        )?)?,
        with(|s| s.frustum_cull = false),
    );
    let stack = if quick { 3 } else { 6 };
    push(
        out,
        "front-to-back order",
        format!("{stack} overlapping spheres listed far to near, phong, {size_label}"),
        LoadedScene::load(parse(&depth_stack(stack, big), "depth stack")?)?,
        with(|s| s.front_to_back = false),
    );
    Ok(())
}

/// Occlusion queries (objects behind a wall, and the same with nothing hidden) and the
/// depth pre-pass (nested shells, and the depth stack that front-to-back order already
/// fixes).
fn hidden_experiments(out: &mut Vec<Experiment>, big: (u32, u32), quick: bool) -> Result<()> {
    let size_label = format!("{}x{}", big.0, big.1);
    let (grid, segments) = if quick { ((3, 2), 64) } else { ((6, 4), 128) };
    let count = grid.0 * grid.1;
    let queries = |s: &mut Skips, on: bool| s.occlusion_queries = on;
    for (wall_z, what) in [
        (1.0, "all hidden behind a wall"),
        (-1.0, "a wall behind them, none hidden"),
    ] {
        push(
            out,
            "occlusion queries",
            format!("{count} spheres of {segments} segments, {what}, phong, {size_label}"),
            LoadedScene::load(parse(&wall_scene(grid, segments, wall_z, big), "wall")?)?,
            toggle(queries),
        );
    }
    let prepass = |s: &mut Skips, on: bool| s.depth_prepass = on;
    let shells = 8;
    let stack = if quick { 3 } else { 6 };
    let scenes = [
        (
            nested_shells(shells, true, big),
            format!("{shells} nested spheres listed inside out"),
        ),
        (
            nested_shells(shells, false, big),
            format!("{shells} nested spheres listed outside in"),
        ),
        (
            depth_stack(stack, big),
            format!("{stack} overlapping spheres, drawn near to far"),
        ),
    ];
    for (text, what) in scenes {
        let scene = LoadedScene::load(parse(&text, "pre-pass")?)?;
        let (rule, applies) = prepass_rule(&scene);
        // Where the rule declines, what the pre-pass would cost there.
        let (skip, mode) = if applies {
            ("depth pre-pass", toggle(prepass))
        } else {
            (
                "depth pre-pass, forced where its rule declines",
                Mode::ForcedPrepass,
            )
        };
        push(
            out,
            skip,
            format!("{what} ({rule}), phong, {size_label}"),
            scene,
            mode,
        );
    }
    Ok(())
}

/// What the pre-pass rule ([`crate::scene::skip::depth_prepass`]) says of `scene` under
/// the default skips: its estimated overdraw and verdict, and whether it applies.
fn prepass_rule(scene: &LoadedScene) -> (String, bool) {
    let frame = crate::scene::frame::FrameUniforms::new(&scene.scene);
    let skips = Skips::default();
    let coverage = crate::scene::skip::scene_coverage(scene, &skips, &frame);
    let order = crate::scene::skip::draw_order(scene, &skips, &frame);
    let applies = crate::scene::skip::depth_prepass(&skips, &coverage, &order);
    let text = format!(
        "estimated overdraw {:.1}, rule: {}",
        crate::scene::skip::overdraw(&coverage),
        if applies { "pre-pass" } else { "none" }
    );
    (text, applies)
}

/// State changes made only when needed, and no readback.
fn state_experiments(out: &mut Vec<Experiment>, big: (u32, u32), quick: bool) -> Result<()> {
    let size_label = format!("{}x{}", big.0, big.1);
    let (n, m) = if quick { (5, 5) } else { (25, 20) };
    push(
        out,
        "uniforms and state set only when they change",
        format!("{} small cubes, gouraud, 256x192", n * m),
        LoadedScene::load(parse(
            &grid_scene(
                "primitive = \"cube\"",
                (n, m),
                0.3,
                0.1,
                8.0,
                (256, 192),
                ShadingModel::Gouraud,
            ),
            "cube grid",
        )?)?,
        with(|s| s.redundant_state = false),
    );
    push(
        out,
        "uniforms and state set only when they change",
        format!("bunny, phong, {size_label}"),
        LoadedScene::load(bunny(ShadingModel::Phong, big))?,
        with(|s| s.redundant_state = false),
    );
    push(
        out,
        "no readback when no image is asked for",
        format!("bunny, phong, {size_label}"),
        LoadedScene::load(bunny(ShadingModel::Phong, big))?,
        Mode::Readback,
    );
    Ok(())
}

/// Times `frames` frames of `scene` under `skips` with `extra`, after `warmup`; returns
/// the times and the image.
fn frames(
    renderer: &mut Renderer,
    scene: &LoadedScene,
    skips: Skips,
    extra: Extra,
    warmup: usize,
    frames: usize,
) -> Result<(Vec<Duration>, image::RgbaImage)> {
    renderer.set_skips(skips);
    let gpu = renderer.upload(scene, ColorFormat::Rgba8);
    renderer.set_skips(Skips::default());
    let mut gpu = gpu?;
    if extra == Extra::Prepass {
        gpu.force_prepass();
    }
    let readback = extra == Extra::Readback;
    for _ in 0..warmup {
        renderer.draw(&gpu)?;
        renderer.finish();
    }
    let mut times = Vec::with_capacity(frames);
    for _ in 0..frames {
        let start = Instant::now();
        renderer.draw(&gpu)?;
        if readback {
            std::hint::black_box(gpu.framebuffer()?.read_rgba8()?);
        } else {
            renderer.finish();
        }
        times.push(start.elapsed());
    }
    renderer.draw(&gpu)?;
    Ok((times, gpu.framebuffer()?.read_rgba8()?))
}

/// Runs every experiment: `rounds` alternations of `per_round` frames before and after.
pub(crate) fn run(
    renderer: &mut Renderer,
    quick: bool,
    progress: impl FnMut(usize, usize, &str),
) -> Result<Vec<Measurement>> {
    run_matching(renderer, quick, "", progress)
}

/// The specialised variant against the general shader on the untextured, specular-free
/// bunny with Phong shading (a target of the issue).
pub(crate) fn specialised_vs_general(renderer: &mut Renderer, quick: bool) -> Result<Measurement> {
    run_matching(renderer, quick, "specialised variant", |_, _, _| {})?
        .into_iter()
        .next()
        .ok_or_else(|| crate::Error::invalid("bench", "no such experiment"))
}

/// Runs the experiments whose skip starts with `prefix` (all for "").
fn run_matching(
    renderer: &mut Renderer,
    quick: bool,
    prefix: &str,
    mut progress: impl FnMut(usize, usize, &str),
) -> Result<Vec<Measurement>> {
    let (rounds, per_round) = if quick { (1, 3) } else { (4, 12) };
    let list: Vec<Experiment> = experiments(quick)?
        .into_iter()
        .filter(|e| e.skip.starts_with(prefix))
        .collect();
    let total = list.len();
    let mut out = Vec::with_capacity(total);
    for e in list {
        let d = Skips::default();
        let (before, after, extra_before, extra_after) = match e.mode {
            Mode::Skips(b, a) => (b, a, Extra::None, Extra::None),
            Mode::Readback => (d, d, Extra::Readback, Extra::None),
            Mode::ForcedPrepass => (d, d, Extra::None, Extra::Prepass),
        };
        let (mut tb, mut ta) = (Vec::new(), Vec::new());
        let mut max_diff = 0;
        for _ in 0..rounds {
            let (t, img_b) = frames(renderer, &e.loaded, before, extra_before, 2, per_round)?;
            tb.extend(t);
            let drawn_after = e.after.as_ref().unwrap_or(&e.loaded);
            let (t, img_a) = frames(renderer, drawn_after, after, extra_after, 2, per_round)?;
            ta.extend(t);
            max_diff = img_a
                .as_raw()
                .iter()
                .zip(img_b.as_raw())
                .map(|(x, y)| x.abs_diff(*y))
                .fold(max_diff, u8::max);
        }
        out.push(Measurement {
            skip: e.skip.to_owned(),
            scene: e.scene,
            before: FrameStats::from_times(tb),
            after: FrameStats::from_times(ta),
            max_diff,
        });
        progress(out.len(), total, e.skip);
    }
    Ok(out)
}

/// The normal matrix of a rotation times a uniform scale: nanoseconds per call of
/// `normal_matrix` (singularity test, inverse, transpose) and of the skip it could take
/// (test for a rotation times a uniform scale s, then M / s^2).
pub(crate) fn normal_matrix_ns(calls: usize) -> (f64, f64) {
    let models: Vec<DMat4> = (0..64)
        .map(|i| {
            DMat4::from_scale_rotation_translation(
                DVec3::splat(0.5 + f64::from(i) / 64.0),
                DQuat::from_euler(glam::EulerRot::XYZ, 0.1 * f64::from(i), 0.3, 0.7),
                DVec3::new(f64::from(i), 0.0, 1.0),
            )
        })
        .collect();
    let time = |f: &dyn Fn(&DMat4) -> DMat3| {
        let start = Instant::now();
        let mut acc = 0.0;
        for k in 0..calls {
            acc += f(std::hint::black_box(&models[k % models.len()])).x_axis.x;
        }
        std::hint::black_box(acc);
        start.elapsed().as_secs_f64() * 1e9 / calls as f64
    };
    let skipped = |m: &DMat4| {
        let m3 = DMat3::from_mat4(*m);
        match crate::scene::skip::uniform_scale(&m3) {
            Some(s) => m3 * (1.0 / (s * s)),
            None => crate::scene::frame::normal_matrix(m),
        }
    };
    let (mut before, mut after) = (Vec::new(), Vec::new());
    for _ in 0..5 {
        before.push(time(&crate::scene::frame::normal_matrix));
        after.push(time(&skipped));
    }
    let median = |mut v: Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    (median(before), median(after))
}

/// The noise floor of a run: the control's |gain| (the same skips before and after), at
/// least 3%.
pub(crate) fn noise_floor(measurements: &[Measurement]) -> f64 {
    measurements
        .iter()
        .find(|m| m.skip.starts_with("none (control"))
        .map_or(0.0, |m| m.gain().abs())
        .max(0.03)
}

/// The Markdown table of the measurements, with the normal-matrix line; "verdict" holds a
/// gain against the run's noise floor ([`noise_floor`]).
pub(crate) fn table(measurements: &[Measurement], normal: (f64, f64)) -> String {
    let noise = noise_floor(measurements);
    let verdict = |gain: f64| {
        if gain > noise {
            "faster"
        } else if gain < -noise {
            "slower"
        } else {
            "no measurable gain"
        }
    };
    let mut s = String::from(
        "| skip | scene | before ms | after ms | gain | verdict | image diff LSB |\n\
         |---|---|---:|---:|---:|---|---:|\n",
    );
    for m in measurements {
        let control = m.skip.starts_with("none (control");
        let _ = writeln!(
            s,
            "| {} | {} | {:.3} | {:.3} | {:+.1}% | {} | {} |",
            m.skip,
            m.scene,
            ms(m.before.median),
            ms(m.after.median),
            100.0 * m.gain(),
            if control {
                "noise floor"
            } else {
                verdict(m.gain())
            },
            m.max_diff
        );
    }
    let g = 1.0 - normal.1 / normal.0;
    let _ = writeln!(
        s,
        "| no normal-matrix inverse (rotation x uniform scale; not applied) | CPU, per object per upload or move | {:.1} ns | {:.1} ns | {:+.1}% | {} | - |",
        normal.0,
        normal.1,
        100.0 * g,
        if g > 0.03 {
            "faster"
        } else {
            "slower: not applied"
        }
    );
    let _ = writeln!(
        s,
        "\nNoise floor of this run: {:.1}% (the control's difference, at least 3%); a gain \
         within it is reported as no measurable gain.",
        100.0 * noise
    );
    s
}
