//! What the shader sets' CPU programs share: the [`Shader`] interface the reference
//! backend's rasterizer calls stage by stage, vertex inputs and varyings, uniform rounding,
//! and `texture.rs`, which samples as `GL_LINEAR` / `GL_REPEAT` does. Each set's own twin of
//! its GLSL (same function names, same order) is that set's `cpu.rs`
//! (`pipeline/tutorial/cpu.rs`, `corrected/cpu.rs`, `fixed_function/cpu.rs`). The reference backend and the analytic
//! backend ([`ExactShader`]) both take their programs from here.

use glam::{DMat3, DMat4, DVec2, DVec3, DVec4};

use crate::pipeline::corrected::Key as CorrectedKey;
use crate::pipeline::{LightCount, Shading, Variant};
use crate::pipeline::{corrected, fixed_function, tutorial};
use crate::scene::frame::{FrameUniforms, mat3_f32, mat4_f32, normal_matrix, vec3_f32};
use crate::scene::lighting::ReflectionModel;
use crate::scene::load::LoadedObject;
use crate::scene::mesh::Mesh;

pub(crate) mod texture;

use texture::Texture;

/// Smooth (interpolated) varyings of one vertex: each shader set packs its `out` variables
/// into these slots (see the `slot` constants of tutorial.rs and corrected.rs).
pub(crate) const VARYINGS: usize = 14;
/// The smooth varyings of a vertex.
pub(crate) type Varyings = [f64; VARYINGS];
/// `flat` varyings: taken from the provoking vertex, never interpolated.
pub(crate) const FLAT_VARYINGS: usize = 6;
/// The flat varyings of a vertex (or of a whole triangle, from its provoking vertex).
pub(crate) type FlatVaryings = [f64; FLAT_VARYINGS];

/// A vertex after the vertex (or geometry) stage: `gl_Position` and the varyings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct ClipVertex {
    /// `gl_Position`, clip coordinates.
    pub position: DVec4,
    /// The smooth varyings.
    pub smooth: Varyings,
    /// The `flat` varyings (only the provoking vertex's are used).
    pub flat: FlatVaryings,
}

impl ClipVertex {
    /// A vertex at `position` with every varying zero.
    pub(crate) fn at(position: DVec4) -> Self {
        ClipVertex {
            position,
            smooth: [0.0; VARYINGS],
            flat: [0.0; FLAT_VARYINGS],
        }
    }

    /// `self + t (other - self)` for the position and the smooth varyings: clipping
    /// interpolates linearly in clip space (GL 3.3 section 2.20, "Primitive Clipping").
    /// The flat varyings are the triangle's and stay as they are.
    pub(crate) fn lerp(&self, other: &ClipVertex, t: f64) -> ClipVertex {
        let mut smooth = self.smooth;
        for (s, o) in smooth.iter_mut().zip(&other.smooth) {
            *s += t * (o - *s);
        }
        ClipVertex {
            position: self.position + t * (other.position - self.position),
            smooth,
            flat: self.flat,
        }
    }
}

/// A colour channel as an 8-bit unsigned normalized framebuffer stores it (GL 3.3 section
/// 2.1.6 with the clamp of section 4.1.7 for fixed-point buffers):
/// `round(clamp(c, 0, 1) * 255)`. NaN, which GL leaves undefined, gives 0. Takes f32 (a
/// clear colour) or f64 (a linear image channel of the reference backend).
pub(crate) fn to_unorm8(c: impl Into<f64>) -> u8 {
    let c: f64 = c.into();
    if c.is_nan() {
        0
    } else {
        (c.clamp(0.0, 1.0) * 255.0).round() as u8
    }
}

/// One program's stages, as the rasterizer calls them.
pub(crate) trait Shader: Send + Sync {
    /// The vertex shader's `main` for one vertex.
    fn vertex(&self, input: &VertexInput) -> ClipVertex;
    /// Whether the program has a geometry stage.
    fn has_geometry_shader(&self) -> bool;
    /// The geometry shader's `main` for one triangle (it emits the same triangle).
    fn geometry(&self, input: &[ClipVertex; 3]) -> [ClipVertex; 3];
    /// What the fragment stage takes from screen derivatives (`dFdx`, `dFdy`) of one
    /// triangle's varyings, exact for the triangle's plane, written into its provoking
    /// vertex's flat varyings (after the geometry stage, before clipping); nothing by
    /// default.
    fn derivatives(&self, _triangle: &mut [ClipVertex; 3]) {}
    /// The fragment shader's `main`: the colour written to the framebuffer.
    fn fragment(&self, smooth: &Varyings, flat: &FlatVaryings) -> DVec3;
    /// Whether the program can `discard` (the ALPHA_TEST variants); only then does the
    /// rasterizer ask [`Shader::kept`].
    fn may_discard(&self) -> bool {
        false
    }
    /// Whether the fragment shader's `main` keeps the fragment (no `discard`): a discarded
    /// fragment writes neither colour nor depth.
    fn kept(&self, _smooth: &Varyings, _flat: &FlatVaryings) -> bool {
        true
    }
}

/// A vertex's attributes, as the vertex shader reads them.
#[derive(Clone, Copy, Debug)]
pub(crate) struct VertexInput {
    /// `i_position` (location 0).
    pub position: DVec3,
    /// `i_normal` (location 1).
    pub normal: DVec3,
    /// `i_texcoord0` (location 2); (0, 0) for a mesh without texcoords, where the GL
    /// renderer leaves the attribute array disabled and GL reads its current value.
    pub texcoord: DVec2,
    /// `i_color` (location 3, read by USE_VERTEX_COLOR variants, which only meshes with
    /// colours get); white for a mesh without colours.
    pub color: DVec3,
}

impl VertexInput {
    pub(crate) fn of(mesh: &Mesh, i: usize) -> Self {
        VertexInput {
            position: mesh.positions[i].as_dvec3(),
            normal: mesh.normals.get(i).map_or(DVec3::ZERO, |&n| {
                crate::scene::mesh::unit_normal(n).as_dvec3()
            }),
            texcoord: mesh
                .texcoords
                .as_ref()
                .and_then(|t| t.get(i))
                .map_or(DVec2::ZERO, |t| t.as_dvec2()),
            color: mesh
                .colors
                .as_ref()
                .and_then(|c| c.get(i))
                .map_or(DVec3::ONE, |c| c.as_dvec3()),
        }
    }
}

/// `u_modelMat`, `u_viewMat`, `u_projMat`, `u_normalMat`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Matrices {
    /// `u_modelMat`.
    pub model: DMat4,
    /// `u_viewMat`.
    pub view: DMat4,
    /// `u_projMat`.
    pub proj: DMat4,
    /// `u_normalMat`.
    pub normal: DMat3,
}

/// Whether a program's uniforms are rounded to f32 as GL receives them.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Precision {
    /// Rounded to f32 as the GL renderer rounds them: what the GL renderer's programs see.
    Gl,
    /// The f64 values of [`FrameUniforms`] and the model matrix as they are.
    Exact,
}

impl Precision {
    /// A vector uniform (`glUniform3f` takes f32).
    pub(crate) fn vec3(self, v: DVec3) -> DVec3 {
        match self {
            Precision::Gl => DVec3::from(vec3_f32(v).map(f64::from)),
            Precision::Exact => v,
        }
    }

    /// A vec4 uniform.
    pub(crate) fn vec4(self, v: DVec4) -> DVec4 {
        match self {
            Precision::Gl => v.as_vec4().as_dvec4(),
            Precision::Exact => v,
        }
    }

    /// A mat4 uniform (through `mat4_f32`, as the GL renderer sends it).
    pub(crate) fn mat4(self, m: &DMat4) -> DMat4 {
        match self {
            Precision::Gl => DMat4::from_cols_array(&mat4_f32(m).map(f64::from)),
            Precision::Exact => *m,
        }
    }

    /// A mat3 uniform (through `mat3_f32`).
    pub(crate) fn mat3(self, m: &DMat3) -> DMat3 {
        match self {
            Precision::Gl => DMat3::from_cols_array(&mat3_f32(m).map(f64::from)),
            Precision::Exact => *m,
        }
    }
}

/// The program of `variant` with the uniforms the GL renderer sets for `object`.
///
/// Every uniform is rounded to f32 as the GL renderer rounds it (the matrices through
/// `mat4_f32` / `mat3_f32`), so both backends compute from identical inputs; only the
/// arithmetic after that differs (f64 here, the driver's f32 there). Measured: with the
/// unrounded f64 uniforms instead, each flat-shaded bunny combination of
/// src/tests/reference.rs has one pixel on the neighbouring facet (up to 43 LSB off: a vertex
/// whose window position then rounds to another point of the 1/256 pixel grid); with the
/// rounded ones, none.
pub(crate) fn program(
    variant: &Variant,
    frame: &FrameUniforms,
    object: &LoadedObject,
) -> Box<dyn Shader> {
    match variant {
        Variant::Tutorial(key) => Box::new(tutorial::cpu::program(key, frame, object)),
        Variant::Corrected(key) => {
            Box::new(corrected::cpu::program(key, frame, object, Precision::Gl))
        }
        Variant::FixedFunction(key) => Box::new(fixed_function::cpu::program(key, frame, object)),
    }
}

/// `u_modelMat`, `u_viewMat`, `u_projMat`, `u_normalMat` for `object` (relative to the
/// frame's origin, as the GL renderer sends them).
pub(crate) fn matrices(frame: &FrameUniforms, object: &LoadedObject, p: Precision) -> Matrices {
    let model = frame.model(&object.model);
    Matrices {
        model: p.mat4(&model),
        view: p.mat4(&frame.view),
        proj: p.mat4(&frame.proj),
        normal: p.mat3(&normal_matrix(&model)),
    }
}

/// A material reflectance (already f32 in the scene).
pub(crate) fn reflectance(c: [f32; 3]) -> DVec3 {
    DVec3::from(c.map(f64::from))
}

/// `u_diffuseTexture`: the object's texture, or the GL renderer's 1x1 white one.
pub(crate) fn diffuse_texture(object: &LoadedObject) -> Texture {
    object
        .texture
        .as_deref()
        .map_or_else(Texture::white, Texture::new)
}

/// The corrected set's per-fragment lighting — shader.frag's `main` under SHADING_PHONG,
/// with USE_TEXTURE where the object has a texture — in f64 on the unrounded uniforms,
/// for a caller that has its own surface points (the analytic backend's exact hits).
pub(crate) struct ExactShader {
    program: corrected::cpu::Program,
}

impl ExactShader {
    /// The shader of `object` under the frame's camera and lights (all of them) with the
    /// given reflection model; `closed` is whether its surface is closed
    /// ([`crate::scene::skip::closed_objects`]): an open one is lit two-sided, as the
    /// corrected set's variants light it.
    pub(crate) fn new(
        frame: &FrameUniforms,
        object: &LoadedObject,
        reflection: ReflectionModel,
        closed: bool,
    ) -> Self {
        // Every light: the backends take at most MAX lights (`pipeline::check`).
        let key = CorrectedKey {
            shading: Shading::Phong,
            reflection,
            lights: LightCount::MAX,
            textured: object.texture.is_some(),
            directional: false,
            specular: true,
            colored: false,
            unlit: false,
            two_sided: !closed,
            // The analytic backend refuses cut-out objects (`pipeline::check`).
            cutout: false,
            // Every light's spot cone and attenuation: a factor of exactly 1 for a light
            // without them (src/tests/falloff.rs).
            falloff: true,
        };
        ExactShader {
            program: corrected::cpu::program(&key, frame, object, Precision::Exact),
        }
    }

    /// The colour of the surface point at `world_position` with (not necessarily unit)
    /// world-space `normal` and texture coordinates `texcoord` — `v_worldPosition`,
    /// `v_normal` and `v_texcoord` of the GLSL — before the framebuffer's clamp.
    pub(crate) fn shade(&self, world_position: DVec3, normal: DVec3, texcoord: DVec2) -> DVec3 {
        let input = corrected::cpu::FragmentInput::Phong {
            world_position,
            normal,
            // The exact surface's normal is its tangent plane's: on an open primitive (the
            // plane) the side seen is the normal's or its opposite.
            face_normal: normal,
            // The key has no USE_VERTEX_COLOR: the analytic backend's primitives have no
            // vertex colours.
            color: DVec3::ONE,
        };
        self.program.fragment_main(input, texcoord)
    }
}

/// `v` into `slots[at..at + 3]`.
pub(crate) fn put3(slots: &mut [f64], at: usize, v: DVec3) {
    slots[at..at + 3].copy_from_slice(&v.to_array());
}

/// `slots[at..at + 3]` as a vector.
pub(crate) fn get3(slots: &[f64], at: usize) -> DVec3 {
    DVec3::new(slots[at], slots[at + 1], slots[at + 2])
}

/// `v` into `slots[at..at + 2]`.
pub(crate) fn put2(slots: &mut [f64], at: usize, v: DVec2) {
    slots[at..at + 2].copy_from_slice(&v.to_array());
}

/// `slots[at..at + 2]` as a vector.
pub(crate) fn get2(slots: &[f64], at: usize) -> DVec2 {
    DVec2::new(slots[at], slots[at + 1])
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::skip::Skips;
    use crate::tests::common::small_sphere as scene;

    #[test]
    fn exact_shader_is_the_corrected_phong_fragment_on_unrounded_uniforms() {
        let loaded = scene("[[light]]\ntype = \"point\"\n[[light]]\ntype = \"directional\"\n");
        let frame = FrameUniforms::new(&loaded.scene);
        let object = &loaded.objects[0];
        // A sphere: closed.
        let exact = ExactShader::new(&frame, object, ReflectionModel::BlinnPhong, true);
        let variant = Variant::for_object(&loaded.scene.render, &loaded, object, &Skips::ALL, true);
        let Ok(Variant::Corrected(key)) = variant else {
            panic!("a corrected variant: {variant:?}");
        };
        let gl = corrected::cpu::program(&key, &frame, object, Precision::Gl);
        for (p, n) in [
            (DVec3::new(0.0, 0.0, 1.0), DVec3::Z),
            (DVec3::new(0.6, 0.0, 0.8), DVec3::new(0.6, 0.0, 0.8) * 3.0),
        ] {
            let input = corrected::cpu::FragmentInput::Phong {
                world_position: p,
                normal: n,
                face_normal: DVec3::ZERO,
                color: DVec3::ONE,
            };
            let a = exact.shade(p, n, DVec2::ZERO);
            let b = gl.fragment_main(input, DVec2::ZERO);
            assert!((a - b).abs().max_element() < 1e-6, "{a} {b}");
            assert!(a.min_element() > 0.0);
        }
    }

    #[test]
    fn unorm8_rounds_and_clamps() {
        assert_eq!(to_unorm8(-1.0), 0);
        assert_eq!(to_unorm8(0.5), 128);
        assert_eq!(to_unorm8(0.5 / 255.0 - 1e-9), 0);
        assert_eq!(to_unorm8(7.0), 255);
        assert_eq!(to_unorm8(f64::NAN), 0);
        assert_eq!([0.0f32, 1.0, 0.2].map(to_unorm8), [0, 255, 51]);
    }
}
