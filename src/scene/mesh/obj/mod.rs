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

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use glam::{DVec3, Vec2, Vec3};

use super::polygon;
use super::{Mesh, MeshFile, file_error, over_budget};
use crate::error::{Error, Result};
use crate::scene::warnings::{WarningKind, Warnings};

mod mtl;
#[cfg(test)]
mod tests;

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
/// Accepted with a warning (see [`WarningKind`]): text in Latin-1/Windows-1252 or UTF-16
/// with a byte order mark; `l` and `p`; faces with an index out of range, a repeated
/// index or fewer than 3 corners (skipped); parts where only some corners have `vt`/`vn`
/// or only some vertices a colour; a missing or unreadable `mtllib`, one after the first
/// face, a `usemtl` naming no known material (the default material); the MTL quirks of
/// [`mtl`].
///
/// Errors are [`Error::Mesh`]
/// naming the file and line: binary data, a malformed or non-finite number, a malformed
/// face reference, no triangles at all (saying so when the file has only lines and
/// points), or more than `max_triangles` triangles.
pub(crate) fn load_obj_bytes(
    path: &Path,
    bytes: Vec<u8>,
    max_triangles: usize,
) -> Result<MeshFile> {
    let mut warnings = Warnings::default();
    let text = super::text::decode(path, bytes, &mut warnings)?;
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    parse(path, &text, max_triangles, Some(dir), warnings)
}

/// Same as [`load_obj`], from OBJ text in memory (e.g. a model embedded with
/// `include_str!`). `label` names it in errors. There is no directory to resolve material
/// libraries against, so a `mtllib` is a missing library (a warning).
pub(crate) fn load_obj_str(label: &str, text: &str, max_triangles: usize) -> Result<MeshFile> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    parse(
        Path::new(label),
        text,
        max_triangles,
        None,
        Warnings::default(),
    )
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

/// Parses whitespace-separated finite `f32`s.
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
    resolved.and_then(|i| u32::try_from(i).ok()).ok_or_else(|| {
        Ok(format!(
            "{what} index {x} is out of range ({count} defined before this line)"
        ))
    })
}

/// One corner of a face: its position, texcoord and normal (0-based).
#[derive(Clone, Copy, PartialEq, Eq, Hash)]
struct Corner {
    v: u32,
    vt: Option<u32>,
    vn: Option<u32>,
}

/// The faces between two `o`/`g`/`usemtl` statements, already triangulated.
struct Group {
    name: String,
    /// The `usemtl` name in force and the line it was on.
    material: Option<(String, usize)>,
    /// Three corners per triangle.
    corners: Vec<Corner>,
}

/// The parser's state as it reads the file.
struct Parser<'a> {
    label: &'a Path,
    mtl_dir: Option<&'a Path>,
    warnings: Warnings,
    origin: Option<DVec3>,
    positions: Vec<Vec3>,
    /// One per position, `None` where the `v` had no colour.
    colors: Vec<Option<Vec3>>,
    any_color: bool,
    texcoords: Vec<Vec2>,
    normals: Vec<Vec3>,
    done: Vec<Group>,
    current: Group,
    triangles: usize,
    max_triangles: usize,
    /// `l`, `p` and free-form statements: geometry that is not drawn.
    not_drawn: usize,
    libraries: mtl::Libraries,
}

fn parse(
    label: &Path,
    text: &str,
    max_triangles: usize,
    mtl_dir: Option<&Path>,
    warnings: Warnings,
) -> Result<MeshFile> {
    let mut p = Parser {
        label,
        mtl_dir,
        warnings,
        origin: None,
        positions: Vec::new(),
        colors: Vec::new(),
        any_color: false,
        texcoords: Vec::new(),
        normals: Vec::new(),
        done: Vec::new(),
        current: Group {
            name: "unnamed_object".into(),
            material: None,
            corners: Vec::new(),
        },
        triangles: 0,
        max_triangles,
        not_drawn: 0,
        libraries: mtl::Libraries::default(),
    };
    for (n, raw) in text.lines().enumerate() {
        p.line(n + 1, raw)?;
    }
    p.finish()
}

impl Parser<'_> {
    fn line(&mut self, line: usize, raw: &str) -> Result<()> {
        let err = |m: String| line_error(self.label, line, m);
        let (kw, rest) = statement(raw);
        match kw {
            "v" => self.vertex(rest).map_err(err),
            "vt" => self.texcoord(rest).map_err(err),
            "vn" => self.normal(rest).map_err(err),
            "f" => self.face(rest, line),
            "o" | "g" => {
                let name = if rest.is_empty() {
                    "unnamed_object"
                } else {
                    rest
                };
                self.split(name.to_owned(), self.current.material.clone());
                Ok(())
            }
            "mtllib" => {
                if self.triangles > 0 {
                    self.warnings.add(
                        self.label,
                        WarningKind::LateMaterialLibrary,
                        Some(line),
                        || rest.to_owned(),
                    );
                }
                self.libraries
                    .load(rest, self.mtl_dir, self.label, line, &mut self.warnings)
            }
            "usemtl" => {
                let material = (!rest.is_empty()).then(|| (rest.to_owned(), line));
                self.split(self.current.name.clone(), material);
                Ok(())
            }
            "l" | "p" => {
                self.not_drawn += 1;
                let kind = WarningKind::LinesAndPoints;
                self.warnings.add(self.label, kind, Some(line), String::new);
                Ok(())
            }
            "vp" | "cstype" | "deg" | "bmat" | "step" | "curv" | "curv2" | "surf" | "parm"
            | "trim" | "hole" | "scrv" | "sp" | "end" | "con" => {
                self.not_drawn += 1;
                let kind = WarningKind::FreeFormGeometry;
                self.warnings
                    .add(self.label, kind, Some(line), || kw.to_owned());
                Ok(())
            }
            // Comments, blank lines, smoothing and merging groups, display attributes:
            // ignored.
            _ => Ok(()),
        }
    }

    /// Ends the current group (kept when it has faces) and starts one.
    fn split(&mut self, name: String, material: Option<(String, usize)>) {
        let next = Group {
            name,
            material,
            corners: Vec::new(),
        };
        let ended = std::mem::replace(&mut self.current, next);
        if !ended.corners.is_empty() {
            self.done.push(ended);
        }
    }

    /// `v x y z [w | r g b]`: divided by `w`, written relative to the local origin.
    fn vertex(&mut self, rest: &str) -> std::result::Result<(), String> {
        let vals = numbers_f64(rest, "vertex coordinate")?;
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
        let o = *self.origin.get_or_insert_with(|| local_origin(p));
        self.positions.push((p - o).as_vec3());
        self.colors.push(color);
        self.any_color |= color.is_some();
        Ok(())
    }

    /// `vt u [v [w]]` (`v` is 0 when absent).
    fn texcoord(&mut self, rest: &str) -> std::result::Result<(), String> {
        let vals = numbers(rest, "texcoord")?;
        if !(1..=3).contains(&vals.len()) {
            return Err(format!(
                "a texcoord needs u [v [w]] ({} numbers given)",
                vals.len()
            ));
        }
        self.texcoords
            .push(Vec2::new(vals[0], vals.get(1).copied().unwrap_or(0.0)));
        Ok(())
    }

    /// `vn x y z`.
    fn normal(&mut self, rest: &str) -> std::result::Result<(), String> {
        let vals = numbers(rest, "normal component")?;
        let [x, y, z] = vals[..] else {
            return Err(format!(
                "a normal needs x y z ({} numbers given)",
                vals.len()
            ));
        };
        self.normals.push(Vec3::new(x, y, z));
        Ok(())
    }

    /// `f` with its corner references: triangulated into the current group, or skipped
    /// with a warning when it references nothing, repeats a vertex or has under 3 corners.
    fn face(&mut self, rest: &str, line: usize) -> Result<()> {
        let mut corners = Vec::new();
        let mut skip = None;
        for r in rest.split_whitespace() {
            // `1/` and `1//` (some exporters write them): the vertex alone.
            let bare = r.trim_end_matches('/');
            if bare.len() < r.len() && !bare.is_empty() && !bare.contains('/') {
                let kind = WarningKind::EmptyReferenceFields;
                self.warnings
                    .add(self.label, kind, Some(line), || format!("{r:?}"));
            }
            let r = if bare.contains('/') || bare.is_empty() {
                r
            } else {
                bare
            };
            match self.corner(r) {
                Ok(c) => corners.push(c),
                Err(Err(message)) => return Err(line_error(self.label, line, message)),
                Err(Ok(why)) => {
                    skip.get_or_insert(why);
                }
            }
        }
        if skip.is_none() && corners.len() < 3 {
            skip = Some(format!(
                "a face needs at least 3 vertices ({} given)",
                corners.len()
            ));
        }
        if skip.is_none() {
            let mut seen: Vec<u32> = corners.iter().map(|c| c.v).collect();
            seen.sort_unstable();
            if let Some(w) = seen.windows(2).find(|w| w[0] == w[1]) {
                skip = Some(format!("vertex {} is used twice", w[0] + 1));
            }
        }
        if let Some(why) = skip {
            let kind = WarningKind::InvalidFace;
            self.warnings.add(self.label, kind, Some(line), || why);
            return Ok(());
        }
        self.triangles = self.triangles.saturating_add(corners.len() - 2);
        if self.triangles > self.max_triangles {
            // Over the budget: only counted from here on, for the message.
            return Ok(());
        }
        let points: Vec<Vec3> = corners
            .iter()
            .map(|c| self.positions[c.v as usize])
            .collect();
        let t = polygon::triangulate(&points);
        if t.fan_fallback {
            let kind = WarningKind::LargePolygonFan;
            self.warnings.add(self.label, kind, Some(line), || {
                format!("{} corners", corners.len())
            });
        }
        for tri in t.triangles {
            self.current.corners.extend(tri.map(|k| corners[k]));
        }
        Ok(())
    }

    /// One `v`, `v/vt`, `v//vn` or `v/vt/vn` reference of a face, resolved.
    fn corner(&self, r: &str) -> std::result::Result<Corner, std::result::Result<String, String>> {
        let parts: Vec<&str> = r.split('/').collect();
        let (v, vt, vn) = match parts[..] {
            [v] => (v, None, None),
            [v, vt] if !vt.is_empty() => (v, Some(vt), None),
            [v, vt, vn] if !vn.is_empty() => (v, (!vt.is_empty()).then_some(vt), Some(vn)),
            _ => {
                return Err(Err(format!(
                    "face vertex {r:?} is not v, v/vt, v//vn or v/vt/vn"
                )));
            }
        };
        Ok(Corner {
            v: resolve(v, self.positions.len(), "vertex")?,
            vt: vt
                .map(|t| resolve(t, self.texcoords.len(), "texcoord"))
                .transpose()?,
            vn: vn
                .map(|t| resolve(t, self.normals.len(), "normal"))
                .transpose()?,
        })
    }

    /// Builds the parts, resolving each `usemtl` against every library the file named.
    fn finish(mut self) -> Result<MeshFile> {
        let last = std::mem::replace(
            &mut self.current,
            Group {
                name: String::new(),
                material: None,
                corners: Vec::new(),
            },
        );
        if !last.corners.is_empty() {
            self.done.push(last);
        }
        if self.triangles > self.max_triangles {
            return Err(over_budget(
                self.label,
                format_args!("{} triangles", self.triangles),
                self.max_triangles,
            ));
        }
        if self.done.is_empty() {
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
        let groups = std::mem::take(&mut self.done);
        let mut parts = Vec::with_capacity(groups.len());
        for g in groups {
            parts.push(self.part(g)?);
        }
        Ok(MeshFile {
            parts,
            warnings: self.warnings,
        })
    }

    /// One group as a mesh: each distinct corner one vertex, in the order first used.
    fn part(&mut self, g: Group) -> Result<MeshPart> {
        let mut index: HashMap<Corner, u32> = HashMap::new();
        let mut corners: Vec<Corner> = Vec::new();
        let mut indices = Vec::with_capacity(g.corners.len());
        for c in &g.corners {
            let i = *index.entry(*c).or_insert_with(|| {
                corners.push(*c);
                (corners.len() - 1) as u32
            });
            indices.push(i);
        }
        let all_vt = corners.iter().all(|c| c.vt.is_some());
        let any_vt = corners.iter().any(|c| c.vt.is_some());
        let all_vn = corners.iter().all(|c| c.vn.is_some());
        let any_vn = corners.iter().any(|c| c.vn.is_some());
        if (any_vt && !all_vt) || (any_vn && !all_vn) {
            let kind = WarningKind::PartialAttributes;
            self.warnings
                .add(self.label, kind, None, || format!("object {:?}", g.name));
        }
        let at = |list: &[Vec2], i: Option<u32>| i.map_or(Vec2::ZERO, |i| list[i as usize]);
        let texcoords = any_vt.then(|| corners.iter().map(|c| at(&self.texcoords, c.vt)).collect());
        let mut mesh = Mesh {
            positions: corners
                .iter()
                .map(|c| self.positions[c.v as usize])
                .collect(),
            normals: if all_vn {
                corners
                    .iter()
                    .map(|c| c.vn.map_or(Vec3::ZERO, |i| self.normals[i as usize]))
                    .collect()
            } else {
                Vec::new()
            },
            texcoords,
            colors: self.part_colors(&corners),
            indices,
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
        if !self.any_color {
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
