//! The object tables: each `[[object]]` ([`Object`], what it draws as its [`Shape`], and
//! its model matrix) and the `[object.material]` and `[object.material.back]` tables
//! ([`Material`], [`BackMaterial`]) as written, before the model file's materials apply.

use std::path::PathBuf;

use glam::{DMat4, DVec3, Mat4};
use serde::Deserialize;

use super::dvec;

/// One `[[object]]`: a shape, its transform and its material.
#[derive(Clone, Debug, PartialEq)]
pub struct Object {
    /// What to draw (`mesh` or `primitive` with its parameters).
    pub shape: Shape,
    /// Translation (`translate`), world space.
    pub translate: [f64; 3],
    /// Rotation about X, Y and Z in degrees (`rotate_deg`), applied X first, then Y, then Z.
    pub rotate_deg: [f32; 3],
    /// Scale (`scale`); any finite value, zero included, is accepted here.
    pub scale: [f32; 3],
    /// The material (`[object.material]`): its values override the model file's (MTL,
    /// glTF).
    pub material: Material,
    /// Values used where neither `material` nor the model file gives one, before the
    /// built-in defaults: what `--mesh` without a scene file gives a model, the bundled
    /// bunny's look, so that a file's own colours show. Not a scene key.
    pub fallback_material: Option<Material>,
}

impl Default for Object {
    /// The bundled bunny with the identity transform and an empty material.
    fn default() -> Self {
        Object::with_shape(Shape::Bunny)
    }
}

impl Object {
    /// `shape` with the identity transform and an empty material.
    pub fn with_shape(shape: Shape) -> Self {
        Object {
            shape,
            translate: [0.0; 3],
            rotate_deg: [0.0; 3],
            scale: [1.0; 3],
            material: Material::default(),
            fallback_material: None,
        }
    }

    /// The model matrix `T * Rz * Ry * Rx * S`.
    pub fn model_matrix(&self) -> Mat4 {
        let [rx, ry, rz] = self.rotate_deg.map(f32::to_radians);
        Mat4::from_translation(DVec3::from(self.translate).as_vec3())
            * Mat4::from_rotation_z(rz)
            * Mat4::from_rotation_y(ry)
            * Mat4::from_rotation_x(rx)
            * Mat4::from_scale(self.scale.into())
    }

    /// [`Object::model_matrix`] in double precision.
    pub fn model_matrix_f64(&self) -> DMat4 {
        let [rx, ry, rz] = self.rotate_deg.map(|d| f64::from(d).to_radians());
        DMat4::from_translation(self.translate.into())
            * DMat4::from_rotation_z(rz)
            * DMat4::from_rotation_y(ry)
            * DMat4::from_rotation_x(rx)
            * DMat4::from_scale(dvec(self.scale))
    }
}

/// What an object draws.
#[derive(Clone, Debug, PartialEq)]
pub enum Shape {
    /// An OBJ file (`mesh`), already resolved against the scene file's directory.
    Mesh(PathBuf),
    /// `primitive = "sphere"`: a UV sphere of radius 1.
    Sphere {
        /// Divisions around the axis, `3..=4096`.
        segments: u32,
        /// Divisions from pole to pole, `2..=4096`.
        rings: u32,
    },
    /// `primitive = "cube"`.
    Cube,
    /// `primitive = "plane"`.
    Plane {
        /// Divisions along each side, `1..=4096`.
        segments: u32,
    },
    /// `primitive = "torus"`.
    Torus {
        /// Distance from the centre to the tube's centre, `> minor_radius`.
        major_radius: f32,
        /// Radius of the tube, `> 0`.
        minor_radius: f32,
        /// Divisions around the main ring, `3..=4096`.
        segments: u32,
        /// Divisions around the tube, `3..=4096`.
        rings: u32,
    },
    /// `primitive = "bunny"`: the Stanford bunny embedded in the binary.
    Bunny,
}

impl Shape {
    /// A short description for messages: the mesh path or the primitive's name.
    pub fn describe(&self) -> String {
        match self {
            Shape::Mesh(p) => p.display().to_string(),
            Shape::Sphere { .. } => "sphere".into(),
            Shape::Cube => "cube".into(),
            Shape::Plane { .. } => "plane".into(),
            Shape::Torus { .. } => "torus".into(),
            Shape::Bunny => "bunny".into(),
        }
    }
}

/// The `[object.material]` table as written: every reflectance is optional, so that the
/// values of the mesh's MTL file apply where the scene sets none (`Material::resolve`).
#[derive(Clone, Debug, Default, PartialEq, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Material {
    /// Ambient reflectance (`u_matAmbientReflectance`).
    pub ambient: Option<[f32; 3]>,
    /// Diffuse reflectance (`u_matDiffuseReflectance`).
    pub diffuse: Option<[f32; 3]>,
    /// Specular reflectance (`u_matSpecularReflectance`).
    pub specular: Option<[f32; 3]>,
    /// Specular exponent (`u_matShininess`), `>= 0`.
    pub shininess: Option<f32>,
    /// Diffuse texture (`u_diffuseTexture`), resolved against the scene file's directory.
    pub texture: Option<PathBuf>,
    /// Emission (`u_matEmission`, `GL_EMISSION`); unset: none.
    pub emission: Option<[f32; 3]>,
    /// The back faces' material under two-sided lighting (`[object.material.back]`).
    pub back: Option<BackMaterial>,
    /// The cut-out test's threshold: a fragment whose texture alpha is below it is
    /// discarded (`u_alphaCutoff`, glTF's `alphaCutoff`), in `[0, 1]`; unset: 0.5. Applies
    /// only where the texture has a texel with alpha under 255; 0 draws it opaque.
    pub alpha_cutoff: Option<f32>,
}

/// The `[object.material.back]` table: the material of back faces under two-sided
/// lighting (`glMaterial(GL_BACK, ...)`). Each unset value is the front's resolved value.
#[derive(Clone, Debug, Default, PartialEq, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct BackMaterial {
    /// Ambient reflectance.
    pub ambient: Option<[f32; 3]>,
    /// Diffuse reflectance.
    pub diffuse: Option<[f32; 3]>,
    /// Specular reflectance.
    pub specular: Option<[f32; 3]>,
    /// Emission.
    pub emission: Option<[f32; 3]>,
    /// Specular exponent, `>= 0`.
    pub shininess: Option<f32>,
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::schema::tests::close;
    use glam::Vec3;

    #[test]
    fn model_matrix_is_t_rz_ry_rx_s() {
        let mut o = Object::with_shape(Shape::Cube);
        o.translate = [10.0, 20.0, 30.0];
        o.rotate_deg = [90.0, 0.0, 90.0];
        o.scale = [2.0, 1.0, 1.0];
        // By hand: S: (1,2,3) -> (2,2,3); Rx 90: (x,y,z) -> (x,-z,y) = (2,-3,2);
        // Rz 90: (x,y,z) -> (-y,x,z) = (3,2,2); T: (13,22,32).
        let p = o.model_matrix().transform_point3(Vec3::new(1.0, 2.0, 3.0));
        assert!(close(p, Vec3::new(13.0, 22.0, 32.0)), "{p}");

        o.rotate_deg = [90.0, 90.0, 90.0];
        // S: (2,2,3); Rx: (2,-3,2); Ry 90: (x,y,z) -> (z,y,-x) = (2,-3,-2);
        // Rz: (-y,x,z) = (3,2,-2); T: (13,22,28).
        let p = o.model_matrix().transform_point3(Vec3::new(1.0, 2.0, 3.0));
        assert!(close(p, Vec3::new(13.0, 22.0, 28.0)), "{p}");

        let d = o
            .model_matrix_f64()
            .transform_point3(DVec3::new(1.0, 2.0, 3.0));
        assert!((d - DVec3::new(13.0, 22.0, 28.0)).length() < 1e-12, "{d}");
    }
}
