//! What a parser read ([`Parsed`]: the vertex attributes, the groups of triangles, the
//! warnings) made into the file's parts: one mesh per group with each distinct corner one
//! vertex, its material looked up in the libraries, or a point cloud for a file with
//! vertices and no faces. Both parsers end here.

use std::path::Path;

use glam::{DVec3, Vec2, Vec3};

use super::super::{Mesh, MeshFile, file_error, over_budget};
use super::faces::{Corner, Group};
use super::{MeshPart, mtl};
use crate::error::Result;
use crate::scene::warnings::{WarningKind, Warnings};

/// What a parser read, before the parts are built: every vertex attribute, the groups of
/// triangles, the warnings so far.
pub(super) struct Parsed<'a> {
    pub(super) label: &'a Path,
    pub(super) warnings: Warnings,
    pub(super) origin: Option<DVec3>,
    pub(super) positions: Vec<Vec3>,
    /// One per position when any `v` has a colour (`None` where one has not), else empty.
    pub(super) colors: Vec<Option<Vec3>>,
    pub(super) texcoords: Vec<Vec2>,
    pub(super) normals: Vec<Vec3>,
    pub(super) groups: Vec<Group>,
    pub(super) triangles: usize,
    pub(super) max_triangles: usize,
    /// `l`, `p` and free-form statements: geometry that is not drawn.
    pub(super) not_drawn: usize,
    /// The `p` statements among them (a file with no faces draws its vertices as points).
    pub(super) point_statements: usize,
    pub(super) libraries: mtl::Libraries,
}

impl Parsed<'_> {
    /// Builds the parts, resolving each `usemtl` against every library the file named.
    pub(super) fn finish(mut self) -> Result<MeshFile> {
        if self.triangles > self.max_triangles {
            return Err(over_budget(
                self.label,
                format_args!("{} triangles", self.triangles),
                self.max_triangles,
            ));
        }
        let invalid_faces = self
            .warnings
            .0
            .iter()
            .any(|w| w.kind == WarningKind::InvalidFace);
        if self.groups.is_empty()
            && !self.positions.is_empty()
            && self.not_drawn == self.point_statements
            && !invalid_faces
        {
            return self.point_cloud();
        }
        if self.groups.is_empty() {
            let message = if self.not_drawn > 0 {
                format!(
                    "no triangles: the file has only lines and points or free-form curves and \
                     surfaces ({} statements), which are not drawn",
                    self.not_drawn
                )
            } else if let Some(w) = self
                .warnings
                .0
                .iter()
                .find(|w| w.kind == WarningKind::InvalidFace)
            {
                format!(
                    "no triangles: {} invalid faces skipped (the first at line {}: {})",
                    w.count,
                    w.first_line.unwrap_or(0),
                    w.detail
                )
            } else {
                "no triangles (the file has no faces)".to_owned()
            };
            return Err(file_error(self.label, message));
        }
        let groups = std::mem::take(&mut self.groups);
        let mut first = vec![u32::MAX; self.positions.len()];
        let mut parts = Vec::with_capacity(groups.len());
        for g in groups {
            parts.push(self.part(g, &mut first)?);
        }
        Ok(MeshFile {
            parts,
            warnings: self.warnings,
            view: Default::default(),
        })
    }

    /// A file of vertices and no faces (nor lines or curves; `p` statements at most): a
    /// point cloud of every `v`, with the `vn` of the same number when there are as many
    /// `vn` as `v` (as MeshLab writes a point cloud), else no normals (drawn unlit), and
    /// the vertex colours. Its `p` statements draw nothing more (every vertex is a point
    /// already), so their warnings go.
    fn point_cloud(mut self) -> Result<MeshFile> {
        let n = self.positions.len();
        if n > self.max_triangles {
            return Err(over_budget(
                self.label,
                format_args!("{n} points"),
                self.max_triangles,
            ));
        }
        self.warnings
            .0
            .retain(|w| w.kind != WarningKind::LinesAndPoints);
        let normals = (self.normals.len() == n).then(|| std::mem::take(&mut self.normals));
        let colors = (!self.colors.is_empty()).then(|| {
            if self.colors.iter().any(Option::is_none) {
                let kind = WarningKind::PartialColors;
                self.warnings.add(self.label, kind, None, String::new);
            }
            self.colors.iter().map(|c| c.unwrap_or(Vec3::ONE)).collect()
        });
        let positions = std::mem::take(&mut self.positions);
        let mesh = Mesh::points(positions, normals, None, colors);
        mesh.validate(self.label)?;
        Ok(MeshFile {
            parts: vec![MeshPart {
                name: "points".to_owned(),
                mesh,
                material: None,
                origin: self.origin.unwrap_or(DVec3::ZERO),
            }],
            warnings: self.warnings,
            view: Default::default(),
        })
    }

    /// One group as a mesh: each distinct corner one vertex, in the order first used.
    /// `first` (one entry per position, all `u32::MAX`, and so again on return) holds the
    /// vertex made for the first corner seen with each position, so that a file whose
    /// corners are single-indexed (`f 1/1/1 ...`) needs no hashing at all.
    fn part(&mut self, g: Group, first: &mut [u32]) -> Result<MeshPart> {
        let mut others: rustc_hash::FxHashMap<Corner, u32> = Default::default();
        let mut corners: Vec<Corner> = Vec::new();
        let mut indices = Vec::with_capacity(g.corners.len());
        for c in &g.corners {
            let slot = &mut first[c.v as usize];
            let i = if *slot == u32::MAX {
                *slot = corners.len() as u32;
                corners.push(*c);
                *slot
            } else if corners[*slot as usize] == *c {
                *slot
            } else {
                *others.entry(*c).or_insert_with(|| {
                    corners.push(*c);
                    (corners.len() - 1) as u32
                })
            };
            indices.push(i);
        }
        for c in &corners {
            first[c.v as usize] = u32::MAX;
        }
        let all_vt = corners.iter().all(|c| c.vt().is_some());
        let any_vt = corners.iter().any(|c| c.vt().is_some());
        let all_vn = corners.iter().all(|c| c.vn().is_some());
        let any_vn = corners.iter().any(|c| c.vn().is_some());
        if (any_vt && !all_vt) || (any_vn && !all_vn) {
            let kind = WarningKind::PartialAttributes;
            self.warnings
                .add(self.label, kind, None, || format!("object {:?}", g.name));
        }
        let at = |list: &[Vec2], i: Option<u32>| i.map_or(Vec2::ZERO, |i| list[i as usize]);
        let texcoords = any_vt.then(|| {
            corners
                .iter()
                .map(|c| at(&self.texcoords, c.vt()))
                .collect()
        });
        let mut mesh = Mesh {
            positions: corners
                .iter()
                .map(|c| self.positions[c.v as usize])
                .collect(),
            normals: if all_vn {
                corners
                    .iter()
                    .map(|c| c.vn().map_or(Vec3::ZERO, |i| self.normals[i as usize]))
                    .collect()
            } else {
                Vec::new()
            },
            texcoords,
            colors: self.part_colors(&corners),
            indices,
            topology: super::super::Topology::Triangles,
        };
        if mesh.normals.is_empty() {
            mesh.compute_smooth_normals();
        }
        mesh.validate(self.label)?;
        let material = match &g.material {
            None => None,
            Some((name, line)) => {
                let found = self.libraries.find(name);
                if found.is_none() {
                    let kind = WarningKind::UnknownMaterial;
                    self.warnings
                        .add(self.label, kind, Some(*line), || format!("{name:?}"));
                }
                found
            }
        };
        Ok(MeshPart {
            name: g.name,
            mesh,
            material,
            origin: self.origin.unwrap_or(DVec3::ZERO),
        })
    }

    /// The part's vertex colours, when any of its vertices has one (white where not).
    fn part_colors(&mut self, corners: &[Corner]) -> Option<Vec<Vec3>> {
        if self.colors.is_empty() {
            return None;
        }
        let colors: Vec<Option<Vec3>> = corners.iter().map(|c| self.colors[c.v as usize]).collect();
        if colors.iter().all(Option::is_none) {
            return None;
        }
        if colors.iter().any(Option::is_none) {
            let kind = WarningKind::PartialColors;
            self.warnings.add(self.label, kind, None, String::new);
        }
        Some(colors.into_iter().map(|c| c.unwrap_or(Vec3::ONE)).collect())
    }
}
