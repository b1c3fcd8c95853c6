//! The camera and lights a model file gives, as the scene's (`[import] camera = "file"`,
//! `--camera file`; `[import] lights = "file"`, `--lights file`): a glTF file's first
//! perspective camera, and its `KHR_lights_punctual` lights, placed by the object's
//! `translate`, `rotate` and `scale` as its meshes are.
//!
//! The lights' mapping onto the fixed-function light the scene describes (every shader set
//! but the tutorial's, and the legacy backend, draw it):
//!
//! - Intensity: glTF gives candela (point and spot lights) or lux (directional), and
//!   physically based shading reflects `albedo / pi` of the irradiance. The Blinn-Phong
//!   diffuse term is `K_dif I_dif (N . L)`, so `I_dif = color * intensity / pi`, the
//!   specular intensity the same, and no ambient (glTF lights have none).
//! - Point and spot lights fall off with the inverse square of the distance, as the
//!   specification says: attenuation `(0, 0, 1)` (over the object's scale squared). The
//!   `range` cut-off is not drawn (a warning says so).
//! - A spot's cone: glTF's is full inside `innerConeAngle` and falls smoothly to zero at
//!   `outerConeAngle`; OpenGL's is `cos^e` of the angle inside a cutoff. The cutoff is the
//!   outer angle (what the specification tells a renderer with one angle to use), and the
//!   exponent `e` the one whose cone is closest to glTF's in the least-squares sense over
//!   the cone's solid angle ([`spot_exponent`]).
//!
//! The camera: its position, -Z as the view direction, +Y as up, `yfov` as the vertical
//! field of view, `znear`; `zfar`, or where the file has none (an infinite projection),
//! just beyond the farthest corner of the drawn model's bounds. The image's size gives the
//! aspect ratio (a file's `aspectRatio` is not used, as for a viewport of another shape).
//! An orthographic first camera is refused.

use std::f64::consts::PI;
use std::path::Path;

use glam::{DMat3, DMat4, DVec3};

use crate::error::{Error, Result};
use crate::scene::drawn::Drawn;
use crate::scene::load::LoadedObject;
use crate::scene::mesh::gltf::view::{FileCamera, FileLight, FileView, LightKind, Projection};
use crate::scene::warnings::{WarningKind, Warnings};
use crate::scene::{Camera, Light, LightSource, MAX_LIGHTS, Scene, Source};

/// One object's file view, where the object is.
pub(crate) struct Placed<'a> {
    /// The object's model matrix.
    pub model: DMat4,
    /// Its file's cameras and lights.
    pub view: &'a FileView,
    /// Its file.
    pub path: &'a Path,
}

/// The camera's source in messages.
const CAMERA_KEY: &str = "import.camera (--camera file)";
/// The lights' source in messages.
const LIGHTS_KEY: &str = "import.lights (--lights file)";

/// Replaces `scene`'s camera and lights by the files' where `[import]` asks for them (see
/// the module's docs); a scene whose lights are the default gets the key light placed
/// from the file's camera, as a fitted camera places it. Returns what the camera came
/// from (`file: cameras[i] "name" (nodes[n])`), when it came from a file.
pub(crate) fn apply(
    scene: &mut Scene,
    placed: &[Placed],
    objects: &[LoadedObject],
    warnings: &mut Warnings,
) -> Result<Option<String>> {
    let mut from = None;
    let broken = placed
        .iter()
        .find_map(|p| p.view.broken.as_ref().map(|why| (p, why)));
    if let Some((p, why)) = broken {
        let asked = [
            (scene.import.camera, CAMERA_KEY),
            (scene.import.lights, LIGHTS_KEY),
        ];
        if let Some((_, key)) = asked.iter().find(|(source, _)| *source == Source::File) {
            return Err(Error::invalid(*key, format!("{}: {why}", p.path.display())));
        }
    }
    if scene.import.camera == Source::File {
        let Some((p, c)) = placed
            .iter()
            .find_map(|p| p.view.camera.as_ref().map(|c| (p, c)))
        else {
            return Err(Error::invalid(
                CAMERA_KEY,
                lacking(placed, "no camera its default scene places", "a camera"),
            ));
        };
        scene.camera = camera(scene, p, c, objects)?;
        from = Some(format!("{}: {}", p.path.display(), c.what));
    }
    if scene.import.lights == Source::File {
        let mut lights = Vec::new();
        for p in placed {
            for l in &p.view.lights {
                if l.range.is_some() {
                    warnings.add(p.path, WarningKind::LightRangeIgnored, None, || {
                        l.what.clone()
                    });
                }
                lights.push((p.path, light(p, l)));
            }
        }
        if lights.is_empty() {
            return Err(Error::invalid(
                LIGHTS_KEY,
                lacking(placed, "no lights (KHR_lights_punctual)", "lights"),
            ));
        }
        for (path, _) in lights.iter().skip(MAX_LIGHTS) {
            warnings.add(path, WarningKind::LightsPastLimit, None, || {
                format!("{} lights, the first {MAX_LIGHTS} drawn", lights.len())
            });
        }
        lights.truncate(MAX_LIGHTS);
        scene.lights = lights.into_iter().map(|(_, l)| l).collect();
        scene.default_lights = false;
    } else if from.is_some() && scene.default_lights {
        let base = scene.lights.first().copied().unwrap_or_default();
        scene.lights = vec![crate::scene::fit::key_light(&scene.camera, &base)];
    }
    scene.validate()?;
    Ok(from)
}

/// That the files lack something: `FILE has {none}`, or none of the files has `{any}`.
fn lacking(placed: &[Placed], none: &str, any: &str) -> String {
    match placed {
        [] => format!("the scene draws no mesh file, so no file gives {any}"),
        [p] => format!("{} has {none}", p.path.display()),
        _ => format!("none of the scene's {} mesh files has {any}", placed.len()),
    }
}

/// The uniform scale of `m`'s linear part (the cube root of its determinant's magnitude).
fn scale_of(m: &DMat3) -> f64 {
    m.determinant().abs().cbrt()
}

/// The scene camera of the file camera `c` of the object `p`.
fn camera(scene: &Scene, p: &Placed, c: &FileCamera, objects: &[LoadedObject]) -> Result<Camera> {
    let what = || format!("{}: {}", p.path.display(), c.what);
    let Projection::Perspective {
        yfov, znear, zfar, ..
    } = c.projection
    else {
        return Err(Error::invalid(
            CAMERA_KEY,
            format!(
                "{} is orthographic; only perspective cameras are drawn here",
                what()
            ),
        ));
    };
    let fovy_deg = yfov.to_degrees();
    if fovy_deg >= 179.0 {
        return Err(Error::invalid(
            CAMERA_KEY,
            format!("{}: yfov is {yfov} radians; it must be below pi", what()),
        ));
    }
    let linear = DMat3::from_mat4(p.model);
    let eye = p.model.transform_point3(c.eye);
    let forward = (linear * c.forward).normalize_or_zero();
    let up = (linear * c.up).normalize_or_zero();
    if forward == DVec3::ZERO || up == DVec3::ZERO {
        return Err(Error::invalid(
            CAMERA_KEY,
            format!("{}: the object's transform collapses its direction", what()),
        ));
    }
    let s = scale_of(&linear) * c.scale;
    let near = znear * s;
    let bounds = Drawn::of_objects(objects).bounds();
    let far = match zfar {
        Some(z) => z * s,
        None => {
            // Just beyond the farthest corner of what is drawn, and beyond near.
            let farthest = bounds.map_or(0.0, |(lo, hi)| {
                (0..8)
                    .map(|k| {
                        let corner = DVec3::new(
                            if k & 1 == 0 { lo.x } else { hi.x },
                            if k & 2 == 0 { lo.y } else { hi.y },
                            if k & 4 == 0 { lo.z } else { hi.z },
                        );
                        (corner - eye).length()
                    })
                    .fold(0.0, f64::max)
            });
            (farthest * 1.05).max(near * 2.0)
        }
    };
    // The point looked at: on the view axis, at the depth of the drawn model's centre
    // (where the key light is aimed from), and beyond the near plane.
    let depth = bounds.map_or(1.0, |(lo, hi)| (0.5 * (lo + hi) - eye).dot(forward));
    let depth = if depth.is_finite() && depth > near {
        depth
    } else {
        near.max(1e-3) * 10.0
    };
    Ok(Camera {
        eye: eye.to_array(),
        target: (eye + forward * depth).to_array(),
        up: up.as_vec3().to_array(),
        fovy_deg: fovy_deg as f32,
        near: near as f32,
        far: far as f32,
        fit: false,
        auto_up: false,
        view: scene.camera.view,
    })
}

/// The scene light of the file light `l` of the object `p` (see the module's docs).
fn light(p: &Placed, l: &FileLight) -> Light {
    let linear = DMat3::from_mat4(p.model);
    let intensity = l.color.map(|c| (c * l.intensity / PI) as f32);
    let s = scale_of(&linear);
    let base = Light {
        ambient: [0.0; 3],
        diffuse: intensity,
        specular: intensity,
        ..Light::default()
    };
    let direction = (linear * l.direction)
        .normalize_or_zero()
        .as_vec3()
        .to_array();
    let position = LightSource::Point {
        position: p.model.transform_point3(l.position).to_array(),
    };
    let falling = Light {
        source: position,
        attenuation: [0.0, 0.0, (1.0 / (s * s)) as f32],
        ..base
    };
    match l.kind {
        LightKind::Directional => Light {
            source: LightSource::Directional { direction },
            ..base
        },
        LightKind::Point => falling,
        LightKind::Spot { inner, outer } => Light {
            spot_direction: direction,
            spot_cutoff_deg: (outer.to_degrees() as f32).min(90.0),
            spot_exponent: spot_exponent(inner, outer) as f32,
            ..falling
        },
    }
}

/// glTF's spot factor at the angle `t` from the axis of a cone of `inner` and `outer`
/// angles (the specification's implementation note: a smooth step in the cosine, squared).
pub(crate) fn gltf_spot(t: f64, inner: f64, outer: f64) -> f64 {
    let scale = 1.0 / (inner.cos() - outer.cos()).max(0.001);
    let x = ((t.cos() - outer.cos()) * scale).clamp(0.0, 1.0);
    x * x
}

/// The squared difference between OpenGL's spot factor `cos(t)^e` and glTF's over the cone
/// of `outer`, weighted by solid angle (`sin t dt`), on 256 steps.
fn spot_error(e: f64, inner: f64, outer: f64) -> f64 {
    const STEPS: usize = 256;
    (0..STEPS)
        .map(|k| {
            let t = (k as f64 + 0.5) / STEPS as f64 * outer;
            let d = t.cos().powf(e) - gltf_spot(t, inner, outer);
            d * d * t.sin()
        })
        .sum()
}

/// The spot exponent, in OpenGL's `0..=128`, whose cone `cos(t)^e` inside `outer` is
/// closest to glTF's cone of `inner` and `outer` ([`gltf_spot`]) in the least-squares sense
/// over the cone's solid angle: a golden-section search (the error has one minimum in `e`).
pub(crate) fn spot_exponent(inner: f64, outer: f64) -> f64 {
    let ratio = (5f64.sqrt() - 1.0) / 2.0;
    let (mut a, mut b) = (0.0f64, 128.0f64);
    let mut c = b - ratio * (b - a);
    let mut d = a + ratio * (b - a);
    let (mut fc, mut fd) = (spot_error(c, inner, outer), spot_error(d, inner, outer));
    for _ in 0..60 {
        if fc < fd {
            b = d;
            d = c;
            fd = fc;
            c = b - ratio * (b - a);
            fc = spot_error(c, inner, outer);
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + ratio * (b - a);
            fd = spot_error(d, inner, outer);
        }
    }
    0.5 * (a + b)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_spot_exponent_is_the_least_squares_one() {
        for (inner, outer) in [(0.0, PI / 4.0), (0.3, 0.5), (0.0, 0.2), (1.0, 1.5)] {
            let e = spot_exponent(inner, outer);
            let best = spot_error(e, inner, outer);
            // No exponent on a fine grid does better.
            for k in 0..=1280 {
                let other = f64::from(k) * 0.1;
                assert!(
                    spot_error(other, inner, outer) >= best * (1.0 - 1e-9),
                    "({inner}, {outer}): e {e} error {best}, but {other} gives {}",
                    spot_error(other, inner, outer)
                );
            }
        }
    }

    #[test]
    fn the_fitted_cone_is_close_to_gltfs_default_cone() {
        // The specification's default spot: inner 0, outer pi/4.
        let (inner, outer) = (0.0, PI / 4.0);
        let e = spot_exponent(inner, outer);
        let worst = (0..=90)
            .map(|k| {
                let t = f64::from(k) / 90.0 * outer;
                (t.cos().powf(e) - gltf_spot(t, inner, outer)).abs()
            })
            .fold(0.0, f64::max);
        println!("default cone: exponent {e:.2}, worst difference {worst:.3}");
        assert!((1.0..=40.0).contains(&e), "{e}");
        assert!(worst < 0.2, "worst {worst}");
        // At the axis both are 1; at the outer angle glTF's is 0.
        assert!((gltf_spot(0.0, inner, outer) - 1.0).abs() < 1e-12);
        assert_eq!(gltf_spot(outer, inner, outer), 0.0);
    }
}
