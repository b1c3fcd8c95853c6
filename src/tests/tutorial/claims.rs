//! Each step's claim in TUTORIAL.md holds on its picture: the highlight stands out against
//! the diffuse step, Gouraud shading loses the highlight that Phong shading keeps on step
//! 08's large triangles, Blinn-Phong at 3 to 4 times Phong's exponent matches Phong, and
//! without the rule N . L > 0 a highlight appears on the side turned away from the light.
//! The figures are computed here from the pictures, apart from `tutorial claims`'s code
//! (whose report is checked against them at the end).

use image::RgbaImage;

use crate::backend::opengl::Renderer;
use crate::backend::reference;
use crate::lab::claims;
use crate::scene::Scene;
use crate::scene::lighting::{ReflectionModel, Terms};
use crate::scene::load::LoadedScene;
use crate::tests::common::{self, example, max_abs_diff, renderer};

fn scene(name: &str) -> Scene {
    let mut s = example(&format!("tutorial/{name}.toml"));
    (s.output.width, s.output.height) = (160, 120);
    s
}

fn draw(gl: &mut Renderer, s: Scene) -> RgbaImage {
    gl.render(&LoadedScene::load(s).unwrap()).unwrap()
}

fn terms(mut s: Scene, t: Terms) -> Scene {
    s.render.terms = t;
    s
}

/// Pixels other than the black background in either picture, and of those the ones `b`
/// brightens by more than 16 levels in some channel; and the most it adds.
fn brightened(a: &RgbaImage, b: &RgbaImage) -> (usize, usize, u8) {
    let (mut covered, mut over, mut most) = (0, 0, 0);
    for (p, q) in a.pixels().zip(b.pixels()) {
        if p.0[..3] == [0; 3] && q.0[..3] == [0; 3] {
            continue;
        }
        covered += 1;
        let added = (0..3).map(|i| q[i].saturating_sub(p[i])).max().unwrap();
        over += usize::from(added > 16);
        most = most.max(added);
    }
    (covered, over, most)
}

#[test]
fn the_highlight_stands_out_against_the_diffuse_step() {
    let mut gl = renderer();
    let diffuse = draw(&mut gl, scene("02-diffuse"));
    for name in ["03-phong-specular", "04-blinn-phong"] {
        let specular = draw(&mut gl, scene(name));
        let (covered, over, most) = brightened(&diffuse, &specular);
        // A spot, not a speck: the white material gave 0.4% of the sphere, at
        // most +26 (Phong) or +43.
        assert!(
            over * 100 >= covered && most >= 150,
            "{name}: {over} of {covered} pixels over 16 levels, at most +{most}"
        );
    }
    // Nothing clips before the highlight: the diffuse step stays below 255 everywhere.
    assert!(diffuse.pixels().all(|p| p.0[..3].iter().all(|&c| c < 250)));
}

#[test]
fn gouraud_shading_loses_the_highlight_phong_shading_keeps_on_the_large_triangles() {
    let mut gl = renderer();
    let mut added = |name: &str| {
        let with = draw(&mut gl, scene(name));
        let without = draw(&mut gl, terms(scene(name), Terms::AmbientDiffuse));
        brightened(&without, &with)
    };
    let (_, gouraud_over, gouraud_most) = added("08-gouraud");
    let (_, phong_over, phong_most) = added("09-phong-shading");
    assert!(
        gouraud_over == 0 && gouraud_most <= 8,
        "Gouraud: {gouraud_over} pixels brightened, at most +{gouraud_most}"
    );
    assert!(
        phong_over >= 50 && phong_most >= 100,
        "Phong: {phong_over} pixels brightened, at most +{phong_most}"
    );
}

#[test]
fn blinn_phong_at_three_to_four_times_the_exponent_matches_phong() {
    let mut gl = renderer();
    let phong = draw(&mut gl, scene("03-phong-specular"));
    let s = scene("03-phong-specular").objects[0]
        .material
        .shininess
        .unwrap();
    assert_eq!(s, 64.0, "the tutorial's exponent");
    let blinn_at = |gl: &mut Renderer, f: f32| {
        let mut b = scene("04-blinn-phong");
        b.render.reflection = ReflectionModel::BlinnPhong;
        b.objects[0].material.shininess = Some(s * f);
        draw(gl, b)
    };
    // N . H's angle is half V . R's in the plane of L and V (a factor 4 on the exponent
    // for the same fall-off), less across it: the closest integer factor is 3 or 4.
    let diffs: Vec<(f32, u8)> = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0]
        .into_iter()
        .map(|f| (f, max_abs_diff(&phong, &blinn_at(&mut gl, f))))
        .collect();
    let best = diffs.iter().min_by_key(|(_, d)| *d).unwrap();
    assert!(best.0 == 3.0 || best.0 == 4.0, "{diffs:?}");
    let at = |f: f32| diffs.iter().find(|(g, _)| *g == f).unwrap().1;
    assert!(2 * at(4.0) <= at(1.0), "{diffs:?}");
}

#[test]
fn without_the_rule_a_highlight_appears_on_the_dark_side_only() {
    let mut gl = renderer();
    let name = "04-specular-guard";
    let guarded = draw(&mut gl, scene(name));
    let mut s = scene(name);
    s.render.specular_guard = false;
    let unguarded = draw(&mut gl, s.clone());
    let ambient = draw(&mut gl, terms(scene(name), Terms::Ambient));
    let (covered, over, most) = brightened(&guarded, &unguarded);
    assert!(
        over * 100 >= covered && most >= 64,
        "{over} of {covered} pixels brightened by the missing rule, at most +{most}"
    );
    // Every pixel it changes is one the picture with the rule lights with the ambient
    // term alone (N . L <= 0 there): the side turned away from the light.
    for ((g, u), a) in guarded
        .pixels()
        .zip(unguarded.pixels())
        .zip(ambient.pixels())
    {
        if (0..3).any(|i| g[i] != u[i]) {
            assert!(
                (0..3).all(|i| g[i].abs_diff(a[i]) <= 1),
                "{g:?} {u:?} {a:?}"
            );
        }
    }
    // The reference backend drops the rule the same way.
    let loaded = LoadedScene::load(s).unwrap();
    let b = reference::render(&loaded).unwrap();
    assert!(common::count_over(&unguarded, &b, 1) <= 4);
}

#[test]
fn the_claims_report_gives_the_figures_measured_here() {
    let mut gl = renderer();
    let c = claims::measure(&mut gl).unwrap();
    // At the steps' own size (320x240), the same claims as above.
    assert!(c.phong_specular.brighter_percent() >= 1.0 && c.phong_specular.max_added >= 150);
    assert!(c.gouraud_specular.brighter == 0 && c.phong_shading_specular.max_added >= 100);
    let at = |f: f32| c.blinn_phong_at.iter().find(|(g, _)| *g == f).unwrap().1;
    assert!(2 * at(4.0).max_abs <= at(1.0).max_abs);
    assert!(c.without_guard.brighter > 0 && c.without_guard_on_lit_side == 0);
    let report = claims::report(&c);
    for name in ["highlight", "match", "rule", "gouraud"] {
        assert!(
            report.contains(&format!("<!-- claim {name} -->\n")),
            "{report}"
        );
    }
    assert!(report.contains(&format!(
        "by at most +{}; the Blinn-Phong",
        c.phong_specular.max_added
    )));
    assert!(report.contains(&format!(
        "| 256 | 4 | {:.1}% |",
        at(4.0).differing_percent()
    )));
}
