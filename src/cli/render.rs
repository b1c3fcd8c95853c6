//! `blinn-phong render`: one image, or a turntable of frames, of a scene.

use std::path::PathBuf;

use clap::Args;

use crate::backend::opengl::Renderer;
use crate::backend::opengl::turntable::{self, Sink, Turntable};
use crate::backend::{Backend, Backends};
use crate::gl::DeviceSelector;
use crate::lab::bench::frontier::Frontier;
use crate::scene::load::LoadedScene;
use crate::scene::{Scene, fit};
use crate::{Error, Result, output};

use super::{OverrideArgs, load_scene};

#[derive(Args)]
pub(crate) struct RenderArgs {
    /// Scene file (TOML); the bundled default scene (the bunny) when omitted.
    scene: Option<PathBuf>,
    /// Output PNG.
    #[arg(short, long, default_value = "out.png")]
    output: PathBuf,
    /// Which renderer draws the image.
    #[arg(long, value_enum, default_value_t = Backend::Gl)]
    backend: Backend,
    #[command(flatten)]
    pub(super) overrides: OverrideArgs,
    /// A turntable of N frames, each object turned 360/N degrees more about Y each frame:
    /// numbered PNGs (`-o out.png` gives out-0000.png ...) or an animated GIF (`-o spin.gif`).
    #[arg(long, value_name = "N")]
    frames: Option<usize>,
    /// With --frames: the plain render-read-encode loop instead of the pipelined one.
    #[arg(long, requires = "frames")]
    plain: bool,
    /// Pick the shading model and the spheres' and tori's tessellation: the cheapest
    /// configuration whose measured RMSE against the exact surface is within X LSB.
    #[arg(long, value_name = "X")]
    max_rmse: Option<f64>,
    /// With --max-rmse: the measured frontier to pick from (written by `bench`); the one
    /// built in (assets/frontier.toml) when omitted.
    #[arg(long, value_name = "FILE", requires = "max_rmse")]
    frontier: Option<PathBuf>,
    /// Print the fitted camera (with --mesh, --view or `[camera] fit`) on stderr, as
    /// `[camera]` and `[[light]]` tables to paste into a scene file.
    #[arg(short, long)]
    verbose: bool,
}

pub(crate) fn run(args: &RenderArgs, device: &DeviceSelector) -> Result<()> {
    let mut scene = load_scene(args.scene.as_deref(), &args.overrides)?;
    if let Some(max) = args.max_rmse {
        choose_quality(&mut scene, max, args)?;
    }
    let loaded = LoadedScene::load(scene)?;
    if args.verbose && loaded.fitted {
        eprint!(
            "# the fitted camera, as a scene file's tables\n{}",
            fit::camera_toml(&loaded.scene)
        );
    }
    if let Some(frames) = args.frames {
        return spin(args, frames, &loaded, device);
    }
    let mut backends = Backends::new(device.clone());
    let image = backends.render(args.backend, &loaded)?;
    output::write_png(&args.output, &image)
}

/// `render --frames N`: the turntable, its frame rate on stderr.
fn spin(
    args: &RenderArgs,
    frames: usize,
    loaded: &LoadedScene,
    device: &DeviceSelector,
) -> Result<()> {
    if args.backend != Backend::Gl {
        return Err(Error::invalid(
            "--frames",
            "a turntable is drawn by --backend gl",
        ));
    }
    let sink = Sink::for_output(&args.output)?;
    let table = if args.plain {
        Turntable::plain(frames)
    } else {
        Turntable::pipelined(frames)
    };
    let stats = turntable::run(&mut Renderer::new(device)?, loaded, &sink, &table)?;
    eprintln!(
        "{} frames in {:.2} s ({:.1} frames/s)",
        stats.frames,
        stats.elapsed.as_secs_f64(),
        stats.fps()
    );
    Ok(())
}

/// `render --max-rmse`: the shading model and tessellation from the measured frontier.
fn choose_quality(scene: &mut Scene, max: f64, args: &RenderArgs) -> Result<()> {
    if !(max.is_finite() && max >= 0.0) {
        return Err(Error::invalid(
            "--max-rmse",
            format!("must be a number >= 0, got {max}"),
        ));
    }
    if args.overrides.shading.is_some() {
        return Err(Error::invalid(
            "--max-rmse",
            "picks the shading model itself; leave out --shading",
        ));
    }
    let (frontier, source) = match &args.frontier {
        Some(path) => (Frontier::load(path)?, path.display().to_string()),
        None => (Frontier::builtin(), "the built-in frontier".to_owned()),
    };
    match frontier.apply(scene, max) {
        Some(c) => {
            let segments: Vec<String> = c
                .segments
                .iter()
                .map(|(i, s)| format!("object {i}: {s} segments"))
                .collect();
            eprintln!(
                "--max-rmse {max}: {} shading, {} (predicted RMSE {:.2} LSB{}, from {source})",
                c.shading,
                segments.join(", "),
                c.predicted_rmse,
                if c.within_budget {
                    ""
                } else {
                    "; nothing measured meets the budget, so the most accurate"
                }
            );
            scene.validate()
        }
        None => {
            eprintln!(
                "--max-rmse {max}: {source} has nothing for this scene (it applies to spheres and tori); the scene is left as it is"
            );
            Ok(())
        }
    }
}
