//! Several lights add up (correction C5).

use crate::scene::lighting::{FlatMethod, ReflectionModel, ShaderSet, ShadingModel};
use glam::DVec3;

use super::common::{check, render_with_camera, renderer, rgb_u8};
use super::support::{
    BACKGROUND, CUBE_LIGHT_TRAVELS, CUBE_ROTATE, cube_world_faces, interior_pixels, render_table,
    v3, worst_error,
};

/// Several lights add up (C5): a directional and a point light on the flat cube; each
/// triangle's colour is the sum over the lights of ambient + diffuse at its last vertex.
#[test]
fn test_corrected_set_sums_several_lights() {
    let mut r = renderer();
    let mat = (DVec3::new(0.4, 0.5, 0.6), DVec3::new(0.8, 0.6, 0.4));
    let point = DVec3::new(-2.5, 1.5, 3.0);
    // (ambient, diffuse) of each light.
    let lights = [
        (DVec3::new(0.1, 0.05, 0.0), DVec3::new(0.6, 0.5, 0.4)),
        (DVec3::new(0.05, 0.1, 0.15), DVec3::new(0.2, 0.4, 0.6)),
    ];
    let l_dir = -DVec3::from(CUBE_LIGHT_TRAVELS).normalize();
    for method in [FlatMethod::Duplicate, FlatMethod::Geometry] {
        let name = format!("two-lights-{method}");
        let toml = format!(
            "[output]\nwidth = 256\nheight = 256\nbackground = {bg}\n\
             [camera]\neye = [0.0, 0.0, 6.0]\nfovy_deg = 40.0\n{render}\
             [[light]]\ntype = \"directional\"\ndirection = {dir}\nambient = {a0}\n\
             diffuse = {d0}\nspecular = [0.0, 0.0, 0.0]\n\
             [[light]]\ntype = \"point\"\nposition = {point}\nambient = {a1}\ndiffuse = {d1}\n\
             specular = [0.0, 0.0, 0.0]\n\
             [[object]]\nprimitive = \"cube\"\nrotate_deg = {rot}\n\
             [object.material]\nambient = {ma}\ndiffuse = {md}\n",
            bg = v3(DVec3::from(BACKGROUND)),
            render = render_table(
                ShadingModel::Flat,
                ReflectionModel::BlinnPhong,
                ShaderSet::Corrected,
                method
            ),
            dir = v3(DVec3::from(CUBE_LIGHT_TRAVELS)),
            a0 = v3(lights[0].0),
            d0 = v3(lights[0].1),
            point = v3(point),
            a1 = v3(lights[1].0),
            d1 = v3(lights[1].1),
            rot = v3(DVec3::from(CUBE_ROTATE)),
            ma = v3(mat.0),
            md = v3(mat.1),
        );
        let (cam, img) = render_with_camera(&mut r, &toml);
        let mut checked = 0;
        for face in cube_world_faces() {
            if !face.faces(cam.eye) {
                continue;
            }
            for tri in [[0, 1, 2], [0, 2, 3]] {
                let last = face.corners[tri[2]];
                let nl = [
                    face.normal.dot(l_dir),
                    face.normal.dot((point - last).normalize()),
                ];
                let c: DVec3 = (0..2)
                    .map(|i| mat.0 * lights[i].0 + mat.1 * lights[i].1 * nl[i].clamp(0.0, 1.0))
                    .sum();
                let want = rgb_u8(c);
                let poly = tri.map(|k| cam.project(face.corners[k]));
                let px = interior_pixels(&img, &poly, 2.0);
                let worst = worst_error(&px, want);
                println!(
                    "{name}: face {} triangle {tri:?}: {} px, N.L = {:.3} / {:.3}, hand value \
                     {want:?}, error {worst} LSB",
                    face.name,
                    px.len(),
                    nl[0],
                    nl[1]
                );
                check(px.len() > 300 && worst <= 1, &name, &img, None, || {
                    format!(
                        "face {} triangle {tri:?}: want {want:?}, error {worst} LSB",
                        face.name
                    )
                });
                checked += 1;
            }
        }
        assert_eq!(checked, 6, "{name}");
    }
}
