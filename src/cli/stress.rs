//! `blinn-phong stress`: the numerical stress suite, written to STABILITY.md, and the
//! studies its notes quote (`--case NAME --dump DIR`, `--random N`, `--far`).

use std::path::{Path, PathBuf};

use clap::Args;

use crate::backend::Backends;
use crate::backend::opengl::Renderer;
use crate::gl::DeviceSelector;
use crate::lab::stress;
use crate::scene::lighting::ShaderSet;
use crate::{Error, Result};

#[derive(Args)]
pub(crate) struct StressArgs {
    /// Where to write the report (default: STABILITY.md in a new folder of the temporary
    /// directory, printed; `-o STABILITY.md` in the repository updates the committed one).
    #[arg(short, long, value_name = "FILE")]
    output: Option<PathBuf>,
    /// Print this case's samples instead of writing the report (repeatable).
    #[arg(long = "case", value_name = "NAME")]
    cases: Vec<String>,
    /// With --case: write each sample's GL, reference and difference images (4x) here.
    #[arg(long, value_name = "DIR", requires = "cases")]
    dump: Option<PathBuf>,
    /// Check N random scenes (a seed other than the report's) and print the failures.
    #[arg(long, value_name = "N", conflicts_with_all = ["cases", "far"])]
    random: Option<usize>,
    /// Print the far-from-origin samples (the report's section, alone).
    #[arg(long, conflicts_with = "cases")]
    far: bool,
}

/// Returns whether every check holds.
pub(crate) fn run(args: &StressArgs, device: &DeviceSelector) -> Result<bool> {
    if args.far {
        return far(device);
    }
    if let Some(n) = args.random {
        return random_scenes(n, device);
    }
    let mut backends = Backends::new(device.clone());
    if !args.cases.is_empty() {
        return cases(backends.gl()?, &args.cases, args.dump.as_deref());
    }
    let output = match &args.output {
        Some(p) => p.clone(),
        None => {
            let dir =
                std::env::temp_dir().join(format!("blinn-phong-stress-{}", std::process::id()));
            std::fs::create_dir_all(&dir).map_err(|e| Error::io(&dir, e))?;
            eprintln!("stress: writing into {} (-o FILE to choose)", dir.display());
            dir.join("STABILITY.md")
        }
    };
    let report = stress::write_stability(&mut backends, &output)?;
    for f in &report.failures {
        eprintln!("blinn-phong stress: FAIL {f}");
    }
    println!(
        "wrote {} ({} failures)",
        output.display(),
        report.failures.len()
    );
    Ok(report.failures.is_empty())
}

/// Prints the far-from-origin samples.
fn far(device: &DeviceSelector) -> Result<bool> {
    let mut backends = Backends::new(device.clone());
    let rows = stress::far::measure_all(&mut backends)?;
    for r in &rows {
        let cells: Vec<String> = r
            .samples
            .iter()
            .map(|s| {
                format!(
                    "{:e}: {:.3}% ({})",
                    s.offset,
                    s.within_1_lsb * 100.0,
                    s.max_lsb
                )
            })
            .collect();
        println!(
            "{} origin={}: {} -> holds up to {}",
            r.config,
            r.config.origin,
            cells.join(", "),
            stress::far::offset_label(r.holds_up_to())
        );
    }
    let failures = stress::far::failures(&rows);
    for f in &failures {
        eprintln!("blinn-phong stress: FAIL {f}");
    }
    Ok(failures.is_empty())
}

/// Checks `n` random scenes (seed 0xC0FFEE, not the report's), printing the failures.
/// `STRESS_DEFAULT_SKIPS` set keeps the renderer's default skips.
fn random_scenes(n: usize, device: &DeviceSelector) -> Result<bool> {
    let mut renderer = Renderer::new(device)?;
    if std::env::var_os("STRESS_DEFAULT_SKIPS").is_none() {
        renderer.set_skips(crate::scene::skip::Skips::NONE);
    }
    let mut failed = 0;
    let mut worst = 0;
    let (mut tie_scenes, mut most_ties) = (0, 0);
    let progress = crate::progress::Progress::steps("stress: random scenes", n as u64);
    for p in stress::random_params(0xC0FFEE, n) {
        let s = stress::check_random(&mut renderer, &p)?;
        progress.step();
        worst = worst.max(s.metrics.max_abs_lsb);
        tie_scenes += usize::from(s.silhouette_ties > 0);
        most_ties = most_ties.max(s.silhouette_ties);
        if !s.passed() {
            failed += 1;
            println!("{p:?}: {}", s.failures.join("; "));
        }
    }
    println!(
        "{n} random scenes: {failed} failed, largest difference off the silhouette {worst} LSB, \
         {tie_scenes} scenes with silhouette depth ties > 2 LSB (at most {most_ties} pixels)"
    );
    Ok(failed == 0)
}

/// Prints the samples of the cases named, on every set; writes their images into `dump`.
fn cases(renderer: &mut Renderer, names: &[String], dump: Option<&Path>) -> Result<bool> {
    let mut ok = true;
    for name in names {
        let case = stress::case(name)
            .ok_or_else(|| Error::invalid("--case", format!("no case {name:?}")))?;
        for set in stress::SETS {
            for s in stress::run_case(renderer, &case, set)? {
                let m = &s.metrics;
                println!(
                    "{} {} {}: max {} LSB, >1 {:.4}%, mismatches {}, covered {}, NaN gl {} ref {}, defined {}{}",
                    s.case,
                    s.set,
                    s.combo,
                    m.max_abs_lsb,
                    m.share_over_1_lsb * 100.0,
                    m.coverage_mismatches,
                    s.covered,
                    s.gl_nonfinite,
                    s.reference_nonfinite,
                    s.defined,
                    match (&s.refused, s.passed()) {
                        (_, false) => format!(" FAIL: {}", s.failures.join("; ")),
                        (Some(why), true) => format!(", refused: {why}"),
                        (None, true) => String::new(),
                    }
                );
                ok &= s.passed();
                if let (Some(dir), None) = (dump, &s.refused) {
                    write_images(renderer, dir, &case, set, s.combo)?;
                }
            }
        }
    }
    Ok(ok)
}

/// Writes GL, reference and difference PNGs (4x enlarged) of one sample into `dir`.
fn write_images(
    renderer: &mut Renderer,
    dir: &Path,
    case: &stress::Case,
    set: ShaderSet,
    combo: stress::Combo,
) -> Result<()> {
    std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
    let (gl, reference) = stress::render_case(renderer, case, set, combo)?;
    let (w, h) = (reference.width, reference.height);
    let gl8 = stress::quantize(&gl, w, h);
    let ref8 = reference.to_rgba8();
    let opts = crate::lab::compare::CompareOptions {
        background: Some(stress::BACKGROUND.map(crate::backend::reference::to_unorm8)),
        mask: None,
    };
    let diff = crate::lab::compare::difference_map(&gl8, &ref8, &opts);
    let name = format!("{}-{set}-{combo}", case.name).replace('/', "-");
    for (tag, img) in [("gl", gl8), ("ref", ref8), ("diff", diff)] {
        let big = image::imageops::resize(
            &img,
            img.width() * 4,
            img.height() * 4,
            image::imageops::FilterType::Nearest,
        );
        crate::output::write_png(&dir.join(format!("{name}-{tag}.png")), &big)?;
    }
    Ok(())
}
