//! STABILITY.md: every case on every backend, the random scenes, and the notes.
//!
//! [`stability_report`] measures (`measure`: the cases on every set and the legacy
//! pipeline, the random scenes, the far-from-origin study) and then writes the text
//! (`markdown`) from the measurements alone: tables built from the samples and handed to
//! the lab's one Markdown renderer, `lab::markdown`.

use super::cases::EXACT_COINCIDENCE_WHY;
use super::far;
use super::random::{RANDOM_RANGES, RANDOM_SILHOUETTE_TIES, check_random, random_params};
use super::{
    Case, FIXED_FUNCTION_NOTE, Kind, SETS, SIZE, Sample, cases, run_case, run_legacy_case,
};
use crate::backend::Backends;
use crate::error::Result;
use crate::lab::markdown::{Align, Doc, Table};
use crate::scene::lighting::{Origin, ShaderSet};
use crate::scene::skip::Skips;

/// How many randomised scenes the report renders.
pub(crate) const REPORT_RANDOM_SCENES: usize = 64;

/// Every sample of the report, and whether all passed.
pub(crate) struct Report {
    /// STABILITY.md's text.
    pub markdown: String,
    /// Samples that failed a check (with the case and combination in each).
    pub failures: Vec<String>,
}

/// Renders every case with every set and [`REPORT_RANDOM_SCENES`] random scenes, and
/// writes the tables of STABILITY.md.
pub(crate) fn stability_report(backends: &mut Backends) -> Result<Report> {
    let measured = measure(backends)?;
    Ok(Report {
        markdown: markdown(&measured),
        failures: measured.failures,
    })
}

/// Runs [`stability_report`] and writes its Markdown to `output` (atomically): STABILITY.md's
/// one generator, behind both `blinn-phong stress` and `cargo run --example stability`.
pub(crate) fn write_stability(backends: &mut Backends, output: &std::path::Path) -> Result<Report> {
    let report = stability_report(backends)?;
    crate::output::write_atomically(output, report.markdown.as_bytes())?;
    Ok(report)
}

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

/// STABILITY.md's text from the measurements.
pub(crate) fn markdown(m: &Measurements) -> String {
    let mut doc = Doc::new();
    doc.heading(1, "Numerical stability");
    introduction(&mut doc, &m.renderer);
    doc.heading(2, "Hazards x backends")
        .table(&hazard_table(&m.cases));
    doc.heading(2, "The hazards")
        .list(m.cases.iter().map(|c| hazard_item(&c.case)));
    random_section(&mut doc, &m.random, &m.random_skipped);
    far_section(&mut doc, &m.far);
    doc.heading(2, "Notes")
        .paragraph(
            "The counts of random scenes in these notes were measured once, with \
             `cargo run --release --example stability -- --random 6000` (seed 0xC0FFEE), and \
             with that example's `--case NAME --dump DIR`; the tables are regenerated on every \
             run.",
        )
        .loose_list(NOTES);
    doc.heading(2, "Every combination")
        .table(&combination_table(&m.cases));
    if !m.failures.is_empty() {
        doc.heading(2, "Failures").list(&m.failures);
    }
    doc.render()
}

/// How the report was made and what its columns mean.
fn introduction(doc: &mut Doc, renderer: &str) {
    doc.paragraph(format!(
        "Generated by `cargo run --release --example stability` (or `blinn-phong stress -o STABILITY.md`) from \
         `src/lab/stress/`; do not edit by hand. Renderer: {renderer}."
    ))
    .paragraph(format!(
        "Each hazard is a {SIZE}x{SIZE} scene rendered with each shader set: the corrected and \
         tutorial sets under the 8 shading / reflection combinations (flat by both methods, \
         Gouraud, Phong; each with the Phong and the Blinn-Phong reflection model), the \
         fixed-function set under the 2 the pipeline has (flat and Gouraud, Blinn-Phong): by \
         OpenGL into an RGBA32F framebuffer, so that \
         values are seen before the 8-bit clamp, and by the f64 reference. Both float images \
         are then quantized the same way, `round(clamp(c, 0, 1) * 255)` with NaN as 0, and \
         compared with `compare::compare`. `src/tests/stress.rs` runs the same checks, one test per \
         hazard."
    ))
    .paragraph(
        "The **legacy** rows are OpenGL's own fixed-function pipeline (`--backend legacy`, a \
         compatibility context) under the same 2 combinations against the reference's \
         fixed-function set: its framebuffer is RGBA8, so it cannot show NaN (`n/a`).",
    )
    .paragraph(
        "Columns: **max LSB**: the largest 8-bit difference of GL from the reference over the \
         combinations (reference rows: `-`, they are the reference); **>1 LSB**: the largest \
         share of compared pixels more than 1 LSB off; **NaN/Inf**: non-finite channels summed \
         over the images (GL: its float framebuffer; reference: its f64 image); **result**: \
         `pass` when every check held (no NaN/Inf, within the bound, the defined behaviour's \
         property where the case has one, the twin scene where it has one), `refused` for \
         input the loaders refuse as the case requires (or, fixed-function set, a value beyond \
         the pipeline's limits, refused by both backends), `undefined (n/8)` where the tutorial \
         set evaluates an operation GLSL leaves undefined in n of the combinations (its result \
         recorded, not required), `FAIL` otherwise (a GL-vs-reference difference fails the GL row; the reference row \
         fails on its own checks only). The bound is the accuracy bound (at most \
         0.01% of covered pixels more than 1 LSB off, none more than 2, the same coverage) \
         unless the notes below give a wider one.",
    );
}

/// The hazards x backends table: per case, a GL and a reference row per set, then the
/// legacy row.
fn hazard_table(cases: &[CaseSamples]) -> Table {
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
    let diverges = super::legacy_divergence(case.name);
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
fn hazard_item(case: &Case) -> String {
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

/// The randomised scenes: how they are drawn, one line per skip setting, what passes.
fn random_section(doc: &mut Doc, none: &[Sample], default: &[Sample]) {
    use Align::{Left, Right};
    let mut t = Table::new([
        ("GL skips", Left),
        ("NaN/Inf", Right),
        ("max LSB off the silhouette", Right),
        ("scenes with a silhouette tie > 2 LSB", Right),
        ("scenes outside the bound", Right),
    ]);
    for (name, samples) in [("none", none), ("default", default)] {
        let worst = samples
            .iter()
            .map(|s| s.metrics.max_abs_lsb)
            .max()
            .unwrap_or(0);
        let nan: usize = samples
            .iter()
            .map(|s| s.gl_nonfinite + s.reference_nonfinite)
            .sum();
        let outside = samples.iter().filter(|s| !s.passed()).count();
        let ties = samples.iter().filter(|s| s.silhouette_ties > 0).count();
        t.row([
            name.to_owned(),
            nan.to_string(),
            worst.to_string(),
            ties.to_string(),
            outside.to_string(),
        ]);
    }
    doc.heading(2, "Randomised scenes")
        .paragraph(format!(
            "{REPORT_RANDOM_SCENES} scenes from a fixed seed, corrected set (src/tests/stress.rs draws \
             others with proptest; `cargo run --release --example stability -- --random N` draws \
             N more). Ranges: {RANDOM_RANGES}. Both backends render them with no skips (`Skips::NONE`: \
             every object drawn, both sides); the second line uses the renderer's default skips \
             on both (the reference culls the back faces GL culls, `skip::culls_back_faces`)."
        ))
        .table(&t)
        .paragraph(format!(
            "A scene passes with no NaN/Inf, the accuracy bound off the silhouette, and at most \
             {RANDOM_SILHOUETTE_TIES} silhouette pixels more than 2 LSB off (see the notes)."
        ));
}

/// The far-from-origin tables: the largest offset each set holds, then every sample.
fn far_section(doc: &mut Doc, rows: &[far::Row]) {
    let d = far::direction();
    let (w, h) = far::FAR_SIZE;
    doc.heading(2, "Precision far from the origin")
        .paragraph(format!(
            "The bundled default scene (the bunny under one point light) at {w}x{h}, rendered at \
             the origin and translated by 1e3 .. 1e7 along ({:.4}, {:.4}, {:.4}) (camera, light \
             and object together; a direction with no round component, so no coordinate is exact \
             by luck), each translated image compared with the untranslated one by the same \
             backend. A configuration **holds** an offset when at least {:.1}% of all pixels are \
             within 1 LSB in every channel; it is required to hold every offset up to {:e} with \
             `origin = \"camera\"` (the default: matrices composed in f64 and sent relative to the \
             eye, `src/scene/frame.rs`). `origin = \"world\"` sends world coordinates, as the tutorial \
             does. `src/lab/stress/far.rs`; `src/tests/stress.rs` checks the same.",
            d.x,
            d.y,
            d.z,
            far::REQUIRED_SHARE * 100.0,
            far::REQUIRED_UP_TO
        ))
        .paragraph("Largest offset held (every smaller one held too; `-`: not 1e3):")
        .table(&far_held_table(rows))
        .paragraph(
            "With world coordinates the tutorial and corrected sets receive `u_modelMat` with \
             the translation in it and `u_viewMat` with `-eye` in it, each rounded to f32, and \
             multiply them on the GPU in f32: the vertices move by up to half the f32 spacing at \
             the offset (0.03 at 1e6). The fixed-function set and the legacy pipeline receive \
             the modelview, `view * model` composed in f64 and rounded once (what \
             `glLoadMatrixf` takes), so their geometry holds; only the world-space light \
             position, rounded to f32 and carried into eye space by the f32 view matrix, moves, \
             which shows from 1e6. The reference rounds the uniforms as GL receives them and \
             computes in f64, so it loses what the rounding loses. Camera-relative, every \
             backend renders the same image at 1e7 as at the origin.",
        )
        .blank()
        .paragraph(
            "Every sample: the share of pixels within 1 LSB of the untranslated image (the \
             largest difference in LSB):",
        )
        .table(&far_sample_table(rows));
}

/// The largest offset each backend and set holds, by origin.
fn far_held_table(rows: &[far::Row]) -> Table {
    let mut t = Table::new([
        ("backend, shader set", Align::Left),
        ("origin = camera", Align::Right),
        ("origin = world", Align::Right),
    ]);
    let mut groups: Vec<(crate::backend::Backend, ShaderSet)> = Vec::new();
    for r in rows {
        let key = (r.config.backend, r.config.set);
        if !groups.contains(&key) {
            groups.push(key);
        }
    }
    for (backend, set) in groups {
        // The least any of the group's shading models holds.
        let held = |origin: Origin| {
            let mut it = rows.iter().filter(|r| {
                (r.config.backend, r.config.set, r.config.origin) == (backend, set, origin)
            });
            let first = it.next().map(far::Row::holds_up_to);
            it.fold(first.flatten(), |acc, r| match (acc, r.holds_up_to()) {
                (Some(a), Some(b)) => Some(a.min(b)),
                _ => None,
            })
        };
        let name = match backend {
            crate::backend::Backend::Legacy => "legacy (fixed-function pipeline)".to_owned(),
            b => format!("{b}, {set}"),
        };
        t.row([
            name,
            far::offset_label(held(Origin::Camera)),
            far::offset_label(held(Origin::World)),
        ]);
    }
    t
}

/// Every far-from-origin sample, one row per configuration.
fn far_sample_table(rows: &[far::Row]) -> Table {
    let mut t = Table::new([("configuration", Align::Left), ("origin", Align::Left)]);
    for o in far::OFFSETS {
        t.column(format!("{o:e}"), Align::Right);
    }
    t.column("holds up to", Align::Right);
    for r in rows {
        let mut cells = vec![r.config.to_string(), r.config.origin.to_string()];
        cells.extend(
            r.samples
                .iter()
                .map(|s| format!("{:.3}% ({})", s.within_1_lsb * 100.0, s.max_lsb)),
        );
        cells.push(far::offset_label(r.holds_up_to()));
        t.row(cells);
    }
    t
}

/// Every combination of every rendered case (refused cases have none), legacy included.
fn combination_table(cases: &[CaseSamples]) -> Table {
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

/// The seed of the report's random scenes.
pub(crate) const REPORT_SEED: u64 = 0x5EED_0006;

/// What the tables alone do not say, in STABILITY.md's notes.
pub(crate) const NOTES: &[&str] = &[
    "**Tiny, denormal and huge normals.** Vertex normals are normalized on the CPU in f64 \
     before upload (`mesh::unit_normal`, the reference does the same), so a normal scaled by \
     1e-40 (every component an f32 denormal, which llvmpipe flushes to zero), 1e-20 (squared \
     length underflows) or 1e30 (overflows) reaches every shader set as the unit vector it \
     points along; only a zero normal stays zero. Before that change, llvmpipe lit the \
     denormal sphere by ambient only (197 LSB from the reference).",
    "**NaN in the tutorial set.** Where the tutorial's shaders normalize a zero vector \
     (zero normals, the light at a vertex, L = -V), llvmpipe's `clamp` and `dot(N, L) > 0` \
     drop the NaN: no NaN reached its framebuffer in any case (ambient only instead). The \
     reference mirrors GLSL's `normalize` (NaN) and its `clamp` keeps NaN, so its pixels \
     are NaN there (0 after quantization). GLSL leaves all of this undefined: the table \
     shows both as measured. The corrected set defines each case and agrees on both.",
    "**pow(0, 0) in the tutorial set.** With shininess 0 and the Phong reflection model, \
     `pow(clamp(V.R), 0)` is evaluated with a base of 0 wherever V.R <= 0: llvmpipe gives 0 \
     (with the exponent a uniform), the reference's `powf` 1, so they differ by the whole \
     specular term (77 LSB here). The corrected set defines 0^0 = 1.",
    "**Huge triangles.** See huge-triangles-1e6 above: llvmpipe clips and interpolates in \
     f32, the reference in f64.",
    "**Silhouette depth ties (random scenes).** Drawn without culling, a closed mesh's \
     front and back triangles meet at its silhouette with equal depth, and a pixel centre \
     within a depth step of the edge goes to whichever the depth rounding favours; GL (f32 \
     depth) and the reference (f64) round differently. Measured over 6000 random scenes \
     with no skips: 8 scenes, one pixel each, up to 183 LSB. The random scenes compare the \
     silhouette separately and allow 2 such pixels a scene.",
    "**Back-face culling (the renderer's default skips).** The GL renderer culls the back \
     faces of closed meshes by default (src/scene/skip/), and the reference culls the same \
     ones: both take each object's decision from `skip::culls_back_faces` (closed by \
     `skip::closed_objects`, not mirrored, entirely beyond the near plane) and drop the \
     triangles that are clockwise in window coordinates; the reference follows the skips it \
     is given (`reference::render_linear_with`; `render_linear` uses the default ones). Over \
     6000 random scenes with the default skips on both: no silhouette tie over 2 LSB and at \
     most 1 LSB off the silhouette (2 scenes fail on a single coverage mismatch each, as \
     they do with no skips). Before, with the reference drawing both sides: 45 scenes \
     with a silhouette pixel over 2 LSB, and one interior pixel at 16 LSB (a fold of the \
     bunny). Every backend also draws in the same order (`skip::draw_order`: nearest first with \
     `front_to_back`), so exact depth ties between objects go to the same one.",
    "**Flattened closed surfaces.** A closed surface flattened below about 1/100 of its \
     size (at near = distance / 100) has its two sides within a few steps of the 24-bit \
     depth buffer and z-fights; GL and the reference break the ties differently (measured: \
     193 LSB on 18 pixels of a torus scaled [243, 0.008, 3]). The random scenes keep the \
     scale's anisotropy within 100; the fixed cases with extreme scales (scale-1e-3-1-1e3, \
     singular-scale) show one side only.",
    EXACT_COINCIDENCE_WHY,
];

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lab::stress::{combos, empty_metrics};

    /// A sample with made-up figures, varied by `i`.
    fn sample(case: &'static str, set: ShaderSet, combo: super::super::Combo, i: usize) -> Sample {
        let mut metrics = empty_metrics();
        metrics.max_abs_lsb = (i * 7 % 5) as u8;
        metrics.share_over_1_lsb = (i % 4) as f64 * 0.00137;
        metrics.coverage_mismatches = i % 3;
        Sample {
            case,
            set,
            combo,
            gl_nonfinite: i % 5 / 4,
            reference_nonfinite: i % 7 / 6,
            metrics,
            covered: 1000 + i,
            silhouette_ties: i % 9 / 8,
            defined: i % 6 != 1,
            failures: match i % 13 {
                0 => vec![format!("made-up failure {i}")],
                _ => Vec::new(),
            },
            reference_failed: i.is_multiple_of(17),
            refused: (i % 19 == 3).then(|| format!("too much {i}")),
        }
    }

    /// Measurements of every case with made-up samples (`cases` of them, from the
    /// start).
    fn made_up(cases: usize, with_failures: bool) -> Measurements {
        let mut i = 0;
        let mut next = || {
            i += 1;
            i
        };
        let cases = super::super::cases()
            .into_iter()
            .take(cases)
            .map(|case| CaseSamples {
                case,
                by_set: SETS
                    .into_iter()
                    .map(|set| {
                        let samples = combos(set)
                            .iter()
                            .map(|&c| sample(case.name, set, c, next()))
                            .collect();
                        (set, samples)
                    })
                    .collect(),
                legacy: combos(ShaderSet::FixedFunction)
                    .iter()
                    .map(|&c| sample(case.name, ShaderSet::FixedFunction, c, next()))
                    .collect(),
            })
            .collect();
        let combo = super::super::COMBOS[0];
        let random = (0..5)
            .map(|_| sample("random", ShaderSet::Corrected, combo, next()))
            .collect();
        let random_skipped = (0..5)
            .map(|_| sample("random", ShaderSet::Corrected, combo, next()))
            .collect();
        let far = far::configurations()
            .into_iter()
            .enumerate()
            .map(|(k, config)| far::Row {
                config,
                samples: far::OFFSETS
                    .iter()
                    .enumerate()
                    .map(|(j, &offset)| far::Sample {
                        offset,
                        within_1_lsb: 1.0 - (k * j) as f64 * 0.0011,
                        max_lsb: (k + j) as u8,
                    })
                    .collect(),
            })
            .collect();
        Measurements {
            renderer: "TestGL (4.5 (Core Profile) Made Up 1.0)".to_owned(),
            cases,
            random,
            random_skipped,
            far,
            failures: match with_failures {
                true => vec!["one failure".to_owned(), "another".to_owned()],
                false => Vec::new(),
            },
        }
    }

    /// The text of [`markdown`] on [`made_up`] measurements of the first 3 cases, with
    /// failures. Regenerate with `BLESS=1 cargo test --lib lab::stress::report` after a
    /// change to the report's text, and read the diff.
    const MADE_UP: &str = include_str!("testdata/stability-made-up.md");

    #[test]
    fn markdown_of_made_up_measurements() {
        let text = markdown(&made_up(3, true));
        if std::env::var_os("BLESS").is_some() {
            let path = concat!(
                env!("CARGO_MANIFEST_DIR"),
                "/src/lab/stress/testdata/stability-made-up.md"
            );
            std::fs::write(path, &text).unwrap();
        }
        assert!(
            text == MADE_UP,
            "STABILITY.md's writer changed its text (BLESS=1 to accept)"
        );
    }

    #[test]
    fn every_case_has_its_rows() {
        let m = made_up(usize::MAX, false);
        let text = markdown(&m);
        // Per case: two rows per set and the legacy row in the hazard table.
        let rows = text.lines().filter(|l| l.starts_with("| ")).count();
        let rendered: usize = m
            .cases
            .iter()
            .filter(|c| !matches!(c.case.kind, Kind::Refused(_)))
            .map(|c| c.by_set.iter().map(|(_, s)| s.len()).sum::<usize>() + c.legacy.len())
            .sum();
        let mut groups: Vec<_> = m
            .far
            .iter()
            .map(|r| (r.config.backend, r.config.set))
            .collect();
        groups.dedup();
        let far = m.far.len() + groups.len() / 2; // every sample; the held table, by origin
        let headers = 5;
        assert_eq!(rows, m.cases.len() * 7 + rendered + 2 + far + headers);
        assert!(!text.contains("## Failures"));
    }
}
