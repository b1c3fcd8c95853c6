//! `blinn-phong view`: a scene in a window.

use std::path::PathBuf;

use clap::Args;

use crate::Result;
use crate::backend::opengl::viewer::{self, ViewOptions};

use super::{OverrideArgs, load_scene};

#[derive(Args)]
pub(crate) struct ViewArgs {
    /// Scene file; the bundled default (the bunny) when omitted.
    scene: Option<PathBuf>,
    #[command(flatten)]
    overrides: OverrideArgs,
}

pub(crate) fn run(args: &ViewArgs) -> Result<()> {
    let scene = load_scene(args.scene.as_deref(), &args.overrides)?;
    viewer::run(ViewOptions::new(scene))
}
