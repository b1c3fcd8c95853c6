//! The tutorial's "rotate mesh and you will notice flickering", measured: a turntable of a
//! scene drawn frame by frame (each object turned about world Y as `render --frames`
//! turns it), and the peak of the highlight in each frame. The test scenes
//! (`assets/scenes/tutorial/flicker-*.toml`) give the material almost no red, so the
//! brightest red value of a frame is the specular highlight's peak (white light, white
//! specular reflectance) on a small base.

use crate::Result;
use crate::backend::opengl::Renderer;
use crate::backend::opengl::turntable::turned;
use crate::gl::ColorFormat;
use crate::lab::markdown::{Align, Table};
use crate::scene::lighting::ShadingModel;
use crate::scene::load::LoadedScene;

/// The highlight's peak (the brightest red value, 0 to 255) in each of `frames` frames of
/// the turntable of `scene`.
pub(crate) fn peaks(
    renderer: &mut Renderer,
    scene: &LoadedScene,
    frames: usize,
) -> Result<Vec<u8>> {
    let mut gpu = renderer.upload(scene, ColorFormat::Rgba8)?;
    let models: Vec<_> = scene.objects.iter().map(|o| o.model).collect();
    let mut out = Vec::with_capacity(frames);
    for i in 0..frames {
        for (k, m) in models.iter().enumerate() {
            gpu.set_model(k, &turned(m, i, frames));
        }
        renderer.draw(&gpu)?;
        let image = gpu.read_rgba8()?;
        out.push(image.pixels().map(|p| p[0]).max().unwrap_or(0));
    }
    Ok(out)
}

/// One turntable's figures.
#[derive(Clone, Debug)]
pub(crate) struct Row {
    /// The scene's name.
    pub scene: String,
    /// Its shading model.
    pub shading: ShadingModel,
    /// The peak per frame.
    pub peaks: Vec<u8>,
}

impl Row {
    /// The lowest and highest peak.
    pub(crate) fn range(&self) -> (u8, u8) {
        let min = self.peaks.iter().copied().min().unwrap_or(0);
        let max = self.peaks.iter().copied().max().unwrap_or(0);
        (min, max)
    }
}

/// The Markdown table of `rows`: scene, shading, min, max, their spread, and the peak of
/// every frame.
pub(crate) fn table(rows: &[Row]) -> String {
    let mut t = Table::new([
        ("scene", Align::Left),
        ("shading", Align::Left),
        ("min", Align::Right),
        ("max", Align::Right),
        ("max - min", Align::Right),
        ("peak per frame", Align::Left),
    ]);
    for r in rows {
        let (min, max) = r.range();
        let peaks: Vec<String> = r.peaks.iter().map(u8::to_string).collect();
        t.row([
            r.scene.clone(),
            r.shading.to_string(),
            min.to_string(),
            max.to_string(),
            (max - min).to_string(),
            peaks.join(" "),
        ]);
    }
    t.render()
}
