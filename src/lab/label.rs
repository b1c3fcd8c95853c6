//! Text on pictures without a font file: a 5x8 bitmap font (7 rows and a descender) of the letters the labels use
//! (`grid`'s row and column names), drawn at an integer scale. The same bytes on every
//! machine, where a system font would differ.

use image::{Rgba, RgbaImage};

/// Glyph width and height in font pixels; one column of space follows each glyph.
const GLYPH: (u32, u32) = (5, 8);

/// The glyph of `c`, eight rows of five bits (the last one below the baseline) (the high bit on the left); `None` for a
/// character the font lacks.
fn glyph(c: char) -> Option<[u8; 8]> {
    Some(match c {
        ' ' => [0, 0, 0, 0, 0, 0, 0, 0],
        '-' => [0, 0, 0, 0b11111, 0, 0, 0, 0],
        'B' => [
            0b11110, 0b10001, 0b10001, 0b11110, 0b10001, 0b10001, 0b11110, 0,
        ],
        'G' => [
            0b01110, 0b10001, 0b10000, 0b10111, 0b10001, 0b10001, 0b01111, 0,
        ],
        'P' => [
            0b11110, 0b10001, 0b10001, 0b11110, 0b10000, 0b10000, 0b10000, 0,
        ],
        'a' => [0, 0, 0b01110, 0b00001, 0b01111, 0b10001, 0b01111, 0],
        'c' => [0, 0, 0b01110, 0b10000, 0b10000, 0b10001, 0b01110, 0],
        'd' => [
            0b00001, 0b00001, 0b01101, 0b10011, 0b10001, 0b10001, 0b01111, 0,
        ],
        'e' => [0, 0, 0b01110, 0b10001, 0b11111, 0b10000, 0b01110, 0],
        'f' => [
            0b00110, 0b01001, 0b01000, 0b11100, 0b01000, 0b01000, 0b01000, 0,
        ],
        'g' => [0, 0, 0b01111, 0b10001, 0b10001, 0b01111, 0b00001, 0b01110],
        'h' => [
            0b10000, 0b10000, 0b10110, 0b11001, 0b10001, 0b10001, 0b10001, 0,
        ],
        'i' => [0b00100, 0, 0b01100, 0b00100, 0b00100, 0b00100, 0b01110, 0],
        'l' => [
            0b01100, 0b00100, 0b00100, 0b00100, 0b00100, 0b00100, 0b01110, 0,
        ],
        'n' => [0, 0, 0b10110, 0b11001, 0b10001, 0b10001, 0b10001, 0],
        'o' => [0, 0, 0b01110, 0b10001, 0b10001, 0b10001, 0b01110, 0],
        'r' => [0, 0, 0b10110, 0b11001, 0b10000, 0b10000, 0b10000, 0],
        's' => [0, 0, 0b01111, 0b10000, 0b01110, 0b00001, 0b11110, 0],
        't' => [
            0b01000, 0b01000, 0b11100, 0b01000, 0b01000, 0b01001, 0b00110, 0,
        ],
        'u' => [0, 0, 0b10001, 0b10001, 0b10001, 0b10011, 0b01101, 0],
        _ => return None,
    })
}

/// The size `text` takes at `scale`, in pixels.
pub(crate) fn size(text: &str, scale: u32) -> (u32, u32) {
    let n = text.chars().count() as u32;
    let w = if n == 0 { 0 } else { n * (GLYPH.0 + 1) - 1 };
    (w * scale, GLYPH.1 * scale)
}

/// Draws `text` with its top-left corner at (`x`, `y`), each font pixel a `scale` x `scale`
/// square of `color`; what falls outside the image is clipped. Panics on a character the
/// font lacks (the labels are the program's own).
pub(crate) fn draw(
    image: &mut RgbaImage,
    text: &str,
    (x, y): (u32, u32),
    scale: u32,
    color: Rgba<u8>,
) {
    for (i, c) in text.chars().enumerate() {
        let rows = glyph(c).unwrap_or_else(|| panic!("the label font has no {c:?}"));
        let gx = x + i as u32 * (GLYPH.0 + 1) * scale;
        for (row, bits) in rows.iter().enumerate() {
            for col in 0..GLYPH.0 {
                if bits & (1 << (GLYPH.0 - 1 - col)) == 0 {
                    continue;
                }
                for dy in 0..scale {
                    for dx in 0..scale {
                        let (px, py) = (gx + col * scale + dx, y + row as u32 * scale + dy);
                        if px < image.width() && py < image.height() {
                            image.put_pixel(px, py, color);
                        }
                    }
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_grid_label_can_be_drawn() {
        for text in [
            "flat shading",
            "Gouraud shading",
            "Phong shading",
            "Phong",
            "Blinn-Phong",
            "reflection",
        ] {
            assert!(text.chars().all(|c| glyph(c).is_some()), "{text}");
        }
    }

    #[test]
    fn a_glyph_is_drawn_at_its_place_and_scale() {
        let mut image = RgbaImage::new(20, 20);
        let white = Rgba([255; 4]);
        draw(&mut image, "-", (2, 3), 2, white);
        // The dash is font row 3, columns 0..5: pixels y = 3 + 6..8, x = 2..12.
        for (x, y, p) in image.enumerate_pixels() {
            let on = (2..12).contains(&x) && (9..11).contains(&y);
            assert_eq!(p.0[0] == 255, on, "({x}, {y})");
        }
        assert_eq!(size("ab", 2), (22, 16));
    }
}
