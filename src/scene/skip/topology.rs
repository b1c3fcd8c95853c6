//! Whether a mesh is closed: from its shape where that says, else from its edges. Back-face
//! culling needs it (the inside of an open mesh can show).

use rustc_hash::FxHashMap;
use std::sync::Arc;

use crate::scene::Shape;
use crate::scene::load::LoadedScene;
use crate::scene::mesh::Mesh;
use crate::scene::skip::Skips;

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
/// corners) are ignored. An empty mesh is not closed.
pub(crate) fn is_closed(mesh: &Mesh) -> bool {
    let mut ids: FxHashMap<[u32; 3], u32> =
        FxHashMap::with_capacity_and_hasher(mesh.positions.len(), Default::default());
    let weld: Vec<u32> = mesh
        .positions
        .iter()
        .map(|p| {
            // + 0.0 turns -0.0 into 0.0, so that both weld.
            let key = [p.x, p.y, p.z].map(|c| (c + 0.0).to_bits());
            let next = ids.len() as u32;
            *ids.entry(key).or_insert(next)
        })
        .collect();
    let welded = ids.len();
    drop(ids);
    // The triangles over welded vertices, degenerate ones (two welded corners) left out.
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
    // Closed and consistently wound exactly when every directed edge a -> b occurs once
    // and so does b -> a: then the reversed edges are the edges. The edges leaving each
    // vertex, by a counting sort (linear): `start[a]..start[a + 1]` in `to`.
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
    // Each vertex's targets sorted (its own short run of `to`), so a repeat is a neighbour
    // and a lookup a binary search, however large one vertex's fan.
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

/// Per loaded object of `scene`, whether its mesh is closed, as back-face culling takes
/// it: from the [`Shape`] of the scene object it came from ([`LoadedObject::source`],
/// [`shape_is_closed`]) where that says, else from `mesh_closed` — [`is_closed`], or a
/// cache of it (the GL renderer keeps one per mesh). An object whose source is not among
/// the scene's objects (one added by hand) is judged by its mesh.
///
/// With `skips.cull_back_faces` off nothing is culled whatever the answer, so no mesh is
/// looked at and every object counts as open.
///
/// [`LoadedObject::source`]: crate::scene::load::LoadedObject::source
pub(crate) fn closed_objects(
    scene: &LoadedScene,
    skips: &Skips,
    mut mesh_closed: impl FnMut(&Arc<Mesh>) -> bool,
) -> Vec<bool> {
    if !skips.cull_back_faces {
        return vec![false; scene.objects.len()];
    }
    let shapes = &scene.scene.objects;
    scene
        .objects
        .iter()
        .map(|o| {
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
        assert_eq!(
            closed_objects(&loaded, &Skips::ALL, ask),
            [true, false, true]
        );
        assert_eq!(asked.get(), 1);
        assert_eq!(
            closed_objects(&loaded, &Skips::NONE, ask),
            [false, false, false]
        );
        assert_eq!(asked.get(), 1);
        // A second part of the cube's object (as an OBJ of several parts gives) takes the
        // cube's shape; an object with no scene object is judged by its mesh.
        let mut part = loaded.objects[0].clone();
        part.mesh = Arc::new(plane(2).unwrap());
        let mut stray = part.clone();
        stray.source = loaded.scene.objects.len();
        loaded.objects.extend([part, stray]);
        assert_eq!(
            closed_objects(&loaded, &Skips::ALL, ask),
            [true, false, true, true, false]
        );
        assert_eq!(asked.get(), 3);
    }
}
