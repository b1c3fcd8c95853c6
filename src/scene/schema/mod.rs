//! The scene's types, as the rest of the crate reads them after [`Scene::load`]: each
//! table of the TOML format (see the [format](super)) with its defaults, and the matrices
//! the camera and the objects define. The light tables are in `light.rs`, the object
//! tables in `object.rs`; both are re-exported here.

use std::path::PathBuf;

use glam::{DMat4, DVec3, Mat4, Vec3};
use serde::Deserialize;

use crate::error::Result;
use crate::scene::fit::View;
use crate::scene::lighting::{FlatMethod, Origin, ReflectionModel, ShaderSet, ShadingModel, Terms};

mod light;
mod object;

pub(super) use light::{
    DEFAULT_ATTENUATION, DEFAULT_LIGHT_AMBIENT, DEFAULT_LIGHT_DIRECTION, DEFAULT_LIGHT_POSITION,
    DEFAULT_SPOT_DIRECTION, NO_CONE,
};
pub use light::{DEFAULT_GLOBAL_AMBIENT, Light, LightSource, Lighting, NormalMode};
pub use object::{BackMaterial, Material, Object, Shape};

/// A complete, validated scene.
#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    /// The image to produce (`[output]`).
    pub output: Output,
    /// The camera (`[camera]`).
    pub camera: Camera,
    /// Which shading model, reflection model and shaders to use (`[render]`).
    pub render: RenderOptions,
    /// The lights (`[[light]]`); one default point light when the file names none.
    pub lights: Vec<Light>,
    /// The objects (`[[object]]`), at least one.
    pub objects: Vec<Object>,
    /// The fixed-function light model (`[lighting]`).
    pub lighting: Lighting,
    /// How mesh files are read (`[import]`).
    pub import: Import,
    /// The directory relative paths were resolved against (not part of the file).
    pub base_dir: PathBuf,
    /// What the loader may take (`[limits]`).
    pub limits: Limits,
    /// Whether `lights` is the default light (the file names no `[[light]]`): a fitted
    /// camera then places it as its key light (see `crate::scene::fit`); lights a file
    /// gives stay where it puts them.
    pub default_lights: bool,
}

/// The `[output]` table: the image size and background.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Output {
    /// Image width in pixels, `1..=16384`.
    pub width: u32,
    /// Image height in pixels, `1..=16384`.
    pub height: u32,
    /// Background colour, linear RGB, written to the image as is (no gamma).
    pub background: [f32; 3],
}

impl Default for Output {
    fn default() -> Self {
        Output {
            width: 1024,
            height: 768,
            background: [0.0; 3],
        }
    }
}

impl Output {
    /// `width / height`, the aspect ratio for [`Camera::projection_matrix`].
    pub fn aspect(&self) -> f32 {
        self.width as f32 / self.height as f32
    }

    /// `width / height` in double precision.
    pub fn aspect_f64(&self) -> f64 {
        f64::from(self.width) / f64::from(self.height)
    }
}

/// The `[camera]` table: a right-handed look-at camera with a GL perspective projection.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Camera {
    /// Camera position, world space.
    pub eye: [f64; 3],
    /// The point looked at, world space.
    pub target: [f64; 3],
    /// The up direction, world space (need not be orthogonal to the view direction).
    pub up: [f32; 3],
    /// Vertical field of view in degrees, in `(0, 180)`.
    pub fovy_deg: f32,
    /// Near clip distance, `> 0`.
    pub near: f32,
    /// Far clip distance, `> near`.
    pub far: f32,
    /// `fit = true`: `eye`, `target`, `near` and `far` are computed from the bounds of what
    /// is drawn when the scene is loaded (`crate::scene::fit`), looking from `view` with
    /// `up` as the model's up direction.
    pub fit: bool,
    /// `up = "auto"` (the default with `--mesh`): a fitted camera's `up` is decided per
    /// model when the scene is loaded (`crate::scene::up`); only with `fit`.
    pub auto_up: bool,
    /// Where a fitted camera looks from (`view`; only with `fit`).
    pub view: View,
}

impl Default for Camera {
    fn default() -> Self {
        Camera {
            eye: [0.0, 0.0, 3.0],
            target: [0.0; 3],
            up: [0.0, 1.0, 0.0],
            fovy_deg: 45.0,
            near: 0.1,
            far: 100.0,
            fit: false,
            auto_up: false,
            view: View::default(),
        }
    }
}

impl Camera {
    /// The right-handed look-at view matrix (`look_at_rh(eye, target, up)`; glam 0.34 spells
    /// it `glam::camera::rh::view::look_at_mat4`): the eye goes to the origin, the target onto
    /// -Z, `up` towards +Y.
    pub fn view_matrix(&self) -> Mat4 {
        self.view_matrix_f64().as_mat4()
    }

    /// The OpenGL perspective projection (`perspective_rh_gl(fovy, aspect, near, far)`; glam
    /// 0.34 spells it `glam::camera::rh::proj::opengl::perspective`): NDC z in `[-1, 1]`.
    pub fn projection_matrix(&self, aspect: f32) -> Mat4 {
        glam::camera::rh::proj::opengl::perspective(
            self.fovy_deg.to_radians(),
            aspect,
            self.near,
            self.far,
        )
    }

    /// [`Camera::view_matrix`] in double precision.
    pub fn view_matrix_f64(&self) -> DMat4 {
        self.view_matrix_from(DVec3::ZERO)
    }

    /// The view matrix of this camera with world coordinates taken relative to `origin`:
    /// `view * T(origin)`, computed without ever forming the large translations (at
    /// `origin = eye` it is a pure rotation).
    pub fn view_matrix_from(&self, origin: DVec3) -> DMat4 {
        let up = dvec(self.up).normalize();
        let (eye, target) = (
            DVec3::from(self.eye) - origin,
            DVec3::from(self.target) - origin,
        );
        glam::dcamera::rh::view::look_at_mat4(eye, target, up)
    }

    /// [`Camera::projection_matrix`] in double precision.
    pub fn projection_matrix_f64(&self, aspect: f64) -> DMat4 {
        glam::dcamera::rh::proj::opengl::perspective(
            f64::from(self.fovy_deg).to_radians(),
            aspect,
            f64::from(self.near),
            f64::from(self.far),
        )
    }
}

/// The `[import]` table: how mesh files are read.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Import {
    /// Refuse a mesh file when its loader skipped or guessed anything (`strict`; the
    /// command line's `--strict`): the first warning becomes the error.
    pub strict: bool,
    /// Which normals mesh files' triangles get (`normals`; the command line's `--normals`).
    pub normals: MeshNormals,
    /// Draw the mesh files' vertex colours (OBJ `v x y z r g b`, PLY `red green blue`) as
    /// the per-vertex ambient and diffuse reflectance in place of the material's
    /// (`vertex_colors`, default true); false drops them when the file is loaded.
    pub vertex_colors: bool,
    /// Where the camera comes from (`camera`; the command line's `--camera`): the scene's
    /// (`[camera]`, fitted with `fit` or `--mesh`), or the first object's file that has one
    /// (glTF's first camera, `crate::scene::load::file_view`).
    pub camera: Source,
    /// Where the lights come from (`lights`; `--lights`): the scene's `[[light]]`s, or
    /// every object's file (glTF's `KHR_lights_punctual`, at most [`MAX_LIGHTS`]).
    ///
    /// [`MAX_LIGHTS`]: crate::scene::MAX_LIGHTS
    pub lights: Source,
}

impl Default for Import {
    fn default() -> Self {
        Import {
            strict: false,
            normals: MeshNormals::default(),
            vertex_colors: true,
            camera: Source::Scene,
            lights: Source::Scene,
        }
    }
}

/// Where the camera or the lights come from (`[import] camera`, `[import] lights`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "kebab-case")]
pub enum Source {
    /// The scene's own (`[camera]`, fitted where asked; `[[light]]`, or the key light).
    #[default]
    Scene,
    /// The mesh files': a glTF file's first camera, its `KHR_lights_punctual` lights.
    File,
}

/// Which normals a mesh file's triangles get (`[import] normals`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "kebab-case")]
pub enum MeshNormals {
    /// The file's normals, checked against the winding and corrected where they disagree,
    /// each correction warned with its share: STL facet normals more than 60 degrees from
    /// their triangle's winding are recomputed from it; vertex normals that point into a
    /// closed mesh are flipped; a closed mesh wound inside out has its winding reversed.
    /// Open meshes keep their vertex normals (see `src/scene/mesh/orient.rs`).
    #[default]
    Auto,
    /// The file's exactly as given: OBJ `vn` and PLY `nx ny nz` (smooth ones computed where
    /// the file has none), STL facet normals, and the winding as written.
    File,
    /// Area-weighted smooth normals, computed (STL corners at equal positions merged).
    Smooth,
    /// Each triangle's own normal, computed (flat-looking under every shading model).
    Faceted,
}

/// The `[limits]` table: what the loader may take, against malformed or unexpectedly large
/// files.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Limits {
    /// The most triangles all objects together may have (`max_triangles`), `1..=` 200
    /// million; 20 million by default. A file or primitive over it is refused with both
    /// numbers.
    pub max_triangles: usize,
}

impl Default for Limits {
    fn default() -> Self {
        Limits {
            max_triangles: crate::scene::load::DEFAULT_MAX_TRIANGLES,
        }
    }
}

/// The `[render]` table: which of the tutorial's models to use.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RenderOptions {
    /// Where lighting is evaluated (`shading`).
    pub shading: ShadingModel,
    /// Which specular term (`reflection`).
    pub reflection: ReflectionModel,
    /// Which shader family (`shaders`).
    pub shaders: ShaderSet,
    /// How flat shading gets its face normals (`flat_method`).
    pub flat_method: FlatMethod,
    /// What the coordinates sent to the shaders are relative to (`origin`).
    pub origin: Origin,
    /// Which components of the sum are lit (`terms`; the tutorial set's steps).
    pub terms: Terms,
    /// Whether the specular term is lit only where `N . L > 0` (`specular_guard`, true by
    /// default: the tutorial's rule). False drops the rule, to show what it prevents: a
    /// highlight on the side turned away from the light (the tutorial set only).
    pub specular_guard: bool,
    /// The side of a point cloud's squares, in pixels (`point_size`).
    pub point_size: PointSize,
}

/// The side, in pixels, of the square each point of a point cloud is drawn as
/// (`[render] point_size`, `--point-size`): finite, in [`PointSize::MIN`]`..=`
/// [`PointSize::MAX`] (checked by the scene's validation), 3 by default: the smallest odd
/// size at which a point reads as a square (f3d's points are squares of a few pixels too),
/// odd so that a point on a pixel centre covers a centred 3x3 block.
#[derive(Clone, Copy, Debug, PartialEq, Deserialize)]
#[serde(transparent)]
pub struct PointSize(pub f32);

// Validated finite, so equality is reflexive.
impl Eq for PointSize {}

impl PointSize {
    /// The smallest size: one pixel.
    pub const MIN: f32 = 1.0;
    /// The largest size: 64 pixels (llvmpipe draws up to 255; a point cloud needs a few).
    pub const MAX: f32 = 64.0;
}

impl Default for PointSize {
    fn default() -> Self {
        PointSize(3.0)
    }
}

impl Default for RenderOptions {
    fn default() -> Self {
        RenderOptions {
            shading: ShadingModel::Phong,
            reflection: ReflectionModel::BlinnPhong,
            shaders: ShaderSet::Corrected,
            flat_method: FlatMethod::Duplicate,
            origin: Origin::Camera,
            terms: Terms::All,
            specular_guard: true,
            point_size: PointSize::default(),
        }
    }
}

impl Scene {
    /// The same scene moved by `offset` (world space): the camera's eye and target, point
    /// lights and objects move; directions (`up`, directional lights, spot directions) stay.
    /// Sums are taken in f64; the result is validated (each coordinate within
    /// +-1e9, `MAX_COORDINATE`).
    pub fn translated(&self, offset: DVec3) -> Result<Scene> {
        let shift = |p: &mut [f64; 3]| *p = (DVec3::from(*p) + offset).to_array();
        let mut next = self.clone();
        shift(&mut next.camera.eye);
        shift(&mut next.camera.target);
        for light in &mut next.lights {
            if let LightSource::Point { position } = &mut light.source {
                shift(position);
            }
        }
        for object in &mut next.objects {
            shift(&mut object.translate);
        }
        next.validate()?;
        Ok(next)
    }
}

pub(super) fn dvec(v: [f32; 3]) -> DVec3 {
    Vec3::from(v).as_dvec3()
}

#[cfg(test)]
mod tests {
    use super::*;

    pub(super) fn close(a: Vec3, b: Vec3) -> bool {
        (a - b).length() < 1e-5
    }

    #[test]
    fn camera_matrices() {
        let c = Camera::default();
        let v = c.view_matrix();
        // The eye goes to the origin and the target onto -Z.
        assert!(close(
            v.transform_point3(Vec3::new(0.0, 0.0, 3.0)),
            Vec3::ZERO
        ));
        assert!(close(
            v.transform_point3(Vec3::ZERO),
            Vec3::new(0.0, 0.0, -3.0)
        ));
        let p = c.projection_matrix(2.0);
        // GL clip space: the near plane maps to z = -1, the far plane to z = +1.
        assert!(close(
            p.project_point3(Vec3::new(0.0, 0.0, -0.1)),
            Vec3::new(0.0, 0.0, -1.0)
        ));
        assert!(close(
            p.project_point3(Vec3::new(0.0, 0.0, -100.0)),
            Vec3::new(0.0, 0.0, 1.0)
        ));
        let half = (22.5f32).to_radians().tan();
        // A point on the top edge of the field of view at depth 1 maps to y = 1; aspect 2
        // halves x.
        assert!(close(
            p.project_point3(Vec3::new(half, half, -1.0)),
            Vec3::new(0.5, 1.0, p.project_point3(Vec3::new(0.0, 0.0, -1.0)).z)
        ));
        let pd = c.projection_matrix_f64(2.0).as_mat4();
        assert!(pd.abs_diff_eq(p, 1e-6));
        assert!(c.view_matrix_f64().as_mat4().abs_diff_eq(v, 1e-6));
        assert_eq!(Output::default().aspect(), 1024.0 / 768.0);
    }
}
