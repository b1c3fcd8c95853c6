//! PLY files, ASCII and binary (little and big endian), through `ply-rs-bw`.
//!
//! `ply-rs-bw` (MIT; the maintained fork of `ply-rs`) parses the header and the three
//! encodings into an element type of ours, so only the properties used are kept:
//! `x y z` (float or double: double keeps its precision through the local origin),
//! `nx ny nz`, colours (`red green blue`, as bytes 0..255, shorts or floats 0..1),
//! texcoords (`s t`, `u v`, `texture_u texture_v`) and the face list (`vertex_indices` or
//! `vertex_index`) of any size. Version 3 is used: 4 needs Rust 1.87, this crate's MSRV is
//! 1.85.
//!
//! The parts: [`generic`] reads every element through `ply-rs-bw`, [`part`] triangulates
//! the faces and makes the part (shared with the fast path, [`super::ply_fast`]); this file
//! reads the header, warns about what it names and is not read, and picks the path.

mod generic;
mod part;

use std::path::Path;

use ply_rs_bw::parser::Parser;
use ply_rs_bw::ply::Header;

use self::generic::Element;
use super::{MeshFile, file_error, over_budget};
use crate::error::Result;
use crate::progress::Progress;
use crate::scene::warnings::{WarningKind, Warnings};

pub(crate) use self::generic::load_generic;
pub(super) use self::part::{Columns, Faces, finish};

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

/// `load_ply` with the header already read (by [`read_header`] from the same bytes).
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
