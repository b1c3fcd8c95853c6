//! A scene with its files loaded: meshes, materials and textures, ready for any backend.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use glam::DMat4;

mod material;

pub(crate) use material::{FaceMaterial, ResolvedMaterial};

use crate::error::{Error, Result};
use crate::scene::mesh::{self, Mesh, MeshFile, MeshPart, primitives};
use crate::scene::warnings::Warnings;
use crate::scene::{MeshNormals, Scene, Shape};

/// The bundled Stanford bunny (see `assets/README.md` for its source and terms).
const BUNNY_OBJ: &str = include_str!("../../../assets/models/bunny.obj");

/// The largest mesh a scene may load, in triangles (guards memory on malformed input).
pub(crate) const DEFAULT_MAX_TRIANGLES: usize = 20_000_000;

/// One drawable: a mesh, its material and texture, and its model matrix.
#[derive(Clone, Debug)]
pub(crate) struct LoadedObject {
    /// The object's label in messages (file and part name, or primitive).
    pub label: String,
    /// The index of the scene object (`scene.objects`) it came from; the parts of one OBJ
    /// share it.
    pub source: usize,
    /// The mesh in object space.
    pub mesh: Arc<Mesh>,
    /// Material after applying scene > MTL > default precedence.
    pub material: ResolvedMaterial,
    /// The diffuse texture, when the material has one (rows top-first as decoded).
    pub texture: Option<Arc<image::RgbaImage>>,
    /// The model matrix, composed in f64.
    pub model: DMat4,
}

/// A scene whose meshes and textures are in memory.
#[derive(Clone, Debug)]
pub struct LoadedScene {
    /// The description the objects came from.
    pub scene: Scene,
    /// Every object (an OBJ with several parts gives several).
    pub(crate) objects: Vec<LoadedObject>,
    /// What the mesh loaders skipped or guessed (empty under `[import] strict`, where a
    /// warning is an error).
    pub warnings: Warnings,
}

impl LoadedScene {
    /// Loads every mesh and texture the scene names.
    ///
    /// All objects together are held to 20 million triangles (`DEFAULT_MAX_TRIANGLES`); a primitive's count is
    /// known from its parameters and checked before it is built. What a loader skipped or
    /// guessed is kept in [`LoadedScene::warnings`]; with `[import] strict` the first
    /// warning is an [`Error::Mesh`] instead.
    pub fn load(scene: Scene) -> Result<Self> {
        let mut budget = DEFAULT_MAX_TRIANGLES;
        let mut objects = Vec::new();
        let mut warnings = Warnings::default();
        for (source, object) in scene.objects.iter().enumerate() {
            let file = load_shape(&object.shape, budget, scene.import.normals)?;
            let parts = file.parts;
            warnings.extend(file.warnings);
            if scene.import.strict
                && let Some(w) = warnings.0.first()
            {
                let text = w.to_string();
                let prefix = format!("{}: ", w.file.display());
                let what = text.strip_prefix(&prefix).unwrap_or(&text);
                return Err(Error::Mesh {
                    path: w.file.clone(),
                    message: format!(
                        "{what} (refused: [import] strict / --strict turns warnings into errors)"
                    ),
                });
            }
            budget -= parts.iter().map(|p| p.mesh.triangle_count()).sum::<usize>();
            let model = object.model_matrix_f64();
            for mut part in parts {
                // `[import] vertex_colors = false`: the material's colours, on every backend.
                if !scene.import.vertex_colors {
                    part.mesh.colors = None;
                }
                let material = object.material.resolve(part.material.as_ref());
                material::check_material(&part.name, &material)?;
                let texture = match &material.texture {
                    Some(path) => Some(Arc::new(mesh::load_texture(path)?)),
                    None => None,
                };
                objects.push(LoadedObject {
                    label: part.name,
                    source,
                    mesh: Arc::new(part.mesh),
                    material,
                    texture,
                    // The part's positions are relative to its file's local origin.
                    model: model * DMat4::from_translation(part.origin),
                });
            }
        }
        Ok(LoadedScene {
            scene,
            objects,
            warnings,
        })
    }

    /// The same scene moved by `offset` (see [`Scene::translated`]); meshes and textures are
    /// shared, each model matrix gets `T(offset)` in front, in f64.
    pub fn translated(&self, offset: glam::DVec3) -> Result<Self> {
        let scene = self.scene.translated(offset)?;
        let shift = DMat4::from_translation(offset);
        let objects = self
            .objects
            .iter()
            .map(|o| LoadedObject {
                model: shift * o.model,
                ..o.clone()
            })
            .collect();
        Ok(LoadedScene {
            scene,
            objects,
            warnings: self.warnings.clone(),
        })
    }

    /// Total triangles over all objects.
    pub fn triangle_count(&self) -> usize {
        self.objects.iter().map(|o| o.mesh.triangle_count()).sum()
    }
}

/// The triangles a primitive will have (None for meshes: counted while loading).
fn primitive_triangles(shape: &Shape) -> Option<usize> {
    let n = |v: u32| v as usize;
    match *shape {
        Shape::Sphere { segments, rings } => Some(n(segments) * (2 * n(rings)).saturating_sub(2)),
        Shape::Cube => Some(12),
        Shape::Plane { segments } => Some(2 * n(segments) * n(segments)),
        Shape::Torus {
            segments, rings, ..
        } => Some(2 * n(segments) * n(rings)),
        Shape::Mesh(_) | Shape::Bunny => None,
    }
}

/// Loads or builds `shape`, refusing it when it has more than `budget` triangles.
fn load_shape(shape: &Shape, budget: usize, normals: MeshNormals) -> Result<MeshFile> {
    if let Some(t) = primitive_triangles(shape).filter(|t| *t > budget) {
        return Err(Error::invalid(
            shape.describe(),
            format!(
                "{t} triangles exceed the limit of {budget} left of {DEFAULT_MAX_TRIANGLES} for the whole scene"
            ),
        ));
    }
    let single = |name: &str, mesh: Mesh| MeshFile {
        parts: vec![MeshPart {
            name: name.to_owned(),
            mesh,
            material: None,
            origin: glam::DVec3::ZERO,
        }],
        warnings: Warnings::default(),
    };
    Ok(match shape {
        Shape::Mesh(path) => load_mesh_file(path, budget, normals)?,
        Shape::Bunny => mesh::load_obj_str("bunny (bundled)", BUNNY_OBJ, budget)?,
        Shape::Sphere { segments, rings } => {
            single("sphere", primitives::sphere(*segments, *rings)?)
        }
        Shape::Cube => single("cube", primitives::cube()),
        Shape::Plane { segments } => single("plane", primitives::plane(*segments)?),
        Shape::Torus {
            major_radius,
            minor_radius,
            segments,
            rings,
        } => single(
            "torus",
            primitives::torus(*major_radius, *minor_radius, *segments, *rings)?,
        ),
    })
}

fn load_mesh_file(path: &Path, budget: usize, normals: MeshNormals) -> Result<MeshFile> {
    let mut loaded = mesh::load_mesh_file(path, budget, normals)?;
    let file = path.file_name().map(PathBuf::from).unwrap_or_default();
    for p in &mut loaded.parts {
        p.name = format!("{}:{}", file.display(), p.name);
    }
    Ok(loaded)
}
