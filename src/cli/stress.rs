//! `blinn-phong stress`: the numerical stress suite, written to STABILITY.md.

use std::path::PathBuf;

use clap::Args;

use blinn_phong::Result;
use blinn_phong::backend::Backends;
use blinn_phong::gl::DeviceSelector;

#[derive(Args)]
pub struct StressArgs {
    /// Where to write the report.
    #[arg(short, long, default_value = "STABILITY.md")]
    output: PathBuf,
}

/// Returns whether every check holds.
pub fn run(args: &StressArgs, device: &DeviceSelector) -> Result<bool> {
    let mut backends = Backends::new(device.clone());
    let report = blinn_phong::lab::stress::write_stability(&mut backends, &args.output)?;
    for f in &report.failures {
        eprintln!("blinn-phong stress: FAIL {f}");
    }
    Ok(report.failures.is_empty())
}
