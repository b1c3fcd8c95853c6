//! What the integration tests (those that run the `blinn-phong` binary or need a process of
//! their own) share: temporary folders, and (`cli.rs`) the helpers of the binary's
//! end-to-end tests. The helpers of the tests inside the crate are in
//! `src/tests/common/`.
#![allow(dead_code)]

pub mod cli;
mod tempdir;

pub use tempdir::*;

use std::path::Path;
use std::process::{Command, Output};

/// Runs the `blinn-phong` binary with `args` in `dir`.
pub fn run_in(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_blinn-phong"))
        .args(args)
        .current_dir(dir)
        .output()
        .expect("run blinn-phong")
}

/// The command line and what it gave, for an assertion's message.
pub fn describe(args: &[&str], out: &Output) -> String {
    format!(
        "blinn-phong {}\n  status: {:?}\n  stdout: {:?}\n  stderr: {:?}",
        args.join(" "),
        out.status,
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    )
}
