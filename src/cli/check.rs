//! `blinn-phong check`: renders scenes, compares each with its baseline, one line per
//! scene; a JUnit file and an HTML report on request; `--update` writes the baselines.
//!
//! Exit status: 0 when every scene passes, 1 when one fails (or has no baseline), 2 on an
//! error (a scene that does not render, a baseline that cannot be read, bad flags), as
//! `compare` does.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::{Mutex, PoisonError};
use std::time::{Duration, Instant};

use clap::{Args, ValueEnum};
use image::RgbaImage;

use crate::backend::Backend;
use crate::gl::DeviceSelector;
use crate::lab::batch::{self, BatchOptions, Shard};
use crate::lab::check::manifest::Manifest;
use crate::lab::check::{Limits, Outcome, Summary, Verdict, html, junit};
use crate::{Error, Result, output};

use super::{OverrideArgs, load_scene, values};

#[derive(Args)]
pub(crate) struct CheckArgs {
    /// Scene files, folders whose `*.toml` files are the scenes (not recursive), or
    /// patterns such as `scenes/*.toml` (as `render` takes them).
    #[arg(required = true, value_name = "SCENES")]
    scenes: Vec<PathBuf>,
    /// The folder of baselines: `DIR/<scene stem>.png`, and the per-scene tolerances in
    /// `DIR/check.toml`.
    #[arg(long, value_name = "DIR")]
    baseline: PathBuf,
    /// Write a JUnit XML file (one testcase per scene).
    #[arg(long, value_name = "FILE")]
    junit: Option<PathBuf>,
    /// Write an HTML report (the images go beside it).
    #[arg(long, value_name = "DIR/index.html")]
    report: Option<PathBuf>,
    /// Write the baselines from this run: all of them, or with `--update=failed` only those
    /// that fail or are missing. Nothing is written when a scene has an error.
    #[arg(long, value_enum, num_args = 0..=1, require_equals = true, default_missing_value = "all")]
    update: Option<Update>,
    /// Check only the K-th of N slices of the scenes (K from 1; by sorted path, every N-th),
    /// as `render --shard` does.
    #[arg(long, value_name = "K/N", value_parser = values::shard)]
    shard: Option<Shard>,
    /// Limit on the largest channel difference (LSB); not judged by default.
    #[arg(long, value_name = "N")]
    max_lsb: Option<u8>,
    /// Limit on the share of compared pixels off by more than 1 LSB (default 0.002).
    #[arg(long, value_name = "X")]
    max_share_over_1: Option<f64>,
    /// Limit on the share of compared pixels off by more than 2 LSB (default 0.001).
    #[arg(long, value_name = "X")]
    max_share_over_2: Option<f64>,
    /// Limit on the RMSE in LSB (default 2).
    #[arg(long, value_name = "X")]
    max_rmse: Option<f64>,
    /// Limit on the FLIP mean (default 0.02).
    #[arg(long, value_name = "X")]
    max_flip: Option<f64>,
    /// Limit on the pixels covered in one image and background in the other (default 16).
    #[arg(long, value_name = "N")]
    max_coverage_mismatches: Option<usize>,
}

/// What `--update` writes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
enum Update {
    /// Every scene's baseline.
    All,
    /// The baselines of the scenes that fail or have none.
    Failed,
}

impl CheckArgs {
    /// The limits the flags set.
    fn limits(&self) -> Result<Limits> {
        let limits = Limits {
            max_abs_lsb: self.max_lsb,
            share_over_1_lsb: self.max_share_over_1,
            share_over_2_lsb: self.max_share_over_2,
            rmse_lsb: self.max_rmse,
            flip_mean: self.max_flip,
            coverage_mismatches: self.max_coverage_mismatches,
        };
        // The error names the metric; the user typed its flag.
        limits.validate("").map_err(|e| match e {
            Error::Invalid { what, message } => {
                let flag = match what.as_str() {
                    "share_over_1_lsb" => "--max-share-over-1",
                    "share_over_2_lsb" => "--max-share-over-2",
                    "rmse_lsb" => "--max-rmse",
                    _ => "--max-flip",
                };
                Error::invalid(flag, message)
            }
            e => e,
        })?;
        Ok(limits)
    }
}

pub(crate) fn run(args: &CheckArgs, device: &DeviceSelector) -> Result<ExitCode> {
    let flags = args.limits()?;
    let all = batch::scene_paths(&args.scenes)?;
    // Checked on the whole set, so that every shard of it agrees.
    batch::output_paths(&all, &args.baseline)?;
    if !args.baseline.is_dir() {
        if args.update.is_none() {
            return Err(Error::invalid(
                "--baseline",
                format!(
                    "{} is not a folder (create the baselines with --update)",
                    args.baseline.display()
                ),
            ));
        }
        std::fs::create_dir_all(&args.baseline).map_err(|e| Error::io(&args.baseline, e))?;
    }
    let manifest = Manifest::load(&args.baseline)?;
    manifest.check_names(all.iter().map(|p| stem(p)))?;
    let scenes = match args.shard {
        Some(shard) => shard.select(&all),
        None => all,
    };
    let baselines = batch::output_paths(&scenes, &args.baseline)?;
    let mut outcomes = Vec::with_capacity(scenes.len());
    for ((path, (rendered, time)), baseline_path) in scenes
        .iter()
        .zip(render_scenes(&scenes, device)?)
        .zip(baselines)
    {
        let started = Instant::now();
        let name = stem(path).to_owned();
        let limits = Limits::DEFAULT
            .overlay(&flags)
            .overlay(&manifest.limits(&name));
        let (actual, background, verdict) = match rendered {
            Ok((image, bg)) => (Some(image), bg, Verdict::Pass),
            Err(e) => (None, [0; 3], Verdict::Error(e.to_string())),
        };
        let baseline = baseline_path
            .exists()
            .then(|| crate::scene::mesh::load_texture(&baseline_path));
        let outcome = Outcome {
            name,
            scene: path.clone(),
            baseline_path,
            verdict,
            metrics: None,
            checks: Vec::new(),
            size_mismatch: None,
            time: Duration::ZERO,
            actual,
            baseline: None,
            background,
            updated: false,
        };
        let mut outcome = outcome.judge(baseline, &limits)?;
        outcome.time = time + started.elapsed();
        outcomes.push(outcome);
    }
    if let Some(update) = args.update {
        update_baselines(&mut outcomes, update)?;
    }
    for o in &outcomes {
        println!("{}", o.line());
    }
    let s = Summary::of(&outcomes);
    let still_failing = outcomes
        .iter()
        .filter(|o| matches!(o.verdict, Verdict::Fail | Verdict::Missing) && !o.updated)
        .count();
    println!(
        "check: {} scenes, {} passed, {} failed ({} without a baseline), {} errors{}",
        s.scenes,
        s.passed,
        s.failed,
        s.missing,
        s.errors,
        if args.update.is_some() && s.errors == 0 {
            format!(
                "; {} baselines written",
                outcomes.iter().filter(|o| o.updated).count()
            )
        } else {
            String::new()
        }
    );
    if let Some(path) = &args.junit {
        if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
        }
        output::write_atomically(
            path,
            junit::write("blinn-phong check", &outcomes).as_bytes(),
        )?;
    }
    if let Some(path) = &args.report {
        html::write(path, &outcomes)?;
    }
    Ok(ExitCode::from(if s.errors > 0 {
        2
    } else if still_failing > 0 {
        1
    } else {
        0
    }))
}

/// `--update`: writes the selected baselines atomically, or none when any scene has an
/// error (a baseline set is updated whole or not at all, and a baseline that cannot be
/// read is never overwritten).
fn update_baselines(outcomes: &mut [Outcome], update: Update) -> Result<()> {
    let errors = outcomes
        .iter()
        .filter(|o| matches!(o.verdict, Verdict::Error(_)))
        .count();
    if errors > 0 {
        eprintln!("blinn-phong: --update: no baseline written, {errors} scenes have errors");
        return Ok(());
    }
    for o in outcomes.iter_mut() {
        let selected = match update {
            Update::All => true,
            Update::Failed => matches!(o.verdict, Verdict::Fail | Verdict::Missing),
        };
        if let (true, Some(actual)) = (selected, &o.actual) {
            output::write_png(&o.baseline_path, actual)?;
            o.updated = true;
        }
    }
    Ok(())
}

/// The file stem of a scene: its baseline's and its report entries' name.
fn stem(path: &Path) -> &str {
    path.file_stem().and_then(|s| s.to_str()).unwrap_or("scene")
}

/// A rendered scene: the image and its background colour (what marks uncovered pixels).
type Rendered = Result<(RgbaImage, [u8; 3])>;

/// Renders every scene in one process through the batch renderer (one context, programs
/// and files shared), each with the time it took; a scene that fails gives its error and
/// the others go on. The error returned stops the whole run (no context).
fn render_scenes(scenes: &[PathBuf], device: &DeviceSelector) -> Result<Vec<(Rendered, Duration)>> {
    let backgrounds = Mutex::new(HashMap::new());
    let prepare = |path: &Path| {
        let scene = load_scene(Some(path), &OverrideArgs::default())?;
        let background = scene
            .output
            .background
            .map(crate::backend::reference::to_unorm8);
        lock(&backgrounds).insert(path.to_path_buf(), background);
        Ok(scene)
    };
    let options = BatchOptions {
        backend: Backend::Gl,
        jobs: 1,
    };
    let mut out = Vec::with_capacity(scenes.len());
    let mut last = Instant::now();
    // The lines come once every scene is drawn: until then, a bar on a terminal.
    let progress = crate::progress::Progress::steps("check", scenes.len() as u64);
    batch::render_scenes(scenes, device, &options, prepare, |r| {
        progress.step();
        eprint!("{}", r.warnings);
        let rendered = r.image.map(|image| {
            let background = lock(&backgrounds).get(&r.path).copied().unwrap_or([0; 3]);
            (image, background)
        });
        out.push((rendered, last.elapsed()));
        last = Instant::now();
    })?;
    Ok(out)
}

fn lock<T>(m: &Mutex<T>) -> std::sync::MutexGuard<'_, T> {
    m.lock().unwrap_or_else(PoisonError::into_inner)
}
