//! [`LegacyMesh`]: a mesh in buffer objects drawn through the fixed-function vertex arrays
//! (with `GL_COLOR_MATERIAL` for vertex colours), deleting its buffers on drop.

use std::sync::Arc;

use glow::HasContext;

use super::super::geometry::{Indices, VertexData, bytes_of_vec2, bytes_of_vec3, draw_count};
use super::FixedFunction;
use super::entry::{
    AMBIENT_AND_DIFFUSE, COLOR_ARRAY, COLOR_MATERIAL, FLOAT, FRONT_AND_BACK, NORMAL_ARRAY,
    TEXTURE_COORD_ARRAY, VERTEX_ARRAY,
};
use crate::error::{Error, Result};
use crate::scene::mesh::Mesh;

/// A mesh in buffer objects, drawn through the fixed-function vertex arrays
/// (`glVertexPointer`, `glNormalPointer`, `glTexCoordPointer`, `glColorPointer`) with
/// `u32` indices.
pub(crate) struct LegacyMesh {
    gl: Arc<glow::Context>,
    /// Positions, normals, indices, then texcoords and colours when the mesh has them.
    buffers: Vec<glow::Buffer>,
    /// Where in `buffers` the texcoords and the colours are.
    texcoords: Option<usize>,
    colors: Option<usize>,
    index_count: i32,
    /// `GL_UNSIGNED_SHORT` or `GL_UNSIGNED_INT` ([`Indices`]).
    index_type: u32,
    /// A point cloud: `index_count` vertices drawn as `GL_POINTS` (its index buffer is
    /// empty).
    points: bool,
}

const POSITIONS: usize = 0;
const NORMALS: usize = 1;
const INDICES: usize = 2;

impl LegacyMesh {
    /// Uploads `mesh`. Without texcoords the texcoord array stays disabled and the current
    /// texture coordinate, (0, 0, 0, 1), applies.
    pub(crate) fn new(gl: &Arc<glow::Context>, mesh: &Mesh) -> Result<Self> {
        let (points, index_count) = draw_count(mesh)?;
        // The arrays every backend uploads (unit normals included).
        let VertexData {
            positions,
            normals,
            texcoords,
            colors,
        } = VertexData::of(mesh);
        let mut out = LegacyMesh {
            gl: Arc::clone(gl),
            buffers: Vec::with_capacity(5),
            texcoords: None,
            colors: None,
            index_count,
            index_type: glow::UNSIGNED_INT,
            points,
        };
        let indices = Indices::of(mesh);
        out.index_type = indices.gl_type();
        let mut data = vec![
            (glow::ARRAY_BUFFER, bytes_of_vec3(positions)),
            (glow::ARRAY_BUFFER, bytes_of_vec3(&normals)),
            (glow::ELEMENT_ARRAY_BUFFER, indices.bytes()),
        ];
        if let Some(t) = texcoords {
            out.texcoords = Some(data.len());
            data.push((glow::ARRAY_BUFFER, bytes_of_vec2(t)));
        }
        if let Some(c) = colors {
            out.colors = Some(data.len());
            data.push((glow::ARRAY_BUFFER, bytes_of_vec3(c)));
        }
        for (target, bytes) in data {
            // SAFETY: a new buffer is filled from a byte slice of exactly its length; the
            // value owns it from here on (and deletes it on any early return).
            unsafe {
                let b = gl.create_buffer().map_err(Error::Gl)?;
                out.buffers.push(b);
                super::super::count_objects(1, true);
                gl.bind_buffer(target, Some(b));
                gl.buffer_data_u8_slice(target, bytes, glow::STATIC_DRAW);
                gl.bind_buffer(target, None);
            }
        }
        super::super::check_error(gl, "uploading a mesh for the fixed-function pipeline")?;
        Ok(out)
    }

    /// Draws every triangle (a point cloud's every vertex, as points) through the vertex,
    /// normal and texcoord arrays; a mesh with
    /// colours draws them through the colour array with `GL_COLOR_MATERIAL` enabled and
    /// `glColorMaterial(GL_FRONT_AND_BACK, GL_AMBIENT_AND_DIFFUSE)` (both disabled again
    /// after the draw, so the next object's `glMaterial` holds).
    pub(crate) fn draw(&self, fixed: &FixedFunction) {
        let gl = &self.gl;
        let e = &fixed.entry;
        let b = &self.buffers;
        // SAFETY: every array points at offset 0 of a live buffer bound to GL_ARRAY_BUFFER
        // when its pointer is set; the index buffer holds `index_count` indices of `index_type` that
        // address only vertices of these buffers (`Mesh::validate`).
        unsafe {
            gl.bind_vertex_array(None);
            gl.bind_buffer(glow::ARRAY_BUFFER, Some(b[POSITIONS]));
            (e.enable_client_state)(VERTEX_ARRAY);
            (e.vertex_pointer)(3, FLOAT, 0, std::ptr::null());
            gl.bind_buffer(glow::ARRAY_BUFFER, Some(b[NORMALS]));
            (e.enable_client_state)(NORMAL_ARRAY);
            (e.normal_pointer)(FLOAT, 0, std::ptr::null());
            match self.texcoords {
                Some(t) => {
                    gl.bind_buffer(glow::ARRAY_BUFFER, Some(b[t]));
                    (e.enable_client_state)(TEXTURE_COORD_ARRAY);
                    (e.tex_coord_pointer)(2, FLOAT, 0, std::ptr::null());
                }
                None => (e.disable_client_state)(TEXTURE_COORD_ARRAY),
            }
            if let Some(c) = self.colors {
                gl.bind_buffer(glow::ARRAY_BUFFER, Some(b[c]));
                (e.color_material)(FRONT_AND_BACK, AMBIENT_AND_DIFFUSE);
                gl.enable(COLOR_MATERIAL);
                (e.enable_client_state)(COLOR_ARRAY);
                (e.color_pointer)(3, FLOAT, 0, std::ptr::null());
            }
            if self.points {
                gl.draw_arrays(glow::POINTS, 0, self.index_count);
            } else {
                gl.bind_buffer(glow::ELEMENT_ARRAY_BUFFER, Some(b[INDICES]));
                gl.draw_elements(glow::TRIANGLES, self.index_count, self.index_type, 0);
            }
            gl.bind_buffer(glow::ELEMENT_ARRAY_BUFFER, None);
            gl.bind_buffer(glow::ARRAY_BUFFER, None);
            (e.disable_client_state)(VERTEX_ARRAY);
            (e.disable_client_state)(NORMAL_ARRAY);
            (e.disable_client_state)(TEXTURE_COORD_ARRAY);
            (e.disable_client_state)(COLOR_ARRAY);
            gl.disable(COLOR_MATERIAL);
        }
    }
}

impl Drop for LegacyMesh {
    fn drop(&mut self) {
        // SAFETY: created on this context, deleted once.
        unsafe {
            for &b in &self.buffers {
                self.gl.delete_buffer(b);
            }
        }
        super::super::count_objects(self.buffers.len(), false);
    }
}
