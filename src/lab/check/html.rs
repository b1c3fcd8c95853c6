//! The HTML report: one page that works offline (no external scripts, styles or fonts),
//! with the images beside it. A summary table sorted worst first, then per scene the
//! baseline, the actual image, the difference map with the worst region marked, and a
//! slider between baseline and actual.

use std::fmt::Write as _;
use std::path::Path;

use image::RgbaImage;

use super::junit::escape;
use super::{Outcome, Region, Summary, Verdict, worst_region};
use crate::error::{Error, Result};
use crate::lab::compare::{CompareOptions, difference_map};

const STYLE: &str = "body{font-family:sans-serif;margin:1.5em;color:#222}\
table{border-collapse:collapse}td,th{border:1px solid #bbb;padding:2px 8px;text-align:right}\
th,td:first-child,td:nth-child(2),td:nth-child(3){text-align:left}\
tr.pass td:nth-child(2){color:#070}tr.fail td:nth-child(2),tr.error td:nth-child(2){color:#b00;font-weight:bold}\
section{border-top:1px solid #ccc;margin-top:1.5em}figure{display:inline-block;margin:0 1em 1em 0;vertical-align:top}\
img{image-rendering:pixelated;display:block}.frame{position:relative;display:inline-block}\
.mark{position:absolute;border:2px solid #0f0;box-sizing:border-box}\
.compare{position:relative;display:inline-block}.compare img.top{position:absolute;left:0;top:0;clip-path:inset(0 0 0 var(--pos,50%))}\
input.slide{display:block}";

const SCRIPT: &str = "document.querySelectorAll('input.slide').forEach(function(s){\
s.addEventListener('input',function(){\
s.parentNode.querySelector('.compare').style.setProperty('--pos',s.value+'%');});});";

/// The file names of a scene's images beside the page.
struct Files {
    baseline: Option<String>,
    actual: Option<String>,
    diff: Option<(String, u32, Option<Region>)>,
}

/// Writes `index` (an `.html` path) and each scene's images beside it, atomically.
pub(crate) fn write(index: &Path, outcomes: &[Outcome]) -> Result<()> {
    let dir = match index.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
    let mut files = Vec::with_capacity(outcomes.len());
    for o in outcomes {
        let save = |kind: &str, image: &RgbaImage| -> Result<String> {
            let name = format!("{}.{kind}.png", o.name);
            crate::output::write_png(&dir.join(&name), image)?;
            Ok(name)
        };
        let baseline = o
            .baseline
            .as_ref()
            .map(|b| save("baseline", b))
            .transpose()?;
        let actual = o.actual.as_ref().map(|a| save("actual", a)).transpose()?;
        let diff = match (&o.baseline, &o.actual) {
            (Some(b), Some(a)) if b.dimensions() == a.dimensions() => {
                let opts = CompareOptions {
                    background: Some(o.background),
                    mask: None,
                };
                let map = difference_map(b, a, &opts);
                let height = map.height();
                Some((
                    save("diff", &map)?,
                    height,
                    worst_region(b, a, o.background),
                ))
            }
            _ => None,
        };
        files.push(Files {
            baseline,
            actual,
            diff,
        });
    }
    let page = page(outcomes, &files);
    crate::output::write_atomically(index, page.as_bytes())
}

/// `name` for a `src` attribute: every byte but letters, digits and `._-` percent-encoded.
fn url(name: &str) -> String {
    let mut out = String::new();
    for b in name.bytes() {
        if b.is_ascii_alphanumeric() || b"._-".contains(&b) {
            out.push(b as char);
        } else {
            let _ = write!(out, "%{b:02X}");
        }
    }
    out
}

/// The width images are shown at: small ones enlarged (by a whole factor, pixelated) to
/// about 320 pixels, so that a difference of a few pixels can be seen.
fn shown_width(o: &Outcome) -> u32 {
    let w = o
        .actual
        .as_ref()
        .or(o.baseline.as_ref())
        .map_or(0, |i| i.width());
    w * (320 / w.max(1)).max(1)
}

fn figure(caption: &str, name: &str, width: u32) -> String {
    format!(
        "<figure><figcaption>{caption}</figcaption><img src=\"{}\" width=\"{width}\" \
         alt=\"{caption}\"></figure>",
        url(name)
    )
}

/// The page for `outcomes` (in any order; the page sorts them worst first).
fn page(outcomes: &[Outcome], files: &[Files]) -> String {
    let mut order: Vec<usize> = (0..outcomes.len()).collect();
    order.sort_by(|&i, &j| {
        let (a, b) = (outcomes[i].severity(), outcomes[j].severity());
        b.0.cmp(&a.0)
            .then(b.1.total_cmp(&a.1))
            .then(outcomes[i].name.cmp(&outcomes[j].name))
    });
    let s = Summary::of(outcomes);
    let mut h = String::new();
    let _ = write!(
        h,
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\
         <title>blinn-phong check: {} of {} passed</title><style>{STYLE}</style></head><body>\n\
         <h1>blinn-phong check</h1>\n<p id=\"summary\"><span id=\"tests\">{}</span> scenes: \
         <span id=\"passed\">{}</span> passed, <span id=\"failures\">{}</span> failed \
         (<span id=\"missing\">{}</span> without a baseline), <span id=\"errors\">{}</span> \
         errors.</p>\n<table id=\"scenes\"><tr><th>scene</th><th>result</th><th>decided by</th>\
         <th>max LSB</th><th>share &gt; 1 LSB</th><th>share &gt; 2 LSB</th><th>RMSE (LSB)</th>\
         <th>FLIP mean</th><th>coverage mismatches</th></tr>\n",
        s.passed, s.scenes, s.scenes, s.passed, s.failed, s.missing, s.errors
    );
    for &i in &order {
        summary_row(&mut h, &outcomes[i]);
    }
    h.push_str("</table>\n");
    for &i in &order {
        scene_section(&mut h, &outcomes[i], &files[i]);
    }
    let _ = write!(h, "<script>{SCRIPT}</script>\n</body></html>\n");
    h
}

fn summary_row(h: &mut String, o: &Outcome) {
    let class = match o.verdict {
        Verdict::Pass => "pass",
        Verdict::Error(_) => "error",
        _ => "fail",
    };
    let figures = match &o.metrics {
        Some(m) => format!(
            "<td>{}</td><td>{:.6}</td><td>{:.6}</td><td>{:.4}</td><td>{:.6}</td><td>{}</td>",
            m.max_abs_lsb,
            m.share_over_1_lsb,
            m.share_over_2_lsb,
            m.rmse_lsb,
            m.flip_mean,
            m.coverage_mismatches
        ),
        None => "<td></td>".repeat(6),
    };
    let _ = writeln!(
        h,
        "<tr class=\"{class}\"><td><a href=\"#scene-{id}\">{name}</a></td><td>{}</td><td>{}</td>{figures}</tr>",
        o.label(),
        escape(&o.reason()),
        id = url(&o.name),
        name = escape(&o.name),
    );
}

fn scene_section(h: &mut String, o: &Outcome, f: &Files) {
    let _ = writeln!(
        h,
        "<section id=\"scene-{}\"><h2>{} &mdash; {}</h2><p>{}</p><p>scene {}, baseline {}</p>",
        url(&o.name),
        escape(&o.name),
        o.label(),
        escape(&o.reason()),
        escape(&o.scene.display().to_string()),
        escape(&o.baseline_path.display().to_string()),
    );
    let width = shown_width(o);
    if let Some(b) = &f.baseline {
        h.push_str(&figure("baseline", b, width));
    }
    if let Some(a) = &f.actual {
        h.push_str(&figure("actual", a, width));
    }
    if let Some((d, height, region)) = &f.diff {
        let mark = match (region, &o.actual) {
            (Some(r), Some(a)) => {
                let pct = |v: u32, of: u32| 100.0 * f64::from(v) / f64::from(of);
                format!(
                    "<div class=\"mark\" title=\"worst region: {}x{} at ({}, {})\" \
                     style=\"left:{:.3}%;top:{:.3}%;width:{:.3}%;height:{:.3}%\"></div>",
                    r.width,
                    r.height,
                    r.x,
                    r.y,
                    pct(r.x, a.width()),
                    pct(r.y, *height),
                    pct(r.width, a.width()),
                    pct(r.height, *height)
                )
            }
            _ => String::new(),
        };
        let caption = match region {
            Some(r) => format!(
                "difference (scaled to the maximum); worst region {}x{} at ({}, {}) marked",
                r.width, r.height, r.x, r.y
            ),
            None => "difference: none".to_owned(),
        };
        let _ = write!(
            h,
            "<figure><figcaption>{caption}</figcaption><div class=\"frame\">\
             <img src=\"{}\" width=\"{width}\" alt=\"difference\">{mark}</div></figure>",
            url(d)
        );
    }
    if let (Some(b), Some(a)) = (&f.baseline, &f.actual) {
        let _ = write!(
            h,
            "<figure><figcaption>slide: baseline (left) | actual (right)</figcaption>\
             <div class=\"compare\"><img src=\"{}\" width=\"{width}\" alt=\"baseline\">\
             <img class=\"top\" src=\"{}\" width=\"{width}\" alt=\"actual\"></div>\
             <input class=\"slide\" style=\"width:{width}px\" type=\"range\" min=\"0\" max=\"100\" value=\"50\" \
             aria-label=\"baseline or actual\"></figure>",
            url(b),
            url(a)
        );
    }
    h.push_str("</section>\n");
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_percent_encoded_for_links() {
        assert_eq!(url("a b/c.png"), "a%20b%2Fc.png");
        assert_eq!(url("torus-2_x.png"), "torus-2_x.png");
    }
}
