//! `[import] normals = "auto"` for meshes with vertex normals (OBJ `vn`, PLY `nx ny nz`,
//! or smooth ones computed where the file has none): the normals and the winding checked
//! against the outside of a closed mesh, and corrected, each correction warned once with
//! its share. STL facet normals are checked as they are read ([`super::stl`]).
//!
//! The outside: for a closed mesh ([`is_closed`]: every edge once each way, so the winding
//! is consistent) the sign of the enclosed volume, `sum p0 . (p1 x p2) / 6` over the
//! triangles, says whether the winding faces out (positive) or in (negative). A vertex's
//! outward direction is then its area-weighted winding normal (the sum of its triangles'
//! `(p1 - p0) x (p2 - p0)`, as [`Mesh::compute_smooth_normals`] adds them) times that sign.
//!
//! - A closed mesh wound inside out has every triangle's winding reversed: the normals
//!   say nothing about the winding, and back-face culling (closed meshes are culled) would
//!   otherwise draw the inner side of the far walls and hide the near ones.
//! - A vertex normal that points against its outward direction (a negative dot product) is
//!   flipped, not recomputed: the file's smoothing (creases, custom normals) is kept and
//!   only the side is changed; a normal that points out is left alone.
//! - An open mesh has no outside: its winding and normals are kept as the file has them.
//!
//! The volume is one sign for the whole mesh: a hollow solid (an inner shell wound towards
//! the cavity) is right as it is; two separate bodies of one mesh, one of them inside out,
//! are judged by the larger. Normals that the winding alone made (a file without any) are
//! flipped with it and not warned as the file's.
//!
//! Cost: one pass over the triangles (the sums and the volume) and one over the vertices;
//! the closed-mesh test (a weld of the positions) only when that pass finds something to
//! correct.

use std::path::Path;

use glam::{DVec3, Vec3};

use super::Mesh;
use crate::scene::skip::is_closed;
use crate::scene::warnings::{LoadWarning, WarningKind, Warnings};

/// Reverses every triangle's winding (its second and third corners swapped).
pub(crate) fn reverse_winding(indices: &mut [u32]) {
    for t in indices.chunks_exact_mut(3) {
        t.swap(1, 2);
    }
}

/// What [`correct`] found and did in one mesh; [`warn`] sums them over a file's parts.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct Correction {
    /// The triangles whose winding was reversed: all of a closed mesh wound inside out.
    pub reversed: usize,
    /// Six times the enclosed volume, when the winding was reversed (negative).
    pub volume6: f64,
    /// Whether the normals are the winding's own smooth ones, bit for bit (a file without
    /// normals, or one whose normals are its faces'), so that their flips are the
    /// winding's and not warned as the file's.
    pub own: bool,
    /// The vertex normals that pointed into the closed mesh, and so were flipped.
    pub flipped: usize,
    /// The vertices judged: a nonzero normal and a nonzero winding normal, in a mesh that
    /// is closed or has nothing to correct (an open mesh judges none).
    pub judged: usize,
}

/// Checks `mesh`'s winding and vertex normals against its outside and corrects them (see
/// the module documentation).
pub(crate) fn correct(mesh: &mut Mesh) -> Correction {
    let n = mesh.positions.len();
    let mut sums = vec![Vec3::ZERO; n];
    let o = mesh.positions.first().map_or(DVec3::ZERO, |p| p.as_dvec3());
    let mut volume6 = 0.0f64;
    for [a, b, c] in mesh.triangles() {
        let (p0, p1, p2) = (mesh.positions[a], mesh.positions[b], mesh.positions[c]);
        let w = (p1 - p0).cross(p2 - p0);
        sums[a] += w;
        sums[b] += w;
        sums[c] += w;
        let [q0, q1, q2] = [p0, p1, p2].map(|p| p.as_dvec3() - o);
        volume6 += q0.dot(q1.cross(q2));
    }
    if !(volume6.is_finite() && volume6 != 0.0) || mesh.normals.len() != n {
        return Correction::default();
    }
    let out = if volume6 > 0.0 { 1.0f32 } else { -1.0 };
    // The vertices whose normal points against the outside, and whether every normal is
    // the winding's own smooth one (bit for bit what compute_smooth_normals gives).
    let mut inward = Vec::new();
    let mut judged = 0usize;
    let mut own = true;
    for (i, (&nv, &s)) in mesh.normals.iter().zip(&sums).enumerate() {
        own &= nv == s.normalize_or_zero();
        if nv == Vec3::ZERO || s == Vec3::ZERO {
            continue;
        }
        judged += 1;
        if nv.dot(s) * out < 0.0 {
            inward.push(i as u32);
        }
    }
    drop(sums);
    if inward.is_empty() && out > 0.0 {
        return Correction {
            judged,
            ..Correction::default()
        };
    }
    if !is_closed(mesh) {
        return Correction::default();
    }
    let mut done = Correction {
        own,
        flipped: inward.len(),
        judged,
        ..Correction::default()
    };
    if out < 0.0 {
        reverse_winding(&mut mesh.indices);
        done.reversed = mesh.triangle_count();
        done.volume6 = volume6;
    }
    for &i in &inward {
        let v = &mut mesh.normals[i as usize];
        *v = -*v;
    }
    done
}

/// Warns once per kind for a file (`path`) whose parts [`correct`] did `done`: the
/// reversed windings, and the file's normals that were flipped with their share (normals
/// the loader computed from an inside-out winding are not the file's: their flips are
/// said with the winding's).
pub(crate) fn warn(path: &Path, done: &[Correction], warnings: &mut Warnings) {
    let reversed: Vec<&Correction> = done.iter().filter(|c| c.reversed > 0).collect();
    if !reversed.is_empty() {
        let triangles: usize = reversed.iter().map(|c| c.reversed).sum();
        let whose = if let [one] = reversed[..] {
            format!(
                "all {triangles} triangles; enclosed volume {:.4e}",
                one.volume6 / 6.0
            )
        } else {
            format!(
                "{triangles} triangles in {} of {} parts",
                reversed.len(),
                done.len()
            )
        };
        let own = if reversed.iter().all(|c| c.own) {
            "; the vertex normals, which follow the winding, flipped with it"
        } else {
            ""
        };
        warnings.0.push(LoadWarning {
            file: path.to_path_buf(),
            kind: WarningKind::InsideOutWinding,
            count: triangles,
            first_line: None,
            detail: format!("{whose}{own}"),
        });
    }
    let flipped: usize = done.iter().filter(|c| !c.own).map(|c| c.flipped).sum();
    let judged: usize = done.iter().filter(|c| !c.own).map(|c| c.judged).sum();
    if flipped > 0 {
        warnings.0.push(LoadWarning {
            file: path.to_path_buf(),
            kind: WarningKind::VertexNormalsInward,
            count: flipped,
            first_line: None,
            detail: format!(
                "{flipped} of {judged} vertex normals ({:.1}%)",
                100.0 * flipped as f64 / judged as f64
            ),
        });
    }
}
