//! The only place with `unsafe`: every OpenGL call goes through the types here.
//!
//! glow's handles are `Copy` and never free themselves; each wrapper here owns one object,
//! holds the context, and deletes the object in `Drop`.
#![allow(unsafe_code)]

mod context;
mod framebuffer;
mod geometry;
mod legacy;
mod occlusion;
mod program;
mod readback;
mod state;
mod texture;
mod timer;
#[cfg(feature = "viewer")]
mod window;

pub(crate) use context::gl_info;
pub use context::{DEVICE_ENV, DeviceSelector, GlInfo, terminate_displays};
pub(crate) use context::{HeadlessContext, list_devices};
pub use framebuffer::ColorFormat;
pub(crate) use framebuffer::Framebuffer;
pub(crate) use geometry::GpuMesh;
pub(crate) use legacy::{
    Colour, CompatContext, Face, LegacyMesh, MatrixMode, NormalHandling, ShadeModel,
};
pub(crate) use occlusion::{ProxyBoxes, set_pass};
pub(crate) use program::{Program, ShaderSource, Stage, Uniform};
pub use program::{ShaderError, UniformMismatch};
pub(crate) use readback::PixelBuffers;
pub(crate) use state::{
    FrameState, bind_default_framebuffer, clear, finish, set_back_face_culling,
};
pub(crate) use texture::{Texture, TextureSet};
pub(crate) use timer::{TimerQuery, timer_queries_valid};
#[cfg(feature = "viewer")]
pub(crate) use window::WindowContext;

static LIVE_OBJECTS: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);

/// How many GL objects (vertex arrays, buffers, textures, framebuffers, renderbuffers,
/// programs) the wrappers of this module have created and not yet deleted, over every
/// context of the process: a leak check for soak tests.
pub fn live_objects() -> usize {
    LIVE_OBJECTS.load(std::sync::atomic::Ordering::Relaxed)
}

#[cfg(test)]
thread_local! {
    static LIVE_ON_THREAD: std::cell::Cell<isize> = const { std::cell::Cell::new(0) };
}

/// [`live_objects`] counted on the calling thread only (created minus deleted there): what
/// a unit test checks while the other tests of its process create and delete their own.
#[cfg(test)]
pub(crate) fn live_objects_on_this_thread() -> isize {
    LIVE_ON_THREAD.with(std::cell::Cell::get)
}

/// Counts `n` objects created (`live`) or deleted (`!live`) for [`live_objects`].
pub(crate) fn count_objects(n: usize, live: bool) {
    use std::sync::atomic::Ordering::Relaxed;
    if live {
        LIVE_OBJECTS.fetch_add(n, Relaxed);
    } else {
        LIVE_OBJECTS.fetch_sub(n, Relaxed);
    }
    #[cfg(test)]
    LIVE_ON_THREAD.with(|c| c.set(c.get() + if live { n as isize } else { -(n as isize) }));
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
