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

/// One phase of [`timed_render`].
pub(crate) struct Phase {
    pub name: &'static str,
    pub time: Duration,
    /// Ran on another thread during an earlier phase: not on the way to the output, so
    /// not counted in the total.
    pub alongside: bool,
}

/// Adds the parts of the phase just timed, each beside it (`alongside`: not counted again
/// in the total).
fn of_which<const N: usize>(phases: &mut Vec<Phase>, parts: [(&'static str, Duration); N]) {
    phases.extend(parts.map(|(name, time)| Phase {
        name,
        time,
        alongside: true,
    }));
}

/// Renders the scene `load` gives into the PNG `output` as `render` does, timing each
/// phase in order: context creation (device enumeration included) with the scene and mesh
/// loading on another thread meanwhile (timed there, apart), shader compilation (only the
/// variants the scene uses), upload, drawing (to `glFinish`), readback, PNG encoding,
/// writing.
pub(crate) fn timed_render(
    device: &DeviceSelector,
    load: impl FnOnce() -> Result<LoadedScene> + Send,
    output: &Path,
) -> Result<Vec<Phase>> {
    let mut phases = Vec::new();
    let mut clock = Instant::now();
    let mut lap = |name: &'static str, phases: &mut Vec<Phase>| {
        let now = Instant::now();
        phases.push(Phase {
            name,
            time: now - clock,
            alongside: false,
        });
        clock = now;
    };
    let (mut renderer, (scene, loading)) = Renderer::new_alongside(device, || {
        let start = Instant::now();
        load().map(|scene| (scene, start.elapsed()))
    })?;
    lap("context creation", &mut phases);
    phases.push(Phase {
        name: "scene and mesh loading (on another thread, during context creation)",
        time: loading,
        alongside: true,
    });
    let t = scene.times;
    of_which(
        &mut phases,
        [
            ("  of which: meshes (read, parse, normals)", t.meshes),
            ("  of which: textures (each file decoded once)", t.textures),
            ("  of which: merging the parts drawn alike", t.merging),
            ("  of which: fitting the camera", t.fitting),
        ],
    );
    renderer.build_programs(&scene)?;
    lap("shader compilation", &mut phases);
    let gpu = renderer.upload(&scene, ColorFormat::Rgba8)?;
    lap("upload (meshes, textures, framebuffer)", &mut phases);
    // As `render` does: the meshes in memory go once they are on the GPU.
    drop(scene);
    let t = renderer.upload_times();
    of_which(
        &mut phases,
        [
            ("  of which: closed-mesh test (back-face culling)", t.closed),
            ("  of which: flat-shading copies", t.flat),
            ("  of which: vertex and index buffers", t.buffers),
            ("  of which: textures", t.textures),
            ("  of which: bounds (frustum, occlusion)", t.bounds),
            ("  of which: placing and sorting", t.placing),
        ],
    );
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
    lap("writing (atomic rename)", &mut phases);
    Ok(phases)
}
