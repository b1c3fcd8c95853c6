//! `blinn-phong compare`: two backends on a scene, or two PNGs; metrics and a difference map.

use std::path::{Path, PathBuf};

use clap::Args;

use crate::backend::{Backend, Backends};
use crate::gl::DeviceSelector;
use crate::lab::compare::{CompareOptions, difference_map};
use crate::scene::load::LoadedScene;
use crate::{Error, Result, output};

use super::{OverrideArgs, load_objects, load_scene, values};

#[derive(Args)]
pub(crate) struct CompareArgs {
    /// A scene file (or none: the bundled default), or two PNG files A.png B.png, or two
    /// GIF turntables A.gif B.gif (every frame compared).
    inputs: Vec<PathBuf>,
    /// The backend under test.
    #[arg(long, value_enum, default_value_t = Backend::Gl)]
    backend: Backend,
    /// The backend it is measured against.
    #[arg(long, value_enum, default_value_t = Backend::Reference)]
    against: Backend,
    #[command(flatten)]
    overrides: OverrideArgs,
    /// Print the metrics as one JSON object instead of a table.
    #[arg(long)]
    json: bool,
    /// Write a difference heat map (magma, scaled to the maximum, scale bar below).
    #[arg(long, value_name = "OUT.png")]
    diff: Option<PathBuf>,
    /// Fail (exit 1) when the RMSE in LSB exceeds this.
    #[arg(long)]
    max_rmse: Option<f64>,
    /// Fail (exit 1) when any channel differs by more than this many LSB.
    #[arg(long)]
    max_lsb: Option<u8>,
    /// Leave out the pixels on and next to the exact silhouettes and creases (the analytic
    /// backend's, so the scene must hold primitives only): where tessellation moves an edge,
    /// a pixel compares two different surfaces. Masked pixels are counted apart.
    #[arg(long)]
    mask_silhouette: bool,
    /// For two PNGs: the background colour R,G,B (0-255) that marks uncovered pixels.
    #[arg(long, value_name = "R,G,B", value_parser = values::rgb)]
    background: Option<[u8; 3]>,
}

/// The two images, the background colour that marks uncovered pixels, the silhouette mask.
struct Pair {
    a: image::RgbaImage,
    b: image::RgbaImage,
    background: Option<[u8; 3]>,
    mask: Option<Vec<bool>>,
}

/// Returns whether the images are within the bounds.
pub(crate) fn run(args: &CompareArgs, device: &DeviceSelector) -> Result<bool> {
    let mut compared = None;
    let pair = match args.inputs.as_slice() {
        [a, b] if is_png(a) && is_png(b) => two_pngs(args, a, b)?,
        [a, b] if is_gif(a) && is_gif(b) => two_gifs(args, a, b)?,
        [] | [_] => {
            let scene = args.inputs.first().map(PathBuf::as_path);
            compared = Some(format!(
                "{} (--backend) against {} (--against) on {}",
                args.backend,
                args.against,
                scene.map_or("the bundled default scene".to_owned(), |p| p
                    .display()
                    .to_string())
            ));
            two_backends(args, scene, device)?
        }
        _ => {
            return Err(Error::invalid(
                "compare",
                "give one scene file (or none for the default scene), or two .png or two .gif files",
            ));
        }
    };
    let opts = CompareOptions {
        background: pair.background,
        mask: pair.mask.as_deref(),
    };
    let metrics = crate::lab::compare::compare(&pair.a, &pair.b, &opts)?;
    if let Some(path) = &args.diff {
        output::write_png(path, &difference_map(&pair.a, &pair.b, &opts))?;
    }
    if args.json {
        println!("{}", metrics.to_json());
    } else {
        // Which two images the numbers are about (the JSON stays one object).
        if let Some(compared) = compared {
            println!("{compared}:");
        }
        print!("{}", metrics.to_table());
    }
    Ok(metrics.within(args.max_rmse, args.max_lsb))
}

fn two_pngs(args: &CompareArgs, a: &Path, b: &Path) -> Result<Pair> {
    if args.mask_silhouette {
        return Err(Error::invalid(
            "--mask-silhouette",
            "needs a scene (the exact silhouettes come from it), not two images",
        ));
    }
    Ok(Pair {
        a: read_png(a)?,
        b: read_png(b)?,
        background: args.background,
        mask: None,
    })
}

fn two_backends(args: &CompareArgs, scene: Option<&Path>, device: &DeviceSelector) -> Result<Pair> {
    let scene = load_scene(scene, &args.overrides)?;
    let background = scene
        .output
        .background
        .map(crate::backend::reference::to_unorm8);
    let loaded = load_objects(scene)?;
    let mask = if args.mask_silhouette {
        Some(silhouette_mask(&loaded)?)
    } else {
        None
    };
    let mut backends = Backends::new(device.clone());
    Ok(Pair {
        a: backends.render(args.backend, &loaded)?,
        b: backends.render(args.against, &loaded)?,
        background: Some(background),
        mask,
    })
}

/// `--mask-silhouette`: the pixels on and next to the analytic backend's edges.
fn silhouette_mask(loaded: &LoadedScene) -> Result<Vec<bool>> {
    let (w, h) = (loaded.scene.output.width, loaded.scene.output.height);
    let hits = crate::backend::analytic::trace(loaded)
        .map_err(|e| Error::invalid("--mask-silhouette", format!("no exact silhouette: {e}")))?;
    Ok(crate::backend::analytic::silhouette_mask(
        &hits, w as usize, h as usize,
    ))
}

/// Two GIFs (turntables): every frame of each, stacked top to bottom into one image, so
/// that the metrics cover all frames; the frame counts and sizes must agree.
fn two_gifs(args: &CompareArgs, a: &Path, b: &Path) -> Result<Pair> {
    let (fa, fb) = (read_gif(a)?, read_gif(b)?);
    if fa.len() != fb.len() {
        return Err(Error::invalid(
            "compare",
            format!(
                "{} has {} frames, {} has {}",
                a.display(),
                fa.len(),
                b.display(),
                fb.len()
            ),
        ));
    }
    let stack = |frames: &[image::RgbaImage]| {
        let (w, h) = frames.first().map_or((0, 0), image::RgbaImage::dimensions);
        let mut out = image::RgbaImage::new(w, h * frames.len() as u32);
        for (i, f) in frames.iter().enumerate() {
            image::imageops::replace(&mut out, f, 0, i64::from(h) * i as i64);
        }
        out
    };
    Ok(Pair {
        a: stack(&fa),
        b: stack(&fb),
        background: args.background,
        mask: None,
    })
}

fn is_gif(p: &Path) -> bool {
    p.extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("gif"))
}

/// The frames of a GIF as shown: each drawn over the one before (disposal "keep", as
/// `render --frames` writes them).
fn read_gif(path: &Path) -> Result<Vec<image::RgbaImage>> {
    let bad = |message: String| Error::Image {
        path: path.into(),
        message,
    };
    let file = std::fs::File::open(path).map_err(|e| Error::io(path, e))?;
    let mut options = gif::DecodeOptions::new();
    options.set_color_output(gif::ColorOutput::RGBA);
    let mut decoder = options
        .read_info(std::io::BufReader::new(file))
        .map_err(|e| bad(e.to_string()))?;
    let (w, h) = (u32::from(decoder.width()), u32::from(decoder.height()));
    let mut canvas = image::RgbaImage::new(w, h);
    let mut frames = Vec::new();
    while let Some(frame) = decoder.read_next_frame().map_err(|e| bad(e.to_string()))? {
        let (fw, fh) = (u32::from(frame.width), u32::from(frame.height));
        let part = image::RgbaImage::from_raw(fw, fh, frame.buffer.to_vec())
            .ok_or_else(|| bad("a frame's data does not fill its rectangle".into()))?;
        if u32::from(frame.left) + fw > w || u32::from(frame.top) + fh > h {
            return Err(bad("a frame lies outside the image".into()));
        }
        image::imageops::replace(
            &mut canvas,
            &part,
            i64::from(frame.left),
            i64::from(frame.top),
        );
        frames.push(canvas.clone());
    }
    if frames.is_empty() {
        return Err(bad("no frames".into()));
    }
    Ok(frames)
}

fn is_png(p: &Path) -> bool {
    p.extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("png"))
}

fn read_png(path: &Path) -> Result<image::RgbaImage> {
    crate::scene::mesh::load_texture(path)
}
