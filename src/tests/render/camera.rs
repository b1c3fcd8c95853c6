//! The tests' camera model against the documented matrices, and the image's orientation
//! as read back (top rows first).

use glam::{DVec2, DVec3, DVec4};

use super::common::{Camera, check, ray_sphere, render_with_camera, renderer, rgb, scene};
use super::support::{AMBIENT_ONLY, centre, v3};

/// The tests' own camera model (look-at, GL perspective, viewport, top row first) agrees
/// with the documented matrices of `Scene` (`look_at_rh`, `perspective_rh_gl`), so the
/// analytic positions of every test are in the same image the GPU draws.
#[test]
fn test_camera_model_matches_the_documented_matrices() {
    let s = scene(
        "[output]\nwidth = 320\nheight = 200\n[camera]\neye = [1.0, 2.0, 5.0]\n\
         target = [0.2, -0.1, 0.3]\nup = [0.1, 1.0, 0.0]\nfovy_deg = 50.0\n\
         [[object]]\nprimitive = \"cube\"\n",
    );
    let cam = Camera::of(&s);
    let clip = s.camera.projection_matrix_f64(s.output.aspect_f64()) * s.camera.view_matrix_f64();
    let mut worst: f64 = 0.0;
    for p in [
        DVec3::new(0.0, 0.0, 0.0),
        DVec3::new(1.0, -1.0, 0.5),
        DVec3::new(-0.7, 0.9, -1.2),
    ] {
        let c = clip * DVec4::new(p.x, p.y, p.z, 1.0);
        let ndc = c.truncate() / c.w;
        // Viewport over the whole image, then rows counted from the top.
        let gl = DVec2::new(
            (ndc.x + 1.0) / 2.0 * 320.0,
            200.0 - (ndc.y + 1.0) / 2.0 * 200.0,
        );
        worst = worst.max((gl - cam.project(p)).length());
        // The ray through the projection passes through the point.
        let d = cam.ray_through(cam.project(p));
        let off = (p - cam.eye) - d * (p - cam.eye).dot(d);
        assert!(off.length() < 1e-9, "ray misses {p}: {off}");
    }
    assert!(worst < 1e-9, "camera models disagree by {worst} px");
}

/// The image's top rows show the top of the world and its left columns the left: a red
/// sphere above the centre and a green one to the lower right land where pixel-centre
/// rays meet them.
#[test]
fn test_readback_orientation() {
    let red = (DVec3::new(0.0, 0.8, 0.0), 0.25);
    let green = (DVec3::new(0.8, -0.6, 0.0), 0.25);
    let object = |(c, r): (DVec3, f64), colour: &str| {
        format!(
            "[[object]]\nprimitive = \"sphere\"\nsegments = 64\nrings = 32\ntranslate = {}\n\
             scale = [{r:?}, {r:?}, {r:?}]\n[object.material]\nambient = {colour}\n\
             diffuse = [0.0, 0.0, 0.0]\nspecular = [0.0, 0.0, 0.0]\n",
            v3(c)
        )
    };
    let toml = format!(
        "[output]\nwidth = 256\nheight = 192\nbackground = [0.0, 0.0, 0.0]\n\
         [render]\nshading = \"flat\"\n{AMBIENT_ONLY}{}{}",
        object(red, "[1.0, 0.0, 0.0]"),
        object(green, "[0.0, 1.0, 0.0]"),
    );
    let (cam, img) = render_with_camera(&mut renderer(), &toml);
    let (w, h) = img.dimensions();
    for ((c, radius), channel, label) in [(red, 0, "red"), (green, 1, "green")] {
        let (mut got, mut n_got) = (DVec2::ZERO, 0.0);
        let (mut want, mut n_want) = (DVec2::ZERO, 0.0);
        for y in 0..h {
            for x in 0..w {
                if rgb(&img, x, y)[channel] > 128 {
                    got += centre(x, y);
                    n_got += 1.0;
                }
                if ray_sphere(cam.eye, cam.ray(x, y), c, radius).is_some() {
                    want += centre(x, y);
                    n_want += 1.0;
                }
            }
        }
        let (got, want) = (got / n_got, want / n_want);
        println!(
            "readback: {label} sphere centroid {got:.2} ({n_got} px), rays {want:.2} ({n_want} px)"
        );
        check(
            n_got > 100.0 && (got - want).length() < 1.0,
            "readback-orientation",
            &img,
            None,
            || format!("the {label} sphere is at {got} in the image, expected {want}"),
        );
    }
    // Top half of the world, top rows of the image.
    let (_, red_row) = cam.pixel_of(red.0);
    assert!(red_row < h / 2, "red sphere row {red_row}");
}
