//! A face's corners: each `v/vt/vn` reference resolved to 0-based indices (a
//! [`Corner`]), the face checked (too few or repeated corners) with warnings through a
//! [`Sink`], and the [`Groups`] of triangles that `o`, `g` and `usemtl` split. Shared by
//! the single-threaded and the chunked parser.

use std::path::Path;

use crate::scene::warnings::{WarningKind, Warnings};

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
pub(super) struct Corner {
    pub(super) v: u32,
    t: u32,
    n: u32,
}

impl Corner {
    /// No texcoord or normal (no index reaches it: a file holds under 2^32 statements).
    const NONE: u32 = u32::MAX;

    pub(super) fn new(v: u32, vt: Option<u32>, vn: Option<u32>) -> Self {
        Corner {
            v,
            t: vt.unwrap_or(Self::NONE),
            n: vn.unwrap_or(Self::NONE),
        }
    }

    pub(super) fn vt(&self) -> Option<u32> {
        (self.t != Self::NONE).then_some(self.t)
    }

    pub(super) fn vn(&self) -> Option<u32> {
        (self.n != Self::NONE).then_some(self.n)
    }
}

/// Where a parser's warnings go: straight into [`Warnings`] (the single-threaded parser)
/// or into a chunk's record (the chunked one).
pub(super) trait Sink {
    fn warn(&mut self, kind: WarningKind, line: usize, detail: &dyn Fn() -> String);
}

/// A [`Sink`] that adds to `warnings` for `label`.
pub(super) struct Direct<'a> {
    pub(super) label: &'a Path,
    pub(super) warnings: &'a mut Warnings,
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
pub(super) fn face_corners(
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
pub(super) fn check_face(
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
pub(super) struct Group {
    pub(super) name: String,
    /// The `usemtl` name in force and the line it was on.
    pub(super) material: Option<(String, usize)>,
    /// Three corners per triangle.
    pub(super) corners: Vec<Corner>,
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
pub(super) struct Groups {
    done: Vec<Group>,
    pub(super) current: Group,
}

impl Groups {
    pub(super) fn new() -> Self {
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
    pub(super) fn object(&mut self, rest: &str) {
        let name = if rest.is_empty() {
            "unnamed_object"
        } else {
            rest
        };
        self.split(name.to_owned(), self.current.material.clone());
    }

    /// `usemtl rest` on `line`: a group of the same name with that material.
    pub(super) fn use_material(&mut self, rest: &str, line: usize) {
        let material = (!rest.is_empty()).then(|| (rest.to_owned(), line));
        self.split(self.current.name.clone(), material);
    }

    pub(super) fn finish(mut self) -> Vec<Group> {
        self.split(String::new(), None);
        self.done
    }
}
