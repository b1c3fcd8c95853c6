//! Asynchronous readback through pixel buffer objects: `glReadPixels` into a buffer
//! returns at once, a fence marks when the copy is done, and the pixels are mapped later,
//! so that the next frames can be drawn while earlier ones are still being copied (and
//! encoded on other threads).

use std::sync::Arc;

use glow::HasContext;

use crate::error::{Error, Result};

use super::Framebuffer;

/// A ring of pixel buffer objects, each the size of one RGBA8 frame.
pub(crate) struct PixelBuffers {
    gl: Arc<glow::Context>,
    buffers: Vec<glow::Buffer>,
    fences: Vec<Option<glow::Fence>>,
    width: u32,
    height: u32,
    next: usize,
}

impl PixelBuffers {
    /// `count` buffers (at least 1) for frames of `width x height`.
    pub(crate) fn new(
        gl: &Arc<glow::Context>,
        width: u32,
        height: u32,
        count: usize,
    ) -> Result<Self> {
        let bytes = i32::try_from(u64::from(width) * u64::from(height) * 4)
            .map_err(|_| Error::invalid("readback", "frame too large for a pixel buffer"))?;
        let mut pb = PixelBuffers {
            gl: Arc::clone(gl),
            buffers: Vec::new(),
            fences: Vec::new(),
            width,
            height,
            next: 0,
        };
        // SAFETY: buffers are created and sized on the current context; `pb` owns them
        // from the moment they exist, so an early return deletes them.
        unsafe {
            for _ in 0..count.max(1) {
                let b = gl.create_buffer().map_err(Error::Gl)?;
                pb.buffers.push(b);
                pb.fences.push(None);
                super::count_objects(1, true);
                gl.bind_buffer(glow::PIXEL_PACK_BUFFER, Some(b));
                gl.buffer_data_size(glow::PIXEL_PACK_BUFFER, bytes, glow::STREAM_READ);
            }
            gl.bind_buffer(glow::PIXEL_PACK_BUFFER, None);
        }
        super::check_error(gl, "creating pixel buffers")?;
        Ok(pb)
    }

    /// How many buffers the ring has.
    pub(crate) fn len(&self) -> usize {
        self.buffers.len()
    }

    /// Starts copying `fb`'s colour attachment into the next buffer of the ring and returns
    /// its slot. The slot must have been [`finish`](Self::finish)ed since it was last
    /// started (the ring is used in order).
    pub(crate) fn start(&mut self, fb: &Framebuffer) -> Result<usize> {
        if (fb.width(), fb.height()) != (self.width, self.height) {
            return Err(Error::invalid(
                "readback",
                "framebuffer size differs from the buffers'",
            ));
        }
        let slot = self.next;
        if self.fences[slot].is_some() {
            return Err(Error::Gl("pixel buffer reused before it was read".into()));
        }
        self.next = (self.next + 1) % self.buffers.len();
        fb.bind_for_read();
        // SAFETY: the bound pack buffer holds width*height*4 bytes, what the read writes at
        // offset 0 with pack alignment 1 (set by bind_for_read).
        unsafe {
            let gl = &self.gl;
            gl.bind_buffer(glow::PIXEL_PACK_BUFFER, Some(self.buffers[slot]));
            gl.read_pixels(
                0,
                0,
                self.width as i32,
                self.height as i32,
                glow::RGBA,
                glow::UNSIGNED_BYTE,
                glow::PixelPackData::BufferOffset(0),
            );
            gl.bind_buffer(glow::PIXEL_PACK_BUFFER, None);
            let fence = gl
                .fence_sync(glow::SYNC_GPU_COMMANDS_COMPLETE, 0)
                .map_err(Error::Gl)?;
            self.fences[slot] = Some(fence);
        }
        super::check_error(&self.gl, "starting a readback")?;
        Ok(slot)
    }

    /// Waits for `slot`'s copy and returns its pixels, top row first.
    pub(crate) fn finish(&mut self, slot: usize) -> Result<image::RgbaImage> {
        let fence = self
            .fences
            .get_mut(slot)
            .and_then(Option::take)
            .ok_or_else(|| Error::Gl("pixel buffer read before it was started".into()))?;
        let row = self.width as usize * 4;
        let len = row * self.height as usize;
        let mut pixels = vec![0u8; len];
        // SAFETY: the fence belongs to this context and is deleted once; the mapped range
        // is the whole buffer (len bytes), read while mapped and unmapped before return.
        unsafe {
            let gl = &self.gl;
            loop {
                let r = gl.client_wait_sync(fence, glow::SYNC_FLUSH_COMMANDS_BIT, 1_000_000_000);
                if r == glow::ALREADY_SIGNALED || r == glow::CONDITION_SATISFIED {
                    break;
                }
                if r == glow::WAIT_FAILED {
                    gl.delete_sync(fence);
                    return Err(Error::Gl("waiting for a readback failed".into()));
                }
            }
            gl.delete_sync(fence);
            gl.bind_buffer(glow::PIXEL_PACK_BUFFER, Some(self.buffers[slot]));
            let ptr =
                gl.map_buffer_range(glow::PIXEL_PACK_BUFFER, 0, len as i32, glow::MAP_READ_BIT);
            if ptr.is_null() {
                gl.bind_buffer(glow::PIXEL_PACK_BUFFER, None);
                return Err(Error::Gl("mapping a pixel buffer failed".into()));
            }
            let src = std::slice::from_raw_parts(ptr.cast_const(), len);
            // GL rows are bottom-up; the image's are top-down.
            for (y, dst) in pixels.chunks_exact_mut(row).enumerate() {
                let from = (self.height as usize - 1 - y) * row;
                dst.copy_from_slice(&src[from..from + row]);
            }
            gl.unmap_buffer(glow::PIXEL_PACK_BUFFER);
            gl.bind_buffer(glow::PIXEL_PACK_BUFFER, None);
        }
        super::check_error(&self.gl, "finishing a readback")?;
        image::RgbaImage::from_raw(self.width, self.height, pixels)
            .ok_or_else(|| Error::Gl("readback size mismatch".into()))
    }
}

impl Drop for PixelBuffers {
    fn drop(&mut self) {
        // SAFETY: created on this context, deleted once.
        unsafe {
            for f in self.fences.iter_mut().filter_map(Option::take) {
                self.gl.delete_sync(f);
            }
            for &b in &self.buffers {
                self.gl.delete_buffer(b);
            }
        }
        super::count_objects(self.buffers.len(), false);
    }
}
