//! The fixed-function shader set in f64: glsl/fixed-function/lighting.glsl, then the stage
//! mains of shader.vert and shader.frag, function by function and in the same order, so
//! that this file can be read beside the GLSL. Each function names the GLSL it mirrors.
//!
//! The `#define`s of the variant (SHADING_*, USE_TEXTURE, USE_VERTEX_COLOR, USE_SPOT,
//! USE_ATTENUATION, LOCAL_VIEWER, TWO_SIDED, SEPARATE_SPECULAR, NORMALIZE, RESCALE_NORMAL,
//! ALPHA_TEST, LIGHT_COUNT) are the fields of [`Defines`] (LIGHT_COUNT is the length of
//! [`Program::lights`]); the uniforms are the fields of [`Program`], named after them, with
//! the f32 values the GL renderer sends.
//!
//! Two-sided lighting: the GLSL picks the back colours in the fragment shader by
//! `gl_FrontFacing`; the reference rasterizer's fragment stage has no facing, so this
//! program picks them per triangle before rasterization instead (its "geometry" stage,
//! [`Program::two_sided_colours`]), from the sign of the triangle's area in normalized
//! device coordinates, which is the sign OpenGL's facing test sees in window coordinates
//! (`glFrontFace(GL_CCW)`, the viewport's scale being positive). The result is the same for
//! every triangle wholly in front of the eye (all `w > 0`).

use glam::{DMat3, DMat4, DVec2, DVec3, DVec4};

use crate::pipeline::cpu::texture::Texture;
use crate::pipeline::cpu::{ClipVertex, FlatVaryings, Varyings};
use crate::pipeline::cpu::{Shader, VertexInput, get2, get3, put2, put3};
use crate::pipeline::fixed_function::{
    FixedFunctionLight, FixedFunctionMatrices, FixedFunctionModel, Key,
};
use crate::scene::NormalMode;
use crate::scene::frame::FrameUniforms;
use crate::scene::lighting::ShadingModel;
use crate::scene::load::LoadedObject;

/// The variant's `#define`s (but LIGHT_COUNT).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Defines {
    /// SHADING_FLAT, SHADING_GOURAUD or SHADING_PHONG.
    pub shading: ShadingModel,
    /// USE_TEXTURE: the texcoord attribute and `u_diffuseTexture` are used.
    pub use_texture: bool,
    /// USE_VERTEX_COLOR: `i_color` is both faces' ambient and diffuse reflectance.
    pub use_vertex_color: bool,
    /// USE_SPOT: the spot test.
    pub use_spot: bool,
    /// USE_ATTENUATION: distance attenuation.
    pub use_attenuation: bool,
    /// LOCAL_VIEWER.
    pub local_viewer: bool,
    /// TWO_SIDED.
    pub two_sided: bool,
    /// SEPARATE_SPECULAR.
    pub separate_specular: bool,
    /// NORMALIZE (`NormalMode::Normalize`), RESCALE_NORMAL (`NormalMode::Rescale`).
    pub normals: NormalMode,
    /// ALPHA_TEST: the cut-out test on the textured alpha.
    pub alpha_test: bool,
}

/// Light `i`'s uniforms: element `i` of each uniform array.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Light {
    /// `u_lightPosition[i]`: eye-space position (w = 1) or unit direction (w = 0).
    pub position: DVec4,
    /// `u_lightHalfVector[i]`.
    pub half_vector: DVec3,
    /// `u_lightAmbientIntensity[i]`.
    pub ambient_intensity: DVec3,
    /// `u_lightDiffuseIntensity[i]`.
    pub diffuse_intensity: DVec3,
    /// `u_lightSpecularIntensity[i]`.
    pub specular_intensity: DVec3,
    /// `u_lightAttenuation[i]`.
    pub attenuation: DVec3,
    /// `u_lightSpotDirection[i]`.
    pub spot_direction: DVec3,
    /// `u_lightSpotExponent[i]`.
    pub spot_exponent: f64,
    /// `u_lightSpotCutoff[i]`.
    pub spot_cutoff: f64,
    /// `u_lightSpotCosCutoff[i]`.
    pub spot_cos_cutoff: f64,
}

/// One side's material: `u_mat*` (front) or `u_backMat*` (back).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Material {
    /// `u_matEmission` / `u_backMatEmission`.
    pub emission: DVec3,
    /// `u_matAmbientReflectance` / `u_backMatAmbientReflectance`.
    pub ambient_reflectance: DVec3,
    /// `u_matDiffuseReflectance` / `u_backMatDiffuseReflectance`.
    pub diffuse_reflectance: DVec3,
    /// `u_matSpecularReflectance` / `u_backMatSpecularReflectance`.
    pub specular_reflectance: DVec3,
    /// `u_matShininess` / `u_backMatShininess`.
    pub shininess: f64,
}

/// One program of the fixed-function set with its uniforms set.
pub(crate) struct Program {
    /// The `#define`s it was built with.
    pub defines: Defines,
    /// `u_modelViewMat`.
    pub model_view: DMat4,
    /// `u_mvpMat`.
    pub mvp: DMat4,
    /// `u_normalMat`.
    pub normal: DMat3,
    /// `u_normalScale`.
    pub normal_scale: f64,
    /// The light arrays; LIGHT_COUNT is their length.
    pub lights: Vec<Light>,
    /// `u_globalAmbient`.
    pub global_ambient: DVec3,
    /// The front material.
    pub front: Material,
    /// The back material.
    pub back: Material,
    /// `u_diffuseTexture` (sampled only with USE_TEXTURE).
    pub diffuse_texture: Texture,
    /// `u_alphaCutoff` (ALPHA_TEST only).
    pub alpha_cutoff: f64,
}

/// Where each stage's `out` variables live in [`Varyings`] / [`FlatVaryings`].
///
/// The back colours travel in the slots the shading model leaves free (the flat slots under
/// Gouraud shading, the smooth ones under flat shading) from the vertex stage to the
/// two-sided selection, which moves them into the front slots of back-facing triangles.
mod slot {
    // SHADING_PHONG: vertex -> fragment.
    pub(crate) const V_EYE_POSITION: usize = 0;
    pub(crate) const V_NORMAL: usize = 3;
    // SHADING_GOURAUD (smooth) and SHADING_FLAT (flat): the front colours.
    pub(crate) const V_FRONT_PRIMARY: usize = 0;
    pub(crate) const V_FRONT_SECONDARY: usize = 3;
    // Two-sided lighting: the back colours, in the other kind of slot.
    pub(crate) const V_BACK_PRIMARY: usize = 0;
    pub(crate) const V_BACK_SECONDARY: usize = 3;
    // SHADING_PHONG with two-sided lighting: 1 for a back-facing triangle (flat).
    pub(crate) const BACK_FACING: usize = 0;
    // USE_TEXTURE: `v_texcoord`.
    pub(crate) const V_TEXCOORD: usize = 6;
    // SHADING_PHONG with USE_VERTEX_COLOR: `v_color`.
    pub(crate) const V_COLOR: usize = 8;
}

/// The program of the fixed-function variant `key` with the uniforms the GL renderer sets for
/// `object` in `frame`, rounded to f32 as it sends them.
pub(crate) fn program(key: &Key, frame: &FrameUniforms, object: &LoadedObject) -> Program {
    let f = |v: [f32; 3]| DVec3::from(v.map(f64::from));
    let m = FixedFunctionMatrices::new(frame, &frame.model(&object.model));
    let model = FixedFunctionModel::new(&frame.lighting);
    let material = object.material.front();
    let side = |s: &crate::scene::FaceMaterial| Material {
        emission: f(s.emission),
        ambient_reflectance: f(s.ambient),
        diffuse_reflectance: f(s.diffuse),
        specular_reflectance: f(s.specular),
        shininess: f64::from(s.shininess),
    };
    Program {
        defines: Defines {
            shading: key.shading,
            use_texture: key.textured,
            use_vertex_color: key.colored,
            use_spot: key.spot,
            use_attenuation: key.attenuation,
            local_viewer: key.local_viewer,
            two_sided: key.two_sided,
            separate_specular: key.separate_specular,
            normals: key.normals,
            alpha_test: key.cutout,
        },
        model_view: DMat4::from_cols_array(&m.modelview.map(f64::from)),
        mvp: DMat4::from_cols_array(&m.mvp.map(f64::from)),
        normal: DMat3::from_cols_array(&m.normal.map(f64::from)),
        normal_scale: f64::from(m.normal_scale),
        lights: FixedFunctionLight::all(frame)
            .iter()
            .take(key.lights.get())
            .map(|l| Light {
                position: DVec4::from(l.position.map(f64::from)),
                half_vector: f(l.half_vector),
                ambient_intensity: f(l.ambient),
                diffuse_intensity: f(l.diffuse),
                specular_intensity: f(l.specular),
                attenuation: f(l.attenuation),
                spot_direction: f(l.spot_direction),
                spot_exponent: f64::from(l.spot_exponent),
                spot_cutoff: f64::from(l.spot_cutoff),
                spot_cos_cutoff: f64::from(l.spot_cos_cutoff),
            })
            .collect(),
        global_ambient: f(model.global_ambient),
        front: side(&material),
        back: side(&object.material.back),
        diffuse_texture: crate::pipeline::cpu::diffuse_texture(object),
        alpha_cutoff: f64::from(object.alpha_cutoff.unwrap_or(0.0)),
    }
}

/// The lit colours of one vertex: `(frontPrimary.rgb, frontSecondary, backPrimary.rgb,
/// backSecondary)` (the alphas are 1).
type Colours = (DVec3, DVec3, DVec3, DVec3);

// ---- lighting.glsl ----

/// GLSL: `normalizeRsq`.
fn normalize_rsq(v: DVec3) -> DVec3 {
    v * (1.0 / v.dot(v).sqrt())
}

/// GLSL `clamp(v, 0.0, 1.0)` per component.
fn saturate(v: DVec3) -> DVec3 {
    v.clamp(DVec3::ZERO, DVec3::ONE)
}

impl Program {
    /// GLSL: `eyeNormal`.
    fn eye_normal(&self, normal: DVec3) -> DVec3 {
        let n = self.normal * normal;
        match self.defines.normals {
            NormalMode::Normalize => normalize_rsq(n),
            NormalMode::Rescale => n * self.normal_scale,
            NormalMode::None => n,
        }
    }
}

/// GLSL: `lit`.
fn lit(n_dot_l: f64, n_dot_h: f64, shininess: f64) -> DVec3 {
    let mut specular = 0.0;
    if n_dot_l > 0.0 {
        specular = if shininess == 0.0 {
            1.0
        } else {
            n_dot_h.max(0.0).powf(shininess.clamp(-128.0, 128.0))
        };
    }
    DVec3::new(1.0, n_dot_l.max(0.0), specular)
}

impl Program {
    /// GLSL: `attenuation`.
    fn attenuation(&self, i: usize, vp: DVec3, inv_distance: f64) -> f64 {
        let l = &self.lights[i];
        let mut att = 1.0;
        if self.defines.use_spot && l.spot_cutoff != 180.0 {
            let spot = (-vp).dot(l.spot_direction);
            att = if l.spot_cos_cutoff < spot {
                spot.powf(l.spot_exponent)
            } else {
                0.0
            };
        }
        if self.defines.use_attenuation
            && l.position.w != 0.0
            && l.attenuation != DVec3::new(1.0, 0.0, 0.0)
        {
            let d = 1.0 / inv_distance;
            att *= 1.0 / DVec3::new(1.0, d, d * d).dot(l.attenuation);
        }
        att
    }

    /// GLSL: `lightSide`; adds to `(primary, secondary)`.
    fn light_side(
        &self,
        i: usize,
        n_dot_l: f64,
        n_dot_h: f64,
        att: f64,
        material: &Material,
        colours: &mut (DVec3, DVec3),
    ) {
        let light = &self.lights[i];
        let l = lit(n_dot_l, n_dot_h, material.shininess) * att;
        colours.0 += l.x * (light.ambient_intensity * material.ambient_reflectance);
        colours.0 += l.y * (light.diffuse_intensity * material.diffuse_reflectance);
        let s = l.z * (light.specular_intensity * material.specular_reflectance);
        if self.defines.separate_specular {
            colours.1 += s;
        } else {
            colours.0 += s;
        }
    }

    /// GLSL: `lightVertex`.
    fn light_vertex(&self, eye_position: DVec3, n: DVec3, color: DVec3) -> Colours {
        let with_color = |m: &Material| Material {
            ambient_reflectance: color,
            diffuse_reflectance: color,
            ..*m
        };
        let (f, b) = if self.defines.use_vertex_color {
            (&with_color(&self.front), &with_color(&self.back))
        } else {
            (&self.front, &self.back)
        };
        let mut front = (
            f.emission + self.global_ambient * f.ambient_reflectance,
            DVec3::ZERO,
        );
        let mut back = (DVec3::ZERO, DVec3::ZERO);
        if self.defines.two_sided {
            back.0 = b.emission + self.global_ambient * b.ambient_reflectance;
        }
        // Read under LOCAL_VIEWER only.
        let eye_hat = normalize_rsq(eye_position);
        for i in 0..self.lights.len() {
            let p = self.lights[i].position;
            let mut vp = p.truncate();
            let mut inv_distance = 0.0;
            if p.w != 0.0 {
                vp = p.truncate() - eye_position;
                inv_distance = 1.0 / vp.dot(vp).sqrt();
                vp *= inv_distance;
            }
            let att = self.attenuation(i, vp, inv_distance);
            let h = if self.defines.local_viewer {
                normalize_rsq(vp - eye_hat)
            } else if p.w == 0.0 {
                self.lights[i].half_vector
            } else {
                normalize_rsq(vp + DVec3::Z)
            };
            let n_dot_l = n.dot(vp);
            let n_dot_h = n.dot(h);
            self.light_side(i, n_dot_l, n_dot_h, att, f, &mut front);
            if self.defines.two_sided {
                self.light_side(i, -n_dot_l, -n_dot_h, att, b, &mut back);
            }
        }
        (
            saturate(front.0),
            saturate(front.1),
            saturate(back.0),
            saturate(back.1),
        )
    }

    /// Under two-sided lighting, for a back-facing triangle: the back colours in place of
    /// the front ones (the reference's form of shader.frag's `gl_FrontFacing` choice).
    fn two_sided_colours(&self, input: &[ClipVertex; 3]) -> [ClipVertex; 3] {
        let ndc = |k: usize| {
            let p = input[k].position;
            DVec2::new(p.x / p.w, p.y / p.w)
        };
        let (a, b, c) = (ndc(0), ndc(1), ndc(2));
        let area = (b - a).perp_dot(c - a);
        // Zero area (never rasterized) and NaN count as back-facing.
        let back_facing = area.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater);
        let mut out = *input;
        for v in &mut out {
            match self.defines.shading {
                ShadingModel::Phong => v.flat[slot::BACK_FACING] = f64::from(back_facing),
                ShadingModel::Gouraud if back_facing => {
                    put3(
                        &mut v.smooth,
                        slot::V_FRONT_PRIMARY,
                        get3(&v.flat, slot::V_BACK_PRIMARY),
                    );
                    let s = get3(&v.flat, slot::V_BACK_SECONDARY);
                    put3(&mut v.smooth, slot::V_FRONT_SECONDARY, s);
                }
                ShadingModel::Flat if back_facing => {
                    put3(
                        &mut v.flat,
                        slot::V_FRONT_PRIMARY,
                        get3(&v.smooth, slot::V_BACK_PRIMARY),
                    );
                    let s = get3(&v.smooth, slot::V_BACK_SECONDARY);
                    put3(&mut v.flat, slot::V_FRONT_SECONDARY, s);
                }
                _ => {}
            }
        }
        out
    }
}

// ---- shader.vert, shader.frag ----

impl Shader for Program {
    /// GLSL: shader.vert `main`.
    fn vertex(&self, input: &VertexInput) -> ClipVertex {
        let position = input.position.extend(1.0);
        let eye_position = (self.model_view * position).truncate();
        let normal = self.eye_normal(input.normal);
        let color = if self.defines.use_vertex_color {
            input.color
        } else {
            DVec3::ONE
        };
        let mut out = ClipVertex::at(self.mvp * position);
        match self.defines.shading {
            ShadingModel::Phong => {
                put3(&mut out.smooth, slot::V_EYE_POSITION, eye_position);
                put3(&mut out.smooth, slot::V_NORMAL, normal);
                if self.defines.use_vertex_color {
                    put3(&mut out.smooth, slot::V_COLOR, color);
                }
            }
            shading => {
                let (front0, front1, back0, back1) = self.light_vertex(eye_position, normal, color);
                let (front, back) = if shading == ShadingModel::Flat {
                    (&mut out.flat[..], &mut out.smooth[..])
                } else {
                    (&mut out.smooth[..], &mut out.flat[..])
                };
                put3(front, slot::V_FRONT_PRIMARY, front0);
                put3(front, slot::V_FRONT_SECONDARY, front1);
                if self.defines.two_sided {
                    put3(back, slot::V_BACK_PRIMARY, back0);
                    put3(back, slot::V_BACK_SECONDARY, back1);
                }
            }
        }
        if self.defines.use_texture {
            put2(&mut out.smooth, slot::V_TEXCOORD, input.texcoord);
        }
        out
    }

    fn has_geometry_shader(&self) -> bool {
        self.defines.two_sided
    }

    fn geometry(&self, input: &[ClipVertex; 3]) -> [ClipVertex; 3] {
        self.two_sided_colours(input)
    }

    fn may_discard(&self) -> bool {
        self.defines.alpha_test
    }

    /// GLSL: shader.frag `main`'s `discard` under ALPHA_TEST: the alpha of `primary *
    /// texture(...)`, the primary colour's alpha being 1 (`vec4(..., 1.0)`).
    fn kept(&self, smooth: &Varyings, _flat: &FlatVaryings) -> bool {
        let alpha = if self.defines.use_texture {
            self.diffuse_texture
                .sample_alpha(get2(smooth, slot::V_TEXCOORD))
        } else {
            1.0
        };
        !(self.defines.alpha_test && alpha < self.alpha_cutoff)
    }

    /// GLSL: shader.frag `main`, reading the varyings.
    fn fragment(&self, smooth: &Varyings, flat: &FlatVaryings) -> DVec3 {
        let (primary, secondary) = match self.defines.shading {
            ShadingModel::Phong => {
                let eye_position = get3(smooth, slot::V_EYE_POSITION);
                let normal = normalize_rsq(get3(smooth, slot::V_NORMAL));
                let color = if self.defines.use_vertex_color {
                    get3(smooth, slot::V_COLOR)
                } else {
                    DVec3::ONE
                };
                let (front0, front1, back0, back1) = self.light_vertex(eye_position, normal, color);
                let back = self.defines.two_sided && flat[slot::BACK_FACING] != 0.0;
                if back {
                    (back0, back1)
                } else {
                    (front0, front1)
                }
            }
            ShadingModel::Gouraud => (
                get3(smooth, slot::V_FRONT_PRIMARY),
                get3(smooth, slot::V_FRONT_SECONDARY),
            ),
            ShadingModel::Flat => (
                get3(flat, slot::V_FRONT_PRIMARY),
                get3(flat, slot::V_FRONT_SECONDARY),
            ),
        };
        let color = if self.defines.use_texture {
            primary * self.diffuse_texture.sample(get2(smooth, slot::V_TEXCOORD))
        } else {
            primary
        };
        if self.defines.separate_specular {
            color + secondary
        } else {
            color
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lit_follows_mesa() {
        // Specular only where N . L > 0, strictly; shininess 0 gives 1 there.
        assert_eq!(lit(0.0, 1.0, 8.0), DVec3::new(1.0, 0.0, 0.0));
        assert_eq!(lit(-0.5, 1.0, 0.0), DVec3::new(1.0, 0.0, 0.0));
        assert_eq!(lit(0.5, -0.2, 0.0), DVec3::new(1.0, 0.5, 1.0));
        assert_eq!(lit(0.5, 0.5, 2.0), DVec3::new(1.0, 0.5, 0.25));
        assert_eq!(lit(0.5, -0.5, 2.0), DVec3::new(1.0, 0.5, 0.0));
    }
}
