//! What an installed `blinn-phong` gives: every command works from an empty directory (as
//! after `cargo install`, run anywhere: the scenes, meshes and GLSL the commands read by
//! default are built into the binary), writes nothing there unless told where, and leaves no
//! temporary folder behind; the same binary writes the same bytes (PNG and GIF), so
//! regenerating a committed picture changes nothing.

mod common;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use common::{TempDir, describe};

const BIN: &str = env!("CARGO_BIN_EXE_blinn-phong");

/// Runs the binary in `dir`; asserts that it succeeded and that its bundled files' folder
/// (named after its process id) is gone.
fn ok_in(dir: &Path, args: &[&str]) -> Output {
    let child = Command::new(BIN)
        .args(args)
        .current_dir(dir)
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("run blinn-phong");
    let pid = child.id();
    let out = child.wait_with_output().unwrap();
    assert!(out.status.success(), "{}", describe(args, &out));
    let left: Vec<_> = std::fs::read_dir(std::env::temp_dir())
        .unwrap()
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with(&format!("blinn-phong-bundled-{pid}-")))
        .collect();
    assert!(left.is_empty(), "blinn-phong {args:?} left {left:?}");
    out
}

fn stdout(out: &Output) -> String {
    String::from_utf8_lossy(&out.stdout).into_owned()
}

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

#[test]
fn every_command_works_from_an_empty_directory_and_writes_only_where_told() {
    let cwd = TempDir::new("anywhere");
    let out = TempDir::new("anywhere-out");
    let o = |name: &str| out.join(name).to_str().unwrap().to_owned();
    let (bunny, grid, legacy, accuracy, shaders) = (
        o("bunny.png"),
        o("grid.png"),
        o("legacy"),
        o("ACCURACY.md"),
        o("shaders"),
    );
    let small = ["--size", "64x48"];
    let runs: Vec<Vec<&str>> = vec![
        vec!["render", "-o", &bunny],
        vec!["info"],
        vec!["tutorial", "verbatim"],
        vec!["tutorial", "flicker", "--frames", "4"],
        vec!["legacy-report", "--frames", "2", "--out", &legacy],
        vec![
            "accuracy",
            "--size",
            "32",
            "--sweep-size",
            "32",
            "-o",
            &accuracy,
        ],
        [&["compare"][..], &small].concat(),
        [&["grid", "-o", &grid][..], &small].concat(),
        [
            &["bench", "--suite", "six", "--frames", "2", "--warmup", "1"][..],
            &small,
        ]
        .concat(),
        vec!["shaders", "--dump", &shaders],
        vec!["framing", &bunny],
        vec!["tutorial", "claims"],
    ];
    let mut outputs = Vec::new();
    for args in &runs {
        outputs.push(ok_in(cwd.path(), args));
        assert!(
            cwd.listing().is_empty(),
            "blinn-phong {args:?} wrote into its working directory: {:?}",
            cwd.listing()
        );
    }
    // What the bundled files gave: the flicker scenes by their repository names,
    let flicker = stdout(&outputs[3]);
    for scene in ["flicker-coarse", "flicker-fine"] {
        assert!(
            flicker.contains(&format!(
                "| assets/scenes/tutorial/{scene}.toml | gouraud |"
            )),
            "{flicker}"
        );
    }
    // the legacy report's six scenes (the textured one too), its images and its timings
    // apart,
    let md = read(&Path::new(&legacy).join("LEGACY.md"));
    assert_eq!(md.matches("\n| fixed-function set |").count(), 7, "{md}");
    assert!(!md.contains("legacy ms"), "timings in LEGACY.md: {md}");
    assert!(
        Path::new(&legacy)
            .join("docs/legacy/fixed-function-texture-specular-difference.png")
            .is_file()
    );
    let times = read(&Path::new(&legacy).join("benchmarks/legacy-frame-time.md"));
    assert_eq!(times.matches("\n| flat | ").count(), 2, "{times}");
    // the textured crate of the accuracy matrix.
    let acc = read(Path::new(&accuracy));
    assert!(acc.contains("| crate (textured) | point |"), "{acc}");
    assert!(
        stdout(&outputs[10]).contains(": framed"),
        "{}",
        stdout(&outputs[10])
    );
}

/// The folder a command named on stderr as `<prefix> writing into DIR (...`.
fn printed_folder(out: &Output, prefix: &str) -> PathBuf {
    let stderr = String::from_utf8_lossy(&out.stderr);
    let line = stderr
        .lines()
        .find_map(|l| l.strip_prefix(&format!("{prefix}: writing into ")))
        .unwrap_or_else(|| panic!("no folder named on stderr: {stderr}"));
    PathBuf::from(line.split(" (").next().unwrap())
}

#[test]
fn reports_without_an_output_go_to_a_printed_temporary_folder() {
    let cwd = TempDir::new("reports-no-out");
    for (args, prefix, file) in [
        (
            &["legacy-report", "--frames", "2"][..],
            "legacy-report",
            "LEGACY.md",
        ),
        (
            &["accuracy", "--size", "16", "--sweep-size", "16"][..],
            "accuracy",
            "ACCURACY.md",
        ),
    ] {
        let out = ok_in(cwd.path(), args);
        let dir = printed_folder(&out, prefix);
        assert!(dir.starts_with(std::env::temp_dir()), "{}", dir.display());
        assert!(dir.join(file).is_file(), "{} has no {file}", dir.display());
        assert!(cwd.listing().is_empty(), "{args:?}: {:?}", cwd.listing());
        let _ = std::fs::remove_dir_all(&dir);
    }
}

#[test]
fn the_same_binary_writes_the_same_bytes() {
    let d = TempDir::new("same-bytes");
    for (name, extra) in [
        ("a.png", &["--size", "160x120"][..]),
        ("a.gif", &["--size", "96x72", "--frames", "8"][..]),
        (
            "plain.gif",
            &["--size", "96x72", "--frames", "8", "--plain"][..],
        ),
    ] {
        let mut files = Vec::new();
        for n in 0..2 {
            let file = format!("{n}-{name}");
            let mut args = vec!["render", "-o", &file];
            args.extend_from_slice(extra);
            ok_in(d.path(), &args);
            files.push(std::fs::read(d.join(&file)).unwrap());
        }
        assert!(files[0].len() > 100, "{name}: {} bytes", files[0].len());
        assert!(
            files[0] == files[1],
            "{name}: two runs wrote different bytes"
        );
    }
    // The pipelined GIF (encoder threads) and the plain loop write one file.
    let pipelined = std::fs::read(d.join("0-a.gif")).unwrap();
    let plain = std::fs::read(d.join("0-plain.gif")).unwrap();
    assert!(
        pipelined == plain,
        "the pipelined GIF differs from the plain one"
    );
}
