//! Framing (`src/scene/fit.rs`): a fitted camera puts models of any size, position and up
//! axis in the picture, on every backend. The models are boxes written here as OBJ files
//! (and the bundled bunny); what is checked is geometry (every corner of the box projects
//! inside the view volume, the views look from the sides they name, the key light is in
//! front) and the images (the model's pixels inside the image, clear of the border, centred,
//! covering a reasonable share), never the renderer's own earlier output.

use glam::{DVec3, DVec4};

use crate::backend::{Backend, Backends};
use crate::lab::framing::Framing;
use crate::scene::drawn::Drawn;
use crate::scene::fit::{self, View};
use crate::scene::load::LoadedScene;
use crate::scene::{Camera, LightSource, Scene};
use crate::tests::common::{self, TempDir};

/// A box from `lo` to `hi` as OBJ text: 8 vertices, 6 quads wound outwards, one normal per
/// face (so each face is lit evenly).
fn box_obj(lo: [f64; 3], hi: [f64; 3]) -> String {
    let mut s = String::new();
    for i in 0..8 {
        let pick = |axis: usize| {
            if i >> axis & 1 == 1 {
                hi[axis]
            } else {
                lo[axis]
            }
        };
        s += &format!("v {:?} {:?} {:?}\n", pick(0), pick(1), pick(2));
    }
    s += "vn -1 0 0\nvn 1 0 0\nvn 0 -1 0\nvn 0 1 0\nvn 0 0 -1\nvn 0 0 1\n";
    // Vertex i has x = bit 0, y = bit 1, z = bit 2 (1-based in the file).
    for (n, f) in [
        [1, 5, 7, 3],
        [2, 4, 8, 6],
        [1, 2, 6, 5],
        [3, 7, 8, 4],
        [1, 3, 4, 2],
        [5, 6, 8, 7],
    ]
    .iter()
    .enumerate()
    {
        let n = n + 1;
        s += &format!(
            "f {}//{n} {}//{n} {}//{n} {}//{n}\n",
            f[0], f[1], f[2], f[3]
        );
    }
    s
}

fn corners(lo: [f64; 3], hi: [f64; 3]) -> Vec<DVec3> {
    (0..8)
        .map(|i| {
            DVec3::new(
                if i & 1 == 1 { hi[0] } else { lo[0] },
                if i & 2 == 2 { hi[1] } else { lo[1] },
                if i & 4 == 4 { hi[2] } else { lo[2] },
            )
        })
        .collect()
}

/// A 64x48 scene of the box in `dir`, with `camera` keys added to `[camera] fit = true`.
fn box_scene(dir: &TempDir, lo: [f64; 3], hi: [f64; 3], camera: &str) -> Scene {
    let path = dir.write("box.obj", box_obj(lo, hi));
    common::scene(&format!(
        "[output]\nwidth = 64\nheight = 48\n[camera]\nfit = true\n{camera}\n\
         [[object]]\nmesh = {:?}\n",
        path.display().to_string()
    ))
}

fn load(scene: Scene) -> LoadedScene {
    LoadedScene::load(scene).unwrap_or_else(|e| panic!("loading the fitted scene: {e}"))
}

/// `p` in normalized device coordinates of `camera` at `aspect`.
fn ndc(camera: &Camera, aspect: f64, p: DVec3) -> DVec3 {
    let eye = DVec3::from(camera.eye);
    let clip = camera.projection_matrix_f64(aspect)
        * camera.view_matrix_from(eye)
        * DVec4::from((p - eye, 1.0));
    clip.truncate() / clip.w
}

fn gl_image(loaded: &LoadedScene) -> image::RgbaImage {
    common::renderer()
        .render(loaded)
        .unwrap_or_else(|e| panic!("rendering: {e}"))
}

fn assert_framed(what: &str, image: &image::RgbaImage) -> Framing {
    let f = Framing::of(image, [0; 3]);
    if !f.is_framed() {
        common::fail(what, image, None, &format!("not framed: {}", f.describe()));
    }
    let (dx, dy) = f.bbox_offset().unwrap();
    if dx.abs() > 0.1 || dy.abs() > 0.1 {
        common::fail(what, image, None, &format!("not centred: {}", f.describe()));
    }
    f
}

#[test]
fn off_centre_huge_and_tiny_models_are_framed_whole() {
    let cases = [
        ("off-centre", [-100.0, 0.0, -40.0], [100.0, 100.0, 40.0]),
        ("huge and far", [3e6, -2e6, 1e6], [3.4e6, -1.8e6, 1.3e6]),
        ("tiny", [1e-3, 0.0, 0.0], [1.002e-3, 3e-6, 2e-6]),
    ];
    for (what, lo, hi) in cases {
        let dir = TempDir::new("framing");
        let loaded = load(box_scene(&dir, lo, hi, ""));
        assert!(loaded.fitted);
        let camera = &loaded.scene.camera;
        // Geometry: every corner inside the view volume; the projection spans FILL (80%) of
        // the binding side, centred; the depth range not much deeper than the model's (tight
        // near/far planes). To 1e-4: the corners here are f64, the loaded vertices f32, which
        // for the tiny box (2e-6 across at 1e-3) is a few 1e-5 of its size.
        let drawn = Drawn::of_objects(&loaded.objects);
        for aspect in [64.0 / 48.0, 4.0, 0.25] {
            let c = fit::fitted_camera(
                &Camera {
                    fit: true,
                    ..Camera::default()
                },
                &drawn,
                aspect,
            )
            .unwrap();
            let q: Vec<DVec3> = corners(lo, hi)
                .into_iter()
                .map(|p| ndc(&c, aspect, p))
                .collect();
            let (qlo, qhi) = (
                q.iter().copied().reduce(DVec3::min).unwrap(),
                q.iter().copied().reduce(DVec3::max).unwrap(),
            );
            assert!(
                qlo.z > -1.0 && qhi.z < 1.0,
                "{what}, aspect {aspect}: depth {qlo} .. {qhi}"
            );
            let half = (qhi - qlo) * 0.5;
            let mid = (qhi + qlo) * 0.5;
            let fill = half.x.max(half.y);
            assert!(
                (fill - fit::FILL).abs() < 1e-4
                    && half.x <= fit::FILL + 1e-4
                    && half.y <= fit::FILL + 1e-4,
                "{what}, aspect {aspect}: spans {half} of the half-image"
            );
            let binding_mid = if half.x > half.y { mid.x } else { mid.y };
            assert!(
                binding_mid.abs() < 1e-4 && mid.x.abs() < 1e-4 && mid.y.abs() < 1e-4,
                "{what}, aspect {aspect}: centred at {mid}"
            );
        }
        let eye = DVec3::from(camera.eye);
        let forward = (DVec3::from(camera.target) - eye).normalize();
        let depths: Vec<f64> = corners(lo, hi)
            .iter()
            .map(|p| (*p - eye).dot(forward))
            .collect();
        let (d0, d1) = (
            depths.iter().copied().fold(f64::INFINITY, f64::min),
            depths.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        );
        let diagonal = (DVec3::from(hi) - DVec3::from(lo)).length();
        let (near, far) = (f64::from(camera.near), f64::from(camera.far));
        assert!(
            near < d0 && far > d1 && (far - near) <= (d1 - d0) + 0.1 * diagonal,
            "{what}: near {near} far {far} for a model from {d0} to {d1} deep, {diagonal} across"
        );
        let image = gl_image(&loaded);
        let f = assert_framed(what, &image);
        assert!(f.share() > 0.25, "{what}: {}", f.describe());
    }
}

#[test]
fn the_up_axis_stands_a_z_up_model_upright() {
    // A post 4 units tall along Z, seen from the right (+X): upright (taller than wide) when
    // Z is up, lying across when Y is. (A thin post covers less than a framed share: its
    // bounding sphere is mostly empty.)
    let (lo, hi) = ([-0.5, -0.5, 0.0], [0.5, 0.5, 4.0]);
    let dir = TempDir::new("framing-z-up");
    let extent = |camera: &str| {
        let image = gl_image(&load(box_scene(&dir, lo, hi, camera)));
        let f = Framing::of(&image, [0; 3]);
        assert!(
            f.covered > 0 && !f.touches_border(),
            "{camera}: {}",
            f.describe()
        );
        let (x0, y0, x1, y1) = f.bbox.unwrap();
        (x1 - x0 + 1, y1 - y0 + 1)
    };
    let (w, h) = extent("up = [0.0, 0.0, 1.0]\nview = \"right\"");
    assert!(h > 2 * w, "Z up: {w}x{h}, expected an upright post");
    let (w, h) = extent("view = \"right\"");
    assert!(w > 2 * h, "Y up: {w}x{h}, expected a post lying across");
}

/// The bundled cube scaled by `scale` and moved to `centre`, as the only mesh drawn.
fn cube_at(centre: DVec3, scale: DVec3) -> (crate::scene::mesh::Mesh, glam::DMat4) {
    let model = glam::DMat4::from_translation(centre) * glam::DMat4::from_scale(scale);
    (crate::scene::mesh::cube(), model)
}

#[test]
fn each_view_looks_from_the_side_it_names() {
    let centre = DVec3::new(1.0, 2.0, 3.0);
    let (cube, model) = cube_at(centre, DVec3::splat(2.0));
    let drawn = Drawn::new([(&cube, model)]);
    let dir = |up: [f32; 3], view: View| {
        let camera = Camera {
            up,
            view,
            fit: true,
            ..Camera::default()
        };
        let c = fit::fitted_camera(&camera, &drawn, 1.0).unwrap();
        let target = DVec3::from(c.target);
        // Near the centre: centring the perspective projection moves it a little.
        assert!(
            (target - centre).length() < 0.7,
            "{view}: looks at {target}"
        );
        (
            (DVec3::from(c.eye) - target).normalize(),
            glam::Vec3::from(c.up).as_dvec3(),
        )
    };
    let close = |a: DVec3, b: DVec3| (a - b).length() < 1e-9;
    let y_up = [0.0, 1.0, 0.0];
    let z_up = [0.0, 0.0, 1.0];
    for (up, view, eye_dir, screen_up) in [
        (y_up, View::Front, DVec3::Z, DVec3::Y),
        (y_up, View::Back, -DVec3::Z, DVec3::Y),
        (y_up, View::Right, DVec3::X, DVec3::Y),
        (y_up, View::Left, -DVec3::X, DVec3::Y),
        (y_up, View::Top, DVec3::Y, -DVec3::Z),
        (y_up, View::Bottom, -DVec3::Y, DVec3::Z),
        (z_up, View::Front, -DVec3::Y, DVec3::Z),
        (z_up, View::Right, DVec3::X, DVec3::Z),
        (z_up, View::Top, DVec3::Z, DVec3::Y),
    ] {
        let (d, u) = dir(up, view);
        assert!(close(d, eye_dir), "{view} with up {up:?}: from {d}");
        assert!(close(u, screen_up), "{view} with up {up:?}: up {u}");
    }
    let (d, _) = dir(y_up, View::Iso);
    assert!(close(d, DVec3::ONE.normalize()), "iso: {d}");
    // The default: from the front, turned towards the right, from above.
    let (d, _) = dir(y_up, View::ThreeQuarter);
    assert!(d.z > 0.7 && d.x > 0.3 && d.y > 0.3, "three-quarter: {d}");
}

#[test]
fn a_flat_model_is_seen_from_higher_up_and_parts_frame_as_the_whole() {
    // A plate lying in XZ (Y-up) is looked down on at 40 degrees in the default view; a
    // cube at 25.
    let elevation = |scale: DVec3| {
        let (cube, model) = cube_at(DVec3::ZERO, scale);
        let camera = Camera {
            fit: true,
            ..Camera::default()
        };
        let c = fit::fitted_camera(&camera, &Drawn::new([(&cube, model)]), 1.0).unwrap();
        let d = (DVec3::from(c.eye) - DVec3::from(c.target)).normalize();
        d.y.asin().to_degrees()
    };
    assert!((elevation(DVec3::new(4.0, 0.2, 3.0)) - 40.0).abs() < 1e-9);
    assert!((elevation(DVec3::ONE) - 25.0).abs() < 1e-9);
    // A cube whose 12 triangles are 12 meshes is framed exactly as the cube in one.
    let cube = crate::scene::mesh::cube();
    let parts: Vec<crate::scene::mesh::Mesh> = cube
        .indices
        .chunks_exact(3)
        .map(|t| crate::scene::mesh::Mesh {
            positions: t.iter().map(|&i| cube.positions[i as usize]).collect(),
            normals: t.iter().map(|&i| cube.normals[i as usize]).collect(),
            indices: vec![0, 1, 2],
            ..Default::default()
        })
        .collect();
    let camera = Camera {
        fit: true,
        ..Camera::default()
    };
    let whole = fit::fitted_camera(&camera, &Drawn::new([(&cube, glam::DMat4::IDENTITY)]), 1.5);
    let split = fit::fitted_camera(
        &camera,
        &Drawn::new(parts.iter().map(|m| (m, glam::DMat4::IDENTITY))),
        1.5,
    );
    let (whole, split) = (whole.unwrap(), split.unwrap());
    let close = |a: [f64; 3], b: [f64; 3]| (DVec3::from(a) - DVec3::from(b)).length() < 1e-12;
    assert!(close(whole.eye, split.eye) && close(whole.target, split.target));
}

#[test]
fn a_long_thin_model_fills_the_frame() {
    // A rod 20 long and 0.2 thick along X, and one along Z: the binding side of the
    // picture is 80% covered, less the perspective and the pixel grid.
    for (what, hi) in [("along x", [20.0, 0.2, 0.2]), ("along z", [0.2, 0.2, 20.0])] {
        let dir = TempDir::new("framing-rod");
        let image = gl_image(&load(box_scene(&dir, [0.0; 3], hi, "")));
        let f = assert_framed(what, &image);
        let (x0, y0, x1, y1) = f.bbox.unwrap();
        let (w, h) = ((x1 - x0 + 1) as f64 / 64.0, (y1 - y0 + 1) as f64 / 48.0);
        assert!(
            w.max(h) > 0.75 && w.max(h) <= 0.82,
            "{what}: spans {w} x {h}"
        );
    }
}

#[test]
fn the_views_give_different_images_of_the_bunny() {
    let mut renderer = common::renderer();
    let views = [
        View::ThreeQuarter,
        View::Front,
        View::Back,
        View::Left,
        View::Right,
        View::Top,
        View::Bottom,
        View::Iso,
    ];
    let images: Vec<_> = views
        .iter()
        .map(|view| {
            let scene = common::scene(&format!(
                "[output]\nwidth = 48\nheight = 36\n[camera]\nfit = true\nview = \"{view}\"\n\
                 [[object]]\nprimitive = \"bunny\"\n"
            ));
            let image = renderer.render(&load(scene)).unwrap();
            assert_framed(&format!("bunny-{view}"), &image);
            image
        })
        .collect();
    for i in 0..views.len() {
        for j in i + 1..views.len() {
            assert_ne!(
                images[i].as_raw(),
                images[j].as_raw(),
                "{} and {} gave the same image",
                views[i],
                views[j]
            );
        }
    }
}

#[test]
fn default_lights_follow_the_camera_and_given_lights_stay() {
    let dir = TempDir::new("framing-lights");
    let (lo, hi) = ([10.0, 20.0, 30.0], [14.0, 22.0, 33.0]);
    for view in ["front", "top", "bottom", "back", "iso"] {
        let loaded = load(box_scene(&dir, lo, hi, &format!("view = \"{view}\"")));
        let c = &loaded.scene.camera;
        let (eye, target) = (DVec3::from(c.eye), DVec3::from(c.target));
        let [light] = loaded.scene.lights.as_slice() else {
            panic!("one default light expected");
        };
        let LightSource::Point { position } = light.source else {
            panic!("the key light is a point light");
        };
        let to_light = DVec3::from(position) - target;
        let to_eye = eye - target;
        // In front of the model (on the eye's side), above and to the right of the eye.
        assert!(to_light.normalize().dot(to_eye.normalize()) > 0.7, "{view}");
        let seen = c
            .view_matrix_from(eye)
            .transform_point3(DVec3::from(position) - eye);
        assert!(
            seen.x > 0.0 && seen.y > 0.0,
            "{view}: the light at {seen} from the eye"
        );
        // The lit faces are brighter than ambient alone (0.2 of white) could make them.
        let image = gl_image(&loaded);
        let brightest = image.pixels().map(|p| p[0]).max().unwrap();
        assert!(brightest > 150, "{view}: brightest {brightest}");
    }
    let scene = common::scene(&format!(
        "[output]\nwidth = 64\nheight = 48\n[camera]\nfit = true\n\
         [[light]]\nposition = [-5.0, 1.0, 2.0]\n[[object]]\nmesh = {:?}\n",
        dir.join("box.obj").display().to_string()
    ));
    assert!(!scene.default_lights);
    let given = scene.lights.clone();
    let loaded = load(scene);
    assert_eq!(loaded.scene.lights, given, "a given light moved");
}

#[test]
fn every_backend_draws_the_fitted_camera() {
    // Primitives only, so that the analytic backend can draw it too.
    let scene = common::scene(
        "[output]\nwidth = 48\nheight = 36\n[camera]\nfit = true\n\
         [[object]]\nprimitive = \"sphere\"\nsegments = 24\nrings = 12\n\
         translate = [40.0, -30.0, 20.0]\nscale = [6.0, 6.0, 6.0]\n\
         [[object]]\nprimitive = \"cube\"\ntranslate = [52.0, -30.0, 20.0]\n",
    );
    let loaded = load(scene);
    let mut backends = Backends::new(common::device());
    for backend in [
        Backend::Gl,
        Backend::Reference,
        Backend::Analytic,
        Backend::Legacy,
    ] {
        let mut l = loaded.clone();
        if backend == Backend::Legacy {
            // The fixed-function pipeline lights per vertex.
            let mut s = l.scene.clone();
            s.render.shaders = crate::scene::lighting::ShaderSet::FixedFunction;
            s.render.shading = crate::scene::lighting::ShadingModel::Gouraud;
            l = l.with_scene(s);
        }
        let image = backends
            .render(backend, &l)
            .unwrap_or_else(|e| panic!("{backend:?}: {e}"));
        assert_framed(&format!("fitted-{backend:?}"), &image);
    }
}

#[test]
fn fitting_keys_are_checked() {
    use crate::scene::tests::error;
    let cube = "[[object]]\nprimitive = \"cube\"\n";
    for key in [
        "eye = [0, 0, 1]",
        "target = [0, 0, 1]",
        "near = 1",
        "far = 9",
    ] {
        let m = error(&format!("[camera]\nfit = true\n{key}\n{cube}"));
        let name = key.split(' ').next().unwrap();
        assert!(
            m.contains(&format!("camera.{name}")) && m.contains("fit = true"),
            "{m}"
        );
    }
    let m = error(&format!("[camera]\nview = \"top\"\n{cube}"));
    assert!(m.contains("camera.view") && m.contains("fit = true"), "{m}");
    let m = error(&format!("[camera]\nfit = true\nview = \"up\"\n{cube}"));
    assert!(m.contains("three-quarter"), "{m}");
    // A fitted camera's up may point along the default eye's line of sight (it is the
    // model's up, and the eye is computed).
    let s = common::scene(&format!("[camera]\nfit = true\nup = [0, 0, 1]\n{cube}"));
    assert!(s.camera.fit);
    let m = error(&format!("[camera]\nfit = true\nup = [0, 0, 0]\n{cube}"));
    assert!(m.contains("camera.up"), "{m}");
}
