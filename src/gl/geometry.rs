//! Meshes on the GPU: one vertex array with position (0), normal (1), texcoord (2),
//! colour (3).

use std::sync::Arc;

use glow::HasContext;

use crate::error::{Error, Result};
use crate::scene::mesh::Mesh;

/// A mesh uploaded as separate attribute buffers plus a `u32` index buffer.
pub(crate) struct GpuMesh {
    gl: Arc<glow::Context>,
    vao: glow::VertexArray,
    buffers: Vec<glow::Buffer>,
    index_count: i32,
    bytes: usize,
}

/// A mesh's vertex arrays as every backend uploads them: positions, the unit normals of
/// [`crate::scene::mesh::unit_normal`] (normalized in f64, so tiny and denormal normals keep their
/// direction on every driver), and texcoords and colours when the mesh has them; flat f32.
pub(super) struct VertexData {
    pub(super) positions: Vec<f32>,
    pub(super) normals: Vec<f32>,
    pub(super) texcoords: Option<Vec<f32>>,
    pub(super) colors: Option<Vec<f32>>,
}

impl VertexData {
    pub(super) fn of(mesh: &Mesh) -> Self {
        VertexData {
            positions: mesh.positions.iter().flat_map(|p| p.to_array()).collect(),
            normals: mesh
                .normals
                .iter()
                .flat_map(|&n| crate::scene::mesh::unit_normal(n).to_array())
                .collect(),
            texcoords: mesh
                .texcoords
                .as_ref()
                .map(|t| t.iter().flat_map(|t| t.to_array()).collect()),
            colors: mesh
                .colors
                .as_ref()
                .map(|c| c.iter().flat_map(|c| c.to_array()).collect()),
        }
    }
}

/// Attribute locations, as the tutorial's vertex shader declares them.
const POSITION: u32 = 0;
const NORMAL: u32 = 1;
const TEXCOORD: u32 = 2;
const COLOR: u32 = 3;

impl GpuMesh {
    /// Uploads `mesh`. Without texcoords, attribute 2 stays disabled and reads (0, 0);
    /// without colours, attribute 3 stays disabled (only USE_VERTEX_COLOR variants read it,
    /// and only meshes with colours get them).
    pub(crate) fn new(gl: &Arc<glow::Context>, mesh: &Mesh) -> Result<Self> {
        let index_count = i32::try_from(mesh.indices.len())
            .map_err(|_| Error::invalid("mesh", "more indices than OpenGL can draw at once"))?;
        // SAFETY: buffers are filled from slices of plain f32/u32 data whose lengths are
        // what the attribute pointers describe; the value owns every object it creates.
        unsafe {
            let vao = gl.create_vertex_array().map_err(Error::Gl)?;
            let mut gpu = GpuMesh {
                gl: Arc::clone(gl),
                vao,
                buffers: Vec::new(),
                index_count,
                bytes: 0,
            };
            super::count_objects(1, true);
            gl.bind_vertex_array(Some(vao));
            let data = VertexData::of(mesh);
            gpu.attribute(POSITION, 3, &data.positions)?;
            gpu.attribute(NORMAL, 3, &data.normals)?;
            if let Some(tc) = &data.texcoords {
                gpu.attribute(TEXCOORD, 2, tc)?;
            }
            if let Some(c) = &data.colors {
                gpu.attribute(COLOR, 3, c)?;
            }
            let ebo = gl.create_buffer().map_err(Error::Gl)?;
            gpu.buffers.push(ebo);
            super::count_objects(1, true);
            gl.bind_buffer(glow::ELEMENT_ARRAY_BUFFER, Some(ebo));
            let indices = bytes_of_u32(&mesh.indices);
            gl.buffer_data_u8_slice(glow::ELEMENT_ARRAY_BUFFER, indices, glow::STATIC_DRAW);
            gpu.bytes += indices.len();
            gl.bind_vertex_array(None);
            super::check_error(gl, "uploading a mesh")?;
            Ok(gpu)
        }
    }

    unsafe fn attribute(&mut self, location: u32, size: i32, data: &[f32]) -> Result<()> {
        let gl = &self.gl;
        // SAFETY: the caller has this mesh's vertex array bound.
        unsafe {
            let vbo = gl.create_buffer().map_err(Error::Gl)?;
            self.buffers.push(vbo);
            super::count_objects(1, true);
            gl.bind_buffer(glow::ARRAY_BUFFER, Some(vbo));
            let bytes = bytes_of_f32(data);
            gl.buffer_data_u8_slice(glow::ARRAY_BUFFER, bytes, glow::STATIC_DRAW);
            self.bytes += bytes.len();
            gl.enable_vertex_attrib_array(location);
            gl.vertex_attrib_pointer_f32(location, size, glow::FLOAT, false, 0, 0);
        }
        Ok(())
    }

    /// Draws every triangle with the bound program.
    pub(crate) fn draw(&self) {
        // SAFETY: the vertex array and its index buffer are alive and sized `index_count`.
        unsafe {
            self.gl.bind_vertex_array(Some(self.vao));
            self.gl
                .draw_elements(glow::TRIANGLES, self.index_count, glow::UNSIGNED_INT, 0);
        }
    }

    /// Bytes of vertex and index data held on the GPU.
    pub(crate) fn gpu_bytes(&self) -> usize {
        self.bytes
    }
}

pub(super) fn bytes_of_f32(v: &[f32]) -> &[u8] {
    // SAFETY: f32 has no padding and any byte pattern is a valid u8.
    unsafe { std::slice::from_raw_parts(v.as_ptr().cast(), std::mem::size_of_val(v)) }
}

pub(super) fn bytes_of_u32(v: &[u32]) -> &[u8] {
    // SAFETY: as above.
    unsafe { std::slice::from_raw_parts(v.as_ptr().cast(), std::mem::size_of_val(v)) }
}

impl Drop for GpuMesh {
    fn drop(&mut self) {
        // SAFETY: created on this context, deleted once.
        unsafe {
            self.gl.delete_vertex_array(self.vao);
            for &b in &self.buffers {
                self.gl.delete_buffer(b);
            }
        }
        super::count_objects(1 + self.buffers.len(), false);
    }
}
