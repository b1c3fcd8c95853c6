//! `bench --suite meshes`: the scale table of issue 20. Generates UV spheres of 10k to 10M
//! triangles as PLY, STL and OBJ, and a SketchUp-like textured OBJ of some 5,000 groups
//! ([`super::meshgen`]), then renders each with this program as a child process
//! (`render --mesh FILE --size 1024x768 --timings`: its phases from stderr, its wall time
//! and peak resident memory from `wait4`), and, side by side in the same run, tobj's load
//! of each OBJ (in this process) and f3d end to end on the same file (under the X server
//! `DISPLAY` names). The tools alternate run by run; the table gives medians.
//!
//! A child is killed when its resident memory passes a cap (8 GiB, or 60% of the memory
//! available at the start when that is less) or when it runs for 10 minutes: the table
//! says so instead of a time. Everything is written under the output folder.
//!
//! The parts: [`child`] runs a watched child process (memory and time caps, `wait4`'s
//! peak memory); [`report`](mod@report) turns the measured rows into the table, the growth notes,
//! the targets, the CSV and the chart. This file holds the rows and the runs that fill
//! them.

mod child;
mod report;

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

use self::child::{Limits, run_child};
use self::report::{csv, plot_rows, report, targets};
use super::meshgen::{self, Format, SketchupSpec, SphereGrid, short_count};
use super::{TargetRow, write_file};
use crate::error::{Error, Result};

/// The sphere sizes of the suite, in triangles (each rounded to a square grid).
pub(crate) const SIZES: [usize; 6] = [
    10_000, 100_000, 1_000_000, 2_000_000, 10_000_000, 20_000_000,
];

/// What the suite runs.
#[derive(Clone, Debug)]
pub(crate) struct MeshesConfig {
    /// Where the models, renders, logs and reports go.
    pub out: PathBuf,
    /// Runs of each tool on each file (medians reported).
    pub runs: usize,
    /// The largest sphere, in triangles.
    pub up_to: usize,
    /// Texture size of the SketchUp-like model, pixels square.
    pub texture_size: u32,
    /// Only the models the issue's targets name: the largest sphere size up to `up_to`
    /// (the 2M one) and the SketchUp-like model (`bench --suite targets`).
    pub targets_only: bool,
}

/// One measured model file.
#[derive(Clone, Debug)]
pub(crate) struct Model {
    /// "sphere" or "SketchUp-like".
    pub kind: &'static str,
    pub format: Format,
    pub path: PathBuf,
    pub triangles: usize,
    pub vertices: usize,
    pub bytes: u64,
}

impl Model {
    fn is_sphere(&self) -> bool {
        self.kind == "sphere"
    }
}

/// One run of a child process.
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct Run {
    /// Spawn to exit, ms.
    pub wall: f64,
    /// Peak resident memory (`ru_maxrss`), MiB.
    pub peak_mib: f64,
    /// `render --timings`' phases, ms (`None` for f3d).
    pub load: Option<f64>,
    pub upload: Option<f64>,
    pub draw: Option<f64>,
}

/// The medians of a tool's runs on one file, or why it has none.
pub(crate) type Summary = std::result::Result<Run, String>;

/// A row of the table: a model and what each tool measured on it.
#[derive(Clone, Debug)]
pub(crate) struct Row {
    pub model: Model,
    pub ours: Summary,
    /// tobj's load, ms (OBJ only).
    pub tobj: Option<std::result::Result<f64, String>>,
    /// Our OBJ parser in this process, in the same rounds as tobj, ms (OBJ only).
    pub ours_parse: Option<f64>,
    /// f3d end to end (`None`: f3d not run).
    pub f3d: Option<Summary>,
}

/// `render --timings`' stderr: each `   12.34 ms  phase name` line as (name, ms).
pub(crate) fn parse_timings(stderr: &str) -> Vec<(String, f64)> {
    stderr
        .lines()
        .filter_map(|l| {
            let (ms, name) = l.trim().split_once(" ms  ")?;
            Some((name.trim().to_owned(), ms.trim().parse::<f64>().ok()?))
        })
        .collect()
}

/// The time of the first phase whose name starts with `prefix`.
fn phase(phases: &[(String, f64)], prefix: &str) -> Option<f64> {
    phases
        .iter()
        .find(|(n, _)| n.starts_with(prefix))
        .map(|p| p.1)
}

/// Our OBJ parser and tobj's load of the OBJ at `path`, one after the other in this process
/// ([`crate::scene::mesh::time_against_tobj`]: tobj single index, triangulated, f64; its
/// MTL read, no textures): the two times and the triangle count they agree on.
fn tobj_load(path: &Path) -> Result<(Duration, Duration, usize)> {
    crate::scene::mesh::time_against_tobj(path, 1)
}

/// The first directory of `PATH` holding an executable `name`.
fn find_in_path(name: &str) -> Option<PathBuf> {
    std::env::var_os("PATH").and_then(|paths| {
        std::env::split_paths(&paths)
            .map(|d| d.join(name))
            .find(|p| p.is_file())
    })
}

/// Whether f3d runs here, and if not why.
fn f3d_available() -> std::result::Result<(PathBuf, String), String> {
    let Some(f3d) = find_in_path("f3d") else {
        return Err("f3d is not on PATH (scripts/meshes.sh installs it)".into());
    };
    if std::env::var_os("DISPLAY").is_none_or(|d| d.is_empty()) {
        return Err(
            "DISPLAY is unset: f3d needs an X server (scripts/meshes.sh starts Xvfb)".into(),
        );
    }
    let version = Command::new(&f3d)
        .arg("--version")
        .output()
        .ok()
        .map(|o| {
            let text = String::from_utf8_lossy(&o.stdout).into_owned();
            text.lines()
                .find(|l| !l.trim().is_empty())
                .unwrap_or("f3d")
                .trim()
                .to_owned()
        })
        .unwrap_or_else(|| "f3d".into());
    Ok((f3d, version))
}

/// The medians of the successful runs, or the first failure.
fn summarize(runs: &[std::result::Result<Run, String>]) -> Summary {
    if let Some(Err(e)) = runs.iter().find(|r| r.is_err()) {
        return Err(e.clone());
    }
    let ok: Vec<&Run> = runs.iter().filter_map(|r| r.as_ref().ok()).collect();
    if ok.is_empty() {
        return Err("not run".into());
    }
    let med = |f: &dyn Fn(&Run) -> Option<f64>| median(ok.iter().filter_map(|r| f(r)).collect());
    Ok(Run {
        wall: med(&|r| Some(r.wall)).unwrap_or(f64::NAN),
        peak_mib: med(&|r| Some(r.peak_mib)).unwrap_or(f64::NAN),
        load: med(&|r| r.load),
        upload: med(&|r| r.upload),
        draw: med(&|r| r.draw),
    })
}

fn median(mut v: Vec<f64>) -> Option<f64> {
    v.sort_by(f64::total_cmp);
    (!v.is_empty()).then(|| v[(v.len() - 1) / 2])
}

/// The suite: generates the models into `OUT/models`, measures, writes `meshes.md`,
/// `meshes.csv` and `meshes.png` into OUT; returns the Markdown.
pub(crate) fn meshes_suite(config: &MeshesConfig) -> Result<String> {
    Ok(run(config)?.0)
}

/// The issue's target rows alone (`bench --suite targets`): the 2M-triangle sphere in each
/// format (100k with `quick`) and the SketchUp-like model, with f3d where it can run.
pub(crate) fn target_rows(out: &Path, quick: bool) -> Result<Vec<TargetRow>> {
    let config = MeshesConfig {
        out: out.join("meshes-targets"),
        runs: if quick { 1 } else { 3 },
        up_to: if quick { 100_000 } else { 2_000_000 },
        texture_size: 1024,
        targets_only: true,
    };
    let rows = run(&config)?.1;
    // The models are big (hundreds of MB): not kept.
    let _ = std::fs::remove_dir_all(config.out.join("models"));
    Ok(targets(&rows))
}

/// Generates and measures the models; the report and the rows.
fn run(config: &MeshesConfig) -> Result<(String, Vec<Row>)> {
    let out = &config.out;
    let (models_dir, renders, logs) = (out.join("models"), out.join("renders"), out.join("logs"));
    for d in [&models_dir, &renders, &logs] {
        std::fs::create_dir_all(d).map_err(|e| Error::io(d, e))?;
    }
    let models = generate(config, &models_dir)?;
    let exe = std::env::current_exe().map_err(|e| Error::io("the running program", e))?;
    let f3d = f3d_available();
    if let Err(why) = &f3d {
        eprintln!("meshes: no f3d column: {why}");
    }
    let limits = Limits::for_this_machine();
    let started = Instant::now();
    let load_at_start = loadavg();
    let mut rows = Vec::new();
    for model in &models {
        rows.push(measure(
            model,
            config.runs,
            &exe,
            f3d.as_ref().ok(),
            limits,
            &renders,
            &logs,
        ));
    }
    for row in &mut rows {
        parse_in_process(row, config.runs);
    }
    let elapsed = started.elapsed();
    let md = report(&rows, config, &f3d, limits, elapsed, &load_at_start)?;
    write_file(out, "meshes.csv", &csv(&rows))?;
    plot_rows(&rows, &out.join("meshes.png"))?;
    write_file(out, "meshes.md", &md)?;
    Ok((md, rows))
}

fn loadavg() -> String {
    std::fs::read_to_string("/proc/loadavg")
        .map(|t| t.split_whitespace().take(3).collect::<Vec<_>>().join(" "))
        .unwrap_or_default()
}

/// Writes every model; returns them smallest first, the SketchUp-like one last.
fn generate(config: &MeshesConfig, dir: &Path) -> Result<Vec<Model>> {
    let mut models = Vec::new();
    let sizes: Vec<usize> = SIZES
        .iter()
        .copied()
        .filter(|&n| n <= config.up_to)
        .collect();
    let sizes = if config.targets_only {
        sizes.last().copied().into_iter().collect()
    } else {
        sizes
    };
    for n in sizes {
        let grid = SphereGrid::for_triangles(n);
        for format in Format::ALL {
            let path = dir.join(format!("sphere-{}.{}", short_count(n), format.ext()));
            let start = Instant::now();
            meshgen::write_sphere(&path, grid, format)?;
            let bytes = std::fs::metadata(&path)
                .map_err(|e| Error::io(&path, e))?
                .len();
            eprintln!(
                "meshes: wrote {} ({} MiB) in {:.1} s",
                path.display(),
                bytes >> 20,
                start.elapsed().as_secs_f64()
            );
            models.push(Model {
                kind: "sphere",
                format,
                path,
                triangles: grid.triangles(),
                vertices: if format == Format::Stl {
                    3 * grid.triangles()
                } else {
                    grid.vertices()
                },
                bytes,
            });
        }
    }
    let spec = SketchupSpec {
        texture_size: config.texture_size,
        ..SketchupSpec::issue()
    };
    let start = Instant::now();
    let files = meshgen::write_sketchup(&dir.join("sketchup"), &spec)?;
    let bytes = std::fs::metadata(&files.obj)
        .map_err(|e| Error::io(&files.obj, e))?
        .len();
    eprintln!(
        "meshes: wrote {} and its {} textures in {:.1} s",
        files.obj.display(),
        spec.textures,
        start.elapsed().as_secs_f64()
    );
    models.push(Model {
        kind: "SketchUp-like",
        format: Format::Obj,
        path: files.obj,
        triangles: spec.triangles,
        vertices: files.vertices,
        bytes,
    });
    Ok(models)
}

/// Measures one model: `runs` rounds of ours, tobj (OBJ), f3d, in turn.
fn measure(
    model: &Model,
    runs: usize,
    exe: &Path,
    f3d: Option<&(PathBuf, String)>,
    limits: Limits,
    renders: &Path,
    logs: &Path,
) -> Row {
    let stem = model
        .path
        .file_stem()
        .map_or_else(|| "model".into(), |s| s.to_string_lossy().into_owned());
    let tag = format!("{stem}-{}", model.format.ext());
    let (mut ours, mut theirs) = (Vec::new(), Vec::new());
    for round in 0..runs.max(1) {
        eprintln!("meshes: {tag} round {}/{}", round + 1, runs.max(1));
        let png = renders.join(format!("ours-{tag}.png"));
        let log = logs.join(format!("ours-{tag}-{round}.log"));
        let mut cmd = Command::new(exe);
        cmd.arg("render")
            .arg("--mesh")
            .arg(&model.path)
            .args(["--size", "1024x768", "--timings", "-o"])
            .arg(&png);
        ours.push(run_child(&mut cmd, &log, limits).map(|(wall, peak)| {
            let phases = parse_timings(&std::fs::read_to_string(&log).unwrap_or_default());
            Run {
                wall: super::ms(wall),
                peak_mib: peak as f64 / f64::from(1 << 20),
                load: phase(&phases, "scene and mesh loading"),
                upload: phase(&phases, "upload"),
                draw: phase(&phases, "drawing"),
            }
        }));
        if let Some((f3d, _)) = f3d {
            let png = renders.join(format!("f3d-{tag}.png"));
            let log = logs.join(format!("f3d-{tag}-{round}.log"));
            // So that a PNG left by an earlier round cannot pass for this one's.
            let _ = std::fs::remove_file(&png);
            let mut cmd = Command::new(f3d);
            cmd.arg(format!("--output={}", png.display()))
                .arg("--resolution=1024,768")
                .arg(&model.path);
            theirs.push(run_child(&mut cmd, &log, limits).and_then(|(wall, peak)| {
                if png.is_file() {
                    Ok(Run {
                        wall: super::ms(wall),
                        peak_mib: peak as f64 / f64::from(1 << 20),
                        ..Run::default()
                    })
                } else {
                    Err(format!("f3d wrote no PNG (log: {})", log.display()))
                }
            }));
        }
    }
    Row {
        model: model.clone(),
        ours: summarize(&ours),
        tobj: None,
        ours_parse: None,
        f3d: f3d.map(|_| summarize(&theirs)),
    }
}

/// Our OBJ parser and tobj on the OBJ of `row`, `runs` times in this process: its `tobj`
/// and `ours_parse`. Run after every child process of the suite, because a child's
/// `ru_maxrss` starts from the peak of the process it was spawned from (Linux counts the
/// parent's memory it is spawned in): a big parse here would inflate every later child's
/// peak.
fn parse_in_process(row: &mut Row, runs: usize) {
    if row.model.format != Format::Obj {
        return;
    }
    let (mut tobj, mut parse) = (Vec::new(), Vec::new());
    for _ in 0..runs.max(1) {
        tobj.push(match tobj_load(&row.model.path) {
            Ok((o, t, n)) if n == row.model.triangles => {
                parse.push(super::ms(o));
                Ok(super::ms(t))
            }
            Ok((_, _, n)) => Err(format!("tobj read {n} triangles")),
            Err(e) => Err(e.to_string()),
        });
    }
    row.tobj = Some(match tobj.iter().find_map(|r| r.as_ref().err()) {
        Some(e) => Err(e.clone()),
        None => Ok(median(tobj.into_iter().filter_map(Result::ok).collect()).unwrap_or(f64::NAN)),
    });
    row.ours_parse = median(parse);
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The stderr of `blinn-phong render --mesh sphere-1m.ply --size 1024x768 --timings`
    /// in a run of the suite on the 2-core development machine (llvmpipe).
    const SAMPLE: &str = " 2490.26 ms  context creation
 2479.06 ms  scene and mesh loading (on another thread, during context creation)
  126.18 ms  shader compilation
 1152.08 ms  upload (meshes, textures, framebuffer)
  731.89 ms  drawing
    0.95 ms  readback
   17.19 ms  PNG encoding
    0.25 ms  writing (atomic rename)
 4518.80 ms  in all (the phases on the way to the output)
";

    #[test]
    fn timings_are_parsed_by_phase() {
        let p = parse_timings(&format!("warning: something\n{SAMPLE}"));
        assert_eq!(p.len(), 9);
        assert_eq!(phase(&p, "scene and mesh loading"), Some(2479.06));
        assert_eq!(phase(&p, "upload"), Some(1152.08));
        assert_eq!(phase(&p, "drawing"), Some(731.89));
        assert_eq!(phase(&p, "in all"), Some(4518.8));
        assert_eq!(phase(&p, "nothing"), None);
        // main's `--timings` adds indented sub-phases; they do not shadow the phases.
        let p = parse_timings(
            "  900.00 ms    of which: textures (each file decoded once)\n 1152.08 ms  upload (meshes)\n",
        );
        assert_eq!(phase(&p, "upload"), Some(1152.08));
        assert_eq!(phase(&p, "of which: textures"), Some(900.0));
    }
}
