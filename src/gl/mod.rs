//! The only place with `unsafe`: every OpenGL call goes through the types here.
//!
//! glow's handles are `Copy` and never free themselves; each wrapper here owns one object,
//! holds the context, and deletes the object in `Drop`.
#![allow(unsafe_code)]

mod context;
mod framebuffer;
mod geometry;
mod legacy;
mod program;
mod readback;
mod state;
mod texture;
mod timer;
mod window;

pub use context::gl_info;
pub use context::{DEVICE_ENV, DeviceInfo, DeviceSelector, GlInfo, HeadlessContext, list_devices};
pub use framebuffer::{ColorFormat, Framebuffer};
pub use geometry::GpuMesh;
pub use legacy::{
    Colour, CompatContext, Face, FixedFunction, LegacyMesh, MatrixMode, NormalHandling, ShadeModel,
    check_profile,
};
pub use program::{Program, ShaderError, ShaderSource, Stage, Uniform, UniformMismatch};
pub use readback::PixelBuffers;
pub use state::{FrameState, bind_default_framebuffer, clear, finish, set_back_face_culling};
pub use texture::Texture;
pub use timer::{TimerQuery, timer_queries_valid};
pub use window::WindowContext;

static LIVE_OBJECTS: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);

/// How many GL objects (vertex arrays, buffers, textures, framebuffers, renderbuffers,
/// programs) the wrappers of this module have created and not yet deleted, over every
/// context of the process: a leak check for soak tests.
pub fn live_objects() -> usize {
    LIVE_OBJECTS.load(std::sync::atomic::Ordering::Relaxed)
}

/// Counts `n` objects created (`live`) or deleted (`!live`) for [`live_objects`].
pub(crate) fn count_objects(n: usize, live: bool) {
    use std::sync::atomic::Ordering::Relaxed;
    if live {
        LIVE_OBJECTS.fetch_add(n, Relaxed);
    } else {
        LIVE_OBJECTS.fetch_sub(n, Relaxed);
    }
}

/// Reads and clears the GL error flag, naming `what` in the error.
pub(crate) fn check_error(gl: &glow::Context, what: &str) -> crate::Result<()> {
    use glow::HasContext;
    // SAFETY: glGetError has no preconditions.
    let code = unsafe { gl.get_error() };
    if code == glow::NO_ERROR {
        Ok(())
    } else {
        Err(crate::Error::Gl(format!("{what}: GL error 0x{code:04X}")))
    }
}
