//! The throughput rows of `bench --suite targets`: a batch of scenes in one process against
//! one process per scene, and the GIF turntable against the PNG one. Each pair is measured
//! in alternating rounds (after one untimed run of each), the same work on both sides, and
//! compared as the ratio of the medians.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

use super::{FrameStats, TargetRow, bunny_and_scratch};
use crate::backend::opengl::Renderer;
use crate::backend::opengl::turntable::{self, Sink, Turntable};
use crate::error::{Error, Result};

/// Scene `i` of the batch: one of four shapes (the bundled bunny, a sphere, a torus, a
/// cube), turned by a different angle, 256x256.
fn batch_scene(i: usize) -> String {
    let shape = match i % 4 {
        0 => "primitive = \"bunny\"".to_owned(),
        1 => "primitive = \"sphere\"\nsegments = 64\nrings = 32".to_owned(),
        2 => "primitive = \"torus\"\nsegments = 64\nrings = 32".to_owned(),
        _ => "primitive = \"cube\"".to_owned(),
    };
    format!(
        "[output]\nwidth = 256\nheight = 256\n[[object]]\n{shape}\nrotate_deg = [{}.0, {}.0, 0.0]\n",
        (i * 7) % 60,
        (i * 37) % 360
    )
}

/// Runs `exe` with `args`; an error unless it exits 0.
fn run(exe: &Path, args: &[&std::ffi::OsStr]) -> Result<()> {
    let out = Command::new(exe)
        .args(args)
        .output()
        .map_err(|e| Error::io(exe, e))?;
    if out.status.success() {
        Ok(())
    } else {
        Err(Error::invalid(
            "bench",
            format!(
                "{} failed: {}",
                exe.display(),
                String::from_utf8_lossy(&out.stderr).trim()
            ),
        ))
    }
}

/// `scenes` scene files of 256x256 rendered by one `render --out-dir` against one `render`
/// process each, end to end (process start to the last PNG written): >= 8x.
pub(crate) fn batch_target(exe: &Path, quick: bool) -> Result<TargetRow> {
    let scenes = if quick { 8 } else { 50 };
    let rounds = if quick { 1 } else { 3 };
    let dir = std::env::temp_dir().join(format!("blinn-phong-batch-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let scene_dir = dir.join("scenes");
    std::fs::create_dir_all(&scene_dir).map_err(|e| Error::io(&scene_dir, e))?;
    let mut paths: Vec<PathBuf> = Vec::new();
    for i in 0..scenes {
        let path = scene_dir.join(format!("scene-{i:02}.toml"));
        crate::output::write_atomically(&path, batch_scene(i).as_bytes())?;
        paths.push(path);
    }
    let out = dir.join("out");
    let batch = || -> Result<Duration> {
        let start = Instant::now();
        run(
            exe,
            &[
                "render".as_ref(),
                scene_dir.as_os_str(),
                "--out-dir".as_ref(),
                out.as_os_str(),
            ],
        )?;
        Ok(start.elapsed())
    };
    let processes = || -> Result<Duration> {
        let start = Instant::now();
        for (i, path) in paths.iter().enumerate() {
            let png = out.join(format!("single-{i:02}.png"));
            run(
                exe,
                &[
                    "render".as_ref(),
                    path.as_os_str(),
                    "-o".as_ref(),
                    png.as_os_str(),
                ],
            )?;
        }
        Ok(start.elapsed())
    };
    let measured = alternate(rounds, batch, processes);
    let _ = std::fs::remove_dir_all(&dir);
    let (one, many) = measured?;
    let ratio = many.as_secs_f64() / one.as_secs_f64();
    Ok((
        format!(
            "{scenes} scenes of 256x256: one `render --out-dir` >= 8x faster than {scenes} `render` processes"
        ),
        format!(
            "{:.2} s against {:.2} s (median of {rounds} alternating rounds, end to end): {ratio:.1}x",
            one.as_secs_f64(),
            many.as_secs_f64()
        ),
        if ratio >= 8.0 { "met" } else { "missed" }.to_owned(),
    ))
}

/// The pipelined GIF turntable against the pipelined PNG one, `frames` frames at `size`:
/// >= 0.8x the PNG's frames/s.
pub(crate) fn gif_target(
    renderer: &mut Renderer,
    size: (u32, u32),
    quick: bool,
) -> Result<TargetRow> {
    let frames = if quick { 6 } else { 60 };
    let rounds = if quick { 1 } else { 5 };
    let (loaded, dir) = bunny_and_scratch(size, "gif")?;
    let (gif, png) = (
        Sink::Gif(dir.join("spin.gif")),
        Sink::Pngs(dir.join("f.png")),
    );
    let table = Turntable::pipelined(frames);
    let measured = {
        let renderer = std::cell::RefCell::new(renderer);
        let time = |sink: &Sink| -> Result<Duration> {
            Ok(turntable::run(&mut renderer.borrow_mut(), &loaded, sink, &table)?.elapsed)
        };
        alternate(rounds, || time(&gif), || time(&png))
    };
    let _ = std::fs::remove_dir_all(&dir);
    let (g, p) = measured?;
    let fps = |d: Duration| frames as f64 / d.as_secs_f64();
    let ratio = fps(g) / fps(p);
    Ok((
        format!(
            "GIF turntable of {frames} frames at {}x{}: >= 0.8x the frames/s of the PNG turntable",
            size.0, size.1
        ),
        format!(
            "{:.1} against {:.1} frames/s (pipelined, median of {rounds} alternating rounds): {ratio:.2}x",
            fps(g),
            fps(p)
        ),
        if ratio >= 0.8 { "met" } else { "missed" }.to_owned(),
    ))
}

/// The pipelined PNG turntable of `frames` frames at `size` against the bound that the
/// cores allow when rendering keeps them all busy, cores / (cores x (render + read) +
/// encode), from the stages timed alone (`stage_times`): >= 90% of it. Each round times
/// the stages, then the turntable; the share is the median of the rounds' shares.
pub(crate) fn bound_target(
    renderer: &mut Renderer,
    size: (u32, u32),
    quick: bool,
) -> Result<TargetRow> {
    let frames = if quick { 6 } else { 36 };
    let rounds = if quick { 1 } else { 5 };
    let (loaded, dir) = bunny_and_scratch(size, "bound")?;
    let sink = Sink::Pngs(dir.join("out.png"));
    let table = Turntable::pipelined(frames);
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get()) as f64;
    // (frames/s, the busy bound, the bound with the cores left to the encoders)
    let measured = (|| -> Result<Vec<(f64, f64, f64)>> {
        turntable::run(renderer, &loaded, &sink, &table)?;
        let mut rounds_fps = Vec::new();
        for _ in 0..rounds {
            let (render, read, encode) = super::stage_times(renderer, &loaded, frames, &dir)?;
            let busy = 1e3 * cores / (cores * (render + read) + encode);
            let ideal = 1e3 / (render + read).max(encode / cores);
            let fps = turntable::run(renderer, &loaded, &sink, &table)?.fps();
            rounds_fps.push((fps, busy, ideal));
        }
        Ok(rounds_fps)
    })();
    let _ = std::fs::remove_dir_all(&dir);
    let measured = measured?;
    let median = |mut v: Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    let share = median(measured.iter().map(|m| m.0 / m.1).collect());
    let ideal_share = median(measured.iter().map(|m| m.0 / m.2).collect());
    let fps = median(measured.iter().map(|m| m.0).collect());
    let bound = median(measured.iter().map(|m| m.1).collect());
    let ideal = median(measured.iter().map(|m| m.2).collect());
    Ok((
        format!(
            "pipelined turntable of {frames} frames at {}x{} (PNGs): >= 90% of the bound {cores} cores allow (cores / (cores x (render + read) + encode))",
            size.0, size.1
        ),
        format!(
            "{fps:.1} frames/s against a bound of {bound:.1} (medians of {rounds} rounds, each timing the stages alone, then the turntable): {:.0}% (and {:.0}% of {ideal:.1}, the bound if rendering left the cores to the encoders, 1 / max(render + read, encode / cores))",
            100.0 * share,
            100.0 * ideal_share
        ),
        if share >= 0.9 { "met" } else { "missed" }.to_owned(),
    ))
}

/// The medians of `rounds` timings of `a` and of `b`, alternating, after one untimed run
/// of each.
fn alternate(
    rounds: usize,
    mut a: impl FnMut() -> Result<Duration>,
    mut b: impl FnMut() -> Result<Duration>,
) -> Result<(Duration, Duration)> {
    a()?;
    b()?;
    let (mut ta, mut tb) = (Vec::new(), Vec::new());
    for _ in 0..rounds.max(1) {
        ta.push(a()?);
        tb.push(b()?);
    }
    Ok((
        FrameStats::from_times(ta).median,
        FrameStats::from_times(tb).median,
    ))
}
