//! What `bench --suite meshes` writes from its measured rows: the Markdown table with
//! notes for failures, the growth notes (costs faster than linear), the issue's targets,
//! the report around them, the CSV and the chart. Pure functions of the rows (and the
//! run's settings); [`super::run`] calls them once everything is measured.

use std::path::{Path, PathBuf};
use std::time::Duration;

use super::super::meshgen::{Format, SketchupSpec};
use super::super::plot::{self, Panel, Series, significant};
use super::super::{TargetRow, target_table};
use super::{Limits, MeshesConfig, Row, loadavg};
use crate::error::Result;
use crate::lab::markdown::{Align, Table};

/// A triangle count for prose: `10k`, `100k`, `1M`, `2M` (three significant digits).
fn size_label(n: usize) -> String {
    let n = n as f64;
    if n >= 1e6 {
        format!("{}M", significant(n / 1e6))
    } else if n >= 1e3 {
        format!("{}k", significant(n / 1e3))
    } else {
        significant(n)
    }
}

/// A number for a table: three significant digits; `-` when absent.
fn cell(v: Option<f64>) -> String {
    v.filter(|v| v.is_finite())
        .map_or_else(|| "-".into(), significant)
}

/// Triangles as `2,000,000`.
fn thousands(n: usize) -> String {
    let s = n.to_string();
    let mut out = String::new();
    for (i, c) in s.chars().enumerate() {
        if i > 0 && (s.len() - i).is_multiple_of(3) {
            out.push(',');
        }
        out.push(c);
    }
    out
}

/// The table: one row per model.
pub(crate) fn table(rows: &[Row]) -> String {
    let mut t = Table::new([
        ("model", Align::Left),
        ("format", Align::Left),
        ("triangles", Align::Right),
        ("load ms", Align::Right),
        ("upload ms", Align::Right),
        ("draw ms", Align::Right),
        ("total ms (wall)", Align::Right),
        ("peak MiB", Align::Right),
        ("total ms / M tri", Align::Right),
        ("load ms / M tri", Align::Right),
        ("ours parse ms (in process)", Align::Right),
        ("tobj load ms", Align::Right),
        ("f3d ms (wall)", Align::Right),
        ("f3d peak MiB", Align::Right),
        ("ours / f3d", Align::Right),
    ]);
    let mut notes = Vec::new();
    let note = |text: &str, notes: &mut Vec<String>| -> String {
        notes.push(text.to_owned());
        format!("failed [{}]", notes.len())
    };
    for r in rows {
        let m = &r.model;
        let mtri = m.triangles as f64 / 1e6;
        let mut cells = vec![
            m.kind.to_owned(),
            m.format.to_string(),
            thousands(m.triangles),
        ];
        match &r.ours {
            Ok(o) => cells.extend([
                cell(o.load),
                cell(o.upload),
                cell(o.draw),
                cell(Some(o.wall)),
                cell(Some(o.peak_mib)),
                // Per million triangles only for the spheres: the SketchUp-like model's
                // cost is in its groups and textures.
                cell(Some(o.wall / mtri).filter(|_| m.is_sphere())),
                cell(o.load.map(|l| l / mtri).filter(|_| m.is_sphere())),
            ]),
            Err(e) => {
                let n = note(e, &mut notes);
                cells.extend([
                    n,
                    "-".into(),
                    "-".into(),
                    "-".into(),
                    "-".into(),
                    "-".into(),
                    "-".into(),
                ]);
            }
        }
        cells.push(cell(r.ours_parse));
        cells.push(match &r.tobj {
            None => "-".into(),
            Some(Ok(t)) => cell(Some(*t)),
            Some(Err(e)) => note(e, &mut notes),
        });
        match &r.f3d {
            None => cells.extend(["-".into(), "-".into(), "-".into()]),
            Some(Ok(f)) => cells.extend([
                cell(Some(f.wall)),
                cell(Some(f.peak_mib)),
                r.ours
                    .as_ref()
                    .map_or_else(|_| "-".into(), |o| format!("{:.2}", o.wall / f.wall)),
            ]),
            Some(Err(e)) => {
                let n = note(e, &mut notes);
                cells.extend([n, "-".into(), "-".into()]);
            }
        }
        t.row(cells);
    }
    let mut s = t.render();
    if !notes.is_empty() {
        s.push('\n');
        for (i, n) in notes.iter().enumerate() {
            s.push_str(&format!("[{}] {n}\n", i + 1));
        }
    }
    s
}

/// The spheres of `format` whose `value` was measured, as (triangles, value).
fn series(rows: &[Row], format: Format, value: &dyn Fn(&Row) -> Option<f64>) -> Vec<(f64, f64)> {
    rows.iter()
        .filter(|r| r.model.is_sphere() && r.model.format == format)
        .filter_map(|r| Some((r.model.triangles as f64, value(r)?)))
        .collect()
}

/// A cost of a row by name: how to read it, `None` where it was not measured.
type Cost<'a> = (&'a str, &'a dyn Fn(&Row) -> Option<f64>);

/// The costs that grow faster than linearly: for each format and cost, the per-million
/// cost at each size from 100k on, and the local log-log slope between neighbours; a slope
/// over 1.1 is flagged.
pub(crate) fn growth(rows: &[Row]) -> String {
    let costs: [Cost; 6] = [
        ("load", &|r| r.ours.as_ref().ok()?.load),
        ("upload", &|r| r.ours.as_ref().ok()?.upload),
        ("draw", &|r| r.ours.as_ref().ok()?.draw),
        ("total (wall)", &|r| Some(r.ours.as_ref().ok()?.wall)),
        ("peak memory", &|r| Some(r.ours.as_ref().ok()?.peak_mib)),
        ("f3d total (wall)", &|r| {
            Some(r.f3d.as_ref()?.as_ref().ok()?.wall)
        }),
    ];
    let mut out = String::new();
    let mut flagged = 0;
    for format in Format::ALL {
        for (name, value) in &costs {
            let pts: Vec<(f64, f64)> = series(rows, format, value)
                .into_iter()
                .filter(|p| p.0 >= 99_000.0 && p.1 > 0.0)
                .collect();
            if pts.len() < 2 {
                continue;
            }
            let unit = if *name == "peak memory" { "MiB" } else { "ms" };
            let per_m: Vec<String> = pts
                .iter()
                .map(|(n, v)| {
                    format!(
                        "{} {unit} at {}",
                        significant(v / (n / 1e6)),
                        size_label(*n as usize)
                    )
                })
                .collect();
            let mut faster = Vec::new();
            for w in pts.windows(2) {
                let slope = (w[1].1 / w[0].1).ln() / (w[1].0 / w[0].0).ln();
                if slope > 1.1 {
                    faster.push(format!(
                        "{} to {} (slope {slope:.2})",
                        size_label(w[0].0 as usize),
                        size_label(w[1].0 as usize)
                    ));
                }
            }
            let overall = plot::log_log_slope(&pts).map_or(String::new(), |(s, _)| {
                format!("; log-log slope {s:.2} over all")
            });
            let verdict = if faster.is_empty() {
                "no faster than linear".to_owned()
            } else {
                flagged += 1;
                format!("**faster than linear** from {}", faster.join(", "))
            };
            out.push_str(&format!(
                "- {format} {name}: per M triangles {}{overall}: {verdict}\n",
                per_m.join(", ")
            ));
        }
    }
    if out.is_empty() {
        return "Too few sizes measured to compare the cost per million triangles.\n".into();
    }
    format!(
        "Cost per million triangles from 100k triangles on (below that fixed costs dominate), \
         and the local log-log slope between neighbouring sizes (1 = linear; above 1.1 is \
         flagged): {flagged} of the costs grow faster than linearly somewhere. On a loaded \
         machine a single run's slope is off by 0.2 or more: f3d's rows, which this program \
         does not change, show the noise; trust a flag that holds over several sizes and \
         runs.\n\n{out}"
    )
}

/// The issue's targets, from the rows.
pub(crate) fn targets(rows: &[Row]) -> Vec<TargetRow> {
    let verdict = |ok: bool| if ok { "met" } else { "missed" }.to_owned();
    let two_m: Vec<&Row> = rows
        .iter()
        .filter(|r| r.model.is_sphere() && r.model.triangles == 2_000_000)
        .collect();
    let mut out = Vec::new();
    // 1. The 2M sphere end to end against f3d.
    let target = "2M-triangle sphere end to end, PLY/STL/OBJ: ratio to f3d <= 0.5".to_owned();
    if two_m.is_empty() {
        out.push((
            target,
            "not in this run (only smaller spheres: --quick, or --up-to below 2M)".into(),
            "-".into(),
        ));
    } else {
        let mut parts = Vec::new();
        let mut all = true;
        for r in &two_m {
            match (&r.ours, &r.f3d) {
                (Ok(o), Some(Ok(f))) => {
                    let ratio = o.wall / f.wall;
                    all &= ratio <= 0.5;
                    parts.push(format!(
                        "{} {} against {} ms: {ratio:.2}",
                        r.model.format,
                        significant(o.wall),
                        significant(f.wall)
                    ));
                }
                (Err(e), _) => {
                    all = false;
                    parts.push(format!("{}: ours failed ({e})", r.model.format));
                }
                (_, None) => {
                    all = false;
                    parts.push(format!("{}: f3d not run", r.model.format));
                }
                (_, Some(Err(e))) => {
                    all = false;
                    parts.push(format!("{}: f3d failed ({e})", r.model.format));
                }
            }
        }
        out.push((target, parts.join("; "), verdict(all)));
    }
    // 2. Peak memory of the 2M PLY.
    let target = "peak memory rendering the 2M PLY <= 300 MiB".to_owned();
    match two_m.iter().find(|r| r.model.format == Format::Ply) {
        None => out.push((target, "not in this run".into(), "-".into())),
        Some(r) => match &r.ours {
            Ok(o) => out.push((
                target,
                format!(
                    "{} MiB (ru_maxrss of the render process)",
                    significant(o.peak_mib)
                ),
                verdict(o.peak_mib <= 300.0),
            )),
            Err(e) => out.push((target, format!("failed: {e}"), "missed".into())),
        },
    }
    // 3. The SketchUp-like OBJ.
    let target = "~5,000-group textured OBJ: no slower than f3d, <= 400 MiB".to_owned();
    match rows.iter().find(|r| !r.model.is_sphere()) {
        None => out.push((target, "not in this run".into(), "-".into())),
        Some(r) => match (&r.ours, &r.f3d) {
            (Err(e), _) => out.push((target, format!("failed: {e}"), "missed".into())),
            (Ok(o), f) => {
                let mem_ok = o.peak_mib <= 400.0;
                let (against, time_ok) = match f {
                    Some(Ok(f)) => (
                        format!(
                            " against f3d's {} ms ({:.2}x)",
                            significant(f.wall),
                            o.wall / f.wall
                        ),
                        Some(o.wall <= f.wall),
                    ),
                    Some(Err(e)) => (format!("; f3d failed ({e})"), None),
                    None => ("; f3d not run".into(), None),
                };
                out.push((
                    target,
                    format!(
                        "{} ms{against}, {} MiB peak",
                        significant(o.wall),
                        significant(o.peak_mib)
                    ),
                    match time_ok {
                        Some(t) => verdict(t && mem_ok),
                        None if !mem_ok => "missed".into(),
                        None => "-".into(),
                    },
                ));
            }
        },
    }
    out
}

/// The report: how it was measured, the table, growth, targets.
pub(super) fn report(
    rows: &[Row],
    config: &MeshesConfig,
    f3d: &std::result::Result<(PathBuf, String), String>,
    limits: Limits,
    elapsed: Duration,
    load_at_start: &str,
) -> Result<String> {
    let spec = SketchupSpec::issue();
    let f3d_note = match f3d {
        Ok((_, version)) => format!(
            "f3d ({version}) end to end on the same file: `f3d --output=X.png \
             --resolution=1024,768 FILE` under the X server of DISPLAY (Xvfb), process start \
             to exit, and its peak resident memory"
        ),
        Err(why) => format!("no f3d column: {why}"),
    };
    let mut md = format!(
        "## Mesh scale: `bench --suite meshes`\n\n\
         Each model rendered by `blinn-phong render --mesh FILE --size 1024x768 -o OUT.png \
         --timings` as a child process: load, upload and draw are its `--timings` phases \
         (the load runs alongside context creation, on another thread), total is the \
         child's wall time from spawn to exit, peak its `ru_maxrss` (wait4). Side by side \
         in the same run: our OBJ parser and tobj 4 (single index, triangulated, f64, MTL \
         read, no textures) loading the OBJ in the bench process, alternating, after every \
         child has run (a child's peak memory would count the bench process's), and \
         {f3d_note}. Our render and f3d alternate run by run; medians of {runs} run(s) each, no untimed warm-up (the files were just \
         written, so in the page cache). Spheres: full UV grids (pole rows' degenerate \
         triangles included; 1000 x 1000 is 2,000,000 triangles over 1,002,001 vertices), \
         OBJ with v/vt/vn, binary PLY (x y z nx ny nz), binary STL. SketchUp-like: {} groups \
         (`g` + `usemtl`) of boxes and quads, {} triangles, {} materials over {} texture \
         PNGs of {tex}x{tex}, one texture used by {} groups. Children are killed over {} MiB \
         or {} s. {} s in all; load average at the start {load_at_start}, at the end {}; {} \
         threads.\n\n",
        spec.groups,
        thousands(spec.triangles),
        spec.materials,
        spec.textures,
        spec.shared_groups,
        limits.max_rss >> 20,
        limits.max_time.as_secs(),
        elapsed.as_secs(),
        loadavg(),
        std::thread::available_parallelism().map_or(1, |n| n.get()),
        runs = config.runs.max(1),
        tex = config.texture_size,
    );
    md.push_str(&table(rows));
    md.push_str("\n### Where the cost grows faster than linearly\n\n");
    md.push_str(&growth(rows));
    md.push_str("\n### Targets\n\n");
    md.push_str(&target_table(&targets(rows)));
    md.push_str(&format!(
        "\n![time against triangles]({})\n\nLog-log, against triangles: per format, ours' \
         load, upload, draw and total (wall), f3d's total, tobj's load (OBJ); last panel, \
         peak resident memory of each.\n",
        config.out.join("meshes.png").display()
    ));
    Ok(md)
}

/// The rows as CSV.
pub(super) fn csv(rows: &[Row]) -> String {
    let mut s = String::from(
        "model,format,triangles,vertices,bytes,load_ms,upload_ms,draw_ms,total_ms,peak_mib,tobj_ms,f3d_ms,f3d_peak_mib,failure\n",
    );
    let f = |v: Option<f64>| v.map_or_else(String::new, |v| format!("{v:.3}"));
    for r in rows {
        let o = r.ours.as_ref().ok();
        let t = r.tobj.as_ref().and_then(|t| t.as_ref().ok().copied());
        let g = r.f3d.as_ref().and_then(|g| g.as_ref().ok());
        let mut failures: Vec<String> = Vec::new();
        if let Err(e) = &r.ours {
            failures.push(format!("ours: {e}"));
        }
        if let Some(Err(e)) = &r.tobj {
            failures.push(format!("tobj: {e}"));
        }
        if let Some(Err(e)) = &r.f3d {
            failures.push(format!("f3d: {e}"));
        }
        s.push_str(&format!(
            "{},{},{},{},{},{},{},{},{},{},{},{},{},\"{}\"\n",
            r.model.kind,
            r.model.format,
            r.model.triangles,
            r.model.vertices,
            r.model.bytes,
            f(o.and_then(|o| o.load)),
            f(o.and_then(|o| o.upload)),
            f(o.and_then(|o| o.draw)),
            f(o.map(|o| o.wall)),
            f(o.map(|o| o.peak_mib)),
            f(t),
            f(g.map(|g| g.wall)),
            f(g.map(|g| g.peak_mib)),
            failures.join("; ").replace('"', "'"),
        ));
    }
    s
}

/// The chart: a panel per format (ours' phases and total, f3d's total, tobj's load), then
/// peak memory.
pub(super) fn plot_rows(rows: &[Row], path: &Path) -> Result<()> {
    let line = |label: &str, colour, points| Series {
        label: label.into(),
        colour,
        points,
        line: true,
        marker: 3,
    };
    let ours = |r: &Row| r.ours.as_ref().ok().cloned();
    let f3d = |r: &Row| r.f3d.as_ref().and_then(|f| f.as_ref().ok()).cloned();
    let mut panels = Vec::new();
    for format in Format::ALL {
        let mut s = vec![
            line(
                "load",
                (214, 39, 40),
                series(rows, format, &|r| ours(r)?.load),
            ),
            line(
                "upload",
                (44, 160, 44),
                series(rows, format, &|r| ours(r)?.upload),
            ),
            line(
                "draw",
                (31, 119, 180),
                series(rows, format, &|r| ours(r)?.draw),
            ),
            line(
                "total (wall)",
                (0, 0, 0),
                series(rows, format, &|r| Some(ours(r)?.wall)),
            ),
            line(
                "f3d total",
                (148, 103, 189),
                series(rows, format, &|r| Some(f3d(r)?.wall)),
            ),
        ];
        if format == Format::Obj {
            s.push(line(
                "tobj load",
                (255, 127, 14),
                series(rows, format, &|r| r.tobj.as_ref()?.as_ref().ok().copied()),
            ));
        }
        panels.push(Panel {
            title: format!("{format}: time against triangles"),
            x_label: "triangles".into(),
            y_label: "ms".into(),
            log_x: true,
            log_y: true,
            series: s,
        });
    }
    let colours = [(214, 39, 40), (44, 160, 44), (31, 119, 180)];
    let mut mem = Vec::new();
    for (format, c) in Format::ALL.into_iter().zip(colours) {
        mem.push(line(
            &format!("{format}"),
            c,
            series(rows, format, &|r| Some(ours(r)?.peak_mib)),
        ));
        mem.push(Series {
            line: false,
            marker: 5,
            ..line(
                &format!("f3d {format}"),
                c,
                series(rows, format, &|r| Some(f3d(r)?.peak_mib)),
            )
        });
    }
    panels.push(Panel {
        title: "peak resident memory".into(),
        x_label: "triangles".into(),
        y_label: "MiB".into(),
        log_x: true,
        log_y: true,
        series: mem,
    });
    plot::draw(path, &panels, 2, (640, 480))
}

#[cfg(test)]
mod tests {
    use super::super::{Model, Run};
    use super::*;

    fn model(format: Format, triangles: usize) -> Model {
        Model {
            kind: "sphere",
            format,
            path: PathBuf::from("m"),
            triangles,
            vertices: triangles / 2,
            bytes: 0,
        }
    }

    fn run(wall: f64, load: f64) -> Run {
        Run {
            wall,
            peak_mib: wall / 10.0,
            load: Some(load),
            upload: Some(1.0),
            draw: Some(2.0),
        }
    }

    #[test]
    fn the_table_has_a_row_per_model_and_notes_for_failures() {
        let rows = vec![
            Row {
                model: model(Format::Ply, 2_000_000),
                ours: Ok(run(1000.0, 500.0)),
                tobj: None,
                ours_parse: None,
                f3d: Some(Ok(Run {
                    wall: 4000.0,
                    peak_mib: 900.0,
                    ..Run::default()
                })),
            },
            Row {
                model: model(Format::Obj, 2_000_000),
                ours: Err("killed over 100 MiB".into()),
                tobj: Some(Ok(321.0)),
                ours_parse: Some(160.0),
                f3d: Some(Err("f3d wrote no PNG".into())),
            },
        ];
        let t = table(&rows);
        let lines: Vec<&str> = t.lines().collect();
        assert!(lines[0].starts_with("| model | format | triangles | load ms |"));
        assert_eq!(
            lines[2],
            "| sphere | PLY | 2,000,000 | 500 | 1 | 2 | 1000 | 100 | 500 | 250 | - | - | 4000 | 900 | 0.25 |"
        );
        assert_eq!(
            lines[3],
            "| sphere | OBJ | 2,000,000 | failed [1] | - | - | - | - | - | - | 160 | 321 | failed [2] | - | - |"
        );
        assert_eq!(lines[5], "[1] killed over 100 MiB");
        assert_eq!(lines[6], "[2] f3d wrote no PNG");
        let targets = targets(&rows);
        assert_eq!(targets.len(), 3);
        assert_eq!(targets[1].2, "met"); // 100 MiB
        assert_eq!(targets[0].2, "missed"); // OBJ failed
    }

    #[test]
    fn growth_flags_costs_faster_than_linear() {
        let rows: Vec<Row> = [
            (100_000, 100.0),
            (1_000_000, 1000.0),
            (10_000_000, 30_000.0),
        ]
        .into_iter()
        .map(|(n, wall)| Row {
            model: model(Format::Stl, n),
            ours: Ok(run(wall, wall / 2.0)),
            tobj: None,
            ours_parse: None,
            f3d: None,
        })
        .collect();
        let g = growth(&rows);
        assert!(
            g.contains(
                "- STL total (wall): per M triangles 1000 ms at 100k, 1000 ms at 1M, 3000 ms at 10M"
            ),
            "{g}"
        );
        assert!(
            g.contains("**faster than linear** from 1M to 10M (slope 1.48)"),
            "{g}"
        );
        assert!(
            g.contains("- STL upload: per M triangles 10 ms at 100k"),
            "{g}"
        );
        assert!(g.contains("STL upload: per M triangles 10 ms at 100k, 1 ms at 1M, 0.1 ms at 10M; log-log slope 0.00 over all: no faster than linear"), "{g}");
    }
}
