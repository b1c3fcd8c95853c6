//! `blinn-phong accuracy`: regenerate ACCURACY.md.

use std::path::PathBuf;

use clap::Args;

use crate::backend::Backends;
use crate::gl::DeviceSelector;
use crate::lab::accuracy;
use crate::{Result, output};

#[derive(Args)]
pub(crate) struct AccuracyArgs {
    /// The Markdown file to write.
    #[arg(short, long, default_value = "ACCURACY.md")]
    output: PathBuf,
    /// Image side of the GL-vs-reference matrix.
    #[arg(long, default_value_t = 256)]
    size: u32,
    /// Image side of the tessellation sweep.
    #[arg(long, default_value_t = 512)]
    sweep_size: u32,
}

pub(crate) fn run(args: &AccuracyArgs, device: &DeviceSelector) -> Result<()> {
    let (size, sweep_size) = (args.size, args.sweep_size);
    let mut backends = Backends::new(device.clone());
    let gl = backends.gl()?.info();
    let renderer = format!("{} ({})", gl.renderer, gl.version);
    eprintln!("accuracy: GL against the reference, every combination at {size}x{size}");
    let matrix = accuracy::gl_vs_reference(&mut backends, size)?;
    eprintln!("accuracy: tessellation sweep at {sweep_size}x{sweep_size}");
    let segments = [8, 16, 32, 64, 128, 256, 512, 1024];
    let sweep = accuracy::tessellation_sweep(&mut backends, &segments, sweep_size)?;
    let md = accuracy::report(&matrix, &sweep, size, sweep_size, &renderer);
    output::write_atomically(&args.output, md.as_bytes())
}
