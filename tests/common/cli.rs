//! What the `blinn-phong` binary's end-to-end tests (`cli.rs`, `cli_scene_errors.rs`,
//! `cli_mesh_errors.rs`, `cli_output_errors.rs`) share: the contract a failing run must keep
//! ([`check_render_fails`]), the scene and OBJ texts they write, and [`open_png`].
//!
//! Bad input: every case must exit with code 1 (not 101, a panic, nor a signal), print
//! exactly one line on stderr that names the file (or flag) and the problem, and leave the
//! output directory as it was: no output file, no temporary file, and an output file that
//! existed before untouched, byte for byte.

use std::path::Path;
use std::process::Output;

use super::{TempDir, describe, run_in};

/// Bytes an existing output file holds before a failing run; they must survive it.
pub const OLD_OUTPUT: &[u8] = b"an existing output file that a failed run must leave alone\n";

/// Checks the shape of the error on one run: exit code 1, exactly one `blinn-phong: error:`
/// line on stderr, nothing on stdout. Returns the line.
pub fn assert_error(args: &[&str], out: &Output) -> String {
    let what = describe(args, out);
    match out.status.code() {
        Some(1) => {}
        Some(101) => panic!("panicked (exit code 101) instead of reporting an error:\n{what}"),
        Some(c) => panic!("exit code {c}, expected 1:\n{what}"),
        None => panic!("killed by a signal, expected exit code 1:\n{what}"),
    }
    let stderr = String::from_utf8_lossy(&out.stderr);
    let lines: Vec<&str> = stderr.lines().collect();
    assert_eq!(
        lines.len(),
        1,
        "expected exactly one line on stderr:\n{what}"
    );
    assert!(
        lines[0].starts_with("blinn-phong: error: "),
        "the line should start with `blinn-phong: error: `:\n{what}"
    );
    assert!(
        out.stdout.is_empty(),
        "nothing should go to stdout:\n{what}"
    );
    lines[0].to_owned()
}

/// Checks that the error line contains every string in `mentions` (ASCII
/// case-insensitively): the file or flag, and words that say what is wrong. An entry
/// `a|b` is satisfied by either `a` or `b`.
pub fn assert_mentions(args: &[&str], line: &str, mentions: &[&str]) {
    let lower = line.to_ascii_lowercase();
    let missing: Vec<&str> = mentions
        .iter()
        .copied()
        .filter(|m| {
            !m.split('|')
                .any(|alt| lower.contains(&alt.to_ascii_lowercase()))
        })
        .collect();
    assert!(
        missing.is_empty(),
        "the error should mention {missing:?}:\n  blinn-phong {}\n  stderr: {line}",
        args.join(" ")
    );
}

/// Runs a failing `render` twice in `dir`: once with no output file, once with an output file
/// already there. Each run must fail by the contract of [`assert_error`] and leave the
/// directory exactly as it was (the existing file byte for byte); then the message must
/// contain every string in `mentions` (checked last, so that the other checks run even when
/// only the wording is wrong).
///
/// `args` are the arguments before `-o`; `output` is the output path given to `-o`, relative
/// to `dir`.
pub fn check_render_fails(dir: &TempDir, args: &[&str], output: &str, mentions: &[&str]) {
    let mut full: Vec<&str> = vec!["render"];
    full.extend_from_slice(args);
    full.extend_from_slice(&["-o", output]);

    let before = dir.listing();
    let out = run_in(dir.path(), &full);
    let line = assert_error(&full, &out);
    assert_eq!(
        dir.listing(),
        before,
        "the failed run changed the directory (an output or temporary file was left):\n{}",
        describe(&full, &out)
    );

    // Again, over an existing output file (where the path can hold one).
    let target = dir.join(output);
    if target.parent().is_some_and(Path::is_dir) && !target.exists() {
        std::fs::write(&target, OLD_OUTPUT).unwrap();
        let before = dir.listing();
        let out = run_in(dir.path(), &full);
        assert_error(&full, &out);
        assert_eq!(
            std::fs::read(&target).unwrap(),
            OLD_OUTPUT,
            "the failed run changed the existing output file:\n{}",
            describe(&full, &out)
        );
        assert_eq!(
            dir.listing(),
            before,
            "the failed run over an existing output changed the directory:\n{}",
            describe(&full, &out)
        );
        std::fs::remove_file(&target).unwrap();
    }

    assert_mentions(&full, &line, mentions);
}

/// A scene file `name` in `dir` holding `text`.
pub fn scene(dir: &TempDir, name: &str, text: &str) -> String {
    dir.write(name, text);
    name.to_owned()
}

pub const CUBE: &str = "[[object]]\nprimitive = \"cube\"\n";

/// A scene drawing the mesh `obj` (relative to the scene file).
pub fn mesh_scene(obj: &str) -> String {
    format!("[[object]]\nmesh = \"{obj}\"\n")
}

/// A one-triangle OBJ with texcoords using material `m` from `mtl`.
pub fn obj_with_mtl(mtl: &str) -> String {
    format!(
        "mtllib {mtl}\nusemtl m\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\n\
         f 1/1 2/2 3/3\n"
    )
}

/// Opens `path` as a PNG; checks it is one by its signature, not only by what decodes.
pub fn open_png(path: &Path) -> image::RgbImage {
    let bytes = std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    assert!(
        bytes.starts_with(b"\x89PNG\r\n\x1a\n"),
        "{}: not a PNG",
        path.display()
    );
    image::load_from_memory_with_format(&bytes, image::ImageFormat::Png)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
        .into_rgb8()
}
