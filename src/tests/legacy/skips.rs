//! The legacy pipeline takes the other backends' skip decisions: culling and draw order.

use super::common::{self, legacy, load};
use super::support::{OUTPUT, POINT, metrics, within_bounds};

#[test]
fn the_legacy_pipeline_culls_what_the_other_backends_cull() {
    // A cube turned inside out (every triangle wound the other way): still closed, so with
    // the default skips every backend culls its back faces, which are now the near ones,
    // and shows the inside. The legacy pipeline must take the same decision
    // (skip::cull_decisions) and match the reference; drawing both sides looks different.
    let text = format!(
        "{OUTPUT}[render]\nshaders = \"fixed-function\"\nshading = \"gouraud\"\n\
         [camera]\neye = [2.0, 1.5, 3.0]\n{POINT}[[object]]\nprimitive = \"cube\"\n\
         rotate_deg = [10.0, 30.0, 0.0]\n"
    );
    let mut loaded = load(&text);
    let mut mesh = (*loaded.objects[0].mesh).clone();
    for t in mesh.indices.chunks_exact_mut(3) {
        t.swap(1, 2);
    }
    loaded.objects[0].mesh = std::sync::Arc::new(mesh);
    assert_eq!(
        crate::backend::reference::culled_objects(&loaded, &crate::scene::skip::Skips::default()),
        [true]
    );
    let pipeline = legacy().render(&loaded).expect("legacy render");
    let culled = crate::backend::reference::render(&loaded).expect("reference");
    let both =
        crate::backend::reference::render_linear_with(&loaded, &crate::scene::skip::Skips::NONE)
            .expect("reference")
            .to_rgba8();
    let m = metrics(&pipeline, &culled);
    assert!(within_bounds(&m), "legacy vs the culling reference: {m:?}");
    let m = metrics(&pipeline, &both);
    assert!(
        m.share_over_1_lsb > 0.2,
        "culling should change the image: {m:?}"
    );
}

#[test]
fn the_legacy_pipeline_draws_in_the_other_backends_order() {
    // Two objects share two triangles (exact depth ties); the second has a triangle behind
    // the camera that pulls its bounding sphere towards the eye, so the shared draw order
    // (skip::draw_order, nearest first) puts it first and it wins the ties (GL_LESS).
    let text = format!(
        "{OUTPUT}[render]\nshaders = \"fixed-function\"\nshading = \"gouraud\"\n{}",
        common::TIED_PLANES
    );
    let mut loaded = load(&text);
    common::pull_towards_the_eye(&mut loaded, 1);
    let pipeline = legacy().render(&loaded).expect("legacy render");
    let centre = pipeline.get_pixel(128, 128).0;
    assert!(
        centre[1] > 200 && centre[0] < 150,
        "centre {centre:?}: the green object wins"
    );
    let reference = crate::backend::reference::render(&loaded).expect("reference");
    let m = metrics(&pipeline, &reference);
    assert!(within_bounds(&m), "legacy vs reference: {m:?}");
}
