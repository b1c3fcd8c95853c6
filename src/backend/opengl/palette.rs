//! One GIF palette for a whole animation: NeuQuant (`color_quant`) learns 256 colours once
//! from samples of several frames, and each frame is then mapped to it through a lookup
//! table of 2^18 entries (6 bits per channel) that fills itself as colours are met, shared
//! by the encoder threads. No frame has a palette of its own, so nothing flickers between
//! frames, and the expensive quantization runs once instead of once per frame.

use std::sync::atomic::{AtomicU16, Ordering};

use color_quant::NeuQuant;

/// At most this many pixels, spread over the sample frames, train the palette.
const TRAINING_PIXELS: usize = 1 << 16;

/// NeuQuant's sampling factor: 1 learns from every training pixel, 30 from a thirtieth.
const SAMPLE_FACTOR: i32 = 10;

/// Bits per channel of the lookup table's key.
const KEY_BITS: u32 = 6;

/// A lookup entry not filled yet.
const EMPTY: u16 = u16::MAX;

/// A palette of 256 colours and the table that maps a colour to its index.
pub(crate) struct Palette {
    quant: NeuQuant,
    rgb: Vec<u8>,
    table: Vec<AtomicU16>,
}

impl Palette {
    /// Learns the palette from `frames` (RGBA8), a spread of pixels of each.
    pub(crate) fn learn(frames: &[&image::RgbaImage]) -> Palette {
        let total: usize = frames.iter().map(|f| f.as_raw().len() / 4).sum();
        let step = total.div_ceil(TRAINING_PIXELS).max(1);
        let mut samples = Vec::with_capacity(4 * (total / step + frames.len()));
        for frame in frames {
            for px in frame.as_raw().chunks_exact(4).step_by(step) {
                samples.extend_from_slice(&[px[0], px[1], px[2], 255]);
            }
        }
        let quant = NeuQuant::new(SAMPLE_FACTOR, 256, &samples);
        let rgb = quant.color_map_rgb();
        let table = (0..1usize << (3 * KEY_BITS))
            .map(|_| AtomicU16::new(EMPTY))
            .collect();
        Palette { quant, rgb, table }
    }

    /// The palette, 256 RGB triples (the GIF's global colour table).
    pub(crate) fn rgb(&self) -> &[u8] {
        &self.rgb
    }

    /// The palette indices of the pixels of `rows` (RGBA8; alpha is ignored), one row
    /// after the other. A pixel equal to the one before it (the background, flat regions)
    /// reuses its index.
    pub(crate) fn map_rows<'a>(&self, rows: impl Iterator<Item = &'a [u8]>) -> Vec<u8> {
        let mut out = Vec::new();
        // The last colour looked up (RGB in the low 24 bits; none yet: all ones) and its index.
        let mut last = (u32::MAX, 0u8);
        for row in rows {
            out.reserve(row.len() / 4);
            out.extend(row.chunks_exact(4).map(|px| {
                let rgb = u32::from_le_bytes([px[0], px[1], px[2], 0]);
                if rgb != last.0 {
                    last = (rgb, self.lookup([px[0], px[1], px[2]]));
                }
                last.1
            }));
        }
        out
    }

    /// The palette index of one colour, through the table.
    fn lookup(&self, [r, g, b]: [u8; 3]) -> u8 {
        let shift = 8 - KEY_BITS;
        let key = (usize::from(r >> shift) << (2 * KEY_BITS))
            | (usize::from(g >> shift) << KEY_BITS)
            | usize::from(b >> shift);
        let slot = &self.table[key];
        match slot.load(Ordering::Relaxed) {
            EMPTY => {
                // The middle of the key's cell; two threads may both fill it, alike.
                let centre = |c: u8| (c >> shift << shift) | (1 << (shift - 1));
                let index = self.quant.index_of(&[centre(r), centre(g), centre(b), 255]);
                slot.store(index as u16, Ordering::Relaxed);
                index as u8
            }
            index => index as u8,
        }
    }
}
