//! The difference heat map.

use image::{Rgba, RgbaImage};

use super::colormap::magma_rgb8;
use super::{CompareOptions, PixelClass, classify, max_channel_diff};

/// Colour of a coverage mismatch in [`difference_map`] (and of pixels that only one image
/// has, when the sizes differ): cyan, which magma never produces.
pub(crate) const MISMATCH_COLOUR: [u8; 3] = [0, 255, 255];

/// Colour of a masked pixel in [`difference_map`]: mid grey, which magma never produces.
pub(crate) const MASKED_COLOUR: [u8; 3] = [128, 128, 128];

/// Rows of [`SCALE_BAR_GAP_COLOUR`] between the map and its scale bar.
pub(crate) const SCALE_BAR_GAP: u32 = 2;

/// Colour of the gap between the map and the scale bar: white, which magma never produces.
pub(crate) const SCALE_BAR_GAP_COLOUR: [u8; 3] = [255, 255, 255];

/// Height of the scale bar at the bottom of [`difference_map`], in pixels.
pub(crate) const SCALE_BAR_HEIGHT: u32 = 12;

/// A heat map of how `b` differs from `a`, opaque, `width × (height + SCALE_BAR_GAP +
/// SCALE_BAR_HEIGHT)`:
///
/// - each compared pixel (see [`super::compare`]) shows its largest absolute RGB channel
///   difference through the magma colour map, normalised to the largest such difference in
///   the image: magma's darkest entry (near black) is 0, its brightest (pale yellow) is the
///   maximum, which is [`super::Metrics::max_abs_lsb`]; when nothing differs every pixel is
///   the darkest entry;
/// - pixels background in both images are compared too (they are identical, so they show
///   magma's darkest entry);
/// - coverage mismatches are `MISMATCH_COLOUR` (cyan); masked pixels `MASKED_COLOUR`
///   (grey);
/// - below the map, `SCALE_BAR_GAP` white rows, then a `SCALE_BAR_HEIGHT`-pixel strip
///   with the magma gradient from 0 (left) to the maximum (right).
///
/// It never fails: [`super::compare`] reports size and mask errors. When the sizes differ
/// the map takes the larger width and the larger height, and pixels only one image has are
/// shown as coverage mismatches; the mask is indexed in `a`'s layout (`y * a.width() + x`)
/// and ignored unless it has exactly one entry per pixel of `a`.
pub fn difference_map(a: &RgbaImage, b: &RgbaImage, opts: &CompareOptions) -> RgbaImage {
    let width = a.width().max(b.width());
    let height = a.height().max(b.height());
    let a_pixels = a.width() as usize * a.height() as usize;
    let mask = opts.mask.filter(|m| m.len() == a_pixels);

    // Per pixel: its class and, for compared pixels, the difference.
    let cell = |x: u32, y: u32| -> (PixelClass, u8) {
        match (a.get_pixel_checked(x, y), b.get_pixel_checked(x, y)) {
            (Some(pa), Some(pb)) => {
                let index = y as usize * a.width() as usize + x as usize;
                let masked = mask.is_some_and(|m| m[index]);
                let class = classify(pa, pb, masked, opts.background);
                (class, max_channel_diff(pa, pb))
            }
            _ => (PixelClass::Mismatch, 0),
        }
    };
    let shown = |class| matches!(class, PixelClass::Compared | PixelClass::Background);
    let mut max = 0u8;
    for y in 0..height {
        for x in 0..width {
            let (class, d) = cell(x, y);
            if shown(class) {
                max = max.max(d);
            }
        }
    }

    let rgba = |[r, g, b]: [u8; 3]| Rgba([r, g, b, 255]);
    let mut out = RgbaImage::new(width, height + SCALE_BAR_GAP + SCALE_BAR_HEIGHT);
    for y in 0..height {
        for x in 0..width {
            let colour = match cell(x, y) {
                (PixelClass::Masked, _) => MASKED_COLOUR,
                (PixelClass::Mismatch, _) => MISMATCH_COLOUR,
                (_, d) => magma_rgb8(scale(d, max)),
            };
            out.put_pixel(x, y, rgba(colour));
        }
    }
    for y in height..height + SCALE_BAR_GAP {
        for x in 0..width {
            out.put_pixel(x, y, rgba(SCALE_BAR_GAP_COLOUR));
        }
    }
    for x in 0..width {
        let index = if width == 1 {
            255
        } else {
            // Rounded x * 255 / (width - 1): 0 at the left edge, 255 at the right.
            ((u64::from(x) * 255 * 2 + u64::from(width - 1)) / (2 * u64::from(width - 1))) as u8
        };
        for y in height + SCALE_BAR_GAP..out.height() {
            out.put_pixel(x, y, rgba(magma_rgb8(index)));
        }
    }
    out
}

/// The magma index of a difference `d` when `max` maps to 255: rounded `d * 255 / max`.
fn scale(d: u8, max: u8) -> u8 {
    if max == 0 {
        0
    } else {
        ((u32::from(d) * 255 * 2 + u32::from(max)) / (2 * u32::from(max))) as u8
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn img(w: u32, h: u32, px: &[[u8; 3]]) -> RgbaImage {
        RgbaImage::from_fn(w, h, |x, y| {
            let [r, g, b] = px[(y * w + x) as usize];
            Rgba([r, g, b, 255])
        })
    }

    fn rgb(p: &Rgba<u8>) -> [u8; 3] {
        assert_eq!(p[3], 255);
        [p[0], p[1], p[2]]
    }

    #[test]
    fn scale_rounds_and_hits_the_ends() {
        assert_eq!(scale(0, 0), 0);
        assert_eq!(scale(0, 7), 0);
        assert_eq!(scale(7, 7), 255);
        // 1 * 255 / 2 = 127.5 -> 128; 1 * 255 / 3 = 85
        assert_eq!(scale(1, 2), 128);
        assert_eq!(scale(1, 3), 85);
        assert_eq!(scale(255, 255), 255);
    }

    #[test]
    fn normalised_to_the_maximum() {
        // Differences (max channel): 0, 2, 4, 1 -> indices 0, 128 (127.5), 255, 64 (63.75).
        let a = img(
            2,
            2,
            &[[10, 10, 10], [10, 10, 10], [10, 10, 10], [10, 10, 10]],
        );
        let b = img(
            2,
            2,
            &[[10, 10, 10], [12, 9, 10], [10, 10, 14], [11, 10, 10]],
        );
        let map = difference_map(&a, &b, &CompareOptions::default());
        assert_eq!(map.dimensions(), (2, 2 + SCALE_BAR_GAP + SCALE_BAR_HEIGHT));
        assert_eq!(rgb(map.get_pixel(0, 0)), magma_rgb8(0));
        assert_eq!(rgb(map.get_pixel(1, 0)), magma_rgb8(128));
        assert_eq!(rgb(map.get_pixel(0, 1)), magma_rgb8(255));
        assert_eq!(rgb(map.get_pixel(1, 1)), magma_rgb8(64));
        // Brightest = the reported maximum.
        let m = super::super::compare(&a, &b, &CompareOptions::default()).unwrap();
        assert_eq!(m.max_abs_lsb, 4);
    }

    #[test]
    fn mismatches_masks_and_scale_bar() {
        const BG: [u8; 3] = [0, 0, 0];
        // 3x1: a mismatch, a compared pixel differing by 5, a masked one.
        let a = img(3, 1, &[[9, 9, 9], [20, 20, 20], [50, 50, 50]]);
        let b = img(3, 1, &[BG, [25, 20, 20], [250, 50, 50]]);
        let mask = [false, false, true];
        let opts = CompareOptions {
            background: Some(BG),
            mask: Some(&mask),
        };
        let map = difference_map(&a, &b, &opts);
        assert_eq!(map.dimensions(), (3, 1 + 2 + 12));
        assert_eq!(rgb(map.get_pixel(0, 0)), MISMATCH_COLOUR);
        // The masked 200 is not the maximum: the compared 5 is, so it is the brightest.
        assert_eq!(rgb(map.get_pixel(1, 0)), magma_rgb8(255));
        assert_eq!(rgb(map.get_pixel(2, 0)), MASKED_COLOUR);
        for y in 1..3 {
            assert!((0..3).all(|x| rgb(map.get_pixel(x, y)) == SCALE_BAR_GAP_COLOUR));
        }
        for y in 3..15 {
            assert_eq!(rgb(map.get_pixel(0, y)), magma_rgb8(0));
            assert_eq!(rgb(map.get_pixel(1, y)), magma_rgb8(128));
            assert_eq!(rgb(map.get_pixel(2, y)), magma_rgb8(255));
        }
        // The special colours are not magma colours.
        for special in [MISMATCH_COLOUR, MASKED_COLOUR, SCALE_BAR_GAP_COLOUR] {
            assert!((0..=255u8).all(|i| magma_rgb8(i) != special), "{special:?}");
        }
    }

    #[test]
    fn identical_and_mismatched_sizes() {
        let a = img(2, 1, &[[1, 2, 3], [4, 5, 6]]);
        let map = difference_map(&a, &a, &CompareOptions::default());
        assert!((0..2).all(|x| rgb(map.get_pixel(x, 0)) == magma_rgb8(0)));
        // One-pixel-wide bar: the brightest colour.
        let one = img(1, 1, &[[0, 0, 0]]);
        let map = difference_map(&one, &one, &CompareOptions::default());
        assert_eq!(rgb(map.get_pixel(0, 1 + SCALE_BAR_GAP)), magma_rgb8(255));
        // Sizes differ: 2x1 against 1x2 -> a 2x2 canvas where (1,0) and (0,1) exist in
        // one image only.
        let b = img(1, 2, &[[1, 2, 3], [7, 7, 7]]);
        let map = difference_map(&a, &b, &CompareOptions::default());
        assert_eq!(map.dimensions(), (2, 2 + SCALE_BAR_GAP + SCALE_BAR_HEIGHT));
        assert_eq!(rgb(map.get_pixel(0, 0)), magma_rgb8(0));
        assert_eq!(rgb(map.get_pixel(1, 0)), MISMATCH_COLOUR);
        assert_eq!(rgb(map.get_pixel(0, 1)), MISMATCH_COLOUR);
        assert_eq!(rgb(map.get_pixel(1, 1)), MISMATCH_COLOUR);
    }
}
