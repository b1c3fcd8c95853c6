//! `blinn-phong render A.toml B.toml ... --out-dir DIR`: many scenes in one process
//! ([`crate::lab::batch`]), each PNG encoded and written atomically on worker threads
//! while the next scene is drawn.

use std::path::Path;
use std::sync::{Mutex, PoisonError, mpsc};
use std::time::Instant;

use indicatif::{ProgressBar, ProgressStyle};

use crate::gl::DeviceSelector;
use crate::lab::batch::{self, BatchOptions, Rendered};
use crate::{Error, Result, output};

use super::render::{RenderArgs, frontier, prepare};

pub(super) fn run(args: &RenderArgs, dir: &Path, device: &DeviceSelector) -> Result<()> {
    if args.scenes.is_empty() {
        return Err(Error::invalid(
            "--out-dir",
            "name the scenes to render (files, directories or patterns)",
        ));
    }
    let all = batch::scene_paths(&args.scenes)?;
    // Checked on the whole set, so that every shard of it agrees.
    batch::output_paths(&all, dir)?;
    let paths = match args.shard {
        Some(shard) => shard.select(&all),
        None => all,
    };
    let outputs = batch::output_paths(&paths, dir)?;
    std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
    let jobs = args.jobs.map_or_else(
        || std::thread::available_parallelism().map_or(1, |n| n.get()),
        usize::from,
    );
    let frontier = args.max_rmse.map(|_| frontier(args)).transpose()?;
    let options = BatchOptions {
        backend: args.backend,
        jobs,
    };
    // Drawn on stderr only when it is a terminal (indicatif hides it otherwise).
    let progress = ProgressBar::new(paths.len() as u64).with_style(
        ProgressStyle::with_template("{bar:40} {pos}/{len} scenes, {elapsed} (eta {eta})")
            .expect("a valid template"),
    );
    let failures = Mutex::new(0usize);
    let fail = |path: &Path, e: &Error| {
        let text = e.to_string();
        let line = if text.starts_with(&*path.to_string_lossy()) {
            text
        } else {
            format!("{}: {text}", path.display())
        };
        progress.suspend(|| eprintln!("blinn-phong: error: {line}"));
        *failures.lock().unwrap_or_else(PoisonError::into_inner) += 1;
    };
    let write = |rendered: Rendered| {
        let Rendered {
            index,
            path,
            image,
            warnings,
        } = rendered;
        if !warnings.is_empty() {
            progress.suspend(|| eprint!("{warnings}"));
        }
        if let Err(e) = image.and_then(|image| output::write_png(&outputs[index], &image)) {
            fail(&path, &e);
        }
        progress.inc(1);
    };
    let start = Instant::now();
    let prepare = |path: &Path| prepare(Some(path), args, frontier.as_ref(), device);
    if jobs <= 1 {
        batch::render_scenes(&paths, device, &options, prepare, write)?;
    } else {
        // Bounded: the drawing runs at most `jobs` images ahead of the writers.
        let (send, receive) = mpsc::sync_channel::<Rendered>(jobs);
        let receive = Mutex::new(receive);
        std::thread::scope(|s| -> Result<()> {
            for _ in 0..jobs {
                let (receive, write) = (&receive, &write);
                s.spawn(move || {
                    // Below llvmpipe's rasterizer threads: see `crate::priority`.
                    crate::priority::lowest_for_this_thread();
                    loop {
                        let next = receive
                            .lock()
                            .unwrap_or_else(PoisonError::into_inner)
                            .recv();
                        match next {
                            Ok(rendered) => write(rendered),
                            Err(_) => break,
                        }
                    }
                });
            }
            let drawn = batch::render_scenes(&paths, device, &options, prepare, |r| {
                let _ = send.send(r);
            });
            // The writers stop when the sender is gone.
            drop(send);
            drawn
        })?;
    }
    progress.finish_and_clear();
    let failed = failures
        .into_inner()
        .unwrap_or_else(PoisonError::into_inner);
    eprintln!(
        "{} of {} scenes rendered into {} in {:.2} s",
        paths.len() - failed,
        paths.len(),
        dir.display(),
        start.elapsed().as_secs_f64()
    );
    if failed > 0 {
        return Err(Error::invalid(
            "render",
            format!("{failed} of {} scenes failed (listed above)", paths.len()),
        ));
    }
    Ok(())
}
