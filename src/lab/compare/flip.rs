//! LDR-FLIP (Andersson et al. 2020, "FLIP: A Difference Evaluator for Alternating Images"),
//! through the `nv-flip` crate, which builds NVIDIA's C++ reference implementation.
//!
//! Both images are read as sRGB with 8 bits per channel; alpha is ignored. The observer is
//! the paper's default: 0.7 m from a 0.7 m wide monitor 3840 pixels across, which gives
//! [`pixels_per_degree`] ≈ 67.02 (the value NVIDIA's `flip-evaluator` uses by default;
//! `nv_flip::DEFAULT_PIXELS_PER_DEGREE` rounds it to 67.0).

use image::RgbaImage;

#[cfg(test)]
use super::colormap::magma_at;
use crate::error::{Error, Result};

/// Pixels per degree of visual angle for the paper's default observer: 0.7 m from a
/// monitor 0.7 m wide and 3840 pixels across (≈ 67.02).
pub(crate) fn pixels_per_degree() -> f32 {
    nv_flip::pixels_per_degree(0.7, 3840.0, 0.7)
}

/// The per-pixel LDR-FLIP error of `test` against `reference`, row-major, each in `[0, 1]`
/// (0: no perceived difference), at the default [`pixels_per_degree`].
///
/// Fails when the sizes differ. Empty images give an empty map.
pub(crate) fn flip_map(reference: &RgbaImage, test: &RgbaImage) -> Result<Vec<f32>> {
    flip_map_with_ppd(reference, test, pixels_per_degree())
}

/// [`flip_map`] for an observer at `ppd` pixels per degree (finite and positive).
pub(crate) fn flip_map_with_ppd(
    reference: &RgbaImage,
    test: &RgbaImage,
    ppd: f32,
) -> Result<Vec<f32>> {
    super::check_sizes(reference, test)?;
    if !(ppd.is_finite() && ppd > 0.0) {
        return Err(Error::invalid(
            "pixels per degree",
            format!("must be finite and positive, not {ppd}"),
        ));
    }
    let (width, height) = reference.dimensions();
    if width == 0 || height == 0 {
        return Ok(Vec::new());
    }
    let to_flip = |image: &RgbaImage| {
        let rgb: Vec<u8> = image.pixels().flat_map(|p| [p[0], p[1], p[2]]).collect();
        nv_flip::FlipImageRgb8::with_data(width, height, &rgb)
    };
    let map = nv_flip::flip(to_flip(reference), to_flip(test), ppd);
    Ok(map.to_vec())
}

/// The mean LDR-FLIP error of `test` against `reference` over all pixels, in `[0, 1]`: the
/// single number the FLIP authors recommend reporting.
///
/// Fails when the sizes differ or the images have no pixels.
#[cfg(test)]
pub(crate) fn flip_mean(reference: &RgbaImage, test: &RgbaImage) -> Result<f64> {
    let map = flip_map(reference, test)?;
    if map.is_empty() {
        return Err(Error::invalid("FLIP", "the images have no pixels"));
    }
    Ok(mean(map.iter().copied()))
}

/// The mean of `values` in f64 (0 when there are none).
pub(super) fn mean(values: impl Iterator<Item = f32>) -> f64 {
    let (sum, n) = values.fold((0.0f64, 0usize), |(s, n), v| (s + f64::from(v), n + 1));
    if n == 0 { 0.0 } else { sum / n as f64 }
}

/// The FLIP error map of `test` against `reference` as a picture: each pixel's error in
/// `[0, 1]` through the magma colour map (black-purple for 0, pale yellow for 1), opaque,
/// the size of the inputs. This is the visualisation NVIDIA's tools write.
#[cfg(test)]
pub(crate) fn flip_image(reference: &RgbaImage, test: &RgbaImage) -> Result<RgbaImage> {
    let map = flip_map(reference, test)?;
    let (width, height) = reference.dimensions();
    let mut out = RgbaImage::new(width, height);
    for (pixel, &e) in out.pixels_mut().zip(&map) {
        let [r, g, b] = magma_at(f64::from(e));
        *pixel = image::Rgba([r, g, b, 255]);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use image::Rgba;

    fn image(w: u32, h: u32, f: impl Fn(u32, u32) -> [u8; 3]) -> RgbaImage {
        RgbaImage::from_fn(w, h, |x, y| {
            let [r, g, b] = f(x, y);
            Rgba([r, g, b, 255])
        })
    }

    // The reference numbers below come from NVIDIA's Python package `flip-evaluator` 1.7
    // (PyPI), `flip_evaluator.evaluate(ref / 255, test / 255, "LDR", applyMagma=False)` with
    // its default parameters (ppd = 67.0206), on the same synthetic images built with numpy
    // (HxWx3 uint8 divided by 255 as float32). "mean" is the mean it returns; "map" entries
    // are its error map at [row, column]. The whole maps of these pairs (not only the entries
    // checked here) agree with nv-flip's to f32 precision (largest difference below 1e-10);
    // its means differ from ours by about 1e-7 because it sums in f32 and we in f64, hence
    // the tolerance of 1e-6.

    fn assert_close(what: &str, got: f64, want: f64, tolerance: f64) {
        assert!(
            (got - want).abs() <= tolerance,
            "{what}: got {got}, want {want} (± {tolerance})"
        );
    }

    #[test]
    fn default_ppd_is_the_papers_observer() {
        // 0.7 * 3840 / 0.7 * pi / 180 = 67.0206; flip-evaluator 1.7 reports 67.02064514160156.
        assert_close(
            "ppd",
            f64::from(pixels_per_degree()),
            67.020_645_141_601_56,
            1e-6,
        );
    }

    #[test]
    fn identical_images_give_zero() {
        let a = image(8, 8, |x, y| [(x * 30) as u8, (y * 30) as u8, 100]);
        let map = flip_map(&a, &a).unwrap();
        assert_eq!(map.len(), 64);
        assert!(map.iter().all(|&e| e == 0.0), "{map:?}");
        assert_eq!(flip_mean(&a, &a).unwrap(), 0.0);
    }

    #[test]
    fn black_against_white() {
        // flip-evaluator 1.7: 8x8 black vs 8x8 white, mean 0.9673882126808167, every map
        // entry 0.9673883318901062 (not 1: the Hunt-adjusted HyAB distance of black and
        // white, 100 + hunt term, falls just short of the maximum distance, and a flat image
        // has no features). The same in either order.
        let black = image(8, 8, |_, _| [0, 0, 0]);
        let white = image(8, 8, |_, _| [255, 255, 255]);
        for (r, t) in [(&black, &white), (&white, &black)] {
            let map = flip_map(r, t).unwrap();
            for &e in &map {
                assert_close("map", f64::from(e), 0.967_388_331_890_106_2, 1e-6);
            }
            assert_close(
                "mean",
                flip_mean(r, t).unwrap(),
                0.967_388_212_680_816_7,
                1e-6,
            );
        }
    }

    #[test]
    fn gradient_perturbed_matches_reference() {
        // flip-evaluator 1.7: mean 0.2761470675468445, map[0,0] 0.035182952880859375,
        // map[8,8] 0.31506407260894775, max 0.4850273132324219.
        let r = image(16, 16, |x, y| [(x * 16) as u8, (y * 16) as u8, 128]);
        let t = image(16, 16, |x, y| {
            [
                (x * 16 + ((x + y) % 3) * 5).min(255) as u8,
                (y * 16) as u8,
                (128 - x * 4) as u8,
            ]
        });
        let map = flip_map(&r, &t).unwrap();
        assert_close("mean", flip_mean(&r, &t).unwrap(), 0.276_147_067_5, 1e-6);
        assert_close("map[0,0]", f64::from(map[0]), 0.035_182_952_9, 1e-6);
        assert_close(
            "map[8,8]",
            f64::from(map[8 * 16 + 8]),
            0.315_064_072_6,
            1e-6,
        );
        let max = map.iter().copied().fold(0.0f32, f32::max);
        assert_close("max", f64::from(max), 0.485_027_313_2, 1e-6);
    }

    #[test]
    fn shifted_recoloured_square_matches_reference() {
        // flip-evaluator 1.7: a red (200,30,30) 6x6 square at x 4..10, y 5..11 on grey 128,
        // against a blue (30,30,200) one at x 5..11: mean 0.286460280418396,
        // map[0,0] 0.022364512085914612, map[8,8] 0.8088745474815369, max 0.8117218613624573.
        let square = |x0: u32, c: [u8; 3]| {
            move |x: u32, y: u32| {
                if (x0..x0 + 6).contains(&x) && (5..11).contains(&y) {
                    c
                } else {
                    [128, 128, 128]
                }
            }
        };
        let r = image(16, 16, square(4, [200, 30, 30]));
        let t = image(16, 16, square(5, [30, 30, 200]));
        let map = flip_map(&r, &t).unwrap();
        assert_close("mean", flip_mean(&r, &t).unwrap(), 0.286_460_280_4, 1e-6);
        assert_close("map[0,0]", f64::from(map[0]), 0.022_364_512_1, 1e-6);
        assert_close(
            "map[8,8]",
            f64::from(map[8 * 16 + 8]),
            0.808_874_547_5,
            1e-6,
        );
        let max = map.iter().copied().fold(0.0f32, f32::max);
        assert_close("max", f64::from(max), 0.811_721_861_4, 1e-6);
    }

    #[test]
    fn checkerboard_against_grey_matches_reference() {
        // flip-evaluator 1.7: a 12x12 one-pixel black/white checkerboard (white where x + y
        // is odd) against flat grey 128: mean 0.6019819378852844,
        // map[0,0] 0.6076697111129761, map[6,6] 0.5257698893547058, max 0.7896777987480164.
        let r = image(12, 12, |x, y| {
            if (x + y) % 2 == 1 {
                [255, 255, 255]
            } else {
                [0, 0, 0]
            }
        });
        let t = image(12, 12, |_, _| [128, 128, 128]);
        let map = flip_map(&r, &t).unwrap();
        assert_close("mean", flip_mean(&r, &t).unwrap(), 0.601_981_937_9, 1e-6);
        assert_close("map[0,0]", f64::from(map[0]), 0.607_669_711_1, 1e-6);
        assert_close(
            "map[6,6]",
            f64::from(map[6 * 12 + 6]),
            0.525_769_889_4,
            1e-6,
        );
        let max = map.iter().copied().fold(0.0f32, f32::max);
        assert_close("max", f64::from(max), 0.789_677_798_7, 1e-6);
    }

    #[test]
    fn small_uniform_offset_matches_reference() {
        // flip-evaluator 1.7: flat (100,150,200) against flat (102,150,199), 10x10:
        // mean 0.03336763754487038, every map entry 0.033367663621902466.
        let r = image(10, 10, |_, _| [100, 150, 200]);
        let t = image(10, 10, |_, _| [102, 150, 199]);
        assert_close("mean", flip_mean(&r, &t).unwrap(), 0.033_367_637_5, 1e-6);
    }

    #[test]
    fn alpha_is_ignored() {
        let r = image(4, 4, |x, _| [(x * 60) as u8, 0, 0]);
        let mut t = r.clone();
        for p in t.pixels_mut() {
            p[3] = 0;
        }
        assert_eq!(flip_mean(&r, &t).unwrap(), 0.0);
    }

    #[test]
    fn size_mismatch_and_empty_images() {
        let a = RgbaImage::new(4, 4);
        let b = RgbaImage::new(4, 5);
        assert!(flip_map(&a, &b).is_err());
        assert!(flip_mean(&a, &b).is_err());
        let empty = RgbaImage::new(0, 0);
        assert!(flip_map(&empty, &empty).unwrap().is_empty());
        assert!(flip_mean(&empty, &empty).is_err());
        assert!(flip_map_with_ppd(&a, &a, 0.0).is_err());
        assert!(flip_map_with_ppd(&a, &a, f32::NAN).is_err());
    }

    #[test]
    fn flip_image_uses_magma() {
        let black = image(3, 2, |_, _| [0, 0, 0]);
        let white = image(3, 2, |_, _| [255, 255, 255]);
        let same = flip_image(&black, &black).unwrap();
        assert_eq!(same.dimensions(), (3, 2));
        let [r, g, b] = super::super::colormap::magma_rgb8(0);
        assert!(same.pixels().all(|p| p.0 == [r, g, b, 255]));
        // 0.96739 * 255 = 246.68 -> entry 247.
        let [r, g, b] = super::super::colormap::magma_rgb8(247);
        let diff = flip_image(&black, &white).unwrap();
        assert!(diff.pixels().all(|p| p.0 == [r, g, b, 255]));
    }
}
