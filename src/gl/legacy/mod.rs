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
//!
//! The parts: [`entry`] holds the compatibility profile's enumerants and loads its entry
//! points, [`fixed`] wraps them in [`FixedFunction`]'s safe methods, [`mesh`] uploads and
//! draws a [`LegacyMesh`] through the fixed-function vertex arrays; this file creates the
//! context and checks its profile.

mod entry;
mod fixed;
mod mesh;

use std::ffi::CString;
use std::sync::Arc;

use glow::HasContext;
use glutin::api::egl::{context::PossiblyCurrentContext, device::Device, display::Display};
use glutin::context::{GlProfile, Version};
use glutin::prelude::*;

use self::entry::{Entry, MAX_LIGHTS};
pub(crate) use self::fixed::{Colour, Face, FixedFunction, MatrixMode, NormalHandling, ShadeModel};
pub(crate) use self::mesh::LegacyMesh;
use super::context::{
    DeviceInfo, DeviceSelector, GlInfo, RawContext, create_raw, first_device, gl_info,
};
use crate::error::{Error, Result};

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
