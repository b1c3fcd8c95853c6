//! The headless OpenGL context: an EGL device display, no surface, OpenGL 3.3 core.
//!
//! Device choice: a hardware device when one is present, else Mesa's software device
//! (`EGL_MESA_device_software`, llvmpipe). [`DeviceSelector`] picks one explicitly, from
//! `--device` or the `BLINN_PHONG_DEVICE` environment variable.

use std::ffi::CString;
use std::num::NonZeroU32;
use std::sync::Arc;

use glow::HasContext;
use glutin::api::egl::{context::PossiblyCurrentContext, device::Device, display::Display};
use glutin::config::{ConfigSurfaceTypes, ConfigTemplateBuilder};
use glutin::context::{ContextApi, ContextAttributesBuilder, GlProfile, Version};
use glutin::prelude::*;

use crate::error::{Error, Result};

/// The environment variable that selects a device when `--device` is not given.
pub const DEVICE_ENV: &str = "BLINN_PHONG_DEVICE";

/// The Debian packages that provide headless EGL and Mesa's drivers.
const PACKAGES_HINT: &str = "install the Debian packages libegl1, libegl-mesa0 and libgl1-mesa-dri";

/// Which EGL device to render on.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub enum DeviceSelector {
    /// The first hardware device whose context can be created, else the software device.
    #[default]
    Auto,
    /// Mesa's software device (llvmpipe).
    Software,
    /// The first device that is not a software device.
    Hardware,
    /// The device at this index of `blinn-phong info`'s list.
    Index(usize),
    /// The device whose name, vendor or DRM node path contains this text.
    Name(String),
}

impl DeviceSelector {
    /// Parses `auto`, `software`, `hardware`, an index, or a name fragment.
    pub fn parse(text: &str) -> Self {
        match text.trim() {
            "" | "auto" => DeviceSelector::Auto,
            "software" | "sw" => DeviceSelector::Software,
            "hardware" | "hw" | "gpu" => DeviceSelector::Hardware,
            t => match t.parse() {
                Ok(i) => DeviceSelector::Index(i),
                Err(_) => DeviceSelector::Name(t.to_owned()),
            },
        }
    }

    /// `--device` if given, else `BLINN_PHONG_DEVICE`, else [`DeviceSelector::Auto`].
    pub fn from_flag_or_env(flag: Option<&str>) -> Self {
        match flag {
            Some(f) => Self::parse(f),
            None => std::env::var(DEVICE_ENV)
                .map(|v| Self::parse(&v))
                .unwrap_or_default(),
        }
    }
}

impl std::fmt::Display for DeviceSelector {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            DeviceSelector::Auto => f.write_str("auto"),
            DeviceSelector::Software => f.write_str("software"),
            DeviceSelector::Hardware => f.write_str("hardware"),
            DeviceSelector::Index(i) => write!(f, "{i}"),
            DeviceSelector::Name(n) => write!(f, "{n:?}"),
        }
    }
}

/// What EGL says about one device.
#[derive(Clone, Debug)]
pub(crate) struct DeviceInfo {
    /// Position in EGL's device list.
    pub index: usize,
    /// The device's name, when EGL reports one.
    pub name: Option<String>,
    /// The device's vendor, when EGL reports one.
    pub vendor: Option<String>,
    /// The DRM render node, when the device has one.
    pub render_node: Option<String>,
    /// The device's EGL extensions, sorted.
    pub extensions: Vec<String>,
}

impl DeviceInfo {
    fn new(index: usize, device: &Device) -> Self {
        let mut extensions: Vec<String> =
            device.extensions().iter().map(|e| e.to_string()).collect();
        extensions.sort();
        DeviceInfo {
            index,
            name: device.name().map(str::to_owned),
            vendor: device.vendor().map(str::to_owned),
            render_node: device
                .drm_render_device_node_path()
                .map(|p| p.display().to_string()),
            extensions,
        }
    }

    /// Whether this is Mesa's software rasterizer.
    pub(crate) fn is_software(&self) -> bool {
        self.extensions
            .iter()
            .any(|e| e == "EGL_MESA_device_software")
    }

    /// A short human description: index, kind, name or node.
    pub(crate) fn describe(&self) -> String {
        let kind = if self.is_software() {
            "software"
        } else {
            "hardware"
        };
        let label = self
            .name
            .as_deref()
            .or(self.render_node.as_deref())
            .unwrap_or("unnamed");
        format!("device {} ({kind}): {label}", self.index)
    }

    fn matches(&self, fragment: &str) -> bool {
        [&self.name, &self.vendor, &self.render_node]
            .into_iter()
            .flatten()
            .any(|s| s.contains(fragment))
    }
}

/// The strings the driver reports once a context is current.
#[derive(Clone, Debug)]
pub struct GlInfo {
    /// `GL_VENDOR`.
    pub vendor: String,
    /// `GL_RENDERER`.
    pub renderer: String,
    /// `GL_VERSION`.
    pub version: String,
    /// `GL_SHADING_LANGUAGE_VERSION`.
    pub glsl_version: String,
}

fn query_devices() -> Result<Vec<Device>> {
    Device::query_devices().map(|d| d.collect()).map_err(|e| {
        Error::Context(format!(
            "EGL device enumeration is unavailable ({e}); {PACKAGES_HINT}"
        ))
    })
}

/// Lists the EGL devices with their extensions.
pub(crate) fn list_devices() -> Result<Vec<DeviceInfo>> {
    Ok(query_devices()?
        .iter()
        .enumerate()
        .map(|(i, d)| DeviceInfo::new(i, d))
        .collect())
}

/// A current, surfaceless OpenGL 3.3 core context on one EGL device.
///
/// Rendering goes into framebuffer objects (see [`super::Framebuffer`]). The context is
/// current on the thread that created it; the type is neither `Send` nor `Sync`.
pub(crate) struct HeadlessContext {
    gl: Arc<glow::Context>,
    device: DeviceInfo,
    // Dropped after `gl`; the display outlives the context by field order.
    _context: PossiblyCurrentContext,
    _display: Display,
}

impl HeadlessContext {
    /// Creates a context on the device `selector` names, requesting OpenGL 3.3 core.
    pub(crate) fn new(selector: &DeviceSelector) -> Result<Self> {
        first_device(
            selector,
            "an OpenGL 3.3 core context",
            PACKAGES_HINT,
            Self::on_device,
        )
    }

    fn on_device(device: &Device, info: DeviceInfo) -> Result<Self> {
        let raw = create_raw(
            device,
            GlProfile::Core,
            Version::new(3, 3),
            "OpenGL 3.3 core context",
        )?;
        let ctx = HeadlessContext {
            gl: Arc::new(raw.gl),
            device: info,
            _context: raw.context,
            _display: raw.display,
        };
        let (major, minor) = ctx.version();
        if (major, minor) < (3, 3) {
            return Err(Error::Context(format!(
                "the driver gave OpenGL {major}.{minor}, not 3.3"
            )));
        }
        Ok(ctx)
    }

    /// The glow function table of this context.
    pub(crate) fn gl(&self) -> &Arc<glow::Context> {
        &self.gl
    }

    /// The device the context runs on.
    pub(crate) fn device(&self) -> &DeviceInfo {
        &self.device
    }

    /// The OpenGL version the driver gave, as (major, minor).
    #[allow(unsafe_code)]
    pub(crate) fn version(&self) -> (i32, i32) {
        // SAFETY: plain state queries on the current context.
        unsafe {
            (
                self.gl.get_parameter_i32(glow::MAJOR_VERSION),
                self.gl.get_parameter_i32(glow::MINOR_VERSION),
            )
        }
    }

    /// Vendor, renderer, version and GLSL version strings.
    pub(crate) fn info(&self) -> GlInfo {
        gl_info(&self.gl)
    }
}

/// Vendor, renderer, version and GLSL version strings of the current context.
#[allow(unsafe_code)]
pub(crate) fn gl_info(gl: &glow::Context) -> GlInfo {
    // SAFETY: plain string queries on the current context.
    unsafe {
        GlInfo {
            vendor: gl.get_parameter_string(glow::VENDOR),
            renderer: gl.get_parameter_string(glow::RENDERER),
            version: gl.get_parameter_string(glow::VERSION),
            glsl_version: gl.get_parameter_string(glow::SHADING_LANGUAGE_VERSION),
        }
    }
}

/// The EGL displays this process opened, each with the addresses of its `eglMakeCurrent`
/// and `eglTerminate`: [`terminate_displays`] ends them when the process is done.
static OPENED: std::sync::Mutex<Vec<Opened>> = std::sync::Mutex::new(Vec::new());

/// One opened display and the two EGL entry points that end it, as addresses.
#[derive(Clone, Copy)]
struct Opened {
    display: usize,
    make_current: usize,
    terminate: usize,
}

/// Records `display` with its `eglMakeCurrent` and `eglTerminate` for
/// [`terminate_displays`], once.
fn remember(display: &Display) {
    use glutin::display::{AsRawDisplay, RawDisplay};
    #[allow(irrefutable_let_patterns)]
    let RawDisplay::Egl(raw) = display.raw_display() else {
        return;
    };
    let make_current = display.get_proc_address(c"eglMakeCurrent");
    let terminate = display.get_proc_address(c"eglTerminate");
    if raw.is_null() || terminate.is_null() || make_current.is_null() {
        return;
    }
    let mut opened = OPENED
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner);
    if !opened.iter().any(|o| o.display == raw as usize) {
        opened.push(Opened {
            display: raw as usize,
            make_current: make_current as usize,
            terminate: terminate as usize,
        });
    }
}

/// Terminates every EGL display this process opened. Mesa writes its shader cache from a
/// thread of its own, and destroying a display's screen waits for that thread: a process
/// that ends at once (`_exit`, as the command line does) would otherwise lose the entries
/// still queued, and the next run would compile those shaders again. A context current on
/// this thread keeps its display's resources alive through `eglTerminate` (EGL 1.5,
/// section 3.2), so it is released first (`eglMakeCurrent` with no context). Call it only
/// when the process is done with OpenGL: every context of a display ends with it.
#[allow(unsafe_code)]
pub fn terminate_displays() {
    let opened = std::mem::take(
        &mut *OPENED
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner),
    );
    type MakeCurrent = extern "system" fn(
        *const std::ffi::c_void,
        *const std::ffi::c_void,
        *const std::ffi::c_void,
        *const std::ffi::c_void,
    ) -> u32;
    type Terminate = extern "system" fn(*const std::ffi::c_void) -> u32;
    let none = std::ptr::null::<std::ffi::c_void>();
    for o in opened {
        // SAFETY: the addresses are those eglGetProcAddress gave for eglMakeCurrent and
        // eglTerminate, whose signatures these are (EGL_NO_SURFACE and EGL_NO_CONTEXT are
        // null); `display` is a display that EGL gave this process. The caller uses no
        // context afterwards.
        unsafe {
            let make_current: MakeCurrent = std::mem::transmute(o.make_current);
            let terminate: Terminate = std::mem::transmute(o.terminate);
            let display = o.display as *const std::ffi::c_void;
            make_current(display, none, none, none);
            terminate(display);
        }
    }
}

/// A current, surfaceless context on one device, as EGL made it: the display, the context
/// and its glow function table. Each context type (core, compatibility) wraps one.
pub(crate) struct RawContext {
    pub(crate) display: Display,
    pub(crate) context: PossiblyCurrentContext,
    pub(crate) gl: glow::Context,
}

/// Creates a surfaceless `profile` context of at least `version` on `device` and makes it
/// current on this thread; `what` names it in errors.
#[allow(unsafe_code)]
pub(crate) fn create_raw(
    device: &Device,
    profile: GlProfile,
    version: Version,
    what: &str,
) -> Result<RawContext> {
    let ctx_err = |what: &str, e: glutin::error::Error| Error::Context(format!("{what}: {e}"));
    // SAFETY: the device comes from EGL's own list and outlives this call; the display
    // is kept alive by the returned value for as long as the context.
    let display =
        unsafe { Display::with_device(device, None) }.map_err(|e| ctx_err("EGL display", e))?;
    remember(&display);
    let template = ConfigTemplateBuilder::new()
        .with_surface_type(ConfigSurfaceTypes::empty())
        .with_api(glutin::config::Api::OPENGL)
        .build();
    // SAFETY: the template is valid and has no native window.
    let config = unsafe { display.find_configs(template) }
        .map_err(|e| ctx_err("EGL config", e))?
        .next()
        .ok_or_else(|| Error::Context("no surfaceless EGL config for OpenGL".into()))?;
    let attributes = ContextAttributesBuilder::new()
        .with_profile(profile)
        .with_context_api(ContextApi::OpenGl(Some(version)))
        .build(None);
    // SAFETY: the config belongs to this display; no window handle is involved.
    let context = unsafe { display.create_context(&config, &attributes) }
        .map_err(|e| ctx_err(what, e))?
        .make_current_surfaceless()
        .map_err(|e| ctx_err("making the context current", e))?;
    let lookup =
        |name: &str| CString::new(name).map_or(std::ptr::null(), |c| display.get_proc_address(&c));
    // SAFETY: the context is current on this thread; the loader returns its entry points.
    let gl = unsafe { glow::Context::from_loader_function(lookup) };
    super::state::load_point_size(lookup)?;
    Ok(RawContext {
        display,
        context,
        gl,
    })
}

/// Tries `make` on each device `selector` names, in order (hardware first for `auto`); the
/// first that succeeds wins. Fails naming every device tried and why, then `hint`.
pub(crate) fn first_device<T>(
    selector: &DeviceSelector,
    what: &str,
    hint: &str,
    make: impl Fn(&Device, DeviceInfo) -> Result<T>,
) -> Result<T> {
    let devices = query_devices()?;
    if devices.is_empty() {
        return Err(Error::Context(format!(
            "EGL lists no devices; {PACKAGES_HINT}"
        )));
    }
    let infos: Vec<DeviceInfo> = devices
        .iter()
        .enumerate()
        .map(|(i, d)| DeviceInfo::new(i, d))
        .collect();
    let mut failures = Vec::new();
    for i in candidates(&infos, selector)? {
        match make(&devices[i], infos[i].clone()) {
            Ok(ctx) => return Ok(ctx),
            Err(e) => failures.push(format!("{}: {e}", infos[i].describe())),
        }
    }
    Err(Error::Context(format!(
        "no EGL device gave {what} ({}); {hint}",
        failures.join("; ")
    )))
}

/// The device indices to try, in order, for `selector`.
fn candidates(infos: &[DeviceInfo], selector: &DeviceSelector) -> Result<Vec<usize>> {
    let by = |pred: &dyn Fn(&DeviceInfo) -> bool| -> Vec<usize> {
        infos.iter().filter(|d| pred(d)).map(|d| d.index).collect()
    };
    let list: Vec<String> = infos.iter().map(DeviceInfo::describe).collect();
    let none = |what: String| Error::Context(format!("{what}; EGL lists: {}", list.join(", ")));
    let found = match selector {
        DeviceSelector::Auto => {
            let mut order = by(&|d| !d.is_software());
            order.extend(by(&DeviceInfo::is_software));
            order
        }
        DeviceSelector::Software => by(&DeviceInfo::is_software),
        DeviceSelector::Hardware => by(&|d| !d.is_software()),
        DeviceSelector::Index(i) => by(&|d| d.index == *i),
        DeviceSelector::Name(n) => by(&|d| d.matches(n)),
    };
    if found.is_empty() {
        return Err(none(format!("no EGL device matches --device {selector}")));
    }
    Ok(found)
}

/// Checks a framebuffer size against the driver's limits.
pub(crate) fn check_size(
    gl: &glow::Context,
    width: u32,
    height: u32,
) -> Result<(NonZeroU32, NonZeroU32)> {
    #[allow(unsafe_code)]
    // SAFETY: a plain state query.
    let max = unsafe { gl.get_parameter_i32(glow::MAX_RENDERBUFFER_SIZE) }.max(1) as u32;
    match (NonZeroU32::new(width), NonZeroU32::new(height)) {
        (Some(w), Some(h)) if width <= max && height <= max => Ok((w, h)),
        _ => Err(Error::invalid(
            "size",
            format!("{width}x{height} is outside 1..={max} per side"),
        )),
    }
}
