//! The UV sphere of about N triangles ([`SphereGrid`]) written as OBJ, binary
//! little-endian PLY or binary STL: rows formatted in parallel into byte buffers, in
//! batches, written in order through one large buffered writer.

use std::f64::consts::PI;
use std::fs::File;
use std::io::{self, BufWriter, Write};
use std::path::Path;

use rayon::prelude::*;

use super::text::{push_face, push_line};
use super::{Format, io_err};
use crate::error::Result;

/// A UV sphere of radius 1 as a full `segments x rings` grid: vertex `(i, j)` for ring `i`
/// in `0..=rings` and column `j` in `0..=segments` at `theta = pi i / rings`, `phi = 2 pi j
/// / segments`, position `(sin theta cos phi, cos theta, -sin theta sin phi)`, normal the
/// position, texcoord `(j / segments, 1 - i / rings)`; every grid quad gives two
/// triangles, the pole rows' degenerate ones included (as simple exporters write them):
/// `2 segments rings` triangles over `(segments + 1) (rings + 1)` vertices. With 1000 x
/// 1000 that is the issue's reference sphere: 2,000,000 triangles, 1,002,001 vertices.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct SphereGrid {
    /// Columns (around Y).
    pub segments: u32,
    /// Rows (pole to pole).
    pub rings: u32,
}

impl SphereGrid {
    /// The square grid whose triangle count is nearest `n` (at least 3 x 3).
    pub(crate) fn for_triangles(n: usize) -> Self {
        let s = ((n as f64 / 2.0).sqrt().round() as u32).max(3);
        SphereGrid {
            segments: s,
            rings: s,
        }
    }

    /// Vertices: `(segments + 1) (rings + 1)`.
    pub(crate) fn vertices(&self) -> usize {
        (self.segments as usize + 1) * (self.rings as usize + 1)
    }

    /// Triangles: `2 segments rings`.
    pub(crate) fn triangles(&self) -> usize {
        2 * self.segments as usize * self.rings as usize
    }

    /// Position (= normal) and texcoord of vertex `(i, j)`.
    fn vertex(&self, i: u32, j: u32) -> ([f32; 3], [f32; 2]) {
        let theta = PI * f64::from(i) / f64::from(self.rings);
        let phi = 2.0 * PI * f64::from(j) / f64::from(self.segments);
        let (st, ct) = theta.sin_cos();
        let (sp, cp) = phi.sin_cos();
        let p = [(st * cp) as f32, ct as f32, (-st * sp) as f32];
        let uv = [
            (f64::from(j) / f64::from(self.segments)) as f32,
            (1.0 - f64::from(i) / f64::from(self.rings)) as f32,
        ];
        (p, uv)
    }

    /// The two triangles (0-based indices, counter-clockwise seen from outside) of quad
    /// `(i, j)`.
    fn quad(&self, i: u32, j: u32) -> [[u32; 3]; 2] {
        let idx = |i: u32, j: u32| i * (self.segments + 1) + j;
        let (a, b, c, d) = (idx(i, j), idx(i + 1, j), idx(i + 1, j + 1), idx(i, j + 1));
        [[a, b, c], [a, c, d]]
    }

    /// The outward facet normal of quad `(i, j)`'s triangles for STL: the sphere's normal
    /// at the quad's centre, never zero (the pole rows' degenerate triangles get one too).
    fn facet_normal(&self, i: u32, j: u32) -> [f32; 3] {
        let theta = PI * (f64::from(i) + 0.5) / f64::from(self.rings);
        let phi = 2.0 * PI * (f64::from(j) + 0.5) / f64::from(self.segments);
        let (st, ct) = theta.sin_cos();
        let (sp, cp) = phi.sin_cos();
        [(st * cp) as f32, ct as f32, (-st * sp) as f32]
    }
}

/// Writes `sphere` in `format` to `path`.
pub(crate) fn write_sphere(path: &Path, sphere: SphereGrid, format: Format) -> Result<()> {
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(io_err(dir))?;
    }
    let file = File::create(path).map_err(io_err(path))?;
    let mut w = BufWriter::with_capacity(8 << 20, file);
    match format {
        Format::Obj => write_obj(&mut w, sphere),
        Format::Ply => write_ply(&mut w, sphere),
        Format::Stl => write_stl(&mut w, sphere),
    }
    .and_then(|()| w.flush())
    .map_err(io_err(path))
}

/// Writes chunks `0..n` in order, each formatted by `chunk` into its own buffer, a batch
/// of them at a time in parallel.
fn write_chunks(
    w: &mut impl Write,
    n: usize,
    chunk: impl Fn(usize, &mut Vec<u8>) + Sync,
) -> io::Result<()> {
    const BATCH: usize = 32;
    for start in (0..n).step_by(BATCH) {
        let bufs: Vec<Vec<u8>> = (start..(start + BATCH).min(n))
            .into_par_iter()
            .map(|c| {
                let mut b = Vec::with_capacity(1 << 16);
                chunk(c, &mut b);
                b
            })
            .collect();
        for b in bufs {
            w.write_all(&b)?;
        }
    }
    Ok(())
}

fn write_obj(w: &mut impl Write, s: SphereGrid) -> io::Result<()> {
    writeln!(
        w,
        "# blinn-phong bench meshgen: UV sphere, {} segments x {} rings, {} vertices, {} triangles",
        s.segments,
        s.rings,
        s.vertices(),
        s.triangles()
    )?;
    let rows = s.rings as usize + 1;
    // v, then vt, then vn, each ring a chunk.
    for kind in 0..3 {
        write_chunks(w, rows, |i, out| {
            for j in 0..=s.segments {
                let (p, uv) = s.vertex(i as u32, j);
                match kind {
                    0 => push_line(out, b"v", &p),
                    1 => push_line(out, b"vt", &uv),
                    _ => push_line(out, b"vn", &p),
                }
            }
        })?;
    }
    write_chunks(w, s.rings as usize, |i, out| {
        for j in 0..s.segments {
            for t in s.quad(i as u32, j) {
                push_face(out, t);
            }
        }
    })
}

fn write_ply(w: &mut impl Write, s: SphereGrid) -> io::Result<()> {
    write!(
        w,
        "ply\nformat binary_little_endian 1.0\n\
         comment blinn-phong bench meshgen: UV sphere, {} segments x {} rings\n\
         element vertex {}\n\
         property float x\nproperty float y\nproperty float z\n\
         property float nx\nproperty float ny\nproperty float nz\n\
         element face {}\nproperty list uchar int vertex_indices\nend_header\n",
        s.segments,
        s.rings,
        s.vertices(),
        s.triangles()
    )?;
    write_chunks(w, s.rings as usize + 1, |i, out| {
        for j in 0..=s.segments {
            let (p, _) = s.vertex(i as u32, j);
            for c in p.iter().chain(&p) {
                out.extend_from_slice(&c.to_le_bytes());
            }
        }
    })?;
    write_chunks(w, s.rings as usize, |i, out| {
        for j in 0..s.segments {
            for t in s.quad(i as u32, j) {
                out.push(3);
                for k in t {
                    out.extend_from_slice(&(k as i32).to_le_bytes());
                }
            }
        }
    })
}

fn write_stl(w: &mut impl Write, s: SphereGrid) -> io::Result<()> {
    let mut header = [b' '; 80];
    let text = format!(
        "blinn-phong bench meshgen: UV sphere, {} segments x {} rings",
        s.segments, s.rings
    );
    header[..text.len().min(80)].copy_from_slice(&text.as_bytes()[..text.len().min(80)]);
    w.write_all(&header)?;
    let n = u32::try_from(s.triangles())
        .map_err(|_| io::Error::other("too many triangles for a binary STL"))?;
    w.write_all(&n.to_le_bytes())?;
    write_chunks(w, s.rings as usize, |i, out| {
        for j in 0..s.segments {
            let n = s.facet_normal(i as u32, j);
            for t in s.quad(i as u32, j) {
                for c in n {
                    out.extend_from_slice(&c.to_le_bytes());
                }
                for k in t {
                    let (ri, rj) = (k / (s.segments + 1), k % (s.segments + 1));
                    for c in s.vertex(ri, rj).0 {
                        out.extend_from_slice(&c.to_le_bytes());
                    }
                }
                out.extend_from_slice(&[0, 0]);
            }
        }
    })
}

#[cfg(test)]
mod tests {
    use super::super::tests::temp_dir;
    use super::*;
    use crate::scene::MeshNormals;
    use crate::scene::mesh::load_mesh_file;

    #[test]
    fn the_reference_sphere_has_the_issues_counts() {
        let s = SphereGrid::for_triangles(2_000_000);
        assert_eq!((s.triangles(), s.vertices()), (2_000_000, 1_002_001));
        let s = SphereGrid::for_triangles(10_000);
        assert!((s.triangles() as f64 / 1e4 - 1.0).abs() < 0.02, "{s:?}");
    }

    #[test]
    fn the_loaders_read_back_each_sphere_with_its_counts() {
        let dir = temp_dir("sphere");
        let s = SphereGrid::for_triangles(10_000);
        for format in Format::ALL {
            let path = dir.join(format!("sphere.{}", format.ext()));
            write_sphere(&path, s, format).unwrap();
            let file = load_mesh_file(&path, 1 << 24, MeshNormals::File).unwrap();
            assert_eq!(file.parts.len(), 1, "{format}");
            let mesh = &file.parts[0].mesh;
            assert_eq!(mesh.triangle_count(), s.triangles(), "{format}");
            // STL has three corners a triangle, of which the loader welds those equal in
            // position and facet normal (the two triangles of a grid quad share its normal);
            // the others share the grid's vertices.
            match format {
                Format::Stl => {
                    let n = mesh.positions.len();
                    assert!(
                        (s.vertices()..=3 * s.triangles()).contains(&n),
                        "STL: {n} vertices"
                    );
                }
                _ => assert_eq!(mesh.positions.len(), s.vertices(), "{format}"),
            }
            assert!(file.warnings.is_empty(), "{format}: {:?}", file.warnings);
            let (lo, hi) = mesh.bounds();
            assert!(
                lo.min_element() > -1.001 && hi.max_element() < 1.001,
                "{format}"
            );
        }
        let stl = std::fs::metadata(dir.join("sphere.stl")).unwrap().len();
        assert_eq!(stl, 84 + 50 * s.triangles() as u64);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
