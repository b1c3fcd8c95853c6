//! [`FixedFunction`]: the safe face of the fixed-function entry points (lights, materials,
//! matrices, shading and texture state), each method a thin wrapper of one or two GL calls
//! with typed arguments, and the enums those arguments take.

use std::sync::Arc;

use glow::HasContext;

use super::entry::*;
use crate::error::{Error, Result};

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

/// The safe face of the fixed-function entry points of one [`CompatContext`](super::CompatContext).
///
/// Every method is a thin wrapper of one or two GL calls; the context must be current
/// (it is, on the thread that created it). Light indices at or above
/// [`FixedFunction::max_lights`] are refused.
pub(crate) struct FixedFunction {
    pub(super) gl: Arc<glow::Context>,
    pub(super) entry: Entry,
    pub(super) max_lights: u32,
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
    /// colours enables it for its own draw, [`LegacyMesh::draw`](super::mesh::LegacyMesh::draw)).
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
    /// `glDisable(GL_TEXTURE_2D)`. The texture itself is bound with [`Texture::bind`](crate::gl::Texture::bind).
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

    /// `glEnable(cap)` or `glDisable(cap)`.
    fn set(&self, cap: u32, on: bool) {
        // SAFETY: as above (the context is current on this thread); glEnable and glDisable
        // take any enumerant and read no memory of ours: an unknown one only sets an error.
        unsafe {
            if on {
                self.gl.enable(cap);
            } else {
                self.gl.disable(cap);
            }
        }
    }
}
