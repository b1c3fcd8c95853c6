//! The chunked OBJ parser: the text is cut at line boundaries into chunks that are parsed
//! on all cores, then what depends on order is put together on one thread. Its result
//! (parts, warnings with their counts and first lines, errors) is the single-threaded
//! parser's ([`super::parse`]), which the tests check with chunks as small as one line.
//!
//! 1. A census of each chunk (in parallel): its lines and its `v`/`vt`/`vn` statements.
//!    Prefix sums give every chunk the counts defined before it, so that its faces'
//!    references (1-based or negative) resolve to global indices where they are read; the
//!    file's first `v` gives the local origin.
//! 2. Each chunk is parsed (in parallel) into its own attribute lists, triangles (polygons
//!    of more than 3 corners get their slots, filled once every position is known), and
//!    an ordered record of what needs the whole file: `o`/`g`/`usemtl`/`mtllib`, and the
//!    first warning of each kind (later ones are only counted).
//! 3. The attribute lists are joined, the polygons triangulated (in parallel), and the
//!    records replayed in file order: groups, material libraries, warnings.
//!
//! The common statements (`v`, `vt`, `vn`, `f` with plain numbers and references) are read
//! from the bytes with no allocation ([`super::lex`]); every other line, and any of those
//! that is not plain, is re-read by the single-threaded parser's own `str` functions, which
//! word the warnings and errors.
//!
//! The parts: [`lines`] cuts a chunk into lines, classifies them and takes the census of
//! step 1; [`chunk`] parses one chunk (step 2); this file cuts the text, runs the steps
//! and puts the chunks together (step 3).

mod chunk;
mod lines;

use std::ops::Range;
use std::path::Path;
use std::sync::atomic::AtomicUsize;

use glam::DVec3;
use rayon::prelude::*;

use self::chunk::{Chunk, ChunkParser, Event};
use self::lines::{Census, first_origin};
use super::{Groups, Parsed, line_error, mtl};
use crate::error::Result;
use crate::progress::Progress;
use crate::scene::mesh::MeshFile;
use crate::scene::warnings::{WarningKind, Warnings};

/// What the chunked parse needs besides the text.
pub(super) struct Options<'a> {
    pub label: &'a Path,
    pub max_triangles: usize,
    pub mtl_dir: Option<&'a Path>,
    /// About how many bytes a chunk has (a chunk ends at the first line end after that).
    pub chunk_bytes: usize,
    pub progress: &'a Progress,
}

/// Parses OBJ `text` (valid UTF-8) in chunks on all cores; `warnings` are those of
/// decoding it.
pub(super) fn parse(text: &[u8], opt: &Options<'_>, warnings: Warnings) -> Result<MeshFile> {
    let ranges = chunk_ranges(text, opt.chunk_bytes);
    let census: Vec<Census> = ranges
        .par_iter()
        .map(|r| Census::of(&text[r.clone()]))
        .collect();
    // Lines and attribute counts before each chunk; the local origin.
    let mut bases = Vec::with_capacity(census.len());
    let (mut line, mut counts) = (1usize, [0usize; 3]);
    let mut origin = None;
    for (c, r) in census.iter().zip(&ranges) {
        bases.push((line, counts));
        if origin.is_none()
            && let Some(at) = c.first_v
        {
            origin = Some(first_origin(&text[r.start + at..r.end]));
        }
        line += c.lines;
        for (n, c) in counts.iter_mut().zip(c.counts) {
            *n += c;
        }
    }
    let origin_or_zero = origin.unwrap_or(DVec3::ZERO);
    let budget = AtomicUsize::new(0);
    let mut chunks: Vec<Chunk> = ranges
        .par_iter()
        .zip(&bases)
        .zip(&census)
        .map(|((r, &(line, base)), census)| {
            let mut p = ChunkParser {
                label: opt.label,
                base,
                origin: origin_or_zero,
                budget: &budget,
                max_triangles: opt.max_triangles,
                pending: 0,
                over: false,
                out: Chunk {
                    positions: Vec::with_capacity(census.counts[0]),
                    texcoords: Vec::with_capacity(census.counts[1]),
                    normals: Vec::with_capacity(census.counts[2]),
                    corners: Vec::with_capacity(3 * census.faces),
                    ..Chunk::default()
                },
                seen: Vec::new(),
                scratch: Vec::new(),
            };
            p.run(&text[r.clone()], line, census.ascii);
            opt.progress.add(r.len() as u64);
            p.finish()
        })
        .collect();

    let mut libraries = mtl::Libraries::default();
    let mut warnings = warnings;
    if let Some(bad) = chunks.iter().position(|c| c.error.is_some()) {
        // The first error in the file: after the libraries that lines before it name.
        for c in &chunks[..=bad] {
            for e in &c.events {
                if let Event::MtlLib { rest, line, .. } = e {
                    libraries.load(rest, opt.mtl_dir, opt.label, *line, &mut warnings)?;
                }
            }
        }
        return Err(chunks[bad]
            .error
            .take()
            .unwrap_or_else(|| line_error(opt.label, 0, "unreachable: a chunk error vanished")));
    }

    // Join the attribute lists.
    let total = |f: fn(&Chunk) -> usize| chunks.iter().map(f).sum::<usize>();
    let mut positions = Vec::with_capacity(total(|c| c.positions.len()));
    let mut texcoords = Vec::with_capacity(total(|c| c.texcoords.len()));
    let mut normals = Vec::with_capacity(total(|c| c.normals.len()));
    let any_color = chunks.iter().any(|c| !c.colors.is_empty());
    let mut colors = Vec::new();
    for c in &mut chunks {
        if any_color {
            let at = positions.len();
            colors.resize(at + c.positions.len(), None);
            for &(i, color) in &c.colors {
                colors[at + i as usize] = Some(color);
            }
        }
        positions.append(&mut c.positions);
        texcoords.append(&mut c.texcoords);
        normals.append(&mut c.normals);
    }

    // Triangulate the polygons, now that every position is known.
    chunks
        .par_iter_mut()
        .for_each(|c| c.triangulate(&positions));

    // Replay the records in file order.
    let mut groups = Groups::new();
    let mut triangles = 0usize;
    let mut not_drawn = 0usize;
    let mut point_statements = 0usize;
    for ci in 0..chunks.len() {
        let mut corners = std::mem::take(&mut chunks[ci].corners);
        let c = &chunks[ci];
        let len = corners.len();
        let mut taken = 0;
        // Gives the chunk's corners up to `to` to the current group: the whole chunk's
        // list moves when it starts a group; a group that starts gets room for the
        // corners the next chunks give it.
        let mut give = |groups: &mut Groups, to: usize| {
            if to == taken {
                return;
            }
            let group = &mut groups.current.corners;
            if group.is_empty() {
                let ahead = if to == len {
                    run_on(&chunks[ci + 1..])
                } else {
                    0
                };
                if taken == 0 && to == len {
                    *group = std::mem::take(&mut corners);
                } else {
                    group.reserve_exact(to - taken + ahead);
                    group.extend_from_slice(&corners[taken..to]);
                }
                group.reserve_exact(ahead);
            } else {
                group.extend_from_slice(&corners[taken..to]);
            }
            taken = to;
        };
        for e in &c.events {
            match e {
                Event::Warn(kind, line, detail) => {
                    warnings.add(opt.label, *kind, Some(*line), || detail.clone());
                }
                Event::Object { at, rest } => {
                    give(&mut groups, *at);
                    groups.object(rest);
                }
                Event::UseMtl { at, rest, line } => {
                    give(&mut groups, *at);
                    groups.use_material(rest, *line);
                }
                Event::MtlLib {
                    rest,
                    line,
                    triangles: before,
                } => {
                    if triangles.saturating_add(*before) > 0 {
                        let kind = WarningKind::LateMaterialLibrary;
                        warnings.add(opt.label, kind, Some(*line), || rest.clone());
                    }
                    libraries.load(rest, opt.mtl_dir, opt.label, *line, &mut warnings)?;
                }
                Event::BigPolygon { poly, line, n } => {
                    if c.polygons[*poly].fan {
                        let kind = WarningKind::LargePolygonFan;
                        warnings.add(opt.label, kind, Some(*line), || format!("{n} corners"));
                    }
                }
            }
        }
        give(&mut groups, len);
        for &(kind, extra) in &c.extra {
            if extra > 0
                && let Some(w) = warnings
                    .0
                    .iter_mut()
                    .find(|w| w.kind == kind && w.file == opt.label)
            {
                w.count += extra;
            }
        }
        triangles = triangles.saturating_add(c.triangles);
        not_drawn += c.not_drawn;
        point_statements += c.point_statements;
    }
    Parsed {
        label: opt.label,
        warnings,
        origin: origin.filter(|_| !positions.is_empty()),
        positions,
        colors,
        texcoords,
        normals,
        groups: groups.finish(),
        triangles,
        max_triangles: opt.max_triangles,
        not_drawn,
        point_statements,
        libraries,
    }
    .finish()
}

/// The corners that `chunks` add to a group that runs on into them: up to their first
/// `o`/`g`/`usemtl`.
fn run_on(chunks: &[Chunk]) -> usize {
    let mut n = 0;
    for c in chunks {
        let split = c.events.iter().find_map(|e| match e {
            Event::Object { at, .. } | Event::UseMtl { at, .. } => Some(*at),
            _ => None,
        });
        match split {
            Some(at) => return n + at,
            None => n += c.corners.len(),
        }
    }
    n
}

/// `text` cut into chunks of about `chunk_bytes`, each ending just after a line end (the
/// last one at the end of the text).
fn chunk_ranges(text: &[u8], chunk_bytes: usize) -> Vec<Range<usize>> {
    let mut out = Vec::new();
    let mut start = 0;
    while start < text.len() {
        let from = start.saturating_add(chunk_bytes.max(1) - 1);
        let end = if from >= text.len() {
            text.len()
        } else {
            memchr::memchr(b'\n', &text[from..]).map_or(text.len(), |i| from + i + 1)
        };
        out.push(start..end);
        start = end;
    }
    out
}
