//! The numerical stress suite (src/lab/stress/): one test per hazard, the tutorial set's
//! documented behaviour, and randomised scenes (proptest).
//!
//! Each hazard test renders its case with every shader set under the shading /
//! reflection combinations, on OpenGL (RGBA32F framebuffer) and on the f64 reference, and
//! fails with every failed check listed: NaN/Inf in a float image, GL outside the case's
//! bound against the reference, the defined behaviour's property, the twin scene. Where the
//! tutorial set evaluates an operation GLSL leaves undefined, its result is recorded in
//! STABILITY.md and not required to agree; the tests below the hazard list pin down what it
//! is on llvmpipe and in the reference.

use crate::tests::common;

use std::cell::RefCell;

use crate::backend::opengl::Renderer;
use crate::backend::{Backend, Backends};
use crate::gl::DeviceSelector;
use crate::lab::stress::{self, COMBOS, Combo, RandomParams, far};
use crate::scene::lighting::{FlatMethod, Origin, ReflectionModel, ShaderSet, ShadingModel};
use crate::scene::skip::Skips;
use common::{legacy, renderer};
use proptest::prelude::*;

fn is_llvmpipe(renderer: &Renderer) -> bool {
    renderer.info().renderer.contains("llvmpipe")
}

/// Runs the case with every set and fails listing every failed check.
fn check(name: &str) {
    let case = stress::case(name).unwrap_or_else(|| panic!("no stress case {name:?}"));
    let mut r = renderer();
    let mut failures = Vec::new();
    for set in stress::SETS {
        let samples = stress::run_case(&mut r, &case, set)
            .unwrap_or_else(|e| panic!("{name} ({set}) did not render: {e}"));
        assert!(!samples.is_empty());
        for s in samples {
            for f in &s.failures {
                failures.push(format!("{set} {}: {f}", s.combo));
            }
        }
    }
    let samples = stress::run_legacy_case(&legacy(), &case)
        .unwrap_or_else(|e| panic!("{name} (legacy) did not render: {e}"));
    assert!(!samples.is_empty());
    for s in samples {
        for f in &s.failures {
            failures.push(format!("legacy {}: {f}", s.combo));
        }
    }
    assert!(
        failures.is_empty(),
        "{name}: {} failed checks:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

macro_rules! hazards {
    ($($test:ident => $case:literal,)*) => {
        $(
            #[test]
            fn $test() {
                check($case);
            }
        )*
        /// Every case a test above runs.
        const TESTED: &[&str] = &[$($case),*];
    };
}

hazards! {
    shininess_0 => "shininess-0",
    shininess_1e_6 => "shininess-1e-6",
    shininess_0_5 => "shininess-0.5",
    shininess_1 => "shininess-1",
    shininess_128 => "shininess-128",
    shininess_1e4 => "shininess-1e4",
    light_behind => "light-behind",
    n_dot_l_zero => "n-dot-l-zero",
    l_equals_minus_v => "l-equals-minus-v",
    light_at_point => "light-at-point",
    camera_tangent => "camera-tangent",
    camera_at_vertex => "camera-at-vertex",
    zero_normals => "zero-normals",
    zero_normals_mixed => "zero-normals-mixed",
    // Normals are normalized on the CPU in f64 before upload (mesh::unit_normal), so
    // llvmpipe's flush of f32 denormals cannot zero them.
    denormal_normals => "denormal-normals",
    tiny_normals => "tiny-normals",
    huge_normals => "huge-normals",
    non_finite_normals => "non-finite-normals",
    zero_area_triangles => "zero-area-triangles",
    sliver_triangles => "sliver-triangles",
    scale_1e_3_1_1e3 => "scale-1e-3-1-1e3",
    scale_1e_3_1e3_1 => "scale-1e-3-1e3-1",
    mirror => "mirror",
    singular_scale => "singular-scale",
    near_far_1e3 => "near-far-1e3",
    near_far_1e5 => "near-far-1e5",
    near_far_1e7 => "near-far-1e7",
    near_far_1e7_far => "near-far-1e7-far",
    scene_scale_1e_6 => "scene-scale-1e-6",
    scene_scale_1e6 => "scene-scale-1e6",
    tiny_triangles_1e_6 => "tiny-triangles-1e-6",
    small_triangles_0_1px => "small-triangles-0.1px",
    huge_triangles_1e5 => "huge-triangles-1e5",
    huge_triangles_1e6 => "huge-triangles-1e6",
}

#[test]
fn every_case_has_a_test_and_a_unique_name() {
    let names: Vec<&str> = stress::cases().iter().map(|c| c.name).collect();
    let mut sorted = names.clone();
    sorted.sort_unstable();
    sorted.dedup();
    assert_eq!(sorted.len(), names.len(), "duplicate case names: {names:?}");
    let mut tested = TESTED.to_vec();
    tested.sort_unstable();
    assert_eq!(
        sorted, tested,
        "each case needs its test in src/tests/stress.rs"
    );
}

// ------------------------------------------------- the tutorial set's behaviour ---

fn combo(shading: ShadingModel, reflection: ReflectionModel) -> Combo {
    Combo {
        shading,
        flat_method: FlatMethod::Duplicate,
        reflection,
    }
}

/// Tutorial set, shininess 0, Phong reflection: where V.R <= 0 and N.L > 0 the shaders
/// compute pow(0, 0). The reference's f64 powf gives 1 (full specular, 0.3); llvmpipe
/// gives 0 with a uniform exponent (REFERENCE.md), 77 LSB apart.
#[test]
fn tutorial_pow_0_0_is_the_drivers() {
    let mut r = renderer();
    let case = stress::case("shininess-0").unwrap();
    let c = combo(ShadingModel::Phong, ReflectionModel::Phong);
    let (gl, reference) = stress::render_case(&mut r, &case, ShaderSet::Tutorial, c).unwrap();
    assert_eq!(stress::count_nonfinite(&gl), 0);
    // Pixels with N.L > 0 (diffuse present) and specular in the reference but not on GL.
    let differ = gl
        .iter()
        .zip(&reference.pixels)
        .zip(&reference.covered)
        .filter(|((g, f), c)| **c && (f64::from(g[2]) - f[2]).abs() > 0.29)
        .count();
    if is_llvmpipe(&r) {
        assert!(
            differ > 100,
            "llvmpipe's pow(0, 0) is 0: expected many pixels 0.3 apart, got {differ}"
        );
    }
    // The corrected set defines 0^0 = 1 on both.
    let (gl, reference) = stress::render_case(&mut r, &case, ShaderSet::Corrected, c).unwrap();
    let max = gl
        .iter()
        .zip(&reference.pixels)
        .map(|(g, f)| {
            (0..3)
                .map(|i| (f64::from(g[i]) - f[i]).abs())
                .fold(0.0, f64::max)
        })
        .fold(0.0, f64::max);
    assert!(
        max < 1e-3,
        "corrected set: GL and reference differ by {max}"
    );
}

/// Tutorial set, zero normals: normalize(0) is NaN in the reference (as in GLSL on
/// llvmpipe), and the reference propagates it to the pixel (Rust's clamp keeps NaN);
/// llvmpipe's clamp and `dot(N, L) > 0` drop it, leaving ambient only, so no NaN reaches
/// its framebuffer. The corrected set gives ambient only on both.
#[test]
fn tutorial_normalize_of_zero_is_nan_in_the_reference_and_ambient_on_llvmpipe() {
    let mut r = renderer();
    let case = stress::case("zero-normals").unwrap();
    let c = combo(ShadingModel::Phong, ReflectionModel::BlinnPhong);
    let (gl, reference) = stress::render_case(&mut r, &case, ShaderSet::Tutorial, c).unwrap();
    let covered = reference.covered_count();
    let nan = reference
        .pixels
        .iter()
        .zip(&reference.covered)
        .filter(|(p, c)| **c && p.iter().all(|v| v.is_nan()))
        .count();
    assert_eq!(nan, covered, "every covered reference pixel is NaN");
    if is_llvmpipe(&r) {
        assert_eq!(stress::count_nonfinite(&gl), 0);
        let ambient = gl
            .iter()
            .zip(&reference.covered)
            .filter(|(p, c)| **c && p[..3].iter().all(|v| (v - 0.1).abs() < 1e-6))
            .count();
        assert_eq!(
            ambient, covered,
            "llvmpipe: ambient only where the normal is zero"
        );
    }
}

/// Tutorial set, L = -V (Blinn-Phong): normalize(L + V) of a zero vector at the centre
/// vertex. Gouraud spreads the reference's NaN over the triangles around it.
#[test]
fn tutorial_half_vector_of_opposite_directions_is_nan_in_the_reference() {
    let mut r = renderer();
    let case = stress::case("l-equals-minus-v").unwrap();
    let c = combo(ShadingModel::Gouraud, ReflectionModel::BlinnPhong);
    let (gl, reference) = stress::render_case(&mut r, &case, ShaderSet::Tutorial, c).unwrap();
    let nan = reference
        .pixels
        .iter()
        .flatten()
        .filter(|v| v.is_nan())
        .count();
    assert!(nan > 0, "the reference's normalize(0) is NaN");
    if is_llvmpipe(&r) {
        assert_eq!(
            stress::count_nonfinite(&gl),
            0,
            "llvmpipe's normalize(0) is 0 here"
        );
    }
}

// ------------------------------------------------------------- random scenes ---

thread_local! {
    static RENDERER: RefCell<Option<Renderer>> = const { RefCell::new(None) };
}

fn random_params() -> impl Strategy<Value = RandomParams> {
    let scale = prop::array::uniform3(-3.0f32..3.0).prop_map(|e| e.map(|x| 10f32.powf(x)));
    let angles = prop::array::uniform3(-180.0f32..180.0);
    let direction = (-180.0f32..180.0, -90.0f32..90.0).prop_map(|(a, e)| [a, e]);
    let camera = (-180.0f32..180.0, -80.0f32..80.0).prop_map(|(a, e)| [a, e]);
    let shininess = prop_oneof![
        1 => Just(0.0f32),
        4 => (-3.0f32..4.0).prop_map(|x| 10f32.powf(x)),
    ];
    (
        0u8..4,
        scale,
        angles,
        direction,
        prop::option::weighted(0.75, 1.5f32..100.0),
        camera,
        2.0f32..20.0,
        shininess,
        0u8..COMBOS.len() as u8,
    )
        .prop_map(
            |(
                shape,
                scale,
                rotate_deg,
                light_dir_deg,
                light_distance,
                camera_dir_deg,
                camera_distance,
                shininess,
                combo,
            )| {
                RandomParams {
                    shape,
                    scale,
                    rotate_deg,
                    light_dir_deg,
                    light_distance,
                    camera_dir_deg,
                    camera_distance,
                    shininess,
                    combo,
                }
            },
        )
}

proptest! {
    // About 10 ms a scene; the bunny's OBJ is parsed again for each of its scenes.
    // A fixed seed: the same 48 scenes every run, so CI does not pass or fail by draw
    // (`PROPTEST_RNG_SEED` does not override a fixed seed; change it here to explore).
    // A random draw once found a thin cube (scale y 0.003, shininess 0) with one interior
    // pixel 89 LSB apart; see the notes of issue 11.
    #![proptest_config(ProptestConfig {
        cases: 48,
        failure_persistence: None,
        rng_seed: proptest::test_runner::RngSeed::Fixed(0x5eed_b11f),
        ..ProptestConfig::default()
    })]

    /// Randomised scenes within the documented ranges (stress::RANDOM_RANGES): no NaN or
    /// Inf on either backend, GL within the accuracy bound of the reference off the
    /// silhouette, at most stress::RANDOM_SILHOUETTE_TIES depth ties on it.
    #[test]
    fn random_scenes_are_finite_and_agree(p in random_params()) {
        let sample = RENDERER.with(|cell| {
            let mut cell = cell.borrow_mut();
            // No skips: both backends draw both sides of every object (check_random gives
            // the reference the renderer's skips).
            let r = cell.get_or_insert_with(|| {
                let mut r = renderer();
                r.set_skips(Skips::NONE);
                r
            });
            stress::check_random(r, &p)
        });
        let sample = sample.map_err(|e| TestCaseError::fail(format!("{p:?}: {e}")))?;
        prop_assert!(sample.passed(), "{:?}: {}", p, sample.failures.join("; "));
    }
}

// ------------------------------------------------- precision far from the origin ---

fn backends() -> Backends {
    Backends::new(DeviceSelector::from_flag_or_env(None))
}

#[test]
fn far_scene_is_not_blank() {
    // Two blank images agree at any offset: the scene must show the bunny and its highlight.
    let mut b = backends();
    for config in far::configurations() {
        let image = b
            .render(config.backend, &far::far_scene(&config).unwrap())
            .unwrap_or_else(|e| panic!("{config} did not render: {e}"));
        let lit = image.pixels().filter(|p| p[0] > 20).count();
        let bright = image.pixels().filter(|p| p[0] > 200).count();
        let total = image.pixels().len();
        assert!(lit > total / 10, "{config}: {lit} of {total} pixels lit");
        assert!(bright > 0, "{config}: no highlight");
    }
}

#[test]
fn far_from_origin_camera_relative_holds_every_offset_up_to_1e6() {
    let mut b = backends();
    let mut failures = Vec::new();
    let mut rows = 0;
    for config in far::configurations() {
        if config.origin != Origin::Camera {
            continue;
        }
        rows += 1;
        let row = far::measure(&mut b, &config, &far::OFFSETS)
            .unwrap_or_else(|e| panic!("{config} did not render: {e}"));
        assert_eq!(row.samples.len(), far::OFFSETS.len());
        for s in row.samples.iter().filter(|s| s.offset <= 1e6) {
            if s.within_1_lsb < 0.999 {
                failures.push(format!(
                    "{config} at {:e}: {:.3}% within 1 LSB (max {} LSB)",
                    s.offset,
                    s.within_1_lsb * 100.0,
                    s.max_lsb
                ));
            }
        }
    }
    assert_eq!(rows, 7, "gl x 3 sets, legacy, reference");
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn far_from_origin_world_coordinates_lose_what_the_camera_frame_keeps() {
    // The same measurement fails where f32 cannot hold the scene: world coordinates sent as
    // the tutorial sends them, 1e6 from the origin (spacing 0.0625). Measured on llvmpipe:
    // about 70% of pixels within 1 LSB; camera-relative, 100%.
    let mut b = backends();
    for set in [ShaderSet::Tutorial, ShaderSet::Corrected] {
        for (origin, holds) in [(Origin::World, false), (Origin::Camera, true)] {
            let config = far::Config {
                backend: Backend::Gl,
                set,
                shading: ShadingModel::Phong,
                origin,
            };
            let row = far::measure(&mut b, &config, &[1e6]).unwrap();
            let s = row.samples[0];
            assert_eq!(
                s.holds(),
                holds,
                "{config} origin={origin}: {:.3}% within 1 LSB",
                s.within_1_lsb * 100.0
            );
            if !holds {
                assert!(s.within_1_lsb < 0.95 && s.max_lsb > 50, "{s:?}");
            }
        }
    }
}

#[test]
fn far_from_origin_in_the_mesh_file_itself() {
    // A mesh whose own coordinates are 1e6 from zero (a georeferenced model): the loader
    // parses vertices in f64 and stores them relative to a local origin near the first
    // vertex, and the model matrix puts that origin back in f64. The bunny written that
    // far away renders as the bundled bunny does at the origin.
    let config = far::Config {
        backend: Backend::Gl,
        set: ShaderSet::Corrected,
        shading: ShadingModel::Phong,
        origin: Origin::Camera,
    };
    let base = far::far_scene(&config).unwrap();
    let offset = far::direction() * 1e6;
    let obj = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/assets/models/bunny.obj"
    ))
    .unwrap();
    let moved: String = obj
        .lines()
        .map(|line| match line.strip_prefix("v ") {
            Some(rest) => {
                let p: Vec<f64> = rest
                    .split_whitespace()
                    .map(|t| f64::from(t.parse::<f32>().unwrap()))
                    .collect();
                format!(
                    "v {:?} {:?} {:?}\n",
                    p[0] + offset.x,
                    p[1] + offset.y,
                    p[2] + offset.z
                )
            }
            None => format!("{line}\n"),
        })
        .collect();
    let dir = std::env::temp_dir().join(format!("bp-far-mesh-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("bunny-far.obj");
    std::fs::write(&path, moved).unwrap();

    let mut scene = base.scene.translated(offset).unwrap();
    scene.objects[0].shape = crate::scene::Shape::Mesh(path);
    scene.objects[0].translate = [0.0; 3];
    let far_scene = crate::scene::load::LoadedScene::load(scene).unwrap();
    std::fs::remove_dir_all(&dir).unwrap();
    let mesh = &far_scene.objects[0].mesh;
    assert!(
        mesh.positions.iter().all(|p| p.length() < 256.0),
        "positions are stored relative to the local origin"
    );

    let mut b = backends();
    let near = b.render(Backend::Gl, &base).unwrap();
    let far_image = b.render(Backend::Gl, &far_scene).unwrap();
    let (share, max) = far::within_1_lsb(&near, &far_image).unwrap();
    assert!(
        share >= 0.999,
        "{:.3}% of pixels within 1 LSB (max {max} LSB)",
        share * 100.0
    );
}
