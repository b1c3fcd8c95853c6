//! A `[[light]]` as written: [`RawLight`], its serde defaults (OpenGL's), and the check
//! that a point light gives no `direction` and a directional one no `position`, each
//! refusal naming the key's line and column, before it becomes a [`Light`].

use std::ops::Range;
use std::path::Path;

use serde::Deserialize;
use toml::Spanned;

use super::{at, ones};
use crate::error::Result;
use crate::scene::schema::{
    DEFAULT_ATTENUATION, DEFAULT_LIGHT_AMBIENT, DEFAULT_LIGHT_DIRECTION, DEFAULT_LIGHT_POSITION,
    DEFAULT_SPOT_DIRECTION, NO_CONE,
};
use crate::scene::{Light, LightSource};

#[derive(Clone, Copy, Default, Deserialize)]
#[serde(rename_all = "kebab-case")]
enum LightType {
    #[default]
    Point,
    Directional,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawLight {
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

impl RawLight {
    pub(super) fn resolve(self, text: &str, label: &Path, key: &str) -> Result<Light> {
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::tests::{CUBE, parse, scene_message};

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
        // The tutorial set's exactly one light is the set's refusal (pipeline::tutorial).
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
}
