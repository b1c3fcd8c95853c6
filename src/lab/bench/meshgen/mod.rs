//! Model generators for `bench --suite meshes`: a UV sphere of about N triangles as OBJ
//! (`v`/`vt`/`vn`, `f a/a/a b/b/b c/c/c`), binary little-endian PLY and binary STL, and a
//! "SketchUp-like" OBJ: thousands of small textured groups (`g` + `usemtl`) over a few
//! materials and texture PNGs, most of the groups on one texture, like the export of the
//! issue (71,673 triangles in 5,391 groups, 21 materials over 15 textures, one texture used
//! by 4,725 groups).
//!
//! Written fast: rows of the sphere are formatted in parallel (rayon) into byte buffers,
//! in batches, and written in order through one large buffered writer; numbers are
//! formatted by hand (fixed 6 decimals), not through `format!`.
//!
//! The parts: [`sphere`] writes the sphere in each format, [`sketchup`] the SketchUp-like
//! model with its MTL and textures, [`text`] formats their OBJ numbers by hand; this file
//! holds what both name (the formats, the count in a file name, the I/O error).

mod sketchup;
mod sphere;
mod text;

use std::io;
use std::path::Path;

pub(crate) use self::sketchup::{SketchupSpec, write_sketchup};
pub(crate) use self::sphere::{SphereGrid, write_sphere};
use crate::error::Error;

/// The mesh formats the sphere is written in.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub(crate) enum Format {
    Obj,
    Ply,
    Stl,
}

impl Format {
    pub(crate) const ALL: [Format; 3] = [Format::Ply, Format::Stl, Format::Obj];

    /// The file extension, also the name in tables (upper case there).
    pub(crate) fn ext(self) -> &'static str {
        match self {
            Format::Obj => "obj",
            Format::Ply => "ply",
            Format::Stl => "stl",
        }
    }
}

impl std::fmt::Display for Format {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.ext().to_ascii_uppercase())
    }
}

/// `1.2k`, `100k`, `2m`: a triangle count for file names.
pub(crate) fn short_count(n: usize) -> String {
    if n >= 1_000_000 && n.is_multiple_of(1_000_000) {
        format!("{}m", n / 1_000_000)
    } else if n >= 1000 && n.is_multiple_of(1000) {
        format!("{}k", n / 1000)
    } else {
        n.to_string()
    }
}

fn io_err(path: &Path) -> impl Fn(io::Error) -> Error + '_ {
    move |e| Error::io(path, e)
}

#[cfg(test)]
mod tests {
    use std::path::PathBuf;

    /// A fresh temporary folder for a test (the sphere's and the SketchUp-like model's).
    pub(super) fn temp_dir(tag: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("bp-meshgen-{tag}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }
}
