//! Fixed pipeline state for one frame: depth test, clear, culling.

use std::ffi::c_void;
use std::sync::OnceLock;

use glow::HasContext;

/// `glPointSize`, which glow does not wrap: loaded once from the first context's EGL
/// display ([`load_point_size`]). EGL's entry points do not depend on the display or the
/// context they were looked up with (EGL 1.4, section 3.10), so one serves every context.
static POINT_SIZE: OnceLock<unsafe extern "system" fn(f32)> = OnceLock::new();

/// Looks `glPointSize` up with `lookup` (the display's `get_proc_address`) unless it is
/// already loaded; an error when the driver does not have it.
pub(crate) fn load_point_size(lookup: impl Fn(&str) -> *const c_void) -> crate::Result<()> {
    if POINT_SIZE.get().is_some() {
        return Ok(());
    }
    let p = lookup("glPointSize");
    if p.is_null() {
        return Err(crate::Error::Context(
            "the driver has no glPointSize entry point".into(),
        ));
    }
    // SAFETY: a non-null `glPointSize` from the GL loader has this signature
    // (`void glPointSize(GLfloat)`, the platform's system calling convention).
    let f = unsafe { std::mem::transmute::<*const c_void, unsafe extern "system" fn(f32)>(p) };
    let _ = POINT_SIZE.set(f);
    Ok(())
}

/// `glPointSize(size)` on the current context (nothing before any context loaded it).
fn set_point_size(size: f32) {
    if let Some(f) = POINT_SIZE.get() {
        // SAFETY: a plain state call on the current context; any size is accepted
        // (GL clamps it to the implementation's range).
        unsafe { f(size) }
    }
}

/// The state a frame is drawn with.
#[derive(Clone, Copy, Debug)]
pub(crate) struct FrameState {
    /// Linear RGB written where nothing is drawn.
    pub clear_color: [f32; 3],
    /// Cull back faces (counter-clockwise front faces).
    pub cull_back_faces: bool,
    /// `glPointSize`: the side of a point's square in pixels (`[render] point_size`;
    /// `GL_PROGRAM_POINT_SIZE` stays off, so no shader writes `gl_PointSize`).
    pub point_size: f32,
}

impl FrameState {
    /// Sets depth test LESS, culling, and clears colour and depth of the bound framebuffer.
    pub(crate) fn begin(&self, gl: &glow::Context) {
        self.set_fixed(gl);
        set_back_face_culling(gl, self.cull_back_faces);
        clear(gl);
    }

    /// The state that stays the same for every frame: depth test LESS, counter-clockwise
    /// front faces, back faces culled when culling is on, the point size, and the clear
    /// values.
    pub(crate) fn set_fixed(&self, gl: &glow::Context) {
        let [r, g, b] = self.clear_color;
        // SAFETY: plain state calls on the current context.
        unsafe {
            gl.enable(glow::DEPTH_TEST);
            gl.depth_func(glow::LESS);
            gl.front_face(glow::CCW);
            gl.cull_face(glow::BACK);
            gl.clear_color(r, g, b, 1.0);
            gl.clear_depth_f64(1.0);
        }
        set_point_size(self.point_size);
    }
}

/// Switches back-face culling on or off.
pub(crate) fn set_back_face_culling(gl: &glow::Context, on: bool) {
    // SAFETY: plain state calls on the current context.
    unsafe {
        if on {
            gl.enable(glow::CULL_FACE);
        } else {
            gl.disable(glow::CULL_FACE);
        }
    }
}

/// Clears colour and depth of the bound framebuffer to the clear values.
pub(crate) fn clear(gl: &glow::Context) {
    // SAFETY: a plain clear on the current context.
    unsafe { gl.clear(glow::COLOR_BUFFER_BIT | glow::DEPTH_BUFFER_BIT) }
}

/// Waits until every command sent so far has completed (`glFinish`).
pub(crate) fn finish(gl: &glow::Context) {
    // SAFETY: glFinish has no preconditions.
    unsafe { gl.finish() }
}

/// Binds the default framebuffer (a window's) and sets the viewport to `width x height`.
pub(crate) fn bind_default_framebuffer(gl: &glow::Context, width: u32, height: u32) {
    // SAFETY: framebuffer 0 always exists on a context with a window surface.
    unsafe {
        gl.bind_framebuffer(glow::FRAMEBUFFER, None);
        gl.viewport(0, 0, width as i32, height as i32);
    }
}
