//! A window's OpenGL 3.3 core context, for the interactive viewer: glutin on a winit window
//! (GLX or EGL on X11, EGL on Wayland).
//!
//! Only the calls glutin and glow mark `unsafe` (context and surface creation, loading the
//! function table) live here; everything else in the viewer is safe code.

use std::num::NonZeroU32;
use std::sync::Arc;

use glow::HasContext;
use glutin::config::{Config, ConfigTemplateBuilder, GlConfig};
use glutin::context::{
    ContextApi, ContextAttributesBuilder, GlProfile, NotCurrentGlContext, PossiblyCurrentContext,
    Version,
};
use glutin::display::{Display, DisplayApiPreference, GlDisplay};
use glutin::surface::{GlSurface, Surface, SwapInterval, WindowSurface};
use glutin_winit::GlWindow;
use winit::event_loop::ActiveEventLoop;
use winit::platform::x11::register_xlib_error_hook;
use winit::raw_window_handle::{HasDisplayHandle, HasWindowHandle};
use winit::window::{Window, WindowAttributes};

use super::context::{GlInfo, gl_info};
use crate::error::{Error, Result};

/// A winit window with a current OpenGL 3.3 core context on its surface.
///
/// Drop every GL object made on [`WindowContext::gl`] (a [`crate::backend::opengl::Renderer`], its
/// scenes) before this value: the context goes with it.
pub(crate) struct WindowContext {
    gl: Arc<glow::Context>,
    // Field order is drop order: the surface and the context go before the window.
    surface: Surface<WindowSurface>,
    context: PossiblyCurrentContext,
    api: String,
    window: Window,
}

impl WindowContext {
    /// Creates a window with `attributes` and a current OpenGL 3.3 core context on it.
    ///
    /// The framebuffer config is 8-bit RGBA with a 24-bit depth buffer and, where the
    /// platform offers one, no multisampling: the window shows the same pixels an
    /// [`super::Framebuffer`] of the same size holds.
    pub(crate) fn new(event_loop: &ActiveEventLoop, attributes: WindowAttributes) -> Result<Self> {
        let err = |what: &str, e: &dyn std::fmt::Display| Error::Context(format!("{what}: {e}"));
        let display_handle = event_loop
            .display_handle()
            .map_err(|e| err("the window system's display handle", &e))?
            .as_raw();
        // SAFETY: the handle comes from the running event loop, whose connection outlives
        // every window and context (the viewer drops this value before leaving the loop);
        // winit's Xlib error hook is registered as GLX requires.
        let display = unsafe {
            Display::new(
                display_handle,
                DisplayApiPreference::GlxThenEgl(Box::new(register_xlib_error_hook)),
            )
        }
        .map_err(|e| err("no GLX or EGL for the window", &e))?;
        let template = ConfigTemplateBuilder::new()
            .with_alpha_size(8)
            .with_depth_size(24)
            .with_transparency(false)
            .build();
        // SAFETY: the template names no native window.
        let configs = unsafe { display.find_configs(template) }
            .map_err(|e| err("no framebuffer config for the window", &e))?;
        let config = pick_config(configs).ok_or_else(|| {
            Error::Context(format!(
                "{} offers no RGBA8 framebuffer config with a depth buffer",
                display.version_string()
            ))
        })?;
        let window = glutin_winit::finalize_window(event_loop, attributes, &config)
            .map_err(|e| err("creating the window", &e))?;
        let handle = window
            .window_handle()
            .map_err(|e| err("the window's handle", &e))?
            .as_raw();
        let attributes = ContextAttributesBuilder::new()
            .with_profile(GlProfile::Core)
            .with_context_api(ContextApi::OpenGl(Some(Version::new(3, 3))))
            .build(Some(handle));
        // SAFETY: the config comes from this display, and the window behind `handle` lives
        // in the returned value for as long as the context.
        let context = unsafe { display.create_context(&config, &attributes) }
            .map_err(|e| err("OpenGL 3.3 core context for the window", &e))?;
        let surface_attributes = window
            .build_surface_attributes(Default::default())
            .map_err(|e| err("the window surface's attributes", &e))?;
        // SAFETY: the attributes name this window, which outlives the surface (field order).
        let surface = unsafe { display.create_window_surface(&config, &surface_attributes) }
            .map_err(|e| err("the window surface", &e))?;
        let context = context
            .make_current(&surface)
            .map_err(|e| err("making the window's context current", &e))?;
        // Vsync where the platform has it; a platform without it is not an error.
        let _ = surface.set_swap_interval(&context, SwapInterval::Wait(NonZeroU32::MIN));
        // SAFETY: the context is current on this thread; the display returns its entry
        // points (null for unknown names, which glow tolerates until they are called).
        let gl =
            unsafe { glow::Context::from_loader_function_cstr(|s| display.get_proc_address(s)) };
        super::state::load_point_size(|name| {
            std::ffi::CString::new(name).map_or(std::ptr::null(), |c| display.get_proc_address(&c))
        })
        .map_err(|e| err("loading glPointSize", &e))?;
        // SAFETY: plain state queries on the current context.
        let version = unsafe {
            (
                gl.get_parameter_i32(glow::MAJOR_VERSION),
                gl.get_parameter_i32(glow::MINOR_VERSION),
            )
        };
        if version < (3, 3) {
            return Err(Error::Context(format!(
                "the window's driver gave OpenGL {}.{}, not 3.3",
                version.0, version.1
            )));
        }
        Ok(WindowContext {
            gl: Arc::new(gl),
            surface,
            context,
            api: display.version_string(),
            window,
        })
    }

    /// The glow function table of the window's context.
    pub(crate) fn gl(&self) -> &Arc<glow::Context> {
        &self.gl
    }

    /// The window.
    pub(crate) fn window(&self) -> &Window {
        &self.window
    }

    /// The platform API the context came from, such as `GLX 1.4` or `EGL 1.5`.
    pub(crate) fn api(&self) -> &str {
        &self.api
    }

    /// Vendor, renderer, version and GLSL version strings of the window's context.
    pub(crate) fn info(&self) -> GlInfo {
        gl_info(&self.gl)
    }

    /// Resizes the surface to `width x height` (ignored when either is zero).
    pub(crate) fn resize(&self, width: u32, height: u32) {
        if let (Some(w), Some(h)) = (NonZeroU32::new(width), NonZeroU32::new(height)) {
            self.surface.resize(&self.context, w, h);
        }
    }

    /// Presents the frame drawn into the default framebuffer.
    pub(crate) fn swap_buffers(&self) -> Result<()> {
        self.surface
            .swap_buffers(&self.context)
            .map_err(|e| Error::Context(format!("presenting the frame: {e}")))
    }
}

/// Prefers a single-sampled config with a 24-bit (or deeper) depth buffer; `None` when the
/// list is empty.
fn pick_config(configs: impl Iterator<Item = Config>) -> Option<Config> {
    let score = |c: &Config| {
        (
            c.num_samples() == 0,
            c.depth_size() >= 24,
            c.alpha_size() >= 8,
        )
    };
    let mut best: Option<Config> = None;
    for c in configs {
        if best.as_ref().is_none_or(|b| score(&c) > score(b)) {
            best = Some(c);
        }
    }
    best
}
