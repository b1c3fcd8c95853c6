//! The CPU reference renderer: the GL renderer's pipeline computed in f64, to check the GL
//! backend against and to see pixel values before the framebuffer's clamp.
//!
//! It takes the inputs the GL renderer takes — the same meshes (with the duplicated-vertex
//! copy [`Mesh::flat_shaded`] for flat shading by that method), the uniforms of
//! [`FrameUniforms`] and of each object rounded to f32 exactly as the GL renderer (src/backend/opengl/) rounds them
//! before `glUniform*`, the same texture texels — and follows OpenGL 3.3's rules for
//! everything the driver does between the shaders:
//!
//! - the vertex stage per vertex and, for flat shading by the geometry method, the
//!   geometry stage per triangle: the shader sets' CPU programs of [`crate::pipeline::cpu`]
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
//! - `GL_LINEAR` / `GL_REPEAT` texture sampling on the bottom-up upload (in
//!   [`crate::pipeline::cpu`]);
//! - the framebuffer: `round(clamp(c, 0, 1) * 255)` per channel ([`LinearImage::to_rgba8`]).
//!
//! Work is spread over threads by bands of rows (and the vertex stage over vertices); the
//! result does not depend on the number of threads.

use std::borrow::Cow;

use rayon::prelude::*;

use crate::error::Result;
use crate::pipeline::Variant;
use crate::scene::frame::FrameUniforms;
use crate::scene::load::LoadedScene;
use crate::scene::mesh::Mesh;
use crate::scene::skip::Skips;

mod raster;

pub(crate) use crate::pipeline::cpu::to_unorm8;
use crate::pipeline::cpu::{ClipVertex, Shader, VertexInput, program};

/// A rendered image before quantization: linear RGB per pixel in f64, as the fragment
/// shader wrote it (not clamped), and which pixels a fragment was written to.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct LinearImage {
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
    #[cfg(test)]
    pub(crate) fn pixel(&self, x: u32, y: u32) -> [f64; 3] {
        self.pixels[self.index(x, y)]
    }

    /// Whether a fragment was written to pixel `(x, y)`, `y = 0` at the top.
    #[cfg(test)]
    pub(crate) fn is_covered(&self, x: u32, y: u32) -> bool {
        self.covered[self.index(x, y)]
    }

    /// The number of covered pixels.
    pub(crate) fn covered_count(&self) -> usize {
        self.covered.iter().filter(|&&c| c).count()
    }

    /// The number of NaN or infinite channels.
    pub(crate) fn nonfinite_count(&self) -> usize {
        self.pixels
            .iter()
            .flatten()
            .filter(|v| !v.is_finite())
            .count()
    }

    /// The 8-bit image the GL renderer's RGBA8 framebuffer would hold: each channel
    /// through [`to_unorm8`], alpha 255 (the shaders write 1; the clear writes 1).
    pub(crate) fn to_rgba8(&self) -> image::RgbaImage {
        let mut out = image::RgbaImage::new(self.width, self.height);
        for (px, c) in out.pixels_mut().zip(&self.pixels) {
            *px = image::Rgba([to_unorm8(c[0]), to_unorm8(c[1]), to_unorm8(c[2]), 255]);
        }
        out
    }

    #[cfg(test)]
    fn index(&self, x: u32, y: u32) -> usize {
        assert!(
            x < self.width && y < self.height,
            "pixel ({x}, {y}) outside the image"
        );
        y as usize * self.width as usize + x as usize
    }
}

/// Renders `scene` to an 8-bit image, top row first, as the GL renderer's
/// [`crate::backend::opengl::Renderer::render`] does with its default skips ([`Skips::default`]:
/// back faces of closed meshes culled).
///
/// Refuses the scenes the GL renderer refuses: the tutorial shader set takes exactly one
/// light, the corrected set 1 to [`crate::scene::MAX_LIGHTS`] ([`crate::pipeline::check`]).
pub(crate) fn render(scene: &LoadedScene) -> Result<image::RgbaImage> {
    render_with(scene, &Skips::default())
}

/// [`render`] as a GL renderer with `skips` ([`crate::backend::opengl::Renderer::skips`]) draws.
pub(crate) fn render_with(scene: &LoadedScene, skips: &Skips) -> Result<image::RgbaImage> {
    Ok(render_linear_with(scene, skips)?.to_rgba8())
}

/// Renders `scene` in f64, giving each pixel's colour before the framebuffer's clamp and
/// quantization, and the coverage mask, as the GL renderer does with its default skips.
/// Same validation as [`render`].
pub(crate) fn render_linear(scene: &LoadedScene) -> Result<LinearImage> {
    render_linear_with(scene, &Skips::default())
}

/// [`render_linear`] as a GL renderer with `skips` draws: [`Skips::NONE`] draws both sides
/// of every triangle, [`Skips::ALL`] culls the back faces of the objects
/// `culled_objects` names.
///
/// Of the skips, `cull_back_faces` changes what the reference computes, and
/// `front_to_back` the order it draws in ([`crate::scene::skip::draw_order`], as GL does: it
/// matters where two objects tie exactly in the depth buffer). Frustum culling drops only
/// objects that clipping would leave empty; the specialised shader variants compute what
/// the general one does (the reference takes the specialised variant either way).
pub(crate) fn render_linear_with(scene: &LoadedScene, skips: &Skips) -> Result<LinearImage> {
    let s = &scene.scene;
    crate::pipeline::check(scene, s.render.shaders)?;
    let (width, height) = (s.output.width, s.output.height);
    let frame = FrameUniforms::new(s);
    // Closedness decides culling (with the skip) and two-sided lighting (whatever the
    // skips), as on the GL renderer.
    let closed = crate::scene::skip::closed_per_object(scene);
    let culled = crate::scene::skip::cull_decisions_of(scene, skips, &frame, &closed);

    let mut programs: Vec<Box<dyn Shader>> = Vec::with_capacity(scene.objects.len());
    let mut by_object = Vec::with_capacity(scene.objects.len());
    for (index, object) in scene.objects.iter().enumerate() {
        let variant = Variant::for_object(&s.render, scene, object, &Skips::ALL, closed[index])?;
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
        if mesh.is_points() {
            // GL_POINTS: every vertex a point, in order (no geometry stage: a point cloud's
            // variants have none).
            let size = f64::from(s.render.point_size.0);
            let points: Vec<raster::Setup> = vertices
                .par_iter()
                .filter_map(|v| raster::setup_point(v, index, size, width, height))
                .collect();
            by_object.push(points);
            programs.push(program);
            continue;
        }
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
                program.derivatives(&mut tri);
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
    let shade = |setup: &raster::Setup, i, j| {
        let smooth = setup.interpolate(i, j);
        programs[setup.object].fragment(&smooth, &setup.flat)
    };
    let kept = |setup: &raster::Setup, i, j| {
        let program = &programs[setup.object];
        !program.may_discard() || program.kept(&setup.interpolate(i, j), &setup.flat)
    };
    let gl_rows = raster::draw(&setups, width, height, shade, kept);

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
#[cfg(test)]
pub(crate) fn culled_objects(scene: &LoadedScene, skips: &Skips) -> Vec<bool> {
    crate::scene::skip::cull_decisions(scene, skips, &FrameUniforms::new(&scene.scene))
}

/// The three vertices of the triangle with indices `t`; `None` if an index is out of
/// range (which [`Mesh::validate`] rules out; GL would read undefined data).
fn triangle(vertices: &[ClipVertex], t: &[u32]) -> Option<[ClipVertex; 3]> {
    let v = |k: usize| vertices.get(t[k] as usize).copied();
    Some([v(0)?, v(1)?, v(2)?])
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tests::common::small_sphere as scene;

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
}
