//! Phong shading against Gouraud shading: a highlight in the middle of a triangle.

use crate::scene::lighting::{FlatMethod, ReflectionModel, ShaderSet, ShadingModel};
use glam::DVec3;

use super::common::{self, check, ray_plane, render_with_camera, renderer, rgb, rgb_u8, to_u8};
use super::support::{BACKGROUND, Lighting, render_table, v3};

/// The tutorial's claim: a highlight in the middle of a large triangle, far from its
/// vertices, appears under Phong shading and is missed by Gouraud shading.
#[test]
fn test_phong_shading_keeps_a_mid_triangle_highlight_that_gouraud_misses() {
    let mut r = renderer();
    // Plane [-1, 1]^2 (segments = 1) scaled to [-2, 2]^2 in XZ, normal +Y. Its triangles
    // are (documented vertex order) a(-2, 2) b(2, 2) c(2, -2) and a c d(-2, -2) in (x, z).
    let tri = [
        DVec3::new(-2.0, 0.0, 2.0),
        DVec3::new(2.0, 0.0, 2.0),
        DVec3::new(2.0, 0.0, -2.0),
    ];
    let highlight = (tri[0] + tri[1] + tri[2]) / 3.0; // the centroid, (2/3, 0, 2/3)
    let eye = DVec3::new(0.0, 3.5, 4.5);
    // Mirror the view direction about the normal: the light then sits on the reflected
    // ray, so N = H (and R = V) exactly at the centroid.
    let v = (eye - highlight).normalize();
    let light = highlight + 1.5 * DVec3::new(-v.x, v.y, -v.z);
    let lighting = Lighting::grey([1.0, 0.2, 0.7], 64.0, [0.1, 1.0, 1.0]);
    let n = DVec3::Y;
    let colour = |reflection: ReflectionModel, p: DVec3| {
        lighting.colour(
            reflection,
            n,
            (light - p).normalize(),
            (eye - p).normalize(),
        )
    };
    for reflection in [ReflectionModel::BlinnPhong, ReflectionModel::Phong] {
        for set in [ShaderSet::Corrected, ShaderSet::Tutorial] {
            let mut values = Vec::new();
            for shading in [ShadingModel::Phong, ShadingModel::Gouraud] {
                let name = format!("mid-triangle-highlight-{set}-{shading}-{reflection}");
                let toml = format!(
                    "[output]\nwidth = 256\nheight = 256\nbackground = {bg}\n\
                     [camera]\neye = {eye}\nfovy_deg = 50.0\n{render}\
                     [[light]]\ntype = \"point\"\nposition = {light}\n{intensities}\
                     [[object]]\nprimitive = \"plane\"\nsegments = 1\nscale = [2.0, 1.0, 2.0]\n\
                     {material}",
                    bg = v3(DVec3::from(BACKGROUND)),
                    eye = v3(eye),
                    render = render_table(shading, reflection, set, FlatMethod::Duplicate),
                    light = v3(light),
                    intensities = lighting.light_intensities_toml(),
                    material = lighting.material_toml(),
                );
                let (cam, img) = render_with_camera(&mut r, &toml);
                let (x, y) = cam.pixel_of(highlight);
                // The surface point seen through that pixel's centre, and its barycentric
                // coordinates in the triangle (perspective-correct interpolation is linear
                // in world space).
                let q = ray_plane(eye, cam.ray(x, y), DVec3::ZERO, n).expect("hits the plane");
                let area = |a: DVec3, b: DVec3, c: DVec3| (b - a).cross(c - a).y;
                let total = area(tri[0], tri[1], tri[2]);
                let w = [
                    area(q, tri[1], tri[2]) / total,
                    area(tri[0], q, tri[2]) / total,
                    area(tri[0], tri[1], q) / total,
                ];
                let lerp = |f: &dyn Fn(DVec3) -> DVec3| -> DVec3 {
                    (0..3).map(|i| f(tri[i]) * w[i]).sum()
                };
                let want = match (shading, set) {
                    // Per-fragment lighting of the exact plane (C1).
                    (ShadingModel::Phong, ShaderSet::Corrected) => colour(reflection, q),
                    // The tutorial's Phong shading: L and V normalized per vertex,
                    // interpolated, normalized again.
                    (ShadingModel::Phong, ShaderSet::Tutorial) => lighting.colour(
                        reflection,
                        n,
                        lerp(&|p| (light - p).normalize()).normalize(),
                        lerp(&|p| (eye - p).normalize()).normalize(),
                    ),
                    // Gouraud: the vertex colours, interpolated.
                    _ => lerp(&|p| colour(reflection, p)),
                };
                let got = rgb(&img, x, y);
                println!(
                    "{name}: pixel ({x}, {y}) = {got:?}, hand value {:?} ({:.2} LSB)",
                    rgb_u8(want),
                    want.x * 255.0
                );
                check(
                    common::channel_diff(got, rgb_u8(want)) <= 2,
                    &name,
                    &img,
                    None,
                    || format!("pixel ({x}, {y}) is {got:?}, hand value {:?}", rgb_u8(want)),
                );
                values.push(i32::from(got[0]));
            }
            let drop = values[0] - values[1];
            let peak = i32::from(to_u8(colour(reflection, highlight).x));
            println!(
                "mid-triangle highlight ({set}, {reflection}): Phong shading {} vs Gouraud {}: {drop} LSB \
                 darker; the equation with specular factor 1 gives {peak}",
                values[0], values[1]
            );
            if set == ShaderSet::Corrected {
                // Near-max specular: within 2 LSB of the equation with a specular factor 1.
                assert!(
                    values[0] >= peak - 2,
                    "Phong shading lost the highlight: {values:?}, peak {peak}"
                );
                assert!(drop > 100, "Gouraud is only {drop} LSB darker: {values:?}");
            } else {
                // The tutorial's own Phong shading (L and V normalized per vertex and
                // interpolated) misses most of this highlight with the light this close
                // (the reason for correction C1); the value above matched the evaluation
                // of its method. Measured: 131 (Blinn-Phong) and 78 (Phong) against 238.
                assert!(
                    values[0] < peak - 50,
                    "the tutorial set unexpectedly keeps the highlight: {values:?}, peak {peak}"
                );
            }
        }
    }
}
