//! The light tables: `[lighting]` ([`Lighting`], with [`NormalMode`]), the fixed-function
//! light model, and each `[[light]]` ([`Light`], placed by [`LightSource`]), with OpenGL's
//! defaults, which `raw/light.rs` fills in where a scene leaves a key out.

use serde::Deserialize;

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

pub(in crate::scene) const DEFAULT_ATTENUATION: [f32; 3] = [1.0, 0.0, 0.0];
pub(in crate::scene) const DEFAULT_SPOT_DIRECTION: [f32; 3] = [0.0, 0.0, -1.0];
pub(in crate::scene) const NO_CONE: f32 = 180.0;
pub(in crate::scene) const DEFAULT_LIGHT_AMBIENT: [f32; 3] = [0.2; 3];
pub(in crate::scene) const DEFAULT_LIGHT_POSITION: [f64; 3] = [2.0, 2.0, 2.0];
pub(in crate::scene) const DEFAULT_LIGHT_DIRECTION: [f32; 3] = [-1.0, -1.0, -1.0];

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::tests::{CUBE, parse};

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
