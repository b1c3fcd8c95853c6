//! What the rendering tests share: the background, the `[render]` table, the lighting
//! equation in f64 with its TOML, the rotation of the model matrix, and the flat cube.

use crate::scene::Scene;
use crate::scene::lighting::{FlatMethod, ReflectionModel, ShaderSet, ShadingModel};
use glam::{DMat3, DVec2, DVec3};
use image::RgbaImage;

use super::common::{channel_diff, scene};

/// A non-black background of exact 8-bit values (k / 255), so that coverage can be read
/// from the image: 0.2, 0.4, 0.6 are 51, 102, 153.
pub(crate) const BACKGROUND: [f64; 3] = [0.2, 0.4, 0.6];
pub(crate) const BACKGROUND_U8: [u8; 3] = [51, 102, 153];

/// The `[render]` table.
pub(crate) fn render_table(
    shading: ShadingModel,
    reflection: ReflectionModel,
    set: ShaderSet,
    method: FlatMethod,
) -> String {
    format!(
        "[render]\nshading = \"{shading}\"\nreflection = \"{reflection}\"\nshaders = \"{set}\"\n\
         flat_method = \"{method}\"\n"
    )
}

pub(crate) fn v3(v: DVec3) -> String {
    format!("[{:?}, {:?}, {:?}]", v.x, v.y, v.z)
}

/// `R_z R_y R_x` of `rotate_deg`, the rotation part of the documented model matrix
/// `T * Rz * Ry * Rx * S`, written out from the rotation matrices' definitions.
pub(crate) fn rotation(deg: [f64; 3]) -> DMat3 {
    let [x, y, z] = deg.map(f64::to_radians);
    let rx = DMat3::from_cols(
        DVec3::new(1.0, 0.0, 0.0),
        DVec3::new(0.0, x.cos(), x.sin()),
        DVec3::new(0.0, -x.sin(), x.cos()),
    );
    let ry = DMat3::from_cols(
        DVec3::new(y.cos(), 0.0, -y.sin()),
        DVec3::new(0.0, 1.0, 0.0),
        DVec3::new(y.sin(), 0.0, y.cos()),
    );
    let rz = DMat3::from_cols(
        DVec3::new(z.cos(), z.sin(), 0.0),
        DVec3::new(-z.sin(), z.cos(), 0.0),
        DVec3::new(0.0, 0.0, 1.0),
    );
    rz * ry * rx
}

/// `reflect(I, N)` as GLSL defines it: `I - 2 (N . I) N`.
pub(crate) fn reflect(i: DVec3, n: DVec3) -> DVec3 {
    i - 2.0 * n.dot(i) * n
}

/// Material and light of the lighting equation, one colour per term.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Lighting {
    pub(crate) mat_ambient: DVec3,
    pub(crate) mat_diffuse: DVec3,
    pub(crate) mat_specular: DVec3,
    pub(crate) shininess: f64,
    pub(crate) light_ambient: DVec3,
    pub(crate) light_diffuse: DVec3,
    pub(crate) light_specular: DVec3,
}

impl Lighting {
    pub(crate) fn grey(mat: [f64; 3], shininess: f64, light: [f64; 3]) -> Self {
        Lighting {
            mat_ambient: DVec3::splat(mat[0]),
            mat_diffuse: DVec3::splat(mat[1]),
            mat_specular: DVec3::splat(mat[2]),
            shininess,
            light_ambient: DVec3::splat(light[0]),
            light_diffuse: DVec3::splat(light[1]),
            light_specular: DVec3::splat(light[2]),
        }
    }

    pub(crate) fn material_toml(&self) -> String {
        format!(
            "[object.material]\nambient = {}\ndiffuse = {}\nspecular = {}\nshininess = {:?}\n",
            v3(self.mat_ambient),
            v3(self.mat_diffuse),
            v3(self.mat_specular),
            self.shininess
        )
    }

    pub(crate) fn light_intensities_toml(&self) -> String {
        format!(
            "ambient = {}\ndiffuse = {}\nspecular = {}\n",
            v3(self.light_ambient),
            v3(self.light_diffuse),
            v3(self.light_specular)
        )
    }

    /// The specular factor `clamp(N.H, 0, 1)^s` or `clamp(V.R, 0, 1)^s`, zero where
    /// `N . L <= 0`.
    pub(crate) fn specular_term(
        &self,
        reflection: ReflectionModel,
        n: DVec3,
        l: DVec3,
        v: DVec3,
    ) -> f64 {
        if n.dot(l) <= 0.0 {
            return 0.0;
        }
        let x = match reflection {
            ReflectionModel::BlinnPhong => n.dot((l + v).normalize()),
            ReflectionModel::Phong => v.dot(reflect(-l, n)),
        };
        x.clamp(0.0, 1.0).powf(self.shininess)
    }

    /// The tutorial's equation at one point, untextured (both sets agree there):
    /// `C = M_amb I_amb + M_dif I_dif clamp(N.L, 0, 1) + M_spec I_spec spec`, with unit
    /// `n`, `l` (towards the light) and `v` (towards the eye).
    pub(crate) fn colour(
        &self,
        reflection: ReflectionModel,
        n: DVec3,
        l: DVec3,
        v: DVec3,
    ) -> DVec3 {
        self.mat_ambient * self.light_ambient
            + self.mat_diffuse * self.light_diffuse * n.dot(l).clamp(0.0, 1.0)
            + self.mat_specular * self.light_specular * self.specular_term(reflection, n, l, v)
    }
}

/// Continuous image coordinates of the centre of pixel (i, j).
pub(crate) fn centre(i: u32, j: u32) -> DVec2 {
    DVec2::new(f64::from(i) + 0.5, f64::from(j) + 0.5)
}

/// The documented faces of `primitive = "cube"`: (outward normal n, u, v); corner (s, t)
/// of the face is at `n + u (2s - 1) + v (2t - 1)`, corners in the order (0,0), (1,0),
/// (1,1), (0,1), triangles (0, 1, 2) and (0, 2, 3).
const CUBE_FACES: [[DVec3; 3]; 6] = [
    [DVec3::X, DVec3::NEG_Z, DVec3::Y],
    [DVec3::NEG_X, DVec3::Z, DVec3::Y],
    [DVec3::Y, DVec3::X, DVec3::NEG_Z],
    [DVec3::NEG_Y, DVec3::X, DVec3::Z],
    [DVec3::Z, DVec3::X, DVec3::Y],
    [DVec3::NEG_Z, DVec3::NEG_X, DVec3::Y],
];
const CUBE_CORNERS: [[f64; 2]; 4] = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
pub(crate) const CUBE_ROTATE: [f64; 3] = [30.0, -40.0, 0.0];
/// The direction the light travels; the direction to it is the opposite, normalized.
pub(crate) const CUBE_LIGHT_TRAVELS: [f64; 3] = [1.0, -0.8, -0.5];

pub(crate) fn cube_lighting(specular: f64, shininess: f64) -> Lighting {
    Lighting {
        mat_ambient: DVec3::new(0.4, 0.5, 0.6),
        mat_diffuse: DVec3::new(0.8, 0.6, 0.4),
        mat_specular: DVec3::splat(specular),
        shininess,
        light_ambient: DVec3::splat(0.2),
        light_diffuse: DVec3::new(1.0, 0.9, 0.8),
        light_specular: DVec3::splat(1.0),
    }
}

pub(crate) fn cube_toml(lighting: &Lighting, set: ShaderSet, method: FlatMethod) -> String {
    format!(
        "[output]\nwidth = 256\nheight = 256\nbackground = {bg}\n\
         [camera]\neye = [0.0, 0.0, 6.0]\nfovy_deg = 40.0\n{render}\
         [[light]]\ntype = \"directional\"\ndirection = {dir}\n{intensities}\
         [[object]]\nprimitive = \"cube\"\nrotate_deg = {rot}\n{material}",
        bg = v3(DVec3::from(BACKGROUND)),
        render = render_table(ShadingModel::Flat, ReflectionModel::BlinnPhong, set, method),
        dir = v3(DVec3::from(CUBE_LIGHT_TRAVELS)),
        intensities = lighting.light_intensities_toml(),
        rot = v3(DVec3::from(CUBE_ROTATE)),
        material = lighting.material_toml(),
    )
}

/// Signed distance in pixels from `q` to the inside of the convex polygon `poly` (positive
/// inside), whatever its orientation.
pub(crate) fn inside_margin(q: DVec2, poly: &[DVec2]) -> f64 {
    let area: f64 = (0..poly.len())
        .map(|k| poly[k].perp_dot(poly[(k + 1) % poly.len()]))
        .sum();
    let sign = area.signum();
    (0..poly.len())
        .map(|k| {
            let (a, b) = (poly[k], poly[(k + 1) % poly.len()]);
            sign * (b - a).perp_dot(q - a) / (b - a).length()
        })
        .fold(f64::INFINITY, f64::min)
}

/// A face of the rotated cube in world space.
pub(crate) struct WorldFace {
    pub(crate) name: String,
    pub(crate) normal: DVec3,
    pub(crate) corners: [DVec3; 4],
}

impl WorldFace {
    /// Whether the face's front is towards `eye` (seen from its centre).
    pub(crate) fn faces(&self, eye: DVec3) -> bool {
        let centre = self.corners.iter().sum::<DVec3>() / 4.0;
        (eye - centre).dot(self.normal) > 0.0
    }
}

pub(crate) fn cube_world_faces() -> Vec<WorldFace> {
    let rot = rotation(CUBE_ROTATE);
    CUBE_FACES
        .iter()
        .map(|[n, u, v]| WorldFace {
            name: format!("{n}"),
            normal: rot * *n,
            corners: CUBE_CORNERS
                .map(|[s, t]| rot * (*n + *u * (2.0 * s - 1.0) + *v * (2.0 * t - 1.0))),
        })
        .collect()
}

/// The colours of the interior pixels of `poly` (at least `margin` px inside every edge).
pub(crate) fn interior_pixels(
    img: &RgbaImage,
    poly: &[DVec2],
    margin: f64,
) -> Vec<(u32, u32, [u8; 3])> {
    let mut out = Vec::new();
    for (x, y, p) in img.enumerate_pixels() {
        if inside_margin(centre(x, y), poly) >= margin {
            out.push((x, y, [p[0], p[1], p[2]]));
        }
    }
    out
}

/// The largest channel difference of `pixels` (from [`interior_pixels`]) from `want`; 255
/// when there are none.
pub(crate) fn worst_error(pixels: &[(u32, u32, [u8; 3])], want: [u8; 3]) -> u8 {
    pixels
        .iter()
        .map(|p| channel_diff(p.2, want))
        .max()
        .unwrap_or(255)
}

/// Ambient light only (ambient 1, material ambient 1, no diffuse, no specular), so that
/// the image is the texture itself.
pub(crate) const AMBIENT_ONLY: &str = "[[light]]\ntype = \"point\"\nposition = [0.0, 0.0, 5.0]\n\
    ambient = [1.0, 1.0, 1.0]\ndiffuse = [0.0, 0.0, 0.0]\nspecular = [0.0, 0.0, 0.0]\n";

/// The tests' scene helper parses what they write (guards the helpers themselves).
#[test]
fn test_helpers_build_the_scenes_they_describe() {
    let s: Scene = scene(&cube_toml(
        &cube_lighting(0.0, 16.0),
        ShaderSet::Corrected,
        FlatMethod::Geometry,
    ));
    assert_eq!(s.render.flat_method, FlatMethod::Geometry);
    assert_eq!(s.objects[0].rotate_deg, [30.0, -40.0, 0.0]);
    // The rotation written out here is the model matrix's.
    let m = s.objects[0].model_matrix_f64();
    let rot = rotation(CUBE_ROTATE);
    for v in [DVec3::X, DVec3::Y, DVec3::Z] {
        assert!((m.transform_vector3(v) - rot * v).length() < 1e-6);
    }
}
