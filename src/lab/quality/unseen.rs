//! Scenes the frontier was not built from, and how often a picker keeps its promise on them.
//!
//! [`unseen_scenes`] draws seeded random scenes (one or two spheres and tori, one to three
//! point or directional lights of any colour, any material and shininess, any size and
//! aspect ratio, either reflection model) with an RMSE budget each. [`hit_rate`] picks
//! each scene's settings, once from the frontier's prediction and once measured
//! ([`super::pick`]), draws the scene with them at its full size and compares the image
//! with the exact one: `bench --suite quality` prints the table, and
//! `src/tests/quality.rs` fails when a measured pick is over budget.

use std::time::Instant;

use crate::backend::opengl::Renderer;
use crate::error::Result;
use crate::lab::bench::frontier::Frontier;
use crate::lab::markdown::{Align, Table};
use crate::scene::Scene;

use super::{Exact, PickOptions, draw, pick, probe_size};

/// One unseen scene and the budget it is picked for.
#[derive(Clone, Debug)]
pub(crate) struct Unseen {
    /// The scene (its shading and tessellation are what the picker changes).
    pub scene: Scene,
    /// The RMSE budget, LSB.
    pub budget: f64,
}

/// A deterministic stream of numbers in [0, 1) (xorshift64*).
struct Stream(u64);

impl Stream {
    fn next(&mut self) -> f64 {
        let s = &mut self.0;
        *s ^= *s >> 12;
        *s ^= *s << 25;
        *s ^= *s >> 27;
        (s.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64
    }

    fn uniform(&mut self, lo: f64, hi: f64) -> f32 {
        (lo + (hi - lo) * self.next()) as f32
    }

    fn log_uniform(&mut self, lo: f64, hi: f64) -> f32 {
        (lo.ln() + (hi.ln() - lo.ln()) * self.next()).exp() as f32
    }

    fn chance(&mut self, p: f64) -> bool {
        self.next() < p
    }

    fn rgb(&mut self, lo: f64, hi: f64) -> String {
        let [r, g, b] = [0; 3].map(|_| self.uniform(lo, hi));
        format!("[{r:?}, {g:?}, {b:?}]")
    }

    fn direction(&mut self, max_elevation: f64) -> [f32; 3] {
        let az = f64::from(self.uniform(-180.0, 180.0)).to_radians();
        let el = f64::from(self.uniform(-max_elevation, max_elevation)).to_radians();
        [el.cos() * az.sin(), el.sin(), el.cos() * az.cos()].map(|c| c as f32)
    }
}

fn vec3([x, y, z]: [f32; 3]) -> String {
    format!("[{x:?}, {y:?}, {z:?}]")
}

/// The ranges [`unseen_scenes`] draws from, as BENCHMARKS.md states them.
pub(crate) const UNSEEN_RANGES: &str = "one or two objects (sphere, or torus of major radius \
    0.7 to 1.1 and minor radius 0.2 to 0.45), scale 0.5 to 1, any rotation, offset up to 0.7 \
    when there are two; one to three lights, a third of them directional, point lights 2 to 6 \
    units away in any direction, light colours 0.4 to 1 per channel; diffuse 0.1 to 0.9 and \
    specular 0.1 to 1 per channel, shininess 2 to 1000 (log-uniform); camera 3 to 5 units \
    away within 40 degrees of elevation, field of view 30 to 55 degrees; either reflection \
    model; width in the given range, aspect ratio 0.6 to 1.6; budget 0.5 to 8 LSB \
    (log-uniform)";

/// `count` random scenes from `seed`, each `min_side..=max_side` pixels wide.
pub(crate) fn unseen_scenes(
    seed: u64,
    count: usize,
    (min_side, max_side): (u32, u32),
) -> Result<Vec<Unseen>> {
    let mut r = Stream(seed.max(1));
    (0..count)
        .map(|_| {
            let width = r.uniform(f64::from(min_side), f64::from(max_side) + 1.0) as u32;
            let height = ((width as f32) / r.uniform(0.6, 1.6)).round().max(8.0) as u32;
            let eye = r.direction(40.0).map(|c| c * r.uniform(3.0, 5.0));
            let mut text = format!(
                "[output]\nwidth = {width}\nheight = {height}\nbackground = {}\n\
                 [camera]\neye = {}\nfovy_deg = {:?}\n[render]\nreflection = \"{}\"\n",
                r.rgb(0.0, 0.3),
                vec3(eye),
                r.uniform(30.0, 55.0),
                if r.chance(0.5) { "phong" } else { "blinn-phong" }
            );
            for _ in 0..1 + (r.uniform(0.0, 3.0) as usize).min(2) {
                let placement = if r.chance(1.0 / 3.0) {
                    format!("type = \"directional\"\ndirection = {}", vec3(r.direction(90.0)))
                } else {
                    let d = r.uniform(2.0, 6.0);
                    format!("position = {}", vec3(r.direction(90.0).map(|c| c * d)))
                };
                let colour = r.rgb(0.4, 1.0);
                text.push_str(&format!(
                    "[[light]]\n{placement}\nambient = {}\ndiffuse = {colour}\nspecular = {colour}\n",
                    r.rgb(0.0, 0.15)
                ));
            }
            let two = r.chance(0.35);
            for k in 0..1 + usize::from(two) {
                let shape = if r.chance(0.5) {
                    "primitive = \"sphere\"".to_owned()
                } else {
                    let major = r.uniform(0.7, 1.1);
                    format!(
                        "primitive = \"torus\"\nmajor_radius = {major:?}\nminor_radius = {:?}",
                        r.uniform(0.2, 0.45).min(major * 0.6)
                    )
                };
                let offset = if two {
                    let sign = if k == 0 { 1.0 } else { -1.0 };
                    r.direction(60.0).map(|c| sign * c * r.uniform(0.4, 0.7))
                } else {
                    [0.0; 3]
                };
                let s = r.uniform(0.5, 1.0) / if two { 1.6 } else { 1.0 };
                text.push_str(&format!(
                    "[[object]]\n{shape}\nsegments = 16\nrings = 8\ntranslate = {}\n\
                     rotate_deg = {}\nscale = [{s:?}, {s:?}, {s:?}]\n\
                     [object.material]\ndiffuse = {}\nspecular = {}\nshininess = {:?}\n",
                    vec3(offset),
                    vec3([0; 3].map(|_| r.uniform(-180.0, 180.0))),
                    r.rgb(0.1, 0.9),
                    r.rgb(0.1, 1.0),
                    r.log_uniform(2.0, 1000.0)
                ));
            }
            let budget = f64::from(r.log_uniform(0.5, 8.0));
            let scene = Scene::from_toml_str(
                &text,
                std::path::Path::new(env!("CARGO_MANIFEST_DIR")),
                std::path::Path::new("unseen scene"),
            )?;
            Ok(Unseen { scene, budget })
        })
        .collect()
}

/// How one picker did on one scene.
#[derive(Clone, Debug)]
pub(crate) struct Outcome {
    /// The budget, LSB.
    pub budget: f64,
    /// The RMSE of the picked settings at the scene's full size, LSB.
    pub rmse: f64,
    /// The RMSE the picker expected (its prediction, or its probe's measurement), LSB.
    pub expected: f64,
    /// Whether the picker said it met the budget.
    pub claimed: bool,
    /// How long the pick took, ms.
    pub pick_ms: f64,
    /// The frontier's frame time of the picked settings at the scene's size (its cost), ms.
    pub cost_ms: f64,
    /// Candidates drawn at the full size (the measured picker; 0 for the prediction).
    pub full_tries: usize,
}

/// The frontier's prediction and the measured pick on every scene: (predicted, measured).
pub(crate) fn hit_rate(
    renderer: &mut Renderer,
    scenes: &[Unseen],
    frontier: &Frontier,
    opts: &PickOptions,
    mut progress: impl FnMut(),
) -> Result<(Vec<Outcome>, Vec<Outcome>)> {
    let (mut predicted, mut measured) = (Vec::new(), Vec::new());
    for u in scenes {
        let full = (u.scene.output.width, u.scene.output.height);
        let exact = Exact::new(&u.scene, full)?;
        // The frontier alone.
        let mut scene = u.scene.clone();
        let start = Instant::now();
        let c = frontier.apply(&mut scene, u.budget);
        let pick_ms = start.elapsed().as_secs_f64() * 1e3;
        let Some(c) = c else {
            progress();
            continue;
        };
        predicted.push(Outcome {
            budget: u.budget,
            rmse: exact.rmse(&draw(renderer, scene.clone())?)?,
            expected: c.predicted_rmse,
            claimed: c.within_budget,
            pick_ms,
            cost_ms: cost(frontier, &scene),
            full_tries: 0,
        });
        // Measured on the scene.
        let mut scene = u.scene.clone();
        let start = Instant::now();
        let p = pick(renderer, &mut scene, u.budget, frontier, opts)?;
        let pick_ms = start.elapsed().as_secs_f64() * 1e3;
        let Some(p) = p else {
            progress();
            continue;
        };
        measured.push(Outcome {
            budget: u.budget,
            rmse: exact.rmse(&draw(renderer, scene.clone())?)?,
            expected: p.rmse,
            claimed: p.within_budget,
            pick_ms,
            cost_ms: cost(frontier, &scene),
            full_tries: match p.how {
                super::How::Measured { full_tries, .. } => full_tries,
                super::How::Predicted { .. } => 0,
            },
        });
        progress();
    }
    Ok((predicted, measured))
}

/// The frontier's frame time for `scene`'s shading and tessellation: the sum over its
/// spheres and tori of their groups' points (0 for a point it lacks).
fn cost(frontier: &Frontier, scene: &Scene) -> f64 {
    frontier
        .tessellated(scene)
        .iter()
        .map(|&(i, _, g)| {
            let segments = match scene.objects[i].shape {
                crate::scene::Shape::Sphere { segments, .. }
                | crate::scene::Shape::Torus { segments, .. } => segments,
                _ => 0,
            };
            g.points
                .iter()
                .find(|p| p.shading == scene.render.shading && p.segments == segments)
                .map_or(0.0, |p| p.ms)
        })
        .sum()
}

/// The median of `values` (0 when empty).
fn median(mut values: Vec<f64>) -> f64 {
    values.sort_by(f64::total_cmp);
    values.get(values.len() / 2).copied().unwrap_or(0.0)
}

/// The hit-rate table: one row per picker.
pub(crate) fn table(rows: &[(&str, &[Outcome])]) -> Table {
    use Align::{Left, Right};
    let mut t = Table::new([
        ("picker", Left),
        ("scenes", Right),
        ("over budget", Right),
        ("claimed within, over", Right),
        ("worst RMSE / budget", Right),
        ("worst full / expected", Right),
        ("probe's pick over", Right),
        ("median pick ms", Right),
        ("max pick ms", Right),
        ("mean frame ms", Right),
    ]);
    for (name, outcomes) in rows {
        let over = |o: &&Outcome| o.rmse > o.budget;
        let worst = |f: fn(&Outcome) -> f64| outcomes.iter().map(f).fold(0.0, f64::max);
        let n = outcomes.len().max(1) as f64;
        t.row([
            (*name).to_owned(),
            outcomes.len().to_string(),
            outcomes.iter().filter(over).count().to_string(),
            outcomes
                .iter()
                .filter(|o| o.claimed && o.rmse > o.budget)
                .count()
                .to_string(),
            format!("{:.2}", worst(|o| o.rmse / o.budget)),
            format!("{:.2}", worst(|o| o.rmse / o.expected.max(1e-9))),
            outcomes
                .iter()
                .filter(|o| o.full_tries > 1)
                .count()
                .to_string(),
            format!(
                "{:.1}",
                median(outcomes.iter().map(|o| o.pick_ms).collect())
            ),
            format!("{:.1}", worst(|o| o.pick_ms)),
            format!("{:.2}", outcomes.iter().map(|o| o.cost_ms).sum::<f64>() / n),
        ]);
    }
    t
}

/// The probe size of the largest scene in `scenes` (for the report's text).
pub(crate) fn largest_probe(scenes: &[Unseen], opts: &PickOptions) -> (u32, u32) {
    scenes
        .iter()
        .map(|u| {
            probe_size(
                (u.scene.output.width, u.scene.output.height),
                opts.probe_pixels,
            )
        })
        .max_by_key(|&(w, h)| u64::from(w) * u64::from(h))
        .unwrap_or((0, 0))
}

/// The seed of the report's unseen scenes.
pub(crate) const SEED: u64 = 0x05EE_D14F;

/// The quality suite: the hit rate of both pickers on unseen scenes (72 of 200 to 640
/// pixels wide; `quick`: 6 of 96 to 160), against the frontier built into the binary.
/// Writes `quality.md` (the section of `BENCHMARKS.md`) into `out` and returns its table.
pub(crate) fn quality_suite(
    renderer: &mut Renderer,
    quick: bool,
    out: &std::path::Path,
) -> Result<String> {
    let (count, sides) = if quick {
        (6, (96, 160))
    } else {
        (72, (200, 640))
    };
    let scenes = unseen_scenes(SEED, count, sides)?;
    let frontier = Frontier::builtin();
    let opts = PickOptions::default();
    let bar = crate::lab::bench::progress_bar(count, "quality");
    let (predicted, measured) = hit_rate(renderer, &scenes, &frontier, &opts, || bar.inc(1))?;
    bar.finish_and_clear();
    let table = table(&[
        ("frontier (predicted)", &predicted),
        ("measured on the scene", &measured),
    ])
    .render();
    let (pw, ph) = largest_probe(&scenes, &opts);
    let md = format!(
        "## The quality picker on scenes it has not seen\n\n\
         `blinn-phong bench --suite quality{}`: {count} random scenes (seed {SEED:#x}): \
         {UNSEEN_RANGES}, {}..={} pixels wide. Each scene's shading model and tessellation \
         are picked for its budget twice: from the frontier's prediction (`{}`, measured on \
         one scene), and measured on the scene itself (`render --max-rmse`: candidates \
         cheapest first by the frontier's frame times, each drawn at a probe of at most {} \
         pixels (here up to {pw}x{ph}) and compared with the exact image, within {} of the \
         budget when the probe is smaller than the scene; then the probe's pick drawn and \
         compared again at the full size, the search going on there when it is over). Then \
         the scene is drawn with the pick at its full size and compared with the exact image \
         (`--backend analytic`, silhouettes masked, as the sweep measures), apart from the \
         picker. \"claimed within, over\": picks that said they met the budget and did not; \
         \"worst full / expected\": the full-size RMSE over the prediction or the picker's \
         measurement; \"probe's pick over\": scenes where the search went on at the full \
         size (the probe's pick was over budget there, or the probe met none); \"pick ms\": the time to pick (for \
         the measured picker: both exact images and every candidate drawn); \"mean frame \
         ms\": the frontier's frame time of the picks, a mean over the scenes.\n\n{table}",
        if quick { " --quick" } else { "" },
        sides.0,
        sides.1,
        "assets/frontier.toml",
        opts.probe_pixels,
        opts.margin,
    );
    crate::lab::bench::write_file(out, "quality.md", &md)?;
    Ok(table)
}
