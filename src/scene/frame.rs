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
use crate::scene::{Light, LightSource, Lighting, NormalMode, Scene};

/// One light as the shaders see it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LightUniforms {
    /// Position with w = 1 (relative to the frame's origin), or the direction *to* the light
    /// with w = 0.
    pub position: DVec4,
    /// `u_lightAmbientIntensity`.
    pub ambient: DVec3,
    /// `u_lightDiffuseIntensity`.
    pub diffuse: DVec3,
    /// `u_lightSpecularIntensity`.
    pub specular: DVec3,
    /// Distance attenuation `(k_c, k_l, k_q)` (fixed-function set only).
    pub attenuation: DVec3,
    /// The spot direction, world space, as given (fixed-function set only).
    pub spot_direction: DVec3,
    /// The spot exponent (fixed-function set only).
    pub spot_exponent: f64,
    /// The spot cutoff in degrees, 180 for none (fixed-function set only).
    pub spot_cutoff_deg: f64,
}

impl LightUniforms {
    /// The shader-side form of a scene light (directional: normalized, reversed), its
    /// position taken relative to `origin`.
    pub fn from_light(light: &Light, origin: DVec3) -> Self {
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
pub struct FrameUniforms {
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
    pub fn new(scene: &Scene) -> Self {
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
    pub fn model(&self, world: &DMat4) -> DMat4 {
        DMat4::from_translation(-self.origin) * *world
    }
}

/// `u_normalMat`: the inverse-transpose of the model matrix's upper 3x3.
///
/// Where that matrix is singular (a zero scale on some axis) the inverse does not exist;
/// the adjugate (cofactor) matrix, which is the inverse-transpose times the determinant,
/// keeps the same directions without the division, so it is used there. The shaders
/// normalize the result, so only directions matter.
pub fn normal_matrix(model: &DMat4) -> DMat3 {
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
pub fn cofactor(m: &DMat3) -> DMat3 {
    let (a, b, c) = (m.x_axis, m.y_axis, m.z_axis);
    // Columns of cof(M) are the cross products of the other two columns.
    DMat3::from_cols(b.cross(c), c.cross(a), a.cross(b))
}

/// Rounds a column-major f64 matrix to the f32 array GL takes.
pub fn mat4_f32(m: &DMat4) -> [f32; 16] {
    m.to_cols_array().map(|x| x as f32)
}

/// Rounds a column-major f64 3x3 matrix to the f32 array GL takes.
pub fn mat3_f32(m: &DMat3) -> [f32; 9] {
    m.to_cols_array().map(|x| x as f32)
}

/// Rounds an f64 vector to f32.
pub fn vec3_f32(v: DVec3) -> [f32; 3] {
    v.to_array().map(|x| x as f32)
}

/// One light as the fixed-function pipeline holds it: in eye space, in f32.
///
/// The legacy backend hands OpenGL the world-space values ([`FixedFunctionLight::world_position`],
/// [`FixedFunctionLight::world_spot_direction`]) with the view matrix loaded, and OpenGL
/// transforms them; the fixed-function shader set receives the eye-space values computed
/// here from the same f32 inputs (in f64, rounded once), which agree with OpenGL's to
/// within the rounding of a float product.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FixedFunctionLight {
    /// World-space position (w = 1) or direction to the light (w = 0), as `glLightfv`
    /// takes it with the view matrix loaded.
    pub world_position: [f32; 4],
    /// World-space spot direction, as `glLightfv(GL_SPOT_DIRECTION)` takes it.
    pub world_spot_direction: [f32; 3],
    /// `u_lightPosition`: eye-space position (w = 1), or the unit eye-space direction to the
    /// light (w = 0; Mesa's `STATE_LIGHT_POSITION_NORMALIZED`).
    pub position: [f32; 4],
    /// `u_lightHalfVector`: `normalize(normalize(VP) + (0, 0, 1))` for a directional light
    /// (Mesa's `STATE_LIGHT_HALF_VECTOR`); unused for a positional one.
    pub half_vector: [f32; 3],
    /// `u_lightAmbientIntensity`.
    pub ambient: [f32; 3],
    /// `u_lightDiffuseIntensity`.
    pub diffuse: [f32; 3],
    /// `u_lightSpecularIntensity`.
    pub specular: [f32; 3],
    /// `u_lightAttenuation`: `(k_c, k_l, k_q)`.
    pub attenuation: [f32; 3],
    /// `u_lightSpotDirection`: the unit eye-space spot direction.
    pub spot_direction: [f32; 3],
    /// `u_lightSpotExponent`.
    pub spot_exponent: f32,
    /// `u_lightSpotCutoff`, degrees (180: no cone).
    pub spot_cutoff: f32,
    /// `u_lightSpotCosCutoff`: Mesa's `cosf(cutoff * pi / 180)` in f32, clamped at 0.
    pub spot_cos_cutoff: f32,
}

impl FixedFunctionLight {
    /// The fixed-function form of `light` under the view matrix `view`.
    pub fn new(light: &LightUniforms, view: &DMat4) -> Self {
        let view = DMat4::from_cols_array(&mat4_f32(view).map(f64::from));
        let world_position = light.position.to_array().map(|x| x as f32);
        let world_spot_direction = vec3_f32(light.spot_direction);
        let p = DVec4::from(world_position.map(f64::from));
        let eye = view * p;
        let (position, half_vector) = if p.w == 0.0 {
            let dir = eye.truncate().normalize_or_zero();
            let half = (dir + DVec3::Z).normalize_or_zero();
            (dir.extend(0.0), half)
        } else {
            (eye.truncate().extend(1.0), DVec3::Z)
        };
        let spot = DMat3::from_mat4(view) * DVec3::from(world_spot_direction.map(f64::from));
        let cutoff = light.spot_cutoff_deg as f32;
        FixedFunctionLight {
            world_position,
            world_spot_direction,
            position: position.to_array().map(|x| x as f32),
            half_vector: vec3_f32(half_vector),
            ambient: vec3_f32(light.ambient),
            diffuse: vec3_f32(light.diffuse),
            specular: vec3_f32(light.specular),
            attenuation: vec3_f32(light.attenuation),
            spot_direction: vec3_f32(spot.normalize_or_zero()),
            spot_exponent: light.spot_exponent as f32,
            spot_cutoff: cutoff,
            spot_cos_cutoff: mesa_cos_cutoff(cutoff),
        }
    }

    /// Every light of `frame`, in order.
    pub fn all(frame: &FrameUniforms) -> Vec<Self> {
        frame
            .lights
            .iter()
            .map(|l| Self::new(l, &frame.view))
            .collect()
    }
}

/// `cos(cutoff)` as Mesa computes it for the spot test (`light.c`): `cosf` of the f32 of
/// `cutoff * pi / 180` (computed in double), clamped at 0.
pub fn mesa_cos_cutoff(cutoff_deg: f32) -> f32 {
    let radians = (f64::from(cutoff_deg) * std::f64::consts::PI / 180.0) as f32;
    radians.cos().max(0.0)
}

/// The fixed-function pipeline's per-object transforms, as it derives them from the f32
/// modelview and projection matrices it was given.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FixedFunctionMatrices {
    /// `u_modelViewMat`: `view * model` in f64, rounded: what the legacy backend loads with
    /// `glLoadMatrixf`.
    pub modelview: [f32; 16],
    /// The projection matrix, rounded: what the legacy backend loads.
    pub projection: [f32; 16],
    /// `u_mvpMat`: `projection * modelview` multiplied in f32 in the order Mesa's
    /// `matmul4` (`src/mesa/math/m_matrix.c`) uses, so that clip positions, and therefore
    /// coverage, match the fixed-function pipeline's.
    pub mvp: [f32; 16],
    /// `u_normalMat`: the inverse-transpose of the modelview's upper 3x3 (the adjugate where
    /// it is singular, see [`normal_matrix`]).
    pub normal: [f32; 9],
    /// `u_normalScale`: `GL_RESCALE_NORMAL`'s factor, `1 / sqrt(m31^2 + m32^2 + m33^2)` over
    /// the third row of the inverse modelview (1 where that is below 1e-12, as Mesa has it).
    pub normal_scale: f32,
}

impl FixedFunctionMatrices {
    /// The transforms of an object with model matrix `model` in `frame`.
    pub fn new(frame: &FrameUniforms, model: &DMat4) -> Self {
        let modelview = mat4_f32(&(frame.view * *model));
        let projection = mat4_f32(&frame.proj);
        let mv = DMat4::from_cols_array(&modelview.map(f64::from));
        let m3 = DMat3::from_mat4(mv);
        let normal_scale = if m3.determinant() != 0.0 {
            let inv = m3.inverse();
            let row = DVec3::new(inv.x_axis.z, inv.y_axis.z, inv.z_axis.z);
            let f = row.length_squared();
            if f < 1e-12 { 1.0 } else { 1.0 / f.sqrt() }
        } else {
            1.0
        };
        FixedFunctionMatrices {
            modelview,
            projection,
            mvp: mesa_matmul4(&projection, &modelview),
            normal: mat3_f32(&normal_matrix(&mv)),
            normal_scale: normal_scale as f32,
        }
    }
}

/// `a * b` for column-major f32 matrices, each element summed left to right in f32 as Mesa's
/// `matmul4` does: `P(i,j) = A(i,0) B(0,j) + A(i,1) B(1,j) + A(i,2) B(2,j) + A(i,3) B(3,j)`.
pub fn mesa_matmul4(a: &[f32; 16], b: &[f32; 16]) -> [f32; 16] {
    let at = |row: usize, col: usize| a[col * 4 + row];
    let bt = |row: usize, col: usize| b[col * 4 + row];
    let mut p = [0.0f32; 16];
    for i in 0..4 {
        for j in 0..4 {
            p[j * 4 + i] = at(i, 0) * bt(0, j)
                + at(i, 1) * bt(1, j)
                + at(i, 2) * bt(2, j)
                + at(i, 3) * bt(3, j);
        }
    }
    p
}

/// The fixed-function light model's values as the pipeline uses them (unset keys at
/// OpenGL's defaults).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FixedFunctionModel {
    /// `u_globalAmbient`.
    pub global_ambient: [f32; 3],
    /// `u_localViewer`.
    pub local_viewer: bool,
    /// `u_twoSided`.
    pub two_sided: bool,
    /// `u_separateSpecular`.
    pub separate_specular: bool,
    /// `u_normalMode`: 0 none, 1 `GL_RESCALE_NORMAL`, 2 `GL_NORMALIZE`.
    pub normals: NormalMode,
}

impl FixedFunctionModel {
    /// The values of `lighting`, defaults filled in.
    pub fn new(lighting: &Lighting) -> Self {
        FixedFunctionModel {
            global_ambient: lighting.fixed_global_ambient(),
            local_viewer: lighting.fixed_local_viewer(),
            two_sided: lighting.two_sided,
            separate_specular: lighting.fixed_separate_specular(),
            normals: lighting.fixed_normals(),
        }
    }

    /// `u_normalMode`'s value.
    pub fn normal_mode(&self) -> i32 {
        match self.normals {
            NormalMode::None => 0,
            NormalMode::Rescale => 1,
            NormalMode::Normalize => 2,
        }
    }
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
