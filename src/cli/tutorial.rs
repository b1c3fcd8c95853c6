//! `blinn-phong tutorial verbatim`: the tutorial's shaders as printed, compiled on the
//! driver, corrected one error at a time until they link; `tutorial claims` and `tutorial
//! flicker`: the figures of TUTORIAL.md's steps.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Args, Subcommand};

use crate::backend::opengl::Renderer;
use crate::bundled::Bundled;
use crate::gl::{DeviceSelector, HeadlessContext, Stage};
use crate::lab::{claims, flicker};
use crate::pipeline::tutorial::verbatim::{self, CORRECTIONS};
use crate::progress::Progress;
use crate::scene::Scene;
use crate::scene::lighting::ShadingModel;
use crate::scene::load::LoadedScene;
use crate::{Error, Result};

#[derive(Args)]
pub(crate) struct TutorialArgs {
    #[command(subcommand)]
    command: TutorialCommand,
}

#[derive(Subcommand)]
enum TutorialCommand {
    /// Compile the tutorial's shaders as printed (glsl/tutorial-verbatim/), print the
    /// driver's log, apply the correction that answers each error until the program links,
    /// and print the diff. Exit code 1 when it does not link.
    Verbatim,
    /// Measure each step's claim on its pictures (the bundled step scenes on GL): what the
    /// specular term adds against the diffuse step and under Gouraud and Phong shading,
    /// Phong against Blinn-Phong at 1 to 6 times the exponent, and the rule N . L > 0
    /// dropped, as Markdown.
    Claims,
    /// Measure the flicker of a turntable: the peak of the highlight in each frame, under
    /// Gouraud and Phong shading, as a Markdown table.
    Flicker(FlickerArgs),
}

#[derive(Args)]
struct FlickerArgs {
    /// The scenes (default: assets/scenes/tutorial/flicker-coarse.toml and
    /// flicker-fine.toml, built into the binary).
    scenes: Vec<PathBuf>,
    /// Frames per turn.
    #[arg(long, default_value_t = 36)]
    frames: usize,
}

pub(crate) fn run(args: &TutorialArgs, device: &DeviceSelector) -> Result<ExitCode> {
    match &args.command {
        TutorialCommand::Verbatim => run_verbatim(device),
        TutorialCommand::Flicker(f) => run_flicker(f, device).map(|()| ExitCode::SUCCESS),
        TutorialCommand::Claims => {
            let mut renderer = Renderer::new(device)?;
            print!("{}", claims::report(&claims::measure(&mut renderer)?));
            Ok(ExitCode::SUCCESS)
        }
    }
}

/// The flicker scenes of `assets/scenes/tutorial/` (bundled: [`crate::bundled`]).
pub(crate) const FLICKER_SCENES: [&str; 2] = [
    "assets/scenes/tutorial/flicker-coarse.toml",
    "assets/scenes/tutorial/flicker-fine.toml",
];

fn run_flicker(args: &FlickerArgs, device: &DeviceSelector) -> Result<()> {
    if args.frames == 0 {
        return Err(Error::invalid("--frames", "must be at least 1"));
    }
    // (label, file): the bundled scenes are named by their repository paths.
    let bundled;
    let scenes: Vec<(String, PathBuf)> = if args.scenes.is_empty() {
        bundled = Bundled::extract()?;
        FLICKER_SCENES
            .iter()
            .map(|p| ((*p).to_owned(), bundled.path(p)))
            .collect()
    } else {
        args.scenes
            .iter()
            .map(|p| (p.display().to_string(), p.clone()))
            .collect()
    };
    let mut renderer = Renderer::new(device)?;
    let mut rows = Vec::new();
    let progress = Progress::steps("tutorial flicker", 2 * scenes.len() as u64);
    for (label, path) in &scenes {
        let scene = Scene::load(path)?;
        for shading in [ShadingModel::Gouraud, ShadingModel::Phong] {
            let mut s = scene.clone();
            s.render.shading = shading;
            let loaded = LoadedScene::load(s).map_err(|e| e.in_file(Path::new(label)))?;
            rows.push(flicker::Row {
                scene: label.clone(),
                shading,
                peaks: flicker::peaks(&mut renderer, &loaded, args.frames)?,
            });
            progress.step();
        }
    }
    drop(progress);
    print!("{}", flicker::table(&rows));
    Ok(())
}

/// A line of the driver's log with its location on the printed file's lines: the file and
/// line, then the driver's location where an earlier correction moved the line.
fn on_printed_lines(a: &verbatim::Attempt, line: &str) -> String {
    let (Some(stage), Some((at, n, message))) = (a.stage, verbatim::location(line)) else {
        return line.trim().to_owned();
    };
    let (file, printed) = match stage {
        Stage::Vertex => ("shader.vert", verbatim::VERT),
        _ => ("shader.frag", verbatim::FRAG),
    };
    let line_of_print = verbatim::printed_line(printed, &a.compiled, n);
    if line_of_print == n {
        format!("{file}:{n}: {message}")
    } else {
        format!(
            "{file}:{line_of_print} (the driver's {at}, after the corrections above): {message}"
        )
    }
}

/// `text` wrapped at 90 columns.
fn wrap(text: &str) -> String {
    let mut out = String::new();
    let mut width = 0;
    for word in text.split_whitespace() {
        if width > 0 && width + 1 + word.len() > 90 {
            out.push('\n');
            width = 0;
        } else if width > 0 {
            out.push(' ');
            width += 1;
        }
        out.push_str(word);
        width += word.len();
    }
    out
}

fn run_verbatim(device: &DeviceSelector) -> Result<ExitCode> {
    let ctx = HeadlessContext::new(device)?;
    let info = ctx.info();
    println!("driver: {} ({})", info.renderer, info.version);
    println!(
        "printed shaders: glsl/tutorial-verbatim/shader.vert and shader.frag (the lines below are theirs)"
    );
    let outcome = verbatim::correct(ctx.gl());
    println!("\n{}", wrap(verbatim::ORDER));
    for (n, a) in outcome.attempts.iter().enumerate() {
        let what = match a.stage {
            Some(stage) => format!("the {stage} shader does not compile"),
            None if a.log.is_empty() => "the program links".to_owned(),
            None => "the program does not link".to_owned(),
        };
        println!("\ncompile {}: {what}", n + 1);
        for line in a.log.lines().filter(|l| !l.trim().is_empty()) {
            println!("    {}", on_printed_lines(a, line));
        }
        if let Some(c) = a.applied {
            println!("  -> {} ({}): {}", c.id, c.kind.describe(), c.summary);
        } else if a.stage.is_some() {
            println!("  -> no correction answers this error");
        }
    }
    for c in &outcome.meaning {
        println!("\nthen {} ({}): {}", c.id, c.kind.describe(), c.summary);
    }
    println!(
        "\nthe corrected program {}",
        if outcome.linked {
            "links"
        } else {
            "does not link"
        }
    );
    for c in CORRECTIONS.iter().filter(|c| c.edits.is_empty()) {
        println!("{} ({}): {}", c.id, c.kind.describe(), c.summary);
    }
    println!("\n{}\n", wrap(verbatim::FIXED_FILES));
    print!(
        "{}",
        verbatim::unified_diff("shader.vert", verbatim::VERT, &outcome.vert)
    );
    print!(
        "{}",
        verbatim::unified_diff("shader.frag", verbatim::FRAG, &outcome.frag)
    );
    Ok(if outcome.linked {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}
