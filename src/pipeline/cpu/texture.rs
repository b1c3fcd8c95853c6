//! `texture(sampler2D, uv)` as the GL renderer configures it (src/gl/texture.rs): one level,
//! no mipmaps, `GL_LINEAR` for both minification and magnification, `GL_REPEAT` on both
//! axes, 8-bit RGBA texels read as `value / 255`.
//!
//! The GL renderer uploads the decoded image (row 0 at the top) flipped, so GL's texel row
//! 0 — the one texcoord t = 0 addresses — is the image's bottom row. [`Texture::new`] does
//! the same flip, and [`Texture::sample`] then follows the GL 3.3 specification (section
//! 3.8.11, "Texture Minification", with LINEAR filtering) in f64:
//!
//! ```text
//! u = s * width - 0.5          v = t * height - 0.5
//! i0 = wrap(floor(u))          j0 = wrap(floor(v))
//! i1 = wrap(floor(u) + 1)      j1 = wrap(floor(v) + 1)
//! alpha = frac(u)              beta = frac(v)
//! tau = (1-alpha)(1-beta) T[i0,j0] + alpha(1-beta) T[i1,j0]
//!     + (1-alpha) beta T[i0,j1]   + alpha beta T[i1,j1]
//! ```
//!
//! with `wrap(i) = i mod size` for `GL_REPEAT`, so texel centres sit at `(i + 0.5) / size`
//! and a sample exactly there returns that texel.

use glam::{DVec2, DVec3};

/// A texture as GL holds it: rows bottom-up (texel row 0 is t = 0), texels in [0, 1].
#[derive(Clone, Debug)]
pub(crate) struct Texture {
    width: usize,
    height: usize,
    /// RGB of each texel, GL's row order.
    texels: Vec<DVec3>,
    /// Alpha of each texel, the same order (read by the ALPHA_TEST variants only).
    alphas: Vec<f64>,
}

impl Texture {
    /// The texture `glTexImage2D` receives from the GL renderer for `image` (rows top-first
    /// as decoded): flipped vertically, each 8-bit channel divided by 255.
    pub(crate) fn new(image: &image::RgbaImage) -> Self {
        let (width, height) = (image.width() as usize, image.height() as usize);
        let mut texels = Vec::with_capacity(width * height);
        let mut alphas = Vec::with_capacity(width * height);
        for j in 0..height {
            // GL row j (from the bottom) is the decoded image's row height - 1 - j.
            let row = (height - 1 - j) as u32;
            for i in 0..width {
                let p = image.get_pixel(i as u32, row).0;
                texels.push(DVec3::new(
                    f64::from(p[0]) / 255.0,
                    f64::from(p[1]) / 255.0,
                    f64::from(p[2]) / 255.0,
                ));
                alphas.push(f64::from(p[3]) / 255.0);
            }
        }
        Texture {
            width,
            height,
            texels,
            alphas,
        }
    }

    /// The renderer's 1x1 white texture, bound where an object has none (`Texture::white`
    /// in src/gl/texture.rs): every sample is exactly 1.
    pub(crate) fn white() -> Self {
        Texture {
            width: 1,
            height: 1,
            texels: vec![DVec3::ONE],
            alphas: vec![1.0],
        }
    }

    /// The index of the texel at integer coordinates `(i, j)` (j counted from t = 0) after
    /// `GL_REPEAT`.
    fn texel(&self, i: i64, j: i64) -> usize {
        let i = i.rem_euclid(self.width as i64) as usize;
        let j = j.rem_euclid(self.height as i64) as usize;
        j * self.width + i
    }

    /// GLSL `texture(u_diffuseTexture, uv).rgb` with `GL_LINEAR` and `GL_REPEAT`.
    ///
    /// A non-finite coordinate gives NaN (what the texel address of a NaN is, is undefined
    /// in GL; the reference does not pretend to know).
    pub(crate) fn sample(&self, uv: DVec2) -> DVec3 {
        if !uv.is_finite() {
            return DVec3::NAN;
        }
        self.filter(uv, |k| self.texels[k])
    }

    /// GLSL `texture(u_diffuseTexture, uv).a`: the alpha channel filtered exactly as
    /// [`Texture::sample`] filters the colour (the same four texels and weights).
    pub(crate) fn sample_alpha(&self, uv: DVec2) -> f64 {
        if !uv.is_finite() {
            return f64::NAN;
        }
        self.filter(uv, |k| self.alphas[k])
    }

    /// The `GL_LINEAR` filter over the texel values `value(index)` at `uv`.
    fn filter<T>(&self, uv: DVec2, value: impl Fn(usize) -> T) -> T
    where
        T: Copy + PartialEq + std::ops::Mul<f64, Output = T> + std::ops::Add<Output = T>,
    {
        let u = uv.x * self.width as f64 - 0.5;
        let v = uv.y * self.height as f64 - 0.5;
        let (fu, fv) = (u.floor(), v.floor());
        let (alpha, beta) = (u - fu, v - fv);
        // Coordinates this large have no fractional part left in f64 anyway; clamp the
        // integer so the conversion cannot saturate differently on the two axes.
        let (i0, j0) = (fu.clamp(-1e15, 1e15) as i64, fv.clamp(-1e15, 1e15) as i64);
        let (i1, j1) = (i0 + 1, j0 + 1);
        let t = [
            value(self.texel(i0, j0)),
            value(self.texel(i1, j0)),
            value(self.texel(i0, j1)),
            value(self.texel(i1, j1)),
        ];
        if t[1] == t[0] && t[2] == t[0] && t[3] == t[0] {
            // Four equal texels filter to that texel exactly (as any hardware filter does);
            // in f64 the weights' sum could be off by an ulp, and the white texture must
            // multiply by exactly 1.
            return t[0];
        }
        t[0] * ((1.0 - alpha) * (1.0 - beta))
            + t[1] * (alpha * (1.0 - beta))
            + t[2] * ((1.0 - alpha) * beta)
            + t[3] * (alpha * beta)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// 2x2 image, rows top-first: top row red, green; bottom row blue, white.
    fn image() -> image::RgbaImage {
        let mut img = image::RgbaImage::new(2, 2);
        img.put_pixel(0, 0, image::Rgba([255, 0, 0, 255]));
        img.put_pixel(1, 0, image::Rgba([0, 255, 0, 255]));
        img.put_pixel(0, 1, image::Rgba([0, 0, 255, 255]));
        img.put_pixel(1, 1, image::Rgba([255, 255, 255, 255]));
        img
    }

    #[test]
    fn texel_centres_return_the_texel_and_t0_is_the_bottom_row() {
        let t = Texture::new(&image());
        assert_eq!(t.sample(DVec2::new(0.25, 0.25)), DVec3::new(0.0, 0.0, 1.0));
        assert_eq!(t.sample(DVec2::new(0.75, 0.25)), DVec3::ONE);
        assert_eq!(t.sample(DVec2::new(0.25, 0.75)), DVec3::new(1.0, 0.0, 0.0));
        assert_eq!(t.sample(DVec2::new(0.75, 0.75)), DVec3::new(0.0, 1.0, 0.0));
    }

    #[test]
    fn linear_between_centres_and_repeat_across_the_border() {
        let t = Texture::new(&image());
        // Halfway between the bottom row's centres: blue and white mixed equally.
        let mid = t.sample(DVec2::new(0.5, 0.25));
        assert!((mid - DVec3::new(0.5, 0.5, 1.0)).abs().max_element() < 1e-15);
        // s = 0 is halfway between texel 1 (wrapped from -1) and texel 0.
        assert!((t.sample(DVec2::new(0.0, 0.25)) - mid).abs().max_element() < 1e-15);
        // Whole periods change nothing.
        let a = t.sample(DVec2::new(0.3, 0.6));
        let b = t.sample(DVec2::new(-2.7, 5.6));
        assert!((a - b).abs().max_element() < 1e-12);
    }

    #[test]
    fn alpha_is_filtered_like_the_colour() {
        // Alpha 0 on the left column, 255 on the right: halfway between the centres is 1/2.
        let mut img = image::RgbaImage::from_pixel(2, 2, image::Rgba([255, 255, 255, 255]));
        img.put_pixel(0, 0, image::Rgba([255, 255, 255, 0]));
        img.put_pixel(0, 1, image::Rgba([255, 255, 255, 0]));
        let t = Texture::new(&img);
        assert_eq!(t.sample_alpha(DVec2::new(0.25, 0.25)), 0.0);
        assert_eq!(t.sample_alpha(DVec2::new(0.75, 0.75)), 1.0);
        assert!((t.sample_alpha(DVec2::new(0.5, 0.6)) - 0.5).abs() < 1e-15);
        // A quarter of the way from the left centre to the right one.
        assert!((t.sample_alpha(DVec2::new(0.375, 0.3)) - 0.25).abs() < 1e-15);
        assert!(t.sample_alpha(DVec2::new(f64::NAN, 0.0)).is_nan());
        assert_eq!(Texture::white().sample_alpha(DVec2::new(0.3, 0.7)), 1.0);
    }

    #[test]
    fn white_is_one_everywhere() {
        let t = Texture::white();
        for uv in [DVec2::ZERO, DVec2::new(0.37, -12.5), DVec2::new(1e6, 3.0)] {
            assert_eq!(t.sample(uv), DVec3::ONE);
        }
    }
}
