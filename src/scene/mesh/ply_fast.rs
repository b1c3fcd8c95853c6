//! PLY data decoded straight from the bytes, for the common layouts: a vertex element of
//! scalar properties (any type) and a face element with one index list (and maybe other
//! properties), binary (rows at fixed offsets, no allocation per element) or ASCII (lines
//! split on blanks over the byte slice, no allocation per token).
//!
//! [`load`] gives `None` for anything it does not take — a vertex property that is a list,
//! an index list of floats, a face element before the vertices, and any malformed or
//! truncated data, a non-finite coordinate included — and the caller then reads the file
//! with `ply-rs-bw`, so that errors and odd files are what they always were. What it does
//! take gives the mesh and warnings `ply-rs-bw`'s path gives (the tests compare them).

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
                                if let Err(e) = r {
                                    return Some(Err(e));
                                }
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
    let (columns, indices) = (columns?, indices?);
    Some(finish(path, columns, indices, warnings))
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
                        let Some(ct) = count else {
                            t.value(item)?;
                            continue;
                        };
                        let n = std::str::from_utf8(t.next()?).ok()?.parse::<usize>().ok()?;
                        let _ = ct;
                        list.clear();
                        for _ in 0..n {
                            let v = t.value(item)?;
                            if is_indices {
                                list.push(v as i64);
                            }
                        }
                        if is_indices && let Err(e) = faces.polygon(&list, &mut warnings) {
                            return Some(Err(e));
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
    let (columns, indices) = (columns?, indices?);
    Some(finish(path, columns, indices, warnings))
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
