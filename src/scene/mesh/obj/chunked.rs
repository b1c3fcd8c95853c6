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

use std::ops::Range;
use std::path::Path;
use std::sync::atomic::{AtomicUsize, Ordering};

use glam::{DVec3, Vec2, Vec3};
use rayon::prelude::*;

use super::{
    Attribute, Corner, Groups, Parsed, Sink, Value, attribute, check_face, face_corners,
    is_free_form, lex, line_error, local_origin, mtl, statement, vertex_values,
};
use super::{normal_values, polygon, texcoord_values};
use crate::error::{Error, Result};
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

/// The lines of a chunk (a line ends at `\n`; `str::lines`' `\r\n` leaves a `\r`, which
/// is whitespace), each with the offset it starts at.
fn lines(chunk: &[u8]) -> impl Iterator<Item = (usize, &[u8])> {
    let mut start = 0;
    std::iter::from_fn(move || {
        if start >= chunk.len() {
            return None;
        }
        let end = memchr::memchr(b'\n', &chunk[start..]).map_or(chunk.len(), |i| start + i);
        let line = (start, &chunk[start..end]);
        start = end + 1;
        Some(line)
    })
}

/// A statement the fast path reads.
#[derive(Clone, Copy, PartialEq)]
enum Kind {
    Position,
    Texcoord,
    Normal,
    Face,
}

/// How a line is read.
enum Line<'a> {
    /// Blank or a comment.
    Skip,
    /// A `v`, `vt`, `vn` or `f` whose text (before any `#`) is ASCII, with what follows
    /// its keyword.
    Fast(Kind, &'a [u8]),
    /// Anything else: read by [`statement`].
    Slow,
}

/// How `line` is read; `ascii` says the whole chunk is ASCII.
fn classify(line: &[u8], ascii: bool) -> Line<'_> {
    let s = lex::skip_space(line);
    let (kind, n) = match s {
        [] | [b'#', ..] => return Line::Skip,
        [b'v', b't', ..] => (Kind::Texcoord, 2),
        [b'v', b'n', ..] => (Kind::Normal, 2),
        [b'v', ..] => (Kind::Position, 1),
        [b'f', ..] => (Kind::Face, 1),
        _ => return Line::Slow,
    };
    if !lex::ends_token(&s[n..]) {
        return Line::Slow;
    }
    if !ascii {
        let body = &s[..memchr::memchr(b'#', s).unwrap_or(s.len())];
        if !body.is_ascii() {
            return Line::Slow;
        }
    }
    Line::Fast(kind, &s[n..])
}

/// `line` as text (it is: the whole text is UTF-8 and lines end at an ASCII byte).
fn as_str(line: &[u8]) -> &str {
    std::str::from_utf8(line).unwrap_or_default()
}

/// A chunk's lines and `v`/`vt`/`vn` statements.
struct Census {
    /// Whether the chunk is ASCII (the fast path needs to know it of each line).
    ascii: bool,
    lines: usize,
    counts: [usize; 3],
    /// `f` lines read by the fast path (for room: 3 corners each).
    faces: usize,
    /// Where the chunk's first `v` line starts.
    first_v: Option<usize>,
}

impl Census {
    fn of(chunk: &[u8]) -> Self {
        let ascii = chunk.is_ascii();
        let mut c = Census {
            ascii,
            lines: 0,
            counts: [0; 3],
            faces: 0,
            first_v: None,
        };
        for (at, line) in lines(chunk) {
            c.lines += 1;
            let k = match classify(line, ascii) {
                Line::Skip => continue,
                Line::Fast(Kind::Face, _) => {
                    c.faces += 1;
                    continue;
                }
                Line::Fast(Kind::Position, _) => 0,
                Line::Fast(Kind::Texcoord, _) => 1,
                Line::Fast(Kind::Normal, _) => 2,
                Line::Slow => match statement(as_str(line)).0 {
                    "v" => 0,
                    "vt" => 1,
                    "vn" => 2,
                    _ => continue,
                },
            };
            c.counts[k] += 1;
            if k == 0 && c.first_v.is_none() {
                c.first_v = Some(at);
            }
        }
        c
    }
}

/// The local origin the first `v` line of the file (at the start of `from`) gives; zero
/// when it cannot be read (the parse then fails at that line anyway).
fn first_origin(from: &[u8]) -> DVec3 {
    let line = lines(from).next().map_or(&[][..], |(_, l)| l);
    let (_, rest) = statement(as_str(line));
    match attribute(Attribute::Position, rest, &mut None) {
        Ok(Value::Position(p, _)) => local_origin(p),
        _ => DVec3::ZERO,
    }
}

/// A polygon of more than 3 corners: its corners wait at `at` in [`Chunk::corners`],
/// in slots for its `n - 2` triangles.
struct Polygon {
    at: usize,
    n: usize,
    /// Triangulated as a fan although not convex (see [`polygon::Triangulation`]).
    fan: bool,
}

/// What needs the whole file, in a chunk's order.
enum Event {
    /// The chunk's first warning of its kind (the others are counted in [`Chunk::extra`]).
    Warn(WarningKind, usize, String),
    /// `o`/`g` before the chunk's corner `at`.
    Object { at: usize, rest: String },
    /// `usemtl` before the chunk's corner `at`.
    UseMtl {
        at: usize,
        rest: String,
        line: usize,
    },
    /// `mtllib`, after `triangles` of the chunk's triangles.
    MtlLib {
        rest: String,
        line: usize,
        triangles: usize,
    },
    /// A polygon over [`polygon::EAR_CLIP_LIMIT`] corners, which may need a fan.
    BigPolygon { poly: usize, line: usize, n: usize },
}

/// One chunk, parsed.
#[derive(Default)]
struct Chunk {
    positions: Vec<Vec3>,
    /// The colours of the chunk's vertices that have one (by index in the chunk).
    colors: Vec<(u32, Vec3)>,
    texcoords: Vec<Vec2>,
    normals: Vec<Vec3>,
    /// Three per triangle (global indices).
    corners: Vec<Corner>,
    polygons: Vec<Polygon>,
    events: Vec<Event>,
    /// How many more times than once each warning kind of the chunk happened.
    extra: Vec<(WarningKind, usize)>,
    triangles: usize,
    not_drawn: usize,
    /// `p` statements (among `not_drawn`).
    point_statements: usize,
    /// The first error: the chunk was read up to its line.
    error: Option<Error>,
}

impl Chunk {
    /// Fills the polygons' slots with their triangles.
    fn triangulate(&mut self, positions: &[Vec3]) {
        let mut corners = Vec::new();
        let mut points = Vec::new();
        for p in &mut self.polygons {
            corners.clear();
            corners.extend_from_slice(&self.corners[p.at..p.at + p.n]);
            points.clear();
            points.extend(corners.iter().map(|c: &Corner| positions[c.v as usize]));
            let t = polygon::triangulate(&points);
            p.fan = t.fan_fallback;
            let slots = &mut self.corners[p.at..p.at + 3 * (p.n - 2)];
            for (slot, tri) in slots.chunks_exact_mut(3).zip(&t.triangles) {
                for k in 0..3 {
                    slot[k] = corners[tri[k]];
                }
            }
        }
    }
}

/// The chunk parser's state.
struct ChunkParser<'a> {
    label: &'a Path,
    /// The `v`, `vt`, `vn` defined before the chunk.
    base: [usize; 3],
    origin: DVec3,
    /// Triangles counted by all chunks so far (updated now and then).
    budget: &'a AtomicUsize,
    max_triangles: usize,
    /// Triangles not yet added to `budget`.
    pending: usize,
    /// The file is over the triangle budget: faces are only counted.
    over: bool,
    out: Chunk,
    /// The warning kinds seen, with how many times after the first.
    seen: Vec<(WarningKind, usize)>,
    scratch: Vec<Corner>,
}

/// The [`Sink`] of a chunk: the first warning of each kind is an event.
struct Record<'a> {
    events: &'a mut Vec<Event>,
    seen: &'a mut Vec<(WarningKind, usize)>,
}

impl Sink for Record<'_> {
    fn warn(&mut self, kind: WarningKind, line: usize, detail: &dyn Fn() -> String) {
        match self.seen.iter_mut().find(|(k, _)| *k == kind) {
            Some((_, extra)) => *extra += 1,
            None => {
                self.seen.push((kind, 0));
                self.events.push(Event::Warn(kind, line, detail()));
            }
        }
    }
}

impl ChunkParser<'_> {
    fn record(&mut self) -> Record<'_> {
        Record {
            events: &mut self.out.events,
            seen: &mut self.seen,
        }
    }

    /// The `v`, `vt`, `vn` defined before the current line.
    fn counts(&self) -> [usize; 3] {
        [
            self.base[0] + self.out.positions.len(),
            self.base[1] + self.out.texcoords.len(),
            self.base[2] + self.out.normals.len(),
        ]
    }

    /// Parses `chunk`, whose first line is `first_line`; `ascii` says the chunk is ASCII
    /// (its [`Census`] found out: the text is not scanned again for it).
    fn run(&mut self, chunk: &[u8], first_line: usize, ascii: bool) {
        for (n, (_, raw)) in lines(chunk).enumerate() {
            let line = first_line + n;
            let done = match classify(raw, ascii) {
                Line::Skip => Ok(()),
                Line::Fast(kind, rest) => match self.fast(kind, rest) {
                    Some(r) => r,
                    None => self.slow(raw, line),
                },
                Line::Slow => self.slow(raw, line),
            };
            if let Err(m) = done {
                self.out.error = Some(line_error(self.label, line, m));
                return;
            }
        }
    }

    fn finish(mut self) -> Chunk {
        self.flush_budget();
        self.out.extra = std::mem::take(&mut self.seen);
        self.out
    }

    fn flush_budget(&mut self) {
        let all = self.budget.fetch_add(self.pending, Ordering::Relaxed) + self.pending;
        self.pending = 0;
        self.over |= all > self.max_triangles;
    }

    /// A plain `v`/`vt`/`vn`/`f` read from the bytes; `None` when it is not plain (the
    /// slow path then reads it).
    fn fast(&mut self, kind: Kind, rest: &[u8]) -> Option<std::result::Result<(), String>> {
        match kind {
            Kind::Position => {
                let mut vals = [0f64; 6];
                let k = lex::floats(rest, &mut vals)?;
                Some(vertex_values(&vals[..k]).map(|(p, color)| self.position(p, color)))
            }
            Kind::Texcoord => {
                let mut vals = [0f32; 3];
                let k = lex::floats(rest, &mut vals)?;
                Some(texcoord_values(&vals[..k]).map(|t| self.out.texcoords.push(t)))
            }
            Kind::Normal => {
                let mut vals = [0f32; 3];
                let k = lex::floats(rest, &mut vals)?;
                Some(normal_values(&vals[..k]).map(|n| self.out.normals.push(n)))
            }
            Kind::Face => {
                let counts = self.counts();
                self.scratch.clear();
                let mut s = rest;
                loop {
                    s = lex::skip_space(s);
                    if s.first().is_none_or(|&b| b == b'#') {
                        break;
                    }
                    let (raw, has, len) = lex::reference(s)?;
                    let v = lex::index(raw[0], counts[0])?;
                    let vt = if has[0] {
                        Some(lex::index(raw[1], counts[1])?)
                    } else {
                        None
                    };
                    let vn = if has[1] {
                        Some(lex::index(raw[2], counts[2])?)
                    } else {
                        None
                    };
                    self.scratch.push(Corner::new(v, vt, vn));
                    s = &s[len..];
                }
                let c = &self.scratch;
                let n = c.len();
                if !(3..=16).contains(&n) || (1..n).any(|i| c[..i].iter().any(|x| x.v == c[i].v)) {
                    return None;
                }
                self.face(0);
                Some(Ok(()))
            }
        }
    }

    fn position(&mut self, p: DVec3, color: Option<Vec3>) {
        if let Some(c) = color {
            self.out.colors.push((self.out.positions.len() as u32, c));
        }
        self.out.positions.push((p - self.origin).as_vec3());
    }

    /// A line read by the single-threaded parser's `str` functions.
    fn slow(&mut self, raw: &[u8], line: usize) -> std::result::Result<(), String> {
        let (kw, rest) = statement(as_str(raw));
        let what = match kw {
            "v" => Attribute::Position,
            "vt" => Attribute::Texcoord,
            "vn" => Attribute::Normal,
            "f" => {
                let counts = self.counts();
                let mut corners = std::mem::take(&mut self.scratch);
                let mut record = self.record();
                let read = face_corners(rest, counts, line, &mut corners, &mut record)
                    .map(|skip| check_face(&mut corners, skip, line, &mut record));
                self.scratch = corners;
                match read? {
                    Ok(()) => self.face(line),
                    Err(why) => {
                        let kind = WarningKind::InvalidFace;
                        self.record().warn(kind, line, &|| why.clone());
                    }
                }
                return Ok(());
            }
            "o" | "g" => {
                let at = self.out.corners.len();
                let rest = rest.to_owned();
                self.out.events.push(Event::Object { at, rest });
                return Ok(());
            }
            "usemtl" => {
                let at = self.out.corners.len();
                let rest = rest.to_owned();
                self.out.events.push(Event::UseMtl { at, rest, line });
                return Ok(());
            }
            "mtllib" => {
                let triangles = self.out.triangles;
                let rest = rest.to_owned();
                let e = Event::MtlLib {
                    rest,
                    line,
                    triangles,
                };
                self.out.events.push(e);
                return Ok(());
            }
            "l" | "p" => {
                self.out.not_drawn += 1;
                self.out.point_statements += usize::from(kw == "p");
                self.record()
                    .warn(WarningKind::LinesAndPoints, line, &String::new);
                return Ok(());
            }
            kw if is_free_form(kw) => {
                self.out.not_drawn += 1;
                self.record()
                    .warn(WarningKind::FreeFormGeometry, line, &|| kw.to_owned());
                return Ok(());
            }
            _ => return Ok(()),
        };
        let mut quirk = None;
        let value = attribute(what, rest, &mut quirk)?;
        if let Some(t) = quirk {
            self.record()
                .warn(WarningKind::SignBeforeExponent, line, &|| t.clone());
        }
        match value {
            Value::Position(p, color) => self.position(p, color),
            Value::Texcoord(t) => self.out.texcoords.push(t),
            Value::Normal(n) => self.out.normals.push(n),
        }
        Ok(())
    }

    /// Stores the checked face in `scratch` (read on `line`; 0 when it cannot need a
    /// fan): its triangle, or its polygon's slots.
    fn face(&mut self, line: usize) {
        let n = self.scratch.len();
        let t = n - 2;
        self.out.triangles = self.out.triangles.saturating_add(t);
        self.pending += t;
        if self.pending >= 4096 {
            self.flush_budget();
        }
        if self.over || self.out.triangles > self.max_triangles {
            return;
        }
        let corners = &mut self.out.corners;
        if n == 3 {
            corners.extend_from_slice(&self.scratch);
            return;
        }
        let at = corners.len();
        corners.extend_from_slice(&self.scratch);
        corners.resize(at + 3 * t, self.scratch[0]);
        let poly = self.out.polygons.len();
        self.out.polygons.push(Polygon { at, n, fan: false });
        if n > polygon::EAR_CLIP_LIMIT {
            self.out.events.push(Event::BigPolygon { poly, line, n });
        }
    }
}
