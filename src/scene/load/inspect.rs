//! What a model file holds, without rendering it (`blinn-phong info MODEL`): its parts,
//! triangles, materials, textures found and missing, bounds, the up axis `render` decides for it,
//! the loader's warnings, and what the format tells beyond that (glTF's nodes, extensions...).

use std::path::{Path, PathBuf};

use glam::{DMat4, DVec3};

use crate::error::Result;
use crate::scene::drawn::Drawn;
use crate::scene::load::{DEFAULT_MAX_TRIANGLES, load_mesh_file};
use crate::scene::up::{self, Convention, UpAxis, UpDecision};
use crate::scene::warnings::WarningKind;
use crate::scene::{MeshNormals, mesh};

/// One part of a model, as loaded.
#[derive(Clone, Debug)]
pub(crate) struct PartReport {
    /// The part's label (`file:part`).
    pub name: String,
    /// Its triangles.
    pub triangles: usize,
    /// Its points, when it is a point cloud (drawn as points; no triangles then).
    pub points: usize,
    /// Its vertices (after merging each distinct position/normal/texcoord combination).
    pub vertices: usize,
    /// Whether it has texcoords.
    pub texcoords: bool,
    /// The name of the material its faces use, if any.
    pub material: Option<String>,
}

/// A texture a material names, and whether it loads.
#[derive(Clone, Debug)]
pub(crate) struct TextureReport {
    /// The path the material names, resolved.
    pub path: PathBuf,
    /// `None` when it loads; else why not (missing, not an image, too large).
    pub problem: Option<String>,
}

/// What [`inspect`] found.
#[derive(Clone, Debug)]
pub(crate) struct ModelReport {
    /// The parts in file order.
    pub parts: Vec<PartReport>,
    /// The distinct material names, in order of first use.
    pub materials: Vec<String>,
    /// The distinct textures the materials name.
    pub textures: Vec<TextureReport>,
    /// The bounds `(min, max)` of every vertex, in the file's coordinates.
    pub bounds: (DVec3, DVec3),
    /// The up axis `render --mesh` decides for it (`--up auto`), and why.
    pub up: UpDecision,
    /// What the loader skipped or guessed, one line per kind.
    pub warnings: Vec<String>,
    /// What the format tells beyond its parts, as `key: value` lines (glTF: nodes,
    /// primitives by mode, images, cameras, lights, extensions read and ignored).
    pub format: Vec<String>,
}

impl ModelReport {
    /// Triangles over all parts.
    pub(crate) fn triangles(&self) -> usize {
        self.parts.iter().map(|p| p.triangles).sum()
    }

    /// Points over all parts (those of point clouds).
    pub(crate) fn points(&self) -> usize {
        self.parts.iter().map(|p| p.points).sum()
    }
}

/// Loads the model at `path` as a scene would (the same loaders, the same triangle budget)
/// and reports what it holds. A file a scene could not load is the same error here.
pub(crate) fn inspect(path: &Path) -> Result<ModelReport> {
    let loaded = load_mesh_file(path, DEFAULT_MAX_TRIANGLES, MeshNormals::Auto)?;
    let mut report = ModelReport {
        parts: Vec::new(),
        materials: Vec::new(),
        textures: Vec::new(),
        bounds: (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY)),
        up: UpDecision {
            axis: UpAxis::Y,
            reason: String::new(),
        },
        warnings: loaded.warnings.0.iter().map(|w| w.to_string()).collect(),
        format: Vec::new(),
    };
    let head =
        crate::files::BoundedFile::open(path, crate::files::MAX_MESH_FILE_BYTES)?.head(4096)?;
    if mesh::gltf::is_gltf(path, &head) {
        let bytes = crate::files::read_bounded(path, crate::files::MAX_MESH_FILE_BYTES)?;
        report.format =
            mesh::gltf::facts::describe(&bytes).map_err(|e| mesh::file_error(path, e))?;
    }
    for part in &loaded.parts {
        let (lo, hi) = part.mesh.bounds();
        report.bounds.0 = report.bounds.0.min(part.origin + lo.as_dvec3());
        report.bounds.1 = report.bounds.1.max(part.origin + hi.as_dvec3());
        let material = part.material.as_ref();
        if let Some(m) = material
            && !report.materials.contains(&m.name)
        {
            report.materials.push(m.name.clone());
        }
        if let Some(t) = material.and_then(|m| m.diffuse_texture.as_ref())
            && !report.textures.iter().any(|r| &r.path == t)
        {
            let problem = mesh::load_texture(t).err().map(|e| e.to_string());
            report.textures.push(TextureReport {
                path: t.to_path_buf(),
                problem,
            });
        }
        // A texture the loader decoded itself (a glTF image) was found: it loaded.
        if let Some(t) = material.and_then(|m| m.image.as_ref())
            && !report
                .textures
                .iter()
                .any(|r| r.path.as_os_str() == t.name.as_str())
        {
            report.textures.push(TextureReport {
                path: PathBuf::from(&t.name),
                problem: None,
            });
        }
        report.parts.push(PartReport {
            name: part.name.clone(),
            triangles: part.mesh.triangle_count(),
            points: part.mesh.point_count(),
            vertices: part.mesh.positions.len(),
            texcoords: part.mesh.texcoords.is_some(),
            material: material.map(|m| m.name.clone()),
        });
    }
    let missing = report.textures.iter().filter(|t| t.problem.is_some());
    if missing.clone().count() > 0 {
        report.warnings.push(format!(
            "{} texture(s) cannot be loaded (a scene with this model is refused until they can)",
            missing.count()
        ));
    }
    // The loader leaves a texture it cannot find out (drawn untextured) with a warning:
    // count those among the missing ones (the warning names the first such file).
    for w in loaded.warnings.0.iter() {
        if w.kind == WarningKind::MissingTexture {
            report.textures.push(TextureReport {
                path: PathBuf::from(&w.detail),
                problem: Some(format!(
                    "not found; drawn untextured ({} material(s) in all)",
                    w.count
                )),
            });
        }
    }
    let drawn = Drawn::new(
        loaded
            .parts
            .iter()
            .map(|p| (&p.mesh, DMat4::from_translation(p.origin))),
    );
    if let Some(up) = up::decide(&drawn, Convention::of_path(path)) {
        report.up = up;
    }
    Ok(report)
}
