//! `blinn-phong accuracy`: regenerate ACCURACY.md.

use std::path::PathBuf;

use clap::Args;

use crate::backend::Backends;
use crate::gl::DeviceSelector;
use crate::lab::accuracy;
use crate::progress::Progress;
use crate::{Result, output};

#[derive(Args)]
pub(crate) struct AccuracyArgs {
    /// The Markdown file to write (default: ACCURACY.md in a new folder of the temporary
    /// directory, printed; `-o ACCURACY.md` in the repository updates the committed one).
    #[arg(short, long, value_name = "FILE")]
    output: Option<PathBuf>,
    /// Image side of the GL-vs-reference matrix.
    #[arg(long, default_value_t = 256)]
    size: u32,
    /// Image side of the tessellation sweep.
    #[arg(long, default_value_t = 512)]
    sweep_size: u32,
}

/// The tessellations of the sweep.
const SEGMENTS: [u32; 8] = [8, 16, 32, 64, 128, 256, 512, 1024];

pub(crate) fn run(args: &AccuracyArgs, device: &DeviceSelector) -> Result<()> {
    let (size, sweep_size) = (args.size, args.sweep_size);
    let path = match &args.output {
        Some(p) => p.clone(),
        None => {
            let dir =
                std::env::temp_dir().join(format!("blinn-phong-accuracy-{}", std::process::id()));
            std::fs::create_dir_all(&dir).map_err(|e| crate::Error::io(&dir, e))?;
            eprintln!(
                "accuracy: writing into {} (-o FILE to choose)",
                dir.display()
            );
            dir.join("ACCURACY.md")
        }
    };
    let mut backends = Backends::new(device.clone());
    let gl = backends.gl()?.info();
    let renderer = format!("{} ({})", gl.renderer, gl.version);
    eprintln!("accuracy: GL against the reference, every combination at {size}x{size}");
    let progress = Progress::steps("accuracy: GL against the reference", accuracy::MATRIX_STEPS);
    let matrix = accuracy::gl_vs_reference(&mut backends, size, &progress)?;
    drop(progress);
    eprintln!("accuracy: tessellation sweep at {sweep_size}x{sweep_size}");
    let progress = Progress::steps("accuracy: tessellation sweep", 3 * SEGMENTS.len() as u64);
    let sweep = accuracy::tessellation_sweep(&mut backends, &SEGMENTS, sweep_size, &progress)?;
    drop(progress);
    let md = accuracy::report(&matrix, &sweep, size, sweep_size, &renderer);
    output::write_atomically(&path, md.as_bytes())?;
    eprintln!("wrote {}", path.display());
    Ok(())
}
