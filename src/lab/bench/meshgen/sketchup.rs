//! The "SketchUp-like" OBJ: thousands of small textured groups (boxes with quads on top)
//! over a few materials and texture PNGs, most groups on one texture, with its MTL and its
//! textures, laid out and coloured by a deterministic hash.

use std::fs::File;
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};

use rayon::prelude::*;

use super::io_err;
use super::text::{push_face, push_line};
use crate::error::{Error, Result};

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

    use super::super::tests::temp_dir;
    use super::*;
    use crate::scene::MeshNormals;
    use crate::scene::mesh::load_mesh_file;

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
