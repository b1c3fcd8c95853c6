//! A turntable frame made ready for its sink on an encoder thread: written as its PNG,
//! mapped to the GIF's palette and LZW-compressed over the rectangle that changed since
//! the frame before, or kept as RGB rows for the APNG. [`Jobs`] hands the frames on in
//! index order, each with the one before it.

use std::path::Path;
use std::sync::Arc;

use super::{Sink, frame_path};
use crate::backend::opengl::palette::Palette;
use crate::error::{Error, Result};

/// A frame made ready for the sink on a worker thread.
pub(super) enum Encoded {
    /// Written to its PNG.
    Written,
    /// Quantized for the GIF, to be written in order.
    GifFrame(gif::Frame<'static>),
    /// RGB8 rows for the APNG, to be written in order.
    Rgb(Vec<u8>),
}

/// GIF frame delay, hundredths of a second (25 frames/s).
pub(super) const GIF_DELAY: u16 = 4;

/// Where frames go, and the GIF's palette.
pub(super) struct Encoding<'a> {
    pub(super) sink: &'a Sink,
    pub(super) palette: Option<Palette>,
}

/// A drawn frame on its way to an encoder, with the frame before it (for a GIF, which
/// encodes only the rectangle that changed).
pub(super) struct Job {
    pub(super) index: usize,
    image: Arc<image::RgbaImage>,
    previous: Option<Arc<image::RgbaImage>>,
}

/// Hands frames on as jobs in index order, each with the one before it.
#[derive(Default)]
pub(super) struct Jobs {
    previous: Option<Arc<image::RgbaImage>>,
}

impl Jobs {
    pub(super) fn job(&mut self, index: usize, image: image::RgbaImage) -> Job {
        let image = Arc::new(image);
        Job {
            index,
            previous: self.previous.replace(Arc::clone(&image)),
            image,
        }
    }
}

/// The smallest rectangle `(left, top, width, height)` outside which `image` equals
/// `previous` (the whole image without a previous one or with another size); `None` when
/// they are equal.
fn changed_rect(
    image: &image::RgbaImage,
    previous: Option<&image::RgbaImage>,
) -> Option<(u32, u32, u32, u32)> {
    let (w, h) = image.dimensions();
    let Some(previous) = previous.filter(|p| p.dimensions() == (w, h)) else {
        return Some((0, 0, w, h));
    };
    let stride = 4 * w as usize;
    let rows = || {
        image
            .as_raw()
            .chunks_exact(stride)
            .zip(previous.as_raw().chunks_exact(stride))
    };
    let top = rows().position(|(a, b)| a != b)?;
    let bottom = h as usize - rows().rev().position(|(a, b)| a != b)?;
    let (mut left, mut right) = (w as usize, 0);
    for (a, b) in rows().take(bottom).skip(top).filter(|(a, b)| a != b) {
        let px = |(a, b): (u32, u32)| a != b;
        let word = |p: &[u8]| u32::from_ne_bytes([p[0], p[1], p[2], p[3]]);
        let pixels = || a.chunks_exact(4).map(word).zip(b.chunks_exact(4).map(word));
        if let Some(x) = pixels().take(left).position(px) {
            left = x;
        }
        if let Some(x) = pixels().skip(right).rev().position(px) {
            right = w as usize - x;
        }
    }
    Some((
        left as u32,
        top as u32,
        (right - left) as u32,
        (bottom - top) as u32,
    ))
}

/// A GIF frame of `job`: the rectangle that changed since the frame before, mapped to the
/// palette and LZW-compressed, drawn over the frame before (disposal "keep").
fn gif_frame(path: &Path, palette: &Palette, job: &Job) -> Result<gif::Frame<'static>> {
    let image = &job.image;
    // Nothing changed: one pixel, the same as before.
    let (left, top, w, h) = changed_rect(image, job.previous.as_deref()).unwrap_or((0, 0, 1, 1));
    let too_big = |_| Error::Image {
        path: path.into(),
        message: "a GIF is at most 65535 pixels on a side".into(),
    };
    let stride = 4 * image.width() as usize;
    let rows = image
        .as_raw()
        .chunks_exact(stride)
        .skip(top as usize)
        .take(h as usize)
        .map(|row| &row[4 * left as usize..4 * (left + w) as usize]);
    let mut frame = gif::Frame {
        left: u16::try_from(left).map_err(too_big)?,
        top: u16::try_from(top).map_err(too_big)?,
        width: u16::try_from(w).map_err(too_big)?,
        height: u16::try_from(h).map_err(too_big)?,
        buffer: std::borrow::Cow::Owned(palette.map_rows(rows)),
        delay: GIF_DELAY,
        dispose: gif::DisposalMethod::Keep,
        ..gif::Frame::default()
    };
    // LZW-compress here, on the worker, so the in-order writer only copies bytes.
    frame.make_lzw_pre_encoded();
    Ok(frame)
}

pub(super) fn encode(encoding: &Encoding, job: Job) -> Result<Encoded> {
    match encoding.sink {
        Sink::Pngs(base) => {
            crate::output::write_png(&frame_path(base, job.index), &job.image)?;
            Ok(Encoded::Written)
        }
        Sink::Gif(path) => {
            let palette = encoding.palette.as_ref().ok_or_else(|| Error::Image {
                path: path.clone(),
                message: "no palette learnt for the GIF".into(),
            })?;
            Ok(Encoded::GifFrame(gif_frame(path, palette, &job)?))
        }
        Sink::Apng(_) => Ok(Encoded::Rgb(
            job.image
                .as_raw()
                .chunks_exact(4)
                .flat_map(|px| [px[0], px[1], px[2]])
                .collect(),
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_changed_rectangle_bounds_the_changed_pixels() {
        let blank = image::RgbaImage::from_pixel(8, 6, image::Rgba([10, 20, 30, 255]));
        assert_eq!(changed_rect(&blank, None), Some((0, 0, 8, 6)));
        assert_eq!(changed_rect(&blank, Some(&blank)), None);
        let mut one = blank.clone();
        one.put_pixel(5, 2, image::Rgba([10, 20, 31, 255]));
        assert_eq!(changed_rect(&one, Some(&blank)), Some((5, 2, 1, 1)));
        let mut two = one.clone();
        two.put_pixel(1, 4, image::Rgba([0, 0, 0, 255]));
        assert_eq!(changed_rect(&two, Some(&blank)), Some((1, 2, 5, 3)));
        assert_eq!(changed_rect(&two, Some(&one)), Some((1, 4, 1, 1)));
        let corners = {
            let mut c = blank.clone();
            c.put_pixel(0, 0, image::Rgba([0, 0, 0, 255]));
            c.put_pixel(7, 5, image::Rgba([0, 0, 0, 255]));
            c
        };
        assert_eq!(changed_rect(&corners, Some(&blank)), Some((0, 0, 8, 6)));
        let other_size = image::RgbaImage::new(4, 4);
        assert_eq!(changed_rect(&blank, Some(&other_size)), Some((0, 0, 8, 6)));
    }
}
