//! STABILITY.md's per-case tables from the samples: the hazards x backends table (a GL
//! and a reference row per set, then the legacy row), the hazards list, and the table of
//! every combination.

use super::super::{Case, FIXED_FUNCTION_NOTE, Kind, Sample};
use super::CaseSamples;
use crate::lab::markdown::{Align, Table};
use crate::scene::lighting::ShaderSet;

/// The hazards x backends table: per case, a GL and a reference row per set, then the
/// legacy row.
pub(super) fn hazard_table(cases: &[CaseSamples]) -> Table {
    use Align::{Left, Right};
    let mut t = Table::new([
        ("hazard", Left),
        ("backend", Left),
        ("max LSB", Right),
        (">1 LSB", Right),
        ("NaN/Inf", Right),
        ("result", Left),
        ("behaviour", Left),
    ]);
    for c in cases {
        for (set, samples) in &c.by_set {
            for row in set_rows(&c.case, *set, samples) {
                t.row(row);
            }
        }
        t.row(legacy_row(&c.case, &c.legacy));
    }
    t
}

/// The hazard table's two rows of one set: GL's, then the reference's.
fn set_rows(case: &Case, set: ShaderSet, samples: &[Sample]) -> [Vec<String>; 2] {
    let set_refusal = samples.iter().find_map(|s| s.refused.as_deref());
    let note = match (set, set_refusal) {
        (ShaderSet::Corrected, _) => case.defined.to_owned(),
        (ShaderSet::Tutorial, _) => case.tutorial_note.to_owned(),
        (ShaderSet::FixedFunction, Some(why)) => format!("refused: {why}"),
        (ShaderSet::FixedFunction, None) if matches!(case.kind, Kind::Refused(_)) => {
            case.tutorial_note.to_owned()
        }
        (ShaderSet::FixedFunction, None) => FIXED_FUNCTION_NOTE.to_owned(),
    };
    let undefined = samples.iter().filter(|s| !s.defined).count();
    let refused_all = samples.iter().all(|s| s.refused.is_some());
    let result = |failed: bool| match (case.kind, failed) {
        (_, true) => "FAIL".to_owned(),
        (Kind::Refused(_), false) => "refused".to_owned(),
        _ if refused_all => "refused".to_owned(),
        _ if undefined > 0 => format!("undefined ({undefined}/{})", samples.len()),
        _ => "pass".to_owned(),
    };
    let gl_result = result(samples.iter().any(|s| !s.passed()));
    let ref_result = result(samples.iter().any(|s| s.reference_failed));
    let refused = matches!(case.kind, Kind::Refused(_)) || refused_all;
    let (lsb, over) = worst_cells(samples, refused);
    let nan = |f: fn(&Sample) -> usize| match refused {
        true => "-".to_owned(),
        false => samples.iter().map(f).sum::<usize>().to_string(),
    };
    let (gl_nan, ref_nan) = (nan(|s| s.gl_nonfinite), nan(|s| s.reference_nonfinite));
    let name = case.name.to_owned();
    [
        vec![
            name.clone(),
            format!("gl-{set}"),
            lsb,
            over,
            gl_nan,
            gl_result,
            note.clone(),
        ],
        vec![
            name,
            format!("reference-{set}"),
            "-".to_owned(),
            "-".to_owned(),
            ref_nan,
            ref_result,
            note,
        ],
    ]
}

/// The hazard table's "max LSB" and ">1 LSB" cells: the largest difference and the largest
/// share of pixels over 1 LSB over `samples` (`-` where the case was refused).
fn worst_cells(samples: &[Sample], refused: bool) -> (String, String) {
    if refused {
        return ("-".to_owned(), "-".to_owned());
    }
    let max = samples
        .iter()
        .map(|s| s.metrics.max_abs_lsb)
        .max()
        .unwrap_or(0);
    let share = samples
        .iter()
        .map(|s| s.metrics.share_over_1_lsb)
        .fold(0.0, f64::max);
    (max.to_string(), format!("{:.2}%", share * 100.0))
}

/// The hazard table's row of the legacy pipeline (8-bit: no NaN column of its own).
fn legacy_row(case: &Case, samples: &[Sample]) -> Vec<String> {
    let refusal = samples.iter().find_map(|s| s.refused.as_deref());
    let refused =
        matches!(case.kind, Kind::Refused(_)) || samples.iter().all(|s| s.refused.is_some());
    let diverges = super::super::legacy_divergence(case.name);
    let result = match (samples.iter().any(|s| !s.passed()), refused, diverges) {
        (true, _, _) => "FAIL",
        (false, true, _) => "refused",
        (false, false, Some(_)) => "differs (Mesa)",
        (false, false, None) => "pass",
    };
    let note = match (refusal, diverges) {
        (_, Some(why)) => why.to_owned(),
        (Some(why), None) => format!("refused: {why}"),
        (None, None) if matches!(case.kind, Kind::Refused(_)) => case.tutorial_note.to_owned(),
        (None, None) => "the fixed-function pipeline (8-bit framebuffer) against the reference's \
                 fixed-function set, within the bound"
            .to_owned(),
    };
    let (lsb, over) = worst_cells(samples, refused);
    vec![
        case.name.to_owned(),
        "legacy".to_owned(),
        lsb,
        over,
        "n/a".to_owned(),
        result.to_owned(),
        note,
    ]
}

/// The hazards list's item of `case`: what it is, and its wider bound where it has one.
pub(super) fn hazard_item(case: &Case) -> String {
    let wide = match case.kind {
        Kind::Render {
            wide: Some(why),
            bound,
            ..
        } => format!(
            " Bound: at most {} LSB, {:.0}% of pixels over 1 LSB, {} coverage differences: {why}.",
            bound.max_lsb,
            bound.share_over_1 * 100.0,
            bound.coverage_mismatches
        ),
        _ => String::new(),
    };
    format!("**{}**: {}.{wide}", case.name, case.hazard)
}

/// Every combination of every rendered case (refused cases have none), legacy included.
pub(super) fn combination_table(cases: &[CaseSamples]) -> Table {
    use Align::{Left, Right};
    let mut t = Table::new([
        ("hazard", Left),
        ("set", Left),
        ("combination", Left),
        ("max LSB", Right),
        (">1 LSB", Right),
        ("coverage diff.", Right),
        ("covered", Right),
        ("NaN/Inf GL", Right),
        ("NaN/Inf ref", Right),
        ("result", Left),
    ]);
    for c in cases {
        if matches!(c.case.kind, Kind::Refused(_)) {
            continue;
        }
        let rows = c
            .by_set
            .iter()
            .flat_map(|(set, samples)| samples.iter().map(move |s| (set.to_string(), s)))
            .chain(c.legacy.iter().map(|s| ("legacy".to_owned(), s)));
        for (set, s) in rows {
            let result = match (s.passed(), s.defined, set.as_str()) {
                (false, _, _) => "FAIL",
                (true, false, "legacy") => "differs (Mesa)",
                (true, false, _) => "undefined",
                (true, true, _) => "pass",
            };
            t.row([
                s.case.to_owned(),
                set,
                s.combo.to_string(),
                s.metrics.max_abs_lsb.to_string(),
                format!("{:.2}%", s.metrics.share_over_1_lsb * 100.0),
                s.metrics.coverage_mismatches.to_string(),
                s.covered.to_string(),
                s.gl_nonfinite.to_string(),
                s.reference_nonfinite.to_string(),
                result.to_owned(),
            ]);
        }
    }
    t
}
