//! The CPU reference renderer: the GL renderer's pipeline computed in f64, to check the GL
//! backend against and to see pixel values before the framebuffer's clamp.
//!
//! It takes the inputs the GL renderer takes — the same meshes (with the duplicated-vertex
//! copy [`Mesh::flat_shaded`] for flat shading by that method), the uniforms of
//! [`FrameUniforms`] and of each object rounded to f32 exactly as src/render.rs rounds them
//! before `glUniform*`, the same texture texels — and follows OpenGL 3.3's rules for
//! everything the driver does between the shaders:
//!
//! - the vertex stage per vertex and, for flat shading by the geometry method, the
//!   geometry stage per triangle: `tutorial.rs`, `corrected.rs` and `fixed_function.rs`
//!   mirror the GLSL of each set function by function (same names, same order);
//! - clipping against the six planes of the view volume, perspective divide, viewport
//!   transform, rasterization with llvmpipe's fill rule for framebuffer objects (left and
//!   bottom edges in GL's y-up window coordinates) on positions snapped to 1/256 pixel,
//!   perspective-correct interpolation, `flat` varyings from the provoking (last) vertex,
//!   depth test `GL_LESS` on a 24-bit buffer: see `raster.rs`;
//! - back-face culling where the GL renderer enables it: the object decision is
//!   [`crate::scene::skip::culls_back_faces`], the one the GL renderer takes, for the skips given
//!   ([`render_linear_with`]; the renderer's default skips otherwise), and the triangles
//!   dropped are those GL drops, clockwise in window coordinates (`raster.rs`);
//! - `GL_LINEAR` / `GL_REPEAT` texture sampling on the bottom-up upload: `texture.rs`;
//! - the framebuffer: `round(clamp(c, 0, 1) * 255)` per channel ([`LinearImage::to_rgba8`]).
//!
//! Work is spread over threads by bands of rows (and the vertex stage over vertices); the
//! result does not depend on the number of threads.

use std::borrow::Cow;

use glam::{DMat3, DMat4, DVec2, DVec3, DVec4};
use rayon::prelude::*;

use crate::error::Result;
use crate::pipeline::corrected::Key as CorrectedKey;
use crate::pipeline::tutorial::Key as TutorialKey;
use crate::pipeline::{LightCount, Shading, Variant};
use crate::scene::frame::{FrameUniforms, mat3_f32, mat4_f32, normal_matrix, vec3_f32};
use crate::scene::lighting::{FlatMethod, ReflectionModel};
use crate::scene::load::{LoadedObject, LoadedScene};
use crate::scene::mesh::Mesh;
use crate::scene::skip::Skips;

mod corrected;
mod fixed_function;
mod raster;
mod texture;
mod tutorial;

use raster::{ClipVertex, FlatVaryings, Varyings};
use texture::Texture;

/// A rendered image before quantization: linear RGB per pixel in f64, as the fragment
/// shader wrote it (not clamped), and which pixels a fragment was written to.
#[derive(Clone, Debug, PartialEq)]
pub struct LinearImage {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// `width * height` colours, rows top first (like [`image::RgbaImage`]): the fragment
    /// shader's output where covered, the clear colour (the scene's background) elsewhere.
    pub pixels: Vec<[f64; 3]>,
    /// `width * height` flags, same layout: whether a fragment was written to the pixel.
    pub covered: Vec<bool>,
}

impl LinearImage {
    /// The colour of pixel `(x, y)`, `y = 0` at the top.
    pub fn pixel(&self, x: u32, y: u32) -> [f64; 3] {
        self.pixels[self.index(x, y)]
    }

    /// Whether a fragment was written to pixel `(x, y)`, `y = 0` at the top.
    pub fn is_covered(&self, x: u32, y: u32) -> bool {
        self.covered[self.index(x, y)]
    }

    /// The number of covered pixels.
    pub fn covered_count(&self) -> usize {
        self.covered.iter().filter(|&&c| c).count()
    }

    /// The number of NaN or infinite channels.
    pub fn nonfinite_count(&self) -> usize {
        self.pixels
            .iter()
            .flatten()
            .filter(|v| !v.is_finite())
            .count()
    }

    /// The 8-bit image the GL renderer's RGBA8 framebuffer would hold: each channel
    /// through [`to_unorm8`], alpha 255 (the shaders write 1; the clear writes 1).
    pub fn to_rgba8(&self) -> image::RgbaImage {
        let mut out = image::RgbaImage::new(self.width, self.height);
        for (px, c) in out.pixels_mut().zip(&self.pixels) {
            *px = image::Rgba([to_unorm8(c[0]), to_unorm8(c[1]), to_unorm8(c[2]), 255]);
        }
        out
    }

    fn index(&self, x: u32, y: u32) -> usize {
        assert!(
            x < self.width && y < self.height,
            "pixel ({x}, {y}) outside the image"
        );
        y as usize * self.width as usize + x as usize
    }
}

/// A colour channel as an 8-bit unsigned normalized framebuffer stores it (GL 3.3 section
/// 2.1.6 with the clamp of section 4.1.7 for fixed-point buffers):
/// `round(clamp(c, 0, 1) * 255)`. NaN, which GL leaves undefined, gives 0. Takes f32 (a
/// clear colour) or f64 (a [`LinearImage`] channel).
pub fn to_unorm8(c: impl Into<f64>) -> u8 {
    let c: f64 = c.into();
    if c.is_nan() {
        0
    } else {
        (c.clamp(0.0, 1.0) * 255.0).round() as u8
    }
}

/// Renders `scene` to an 8-bit image, top row first, as the GL renderer's
/// [`crate::backend::opengl::Renderer::render`] does with its default skips ([`Skips::default`]:
/// back faces of closed meshes culled).
///
/// Refuses the scenes the GL renderer refuses: the tutorial shader set takes exactly one
/// light, the corrected set 1 to [`crate::scene::MAX_LIGHTS`] ([`crate::pipeline::check`]).
pub fn render(scene: &LoadedScene) -> Result<image::RgbaImage> {
    render_with(scene, &Skips::default())
}

/// [`render`] as a GL renderer with `skips` ([`crate::backend::opengl::Renderer::skips`]) draws.
pub fn render_with(scene: &LoadedScene, skips: &Skips) -> Result<image::RgbaImage> {
    Ok(render_linear_with(scene, skips)?.to_rgba8())
}

/// Renders `scene` in f64, giving each pixel's colour before the framebuffer's clamp and
/// quantization, and the coverage mask, as the GL renderer does with its default skips.
/// Same validation as [`render`].
pub fn render_linear(scene: &LoadedScene) -> Result<LinearImage> {
    render_linear_with(scene, &Skips::default())
}

/// [`render_linear`] as a GL renderer with `skips` draws: [`Skips::NONE`] draws both sides
/// of every triangle, [`Skips::ALL`] culls the back faces of the objects
/// [`culled_objects`] names.
///
/// Of the skips, `cull_back_faces` changes what the reference computes, and
/// `front_to_back` the order it draws in ([`crate::scene::skip::draw_order`], as GL does: it
/// matters where two objects tie exactly in the depth buffer). Frustum culling drops only
/// objects that clipping would leave empty; the specialised shader variants compute what
/// the general one does (the reference takes the specialised variant either way).
pub fn render_linear_with(scene: &LoadedScene, skips: &Skips) -> Result<LinearImage> {
    let s = &scene.scene;
    crate::pipeline::check(scene, s.render.shaders)?;
    let (width, height) = (s.output.width, s.output.height);
    let frame = FrameUniforms::new(s);
    let culled = crate::scene::skip::cull_decisions(scene, skips, &frame);

    let mut programs: Vec<Box<dyn Shader>> = Vec::with_capacity(scene.objects.len());
    let mut by_object = Vec::with_capacity(scene.objects.len());
    for (index, object) in scene.objects.iter().enumerate() {
        let variant = Variant::for_object(&s.render, scene, object, &Skips::ALL)?;
        let program = program(&variant, &frame, object);
        // The mesh the GL renderer uploads for this variant.
        let mesh: Cow<'_, Mesh> = if variant.needs_face_normals() {
            Cow::Owned(object.mesh.flat_shaded())
        } else {
            Cow::Borrowed(object.mesh.as_ref())
        };
        // Vertex stage: once per vertex (GL may share the results between triangles that
        // index the same vertex; the results are the same).
        let vertices: Vec<ClipVertex> = (0..mesh.positions.len())
            .into_par_iter()
            .map(|i| program.vertex(&VertexInput::of(&mesh, i)))
            .collect();
        // Primitive assembly (GL_TRIANGLES), geometry stage, clipping, triangle setup;
        // `collect` keeps the drawing order.
        let pieces: Vec<Vec<raster::Setup>> = mesh
            .indices
            .par_chunks_exact(3)
            .map(|t| {
                let mut out = Vec::new();
                let Some(mut tri) = triangle(&vertices, t) else {
                    return out;
                };
                if program.has_geometry_shader() {
                    tri = program.geometry(&tri);
                }
                // The provoking vertex is the last (GL_LAST_VERTEX_CONVENTION, the
                // default): `flat` varyings come from it, for every piece after clipping.
                let flat = tri[2].flat;
                let poly = raster::clip_triangle(&tri);
                let cull = culled[index];
                raster::setup_polygon(&poly, flat, index, cull, width, height, &mut out);
                out
            })
            .collect();
        by_object.push(pieces.into_iter().flatten().collect::<Vec<_>>());
        programs.push(program);
    }
    // Drawn in GL's order: ties in the depth buffer go to the object drawn first.
    let setups: Vec<raster::Setup> = crate::scene::skip::draw_order(scene, skips, &frame)
        .into_iter()
        .flat_map(|i| std::mem::take(&mut by_object[i]))
        .collect();

    // Rasterization, depth test, fragment stage.
    let gl_rows = raster::draw(&setups, width, height, |setup, i, j| {
        let smooth = setup.interpolate(i, j);
        programs[setup.object].fragment(&smooth, &setup.flat)
    });

    // GL's row 0 is the bottom; the image's is the top.
    let background = s.output.background.map(f64::from);
    let w = width as usize;
    let mut pixels = Vec::with_capacity(gl_rows.len());
    let mut covered = Vec::with_capacity(gl_rows.len());
    for row in gl_rows.chunks_exact(w.max(1)).rev() {
        for px in row {
            pixels.push(px.map_or(background, |c| c.to_array()));
            covered.push(px.is_some());
        }
    }
    Ok(LinearImage {
        width,
        height,
        pixels,
        covered,
    })
}

/// Per object of `scene`, whether a GL renderer with `skips` draws it with back faces
/// culled: [`crate::scene::skip::culls_back_faces`] on the closedness of
/// [`crate::scene::skip::closed_objects`], with the model matrix, bounds and view frustum the GL
/// renderer uses. (The GL renderer's [`crate::backend::opengl::GpuScene::culled_count`] counts the
/// visible ones.)
pub fn culled_objects(scene: &LoadedScene, skips: &Skips) -> Vec<bool> {
    crate::scene::skip::cull_decisions(scene, skips, &FrameUniforms::new(&scene.scene))
}

/// The three vertices of the triangle with indices `t`; `None` if an index is out of
/// range (which [`Mesh::validate`] rules out; GL would read undefined data).
fn triangle(vertices: &[ClipVertex], t: &[u32]) -> Option<[ClipVertex; 3]> {
    let v = |k: usize| vertices.get(t[k] as usize).copied();
    Some([v(0)?, v(1)?, v(2)?])
}

/// One program's stages, as the rasterizer calls them.
pub(crate) trait Shader: Send + Sync {
    /// The vertex shader's `main` for one vertex.
    fn vertex(&self, input: &VertexInput) -> ClipVertex;
    /// Whether the program has a geometry stage.
    fn has_geometry_shader(&self) -> bool;
    /// The geometry shader's `main` for one triangle (it emits the same triangle).
    fn geometry(&self, input: &[ClipVertex; 3]) -> [ClipVertex; 3];
    /// The fragment shader's `main`: the colour written to the framebuffer.
    fn fragment(&self, smooth: &Varyings, flat: &FlatVaryings) -> DVec3;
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
}

impl VertexInput {
    fn of(mesh: &Mesh, i: usize) -> Self {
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
enum Precision {
    /// Rounded to f32 as src/render.rs rounds them: what the GL renderer's programs see.
    Gl,
    /// The f64 values of [`FrameUniforms`] and the model matrix as they are.
    Exact,
}

impl Precision {
    /// A vector uniform (`glUniform3f` takes f32).
    fn vec3(self, v: DVec3) -> DVec3 {
        match self {
            Precision::Gl => DVec3::from(vec3_f32(v).map(f64::from)),
            Precision::Exact => v,
        }
    }

    /// A vec4 uniform.
    fn vec4(self, v: DVec4) -> DVec4 {
        match self {
            Precision::Gl => v.as_vec4().as_dvec4(),
            Precision::Exact => v,
        }
    }

    /// A mat4 uniform (through `mat4_f32`, as src/render.rs sends it).
    fn mat4(self, m: &DMat4) -> DMat4 {
        match self {
            Precision::Gl => DMat4::from_cols_array(&mat4_f32(m).map(f64::from)),
            Precision::Exact => *m,
        }
    }

    /// A mat3 uniform (through `mat3_f32`).
    fn mat3(self, m: &DMat3) -> DMat3 {
        match self {
            Precision::Gl => DMat3::from_cols_array(&mat3_f32(m).map(f64::from)),
            Precision::Exact => *m,
        }
    }
}

/// The program of `variant` with the uniforms the GL renderer sets for `object`.
///
/// Every uniform is rounded to f32 as src/render.rs rounds it (the matrices through
/// `mat4_f32` / `mat3_f32`), so both backends compute from identical inputs; only the
/// arithmetic after that differs (f64 here, the driver's f32 there). Measured: with the
/// unrounded f64 uniforms instead, each flat-shaded bunny combination of
/// tests/reference.rs has one pixel on the neighbouring facet (up to 43 LSB off: a vertex
/// whose window position then rounds to another point of the 1/256 pixel grid); with the
/// rounded ones, none.
fn program(variant: &Variant, frame: &FrameUniforms, object: &LoadedObject) -> Box<dyn Shader> {
    match variant {
        Variant::Tutorial(key) => Box::new(tutorial_program(key, frame, object)),
        Variant::Corrected(key) => Box::new(corrected_program(key, frame, object, Precision::Gl)),
        Variant::FixedFunction(key) => Box::new(fixed_function::program(key, frame, object)),
    }
}

/// `u_modelMat`, `u_viewMat`, `u_projMat`, `u_normalMat` for `object` (relative to the
/// frame's origin, as the GL renderer sends them).
fn matrices(frame: &FrameUniforms, object: &LoadedObject, p: Precision) -> Matrices {
    let model = frame.model(&object.model);
    Matrices {
        model: p.mat4(&model),
        view: p.mat4(&frame.view),
        proj: p.mat4(&frame.proj),
        normal: p.mat3(&normal_matrix(&model)),
    }
}

/// A material reflectance (already f32 in the scene).
fn reflectance(c: [f32; 3]) -> DVec3 {
    DVec3::from(c.map(f64::from))
}

/// `u_diffuseTexture`: the object's texture, or the GL renderer's 1x1 white one.
fn diffuse_texture(object: &LoadedObject) -> Texture {
    object
        .texture
        .as_deref()
        .map_or_else(Texture::white, Texture::new)
}

fn tutorial_program(
    key: &TutorialKey,
    frame: &FrameUniforms,
    object: &LoadedObject,
) -> tutorial::Program {
    let p = Precision::Gl;
    let m = &object.material;
    // `pipeline::check` guarantees exactly one light.
    let l = &frame.lights[0];
    tutorial::Program {
        defines: tutorial::Defines {
            shading: key.shading.model(),
            reflection: key.reflection,
            flat_geometry: key.shading == Shading::Flat(FlatMethod::Geometry),
            light_directional: key.directional,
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

fn corrected_program(
    key: &CorrectedKey,
    frame: &FrameUniforms,
    object: &LoadedObject,
    p: Precision,
) -> corrected::Program {
    let m = &object.material;
    corrected::Program {
        defines: corrected::Defines {
            shading: key.shading.model(),
            reflection: key.reflection,
            flat_geometry: key.shading == Shading::Flat(FlatMethod::Geometry),
            use_texture: key.textured,
        },
        matrices: matrices(frame, object, p),
        lights: frame
            .lights
            .iter()
            .take(key.lights.get())
            .map(|l| corrected::Light {
                position: p.vec4(l.position),
                ambient_intensity: p.vec3(l.ambient),
                diffuse_intensity: p.vec3(l.diffuse),
                specular_intensity: p.vec3(l.specular),
            })
            .collect(),
        camera_position: p.vec3(frame.camera_position),
        mat_ambient_reflectance: reflectance(m.ambient),
        mat_diffuse_reflectance: reflectance(m.diffuse),
        mat_specular_reflectance: reflectance(m.specular),
        mat_shininess: f64::from(m.shininess),
        diffuse_texture: diffuse_texture(object),
    }
}

/// The corrected set's per-fragment lighting — shader.frag's `main` under SHADING_PHONG,
/// with USE_TEXTURE where the object has a texture — in f64 on the unrounded uniforms,
/// for a caller that has its own surface points (the analytic backend's exact hits).
pub struct ExactShader {
    program: corrected::Program,
}

impl ExactShader {
    /// The shader of `object` under the frame's camera and lights (all of them) with the
    /// given reflection model.
    pub fn new(frame: &FrameUniforms, object: &LoadedObject, reflection: ReflectionModel) -> Self {
        // Every light: the backends take at most MAX lights (`pipeline::check`).
        let key = CorrectedKey {
            shading: Shading::Phong,
            reflection,
            lights: LightCount::MAX,
            textured: object.texture.is_some(),
            directional: false,
            specular: true,
        };
        ExactShader {
            program: corrected_program(&key, frame, object, Precision::Exact),
        }
    }

    /// The colour of the surface point at `world_position` with (not necessarily unit)
    /// world-space `normal` and texture coordinates `texcoord` — `v_worldPosition`,
    /// `v_normal` and `v_texcoord` of the GLSL — before the framebuffer's clamp.
    pub fn shade(&self, world_position: DVec3, normal: DVec3, texcoord: DVec2) -> DVec3 {
        let input = corrected::FragmentInput::Phong {
            world_position,
            normal,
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
    use crate::scene::Scene;
    use std::path::Path;

    fn scene(extra: &str) -> LoadedScene {
        let text = format!(
            "[output]\nwidth = 32\nheight = 24\nbackground = [0.25, 0.5, 1.0]\n{extra}\n[[object]]\nprimitive = \"sphere\"\nsegments = 16\nrings = 8\n"
        );
        let s = Scene::from_toml_str(&text, Path::new("."), Path::new("<test>")).unwrap();
        LoadedScene::load(s).unwrap()
    }

    #[test]
    fn light_counts_are_checked_like_gl() {
        let two = "[[light]]\ntype = \"point\"\n[[light]]\ntype = \"point\"\n";
        // The scene format refuses this combination too; the loaded scene is changed after
        // validation, as a caller could.
        let mut loaded = scene(two);
        render(&loaded).unwrap();
        loaded.scene.render.shaders = crate::scene::lighting::ShaderSet::Tutorial;
        let err = render(&loaded).unwrap_err().to_string();
        assert!(err.contains("exactly one light"), "{err}");
        loaded.scene.render.shaders = crate::scene::lighting::ShaderSet::Corrected;
        loaded.scene.lights.clear();
        assert!(render(&loaded).is_err());
    }

    #[test]
    fn linear_image_layout_and_background() {
        let img = render_linear(&scene("")).unwrap();
        assert_eq!((img.width, img.height), (32, 24));
        assert_eq!(img.pixels.len(), 32 * 24);
        // The corners are background, the centre is the sphere.
        assert!(!img.is_covered(0, 0));
        assert_eq!(img.pixel(0, 0), [0.25, 0.5, 1.0]);
        assert!(img.is_covered(16, 12));
        let rgba = img.to_rgba8();
        assert_eq!(rgba.get_pixel(31, 23).0, [64, 128, 255, 255]);
        assert!(img.covered_count() > 100);
    }

    #[test]
    fn exact_shader_is_the_corrected_phong_fragment_on_unrounded_uniforms() {
        let loaded = scene("[[light]]\ntype = \"point\"\n[[light]]\ntype = \"directional\"\n");
        let frame = FrameUniforms::new(&loaded.scene);
        let object = &loaded.objects[0];
        let exact = ExactShader::new(&frame, object, ReflectionModel::BlinnPhong);
        let variant = Variant::for_object(&loaded.scene.render, &loaded, object, &Skips::ALL);
        let Ok(Variant::Corrected(key)) = variant else {
            panic!("a corrected variant: {variant:?}");
        };
        let gl = corrected_program(&key, &frame, object, Precision::Gl);
        for (p, n) in [
            (DVec3::new(0.0, 0.0, 1.0), DVec3::Z),
            (DVec3::new(0.6, 0.0, 0.8), DVec3::new(0.6, 0.0, 0.8) * 3.0),
        ] {
            let input = corrected::FragmentInput::Phong {
                world_position: p,
                normal: n,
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
