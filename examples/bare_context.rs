//! The floor of a headless render's start-up: a program that only creates an OpenGL 3.3
//! core context on the first EGL device (surfaceless, as `blinn-phong render` does), makes
//! it current, asks for GL_RENDERER and exits. `scripts/cold-start.sh` times it against
//! `blinn-phong render` in one run:
//!
//!     cargo run --release --example bare_context

use std::ffi::CString;
use std::process::ExitCode;

use glow::HasContext;
use glutin::api::egl::{device::Device, display::Display};
use glutin::config::{ConfigSurfaceTypes, ConfigTemplateBuilder};
use glutin::context::{ContextApi, ContextAttributesBuilder, GlProfile, Version};
use glutin::prelude::*;

fn main() -> ExitCode {
    match bare_context() {
        Ok(renderer) => {
            println!("{renderer}");
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("bare_context: {e}");
            ExitCode::FAILURE
        }
    }
}

fn bare_context() -> Result<String, String> {
    let device = Device::query_devices()
        .map_err(|e| format!("EGL devices: {e}"))?
        .next()
        .ok_or("EGL lists no devices")?;
    // SAFETY: the device comes from EGL's own list; the display lives until we return.
    let display = unsafe { Display::with_device(&device, None) }.map_err(|e| e.to_string())?;
    let template = ConfigTemplateBuilder::new()
        .with_surface_type(ConfigSurfaceTypes::empty())
        .with_api(glutin::config::Api::OPENGL)
        .build();
    // SAFETY: a valid template without a native window.
    let config = unsafe { display.find_configs(template) }
        .map_err(|e| e.to_string())?
        .next()
        .ok_or("no surfaceless EGL config")?;
    let attributes = ContextAttributesBuilder::new()
        .with_profile(GlProfile::Core)
        .with_context_api(ContextApi::OpenGl(Some(Version::new(3, 3))))
        .build(None);
    // SAFETY: the config belongs to this display; no window handle is involved.
    let _context = unsafe { display.create_context(&config, &attributes) }
        .map_err(|e| e.to_string())?
        .make_current_surfaceless()
        .map_err(|e| e.to_string())?;
    // SAFETY: the context is current on this thread; the loader returns its entry points.
    let gl = unsafe {
        glow::Context::from_loader_function(|name| {
            CString::new(name).map_or(std::ptr::null(), |c| display.get_proc_address(&c))
        })
    };
    // SAFETY: a plain string query on the current context.
    Ok(unsafe { gl.get_parameter_string(glow::RENDERER) })
}
