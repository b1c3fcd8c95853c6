//! Framing: a camera fitted to what is drawn, so that a model of any size, position or up
//! axis is in the picture (`[camera] fit = true`, and always with `--mesh`).
//!
//! [`fit`] runs once, when the scene is loaded ([`LoadedScene::load`]), before any backend
//! (GL, reference, analytic, legacy) or the viewer sees the scene: they all draw the same
//! plain camera, the one [`camera_toml`] prints in the scene file's syntax.
//!
//! - What is fitted is every vertex a triangle uses, all objects together, in world space
//!   and f64 ([`Drawn`]): not bounding spheres, so a model in many parts frames as the
//!   same model in one, and a long or thin model fills the frame as a round one does.
//! - The projection fills [`FILL`] (80%) of the image's width or height, whichever binds,
//!   centred: [`fitted_camera`] solves for the distance and the point looked at exactly, in
//!   one pass over the vertices, at any aspect ratio and field of view.
//! - `near` and `far` are the nearest and farthest vertex's distances from the eye, with a
//!   small margin ([`DEPTH_MARGIN`]): the depth buffer's precision is spent on the model.
//! - `up` is the model's up direction (`[camera] up`, `--up`; `auto`, the default with
//!   `--mesh`, decides it per model: [`crate::scene::up`]); front, right and the views
//!   are taken about it (Y-up: the front is +Z; Z-up: the front is -Y, as CAD programs and
//!   Blender have it). Top and bottom views look along it and put the model's back (top) or
//!   front (bottom) at the top of the image. A model that lies flat about its up axis (a
//!   plate, a bed, a terrain) is seen from higher up in the default view
//!   ([`FLAT_ELEVATION_DEG`]), never edge-on.
//! - A scene whose lights are the default ([`Scene::default_lights`]) gets its light moved to
//!   the camera's key position: a point light above and to the right of the eye
//!   ([`KEY_LIGHT`]), so a fitted model is lit from the front. Lights a scene gives stay.
//!
//! [`LoadedScene::load`]: crate::scene::load::LoadedScene::load

use glam::DVec3;
use serde::Deserialize;

use crate::error::{Error, Result};
use crate::scene::drawn::Drawn;
use crate::scene::load::LoadedObject;
use crate::scene::up::{self, Convention, UpDecision};
use crate::scene::{Camera, Light, LightSource, Scene, Shape};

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

    /// The direction from the model to the eye, and the camera's up, for `view`; `flat`:
    /// the model lies flat about its up axis (the three-quarter view looks down on it
    /// more steeply, [`FLAT_ELEVATION_DEG`]).
    fn view(&self, view: View, flat: bool) -> (DVec3, DVec3) {
        let ModelAxes { front, right, up } = *self;
        match view {
            View::ThreeQuarter => {
                let (az, mut el) = THREE_QUARTER_DEG;
                if flat {
                    el = FLAT_ELEVATION_DEG;
                }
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

/// The share of the image's width or height the fitted model's projection spans, along
/// the side that binds (the other is less): a margin of 10% on each side.
pub(crate) const FILL: f64 = 0.8;

/// The default view's elevation, in degrees, for a model that lies flat about its up axis
/// (thinner along it than [`crate::scene::up::FLAT`] of both other extents): a plate or a
/// terrain seen from above at an angle, never edge-on.
const FLAT_ELEVATION_DEG: f64 = 40.0;

/// The depth margin before the nearest and after the farthest drawn vertex, as a share of
/// the model's half diagonal; and the least distance from the eye to the nearest vertex.
const DEPTH_MARGIN: f64 = 0.05;

/// The camera of `camera` (its `up`, `fovy_deg` and `view`) fitted to the vertices `drawn`
/// holds for an image of `aspect` (width / height); `None` when nothing is drawn.
///
/// The view direction and the camera's up come from `view` about the model's axes. The
/// camera's distance and the point it looks at solve, exactly, for the perspective
/// projection: every vertex `p` (relative to the model's centre, at `a` along the camera's
/// right, `b` along its up and `w` towards the eye) is inside the frustum shrunk to
/// [`FILL`] when `|a - x| <= FILL tan(half_x) (D - w)` and likewise for `b`, for an eye at
/// distance `D` shifted by `x` (and `y`) across the view. Each side's constraints are
/// linear in `x` and `D`, so one pass over the vertices gives the least `D` for each
/// side (the larger binds) and the `x` and `y` that centre the projection on the binding
/// side. `near` and `far` are the nearest and farthest vertex's distance from the eye,
/// less and more [`DEPTH_MARGIN`] of the model's half diagonal: the depth buffer's
/// precision is spent on the model.
pub(crate) fn fitted_camera(camera: &Camera, drawn: &Drawn, aspect: f64) -> Option<Camera> {
    let axes = ModelAxes::about(glam::Vec3::from(camera.up).as_dvec3());
    let basis = [axes.right, axes.up, axes.front];
    let inf = f64::INFINITY;
    let (lo, hi) = drawn.extents_along_world_axes(basis).unwrap_or_else(|| {
        drawn.fold_along(
            basis,
            || ([inf; 3], [-inf; 3]),
            |(lo, hi), d| {
                for i in 0..3 {
                    lo[i] = lo[i].min(d[i]);
                    hi[i] = hi[i].max(d[i]);
                }
            },
            |a, b| {
                (
                    std::array::from_fn(|i| a.0[i].min(b.0[i])),
                    std::array::from_fn(|i| a.1[i].max(b.1[i])),
                )
            },
        )
    });
    if lo[0].partial_cmp(&hi[0]).is_none_or(|o| o.is_gt()) {
        return None;
    }
    let extent: [f64; 3] = std::array::from_fn(|i| hi[i] - lo[i]);
    let centre: DVec3 = (0..3).map(|i| basis[i] * (0.5 * (lo[i] + hi[i]))).sum();
    // A point (or a mesh of zero size) still gets a camera: a model of the smallest size
    // f64 resolves at that position, or 1e-9 about the origin.
    let floor = 1e-9 * centre.abs().max_element().max(1.0);
    let radius = (0.5 * DVec3::from(extent).length()).max(floor);
    let flat = extent[1] < crate::scene::up::FLAT * extent[0].min(extent[2]);
    let (dir, screen_up) = axes.view(camera.view, flat);
    let forward = -dir;
    let right = forward.cross(screen_up).normalize();
    let up = right.cross(forward);
    let tan_y = (f64::from(camera.fovy_deg).to_radians() * 0.5).tan();
    let (tx, ty) = (FILL * aspect * tan_y, FILL * tan_y);
    // Per side, the largest `a + t w` and `-a + t w` (a along right, b along up); and the
    // largest `w` and `-w`.
    let at = [right, up, dir].map(|a| centre.dot(a));
    let m = drawn.fold_along(
        [right, up, dir],
        || [-inf; 6],
        |m, d| {
            let (a, b, w) = (d[0] - at[0], d[1] - at[1], d[2] - at[2]);
            for (k, v) in [a + tx * w, -a + tx * w, b + ty * w, -b + ty * w, w, -w]
                .into_iter()
                .enumerate()
            {
                m[k] = m[k].max(v);
            }
        },
        |a, b| std::array::from_fn(|k| a[k].max(b[k])),
    );
    let distance = ((m[0] + m[1]) / (2.0 * tx))
        .max((m[2] + m[3]) / (2.0 * ty))
        .max(m[4] + 2.0 * DEPTH_MARGIN * radius);
    // The shifts that centre the projection: exact on the binding side; on the other (which
    // has room to spare at this distance), refined until its two extremes project equally
    // far from the centre, to a 1e-5 of the model's size (a sixth of a pixel at 16384).
    let mut shift = [0.5 * (m[0] - m[1]), 0.5 * (m[2] - m[3])];
    for _ in 0..REFINE_PASSES {
        let moved = centre_shifts(drawn, centre, [right, up], dir, distance, shift);
        let change = (moved[0] - shift[0]).abs().max((moved[1] - shift[1]).abs());
        shift = moved;
        if change <= 1e-5 * radius {
            break;
        }
    }
    let target = centre + right * shift[0] + up * shift[1];
    let (nearest, farthest) = (distance - m[4], distance + m[5]);
    let margin = DEPTH_MARGIN * radius;
    Some(Camera {
        eye: (target + dir * distance).to_array(),
        target: target.to_array(),
        up: screen_up.as_vec3().to_array(),
        fovy_deg: camera.fovy_deg,
        near: (nearest - margin).max(0.5 * nearest) as f32,
        far: (farthest + margin) as f32,
        fit: false,
        auto_up: false,
        view: camera.view,
    })
}

/// The most passes [`fitted_camera`] spends centring the side that does not bind.
const REFINE_PASSES: usize = 4;

/// One step of centring the projection across `axes` (the camera's right and up) for an
/// eye at `distance` along `dir` from `centre`, shifted by `shift` along the axes: for
/// each axis, the vertices that project farthest on either side at this shift, and the
/// shift at which those two would project equally far (exact once they stay the
/// extremes, which is what the next step checks).
fn centre_shifts(
    drawn: &Drawn,
    centre: DVec3,
    axes: [DVec3; 2],
    dir: DVec3,
    distance: f64,
    shift: [f64; 2],
) -> [f64; 2] {
    // Per axis: (projected offset, a, depth) of the vertex farthest on each side.
    type Extreme = (f64, f64, f64);
    let none: Extreme = (f64::NEG_INFINITY, 0.0, 1.0);
    let farther = |x: Extreme, y: Extreme| if y.0 > x.0 { y } else { x };
    let at = [axes[0], axes[1], dir].map(|a| centre.dot(a));
    let ext = drawn.fold_along(
        [axes[0], axes[1], dir],
        || [none; 4],
        |e, d| {
            let depth = distance - (d[2] - at[2]);
            for k in 0..2 {
                let a = d[k] - at[k];
                let t = (a - shift[k]) / depth;
                e[2 * k] = farther(e[2 * k], (t, a, depth));
                e[2 * k + 1] = farther(e[2 * k + 1], (-t, a, depth));
            }
        },
        |x, y| std::array::from_fn(|k| farther(x[k], y[k])),
    );
    std::array::from_fn(|k| {
        let ((_, ai, di), (_, aj, dj)) = (ext[2 * k], ext[2 * k + 1]);
        // (ai - x) / di = (x - aj) / dj
        (ai * dj + aj * di) / (di + dj)
    })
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

/// Fits `scene`'s camera to `objects` (see the module's docs), deciding the model's up axis
/// first when the camera's is `auto` ([`crate::scene::up`]), and, when the scene's lights
/// are the default, moves them to the key light. The scene is validated again: a model
/// too far out or too large for the eye to stay within the coordinate limit is refused.
/// Returns the up-axis decision, when one was taken.
pub(crate) fn fit(scene: &mut Scene, objects: &[LoadedObject]) -> Result<Option<UpDecision>> {
    let drawn = Drawn::of_objects(objects);
    let nothing = || {
        Error::invalid(
            "camera.fit",
            "nothing to frame: the objects have no vertices",
        )
    };
    let decision = if scene.camera.auto_up {
        let convention = objects
            .iter()
            .find_map(|o| match &scene.objects.get(o.source)?.shape {
                Shape::Mesh(path) => Some(Convention::of_path(path)),
                _ => None,
            })
            .unwrap_or(Convention::YUp);
        let d = up::decide(&drawn, convention).ok_or_else(nothing)?;
        scene.camera.up = d.axis.vector();
        Some(d)
    } else {
        None
    };
    scene.camera =
        fitted_camera(&scene.camera, &drawn, scene.output.aspect_f64()).ok_or_else(nothing)?;
    if scene.default_lights {
        let base = scene.lights.first().copied().unwrap_or_default();
        scene.lights = vec![key_light(&scene.camera, &base)];
    }
    scene.validate()?;
    Ok(decision)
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
