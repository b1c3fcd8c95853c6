//! Whether a mesh is closed: from its shape where that says, else from its edges. Back-face
//! culling needs it (the inside of an open mesh can show), and so does the corrected set's
//! lighting (an open surface is lit on the side the camera sees, TWO_SIDED).

use rayon::prelude::*;
use std::sync::Arc;
use std::sync::atomic::AtomicU64;
use std::sync::atomic::Ordering::Relaxed;

use crate::scene::Shape;
use crate::scene::load::LoadedScene;
use crate::scene::mesh::Mesh;

/// Whether the shape's mesh is closed, when the shape alone says so: sphere, cube and torus
/// are; the plane is not; a mesh file must be looked at ([`is_closed`]).
pub(crate) fn shape_is_closed(shape: &Shape) -> Option<bool> {
    match shape {
        Shape::Sphere { .. } | Shape::Cube | Shape::Torus { .. } => Some(true),
        Shape::Plane { .. } => Some(false),
        Shape::Mesh(_) | Shape::Bunny => None,
    }
}

/// Whether `mesh` is closed and consistently wound: with vertices at the same position
/// welded (seams and split normals do not open a mesh), every directed edge `a -> b` of a
/// triangle occurs exactly once, and so does `b -> a`. Degenerate triangles (two welded
/// corners) are ignored. An empty mesh is not closed, nor is one with an index out of
/// range.
///
/// Linear, and at about the speed of the memory traffic: the positions are welded by an
/// open-addressing table of 8-byte slots (the keys apart, in first-seen order, so that
/// the welded ids follow the mesh's own order and the later phases keep its locality),
/// behind a small cache of recent keys; each welded vertex's corners are gathered by a
/// counting sort as `(next, prev)` pairs (a part of the triangles per thread); then each
/// vertex is checked on its own corners alone (in parallel, stopping at the first
/// failure): its `next`s are distinct and each is among its `prev`s. That is the edge
/// condition: a corner of `a` with next `b` is the edge `a -> b`, and `b` among `a`'s
/// prevs is the edge `b -> a`.
///
/// The weld cannot be skipped when the indices alone are closed: two copies of a closed
/// mesh on top of each other are closed unwelded and not welded (each edge twice), and
/// welding can make triangles degenerate.
pub(crate) fn is_closed(mesh: &Mesh) -> bool {
    let indices = &mesh.indices[..mesh.indices.len() / 3 * 3];
    if indices.is_empty() {
        return false;
    }
    // For a closed mesh the welded vertices are about half the triangles (Euler), whether
    // the file shares vertices or not: the table's first guess (it grows past it).
    let expected = (indices.len() / 6 + 16).min(mesh.positions.len());
    let (weld, welded) = crate::scene::mesh::weld::weld_positions(&mesh.positions, expected);
    let Some((start, corners)) = corner_runs(indices, &weld, welded) else {
        return false;
    };
    drop(weld);
    runs_closed(&start, &corners)
}

/// Each welded vertex's corners `next << 32 | prev`, by a counting sort over the triangles
/// (welded by `weld`, degenerate ones left out): vertex `a`'s are
/// `corners[start[a]..start[a + 1]]`. `None` when an index is out of range or no triangle
/// is left. Large meshes are cut into a part per thread, each counted and then placed
/// (after the parts before it, vertex by vertex) in parallel.
fn corner_runs(indices: &[u32], weld: &[u32], welded: usize) -> Option<(Vec<u32>, Vec<AtomicU64>)> {
    let triangles = indices.len() / 3;
    let parts = if triangles < 1 << 16 {
        1
    } else {
        rayon::current_num_threads().clamp(1, 8)
    };
    let parts: Vec<&[u32]> = indices.chunks(3 * triangles.div_ceil(parts)).collect();
    // The welded corners of triangle `t`, unless degenerate; `None` past the positions.
    let welded_triangle = |t: &[u32]| -> Option<Option<[u32; 3]>> {
        let v = [
            weld.get(t[0] as usize)?,
            weld.get(t[1] as usize)?,
            weld.get(t[2] as usize)?,
        ];
        let [a, b, c] = v.map(|&i| i);
        Some((a != b && b != c && a != c).then_some([a, b, c]))
    };
    // Per part, its corners per vertex (then where its first goes) and how many.
    let mut counts: Vec<(Vec<u32>, usize)> = parts
        .par_iter()
        .map(|part| {
            let mut count = vec![0u32; welded];
            let mut kept = 0;
            for t in part.chunks_exact(3) {
                if let Some([a, b, c]) = welded_triangle(t)? {
                    kept += 1;
                    count[a as usize] += 1;
                    count[b as usize] += 1;
                    count[c as usize] += 1;
                }
            }
            Some((count, kept))
        })
        .collect::<Option<_>>()?;
    let kept: usize = counts.iter().map(|c| c.1).sum();
    if kept == 0 {
        return None;
    }
    let mut start = vec![0u32; welded + 1];
    let mut total = 0u32;
    for (v, s) in start[..welded].iter_mut().enumerate() {
        *s = total;
        for (count, _) in &mut counts {
            let n = count[v];
            count[v] = total;
            total += n;
        }
    }
    start[welded] = total;
    let corners: Vec<AtomicU64> = (0..3 * kept)
        .into_par_iter()
        .map(|_| AtomicU64::new(0))
        .collect();
    parts
        .par_iter()
        .zip(counts.par_iter_mut())
        .for_each(|(part, (fill, _))| {
            for t in part.chunks_exact(3) {
                if let Some(Some([a, b, c])) = welded_triangle(t) {
                    for (x, next, prev) in [(a, b, c), (b, c, a), (c, a, b)] {
                        let slot = &mut fill[x as usize];
                        corners[*slot as usize]
                            .store(u64::from(next) << 32 | u64::from(prev), Relaxed);
                        *slot += 1;
                    }
                }
            }
        });
    Some((start, corners))
}

/// Whether every vertex's run of corners closes it ([`vertex_closed`]), in parallel,
/// stopping at the first that does not.
fn runs_closed(start: &[u32], corners: &[AtomicU64]) -> bool {
    (0..start.len() - 1)
        .into_par_iter()
        .with_min_len(1 << 12)
        .try_for_each_init(
            || (Vec::new(), Vec::new()),
            |scratch, a| {
                let run = &corners[start[a] as usize..start[a + 1] as usize];
                if vertex_closed(run, scratch) {
                    Ok(())
                } else {
                    Err(())
                }
            },
        )
        .is_ok()
}

/// Whether the corners of one vertex `(next, prev)` close it: the nexts are distinct and
/// each is among the prevs (there are as many prevs as nexts, so they are then the same
/// set). Small fans compare pairwise; large ones (a pole) sort into `scratch`.
fn vertex_closed(run: &[AtomicU64], scratch: &mut (Vec<u32>, Vec<u32>)) -> bool {
    let pair = |c: &AtomicU64| {
        let c = c.load(Relaxed);
        ((c >> 32) as u32, c as u32)
    };
    if run.len() <= 16 {
        let mut pairs = [(0u32, 0u32); 16];
        for (p, c) in pairs.iter_mut().zip(run) {
            *p = pair(c);
        }
        let pairs = &pairs[..run.len()];
        return pairs.iter().enumerate().all(|(i, &(b, _))| {
            pairs[..i].iter().all(|&(x, _)| x != b) && pairs.iter().any(|&(_, p)| p == b)
        });
    }
    let (nexts, prevs) = scratch;
    nexts.clear();
    prevs.clear();
    nexts.extend(run.iter().map(|c| pair(c).0));
    prevs.extend(run.iter().map(|c| pair(c).1));
    nexts.sort_unstable();
    prevs.sort_unstable();
    nexts == prevs && nexts.windows(2).all(|w| w[0] != w[1])
}

/// Per loaded object of `scene`, whether its surface is closed, as back-face culling and
/// two-sided lighting take it: from the [`Shape`] of the scene object it came from
/// ([`LoadedObject::source`], [`shape_is_closed`]) where that says, else from
/// `mesh_closed` — [`is_closed`], or a cache of it (the GL renderer keeps one per mesh). An
/// object whose source is not among the scene's objects (one added by hand) is judged by
/// its mesh. An object drawn cut out ([`LoadedObject::alpha_cutoff`]) counts as open: its
/// back faces show through its holes.
///
/// The answer is the mesh's, whatever the skips: with back-face culling off a closed mesh
/// is still lit one-sided, so that switching a skip off changes no picture
/// ([`super::culls_back_faces`] asks the skip).
/// A double-sided object (glTF `doubleSided`, [`ResolvedMaterial::double_sided`]) counts
/// as open too: never culled, lit on the side the camera sees.
///
/// [`ResolvedMaterial::double_sided`]: crate::scene::load::ResolvedMaterial::double_sided
///
/// [`LoadedObject::source`]: crate::scene::load::LoadedObject::source
/// [`LoadedObject::alpha_cutoff`]: crate::scene::load::LoadedObject::alpha_cutoff
pub(crate) fn closed_objects(
    scene: &LoadedScene,
    mut mesh_closed: impl FnMut(&Arc<Mesh>) -> bool,
) -> Vec<bool> {
    let shapes = &scene.scene.objects;
    scene
        .objects
        .iter()
        .map(|o| {
            // A cut-out surface shows its back through its holes, and a double-sided one
            // (glTF `doubleSided`) is meant to be seen from behind: never culled.
            if o.alpha_cutoff.is_some() || o.material.double_sided {
                return false;
            }
            shapes
                .get(o.source)
                .and_then(|s| shape_is_closed(&s.shape))
                .unwrap_or_else(|| mesh_closed(&o.mesh))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::mesh::{cube, plane, sphere, torus};
    use glam::Vec2;
    use glam::Vec3;

    #[test]
    fn primitives_closed_or_open_as_the_shape_says() {
        assert!(is_closed(&sphere(16, 8).unwrap()));
        assert!(is_closed(&sphere(3, 2).unwrap()));
        assert!(is_closed(&cube()));
        assert!(is_closed(&torus(1.0, 0.3, 12, 6).unwrap()));
        assert!(!is_closed(&plane(4).unwrap()));
        let mut open = sphere(16, 8).unwrap();
        open.indices.truncate(open.indices.len() - 3);
        assert!(!is_closed(&open));
        // A flipped triangle breaks the consistent winding.
        let mut flipped = cube();
        flipped.indices.swap(0, 1);
        assert!(!is_closed(&flipped));
        assert!(!is_closed(&Mesh::default()));
    }

    #[test]
    fn closedness_from_the_source_shape_else_from_the_mesh() {
        let text = "[[object]]\nprimitive = \"cube\"\n[[object]]\nprimitive = \"plane\"\n\
                    [[object]]\nprimitive = \"bunny\"\n";
        let s = crate::scene::Scene::from_toml_str(
            text,
            std::path::Path::new("."),
            std::path::Path::new("<test>"),
        )
        .unwrap();
        let mut loaded = LoadedScene::load(s).unwrap();
        let sources: Vec<usize> = loaded.objects.iter().map(|o| o.source).collect();
        assert_eq!(sources, [0, 1, 2]);
        let asked = std::cell::Cell::new(0);
        let ask = |m: &Arc<Mesh>| {
            asked.set(asked.get() + 1);
            is_closed(m)
        };
        // The shape tells: a plane is open whatever its mesh, and no primitive's mesh is
        // looked at; the bunny's mesh (closed) is.
        loaded.objects[1].mesh = Arc::new(sphere(8, 4).unwrap());
        assert_eq!(closed_objects(&loaded, ask), [true, false, true]);
        assert_eq!(asked.get(), 1);
        // A second part of the cube's object (as an OBJ of several parts gives) takes the
        // cube's shape; an object with no scene object is judged by its mesh.
        let mut part = loaded.objects[0].clone();
        part.mesh = Arc::new(plane(2).unwrap());
        let mut stray = part.clone();
        stray.source = loaded.scene.objects.len();
        loaded.objects.extend([part, stray]);
        assert_eq!(
            closed_objects(&loaded, ask),
            [true, false, true, true, false]
        );
        assert_eq!(asked.get(), 3);
    }
    /// The implementation before the linear one (FxHashMap weld, per-vertex sorted runs,
    /// reverse edges by binary search): the oracle the tests compare against.
    fn is_closed_oracle(mesh: &Mesh) -> bool {
        use rustc_hash::FxHashMap;
        let mut ids: FxHashMap<[u32; 3], u32> =
            FxHashMap::with_capacity_and_hasher(mesh.positions.len(), Default::default());
        let weld: Vec<u32> = mesh
            .positions
            .iter()
            .map(|p| {
                let key = [p.x, p.y, p.z].map(|c| (c + 0.0).to_bits());
                let next = ids.len() as u32;
                *ids.entry(key).or_insert(next)
            })
            .collect();
        let welded = ids.len();
        drop(ids);
        let mut triangles: Vec<[u32; 3]> = Vec::with_capacity(mesh.indices.len() / 3);
        for t in mesh.indices.chunks_exact(3) {
            let v = [0, 1, 2].map(|k| weld.get(t[k] as usize).copied());
            let [Some(a), Some(b), Some(c)] = v else {
                return false;
            };
            if a != b && b != c && a != c {
                triangles.push([a, b, c]);
            }
        }
        drop(weld);
        if triangles.is_empty() {
            return false;
        }
        let mut start = vec![0u32; welded + 1];
        for t in &triangles {
            for &a in t {
                start[a as usize + 1] += 1;
            }
        }
        for i in 0..welded {
            start[i + 1] += start[i];
        }
        let mut fill = start.clone();
        let mut to = vec![0u32; 3 * triangles.len()];
        for &[a, b, c] in &triangles {
            for (x, y) in [(a, b), (b, c), (c, a)] {
                let slot = &mut fill[x as usize];
                to[*slot as usize] = y;
                *slot += 1;
            }
        }
        drop(fill);
        drop(triangles);
        for a in 0..welded {
            to[start[a] as usize..start[a + 1] as usize].sort_unstable();
        }
        let out = |a: u32| &to[start[a as usize] as usize..start[a as usize + 1] as usize];
        (0..welded as u32).all(|a| {
            let edges = out(a);
            edges.windows(2).all(|w| w[0] != w[1])
                && edges.iter().all(|&b| out(b).binary_search(&a).is_ok())
        })
    }

    /// `is_closed` and the oracle agree on `mesh`, and say `expect`.
    fn check(mesh: &Mesh, expect: bool, what: &str) {
        assert_eq!(is_closed_oracle(mesh), expect, "oracle: {what}");
        assert_eq!(is_closed(mesh), expect, "{what}");
    }

    /// A mesh of `positions` and `indices` (normals zero).
    fn mesh_of(positions: Vec<Vec3>, indices: Vec<u32>) -> Mesh {
        Mesh {
            normals: vec![Vec3::ZERO; positions.len()],
            positions,
            indices,
            ..Mesh::default()
        }
    }

    #[test]
    fn agrees_with_the_oracle_on_primitives_and_broken_ones() {
        let closed = [
            ("sphere", sphere(16, 8).unwrap()),
            ("small sphere", sphere(3, 2).unwrap()),
            ("cube", cube()),
            ("torus", torus(1.0, 0.3, 12, 6).unwrap()),
        ];
        for (what, m) in &closed {
            check(m, true, what);
            check(&m.flat_shaded(), true, &format!("{what}, flat shaded"));
        }
        check(&plane(4).unwrap(), false, "plane");
        check(
            &plane(4).unwrap().flat_shaded(),
            false,
            "plane, flat shaded",
        );
        for (what, m) in &closed {
            let mut removed = m.clone();
            removed.indices.drain(3..6);
            check(&removed, false, &format!("{what}, one triangle removed"));
            let mut flipped = m.clone();
            flipped.indices.swap(3, 4);
            check(&flipped, false, &format!("{what}, one triangle flipped"));
            let mut doubled = m.clone();
            doubled.indices.extend_from_within(0..3);
            check(&doubled, false, &format!("{what}, a triangle twice"));
            let mut out_of_range = m.clone();
            out_of_range.indices[4] = m.positions.len() as u32;
            check(
                &out_of_range,
                false,
                &format!("{what}, an index out of range"),
            );
            // Degenerate triangles (two corners welded, or one index twice) change nothing.
            let mut degenerate = m.clone();
            let [a, b] = [degenerate.indices[0], degenerate.indices[1]];
            degenerate.indices.extend([a, a, b, b, a, b]);
            degenerate.positions.push(m.positions[a as usize]);
            degenerate.normals.push(Vec3::ZERO);
            if let Some(t) = degenerate.texcoords.as_mut() {
                t.push(Vec2::ZERO);
            }
            let twin = m.positions.len() as u32;
            degenerate.indices.extend([a, twin, b]);
            check(
                &degenerate,
                true,
                &format!("{what}, with degenerate triangles"),
            );
            // Two copies apart are closed; two on top of each other weld into doubled edges.
            for (shift, expect) in [(Vec3::splat(10.0), true), (Vec3::ZERO, false)] {
                let mut two = m.clone();
                let n = m.positions.len() as u32;
                two.positions.extend(m.positions.iter().map(|&p| p + shift));
                two.normals.extend_from_within(..);
                if let Some(t) = two.texcoords.as_mut() {
                    t.extend_from_within(..);
                }
                two.indices.extend(m.indices.iter().map(|&i| i + n));
                check(&two, expect, &format!("{what}, twice, shifted by {shift}"));
            }
        }
        check(&Mesh::default(), false, "empty");
        let mut only_degenerate = cube();
        only_degenerate.indices = vec![0, 0, 1, 2, 2, 2];
        check(&only_degenerate, false, "only degenerate triangles");
        let mut out_of_range = cube();
        out_of_range.indices = vec![0, 1, 99];
        check(&out_of_range, false, "one triangle, out of range");
    }

    #[test]
    fn non_manifold_edges_and_signed_zeros() {
        // A tetrahedron is closed; a third triangle on one of its edges is not.
        let p = vec![Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::Z];
        let tet = vec![0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3];
        check(&mesh_of(p.clone(), tet.clone()), true, "tetrahedron");
        let mut fin = p.clone();
        fin.push(Vec3::new(1.0, 1.0, 1.0));
        let mut fin_indices = tet.clone();
        fin_indices.extend([0, 1, 4]);
        check(
            &mesh_of(fin, fin_indices),
            false,
            "three triangles on one edge",
        );
        // Two tetrahedra sharing the edge 0-1 (four triangles on it, each direction twice).
        let mut two = p.clone();
        two.extend([Vec3::new(0.0, -1.0, 0.0), Vec3::new(0.0, 0.0, -1.0)]);
        let mut two_indices = tet.clone();
        two_indices.extend([0, 4, 1, 0, 1, 5, 0, 5, 4, 1, 4, 5]);
        check(
            &mesh_of(two, two_indices),
            false,
            "two tetrahedra on one edge",
        );
        // -0.0 and 0.0 weld: the tetrahedron again with a copy of its corners whose zeros
        // are -0.0, the triangles taking their corners from either copy in turn.
        let mut split = p.clone();
        split.extend(
            p.iter()
                .map(|&v| Vec3::select(v.cmpeq(Vec3::ZERO), -Vec3::ZERO, v)),
        );
        assert!(split[4..].iter().any(|v| v.x.is_sign_negative()));
        let mixed: Vec<u32> = (0..tet.len())
            .map(|i| tet[i] + 4 * (i as u32 % 2))
            .collect();
        check(
            &mesh_of(split.clone(), mixed.clone()),
            true,
            "signed zeros weld",
        );
        // Without the weld it would be open: the split corners at other positions.
        split[4..].iter_mut().for_each(|v| *v += Vec3::splat(5.0));
        check(&mesh_of(split, mixed), false, "the copy apart");
    }

    /// Small random meshes over few distinct positions (so that corners weld, and -0.0
    /// meets 0.0), and mutations of closed ones: the same answer as the oracle.
    mod random {
        use super::*;
        use proptest::prelude::*;

        fn coord() -> impl Strategy<Value = f32> {
            prop_oneof![Just(0.0f32), Just(-0.0f32), Just(1.0f32), Just(2.0f32)]
        }

        proptest! {
            #[test]
            fn random_meshes_agree_with_the_oracle(
                positions in prop::collection::vec((coord(), coord(), coord()), 1..12),
                indices in prop::collection::vec(0u32..13, 0..40),
            ) {
                let positions: Vec<Vec3> =
                    positions.into_iter().map(|(x, y, z)| Vec3::new(x, y, z)).collect();
                let m = mesh_of(positions, indices);
                prop_assert_eq!(is_closed(&m), is_closed_oracle(&m));
            }

            #[test]
            fn mutated_closed_meshes_agree_with_the_oracle(
                which in 0usize..4,
                flat in any::<bool>(),
                edits in prop::collection::vec((0usize..4, any::<prop::sample::Index>(),
                    any::<prop::sample::Index>()), 0..4),
            ) {
                let m = [sphere(6, 4).unwrap(), cube(), torus(1.0, 0.4, 5, 4).unwrap(),
                    sphere(3, 2).unwrap()][which].clone();
                let mut m = if flat { m.flat_shaded() } else { m };
                for (kind, i, j) in edits {
                    let t = m.indices.len() / 3;
                    if t == 0 {
                        break;
                    }
                    let (ti, tj) = (i.index(t), j.index(t));
                    match kind {
                        0 => { m.indices.drain(3 * ti..3 * ti + 3); }
                        1 => m.indices.swap(3 * ti, 3 * ti + 1),
                        2 => m.indices.extend_from_within(3 * ti..3 * ti + 3),
                        _ => m.indices[3 * ti + j.index(3)] = m.indices[3 * tj],
                    }
                }
                prop_assert_eq!(is_closed(&m), is_closed_oracle(&m));
            }
        }
    }

    /// `cargo test --release --lib -- --ignored closed_mesh_timings --nocapture`: the old
    /// and the new test on a 2,000,000-triangle UV sphere, indexed (as a PLY gives it) and
    /// unwelded (as an STL does), best of a few runs each, in one process.
    #[test]
    #[ignore]
    fn closed_mesh_timings() {
        let indexed = sphere(1000, 1001).unwrap();
        let unwelded = indexed.flat_shaded();
        for (what, m) in [("indexed", &indexed), ("unwelded", &unwelded)] {
            let best = |f: &dyn Fn(&Mesh) -> bool| {
                (0..5)
                    .map(|_| {
                        let t = std::time::Instant::now();
                        assert!(f(m));
                        t.elapsed()
                    })
                    .min()
                    .unwrap()
            };
            let (old, new) = (best(&is_closed_oracle), best(&is_closed));
            println!(
                "{what}: {} triangles, {} vertices: old {old:.1?}, new {new:.1?} ({:.1}x)",
                m.triangle_count(),
                m.positions.len(),
                old.as_secs_f64() / new.as_secs_f64()
            );
            // The new one's phases.
            let t = std::time::Instant::now();
            let (weld, welded) =
                crate::scene::mesh::weld::weld_positions(&m.positions, m.indices.len() / 6 + 16);
            let weld_time = t.elapsed();
            let t = std::time::Instant::now();
            let (start, corners) = corner_runs(&m.indices, &weld, welded).unwrap();
            let runs_time = t.elapsed();
            let t = std::time::Instant::now();
            assert!(runs_closed(&start, &corners));
            println!(
                "  new: weld {weld_time:.1?} ({welded} welded), corner runs {runs_time:.1?}, \
                 check {:.1?}",
                t.elapsed()
            );
        }
    }
}
