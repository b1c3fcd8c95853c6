//! An `[[object]]` as written: [`RawObject`] with its [`Primitive`], and the check that
//! its keys fit its shape (a mesh or one primitive, and only that primitive's parameters),
//! each refusal naming the key's line and column, before it becomes an [`Object`] with its
//! paths resolved against the scene file's directory.

use std::ops::Range;
use std::path::{Path, PathBuf};

use serde::Deserialize;
use toml::Spanned;

use super::{at, ones};
use crate::error::{Error, Result};
use crate::scene::{Material, Object, Shape};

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
pub(super) struct RawObject {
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

impl RawObject {
    pub(super) fn resolve(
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
    use crate::scene::Scene;
    use crate::scene::tests::{CUBE, parse, scene_message};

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
}
