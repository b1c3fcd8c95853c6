//! `bench`, `render --frames` (turntables) and `render --max-rmse` end to end, kept small
//! (the turntable's own test is in `src/tests/bench.rs`).

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const BIN: &str = env!("CARGO_BIN_EXE_blinn-phong");

fn temp_dir(tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("blinn-phong-bench-{}-{tag}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Frame `index` of a turntable written to `output` (`out.png` -> `out-0003.png`).
fn frame_path(output: &Path, index: usize) -> PathBuf {
    let stem = output.file_stem().unwrap().to_string_lossy();
    output.with_file_name(format!("{stem}-{index:04}.png"))
}

fn run(args: &[&str]) -> Output {
    Command::new(BIN).args(args).output().unwrap()
}

fn ok(out: &Output) {
    assert!(
        out.status.success(),
        "stdout: {}\nstderr: {}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
}

fn one_line_error(out: &Output, needle: &str) {
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(err.contains(needle), "{err}");
}

#[test]
fn quick_sweep_writes_its_files_and_a_frontier_that_render_uses() {
    let dir = temp_dir("sweep");
    let d = dir.to_str().unwrap();
    let frontier = dir.join("frontier.toml");
    let out = run(&["bench", "--quick", "--out", d]);
    ok(&out);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("RMSE <= 0.5"), "{stdout}");
    for f in [
        "sweep.csv",
        "sweep.md",
        "sweep-summary.md",
        "pareto-blinn-phong.png",
    ] {
        assert!(dir.join(f).is_file(), "{f} missing");
    }
    let csv = std::fs::read_to_string(dir.join("sweep.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + 9, "{csv}");
    assert!(csv.lines().skip(1).all(|l| l.split(',').count() == 22));
    // The frontier's TOML (`render --frontier` below reads it with the crate's parser).
    let f: toml::Table = std::fs::read_to_string(&frontier).unwrap().parse().unwrap();
    let groups = f["group"].as_array().unwrap();
    assert_eq!(groups.len(), 2, "sphere and torus at one size");
    assert!(groups.iter().all(|g| {
        let points = g["points"].as_array().unwrap();
        points.iter().any(|p| p["frontier"].as_bool() == Some(true))
    }));

    // render --max-rmse picks from it: a loose budget takes a cheap configuration.
    let png = dir.join("sphere.png");
    let scene = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/scenes/sphere-highlight.toml");
    let out = run(&[
        "render",
        scene.to_str().unwrap(),
        "--size",
        "128x128",
        "--max-rmse",
        "100",
        "--frontier",
        frontier.to_str().unwrap(),
        "-o",
        png.to_str().unwrap(),
    ]);
    ok(&out);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("--max-rmse 100:") && err.contains("segments"),
        "{err}"
    );
    assert!(png.is_file());
    // --shading and --max-rmse both choose the shading: refused.
    let out = run(&[
        "render",
        scene.to_str().unwrap(),
        "--max-rmse",
        "1",
        "--shading",
        "flat",
        "-o",
        png.to_str().unwrap(),
    ]);
    one_line_error(&out, "--max-rmse");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn without_out_the_files_go_to_a_printed_temporary_folder_not_the_working_directory() {
    let cwd = temp_dir("no-out");
    let out = Command::new(BIN)
        .args(["bench", "--quick"])
        .current_dir(&cwd)
        .output()
        .unwrap();
    ok(&out);
    let stderr = String::from_utf8_lossy(&out.stderr);
    let line = stderr
        .lines()
        .find(|l| l.starts_with("bench: writing into "))
        .unwrap_or_else(|| panic!("no folder named on stderr: {stderr}"));
    let dir = PathBuf::from(
        line.trim_start_matches("bench: writing into ")
            .split(" (")
            .next()
            .unwrap(),
    );
    assert!(
        dir.join("sweep.csv").is_file(),
        "{} has no sweep.csv",
        dir.display()
    );
    assert!(dir.starts_with(std::env::temp_dir()), "{}", dir.display());
    let left: Vec<_> = std::fs::read_dir(&cwd).unwrap().collect();
    assert!(
        left.is_empty(),
        "bench wrote into its working directory: {left:?}"
    );
    let _ = std::fs::remove_dir_all(&dir);
    let _ = std::fs::remove_dir_all(&cwd);
}

#[test]
fn scene_files_only_for_the_six_combinations() {
    let out = run(&["bench", "assets/scenes/torus.toml", "--suite", "sweep"]);
    one_line_error(&out, "--suite six");
}

#[test]
fn quick_skips_and_scaling_suites_run() {
    let dir = temp_dir("suites");
    let d = dir.to_str().unwrap();
    let out = run(&["bench", "--suite", "skips", "--quick", "--out", d]);
    ok(&out);
    let md = std::fs::read_to_string(dir.join("skips.md")).unwrap();
    assert!(
        md.contains("back-face culling") && md.contains("frustum culling"),
        "{md}"
    );
    // The new skips, each with its rule's verdict; no skip changes the image.
    assert!(
        md.contains("| occlusion queries |") && md.contains("rule: pre-pass"),
        "{md}"
    );
    for row in md
        .lines()
        .filter(|l| l.starts_with("| ") && (l.contains("occlusion") || l.contains("pre-pass")))
    {
        assert!(row.ends_with("| 0 |"), "{row}");
    }
    // Level of detail changes the image (the picker keeps it within the budget).
    assert!(
        md.contains("| level of detail (render --max-rmse) |"),
        "{md}"
    );
    let out = run(&["bench", "--suite", "scaling", "--quick", "--out", d]);
    ok(&out);
    assert!(dir.join("scaling.png").is_file());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn quality_suite_keeps_the_budget_and_render_says_how_it_picked() {
    let dir = temp_dir("quality");
    let d = dir.to_str().unwrap();
    let out = run(&["bench", "--suite", "quality", "--quick", "--out", d]);
    ok(&out);
    let table = String::from_utf8_lossy(&out.stdout);
    let cells = |name: &str| -> Vec<String> {
        let row = table.lines().find(|l| l.starts_with(&format!("| {name}")));
        let row = row.unwrap_or_else(|| panic!("no {name} row: {table}"));
        row.split('|').map(|c| c.trim().to_owned()).collect()
    };
    assert_eq!(cells("frontier (predicted)")[2], "6", "{table}");
    let measured = cells("measured on the scene");
    assert_eq!(
        (measured[2].as_str(), measured[3].as_str()),
        ("6", "0"),
        "{table}"
    );
    assert!(dir.join("quality.md").is_file());
    // render --max-rmse says what it measured.
    let png = dir.join("torus.png");
    let out = run(&[
        "render",
        "assets/scenes/torus.toml",
        "--size",
        "200x150",
        "--max-rmse",
        "3",
        "-o",
        png.to_str().unwrap(),
    ]);
    ok(&out);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("against the exact image") && err.contains("at the full size"),
        "{err}"
    );
    assert!(png.is_file());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn turntable_cli_writes_numbered_pngs_and_a_gif() {
    let dir = temp_dir("turntable");
    let png = dir.join("out.png");
    let out = run(&[
        "render",
        "--frames",
        "3",
        "--size",
        "64x48",
        "-o",
        png.to_str().unwrap(),
    ]);
    ok(&out);
    for i in 0..3 {
        let img = image::open(frame_path(&png, i)).unwrap();
        assert_eq!((img.width(), img.height()), (64, 48));
    }
    assert!(!png.exists() && !frame_path(&png, 3).exists());
    let gif = dir.join("spin.gif");
    ok(&run(&[
        "render",
        "--frames",
        "4",
        "--size",
        "64x48",
        "-o",
        gif.to_str().unwrap(),
    ]));
    let mut decoder = gif::DecodeOptions::new()
        .read_info(std::fs::File::open(&gif).unwrap())
        .unwrap();
    let mut n = 0;
    while decoder.read_next_frame().unwrap().is_some() {
        n += 1;
    }
    assert_eq!(n, 4);
    let out = run(&[
        "render",
        "--frames",
        "2",
        "-o",
        dir.join("x.jpg").to_str().unwrap(),
    ]);
    one_line_error(&out, "x.jpg");
    let _ = std::fs::remove_dir_all(&dir);
}

/// Timer queries are used where they are valid (softpipe: they agree with the wall clock)
/// and not on llvmpipe, whose GL_TIME_ELAPSED is wrong.
#[test]
fn timer_queries_only_where_valid() {
    let dir = temp_dir("timer");
    let csv_of = |driver: Option<&str>| -> Option<(String, String)> {
        let mut info = Command::new(BIN);
        info.arg("info");
        let mut bench = Command::new(BIN);
        bench.args(["bench", "--quick", "--out", dir.to_str().unwrap()]);
        if let Some(d) = driver {
            info.env("GALLIUM_DRIVER", d);
            bench.env("GALLIUM_DRIVER", d);
        }
        let renderer = String::from_utf8_lossy(&info.output().unwrap().stdout)
            .lines()
            .find_map(|l| l.trim().strip_prefix("GL_RENDERER: ").map(str::to_owned))?;
        ok(&bench.output().unwrap());
        Some((
            renderer,
            std::fs::read_to_string(dir.join("sweep.csv")).unwrap(),
        ))
    };
    let gpu_ms = |csv: &str| -> Vec<(f64, Option<f64>)> {
        csv.lines()
            .skip(1)
            .map(|l| {
                let f: Vec<&str> = l.split(',').collect();
                (f[8].parse().unwrap(), f[11].parse().ok())
            })
            .collect()
    };
    for driver in [None, Some("softpipe")] {
        let Some((renderer, csv)) = csv_of(driver) else {
            continue;
        };
        for (wall, gpu) in gpu_ms(&csv) {
            if renderer.contains("llvmpipe") {
                assert_eq!(gpu, None, "{renderer}: no timer query");
            } else if renderer.contains("softpipe") {
                let gpu = gpu.expect("softpipe: timer query used");
                assert!(
                    gpu > 0.3 * wall && gpu < 1.5 * wall,
                    "{renderer}: gpu {gpu} wall {wall}"
                );
            }
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}
