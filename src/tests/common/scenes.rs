//! Scenes from TOML text, loaded and rendered; the depth-tie scene.

use std::path::Path;

use crate::backend::opengl::Renderer;
use crate::scene::Scene;
use crate::scene::load::LoadedScene;
use image::RgbaImage;

use super::{Camera, ROOT, renderer};

/// Parses a scene from TOML text, with paths relative to the repository root.
pub fn scene(toml: &str) -> Scene {
    Scene::from_toml_str(toml, Path::new(ROOT), Path::new("<test scene>"))
        .unwrap_or_else(|e| panic!("test scene does not parse: {e}\n{toml}"))
}

/// An example scene of `assets/scenes/`, parsed.
pub fn example(name: &str) -> Scene {
    let path = Path::new(ROOT).join("assets/scenes").join(name);
    Scene::load(&path).unwrap_or_else(|e| panic!("{name}: {e}"))
}

/// Parses and loads (meshes, textures) a scene from TOML text.
pub fn load(toml: &str) -> LoadedScene {
    LoadedScene::load(scene(toml)).unwrap_or_else(|e| panic!("loading the test scene: {e}\n{toml}"))
}

/// A 32x24 scene of one 16x8 sphere on a (0.25, 0.5, 1.0) background, with `extra` TOML
/// (lights, options) before the object, loaded.
pub fn small_sphere(extra: &str) -> LoadedScene {
    load(&format!(
        "[output]\nwidth = 32\nheight = 24\nbackground = [0.25, 0.5, 1.0]\n{extra}\n\
         [[object]]\nprimitive = \"sphere\"\nsegments = 16\nrings = 8\n"
    ))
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

/// Renders TOML text with `renderer`; with the scene's camera, to say where things land.
pub fn render_with_camera(renderer: &mut Renderer, toml: &str) -> (Camera, RgbaImage) {
    let scene = scene(toml);
    let camera = Camera::of(&scene);
    (camera, render_scene(renderer, scene))
}

/// Renders TOML text with a fresh renderer.
pub fn render(toml: &str) -> RgbaImage {
    render_with(&mut renderer(), toml)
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

/// Panics unless `gl` is within the bounds of `src/tests/reference.rs` of `reference`: no
/// pixel more than 2 LSB apart, at most 0.01% of them more than 1; prints both figures.
pub fn assert_reference_bounds(name: &str, gl: &RgbaImage, reference: &RgbaImage) {
    let max = super::max_abs_diff(gl, reference);
    let over1 = super::count_over(gl, reference, 1);
    println!("{name}: GL against reference: max {max} LSB, {over1} px over 1 LSB");
    let pixels = (gl.width() * gl.height()) as usize;
    assert!(
        max <= 2 && over1 * 10_000 <= pixels,
        "{name}: GL against reference: max {max} LSB, {over1} px over 1 LSB"
    );
}

/// `loaded` drawn by GL and by the reference backend, held to [`assert_reference_bounds`].
pub fn gl_and_reference(name: &str, loaded: &LoadedScene) -> (RgbaImage, RgbaImage) {
    let gl = renderer().render(loaded).expect("GL render");
    let reference = crate::backend::reference::render(loaded).expect("reference render");
    assert_reference_bounds(name, &gl, &reference);
    (gl, reference)
}
