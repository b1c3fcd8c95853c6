//! Draw order: nearest first by view depth, so that early depth rejection skips hidden
//! fragments; every backend draws in the same order.

use glam::DMat4;

use crate::scene::frame::FrameUniforms;
use crate::scene::load::LoadedScene;
use crate::scene::skip::{BoundingSphere, Skips, queried_last, queried_objects, scene_coverage};

/// The view depth by which `front_to_back` orders objects: how far in front of the eye the
/// centre of the object's world bounding sphere is.
pub(crate) fn view_depth(view: &DMat4, world: &BoundingSphere) -> f64 {
    -(view.transform_point3(world.centre).z)
}

/// Sorts `order` nearest first by `depth` (stable: objects at equal depth keep their
/// order).
pub(crate) fn sort_front_to_back(order: &mut [usize], depth: impl Fn(usize) -> f64) {
    order.sort_by(|&a, &b| depth(a).total_cmp(&depth(b)));
}

/// The order in which the objects of `scene` are drawn under `skips` in `frame`: scene
/// order, or with `front_to_back` nearest first by [`view_depth`]; with
/// `occlusion_queries`, the objects that are queried ([`queried_objects`]) after the
/// others. The GL renderer sorts this way as it places objects; the reference draws in
/// this order too, so that where two objects tie exactly in the depth buffer (`LESS`: the
/// first drawn stays) both keep the same one.
pub(crate) fn draw_order(scene: &LoadedScene, skips: &Skips, frame: &FrameUniforms) -> Vec<usize> {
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
    if skips.occlusion_queries && order.len() > 1 {
        let coverage = scene_coverage(scene, skips, frame);
        queried_last(&mut order, &queried_objects(skips, &coverage));
    }
    order
}
