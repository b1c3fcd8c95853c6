//! `render --timings`: one render of one scene, broken into the phases of a cold start,
//! each timed on the wall clock in this process (process start, the dynamic loader and
//! argument parsing come before and are not in it; `scripts/cold-start.sh` times the
//! whole process against `examples/bare_context.rs`).

use std::path::Path;
use std::time::{Duration, Instant};

use crate::backend::opengl::Renderer;
use crate::error::{Error, Result};
use crate::gl::{ColorFormat, DeviceSelector};
use crate::scene::load::LoadedScene;

/// Renders the scene `load` gives into the PNG `output`, timing each phase in order:
/// context creation (device enumeration included), scene and mesh loading, shader
/// compilation (only the variants the scene uses), upload, drawing (to `glFinish`),
/// readback, PNG encoding, writing.
pub(crate) fn timed_render(
    device: &DeviceSelector,
    load: impl FnOnce() -> Result<LoadedScene>,
    output: &Path,
) -> Result<Vec<(&'static str, Duration)>> {
    let mut phases = Vec::new();
    let mut clock = Instant::now();
    let mut lap = |name: &'static str, phases: &mut Vec<(&'static str, Duration)>| {
        let now = Instant::now();
        phases.push((name, now - clock));
        clock = now;
    };
    let mut renderer = Renderer::new(device)?;
    lap("context creation", &mut phases);
    let scene = load()?;
    lap("scene and mesh loading", &mut phases);
    renderer.build_programs(&scene)?;
    lap("shader compilation", &mut phases);
    let gpu = renderer.upload(&scene, ColorFormat::Rgba8)?;
    lap("upload (meshes, textures, framebuffer)", &mut phases);
    renderer.draw(&gpu)?;
    renderer.finish();
    lap("drawing", &mut phases);
    let image = gpu.read_rgba8()?;
    lap("readback", &mut phases);
    crate::output::check_png_path(output)?;
    let bytes = crate::output::encode_png(&image).map_err(|message| Error::Image {
        path: output.into(),
        message,
    })?;
    lap("PNG encoding", &mut phases);
    crate::output::write_atomically(output, &bytes)?;
    lap("writing (atomic, fsync)", &mut phases);
    Ok(phases)
}
