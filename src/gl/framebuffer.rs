//! An offscreen render target: a colour renderbuffer plus a 24-bit depth renderbuffer.

use std::sync::Arc;

use glow::HasContext;

use crate::error::{Error, Result};

/// The colour attachment's format.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ColorFormat {
    /// 8 bits per channel, clamped to [0, 1] on write: what a PNG holds.
    Rgba8,
    /// 32-bit float per channel: values are seen before any clamp.
    Rgba32F,
}

/// A framebuffer object with colour and depth renderbuffers, `width x height`.
pub(crate) struct Framebuffer {
    gl: Arc<glow::Context>,
    // The objects are `Some` once `new` returns; `new` fills them in one at a time, so a
    // step that fails drops a value holding exactly what was created before it, and
    // `Drop` deletes (and uncounts) just those.
    fbo: Option<glow::Framebuffer>,
    color: Option<glow::Renderbuffer>,
    depth: Option<glow::Renderbuffer>,
    width: u32,
    height: u32,
    format: ColorFormat,
}

/// The steps of [`Framebuffer::new`] that can fail after an object exists; unit tests make
/// each fail in turn (see `fail_point`) to check that nothing leaks.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Step {
    CreateFramebuffer,
    CreateColor,
    CreateDepth,
    Allocate,
    Complete,
}

#[cfg(test)]
thread_local! {
    /// The step the next [`Framebuffer::new`] on this thread fails at (unit tests only).
    static FAIL_AT: std::cell::Cell<Option<Step>> = const { std::cell::Cell::new(None) };
}

/// Fails at `step` when a unit test asked for it; always `Ok` outside unit tests.
#[cfg(test)]
fn fail_point(step: Step) -> Result<()> {
    if FAIL_AT.get() == Some(step) {
        return Err(Error::Gl(format!("injected failure at {step:?}")));
    }
    Ok(())
}

#[cfg(not(test))]
#[inline(always)]
fn fail_point(_step: Step) -> Result<()> {
    Ok(())
}

impl Framebuffer {
    /// Creates the framebuffer; fails if the size exceeds the driver's limit, the storage
    /// cannot be allocated or the attachments are not complete. A failure deletes every
    /// object created before it and leaves no GL error pending.
    pub(crate) fn new(
        gl: &Arc<glow::Context>,
        width: u32,
        height: u32,
        format: ColorFormat,
    ) -> Result<Self> {
        super::context::check_size(gl, width, height)?;
        let internal = match format {
            ColorFormat::Rgba8 => glow::RGBA8,
            ColorFormat::Rgba32F => glow::RGBA32F,
        };
        let mut fb = Framebuffer {
            gl: Arc::clone(gl),
            fbo: None,
            color: None,
            depth: None,
            width,
            height,
            format,
        };
        // SAFETY: objects are created, bound and attached on the current context; each is
        // stored in `fb` (and counted) as soon as it exists, so on any early return `fb` is
        // dropped, which deletes exactly the objects created so far.
        unsafe {
            fail_point(Step::CreateFramebuffer)?;
            let fbo = gl.create_framebuffer().map_err(Error::Gl)?;
            fb.fbo = Some(fbo);
            super::count_objects(1, true);
            fail_point(Step::CreateColor)?;
            let color = gl.create_renderbuffer().map_err(Error::Gl)?;
            fb.color = Some(color);
            super::count_objects(1, true);
            fail_point(Step::CreateDepth)?;
            let depth = gl.create_renderbuffer().map_err(Error::Gl)?;
            fb.depth = Some(depth);
            super::count_objects(1, true);
            gl.bind_framebuffer(glow::FRAMEBUFFER, Some(fbo));
            gl.bind_renderbuffer(glow::RENDERBUFFER, Some(color));
            gl.renderbuffer_storage(glow::RENDERBUFFER, internal, width as i32, height as i32);
            gl.framebuffer_renderbuffer(
                glow::FRAMEBUFFER,
                glow::COLOR_ATTACHMENT0,
                glow::RENDERBUFFER,
                Some(color),
            );
            gl.bind_renderbuffer(glow::RENDERBUFFER, Some(depth));
            gl.renderbuffer_storage(
                glow::RENDERBUFFER,
                glow::DEPTH_COMPONENT24,
                width as i32,
                height as i32,
            );
            gl.framebuffer_renderbuffer(
                glow::FRAMEBUFFER,
                glow::DEPTH_ATTACHMENT,
                glow::RENDERBUFFER,
                Some(depth),
            );
            gl.bind_renderbuffer(glow::RENDERBUFFER, None);
            // Read the error flag first: storage the driver could not allocate
            // (GL_OUT_OF_MEMORY) also makes the framebuffer incomplete, and the error must
            // not stay pending for the next, unrelated check.
            fail_point(Step::Allocate)?;
            super::check_error(gl, &format!("allocating a {width}x{height} framebuffer"))?;
            fail_point(Step::Complete)?;
            let status = gl.check_framebuffer_status(glow::FRAMEBUFFER);
            if status != glow::FRAMEBUFFER_COMPLETE {
                return Err(Error::Gl(format!(
                    "framebuffer {width}x{height} incomplete (0x{status:04X})"
                )));
            }
        }
        Ok(fb)
    }

    /// Width in pixels.
    pub(crate) fn width(&self) -> u32 {
        self.width
    }

    /// Height in pixels.
    pub(crate) fn height(&self) -> u32 {
        self.height
    }

    /// Binds the framebuffer for drawing and sets the viewport to all of it.
    pub(crate) fn bind(&self) {
        // SAFETY: the framebuffer is alive and complete.
        unsafe {
            self.gl.bind_framebuffer(glow::FRAMEBUFFER, self.fbo);
            self.gl
                .viewport(0, 0, self.width as i32, self.height as i32);
        }
    }

    /// Binds the framebuffer for reading, with pack alignment 1 (for pixel buffer readback).
    pub(super) fn bind_for_read(&self) {
        // SAFETY: the framebuffer is alive.
        unsafe {
            self.gl.bind_framebuffer(glow::READ_FRAMEBUFFER, self.fbo);
            self.gl.pixel_store_i32(glow::PACK_ALIGNMENT, 1);
        }
    }

    /// Reads the colour attachment as 8-bit RGBA, top row first (GL's rows are bottom-up).
    pub(crate) fn read_rgba8(&self) -> Result<image::RgbaImage> {
        let row = self.width as usize * 4;
        let mut pixels = vec![0u8; row * self.height as usize];
        self.read(glow::UNSIGNED_BYTE, &mut pixels)?;
        flip_rows(&mut pixels, row);
        image::RgbaImage::from_raw(self.width, self.height, pixels)
            .ok_or_else(|| Error::Gl("readback size mismatch".into()))
    }

    /// Reads the colour attachment as float RGBA, top row first, `width * height` texels.
    pub(crate) fn read_rgba32f(&self) -> Result<Vec<[f32; 4]>> {
        if self.format != ColorFormat::Rgba32F {
            return Err(Error::Gl("float readback of an 8-bit framebuffer".into()));
        }
        let row = self.width as usize * 16;
        let mut bytes = vec![0u8; row * self.height as usize];
        self.read(glow::FLOAT, &mut bytes)?;
        flip_rows(&mut bytes, row);
        Ok(bytes
            .chunks_exact(16)
            .map(|c| {
                std::array::from_fn(|i| {
                    f32::from_ne_bytes([c[4 * i], c[4 * i + 1], c[4 * i + 2], c[4 * i + 3]])
                })
            })
            .collect())
    }

    fn read(&self, ty: u32, out: &mut [u8]) -> Result<()> {
        // SAFETY: `out` holds exactly width*height RGBA texels of `ty` with pack alignment 1.
        unsafe {
            self.gl.bind_framebuffer(glow::READ_FRAMEBUFFER, self.fbo);
            self.gl.pixel_store_i32(glow::PACK_ALIGNMENT, 1);
            self.gl.read_pixels(
                0,
                0,
                self.width as i32,
                self.height as i32,
                glow::RGBA,
                ty,
                glow::PixelPackData::Slice(Some(out)),
            );
        }
        super::check_error(&self.gl, "reading the framebuffer")
    }
}

fn flip_rows(pixels: &mut [u8], row: usize) {
    let h = pixels.len() / row;
    for y in 0..h / 2 {
        let (top, bottom) = pixels.split_at_mut((h - 1 - y) * row);
        top[y * row..(y + 1) * row].swap_with_slice(&mut bottom[..row]);
    }
}

impl Drop for Framebuffer {
    fn drop(&mut self) {
        // SAFETY: the objects were created on this context; `take` deletes each once.
        unsafe {
            if let Some(fbo) = self.fbo.take() {
                self.gl.delete_framebuffer(fbo);
                super::count_objects(1, false);
            }
            for rb in [self.color.take(), self.depth.take()].into_iter().flatten() {
                self.gl.delete_renderbuffer(rb);
                super::count_objects(1, false);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gl::live_objects_on_this_thread as live_objects;
    use crate::gl::{DeviceSelector, HeadlessContext};

    /// The context `BLINN_PHONG_DEVICE` names (auto when unset); panics when there is none:
    /// this test never skips.
    fn context() -> HeadlessContext {
        let device = DeviceSelector::from_flag_or_env(None);
        HeadlessContext::new(&device).unwrap_or_else(|e| {
            panic!(
                "could not create a headless EGL OpenGL 3.3 context on {device:?}: {e}\n\
                 This test needs EGL (Debian: libegl1 libegl-mesa0 libgl1-mesa-dri); it does \
                 not skip."
            )
        })
    }

    /// The GL error flag, read and cleared.
    fn pending_error(gl: &glow::Context) -> u32 {
        // SAFETY: glGetError has no preconditions.
        unsafe { gl.get_error() }
    }

    /// `live_objects` is the count of this thread's objects: the crate's other tests create
    /// and delete theirs on other threads of the same process.
    #[test]
    fn a_framebuffer_that_fails_to_build_frees_what_it_created() {
        let ctx = context();
        let gl = ctx.gl();
        let before = live_objects();
        let fb = Framebuffer::new(gl, 16, 8, ColorFormat::Rgba8).expect("a small framebuffer");
        assert_eq!(live_objects(), before + 3, "a framebuffer is 3 objects");
        drop(fb);
        assert_eq!(live_objects(), before);

        // A failure after each creation step: nothing stays alive.
        for step in [
            Step::CreateFramebuffer,
            Step::CreateColor,
            Step::CreateDepth,
            Step::Allocate,
            Step::Complete,
        ] {
            FAIL_AT.set(Some(step));
            let result = Framebuffer::new(gl, 16, 8, ColorFormat::Rgba32F);
            FAIL_AT.set(None);
            let err = result
                .err()
                .unwrap_or_else(|| panic!("{step:?} did not fail"));
            assert!(err.to_string().contains("injected"), "{step:?}: {err}");
            assert_eq!(live_objects(), before, "{step:?} leaked: {err}");
        }

        // Larger than GL_MAX_RENDERBUFFER_SIZE: refused before anything is created.
        // SAFETY: a plain state query.
        let max = unsafe { gl.get_parameter_i32(glow::MAX_RENDERBUFFER_SIZE) } as u32;
        for (w, h) in [(max + 1, 8), (8, max + 1), (0, 8)] {
            let err = Framebuffer::new(gl, w, h, ColorFormat::Rgba8).err();
            assert!(err.is_some(), "{w}x{h} (limit {max}) was accepted");
            assert_eq!(live_objects(), before, "{w}x{h}");
        }

        // At the limit on both sides, in float: 16 bytes x max^2 (4 GiB at 16384), more than
        // llvmpipe allocates for one resource, so the framebuffer is incomplete
        // after all three objects exist. A hardware device may allocate it.
        let huge = Framebuffer::new(gl, max, max, ColorFormat::Rgba32F);
        eprintln!(
            "{max}x{max} RGBA32F on {}: {}",
            ctx.device().describe(),
            match &huge {
                Ok(_) => "allocated".to_owned(),
                Err(e) => e.to_string(),
            }
        );
        if ctx.device().is_software() {
            assert!(huge.is_err(), "llvmpipe allocated {max}x{max} RGBA32F");
        }
        drop(huge);
        assert_eq!(live_objects(), before, "the over-large framebuffer leaked");
        assert_eq!(
            pending_error(gl),
            glow::NO_ERROR,
            "a failure left a GL error"
        );

        // The context still works after the failures.
        let fb = Framebuffer::new(gl, 4, 4, ColorFormat::Rgba8).expect("after the failures");
        fb.bind();
        // SAFETY: state setting on the current context, which `fb` is bound on.
        unsafe { gl.clear_color(0.0, 1.0, 0.0, 1.0) };
        crate::gl::clear(gl);
        assert_eq!(fb.read_rgba8().unwrap().get_pixel(0, 0).0, [0, 255, 0, 255]);
        drop(fb);
        assert_eq!(live_objects(), before);
    }
}
