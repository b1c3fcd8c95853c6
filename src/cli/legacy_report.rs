//! `blinn-phong legacy-report`: regenerate LEGACY.md and its images.

use std::path::PathBuf;

use clap::Args;

use crate::backend::Backends;
use crate::gl::DeviceSelector;
use crate::{Result, output};

#[derive(Args)]
pub(crate) struct LegacyReportArgs {
    /// The Markdown file to write.
    #[arg(short, long, default_value = "LEGACY.md")]
    output: PathBuf,
    /// The folder of the images, relative to the Markdown file's folder.
    #[arg(long, default_value = "docs/legacy")]
    images: String,
    /// The folder of the scenes the report renders.
    #[arg(long, default_value = "assets/scenes")]
    scenes: PathBuf,
    /// Frames timed per backend.
    #[arg(long, default_value_t = 60)]
    frames: usize,
}

pub(crate) fn run(args: &LegacyReportArgs, device: &DeviceSelector) -> Result<()> {
    let mut backends = Backends::new(device.clone());
    let folder = args.output.parent().unwrap_or(std::path::Path::new(""));
    let md = crate::lab::legacy_report::report(
        &mut backends,
        &args.scenes,
        &folder.join(&args.images),
        &args.images,
        args.frames,
    )?;
    output::write_atomically(&args.output, md.as_bytes())?;
    eprintln!(
        "wrote {} and {}/*.png",
        args.output.display(),
        folder.join(&args.images).display()
    );
    Ok(())
}
