//! Precision far from the origin (issue 6, item 3): the same scene translated by 1e3 .. 1e7
//! (camera and lights with it) must render the image it renders at the origin.
//!
//! f32 has 24 bits: at 1e6 its spacing is 0.0625, a large part of a unit-sized object. A
//! renderer that sends world coordinates (the tutorial's `u_modelMat` with the translation
//! in it, `u_viewMat` with `-eye` in it, world-space light and camera positions) loses the
//! object's detail before the shader runs, however the shader is written. With
//! `render.origin = "camera"` (the default, [`crate::scene::frame`]) every translation is
//! subtracted in f64 on the CPU and the shaders receive coordinates relative to the eye,
//! which are as small as at the origin.
//!
//! [`measure`] renders [`far_scene`] at the origin and at each offset of [`OFFSETS`] along
//! [`direction`] (a unit vector with no round component, so no coordinate is exact by luck),
//! and counts the pixels of each translated image within 1 LSB of the untranslated one.
//! Every row of [`configurations`] is measured with both origins: the camera-relative rows
//! are required to hold [`REQUIRED_SHARE`] up to [`REQUIRED_UP_TO`]; the world rows show
//! what the tutorial's way of sending coordinates holds.

use glam::DVec3;

use crate::backend::{Backend, Backends};
use crate::error::{Error, Result};
use crate::scene::Scene;
use crate::scene::lighting::{Origin, ShaderSet, ShadingModel};
use crate::scene::load::LoadedScene;

/// The offsets measured, in world units.
pub(crate) const OFFSETS: [f64; 5] = [1e3, 1e4, 1e5, 1e6, 1e7];

/// The share of pixels that must be within 1 LSB of the untranslated image.
pub(crate) const REQUIRED_SHARE: f64 = 0.999;

/// Camera-relative rendering must hold [`REQUIRED_SHARE`] at every offset up to this one.
pub(crate) const REQUIRED_UP_TO: f64 = 1e6;

/// Width and height of the measured images (the bundled default scene, smaller).
pub(crate) const FAR_SIZE: (u32, u32) = (320, 240);

/// The direction of the translation: `(1, 2, -3) / sqrt(14)`, so that no coordinate of a
/// translated position is a round number.
pub(crate) fn direction() -> DVec3 {
    DVec3::new(1.0, 2.0, -3.0).normalize()
}

/// One measured configuration: a backend with a shader set and a shading model.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Config {
    /// Which backend renders.
    pub backend: Backend,
    /// The shader set (the legacy backend: `fixed-function`, what it mirrors).
    pub set: ShaderSet,
    /// The shading model.
    pub shading: ShadingModel,
    /// What the coordinates sent to the shaders are relative to.
    pub origin: Origin,
}

impl std::fmt::Display for Config {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.backend {
            Backend::Legacy => write!(f, "legacy {}", self.shading),
            b => write!(f, "{b}-{} {}", self.set, self.shading),
        }
    }
}

/// Every configuration measured, each once per origin: the GL backend with each shader
/// set, the legacy fixed-function pipeline, and the f64 reference (which rounds the
/// uniforms through f32 as GL receives them, then computes in f64).
pub(crate) fn configurations() -> Vec<Config> {
    use ShadingModel::{Gouraud, Phong};
    let rows = [
        (Backend::Gl, ShaderSet::Tutorial, Phong),
        (Backend::Gl, ShaderSet::Tutorial, Gouraud),
        (Backend::Gl, ShaderSet::Corrected, Phong),
        (Backend::Gl, ShaderSet::Corrected, Gouraud),
        (Backend::Gl, ShaderSet::FixedFunction, Gouraud),
        (Backend::Legacy, ShaderSet::FixedFunction, Gouraud),
        (Backend::Reference, ShaderSet::Corrected, Phong),
    ];
    [Origin::Camera, Origin::World]
        .into_iter()
        .flat_map(|origin| {
            rows.into_iter().map(move |(backend, set, shading)| Config {
                backend,
                set,
                shading,
                origin,
            })
        })
        .collect()
}

/// The eye of [`far_scene`]: the default's `(0, 0, 3)` moved off whole numbers.
pub(crate) const FAR_EYE: [f64; 3] = [0.1, 0.2, 3.05];

/// The light of [`far_scene`]: the default's `(2, 2, 2)` moved off whole numbers.
pub(crate) const FAR_LIGHT: [f64; 3] = [2.1, 1.9, 2.3];

/// The untranslated scene of `config`: the bundled default scene (the bunny under one
/// point light) at [`FAR_SIZE`], with the configuration's set, shading and origin, the eye
/// at [`FAR_EYE`] and the light at [`FAR_LIGHT`].
///
/// The default scene's eye, light and object are whole numbers apart; translated, their
/// f32 roundings then err by the same amount and cancel exactly in the differences the
/// lighting takes, which hides what f32 does to a scene whose positions are arbitrary.
pub(crate) fn far_scene(config: &Config) -> Result<LoadedScene> {
    let mut scene = Scene::bundled_default();
    (scene.output.width, scene.output.height) = FAR_SIZE;
    scene.camera.eye = FAR_EYE;
    for light in &mut scene.lights {
        if let crate::scene::LightSource::Point { position } = &mut light.source {
            *position = FAR_LIGHT;
        }
    }
    scene.render.shaders = config.set;
    scene.render.shading = config.shading;
    scene.render.origin = config.origin;
    scene.validate()?;
    LoadedScene::load(scene)
}

/// One translated image against the untranslated one.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Sample {
    /// The length of the translation.
    pub offset: f64,
    /// The share of all pixels whose channels are each within 1 LSB.
    pub within_1_lsb: f64,
    /// The largest channel difference, LSB.
    pub max_lsb: u8,
}

impl Sample {
    /// Whether the image meets [`REQUIRED_SHARE`].
    pub(crate) fn holds(&self) -> bool {
        self.within_1_lsb >= REQUIRED_SHARE
    }
}

/// A configuration's samples, one per offset, in order.
#[derive(Clone, Debug)]
pub(crate) struct Row {
    /// What was measured.
    pub config: Config,
    /// One per offset of [`OFFSETS`] (or of the offsets given to [`measure`]).
    pub samples: Vec<Sample>,
}

impl Row {
    /// The largest offset up to which every sample holds (None: not even the first).
    pub(crate) fn holds_up_to(&self) -> Option<f64> {
        self.samples
            .iter()
            .take_while(|s| s.holds())
            .last()
            .map(|s| s.offset)
    }
}

/// The share of pixels of `b` within 1 LSB of `a` in every channel, and the largest
/// difference. Both images must have the same size.
pub(crate) fn within_1_lsb(a: &image::RgbaImage, b: &image::RgbaImage) -> Result<(f64, u8)> {
    if a.dimensions() != b.dimensions() {
        return Err(Error::invalid(
            "image",
            format!(
                "sizes differ: {:?} and {:?}",
                a.dimensions(),
                b.dimensions()
            ),
        ));
    }
    let mut close = 0usize;
    let mut max = 0u8;
    for (p, q) in a.pixels().zip(b.pixels()) {
        let d = (0..3).map(|i| p[i].abs_diff(q[i])).max().unwrap_or(0);
        max = max.max(d);
        close += usize::from(d <= 1);
    }
    let total = a.pixels().len().max(1);
    Ok((close as f64 / total as f64, max))
}

/// Renders `config`'s scene at the origin and translated by each of `offsets` along
/// [`direction`], and compares.
pub(crate) fn measure(backends: &mut Backends, config: &Config, offsets: &[f64]) -> Result<Row> {
    let base = far_scene(config)?;
    let at_origin = backends.render(config.backend, &base)?;
    let mut samples = Vec::with_capacity(offsets.len());
    for &offset in offsets {
        let moved = base.translated(direction() * offset)?;
        let image = backends.render(config.backend, &moved)?;
        let (within_1_lsb, max_lsb) = within_1_lsb(&at_origin, &image)?;
        samples.push(Sample {
            offset,
            within_1_lsb,
            max_lsb,
        });
    }
    Ok(Row {
        config: *config,
        samples,
    })
}

/// Every configuration of [`configurations`] at every offset of [`OFFSETS`].
pub(crate) fn measure_all(backends: &mut Backends) -> Result<Vec<Row>> {
    configurations()
        .iter()
        .map(|c| measure(backends, c, &OFFSETS))
        .collect()
}

/// The rows' failures of the requirement: camera-relative rows that do not hold up to
/// [`REQUIRED_UP_TO`].
pub(crate) fn failures(rows: &[Row]) -> Vec<String> {
    rows.iter()
        .filter(|r| r.config.origin == Origin::Camera)
        .flat_map(|r| {
            r.samples
                .iter()
                .filter(|s| s.offset <= REQUIRED_UP_TO && !s.holds())
                .map(move |s| {
                    format!(
                        "far-from-origin {} (origin = camera) at {:e}: {:.3}% of pixels within \
                         1 LSB (required {:.1}%), max {} LSB",
                        r.config,
                        s.offset,
                        s.within_1_lsb * 100.0,
                        REQUIRED_SHARE * 100.0,
                        s.max_lsb
                    )
                })
        })
        .collect()
}

/// An offset as the tables print it (`1e6`), or `-` for none.
pub(crate) fn offset_label(offset: Option<f64>) -> String {
    offset.map_or_else(|| "-".to_owned(), |o| format!("{o:e}"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn direction_has_no_round_component() {
        let d = direction();
        assert!((d.length() - 1.0).abs() < 1e-15);
        for c in d.to_array() {
            let scaled = c * 1e3;
            assert!((scaled - scaled.round()).abs() > 1e-3, "{c}");
        }
    }

    #[test]
    fn within_counts_channels_over_one_lsb() {
        let a = image::RgbaImage::from_pixel(2, 2, image::Rgba([10, 10, 10, 255]));
        let mut b = a.clone();
        b.put_pixel(0, 0, image::Rgba([11, 9, 10, 255]));
        b.put_pixel(1, 0, image::Rgba([10, 10, 13, 255]));
        assert_eq!(within_1_lsb(&a, &b).unwrap(), (0.75, 3));
        let c = image::RgbaImage::new(3, 2);
        assert!(within_1_lsb(&a, &c).is_err());
    }

    #[test]
    fn holds_up_to_stops_at_the_first_miss() {
        let s = |offset, within_1_lsb| Sample {
            offset,
            within_1_lsb,
            max_lsb: 0,
        };
        let mut row = Row {
            config: configurations()[0],
            samples: vec![s(1e3, 1.0), s(1e4, 0.9995), s(1e5, 0.99), s(1e6, 1.0)],
        };
        assert_eq!(row.holds_up_to(), Some(1e4));
        row.samples[0].within_1_lsb = 0.5;
        assert_eq!(row.holds_up_to(), None);
    }

    #[test]
    fn translated_scene_moves_camera_lights_and_objects_in_f64() {
        let config = configurations()[0];
        let base = far_scene(&config).unwrap();
        let o = direction() * 1e7;
        let moved = base.translated(o).unwrap();
        let eye = DVec3::from(moved.scene.camera.eye) - DVec3::from(base.scene.camera.eye);
        assert!((eye - o).length() < 1e-8);
        let t = moved.objects[0].model.w_axis.truncate() - base.objects[0].model.w_axis.truncate();
        assert!((t - o).length() < 1e-8);
        // Beyond MAX_COORDINATE the scene is refused, naming the key.
        let err = base.translated(DVec3::splat(2e9)).unwrap_err().to_string();
        assert!(err.contains("camera.eye"), "{err}");
    }
}
