//! The tutorial's steps (assets/scenes/tutorial/, one scene per section): the terms the
//! defines switch off are off, and GL agrees with the CPU reference on every step.

use crate::backend::reference;
use crate::scene::lighting::Terms;
use crate::scene::load::LoadedScene;
use crate::tests::common::{self, example, max_abs_diff, renderer};

/// The step scenes, in order.
const STEPS: [&str; 10] = [
    "01-ambient",
    "02-diffuse",
    "03-phong-specular",
    "04-blinn-phong",
    "04-specular-guard",
    "05-combination",
    "06-flat-duplicate",
    "07-flat-geometry",
    "08-gouraud",
    "09-phong-shading",
];

fn step(name: &str, size: (u32, u32)) -> LoadedScene {
    let mut s = example(&format!("tutorial/{name}.toml"));
    (s.output.width, s.output.height) = size;
    LoadedScene::load(s).unwrap()
}

#[test]
fn the_steps_follow_the_sections_terms_models_and_methods() {
    let s = |n: &str| example(&format!("tutorial/{n}.toml")).render;
    let terms: Vec<Terms> = STEPS.iter().map(|n| s(n).terms).collect();
    assert_eq!(
        &terms[..3],
        [Terms::Ambient, Terms::AmbientDiffuse, Terms::All]
    );
    assert!(terms[2..].iter().all(|&t| t == Terms::All));
    // Step 08 and 09 are one scene under Gouraud and Phong shading.
    let (mut gouraud, phong) = (
        example("tutorial/08-gouraud.toml"),
        example("tutorial/09-phong-shading.toml"),
    );
    gouraud.render.shading = phong.render.shading;
    assert_eq!(gouraud, phong);
    let combination = example("tutorial/05-combination.toml");
    let l = &combination.lights[0];
    // The tutorial's "possible values".
    assert_eq!(
        (l.ambient, l.diffuse, l.specular),
        ([0.6, 0.3, 0.0], [1.0, 0.5, 0.0], [0.0, 1.0, 0.0])
    );
    assert_eq!(combination.objects[0].material.shininess, Some(64.0));
}

#[test]
fn ambient_alone_is_one_colour_and_diffuse_has_no_highlight() {
    let mut gl = renderer();
    // Ambient only: K_amb M_amb, the scene file's values, everywhere the sphere covers.
    let scene = step("01-ambient", (64, 48));
    let (k, m) = (
        scene.scene.lights[0].ambient,
        scene.scene.objects[0].material.ambient.unwrap(),
    );
    let want: Vec<f32> = (0..3).map(|i| k[i] * m[i] * 255.0).collect();
    let img = gl.render(&scene).unwrap();
    let covered: Vec<[u8; 3]> = img
        .pixels()
        .map(|p| [p[0], p[1], p[2]])
        .filter(|p| *p != [0; 3])
        .collect();
    assert!(covered.len() > 64 * 48 / 4, "{}", covered.len());
    assert!(
        covered
            .iter()
            .all(|p| (0..3).all(|i| (f32::from(p[i]) - want[i]).abs() <= 1.0)),
        "{:?} against {want:?}",
        &covered[..4]
    );
    // Ambient and diffuse: never brighter than the same scene with the specular term,
    // which adds a highlight somewhere.
    let diffuse = gl.render(&step("02-diffuse", (64, 48))).unwrap();
    let specular = gl.render(&step("04-blinn-phong", (64, 48))).unwrap();
    let pairs = || diffuse.pixels().zip(specular.pixels());
    assert!(pairs().all(|(d, s)| d[0] <= s[0] && d[1] <= s[1] && d[2] <= s[2]));
    assert!(pairs().any(|(d, s)| s[2].saturating_sub(d[2]) > 8));
}

#[test]
fn every_step_matches_the_reference() {
    let mut gl = renderer();
    for name in STEPS {
        let scene = step(name, (80, 60));
        let a = gl.render(&scene).unwrap();
        let b = reference::render(&scene).unwrap();
        let d = max_abs_diff(&a, &b);
        // Flat shading's edge pixels may go to the neighbouring facet: count them apart.
        let over = common::count_over(&a, &b, 1);
        assert!(
            over <= 4 && (d <= 1 || name.contains("flat")),
            "{name}: max {d} LSB, {over} pixels over 1 LSB"
        );
    }
}

#[test]
fn only_the_tutorial_set_switches_terms_off() {
    use crate::scene::lighting::ShaderSet;
    let mut s = example("tutorial/01-ambient.toml");
    crate::pipeline::check_scene(&s, ShaderSet::Tutorial).unwrap();
    for set in [ShaderSet::Corrected, ShaderSet::FixedFunction] {
        s.render.shaders = set;
        let e = crate::pipeline::check_scene(&s, set)
            .unwrap_err()
            .to_string();
        assert!(e.contains("render.terms") && e.contains("ambient"), "{e}");
    }
}
