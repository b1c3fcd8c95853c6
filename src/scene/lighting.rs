//! The tutorial's models as types: where lighting is evaluated (shading model), which
//! specular term is used (reflection model), and which shader family computes it.

use serde::{Deserialize, Serialize};

/// Where the lighting equation is evaluated.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "kebab-case")]
pub enum ShadingModel {
    /// Once per triangle: every point of a triangle has the same colour.
    Flat,
    /// Once per vertex, colour interpolated across the triangle.
    Gouraud,
    /// Once per fragment, from the interpolated normal.
    Phong,
}

/// Which specular term the reflection model uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "kebab-case")]
pub enum ReflectionModel {
    /// `I_spec = clamp(V . R, 0, 1)^shininess`, `R = reflect(-L, N)`.
    Phong,
    /// `I_spec = clamp(N . H, 0, 1)^shininess`, `H = normalize(L + V)`.
    BlinnPhong,
}

/// Which family of shaders computes the lighting.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "kebab-case")]
pub enum ShaderSet {
    /// The tutorial's shaders, corrected only so that they compile and mean what the text says.
    Tutorial,
    /// Per-fragment L and V, guarded normalization, clamped terms, several lights.
    Corrected,
    /// The fixed-function pipeline's lighting equation (OpenGL 2.1, section 2.14.1) in eye
    /// space, as Mesa computes it: emission, global ambient, point, directional and spot
    /// lights with attenuation, local or infinite viewer, single or separate specular colour,
    /// two-sided lighting, per-vertex clamping (see `glsl/fixed-function/lighting.glsl`).
    FixedFunction,
}

/// How flat shading obtains one normal per triangle (the tutorial names both ways).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "kebab-case")]
pub enum FlatMethod {
    /// Vertices are duplicated per triangle and carry the face normal; the vertex shader lights.
    Duplicate,
    /// A geometry shader computes the face normal and the lighting on the fly.
    Geometry,
}

/// Where the coordinates the shaders receive have their origin (`render.origin`).
///
/// The scene is described in world space, in f64. With [`Origin::Camera`] every matrix and
/// position is composed in f64 on the CPU and sent relative to the camera (`u_modelMat` =
/// T(-eye) * model, a view matrix without translation, `u_cameraPosition` = 0, light
/// positions minus the eye), so what reaches f32 is small near the camera wherever the
/// scene is. [`Origin::World`] sends world coordinates as the tutorial does; far from the
/// world origin f32 rounds them (see STABILITY.md for the offsets each set holds).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "kebab-case")]
pub enum Origin {
    /// Camera-relative coordinates (the default).
    Camera,
    /// World coordinates, as the tutorial sends them.
    World,
}

/// Which components of the Blinn-Phong sum are lit (`render.terms`), to follow the
/// tutorial's sections one at a time: the ambient term alone, ambient plus diffuse, or all
/// three. Only the tutorial set draws anything but [`Terms::All`] (its `NO_DIFFUSE` and
/// `NO_SPECULAR` defines); the other sets refuse it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "kebab-case")]
pub enum Terms {
    /// `K_amb M_amb I_amb` alone.
    Ambient,
    /// The ambient and diffuse terms.
    AmbientDiffuse,
    /// Ambient, diffuse and specular (the default).
    All,
}

impl Terms {
    /// Whether the diffuse term is lit.
    pub fn diffuse(self) -> bool {
        self != Terms::Ambient
    }

    /// Whether the specular term is lit.
    pub fn specular(self) -> bool {
        self == Terms::All
    }
}

macro_rules! display_as_kebab {
    ($($t:ty),*) => {$(
        impl std::fmt::Display for $t {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                let v = clap::ValueEnum::to_possible_value(self).expect("no skipped variants");
                f.write_str(v.get_name())
            }
        }
    )*};
}
display_as_kebab!(
    ShadingModel,
    ReflectionModel,
    ShaderSet,
    FlatMethod,
    Origin,
    Terms
);
