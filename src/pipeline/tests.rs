//! Tests of the dispatch: every variant's name is unique and its defines ordered, each
//! set refuses what it cannot draw by variant, naming the key, with the CLI's messages,
//! and an impossible light count is refused, not clamped.

use super::*;
use crate::scene::Scene;
use std::collections::HashSet;

#[test]
fn names_are_unique_and_defines_ordered() {
    let all = Variant::all();
    let names: HashSet<String> = all.iter().map(Variant::name).collect();
    assert_eq!(names.len(), all.len());
    // Tutorial 128 (4 shadings x 2 reflections x point/directional x 4 terms (all,
    // all without the specular guard, ambient-diffuse, ambient) x without and with
    // vertex colours), corrected 464 (8 x 58: untextured and textured each one- and
    // two-sided, and cut out, x 8; 3 coloured, one-sided, two-sided and cut out; 2
    // unlit for point clouds without normals, without and with colours; and 13 with
    // LIGHT_FALLOFF: 1 and 8 lights x the five surfaces, and the 3 coloured),
    // fixed-function
    // 72 (24, each with OpenGL's default state and with every feature on; and the 24
    // textured cut out).
    assert_eq!(all.len(), 664);
    for v in &all {
        let header = defines::header(&v.defines());
        assert!(
            header.starts_with("#version 330 core\n#define SHADING_"),
            "{header}"
        );
    }
}

fn refusal(toml: &str) -> (String, Refusal) {
    let text = format!("{toml}\n[[object]]\nprimitive = \"cube\"\n");
    let scene = Scene::from_toml_str(&text, std::path::Path::new("."), "<t>".as_ref())
        .unwrap_or_else(|e| panic!("{text}: {e}"));
    match check_scene(&scene, scene.render.shaders) {
        Err(Error::Refused { key, refusal, .. }) => (key, refusal),
        other => panic!("{text}: expected a refusal, got {other:?}"),
    }
}

#[test]
fn each_set_refuses_by_variant_naming_the_key() {
    let t = ShaderSet::Tutorial;
    let c = ShaderSet::Corrected;
    let cases = [
        (
            "[render]\nshaders = \"tutorial\"\n[[light]]\n[[light]]\n",
            "light",
            Refusal::TutorialLightCount { lights: 2 },
        ),
        (
            "[render]\nshaders = \"tutorial\"\n[lighting]\nseparate_specular = true\n",
            "lighting.separate_specular",
            Refusal::SeparateSpecular { set: t },
        ),
        (
            "[lighting]\nseparate_specular = false\n",
            "lighting.separate_specular",
            Refusal::SingleColor { set: c },
        ),
        (
            "[lighting]\ntwo_sided = true\n",
            "lighting.two_sided",
            Refusal::TwoSided { set: c },
        ),
        (
            "[lighting]\nnormals = \"rescale\"\n",
            "lighting.normals",
            Refusal::NormalMode {
                set: c,
                mode: "rescale",
            },
        ),
        (
            "[render]\nshaders = \"fixed-function\"\nreflection = \"phong\"\n",
            "render.reflection",
            Refusal::FixedReflection,
        ),
    ];
    for (toml, key, want) in cases {
        assert_eq!(refusal(toml), (key.to_owned(), want), "{toml}");
    }
}

#[test]
fn refusal_messages_are_the_cli_s() {
    assert_eq!(
        Refusal::TutorialLightCount { lights: 2 }.to_string(),
        "the tutorial shader set takes exactly one light, the scene has 2; use shaders = \
         \"corrected\" (--shaders corrected)"
    );
    assert_eq!(
        Refusal::Emission {
            set: ShaderSet::Tutorial
        }
        .to_string(),
        "the tutorial shader set has no emission term; use shaders = \"corrected\" \
         (--shaders corrected) or \"fixed-function\", or leave the key out"
    );
    let e = Error::refused("light", Refusal::LightCount { lights: 9, max: 8 })
        .by_backend("analytic")
        .in_file(std::path::Path::new("s.toml"));
    assert_eq!(
        e.to_string(),
        "s.toml: light: analytic backend: 1 to 8 lights are supported, got 9"
    );
}

#[test]
fn an_impossible_light_count_is_refused_not_clamped() {
    for n in [0, MAX_LIGHTS + 1] {
        let e = LightCount::new(n).unwrap_err();
        assert!(
            matches!(e.refusal(), Some(Refusal::LightCount { lights, .. }) if *lights == n),
            "{e}"
        );
    }
    assert_eq!(LightCount::new(MAX_LIGHTS).unwrap(), LightCount::MAX);
}
