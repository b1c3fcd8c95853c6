//! Flat shading: each cube face lit by the equation, once per triangle at its last vertex,
//! and the same image by both flat methods.

use std::collections::HashSet;

use crate::scene::lighting::{FlatMethod, ReflectionModel, ShaderSet, ShadingModel};
use glam::DVec3;
use image::RgbaImage;

use super::common::{
    self, check, count_over, coverage, render_with, render_with_camera, renderer, rgb_u8,
};
use super::support::{
    BACKGROUND, BACKGROUND_U8, CUBE_LIGHT_TRAVELS, cube_lighting, cube_toml, cube_world_faces,
    interior_pixels, render_table, v3, worst_error,
};

/// Flat-shaded cube under a directional light, specular 0: every visible face is one
/// colour, equal within 1 LSB to C = K_amb M_amb + K_dif M_dif max(N.L, 0) with the
/// world-space face normal, in both sets and by both flat methods.
#[test]
fn test_flat_cube_faces_match_the_lighting_equation() {
    let mut r = renderer();
    let lighting = cube_lighting(0.0, 16.0);
    let l = -DVec3::from(CUBE_LIGHT_TRAVELS).normalize();
    for set in [ShaderSet::Corrected, ShaderSet::Tutorial] {
        for method in [FlatMethod::Duplicate, FlatMethod::Geometry] {
            let name = format!("flat-cube-{set}-{method}");
            let (cam, img) = render_with_camera(&mut r, &cube_toml(&lighting, set, method));
            let mut visible = 0;
            let mut unlit = 0;
            for face in cube_world_faces() {
                if !face.faces(cam.eye) {
                    continue;
                }
                visible += 1;
                if face.normal.dot(l) <= 0.0 {
                    unlit += 1;
                }
                // V does not matter: the specular reflectance is 0.
                let c = lighting.colour(ReflectionModel::BlinnPhong, face.normal, l, DVec3::Z);
                let want = rgb_u8(c);
                let poly = face.corners.map(|p| cam.project(p));
                let px = interior_pixels(&img, &poly, 2.0);
                let distinct: HashSet<[u8; 3]> = px.iter().map(|p| p.2).collect();
                let worst = worst_error(&px, want);
                println!(
                    "{name}: face {} N.L = {:.4}: {} interior px, {} distinct colour(s) {:?}, \
                     hand value {want:?} ({:.2}, {:.2}, {:.2} x 255), error {worst} LSB",
                    face.name,
                    face.normal.dot(l),
                    px.len(),
                    distinct.len(),
                    distinct.iter().next(),
                    c.x * 255.0,
                    c.y * 255.0,
                    c.z * 255.0,
                );
                check(px.len() > 1000, &name, &img, None, || {
                    format!("face {} has only {} interior pixels", face.name, px.len())
                });
                check(distinct.len() == 1, &name, &img, None, || {
                    format!(
                        "face {} is not uniform: {} colours {:?}",
                        face.name,
                        distinct.len(),
                        distinct
                    )
                });
                check(worst <= 1, &name, &img, None, || {
                    format!(
                        "face {} colour {:?} differs from the hand value {want:?} by {worst} LSB",
                        face.name, px[0].2
                    )
                });
            }
            assert_eq!(visible, 3, "{name}: the rotation should show three faces");
            assert_eq!(
                unlit, 1,
                "{name}: one visible face should face away from the light"
            );
        }
    }
}

/// Flat shading lights each triangle once, at its provoking (last) vertex: with a
/// specular term, the two triangles of a cube face differ (V differs between their last
/// vertices), and each is uniform and equal to the equation at its last vertex.
#[test]
fn test_flat_cube_lights_each_triangle_at_its_last_vertex() {
    let mut r = renderer();
    let lighting = cube_lighting(0.6, 4.0);
    let l = -DVec3::from(CUBE_LIGHT_TRAVELS).normalize();
    for set in [ShaderSet::Corrected, ShaderSet::Tutorial] {
        for method in [FlatMethod::Duplicate, FlatMethod::Geometry] {
            let name = format!("flat-cube-provoking-{set}-{method}");
            let (cam, img) = render_with_camera(&mut r, &cube_toml(&lighting, set, method));
            let mut differing_faces = 0;
            for face in cube_world_faces() {
                if !face.faces(cam.eye) || face.normal.dot(l) <= 0.0 {
                    continue;
                }
                let mut values = Vec::new();
                for tri in [[0, 1, 2], [0, 2, 3]] {
                    let last = face.corners[tri[2]];
                    let v = (cam.eye - last).normalize();
                    let c = lighting.colour(ReflectionModel::BlinnPhong, face.normal, l, v);
                    let want = rgb_u8(c);
                    let poly = tri.map(|k| cam.project(face.corners[k]));
                    let px = interior_pixels(&img, &poly, 2.0);
                    let distinct: HashSet<[u8; 3]> = px.iter().map(|p| p.2).collect();
                    let worst = worst_error(&px, want);
                    println!(
                        "{name}: face {} triangle {tri:?}: {} px, colours {distinct:?}, hand \
                         value at the last vertex {want:?}, error {worst} LSB",
                        face.name,
                        px.len()
                    );
                    check(
                        px.len() > 300 && distinct.len() == 1 && worst <= 1,
                        &name,
                        &img,
                        None,
                        || {
                            format!(
                                "face {} triangle {tri:?}: {} px, colours {distinct:?}, want \
                                 {want:?} (error {worst} LSB)",
                                face.name,
                                px.len()
                            )
                        },
                    );
                    values.push(want);
                }
                if common::channel_diff(values[0], values[1]) > 2 {
                    differing_faces += 1;
                }
            }
            // The scene is chosen so that the two triangles' colours differ visibly on at
            // least one face; otherwise this test would not tell the vertices apart.
            assert!(
                differing_faces >= 1,
                "{name}: scene does not separate the vertices"
            );
        }
    }
}

/// The two flat methods (duplicated vertices with CPU face normals, or a geometry shader)
/// give the same image: same coverage, and within 1 LSB on all but a tiny fraction.
///
/// Measured on llvmpipe (Mesa 22.3.6, LLVM 15, 256x256): the images are identical (0
/// pixels differ at all; 27915 covered pixels on the bunny, 36936 on the sphere, both
/// sets), and the coverage is identical. The test allows 0.1% of the covered pixels to
/// differ by more than 1 LSB, for drivers that round the GPU's cross product differently.
#[test]
fn test_flat_methods_give_the_same_image() {
    let mut r = renderer();
    let shapes = [
        (
            "bunny",
            "primitive = \"bunny\"\nrotate_deg = [0.0, 30.0, 0.0]\n",
        ),
        (
            "sphere",
            "primitive = \"sphere\"\nsegments = 48\nrings = 24\n",
        ),
    ];
    for (shape, object) in shapes {
        for set in [ShaderSet::Corrected, ShaderSet::Tutorial] {
            let images: Vec<RgbaImage> = [FlatMethod::Duplicate, FlatMethod::Geometry]
                .into_iter()
                .map(|method| {
                    let toml = format!(
                        "[output]\nwidth = 256\nheight = 256\nbackground = {bg}\n\
                         [camera]\neye = [0.0, 0.3, 3.0]\n{render}\
                         [[light]]\ntype = \"point\"\nposition = [2.0, 2.0, 2.0]\n\
                         [[object]]\n{object}[object.material]\ndiffuse = [0.7, 0.6, 0.5]\n\
                         specular = [0.5, 0.5, 0.5]\nshininess = 32.0\n",
                        bg = v3(DVec3::from(BACKGROUND)),
                        render = render_table(
                            ShadingModel::Flat,
                            ReflectionModel::BlinnPhong,
                            set,
                            method
                        ),
                    );
                    render_with(&mut r, &toml)
                })
                .collect();
            let name = format!("flat-methods-{shape}-{set}");
            let (a, b) = (&images[0], &images[1]);
            let cov_a = coverage(a, BACKGROUND_U8);
            let cov_b = coverage(b, BACKGROUND_U8);
            let cov_diff = cov_a.iter().zip(&cov_b).filter(|(p, q)| p != q).count();
            let covered = cov_a.iter().filter(|&&c| c).count();
            let over1 = count_over(a, b, 1);
            let max = common::max_abs_diff(a, b);
            println!(
                "{name}: {covered} px covered, coverage differs on {cov_diff} px; {over1} px \
                 differ by > 1 LSB, largest difference {max} LSB"
            );
            check(covered > 10_000, &name, b, Some(a), || {
                format!("only {covered} pixels covered")
            });
            check(cov_diff == 0, &name, b, Some(a), || {
                format!("coverage differs on {cov_diff} pixels")
            });
            // 0.1% of the covered pixels may differ by more than 1 LSB (f32 rounding of
            // the face normal on the CPU vs in the geometry shader).
            check(over1 * 1000 <= covered, &name, b, Some(a), || {
                format!("{over1} pixels differ by more than 1 LSB (largest {max})")
            });
        }
    }
}
