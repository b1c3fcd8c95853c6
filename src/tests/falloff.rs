//! The corrected set's spot cones, distance attenuation (C9, LIGHT_FALLOFF) and emission
//! (C10): GL against the reference under every shading, and the pixels the equations give,
//! evaluated here.
//!
//! The scene: the plane [-1, 1]^2 facing +Z, filling a 45-degree view from the Z axis; one
//! point light on the axis at height `H`, pointing down, with a cone and inverse-square
//! attenuation; a white material without specular, no ambient. A point of the plane at
//! distance `r` from the axis sees the light at the angle `t`, `tan t = r / H`, from
//! `d = H / cos t`: it is lit `I cos t * cos(t)^e / d^2` inside the cutoff, 0 outside.

use glam::DVec3;

use crate::pipeline::Variant;
use crate::scene::load::LoadedScene;
use crate::scene::skip::{Skips, closed_per_object};
use crate::tests::common::{self, Camera};

const SIZE: u32 = 128;
/// The eye's distance at which the plane fills a 45-degree view.
const EYE: f64 = 2.414_213_562_373_095;
/// The light's height above the plane.
const H: f64 = 1.0;
/// The light's diffuse intensity: 0.9 at the centre, under `1 / H^2`.
const INTENSITY: f64 = 0.9 * H * H;
const CUTOFF_DEG: f64 = 35.0;
/// Large enough that the cone's edge is soft (cos(35 deg)^12 = 0.09), so that GL's f32 and
/// the reference's f64 disagree on no pixel by more than the rounding.
const EXPONENT: f64 = 12.0;

const SHADINGS: [(&str, &str); 4] = [
    ("phong", "duplicate"),
    ("gouraud", "duplicate"),
    ("flat", "duplicate"),
    ("flat", "geometry"),
];

fn scene(shading: &str, method: &str, segments: u32, emission: f64) -> String {
    format!(
        "[output]\nwidth = {SIZE}\nheight = {SIZE}\nbackground = [0.0, 1.0, 0.0]\n\
         [camera]\neye = [0.0, 0.0, {EYE}]\nfovy_deg = 45.0\n\
         [render]\nshaders = \"corrected\"\nshading = \"{shading}\"\nflat_method = \"{method}\"\n\
         [[light]]\nposition = [0.0, 0.0, {H}]\nambient = [0.0, 0.0, 0.0]\n\
         diffuse = [{INTENSITY}, {INTENSITY}, {INTENSITY}]\nspecular = [0.0, 0.0, 0.0]\n\
         attenuation = [0.0, 0.0, 1.0]\nspot_direction = [0.0, 0.0, -1.0]\n\
         spot_cutoff_deg = {CUTOFF_DEG}\nspot_exponent = {EXPONENT}\n\
         [[object]]\nprimitive = \"plane\"\nsegments = {segments}\nrotate_deg = [90.0, 0.0, 0.0]\n\
         [object.material]\nambient = [1.0, 1.0, 1.0]\ndiffuse = [1.0, 1.0, 1.0]\n\
         specular = [0.0, 0.0, 0.0]\nemission = [{emission}, 0.0, 0.0]\n"
    )
}

fn variant_of(loaded: &LoadedScene) -> Variant {
    let closed = closed_per_object(loaded)[0];
    Variant::for_object(
        &loaded.scene.render,
        loaded,
        &loaded.objects[0],
        &Skips::ALL,
        closed,
    )
    .unwrap()
}

/// The lit value of the plane's point `p` (z = 0), from the equation above.
fn expected(p: DVec3) -> f64 {
    let to_light = DVec3::new(0.0, 0.0, H) - p;
    let d = to_light.length();
    let cos_t = H / d;
    if cos_t <= CUTOFF_DEG.to_radians().cos() {
        return 0.0;
    }
    INTENSITY * cos_t * cos_t.powf(EXPONENT) / (d * d)
}

#[test]
fn a_spot_light_with_attenuation_lights_the_plane_as_the_equation_says() {
    for (shading, method) in SHADINGS {
        // Per-fragment lighting is exact on one quad. Per-vertex and per-face lighting
        // take the fine grid (64 x 64): a pixel is then within the range the equation
        // takes over the cell around it (a vertex of its triangle lies within one cell).
        let (segments, cell) = if shading == "phong" {
            (1, 0.0)
        } else {
            (64, 2.0 / 64.0)
        };
        let tolerance = 2;
        let name = format!("falloff-{shading}-{method}");
        let loaded = common::load(&scene(shading, method, segments, 0.0));
        let v = variant_of(&loaded);
        assert!(v.falloff(), "{name}: {}", v.name());
        let (gl, _) = common::gl_and_reference(&name, &loaded);
        let camera = Camera::of(&loaded.scene);
        let (mut lit, mut dark, mut wrong) = (0, 0, Vec::new());
        for (x, y, px) in gl.enumerate_pixels() {
            let d = camera.ray(x, y);
            let Some(p) = common::ray_plane(camera.eye, d, DVec3::ZERO, DVec3::Z) else {
                continue;
            };
            if p.x.abs().max(p.y.abs()) > 0.97 {
                continue;
            }
            let want = common::to_u8(expected(p));
            if want > 0 {
                lit += 1;
            } else {
                dark += 1;
            }
            let around = [-cell, 0.0, cell].into_iter().flat_map(|dx| {
                [-cell, 0.0, cell].map(|dy| common::to_u8(expected(p + DVec3::new(dx, dy, 0.0))))
            });
            let (lo, hi) = around.fold((want, want), |(lo, hi), v| (lo.min(v), hi.max(v)));
            let within = px[0] + tolerance >= lo && px[0] <= hi.saturating_add(tolerance);
            if !within || px[1] != px[0] {
                wrong.push(((x, y), [px[0], px[1], px[2]], (lo, hi)));
            }
        }
        assert!(
            lit > 3000 && dark > 3000,
            "{name}: {lit} lit, {dark} dark pixels"
        );
        let first: Vec<_> = wrong.iter().take(5).collect();
        common::check(wrong.is_empty(), &name, &gl, None, || {
            format!(
                "{} pixels off the equation by over {tolerance} LSB, e.g. {first:?}",
                wrong.len()
            )
        });
        // The centre: 0.9 of full scale (230).
        let (cx, cy) = camera.pixel_of(DVec3::ZERO);
        let c = common::rgb(&gl, cx, cy);
        assert!(c[0].abs_diff(230) <= 4, "{name}: centre {c:?}");
    }
}

#[test]
fn emission_is_added_where_no_light_reaches_and_gl_matches_the_reference() {
    for (shading, method) in SHADINGS {
        let name = format!("emission-{shading}-{method}");
        let loaded = common::load(&scene(shading, method, 1, 0.25));
        let (gl, _) = common::gl_and_reference(&name, &loaded);
        // A corner of the plane, outside the cone: the emission alone, (0.25, 0, 0).
        let camera = Camera::of(&loaded.scene);
        let (x, y) = camera.pixel_of(DVec3::new(0.9, 0.9, 0.0));
        assert_eq!(
            common::rgb(&gl, x, y),
            [common::to_u8(0.25), 0, 0],
            "{name}"
        );
    }
}

#[test]
fn lights_without_falloff_take_variants_without_it_and_the_falloff_code_changes_nothing() {
    let text = scene("phong", "duplicate", 1, 0.0)
        .replace("attenuation = [0.0, 0.0, 1.0]\n", "")
        .replace(&format!("spot_cutoff_deg = {CUTOFF_DEG}\n"), "");
    let loaded = common::load(&text);
    let v = variant_of(&loaded);
    assert!(!v.falloff(), "{}", v.name());
    let Variant::Corrected(key) = v else {
        panic!("the corrected set draws with a corrected variant")
    };
    // The general key with and without LIGHT_FALLOFF light the plane the same, exactly.
    let frame = crate::scene::frame::FrameUniforms::new(&loaded.scene);
    let object = &loaded.objects[0];
    let p = crate::pipeline::cpu::Precision::Exact;
    let plain = crate::pipeline::corrected::cpu::program(&key, &frame, object, p);
    let with = crate::pipeline::corrected::Key {
        falloff: true,
        ..key
    };
    let with = crate::pipeline::corrected::cpu::program(&with, &frame, object, p);
    for i in 0..=20 {
        let at = DVec3::new(-1.0 + 0.1 * f64::from(i), 0.3, 0.0);
        let input = crate::pipeline::corrected::cpu::FragmentInput::Phong {
            world_position: at,
            normal: DVec3::Z,
            face_normal: DVec3::ZERO,
            color: DVec3::ONE,
        };
        let uv = glam::DVec2::ZERO;
        assert_eq!(
            plain.fragment_main(input, uv),
            with.fragment_main(input, uv),
            "{at}"
        );
    }
}

#[test]
fn the_analytic_backend_lights_the_spot_as_gl_does() {
    // The exact plane, ray cast: the same falloff through the CPU twin in f64.
    let loaded = common::load(&scene("phong", "duplicate", 1, 0.0));
    let gl = common::renderer().render(&loaded).expect("GL render");
    let exact = crate::backend::analytic::render(&loaded).expect("analytic render");
    let max = common::max_abs_diff(&gl, &exact);
    let over1 = common::count_over(&gl, &exact, 1);
    println!("falloff: GL against analytic: max {max} LSB, {over1} px over 1 LSB");
    assert!(
        max <= 2 && over1 * 1000 <= (SIZE * SIZE) as usize,
        "GL against analytic: max {max} LSB, {over1} px over 1 LSB"
    );
}
