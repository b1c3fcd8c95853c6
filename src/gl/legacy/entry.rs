//! The fixed-function entry points glow does not have: the compatibility profile's
//! enumerants, the C signatures of its functions, and [`Entry`], the table of them loaded
//! once per context through the EGL display (the error lists any the driver lacks).

use std::ffi::c_void;

use crate::error::{Error, Result};

// Enumerants of the compatibility profile (OpenGL 2.1 specification, table 6.x); glow
// carries only the core profile's.
pub(super) const MODELVIEW: u32 = 0x1700;
pub(super) const PROJECTION: u32 = 0x1701;
pub(super) const LIGHTING: u32 = 0x0B50;
pub(super) const LIGHT0: u32 = 0x4000;
pub(super) const MAX_LIGHTS: u32 = 0x0D31;
pub(super) const AMBIENT: u32 = 0x1200;
pub(super) const DIFFUSE: u32 = 0x1201;
pub(super) const SPECULAR: u32 = 0x1202;
pub(super) const POSITION: u32 = 0x1203;
pub(super) const SPOT_DIRECTION: u32 = 0x1204;
pub(super) const SPOT_EXPONENT: u32 = 0x1205;
pub(super) const SPOT_CUTOFF: u32 = 0x1206;
pub(super) const CONSTANT_ATTENUATION: u32 = 0x1207;
pub(super) const LINEAR_ATTENUATION: u32 = 0x1208;
pub(super) const QUADRATIC_ATTENUATION: u32 = 0x1209;
pub(super) const EMISSION: u32 = 0x1600;
pub(super) const SHININESS: u32 = 0x1601;
pub(super) const FRONT: u32 = 0x0404;
pub(super) const BACK: u32 = 0x0405;
pub(super) const LIGHT_MODEL_LOCAL_VIEWER: u32 = 0x0B51;
pub(super) const LIGHT_MODEL_TWO_SIDE: u32 = 0x0B52;
pub(super) const LIGHT_MODEL_AMBIENT: u32 = 0x0B53;
pub(super) const LIGHT_MODEL_COLOR_CONTROL: u32 = 0x81F8;
pub(super) const SINGLE_COLOR: u32 = 0x81F9;
pub(super) const SEPARATE_SPECULAR_COLOR: u32 = 0x81FA;
pub(super) const FLAT: u32 = 0x1D00;
pub(super) const SMOOTH: u32 = 0x1D01;
pub(super) const NORMALIZE: u32 = 0x0BA1;
pub(super) const RESCALE_NORMAL: u32 = 0x803A;
pub(super) const COLOR_MATERIAL: u32 = 0x0B57;
pub(super) const TEXTURE_2D: u32 = 0x0DE1;
pub(super) const TEXTURE_ENV: u32 = 0x2300;
pub(super) const TEXTURE_ENV_MODE: u32 = 0x2200;
pub(super) const MODULATE: u32 = 0x2100;
pub(super) const VERTEX_ARRAY: u32 = 0x8074;
pub(super) const NORMAL_ARRAY: u32 = 0x8075;
pub(super) const TEXTURE_COORD_ARRAY: u32 = 0x8078;
pub(super) const COLOR_ARRAY: u32 = 0x8076;
pub(super) const FRONT_AND_BACK: u32 = 0x0408;
pub(super) const AMBIENT_AND_DIFFUSE: u32 = 0x1602;
pub(super) const FLOAT: u32 = 0x1406;
pub(super) const POINT_SPRITE: u32 = 0x8861;
pub(super) const ALPHA_TEST: u32 = 0x0BC0;
pub(super) const GEQUAL: u32 = 0x0206;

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
pub(super) struct Entry {
    pub(super) matrix_mode: FnEnum,
    pub(super) load_matrix_f: FnPtr,
    pub(super) light_fv: FnEnumEnumPtr,
    pub(super) light_f: FnEnumEnumFloat,
    pub(super) light_model_fv: FnEnumPtr,
    pub(super) light_model_i: FnEnumInt,
    pub(super) material_fv: FnEnumEnumPtr,
    pub(super) material_f: FnEnumEnumFloat,
    pub(super) shade_model: FnEnum,
    pub(super) enable_client_state: FnEnum,
    pub(super) disable_client_state: FnEnum,
    pub(super) vertex_pointer: FnSizeTypeStridePtr,
    pub(super) normal_pointer: FnTypeStridePtr,
    pub(super) tex_coord_pointer: FnSizeTypeStridePtr,
    pub(super) tex_env_i: FnEnumEnumInt,
    pub(super) color_pointer: FnSizeTypeStridePtr,
    pub(super) color_material: FnEnumEnum,
    pub(super) color_4fv: FnPtr,
    pub(super) alpha_func: FnEnumFloat,
}

impl Entry {
    /// Loads every entry point; the error lists those the driver does not export.
    pub(super) fn load(lookup: impl Fn(&str) -> *const c_void) -> Result<Self> {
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
