//! The `blinn-phong` binary end to end: bad output paths (the scene is fine: these fail only
//! when writing), each failing by the contract of
//! [`check_render_fails`](common::cli::check_render_fails); and the command lines clap
//! refuses, one line too with exit code 1, while help and version exit 0.

mod common;

use common::cli::{assert_error, assert_mentions, check_render_fails};
use common::{TempDir, describe, run_in};

// ---------------------------------------------------------------------------------------
// Bad output paths (the scene is fine: these fail only when writing)

#[test]
fn output_directory_missing() {
    let d = TempDir::new("out-dir-missing");
    check_render_fails(
        &d,
        &["--size", "16x16"],
        "no-such-dir/out.png",
        &[
            "no-such-dir/out.png",
            "directory no-such-dir does not exist",
        ],
    );
    // Two levels: the directory named is the whole missing path, with how to make it.
    check_render_fails(
        &d,
        &["--size", "16x16"],
        "nodir/sub/a.png",
        &[
            "the directory nodir/sub does not exist",
            "mkdir -p nodir/sub",
        ],
    );
    assert!(!d.join("nodir").exists());
}

#[test]
fn output_is_a_directory() {
    let d = TempDir::new("out-is-dir");
    std::fs::create_dir(d.join("folder.png")).unwrap();
    check_render_fails(
        &d,
        &["--size", "16x16"],
        "folder.png",
        &["folder.png", "directory"],
    );
    assert!(d.join("folder.png").is_dir());
}

#[test]
fn output_is_a_directory_without_extension() {
    let d = TempDir::new("out-is-dir-noext");
    std::fs::create_dir(d.join("folder")).unwrap();
    check_render_fails(&d, &["--size", "16x16"], "folder", &["folder"]);
    assert!(d.join("folder").is_dir());
}

#[test]
fn gif_or_apng_without_frames_asks_for_frames() {
    let d = TempDir::new("out-gif");
    for output in ["a.gif", "a.apng"] {
        check_render_fails(
            &d,
            &["--size", "16x16"],
            output,
            &[output, "turntable", "--frames N"],
        );
    }
}

#[test]
fn output_without_png_extension() {
    let d = TempDir::new("out-ext");
    check_render_fails(&d, &["--size", "16x16"], "out.jpg", &["out.jpg", ".png"]);
    check_render_fails(&d, &["--size", "16x16"], "out", &["out", ".png"]);
}

// ---------------------------------------------------------------------------------------
// Command lines clap refuses: one line too, exit code 1; help and version exit 0

#[test]
fn mistyped_flag_is_one_line_with_the_suggestion() {
    let d = TempDir::new("mistyped-flag");
    check_render_fails(
        &d,
        &["--sise", "16x16"],
        "out.png",
        &["unexpected argument '--sise' (did you mean --size?); see blinn-phong render --help"],
    );
    check_render_fails(
        &d,
        &["--origin", "eye"],
        "out.png",
        &["'eye'", "--origin", "possible values: camera, world"],
    );
}

#[test]
fn mistyped_command_is_one_line() {
    let d = TempDir::new("mistyped-command");
    let args = ["rendr"];
    let line = assert_error(&args, &run_in(d.path(), &args));
    assert_mentions(&args, &line, &["'rendr'", "did you mean render?"]);
}

#[test]
fn help_and_version_exit_0_on_stdout() {
    let d = TempDir::new("help-version");
    for args in [
        &["--help"][..],
        &["render", "--help"],
        &["-V"],
        &["--version"],
    ] {
        let out = run_in(d.path(), args);
        let what = describe(args, &out);
        assert_eq!(out.status.code(), Some(0), "{what}");
        assert!(!out.stdout.is_empty() && out.stderr.is_empty(), "{what}");
    }
    let out = run_in(d.path(), &["render", "--help"]);
    let help = String::from_utf8_lossy(&out.stdout);
    assert!(
        help.contains("+y, -y, +z, -z, +x, -x"),
        "--up's values:\n{help}"
    );
}
