//! A glTF file's cameras and lights, placed by the default scene's nodes: what `--camera
//! file` and `--lights file` draw (`crate::scene::load::file_view` turns them into the
//! scene's camera and lights).
//!
//! A camera or light is placed by the node that refers to it (one placement per node
//! instance, in the depth-first order the meshes are read in); one that no node of the
//! default scene refers to has no place and is not listed. A camera looks down its node's
//! -Z axis with +Y up; a spot or directional light shines down its node's -Z axis. The
//! coordinates are the file's world coordinates, before the scene's `translate`, `rotate`
//! and `scale`.

use ::gltf::json::Root;
use ::gltf::json::camera::Type as CameraType;
use ::gltf::json::extensions::scene::khr_lights_punctual::Type as LightType;
use ::gltf::json::validation::Checked;
use glam::{DMat3, DMat4, DVec3};

/// The cameras and lights of one file (empty for the formats that have none).
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct FileView {
    /// The first camera of the default scene, if any.
    pub camera: Option<FileCamera>,
    /// Every light of the default scene, in node order.
    pub lights: Vec<FileLight>,
    /// Why the cameras and lights could not be read (a node naming a camera or light that
    /// does not exist, a number out of range): the meshes still draw, and asking for the
    /// file's camera or lights is refused with this.
    pub broken: Option<String>,
}

/// A camera's projection.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Projection {
    /// `perspective`: the vertical field of view (radians), near and far (none: infinite),
    /// and the aspect ratio the file gives (none: the image's).
    Perspective {
        yfov: f64,
        znear: f64,
        zfar: Option<f64>,
        aspect_ratio: Option<f64>,
    },
    /// `orthographic` (not drawn: the scene's camera is perspective).
    Orthographic,
}

/// One placed camera, in the file's world coordinates.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct FileCamera {
    /// `cameras[i] "name" (nodes[n])`, for messages.
    pub what: String,
    /// Where it is.
    pub eye: DVec3,
    /// The unit direction it looks along (its node's -Z).
    pub forward: DVec3,
    /// Its unit up direction (its node's +Y).
    pub up: DVec3,
    /// Its node's scale along the view (the cube root of the determinant's magnitude), by
    /// which its near and far distances scale.
    pub scale: f64,
    /// Its projection.
    pub projection: Projection,
}

/// What kind of light, with a spot light's cone.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum LightKind {
    /// `directional`: intensity in lux, along `direction`.
    Directional,
    /// `point`: intensity in candela.
    Point,
    /// `spot`: intensity in candela, full inside `inner`, zero outside `outer` (radians from
    /// `direction`).
    Spot { inner: f64, outer: f64 },
}

/// One placed light, in the file's world coordinates.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct FileLight {
    /// `KHR_lights_punctual.lights[i] "name" (nodes[n])`, for messages.
    pub what: String,
    /// Its kind.
    pub kind: LightKind,
    /// Where it is (point and spot lights).
    pub position: DVec3,
    /// The unit direction it shines along (its node's -Z; spot and directional lights).
    pub direction: DVec3,
    /// `color`, linear RGB.
    pub color: [f64; 3],
    /// `intensity`: candela (point, spot) or lux (directional).
    pub intensity: f64,
    /// `range`, where the file gives one.
    pub range: Option<f64>,
}

/// `name` as ` "name"`, or nothing.
fn quoted(name: Option<&String>) -> String {
    name.map(|n| format!(" {n:?}")).unwrap_or_default()
}

/// The unit direction of `v` under the node's linear part, or an error naming the node
/// when the transform collapses it.
fn direction(linear: &DMat3, v: DVec3, n: usize) -> Result<DVec3, String> {
    let d = *linear * v;
    let length = d.length();
    if !(length.is_finite() && length > 0.0) {
        return Err(format!(
            "nodes[{n}]: its transform collapses the direction of the camera or light it \
             places (a zero scale)"
        ));
    }
    Ok(d / length)
}

/// A number of the file that must be finite and, where `positive`, above zero.
fn checked(what: &str, v: f32, positive: bool) -> Result<f64, String> {
    let v = f64::from(v);
    if !v.is_finite() || (positive && v <= 0.0) || v < 0.0 {
        let want = if positive { "above 0" } else { "0 or more" };
        return Err(format!("{what} is {v}; it must be finite and {want}"));
    }
    Ok(v)
}

/// The cameras and lights the default scene of `root` places; `instances` are its node
/// instances with their world matrices ([`super::node_instances`]). A camera or light a
/// node names that does not exist, or a number out of the specification's range, is
/// refused by name.
pub(crate) fn read(root: &Root, instances: &[(usize, DMat4)]) -> Result<FileView, String> {
    let mut view = FileView::default();
    let lights = root
        .extensions
        .as_ref()
        .and_then(|e| e.khr_lights_punctual.as_ref())
        .map_or(&[][..], |l| l.lights.as_slice());
    for &(n, world) in instances {
        let node = &root.nodes[n];
        let linear = DMat3::from_mat4(world);
        let at = world.transform_point3(DVec3::ZERO);
        if let Some(c) = node.camera.map(|c| c.value())
            && view.camera.is_none()
        {
            let camera = root
                .cameras
                .get(c)
                .ok_or_else(|| format!("nodes[{n}].camera: cameras[{c}] does not exist"))?;
            let what = format!("cameras[{c}]{} (nodes[{n}])", quoted(camera.name.as_ref()));
            let projection = match (camera.type_, &camera.perspective) {
                (Checked::Valid(CameraType::Perspective), Some(p)) => {
                    let yfov = checked(&format!("{what}: perspective.yfov"), p.yfov, true)?;
                    let znear = checked(&format!("{what}: perspective.znear"), p.znear, true)?;
                    let zfar = p
                        .zfar
                        .map(|z| checked(&format!("{what}: perspective.zfar"), z, true))
                        .transpose()?;
                    if zfar.is_some_and(|z| z <= znear) {
                        return Err(format!("{what}: perspective.zfar is not beyond znear"));
                    }
                    let aspect_ratio = p
                        .aspect_ratio
                        .map(|a| checked(&format!("{what}: perspective.aspectRatio"), a, true))
                        .transpose()?;
                    Projection::Perspective {
                        yfov,
                        znear,
                        zfar,
                        aspect_ratio,
                    }
                }
                (Checked::Valid(CameraType::Orthographic), _) => Projection::Orthographic,
                _ => return Err(format!("{what}: no valid type and perspective")),
            };
            view.camera = Some(FileCamera {
                what: what.clone(),
                eye: at,
                forward: direction(&linear, DVec3::NEG_Z, n)?,
                up: direction(&linear, DVec3::Y, n)?,
                scale: linear.determinant().abs().cbrt(),
                projection,
            });
        }
        let Some(l) = node
            .extensions
            .as_ref()
            .and_then(|e| e.khr_lights_punctual.as_ref())
            .map(|l| l.light.value())
        else {
            continue;
        };
        let light = lights.get(l).ok_or_else(|| {
            format!("nodes[{n}].extensions.KHR_lights_punctual: lights[{l}] does not exist")
        })?;
        let what = format!(
            "KHR_lights_punctual.lights[{l}]{} (nodes[{n}])",
            quoted(light.name.as_ref())
        );
        let kind = match light.type_ {
            Checked::Valid(LightType::Directional) => LightKind::Directional,
            Checked::Valid(LightType::Point) => LightKind::Point,
            Checked::Valid(LightType::Spot) => {
                // The specification's defaults: inner 0, outer pi / 4.
                let (inner, outer) = light
                    .spot
                    .as_ref()
                    .map_or((0.0, std::f32::consts::FRAC_PI_4), |s| {
                        (s.inner_cone_angle, s.outer_cone_angle)
                    });
                let inner = checked(&format!("{what}: spot.innerConeAngle"), inner, false)?;
                let outer = checked(&format!("{what}: spot.outerConeAngle"), outer, true)?;
                if inner >= outer || outer > std::f64::consts::FRAC_PI_2 + 1e-6 {
                    return Err(format!(
                        "{what}: the spot's cone angles must be 0 <= inner < outer <= pi/2 \
                         (they are {inner} and {outer})"
                    ));
                }
                LightKind::Spot {
                    inner,
                    outer: outer.min(std::f64::consts::FRAC_PI_2),
                }
            }
            Checked::Invalid => return Err(format!("{what}: its type is not valid")),
        };
        let color = [0, 1, 2]
            .map(|i| checked(&format!("{what}: color"), light.color[i], false))
            .into_iter()
            .collect::<Result<Vec<f64>, String>>()?;
        let range = light
            .range
            .map(|r| checked(&format!("{what}: range"), r, true))
            .transpose()?;
        view.lights.push(FileLight {
            what: what.clone(),
            kind,
            position: at,
            direction: match kind {
                LightKind::Point => DVec3::NEG_Z,
                _ => direction(&linear, DVec3::NEG_Z, n)?,
            },
            color: [color[0], color[1], color[2]],
            intensity: checked(&format!("{what}: intensity"), light.intensity, false)?,
            range,
        });
    }
    Ok(view)
}
