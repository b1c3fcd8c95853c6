//! Resources: a soak test (1000 frames, 100 scene reloads in one process) that counts GL
//! objects and watches resident memory, and interrupted renders of the CLI.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use blinn_phong::live_gl_objects as live_objects;
use blinn_phong::{ColorFormat, DeviceSelector, LoadedScene, Renderer, Scene, ShadingModel};

const ROOT: &str = env!("CARGO_MANIFEST_DIR");
const BIN: &str = env!("CARGO_BIN_EXE_blinn-phong");

/// The shading model of each of the stress suite's 8 combinations, in its order.
const SHADINGS: [ShadingModel; 8] = {
    use ShadingModel::{Flat, Gouraud, Phong};
    [Flat, Flat, Flat, Flat, Gouraud, Gouraud, Phong, Phong]
};

/// Scene reloads of the soak test.
const RELOADS: usize = 100;
/// Frames drawn (and read back) per reload: 1000 in all.
const FRAMES_PER_RELOAD: usize = 10;
/// The largest growth of resident memory allowed between reload 10 and reload 100.
const RSS_GROWTH_LIMIT_KB: u64 = 20 * 1024;

/// Resident memory of this process (VmRSS), in kB.
fn rss_kb() -> u64 {
    let status = std::fs::read_to_string("/proc/self/status").expect("read /proc/self/status");
    status
        .lines()
        .find_map(|l| l.strip_prefix("VmRSS:"))
        .and_then(|v| v.trim().trim_end_matches("kB").trim().parse().ok())
        .expect("VmRSS in /proc/self/status")
}

/// A small scene that exercises every loader: a textured OBJ with its MTL (the crate), a
/// sphere, and a plane, under two lights.
const SOAK_SCENE: &str = r#"
[output]
width = 64
height = 64
background = [0.1, 0.2, 0.3]
[camera]
eye = [0.0, 1.5, 5.0]
[[light]]
position = [2.0, 3.0, 4.0]
[[light]]
type = "directional"
direction = [1.0, -1.0, -0.5]
ambient = [0.0, 0.0, 0.0]
[[object]]
mesh = "assets/models/crate.obj"
rotate_deg = [20.0, 30.0, 0.0]
scale = [0.5, 0.5, 0.5]
[[object]]
primitive = "sphere"
segments = 24
rings = 12
translate = [1.2, 0.0, 0.0]
scale = [0.5, 0.5, 0.5]
[[object]]
primitive = "plane"
translate = [0.0, -0.6, 0.0]
scale = [3.0, 1.0, 3.0]
"#;

#[test]
fn soak_1000_frames_and_100_reloads_free_everything() {
    let before_renderer = live_objects();
    let device = DeviceSelector::from_flag_or_env(None);
    let mut renderer =
        Renderer::new(&device).unwrap_or_else(|e| panic!("no OpenGL context on {device:?}: {e}"));
    let mut baseline_objects = None;
    let mut rss_at_10 = 0;
    let mut first_frame = None;
    let start = Instant::now();
    for reload in 0..RELOADS {
        // Parse and load every file again, as an edit-and-reload loop does.
        let scene = Scene::from_toml_str(SOAK_SCENE, Path::new(ROOT), Path::new("soak"))
            .expect("soak scene parses");
        let mut loaded = LoadedScene::load(scene).expect("soak scene loads");
        // Alternate the shading model so every variant is drawn (programs are cached).
        loaded.scene.render.shading = SHADINGS[reload % 8];
        let format = if reload % 2 == 0 {
            ColorFormat::Rgba8
        } else {
            ColorFormat::Rgba32F
        };
        let held = live_objects();
        let gpu = renderer.upload(&loaded, format).expect("upload");
        // 3 meshes (a vertex array and 3 or 4 buffers each), a texture, a framebuffer (3).
        assert!(
            live_objects() >= held + 3 * 4 + 1 + 3,
            "the upload's objects are counted: {held} -> {}",
            live_objects()
        );
        for _ in 0..FRAMES_PER_RELOAD {
            renderer.draw(&gpu).expect("draw");
            match format {
                ColorFormat::Rgba8 => {
                    let img = gpu.read_rgba8().expect("read back");
                    if reload % 8 == 6 {
                        // Phong, 8-bit: every such frame is the same image.
                        let first = first_frame.get_or_insert_with(|| img.clone());
                        assert!(*first == img, "frame {reload} differs from the first");
                    }
                }
                ColorFormat::Rgba32F => {
                    let px = gpu.read_rgba32f().expect("read back");
                    assert!(px.iter().flatten().all(|v| v.is_finite()));
                }
            }
        }
        drop(gpu);
        if reload == 9 {
            // Every variant has been built by now (8 shading / format alternations).
            baseline_objects = Some(live_objects());
            rss_at_10 = rss_kb();
        }
        if let Some(base) = baseline_objects {
            assert_eq!(
                live_objects(),
                base,
                "GL objects leaked by reload {reload} (programs are cached, nothing else \
                 should outlive its scene)"
            );
        }
    }
    let rss_at_100 = rss_kb();
    let growth = rss_at_100.saturating_sub(rss_at_10);
    eprintln!(
        "soak: {} frames, {RELOADS} reloads in {:.1} s; {} GL objects held (the renderer's \
         programs and white texture); VmRSS {rss_at_10} kB at reload 10, {rss_at_100} kB at \
         reload 100 (+{growth} kB)",
        RELOADS * FRAMES_PER_RELOAD,
        start.elapsed().as_secs_f64(),
        live_objects() - before_renderer,
    );
    assert!(
        growth < RSS_GROWTH_LIMIT_KB,
        "resident memory grew by {growth} kB between reload 10 and reload {RELOADS} (limit \
         {RSS_GROWTH_LIMIT_KB} kB)"
    );
    drop(renderer);
    assert_eq!(
        live_objects(),
        before_renderer,
        "dropping the renderer frees its programs and textures"
    );
}

// -------------------------------------------------------- interrupted renders ---

/// A fresh directory under target/ (on disk, so that writing the PNG takes a while),
/// removed on drop.
struct TempDir(PathBuf);

impl TempDir {
    fn new(tag: &str) -> Self {
        let dir = Path::new(ROOT)
            .join("target")
            .join(format!("soak-{tag}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        TempDir(dir)
    }
}

impl std::ops::Deref for TempDir {
    type Target = Path;
    fn deref(&self) -> &Path {
        &self.0
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

fn listing(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

/// A scene that takes a while to render and encode: the textured crate at `size`.
fn write_big_scene(dir: &Path, size: u32) -> PathBuf {
    let text = format!(
        "[output]\nwidth = {size}\nheight = {size}\n[camera]\neye = [0.0, 1.0, 3.2]\n\
         [[light]]\nposition = [2.0, 3.0, 4.0]\n[[object]]\nmesh = \"{ROOT}/assets/models/crate.obj\"\n\
         rotate_deg = [25.0, -35.0, 0.0]\n"
    );
    let path = dir.join("big.toml");
    std::fs::write(&path, text).unwrap();
    path
}

fn spawn_render(dir: &Path, scene: &Path) -> std::process::Child {
    Command::new(BIN)
        .args(["render", scene.to_str().unwrap(), "-o", "out.png"])
        .current_dir(dir)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("spawn blinn-phong")
}

/// SIGKILL while rendering (before anything is written): no output, no temporary file.
#[test]
fn killed_mid_render_leaves_no_file() {
    let dir = TempDir::new("kill-render");
    let scene = write_big_scene(&dir, 8192);
    let mut child = spawn_render(&dir, &scene);
    std::thread::sleep(Duration::from_millis(300));
    let exited_early = child.try_wait().unwrap();
    child.kill().unwrap(); // SIGKILL
    child.wait().unwrap();
    assert!(
        exited_early.is_none(),
        "the render finished within 300 ms: make it bigger"
    );
    assert_eq!(
        listing(&dir),
        vec!["big.toml"],
        "files left by a killed render"
    );
}

/// Whether process `pid` holds a file open in `dir` (other than the scene): the image
/// being written, an anonymous O_TMPFILE file (`DIR/#INODE (deleted)`) or the fallback's
/// named temporary file.
fn writing_in(pid: u32, dir: &Path) -> bool {
    let Ok(fds) = std::fs::read_dir(format!("/proc/{pid}/fd")) else {
        return false;
    };
    fds.filter_map(|e| e.ok())
        .filter_map(|e| std::fs::read_link(e.path()).ok())
        .any(|target| target.starts_with(dir) && !target.ends_with("big.toml"))
}

/// SIGKILL while the PNG is being written: the output is never partial (the rename is
/// atomic), and no temporary file may be left behind either (`output::write_atomically`
/// writes an anonymous O_TMPFILE file and names it only once complete).
///
/// Each round watches the render's open files in /proc and, once it holds a file open in
/// the output directory, kills it after one of several delays, so that kills land at
/// several points of the write (or after it). At least one kill must land
/// while that file was still open, or the test proves nothing.
#[test]
fn killed_while_writing_leaves_no_partial_output_nor_temporary_file() {
    use std::os::unix::process::ExitStatusExt;
    const DELAYS_MS: [u64; 5] = [0, 1, 3, 10, 30];
    const SIGKILL: i32 = 9;
    let dir = TempDir::new("kill-write");
    let scene = write_big_scene(&dir, 6144);
    let watched = dir.canonicalize().unwrap();
    let mut rounds = Vec::new();
    let mut caught = 0;
    for delay in DELAYS_MS {
        let _ = std::fs::remove_file(dir.join("out.png"));
        let mut child = spawn_render(&dir, &scene);
        let pid = child.id();
        let deadline = Instant::now() + Duration::from_secs(30);
        let mut seen = false;
        while Instant::now() < deadline && child.try_wait().unwrap().is_none() {
            if writing_in(pid, &watched) {
                seen = true;
                break;
            }
            std::thread::sleep(Duration::from_micros(100));
        }
        let mut open_at_kill = false;
        if seen {
            std::thread::sleep(Duration::from_millis(delay));
            open_at_kill = writing_in(pid, &watched);
        }
        let _ = child.kill(); // SIGKILL
        let status = child.wait().unwrap();
        let mid_write = open_at_kill && status.signal() == Some(SIGKILL);
        caught += usize::from(mid_write);
        rounds.push(format!(
            "delay {delay} ms: writing seen {seen}, still open {open_at_kill}, {status}"
        ));
        let files = listing(&dir);
        // Whatever else, out.png is either absent or complete: never a partial PNG.
        if files.iter().any(|f| f == "out.png") {
            image::open(dir.join("out.png")).expect("out.png is a complete PNG");
        }
        assert!(
            files.iter().all(|f| f == "big.toml" || f == "out.png"),
            "a render killed {delay} ms into writing (still open: {mid_write}) left a temporary \
             file: {files:?}"
        );
    }
    assert!(
        caught >= 1,
        "no kill landed while the image was being written: {rounds:#?}"
    );
    eprintln!("{caught} kills while writing: {rounds:#?}");
}
