//! `blinn-phong render`: one image, or a turntable of frames, of a scene.

use std::cell::RefCell;
use std::path::{Path, PathBuf};

use clap::Args;

use crate::backend::opengl::Renderer;
use crate::backend::opengl::turntable::{self, Sink, Turntable};
use crate::backend::{Backend, Backends};
use crate::gl::DeviceSelector;
use crate::lab::batch::Shard;
use crate::lab::bench::frontier::Frontier;
use crate::lab::quality;
use crate::scene::load::LoadedScene;
use crate::scene::{Scene, fit};
use crate::{Error, Result, output};

use super::{OverrideArgs, load_objects, load_scene};

#[derive(Args)]
pub(crate) struct RenderArgs {
    /// Scene file (TOML); the bundled default scene (the bunny) when omitted. With
    /// --out-dir: any number of scene files, directories (their *.toml files) and
    /// patterns (`scenes/*.toml`, quoted or not).
    #[arg(value_name = "SCENE")]
    pub(super) scenes: Vec<PathBuf>,
    /// Output PNG.
    #[arg(short, long, default_value = "out.png")]
    output: PathBuf,
    /// Render every scene given in one process into `DIR/<scene file stem>.png` (sorted by
    /// path; two scenes with one stem are refused). A scene that fails is reported and
    /// the others go on; the exit status is then 1.
    #[arg(long, value_name = "DIR", conflicts_with_all = ["output", "frames"])]
    pub(super) out_dir: Option<PathBuf>,
    /// With --out-dir: threads that load scenes and encode and write PNGs while one
    /// thread draws (1: all on one thread); the number of CPUs when omitted.
    #[arg(long, value_name = "N", requires = "out_dir", value_parser = clap::value_parser!(u16).range(1..=256))]
    pub(super) jobs: Option<u16>,
    /// With --out-dir: only the K-th of N slices of the sorted scenes (scene i, from 0,
    /// is in slice i % N + 1), to spread a set over the machines of a CI job matrix.
    #[arg(long, value_name = "K/N", requires = "out_dir", value_parser = super::values::shard)]
    pub(super) shard: Option<Shard>,
    /// Which renderer draws the image.
    #[arg(long, value_enum, default_value_t = Backend::Gl)]
    pub(super) backend: Backend,
    #[command(flatten)]
    pub(super) overrides: OverrideArgs,
    /// A turntable of N frames, each object turned 360/N degrees more about Y each frame:
    /// numbered PNGs (`-o out.png` gives out-0000.png ...), an animated GIF with one palette
    /// (`-o spin.gif`) or a lossless animated PNG (`-o spin.apng`).
    #[arg(long, value_name = "N")]
    frames: Option<usize>,
    /// With --frames: the plain render-read-encode loop instead of the pipelined one.
    #[arg(long, requires = "frames")]
    plain: bool,
    /// Print how long each phase of the render took (context, loading, shader
    /// compilation, upload, drawing, readback, PNG encoding, writing) on stderr.
    #[arg(long, conflicts_with_all = ["frames", "out_dir"])]
    timings: bool,
    /// Pick the shading model and the spheres' and tori's tessellation: the cheapest
    /// configuration whose RMSE against the exact image, measured on the scene (at a
    /// reduced size, with a margin), is within X LSB; predicted from the frontier for a
    /// scene the exact renderer cannot draw (meshes, shader sets other than corrected).
    #[arg(long, value_name = "X")]
    pub(super) max_rmse: Option<f64>,
    /// With --max-rmse: the measured frontier (written by `bench`) whose frame times order
    /// the candidates, and whose errors predict where the scene cannot be measured; the
    /// one built in (assets/frontier.toml) when omitted.
    #[arg(long, value_name = "FILE", requires = "max_rmse")]
    frontier: Option<PathBuf>,
    /// Print the fitted camera (with --mesh, --view or `[camera] fit`) on stderr, as
    /// `[camera]` and `[[light]]` tables to paste into a scene file.
    #[arg(short, long)]
    verbose: bool,
}

pub(crate) fn run(args: &RenderArgs, device: &DeviceSelector) -> Result<()> {
    if let Some(dir) = &args.out_dir {
        return super::render_batch::run(args, dir, device);
    }
    let scene = match args.scenes.as_slice() {
        [] => None,
        [one] if !one.is_dir() => Some(one.as_path()),
        _ => {
            return Err(Error::invalid(
                "render",
                "several scenes, or a directory of them, are rendered with --out-dir DIR",
            ));
        }
    };
    check_output(args)?;
    let frontier = args.max_rmse.map(|_| frontier(args)).transpose()?;
    if args.timings {
        return timings(args, scene, frontier.as_ref(), device);
    }
    let load = || load_objects(prepare(scene, args, frontier.as_ref(), device)?);
    if args.backend != Backend::Gl {
        let loaded = load()?;
        print_fitted(args, &loaded);
        if args.frames.is_some() {
            return Err(Error::invalid(
                "--frames",
                "a turntable is drawn by --backend gl",
            ));
        }
        let image = Backends::new(device.clone()).render(args.backend, &loaded)?;
        return output::write_png(&args.output, &image);
    }
    // The scene loads while EGL loads the driver and makes the context.
    let (mut renderer, loaded) = Renderer::new_alongside(device, load)?;
    print_fitted(args, &loaded);
    if let Some(frames) = args.frames {
        return spin(args, frames, &loaded, &mut renderer);
    }
    let gpu = renderer.upload(&loaded, crate::gl::ColorFormat::Rgba8)?;
    // The GL copies are all the draw needs: the meshes and images in memory go first, so
    // a big model is not held twice while it is drawn.
    drop(loaded);
    renderer.draw(&gpu)?;
    let image = gpu.read_rgba8()?;
    output::write_png(&args.output, &image)
}

/// `-o`'s path, checked before anything is drawn: a single image is a `.png` (a `.gif` or
/// `.apng` is a turntable, which `--frames N` draws), and its directory exists.
fn check_output(args: &RenderArgs) -> Result<()> {
    let path = &args.output;
    if args.frames.is_none() {
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase);
        if let Some(ext @ ("gif" | "apng")) = ext.as_deref() {
            return Err(Error::Image {
                path: path.clone(),
                message: format!(
                    "a .{ext} is an animated turntable: add --frames N (e.g. --frames 36), \
                     or write a .png for a single image"
                ),
            });
        }
        output::check_png_path(path)?;
    }
    output::check_output_dir(path)
}

/// `--verbose`: the point clouds and how they are drawn, the up axis decided for the
/// model, and the fitted camera (or the file's, `--camera file`), as a scene file's
/// tables.
fn print_fitted(args: &RenderArgs, loaded: &LoadedScene) {
    if args.verbose {
        eprint!("{}", loaded.points_summary());
    }
    if args.verbose && loaded.fitted {
        if let Some(up) = &loaded.up {
            eprintln!(
                "# up: {} (decided: {}; --up overrides)",
                up.axis.name(),
                up.reason
            );
        }
        eprint!(
            "# the fitted camera, as a scene file's tables\n{}",
            fit::camera_toml(&loaded.scene)
        );
    }
    if args.verbose
        && let Some(from) = &loaded.file_camera
    {
        eprint!(
            "# the camera of {from}, as a scene file's tables\n{}",
            fit::camera_toml(&loaded.scene)
        );
    }
}

/// `render --timings`: one GL render, each phase's time on stderr.
fn timings(
    args: &RenderArgs,
    scene: Option<&Path>,
    frontier: Option<&(Frontier, String)>,
    device: &DeviceSelector,
) -> Result<()> {
    if args.backend != Backend::Gl {
        return Err(Error::invalid("--timings", "times --backend gl"));
    }
    let load = || LoadedScene::load(prepare(scene, args, frontier, device)?);
    let phases = crate::lab::bench::cold::timed_render(device, load, &args.output)?;
    let mut total = 0.0;
    for phase in &phases {
        let ms = phase.time.as_secs_f64() * 1e3;
        total += if phase.alongside { 0.0 } else { ms };
        eprintln!("{ms:>8.2} ms  {}", phase.name);
    }
    eprintln!("{total:>8.2} ms  in all (the phases on the way to the output)");
    Ok(())
}

/// `render --frames N`: the turntable, its frame rate on stderr.
fn spin(
    args: &RenderArgs,
    frames: usize,
    loaded: &LoadedScene,
    renderer: &mut Renderer,
) -> Result<()> {
    let sink = Sink::for_output(&args.output)?;
    let table = if args.plain {
        Turntable::plain(frames)
    } else {
        Turntable::pipelined(frames)
    };
    let stats = turntable::run(renderer, loaded, &sink, &table)?;
    eprintln!(
        "{} frames in {:.2} s ({:.1} frames/s)",
        stats.frames,
        stats.elapsed.as_secs_f64(),
        stats.fps()
    );
    Ok(())
}

/// The scene at `path` (the bundled one when `None`) with the overrides and `--max-rmse`
/// (measured on `device`, candidates ordered by `frontier`) applied.
pub(super) fn prepare(
    path: Option<&Path>,
    args: &RenderArgs,
    frontier: Option<&(Frontier, String)>,
    device: &DeviceSelector,
) -> Result<Scene> {
    let mut scene = load_scene(path, &args.overrides)?;
    if let (Some(max), Some(frontier)) = (args.max_rmse, frontier) {
        choose_quality(&mut scene, max, args, frontier, device)?;
    }
    Ok(scene)
}

/// The frontier `--max-rmse` picks from, and where it came from.
pub(super) fn frontier(args: &RenderArgs) -> Result<(Frontier, String)> {
    Ok(match &args.frontier {
        Some(path) => (Frontier::load(path)?, path.display().to_string()),
        None => (Frontier::builtin(), "the built-in frontier".to_owned()),
    })
}

/// This thread's backends: `--max-rmse`'s probes and the image of a single render share
/// one context (in a batch, each loading thread probes with its own).
fn with_backends<T>(
    device: &DeviceSelector,
    f: impl FnOnce(&mut Backends) -> Result<T>,
) -> Result<T> {
    thread_local! {
        static BACKENDS: RefCell<Option<Backends>> = const { RefCell::new(None) };
    }
    BACKENDS.with_borrow_mut(|b| f(b.get_or_insert_with(|| Backends::new(device.clone()))))
}

/// `render --max-rmse`: the shading model and tessellation, measured on the scene
/// ([`quality::pick`]).
fn choose_quality(
    scene: &mut Scene,
    max: f64,
    args: &RenderArgs,
    (frontier, source): &(Frontier, String),
    device: &DeviceSelector,
) -> Result<()> {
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
    let options = quality::PickOptions::default();
    let pick = with_backends(device, |b| {
        quality::pick(b.gl()?, scene, max, frontier, &options)
    })?;
    let Some(p) = pick else {
        eprintln!(
            "--max-rmse {max}: {source} has nothing for this scene (it applies to spheres and tori); the scene is left as it is"
        );
        return Ok(());
    };
    let segments: Vec<String> = p
        .segments
        .iter()
        .map(|(i, s)| format!("object {i}: {s} segments"))
        .collect();
    let how = match &p.how {
        quality::How::Measured {
            probe: (w, h),
            tries,
            full_tries,
            lod,
            ..
        } => format!(
            "RMSE {:.2} LSB against the exact image; {tries} candidates drawn at {w}x{h}, cheapest first by {source}, {full_tries} at the full size{}",
            p.rmse,
            if *lod {
                "; level of detail: fewer segments for the objects smaller on screen"
            } else {
                ""
            }
        ),
        quality::How::Predicted { why } => format!(
            "predicted RMSE {:.2} LSB from {source}, not measured: {why}",
            p.rmse
        ),
    };
    eprintln!(
        "--max-rmse {max}: {} shading, {} ({how}{})",
        p.shading,
        segments.join(", "),
        if p.within_budget {
            ""
        } else {
            "; nothing meets the budget, so the most accurate"
        }
    );
    scene.validate()
}
