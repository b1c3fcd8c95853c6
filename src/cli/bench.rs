//! `blinn-phong bench`: the sweep, the six combinations on a scene, and the other suites in
//! BENCHMARKS.md.

use std::path::PathBuf;

use clap::Args;

use crate::backend::opengl::Renderer;
use crate::gl::DeviceSelector;
use crate::lab::bench::{self as lab, six_combinations, time_frames};
use crate::lab::quality;
use crate::{Error, Result};

use super::{OverrideArgs, load_objects, load_scene};

#[derive(Args)]
pub(crate) struct BenchArgs {
    /// Scene file for `--suite six`; the bundled default (the bunny) when omitted.
    scene: Option<PathBuf>,
    #[command(flatten)]
    overrides: OverrideArgs,
    /// What to measure: the time-against-error sweep (CSV, Markdown, plot, frontier), the
    /// six combinations on a scene, or the others in BENCHMARKS.md. Default: `six` when a
    /// scene file or an override is given, else `sweep`.
    #[arg(long, value_enum)]
    suite: Option<Suite>,
    /// A small sweep for CI (under a second).
    #[arg(long)]
    quick: bool,
    /// Directory for the CSV, Markdown and PNG files (default: a new folder in the
    /// temporary directory, printed; `--out benchmarks` updates the committed reports, as
    /// `scripts/benchmarks.sh` does).
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
    /// Where the sweep writes its frontier for `render --max-rmse` (default OUT/frontier.toml).
    #[arg(long, value_name = "FILE")]
    frontier: Option<PathBuf>,
    /// Timed frames per combination (`--suite six`).
    #[arg(long, default_value_t = 60)]
    frames: usize,
    /// Untimed frames first (`--suite six`).
    #[arg(long, default_value_t = 10)]
    warmup: usize,
    /// Runs of each tool on each model (`--suite meshes`; default 3, with --quick 1).
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u16).range(1..))]
    runs: Option<u16>,
    /// The largest sphere of `--suite meshes`, in triangles, of 10k, 100k, 1M, 2M, 10M,
    /// 20M (default 10M, with --quick 1M).
    #[arg(long, value_name = "TRIANGLES")]
    up_to: Option<usize>,
    /// Texture size of `--suite meshes`' SketchUp-like model, pixels square.
    #[arg(long, value_name = "PX", default_value_t = 1024, value_parser = clap::value_parser!(u32).range(1..=8192))]
    texture_size: u32,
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
    /// The performance targets, each measured and marked met or missed (targets.md):
    /// Phong shading at 60 frames/s on the bunny, the specialised variant 15% faster than
    /// the general shader, the pipelined turntable 1.5x the plain loop, batch and GIF
    /// throughput, the fixed-function row and the big models.
    Targets,
    /// Only the targets' fixed-function row: the shader set against Mesa's pipeline.
    FixedFunction,
    /// How often `render --max-rmse` keeps its budget on scenes it has not seen.
    Quality,
    /// Load, upload, draw, wall time and peak memory against triangles (spheres of 10k to
    /// 10M as PLY, STL and OBJ, and a SketchUp-like textured OBJ), each a `render` process,
    /// with tobj's load and f3d end to end side by side.
    Meshes,
}

pub(crate) fn run(args: &BenchArgs, device: &DeviceSelector) -> Result<()> {
    let touched = args.scene.is_some() || args.overrides.any();
    let suite = args
        .suite
        .unwrap_or(if touched { Suite::Six } else { Suite::Sweep });
    if touched && suite != Suite::Six {
        return Err(Error::invalid(
            "bench",
            "a scene file and scene overrides apply to --suite six only",
        ));
    }
    if suite == Suite::Meshes {
        return meshes(args);
    }
    let mut renderer = Renderer::new(device)?;
    let r = &mut renderer;
    // The suites that write files; `six` and `fixed-function` print their table only.
    let writes = !matches!(suite, Suite::Six | Suite::FixedFunction);
    // Never into the repository unless asked: a fresh folder, said on stderr.
    let out = &args.out.clone().unwrap_or_else(|| {
        let dir = std::env::temp_dir().join(format!("blinn-phong-bench-{}", std::process::id()));
        if writes {
            eprintln!(
                "bench: writing into {} (--out DIR to choose)",
                dir.display()
            );
        }
        dir
    });
    let quick = args.quick;
    match suite {
        Suite::Six => return six(args, r),
        Suite::Sweep => return sweep(args, r, out),
        Suite::Skips => print!("{}", lab::skips_suite(r, quick, out)?),
        Suite::Targets => print!("{}", lab::targets_suite(r, quick, out)?),
        Suite::FixedFunction => print!("{}", lab::fixed_function_suite(r, quick)?),
        Suite::Turntable => print!("{}", lab::turntable_suite(r, quick, out)?),
        Suite::Scaling => print!("{}", lab::scaling_suite(r, quick, out)?),
        Suite::Quality => print!("{}", quality::unseen::quality_suite(r, quick, out)?),
        Suite::Meshes => unreachable!("run above"),
    }
    Ok(())
}

/// `--suite sweep`: the files in OUT, the frontier, the cheapest configurations on stdout.
fn sweep(args: &BenchArgs, renderer: &mut Renderer, out: &std::path::Path) -> Result<()> {
    let frontier = args
        .frontier
        .clone()
        .unwrap_or_else(|| out.join("frontier.toml"));
    let table = lab::sweep_suite(renderer, args.quick, out, &frontier)?;
    println!("cheapest configuration within each RMSE budget (LSB):");
    print!("{table}");
    println!(
        "wrote {} (sweep.csv, sweep.md, pareto-*.png, sweep-summary.md) and {}",
        out.display(),
        frontier.display()
    );
    Ok(())
}

/// `--suite meshes`: the models and reports in OUT (a new temporary folder by default),
/// the Markdown on stdout. Renders in child processes: no renderer here.
fn meshes(args: &BenchArgs) -> Result<()> {
    let out = args.out.clone().unwrap_or_else(|| {
        std::env::temp_dir().join(format!("blinn-phong-meshes-{}", std::process::id()))
    });
    eprintln!("meshes: writing into {}", out.display());
    let config = lab::meshes::MeshesConfig {
        out: out.clone(),
        runs: args
            .runs
            .map_or(if args.quick { 1 } else { 3 }, usize::from),
        up_to: args
            .up_to
            .unwrap_or(if args.quick { 1_000_000 } else { 10_000_000 }),
        texture_size: args.texture_size,
        targets_only: false,
    };
    print!("{}", lab::meshes::meshes_suite(&config)?);
    println!(
        "\nwrote {} (meshes.md, meshes.csv, meshes.png; models/, renders/, logs/)",
        out.display()
    );
    Ok(())
}

/// `--suite six`: a Markdown table of the six combinations' frame times on stdout.
fn six(args: &BenchArgs, renderer: &mut Renderer) -> Result<()> {
    let base = load_scene(args.scene.as_deref(), &args.overrides)?;
    let gl = renderer.info();
    let (w, h) = (base.output.width, base.output.height);
    println!(
        "renderer: {} ({}), {w}x{h}, {} frames after {} warm-up",
        gl.renderer, gl.version, args.frames, args.warmup
    );
    println!("| shading | reflection | shaders | median ms | p10 ms | p90 ms |");
    println!("|---|---|---|---:|---:|---:|");
    // Loaded (and fitted) once: the six differ in render options only.
    let objects = load_objects(base)?;
    for (shading, reflection) in six_combinations() {
        let mut scene = objects.scene.clone();
        scene.render.shading = shading;
        scene.render.reflection = reflection;
        let loaded = objects.with_scene(scene);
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
