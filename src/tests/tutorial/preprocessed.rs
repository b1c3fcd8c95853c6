//! `shaders --dump DIR --preprocessed`: every variant's preprocessed sources compile and
//! link on the driver with the uniforms the variant declares, and draw the same images as
//! the sources with their `#if`s.

use crate::pipeline::Variant;
use crate::scene::load::LoadedScene;
use crate::tests::common::{example, renderer};

#[test]
fn every_preprocessed_variant_links_with_its_uniforms() {
    let gl = renderer();
    for v in Variant::all() {
        let sources = v.preprocessed_sources().unwrap();
        for s in &sources {
            assert!(
                !s.source.contains("#if") && !s.source.contains("#else"),
                "{}",
                v.name()
            );
        }
        let ctx = gl.headless().expect("a headless renderer");
        v.build_from(ctx.gl(), &sources)
            .unwrap_or_else(|e| panic!("{}: {e}", v.name()));
    }
}

#[test]
fn preprocessed_programs_draw_the_same_images() {
    let scenes = [
        "tutorial/01-ambient.toml",
        "tutorial/02-diffuse.toml",
        "tutorial/03-phong-specular.toml",
        "tutorial/07-flat-geometry.toml",
        "tutorial/08-gouraud.toml",
        "multiple-lights.toml",
        "textured-crate.toml",
        "fixed-function-spot.toml",
    ];
    for name in scenes {
        let mut s = example(name);
        (s.output.width, s.output.height) = (64, 48);
        let scene = LoadedScene::load(s).unwrap();
        // One renderer (its context current): the plain programs first, then the
        // preprocessed ones in their place.
        let mut pre = renderer();
        let expected = pre.render(&scene).unwrap();
        let closed = crate::scene::skip::closed_per_object(&scene);
        let used: Vec<Variant> = scene
            .objects
            .iter()
            .zip(closed)
            .map(|(o, closed)| {
                Variant::for_object(&scene.scene.render, &scene, o, &pre.skips(), closed).unwrap()
            })
            .collect();
        pre.use_preprocessed(&used).unwrap();
        let got = pre.render(&scene).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert!(
            got == expected,
            "{name}: the preprocessed program draws another image"
        );
    }
}
