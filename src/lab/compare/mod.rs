//! Image metrics and difference maps: how far a render is from a reference image.
//!
//! [`compare`] sorts every pixel of two same-sized images into one of four kinds:
//!
//! - **masked**: excluded by [`CompareOptions::mask`] (e.g. silhouette pixels, where a
//!   one-pixel shift of an edge is expected); counted in [`Metrics::masked_pixels`] only;
//! - **compared**: covered in both images (not equal to [`CompareOptions::background`]);
//!   the shading metrics (max, RMSE, PSNR, shares, FLIP mean) are computed over these only;
//! - **coverage mismatch**: covered in one image and background in the other; counted in
//!   [`Metrics::coverage_mismatches`], apart from the shading metrics;
//! - **background** in both: not counted anywhere.
//!
//! Only the RGB channels are compared; alpha is ignored everywhere in this module.
//!
//! [`difference_map`] draws the same classification as a heat map, and [`flip`] holds the
//! FLIP metric (NVIDIA's reference implementation, through the `nv-flip` crate).

pub(crate) mod colormap;
pub(crate) mod flip;
mod heatmap;

pub(crate) use flip::flip_map;
#[cfg(test)]
pub(crate) use flip::flip_mean;
pub use heatmap::difference_map;

use std::fmt::Write as _;

use image::{Rgba, RgbaImage};

use crate::error::{Error, Result};

/// How [`compare`] and [`difference_map`] decide which pixels to compare.
#[derive(Debug, Clone, Copy, Default)]
pub struct CompareOptions<'a> {
    /// The clear colour: a pixel whose RGB equals it is "not covered" (alpha is ignored).
    /// When `None`, every pixel counts as covered.
    pub background: Option<[u8; 3]>,
    /// Pixels to exclude, row-major (`y * width + x`), `true` = excluded; its length must be
    /// the images' pixel count. Excluded pixels are counted in [`Metrics::masked_pixels`]
    /// and take part in nothing else (neither shading metrics nor coverage mismatches).
    pub mask: Option<&'a [bool]>,
}

/// The difference between two images; see [`compare`] and [`CompareOptions`] for which
/// pixels each number covers. Differences are in 8-bit units ("LSB": one step of an 8-bit channel).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Metrics {
    /// The largest absolute difference over compared pixels and their R, G, B channels.
    pub max_abs_lsb: u8,
    /// Root mean square difference over compared pixels' R, G, B channels:
    /// `sqrt(sum(d²) / (3 · compared_pixels))`; 0 when nothing is compared.
    pub rmse_lsb: f64,
    /// Peak signal-to-noise ratio, `20 · log10(255 / rmse_lsb)`, in dB; infinite when
    /// `rmse_lsb` is 0 (identical compared pixels, or none).
    pub psnr_db: f64,
    /// Fraction of compared pixels with any channel differing by more than 1; 0 when
    /// nothing is compared.
    pub share_over_1_lsb: f64,
    /// Fraction of compared pixels with any channel differing by more than 2.
    pub share_over_2_lsb: f64,
    /// Pixels covered in one image and background in the other (masked pixels excluded).
    pub coverage_mismatches: usize,
    /// Pixels covered in both images and not masked: the pixels the shading metrics cover.
    pub compared_pixels: usize,
    /// Pixels excluded by the mask.
    pub masked_pixels: usize,
    /// Mean LDR-FLIP error over the compared pixels, in `[0, 1]`. The FLIP map itself is
    /// computed over the whole images (its filters see the neighbours); only its average is
    /// restricted, so with no background and no mask this is the FLIP mean of the images.
    /// 0 when nothing is compared.
    pub flip_mean: f64,
}

/// What a pixel is, for [`compare`] and [`difference_map`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum PixelClass {
    Masked,
    Compared,
    Mismatch,
    Background,
}

/// Sorts a pixel pair into its [`PixelClass`].
pub(crate) fn classify(
    a: &Rgba<u8>,
    b: &Rgba<u8>,
    masked: bool,
    background: Option<[u8; 3]>,
) -> PixelClass {
    if masked {
        return PixelClass::Masked;
    }
    let covered = |p: &Rgba<u8>| background.is_none_or(|bg| [p[0], p[1], p[2]] != bg);
    match (covered(a), covered(b)) {
        (true, true) => PixelClass::Compared,
        (false, false) => PixelClass::Background,
        _ => PixelClass::Mismatch,
    }
}

/// The largest absolute RGB channel difference of two pixels.
pub(crate) fn max_channel_diff(a: &Rgba<u8>, b: &Rgba<u8>) -> u8 {
    (0..3).map(|c| a[c].abs_diff(b[c])).max().unwrap_or(0)
}

/// Fails unless `a` and `b` have the same size.
pub(crate) fn check_sizes(a: &RgbaImage, b: &RgbaImage) -> Result<()> {
    if a.dimensions() != b.dimensions() {
        return Err(Error::invalid(
            "image size",
            format!(
                "cannot compare a {}x{} image with a {}x{} one",
                a.width(),
                a.height(),
                b.width(),
                b.height()
            ),
        ));
    }
    Ok(())
}

/// Fails unless `mask` (when given) has one entry per pixel of `image`.
fn check_mask(image: &RgbaImage, mask: Option<&[bool]>) -> Result<()> {
    let pixels = image.width() as usize * image.height() as usize;
    match mask {
        Some(mask) if mask.len() != pixels => Err(Error::invalid(
            "mask",
            format!(
                "has {} entries for a {}x{} image ({pixels} pixels)",
                mask.len(),
                image.width(),
                image.height()
            ),
        )),
        _ => Ok(()),
    }
}

/// Measures how far `b` is from `a` (`a` is the reference for FLIP).
///
/// Fails when the sizes differ or the mask's length is not the pixel count.
pub fn compare(a: &RgbaImage, b: &RgbaImage, opts: &CompareOptions) -> Result<Metrics> {
    let (mut metrics, classes) = compare_pixels(a, b, opts)?;
    if metrics.compared_pixels > 0 {
        let map = flip_map(a, b)?;
        metrics.flip_mean = flip::mean(
            map.iter()
                .zip(&classes)
                .filter(|(_, class)| **class == PixelClass::Compared)
                .map(|(&e, _)| e),
        );
    }
    Ok(metrics)
}

/// [`compare`] without FLIP (`flip_mean` is 0), and each pixel's class: the per-pixel
/// metrics alone, for a caller that compares many images and reads the RMSE only (FLIP's
/// filters cost more than the rest together).
pub(crate) fn compare_pixels(
    a: &RgbaImage,
    b: &RgbaImage,
    opts: &CompareOptions,
) -> Result<(Metrics, Vec<PixelClass>)> {
    check_sizes(a, b)?;
    check_mask(a, opts.mask)?;
    let mut classes = Vec::with_capacity(a.width() as usize * a.height() as usize);
    let (mut sum_sq, mut max, mut over_1, mut over_2) = (0u64, 0u8, 0usize, 0usize);
    let (mut compared, mut mismatches, mut masked) = (0usize, 0usize, 0usize);
    for (i, (pa, pb)) in a.pixels().zip(b.pixels()).enumerate() {
        let is_masked = opts.mask.is_some_and(|m| m[i]);
        let class = classify(pa, pb, is_masked, opts.background);
        classes.push(class);
        match class {
            PixelClass::Masked => masked += 1,
            PixelClass::Mismatch => mismatches += 1,
            PixelClass::Background => {}
            PixelClass::Compared => {
                compared += 1;
                for c in 0..3 {
                    let d = pa[c].abs_diff(pb[c]);
                    sum_sq += u64::from(d) * u64::from(d);
                }
                let d = max_channel_diff(pa, pb);
                max = max.max(d);
                over_1 += usize::from(d > 1);
                over_2 += usize::from(d > 2);
            }
        }
    }
    let share = |count: usize| {
        if compared == 0 {
            0.0
        } else {
            count as f64 / compared as f64
        }
    };
    let rmse = if compared == 0 {
        0.0
    } else {
        (sum_sq as f64 / (3 * compared) as f64).sqrt()
    };
    let psnr = if rmse == 0.0 {
        f64::INFINITY
    } else {
        20.0 * (255.0 / rmse).log10()
    };
    let metrics = Metrics {
        max_abs_lsb: max,
        rmse_lsb: rmse,
        psnr_db: psnr,
        share_over_1_lsb: share(over_1),
        share_over_2_lsb: share(over_2),
        coverage_mismatches: mismatches,
        compared_pixels: compared,
        masked_pixels: masked,
        flip_mean: 0.0,
    };
    Ok((metrics, classes))
}

/// A JSON number for `v`, or `null` when it is not finite (JSON has no infinity or NaN).
fn json_number(v: f64) -> String {
    if v.is_finite() {
        // Rust's shortest round-trip form never uses an exponent: valid JSON as it is.
        format!("{v}")
    } else {
        "null".to_owned()
    }
}

impl Metrics {
    /// The metrics as an aligned plain-text table, one `name value` per line (the names are
    /// the field names, as in [`Metrics::to_json`]); an infinite PSNR reads `inf`.
    pub fn to_table(&self) -> String {
        let psnr = if self.psnr_db.is_finite() {
            format!("{:.2}", self.psnr_db)
        } else {
            "inf".to_owned()
        };
        let rows = [
            ("compared_pixels", self.compared_pixels.to_string()),
            ("masked_pixels", self.masked_pixels.to_string()),
            ("coverage_mismatches", self.coverage_mismatches.to_string()),
            ("max_abs_lsb", self.max_abs_lsb.to_string()),
            ("rmse_lsb", format!("{:.4}", self.rmse_lsb)),
            ("psnr_db", psnr),
            ("share_over_1_lsb", format!("{:.6}", self.share_over_1_lsb)),
            ("share_over_2_lsb", format!("{:.6}", self.share_over_2_lsb)),
            ("flip_mean", format!("{:.6}", self.flip_mean)),
        ];
        let name_width = rows.iter().map(|(n, _)| n.len()).max().unwrap_or(0);
        let value_width = rows.iter().map(|(_, v)| v.len()).max().unwrap_or(0);
        let mut out = String::new();
        for (name, value) in rows {
            // Writing to a String cannot fail.
            let _ = writeln!(out, "{name:<name_width$}  {value:>value_width$}");
        }
        out
    }

    /// The metrics as one JSON object on one line, keys as the field names, in field order.
    /// Non-finite numbers (an infinite PSNR for identical images) are written as `null`,
    /// as `serde_json` does with the `Serialize` impl.
    pub fn to_json(&self) -> String {
        format!(
            concat!(
                "{{\"max_abs_lsb\":{},\"rmse_lsb\":{},\"psnr_db\":{},",
                "\"share_over_1_lsb\":{},\"share_over_2_lsb\":{},",
                "\"coverage_mismatches\":{},\"compared_pixels\":{},",
                "\"masked_pixels\":{},\"flip_mean\":{}}}"
            ),
            self.max_abs_lsb,
            json_number(self.rmse_lsb),
            json_number(self.psnr_db),
            json_number(self.share_over_1_lsb),
            json_number(self.share_over_2_lsb),
            self.coverage_mismatches,
            self.compared_pixels,
            self.masked_pixels,
            json_number(self.flip_mean),
        )
    }

    /// Whether the shading error is within the given limits: `rmse_lsb <= max_rmse` and
    /// `max_abs_lsb <= max_lsb`, each checked only when given (no limits: always true).
    /// Coverage mismatches and FLIP are not judged here; check them apart.
    pub fn within(&self, max_rmse: Option<f64>, max_lsb: Option<u8>) -> bool {
        max_rmse.is_none_or(|limit| self.rmse_lsb <= limit)
            && max_lsb.is_none_or(|limit| self.max_abs_lsb <= limit)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 2x2 image from four RGB pixels, row-major, opaque.
    fn img2x2(px: [[u8; 3]; 4]) -> RgbaImage {
        RgbaImage::from_fn(2, 2, |x, y| {
            let [r, g, b] = px[(y * 2 + x) as usize];
            Rgba([r, g, b, 255])
        })
    }

    fn close(got: f64, want: f64) -> bool {
        (got - want).abs() <= 1e-9 * want.abs().max(1.0)
    }

    #[test]
    fn hand_computed_2x2() {
        let a = img2x2([[10, 20, 30], [100, 100, 100], [0, 0, 0], [255, 255, 255]]);
        // Channel differences per pixel:
        //   p0: (1, 0, 0)  max 1        squares 1
        //   p1: (0, 2, 0)  max 2        squares 4
        //   p2: (3, 0, 4)  max 4        squares 9 + 16 = 25
        //   p3: (0, 0, 0)  max 0        squares 0
        let b = img2x2([[11, 20, 30], [100, 102, 100], [3, 0, 4], [255, 255, 255]]);
        let m = compare(&a, &b, &CompareOptions::default()).unwrap();
        assert_eq!(m.compared_pixels, 4);
        assert_eq!(m.masked_pixels, 0);
        assert_eq!(m.coverage_mismatches, 0);
        assert_eq!(m.max_abs_lsb, 4);
        // rmse = sqrt((1 + 4 + 25 + 0) / 12) = sqrt(2.5) = 1.5811388300841898
        assert!(close(m.rmse_lsb, 2.5f64.sqrt()), "{}", m.rmse_lsb);
        assert!(close(m.rmse_lsb, 1.581_138_830_084_189_8));
        // psnr = 20 log10(255 / sqrt(2.5)) = 20 log10(161.2762) = 20 * 2.207570 = 44.1514
        assert!(close(m.psnr_db, 20.0 * (255.0 / 2.5f64.sqrt()).log10()));
        assert!((m.psnr_db - 44.151_4).abs() < 1e-4, "{}", m.psnr_db);
        // > 1: p1 (2) and p2 (4) -> 2/4; > 2: p2 only -> 1/4.
        assert_eq!(m.share_over_1_lsb, 0.5);
        assert_eq!(m.share_over_2_lsb, 0.25);
        assert!(m.flip_mean > 0.0 && m.flip_mean < 1.0, "{}", m.flip_mean);
        // With neither background nor mask the FLIP mean is the whole images'.
        assert!(close(m.flip_mean, flip_mean(&a, &b).unwrap()));
        // FLIP is computed with `a` as the reference.
        assert!(m.within(Some(1.6), Some(4)));
        assert!(!m.within(Some(1.5), None));
        assert!(!m.within(None, Some(3)));
        assert!(m.within(None, None));
    }

    #[test]
    fn identical_images() {
        let a = img2x2([[1, 2, 3], [4, 5, 6], [7, 8, 9], [10, 11, 12]]);
        let m = compare(&a, &a, &CompareOptions::default()).unwrap();
        assert_eq!(m.max_abs_lsb, 0);
        assert_eq!(m.rmse_lsb, 0.0);
        assert_eq!(m.psnr_db, f64::INFINITY);
        assert_eq!(m.share_over_1_lsb, 0.0);
        assert_eq!(m.share_over_2_lsb, 0.0);
        assert_eq!(m.flip_mean, 0.0);
        assert_eq!(m.compared_pixels, 4);
        assert!(m.within(Some(0.0), Some(0)));
    }

    #[test]
    fn alpha_is_ignored() {
        let a = img2x2([[1, 2, 3], [4, 5, 6], [7, 8, 9], [10, 11, 12]]);
        let mut b = a.clone();
        b.get_pixel_mut(1, 1)[3] = 0;
        let m = compare(&a, &b, &CompareOptions::default()).unwrap();
        assert_eq!(m.max_abs_lsb, 0);
        assert_eq!(m.rmse_lsb, 0.0);
    }

    #[test]
    fn coverage_with_background() {
        const BG: [u8; 3] = [0, 0, 0];
        // p0: covered in both, differs by (6, 0, 0)
        // p1: covered in a only          -> mismatch
        // p2: background in both         -> not counted
        // p3: covered in b only          -> mismatch
        let a = img2x2([[50, 50, 50], [200, 10, 10], BG, BG]);
        let b = img2x2([[56, 50, 50], BG, BG, [0, 0, 1]]);
        let opts = CompareOptions {
            background: Some(BG),
            mask: None,
        };
        let m = compare(&a, &b, &opts).unwrap();
        assert_eq!(m.compared_pixels, 1);
        assert_eq!(m.coverage_mismatches, 2);
        assert_eq!(m.masked_pixels, 0);
        // Shading errors only over p0: max 6, rmse = sqrt(36 / 3) = sqrt(12) = 3.4641016
        assert_eq!(m.max_abs_lsb, 6);
        assert!(close(m.rmse_lsb, 12f64.sqrt()));
        assert_eq!(m.share_over_1_lsb, 1.0);
        assert_eq!(m.share_over_2_lsb, 1.0);
        // The FLIP mean is that of p0 alone in the full-image FLIP map.
        let map = flip_map(&a, &b).unwrap();
        assert!(close(m.flip_mean, f64::from(map[0])));

        // Without a background every pixel is covered: four compared pixels, and p1's
        // 200 - 0 = 200 dominates.
        let m = compare(&a, &b, &CompareOptions::default()).unwrap();
        assert_eq!(m.compared_pixels, 4);
        assert_eq!(m.coverage_mismatches, 0);
        assert_eq!(m.max_abs_lsb, 200);
        // squares: 36 + (200² + 10² + 10²) + 0 + 1 = 36 + 40200 + 1 = 40237; / 12
        assert!(close(m.rmse_lsb, (40_237.0f64 / 12.0).sqrt()));
        // > 1: p0 (6), p1 (200); p3 differs by 1 only -> 2/4 and 2/4.
        assert_eq!(m.share_over_1_lsb, 0.5);
        assert_eq!(m.share_over_2_lsb, 0.5);
    }

    #[test]
    fn masking() {
        const BG: [u8; 3] = [0, 0, 0];
        let a = img2x2([[50, 50, 50], [200, 10, 10], [9, 9, 9], BG]);
        // p0 differs by 2, p1 is a coverage mismatch, p2 differs by 100, p3 background.
        let b = img2x2([[52, 50, 50], BG, [109, 9, 9], BG]);
        // Mask p1 (the mismatch) and p2 (the big difference).
        let mask = [false, true, true, false];
        let opts = CompareOptions {
            background: Some(BG),
            mask: Some(&mask),
        };
        let m = compare(&a, &b, &opts).unwrap();
        assert_eq!(m.masked_pixels, 2);
        assert_eq!(m.coverage_mismatches, 0);
        assert_eq!(m.compared_pixels, 1);
        assert_eq!(m.max_abs_lsb, 2);
        // sqrt(4 / 3) = 1.1547005
        assert!(close(m.rmse_lsb, (4.0f64 / 3.0).sqrt()));
        assert_eq!(m.share_over_1_lsb, 1.0);
        assert_eq!(m.share_over_2_lsb, 0.0);

        // Masking everything leaves nothing to compare.
        let all = [true; 4];
        let opts = CompareOptions {
            background: Some(BG),
            mask: Some(&all),
        };
        let m = compare(&a, &b, &opts).unwrap();
        assert_eq!(m.masked_pixels, 4);
        assert_eq!(m.compared_pixels, 0);
        assert_eq!(m.rmse_lsb, 0.0);
        assert_eq!(m.psnr_db, f64::INFINITY);
        assert_eq!(m.share_over_1_lsb, 0.0);
        assert_eq!(m.flip_mean, 0.0);
    }

    #[test]
    fn errors() {
        let a = RgbaImage::new(2, 2);
        let b = RgbaImage::new(2, 3);
        let err = compare(&a, &b, &CompareOptions::default()).unwrap_err();
        assert!(err.to_string().contains("2x2"), "{err}");
        let short = [false; 3];
        let opts = CompareOptions {
            background: None,
            mask: Some(&short),
        };
        let err = compare(&a, &a, &opts).unwrap_err();
        assert!(err.to_string().starts_with("mask:"), "{err}");
    }

    #[test]
    fn empty_images() {
        let e = RgbaImage::new(0, 0);
        let m = compare(&e, &e, &CompareOptions::default()).unwrap();
        assert_eq!(m.compared_pixels, 0);
        assert_eq!(m.flip_mean, 0.0);
    }

    fn sample() -> Metrics {
        Metrics {
            max_abs_lsb: 4,
            rmse_lsb: 1.5,
            psnr_db: 44.6,
            share_over_1_lsb: 0.5,
            share_over_2_lsb: 0.25,
            coverage_mismatches: 3,
            compared_pixels: 1000,
            masked_pixels: 12,
            flip_mean: 0.0125,
        }
    }

    #[test]
    fn json() {
        assert_eq!(
            sample().to_json(),
            concat!(
                r#"{"max_abs_lsb":4,"rmse_lsb":1.5,"psnr_db":44.6,"share_over_1_lsb":0.5,"#,
                r#""share_over_2_lsb":0.25,"coverage_mismatches":3,"compared_pixels":1000,"#,
                r#""masked_pixels":12,"flip_mean":0.0125}"#
            )
        );
        let identical = Metrics {
            rmse_lsb: 0.0,
            psnr_db: f64::INFINITY,
            ..sample()
        };
        let json = identical.to_json();
        assert!(json.contains(r#""rmse_lsb":0,"psnr_db":null,"#), "{json}");
        let nan = Metrics {
            flip_mean: f64::NAN,
            ..sample()
        };
        assert!(nan.to_json().ends_with(r#""flip_mean":null}"#));
        let tiny = Metrics {
            flip_mean: 1e-7,
            ..sample()
        };
        assert!(tiny.to_json().ends_with(r#""flip_mean":0.0000001}"#));
    }

    #[test]
    fn table() {
        let table = sample().to_table();
        let lines: Vec<&str> = table.lines().collect();
        assert_eq!(lines.len(), 9);
        assert_eq!(lines[0], "compared_pixels          1000");
        assert_eq!(lines[3], "max_abs_lsb                 4");
        assert_eq!(lines[4], "rmse_lsb               1.5000");
        assert_eq!(lines[5], "psnr_db                 44.60");
        assert_eq!(lines[8], "flip_mean            0.012500");
        // Aligned: every line the same length, values right-aligned.
        assert!(lines.iter().all(|l| l.len() == lines[0].len()), "{table}");
        let inf = Metrics {
            psnr_db: f64::INFINITY,
            ..sample()
        };
        assert!(inf.to_table().contains("psnr_db                   inf\n"));
    }
}
