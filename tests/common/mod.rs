//! Helpers shared by the integration tests: a renderer that fails loudly without EGL,
//! scenes from TOML text, an independent camera model in f64, image comparison, and
//! failure images under `target/test-output/`.
#![allow(dead_code)]

use std::path::{Path, PathBuf};

use blinn_phong::backend::opengl::Renderer;
use blinn_phong::gl::DeviceSelector;
use blinn_phong::scene::Scene;
use blinn_phong::scene::load::LoadedScene;
use glam::{DVec2, DVec3};
use image::{Rgba, RgbaImage};

/// The repository root: scene paths in the tests' TOML are relative to it.
pub const ROOT: &str = env!("CARGO_MANIFEST_DIR");

/// A renderer on the device `BLINN_PHONG_DEVICE` names (auto when unset). Panics, naming
/// the reason, when no EGL / OpenGL 3.3 context can be created: these tests never skip.
pub fn renderer() -> Renderer {
    renderer_on(&DeviceSelector::from_flag_or_env(None))
}

/// The legacy fixed-function pipeline on the device `BLINN_PHONG_DEVICE` names; panics,
/// naming the reason, when no compatibility-profile context can be created.
pub fn legacy() -> blinn_phong::backend::legacy::LegacyRenderer {
    blinn_phong::backend::legacy::LegacyRenderer::new(&DeviceSelector::from_flag_or_env(None))
        .unwrap_or_else(|e| {
            panic!(
                "could not create a compatibility-profile context for the legacy backend: \
                 {e}\nThese tests need EGL and Mesa (Debian: libegl1 libegl-mesa0 \
                 libgl1-mesa-dri); they do not skip."
            )
        })
}

/// A renderer on `device`; panics loudly when the context cannot be created.
pub fn renderer_on(device: &DeviceSelector) -> Renderer {
    match Renderer::new(device) {
        Ok(r) => r,
        Err(e) => panic!(
            "could not create a headless EGL OpenGL 3.3 context on {device:?}: {e}\n\
             These tests need EGL (Debian: libegl1 libegl-mesa0 libgl1-mesa-dri); they do \
             not skip."
        ),
    }
}

/// Parses a scene from TOML text, with paths relative to the repository root.
pub fn scene(toml: &str) -> Scene {
    Scene::from_toml_str(toml, Path::new(ROOT), Path::new("<test scene>"))
        .unwrap_or_else(|e| panic!("test scene does not parse: {e}\n{toml}"))
}

/// Loads (meshes, textures) and renders `scene` with `renderer`.
pub fn render_scene(renderer: &mut Renderer, scene: Scene) -> RgbaImage {
    let loaded = LoadedScene::load(scene).unwrap_or_else(|e| panic!("loading the scene: {e}"));
    renderer
        .render(&loaded)
        .unwrap_or_else(|e| panic!("rendering failed: {e}"))
}

/// Renders TOML text with `renderer`.
pub fn render_with(renderer: &mut Renderer, toml: &str) -> RgbaImage {
    render_scene(renderer, scene(toml))
}

/// Renders TOML text with a fresh renderer.
pub fn render(toml: &str) -> RgbaImage {
    render_with(&mut renderer(), toml)
}

// ------------------------------------------------------------------------ camera ---

/// The scene camera rebuilt in f64 from its written-out definition (right-handed look-at,
/// OpenGL perspective, viewport over the whole image), independently of the crate's
/// matrices. Image coordinates are continuous: x to the right from the left edge, y down
/// from the top edge, in pixels; pixel (i, j) (column i, row j, top row first) covers
/// [i, i+1) x [j, j+1) and its centre is (i + 0.5, j + 0.5).
#[derive(Clone, Copy, Debug)]
pub struct Camera {
    /// Eye position.
    pub eye: DVec3,
    /// Unit view direction (towards the target).
    pub forward: DVec3,
    /// Unit right vector, `forward x up`, normalized.
    pub right: DVec3,
    /// Unit true up, `right x forward`.
    pub up: DVec3,
    /// `tan(fovy / 2)`.
    pub tan_half: f64,
    /// `width / height`.
    pub aspect: f64,
    /// Image width in pixels.
    pub width: f64,
    /// Image height in pixels.
    pub height: f64,
}

fn d3(v: [f32; 3]) -> DVec3 {
    DVec3::new(v[0].into(), v[1].into(), v[2].into())
}

impl Camera {
    /// The camera of `scene`, from the same f32 values the GPU gets.
    pub fn of(scene: &Scene) -> Self {
        let c = &scene.camera;
        let eye = DVec3::from(c.eye);
        let forward = (DVec3::from(c.target) - eye).normalize();
        let right = forward.cross(d3(c.up)).normalize();
        let up = right.cross(forward);
        let (w, h) = (
            f64::from(scene.output.width),
            f64::from(scene.output.height),
        );
        Camera {
            eye,
            forward,
            right,
            up,
            tan_half: (f64::from(c.fovy_deg).to_radians() / 2.0).tan(),
            aspect: w / h,
            width: w,
            height: h,
        }
    }

    /// Pixels per unit on the image plane at distance 1 (the focal length in pixels).
    pub fn focal_px(&self) -> f64 {
        self.height / (2.0 * self.tan_half)
    }

    /// Projects a world point to continuous image coordinates (see the type's doc).
    pub fn project(&self, p: DVec3) -> DVec2 {
        let d = p - self.eye;
        let depth = d.dot(self.forward);
        let x_ndc = d.dot(self.right) / depth / (self.tan_half * self.aspect);
        let y_ndc = d.dot(self.up) / depth / self.tan_half;
        DVec2::new(
            (x_ndc + 1.0) / 2.0 * self.width,
            (1.0 - y_ndc) / 2.0 * self.height,
        )
    }

    /// The pixel (column, row) whose square contains the projection of `p`.
    pub fn pixel_of(&self, p: DVec3) -> (u32, u32) {
        let q = self.project(p);
        (q.x.floor() as u32, q.y.floor() as u32)
    }

    /// The unit direction of the ray through the image point `q` (continuous coordinates).
    pub fn ray_through(&self, q: DVec2) -> DVec3 {
        let x_ndc = 2.0 * q.x / self.width - 1.0;
        let y_ndc = 1.0 - 2.0 * q.y / self.height;
        (self.forward
            + self.right * (x_ndc * self.tan_half * self.aspect)
            + self.up * (y_ndc * self.tan_half))
            .normalize()
    }

    /// The unit direction of the ray through the centre of pixel (i, j).
    pub fn ray(&self, i: u32, j: u32) -> DVec3 {
        self.ray_through(DVec2::new(f64::from(i) + 0.5, f64::from(j) + 0.5))
    }
}

/// Where the ray `eye + t dir` (t > 0) first meets the sphere, if it does.
pub fn ray_sphere(eye: DVec3, dir: DVec3, centre: DVec3, radius: f64) -> Option<DVec3> {
    let oc = eye - centre;
    let b = oc.dot(dir);
    let c = oc.length_squared() - radius * radius;
    let disc = b * b - c;
    if disc < 0.0 {
        return None;
    }
    let t = -b - disc.sqrt();
    (t > 0.0).then(|| eye + dir * t)
}

/// Where the ray meets the plane through `point` with normal `normal` (t > 0).
pub fn ray_plane(eye: DVec3, dir: DVec3, point: DVec3, normal: DVec3) -> Option<DVec3> {
    let denom = dir.dot(normal);
    if denom.abs() < 1e-12 {
        return None;
    }
    let t = (point - eye).dot(normal) / denom;
    (t > 0.0).then(|| eye + dir * t)
}

/// A colour in [0, 1] as the 8-bit value a UNORM8 framebuffer stores (round to nearest).
pub fn to_u8(c: f64) -> u8 {
    (c.clamp(0.0, 1.0) * 255.0).round() as u8
}

/// An RGB colour in [0, 1] as 8-bit values.
pub fn rgb_u8(c: DVec3) -> [u8; 3] {
    [to_u8(c.x), to_u8(c.y), to_u8(c.z)]
}

/// `(r, g, b)` of an image pixel.
pub fn rgb(img: &RgbaImage, x: u32, y: u32) -> [u8; 3] {
    let p = img.get_pixel(x, y).0;
    [p[0], p[1], p[2]]
}

/// Rec. 709 luminance of an 8-bit pixel, in LSB (0..=255).
pub fn luminance(p: &Rgba<u8>) -> f64 {
    0.2126 * f64::from(p[0]) + 0.7152 * f64::from(p[1]) + 0.0722 * f64::from(p[2])
}

/// The largest per-channel difference of two RGB triples.
pub fn channel_diff(a: [u8; 3], b: [u8; 3]) -> u8 {
    (0..3).map(|k| a[k].abs_diff(b[k])).max().unwrap_or(0)
}

// -------------------------------------------------------------------- comparison ---

fn pixel_diff(a: &Rgba<u8>, b: &Rgba<u8>) -> u8 {
    (0..3).map(|k| a[k].abs_diff(b[k])).max().unwrap_or(0)
}

fn same_size(a: &RgbaImage, b: &RgbaImage) {
    assert_eq!(
        a.dimensions(),
        b.dimensions(),
        "images of different sizes cannot be compared"
    );
}

/// The largest per-channel (RGB) difference over all pixels.
pub fn max_abs_diff(a: &RgbaImage, b: &RgbaImage) -> u8 {
    same_size(a, b);
    a.pixels()
        .zip(b.pixels())
        .map(|(p, q)| pixel_diff(p, q))
        .max()
        .unwrap_or(0)
}

/// How many pixels differ by more than `lsb` in some RGB channel.
pub fn count_over(a: &RgbaImage, b: &RgbaImage, lsb: u8) -> usize {
    same_size(a, b);
    a.pixels()
        .zip(b.pixels())
        .filter(|(p, q)| pixel_diff(p, q) > lsb)
        .count()
}

/// The difference, amplified so that a 1-LSB difference is visible: each channel is
/// `min(255, 32 * |a - b|)`, and any differing pixel is at least 64 in every channel.
pub fn difference_image(a: &RgbaImage, b: &RgbaImage) -> RgbaImage {
    same_size(a, b);
    RgbaImage::from_fn(a.width(), a.height(), |x, y| {
        let (p, q) = (a.get_pixel(x, y), b.get_pixel(x, y));
        let floor = if pixel_diff(p, q) > 0 { 64 } else { 0 };
        let ch = |k: usize| (u32::from(p[k].abs_diff(q[k])) * 32).clamp(floor, 255) as u8;
        Rgba([ch(0), ch(1), ch(2), 255])
    })
}

/// `target/test-output/` of this repository (created on demand).
pub fn output_dir() -> PathBuf {
    let dir = Path::new(ROOT).join("target").join("test-output");
    std::fs::create_dir_all(&dir).unwrap_or_else(|e| panic!("creating {}: {e}", dir.display()));
    dir
}

/// Writes `<name>-actual.png` and, with an expected image, `<name>-expected.png` and
/// `<name>-difference.png` under `target/test-output/`; returns a line naming them.
pub fn save_failure_images(name: &str, actual: &RgbaImage, expected: Option<&RgbaImage>) -> String {
    let dir = output_dir();
    let mut written = Vec::new();
    let mut save = |suffix: &str, img: &RgbaImage| {
        let path = dir.join(format!("{name}-{suffix}.png"));
        match img.save(&path) {
            Ok(()) => written.push(path.display().to_string()),
            Err(e) => written.push(format!("(could not write {}: {e})", path.display())),
        }
    };
    save("actual", actual);
    if let Some(e) = expected {
        save("expected", e);
        save("difference", &difference_image(actual, e));
    }
    format!("images written: {}", written.join(", "))
}

/// Panics with `message` after writing the failure images.
pub fn fail(name: &str, actual: &RgbaImage, expected: Option<&RgbaImage>, message: &str) -> ! {
    let files = save_failure_images(name, actual, expected);
    panic!("{name}: {message}\n{files}")
}

/// Asserts `condition`; otherwise writes the images and panics with the message.
pub fn check(
    condition: bool,
    name: &str,
    actual: &RgbaImage,
    expected: Option<&RgbaImage>,
    message: impl FnOnce() -> String,
) {
    if !condition {
        fail(name, actual, expected, &message());
    }
}

/// Asserts that at most `max_count` pixels differ by more than `lsb`; on failure writes
/// the actual, expected and difference images and names them.
pub fn assert_images_close(
    name: &str,
    actual: &RgbaImage,
    expected: &RgbaImage,
    lsb: u8,
    max_count: usize,
) {
    let over = count_over(actual, expected, lsb);
    check(over <= max_count, name, actual, Some(expected), || {
        format!(
            "{over} pixels differ by more than {lsb} LSB (allowed {max_count}); largest \
             difference {} LSB",
            max_abs_diff(actual, expected)
        )
    });
}

/// Which pixels are not the background colour `bg`.
pub fn coverage(img: &RgbaImage, bg: [u8; 3]) -> Vec<bool> {
    img.pixels().map(|p| [p[0], p[1], p[2]] != bg).collect()
}

/// An image where `mask` is white and the rest black (for failure images).
pub fn mask_image(width: u32, height: u32, mask: &[bool]) -> RgbaImage {
    RgbaImage::from_fn(width, height, |x, y| {
        let v = if mask[(y * width + x) as usize] {
            255
        } else {
            0
        };
        Rgba([v, v, v, 255])
    })
}

/// The depth-tie scenes' camera, light and objects, as TOML: the eye at (0, 0, 3) and two
/// planes facing it in z = 0 with the same two triangles (bit-identical depths), the first
/// red, the second green. [`pull_towards_the_eye`] then makes the second the nearer one in
/// the front-to-back draw order.
pub const TIED_PLANES: &str = "[camera]\neye = [0.0, 0.0, 3.0]\n\
    [[light]]\nposition = [0.0, 0.0, 3.0]\n\
    [[object]]\nprimitive = \"plane\"\nrotate_deg = [90.0, 0.0, 0.0]\n\
    [object.material]\ndiffuse = [1.0, 0.0, 0.0]\nspecular = [0.0, 0.0, 0.0]\n\
    [[object]]\nprimitive = \"plane\"\nrotate_deg = [90.0, 0.0, 0.0]\n\
    [object.material]\ndiffuse = [0.0, 1.0, 0.0]\nspecular = [0.0, 0.0, 0.0]\n";

/// Adds to object `index` of `scene` a small triangle behind the eye of [`TIED_PLANES`]
/// (world z = 4, clipped away): it draws nothing but pulls the object's bounding sphere
/// towards the eye, so `front_to_back` draws it first.
pub fn pull_towards_the_eye(scene: &mut LoadedScene, index: usize) {
    let mut mesh = (*scene.objects[index].mesh).clone();
    let base = mesh.positions.len() as u32;
    // Object y is world z under the planes' rotation.
    for p in [[0.0, 4.0, 0.0], [0.1, 4.0, 0.0], [0.0, 4.0, 0.1]] {
        mesh.positions.push(glam::Vec3::from(p));
        mesh.normals.push(glam::Vec3::Y);
        if let Some(t) = mesh.texcoords.as_mut() {
            t.push(glam::Vec2::ZERO);
        }
    }
    mesh.indices.extend([base, base + 1, base + 2]);
    scene.objects[index].mesh = std::sync::Arc::new(mesh);
}
