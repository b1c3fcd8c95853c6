//! The viewer for real: `blinn-phong view` in a window on Xvfb (Mesa's llvmpipe through
//! GLX), keys sent with xdotool, screenshots taken through the S key and, to see what the
//! window itself shows, with xwd.
//!
//! These tests need Xvfb, xdotool and xwd (`.ci/viewer-deps` installs them); without them
//! they fail, naming the script. They never skip: they are built with the cargo feature
//! `viewer` (`scripts/test.sh --features viewer`, as CI runs them); a build without it
//! has tests/viewer_not_built.rs instead: `view` says how to get the viewer.
#![cfg(feature = "viewer")]

use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, ExitStatus, Output, Stdio};
use std::sync::mpsc::{self, Receiver, RecvTimeoutError};
use std::time::{Duration, Instant};

use image::RgbaImage;

const BIN: &str = env!("CARGO_BIN_EXE_blinn-phong");
const WIDTH: u32 = 320;
const HEIGHT: u32 = 240;
/// How long any one step (a server start, a window, a screenshot, an exit) may take.
const STEP: Duration = Duration::from_secs(15);

/// Fails, naming `.ci/viewer-deps`, when `tool` is not on the PATH.
fn require(tool: &str, package: &str) {
    let found = Command::new("sh")
        .arg("-c")
        .arg(format!("command -v {tool}"))
        .stdout(Stdio::null())
        .status()
        .is_ok_and(|s| s.success());
    assert!(
        found,
        "`{tool}` is not installed (Debian package {package}): run .ci/viewer-deps, which \
         installs what tests/viewer.rs needs (xvfb, xdotool, x11-apps); these tests do not skip"
    );
}

/// A scratch directory for one test, under Cargo's target/tmp (left there for inspection).
fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Waits up to `limit` for `child`; `None` when it is still running.
fn wait_for(child: &mut Child, limit: Duration) -> Option<ExitStatus> {
    let start = Instant::now();
    loop {
        if let Some(status) = child.try_wait().expect("waiting for a child process") {
            return Some(status);
        }
        if start.elapsed() > limit {
            return None;
        }
        std::thread::sleep(Duration::from_millis(20));
    }
}

/// Runs a command to completion within [`STEP`], killing it past that.
fn run_bounded(cmd: &mut Command, what: &str) -> Output {
    let mut child = cmd
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap_or_else(|e| panic!("starting {what}: {e}"));
    // Drain both pipes while waiting: xwd writes far more than a pipe holds.
    let drain = |mut r: Box<dyn std::io::Read + Send>| {
        std::thread::spawn(move || {
            let mut bytes = Vec::new();
            let _ = r.read_to_end(&mut bytes);
            bytes
        })
    };
    let stdout = drain(Box::new(child.stdout.take().unwrap()));
    let stderr = drain(Box::new(child.stderr.take().unwrap()));
    let Some(status) = wait_for(&mut child, STEP) else {
        let _ = child.kill();
        let _ = child.wait();
        panic!("{what} did not finish within {STEP:?}");
    };
    Output {
        status,
        stdout: stdout.join().unwrap(),
        stderr: stderr.join().unwrap(),
    }
}

/// An Xvfb server on a display number it picks itself (`-displayfd`), killed on drop.
struct Xvfb {
    child: Child,
    display: String,
}

impl Xvfb {
    fn start(log: &Path) -> Xvfb {
        let mut child = Command::new("Xvfb")
            .args([
                "-displayfd",
                "1",
                "-screen",
                "0",
                "800x600x24",
                "-nolisten",
                "tcp",
            ])
            .stdin(Stdio::null())
            .stdout(Stdio::piped())
            .stderr(std::fs::File::create(log).unwrap())
            .spawn()
            .unwrap_or_else(|e| panic!("starting Xvfb: {e}; run .ci/viewer-deps"));
        // Xvfb writes the display number once it accepts connections.
        let lines = lines_of(child.stdout.take().unwrap());
        let number = lines.recv_timeout(STEP);
        let mut xvfb = Xvfb {
            child,
            display: String::new(),
        };
        match number {
            Ok(n) if n.trim().parse::<u32>().is_ok() => xvfb.display = format!(":{}", n.trim()),
            other => panic!(
                "Xvfb gave no display number ({other:?}); its log:\n{}",
                std::fs::read_to_string(log).unwrap_or_default()
            ),
        }
        xvfb
    }

    fn xdotool(&self, args: &[&str]) -> String {
        let out = run_bounded(
            Command::new("xdotool")
                .args(args)
                .env("DISPLAY", &self.display),
            &format!("xdotool {}", args.join(" ")),
        );
        assert!(
            out.status.success(),
            "xdotool {} failed: {}",
            args.join(" "),
            String::from_utf8_lossy(&out.stderr)
        );
        String::from_utf8_lossy(&out.stdout).trim().to_owned()
    }

    /// What window `id` shows now, through xwd (a 24-bit TrueColor visual).
    fn capture(&self, id: &str) -> RgbaImage {
        let out = run_bounded(
            Command::new("xwd")
                .args(["-id", id, "-silent"])
                .env("DISPLAY", &self.display),
            "xwd",
        );
        assert!(
            out.status.success(),
            "xwd failed: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        parse_xwd(&out.stdout)
    }
}

impl Drop for Xvfb {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// Sends each line `reader` gives to the returned channel, from a thread.
fn lines_of(reader: impl std::io::Read + Send + 'static) -> Receiver<String> {
    let (tx, rx) = mpsc::channel();
    std::thread::spawn(move || {
        for line in BufReader::new(reader).lines() {
            let Ok(line) = line else { break };
            if tx.send(line).is_err() {
                break;
            }
        }
    });
    rx
}

/// Decodes an XWD dump of a ZPixmap with 32 bits per pixel (what xwd gives for depth 24).
fn parse_xwd(data: &[u8]) -> RgbaImage {
    let field = |i: usize| u32::from_be_bytes(data[4 * i..4 * i + 4].try_into().unwrap());
    let (header_size, format, width, height) = (field(0), field(2), field(4), field(5));
    let (byte_order, bits_per_pixel, bytes_per_line) = (field(7), field(11), field(12));
    let (red_mask, green_mask, blue_mask, ncolors) = (field(14), field(15), field(16), field(19));
    assert_eq!(format, 2, "ZPixmap");
    assert_eq!(bits_per_pixel, 32, "32-bit pixels");
    let start = header_size as usize + 12 * ncolors as usize;
    let shift = |mask: u32| mask.trailing_zeros();
    let mut image = RgbaImage::new(width, height);
    for (x, y, p) in image.enumerate_pixels_mut() {
        let at = start + y as usize * bytes_per_line as usize + 4 * x as usize;
        let bytes: [u8; 4] = data[at..at + 4].try_into().unwrap();
        let v = if byte_order == 0 {
            u32::from_le_bytes(bytes)
        } else {
            u32::from_be_bytes(bytes)
        };
        let c = |mask: u32| ((v & mask) >> shift(mask)) as u8;
        *p = image::Rgba([c(red_mask), c(green_mask), c(blue_mask), 255]);
    }
    image
}

/// `blinn-phong view` on a display, its stdout as lines, killed on drop if still running.
struct Viewer {
    child: Child,
    stdout: Receiver<String>,
    log: PathBuf,
}

impl Viewer {
    fn start(xvfb: &Xvfb, dir: &Path, args: &[&str]) -> Viewer {
        let log = dir.join("viewer-stderr.log");
        let mut child = Command::new(BIN)
            .arg("view")
            .args(args)
            .env("DISPLAY", &xvfb.display)
            // A stale WAYLAND_DISPLAY (no such compositor) must give way to DISPLAY.
            .env("WAYLAND_DISPLAY", "blinn-phong-test-no-such-compositor")
            .env_remove("WAYLAND_SOCKET")
            .env("BLINN_PHONG_SCREENSHOT_DIR", dir)
            .current_dir(dir)
            .stdin(Stdio::null())
            .stdout(Stdio::piped())
            .stderr(std::fs::File::create(&log).unwrap())
            .spawn()
            .expect("starting blinn-phong view");
        let stdout = lines_of(child.stdout.take().unwrap());
        Viewer { child, stdout, log }
    }

    fn stderr(&self) -> String {
        std::fs::read_to_string(&self.log).unwrap_or_default()
    }

    /// The next line the viewer prints, within [`STEP`].
    fn next_line(&mut self, what: &str) -> String {
        match self.stdout.recv_timeout(STEP) {
            Ok(line) => line,
            Err(RecvTimeoutError::Timeout) => {
                panic!("no {what} within {STEP:?}; stderr:\n{}", self.stderr())
            }
            Err(RecvTimeoutError::Disconnected) => panic!(
                "the viewer exited ({:?}) before printing {what}; stderr:\n{}",
                self.child.try_wait(),
                self.stderr()
            ),
        }
    }
}

impl Drop for Viewer {
    fn drop(&mut self) {
        if let Ok(None) = self.child.try_wait() {
            let _ = self.child.kill();
        }
        let _ = self.child.wait();
    }
}

/// Presses `key` in window `id`.
fn press(xvfb: &Xvfb, id: &str, key: &str) {
    xvfb.xdotool(&["key", "--window", id, key]);
}

/// Polls window `id`'s title until `pred` holds.
fn wait_for_title(
    xvfb: &Xvfb,
    viewer: &mut Viewer,
    id: &str,
    pred: impl Fn(&str) -> bool,
) -> String {
    let start = Instant::now();
    loop {
        let title = xvfb.xdotool(&["getwindowname", id]);
        if pred(&title) {
            return title;
        }
        if let Ok(Some(status)) = viewer.child.try_wait() {
            panic!("the viewer exited ({status}); stderr:\n{}", viewer.stderr());
        }
        assert!(
            start.elapsed() < STEP,
            "the title stayed {title:?}; stderr:\n{}",
            viewer.stderr()
        );
        std::thread::sleep(Duration::from_millis(50));
    }
}

/// Presses S and loads the screenshot the viewer says it saved; checks its name and place.
fn screenshot(xvfb: &Xvfb, viewer: &mut Viewer, id: &str, dir: &Path, n: u32) -> RgbaImage {
    press(xvfb, id, "s");
    let printed = PathBuf::from(viewer.next_line("screenshot path"));
    let expected = dir.join(format!("blinn-phong-screenshot-{n}.png"));
    assert_eq!(printed, expected, "the path printed on stdout");
    let image = image::open(&printed)
        .unwrap_or_else(|e| panic!("{}: {e}", printed.display()))
        .into_rgba8();
    assert_eq!(image.dimensions(), (WIDTH, HEIGHT), "the window's size");
    image
}

/// Pixels where some channel differs by more than `tolerance`.
fn differing(a: &RgbaImage, b: &RgbaImage, tolerance: u8) -> usize {
    assert_eq!(a.dimensions(), b.dimensions());
    a.pixels()
        .zip(b.pixels())
        .filter(|(p, q)| (0..3).any(|i| p.0[i].abs_diff(q.0[i]) > tolerance))
        .count()
}

/// Polls the window's contents until they match `expected` (the frame after a key press
/// may not be presented yet).
fn wait_for_window(xvfb: &Xvfb, id: &str, expected: &RgbaImage, dir: &Path, name: &str) {
    let start = Instant::now();
    loop {
        let shown = xvfb.capture(id);
        let diff = differing(&shown, expected, 1);
        if diff == 0 {
            return;
        }
        if start.elapsed() > STEP {
            let path = dir.join(format!("{name}-window.png"));
            shown.save(&path).unwrap();
            panic!(
                "the window ({}) differs from the screenshot in {diff} pixels",
                path.display()
            );
        }
        std::thread::sleep(Duration::from_millis(50));
    }
}

#[test]
fn viewer_shows_the_model_switches_shading_turns_the_knobs_saves_screenshots_and_quits() {
    require("Xvfb", "xvfb");
    require("xdotool", "xdotool");
    require("xwd", "x11-apps");
    let dir = scratch("viewer");
    let xvfb = Xvfb::start(&dir.join("xvfb.log"));
    let size = format!("{WIDTH}x{HEIGHT}");
    let mut viewer = Viewer::start(&xvfb, &dir, &["--size", &size]);

    let found = xvfb.xdotool(&["search", "--sync", "--name", "^blinn-phong"]);
    let id = found
        .lines()
        .next()
        .unwrap_or_else(|| panic!("no viewer window; stderr:\n{}", viewer.stderr()))
        .to_owned();
    // No window manager gives focus under Xvfb; winit takes keys from the focused window.
    xvfb.xdotool(&["windowfocus", "--sync", &id]);
    let title = wait_for_title(&xvfb, &mut viewer, &id, |t| t.contains(" ms"));
    assert!(
        title.contains("phong shading | blinn-phong reflection | corrected shaders"),
        "{title}"
    );
    let stderr = viewer.stderr();
    assert!(
        stderr.contains("(WAYLAND_DISPLAY); using X11"),
        "the stale WAYLAND_DISPLAY: {stderr}"
    );

    // (a) The model is there, and the window shows what the screenshot holds.
    let phong = screenshot(&xvfb, &mut viewer, &id, &dir, 1);
    let background = phong
        .pixels()
        .filter(|p| p.0[..3].iter().all(|&c| c <= 4))
        .count();
    let covered = 1.0 - background as f64 / f64::from(WIDTH * HEIGHT);
    assert!(
        (0.10..0.90).contains(&covered),
        "the bunny covers {:.1}% of the screenshot",
        covered * 100.0
    );
    wait_for_window(&xvfb, &id, &phong, &dir, "phong");

    // The same scene, renderer and shaders as headless rendering: the first frame is the
    // image `blinn-phong render` makes (both on llvmpipe here).
    let rendered = dir.join("render.png");
    let out = run_bounded(
        Command::new(BIN)
            .args(["render", "--size", &size, "--device", "software", "-o"])
            .arg(&rendered),
        "blinn-phong render",
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let headless = image::open(&rendered).unwrap().into_rgba8();
    let diff = differing(&phong, &headless, 1);
    assert!(
        diff * 1000 <= (WIDTH * HEIGHT) as usize,
        "the viewer's first frame differs from `render` in {diff} pixels"
    );

    // (b) 1 switches to flat shading: the title says so and the image changes.
    press(&xvfb, &id, "1");
    wait_for_title(&xvfb, &mut viewer, &id, |t| t.contains("flat shading"));
    let flat = screenshot(&xvfb, &mut viewer, &id, &dir, 2);
    let changed = differing(&phong, &flat, 8);
    assert!(
        changed * 100 >= (WIDTH * HEIGHT) as usize,
        "flat shading changed only {changed} pixels"
    );
    wait_for_window(&xvfb, &id, &flat, &dir, "flat");

    // (c) The tutorial's knobs, back under Phong shading: + doubles the shininess (the
    // title gives the value) and narrows the highlight; H switches the specular term off,
    // A the ambient term, D the diffuse term; the right arrow moves the light.
    press(&xvfb, &id, "3");
    let title = wait_for_title(&xvfb, &mut viewer, &id, |t| t.contains("phong shading |"));
    let own = shininess_in(&title);
    let before = screenshot(&xvfb, &mut viewer, &id, &dir, 3);
    press(&xvfb, &id, "plus");
    let want = format!("shininess {} |", own * 2.0);
    wait_for_title(&xvfb, &mut viewer, &id, |t| t.contains(&want));
    let sharper = screenshot(&xvfb, &mut viewer, &id, &dir, 4);
    let (darker, brighter) = darker_brighter(&before, &sharper, 2);
    assert!(
        darker > 100 && brighter == 0,
        "doubling the shininess darkened {darker} pixels and brightened {brighter}"
    );
    press(&xvfb, &id, "minus");
    let want = format!("shininess {own} |");
    wait_for_title(&xvfb, &mut viewer, &id, |t| t.contains(&want));
    let mut last = screenshot(&xvfb, &mut viewer, &id, &dir, 5);
    let mut n = 6;
    for (key, terms) in [
        ("h", "terms ambient+diffuse |"),
        ("a", "terms diffuse |"),
        ("d", "terms none"),
    ] {
        press(&xvfb, &id, key);
        wait_for_title(&xvfb, &mut viewer, &id, |t| t.contains(terms));
        let now = screenshot(&xvfb, &mut viewer, &id, &dir, n);
        n += 1;
        let (darker, brighter) = darker_brighter(&last, &now, 2);
        assert!(
            darker > 100 && brighter == 0,
            "{key} darkened {darker} pixels and brightened {brighter}"
        );
        last = now;
    }
    // Every term off: the model is black on the black background.
    assert!(last.pixels().all(|p| p.0[..3].iter().all(|&c| c <= 1)));
    for key in ["a", "d", "h"] {
        press(&xvfb, &id, key);
    }
    wait_for_title(&xvfb, &mut viewer, &id, |t| {
        t.contains("terms ambient+diffuse+specular")
    });
    let lit = screenshot(&xvfb, &mut viewer, &id, &dir, n);
    assert_eq!(differing(&lit, &before, 1), 0, "all terms back on");
    press(&xvfb, &id, "Right");
    // The light moves: wait for the window to change, then the screenshot says how much.
    let start = Instant::now();
    while differing(&xvfb.capture(&id), &lit, 8) == 0 {
        assert!(
            start.elapsed() < STEP,
            "the right arrow did not move the light"
        );
        std::thread::sleep(Duration::from_millis(50));
    }
    let moved = screenshot(&xvfb, &mut viewer, &id, &dir, n + 1);
    let changed = differing(&lit, &moved, 8);
    assert!(changed > 100, "the light's move changed {changed} pixels");

    // (d) Esc quits with status 0 within a few seconds.
    let pressed = Instant::now();
    // The window may be gone before xdotool's key release reaches it: ignore its status.
    let _ = run_bounded(
        Command::new("xdotool")
            .args(["key", "--window", &id, "Escape"])
            .env("DISPLAY", &xvfb.display),
        "xdotool key Escape",
    );
    let status = wait_for(&mut viewer.child, Duration::from_secs(5))
        .unwrap_or_else(|| panic!("the viewer still runs 5 s after Esc"));
    assert!(
        status.success(),
        "Esc exited with {status}; stderr:\n{}",
        viewer.stderr()
    );
    assert!(pressed.elapsed() < Duration::from_secs(5));
}

/// The shininess the title shows (`... | shininess 32 | ...`).
fn shininess_in(title: &str) -> f32 {
    title
        .split(" | ")
        .find_map(|part| part.strip_prefix("shininess "))
        .and_then(|v| v.parse().ok())
        .unwrap_or_else(|| panic!("no shininess in the title {title:?}"))
}

/// Pixels where `b` is darker than `a` in some channel by more than `tolerance`, and
/// pixels where it is brighter.
fn darker_brighter(a: &RgbaImage, b: &RgbaImage, tolerance: u8) -> (usize, usize) {
    let over = |p: &[u8], q: &[u8]| (0..3).any(|i| p[i].saturating_sub(q[i]) > tolerance);
    let darker = a
        .pixels()
        .zip(b.pixels())
        .filter(|(p, q)| over(&p.0, &q.0))
        .count();
    let brighter = a
        .pixels()
        .zip(b.pixels())
        .filter(|(p, q)| over(&q.0, &p.0))
        .count();
    (darker, brighter)
}

fn view_without(display: Option<&str>) -> Output {
    let mut cmd = Command::new(BIN);
    cmd.arg("view")
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .env_remove("WAYLAND_SOCKET");
    if let Some(d) = display {
        cmd.env("DISPLAY", d);
    }
    run_bounded(&mut cmd, "blinn-phong view")
}

fn assert_one_line_failure(out: &Output, expect: &str) {
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "stderr: {stderr}");
    assert_eq!(stderr.trim_end().lines().count(), 1, "one line: {stderr:?}");
    assert!(stderr.contains(expect), "{stderr:?}");
    assert!(stderr.contains("`blinn-phong render`"), "{stderr:?}");
    assert!(out.stdout.is_empty());
}

#[test]
fn view_without_a_display_exits_1_pointing_to_render() {
    let out = view_without(None);
    assert_one_line_failure(&out, "neither DISPLAY nor WAYLAND_DISPLAY is set");
}

#[test]
fn view_with_an_unreachable_display_exits_1_pointing_to_render() {
    // A display number no server listens on.
    let free = (4200..4300)
        .find(|n| {
            !Path::new(&format!("/tmp/.X11-unix/X{n}")).exists()
                && !Path::new(&format!("/tmp/.X{n}-lock")).exists()
        })
        .expect("a free display number");
    let out = view_without(Some(&format!(":{free}")));
    assert_one_line_failure(
        &out,
        &format!("cannot connect to the display (DISPLAY=:{free}"),
    );
}
