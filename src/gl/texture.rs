//! 2D textures: RGBA8, bilinear, no mipmaps, repeat wrap.
//!
//! The filter is deliberately plain (`GL_LINEAR`, no mipmaps, `GL_REPEAT`) so that the CPU
//! reference can sample exactly as the GPU does. Rows are uploaded bottom-up, so texture
//! coordinate (0, 0) is the bottom-left of the image, as OBJ files assume.

use std::sync::Arc;

use glow::HasContext;

use crate::error::{Error, Result};

/// A 2D texture owned by the context.
pub(crate) struct Texture {
    gl: Arc<glow::Context>,
    raw: glow::Texture,
}

impl Texture {
    /// Uploads `image` (top row first, as decoded) so that (0,0) is its bottom-left.
    pub(crate) fn new(gl: &Arc<glow::Context>, image: &image::RgbaImage) -> Result<Self> {
        let (w, h) = (image.width(), image.height());
        super::context::check_size(gl, w, h)?;
        let flipped = image::imageops::flip_vertical(image);
        // SAFETY: the pixel slice holds exactly w*h RGBA8 texels with unpack alignment 1.
        unsafe {
            let raw = gl.create_texture().map_err(Error::Gl)?;
            let tex = Texture {
                gl: Arc::clone(gl),
                raw,
            };
            super::count_objects(1, true);
            gl.bind_texture(glow::TEXTURE_2D, Some(raw));
            gl.pixel_store_i32(glow::UNPACK_ALIGNMENT, 1);
            gl.tex_image_2d(
                glow::TEXTURE_2D,
                0,
                glow::RGBA8 as i32,
                w as i32,
                h as i32,
                0,
                glow::RGBA,
                glow::UNSIGNED_BYTE,
                glow::PixelUnpackData::Slice(Some(flipped.as_raw())),
            );
            for (param, value) in [
                (glow::TEXTURE_MIN_FILTER, glow::LINEAR),
                (glow::TEXTURE_MAG_FILTER, glow::LINEAR),
                (glow::TEXTURE_WRAP_S, glow::REPEAT),
                (glow::TEXTURE_WRAP_T, glow::REPEAT),
            ] {
                gl.tex_parameter_i32(glow::TEXTURE_2D, param, value as i32);
            }
            super::check_error(gl, "uploading a texture")?;
            Ok(tex)
        }
    }

    /// A 1x1 white texture: multiplying by it changes nothing.
    pub(crate) fn white(gl: &Arc<glow::Context>) -> Result<Self> {
        Self::new(
            gl,
            &image::RgbaImage::from_pixel(1, 1, image::Rgba([255; 4])),
        )
    }

    /// Binds the texture to texture unit `unit`.
    pub(crate) fn bind(&self, unit: u32) {
        // SAFETY: the texture is alive; units below 16 always exist in GL 3.3.
        unsafe {
            self.gl.active_texture(glow::TEXTURE0 + unit.min(15));
            self.gl.bind_texture(glow::TEXTURE_2D, Some(self.raw));
        }
    }
}

/// The textures of one upload, each decoded image uploaded once: objects that share an
/// image (an `Arc` the loader shares by canonical path) share its texture.
#[derive(Default)]
pub(crate) struct TextureSet {
    textures: Vec<Texture>,
    /// The image each texture was made from, by address, kept alive so that no address is
    /// reused while the set is built.
    images: Vec<Arc<image::RgbaImage>>,
}

impl TextureSet {
    /// The index of `image`'s texture, uploaded the first time it is asked for.
    pub(crate) fn index_of(
        &mut self,
        gl: &Arc<glow::Context>,
        image: &Arc<image::RgbaImage>,
    ) -> Result<usize> {
        if let Some(i) = self.images.iter().position(|x| Arc::ptr_eq(x, image)) {
            return Ok(i);
        }
        self.textures.push(Texture::new(gl, image)?);
        self.images.push(Arc::clone(image));
        Ok(self.textures.len() - 1)
    }

    /// The textures, in the order first asked for.
    pub(crate) fn into_textures(self) -> Vec<Texture> {
        self.textures
    }
}

impl Drop for Texture {
    fn drop(&mut self) {
        // SAFETY: created on this context, deleted once.
        unsafe { self.gl.delete_texture(self.raw) }
        super::count_objects(1, false);
    }
}
