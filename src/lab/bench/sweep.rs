//! The time-against-error sweep: shading model x reflection model x tessellation x
//! resolution, each point timed (median frame time, no readback) and compared with the
//! exact image of the same scene.
//!
//! The exact image is the analytic backend's (the ray-cast sphere or torus, exact normals,
//! lit per pixel) with the silhouette masked, as `ACCURACY.md`'s sweep does; the bunny has
//! no exact surface, so its reference is the f64 reference renderer's Phong shading of the
//! same mesh: the bunny's error is interpolation error only.

use std::path::Path;
use std::time::Duration;

use crate::backend::analytic;
use crate::backend::opengl::Renderer;
use crate::error::Result;
use crate::gl::{ColorFormat, TimerQuery, timer_queries_valid};
use crate::lab::bench::{FrameStats, Timing, time_uploaded};
use crate::lab::compare::{CompareOptions, Metrics, compare};
use crate::scene::lighting::{ReflectionModel, ShadingModel};
use crate::scene::load::LoadedScene;
use crate::scene::{Scene, Shape};

/// The torus example scene: the sweep's torus (with its segments replaced).
const TORUS_TOML: &str = include_str!("../../../assets/scenes/torus.toml");

/// What the sweep draws.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub(crate) enum Model {
    /// `accuracy::sphere_scene`: a lit UV sphere of N segments and N/2 rings.
    Sphere,
    /// `assets/scenes/torus.toml` with N segments and N/2 rings.
    Torus,
    /// The bundled default scene (the Stanford bunny, 69 451 triangles).
    Bunny,
}

impl Model {
    /// Lower-case name, as the CSV and the frontier file write it.
    pub(crate) fn name(self) -> &'static str {
        match self {
            Model::Sphere => "sphere",
            Model::Torus => "torus",
            Model::Bunny => "bunny",
        }
    }

    /// Whether the model's tessellation is a parameter (sphere, torus).
    pub(crate) fn tessellated(self) -> bool {
        self != Model::Bunny
    }
}

impl std::fmt::Display for Model {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// Rings for `segments` segments, as the sweep (and `render --max-rmse`) tessellates.
pub(crate) fn rings_for(model: Model, segments: u32) -> u32 {
    match model {
        Model::Torus => (segments / 2).max(3),
        _ => (segments / 2).max(2),
    }
}

/// The sweep's scene for one point.
pub(crate) fn scene_for(
    model: Model,
    segments: u32,
    shading: ShadingModel,
    reflection: ReflectionModel,
    (width, height): (u32, u32),
) -> Result<Scene> {
    let mut scene = match model {
        Model::Sphere => crate::lab::accuracy::sphere_scene(segments, shading, width)?,
        Model::Torus => {
            let mut s = Scene::from_toml_str(
                TORUS_TOML,
                Path::new(env!("CARGO_MANIFEST_DIR")),
                Path::new("assets/scenes/torus.toml (bundled)"),
            )?;
            if let Shape::Torus {
                segments: s_seg,
                rings,
                ..
            } = &mut s.objects[0].shape
            {
                *s_seg = segments;
                *rings = rings_for(model, segments);
            }
            s
        }
        Model::Bunny => Scene::bundled_default(),
    };
    scene.render.shading = shading;
    scene.render.reflection = reflection;
    scene.output.width = width;
    scene.output.height = height;
    scene.validate()?;
    Ok(scene)
}

/// What the sweep covers.
#[derive(Clone, Debug)]
pub(crate) struct SweepConfig {
    /// Shading models (flat uses duplicated vertices, the default method).
    pub shadings: Vec<ShadingModel>,
    /// Reflection models.
    pub reflections: Vec<ReflectionModel>,
    /// Sphere segments (rings = segments / 2); empty: no sphere.
    pub sphere_segments: Vec<u32>,
    /// Torus segments (rings = segments / 2); empty: no torus.
    pub torus_segments: Vec<u32>,
    /// Include the bunny.
    pub bunny: bool,
    /// Image sizes.
    pub sizes: Vec<(u32, u32)>,
    /// Frames per point.
    pub timing: Timing,
}

const ALL_SHADINGS: [ShadingModel; 3] = [
    ShadingModel::Flat,
    ShadingModel::Gouraud,
    ShadingModel::Phong,
];

impl SweepConfig {
    /// The full sweep: 3 shadings x 2 reflections x (8 sphere + 8 torus tessellations of 8
    /// to 1024 segments + the bunny) x 2 sizes = 204 points, a few minutes on 2 cores.
    pub(crate) fn full() -> Self {
        let segments = vec![8, 16, 32, 64, 128, 256, 512, 1024];
        SweepConfig {
            shadings: ALL_SHADINGS.to_vec(),
            reflections: vec![ReflectionModel::Phong, ReflectionModel::BlinnPhong],
            sphere_segments: segments.clone(),
            torus_segments: segments,
            bunny: true,
            sizes: vec![(256, 256), (1024, 768)],
            timing: Timing {
                warmup: 2,
                min_frames: 5,
                max_frames: 40,
                budget: Duration::from_millis(150),
            },
        }
    }

    /// A small sweep for CI (a few seconds): 3 shadings x Blinn-Phong x (2 sphere + 1 torus
    /// tessellations) at 128x128.
    pub(crate) fn quick() -> Self {
        SweepConfig {
            shadings: ALL_SHADINGS.to_vec(),
            reflections: vec![ReflectionModel::BlinnPhong],
            sphere_segments: vec![8, 32],
            torus_segments: vec![16],
            bunny: false,
            sizes: vec![(128, 128)],
            timing: Timing {
                warmup: 1,
                min_frames: 3,
                max_frames: 3,
                budget: Duration::ZERO,
            },
        }
    }

    /// The (model, segments) pairs, segments 0 for the bunny.
    fn models(&self) -> Vec<(Model, Vec<u32>)> {
        let mut out = Vec::new();
        if !self.sphere_segments.is_empty() {
            out.push((Model::Sphere, self.sphere_segments.clone()));
        }
        if !self.torus_segments.is_empty() {
            out.push((Model::Torus, self.torus_segments.clone()));
        }
        if self.bunny {
            out.push((Model::Bunny, vec![0]));
        }
        out
    }

    /// Number of points.
    pub(crate) fn len(&self) -> usize {
        let tess: usize = self.models().iter().map(|(_, s)| s.len()).sum();
        tess * self.shadings.len() * self.reflections.len() * self.sizes.len()
    }
}

/// One measured point.
#[derive(Clone, Debug)]
pub(crate) struct SweepPoint {
    /// What was drawn.
    pub model: Model,
    /// Segments (0 for the bunny).
    pub segments: u32,
    /// Triangles drawn.
    pub triangles: usize,
    /// Image width.
    pub width: u32,
    /// Image height.
    pub height: u32,
    /// Shading model.
    pub shading: ShadingModel,
    /// Reflection model.
    pub reflection: ReflectionModel,
    /// Wall-clock frame times.
    pub frame: FrameStats,
    /// Median `GL_TIME_ELAPSED` where the driver's timer queries are valid.
    pub gpu_median: Option<Duration>,
    /// Against the exact image (analytic; the reference's Phong shading for the bunny).
    pub metrics: Metrics,
    /// Largest channel error at the exact image's highlight peak (its brightest pixel
    /// nearest the centroid of all equally bright ones), in LSB.
    pub peak_lsb: u8,
}

impl SweepPoint {
    /// Median frame time in milliseconds.
    pub(crate) fn median_ms(&self) -> f64 {
        crate::lab::bench::ms(self.frame.median)
    }

    /// What the error was measured against.
    pub(crate) fn truth(&self) -> &'static str {
        if self.model.tessellated() {
            "analytic"
        } else {
            "reference-phong"
        }
    }
}

/// The exact image of a scene and the pixels left out of the comparison.
struct Truth {
    image: image::RgbaImage,
    mask: Option<Vec<bool>>,
    background: [u8; 3],
    peak: Option<usize>,
}

fn truth_of(model: Model, scene: &Scene) -> Result<Truth> {
    let background = scene
        .output
        .background
        .map(crate::backend::reference::to_unorm8);
    let (w, h) = (scene.output.width as usize, scene.output.height as usize);
    let (image, mask) = if model.tessellated() {
        let loaded = LoadedScene::load(scene.clone())?;
        let hits = analytic::trace(&loaded)?;
        let mask = analytic::silhouette_mask(&hits, w, h);
        (analytic::shade(&loaded, &hits)?, Some(mask))
    } else {
        let mut phong = scene.clone();
        phong.render.shading = ShadingModel::Phong;
        (
            crate::backend::reference::render(&LoadedScene::load(phong)?)?,
            None,
        )
    };
    let peak = highlight_peak(&image, mask.as_deref(), background);
    Ok(Truth {
        image,
        mask,
        background,
        peak,
    })
}

/// The index of the brightest (R + G + B) covered, unmasked pixel; among equally bright
/// ones (a saturated highlight), the one nearest their centroid.
pub(crate) fn highlight_peak(
    image: &image::RgbaImage,
    mask: Option<&[bool]>,
    background: [u8; 3],
) -> Option<usize> {
    let w = image.width() as usize;
    let candidates = || {
        image
            .pixels()
            .enumerate()
            .filter(|(i, p)| !mask.is_some_and(|m| m[*i]) && [p[0], p[1], p[2]] != background)
    };
    let sum = |p: &image::Rgba<u8>| u32::from(p[0]) + u32::from(p[1]) + u32::from(p[2]);
    let best = candidates().map(|(_, p)| sum(p)).max()?;
    let peak: Vec<usize> = candidates()
        .filter(|(_, p)| sum(p) == best)
        .map(|(i, _)| i)
        .collect();
    let n = peak.len() as f64;
    let (cx, cy) = peak.iter().fold((0.0, 0.0), |(x, y), &i| {
        (x + (i % w) as f64 / n, y + (i / w) as f64 / n)
    });
    peak.into_iter().min_by(|&a, &b| {
        let d = |i: usize| ((i % w) as f64 - cx).powi(2) + ((i / w) as f64 - cy).powi(2);
        d(a).total_cmp(&d(b))
    })
}

/// Runs the sweep; `progress` is called after each point with (done, total, label).
pub(crate) fn run(
    renderer: &mut Renderer,
    config: &SweepConfig,
    mut progress: impl FnMut(usize, usize, &str),
) -> Result<Vec<SweepPoint>> {
    let timer = match renderer.headless() {
        Some(h) if timer_queries_valid(&renderer.info()) => Some(TimerQuery::new(h.gl())?),
        _ => None,
    };
    let total = config.len();
    let mut points = Vec::with_capacity(total);
    for (model, segments) in config.models() {
        for &size in &config.sizes {
            for &reflection in &config.reflections {
                let exact = scene_for(
                    model,
                    segments[0].max(3),
                    ShadingModel::Phong,
                    reflection,
                    size,
                )?;
                let truth = truth_of(model, &exact)?;
                for &s in &segments {
                    for &shading in &config.shadings {
                        let label =
                            format!("{model} {s} {}x{} {shading} {reflection}", size.0, size.1);
                        let scene = scene_for(model, s.max(3), shading, reflection, size)?;
                        let loaded = LoadedScene::load(scene)?;
                        let gpu = renderer.upload(&loaded, ColorFormat::Rgba8)?;
                        let (frame, gpu_median) =
                            time_uploaded(renderer, &gpu, &config.timing, timer.as_ref())?;
                        renderer.draw(&gpu)?;
                        let image = gpu.framebuffer()?.read_rgba8()?;
                        let opts = CompareOptions {
                            background: Some(truth.background),
                            mask: truth.mask.as_deref(),
                        };
                        let metrics = compare(&truth.image, &image, &opts)?;
                        let peak_lsb = truth.peak.map_or(0, |i| {
                            let (a, b) = (truth.image.as_raw(), image.as_raw());
                            (0..3)
                                .map(|c| a[4 * i + c].abs_diff(b[4 * i + c]))
                                .max()
                                .unwrap_or(0)
                        });
                        points.push(SweepPoint {
                            model,
                            segments: s,
                            triangles: loaded.triangle_count(),
                            width: size.0,
                            height: size.1,
                            shading,
                            reflection,
                            frame,
                            gpu_median,
                            metrics,
                            peak_lsb,
                        });
                        progress(points.len(), total, &label);
                    }
                }
            }
        }
    }
    Ok(points)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn full_sweep_has_204_points() {
        assert_eq!(SweepConfig::full().len(), 204);
        assert!(SweepConfig::quick().len() <= 12);
    }

    #[test]
    fn peak_is_the_centre_of_a_saturated_spot() {
        let mut img = image::RgbaImage::from_pixel(9, 9, image::Rgba([0, 0, 0, 255]));
        for y in 2..5 {
            for x in 3..6 {
                img.put_pixel(x, y, image::Rgba([255, 255, 255, 255]));
            }
        }
        img.put_pixel(8, 8, image::Rgba([200, 200, 200, 255]));
        assert_eq!(highlight_peak(&img, None, [0, 0, 0]), Some(3 * 9 + 4));
        // Masked away, the dimmer pixel is the peak.
        let mask: Vec<bool> = (0..81).map(|i| i != 80).collect();
        assert_eq!(highlight_peak(&img, Some(&mask), [0, 0, 0]), Some(80));
    }

    #[test]
    fn scenes_take_the_point_parameters() {
        let s = scene_for(
            Model::Torus,
            24,
            ShadingModel::Gouraud,
            ReflectionModel::Phong,
            (64, 48),
        )
        .unwrap();
        assert_eq!((s.output.width, s.output.height), (64, 48));
        assert_eq!(s.render.shading, ShadingModel::Gouraud);
        assert!(matches!(
            s.objects[0].shape,
            Shape::Torus {
                segments: 24,
                rings: 12,
                ..
            }
        ));
    }
}
