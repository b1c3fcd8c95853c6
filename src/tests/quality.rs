//! `render --max-rmse` on scenes the frontier was not built from: every pick, drawn at the
//! scene's full size, is within its budget against the exact image.
//!
//! The scenes are seeded random ones (`lab::quality::unseen`): lights, materials,
//! shininess, sizes and shapes nobody tuned the picker on, each wider than the probe, so
//! the reduced-size measurement and its margin are what is tested. The expected image
//! is the analytic backend's (exact surfaces and normals, lit per pixel) at the full size,
//! compared with the project's metrics; nothing here comes from the picker's own probe.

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

/// A probe of at most 40x40 pixels: a third to a sixth of the scenes' width, as the
/// default probe is of scenes of 400 to 800 pixels, where its error carries over least.
const PROBE: PickOptions = PickOptions {
    probe_pixels: 40 * 40,
    margin: crate::lab::quality::MARGIN,
};

/// Eight unseen scenes, 120 to 240 pixels wide: every one larger than the probe.
fn scenes() -> Vec<Unseen> {
    let scenes = unseen_scenes(0x7E57_0014, 8, (120, 240)).unwrap();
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
fn the_frontiers_predictions_miss_on_the_same_scenes() {
    // The same check on the old picker fails: the scenes are ones its measurement does
    // not carry over to, so the test above can fail.
    let mut r = Renderer::new(&DeviceSelector::Auto).unwrap();
    let frontier = Frontier::builtin();
    let results = outcomes(&mut r, |_, scene, budget| {
        frontier.apply(scene, budget).unwrap();
    });
    assert!(
        results.iter().any(|o| !o.2),
        "the frontier's picks all held: {results:?}"
    );
}
