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

use std::path::{Path, PathBuf};

use glam::{DVec3, Vec2, Vec3};

use super::polygon;
use super::{Mesh, MeshFile, file_error, over_budget};
use crate::error::{Error, Result};
use crate::progress::Progress;
use crate::scene::warnings::{WarningKind, Warnings};

mod against_tobj;
#[cfg(test)]
mod against_tobj_tests;
mod chunked;
mod lex;
mod mtl;
#[cfg(test)]
mod parallel_tests;
#[cfg(test)]
mod tests;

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

/// Same as [`load_obj`], from OBJ text in memory (e.g. a model embedded with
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

/// A line without its comment, split into its keyword and the (trimmed) rest.
fn statement(raw: &str) -> (&str, &str) {
    let line = raw.split('#').next().unwrap_or("").trim();
    match line.split_once(char::is_whitespace) {
        Some((kw, rest)) => (kw, rest.trim()),
        None => (line, ""),
    }
}

/// `t` when it writes its exponent's sign before the `e` (`3.1+e2`, `2-E5`, as some
/// exporters do): read as `3.1e+2` (what assimp reads), `None` for anything else.
fn sign_before_exponent<F: std::str::FromStr>(t: &str) -> Option<F> {
    let at = t.char_indices().skip(1).find_map(|(i, c)| {
        (matches!(c, '+' | '-') && matches!(t.as_bytes().get(i + 1), Some(b'e' | b'E')))
            .then_some(i)
    })?;
    let (mantissa, sign, digits) = (&t[..at], &t[at..=at], &t[at + 2..]);
    let plain = !mantissa.contains(['e', 'E']) && mantissa.parse::<F>().is_ok();
    let exponent = !digits.is_empty() && digits.bytes().all(|b| b.is_ascii_digit());
    (plain && exponent)
        .then(|| format!("{mantissa}e{sign}{digits}").parse().ok())
        .flatten()
}

/// Parses whitespace-separated `F`s that pass `finite`. With `lenient`, a number that
/// writes its exponent's sign before the `e` is read (see [`sign_before_exponent`]) and
/// the first such token is left in `quirk`.
fn read_numbers<F: std::str::FromStr + Copy>(
    rest: &str,
    what: &str,
    finite: fn(F) -> bool,
    lenient: Option<&mut Option<String>>,
) -> std::result::Result<Vec<F>, String> {
    let mut quirk = lenient;
    rest.split_whitespace()
        .map(|t| {
            let x = match t.parse::<F>() {
                Ok(x) => x,
                Err(_) => match (&mut quirk, sign_before_exponent::<F>(t)) {
                    (Some(q), Some(x)) => {
                        q.get_or_insert_with(|| format!("{t:?}"));
                        x
                    }
                    _ => return Err(format!("{what} {t:?} is not a number")),
                },
            };
            if finite(x) {
                Ok(x)
            } else {
                Err(format!("{what} {t:?} is not finite"))
            }
        })
        .collect()
}

/// Parses whitespace-separated finite `f32`s (MTL values: strict).
fn numbers(rest: &str, what: &str) -> std::result::Result<Vec<f32>, String> {
    read_numbers(rest, what, f32::is_finite, None)
}

/// `v x y z [w | r g b]` from its numbers (parsed in f64): the position divided by `w`,
/// and the colour.
fn vertex_values(vals: &[f64]) -> std::result::Result<(DVec3, Option<Vec3>), String> {
    let p = DVec3::new(
        *vals.first().unwrap_or(&0.0),
        *vals.get(1).unwrap_or(&0.0),
        *vals.get(2).unwrap_or(&0.0),
    );
    let (p, color) = match vals.len() {
        3 => (p, None),
        6 => (p, Some(DVec3::new(vals[3], vals[4], vals[5]).as_vec3())),
        4 if vals[3] != 0.0 => (p / vals[3], None),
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
    if let Some(c) = color
        && c.min_element() < 0.0
    {
        return Err(format!("vertex colour {c} is negative"));
    }
    Ok((p, color))
}

/// `vt u [v [w]]` from its numbers (`v` is 0 when absent).
fn texcoord_values(vals: &[f32]) -> std::result::Result<Vec2, String> {
    if !(1..=3).contains(&vals.len()) {
        return Err(format!(
            "a texcoord needs u [v [w]] ({} numbers given)",
            vals.len()
        ));
    }
    Ok(Vec2::new(vals[0], vals.get(1).copied().unwrap_or(0.0)))
}

/// `vn x y z` from its numbers.
fn normal_values(vals: &[f32]) -> std::result::Result<Vec3, String> {
    let [x, y, z] = vals[..] else {
        return Err(format!(
            "a normal needs x y z ({} numbers given)",
            vals.len()
        ));
    };
    Ok(Vec3::new(x, y, z))
}

/// Which of `v`, `vt`, `vn` a statement defines.
#[derive(Clone, Copy)]
enum Attribute {
    Position,
    Texcoord,
    Normal,
}

/// A `v`/`vt`/`vn` statement's value, read from its `rest` by the `str` path.
enum Value {
    Position(DVec3, Option<Vec3>),
    Texcoord(Vec2),
    Normal(Vec3),
}

/// Reads the `v`, `vt` or `vn` statement `rest`; `quirk` gets the first number written
/// with its exponent's sign before the `e`.
fn attribute(
    what: Attribute,
    rest: &str,
    quirk: &mut Option<String>,
) -> std::result::Result<Value, String> {
    let finite32 = f32::is_finite;
    Ok(match what {
        Attribute::Position => {
            let finite = |x: f64| (x as f32).is_finite();
            let vals = read_numbers(rest, "vertex coordinate", finite, Some(quirk))?;
            let (p, c) = vertex_values(&vals)?;
            Value::Position(p, c)
        }
        Attribute::Texcoord => {
            let vals = read_numbers(rest, "texcoord", finite32, Some(quirk))?;
            Value::Texcoord(texcoord_values(&vals)?)
        }
        Attribute::Normal => {
            let vals = read_numbers(rest, "normal component", finite32, Some(quirk))?;
            Value::Normal(normal_values(&vals)?)
        }
    })
}

/// Resolves one OBJ index (1-based, or negative relative to `count`) to a 0-based index
/// below `count`. `Err(Ok(message))` is a reference to nothing (the face is skipped),
/// `Err(Err(message))` a token that is no integer (an error).
fn resolve(
    token: &str,
    count: usize,
    what: &str,
) -> std::result::Result<u32, std::result::Result<String, String>> {
    let x: i64 = token
        .parse()
        .map_err(|_| Err(format!("{what} index {token:?} is not an integer")))?;
    let resolved = if x > 0 {
        usize::try_from(x)
            .ok()
            .filter(|&i| i <= count)
            .map(|i| i - 1)
    } else if x < 0 {
        usize::try_from(x.unsigned_abs())
            .ok()
            .filter(|&back| back <= count)
            .map(|back| count - back)
    } else {
        return Err(Ok(format!(
            "{what} index 0 is invalid (OBJ indices start at 1)"
        )));
    };
    resolved
        .and_then(|i| u32::try_from(i).ok())
        .filter(|&i| i != Corner::NONE)
        .ok_or_else(|| {
            Ok(format!(
                "{what} index {x} is out of range ({count} defined before this line)"
            ))
        })
}

/// One corner of a face: its position, texcoord and normal (0-based; [`Corner::NONE`]
/// where the reference has none). Twelve bytes: millions of them are copied.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
struct Corner {
    v: u32,
    t: u32,
    n: u32,
}

impl Corner {
    /// No texcoord or normal (no index reaches it: a file holds under 2^32 statements).
    const NONE: u32 = u32::MAX;

    fn new(v: u32, vt: Option<u32>, vn: Option<u32>) -> Self {
        Corner {
            v,
            t: vt.unwrap_or(Self::NONE),
            n: vn.unwrap_or(Self::NONE),
        }
    }

    fn vt(&self) -> Option<u32> {
        (self.t != Self::NONE).then_some(self.t)
    }

    fn vn(&self) -> Option<u32> {
        (self.n != Self::NONE).then_some(self.n)
    }
}

/// Where a parser's warnings go: straight into [`Warnings`] (the single-threaded parser)
/// or into a chunk's record (the chunked one).
trait Sink {
    fn warn(&mut self, kind: WarningKind, line: usize, detail: &dyn Fn() -> String);
}

/// A [`Sink`] that adds to `warnings` for `label`.
struct Direct<'a> {
    label: &'a Path,
    warnings: &'a mut Warnings,
}

impl Sink for Direct<'_> {
    fn warn(&mut self, kind: WarningKind, line: usize, detail: &dyn Fn() -> String) {
        self.warnings.add(self.label, kind, Some(line), detail);
    }
}

/// One `v`, `v/vt`, `v//vn` or `v/vt/vn` reference of a face, resolved against `counts`
/// (the `v`, `vt` and `vn` defined before its line).
fn corner(
    r: &str,
    counts: [usize; 3],
) -> std::result::Result<Corner, std::result::Result<String, String>> {
    let mut parts = r.split('/');
    let fields = [parts.next(), parts.next(), parts.next(), parts.next()];
    let (v, vt, vn) = match fields {
        [Some(v), None, ..] => (v, None, None),
        [Some(v), Some(vt), None, _] if !vt.is_empty() => (v, Some(vt), None),
        [Some(v), Some(vt), Some(vn), None] if !vn.is_empty() => {
            (v, (!vt.is_empty()).then_some(vt), Some(vn))
        }
        _ => {
            return Err(Err(format!(
                "face vertex {r:?} is not v, v/vt, v//vn or v/vt/vn"
            )));
        }
    };
    Ok(Corner::new(
        resolve(v, counts[0], "vertex")?,
        vt.map(|t| resolve(t, counts[1], "texcoord")).transpose()?,
        vn.map(|t| resolve(t, counts[2], "normal")).transpose()?,
    ))
}

/// Reads the references of the face `f rest` on `line` into `out` (cleared first),
/// resolved against `counts`. `Ok(None)`: all read; `Ok(Some(why))`: one references
/// nothing (the face is skipped); `Err(message)`: a reference is malformed (an error).
fn face_corners(
    rest: &str,
    counts: [usize; 3],
    line: usize,
    out: &mut Vec<Corner>,
    sink: &mut dyn Sink,
) -> std::result::Result<Option<String>, String> {
    out.clear();
    let mut skip = None;
    for r in rest.split_whitespace() {
        // `1/` and `1//` (some exporters write them): the vertex alone.
        let bare = r.trim_end_matches('/');
        if bare.len() < r.len() && !bare.is_empty() && !bare.contains('/') {
            sink.warn(WarningKind::EmptyReferenceFields, line, &|| {
                format!("{r:?}")
            });
        }
        let r = if bare.contains('/') || bare.is_empty() {
            r
        } else {
            bare
        };
        match corner(r, counts) {
            Ok(c) => out.push(c),
            Err(Err(message)) => return Err(message),
            Err(Ok(why)) => {
                skip.get_or_insert(why);
            }
        }
    }
    Ok(skip)
}

/// Drops every corner whose vertex an earlier corner of the face already uses; the first
/// such vertex (0-based), if any.
fn drop_repeated(corners: &mut Vec<Corner>) -> Option<u32> {
    let n = corners.len();
    let repeated = if n <= 16 {
        (1..n).any(|i| corners[..i].iter().any(|c| c.v == corners[i].v))
    } else {
        let mut seen: Vec<u32> = corners.iter().map(|c| c.v).collect();
        seen.sort_unstable();
        seen.windows(2).any(|w| w[0] == w[1])
    };
    if !repeated {
        return None;
    }
    let mut seen = rustc_hash::FxHashSet::default();
    let mut first = None;
    corners.retain(|c| {
        let fresh = seen.insert(c.v);
        if !fresh {
            first.get_or_insert(c.v);
        }
        fresh
    });
    first
}

/// Checks a face's corners (read by [`face_corners`], `skip` its verdict): `Err(why)` when
/// the face is skipped, else repeated corners are dropped ([`drop_repeated`]) and warned
/// about.
fn check_face(
    corners: &mut Vec<Corner>,
    skip: Option<String>,
    line: usize,
    sink: &mut dyn Sink,
) -> std::result::Result<(), String> {
    if let Some(why) = skip {
        return Err(why);
    }
    if corners.len() < 3 {
        return Err(format!(
            "a face needs at least 3 vertices ({} given)",
            corners.len()
        ));
    }
    if let Some(v) = drop_repeated(corners) {
        if corners.len() < 3 {
            return Err(format!(
                "vertex {} is used twice, which leaves fewer than 3 vertices",
                v + 1
            ));
        }
        sink.warn(WarningKind::RepeatedCorner, line, &|| {
            format!("vertex {} is used twice", v + 1)
        });
    }
    Ok(())
}

/// Faces between two `o`/`g`/`usemtl` statements, already triangulated.
struct Group {
    name: String,
    /// The `usemtl` name in force and the line it was on.
    material: Option<(String, usize)>,
    /// Three corners per triangle.
    corners: Vec<Corner>,
}

impl Group {
    fn new(name: String, material: Option<(String, usize)>) -> Self {
        Group {
            name,
            material,
            corners: Vec::new(),
        }
    }
}

/// The groups being built: the current one and those ended with faces.
struct Groups {
    done: Vec<Group>,
    current: Group,
}

impl Groups {
    fn new() -> Self {
        Groups {
            done: Vec::new(),
            current: Group::new("unnamed_object".into(), None),
        }
    }

    /// Ends the current group (kept when it has faces) and starts one.
    fn split(&mut self, name: String, material: Option<(String, usize)>) {
        let ended = std::mem::replace(&mut self.current, Group::new(name, material));
        if !ended.corners.is_empty() {
            self.done.push(ended);
        }
    }

    /// `o name` / `g name`: a group of that name with the material in force.
    fn object(&mut self, rest: &str) {
        let name = if rest.is_empty() {
            "unnamed_object"
        } else {
            rest
        };
        self.split(name.to_owned(), self.current.material.clone());
    }

    /// `usemtl rest` on `line`: a group of the same name with that material.
    fn use_material(&mut self, rest: &str, line: usize) {
        let material = (!rest.is_empty()).then(|| (rest.to_owned(), line));
        self.split(self.current.name.clone(), material);
    }

    fn finish(mut self) -> Vec<Group> {
        self.split(String::new(), None);
        self.done
    }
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

/// What a parser read, before the parts are built: every vertex attribute, the groups of
/// triangles, the warnings so far.
struct Parsed<'a> {
    label: &'a Path,
    warnings: Warnings,
    origin: Option<DVec3>,
    positions: Vec<Vec3>,
    /// One per position when any `v` has a colour (`None` where one has not), else empty.
    colors: Vec<Option<Vec3>>,
    texcoords: Vec<Vec2>,
    normals: Vec<Vec3>,
    groups: Vec<Group>,
    triangles: usize,
    max_triangles: usize,
    /// `l`, `p` and free-form statements: geometry that is not drawn.
    not_drawn: usize,
    /// The `p` statements among them (a file with no faces draws its vertices as points).
    point_statements: usize,
    libraries: mtl::Libraries,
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

impl Parsed<'_> {
    /// Builds the parts, resolving each `usemtl` against every library the file named.
    fn finish(mut self) -> Result<MeshFile> {
        if self.triangles > self.max_triangles {
            return Err(over_budget(
                self.label,
                format_args!("{} triangles", self.triangles),
                self.max_triangles,
            ));
        }
        let invalid_faces = self
            .warnings
            .0
            .iter()
            .any(|w| w.kind == WarningKind::InvalidFace);
        if self.groups.is_empty()
            && !self.positions.is_empty()
            && self.not_drawn == self.point_statements
            && !invalid_faces
        {
            return self.point_cloud();
        }
        if self.groups.is_empty() {
            let message = if self.not_drawn > 0 {
                format!(
                    "no triangles: the file has only lines and points or free-form curves and \
                     surfaces ({} statements), which are not drawn",
                    self.not_drawn
                )
            } else if let Some(w) = self
                .warnings
                .0
                .iter()
                .find(|w| w.kind == WarningKind::InvalidFace)
            {
                format!(
                    "no triangles: {} invalid faces skipped (the first at line {}: {})",
                    w.count,
                    w.first_line.unwrap_or(0),
                    w.detail
                )
            } else {
                "no triangles (the file has no faces)".to_owned()
            };
            return Err(file_error(self.label, message));
        }
        let groups = std::mem::take(&mut self.groups);
        let mut first = vec![u32::MAX; self.positions.len()];
        let mut parts = Vec::with_capacity(groups.len());
        for g in groups {
            parts.push(self.part(g, &mut first)?);
        }
        Ok(MeshFile {
            parts,
            warnings: self.warnings,
            view: Default::default(),
        })
    }

    /// A file of vertices and no faces (nor lines or curves; `p` statements at most): a
    /// point cloud of every `v`, with the `vn` of the same number when there are as many
    /// `vn` as `v` (as MeshLab writes a point cloud), else no normals (drawn unlit), and
    /// the vertex colours. Its `p` statements draw nothing more (every vertex is a point
    /// already), so their warnings go.
    fn point_cloud(mut self) -> Result<MeshFile> {
        let n = self.positions.len();
        if n > self.max_triangles {
            return Err(over_budget(
                self.label,
                format_args!("{n} points"),
                self.max_triangles,
            ));
        }
        self.warnings
            .0
            .retain(|w| w.kind != WarningKind::LinesAndPoints);
        let normals = (self.normals.len() == n).then(|| std::mem::take(&mut self.normals));
        let colors = (!self.colors.is_empty()).then(|| {
            if self.colors.iter().any(Option::is_none) {
                let kind = WarningKind::PartialColors;
                self.warnings.add(self.label, kind, None, String::new);
            }
            self.colors.iter().map(|c| c.unwrap_or(Vec3::ONE)).collect()
        });
        let positions = std::mem::take(&mut self.positions);
        let mesh = Mesh::points(positions, normals, None, colors);
        mesh.validate(self.label)?;
        Ok(MeshFile {
            parts: vec![MeshPart {
                name: "points".to_owned(),
                mesh,
                material: None,
                origin: self.origin.unwrap_or(DVec3::ZERO),
            }],
            warnings: self.warnings,
            view: Default::default(),
        })
    }

    /// One group as a mesh: each distinct corner one vertex, in the order first used.
    /// `first` (one entry per position, all `u32::MAX`, and so again on return) holds the
    /// vertex made for the first corner seen with each position, so that a file whose
    /// corners are single-indexed (`f 1/1/1 ...`) needs no hashing at all.
    fn part(&mut self, g: Group, first: &mut [u32]) -> Result<MeshPart> {
        let mut others: rustc_hash::FxHashMap<Corner, u32> = Default::default();
        let mut corners: Vec<Corner> = Vec::new();
        let mut indices = Vec::with_capacity(g.corners.len());
        for c in &g.corners {
            let slot = &mut first[c.v as usize];
            let i = if *slot == u32::MAX {
                *slot = corners.len() as u32;
                corners.push(*c);
                *slot
            } else if corners[*slot as usize] == *c {
                *slot
            } else {
                *others.entry(*c).or_insert_with(|| {
                    corners.push(*c);
                    (corners.len() - 1) as u32
                })
            };
            indices.push(i);
        }
        for c in &corners {
            first[c.v as usize] = u32::MAX;
        }
        let all_vt = corners.iter().all(|c| c.vt().is_some());
        let any_vt = corners.iter().any(|c| c.vt().is_some());
        let all_vn = corners.iter().all(|c| c.vn().is_some());
        let any_vn = corners.iter().any(|c| c.vn().is_some());
        if (any_vt && !all_vt) || (any_vn && !all_vn) {
            let kind = WarningKind::PartialAttributes;
            self.warnings
                .add(self.label, kind, None, || format!("object {:?}", g.name));
        }
        let at = |list: &[Vec2], i: Option<u32>| i.map_or(Vec2::ZERO, |i| list[i as usize]);
        let texcoords = any_vt.then(|| {
            corners
                .iter()
                .map(|c| at(&self.texcoords, c.vt()))
                .collect()
        });
        let mut mesh = Mesh {
            positions: corners
                .iter()
                .map(|c| self.positions[c.v as usize])
                .collect(),
            normals: if all_vn {
                corners
                    .iter()
                    .map(|c| c.vn().map_or(Vec3::ZERO, |i| self.normals[i as usize]))
                    .collect()
            } else {
                Vec::new()
            },
            texcoords,
            colors: self.part_colors(&corners),
            indices,
            topology: super::Topology::Triangles,
        };
        if mesh.normals.is_empty() {
            mesh.compute_smooth_normals();
        }
        mesh.validate(self.label)?;
        let material = match &g.material {
            None => None,
            Some((name, line)) => {
                let found = self.libraries.find(name);
                if found.is_none() {
                    let kind = WarningKind::UnknownMaterial;
                    self.warnings
                        .add(self.label, kind, Some(*line), || format!("{name:?}"));
                }
                found
            }
        };
        Ok(MeshPart {
            name: g.name,
            mesh,
            material,
            origin: self.origin.unwrap_or(DVec3::ZERO),
        })
    }

    /// The part's vertex colours, when any of its vertices has one (white where not).
    fn part_colors(&mut self, corners: &[Corner]) -> Option<Vec<Vec3>> {
        if self.colors.is_empty() {
            return None;
        }
        let colors: Vec<Option<Vec3>> = corners.iter().map(|c| self.colors[c.v as usize]).collect();
        if colors.iter().all(Option::is_none) {
            return None;
        }
        if colors.iter().any(Option::is_none) {
            let kind = WarningKind::PartialColors;
            self.warnings.add(self.label, kind, None, String::new);
        }
        Some(colors.into_iter().map(|c| c.unwrap_or(Vec3::ONE)).collect())
    }
}

/// A texture or library path as written, with Windows separators made `/`.
pub(crate) fn portable_path(raw: &str) -> PathBuf {
    PathBuf::from(raw.replace('\\', "/"))
}
