//! STL files, binary and ASCII, through `stl_io`.
//!
//! `stl_io` (MIT, MSRV 1.85, no dependencies) reads both encodings into triangles with
//! their facet normals. Which encoding a file is, is decided here from its content: a
//! binary STL is exactly `84 + 50 n` bytes for the `n` its header states (many binary
//! files start with `solid` too, which `stl_io`'s own probe would take for ASCII), an
//! ASCII one starts with `solid`.

use std::io::Cursor;
use std::path::Path;

use glam::{DVec3, Vec3};
use stl_io::Triangle;

#[cfg(doc)]
use super::MeshNormals;
use super::obj::local_origin;
use super::{Mesh, MeshFile, file_error, over_budget};
use crate::error::Result;
use crate::scene::warnings::{WarningKind, Warnings};

/// Whether `bytes` are a binary STL: at least the 84-byte header, and exactly the size
/// its triangle count gives.
pub(crate) fn is_binary(bytes: &[u8]) -> bool {
    bytes.len() >= 84 && {
        let n = u32::from_le_bytes([bytes[80], bytes[81], bytes[82], bytes[83]]);
        84 + 50 * u64::from(n) == bytes.len() as u64
    }
}

/// Whether `bytes` look like an ASCII STL: `solid` first (after blanks), `facet` or
/// `endsolid` in the first kilobyte.
pub(crate) fn is_ascii(bytes: &[u8]) -> bool {
    let head = &bytes[..bytes.len().min(1024)];
    let text = String::from_utf8_lossy(head);
    text.trim_start().starts_with("solid") && (text.contains("facet") || text.contains("endsolid"))
}

/// Loads the STL in `bytes` (read from `path`) as one part named after the file.
///
/// Each triangle has its own three corners, which carry its facet normal (a zero or
/// non-finite facet normal is replaced by the triangle's own, with a warning); the other
/// [`MeshNormals`] are applied by the caller. Positions are relative to the file's local origin, as OBJ's. Errors name the file: a
/// truncated or malformed file, a non-finite coordinate, no triangles, or more than
/// `max_triangles`.
pub(crate) fn load_stl(path: &Path, mut bytes: Vec<u8>, max_triangles: usize) -> Result<MeshFile> {
    let binary = is_binary(&bytes);
    if binary {
        let n = u32::from_le_bytes([bytes[80], bytes[81], bytes[82], bytes[83]]) as usize;
        if n > max_triangles {
            return Err(over_budget(
                path,
                format_args!("{n} triangles"),
                max_triangles,
            ));
        }
        // A binary header may say `solid` too: `stl_io` would read the file as ASCII.
        bytes[..5].copy_from_slice(b"BINRY");
    } else if is_ascii(&bytes) {
        // `stl_io` wants `solid ` (with a space) at the very start.
        let start = bytes
            .iter()
            .position(|b| !b.is_ascii_whitespace())
            .unwrap_or(0);
        bytes.drain(..start);
        if bytes.get(5) != Some(&b' ') {
            bytes.insert(5, b' ');
        }
    } else {
        return Err(file_error(
            path,
            "not an STL file (neither a binary STL of 84 + 50 n bytes nor text starting with `solid`)",
        ));
    }
    let mut cursor = Cursor::new(bytes);
    let reader = stl_io::create_stl_reader(&mut cursor)
        .map_err(|e| file_error(path, format!("invalid STL: {e}")))?;
    let mut triangles: Vec<Triangle> = Vec::new();
    for t in reader {
        let t = t.map_err(|e| {
            file_error(
                path,
                format!("invalid STL (triangle {}): {e}", triangles.len() + 1),
            )
        })?;
        if triangles.len() == max_triangles {
            return Err(over_budget(
                path,
                format_args!("more than {max_triangles} triangles"),
                max_triangles,
            ));
        }
        triangles.push(t);
    }
    if triangles.is_empty() {
        return Err(file_error(path, "no triangles"));
    }
    let mut warnings = Warnings::default();
    let corners: Vec<DVec3> = triangles
        .iter()
        .flat_map(|t| {
            t.vertices
                .map(|v| DVec3::new(v[0].into(), v[1].into(), v[2].into()))
        })
        .collect();
    if let Some(k) = corners.iter().position(|p| !p.is_finite()) {
        return Err(file_error(
            path,
            format!("triangle {}: a vertex coordinate is not finite", k / 3 + 1),
        ));
    }
    let origin = local_origin(corners[0]);
    let positions: Vec<Vec3> = corners.iter().map(|p| (*p - origin).as_vec3()).collect();
    let mut mesh = Mesh {
        indices: (0..positions.len() as u32).collect(),
        normals: Vec::new(),
        positions,
        texcoords: None,
        colors: None,
    };
    for (k, t) in triangles.iter().enumerate() {
        let n = Vec3::from(t.normal.0);
        let own = face_normal(&mesh.positions[3 * k..3 * k + 3]);
        let n = if n.is_finite() && n != Vec3::ZERO {
            n
        } else {
            let kind = WarningKind::FacetNormalComputed;
            warnings.add(path, kind, None, || format!("triangle {}", k + 1));
            own
        };
        mesh.normals.extend([n; 3]);
    }
    mesh.validate(path)?;
    Ok(MeshFile::single(path, "stl", mesh, origin, warnings))
}

/// `normalize((p1 - p0) x (p2 - p0))` of a triangle (zero when degenerate).
fn face_normal(p: &[Vec3]) -> Vec3 {
    (p[1] - p[0]).cross(p[2] - p[0]).normalize_or_zero()
}
