//! The animation writers: a GIF's or an APNG's frames arrive from the encoders out of
//! order and are written in index order as soon as each is next ([`InOrder`]); the file is
//! written at the end. [`Finisher`] picks the writer for the sink.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

use super::Sink;
use super::encode::{Encoded, Encoding, GIF_DELAY};
use crate::backend::opengl::palette::Palette;
use crate::error::{Error, Result};

/// Frames that arrive out of order, handed on in index order as soon as each is next.
struct InOrder<T> {
    pending: BTreeMap<usize, T>,
    next: usize,
}

impl<T> Default for InOrder<T> {
    fn default() -> Self {
        InOrder {
            pending: BTreeMap::new(),
            next: 0,
        }
    }
}

impl<T> InOrder<T> {
    /// Keeps frame `index`, then passes every frame that is now next to `write`.
    fn add(&mut self, index: usize, item: T, mut write: impl FnMut(T) -> Result<()>) -> Result<()> {
        self.pending.insert(index, item);
        while let Some(item) = self.pending.remove(&self.next) {
            write(item)?;
            self.next += 1;
        }
        Ok(())
    }
}

/// An encoder's error while writing the animation at `path`.
fn image_error(path: &Path, e: impl std::fmt::Display) -> Error {
    Error::Image {
        path: path.to_path_buf(),
        message: e.to_string(),
    }
}

/// Writes a GIF's frames in order as they arrive (out of order) and the file at the end.
pub(super) struct GifWriter {
    path: PathBuf,
    encoder: gif::Encoder<Vec<u8>>,
    order: InOrder<gif::Frame<'static>>,
}

impl GifWriter {
    fn new(path: &Path, (w, h): (u32, u32), palette: &Palette) -> Result<Self> {
        let err = |e: &dyn std::fmt::Display| Error::Image {
            path: path.into(),
            message: e.to_string(),
        };
        let (w, h) = (
            u16::try_from(w).map_err(|e| err(&e))?,
            u16::try_from(h).map_err(|e| err(&e))?,
        );
        let mut encoder =
            gif::Encoder::new(Vec::new(), w, h, palette.rgb()).map_err(|e| err(&e))?;
        encoder
            .set_repeat(gif::Repeat::Infinite)
            .map_err(|e| err(&e))?;
        Ok(GifWriter {
            path: path.into(),
            encoder,
            order: InOrder::default(),
        })
    }

    fn add(&mut self, index: usize, frame: gif::Frame<'static>) -> Result<()> {
        let (encoder, path) = (&mut self.encoder, &self.path);
        self.order.add(index, frame, |f| {
            encoder
                .write_lzw_pre_encoded_frame(&f)
                .map_err(|e| image_error(path, e))
        })
    }

    fn finish(self) -> Result<()> {
        let bytes = self
            .encoder
            .into_inner()
            .map_err(|e| image_error(&self.path, e))?;
        crate::output::write_atomically(&self.path, &bytes)
    }
}

/// The bytes of a file being encoded, shared with the encoder that writes them.
#[derive(Clone, Default)]
struct Bytes(Arc<Mutex<Vec<u8>>>);

impl std::io::Write for Bytes {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        let mut bytes = self
            .0
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner);
        bytes.extend_from_slice(buf);
        Ok(buf.len())
    }

    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

/// Writes an APNG's frames in order as they arrive (out of order) and the file at the end.
pub(super) struct ApngWriter {
    path: PathBuf,
    bytes: Bytes,
    writer: png::Writer<Bytes>,
    order: InOrder<Vec<u8>>,
}

impl ApngWriter {
    fn new(path: &Path, (w, h): (u32, u32), frames: usize) -> Result<Self> {
        let err = |e: png::EncodingError| Error::Image {
            path: path.into(),
            message: e.to_string(),
        };
        let bytes = Bytes::default();
        let mut encoder = png::Encoder::new(bytes.clone(), w, h);
        encoder.set_color(png::ColorType::Rgb);
        encoder.set_depth(png::BitDepth::Eight);
        encoder.set_compression(png::Compression::Fast);
        let frames = u32::try_from(frames).map_err(|_| Error::invalid("--frames", "too many"))?;
        encoder.set_animated(frames, 0).map_err(err)?;
        encoder.set_frame_delay(1, 100 / GIF_DELAY).map_err(err)?;
        Ok(ApngWriter {
            path: path.into(),
            bytes,
            writer: encoder.write_header().map_err(err)?,
            order: InOrder::default(),
        })
    }

    fn add(&mut self, index: usize, rgb: Vec<u8>) -> Result<()> {
        let (writer, path) = (&mut self.writer, &self.path);
        self.order.add(index, rgb, |rgb| {
            writer
                .write_image_data(&rgb)
                .map_err(|e| image_error(path, e))
        })
    }

    fn finish(self) -> Result<()> {
        self.writer
            .finish()
            .map_err(|e| image_error(&self.path, e))?;
        let bytes = std::mem::take(
            &mut *self
                .bytes
                .0
                .lock()
                .unwrap_or_else(std::sync::PoisonError::into_inner),
        );
        crate::output::write_atomically(&self.path, &bytes)
    }
}

/// Takes encoded frames: nothing for PNGs (already written), in-order writing for a GIF
/// or an APNG.
pub(super) enum Finisher {
    Pngs,
    Gif(GifWriter),
    Apng(ApngWriter),
}

impl Finisher {
    pub(super) fn new(encoding: &Encoding, size: (u32, u32), frames: usize) -> Result<Self> {
        Ok(match (encoding.sink, &encoding.palette) {
            (Sink::Gif(path), Some(palette)) => Finisher::Gif(GifWriter::new(path, size, palette)?),
            (Sink::Apng(path), _) => Finisher::Apng(ApngWriter::new(path, size, frames)?),
            _ => Finisher::Pngs,
        })
    }

    pub(super) fn add(&mut self, index: usize, encoded: Encoded) -> Result<()> {
        match (encoded, self) {
            (Encoded::GifFrame(f), Finisher::Gif(g)) => g.add(index, f),
            (Encoded::Rgb(rgb), Finisher::Apng(a)) => a.add(index, rgb),
            _ => Ok(()),
        }
    }

    pub(super) fn finish(self) -> Result<()> {
        match self {
            Finisher::Gif(g) => g.finish(),
            Finisher::Apng(a) => a.finish(),
            Finisher::Pngs => Ok(()),
        }
    }
}
