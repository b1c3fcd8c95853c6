//! The measuring half of STABILITY.md: every case rendered under every shader set and on
//! the legacy pipeline, the random scenes (with and without the renderer's skips) and the
//! far-from-origin study, each sample checked, kept in [`Measurements`] for the writer.

use super::super::far;
use super::super::random::{check_random, random_params};
use super::super::{Case, SETS, Sample, cases, run_case, run_legacy_case};
use super::{REPORT_RANDOM_SCENES, REPORT_SEED};
use crate::backend::Backends;
use crate::error::Result;
use crate::scene::lighting::ShaderSet;
use crate::scene::skip::Skips;

/// One case's samples: under each shader set, and on the legacy pipeline.
pub(crate) struct CaseSamples {
    /// The case.
    pub(crate) case: Case,
    /// Its samples under each set of [`SETS`], in order.
    pub(crate) by_set: Vec<(ShaderSet, Vec<Sample>)>,
    /// The legacy pipeline against the reference's fixed-function set.
    pub(crate) legacy: Vec<Sample>,
}

/// Everything STABILITY.md shows.
pub(crate) struct Measurements {
    /// The GL renderer and its version, `renderer (version)`.
    pub(crate) renderer: String,
    /// Every case.
    pub(crate) cases: Vec<CaseSamples>,
    /// The random scenes with no skips.
    pub(crate) random: Vec<Sample>,
    /// The random scenes with the renderer's default skips.
    pub(crate) random_skipped: Vec<Sample>,
    /// The far-from-origin study.
    pub(crate) far: Vec<far::Row>,
    /// Every failed check, in the order measured.
    pub(crate) failures: Vec<String>,
}

/// Renders everything the report shows.
pub(crate) fn measure(backends: &mut Backends) -> Result<Measurements> {
    let info = backends.gl()?.info();
    let renderer = format!("{} ({})", info.renderer, info.version);
    let mut failures = Vec::new();
    // On a terminal, a bar: a step per case and set, per legacy case, the random scenes, far.
    let steps = cases().len() * (SETS.len() + 1) + 2;
    let progress = crate::progress::Progress::steps("stress", steps as u64);
    let cases = measure_cases(backends, &mut failures, &progress)?;
    let (random, random_skipped) = measure_random(backends, &mut failures)?;
    progress.step();
    let far = far::measure_all(backends)?;
    progress.step();
    drop(progress);
    failures.extend(far::failures(&far));
    Ok(Measurements {
        renderer,
        cases,
        random,
        random_skipped,
        far,
        failures,
    })
}

/// Every case with every set, then on the legacy pipeline; failures appended in that
/// order.
fn measure_cases(
    backends: &mut Backends,
    failures: &mut Vec<String>,
    progress: &crate::progress::Progress,
) -> Result<Vec<CaseSamples>> {
    let renderer = backends.gl()?;
    let mut all = Vec::new();
    for case in cases() {
        let mut by_set = Vec::new();
        for set in SETS {
            let samples = run_case(renderer, &case, set)?;
            for s in &samples {
                for f in &s.failures {
                    failures.push(format!("{} {} {}: {f}", s.case, s.set, s.combo));
                }
            }
            by_set.push((set, samples));
            progress.step();
        }
        all.push(CaseSamples {
            case,
            by_set,
            legacy: Vec::new(),
        });
    }
    // The legacy pipeline against the reference's fixed-function set.
    let legacy = backends.legacy()?;
    for c in &mut all {
        c.legacy = run_legacy_case(legacy, &c.case)?;
        for s in &c.legacy {
            for f in &s.failures {
                failures.push(format!("{} legacy {}: {f}", s.case, s.combo));
            }
        }
        progress.step();
    }
    Ok(all)
}

/// The random scenes, checked with no skips (the reference has none), and measured with
/// the renderer's skips too.
fn measure_random(
    backends: &mut Backends,
    failures: &mut Vec<String>,
) -> Result<(Vec<Sample>, Vec<Sample>)> {
    let renderer = backends.gl()?;
    let randoms = random_params(REPORT_SEED, REPORT_RANDOM_SCENES);
    let skips = renderer.skips();
    renderer.set_skips(Skips::NONE);
    let mut random_samples = Vec::with_capacity(randoms.len());
    for p in &randoms {
        let s = check_random(renderer, p);
        let s = match s {
            Ok(s) => s,
            Err(e) => {
                renderer.set_skips(skips);
                return Err(e);
            }
        };
        for f in &s.failures {
            failures.push(format!("random {p:?}: {f}"));
        }
        random_samples.push(s);
    }
    renderer.set_skips(skips);
    let mut skipped_samples = Vec::with_capacity(randoms.len());
    for p in &randoms {
        skipped_samples.push(check_random(renderer, p)?);
    }
    Ok((random_samples, skipped_samples))
}
