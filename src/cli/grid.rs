//! `blinn-phong grid`: the six combinations of a scene tiled in one PNG, its columns
//! (flat, Gouraud, Phong shading) and rows (Phong, Blinn-Phong reflection) labelled in a
//! band above and a band to the left.

use std::path::PathBuf;

use clap::Args;

use crate::backend::opengl::Renderer;
use crate::gl::DeviceSelector;
use crate::lab::bench::six_combinations;
use crate::lab::label;
use crate::scene::lighting::{ReflectionModel, ShadingModel};
use crate::{Result, output};

/// The labels' scale: each font pixel a square of this side.
const SCALE: u32 = 2;
/// Space around a label, in pixels.
const PAD: u32 = 8;
/// The bands' colour and the labels'.
const BAND: image::Rgba<u8> = image::Rgba([32, 32, 32, 255]);
const INK: image::Rgba<u8> = image::Rgba([235, 235, 235, 255]);

fn column_label(s: ShadingModel) -> &'static str {
    match s {
        ShadingModel::Flat => "flat shading",
        ShadingModel::Gouraud => "Gouraud shading",
        ShadingModel::Phong => "Phong shading",
    }
}

fn row_label(r: ReflectionModel) -> [&'static str; 2] {
    match r {
        ReflectionModel::Phong => ["Phong", "reflection"],
        ReflectionModel::BlinnPhong => ["Blinn-Phong", "reflection"],
    }
}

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
    let six = six_combinations();
    // The left band fits the widest row label, the top band one line.
    let left = six
        .iter()
        .flat_map(|(_, r)| row_label(*r))
        .map(|l| label::size(l, SCALE).0)
        .max()
        .unwrap_or(0)
        + 2 * PAD;
    let line = label::size("", SCALE).1;
    let top = line + 2 * PAD;
    let mut tiled = image::RgbaImage::from_pixel(left + w * 3, top + h * 2, BAND);
    // Loaded (and fitted) once: the six differ in render options only.
    let loaded = load_objects(base)?;
    for (i, (shading, reflection)) in six.into_iter().enumerate() {
        let mut scene = loaded.scene.clone();
        scene.render.shading = shading;
        scene.render.reflection = reflection;
        let image = renderer.render(&loaded.with_scene(scene))?;
        let (col, row) = (i as u32 % 3, i as u32 / 3);
        let (x, y) = (left + col * w, top + row * h);
        image::imageops::replace(&mut tiled, &image, i64::from(x), i64::from(y));
        if row == 0 {
            let text = column_label(shading);
            let tw = label::size(text, SCALE).0;
            label::draw(
                &mut tiled,
                text,
                (x + w.saturating_sub(tw) / 2, PAD),
                SCALE,
                INK,
            );
        }
        if col == 0 {
            let lines = row_label(reflection);
            let block = lines.len() as u32 * (line + PAD) - PAD;
            let mut ly = y + h.saturating_sub(block) / 2;
            for text in lines {
                label::draw(&mut tiled, text, (PAD, ly), SCALE, INK);
                ly += line + PAD;
            }
        }
    }
    output::write_png(&args.output, &tiled)
}
