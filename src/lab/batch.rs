//! Batch rendering: many scene files in one process, through one context.
//!
//! [`render_scenes`] parses and loads the scenes (each mesh file and texture once, through
//! a [`LoadCache`]) on worker threads while the calling thread draws them, one after the
//! other, with one [`Backends`]: the GL renderer keeps every program it built, so each
//! variant is compiled once for the whole batch. Each scene's image, or its error, goes to
//! a callback on the calling thread in the order of the paths; nothing is written here
//! (`blinn-phong render --out-dir` writes PNGs, other commands compare the images).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::mpsc;

use crate::backend::{Backend, Backends};
use crate::error::{Error, Result};
use crate::gl::DeviceSelector;
use crate::scene::Scene;
use crate::scene::load::{LoadCache, LoadedScene};
use crate::scene::warnings::Warnings;

/// How a batch renders.
#[derive(Clone, Debug)]
pub(crate) struct BatchOptions {
    /// The backend that draws every scene.
    pub backend: Backend,
    /// Threads that parse and load scenes while the calling thread draws; 1 does
    /// everything on the calling thread, one scene after the other.
    pub jobs: usize,
}

/// One scene of a batch: its image (RGBA8, top row first; the size is the image's) or the
/// error that stopped it.
pub(crate) struct Rendered {
    /// Its position in the list of paths.
    pub index: usize,
    /// The scene file.
    pub path: PathBuf,
    /// The image, or why there is none.
    pub image: Result<image::RgbaImage>,
    /// What the loaders skipped or guessed in this scene's files (empty when it failed to
    /// load): the caller prints them, as `render` does for one scene.
    pub warnings: Warnings,
}

/// Renders the scene files `paths` with `options`, calling `each` on this thread once per
/// path, in order. `prepare` turns a path into the scene to draw (parse, overrides,
/// validation); it runs on the loading threads. A scene that fails to parse, load or draw
/// is reported to `each` with its error and the others go on. The error returned is one
/// that stops the whole batch: no context for a GL backend.
pub(crate) fn render_scenes<P, F>(
    paths: &[PathBuf],
    device: &DeviceSelector,
    options: &BatchOptions,
    prepare: P,
    mut each: F,
) -> Result<()>
where
    P: Fn(&Path) -> Result<Scene> + Sync,
    F: FnMut(Rendered),
{
    let mut backends = Backends::new(device.clone());
    // A context that cannot be made fails every scene: say it once.
    match options.backend {
        Backend::Gl => drop(backends.gl()?),
        Backend::Legacy => drop(backends.legacy()?),
        Backend::Reference | Backend::Analytic => {}
    }
    let cache = LoadCache::default();
    let load = |path: &Path| LoadedScene::load_cached(prepare(path)?, &cache);
    let mut draw = |index: usize, loaded: Result<LoadedScene>| {
        let warnings = loaded
            .as_ref()
            .map(|l| l.warnings.clone())
            .unwrap_or_default();
        let image = loaded.and_then(|l| backends.render(options.backend, &l));
        each(Rendered {
            index,
            path: paths[index].clone(),
            image,
            warnings,
        });
    };
    if options.jobs <= 1 || paths.len() <= 1 {
        for (index, path) in paths.iter().enumerate() {
            draw(index, load(path));
        }
        return Ok(());
    }
    let next = AtomicUsize::new(0);
    std::thread::scope(|s| {
        // Bounded: loaders run at most a few scenes ahead of the drawing.
        let (send, receive) = mpsc::sync_channel::<(usize, Result<LoadedScene>)>(options.jobs);
        for _ in 0..options.jobs.min(paths.len()) {
            let send = send.clone();
            let (next, load) = (&next, &load);
            s.spawn(move || {
                loop {
                    let index = next.fetch_add(1, Ordering::Relaxed);
                    let Some(path) = paths.get(index) else { break };
                    if send.send((index, load(path))).is_err() {
                        break;
                    }
                }
            });
        }
        drop(send);
        // Drawn in the order of the paths: scenes loaded early wait here.
        let mut early = BTreeMap::new();
        let mut wanted = 0;
        for (index, loaded) in receive {
            early.insert(index, loaded);
            while let Some(loaded) = early.remove(&wanted) {
                draw(wanted, loaded);
                wanted += 1;
            }
        }
        // (A loader that panicked left a gap; the scope passes its panic on.)
    });
    Ok(())
}

/// The scene files that `args` name, sorted and without repeats: a directory gives its
/// `*.toml` files (not those of its subdirectories); a path whose file name has a `*` or
/// `?` and names no file is a pattern over the files of its directory (for a shell that
/// left it unexpanded, or a quoted one); any other path is taken as it is (a missing file
/// is that scene's error, reported when its turn comes).
pub(crate) fn scene_paths(args: &[PathBuf]) -> Result<Vec<PathBuf>> {
    let mut paths = Vec::new();
    for arg in args {
        let name = arg.file_name().and_then(|n| n.to_str()).unwrap_or("");
        let matches = if arg.is_dir() {
            let found = list(arg, |n| {
                Path::new(n)
                    .extension()
                    .is_some_and(|e| e.eq_ignore_ascii_case("toml"))
            })?;
            if found.is_empty() {
                return Err(invalid(format!("{} has no .toml files", arg.display())));
            }
            found
        } else if name.contains(['*', '?']) && !arg.exists() {
            let dir = match arg.parent() {
                Some(d) if !d.as_os_str().is_empty() => d,
                _ => Path::new("."),
            };
            let found = list(dir, |n| wildcard(name.as_bytes(), n.as_bytes()))?;
            if found.is_empty() {
                return Err(invalid(format!("no file matches {}", arg.display())));
            }
            found
        } else {
            vec![arg.clone()]
        };
        paths.extend(matches);
    }
    paths.sort();
    paths.dedup();
    Ok(paths)
}

/// The regular files (or links to them) in `dir` whose names `keep` accepts.
fn list(dir: &Path, keep: impl Fn(&str) -> bool) -> Result<Vec<PathBuf>> {
    let io = |e| Error::io(dir, e);
    let mut found = Vec::new();
    for entry in std::fs::read_dir(dir).map_err(io)? {
        let path = entry.map_err(io)?.path();
        let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("");
        if keep(name) && path.is_file() {
            found.push(path);
        }
    }
    Ok(found)
}

/// Whether `name` matches `pattern`, where `*` is any run of bytes and `?` any one byte.
fn wildcard(pattern: &[u8], name: &[u8]) -> bool {
    match pattern.split_first() {
        None => name.is_empty(),
        Some((b'*', rest)) => (0..=name.len()).any(|i| wildcard(rest, &name[i..])),
        Some((&p, rest)) => name
            .split_first()
            .is_some_and(|(&c, tail)| (p == b'?' || p == c) && wildcard(rest, tail)),
    }
}

fn invalid(message: String) -> Error {
    Error::invalid("render", message)
}

/// `--shard K/N`: the K-th of N slices of a sorted list of scenes, K in 1..=N. Scene `i`
/// (from 0, in sorted order) is in slice `i % N + 1`, so every scene is in exactly one
/// slice, the slices differ in size by at most one, and neighbours (often alike in cost)
/// are spread over the slices.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Shard {
    /// Which slice, from 1.
    pub k: usize,
    /// How many slices.
    pub n: usize,
}

impl Shard {
    /// Parses `K/N` with 1 <= K <= N.
    pub(crate) fn parse(text: &str) -> Result<Shard> {
        let bad = |why: &str| {
            Error::invalid(
                "--shard",
                format!("{why}: expected K/N with 1 <= K <= N, such as 2/4, got {text:?}"),
            )
        };
        let (k, n) = text.trim().split_once('/').ok_or_else(|| bad("no `/`"))?;
        let number = |s: &str| {
            s.trim()
                .parse::<usize>()
                .map_err(|_| bad("not a whole number"))
        };
        let (k, n) = (number(k)?, number(n)?);
        if n == 0 || k == 0 || k > n {
            return Err(bad("out of range"));
        }
        Ok(Shard { k, n })
    }

    /// The scenes of this slice, in their order.
    pub(crate) fn select(&self, paths: &[PathBuf]) -> Vec<PathBuf> {
        paths
            .iter()
            .enumerate()
            .filter(|(i, _)| i % self.n == self.k - 1)
            .map(|(_, p)| p.clone())
            .collect()
    }
}

/// `dir/<stem>.png` for each scene. Two scenes with one stem (`a/x.toml`, `b/x.toml`) are
/// an error naming both, before anything is drawn: neither output would say which scene
/// it shows.
pub(crate) fn output_paths(paths: &[PathBuf], dir: &Path) -> Result<Vec<PathBuf>> {
    let mut seen: std::collections::HashMap<PathBuf, &Path> = std::collections::HashMap::new();
    let mut outputs = Vec::with_capacity(paths.len());
    for path in paths {
        let stem = path
            .file_stem()
            .filter(|s| !s.is_empty())
            .ok_or_else(|| invalid(format!("{}: no file name", path.display())))?;
        let mut name = stem.to_os_string();
        name.push(".png");
        let out = dir.join(name);
        if let Some(other) = seen.insert(out.clone(), path) {
            return Err(invalid(format!(
                "{} and {} would both be written to {}; rename one, or render them in two runs",
                other.display(),
                path.display(),
                out.display()
            )));
        }
        outputs.push(out);
    }
    Ok(outputs)
}
