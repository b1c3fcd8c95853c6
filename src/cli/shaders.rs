//! `blinn-phong shaders --dump DIR`: every shader variant's complete source.

use std::path::PathBuf;

use clap::Args;

use crate::pipeline::Variant;
use crate::{Error, Result};

#[derive(Args)]
pub(crate) struct ShadersArgs {
    /// Directory to write `<variant>.<stage>` files into.
    #[arg(long, value_name = "DIR")]
    dump: PathBuf,
}

pub(crate) fn run(args: &ShadersArgs) -> Result<()> {
    let dir = &args.dump;
    std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
    for variant in Variant::all() {
        for s in variant.sources() {
            let path = dir.join(format!("{}.{}", variant.name(), s.stage.extension()));
            std::fs::write(&path, &s.source).map_err(|e| Error::io(&path, e))?;
        }
    }
    Ok(())
}
