//! STABILITY.md's sections on the randomised scenes (one line per skip setting) and on the
//! far-from-origin study (the largest offset each set holds, then every sample).

use super::super::Sample;
use super::super::far;
use super::super::random::{RANDOM_RANGES, RANDOM_SILHOUETTE_TIES};
use super::REPORT_RANDOM_SCENES;
use crate::lab::markdown::{Align, Doc, Table};
use crate::scene::lighting::{Origin, ShaderSet};

/// The randomised scenes: how they are drawn, one line per skip setting, what passes.
pub(super) fn random_section(doc: &mut Doc, none: &[Sample], default: &[Sample]) {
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
pub(super) fn far_section(doc: &mut Doc, rows: &[far::Row]) {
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
