//! Two-sided lighting of open surfaces (the corrected set's C8, TWO_SIDED): an object whose
//! surface is not closed (`skip::closed_objects`) is lit on the side the camera sees, on the
//! GL renderer and the reference alike, under every shading; a closed one is lit as before,
//! whether back faces are culled or not; the fixed-function set keeps OpenGL's default, one
//! side.
//!
//! Expected pixels come from the geometry and the lighting equation evaluated here: white
//! material, one directional light of ambient 0.2 and diffuse 0.6, no specular, so a
//! surface lit head-on is 0.8 (204) and one the light does not reach 0.2 (51).

use glam::DVec3;
use image::RgbaImage;

use crate::pipeline::Variant;
use crate::scene::load::LoadedScene;
use crate::scene::skip::{Skips, closed_per_object};
use crate::tests::common::{self, Camera, TempDir};

const SIZE: u32 = 128;
/// The eye's distance at which the quad [-1, 1]^2 fills a 45-degree view.
const EYE: f64 = 2.414_213_562_373_095;
const LIT: [u8; 3] = [204; 3];
const AMBIENT: [u8; 3] = [51; 3];

/// The shadings and flat methods of the corrected set.
const SHADINGS: [(&str, &str); 4] = [
    ("phong", "duplicate"),
    ("gouraud", "duplicate"),
    ("flat", "duplicate"),
    ("flat", "geometry"),
];

/// The scene's header: the camera on the Z axis at `eye_z` looking at the origin, the light
/// coming from `light_z`'s side of the XY plane, `shading` by `method`, `set`.
fn header(eye_z: f64, light_z: f64, set: &str, shading: &str, method: &str) -> String {
    format!(
        "[output]\nwidth = {SIZE}\nheight = {SIZE}\nbackground = [0.0, 1.0, 0.0]\n\
         [camera]\neye = [0.0, 0.0, {eye_z}]\nfovy_deg = 45.0\n\
         [render]\nshaders = \"{set}\"\nshading = \"{shading}\"\nflat_method = \"{method}\"\n\
         [lighting]\nglobal_ambient = [0.0, 0.0, 0.0]\nnormals = \"normalize\"\n\
         [[light]]\ntype = \"directional\"\ndirection = [0.0, 0.0, {d}]\n\
         ambient = [0.2, 0.2, 0.2]\ndiffuse = [0.6, 0.6, 0.6]\nspecular = [0.0, 0.0, 0.0]\n",
        d = -light_z.signum(),
    )
}

const WHITE: &str = "[object.material]\nambient = [1.0, 1.0, 1.0]\ndiffuse = [1.0, 1.0, 1.0]\n\
                     specular = [0.0, 0.0, 0.0]\n";

/// The plane primitive turned to face +Z (its normal), filling the image.
fn plane_scene(eye_z: f64, light_z: f64, shading: &str, method: &str) -> String {
    format!(
        "{}[[object]]\nprimitive = \"plane\"\nrotate_deg = [90.0, 0.0, 0.0]\n{WHITE}",
        header(eye_z, light_z, "corrected", shading, method)
    )
}

fn variant_of(loaded: &LoadedScene, i: usize) -> Variant {
    let closed = closed_per_object(loaded)[i];
    Variant::for_object(
        &loaded.scene.render,
        loaded,
        &loaded.objects[i],
        &Skips::ALL,
        closed,
    )
    .unwrap()
}

/// Panics unless every pixel of `img` is `want` within 2 LSB.
fn all_pixels(name: &str, img: &RgbaImage, want: [u8; 3]) {
    let wrong = img
        .enumerate_pixels()
        .filter(|(_, _, p)| common::channel_diff([p[0], p[1], p[2]], want) > 2)
        .count();
    let expected = RgbaImage::from_pixel(SIZE, SIZE, image::Rgba([want[0], want[1], want[2], 255]));
    common::check(wrong == 0, name, img, Some(&expected), || {
        format!("{wrong} pixels are not {want:?}")
    });
}

#[test]
fn an_open_plane_seen_from_behind_is_lit_on_the_side_the_camera_sees() {
    for (shading, method) in SHADINGS {
        // (camera side, light side, what the camera sees): the front lit from the front;
        // the back lit from behind (one-sided it showed the ambient term alone); the back
        // with the light on the front side, which the light does not reach (one-sided it
        // was lit through the surface).
        for (eye_z, light_z, want) in [(EYE, 1.0, LIT), (-EYE, -1.0, LIT), (-EYE, 1.0, AMBIENT)] {
            let name =
                format!("two-sided-plane-{shading}-{method}-eye{eye_z:+.0}-light{light_z:+}");
            let loaded = common::load(&plane_scene(eye_z, light_z, shading, method));
            let v = variant_of(&loaded, 0);
            assert!(v.two_sided(), "{name}: {}", v.name());
            assert!(v.name().contains("-2side"), "{}", v.name());
            let (gl, reference) = common::gl_and_reference(&name, &loaded);
            all_pixels(&format!("{name}-gl"), &gl, want);
            all_pixels(&format!("{name}-reference"), &reference, want);
        }
    }
}

/// A bowl: the half of a unit UV sphere (48 x 24) at z <= 0, as an OBJ of `v` and `f` lines
/// (the renderer computes its smooth, outward normals from the winding). Open: its rim is
/// a boundary.
fn bowl_obj() -> String {
    let sphere = crate::scene::mesh::sphere(48, 24).unwrap();
    let mut text = String::new();
    for p in &sphere.positions {
        text += &format!("v {} {} {}\n", p.x, p.y, p.z);
    }
    for t in sphere.indices.chunks_exact(3) {
        if t.iter().all(|&i| sphere.positions[i as usize].z <= 1e-6) {
            text += &format!("f {} {} {}\n", t[0] + 1, t[1] + 1, t[2] + 1);
        }
    }
    text
}

#[test]
fn an_open_bowl_seen_from_inside_is_lit_and_gl_matches_the_reference() {
    let dir = TempDir::new("bowl");
    let obj = dir.write("bowl.obj", bowl_obj());
    for (shading, method) in SHADINGS {
        let name = format!("two-sided-bowl-{shading}-{method}");
        // The camera and the light on the open side: the inside faces them, its outward
        // normals away.
        let text = format!(
            "{}[[object]]\nmesh = {obj:?}\n{WHITE}",
            header(EYE, 1.0, "corrected", shading, method)
        );
        let loaded = common::load(&text);
        assert_eq!(closed_per_object(&loaded), [false], "the bowl is open");
        assert!(variant_of(&loaded, 0).two_sided(), "{name}");
        let (gl, _) = common::gl_and_reference(&name, &loaded);
        // Each pixel within the rim (0.9 of its radius) shows the inside of the sphere where
        // the ray leaves it; the normal there, turned toward the viewer, is -p: lit by
        // 0.2 + 0.6 (-p . L), L = +Z. Flat and Gouraud shading and the tessellation (48 x
        // 24: 7.5 degrees a facet) stay within 0.6 (1 - cos 7.5 deg) + the facet's tilt.
        let camera = Camera::of(&loaded.scene);
        let tolerance = if shading == "phong" { 4 } else { 12 };
        let (mut checked, mut wrong, mut dark) = (0, 0, 0);
        for (x, y, p) in gl.enumerate_pixels() {
            let d = camera.ray(x, y);
            let Some(hit) = ray_sphere_far(camera.eye, d) else {
                continue;
            };
            if hit.truncate().length() > 0.9 {
                continue;
            }
            let lit = 0.2 + 0.6 * (-hit.z).max(0.0);
            let want = [common::to_u8(lit); 3];
            checked += 1;
            if common::channel_diff([p[0], p[1], p[2]], want) > tolerance {
                wrong += 1;
            }
            // One-sided, every pixel of the inside was the ambient term alone.
            if p[0] <= AMBIENT[0] + 2 {
                dark += 1;
            }
        }
        assert!(checked > 5000, "{name}: {checked} pixels inside the rim");
        assert!(
            wrong == 0,
            "{name}: {wrong} of {checked} pixels off the lit inside by over {tolerance} LSB"
        );
        assert!(
            dark * 20 < checked,
            "{name}: {dark} of {checked} pixels dark"
        );
    }
}

/// Where the ray `eye + t d` leaves the unit sphere at the origin (the far hit).
fn ray_sphere_far(eye: DVec3, d: DVec3) -> Option<DVec3> {
    let b = eye.dot(d);
    let c = eye.length_squared() - 1.0;
    let disc = b * b - c;
    (disc >= 0.0).then(|| eye + d * (-b + disc.sqrt()))
}

#[test]
fn a_closed_mesh_is_lit_one_sided_whether_culled_or_not() {
    // A sphere whose silhouette has smooth normals that turn away from the viewer: a
    // two-sided light would move those pixels. Its variant has no TWO_SIDED, and the
    // picture with back-face culling off (every face drawn) is the culled one, on GL and on
    // the reference.
    for (shading, method) in SHADINGS {
        let text = format!(
            "{}[[object]]\nprimitive = \"sphere\"\nsegments = 24\nrings = 12\n{WHITE}",
            header(EYE + 1.0, 0.3, "corrected", shading, method)
        );
        let loaded = common::load(&text);
        assert_eq!(closed_per_object(&loaded), [true]);
        let v = variant_of(&loaded, 0);
        assert!(!v.two_sided(), "{}", v.name());
        let mut gl = common::renderer();
        let culled = gl.render(&loaded).unwrap();
        gl.set_skips(Skips::NONE);
        let all_faces = gl.render(&loaded).unwrap();
        assert_eq!(
            common::max_abs_diff(&culled, &all_faces),
            0,
            "{shading}-{method}: GL"
        );
        let r = |skips: &Skips| crate::backend::reference::render_with(&loaded, skips).unwrap();
        assert_eq!(
            common::max_abs_diff(&r(&Skips::ALL), &r(&Skips::NONE)),
            0,
            "{shading}-{method}: reference"
        );
    }
}

#[test]
fn the_fixed_function_set_keeps_one_side_for_open_meshes() {
    // OpenGL's default light model (GL_LIGHT_MODEL_TWO_SIDE off), which the legacy pipeline
    // draws with: the back of the plane, lit from behind, shows the ambient term alone
    // (0.2 of the light's ambient; no global ambient).
    let text = format!(
        "{}[[object]]\nprimitive = \"plane\"\nrotate_deg = [90.0, 0.0, 0.0]\n{WHITE}",
        header(-EYE, -1.0, "fixed-function", "gouraud", "duplicate")
    );
    let loaded = common::load(&text);
    assert!(!variant_of(&loaded, 0).two_sided());
    let gl = common::renderer().render(&loaded).unwrap();
    all_pixels("fixed-function-plane-back", &gl, AMBIENT);
}

/// The whole unit UV sphere (48 x 24) as an OBJ of `v` and `f` lines: the bowl's closed
/// twin (the renderer computes the same smooth normals from the winding, but at the rim).
fn sphere_obj() -> String {
    let sphere = crate::scene::mesh::sphere(48, 24).unwrap();
    let mut text = String::new();
    for p in &sphere.positions {
        text += &format!("v {} {} {}\n", p.x, p.y, p.z);
    }
    for t in sphere.indices.chunks_exact(3) {
        text += &format!("f {} {} {}\n", t[0] + 1, t[1] + 1, t[2] + 1);
    }
    text
}

#[test]
fn an_open_surface_keeps_its_normal_at_a_silhouette_where_it_faces_the_eye() {
    // The bowl seen from outside and obliquely, so that the sphere's silhouette runs over
    // it: near the silhouette a smooth normal turns slightly away from the eye on triangles
    // that face it. Lit on the side of the triangle the eye sees (C8), the open bowl is drawn
    // as its closed twin is, where the twin's surface is the bowl's (away from the rim, whose
    // normals differ); turning the normal by its own dot product with V flipped those pixels.
    let dir = TempDir::new("bowl-silhouette");
    let bowl = dir.write("bowl.obj", bowl_obj());
    let sphere = dir.write("sphere.obj", sphere_obj());
    let scene = |mesh: &std::path::Path| {
        format!(
            "[output]\nwidth = {SIZE}\nheight = {SIZE}\nbackground = [0.0, 1.0, 0.0]\n\
             [camera]\neye = [0.0, -2.4, -2.4]\nfovy_deg = 45.0\n\
             [render]\nshaders = \"corrected\"\nshading = \"phong\"\n\
             [[light]]\ntype = \"directional\"\ndirection = [0.3, 1.0, 1.0]\n\
             ambient = [0.2, 0.2, 0.2]\ndiffuse = [0.6, 0.6, 0.6]\nspecular = [0.0, 0.0, 0.0]\n\
             [[object]]\nmesh = {mesh:?}\n{WHITE}"
        )
    };
    let open = common::load(&scene(&bowl));
    let closed = common::load(&scene(&sphere));
    assert_eq!(closed_per_object(&open), [false]);
    assert_eq!(closed_per_object(&closed), [true]);
    let camera = Camera::of(&open.scene);
    let (gl_open, ref_open) = common::gl_and_reference("bowl-outside", &open);
    let gl_closed = common::renderer().render(&closed).unwrap();
    let ref_closed = crate::backend::reference::render(&closed).unwrap();
    for (what, a, b) in [
        ("GL", &gl_open, &gl_closed),
        ("reference", &ref_open, &ref_closed),
    ] {
        let (mut compared, mut differ, mut silhouette) = (0, 0, 0);
        for (x, y, p) in a.enumerate_pixels() {
            let d = camera.ray(x, y);
            let Some(hit) = common::ray_sphere(camera.eye, d, DVec3::ZERO, 1.0) else {
                continue;
            };
            if hit.z > -0.2 {
                continue;
            }
            compared += 1;
            // Within 0.15 of the silhouette: the surface's normal nearly at right angles.
            if hit.dot(-d).abs() < 0.15 {
                silhouette += 1;
            }
            let q = b.get_pixel(x, y);
            if common::channel_diff([p[0], p[1], p[2]], [q[0], q[1], q[2]]) > 1 {
                differ += 1;
            }
        }
        assert!(
            compared > 3000 && silhouette > 50,
            "{what}: {compared}, {silhouette}"
        );
        assert_eq!(
            differ, 0,
            "{what}: {differ} of {compared} pixels of the open bowl differ from the closed \
             sphere"
        );
    }
}
