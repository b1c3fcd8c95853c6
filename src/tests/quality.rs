//! `render --max-rmse` on scenes the frontier was not built from: every pick, drawn at the
//! scene's full size, is within its budget against the exact image.
//!
//! The scenes are seeded random ones (`lab::quality::unseen`): lights, materials,
//! shininess, sizes and shapes nobody tuned the picker on, each wider than the probe, so
//! the reduced-size measurement and its margin are what is tested. The expected image
//! is the analytic backend's (exact surfaces and normals, lit per pixel) at the full size,
//! compared with the project's metrics; nothing here comes from the picker's own probe.
//! (With the picker's full-size check left out, 2 of these 6 scenes go over budget, up
//! to 6.2 LSB for 5.0: the probe alone does not keep the promise.)

use crate::backend::analytic;
use crate::backend::opengl::Renderer;
use crate::gl::DeviceSelector;
use crate::lab::bench::frontier::Frontier;
use crate::lab::compare::{CompareOptions, compare};
use crate::lab::quality::unseen::{Unseen, unseen_scenes};
use crate::lab::quality::{How, PickOptions, pick};
use crate::scene::Scene;
use crate::scene::load::LoadedScene;

/// The RMSE (LSB) of `scene` drawn by OpenGL at its size against the exact image,
/// silhouettes masked.
fn full_size_rmse(renderer: &mut Renderer, scene: &Scene) -> f64 {
    let loaded = LoadedScene::load(scene.clone()).unwrap();
    let image = renderer.render(&loaded).unwrap();
    let hits = analytic::trace(&loaded).unwrap();
    let (w, h) = (scene.output.width as usize, scene.output.height as usize);
    let mask = analytic::silhouette_mask(&hits, w, h);
    let exact = analytic::shade(&loaded, &hits).unwrap();
    let opts = CompareOptions {
        background: Some(
            scene
                .output
                .background
                .map(crate::backend::reference::to_unorm8),
        ),
        mask: Some(&mask),
    };
    compare(&image, &exact, &opts).unwrap().rmse_lsb
}

/// A probe of at most 32x32 pixels: a third to a sixth of the scenes' width, as the
/// default probe is of scenes of 400 to 800 pixels, where its error carries over least.
const PROBE: PickOptions = PickOptions {
    probe_pixels: 32 * 32,
    margin: crate::lab::quality::MARGIN,
    level_of_detail: true,
};

/// Six unseen scenes, 96 to 192 pixels wide: every one larger than the probe.
fn scenes() -> Vec<Unseen> {
    let scenes = unseen_scenes(0x7E57_0014, 6, (96, 192)).unwrap();
    for u in &scenes {
        let pixels = u64::from(u.scene.output.width) * u64::from(u.scene.output.height);
        assert!(
            pixels > PROBE.probe_pixels,
            "every scene is measured at a reduced size"
        );
    }
    scenes
}

/// Whether each scene, with its settings picked by `choose`, is within its budget at the
/// full size: (budget, full-size RMSE, within) per scene.
fn outcomes(
    renderer: &mut Renderer,
    mut choose: impl FnMut(&mut Renderer, &mut Scene, f64),
) -> Vec<(f64, f64, bool)> {
    scenes()
        .into_iter()
        .map(|u| {
            let mut scene = u.scene;
            choose(renderer, &mut scene, u.budget);
            let rmse = full_size_rmse(renderer, &scene);
            (u.budget, rmse, rmse <= u.budget)
        })
        .collect()
}

#[test]
fn measured_picks_keep_their_budget_on_unseen_scenes() {
    let mut r = Renderer::new(&DeviceSelector::Auto).unwrap();
    let frontier = Frontier::builtin();
    let results = outcomes(&mut r, |r, scene, budget| {
        let p = pick(r, scene, budget, &frontier, &PROBE)
            .unwrap()
            .expect("every unseen scene has a sphere or torus");
        assert!(p.within_budget, "a candidate meets {budget:.2} LSB: {p:?}");
        assert!(matches!(p.how, How::Measured { .. }));
    });
    let over: Vec<_> = results.iter().filter(|o| !o.2).collect();
    assert!(
        over.is_empty(),
        "over budget (budget, full-size RMSE): {over:?} of {results:?}"
    );
}

#[test]
fn a_scene_the_exact_renderer_cannot_draw_is_predicted_and_says_why() {
    let mut r = Renderer::new(&DeviceSelector::Auto).unwrap();
    let mut scene =
        crate::lab::accuracy::sphere_scene(16, crate::scene::lighting::ShadingModel::Flat, 64)
            .unwrap();
    scene.render.shaders = crate::scene::lighting::ShaderSet::Tutorial;
    let p = pick(&mut r, &mut scene, 2.0, &Frontier::builtin(), &PROBE)
        .unwrap()
        .unwrap();
    match p.how {
        How::Predicted { why } => assert!(why.contains("tutorial"), "{why}"),
        How::Measured { .. } => panic!("the tutorial set cannot be measured: {p:?}"),
    }
}

/// A sphere filling much of the image and four far ones a few pixels across.
fn near_and_far_spheres() -> Scene {
    let text = crate::lab::bench::skip_scenes::lod_scene(4, 16, (160, 120));
    Scene::from_toml_str(
        &text,
        std::path::Path::new("."),
        std::path::Path::new("lod"),
    )
    .unwrap()
}

#[test]
fn level_of_detail_gives_far_spheres_fewer_segments_and_keeps_the_budget() {
    let mut r = Renderer::new(&DeviceSelector::Auto).unwrap();
    let frontier = Frontier::builtin();
    let budget = 1.0;
    let mut uniform = near_and_far_spheres();
    let no_lod = PickOptions {
        level_of_detail: false,
        ..PROBE
    };
    let u = pick(&mut r, &mut uniform, budget, &frontier, &no_lod)
        .unwrap()
        .unwrap();
    let mut lod = near_and_far_spheres();
    let l = pick(&mut r, &mut lod, budget, &frontier, &PROBE)
        .unwrap()
        .unwrap();
    assert!(u.within_budget && l.within_budget, "{u:?} {l:?}");
    assert!(matches!(l.how, How::Measured { lod: true, .. }), "{l:?}");
    let near = u.segments[0].1;
    assert!(
        near >= 32,
        "the near sphere needs segments for 1 LSB: {u:?}"
    );
    assert!(u.segments.iter().all(|&(_, n)| n == near), "{u:?}");
    assert_eq!(
        l.segments[0],
        (0, near),
        "the largest keeps its segments: {l:?}"
    );
    assert!(l.segments[1..].iter().all(|&(_, n)| n < near), "{l:?}");
    // Both measured apart from the picker, at the full size.
    let (eu, el) = (
        full_size_rmse(&mut r, &uniform),
        full_size_rmse(&mut r, &lod),
    );
    assert!(eu <= budget && el <= budget, "uniform {eu}, lod {el}");
    let triangles = |s: &Scene| LoadedScene::load(s.clone()).unwrap().triangle_count();
    assert!(triangles(&lod) < triangles(&uniform));
}
