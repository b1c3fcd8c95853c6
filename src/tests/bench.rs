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
        let mut options = gif::DecodeOptions::new();
        options.set_color_output(gif::ColorOutput::Indexed);
        let mut decoder = options
            .read_info(std::fs::File::open(&gif).unwrap())
            .unwrap();
        let palette: Vec<[u8; 3]> = decoder
            .global_palette()
            .expect("a global palette")
            .chunks_exact(3)
            .map(|c| [c[0], c[1], c[2]])
            .collect();
        let mut n = 0;
        while let Some(frame) = decoder.read_next_frame().unwrap() {
            assert!(
                frame.palette.is_none(),
                "frame {n} has a palette of its own"
            );
            assert_eq!(
                (frame.width, frame.height, frame.left, frame.top),
                (96, 72, 0, 0)
            );
            // Each pixel is its palette colour: close to the drawn frame.
            let png = &pngs[n];
            let mut sum = 0.0;
            for (index, px) in frame.buffer.iter().zip(png.pixels()) {
                let c = palette[usize::from(*index)];
                for (a, b) in c.iter().zip(px.0) {
                    sum += (f64::from(*a) - f64::from(b)).powi(2);
                }
            }
            let rmse = (sum / (3.0 * 96.0 * 72.0)).sqrt();
            assert!(rmse < 4.0, "frame {n}: RMSE {rmse:.2} against the PNG");
            n += 1;
        }
        assert_eq!(n, frames);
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
