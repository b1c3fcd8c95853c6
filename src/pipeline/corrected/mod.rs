//! The corrected set: per-fragment L and V, guarded normalization, clamped terms, 1 to
//! [`MAX_LIGHTS`] lights; variants specialised to the object (texture, specular term, light
//! count, directional lights) as the skips allow; an open object (not closed, see
//! [`crate::scene::skip::closed_objects`]) gets TWO_SIDED, lit on the side the camera sees;
//! a cut-out object (a texture with alpha) gets ALPHA_TEST, and TWO_SIDED with it; a scene
//! whose lights have a spot cone or distance attenuation is drawn with LIGHT_FALLOFF.

pub(crate) mod cpu;

use super::defines::Define;
use super::{Family, LightCount, ObjectUniforms, Shading};
use crate::error::{Refusal, Result};
use crate::gl::Program;
use crate::scene::frame::{FrameUniforms, mat4_f32, vec3_f32};
use crate::scene::lighting::{ReflectionModel, ShaderSet};
use crate::scene::load::LoadedObject;
use crate::scene::skip::Skips;
use crate::scene::{Light, MAX_LIGHTS, RenderOptions, Scene};

pub(super) const FAMILY: Family = Family {
    dir: "glsl/corrected",
    lighting: include_str!("../../../glsl/corrected/lighting.glsl"),
    vert: include_str!("../../../glsl/corrected/shader.vert"),
    geom: include_str!("../../../glsl/corrected/shader.geom"),
    frag: include_str!("../../../glsl/corrected/shader.frag"),
};

/// What selects a corrected-set program.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub(crate) struct Key {
    /// Where lighting is evaluated (flat by its method).
    pub shading: Shading,
    /// Which specular term.
    pub reflection: ReflectionModel,
    /// LIGHT_COUNT: the light arrays' length (lights past the scene's have zero intensity).
    pub lights: LightCount,
    /// USE_TEXTURE: sample `u_diffuseTexture`.
    pub textured: bool,
    /// LIGHTS_DIRECTIONAL: every light is directional, no light vector from the position
    /// (an optimisation: the general variant computes the same).
    pub directional: bool,
    /// With specular code; false gives NO_SPECULAR, for objects whose specular term is zero.
    pub specular: bool,
    /// USE_VERTEX_COLOR: the mesh's colours are the ambient and diffuse reflectance, the
    /// material's unused. Only the general variant (8 lights, textured, point lights, with
    /// specular) has a coloured twin, so that colours add one program per shading.
    pub colored: bool,
    /// UNLIT: a point cloud without normals, drawn in its diffuse reflectance (the vertex
    /// colour or the material's) with no lighting. Only the general variant and its
    /// coloured twin have an unlit twin.
    pub unlit: bool,
    /// TWO_SIDED: an open surface, lit on the side the camera sees (the normal turned
    /// toward the viewer where it points away): an object whose mesh is not closed, and
    /// every cut-out one. Never with UNLIT (no normal to turn).
    pub two_sided: bool,
    /// ALPHA_TEST: a cut-out object ([`LoadedObject::alpha_cutoff`]): fragments whose
    /// texture alpha is below `u_alphaCutoff` are discarded. Only with USE_TEXTURE and
    /// TWO_SIDED (its back shows through its holes).
    pub cutout: bool,
    /// LIGHT_FALLOFF: the lights' spot cones and distance attenuation (C9), where a light
    /// of the scene has either; the other specialisations stay as they are.
    pub falloff: bool,
}

impl Key {
    /// The key that draws `object` under `options` with `lights` and the specialisations
    /// `skips` allows; `closed` is whether its surface is closed
    /// ([`crate::scene::skip::closed_objects`]): an open one is lit two-sided.
    pub(crate) fn for_object(
        options: &RenderOptions,
        lights: &[Light],
        object: &LoadedObject,
        skips: &Skips,
        closed: bool,
    ) -> Result<Key> {
        let all_directional = !lights.is_empty() && lights.iter().all(Light::is_directional);
        let no_specular =
            object.material.specular == [0.0; 3] || lights.iter().all(|l| l.specular == [0.0; 3]);
        let shading = Shading::for_mesh(options, &object.mesh);
        let cutout = object.alpha_cutoff.is_some();
        let two_sided = cutout || !closed;
        let falloff = lights.iter().any(Light::has_falloff) || !skips.specialise_falloff;
        if object.mesh.unlit_points() {
            // Points are not cut out: a point has one texel; unlit, nor two-sided.
            return Ok(Key::unlit(
                shading,
                options.reflection,
                object.mesh.colors.is_some(),
            ));
        }
        if object.mesh.colors.is_some() {
            return Ok(Key {
                falloff,
                ..Key::colored(shading, options.reflection, two_sided, cutout)
            });
        }
        Ok(Key {
            shading,
            reflection: options.reflection,
            lights: if skips.specialise_light_count {
                LightCount::new(lights.len())?
            } else {
                LightCount::MAX
            },
            textured: cutout || object.texture.is_some() || !skips.specialise_texture,
            directional: all_directional && skips.specialise_directional,
            specular: !(skips.specialise_specular && no_specular),
            colored: false,
            unlit: false,
            two_sided,
            cutout,
            falloff,
        })
    }

    /// The key of a mesh with vertex colours: the unspecialised one (which every object
    /// could be drawn with) with USE_VERTEX_COLOR, TWO_SIDED where `two_sided` or `cutout`,
    /// and ALPHA_TEST where `cutout`.
    fn colored(
        shading: Shading,
        reflection: ReflectionModel,
        two_sided: bool,
        cutout: bool,
    ) -> Key {
        Key {
            shading,
            reflection,
            lights: LightCount::MAX,
            textured: true,
            directional: false,
            specular: true,
            colored: true,
            unlit: false,
            two_sided: two_sided || cutout,
            cutout,
            falloff: false,
        }
    }

    /// The key of a point cloud without normals: the unspecialised one with UNLIT, and
    /// USE_VERTEX_COLOR where `colored`.
    fn unlit(shading: Shading, reflection: ReflectionModel, colored: bool) -> Key {
        Key {
            unlit: true,
            colored,
            ..Key::colored(shading, reflection, false, false)
        }
    }

    /// The key's defines, in order.
    pub(crate) fn defines(&self) -> Vec<Define> {
        let mut d = self.shading.defines(self.reflection);
        d.extend([
            Define::Int("LIGHT_COUNT", self.lights.get() as u32),
            Define::Bool("USE_TEXTURE", self.textured),
            Define::Bool("LIGHTS_DIRECTIONAL", self.directional),
            Define::Bool("NO_SPECULAR", !self.specular),
            Define::Bool("USE_VERTEX_COLOR", self.colored),
            Define::Bool("UNLIT", self.unlit),
            Define::Bool("TWO_SIDED", self.two_sided),
            Define::Bool("ALPHA_TEST", self.cutout),
            Define::Bool("LIGHT_FALLOFF", self.falloff),
        ]);
        d
    }

    /// E.g. `corrected-phong-blinn-phong-l1-tex`.
    pub(crate) fn name(&self) -> String {
        let mut n = self.shading.name(ShaderSet::Corrected, self.reflection);
        n += &format!("-l{}", self.lights.get());
        if self.textured {
            n += "-tex";
        }
        if self.directional {
            n += "-dir";
        }
        if !self.specular {
            n += "-nospec";
        }
        if self.colored {
            n += "-col";
        }
        if self.unlit {
            n += "-unlit";
        }
        if self.two_sided {
            n += "-2side";
        }
        if self.cutout {
            n += "-cutout";
        }
        if self.falloff {
            n += "-falloff";
        }
        n
    }

    /// The keys of `shading` and `reflection`: 1 and [`MAX_LIGHTS`] lights x untextured and
    /// textured, each one- and two-sided, and textured cut out (two-sided) x point and
    /// directional x with and without specular; then the general key with vertex colours,
    /// one-sided, two-sided and cut out; then the unlit general key, without and with
    /// vertex colours; then with LIGHT_FALLOFF: 1 and [`MAX_LIGHTS`] lights x the five
    /// surfaces above, with specular, and the coloured key, one-sided, two-sided and cut out
    /// (the other specialisations combine with it as they do without it).
    pub(crate) fn all(shading: Shading, reflection: ReflectionModel) -> impl Iterator<Item = Key> {
        // (textured, two-sided, cut out)
        const SURFACES: [(bool, bool, bool); 5] = [
            (false, false, false),
            (false, true, false),
            (true, false, false),
            (true, true, false),
            (true, true, true),
        ];
        [LightCount::ONE, LightCount::MAX]
            .into_iter()
            .flat_map(move |lights| {
                SURFACES
                    .into_iter()
                    .flat_map(move |(textured, two_sided, cutout)| {
                        [false, true].into_iter().flat_map(move |directional| {
                            [true, false].into_iter().map(move |specular| Key {
                                shading,
                                reflection,
                                lights,
                                textured,
                                directional,
                                specular,
                                colored: false,
                                unlit: false,
                                two_sided,
                                cutout,
                                falloff: false,
                            })
                        })
                    })
            })
            .chain(
                [(false, false), (true, false), (true, true)].map(move |(two_sided, cutout)| {
                    Key::colored(shading, reflection, two_sided, cutout)
                }),
            )
            .chain([false, true].map(move |colored| Key::unlit(shading, reflection, colored)))
            .chain(
                [LightCount::ONE, LightCount::MAX]
                    .into_iter()
                    .flat_map(move |lights| {
                        SURFACES
                            .into_iter()
                            .map(move |(textured, two_sided, cutout)| Key {
                                shading,
                                reflection,
                                lights,
                                textured,
                                directional: false,
                                specular: true,
                                colored: false,
                                unlit: false,
                                two_sided,
                                cutout,
                                falloff: true,
                            })
                    }),
            )
            .chain(
                [(false, false), (true, false), (true, true)].map(move |(two_sided, cutout)| Key {
                    falloff: true,
                    ..Key::colored(shading, reflection, two_sided, cutout)
                }),
            )
    }

    /// Every uniform with whether this key's program uses it: the texture only with
    /// USE_TEXTURE; under NO_SPECULAR neither the specular inputs nor the camera position
    /// (the view vector serves only the specular term, and TWO_SIDED's turn of the normal
    /// toward the viewer); with vertex colours not the material's ambient and diffuse
    /// reflectance; the cutoff only with ALPHA_TEST; the spot and attenuation parameters
    /// only with LIGHT_FALLOFF. Unlit: the matrices that place the
    /// point, the diffuse reflectance (without vertex colours), the texture and the
    /// emission alone.
    pub(crate) fn uniform_table(&self) -> Vec<(Uniform, bool)> {
        use Uniform as U;
        Uniform::ALL
            .iter()
            .map(|&u| {
                let used = match u {
                    _ if self.unlit => match u {
                        U::ModelMat | U::ViewMat | U::ProjMat | U::MatEmission => true,
                        U::MatDiffuse => !self.colored,
                        U::DiffuseTexture => self.textured,
                        _ => false,
                    },
                    U::DiffuseTexture => self.textured,
                    U::MatAmbient | U::MatDiffuse => !self.colored,
                    U::CameraPosition => self.specular || self.two_sided,
                    U::LightSpecular | U::MatSpecular | U::MatShininess => self.specular,
                    U::AlphaCutoff => self.cutout,
                    U::LightAttenuation
                    | U::LightSpotDirection
                    | U::LightSpotExponent
                    | U::LightSpotCutoff
                    | U::LightSpotCosCutoff => self.falloff,
                    _ => true,
                };
                (u, used)
            })
            .collect()
    }
}

/// What the corrected set refuses: the fixed-function state it cannot honour (1 to
/// [`MAX_LIGHTS`] lights are checked for every set).
pub(crate) fn check(scene: &Scene) -> Result<()> {
    let set = ShaderSet::Corrected;
    super::check_light_model(scene, set, (false, Refusal::SingleColor { set }))
}

uniform_table! {
    /// The corrected set's uniforms.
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
        /// `u_lightPosition[]` (w = 0: a direction).
        LightPosition => "u_lightPosition",
        /// `u_lightAmbientIntensity[]`.
        LightAmbient => "u_lightAmbientIntensity",
        /// `u_lightDiffuseIntensity[]`.
        LightDiffuse => "u_lightDiffuseIntensity",
        /// `u_lightSpecularIntensity[]`.
        LightSpecular => "u_lightSpecularIntensity",
        /// `u_matAmbientReflectance`.
        MatAmbient => "u_matAmbientReflectance",
        /// `u_matDiffuseReflectance`.
        MatDiffuse => "u_matDiffuseReflectance",
        /// `u_matSpecularReflectance`.
        MatSpecular => "u_matSpecularReflectance",
        /// `u_matShininess`.
        MatShininess => "u_matShininess",
        /// `u_diffuseTexture` (USE_TEXTURE only).
        DiffuseTexture => "u_diffuseTexture",
        /// `u_alphaCutoff` (ALPHA_TEST only).
        AlphaCutoff => "u_alphaCutoff",
        /// `u_matEmission`.
        MatEmission => "u_matEmission",
        /// `u_lightAttenuation[]` (LIGHT_FALLOFF only).
        LightAttenuation => "u_lightAttenuation",
        /// `u_lightSpotDirection[]` (LIGHT_FALLOFF only).
        LightSpotDirection => "u_lightSpotDirection",
        /// `u_lightSpotExponent[]` (LIGHT_FALLOFF only).
        LightSpotExponent => "u_lightSpotExponent",
        /// `u_lightSpotCutoff[]` (LIGHT_FALLOFF only).
        LightSpotCutoff => "u_lightSpotCutoff",
        /// `u_lightSpotCosCutoff[]` (LIGHT_FALLOFF only).
        LightSpotCosCutoff => "u_lightSpotCosCutoff",
    }
}

/// Camera, lights and texture unit; the light arrays are padded to the key's light count
/// with lights of zero intensity (the general, unspecialised variant).
pub(super) fn set_frame_uniforms(program: &Program, f: &FrameUniforms, key: &Key) {
    use Uniform as U;
    program.set_mat4(U::ViewMat, &mat4_f32(&f.view));
    program.set_mat4(U::ProjMat, &mat4_f32(&f.proj));
    program.set_vec3(U::CameraPosition, vec3_f32(f.camera_position));
    let n = key.lights.get().max(f.lights.len());
    let pos: Vec<[f32; 4]> = (0..n)
        .map(|i| {
            f.lights
                .get(i)
                .map_or([0.0; 4], |l| l.position.to_array().map(|x| x as f32))
        })
        .collect();
    let each = |g: fn(&crate::scene::frame::LightUniforms) -> glam::DVec3| -> Vec<[f32; 3]> {
        (0..n)
            .map(|i| f.lights.get(i).map_or([0.0; 3], |l| vec3_f32(g(l))))
            .collect()
    };
    program.set_vec4_array(U::LightPosition, &pos);
    program.set_vec3_array(U::LightAmbient, &each(|l| l.ambient));
    program.set_vec3_array(U::LightDiffuse, &each(|l| l.diffuse));
    program.set_vec3_array(U::LightSpecular, &each(|l| l.specular));
    if key.falloff {
        // Padding lights have zero intensity; their falloff is OpenGL's default, 1.
        let falloff: Vec<Falloff> = (0..n)
            .map(|i| f.lights.get(i).map_or(Falloff::NONE, Falloff::of))
            .collect();
        let column = |g: fn(&Falloff) -> f32| falloff.iter().map(g).collect::<Vec<f32>>();
        let vectors = |g: fn(&Falloff) -> [f32; 3]| falloff.iter().map(g).collect::<Vec<_>>();
        program.set_vec3_array(U::LightAttenuation, &vectors(|l| l.attenuation));
        program.set_vec3_array(U::LightSpotDirection, &vectors(|l| l.spot_direction));
        program.set_f32_array(U::LightSpotExponent, &column(|l| l.spot_exponent));
        program.set_f32_array(U::LightSpotCutoff, &column(|l| l.spot_cutoff));
        program.set_f32_array(U::LightSpotCosCutoff, &column(|l| l.spot_cos_cutoff));
    }
    program.set_i32(U::DiffuseTexture, 0);
}

/// A light's falloff uniforms (C9) as GL receives them, which the CPU twin reads too.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Falloff {
    /// `u_lightAttenuation[i]`: k_c, k_l, k_q.
    pub attenuation: [f32; 3],
    /// `u_lightSpotDirection[i]`: the unit spot direction, world space.
    pub spot_direction: [f32; 3],
    /// `u_lightSpotExponent[i]`.
    pub spot_exponent: f32,
    /// `u_lightSpotCutoff[i]`: degrees, 180 for no cone.
    pub spot_cutoff: f32,
    /// `u_lightSpotCosCutoff[i]`: the cutoff's cosine, as the fixed-function set computes
    /// it (Mesa's `cosf`, clamped at 0: a cutoff is at most 90 degrees or 180, none).
    pub spot_cos_cutoff: f32,
}

impl Falloff {
    /// OpenGL's defaults: no attenuation, no cone (a factor of 1).
    pub(crate) const NONE: Falloff = Falloff {
        attenuation: [1.0, 0.0, 0.0],
        spot_direction: [0.0, 0.0, -1.0],
        spot_exponent: 0.0,
        spot_cutoff: 180.0,
        spot_cos_cutoff: 0.0,
    };

    /// The falloff uniforms of `light`.
    pub(crate) fn of(light: &crate::scene::frame::LightUniforms) -> Falloff {
        Falloff {
            attenuation: vec3_f32(light.attenuation),
            spot_direction: vec3_f32(light.spot_direction.normalize_or_zero()),
            spot_exponent: light.spot_exponent as f32,
            spot_cutoff: light.spot_cutoff_deg as f32,
            spot_cos_cutoff: crate::pipeline::fixed_function::mesa_cos_cutoff(
                light.spot_cutoff_deg as f32,
            ),
        }
    }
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
    program.set_f32(U::AlphaCutoff, u.alpha_cutoff);
    program.set_vec3(U::MatEmission, u.emission);
}

const _: () = assert!(MAX_LIGHTS <= u8::MAX as usize);
