//! The skips of `src/scene/skip/` change no image: every scene renders the same with all of
//! them and with none; and each applies where it should (closed meshes culled, objects out
//! of view skipped).

use crate::tests::common;

use crate::backend::opengl::Renderer;
use crate::gl::ColorFormat;
use crate::gl::DeviceSelector;
use crate::scene::load::LoadedScene;
use crate::scene::skip::Skips;

use common::load;

fn file(name: &str, size: u32) -> LoadedScene {
    let mut s = common::example(name);
    s.output.width = size;
    s.output.height = size * 3 / 4;
    LoadedScene::load(s).unwrap()
}

fn render(r: &mut Renderer, s: &LoadedScene, skips: Skips) -> image::RgbaImage {
    r.set_skips(skips);
    let img = r.render(s).unwrap();
    r.set_skips(Skips::ALL);
    img
}

fn max_diff(a: &image::RgbaImage, b: &image::RgbaImage) -> u8 {
    a.as_raw()
        .iter()
        .zip(b.as_raw())
        .map(|(x, y)| x.abs_diff(*y))
        .max()
        .unwrap_or(0)
}

/// Many spheres and cubes in a row receding from the camera, half of them out of view,
/// one without specular, under two lights: every skip has something to do.
pub const CROWD: &str = r#"
[output]
width = 160
height = 120
[camera]
eye = [0.0, 0.5, 4.0]
[[light]]
position = [2.0, 2.0, 2.0]
[[light]]
type = "directional"
direction = [-1.0, -1.0, -1.0]
[[object]]
primitive = "sphere"
segments = 24
rings = 12
translate = [-0.5, 0.0, 0.0]
[[object]]
primitive = "cube"
translate = [0.8, 0.0, -2.0]
rotate_deg = [20.0, 30.0, 0.0]
scale = [0.5, 0.5, 0.5]
[object.material]
specular = [0.0, 0.0, 0.0]
[[object]]
primitive = "torus"
translate = [0.0, -0.5, -4.0]
[[object]]
primitive = "sphere"
translate = [30.0, 0.0, 0.0]
[[object]]
primitive = "plane"
translate = [0.0, -1.0, 0.0]
scale = [3.0, 1.0, 3.0]
"#;

#[test]
fn every_scene_renders_the_same_with_and_without_skips() {
    let mut r = Renderer::new(&DeviceSelector::Auto).unwrap();
    let mut scenes: Vec<(String, LoadedScene)> = [
        "default.toml",
        "multiple-lights.toml",
        "directional-light.toml",
        "textured-crate.toml",
        "torus.toml",
        "flat-cube.toml",
        "checker-plane.toml",
        "tutorial-shaders.toml",
    ]
    .iter()
    .map(|n| (n.to_string(), file(n, 160)))
    .collect();
    scenes.push(("crowd".into(), load(CROWD)));
    scenes.push(("wall".into(), load(WALL)));
    scenes.push(("shells".into(), shells()));
    for (name, s) in &scenes {
        let all = render(&mut r, s, Skips::ALL);
        let none = render(&mut r, s, Skips::NONE);
        let d = max_diff(&all, &none);
        println!("{name}: {d} LSB");
        assert!(d <= 1, "{name}: skips change the image by {d} LSB");
        // Drawn twice in a row with the tracker remembering: the same again.
        r.set_skips(Skips::ALL);
        let gpu = r.upload(s, ColorFormat::Rgba8).unwrap();
        r.draw(&gpu).unwrap();
        r.draw(&gpu).unwrap();
        let again = gpu.framebuffer().unwrap().read_rgba8().unwrap();
        assert_eq!(max_diff(&all, &again), 0, "{name}: second frame differs");
    }
}

#[test]
fn closed_meshes_culled_and_objects_out_of_view_skipped() {
    let mut r = Renderer::new(&DeviceSelector::Auto).unwrap();
    let crowd = load(CROWD);
    let gpu = r.upload(&crowd, ColorFormat::Rgba8).unwrap();
    assert_eq!(gpu.object_count(), 5);
    assert_eq!(
        gpu.visible_count(),
        4,
        "the sphere at x = 30 is out of view"
    );
    assert_eq!(
        gpu.culled_count(),
        3,
        "sphere, cube and torus culled; the plane is open"
    );
    let bunny = file("default.toml", 64);
    let gpu = r.upload(&bunny, ColorFormat::Rgba8).unwrap();
    assert_eq!(gpu.culled_count(), 1, "the bundled bunny is closed");
    r.set_skips(Skips::NONE);
    let gpu = r.upload(&crowd, ColorFormat::Rgba8).unwrap();
    assert_eq!((gpu.visible_count(), gpu.culled_count()), (5, 0));
}

#[test]
fn reference_takes_the_renderers_culling_decisions() {
    let mut r = Renderer::new(&DeviceSelector::Auto).unwrap();
    let crowd = load(CROWD);
    for skips in [Skips::ALL, Skips::NONE] {
        r.set_skips(skips);
        let gpu = r.upload(&crowd, ColorFormat::Rgba8).unwrap();
        let culled = crate::backend::reference::culled_objects(&crowd, &skips);
        // The sphere at x = 30 is beyond the near plane too, but out of view: GL counts the
        // objects it draws.
        let expect = if skips.cull_back_faces {
            vec![true, true, true, true, false]
        } else {
            vec![false; 5]
        };
        assert_eq!(culled, expect, "{skips:?}");
        let visible = [true, true, true, !skips.frustum_cull, true];
        let culled_visible = culled
            .iter()
            .zip(visible)
            .filter(|(c, v)| **c && *v)
            .count();
        assert_eq!(gpu.culled_count(), culled_visible, "{skips:?}");
    }
    r.set_skips(Skips::ALL);
}

/// A wall (a flat box) at z = 1 in front of a sphere of 2304 triangles at the origin (hidden)
/// and of one at x = 2 (in view beside the wall), camera at z = 6; and a light cube
/// (12 triangles, never queried) behind the wall. By the geometry: the wall covers about
/// 30% of the image (an occluder), the two heavy spheres are queried, the one behind the
/// wall is left out.
const WALL: &str = r#"
[output]
width = 160
height = 120
[camera]
eye = [0.0, 0.0, 6.0]
[[light]]
position = [2.0, 2.0, 8.0]
[[object]]
primitive = "sphere"
segments = 48
rings = 24
scale = [0.2, 0.2, 0.2]
[[object]]
primitive = "sphere"
segments = 48
rings = 24
translate = [2.0, 0.0, 0.0]
scale = [0.3, 0.3, 0.3]
[[object]]
primitive = "cube"
translate = [0.0, 0.0, 1.0]
scale = [1.0, 1.0, 0.05]
[[object]]
primitive = "cube"
translate = [0.3, 0.2, -1.0]
scale = [0.1, 0.1, 0.1]
"#;

/// Eight spheres of radius 0.5 to 1.2 about one centre, the smallest first, filling most
/// of the image: the estimated overdraw (summed disc areas over the rectangle of the
/// largest, pi / 4 times the summed squared radii over the largest's) is about 3.4, over
/// the pre-pass rule's 3.
fn shells() -> LoadedScene {
    let mut t = String::from(
        "[output]\nwidth = 160\nheight = 120\n[camera]\neye = [0.0, 0.0, 4.0]\n\
         [[light]]\nposition = [2.0, 2.0, 4.0]\n",
    );
    for k in 0..8 {
        let r = 0.5 + 0.1 * f64::from(k);
        t += &format!("[[object]]\nprimitive = \"sphere\"\nscale = [{r:.1}, {r:.1}, {r:.1}]\n");
    }
    load(&t)
}

#[test]
fn occlusion_queries_leave_out_only_hidden_objects_and_change_no_image() {
    let mut r = Renderer::new(&DeviceSelector::Auto).unwrap();
    let wall = load(WALL);
    let on = Skips {
        occlusion_queries: true,
        ..Skips::ALL
    };
    let off = Skips {
        occlusion_queries: false,
        ..Skips::ALL
    };
    r.set_skips(on);
    let gpu = r.upload(&wall, ColorFormat::Rgba8).unwrap();
    assert_eq!(
        gpu.queried_and_prepass(),
        (2, false),
        "the two heavy spheres"
    );
    r.draw(&gpu).unwrap();
    assert_eq!(r.occluded_count(), 1, "the sphere behind the wall");
    let with = gpu.read_rgba8().unwrap();
    // A second frame, the tracker remembering: the same again.
    r.draw(&gpu).unwrap();
    assert_eq!(max_diff(&with, &gpu.read_rgba8().unwrap()), 0);
    let without = render(&mut r, &wall, off);
    assert_eq!(max_diff(&with, &without), 0, "queries change the image");
    // Without the wall nothing is an occluder: nothing is queried.
    let mut open = wall.clone();
    open.objects.remove(2);
    r.set_skips(on);
    let gpu = r.upload(&open, ColorFormat::Rgba8).unwrap();
    assert_eq!(gpu.queried_and_prepass().0, 0);
    // The reference draws in the renderer's order: queried objects last.
    let frame = crate::scene::frame::FrameUniforms::new(&wall.scene);
    let order = crate::scene::skip::draw_order(&wall, &on, &frame);
    assert_eq!(&order[2..], &[0, 1], "{order:?}");
    r.set_skips(Skips::ALL);
}

#[test]
fn depth_prepass_where_objects_overlap_changes_no_image() {
    let mut r = Renderer::new(&DeviceSelector::Auto).unwrap();
    let shells = shells();
    // Queries off: the inner shells are hidden, and would be queried.
    let set = |on: bool| Skips {
        depth_prepass: on,
        occlusion_queries: false,
        ..Skips::ALL
    };
    r.set_skips(set(true));
    let gpu = r.upload(&shells, ColorFormat::Rgba8).unwrap();
    assert_eq!(gpu.queried_and_prepass(), (0, true));
    r.draw(&gpu).unwrap();
    let with = gpu.read_rgba8().unwrap();
    r.draw(&gpu).unwrap();
    assert_eq!(
        max_diff(&with, &gpu.read_rgba8().unwrap()),
        0,
        "second frame"
    );
    let without = render(&mut r, &shells, set(false));
    assert_eq!(
        max_diff(&with, &without),
        0,
        "the pre-pass changes the image"
    );
    // The largest shell in view: the image is not just the background.
    assert!(with.pixels().any(|p| p.0 != with.get_pixel(0, 0).0));
    // One sphere alone covers at most the image once: no pre-pass.
    let mut one = shells.clone();
    one.objects.truncate(1);
    r.set_skips(set(true));
    let gpu = r.upload(&one, ColorFormat::Rgba8).unwrap();
    assert_eq!(gpu.queried_and_prepass(), (0, false));
    r.set_skips(Skips::ALL);
}
