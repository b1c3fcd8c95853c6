//! Skipping what a scene does not need: which work a frame can leave out, and the tests
//! that decide it. [`Skips`] switches each skip on or off (all on by default), so that the
//! benchmarks can measure each one against its absence in one run.
//!
//! - shader variants specialised to the object: no texture (no sampler, no texcoord
//!   attribute), zero specular (no specular code), the scene's light count (no loop over
//!   unused lights), directional lights only (no light vector from the position);
//! - back-face culling of closed meshes ([`is_closed`]), where nothing can show their
//!   inside: not mirrored, and entirely in front of the near plane. One predicate decides
//!   it per object ([`culls_back_faces`], on the closedness of [`closed_objects`]), and
//!   both the GL renderer and the CPU reference (`crate::backend::reference::render_linear_with`)
//!   call it, so that they cull the same objects;
//! - frustum culling of objects whose bounding sphere is outside the view ([`Frustum`]);
//! - front-to-back order, so that early depth rejection skips hidden fragments;
//! - uniforms and state set only when they change ([`Tracker`]).
//!
//! Measured and not taken: the normal matrix of a rotation times a uniform scale without
//! an inverse ([`uniform_scale`]).

use std::collections::HashMap;
use std::sync::Arc;

use glam::{DMat3, DMat4, DVec3, DVec4};

use crate::pipeline::Variant;
use crate::scene::Shape;
use crate::scene::frame::FrameUniforms;
use crate::scene::load::LoadedScene;
use crate::scene::mesh::Mesh;

/// Which skips the renderer applies. [`Default`] is all of them; [`Skips::NONE`] none (the
/// general shader, every object drawn in scene order with no culling, every uniform set
/// on every draw).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Skips {
    /// Untextured objects get a variant without sampler and texcoord attribute (else the
    /// general variant samples a 1x1 white texture).
    pub specialise_texture: bool,
    /// Objects whose specular reflectance, or every light's specular intensity, is zero get
    /// a variant without specular code (`NO_SPECULAR`).
    pub specialise_specular: bool,
    /// `LIGHT_COUNT` is the scene's light count (else the most, 8, with the unused lights
    /// zero).
    pub specialise_light_count: bool,
    /// Scenes whose lights are all directional get `LIGHTS_DIRECTIONAL`: the light vector
    /// does not depend on the position.
    pub specialise_directional: bool,
    /// Cull back faces of closed meshes.
    pub cull_back_faces: bool,
    /// Skip objects whose bounding sphere is outside the view frustum.
    pub frustum_cull: bool,
    /// Draw objects nearest first.
    pub front_to_back: bool,
    /// Set uniforms and state only when they change.
    pub redundant_state: bool,
}

impl Default for Skips {
    fn default() -> Self {
        Skips::ALL
    }
}

impl Skips {
    /// Every skip on (the default).
    pub const ALL: Skips = Skips {
        specialise_texture: true,
        specialise_specular: true,
        specialise_light_count: true,
        specialise_directional: true,
        cull_back_faces: true,
        frustum_cull: true,
        front_to_back: true,
        redundant_state: true,
    };

    /// No skip at all.
    pub const NONE: Skips = Skips {
        specialise_texture: false,
        specialise_specular: false,
        specialise_light_count: false,
        specialise_directional: false,
        cull_back_faces: false,
        frustum_cull: false,
        front_to_back: false,
        redundant_state: false,
    };
}

/// Whether the shape's mesh is closed, when the shape alone says so: sphere, cube and torus
/// are; the plane is not; a mesh file must be looked at ([`is_closed`]).
pub fn shape_is_closed(shape: &Shape) -> Option<bool> {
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
pub fn is_closed(mesh: &Mesh) -> bool {
    let mut ids: HashMap<[u32; 3], u32> = HashMap::with_capacity(mesh.positions.len());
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
    // Directed edges as a << 32 | b; closed and consistently wound exactly when every
    // directed edge is unique and the reversed edges are the same set.
    let mut edges: Vec<u64> = Vec::with_capacity(mesh.indices.len());
    for t in mesh.indices.chunks_exact(3) {
        let v = [0, 1, 2].map(|k| weld.get(t[k] as usize).copied());
        let [Some(a), Some(b), Some(c)] = v else {
            return false;
        };
        if a == b || b == c || a == c {
            continue;
        }
        let e = |x: u32, y: u32| (u64::from(x) << 32) | u64::from(y);
        edges.extend([e(a, b), e(b, c), e(c, a)]);
    }
    let mut reversed: Vec<u64> = edges.iter().map(|e| e.rotate_left(32)).collect();
    edges.sort_unstable();
    reversed.sort_unstable();
    !edges.is_empty() && edges.windows(2).all(|w| w[0] != w[1]) && edges == reversed
}

/// Per loaded object of `scene`, whether its mesh is closed, as back-face culling takes
/// it: from the scene's [`Shape`] ([`shape_is_closed`]) when the scene's objects and the
/// loaded ones correspond one to one (each primitive gives one object), else from
/// `mesh_closed` — [`is_closed`], or a cache of it (the GL renderer keeps one per mesh).
///
/// With `skips.cull_back_faces` off nothing is culled whatever the answer, so no mesh is
/// looked at and every object counts as open.
pub fn closed_objects(
    scene: &LoadedScene,
    skips: &Skips,
    mut mesh_closed: impl FnMut(&Arc<Mesh>) -> bool,
) -> Vec<bool> {
    if !skips.cull_back_faces {
        return vec![false; scene.objects.len()];
    }
    let shapes = &scene.scene.objects;
    let by_shape = shapes.len() == scene.objects.len();
    scene
        .objects
        .iter()
        .enumerate()
        .map(|(i, o)| {
            by_shape
                .then(|| shape_is_closed(&shapes[i].shape))
                .flatten()
                .unwrap_or_else(|| mesh_closed(&o.mesh))
        })
        .collect()
}

/// Whether an object is drawn with its back faces culled: `skips` cull back faces, its
/// mesh is `closed` ([`closed_objects`]), its `model` matrix — as the object is rendered,
/// relative to the frame's origin — does not mirror (a mirror turns the winding around),
/// and its bounding sphere (`bounds`, in object space) under `model` lies entirely beyond
/// the near plane of `frustum` (a mesh cut by the near plane shows its inside).
///
/// The GL renderer enables `GL_CULL_FACE` for the object exactly when this holds; the
/// reference then drops the triangles GL drops, those clockwise in window coordinates
/// (counter-clockwise front faces, `glFrontFace(GL_CCW)`).
pub fn culls_back_faces(
    skips: &Skips,
    closed: bool,
    model: &DMat4,
    bounds: &BoundingSphere,
    frustum: &Frustum,
) -> bool {
    skips.cull_back_faces
        && closed
        && DMat3::from_mat4(*model).determinant() > 0.0
        && frustum.beyond_near(&bounds.transformed(model))
}

/// Per object of `scene`, whether it is drawn with back faces culled under `skips` in
/// `frame`: [`culls_back_faces`] on the closedness of [`closed_objects`] (a mesh shared by
/// several objects is checked once), with each object's model matrix relative to the
/// frame's origin and its bounding sphere. The decision every backend takes: the reference
/// renderer and the legacy pipeline call this; the GL renderer makes the same calls per
/// object as it places them (turntables move them).
pub fn cull_decisions(scene: &LoadedScene, skips: &Skips, frame: &FrameUniforms) -> Vec<bool> {
    let mut checked: HashMap<*const Mesh, bool> = HashMap::new();
    let closed = closed_objects(scene, skips, |mesh| {
        *checked
            .entry(Arc::as_ptr(mesh))
            .or_insert_with(|| is_closed(mesh))
    });
    let frustum = Frustum::new(&(frame.proj * frame.view));
    scene
        .objects
        .iter()
        .zip(closed)
        .map(|(object, closed)| {
            culls_back_faces(
                skips,
                closed,
                &frame.model(&object.model),
                &BoundingSphere::of_mesh(&object.mesh),
                &frustum,
            )
        })
        .collect()
}

/// The view depth by which `front_to_back` orders objects: how far in front of the eye the
/// centre of the object's world bounding sphere is.
pub fn view_depth(view: &DMat4, world: &BoundingSphere) -> f64 {
    -(view.transform_point3(world.centre).z)
}

/// Sorts `order` nearest first by `depth` (stable: objects at equal depth keep their
/// order).
pub fn sort_front_to_back(order: &mut [usize], depth: impl Fn(usize) -> f64) {
    order.sort_by(|&a, &b| depth(a).total_cmp(&depth(b)));
}

/// The order in which the objects of `scene` are drawn under `skips` in `frame`: scene
/// order, or with `front_to_back` nearest first by [`view_depth`]. The GL renderer sorts
/// this way as it places objects; the reference draws in this order too, so that where two
/// objects tie exactly in the depth buffer (`LESS`: the first drawn stays) both keep the
/// same one.
pub fn draw_order(scene: &LoadedScene, skips: &Skips, frame: &FrameUniforms) -> Vec<usize> {
    let mut order: Vec<usize> = (0..scene.objects.len()).collect();
    if skips.front_to_back && order.len() > 1 {
        let depths: Vec<f64> = scene
            .objects
            .iter()
            .map(|o| {
                let world = BoundingSphere::of_mesh(&o.mesh).transformed(&frame.model(&o.model));
                view_depth(&frame.view, &world)
            })
            .collect();
        sort_front_to_back(&mut order, |i| depths[i]);
    }
    order
}

/// A sphere that contains a mesh.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BoundingSphere {
    /// Centre.
    pub centre: DVec3,
    /// Radius.
    pub radius: f64,
}

impl BoundingSphere {
    /// The sphere about the centre of the mesh's bounding box through its farthest vertex.
    pub fn of_mesh(mesh: &Mesh) -> Self {
        let (lo, hi) = mesh.bounds();
        let centre = (lo.as_dvec3() + hi.as_dvec3()) * 0.5;
        let radius = mesh
            .positions
            .iter()
            .map(|p| (p.as_dvec3() - centre).length())
            .fold(0.0, f64::max);
        BoundingSphere { centre, radius }
    }

    /// The sphere transformed by `model` (the radius grows by the largest axis scale, so it
    /// still contains the transformed mesh).
    pub fn transformed(&self, model: &DMat4) -> Self {
        let m = DMat3::from_mat4(*model);
        let scale = [m.x_axis, m.y_axis, m.z_axis]
            .iter()
            .map(|a| a.length())
            .fold(0.0, f64::max);
        BoundingSphere {
            centre: model.transform_point3(self.centre),
            radius: self.radius * scale,
        }
    }
}

/// The six planes of a view frustum, each `n . p + d >= 0` inside (n not normalized).
#[derive(Clone, Copy, Debug)]
pub struct Frustum {
    planes: [DVec4; 6],
}

impl Frustum {
    /// The frustum of `proj * view` (Gribb and Hartmann: rows of the clip matrix).
    pub fn new(view_proj: &DMat4) -> Self {
        let r = |i: usize| view_proj.row(i);
        let (x, y, z, w) = (r(0), r(1), r(2), r(3));
        Frustum {
            planes: [w + x, w - x, w + y, w - y, w + z, w - z],
        }
    }

    /// Whether any part of `s` may be inside (conservative: true near the corners).
    pub fn intersects(&self, s: &BoundingSphere) -> bool {
        self.planes.iter().all(|p| {
            let n = p.truncate();
            let len = n.length();
            len == 0.0 || (n.dot(s.centre) + p.w) / len >= -s.radius
        })
    }

    /// Whether `s` lies entirely on the inner side of the near plane (so clipping never
    /// opens a closed mesh inside it).
    pub fn beyond_near(&self, s: &BoundingSphere) -> bool {
        let p = self.planes[4];
        let n = p.truncate();
        let len = n.length();
        len > 0.0 && (n.dot(s.centre) + p.w) / len > s.radius
    }
}

/// Whether the 3x3 part of `model` is a rotation times a uniform scale (columns
/// orthogonal and of one length, no mirror), to a relative tolerance of 1e-12: then its
/// inverse-transpose is the matrix itself divided by the scale squared. The renderer does
/// not take this skip: the test costs more than the 3x3 inverse it would save (measured by
/// `bench --suite skips`), and it runs once per object per upload, not per frame.
pub fn uniform_scale(m: &DMat3) -> Option<f64> {
    let cols = [m.x_axis, m.y_axis, m.z_axis];
    let s2 = cols[0].length_squared();
    let tol = 1e-12 * s2;
    let orthogonal = cols[0].dot(cols[1]).abs() <= tol
        && cols[1].dot(cols[2]).abs() <= tol
        && cols[0].dot(cols[2]).abs() <= tol;
    let equal = cols.iter().all(|c| (c.length_squared() - s2).abs() <= tol);
    (s2 > 0.0 && s2.is_finite() && orthogonal && equal && m.determinant() > 0.0).then(|| s2.sqrt())
}

/// What the renderer last set on its context: a frame sets a uniform or a piece of state
/// only when it differs. Keys are plain data; a new scene (or an upload, which binds
/// objects of its own) forgets everything.
#[derive(Debug, Default)]
pub struct Tracker {
    scene: u64,
    fixed_state: bool,
    cull: Option<bool>,
    program: Option<Variant>,
    texture: Option<usize>,
    frame: HashMap<Variant, u64>,
    object: HashMap<Variant, (usize, u64)>,
}

impl Tracker {
    /// Forgets everything.
    pub fn invalidate(&mut self) {
        *self = Tracker::default();
    }

    /// Starts a frame of scene `id`; with `enabled` false, every question below answers
    /// "set it" (every uniform and state on every draw).
    pub fn begin(&mut self, id: u64, enabled: bool) {
        if !enabled || id != self.scene {
            self.invalidate();
            self.scene = id;
        }
    }

    /// Whether the fixed state (depth test, front face, clear values) must be set.
    pub fn fixed_state(&mut self) -> bool {
        !std::mem::replace(&mut self.fixed_state, true)
    }

    /// Whether culling must be switched to `on`.
    pub fn cull(&mut self, on: bool) -> bool {
        self.cull.replace(on) != Some(on)
    }

    /// Whether the program of `v` must be bound.
    pub fn program(&mut self, v: Variant) -> bool {
        self.program.replace(v) != Some(v)
    }

    /// Whether texture `key` must be bound to unit 0.
    pub fn texture(&mut self, key: usize) -> bool {
        self.texture.replace(key) != Some(key)
    }

    /// Whether the frame uniforms (camera, lights) of generation `generation` must be set
    /// on the program of `v`.
    pub fn frame_uniforms(&mut self, v: Variant, generation: u64) -> bool {
        self.frame.insert(v, generation) != Some(generation)
    }

    /// Whether object `index`'s uniforms of generation `generation` must be set on the
    /// program of `v`.
    pub fn object_uniforms(&mut self, v: Variant, index: usize, generation: u64) -> bool {
        self.object.insert(v, (index, generation)) != Some((index, generation))
    }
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
    fn frustum_keeps_visible_spheres_only() {
        let view =
            glam::dcamera::rh::view::look_at_mat4(DVec3::new(0.0, 0.0, 3.0), DVec3::ZERO, DVec3::Y);
        let proj =
            glam::dcamera::rh::proj::opengl::perspective(45f64.to_radians(), 1.0, 0.1, 100.0);
        let f = Frustum::new(&(proj * view));
        let at = |x: f64, y: f64, z: f64, r: f64| BoundingSphere {
            centre: DVec3::new(x, y, z),
            radius: r,
        };
        assert!(f.intersects(&at(0.0, 0.0, 0.0, 1.0)));
        assert!(!f.intersects(&at(10.0, 0.0, 0.0, 1.0)));
        assert!(f.intersects(&at(2.0, 0.0, 0.0, 1.0)), "straddles the edge");
        assert!(!f.intersects(&at(0.0, 0.0, 5.0, 1.0)), "behind the camera");
        assert!(!f.intersects(&at(0.0, 0.0, -200.0, 1.0)), "beyond far");
        assert!(f.beyond_near(&at(0.0, 0.0, 0.0, 1.0)));
        assert!(
            !f.beyond_near(&at(0.0, 0.0, 2.5, 1.0)),
            "cut by the near plane"
        );
    }

    #[test]
    fn culling_needs_a_closed_unmirrored_mesh_beyond_the_near_plane() {
        // Camera at z = 3 looking at the origin, near plane at 0.1.
        let view =
            glam::dcamera::rh::view::look_at_mat4(DVec3::new(0.0, 0.0, 3.0), DVec3::ZERO, DVec3::Y);
        let proj =
            glam::dcamera::rh::proj::opengl::perspective(45f64.to_radians(), 1.0, 0.1, 100.0);
        let f = Frustum::new(&(proj * view));
        let unit = BoundingSphere::of_mesh(&cube());
        let at = |z: f64| DMat4::from_translation(DVec3::new(0.0, 0.0, z));
        let cull = |skips: &Skips, closed: bool, model: &DMat4| {
            culls_back_faces(skips, closed, model, &unit, &f)
        };
        let all = Skips::ALL;
        assert!(
            cull(&all, true, &DMat4::IDENTITY),
            "closed, in front: culled"
        );
        assert!(!cull(&all, false, &DMat4::IDENTITY), "open mesh");
        let mirrored = DMat4::from_scale(DVec3::new(-1.0, 1.0, 1.0));
        assert!(!cull(&all, true, &mirrored), "mirrored model");
        // Two mirrors are a rotation.
        let twice = DMat4::from_scale(DVec3::new(-1.0, -1.0, 1.0));
        assert!(cull(&all, true, &twice), "two mirrors");
        assert!(!cull(&all, true, &DMat4::ZERO), "singular model");
        // The cube's sphere (radius sqrt 3) reaches the near plane at z = 3 - 0.1 - sqrt 3.
        assert!(cull(&all, true, &at(1.0)));
        assert!(!cull(&all, true, &at(1.5)), "crossing the near plane");
        assert!(!cull(&all, true, &at(3.0)), "around the camera");
        assert!(!cull(&all, true, &at(5.0)), "behind the camera");
        let off = Skips {
            cull_back_faces: false,
            ..Skips::ALL
        };
        assert!(!cull(&off, true, &DMat4::IDENTITY), "skip off");
        assert!(!cull(&Skips::NONE, true, &DMat4::IDENTITY), "no skips");
    }

    #[test]
    fn closedness_from_the_shape_when_objects_match_else_from_the_mesh() {
        let text = "[[object]]\nprimitive = \"cube\"\n[[object]]\nprimitive = \"plane\"\n";
        let s = crate::scene::Scene::from_toml_str(
            text,
            std::path::Path::new("."),
            std::path::Path::new("<test>"),
        )
        .unwrap();
        let mut loaded = LoadedScene::load(s).unwrap();
        let asked = std::cell::Cell::new(0);
        let ask = |m: &Arc<Mesh>| {
            asked.set(asked.get() + 1);
            is_closed(m)
        };
        // The shape tells: a plane is open whatever its mesh, and no mesh is looked at.
        loaded.objects[1].mesh = Arc::new(sphere(8, 4).unwrap());
        assert_eq!(closed_objects(&loaded, &Skips::ALL, ask), [true, false]);
        assert_eq!(closed_objects(&loaded, &Skips::NONE, ask), [false, false]);
        assert_eq!(asked.get(), 0);
        // Counts that differ (an OBJ of several parts): each mesh is looked at.
        let mut extra = loaded.objects[0].clone();
        extra.mesh = Arc::new(plane(2).unwrap());
        loaded.objects.push(extra);
        assert_eq!(
            closed_objects(&loaded, &Skips::ALL, ask),
            [true, true, false]
        );
        assert_eq!(asked.get(), 3);
    }

    #[test]
    fn bounding_sphere_follows_the_model() {
        let s = BoundingSphere::of_mesh(&cube());
        assert!((s.radius - 3f64.sqrt()).abs() < 1e-6 && s.centre.length() < 1e-9);
        let m = DMat4::from_scale_rotation_translation(
            DVec3::new(1.0, 3.0, 2.0),
            glam::DQuat::from_rotation_y(1.0),
            DVec3::X,
        );
        let t = s.transformed(&m);
        assert!((t.radius - 3.0 * 3f64.sqrt()).abs() < 1e-6);
        assert!((t.centre - DVec3::X).length() < 1e-12);
    }

    #[test]
    fn uniform_scale_only_for_rotations_times_a_scale() {
        let r = DMat3::from_rotation_y(0.7) * DMat3::from_rotation_x(0.2);
        assert_eq!(
            uniform_scale(&(r * 2.0)).map(|s| (s * 1e9).round()),
            Some(2e9)
        );
        assert_eq!(
            uniform_scale(&DMat3::from_diagonal(DVec3::new(1.0, 2.0, 1.0))),
            None
        );
        assert_eq!(
            uniform_scale(&DMat3::from_diagonal(DVec3::new(-1.0, 1.0, 1.0))),
            None
        );
        assert_eq!(uniform_scale(&DMat3::ZERO), None);
    }

    #[test]
    fn tracker_answers_set_once_per_change() {
        let v = crate::pipeline::Variant::all()[0];
        let mut t = Tracker::default();
        t.begin(1, true);
        assert!(t.fixed_state() && !t.fixed_state());
        assert!(t.cull(true) && !t.cull(true) && t.cull(false));
        assert!(t.program(v) && !t.program(v));
        assert!(t.frame_uniforms(v, 0) && !t.frame_uniforms(v, 0) && t.frame_uniforms(v, 1));
        assert!(t.object_uniforms(v, 0, 0) && !t.object_uniforms(v, 0, 0));
        assert!(t.object_uniforms(v, 1, 0));
        t.begin(1, true);
        assert!(!t.program(v), "same scene: remembered");
        t.begin(2, true);
        assert!(t.program(v), "another scene: forgotten");
        t.begin(2, false);
        assert!(t.program(v), "disabled: always set");
    }
}
