//! The measure against `tobj`, the crate the design names for OBJ: whether this crate's
//! own parser is worth keeping (issue 20: at least 3x faster on the same file, in the same
//! run, and accepting every file `tobj` accepts).
//!
//! `tobj` runs as the benchmark states it: `tobj` 4 with `use_f64`, single index,
//! triangulated. Ours runs as `blinn-phong info` loads a mesh: read the file, decode, parse,
//! build the parts.

use std::path::Path;
use std::time::{Duration, Instant};

use crate::error::{Error, Result};

/// The options the comparison loads with: one index per vertex, triangulated.
fn options() -> tobj::LoadOptions {
    tobj::LoadOptions {
        single_index: true,
        triangulate: true,
        ..Default::default()
    }
}

/// The triangles `tobj` reads from the OBJ at `path` (its materials may fail: `tobj` then
/// still gives the meshes, as ours does). Its refusal is an [`Error::Mesh`].
pub(crate) fn tobj_triangles(path: &Path) -> Result<usize> {
    let (models, _materials) = tobj::load_obj(path, &options()).map_err(|e| Error::Mesh {
        path: path.to_path_buf(),
        message: format!("tobj: {e}"),
    })?;
    Ok(models.iter().map(|m| m.mesh.indices.len() / 3).sum())
}

/// The triangles our parser reads from the OBJ at `path`, as `info` would.
pub(crate) fn our_triangles(path: &Path) -> Result<usize> {
    let bytes = crate::files::read_bounded(path, crate::files::MAX_MESH_FILE_BYTES)?;
    let file = super::load_obj_bytes(path, bytes, usize::MAX)?;
    Ok(file.parts.iter().map(|p| p.mesh.triangle_count()).sum())
}

/// Times our parser and `tobj` on the OBJ at `path`, alternating, `runs` times each (at
/// least once): the median of each, and our triangle count. Either refusing the file is
/// the error.
pub(crate) fn time_against_tobj(path: &Path, runs: usize) -> Result<(Duration, Duration, usize)> {
    let mut ours = Vec::new();
    let mut theirs = Vec::new();
    let mut triangles = 0;
    for _ in 0..runs.max(1) {
        let t = Instant::now();
        triangles = our_triangles(path)?;
        ours.push(t.elapsed());
        let t = Instant::now();
        std::hint::black_box(tobj_triangles(path)?);
        theirs.push(t.elapsed());
    }
    Ok((median(ours), median(theirs), triangles))
}

fn median(mut d: Vec<Duration>) -> Duration {
    d.sort_unstable();
    d[d.len() / 2]
}
