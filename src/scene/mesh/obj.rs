//! Wavefront OBJ/MTL loading through `tobj`, behind a validating pre-pass.
//!
//! `tobj` 4.0.5 panics or misreads some malformed inputs (see [`prepare_obj`] and
//! [`prepare_mtl`]), so every line is checked here first and `tobj` only ever sees a
//! normalized copy of the text in which all indices are absolute and in range, all numbers
//! are finite and every statement has the shape `tobj` expects. `tobj` then does the
//! triangulation, the single-index vertex merge and the split into parts.
//!
//! Vertex positions are read in f64 and written relative to the file's local origin
//! ([`LOCAL_ORIGIN_GRID`]), so that the f32 positions only hold offsets within the mesh
//! however far from zero the file's coordinates are; [`MeshPart::origin`] carries it.

use std::collections::{HashMap, HashSet};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use glam::{DVec3, Vec2, Vec3};

use super::Mesh;
use crate::error::{Error, Result};

/// Material values read from an MTL file, each optional (`None` when the file does not set it).
#[derive(Debug, Clone, PartialEq, Default)]
pub(crate) struct ObjMaterial {
    /// The name given by `newmtl`.
    pub name: String,
    /// Ambient reflectance (`Ka`).
    pub ambient: Option<[f32; 3]>,
    /// Diffuse reflectance (`Kd`).
    pub diffuse: Option<[f32; 3]>,
    /// Specular reflectance (`Ks`).
    pub specular: Option<[f32; 3]>,
    /// Specular exponent (`Ns`).
    pub shininess: Option<f32>,
    /// Diffuse texture (`map_Kd`), resolved relative to the MTL file's directory.
    pub diffuse_texture: Option<PathBuf>,
}

/// One part of an OBJ: a mesh and the material its faces use.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct MeshPart {
    /// The part's name, from the `o`/`g` statement before its faces (`unnamed_object`
    /// when there is none). Parts split by `usemtl` share their object's name.
    pub name: String,
    /// The part's geometry; it satisfies all of [`Mesh`]'s invariants.
    pub mesh: Mesh,
    /// The material named by the `usemtl` in force for these faces, if any.
    pub material: Option<ObjMaterial>,
    /// Where the mesh's object space has its origin in the file's coordinates: positions
    /// are stored relative to it (see [`LOCAL_ORIGIN_GRID`]); the object's model matrix
    /// puts it back, in f64, as `model * T(origin)`.
    pub origin: DVec3,
}

/// The grid a file's local origin is snapped to: the multiple of this spacing nearest the
/// file's first vertex. Vertex positions are parsed in f64 and stored in f32 relative to
/// that origin, so a mesh whose own coordinates are far from zero (a georeferenced model at
/// 1e6) keeps its detail: f32 then only holds the offsets within the mesh. A file whose
/// first vertex is within half a grid step of zero (most assets) keeps the origin at zero
/// and its positions exactly as f32 reads them.
pub(crate) const LOCAL_ORIGIN_GRID: f64 = 256.0;

/// [`LOCAL_ORIGIN_GRID`]'s origin for a first vertex at `p`.
pub(crate) fn local_origin(p: DVec3) -> DVec3 {
    (p / LOCAL_ORIGIN_GRID).round() * LOCAL_ORIGIN_GRID
}

/// Loads an OBJ file and the MTL files it names with `mtllib` (resolved relative to the
/// OBJ's directory; each `map_Kd` relative to its MTL's directory).
///
/// Faces are triangulated as fans (`a b c d` gives `a b c` and `a c d`) and each distinct
/// `v/vt/vn` combination becomes one vertex. A part whose faces carry no `vn` gets smooth
/// normals ([`Mesh::compute_smooth_normals`]); normals given in the file are kept as written.
/// Texcoords are kept as in the file (v up).
///
/// Accepted syntax: `v x y z [w | r g b]` (divided by `w`; colours ignored), `vt u [v [w]]`,
/// `vn x y z`, `f` with 3 or more `v`, `v/vt`, `v//vn` or `v/vt/vn` references (1-based, or
/// negative for relative to the last one defined), `o`, `g`, `mtllib`, `usemtl`. `#` starts a
/// comment anywhere on a line. Lines (`l`), points (`p`), smoothing groups and every other
/// statement are ignored.
///
/// Errors are [`Error::Io`] when the OBJ cannot be read and otherwise [`Error::Mesh`] naming
/// the offending file and line: malformed numbers, non-finite coordinates, indices out of
/// range, a face of fewer than 3 vertices, some of a part's vertices having normals or
/// texcoords and others not, a missing or malformed MTL file (named in the error), a
/// `usemtl` naming a material no earlier `mtllib` defines, no triangles at all, or more than
/// `max_triangles` triangles in the whole file.
pub(crate) fn load_obj(path: &Path, max_triangles: usize) -> Result<Vec<MeshPart>> {
    let bytes = crate::files::read_bounded(path, crate::files::MAX_MESH_FILE_BYTES)?;
    let text = utf8(path, bytes)?;
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    load(path, &text, max_triangles, Some(dir))
}

/// Same as [`load_obj`], from OBJ text in memory (e.g. a model embedded with
/// `include_str!`). `label` names it in errors. There is no directory to resolve material
/// libraries against, so `mtllib` is an error here, and so is `usemtl`.
pub(crate) fn load_obj_str(label: &str, text: &str, max_triangles: usize) -> Result<Vec<MeshPart>> {
    load(Path::new(label), text, max_triangles, None)
}

fn mesh_error(path: &Path, message: impl Into<String>) -> Error {
    Error::Mesh {
        path: path.to_path_buf(),
        message: message.into(),
    }
}

fn line_error(path: &Path, line: usize, message: impl std::fmt::Display) -> Error {
    mesh_error(path, format!("line {line}: {message}"))
}

fn utf8(path: &Path, bytes: Vec<u8>) -> Result<String> {
    String::from_utf8(bytes).map_err(|e| {
        mesh_error(
            path,
            format!(
                "not UTF-8 text (invalid byte at offset {})",
                e.utf8_error().valid_up_to()
            ),
        )
    })
}

/// A line without its comment, split into its keyword and the (trimmed) rest.
fn statement(raw: &str) -> (&str, &str) {
    let line = raw.split('#').next().unwrap_or("").trim();
    match line.split_once(char::is_whitespace) {
        Some((kw, rest)) => (kw, rest.trim()),
        None => (line, ""),
    }
}

/// Parses whitespace-separated finite `f32`s (the same `FromStr` as `tobj`).
fn numbers(rest: &str, what: &str) -> std::result::Result<Vec<f32>, String> {
    rest.split_whitespace()
        .map(|t| match t.parse::<f32>() {
            Ok(x) if x.is_finite() => Ok(x),
            Ok(_) => Err(format!("{what} {t:?} is not finite")),
            Err(_) => Err(format!("{what} {t:?} is not a number")),
        })
        .collect()
}

/// Parses whitespace-separated `f64`s that are finite as `f32` too (vertex positions:
/// parsed in f64 so that a local origin can be subtracted before rounding).
fn numbers_f64(rest: &str, what: &str) -> std::result::Result<Vec<f64>, String> {
    rest.split_whitespace()
        .map(|t| match t.parse::<f64>() {
            Ok(x) if (x as f32).is_finite() => Ok(x),
            Ok(_) => Err(format!("{what} {t:?} is not finite")),
            Err(_) => Err(format!("{what} {t:?} is not a number")),
        })
        .collect()
}

/// The OBJ text rewritten for `tobj`, plus what the pre-pass learned.
struct Prepared {
    text: String,
    /// The local origin subtracted from every vertex ([`local_origin`] of the first).
    origin: DVec3,
    /// Each material library's `tobj` result, keyed by the `mtllib` argument.
    libraries: HashMap<String, tobj::MTLLoadResult>,
    /// All materials in the order `tobj` numbers them (concatenated per `mtllib` statement).
    materials: Vec<ObjMaterial>,
}

/// Counts of the elements defined so far, for resolving face references.
#[derive(Default)]
struct Counts {
    v: usize,
    vt: usize,
    vn: usize,
}

/// Resolves one OBJ index (1-based, or negative relative to `count`) to a 1-based absolute
/// index within `1..=count`.
///
/// `tobj` resolves a negative index as `(count + x) as usize`, which wraps to a huge value
/// when out of range; for `vt`/`vn` it then computes `i * 2 + 1` / `i * 3 + 2` unchecked,
/// which panics on overflow in debug builds (e.g. `f 1//-5` with one `vn`, or
/// `f 1//9000000000000000000`) and can wrap to an in-range, misaligned element in release
/// builds (`f 1//6148914691236517207` reads floats 2..5 of the normal array). An index of 0
/// makes it treat the `vt`/`vn` as absent.
fn resolve(token: &str, count: usize, what: &str) -> std::result::Result<usize, String> {
    let x: i64 = token
        .parse()
        .map_err(|_| format!("{what} index {token:?} is not an integer"))?;
    let resolved = if x > 0 {
        usize::try_from(x).ok().filter(|&i| i <= count)
    } else if x < 0 {
        usize::try_from(x.unsigned_abs())
            .ok()
            .filter(|&back| back <= count)
            .map(|back| count - back + 1)
    } else {
        return Err(format!(
            "{what} index 0 is invalid (OBJ indices start at 1)"
        ));
    };
    resolved.ok_or_else(|| {
        format!("{what} index {x} is out of range ({count} defined before this line)")
    })
}

/// Checks and normalizes the OBJ text; loads the material libraries it names.
///
/// Numbers are rewritten in scientific notation (`{:e}`, the shortest form that reads back
/// as the same `f32`), so that the copy stays about the size of the file: `{}` would spell
/// `1e38` with 39 digits and `1e-45` with 47 characters.
///
/// Besides the index problems described at [`resolve`], this guards against these `tobj`
/// 4.0.5 behaviours: a statement indented with whitespace gets a wrong object name or
/// `mtllib` file name (it splits the raw line at its first space); a trailing `# comment`
/// makes `v` fail or read the comment as a `w`; `v x y z r g b` with a bad colour silently
/// keeps a partial colour; `l` polylines of 3+ points are triangulated like faces; `f` with
/// one or two vertices becomes a degenerate triangle; a missing `mtllib` file is ignored
/// (its error is dropped once any other library loaded) and `usemtl` of an unknown name
/// silently means "no material".
fn prepare_obj(
    label: &Path,
    text: &str,
    max_triangles: usize,
    mtl_dir: Option<&Path>,
) -> Result<Prepared> {
    let mut p = Prepass {
        out: String::with_capacity(text.len()),
        ..Prepass::default()
    };
    for (n, raw) in text.lines().enumerate() {
        let line = n + 1;
        let err = |m: String| line_error(label, line, m);
        let (kw, rest) = statement(raw);
        match kw {
            "v" => p.vertex(rest).map_err(err)?,
            "vt" => p.texcoord(rest).map_err(err)?,
            "vn" => p.normal(rest).map_err(err)?,
            "f" => p.face(rest).map_err(err)?,
            "o" | "g" => {
                let _ = writeln!(p.out, "{kw} {rest}");
            }
            "mtllib" => p.mtllib(rest, mtl_dir, label, line)?,
            "usemtl" => p.usemtl(rest).map_err(err)?,
            // Comments, blank lines, `l`, `p`, `s`, `vp`, curves...: ignored.
            _ => {}
        }
    }
    p.finish(label, max_triangles)
}

/// What one line's check found wrong (the caller adds the file and line).
type LineResult = std::result::Result<(), String>;

/// [`prepare_obj`]'s state as it reads the file: the normalized copy so far and what it
/// has learned.
#[derive(Default)]
struct Prepass {
    out: String,
    /// The local origin, set by the first vertex.
    origin: Option<DVec3>,
    counts: Counts,
    triangles: usize,
    libraries: HashMap<String, tobj::MTLLoadResult>,
    materials: Vec<ObjMaterial>,
    /// The names of the materials defined so far.
    known: HashSet<String>,
}

impl Prepass {
    /// `v x y z [w | r g b]`: divided by `w`, colours dropped, written relative to the local
    /// origin.
    fn vertex(&mut self, rest: &str) -> LineResult {
        let vals = numbers_f64(rest, "vertex coordinate")?;
        let p = match vals.len() {
            3 | 6 => DVec3::new(vals[0], vals[1], vals[2]),
            4 if vals[3] != 0.0 => DVec3::new(vals[0], vals[1], vals[2]) / vals[3],
            4 => return Err("vertex w is zero".into()),
            k => {
                return Err(format!(
                    "a vertex needs x y z, optionally followed by w or by r g b \
                     ({k} numbers given)"
                ));
            }
        };
        if !p.as_vec3().is_finite() {
            return Err("vertex x/w, y/w, z/w is not finite".into());
        }
        let o = *self.origin.get_or_insert_with(|| local_origin(p));
        self.counts.v += 1;
        let p = (p - o).as_vec3();
        let _ = writeln!(self.out, "v {:e} {:e} {:e}", p.x, p.y, p.z);
        Ok(())
    }

    /// `vt u [v [w]]`, written as `vt u v`.
    fn texcoord(&mut self, rest: &str) -> LineResult {
        let vals = numbers(rest, "texcoord")?;
        if !(1..=3).contains(&vals.len()) {
            return Err(format!(
                "a texcoord needs u [v [w]] ({} numbers given)",
                vals.len()
            ));
        }
        self.counts.vt += 1;
        let v = vals.get(1).copied().unwrap_or(0.0);
        let _ = writeln!(self.out, "vt {:e} {v:e}", vals[0]);
        Ok(())
    }

    /// `vn x y z`.
    fn normal(&mut self, rest: &str) -> LineResult {
        let vals = numbers(rest, "normal component")?;
        if vals.len() != 3 {
            return Err(format!(
                "a normal needs x y z ({} numbers given)",
                vals.len()
            ));
        }
        self.counts.vn += 1;
        let _ = writeln!(self.out, "vn {:e} {:e} {:e}", vals[0], vals[1], vals[2]);
        Ok(())
    }

    /// `f` with 3 or more vertex references, each written with absolute indices.
    fn face(&mut self, rest: &str) -> LineResult {
        let refs: Vec<&str> = rest.split_whitespace().collect();
        if refs.len() < 3 {
            return Err(format!(
                "a face needs at least 3 vertices ({} given)",
                refs.len()
            ));
        }
        let corners = refs.len();
        self.out.push('f');
        for r in refs {
            self.face_vertex(r)?;
        }
        self.out.push('\n');
        self.triangles = self.triangles.saturating_add(corners - 2);
        Ok(())
    }

    /// One `v`, `v/vt`, `v//vn` or `v/vt/vn` reference of a face, resolved.
    fn face_vertex(&mut self, r: &str) -> LineResult {
        let parts: Vec<&str> = r.split('/').collect();
        let (v, vt, vn) = match parts[..] {
            [v] => (v, None, None),
            [v, vt] if !vt.is_empty() => (v, Some(vt), None),
            [v, vt, vn] if !vn.is_empty() => (v, (!vt.is_empty()).then_some(vt), Some(vn)),
            _ => {
                return Err(format!(
                    "face vertex {r:?} is not v, v/vt, v//vn or v/vt/vn"
                ));
            }
        };
        let counts = &self.counts;
        let v = resolve(v, counts.v, "vertex")?;
        let _ = write!(self.out, " {v}");
        match (vt, vn) {
            (None, None) => {}
            (Some(vt), None) => {
                let vt = resolve(vt, counts.vt, "texcoord")?;
                let _ = write!(self.out, "/{vt}");
            }
            (None, Some(vn)) => {
                let vn = resolve(vn, counts.vn, "normal")?;
                let _ = write!(self.out, "//{vn}");
            }
            (Some(vt), Some(vn)) => {
                let vt = resolve(vt, counts.vt, "texcoord")?;
                let vn = resolve(vn, counts.vn, "normal")?;
                let _ = write!(self.out, "/{vt}/{vn}");
            }
        }
        Ok(())
    }

    /// `mtllib file`, on `line` of `label`: loads the library from `mtl_dir`.
    fn mtllib(
        &mut self,
        rest: &str,
        mtl_dir: Option<&Path>,
        label: &Path,
        line: usize,
    ) -> Result<()> {
        let err = |m: String| line_error(label, line, m);
        let Some(dir) = mtl_dir else {
            return Err(err(format!(
                "mtllib {rest:?}: material libraries are not supported for an \
                 in-memory OBJ (no directory to resolve them against)"
            )));
        };
        if rest.is_empty() {
            return Err(err("mtllib without a file name".into()));
        }
        let mtl_path = dir.join(rest);
        let (result, mats) = load_mtl(&mtl_path, label, line)?;
        self.known.extend(mats.iter().map(|m| m.name.clone()));
        self.materials.extend(mats);
        self.libraries.insert(rest.to_owned(), result);
        let _ = writeln!(self.out, "mtllib {rest}");
        Ok(())
    }

    /// `usemtl name`, of a material an earlier `mtllib` defined.
    fn usemtl(&mut self, rest: &str) -> LineResult {
        if rest.is_empty() {
            return Err("usemtl without a material name".into());
        }
        if !self.known.contains(rest) {
            return Err(format!(
                "usemtl {rest:?}: no mtllib before this line defines that material"
            ));
        }
        let _ = writeln!(self.out, "usemtl {rest}");
        Ok(())
    }

    /// The file-wide checks (some triangles, not too many), and the result.
    fn finish(self, label: &Path, max_triangles: usize) -> Result<Prepared> {
        let triangles = self.triangles;
        if triangles == 0 {
            return Err(mesh_error(label, "no triangles (the file has no faces)"));
        }
        if triangles > max_triangles {
            return Err(mesh_error(
                label,
                format!("{triangles} triangles exceed the limit of {max_triangles}"),
            ));
        }
        Ok(Prepared {
            text: self.out,
            origin: self.origin.unwrap_or(DVec3::ZERO),
            libraries: self.libraries,
            materials: self.materials,
        })
    }
}

/// Reads, checks and parses one MTL file named on `line` of `obj`.
fn load_mtl(
    path: &Path,
    obj: &Path,
    line: usize,
) -> Result<(tobj::MTLLoadResult, Vec<ObjMaterial>)> {
    let bytes =
        crate::files::read_bounded(path, crate::files::MAX_TEXT_FILE_BYTES).map_err(|e| {
            mesh_error(
                path,
                format!(
                    "cannot read the material library named by {} line {line}: {e}",
                    obj.display()
                ),
            )
        })?;
    let text = utf8(path, bytes)?;
    let clean = prepare_mtl(path, text.strip_prefix('\u{feff}').unwrap_or(&text))?;
    let result = tobj::load_mtl_buf(&mut clean.as_bytes());
    let (mats, _) = result
        .as_ref()
        .map_err(|e| mesh_error(path, format!("invalid material library: {e}")))?;
    let dir = path.parent().unwrap_or(Path::new(""));
    let converted = mats
        .iter()
        .map(|m| ObjMaterial {
            name: m.name.clone(),
            ambient: m.ambient,
            diffuse: m.diffuse,
            specular: m.specular,
            shininess: m.shininess,
            diffuse_texture: m.diffuse_texture.as_ref().map(|t| dir.join(t)),
        })
        .collect();
    Ok((result, converted))
}

/// Checks an MTL file and keeps only the statements this crate uses (`newmtl`, `Ka`, `Kd`,
/// `Ks`, `Ns`, `map_Kd`), normalized; every other statement is dropped unread.
///
/// Guards against `tobj` 4.0.5 panicking on `Ka`/`Kd`/`Ks`/`Ke` with fewer than three
/// numbers (it `unwrap`s a failed `Vec` to `[f32; 3]` conversion): the MTL spec allows
/// `Kd r` meaning `Kd r r r`, which is expanded here; two numbers or none are an error.
fn prepare_mtl(path: &Path, text: &str) -> Result<String> {
    let mut out = String::with_capacity(text.len());
    let mut in_material = false;
    for (n, raw) in text.lines().enumerate() {
        let line = n + 1;
        let err = |m: String| line_error(path, line, m);
        let (kw, rest) = statement(raw);
        let used = matches!(kw, "Ka" | "Kd" | "Ks" | "Ns" | "map_Kd");
        if used && !in_material {
            return Err(err(format!("{kw} before any newmtl")));
        }
        match kw {
            "newmtl" => {
                if rest.is_empty() {
                    return Err(err("newmtl without a material name".into()));
                }
                in_material = true;
                let _ = writeln!(out, "newmtl {rest}");
            }
            "Ka" | "Kd" | "Ks" => {
                if matches!(rest.split_whitespace().next(), Some("spectral" | "xyz")) {
                    return Err(err(format!(
                        "{kw}: only r g b colours are supported, not spectral or xyz"
                    )));
                }
                let c = numbers(rest, kw).map_err(err)?;
                let rgb = match c[..] {
                    [r] => [r, r, r],
                    [r, g, b] => [r, g, b],
                    _ => {
                        return Err(err(format!(
                            "{kw} needs r g b or a single value ({} numbers given)",
                            c.len()
                        )));
                    }
                };
                let _ = writeln!(out, "{kw} {:e} {:e} {:e}", rgb[0], rgb[1], rgb[2]);
            }
            "Ns" => {
                let v = numbers(rest, kw).map_err(err)?;
                let [ns] = v[..] else {
                    return Err(err(format!("Ns needs one number ({} given)", v.len())));
                };
                let _ = writeln!(out, "Ns {ns:e}");
            }
            "map_Kd" => {
                if rest.is_empty() {
                    return Err(err("map_Kd without a file name".into()));
                }
                if rest.starts_with('-') {
                    return Err(err(format!(
                        "map_Kd {rest:?}: texture options (-s, -o, -clamp...) are not supported"
                    )));
                }
                let _ = writeln!(out, "map_Kd {rest}");
            }
            _ => {}
        }
    }
    Ok(out)
}

fn load(
    label: &Path,
    text: &str,
    max_triangles: usize,
    mtl_dir: Option<&Path>,
) -> Result<Vec<MeshPart>> {
    // A UTF-8 byte order mark would otherwise hide the first statement.
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let prepared = prepare_obj(label, text, max_triangles, mtl_dir)?;
    // Spelled out with `..Default::default()` because tobj's `merging` and `reordering`
    // features add fields (which must stay false: they conflict with `single_index`).
    #[allow(clippy::needless_update)]
    let options = tobj::LoadOptions {
        triangulate: true,
        single_index: true,
        ignore_points: true,
        ignore_lines: true,
        ..Default::default()
    };
    let libraries = &prepared.libraries;
    let (models, _) = tobj::load_obj_buf(&mut prepared.text.as_bytes(), &options, |p| {
        p.to_str()
            .and_then(|s| libraries.get(s))
            .cloned()
            .unwrap_or(Err(tobj::LoadError::GenericFailure))
    })
    .map_err(|e| mesh_error(label, format!("invalid OBJ: {e}")))?;

    let mut parts = Vec::with_capacity(models.len());
    for model in models {
        let m = model.mesh;
        if m.indices.is_empty() {
            continue;
        }
        let name = model.name;
        let part_error = |what: &str| {
            mesh_error(
                label,
                format!("object {name:?}: some face vertices have {what} and others do not"),
            )
        };
        let positions: Vec<Vec3> = m.positions.chunks_exact(3).map(Vec3::from_slice).collect();
        let n = positions.len();
        let texcoords = match m.texcoords.len() {
            0 => None,
            k if k == 2 * n => Some(m.texcoords.chunks_exact(2).map(Vec2::from_slice).collect()),
            _ => return Err(part_error("texcoords (vt)")),
        };
        let normals = match m.normals.len() {
            0 => Vec::new(),
            k if k == 3 * n => m.normals.chunks_exact(3).map(Vec3::from_slice).collect(),
            _ => return Err(part_error("normals (vn)")),
        };
        let mut mesh = Mesh {
            positions,
            normals,
            texcoords,
            indices: m.indices,
        };
        if mesh.normals.is_empty() {
            mesh.compute_smooth_normals();
        }
        mesh.validate(label)?;
        let material = match m.material_id {
            None => None,
            Some(id) => Some(prepared.materials.get(id).cloned().ok_or_else(|| {
                mesh_error(label, format!("object {name:?}: material {id} not found"))
            })?),
        };
        parts.push(MeshPart {
            name,
            mesh,
            material,
            origin: prepared.origin,
        });
    }
    if parts.is_empty() {
        return Err(mesh_error(label, "no triangles"));
    }
    Ok(parts)
}

#[cfg(test)]
mod tests {
    use super::super::test_util::temp_dir;
    use super::*;

    const MAX: usize = 1_000_000;

    #[test]
    fn far_vertices_are_stored_relative_to_a_local_origin() {
        // 1e6 + 0.3 is no f32 (spacing 0.0625): parsed in f64, the origin is the multiple
        // of 256 nearest the first vertex, and the f32 positions hold only the offsets.
        let parts =
            load_str("v 1000000.3 -2000000.7 5.25\nv 1000001.3 -2000000.7 5.25\nv 1000000.3 -1999999.7 5.25\nf 1 2 3\n")
                .unwrap();
        let o = parts[0].origin;
        assert_eq!(o, DVec3::new(999936.0, -2000128.0, 0.0));
        let p = parts[0].mesh.positions[0].as_dvec3() + o;
        assert!(
            (p - DVec3::new(1000000.3, -2000000.7, 5.25)).length() < 2e-5,
            "{p}"
        );
        let q = parts[0].mesh.positions[1] - parts[0].mesh.positions[0];
        assert_eq!(q, Vec3::X, "edges are exact at this scale");
        // Near zero nothing moves: positions are what f32 reads.
        let near = load_str("v 100.3 -0.7 5.25\nv 1 0 0\nv 0 1 0\nf 1 2 3\n").unwrap();
        assert_eq!(near[0].origin, DVec3::ZERO);
        assert_eq!(near[0].mesh.positions[0], Vec3::new(100.3, -0.7, 5.25));
    }

    fn load_str(text: &str) -> Result<Vec<MeshPart>> {
        load_obj_str("test.obj", text, MAX)
    }

    fn one(text: &str) -> Mesh {
        let mut parts = load_str(text).unwrap();
        assert_eq!(parts.len(), 1);
        parts.remove(0).mesh
    }

    /// The error message, checking that it is an `Error::Mesh` naming `path`.
    fn mesh_err(r: Result<Vec<MeshPart>>, path: &Path) -> String {
        match r {
            Err(Error::Mesh { path: p, message }) => {
                assert_eq!(p, path, "error names {p:?}: {message}");
                message
            }
            other => panic!("expected Error::Mesh for {path:?}, got {other:?}"),
        }
    }

    fn str_err(text: &str) -> String {
        mesh_err(load_str(text), Path::new("test.obj"))
    }

    /// The triangles as position triples.
    fn tri_positions(m: &Mesh) -> Vec<[Vec3; 3]> {
        m.indices
            .chunks(3)
            .map(|t| [0, 1, 2].map(|k| m.positions[t[k] as usize]))
            .collect()
    }

    const QUAD: &str = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n";

    #[test]
    fn quad_is_triangulated_as_a_fan() {
        let m = one(QUAD);
        assert_eq!(m.triangle_count(), 2);
        let (a, b, c, d) = (Vec3::ZERO, Vec3::X, Vec3::new(1.0, 1.0, 0.0), Vec3::Y);
        assert_eq!(tri_positions(&m), vec![[a, b, c], [a, c, d]]);
        assert!(m.texcoords.is_none());
    }

    #[test]
    fn missing_normals_are_computed() {
        let m = one(QUAD);
        // A CCW quad in the XY plane seen from +Z: every smooth normal is +Z.
        assert_eq!(m.normals.len(), 4);
        assert!(m.normals.iter().all(|&n| n == Vec3::Z), "{:?}", m.normals);
    }

    #[test]
    fn given_normals_and_texcoords_are_kept() {
        let text = "v 0 0 0\nv 1 0 0\nv 0 1 0\n\
                    vt 0.25 0.5\nvt 0.75 0.5\nvt 0.5 1\n\
                    vn 0 0 2\nvn 1 0 0\nvn 0 -1 0\n\
                    f 1/1/3 2/2/1 3/3/2\n";
        let m = one(text);
        let tc = m.texcoords.as_ref().unwrap();
        let expect = [
            (Vec3::ZERO, Vec2::new(0.25, 0.5), Vec3::NEG_Y),
            (Vec3::X, Vec2::new(0.75, 0.5), Vec3::new(0.0, 0.0, 2.0)),
            (Vec3::Y, Vec2::new(0.5, 1.0), Vec3::X),
        ];
        for (k, &i) in m.indices.iter().enumerate() {
            let i = i as usize;
            assert_eq!((m.positions[i], tc[i], m.normals[i]), expect[k]);
        }
    }

    #[test]
    fn relative_indices_comments_and_w_are_understood() {
        let text = "# header\n  v 4 0 0 2 # w = 2\n\tv 0 1 0\nv 0 0 1   # trailing\n\
                    vt 0.5\nf -3/-1 -2/-1 -1/-1 # face\nl 1 2 3\np 1\ns off\n";
        let m = one(text);
        assert_eq!(m.triangle_count(), 1, "the l line must not become a face");
        assert_eq!(m.positions, vec![Vec3::X * 2.0, Vec3::Y, Vec3::Z]);
        // `vt u` means v = 0.
        assert_eq!(m.texcoords.unwrap(), vec![Vec2::new(0.5, 0.0); 3]);
    }

    #[test]
    fn byte_order_mark_and_crlf_are_accepted() {
        let m = one("\u{feff}v 0 0 0\r\nv 1 0 0\r\nv 0 1 0\r\nf 1 2 3\r\n");
        assert_eq!(m.positions, vec![Vec3::ZERO, Vec3::X, Vec3::Y]);
    }

    #[test]
    fn names_groups_and_parts() {
        let text = "v 0 0 0\nv 1 0 0\nv 0 1 0\n  o first one\nf 1 2 3\ng\nf 3 2 1\no empty\n";
        let parts = load_str(text).unwrap();
        let names: Vec<&str> = parts.iter().map(|p| p.name.as_str()).collect();
        assert_eq!(names, ["first one", "unnamed_object"]);
        assert!(parts.iter().all(|p| p.material.is_none()));
        // The second part's normals face -Z (its triangle winds the other way).
        assert!(parts[1].mesh.normals.iter().all(|&n| n == Vec3::NEG_Z));
    }

    #[test]
    fn out_of_range_and_malformed_indices_are_errors() {
        let v = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvn 0 0 1\n";
        for (face, needle) in [
            ("f 1 2 4", "vertex index 4 is out of range"),
            ("f 1 2 -4", "vertex index -4 is out of range"),
            ("f 0 1 2", "index 0"),
            ("f 1/2 2/1 3/1", "texcoord index 2"),
            ("f 1//2 2//1 3//1", "normal index 2"),
            // The next four panic inside tobj 4.0.5 in debug builds (overflow); in release the
            // last one wraps and silently reads a misaligned normal.
            ("f 1//-5 2//-5 3//-5", "normal index -5"),
            ("f 1//9000000000000000000 2//1 3//1", "out of range"),
            ("f 1/-9223372036854775808 2/1 3/1", "out of range"),
            ("f 1//6148914691236517207 2//1 3//1", "out of range"),
            ("f 1 2 x", "not an integer"),
            ("f 1/1/1/1 2 3", "not v, v/vt"),
            ("f 1 2", "at least 3"),
            ("f 1/ 2/ 3/", "not v, v/vt"),
        ] {
            let msg = str_err(&format!("{v}{face}\n"));
            assert!(
                msg.contains("line 6") && msg.contains(needle),
                "{face}: {msg}"
            );
        }
        // A reference to a vertex defined only later is out of range too.
        let msg = str_err("f 1 2 3\nv 0 0 0\nv 1 0 0\nv 0 1 0\n");
        assert!(msg.contains("line 1"), "{msg}");
    }

    #[test]
    fn empty_and_faceless_files_are_errors() {
        for text in [
            "",
            "\n\n",
            "# nothing\n",
            "v 0 0 0\nv 1 0 0\nv 0 1 0\n",
            "l 1 2\n",
        ] {
            assert!(str_err(text).contains("no triangles"), "{text:?}");
        }
    }

    #[test]
    fn non_finite_and_malformed_numbers_are_errors() {
        let face = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
        for (bad, needle) in [
            ("v nan 0 0", "not finite"),
            ("v 0 inf 0", "not finite"),
            ("v 0 0 -infinity", "not finite"),
            ("v 1e39 0 0", "not finite"),
            ("v 1e38 0 0 1e-38", "not finite"),
            ("v 1 2 3 0", "w is zero"),
            ("v 1 2", "2 numbers"),
            ("v 1 2 3 4 5", "5 numbers"),
            ("v 1 2 3 a b c", "not a number"),
            ("v 1,0 2 3", "not a number"),
            ("vt nan 0", "not finite"),
            ("vt", "0 numbers"),
            ("vn 0 NaN 1", "not finite"),
            ("vn 0 1", "2 numbers"),
        ] {
            let msg = str_err(&format!("{bad}\n{face}"));
            assert!(
                msg.contains("line 1") && msg.contains(needle),
                "{bad}: {msg}"
            );
        }
    }

    #[test]
    fn partly_missing_normals_or_texcoords_are_errors() {
        let v = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvt 0 0\nvn 0 0 1\n";
        let msg = str_err(&format!("{v}f 1//1 2//1 3\n"));
        assert!(msg.contains("normals"), "{msg}");
        let msg = str_err(&format!("{v}f 1/1 2/1 3/1\nf 2 4 3\n"));
        assert!(msg.contains("texcoords"), "{msg}");
    }

    #[test]
    fn triangle_limit_is_enforced() {
        // A quad and a pentagon: 2 + 3 = 5 triangles.
        let text = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv -1 0.5 0\nf 1 2 3 4\nf 1 2 3 4 5\n";
        assert_eq!(
            load_obj_str("t", text, 5).unwrap()[0].mesh.triangle_count(),
            5
        );
        let msg = mesh_err(load_obj_str("t", text, 4), Path::new("t"));
        assert!(
            msg.contains("5 triangles") && msg.contains("limit of 4"),
            "{msg}"
        );
        assert!(load_obj_str("t", text, 0).is_err());
    }

    #[test]
    fn materials_are_refused_in_memory() {
        assert!(str_err(&format!("mtllib a.mtl\n{QUAD}")).contains("mtllib"));
        assert!(str_err(&format!("usemtl red\n{QUAD}")).contains("usemtl"));
    }

    #[test]
    fn non_utf8_file_is_an_error() {
        let dir = temp_dir("utf8");
        let path = dir.join("latin1.obj");
        let mut bytes = QUAD.as_bytes().to_vec();
        bytes.extend(b"o caf\xe9\n");
        std::fs::write(&path, bytes).unwrap();
        assert!(mesh_err(load_obj(&path, MAX), &path).contains("UTF-8"));
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn missing_obj_file_is_an_io_error_naming_it() {
        let dir = temp_dir("missing");
        let path = dir.join("nope.obj");
        match load_obj(&path, MAX) {
            Err(e @ Error::Io { .. }) => {
                assert!(matches!(&e, Error::Io { path: p, .. } if *p == path));
                assert!(e.to_string().contains("nope.obj"), "{e}");
            }
            other => panic!("{other:?}"),
        }
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn missing_mtllib_is_an_error_naming_it() {
        let dir = temp_dir("nomtl");
        let obj = dir.join("m.obj");
        std::fs::write(&obj, format!("mtllib gone.mtl\n{QUAD}")).unwrap();
        let msg = mesh_err(load_obj(&obj, MAX), &dir.join("gone.mtl"));
        assert!(msg.contains("line 1"), "{msg}");
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn materials_are_read_and_textures_resolved_from_the_mtl_directory() {
        let dir = temp_dir("mtl");
        std::fs::create_dir_all(dir.join("mats")).unwrap();
        std::fs::write(
            dir.join("mats/lib.mtl"),
            "# lib\nnewmtl red\nKa 0.1 0.2 0.3\nKd 0.5 # one value means grey\n\
             Ks 1 1 1\nNs 64\nillum 2\nKe 0 0 0\nd 1\nmap_Kd tex/red.png\n\
             newmtl plain\nKd 0 0 1\n",
        )
        .unwrap();
        let text =
            format!("mtllib mats/lib.mtl\n{QUAD}usemtl red\nf 1 2 3\nusemtl plain\nf 1 3 4\n");
        std::fs::write(dir.join("m.obj"), text).unwrap();
        let parts = load_obj(&dir.join("m.obj"), MAX).unwrap();
        assert_eq!(parts.len(), 3);
        assert!(parts[0].material.is_none());
        assert_eq!(parts[0].mesh.triangle_count(), 2);
        let red = parts[1].material.as_ref().unwrap();
        assert_eq!(
            *red,
            ObjMaterial {
                name: "red".into(),
                ambient: Some([0.1, 0.2, 0.3]),
                diffuse: Some([0.5, 0.5, 0.5]),
                specular: Some([1.0, 1.0, 1.0]),
                shininess: Some(64.0),
                diffuse_texture: Some(dir.join("mats").join("tex/red.png")),
            }
        );
        let plain = parts[2].material.as_ref().unwrap();
        assert_eq!(plain.name, "plain");
        assert_eq!(plain.diffuse, Some([0.0, 0.0, 1.0]));
        assert_eq!((plain.ambient, plain.shininess), (None, None));
        assert_eq!(plain.diffuse_texture, None);
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn malformed_mtl_files_are_errors_naming_them() {
        let dir = temp_dir("badmtl");
        let mtl = dir.join("bad.mtl");
        let obj = dir.join("m.obj");
        std::fs::write(&obj, format!("mtllib bad.mtl\n{QUAD}")).unwrap();
        for (body, needle) in [
            // `Kd 1 1` and a bare `Ka` make tobj 4.0.5 panic (unwrap in parse_float3).
            ("newmtl a\nKd 1 1\n", "2 numbers"),
            ("newmtl a\nKa\n", "0 numbers"),
            ("newmtl a\nKs 1 nan 1\n", "not finite"),
            ("newmtl a\nKd spectral file.rfl\n", "spectral"),
            ("newmtl a\nNs\n", "Ns"),
            ("newmtl a\nNs high\n", "not a number"),
            ("newmtl\n", "newmtl without"),
            ("Kd 1 1 1\n", "before any newmtl"),
            ("newmtl a\nmap_Kd\n", "map_Kd without"),
            ("newmtl a\nmap_Kd -s 2 2 1 t.png\n", "options"),
        ] {
            std::fs::write(&mtl, body).unwrap();
            let msg = mesh_err(load_obj(&obj, MAX), &mtl);
            assert!(msg.contains(needle), "{body:?}: {msg}");
        }
        std::fs::write(&mtl, "newmtl a\n").unwrap();
        std::fs::write(&obj, format!("mtllib bad.mtl\n{QUAD}usemtl b\n")).unwrap();
        let msg = mesh_err(load_obj(&obj, MAX), &obj);
        assert!(msg.contains("usemtl \"b\""), "{msg}");
        let _ = std::fs::remove_dir_all(&dir);
    }

    fn asset(name: &str) -> PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("assets/models")
            .join(name)
    }

    #[test]
    fn bundled_crate_loads_with_its_material() {
        let path = asset("crate.obj");
        if !path.exists() {
            return;
        }
        let parts = load_obj(&path, MAX).unwrap();
        assert_eq!(parts.len(), 1);
        let part = &parts[0];
        assert_eq!(part.mesh.triangle_count(), 12);
        assert!(part.mesh.texcoords.is_some());
        for t in tri_positions(&part.mesh) {
            let n = (t[1] - t[0]).cross(t[2] - t[0]);
            assert!(n.dot(t[0] + t[1] + t[2]) > 0.0, "inward face {t:?}");
        }
        let mat = part.material.as_ref().unwrap();
        assert!(mat.diffuse_texture.as_ref().unwrap().is_file(), "{mat:?}");
    }

    #[test]
    fn bundled_bunny_loads_from_a_string() {
        let path = asset("bunny.obj");
        let Ok(text) = std::fs::read_to_string(&path) else {
            return;
        };
        let parts = load_obj_str("bunny", &text, MAX).unwrap();
        let faces = text.lines().filter(|l| l.starts_with("f ")).count();
        let total: usize = parts.iter().map(|p| p.mesh.triangle_count()).sum();
        assert_eq!(total, faces);
        let m = &parts[0].mesh;
        assert!(m.normals.iter().all(|n| (n.length() - 1.0).abs() < 1e-4));
        let msg = mesh_err(load_obj_str("bunny", &text, 100), Path::new("bunny"));
        assert!(msg.contains(&format!("{faces} triangles")), "{msg}");
    }
}
