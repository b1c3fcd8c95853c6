//! The scene file as written: the serde layer that reads TOML, keeps the positions of the
//! keys that need them, and resolves what it read into a [`Scene`] (defaults filled in,
//! paths resolved, keys that do not fit their table or shape named with their line and
//! column). Range checks are [`validate`](super::validate)'s.

use std::ops::Range;
use std::path::{Path, PathBuf};

use serde::Deserialize;
use toml::Spanned;

use crate::error::{Error, Result};
use crate::scene::schema::{
    DEFAULT_ATTENUATION, DEFAULT_LIGHT_AMBIENT, DEFAULT_LIGHT_DIRECTION, DEFAULT_LIGHT_POSITION,
    DEFAULT_SPOT_DIRECTION, NO_CONE,
};
use crate::scene::{
    Camera, Import, Light, LightSource, Lighting, Limits, Material, Object, Output, RenderOptions,
    Scene, Shape, View,
};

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
        self.check_parameters(span, &err)?;
        let shape = self.shape(base_dir, &err)?;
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
            fallback_material: None,
        })
    }

    /// Refuses an object with neither or both of `mesh` and `primitive`, or with a
    /// parameter its shape does not take; `span` is the object's table.
    fn check_parameters(
        &self,
        span: Range<usize>,
        err: &impl Fn(Range<usize>, String) -> Error,
    ) -> Result<()> {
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
        Ok(())
    }

    /// The shape `mesh` or `primitive` names, with the primitive's parameters or their
    /// defaults ([`RawObject::check_parameters`] has run).
    fn shape(
        &self,
        base_dir: &Path,
        err: &impl Fn(Range<usize>, String) -> Error,
    ) -> Result<Shape> {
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
        Ok(shape)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::lighting::Origin;
    use crate::scene::tests::{CUBE, parse, scene_message};
    use crate::scene::{FaceMaterial, NormalMode};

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
        // The tutorial set's exactly one light is the set's refusal (pipeline::tutorial).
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
