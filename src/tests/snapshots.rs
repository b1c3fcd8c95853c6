//! Snapshot tests: renders compared with reference PNGs under `tests/snapshots/`.
//!
//! The references were made on Mesa's llvmpipe (software rasterizer). Re-bless them, after
//! a deliberate change in the rendering, with
//!
//! ```text
//! BLINN_PHONG_BLESS=1 cargo test --test snapshots
//! ```
//!
//! and look at every changed PNG before committing it. A missing reference fails the test;
//! only `BLINN_PHONG_BLESS=1` writes one. These tests render on the software device unless
//! `BLINN_PHONG_DEVICE` names another; the references are not meant to survive other
//! drivers.

use crate::tests::common;

use std::path::{Path, PathBuf};

use crate::gl::{DEVICE_ENV, DeviceSelector};
use crate::scene::Scene;
use crate::scene::lighting::{FlatMethod, ReflectionModel, ShaderSet, ShadingModel};
use image::RgbaImage;

/// Bless mode: write the references instead of comparing.
const BLESS_ENV: &str = "BLINN_PHONG_BLESS";

/// The size of every snapshot (small, to keep the references small).
const SIZE: (u32, u32) = (256, 192);

/// Tolerance: llvmpipe against llvmpipe is bit-exact run to run (measured: 0 pixels differ
/// between runs, and between a normal and a `MESA_GL_VERSION_OVERRIDE=3.3` context). Up to
/// 0.1% of the pixels (49 of 256x192) may differ by 1 LSB to allow another LLVM or Mesa
/// version's rounding of the same arithmetic; no pixel may differ by more than 1 LSB, so
/// any real change in the lighting, geometry or texturing fails. Not meant to survive
/// other drivers.
const TOLERANCE_LSB: u8 = 1;
const TOLERANCE_FRACTION: f64 = 0.001;

fn reference_path(name: &str) -> PathBuf {
    Path::new(common::ROOT)
        .join("tests")
        .join("snapshots")
        .join(format!("{name}.png"))
}

fn blessing() -> bool {
    std::env::var(BLESS_ENV).is_ok_and(|v| v == "1")
}

/// Renders `scene` and compares it with (or, blessing, writes) `tests/snapshots/<name>.png`.
fn check_snapshot(name: &str, scene: Scene) {
    assert_eq!(
        (scene.output.width, scene.output.height),
        SIZE,
        "snapshot size"
    );
    // The software device unless the environment names one (the references are llvmpipe's).
    let device = if std::env::var_os(DEVICE_ENV).is_some() {
        DeviceSelector::from_flag_or_env(None)
    } else {
        DeviceSelector::Software
    };
    let mut renderer = common::renderer_on(&device);
    let actual = common::render_scene(&mut renderer, scene);
    let path = reference_path(name);
    if blessing() {
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        image::DynamicImage::ImageRgba8(actual)
            .into_rgb8()
            .save(&path)
            .unwrap_or_else(|e| panic!("writing {}: {e}", path.display()));
        println!("blessed {} ({BLESS_ENV}=1)", path.display());
        return;
    }
    if !path.exists() {
        let files = common::save_failure_images(&format!("snapshot-{name}"), &actual, None);
        panic!(
            "missing reference {}: create it with `{BLESS_ENV}=1 cargo test --test snapshots` \
             and look at it before committing it\n{files}",
            path.display()
        );
    }
    let expected: RgbaImage = image::open(&path)
        .unwrap_or_else(|e| panic!("reading {}: {e}", path.display()))
        .to_rgba8();
    assert_eq!(
        expected.dimensions(),
        actual.dimensions(),
        "{}: reference size differs; re-bless with {BLESS_ENV}=1 if the change is deliberate",
        path.display()
    );
    let pixels = (actual.width() * actual.height()) as f64;
    let max_count = (pixels * TOLERANCE_FRACTION).floor() as usize;
    let any = common::count_over(&actual, &expected, 0);
    let over = common::count_over(&actual, &expected, TOLERANCE_LSB);
    let max = common::max_abs_diff(&actual, &expected);
    println!(
        "snapshot {name}: {any} px differ, {over} by more than {TOLERANCE_LSB} LSB, largest \
         {max} LSB"
    );
    let name = format!("snapshot-{name}");
    common::check(
        over == 0 && any <= max_count,
        &name,
        &actual,
        Some(&expected),
        || {
            format!(
                "differs from {}: {any} px differ (allowed {max_count} by at most \
                 {TOLERANCE_LSB} LSB), {over} by more than {TOLERANCE_LSB} LSB, largest {max} \
                 LSB; if the change is deliberate, re-bless with {BLESS_ENV}=1",
                path.display()
            )
        },
    );
}

/// The bundled default scene at 256x192 with the given options.
fn default_scene(shaders: ShaderSet, shading: ShadingModel, reflection: ReflectionModel) -> Scene {
    let mut s = Scene::bundled_default();
    s.render.shading = shading;
    s.render.reflection = reflection;
    s.render.shaders = shaders;
    s.render.flat_method = FlatMethod::Duplicate;
    (s.output.width, s.output.height) = SIZE;
    s.validate().expect("the options are valid");
    s
}

macro_rules! default_scene_snapshot {
    ($test:ident, $name:literal, $set:ident, $shading:ident, $reflection:ident) => {
        #[test]
        fn $test() {
            check_snapshot(
                $name,
                default_scene(
                    ShaderSet::$set,
                    ShadingModel::$shading,
                    ReflectionModel::$reflection,
                ),
            );
        }
    };
}

default_scene_snapshot!(
    snapshot_default_corrected_flat_phong,
    "default-corrected-flat-phong",
    Corrected,
    Flat,
    Phong
);
default_scene_snapshot!(
    snapshot_default_corrected_flat_blinn_phong,
    "default-corrected-flat-blinn-phong",
    Corrected,
    Flat,
    BlinnPhong
);
default_scene_snapshot!(
    snapshot_default_corrected_gouraud_phong,
    "default-corrected-gouraud-phong",
    Corrected,
    Gouraud,
    Phong
);
default_scene_snapshot!(
    snapshot_default_corrected_gouraud_blinn_phong,
    "default-corrected-gouraud-blinn-phong",
    Corrected,
    Gouraud,
    BlinnPhong
);
default_scene_snapshot!(
    snapshot_default_corrected_phong_phong,
    "default-corrected-phong-phong",
    Corrected,
    Phong,
    Phong
);
default_scene_snapshot!(
    snapshot_default_corrected_phong_blinn_phong,
    "default-corrected-phong-blinn-phong",
    Corrected,
    Phong,
    BlinnPhong
);
default_scene_snapshot!(
    snapshot_default_tutorial_phong_phong,
    "default-tutorial-phong-phong",
    Tutorial,
    Phong,
    Phong
);
default_scene_snapshot!(
    snapshot_default_tutorial_phong_blinn_phong,
    "default-tutorial-phong-blinn-phong",
    Tutorial,
    Phong,
    BlinnPhong
);

/// The textured crate with its MTL material (map_Kd crate.png, Ka 1, Kd 1, Ks 0.5) but
/// shininess 8 instead of the MTL's 32, turned so that three faces show, under one point
/// light placed so that the right (+X) face carries a broad highlight (N.H up to about
/// 0.88, specular factor about 0.35): the snapshot then also guards how each set combines
/// the texture with the specular term.
const CRATE: &str = r#"
[output]
width = 256
height = 192
background = [0.1, 0.1, 0.12]

[camera]
eye = [0.0, 0.0, 6.0]
fovy_deg = 45.0

[render]
shading = "phong"
reflection = "blinn-phong"
shaders = "corrected"

[[light]]
type = "point"
position = [4.0, 2.5, 4.0]
ambient = [0.25, 0.25, 0.25]

[[object]]
mesh = "assets/models/crate.obj"
rotate_deg = [25.0, -35.0, 0.0]
[object.material]
shininess = 8.0
"#;

#[test]
fn snapshot_textured_crate() {
    check_snapshot("crate-corrected-phong-blinn-phong", common::scene(CRATE));
}

#[test]
fn snapshot_textured_crate_tutorial() {
    let text = CRATE.replace("shaders = \"corrected\"", "shaders = \"tutorial\"");
    check_snapshot("crate-tutorial-phong-blinn-phong", common::scene(&text));
}
