//! The fixed-function row of `bench --suite targets`: Gouraud shading drawn with the
//! fixed-function shader set on the core-profile renderer against the same scene drawn by
//! Mesa's own fixed-function pipeline (the legacy backend's compatibility context).
//!
//! The same work on both sides: the same scene and size, uploaded once per side (untimed),
//! then frames of clear + draw + `glFinish`, no readback on either. The two sides alternate
//! in rounds (the first side swaps every round), each round times a few warm-up frames
//! untimed and then `frames` timed ones; the ratio of the medians is taken per round, and
//! the row prints the median ratio with its spread over the rounds.
//!
//! Each round also reads the process's CPU time (every thread: the caller's, the legacy
//! worker's and llvmpipe's rasterizer threads) around each side's frames, warm-up included.
//! Only one side draws at a time, so that is the side's CPU time. On a machine that other
//! work loads, wall time also counts the time a side waited for a core; CPU time counts
//! only the work, so its ratio moves less with the load.

use std::time::Duration;

use super::{FrameStats, TargetRow, Timing, ms, time_uploaded};
use crate::backend::legacy::LegacyRenderer;
use crate::backend::opengl::Renderer;
use crate::error::Result;
use crate::gl::{ColorFormat, DeviceSelector};
use crate::scene::lighting::{ShaderSet, ShadingModel};
use crate::scene::load::LoadedScene;

/// What the fixed-function row measured.
pub(crate) struct FixedFunctionTiming {
    /// The median frame time of the shader set (median of the rounds' medians).
    pub ours: Duration,
    /// The same for Mesa's fixed-function pipeline.
    pub mesa: Duration,
    /// Each round's ratio `ours / mesa`, sorted.
    pub ratios: Vec<f64>,
    /// The median CPU time per frame of the shader set, every thread of the process.
    pub ours_cpu: Duration,
    /// The same for Mesa's fixed-function pipeline.
    pub mesa_cpu: Duration,
    /// Each round's CPU time ratio `ours / mesa`, sorted.
    pub cpu_ratios: Vec<f64>,
}

impl FixedFunctionTiming {
    /// The median of the rounds' ratios.
    pub(crate) fn ratio(&self) -> f64 {
        self.ratios[self.ratios.len() / 2]
    }

    /// The median of the rounds' CPU time ratios.
    pub(crate) fn cpu_ratio(&self) -> f64 {
        self.cpu_ratios[self.cpu_ratios.len() / 2]
    }
}

/// The CPU time this process has used so far, all its threads together.
fn process_cpu_time() -> Duration {
    let t = rustix::time::clock_gettime(rustix::time::ClockId::ProcessCPUTime);
    Duration::new(
        u64::try_from(t.tv_sec).unwrap_or(0),
        u32::try_from(t.tv_nsec).unwrap_or(0),
    )
}

/// `side`'s median frame time and its CPU time per frame (warm-up frames included).
fn with_cpu_time(
    per_call: usize,
    side: impl FnOnce() -> Result<Duration>,
) -> Result<(Duration, Duration)> {
    let start = process_cpu_time();
    let median = side()?;
    let cpu = process_cpu_time().saturating_sub(start) / per_call.max(1) as u32;
    Ok((median, cpu))
}

/// The scene both sides draw: the bundled bunny, Gouraud, the fixed-function shader set.
fn scene(size: (u32, u32)) -> Result<LoadedScene> {
    let mut scene = crate::scene::Scene::bundled_default();
    scene.render.shading = ShadingModel::Gouraud;
    scene.render.shaders = ShaderSet::FixedFunction;
    scene.output.width = size.0;
    scene.output.height = size.1;
    LoadedScene::load(scene)
}

/// Times `rounds` alternating rounds of `frames` frames on each side.
pub(crate) fn measure(
    renderer: &mut Renderer,
    size: (u32, u32),
    rounds: usize,
    frames: usize,
) -> Result<FixedFunctionTiming> {
    const WARMUP: usize = 3;
    let loaded = scene(size)?;
    let legacy = LegacyRenderer::new(&DeviceSelector::Auto)?;
    let gpu = renderer.upload(&loaded, ColorFormat::Rgba8)?;
    let ours_side = |renderer: &mut Renderer| -> Result<Duration> {
        Ok(
            time_uploaded(renderer, &gpu, &Timing::frames(WARMUP, frames), None)?
                .0
                .median,
        )
    };
    let mesa_side = || -> Result<Duration> {
        let times = legacy.time_frames(&loaded, WARMUP, frames)?;
        Ok(FrameStats::from_times(times).median)
    };
    let per_call = WARMUP + frames.max(1);
    let (mut ours, mut mesa, mut ratios) = (Vec::new(), Vec::new(), Vec::new());
    let (mut ours_cpu, mut mesa_cpu, mut cpu_ratios) = (Vec::new(), Vec::new(), Vec::new());
    for round in 0..rounds.max(1) {
        let ((a, a_cpu), (b, b_cpu)) = if round % 2 == 0 {
            let a = with_cpu_time(per_call, || ours_side(renderer))?;
            (a, with_cpu_time(per_call, mesa_side)?)
        } else {
            let b = with_cpu_time(per_call, mesa_side)?;
            (with_cpu_time(per_call, || ours_side(renderer))?, b)
        };
        ours.push(a);
        mesa.push(b);
        ratios.push(a.as_secs_f64() / b.as_secs_f64());
        ours_cpu.push(a_cpu);
        mesa_cpu.push(b_cpu);
        cpu_ratios.push(a_cpu.as_secs_f64() / b_cpu.as_secs_f64());
    }
    ratios.sort_by(f64::total_cmp);
    cpu_ratios.sort_by(f64::total_cmp);
    Ok(FixedFunctionTiming {
        ours: FrameStats::from_times(ours).median,
        mesa: FrameStats::from_times(mesa).median,
        ratios,
        ours_cpu: FrameStats::from_times(ours_cpu).median,
        mesa_cpu: FrameStats::from_times(mesa_cpu).median,
        cpu_ratios,
    })
}

/// The target: the shader set's frame time at most 0.8 of Mesa's fixed-function pipeline.
pub(crate) fn target(renderer: &mut Renderer, size: (u32, u32), quick: bool) -> Result<TargetRow> {
    let (rounds, frames) = if quick { (2, 5) } else { (15, 60) };
    let m = measure(renderer, size, rounds, frames)?;
    let ratio = m.ratio();
    let (lo, hi) = (m.ratios[0], m.ratios[m.ratios.len() - 1]);
    let (cpu_lo, cpu_hi) = (m.cpu_ratios[0], m.cpu_ratios[m.cpu_ratios.len() - 1]);
    Ok((
        format!(
            "Gouraud, bunny {}x{}: the fixed-function shader set's frame time <= 0.8 of Mesa's fixed-function pipeline",
            size.0, size.1
        ),
        format!(
            "{:.2} ms against {:.2} ms (clear + draw + glFinish, no readback; {rounds} alternating rounds of {frames} frames): ratio {ratio:.2} (rounds {lo:.2} to {hi:.2}); CPU time per frame, all threads: {:.2} ms against {:.2} ms, ratio {:.2} (rounds {cpu_lo:.2} to {cpu_hi:.2})",
            ms(m.ours),
            ms(m.mesa),
            ms(m.ours_cpu),
            ms(m.mesa_cpu),
            m.cpu_ratio(),
        ),
        if ratio <= 0.8 { "met" } else { "missed" }.to_owned(),
    ))
}
