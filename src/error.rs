//! The crate's error type: every failure a user can cause ends here, as one line.

use std::path::PathBuf;

use crate::scene::lighting::ShaderSet;

/// Everything that can go wrong between reading a scene and writing an image.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A file could not be read or written.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// What the operating system said.
        source: std::io::Error,
    },
    /// A scene file is not valid TOML or does not match the scene format.
    #[error("{}: {message}", path.display())]
    Scene {
        /// The scene file.
        path: PathBuf,
        /// What is wrong, with the key's name where there is one.
        message: String,
    },
    /// A value is outside the range where it means something.
    #[error("{what}: {message}")]
    Invalid {
        /// Which value (a scene key or a CLI flag).
        what: String,
        /// Why it is refused.
        message: String,
    },
    /// A mesh (OBJ/MTL) could not be loaded.
    #[error("{}: {message}", path.display())]
    Mesh {
        /// The mesh file.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// An image (texture) could not be decoded, or an output image not encoded.
    #[error("{}: {message}", path.display())]
    Image {
        /// The image file.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// EGL or a device is missing, or a context could not be created.
    #[error("{0}")]
    Context(String),
    /// A shader stage failed to compile or a program failed to link.
    #[error(transparent)]
    Shader(#[from] crate::gl::ShaderError),
    /// A program's active uniforms are not those its shader set declares for the variant.
    #[error(transparent)]
    Uniforms(#[from] crate::gl::UniformMismatch),
    /// Any other OpenGL failure (object creation, incomplete framebuffer, GL error).
    #[error("OpenGL: {0}")]
    Gl(String),
    /// A shader set or backend cannot draw what the scene asks for.
    #[error("{}{key}: {}{refusal}", file_prefix(.path), by_prefix(.by))]
    Refused {
        /// The scene key (or the loaded object and value) that is refused.
        key: String,
        /// Why.
        refusal: Refusal,
        /// The backend that refuses it, where it is a backend's limit rather than the set's.
        by: Option<&'static str>,
        /// The scene file, where the refusal was found on loading one.
        path: Option<PathBuf>,
    },
}

fn file_prefix(path: &Option<PathBuf>) -> String {
    path.as_ref()
        .map(|p| format!("{}: ", p.display()))
        .unwrap_or_default()
}

fn by_prefix(by: &Option<&'static str>) -> String {
    by.map(|b| format!("{b} backend: ")).unwrap_or_default()
}

/// Why a shader set or backend refuses a scene: one variant per reason. `Display` gives the
/// message the CLI prints after the key.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum Refusal {
    /// Fewer than one or more than `MAX_LIGHTS` lights.
    #[error("1 to {max} lights are supported, got {lights}")]
    LightCount {
        /// The scene's lights.
        lights: usize,
        /// The most the sets take.
        max: usize,
    },
    /// The tutorial set takes exactly one light.
    #[error(
        "the tutorial shader set takes exactly one light, the scene has {lights}; \
         use shaders = \"corrected\" (--shaders corrected)"
    )]
    TutorialLightCount {
        /// The scene's lights.
        lights: usize,
    },
    /// `lighting.global_ambient` on a set without it.
    #[error("{}", unsupported(.set, "has no global ambient term (GL_LIGHT_MODEL_AMBIENT)"))]
    GlobalAmbient {
        /// The refusing set.
        set: ShaderSet,
    },
    /// `lighting.local_viewer = false` on a set that always has a local viewer.
    #[error("{}", unsupported(.set, "always has a local viewer (V from the camera position), not an infinite one"))]
    InfiniteViewer {
        /// The refusing set.
        set: ShaderSet,
    },
    /// `lighting.two_sided` on a set that lights one side.
    #[error("{}", unsupported(.set, "lights one side only (no back material, no -N for back faces)"))]
    TwoSided {
        /// The refusing set.
        set: ShaderSet,
    },
    /// `render.terms` other than `all` on a set other than the tutorial's.
    #[error(
        "the {set} shader set lights all three terms; render.terms = \"{terms}\" is the tutorial set's (shaders = \"tutorial\", --shaders tutorial)"
    )]
    Terms {
        /// The refusing set.
        set: ShaderSet,
        /// The terms asked for.
        terms: crate::scene::lighting::Terms,
    },
    /// `render.specular_guard = false` on a set other than the tutorial's.
    #[error(
        "the {set} shader set lights the specular term only where N . L > 0; render.specular_guard = false is the tutorial set's (shaders = \"tutorial\", --shaders tutorial)"
    )]
    SpecularGuard {
        /// The refusing set.
        set: ShaderSet,
    },
    /// `lighting.separate_specular = true` on the tutorial set.
    #[error("{}", unsupported(.set, "textures the specular term too (GL_SINGLE_COLOR)"))]
    SeparateSpecular {
        /// The refusing set.
        set: ShaderSet,
    },
    /// `lighting.separate_specular = false` on the corrected set.
    #[error("{}", unsupported(.set, "adds the specular term after texturing (GL_SEPARATE_SPECULAR_COLOR)"))]
    SingleColor {
        /// The refusing set.
        set: ShaderSet,
    },
    /// `lighting.normals` other than `normalize` on a set that always normalizes.
    #[error("{}", unsupported(.set, &normals_why(.mode)))]
    NormalMode {
        /// The refusing set.
        set: ShaderSet,
        /// The mode asked for (its scene name).
        mode: &'static str,
    },
    /// A light's distance attenuation on a set without it.
    #[error("{}", drawn_by_corrected(.set, "has no distance attenuation (it takes [1.0, 0.0, 0.0])"))]
    Attenuation {
        /// The refusing set.
        set: ShaderSet,
    },
    /// A spot light on a set without them.
    #[error("{}", drawn_by_corrected(.set, "has no spot lights (it takes 180)"))]
    Spot {
        /// The refusing set.
        set: ShaderSet,
    },
    /// A material's emission on a set without it.
    #[error("{}", drawn_by_corrected(.set, "has no emission term"))]
    Emission {
        /// The refusing set.
        set: ShaderSet,
    },
    /// The Phong reflection model on the fixed-function pipeline.
    #[error(
        "the fixed-function pipeline's specular term is Blinn-Phong's (N . H); \
         use reflection = \"blinn-phong\""
    )]
    FixedReflection,
    /// A shininess or spot exponent outside the fixed-function pipeline's `0..=128`.
    #[error(
        "the fixed-function pipeline takes 0 to {max} (GL_MAX_SHININESS, GL_MAX_SPOT_EXPONENT), \
         got {value}"
    )]
    Exponent {
        /// The value given.
        value: f32,
        /// The limit.
        max: f32,
    },
    /// More lights than the fixed-function pipeline has.
    #[error(
        "the fixed-function pipeline takes 1 to {max} lights (GL_MAX_LIGHTS is 8 at least), \
         the scene has {lights}"
    )]
    FixedLightCount {
        /// The scene's lights.
        lights: usize,
        /// The most the set takes.
        max: usize,
    },
    /// More lights than this driver's fixed-function pipeline has.
    #[error(
        "this driver's fixed-function pipeline has {max} lights (GL_MAX_LIGHTS), the scene has \
         {lights}"
    )]
    DriverLightCount {
        /// The scene's lights.
        lights: usize,
        /// `GL_MAX_LIGHTS`.
        max: usize,
    },
    /// Per-fragment (Phong) shading on OpenGL's fixed-function pipeline.
    #[error(
        "the fixed-function pipeline lights per vertex: use shading = \"gouraud\" (GL_SMOOTH) \
         or \"flat\" (GL_FLAT)"
    )]
    PerFragment,
    /// The fixed-function set on a backend that does not have it.
    #[error(
        "the {backend} backend has no fixed-function shader set; use --backend gl, reference \
         or legacy"
    )]
    NoFixedFunction {
        /// The backend.
        backend: &'static str,
    },
    /// A point cloud without normals (drawn unlit) under a set that only lights.
    #[error(
        "the {set} shader set lights every point and this point cloud has no normals; use \
         shaders = \"corrected\" (--shaders corrected) or the legacy backend, which draw it \
         unlit"
    )]
    UnlitPoints {
        /// The set.
        set: ShaderSet,
    },
    /// A cut-out texture (alpha below 255, a cutoff above 0) where there is no alpha test.
    #[error(
        "{by} has no alpha test for a cut-out texture (a texture with alpha); use shaders = \
         \"corrected\" or \"fixed-function\" on the gl, reference or legacy backend, or set \
         alpha_cutoff = 0.0 in [object.material] to draw it opaque"
    )]
    CutOut {
        /// What refuses: `the tutorial shader set`, `the analytic backend`.
        by: &'static str,
    },
}

fn normals_why(mode: &str) -> String {
    format!("always normalizes normals, it cannot use normals = \"{mode}\"")
}

fn unsupported(set: &ShaderSet, why: &str) -> String {
    format!(
        "the {set} shader set {why}; use shaders = \"fixed-function\" (--shaders fixed-function) \
         or the legacy backend, or leave the key out"
    )
}

/// What the corrected and fixed-function sets draw and `set` (the tutorial's) does not.
fn drawn_by_corrected(set: &ShaderSet, why: &str) -> String {
    format!(
        "the {set} shader set {why}; use shaders = \"corrected\" (--shaders corrected) or \
         \"fixed-function\", or leave the key out"
    )
}

/// The crate's result type.
pub type Result<T, E = Error> = std::result::Result<T, E>;

impl Error {
    /// An I/O error on `path`.
    pub(crate) fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        Error::Io {
            path: path.into(),
            source,
        }
    }

    /// Names `path` in an out-of-range error found in that file (a scene's value).
    pub(crate) fn in_file(self, path: &std::path::Path) -> Self {
        match self {
            Error::Invalid { what, message } => Error::Scene {
                path: path.into(),
                message: format!("{what}: {message}"),
            },
            Error::Refused {
                key, refusal, by, ..
            } => Error::Refused {
                key,
                refusal,
                by,
                path: Some(path.into()),
            },
            other => other,
        }
    }

    /// A refusal of `key` for `refusal`'s reason.
    pub(crate) fn refused(key: impl Into<String>, refusal: Refusal) -> Self {
        Error::Refused {
            key: key.into(),
            refusal,
            by: None,
            path: None,
        }
    }

    /// Names the backend `name` in a refusal (a set's refusal met on a backend that draws
    /// with that set whatever the scene says).
    pub(crate) fn by_backend(self, name: &'static str) -> Self {
        match self {
            Error::Refused {
                key, refusal, path, ..
            } => Error::Refused {
                key,
                refusal,
                by: Some(name),
                path,
            },
            other => other,
        }
    }

    /// The refusal's reason, where this is one.
    pub fn refusal(&self) -> Option<&Refusal> {
        match self {
            Error::Refused { refusal, .. } => Some(refusal),
            _ => None,
        }
    }

    /// A value out of its meaningful range.
    pub(crate) fn invalid(what: impl Into<String>, message: impl Into<String>) -> Self {
        Error::Invalid {
            what: what.into(),
            message: message.into(),
        }
    }
}
