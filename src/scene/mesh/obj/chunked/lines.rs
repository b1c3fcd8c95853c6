//! A chunk's lines for the chunked OBJ parser: cut at `\n`, each classified as a
//! statement the fast path reads, one for the `str` path, or nothing to read, and the
//! census of step 1 (lines, `v`/`vt`/`vn` counts, the first `v`, whether all is ASCII).

use glam::DVec3;

use super::super::{Attribute, Value, attribute, lex, local_origin, statement};

/// The lines of a chunk (a line ends at `\n`; `str::lines`' `\r\n` leaves a `\r`, which
/// is whitespace), each with the offset it starts at.
pub(super) fn lines(chunk: &[u8]) -> impl Iterator<Item = (usize, &[u8])> {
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
pub(super) enum Kind {
    Position,
    Texcoord,
    Normal,
    Face,
}

/// How a line is read.
pub(super) enum Line<'a> {
    /// Blank or a comment.
    Skip,
    /// A `v`, `vt`, `vn` or `f` whose text (before any `#`) is ASCII, with what follows
    /// its keyword.
    Fast(Kind, &'a [u8]),
    /// Anything else: read by [`statement`].
    Slow,
}

/// How `line` is read; `ascii` says the whole chunk is ASCII.
pub(super) fn classify(line: &[u8], ascii: bool) -> Line<'_> {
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
pub(super) fn as_str(line: &[u8]) -> &str {
    std::str::from_utf8(line).unwrap_or_default()
}

/// A chunk's lines and `v`/`vt`/`vn` statements.
pub(super) struct Census {
    /// Whether the chunk is ASCII (the fast path needs to know it of each line).
    pub(super) ascii: bool,
    pub(super) lines: usize,
    pub(super) counts: [usize; 3],
    /// `f` lines read by the fast path (for room: 3 corners each).
    pub(super) faces: usize,
    /// Where the chunk's first `v` line starts.
    pub(super) first_v: Option<usize>,
}

impl Census {
    pub(super) fn of(chunk: &[u8]) -> Self {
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
pub(super) fn first_origin(from: &[u8]) -> DVec3 {
    let line = lines(from).next().map_or(&[][..], |(_, l)| l);
    let (_, rest) = statement(as_str(line));
    match attribute(Attribute::Position, rest, &mut None) {
        Ok(Value::Position(p, _)) => local_origin(p),
        _ => DVec3::ZERO,
    }
}
