//! STL files: binary ones decoded here in bulk from the byte slice (50-byte records at fixed
//! offsets), ASCII ones by [`super::stl_ascii`] (leniently: any letter case, a missing
//! facet normal, loops of more than 3 vertices).
//!
//! Which encoding a file is, is decided here from its content: a binary STL is exactly
//! `84 + 50 n` bytes for the `n` its header states (many binary files start with `solid`
//! too, which a probe of the first word would take for ASCII), an ASCII one starts with `solid`.
//!
//! STL has no shared vertices; how the corners become a mesh depends on the
//! [`MeshNormals`] asked for, and every mode gives the picture the unshared corners gave:
//! - `File`: each corner carries its facet normal; corners equal in position *and* normal
//!   that come close together share a vertex ([`weld::RecentWelder`]), which welds the flat
//!   faces of CAD files and changes nothing drawn.
//! - `Auto` (the default): as `File`, but a facet normal more than 60 degrees from its
//!   triangle's winding is replaced by the winding's, and a closed mesh wound inside out
//!   is read with every winding reversed first (see [`build`]).
//! - `Smooth`: corners at equal positions are welded into one vertex ([`weld::Welder`],
//!   linear time), and the welded mesh gets smooth normals: about 6 times fewer vertices,
//!   one surface for smooth shading and the closed-mesh test.
//! - `Faceted`: each triangle its own three corners with the winding's normal.

use std::path::Path;

use glam::{DVec3, Vec3};

use super::obj::local_origin;
use super::stl_ascii::Facet;
use super::{Mesh, MeshFile, MeshNormals, file_error, over_budget, weld};
use crate::error::Result;
use crate::progress::Progress;
use crate::scene::warnings::{LoadWarning, WarningKind, Warnings};

/// The size of a binary STL's header: 80 bytes of text, then the triangle count.
pub(crate) const BINARY_HEADER: usize = 84;

/// The triangle count a binary STL's header states, when `head` holds the header.
pub(crate) fn binary_count(head: &[u8]) -> Option<u32> {
    let c = head.get(80..84)?;
    Some(u32::from_le_bytes([c[0], c[1], c[2], c[3]]))
}

/// Whether a file of `len` bytes starting with `head` is a binary STL: at least the 84-byte
/// header, and exactly the size its triangle count gives.
pub(crate) fn is_binary_file(head: &[u8], len: u64) -> bool {
    binary_count(head).is_some_and(|n| 84 + 50 * u64::from(n) == len)
}

/// Whether `bytes` are a binary STL (see [`is_binary_file`]).
pub(crate) fn is_binary(bytes: &[u8]) -> bool {
    is_binary_file(bytes, bytes.len() as u64)
}

/// Whether `bytes` look like an ASCII STL: `solid` first (after blanks), `facet` or
/// `endsolid` in the first kilobyte.
pub(crate) fn is_ascii(bytes: &[u8]) -> bool {
    let head = &bytes[..bytes.len().min(1024)];
    let text = String::from_utf8_lossy(head).to_ascii_lowercase();
    text.trim_start().starts_with("solid") && (text.contains("facet") || text.contains("endsolid"))
}

/// Loads the STL in `bytes` (read from `path`) as one part named after the file, with the
/// `normals` asked for already applied (see the module documentation).
///
/// A zero or non-finite facet normal is replaced by the triangle's own, with a warning;
/// facet normals that disagree with their triangle's winding (more than 60 degrees from
/// it: pointing against it, or at right angles to it) are counted in one warning with
/// their share, and kept only in `File` mode (`Auto` uses the winding's normal; `Smooth`
/// and `Faceted` compute theirs anyway). Positions are relative to the file's local origin, as OBJ's.
/// Errors name the file: a truncated or malformed file, a non-finite coordinate, no
/// triangles, or more than `max_triangles`.
pub(crate) fn load_stl(
    path: &Path,
    bytes: Vec<u8>,
    max_triangles: usize,
    normals: MeshNormals,
    progress: &Progress,
) -> Result<MeshFile> {
    if is_binary(&bytes) {
        let n = binary_count(&bytes).unwrap_or(0) as usize;
        if n > max_triangles {
            return Err(over_budget(
                path,
                format_args!("{n} triangles"),
                max_triangles,
            ));
        }
        let records = &bytes[BINARY_HEADER..];
        let f = |r: &[u8], o: usize| f32::from_le_bytes([r[o], r[o + 1], r[o + 2], r[o + 3]]);
        let v = |r: &[u8], o: usize| [f(r, o), f(r, o + 4), f(r, o + 8)];
        let facet = |k: usize| -> Facet {
            let r = &records[50 * k..50 * k + 50];
            (v(r, 0), [v(r, 12), v(r, 24), v(r, 36)])
        };
        return build(path, n, facet, normals, progress);
    }
    if !is_ascii(&bytes) {
        return Err(file_error(
            path,
            "not an STL file (neither a binary STL of 84 + 50 n bytes nor text starting with `solid`)",
        ));
    }
    let (triangles, ascii_warnings) = super::stl_ascii::parse(path, &bytes, max_triangles)?;
    let mut file = build(path, triangles.len(), |k| triangles[k], normals, progress)?;
    let later = std::mem::replace(&mut file.warnings, ascii_warnings);
    file.warnings.extend(later);
    Ok(file)
}

/// The part from the `n` triangles that `facet` gives. With `Auto`, a closed mesh wound
/// inside out (its enclosed volume negative) is read again with every triangle's winding
/// reversed, so that its facet normals are judged against the outward winding; that
/// costs a second pass only for such a file.
fn build(
    path: &Path,
    n: usize,
    facet: impl Fn(usize) -> Facet,
    mode: MeshNormals,
    progress: &Progress,
) -> Result<MeshFile> {
    if n == 0 {
        return Err(file_error(path, "no triangles"));
    }
    let origin = local_origin(DVec3::from(facet(0).1[0].map(f64::from)));
    let (mut mesh, mut warnings, volume6) =
        corners(path, n, &facet, origin, mode, false, progress)?;
    if mode == MeshNormals::Auto && volume6 < 0.0 && crate::scene::skip::is_closed(&mesh) {
        (mesh, warnings, _) = corners(path, n, &facet, origin, mode, true, progress)?;
        warnings.0.push(LoadWarning {
            file: path.to_path_buf(),
            kind: WarningKind::InsideOutWinding,
            count: n,
            first_line: None,
            detail: format!("all {n} triangles; enclosed volume {:.4e}", volume6 / 6.0),
        });
    }
    if mode == MeshNormals::Smooth {
        mesh.compute_smooth_normals();
    }
    mesh.validate(path)?;
    Ok(MeshFile::single(path, "stl", mesh, origin, warnings))
}

/// The mesh of the `n` triangles that `facet` gives, each wound the other way when
/// `reverse`, with the normals `mode` asks for (none yet for `Smooth`), the warnings, and
/// (for `Auto` only, else 0) six times the enclosed volume the winding gives. Inlined
/// into its caller, as the loop was before it had two: measured 100 ms slower on a
/// 2M-triangle file as a function of its own.
#[inline(always)]
fn corners(
    path: &Path,
    n: usize,
    facet: &impl Fn(usize) -> Facet,
    origin: DVec3,
    mode: MeshNormals,
    reverse: bool,
    progress: &Progress,
) -> Result<(Mesh, Warnings, f64)> {
    let mut warnings = Warnings::default();
    let (mut positions, mut normals) = (Vec::new(), Vec::new());
    let mut indices = Vec::with_capacity(3 * n);
    let corners = match mode {
        MeshNormals::Smooth => n.saturating_mul(3) / 5,
        _ => n.saturating_mul(3),
    };
    positions.reserve(corners);
    if mode != MeshNormals::Smooth {
        normals.reserve(corners);
    }
    let mut welder = (mode == MeshNormals::Smooth).then(|| weld::Welder::with_capacity(n / 2));
    let mut recent =
        matches!(mode, MeshNormals::File | MeshNormals::Auto).then(weld::RecentWelder::new);
    let (mut disagree, mut first_disagree) = (0usize, 0usize);
    let mut volume6 = 0.0f64;
    for k in 0..n {
        if k % 65536 == 0 {
            progress.set((BINARY_HEADER + 50 * k) as u64);
        }
        let (stored, mut corners) = facet(k);
        if corners.iter().flatten().any(|c| !c.is_finite()) {
            return Err(file_error(
                path,
                format!("triangle {}: a vertex coordinate is not finite", k + 1),
            ));
        }
        if reverse {
            corners.swap(1, 2);
        }
        let q = corners.map(|c| (DVec3::from(c.map(f64::from)) - origin).as_vec3());
        if mode == MeshNormals::Auto {
            let [a, b, c] = q.map(|p| p.as_dvec3());
            volume6 += a.dot(b.cross(c));
        }
        let own = (q[1] - q[0]).cross(q[2] - q[0]).normalize_or_zero();
        let stored = Vec3::from(stored);
        let normal = if stored.is_finite() && stored != Vec3::ZERO {
            // A degenerate triangle has no winding to disagree with. More than 60 degrees
            // off is no rounding: the files seen are at right angles or reversed.
            if own != Vec3::ZERO && stored.normalize_or_zero().dot(own) < 0.5 {
                if disagree == 0 {
                    first_disagree = k + 1;
                }
                disagree += 1;
                if mode == MeshNormals::Auto {
                    own
                } else {
                    stored
                }
            } else {
                stored
            }
        } else {
            let kind = WarningKind::FacetNormalComputed;
            warnings.add(path, kind, None, || format!("triangle {}", k + 1));
            own
        };
        match mode {
            MeshNormals::File | MeshNormals::Auto => {
                let recent = recent.as_mut().expect("made for File and Auto");
                for p in q {
                    indices.push(recent.index(p, normal, &mut positions, &mut normals));
                }
            }
            MeshNormals::Faceted => {
                indices.extend((0..3).map(|c| (3 * k + c) as u32));
                positions.extend(q);
                normals.extend([own; 3]);
            }
            MeshNormals::Smooth => {
                let welder = welder.as_mut().expect("made for Smooth");
                for p in q {
                    let (i, new) = welder.index(weld::key(p));
                    if new {
                        positions.push(p);
                    }
                    indices.push(i);
                }
            }
        }
    }
    if disagree > 0 {
        warnings.0.push(LoadWarning {
            file: path.to_path_buf(),
            kind: WarningKind::FacetNormalDisagrees,
            count: disagree,
            first_line: None,
            detail: format!(
                "{disagree} of {n} facet normals ({:.1}%), first triangle {first_disagree}",
                100.0 * disagree as f64 / n as f64
            ),
        });
    }
    positions.shrink_to_fit();
    normals.shrink_to_fit();
    let mesh = Mesh {
        indices,
        topology: crate::scene::mesh::Topology::Triangles,
        normals,
        positions,
        texcoords: None,
        colors: None,
    };
    Ok((mesh, warnings, volume6))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A binary STL of `tris` (corners, facet normal).
    fn binary(tris: &[([Vec3; 3], Vec3)]) -> Vec<u8> {
        let mut b = vec![b' '; 80];
        b.extend((tris.len() as u32).to_le_bytes());
        for (t, n) in tris {
            for v in std::iter::once(n).chain(t) {
                for c in v.to_array() {
                    b.extend(c.to_le_bytes());
                }
            }
            b.extend([0, 0]);
        }
        b
    }

    /// The unit cube's 12 triangles, wound outward, with their facet normals.
    fn cube() -> Vec<([Vec3; 3], Vec3)> {
        let m = super::super::primitives::cube();
        m.indices
            .chunks(3)
            .map(|t| {
                let p = [0, 1, 2].map(|k| m.positions[t[k] as usize]);
                (p, (p[1] - p[0]).cross(p[2] - p[0]).normalize())
            })
            .collect()
    }

    fn load(bytes: Vec<u8>, mode: MeshNormals) -> Result<MeshFile> {
        load_stl(Path::new("t.stl"), bytes, 100, mode, &Progress::hidden())
    }

    #[test]
    fn a_cube_welds_to_8_vertices_when_smooth() {
        let file = load(binary(&cube()), MeshNormals::Smooth).unwrap();
        let m = &file.parts[0].mesh;
        assert_eq!(m.triangle_count(), 12);
        assert_eq!(m.positions.len(), 8, "36 corners weld to the 8 corners");
        assert!(file.warnings.is_empty(), "{}", file.warnings);
        // Every corner's smooth normal points outward, along its diagonal.
        for (p, n) in m.positions.iter().zip(&m.normals) {
            assert!(n.dot(p.normalize()) > 0.9, "{p}: {n}");
        }
        assert!(crate::scene::skip::is_closed(m));
    }

    #[test]
    fn file_mode_shares_only_equal_position_and_normal() {
        let file = load(binary(&cube()), MeshNormals::File).unwrap();
        let m = &file.parts[0].mesh;
        assert_eq!(m.triangle_count(), 12);
        // 6 faces of 4 corners, each with its face's normal.
        assert_eq!(m.positions.len(), 24);
        for t in m.indices.chunks(3) {
            let [a, b, c] = [0, 1, 2].map(|k| t[k] as usize);
            let own = (m.positions[b] - m.positions[a])
                .cross(m.positions[c] - m.positions[a])
                .normalize();
            for i in [a, b, c] {
                assert!((m.normals[i] - own).length() < 1e-6);
            }
        }
    }

    #[test]
    fn faceted_mode_keeps_every_corner() {
        let file = load(binary(&cube()), MeshNormals::Faceted).unwrap();
        let m = &file.parts[0].mesh;
        assert_eq!(m.positions.len(), 36);
        assert_eq!(m.indices, (0..36).collect::<Vec<u32>>());
    }

    #[test]
    fn disagreeing_facet_normals_are_counted_once_and_kept_only_for_file() {
        let mut tris = cube();
        tris[0].1 = -tris[0].1; // against the winding
        tris[3].1 = tris[3].0[1] - tris[3].0[0]; // in the triangle's plane: at right angles
        tris[5].1 *= 7.0; // not unit, but agreeing
        for mode in [
            MeshNormals::Auto,
            MeshNormals::File,
            MeshNormals::Smooth,
            MeshNormals::Faceted,
        ] {
            let file = load(binary(&tris), mode).unwrap();
            let w = &file.warnings.0;
            assert_eq!(w.len(), 1, "{mode:?}: {}", file.warnings);
            assert_eq!(w[0].kind, WarningKind::FacetNormalDisagrees);
            assert_eq!(w[0].count, 2);
            assert!(
                w[0].detail.contains("2 of 12 facet normals (16.7%)"),
                "{}",
                w[0].detail
            );
            let m = &file.parts[0].mesh;
            let n0 = m.normals[m.indices[0] as usize];
            if mode == MeshNormals::File {
                assert_eq!(n0, tris[0].1, "file mode keeps the file's normal");
            } else {
                assert!(n0.dot(cube()[0].1) > 0.5, "{mode:?}: {n0}");
            }
        }
    }

    #[test]
    fn a_binary_header_over_the_budget_is_refused_before_the_data_is_read() {
        let dir = super::super::test_util::temp_dir("stl-budget");
        let path = dir.join("big.stl");
        let n: u32 = 20_000_000;
        let mut header = vec![b' '; 80];
        header.extend(n.to_le_bytes());
        std::fs::write(&path, &header).unwrap();
        // The size the count gives, sparse on disk: a gigabyte if it were read.
        let f = std::fs::OpenOptions::new().write(true).open(&path).unwrap();
        f.set_len(84 + 50 * u64::from(n)).unwrap();
        drop(f);
        let before = crate::files::counter::bytes_read();
        let e = super::super::load_mesh_file(&path, 1000, MeshNormals::Smooth)
            .unwrap_err()
            .to_string();
        let read = crate::files::counter::bytes_read() - before;
        assert!(
            e.contains("big.stl") && e.contains("20000000 triangles exceed the limit of 1000"),
            "{e}"
        );
        assert!(
            read <= super::super::ply::HEADER_SEARCH as u64,
            "{read} bytes read"
        );
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn truncated_and_garbled_binaries_do_not_panic() {
        let good = binary(&cube());
        for len in 0..good.len() {
            let _ = load(good[..len].to_vec(), MeshNormals::File);
        }
        let mut nan = good.clone();
        nan[84 + 50 * 4 + 16..84 + 50 * 4 + 20].copy_from_slice(&f32::NAN.to_le_bytes());
        let e = load(nan, MeshNormals::Smooth).unwrap_err().to_string();
        assert!(
            e.contains("triangle 5: a vertex coordinate is not finite"),
            "{e}"
        );
        let mut over = good;
        over[80..84].copy_from_slice(&u32::MAX.to_le_bytes());
        assert!(load(over, MeshNormals::File).is_err());
    }
}
