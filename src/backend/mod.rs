//! The backends that turn one loaded scene into an image, behind one switch.

pub(crate) mod analytic;
pub(crate) mod legacy;
pub(crate) mod opengl;
pub(crate) mod reference;

use crate::backend::legacy::LegacyRenderer;
use crate::backend::opengl::Renderer;
use crate::error::Result;
use crate::gl::DeviceSelector;
use crate::scene::load::LoadedScene;

/// Which renderer produces the image.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, clap::ValueEnum)]
pub enum Backend {
    /// OpenGL 3.3 core through EGL (the GPU, or llvmpipe).
    Gl,
    /// The CPU reference renderer: the same pipeline in f64, following OpenGL's rules.
    Reference,
    /// Ray-cast exact primitives, lit per pixel with the corrected equations.
    Analytic,
    /// OpenGL's own fixed-function pipeline (glLight, glMaterial, glShadeModel) on a
    /// compatibility-profile context; the scene's `shaders` does not apply.
    Legacy,
}

impl std::fmt::Display for Backend {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Backend::Gl => "gl",
            Backend::Reference => "reference",
            Backend::Analytic => "analytic",
            Backend::Legacy => "legacy",
        })
    }
}

/// Renders `scene` with `backend`; the GL backend creates (or reuses) a renderer.
pub struct Backends {
    device: DeviceSelector,
    renderer: Option<Renderer>,
    legacy: Option<LegacyRenderer>,
}

impl Backends {
    /// GL work goes to `device`; the context is created on first use.
    pub fn new(device: DeviceSelector) -> Self {
        Backends {
            device,
            renderer: None,
            legacy: None,
        }
    }

    /// The legacy (fixed-function) renderer, created on first use.
    pub(crate) fn legacy(&mut self) -> Result<&LegacyRenderer> {
        if self.legacy.is_none() {
            self.legacy = Some(LegacyRenderer::new(&self.device)?);
        }
        Ok(self.legacy.as_ref().expect("just created"))
    }

    /// The GL renderer, created on first use.
    pub fn gl(&mut self) -> Result<&mut Renderer> {
        if self.renderer.is_none() {
            self.renderer = Some(Renderer::new(&self.device)?);
        }
        Ok(self.renderer.as_mut().expect("just created"))
    }

    /// Renders `scene` to an 8-bit image, top row first.
    pub fn render(&mut self, backend: Backend, scene: &LoadedScene) -> Result<image::RgbaImage> {
        match backend {
            Backend::Gl => self.gl()?.render(scene),
            Backend::Reference => crate::backend::reference::render(scene),
            Backend::Analytic => crate::backend::analytic::render(scene),
            Backend::Legacy => self.legacy()?.render(scene),
        }
    }
}
