//! The sweep's files: CSV, Markdown tables, the time-against-error chart, and the
//! recommendations for a few error budgets.

use std::fmt::Write as _;
use std::path::Path;

use crate::error::Result;
use crate::lab::bench::frontier::{cheapest_within, pareto};
use crate::lab::bench::plot::{self, Panel, SHADING_COLOURS, Series};
use crate::lab::bench::sweep::{Model, SweepPoint};
use crate::lab::markdown::{Align, Table};
use crate::scene::lighting::{ReflectionModel, ShadingModel};

/// The error budgets the recommendations are given for, RMSE in LSB.
pub(crate) const BUDGETS: [f64; 4] = [0.5, 1.0, 2.0, 4.0];

/// The CSV header.
pub(crate) const CSV_HEADER: &str = "model,segments,triangles,width,height,shading,reflection,frames,\
median_ms,p10_ms,p90_ms,gpu_ms,rmse_lsb,psnr_db,flip_mean,max_abs_lsb,peak_lsb,\
compared_pixels,masked_pixels,coverage_mismatches,truth,pareto";

/// The points grouped as the frontier is: (model, width, height, reflection).
pub(crate) fn groups(points: &[SweepPoint]) -> Vec<Vec<&SweepPoint>> {
    let mut out: Vec<Vec<&SweepPoint>> = Vec::new();
    for p in points {
        let key = |q: &SweepPoint| (q.model, q.width, q.height, q.reflection);
        match out.iter_mut().find(|g| key(g[0]) == key(p)) {
            Some(g) => g.push(p),
            None => out.push(vec![p]),
        }
    }
    out
}

fn time_error(g: &[&SweepPoint]) -> Vec<(f64, f64)> {
    g.iter()
        .map(|p| (p.median_ms(), p.metrics.rmse_lsb))
        .collect()
}

/// Whether each point is on its group's frontier, in the order of `points`.
pub(crate) fn on_frontier(points: &[SweepPoint]) -> Vec<bool> {
    let mut flags = vec![false; points.len()];
    for g in groups(points) {
        for (p, on) in g.iter().zip(pareto(&time_error(&g))) {
            let i = points
                .iter()
                .position(|q| std::ptr::eq(q, *p))
                .expect("a point of the list");
            flags[i] = on;
        }
    }
    flags
}

/// The CSV, one line per point.
pub(crate) fn csv(points: &[SweepPoint]) -> String {
    let mut s = format!("{CSV_HEADER}\n");
    for (p, on) in points.iter().zip(on_frontier(points)) {
        let m = &p.metrics;
        let _ = writeln!(
            s,
            "{},{},{},{},{},{},{},{},{:.4},{:.4},{:.4},{},{:.4},{:.3},{:.5},{},{},{},{},{},{},{}",
            p.model,
            p.segments,
            p.triangles,
            p.width,
            p.height,
            p.shading,
            p.reflection,
            p.frame.frames,
            p.median_ms(),
            crate::lab::bench::ms(p.frame.p10),
            crate::lab::bench::ms(p.frame.p90),
            p.gpu_median.map_or(String::new(), |d| format!(
                "{:.4}",
                crate::lab::bench::ms(d)
            )),
            m.rmse_lsb,
            m.psnr_db,
            m.flip_mean,
            m.max_abs_lsb,
            p.peak_lsb,
            m.compared_pixels,
            m.masked_pixels,
            m.coverage_mismatches,
            p.truth(),
            on
        );
    }
    s
}

fn config(p: &SweepPoint) -> String {
    if p.model.tessellated() {
        format!("{} {}", p.shading, p.segments)
    } else {
        p.shading.to_string()
    }
}

/// The full table in Markdown.
pub(crate) fn table(points: &[SweepPoint]) -> String {
    use Align::{Center, Left, Right};
    let mut t = Table::new([
        ("model", Left),
        ("segments", Right),
        ("triangles", Right),
        ("size", Left),
        ("shading", Left),
        ("reflection", Left),
        ("median ms", Right),
        ("RMSE", Right),
        ("PSNR dB", Right),
        ("FLIP mean", Right),
        ("max LSB", Right),
        ("peak LSB", Right),
        ("Pareto", Center),
    ]);
    for (p, on) in points.iter().zip(on_frontier(points)) {
        let m = &p.metrics;
        t.row([
            p.model.to_string(),
            if p.model.tessellated() {
                p.segments.to_string()
            } else {
                "-".into()
            },
            p.triangles.to_string(),
            format!("{}x{}", p.width, p.height),
            p.shading.to_string(),
            p.reflection.to_string(),
            format!("{:.3}", p.median_ms()),
            format!("{:.3}", m.rmse_lsb),
            format!("{:.1}", m.psnr_db),
            format!("{:.4}", m.flip_mean),
            m.max_abs_lsb.to_string(),
            p.peak_lsb.to_string(),
            if on { "*" } else { "" }.to_owned(),
        ]);
    }
    t.render()
}

/// For each group and budget, the cheapest configuration within it (Markdown).
pub(crate) fn recommendations(points: &[SweepPoint]) -> String {
    let mut t = Table::new([
        ("model", Align::Left),
        ("size", Align::Left),
        ("reflection", Align::Left),
    ]);
    for b in BUDGETS {
        t.column(format!("RMSE <= {b}"), Align::Left);
    }
    for g in groups(points) {
        let te = time_error(&g);
        let mut cells = vec![
            g[0].model.to_string(),
            format!("{}x{}", g[0].width, g[0].height),
            g[0].reflection.to_string(),
        ];
        cells.extend(BUDGETS.iter().map(|&b| match cheapest_within(&te, b) {
            Some(i) => format!("{} ({:.2} ms)", config(g[i]), te[i].0),
            None => "none measured".to_owned(),
        }));
        t.row(cells);
    }
    t.render()
}

fn shading_index(s: ShadingModel) -> usize {
    match s {
        ShadingModel::Flat => 0,
        ShadingModel::Gouraud => 1,
        ShadingModel::Phong => 2,
    }
}

/// The time-against-error chart of one reflection model: a panel per (model, size), a
/// colour per shading model, the Pareto frontier as a black line.
pub(crate) fn chart(points: &[SweepPoint], reflection: ReflectionModel, path: &Path) -> Result<()> {
    let mut panels = Vec::new();
    let mut sizes: Vec<(u32, u32)> = points.iter().map(|p| (p.width, p.height)).collect();
    sizes.sort_unstable();
    sizes.dedup();
    let mut models: Vec<Model> = points.iter().map(|p| p.model).collect();
    models.sort_unstable();
    models.dedup();
    for &(w, h) in &sizes {
        for &model in &models {
            let g: Vec<&SweepPoint> = points
                .iter()
                .filter(|p| {
                    p.model == model && (p.width, p.height) == (w, h) && p.reflection == reflection
                })
                .collect();
            if g.is_empty() {
                continue;
            }
            // The error axis is logarithmic: an exact match (RMSE 0) is drawn at 0.01.
            let te: Vec<(f64, f64)> = time_error(&g)
                .into_iter()
                .map(|(t, e)| (t, e.max(0.01)))
                .collect();
            let mut series: Vec<Series> = [
                ShadingModel::Flat,
                ShadingModel::Gouraud,
                ShadingModel::Phong,
            ]
            .into_iter()
            .map(|s| Series {
                label: s.to_string(),
                colour: SHADING_COLOURS[shading_index(s)],
                points: g
                    .iter()
                    .zip(&te)
                    .filter(|(p, _)| p.shading == s)
                    .map(|(_, &te)| te)
                    .collect(),
                line: true,
                marker: 4,
            })
            .collect();
            let mut front: Vec<(f64, f64)> = te
                .iter()
                .zip(pareto(&te))
                .filter(|(_, on)| *on)
                .map(|(&p, _)| p)
                .collect();
            front.sort_by(|a, b| a.0.total_cmp(&b.0));
            series.push(Series {
                label: "Pareto frontier".into(),
                colour: (0, 0, 0),
                points: front,
                line: true,
                marker: 2,
            });
            panels.push(Panel {
                title: format!("{model} {w}x{h}, {reflection}"),
                x_label: "median frame time, ms".into(),
                y_label: "RMSE vs exact, LSB".into(),
                log_x: true,
                log_y: true,
                series,
            });
        }
    }
    plot::draw(path, &panels, models.len().max(1), (520, 400))
}
