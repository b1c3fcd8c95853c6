//! Writes STABILITY.md: every hazard of `src/lab/stress/` on every backend, with the same
//! library function as `blinn-phong stress` (`lab::stress::write_stability`); the flags
//! below add the studies the report's notes quote.
//!
//! `cargo run --release --example stability [-- --output PATH] [--case NAME...]`
//!
//! With `--case`, prints those cases' samples instead of writing the file. Exits 1 when a
//! check fails (the file is still written, with the failures listed at its end).

use std::path::PathBuf;
use std::process::ExitCode;

use blinn_phong::backend::Backends;
use blinn_phong::backend::opengl::Renderer;
use blinn_phong::gl::DeviceSelector;
use blinn_phong::lab::stress;
use blinn_phong::scene::lighting::ShaderSet;

fn main() -> ExitCode {
    let mut output = PathBuf::from("STABILITY.md");
    let mut only = Vec::new();
    let mut dump = None;
    let mut random = 0usize;
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match (a.as_str(), args.next()) {
            ("--output", Some(v)) => output = v.into(),
            ("--case", Some(v)) => only.push(v),
            ("--far", None) => return far(),
            ("--dump", Some(v)) => dump = Some(PathBuf::from(v)),
            ("--random", Some(v)) => match v.parse() {
                Ok(n) => random = n,
                Err(_) => return usage(),
            },
            _ => return usage(),
        }
    }
    if random > 0 {
        return match random_scenes(random) {
            Ok(true) => ExitCode::SUCCESS,
            Ok(false) => ExitCode::from(1),
            Err(e) => {
                eprintln!("stability: error: {e}");
                ExitCode::from(2)
            }
        };
    }
    match run(&output, &only, dump.as_deref()) {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => ExitCode::from(1),
        Err(e) => {
            eprintln!("stability: error: {e}");
            ExitCode::from(2)
        }
    }
}

fn usage() -> ExitCode {
    eprintln!(
        "usage: stability [--output PATH] [--case NAME]... [--dump DIR] [--random N] | --far"
    );
    ExitCode::from(2)
}

/// Prints the far-from-origin samples (STABILITY.md's section, alone).
fn far() -> ExitCode {
    let mut backends = Backends::new(DeviceSelector::from_flag_or_env(None));
    let rows = match stress::far::measure_all(&mut backends) {
        Ok(rows) => rows,
        Err(e) => {
            eprintln!("stability: error: {e}");
            return ExitCode::from(2);
        }
    };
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
        eprintln!("FAIL {f}");
    }
    if failures.is_empty() {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    }
}

/// Checks `n` random scenes (a seed other than the report's), printing the failures.
fn random_scenes(n: usize) -> blinn_phong::Result<bool> {
    let mut renderer = Renderer::new(&DeviceSelector::from_flag_or_env(None))?;
    if std::env::var_os("STRESS_DEFAULT_SKIPS").is_none() {
        renderer.set_skips(blinn_phong::scene::skip::Skips::NONE);
    }
    let mut failed = 0;
    let mut worst = 0;
    let (mut tie_scenes, mut most_ties) = (0, 0);
    for p in stress::random_params(0xC0FFEE, n) {
        let s = stress::check_random(&mut renderer, &p)?;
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

fn run(
    output: &std::path::Path,
    only: &[String],
    dump: Option<&std::path::Path>,
) -> blinn_phong::Result<bool> {
    let mut backends = Backends::new(DeviceSelector::from_flag_or_env(None));
    if !only.is_empty() {
        let renderer = backends.gl()?;
        let mut ok = true;
        for name in only {
            let case = stress::case(name).ok_or_else(|| {
                blinn_phong::Error::invalid("--case", format!("no case {name:?}"))
            })?;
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
        return Ok(ok);
    }
    let report = stress::write_stability(&mut backends, output)?;
    for f in &report.failures {
        eprintln!("FAIL {f}");
    }
    println!(
        "wrote {} ({} failures)",
        output.display(),
        report.failures.len()
    );
    Ok(report.failures.is_empty())
}

/// Writes GL, reference and difference PNGs (4x enlarged) of one sample into `dir`.
fn write_images(
    renderer: &mut Renderer,
    dir: &std::path::Path,
    case: &stress::Case,
    set: ShaderSet,
    combo: stress::Combo,
) -> blinn_phong::Result<()> {
    std::fs::create_dir_all(dir).map_err(|e| blinn_phong::Error::io(dir, e))?;
    let (gl, reference) = stress::render_case(renderer, case, set, combo)?;
    let (w, h) = (reference.width, reference.height);
    let gl8 = stress::quantize(&gl, w, h);
    let ref8 = reference.to_rgba8();
    let opts = blinn_phong::lab::compare::CompareOptions {
        background: Some(stress::BACKGROUND.map(blinn_phong::backend::reference::to_unorm8)),
        mask: None,
    };
    let diff = blinn_phong::lab::compare::difference_map(&gl8, &ref8, &opts);
    let name = format!("{}-{set}-{combo}", case.name).replace('/', "-");
    for (tag, img) in [("gl", gl8), ("ref", ref8), ("diff", diff)] {
        let big = image::imageops::resize(
            &img,
            img.width() * 4,
            img.height() * 4,
            image::imageops::FilterType::Nearest,
        );
        blinn_phong::output::write_png(&dir.join(format!("{name}-{tag}.png")), &big)?;
    }
    Ok(())
}
