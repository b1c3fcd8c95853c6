//! Where the tutorial set and the corrected set differ: on large triangles under a near
//! point light (assets/scenes/large-triangle.toml), the tutorial's interpolated
//! normalized L and V move the highlight; on the bunny's small triangles they do not.

use crate::scene::Scene;
use crate::scene::lighting::ShaderSet;
use crate::scene::load::LoadedScene;
use crate::tests::common::{example, max_abs_diff, renderer};

fn both(mut scene: Scene) -> (image::RgbaImage, image::RgbaImage) {
    (scene.output.width, scene.output.height) = (160, 120);
    let mut gl = renderer();
    let mut draw = |set| {
        let mut s = scene.clone();
        s.render.shaders = set;
        gl.render(&LoadedScene::load(s).unwrap()).unwrap()
    };
    (draw(ShaderSet::Tutorial), draw(ShaderSet::Corrected))
}

/// The brightest pixel (by its red value), top row first.
fn brightest(img: &image::RgbaImage) -> (u32, u32) {
    let (mut best, mut at) = (0, (0, 0));
    for (x, y, p) in img.enumerate_pixels() {
        if p[0] > best {
            (best, at) = (p[0], (x, y));
        }
    }
    at
}

#[test]
fn the_sets_differ_on_the_large_triangle_and_not_on_the_bunny() {
    let (tutorial, corrected) = both(example("large-triangle.toml"));
    let d = max_abs_diff(&tutorial, &corrected);
    assert!(d >= 100, "{d}");
    // The highlight moved: the brightest pixels are apart.
    let (a, b) = (brightest(&tutorial), brightest(&corrected));
    let dist = (f64::from(a.0) - f64::from(b.0)).hypot(f64::from(a.1) - f64::from(b.1));
    assert!(dist >= 3.0, "{a:?} {b:?}");
    let (tutorial, corrected) = both(Scene::bundled_default());
    let d = max_abs_diff(&tutorial, &corrected);
    assert!(d <= 2, "{d}");
}
