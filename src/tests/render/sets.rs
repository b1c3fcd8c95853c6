//! The tutorial set against the corrected set: where they agree, and where (a near point
//! light on a coarse mesh) they differ as each evaluates the equation.

use crate::scene::lighting::{FlatMethod, ReflectionModel, ShaderSet, ShadingModel};
use glam::DVec3;
use image::{Rgba, RgbaImage};

use super::common::{
    self, Camera, check, count_over, coverage, render_with, render_with_camera, renderer, rgb,
    rgb_u8, to_u8,
};
use super::support::{BACKGROUND, BACKGROUND_U8, Lighting, render_table, v3};

/// Untextured, a directional light and no specular term: nothing the corrections change
/// is exercised, so both sets draw the same image within 1 LSB in all three shading
/// models. Measured on llvmpipe: flat identical; Gouraud and Phong largest difference
/// 1 LSB; no pixel differs by more than 1 LSB (29694 covered pixels).
#[test]
fn test_sets_agree_without_specular_under_a_directional_light() {
    let mut r = renderer();
    for shading in [
        ShadingModel::Flat,
        ShadingModel::Gouraud,
        ShadingModel::Phong,
    ] {
        let images: Vec<RgbaImage> = [ShaderSet::Tutorial, ShaderSet::Corrected]
            .into_iter()
            .map(|set| {
                let toml = format!(
                    "[output]\nwidth = 256\nheight = 256\nbackground = {bg}\n{render}\
                     [[light]]\ntype = \"directional\"\ndirection = [-0.5, -0.7, -1.0]\n\
                     ambient = [0.15, 0.15, 0.15]\n\
                     [[object]]\nprimitive = \"bunny\"\nrotate_deg = [0.0, 20.0, 0.0]\n\
                     [object.material]\ndiffuse = [0.8, 0.7, 0.6]\nspecular = [0.0, 0.0, 0.0]\n",
                    bg = v3(DVec3::from(BACKGROUND)),
                    render = render_table(
                        shading,
                        ReflectionModel::BlinnPhong,
                        set,
                        FlatMethod::Duplicate
                    ),
                );
                render_with(&mut r, &toml)
            })
            .collect();
        let name = format!("sets-agree-{shading}");
        let over = count_over(&images[1], &images[0], 1);
        let max = common::max_abs_diff(&images[1], &images[0]);
        let covered = coverage(&images[0], BACKGROUND_U8)
            .iter()
            .filter(|&&c| c)
            .count();
        println!("{name}: {covered} px covered; {over} px differ by > 1 LSB, largest {max} LSB");
        assert!(covered > 10_000, "{name}: only {covered} px covered");
        common::assert_images_close(&name, &images[1], &images[0], 1, 0);
    }
}

/// A triangle of the test's own copy of a mesh, world space.
#[derive(Clone, Copy)]
struct Tri {
    p: [DVec3; 3],
    n: [DVec3; 3],
}

/// `primitive = "sphere"` built here from its documented definition: vertex (i, j) at
/// theta = pi i / rings, phi = 2 pi j / segments, position = normal =
/// (sin theta cos phi, cos theta, -sin theta sin phi); quads (a, b, c, d) =
/// ((i, j), (i+1, j), (i+1, j+1), (i, j+1)) give (a, b, c) except in the last row and
/// (a, c, d) except in the first.
fn sphere_triangles(segments: u32, rings: u32) -> Vec<Tri> {
    let vertex = |i: u32, j: u32| {
        let theta = std::f64::consts::PI * f64::from(i) / f64::from(rings);
        let phi = std::f64::consts::TAU * f64::from(j) / f64::from(segments);
        DVec3::new(
            theta.sin() * phi.cos(),
            theta.cos(),
            -theta.sin() * phi.sin(),
        )
    };
    let mut out = Vec::new();
    for i in 0..rings {
        for j in 0..segments {
            let (a, b, c, d) = (
                vertex(i, j),
                vertex(i + 1, j),
                vertex(i + 1, j + 1),
                vertex(i, j + 1),
            );
            if i + 1 != rings {
                out.push(Tri {
                    p: [a, b, c],
                    n: [a, b, c],
                });
            }
            if i != 0 {
                out.push(Tri {
                    p: [a, c, d],
                    n: [a, c, d],
                });
            }
        }
    }
    out
}

/// The nearest triangle the ray meets, with the hit's barycentric coordinates (world
/// space, which is what perspective-correct interpolation gives).
fn ray_mesh(eye: DVec3, dir: DVec3, tris: &[Tri]) -> Option<(usize, [f64; 3])> {
    let mut best: Option<(f64, usize, [f64; 3])> = None;
    for (k, t) in tris.iter().enumerate() {
        // Moller-Trumbore.
        let (e1, e2) = (t.p[1] - t.p[0], t.p[2] - t.p[0]);
        let pv = dir.cross(e2);
        let det = e1.dot(pv);
        if det.abs() < 1e-15 {
            continue;
        }
        let tv = eye - t.p[0];
        let u = tv.dot(pv) / det;
        let qv = tv.cross(e1);
        let v = dir.dot(qv) / det;
        let dist = e2.dot(qv) / det;
        if u < 0.0 || v < 0.0 || u + v > 1.0 || dist <= 0.0 {
            continue;
        }
        if best.is_none_or(|b| dist < b.0) {
            best = Some((dist, k, [1.0 - u - v, u, v]));
        }
    }
    best.map(|(_, k, b)| (k, b))
}

/// A CPU image of a mesh under one point light with Phong shading, as the corrected set
/// computes it (N interpolated, L and V from the interpolated position per pixel) or as
/// the tutorial's shaders do (N, L and V normalized per vertex, interpolated, normalized
/// again). `None` where the pixel is not strictly inside the mesh's image (it or one of
/// its neighbours misses the mesh).
fn reference_phong(
    cam: &Camera,
    tris: &[Tri],
    light: DVec3,
    lighting: &Lighting,
    reflection: ReflectionModel,
    tutorial: bool,
) -> Vec<Option<DVec3>> {
    let (w, h) = (cam.width as u32, cam.height as u32);
    let hits: Vec<Option<(usize, [f64; 3])>> = (0..h)
        .flat_map(|y| (0..w).map(move |x| (x, y)))
        .map(|(x, y)| ray_mesh(cam.eye, cam.ray(x, y), tris))
        .collect();
    let mut out = vec![None; (w * h) as usize];
    for y in 1..h - 1 {
        for x in 1..w - 1 {
            let all_hit = (-1i32..=1).all(|dy| {
                (-1i32..=1).all(|dx| {
                    hits[((y as i32 + dy) as u32 * w + (x as i32 + dx) as u32) as usize].is_some()
                })
            });
            let Some((k, b)) = hits[(y * w + x) as usize] else {
                continue;
            };
            if !all_hit {
                continue;
            }
            let t = &tris[k];
            let lerp = |f: &dyn Fn(usize) -> DVec3| f(0) * b[0] + f(1) * b[1] + f(2) * b[2];
            let (n, l, v) = if tutorial {
                (
                    lerp(&|i| t.n[i].normalize()).normalize(),
                    lerp(&|i| (light - t.p[i]).normalize()).normalize(),
                    lerp(&|i| (cam.eye - t.p[i]).normalize()).normalize(),
                )
            } else {
                let p = lerp(&|i| t.p[i]);
                (
                    lerp(&|i| t.n[i].normalize()).normalize(),
                    (light - p).normalize(),
                    (cam.eye - p).normalize(),
                )
            };
            out[(y * w + x) as usize] = Some(lighting.colour(reflection, n, l, v));
        }
    }
    out
}

fn reference_image(w: u32, h: u32, reference: &[Option<DVec3>]) -> RgbaImage {
    RgbaImage::from_fn(w, h, |x, y| match reference[(y * w + x) as usize] {
        Some(c) => {
            let [r, g, b] = rgb_u8(c);
            Rgba([r, g, b, 255])
        }
        None => Rgba([255, 0, 255, 255]),
    })
}

/// A light close to a coarse sphere (8x4), Phong shading: the tutorial interpolates L and
/// V normalized per vertex, the corrected set computes them per fragment (C1), so the
/// images differ substantially. Each image matches its own CPU evaluation, and where the
/// two evaluations differ the images differ the same way.
#[test]
fn test_sets_differ_for_a_near_point_light_on_a_coarse_mesh() {
    let mut r = renderer();
    let light = DVec3::new(0.35, 0.55, 1.05);
    let lighting = Lighting::grey([1.0, 0.6, 0.5], 32.0, [0.1, 1.0, 1.0]);
    let tris = sphere_triangles(8, 4);
    let reflection = ReflectionModel::BlinnPhong;
    let mut renders = Vec::new();
    let mut references = Vec::new();
    for set in [ShaderSet::Corrected, ShaderSet::Tutorial] {
        let name = format!("near-light-{set}");
        let toml = format!(
            "[output]\nwidth = 256\nheight = 256\nbackground = {bg}\n\
             [camera]\neye = [0.0, 0.4, 3.2]\n{render}\
             [[light]]\ntype = \"point\"\nposition = {light}\n{intensities}\
             [[object]]\nprimitive = \"sphere\"\nsegments = 8\nrings = 4\n{material}",
            bg = v3(DVec3::from(BACKGROUND)),
            render = render_table(ShadingModel::Phong, reflection, set, FlatMethod::Duplicate),
            light = v3(light),
            intensities = lighting.light_intensities_toml(),
            material = lighting.material_toml(),
        );
        let (cam, img) = render_with_camera(&mut r, &toml);
        let reference = reference_phong(
            &cam,
            &tris,
            light,
            &lighting,
            reflection,
            set == ShaderSet::Tutorial,
        );
        let (w, h) = img.dimensions();
        let ref_img = reference_image(w, h, &reference);
        // Each image against its own CPU evaluation, inside the mesh's image.
        let mut n = 0usize;
        let mut over2 = 0usize;
        let mut worst = 0u8;
        for (k, c) in reference.iter().enumerate() {
            if let Some(c) = c {
                let (x, y) = (k as u32 % w, k as u32 / w);
                let d = common::channel_diff(rgb(&img, x, y), rgb_u8(*c));
                n += 1;
                worst = worst.max(d);
                if d > 2 {
                    over2 += 1;
                }
            }
        }
        println!(
            "{name}: against the CPU evaluation of its own method: {n} interior px, {over2} \
             differ by > 2 LSB, largest {worst} LSB"
        );
        check(
            n > 10_000 && over2 * 200 <= n,
            &name,
            &img,
            Some(&ref_img),
            || {
                format!(
                    "{over2} of {n} pixels differ from the CPU evaluation by > 2 LSB (largest {worst})"
                )
            },
        );
        renders.push(img);
        references.push(reference);
    }
    let (w, _) = renders[0].dimensions();
    let mut region = 0usize;
    let mut agree = 0usize;
    let mut largest = 0i32;
    for (k, (a, b)) in references[0].iter().zip(&references[1]).enumerate() {
        let (Some(a), Some(b)) = (a, b) else { continue };
        let expect = i32::from(to_u8(a.x)) - i32::from(to_u8(b.x));
        if expect.abs() <= 8 {
            continue;
        }
        region += 1;
        let (x, y) = (k as u32 % w, k as u32 / w);
        let got = i32::from(rgb(&renders[0], x, y)[0]) - i32::from(rgb(&renders[1], x, y)[0]);
        largest = largest.max(got.abs());
        if got.signum() == expect.signum() && (got - expect).abs() <= 4 {
            agree += 1;
        }
    }
    println!(
        "near light: the CPU evaluations differ by > 8 LSB on {region} px; the renders differ \
         the same way (sign, within 4 LSB) on {agree} of them; largest render difference \
         {largest} LSB; {} px differ by > 8 LSB in the renders",
        count_over(&renders[0], &renders[1], 8)
    );
    let name = "near-light-corrected-vs-tutorial";
    check(region >= 500, name, &renders[0], Some(&renders[1]), || {
        format!("the scene separates the sets on only {region} px")
    });
    check(
        agree * 100 >= region * 99,
        name,
        &renders[0],
        Some(&renders[1]),
        || format!("only {agree} of {region} px differ in the expected direction"),
    );
}
