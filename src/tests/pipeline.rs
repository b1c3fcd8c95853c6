//! The shader sets' uniform tables against the compiled programs: every variant builds
//! with exactly the active uniforms its set declares, and a table that names a uniform the
//! program does not have (or leaves out one it has) is an error, not a silent no-op. And
//! the fixed-function variant a scene gets holds the state that scene enables.

use crate::tests::common;

use crate::Error;
use crate::gl::{Program, Uniform};
use crate::pipeline::cpu::{Shader, VertexInput};
use crate::pipeline::{Variant, corrected, fixed_function, tutorial};
use crate::scene::frame::FrameUniforms;
use crate::scene::lighting::{ShaderSet, ShadingModel};
use crate::scene::load::LoadedScene;
use crate::scene::skip::Skips;
use crate::scene::{Light, NormalMode};

#[test]
fn every_variant_has_exactly_the_uniforms_its_set_declares() {
    let mut r = common::renderer();
    let mut failures = Vec::new();
    let all = Variant::all();
    for v in &all {
        if let Err(e) = r.program(*v) {
            failures.push(format!("{}: {e}", v.name()));
        }
    }
    assert!(
        failures.is_empty(),
        "{} of {} variants:\n{}",
        failures.len(),
        all.len(),
        failures.join("\n")
    );
}

/// A name no shader has.
#[derive(Clone, Copy)]
struct Bogus;

impl Uniform for Bogus {
    fn name(self) -> &'static str {
        "u_noSuchUniform"
    }
    fn slot(self) -> usize {
        0
    }
}

#[test]
fn a_uniform_the_program_lacks_or_an_undeclared_one_is_an_error() {
    let r = common::renderer();
    let gl = r.headless().expect("a headless renderer").gl();
    let v = Variant::all()[0];
    let mut p = Program::new(gl, &v.sources()).unwrap();
    let e = p.resolve(&[(Bogus, true)]).unwrap_err();
    assert_eq!(e.missing, ["u_noSuchUniform"]);
    // Every active uniform is then undeclared.
    assert_eq!(e.unexpected.len(), p.uniform_names().len(), "{e}");
    let e: Error = e.into();
    assert!(e.to_string().contains("u_noSuchUniform"), "{e}");

    // A table that declares one of the program's uniforms unused.
    let Variant::Tutorial(key) = v else {
        panic!("the first variant is the tutorial set's")
    };
    let mut table = key.uniform_table();
    p.resolve(&table).unwrap();
    table[0].1 = false;
    let e = p.resolve(&table).unwrap_err();
    assert_eq!(e.unexpected, [tutorial::Uniform::ALL[0].name()]);
    assert!(e.missing.is_empty());
}

#[test]
fn the_tables_name_each_uniform_once() {
    fn unique<U: Uniform>(all: &[U]) {
        let mut names: Vec<&str> = all.iter().map(|u| u.name()).collect();
        names.sort_unstable();
        names.dedup();
        assert_eq!(names.len(), all.len());
        for (i, u) in all.iter().enumerate() {
            assert_eq!(u.slot(), i);
        }
    }
    unique(tutorial::Uniform::ALL);
    unique(corrected::Uniform::ALL);
    unique(fixed_function::Uniform::ALL);
}

/// The fixed-function variant of the bundled bunny under the fixed-function set, with
/// `edit` applied to the scene first.
fn fixed_function_key(edit: fn(&mut crate::Scene)) -> (fixed_function::Key, LoadedScene) {
    let mut scene = crate::Scene::bundled_default();
    scene.render.shading = ShadingModel::Gouraud;
    scene.render.shaders = ShaderSet::FixedFunction;
    scene.output.width = 64;
    scene.output.height = 48;
    edit(&mut scene);
    let loaded = LoadedScene::load(scene).unwrap();
    let v = Variant::for_object(
        &loaded.scene.render,
        &loaded,
        &loaded.objects[0],
        &Skips::default(),
        true,
    )
    .unwrap();
    let Variant::FixedFunction(key) = v else {
        panic!("the fixed-function set draws with a fixed-function variant")
    };
    (key, loaded)
}

/// A fixed-function key's state: spot, attenuation, local viewer, two-sided, separate
/// specular, normals.
type Features = (bool, bool, bool, bool, bool, NormalMode);

/// A change to the scene and the state it enables.
type Case = (&'static str, fn(&mut crate::Scene), Features);

#[test]
fn a_fixed_function_variant_holds_only_the_state_its_scene_enables() {
    let features = |k: &fixed_function::Key| -> Features {
        (
            k.spot,
            k.attenuation,
            k.local_viewer,
            k.two_sided,
            k.separate_specular,
            k.normals,
        )
    };
    const NONE: Features = (false, false, false, false, false, NormalMode::None);
    // OpenGL's defaults: one point light without cone or attenuation, infinite viewer.
    assert_eq!(features(&fixed_function_key(|_| {}).0), NONE);
    let cases: [Case; 8] = [
        (
            "a cone",
            |s| s.lights[0].spot_cutoff_deg = 30.0,
            (true, false, false, false, false, NormalMode::None),
        ),
        (
            "attenuation",
            |s| s.lights[0].attenuation = [1.0, 0.5, 0.0],
            (false, true, false, false, false, NormalMode::None),
        ),
        // OpenGL never attenuates a directional light.
        (
            "a directional light's attenuation",
            |s| {
                s.lights[0] = Light {
                    attenuation: [1.0, 0.5, 0.0],
                    ..Light::directional([-1.0, -1.0, -1.0])
                }
            },
            NONE,
        ),
        (
            "a second light with a cone",
            |s| {
                s.lights.push(Light {
                    spot_cutoff_deg: 45.0,
                    ..Light::point([0.0, 3.0, 0.0])
                })
            },
            (true, false, false, false, false, NormalMode::None),
        ),
        (
            "a local viewer",
            |s| s.lighting.local_viewer = Some(true),
            (false, false, true, false, false, NormalMode::None),
        ),
        (
            "two-sided lighting",
            |s| s.lighting.two_sided = true,
            (false, false, false, true, false, NormalMode::None),
        ),
        (
            "a separate specular colour",
            |s| s.lighting.separate_specular = Some(true),
            (false, false, false, false, true, NormalMode::None),
        ),
        (
            "GL_NORMALIZE",
            |s| s.lighting.normals = Some(NormalMode::Normalize),
            (false, false, false, false, false, NormalMode::Normalize),
        ),
    ];
    for (what, edit, want) in cases {
        assert_eq!(features(&fixed_function_key(edit).0), want, "{what}");
    }
}

/// Without a cone or attenuation in the scene, the code that USE_SPOT and USE_ATTENUATION
/// add multiplies by 1: the CPU twin lights every vertex of the bunny the same with them.
#[test]
fn the_spot_and_attenuation_code_changes_nothing_where_the_scene_has_neither() {
    let (key, loaded) = fixed_function_key(|_| {});
    let general = fixed_function::Key {
        spot: true,
        attenuation: true,
        ..key
    };
    let frame = FrameUniforms::new(&loaded.scene);
    let object = &loaded.objects[0];
    let specialised = fixed_function::cpu::program(&key, &frame, object);
    let general = fixed_function::cpu::program(&general, &frame, object);
    for i in 0..object.mesh.positions.len() {
        let input = VertexInput::of(&object.mesh, i);
        let (a, b) = (specialised.vertex(&input), general.vertex(&input));
        assert_eq!((a.position, a.smooth), (b.position, b.smooth), "vertex {i}");
    }
}
