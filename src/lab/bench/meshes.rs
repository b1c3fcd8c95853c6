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

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicU8, Ordering};
use std::time::{Duration, Instant};

use super::meshgen::{self, Format, SketchupSpec, SphereGrid, short_count};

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
use super::plot::{self, Panel, Series, significant};
use super::{TargetRow, target_table, write_file};
use crate::error::{Error, Result};
use crate::lab::markdown::{Align, Table};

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

/// Why a child was killed.
const KILLED_MEMORY: u8 = 1;
const KILLED_TIME: u8 = 2;

/// Limits a child is held to.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Limits {
    pub max_rss: u64,
    pub max_time: Duration,
}

impl Limits {
    /// 8 GiB or 60% of the memory available now, whichever is less; 10 minutes.
    fn for_this_machine() -> Self {
        let available = std::fs::read_to_string("/proc/meminfo")
            .ok()
            .and_then(|t| kib_field(&t, "MemAvailable"))
            .unwrap_or(u64::MAX / 2);
        Limits {
            max_rss: (8u64 << 30).min(available / 10 * 6),
            max_time: Duration::from_secs(600),
        }
    }
}

/// `Key:   123 kB` of a /proc file, in bytes.
fn kib_field(text: &str, key: &str) -> Option<u64> {
    text.lines()
        .find_map(|l| l.strip_prefix(key)?.strip_prefix(':'))
        .and_then(|v| v.trim().strip_suffix("kB"))
        .and_then(|v| v.trim().parse::<u64>().ok())
        .map(|kb| kb * 1024)
}

/// Runs `cmd` (stdout discarded, stderr to `log`), watched: killed over `limits`. Returns
/// the wall time and the peak resident memory in bytes, or, unless it exited 0, why not
/// (the program's name, what happened, the log). The `unsafe` is libc's: `kill`, `waitid` (without reaping) and `wait4`
/// (reaping, for the rusage), none of which std offers.
#[allow(unsafe_code)]
fn run_child(
    cmd: &mut Command,
    log: &Path,
    limits: Limits,
) -> std::result::Result<(Duration, u64), String> {
    let what = Path::new(cmd.get_program())
        .file_name()
        .unwrap_or(cmd.get_program())
        .to_string_lossy()
        .into_owned();
    let err_file = std::fs::File::create(log).map_err(|e| format!("{}: {e}", log.display()))?;
    let start = Instant::now();
    let child = cmd
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(err_file)
        .spawn()
        .map_err(|e| format!("{what}: {e}"))?;
    let pid = child.id() as libc::pid_t;
    let (done, killed) = (Arc::new(AtomicBool::new(false)), Arc::new(AtomicU8::new(0)));
    let watchdog = {
        let (done, killed) = (done.clone(), killed.clone());
        std::thread::spawn(move || {
            let status = format!("/proc/{pid}/status");
            while !done.load(Ordering::Acquire) {
                let rss = std::fs::read_to_string(&status)
                    .ok()
                    .and_then(|t| kib_field(&t, "VmRSS"))
                    .unwrap_or(0);
                let why = if rss > limits.max_rss {
                    KILLED_MEMORY
                } else if start.elapsed() > limits.max_time {
                    KILLED_TIME
                } else {
                    0
                };
                if why != 0 {
                    killed.store(why, Ordering::Release);
                    // The child is not reaped before `done` is set (waitid WNOWAIT below),
                    // so the pid is still the child's, at worst a zombie.
                    // SAFETY: kill has no memory-safety preconditions.
                    unsafe { libc::kill(pid, libc::SIGKILL) };
                    return;
                }
                std::thread::sleep(Duration::from_millis(10));
            }
        })
    };
    // Wait for the exit without reaping, so the watchdog cannot signal a reused pid.
    loop {
        // SAFETY: siginfo_t is plain data; waitid writes it.
        let mut info: libc::siginfo_t = unsafe { std::mem::zeroed() };
        // SAFETY: a valid pointer to a siginfo_t.
        let r = unsafe {
            libc::waitid(
                libc::P_PID,
                pid as libc::id_t,
                &mut info,
                libc::WEXITED | libc::WNOWAIT,
            )
        };
        if r == 0 || std::io::Error::last_os_error().kind() != std::io::ErrorKind::Interrupted {
            break;
        }
    }
    let wall = start.elapsed();
    done.store(true, Ordering::Release);
    let _ = watchdog.join();
    let mut status = 0;
    // SAFETY: rusage is plain data; wait4 writes it.
    let mut usage: libc::rusage = unsafe { std::mem::zeroed() };
    // SAFETY: valid pointers; reaps the child waited for above.
    let r = unsafe { libc::wait4(pid, &mut status, 0, &mut usage) };
    drop(child);
    if r != pid {
        return Err(format!(
            "{what}: wait4: {}",
            std::io::Error::last_os_error()
        ));
    }
    let peak = u64::try_from(usage.ru_maxrss).unwrap_or(0) * 1024;
    let failure = match killed.load(Ordering::Acquire) {
        KILLED_MEMORY => Some(format!(
            "killed over {} MiB after {:.1} s",
            limits.max_rss >> 20,
            wall.as_secs_f64()
        )),
        KILLED_TIME => Some(format!("killed after {:.0} s", wall.as_secs_f64())),
        _ if libc::WIFSIGNALED(status) => Some(format!(
            "killed by signal {} after {:.1} s",
            libc::WTERMSIG(status),
            wall.as_secs_f64()
        )),
        _ if libc::WEXITSTATUS(status) != 0 => {
            Some(format!("exit status {}", libc::WEXITSTATUS(status)))
        }
        _ => None,
    };
    match failure {
        None => Ok((wall, peak)),
        Some(f) => Err(format!("{what}: {f} (log: {})", log.display())),
    }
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
fn report(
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
fn csv(rows: &[Row]) -> String {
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
fn plot_rows(rows: &[Row], path: &Path) -> Result<()> {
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

    #[test]
    fn a_child_over_its_memory_cap_is_killed() {
        let dir = std::env::temp_dir().join(format!("bp-meshes-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let log = dir.join("child.log");
        let limits = Limits {
            max_rss: 64 << 20,
            max_time: Duration::from_secs(20),
        };
        // python is not everywhere; `sh` growing a string is.
        let mut cmd = Command::new("sh");
        cmd.args([
            "-c",
            "x=aaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaa; while true; do x=$x$x; done",
        ]);
        let e = run_child(&mut cmd, &log, limits).unwrap_err();
        assert!(e.starts_with("sh: killed over 64 MiB after "), "{e}");
        let mut ok = Command::new("sh");
        ok.args(["-c", "echo hi >&2"]);
        let (wall, peak) = run_child(&mut ok, &log, limits).unwrap();
        assert!(wall < Duration::from_secs(20) && peak > 0);
        assert_eq!(std::fs::read_to_string(&log).unwrap(), "hi\n");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
