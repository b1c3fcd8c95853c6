//! Hidden objects and overdraw: which objects are drawn only where an occlusion query on
//! their box says some of it shows, and when a frame lays down depth first (a depth
//! pre-pass). Both rest on one estimate, the share of the image an object's bounding
//! sphere covers ([`screen_share`]).
//!
//! The rules (the thresholds are where `bench --suite skips` measured a gain on llvmpipe):
//!
//! - an **occluder** is an object in view that covers at least [`OCCLUDER_SHARE`] of the
//!   image, or reaches the near plane;
//! - an object is **queried** when the frame has an occluder and the object is in view,
//!   wholly beyond the near plane (so that its box is never clipped open), not itself an
//!   occluder, and has at least [`MIN_QUERIED_TRIANGLES`] triangles (its box is 12);
//!   queried objects are drawn after the others, each only if its box passes the depth
//!   test somewhere;
//! - a frame draws depth first when the shares of the objects in view sum to at least
//!   [`PREPASS_OVERDRAW`] times the share of the rectangle that holds them all ([`overdraw`]:
//!   each pixel of that rectangle covered that many times on average), and the draw order
//!   cannot put the near first: in at least half of the steps from one object in view to
//!   the next, the next one's nearest point is nearer than the last one's (objects inside
//!   others, whose centres tie). Where the order is right, early depth rejection already
//!   skips what is hidden, and the pre-pass only doubles the vertex work (measured).

use glam::{DMat4, DVec3, DVec4};

use crate::scene::frame::FrameUniforms;
use crate::scene::load::LoadedScene;
use crate::scene::skip::{BoundingSphere, Frustum, Skips};

/// An object that covers this share of the image (or more) is drawn before any query.
pub(crate) const OCCLUDER_SHARE: f64 = 0.1;

/// Objects with fewer triangles are drawn without a query.
pub(crate) const MIN_QUERIED_TRIANGLES: usize = 1024;

/// The estimated overdraw ([`overdraw`]) at which a frame draws depth first.
pub(crate) const PREPASS_OVERDRAW: f64 = 3.0;

/// The share of the image that `world` (a sphere relative to the frame's origin) covers
/// under `view` and `proj`: the area of the disc its tangent cone cuts from the image
/// plane on the view axis over the image's area, at most 1; 1 for a sphere around the
/// eye.
pub(crate) fn screen_share(view: &DMat4, proj: &DMat4, world: &BoundingSphere) -> f64 {
    screen_disc(view, proj, world).map_or(1.0, |(_, (rx, ry))| {
        (std::f64::consts::PI * rx * ry / 4.0).min(1.0)
    })
}

/// The centre and the half-axes, in normalized device coordinates (the image is -1..1 both
/// ways), of the disc of [`screen_share`]; `None` for a sphere around the eye.
fn screen_disc(
    view: &DMat4,
    proj: &DMat4,
    world: &BoundingSphere,
) -> Option<((f64, f64), (f64, f64))> {
    let eye = view.transform_point3(world.centre);
    let (z, r) = (-eye.z, world.radius);
    if z <= r {
        return None;
    }
    // tan of the cone's half-angle; the projection scales it to NDC.
    let t = r / (z * z - r * r).sqrt();
    let c = proj.project_point3(eye);
    Some((
        (c.x, c.y),
        (t * proj.x_axis.x.abs(), t * proj.y_axis.y.abs()),
    ))
}

/// The part of the image (`x0, y0, x1, y1` in NDC, within -1..1) that holds the disc of
/// `world`: all of it for a sphere around the eye.
fn screen_rect(view: &DMat4, proj: &DMat4, world: &BoundingSphere) -> [f64; 4] {
    let clip = |v: f64| v.clamp(-1.0, 1.0);
    screen_disc(view, proj, world).map_or([-1.0, -1.0, 1.0, 1.0], |((x, y), (rx, ry))| {
        [clip(x - rx), clip(y - ry), clip(x + rx), clip(y + ry)]
    })
}

/// What the rules ask of one object in one frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Coverage {
    /// In view (the frustum test, or always without frustum culling).
    pub visible: bool,
    /// Wholly beyond the near plane.
    pub beyond_near: bool,
    /// [`screen_share`] of its bounding sphere.
    pub share: f64,
    /// The view depth of its bounding sphere's nearest point.
    pub nearest: f64,
    /// The part of the image that holds its disc (`x0, y0, x1, y1`, NDC).
    pub rect: [f64; 4],
    /// Its triangle count.
    pub triangles: usize,
}

impl Coverage {
    /// The coverage of an object of `triangles` triangles whose sphere relative to the
    /// frame's origin is `world`.
    pub(crate) fn new(
        skips: &Skips,
        frustum: &Frustum,
        view: &DMat4,
        proj: &DMat4,
        world: &BoundingSphere,
        triangles: usize,
    ) -> Self {
        Coverage {
            visible: !skips.frustum_cull || frustum.intersects(world),
            beyond_near: frustum.beyond_near(world),
            share: screen_share(view, proj, world),
            nearest: -view.transform_point3(world.centre).z - world.radius,
            rect: screen_rect(view, proj, world),
            triangles,
        }
    }

    fn occludes(&self) -> bool {
        self.visible && (self.share >= OCCLUDER_SHARE || !self.beyond_near)
    }
}

/// The coverage of every object of `scene` in `frame`, placed by its own model matrix.
pub(crate) fn scene_coverage(
    scene: &LoadedScene,
    skips: &Skips,
    frame: &FrameUniforms,
) -> Vec<Coverage> {
    let frustum = Frustum::new(&(frame.proj * frame.view));
    scene
        .objects
        .iter()
        .map(|o| {
            let world = BoundingSphere::of_mesh(&o.mesh).transformed(&frame.model(&o.model));
            let triangles = o.mesh.triangle_count();
            Coverage::new(skips, &frustum, &frame.view, &frame.proj, &world, triangles)
        })
        .collect()
}

/// Per object, whether it is queried under `skips` (the rule of the module's doc).
pub(crate) fn queried_objects(skips: &Skips, objects: &[Coverage]) -> Vec<bool> {
    let any_occluder = skips.occlusion_queries && objects.iter().any(Coverage::occludes);
    objects
        .iter()
        .map(|c| {
            any_occluder
                && c.visible
                && c.beyond_near
                && !c.occludes()
                && c.triangles >= MIN_QUERIED_TRIANGLES
        })
        .collect()
}

/// Moves the queried objects of `order` after the others, keeping the order within each
/// group (stable).
pub(crate) fn queried_last(order: &mut [usize], queried: &[bool]) {
    order.sort_by_key(|&i| queried[i]);
}

/// The estimated overdraw of the objects in view: their summed [`screen_share`]s over the
/// share of the rectangle that holds all their discs (0 with nothing in view).
pub(crate) fn overdraw(objects: &[Coverage]) -> f64 {
    let visible = objects.iter().filter(|c| c.visible);
    let sum: f64 = visible.clone().map(|c| c.share).sum();
    let hull = visible.fold([1.0, 1.0, -1.0, -1.0], |h: [f64; 4], c| {
        [
            h[0].min(c.rect[0]),
            h[1].min(c.rect[1]),
            h[2].max(c.rect[2]),
            h[3].max(c.rect[3]),
        ]
    });
    let area = ((hull[2] - hull[0]).max(0.0) * (hull[3] - hull[1]).max(0.0)) / 4.0;
    if area > 0.0 { sum / area } else { 0.0 }
}

/// Whether a frame that draws `objects` in `order` draws depth first under `skips` (the
/// rule of the module's doc).
pub(crate) fn depth_prepass(skips: &Skips, objects: &[Coverage], order: &[usize]) -> bool {
    let drawn: Vec<&Coverage> = order
        .iter()
        .map(|&i| &objects[i])
        .filter(|c| c.visible)
        .collect();
    let inverted = drawn
        .windows(2)
        .filter(|w| w[1].nearest < w[0].nearest)
        .count();
    skips.depth_prepass
        && drawn.len() > 1
        && 2 * inverted >= drawn.len() - 1
        && overdraw(objects) >= PREPASS_OVERDRAW
}

/// The 8 corners, in clip space under `view_proj * model`, of the object-space box
/// `lo..hi` grown by 1% of its diagonal on every side (so that depth rounding never puts
/// a face of the box behind the surface it contains).
pub(crate) fn box_corners(lo: DVec3, hi: DVec3, model: &DMat4, view_proj: &DMat4) -> [DVec4; 8] {
    let pad = DVec3::splat(0.01 * (hi - lo).length() + 1e-9);
    let (lo, hi) = (lo - pad, hi + pad);
    let m = *view_proj * *model;
    std::array::from_fn(|k| {
        let p = DVec3::new(
            if k & 1 == 0 { lo.x } else { hi.x },
            if k & 2 == 0 { lo.y } else { hi.y },
            if k & 4 == 0 { lo.z } else { hi.z },
        );
        m * p.extend(1.0)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn camera() -> (DMat4, DMat4) {
        let view =
            glam::dcamera::rh::view::look_at_mat4(DVec3::new(0.0, 0.0, 3.0), DVec3::ZERO, DVec3::Y);
        let proj =
            glam::dcamera::rh::proj::opengl::perspective(90f64.to_radians(), 1.0, 0.1, 100.0);
        (view, proj)
    }

    fn at(z: f64, r: f64) -> BoundingSphere {
        BoundingSphere {
            centre: DVec3::new(0.0, 0.0, z),
            radius: r,
        }
    }

    #[test]
    fn share_of_a_sphere_is_its_disc_over_the_image() {
        let (view, proj) = camera();
        let rect = screen_rect(&view, &proj, &at(0.0, 0.5));
        let t = 0.5 / (9.0f64 - 0.25).sqrt();
        assert!(
            rect.iter()
                .zip([-t, -t, t, t])
                .all(|(a, b)| (a - b).abs() < 1e-12)
        );
        // 90 degrees: the image spans tan 45 = 1 each way at unit distance. A sphere of
        // radius r at distance d has tan(half-angle) r / sqrt(d^2 - r^2).
        let t = 0.5 / (9.0f64 - 0.25).sqrt();
        let expect = std::f64::consts::PI * t * t / 4.0;
        assert!((screen_share(&view, &proj, &at(0.0, 0.5)) - expect).abs() < 1e-12);
        assert_eq!(
            screen_share(&view, &proj, &at(2.5, 1.0)),
            1.0,
            "around the eye"
        );
        assert_eq!(screen_share(&view, &proj, &at(0.0, 10.0)), 1.0, "capped");
        assert!(
            screen_share(&view, &proj, &at(-20.0, 0.5)) < screen_share(&view, &proj, &at(0.0, 0.5))
        );
    }

    fn coverage(share: f64, triangles: usize) -> Coverage {
        Coverage {
            visible: true,
            beyond_near: true,
            share,
            nearest: 1.0,
            rect: [-0.5, -0.5, 0.5, 0.5],
            triangles,
        }
    }

    #[test]
    fn only_heavy_small_objects_behind_an_occluder_are_queried() {
        let wall = coverage(0.5, 2);
        let heavy = coverage(0.01, 5000);
        let light = coverage(0.01, 100);
        let off = Skips {
            occlusion_queries: false,
            ..Skips::ALL
        };
        let on = Skips {
            occlusion_queries: true,
            ..Skips::ALL
        };
        assert_eq!(
            queried_objects(&on, &[heavy, wall, light]),
            [true, false, false]
        );
        assert_eq!(queried_objects(&off, &[heavy, wall]), [false, false]);
        assert_eq!(
            queried_objects(&on, &[heavy, heavy]),
            [false, false],
            "no occluder"
        );
        let near = Coverage {
            beyond_near: false,
            ..heavy
        };
        assert_eq!(
            queried_objects(&on, &[near, heavy]),
            [false, true],
            "near is an occluder"
        );
        let out = Coverage {
            visible: false,
            ..wall
        };
        assert_eq!(
            queried_objects(&on, &[out, heavy]),
            [false, false],
            "occluder out of view"
        );
        let mut order = [0, 1, 2, 3];
        queried_last(&mut order, &[true, false, true, false]);
        assert_eq!(order, [1, 3, 0, 2]);
    }

    #[test]
    fn prepass_where_the_shares_add_up() {
        let on = Skips {
            depth_prepass: true,
            ..Skips::ALL
        };
        // Discs of share 0.2 in a rectangle of share 0.25: 0.8 each.
        let one = coverage(0.2, 10);
        assert!((overdraw(&[one, one]) - 1.6).abs() < 1e-12);
        // Each one nearer than the one before: the order cannot help.
        let inside_out: Vec<Coverage> = (0..4)
            .map(|k| Coverage {
                nearest: 1.0 - 0.1 * k as f64,
                ..one
            })
            .collect();
        let order = [0, 1, 2, 3];
        assert!(depth_prepass(&on, &inside_out, &order), "3.2");
        assert!(!depth_prepass(&on, &inside_out[..3], &order[..3]), "2.4");
        assert!(
            !depth_prepass(&on, &inside_out, &[3, 2, 1, 0]),
            "drawn near to far"
        );
        // Two of three steps inverted: still on; one of three: off.
        assert!(depth_prepass(&on, &inside_out, &[0, 1, 3, 2]));
        assert!(!depth_prepass(&on, &inside_out, &[3, 2, 0, 1]));
        // The same discs spread over the whole image: 0.8 / 1.
        let spread: Vec<Coverage> = (0..4)
            .map(|k| Coverage {
                rect: [k as f64 / 2.0 - 1.0, -1.0, k as f64 / 2.0 - 0.5, 1.0],
                ..inside_out[k]
            })
            .collect();
        assert!((overdraw(&spread) - 0.8).abs() < 1e-12);
        assert!(!depth_prepass(&on, &spread, &order));
        let mut hidden = inside_out.clone();
        hidden[3].visible = false;
        assert!(!depth_prepass(&on, &hidden, &order));
        let off = Skips {
            depth_prepass: false,
            ..Skips::ALL
        };
        assert!(!depth_prepass(&off, &inside_out, &order));
    }

    #[test]
    fn box_corners_contain_the_box() {
        let (view, proj) = camera();
        let vp = proj * view;
        let model = DMat4::from_translation(DVec3::new(0.5, 0.0, -1.0));
        let c = box_corners(DVec3::splat(-1.0), DVec3::splat(1.0), &model, &vp);
        // Corner 0 is lo, corner 7 hi, each 1% of the diagonal (2 sqrt 3) further out.
        let pad = 0.02 * 3f64.sqrt() + 1e-9;
        let lo = model.transform_point3(DVec3::splat(-1.0 - pad));
        let hi = model.transform_point3(DVec3::splat(1.0 + pad));
        assert!((c[0] - vp * lo.extend(1.0)).length() < 1e-12);
        assert!((c[7] - vp * hi.extend(1.0)).length() < 1e-12);
    }
}
