//! Model generators for `bench --suite meshes`: a UV sphere of about N triangles as OBJ
//! (`v`/`vt`/`vn`, `f a/a/a b/b/b c/c/c`), binary little-endian PLY and binary STL, and a
//! "SketchUp-like" OBJ: thousands of small textured groups (`g` + `usemtl`) over a few
//! materials and texture PNGs, most of the groups on one texture, like the export of the
//! issue (71,673 triangles in 5,391 groups, 21 materials over 15 textures, one texture used
//! by 4,725 groups).
//!
//! Written fast: rows of the sphere are formatted in parallel (rayon) into byte buffers,
//! in batches, and written in order through one large buffered writer; numbers are
//! formatted by hand (fixed 6 decimals), not through `format!`.

use std::f64::consts::PI;
use std::fs::File;
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};

use rayon::prelude::*;

use crate::error::{Error, Result};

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

/// The mesh formats the sphere is written in.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub(crate) enum Format {
    Obj,
    Ply,
    Stl,
}

impl Format {
    pub(crate) const ALL: [Format; 3] = [Format::Ply, Format::Stl, Format::Obj];

    /// The file extension, also the name in tables (upper case there).
    pub(crate) fn ext(self) -> &'static str {
        match self {
            Format::Obj => "obj",
            Format::Ply => "ply",
            Format::Stl => "stl",
        }
    }
}

impl std::fmt::Display for Format {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.ext().to_ascii_uppercase())
    }
}

/// `1.2k`, `100k`, `2m`: a triangle count for file names.
pub(crate) fn short_count(n: usize) -> String {
    if n >= 1_000_000 && n.is_multiple_of(1_000_000) {
        format!("{}m", n / 1_000_000)
    } else if n >= 1000 && n.is_multiple_of(1000) {
        format!("{}k", n / 1000)
    } else {
        n.to_string()
    }
}

fn io_err(path: &Path) -> impl Fn(io::Error) -> Error + '_ {
    move |e| Error::io(path, e)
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

/// Appends `n` in decimal.
fn push_uint(out: &mut Vec<u8>, mut n: u64) {
    let mut buf = [0u8; 20];
    let mut i = buf.len();
    loop {
        i -= 1;
        buf[i] = b'0' + (n % 10) as u8;
        n /= 10;
        if n == 0 {
            break;
        }
    }
    out.extend_from_slice(&buf[i..]);
}

/// Appends `v` with 6 decimals (`-0.707107`, `1.000000`); `v` is finite.
fn push_fixed(out: &mut Vec<u8>, v: f32) {
    let scaled = (f64::from(v) * 1e6).round() as i64;
    if scaled < 0 {
        out.push(b'-');
    }
    let a = scaled.unsigned_abs();
    push_uint(out, a / 1_000_000);
    out.push(b'.');
    let mut frac = a % 1_000_000;
    let mut digits = [b'0'; 6];
    for d in digits.iter_mut().rev() {
        *d = b'0' + (frac % 10) as u8;
        frac /= 10;
    }
    out.extend_from_slice(&digits);
}

/// Appends `tag x y z...\n`.
fn push_line(out: &mut Vec<u8>, tag: &[u8], values: &[f32]) {
    out.extend_from_slice(tag);
    for &v in values {
        out.push(b' ');
        push_fixed(out, v);
    }
    out.push(b'\n');
}

/// Appends `f a/a/a b/b/b c/c/c\n` (0-based indices given, 1-based written).
fn push_face(out: &mut Vec<u8>, t: [u32; 3]) {
    out.push(b'f');
    for i in t {
        let i = u64::from(i) + 1;
        for k in 0..3 {
            out.push(if k == 0 { b' ' } else { b'/' });
            push_uint(out, i);
        }
    }
    out.push(b'\n');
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

/// The shape of a SketchUp-like OBJ: `groups` groups (`g` + `usemtl`), each a box of 12
/// triangles plus small quads on top (2 triangles each, spread evenly; one group gets a
/// single triangle when the count is odd) for `triangles` in all; `materials` materials,
/// the first `textures` of them each with its own texture PNG of `texture_size` pixels
/// square; the first `shared_groups` groups all use material 0 (so texture 0), the others
/// cycle over materials 1 and up.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct SketchupSpec {
    pub groups: usize,
    pub triangles: usize,
    pub materials: usize,
    pub textures: usize,
    pub shared_groups: usize,
    pub texture_size: u32,
}

impl SketchupSpec {
    /// The issue's model: 71,673 triangles in 5,391 groups, 21 materials over 15 texture
    /// files of 1024 x 1024, one texture used by 4,725 groups.
    pub(crate) fn issue() -> Self {
        SketchupSpec {
            groups: 5391,
            triangles: 71_673,
            materials: 21,
            textures: 15,
            shared_groups: 4725,
            texture_size: 1024,
        }
    }

    /// Material of group `k`.
    fn material(&self, k: usize) -> usize {
        if k < self.shared_groups || self.materials < 2 {
            0
        } else {
            1 + (k - self.shared_groups) % (self.materials - 1)
        }
    }

    fn check(&self) -> Result<()> {
        let ok = self.groups > 0
            && self.triangles >= 12 * self.groups
            && self.materials > 0
            && self.textures <= self.materials
            && self.shared_groups <= self.groups
            && self.texture_size > 0;
        if ok {
            Ok(())
        } else {
            Err(Error::invalid("meshgen", format!("unusable {self:?}")))
        }
    }
}

/// A 32-bit hash of a few numbers (deterministic layout and noise).
fn hash(values: &[u32]) -> u32 {
    let mut h: u32 = 0x811c_9dc5;
    for &v in values {
        h ^= v;
        h = h.wrapping_mul(0x0100_0193);
        h ^= h >> 15;
        h = h.wrapping_mul(0x2c1b_3c6d);
        h ^= h >> 12;
    }
    h
}

/// `hash` in [0, 1).
fn unit(values: &[u32]) -> f32 {
    (hash(values) >> 8) as f32 / (1u32 << 24) as f32
}

/// Texture `t`: bricks of a colour of its own with mortar lines, and pixel noise (so the
/// PNG compresses like a photograph's, not like a flat pattern's).
fn texture(t: usize, size: u32) -> image::RgbImage {
    let base = [
        60 + (hash(&[t as u32, 1]) % 150) as i32,
        60 + (hash(&[t as u32, 2]) % 150) as i32,
        60 + (hash(&[t as u32, 3]) % 150) as i32,
    ];
    let brick = (size / 16).max(2);
    image::RgbImage::from_fn(size, size, |x, y| {
        let row = y / brick;
        let shift = if row % 2 == 1 { brick } else { 0 };
        let mortar = y % brick == 0 || (x + shift) % (2 * brick) == 0;
        let n = hash(&[x, y, t as u32]);
        let shade = if mortar { -50 } else { 0 } + (n % 33) as i32 - 16;
        let c = |k: usize| (base[k] + shade + ((n >> (8 + 4 * k)) % 9) as i32 - 4).clamp(0, 255);
        image::Rgb([c(0) as u8, c(1) as u8, c(2) as u8])
    })
}

/// What [`write_sketchup`] wrote.
#[derive(Clone, Debug)]
pub(crate) struct SketchupFiles {
    /// The OBJ (its MTL and `textures/` beside it).
    pub obj: PathBuf,
    /// Vertices written (`v` lines).
    pub vertices: usize,
}

/// Writes the SketchUp-like model of `spec` into `dir`: `sketchup.obj`, `sketchup.mtl`,
/// `textures/tex-NN.png`.
pub(crate) fn write_sketchup(dir: &Path, spec: &SketchupSpec) -> Result<SketchupFiles> {
    spec.check()?;
    let tex_dir = dir.join("textures");
    std::fs::create_dir_all(&tex_dir).map_err(io_err(&tex_dir))?;
    (0..spec.textures).into_par_iter().try_for_each(|t| {
        let path = tex_dir.join(format!("tex-{t:02}.png"));
        texture(t, spec.texture_size)
            .save(&path)
            .map_err(|e| Error::Image {
                path: path.clone(),
                message: e.to_string(),
            })
    })?;
    let mtl_path = dir.join("sketchup.mtl");
    let mut mtl = String::new();
    for m in 0..spec.materials {
        let c = |k: u32| 0.3 + 0.6 * unit(&[m as u32, k, 7]);
        mtl.push_str(&format!(
            "newmtl mat_{m:02}\nKa 0.1 0.1 0.1\nKd {:.3} {:.3} {:.3}\nKs 0.0 0.0 0.0\nNs 10\n",
            c(0),
            c(1),
            c(2)
        ));
        if m < spec.textures {
            mtl.push_str(&format!("map_Kd textures/tex-{m:02}.png\n"));
        }
        mtl.push('\n');
    }
    std::fs::write(&mtl_path, mtl).map_err(io_err(&mtl_path))?;
    let obj = dir.join("sketchup.obj");
    let file = File::create(&obj).map_err(io_err(&obj))?;
    let mut w = BufWriter::with_capacity(4 << 20, file);
    let vertices = write_sketchup_obj(&mut w, spec)
        .and_then(|v| w.flush().map(|()| v))
        .map_err(io_err(&obj))?;
    Ok(SketchupFiles { obj, vertices })
}

/// One face of a group: 4 corners, their texcoords, the normal.
type Quad = ([[f32; 3]; 4], [[f32; 2]; 4], [f32; 3]);

/// The quad with corner `o`, edges `u` and `v` (normal `u x v`, unit edges along axes),
/// texcoords in world units (so textures tile as SketchUp's do).
fn quad(o: [f32; 3], u: [f32; 3], v: [f32; 3], n: [f32; 3]) -> Quad {
    let add = |a: [f32; 3], b: [f32; 3]| [a[0] + b[0], a[1] + b[1], a[2] + b[2]];
    let len = |a: [f32; 3]| (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
    let (lu, lv) = (len(u), len(v));
    (
        [o, add(o, u), add(add(o, u), v), add(o, v)],
        [[0.0, 0.0], [lu, 0.0], [lu, lv], [0.0, lv]],
        n,
    )
}

/// The six faces of the box from `lo` to `hi`, outward.
fn box_faces(lo: [f32; 3], hi: [f32; 3]) -> [Quad; 6] {
    let (dx, dy, dz) = (hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]);
    let [x0, y0, z0] = lo;
    let [x1, y1, z1] = hi;
    [
        quad(
            [x0, y0, z1],
            [dx, 0.0, 0.0],
            [0.0, dy, 0.0],
            [0.0, 0.0, 1.0],
        ),
        quad(
            [x1, y0, z0],
            [-dx, 0.0, 0.0],
            [0.0, dy, 0.0],
            [0.0, 0.0, -1.0],
        ),
        quad(
            [x1, y0, z1],
            [0.0, 0.0, -dz],
            [0.0, dy, 0.0],
            [1.0, 0.0, 0.0],
        ),
        quad(
            [x0, y0, z0],
            [0.0, 0.0, dz],
            [0.0, dy, 0.0],
            [-1.0, 0.0, 0.0],
        ),
        quad(
            [x0, y1, z1],
            [dx, 0.0, 0.0],
            [0.0, 0.0, -dz],
            [0.0, 1.0, 0.0],
        ),
        quad(
            [x0, y0, z0],
            [dx, 0.0, 0.0],
            [0.0, 0.0, dz],
            [0.0, -1.0, 0.0],
        ),
    ]
}

/// Writes the OBJ; returns the number of vertices.
fn write_sketchup_obj(w: &mut impl Write, spec: &SketchupSpec) -> io::Result<usize> {
    writeln!(
        w,
        "# blinn-phong bench meshgen: SketchUp-like model, {} groups, {} triangles, {} materials, {} textures\nmtllib sketchup.mtl",
        spec.groups, spec.triangles, spec.materials, spec.textures
    )?;
    let extra = spec.triangles - 12 * spec.groups;
    let (quads, odd) = (extra / 2, extra % 2);
    let width = (spec.groups as f64).sqrt().ceil() as usize;
    let mut next = 1u64; // the next vertex's 1-based index
    let mut out = Vec::with_capacity(1 << 20);
    for k in 0..spec.groups {
        let (cx, cz) = ((k % width) as f32, (k / width) as f32);
        let r = |i: u32| unit(&[k as u32, i]);
        let (sx, sz, sy) = (0.3 + 0.3 * r(0), 0.3 + 0.3 * r(1), 0.2 + 2.8 * r(2));
        let lo = [cx - sx, 0.0, cz - sz];
        let hi = [cx + sx, sy, cz + sz];
        let mut faces: Vec<Quad> = box_faces(lo, hi).to_vec();
        let n_quads = quads / spec.groups + usize::from(k < quads % spec.groups);
        for q in 0..n_quads {
            // Panels stacked just above the roof, each a little higher.
            let y = sy + 0.01 * (q as f32 + 1.0);
            let (px, pz) = (sx * 0.8, sz * 0.8);
            faces.push(quad(
                [cx - px, y, cz + pz],
                [2.0 * px, 0.0, 0.0],
                [0.0, 0.0, -2.0 * pz],
                [0.0, 1.0, 0.0],
            ));
        }
        out.extend_from_slice(
            format!("g part_{k:05}\nusemtl mat_{:02}\n", spec.material(k)).as_bytes(),
        );
        for (p, _, _) in &faces {
            for c in p {
                push_line(&mut out, b"v", c);
            }
        }
        for (_, t, _) in &faces {
            for c in t {
                push_line(&mut out, b"vt", c);
            }
        }
        for (_, _, n) in &faces {
            for _ in 0..4 {
                push_line(&mut out, b"vn", n);
            }
        }
        let mut used = 0u64;
        for f in 0..faces.len() as u64 {
            let b = next + 4 * f;
            for t in [[b, b + 1, b + 2], [b, b + 2, b + 3]] {
                push_face(
                    &mut out,
                    [t[0] as u32 - 1, t[1] as u32 - 1, t[2] as u32 - 1],
                );
            }
            used += 4;
        }
        if odd == 1 && k + 1 == spec.groups {
            // One lone triangle: a roof ridge's gable.
            let b = next + used;
            for c in [[cx - sx, sy, cz], [cx + sx, sy, cz], [cx, sy + 0.3, cz]] {
                push_line(&mut out, b"v", &c);
                push_line(&mut out, b"vt", &[c[0], c[1]]);
                push_line(&mut out, b"vn", &[0.0, 0.0, 1.0]);
            }
            push_face(&mut out, [b as u32 - 1, b as u32, b as u32 + 1]);
            used += 3;
        }
        next += used;
        if out.len() > 1 << 20 {
            w.write_all(&out)?;
            out.clear();
        }
    }
    w.write_all(&out)?;
    Ok((next - 1) as usize)
}

#[cfg(test)]
mod tests {
    use std::collections::{BTreeMap, BTreeSet};

    use super::*;
    use crate::scene::MeshNormals;
    use crate::scene::mesh::load_mesh_file;

    fn temp_dir(tag: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("bp-meshgen-{tag}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    #[test]
    fn the_reference_sphere_has_the_issues_counts() {
        let s = SphereGrid::for_triangles(2_000_000);
        assert_eq!((s.triangles(), s.vertices()), (2_000_000, 1_002_001));
        let s = SphereGrid::for_triangles(10_000);
        assert!((s.triangles() as f64 / 1e4 - 1.0).abs() < 0.02, "{s:?}");
    }

    #[test]
    fn numbers_are_formatted_as_format_does() {
        for v in [
            0.0f32,
            -0.0,
            1.0,
            -1.0,
            0.5,
            -0.707_106_77,
            123.456_79,
            1e-7,
            -3e-7,
        ] {
            let mut out = Vec::new();
            push_fixed(&mut out, v);
            let expected = format!("{:.6}", f64::from(v));
            let expected = if expected == "-0.000000" {
                "0.000000".to_owned()
            } else {
                expected
            };
            assert_eq!(String::from_utf8(out).unwrap(), expected, "{v}");
        }
        let mut out = Vec::new();
        push_face(&mut out, [0, 9, 1_000_000]);
        assert_eq!(out, b"f 1/1/1 10/10/10 1000001/1000001/1000001\n");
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

    #[test]
    fn the_sketchup_like_model_has_its_groups_materials_and_textures() {
        let dir = temp_dir("sketchup");
        let spec = SketchupSpec {
            groups: 40,
            triangles: 40 * 12 + 25,
            materials: 6,
            textures: 4,
            shared_groups: 30,
            texture_size: 32,
        };
        let files = write_sketchup(&dir, &spec).unwrap();
        let file = load_mesh_file(&files.obj, 1 << 24, MeshNormals::File).unwrap();
        assert!(file.warnings.is_empty(), "{:?}", file.warnings);
        let triangles: usize = file.parts.iter().map(|p| p.mesh.triangle_count()).sum();
        let vertices: usize = file.parts.iter().map(|p| p.mesh.positions.len()).sum();
        assert_eq!((triangles, vertices), (spec.triangles, files.vertices));
        let groups: BTreeSet<&str> = file.parts.iter().map(|p| p.name.as_str()).collect();
        assert_eq!(groups.len(), spec.groups);
        let mut by_texture: BTreeMap<PathBuf, usize> = BTreeMap::new();
        let mut materials = BTreeSet::new();
        for p in &file.parts {
            let m = p.material.as_ref().expect("every group has a material");
            materials.insert(m.name.clone());
            if let Some(t) = &m.diffuse_texture {
                *by_texture.entry(t.clone()).or_default() += 1;
            }
        }
        assert_eq!(materials.len(), spec.materials);
        assert_eq!(by_texture.len(), spec.textures);
        assert_eq!(by_texture.values().max(), Some(&spec.shared_groups));
        for t in by_texture.keys() {
            let img = crate::scene::mesh::load_texture(t).unwrap();
            assert_eq!(img.dimensions(), (32, 32));
        }
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
