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

use std::path::Path;

use glam::{DVec3, Vec2, Vec3};
use ply_rs_bw::ply::{ElementDef, Encoding, Header, PropertyType, ScalarType};

use super::MeshFile;
use super::obj::local_origin;
use super::ply::{Columns, Faces, finish};
use crate::error::Result;
use crate::progress::Progress;
use crate::scene::warnings::Warnings;

/// A scalar type of the file.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
enum Ty {
    I8,
    U8,
    I16,
    U16,
    I32,
    U32,
    F32,
    F64,
}

impl Ty {
    fn of(s: &ScalarType) -> Ty {
        match s {
            ScalarType::Char => Ty::I8,
            ScalarType::UChar => Ty::U8,
            ScalarType::Short => Ty::I16,
            ScalarType::UShort => Ty::U16,
            ScalarType::Int => Ty::I32,
            ScalarType::UInt => Ty::U32,
            ScalarType::Float => Ty::F32,
            ScalarType::Double => Ty::F64,
        }
    }

    fn size(self) -> usize {
        match self {
            Ty::I8 | Ty::U8 => 1,
            Ty::I16 | Ty::U16 => 2,
            Ty::I32 | Ty::U32 | Ty::F32 => 4,
            Ty::F64 => 8,
        }
    }

    fn is_int(self) -> bool {
        !matches!(self, Ty::F32 | Ty::F64)
    }

    /// The value at the start of `b` (at least `size` bytes), as f64 (exact for every type).
    #[inline(always)]
    fn read(self, b: &[u8], big: bool) -> f64 {
        macro_rules! get {
            ($t:ty, $n:expr) => {{
                let a: [u8; $n] = b[..$n].try_into().expect("size checked");
                if big {
                    <$t>::from_be_bytes(a)
                } else {
                    <$t>::from_le_bytes(a)
                }
            }};
        }
        match self {
            Ty::I8 => f64::from(b[0] as i8),
            Ty::U8 => f64::from(b[0]),
            Ty::I16 => f64::from(get!(i16, 2)),
            Ty::U16 => f64::from(get!(u16, 2)),
            Ty::I32 => f64::from(get!(i32, 4)),
            Ty::U32 => f64::from(get!(u32, 4)),
            Ty::F32 => f64::from(get!(f32, 4)),
            Ty::F64 => get!(f64, 8),
        }
    }

    /// An integer value at the start of `b`, as i64 (`self` is an integer type).
    #[inline(always)]
    fn read_int(self, b: &[u8], big: bool) -> i64 {
        self.read(b, big) as i64
    }

    /// The token `t` (already checked to be a PLY number) as this type, parsed as Rust's
    /// `FromStr` does (what `ply-rs-bw` uses); `None` where that fails.
    fn parse(self, t: &[u8]) -> Option<f64> {
        let s = std::str::from_utf8(t).ok()?;
        Some(match self {
            Ty::I8 => s.parse::<i8>().ok()?.into(),
            Ty::U8 => s.parse::<u8>().ok()?.into(),
            Ty::I16 => s.parse::<i16>().ok()?.into(),
            Ty::U16 => s.parse::<u16>().ok()?.into(),
            Ty::I32 => s.parse::<i32>().ok()?.into(),
            Ty::U32 => s.parse::<u32>().ok()?.into(),
            Ty::F32 => parse_f32(t)
                .map_or_else(|| s.parse::<f32>().ok(), Some)?
                .into(),
            Ty::F64 => s.parse::<f64>().ok()?,
        })
    }
}

/// A decimal token of at most 7 significant digits and a small exponent, exactly (both
/// operands are exact f32s, so the one division or multiplication rounds correctly, as
/// `str::parse` does); `None` for anything else.
fn parse_f32(t: &[u8]) -> Option<f32> {
    let (neg, rest) = match t.first() {
        Some(b'-') => (true, &t[1..]),
        Some(b'+') => (false, &t[1..]),
        _ => (false, t),
    };
    let mut m: u32 = 0;
    let mut digits = 0;
    let mut scale = 0i32;
    let mut seen_dot = false;
    for &c in rest {
        match c {
            b'0'..=b'9' => {
                if m == 0 && c == b'0' {
                    // Leading zeros do not count as significant digits.
                } else {
                    digits += 1;
                }
                m = m.checked_mul(10)?.checked_add(u32::from(c - b'0'))?;
                if seen_dot {
                    scale -= 1;
                }
            }
            b'.' if !seen_dot => seen_dot = true,
            _ => return None,
        }
    }
    if digits > 7 || m >= 1 << 24 || scale < -10 {
        return None;
    }
    const POW: [f32; 11] = [1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10];
    let v = m as f32 / POW[(-scale) as usize];
    Some(if neg { -v } else { v })
}

/// Whether `t` is a number as `ply-rs-bw`'s data grammar has it:
/// `[-+]?[0-9]+(\.[0-9]+)?([eE][-+]?[0-9]+)?`.
fn is_number(t: &[u8]) -> bool {
    let mut i = 0;
    let digits = |i: &mut usize| {
        let s = *i;
        while *i < t.len() && t[*i].is_ascii_digit() {
            *i += 1;
        }
        *i > s
    };
    if matches!(t.first(), Some(b'-' | b'+')) {
        i += 1;
    }
    if !digits(&mut i) {
        return false;
    }
    if t.get(i) == Some(&b'.') {
        i += 1;
        if !digits(&mut i) {
            return false;
        }
    }
    if matches!(t.get(i), Some(b'e' | b'E')) {
        i += 1;
        if matches!(t.get(i), Some(b'-' | b'+')) {
            i += 1;
        }
        if !digits(&mut i) {
            return false;
        }
    }
    i == t.len()
}

/// Where a vertex property goes.
const X: usize = 0;
const NX: usize = 3;
const RED: usize = 6;
const U: usize = 9;
const SLOTS: usize = 11;

fn slot(name: &str) -> Option<usize> {
    Some(match name {
        "x" => 0,
        "y" => 1,
        "z" => 2,
        "nx" => 3,
        "ny" => 4,
        "nz" => 5,
        "red" => 6,
        "green" => 7,
        "blue" => 8,
        "s" | "u" | "texture_u" => 9,
        "t" | "v" | "texture_v" => 10,
        _ => return None,
    })
}

/// The vertex element's layout: each slot's property (its index and type; the last
/// property of that name wins, as it does in the generic path) and each property's offset
/// in a binary row.
struct VertexPlan {
    types: Vec<Ty>,
    offsets: Vec<usize>,
    row: usize,
    slots: [Option<(usize, Ty)>; SLOTS],
    normals: bool,
    colors: bool,
    texcoords: bool,
}

impl VertexPlan {
    fn new(def: &ElementDef) -> Option<Self> {
        let mut types = Vec::new();
        let mut offsets = Vec::new();
        let mut row = 0usize;
        let mut slots = [None; SLOTS];
        for (k, (name, p)) in def.properties.iter().enumerate() {
            let PropertyType::Scalar(s) = &p.data_type else {
                return None;
            };
            let t = Ty::of(s);
            types.push(t);
            offsets.push(row);
            row += t.size();
            if let Some(i) = slot(name) {
                slots[i] = Some((k, t));
            }
        }
        let has = |from: usize, n: usize| (from..from + n).all(|i| slots[i].is_some());
        if !has(X, 3) {
            return None;
        }
        let channel =
            |i: usize| matches!(slots[i], Some((_, Ty::U8 | Ty::U16 | Ty::F32 | Ty::F64)));
        let some = def.count > 0;
        Some(VertexPlan {
            normals: some && has(NX, 3),
            colors: some && (RED..RED + 3).all(channel),
            texcoords: some && has(U, 2),
            types,
            offsets,
            row,
            slots,
        })
    }
}

/// A colour channel in 0..1 from its value `x` of type `t`, as the generic path has it.
fn channel(t: Ty, x: f64) -> f32 {
    match t {
        Ty::U8 => x as f32 / 255.0,
        Ty::U16 => x as f32 / 65535.0,
        _ => x as f32,
    }
}

/// Fills columns from one vertex's values, by property (`values[k]` is property `k`'s).
struct ColumnsBuilder {
    positions: Vec<Vec3>,
    origin: DVec3,
    normals: Option<Vec<Vec3>>,
    colors: Option<Vec<Vec3>>,
    texcoords: Option<Vec<Vec2>>,
}

impl ColumnsBuilder {
    fn new(plan: &VertexPlan, count: usize) -> Self {
        ColumnsBuilder {
            positions: Vec::with_capacity(count),
            origin: DVec3::ZERO,
            normals: plan.normals.then(|| Vec::with_capacity(count)),
            colors: plan.colors.then(|| Vec::with_capacity(count)),
            texcoords: plan.texcoords.then(|| Vec::with_capacity(count)),
        }
    }

    /// Adds the vertex whose property values `get(k)` gives; `false` for a non-finite
    /// position (the generic path names it).
    #[inline(always)]
    fn push(&mut self, plan: &VertexPlan, get: impl Fn(usize, Ty) -> f64) -> bool {
        let s = |i: usize| plan.slots[i].expect("checked by the plan");
        let v = |i: usize| {
            let (k, t) = s(i);
            get(k, t)
        };
        let p = DVec3::new(v(X), v(X + 1), v(X + 2));
        if !p.as_vec3().is_finite() {
            return false;
        }
        if self.positions.is_empty() {
            self.origin = local_origin(p);
        }
        self.positions.push((p - self.origin).as_vec3());
        if let Some(n) = &mut self.normals {
            n.push(Vec3::new(v(NX) as f32, v(NX + 1) as f32, v(NX + 2) as f32));
        }
        if let Some(c) = &mut self.colors {
            let ch = |i: usize| {
                let (k, t) = s(i);
                channel(t, get(k, t))
            };
            c.push(Vec3::new(ch(RED), ch(RED + 1), ch(RED + 2)));
        }
        if let Some(uv) = &mut self.texcoords {
            uv.push(Vec2::new(v(U) as f32, v(U + 1) as f32));
        }
        true
    }

    fn finish(self) -> Columns {
        Columns {
            positions: self.positions,
            origin: self.origin,
            normals: self.normals,
            colors: self.colors,
            texcoords: self.texcoords,
        }
    }
}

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

/// The ASCII encoding's [`load`].
/// The indices of a file with no face or strip element at all (a point cloud): none.
fn no_faces(header: &Header) -> Option<Vec<u32>> {
    let e = &header.elements;
    (e.get("face").is_none() && e.get("tristrips").is_none()).then(Vec::new)
}

fn ascii(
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

#[cfg(test)]
mod tests {
    use super::super::ply::{check_budget, header_warnings, load_generic, load_ply, read_header};
    use super::*;
    use crate::tests::formats::{ply as sphere_ply, triangles};

    /// A PLY file: `vertex` properties `(type, name)` with a row of values per vertex,
    /// `face` properties `(type, name)` where a type `list C I` takes its values from the
    /// face's corners (the index list) or writes `[1.5, 2.5]` (any other list), and an
    /// `edge` element of two ints after them.
    fn write(
        format: &str,
        vprops: &[(&str, &str)],
        rows: &[Vec<f64>],
        fprops: &[(&str, &str)],
        faces: &[Vec<i64>],
    ) -> Vec<u8> {
        let mut h = format!(
            "ply\nformat {format} 1.0\ncomment by the test\nelement vertex {}\n",
            rows.len()
        );
        for (t, n) in vprops {
            h += &format!("property {t} {n}\n");
        }
        h += &format!("element face {}\n", faces.len());
        for (t, n) in fprops {
            h += &format!("property {t} {n}\n");
        }
        h += "element edge 2\nproperty int vertex1\nproperty int vertex2\nend_header\n";
        let mut b = h.into_bytes();
        let big = format.contains("big");
        let ascii = format == "ascii";
        let put = |b: &mut Vec<u8>, t: &str, x: f64| {
            if ascii {
                b.extend(format!("{x} ").bytes());
                return;
            }
            macro_rules! e {
                ($v:expr) => {
                    b.extend(if big {
                        $v.to_be_bytes().to_vec()
                    } else {
                        $v.to_le_bytes().to_vec()
                    })
                };
            }
            match t {
                "char" | "int8" => e!(x as i8),
                "uchar" | "uint8" => e!(x as u8),
                "short" => e!(x as i16),
                "ushort" => e!(x as u16),
                "int" => e!(x as i32),
                "uint" => e!(x as u32),
                "float" => e!(x as f32),
                "double" => e!(x),
                _ => panic!("{t}"),
            }
        };
        for r in rows {
            for ((t, _), &x) in vprops.iter().zip(r) {
                put(&mut b, t, x);
            }
            if ascii {
                b.push(b'\n');
            }
        }
        for f in faces {
            for (t, n) in fprops {
                let parts: Vec<&str> = t.split(' ').collect();
                if parts[0] == "list" {
                    let items: Vec<f64> = if n.starts_with("vertex_ind") {
                        f.iter().map(|&i| i as f64).collect()
                    } else {
                        vec![1.5, 2.5]
                    };
                    put(&mut b, parts[1], items.len() as f64);
                    for x in items {
                        put(&mut b, parts[2], x);
                    }
                } else {
                    put(&mut b, t, 7.0);
                }
            }
            if ascii {
                b.push(b'\n');
            }
        }
        for e in [[0.0, 1.0], [1.0, 2.0]] {
            for x in e {
                put(&mut b, "int", x);
            }
            if ascii {
                b.push(b'\n');
            }
        }
        b
    }

    /// The fast path's result (which must take the file) and the generic path's.
    fn both(bytes: &[u8], what: &str) -> (Result<MeshFile>, Result<MeshFile>) {
        let path = Path::new("t.ply");
        let h = read_header(path, bytes).unwrap();
        let data = &bytes[h.data_start..];
        let w = header_warnings(path, &h);
        let fast = load(path, &h.header, data, 1000, w.clone(), &Progress::hidden())
            .unwrap_or_else(|| {
                let e = load_generic(path, &h.header, data, 1000, Warnings::default());
                panic!("the fast path does not take {what}: {:?}", e.err())
            });
        (fast, load_generic(path, &h.header, data, 1000, w))
    }

    /// What `load_ply` (fast path, then fallback) gives, against the generic path alone,
    /// as comparable text.
    fn same_as_generic(bytes: &[u8]) -> (String, String) {
        let path = Path::new("t.ply");
        let show = |r: Result<MeshFile>| match r {
            Ok(f) => format!(
                "{:?} {:?} {}",
                f.parts[0].mesh, f.parts[0].origin, f.warnings
            ),
            Err(e) => e.to_string(),
        };
        let generic = read_header(path, bytes).and_then(|h| {
            check_budget(path, &h, 1000)?;
            let w = header_warnings(path, &h);
            load_generic(
                path,
                &h.header,
                bytes.get(h.data_start..).unwrap_or_default(),
                1000,
                w,
            )
        });
        (show(load_ply(path, bytes, 1000)), show(generic))
    }

    fn assert_same(bytes: &[u8], what: &str) {
        let (fast, generic) = both(bytes, what);
        let (fast, generic) = (fast.unwrap(), generic.unwrap());
        assert_eq!(fast.parts[0].mesh, generic.parts[0].mesh, "{what}");
        assert_eq!(fast.parts[0].origin, generic.parts[0].origin, "{what}");
        assert_eq!(fast.warnings, generic.warnings, "{what}");
    }

    /// Properties as `(type, name)`.
    type Props<'a> = Vec<(&'a str, &'a str)>;

    const FORMATS: [&str; 3] = ["ascii", "binary_little_endian", "binary_big_endian"];

    /// Five vertices far from the origin (a pentagon, concave), faces of every kind.
    fn rows(n: usize) -> Vec<Vec<f64>> {
        let pts = [[2.0, 1.0], [0.5, 1.0], [0.0, 2.0], [0.0, 0.0], [1.0, 0.0]];
        pts.iter()
            .enumerate()
            .map(|(k, p)| {
                let mut r = vec![1000.0 + p[0] + 1e-9, 2e6 + p[1], -3.25, 0.0, 0.0, 1.0];
                r.extend([k as f64 * 50.0, 255.0, 0.0, 0.25 * k as f64, 0.5, 9.0]);
                r.truncate(n);
                r
            })
            .collect()
    }

    fn faces() -> Vec<Vec<i64>> {
        vec![
            vec![0, 1, 2, 3],    // concave quad, ear-clipped
            vec![3, 4, 0],       // a triangle
            vec![0, 3, 9],       // out of range
            vec![1, 1, 2],       // a vertex twice
            vec![0, 1],          // too few
            vec![0, 1, 2, 3, 4], // pentagon
            vec![4, 2, 4, 1],    // a vertex twice, in a quad
            vec![-1, 0, 1],      // negative
        ]
    }

    #[test]
    fn the_fast_path_gives_the_generic_mesh_for_every_layout() {
        let full: [(&str, &str); 12] = [
            ("double", "x"),
            ("double", "y"),
            ("float", "z"),
            ("float", "nx"),
            ("float", "ny"),
            ("float", "nz"),
            ("uchar", "red"),
            ("uchar", "green"),
            ("uchar", "blue"),
            ("float", "s"),
            ("float", "t"),
            ("float", "quality"),
        ];
        let layouts: Vec<(Props, Props)> = vec![
            (full.to_vec(), vec![("list uchar int", "vertex_indices")]),
            (
                full[..9].to_vec(),
                vec![
                    ("uchar", "flags"),
                    ("list ushort uint", "vertex_index"),
                    ("list uchar float", "texcoord"),
                ],
            ),
            (
                vec![
                    ("float", "x"),
                    ("float", "y"),
                    ("float", "z"),
                    ("float", "red"),
                    ("float", "green"),
                    ("float", "blue"),
                ],
                vec![("list char short", "vertex_indices"), ("int", "material")],
            ),
            (
                vec![
                    ("int", "x"),
                    ("short", "y"),
                    ("uint", "z"),
                    ("ushort", "red"),
                    ("ushort", "green"),
                    ("ushort", "blue"),
                    ("double", "u"),
                    ("double", "v"),
                ],
                vec![("list int uchar", "vertex_indices")],
            ),
            (
                // Colours of a type that is no colour: none; texcoords missing one half.
                vec![
                    ("float", "x"),
                    ("float", "y"),
                    ("float", "z"),
                    ("int", "red"),
                    ("int", "green"),
                    ("int", "blue"),
                    ("float", "u"),
                ],
                vec![("list uchar uint", "vertex_indices")],
            ),
        ];
        for (k, (vprops, fprops)) in layouts.iter().enumerate() {
            let rows: Vec<Vec<f64>> = rows(12)
                .into_iter()
                .map(|r| match k {
                    2 => vec![r[0], r[1], r[2], 0.25, 0.5, 1.0],
                    3 => vec![
                        r[0].round(),
                        -(r[1] - 2e6).round(),
                        3.0,
                        0.0,
                        65535.0,
                        1000.0,
                        0.125,
                        0.75,
                    ],
                    4 => vec![r[0], r[1], r[2], 1.0, 2.0, 3.0, 0.5],
                    _ => r[..vprops.len()].to_vec(),
                })
                .collect();
            // Negative indices do not fit an unsigned list (nor parse as one in ASCII).
            let unsigned = fprops.iter().any(|(t, n)| {
                n.starts_with("vertex_ind")
                    && t.split(' ').nth(2).is_some_and(|i| i.starts_with('u'))
            });
            let faces: Vec<Vec<i64>> = faces()
                .into_iter()
                .filter(|f| !unsigned || f.iter().all(|&i| i >= 0))
                .collect();
            for format in FORMATS {
                let bytes = write(format, vprops, &rows, fprops, &faces);
                assert_same(&bytes, &format!("layout {k}, {format}"));
            }
        }
        for format in FORMATS {
            assert_same(
                &sphere_ply(&triangles(), format),
                &format!("sphere, {format}"),
            );
        }
        // The layouts read as meant (guards the writer): colours, texcoords, warnings.
        let bytes = write(
            "binary_little_endian",
            &full,
            &rows(12),
            &layouts[0].1,
            &faces(),
        );
        let f = load_ply(Path::new("t.ply"), &bytes, 1000).unwrap();
        let m = &f.parts[0].mesh;
        assert_eq!(
            m.colors.as_ref().unwrap()[1],
            Vec3::new(50.0 / 255.0, 1.0, 0.0)
        );
        assert_eq!(m.texcoords.as_ref().unwrap()[2], Vec2::new(0.5, 0.5));
        assert_eq!(m.triangle_count(), 2 + 1 + 3);
        let invalid = f
            .warnings
            .0
            .iter()
            .find(|w| w.kind == crate::scene::WarningKind::InvalidFace)
            .unwrap();
        assert_eq!(invalid.count, 5, "{}", f.warnings);
    }

    #[test]
    fn truncated_and_garbled_files_give_what_the_generic_path_gives() {
        let mut seeds: Vec<Vec<u8>> = FORMATS
            .iter()
            .map(|f| sphere_ply(&triangles()[..4], f))
            .collect();
        let props = [
            ("float", "x"),
            ("float", "y"),
            ("float", "z"),
            ("uchar", "red"),
            ("uchar", "green"),
            ("uchar", "blue"),
        ];
        let rows: Vec<Vec<f64>> = rows(12)
            .into_iter()
            .map(|r| vec![r[0], r[1], r[2], r[6], r[7], r[8]])
            .collect();
        for format in FORMATS {
            seeds.push(write(
                format,
                &props,
                &rows,
                &[("list uchar int", "vertex_indices")],
                &faces(),
            ));
        }
        let mut state = 0x2545_F491_4F6C_DD1Du64;
        let mut rand = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            state
        };
        for seed in &seeds {
            let start = read_header(Path::new("t.ply"), seed).unwrap().data_start;
            for len in start..seed.len() {
                let (a, b) = same_as_generic(&seed[..len]);
                assert_eq!(a, b, "cut at {len}");
            }
            for _ in 0..300 {
                let mut bytes = seed.clone();
                for _ in 0..1 + rand() % 4 {
                    let at = start + (rand() as usize) % (bytes.len() - start);
                    bytes[at] = match rand() % 4 {
                        0 => b" 0123456789-.e\n\r\t"[(rand() % 17) as usize],
                        1 => 0xFF,
                        2 => 0x80,
                        _ => rand() as u8,
                    };
                }
                let (a, b) = same_as_generic(&bytes);
                assert_eq!(a, b, "{:?}", String::from_utf8_lossy(&bytes[start..]));
            }
        }
    }

    #[test]
    fn non_finite_and_odd_files_fall_back_to_the_generic_path() {
        let path = Path::new("t.ply");
        let props = [("float", "x"), ("float", "y"), ("float", "z")];
        let mut r = rows(3);
        r[2][1] = f64::NAN;
        let nan = write(
            "binary_little_endian",
            &props,
            &r,
            &[("list uchar int", "vertex_indices")],
            &faces(),
        );
        let e = load_ply(path, &nan, 1000).unwrap_err().to_string();
        assert!(e.contains("vertex 2: a coordinate is not finite"), "{e}");
        // A list as a coordinate, and a face element before the vertices: the generic path.
        let odd = b"ply\nformat ascii 1.0\nelement face 1\nproperty list uchar int vertex_indices\n\
                    element vertex 3\nproperty float x\nproperty float y\nproperty float z\nend_header\n\
                    3 0 1 2\n0 0 0\n1 0 0\n0 1 0\n";
        let h = read_header(path, odd).unwrap();
        assert!(
            load(
                path,
                &h.header,
                &odd[h.data_start..],
                10,
                Warnings::default(),
                &Progress::hidden()
            )
            .is_none()
        );
        assert_eq!(
            load_ply(path, odd, 10).unwrap().parts[0]
                .mesh
                .triangle_count(),
            1
        );
    }

    #[test]
    fn a_header_over_the_budget_is_refused_before_the_data_is_read() {
        let dir = super::super::test_util::temp_dir("ply-budget");
        for (name, magic, count) in [
            ("big.ply", "ply", "1000000000"),
            ("upper.ply", "PLY", "5000"),
        ] {
            let path = dir.join(name);
            let header = format!(
                "{magic}\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n\
                 property float y\nproperty float z\nelement face {count}\n\
                 property list uchar int vertex_indices\nend_header\n"
            );
            std::fs::write(&path, header).unwrap();
            // A huge tail (sparse on disk): reading it would take a second and 1.5 GB.
            let f = std::fs::OpenOptions::new().write(true).open(&path).unwrap();
            f.set_len(1_500_000_000).unwrap();
            drop(f);
            let before = crate::files::counter::bytes_read();
            let e = super::super::load_mesh_file(&path, 1000, crate::scene::MeshNormals::File)
                .unwrap_err()
                .to_string();
            let read = crate::files::counter::bytes_read() - before;
            assert!(
                e.contains(name) && e.contains(&format!("{count} faces exceed the limit of 1000")),
                "{e}"
            );
            assert!(
                read <= super::super::ply::HEADER_SEARCH as u64,
                "{read} bytes read"
            );
        }
        // The count alone, with no data after the header: the budget, not a truncation.
        let path = dir.join("empty.ply");
        std::fs::write(&path, "ply\nformat ascii 1.0\nelement face 1000000000\nproperty list uchar int vertex_indices\nend_header\n").unwrap();
        let e = super::super::load_mesh_file(&path, 1000, crate::scene::MeshNormals::File)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("1000000000 faces exceed the limit of 1000"),
            "{e}"
        );
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn an_upper_case_magic_line_is_read_with_a_warning() {
        let lower = sphere_ply(&triangles(), "binary_little_endian");
        let mut upper = lower.clone();
        upper[..3].copy_from_slice(b"PLY");
        let path = Path::new("t.ply");
        let (a, b) = (
            load_ply(path, &lower, 1000).unwrap(),
            load_ply(path, &upper, 1000).unwrap(),
        );
        assert_eq!(a.parts[0].mesh, b.parts[0].mesh);
        assert!(a.warnings.is_empty(), "{}", a.warnings);
        assert_eq!(b.warnings.0.len(), 1);
        assert_eq!(
            b.warnings.0[0].kind,
            crate::scene::WarningKind::PlyMagicCase
        );
        assert!(super::super::ply::is_ply(b"Ply\r\nformat"));
        assert!(!super::super::ply::is_ply(b"plyx\n"));
    }

    #[test]
    fn numbers_parse_as_rust_parses_them() {
        for t in [
            "0",
            "-0",
            "1",
            "0.5",
            "-12.25",
            "3.1415927",
            "16777215",
            "16777217",
            "0.1",
            "1e5",
            "2.5E-3",
            "+7",
            "0.0000001",
            "123456.7",
            "9999999.9",
        ] {
            let b = t.as_bytes();
            assert!(is_number(b), "{t}");
            assert_eq!(
                Ty::F32.parse(b),
                Some(f64::from(t.parse::<f32>().unwrap())),
                "{t}"
            );
            assert_eq!(Ty::F64.parse(b), Some(t.parse::<f64>().unwrap()), "{t}");
        }
        for t in [
            ".5", "5.", "1e", "--1", "1.2.3", "nan", "inf", "0x10", "1,5", "",
        ] {
            assert!(!is_number(t.as_bytes()), "{t}");
        }
        assert_eq!(Ty::U8.parse(b"256"), None);
        assert_eq!(Ty::U8.parse(b"-1"), None);
        assert_eq!(Ty::I32.parse(b"1.5"), None);
        assert_eq!(Ty::I8.parse(b"-128"), Some(-128.0));
    }
}
