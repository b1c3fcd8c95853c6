//! The tutorial shader set in f64: glsl/tutorial/lighting.glsl, then the stage mains of
//! shader.vert, shader.geom and shader.frag, function by function and in the same order,
//! so that this file can be read beside the GLSL. Each function names the GLSL it mirrors.
//!
//! The `#define`s of the variant (SHADING_*, REFLECTION_*, FLAT_GEOMETRY,
//! LIGHT_DIRECTIONAL, NO_DIFFUSE, NO_SPECULAR, NO_SPECULAR_GUARD, USE_VERTEX_COLOR) are the fields of [`Defines`]; the uniforms are the fields of
//! [`Program`], named after them.

use glam::DVec3;

use crate::pipeline::Shading;
use crate::pipeline::cpu::texture::Texture;
use crate::pipeline::cpu::{ClipVertex, FlatVaryings, Varyings};
use crate::pipeline::cpu::{
    Matrices, Precision, Shader, VertexInput, diffuse_texture, get2, get3, matrices, put2, put3,
    reflectance,
};
use crate::pipeline::tutorial::Key;
use crate::scene::frame::FrameUniforms;
use crate::scene::lighting::FlatMethod;
use crate::scene::lighting::{ReflectionModel, ShadingModel};
use crate::scene::load::LoadedObject;

/// The variant's `#define`s.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Defines {
    /// SHADING_FLAT, SHADING_GOURAUD or SHADING_PHONG.
    pub shading: ShadingModel,
    /// REFLECTION_PHONG or REFLECTION_BLINN_PHONG.
    pub reflection: ReflectionModel,
    /// FLAT_GEOMETRY: flat shading through the geometry shader.
    pub flat_geometry: bool,
    /// LIGHT_DIRECTIONAL: `u_lightPosition` is the direction to the light.
    pub light_directional: bool,
    /// Not NO_DIFFUSE: the diffuse term is lit.
    pub diffuse: bool,
    /// Not NO_SPECULAR: the specular term is lit.
    pub specular: bool,
    /// Not NO_SPECULAR_GUARD: the specular term only where `N . L > 0`.
    pub specular_guard: bool,
    /// USE_VERTEX_COLOR: `i_color` is the ambient and diffuse reflectance.
    pub use_vertex_color: bool,
}

/// One program of the tutorial set with its uniforms set.
pub(crate) struct Program {
    /// The `#define`s it was built with.
    pub defines: Defines,
    /// `u_modelMat`, `u_viewMat`, `u_projMat`, `u_normalMat`.
    pub matrices: Matrices,
    /// `u_lightPosition` (position, or direction to the light with LIGHT_DIRECTIONAL).
    pub light_position: DVec3,
    /// `u_cameraPosition`.
    pub camera_position: DVec3,
    /// `u_lightAmbientIntensity`.
    pub light_ambient_intensity: DVec3,
    /// `u_lightDiffuseIntensity`.
    pub light_diffuse_intensity: DVec3,
    /// `u_lightSpecularIntensity`.
    pub light_specular_intensity: DVec3,
    /// `u_matAmbientReflectance`.
    pub mat_ambient_reflectance: DVec3,
    /// `u_matDiffuseReflectance`.
    pub mat_diffuse_reflectance: DVec3,
    /// `u_matSpecularReflectance`.
    pub mat_specular_reflectance: DVec3,
    /// `u_matShininess`.
    pub mat_shininess: f64,
    /// `u_diffuseTexture` (the white 1x1 texture where the object has none).
    pub diffuse_texture: Texture,
}

/// Where each stage's `out` variables live in [`Varyings`] / [`FlatVaryings`].
mod slot {
    // SHADING_PHONG: vertex -> fragment.
    pub(crate) const O_NORMAL: usize = 0;
    pub(crate) const O_TO_LIGHT: usize = 3;
    pub(crate) const O_TO_CAMERA: usize = 6;
    pub(crate) const O_TEXCOORDS_PHONG: usize = 9;
    // SHADING_GOURAUD: vertex -> fragment.
    pub(crate) const O_LIGHTING_GOURAUD: usize = 0;
    pub(crate) const O_TEXCOORDS_GOURAUD: usize = 3;
    // SHADING_FLAT (either method): `flat out vec3 o_lighting` and `out vec2 o_texcoords`.
    pub(crate) const O_LIGHTING_FLAT: usize = 0;
    pub(crate) const O_TEXCOORDS_FLAT: usize = 0;
    // FLAT_GEOMETRY: vertex -> geometry.
    pub(crate) const G_WORLD_POSITION: usize = 0;
    pub(crate) const G_OBJECT_POSITION: usize = 3;
    pub(crate) const G_TEXCOORDS: usize = 6;
    // USE_VERTEX_COLOR: `o_color` (SHADING_PHONG), `g_color` (FLAT_GEOMETRY).
    pub(crate) const O_COLOR: usize = 11;
    pub(crate) const G_COLOR: usize = 8;
}

/// GLSL `normalize(v)`: `v / length(v)` (NaN for a zero vector, as in GLSL).
fn normalize(v: DVec3) -> DVec3 {
    v / v.length()
}

/// GLSL `reflect(I, N)`: `I - 2 dot(N, I) N`.
fn reflect(i: DVec3, n: DVec3) -> DVec3 {
    i - 2.0 * n.dot(i) * n
}

/// GLSL `pow(x, y)` for the `x` in [0, 1] the shaders give it. GLSL leaves `pow(0, 0)`
/// undefined (llvmpipe computes exp2(0 * log2(0)) = NaN); f64 `powf` gives 1. The tutorial
/// set keeps that case "left to the driver", so a scene with shininess 0 may differ there.
fn pow(x: f64, y: f64) -> f64 {
    x.powf(y)
}

// ---- lighting.glsl ----

impl Program {
    /// GLSL: `ambientReflectance`.
    fn ambient_reflectance(&self, color: DVec3) -> DVec3 {
        if self.defines.use_vertex_color {
            color
        } else {
            self.mat_ambient_reflectance
        }
    }

    /// GLSL: `diffuseReflectance`.
    fn diffuse_reflectance(&self, color: DVec3) -> DVec3 {
        if self.defines.use_vertex_color {
            color
        } else {
            self.mat_diffuse_reflectance
        }
    }

    /// GLSL: `ambientLighting`.
    fn ambient_lighting(&self, color: DVec3) -> DVec3 {
        self.ambient_reflectance(color) * self.light_ambient_intensity
    }

    /// GLSL: `diffuseLighting`.
    fn diffuse_lighting(&self, n: DVec3, l: DVec3, color: DVec3) -> DVec3 {
        if !self.defines.diffuse {
            return DVec3::ZERO;
        }
        // calculation as for Lambertian reflection
        let diffuse_term = n.dot(l).clamp(0.0, 1.0);
        self.diffuse_reflectance(color) * self.light_diffuse_intensity * diffuse_term
    }

    /// GLSL: `specularLighting`.
    fn specular_lighting(&self, n: DVec3, l: DVec3, v: DVec3) -> DVec3 {
        if !self.defines.specular {
            return DVec3::ZERO;
        }
        let mut specular_term = 0.0;
        // calculate specular reflection only if the surface is oriented to the light source
        if !self.defines.specular_guard || n.dot(l) > 0.0 {
            specular_term = match self.defines.reflection {
                ReflectionModel::BlinnPhong => {
                    // half vector
                    let h = normalize(l + v);
                    pow(n.dot(h).clamp(0.0, 1.0), self.mat_shininess)
                }
                ReflectionModel::Phong => {
                    // reflected direction to light
                    let r = reflect(-l, n);
                    pow(v.dot(r).clamp(0.0, 1.0), self.mat_shininess)
                }
            };
        }
        self.mat_specular_reflectance * self.light_specular_intensity * specular_term
    }

    /// GLSL: `directionToLight`.
    fn direction_to_light(&self, world_position: DVec3) -> DVec3 {
        if self.defines.light_directional {
            normalize(self.light_position)
        } else {
            normalize(self.light_position - world_position)
        }
    }

    /// GLSL: `lightingAt`.
    fn lighting_at(&self, world_position: DVec3, normal: DVec3, color: DVec3) -> DVec3 {
        let l = self.direction_to_light(world_position);
        let v = normalize(self.camera_position - world_position);
        let n = normalize(normal);
        self.ambient_lighting(color)
            + self.diffuse_lighting(n, l, color)
            + self.specular_lighting(n, l, v)
    }
}

// ---- shader.vert, shader.geom, shader.frag ----

impl Shader for Program {
    /// GLSL: shader.vert `main`.
    fn vertex(&self, input: &VertexInput) -> ClipVertex {
        let m = &self.matrices;
        // position in world space
        let world_position = m.model * input.position.extend(1.0);
        let world = world_position.truncate();
        // vertex colour (USE_VERTEX_COLOR)
        let use_vertex_color = self.defines.use_vertex_color;
        let color = if use_vertex_color {
            input.color
        } else {
            DVec3::ONE
        };
        // screen space coordinates of the vertex
        let mut out = ClipVertex::at(m.proj * m.view * world_position);
        let s = &mut out.smooth;
        match self.defines.shading {
            ShadingModel::Phong => {
                // normal in world space
                put3(s, slot::O_NORMAL, normalize(m.normal * input.normal));
                // direction to light
                put3(s, slot::O_TO_LIGHT, self.direction_to_light(world));
                // direction to camera
                put3(
                    s,
                    slot::O_TO_CAMERA,
                    normalize(self.camera_position - world),
                );
                // texture coordinates to fragment shader
                put2(s, slot::O_TEXCOORDS_PHONG, input.texcoord);
                if use_vertex_color {
                    put3(s, slot::O_COLOR, color);
                }
            }
            ShadingModel::Flat if self.defines.flat_geometry => {
                put3(s, slot::G_WORLD_POSITION, world);
                put3(s, slot::G_OBJECT_POSITION, input.position);
                put2(s, slot::G_TEXCOORDS, input.texcoord);
                if use_vertex_color {
                    put3(s, slot::G_COLOR, color);
                }
            }
            ShadingModel::Gouraud => {
                let lighting = self.lighting_at(world, m.normal * input.normal, color);
                put3(s, slot::O_LIGHTING_GOURAUD, lighting);
                put2(s, slot::O_TEXCOORDS_GOURAUD, input.texcoord);
            }
            ShadingModel::Flat => {
                let lighting = self.lighting_at(world, m.normal * input.normal, color);
                put3(&mut out.flat, slot::O_LIGHTING_FLAT, lighting);
                put2(&mut out.smooth, slot::O_TEXCOORDS_FLAT, input.texcoord);
            }
        }
        out
    }

    fn has_geometry_shader(&self) -> bool {
        self.defines.shading == ShadingModel::Flat && self.defines.flat_geometry
    }

    /// GLSL: shader.geom `main`.
    fn geometry(&self, input: &[ClipVertex; 3]) -> [ClipVertex; 3] {
        let object = |k: usize| get3(&input[k].smooth, slot::G_OBJECT_POSITION);
        let face_normal =
            self.matrices.normal * (object(1) - object(0)).cross(object(2) - object(0));
        let color = if self.defines.use_vertex_color {
            get3(&input[2].smooth, slot::G_COLOR)
        } else {
            DVec3::ONE
        };
        let world = get3(&input[2].smooth, slot::G_WORLD_POSITION);
        let lighting = self.lighting_at(world, face_normal, color);
        std::array::from_fn(|i| {
            let mut out = ClipVertex::at(input[i].position);
            put3(&mut out.flat, slot::O_LIGHTING_FLAT, lighting);
            let texcoords = get2(&input[i].smooth, slot::G_TEXCOORDS);
            put2(&mut out.smooth, slot::O_TEXCOORDS_FLAT, texcoords);
            out
        })
    }

    /// GLSL: shader.frag `main`.
    fn fragment(&self, smooth: &Varyings, flat: &FlatVaryings) -> DVec3 {
        let (lighting, texcoords) = match self.defines.shading {
            ShadingModel::Phong => {
                // normalize vectors after interpolation
                let l = normalize(get3(smooth, slot::O_TO_LIGHT));
                let v = normalize(get3(smooth, slot::O_TO_CAMERA));
                let n = normalize(get3(smooth, slot::O_NORMAL));
                // vertex colour (USE_VERTEX_COLOR)
                let color = if self.defines.use_vertex_color {
                    get3(smooth, slot::O_COLOR)
                } else {
                    DVec3::ONE
                };
                // get Blinn-Phong reflectance components
                let iamb = self.ambient_lighting(color);
                let idif = self.diffuse_lighting(n, l, color);
                let ispe = self.specular_lighting(n, l, v);
                (iamb + idif + ispe, get2(smooth, slot::O_TEXCOORDS_PHONG))
            }
            ShadingModel::Gouraud => (
                get3(smooth, slot::O_LIGHTING_GOURAUD),
                get2(smooth, slot::O_TEXCOORDS_GOURAUD),
            ),
            ShadingModel::Flat => (
                get3(flat, slot::O_LIGHTING_FLAT),
                get2(smooth, slot::O_TEXCOORDS_FLAT),
            ),
        };
        // diffuse color of the object from texture
        let diffuse_color = self.diffuse_texture.sample(texcoords);
        // combination of all components and diffuse color of the object
        diffuse_color * lighting
    }
}

/// The program of the tutorial-set variant `key` with the uniforms the GL renderer sets for
/// `object` in `frame`, rounded to f32 as it sends them.
pub(crate) fn program(key: &Key, frame: &FrameUniforms, object: &LoadedObject) -> Program {
    let p = Precision::Gl;
    let m = &object.material;
    // `pipeline::check` guarantees exactly one light.
    let l = &frame.lights[0];
    Program {
        defines: Defines {
            shading: key.shading.model(),
            reflection: key.reflection,
            flat_geometry: key.shading == Shading::Flat(FlatMethod::Geometry),
            light_directional: key.directional,
            diffuse: key.terms.diffuse(),
            specular: key.terms.specular(),
            specular_guard: key.specular_guard,
            use_vertex_color: key.colored,
        },
        matrices: matrices(frame, object, p),
        // The GL renderer sends the xyz of the position (or of the direction, w = 0).
        light_position: p.vec3(l.position.truncate()),
        camera_position: p.vec3(frame.camera_position),
        light_ambient_intensity: p.vec3(l.ambient),
        light_diffuse_intensity: p.vec3(l.diffuse),
        light_specular_intensity: p.vec3(l.specular),
        mat_ambient_reflectance: reflectance(m.ambient),
        mat_diffuse_reflectance: reflectance(m.diffuse),
        mat_specular_reflectance: reflectance(m.specular),
        mat_shininess: f64::from(m.shininess),
        diffuse_texture: diffuse_texture(object),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DMat3;

    fn program(reflection: ReflectionModel) -> Program {
        Program {
            defines: Defines {
                shading: ShadingModel::Phong,
                reflection,
                flat_geometry: false,
                light_directional: false,
                diffuse: true,
                specular: true,
                specular_guard: true,
                use_vertex_color: false,
            },
            matrices: Matrices {
                model: glam::DMat4::IDENTITY,
                view: glam::DMat4::IDENTITY,
                proj: glam::DMat4::IDENTITY,
                normal: DMat3::IDENTITY,
            },
            light_position: DVec3::new(0.0, 0.0, 10.0),
            camera_position: DVec3::new(0.0, 0.0, 10.0),
            light_ambient_intensity: DVec3::splat(0.1),
            light_diffuse_intensity: DVec3::ONE,
            light_specular_intensity: DVec3::ONE,
            mat_ambient_reflectance: DVec3::ONE,
            mat_diffuse_reflectance: DVec3::splat(0.5),
            mat_specular_reflectance: DVec3::splat(0.25),
            mat_shininess: 8.0,
            diffuse_texture: Texture::white(),
        }
    }

    #[test]
    fn head_on_light_gives_every_term_in_full() {
        for r in [ReflectionModel::Phong, ReflectionModel::BlinnPhong] {
            let p = program(r);
            let c = p.lighting_at(DVec3::ZERO, DVec3::Z * 3.0, DVec3::ONE);
            assert!((c - DVec3::splat(0.1 + 0.5 + 0.25)).abs().max_element() < 1e-15);
        }
    }

    #[test]
    fn no_specular_from_behind() {
        let p = program(ReflectionModel::BlinnPhong);
        let s = p.specular_lighting(DVec3::NEG_Z, DVec3::Z, DVec3::Z);
        assert_eq!(s, DVec3::ZERO);
        assert_eq!(
            p.diffuse_lighting(DVec3::NEG_Z, DVec3::Z, DVec3::ONE),
            DVec3::ZERO
        );
    }

    #[test]
    fn reflect_takes_the_incident_direction() {
        let n = DVec3::Y;
        let l = DVec3::new(1.0, 1.0, 0.0).normalize();
        // R = reflect(-L, N) leaves the surface mirrored about N.
        let r = reflect(-l, n);
        assert!((r - DVec3::new(-l.x, l.y, 0.0)).length() < 1e-15);
    }
}
