//! The fixed-function pipeline: an OpenGL compatibility-profile context and the legacy
//! entry points (glLight, glMaterial, glMatrixMode, ...) that glow does not have.
//!
//! The entry points are loaded through the EGL display's `get_proc_address` and kept as
//! plain function pointers; [`FixedFunction`] wraps each call in a safe method taking typed
//! arguments, so the legacy backend (`src/backend/legacy/`) has no `unsafe`. Parameters are
//! range-checked by the caller (the backend refuses what the pipeline would refuse, with a
//! message naming the limit); any GL error left behind is reported by [`check_error`].
//!
//! [`check_error`]: CompatContext::check_error

use std::ffi::{CString, c_void};
use std::sync::Arc;

use glow::HasContext;
use glutin::api::egl::{context::PossiblyCurrentContext, device::Device, display::Display};
use glutin::context::{GlProfile, Version};
use glutin::prelude::*;

use super::context::{
    DeviceInfo, DeviceSelector, GlInfo, RawContext, create_raw, first_device, gl_info,
};
use super::geometry::{Indices, VertexData, bytes_of_vec2, bytes_of_vec3};
use crate::error::{Error, Result};
use crate::scene::mesh::Mesh;

// Enumerants of the compatibility profile (OpenGL 2.1 specification, table 6.x); glow
// carries only the core profile's.
const MODELVIEW: u32 = 0x1700;
const PROJECTION: u32 = 0x1701;
const LIGHTING: u32 = 0x0B50;
const LIGHT0: u32 = 0x4000;
const MAX_LIGHTS: u32 = 0x0D31;
const AMBIENT: u32 = 0x1200;
const DIFFUSE: u32 = 0x1201;
const SPECULAR: u32 = 0x1202;
const POSITION: u32 = 0x1203;
const SPOT_DIRECTION: u32 = 0x1204;
const SPOT_EXPONENT: u32 = 0x1205;
const SPOT_CUTOFF: u32 = 0x1206;
const CONSTANT_ATTENUATION: u32 = 0x1207;
const LINEAR_ATTENUATION: u32 = 0x1208;
const QUADRATIC_ATTENUATION: u32 = 0x1209;
const EMISSION: u32 = 0x1600;
const SHININESS: u32 = 0x1601;
const FRONT: u32 = 0x0404;
const BACK: u32 = 0x0405;
const LIGHT_MODEL_LOCAL_VIEWER: u32 = 0x0B51;
const LIGHT_MODEL_TWO_SIDE: u32 = 0x0B52;
const LIGHT_MODEL_AMBIENT: u32 = 0x0B53;
const LIGHT_MODEL_COLOR_CONTROL: u32 = 0x81F8;
const SINGLE_COLOR: u32 = 0x81F9;
const SEPARATE_SPECULAR_COLOR: u32 = 0x81FA;
const FLAT: u32 = 0x1D00;
const SMOOTH: u32 = 0x1D01;
const NORMALIZE: u32 = 0x0BA1;
const RESCALE_NORMAL: u32 = 0x803A;
const COLOR_MATERIAL: u32 = 0x0B57;
const TEXTURE_2D: u32 = 0x0DE1;
const TEXTURE_ENV: u32 = 0x2300;
const TEXTURE_ENV_MODE: u32 = 0x2200;
const MODULATE: u32 = 0x2100;
const VERTEX_ARRAY: u32 = 0x8074;
const NORMAL_ARRAY: u32 = 0x8075;
const TEXTURE_COORD_ARRAY: u32 = 0x8078;
const COLOR_ARRAY: u32 = 0x8076;
const FRONT_AND_BACK: u32 = 0x0408;
const AMBIENT_AND_DIFFUSE: u32 = 0x1602;
const FLOAT: u32 = 0x1406;
const POINT_SPRITE: u32 = 0x8861;
const ALPHA_TEST: u32 = 0x0BC0;
const GEQUAL: u32 = 0x0206;

type FnEnum = unsafe extern "system" fn(u32);
type FnEnumPtr = unsafe extern "system" fn(u32, *const f32);
type FnEnumInt = unsafe extern "system" fn(u32, i32);
type FnEnumEnumPtr = unsafe extern "system" fn(u32, u32, *const f32);
type FnEnumEnumFloat = unsafe extern "system" fn(u32, u32, f32);
type FnEnumEnumInt = unsafe extern "system" fn(u32, u32, i32);
type FnPtr = unsafe extern "system" fn(*const f32);
type FnSizeTypeStridePtr = unsafe extern "system" fn(i32, u32, i32, *const c_void);
type FnTypeStridePtr = unsafe extern "system" fn(u32, i32, *const c_void);
type FnEnumEnum = unsafe extern "system" fn(u32, u32);
type FnEnumFloat = unsafe extern "system" fn(u32, f32);

/// The fixed-function entry points, loaded once per context.
#[derive(Clone, Copy)]
struct Entry {
    matrix_mode: FnEnum,
    load_matrix_f: FnPtr,
    light_fv: FnEnumEnumPtr,
    light_f: FnEnumEnumFloat,
    light_model_fv: FnEnumPtr,
    light_model_i: FnEnumInt,
    material_fv: FnEnumEnumPtr,
    material_f: FnEnumEnumFloat,
    shade_model: FnEnum,
    enable_client_state: FnEnum,
    disable_client_state: FnEnum,
    vertex_pointer: FnSizeTypeStridePtr,
    normal_pointer: FnTypeStridePtr,
    tex_coord_pointer: FnSizeTypeStridePtr,
    tex_env_i: FnEnumEnumInt,
    color_pointer: FnSizeTypeStridePtr,
    color_material: FnEnumEnum,
    color_4fv: FnPtr,
    alpha_func: FnEnumFloat,
}

impl Entry {
    /// Loads every entry point; the error lists those the driver does not export.
    fn load(lookup: impl Fn(&str) -> *const c_void) -> Result<Self> {
        let mut missing = Vec::new();
        let mut get = |name: &'static str| {
            let p = lookup(name);
            if p.is_null() {
                missing.push(name);
            }
            p
        };
        let p = [
            get("glMatrixMode"),
            get("glLoadMatrixf"),
            get("glLightfv"),
            get("glLightf"),
            get("glLightModelfv"),
            get("glLightModeli"),
            get("glMaterialfv"),
            get("glMaterialf"),
            get("glShadeModel"),
            get("glEnableClientState"),
            get("glDisableClientState"),
            get("glVertexPointer"),
            get("glNormalPointer"),
            get("glTexCoordPointer"),
            get("glTexEnvi"),
            get("glColorPointer"),
            get("glColorMaterial"),
            get("glColor4fv"),
            get("glAlphaFunc"),
        ];
        if !missing.is_empty() {
            return Err(Error::Context(format!(
                "the driver does not export the fixed-function entry points {}",
                missing.join(", ")
            )));
        }
        // SAFETY: each pointer is non-null and was returned by the EGL display for the
        // named OpenGL function, whose C signature the target type spells out (OpenGL 2.1
        // specification, `GLAPI` calling convention = "system").
        unsafe {
            use std::mem::transmute;
            Ok(Entry {
                matrix_mode: transmute::<*const c_void, FnEnum>(p[0]),
                load_matrix_f: transmute::<*const c_void, FnPtr>(p[1]),
                light_fv: transmute::<*const c_void, FnEnumEnumPtr>(p[2]),
                light_f: transmute::<*const c_void, FnEnumEnumFloat>(p[3]),
                light_model_fv: transmute::<*const c_void, FnEnumPtr>(p[4]),
                light_model_i: transmute::<*const c_void, FnEnumInt>(p[5]),
                material_fv: transmute::<*const c_void, FnEnumEnumPtr>(p[6]),
                material_f: transmute::<*const c_void, FnEnumEnumFloat>(p[7]),
                shade_model: transmute::<*const c_void, FnEnum>(p[8]),
                enable_client_state: transmute::<*const c_void, FnEnum>(p[9]),
                disable_client_state: transmute::<*const c_void, FnEnum>(p[10]),
                vertex_pointer: transmute::<*const c_void, FnSizeTypeStridePtr>(p[11]),
                normal_pointer: transmute::<*const c_void, FnTypeStridePtr>(p[12]),
                tex_coord_pointer: transmute::<*const c_void, FnSizeTypeStridePtr>(p[13]),
                tex_env_i: transmute::<*const c_void, FnEnumEnumInt>(p[14]),
                color_pointer: transmute::<*const c_void, FnSizeTypeStridePtr>(p[15]),
                color_material: transmute::<*const c_void, FnEnumEnum>(p[16]),
                color_4fv: transmute::<*const c_void, FnPtr>(p[17]),
                alpha_func: transmute::<*const c_void, FnEnumFloat>(p[18]),
            })
        }
    }
}

/// A current, surfaceless OpenGL compatibility-profile context on one EGL device, with the
/// fixed-function entry points.
///
/// Like [`super::HeadlessContext`], it is current on the thread that created it and renders
/// into framebuffer objects. A thread has one current context: the legacy backend keeps
/// this one on a thread of its own, so that a core-profile renderer on the caller's thread
/// stays current there.
pub(crate) struct CompatContext {
    gl: Arc<glow::Context>,
    fixed: FixedFunction,
    // Dropped after `gl`; the display outlives the context by field order.
    _context: PossiblyCurrentContext,
    _display: Display,
}

impl CompatContext {
    /// Creates a compatibility-profile context on the device `selector` names.
    ///
    /// Fails with [`Error::Context`] naming each device tried and why, when no device gives
    /// a compatibility profile (a core-only driver, or OpenGL below 3.0).
    pub(crate) fn new(selector: &DeviceSelector) -> Result<Self> {
        first_device(
            selector,
            "an OpenGL compatibility-profile context, which the legacy backend needs for the \
             fixed-function pipeline",
            "use a driver with the compatibility profile (Mesa's llvmpipe has one), or another \
             backend",
            Self::on_device,
        )
    }

    fn on_device(device: &Device, _info: DeviceInfo) -> Result<Self> {
        let RawContext {
            display,
            context,
            gl,
        } = create_raw(
            device,
            GlProfile::Compatibility,
            Version::new(3, 0),
            "OpenGL compatibility-profile context",
        )?;
        let lookup = |name: &str| {
            CString::new(name).map_or(std::ptr::null(), |c| display.get_proc_address(&c))
        };
        let (major, minor, profile) = profile_of(&gl);
        check_profile(major, minor, profile)?;
        let entry = Entry::load(lookup)?;
        // SAFETY: a plain state query on the current context.
        let max_lights = unsafe { gl.get_parameter_i32(MAX_LIGHTS) }.max(0) as u32;
        let gl = Arc::new(gl);
        let fixed = FixedFunction {
            gl: Arc::clone(&gl),
            entry,
            max_lights,
        };
        let ctx = CompatContext {
            gl,
            fixed,
            _context: context,
            _display: display,
        };
        ctx.check_error("creating the compatibility-profile context")?;
        Ok(ctx)
    }

    /// The glow function table of this context (the core entry points).
    pub(crate) fn gl(&self) -> &Arc<glow::Context> {
        &self.gl
    }

    /// The fixed-function entry points of this context.
    pub(crate) fn fixed(&self) -> &FixedFunction {
        &self.fixed
    }

    /// Vendor, renderer, version and GLSL version strings.
    pub(crate) fn info(&self) -> GlInfo {
        gl_info(&self.gl)
    }

    /// Reads and clears the GL error flag, naming `what` in the error.
    pub(crate) fn check_error(&self, what: &str) -> Result<()> {
        super::check_error(&self.gl, what)
    }
}

/// `(major, minor, GL_CONTEXT_PROFILE_MASK)` of the current context (mask 0 below 3.2).
fn profile_of(gl: &glow::Context) -> (i32, i32, i32) {
    // SAFETY: plain state queries on the current context; GL_CONTEXT_PROFILE_MASK is only
    // queried where it exists (3.2 and later).
    unsafe {
        let major = gl.get_parameter_i32(glow::MAJOR_VERSION);
        let minor = gl.get_parameter_i32(glow::MINOR_VERSION);
        let mask = if (major, minor) >= (3, 2) {
            gl.get_parameter_i32(glow::CONTEXT_PROFILE_MASK)
        } else {
            0
        };
        // Drivers below 3.0 do not know GL_MAJOR_VERSION; clear the error it leaves.
        while gl.get_error() != glow::NO_ERROR {}
        (major, minor, mask)
    }
}

/// Whether a context of this version and profile mask has the fixed-function pipeline and
/// framebuffer objects: OpenGL 3.0 or 3.1 (which keep it unless forward-compatible; 3.1
/// only with GL_ARB_compatibility, which every 3.1 driver with a compatibility context
/// offers), or 3.2 and later with the compatibility profile bit.
pub(crate) fn check_profile(major: i32, minor: i32, profile_mask: i32) -> Result<()> {
    let compat = profile_mask & glow::CONTEXT_COMPATIBILITY_PROFILE_BIT as i32 != 0;
    if (major, minor) < (3, 0) {
        Err(Error::Context(format!(
            "the driver gave OpenGL {major}.{minor}; the legacy backend needs 3.0 or later \
             (framebuffer objects) with the compatibility profile"
        )))
    } else if (major, minor) >= (3, 2) && !compat {
        Err(Error::Context(format!(
            "the driver gave an OpenGL {major}.{minor} core-profile context, which has no \
             fixed-function pipeline (glLight, glMaterial, glMatrixMode); the legacy \
             backend needs the compatibility profile"
        )))
    } else {
        Ok(())
    }
}

/// The matrix stack [`FixedFunction::load_matrix`] replaces.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum MatrixMode {
    /// `GL_PROJECTION`.
    Projection,
    /// `GL_MODELVIEW`: also transforms light positions and spot directions when they are set.
    ModelView,
}

/// Which side's material [`FixedFunction::material`] sets.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Face {
    /// `GL_FRONT`.
    Front,
    /// `GL_BACK`: used for back faces under two-sided lighting.
    Back,
}

impl Face {
    fn gl(self) -> u32 {
        match self {
            Face::Front => FRONT,
            Face::Back => BACK,
        }
    }
}

/// A colour of a light or a material.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Colour {
    /// `GL_AMBIENT`.
    Ambient,
    /// `GL_DIFFUSE`.
    Diffuse,
    /// `GL_SPECULAR`.
    Specular,
    /// `GL_EMISSION` (materials only; ignored for lights).
    Emission,
}

impl Colour {
    fn gl(self) -> u32 {
        match self {
            Colour::Ambient => AMBIENT,
            Colour::Diffuse => DIFFUSE,
            Colour::Specular => SPECULAR,
            Colour::Emission => EMISSION,
        }
    }
}

/// `glShadeModel`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum ShadeModel {
    /// `GL_FLAT`: the provoking (last) vertex's colour for the whole triangle.
    Flat,
    /// `GL_SMOOTH`: colours interpolated (Gouraud).
    Smooth,
}

/// What happens to transformed normals before lighting.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum NormalHandling {
    /// Neither `GL_NORMALIZE` nor `GL_RESCALE_NORMAL` (OpenGL's default).
    None,
    /// `GL_RESCALE_NORMAL`: scaled by the modelview's uniform scale factor.
    Rescale,
    /// `GL_NORMALIZE`: normalized.
    Normalize,
}

/// The safe face of the fixed-function entry points of one [`CompatContext`].
///
/// Every method is a thin wrapper of one or two GL calls; the context must be current
/// (it is, on the thread that created it). Light indices at or above
/// [`FixedFunction::max_lights`] are refused.
pub(crate) struct FixedFunction {
    gl: Arc<glow::Context>,
    entry: Entry,
    max_lights: u32,
}

impl FixedFunction {
    /// `GL_MAX_LIGHTS` (at least 8).
    pub(crate) fn max_lights(&self) -> u32 {
        self.max_lights
    }

    fn light(&self, i: u32) -> Result<u32> {
        if i < self.max_lights {
            Ok(LIGHT0 + i)
        } else {
            Err(Error::invalid(
                "light",
                format!(
                    "the fixed-function pipeline has {} lights (GL_MAX_LIGHTS); light {i} does not exist",
                    self.max_lights
                ),
            ))
        }
    }

    // SAFETY (every call below): the context is current on this thread (it never leaves
    // the thread that created it), and every pointer passed is to a local array at least as
    // long as the parameter reads: 16 floats for a matrix, 4 for a colour or a position, 3
    // for a spot direction.

    /// `glMatrixMode(mode); glLoadMatrixf(m)` with `m` column-major.
    pub(crate) fn load_matrix(&self, mode: MatrixMode, m: &[f32; 16]) {
        let mode = match mode {
            MatrixMode::Projection => PROJECTION,
            MatrixMode::ModelView => MODELVIEW,
        };
        // SAFETY: as above.
        unsafe {
            (self.entry.matrix_mode)(mode);
            (self.entry.load_matrix_f)(m.as_ptr());
        }
    }

    /// `glLightfv(GL_LIGHTi, GL_POSITION, p)`: transformed by the current modelview matrix.
    pub(crate) fn light_position(&self, i: u32, p: [f32; 4]) -> Result<()> {
        let light = self.light(i)?;
        // SAFETY: as above.
        unsafe { (self.entry.light_fv)(light, POSITION, p.as_ptr()) };
        Ok(())
    }

    /// `glLightfv(GL_LIGHTi, GL_AMBIENT | GL_DIFFUSE | GL_SPECULAR, c)`.
    pub(crate) fn light_colour(&self, i: u32, which: Colour, c: [f32; 4]) -> Result<()> {
        let light = self.light(i)?;
        // SAFETY: as above.
        unsafe { (self.entry.light_fv)(light, which.gl(), c.as_ptr()) };
        Ok(())
    }

    /// `glLightf` of `GL_CONSTANT_`, `GL_LINEAR_` and `GL_QUADRATIC_ATTENUATION`.
    pub(crate) fn light_attenuation(&self, i: u32, k: [f32; 3]) -> Result<()> {
        let light = self.light(i)?;
        // SAFETY: as above.
        unsafe {
            (self.entry.light_f)(light, CONSTANT_ATTENUATION, k[0]);
            (self.entry.light_f)(light, LINEAR_ATTENUATION, k[1]);
            (self.entry.light_f)(light, QUADRATIC_ATTENUATION, k[2]);
        }
        Ok(())
    }

    /// `glLightfv(GL_SPOT_DIRECTION)` (transformed by the modelview's upper 3x3) and
    /// `glLightf` of `GL_SPOT_EXPONENT` and `GL_SPOT_CUTOFF` (degrees).
    pub(crate) fn light_spot(
        &self,
        i: u32,
        direction: [f32; 3],
        exponent: f32,
        cutoff_deg: f32,
    ) -> Result<()> {
        let light = self.light(i)?;
        // SAFETY: as above.
        unsafe {
            (self.entry.light_fv)(light, SPOT_DIRECTION, direction.as_ptr());
            (self.entry.light_f)(light, SPOT_EXPONENT, exponent);
            (self.entry.light_f)(light, SPOT_CUTOFF, cutoff_deg);
        }
        Ok(())
    }

    /// `glEnable` or `glDisable(GL_LIGHTi)`.
    pub(crate) fn enable_light(&self, i: u32, on: bool) -> Result<()> {
        let light = self.light(i)?;
        self.set(light, on);
        Ok(())
    }

    /// `glMaterialfv(face, GL_AMBIENT | GL_DIFFUSE | GL_SPECULAR | GL_EMISSION, c)`.
    pub(crate) fn material(&self, face: Face, which: Colour, c: [f32; 4]) {
        // SAFETY: as above.
        unsafe { (self.entry.material_fv)(face.gl(), which.gl(), c.as_ptr()) };
    }

    /// `glMaterialf(face, GL_SHININESS, s)`.
    pub(crate) fn material_shininess(&self, face: Face, s: f32) {
        // SAFETY: as above.
        unsafe { (self.entry.material_f)(face.gl(), SHININESS, s) };
    }

    /// `glLightModelfv(GL_LIGHT_MODEL_AMBIENT, c)`.
    pub(crate) fn light_model_ambient(&self, c: [f32; 4]) {
        // SAFETY: as above.
        unsafe { (self.entry.light_model_fv)(LIGHT_MODEL_AMBIENT, c.as_ptr()) };
    }

    /// `glLightModeli(GL_LIGHT_MODEL_LOCAL_VIEWER, on)`.
    pub(crate) fn light_model_local_viewer(&self, on: bool) {
        // SAFETY: as above.
        unsafe { (self.entry.light_model_i)(LIGHT_MODEL_LOCAL_VIEWER, i32::from(on)) };
    }

    /// `glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, on)`.
    pub(crate) fn light_model_two_side(&self, on: bool) {
        // SAFETY: as above.
        unsafe { (self.entry.light_model_i)(LIGHT_MODEL_TWO_SIDE, i32::from(on)) };
    }

    /// `glLightModeli(GL_LIGHT_MODEL_COLOR_CONTROL, GL_SEPARATE_SPECULAR_COLOR or
    /// GL_SINGLE_COLOR)`.
    pub(crate) fn light_model_separate_specular(&self, on: bool) {
        let v = if on {
            SEPARATE_SPECULAR_COLOR
        } else {
            SINGLE_COLOR
        };
        // SAFETY: as above.
        unsafe { (self.entry.light_model_i)(LIGHT_MODEL_COLOR_CONTROL, v as i32) };
    }

    /// `glShadeModel`.
    pub(crate) fn shade_model(&self, model: ShadeModel) {
        let mode = match model {
            ShadeModel::Flat => FLAT,
            ShadeModel::Smooth => SMOOTH,
        };
        // SAFETY: as above.
        unsafe { (self.entry.shade_model)(mode) };
    }

    /// `glColor4fv`: the current colour, which unlit geometry is drawn in (without a
    /// colour array).
    pub(crate) fn color(&self, c: [f32; 4]) {
        // SAFETY: a plain state call on the current context with a pointer to 4 floats.
        unsafe { (self.entry.color_4fv)(c.as_ptr()) }
    }

    /// `glEnable(GL_POINT_SPRITE)`: points rasterize as squares of the exact point size
    /// whose covered pixels are those with centres inside (as in a core profile), not by
    /// OpenGL 2.1's rule for non-sprite points (the size rounded to a whole number, the
    /// square aligned to the pixel grid). Texture coordinates are not replaced
    /// (`GL_COORD_REPLACE` stays off), so nothing else changes.
    pub(crate) fn point_sprites(&self) {
        self.set(POINT_SPRITE, true);
    }

    /// `glEnable` or `glDisable(GL_LIGHTING)`; `GL_COLOR_MATERIAL` is disabled (a mesh with
    /// colours enables it for its own draw, [`LegacyMesh::draw`]).
    pub(crate) fn lighting(&self, on: bool) {
        self.set(LIGHTING, on);
        self.set(COLOR_MATERIAL, false);
    }

    /// `GL_NORMALIZE` and `GL_RESCALE_NORMAL` as `mode` says.
    pub(crate) fn normals(&self, mode: NormalHandling) {
        self.set(NORMALIZE, mode == NormalHandling::Normalize);
        self.set(RESCALE_NORMAL, mode == NormalHandling::Rescale);
    }

    /// `glEnable(GL_TEXTURE_2D)` with `GL_TEXTURE_ENV_MODE = GL_MODULATE` on unit 0, or
    /// `glDisable(GL_TEXTURE_2D)`. The texture itself is bound with [`super::Texture::bind`].
    pub(crate) fn texture_modulate(&self, on: bool) {
        // SAFETY: as above.
        unsafe { self.gl.active_texture(glow::TEXTURE0) };
        self.set(TEXTURE_2D, on);
        // SAFETY: as above.
        unsafe { (self.entry.tex_env_i)(TEXTURE_ENV, TEXTURE_ENV_MODE, MODULATE as i32) };
    }

    /// `glEnable(GL_ALPHA_TEST)` with `glAlphaFunc(GL_GEQUAL, cutoff)` (a fragment is kept
    /// where its alpha after texturing is at least `cutoff`), or `glDisable(GL_ALPHA_TEST)`.
    pub(crate) fn alpha_test(&self, cutoff: Option<f32>) {
        self.set(ALPHA_TEST, cutoff.is_some());
        if let Some(c) = cutoff {
            // SAFETY: as above; the reference value is clamped to [0, 1] by GL.
            unsafe { (self.entry.alpha_func)(GEQUAL, c) };
        }
    }

    fn set(&self, cap: u32, on: bool) {
        // glEnable/glDisable take any enumerant; an unknown one only sets an error.
        unsafe {
            if on {
                self.gl.enable(cap);
            } else {
                self.gl.disable(cap);
            }
        }
    }
}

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
        let points = mesh.is_points();
        let count = if points {
            mesh.positions.len()
        } else {
            mesh.indices.len()
        };
        let index_count = i32::try_from(count)
            .map_err(|_| Error::invalid("mesh", "more indices than OpenGL can draw at once"))?;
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
                super::count_objects(1, true);
                gl.bind_buffer(target, Some(b));
                gl.buffer_data_u8_slice(target, bytes, glow::STATIC_DRAW);
                gl.bind_buffer(target, None);
            }
        }
        super::check_error(gl, "uploading a mesh for the fixed-function pipeline")?;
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
        super::count_objects(self.buffers.len(), false);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn profile_check_names_what_is_missing() {
        assert!(check_profile(4, 5, glow::CONTEXT_COMPATIBILITY_PROFILE_BIT as i32).is_ok());
        assert!(check_profile(3, 0, 0).is_ok());
        assert!(check_profile(3, 1, 0).is_ok());
        let core = check_profile(4, 5, glow::CONTEXT_CORE_PROFILE_BIT as i32)
            .unwrap_err()
            .to_string();
        assert!(
            core.contains("core-profile") && core.contains("compatibility"),
            "{core}"
        );
        let old = check_profile(2, 1, 0).unwrap_err().to_string();
        assert!(old.contains("2.1") && old.contains("3.0"), "{old}");
    }
}
