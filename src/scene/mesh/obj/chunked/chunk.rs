//! Step 2 of the chunked OBJ parser: one chunk parsed into its own attribute lists and
//! triangles (polygons in slots, triangulated once every position is known) and an
//! ordered record of the events that need the whole file ([`Event`]), the first warning
//! of each kind among them.

use std::path::Path;
use std::sync::atomic::{AtomicUsize, Ordering};

use glam::{DVec3, Vec2, Vec3};

use super::super::{
    Attribute, Corner, Sink, Value, attribute, check_face, face_corners, is_free_form, lex,
    line_error, normal_values, polygon, statement, texcoord_values, vertex_values,
};
use super::lines::{Kind, Line, as_str, classify, lines};
use crate::error::Error;
use crate::scene::warnings::WarningKind;

/// A polygon of more than 3 corners: its corners wait at `at` in [`Chunk::corners`],
/// in slots for its `n - 2` triangles.
pub(super) struct Polygon {
    at: usize,
    n: usize,
    /// Triangulated as a fan although not convex (see [`polygon::Triangulation`]).
    pub(super) fan: bool,
}

/// What needs the whole file, in a chunk's order.
pub(super) enum Event {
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
pub(super) struct Chunk {
    pub(super) positions: Vec<Vec3>,
    /// The colours of the chunk's vertices that have one (by index in the chunk).
    pub(super) colors: Vec<(u32, Vec3)>,
    pub(super) texcoords: Vec<Vec2>,
    pub(super) normals: Vec<Vec3>,
    /// Three per triangle (global indices).
    pub(super) corners: Vec<Corner>,
    pub(super) polygons: Vec<Polygon>,
    pub(super) events: Vec<Event>,
    /// How many more times than once each warning kind of the chunk happened.
    pub(super) extra: Vec<(WarningKind, usize)>,
    pub(super) triangles: usize,
    pub(super) not_drawn: usize,
    /// `p` statements (among `not_drawn`).
    pub(super) point_statements: usize,
    /// The first error: the chunk was read up to its line.
    pub(super) error: Option<Error>,
}

impl Chunk {
    /// Fills the polygons' slots with their triangles.
    pub(super) fn triangulate(&mut self, positions: &[Vec3]) {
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
pub(super) struct ChunkParser<'a> {
    pub(super) label: &'a Path,
    /// The `v`, `vt`, `vn` defined before the chunk.
    pub(super) base: [usize; 3],
    pub(super) origin: DVec3,
    /// Triangles counted by all chunks so far (updated now and then).
    pub(super) budget: &'a AtomicUsize,
    pub(super) max_triangles: usize,
    /// Triangles not yet added to `budget`.
    pub(super) pending: usize,
    /// The file is over the triangle budget: faces are only counted.
    pub(super) over: bool,
    pub(super) out: Chunk,
    /// The warning kinds seen, with how many times after the first.
    pub(super) seen: Vec<(WarningKind, usize)>,
    pub(super) scratch: Vec<Corner>,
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
    /// (its [`Census`](super::lines::Census) found out: the text is not scanned again for it).
    pub(super) fn run(&mut self, chunk: &[u8], first_line: usize, ascii: bool) {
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

    pub(super) fn finish(mut self) -> Chunk {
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
