//! Occlusion queries on proxy boxes, and the write masks and depth function of a depth
//! pre-pass.
//!
//! [`ProxyBoxes`] holds one box of 8 corners per queried object, given in clip space (the
//! CPU transforms them, so the program has no uniform), and draws each inside an
//! `ANY_SAMPLES_PASSED` query with colour and depth writes off. The renderer reads every
//! result after issuing every query: on llvmpipe, a tiled rasteriser that bins a whole
//! frame before drawing, the first read flushes the frame so far once, and the rest are
//! ready.

use std::sync::Arc;

use glow::HasContext;

use crate::error::{Error, Result};

use super::geometry::{bytes_of_f32, bytes_of_u32};
use super::{Program, ShaderSource, Stage};

const VERTEX: &str = "#version 330 core\nlayout(location = 0) in vec4 a_clip;\n\
                      void main() { gl_Position = a_clip; }\n";
const FRAGMENT: &str = "#version 330 core\nout vec4 o_colour;\n\
                        void main() { o_colour = vec4(1.0); }\n";

/// The 12 triangles of a box whose corner `k` has bit 0, 1, 2 for its x, y, z side
/// (winding does not matter: boxes are drawn without culling).
const BOX_INDICES: [u32; 36] = [
    0, 1, 3, 0, 3, 2, 4, 6, 7, 4, 7, 5, 0, 4, 5, 0, 5, 1, 2, 3, 7, 2, 7, 6, 0, 2, 6, 0, 6, 4, 1, 5,
    7, 1, 7, 3,
];

/// Boxes in clip space, one occlusion query each.
pub(crate) struct ProxyBoxes {
    gl: Arc<glow::Context>,
    program: Program,
    vao: glow::VertexArray,
    vbo: glow::Buffer,
    ebo: glow::Buffer,
    queries: Vec<glow::Query>,
    boxes: usize,
}

impl ProxyBoxes {
    /// Builds the program and the buffers (no box yet).
    pub(crate) fn new(gl: &Arc<glow::Context>) -> Result<Self> {
        let source = |stage, file: &str, source: &str| ShaderSource {
            stage,
            file: file.into(),
            source: source.into(),
        };
        let program = Program::new(
            gl,
            &[
                source(Stage::Vertex, "proxy box (vertex)", VERTEX),
                source(Stage::Fragment, "proxy box (fragment)", FRAGMENT),
            ],
        )
        .map_err(|e| Error::Gl(e.to_string()))?;
        // SAFETY: each object is created once and owned by the value (deleted in Drop); the
        // index data is a plain u32 slice.
        unsafe {
            let vao = gl.create_vertex_array().map_err(Error::Gl)?;
            let vbo = gl.create_buffer().map_err(Error::Gl)?;
            let ebo = gl.create_buffer().map_err(Error::Gl)?;
            super::count_objects(3, true);
            gl.bind_vertex_array(Some(vao));
            gl.bind_buffer(glow::ARRAY_BUFFER, Some(vbo));
            gl.enable_vertex_attrib_array(0);
            gl.vertex_attrib_pointer_f32(0, 4, glow::FLOAT, false, 0, 0);
            gl.bind_buffer(glow::ELEMENT_ARRAY_BUFFER, Some(ebo));
            gl.buffer_data_u8_slice(
                glow::ELEMENT_ARRAY_BUFFER,
                bytes_of_u32(&BOX_INDICES),
                glow::STATIC_DRAW,
            );
            gl.bind_vertex_array(None);
            super::check_error(gl, "creating the proxy boxes")?;
            Ok(ProxyBoxes {
                gl: Arc::clone(gl),
                program,
                vao,
                vbo,
                ebo,
                queries: Vec::new(),
                boxes: 0,
            })
        }
    }

    /// Replaces the boxes: 8 clip-space corners each (corner `k`: bit 0, 1, 2 the x, y, z
    /// side), with one query per box.
    pub(crate) fn set(&mut self, corners: &[[f32; 4]]) -> Result<()> {
        let gl = &self.gl;
        self.boxes = corners.len() / 8;
        while self.queries.len() < self.boxes {
            // SAFETY: a plain object creation on the current context, deleted in Drop.
            let q = unsafe { gl.create_query() }.map_err(Error::Gl)?;
            super::count_objects(1, true);
            self.queries.push(q);
        }
        let flat: Vec<f32> = corners.iter().flatten().copied().collect();
        // SAFETY: the buffer is alive; the data is a plain f32 slice.
        unsafe {
            gl.bind_buffer(glow::ARRAY_BUFFER, Some(self.vbo));
            gl.buffer_data_u8_slice(glow::ARRAY_BUFFER, bytes_of_f32(&flat), glow::STREAM_DRAW);
        }
        super::check_error(gl, "uploading the proxy boxes")
    }

    /// Draws every box inside its query, with colour and depth writes and culling off,
    /// against the depth drawn so far; then restores colour and depth writes (culling stays
    /// off) and unbinds the program.
    pub(crate) fn query(&self) {
        let gl = &self.gl;
        self.program.bind();
        // SAFETY: the vertex array holds `boxes` boxes of 8 corners and 36 indices; each
        // query is begun and ended around one draw, one at a time.
        unsafe {
            gl.disable(glow::CULL_FACE);
            gl.color_mask(false, false, false, false);
            gl.depth_mask(false);
            gl.bind_vertex_array(Some(self.vao));
            for (k, &q) in self.queries[..self.boxes].iter().enumerate() {
                gl.begin_query(glow::ANY_SAMPLES_PASSED, q);
                gl.draw_elements_base_vertex(
                    glow::TRIANGLES,
                    36,
                    glow::UNSIGNED_INT,
                    0,
                    (8 * k) as i32,
                );
                gl.end_query(glow::ANY_SAMPLES_PASSED);
            }
            gl.color_mask(true, true, true, true);
            gl.depth_mask(true);
            gl.use_program(None);
        }
    }

    /// Whether any sample of box `k` passed the depth test (waits for the result).
    pub(crate) fn passed(&self, k: usize) -> bool {
        // SAFETY: query `k` was begun and ended by `query`; QUERY_RESULT waits for it.
        unsafe {
            self.gl
                .get_query_parameter_u32(self.queries[k], glow::QUERY_RESULT)
                != 0
        }
    }
}

impl Drop for ProxyBoxes {
    fn drop(&mut self) {
        // SAFETY: created on this context, deleted once.
        unsafe {
            for &q in &self.queries {
                self.gl.delete_query(q);
            }
            self.gl.delete_buffer(self.vbo);
            self.gl.delete_buffer(self.ebo);
            self.gl.delete_vertex_array(self.vao);
        }
        super::count_objects(3 + self.queries.len(), false);
    }
}

/// How a pass writes: colour and depth writes, and the depth function (`LESS`, or
/// `LEQUAL` for the colour pass after a depth pre-pass).
pub(crate) fn set_pass(gl: &glow::Context, colour: bool, depth: bool, less_equal: bool) {
    // SAFETY: plain state calls on the current context.
    unsafe {
        gl.color_mask(colour, colour, colour, colour);
        gl.depth_mask(depth);
        gl.depth_func(if less_equal { glow::LEQUAL } else { glow::LESS });
    }
}
