//! `blinn-phong legacy-report`: regenerate LEGACY.md, its images and its frame times.

use std::path::PathBuf;

use clap::Args;

use crate::backend::Backends;
use crate::bundled::Bundled;
use crate::gl::DeviceSelector;
use crate::lab::legacy_report::{self as lab, FRAME_TIME_FILE};
use crate::progress::Progress;
use crate::{Result, output};

/// The images' folder, relative to the report.
const IMAGES: &str = "docs/legacy";

#[derive(Args)]
pub(crate) struct LegacyReportArgs {
    /// The folder to write into, laid out as the repository: DIR/LEGACY.md, its images in
    /// DIR/docs/legacy/ and the frame times in DIR/benchmarks/legacy-frame-time.md (default:
    /// a new folder in the temporary directory, printed; `--out .` in the repository updates
    /// the committed report).
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
    /// The folder of the scenes the report renders (default: assets/scenes' fixed-function
    /// scenes, built into the binary).
    #[arg(long, value_name = "DIR")]
    scenes: Option<PathBuf>,
    /// Frames timed per backend.
    #[arg(long, default_value_t = 60, value_parser = clap::value_parser!(u16).range(1..))]
    frames: u16,
}

pub(crate) fn run(args: &LegacyReportArgs, device: &DeviceSelector) -> Result<()> {
    // Never into the repository unless asked: a fresh folder, said on stderr.
    let out = args.out.clone().unwrap_or_else(|| {
        let dir =
            std::env::temp_dir().join(format!("blinn-phong-legacy-report-{}", std::process::id()));
        eprintln!(
            "legacy-report: writing into {} (--out DIR to choose)",
            dir.display()
        );
        dir
    });
    let bundled;
    let scenes = match &args.scenes {
        Some(dir) => dir.clone(),
        None => {
            bundled = Bundled::extract()?;
            bundled.root().join("assets/scenes")
        }
    };
    let mut backends = Backends::new(device.clone());
    let progress = Progress::steps("legacy-report", lab::REPORT_STEPS + 4);
    let md = lab::report(&mut backends, &scenes, &out.join(IMAGES), IMAGES, &progress)?;
    let times = lab::frame_times(&mut backends, usize::from(args.frames), &progress)?;
    drop(progress);
    output::write_atomically(&out.join("LEGACY.md"), md.as_bytes())?;
    let times_file = out.join(FRAME_TIME_FILE);
    if let Some(dir) = times_file.parent() {
        std::fs::create_dir_all(dir).map_err(|e| crate::Error::io(dir, e))?;
    }
    output::write_atomically(&times_file, times.as_bytes())?;
    eprintln!(
        "wrote {}, {}/*.png and {}",
        out.join("LEGACY.md").display(),
        out.join(IMAGES).display(),
        times_file.display()
    );
    Ok(())
}
