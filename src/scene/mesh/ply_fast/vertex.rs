//! The vertex element for the fast path: [`VertexPlan`] maps its properties to the
//! position, normal, colour and texture-coordinate slots (with each property's offset in a
//! binary row), and [`ColumnsBuilder`] fills the mesh's columns one vertex at a time,
//! whichever encoding the values come from.

use glam::{DVec3, Vec2, Vec3};
use ply_rs_bw::ply::{ElementDef, PropertyType};

use super::super::obj::local_origin;
use super::super::ply::Columns;
use super::scalar::Ty;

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
pub(super) struct VertexPlan {
    pub(super) types: Vec<Ty>,
    pub(super) offsets: Vec<usize>,
    pub(super) row: usize,
    slots: [Option<(usize, Ty)>; SLOTS],
    normals: bool,
    colors: bool,
    texcoords: bool,
}

impl VertexPlan {
    pub(super) fn new(def: &ElementDef) -> Option<Self> {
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
pub(super) struct ColumnsBuilder {
    positions: Vec<Vec3>,
    origin: DVec3,
    normals: Option<Vec<Vec3>>,
    colors: Option<Vec<Vec3>>,
    texcoords: Option<Vec<Vec2>>,
}

impl ColumnsBuilder {
    pub(super) fn new(plan: &VertexPlan, count: usize) -> Self {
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
    pub(super) fn push(&mut self, plan: &VertexPlan, get: impl Fn(usize, Ty) -> f64) -> bool {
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

    pub(super) fn finish(self) -> Columns {
        Columns {
            positions: self.positions,
            origin: self.origin,
            normals: self.normals,
            colors: self.colors,
            texcoords: self.texcoords,
        }
    }
}
