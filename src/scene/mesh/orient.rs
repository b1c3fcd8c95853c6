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
//! - Where, after that, the triangles whose three corners all carry normals against the
//!   triangle's own (outward) winding make up more than [`AGAINST_SHARE`] of the closed
//!   mesh's area, the normals are recomputed from the winding (smooth): such a triangle
//!   is lit from inside whatever side it is seen from, and no smoothing of a closed
//!   surface gives one (a vertex normal averaged from its faces stays within 90 degrees of
//!   each; a crease's normals are its faces'). A tetrahedron whose vertex normals point
//!   away from its slanted face drew that face black.
//! - An open mesh has no outside: its winding and normals are kept as the file has them.
//!
//! The volume is one sign for the whole mesh: a hollow solid (an inner shell wound towards
//! the cavity) is right as it is; two separate bodies of one mesh, one of them inside out,
//! are judged by the larger. Normals that the winding alone made (a file without any) are
//! flipped with it and not warned as the file's.
//!
//! Cost: one parallel pass over the triangles (the volume, and each corner's normal
//! against its triangle's winding) when nothing is to be corrected; the per-vertex sums
//! and the closed-mesh test (a weld of the positions) only when that pass finds something.

use std::path::Path;

use glam::{DVec3, Vec3};
use rayon::prelude::*;

use super::Mesh;
use crate::scene::skip::is_closed;
use crate::scene::warnings::{LoadWarning, WarningKind, Warnings};

/// The share of a closed mesh's area above which triangles lit from inside (all three
/// normals against their own winding) make the normals be recomputed from the winding.
pub(crate) const AGAINST_SHARE: f64 = 0.01;

/// Reverses every triangle's winding (its second and third corners swapped).
fn reverse_winding(indices: &mut [u32]) {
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
    /// The vertex normals judged (the nonzero ones) in a mesh that is closed or has
    /// nothing to correct (an open mesh judges none): the share's denominator.
    pub judged: usize,
    /// The share of the area lit from inside (every corner's normal against its triangle)
    /// when above [`AGAINST_SHARE`], so that the normals were recomputed from the winding.
    pub recomputed: Option<f64>,
}

/// Six times the enclosed volume (f64, the corners relative to the first vertex: the same
/// sum from any point for a closed mesh, with less cancellation) and how many of the
/// triangles' corners carry a normal against the triangle's winding; in parallel over
/// blocks of triangles, summed in order.
fn survey(mesh: &Mesh) -> (f64, usize) {
    let (p, normals) = (&mesh.positions, &mesh.normals);
    let o = p.first().map_or(DVec3::ZERO, |v| v.as_dvec3());
    let whole = &mesh.indices[..mesh.indices.len() / 3 * 3];
    let blocks: Vec<(f64, usize)> = whole
        .par_chunks(3 * 8192)
        .map(|block| {
            let (mut volume6, mut against) = (0.0f64, 0usize);
            for t in block.chunks_exact(3) {
                let [a, b, c] = [0, 1, 2].map(|k| t[k] as usize);
                let (Some(&p0), Some(&p1), Some(&p2)) = (p.get(a), p.get(b), p.get(c)) else {
                    continue;
                };
                let w = (p1 - p0).cross(p2 - p0);
                let [q0, q1, q2] = [p0, p1, p2].map(|v| v.as_dvec3() - o);
                volume6 += q0.dot(q1.cross(q2));
                against += [a, b, c]
                    .iter()
                    .filter(|&&i| normals.get(i).is_some_and(|n| n.dot(w) < 0.0))
                    .count();
            }
            (volume6, against)
        })
        .collect();
    blocks
        .iter()
        .fold((0.0, 0), |(v, n), &(bv, bn)| (v + bv, n + bn))
}

/// Checks `mesh`'s winding and vertex normals against its outside and corrects them (see
/// the module documentation).
///
/// First one parallel pass ([`survey`]): when the volume is positive and no corner's
/// normal is against its triangle, no vertex normal is against the sum of its triangles
/// either, and nothing is done. Otherwise each vertex's area-weighted winding normal is
/// summed and the mesh tested for closedness.
pub(crate) fn correct(mesh: &mut Mesh) -> Correction {
    let n = mesh.positions.len();
    if mesh.normals.len() != n {
        return Correction::default();
    }
    let (volume6, against) = survey(mesh);
    if !(volume6.is_finite() && volume6 != 0.0) {
        return Correction::default();
    }
    let judged = mesh
        .normals
        .par_iter()
        .filter(|v| **v != Vec3::ZERO)
        .count();
    if against == 0 && volume6 > 0.0 {
        return Correction {
            judged,
            ..Correction::default()
        };
    }
    let mut sums = vec![Vec3::ZERO; n];
    for [a, b, c] in mesh.triangles() {
        let (p0, p1, p2) = (mesh.positions[a], mesh.positions[b], mesh.positions[c]);
        let w = (p1 - p0).cross(p2 - p0);
        sums[a] += w;
        sums[b] += w;
        sums[c] += w;
    }
    let out = if volume6 > 0.0 { 1.0f32 } else { -1.0 };
    // The vertices whose normal points against the outside, and whether every normal is
    // the winding's own smooth one (bit for bit what compute_smooth_normals gives).
    let mut inward = Vec::new();
    let mut own = true;
    for (i, (&nv, &s)) in mesh.normals.iter().zip(&sums).enumerate() {
        own &= nv == s.normalize_or_zero();
        if nv.dot(s) * out < 0.0 {
            inward.push(i as u32);
        }
    }
    drop(sums);
    // Nothing to flip or reverse: only a surface lit from inside is left to correct.
    if inward.is_empty() && out > 0.0 && (own || lit_from_inside(mesh) <= AGAINST_SHARE) {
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
    let share = lit_from_inside(mesh);
    if share > AGAINST_SHARE && !own {
        mesh.compute_smooth_normals();
        done.recomputed = Some(share);
        // The recomputed normals replace the flips.
        done.flipped = 0;
    }
    done
}

/// The share of `mesh`'s area in triangles whose three corners all carry a normal against
/// the triangle's winding (a negative dot product): lit from inside.
fn lit_from_inside(mesh: &Mesh) -> f64 {
    let (p, normals) = (&mesh.positions, &mesh.normals);
    let (mut against, mut total) = (0.0f64, 0.0f64);
    for [a, b, c] in mesh.triangles() {
        let w = (p[b] - p[a]).cross(p[c] - p[a]);
        let area = f64::from(w.length());
        if !area.is_finite() {
            continue;
        }
        total += area;
        if [a, b, c].iter().all(|&i| normals[i].dot(w) < 0.0) {
            against += area;
        }
    }
    if total > 0.0 { against / total } else { 0.0 }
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
    let recomputed: Vec<f64> = done.iter().filter_map(|c| c.recomputed).collect();
    if let Some(worst) = recomputed.iter().copied().reduce(f64::max) {
        let parts = if done.len() > 1 {
            format!(" in {} of {} parts", recomputed.len(), done.len())
        } else {
            String::new()
        };
        warnings.0.push(LoadWarning {
            file: path.to_path_buf(),
            kind: WarningKind::VertexNormalsAgainstFaces,
            count: recomputed.len(),
            first_line: None,
            detail: format!("{:.1}% of the surface{parts}", 100.0 * worst),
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lab::bench::meshgen::{Format, SphereGrid, write_sphere};
    use crate::scene::mesh::{MeshNormals, load_mesh_file};
    use std::time::{Duration, Instant};

    /// `cargo test --release --lib -- --ignored auto_normals_timings --nocapture`: what the
    /// check costs on the 2,000,000-triangle sphere of `bench --suite meshes` (outward
    /// normals: nothing to correct), as PLY, STL and OBJ: the load with `file` and with
    /// `auto` taking turns, best of 5 each, and the check alone on the loaded mesh.
    #[test]
    #[ignore]
    fn auto_normals_timings() {
        let dir = super::super::test_util::temp_dir("auto-timings");
        let sphere = SphereGrid::for_triangles(2_000_000);
        for format in Format::ALL {
            let path = dir.join(format!("sphere-2m.{}", format.ext()));
            write_sphere(&path, sphere, format).unwrap();
            let time = |mode| {
                let t = Instant::now();
                let file = load_mesh_file(&path, 1 << 24, mode).unwrap();
                (t.elapsed(), file)
            };
            let (mut file_best, mut auto_best) = (Duration::MAX, Duration::MAX);
            for _ in 0..5 {
                file_best = file_best.min(time(MeshNormals::File).0);
                let (t, loaded) = time(MeshNormals::Auto);
                auto_best = auto_best.min(t);
                assert!(loaded.warnings.is_empty(), "{}", loaded.warnings);
            }
            let mesh = time(MeshNormals::File).1.parts[0].mesh.clone();
            // STL's check rides on its reading (stl.rs): only the others call `correct`.
            let check = (0..if format == Format::Stl { 0 } else { 5 })
                .map(|_| {
                    let mut m = mesh.clone();
                    let t = Instant::now();
                    assert_eq!(correct(&mut m).flipped, 0);
                    t.elapsed()
                })
                .min()
                .unwrap_or_default();
            println!(
                "{format}: {} triangles, {} vertices: load file {file_best:.1?}, auto \
                 {auto_best:.1?}; the check alone {check:.1?}",
                mesh.triangle_count(),
                mesh.positions.len()
            );
            let _ = std::fs::remove_file(&path);
        }
        let _ = std::fs::remove_dir_all(&dir);
    }
}
