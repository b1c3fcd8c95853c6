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
//! - uniforms and state set only when they change (the GL renderer's state tracker,
//!   `crate::backend::opengl`);
//! - occlusion queries: small heavy objects behind an occluder are drawn last, each only
//!   where a query on its box passes ([`queried_objects`]);
//! - a depth pre-pass where objects overlap a lot and the draw order cannot put the near
//!   ones first ([`depth_prepass`]).
//!
//! Measured and not taken: the normal matrix of a rotation times a uniform scale without
//! an inverse ([`uniform_scale`]).
//!
//! This module holds the flags and the decisions every backend shares; the tests they
//! rest on are in `topology.rs` (closed meshes), `bounds.rs` (bounding spheres, the view
//! frustum), `order.rs` (draw order) and `occlusion.rs` (image coverage: occlusion
//! queries and the pre-pass), re-exported here.

mod bounds;
mod occlusion;
mod order;
mod topology;

use std::collections::HashMap;
use std::sync::Arc;

use glam::{DMat3, DMat4};

pub(crate) use bounds::{BoundingSphere, Frustum, uniform_scale};
pub(crate) use occlusion::{
    Coverage, box_corners, depth_prepass, overdraw, queried_last, queried_objects, scene_coverage,
    screen_share,
};
pub(crate) use order::{draw_order, sort_front_to_back, view_depth};
pub(crate) use topology::{closed_objects, is_closed};

use crate::scene::frame::FrameUniforms;
use crate::scene::load::LoadedScene;
use crate::scene::mesh::Mesh;

/// Which skips the renderer applies. [`Default`] is all of them; [`Skips::NONE`] none (the
/// general shader, every object drawn in scene order with no culling, every uniform set
/// on every draw).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Skips {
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
    /// Only scenes with a light that has a spot cone or attenuation get `LIGHT_FALLOFF`
    /// (else every corrected-set program computes the falloff, a factor of 1).
    pub specialise_falloff: bool,
    /// Cull back faces of closed meshes.
    pub cull_back_faces: bool,
    /// Skip objects whose bounding sphere is outside the view frustum.
    pub frustum_cull: bool,
    /// Draw objects nearest first.
    pub front_to_back: bool,
    /// Set uniforms and state only when they change.
    pub redundant_state: bool,
    /// Draw small heavy objects behind an occluder only where an occlusion query on their
    /// box passes ([`queried_objects`]).
    pub occlusion_queries: bool,
    /// Draw depth first where the objects overlap a lot ([`depth_prepass`]).
    pub depth_prepass: bool,
}

impl Default for Skips {
    fn default() -> Self {
        Skips::ALL
    }
}

impl Skips {
    /// Every skip on (the default).
    pub(crate) const ALL: Skips = Skips {
        specialise_texture: true,
        specialise_specular: true,
        specialise_light_count: true,
        specialise_directional: true,
        specialise_falloff: true,
        cull_back_faces: true,
        frustum_cull: true,
        front_to_back: true,
        redundant_state: true,
        occlusion_queries: true,
        depth_prepass: true,
    };

    /// No skip at all.
    pub(crate) const NONE: Skips = Skips {
        specialise_texture: false,
        specialise_specular: false,
        specialise_light_count: false,
        specialise_directional: false,
        specialise_falloff: false,
        cull_back_faces: false,
        frustum_cull: false,
        front_to_back: false,
        redundant_state: false,
        occlusion_queries: false,
        depth_prepass: false,
    };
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
pub(crate) fn culls_back_faces(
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

/// Per object of `scene`, whether its surface is closed: [`closed_objects`], a mesh shared
/// by several objects checked once.
pub(crate) fn closed_per_object(scene: &LoadedScene) -> Vec<bool> {
    let mut checked: HashMap<*const Mesh, bool> = HashMap::new();
    closed_objects(scene, |mesh| {
        *checked
            .entry(Arc::as_ptr(mesh))
            .or_insert_with(|| is_closed(mesh))
    })
}

/// Per object of `scene`, whether it is drawn with back faces culled under `skips` in
/// `frame`: [`cull_decisions_of`] on [`closed_per_object`].
pub(crate) fn cull_decisions(
    scene: &LoadedScene,
    skips: &Skips,
    frame: &FrameUniforms,
) -> Vec<bool> {
    cull_decisions_of(scene, skips, frame, &closed_per_object(scene))
}

/// Per object of `scene`, whether it is drawn with back faces culled under `skips` in
/// `frame`: [`culls_back_faces`] on its closedness `closed` ([`closed_objects`]), with
/// each object's model matrix relative to the frame's origin and its bounding sphere. The
/// decision every backend takes: the reference renderer and the legacy pipeline call
/// this; the GL renderer makes the same calls per object as it places them (turntables
/// move them).
pub(crate) fn cull_decisions_of(
    scene: &LoadedScene,
    skips: &Skips,
    frame: &FrameUniforms,
    closed: &[bool],
) -> Vec<bool> {
    let frustum = Frustum::new(&(frame.proj * frame.view));
    scene
        .objects
        .iter()
        .zip(closed)
        .map(|(object, &closed)| {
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::mesh::cube;
    use glam::DVec3;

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
}
