//! The scene file as written: the serde layer that reads TOML, keeps the positions of the
//! keys that need them, and resolves what it read into a [`Scene`] (defaults filled in,
//! paths resolved, keys that do not fit their table or shape named with their line and
//! column). Range checks are [`validate`](super::validate)'s. A light's keys are checked
//! in `light.rs`, an object's in `object.rs`.

use std::ops::Range;
use std::path::Path;

use serde::Deserialize;
use toml::Spanned;

use crate::error::{Error, Result};
use crate::scene::{Camera, Import, Light, Lighting, Limits, Output, RenderOptions, Scene, View};

mod light;
mod object;

use light::RawLight;
use object::RawObject;

/// Parses scene text into a [`Scene`], unvalidated: syntax, unknown keys and wrong types
/// are [`Error::Scene`] with the line and column, as are keys that do not fit their light
/// or shape; `label` names the text in messages.
pub(super) fn parse(text: &str, base_dir: &Path, label: &Path) -> Result<Scene> {
    let raw: RawScene = toml::from_str(text).map_err(|e| Error::Scene {
        path: label.to_path_buf(),
        message: condense_toml_error(text, &e),
    })?;
    raw.resolve(text, base_dir, label)
}

/// 1-based line and column (in characters) of byte offset `at` in `text`.
pub(super) fn line_column(text: &str, at: usize) -> (usize, usize) {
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

pub(crate) fn condense_toml_error(text: &str, e: &toml::de::Error) -> String {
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
    camera: RawCamera,
    #[serde(default)]
    render: RenderOptions,
    #[serde(default)]
    lighting: Lighting,
    #[serde(default)]
    import: Import,
    #[serde(default)]
    limits: Limits,
    #[serde(default, rename = "light")]
    lights: Option<Vec<Spanned<RawLight>>>,
    #[serde(default, rename = "object")]
    objects: Vec<Spanned<RawObject>>,
}

/// `[camera]`: the keys a fitted camera computes are kept with their positions, so that
/// giving one with `fit = true` is named.
#[derive(Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawCamera {
    #[serde(default)]
    eye: Option<Spanned<[f64; 3]>>,
    #[serde(default)]
    target: Option<Spanned<[f64; 3]>>,
    #[serde(default)]
    up: Option<Spanned<RawUp>>,
    #[serde(default)]
    fovy_deg: Option<f32>,
    #[serde(default)]
    near: Option<Spanned<f32>>,
    #[serde(default)]
    far: Option<Spanned<f32>>,
    #[serde(default)]
    fit: bool,
    #[serde(default)]
    view: Option<Spanned<View>>,
}

/// `[camera] up`: a vector, or `"auto"`.
#[derive(Deserialize)]
#[serde(untagged)]
enum RawUp {
    Vector([f32; 3]),
    Word(String),
}

impl RawCamera {
    fn resolve(self, text: &str, label: &Path) -> Result<Camera> {
        let d = Camera::default();
        if self.fit {
            let computed = [
                ("eye", self.eye.as_ref().map(Spanned::span)),
                ("target", self.target.as_ref().map(Spanned::span)),
                ("near", self.near.as_ref().map(Spanned::span)),
                ("far", self.far.as_ref().map(Spanned::span)),
            ];
            if let Some((key, Some(span))) = computed.into_iter().find(|(_, s)| s.is_some()) {
                let message = format!(
                    "camera.{key}: a fitted camera (`fit = true`) computes `{key}` from the \
                     model's bounds; leave it out, or leave out `fit`"
                );
                return Err(at(text, label, span, message));
            }
        } else if let Some(v) = &self.view {
            let message = "camera.view: `view` places a fitted camera; add `fit = true` (or \
                           give `eye` and `target`)";
            return Err(at(text, label, v.span(), message.into()));
        }
        let (up, auto_up) = match self.up {
            None => (d.up, false),
            Some(u) => {
                let span = u.span();
                match u.into_inner() {
                    RawUp::Vector(v) => (v, false),
                    RawUp::Word(w) if w == "auto" && self.fit => (d.up, true),
                    RawUp::Word(w) if w == "auto" => {
                        let message = "camera.up: `\"auto\"` decides the up axis of a fitted \
                                       camera; add `fit = true` (or give the up vector)";
                        return Err(at(text, label, span, message.into()));
                    }
                    RawUp::Word(w) => {
                        let message =
                            format!("camera.up: expected [x, y, z] or \"auto\", got {w:?}");
                        return Err(at(text, label, span, message));
                    }
                }
            }
        };
        Ok(Camera {
            eye: self.eye.map_or(d.eye, Spanned::into_inner),
            target: self.target.map_or(d.target, Spanned::into_inner),
            up,
            auto_up,
            fovy_deg: self.fovy_deg.unwrap_or(d.fovy_deg),
            near: self.near.map_or(d.near, Spanned::into_inner),
            far: self.far.map_or(d.far, Spanned::into_inner),
            fit: self.fit,
            view: self.view.map_or(d.view, Spanned::into_inner),
        })
    }
}

fn ones() -> [f32; 3] {
    [1.0; 3]
}

impl RawScene {
    fn resolve(self, text: &str, base_dir: &Path, label: &Path) -> Result<Scene> {
        let default_lights = self.lights.is_none();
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
            camera: self.camera.resolve(text, label)?,
            render: self.render,
            lights,
            objects,
            lighting: self.lighting,
            import: self.import,
            base_dir: base_dir.to_path_buf(),
            limits: self.limits,
            default_lights,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::lighting::Origin;
    use crate::scene::tests::{CUBE, parse, scene_message};
    use crate::scene::{FaceMaterial, NormalMode};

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
}
