//! Pixels as 8-bit values, image comparison and coverage.

use glam::DVec3;
use image::{Rgba, RgbaImage};

/// A colour in [0, 1] as the 8-bit value a UNORM8 framebuffer stores (round to nearest).
pub fn to_u8(c: f64) -> u8 {
    (c.clamp(0.0, 1.0) * 255.0).round() as u8
}

/// An RGB colour in [0, 1] as 8-bit values.
pub fn rgb_u8(c: DVec3) -> [u8; 3] {
    [to_u8(c.x), to_u8(c.y), to_u8(c.z)]
}

/// `(r, g, b)` of an image pixel.
pub fn rgb(img: &RgbaImage, x: u32, y: u32) -> [u8; 3] {
    let p = img.get_pixel(x, y).0;
    [p[0], p[1], p[2]]
}

/// Rec. 709 luminance of an 8-bit pixel, in LSB (0..=255).
pub fn luminance(p: &Rgba<u8>) -> f64 {
    0.2126 * f64::from(p[0]) + 0.7152 * f64::from(p[1]) + 0.0722 * f64::from(p[2])
}

/// The largest per-channel difference of two RGB triples.
pub fn channel_diff(a: [u8; 3], b: [u8; 3]) -> u8 {
    (0..3).map(|k| a[k].abs_diff(b[k])).max().unwrap_or(0)
}

fn pixel_diff(a: &Rgba<u8>, b: &Rgba<u8>) -> u8 {
    channel_diff([a[0], a[1], a[2]], [b[0], b[1], b[2]])
}

fn same_size(a: &RgbaImage, b: &RgbaImage) {
    assert_eq!(
        a.dimensions(),
        b.dimensions(),
        "images of different sizes cannot be compared"
    );
}

/// The largest per-channel (RGB) difference over all pixels.
pub fn max_abs_diff(a: &RgbaImage, b: &RgbaImage) -> u8 {
    same_size(a, b);
    a.pixels()
        .zip(b.pixels())
        .map(|(p, q)| pixel_diff(p, q))
        .max()
        .unwrap_or(0)
}

/// How many pixels differ by more than `lsb` in some RGB channel.
pub fn count_over(a: &RgbaImage, b: &RgbaImage, lsb: u8) -> usize {
    same_size(a, b);
    a.pixels()
        .zip(b.pixels())
        .filter(|(p, q)| pixel_diff(p, q) > lsb)
        .count()
}

/// The difference, amplified so that a 1-LSB difference is visible: each channel is
/// `min(255, 32 * |a - b|)`, and any differing pixel is at least 64 in every channel.
pub fn difference_image(a: &RgbaImage, b: &RgbaImage) -> RgbaImage {
    same_size(a, b);
    RgbaImage::from_fn(a.width(), a.height(), |x, y| {
        let (p, q) = (a.get_pixel(x, y), b.get_pixel(x, y));
        let floor = if pixel_diff(p, q) > 0 { 64 } else { 0 };
        let ch = |k: usize| (u32::from(p[k].abs_diff(q[k])) * 32).clamp(floor, 255) as u8;
        Rgba([ch(0), ch(1), ch(2), 255])
    })
}

/// Which pixels are not the background colour `bg`.
pub fn coverage(img: &RgbaImage, bg: [u8; 3]) -> Vec<bool> {
    img.pixels().map(|p| [p[0], p[1], p[2]] != bg).collect()
}

/// An image where `mask` is white and the rest black (for failure images).
pub fn mask_image(width: u32, height: u32, mask: &[bool]) -> RgbaImage {
    RgbaImage::from_fn(width, height, |x, y| {
        let v = if mask[(y * width + x) as usize] {
            255
        } else {
            0
        };
        Rgba([v, v, v, 255])
    })
}
