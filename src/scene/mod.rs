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
//! # fit = true                      # eye, target, near, far computed from the objects' bounds
//! # view = "three-quarter"          # with fit: front | back | left | right | top | bottom | iso
//!
//! [render]
//! shading = "phong"                 # flat | gouraud | phong
//! reflection = "blinn-phong"        # phong | blinn-phong
//! shaders = "corrected"             # tutorial | corrected | fixed-function
//! flat_method = "duplicate"         # duplicate | geometry
//! origin = "camera"                 # camera | world: what the shaders' coordinates are relative to
//! terms = "all"                     # ambient | ambient-diffuse | all (the tutorial set's steps)
//! point_size = 3.0                  # pixels, 1..=64: the side of a point cloud's squares
//!
//! [lighting]                        # the fixed-function light model (see below)
//! two_sided = false                 # GL_LIGHT_MODEL_TWO_SIDE
//! # global_ambient = [0.2, 0.2, 0.2]   # GL_LIGHT_MODEL_AMBIENT
//! # local_viewer = false              # GL_LIGHT_MODEL_LOCAL_VIEWER
//! # separate_specular = false         # GL_LIGHT_MODEL_COLOR_CONTROL = GL_SEPARATE_SPECULAR_COLOR
//! # normals = "none"                  # none | rescale | normalize (GL_RESCALE_NORMAL, GL_NORMALIZE)
//!
//! [import]                          # how mesh files are read
//! strict = false                    # true: a loader's first warning is an error (--strict)
//! normals = "file"                  # file | smooth | faceted (--normals)
//! vertex_colors = true              # false: ignore the files' vertex colours (see below)
//! camera = "scene"                  # scene | file: a glTF file's first camera (--camera)
//! lights = "scene"                  # scene | file: a glTF file's lights (--lights)
//!
//! [limits]
//! max_triangles = 20000000          # all objects together; up to 200000000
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
//! mesh = "../models/bunny.obj"      # OBJ, STL or PLY (found from the content), relative to the scene file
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
//! alpha_cutoff = 0.5                # u_alphaCutoff: cut out where the texture's alpha is below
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
//! # Vertex colours
//!
//! A mesh file's vertex colours (OBJ `v x y z r g b`, PLY `red green blue`) are the
//! per-vertex ambient and diffuse reflectance, in place of the material's `ambient` and
//! `diffuse` (specular, shininess, emission and the texture stay the material's): what
//! `glColorMaterial(GL_FRONT_AND_BACK, GL_AMBIENT_AND_DIFFUSE)` does, on both faces. The
//! `tutorial`, `corrected` and `fixed-function` shader sets and the legacy backend draw them
//! (the reference backend through each set's twin; flat shading takes the provoking, last,
//! vertex's colour, by both methods). `[import] vertex_colors = false` drops the colours
//! when the file is loaded, so that every backend draws the material's colours.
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
//! The `fixed-function` shader set and the legacy backend honour all of it. The corrected
//! set honours the lights' attenuation and spot cones and the material's emission (added
//! after texturing). The tutorial and corrected sets compute their own equations, which
//! have fixed answers to the other questions: no global ambient term, a local viewer (V
//! from the camera position, in world space), one-sided lighting (the corrected set lights
//! open surfaces on the side the camera sees), normals always normalized; the tutorial set
//! has no attenuation, no cone, no emission; the corrected set adds the specular term
//! after texturing (as `GL_SEPARATE_SPECULAR_COLOR`), the tutorial set textures it (as
//! `GL_SINGLE_COLOR`). So
//! the light-model keys whose OpenGL default differs from those answers (`global_ambient`,
//! `local_viewer`, `separate_specular`, `normals`) are optional: left out, each shader set
//! keeps its own behaviour (OpenGL's default for `fixed-function`); given, a set that cannot
//! honour the value refuses the scene with an error naming the key. Every other key is
//! refused by those sets only at a value other than the default (`two_sided = true`; for
//! the tutorial set also an attenuation other than (1, 0, 0), a spot cutoff other than 180,
//! a nonzero emission).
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
//!
//! # Where the code is
//!
//! This file reads a scene ([`Scene::load`], [`Scene::from_toml_str`]). The types it
//! produces are in `schema/` (re-exported here); the serde layer that keeps each key's
//! line and column, and resolves defaults and paths, in `raw/`; the range checks in
//! `validate.rs` ([`Scene::validate`]). What only exists once the files are read (meshes,
//! resolved materials, textures) is [`load`]'s; the f64 frame uniforms are [`frame`]'s;
//! what a frame may leave out, [`skip`]'s.

pub(crate) mod drawn;
pub(crate) mod fit;
pub(crate) mod frame;
pub(crate) mod lighting;
pub(crate) mod load;
pub(crate) mod mesh;
mod raw;
mod schema;

/// A TOML error as one line with its line and column (the scene files' and the other TOML
/// files' messages).
pub(crate) use raw::condense_toml_error;
pub(crate) mod skip;
pub(crate) mod up;
mod validate;
pub(crate) mod warnings;

use std::path::Path;

pub use fit::View;
pub(crate) use load::{FaceMaterial, ResolvedMaterial};
pub use schema::{
    BackMaterial, Camera, DEFAULT_GLOBAL_AMBIENT, Import, Light, LightSource, Lighting, Limits,
    Material, MeshNormals, NormalMode, Object, Output, PointSize, RenderOptions, Scene, Shape,
    Source,
};
pub use warnings::{LoadWarning, WarningKind, Warnings};

use crate::error::{Error, Result};

/// The largest accepted magnitude of a position's coordinate. Beyond it even f64 spaces
/// points more than 1.2e-7 apart (f32's spacing at 1), so camera-relative rendering could no
/// longer promise a unit-sized object its detail.
pub(crate) const MAX_COORDINATE: f64 = 1e9;

/// The largest accepted output width or height, in pixels.
pub(crate) const MAX_SIZE: u32 = 16384;
/// The largest number of lights a scene may have.
pub const MAX_LIGHTS: usize = 8;
/// The largest accepted `[limits] max_triangles`: ten times the default (some 10 GB of
/// vertices).
pub(crate) const MAX_TRIANGLE_LIMIT: usize = 200_000_000;
/// The largest accepted `segments` or `rings` of a primitive.
pub(crate) const MAX_SEGMENTS: u32 = 4096;

/// The scene used when none is given: the bundled bunny under one white point light.
///
/// [`Scene::bundled_default`] parses this text.
pub const DEFAULT_SCENE_TOML: &str = include_str!("../../assets/scenes/default.toml");

/// The fixed-function pipeline's limit on shininess and spot exponents.
pub(crate) const MAX_FIXED_FUNCTION_EXPONENT: f32 = 128.0;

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
            let (line, column) = raw::line_column(prefix, prefix.len());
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
        let scene = raw::parse(text, base_dir, label)?;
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
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::scene::lighting::{FlatMethod, Origin, ShadingModel};
    use crate::scene::lighting::{ReflectionModel, ShaderSet};
    use std::path::PathBuf;

    pub(crate) fn parse(text: &str) -> Result<Scene> {
        Scene::from_toml_str(text, Path::new("/scenes"), Path::new("/scenes/test.toml"))
    }

    /// The error's message, checked to be one line.
    pub(crate) fn error(text: &str) -> String {
        let e = parse(text).expect_err("should be rejected");
        let s = e.to_string();
        assert!(!s.contains('\n'), "multi-line message: {s:?}");
        s
    }

    pub(crate) fn scene_message(text: &str) -> String {
        match parse(text) {
            Err(Error::Scene { path, message }) => {
                assert_eq!(path, Path::new("/scenes/test.toml"));
                assert!(!message.contains('\n'), "multi-line message: {message:?}");
                message
            }
            other => panic!("expected Error::Scene, got {other:?}"),
        }
    }

    pub(crate) fn invalid_what(text: &str) -> (String, String) {
        match parse(text) {
            Err(Error::Invalid { what, message }) => {
                assert!(!message.contains('\n'), "multi-line message: {message:?}");
                (what, message)
            }
            other => panic!("expected Error::Invalid, got {other:?}"),
        }
    }

    pub(crate) const CUBE: &str = "[[object]]\nprimitive = \"cube\"\n";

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
                far: 50.0,
                ..Camera::default()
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
                terms: crate::scene::lighting::Terms::All,
                specular_guard: true,
                point_size: PointSize::default(),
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
                alpha_cutoff: None,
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
                far: 100.0,
                ..Camera::default()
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
