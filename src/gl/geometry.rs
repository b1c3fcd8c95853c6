//! Meshes on the GPU: one vertex array with position (0), normal (1), texcoord (2),
//! colour (3).

use std::borrow::Cow;
use std::sync::Arc;

use glam::{Vec2, Vec3};
use glow::HasContext;

use crate::error::{Error, Result};
use crate::scene::mesh::Mesh;

/// A mesh uploaded as separate attribute buffers plus an index buffer of 16-bit indices
/// when every index fits, 32-bit otherwise; a point cloud without an index buffer.
pub(crate) struct GpuMesh {
    gl: Arc<glow::Context>,
    vao: glow::VertexArray,
    buffers: Vec<glow::Buffer>,
    /// Indices drawn (triangles), or points (a point cloud, `points`).
    index_count: i32,
    index_type: u32,
    /// Drawn as `GL_POINTS` (every vertex, in order) rather than indexed triangles.
    points: bool,
    bytes: usize,
}

/// A mesh's vertex arrays as every backend uploads them: positions, the unit normals of
/// [`crate::scene::mesh::unit_normal`] (normalized in f64, so tiny and denormal normals keep
/// their direction on every driver), and texcoords and colours when the mesh has them.
/// Borrowed from the mesh where they need no change: only normals that are not already
/// unit vectors as `unit_normal` gives them are copied.
pub(super) struct VertexData<'a> {
    pub(super) positions: &'a [Vec3],
    pub(super) normals: Cow<'a, [Vec3]>,
    pub(super) texcoords: Option<&'a [Vec2]>,
    pub(super) colors: Option<&'a [Vec3]>,
}

impl<'a> VertexData<'a> {
    pub(super) fn of(mesh: &'a Mesh) -> Self {
        let unit = crate::scene::mesh::unit_normal;
        let normals = if mesh.normals.iter().all(|&n| unit(n) == n) {
            Cow::Borrowed(mesh.normals.as_slice())
        } else {
            Cow::Owned(mesh.normals.iter().map(|&n| unit(n)).collect())
        };
        VertexData {
            positions: &mesh.positions,
            normals,
            texcoords: mesh.texcoords.as_deref(),
            colors: mesh.colors.as_deref(),
        }
    }
}

/// A mesh's indices as uploaded: 16-bit when the mesh has at most 65,536 vertices (half
/// the memory and bandwidth), 32-bit otherwise.
pub(super) enum Indices<'a> {
    U16(Vec<u16>),
    U32(&'a [u32]),
}

impl<'a> Indices<'a> {
    pub(super) fn of(mesh: &'a Mesh) -> Self {
        if mesh.positions.len() <= 1 << 16 {
            Indices::U16(mesh.indices.iter().map(|&i| i as u16).collect())
        } else {
            Indices::U32(&mesh.indices)
        }
    }

    pub(super) fn bytes(&self) -> &[u8] {
        match self {
            Indices::U16(v) => bytes_of_u16(v),
            Indices::U32(v) => bytes_of_u32(v),
        }
    }

    /// `GL_UNSIGNED_SHORT` or `GL_UNSIGNED_INT`.
    pub(super) fn gl_type(&self) -> u32 {
        match self {
            Indices::U16(_) => glow::UNSIGNED_SHORT,
            Indices::U32(_) => glow::UNSIGNED_INT,
        }
    }
}

/// Whether `mesh` is drawn as points, and how many vertices (a point cloud's) or indices
/// (a triangle mesh's) one draw call takes: refused where GL's `GLsizei` cannot count them.
pub(super) fn draw_count(mesh: &Mesh) -> Result<(bool, i32)> {
    let points = mesh.is_points();
    let count = if points {
        mesh.positions.len()
    } else {
        mesh.indices.len()
    };
    let count = i32::try_from(count)
        .map_err(|_| Error::invalid("mesh", "more indices than OpenGL can draw at once"))?;
    Ok((points, count))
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
        let (points, index_count) = draw_count(mesh)?;
        let indices = Indices::of(mesh);
        // SAFETY: buffers are filled from slices of plain f32/u16/u32 data whose lengths are
        // what the attribute pointers describe; the value owns every object it creates.
        unsafe {
            let vao = gl.create_vertex_array().map_err(Error::Gl)?;
            let mut gpu = GpuMesh {
                gl: Arc::clone(gl),
                vao,
                buffers: Vec::new(),
                index_count,
                index_type: indices.gl_type(),
                points,
                bytes: 0,
            };
            super::count_objects(1, true);
            gl.bind_vertex_array(Some(vao));
            let data = VertexData::of(mesh);
            gpu.attribute(POSITION, 3, bytes_of_vec3(data.positions))?;
            gpu.attribute(NORMAL, 3, bytes_of_vec3(&data.normals))?;
            if let Some(tc) = data.texcoords {
                gpu.attribute(TEXCOORD, 2, bytes_of_vec2(tc))?;
            }
            if let Some(c) = data.colors {
                gpu.attribute(COLOR, 3, bytes_of_vec3(c))?;
            }
            if !points {
                let ebo = gl.create_buffer().map_err(Error::Gl)?;
                gpu.buffers.push(ebo);
                super::count_objects(1, true);
                gl.bind_buffer(glow::ELEMENT_ARRAY_BUFFER, Some(ebo));
                let bytes = indices.bytes();
                gl.buffer_data_u8_slice(glow::ELEMENT_ARRAY_BUFFER, bytes, glow::STATIC_DRAW);
                gpu.bytes += bytes.len();
            }
            gl.bind_vertex_array(None);
            super::check_error(gl, "uploading a mesh")?;
            Ok(gpu)
        }
    }

    unsafe fn attribute(&mut self, location: u32, size: i32, bytes: &[u8]) -> Result<()> {
        let gl = &self.gl;
        // SAFETY: the caller has this mesh's vertex array bound.
        unsafe {
            let vbo = gl.create_buffer().map_err(Error::Gl)?;
            self.buffers.push(vbo);
            super::count_objects(1, true);
            gl.bind_buffer(glow::ARRAY_BUFFER, Some(vbo));
            gl.buffer_data_u8_slice(glow::ARRAY_BUFFER, bytes, glow::STATIC_DRAW);
            self.bytes += bytes.len();
            gl.enable_vertex_attrib_array(location);
            gl.vertex_attrib_pointer_f32(location, size, glow::FLOAT, false, 0, 0);
        }
        Ok(())
    }

    /// Draws every triangle with the bound program; a point cloud's every vertex as a
    /// point (`GL_POINTS`, of the size [`super::FrameState`] set).
    pub(crate) fn draw(&self) {
        // SAFETY: the vertex array and its index buffer are alive and sized `index_count`
        // (a point cloud's attribute buffers hold `index_count` vertices).
        unsafe {
            self.gl.bind_vertex_array(Some(self.vao));
            if self.points {
                self.gl.draw_arrays(glow::POINTS, 0, self.index_count);
            } else {
                self.gl
                    .draw_elements(glow::TRIANGLES, self.index_count, self.index_type, 0);
            }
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

pub(super) fn bytes_of_u16(v: &[u16]) -> &[u8] {
    // SAFETY: as above.
    unsafe { std::slice::from_raw_parts(v.as_ptr().cast(), std::mem::size_of_val(v)) }
}

// glam's `Vec2` and `Vec3` are `#[repr(C)]` structs of 2 and 3 f32s, without padding.
const _: () = assert!(std::mem::size_of::<Vec3>() == 12 && std::mem::align_of::<Vec3>() == 4);
const _: () = assert!(std::mem::size_of::<Vec2>() == 8 && std::mem::align_of::<Vec2>() == 4);

/// The f32s of `v`, as bytes, with no copy.
pub(super) fn bytes_of_vec3(v: &[Vec3]) -> &[u8] {
    // SAFETY: Vec3 is three f32s without padding (asserted above); any byte is a valid u8.
    unsafe { std::slice::from_raw_parts(v.as_ptr().cast(), std::mem::size_of_val(v)) }
}

/// The f32s of `v`, as bytes, with no copy.
pub(super) fn bytes_of_vec2(v: &[Vec2]) -> &[u8] {
    // SAFETY: as for `bytes_of_vec3`.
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
