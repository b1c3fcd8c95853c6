//! The corrected shader set in f64: glsl/corrected/lighting.glsl, then the stage mains of
//! shader.vert, shader.geom and shader.frag, function by function and in the same order,
//! so that this file can be read beside the GLSL. Each function names the GLSL it mirrors.
//!
//! The `#define`s of the variant (SHADING_*, REFLECTION_*, FLAT_GEOMETRY, USE_TEXTURE,
//! USE_VERTEX_COLOR, UNLIT, TWO_SIDED, ALPHA_TEST, LIGHT_FALLOFF, LIGHT_COUNT) are the fields of
//! [`Defines`] (LIGHT_COUNT is the length of [`Program::lights`]); the uniforms are the
//! fields of [`Program`], named after them.

use glam::{DVec2, DVec3, DVec4};

use crate::pipeline::Shading;
use crate::pipeline::corrected::{Falloff, Key};
use crate::pipeline::cpu::texture::Texture;
use crate::pipeline::cpu::{ClipVertex, FlatVaryings, Varyings};
use crate::pipeline::cpu::{
    Matrices, Precision, Shader, VertexInput, diffuse_texture, get2, get3, matrices, put2, put3,
    reflectance,
};
use crate::scene::frame::FrameUniforms;
use crate::scene::lighting::FlatMethod;
use crate::scene::lighting::{ReflectionModel, ShadingModel};
use crate::scene::load::LoadedObject;

/// The variant's `#define`s (but LIGHT_COUNT).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Defines {
    /// SHADING_FLAT, SHADING_GOURAUD or SHADING_PHONG.
    pub shading: ShadingModel,
    /// REFLECTION_PHONG or REFLECTION_BLINN_PHONG.
    pub reflection: ReflectionModel,
    /// FLAT_GEOMETRY: flat shading through the geometry shader.
    pub flat_geometry: bool,
    /// USE_TEXTURE: the texcoord attribute and `u_diffuseTexture` are used.
    pub use_texture: bool,
    /// USE_VERTEX_COLOR: `i_color` is the ambient and diffuse reflectance.
    pub use_vertex_color: bool,
    /// UNLIT: a point cloud without normals, its colour the diffuse reflectance.
    pub unlit: bool,
    /// TWO_SIDED: the normal turned toward the viewer (an open surface, a cut-out).
    pub two_sided: bool,
    /// ALPHA_TEST: the cut-out test.
    pub alpha_test: bool,
    /// LIGHT_FALLOFF: the lights' spot cones and distance attenuation.
    pub light_falloff: bool,
}

/// Light `i`'s uniforms: element `i` of each uniform array.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Light {
    /// `u_lightPosition[i]`: position (w = 1) or direction to the light (w = 0).
    pub position: DVec4,
    /// `u_lightAmbientIntensity[i]`.
    pub ambient_intensity: DVec3,
    /// `u_lightDiffuseIntensity[i]`.
    pub diffuse_intensity: DVec3,
    /// `u_lightSpecularIntensity[i]`.
    pub specular_intensity: DVec3,
    /// `u_lightAttenuation[i]`, `u_lightSpotDirection[i]`, `u_lightSpotExponent[i]`,
    /// `u_lightSpotCutoff[i]`, `u_lightSpotCosCutoff[i]` (LIGHT_FALLOFF only).
    pub falloff: Falloff,
}

/// One program of the corrected set with its uniforms set.
pub(crate) struct Program {
    /// The `#define`s it was built with.
    pub defines: Defines,
    /// `u_modelMat`, `u_viewMat`, `u_projMat`, `u_normalMat`.
    pub matrices: Matrices,
    /// The light arrays; LIGHT_COUNT is their length.
    pub lights: Vec<Light>,
    /// `u_cameraPosition`.
    pub camera_position: DVec3,
    /// `u_matAmbientReflectance`.
    pub mat_ambient_reflectance: DVec3,
    /// `u_matDiffuseReflectance`.
    pub mat_diffuse_reflectance: DVec3,
    /// `u_matSpecularReflectance`.
    pub mat_specular_reflectance: DVec3,
    /// `u_matShininess`.
    pub mat_shininess: f64,
    /// `u_diffuseTexture` (sampled only with USE_TEXTURE).
    pub diffuse_texture: Texture,
    /// `u_alphaCutoff` (ALPHA_TEST only).
    pub alpha_cutoff: f64,
    /// `u_matEmission`.
    pub mat_emission: DVec3,
}

/// Where each stage's `out` variables live in [`Varyings`] / [`FlatVaryings`].
mod slot {
    // SHADING_PHONG: vertex -> fragment.
    pub(crate) const V_WORLD_POSITION: usize = 0;
    pub(crate) const V_NORMAL: usize = 3;
    // SHADING_GOURAUD: vertex -> fragment; SHADING_FLAT: the same in the flat varyings.
    pub(crate) const V_AMBIENT_DIFFUSE: usize = 0;
    pub(crate) const V_SPECULAR: usize = 3;
    // USE_TEXTURE: `v_texcoord` after the others (flat shading has no smooth others).
    pub(crate) const V_TEXCOORD: usize = 6;
    pub(crate) const V_TEXCOORD_FLAT: usize = 0;
    // FLAT_GEOMETRY: vertex -> geometry.
    pub(crate) const G_WORLD_POSITION: usize = 0;
    pub(crate) const G_OBJECT_POSITION: usize = 3;
    pub(crate) const G_TEXCOORD: usize = 6;
    // USE_VERTEX_COLOR: `v_color` (SHADING_PHONG), `g_color` (FLAT_GEOMETRY).
    pub(crate) const V_COLOR: usize = 8;
    pub(crate) const G_COLOR: usize = 8;
    // SHADING_PHONG with TWO_SIDED: the triangle's plane normal (`faceNormal`, from
    // dFdx and dFdy), in the flat varyings, which Phong shading does not otherwise use.
    pub(crate) const F_FACE_NORMAL: usize = 0;
}

/// GLSL `reflect(I, N)`: `I - 2 dot(N, I) N`.
fn reflect(i: DVec3, n: DVec3) -> DVec3 {
    i - 2.0 * n.dot(i) * n
}

// ---- lighting.glsl ----

/// GLSL: `safeNormalize`.
// `!(m > 0.0)` as in the GLSL: true for NaN too.
#[allow(clippy::neg_cmp_op_on_partial_ord)]
fn safe_normalize(v: DVec3) -> DVec3 {
    let m = v.x.abs().max(v.y.abs()).max(v.z.abs());
    if !(m > 0.0) || m.is_infinite() {
        return DVec3::ZERO;
    }
    let v = v / m;
    v * (1.0 / v.dot(v).sqrt())
}

/// GLSL: `specularPower`.
fn specular_power(x: f64, shininess: f64) -> f64 {
    if shininess == 0.0 {
        1.0
    } else {
        x.powf(shininess)
    }
}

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
    fn ambient_lighting(&self, i: usize, color: DVec3) -> DVec3 {
        self.ambient_reflectance(color) * self.lights[i].ambient_intensity
    }

    /// GLSL: `diffuseLighting`.
    fn diffuse_lighting(&self, i: usize, n: DVec3, l: DVec3, color: DVec3) -> DVec3 {
        let diffuse_term = n.dot(l).clamp(0.0, 1.0);
        self.diffuse_reflectance(color) * self.lights[i].diffuse_intensity * diffuse_term
    }

    /// GLSL: `specularLighting`.
    // `!(dot(N, L) > 0.0)` as in the GLSL: true for NaN too.
    #[allow(clippy::neg_cmp_op_on_partial_ord)]
    fn specular_lighting(&self, i: usize, n: DVec3, l: DVec3, v: DVec3) -> DVec3 {
        if !(n.dot(l) > 0.0) {
            return DVec3::ZERO;
        }
        let specular_term = match self.defines.reflection {
            ReflectionModel::BlinnPhong => {
                let h = safe_normalize(l + v);
                specular_power(n.dot(h).clamp(0.0, 1.0), self.mat_shininess)
            }
            ReflectionModel::Phong => {
                let r = reflect(-l, n);
                specular_power(v.dot(r).clamp(0.0, 1.0), self.mat_shininess)
            }
        };
        self.mat_specular_reflectance * self.lights[i].specular_intensity * specular_term
    }

    /// GLSL: `directionToLight`.
    fn direction_to_light(&self, i: usize, world_position: DVec3) -> DVec3 {
        let p = self.lights[i].position;
        safe_normalize(if p.w == 0.0 {
            p.truncate()
        } else {
            p.truncate() - world_position
        })
    }

    /// GLSL: `falloff`.
    fn falloff(&self, i: usize, world_position: DVec3, l: DVec3) -> f64 {
        let light = &self.lights[i];
        let f3 = |v: [f32; 3]| DVec3::from(v.map(f64::from));
        let c = &light.falloff;
        let mut f = 1.0;
        if c.spot_cutoff != 180.0 {
            let spot = (-l).dot(f3(c.spot_direction));
            f = if f64::from(c.spot_cos_cutoff) < spot {
                spot.powf(f64::from(c.spot_exponent))
            } else {
                0.0
            };
        }
        let p = light.position;
        if p.w != 0.0 {
            let d = (p.truncate() - world_position).length();
            f /= DVec3::new(1.0, d, d * d).dot(f3(c.attenuation));
        }
        f
    }

    /// GLSL: `lightingAt`; returns `(ambientDiffuse, specular)`. `face_normal` is the
    /// triangle plane's normal either way round, or zero where the stage does not know it.
    fn lighting_at(
        &self,
        world_position: DVec3,
        normal: DVec3,
        face_normal: DVec3,
        color: DVec3,
    ) -> (DVec3, DVec3) {
        if self.defines.unlit {
            // C7: no normal to light with.
            return (self.diffuse_reflectance(color), DVec3::ZERO);
        }
        let mut n = safe_normalize(normal);
        let v = safe_normalize(self.camera_position - world_position);
        // C8: an open surface is lit on the side of its triangle the camera sees.
        if self.defines.two_sided {
            let mut g = if face_normal == DVec3::ZERO {
                n
            } else {
                face_normal
            };
            if g.dot(v) < 0.0 {
                g = -g;
            }
            if n.dot(g) < 0.0 {
                n = -n;
            }
        }
        let mut ambient_diffuse = DVec3::ZERO;
        let mut specular = DVec3::ZERO;
        for i in 0..self.lights.len() {
            let l = self.direction_to_light(i, world_position);
            let f = if self.defines.light_falloff {
                self.falloff(i, world_position, l)
            } else {
                1.0
            };
            ambient_diffuse +=
                f * (self.ambient_lighting(i, color) + self.diffuse_lighting(i, n, l, color));
            specular += f * self.specular_lighting(i, n, l, v);
        }
        (ambient_diffuse, specular)
    }
}

// ---- shader.vert, shader.geom, shader.frag ----

impl Shader for Program {
    /// GLSL: shader.vert `main`.
    fn vertex(&self, input: &VertexInput) -> ClipVertex {
        let m = &self.matrices;
        let world_position = m.model * input.position.extend(1.0);
        let world = world_position.truncate();
        let normal = safe_normalize(m.normal * input.normal);
        let color = if self.defines.use_vertex_color {
            input.color
        } else {
            DVec3::ONE
        };
        let mut out = ClipVertex::at(m.proj * m.view * world_position);
        let flat_geometry = self.defines.flat_geometry;
        let use_vertex_color = self.defines.use_vertex_color;
        match self.defines.shading {
            ShadingModel::Phong => {
                put3(&mut out.smooth, slot::V_WORLD_POSITION, world);
                put3(&mut out.smooth, slot::V_NORMAL, normal);
                if use_vertex_color {
                    put3(&mut out.smooth, slot::V_COLOR, color);
                }
            }
            ShadingModel::Flat if flat_geometry => {
                put3(&mut out.smooth, slot::G_WORLD_POSITION, world);
                put3(&mut out.smooth, slot::G_OBJECT_POSITION, input.position);
                if use_vertex_color {
                    put3(&mut out.smooth, slot::G_COLOR, color);
                }
            }
            ShadingModel::Gouraud => {
                let (ambient_diffuse, specular) =
                    self.lighting_at(world, normal, DVec3::ZERO, color);
                put3(&mut out.smooth, slot::V_AMBIENT_DIFFUSE, ambient_diffuse);
                put3(&mut out.smooth, slot::V_SPECULAR, specular);
            }
            ShadingModel::Flat => {
                let (ambient_diffuse, specular) =
                    self.lighting_at(world, normal, DVec3::ZERO, color);
                put3(&mut out.flat, slot::V_AMBIENT_DIFFUSE, ambient_diffuse);
                put3(&mut out.flat, slot::V_SPECULAR, specular);
            }
        }
        if self.defines.use_texture {
            let at = match self.defines.shading {
                ShadingModel::Flat if flat_geometry => slot::G_TEXCOORD,
                ShadingModel::Flat => slot::V_TEXCOORD_FLAT,
                _ => slot::V_TEXCOORD,
            };
            put2(&mut out.smooth, at, input.texcoord);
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
        let world = get3(&input[2].smooth, slot::G_WORLD_POSITION);
        let color = if self.defines.use_vertex_color {
            get3(&input[2].smooth, slot::G_COLOR)
        } else {
            DVec3::ONE
        };
        let (ambient_diffuse, specular) = self.lighting_at(world, face_normal, face_normal, color);
        std::array::from_fn(|i| {
            let mut out = ClipVertex::at(input[i].position);
            put3(&mut out.flat, slot::V_AMBIENT_DIFFUSE, ambient_diffuse);
            put3(&mut out.flat, slot::V_SPECULAR, specular);
            if self.defines.use_texture {
                let texcoord = get2(&input[i].smooth, slot::G_TEXCOORD);
                put2(&mut out.smooth, slot::V_TEXCOORD_FLAT, texcoord);
            }
            out
        })
    }

    /// GLSL: shader.frag's `faceNormal` under SHADING_PHONG and TWO_SIDED, the cross
    /// product of the world position's screen derivatives: the triangle's plane normal
    /// (either way round; its sign does not matter to `lightingAt`).
    fn derivatives(&self, triangle: &mut [ClipVertex; 3]) {
        if self.defines.shading != ShadingModel::Phong || !self.defines.two_sided {
            return;
        }
        let p = |k: usize| get3(&triangle[k].smooth, slot::V_WORLD_POSITION);
        let n = (p(1) - p(0)).cross(p(2) - p(0));
        for v in triangle.iter_mut() {
            put3(&mut v.flat, slot::F_FACE_NORMAL, n);
        }
    }

    fn may_discard(&self) -> bool {
        self.defines.alpha_test
    }

    /// GLSL: shader.frag `main`'s `discard` under ALPHA_TEST.
    fn kept(&self, smooth: &Varyings, _flat: &FlatVaryings) -> bool {
        self.kept_at(get2(smooth, self.texcoord_slot()))
    }

    /// GLSL: shader.frag `main`, reading the varyings.
    fn fragment(&self, smooth: &Varyings, flat: &FlatVaryings) -> DVec3 {
        let input = match self.defines.shading {
            ShadingModel::Phong => FragmentInput::Phong {
                world_position: get3(smooth, slot::V_WORLD_POSITION),
                normal: get3(smooth, slot::V_NORMAL),
                face_normal: get3(flat, slot::F_FACE_NORMAL),
                color: if self.defines.use_vertex_color {
                    get3(smooth, slot::V_COLOR)
                } else {
                    DVec3::ONE
                },
            },
            ShadingModel::Gouraud => FragmentInput::Lit {
                ambient_diffuse: get3(smooth, slot::V_AMBIENT_DIFFUSE),
                specular: get3(smooth, slot::V_SPECULAR),
            },
            ShadingModel::Flat => FragmentInput::Lit {
                ambient_diffuse: get3(flat, slot::V_AMBIENT_DIFFUSE),
                specular: get3(flat, slot::V_SPECULAR),
            },
        };
        self.fragment_main(input, get2(smooth, self.texcoord_slot()))
    }
}

/// shader.frag's inputs but `v_texcoord`: by `#if defined(SHADING_PHONG)`.
#[derive(Clone, Copy, Debug)]
pub(crate) enum FragmentInput {
    /// SHADING_PHONG: `v_worldPosition`, `v_normal`, `v_color`, and `faceNormal`.
    Phong {
        /// `v_worldPosition`.
        world_position: DVec3,
        /// `v_normal`.
        normal: DVec3,
        /// `faceNormal`: the triangle's plane normal under TWO_SIDED, else zero.
        face_normal: DVec3,
        /// `v_color` with USE_VERTEX_COLOR; white (unread) without.
        color: DVec3,
    },
    /// Gouraud and flat shading: `v_ambientDiffuse`, `v_specular`.
    Lit {
        /// `v_ambientDiffuse`.
        ambient_diffuse: DVec3,
        /// `v_specular`.
        specular: DVec3,
    },
}

impl Program {
    /// Where `v_texcoord` is among the fragment stage's varyings.
    fn texcoord_slot(&self) -> usize {
        match self.defines.shading {
            ShadingModel::Flat => slot::V_TEXCOORD_FLAT,
            ShadingModel::Gouraud | ShadingModel::Phong => slot::V_TEXCOORD,
        }
    }

    /// GLSL: shader.frag `main`'s `if (texel.a < u_alphaCutoff) discard;` (ALPHA_TEST),
    /// false where it discards. A NaN alpha is kept, as the comparison is false.
    pub(crate) fn kept_at(&self, v_texcoord: DVec2) -> bool {
        let use_texture = self.defines.use_texture;
        let alpha = if use_texture {
            self.diffuse_texture.sample_alpha(v_texcoord)
        } else {
            1.0
        };
        !(self.defines.alpha_test && alpha < self.alpha_cutoff)
    }

    /// GLSL: shader.frag `main`, on its inputs (for a fragment [`Program::kept_at`] keeps).
    pub(crate) fn fragment_main(&self, input: FragmentInput, v_texcoord: DVec2) -> DVec3 {
        let (ambient_diffuse, specular) = match input {
            FragmentInput::Phong {
                world_position,
                normal,
                face_normal,
                color,
            } => self.lighting_at(world_position, normal, face_normal, color),
            FragmentInput::Lit {
                ambient_diffuse,
                specular,
            } => (ambient_diffuse, specular),
        };
        let diffuse_color = if self.defines.use_texture {
            self.diffuse_texture.sample(v_texcoord)
        } else {
            DVec3::ONE
        };
        diffuse_color * ambient_diffuse + specular + self.mat_emission
    }
}

/// The program of the corrected-set variant `key` with the uniforms the GL renderer sets for
/// `object` in `frame`, at precision `p`.
pub(crate) fn program(
    key: &Key,
    frame: &FrameUniforms,
    object: &LoadedObject,
    p: Precision,
) -> Program {
    let m = &object.material;
    Program {
        defines: Defines {
            shading: key.shading.model(),
            reflection: key.reflection,
            flat_geometry: key.shading == Shading::Flat(FlatMethod::Geometry),
            use_texture: key.textured,
            use_vertex_color: key.colored,
            unlit: key.unlit,
            two_sided: key.two_sided,
            alpha_test: key.cutout,
            light_falloff: key.falloff,
        },
        matrices: matrices(frame, object, p),
        lights: frame
            .lights
            .iter()
            .take(key.lights.get())
            .map(|l| Light {
                position: p.vec4(l.position),
                ambient_intensity: p.vec3(l.ambient),
                diffuse_intensity: p.vec3(l.diffuse),
                specular_intensity: p.vec3(l.specular),
                falloff: Falloff::of(l),
            })
            .collect(),
        camera_position: p.vec3(frame.camera_position),
        mat_ambient_reflectance: reflectance(m.ambient),
        mat_diffuse_reflectance: reflectance(m.diffuse),
        mat_specular_reflectance: reflectance(m.specular),
        mat_shininess: f64::from(m.shininess),
        diffuse_texture: diffuse_texture(object),
        alpha_cutoff: f64::from(object.alpha_cutoff.unwrap_or(0.0)),
        mat_emission: reflectance(m.emission),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn safe_normalize_keeps_direction_of_tiny_and_huge_vectors_and_zero() {
        assert_eq!(safe_normalize(DVec3::ZERO), DVec3::ZERO);
        assert_eq!(
            safe_normalize(DVec3::new(f64::INFINITY, 0.0, 0.0)),
            DVec3::ZERO
        );
        for s in [1e-310, 1.0, 1e300] {
            let n = safe_normalize(DVec3::new(3.0, 0.0, 4.0) * s);
            assert!((n - DVec3::new(0.6, 0.0, 0.8)).length() < 1e-15, "{s}: {n}");
        }
    }

    #[test]
    fn specular_power_of_zero_shininess_is_one() {
        assert_eq!(specular_power(0.0, 0.0), 1.0);
        assert_eq!(specular_power(0.0, 2.0), 0.0);
        assert_eq!(specular_power(0.5, 2.0), 0.25);
    }
}
