//! `blinn-phong`: render the tutorial's scenes headlessly, list devices, dump shaders.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Args, Parser, Subcommand};

use blinn_phong::backend::opengl::Renderer;
use blinn_phong::backend::opengl::turntable::{Sink, Turntable};
use blinn_phong::backend::{Backend, Backends};
use blinn_phong::gl::{DeviceSelector, HeadlessContext, list_devices};
use blinn_phong::lab::bench::frontier::Frontier;
use blinn_phong::lab::bench::{six_combinations, time_frames};
use blinn_phong::lab::compare::{CompareOptions, difference_map};
use blinn_phong::pipeline::Variant;
use blinn_phong::scene::lighting::{FlatMethod, Origin, ReflectionModel, ShaderSet, ShadingModel};
use blinn_phong::scene::load::LoadedScene;
use blinn_phong::scene::{Overrides, Scene, parse_size};
use blinn_phong::{Error, Result, output};

#[derive(Parser)]
#[command(
    name = "blinn-phong",
    version,
    about = "Headless OpenGL 3.3 port of the Blinn-Phong tutorial"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Render a scene file (or the bundled bunny) to a PNG.
    Render(RenderArgs),
    /// Print the EGL devices and the OpenGL context this machine gives.
    Info {
        /// Device: auto, software, hardware, an index, or part of a name.
        #[arg(long)]
        device: Option<String>,
    },
    /// Compare two backends on a scene, or two PNGs: metrics, difference map, exit code.
    ///
    /// Exit code 0 when within --max-rmse / --max-lsb (or when no bound is given), 1 when
    /// not, 2 on an error (as diff(1) does).
    Compare(CompareArgs),
    /// Regenerate the accuracy report: GL against the reference for every combination, and
    /// the shading models on spheres of 8 to 1024 segments against the exact sphere.
    Accuracy {
        /// The Markdown file to write.
        #[arg(short, long, default_value = "ACCURACY.md")]
        output: PathBuf,
        /// Image side of the GL-vs-reference matrix.
        #[arg(long, default_value_t = 256)]
        size: u32,
        /// Image side of the tessellation sweep.
        #[arg(long, default_value_t = 512)]
        sweep_size: u32,
        /// Device (see `render --device`).
        #[arg(long)]
        device: Option<String>,
    },
    /// Run the numerical stress suite (src/stress.rs) and write STABILITY.md.
    ///
    /// Exit code 0 when every check holds, 1 when one fails (the report lists them).
    Stress {
        /// Where to write the report.
        #[arg(short, long, default_value = "STABILITY.md")]
        output: PathBuf,
        /// Device (see `render --device`).
        #[arg(long)]
        device: Option<String>,
    },
    /// Show a scene in a window: drag to orbit, wheel to zoom, keys 1/2/3 B T arrows R S Esc.
    View(ViewArgs),
    /// Time the six combinations on a scene (median frame time, wall clock around glFinish).
    Bench(BenchArgs),
    /// Render the six combinations of a scene and tile them: columns flat, Gouraud, Phong;
    /// rows Phong, Blinn-Phong.
    Grid(GridArgs),
    /// Write every shader variant's complete source (for glslangValidator).
    Shaders {
        /// Directory to write `<variant>.<stage>` files into.
        #[arg(long, value_name = "DIR")]
        dump: PathBuf,
    },
}

#[derive(Args)]
struct CompareArgs {
    /// A scene file (or none: the bundled default), or two PNG files A.png B.png.
    inputs: Vec<PathBuf>,
    /// The backend under test.
    #[arg(long, value_enum, default_value_t = Backend::Gl)]
    backend: Backend,
    /// The backend it is measured against.
    #[arg(long, value_enum, default_value_t = Backend::Reference)]
    against: Backend,
    #[command(flatten)]
    overrides: OverrideArgs,
    /// Print the metrics as one JSON object instead of a table.
    #[arg(long)]
    json: bool,
    /// Write a difference heat map (magma, scaled to the maximum, scale bar below).
    #[arg(long, value_name = "OUT.png")]
    diff: Option<PathBuf>,
    /// Fail (exit 1) when the RMSE in LSB exceeds this.
    #[arg(long)]
    max_rmse: Option<f64>,
    /// Fail (exit 1) when any channel differs by more than this many LSB.
    #[arg(long)]
    max_lsb: Option<u8>,
    /// Leave out the pixels on and next to the exact silhouettes and creases (the analytic
    /// backend's, so the scene must hold primitives only): where tessellation moves an edge,
    /// a pixel compares two different surfaces. Masked pixels are counted apart.
    #[arg(long)]
    mask_silhouette: bool,
    /// For two PNGs: the background colour R,G,B (0-255) that marks uncovered pixels.
    #[arg(long, value_name = "R,G,B")]
    background: Option<String>,
    /// Device (see `render --device`).
    #[arg(long)]
    device: Option<String>,
}

#[derive(Args)]
struct ViewArgs {
    /// Scene file; the bundled default (the bunny) when omitted.
    scene: Option<PathBuf>,
    #[command(flatten)]
    overrides: OverrideArgs,
}

#[derive(Args)]
struct BenchArgs {
    /// Scene file for `--suite six`; the bundled default (the bunny) when omitted.
    scene: Option<PathBuf>,
    #[command(flatten)]
    overrides: OverrideArgs,
    /// What to measure: the time-against-error sweep (CSV, Markdown, plot, frontier), the
    /// six combinations on a scene, or the others in BENCHMARKS.md. Default: `six` when a
    /// scene file or an override is given, else `sweep`.
    #[arg(long, value_enum)]
    suite: Option<Suite>,
    /// A small sweep (a few seconds) for CI.
    #[arg(long)]
    quick: bool,
    /// Directory for the CSV, Markdown and PNG files.
    #[arg(long, value_name = "DIR", default_value = "benchmarks")]
    out: PathBuf,
    /// Where the sweep writes its frontier for `render --max-rmse` (default OUT/frontier.toml).
    #[arg(long, value_name = "FILE")]
    frontier: Option<PathBuf>,
    /// Timed frames per combination (`--suite six`).
    #[arg(long, default_value_t = 60)]
    frames: usize,
    /// Untimed frames first (`--suite six`).
    #[arg(long, default_value_t = 10)]
    warmup: usize,
    /// Device (see `render --device`).
    #[arg(long)]
    device: Option<String>,
}

/// The measurements `bench` can run.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
enum Suite {
    /// Shading x reflection x tessellation x size: time and error, Pareto frontier.
    Sweep,
    /// The six combinations on one scene (a Markdown table on stdout).
    Six,
    /// Each skip of what a scene does not need, before and after.
    Skips,
    /// Frame time against triangles and pixels, memory against triangles.
    Scaling,
    /// Turntable frames/s: the plain loop against the pipelined one.
    Turntable,
    /// The targets, each measured.
    Targets,
}

#[derive(Args)]
struct GridArgs {
    /// Scene file; the bundled default (the bunny) when omitted.
    scene: Option<PathBuf>,
    /// Output PNG.
    #[arg(short, long, default_value = "grid.png")]
    output: PathBuf,
    #[command(flatten)]
    overrides: OverrideArgs,
    /// Device (see `render --device`).
    #[arg(long)]
    device: Option<String>,
}

#[derive(Args)]
struct RenderArgs {
    /// Scene file (TOML); the bundled default scene (the bunny) when omitted.
    scene: Option<PathBuf>,
    /// Output PNG.
    #[arg(short, long, default_value = "out.png")]
    output: PathBuf,
    /// Which renderer draws the image.
    #[arg(long, value_enum, default_value_t = Backend::Gl)]
    backend: Backend,
    #[command(flatten)]
    overrides: OverrideArgs,
    /// Device: auto, software, hardware, an index, or part of a name (or BLINN_PHONG_DEVICE).
    #[arg(long)]
    device: Option<String>,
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
}

/// The flags that override a scene's settings (shared by every command that renders).
#[derive(Args)]
struct OverrideArgs {
    /// Where lighting is evaluated.
    #[arg(long, value_enum)]
    shading: Option<ShadingModel>,
    /// Which specular term.
    #[arg(long, value_enum)]
    reflection: Option<ReflectionModel>,
    /// Shader family.
    #[arg(long, value_enum)]
    shaders: Option<ShaderSet>,
    /// How flat shading gets its face normal.
    #[arg(long, value_enum)]
    flat_method: Option<FlatMethod>,
    /// What the coordinates sent to the shaders are relative to: the camera (precise far
    /// from the world origin) or the world origin (the tutorial's way).
    #[arg(long, value_enum)]
    origin: Option<Origin>,
    /// Image size, WIDTHxHEIGHT.
    #[arg(long, value_name = "WxH")]
    size: Option<String>,
    /// Render this OBJ instead of the scene's objects (keeping the first object's material).
    #[arg(long, value_name = "PATH")]
    mesh: Option<PathBuf>,
}

impl OverrideArgs {
    fn to_overrides(&self) -> Result<Overrides> {
        Ok(Overrides {
            shading: self.shading,
            reflection: self.reflection,
            shaders: self.shaders,
            flat_method: self.flat_method,
            origin: self.origin,
            size: self.size.as_deref().map(parse_size).transpose()?,
            mesh: self.mesh.clone(),
        })
    }
}

fn load_scene(path: Option<&Path>, overrides: &OverrideArgs) -> Result<Scene> {
    let mut scene = match path {
        Some(p) => Scene::load(p)?,
        None => Scene::bundled_default(),
    };
    let overrides = overrides.to_overrides()?;
    scene.apply(&overrides).map_err(|e| match path {
        Some(p) => e.in_file(p),
        None => e,
    })?;
    Ok(scene)
}

fn render(args: &RenderArgs) -> Result<()> {
    let mut scene = load_scene(args.scene.as_deref(), &args.overrides)?;
    if let Some(max) = args.max_rmse {
        choose_quality(&mut scene, max, args)?;
    }
    let loaded = LoadedScene::load(scene)?;
    let device = DeviceSelector::from_flag_or_env(args.device.as_deref());
    if let Some(frames) = args.frames {
        if args.backend != Backend::Gl {
            return Err(Error::invalid(
                "--frames",
                "a turntable is drawn by --backend gl",
            ));
        }
        let sink = Sink::for_output(&args.output)?;
        let turntable = if args.plain {
            Turntable::plain(frames)
        } else {
            Turntable::pipelined(frames)
        };
        let stats = blinn_phong::backend::opengl::turntable::run(
            &mut Renderer::new(&device)?,
            &loaded,
            &sink,
            &turntable,
        )?;
        eprintln!(
            "{} frames in {:.2} s ({:.1} frames/s)",
            stats.frames,
            stats.elapsed.as_secs_f64(),
            stats.fps()
        );
        return Ok(());
    }
    let mut backends = Backends::new(device);
    let image = backends.render(args.backend, &loaded)?;
    output::write_png(&args.output, &image)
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

fn is_png(p: &Path) -> bool {
    p.extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("png"))
}

fn read_png(path: &Path) -> Result<image::RgbaImage> {
    blinn_phong::scene::mesh::load_texture(path)
}

fn parse_rgb(text: &str) -> Result<[u8; 3]> {
    let bad = || {
        Error::invalid(
            "--background",
            format!("expected R,G,B with 0-255 each, got {text:?}"),
        )
    };
    let parts: Vec<u8> = text
        .split(',')
        .map(|p| p.trim().parse().map_err(|_| bad()))
        .collect::<Result<_>>()?;
    parts.try_into().map_err(|_| bad())
}

/// Returns whether the images are within the bounds.
fn compare(args: &CompareArgs) -> Result<bool> {
    let mut mask = None;
    let (a, b, background) = match args.inputs.as_slice() {
        [a, b] if is_png(a) && is_png(b) => {
            if args.mask_silhouette {
                return Err(Error::invalid(
                    "--mask-silhouette",
                    "needs a scene (the exact silhouettes come from it), not two images",
                ));
            }
            (
                read_png(a)?,
                read_png(b)?,
                args.background.as_deref().map(parse_rgb).transpose()?,
            )
        }
        [] | [_] => {
            let scene = load_scene(args.inputs.first().map(PathBuf::as_path), &args.overrides)?;
            let background = scene
                .output
                .background
                .map(blinn_phong::backend::reference::to_unorm8);
            let loaded = LoadedScene::load(scene)?;
            if args.mask_silhouette {
                let (w, h) = (loaded.scene.output.width, loaded.scene.output.height);
                let hits = blinn_phong::backend::analytic::trace(&loaded).map_err(|e| {
                    Error::invalid("--mask-silhouette", format!("no exact silhouette: {e}"))
                })?;
                mask = Some(blinn_phong::backend::analytic::silhouette_mask(
                    &hits, w as usize, h as usize,
                ));
            }
            let mut backends =
                Backends::new(DeviceSelector::from_flag_or_env(args.device.as_deref()));
            (
                backends.render(args.backend, &loaded)?,
                backends.render(args.against, &loaded)?,
                Some(background),
            )
        }
        _ => {
            return Err(Error::invalid(
                "compare",
                "give one scene file (or none for the default scene), or two .png files",
            ));
        }
    };
    let opts = CompareOptions {
        background,
        mask: mask.as_deref(),
    };
    let metrics = blinn_phong::lab::compare::compare(&a, &b, &opts)?;
    if let Some(path) = &args.diff {
        output::write_png(path, &difference_map(&a, &b, &opts))?;
    }
    if args.json {
        println!("{}", metrics.to_json());
    } else {
        print!("{}", metrics.to_table());
    }
    Ok(metrics.within(args.max_rmse, args.max_lsb))
}

fn accuracy(output: &Path, size: u32, sweep_size: u32, device: Option<&str>) -> Result<()> {
    let mut backends = Backends::new(DeviceSelector::from_flag_or_env(device));
    let gl = backends.gl()?.info();
    let renderer = format!("{} ({})", gl.renderer, gl.version);
    eprintln!("accuracy: GL against the reference, every combination at {size}x{size}");
    let matrix = blinn_phong::lab::accuracy::gl_vs_reference(&mut backends, size)?;
    eprintln!("accuracy: tessellation sweep at {sweep_size}x{sweep_size}");
    let segments = [8, 16, 32, 64, 128, 256, 512, 1024];
    let sweep =
        blinn_phong::lab::accuracy::tessellation_sweep(&mut backends, &segments, sweep_size)?;
    let md = blinn_phong::lab::accuracy::report(&matrix, &sweep, size, sweep_size, &renderer);
    output::write_atomically(output, md.as_bytes())
}

fn stress(output: &Path, device: Option<&str>) -> Result<bool> {
    let mut backends = Backends::new(DeviceSelector::from_flag_or_env(device));
    let report = blinn_phong::lab::stress::write_stability(&mut backends, output)?;
    for f in &report.failures {
        eprintln!("blinn-phong stress: FAIL {f}");
    }
    Ok(report.failures.is_empty())
}

fn view(args: &ViewArgs) -> Result<()> {
    let scene = load_scene(args.scene.as_deref(), &args.overrides)?;
    blinn_phong::backend::opengl::viewer::run(
        blinn_phong::backend::opengl::viewer::ViewOptions::new(scene),
    )
}

fn bench(args: &BenchArgs) -> Result<()> {
    let touched = args.scene.is_some() || args.overrides.to_overrides()? != Default::default();
    let suite = args
        .suite
        .unwrap_or(if touched { Suite::Six } else { Suite::Sweep });
    if touched && suite != Suite::Six {
        return Err(Error::invalid(
            "bench",
            "a scene file and scene overrides apply to --suite six only",
        ));
    }
    let mut renderer = Renderer::new(&DeviceSelector::from_flag_or_env(args.device.as_deref()))?;
    match suite {
        Suite::Six => bench_six(args, &mut renderer),
        Suite::Sweep => {
            let frontier = args
                .frontier
                .clone()
                .unwrap_or_else(|| args.out.join("frontier.toml"));
            let table = blinn_phong::lab::bench::sweep_suite(
                &mut renderer,
                args.quick,
                &args.out,
                &frontier,
            )?;
            println!("cheapest configuration within each RMSE budget (LSB):");
            print!("{table}");
            println!(
                "wrote {} (sweep.csv, sweep.md, pareto-*.png, sweep-summary.md) and {}",
                args.out.display(),
                frontier.display()
            );
            Ok(())
        }
        Suite::Skips => {
            let table = blinn_phong::lab::bench::skips_suite(&mut renderer, args.quick, &args.out)?;
            print!("{table}");
            Ok(())
        }
        Suite::Targets => {
            let table =
                blinn_phong::lab::bench::targets_suite(&mut renderer, args.quick, &args.out)?;
            print!("{table}");
            Ok(())
        }
        Suite::Turntable => {
            let table =
                blinn_phong::lab::bench::turntable_suite(&mut renderer, args.quick, &args.out)?;
            print!("{table}");
            Ok(())
        }
        Suite::Scaling => {
            let slopes =
                blinn_phong::lab::bench::scaling_suite(&mut renderer, args.quick, &args.out)?;
            print!("{slopes}");
            Ok(())
        }
    }
}

fn bench_six(args: &BenchArgs, renderer: &mut Renderer) -> Result<()> {
    let base = load_scene(args.scene.as_deref(), &args.overrides)?;
    let gl = renderer.info();
    let (w, h) = (base.output.width, base.output.height);
    println!(
        "renderer: {} ({}), {w}x{h}, {} frames after {} warm-up",
        gl.renderer, gl.version, args.frames, args.warmup
    );
    println!("| shading | reflection | shaders | median ms | p10 ms | p90 ms |");
    println!("|---|---|---|---:|---:|---:|");
    for (shading, reflection) in six_combinations() {
        let mut scene = base.clone();
        scene.render.shading = shading;
        scene.render.reflection = reflection;
        let loaded = LoadedScene::load(scene)?;
        let s = time_frames(renderer, &loaded, args.warmup, args.frames)?;
        let ms = |d: std::time::Duration| d.as_secs_f64() * 1e3;
        println!(
            "| {shading} | {reflection} | {} | {:.2} | {:.2} | {:.2} |",
            loaded.scene.render.shaders,
            ms(s.median),
            ms(s.p10),
            ms(s.p90)
        );
    }
    Ok(())
}

fn grid(args: &GridArgs) -> Result<()> {
    let base = load_scene(args.scene.as_deref(), &args.overrides)?;
    let mut renderer = Renderer::new(&DeviceSelector::from_flag_or_env(args.device.as_deref()))?;
    let (w, h) = (base.output.width, base.output.height);
    let mut tiled = image::RgbaImage::new(w * 3, h * 2);
    for (i, (shading, reflection)) in six_combinations().into_iter().enumerate() {
        let mut scene = base.clone();
        scene.render.shading = shading;
        scene.render.reflection = reflection;
        let image = renderer.render(&LoadedScene::load(scene)?)?;
        let (x, y) = ((i as u32 % 3) * w, (i as u32 / 3) * h);
        image::imageops::replace(&mut tiled, &image, i64::from(x), i64::from(y));
    }
    output::write_png(&args.output, &tiled)
}

fn info(device: Option<&str>) -> Result<()> {
    let devices = list_devices()?;
    for d in &devices {
        println!("{}", d.describe());
        if let Some(v) = &d.vendor {
            println!("  vendor: {v}");
        }
        if let Some(n) = &d.render_node {
            println!("  render node: {n}");
        }
        println!("  extensions: {}", d.extensions.join(" "));
    }
    let ctx = HeadlessContext::new(&DeviceSelector::from_flag_or_env(device))?;
    let gl = ctx.info();
    println!("context on {}", ctx.device().describe());
    println!("  GL_VENDOR: {}", gl.vendor);
    println!("  GL_RENDERER: {}", gl.renderer);
    println!("  GL_VERSION: {}", gl.version);
    println!("  GL_SHADING_LANGUAGE_VERSION: {}", gl.glsl_version);
    Ok(())
}

fn dump_shaders(dir: &Path) -> Result<()> {
    std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
    for variant in Variant::all() {
        for s in variant.sources() {
            let path = dir.join(format!("{}.{}", variant.name(), s.stage.extension()));
            std::fs::write(&path, &s.source).map_err(|e| Error::io(&path, e))?;
        }
    }
    Ok(())
}

fn run(command: &Command) -> Result<ExitCode> {
    let done = |r: Result<()>| r.map(|()| ExitCode::SUCCESS);
    match command {
        Command::Render(args) => done(render(args)),
        Command::Compare(args) => compare(args).map(|ok| {
            if ok {
                ExitCode::SUCCESS
            } else {
                ExitCode::from(1)
            }
        }),
        Command::Bench(args) => done(bench(args)),
        Command::View(args) => done(view(args)),
        Command::Stress { output, device } => stress(output, device.as_deref()).map(|ok| {
            if ok {
                ExitCode::SUCCESS
            } else {
                ExitCode::from(1)
            }
        }),
        Command::Accuracy {
            output,
            size,
            sweep_size,
            device,
        } => done(accuracy(output, *size, *sweep_size, device.as_deref())),
        Command::Grid(args) => done(grid(args)),
        Command::Info { device } => done(info(device.as_deref())),
        Command::Shaders { dump } => done(dump_shaders(dump)),
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    run(&cli.command).unwrap_or_else(|e| {
        eprintln!("blinn-phong: error: {e}");
        // `compare` keeps 1 for "outside the bounds", as diff(1) does.
        ExitCode::from(if matches!(cli.command, Command::Compare(_)) {
            2
        } else {
            1
        })
    })
}
