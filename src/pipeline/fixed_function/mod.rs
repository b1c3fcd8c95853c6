//! The fixed-function set: OpenGL's fixed-function lighting (glLight, glMaterial,
//! glLightModel) in GLSL 3.30, lights in eye space as the pipeline holds them. Also the
//! fixed-function uniform types the legacy backend hands OpenGL itself.

pub(crate) mod cpu;

use glam::{DMat3, DMat4, DVec3, DVec4};

use super::defines::Define;
use super::{Family, LightCount, ObjectUniforms};
use crate::error::{Error, Refusal, Result};
use crate::gl::Program;
use crate::scene::frame::{
    FrameUniforms, LightUniforms, mat3_f32, mat4_f32, normal_matrix, vec3_f32,
};
use crate::scene::lighting::{ReflectionModel, ShaderSet, ShadingModel};
use crate::scene::load::{LoadedObject, LoadedScene};
use crate::scene::{
    FaceMaterial, Light, Lighting, MAX_FIXED_FUNCTION_EXPONENT, MAX_LIGHTS, NormalMode,
    RenderOptions, ResolvedMaterial, Scene,
};

// The fixed-function set has no geometry stage: its flat shading is the provoking vertex's
// lit colour, a `flat` varying.
pub(super) const FAMILY: Family = Family {
    dir: "glsl/fixed-function",
    lighting: include_str!("../../../glsl/fixed-function/lighting.glsl"),
    vert: include_str!("../../../glsl/fixed-function/shader.vert"),
    geom: "",
    frag: include_str!("../../../glsl/fixed-function/shader.frag"),
};

/// What selects a fixed-function-set program. Blinn-Phong is the pipeline's only specular
/// term, and flat shading is the provoking vertex's colour (no flat method). As Mesa
/// generates its fixed-function vertex program for the state that is enabled, the key
/// holds the light model and which light features the scene uses, so that a program
/// carries no code its scene cannot reach.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub(crate) struct Key {
    /// SHADING_*.
    pub shading: ShadingModel,
    /// LIGHT_COUNT.
    pub lights: LightCount,
    /// USE_TEXTURE.
    pub textured: bool,
    /// USE_VERTEX_COLOR: the mesh's colours are both faces' ambient and diffuse
    /// reflectance (`GL_COLOR_MATERIAL`, `GL_AMBIENT_AND_DIFFUSE`), the material's unused.
    pub colored: bool,
    /// USE_SPOT: some light has a cone (a cutoff other than 180 degrees).
    pub spot: bool,
    /// USE_ATTENUATION: some positional light's attenuation is other than `(1, 0, 0)`.
    pub attenuation: bool,
    /// LOCAL_VIEWER: `GL_LIGHT_MODEL_LOCAL_VIEWER`.
    pub local_viewer: bool,
    /// TWO_SIDED: `GL_LIGHT_MODEL_TWO_SIDE`, the back material on back faces.
    pub two_sided: bool,
    /// SEPARATE_SPECULAR: `GL_SEPARATE_SPECULAR_COLOR`, the secondary colours.
    pub separate_specular: bool,
    /// NORMALIZE or RESCALE_NORMAL (neither for [`NormalMode::None`]).
    pub normals: NormalMode,
    /// ALPHA_TEST: a cut-out object ([`LoadedObject::alpha_cutoff`]): the fragments whose
    /// textured alpha is below `u_alphaCutoff` are discarded (`glAlphaFunc(GL_GEQUAL,
    /// cutoff)` keeps the others). A cut-out object is lit two-sided (TWO_SIDED), whatever
    /// the light model says, so that the back of a leaf is lit as its own side.
    pub cutout: bool,
}

impl Key {
    /// The key that draws `object` under `options` with `lights` and the light model of
    /// `lighting`.
    pub(crate) fn for_object(
        options: &RenderOptions,
        lights: &[Light],
        lighting: &Lighting,
        object: &LoadedObject,
    ) -> Result<Key> {
        let model = FixedFunctionModel::new(lighting);
        let cutout = object.alpha_cutoff.is_some();
        Ok(Key {
            shading: options.shading,
            lights: LightCount::new(lights.len())?,
            textured: object.texture.is_some(),
            colored: object.mesh.colors.is_some(),
            spot: lights.iter().any(Light::is_spot),
            attenuation: lights
                .iter()
                .any(|l| !l.is_directional() && l.is_attenuated()),
            local_viewer: model.local_viewer,
            two_sided: model.two_sided || cutout,
            separate_specular: model.separate_specular,
            normals: model.normals,
            cutout,
        })
    }

    /// The key's defines, in order.
    pub(crate) fn defines(&self) -> Vec<Define> {
        vec![
            super::shading_define(self.shading),
            Define::Int("LIGHT_COUNT", self.lights.get() as u32),
            Define::Bool("USE_TEXTURE", self.textured),
            Define::Bool("USE_VERTEX_COLOR", self.colored),
            Define::Bool("USE_SPOT", self.spot),
            Define::Bool("USE_ATTENUATION", self.attenuation),
            Define::Bool("LOCAL_VIEWER", self.local_viewer),
            Define::Bool("TWO_SIDED", self.two_sided),
            Define::Bool("SEPARATE_SPECULAR", self.separate_specular),
            Define::Bool("NORMALIZE", self.normals == NormalMode::Normalize),
            Define::Bool("RESCALE_NORMAL", self.normals == NormalMode::Rescale),
            Define::Bool("ALPHA_TEST", self.cutout),
        ]
    }

    /// E.g. `fixed-function-gouraud-l8-tex`.
    pub(crate) fn name(&self) -> String {
        let mut n = format!(
            "{}-{}-l{}",
            ShaderSet::FixedFunction,
            self.shading,
            self.lights.get()
        );
        if self.textured {
            n += "-tex";
        }
        if self.colored {
            n += "-col";
        }
        for (on, tag) in [
            (self.spot, "-spot"),
            (self.attenuation, "-att"),
            (self.local_viewer, "-local"),
            (self.two_sided, "-2side"),
            (self.separate_specular, "-sep"),
            (self.normals == NormalMode::Normalize, "-normalize"),
            (self.normals == NormalMode::Rescale, "-rescale"),
            (self.cutout, "-cutout"),
        ] {
            if on {
                n += tag;
            }
        }
        n
    }

    /// Three shading models x 1 and 8 lights x untextured and textured x without and with
    /// vertex colours, each with the state of OpenGL's defaults (no spot, no attenuation,
    /// infinite viewer, one side, single colour, normals as transformed) and with every
    /// feature on (normalized with 8 lights, rescaled with 1), so that both sides of every
    /// `#if` compile in each combination; then each textured one cut out (two-sided).
    pub(crate) fn all() -> impl Iterator<Item = Key> {
        let plain = Self::bases().flat_map(|base| {
            let normals = if base.lights == LightCount::MAX {
                NormalMode::Normalize
            } else {
                NormalMode::Rescale
            };
            let general = Key {
                spot: true,
                attenuation: true,
                local_viewer: true,
                two_sided: true,
                separate_specular: true,
                normals,
                ..base
            };
            [base, general]
        });
        let cut = |k: Key| Key {
            cutout: true,
            two_sided: true,
            ..k
        };
        let plain: Vec<Key> = plain.collect();
        let cutouts: Vec<Key> = plain
            .iter()
            .filter(|k| k.textured)
            .copied()
            .map(cut)
            .collect();
        plain.into_iter().chain(cutouts)
    }

    /// [`Key::all`]'s combinations with OpenGL's default state.
    fn bases() -> impl Iterator<Item = Key> {
        [
            ShadingModel::Flat,
            ShadingModel::Gouraud,
            ShadingModel::Phong,
        ]
        .into_iter()
        .flat_map(|shading| {
            [LightCount::ONE, LightCount::MAX]
                .into_iter()
                .flat_map(move |lights| {
                    [false, true].into_iter().flat_map(move |textured| {
                        [false, true].into_iter().map(move |colored| Key {
                            shading,
                            lights,
                            textured,
                            colored,
                            spot: false,
                            attenuation: false,
                            local_viewer: false,
                            two_sided: false,
                            separate_specular: false,
                            normals: NormalMode::None,
                            cutout: false,
                        })
                    })
                })
        })
    }

    /// Every uniform with whether this key's program uses it: the texture only where
    /// textured; with vertex colours not the materials' ambient and diffuse reflectance;
    /// the back material only two-sided; the spot's values only with USE_SPOT, the
    /// attenuation only with USE_ATTENUATION; the directional half vector only under an
    /// infinite viewer; the normal scale only with RESCALE_NORMAL.
    pub(crate) fn uniform_table(&self) -> Vec<(Uniform, bool)> {
        use Uniform as U;
        Uniform::ALL
            .iter()
            .map(|&u| {
                let used = match u {
                    U::DiffuseTexture => self.textured,
                    U::MatAmbient | U::MatDiffuse => !self.colored,
                    U::BackMatAmbient | U::BackMatDiffuse => self.two_sided && !self.colored,
                    U::BackMatEmission | U::BackMatSpecular | U::BackMatShininess => self.two_sided,
                    U::LightSpotDirection
                    | U::LightSpotExponent
                    | U::LightSpotCutoff
                    | U::LightSpotCosCutoff => self.spot,
                    U::LightAttenuation => self.attenuation,
                    U::LightHalfVector => !self.local_viewer,
                    U::NormalScale => self.normals == NormalMode::Rescale,
                    U::AlphaCutoff => self.cutout,
                    _ => true,
                };
                (u, used)
            })
            .collect()
    }
}

/// What the fixed-function set refuses of the scene: the Phong reflection model, and
/// shininess outside the pipeline's `0..=128`.
pub(crate) fn check(scene: &Scene) -> Result<()> {
    if scene.render.reflection != ReflectionModel::BlinnPhong {
        return Err(Error::refused(
            "render.reflection",
            Refusal::FixedReflection,
        ));
    }
    for (i, object) in scene.objects.iter().enumerate() {
        let m = &object.material;
        let back = m.back.as_ref().and_then(|b| b.shininess);
        for (key, s) in [("shininess", m.shininess), ("back.shininess", back)] {
            if let Some(s) = s {
                check_exponent(&format!("object[{i}].material.{key}"), s)?;
            }
        }
    }
    Ok(())
}

/// What the fixed-function set refuses among the loaded values: more than [`MAX_LIGHTS`]
/// lights, and a shininess outside `0..=128` (MTL files included), naming the object.
pub(crate) fn check_loaded(scene: &LoadedScene) -> Result<()> {
    let n = scene.scene.lights.len();
    if n == 0 || n > MAX_LIGHTS {
        return Err(Error::refused(
            "light",
            Refusal::FixedLightCount {
                lights: n,
                max: MAX_LIGHTS,
            },
        ));
    }
    for object in &scene.objects {
        let m = &object.material;
        check_exponent(
            &format!("{}: material shininess", object.label),
            m.shininess,
        )?;
        check_exponent(
            &format!("{}: back material shininess", object.label),
            m.back.shininess,
        )?;
    }
    Ok(())
}

/// Refuses an exponent outside the fixed-function pipeline's `0..=128`.
fn check_exponent(key: &str, v: f32) -> Result<()> {
    if (0.0..=MAX_FIXED_FUNCTION_EXPONENT).contains(&v) {
        Ok(())
    } else {
        Err(Error::refused(
            key,
            Refusal::Exponent {
                value: v,
                max: MAX_FIXED_FUNCTION_EXPONENT,
            },
        ))
    }
}

uniform_table! {
    /// The fixed-function set's uniforms.
    Uniform {
        /// `u_modelViewMat`.
        ModelViewMat => "u_modelViewMat",
        /// `u_mvpMat`.
        MvpMat => "u_mvpMat",
        /// `u_normalMat` (of the modelview).
        NormalMat => "u_normalMat",
        /// `u_normalScale` (RESCALE_NORMAL only).
        NormalScale => "u_normalScale",
        /// `u_lightPosition[]`, eye space.
        LightPosition => "u_lightPosition",
        /// `u_lightHalfVector[]`.
        LightHalfVector => "u_lightHalfVector",
        /// `u_lightAmbientIntensity[]`.
        LightAmbient => "u_lightAmbientIntensity",
        /// `u_lightDiffuseIntensity[]`.
        LightDiffuse => "u_lightDiffuseIntensity",
        /// `u_lightSpecularIntensity[]`.
        LightSpecular => "u_lightSpecularIntensity",
        /// `u_lightAttenuation[]`.
        LightAttenuation => "u_lightAttenuation",
        /// `u_lightSpotDirection[]`.
        LightSpotDirection => "u_lightSpotDirection",
        /// `u_lightSpotExponent[]`.
        LightSpotExponent => "u_lightSpotExponent",
        /// `u_lightSpotCutoff[]`.
        LightSpotCutoff => "u_lightSpotCutoff",
        /// `u_lightSpotCosCutoff[]`.
        LightSpotCosCutoff => "u_lightSpotCosCutoff",
        /// `u_globalAmbient`.
        GlobalAmbient => "u_globalAmbient",
        /// `u_matEmission`.
        MatEmission => "u_matEmission",
        /// `u_matAmbientReflectance`.
        MatAmbient => "u_matAmbientReflectance",
        /// `u_matDiffuseReflectance`.
        MatDiffuse => "u_matDiffuseReflectance",
        /// `u_matSpecularReflectance`.
        MatSpecular => "u_matSpecularReflectance",
        /// `u_matShininess`.
        MatShininess => "u_matShininess",
        /// `u_backMatEmission`.
        BackMatEmission => "u_backMatEmission",
        /// `u_backMatAmbientReflectance`.
        BackMatAmbient => "u_backMatAmbientReflectance",
        /// `u_backMatDiffuseReflectance`.
        BackMatDiffuse => "u_backMatDiffuseReflectance",
        /// `u_backMatSpecularReflectance`.
        BackMatSpecular => "u_backMatSpecularReflectance",
        /// `u_backMatShininess`.
        BackMatShininess => "u_backMatShininess",
        /// `u_diffuseTexture` (USE_TEXTURE only).
        DiffuseTexture => "u_diffuseTexture",
        /// `u_alphaCutoff` (ALPHA_TEST only).
        AlphaCutoff => "u_alphaCutoff",
    }
}

/// The fixed-function set's per-frame values: the lights in eye space and the light model.
#[derive(Clone, Debug)]
pub(crate) struct FrameLights {
    /// The lights (empty where the set is not the fixed-function one).
    pub lights: Vec<FixedFunctionLight>,
    /// The light model.
    pub model: FixedFunctionModel,
}

impl FrameLights {
    /// The values of `frame`; its lights only `with_lights`.
    pub(crate) fn new(frame: &FrameUniforms, with_lights: bool) -> Self {
        FrameLights {
            lights: if with_lights {
                FixedFunctionLight::all(frame)
            } else {
                Vec::new()
            },
            model: FixedFunctionModel::new(&frame.lighting),
        }
    }
}

/// The fixed-function set's per-object extras: transforms and the back material.
#[derive(Clone, Debug)]
pub(crate) struct ObjectExtras {
    /// The modelview, MVP and normal transforms.
    pub matrices: FixedFunctionMatrices,
    /// The back material (`u_backMat*`).
    pub back: FaceMaterial,
}

impl ObjectExtras {
    /// The extras of an object with material `m` at `model` in `frame`.
    pub(crate) fn new(frame: &FrameUniforms, m: &ResolvedMaterial, model: &DMat4) -> Self {
        ObjectExtras {
            matrices: FixedFunctionMatrices::new(frame, model),
            back: m.back,
        }
    }
}

/// The lights and the light model.
pub(super) fn set_frame_uniforms(program: &Program, frame: &FrameLights) {
    use Uniform as U;
    let lights = &frame.lights;
    let each3 = |g: fn(&FixedFunctionLight) -> [f32; 3]| -> Vec<[f32; 3]> {
        lights.iter().map(g).collect()
    };
    let each1 = |g: fn(&FixedFunctionLight) -> f32| -> Vec<f32> { lights.iter().map(g).collect() };
    let positions: Vec<[f32; 4]> = lights.iter().map(|l| l.position).collect();
    program.set_vec4_array(U::LightPosition, &positions);
    program.set_vec3_array(U::LightHalfVector, &each3(|l| l.half_vector));
    program.set_vec3_array(U::LightAmbient, &each3(|l| l.ambient));
    program.set_vec3_array(U::LightDiffuse, &each3(|l| l.diffuse));
    program.set_vec3_array(U::LightSpecular, &each3(|l| l.specular));
    program.set_vec3_array(U::LightAttenuation, &each3(|l| l.attenuation));
    program.set_vec3_array(U::LightSpotDirection, &each3(|l| l.spot_direction));
    program.set_f32_array(U::LightSpotExponent, &each1(|l| l.spot_exponent));
    program.set_f32_array(U::LightSpotCutoff, &each1(|l| l.spot_cutoff));
    program.set_f32_array(U::LightSpotCosCutoff, &each1(|l| l.spot_cos_cutoff));
    let model = &frame.model;
    program.set_vec3(U::GlobalAmbient, model.global_ambient);
    program.set_i32(U::DiffuseTexture, 0);
}

/// The transforms and both materials.
pub(super) fn set_object_uniforms(program: &Program, u: &ObjectUniforms) {
    use Uniform as U;
    program.set_vec3(U::MatAmbient, u.ambient);
    program.set_vec3(U::MatDiffuse, u.diffuse);
    program.set_vec3(U::MatSpecular, u.specular);
    program.set_f32(U::MatShininess, u.shininess);
    program.set_f32(U::AlphaCutoff, u.alpha_cutoff);
    let Some(fixed) = &u.fixed else {
        return;
    };
    let m = &fixed.matrices;
    program.set_mat4(U::ModelViewMat, &m.modelview);
    program.set_mat4(U::MvpMat, &m.mvp);
    program.set_mat3(U::NormalMat, &m.normal);
    program.set_f32(U::NormalScale, m.normal_scale);
    program.set_vec3(U::MatEmission, u.emission);
    let b = &fixed.back;
    program.set_vec3(U::BackMatEmission, b.emission);
    program.set_vec3(U::BackMatAmbient, b.ambient);
    program.set_vec3(U::BackMatDiffuse, b.diffuse);
    program.set_vec3(U::BackMatSpecular, b.specular);
    program.set_f32(U::BackMatShininess, b.shininess);
}

/// One light as the fixed-function pipeline holds it: in eye space, in f32.
///
/// The legacy backend hands OpenGL the world-space values ([`FixedFunctionLight::world_position`],
/// [`FixedFunctionLight::world_spot_direction`]) with the view matrix loaded, and OpenGL
/// transforms them; the fixed-function shader set receives the eye-space values computed
/// here from the same f32 inputs (in f64, rounded once), which agree with OpenGL's to
/// within the rounding of a float product.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct FixedFunctionLight {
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
    pub(crate) fn new(light: &LightUniforms, view: &DMat4) -> Self {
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
    pub(crate) fn all(frame: &FrameUniforms) -> Vec<Self> {
        frame
            .lights
            .iter()
            .map(|l| Self::new(l, &frame.view))
            .collect()
    }
}

/// `cos(cutoff)` as Mesa computes it for the spot test (`light.c`): `cosf` of the f32 of
/// `cutoff * pi / 180` (computed in double), clamped at 0.
pub(crate) fn mesa_cos_cutoff(cutoff_deg: f32) -> f32 {
    let radians = (f64::from(cutoff_deg) * std::f64::consts::PI / 180.0) as f32;
    radians.cos().max(0.0)
}

/// The fixed-function pipeline's per-object transforms, as it derives them from the f32
/// modelview and projection matrices it was given.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct FixedFunctionMatrices {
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
    pub(crate) fn new(frame: &FrameUniforms, model: &DMat4) -> Self {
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
pub(crate) fn mesa_matmul4(a: &[f32; 16], b: &[f32; 16]) -> [f32; 16] {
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
pub(crate) struct FixedFunctionModel {
    /// `u_globalAmbient`.
    pub global_ambient: [f32; 3],
    /// `GL_LIGHT_MODEL_LOCAL_VIEWER` (LOCAL_VIEWER).
    pub local_viewer: bool,
    /// `GL_LIGHT_MODEL_TWO_SIDE` (TWO_SIDED).
    pub two_sided: bool,
    /// `GL_SEPARATE_SPECULAR_COLOR` (SEPARATE_SPECULAR).
    pub separate_specular: bool,
    /// `GL_NORMALIZE` (NORMALIZE), `GL_RESCALE_NORMAL` (RESCALE_NORMAL) or neither.
    pub normals: NormalMode,
}

impl FixedFunctionModel {
    /// The values of `lighting`, defaults filled in.
    pub(crate) fn new(lighting: &Lighting) -> Self {
        FixedFunctionModel {
            global_ambient: lighting.fixed_global_ambient(),
            local_viewer: lighting.fixed_local_viewer(),
            two_sided: lighting.two_sided,
            separate_specular: lighting.fixed_separate_specular(),
            normals: lighting.fixed_normals(),
        }
    }
}
