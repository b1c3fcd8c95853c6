//! Writes LEGACY.md and its images (docs/legacy/): how the tutorial and corrected shader
//! sets differ from the fixed-function pipeline, the fixed-function set's parity with it,
//! and their frame times. Run from the repository root:
//!
//!     cargo run --release --example legacy-report
//!
//! `BLINN_PHONG_DEVICE` selects the device, as for the binary.

use std::path::Path;

use blinn_phong::backend::Backends;
use blinn_phong::gl::DeviceSelector;

fn main() -> blinn_phong::Result<()> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut backends = Backends::new(DeviceSelector::from_flag_or_env(None));
    let md = blinn_phong::lab::legacy_report::report(
        &mut backends,
        &root.join("assets/scenes"),
        &root.join("docs/legacy"),
        "docs/legacy",
        60,
    )?;
    blinn_phong::output::write_atomically(&root.join("LEGACY.md"), md.as_bytes())?;
    eprintln!("wrote LEGACY.md and docs/legacy/*.png");
    Ok(())
}
