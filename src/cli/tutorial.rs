//! `blinn-phong tutorial verbatim`: the tutorial's shaders as printed, compiled on the
//! driver, corrected one error at a time until they link.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Args, Subcommand};

use crate::backend::opengl::Renderer;
use crate::bundled::Bundled;
use crate::gl::{DeviceSelector, HeadlessContext};
use crate::lab::flicker;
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

fn run_verbatim(device: &DeviceSelector) -> Result<ExitCode> {
    let ctx = HeadlessContext::new(device)?;
    let info = ctx.info();
    println!("driver: {} ({})", info.renderer, info.version);
    let outcome = verbatim::correct(ctx.gl());
    for (n, a) in outcome.attempts.iter().enumerate() {
        let what = match a.stage {
            Some(stage) => format!("the {stage} shader does not compile"),
            None if a.log.is_empty() => "the program links".to_owned(),
            None => "the program does not link".to_owned(),
        };
        println!("\ncompile {}: {what}", n + 1);
        for line in a.log.lines().filter(|l| !l.trim().is_empty()) {
            println!("    {line}");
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
    println!();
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
