//! What a scene draws, as points: every object's vertices that its triangles use (all of
//! them for a mesh without triangles, a point cloud), moved by the object's model matrix,
//! in f64. The up-axis decision ([`crate::scene::up`]) and the camera fit
//! ([`crate::scene::fit`]) are taken over these, so that a vertex no face uses (a stray
//! point, a vertex of a skipped line) neither moves nor grows the frame.
//!
//! The passes run over the meshes' own arrays (nothing is copied), split over rayon's
//! threads in chunks for large meshes.

use glam::{DMat4, DVec3};
use rayon::prelude::*;

use crate::scene::load::LoadedObject;
use crate::scene::mesh::Mesh;

/// Vertices per chunk of a parallel pass.
const CHUNK: usize = 1 << 16;

/// One mesh of [`Drawn`]: its vertices, the transform to world space and, where some
/// vertex is used by no triangle, which ones are.
struct Part<'a> {
    mesh: &'a Mesh,
    model: DMat4,
    used: Option<Vec<bool>>,
}

/// The drawn vertices of a set of meshes (see the module's docs).
pub(crate) struct Drawn<'a> {
    parts: Vec<Part<'a>>,
    /// [`Drawn::bounds`], once computed.
    bounds: std::sync::OnceLock<Option<(DVec3, DVec3)>>,
}

impl<'a> Drawn<'a> {
    /// The drawn vertices of `meshes`, each with its model matrix.
    pub(crate) fn new(meshes: impl IntoIterator<Item = (&'a Mesh, DMat4)>) -> Self {
        let parts = meshes
            .into_iter()
            .filter(|(m, _)| !m.positions.is_empty())
            .map(|(mesh, model)| Part {
                mesh,
                model,
                used: used_vertices(mesh),
            })
            .collect();
        Drawn {
            parts,
            bounds: std::sync::OnceLock::new(),
        }
    }

    /// The drawn vertices of a loaded scene's objects.
    pub(crate) fn of_objects(objects: &'a [LoadedObject]) -> Self {
        Self::new(objects.iter().map(|o| (&*o.mesh, o.model)))
    }

    /// Whether nothing is drawn (no object has a vertex a triangle uses).
    pub(crate) fn is_empty(&self) -> bool {
        self.parts.is_empty()
    }

    /// How many triangles [`Drawn::fold_triangles_along`] visits.
    pub(crate) fn triangle_count(&self) -> usize {
        self.parts.iter().map(|p| p.mesh.indices.len() / 3).sum()
    }

    /// Folds every drawn vertex into an accumulator, by its coordinates along `axes`
    /// (world space: `p . axes[k]` for the vertex `p` moved by its model matrix): `step`
    /// adds one vertex, `merge` joins two accumulators (the passes run in parallel chunks,
    /// so `step` and `merge` must not depend on the order).
    ///
    /// The vertices are not moved: each axis is moved into the mesh's object space instead
    /// (`p . a` of the moved `p` is `p' . (L^T a) + t . a` for a model matrix of linear part
    /// `L` and translation `t`), so a pass costs a few multiply-adds per vertex and axis.
    pub(crate) fn fold_along<const K: usize, A: Send>(
        &self,
        axes: [DVec3; K],
        init: impl Fn() -> A + Sync + Send,
        step: impl Fn(&mut A, [f64; K]) + Sync + Send,
        merge: impl Fn(A, A) -> A + Sync + Send,
    ) -> A {
        let mut total = init();
        for part in &self.parts {
            let (local, offset) = part.axes(axes);
            let used = part.used.as_deref();
            let chunk = |(c, ps): (usize, &[glam::Vec3])| {
                let mut acc = init();
                let base = c * CHUNK;
                for (i, p) in ps.iter().enumerate() {
                    if used.is_none_or(|u| u[base + i]) {
                        let p = p.as_dvec3();
                        step(
                            &mut acc,
                            std::array::from_fn(|k| p.dot(local[k]) + offset[k]),
                        );
                    }
                }
                acc
            };
            let positions = &part.mesh.positions;
            let acc = if positions.len() > CHUNK {
                positions
                    .par_chunks(CHUNK)
                    .enumerate()
                    .map(chunk)
                    .reduce(&init, &merge)
            } else {
                chunk((0, positions))
            };
            total = merge(total, acc);
        }
        total
    }

    /// Folds every drawn triangle, as [`Drawn::fold_along`] does vertices: `step` gets a
    /// function giving a corner's (0, 1, 2) coordinates along `axes`, and one giving the
    /// corners in world space, each computed only when called (a test on one corner can
    /// spare the others). Point clouds have none.
    pub(crate) fn fold_triangles_along<const K: usize, A: Send>(
        &self,
        axes: [DVec3; K],
        init: impl Fn() -> A + Sync + Send,
        step: impl Fn(&mut A, &dyn Fn(usize) -> [f64; K], &dyn Fn() -> [DVec3; 3]) + Sync + Send,
        merge: impl Fn(A, A) -> A + Sync + Send,
    ) -> A {
        let mut total = init();
        for part in &self.parts {
            let (local, offset) = part.axes(axes);
            let (positions, model) = (&part.mesh.positions, part.model);
            let n = positions.len();
            let acc = part
                .mesh
                .indices
                .par_chunks(3 * CHUNK)
                .map(|ix| {
                    let mut acc = init();
                    for t in ix.chunks_exact(3) {
                        let corners = [t[0], t[1], t[2]].map(|i| i as usize);
                        if corners.iter().any(|&i| i >= n) {
                            continue;
                        }
                        let along = |c: usize| {
                            let p = positions[corners[c]].as_dvec3();
                            std::array::from_fn(|k| p.dot(local[k]) + offset[k])
                        };
                        let world =
                            || corners.map(|i| model.transform_point3(positions[i].as_dvec3()));
                        step(&mut acc, &along, &world);
                    }
                    acc
                })
                .reduce(&init, &merge);
            total = merge(total, acc);
        }
        total
    }

    /// The axis-aligned bounds `(min, max)` of the drawn vertices; `None` when nothing is
    /// drawn. Computed once.
    pub(crate) fn bounds(&self) -> Option<(DVec3, DVec3)> {
        *self.bounds.get_or_init(|| self.compute_bounds())
    }

    /// The coordinates of the drawn vertices along `axes`, least and largest, where each
    /// axis is a world axis or its opposite (from [`Drawn::bounds`], no pass); `None` when
    /// one is not.
    pub(crate) fn extents_along_world_axes<const K: usize>(
        &self,
        axes: [DVec3; K],
    ) -> Option<([f64; K], [f64; K])> {
        let signed = axes.map(|a| {
            let i = (0..3).find(|&i| a[i].abs() == 1.0)?;
            (a.abs().element_sum() == 1.0).then_some((i, a[i]))
        });
        if signed.iter().any(Option::is_none) {
            return None;
        }
        let (lo, hi) = self.bounds()?;
        let pick = |k: usize, low: bool| {
            let (i, sign) = signed[k].expect("checked");
            if (sign > 0.0) == low {
                lo[i] * sign
            } else {
                hi[i] * sign
            }
        };
        Some((
            std::array::from_fn(|k| pick(k, true)),
            std::array::from_fn(|k| pick(k, false)),
        ))
    }

    fn compute_bounds(&self) -> Option<(DVec3, DVec3)> {
        if self.is_empty() {
            return None;
        }
        let inf = DVec3::splat(f64::INFINITY);
        let (lo, hi) = self.fold_along(
            [DVec3::X, DVec3::Y, DVec3::Z],
            || (inf, -inf),
            |(lo, hi), p| {
                let p = DVec3::from(p);
                *lo = lo.min(p);
                *hi = hi.max(p);
            },
            |a, b| (a.0.min(b.0), a.1.max(b.1)),
        );
        (lo.x <= hi.x).then_some((lo, hi))
    }
}

impl Part<'_> {
    /// `axes` in the mesh's object space, and the model matrix's translation along each.
    fn axes<const K: usize>(&self, axes: [DVec3; K]) -> ([DVec3; K], [f64; K]) {
        let linear_t = glam::DMat3::from_mat4(self.model).transpose();
        let t = self.model.w_axis.truncate();
        (axes.map(|a| linear_t * a), axes.map(|a| t.dot(a)))
    }
}

/// Which vertices of `mesh` its triangles use, or `None` when all are drawn: every vertex
/// is used, or the mesh has no triangles (a point cloud draws them all).
fn used_vertices(mesh: &Mesh) -> Option<Vec<bool>> {
    use std::sync::atomic::{AtomicBool, Ordering::Relaxed};
    if mesh.indices.is_empty() {
        return None;
    }
    let n = mesh.positions.len();
    let used: Vec<AtomicBool> = (0..n).map(|_| AtomicBool::new(false)).collect();
    mesh.indices.par_chunks(3 * CHUNK).for_each(|ix| {
        for t in ix.chunks_exact(3) {
            if t.iter().all(|&i| (i as usize) < n) {
                for &i in t {
                    used[i as usize].store(true, Relaxed);
                }
            }
        }
    });
    let used: Vec<bool> = used.into_iter().map(AtomicBool::into_inner).collect();
    (!used.iter().all(|&u| u)).then_some(used)
}

#[cfg(test)]
mod tests {
    use glam::Vec3;

    use super::*;

    #[test]
    fn only_vertices_that_triangles_use_are_drawn() {
        // A triangle near the origin and a stray vertex far away, which no face uses.
        let mesh = Mesh {
            positions: vec![
                Vec3::ZERO,
                Vec3::X,
                Vec3::Y,
                Vec3::splat(100.0),
                Vec3::new(0.0, 0.0, 0.5),
            ],
            normals: vec![Vec3::Z; 5],
            indices: vec![0, 1, 2, 0, 2, 4],
            ..Mesh::default()
        };
        let model = DMat4::from_translation(DVec3::new(10.0, 0.0, 0.0));
        let drawn = Drawn::new([(&mesh, model)]);
        assert_eq!(
            drawn.bounds(),
            Some((DVec3::new(10.0, 0.0, 0.0), DVec3::new(11.0, 1.0, 0.5)))
        );
        let count = drawn.fold_along([], || 0, |n, _| *n += 1, |a, b| a + b);
        assert_eq!(count, 4);
        let tris = drawn.fold_triangles_along([], || 0, |n, _, _| *n += 1, |a, b| a + b);
        assert_eq!(tris, 2);
        // Coordinates along an axis through a rotation, scale and translation: the moved
        // vertex's, computed here by moving it.
        let model = DMat4::from_scale_rotation_translation(
            DVec3::new(2.0, 3.0, 0.5),
            glam::DQuat::from_rotation_y(0.7),
            DVec3::new(1.0, -2.0, 5.0),
        );
        let axis = DVec3::new(0.3, -0.4, 0.5).normalize();
        let drawn = Drawn::new([(&mesh, model)]);
        let mut got = drawn.fold_along(
            [axis],
            Vec::new,
            |v, [d]| v.push(d),
            |mut a, b| {
                a.extend(b);
                a
            },
        );
        let mut want: Vec<f64> = [0, 1, 2, 4]
            .map(|i| {
                model
                    .transform_point3(mesh.positions[i].as_dvec3())
                    .dot(axis)
            })
            .to_vec();
        got.sort_by(f64::total_cmp);
        want.sort_by(f64::total_cmp);
        for (g, w) in got.iter().zip(&want) {
            assert!((g - w).abs() < 1e-12, "{got:?} against {want:?}");
        }
    }

    #[test]
    fn a_mesh_without_triangles_draws_every_vertex_and_large_meshes_fold_in_parallel() {
        let n = 3 * CHUNK + 17;
        let mesh = Mesh {
            positions: (0..n).map(|i| Vec3::new(i as f32, 0.0, 0.0)).collect(),
            normals: vec![Vec3::ZERO; n],
            ..Mesh::default()
        };
        let drawn = Drawn::new([(&mesh, DMat4::IDENTITY)]);
        assert_eq!(
            drawn.fold_along([], || 0usize, |c, _| *c += 1, |a, b| a + b),
            n
        );
        let (lo, hi) = drawn.bounds().unwrap();
        assert_eq!((lo.x, hi.x), (0.0, (n - 1) as f64));
        assert!(
            Drawn::new([(&Mesh::default(), DMat4::IDENTITY)])
                .bounds()
                .is_none()
        );
    }
}
