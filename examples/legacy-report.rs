//! Updates the committed LEGACY.md, its images (docs/legacy/) and its frame times
//! (benchmarks/legacy-frame-time.md): how the tutorial and corrected shader sets differ from
//! the fixed-function pipeline, the fixed-function set's parity with it, and their frame
//! times. From anywhere in the repository:
//!
//!     cargo run --release --example legacy-report
//!
//! It is `blinn-phong legacy-report --out REPOSITORY --scenes REPOSITORY/assets/scenes`; `BLINN_PHONG_DEVICE`
//! selects the device, as for the binary.

use std::ffi::OsString;
use std::process::ExitCode;

fn main() -> ExitCode {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let args = [
        OsString::from("blinn-phong"),
        "legacy-report".into(),
        "--out".into(),
        root.into(),
        "--scenes".into(),
        root.join("assets/scenes").into(),
    ];
    blinn_phong::run_cli(args.into_iter().chain(std::env::args_os().skip(1)))
}
