//! PLY files, ASCII and binary (little and big endian), through `ply-rs-bw`.
//!
//! `ply-rs-bw` (MIT; the maintained fork of `ply-rs`) parses the header and the three
//! encodings into an element type of ours, so only the properties used are kept:
//! `x y z` (float or double: double keeps its precision through the local origin),
//! `nx ny nz`, colours (`red green blue`, as bytes 0..255, shorts or floats 0..1),
//! texcoords (`s t`, `u v`, `texture_u texture_v`) and the face list (`vertex_indices` or
//! `vertex_index`) of any size. Version 3 is used: 4 needs Rust 1.87, this crate's MSRV is
//! 1.85.

use std::path::Path;

use glam::{DVec3, Vec2, Vec3};
use ply_rs_bw::parser::Parser;
use ply_rs_bw::ply::{ElementDef, Encoding, Header, Property, PropertyAccess, PropertyType};

use super::obj::local_origin;
use super::{Mesh, MeshFile, file_error, over_budget, polygon};
use crate::error::Result;
use crate::progress::Progress;
use crate::scene::warnings::{WarningKind, Warnings};

/// Whether `bytes` start with PLY's magic line, in any letter case (`PLY` is read with a
/// warning).
pub(crate) fn is_ply(bytes: &[u8]) -> bool {
    let magic = |m: &[u8]| {
        bytes
            .get(..m.len())
            .is_some_and(|b| b.eq_ignore_ascii_case(m))
    };
    magic(b"ply\n") || magic(b"ply\r\n")
}

/// One element of any kind, with the properties this loader reads.
#[derive(Default)]
struct Element {
    xyz: [Option<f64>; 3],
    normal: [Option<f32>; 3],
    rgb: [Option<f32>; 3],
    uv: [Option<f32>; 2],
    indices: Option<Vec<i64>>,
}

/// A scalar property as f64 (`None` for a list).
fn scalar(p: &Property) -> Option<f64> {
    Some(match *p {
        Property::Char(x) => x.into(),
        Property::UChar(x) => x.into(),
        Property::Short(x) => x.into(),
        Property::UShort(x) => x.into(),
        Property::Int(x) => x.into(),
        Property::UInt(x) => x.into(),
        Property::Float(x) => x.into(),
        Property::Double(x) => x,
        _ => return None,
    })
}

/// A colour channel in 0..1: integers are scaled by their type's maximum.
fn channel(p: &Property) -> Option<f32> {
    Some(match *p {
        Property::UChar(x) => f32::from(x) / 255.0,
        Property::UShort(x) => f32::from(x) / 65535.0,
        Property::Float(x) => x,
        Property::Double(x) => x as f32,
        _ => return None,
    })
}

fn list(p: Property) -> Option<Vec<i64>> {
    Some(match p {
        Property::ListChar(v) => v.into_iter().map(i64::from).collect(),
        Property::ListUChar(v) => v.into_iter().map(i64::from).collect(),
        Property::ListShort(v) => v.into_iter().map(i64::from).collect(),
        Property::ListUShort(v) => v.into_iter().map(i64::from).collect(),
        Property::ListInt(v) => v.into_iter().map(i64::from).collect(),
        Property::ListUInt(v) => v.into_iter().map(i64::from).collect(),
        _ => return None,
    })
}

/// The properties read, by name; every other one is ignored (a warning, from the header).
pub(super) const KNOWN: &[&str] = &[
    "x",
    "y",
    "z",
    "nx",
    "ny",
    "nz",
    "red",
    "green",
    "blue",
    "alpha",
    "s",
    "t",
    "u",
    "v",
    "texture_u",
    "texture_v",
    "vertex_indices",
    "vertex_index",
];

impl PropertyAccess for Element {
    fn new() -> Self {
        Element::default()
    }

    fn set_property(&mut self, name: &str, p: Property) {
        let f = |p: &Property| scalar(p).map(|x| x as f32);
        match name {
            "x" => self.xyz[0] = scalar(&p),
            "y" => self.xyz[1] = scalar(&p),
            "z" => self.xyz[2] = scalar(&p),
            "nx" => self.normal[0] = f(&p),
            "ny" => self.normal[1] = f(&p),
            "nz" => self.normal[2] = f(&p),
            "red" => self.rgb[0] = channel(&p),
            "green" => self.rgb[1] = channel(&p),
            "blue" => self.rgb[2] = channel(&p),
            "s" | "u" | "texture_u" => self.uv[0] = f(&p),
            "t" | "v" | "texture_v" => self.uv[1] = f(&p),
            "vertex_indices" | "vertex_index" => self.indices = list(p),
            _ => {}
        }
    }
}

/// A PLY header, parsed, and where the data after it starts.
pub(crate) struct PlyHeader {
    pub header: Header,
    /// The offset of the first byte after `end_header`'s line.
    pub data_start: usize,
    /// Whether the magic line was not `ply` in lower case (`PLY`).
    pub odd_case: bool,
    /// The header lines (numbered from 1) with no keyword, read as comments.
    pub stray_lines: Vec<usize>,
}

/// Parses the PLY header at the start of `bytes` (a file's first bytes, or all of it).
pub(crate) fn read_header(path: &Path, bytes: &[u8]) -> Result<PlyHeader> {
    let odd_case = bytes.len() >= 3 && &bytes[..3] != b"ply";
    let (stray, added) = stray_lines(bytes);
    let patched;
    let bytes = if (odd_case && is_ply(bytes)) || !stray.is_empty() {
        // `ply-rs-bw` wants `ply`, and a keyword on every line: read the header from a copy
        // with the magic lowered and each stray line made a comment.
        let end = bytes.len().min(HEADER_SEARCH);
        let mut copy = Vec::with_capacity(end + added);
        copy.extend_from_slice(b"ply");
        let mut at = 3;
        for &(start, _) in &stray {
            copy.extend_from_slice(&bytes[at..start]);
            copy.extend_from_slice(b"comment ");
            at = start;
        }
        copy.extend_from_slice(&bytes[at..end]);
        patched = copy;
        &patched[..]
    } else {
        bytes
    };
    let mut reader = bytes;
    let header = Parser::<Element>::new()
        .read_header(&mut reader)
        .map_err(|e| file_error(path, format!("invalid PLY header: {e}")))?;
    Ok(PlyHeader {
        header,
        data_start: bytes.len() - reader.len() - added,
        odd_case,
        stray_lines: stray.iter().map(|&(_, line)| line).collect(),
    })
}

/// The header lines of `bytes` (before `end_header`) that start with no PLY keyword (an
/// exporter's name without `comment`), as (offset, line number), and the bytes making
/// each a comment adds.
fn stray_lines(bytes: &[u8]) -> (Vec<(usize, usize)>, usize) {
    const KEYWORDS: &[&[u8]] = &[
        b"ply",
        b"format",
        b"comment",
        b"obj_info",
        b"element",
        b"property",
        b"end_header",
    ];
    let mut stray = Vec::new();
    if !is_ply(bytes) {
        return (stray, 0);
    }
    let mut at = 0;
    let head = &bytes[..bytes.len().min(HEADER_SEARCH)];
    for (k, line) in head.split(|&b| b == b'\n').enumerate() {
        let start = at;
        at += line.len() + 1;
        let word = line
            .split(|b| b.is_ascii_whitespace())
            .next()
            .unwrap_or_default();
        if word == b"end_header" || at > head.len() {
            break;
        }
        if k > 0 && !word.is_empty() && !KEYWORDS.iter().any(|w| w.eq_ignore_ascii_case(word)) {
            stray.push((start, k + 1));
        }
    }
    let added = stray.len() * b"comment ".len();
    (stray, added)
}

/// How far into a file its PLY header is looked for before the data is read.
pub(crate) const HEADER_SEARCH: usize = 1 << 20;

/// Refuses a file whose header says more faces than `max_triangles` (each valid face gives
/// at least one triangle), before its data is read.
pub(crate) fn check_budget(path: &Path, header: &PlyHeader, max_triangles: usize) -> Result<()> {
    match header.header.elements.get("face") {
        Some(def) if def.count > max_triangles => Err(over_budget(
            path,
            format_args!("{} faces", def.count),
            max_triangles,
        )),
        _ => Ok(()),
    }
}

/// Loads the PLY in `bytes` (read from `path`) as one part named after the file.
///
/// Faces of any size are triangulated as OBJ polygons are (fan or ear clipping), and
/// triangle strips (`element tristrips`) split into triangles with a warning; a face
/// with an index out of range, a repeated index or fewer than 3 corners is skipped with
/// a warning, as are properties and elements this loader does not read. Normals are the
/// file's when every vertex has `nx ny nz`, else smooth; colours and texcoords are kept
/// when every vertex has them. Errors name the file: a malformed header or payload, a
/// vertex without `x y z` or with a non-finite one, no triangles, or more than
/// `max_triangles`. A file with vertices and no face element (or zero faces) is a point
/// cloud of every vertex.
///
/// The common layouts are decoded straight from the bytes ([`super::ply_fast`]); anything
/// that path does not take (odd property types, a malformed payload) is read by
/// `ply-rs-bw`, so that both give the same mesh, warnings and errors.
#[cfg(test)]
pub(crate) fn load_ply(path: &Path, bytes: &[u8], max_triangles: usize) -> Result<MeshFile> {
    let header = read_header(path, bytes)?;
    load_ply_with(path, bytes, &header, max_triangles, &Progress::hidden())
}

/// [`load_ply`] with the header already read (by [`read_header`] from the same bytes).
pub(crate) fn load_ply_with(
    path: &Path,
    bytes: &[u8],
    header: &PlyHeader,
    max_triangles: usize,
    progress: &Progress,
) -> Result<MeshFile> {
    let warnings = header_warnings(path, header);
    check_budget(path, header, max_triangles)?;
    let data = bytes.get(header.data_start..).unwrap_or_default();
    if let Some(file) = super::ply_fast::load(
        path,
        &header.header,
        data,
        max_triangles,
        warnings.clone(),
        progress,
    ) {
        return file;
    }
    load_generic(path, &header.header, data, max_triangles, warnings)
}

/// The warnings the header alone gives: the magic's case, elements and properties not read.
pub(super) fn header_warnings(path: &Path, header: &PlyHeader) -> Warnings {
    let mut warnings = Warnings::default();
    if header.odd_case {
        warnings.add(path, WarningKind::PlyMagicCase, Some(1), String::new);
    }
    for &line in &header.stray_lines {
        warnings.add(
            path,
            WarningKind::PlyHeaderLineWithoutKeyword,
            Some(line),
            String::new,
        );
    }
    for (name, def) in &header.header.elements {
        let used = matches!(name.as_str(), "vertex" | "face" | "tristrips");
        if !used {
            let kind = WarningKind::IgnoredProperty;
            warnings.add(path, kind, None, || format!("element {name}"));
        }
        for p in def.properties.keys() {
            if used && !KNOWN.contains(&p.as_str()) {
                let kind = WarningKind::IgnoredProperty;
                warnings.add(path, kind, None, || format!("{name} property {p}"));
            }
        }
    }
    warnings
}

/// The generic path: every element through `ply-rs-bw`.
pub(crate) fn load_generic(
    path: &Path,
    header: &Header,
    data: &[u8],
    max_triangles: usize,
    warnings: Warnings,
) -> Result<MeshFile> {
    let parser = Parser::<Element>::new();
    let mut reader = data;
    let mut vertices = Vec::new();
    let mut faces = Vec::new();
    let mut strips = Vec::new();
    let mut warnings = warnings;
    // Where a binary file's data ends early: each element's count read and declared.
    let mut truncated: Option<Vec<String>> = None;
    let mut faces_declared = 0;
    for (name, def) in &header.elements {
        if matches!(name.as_str(), "face" | "tristrips") {
            faces_declared += def.count;
        }
        if let Some(counts) = &mut truncated {
            if def.count > 0 {
                counts.push(format!("{name} 0 of {}", def.count));
            }
            continue;
        }
        if def.properties.is_empty() {
            // Rows of nothing: no data to read, and reading a count of them (which the
            // header may put in the billions) would loop that often for nothing.
            if name == "vertex" && def.count > 0 {
                return Err(file_error(
                    path,
                    format!(
                        "invalid PLY: its {} vertices have no properties (no x, y, z)",
                        def.count
                    ),
                ));
            }
            continue;
        }
        let start = reader;
        let elements = match parser.read_payload_for_element(&mut reader, def, header) {
            Ok(elements) => elements,
            Err(_) if header.encoding != Encoding::Ascii => {
                // Binary data ends only by running out: keep the complete elements.
                reader = start;
                let mut one = def.clone();
                one.count = 1;
                let mut read = Vec::new();
                while read.len() < def.count {
                    match parser.read_payload_for_element(&mut reader, &one, header) {
                        Ok(mut e) => read.append(&mut e),
                        Err(_) => break,
                    }
                }
                truncated = Some(vec![format!("{name} {} of {}", read.len(), def.count)]);
                read
            }
            Err(e) => match without_trailing_lists(def) {
                // ASCII rows that stop before their element's trailing lists.
                Some((trimmed, lists)) => {
                    reader = start;
                    let elements = parser
                        .read_payload_for_element(&mut reader, &trimmed, header)
                        .map_err(|_| file_error(path, format!("invalid PLY {name} data: {e}")))?;
                    let kind = WarningKind::PlyRowsWithoutLists;
                    warnings.add(path, kind, None, || format!("{name} rows lack {lists}"));
                    elements
                }
                None => return Err(file_error(path, format!("invalid PLY {name} data: {e}"))),
            },
        };
        match name.as_str() {
            "vertex" => vertices = elements,
            "face" => faces = elements,
            "tristrips" => strips = elements,
            _ => {}
        }
    }
    if let Some(counts) = truncated {
        if faces_declared > 0 && faces.is_empty() && strips.is_empty() {
            return Err(file_error(
                path,
                format!(
                    "invalid PLY: the data ends early ({}), before any face",
                    counts.join(", ")
                ),
            ));
        }
        let kind = WarningKind::PlyTruncated;
        warnings.add(path, kind, None, || counts.join(", "));
    }
    build(path, &vertices, faces, strips, max_triangles, warnings)
}

/// `def` without its trailing list properties, and their names, where it ends in lists
/// after at least one scalar.
fn without_trailing_lists(def: &ElementDef) -> Option<(ElementDef, String)> {
    let mut trimmed = def.clone();
    let mut names = Vec::new();
    while let Some((_, p)) = trimmed.properties.last()
        && matches!(p.data_type, PropertyType::List(..))
    {
        names.push(trimmed.properties.pop().map(|(n, _)| n).unwrap_or_default());
    }
    (!names.is_empty() && !trimmed.properties.is_empty()).then(|| (trimmed, names.join(", ")))
}

/// A vertex element decoded: positions relative to `origin`, and the attributes every
/// vertex has.
pub(super) struct Columns {
    pub positions: Vec<Vec3>,
    pub origin: DVec3,
    pub normals: Option<Vec<Vec3>>,
    pub colors: Option<Vec<Vec3>>,
    pub texcoords: Option<Vec<Vec2>>,
}

/// The part from the vertex and face elements.
fn build(
    path: &Path,
    vertices: &[Element],
    faces: Vec<Element>,
    strips: Vec<Element>,
    max_triangles: usize,
    mut warnings: Warnings,
) -> Result<MeshFile> {
    let mut points = Vec::with_capacity(vertices.len());
    for (k, v) in vertices.iter().enumerate() {
        let [Some(x), Some(y), Some(z)] = v.xyz else {
            return Err(file_error(path, format!("vertex {k} has no x y z")));
        };
        let p = DVec3::new(x, y, z);
        if !p.as_vec3().is_finite() {
            return Err(file_error(
                path,
                format!("vertex {k}: a coordinate is not finite"),
            ));
        }
        points.push(p);
    }
    let origin = points.first().map_or(DVec3::ZERO, |&p| local_origin(p));
    let positions: Vec<Vec3> = points.iter().map(|&p| (p - origin).as_vec3()).collect();
    let all = |f: &dyn Fn(&Element) -> bool| !vertices.is_empty() && vertices.iter().all(f);
    let normals = all(&|v| v.normal.iter().all(Option::is_some)).then(|| {
        vertices
            .iter()
            .map(|v| Vec3::from(v.normal.map(|c| c.unwrap_or(0.0))))
            .collect::<Vec<_>>()
    });
    let colors = all(&|v| v.rgb.iter().all(Option::is_some)).then(|| {
        vertices
            .iter()
            .map(|v| Vec3::from(v.rgb.map(|c| c.unwrap_or(1.0))))
            .collect::<Vec<_>>()
    });
    let texcoords = all(&|v| v.uv.iter().all(Option::is_some)).then(|| {
        vertices
            .iter()
            .map(|v| Vec2::from(v.uv.map(|c| c.unwrap_or(0.0))))
            .collect::<Vec<_>>()
    });
    let columns = Columns {
        positions,
        origin,
        normals,
        colors,
        texcoords,
    };
    let mut sink = Faces::new(path, &columns.positions, max_triangles, 0);
    for face in faces {
        sink.polygon(&face.indices.unwrap_or_default(), &mut warnings)?;
    }
    for (k, strip) in strips.into_iter().enumerate() {
        let kind = WarningKind::TriangleStrips;
        warnings.add(path, kind, None, || format!("tristrips element {k}"));
        sink.strip(k, &strip.indices.unwrap_or_default(), &mut warnings)?;
    }
    let indices = sink.indices;
    finish(path, columns, indices, max_triangles, warnings)
}

/// The faces of a PLY file, triangulated into an index list as they come, with the
/// warnings for those skipped.
pub(super) struct Faces<'a> {
    path: &'a Path,
    positions: &'a [Vec3],
    max_triangles: usize,
    pub indices: Vec<u32>,
    triangles: usize,
    /// The next face's number.
    k: usize,
    pts: Vec<Vec3>,
}

impl<'a> Faces<'a> {
    pub(super) fn new(
        path: &'a Path,
        positions: &'a [Vec3],
        max_triangles: usize,
        capacity: usize,
    ) -> Self {
        Faces {
            path,
            positions,
            max_triangles,
            indices: Vec::with_capacity(capacity),
            triangles: 0,
            k: 0,
            pts: Vec::new(),
        }
    }

    fn refuse(&self) -> crate::error::Error {
        over_budget(
            self.path,
            format_args!("more than {} triangles", self.max_triangles),
            self.max_triangles,
        )
    }

    /// A face of three corners: [`Faces::polygon`] of `[a, b, c]`, without its allocations.
    #[inline]
    pub(super) fn triangle(
        &mut self,
        a: i64,
        b: i64,
        c: i64,
        warnings: &mut Warnings,
    ) -> Result<()> {
        let k = self.k;
        self.k += 1;
        let n = self.positions.len() as i64;
        if let Some(i) = [a, b, c].into_iter().find(|&i| i < 0 || i >= n) {
            warnings.add(self.path, WarningKind::InvalidFace, None, || {
                format!("face {k}: index {i} is out of range ({n} vertices)")
            });
            return Ok(());
        }
        // The smallest index used twice, as sorting the corners finds it.
        let twice = if a == b || a == c {
            Some(a)
        } else {
            (b == c).then_some(b)
        };
        if let Some(v) = twice {
            warnings.add(self.path, WarningKind::InvalidFace, None, || {
                format!("face {k}: vertex {v} is used twice")
            });
            return Ok(());
        }
        self.triangles += 1;
        if self.triangles > self.max_triangles {
            return Err(self.refuse());
        }
        self.indices.extend([a as u32, b as u32, c as u32]);
        Ok(())
    }

    /// A triangle strip (the `k`th row of `element tristrips`), `-1` restarting it: each
    /// run of `n` indices gives the triangles `(i, i+1, i+2)` for `i` in `0..n-2`, every
    /// odd one's first two corners swapped so that all keep the first one's winding. A
    /// triangle using a vertex twice (how strips join, on purpose) is skipped silently; an
    /// index out of range skips its run's triangles that use it, with a warning.
    pub(super) fn strip(
        &mut self,
        k: usize,
        indices: &[i64],
        warnings: &mut Warnings,
    ) -> Result<()> {
        let n = self.positions.len() as i64;
        // `-1` restarts; so does its bit pattern read as an unsigned int.
        for run in indices.split(|&i| i == -1 || i == i64::from(u32::MAX)) {
            for (i, w) in run.windows(3).enumerate() {
                let [a, b, c] = [w[0], w[1], w[2]];
                if let Some(bad) = [a, b, c].into_iter().find(|&i| i < 0 || i >= n) {
                    warnings.add(self.path, WarningKind::InvalidFace, None, || {
                        format!("strip {k}: index {bad} is out of range ({n} vertices)")
                    });
                    continue;
                }
                if a == b || b == c || a == c {
                    continue;
                }
                self.triangles += 1;
                if self.triangles > self.max_triangles {
                    return Err(self.refuse());
                }
                let [a, b] = if i % 2 == 0 { [a, b] } else { [b, a] };
                self.indices.extend([a as u32, b as u32, c as u32]);
            }
        }
        Ok(())
    }

    /// A face of any number of corners: skipped with a warning when it has fewer than 3,
    /// an index out of range or one used twice, else triangulated.
    pub(super) fn polygon(&mut self, corners: &[i64], warnings: &mut Warnings) -> Result<()> {
        if let &[a, b, c] = corners {
            return self.triangle(a, b, c, warnings);
        }
        let k = self.k;
        self.k += 1;
        let n = self.positions.len() as i64;
        let why = if corners.len() < 3 {
            Some(format!("face {k} has {} corners", corners.len()))
        } else if let Some(i) = corners.iter().find(|&&i| i < 0 || i >= n) {
            Some(format!(
                "face {k}: index {i} is out of range ({n} vertices)"
            ))
        } else {
            let mut sorted = corners.to_vec();
            sorted.sort_unstable();
            sorted
                .windows(2)
                .find(|w| w[0] == w[1])
                .map(|w| format!("face {k}: vertex {} is used twice", w[0]))
        };
        if let Some(why) = why {
            warnings.add(self.path, WarningKind::InvalidFace, None, || why);
            return Ok(());
        }
        self.triangles = self.triangles.saturating_add(corners.len() - 2);
        if self.triangles > self.max_triangles {
            return Err(self.refuse());
        }
        self.pts.clear();
        self.pts
            .extend(corners.iter().map(|&i| self.positions[i as usize]));
        let t = polygon::triangulate(&self.pts);
        if t.fan_fallback {
            let kind = WarningKind::LargePolygonFan;
            warnings.add(self.path, kind, None, || format!("face {k}"));
        }
        for tri in t.triangles {
            self.indices.extend(tri.map(|c| corners[c] as u32));
        }
        Ok(())
    }
}

/// A file of vertices and no faces: every vertex a point, with the file's normals,
/// colours and texcoords where every vertex has them (no normals: drawn unlit). Points
/// count against `max_triangles` as triangles do.
fn point_cloud(
    path: &Path,
    columns: Columns,
    max_triangles: usize,
    warnings: Warnings,
) -> Result<MeshFile> {
    let n = columns.positions.len();
    if n > max_triangles {
        return Err(over_budget(path, format_args!("{n} points"), max_triangles));
    }
    let mesh = Mesh::points(
        columns.positions,
        columns.normals,
        columns.texcoords,
        columns.colors,
    );
    mesh.validate(path)?;
    Ok(MeshFile::single(
        path,
        "ply",
        mesh,
        columns.origin,
        warnings,
    ))
}

/// The part from the decoded vertices and the faces' indices (none: a point cloud, when
/// the file has no faces to read).
pub(super) fn finish(
    path: &Path,
    columns: Columns,
    indices: Vec<u32>,
    max_triangles: usize,
    warnings: Warnings,
) -> Result<MeshFile> {
    let faces_read = warnings.0.iter().any(|w| {
        matches!(
            w.kind,
            WarningKind::InvalidFace | WarningKind::TriangleStrips
        )
    });
    if indices.is_empty() && !columns.positions.is_empty() && !faces_read {
        // No face element, or one of zero faces: a point cloud.
        return point_cloud(path, columns, max_triangles, warnings);
    }
    if indices.is_empty() {
        return Err(file_error(
            path,
            "no triangles (no face with 3 or more valid corners)",
        ));
    }
    let mut mesh = Mesh {
        normals: columns.normals.unwrap_or_default(),
        positions: columns.positions,
        texcoords: columns.texcoords,
        colors: columns.colors,
        indices,
        topology: super::Topology::Triangles,
    };
    if mesh.normals.is_empty() {
        mesh.compute_smooth_normals();
    }
    mesh.validate(path)?;
    Ok(MeshFile::single(
        path,
        "ply",
        mesh,
        columns.origin,
        warnings,
    ))
}
