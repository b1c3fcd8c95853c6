//! ASCII PLY data for the fast path: the data split into lines and blank-separated
//! tokens over the byte slice (no allocation per token), each token checked to be a
//! number, and the elements read from them as `ply-rs-bw` would read them.

use std::path::Path;

use ply_rs_bw::ply::{ElementDef, Header, PropertyType};

use super::super::MeshFile;
use super::super::ply::{Columns, Faces, finish};
use super::scalar::{Ty, is_number};
use super::vertex::{ColumnsBuilder, VertexPlan};
use super::{Op, no_faces, ops};
use crate::error::Result;
use crate::progress::Progress;
use crate::scene::warnings::Warnings;

/// The lines of ASCII data, each split into blank-separated tokens as `ply-rs-bw`'s data
/// grammar splits them.
struct Lines<'a> {
    data: &'a [u8],
    pos: usize,
}

impl<'a> Lines<'a> {
    /// The next line's tokens (without its line break), `None` at the end of the data or
    /// for a line with anything but numbers and blanks (the generic path judges it).
    fn next(&mut self) -> Option<Tokens<'a>> {
        if self.pos >= self.data.len() {
            return None;
        }
        let rest = &self.data[self.pos..];
        let end = memchr_newline(rest);
        self.pos += (end + 1).min(rest.len());
        let mut line = &rest[..end];
        if let [head @ .., b'\r'] = line {
            line = head;
        }
        Some(Tokens { line, pos: 0 })
    }
}

fn memchr_newline(b: &[u8]) -> usize {
    b.iter().position(|&c| c == b'\n').unwrap_or(b.len())
}

/// The tokens of one line.
struct Tokens<'a> {
    line: &'a [u8],
    pos: usize,
}

impl<'a> Tokens<'a> {
    /// The next token, checked to be a number; `None` at the end of the line or for
    /// anything else.
    fn next(&mut self) -> Option<&'a [u8]> {
        let l = self.line;
        while self.pos < l.len() && matches!(l[self.pos], b' ' | b'\t') {
            self.pos += 1;
        }
        let start = self.pos;
        while self.pos < l.len() && !matches!(l[self.pos], b' ' | b'\t') {
            self.pos += 1;
        }
        let t = &l[start..self.pos];
        (!t.is_empty() && is_number(t)).then_some(t)
    }

    /// Whether the rest of the line is numbers and blanks only (the generic path parses
    /// the whole line, extra tokens included).
    fn rest_ok(&mut self) -> bool {
        loop {
            let l = self.line;
            while self.pos < l.len() && matches!(l[self.pos], b' ' | b'\t') {
                self.pos += 1;
            }
            if self.pos >= l.len() {
                return true;
            }
            if self.next().is_none() {
                return false;
            }
        }
    }

    fn value(&mut self, t: Ty) -> Option<f64> {
        t.parse(self.next()?)
    }
}

/// The ASCII encoding's [`super::load`].
pub(super) fn ascii(
    path: &Path,
    header: &Header,
    data: &[u8],
    max_triangles: usize,
    mut warnings: Warnings,
    progress: &Progress,
) -> Option<Result<MeshFile>> {
    let mut lines = Lines { data, pos: 0 };
    let mut columns: Option<Columns> = None;
    let mut indices = None;
    let mut values = Vec::new();
    let mut list = Vec::new();
    for (name, def) in &header.elements {
        match name.as_str() {
            "vertex" => {
                let plan = VertexPlan::new(def)?;
                // At least a line break a vertex: the data must hold that much.
                if def.count > data.len() - lines.pos {
                    return None;
                }
                let mut b = ColumnsBuilder::new(&plan, def.count);
                for k in 0..def.count {
                    if k % 65536 == 0 {
                        progress.set(lines.pos as u64);
                    }
                    let mut t = lines.next()?;
                    values.clear();
                    for &ty in &plan.types {
                        values.push(t.value(ty)?);
                    }
                    if !t.rest_ok() || !b.push(&plan, |k, _| values[k]) {
                        return None;
                    }
                }
                columns = Some(b.finish());
            }
            _ => {
                let face = name == "face";
                let positions = match (&columns, face) {
                    (Some(c), true) => &c.positions[..],
                    (None, true) => return None,
                    _ => &[],
                };
                let ops = ops(def, face)?;
                let types: Vec<(Option<Ty>, Ty, bool)> = def
                    .properties
                    .values()
                    .zip(ops_per_property(def, &ops))
                    .map(|(p, is_indices)| match &p.data_type {
                        PropertyType::Scalar(s) => (None, Ty::of(s), false),
                        PropertyType::List(c, i) => (Some(Ty::of(c)), Ty::of(i), is_indices),
                    })
                    .collect();
                if def.count > data.len() - lines.pos {
                    return None;
                }
                let mut faces = Faces::new(
                    path,
                    positions,
                    max_triangles,
                    def.count.min(data.len() / 6) * 3,
                );
                for k in 0..def.count {
                    if k % 65536 == 0 {
                        progress.set(lines.pos as u64);
                    }
                    let mut t = lines.next()?;
                    for &(count, item, is_indices) in &types {
                        if count.is_none() {
                            t.value(item)?;
                            continue;
                        }
                        // `ply-rs-bw` reads an ASCII list's count as a usize, whatever its type.
                        let n = std::str::from_utf8(t.next()?).ok()?.parse::<usize>().ok()?;
                        list.clear();
                        for _ in 0..n {
                            let v = t.value(item)?;
                            if is_indices {
                                list.push(v as i64);
                            }
                        }
                        if is_indices {
                            // Over the budget: the generic path says so (see above).
                            faces.polygon(&list, &mut warnings).ok()?;
                        }
                    }
                    if !t.rest_ok() {
                        return None;
                    }
                }
                if face {
                    indices = Some(faces.indices);
                }
            }
        }
    }
    progress.set(data.len() as u64);
    let (columns, indices) = (columns?, indices.or_else(|| no_faces(header))?);
    Some(finish(path, columns, indices, max_triangles, warnings))
}

/// For each property of `def`, whether it is the index list that `ops` found.
fn ops_per_property(def: &ElementDef, ops: &[Op]) -> Vec<bool> {
    let mut lists = ops.iter().filter_map(|op| match op {
        Op::List(_, _, i) => Some(*i),
        Op::Skip(_) => None,
    });
    def.properties
        .values()
        .map(|p| match p.data_type {
            PropertyType::List(..) => lists.next().unwrap_or(false),
            PropertyType::Scalar(_) => false,
        })
        .collect()
}
