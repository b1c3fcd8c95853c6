//! `render --max-rmse X`: the cheapest shading model and sphere and torus tessellation
//! whose error against the exact image, measured on the scene itself, is within X.
//!
//! The frontier (`assets/frontier.toml`) was measured on one scene: its errors do not carry
//! over to another light, material or size (`bench --suite quality`: its predictions went
//! over budget on 13 of 72 unseen scenes, BENCHMARKS.md). What does carry over is its
//! cost: how much longer each shading model and tessellation takes to draw. So the
//! frontier only orders the candidates, cheapest first, and each is drawn by OpenGL and
//! compared with the exact image (the analytic backend: exact surfaces and normals, lit
//! per pixel, silhouettes masked, as the sweep measures). The search runs on a probe of
//! at most [`PROBE_PIXELS`] pixels, where the exact image and each candidate are cheap;
//! a probe's error does not carry over to the full size either (a coarse polygon's
//! silhouette moves by a fixed share of the object, more pixels at a larger size, and
//! the probe masks them), so the probe's pick is drawn and compared again at the full
//! size, and the search goes on there when it is over budget. The promise holds because
//! the pick is measured at the size it is drawn at.
//!
//! A scene the exact renderer cannot draw (a mesh, a shader set other than the corrected
//! one) falls back to the frontier's prediction, and the pick says it was not measured.

pub(crate) mod unseen;

use crate::backend::analytic;
use crate::backend::opengl::Renderer;
use crate::error::Result;
use crate::lab::bench::frontier::{Frontier, Group};
use crate::lab::bench::sweep::{Model, rings_for};
use crate::lab::compare::{CompareOptions, compare_pixels};
use crate::scene::lighting::{ShaderSet, ShadingModel};
use crate::scene::load::LoadedScene;
use crate::scene::skip::{BoundingSphere, screen_share};
use crate::scene::{Scene, Shape};

/// The most pixels a probe has: scenes larger than this are measured at a reduced size of
/// the same aspect ratio.
pub(crate) const PROBE_PIXELS: u64 = 128 * 128;

/// The share of the budget a probe smaller than the scene must meet: a little room for the
/// full size's larger error, so that its check passes more often at the first try. It
/// costs time only; the promise is kept by the full-size check.
pub(crate) const MARGIN: f64 = 0.8;

/// How the picker measures.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct PickOptions {
    /// The most pixels of a probe.
    pub probe_pixels: u64,
    /// The share of the budget a probe smaller than the scene must meet.
    pub margin: f64,
    /// Whether objects smaller on screen may get fewer segments ([`level_of_detail`]),
    /// measured like every pick.
    pub level_of_detail: bool,
}

impl Default for PickOptions {
    fn default() -> Self {
        PickOptions {
            probe_pixels: PROBE_PIXELS,
            margin: MARGIN,
            level_of_detail: true,
        }
    }
}

/// How a pick was made.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum How {
    /// Measured on the scene: searched at `probe` (width, height) against `threshold`
    /// LSB, drawing `tries` candidates there, then `full_tries` at the full size (none
    /// when the probe is the full size).
    Measured {
        probe: (u32, u32),
        threshold: f64,
        tries: usize,
        full_tries: usize,
        /// Whether level of detail gave some objects fewer segments ([`level_of_detail`]).
        lod: bool,
    },
    /// Predicted from the frontier, because the scene cannot be measured (`why`).
    Predicted { why: String },
}

/// What `render --max-rmse` changed in a scene.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Pick {
    /// The shading model chosen for the scene.
    pub shading: ShadingModel,
    /// (object index, segments) for each sphere or torus retessellated.
    pub segments: Vec<(usize, u32)>,
    /// The RMSE of the pick, LSB: measured at the scene's full size, or the frontier's
    /// prediction.
    pub rmse: f64,
    /// Whether the pick met the budget (else the most accurate candidate was taken).
    pub within_budget: bool,
    /// Measured or predicted.
    pub how: How,
}

/// One candidate: a shading model for the scene, one tessellation for its spheres and tori,
/// and its cost from the frontier (the sum of its objects' frame times, ms).
#[derive(Clone, Copy, Debug, PartialEq)]
struct Candidate {
    shading: ShadingModel,
    segments: u32,
    cost: f64,
}

/// Why the exact renderer cannot measure `scene`, or `None` when it can.
fn unmeasurable(scene: &Scene) -> Option<String> {
    if scene.render.shaders != ShaderSet::Corrected {
        return Some(format!(
            "the exact image is the corrected set's, and the scene uses the {} set",
            scene.render.shaders
        ));
    }
    scene
        .objects
        .iter()
        .find(|o| matches!(o.shape, Shape::Mesh(_) | Shape::Bunny))
        .map(|o| {
            format!(
                "the exact renderer draws primitives only, and the scene has a {}",
                o.shape.describe()
            )
        })
}

/// The probe's size: `(w, h)` scaled to at most `pixels` pixels, the aspect ratio kept.
pub(crate) fn probe_size((w, h): (u32, u32), pixels: u64) -> (u32, u32) {
    let area = u64::from(w) * u64::from(h);
    if area <= pixels {
        return (w, h);
    }
    let k = (pixels as f64 / area as f64).sqrt();
    let side = |s: u32| ((f64::from(s) * k).floor() as u32).max(8);
    (side(w), side(h))
}

/// Sets the scene's shading model and the tessellation of `objects` (segments, and the
/// sweep's rings for them).
fn set(scene: &mut Scene, objects: &[(usize, Model)], shading: ShadingModel, segments: u32) {
    scene.render.shading = shading;
    for &(i, model) in objects {
        if let Shape::Sphere {
            segments: s,
            rings: r,
        }
        | Shape::Torus {
            segments: s,
            rings: r,
            ..
        } = &mut scene.objects[i].shape
        {
            *s = segments;
            *r = rings_for(model, segments);
        }
    }
}

/// The exact image of a scene at one size, its silhouette mask and background.
pub(crate) struct Exact {
    image: image::RgbaImage,
    mask: Vec<bool>,
    background: [u8; 3],
}

impl Exact {
    /// The analytic image of `scene` at `size` (its tessellation does not matter).
    pub(crate) fn new(scene: &Scene, (w, h): (u32, u32)) -> Result<Exact> {
        let mut scene = scene.clone();
        scene.output.width = w;
        scene.output.height = h;
        // The analytic backend ignores tessellation: load the cheapest.
        for o in &mut scene.objects {
            if let Shape::Sphere { segments, rings }
            | Shape::Torus {
                segments, rings, ..
            } = &mut o.shape
            {
                (*segments, *rings) = (8, 4);
            }
        }
        scene.validate()?;
        let background = scene
            .output
            .background
            .map(crate::backend::reference::to_unorm8);
        let loaded = LoadedScene::load(scene)?;
        analytic::check(&loaded)?;
        let hits = analytic::trace(&loaded)?;
        let mask = analytic::silhouette_mask(&hits, w as usize, h as usize);
        let image = analytic::shade(&loaded, &hits)?;
        Ok(Exact {
            image,
            mask,
            background,
        })
    }

    /// The RMSE (LSB) of `image` against the exact image, silhouettes masked.
    pub(crate) fn rmse(&self, image: &image::RgbaImage) -> Result<f64> {
        let opts = CompareOptions {
            background: Some(self.background),
            mask: Some(&self.mask),
        };
        Ok(compare_pixels(image, &self.image, &opts)?.0.rmse_lsb)
    }
}

/// Flat < Gouraud < Phong: at one tessellation, a shading model is at most as accurate as
/// the ones ranked above it (the frontier's and ACCURACY.md's measurements), so a failed
/// candidate rules out the models ranked at or below it with as few segments or fewer.
fn accuracy_rank(shading: ShadingModel) -> u8 {
    match shading {
        ShadingModel::Flat => 0,
        ShadingModel::Gouraud => 1,
        ShadingModel::Phong => 2,
    }
}

/// Draws `scene` (validated) with OpenGL.
pub(crate) fn draw(renderer: &mut Renderer, scene: Scene) -> Result<image::RgbaImage> {
    scene.validate()?;
    renderer.render(&LoadedScene::load(scene)?)
}

/// Every (shading, segments) that the frontier has a point for on every object, with its
/// cost, cheapest first.
fn candidates(objects: &[(usize, Model, &Group)]) -> Vec<Candidate> {
    let mut out: Vec<Candidate> = Vec::new();
    let Some((_, _, first)) = objects.first() else {
        return out;
    };
    for p in &first.points {
        let cost: Option<f64> = objects
            .iter()
            .map(|(_, _, g)| {
                g.points
                    .iter()
                    .find(|q| q.shading == p.shading && q.segments == p.segments)
                    .map(|q| q.ms)
            })
            .sum();
        let known = out
            .iter()
            .any(|c| (c.shading, c.segments) == (p.shading, p.segments));
        if let (Some(cost), false) = (cost, known) {
            out.push(Candidate {
                shading: p.shading,
                segments: p.segments,
                cost,
            });
        }
    }
    out.sort_by(|a, b| a.cost.total_cmp(&b.cost).then(a.segments.cmp(&b.segments)));
    out
}

/// The candidates tried so far at one size: those that failed, and the most accurate.
#[derive(Default)]
struct Search {
    /// (shading, segments) of each failed candidate.
    failed: Vec<(ShadingModel, u32)>,
    /// The most accurate candidate measured, with its RMSE.
    best: Option<(f64, Candidate)>,
    /// Candidates drawn.
    tries: usize,
    /// Each candidate drawn, with its RMSE, in the order drawn.
    measured: Vec<(f64, Candidate)>,
}

impl Search {
    /// The first of `candidates` (cheapest first) whose `measure` is within `threshold`,
    /// with its RMSE; a failed one rules out those no more accurate ([`accuracy_rank`])
    /// with no more segments, which would cost time, never the promise (only a measured
    /// candidate is taken).
    fn first_within(
        &mut self,
        candidates: &[Candidate],
        threshold: f64,
        mut measure: impl FnMut(&Candidate) -> Result<f64>,
    ) -> Result<Option<(f64, Candidate)>> {
        for c in candidates {
            let ruled_out = self
                .failed
                .iter()
                .any(|&(s, n)| accuracy_rank(c.shading) <= accuracy_rank(s) && c.segments <= n);
            if ruled_out {
                continue;
            }
            let rmse = measure(c)?;
            self.tries += 1;
            self.measured.push((rmse, *c));
            if self.best.is_none_or(|(e, _)| rmse < e) {
                self.best = Some((rmse, *c));
            }
            if rmse <= threshold {
                return Ok(Some((rmse, *c)));
            }
            self.failed.push((c.shading, c.segments));
        }
        Ok(None)
    }
}

/// Picks the shading model and one tessellation for the spheres and tori of `scene` that
/// the frontier has points for, and applies them: the cheapest candidate (by the
/// frontier's frame times) whose RMSE against the exact image of `scene`, at its full
/// size, is within `max_rmse`. The search runs on a probe of at most
/// [`PickOptions::probe_pixels`] pixels, against `margin` times the budget when the probe
/// is smaller than the scene; its pick is then drawn at the full size and compared with
/// the full-size exact image, and if it is over budget there (the probe's masked
/// silhouettes hide what a coarse polygon shows at a larger size), the search goes on
/// from it at the full size. So the pick is always measured where it is used. When
/// nothing is within budget, the most accurate candidate measured at the full size is
/// taken and `within_budget` is false. A scene the exact renderer cannot draw gets the
/// frontier's prediction ([`How::Predicted`]). `None` when the scene has no sphere or
/// torus the frontier knows.
pub(crate) fn pick(
    renderer: &mut Renderer,
    scene: &mut Scene,
    max_rmse: f64,
    frontier: &Frontier,
    opts: &PickOptions,
) -> Result<Option<Pick>> {
    let groups = frontier.tessellated(scene);
    if groups.is_empty() {
        return Ok(None);
    }
    if let Some(why) = unmeasurable(scene) {
        return Ok(frontier.apply(scene, max_rmse).map(|c| Pick {
            shading: c.shading,
            segments: c.segments,
            rmse: c.predicted_rmse,
            within_budget: c.within_budget,
            how: How::Predicted { why },
        }));
    }
    let objects: Vec<(usize, Model)> = groups.iter().map(|&(i, m, _)| (i, m)).collect();
    let candidates = candidates(&groups);
    let full = (scene.output.width, scene.output.height);
    let probe = probe_size(full, opts.probe_pixels);
    let mut measure_at = |exact: &Exact, size: (u32, u32), c: &Candidate| -> Result<f64> {
        let mut trial = scene.clone();
        set(&mut trial, &objects, c.shading, c.segments);
        (trial.output.width, trial.output.height) = size;
        exact.rmse(&draw(renderer, trial)?)
    };
    // On the probe.
    let mut at_probe = Search::default();
    let threshold = if probe == full {
        max_rmse
    } else {
        max_rmse * opts.margin
    };
    let exact = Exact::new(scene, probe)?;
    let mut found =
        at_probe.first_within(&candidates, threshold, |c| measure_at(&exact, probe, c))?;
    let mut at_full = Search::default();
    // The exact image at the full size: the probe's when the probe is the full size.
    let mut full_exact = None;
    if probe != full {
        // At the full size, from the probe's pick on. When the probe found none, only
        // the candidates the probe measured within the budget itself (short of the margin),
        // then its most accurate one: a scene no candidate suits is not drawn again at
        // the full size candidate by candidate (the one taken is still measured there).
        let exact = full_exact.insert(Exact::new(scene, full)?);
        let rest: Vec<Candidate> = match found {
            Some((_, c)) => {
                let from = candidates.iter().position(|&d| d == c).unwrap_or(0);
                candidates[from..].to_vec()
            }
            None => {
                let near = at_probe.measured.iter().filter(|(e, _)| *e <= max_rmse);
                let mut rest: Vec<Candidate> = near.map(|&(_, c)| c).collect();
                rest.extend(at_probe.best.map(|(_, c)| c).filter(|c| !rest.contains(c)));
                rest
            }
        };
        found = at_full.first_within(&rest, max_rmse, |c| measure_at(exact, full, c))?;
    }
    let full_exact = full_exact.as_ref().unwrap_or(&exact);
    let within_budget = found.is_some();
    let best = if probe == full {
        at_probe.best
    } else {
        at_full.best
    };
    let Some((mut rmse, c)) = found.or(best) else {
        return Ok(None);
    };
    set(scene, &objects, c.shading, c.segments);
    let mut segments: Vec<(usize, u32)> = objects.iter().map(|&(i, _)| (i, c.segments)).collect();
    // Level of detail: fewer segments for the objects smaller on screen, kept only when the
    // scene so drawn is measured within the budget at the full size.
    let mut lod = false;
    if within_budget && opts.level_of_detail {
        let grid: Vec<u32> = candidates
            .iter()
            .filter(|d| d.shading == c.shading)
            .map(|d| d.segments)
            .collect();
        let fewer = level_of_detail(scene, &segments, &grid)?;
        if fewer != segments {
            let mut trial = scene.clone();
            set_each(&mut trial, &fewer);
            let e = full_exact.rmse(&draw(renderer, trial.clone())?)?;
            if e <= max_rmse {
                (*scene, segments, rmse, lod) = (trial, fewer, e, true);
            }
        }
    }
    Ok(Some(Pick {
        shading: c.shading,
        segments,
        rmse,
        within_budget,
        how: How::Measured {
            probe,
            threshold,
            tries: at_probe.tries,
            full_tries: at_full.tries,
            lod,
        },
    }))
}

/// Level of detail for `segments` (object index, segments) in `scene`: the object largest
/// on screen keeps its segments, and each other one gets the fewest of `grid` that are at
/// least its share of them, in proportion to the square root of its projected radius (an
/// outline of n segments about a disc of r pixels is off by about r (pi / n)^2 / 2 pixels,
/// so the same error in pixels takes segments in proportion to the root of r). The
/// projected radius is the root of the image share of the object's bounding sphere.
pub(crate) fn level_of_detail(
    scene: &Scene,
    segments: &[(usize, u32)],
    grid: &[u32],
) -> Result<Vec<(usize, u32)>> {
    let loaded = LoadedScene::load(scene.clone())?;
    let cam = &scene.camera;
    let aspect = f64::from(scene.output.width) / f64::from(scene.output.height.max(1));
    let (view, proj) = (cam.view_matrix_f64(), cam.projection_matrix_f64(aspect));
    let radius = |index: usize| -> f64 {
        loaded
            .objects
            .iter()
            .filter(|o| o.source == index)
            .map(|o| {
                let world = BoundingSphere::of_mesh(&o.mesh).transformed(&o.model);
                screen_share(&view, &proj, &world).sqrt()
            })
            .fold(0.0, f64::max)
    };
    let radii: Vec<f64> = segments.iter().map(|&(i, _)| radius(i)).collect();
    let largest = radii.iter().copied().fold(0.0, f64::max);
    if largest <= 0.0 {
        return Ok(segments.to_vec());
    }
    Ok(segments
        .iter()
        .zip(&radii)
        .map(|(&(i, n), &r)| {
            let wanted = f64::from(n) * (r / largest).sqrt();
            let fewest = grid
                .iter()
                .copied()
                .filter(|&g| g <= n && f64::from(g) >= wanted)
                .min()
                .unwrap_or(n);
            (i, fewest)
        })
        .collect())
}

/// [`set`] with one tessellation per sphere or torus: `segments` is (object index,
/// segments); other objects are left as they are.
pub(crate) fn set_each(scene: &mut Scene, segments: &[(usize, u32)]) {
    let shading = scene.render.shading;
    for &(i, n) in segments {
        let model = match scene.objects.get(i).map(|o| &o.shape) {
            Some(Shape::Sphere { .. }) => Model::Sphere,
            Some(Shape::Torus { .. }) => Model::Torus,
            _ => continue,
        };
        set(scene, &[(i, model)], shading, n);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_probe_keeps_the_aspect_ratio_and_small_scenes_whole() {
        assert_eq!(probe_size((100, 80), 128 * 128), (100, 80));
        assert_eq!(probe_size((1024, 768), 128 * 128), (147, 110));
        assert_eq!(probe_size((4000, 10), 100), (200, 8));
    }

    #[test]
    fn candidates_are_ordered_by_the_summed_cost() {
        let f = Frontier::builtin();
        let mut scene = crate::lab::accuracy::sphere_scene(8, ShadingModel::Flat, 256).unwrap();
        scene.objects.push(scene.objects[0].clone());
        let groups = f.tessellated(&scene);
        assert_eq!(groups.len(), 2);
        let c = candidates(&groups);
        assert_eq!(c.len(), 24, "3 shadings x 8 tessellations");
        assert!(c.windows(2).all(|w| w[0].cost <= w[1].cost));
        let one = &groups[0].2.points[0];
        let first = c
            .iter()
            .find(|c| (c.shading, c.segments) == (one.shading, one.segments))
            .unwrap();
        assert_eq!(first.cost, 2.0 * one.ms, "two spheres: twice one's time");
    }
}
