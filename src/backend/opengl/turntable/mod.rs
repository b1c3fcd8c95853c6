//! Turntables: `render --frames N` draws the scene N times, every object turned a further
//! 360/N degrees about the world's Y axis each frame, and writes numbered PNGs
//! (`out.png` -> `out-0000.png`, `out-0001.png`, ...), one animated GIF (`spin.gif`) or
//! one lossless animated PNG (`spin.apng`).
//!
//! A GIF has one palette for the whole animation ([`Palette`]), learnt once from frames
//! spread over the turn (up to 4, drawn first and counted in the turntable's time, then
//! encoded as they are instead of being drawn again), each frame mapped to it by a table lookup on the encoder threads.
//! After the first, a GIF frame holds only the rectangle that changed since the frame before
//! (the background is static) and is drawn over it (disposal "keep"), so the mapping and the
//! LZW compression see about half the pixels of the bunny's turntable; the encoders get the
//! frames in index order, each with the one before it.
//!
//! The pipelined loop keeps the renderer busy: each frame's pixels are copied into a pixel
//! buffer object (2 or 3 in flight) and picked up a few frames later, and encoding (PNG, or
//! GIF palette mapping and LZW) runs on worker threads, so that frames per second approach
//! 1 / max(render, encode) rather than 1 / (render + read + encode), the plain loop's.
//!
//! The parts: [`encode`](mod@encode) makes each drawn frame ready for its sink (a PNG written, a GIF
//! frame of the changed rectangle, APNG rows), [`writers`] writes a GIF or an APNG in frame
//! order as the encoded frames arrive; this file holds the sinks, the loops and the palette.

mod encode;
mod writers;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::mpsc::{Receiver, Sender, SyncSender, channel, sync_channel};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use glam::DMat4;

use crate::backend::opengl::Renderer;
use crate::backend::opengl::palette::Palette;
use crate::error::{Error, Result};
use crate::gl::{ColorFormat, PixelBuffers};
use crate::scene::load::LoadedScene;

use self::encode::{Encoded, Encoding, Job, Jobs, encode};
use self::writers::Finisher;

/// Where the frames go.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) enum Sink {
    /// Numbered PNGs next to this path (`out.png` -> `out-0000.png`, ...).
    Pngs(PathBuf),
    /// One animated GIF.
    Gif(PathBuf),
    /// One animated PNG (APNG): lossless, every frame exactly as drawn.
    Apng(PathBuf),
}

impl Sink {
    /// The sink for an output path: `.png` gives numbered PNGs, `.gif` an animated GIF,
    /// `.apng` an animated PNG.
    pub(crate) fn for_output(path: &Path) -> Result<Sink> {
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase);
        match ext.as_deref() {
            Some("png") => Ok(Sink::Pngs(path.to_path_buf())),
            Some("gif") => Ok(Sink::Gif(path.to_path_buf())),
            Some("apng") => Ok(Sink::Apng(path.to_path_buf())),
            _ => Err(Error::Image {
                path: path.into(),
                message: "a turntable is written as numbered .png files, one .gif or one .apng"
                    .into(),
            }),
        }
    }
}

/// The path of frame `index` of a numbered-PNG turntable: `out.png` -> `out-0007.png`.
pub(crate) fn frame_path(output: &Path, index: usize) -> PathBuf {
    let stem = output
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    output.with_file_name(format!("{stem}-{index:04}.png"))
}

/// How a turntable is drawn.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Turntable {
    /// Frames (360/frames degrees apart).
    pub frames: usize,
    /// Pixel buffers and encoder threads (else the plain render-read-encode loop).
    pub pipelined: bool,
    /// Readbacks in flight (pixel buffers), 2 or 3.
    pub in_flight: usize,
    /// Encoder threads.
    pub encoders: usize,
}

impl Turntable {
    /// The pipelined turntable: 3 readbacks in flight, one encoder per core (at least 2).
    pub(crate) fn pipelined(frames: usize) -> Self {
        let cores = std::thread::available_parallelism().map_or(2, |n| n.get());
        Turntable {
            frames,
            pipelined: true,
            in_flight: 3,
            encoders: cores.max(2),
        }
    }

    /// The plain loop: render, read, encode, write, one frame after the other.
    pub(crate) fn plain(frames: usize) -> Self {
        Turntable {
            frames,
            pipelined: false,
            in_flight: 1,
            encoders: 0,
        }
    }
}

/// What a turntable run took.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Stats {
    /// Frames written.
    pub frames: usize,
    /// From the first draw to the last file written.
    pub elapsed: Duration,
}

impl Stats {
    /// Frames per second.
    pub(crate) fn fps(&self) -> f64 {
        self.frames as f64 / self.elapsed.as_secs_f64()
    }
}

/// The model matrix of an object in frame `index` of `frames`: turned about world Y.
pub(crate) fn turned(model: &DMat4, index: usize, frames: usize) -> DMat4 {
    let angle = std::f64::consts::TAU * index as f64 / frames.max(1) as f64;
    DMat4::from_rotation_y(angle) * *model
}

/// A frame on its way out of the render loop: drawn already, or being read back.
enum Pending {
    Drawn(usize, image::RgbaImage),
    Reading(usize, usize),
}

/// The frames a GIF's palette is learnt from: up to 4, spread over the turn.
fn palette_frames(frames: usize) -> Vec<usize> {
    let mut picked: Vec<usize> = (0..4).map(|q| q * frames / 4).collect();
    picked.dedup();
    picked
}

/// For a GIF, draws the frames its palette is learnt from, keeps them in `drawn` and
/// learns it; no palette for the other sinks.
fn learn_palette(
    sink: &Sink,
    renderer: &mut Renderer,
    gpu: &mut crate::backend::opengl::GpuScene,
    place: &dyn Fn(&mut crate::backend::opengl::GpuScene, usize),
    frames: usize,
    drawn: &mut BTreeMap<usize, image::RgbaImage>,
) -> Result<Option<Palette>> {
    if !matches!(sink, Sink::Gif(_)) {
        return Ok(None);
    }
    for i in palette_frames(frames) {
        place(gpu, i);
        renderer.draw(gpu)?;
        drawn.insert(i, gpu.framebuffer()?.read_rgba8()?);
    }
    Ok(Some(Palette::learn(&drawn.values().collect::<Vec<_>>())))
}

/// The pipelined loop's drawing: draws frames `0..frames` (taking those already in
/// `drawn`), reads them back through `pbos` and sends them to the encoders in index order
/// (each job carries the frame before it); the frames drawn for the palette wait in the
/// queue among the readbacks in flight.
fn render_in_order(
    renderer: &mut Renderer,
    gpu: &mut crate::backend::opengl::GpuScene,
    place: &dyn Fn(&mut crate::backend::opengl::GpuScene, usize),
    drawn: &mut BTreeMap<usize, image::RgbaImage>,
    pbos: &mut PixelBuffers,
    jobs: &SyncSender<Job>,
    frames: usize,
) -> Result<()> {
    let mut in_flight = std::collections::VecDeque::new();
    let mut next = Jobs::default();
    let mut send = |pbos: &mut PixelBuffers, pending: Pending| -> Result<()> {
        let (i, image) = match pending {
            Pending::Drawn(i, image) => (i, image),
            Pending::Reading(i, slot) => (i, pbos.finish(slot)?),
        };
        jobs.send(next.job(i, image))
            .map_err(|_| Error::Gl("the encoders stopped".into()))
    };
    let reading = |q: &std::collections::VecDeque<Pending>| {
        q.iter()
            .filter(|p| matches!(p, Pending::Reading(..)))
            .count()
    };
    for i in 0..frames {
        if let Some(image) = drawn.remove(&i) {
            in_flight.push_back(Pending::Drawn(i, image));
        } else {
            place(gpu, i);
            renderer.draw(gpu)?;
            while reading(&in_flight) == pbos.len() {
                let pending = in_flight.pop_front().expect("ring is full");
                send(pbos, pending)?;
            }
            let slot = pbos.start(gpu.framebuffer()?)?;
            in_flight.push_back(Pending::Reading(i, slot));
        }
        while let Some(Pending::Drawn(..)) = in_flight.front() {
            let pending = in_flight.pop_front().expect("a drawn frame");
            send(pbos, pending)?;
        }
    }
    while let Some(pending) = in_flight.pop_front() {
        send(pbos, pending)?;
    }
    Ok(())
}

/// Draws the turntable of `scene` into `sink`.
pub(crate) fn run(
    renderer: &mut Renderer,
    scene: &LoadedScene,
    sink: &Sink,
    turntable: &Turntable,
) -> Result<Stats> {
    let frames = turntable.frames;
    if frames == 0 {
        return Err(Error::invalid("--frames", "must be at least 1"));
    }
    let size = (scene.scene.output.width, scene.scene.output.height);
    let mut gpu = renderer.upload(scene, ColorFormat::Rgba8)?;
    let models: Vec<DMat4> = scene.objects.iter().map(|o| o.model).collect();
    let place = |gpu: &mut crate::backend::opengl::GpuScene, i: usize| {
        for (k, m) in models.iter().enumerate() {
            gpu.set_model(k, &turned(m, i, frames));
        }
    };
    let start = Instant::now();
    // A bar on a terminal, a step per frame written (long turntables take seconds).
    let progress = crate::progress::Progress::steps("render: frames", frames as u64);
    // The frames the palette is learnt from are drawn first and kept: the loops below
    // take them from here instead of drawing them again.
    let mut drawn = BTreeMap::new();
    let palette = learn_palette(sink, renderer, &mut gpu, &place, frames, &mut drawn)?;
    let encoding = &Encoding { sink, palette };
    if !turntable.pipelined {
        let mut finisher = Finisher::new(encoding, size, frames)?;
        let mut jobs = Jobs::default();
        for i in 0..frames {
            let image = match drawn.remove(&i) {
                Some(image) => image,
                None => {
                    place(&mut gpu, i);
                    renderer.draw(&gpu)?;
                    gpu.framebuffer()?.read_rgba8()?
                }
            };
            finisher.add(i, encode(encoding, jobs.job(i, image))?)?;
            progress.step();
        }
        finisher.finish()?;
        return Ok(Stats {
            frames,
            elapsed: start.elapsed(),
        });
    }
    let gl = renderer
        .headless()
        .map(|h| Arc::clone(h.gl()))
        .ok_or_else(|| Error::Gl("a turntable needs a headless renderer".into()))?;
    let mut pbos = PixelBuffers::new(&gl, size.0, size.1, turntable.in_flight.clamp(1, 8))?;
    let workers = turntable.encoders.max(1);
    std::thread::scope(|scope| -> Result<()> {
        // Bounded: at most a few decoded frames wait for an encoder.
        let (jobs, job_rx) = sync_channel::<Job>(workers);
        let job_rx = Arc::new(Mutex::new(job_rx));
        let (done_tx, done_rx): (Sender<(usize, Result<Encoded>)>, Receiver<_>) = channel();
        for _ in 0..workers {
            let job_rx = Arc::clone(&job_rx);
            let done_tx = done_tx.clone();
            scope.spawn(move || {
                // Below llvmpipe's rasterizer threads: see `crate::priority`.
                crate::priority::lowest_for_this_thread();
                loop {
                    let job = job_rx.lock().map(|rx| rx.recv());
                    let Ok(Ok(job)) = job else { break };
                    if done_tx.send((job.index, encode(encoding, job))).is_err() {
                        break;
                    }
                }
            });
        }
        drop(done_tx);
        let finisher = scope.spawn(move || -> Result<()> {
            let mut finisher = Finisher::new(encoding, size, frames)?;
            let mut first_error = None;
            for (i, r) in done_rx {
                let r = r.and_then(|e| finisher.add(i, e));
                progress.step();
                if let Err(e) = r {
                    first_error.get_or_insert(e);
                }
            }
            match first_error {
                Some(e) => Err(e),
                None => finisher.finish(),
            }
        });
        let rendered = render_in_order(
            renderer, &mut gpu, &place, &mut drawn, &mut pbos, &jobs, frames,
        );
        drop(jobs);
        let finished = finisher
            .join()
            .unwrap_or_else(|_| Err(Error::Gl("an encoder thread panicked".into())));
        rendered.and(finished)
    })?;
    Ok(Stats {
        frames,
        elapsed: start.elapsed(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbered_frames_and_sinks() {
        assert_eq!(
            frame_path(Path::new("dir/out.png"), 7),
            PathBuf::from("dir/out-0007.png")
        );
        assert_eq!(
            Sink::for_output(Path::new("a.GIF")).unwrap(),
            Sink::Gif("a.GIF".into())
        );
        assert!(Sink::for_output(Path::new("a.jpg")).is_err());
    }

    #[test]
    fn a_full_turn_comes_back() {
        let m = DMat4::from_translation(glam::DVec3::new(1.0, 2.0, 3.0));
        let back = turned(&m, 12, 12);
        assert!(back.abs_diff_eq(m, 1e-12));
        let quarter = turned(&DMat4::IDENTITY, 1, 4);
        let x = quarter.transform_vector3(glam::DVec3::X);
        assert!((x - glam::DVec3::NEG_Z).length() < 1e-12);
    }
}
