//! Framing, measured on an image: where the model's pixels (those not of the background
//! colour) lie, how much of the image they cover, and whether that is "framed": the whole
//! model inside the image, clear of its border, covering a reasonable share of it (or, thin
//! and long, spanning a reasonable share of its width or height).
//!
//! `blinn-phong framing IMAGE.png` prints it; `scripts/corpus.sh` and the framing tests use
//! it on rendered models.

use image::RgbaImage;

/// The least share of the image a framed model covers.
pub(crate) const MIN_SHARE: f64 = 0.10;
/// The largest share of the image a framed model covers.
pub(crate) const MAX_SHARE: f64 = 0.80;
/// The share of the image's width or height that a framed model spans when it covers less
/// than [`MIN_SHARE`]: a thin or long model (a rod, a wire, a wing seen from the front)
/// covers few pixels however well it fills the frame, and is judged by its extent.
pub(crate) const MIN_EXTENT: f64 = 0.5;

/// The model's pixels in one image.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Framing {
    /// Image width and height in pixels.
    pub size: (u32, u32),
    /// Pixels not of the background colour.
    pub covered: usize,
    /// Their bounding box, `(x0, y0, x1, y1)` inclusive, rows top first; `None` when none is.
    pub bbox: Option<(u32, u32, u32, u32)>,
    /// The mean position of the covered pixels' centres, in pixels from the top-left corner.
    pub centroid: Option<(f64, f64)>,
}

impl Framing {
    /// Measures `image`, taking the pixels whose RGB is `background` as uncovered.
    pub(crate) fn of(image: &RgbaImage, background: [u8; 3]) -> Self {
        let mut covered = 0usize;
        let mut bbox: Option<(u32, u32, u32, u32)> = None;
        let (mut sx, mut sy) = (0.0, 0.0);
        for (x, y, p) in image.enumerate_pixels() {
            if [p[0], p[1], p[2]] == background {
                continue;
            }
            covered += 1;
            sx += f64::from(x) + 0.5;
            sy += f64::from(y) + 0.5;
            bbox = Some(match bbox {
                None => (x, y, x, y),
                Some((x0, y0, x1, y1)) => (x0.min(x), y0.min(y), x1.max(x), y1.max(y)),
            });
        }
        let centroid = (covered > 0).then(|| (sx / covered as f64, sy / covered as f64));
        Framing {
            size: image.dimensions(),
            covered,
            bbox,
            centroid,
        }
    }

    /// The covered share of the image, 0 to 1.
    pub(crate) fn share(&self) -> f64 {
        let (w, h) = self.size;
        self.covered as f64 / (f64::from(w) * f64::from(h))
    }

    /// Whether a covered pixel lies on the image's outermost rows or columns (the model may
    /// extend past the image).
    pub(crate) fn touches_border(&self) -> bool {
        let (w, h) = self.size;
        self.bbox
            .is_some_and(|(x0, y0, x1, y1)| x0 == 0 || y0 == 0 || x1 + 1 == w || y1 + 1 == h)
    }

    /// Whether the model is framed: some pixels covered, none on the border, at most
    /// [`MAX_SHARE`] of the image covered, and at least [`MIN_SHARE`] of it or (a thin model)
    /// a bounding box spanning [`MIN_EXTENT`] of its width or height.
    pub(crate) fn is_framed(&self) -> bool {
        self.covered > 0 && !self.touches_border() && self.share() <= MAX_SHARE && !self.too_small()
    }

    /// The larger of the bounding box's shares of the image's width and height, 0 to 1.
    pub(crate) fn extent(&self) -> f64 {
        let (w, h) = (f64::from(self.size.0), f64::from(self.size.1));
        self.bbox.map_or(0.0, |(x0, y0, x1, y1)| {
            (f64::from(x1 - x0 + 1) / w).max(f64::from(y1 - y0 + 1) / h)
        })
    }

    /// Under [`MIN_SHARE`] covered and under [`MIN_EXTENT`] across.
    fn too_small(&self) -> bool {
        self.share() < MIN_SHARE && self.extent() < MIN_EXTENT
    }

    /// The bounding box's centre minus the image's centre, as fractions of the width and
    /// height (0 when the box is centred).
    pub(crate) fn bbox_offset(&self) -> Option<(f64, f64)> {
        let (w, h) = (f64::from(self.size.0), f64::from(self.size.1));
        self.bbox.map(|(x0, y0, x1, y1)| {
            let cx = (f64::from(x0) + f64::from(x1) + 1.0) * 0.5;
            let cy = (f64::from(y0) + f64::from(y1) + 1.0) * 0.5;
            (cx / w - 0.5, cy / h - 0.5)
        })
    }

    /// One line: share, bounding box and its centre's offset, whether framed.
    pub(crate) fn describe(&self) -> String {
        let bbox = match self.bbox {
            Some((x0, y0, x1, y1)) => format!("{x0},{y0}..{x1},{y1}"),
            None => "none".into(),
        };
        let verdict = if self.is_framed() {
            "framed"
        } else if self.covered == 0 {
            "empty"
        } else if self.touches_border() {
            "touches the border"
        } else if self.too_small() {
            "too small"
        } else {
            "too large"
        };
        let (dx, dy) = self.bbox_offset().unwrap_or_default();
        format!(
            "coverage {:.1}% bbox {bbox} of {}x{} (centre off by {:+.1}%, {:+.1}%): {verdict}",
            self.share() * 100.0,
            self.size.0,
            self.size.1,
            dx * 100.0,
            dy * 100.0
        )
    }
}

/// The background colour as the image's corners give it: the RGB of at least three of its four
/// corner pixels. A model that covers one corner touches the border, so it is not framed
/// whichever colour is taken; `None` when no three corners agree (give the colour instead).
pub(crate) fn corner_background(image: &RgbaImage) -> Option<[u8; 3]> {
    let (w, h) = image.dimensions();
    if w == 0 || h == 0 {
        return None;
    }
    let corners = [(0, 0), (w - 1, 0), (0, h - 1), (w - 1, h - 1)].map(|(x, y)| {
        let p = image.get_pixel(x, y);
        [p[0], p[1], p[2]]
    });
    corners
        .iter()
        .find(|c| corners.iter().filter(|d| d == c).count() >= 3)
        .copied()
}

/// The images tiled in rows of `columns`, in order, each cell the size of the largest image
/// with a 4-pixel grey gutter around it (a contact sheet). `None` when there is no image.
pub(crate) fn contact_sheet(images: &[RgbaImage], columns: u32) -> Option<RgbaImage> {
    const GUTTER: u32 = 4;
    let cell_w = images.iter().map(RgbaImage::width).max()?;
    let cell_h = images.iter().map(RgbaImage::height).max()?;
    let columns = columns.clamp(1, images.len() as u32);
    let rows = (images.len() as u32).div_ceil(columns);
    let mut sheet = RgbaImage::from_pixel(
        columns * (cell_w + GUTTER) + GUTTER,
        rows * (cell_h + GUTTER) + GUTTER,
        image::Rgba([96, 96, 96, 255]),
    );
    for (i, image) in images.iter().enumerate() {
        let (c, r) = (i as u32 % columns, i as u32 / columns);
        let x = GUTTER + c * (cell_w + GUTTER);
        let y = GUTTER + r * (cell_h + GUTTER);
        image::imageops::replace(&mut sheet, image, i64::from(x), i64::from(y));
    }
    Some(sheet)
}

#[cfg(test)]
mod tests {
    use super::*;
    use image::Rgba;

    fn with_box(w: u32, h: u32, (x0, y0, x1, y1): (u32, u32, u32, u32)) -> RgbaImage {
        RgbaImage::from_fn(w, h, |x, y| {
            if (x0..=x1).contains(&x) && (y0..=y1).contains(&y) {
                Rgba([200, 10, 10, 255])
            } else {
                Rgba([0, 0, 0, 255])
            }
        })
    }

    #[test]
    fn a_centred_box_is_framed_and_a_box_on_the_border_is_not() {
        let f = Framing::of(&with_box(10, 10, (2, 2, 7, 7)), [0; 3]);
        assert_eq!(f.covered, 36);
        assert_eq!(f.bbox, Some((2, 2, 7, 7)));
        assert_eq!(f.centroid, Some((5.0, 5.0)));
        assert_eq!(f.bbox_offset(), Some((0.0, 0.0)));
        assert!(f.is_framed(), "{}", f.describe());
        let f = Framing::of(&with_box(10, 10, (0, 2, 7, 7)), [0; 3]);
        assert!(f.touches_border() && !f.is_framed());
        assert!(f.describe().ends_with("touches the border"));
        let f = Framing::of(&with_box(10, 10, (4, 4, 5, 5)), [0; 3]);
        assert!(!f.is_framed() && f.describe().ends_with("too small"));
        // A thin model: 2% covered, but across 80% of the width.
        let f = Framing::of(&with_box(50, 50, (5, 24, 44, 24)), [0; 3]);
        assert!(f.share() < MIN_SHARE && f.is_framed(), "{}", f.describe());
        let f = Framing::of(&with_box(50, 50, (5, 24, 20, 24)), [0; 3]);
        assert!(!f.is_framed() && f.describe().ends_with("too small"));
        let f = Framing::of(&with_box(10, 10, (5, 5, 4, 4)), [0; 3]);
        assert_eq!((f.covered, f.bbox, f.centroid), (0, None, None));
        assert!(f.describe().ends_with("empty"));
    }

    #[test]
    fn the_background_is_the_colour_of_three_corners_or_none() {
        let blue = image::Rgba([64, 128, 191, 255]);
        let red = image::Rgba([255, 0, 0, 255]);
        let mut img = RgbaImage::from_pixel(8, 6, blue);
        assert_eq!(corner_background(&img), Some([64, 128, 191]));
        // A model over one corner: the other three still say blue.
        img.put_pixel(7, 5, red);
        assert_eq!(corner_background(&img), Some([64, 128, 191]));
        // Two and two: no colour is the corners'.
        img.put_pixel(0, 5, red);
        assert_eq!(corner_background(&img), None);
        assert_eq!(corner_background(&RgbaImage::new(0, 0)), None);
        // Framed on its own background: the same box on blue and on black measures alike.
        let on_blue = {
            let mut i = RgbaImage::from_pixel(40, 30, blue);
            for y in 10..20 {
                for x in 12..28 {
                    i.put_pixel(x, y, red);
                }
            }
            i
        };
        let bg = corner_background(&on_blue).unwrap();
        let f = Framing::of(&on_blue, bg);
        assert_eq!(f.covered, 16 * 10);
        assert!(f.is_framed(), "{}", f.describe());
        assert!(!Framing::of(&on_blue, [0, 0, 0]).is_framed());
    }

    #[test]
    fn the_contact_sheet_puts_each_image_in_its_cell() {
        let a = with_box(10, 8, (0, 0, 9, 7));
        let b = RgbaImage::from_pixel(6, 4, Rgba([1, 2, 3, 255]));
        let sheet = contact_sheet(&[a.clone(), b, a], 2).unwrap();
        // Two columns of 10-wide cells, two rows of 8-high ones, 4-pixel gutters.
        assert_eq!(sheet.dimensions(), (4 + 2 * 14, 4 + 2 * 12));
        assert_eq!(sheet.get_pixel(4, 4).0, [200, 10, 10, 255]);
        assert_eq!(sheet.get_pixel(18, 4).0, [1, 2, 3, 255]);
        assert_eq!(
            sheet.get_pixel(24, 4).0,
            [96, 96, 96, 255],
            "past the small image"
        );
        assert_eq!(sheet.get_pixel(4, 16).0, [200, 10, 10, 255]);
        assert_eq!(sheet.get_pixel(2, 2).0, [96, 96, 96, 255]);
        assert!(contact_sheet(&[], 3).is_none());
    }
}
