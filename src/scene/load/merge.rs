//! Parts of one mesh file that would be drawn alike become one object: one draw per
//! material instead of one per group.
//!
//! A SketchUp or CAD export holds thousands of groups over a handful of materials; drawn
//! one by one, each costs a draw call, a uniform upload and (before textures were shared) a
//! texture of its own. Two parts are alike when everything a backend draws them with is
//! equal: the resolved material (colours, shininess, texture path), the decoded texture
//! (the same image), the model matrix, and which vertex attributes the meshes carry
//! (texcoords, colours), so the variant is the same. Their meshes are concatenated in the
//! file's order (indices offset, nothing else changed), so every triangle keeps its
//! vertices and attributes bit for bit; the picture changes at most where two triangles
//! of the same material tie in depth.

use std::sync::Arc;

use super::LoadedObject;
use crate::scene::mesh::Mesh;

#[cfg(test)]
thread_local! {
    /// Off: every part stays an object of its own (the tests that compare the merged draw
    /// with one draw per part), on this thread.
    pub(crate) static MERGE: std::cell::Cell<bool> = const { std::cell::Cell::new(true) };
}

/// What must be equal for two objects to be drawn as one.
fn alike(a: &LoadedObject, b: &LoadedObject) -> bool {
    a.source == b.source
        && a.model == b.model
        && a.material == b.material
        && match (&a.texture, &b.texture) {
            (None, None) => true,
            (Some(x), Some(y)) => Arc::ptr_eq(x, y),
            _ => false,
        }
        && a.mesh.texcoords.is_some() == b.mesh.texcoords.is_some()
        && a.mesh.colors.is_some() == b.mesh.colors.is_some()
        && a.mesh.topology == b.mesh.topology
}

/// Merges the objects from `first` on (the parts of one scene object) that are alike
/// ([`alike`]) into one each, kept at the place of the first of them. Linear in the
/// vertices and triangles merged; an object alike to none is left as it is (its mesh is not
/// copied).
pub(super) fn merge_alike(objects: &mut Vec<LoadedObject>, first: usize) {
    #[cfg(test)]
    if !MERGE.get() {
        return;
    }
    if objects.len() - first < 2 {
        return;
    }
    let parts = objects.split_off(first);
    // Groups in the order of their first part: (representative, members).
    let mut groups: Vec<(usize, Vec<usize>)> = Vec::new();
    // Most files have few materials: a linear scan of the groups is quicker than hashing
    // floats, and is bounded by the number of distinct materials.
    for (i, part) in parts.iter().enumerate() {
        match groups.iter_mut().find(|(rep, _)| alike(&parts[*rep], part)) {
            Some((_, members)) => members.push(i),
            None => groups.push((i, vec![i])),
        }
    }
    let mut parts: Vec<Option<LoadedObject>> = parts.into_iter().map(Some).collect();
    for (rep, members) in groups {
        if members.len() == 1 {
            objects.extend(parts[rep].take());
            continue;
        }
        let taken: Vec<LoadedObject> = members.iter().filter_map(|&i| parts[i].take()).collect();
        let meshes: Vec<&Mesh> = taken.iter().map(|o| o.mesh.as_ref()).collect();
        let mesh = concatenate(&meshes);
        let mut merged = taken[0].clone();
        merged.label = format!("{} and {} more parts", merged.label, taken.len() - 1);
        merged.mesh = Arc::new(mesh);
        objects.push(merged);
    }
}

/// The meshes one after the other, each one's indices offset by the vertices before it.
/// All have texcoords or none, all colours or none, all are points or none ([`alike`]).
fn concatenate(meshes: &[&Mesh]) -> Mesh {
    let vertices: usize = meshes.iter().map(|m| m.positions.len()).sum();
    let indices: usize = meshes.iter().map(|m| m.indices.len()).sum();
    let mut out = Mesh {
        positions: Vec::with_capacity(vertices),
        normals: Vec::with_capacity(vertices),
        texcoords: meshes[0]
            .texcoords
            .as_ref()
            .map(|_| Vec::with_capacity(vertices)),
        colors: meshes[0]
            .colors
            .as_ref()
            .map(|_| Vec::with_capacity(vertices)),
        indices: Vec::with_capacity(indices),
        topology: meshes[0].topology,
    };
    for m in meshes {
        let offset = out.positions.len() as u32;
        out.positions.extend_from_slice(&m.positions);
        out.normals.extend_from_slice(&m.normals);
        if let (Some(dst), Some(src)) = (out.texcoords.as_mut(), m.texcoords.as_ref()) {
            dst.extend_from_slice(src);
        }
        if let (Some(dst), Some(src)) = (out.colors.as_mut(), m.colors.as_ref()) {
            dst.extend_from_slice(src);
        }
        out.indices.extend(m.indices.iter().map(|i| i + offset));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::load::ResolvedMaterial;
    use glam::{DMat4, Vec2, Vec3};

    fn tri(x: f32, texcoords: bool) -> Mesh {
        Mesh {
            positions: vec![
                Vec3::new(x, 0.0, 0.0),
                Vec3::new(x + 1.0, 0.0, 0.0),
                Vec3::Y,
            ],
            normals: vec![Vec3::Z; 3],
            texcoords: texcoords.then(|| vec![Vec2::ZERO, Vec2::X, Vec2::Y]),
            colors: None,
            indices: vec![0, 1, 2],
            topology: crate::scene::mesh::Topology::Triangles,
        }
    }

    fn object(label: &str, mesh: Mesh, diffuse: f32) -> LoadedObject {
        let material = ResolvedMaterial {
            diffuse: [diffuse; 3],
            ..Default::default()
        };
        LoadedObject {
            label: label.into(),
            source: 0,
            mesh: Arc::new(mesh),
            material,
            texture: None,
            alpha_cutoff: None,
            model: DMat4::IDENTITY,
        }
    }

    #[test]
    fn alike_parts_become_one_in_first_order_and_others_stay() {
        let mut objects = vec![object("before", tri(9.0, false), 0.5)];
        objects.extend([
            object("a", tri(0.0, false), 1.0),
            object("b", tri(1.0, false), 0.5),
            object("c", tri(2.0, false), 1.0),
            object("d", tri(3.0, true), 1.0),
        ]);
        let untouched = objects[2].mesh.clone();
        merge_alike(&mut objects, 1);
        let labels: Vec<&str> = objects.iter().map(|o| o.label.as_str()).collect();
        // "before" is another scene object's: never merged although it is alike to "b".
        assert_eq!(labels, ["before", "a and 1 more parts", "b", "d"]);
        let merged = &objects[1].mesh;
        assert_eq!(merged.indices, [0, 1, 2, 3, 4, 5]);
        assert_eq!(merged.positions[3], Vec3::new(2.0, 0.0, 0.0));
        assert_eq!(merged.triangle_count(), 2);
        merged.validate(std::path::Path::new("merged")).unwrap();
        // A part alike to no other keeps its very mesh.
        assert!(Arc::ptr_eq(&objects[2].mesh, &untouched));
    }

    #[test]
    fn parts_with_other_textures_or_matrices_stay_apart() {
        let image = Arc::new(image::RgbaImage::new(1, 1));
        let mut a = object("a", tri(0.0, true), 1.0);
        let mut b = object("b", tri(1.0, true), 1.0);
        let mut c = object("c", tri(2.0, true), 1.0);
        a.texture = Some(image.clone());
        b.texture = Some(Arc::new(image::RgbaImage::new(1, 1)));
        c.texture = Some(image);
        let mut d = object("d", tri(3.0, true), 1.0);
        d.model = DMat4::from_translation(glam::DVec3::X);
        let mut objects = vec![a, b, c, d];
        merge_alike(&mut objects, 0);
        let labels: Vec<&str> = objects.iter().map(|o| o.label.as_str()).collect();
        assert_eq!(labels, ["a and 1 more parts", "b", "d"]);
    }
}
