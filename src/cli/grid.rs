//! `blinn-phong grid`: the six combinations of a scene tiled in one PNG.

use std::path::PathBuf;

use clap::Args;

use crate::backend::opengl::Renderer;
use crate::gl::DeviceSelector;
use crate::lab::bench::six_combinations;
use crate::{Result, output};

use super::{OverrideArgs, load_objects, load_scene};

#[derive(Args)]
pub(crate) struct GridArgs {
    /// Scene file; the bundled default (the bunny) when omitted.
    scene: Option<PathBuf>,
    /// Output PNG.
    #[arg(short, long, default_value = "grid.png")]
    output: PathBuf,
    #[command(flatten)]
    overrides: OverrideArgs,
}

pub(crate) fn run(args: &GridArgs, device: &DeviceSelector) -> Result<()> {
    let base = load_scene(args.scene.as_deref(), &args.overrides)?;
    let mut renderer = Renderer::new(device)?;
    let (w, h) = (base.output.width, base.output.height);
    let mut tiled = image::RgbaImage::new(w * 3, h * 2);
    // Loaded (and fitted) once: the six differ in render options only.
    let loaded = load_objects(base)?;
    for (i, (shading, reflection)) in six_combinations().into_iter().enumerate() {
        let mut scene = loaded.scene.clone();
        scene.render.shading = shading;
        scene.render.reflection = reflection;
        let image = renderer.render(&loaded.with_scene(scene))?;
        let (x, y) = ((i as u32 % 3) * w, (i as u32 / 3) * h);
        image::imageops::replace(&mut tiled, &image, i64::from(x), i64::from(y));
    }
    output::write_png(&args.output, &tiled)
}
