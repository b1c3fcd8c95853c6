//! The tutorial set: the tutorial's shaders, corrected only so that they compile and mean
//! what the text says. One light, always sampled, always specular.

pub(crate) mod cpu;
pub(crate) mod verbatim;

use super::defines::Define;
use super::{Family, ObjectUniforms, Shading};
use crate::error::{Error, Refusal, Result};
use crate::gl::Program;
use crate::scene::frame::{FrameUniforms, mat4_f32, vec3_f32};
use crate::scene::lighting::{ReflectionModel, ShaderSet, Terms};
use crate::scene::load::LoadedObject;
use crate::scene::{Light, RenderOptions, Scene};

pub(super) const FAMILY: Family = Family {
    dir: "glsl/tutorial",
    lighting: include_str!("../../../glsl/tutorial/lighting.glsl"),
    vert: include_str!("../../../glsl/tutorial/shader.vert"),
    geom: include_str!("../../../glsl/tutorial/shader.geom"),
    frag: include_str!("../../../glsl/tutorial/shader.frag"),
};

/// What selects a tutorial-set program.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub(crate) struct Key {
    /// Where lighting is evaluated (flat by its method).
    pub shading: Shading,
    /// Which specular term.
    pub reflection: ReflectionModel,
    /// `LIGHT_DIRECTIONAL`: the light is directional (a correctness define: the position
    /// is a direction).
    pub directional: bool,
    /// Which terms are lit: `NO_DIFFUSE` (ambient only) and `NO_SPECULAR` switch the
    /// others off, for the tutorial's sections one at a time.
    pub terms: Terms,
    /// Not NO_SPECULAR_GUARD: the specular term only where `N . L > 0` (the tutorial's
    /// rule; always on where the specular term is off).
    pub specular_guard: bool,
    /// USE_VERTEX_COLOR: the mesh's colours are the ambient and diffuse reflectance, the
    /// material's unused.
    pub colored: bool,
}

impl Key {
    /// The key that draws `object` under `options` with `lights` (the tutorial has no
    /// specialisations to skip).
    pub(crate) fn for_object(
        options: &RenderOptions,
        lights: &[Light],
        object: &LoadedObject,
    ) -> Key {
        Key {
            shading: Shading::for_mesh(options, &object.mesh),
            reflection: options.reflection,
            directional: !lights.is_empty() && lights.iter().all(Light::is_directional),
            terms: options.terms,
            specular_guard: options.specular_guard || !options.terms.specular(),
            colored: object.mesh.colors.is_some(),
        }
    }

    /// The key's defines, in order.
    pub(crate) fn defines(&self) -> Vec<Define> {
        let mut d = self.shading.defines(self.reflection);
        d.push(Define::Bool("LIGHT_DIRECTIONAL", self.directional));
        d.push(Define::Bool("NO_DIFFUSE", !self.terms.diffuse()));
        d.push(Define::Bool("NO_SPECULAR", !self.terms.specular()));
        d.push(Define::Bool("NO_SPECULAR_GUARD", !self.specular_guard));
        d.push(Define::Bool("USE_VERTEX_COLOR", self.colored));
        d
    }

    /// E.g. `tutorial-flat-phong-geometry-directional`.
    pub(crate) fn name(&self) -> String {
        let mut n = self.shading.name(ShaderSet::Tutorial, self.reflection);
        if self.directional {
            n += "-directional";
        }
        if self.terms != Terms::All {
            n += &format!("-{}", self.terms);
        }
        if !self.specular_guard {
            n += "-unguarded";
        }
        if self.colored {
            n += "-col";
        }
        n
    }

    /// The keys of `shading` and `reflection`: point and directional, each with every
    /// choice of terms (all three also without the specular guard), without and with vertex
    /// colours.
    pub(crate) fn all(shading: Shading, reflection: ReflectionModel) -> impl Iterator<Item = Key> {
        let terms = [
            (Terms::All, true),
            (Terms::All, false),
            (Terms::AmbientDiffuse, true),
            (Terms::Ambient, true),
        ];
        [false, true].into_iter().flat_map(move |directional| {
            terms.into_iter().flat_map(move |(terms, specular_guard)| {
                [false, true].into_iter().map(move |colored| Key {
                    shading,
                    reflection,
                    directional,
                    terms,
                    specular_guard,
                    colored,
                })
            })
        })
    }

    /// Every uniform with whether this key's program uses it: all of them with every term;
    /// without the diffuse term, not its inputs, nor the light's position and the normal
    /// matrix (only the ambient term is left); without the specular term, not its inputs
    /// nor the camera position (the view vector serves only the specular term); with
    /// vertex colours, not the material's ambient and diffuse reflectance.
    pub(crate) fn uniform_table(&self) -> Vec<(Uniform, bool)> {
        use Uniform as U;
        let (diffuse, specular) = (self.terms.diffuse(), self.terms.specular());
        Uniform::ALL
            .iter()
            .map(|&u| {
                let used = match u {
                    U::MatAmbient => !self.colored,
                    U::MatDiffuse => diffuse && !self.colored,
                    U::LightDiffuse => diffuse,
                    U::LightSpecular | U::MatSpecular | U::MatShininess | U::CameraPosition => {
                        specular
                    }
                    U::LightPosition | U::NormalMat => diffuse || specular,
                    _ => true,
                };
                (u, used)
            })
            .collect()
    }
}

/// What the tutorial set refuses: more or fewer lights than one, and the fixed-function
/// state it cannot honour.
pub(crate) fn check(scene: &Scene) -> Result<()> {
    let n = scene.lights.len();
    if n != 1 {
        return Err(Error::refused(
            "light",
            Refusal::TutorialLightCount { lights: n },
        ));
    }
    let set = ShaderSet::Tutorial;
    super::check_light_model(scene, set, (true, Refusal::SeparateSpecular { set }))?;
    super::check_falloff_and_emission(scene, set)
}

uniform_table! {
    /// The tutorial set's uniforms.
    Uniform {
        /// `u_modelMat`.
        ModelMat => "u_modelMat",
        /// `u_viewMat`.
        ViewMat => "u_viewMat",
        /// `u_projMat`.
        ProjMat => "u_projMat",
        /// `u_normalMat`.
        NormalMat => "u_normalMat",
        /// `u_cameraPosition`.
        CameraPosition => "u_cameraPosition",
        /// `u_lightPosition` (xyz of the position, or of the direction).
        LightPosition => "u_lightPosition",
        /// `u_lightAmbientIntensity`.
        LightAmbient => "u_lightAmbientIntensity",
        /// `u_lightDiffuseIntensity`.
        LightDiffuse => "u_lightDiffuseIntensity",
        /// `u_lightSpecularIntensity`.
        LightSpecular => "u_lightSpecularIntensity",
        /// `u_matAmbientReflectance`.
        MatAmbient => "u_matAmbientReflectance",
        /// `u_matDiffuseReflectance`.
        MatDiffuse => "u_matDiffuseReflectance",
        /// `u_matSpecularReflectance`.
        MatSpecular => "u_matSpecularReflectance",
        /// `u_matShininess`.
        MatShininess => "u_matShininess",
        /// `u_diffuseTexture` (unit 0; white where untextured).
        DiffuseTexture => "u_diffuseTexture",
    }
}

/// Camera, the one light and the texture unit.
pub(super) fn set_frame_uniforms(program: &Program, f: &FrameUniforms) {
    use Uniform as U;
    program.set_mat4(U::ViewMat, &mat4_f32(&f.view));
    program.set_mat4(U::ProjMat, &mat4_f32(&f.proj));
    program.set_vec3(U::CameraPosition, vec3_f32(f.camera_position));
    // `check` guarantees exactly one light.
    if let Some(l) = f.lights.first() {
        program.set_vec3(U::LightPosition, vec3_f32(l.position.truncate()));
        program.set_vec3(U::LightAmbient, vec3_f32(l.ambient));
        program.set_vec3(U::LightDiffuse, vec3_f32(l.diffuse));
        program.set_vec3(U::LightSpecular, vec3_f32(l.specular));
    }
    program.set_i32(U::DiffuseTexture, 0);
}

/// The model and normal matrices and the material.
pub(super) fn set_object_uniforms(program: &Program, u: &ObjectUniforms) {
    use Uniform as U;
    program.set_mat4(U::ModelMat, &u.model);
    program.set_mat3(U::NormalMat, &u.normal);
    program.set_vec3(U::MatAmbient, u.ambient);
    program.set_vec3(U::MatDiffuse, u.diffuse);
    program.set_vec3(U::MatSpecular, u.specular);
    program.set_f32(U::MatShininess, u.shininess);
}
