//! Texture images: [`load_texture`] and [`load_alpha_map`] for the files a material
//! names, [`decode_texture_bytes`] for images held in memory (glTF), all decoded within
//! [`MAX_TEXTURE_SIZE`] and [`MAX_TEXTURE_BYTES`], and [`DecodedTexture`], the shared
//! handle a loader that decodes its own images keeps in its materials.

use std::path::Path;

use crate::error::{Error, Result};

/// A texture a loader decoded itself (glTF images), shared by the materials that use it;
/// two are equal when they are the same image in memory.
#[derive(Clone)]
pub(crate) struct DecodedTexture {
    /// What it is, for messages (`images[2] of m.glb`).
    pub name: String,
    /// The texels, rows top-first.
    pub image: std::sync::Arc<image::RgbaImage>,
}

impl PartialEq for DecodedTexture {
    fn eq(&self, other: &Self) -> bool {
        std::sync::Arc::ptr_eq(&self.image, &other.image)
    }
}

impl std::fmt::Debug for DecodedTexture {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let (w, h) = self.image.dimensions();
        write!(f, "DecodedTexture({}, {w}x{h})", self.name)
    }
}

/// The largest texture width or height accepted, in pixels (the `GL_MAX_TEXTURE_SIZE` of
/// llvmpipe and of most GPUs; the GL renderer checks the device's own limit at upload).
pub(crate) const MAX_TEXTURE_SIZE: u32 = 16384;

/// The most memory decoding one texture may take: an 8192 x 8192 RGBA8 image.
pub(crate) const MAX_TEXTURE_BYTES: u64 = 256 << 20;

/// Loads a texture image (PNG or JPEG, detected from the file's contents, falling back to its
/// extension) as 8-bit RGBA, rows top-first as stored in the file (no vertical flip: row 0 is
/// the top of the image, which OBJ texcoords address as v = 1).
///
/// A file that cannot be opened or read gives [`Error::Io`]; one that cannot be decoded
/// (corrupt or truncated, unsupported format, more than [`MAX_TEXTURE_SIZE`] pixels on a
/// side, or more than [`MAX_TEXTURE_BYTES`] decoded) gives [`Error::Image`]. The limits are
/// checked against the header before the image is allocated, so that a small file claiming
/// a huge image is refused instead of allocating it.
pub(crate) fn load_texture(path: &Path) -> Result<image::RgbaImage> {
    Ok(decode_texture(path)?.to_rgba8())
}

/// The alpha map (MTL `map_d`) at `path`, held to the limits of [`load_texture`]: the
/// image's alpha channel where it has one, else its luminance (the image crate's, Rec. 709
/// weights `0.2126 R + 0.7152 G + 0.0722 B`; a grey image's grey), as the MTL format reads a
/// scalar texture by default (`-imfchan l`).
pub(crate) fn load_alpha_map(path: &Path) -> Result<image::GrayImage> {
    let image = decode_texture(path)?;
    if image.color().has_alpha() {
        let rgba = image.to_rgba8();
        let (w, h) = rgba.dimensions();
        Ok(image::GrayImage::from_fn(w, h, |x, y| {
            image::Luma([rgba.get_pixel(x, y).0[3]])
        }))
    } else {
        Ok(image.to_luma8())
    }
}

/// The image at `path`, decoded within the texture limits.
fn decode_texture(path: &Path) -> Result<image::DynamicImage> {
    decode_within_limits(path, || {
        image::ImageReader::open(path)
            .and_then(|r| r.with_guessed_format())
            .map_err(|e| Error::io(path, e))
    })
}

/// An image held in memory (a glTF image embedded in its file), decoded as 8-bit RGBA
/// within the limits of [`load_texture`]; `label` names it in messages.
pub(crate) fn decode_texture_bytes(label: &Path, bytes: &[u8]) -> Result<image::RgbaImage> {
    let image = decode_within_limits(label, || {
        image::ImageReader::new(std::io::Cursor::new(bytes))
            .with_guessed_format()
            .map_err(|e| Error::io(label, e))
    })?;
    Ok(image.to_rgba8())
}

/// The image `open` gives (opened afresh for each look), decoded within the texture
/// limits, its size checked from the header first; `path` names it in messages.
fn decode_within_limits<R: std::io::BufRead + std::io::Seek>(
    path: &Path,
    open: impl Fn() -> Result<image::ImageReader<R>>,
) -> Result<image::DynamicImage> {
    // The size from the header first, so that a refusal names the numbers.
    if let Ok((w, h)) = open()?.into_dimensions() {
        let refuse = |message: String| Error::Image {
            path: path.to_path_buf(),
            message,
        };
        if w > MAX_TEXTURE_SIZE || h > MAX_TEXTURE_SIZE {
            return Err(refuse(format!(
                "{w}x{h} pixels exceed the texture limit of {MAX_TEXTURE_SIZE} on a side"
            )));
        }
        let bytes = u64::from(w) * u64::from(h) * 4;
        if bytes > MAX_TEXTURE_BYTES {
            return Err(refuse(format!(
                "{w}x{h} pixels take {} MiB as RGBA, over the texture limit of {} MiB",
                bytes >> 20,
                MAX_TEXTURE_BYTES >> 20
            )));
        }
    }
    let mut reader = open()?;
    let mut limits = image::Limits::default();
    limits.max_image_width = Some(MAX_TEXTURE_SIZE);
    limits.max_image_height = Some(MAX_TEXTURE_SIZE);
    limits.max_alloc = Some(MAX_TEXTURE_BYTES);
    reader.limits(limits);
    // The file opened, so a failure from here on (a truncated file included) is the image's.
    let image = reader.decode().map_err(|e| Error::Image {
        path: path.to_path_buf(),
        message: e.to_string(),
    })?;
    if image.width() == 0 || image.height() == 0 {
        return Err(Error::Image {
            path: path.to_path_buf(),
            message: "the image is empty".into(),
        });
    }
    Ok(image)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::mesh::test_util;

    #[test]
    fn load_texture_reads_rgba_rows_top_first() {
        let dir = test_util::temp_dir("tex");
        let path = dir.join("t.png");
        let mut img = image::RgbImage::new(2, 3);
        img.put_pixel(0, 0, image::Rgb([255, 0, 0]));
        img.put_pixel(1, 2, image::Rgb([0, 0, 255]));
        img.save(&path).unwrap();
        let t = load_texture(&path).unwrap();
        assert_eq!(t.dimensions(), (2, 3));
        assert_eq!(t.get_pixel(0, 0).0, [255, 0, 0, 255]);
        assert_eq!(t.get_pixel(1, 2).0, [0, 0, 255, 255]);
        assert_eq!(t.get_pixel(1, 0).0, [0, 0, 0, 255]);

        let missing = dir.join("missing.png");
        let e = load_texture(&missing).unwrap_err();
        assert!(
            matches!(e, Error::Io { ref path, .. } if *path == missing),
            "{e}"
        );

        let bad = dir.join("bad.png");
        std::fs::write(&bad, b"\x89PNG\r\n\x1a\nnot really").unwrap();
        let e = load_texture(&bad).unwrap_err();
        assert!(
            matches!(e, Error::Image { ref path, .. } if *path == bad),
            "{e}"
        );
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn load_texture_reads_the_bundled_checker() {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/textures/checker.png");
        if path.exists() {
            let t = load_texture(&path).unwrap();
            assert!(t.width() > 0 && t.height() > 0);
        }
    }
}
