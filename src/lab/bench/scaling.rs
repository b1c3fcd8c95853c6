//! Scaling: frame time against triangle count (UV spheres of 1e2 to 1e7 triangles) and
//! against pixel count (the bunny from 128x96 to 4096x3072), with least-squares slopes on
//! log-log axes; peak memory (VmHWM) and GPU buffer bytes against triangle count.

use std::fmt::Write as _;
use std::path::Path;
use std::time::Duration;

use crate::backend::opengl::Renderer;
use crate::error::Result;
use crate::gl::ColorFormat;
use crate::lab::bench::plot::{self, Panel, SHADING_COLOURS, Series};
use crate::lab::bench::{FrameStats, Timing, ms, time_uploaded};
use crate::lab::markdown::{Align, Table};
use crate::scene::lighting::ShadingModel;
use crate::scene::load::LoadedScene;

/// One triangle-count point.
#[derive(Clone, Debug)]
pub(crate) struct TrianglePoint {
    /// Sphere segments (rings = segments / 2).
    pub segments: u32,
    /// Triangles.
    pub triangles: usize,
    /// Shading model.
    pub shading: ShadingModel,
    /// Frame times.
    pub frame: FrameStats,
    /// Vertex and index bytes on the GPU.
    pub gpu_bytes: usize,
    /// Peak resident memory of the process so far (VmHWM), bytes.
    pub peak_rss: Option<u64>,
    /// Resident memory with the scene uploaded (VmRSS), bytes.
    pub rss: Option<u64>,
}

/// One pixel-count point.
#[derive(Clone, Debug)]
pub(crate) struct PixelPoint {
    /// Image size.
    pub size: (u32, u32),
    /// Shading model.
    pub shading: ShadingModel,
    /// Frame times.
    pub frame: FrameStats,
}

/// `VmHWM` or `VmRSS` (or any `kB` line) of `/proc/self/status`, in bytes.
pub(crate) fn proc_status_bytes(key: &str) -> Option<u64> {
    let text = std::fs::read_to_string("/proc/self/status").ok()?;
    text.lines()
        .find_map(|l| l.strip_prefix(key)?.strip_prefix(':'))
        .and_then(|v| v.trim().strip_suffix("kB"))
        .and_then(|v| v.trim().parse::<u64>().ok())
        .map(|kb| kb * 1024)
}

/// Segments for about 1e2 .. 1e7 triangles in half-decade steps (`quick`: up to 1e4).
pub(crate) fn segment_steps(quick: bool) -> Vec<u32> {
    let all = [12, 20, 34, 58, 102, 180, 318, 566, 1002, 1780, 3164];
    if quick {
        all[..5].to_vec()
    } else {
        all.to_vec()
    }
}

fn timing(quick: bool, triangles: usize) -> Timing {
    if quick {
        return Timing::frames(1, 3);
    }
    Timing {
        warmup: 1,
        min_frames: if triangles > 2_000_000 { 3 } else { 5 },
        max_frames: 30,
        budget: Duration::from_millis(300),
    }
}

/// Frame time and memory against triangle count, at 1024x768 (`quick`: 256x192).
pub(crate) fn triangles(
    renderer: &mut Renderer,
    quick: bool,
    mut progress: impl FnMut(&str),
) -> Result<Vec<TrianglePoint>> {
    let size = if quick { (256, 192) } else { (1024, 768) };
    let mut out = Vec::new();
    for s in segment_steps(quick) {
        for shading in [ShadingModel::Gouraud, ShadingModel::Phong] {
            progress(&format!("sphere {s} segments, {shading}"));
            let mut scene = crate::lab::accuracy::sphere_scene(s, shading, size.0)?;
            scene.output.height = size.1;
            let loaded = LoadedScene::load(scene)?;
            let gpu = renderer.upload(&loaded, ColorFormat::Rgba8)?;
            let t = timing(quick, loaded.triangle_count());
            let (frame, _) = time_uploaded(renderer, &gpu, &t, None)?;
            out.push(TrianglePoint {
                segments: s,
                triangles: loaded.triangle_count(),
                shading,
                frame,
                gpu_bytes: gpu.gpu_bytes(),
                peak_rss: proc_status_bytes("VmHWM"),
                rss: proc_status_bytes("VmRSS"),
            });
        }
    }
    Ok(out)
}

/// Frame time against pixel count: the bunny at 128x96 to 4096x3072 (`quick`: to 512x384).
pub(crate) fn pixels(
    renderer: &mut Renderer,
    quick: bool,
    mut progress: impl FnMut(&str),
) -> Result<Vec<PixelPoint>> {
    let widths: &[u32] = if quick {
        &[128, 256, 512]
    } else {
        &[128, 256, 512, 1024, 2048, 4096]
    };
    let mut out = Vec::new();
    for &w in widths {
        for shading in [ShadingModel::Gouraud, ShadingModel::Phong] {
            let size = (w, w * 3 / 4);
            progress(&format!("bunny {}x{}, {shading}", size.0, size.1));
            let mut scene = crate::scene::Scene::bundled_default();
            scene.render.shading = shading;
            scene.output.width = size.0;
            scene.output.height = size.1;
            let loaded = LoadedScene::load(scene)?;
            let gpu = renderer.upload(&loaded, ColorFormat::Rgba8)?;
            let (frame, _) = time_uploaded(renderer, &gpu, &timing(quick, 0), None)?;
            out.push(PixelPoint {
                size,
                shading,
                frame,
            });
        }
    }
    Ok(out)
}

fn colour(s: ShadingModel) -> plot::Colour {
    match s {
        ShadingModel::Flat => SHADING_COLOURS[0],
        ShadingModel::Gouraud => SHADING_COLOURS[1],
        ShadingModel::Phong => SHADING_COLOURS[2],
    }
}

/// A slope line: `(slope, fitted series over the x range)`.
fn fit(points: &[(f64, f64)], label: &str, c: plot::Colour) -> Option<(f64, Series)> {
    let (slope, k) = plot::log_log_slope(points)?;
    let xs = points.iter().map(|p| p.0);
    let (lo, hi) = xs.fold((f64::INFINITY, 0.0f64), |(a, b), x| (a.min(x), b.max(x)));
    let line = [lo, hi].map(|x| (x, (k + slope * x.ln()).exp()));
    Some((
        slope,
        Series {
            label: format!("{label} fit, slope {slope:.2}"),
            colour: (c.0 / 2, c.1 / 2, c.2 / 2),
            points: line.to_vec(),
            line: true,
            marker: 0,
        },
    ))
}

/// A log-log panel of median frame time against `x` for Gouraud and Phong shading, with a
/// least-squares slope fitted from `threshold` up and written to `slopes`.
fn frame_time_panel(
    points: &[(ShadingModel, (f64, f64))],
    (threshold, threshold_label, x_name): (f64, &str, &str),
    title: &str,
    slopes: &mut String,
) -> Panel {
    let mut series = Vec::new();
    for shading in [ShadingModel::Gouraud, ShadingModel::Phong] {
        let pts: Vec<(f64, f64)> = points
            .iter()
            .filter(|(s, _)| *s == shading)
            .map(|(_, p)| *p)
            .collect();
        let upper: Vec<(f64, f64)> = pts.iter().copied().filter(|p| p.0 >= threshold).collect();
        let label = format!("{shading} >= {threshold_label}");
        if let Some((slope, line)) = fit(&upper, &label, colour(shading)) {
            let all = plot::log_log_slope(&pts).map_or(f64::NAN, |f| f.0);
            let _ = writeln!(
                slopes,
                "- frame time against {x_name}, {shading}: slope {all:.2} over all points, \
                 {slope:.2} from {threshold_label} {x_name} up"
            );
            series.push(line);
        }
        series.push(Series {
            label: shading.to_string(),
            colour: colour(shading),
            points: pts,
            line: true,
            marker: 4,
        });
    }
    Panel {
        title: title.into(),
        x_label: x_name.into(),
        y_label: "median frame time, ms".into(),
        log_x: true,
        log_y: true,
        series,
    }
}

/// The scaling section of `BENCHMARKS.md` and its chart (`scaling.png` in `out`).
pub(crate) fn report(
    tris: &[TrianglePoint],
    pix: &[PixelPoint],
    out: &Path,
    chart_link: &Path,
) -> Result<String> {
    let mut slopes = String::new();
    let mut panels = frame_time_panels(tris, pix, &mut slopes);
    panels.push(memory_panel(tris, &mut slopes));
    let chart = out.join("scaling.png");
    plot::draw(&chart, &panels, 3, (520, 400))?;
    let mut md = String::new();
    let _ = writeln!(
        md,
        "## Scaling\n\n\
         `blinn-phong bench --suite scaling`: median frame time (clear + draw + glFinish) of \
         a UV sphere from 1e2 to 1e7 triangles at 1024x768 (Gouraud and Phong, back faces \
         culled), and of the bunny from 128x96 to 4096x3072 pixels. Memory: peak resident \
         set (VmHWM of /proc/self/status, which only grows: the sizes run smallest first, \
         so each reading is the peak up to that size) and the vertex and index bytes \
         uploaded (`GpuScene::gpu_bytes`; llvmpipe keeps them in system memory, so they \
         are part of the RSS). Slopes are least-squares fits of log time on log count.\n\n\
         ![scaling]({})\n\n\
         Left: frame time against triangles; middle: against pixels; right: memory against \
         triangles (all log-log; darker lines are the fits).\n\n{slopes}",
        chart_link.join("scaling.png").display()
    );
    md.push('\n');
    md += &triangle_table(tris).render();
    md.push('\n');
    md += &pixel_table(pix).render();
    Ok(md)
}

/// Mebibytes.
fn mib(b: u64) -> f64 {
    b as f64 / (1024.0 * 1024.0)
}

/// Frame time against triangles, then against pixels; their slopes written to `slopes`.
fn frame_time_panels(
    tris: &[TrianglePoint],
    pix: &[PixelPoint],
    slopes: &mut String,
) -> Vec<Panel> {
    let mut panels = Vec::new();
    // Frame time against triangles, then against pixels.
    let by_triangles: Vec<(ShadingModel, (f64, f64))> = tris
        .iter()
        .map(|p| (p.shading, (p.triangles as f64, ms(p.frame.median))))
        .collect();
    panels.push(frame_time_panel(
        &by_triangles,
        (1e5, "1e5", "triangles"),
        "frame time against triangles (sphere, 1024x768)",
        slopes,
    ));
    let by_pixels: Vec<(ShadingModel, (f64, f64))> = pix
        .iter()
        .map(|p| {
            let pixels = f64::from(p.size.0) * f64::from(p.size.1);
            (p.shading, (pixels, ms(p.frame.median)))
        })
        .collect();
    panels.push(frame_time_panel(
        &by_pixels,
        (2e5, "2e5", "pixels"),
        "frame time against pixels (bunny)",
        slopes,
    ));
    panels
}

/// Memory against triangles (one shading: the mesh is the same); the GPU bytes' slope
/// written to `slopes`.
fn memory_panel(tris: &[TrianglePoint], slopes: &mut String) -> Panel {
    let mem: Vec<&TrianglePoint> = tris
        .iter()
        .filter(|p| p.shading == ShadingModel::Phong)
        .collect();
    let mut series = vec![Series {
        label: "GPU buffers".into(),
        colour: (148, 103, 189),
        points: mem
            .iter()
            .map(|p| (p.triangles as f64, mib(p.gpu_bytes as u64)))
            .collect(),
        line: true,
        marker: 4,
    }];
    if mem.iter().all(|p| p.peak_rss.is_some()) {
        series.push(Series {
            label: "peak RSS (VmHWM)".into(),
            colour: (140, 86, 75),
            points: mem
                .iter()
                .map(|p| (p.triangles as f64, mib(p.peak_rss.unwrap_or(0))))
                .collect(),
            line: true,
            marker: 4,
        });
    }
    let gpu_pts: Vec<(f64, f64)> = mem
        .iter()
        .filter(|p| p.triangles >= 100_000)
        .map(|p| (p.triangles as f64, p.gpu_bytes as f64))
        .collect();
    if let Some((slope, _)) = plot::log_log_slope(&gpu_pts) {
        let per_tri = mem
            .last()
            .map_or(0.0, |p| p.gpu_bytes as f64 / p.triangles as f64);
        let _ = writeln!(
            slopes,
            "- GPU buffer bytes against triangles: slope {slope:.2} from 1e5 up, \
             {per_tri:.1} bytes per triangle at the largest"
        );
    }
    Panel {
        title: "memory against triangles".into(),
        x_label: "triangles".into(),
        y_label: "MiB".into(),
        log_x: true,
        log_y: true,
        series,
    }
}

/// Every triangle-count point: frame time and memory.
fn triangle_table(tris: &[TrianglePoint]) -> Table {
    use Align::{Left, Right};
    let mut t = Table::new([
        ("segments", Right),
        ("triangles", Right),
        ("shading", Left),
        ("median ms", Right),
        ("GPU MiB", Right),
        ("peak RSS MiB", Right),
        ("RSS MiB", Right),
    ]);
    for p in tris {
        t.row([
            p.segments.to_string(),
            p.triangles.to_string(),
            p.shading.to_string(),
            format!("{:.3}", ms(p.frame.median)),
            format!("{:.1}", mib(p.gpu_bytes as u64)),
            p.peak_rss.map_or("-".into(), |b| format!("{:.0}", mib(b))),
            p.rss.map_or("-".into(), |b| format!("{:.0}", mib(b))),
        ]);
    }
    t
}

/// Every pixel-count point: frame time, and time per pixel.
fn pixel_table(pix: &[PixelPoint]) -> Table {
    use Align::{Left, Right};
    let mut t = Table::new([
        ("size", Left),
        ("pixels", Right),
        ("shading", Left),
        ("median ms", Right),
        ("ns per pixel", Right),
    ]);
    for p in pix {
        let n = f64::from(p.size.0) * f64::from(p.size.1);
        t.row([
            format!("{}x{}", p.size.0, p.size.1),
            n.to_string(),
            p.shading.to_string(),
            format!("{:.3}", ms(p.frame.median)),
            format!("{:.2}", p.frame.median.as_secs_f64() * 1e9 / n),
        ]);
    }
    t
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn steps_span_1e2_to_1e7_triangles() {
        let tri = |s: u32| u64::from(s) * u64::from(2 * (s / 2) - 2);
        let steps = segment_steps(false);
        assert!((100..200).contains(&tri(steps[0])));
        assert!((10_000_000..11_000_000).contains(&tri(*steps.last().unwrap())));
    }

    #[test]
    fn proc_status_has_peak_rss() {
        if cfg!(target_os = "linux") {
            assert!(proc_status_bytes("VmHWM").unwrap() > 0);
            assert_eq!(proc_status_bytes("NoSuchKey"), None);
        }
    }
}
