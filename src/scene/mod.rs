//! The scene description: one TOML file that feeds every backend.
//!
//! Every table and key is optional; a missing key takes the default shown below, and an
//! unknown key is an error that names it (with its line and column). This is the complete
//! format, with every default:
//!
//! ```toml
//! [output]
//! width = 1024
//! height = 768
//! background = [0.0, 0.0, 0.0]      # linear RGB written as is (no gamma)
//!
//! [camera]                          # view = look_at_rh, proj = perspective_rh_gl
//! eye = [0.0, 0.0, 3.0]
//! target = [0.0, 0.0, 0.0]
//! up = [0.0, 1.0, 0.0]
//! fovy_deg = 45.0                   # vertical field of view; aspect = width/height
//! near = 0.1
//! far = 100.0
//!
//! [render]
//! shading = "phong"                 # flat | gouraud | phong
//! reflection = "blinn-phong"        # phong | blinn-phong
//! shaders = "corrected"             # tutorial | corrected | fixed-function
//! flat_method = "duplicate"         # duplicate | geometry
//! origin = "camera"                 # camera | world: what the shaders' coordinates are relative to
//!
//! [lighting]                        # the fixed-function light model (see below)
//! two_sided = false                 # GL_LIGHT_MODEL_TWO_SIDE
//! # global_ambient = [0.2, 0.2, 0.2]   # GL_LIGHT_MODEL_AMBIENT
//! # local_viewer = false              # GL_LIGHT_MODEL_LOCAL_VIEWER
//! # separate_specular = false         # GL_LIGHT_MODEL_COLOR_CONTROL = GL_SEPARATE_SPECULAR_COLOR
//! # normals = "none"                  # none | rescale | normalize (GL_RESCALE_NORMAL, GL_NORMALIZE)
//!
//! [[light]]                         # up to 8; none given = this one light
//! type = "point"                    # point | directional
//! position = [2.0, 2.0, 2.0]        # world space (point lights only)
//! # direction = [-1.0, -1.0, -1.0]  # directional lights only: the direction the light travels
//! ambient = [0.2, 0.2, 0.2]         # u_lightAmbientIntensity
//! diffuse = [1.0, 1.0, 1.0]         # u_lightDiffuseIntensity
//! specular = [1.0, 1.0, 1.0]        # u_lightSpecularIntensity
//! attenuation = [1.0, 0.0, 0.0]     # k_c, k_l, k_q: 1 / (k_c + k_l d + k_q d^2)
//! spot_direction = [0.0, 0.0, -1.0] # world space
//! spot_exponent = 0.0               # 0..=128
//! spot_cutoff_deg = 180.0           # 0..=90, or 180: no cone
//!
//! [[object]]                        # at least one
//! mesh = "../models/bunny.obj"      # relative to the scene file
//! # or: primitive = "sphere", segments = 64, rings = 32
//! translate = [0.0, 0.0, 0.0]       # model = T * Rz * Ry * Rx * S
//! rotate_deg = [0.0, 0.0, 0.0]
//! scale = [1.0, 1.0, 1.0]
//! [object.material]                 # unset values come from the OBJ's MTL, then the defaults
//! ambient = [1.0, 1.0, 1.0]         # u_matAmbientReflectance
//! diffuse = [1.0, 1.0, 1.0]         # u_matDiffuseReflectance
//! specular = [1.0, 1.0, 1.0]        # u_matSpecularReflectance
//! shininess = 64.0                  # u_matShininess
//! emission = [0.0, 0.0, 0.0]        # u_matEmission (GL_EMISSION)
//! # texture = "../textures/checker.png"   # u_diffuseTexture, relative to the scene file
//! # [object.material.back]          # two-sided lighting's back faces: ambient, diffuse,
//! #                                 # specular, emission, shininess; unset = the front's
//! ```
//!
//! Primitives are `sphere` (`segments` = 64, `rings` = 32), `cube`, `plane` (`segments` = 1),
//! `torus` (`major_radius` = 1.0, `minor_radius` = 0.35, `segments` = 64, `rings` = 32) and
//! `bunny` (the Stanford bunny bundled in the binary). A parameter that does not apply to the
//! chosen primitive (or to a mesh) is an error.
//!
//! A directional light given no `direction` travels along `[-1, -1, -1]`.
//!
//! # Fixed-function state
//!
//! `[lighting]`, the lights' `attenuation` and `spot_*` keys, the material's `emission` and
//! `[object.material.back]` are the state of OpenGL's fixed-function lighting (section
//! 2.14.1 of the OpenGL 2.1 specification), and take OpenGL's defaults: global ambient
//! 0.2, infinite viewer, one-sided lighting, `GL_SINGLE_COLOR`, neither `GL_NORMALIZE` nor
//! `GL_RESCALE_NORMAL`, attenuation (1, 0, 0), spot cutoff 180 (no cone), spot exponent 0,
//! spot direction (0, 0, -1), no emission. The back material defaults to the front one
//! (as `glMaterial(GL_FRONT_AND_BACK, ...)` sets it).
//!
//! The `fixed-function` shader set and the legacy backend honour all of it. The tutorial
//! and corrected sets compute their own equations, which have fixed answers to the same
//! questions: no global ambient term, a local viewer (V from the camera position, in world
//! space), one-sided lighting, normals always normalized, no attenuation, no cone, no
//! emission; the corrected set adds the specular term after texturing (as
//! `GL_SEPARATE_SPECULAR_COLOR`), the tutorial set textures it (as `GL_SINGLE_COLOR`). So
//! the light-model keys whose OpenGL default differs from those answers (`global_ambient`,
//! `local_viewer`, `separate_specular`, `normals`) are optional: left out, each shader set
//! keeps its own behaviour (OpenGL's default for `fixed-function`); given, a set that cannot
//! honour the value refuses the scene with an error naming the key. Every other key is
//! refused by those sets only at a value other than the default (`two_sided = true`, an
//! attenuation other than (1, 0, 0), a spot cutoff other than 180, a nonzero emission).
//!
//! The fixed-function pipeline's own limits apply to the `fixed-function` set and the legacy
//! backend: shininess in `0..=128` (also when it comes from an MTL file), the Blinn-Phong
//! reflection model only. Spot exponent and cutoff ranges are OpenGL's for every set.
//!
//! Positions (`camera.eye`, `camera.target`, `light.position`, `object.translate`) are kept
//! as `f64`, within +-[`MAX_COORDINATE`], so that a scene far from the origin keeps its
//! detail until the renderer composes its matrices in f64 and sends them relative to the
//! camera (`render.origin`, see [`crate::scene::lighting::Origin`]). Every other value is kept as
//! `f32`, the precision the GPU receives; the `f64` matrices are built from those same
//! values, so a double-precision reference sees exactly the same inputs.

pub mod frame;
pub mod lighting;
pub mod load;
pub mod mesh;
pub mod skip;

use std::ops::Range;
use std::path::{Path, PathBuf};

use glam::{DMat4, DVec3, Mat4, Vec3};
use serde::Deserialize;
use toml::Spanned;

use crate::error::{Error, Result};
use crate::scene::lighting::{FlatMethod, Origin, ReflectionModel, ShaderSet, ShadingModel};

/// The largest accepted magnitude of a position's coordinate. Beyond it even f64 spaces
/// points more than 1.2e-7 apart (f32's spacing at 1), so camera-relative rendering could no
/// longer promise a unit-sized object its detail.
pub const MAX_COORDINATE: f64 = 1e9;

/// The largest accepted output width or height, in pixels.
pub const MAX_SIZE: u32 = 16384;
/// The largest number of lights a scene may have.
pub const MAX_LIGHTS: usize = 8;
/// The largest accepted `segments` or `rings` of a primitive.
pub const MAX_SEGMENTS: u32 = 4096;

/// The scene used when none is given: the bundled bunny under one white point light.
///
/// [`Scene::bundled_default`] parses this text.
pub const DEFAULT_SCENE_TOML: &str = include_str!("../../assets/scenes/default.toml");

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
    /// The directory relative paths were resolved against (not part of the file).
    pub base_dir: PathBuf,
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
}

impl Default for RenderOptions {
    fn default() -> Self {
        RenderOptions {
            shading: ShadingModel::Phong,
            reflection: ReflectionModel::BlinnPhong,
            shaders: ShaderSet::Corrected,
            flat_method: FlatMethod::Duplicate,
            origin: Origin::Camera,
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
    fn name(self) -> &'static str {
        match self {
            NormalMode::None => "none",
            NormalMode::Rescale => "rescale",
            NormalMode::Normalize => "normalize",
        }
    }
}

/// The `[lighting]` table: the fixed-function light model (`glLightModel`, and
/// `GL_NORMALIZE` / `GL_RESCALE_NORMAL`). See the [module docs](self) for why some keys are
/// optional: `None` means "not set", which each shader set reads its own way.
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

/// The fixed-function pipeline's limit on shininess and spot exponents.
pub const MAX_FIXED_FUNCTION_EXPONENT: f32 = 128.0;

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
/// without a cone; the tutorial and corrected sets refuse other values).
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
}

const DEFAULT_ATTENUATION: [f32; 3] = [1.0, 0.0, 0.0];
const DEFAULT_SPOT_DIRECTION: [f32; 3] = [0.0, 0.0, -1.0];
const NO_CONE: f32 = 180.0;
const DEFAULT_LIGHT_AMBIENT: [f32; 3] = [0.2; 3];
const DEFAULT_LIGHT_POSITION: [f64; 3] = [2.0, 2.0, 2.0];
const DEFAULT_LIGHT_DIRECTION: [f32; 3] = [-1.0, -1.0, -1.0];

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
    /// The material (`[object.material]`).
    pub material: Material,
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
/// values of the mesh's MTL file apply where the scene sets none (see [`Material::resolve`]).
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

/// The reflectances of one side of a surface, as the fixed-function pipeline keeps them
/// per face.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FaceMaterial {
    /// `GL_AMBIENT`.
    pub ambient: [f32; 3],
    /// `GL_DIFFUSE`.
    pub diffuse: [f32; 3],
    /// `GL_SPECULAR`.
    pub specular: [f32; 3],
    /// `GL_EMISSION`.
    pub emission: [f32; 3],
    /// `GL_SHININESS`.
    pub shininess: f32,
}

/// Material values read from an OBJ's MTL file; the renderer fills this from the mesh
/// module's material. `None` where the MTL file does not set the value.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct MtlValues {
    /// `Ka`.
    pub ambient: Option<[f32; 3]>,
    /// `Kd`.
    pub diffuse: Option<[f32; 3]>,
    /// `Ks`.
    pub specular: Option<[f32; 3]>,
    /// `Ns`.
    pub shininess: Option<f32>,
    /// `map_Kd`, already resolved against the MTL file's directory.
    pub texture: Option<PathBuf>,
}

/// A material with every value decided: what the shaders receive.
#[derive(Clone, Debug, PartialEq)]
pub struct ResolvedMaterial {
    /// `u_matAmbientReflectance`.
    pub ambient: [f32; 3],
    /// `u_matDiffuseReflectance`.
    pub diffuse: [f32; 3],
    /// `u_matSpecularReflectance`.
    pub specular: [f32; 3],
    /// `u_matShininess`.
    pub shininess: f32,
    /// `u_diffuseTexture`, if any.
    pub texture: Option<PathBuf>,
    /// `u_matEmission`.
    pub emission: [f32; 3],
    /// The back faces' material under two-sided lighting (the front's where unset).
    pub back: FaceMaterial,
}

impl Default for ResolvedMaterial {
    /// White ambient, diffuse and specular reflectance, shininess 64, no texture, no
    /// emission, the same material on the back.
    fn default() -> Self {
        let mut m = ResolvedMaterial {
            ambient: [1.0; 3],
            diffuse: [1.0; 3],
            specular: [1.0; 3],
            shininess: 64.0,
            texture: None,
            emission: [0.0; 3],
            back: FaceMaterial {
                ambient: [0.0; 3],
                diffuse: [0.0; 3],
                specular: [0.0; 3],
                emission: [0.0; 3],
                shininess: 0.0,
            },
        };
        m.back = m.front();
        m
    }
}

impl ResolvedMaterial {
    /// The front face's values.
    pub fn front(&self) -> FaceMaterial {
        FaceMaterial {
            ambient: self.ambient,
            diffuse: self.diffuse,
            specular: self.specular,
            emission: self.emission,
            shininess: self.shininess,
        }
    }
}

impl Material {
    /// Decides every value: the scene's value where set, else the MTL file's, else the
    /// default (ambient, diffuse and specular `[1, 1, 1]`, shininess 64, no texture).
    ///
    /// MTL values are taken as they are; checking their range is the caller's business.
    /// Emission comes from the scene only (none by default); the back material's unset
    /// values are the front's resolved ones.
    pub fn resolve(&self, mtl: Option<&MtlValues>) -> ResolvedMaterial {
        let d = ResolvedMaterial::default();
        let m = mtl.cloned().unwrap_or_default();
        let mut r = ResolvedMaterial {
            ambient: self.ambient.or(m.ambient).unwrap_or(d.ambient),
            diffuse: self.diffuse.or(m.diffuse).unwrap_or(d.diffuse),
            specular: self.specular.or(m.specular).unwrap_or(d.specular),
            shininess: self.shininess.or(m.shininess).unwrap_or(d.shininess),
            texture: self.texture.clone().or(m.texture),
            emission: self.emission.unwrap_or(d.emission),
            back: d.back,
        };
        let front = r.front();
        let b = self.back.clone().unwrap_or_default();
        r.back = FaceMaterial {
            ambient: b.ambient.unwrap_or(front.ambient),
            diffuse: b.diffuse.unwrap_or(front.diffuse),
            specular: b.specular.unwrap_or(front.specular),
            emission: b.emission.unwrap_or(front.emission),
            shininess: b.shininess.unwrap_or(front.shininess),
        };
        r
    }
}

impl Scene {
    /// Reads, parses, resolves and validates the scene file at `path`.
    ///
    /// Relative `mesh` and `texture` paths are resolved against the file's directory
    /// (made absolute). Read failures are [`Error::Io`]; syntax, unknown keys, wrong
    /// types and a file that is not UTF-8 are [`Error::Scene`] with the line and column;
    /// out-of-range values are [`Error::Invalid`] naming the key.
    pub fn load(path: &Path) -> Result<Scene> {
        let bytes = crate::files::read_bounded(path, crate::files::MAX_TEXT_FILE_BYTES)?;
        let text = String::from_utf8(bytes).map_err(|e| {
            let valid = &e.as_bytes()[..e.utf8_error().valid_up_to()];
            // The valid prefix is UTF-8 by definition.
            let prefix = std::str::from_utf8(valid).unwrap_or_default();
            let (line, column) = line_column(prefix, prefix.len());
            Error::Scene {
                path: path.to_path_buf(),
                message: format!(
                    "line {line}, column {column}: the file is not valid UTF-8 text \
                     (a TOML scene file must be UTF-8)"
                ),
            }
        })?;
        let dir = match path.parent() {
            Some(p) if !p.as_os_str().is_empty() => p,
            _ => Path::new("."),
        };
        let base_dir = std::path::absolute(dir).unwrap_or_else(|_| dir.to_path_buf());
        Scene::from_toml_str(&text, &base_dir, path).map_err(|e| e.in_file(path))
    }

    /// Parses, resolves and validates scene text; relative paths are resolved against
    /// `base_dir`, and `label` names the text in error messages.
    pub fn from_toml_str(text: &str, base_dir: &Path, label: &Path) -> Result<Scene> {
        let raw: RawScene = toml::from_str(text).map_err(|e| Error::Scene {
            path: label.to_path_buf(),
            message: condense_toml_error(text, &e),
        })?;
        let scene = raw.resolve(text, base_dir, label)?;
        scene.validate()?;
        Ok(scene)
    }

    /// The scene used when none is given, parsed from [`DEFAULT_SCENE_TOML`]: the bundled
    /// bunny at the origin, seen from `[0, 0, 3]`, under one point light at `[2, 2, 2]`.
    pub fn bundled_default() -> Scene {
        Scene::from_toml_str(
            DEFAULT_SCENE_TOML,
            Path::new("."),
            Path::new("<bundled default scene>"),
        )
        .expect("the bundled default scene is valid")
    }

    /// The same scene moved by `offset` (world space): the camera's eye and target, point
    /// lights and objects move; directions (`up`, directional lights, spot directions) stay.
    /// Sums are taken in f64; the result is validated (each coordinate within
    /// +-[`MAX_COORDINATE`]).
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

    /// Checks every value's range; the error names the offending key, such as
    /// `object[0].material.shininess`.
    pub fn validate(&self) -> Result<()> {
        let out = &self.output;
        for (key, v) in [("output.width", out.width), ("output.height", out.height)] {
            if !(1..=MAX_SIZE).contains(&v) {
                return Err(Error::invalid(
                    key,
                    format!("must be in 1..={MAX_SIZE}, got {v}"),
                ));
            }
        }
        check_colour("output.background", out.background)?;

        let cam = &self.camera;
        check_position("camera.eye", cam.eye)?;
        check_position("camera.target", cam.target)?;
        check_vec("camera.up", cam.up)?;
        check_finite("camera.fovy_deg", cam.fovy_deg)?;
        check_finite("camera.near", cam.near)?;
        check_finite("camera.far", cam.far)?;
        if !(cam.fovy_deg > 0.0 && cam.fovy_deg < 180.0) {
            return Err(Error::invalid(
                "camera.fovy_deg",
                format!(
                    "must be strictly between 0 and 180 degrees, got {}",
                    cam.fovy_deg
                ),
            ));
        }
        if cam.near <= 0.0 {
            return Err(Error::invalid(
                "camera.near",
                format!("must be > 0, got {}", cam.near),
            ));
        }
        if cam.far <= cam.near {
            return Err(Error::invalid(
                "camera.far",
                format!(
                    "must be greater than camera.near ({}), got {}",
                    cam.near, cam.far
                ),
            ));
        }
        let view = DVec3::from(cam.target) - DVec3::from(cam.eye);
        if view.length_squared() == 0.0 {
            return Err(Error::invalid(
                "camera.target",
                "must differ from camera.eye",
            ));
        }
        let up = dvec(cam.up);
        if up.length_squared() == 0.0 {
            return Err(Error::invalid("camera.up", "must be nonzero"));
        }
        if view.normalize().cross(up.normalize()).length() < 1e-6 {
            return Err(Error::invalid(
                "camera.up",
                "must not be parallel to the view direction (camera.target - camera.eye)",
            ));
        }

        check_light_count(self.render.shaders, self.lights.len())?;
        for (i, light) in self.lights.iter().enumerate() {
            match light.source {
                LightSource::Point { position } => {
                    check_position(&format!("light[{i}].position"), position)?
                }
                LightSource::Directional { direction } => {
                    let key = format!("light[{i}].direction");
                    check_vec(&key, direction)?;
                    if direction == [0.0; 3] {
                        return Err(Error::invalid(key, "must be nonzero"));
                    }
                }
            }
            check_colour(&format!("light[{i}].ambient"), light.ambient)?;
            check_colour(&format!("light[{i}].diffuse"), light.diffuse)?;
            check_colour(&format!("light[{i}].specular"), light.specular)?;
            validate_light_params(&format!("light[{i}]"), light)?;
        }
        if let Some(a) = self.lighting.global_ambient {
            check_colour("lighting.global_ambient", a)?;
        }

        if self.objects.is_empty() {
            return Err(Error::invalid(
                "object",
                "the scene needs at least one [[object]]",
            ));
        }
        for (i, object) in self.objects.iter().enumerate() {
            validate_object(&format!("object[{i}]"), object)?;
        }
        self.check_shader_set(self.render.shaders)
    }

    /// Fails, naming the key, when the scene sets fixed-function state that `set` cannot
    /// honour (see the [module docs](self)), or, for the fixed-function set, a value outside
    /// the fixed-function pipeline's limits. Values from MTL files are checked where the
    /// meshes are loaded (`legacy::check_limits`).
    pub fn check_shader_set(&self, set: ShaderSet) -> Result<()> {
        if set == ShaderSet::FixedFunction {
            return self.check_fixed_function();
        }
        let name = match set {
            ShaderSet::Tutorial => "tutorial",
            _ => "corrected",
        };
        let refuse = |key: String, why: &str| {
            Err(Error::invalid(
                key,
                format!(
                    "the {name} shader set {why}; use shaders = \"fixed-function\" \
                     (--shaders fixed-function) or the legacy backend, or leave the key out"
                ),
            ))
        };
        let l = &self.lighting;
        if l.global_ambient.is_some_and(|a| a != [0.0; 3]) {
            return refuse(
                "lighting.global_ambient".into(),
                "has no global ambient term (GL_LIGHT_MODEL_AMBIENT)",
            );
        }
        if l.local_viewer == Some(false) {
            return refuse(
                "lighting.local_viewer".into(),
                "always has a local viewer (V from the camera position), not an infinite one",
            );
        }
        if l.two_sided {
            return refuse(
                "lighting.two_sided".into(),
                "lights one side only (no back material, no -N for back faces)",
            );
        }
        match (set, l.separate_specular) {
            (ShaderSet::Tutorial, Some(true)) => {
                return refuse(
                    "lighting.separate_specular".into(),
                    "textures the specular term too (GL_SINGLE_COLOR)",
                );
            }
            (ShaderSet::Corrected, Some(false)) => {
                return refuse(
                    "lighting.separate_specular".into(),
                    "adds the specular term after texturing (GL_SEPARATE_SPECULAR_COLOR)",
                );
            }
            _ => {}
        }
        if let Some(mode) = l.normals
            && mode != NormalMode::Normalize
        {
            return refuse(
                "lighting.normals".into(),
                &format!(
                    "always normalizes normals, it cannot use normals = \"{}\"",
                    mode.name()
                ),
            );
        }
        for (i, p) in self.lights.iter().enumerate() {
            if p.is_attenuated() {
                return refuse(
                    format!("light[{i}].attenuation"),
                    "has no distance attenuation (it takes [1.0, 0.0, 0.0])",
                );
            }
            if p.is_spot() {
                return refuse(
                    format!("light[{i}].spot_cutoff_deg"),
                    "has no spot lights (it takes 180)",
                );
            }
        }
        for (i, object) in self.objects.iter().enumerate() {
            if object.material.emission.is_some_and(|e| e != [0.0; 3]) {
                return refuse(
                    format!("object[{i}].material.emission"),
                    "has no emission term",
                );
            }
        }
        Ok(())
    }

    /// The fixed-function pipeline's own limits on what the scene sets.
    fn check_fixed_function(&self) -> Result<()> {
        if self.render.reflection != ReflectionModel::BlinnPhong {
            return Err(Error::invalid(
                "render.reflection",
                "the fixed-function pipeline's specular term is Blinn-Phong's (N . H); \
                 use reflection = \"blinn-phong\"",
            ));
        }
        for (i, object) in self.objects.iter().enumerate() {
            let m = &object.material;
            let back = m.back.as_ref().and_then(|b| b.shininess);
            for (key, s) in [("shininess", m.shininess), ("back.shininess", back)] {
                if let Some(s) = s {
                    check_fixed_exponent(&format!("object[{i}].material.{key}"), s)?;
                }
            }
        }
        Ok(())
    }
}

/// Refuses an exponent outside the fixed-function pipeline's `0..=128`.
pub fn check_fixed_exponent(key: &str, v: f32) -> Result<()> {
    if (0.0..=MAX_FIXED_FUNCTION_EXPONENT).contains(&v) {
        Ok(())
    } else {
        Err(Error::invalid(
            key,
            format!(
                "the fixed-function pipeline takes 0 to {MAX_FIXED_FUNCTION_EXPONENT} \
                 (GL_MAX_SHININESS, GL_MAX_SPOT_EXPONENT), got {v}"
            ),
        ))
    }
}

fn validate_light_params(key: &str, p: &Light) -> Result<()> {
    let k = format!("{key}.attenuation");
    check_colour(&k, p.attenuation)?;
    if p.attenuation == [0.0; 3] {
        return Err(Error::invalid(
            k,
            "must not be all zero (the light would be divided by zero)",
        ));
    }
    let k = format!("{key}.spot_direction");
    check_vec(&k, p.spot_direction)?;
    if p.spot_direction == [0.0; 3] {
        return Err(Error::invalid(k, "must be nonzero"));
    }
    let k = format!("{key}.spot_exponent");
    check_finite(&k, p.spot_exponent)?;
    check_fixed_exponent(&k, p.spot_exponent)?;
    let k = format!("{key}.spot_cutoff_deg");
    check_finite(&k, p.spot_cutoff_deg)?;
    if !((0.0..=90.0).contains(&p.spot_cutoff_deg) || p.spot_cutoff_deg == 180.0) {
        return Err(Error::invalid(
            k,
            format!(
                "must be in 0..=90 degrees, or 180 for no cone (OpenGL's range), got {}",
                p.spot_cutoff_deg
            ),
        ));
    }
    Ok(())
}

/// The lights a shader set takes: the tutorial's exactly one, the others 1 to
/// [`MAX_LIGHTS`]. Every backend checks the same rule through this function.
pub fn check_light_count(shaders: ShaderSet, n: usize) -> Result<()> {
    if n == 0 || n > MAX_LIGHTS {
        return Err(Error::invalid(
            "light",
            format!("1 to {MAX_LIGHTS} lights are supported, got {n}"),
        ));
    }
    if shaders == ShaderSet::Tutorial && n != 1 {
        return Err(Error::invalid(
            "light",
            format!(
                "the tutorial shader set takes exactly one light, the scene has {n}; \
                 use shaders = \"corrected\" (--shaders corrected)"
            ),
        ));
    }
    Ok(())
}

fn validate_object(key: &str, object: &Object) -> Result<()> {
    match &object.shape {
        Shape::Mesh(_) | Shape::Cube | Shape::Bunny => {}
        Shape::Sphere { segments, rings } => {
            check_count(&format!("{key}.segments"), *segments, 3)?;
            check_count(&format!("{key}.rings"), *rings, 2)?;
        }
        Shape::Plane { segments } => check_count(&format!("{key}.segments"), *segments, 1)?,
        Shape::Torus {
            major_radius,
            minor_radius,
            segments,
            rings,
        } => {
            check_count(&format!("{key}.segments"), *segments, 3)?;
            check_count(&format!("{key}.rings"), *rings, 3)?;
            check_finite(&format!("{key}.major_radius"), *major_radius)?;
            check_finite(&format!("{key}.minor_radius"), *minor_radius)?;
            if *minor_radius <= 0.0 {
                return Err(Error::invalid(
                    format!("{key}.minor_radius"),
                    format!("must be > 0, got {minor_radius}"),
                ));
            }
            if minor_radius >= major_radius {
                return Err(Error::invalid(
                    format!("{key}.minor_radius"),
                    format!("must be less than major_radius ({major_radius}), got {minor_radius}"),
                ));
            }
        }
    }
    check_position(&format!("{key}.translate"), object.translate)?;
    check_vec(&format!("{key}.rotate_deg"), object.rotate_deg)?;
    check_vec(&format!("{key}.scale"), object.scale)?;
    let m = &object.material;
    for (name, v) in [
        ("ambient", m.ambient),
        ("diffuse", m.diffuse),
        ("specular", m.specular),
    ] {
        if let Some(v) = v {
            check_colour(&format!("{key}.material.{name}"), v)?;
        }
    }
    if let Some(s) = m.shininess {
        let k = format!("{key}.material.shininess");
        check_finite(&k, s)?;
        if s < 0.0 {
            return Err(Error::invalid(k, format!("must be >= 0, got {s}")));
        }
    }
    if let Some(e) = m.emission {
        check_colour(&format!("{key}.material.emission"), e)?;
    }
    if let Some(b) = &m.back {
        for (name, v) in [
            ("ambient", b.ambient),
            ("diffuse", b.diffuse),
            ("specular", b.specular),
            ("emission", b.emission),
        ] {
            if let Some(v) = v {
                check_colour(&format!("{key}.material.back.{name}"), v)?;
            }
        }
        if let Some(s) = b.shininess {
            let k = format!("{key}.material.back.shininess");
            check_finite(&k, s)?;
            if s < 0.0 {
                return Err(Error::invalid(k, format!("must be >= 0, got {s}")));
            }
        }
    }
    Ok(())
}

fn check_finite(key: &str, v: f32) -> Result<()> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(Error::invalid(
            key,
            format!("must be a finite number, got {v}"),
        ))
    }
}

fn check_vec(key: &str, v: [f32; 3]) -> Result<()> {
    if v.iter().all(|c| c.is_finite()) {
        Ok(())
    } else {
        Err(Error::invalid(
            key,
            format!("every component must be a finite number, got {v:?}"),
        ))
    }
}

fn check_position(key: &str, v: [f64; 3]) -> Result<()> {
    if v.iter().all(|c| c.is_finite() && c.abs() <= MAX_COORDINATE) {
        Ok(())
    } else {
        Err(Error::invalid(
            key,
            format!(
                "every component must be a finite number within +-{MAX_COORDINATE:e}, got {v:?}"
            ),
        ))
    }
}

fn check_colour(key: &str, v: [f32; 3]) -> Result<()> {
    check_vec(key, v)?;
    if v.iter().all(|c| *c >= 0.0) {
        Ok(())
    } else {
        Err(Error::invalid(
            key,
            format!("every component must be >= 0, got {v:?}"),
        ))
    }
}

fn check_count(key: &str, v: u32, min: u32) -> Result<()> {
    if (min..=MAX_SEGMENTS).contains(&v) {
        Ok(())
    } else {
        Err(Error::invalid(
            key,
            format!("must be in {min}..={MAX_SEGMENTS}, got {v}"),
        ))
    }
}

fn dvec(v: [f32; 3]) -> DVec3 {
    Vec3::from(v).as_dvec3()
}

/// 1-based line and column (in characters) of byte offset `at` in `text`.
fn line_column(text: &str, at: usize) -> (usize, usize) {
    let at = at.min(text.len());
    let at = (0..=at)
        .rev()
        .find(|&i| text.is_char_boundary(i))
        .unwrap_or(0);
    let before = &text[..at];
    let line = before.matches('\n').count() + 1;
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    let column = before[line_start..].chars().count() + 1;
    (line, column)
}

/// Joins the lines of a message into one.
fn one_line(s: &str) -> String {
    s.lines()
        .map(str::trim)
        .filter(|l| !l.is_empty())
        .collect::<Vec<_>>()
        .join("; ")
}

fn condense_toml_error(text: &str, e: &toml::de::Error) -> String {
    match e.span() {
        Some(span) => {
            let (line, column) = line_column(text, span.start);
            format!("line {line}, column {column}: {}", one_line(e.message()))
        }
        None => one_line(&e.to_string()),
    }
}

/// A structural error found after parsing, located at `span`.
fn at(text: &str, label: &Path, span: Range<usize>, message: String) -> Error {
    let (line, column) = line_column(text, span.start);
    Error::Scene {
        path: label.to_path_buf(),
        message: format!("line {line}, column {column}: {message}"),
    }
}

// The file as written. Lights and objects are read into flat structs and checked by hand
// (rather than with serde's internally tagged enums) so that `type` may be left out, and so
// that a key that does not belong (`direction` on a point light, `rings` on a cube) is named
// with its own line and column: serde buffers internally tagged content, which loses the
// positions.

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawScene {
    #[serde(default)]
    output: Output,
    #[serde(default)]
    camera: Camera,
    #[serde(default)]
    render: RenderOptions,
    #[serde(default)]
    lighting: Lighting,
    #[serde(default, rename = "light")]
    lights: Option<Vec<Spanned<RawLight>>>,
    #[serde(default, rename = "object")]
    objects: Vec<Spanned<RawObject>>,
}

#[derive(Clone, Copy, Default, Deserialize)]
#[serde(rename_all = "kebab-case")]
enum LightType {
    #[default]
    Point,
    Directional,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawLight {
    #[serde(rename = "type", default)]
    kind: LightType,
    #[serde(default)]
    position: Option<Spanned<[f64; 3]>>,
    #[serde(default)]
    direction: Option<Spanned<[f32; 3]>>,
    #[serde(default = "default_light_ambient")]
    ambient: [f32; 3],
    #[serde(default = "ones")]
    diffuse: [f32; 3],
    #[serde(default = "ones")]
    specular: [f32; 3],
    #[serde(default = "default_attenuation")]
    attenuation: [f32; 3],
    #[serde(default = "default_spot_direction")]
    spot_direction: [f32; 3],
    #[serde(default)]
    spot_exponent: f32,
    #[serde(default = "default_spot_cutoff")]
    spot_cutoff_deg: f32,
}

fn default_attenuation() -> [f32; 3] {
    DEFAULT_ATTENUATION
}

fn default_spot_direction() -> [f32; 3] {
    DEFAULT_SPOT_DIRECTION
}

fn default_spot_cutoff() -> f32 {
    NO_CONE
}

fn default_light_ambient() -> [f32; 3] {
    DEFAULT_LIGHT_AMBIENT
}

fn ones() -> [f32; 3] {
    [1.0; 3]
}

#[derive(Clone, Copy, Deserialize)]
#[serde(rename_all = "kebab-case")]
enum Primitive {
    Sphere,
    Cube,
    Plane,
    Torus,
    Bunny,
}

impl Primitive {
    fn name(self) -> &'static str {
        match self {
            Primitive::Sphere => "sphere",
            Primitive::Cube => "cube",
            Primitive::Plane => "plane",
            Primitive::Torus => "torus",
            Primitive::Bunny => "bunny",
        }
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawObject {
    #[serde(default)]
    mesh: Option<Spanned<PathBuf>>,
    #[serde(default)]
    primitive: Option<Spanned<Primitive>>,
    #[serde(default)]
    segments: Option<Spanned<u32>>,
    #[serde(default)]
    rings: Option<Spanned<u32>>,
    #[serde(default)]
    major_radius: Option<Spanned<f32>>,
    #[serde(default)]
    minor_radius: Option<Spanned<f32>>,
    #[serde(default)]
    translate: [f64; 3],
    #[serde(default)]
    rotate_deg: [f32; 3],
    #[serde(default = "ones")]
    scale: [f32; 3],
    #[serde(default)]
    material: Option<Spanned<Material>>,
}

impl RawScene {
    fn resolve(self, text: &str, base_dir: &Path, label: &Path) -> Result<Scene> {
        let lights = match self.lights {
            None => vec![Light::default()],
            Some(lights) => lights
                .into_iter()
                .enumerate()
                .map(|(i, l)| l.into_inner().resolve(text, label, &format!("light[{i}]")))
                .collect::<Result<Vec<_>>>()?,
        };
        let objects = self
            .objects
            .into_iter()
            .enumerate()
            .map(|(i, o)| {
                let span = o.span();
                o.into_inner()
                    .resolve(text, base_dir, label, &format!("object[{i}]"), span)
            })
            .collect::<Result<_>>()?;
        Ok(Scene {
            output: self.output,
            camera: self.camera,
            render: self.render,
            lights,
            objects,
            lighting: self.lighting,
            base_dir: base_dir.to_path_buf(),
        })
    }
}

impl RawLight {
    fn resolve(self, text: &str, label: &Path, key: &str) -> Result<Light> {
        let misplaced = |name: &str, span: Range<usize>, kind: &str, instead: &str| {
            at(
                text,
                label,
                span,
                format!(
                    "{key}.{name}: `{name}` does not apply to a {kind} light (it takes `{instead}`)"
                ),
            )
        };
        let source = match self.kind {
            LightType::Point => {
                if let Some(d) = &self.direction {
                    return Err(misplaced("direction", d.span(), "point", "position"));
                }
                let position = self
                    .position
                    .map_or(DEFAULT_LIGHT_POSITION, Spanned::into_inner);
                LightSource::Point { position }
            }
            LightType::Directional => {
                if let Some(p) = &self.position {
                    return Err(misplaced("position", p.span(), "directional", "direction"));
                }
                let direction = self
                    .direction
                    .map_or(DEFAULT_LIGHT_DIRECTION, Spanned::into_inner);
                LightSource::Directional { direction }
            }
        };
        Ok(Light {
            source,
            ambient: self.ambient,
            diffuse: self.diffuse,
            specular: self.specular,
            attenuation: self.attenuation,
            spot_direction: self.spot_direction,
            spot_exponent: self.spot_exponent,
            spot_cutoff_deg: self.spot_cutoff_deg,
        })
    }
}

impl RawObject {
    fn resolve(
        self,
        text: &str,
        base_dir: &Path,
        label: &Path,
        key: &str,
        span: Range<usize>,
    ) -> Result<Object> {
        let err = |span: Range<usize>, message: String| {
            at(text, label, span, format!("{key}: {message}"))
        };
        // Which parameters the chosen shape accepts, and a name for messages.
        let (allowed, what): (&[&str], String) = match (&self.mesh, &self.primitive) {
            (None, None) => {
                return Err(err(span, "give either `mesh` (an OBJ file) or `primitive` (sphere, cube, plane, torus or bunny)".into()));
            }
            (Some(_), Some(p)) => {
                return Err(err(
                    p.span(),
                    "give either `mesh` or `primitive`, not both".into(),
                ));
            }
            (Some(_), None) => (&[], "a mesh".into()),
            (None, Some(p)) => {
                let p = *p.get_ref();
                let allowed: &[&str] = match p {
                    Primitive::Sphere => &["segments", "rings"],
                    Primitive::Plane => &["segments"],
                    Primitive::Torus => &["segments", "rings", "major_radius", "minor_radius"],
                    Primitive::Cube | Primitive::Bunny => &[],
                };
                (allowed, format!("primitive \"{}\"", p.name()))
            }
        };
        let given = [
            ("segments", self.segments.as_ref().map(Spanned::span)),
            ("rings", self.rings.as_ref().map(Spanned::span)),
            (
                "major_radius",
                self.major_radius.as_ref().map(Spanned::span),
            ),
            (
                "minor_radius",
                self.minor_radius.as_ref().map(Spanned::span),
            ),
        ];
        for (name, param_span) in given {
            if let Some(s) = param_span
                && !allowed.contains(&name)
            {
                let takes = match allowed {
                    [] => "it takes no parameters".to_string(),
                    _ => format!("it takes `{}`", allowed.join("`, `")),
                };
                let message = format!("`{name}` does not apply to {what} ({takes})");
                return Err(err(s, message));
            }
        }
        let segments = |default| self.segments.as_ref().map_or(default, |s| *s.get_ref());
        let rings = |default| self.rings.as_ref().map_or(default, |s| *s.get_ref());
        let shape = match (&self.mesh, self.primitive.as_ref().map(|p| *p.get_ref())) {
            (Some(mesh), _) => {
                if mesh.get_ref().as_os_str().is_empty() {
                    return Err(err(mesh.span(), "`mesh` is an empty path".into()));
                }
                Shape::Mesh(base_dir.join(mesh.get_ref()))
            }
            (None, Some(Primitive::Sphere)) => Shape::Sphere {
                segments: segments(64),
                rings: rings(32),
            },
            (None, Some(Primitive::Cube)) => Shape::Cube,
            (None, Some(Primitive::Plane)) => Shape::Plane {
                segments: segments(1),
            },
            (None, Some(Primitive::Torus)) => Shape::Torus {
                major_radius: self.major_radius.as_ref().map_or(1.0, |s| *s.get_ref()),
                minor_radius: self.minor_radius.as_ref().map_or(0.35, |s| *s.get_ref()),
                segments: segments(64),
                rings: rings(32),
            },
            (None, Some(Primitive::Bunny)) => Shape::Bunny,
            (None, None) => unreachable!("checked above"),
        };
        let mut material = Material::default();
        if let Some(m) = self.material {
            let material_span = m.span();
            material = m.into_inner();
            if let Some(t) = &material.texture {
                if t.as_os_str().is_empty() {
                    return Err(err(
                        material_span,
                        "`material.texture` is an empty path".into(),
                    ));
                }
                material.texture = Some(base_dir.join(t));
            }
        }
        Ok(Object {
            shape,
            translate: self.translate,
            rotate_deg: self.rotate_deg,
            scale: self.scale,
            material,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<Scene> {
        Scene::from_toml_str(text, Path::new("/scenes"), Path::new("/scenes/test.toml"))
    }

    /// The error's message, checked to be one line.
    fn error(text: &str) -> String {
        let e = parse(text).expect_err("should be rejected");
        let s = e.to_string();
        assert!(!s.contains('\n'), "multi-line message: {s:?}");
        s
    }

    fn scene_message(text: &str) -> String {
        match parse(text) {
            Err(Error::Scene { path, message }) => {
                assert_eq!(path, Path::new("/scenes/test.toml"));
                assert!(!message.contains('\n'), "multi-line message: {message:?}");
                message
            }
            other => panic!("expected Error::Scene, got {other:?}"),
        }
    }

    fn invalid_what(text: &str) -> (String, String) {
        match parse(text) {
            Err(Error::Invalid { what, message }) => {
                assert!(!message.contains('\n'), "multi-line message: {message:?}");
                (what, message)
            }
            other => panic!("expected Error::Invalid, got {other:?}"),
        }
    }

    const CUBE: &str = "[[object]]\nprimitive = \"cube\"\n";

    const FULL_EXAMPLE: &str = r#"
[output]
width = 640
height = 480
background = [0.1, 0.2, 0.3]

[camera]
eye = [1.0, 2.0, 5.0]
target = [0.0, 0.5, 0.0]
up = [0.0, 1.0, 0.0]
fovy_deg = 60.0
near = 0.5
far = 50.0

[render]
shading = "gouraud"
reflection = "phong"
shaders = "corrected"
flat_method = "geometry"

[[light]]
type = "point"
position = [3.0, 4.0, 5.0]
ambient = [0.1, 0.1, 0.1]
diffuse = [0.9, 0.8, 0.7]
specular = [0.5, 0.5, 0.5]

[[light]]
type = "directional"
direction = [0.0, -1.0, 0.0]

[[object]]
mesh = "../models/bunny.obj"
translate = [1.0, 0.0, 0.0]
rotate_deg = [0.0, 90.0, 0.0]
scale = [2.0, 2.0, 2.0]
[object.material]
ambient = [0.5, 0.5, 0.5]
diffuse = [0.6, 0.7, 0.8]
specular = [0.3, 0.3, 0.3]
shininess = 32.0
texture = "../textures/checker.png"

[[object]]
primitive = "sphere"
segments = 16
rings = 8

[[object]]
primitive = "torus"
major_radius = 2.0
minor_radius = 0.5
"#;

    #[test]
    fn full_example_parses_to_the_written_values() {
        let s = parse(FULL_EXAMPLE).unwrap();
        assert_eq!(
            s.output,
            Output {
                width: 640,
                height: 480,
                background: [0.1, 0.2, 0.3]
            }
        );
        assert_eq!(
            s.camera,
            Camera {
                eye: [1.0, 2.0, 5.0],
                target: [0.0, 0.5, 0.0],
                up: [0.0, 1.0, 0.0],
                fovy_deg: 60.0,
                near: 0.5,
                far: 50.0
            }
        );
        assert_eq!(
            s.render,
            RenderOptions {
                shading: ShadingModel::Gouraud,
                reflection: ReflectionModel::Phong,
                shaders: ShaderSet::Corrected,
                flat_method: FlatMethod::Geometry,
                origin: Origin::Camera,
            }
        );
        assert_eq!(
            s.lights,
            vec![
                Light::point([3.0, 4.0, 5.0]).with_intensities([0.1; 3], [0.9, 0.8, 0.7], [0.5; 3]),
                Light::directional([0.0, -1.0, 0.0]),
            ]
        );
        assert_eq!(s.objects.len(), 3);
        let o = &s.objects[0];
        assert_eq!(
            o.shape,
            Shape::Mesh(PathBuf::from("/scenes/../models/bunny.obj"))
        );
        assert_eq!(o.translate, [1.0, 0.0, 0.0]);
        assert_eq!(o.rotate_deg, [0.0, 90.0, 0.0]);
        assert_eq!(o.scale, [2.0; 3]);
        assert_eq!(
            o.material,
            Material {
                ambient: Some([0.5; 3]),
                diffuse: Some([0.6, 0.7, 0.8]),
                specular: Some([0.3; 3]),
                shininess: Some(32.0),
                texture: Some(PathBuf::from("/scenes/../textures/checker.png")),
                emission: None,
                back: None,
            }
        );
        assert_eq!(
            s.objects[1].shape,
            Shape::Sphere {
                segments: 16,
                rings: 8
            }
        );
        assert_eq!(s.objects[1].material, Material::default());
        assert_eq!(s.objects[1].scale, [1.0; 3]);
        assert_eq!(
            s.objects[2].shape,
            Shape::Torus {
                major_radius: 2.0,
                minor_radius: 0.5,
                segments: 64,
                rings: 32
            }
        );
        assert_eq!(s.base_dir, Path::new("/scenes"));
    }

    #[test]
    fn the_brief_example_parses_to_the_documented_defaults() {
        // The module documentation's example, with every value at its default.
        let doc = include_str!("mod.rs");
        let start = doc.find("//! ```toml\n").unwrap() + "//! ```toml\n".len();
        let end = start + doc[start..].find("//! ```\n").unwrap();
        let text: String = doc[start..end]
            .lines()
            .map(|l| {
                l.strip_prefix("//! ")
                    .or_else(|| l.strip_prefix("//!"))
                    .unwrap()
            })
            .collect::<Vec<_>>()
            .join("\n");
        let s = parse(&text).unwrap();
        assert_eq!(s.output, Output::default());
        assert_eq!(s.camera, Camera::default());
        assert_eq!(s.render, RenderOptions::default());
        assert_eq!(s.lights, vec![Light::default()]);
        assert_eq!(s.objects.len(), 1);
        let o = &s.objects[0];
        assert_eq!(
            o.shape,
            Shape::Mesh(PathBuf::from("/scenes/../models/bunny.obj"))
        );
        assert_eq!(
            (o.translate, o.rotate_deg, o.scale),
            ([0.0; 3], [0.0; 3], [1.0; 3])
        );
        let defaults = ResolvedMaterial::default();
        assert_eq!(o.material.resolve(None), defaults);
        assert_eq!(o.material.shininess, Some(64.0));
    }

    #[test]
    fn empty_file_gives_every_default_but_needs_an_object() {
        let (what, _) = invalid_what("");
        assert_eq!(what, "object");

        let s = parse(CUBE).unwrap();
        assert_eq!(
            s.output,
            Output {
                width: 1024,
                height: 768,
                background: [0.0; 3]
            }
        );
        assert_eq!(
            s.camera,
            Camera {
                eye: [0.0, 0.0, 3.0],
                target: [0.0; 3],
                up: [0.0, 1.0, 0.0],
                fovy_deg: 45.0,
                near: 0.1,
                far: 100.0
            }
        );
        assert_eq!(s.render.shading, ShadingModel::Phong);
        assert_eq!(s.render.reflection, ReflectionModel::BlinnPhong);
        assert_eq!(s.render.shaders, ShaderSet::Corrected);
        assert_eq!(s.render.flat_method, FlatMethod::Duplicate);
        assert_eq!(
            s.lights,
            vec![Light::point([2.0; 3]).with_intensities([0.2; 3], [1.0; 3], [1.0; 3])]
        );
        let o = &s.objects[0];
        assert_eq!(o.shape, Shape::Cube);
        assert_eq!(
            (o.translate, o.rotate_deg, o.scale),
            ([0.0; 3], [0.0; 3], [1.0; 3])
        );
        assert_eq!(o.material, Material::default());
    }

    #[test]
    fn primitive_defaults() {
        let shape = |p: &str| {
            parse(&format!("[[object]]\nprimitive = \"{p}\"\n"))
                .unwrap()
                .objects[0]
                .shape
                .clone()
        };
        assert_eq!(
            shape("sphere"),
            Shape::Sphere {
                segments: 64,
                rings: 32
            }
        );
        assert_eq!(shape("plane"), Shape::Plane { segments: 1 });
        assert_eq!(
            shape("torus"),
            Shape::Torus {
                major_radius: 1.0,
                minor_radius: 0.35,
                segments: 64,
                rings: 32
            }
        );
        assert_eq!(shape("bunny"), Shape::Bunny);
        assert_eq!(shape("cube"), Shape::Cube);
    }

    #[test]
    fn light_type_defaults_to_point_and_directional_has_a_default_direction() {
        let s = parse(&format!("[[light]]\nposition = [1.0, 0.0, 0.0]\n{CUBE}")).unwrap();
        assert_eq!(
            s.lights[0].source,
            LightSource::Point {
                position: [1.0, 0.0, 0.0]
            }
        );
        assert_eq!(s.lights[0].ambient, [0.2; 3]);
        let s = parse(&format!("[[light]]\ntype = \"directional\"\n{CUBE}")).unwrap();
        assert_eq!(
            s.lights[0],
            Light::directional([-1.0; 3]).with_intensities([0.2; 3], [1.0; 3], [1.0; 3])
        );
        // An explicit empty array is refused: every shader set needs at least one light.
        let e = parse(&format!("light = []\n{CUBE}"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("1 to 8 lights"), "{e}");
        // The tutorial set takes exactly one.
        let two = "[[light]]\n[[light]]\n[render]\nshaders = \"tutorial\"\n";
        let e = parse(&format!("{two}{CUBE}")).unwrap_err().to_string();
        assert!(e.contains("exactly one light"), "{e}");
    }

    #[test]
    fn origin_is_parsed_and_checked() {
        let s = parse(&format!("[render]\norigin = \"world\"\n{CUBE}")).unwrap();
        assert_eq!(s.render.origin, Origin::World);
        assert_eq!(parse(CUBE).unwrap().render.origin, Origin::Camera);
        let m = scene_message(&format!("[render]\norigin = \"eye\"\n{CUBE}"));
        assert!(
            m.starts_with("line 2, column 10") && m.contains("`eye`"),
            "{m}"
        );
        assert!(m.contains("`camera` or `world`"), "{m}");
    }

    #[test]
    fn positions_are_f64_within_max_coordinate() {
        // 1e6 + 0.1 is not an f32 (spacing 0.0625 there): kept exactly as f64 parses it.
        let s = parse(&format!("[camera]\neye = [1000000.1, 0.0, 3.0]\n{CUBE}")).unwrap();
        assert_eq!(s.camera.eye[0], 1000000.1);
        for (text, key) in [
            ("[camera]\neye = [2e9, 0.0, 3.0]\n", "camera.eye"),
            ("[camera]\ntarget = [0.0, -1.5e9, 0.0]\n", "camera.target"),
            (
                "[[light]]\nposition = [1e10, 0.0, 0.0]\n",
                "light[0].position",
            ),
        ] {
            let m = error(&format!("{text}{CUBE}"));
            assert!(m.contains(key) && m.contains("1e9"), "{m}");
        }
        let m = error("[[object]]\nprimitive = \"cube\"\ntranslate = [0.0, 0.0, 1e300]\n");
        assert!(m.contains("object[0].translate"), "{m}");
    }

    #[test]
    fn unknown_keys_are_named_with_their_position() {
        let m = scene_message(&format!("{CUBE}foo = 1\n"));
        assert!(m.contains("unknown field `foo`"), "{m}");
        // `foo` lands in the [[object]] table, whose keys are listed.
        assert!(m.contains("line 3, column 1"), "{m}");

        let m = scene_message(&format!("foo = 1\n{CUBE}"));
        assert!(
            m.starts_with("line 1, column 1: unknown field `foo`"),
            "{m}"
        );
        assert!(m.contains("`output`"), "{m}");

        let m = scene_message(&format!("[render]\nshadnig = \"flat\"\n{CUBE}"));
        assert!(
            m.starts_with("line 2, column 1: unknown field `shadnig`"),
            "{m}"
        );
        assert!(m.contains("`shading`"), "{m}");

        let m = scene_message(&format!("[[light]]\nintensity = 2.0\n{CUBE}"));
        assert!(
            m.starts_with("line 2, column 1: unknown field `intensity`"),
            "{m}"
        );

        let m = scene_message(&format!("{CUBE}[object.material]\nshine = 3.0\n"));
        assert!(
            m.starts_with("line 4, column 1: unknown field `shine`"),
            "{m}"
        );
        assert!(m.contains("`shininess`"), "{m}");

        let m = scene_message(&format!("[output]\nwidht = 3\n{CUBE}"));
        assert!(m.contains("unknown field `widht`"), "{m}");
        let m = scene_message(&format!("[camera]\nfov = 3\n{CUBE}"));
        assert!(m.contains("unknown field `fov`"), "{m}");
    }

    #[test]
    fn point_light_with_a_direction_is_rejected_naming_the_key() {
        let m = scene_message(&format!(
            "[[light]]\ntype = \"point\"\ndirection = [0.0, -1.0, 0.0]\n{CUBE}"
        ));
        assert!(
            m.starts_with("line 3, column 13: light[0].direction: `direction`"),
            "{m}"
        );
        let m = scene_message(&format!(
            "[[light]]\n[[light]]\ntype = \"directional\"\nposition = [0.0, 1.0, 0.0]\n{CUBE}"
        ));
        assert!(
            m.starts_with("line 4, column 12: light[1].position: `position`"),
            "{m}"
        );
    }

    #[test]
    fn bad_enum_values_name_the_allowed_ones() {
        let m = scene_message(&format!("[render]\nshading = \"smooth\"\n{CUBE}"));
        assert!(m.contains("line 2, column 11"), "{m}");
        assert!(m.contains("`smooth`"), "{m}");
        for v in ["`flat`", "`gouraud`", "`phong`"] {
            assert!(m.contains(v), "{m}");
        }
        let m = scene_message("[[light]]\ntype = \"spot\"\n");
        assert!(
            m.contains("`spot`") && m.contains("`point`") && m.contains("`directional`"),
            "{m}"
        );
        let m = scene_message("[[object]]\nprimitive = \"cone\"\n");
        assert!(
            m.contains("`cone`") && m.contains("`torus`") && m.contains("`bunny`"),
            "{m}"
        );
    }

    #[test]
    fn wrong_types_are_scene_errors() {
        let m = scene_message(&format!("[output]\nwidth = 10.5\n{CUBE}"));
        assert!(m.contains("line 2"), "{m}");
        let m = scene_message(&format!("[output]\nwidth = -1\n{CUBE}"));
        assert!(m.contains("line 2"), "{m}");
        let m = scene_message(&format!("[camera]\neye = [1.0, 2.0]\n{CUBE}"));
        assert!(m.contains("line 2"), "{m}");
        let m = scene_message("[output\n");
        assert!(m.starts_with("line 1"), "{m}");
        // Integers are accepted where floats are expected.
        let s = parse(&format!("[camera]\nfovy_deg = 60\neye = [0, 0, 4]\n{CUBE}")).unwrap();
        assert_eq!(s.camera.fovy_deg, 60.0);
        assert_eq!(s.camera.eye, [0.0, 0.0, 4.0]);
    }

    #[test]
    fn non_finite_values_are_rejected_naming_the_key() {
        let cases = [
            ("[camera]\nfovy_deg = nan\n", "camera.fovy_deg"),
            ("[camera]\nnear = inf\n", "camera.near"),
            ("[camera]\neye = [0.0, -inf, 3.0]\n", "camera.eye"),
            (
                "[output]\nbackground = [nan, 0.0, 0.0]\n",
                "output.background",
            ),
            (
                "[[light]]\nposition = [inf, 0.0, 0.0]\n",
                "light[0].position",
            ),
            (
                "[[light]]\nspecular = [1.0, nan, 0.0]\n",
                "light[0].specular",
            ),
            // Too large for f32: becomes infinite.
            ("[camera]\nfar = 1e300\n", "camera.far"),
        ];
        for (text, key) in cases {
            let (what, message) = invalid_what(&format!("{text}{CUBE}"));
            assert_eq!(what, key, "{text}");
            assert!(message.contains("finite"), "{message}");
        }
        let object_cases = [
            ("translate = [nan, 0.0, 0.0]\n", "object[0].translate"),
            ("rotate_deg = [0.0, inf, 0.0]\n", "object[0].rotate_deg"),
            ("scale = [1.0, 1.0, -inf]\n", "object[0].scale"),
            (
                "[object.material]\nshininess = nan\n",
                "object[0].material.shininess",
            ),
            (
                "[object.material]\ndiffuse = [nan, 0.0, 0.0]\n",
                "object[0].material.diffuse",
            ),
        ];
        for (text, key) in object_cases {
            let (what, _) = invalid_what(&format!("{CUBE}{text}"));
            assert_eq!(what, key, "{text}");
        }
        let (what, _) = invalid_what("[[object]]\nprimitive = \"torus\"\nmajor_radius = nan\n");
        assert_eq!(what, "object[0].major_radius");
    }

    #[test]
    fn out_of_range_values_are_rejected_naming_the_key() {
        let cases = [
            ("[output]\nwidth = 0\n", "output.width"),
            ("[output]\nheight = 16385\n", "output.height"),
            (
                "[output]\nbackground = [0.0, -0.1, 0.0]\n",
                "output.background",
            ),
            ("[camera]\nnear = 0.0\n", "camera.near"),
            ("[camera]\nnear = -1.0\n", "camera.near"),
            ("[camera]\nnear = 2.0\nfar = 1.0\n", "camera.far"),
            ("[camera]\nnear = 2.0\nfar = 2.0\n", "camera.far"),
            ("[camera]\nfovy_deg = 0.0\n", "camera.fovy_deg"),
            ("[camera]\nfovy_deg = 180.0\n", "camera.fovy_deg"),
            ("[camera]\neye = [0.0, 0.0, 0.0]\n", "camera.target"),
            ("[camera]\nup = [0.0, 0.0, 0.0]\n", "camera.up"),
            ("[camera]\nup = [0.0, 0.0, -2.0]\n", "camera.up"),
            (
                "[[light]]\ntype = \"directional\"\ndirection = [0.0, 0.0, 0.0]\n",
                "light[0].direction",
            ),
            (
                "[[light]]\nambient = [-1.0, 0.0, 0.0]\n",
                "light[0].ambient",
            ),
            (
                "[[light]]\n[[light]]\ndiffuse = [0.0, -1.0, 0.0]\n",
                "light[1].diffuse",
            ),
        ];
        for (text, key) in cases {
            let (what, _) = invalid_what(&format!("{text}{CUBE}"));
            assert_eq!(what, key, "{text}");
        }
        let nine_lights = "[[light]]\n".repeat(9);
        assert_eq!(invalid_what(&format!("{nine_lights}{CUBE}")).0, "light");
        assert!(parse(&format!("{}{CUBE}", "[[light]]\n".repeat(8))).is_ok());

        let (what, message) = invalid_what(&format!("{CUBE}[object.material]\nshininess = -1.0\n"));
        assert_eq!(what, "object[0].material.shininess");
        assert!(message.contains(">= 0"), "{message}");
        assert!(parse(&format!("{CUBE}[object.material]\nshininess = 0.0\n")).is_ok());
        let (what, _) = invalid_what(&format!(
            "{CUBE}[[object]]\nprimitive = \"cube\"\n[object.material]\nspecular = [0.0, 0.0, -0.5]\n"
        ));
        assert_eq!(what, "object[1].material.specular");
        // Zero scale is allowed here.
        assert!(parse(&format!("{CUBE}scale = [0.0, 1.0, 1.0]\n")).is_ok());
    }

    #[test]
    fn primitive_parameter_ranges() {
        let check = |body: &str, key: &str| {
            let (what, _) = invalid_what(&format!("[[object]]\n{body}"));
            assert_eq!(what, key, "{body}");
        };
        check(
            "primitive = \"sphere\"\nsegments = 2\n",
            "object[0].segments",
        );
        check("primitive = \"sphere\"\nrings = 1\n", "object[0].rings");
        check(
            "primitive = \"sphere\"\nsegments = 4097\n",
            "object[0].segments",
        );
        check("primitive = \"torus\"\nrings = 2\n", "object[0].rings");
        check(
            "primitive = \"torus\"\nsegments = 2\n",
            "object[0].segments",
        );
        check(
            "primitive = \"torus\"\nminor_radius = 0.0\n",
            "object[0].minor_radius",
        );
        check(
            "primitive = \"torus\"\nminor_radius = 1.0\n",
            "object[0].minor_radius",
        );
        check(
            "primitive = \"torus\"\nmajor_radius = 0.5\nminor_radius = 0.6\n",
            "object[0].minor_radius",
        );
        check(
            "primitive = \"plane\"\nsegments = 0\n",
            "object[0].segments",
        );
        check(
            "primitive = \"plane\"\nsegments = 5000\n",
            "object[0].segments",
        );
        for ok in [
            "primitive = \"sphere\"\nsegments = 3\nrings = 2\n",
            "primitive = \"torus\"\nsegments = 3\nrings = 3\nmajor_radius = 0.5\nminor_radius = 0.1\n",
            "primitive = \"plane\"\nsegments = 4096\n",
        ] {
            assert!(parse(&format!("[[object]]\n{ok}")).is_ok(), "{ok}");
        }
    }

    #[test]
    fn shape_keys_must_fit_the_shape() {
        let m = scene_message("[[object]]\nmesh = \"a.obj\"\nprimitive = \"sphere\"\n");
        assert!(m.contains("object[0]") && m.contains("not both"), "{m}");
        assert!(m.starts_with("line 3"), "{m}");

        let m = scene_message("[[object]]\ntranslate = [1.0, 0.0, 0.0]\n");
        assert!(
            m.contains("object[0]") && m.contains("`mesh`") && m.contains("`primitive`"),
            "{m}"
        );

        let m = scene_message("[[object]]\nprimitive = \"cube\"\nrings = 4\n");
        assert!(
            m.starts_with(
                "line 3, column 9: object[0]: `rings` does not apply to primitive \"cube\""
            ),
            "{m}"
        );

        let m = scene_message(&format!(
            "{CUBE}[[object]]\nprimitive = \"sphere\"\nmajor_radius = 2.0\n"
        ));
        assert!(
            m.contains("object[1]: `major_radius` does not apply to primitive \"sphere\""),
            "{m}"
        );
        assert!(m.contains("`segments`, `rings`"), "{m}");

        let m = scene_message("[[object]]\nprimitive = \"plane\"\nrings = 2\n");
        assert!(m.contains("`rings`"), "{m}");

        let m = scene_message("[[object]]\nmesh = \"a.obj\"\nsegments = 2\n");
        assert!(m.contains("`segments` does not apply to a mesh"), "{m}");

        let m = scene_message("[[object]]\nprimitive = \"bunny\"\nminor_radius = 2.0\n");
        assert!(m.contains("`minor_radius`"), "{m}");

        let m = scene_message("[[object]]\nmesh = \"\"\n");
        assert!(m.contains("empty"), "{m}");
    }

    #[test]
    fn relative_paths_resolve_against_base_dir() {
        let text = "[[object]]\nmesh = \"models/a.obj\"\n[object.material]\ntexture = \"t.png\"\n\
                    [[object]]\nmesh = \"/abs/b.obj\"\n";
        let s = Scene::from_toml_str(text, Path::new("/data/scenes"), Path::new("x.toml")).unwrap();
        assert_eq!(
            s.objects[0].shape,
            Shape::Mesh(PathBuf::from("/data/scenes/models/a.obj"))
        );
        assert_eq!(
            s.objects[0].material.texture,
            Some(PathBuf::from("/data/scenes/t.png"))
        );
        assert_eq!(s.objects[1].shape, Shape::Mesh(PathBuf::from("/abs/b.obj")));
        assert_eq!(s.base_dir, Path::new("/data/scenes"));
    }

    #[test]
    fn load_reads_resolves_and_reports_files() {
        let dir =
            std::env::temp_dir().join(format!("blinn-phong-scene-test-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();

        let good = dir.join("good.toml");
        std::fs::write(&good, "[[object]]\nmesh = \"../m/x.obj\"\n").unwrap();
        let s = Scene::load(&good).unwrap();
        assert!(s.base_dir.is_absolute());
        assert_eq!(s.objects[0].shape, Shape::Mesh(dir.join("../m/x.obj")));

        let bad = dir.join("latin1.toml");
        std::fs::write(&bad, b"# caf\xe9\n[[object]]\n").unwrap();
        match Scene::load(&bad) {
            Err(Error::Scene { path, message }) => {
                assert_eq!(path, bad);
                assert!(
                    message.contains("UTF-8") && message.contains("line 1, column 6"),
                    "{message}"
                );
            }
            other => panic!("expected Error::Scene, got {other:?}"),
        }

        let missing = dir.join("missing.toml");
        match Scene::load(&missing) {
            Err(e @ Error::Io { .. }) => assert!(e.to_string().contains("missing.toml"), "{e}"),
            other => panic!("expected Error::Io, got {other:?}"),
        }

        let unknown = dir.join("unknown.toml");
        std::fs::write(&unknown, "[render]\nfoo = 1\n").unwrap();
        let e = Scene::load(&unknown).unwrap_err().to_string();
        assert!(
            e.contains("unknown.toml") && e.contains("`foo`") && !e.contains('\n'),
            "{e}"
        );

        std::fs::remove_dir_all(&dir).unwrap();
    }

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
    fn material_precedence_is_scene_then_mtl_then_default() {
        let scene = Material {
            ambient: Some([0.1; 3]),
            diffuse: None,
            specular: None,
            shininess: Some(8.0),
            texture: None,
            emission: None,
            back: None,
        };
        let mtl = MtlValues {
            ambient: Some([0.9; 3]),
            diffuse: Some([0.5; 3]),
            specular: None,
            shininess: Some(100.0),
            texture: Some(PathBuf::from("/m/kd.png")),
        };
        let r = scene.resolve(Some(&mtl));
        assert_eq!(r.ambient, [0.1; 3]); // scene
        assert_eq!(r.diffuse, [0.5; 3]); // mtl
        assert_eq!(r.specular, [1.0; 3]); // default
        assert_eq!(r.shininess, 8.0); // scene
        assert_eq!(r.texture, Some(PathBuf::from("/m/kd.png"))); // mtl

        let r = scene.resolve(None);
        assert_eq!(
            (r.ambient, r.diffuse, r.specular, r.shininess),
            ([0.1; 3], [1.0; 3], [1.0; 3], 8.0)
        );
        assert_eq!(r.texture, None);

        let with_tex = Material {
            texture: Some(PathBuf::from("/s/t.png")),
            ..Material::default()
        };
        let r = with_tex.resolve(Some(&mtl));
        assert_eq!(r.texture, Some(PathBuf::from("/s/t.png")));
        assert_eq!(r.shininess, 100.0);

        assert_eq!(
            Material::default().resolve(None),
            ResolvedMaterial {
                ambient: [1.0; 3],
                diffuse: [1.0; 3],
                specular: [1.0; 3],
                shininess: 64.0,
                texture: None,
                emission: [0.0; 3],
                back: FaceMaterial {
                    ambient: [1.0; 3],
                    diffuse: [1.0; 3],
                    specular: [1.0; 3],
                    emission: [0.0; 3],
                    shininess: 64.0,
                },
            }
        );
    }

    #[test]
    fn every_error_message_is_one_line() {
        let cases = [
            "[output\n".to_string(),
            "x = \"unterminated\n".into(),
            "[render]\nshading = 3\n".into(),
            "[[light]]\ntype = \"point\"\ndirection = [1.0, 0.0, 0.0]\n".into(),
            format!("[camera]\nfar = -inf\n{CUBE}"),
            "[[object]]\n".into(),
            format!("{CUBE}[object.material]\ntexture = \"\"\n"),
        ];
        for text in cases {
            let s = error(&text);
            assert!(
                s.starts_with("/scenes/test.toml: line ") || s.contains(": must"),
                "{s}"
            );
        }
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

    #[test]
    fn fixed_function_keys_parse() {
        let text = "[render]\nshaders = \"fixed-function\"\n\
            [lighting]\nglobal_ambient = [0.1, 0.2, 0.3]\nlocal_viewer = true\n\
            two_sided = true\nseparate_specular = true\nnormals = \"rescale\"\n\
            [[light]]\nattenuation = [0.5, 0.25, 0.125]\nspot_direction = [0.0, -1.0, 0.0]\n\
            spot_exponent = 10.0\nspot_cutoff_deg = 45.0\n[[light]]\ntype = \"directional\"\n\
            [[object]]\nprimitive = \"cube\"\n[object.material]\ndiffuse = [0.5, 0.5, 0.5]\n\
            shininess = 16.0\nemission = [0.1, 0.0, 0.0]\n\
            [object.material.back]\ndiffuse = [0.0, 0.0, 1.0]\nshininess = 4.0\n";
        let s = parse(text).unwrap();
        assert_eq!(
            s.lighting,
            Lighting {
                global_ambient: Some([0.1, 0.2, 0.3]),
                local_viewer: Some(true),
                two_sided: true,
                separate_specular: Some(true),
                normals: Some(NormalMode::Rescale),
            }
        );
        let l = &s.lights[0];
        assert_eq!(
            (
                l.attenuation,
                l.spot_direction,
                l.spot_exponent,
                l.spot_cutoff_deg
            ),
            ([0.5, 0.25, 0.125], [0.0, -1.0, 0.0], 10.0, 45.0)
        );
        assert!(l.is_spot() && l.is_attenuated());
        let d = &s.lights[1];
        assert!(!d.is_spot() && !d.is_attenuated() && d.is_directional());
        let m = s.objects[0].material.resolve(None);
        assert_eq!(m.emission, [0.1, 0.0, 0.0]);
        // Unset back values are the front's.
        assert_eq!(
            m.back,
            FaceMaterial {
                ambient: [1.0; 3],
                diffuse: [0.0, 0.0, 1.0],
                specular: [1.0; 3],
                emission: [0.1, 0.0, 0.0],
                shininess: 4.0,
            }
        );
    }

    #[test]
    fn fixed_function_keys_are_checked() {
        let m = scene_message(&format!("[lighting]\nlocalviewer = true\n{CUBE}"));
        assert!(
            m.contains("`localviewer`") && m.contains("`local_viewer`"),
            "{m}"
        );
        let m = scene_message(&format!("[lighting]\nnormals = \"unit\"\n{CUBE}"));
        assert!(m.contains("`normalize`") && m.contains("`rescale`"), "{m}");
        let m = scene_message(&format!(
            "{CUBE}[object.material.back]\ntexture = \"t.png\"\n"
        ));
        assert!(m.contains("unknown field `texture`"), "{m}");
        let cases = [
            (
                "[lighting]\nglobal_ambient = [0.0, -0.1, 0.0]\n",
                "lighting.global_ambient",
            ),
            (
                "[[light]]\nattenuation = [nan, 0.0, 0.0]\n",
                "light[0].attenuation",
            ),
            ("[[light]]\nspot_exponent = inf\n", "light[0].spot_exponent"),
        ];
        for (text, key) in cases {
            assert_eq!(invalid_what(&format!("{text}{CUBE}")).0, key, "{text}");
        }
        let (what, _) = invalid_what(&format!(
            "{CUBE}[object.material]\nemission = [-1.0, 0.0, 0.0]\n"
        ));
        assert_eq!(what, "object[0].material.emission");
        let (what, _) = invalid_what(&format!("{CUBE}[object.material.back]\nshininess = -2.0\n"));
        assert_eq!(what, "object[0].material.back.shininess");
    }

    #[test]
    fn bundled_default_parses() {
        let s = Scene::bundled_default();
        assert_eq!(s.objects.len(), 1);
        assert_eq!(s.objects[0].shape, Shape::Bunny);
        assert_eq!(s.camera.eye, [0.0, 0.0, 3.0]);
        assert_eq!(s.lights.len(), 1);
        assert_eq!(
            s.lights[0],
            Light::point([2.0; 3]).with_intensities([0.1; 3], [1.0; 3], [1.0; 3])
        );
        let m = s.objects[0].material.resolve(None);
        assert_eq!(m.diffuse, [0.75, 0.7, 0.65]);
        assert_eq!(m.specular, [0.6; 3]);
        assert_eq!(m.shininess, 64.0);
        assert_eq!(s.output, Output::default());
        assert_eq!(s.render, RenderOptions::default());
    }
}
