//! Textures: their orientation on the checker plane and the crate, and how each set
//! combines the texture with the lighting.

use crate::scene::lighting::{FlatMethod, ReflectionModel, ShaderSet, ShadingModel};
use glam::{DVec2, DVec3};
use image::{Rgba, RgbaImage};

use super::common::{self, Camera, check, ray_plane, render_with_camera, renderer, rgb, rgb_u8};
use super::support::{AMBIENT_ONLY, BACKGROUND, Lighting, centre, inside_margin, render_table, v3};

/// Samples an 8-bit image as GL does with GL_LINEAR and GL_REPEAT, with the image uploaded
/// so that texcoord (0, 0) is its bottom-left (texel row t counts from the bottom).
fn sample_bilinear(img: &RgbaImage, uv: DVec2) -> DVec3 {
    let (w, h) = (i64::from(img.width()), i64::from(img.height()));
    let s = uv.x * w as f64 - 0.5;
    let t = uv.y * h as f64 - 0.5;
    let (i0, j0) = (s.floor(), t.floor());
    let (a, b) = (s - i0, t - j0);
    let texel = |i: i64, j: i64| {
        let (i, j) = (i.rem_euclid(w) as u32, j.rem_euclid(h) as u32);
        let p = img.get_pixel(i, img.height() - 1 - j);
        DVec3::new(p[0].into(), p[1].into(), p[2].into()) / 255.0
    };
    let (i0, j0) = (i0 as i64, j0 as i64);
    (texel(i0, j0) * (1.0 - a) + texel(i0 + 1, j0) * a) * (1.0 - b)
        + (texel(i0, j0 + 1) * (1.0 - a) + texel(i0 + 1, j0 + 1) * a) * b
}

/// Compares a textured render of the plane z = `face_z` facing +Z, whose texcoords are
/// (u, v) = ((x + 1) / 2, (y + 1) / 2), against GL_LINEAR sampling done here.
fn check_textured_face(
    name: &str,
    img: &RgbaImage,
    cam: &Camera,
    texture: &RgbaImage,
    face_z: f64,
) {
    let (w, h) = img.dimensions();
    let mut expected = RgbaImage::from_pixel(w, h, Rgba([255, 0, 255, 255]));
    let (mut n, mut over2, mut worst) = (0usize, 0usize, 0u8);
    let square = [
        DVec3::new(-1.0, -1.0, face_z),
        DVec3::new(1.0, -1.0, face_z),
        DVec3::new(1.0, 1.0, face_z),
        DVec3::new(-1.0, 1.0, face_z),
    ]
    .map(|p| cam.project(p));
    for y in 0..h {
        for x in 0..w {
            if inside_margin(centre(x, y), &square) < 1.5 {
                continue;
            }
            let q = ray_plane(
                cam.eye,
                cam.ray(x, y),
                DVec3::new(0.0, 0.0, face_z),
                DVec3::Z,
            )
            .expect("the face is in front of the camera");
            let uv = DVec2::new((q.x + 1.0) / 2.0, (q.y + 1.0) / 2.0);
            let [r, g, b] = rgb_u8(sample_bilinear(texture, uv));
            expected.put_pixel(x, y, Rgba([r, g, b, 255]));
            let d = common::channel_diff(rgb(img, x, y), [r, g, b]);
            n += 1;
            worst = worst.max(d);
            if d > 2 {
                over2 += 1;
            }
        }
    }
    println!(
        "{name}: {n} px of the face against GL_LINEAR sampling in f64: {over2} differ by > 2 \
         LSB, largest {worst} LSB"
    );
    // 0.5% may differ by more than 2 LSB (the rasterizer's fixed-point texcoords and
    // filter weights at sharp texel edges); measured on llvmpipe: none, largest 1 LSB.
    check(
        n > 20_000 && over2 * 200 <= n,
        name,
        img,
        Some(&expected),
        || {
            format!(
                "{over2} of {n} face pixels differ from the sampled texture by > 2 LSB \
                 (largest {worst})"
            )
        },
    );
}

/// The checker plane: texcoord (0, 1), the image's top-left (red) cell, lands at the
/// top-left of the quad on screen and (1, 0), the bottom-right (blue) cell, at its
/// bottom-right; the whole face matches the texture sampled here.
#[test]
fn test_texture_orientation_on_the_checker_plane() {
    let mut r = renderer();
    let texture = image::open(format!("{}/assets/textures/checker.png", common::ROOT))
        .expect("checker.png")
        .to_rgba8();
    assert_eq!(
        texture.get_pixel(0, 0).0,
        [255, 0, 0, 255],
        "asset: red top-left"
    );
    assert_eq!(
        texture.get_pixel(255, 255).0,
        [0, 0, 255, 255],
        "asset: blue bottom-right"
    );
    for set in [ShaderSet::Corrected, ShaderSet::Tutorial] {
        let name = format!("texture-checker-{set}");
        // The plane (XZ, facing +Y, u along +X, v along -Z) turned by Rx(90) into the XY
        // plane facing +Z, with v along +Y: (u, v) = ((x + 1) / 2, (y + 1) / 2).
        let toml = format!(
            "[output]\nwidth = 256\nheight = 256\nbackground = {bg}\n{render}{AMBIENT_ONLY}\
             [[object]]\nprimitive = \"plane\"\nrotate_deg = [90.0, 0.0, 0.0]\n\
             [object.material]\nambient = [1.0, 1.0, 1.0]\ndiffuse = [0.0, 0.0, 0.0]\n\
             specular = [0.0, 0.0, 0.0]\ntexture = \"assets/textures/checker.png\"\n",
            bg = v3(DVec3::from(BACKGROUND)),
            render = render_table(
                ShadingModel::Phong,
                ReflectionModel::BlinnPhong,
                set,
                FlatMethod::Duplicate
            ),
        );
        let (cam, img) = render_with_camera(&mut r, &toml);
        // Cell centres: top-left cell at uv (1/16, 15/16) -> world (-7/8, 7/8).
        let probe = |x: f64, y: f64| {
            let (i, j) = cam.pixel_of(DVec3::new(x, y, 0.0));
            (i, j, rgb(&img, i, j))
        };
        let (i, j, top_left) = probe(-0.875, 0.875);
        let (_, _, bottom_right) = probe(0.875, -0.875);
        let (_, _, top_right) = probe(0.875, 0.875);
        let (_, _, bottom_left) = probe(-0.875, -0.875);
        println!(
            "{name}: top-left cell at ({i}, {j}) {top_left:?}, bottom-right {bottom_right:?}, \
             top-right {top_right:?}, bottom-left {bottom_left:?}"
        );
        check(
            i < 128 && j < 128 && top_left == [255, 0, 0],
            &name,
            &img,
            None,
            || format!("the image's top-left of the quad is {top_left:?}, not red"),
        );
        check(bottom_right == [0, 0, 255], &name, &img, None, || {
            format!("the bottom-right of the quad is {bottom_right:?}, not blue")
        });
        // The other two corner cells are grey (light or dark), not red or blue.
        for (corner, c) in [("top-right", top_right), ("bottom-left", bottom_left)] {
            check(c[0] == c[1] && c[1] == c[2], &name, &img, None, || {
                format!("the {corner} cell is {c:?}, not grey")
            });
        }
        check_textured_face(&name, &img, &cam, &texture, 0.0);
    }
}

/// The textured crate (its MTL's map_Kd): the front face (+Z) seen head-on shows the
/// texture upright and unmirrored, the red F in its upper-left.
#[test]
fn test_texture_orientation_on_the_crate() {
    let mut r = renderer();
    let texture = image::open(format!("{}/assets/textures/crate.png", common::ROOT))
        .expect("crate.png")
        .to_rgba8();
    // The F's stem, image pixels x in [40, 54), y in [36, 108) (assets/tools/
    // make_textured.py); its middle, well inside.
    assert_eq!(rgb(&texture, 47, 70), [205, 28, 24], "asset: F stem");
    for set in [ShaderSet::Corrected, ShaderSet::Tutorial] {
        let name = format!("texture-crate-{set}");
        let toml = format!(
            "[output]\nwidth = 256\nheight = 256\nbackground = {bg}\n\
             [camera]\neye = [0.0, 0.0, 3.6]\n{render}{AMBIENT_ONLY}\
             [[object]]\nmesh = \"assets/models/crate.obj\"\n\
             [object.material]\nambient = [1.0, 1.0, 1.0]\ndiffuse = [0.0, 0.0, 0.0]\n\
             specular = [0.0, 0.0, 0.0]\n",
            bg = v3(DVec3::from(BACKGROUND)),
            render = render_table(
                ShadingModel::Gouraud,
                ReflectionModel::BlinnPhong,
                set,
                FlatMethod::Duplicate
            ),
        );
        let (cam, img) = render_with_camera(&mut r, &toml);
        // Texel (47, 70) is at uv ((47.5) / 256, 1 - 70.5 / 256), i.e. x = 2u - 1,
        // y = 2v - 1 on the face z = 1: upper-left on screen.
        let (u, v) = (47.5 / 256.0, 1.0 - 70.5 / 256.0);
        let (i, j) = cam.pixel_of(DVec3::new(2.0 * u - 1.0, 2.0 * v - 1.0, 1.0));
        let stem = rgb(&img, i, j);
        // Where a vertically flipped texture would put it.
        let (fi, fj) = cam.pixel_of(DVec3::new(2.0 * u - 1.0, 1.0 - 2.0 * v, 1.0));
        let flipped = rgb(&img, fi, fj);
        println!(
            "{name}: F stem at ({i}, {j}) = {stem:?}; flipped place ({fi}, {fj}) = {flipped:?}"
        );
        check(
            i < 128 && j < 128 && common::channel_diff(stem, [205, 28, 24]) <= 2,
            &name,
            &img,
            None,
            || format!("the F's stem should be red (205, 28, 24) at ({i}, {j}), got {stem:?}"),
        );
        check(
            common::channel_diff(flipped, [205, 28, 24]) > 50,
            &name,
            &img,
            None,
            || format!("the flipped place ({fi}, {fj}) is red too: {flipped:?}"),
        );
        check_textured_face(&name, &img, &cam, &texture, 1.0);

        // Magnified (about 4 screen pixels per texel) on the F's corner: GL_LINEAR
        // magnification, not only minification, matches the sampling done here.
        let close = toml.replace(
            "eye = [0.0, 0.0, 3.6]",
            "eye = [-0.45, 0.45, 1.6]\ntarget = [-0.45, 0.45, 1.0]",
        );
        let (cam, img) = render_with_camera(&mut r, &close);
        check_textured_face(&format!("{name}-magnified"), &img, &cam, &texture, 1.0);
    }
}

/// How each set combines the texture with the lighting, on the checker plane under flat
/// shading and a directional light (so that every term is constant per triangle and
/// known): the corrected set modulates ambient + diffuse and adds specular on top (C4),
/// `C = T (A + D) + S`; the tutorial's shaders multiply all three, `C = T (A + D + S)`.
/// S is evaluated at each triangle's last vertex.
#[test]
fn test_texture_modulates_as_each_set_says() {
    let mut r = renderer();
    let texture = image::open(format!("{}/assets/textures/checker.png", common::ROOT))
        .expect("checker.png")
        .to_rgba8();
    let lighting = Lighting::grey([0.3, 0.5, 0.35], 2.0, [1.0, 1.0, 1.0]);
    let travels = DVec3::new(0.3, -0.2, -1.0);
    let l = -travels.normalize();
    let n = DVec3::Z;
    // The plane turned by Rx(90): corners a(-1,-1) b(1,-1) c(1,1) d(-1,1) at z = 0;
    // triangles (a, b, c) below the diagonal y = x, last vertex c, and (a, c, d) above it,
    // last vertex d.
    let last = [DVec3::new(1.0, 1.0, 0.0), DVec3::new(-1.0, 1.0, 0.0)];
    for (set, method) in [
        (ShaderSet::Corrected, FlatMethod::Duplicate),
        (ShaderSet::Corrected, FlatMethod::Geometry),
        (ShaderSet::Tutorial, FlatMethod::Duplicate),
        (ShaderSet::Tutorial, FlatMethod::Geometry),
    ] {
        let name = format!("texture-modulation-{set}-{method}");
        let toml = format!(
            "[output]\nwidth = 256\nheight = 256\nbackground = {bg}\n{render}\
             [[light]]\ntype = \"directional\"\ndirection = {dir}\n{intensities}\
             [[object]]\nprimitive = \"plane\"\nrotate_deg = [90.0, 0.0, 0.0]\n{material}\
             texture = \"assets/textures/checker.png\"\n",
            bg = v3(DVec3::from(BACKGROUND)),
            render = render_table(ShadingModel::Flat, ReflectionModel::BlinnPhong, set, method),
            dir = v3(travels),
            intensities = lighting.light_intensities_toml(),
            material = lighting.material_toml(),
        );
        let (cam, img) = render_with_camera(&mut r, &toml);
        let (w, h) = img.dimensions();
        let ambient_diffuse =
            lighting.mat_ambient * lighting.light_ambient + lighting.mat_diffuse * n.dot(l);
        let specular: Vec<DVec3> = last
            .iter()
            .map(|p| {
                lighting.mat_specular
                    * lighting.specular_term(
                        ReflectionModel::BlinnPhong,
                        n,
                        l,
                        (cam.eye - *p).normalize(),
                    )
            })
            .collect();
        let square = [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)]
            .map(|(x, y)| cam.project(DVec3::new(x, y, 0.0)));
        let diagonal =
            [DVec3::new(-1.0, -1.0, 0.0), DVec3::new(1.0, 1.0, 0.0)].map(|p| cam.project(p));
        let mut expected = RgbaImage::from_pixel(w, h, Rgba([255, 0, 255, 255]));
        let (mut count, mut over, mut worst, mut other_set_off) = (0usize, 0usize, 0u8, 0usize);
        for y in 0..h {
            for x in 0..w {
                let q2 = centre(x, y);
                let off_diagonal = (diagonal[1] - diagonal[0]).perp_dot(q2 - diagonal[0])
                    / (diagonal[1] - diagonal[0]).length();
                if inside_margin(q2, &square) < 1.5 || off_diagonal.abs() < 1.5 {
                    continue;
                }
                let q = ray_plane(cam.eye, cam.ray(x, y), DVec3::ZERO, n).expect("hits");
                let t = sample_bilinear(&texture, DVec2::new((q.x + 1.0) / 2.0, (q.y + 1.0) / 2.0));
                let s = if q.y < q.x { specular[0] } else { specular[1] };
                let corrected = t * ambient_diffuse + s;
                let tutorial = t * (ambient_diffuse + s);
                let (want, other) = match set {
                    ShaderSet::Corrected => (corrected, tutorial),
                    ShaderSet::Tutorial | ShaderSet::FixedFunction => (tutorial, corrected),
                };
                let [er, eg, eb] = rgb_u8(want);
                expected.put_pixel(x, y, Rgba([er, eg, eb, 255]));
                let got = rgb(&img, x, y);
                let d = common::channel_diff(got, [er, eg, eb]);
                count += 1;
                worst = worst.max(d);
                if d > 2 {
                    over += 1;
                }
                if common::channel_diff(got, rgb_u8(other)) > 8 {
                    other_set_off += 1;
                }
            }
        }
        println!(
            "{name}: specular at the last vertices {:.4} / {:.4}; {count} px: {over} differ by \
             > 2 LSB from the set's formula (largest {worst} LSB); {other_set_off} px are > 8 \
             LSB from the other set's formula",
            specular[0].x, specular[1].x
        );
        check(
            count > 20_000 && over * 200 <= count,
            &name,
            &img,
            Some(&expected),
            || format!("{over} of {count} px differ from the formula by > 2 LSB (largest {worst})"),
        );
        // The scene tells the two formulas apart on a large part of the plane.
        assert!(other_set_off * 4 >= count, "{name}: formulas not separated");
    }
}
