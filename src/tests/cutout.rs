//! Cut-out textures: a quad whose texture has an alpha hole, drawn by the GL renderer (the
//! corrected and fixed-function sets), the reference and the legacy pipeline; the hole shows
//! the background and the object behind it, GL matches the reference within the bounds of
//! `src/tests/reference.rs`, and the legacy pipeline the fixed-function set within those of
//! `src/tests/legacy/`. Then MTL `map_d` (alpha channel or luminance, resampled), `d` / `Tr`
//! (ignored with a warning), the cutoff parameter, the back of a leaf, culling, and the
//! refusals of the tutorial set and the analytic backend.
//!
//! The camera sees the quad [-1, 1]^2 (z = 0) fill the 256x256 image exactly (fovy 45
//! degrees, eye at 1 / tan(22.5 degrees)), 8 pixels to a texel, so every pixel centre is an
//! odd number of sixteenths of a texel from the texel centres and the alpha filtered there
//! ([`filtered_alpha`], computed here) is never within 0.027 (7 LSB) of 0.5: far from the
//! cutoff on every backend. Expected pixels come from that geometry and the lighting
//! equation (ambient 0.2 + diffuse 0.6 at N . L = 1: 204).

use std::path::Path;

use image::{GrayImage, Luma, Rgba, RgbaImage};

use crate::error::{Error, Refusal};
use crate::pipeline::Variant;
use crate::scene::load::LoadedScene;
use crate::scene::skip::Skips;
use crate::scene::warnings::WarningKind;
use crate::tests::common::{self, TempDir};

const SIZE: u32 = 256;
/// The eye's distance at which the quad fills a 45-degree view: 1 / tan(22.5 degrees).
const EYE: f64 = 2.414_213_562_373_095;
/// Texels of the test textures on a side; the hole is texels 8..24 on both axes.
const TEXELS: u32 = 32;
/// A lit red texel (0.2 ambient + 0.6 diffuse), the blue object behind, the background.
const RED: [u8; 3] = [204, 0, 0];
const BLUE: [u8; 3] = [0, 0, 204];
const GREEN: [u8; 3] = [0, 255, 0];

fn in_hole(i: u32, j: u32) -> bool {
    (8..24).contains(&i) && (8..24).contains(&j)
}

/// A 32x32 red texture, alpha `hole_alpha` in the hole and 255 elsewhere (the hole's colour
/// is red too, so a hole that is not cut out shows red).
fn leaf(hole_alpha: u8) -> RgbaImage {
    RgbaImage::from_fn(TEXELS, TEXELS, |i, j| {
        Rgba([255, 0, 0, if in_hole(i, j) { hole_alpha } else { 255 }])
    })
}

/// The scene: the cut-out quad at z = 0 seen from +Z (`front`) or -Z, a directional light
/// from the camera's side (no global ambient, the fixed-function set's default 0.2), `material` extra keys; with `behind`, a blue quad at z = -1
/// covering x in [0, 1], y in [-0.5, 0.5].
fn scene_text(
    texture: &Path,
    set: &str,
    shading: &str,
    front: bool,
    behind: bool,
    material: &str,
) -> String {
    let z = if front { EYE } else { -EYE };
    let mut t = format!(
        "[output]\nwidth = {SIZE}\nheight = {SIZE}\nbackground = [0.0, 1.0, 0.0]\n\
         [camera]\neye = [0.0, 0.0, {z}]\nfovy_deg = 45.0\n\
         [render]\nshaders = \"{set}\"\nshading = \"{shading}\"\n\
         [lighting]\nglobal_ambient = [0.0, 0.0, 0.0]\nnormals = \"normalize\"\n\
         [[light]]\ntype = \"directional\"\ndirection = [0.0, 0.0, {d}]\n\
         ambient = [0.2, 0.2, 0.2]\ndiffuse = [0.6, 0.6, 0.6]\nspecular = [0.0, 0.0, 0.0]\n\
         [[object]]\nprimitive = \"plane\"\nrotate_deg = [90.0, 0.0, 0.0]\n\
         [object.material]\nambient = [1.0, 1.0, 1.0]\ndiffuse = [1.0, 1.0, 1.0]\n\
         specular = [0.0, 0.0, 0.0]\ntexture = {texture:?}\n{material}",
        d = if front { -1.0 } else { 1.0 },
    );
    if behind {
        t += "[[object]]\nprimitive = \"plane\"\nrotate_deg = [90.0, 0.0, 0.0]\n\
              translate = [0.5, 0.0, -1.0]\nscale = [0.5, 0.5, 0.5]\n\
              [object.material]\nambient = [0.0, 0.0, 1.0]\ndiffuse = [0.0, 0.0, 1.0]\n\
              specular = [0.0, 0.0, 0.0]\n";
    }
    t
}

/// The alpha GL_LINEAR / GL_REPEAT filters from the test textures (alpha 0 in the hole, 1
/// elsewhere) at the centre of pixel `(x, y)` (top row 0): texcoord ((x + 0.5) / 256,
/// 1 - (y + 0.5) / 256), the hole being symmetric under the mirror of the back view. The
/// hole's corners are rounded: there one of the four texels is in the hole. At a pixel
/// centre the fractions are odd sixteenths, so this alpha is never within 0.027 of 0.5.
fn filtered_alpha(x: u32, y: u32) -> f64 {
    let n = f64::from(TEXELS);
    let u = (f64::from(x) + 0.5) / f64::from(SIZE) * n - 0.5;
    let v = (1.0 - (f64::from(y) + 0.5) / f64::from(SIZE)) * n - 0.5;
    let (fu, fv) = (u.floor(), v.floor());
    let (a, b) = (u - fu, v - fv);
    let alpha = |i: f64, j: f64| {
        let (i, j) = (i.rem_euclid(n) as u32, j.rem_euclid(n) as u32);
        // GL's texel row j is the image's row TEXELS - 1 - j.
        if in_hole(i, TEXELS - 1 - j) { 0.0 } else { 1.0 }
    };
    alpha(fu, fv) * (1.0 - a) * (1.0 - b)
        + alpha(fu + 1.0, fv) * a * (1.0 - b)
        + alpha(fu, fv + 1.0) * (1.0 - a) * b
        + alpha(fu + 1.0, fv + 1.0) * a * b
}

/// What pixel `(x, y)` (top row 0) shows, or `None` within 1.5 px of the blue quad's
/// edges (not on pixel edges): red where the filtered alpha passes 0.5, else the blue
/// quad or the background.
fn expected(x: u32, y: u32, behind: bool) -> Option<[u8; 3]> {
    if filtered_alpha(x, y) >= 0.5 {
        return Some(RED);
    }
    if !behind {
        return Some(GREEN);
    }
    // The blue quad at depth EYE + 1: x in [0, 1] -> pixels 128 .. 128 (1 + s), y in
    // [-0.5, 0.5] -> 128 (1 -+ s / 2), s = EYE / (EYE + 1).
    let s = EYE / (EYE + 1.0);
    let (px, py) = (f64::from(x) + 0.5, f64::from(y) + 0.5);
    let (x0, x1) = (128.0, 128.0 * (1.0 + s));
    let (y0, y1) = (128.0 * (1.0 - s / 2.0), 128.0 * (1.0 + s / 2.0));
    let near = |v: f64, a: f64, b: f64| (v - a).abs() < 1.5 || (v - b).abs() < 1.5;
    if near(px, x0, x1) || near(py, y0, y1) {
        return None;
    }
    let inside = (x0..x1).contains(&px) && (y0..y1).contains(&py);
    Some(if inside { BLUE } else { GREEN })
}

/// Panics naming `name` unless every pixel of `img` is its expected colour within 2 LSB.
fn check_picture(name: &str, img: &RgbaImage, behind: bool) {
    let (mut wrong, mut first) = (0, None);
    let mut want = RgbaImage::from_pixel(SIZE, SIZE, Rgba([255, 0, 255, 255]));
    for (x, y, p) in img.enumerate_pixels() {
        let Some(e) = expected(x, y, behind) else {
            continue;
        };
        want.put_pixel(x, y, Rgba([e[0], e[1], e[2], 255]));
        if common::channel_diff([p[0], p[1], p[2]], e) > 2 {
            wrong += 1;
            first.get_or_insert((x, y, p.0, e));
        }
    }
    common::check(wrong == 0, name, img, Some(&want), || {
        format!("{wrong} pixels are not what the geometry says (first: {first:?})")
    });
}

/// The largest channel difference and the pixels more than 1 LSB apart.
fn difference(a: &RgbaImage, b: &RgbaImage) -> (u8, usize) {
    (common::max_abs_diff(a, b), common::count_over(a, b, 1))
}

fn load_text(text: &str) -> LoadedScene {
    common::load(text)
}

fn gl_and_reference(text: &str) -> (RgbaImage, RgbaImage) {
    let loaded = load_text(text);
    let gl = common::renderer().render(&loaded).expect("GL render");
    let reference = crate::backend::reference::render(&loaded).expect("reference render");
    (gl, reference)
}

#[test]
fn the_hole_shows_what_is_behind_on_gl_reference_and_legacy() {
    let dir = TempDir::new("cutout");
    let texture = dir.join("leaf.png");
    leaf(0).save(&texture).unwrap();
    let legacy = common::legacy();
    for (set, shading) in [
        ("corrected", "phong"),
        ("corrected", "gouraud"),
        ("corrected", "flat"),
        ("fixed-function", "gouraud"),
        ("fixed-function", "flat"),
    ] {
        for front in [true, false] {
            // Seen from behind, the blue quad would be in front: left out.
            let behind = front;
            let side = if front { "front" } else { "back" };
            let text = scene_text(&texture, set, shading, front, behind, "");
            let loaded = load_text(&text);
            assert_eq!(loaded.objects[0].alpha_cutoff, Some(0.5));
            let name = format!("cutout-{set}-{shading}-{side}");
            let (gl, reference) = gl_and_reference(&text);
            // The back lit as well as the front (204, not ambient's 51): two-sided.
            check_picture(&format!("{name}-gl"), &gl, behind);
            check_picture(&format!("{name}-reference"), &reference, behind);
            // src/tests/reference.rs's bounds: no pixel over 2 LSB, 0.01% over 1.
            common::assert_reference_bounds(&name, &gl, &reference);
            if set == "fixed-function" {
                let old = legacy.render(&loaded).expect("legacy render");
                check_picture(&format!("{name}-legacy"), &old, behind);
                // src/tests/legacy's bounds: 2 LSB, 0.1% over 1.
                let (max, over1) = difference(&gl, &old);
                println!("{name}: legacy against GL: max {max} LSB, {over1} px over 1 LSB");
                assert!(max <= 2 && over1 * 1000 <= (SIZE * SIZE) as usize, "{name}");
            }
        }
    }
}

/// Whether the hole (pixels 96..160, texels wholly inside it) shows the background and
/// the rim (pixels 0..48) the lit red quad, in `img`.
fn cut_out(img: &RgbaImage) -> bool {
    let near = |x: u32, y: u32, c: [u8; 3]| common::channel_diff(common::rgb(img, x, y), c) <= 2;
    let hole = (96..160).all(|x| (96..160).all(|y| near(x, y, GREEN)));
    let rim = (0..48).all(|x| (0..SIZE).all(|y| near(x, y, RED)));
    assert!(rim, "the rim is the lit quad");
    hole
}

#[test]
fn the_cutoff_is_a_material_parameter() {
    let dir = TempDir::new("cutoff");
    let texture = dir.join("leaf.png");
    // Alpha 100/255 = 0.39 in the hole.
    leaf(100).save(&texture).unwrap();
    let text = |material: &str| scene_text(&texture, "corrected", "phong", true, false, material);
    // Default 0.5 and 1.0 (only alpha 255 passes): cut out; 0.3: the hole's texels pass.
    for (material, cut) in [
        ("", true),
        ("alpha_cutoff = 1.0\n", true),
        ("alpha_cutoff = 0.3\n", false),
    ] {
        let (gl, reference) = gl_and_reference(&text(material));
        assert_eq!(cut_out(&gl), cut, "GL: {material}");
        assert_eq!(cut_out(&reference), cut, "reference: {material}");
        if !cut {
            assert!(common::channel_diff(common::rgb(&gl, 128, 128), RED) <= 2);
        }
    }
    // 0: no alpha test at all, the variant of an opaque texture.
    let loaded = load_text(&text("alpha_cutoff = 0.0\n"));
    assert_eq!(loaded.objects[0].alpha_cutoff, None);
    let variant = variant_of(&loaded);
    assert!(!variant.name().contains("cutout"), "{}", variant.name());
    let gl = common::renderer().render(&loaded).unwrap();
    assert!(!cut_out(&gl));
}

fn variant_of(loaded: &LoadedScene) -> Variant {
    Variant::for_object(
        &loaded.scene.render,
        loaded,
        &loaded.objects[0],
        &Skips::ALL,
        crate::scene::skip::closed_per_object(loaded)[0],
    )
    .unwrap()
}

/// An OBJ quad [-1, 1]^2 at z = 0 facing +Z, texcoords (x + 1) / 2, (y + 1) / 2, with
/// material `leaf` from `m.mtl`.
const QUAD_OBJ: &str = "mtllib m.mtl\nv -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\n\
    vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvn 0 0 1\nusemtl leaf\nf 1/1/1 2/2/1 3/3/1 4/4/1\n";

fn obj_scene(dir: &TempDir, mtl: &str) -> String {
    dir.write("m.obj", QUAD_OBJ);
    dir.write(
        "m.mtl",
        format!("newmtl leaf\nKa 1 1 1\nKd 1 1 1\nKs 0 0 0\n{mtl}"),
    );
    format!(
        "[output]\nwidth = {SIZE}\nheight = {SIZE}\nbackground = [0.0, 1.0, 0.0]\n\
         [camera]\neye = [0.0, 0.0, {EYE}]\nfovy_deg = 45.0\n\
         [[light]]\ntype = \"directional\"\ndirection = [0.0, 0.0, -1.0]\n\
         ambient = [0.2, 0.2, 0.2]\ndiffuse = [0.6, 0.6, 0.6]\nspecular = [0.0, 0.0, 0.0]\n\
         [[object]]\nmesh = {:?}\n",
        dir.join("m.obj")
    )
}

/// A 32x32 opaque red RGB texture (no alpha channel).
fn red_rgb(dir: &TempDir) {
    image::RgbImage::from_pixel(TEXELS, TEXELS, image::Rgb([255, 0, 0]))
        .save(dir.join("red.png"))
        .unwrap();
}

#[test]
fn mtl_map_d_is_the_alpha_by_its_alpha_channel_or_luminance() {
    let dir = TempDir::new("map-d");
    red_rgb(&dir);
    // A grey mask: its luminance is the alpha.
    GrayImage::from_fn(TEXELS, TEXELS, |i, j| {
        Luma([if in_hole(i, j) { 0 } else { 255 }])
    })
    .save(dir.join("grey.png"))
    .unwrap();
    // White RGB with the hole in its alpha channel: the alpha is used, not the luminance
    // (which is 255 everywhere).
    RgbaImage::from_fn(TEXELS, TEXELS, |i, j| {
        Rgba([255, 255, 255, if in_hole(i, j) { 0 } else { 255 }])
    })
    .save(dir.join("alpha.png"))
    .unwrap();
    for mask in ["grey.png", "alpha.png"] {
        let text = obj_scene(&dir, &format!("map_Kd red.png\nmap_d {mask}\n"));
        let loaded = load_text(&text);
        let o = &loaded.objects[0];
        assert_eq!(o.alpha_cutoff, Some(0.5), "{mask}");
        let t = o.texture.as_ref().unwrap();
        assert_eq!(t.get_pixel(0, 0).0, [255, 0, 0, 255], "{mask}");
        assert_eq!(t.get_pixel(12, 20).0, [255, 0, 0, 0], "{mask}");
        let (gl, reference) = gl_and_reference(&text);
        check_picture(&format!("map-d-{mask}-gl"), &gl, false);
        check_picture(&format!("map-d-{mask}-reference"), &reference, false);
    }
    // map_d alone: a white texture with its alpha.
    let loaded = load_text(&obj_scene(&dir, "map_d grey.png\n"));
    let t = loaded.objects[0].texture.as_ref().unwrap();
    assert_eq!(t.get_pixel(0, 0).0, [255; 4]);
    assert_eq!(t.get_pixel(12, 12).0, [255, 255, 255, 0]);
    // A mask of another size is resampled to the colour texture's, with a warning.
    GrayImage::from_fn(16, 16, |i, j| {
        Luma([if in_hole(2 * i, 2 * j) { 0 } else { 255 }])
    })
    .save(dir.join("small.png"))
    .unwrap();
    let loaded = load_text(&obj_scene(&dir, "map_Kd red.png\nmap_d small.png\n"));
    assert!(loaded.warnings.has(WarningKind::AlphaMapResampled));
    let t = loaded.objects[0].texture.as_ref().unwrap();
    // Texel 7's centre is 1/4 of the way from mask texel 3 (255) to 4 (0); texel 8's 3/4.
    let alpha: Vec<u8> = [0, 7, 8, 16]
        .iter()
        .map(|&i| t.get_pixel(i, 16).0[3])
        .collect();
    assert_eq!(alpha, [255, 191, 64, 0]);
}

#[test]
fn constant_dissolve_is_ignored_with_a_warning_and_solid_stays_solid() {
    let dir = TempDir::new("dissolve");
    red_rgb(&dir);
    for statement in ["d 0", "Tr 1", "d 0.3"] {
        for texture in ["", "map_Kd red.png\n"] {
            let text = obj_scene(&dir, &format!("{statement}\n{texture}"));
            let loaded = load_text(&text);
            assert!(
                loaded.warnings.has(WarningKind::ConstantDissolveIgnored),
                "{statement}: {}",
                loaded.warnings
            );
            assert_eq!(loaded.objects[0].alpha_cutoff, None, "{statement}");
            // Drawn whole: the hole's place is the material's (white or red) lit colour.
            let gl = common::renderer().render(&loaded).unwrap();
            let want = if texture.is_empty() { [204; 3] } else { RED };
            let centre = common::rgb(&gl, 128, 128);
            assert!(
                common::channel_diff(centre, want) <= 2,
                "{statement}: {centre:?}"
            );
        }
    }
    // `d 1` and `Tr 0` say opaque: no warning.
    for statement in ["d 1", "Tr 0", "d 1.000000"] {
        let loaded = load_text(&obj_scene(&dir, &format!("{statement}\n")));
        assert!(
            !loaded.warnings.has(WarningKind::ConstantDissolveIgnored),
            "{statement}"
        );
    }
}

#[test]
fn a_texture_without_alpha_is_drawn_as_before() {
    let dir = TempDir::new("opaque");
    // The same red texels as RGB and as RGBA with alpha 255 everywhere.
    red_rgb(&dir);
    leaf(255).save(dir.join("rgba.png")).unwrap();
    let mut images = Vec::new();
    for file in ["red.png", "rgba.png"] {
        let text = scene_text(&dir.join(file), "corrected", "phong", true, true, "");
        let loaded = load_text(&text);
        assert_eq!(loaded.objects[0].alpha_cutoff, None, "{file}");
        let v = variant_of(&loaded);
        assert!(
            !v.defines().iter().any(|d| d.to_string() == "ALPHA_TEST"),
            "{file}"
        );
        images.push(common::renderer().render(&loaded).unwrap());
    }
    assert_eq!(common::max_abs_diff(&images[0], &images[1]), 0);
    // Whole: red everywhere, the blue quad hidden behind it.
    assert!(
        images[0]
            .pixels()
            .all(|p| common::channel_diff([p[0], p[1], p[2]], RED) <= 2)
    );
}

#[test]
fn cut_out_objects_are_never_back_face_culled() {
    let dir = TempDir::new("cull");
    let texture = dir.join("leaf.png");
    leaf(0).save(&texture).unwrap();
    let opaque = dir.join("opaque.png");
    leaf(255).save(&opaque).unwrap();
    let cube = |t: &Path| {
        format!(
            "[[object]]\nprimitive = \"cube\"\nscale = [0.5, 0.5, 0.5]\n[object.material]\ntexture = {t:?}\n"
        )
    };
    let loaded = load_text(&format!("{}{}", cube(&texture), cube(&opaque)));
    let frame = crate::scene::frame::FrameUniforms::new(&loaded.scene);
    let culled = crate::scene::skip::cull_decisions(&loaded, &Skips::default(), &frame);
    assert_eq!(culled, [false, true]);
}

#[test]
fn the_tutorial_set_and_the_analytic_backend_refuse_cut_outs_by_name() {
    let dir = TempDir::new("refuse");
    let texture = dir.join("leaf.png");
    leaf(0).save(&texture).unwrap();
    let tutorial = load_text(&scene_text(&texture, "tutorial", "phong", true, false, ""));
    let corrected = load_text(&scene_text(&texture, "corrected", "phong", true, false, ""));
    let refused = |r: crate::error::Result<()>| match r {
        Err(Error::Refused { refusal, .. }) => refusal,
        other => panic!("expected a refusal, got {other:?}"),
    };
    assert_eq!(
        refused(crate::backend::reference::render(&tutorial).map(|_| ())),
        Refusal::CutOut {
            by: "the tutorial shader set"
        }
    );
    assert_eq!(
        refused(crate::backend::analytic::check(&corrected)),
        Refusal::CutOut {
            by: "the analytic backend"
        }
    );
    // Drawn opaque with alpha_cutoff = 0, the tutorial set draws it.
    let opaque = scene_text(
        &texture,
        "tutorial",
        "phong",
        true,
        false,
        "alpha_cutoff = 0.0\n",
    );
    crate::backend::reference::render(&load_text(&opaque)).unwrap();
}
