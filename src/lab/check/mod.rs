//! Image tests against baselines (`blinn-phong check`): the tolerances, the verdict on one
//! scene, and the writers of the JUnit XML and the HTML report.
//!
//! A scene passes when every limit holds for the [`Metrics`] of its render against its
//! baseline. The default limits ([`Limits::DEFAULT`]) are set from the differences measured
//! between Mesa's llvmpipe and softpipe on the bundled scenes (`scripts/driver-tolerances.py`,
//! quoted in docs/CHECK.md), with a margin; they are overridden globally by flags and per
//! scene by the manifest `check.toml` in the baseline folder ([`manifest`]).

pub(crate) mod html;
pub(crate) mod junit;
pub(crate) mod manifest;

use std::path::PathBuf;
use std::time::Duration;

use image::RgbaImage;
use serde::Deserialize;

use crate::error::{Error, Result};
use crate::lab::compare::{CompareOptions, Metrics, classify, max_channel_diff};

/// The largest value each metric may take; `None`: not judged. The field names are the
/// [`Metrics`] field names (and the manifest's keys).
#[derive(Debug, Clone, Copy, PartialEq, Default, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub(crate) struct Limits {
    pub max_abs_lsb: Option<u8>,
    pub share_over_1_lsb: Option<f64>,
    pub share_over_2_lsb: Option<f64>,
    pub rmse_lsb: Option<f64>,
    pub flip_mean: Option<f64>,
    pub coverage_mismatches: Option<usize>,
}

impl Limits {
    /// The defaults: what holds between llvmpipe and softpipe on every bundled scene but one
    /// (a softpipe defect, docs/CHECK.md), with a margin of at least 2x over the largest
    /// measured value. `max_abs_lsb` is not judged: a single pixel on a texel or face edge
    /// differed by up to 119 LSB between the two drivers.
    pub(crate) const DEFAULT: Limits = Limits {
        max_abs_lsb: None,
        share_over_1_lsb: Some(0.002),
        share_over_2_lsb: Some(0.001),
        rmse_lsb: Some(2.0),
        flip_mean: Some(0.02),
        coverage_mismatches: Some(16),
    };

    /// These limits with each one that `over` sets replaced.
    pub(crate) fn overlay(self, over: &Limits) -> Limits {
        Limits {
            max_abs_lsb: over.max_abs_lsb.or(self.max_abs_lsb),
            share_over_1_lsb: over.share_over_1_lsb.or(self.share_over_1_lsb),
            share_over_2_lsb: over.share_over_2_lsb.or(self.share_over_2_lsb),
            rmse_lsb: over.rmse_lsb.or(self.rmse_lsb),
            flip_mean: over.flip_mean.or(self.flip_mean),
            coverage_mismatches: over.coverage_mismatches.or(self.coverage_mismatches),
        }
    }

    /// Fails unless every fractional limit is a finite number >= 0 (shares and FLIP at most
    /// 1); `what` prefixes the name of the limit in the error (a flag or a manifest table).
    pub(crate) fn validate(&self, what: &str) -> Result<()> {
        let checks = [
            ("share_over_1_lsb", self.share_over_1_lsb, 1.0),
            ("share_over_2_lsb", self.share_over_2_lsb, 1.0),
            ("rmse_lsb", self.rmse_lsb, f64::INFINITY),
            ("flip_mean", self.flip_mean, 1.0),
        ];
        for (name, value, top) in checks {
            let Some(v) = value else { continue };
            if !(v.is_finite() && (0.0..=top).contains(&v)) {
                let range = if top.is_finite() {
                    format!("between 0 and {top}")
                } else {
                    ">= 0".to_owned()
                };
                return Err(Error::invalid(
                    format!("{what}{name}"),
                    format!("must be a number {range}, got {v}"),
                ));
            }
        }
        Ok(())
    }

    /// Each judged metric: its name, its value in `m`, its limit, and how each is written.
    fn rows(&self, m: &Metrics) -> Vec<Check> {
        let mut rows = Vec::new();
        let mut push = |metric, value: f64, limit: Option<f64>, digits| {
            if let Some(limit) = limit {
                rows.push(Check {
                    metric,
                    value,
                    limit,
                    digits,
                });
            }
        };
        push(
            "max_abs_lsb",
            f64::from(m.max_abs_lsb),
            self.max_abs_lsb.map(f64::from),
            0,
        );
        push(
            "share_over_1_lsb",
            m.share_over_1_lsb,
            self.share_over_1_lsb,
            6,
        );
        push(
            "share_over_2_lsb",
            m.share_over_2_lsb,
            self.share_over_2_lsb,
            6,
        );
        push("rmse_lsb", m.rmse_lsb, self.rmse_lsb, 4);
        push("flip_mean", m.flip_mean, self.flip_mean, 6);
        push(
            "coverage_mismatches",
            m.coverage_mismatches as f64,
            self.coverage_mismatches.map(|c| c as f64),
            0,
        );
        rows
    }
}

/// One metric against its limit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Check {
    /// The metric's name (a [`Metrics`] field).
    pub metric: &'static str,
    pub value: f64,
    pub limit: f64,
    /// Decimals the value is written with.
    pub digits: usize,
}

impl Check {
    pub(crate) fn holds(&self) -> bool {
        self.value <= self.limit
    }

    /// `value / limit`: above 1 when the check fails (infinite for a value over a limit of 0).
    pub(crate) fn ratio(&self) -> f64 {
        if self.limit > 0.0 {
            self.value / self.limit
        } else if self.value > 0.0 {
            f64::INFINITY
        } else {
            0.0
        }
    }

    /// `rmse_lsb 3.2100 > 2` (or `<=` when it holds).
    pub(crate) fn describe(&self) -> String {
        let op = if self.holds() { "<=" } else { ">" };
        format!(
            "{} {:.*} {op} {}",
            self.metric, self.digits, self.value, self.limit
        )
    }
}

/// What became of one scene.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Verdict {
    /// Every limit holds.
    Pass,
    /// At least one limit does not hold (the failing ones are in [`Outcome::checks`]), or
    /// the baseline has another size.
    Fail,
    /// There is no baseline.
    Missing,
    /// The scene did not render, or its baseline could not be read.
    Error(String),
}

/// The result of one scene, for the console line, the JUnit file and the report.
#[derive(Debug, Clone)]
pub(crate) struct Outcome {
    /// The scene's file stem (the baseline is `<stem>.png`).
    pub name: String,
    pub scene: PathBuf,
    pub baseline_path: PathBuf,
    pub verdict: Verdict,
    /// The metrics, when both images exist and have one size.
    pub metrics: Option<Metrics>,
    /// Each judged metric against its limit.
    pub checks: Vec<Check>,
    /// Why a baseline of another size fails.
    pub size_mismatch: Option<String>,
    /// Rendering and comparing.
    pub time: Duration,
    pub actual: Option<RgbaImage>,
    pub baseline: Option<RgbaImage>,
    /// The scene's background (what marks uncovered pixels).
    pub background: [u8; 3],
    /// Whether `--update` wrote this scene's baseline.
    pub updated: bool,
}

impl Outcome {
    /// The scene's outcome from its render (or the error that stopped it) and its baseline
    /// (`None` when there is none, or the error reading it).
    pub(crate) fn judge(
        mut self,
        baseline: Option<Result<RgbaImage>>,
        limits: &Limits,
    ) -> Result<Outcome> {
        let Some(actual) = &self.actual else {
            return Ok(self);
        };
        let baseline = match baseline {
            None => {
                self.verdict = Verdict::Missing;
                return Ok(self);
            }
            Some(Err(e)) => {
                self.verdict = Verdict::Error(format!("baseline {e}"));
                return Ok(self);
            }
            Some(Ok(b)) => b,
        };
        if baseline.dimensions() != actual.dimensions() {
            self.size_mismatch = Some(format!(
                "image size {}x{} != baseline {}x{}",
                actual.width(),
                actual.height(),
                baseline.width(),
                baseline.height()
            ));
            self.verdict = Verdict::Fail;
        } else {
            let opts = CompareOptions {
                background: Some(self.background),
                mask: None,
            };
            let m = crate::lab::compare::compare(&baseline, actual, &opts)?;
            self.checks = limits.rows(&m);
            self.metrics = Some(m);
            self.verdict = if self.checks.iter().all(Check::holds) {
                Verdict::Pass
            } else {
                Verdict::Fail
            };
        }
        self.baseline = Some(baseline);
        Ok(self)
    }

    /// The checks that fail.
    pub(crate) fn failures(&self) -> impl Iterator<Item = &Check> {
        self.checks.iter().filter(|c| !c.holds())
    }

    /// The check closest to (or furthest past) its limit.
    pub(crate) fn closest(&self) -> Option<&Check> {
        self.checks
            .iter()
            .max_by(|a, b| a.ratio().total_cmp(&b.ratio()))
    }

    /// How bad it is, for sorting worst first: errors, then failures by their worst ratio
    /// over the limit, missing baselines, then passes by how close they came.
    pub(crate) fn severity(&self) -> (u8, f64) {
        let ratio = self.closest().map_or(0.0, Check::ratio);
        match self.verdict {
            Verdict::Error(_) => (3, 0.0),
            Verdict::Fail if self.size_mismatch.is_some() => (2, f64::INFINITY),
            Verdict::Fail => (2, ratio),
            Verdict::Missing => (1, 0.0),
            Verdict::Pass => (0, ratio),
        }
    }

    /// `pass`, `FAIL`, `MISSING` or `ERROR`.
    pub(crate) fn label(&self) -> &'static str {
        match self.verdict {
            Verdict::Pass => "pass",
            Verdict::Fail => "FAIL",
            Verdict::Missing => "MISSING",
            Verdict::Error(_) => "ERROR",
        }
    }

    /// The figures that decided the verdict: each failing metric with its value and limit,
    /// or for a pass the metric closest to its limit.
    pub(crate) fn reason(&self) -> String {
        let mut reason = match &self.verdict {
            Verdict::Error(e) => e.clone(),
            Verdict::Missing => format!("no baseline {}", self.baseline_path.display()),
            Verdict::Fail => match &self.size_mismatch {
                Some(s) => s.clone(),
                None => self
                    .failures()
                    .map(Check::describe)
                    .collect::<Vec<_>>()
                    .join("; "),
            },
            Verdict::Pass => match self.closest() {
                Some(c) if c.ratio() > 0.0 => format!("closest: {}", c.describe()),
                Some(_) => "no difference".to_owned(),
                None => "no limits".to_owned(),
            },
        };
        if self.updated {
            reason.push_str(" (baseline updated)");
        }
        reason
    }

    /// The console line: `FAIL  torus  rmse_lsb 3.2100 > 2`.
    pub(crate) fn line(&self) -> String {
        format!("{:<7} {}  {}", self.label(), self.name, self.reason())
    }
}

/// Counts over all scenes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub(crate) struct Summary {
    pub scenes: usize,
    pub passed: usize,
    /// Failed or missing (a missing baseline is a failure).
    pub failed: usize,
    pub missing: usize,
    pub errors: usize,
}

impl Summary {
    pub(crate) fn of(outcomes: &[Outcome]) -> Summary {
        let mut s = Summary {
            scenes: outcomes.len(),
            ..Summary::default()
        };
        for o in outcomes {
            match o.verdict {
                Verdict::Pass => s.passed += 1,
                Verdict::Fail => s.failed += 1,
                Verdict::Missing => {
                    s.failed += 1;
                    s.missing += 1;
                }
                Verdict::Error(_) => s.errors += 1,
            }
        }
        s
    }
}

/// A rectangle on the image, in pixels.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Region {
    pub x: u32,
    pub y: u32,
    pub width: u32,
    pub height: u32,
}

/// The square block of the image (side about a tenth of the smaller dimension, at least 4
/// pixels) where the difference is largest: the sum over its pixels of the largest channel
/// difference, a coverage mismatch counting 255. `None` when the images are equal (over
/// their RGB) or differ in size.
pub(crate) fn worst_region(a: &RgbaImage, b: &RgbaImage, background: [u8; 3]) -> Option<Region> {
    if a.dimensions() != b.dimensions() {
        return None;
    }
    let (w, h) = a.dimensions();
    let side = (w.min(h) / 10).max(4);
    let (cols, rows) = (w.div_ceil(side), h.div_ceil(side));
    let mut sums = vec![0u64; (cols * rows) as usize];
    for (x, y, pa) in a.enumerate_pixels() {
        let pb = b.get_pixel(x, y);
        let d = match classify(pa, pb, false, Some(background)) {
            crate::lab::compare::PixelClass::Mismatch => 255,
            _ => max_channel_diff(pa, pb),
        };
        sums[((y / side) * cols + x / side) as usize] += u64::from(d);
    }
    let (index, &best) = sums
        .iter()
        .enumerate()
        .max_by_key(|&(i, s)| (*s, std::cmp::Reverse(i)))?;
    if best == 0 {
        return None;
    }
    let (cx, cy) = (index as u32 % cols, index as u32 / cols);
    let (x, y) = (cx * side, cy * side);
    Some(Region {
        x,
        y,
        width: side.min(w - x),
        height: side.min(h - y),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use image::Rgba;

    fn metrics() -> Metrics {
        Metrics {
            max_abs_lsb: 7,
            rmse_lsb: 0.5,
            psnr_db: 54.0,
            share_over_1_lsb: 0.0005,
            share_over_2_lsb: 0.0004,
            coverage_mismatches: 3,
            compared_pixels: 10_000,
            masked_pixels: 0,
            flip_mean: 0.001,
        }
    }

    #[test]
    fn defaults_judge_every_metric_but_the_maximum() {
        let rows = Limits::DEFAULT.rows(&metrics());
        let names: Vec<_> = rows.iter().map(|c| c.metric).collect();
        assert_eq!(
            names,
            [
                "share_over_1_lsb",
                "share_over_2_lsb",
                "rmse_lsb",
                "flip_mean",
                "coverage_mismatches"
            ]
        );
        assert!(rows.iter().all(Check::holds));
    }

    #[test]
    fn overlay_replaces_only_what_is_set() {
        let over = Limits {
            max_abs_lsb: Some(3),
            rmse_lsb: Some(0.25),
            ..Limits::default()
        };
        let l = Limits::DEFAULT.overlay(&over);
        assert_eq!(l.max_abs_lsb, Some(3));
        assert_eq!(l.rmse_lsb, Some(0.25));
        assert_eq!(l.flip_mean, Limits::DEFAULT.flip_mean);
        let rows = l.rows(&metrics());
        let failing: Vec<String> = rows
            .iter()
            .filter(|c| !c.holds())
            .map(Check::describe)
            .collect();
        assert_eq!(failing, ["max_abs_lsb 7 > 3", "rmse_lsb 0.5000 > 0.25"]);
    }

    #[test]
    fn ratios() {
        let c = |value, limit| Check {
            metric: "m",
            value,
            limit,
            digits: 0,
        };
        assert_eq!(c(3.0, 2.0).ratio(), 1.5);
        assert_eq!(c(1.0, 0.0).ratio(), f64::INFINITY);
        assert_eq!(c(0.0, 0.0).ratio(), 0.0);
        assert!(c(0.0, 0.0).holds());
        assert!(!c(1.0, 0.0).holds());
    }

    #[test]
    fn invalid_limits_are_named() {
        for (l, name) in [
            (
                Limits {
                    rmse_lsb: Some(f64::NAN),
                    ..Limits::default()
                },
                "rmse_lsb",
            ),
            (
                Limits {
                    share_over_1_lsb: Some(1.5),
                    ..Limits::default()
                },
                "share_over_1_lsb",
            ),
            (
                Limits {
                    flip_mean: Some(-0.1),
                    ..Limits::default()
                },
                "flip_mean",
            ),
        ] {
            let e = l.validate("x.").unwrap_err().to_string();
            assert!(e.starts_with(&format!("x.{name}:")), "{e}");
        }
        Limits::DEFAULT.validate("").unwrap();
    }

    #[test]
    fn the_worst_region_holds_the_difference() {
        let a = RgbaImage::from_pixel(40, 30, Rgba([10, 10, 10, 255]));
        let mut b = a.clone();
        assert_eq!(worst_region(&a, &b, [0, 0, 0]), None);
        // Side: 30 / 10 = 3, at least 4. A small change at (25, 13) and a larger at (5, 5).
        b.put_pixel(25, 13, Rgba([30, 10, 10, 255]));
        b.put_pixel(5, 5, Rgba([10, 60, 10, 255]));
        let r = worst_region(&a, &b, [0, 0, 0]).unwrap();
        assert_eq!(
            r,
            Region {
                x: 4,
                y: 4,
                width: 4,
                height: 4
            }
        );
        // A coverage mismatch counts 255: it outweighs 50 LSB.
        b.put_pixel(38, 29, Rgba([0, 0, 0, 255]));
        let r = worst_region(&a, &b, [0, 0, 0]).unwrap();
        assert_eq!((r.x, r.y, r.width, r.height), (36, 28, 4, 2));
    }
}
