//! Wavefront OBJ/MTL loading, lenient about what real exporters write.
//!
//! The parser is this crate's own (it used to hand a checked copy of the text to `tobj`,
//! which panics on some malformed input and cannot do what real files need: decode Latin-1
//! and UTF-16, ear-clip non-convex polygons, read vertex colours, skip bad faces with a
//! warning). Every line is checked; what is skipped or guessed becomes a [`Warnings`]
//! entry, what cannot be read at all (a malformed number, `nan`) an error naming the line.
//!
//! Vertex positions are read in f64 and written relative to the file's local origin
//! ([`LOCAL_ORIGIN_GRID`]), so that the f32 positions only hold offsets within the mesh
//! however far from zero the file's coordinates are; [`MeshPart::origin`] carries it.
//!
//! The parts: [`values`] reads a statement's numbers (`v`, `vt`, `vn`, MTL values),
//! [`faces`] resolves a face's corner references and collects the triangles into groups,
//! [`parts`] turns what a parser read into the file's meshes; this file holds the entry
//! points and the single-threaded parser, [`chunked`] the parallel one.

use std::path::{Path, PathBuf};

use glam::{DVec3, Vec3};

use super::polygon;
use super::{Mesh, MeshFile, file_error};
use crate::error::{Error, Result};
use crate::progress::Progress;
use crate::scene::warnings::{WarningKind, Warnings};

mod against_tobj;
#[cfg(test)]
mod against_tobj_tests;
mod chunked;
mod faces;
mod lex;
mod mtl;
#[cfg(test)]
mod parallel_tests;
mod parts;
#[cfg(test)]
mod tests;
mod values;

use self::faces::{Corner, Direct, Groups, Sink, check_face, face_corners};
use self::parts::Parsed;
use self::values::{
    Attribute, Value, attribute, normal_values, numbers, statement, texcoord_values, vertex_values,
};

/// For `bench --suite meshes` (re-exported by `scene::mesh` where the bench needs it).
#[allow(unused_imports)]
pub(crate) use against_tobj::time_against_tobj;
pub(crate) use mtl::ObjMaterial;

/// One part of a mesh file: a mesh and the material its faces use.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct MeshPart {
    /// The part's name, from the `o`/`g` statement before its faces (`unnamed_object`
    /// when there is none). Parts split by `usemtl` share their object's name.
    pub name: String,
    /// The part's geometry; it satisfies all of [`Mesh`]'s invariants.
    pub mesh: Mesh,
    /// The material named by the `usemtl` in force for these faces, if a library defines it.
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

/// [`load_obj_bytes`] of the file at `path`; [`Error::Io`] when it cannot be read.
#[cfg(test)]
pub(crate) fn load_obj(path: &Path, max_triangles: usize) -> Result<MeshFile> {
    let bytes = crate::files::read_bounded(path, crate::files::MAX_MESH_FILE_BYTES)?;
    load_obj_bytes(path, bytes, max_triangles)
}

/// Loads the OBJ file `path` (its `bytes`, already read) and the MTL files it names with `mtllib` (resolved relative to the
/// OBJ's directory; each `map_Kd` relative to its MTL's directory, see [`mtl`]).
///
/// Convex polygons are triangulated as fans (`a b c d` gives `a b c` and `a c d`), others
/// by ear clipping, so the triangles cover the polygon. Each distinct `v/vt/vn`
/// combination becomes one vertex. A part whose corners do not all carry a `vn` gets
/// smooth normals ([`Mesh::compute_smooth_normals`]); normals given in the file are kept
/// as written. Texcoords are kept as in the file (v up). `v x y z r g b` gives the vertex
/// a colour ([`Mesh::colors`]).
///
/// Accepted syntax: `v x y z [w | r g b]` (divided by `w`), `vt u [v [w]]`, `vn x y z`,
/// `f` with `v`, `v/vt`, `v//vn` or `v/vt/vn` references (1-based, or negative for
/// relative to the last one defined), `o`, `g`, `mtllib`, `usemtl`. `#` starts a comment
/// anywhere on a line. Numbers are Rust's `f64` syntax (`1e-5`, `-.5`, `+1`, `1.`).
/// Smoothing groups and free-form geometry are ignored.
///
/// Texts of [`CHUNKED_FROM_BYTES`] and more are parsed in chunks on all cores
/// ([`chunked`]), with the same result as the single-threaded parser that reads smaller
/// ones; a progress bar shows on a terminal when it takes over a second.
///
/// Accepted with a warning (see [`WarningKind`]): text in Latin-1/Windows-1252 or UTF-16
/// with a byte order mark; `l` and `p`; numbers with the exponent's sign before the `e`
/// (`3.1+e2`, read as `3.1e+2`); polygons that use a vertex twice (the repeated corners
/// dropped, the rest triangulated); faces with an index out of range or fewer than 3
/// distinct corners (skipped); parts where only some corners have `vt`/`vn`
/// or only some vertices a colour; a missing or unreadable `mtllib`, one after the first
/// face, a `usemtl` naming no known material (the default material); the MTL quirks of
/// [`mtl`].
///
/// Errors are [`Error::Mesh`]
/// naming the file and line: binary data, a malformed or non-finite number, a malformed
/// face reference, no triangles at all (saying so when the file has only lines and
/// points), or more than `max_triangles` triangles. A file of vertices and no faces (no
/// `l` or free-form statements either; `p` at most) is a point cloud of every vertex
/// ([`Parsed::point_cloud`]).
pub(crate) fn load_obj_bytes(
    path: &Path,
    bytes: Vec<u8>,
    max_triangles: usize,
) -> Result<MeshFile> {
    let mut warnings = Warnings::default();
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    if bytes.len() < CHUNKED_FROM_BYTES {
        let text = super::text::decode(path, bytes, &mut warnings)?;
        return parse(path, &text, max_triangles, Some(dir), warnings);
    }
    let text = super::text::decode_bytes(path, bytes, &mut warnings)?;
    let name = path.file_name().unwrap_or(path.as_os_str());
    let progress = Progress::bytes(name.to_string_lossy(), text.len() as u64);
    let opt = chunked::Options {
        label: path,
        max_triangles,
        mtl_dir: Some(dir),
        chunk_bytes: chunk_bytes(text.len()),
        progress: &progress,
    };
    chunked::parse(&text, &opt, warnings)
}

/// Texts from this size on are parsed in chunks on all cores ([`chunked`]); smaller ones
/// on one thread.
const CHUNKED_FROM_BYTES: usize = 1 << 20;

/// The chunk size for a text of `len` bytes: a few chunks per core, 1 to 16 MiB each.
fn chunk_bytes(len: usize) -> usize {
    (len / (4 * rayon::current_num_threads())).clamp(1 << 20, 16 << 20)
}

/// Same as `load_obj`, from OBJ text in memory (e.g. a model embedded with
/// `include_str!`). `label` names it in errors. There is no directory to resolve material
/// libraries against, so a `mtllib` is a missing library (a warning).
pub(crate) fn load_obj_str(label: &str, text: &str, max_triangles: usize) -> Result<MeshFile> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let label = Path::new(label);
    if text.len() < CHUNKED_FROM_BYTES {
        return parse(label, text, max_triangles, None, Warnings::default());
    }
    let progress = Progress::hidden();
    let opt = chunked::Options {
        label,
        max_triangles,
        mtl_dir: None,
        chunk_bytes: chunk_bytes(text.len()),
        progress: &progress,
    };
    chunked::parse(text.as_bytes(), &opt, Warnings::default())
}

fn line_error(path: &Path, line: usize, message: impl std::fmt::Display) -> Error {
    file_error(path, format!("line {line}: {message}"))
}

/// Free-form geometry statements: not drawn.
fn is_free_form(kw: &str) -> bool {
    matches!(
        kw,
        "vp" | "cstype"
            | "deg"
            | "bmat"
            | "step"
            | "curv"
            | "curv2"
            | "surf"
            | "parm"
            | "trim"
            | "hole"
            | "scrv"
            | "sp"
            | "end"
            | "con"
    )
}

/// The single-threaded parser's state as it reads the file, line by line (the oracle the
/// chunked parser is tested against, and the path for small files).
struct Parser<'a> {
    mtl_dir: Option<&'a Path>,
    out: Parsed<'a>,
    any_color: bool,
    groups: Groups,
    scratch: Vec<Corner>,
}

/// Parses OBJ `text` on one thread.
fn parse(
    label: &Path,
    text: &str,
    max_triangles: usize,
    mtl_dir: Option<&Path>,
    warnings: Warnings,
) -> Result<MeshFile> {
    let mut p = Parser {
        mtl_dir,
        out: Parsed {
            label,
            warnings,
            origin: None,
            positions: Vec::new(),
            colors: Vec::new(),
            texcoords: Vec::new(),
            normals: Vec::new(),
            groups: Vec::new(),
            triangles: 0,
            max_triangles,
            not_drawn: 0,
            point_statements: 0,
            libraries: mtl::Libraries::default(),
        },
        any_color: false,
        groups: Groups::new(),
        scratch: Vec::new(),
    };
    for (n, raw) in text.lines().enumerate() {
        p.line(n + 1, raw)?;
    }
    let mut out = p.out;
    out.groups = p.groups.finish();
    if !p.any_color {
        out.colors = Vec::new();
    }
    out.finish()
}

impl Parser<'_> {
    fn line(&mut self, line: usize, raw: &str) -> Result<()> {
        let label = self.out.label;
        let (kw, rest) = statement(raw);
        let what = match kw {
            "v" => Attribute::Position,
            "vt" => Attribute::Texcoord,
            "vn" => Attribute::Normal,
            "f" => return self.face(rest, line),
            "o" | "g" => {
                self.groups.object(rest);
                return Ok(());
            }
            "mtllib" => {
                let o = &mut self.out;
                if o.triangles > 0 {
                    let kind = WarningKind::LateMaterialLibrary;
                    o.warnings.add(label, kind, Some(line), || rest.to_owned());
                }
                return o
                    .libraries
                    .load(rest, self.mtl_dir, label, line, &mut o.warnings);
            }
            "usemtl" => {
                self.groups.use_material(rest, line);
                return Ok(());
            }
            "l" | "p" => {
                self.out.not_drawn += 1;
                self.out.point_statements += usize::from(kw == "p");
                let kind = WarningKind::LinesAndPoints;
                self.out.warnings.add(label, kind, Some(line), String::new);
                return Ok(());
            }
            kw if is_free_form(kw) => {
                self.out.not_drawn += 1;
                let kind = WarningKind::FreeFormGeometry;
                self.out
                    .warnings
                    .add(label, kind, Some(line), || kw.to_owned());
                return Ok(());
            }
            // Comments, blank lines, smoothing and merging groups, display attributes:
            // ignored.
            _ => return Ok(()),
        };
        let mut quirk = None;
        let value = attribute(what, rest, &mut quirk).map_err(|m| line_error(label, line, m))?;
        if let Some(t) = quirk {
            let kind = WarningKind::SignBeforeExponent;
            self.out.warnings.add(label, kind, Some(line), || t);
        }
        let o = &mut self.out;
        match value {
            Value::Position(p, color) => {
                let origin = *o.origin.get_or_insert_with(|| local_origin(p));
                o.positions.push((p - origin).as_vec3());
                o.colors.push(color);
                self.any_color |= color.is_some();
            }
            Value::Texcoord(t) => o.texcoords.push(t),
            Value::Normal(n) => o.normals.push(n),
        }
        Ok(())
    }

    /// `f` with its corner references: triangulated into the current group, or skipped
    /// with a warning when it references nothing or has under 3 distinct corners.
    fn face(&mut self, rest: &str, line: usize) -> Result<()> {
        let o = &mut self.out;
        let counts = [o.positions.len(), o.texcoords.len(), o.normals.len()];
        let mut sink = Direct {
            label: o.label,
            warnings: &mut o.warnings,
        };
        let corners = &mut self.scratch;
        let skip = face_corners(rest, counts, line, corners, &mut sink)
            .map_err(|m| line_error(o.label, line, m))?;
        if let Err(why) = check_face(corners, skip, line, &mut sink) {
            let kind = WarningKind::InvalidFace;
            o.warnings.add(o.label, kind, Some(line), || why);
            return Ok(());
        }
        o.triangles = o.triangles.saturating_add(corners.len() - 2);
        if o.triangles > o.max_triangles {
            // Over the budget: only counted from here on, for the message.
            return Ok(());
        }
        if corners.len() == 3 {
            self.groups.current.corners.extend_from_slice(corners);
            return Ok(());
        }
        let points: Vec<Vec3> = corners.iter().map(|c| o.positions[c.v as usize]).collect();
        let t = polygon::triangulate(&points);
        if t.fan_fallback {
            let kind = WarningKind::LargePolygonFan;
            o.warnings.add(o.label, kind, Some(line), || {
                format!("{} corners", corners.len())
            });
        }
        for tri in t.triangles {
            self.groups.current.corners.extend(tri.map(|k| corners[k]));
        }
        Ok(())
    }
}

/// A texture or library path as written, with Windows separators made `/`.
pub(crate) fn portable_path(raw: &str) -> PathBuf {
    PathBuf::from(raw.replace('\\', "/"))
}
