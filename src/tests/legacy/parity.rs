//! The parity matrix: the fixed-function shader set on OpenGL and on the reference
//! against OpenGL's own fixed-function pipeline.

use crate::lab::compare::Metrics;
use image::RgbaImage;

use super::common::{self, legacy, load};
use super::support::{BACKGROUND, matrix, metrics, save, scene_text, within_bounds};

/// The share of compared pixels with any channel differing at all (for the report).
fn share_differing(a: &RgbaImage, b: &RgbaImage) -> f64 {
    let bg = |p: &image::Rgba<u8>| [p[0], p[1], p[2]] == BACKGROUND;
    let (mut n, mut d) = (0usize, 0usize);
    for (pa, pb) in a.pixels().zip(b.pixels()) {
        if !bg(pa) && !bg(pb) {
            n += 1;
            d += usize::from(pa.0[..3] != pb.0[..3]);
        }
    }
    d as f64 / n.max(1) as f64
}

fn row(m: &Metrics, differing: f64) -> String {
    format!(
        "max {} LSB, >0 {:.3}%, >1 {:.4}%, coverage {}",
        m.max_abs_lsb,
        100.0 * differing,
        100.0 * m.share_over_1_lsb,
        m.coverage_mismatches
    )
}

/// The matrix, three ways: OpenGL's fixed-function pipeline (the legacy backend), the
/// fixed-function shader set on OpenGL, and the same set on the f64 reference renderer.
#[test]
fn fixed_function_set_matches_the_legacy_pipeline_and_the_reference() {
    let legacy = legacy();
    let mut gl = common::renderer();
    let configs = matrix();
    assert!(configs.len() >= 20);
    let mut report = Vec::new();
    let mut failures = Vec::new();
    for c in &configs {
        let scene = load(&scene_text(c));
        let want = legacy
            .render(&scene)
            .unwrap_or_else(|e| panic!("{}: legacy backend: {e}", c.name));
        let got = gl
            .render(&scene)
            .unwrap_or_else(|e| panic!("{}: fixed-function set: {e}", c.name));
        let reference = crate::backend::reference::render(&scene)
            .unwrap_or_else(|e| panic!("{}: reference: {e}", c.name));
        let pairs = [
            ("gl-vs-legacy", &want, &got),
            ("reference-vs-legacy", &want, &reference),
            ("reference-vs-gl", &got, &reference),
        ];
        let covered = metrics(&want, &got).compared_pixels;
        let mut line = format!("{:<28} covered {covered:>6}", c.name);
        for (what, a, b) in pairs {
            let m = metrics(a, b);
            line += &format!(" | {what}: {}", row(&m, share_differing(a, b)));
            if !within_bounds(&m) {
                let dir = save(&format!("{}-{what}", c.name), a, b);
                failures.push(format!(
                    "{} {what}: {m:?} (images in {})",
                    c.name,
                    dir.display()
                ));
            }
        }
        report.push(line);
    }
    eprintln!(
        "fixed-function set (GL and reference) vs legacy backend, 256x256:\n{}",
        report.join("\n")
    );
    assert!(
        failures.is_empty(),
        "parity failed:\n{}",
        failures.join("\n")
    );
}
