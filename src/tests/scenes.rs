//! The example scenes in `assets/scenes/`: every file parses, loads and renders to an image
//! that is not all background; each scene has the feature its header comment promises; and
//! `default.toml` is the bundled default scene.

use std::path::{Path, PathBuf};

use crate::backend::opengl::Renderer;
use crate::gl::DeviceSelector;
use crate::scene::lighting::{ShaderSet, ShadingModel};
use crate::scene::load::LoadedScene;
use crate::scene::{DEFAULT_SCENE_TOML, Light, Scene, Shape};

/// The scenes the project promises, one per feature.
const EXPECTED: [&str; 12] = [
    "default.toml",
    "bunny-mesh.toml",
    "textured-crate.toml",
    "checker-plane.toml",
    "sphere-highlight.toml",
    "coarse-sphere-gouraud.toml",
    "large-triangle.toml",
    "flat-cube.toml",
    "directional-light.toml",
    "multiple-lights.toml",
    "torus.toml",
    "tutorial-shaders.toml",
];

fn scenes_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/scenes")
}

fn scene_path(name: &str) -> PathBuf {
    scenes_dir().join(name)
}

/// Every `.toml` file in `assets/scenes/`, sorted.
fn scene_files() -> Vec<PathBuf> {
    let dir = scenes_dir();
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.expect("directory entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    files
}

fn renderer() -> Renderer {
    let device = DeviceSelector::from_flag_or_env(None);
    Renderer::new(&device)
        .unwrap_or_else(|e| panic!("could not create a headless OpenGL context on {device:?}: {e}"))
}

fn load(path: &Path) -> Scene {
    Scene::load(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// Loads `scene` at `size` (with `shading` when given) and renders it.
fn render(
    renderer: &mut Renderer,
    mut scene: Scene,
    size: (u32, u32),
    shading: Option<ShadingModel>,
) -> Result<image::RgbaImage, String> {
    (scene.output.width, scene.output.height) = size;
    if let Some(shading) = shading {
        scene.render.shading = shading;
    }
    scene.validate().map_err(|e| format!("apply: {e}"))?;
    let loaded = LoadedScene::load(scene).map_err(|e| format!("load: {e}"))?;
    renderer.render(&loaded).map_err(|e| format!("render: {e}"))
}

/// The background colour as the 8-bit image holds it (written as is, no gamma).
fn background_u8(scene: &Scene) -> [u8; 3] {
    scene
        .output
        .background
        .map(|c| (c.clamp(0.0, 1.0) * 255.0).round() as u8)
}

/// The fraction of pixels that differ from `bg` by more than 2 in some channel.
fn foreground_fraction(image: &image::RgbaImage, bg: [u8; 3]) -> f64 {
    let differs = image
        .pixels()
        .filter(|p| (0..3).any(|i| p.0[i].abs_diff(bg[i]) > 2))
        .count();
    differs as f64 / f64::from(image.width() * image.height())
}

/// The brightest pixel's channel sum (0..=765).
fn peak(image: &image::RgbaImage) -> u32 {
    image
        .pixels()
        .map(|p| u32::from(p.0[0]) + u32::from(p.0[1]) + u32::from(p.0[2]))
        .max()
        .unwrap_or(0)
}

#[test]
fn every_promised_scene_exists() {
    let missing: Vec<&str> = EXPECTED
        .iter()
        .copied()
        .filter(|n| !scene_path(n).is_file())
        .collect();
    assert!(
        missing.is_empty(),
        "missing from assets/scenes/: {missing:?}"
    );
}

#[test]
fn every_scene_has_a_header_comment() {
    for path in scene_files() {
        let text = std::fs::read_to_string(&path).unwrap();
        let header: Vec<&str> = text.lines().take_while(|l| l.starts_with('#')).collect();
        assert!(
            header.len() >= 2,
            "{}: should open with a comment of at least two lines saying what it shows",
            path.display()
        );
    }
}

#[test]
fn every_scene_parses_loads_and_renders_something() {
    let files = scene_files();
    assert!(
        files.len() >= EXPECTED.len(),
        "only {} scene files",
        files.len()
    );
    let mut renderer = renderer();
    let mut failures = Vec::new();
    for path in &files {
        let scene = match Scene::load(path) {
            Ok(s) => s,
            Err(e) => {
                failures.push(format!("{}: parse: {e}", path.display()));
                continue;
            }
        };
        let bg = background_u8(&scene);
        match render(&mut renderer, scene, (64, 48), None) {
            Ok(image) => {
                assert_eq!(image.dimensions(), (64, 48), "{}", path.display());
                let fg = foreground_fraction(&image, bg);
                if fg < 0.02 {
                    failures.push(format!(
                        "{}: only {:.1}% of the pixels differ from the background {bg:?}",
                        path.display(),
                        fg * 100.0
                    ));
                }
            }
            Err(e) => failures.push(format!("{}: {e}", path.display())),
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn default_toml_is_the_bundled_default() {
    let mut file = load(&scene_path("default.toml"));
    let bundled = Scene::bundled_default();
    assert!(
        matches!(file.objects[0].shape, Shape::Bunny),
        "default.toml should keep primitive = \"bunny\""
    );
    file.base_dir = bundled.base_dir.clone();
    assert_eq!(file, bundled);
}

#[test]
fn default_toml_has_the_bundled_text_below_its_header() {
    // Same settings written the same way: only comment lines may differ.
    let settings = |t: &str| -> Vec<String> {
        t.lines()
            .map(str::trim)
            .filter(|l| !l.is_empty() && !l.starts_with('#'))
            .map(str::to_owned)
            .collect()
    };
    let text = std::fs::read_to_string(scene_path("default.toml")).unwrap();
    assert_eq!(settings(&text), settings(DEFAULT_SCENE_TOML));
}

fn material_texture(scene: &Scene) -> Option<&Path> {
    scene.objects[0].material.texture.as_deref()
}

/// Each scene has the feature its name and header promise.
#[test]
fn each_scene_shows_its_feature() {
    let s = |n: &str| load(&scene_path(n));

    let bunny = s("bunny-mesh.toml");
    match &bunny.objects[0].shape {
        Shape::Mesh(p) => {
            assert!(p.ends_with("models/bunny.obj"), "{}", p.display());
            assert!(p.is_file(), "{}", p.display());
        }
        other => panic!("bunny-mesh.toml: expected a mesh, got {other:?}"),
    }

    let crate_scene = s("textured-crate.toml");
    match &crate_scene.objects[0].shape {
        Shape::Mesh(p) => assert!(p.ends_with("models/crate.obj"), "{}", p.display()),
        other => panic!("textured-crate.toml: expected a mesh, got {other:?}"),
    }
    let loaded = LoadedScene::load(crate_scene).unwrap();
    assert!(
        loaded.objects.iter().all(|o| o.texture.is_some()),
        "textured-crate.toml: the crate's MTL texture did not load"
    );
    let r = loaded.scene.objects[0].rotate_deg;
    assert!(
        r.iter().filter(|a| a.abs() > 5.0).count() >= 2,
        "textured-crate.toml: should be turned about two axes to show three faces, {r:?}"
    );

    let checker = s("checker-plane.toml");
    assert!(matches!(checker.objects[0].shape, Shape::Plane { .. }));
    assert!(
        material_texture(&checker).is_some_and(|t| t.ends_with("textures/checker.png")),
        "checker-plane.toml: {:?}",
        material_texture(&checker)
    );
    assert!(
        LoadedScene::load(checker).unwrap().objects[0]
            .texture
            .is_some()
    );

    let sphere = s("sphere-highlight.toml");
    assert!(matches!(sphere.objects[0].shape, Shape::Sphere { .. }));
    assert!(sphere.objects[0].material.shininess.unwrap_or(64.0) >= 128.0);

    let coarse = s("coarse-sphere-gouraud.toml");
    assert_eq!(
        coarse.objects[0].shape,
        Shape::Sphere {
            segments: 12,
            rings: 6
        }
    );
    assert_eq!(coarse.render.shading, ShadingModel::Gouraud);

    let plane = s("large-triangle.toml");
    assert_eq!(plane.objects[0].shape, Shape::Plane { segments: 1 });
    assert!(matches!(plane.lights[..], [l] if !l.is_directional()));

    let cube = s("flat-cube.toml");
    assert_eq!(cube.objects[0].shape, Shape::Cube);
    assert_eq!(cube.render.shading, ShadingModel::Flat);

    let directional = s("directional-light.toml");
    assert!(directional.lights.iter().any(Light::is_directional));

    let multi = s("multiple-lights.toml");
    assert_eq!(multi.render.shaders, ShaderSet::Corrected);
    assert_eq!(multi.lights.len(), 3);
    let colours: Vec<[f32; 3]> = multi.lights.iter().map(|l| l.diffuse).collect();
    assert!(
        colours[0] != colours[1] && colours[1] != colours[2] && colours[0] != colours[2],
        "multiple-lights.toml: the three lights should have different colours, {colours:?}"
    );

    let torus = s("torus.toml");
    assert!(matches!(torus.objects[0].shape, Shape::Torus { .. }));

    let tutorial = s("tutorial-shaders.toml");
    assert_eq!(tutorial.render.shaders, ShaderSet::Tutorial);
    assert_eq!(tutorial.lights.len(), 1);
    let l = tutorial.lights[0];
    assert_eq!(l.ambient, [0.6, 0.3, 0.0]);
    assert_eq!(l.diffuse, [1.0, 0.5, 0.0]);
    assert_eq!(l.specular, [0.0, 1.0, 0.0]);
}

/// The two Gouraud scenes show what the tutorial says: per-vertex lighting misses a
/// highlight that per-fragment (Phong) shading finds on the same mesh.
#[test]
fn gouraud_misses_the_highlight_phong_finds() {
    let mut renderer = renderer();
    for name in ["coarse-sphere-gouraud.toml", "large-triangle.toml"] {
        let scene = load(&scene_path(name));
        let size = (160, 120);
        let phong = render(
            &mut renderer,
            scene.clone(),
            size,
            Some(ShadingModel::Phong),
        )
        .unwrap_or_else(|e| panic!("{name}: {e}"));
        let gouraud = render(&mut renderer, scene, size, Some(ShadingModel::Gouraud))
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        let (p, g) = (peak(&phong), peak(&gouraud));
        assert!(
            p >= 600 && p > g + 150,
            "{name}: the Phong peak ({p}/765) should be a bright highlight well above the \
             Gouraud peak ({g}/765)"
        );
    }
}
