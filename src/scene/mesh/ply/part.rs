//! A PLY file's part from its decoded vertices ([`Columns`]) and faces ([`Faces`]: each
//! face or strip triangulated into the index list as it comes, bad faces skipped with a
//! warning, the triangle budget kept), or a point cloud when it has no faces. Both the
//! fast and the generic path end here, so they give the same mesh and warnings.

use std::path::Path;

use glam::{DVec3, Vec2, Vec3};

use super::super::{Mesh, MeshFile, file_error, over_budget, polygon};
use crate::error::Result;
use crate::scene::warnings::{WarningKind, Warnings};

/// A vertex element decoded: positions relative to `origin`, and the attributes every
/// vertex has.
pub(in crate::scene::mesh) struct Columns {
    pub positions: Vec<Vec3>,
    pub origin: DVec3,
    pub normals: Option<Vec<Vec3>>,
    pub colors: Option<Vec<Vec3>>,
    pub texcoords: Option<Vec<Vec2>>,
}

/// The faces of a PLY file, triangulated into an index list as they come, with the
/// warnings for those skipped.
pub(in crate::scene::mesh) struct Faces<'a> {
    path: &'a Path,
    positions: &'a [Vec3],
    max_triangles: usize,
    pub indices: Vec<u32>,
    triangles: usize,
    /// The next face's number.
    k: usize,
    pts: Vec<Vec3>,
}

impl<'a> Faces<'a> {
    pub(in crate::scene::mesh) fn new(
        path: &'a Path,
        positions: &'a [Vec3],
        max_triangles: usize,
        capacity: usize,
    ) -> Self {
        Faces {
            path,
            positions,
            max_triangles,
            indices: Vec::with_capacity(capacity),
            triangles: 0,
            k: 0,
            pts: Vec::new(),
        }
    }

    fn refuse(&self) -> crate::error::Error {
        over_budget(
            self.path,
            format_args!("more than {} triangles", self.max_triangles),
            self.max_triangles,
        )
    }

    /// A face of three corners: [`Faces::polygon`] of `[a, b, c]`, without its allocations.
    #[inline]
    pub(in crate::scene::mesh) fn triangle(
        &mut self,
        a: i64,
        b: i64,
        c: i64,
        warnings: &mut Warnings,
    ) -> Result<()> {
        let k = self.k;
        self.k += 1;
        let n = self.positions.len() as i64;
        if let Some(i) = [a, b, c].into_iter().find(|&i| i < 0 || i >= n) {
            warnings.add(self.path, WarningKind::InvalidFace, None, || {
                format!("face {k}: index {i} is out of range ({n} vertices)")
            });
            return Ok(());
        }
        // The smallest index used twice, as sorting the corners finds it.
        let twice = if a == b || a == c {
            Some(a)
        } else {
            (b == c).then_some(b)
        };
        if let Some(v) = twice {
            warnings.add(self.path, WarningKind::InvalidFace, None, || {
                format!("face {k}: vertex {v} is used twice")
            });
            return Ok(());
        }
        self.triangles += 1;
        if self.triangles > self.max_triangles {
            return Err(self.refuse());
        }
        self.indices.extend([a as u32, b as u32, c as u32]);
        Ok(())
    }

    /// A triangle strip (the `k`th row of `element tristrips`), `-1` restarting it: each
    /// run of `n` indices gives the triangles `(i, i+1, i+2)` for `i` in `0..n-2`, every
    /// odd one's first two corners swapped so that all keep the first one's winding. A
    /// triangle using a vertex twice (how strips join, on purpose) is skipped silently; an
    /// index out of range skips its run's triangles that use it, with a warning.
    pub(in crate::scene::mesh) fn strip(
        &mut self,
        k: usize,
        indices: &[i64],
        warnings: &mut Warnings,
    ) -> Result<()> {
        let n = self.positions.len() as i64;
        // `-1` restarts; so does its bit pattern read as an unsigned int.
        for run in indices.split(|&i| i == -1 || i == i64::from(u32::MAX)) {
            for (i, w) in run.windows(3).enumerate() {
                let [a, b, c] = [w[0], w[1], w[2]];
                if let Some(bad) = [a, b, c].into_iter().find(|&i| i < 0 || i >= n) {
                    warnings.add(self.path, WarningKind::InvalidFace, None, || {
                        format!("strip {k}: index {bad} is out of range ({n} vertices)")
                    });
                    continue;
                }
                if a == b || b == c || a == c {
                    continue;
                }
                self.triangles += 1;
                if self.triangles > self.max_triangles {
                    return Err(self.refuse());
                }
                let [a, b] = if i % 2 == 0 { [a, b] } else { [b, a] };
                self.indices.extend([a as u32, b as u32, c as u32]);
            }
        }
        Ok(())
    }

    /// A face of any number of corners: skipped with a warning when it has fewer than 3,
    /// an index out of range or one used twice, else triangulated.
    pub(in crate::scene::mesh) fn polygon(
        &mut self,
        corners: &[i64],
        warnings: &mut Warnings,
    ) -> Result<()> {
        if let &[a, b, c] = corners {
            return self.triangle(a, b, c, warnings);
        }
        let k = self.k;
        self.k += 1;
        let n = self.positions.len() as i64;
        let why = if corners.len() < 3 {
            Some(format!("face {k} has {} corners", corners.len()))
        } else if let Some(i) = corners.iter().find(|&&i| i < 0 || i >= n) {
            Some(format!(
                "face {k}: index {i} is out of range ({n} vertices)"
            ))
        } else {
            let mut sorted = corners.to_vec();
            sorted.sort_unstable();
            sorted
                .windows(2)
                .find(|w| w[0] == w[1])
                .map(|w| format!("face {k}: vertex {} is used twice", w[0]))
        };
        if let Some(why) = why {
            warnings.add(self.path, WarningKind::InvalidFace, None, || why);
            return Ok(());
        }
        self.triangles = self.triangles.saturating_add(corners.len() - 2);
        if self.triangles > self.max_triangles {
            return Err(self.refuse());
        }
        self.pts.clear();
        self.pts
            .extend(corners.iter().map(|&i| self.positions[i as usize]));
        let t = polygon::triangulate(&self.pts);
        if t.fan_fallback {
            let kind = WarningKind::LargePolygonFan;
            warnings.add(self.path, kind, None, || format!("face {k}"));
        }
        for tri in t.triangles {
            self.indices.extend(tri.map(|c| corners[c] as u32));
        }
        Ok(())
    }
}

/// A file of vertices and no faces: every vertex a point, with the file's normals,
/// colours and texcoords where every vertex has them (no normals: drawn unlit). Points
/// count against `max_triangles` as triangles do.
fn point_cloud(
    path: &Path,
    columns: Columns,
    max_triangles: usize,
    warnings: Warnings,
) -> Result<MeshFile> {
    let n = columns.positions.len();
    if n > max_triangles {
        return Err(over_budget(path, format_args!("{n} points"), max_triangles));
    }
    let mesh = Mesh::points(
        columns.positions,
        columns.normals,
        columns.texcoords,
        columns.colors,
    );
    mesh.validate(path)?;
    Ok(MeshFile::single(
        path,
        "ply",
        mesh,
        columns.origin,
        warnings,
    ))
}

/// The part from the decoded vertices and the faces' indices (none: a point cloud, when
/// the file has no faces to read).
pub(in crate::scene::mesh) fn finish(
    path: &Path,
    columns: Columns,
    indices: Vec<u32>,
    max_triangles: usize,
    warnings: Warnings,
) -> Result<MeshFile> {
    let faces_read = warnings.0.iter().any(|w| {
        matches!(
            w.kind,
            WarningKind::InvalidFace | WarningKind::TriangleStrips
        )
    });
    if indices.is_empty() && !columns.positions.is_empty() && !faces_read {
        // No face element, or one of zero faces: a point cloud.
        return point_cloud(path, columns, max_triangles, warnings);
    }
    if indices.is_empty() {
        return Err(file_error(
            path,
            "no triangles (no face with 3 or more valid corners)",
        ));
    }
    let mut mesh = Mesh {
        normals: columns.normals.unwrap_or_default(),
        positions: columns.positions,
        texcoords: columns.texcoords,
        colors: columns.colors,
        indices,
        topology: super::super::Topology::Triangles,
    };
    if mesh.normals.is_empty() {
        mesh.compute_smooth_normals();
    }
    mesh.validate(path)?;
    Ok(MeshFile::single(
        path,
        "ply",
        mesh,
        columns.origin,
        warnings,
    ))
}
