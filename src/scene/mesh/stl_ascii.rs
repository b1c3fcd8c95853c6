//! ASCII STL, read in one pass over the bytes, as leniently as assimp and numpy-stl read it:
//! keywords in any letter case (`ENDLOOP`), a `facet normal` without its numbers (the
//! winding's normal), and a loop of 4 or more vertices (fan-triangulated), each accepted
//! with one warning per kind. Anything else out of place is an error naming the line.

use std::path::Path;

use glam::Vec3;

use super::{file_error, over_budget};
use crate::error::{Error, Result};
use crate::scene::warnings::{WarningKind, Warnings};

/// One triangle as the file has it: the facet normal, then the three corners.
pub(super) type Facet = ([f32; 3], [[f32; 3]; 3]);

/// Whitespace-separated tokens with the line each is on.
#[derive(Clone, Copy)]
struct Tokens<'a> {
    b: &'a [u8],
    i: usize,
    line: usize,
}

impl<'a> Tokens<'a> {
    /// The next token, `None` at the end.
    fn next(&mut self) -> Option<&'a [u8]> {
        while let Some(&c) = self.b.get(self.i) {
            if !c.is_ascii_whitespace() {
                break;
            }
            self.line += usize::from(c == b'\n');
            self.i += 1;
        }
        let start = self.i;
        while self.b.get(self.i).is_some_and(|c| !c.is_ascii_whitespace()) {
            self.i += 1;
        }
        (self.i > start).then(|| &self.b[start..self.i])
    }

    /// The next token, without taking it.
    fn peek(&self) -> Option<&'a [u8]> {
        let mut t = *self;
        t.next()
    }

    /// Skips the rest of the current line (a `solid` or `endsolid` line's name).
    fn skip_line(&mut self) {
        while let Some(&c) = self.b.get(self.i) {
            if c == b'\n' {
                break;
            }
            self.i += 1;
        }
    }
}

/// The parser's state: the tokens, the warnings and the path for errors.
struct Reader<'a> {
    path: &'a Path,
    t: Tokens<'a>,
    warnings: Warnings,
}

impl Reader<'_> {
    fn error(&self, what: std::fmt::Arguments) -> Error {
        file_error(
            self.path,
            format!("invalid STL (line {}): {what}", self.t.line),
        )
    }

    /// Whether `token` is the keyword `word` in any letter case; another case is warned.
    fn is(&mut self, token: &[u8], word: &str) -> bool {
        if token == word.as_bytes() {
            return true;
        }
        if !token.eq_ignore_ascii_case(word.as_bytes()) {
            return false;
        }
        let line = self.t.line;
        let kind = WarningKind::StlKeywordCase;
        self.warnings.add(self.path, kind, Some(line), || {
            String::from_utf8_lossy(token).into_owned()
        });
        true
    }

    /// Takes the keyword `word` (any case), or fails naming what came instead.
    fn expect(&mut self, word: &str) -> Result<()> {
        match self.t.next() {
            Some(t) if self.is(t, word) => Ok(()),
            Some(t) => Err(self.error(format_args!(
                "expected `{word}`, found `{}`",
                String::from_utf8_lossy(t)
            ))),
            None => Err(self.error(format_args!("the file ends where `{word}` was expected"))),
        }
    }

    /// Three numbers.
    fn vector(&mut self) -> Result<[f32; 3]> {
        let mut v = [0.0; 3];
        for c in &mut v {
            let t = self.t.next().unwrap_or_default();
            *c = std::str::from_utf8(t)
                .ok()
                .and_then(|s| s.parse().ok())
                .ok_or_else(|| {
                    self.error(format_args!(
                        "expected a number, found `{}`",
                        String::from_utf8_lossy(t)
                    ))
                })?;
        }
        Ok(v)
    }
}

/// The triangles of the ASCII STL in `bytes` (starting with `solid`, after blanks) and the
/// warnings for what was read leniently; more than `max_triangles` is refused.
pub(super) fn parse(
    path: &Path,
    bytes: &[u8],
    max_triangles: usize,
) -> Result<(Vec<Facet>, Warnings)> {
    let mut r = Reader {
        path,
        t: Tokens {
            b: bytes,
            i: 0,
            line: 1,
        },
        warnings: Warnings::default(),
    };
    let mut facets: Vec<Facet> = Vec::new();
    let mut corners: Vec<[f32; 3]> = Vec::new();
    // `solid` and its name (`solidname` too: the name may follow without a space).
    match r.t.next() {
        Some(t) if t.len() >= 5 && t[..5].eq_ignore_ascii_case(b"solid") => {
            r.is(&t[..5], "solid");
            r.t.skip_line();
        }
        _ => return Err(r.error(format_args!("expected `solid`"))),
    }
    while let Some(t) = r.t.next() {
        if r.is(t, "endsolid") {
            r.t.skip_line();
            // Another solid may follow.
            match r.t.next() {
                None => break,
                Some(t) if r.is(t, "solid") => {
                    r.t.skip_line();
                    continue;
                }
                Some(t) => {
                    let t = String::from_utf8_lossy(t).into_owned();
                    return Err(r.error(format_args!("expected `solid`, found `{t}`")));
                }
            }
        }
        if !r.is(t, "facet") {
            let t = String::from_utf8_lossy(t).into_owned();
            return Err(r.error(format_args!("expected `facet` or `endsolid`, found `{t}`")));
        }
        let line = r.t.line;
        r.expect("normal")?;
        let stored = match r.t.peek() {
            Some(t) if t.eq_ignore_ascii_case(b"outer") => {
                let kind = WarningKind::StlFacetNormalMissing;
                r.warnings.add(path, kind, Some(line), || {
                    format!("facet {}", facets.len() + 1)
                });
                None
            }
            _ => Some(r.vector()?),
        };
        r.expect("outer")?;
        r.expect("loop")?;
        corners.clear();
        loop {
            match r.t.next() {
                Some(t) if r.is(t, "vertex") => corners.push(r.vector()?),
                Some(t) if r.is(t, "endloop") => break,
                Some(t) => {
                    let t = String::from_utf8_lossy(t).into_owned();
                    return Err(
                        r.error(format_args!("expected `vertex` or `endloop`, found `{t}`"))
                    );
                }
                None => return Err(r.error(format_args!("the file ends inside a facet"))),
            }
        }
        r.expect("endfacet")?;
        if corners.len() < 3 {
            let n = corners.len();
            return Err(file_error(
                path,
                format!("invalid STL (line {line}): a facet of {n} vertices"),
            ));
        }
        if corners.len() > 3 {
            let kind = WarningKind::StlPolygonFacet;
            let n = corners.len();
            r.warnings.add(path, kind, Some(line), || {
                format!("facet {} has {n} vertices", facets.len() + 1)
            });
        }
        for k in 1..corners.len() - 1 {
            if facets.len() == max_triangles {
                return Err(over_budget(
                    path,
                    format_args!("more than {max_triangles} triangles"),
                    max_triangles,
                ));
            }
            let tri = [corners[0], corners[k], corners[k + 1]];
            let normal = stored.unwrap_or_else(|| {
                let [a, b, c] = tri.map(Vec3::from);
                (b - a).cross(c - a).normalize_or_zero().to_array()
            });
            facets.push((normal, tri));
        }
    }
    Ok((facets, r.warnings))
}
