//! What a model file holds, without rendering it (`blinn-phong info MODEL`): its parts,
//! triangles, materials, textures found and missing, bounds, a guess at its up axis, and
//! the loader's warnings.

use std::path::{Path, PathBuf};

use glam::DVec3;

use crate::error::Result;
use crate::scene::load::{DEFAULT_MAX_TRIANGLES, load_mesh_file};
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

/// The up axis a model probably has, and why.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct UpGuess {
    /// The axis, `+y` or `+z`.
    pub axis: &'static str,
    /// Why: what the guess rests on.
    pub reason: String,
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
    /// The up-axis guess.
    pub up: UpGuess,
    /// What the loader skipped or guessed, one line per kind.
    pub warnings: Vec<String>,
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
    let loaded = load_mesh_file(path, DEFAULT_MAX_TRIANGLES, MeshNormals::File)?;
    let mut report = ModelReport {
        parts: Vec::new(),
        materials: Vec::new(),
        textures: Vec::new(),
        bounds: (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY)),
        up: UpGuess {
            axis: "+y",
            reason: String::new(),
        },
        warnings: loaded.warnings.0.iter().map(|w| w.to_string()).collect(),
    };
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
    report.up = guess_up(path, report.bounds);
    Ok(report)
}

/// The model's probable up axis: the one of Y and Z along which the model is flat (under a
/// quarter of its largest extent, the other not: a plate, rim and all, lies on its floor);
/// else the one of them whose lowest vertex is at 0 while the other's is not (a model
/// resting on its ground plane); else the format's convention: STL files come from CAD
/// programs, which are Z-up; OBJ and PLY files are mostly Y-up.
pub(crate) fn guess_up(path: &Path, (lo, hi): (DVec3, DVec3)) -> UpGuess {
    let extent = hi - lo;
    let size = extent.max_element().max(f64::MIN_POSITIVE);
    let flat = |v: f64| v < 0.25 * size;
    let rests = |v: f64| v.abs() <= 1e-3 * size;
    let stl = path
        .extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("stl"));
    let (axis, reason) = match (flat(extent.y), flat(extent.z)) {
        (true, false) => ("+y", "it is flat along Y (it lies in the XZ plane)"),
        (false, true) => ("+z", "it is flat along Z (it lies in the XY plane)"),
        _ => match (rests(lo.y), rests(lo.z)) {
            (true, false) => ("+y", "its lowest Y is 0 (it rests on the XZ plane)"),
            (false, true) => ("+z", "its lowest Z is 0 (it rests on the XY plane)"),
            _ if stl => ("+z", "STL files are Z-up by convention (CAD)"),
            _ => ("+y", "OBJ and PLY files are Y-up by convention"),
        },
    };
    UpGuess {
        axis,
        reason: reason.into(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_up_guess_takes_flatness_then_a_ground_plane_then_the_format() {
        let b = |lo: [f64; 3], hi: [f64; 3]| (DVec3::from(lo), DVec3::from(hi));
        let obj = Path::new("m.obj");
        let stl = Path::new("m.STL");
        let g = guess_up(obj, b([-1.0, -1.0, 0.0], [1.0, 1.0, 5.0]));
        assert_eq!(g.axis, "+z", "{g:?}");
        let g = guess_up(stl, b([-1.0, 0.0, -1.0], [1.0, 5.0, 1.0]));
        assert_eq!(g.axis, "+y", "{g:?}");
        assert_eq!(guess_up(stl, b([-1.0; 3], [1.0; 3])).axis, "+z");
        assert_eq!(guess_up(obj, b([-1.0; 3], [1.0; 3])).axis, "+y");
        assert_eq!(guess_up(obj, b([0.0; 3], [1.0; 3])).axis, "+y");
        let g = guess_up(obj, b([-5.0, -5.0, -3.0], [5.0, 5.0, -2.0]));
        assert_eq!(g.axis, "+z", "a plate in XY: {g:?}");
    }
}
