//! The Pareto frontier of time against error, the cheapest configuration within an error
//! budget, and the frontier file (`assets/frontier.toml`) that `render --max-rmse` reads:
//! its frame times order the candidates that `lab::quality` measures on the scene, and its
//! errors are the prediction ([`Frontier::apply`]) for a scene that cannot be measured.

use std::fmt::Write as _;
use std::path::Path;

use serde::Deserialize;

use crate::error::{Error, Result};
use crate::lab::bench::sweep::{Model, SweepPoint, rings_for};
use crate::scene::lighting::{ReflectionModel, ShadingModel};
use crate::scene::{Scene, Shape};

/// The frontier this crate was built with (the committed `assets/frontier.toml`).
const BUILTIN: &str = include_str!("../../../assets/frontier.toml");

/// Which points are on the Pareto frontier of (time, error), both to be minimised: a point
/// is on it when no other point is at most as slow and at most as wrong and better in one.
pub(crate) fn pareto(points: &[(f64, f64)]) -> Vec<bool> {
    points
        .iter()
        .map(|&(t, e)| {
            !points
                .iter()
                .any(|&(t2, e2)| t2 <= t && e2 <= e && (t2 < t || e2 < e))
        })
        .collect()
}

/// The index of the fastest point whose error is within `budget`.
pub(crate) fn cheapest_within(points: &[(f64, f64)], budget: f64) -> Option<usize> {
    points
        .iter()
        .enumerate()
        .filter(|(_, (_, e))| *e <= budget)
        .min_by(|a, b| a.1.0.total_cmp(&b.1.0))
        .map(|(i, _)| i)
}

/// One measured configuration in the frontier file.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct Point {
    /// Shading model.
    pub shading: ShadingModel,
    /// Segments (rings = segments / 2).
    pub segments: u32,
    /// Median frame time, milliseconds.
    pub ms: f64,
    /// RMSE against the analytic primitive, LSB.
    pub rmse: f64,
    /// On the Pareto frontier of its group.
    #[serde(default)]
    pub frontier: bool,
}

/// The points of one primitive at one size under one reflection model.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct Group {
    /// `sphere` or `torus`.
    pub primitive: String,
    /// Image width of the measurement.
    pub width: u32,
    /// Image height of the measurement.
    pub height: u32,
    /// Reflection model.
    pub reflection: ReflectionModel,
    /// Every measured configuration.
    pub points: Vec<Point>,
}

/// The frontier file.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct Frontier {
    /// The driver it was measured on.
    pub renderer: String,
    /// The groups.
    #[serde(rename = "group", default)]
    pub groups: Vec<Group>,
}

/// What `render --max-rmse` changed in a scene.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Choice {
    /// The shading model chosen for the scene.
    pub shading: ShadingModel,
    /// (object index, segments) for each sphere or torus retessellated.
    pub segments: Vec<(usize, u32)>,
    /// The predicted RMSE of the worst object, LSB.
    pub predicted_rmse: f64,
    /// Whether every object met the budget (else the most accurate measured was taken).
    pub within_budget: bool,
}

impl Frontier {
    /// The frontier built into the binary (`assets/frontier.toml` at build time).
    pub(crate) fn builtin() -> Self {
        Frontier::parse(BUILTIN, Path::new("assets/frontier.toml (built in)"))
            .expect("the built-in frontier parses")
    }

    /// Reads a frontier file.
    pub(crate) fn load(path: &Path) -> Result<Self> {
        let bytes = crate::files::read_bounded(path, crate::files::MAX_TEXT_FILE_BYTES)?;
        let text = String::from_utf8(bytes).map_err(|_| Error::Scene {
            path: path.into(),
            message: "not UTF-8 text".into(),
        })?;
        Frontier::parse(&text, path)
    }

    /// Parses frontier TOML; `label` names it in errors.
    pub(crate) fn parse(text: &str, label: &Path) -> Result<Self> {
        toml::from_str(text).map_err(|e| Error::Scene {
            path: label.into(),
            message: e.message().to_owned(),
        })
    }

    /// The sweep's sphere and torus points as a frontier, its Pareto points marked.
    pub(crate) fn from_sweep(renderer: &str, points: &[SweepPoint]) -> Self {
        let mut groups: Vec<Group> = Vec::new();
        for p in points.iter().filter(|p| p.model.tessellated()) {
            let key = (p.model.name(), p.width, p.height, p.reflection);
            let group = match groups
                .iter_mut()
                .position(|g| (g.primitive.as_str(), g.width, g.height, g.reflection) == key)
            {
                Some(i) => &mut groups[i],
                None => {
                    groups.push(Group {
                        primitive: p.model.name().to_owned(),
                        width: p.width,
                        height: p.height,
                        reflection: p.reflection,
                        points: Vec::new(),
                    });
                    groups.last_mut().expect("just pushed")
                }
            };
            group.points.push(Point {
                shading: p.shading,
                segments: p.segments,
                ms: p.median_ms(),
                rmse: p.metrics.rmse_lsb,
                frontier: false,
            });
        }
        for g in &mut groups {
            let te: Vec<(f64, f64)> = g.points.iter().map(|p| (p.ms, p.rmse)).collect();
            for (p, on) in g.points.iter_mut().zip(pareto(&te)) {
                p.frontier = on;
            }
        }
        Frontier {
            renderer: renderer.to_owned(),
            groups,
        }
    }

    /// The file's text: one line per point.
    pub(crate) fn to_toml(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(
            s,
            "# Written by `blinn-phong bench` (scripts/benchmarks.sh): median frame time (ms) and\n\
             # RMSE (LSB) against the analytic primitive for each shading model and tessellation\n\
             # (segments; rings = segments / 2). `render --max-rmse X` tries the points cheapest\n\
             # first by these times, measuring each on the scene; where it cannot measure (meshes,\n\
             # other shader sets), it takes the cheapest point within X from the group of the\n\
             # scene's primitive, reflection model and nearest size."
        );
        let _ = writeln!(s, "renderer = {:?}", self.renderer);
        for g in &self.groups {
            let _ = writeln!(
                s,
                "\n[[group]]\nprimitive = {:?}\nwidth = {}\nheight = {}\nreflection = \"{}\"\npoints = [",
                g.primitive, g.width, g.height, g.reflection
            );
            for p in &g.points {
                let _ = writeln!(
                    s,
                    "    {{ shading = \"{}\", segments = {}, ms = {:.4}, rmse = {:.4}, frontier = {} }},",
                    p.shading, p.segments, p.ms, p.rmse, p.frontier
                );
            }
            let _ = writeln!(s, "]");
        }
        s
    }

    /// The group of `primitive` under `reflection` measured at the size nearest `size` (by
    /// pixel count, in ratio).
    pub(crate) fn group(
        &self,
        primitive: &str,
        reflection: ReflectionModel,
        (w, h): (u32, u32),
    ) -> Option<&Group> {
        let pixels = f64::from(w) * f64::from(h);
        self.groups
            .iter()
            .filter(|g| g.primitive == primitive && g.reflection == reflection)
            .min_by(|a, b| {
                let d = |g: &Group| {
                    (f64::from(g.width) * f64::from(g.height) / pixels)
                        .ln()
                        .abs()
                };
                d(a).total_cmp(&d(b))
            })
    }

    /// The scene's spheres and tori that this file has a group for (their primitive, the
    /// scene's reflection model, the nearest size): (object index, model, group).
    pub(crate) fn tessellated(&self, scene: &Scene) -> Vec<(usize, Model, &Group)> {
        let size = (scene.output.width, scene.output.height);
        let reflection = scene.render.reflection;
        scene
            .objects
            .iter()
            .enumerate()
            .filter_map(|(i, o)| {
                let model = match o.shape {
                    Shape::Sphere { .. } => Model::Sphere,
                    Shape::Torus { .. } => Model::Torus,
                    _ => return None,
                };
                Some((i, model, self.group(model.name(), reflection, size)?))
            })
            .collect()
    }

    /// Picks the shading model and each sphere's and torus's tessellation for `scene` so
    /// that every such object's measured RMSE is within `max_rmse` at the least total frame
    /// time, and applies them. The shading model is scene-wide: every shading that lets
    /// every object meet the budget is tried and the cheapest sum taken. Where no
    /// measured configuration meets the budget, each object gets its most accurate one
    /// (under the shading model that is most accurate overall), and `within_budget` is
    /// false. `None` when the scene has no sphere or torus, or the file has no group for
    /// them.
    pub(crate) fn apply(&self, scene: &mut Scene, max_rmse: f64) -> Option<Choice> {
        let objects = self.tessellated(scene);
        if objects.is_empty() {
            return None;
        }
        let shadings = [
            ShadingModel::Flat,
            ShadingModel::Gouraud,
            ShadingModel::Phong,
        ];
        // (total ms, shading, per-object point) for every shading all objects can meet.
        let mut best: Option<(f64, ShadingModel, Vec<&Point>)> = None;
        for shading in shadings {
            let picks: Option<Vec<&Point>> = objects
                .iter()
                .map(|(_, _, g)| {
                    g.points
                        .iter()
                        .filter(|p| p.shading == shading && p.rmse <= max_rmse)
                        .min_by(|a, b| a.ms.total_cmp(&b.ms))
                })
                .collect();
            if let Some(picks) = picks {
                let total: f64 = picks.iter().map(|p| p.ms).sum();
                if best.as_ref().is_none_or(|b| total < b.0) {
                    best = Some((total, shading, picks));
                }
            }
        }
        let within_budget = best.is_some();
        let (shading, picks) = match best {
            Some((_, s, p)) => (s, p),
            None => {
                // The shading whose worst object's best error is smallest.
                let most_accurate = |shading: ShadingModel| -> Option<Vec<&Point>> {
                    objects
                        .iter()
                        .map(|(_, _, g)| {
                            g.points
                                .iter()
                                .filter(|p| p.shading == shading)
                                .min_by(|a, b| a.rmse.total_cmp(&b.rmse))
                        })
                        .collect()
                };
                let worst = |p: &[&Point]| p.iter().map(|p| p.rmse).fold(0.0, f64::max);
                shadings
                    .into_iter()
                    .filter_map(|s| most_accurate(s).map(|p| (s, p)))
                    .min_by(|a, b| worst(&a.1).total_cmp(&worst(&b.1)))?
            }
        };
        scene.render.shading = shading;
        let mut segments = Vec::new();
        for ((i, model, _), p) in objects.iter().zip(&picks) {
            let rings = rings_for(*model, p.segments);
            match &mut scene.objects[*i].shape {
                Shape::Sphere {
                    segments: s,
                    rings: r,
                }
                | Shape::Torus {
                    segments: s,
                    rings: r,
                    ..
                } => {
                    *s = p.segments;
                    *r = rings;
                }
                _ => {}
            }
            segments.push((*i, p.segments));
        }
        Some(Choice {
            shading,
            segments,
            predicted_rmse: picks.iter().map(|p| p.rmse).fold(0.0, f64::max),
            within_budget,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pareto_keeps_only_undominated_points() {
        let pts = [
            (1.0, 10.0),
            (2.0, 5.0),
            (2.5, 6.0),
            (3.0, 1.0),
            (3.0, 1.0),
            (4.0, 1.0),
        ];
        assert_eq!(
            pareto(&pts),
            vec![true, true, false, true, true, false],
            "equal points both stay; a slower point with the same error goes"
        );
        assert_eq!(cheapest_within(&pts, 5.5), Some(1));
        assert_eq!(cheapest_within(&pts, 0.5), None);
    }

    fn sample() -> Frontier {
        Frontier::parse(
            r#"
            renderer = "test"
            [[group]]
            primitive = "sphere"
            width = 256
            height = 256
            reflection = "blinn-phong"
            points = [
                { shading = "flat", segments = 64, ms = 1.0, rmse = 3.0 },
                { shading = "gouraud", segments = 32, ms = 1.2, rmse = 1.5 },
                { shading = "phong", segments = 16, ms = 2.0, rmse = 0.8 },
                { shading = "phong", segments = 64, ms = 2.5, rmse = 0.3 },
            ]
            [[group]]
            primitive = "sphere"
            width = 1024
            height = 768
            reflection = "blinn-phong"
            points = [ { shading = "phong", segments = 128, ms = 9.0, rmse = 0.2 } ]
            "#,
            Path::new("test"),
        )
        .unwrap()
    }

    #[test]
    fn the_builtin_frontier_parses_and_round_trips() {
        let f = Frontier::builtin();
        assert_eq!(
            Frontier::parse(&f.to_toml(), Path::new("again")).unwrap(),
            f
        );
        let s = sample();
        assert_eq!(
            Frontier::parse(&s.to_toml(), Path::new("again")).unwrap(),
            s
        );
    }

    #[test]
    fn apply_picks_the_cheapest_within_budget() {
        let f = sample();
        let mut scene = crate::lab::accuracy::sphere_scene(8, ShadingModel::Flat, 300).unwrap();
        let c = f.apply(&mut scene, 2.0).unwrap();
        assert_eq!(
            (c.shading, c.segments.clone()),
            (ShadingModel::Gouraud, vec![(0, 32)])
        );
        assert!(c.within_budget);
        assert_eq!(scene.render.shading, ShadingModel::Gouraud);
        assert!(matches!(
            scene.objects[0].shape,
            Shape::Sphere {
                segments: 32,
                rings: 16
            }
        ));
        // Out of reach: the most accurate point, flagged.
        let c = f.apply(&mut scene, 0.01).unwrap();
        assert_eq!(
            (c.shading, c.segments[0].1, c.within_budget),
            (ShadingModel::Phong, 64, false)
        );
        // A large image takes the nearest group.
        scene.output.width = 2000;
        scene.output.height = 1000;
        let c = f.apply(&mut scene, 1.0).unwrap();
        assert_eq!(c.segments[0].1, 128);
    }

    #[test]
    fn no_primitive_no_choice() {
        let mut scene = Scene::bundled_default();
        assert_eq!(sample().apply(&mut scene, 1.0), None);
    }
}
