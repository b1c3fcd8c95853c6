//! Framing: a camera fitted to what is drawn, so that a model of any size, position or up
//! axis is in the picture (`[camera] fit = true`, and always with `--mesh`).
//!
//! [`fit`] runs once, when the scene is loaded ([`LoadedScene::load`]), before any backend
//! (GL, reference, analytic, legacy) or the viewer sees the scene: they all draw the same
//! plain camera, the one [`camera_toml`] prints in the scene file's syntax.
//!
//! - The bounds are the skip layer's bounding spheres of the objects
//!   ([`BoundingSphere::of_mesh`], moved by each model matrix, in f64), merged into one.
//! - The eye looks at the sphere's centre from [`View`]'s direction, at the distance where the
//!   sphere, grown by [`MARGIN`], touches the narrower of the vertical field of view
//!   (`fovy_deg`) and the horizontal one (`2 atan(aspect tan(fovy / 2))`): the whole model is
//!   in view at any aspect ratio.
//! - `near` and `far` are the grown sphere's nearest and farthest distances from the eye, as
//!   tight as containing it allows (the depth buffer's precision is spent on the model).
//! - `up` is the model's up direction (`[camera] up`, `--up`); front, right and the views
//!   are taken about it (Y-up: the front is +Z; Z-up: the front is -Y, as CAD programs and
//!   Blender have it). Top and bottom views look along it and put the model's back (top) or
//!   front (bottom) at the top of the image.
//! - A scene whose lights are the default ([`Scene::default_lights`]) gets its light moved to
//!   the camera's key position: a point light above and to the right of the eye
//!   ([`KEY_LIGHT`]), so a fitted model is lit from the front. Lights a scene gives stay.
//!
//! [`LoadedScene::load`]: crate::scene::load::LoadedScene::load

use glam::DVec3;
use serde::Deserialize;

use crate::error::{Error, Result};
use crate::scene::load::LoadedObject;
use crate::scene::skip::BoundingSphere;
use crate::scene::{Camera, Light, LightSource, Scene};

/// How much larger than the bounding sphere the fitted view is: 5% of the radius, a small
/// margin between the model and the image's border.
pub(crate) const MARGIN: f64 = 0.05;

/// The key light's offset from the eye, in units of the eye's distance to the centre,
/// along the camera's right and up axes: 35 degrees up and to the right, seen from the
/// model.
pub(crate) const KEY_LIGHT: (f64, f64) = (0.5, 0.5);

/// The default view's azimuth (from the front towards the right) and elevation, degrees:
/// a three-quarter view from the front and above, as model viewers open.
const THREE_QUARTER_DEG: (f64, f64) = (35.0, 25.0);

/// Where a fitted camera looks from (`[camera] view`, `--view`), about the model's up axis.
#[derive(
    Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Deserialize, serde::Serialize, clap::ValueEnum,
)]
#[serde(rename_all = "kebab-case")]
pub enum View {
    /// From the front, 35 degrees towards the right and 25 degrees above (the default).
    #[default]
    ThreeQuarter,
    /// From the front (Y-up: from +Z; Z-up: from -Y).
    Front,
    /// From behind.
    Back,
    /// From the model's left.
    Left,
    /// From the model's right (Y-up and Z-up: from +X).
    Right,
    /// From above, looking down the up axis; the model's back at the top of the image.
    Top,
    /// From below; the model's front at the top of the image.
    Bottom,
    /// The isometric view: from front, right and above equally.
    Iso,
}

impl std::fmt::Display for View {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let v = clap::ValueEnum::to_possible_value(self).expect("no skipped variants");
        f.write_str(v.get_name())
    }
}

/// The model's frame about an up direction: front, right and up, orthonormal, right-handed
/// (`right = up x front`).
#[derive(Clone, Copy, Debug)]
struct ModelAxes {
    front: DVec3,
    right: DVec3,
    up: DVec3,
}

impl ModelAxes {
    /// The axes about `up` (nonzero): Y-up (or -Y) models face +Z (-Z), Z-up ones -Y (+Y),
    /// X-up ones +Z; an up between the axes takes the front of the nearest one, made
    /// perpendicular.
    fn about(up: DVec3) -> Self {
        let up = up.normalize();
        let a = up.abs();
        let front = if a.y >= a.x && a.y >= a.z {
            DVec3::Z * up.y.signum()
        } else if a.z >= a.x {
            -DVec3::Y * up.z.signum()
        } else {
            DVec3::Z
        };
        let front = (front - front.dot(up) * up).normalize();
        ModelAxes {
            front,
            right: up.cross(front),
            up,
        }
    }

    /// The direction from the model to the eye, and the camera's up, for `view`.
    fn view(&self, view: View) -> (DVec3, DVec3) {
        let ModelAxes { front, right, up } = *self;
        match view {
            View::ThreeQuarter => {
                let (az, el) = THREE_QUARTER_DEG;
                let (az, el) = (az.to_radians(), el.to_radians());
                let dir = el.cos() * (az.cos() * front + az.sin() * right) + el.sin() * up;
                (dir, up)
            }
            View::Front => (front, up),
            View::Back => (-front, up),
            View::Left => (-right, up),
            View::Right => (right, up),
            View::Top => (up, -front),
            View::Bottom => (-up, front),
            View::Iso => ((front + right + up).normalize(), up),
        }
    }
}

/// One sphere containing every object's bounding sphere (in world space, f64); `None` when
/// no object has a vertex.
pub(crate) fn bounds(objects: &[LoadedObject]) -> Option<BoundingSphere> {
    let spheres: Vec<BoundingSphere> = objects
        .iter()
        .filter(|o| !o.mesh.positions.is_empty())
        .map(|o| BoundingSphere::of_mesh(&o.mesh).transformed(&o.model))
        .collect();
    let lo = spheres
        .iter()
        .map(|s| s.centre - s.radius)
        .reduce(DVec3::min)?;
    let hi = spheres
        .iter()
        .map(|s| s.centre + s.radius)
        .reduce(DVec3::max)?;
    let centre = (lo + hi) * 0.5;
    let radius = spheres
        .iter()
        .map(|s| (s.centre - centre).length() + s.radius)
        .fold(0.0, f64::max);
    Some(BoundingSphere { centre, radius })
}

/// The camera of `camera` (its `up`, `fovy_deg` and `view`) fitted to `sphere` for an image
/// of `aspect` (width / height).
pub(crate) fn fitted_camera(camera: &Camera, sphere: BoundingSphere, aspect: f64) -> Camera {
    let centre = sphere.centre;
    // A point (or a mesh of zero size) still gets a camera: a sphere at the smallest radius
    // f64 resolves at that position, or 1e-9 about the origin.
    let floor = 1e-9 * centre.abs().max_element().max(1.0);
    let radius = sphere.radius.max(floor) * (1.0 + MARGIN);
    let half_y = f64::from(camera.fovy_deg).to_radians() * 0.5;
    let half_x = (aspect * half_y.tan()).atan();
    let distance = radius / half_y.min(half_x).sin();
    let axes = ModelAxes::about(glam::Vec3::from(camera.up).as_dvec3());
    let (dir, screen_up) = axes.view(camera.view);
    Camera {
        eye: (centre + dir * distance).to_array(),
        target: centre.to_array(),
        up: screen_up.as_vec3().to_array(),
        fovy_deg: camera.fovy_deg,
        near: (distance - radius) as f32,
        far: (distance + radius) as f32,
        fit: false,
        view: camera.view,
    }
}

/// The key light for `camera` (a fitted one): `base`'s intensities at a point above and to
/// the right of the eye ([`KEY_LIGHT`]).
pub(crate) fn key_light(camera: &Camera, base: &Light) -> Light {
    let eye = DVec3::from(camera.eye);
    let to_eye = eye - DVec3::from(camera.target);
    let forward = -to_eye.normalize();
    let right = forward
        .cross(glam::Vec3::from(camera.up).as_dvec3())
        .normalize();
    let up = right.cross(forward);
    let (r, u) = KEY_LIGHT;
    let d = to_eye.length();
    Light {
        source: LightSource::Point {
            position: (eye + (right * r + up * u) * d).to_array(),
        },
        ..*base
    }
}

/// Fits `scene`'s camera to `objects` (see the module's docs) and, when the scene's lights
/// are the default, moves them to the key light. The scene is validated again: a model too
/// far out or too large for the eye to stay within the coordinate limit is refused.
pub(crate) fn fit(scene: &mut Scene, objects: &[LoadedObject]) -> Result<()> {
    let sphere = bounds(objects).ok_or_else(|| {
        Error::invalid(
            "camera.fit",
            "nothing to frame: the objects have no vertices",
        )
    })?;
    scene.camera = fitted_camera(&scene.camera, sphere, scene.output.aspect_f64());
    if scene.default_lights {
        let base = scene.lights.first().copied().unwrap_or_default();
        scene.lights = vec![key_light(&scene.camera, &base)];
    }
    scene.validate()
}

/// The fitted camera, and the key light when the scene's lights are the default, in the
/// scene file's syntax: pasted into a scene (in place of its `[camera]` and `[[light]]`),
/// it draws the same image. Every number is written as the f64 the renderer uses, so it
/// reads back exactly.
pub(crate) fn camera_toml(scene: &Scene) -> String {
    let c = &scene.camera;
    let v64 = |v: [f64; 3]| format!("[{:?}, {:?}, {:?}]", v[0], v[1], v[2]);
    let v32 = |v: [f32; 3]| v64(v.map(f64::from));
    let mut s = format!(
        "[camera]\neye = {}\ntarget = {}\nup = {}\nfovy_deg = {:?}\nnear = {:?}\nfar = {:?}\n",
        v64(c.eye),
        v64(c.target),
        v32(c.up),
        f64::from(c.fovy_deg),
        f64::from(c.near),
        f64::from(c.far)
    );
    if scene.default_lights {
        for l in &scene.lights {
            let LightSource::Point { position } = l.source else {
                continue;
            };
            s += &format!(
                "\n[[light]]\ntype = \"point\"\nposition = {}\nambient = {}\ndiffuse = {}\nspecular = {}\n",
                v64(position),
                v32(l.ambient),
                v32(l.diffuse),
                v32(l.specular)
            );
        }
    }
    s
}
