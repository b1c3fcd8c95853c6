//! `blinn-phong view`: the scene in a window (winit + glutin, OpenGL 3.3 core), drawn by the
//! same [`Renderer`] and shaders as headless rendering.
//!
//! Controls: drag with the left mouse button to orbit the camera about its target, the wheel
//! to zoom; 1, 2, 3 for flat, Gouraud and Phong shading; B toggles Blinn-Phong and Phong
//! reflection; T cycles the shader sets (skipping the tutorial set when the scene has more
//! than one light); the arrow keys move the lights about the target; A, D and H switch the
//! ambient, diffuse and specular terms off and on; + (or =) doubles the shininess and -
//! halves it; R starts and stops the camera's auto-rotation; S saves a screenshot; Esc
//! quits. The title shows the modes, the shininess, the lit terms and the frame time (upload when something changed, draw, and `glFinish`; not the wait for vsync).
//!
//! Screenshots are rendered again, with the same renderer on the window's context, into an
//! offscreen framebuffer of the window's size and read back from there: the same image the
//! window shows, without reading the window's own buffer.

mod controls;
mod orbit;
mod screenshot;

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use winit::application::ApplicationHandler;
use winit::dpi::{PhysicalPosition, PhysicalSize};
use winit::event::{ElementState, MouseButton, MouseScrollDelta, WindowEvent};
use winit::event_loop::{ActiveEventLoop, EventLoop};
use winit::platform::x11::EventLoopBuilderExtX11;
use winit::window::{Window, WindowId};

pub(crate) use controls::{Action, ViewState, action_for_key};
pub(crate) use screenshot::{Screenshots, screenshot_dir_from_env};

use crate::backend::opengl::{GpuScene, Renderer};
use crate::error::{Error, Result};
use crate::gl::{ColorFormat, WindowContext};
use crate::scene::Scene;
use crate::scene::load::LoadedScene;

/// What the last part of every "cannot open a window" message says.
pub(crate) const RENDER_HINT: &str =
    "`blinn-phong render` renders the same scene to a PNG without one";

/// Radians the camera turns per pixel dragged.
const DRAG_SPEED: f64 = 0.01;

/// Pixels of a touchpad's scroll that count as one wheel notch.
const PIXELS_PER_NOTCH: f64 = 40.0;

/// The frame time in the title changes at most this often while animating.
const TITLE_INTERVAL: Duration = Duration::from_millis(250);

/// What `blinn-phong view` shows.
#[derive(Clone, Debug)]
pub(crate) struct ViewOptions {
    /// The scene, with the command line's overrides applied; its output size is the
    /// window's initial inner size.
    pub scene: Scene,
    /// Where S saves screenshots; `None`: `SCREENSHOT_DIR_ENV` when set, else the current
    /// directory.
    pub screenshot_dir: Option<PathBuf>,
}

impl ViewOptions {
    /// Shows `scene`, with screenshots where [`screenshot_dir_from_env`] says.
    pub(crate) fn new(scene: Scene) -> Self {
        ViewOptions {
            scene,
            screenshot_dir: None,
        }
    }
}

/// The window system the viewer connects to.
struct DisplayChoice {
    /// `NAME=value` of the variable that names it, for messages.
    named: String,
    /// `WAYLAND_DISPLAY` names no compositor but `DISPLAY` is set: use X11.
    force_x11: Option<String>,
}

/// Picks the display from the environment as winit does (Wayland first), except that a
/// `WAYLAND_DISPLAY` whose socket does not exist gives way to `DISPLAY` (a stale variable
/// in an X11 session). Fails, naming [`RENDER_HINT`], when neither is set.
fn choose_display() -> Result<DisplayChoice> {
    let var = |name: &str| std::env::var_os(name).filter(|v| !v.is_empty());
    let choice = |name: &str, v: &std::ffi::OsStr, force_x11: Option<String>| DisplayChoice {
        named: format!("{name}={}", v.to_string_lossy()),
        force_x11,
    };
    let x11 = var("DISPLAY");
    if let Some(socket) = var("WAYLAND_SOCKET") {
        return Ok(choice("WAYLAND_SOCKET", &socket, None));
    }
    if let Some(wayland) = var("WAYLAND_DISPLAY") {
        let socket = match var("XDG_RUNTIME_DIR") {
            Some(dir) => Path::new(&dir).join(&wayland),
            None => PathBuf::from(&wayland),
        };
        return Ok(match &x11 {
            Some(display) if !socket.exists() => {
                let why = format!(
                    "no Wayland compositor at {} (WAYLAND_DISPLAY); using X11",
                    socket.display()
                );
                choice("DISPLAY", display, Some(why))
            }
            _ => choice("WAYLAND_DISPLAY", &wayland, None),
        });
    }
    match x11 {
        Some(display) => Ok(choice("DISPLAY", &display, None)),
        None => Err(Error::Context(format!(
            "`blinn-phong view` needs a display, and neither DISPLAY nor WAYLAND_DISPLAY is \
             set; {RENDER_HINT}"
        ))),
    }
}

/// Opens the window and runs until Esc or the window is closed.
///
/// Fails, with a one-line message that points to `blinn-phong render`, when there is no
/// display or it cannot be reached, or it gives no OpenGL 3.3 core context. Must be called
/// on the main thread.
pub(crate) fn run(opts: ViewOptions) -> Result<()> {
    let display = choose_display()?;
    let loaded = LoadedScene::load(opts.scene)?;
    eprint!("{}", loaded.warnings);
    let dir = opts.screenshot_dir.unwrap_or_else(screenshot_dir_from_env);
    let mut builder = EventLoop::builder();
    if let Some(why) = &display.force_x11 {
        eprintln!("blinn-phong view: {why}");
        builder.with_x11();
    }
    let event_loop = builder.build().map_err(|e| {
        Error::Context(format!(
            "cannot connect to the display ({}: {}); {RENDER_HINT}",
            display.named,
            one_line(without_location(&e.to_string()))
        ))
    })?;
    let mut app = App::new(loaded, Screenshots::new(dir));
    let result = event_loop.run_app(&mut app);
    // The GL objects and the window go before the event loop.
    app.gfx = None;
    if let Some(e) = app.error.take() {
        return Err(e);
    }
    result.map_err(|e| Error::Context(format!("the window's event loop: {e}")))
}

/// winit's OS errors read `os error at FILE:LINE: message`; the message is what matters.
fn without_location(text: &str) -> &str {
    match text.strip_prefix("os error at ") {
        Some(rest) => rest.split_once(": ").map_or(text, |(_, message)| message),
        None => text,
    }
}

fn one_line(text: &str) -> String {
    text.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// The window, its context and what is drawn on it. Field order is drop order: the scene on
/// the GPU and the renderer's objects go before the context.
struct Gfx {
    gpu: Option<GpuScene>,
    renderer: Renderer,
    window: WindowContext,
}

struct App {
    gfx: Option<Gfx>,
    loaded: LoadedScene,
    state: ViewState,
    /// The last state that uploaded, to go back to when a change fails.
    good: ViewState,
    /// The state changed since the last upload.
    dirty: bool,
    shots: Screenshots,
    dragging: bool,
    cursor: Option<PhysicalPosition<f64>>,
    /// The previous animation frame, while auto-rotating.
    tick: Option<Instant>,
    frame_ms: Option<f64>,
    shown_title: String,
    shown_modes: String,
    title_at: Instant,
    error: Option<Error>,
}

impl App {
    fn new(loaded: LoadedScene, shots: Screenshots) -> Self {
        let state = ViewState::for_loaded(&loaded);
        App {
            gfx: None,
            good: state.clone(),
            state,
            loaded,
            dirty: true,
            shots,
            dragging: false,
            cursor: None,
            tick: None,
            frame_ms: None,
            shown_title: String::new(),
            shown_modes: String::new(),
            title_at: Instant::now(),
            error: None,
        }
    }

    fn fail(&mut self, event_loop: &ActiveEventLoop, e: Error) {
        self.error.get_or_insert(e);
        self.quit(event_loop);
    }

    fn quit(&mut self, event_loop: &ActiveEventLoop) {
        self.gfx = None;
        event_loop.exit();
    }

    fn window(&self) -> Option<&Window> {
        self.gfx.as_ref().map(|g| g.window.window())
    }

    fn request_redraw(&self) {
        if let Some(w) = self.window() {
            w.request_redraw();
        }
    }

    fn create_window(&mut self, event_loop: &ActiveEventLoop) -> Result<()> {
        let (w, h) = self.state.size;
        let attributes = Window::default_attributes()
            .with_title(self.state.title(None))
            .with_inner_size(PhysicalSize::new(w, h));
        let window = WindowContext::new(event_loop, attributes)
            .map_err(|e| Error::Context(format!("{e}; {RENDER_HINT}")))?;
        let info = window.info();
        eprintln!(
            "blinn-phong view: {} on {} ({}, {})",
            window.api(),
            info.renderer,
            info.version,
            info.vendor
        );
        let renderer = Renderer::from_gl(window.gl().clone())?;
        let size = window.window().inner_size();
        if size.width > 0 && size.height > 0 {
            self.state.size = (size.width, size.height);
        }
        self.shown_title = self.state.title(None);
        self.gfx = Some(Gfx {
            gpu: None,
            renderer,
            window,
        });
        self.dirty = true;
        self.request_redraw();
        Ok(())
    }

    /// Uploads the current state; when that fails after an earlier success, goes back to
    /// the last state that worked and says why in the title.
    fn upload(&mut self) -> Result<()> {
        let Some(gfx) = self.gfx.as_mut() else {
            return Ok(());
        };
        self.state.write_into_loaded(&mut self.loaded);
        match gfx.renderer.upload_for_window(&self.loaded) {
            Ok(gpu) => {
                gfx.gpu = Some(gpu);
                self.good = self.state.clone();
            }
            Err(e) if gfx.gpu.is_some() => {
                let message = one_line(&e.to_string());
                eprintln!("blinn-phong view: {message}");
                let mut back = self.good.clone();
                back.size = self.state.size;
                back.orbit = self.state.orbit;
                back.auto_rotate = self.state.auto_rotate;
                back.note = Some(message);
                self.state = back;
                self.state.write_into_loaded(&mut self.loaded);
                gfx.gpu = Some(gfx.renderer.upload_for_window(&self.loaded)?);
            }
            Err(e) => return Err(e),
        }
        self.dirty = false;
        Ok(())
    }

    fn redraw(&mut self) -> Result<()> {
        let (w, h) = self.state.size;
        if self.gfx.is_none() || w == 0 || h == 0 {
            return Ok(());
        }
        if self.state.auto_rotate {
            let now = Instant::now();
            let dt = self.tick.map_or(0.0, |t| (now - t).as_secs_f32().min(0.1));
            self.tick = Some(now);
            self.state.advance(dt);
            self.dirty = true;
        }
        let start = Instant::now();
        if self.dirty || self.gfx.as_ref().is_some_and(|g| g.gpu.is_none()) {
            self.upload()?;
        }
        let Some(gfx) = self.gfx.as_mut() else {
            return Ok(());
        };
        if let Some(gpu) = &gfx.gpu {
            gfx.renderer.draw(gpu)?;
        }
        gfx.renderer.finish();
        self.frame_ms = Some(start.elapsed().as_secs_f64() * 1e3);
        gfx.window.swap_buffers()?;
        self.update_title();
        if self.state.auto_rotate {
            self.request_redraw();
        }
        Ok(())
    }

    /// Sets the title when the modes changed, or (for the frame time) at most every 250 ms.
    fn update_title(&mut self) {
        let modes = self.state.modes();
        let title = self.state.title(self.frame_ms);
        let due = modes != self.shown_modes || self.title_at.elapsed() >= TITLE_INTERVAL;
        if title == self.shown_title || !due {
            return;
        }
        if let Some(w) = self.window() {
            w.set_title(&title);
        }
        self.shown_title = title;
        self.shown_modes = modes;
        self.title_at = Instant::now();
    }

    /// Renders the current state offscreen at the window's size and writes the PNG.
    fn screenshot(&mut self) -> Result<PathBuf> {
        let Some(gfx) = self.gfx.as_mut() else {
            return Err(Error::Context("no window to take a screenshot of".into()));
        };
        self.state.write_into_loaded(&mut self.loaded);
        let gpu = gfx.renderer.upload(&self.loaded, ColorFormat::Rgba8)?;
        gfx.renderer.draw(&gpu)?;
        let image = gpu.framebuffer()?.read_rgba8()?;
        let path = self.shots.next_path();
        crate::output::write_png(&path, &image)?;
        Ok(path)
    }

    fn on_action(&mut self, event_loop: &ActiveEventLoop, action: Action) {
        match action {
            Action::Quit => self.quit(event_loop),
            Action::Screenshot => {
                self.state.note = Some(match self.screenshot() {
                    Ok(path) => {
                        println!("{}", path.display());
                        format!("saved {}", path.display())
                    }
                    Err(e) => {
                        let message = one_line(&format!("screenshot failed: {e}"));
                        eprintln!("blinn-phong view: {message}");
                        message
                    }
                });
                self.update_title();
            }
            Action::ToggleAutoRotate => {
                self.state.apply(action);
                self.tick = None;
                self.update_title();
                self.request_redraw();
            }
            _ => {
                if self.state.apply(action) {
                    self.dirty = true;
                }
                self.update_title();
                self.request_redraw();
            }
        }
    }
}

impl ApplicationHandler for App {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        if self.gfx.is_none()
            && self.error.is_none()
            && let Err(e) = self.create_window(event_loop)
        {
            self.fail(event_loop, e);
        }
    }

    fn window_event(&mut self, event_loop: &ActiveEventLoop, _id: WindowId, event: WindowEvent) {
        if self.gfx.is_none() {
            return;
        }
        match event {
            WindowEvent::CloseRequested => self.quit(event_loop),
            WindowEvent::Resized(size) => {
                if let Some(gfx) = &self.gfx {
                    gfx.window.resize(size.width, size.height);
                }
                self.state.size = (size.width, size.height);
                self.dirty = true;
                self.request_redraw();
            }
            WindowEvent::RedrawRequested => {
                if let Err(e) = self.redraw() {
                    self.fail(event_loop, e);
                }
            }
            WindowEvent::KeyboardInput {
                event,
                is_synthetic: false,
                ..
            } if event.state == ElementState::Pressed => {
                if let Some(action) = action_for_key(&event.logical_key, event.physical_key) {
                    let repeats = matches!(action, Action::MoveLight { .. });
                    if !event.repeat || repeats {
                        self.on_action(event_loop, action);
                    }
                }
            }
            WindowEvent::MouseInput {
                state,
                button: MouseButton::Left,
                ..
            } => self.dragging = state == ElementState::Pressed,
            WindowEvent::CursorMoved { position, .. } => {
                if let (true, Some(last)) = (self.dragging, self.cursor) {
                    let (dx, dy) = (position.x - last.x, position.y - last.y);
                    self.state
                        .orbit
                        .rotate((-dx * DRAG_SPEED) as f32, (dy * DRAG_SPEED) as f32);
                    self.dirty = true;
                    self.request_redraw();
                }
                self.cursor = Some(position);
            }
            WindowEvent::CursorLeft { .. } => self.cursor = None,
            WindowEvent::MouseWheel { delta, .. } => {
                let steps = match delta {
                    MouseScrollDelta::LineDelta(_, y) => f64::from(y),
                    MouseScrollDelta::PixelDelta(p) => p.y / PIXELS_PER_NOTCH,
                };
                self.state.orbit.zoom(steps as f32);
                self.dirty = true;
                self.request_redraw();
            }
            _ => {}
        }
    }

    fn exiting(&mut self, _event_loop: &ActiveEventLoop) {
        self.gfx = None;
    }
}
