//! Shading models against the exact surface (`--backend analytic`); `compare`'s exit codes
//! are in `tests/compare.rs`.

use crate::backend::analytic;
use crate::backend::{Backend, Backends};
use crate::gl::DeviceSelector;
use crate::lab::accuracy::sphere_scene;
use crate::lab::compare::{CompareOptions, Metrics, compare};
use crate::scene::lighting::ShadingModel;
use crate::scene::load::LoadedScene;

use crate::tests::common;

/// GL with `shading` on a sphere of `segments` against the exact sphere, silhouette masked.
fn against_exact(
    backends: &mut Backends,
    segments: u32,
    shading: ShadingModel,
    size: u32,
) -> Metrics {
    let exact_scene = LoadedScene::load(sphere_scene(segments, shading, size).unwrap()).unwrap();
    let hits = analytic::trace(&exact_scene).unwrap();
    let mask = analytic::silhouette_mask(&hits, size as usize, size as usize);
    let exact = analytic::shade(&exact_scene, &hits).unwrap();
    let image = backends.render(Backend::Gl, &exact_scene).unwrap();
    let background = exact_scene
        .scene
        .output
        .background
        .map(crate::backend::reference::to_unorm8);
    compare(
        &image,
        &exact,
        &CompareOptions {
            background: Some(background),
            mask: Some(&mask),
        },
    )
    .unwrap()
}

#[test]
fn phong_on_a_fine_sphere_is_within_half_an_lsb_of_the_exact_sphere() {
    let mut backends = Backends::new(DeviceSelector::Auto);
    let m = against_exact(&mut backends, 512, ShadingModel::Phong, 384);
    eprintln!("512 segments, Phong: {m:?}");
    assert!(
        m.compared_pixels > 30_000,
        "the sphere must cover the image: {m:?}"
    );
    assert!(
        m.rmse_lsb < 0.5,
        "RMSE {} LSB away from the silhouette",
        m.rmse_lsb
    );
    // The polygon's silhouette lies inside the exact one by at most sagitta ~ 2e-5 radii:
    // every pixel the exact sphere and the mesh disagree on is masked as silhouette.
    assert_eq!(m.coverage_mismatches, 0, "{m:?}");
}

#[test]
fn on_a_coarse_sphere_phong_beats_gouraud_beats_flat() {
    // The tutorial's claim, measured: 16 segments, shininess 128 (a sharp highlight).
    let mut backends = Backends::new(DeviceSelector::Auto);
    let rmse = |b: &mut Backends, s| against_exact(b, 16, s, 256).rmse_lsb;
    let (flat, gouraud, phong) = (
        rmse(&mut backends, ShadingModel::Flat),
        rmse(&mut backends, ShadingModel::Gouraud),
        rmse(&mut backends, ShadingModel::Phong),
    );
    eprintln!("16 segments RMSE: flat {flat:.3}, Gouraud {gouraud:.3}, Phong {phong:.3}");
    assert!(
        phong < gouraud && gouraud < flat,
        "flat {flat}, Gouraud {gouraud}, Phong {phong}"
    );
}

#[test]
fn error_falls_with_tessellation_for_every_shading_model() {
    let mut backends = Backends::new(DeviceSelector::Auto);
    for shading in [
        ShadingModel::Flat,
        ShadingModel::Gouraud,
        ShadingModel::Phong,
    ] {
        let coarse = against_exact(&mut backends, 12, shading, 192).rmse_lsb;
        let fine = against_exact(&mut backends, 96, shading, 192).rmse_lsb;
        assert!(
            fine < coarse,
            "{shading}: 12 segments {coarse}, 96 segments {fine}"
        );
    }
}

#[test]
fn analytic_backend_refuses_meshes() {
    let mut scene = sphere_scene(16, ShadingModel::Phong, 32).unwrap();
    scene.objects[0].shape = crate::scene::Shape::Bunny;
    let loaded = LoadedScene::load(scene).unwrap();
    let err = analytic::render(&loaded).unwrap_err().to_string();
    assert!(err.contains("primitives only"), "{err}");
}

#[test]
fn the_analytic_sphere_covers_the_projected_disc() {
    // Centre pixel hits at distance eye - 1 along the axis; a corner pixel misses.
    let scene = LoadedScene::load(sphere_scene(16, ShadingModel::Phong, 65).unwrap()).unwrap();
    let hits = analytic::trace(&scene).unwrap();
    let centre = hits[32 * 65 + 32].expect("the centre ray hits");
    assert!((centre.t - 2.0).abs() < 1e-9, "t = {}", centre.t);
    assert!((centre.normal.normalize() - glam::DVec3::Z).length() < 1e-9);
    assert!(hits[0].is_none());
}

#[test]
fn tutorial_vertex_normalized_l_and_v_err_more_than_corrected_on_a_near_light() {
    // A coarse mesh (a plane of 2x2 quads: its normal is exact, so only L and V can err)
    // with a point light close to it, Phong shading: the tutorial set normalizes L and V
    // per vertex and interpolates them; the corrected set computes them per fragment from
    // the interpolated position. Both against the exact plane.
    let text = r#"
        [output]
        width = 256
        height = 256
        background = [0.25, 0.5, 0.75]
        [camera]
        eye = [0.0, 2.2, 1.6]
        [[light]]
        position = [0.3, 0.25, 0.2]
        ambient = [0.1, 0.1, 0.1]
        [[object]]
        primitive = "plane"
        segments = 2
        [object.material]
        diffuse = [0.7, 0.5, 0.4]
        specular = [1.0, 1.0, 1.0]
        shininess = 32.0
    "#;
    let base = crate::scene::Scene::from_toml_str(
        text,
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")),
        std::path::Path::new("near light"),
    )
    .unwrap();
    let mut backends = Backends::new(DeviceSelector::Auto);
    let exact_scene = LoadedScene::load(base.clone()).unwrap();
    let hits = analytic::trace(&exact_scene).unwrap();
    let mask = analytic::silhouette_mask(&hits, 256, 256);
    let exact = analytic::shade(&exact_scene, &hits).unwrap();
    let opts = CompareOptions {
        background: Some([64, 128, 191]),
        mask: Some(&mask),
    };
    let mut rmse = |set| {
        let mut scene = base.clone();
        scene.render.shaders = set;
        let image = backends
            .render(Backend::Gl, &LoadedScene::load(scene).unwrap())
            .unwrap();
        compare(&image, &exact, &opts).unwrap().rmse_lsb
    };
    let tutorial = rmse(crate::scene::lighting::ShaderSet::Tutorial);
    let corrected = rmse(crate::scene::lighting::ShaderSet::Corrected);
    eprintln!(
        "near light, plane of 2x2 quads, RMSE vs analytic: tutorial {tutorial:.3}, corrected {corrected:.3}"
    );
    assert!(
        tutorial > 1.25 * corrected,
        "tutorial {tutorial}, corrected {corrected}"
    );
}

/// A pixel is masked when its 3x3 neighbourhood holds another object or background: the
/// mask as it was before [`analytic::Hit::patch`], which leaves a cube's edges unmasked.
fn object_only_mask(hits: &[Option<analytic::Hit>], width: usize, height: usize) -> Vec<bool> {
    let id = |x: usize, y: usize| hits[y * width + x].map(|h| h.object);
    (0..width * height)
        .map(|i| {
            let (x, y) = (i % width, i / width);
            (y.saturating_sub(1)..(y + 2).min(height)).any(|yy| {
                (x.saturating_sub(1)..(x + 2).min(width)).any(|xx| id(xx, yy) != id(x, y))
            })
        })
        .collect()
}

#[test]
fn flat_cube_matches_the_exact_cube_away_from_silhouettes_and_edges() {
    // flat-cube.toml: a directional light, so flat shading lights each face with its exact
    // normal and the image is the exact one except where a pixel centre lies within
    // rounding of an edge and the rasterizer gives it the other face (at 256x192, one
    // pixel 119 LSB off; at 640x480, 51 LSB), or the background.
    let path = std::path::Path::new(common::ROOT).join("assets/scenes/flat-cube.toml");
    let mut backends = Backends::new(DeviceSelector::Auto);
    let mut worst_unmasked_crease = 0;
    for (w, h) in [(256, 192), (640, 480), (1024, 768)] {
        let mut scene = crate::scene::Scene::load(&path).unwrap();
        (scene.output.width, scene.output.height) = (w as u32, h as u32);
        let camera = common::Camera::of(&scene);
        let loaded = LoadedScene::load(scene).unwrap();
        let hits = analytic::trace(&loaded).unwrap();
        let mask = analytic::silhouette_mask(&hits, w, h);
        let old_mask = object_only_mask(&hits, w, h);
        let exact = analytic::shade(&loaded, &hits).unwrap();
        let background = loaded
            .scene
            .output
            .background
            .map(crate::backend::reference::to_unorm8);
        // Crease pixels: masked for a change of face, not of object.
        let crease = mask
            .iter()
            .zip(&old_mask)
            .filter(|(m, o)| **m && !**o)
            .count();
        // The three edges between the visible faces +X, +Y and +Z meet at (1, 1, 1).
        let corner = glam::DVec3::ONE;
        let edges = [
            glam::DVec3::new(1.0, 1.0, -1.0),
            glam::DVec3::new(-1.0, 1.0, 1.0),
            glam::DVec3::new(1.0, -1.0, 1.0),
        ];
        let edge_px: f64 = edges
            .iter()
            .map(|e| (camera.project(*e) - camera.project(corner)).length())
            .sum();
        for backend in [Backend::Gl, Backend::Reference] {
            let image = backends.render(backend, &loaded).unwrap();
            let metrics = |mask: &[bool]| {
                compare(
                    &image,
                    &exact,
                    &CompareOptions {
                        background: Some(background),
                        mask: Some(mask),
                    },
                )
                .unwrap()
            };
            let (before, after) = (metrics(&old_mask), metrics(&mask));
            eprintln!(
                "{w}x{h} {backend} flat cube vs exact: objects-only mask max {} LSB \
                 ({} masked); with creases max {} LSB ({} masked: {crease} on edges, \
                 {edge_px:.0} px of visible edges)",
                before.max_abs_lsb, before.masked_pixels, after.max_abs_lsb, after.masked_pixels
            );
            worst_unmasked_crease = worst_unmasked_crease.max(before.max_abs_lsb);
            assert!(
                after.compared_pixels > w * h / 6,
                "{w}x{h} {backend}: {after:?}"
            );
            assert_eq!(after.coverage_mismatches, 0, "{w}x{h} {backend}: {after:?}");
            assert!(
                after.max_abs_lsb <= 2,
                "{w}x{h} {backend}: away from silhouettes and edges the flat cube is within \
                 2 LSB of the exact one: {after:?}"
            );
        }
        // Every pixel a visible edge passes through is masked...
        for e in edges {
            for k in 0..=1000 {
                let p = corner.lerp(e, f64::from(k) / 1000.0);
                let (x, y) = camera.pixel_of(p);
                assert!(
                    mask[y as usize * w + x as usize],
                    "{w}x{h}: edge point {p} at pixel ({x}, {y}) is not masked"
                );
            }
        }
        // ...and the crease band is a few pixels wide: at least one pixel per pixel of edge
        // length, at most a 3x3 box's worth (3 px across, more on a diagonal).
        assert!(
            crease as f64 >= edge_px && (crease as f64) <= 4.5 * edge_px,
            "{w}x{h}: {crease} crease pixels for {edge_px:.0} px of edges"
        );
    }
    // The sizes include one where an edge pixel takes the other face: the case the crease
    // mask is for (a mask of objects alone lets it through).
    assert!(
        worst_unmasked_crease > 2,
        "no size put an edge pixel on the other face ({worst_unmasked_crease} LSB): the test \
         no longer exercises the crease mask"
    );
}
