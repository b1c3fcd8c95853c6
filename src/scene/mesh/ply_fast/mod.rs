//! PLY data decoded straight from the bytes, for the common layouts: a vertex element of
//! scalar properties (any type) and a face element with one index list (and maybe other
//! properties), binary (rows at fixed offsets, no allocation per element) or ASCII (lines
//! split on blanks over the byte slice, no allocation per token).
//!
//! [`load`] gives `None` for anything it does not take — triangle strips, a vertex property
//! that is a list, an index list of floats, a face element before the vertices, and any
//! malformed or truncated data, a non-finite coordinate included — and the caller then reads
//! the file with `ply-rs-bw`, so that errors and odd files are what they always were. What
//! it does take gives the mesh and warnings `ply-rs-bw`'s path gives (the tests compare
//! them).
//!
//! The parts: [`scalar`] reads and parses the file's scalar types, [`vertex`] lays out the
//! vertex element and fills the columns from its rows, [`ascii`](mod@ascii) walks ASCII data line by
//! line; this file walks binary data and holds what both encodings share (the row steps
//! of a face or other element, the indices of a point cloud).

mod ascii;
mod scalar;
mod vertex;

use std::path::Path;

use ply_rs_bw::ply::{ElementDef, Encoding, Header, PropertyType};

use self::ascii::ascii;
use self::scalar::Ty;
use self::vertex::{ColumnsBuilder, VertexPlan};
use super::MeshFile;
use super::ply::{Columns, Faces, finish};
use crate::error::Result;
use crate::progress::Progress;
use crate::scene::warnings::Warnings;

/// One step of a row that is not all fixed-size scalars.
#[derive(Clone, Copy)]
enum Op {
    /// Fixed-size scalars: skip so many bytes.
    Skip(usize),
    /// A list: its count's and its items' types, and whether it is the face's indices.
    List(Ty, Ty, bool),
}

/// The steps of a row of `def`; `indices` names the property that is the face's index
/// list (the last `vertex_indices` or `vertex_index`, as in the generic path). `None`
/// when the index list is not a list of integers or a count is not an integer.
fn ops(def: &ElementDef, want_indices: bool) -> Option<Vec<Op>> {
    let last = def
        .properties
        .keys()
        .rposition(|n| n == "vertex_indices" || n == "vertex_index");
    if want_indices && last.is_none() {
        return None;
    }
    let mut ops: Vec<Op> = Vec::new();
    for (k, p) in def.properties.values().enumerate() {
        let is_indices = want_indices && Some(k) == last;
        match &p.data_type {
            PropertyType::Scalar(s) => {
                if is_indices {
                    return None;
                }
                let n = Ty::of(s).size();
                if let Some(Op::Skip(m)) = ops.last_mut() {
                    *m += n;
                } else {
                    ops.push(Op::Skip(n));
                }
            }
            PropertyType::List(c, i) => {
                let (c, i) = (Ty::of(c), Ty::of(i));
                if !c.is_int() || (is_indices && !i.is_int()) {
                    return None;
                }
                ops.push(Op::List(c, i, is_indices));
            }
        }
    }
    Some(ops)
}

/// Loads the PLY data `data` (after the header) as the generic path does, or `None` where
/// that path must (see the module documentation). `warnings` are the header's.
pub(super) fn load(
    path: &Path,
    header: &Header,
    data: &[u8],
    max_triangles: usize,
    mut warnings: Warnings,
    progress: &Progress,
) -> Option<Result<MeshFile>> {
    // Triangle strips are the generic path's.
    if header.elements.contains_key("tristrips") {
        return None;
    }
    let big = match header.encoding {
        Encoding::Ascii => return ascii(path, header, data, max_triangles, warnings, progress),
        Encoding::BinaryBigEndian => true,
        Encoding::BinaryLittleEndian => false,
    };
    let mut pos = 0usize;
    let mut columns: Option<Columns> = None;
    let mut indices = None;
    for (name, def) in &header.elements {
        match name.as_str() {
            "vertex" => {
                let plan = VertexPlan::new(def)?;
                let size = def.count.checked_mul(plan.row)?;
                let rows = data.get(pos..pos.checked_add(size)?)?;
                let mut b = ColumnsBuilder::new(&plan, def.count);
                for (k, r) in rows.chunks_exact(plan.row.max(1)).enumerate() {
                    if k % 65536 == 0 {
                        progress.set((pos + k * plan.row) as u64);
                    }
                    if !b.push(&plan, |p, t| t.read(&r[plan.offsets[p]..], big)) {
                        return None;
                    }
                }
                pos += size;
                columns = Some(b.finish());
            }
            "face" => {
                let c = columns.as_ref()?;
                let ops = ops(def, true)?;
                // At least a count a face: the file must hold that much.
                if def.count > data.len() - pos {
                    return None;
                }
                let guess = def.count.min((data.len() - pos) / 13).saturating_mul(3);
                let mut faces = Faces::new(path, &c.positions, max_triangles, guess);
                let mut list = Vec::new();
                for k in 0..def.count {
                    if k % 65536 == 0 {
                        progress.set(pos as u64);
                    }
                    for &op in &ops {
                        match op {
                            Op::Skip(n) => {
                                pos = pos.checked_add(n).filter(|&p| p <= data.len())?;
                            }
                            Op::List(ct, it, is_indices) => {
                                let count = ct.read_int(data.get(pos..pos + ct.size())?, big);
                                let n = usize::try_from(count).ok()?;
                                pos += ct.size();
                                let size = n.checked_mul(it.size())?;
                                let items = data.get(pos..pos.checked_add(size)?)?;
                                pos += size;
                                if !is_indices {
                                    continue;
                                }
                                let s = it.size();
                                let r = if n == 3 {
                                    let get = |i: usize| it.read_int(&items[i * s..], big);
                                    faces.triangle(get(0), get(1), get(2), &mut warnings)
                                } else {
                                    list.clear();
                                    list.extend(items.chunks_exact(s).map(|b| it.read_int(b, big)));
                                    faces.polygon(&list, &mut warnings)
                                };
                                // Over the budget: the generic path says so, unless
                                // malformed data after this face says otherwise first.
                                r.ok()?;
                            }
                        }
                    }
                }
                indices = Some(faces.indices);
            }
            _ => {
                let ops = ops(def, false)?;
                if let [Op::Skip(n)] = ops[..] {
                    let size = def.count.checked_mul(n)?;
                    pos = pos.checked_add(size).filter(|&p| p <= data.len())?;
                    continue;
                }
                for _ in 0..def.count {
                    for &op in &ops {
                        match op {
                            Op::Skip(n) => {
                                pos = pos.checked_add(n).filter(|&p| p <= data.len())?;
                            }
                            Op::List(ct, it, _) => {
                                let count = ct.read_int(data.get(pos..pos + ct.size())?, big);
                                let n = usize::try_from(count).ok()?;
                                pos += ct.size();
                                let size = n.checked_mul(it.size())?;
                                pos = pos.checked_add(size).filter(|&p| p <= data.len())?;
                            }
                        }
                    }
                }
            }
        }
    }
    progress.set(data.len() as u64);
    let (columns, indices) = (columns?, indices.or_else(|| no_faces(header))?);
    Some(finish(path, columns, indices, max_triangles, warnings))
}

/// The indices of a file with no face or strip element at all (a point cloud): none.
fn no_faces(header: &Header) -> Option<Vec<u32>> {
    let e = &header.elements;
    (e.get("face").is_none() && e.get("tristrips").is_none()).then(Vec::new)
}

#[cfg(test)]
mod tests;
