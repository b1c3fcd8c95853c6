//! What the shaders receive: every uniform value of a frame, computed once on the CPU in f64
//! and rounded to f32 at the end. Every backend reads its inputs from here.
//!
//! Coordinates are relative to [`FrameUniforms::origin`]: the eye by default
//! (`render.origin = "camera"`), so that every translation is subtracted in f64 before
//! anything is rounded to f32 and a scene far from the world origin renders as it does near
//! it; the world origin with `render.origin = "world"`, the tutorial's world coordinates.
//! Lighting only takes differences of positions, so it is the same in either frame.

use glam::{DMat3, DMat4, DVec3, DVec4};

use crate::scene::lighting::Origin;
use crate::scene::{Light, LightSource, Lighting, Scene};

/// One light as the shaders see it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct LightUniforms {
    /// Position with w = 1 (relative to the frame's origin), or the direction *to* the light
    /// with w = 0.
    pub position: DVec4,
    /// `u_lightAmbientIntensity`.
    pub ambient: DVec3,
    /// `u_lightDiffuseIntensity`.
    pub diffuse: DVec3,
    /// `u_lightSpecularIntensity`.
    pub specular: DVec3,
    /// Distance attenuation `(k_c, k_l, k_q)` (fixed-function and corrected sets).
    pub attenuation: DVec3,
    /// The spot direction, world space, as given (fixed-function and corrected sets).
    pub spot_direction: DVec3,
    /// The spot exponent (fixed-function and corrected sets).
    pub spot_exponent: f64,
    /// The spot cutoff in degrees, 180 for none (fixed-function and corrected sets).
    pub spot_cutoff_deg: f64,
}

impl LightUniforms {
    /// The shader-side form of a scene light (directional: normalized, reversed), its
    /// position taken relative to `origin`.
    pub(crate) fn from_light(light: &Light, origin: DVec3) -> Self {
        let v = |a: [f32; 3]| DVec3::from(a.map(f64::from));
        let position = match light.source {
            LightSource::Point { position } => (DVec3::from(position) - origin).extend(1.0),
            LightSource::Directional { direction } => {
                (-v(direction).normalize_or_zero()).extend(0.0)
            }
        };
        LightUniforms {
            position,
            ambient: v(light.ambient),
            diffuse: v(light.diffuse),
            specular: v(light.specular),
            attenuation: v(light.attenuation),
            spot_direction: v(light.spot_direction),
            spot_exponent: f64::from(light.spot_exponent),
            spot_cutoff_deg: f64::from(light.spot_cutoff_deg),
        }
    }
}

/// The per-frame uniforms: camera and lights.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct FrameUniforms {
    /// The world-space point every position below is relative to: the eye
    /// (`render.origin = "camera"`) or the world origin (`"world"`).
    pub origin: DVec3,
    /// `u_viewMat`: the camera's view matrix times `T(origin)` (a rotation when the origin
    /// is the eye).
    pub view: DMat4,
    /// `u_projMat`.
    pub proj: DMat4,
    /// `u_cameraPosition`: the eye relative to the origin (zero when the origin is the eye).
    pub camera_position: DVec3,
    /// The lights, in scene order.
    pub lights: Vec<LightUniforms>,
    /// The fixed-function light model as the scene sets it (`[lighting]`); the
    /// `Lighting::fixed_*` methods give the values the fixed-function pipeline uses.
    pub lighting: Lighting,
}

impl FrameUniforms {
    /// Computes the camera and light uniforms of `scene`.
    pub(crate) fn new(scene: &Scene) -> Self {
        let aspect = f64::from(scene.output.width) / f64::from(scene.output.height);
        let eye = DVec3::from(scene.camera.eye);
        let origin = match scene.render.origin {
            Origin::Camera => eye,
            Origin::World => DVec3::ZERO,
        };
        FrameUniforms {
            origin,
            view: scene.camera.view_matrix_from(origin),
            proj: scene.camera.projection_matrix_f64(aspect),
            camera_position: eye - origin,
            lights: scene
                .lights
                .iter()
                .map(|l| LightUniforms::from_light(l, origin))
                .collect(),
            lighting: scene.lighting,
        }
    }

    /// `u_modelMat`: the world-space model matrix `world` relative to the origin,
    /// `T(-origin) * world`, in f64 (its translation is `translate - origin`, computed
    /// before any rounding).
    pub(crate) fn model(&self, world: &DMat4) -> DMat4 {
        DMat4::from_translation(-self.origin) * *world
    }
}

/// `u_normalMat`: the inverse-transpose of the model matrix's upper 3x3.
///
/// Where that matrix is singular (a zero scale on some axis) the inverse does not exist;
/// the adjugate (cofactor) matrix, which is the inverse-transpose times the determinant,
/// keeps the same directions without the division, so it is used there. The shaders
/// normalize the result, so only directions matter.
pub(crate) fn normal_matrix(model: &DMat4) -> DMat3 {
    let m = DMat3::from_mat4(*model);
    let det = m.determinant();
    let scale = m.x_axis.length() * m.y_axis.length() * m.z_axis.length();
    if det.abs() > 1e-12 * scale && det.is_finite() {
        m.inverse().transpose()
    } else {
        cofactor(&m)
    }
}

/// The cofactor matrix: cof(M) = det(M) * M^-T, defined for every M.
pub(crate) fn cofactor(m: &DMat3) -> DMat3 {
    let (a, b, c) = (m.x_axis, m.y_axis, m.z_axis);
    // Columns of cof(M) are the cross products of the other two columns.
    DMat3::from_cols(b.cross(c), c.cross(a), a.cross(b))
}

/// Rounds a column-major f64 matrix to the f32 array GL takes.
pub(crate) fn mat4_f32(m: &DMat4) -> [f32; 16] {
    m.to_cols_array().map(|x| x as f32)
}

/// Rounds a column-major f64 3x3 matrix to the f32 array GL takes.
pub(crate) fn mat3_f32(m: &DMat3) -> [f32; 9] {
    m.to_cols_array().map(|x| x as f32)
}

/// Rounds an f64 vector to f32.
pub(crate) fn vec3_f32(v: DVec3) -> [f32; 3] {
    v.to_array().map(|x| x as f32)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cofactor_is_det_times_inverse_transpose() {
        let m = DMat3::from_cols_array(&[2.0, 0.5, 0.0, -1.0, 3.0, 0.25, 0.0, 1.0, 4.0]);
        let expect = m.inverse().transpose() * m.determinant();
        assert!(
            (cofactor(&m) - expect)
                .to_cols_array()
                .iter()
                .all(|d| d.abs() < 1e-12)
        );
    }

    #[test]
    fn singular_scale_keeps_normal_directions() {
        // Scale 0 on X flattens the model into the plane x = 0: a surface facing X keeps
        // facing X, one facing Y collapses to a line, so its normal has no direction (zero).
        let model = DMat4::from_scale(DVec3::new(0.0, 2.0, 1.0));
        let n = normal_matrix(&model);
        assert!(n.is_finite());
        let x = (n * DVec3::X).normalize();
        assert!((x - DVec3::X).length() < 1e-12);
        assert!((n * DVec3::Y).length() < 1e-12);
    }

    #[test]
    fn mirrored_model_keeps_outward_normals() {
        // A mirror in X flips the X component of normals, not the others.
        let model = DMat4::from_scale(DVec3::new(-1.0, 1.0, 1.0));
        let n = normal_matrix(&model);
        assert_eq!(n * DVec3::new(1.0, 1.0, 0.0), DVec3::new(-1.0, 1.0, 0.0));
    }
}
