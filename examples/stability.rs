//! Writes STABILITY.md: every hazard of the stress suite on every backend; the same as
//! `blinn-phong stress -o STABILITY.md`, whose flags add the studies the report's notes quote.
//!
//! `cargo run --release --example stability [-- --output PATH] [--case NAME...] [--dump DIR]`
//! `cargo run --release --example stability -- --random N` or `-- --far`
//!
//! With `--case`, prints those cases' samples instead of writing the file (`--dump DIR`
//! writes their images); `--random N` checks N random scenes of another seed; `--far`
//! prints the far-from-origin samples. Exits 1 when a check fails (the file is still
//! written, with the failures listed at its end).

use std::ffi::OsString;
use std::process::ExitCode;

fn main() -> ExitCode {
    let args = [OsString::from("blinn-phong"), OsString::from("stress")];
    blinn_phong::run_cli(args.into_iter().chain(std::env::args_os().skip(1)))
}
