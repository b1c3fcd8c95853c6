//! Turntables: the pipelined and the plain one write the same frames; the fixed-function
//! target row times both sides (the commands' end to end tests are in `tests/bench.rs`).

use std::path::PathBuf;

use crate::backend::opengl::Renderer;
use crate::backend::opengl::turntable::{Sink, Turntable, frame_path};
use crate::gl::DeviceSelector;
use crate::scene::Scene;
use crate::scene::load::LoadedScene;

fn temp_dir(tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("blinn-phong-bench-{}-{tag}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn pipelined_and_plain_turntables_write_the_same_frames() {
    let dir = temp_dir("same");
    let mut scene = Scene::bundled_default();
    scene.output.width = 96;
    scene.output.height = 72;
    let loaded = LoadedScene::load(scene).unwrap();
    let mut r = Renderer::new(&DeviceSelector::Auto).unwrap();
    let frames = 5;
    let a = Sink::Pngs(dir.join("a.png"));
    let b = Sink::Pngs(dir.join("b.png"));
    let mut piped = Turntable::pipelined(frames);
    piped.in_flight = 2;
    crate::backend::opengl::turntable::run(&mut r, &loaded, &a, &piped).unwrap();
    crate::backend::opengl::turntable::run(&mut r, &loaded, &b, &Turntable::plain(frames)).unwrap();
    let mut distinct = std::collections::HashSet::new();
    for i in 0..frames {
        let x = std::fs::read(frame_path(&dir.join("a.png"), i)).unwrap();
        let y = std::fs::read(frame_path(&dir.join("b.png"), i)).unwrap();
        assert_eq!(x, y, "frame {i}");
        distinct.insert(x);
    }
    assert_eq!(distinct.len(), frames, "every frame turned");
    let _ = std::fs::remove_dir_all(&dir);
}

/// The bundled bunny at 96x72, and the frames of its turntable as numbered PNGs in `dir`.
fn bunny_frames(
    r: &mut Renderer,
    dir: &std::path::Path,
    frames: usize,
) -> (LoadedScene, Vec<image::RgbImage>) {
    let mut scene = Scene::bundled_default();
    scene.output.width = 96;
    scene.output.height = 72;
    let loaded = LoadedScene::load(scene).unwrap();
    let pngs = dir.join("f.png");
    crate::backend::opengl::turntable::run(
        r,
        &loaded,
        &Sink::Pngs(pngs.clone()),
        &Turntable::plain(frames),
    )
    .unwrap();
    let images = (0..frames)
        .map(|i| image::open(frame_path(&pngs, i)).unwrap().into_rgb8())
        .collect();
    (loaded, images)
}

/// The frames of the GIF at `path`, each drawn over the ones before it as a viewer draws
/// them (every frame's disposal must be "keep" or "none"), as palette indices, with the
/// global palette and the sizes of the frames' rectangles; every raw frame pixel also
/// goes into `seen` (its colour in `pngs` -> the index the GIF gave it).
fn composited_gif(
    path: &std::path::Path,
    pngs: &[image::RgbImage],
    seen: &mut std::collections::HashMap<[u8; 3], std::collections::HashSet<u8>>,
) -> (Vec<[u8; 3]>, Vec<Vec<u8>>, Vec<usize>) {
    let mut options = gif::DecodeOptions::new();
    options.set_color_output(gif::ColorOutput::Indexed);
    let mut decoder = options
        .read_info(std::fs::File::open(path).unwrap())
        .unwrap();
    let (w, h) = (decoder.width() as usize, decoder.height() as usize);
    let palette: Vec<[u8; 3]> = decoder
        .global_palette()
        .expect("a global palette")
        .chunks_exact(3)
        .map(|c| [c[0], c[1], c[2]])
        .collect();
    let (mut canvas, mut frames, mut areas) = (None::<Vec<u8>>, Vec::new(), Vec::new());
    while let Some(frame) = decoder.read_next_frame().unwrap() {
        let n = frames.len();
        assert!(
            frame.palette.is_none(),
            "frame {n} has a palette of its own"
        );
        assert!(
            matches!(
                frame.dispose,
                gif::DisposalMethod::Keep | gif::DisposalMethod::Any
            ),
            "frame {n}: disposal {:?}",
            frame.dispose
        );
        let (left, top) = (usize::from(frame.left), usize::from(frame.top));
        let (fw, fh) = (usize::from(frame.width), usize::from(frame.height));
        assert!(
            left + fw <= w && top + fh <= h,
            "frame {n} is outside the picture"
        );
        let canvas = canvas.get_or_insert_with(|| {
            assert_eq!((fw, fh), (w, h), "the first frame covers the picture");
            vec![0; w * h]
        });
        for y in 0..fh {
            for x in 0..fw {
                let index = frame.buffer[y * fw + x];
                if frame.transparent == Some(index) {
                    continue;
                }
                let p = (top + y) * w + left + x;
                canvas[p] = index;
                let px = pngs[n].as_raw();
                seen.entry([px[3 * p], px[3 * p + 1], px[3 * p + 2]])
                    .or_default()
                    .insert(index);
            }
        }
        frames.push(canvas.clone());
        areas.push(fw * fh);
    }
    (palette, frames, areas)
}

#[test]
fn a_gif_turntable_has_one_palette_and_frames_close_to_the_pngs() {
    let dir = temp_dir("gif-palette");
    let mut r = Renderer::new(&DeviceSelector::Auto).unwrap();
    let frames = 6;
    let (loaded, pngs) = bunny_frames(&mut r, &dir, frames);
    let gif = dir.join("spin.gif");
    for table in [Turntable::plain(frames), Turntable::pipelined(frames)] {
        crate::backend::opengl::turntable::run(&mut r, &loaded, &Sink::Gif(gif.clone()), &table)
            .unwrap();
        let mut seen = std::collections::HashMap::new();
        let (palette, composited, areas) = composited_gif(&gif, &pngs, &mut seen);
        assert_eq!(composited.len(), frames);
        assert!(
            areas.iter().any(|a| *a < 96 * 72),
            "some frame encodes only part of the picture: {areas:?}"
        );
        // One colour, one index, wherever and whenever it was drawn.
        for (colour, indices) in &seen {
            assert_eq!(indices.len(), 1, "{colour:?} got indices {indices:?}");
        }
        for (n, (canvas, png)) in composited.iter().zip(&pngs).enumerate() {
            let mut sum = 0.0;
            for (index, px) in canvas.iter().zip(png.pixels()) {
                // What the viewer shows is this frame's colour, mapped, not a stale one.
                assert!(seen[&px.0].contains(index), "frame {n}: a stale pixel");
                let c = palette[usize::from(*index)];
                for (a, b) in c.iter().zip(px.0) {
                    sum += (f64::from(*a) - f64::from(b)).powi(2);
                }
            }
            let rmse = (sum / (3.0 * 96.0 * 72.0)).sqrt();
            assert!(rmse < 4.0, "frame {n}: RMSE {rmse:.2} against the PNG");
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn an_apng_turntable_decodes_to_exactly_the_frames() {
    let dir = temp_dir("apng");
    let mut r = Renderer::new(&DeviceSelector::Auto).unwrap();
    let frames = 5;
    let (loaded, pngs) = bunny_frames(&mut r, &dir, frames);
    let apng = dir.join("spin.apng");
    assert_eq!(Sink::for_output(&apng).unwrap(), Sink::Apng(apng.clone()));
    for table in [Turntable::plain(frames), Turntable::pipelined(frames)] {
        crate::backend::opengl::turntable::run(&mut r, &loaded, &Sink::Apng(apng.clone()), &table)
            .unwrap();
        let decoder =
            png::Decoder::new(std::io::BufReader::new(std::fs::File::open(&apng).unwrap()));
        let mut reader = decoder.read_info().unwrap();
        let control = reader.info().animation_control().expect("an animated PNG");
        assert_eq!(control.num_frames as usize, frames);
        let mut buf = vec![0; reader.output_buffer_size().unwrap()];
        for (i, png) in pngs.iter().enumerate() {
            let info = reader.next_frame(&mut buf).unwrap();
            assert_eq!((info.width, info.height), (96, 72));
            assert!(
                buf[..info.buffer_size()] == *png.as_raw(),
                "frame {i} differs from its PNG"
            );
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_fixed_function_row_times_every_round_on_both_sides() {
    let mut r = Renderer::new(&DeviceSelector::Auto).unwrap();
    let m = crate::lab::bench::fixed::measure(&mut r, (64, 48), 3, 2).unwrap();
    assert_eq!(m.ratios.len(), 3, "one ratio a round");
    assert!(m.ratios.windows(2).all(|w| w[0] <= w[1]), "sorted");
    assert!(m.ratios.iter().all(|x| x.is_finite() && *x > 0.0));
    assert!(m.ours > std::time::Duration::ZERO && m.mesa > std::time::Duration::ZERO);
    assert_eq!(m.ratio(), m.ratios[1], "the median round");
    // Each side's frames take CPU time on some thread of the process.
    assert_eq!(m.cpu_ratios.len(), 3, "one CPU time ratio a round");
    assert!(m.cpu_ratios.windows(2).all(|w| w[0] <= w[1]), "sorted");
    assert!(m.cpu_ratios.iter().all(|x| x.is_finite() && *x > 0.0));
    assert!(m.ours_cpu > std::time::Duration::ZERO && m.mesa_cpu > std::time::Duration::ZERO);
    assert_eq!(m.cpu_ratio(), m.cpu_ratios[1], "the median round");
}

#[test]
fn the_bound_row_compares_the_pipelined_turntable_with_both_bounds() {
    let mut r = Renderer::new(&DeviceSelector::Auto).unwrap();
    let (target, measured, verdict) =
        crate::lab::bench::throughput::bound_target(&mut r, (64, 48), true).unwrap();
    assert!(target.contains(">= 90% of the bound"), "{target}");
    // "F frames/s against a bound of B (...): S% (and T% of I, ...)", all of them numbers.
    let number = |after: &str| -> f64 {
        let rest = &measured[measured.find(after).unwrap() + after.len()..];
        let end = rest
            .find(|c: char| !(c.is_ascii_digit() || c == '.'))
            .unwrap();
        rest[..end].parse().unwrap()
    };
    let (fps, bound, share) = (
        measured.split(' ').next().unwrap().parse::<f64>().unwrap(),
        number("a bound of "),
        number("): "),
    );
    assert!(fps > 0.0 && bound > 0.0, "{measured}");
    assert!(
        (100.0 * fps / bound - share).abs() < 1.0,
        "one round: {measured}"
    );
    assert_eq!(verdict, if share >= 90.0 { "met" } else { "missed" });
}
