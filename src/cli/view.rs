//! `blinn-phong view`: a scene in a window (with the `viewer` feature; without it, a
//! one-line error that says how to build it).

use std::path::PathBuf;

use clap::Args;

use crate::Result;

use super::OverrideArgs;

#[derive(Args)]
pub(crate) struct ViewArgs {
    /// Scene file; the bundled default (the bunny) when omitted.
    scene: Option<PathBuf>,
    #[command(flatten)]
    overrides: OverrideArgs,
}

#[cfg(feature = "viewer")]
pub(crate) fn run(args: &ViewArgs) -> Result<()> {
    use crate::backend::opengl::viewer::{self, ViewOptions};
    let scene = super::load_scene(args.scene.as_deref(), &args.overrides)?;
    viewer::run(ViewOptions::new(scene))
}

/// What `view` says in a build without the viewer.
#[cfg(not(feature = "viewer"))]
const NOT_BUILT: &str = "this blinn-phong was built without the viewer (the cargo feature \
     `viewer`, off by default): build it with `cargo install --path . --features viewer`, or \
     run `cargo run --release --features viewer -- view`";

#[cfg(not(feature = "viewer"))]
pub(crate) fn run(args: &ViewArgs) -> Result<()> {
    // The scene is still read, so that its errors come first, as with the viewer.
    super::load_scene(args.scene.as_deref(), &args.overrides)?;
    Err(crate::Error::Invalid {
        what: "view".to_owned(),
        message: NOT_BUILT.to_owned(),
    })
}
