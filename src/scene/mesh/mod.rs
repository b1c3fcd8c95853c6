//! Triangle meshes: the [`Mesh`] type, OBJ/MTL loading (`load_obj`, [`load_obj_str`]),
//! texture loading ([`load_texture`]) and procedural [`primitives`].
//!
//! Conventions shared by everything here: object space is right-handed with +Y up; front
//! faces wind counter-clockwise seen from outside (OpenGL's default); texcoords follow the
//! OBJ convention, (0, 0) at the bottom-left of the image and v growing upwards.

use std::path::Path;

use glam::{Vec2, Vec3};

use crate::error::{Error, Result};

pub(crate) mod gltf;
mod load;
mod obj;
mod orient;
mod ply;
mod ply_fast;
mod polygon;
pub(crate) mod primitives;
mod sniff;
mod stl;
mod stl_ascii;
mod text;
mod texture;
pub(crate) mod weld;

pub(crate) use load::load_mesh_file;
#[cfg(test)]
pub(crate) use obj::load_obj;
pub(crate) use obj::{MeshPart, ObjMaterial, load_obj_str, time_against_tobj};
#[cfg(test)]
pub(crate) use texture::MAX_TEXTURE_BYTES;
pub(crate) use texture::{DecodedTexture, decode_texture_bytes, load_alpha_map, load_texture};

pub(crate) use crate::scene::MeshNormals;

/// An error in the mesh file at `path`.
pub(crate) fn file_error(path: &Path, message: impl Into<String>) -> Error {
    Error::Mesh {
        path: path.to_path_buf(),
        message: message.into(),
    }
}

/// A mesh file over the triangle budget: `count` says how many it has ("1200 triangles",
/// "more than 1000 triangles"), `limit` is what `[limits] max_triangles` leaves for it.
pub(crate) fn over_budget(path: &Path, count: impl std::fmt::Display, limit: usize) -> Error {
    file_error(
        path,
        format!("{count} exceed the limit of {limit} ([limits] max_triangles)"),
    )
}

/// What a mesh file gave: its parts, and what was skipped or guessed reading it.
#[derive(Debug, Clone)]
pub(crate) struct MeshFile {
    /// The parts, in the file's order (at least one).
    pub parts: Vec<MeshPart>,
    /// What the loader skipped or guessed.
    pub warnings: crate::scene::warnings::Warnings,
    /// The file's cameras and lights (glTF's; empty for the other formats).
    pub view: gltf::view::FileView,
}

impl MeshFile {
    /// A file of one part, no material, named after the file's stem (`fallback` when the
    /// path has none): what STL and PLY files give.
    pub(crate) fn single(
        path: &std::path::Path,
        fallback: &str,
        mesh: Mesh,
        origin: glam::DVec3,
        warnings: crate::scene::warnings::Warnings,
    ) -> Self {
        let name = path
            .file_stem()
            .map_or_else(|| fallback.to_owned(), |s| s.to_string_lossy().into_owned());
        MeshFile {
            parts: vec![MeshPart {
                name,
                mesh,
                material: None,
                origin,
            }],
            warnings,
            view: Default::default(),
        }
    }
}
pub(crate) use primitives::{cube, sphere};
#[cfg(test)]
pub(crate) use primitives::{plane, torus};
/// The normal a backend draws with: `n` normalized in f64 (zero stays zero). Done on the
/// CPU so that tiny and denormal normals keep their direction on every driver (llvmpipe
/// flushes f32 denormals to zero) and both backends start from the same unit vectors.
pub(crate) fn unit_normal(n: Vec3) -> Vec3 {
    n.as_dvec3().normalize_or_zero().as_vec3()
}

/// What a mesh's vertices make: triangles (through `indices`) or points (every vertex).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub(crate) enum Topology {
    /// Three indices per triangle.
    #[default]
    Triangles,
    /// A point cloud: every position is one point, drawn as a square of
    /// `[render] point_size` pixels; `indices` is empty. A point with a zero normal has
    /// none (the file gave none) and is drawn unlit.
    Points,
}

/// An indexed triangle mesh, or a point cloud ([`Topology::Points`]), in object space.
///
/// Invariants (checked by [`Mesh::validate`], kept by every constructor in this module):
/// `normals.len() == positions.len()`; `texcoords` and `colors`, when present, have the
/// same length;
/// `indices.len() % 3 == 0`; every index is `< positions.len()`; a point cloud has no
/// indices (all its positions are drawn). Triangles wind counter-clockwise seen from their
/// front side.
#[derive(Debug, Clone, PartialEq, Default)]
pub(crate) struct Mesh {
    /// Vertex positions.
    pub positions: Vec<Vec3>,
    /// One normal per vertex (unit length, or zero where none can be defined).
    pub normals: Vec<Vec3>,
    /// One texcoord per vertex, or `None` when the mesh has none.
    pub texcoords: Option<Vec<Vec2>>,
    /// One linear RGB colour per vertex (`v x y z r g b`), or `None`. Kept by every mesh
    /// operation; drawn as the ambient and diffuse reflectance (see the scene format's
    /// "Vertex colours").
    pub colors: Option<Vec<Vec3>>,
    /// Three indices per triangle, into the vertex arrays (empty for a point cloud).
    pub indices: Vec<u32>,
    /// Triangles or points.
    pub topology: Topology,
}

impl Mesh {
    /// The number of triangles (`indices.len() / 3`; 0 for a point cloud).
    pub(crate) fn triangle_count(&self) -> usize {
        self.indices.len() / 3
    }

    /// Whether the mesh is a point cloud ([`Topology::Points`]).
    pub(crate) fn is_points(&self) -> bool {
        self.topology == Topology::Points
    }

    /// Whether the mesh is a point cloud without normals (every normal zero: the file gave
    /// none), which is drawn unlit, in its vertex colours or the material's diffuse colour.
    pub(crate) fn unlit_points(&self) -> bool {
        self.is_points() && self.normals.iter().all(|&n| n == Vec3::ZERO)
    }

    /// The points drawn: every position of a point cloud, none of a triangle mesh.
    pub(crate) fn point_count(&self) -> usize {
        if self.is_points() {
            self.positions.len()
        } else {
            0
        }
    }

    /// What the scene's budget (`[limits] max_triangles`) counts: triangles, or points
    /// (a point is one primitive, as a triangle is).
    pub(crate) fn primitive_count(&self) -> usize {
        self.triangle_count() + self.point_count()
    }

    /// A point cloud of every position, with `normals` (zero where a point has none)
    /// and the colours and texcoords given.
    pub(crate) fn points(
        positions: Vec<Vec3>,
        normals: Option<Vec<Vec3>>,
        texcoords: Option<Vec<Vec2>>,
        colors: Option<Vec<Vec3>>,
    ) -> Mesh {
        let n = positions.len();
        Mesh {
            positions,
            normals: normals.unwrap_or_else(|| vec![Vec3::ZERO; n]),
            texcoords,
            colors,
            indices: Vec::new(),
            topology: Topology::Points,
        }
    }

    /// The triangles as index triples whose indices all address a vertex; triangles with an
    /// out-of-range index (a broken invariant) are skipped, so no caller can panic on them.
    fn triangles(&self) -> impl Iterator<Item = [usize; 3]> + '_ {
        let n = self.positions.len();
        self.indices.chunks_exact(3).filter_map(move |t| {
            let tri = [t[0] as usize, t[1] as usize, t[2] as usize];
            tri.iter().all(|&i| i < n).then_some(tri)
        })
    }

    /// Replaces the normals with area-weighted smooth vertex normals.
    ///
    /// Each vertex normal is the sum, over the triangles that use the vertex, of the
    /// unnormalized face cross product `(p1 - p0) x (p2 - p0)` (whose length is twice the
    /// triangle's area, so large faces weigh more), then normalized. A vertex used by no
    /// triangle, or whose sum is zero or not finite (e.g. only degenerate faces, or faces that
    /// cancel out), gets `Vec3::ZERO`. Vertices are smoothed only across faces that share the
    /// same vertex index: split vertices (e.g. at a texture seam) keep separate normals.
    /// Triangles with an out-of-range index are ignored. A point cloud keeps its normals
    /// (there are no faces to take them from).
    pub(crate) fn compute_smooth_normals(&mut self) {
        if self.is_points() {
            return;
        }
        let mut sums = vec![Vec3::ZERO; self.positions.len()];
        for [a, b, c] in self.triangles() {
            let (p0, p1, p2) = (self.positions[a], self.positions[b], self.positions[c]);
            let n = (p1 - p0).cross(p2 - p0);
            sums[a] += n;
            sums[b] += n;
            sums[c] += n;
        }
        self.normals = sums.into_iter().map(Vec3::normalize_or_zero).collect();
    }

    /// Replaces the normals with smooth ones shared by all vertices at the same position
    /// (bit for bit, `-0.0` as `+0.0`: [`weld::weld_positions`]), whatever their other attributes: [`Mesh::compute_smooth_normals`]
    /// with the vertices grouped by position, so that a file of unshared corners (STL,
    /// a seam in the texcoords) is smooth across them. Texcoords and colours stay as
    /// they are. A point cloud keeps its normals.
    pub(crate) fn smooth_normals_by_position(&mut self) {
        if self.is_points() {
            return;
        }
        let (group, groups) = weld::weld_positions(&self.positions, self.positions.len() / 2);
        let group: Vec<usize> = group.into_iter().map(|g| g as usize).collect();
        let mut sums = vec![Vec3::ZERO; groups];
        for [a, b, c] in self.triangles() {
            let (p0, p1, p2) = (self.positions[a], self.positions[b], self.positions[c]);
            let n = (p1 - p0).cross(p2 - p0);
            sums[group[a]] += n;
            sums[group[b]] += n;
            sums[group[c]] += n;
        }
        self.normals = group.iter().map(|&g| sums[g].normalize_or_zero()).collect();
    }

    /// A flat-shading copy: every triangle gets its own three vertices.
    ///
    /// The vertices keep their order within each triangle, so the last vertex of each
    /// triangle (OpenGL's default provoking vertex, which `flat` varyings take their value
    /// from) stays last. All three carry the face normal `normalize((p1 - p0) x (p2 - p0))`
    /// in object space (zero for a degenerate triangle). Texcoords, when present, are copied.
    /// The indices become `0..3n`. Triangles with an out-of-range index are dropped.
    /// A point cloud is returned as it is: a point has one normal, flat or not.
    pub(crate) fn flat_shaded(&self) -> Mesh {
        if self.is_points() {
            return self.clone();
        }
        let tris: Vec<[usize; 3]> = self.triangles().collect();
        let mut positions = Vec::with_capacity(tris.len() * 3);
        let mut normals = Vec::with_capacity(tris.len() * 3);
        let mut texcoords = self
            .texcoords
            .as_ref()
            .map(|_| Vec::with_capacity(tris.len() * 3));
        let mut colors = self
            .colors
            .as_ref()
            .map(|_| Vec::with_capacity(tris.len() * 3));
        for tri in &tris {
            let [p0, p1, p2] = tri.map(|i| self.positions[i]);
            let n = (p1 - p0).cross(p2 - p0).normalize_or_zero();
            positions.extend([p0, p1, p2]);
            normals.extend([n; 3]);
            if let (Some(out), Some(tc)) = (texcoords.as_mut(), self.texcoords.as_ref()) {
                out.extend(tri.map(|i| tc.get(i).copied().unwrap_or(Vec2::ZERO)));
            }
            if let (Some(out), Some(c)) = (colors.as_mut(), self.colors.as_ref()) {
                out.extend(tri.map(|i| c.get(i).copied().unwrap_or(Vec3::ONE)));
            }
        }
        let indices = (0..positions.len()).map(|i| i as u32).collect();
        Mesh {
            positions,
            normals,
            texcoords,
            colors,
            indices,
            topology: Topology::Triangles,
        }
    }

    /// Axis-aligned bounds `(min, max)` of the positions (all vertices, used or not).
    /// An empty mesh gives `(Vec3::ZERO, Vec3::ZERO)`.
    pub(crate) fn bounds(&self) -> (Vec3, Vec3) {
        let mut it = self.positions.iter().copied();
        let Some(first) = it.next() else {
            return (Vec3::ZERO, Vec3::ZERO);
        };
        it.fold((first, first), |(lo, hi), p| (lo.min(p), hi.max(p)))
    }

    /// Checks the invariants listed on [`Mesh`] and that every position, normal and texcoord
    /// is finite. Errors are [`Error::Mesh`] with `label` (the file, or a name for a
    /// generated mesh) as the path.
    pub(crate) fn validate(&self, label: &Path) -> Result<()> {
        let fail = |message: String| {
            Err(Error::Mesh {
                path: label.to_path_buf(),
                message,
            })
        };
        let n = self.positions.len();
        if self.normals.len() != n {
            return fail(format!("{} normals for {n} vertices", self.normals.len()));
        }
        if let Some(tc) = &self.texcoords
            && tc.len() != n
        {
            return fail(format!("{} texcoords for {n} vertices", tc.len()));
        }
        if let Some(c) = &self.colors
            && c.len() != n
        {
            return fail(format!("{} colours for {n} vertices", c.len()));
        }
        if self.is_points() && !self.indices.is_empty() {
            return fail(format!(
                "a point cloud has {} indices (its points are all its vertices)",
                self.indices.len()
            ));
        }
        if !self.indices.len().is_multiple_of(3) {
            return fail(format!(
                "{} indices is not a whole number of triangles",
                self.indices.len()
            ));
        }
        if let Some((k, &i)) = self
            .indices
            .iter()
            .enumerate()
            .find(|&(_, &i)| i as usize >= n)
        {
            return fail(format!(
                "index {i} (triangle {}) is out of range for {n} vertices",
                k / 3
            ));
        }
        if let Some(v) = self.positions.iter().position(|p| !p.is_finite()) {
            return fail(format!("vertex {v} has a non-finite position"));
        }
        if let Some(v) = self.normals.iter().position(|p| !p.is_finite()) {
            return fail(format!("vertex {v} has a non-finite normal"));
        }
        if let Some(v) = self.texcoords.iter().flatten().position(|t| !t.is_finite()) {
            return fail(format!("vertex {v} has a non-finite texcoord"));
        }
        if let Some(v) = self.colors.iter().flatten().position(|c| !c.is_finite()) {
            return fail(format!("vertex {v} has a non-finite colour"));
        }
        Ok(())
    }
}

/// Test helpers shared by this module's test suites.
#[cfg(test)]
pub(crate) mod test_util {
    use std::path::PathBuf;
    use std::sync::atomic::{AtomicU32, Ordering};

    /// A fresh, empty directory under the system temp dir, unique to this process and call.
    pub(crate) fn temp_dir(tag: &str) -> PathBuf {
        static COUNTER: AtomicU32 = AtomicU32::new(0);
        let n = COUNTER.fetch_add(1, Ordering::Relaxed);
        let dir =
            std::env::temp_dir().join(format!("blinn-phong-mesh-{tag}-{}-{n}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).expect("create temp dir");
        dir
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn approx(a: Vec3, b: Vec3, eps: f32) -> bool {
        (a - b).abs().max_element() <= eps
    }

    /// A cube with 8 shared corners, 12 CCW-from-outside triangles.
    fn shared_cube() -> Mesh {
        let positions: Vec<Vec3> = (0..8)
            .map(|i| {
                Vec3::new(
                    if i & 1 != 0 { 1.0 } else { -1.0 },
                    if i & 2 != 0 { 1.0 } else { -1.0 },
                    if i & 4 != 0 { 1.0 } else { -1.0 },
                )
            })
            .collect();
        // Each face as a quad (a, b, c, d), CCW seen from outside, split (a,b,c), (a,c,d).
        // Each face's diagonal a-c joins its two corners of even bit parity (0, 3, 5, 6), so
        // every corner gets the same area from each of its three faces (all of it for even
        // corners, half for odd ones) and by symmetry its smooth normal is the diagonal.
        let quads = [
            [3, 7, 5, 1], // +X
            [0, 4, 6, 2], // -X
            [6, 7, 3, 2], // +Y
            [0, 1, 5, 4], // -Y
            [5, 7, 6, 4], // +Z
            [0, 2, 3, 1], // -Z
        ];
        let mut indices = Vec::new();
        for [a, b, c, d] in quads {
            indices.extend([a, b, c, a, c, d]);
        }
        Mesh {
            normals: vec![Vec3::ZERO; 8],
            positions,
            texcoords: None,
            colors: None,
            indices,
            topology: Topology::Triangles,
        }
    }

    #[test]
    fn shared_cube_is_wound_outward() {
        // Guards the fixture itself: every face normal points away from the centre.
        let m = shared_cube();
        for t in m.indices.chunks(3) {
            let [p0, p1, p2] = [0, 1, 2].map(|k| m.positions[t[k] as usize]);
            let c = (p0 + p1 + p2) / 3.0;
            assert!((p1 - p0).cross(p2 - p0).dot(c) > 0.0);
        }
    }

    #[test]
    fn smooth_normals_of_shared_cube_point_along_diagonals() {
        let mut m = shared_cube();
        m.compute_smooth_normals();
        let d = 1.0 / 3f32.sqrt();
        for (p, n) in m.positions.iter().zip(&m.normals) {
            // By symmetry each corner's normal is the unit diagonal through it.
            assert!(approx(*n, *p * d, 1e-6), "corner {p}: normal {n}");
        }
    }

    #[test]
    fn smooth_normals_are_area_weighted_and_zero_when_unused() {
        // Vertex 0 is shared by a triangle in the XY plane (normal +Z, area 2) and one in the
        // XZ plane (normal +Y, area 0.5). Weighting by area: 2 * (2 * Z + 0.5 * Y) = (0, 1, 4),
        // normalized (0, 1, 4) / sqrt(17); an unweighted average would give (0, 1, 1) / sqrt(2).
        let positions = vec![
            Vec3::ZERO,
            Vec3::new(2.0, 0.0, 0.0),
            Vec3::new(0.0, 2.0, 0.0),
            Vec3::new(0.0, 0.0, -1.0),
            Vec3::new(-1.0, 0.0, 0.0),
            Vec3::new(5.0, 5.0, 5.0), // unused
        ];
        // (0,1,2): (2,0,0)x(0,2,0) = (0,0,4). (0,3,4): (0,0,-1)x(-1,0,0) = (0,1,0).
        let mut m = Mesh {
            normals: vec![Vec3::X; 6],
            positions,
            texcoords: None,
            colors: None,
            indices: vec![0, 1, 2, 0, 3, 4],
            topology: Topology::Triangles,
        };
        m.compute_smooth_normals();
        let expect = Vec3::new(0.0, 1.0, 4.0) / 17f32.sqrt();
        assert!(approx(m.normals[0], expect, 1e-6), "{}", m.normals[0]);
        assert!(approx(m.normals[1], Vec3::Z, 1e-6));
        assert!(approx(m.normals[3], Vec3::Y, 1e-6));
        assert_eq!(m.normals[5], Vec3::ZERO);
    }

    #[test]
    fn flat_shaded_keeps_provoking_vertex_and_gives_face_normal() {
        let mut m = shared_cube();
        m.texcoords = Some((0..8).map(|i| Vec2::new(i as f32, 0.5)).collect());
        let f = m.flat_shaded();
        assert_eq!(f.triangle_count(), 12);
        assert_eq!(f.positions.len(), 36);
        assert_eq!(f.indices, (0..36).collect::<Vec<u32>>());
        let tc = f.texcoords.as_ref().unwrap();
        for (t, src) in m.indices.chunks(3).enumerate() {
            for k in 0..3 {
                assert_eq!(f.positions[3 * t + k], m.positions[src[k] as usize]);
                assert_eq!(tc[3 * t + k], Vec2::new(src[k] as f32, 0.5));
            }
            // Every face of this cube is axis-aligned: the face normal is the axis along
            // which all three corners share the same coordinate, signed by that coordinate.
            let [p0, p1, p2] = [0, 1, 2].map(|k| m.positions[src[k] as usize]);
            let axis = (0..3).find(|&a| p0[a] == p1[a] && p1[a] == p2[a]).unwrap();
            let mut expect = Vec3::ZERO;
            expect[axis] = p0[axis];
            for k in 0..3 {
                assert_eq!(f.normals[3 * t + k], expect);
            }
        }
        f.validate(Path::new("flat")).unwrap();
    }

    #[test]
    fn flat_shaded_degenerate_triangle_gets_zero_normal() {
        let m = Mesh {
            positions: vec![Vec3::ZERO, Vec3::X, Vec3::X * 2.0],
            normals: vec![Vec3::Y; 3],
            texcoords: None,
            colors: None,
            indices: vec![0, 1, 2],
            topology: Topology::Triangles,
        };
        let f = m.flat_shaded();
        assert_eq!(f.normals, vec![Vec3::ZERO; 3]);
        assert!(f.texcoords.is_none());
    }

    #[test]
    fn bounds_of_points() {
        let m = Mesh {
            positions: vec![
                Vec3::new(1.0, -2.0, 3.0),
                Vec3::new(-4.0, 5.0, 0.5),
                Vec3::new(0.0, 0.0, -6.0),
            ],
            ..Default::default()
        };
        assert_eq!(
            m.bounds(),
            (Vec3::new(-4.0, -2.0, -6.0), Vec3::new(1.0, 5.0, 3.0))
        );
        assert_eq!(Mesh::default().bounds(), (Vec3::ZERO, Vec3::ZERO));
    }

    #[test]
    fn validate_catches_each_broken_invariant() {
        let good = shared_cube();
        good.validate(Path::new("cube")).unwrap();
        let label = Path::new("label.obj");
        let check = |m: Mesh, needle: &str| {
            let e = m.validate(label).unwrap_err();
            let s = e.to_string();
            assert!(matches!(e, Error::Mesh { ref path, .. } if path == label));
            assert!(s.contains(needle), "{s:?} lacks {needle:?}");
        };
        let mut m = good.clone();
        m.normals.pop();
        check(m, "normals");
        let mut m = good.clone();
        m.texcoords = Some(vec![Vec2::ZERO; 7]);
        check(m, "texcoords");
        let mut m = good.clone();
        m.indices.pop();
        check(m, "whole number");
        let mut m = good.clone();
        m.indices[4] = 8;
        check(m, "out of range");
        let mut m = good.clone();
        m.positions[2].y = f32::NAN;
        check(m, "position");
        let mut m = good.clone();
        m.normals[2].z = f32::INFINITY;
        check(m, "normal");
        let mut m = good;
        m.texcoords = Some(vec![Vec2::new(0.0, f32::NAN); 8]);
        check(m, "texcoord");
    }

    #[test]
    fn broken_indices_do_not_panic() {
        let mut m = shared_cube();
        m.indices.extend([0, 1, 99, 7]);
        m.compute_smooth_normals();
        assert_eq!(m.flat_shaded().triangle_count(), 12);
    }
}
