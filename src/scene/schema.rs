//! The scene's types, as the rest of the crate reads them after [`Scene::load`]: each
//! table of the TOML format (see the [format](super)) with its defaults, and the matrices
//! the camera and the objects define.

use std::path::PathBuf;

use glam::{DMat4, DVec3, Mat4, Vec3};
use serde::Deserialize;

use crate::error::Result;
use crate::scene::fit::View;
use crate::scene::lighting::{FlatMethod, Origin, ReflectionModel, ShaderSet, ShadingModel, Terms};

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

/// How normals are treated after the modelview transform (`lighting.normals`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum NormalMode {
    /// Used as transformed (OpenGL's default: neither `GL_NORMALIZE` nor `GL_RESCALE_NORMAL`).
    None,
    /// `GL_RESCALE_NORMAL`: scaled by the inverse of the modelview's uniform scale.
    Rescale,
    /// `GL_NORMALIZE`: normalized.
    Normalize,
}

impl NormalMode {
    /// The key's value in the scene file: `none`, `rescale` or `normalize`.
    pub fn name(self) -> &'static str {
        match self {
            NormalMode::None => "none",
            NormalMode::Rescale => "rescale",
            NormalMode::Normalize => "normalize",
        }
    }
}

/// The `[lighting]` table: the fixed-function light model (`glLightModel`, and
/// `GL_NORMALIZE` / `GL_RESCALE_NORMAL`). See the scene format (`src/scene/mod.rs`) for why
/// some keys are optional: `None` means "not set", which each shader set reads its own way.
#[derive(Clone, Copy, Debug, Default, PartialEq, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Lighting {
    /// `GL_LIGHT_MODEL_AMBIENT` (RGB), multiplied by each material's ambient reflectance;
    /// unset: 0.2 for the fixed-function set, none for the others.
    pub global_ambient: Option<[f32; 3]>,
    /// `GL_LIGHT_MODEL_LOCAL_VIEWER`; unset: false (infinite viewer) for the fixed-function
    /// set; the tutorial and corrected sets always have a local viewer.
    pub local_viewer: Option<bool>,
    /// `GL_LIGHT_MODEL_TWO_SIDE`: back faces are lit with the back material and `-N`.
    pub two_sided: bool,
    /// `GL_LIGHT_MODEL_COLOR_CONTROL = GL_SEPARATE_SPECULAR_COLOR`: the specular sum is
    /// added after texturing. Unset: false for the fixed-function and tutorial sets, true
    /// for the corrected set.
    pub separate_specular: Option<bool>,
    /// `GL_NORMALIZE` or `GL_RESCALE_NORMAL`; unset: neither for the fixed-function set;
    /// the tutorial and corrected sets always normalize.
    pub normals: Option<NormalMode>,
}

/// OpenGL's default `GL_LIGHT_MODEL_AMBIENT`.
pub const DEFAULT_GLOBAL_AMBIENT: [f32; 3] = [0.2; 3];

impl Lighting {
    /// The global ambient the fixed-function pipeline uses: as set, else OpenGL's 0.2.
    pub fn fixed_global_ambient(&self) -> [f32; 3] {
        self.global_ambient.unwrap_or(DEFAULT_GLOBAL_AMBIENT)
    }

    /// Whether the fixed-function pipeline has a local viewer: as set, else false.
    pub fn fixed_local_viewer(&self) -> bool {
        self.local_viewer.unwrap_or(false)
    }

    /// Whether the fixed-function pipeline adds specular after texturing: as set, else false.
    pub fn fixed_separate_specular(&self) -> bool {
        self.separate_specular.unwrap_or(false)
    }

    /// The fixed-function pipeline's normal handling: as set, else [`NormalMode::None`].
    pub fn fixed_normals(&self) -> NormalMode {
        self.normals.unwrap_or(NormalMode::None)
    }
}

/// Where a light is (`type`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum LightSource {
    /// `type = "point"`: a light at `position`, world space.
    Point {
        /// World-space position.
        position: [f64; 3],
    },
    /// `type = "directional"`: a light infinitely far away.
    Directional {
        /// The direction the light travels (from the light towards the scene), world space,
        /// nonzero, not necessarily normalized.
        direction: [f32; 3],
    },
}

/// One `[[light]]`: where it is, its intensities, and the fixed-function pipeline's
/// distance attenuation and spot cone (OpenGL's defaults leave a light unattenuated and
/// without a cone; the tutorial set refuses other values).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Light {
    /// Point or directional, with its position or direction.
    pub source: LightSource,
    /// Ambient intensity (`u_lightAmbientIntensity`), components `>= 0`.
    pub ambient: [f32; 3],
    /// Diffuse intensity (`u_lightDiffuseIntensity`), components `>= 0`.
    pub diffuse: [f32; 3],
    /// Specular intensity (`u_lightSpecularIntensity`), components `>= 0`.
    pub specular: [f32; 3],
    /// `GL_CONSTANT_`, `GL_LINEAR_` and `GL_QUADRATIC_ATTENUATION` (`attenuation`): the light
    /// is scaled by `1 / (k_c + k_l d + k_q d^2)` at distance `d`; ignored for directional
    /// lights, as OpenGL does. Components `>= 0`, not all zero.
    pub attenuation: [f32; 3],
    /// `GL_SPOT_DIRECTION` (`spot_direction`), world space, nonzero.
    pub spot_direction: [f32; 3],
    /// `GL_SPOT_EXPONENT` (`spot_exponent`), `0..=128`.
    pub spot_exponent: f32,
    /// `GL_SPOT_CUTOFF` (`spot_cutoff_deg`), degrees: `0..=90`, or 180 for no cone. OpenGL
    /// applies the cone to directional lights too.
    pub spot_cutoff_deg: f32,
}

impl Default for Light {
    /// The default light: a point light at `[2, 2, 2]`, ambient 0.2, diffuse and specular 1,
    /// no attenuation, no cone.
    fn default() -> Self {
        Light {
            source: LightSource::Point {
                position: DEFAULT_LIGHT_POSITION,
            },
            ambient: DEFAULT_LIGHT_AMBIENT,
            diffuse: [1.0; 3],
            specular: [1.0; 3],
            attenuation: DEFAULT_ATTENUATION,
            spot_direction: DEFAULT_SPOT_DIRECTION,
            spot_exponent: 0.0,
            spot_cutoff_deg: NO_CONE,
        }
    }
}

impl Light {
    /// The default light (see [`Light::default`]) at `position`.
    pub fn point(position: [f64; 3]) -> Self {
        Light {
            source: LightSource::Point { position },
            ..Light::default()
        }
    }

    /// The default light's intensities, travelling along `direction`.
    pub fn directional(direction: [f32; 3]) -> Self {
        Light {
            source: LightSource::Directional { direction },
            ..Light::default()
        }
    }

    /// This light with the given ambient, diffuse and specular intensities.
    pub fn with_intensities(
        self,
        ambient: [f32; 3],
        diffuse: [f32; 3],
        specular: [f32; 3],
    ) -> Self {
        Light {
            ambient,
            diffuse,
            specular,
            ..self
        }
    }

    /// Whether it is a directional light.
    pub fn is_directional(&self) -> bool {
        matches!(self.source, LightSource::Directional { .. })
    }

    /// Whether the light has a cone (`spot_cutoff_deg != 180`).
    pub fn is_spot(&self) -> bool {
        self.spot_cutoff_deg != NO_CONE
    }

    /// Whether the attenuation differs from (1, 0, 0).
    pub fn is_attenuated(&self) -> bool {
        self.attenuation != DEFAULT_ATTENUATION
    }

    /// Whether the light falls off: it has a cone, or it is positional and attenuated
    /// (OpenGL never attenuates a directional light).
    pub fn has_falloff(&self) -> bool {
        self.is_spot() || (!self.is_directional() && self.is_attenuated())
    }
}

pub(super) const DEFAULT_ATTENUATION: [f32; 3] = [1.0, 0.0, 0.0];
pub(super) const DEFAULT_SPOT_DIRECTION: [f32; 3] = [0.0, 0.0, -1.0];
pub(super) const NO_CONE: f32 = 180.0;
pub(super) const DEFAULT_LIGHT_AMBIENT: [f32; 3] = [0.2; 3];
pub(super) const DEFAULT_LIGHT_POSITION: [f64; 3] = [2.0, 2.0, 2.0];
pub(super) const DEFAULT_LIGHT_DIRECTION: [f32; 3] = [-1.0, -1.0, -1.0];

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
    use crate::scene::tests::{CUBE, parse};

    fn close(a: Vec3, b: Vec3) -> bool {
        (a - b).length() < 1e-5
    }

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

    #[test]
    fn fixed_function_state_defaults_are_opengls() {
        let s = parse(CUBE).unwrap();
        assert_eq!(s.lighting, Lighting::default());
        let l = &s.lighting;
        assert_eq!(l.fixed_global_ambient(), [0.2; 3]);
        assert!(!l.fixed_local_viewer() && !l.two_sided && !l.fixed_separate_specular());
        assert_eq!(l.fixed_normals(), NormalMode::None);
        let p = &s.lights[0];
        assert_eq!(
            (
                p.attenuation,
                p.spot_direction,
                p.spot_exponent,
                p.spot_cutoff_deg
            ),
            ([1.0, 0.0, 0.0], [0.0, 0.0, -1.0], 0.0, 180.0)
        );
        assert!(!p.is_spot() && !p.is_attenuated());
        assert_eq!(
            *p,
            Light::default().with_intensities(p.ambient, p.diffuse, p.specular)
        );
        let m = s.objects[0].material.resolve(None);
        assert_eq!(m.emission, [0.0; 3]);
        assert_eq!(m.back, m.front());
    }
}
