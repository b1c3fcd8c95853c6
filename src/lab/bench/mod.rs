//! Benchmarks: frame timing (wall clock around `glFinish`, the only clock that is right on
//! llvmpipe, whose `GL_TIME_ELAPSED` query reports microseconds for frames of
//! milliseconds), the time-against-error sweep and its Pareto frontier, the before/after
//! measurements of each skip, scaling, and the report files.

pub(crate) mod cold;
pub(crate) mod fixed;
pub(crate) mod frontier;
pub(crate) mod meshes;
pub(crate) mod meshgen;
pub(crate) mod plot;
pub(crate) mod report;
pub(crate) mod scaling;
pub(crate) mod skip_scenes;
pub(crate) mod skips;
pub(crate) mod sweep;
pub(crate) mod throughput;

use std::time::{Duration, Instant};

use crate::backend::opengl::{GpuScene, Renderer};
use crate::error::Result;
use crate::gl::{ColorFormat, TimerQuery};
use crate::scene::lighting::{ReflectionModel, ShadingModel};
use crate::scene::load::LoadedScene;

/// Summary of a run of frames.
#[derive(Clone, Copy, Debug)]
pub(crate) struct FrameStats {
    /// Frames timed (after the warm-up).
    pub frames: usize,
    /// Median frame time.
    pub median: Duration,
    /// 10th percentile.
    pub p10: Duration,
    /// 90th percentile.
    pub p90: Duration,
}

impl FrameStats {
    /// Statistics of a set of frame times (at least one).
    pub(crate) fn from_times(mut times: Vec<Duration>) -> Self {
        times.sort_unstable();
        let at = |q: f64| times[((times.len() - 1) as f64 * q).round() as usize];
        FrameStats {
            frames: times.len(),
            median: at(0.5),
            p10: at(0.1),
            p90: at(0.9),
        }
    }
}

/// Times `frames` frames of `scene` after `warmup` untimed ones: each frame is clear, draw
/// and `glFinish`, timed by wall clock; no readback.
pub(crate) fn time_frames(
    renderer: &mut Renderer,
    scene: &LoadedScene,
    warmup: usize,
    frames: usize,
) -> Result<FrameStats> {
    let gpu = renderer.upload(scene, ColorFormat::Rgba8)?;
    Ok(time_uploaded(renderer, &gpu, &Timing::frames(warmup, frames), None)?.0)
}

/// How many frames a measurement takes: `warmup` untimed, then timed frames until both
/// `min_frames` and `budget` are reached, or `max_frames`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Timing {
    /// Untimed frames first (shader compilation on first use, caches).
    pub warmup: usize,
    /// Timed frames at least.
    pub min_frames: usize,
    /// Timed frames at most.
    pub max_frames: usize,
    /// Keep timing until this much wall time is spent (or `max_frames`).
    pub budget: Duration,
}

impl Timing {
    /// A fixed number of frames.
    pub(crate) fn frames(warmup: usize, frames: usize) -> Self {
        Timing {
            warmup,
            min_frames: frames.max(1),
            max_frames: frames.max(1),
            budget: Duration::ZERO,
        }
    }
}

/// Times frames of an uploaded scene (clear, draw, `glFinish`; no readback). With
/// `timer`, each timed frame is also bracketed by a `GL_TIME_ELAPSED` query, whose median
/// is returned second (only meaningful where [`crate::gl::timer_queries_valid`]).
pub(crate) fn time_uploaded(
    renderer: &mut Renderer,
    gpu: &GpuScene,
    timing: &Timing,
    timer: Option<&TimerQuery>,
) -> Result<(FrameStats, Option<Duration>)> {
    for _ in 0..timing.warmup {
        renderer.draw(gpu)?;
        renderer.finish();
    }
    let mut times = Vec::with_capacity(timing.max_frames.max(1));
    let mut gpu_times = Vec::new();
    let start_all = Instant::now();
    while times.len() < timing.max_frames.max(1)
        && (times.len() < timing.min_frames.max(1) || start_all.elapsed() < timing.budget)
    {
        let start = Instant::now();
        if let Some(t) = timer {
            t.begin();
        }
        renderer.draw(gpu)?;
        if let Some(t) = timer {
            t.end();
        }
        renderer.finish();
        times.push(start.elapsed());
        if let Some(t) = timer {
            gpu_times.push(t.elapsed()?);
        }
    }
    let gpu_median = (!gpu_times.is_empty()).then(|| FrameStats::from_times(gpu_times).median);
    Ok((FrameStats::from_times(times), gpu_median))
}

/// Milliseconds of a duration, for tables.
pub(crate) fn ms(d: Duration) -> f64 {
    d.as_secs_f64() * 1e3
}

/// The six combinations of the tutorial, in the order the docs show them.
pub(crate) fn six_combinations() -> [(ShadingModel, ReflectionModel); 6] {
    let mut out = [(ShadingModel::Flat, ReflectionModel::Phong); 6];
    let mut i = 0;
    for r in [ReflectionModel::Phong, ReflectionModel::BlinnPhong] {
        for s in [
            ShadingModel::Flat,
            ShadingModel::Gouraud,
            ShadingModel::Phong,
        ] {
            out[i] = (s, r);
            i += 1;
        }
    }
    out
}

/// A progress bar on stderr (hidden when stderr is not a terminal).
pub(crate) fn progress_bar(total: usize, what: &str) -> indicatif::ProgressBar {
    let bar = indicatif::ProgressBar::new(total as u64);
    let style = indicatif::ProgressStyle::with_template(
        "{prefix} [{bar:30}] {pos}/{len} {elapsed_precise} eta {eta} {msg}",
    )
    .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar())
    .progress_chars("=> ");
    bar.set_style(style);
    bar.set_prefix(what.to_owned());
    bar
}

/// Writes `text` to `dir/name` (creating `dir`), atomically.
pub(crate) fn write_file(
    dir: &std::path::Path,
    name: &str,
    text: &str,
) -> Result<std::path::PathBuf> {
    std::fs::create_dir_all(dir).map_err(|e| crate::Error::io(dir, e))?;
    let path = dir.join(name);
    crate::output::write_atomically(&path, text.as_bytes())?;
    Ok(path)
}

/// The sweep suite: runs the sweep (`--quick`: the small one), writes `sweep.csv`,
/// `sweep.md` (every point), `pareto-<reflection>.png`, `sweep-summary.md` (the section
/// of `BENCHMARKS.md`) into `out`, and the frontier file to `frontier`. Returns the
/// recommendations table, which `bench` prints.
pub(crate) fn sweep_suite(
    renderer: &mut Renderer,
    quick: bool,
    out: &std::path::Path,
    frontier: &std::path::Path,
) -> Result<String> {
    let config = if quick {
        sweep::SweepConfig::quick()
    } else {
        sweep::SweepConfig::full()
    };
    let bar = progress_bar(config.len(), "sweep");
    let started = Instant::now();
    let points = sweep::run(renderer, &config, |_, _, label| {
        bar.set_message(label.to_owned());
        bar.inc(1);
    })?;
    bar.finish_and_clear();
    let elapsed = started.elapsed();
    let info = renderer.info();
    write_file(out, "sweep.csv", &report::csv(&points))?;
    write_file(out, "sweep.md", &report::table(&points))?;
    let mut charts = Vec::new();
    for r in &config.reflections {
        let name = format!("pareto-{r}.png");
        report::chart(&points, *r, &out.join(&name))?;
        charts.push((r, name));
    }
    let front = frontier::Frontier::from_sweep(&info.renderer, &points);
    if let Some(dir) = frontier.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| crate::Error::io(dir, e))?;
    }
    crate::output::write_atomically(frontier, front.to_toml().as_bytes())?;
    let recommendations = report::recommendations(&points);
    let t = &config.timing;
    let mut md = format!(
        "## Time against error (sweep)\n\n\
         `blinn-phong bench{}`: {} points (shading x reflection x tessellation x size) in \
         {:.0} s. Each point: {} warm-up frames, then timed frames (clear + draw + glFinish, \
         no readback) until {} frames and {} ms, at most {}; the median. Error: one frame \
         read back and compared with the exact image: the analytic sphere or torus \
         (`--backend analytic`, exact surface and normals, lit per pixel; silhouette pixels \
         masked), and for the bunny, which has no exact surface, the f64 reference \
         renderer's Phong shading of the same mesh (so its error is interpolation error \
         only). RMSE and max in LSB, FLIP mean in [0, 1], \"peak\" = the largest channel \
         error at the exact image's highlight peak. Every point: [`{}`]({}) and [`{}`]({}).\n\n",
        if quick { " --quick" } else { "" },
        points.len(),
        elapsed.as_secs_f64(),
        t.warmup,
        t.min_frames,
        t.budget.as_millis(),
        t.max_frames,
        out.join("sweep.md").display(),
        out.join("sweep.md").display(),
        out.join("sweep.csv").display(),
        out.join("sweep.csv").display(),
    );
    md.push_str(
        "### Cheapest configuration within an error budget\n\n\
         Per model, size and reflection model (the reflection model changes the picture, not \
         its accuracy, so it is the user's choice, not a trade-off): the fastest measured \
         configuration whose RMSE is within the budget. `render --max-rmse X` takes the \
         frame times of `assets/frontier.toml` (written by this run) to try its candidates \
         cheapest first, and measures their error on the scene itself (the next section).\n\n",
    );
    md.push_str(&recommendations);
    for (r, name) in &charts {
        let _ = std::fmt::Write::write_fmt(
            &mut md,
            format_args!(
                "\n![median frame time against RMSE, {r}]({})\n\n\
                 Median frame time (x, log) against RMSE (y, log; 0 drawn at 0.01) for {r}: \
                 red flat, green Gouraud, blue Phong, each line from coarse to fine \
                 tessellation; the black line joins the Pareto frontier.\n",
                out.join(name).display()
            ),
        );
    }
    write_file(out, "sweep-summary.md", &md)?;
    Ok(recommendations)
}

/// The skips suite: every skip before and after, in one run; writes `skips.md` (the
/// section of `BENCHMARKS.md`) into `out` and returns its table.
pub(crate) fn skips_suite(
    renderer: &mut Renderer,
    quick: bool,
    out: &std::path::Path,
) -> Result<String> {
    let bar = progress_bar(0, "skips");
    let measurements = skips::run(renderer, quick, |done, total, label| {
        bar.set_length(total as u64);
        bar.set_position(done as u64);
        bar.set_message(label.to_owned());
    })?;
    bar.finish_and_clear();
    let normal = skips::normal_matrix_ns(if quick { 10_000 } else { 2_000_000 });
    let table = skips::table(&measurements, normal);
    let md = format!(
        "## Skipping what a scene does not need\n\n\
         `blinn-phong bench --suite skips{}`: each skip measured against its absence in one \
         run, on a scene that has something to skip. Before and after alternate in rounds \
         (so that a change in the machine's load falls on both); each cell is the median \
         frame time (clear + draw + glFinish) over every round. \"image diff\" is the \
         largest channel difference between the before and after images: every skip \
         leaves the image as it was, but level of detail, which `render --max-rmse` keeps \
         only where the scene so drawn is measured within the budget. Occlusion queries and the depth pre-pass apply where \
         a rule says (`src/scene/skip/occlusion.rs`); each is measured where its rule \
         applies and where it does not, or where it would lose. On llvmpipe, a tiled \
         software rasteriser that bins a whole frame before it draws, the queries' results \
         are read once per frame, after every query: one flush of the frame so far. The \
         machine is shared with other builds while the suite runs: the control row gives \
         the noise floor of the run.\n\n{table}",
        if quick { " --quick" } else { "" }
    );
    write_file(out, "skips.md", &md)?;
    Ok(table)
}

/// The scaling suite: frame time against triangles and pixels, memory against
/// triangles; writes `scaling.png` and `scaling.md` into `out` and returns the slopes.
pub(crate) fn scaling_suite(
    renderer: &mut Renderer,
    quick: bool,
    out: &std::path::Path,
) -> Result<String> {
    let bar = progress_bar(0, "scaling");
    let steps = scaling::segment_steps(quick).len() * 2 + if quick { 6 } else { 12 };
    bar.set_length(steps as u64);
    let tris = scaling::triangles(renderer, quick, |label| {
        bar.inc(1);
        bar.set_message(label.to_owned());
    })?;
    let pix = scaling::pixels(renderer, quick, |label| {
        bar.inc(1);
        bar.set_message(label.to_owned());
    })?;
    bar.finish_and_clear();
    std::fs::create_dir_all(out).map_err(|e| crate::Error::io(out, e))?;
    let md = scaling::report(&tris, &pix, out, out)?;
    write_file(out, "scaling.md", &md)?;
    Ok(md
        .lines()
        .filter(|l| l.starts_with("- "))
        .map(|l| format!("{l}\n"))
        .collect())
}

/// The batch-throughput suite: a 36-frame turntable of the default scene at 1024x768
/// (`quick`: 6 frames at 256x192), the plain loop against the pipelined one, to numbered
/// PNGs and to a GIF, with the render-only and encode-only times per frame that bound it.
/// Writes `turntable.md` into `out` and returns its table.
pub(crate) fn turntable_suite(
    renderer: &mut Renderer,
    quick: bool,
    out: &std::path::Path,
) -> Result<String> {
    use crate::backend::opengl::turntable::{Sink, frame_path};
    let (frames, size) = if quick {
        (6, (256, 192))
    } else {
        (36, (1024, 768))
    };
    let (loaded, dir) = bunny_and_scratch(size, "turntable")?;
    let result = (|| -> Result<String> {
        let (render_ms, read_ms, encode_ms) = stage_times(renderer, &loaded, frames, &dir)?;
        let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
        let mut rows = Vec::new();
        let bar = progress_bar(4, "turntable");
        for (sink_name, sink, rounds) in [
            (
                "PNGs",
                Sink::Pngs(dir.join("out.png")),
                if quick { 1 } else { 5 },
            ),
            ("GIF", Sink::Gif(dir.join("spin.gif")), 1),
        ] {
            let (plain, piped) = turntable_fps(renderer, &loaded, &sink, frames, rounds)?;
            bar.inc(2);
            rows.push((sink_name, plain, piped));
        }
        bar.finish_and_clear();
        // The frames are the same either way; check one.
        let a = crate::scene::mesh::load_texture(&frame_path(&dir.join("out.png"), frames / 2))?;
        let c = cores.max(1) as f64;
        let ideal = 1e3 / (render_ms + read_ms).max(encode_ms / c);
        let busy = 1e3 * c / (c * (render_ms + read_ms) + encode_ms);
        let mut t = String::from(
            "| output | plain frames/s | pipelined frames/s | speed-up |\n|---|---:|---:|---:|\n",
        );
        for (name, plain, piped) in &rows {
            t.push_str(&format!(
                "| {frames} frames, {name} | {plain:.1} | {piped:.1} | {:.2}x |\n",
                piped / plain
            ));
        }
        t.push_str(&format!(
            "\nPer frame (PNG), each measured alone: render {render_ms:.2} ms (turn + draw + \
             glFinish), read {read_ms:.2} ms (glReadPixels into memory), encode + write \
             {encode_ms:.2} ms (RGB conversion, PNG encoding, write, rename). Plain loop \
             bound: {:.1} frames/s (1 / (render + read + encode)). Pipelined bounds on {cores} \
             cores: {ideal:.1} frames/s if rendering left the cores to the encoders \
             (1 / max(render + read, encode / cores)), {busy:.1} frames/s if rendering kept \
             every core busy (cores / (cores x (render + read) + encode)). Frame {} is {}x{} \
             in both loops.\n",
            1e3 / (render_ms + read_ms + encode_ms),
            frames / 2,
            a.width(),
            a.height()
        ));
        Ok(t)
    })();
    let _ = std::fs::remove_dir_all(&dir);
    let table = result?;
    let md = format!(
        "## Batch throughput: turntable\n\n\
         `blinn-phong render --frames {frames} -o out.png` (and `-o spin.gif`) on the default \
         scene at {}x{}: each frame turns the bunny 360/{frames} degrees about Y, draws, reads \
         back and encodes. The plain loop (`--plain`) does these one after the other; the \
         pipelined loop reads back through 3 pixel buffer objects in flight and encodes on \
         {} worker threads, writing each PNG (or quantizing each GIF frame, the GIF being \
         written in order by another thread) while the next frames render. Measured by \
         `blinn-phong bench --suite turntable`, both loops alternating in one run (median \
         of 5 runs each for PNGs). Each PNG is written as `render` writes it: to an anonymous \
         file, then named (an atomic rename, no fsync). The bound is the CPU: llvmpipe \
         renders on both cores, so on 2 cores the pipelined loop can at best share them \
         between rendering and encoding.\n\n{table}",
        size.0,
        size.1,
        crate::backend::opengl::turntable::Turntable::pipelined(frames).encoders,
    );
    write_file(out, "turntable.md", &md)?;
    Ok(table)
}

/// The bundled default scene (the bunny) at `size`, loaded, and a scratch folder for this
/// process in the temporary directory, `blinn-phong-TAG-PID` (the caller removes it).
fn bunny_and_scratch(size: (u32, u32), tag: &str) -> Result<(LoadedScene, std::path::PathBuf)> {
    let mut scene = crate::scene::Scene::bundled_default();
    scene.output.width = size.0;
    scene.output.height = size.1;
    let loaded = LoadedScene::load(scene)?;
    let dir = std::env::temp_dir().join(format!("blinn-phong-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).map_err(|e| crate::Error::io(&dir, e))?;
    Ok((loaded, dir))
}

/// The median per-frame times, in ms, of the turntable's stages measured alone: render
/// (turn, draw, glFinish) over `frames` frames, then read back, and encode + write into
/// `dir` (one frame, several times).
fn stage_times(
    renderer: &mut Renderer,
    loaded: &LoadedScene,
    frames: usize,
    dir: &std::path::Path,
) -> Result<(f64, f64, f64)> {
    // Render alone: turn, draw, glFinish.
    let mut gpu = renderer.upload(loaded, ColorFormat::Rgba8)?;
    let mut render_times = Vec::new();
    for _ in 0..3 {
        renderer.draw(&gpu)?;
        renderer.finish();
    }
    for i in 0..frames {
        let start = Instant::now();
        for (k, o) in loaded.objects.iter().enumerate() {
            gpu.set_model(
                k,
                &crate::backend::opengl::turntable::turned(&o.model, i, frames),
            );
        }
        renderer.draw(&gpu)?;
        renderer.finish();
        render_times.push(start.elapsed());
    }
    // Read alone, and encode + write alone (one frame, several times).
    let mut read_times = Vec::new();
    let mut encode_times = Vec::new();
    let image = gpu.framebuffer()?.read_rgba8()?;
    for i in 0..5 {
        let start = Instant::now();
        std::hint::black_box(gpu.framebuffer()?.read_rgba8()?);
        read_times.push(start.elapsed());
        let start = Instant::now();
        crate::output::write_png(&dir.join(format!("encode-{i}.png")), &image)?;
        encode_times.push(start.elapsed());
    }
    drop(gpu);
    let render_ms = ms(FrameStats::from_times(render_times).median);
    let read_ms = ms(FrameStats::from_times(read_times).median);
    let encode_ms = ms(FrameStats::from_times(encode_times).median);
    Ok((render_ms, read_ms, encode_ms))
}

/// Frames per second of the plain and the pipelined turntable, each the median of `rounds`
/// runs alternating with the other's (after one untimed run of each).
fn turntable_fps(
    renderer: &mut Renderer,
    loaded: &LoadedScene,
    sink: &crate::backend::opengl::turntable::Sink,
    frames: usize,
    rounds: usize,
) -> Result<(f64, f64)> {
    use crate::backend::opengl::turntable::{Turntable, run};
    let (plain, piped) = (Turntable::plain(frames), Turntable::pipelined(frames));
    run(renderer, loaded, sink, &plain)?;
    run(renderer, loaded, sink, &piped)?;
    let (mut a, mut b) = (Vec::new(), Vec::new());
    for _ in 0..rounds.max(1) {
        a.push(run(renderer, loaded, sink, &plain)?.elapsed);
        b.push(run(renderer, loaded, sink, &piped)?.elapsed);
    }
    let fps = |t: Vec<Duration>| frames as f64 / FrameStats::from_times(t).median.as_secs_f64();
    Ok((fps(a), fps(b)))
}

/// One row of the targets table: the target, what was measured, the verdict.
type TargetRow = (String, String, String);

/// The targets on this machine, each measured in this run (the end-to-end
/// `render` time is measured by `scripts/benchmarks.sh`, from outside the process).
/// Writes `targets.md` into `out` and returns its table.
pub(crate) fn targets_suite(
    renderer: &mut Renderer,
    quick: bool,
    out: &std::path::Path,
) -> Result<String> {
    let size = if quick { (256, 192) } else { (1024, 768) };
    let bar = progress_bar(4, "targets");
    let mut rows = phong_targets(renderer, size, quick, &bar)?;
    rows.push(specialisation_target(renderer, quick)?);
    bar.inc(1);
    rows.push(turntable_target(renderer, size, quick)?);
    bar.inc(1);
    rows.push(throughput::bound_target(renderer, size, quick)?);
    rows.push(throughput::gif_target(renderer, size, quick)?);
    bar.finish_and_clear();
    let exe = std::env::current_exe().map_err(|e| crate::Error::io("the running program", e))?;
    rows.push(throughput::batch_target(&exe, quick)?);
    rows.push(fixed::target(renderer, size, quick)?);
    // The big-model rows: each model a `render` process, f3d beside it under Xvfb.
    rows.extend(meshes::target_rows(out, quick)?);
    let t = target_table(&rows);
    let note = "The turntable's speed-up is bounded on 2 cores: llvmpipe renders on both, so \
         when it keeps both busy the pipelined loop can only add the encoders' work to the \
         same cores, at best cores x (render + read + encode) / (cores x (render + read) + \
         encode), about 1.4x with this scene's times (see Batch throughput); the measured \
         speed-up is higher where llvmpipe leaves a core idle (vertex processing, setup). More cores raise the ratio; a \
         cheaper encoder speeds up both loops and lowers it. The pipeline already overlaps \
         every stage (readback, encoding, writing).\n";
    write_file(out, "targets-note.md", note)?;
    write_file(out, "targets.md", &t)?;
    Ok(t)
}

/// `bench --suite fixed-function`: the targets' fixed-function row alone, at the same size.
pub(crate) fn fixed_function_suite(renderer: &mut Renderer, quick: bool) -> Result<String> {
    let size = if quick { (256, 192) } else { (1024, 768) };
    Ok(target_table(&[fixed::target(renderer, size, quick)?]))
}

/// The Markdown table of target rows.
fn target_table(rows: &[TargetRow]) -> String {
    let mut t = String::from("| target | measured | |\n|---|---|---|\n");
    for (target, measured, verdict) in rows {
        t.push_str(&format!("| {target} | {measured} | {verdict} |\n"));
    }
    t
}

/// Phong shading with both reflection models on the bunny at `size`: 60 frames/s.
fn phong_targets(
    renderer: &mut Renderer,
    size: (u32, u32),
    quick: bool,
    bar: &indicatif::ProgressBar,
) -> Result<Vec<TargetRow>> {
    let mut rows = Vec::new();
    for reflection in [ReflectionModel::Phong, ReflectionModel::BlinnPhong] {
        let mut scene = crate::scene::Scene::bundled_default();
        scene.render.shading = ShadingModel::Phong;
        scene.render.reflection = reflection;
        scene.output.width = size.0;
        scene.output.height = size.1;
        let loaded = LoadedScene::load(scene)?;
        let s = time_frames(renderer, &loaded, 10, if quick { 5 } else { 60 })?;
        let fps = 1.0 / s.median.as_secs_f64();
        rows.push((
            format!(
                "Phong shading, {reflection}, bunny {}x{}: >= 60 frames/s",
                size.0, size.1
            ),
            format!("{fps:.0} frames/s (median {:.2} ms)", ms(s.median)),
            if fps >= 60.0 { "met" } else { "missed" }.to_owned(),
        ));
        bar.inc(1);
    }
    Ok(rows)
}

/// The specialised variant against the general shader: 15% faster.
fn specialisation_target(renderer: &mut Renderer, quick: bool) -> Result<TargetRow> {
    let m = skips::specialised_vs_general(renderer, quick)?;
    Ok((
        "untextured, specular-free scene: specialised variant >= 15% faster than the general shader".into(),
        format!(
            "{:.2} ms against {:.2} ms: {:.0}% faster ({})",
            ms(m.after.median),
            ms(m.before.median),
            100.0 * m.gain(),
            m.scene
        ),
        if m.gain() >= 0.15 { "met" } else { "missed" }.to_owned(),
    ))
}

/// The pipelined turntable against the plain loop: 1.5 times the frames per second.
fn turntable_target(renderer: &mut Renderer, size: (u32, u32), quick: bool) -> Result<TargetRow> {
    use crate::backend::opengl::turntable::Sink;
    let frames = if quick { 6 } else { 36 };
    let (loaded, dir) = bunny_and_scratch(size, "targets")?;
    let sink = Sink::Pngs(dir.join("out.png"));
    let r = turntable_fps(renderer, &loaded, &sink, frames, if quick { 1 } else { 5 });
    let _ = std::fs::remove_dir_all(&dir);
    let (plain, piped) = r?;
    let ratio = piped / plain;
    Ok((
        format!(
            "turntable of {frames} frames at {}x{}: >= 1.5x the plain loop's frames/s",
            size.0, size.1
        ),
        format!("{piped:.1} against {plain:.1} frames/s: {ratio:.2}x"),
        if ratio >= 1.5 { "met" } else { "missed" }.to_owned(),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn percentiles_of_known_times() {
        let ms = |v: u64| Duration::from_millis(v);
        let s = FrameStats::from_times((1..=11).rev().map(ms).collect());
        assert_eq!(
            (s.frames, s.median, s.p10, s.p90),
            (11, ms(6), ms(2), ms(10))
        );
    }

    #[test]
    fn six_distinct_combinations() {
        let c = six_combinations();
        for i in 0..6 {
            for j in 0..i {
                assert_ne!(c[i], c[j]);
            }
        }
    }
}
