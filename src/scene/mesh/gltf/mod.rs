//! glTF 2.0: a `.gltf` file with its buffers and images (beside it or in `data:` URIs), or
//! one `.glb`.
//!
//! The `gltf` crate parses the JSON and the GLB container; every reference between the
//! file's parts is looked up here, and buffers, accessors and images are read here
//! ([`accessor`], [`material`]), each byte range checked, so that a malformed file is
//! refused by name, never a panic.
//!
//! What is drawn: the default scene (`scene`, else the first; a file without scenes draws
//! every node that is no node's child), its node hierarchy with each node's `matrix` or
//! translation, rotation and scale composed in f64 and baked into the positions (normals by
//! the inverse transpose, the winding reversed under a mirroring transform, as the
//! specification says), every primitive of mode `TRIANGLES`, `TRIANGLE_STRIP` or
//! `TRIANGLE_FAN`, indexed or not, with any component type the specification allows
//! (normalized integers and `KHR_mesh_quantization` too). Points and lines are skipped with
//! a warning, as OBJ's are. Each primitive of each node becomes one part (see
//! [`MeshPart`]). `NORMAL` is kept; a primitive without it gets flat normals, as the
//! specification says. The base colour texture's `TEXCOORD_n` (with its
//! `KHR_texture_transform`) becomes the texcoords, `v` flipped to the OBJ convention;
//! `COLOR_0` becomes vertex colours. Materials: see [`material`].
//!
//! Refused by name: Draco and meshopt compression (and any other required extension not
//! read here), a buffer that is missing or shorter than its `byteLength`, an accessor or
//! buffer view past the end of what holds it, an index out of range, a position or normal
//! that is not finite, a cycle in the node hierarchy, and a file that is not glTF 2.0.

use std::path::Path;

use ::gltf::json::Root;
use ::gltf::json::accessor::Type;
use ::gltf::json::mesh::{Mode, Semantic};
use ::gltf::json::validation::Checked;
use glam::{DMat3, DMat4, DQuat, DVec3, Vec2, Vec3};

use super::{Mesh, MeshFile, MeshNormals, MeshPart, Topology, file_error, over_budget};
use crate::error::Result;
use crate::scene::warnings::{WarningKind, Warnings};

mod accessor;
pub(crate) mod facts;
pub(crate) mod material;
#[cfg(test)]
mod tests;
pub(crate) mod view;
#[cfg(test)]
pub(crate) mod write;

use accessor::{Buffers, Expect};

/// Extensions that make a file unreadable here when required, with what they are.
const COMPRESSION: &[(&str, &str)] = &[
    ("KHR_draco_mesh_compression", "Draco-compressed meshes"),
    ("EXT_meshopt_compression", "meshopt-compressed buffers"),
    ("KHR_meshopt_compression", "meshopt-compressed buffers"),
];

/// Extensions a file may require: read here (`KHR_lights_punctual` drawn with `--lights
/// file`, and safe to draw without).
pub(crate) const READ_EXTENSIONS: &[&str] = &[
    "KHR_texture_transform",
    "KHR_materials_pbrSpecularGlossiness",
    "KHR_materials_emissive_strength",
    "KHR_mesh_quantization",
    "KHR_lights_punctual",
];

/// The most node instances a scene may have (a node reached through several parents is
/// one instance each): guards against a file whose hierarchy multiplies.
const MAX_NODE_INSTANCES: usize = 1 << 16;

/// Whether the file at `path`, whose first bytes are `head`, is glTF: the GLB magic
/// `glTF`, the extension `.gltf`, or JSON text with an `"asset"` key in its head.
pub(crate) fn is_gltf(path: &Path, head: &[u8]) -> bool {
    if head.starts_with(b"glTF") {
        return true;
    }
    let ext = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("gltf"));
    let text = head.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(head);
    let start = text
        .iter()
        .position(|c| !c.is_ascii_whitespace())
        .unwrap_or(text.len());
    let text = &text[start..];
    ext || (text.starts_with(b"{") && text.windows(7).any(|w| w == b"\"asset\""))
}

/// A parsed file: its JSON, checked, and a GLB's binary chunk.
pub(crate) struct Parsed {
    pub root: Root,
    pub blob: Option<Vec<u8>>,
}

/// Parses `bytes` (a `.gltf`'s text or a `.glb`), refusing what is not glTF 2.0 or
/// requires an extension not read here.
///
/// The crate's validation is not run: it indexes the accessors unchecked (a `POSITION`
/// out of range panics), refuses a `POSITION` accessor without `min` and `max` (which
/// nothing here needs) and custom attributes (`_BATCHID`). Every reference is looked up
/// here instead, and a missing one is refused by name.
pub(crate) fn parse(bytes: &[u8]) -> std::result::Result<Parsed, String> {
    // The crate subtracts the header's size from the length it gives unchecked (a panic
    // in a debug build): a length shorter than the header is refused here.
    if bytes.starts_with(b"glTF") {
        let length = bytes
            .get(8..12)
            .map(|b| u32::from_le_bytes([b[0], b[1], b[2], b[3]]));
        match length {
            None => {
                return Err(format!(
                    "a binary glTF (.glb) file of {} bytes, shorter than its 12-byte header",
                    bytes.len()
                ));
            }
            Some(n) if n < 12 => {
                return Err(format!(
                    "a binary glTF (.glb) file whose header gives a length of {n} bytes, less \
                     than the header itself"
                ));
            }
            Some(_) => {}
        }
    }
    let g = ::gltf::Gltf::from_slice_without_validation(bytes).map_err(|e| {
        let what = if bytes.starts_with(b"glTF") {
            "a binary glTF (.glb) file that cannot be read"
        } else {
            "not a glTF 2.0 file"
        };
        format!("{what}: {e}")
    })?;
    let blob = g.blob;
    let root = g.document.into_json();
    let version = &root.asset.version;
    if !version.starts_with("2.") {
        return Err(format!(
            "glTF version {version:?}: only glTF 2.0 is read (convert a glTF 1.0 file first)"
        ));
    }
    for ext in &root.extensions_required {
        if let Some((_, what)) = COMPRESSION.iter().find(|(name, _)| name == ext) {
            return Err(format!(
                "{what} ({ext}, in extensionsRequired) are not read here; decompress the file \
                 first (for example with gltf-transform)"
            ));
        }
        if !READ_EXTENSIONS.contains(&ext.as_str()) {
            return Err(format!(
                "the file requires the extension {ext} (extensionsRequired), which is not read \
                 here"
            ));
        }
    }
    Ok(Parsed { root, blob })
}

/// Loads the glTF file `path` (its `bytes`, already read); see the module's docs.
/// `normals` as for the other formats: `auto` and `file` keep the file's normals (flat
/// ones where a primitive has none: the specification leaves nothing to correct),
/// `smooth` and `faceted` replace them. At most `max_triangles` triangles.
pub(crate) fn load_gltf(
    path: &Path,
    bytes: &[u8],
    max_triangles: usize,
    normals: MeshNormals,
) -> Result<MeshFile> {
    let err = |m: String| file_error(path, m);
    let Parsed { root, blob } = parse(bytes).map_err(err)?;
    let mut buffers = Buffers::new(&root, path, blob);
    let mut warnings = Warnings::default();
    let mut materials = material::Materials::new(path, &root);
    let mut parts = Vec::new();
    let mut triangles = 0usize;
    let mut skipped = 0usize;
    let all = node_instances(&root).map_err(err)?;
    let view = view::read(&root, &all).unwrap_or_else(|e| view::FileView {
        broken: Some(e),
        ..Default::default()
    });
    for &(n, world) in &all {
        let node = &root.nodes[n];
        let Some(m) = node.mesh.map(|m| m.value()) else {
            continue;
        };
        let Some(mesh) = root.meshes.get(m) else {
            return Err(err(format!("nodes[{n}].mesh: meshes[{m}] does not exist")));
        };
        let name = node
            .name
            .clone()
            .or_else(|| mesh.name.clone())
            .unwrap_or_else(|| format!("nodes[{n}]"));
        for (j, prim) in mesh.primitives.iter().enumerate() {
            let what = format!("meshes[{m}].primitives[{j}]");
            let mode = match prim.mode {
                Checked::Valid(mode) => mode,
                Checked::Invalid => return Err(err(format!("{what}.mode is invalid"))),
            };
            if !matches!(
                mode,
                Mode::Triangles | Mode::TriangleStrip | Mode::TriangleFan
            ) {
                skipped += 1;
                warnings.add(path, WarningKind::LinesAndPoints, None, || {
                    format!("{what} (mode {mode:?})")
                });
                continue;
            }
            let mapped = prim
                .material
                .map(|k| materials.get(k.value(), &mut buffers, &mut warnings))
                .transpose()
                .map_err(err)?;
            let source = Primitive {
                root: &root,
                prim,
                mode,
                what: &what,
                world,
                mapped: mapped.as_ref(),
            };
            let left = max_triangles - triangles;
            let Some(part_mesh) = source
                .build(&mut buffers, left, normals, &mut warnings, path)
                .map_err(|e| match e {
                    Built::Error(m) => err(m),
                    Built::OverBudget(count) => over_budget(
                        path,
                        format_args!("more than {} triangles", triangles + count),
                        max_triangles,
                    ),
                })?
            else {
                continue;
            };
            let (mesh, origin) = part_mesh;
            triangles += mesh.triangle_count();
            let part_name = if mesh_primitives(&root, m) > 1 {
                format!("{name}#{j}")
            } else {
                name.clone()
            };
            parts.push(MeshPart {
                name: part_name,
                mesh,
                material: mapped.map(|m| m.material),
                origin,
            });
        }
    }
    if parts.is_empty() {
        let why = if skipped > 0 {
            format!("its default scene has only points and lines ({skipped} primitives)")
        } else {
            "its default scene draws no mesh".to_owned()
        };
        return Err(err(format!("no triangles: {why}")));
    }
    Ok(MeshFile {
        parts,
        warnings,
        view,
    })
}

fn mesh_primitives(root: &Root, m: usize) -> usize {
    root.meshes.get(m).map_or(0, |m| m.primitives.len())
}

/// What a primitive's reading failed on.
enum Built {
    /// A refusal, in words.
    Error(String),
    /// More triangles than were left: how many it has.
    OverBudget(usize),
}

impl From<String> for Built {
    fn from(s: String) -> Self {
        Built::Error(s)
    }
}

/// One primitive of one node, to be read.
struct Primitive<'a> {
    root: &'a Root,
    prim: &'a ::gltf::json::mesh::Primitive,
    mode: Mode,
    what: &'a str,
    world: DMat4,
    mapped: Option<&'a material::Mapped>,
}

impl Primitive<'_> {
    /// The attribute `semantic`'s accessor, if the primitive has it.
    fn attribute(&self, semantic: Semantic) -> Option<usize> {
        self.prim
            .attributes
            .get(&Checked::Valid(semantic))
            .map(|a| a.value())
    }

    /// The mesh (relative to its origin) and its origin, or `None` when it has no triangles.
    fn build(
        &self,
        buffers: &mut Buffers,
        left: usize,
        normals: MeshNormals,
        warnings: &mut Warnings,
        path: &Path,
    ) -> std::result::Result<Option<(Mesh, DVec3)>, Built> {
        let (root, what) = (self.root, self.what);
        let Some(pos) = self.attribute(Semantic::Positions) else {
            let draco = root
                .extensions_used
                .iter()
                .any(|e| e == "KHR_draco_mesh_compression");
            let hint = if draco {
                " (its data is only in a Draco-compressed form, which is not read here)"
            } else {
                ""
            };
            return Err(format!("{what} has no POSITION attribute{hint}").into());
        };
        // The corners, before reading anything large: the budget first.
        let corners = match self.prim.indices {
            Some(i) => root.accessors.get(i.value()).map_or(0, |a| a.count.0),
            None => root.accessors.get(pos).map_or(0, |a| a.count.0),
        } as usize;
        let count = match self.mode {
            Mode::Triangles => corners / 3,
            _ => corners.saturating_sub(2),
        };
        if count > left {
            return Err(Built::OverBudget(count));
        }
        let vec3 = Expect {
            types: &[Type::Vec3],
            integers: true,
        };
        let p = accessor::read(root, buffers, pos, &format!("POSITION of {what}"), &vec3)?;
        let n = p.count();
        let corner_list: Vec<u32> = match self.prim.indices {
            Some(i) => {
                let scalar = Expect {
                    types: &[Type::Scalar],
                    integers: true,
                };
                let idx = accessor::read(
                    root,
                    buffers,
                    i.value(),
                    &format!("indices of {what}"),
                    &scalar,
                )?;
                let mut out = Vec::with_capacity(idx.values.len());
                for (k, &v) in idx.values.iter().enumerate() {
                    if !(0.0..n as f64).contains(&v) {
                        return Err(format!(
                            "indices of {what} (accessors[{}]): index {v} (at {k}) is out of \
                             range for {n} vertices",
                            i.value()
                        )
                        .into());
                    }
                    out.push(v as u32);
                }
                out
            }
            None => (0..n as u32).collect(),
        };
        let mut indices = assemble(self.mode, &corner_list);
        if self.mode == Mode::Triangles && !corner_list.len().is_multiple_of(3) {
            warnings.add(path, WarningKind::InvalidFace, None, || {
                format!(
                    "{what}: {} indices, not a multiple of 3 (the last {} dropped)",
                    corner_list.len(),
                    corner_list.len() % 3
                )
            });
        }
        if indices.is_empty() {
            return Ok(None);
        }
        // Positions in the file's world space, f64, then relative to a local origin.
        let mut world = Vec::with_capacity(n);
        for v in 0..n {
            let c = p.get(v);
            let q = self.world.transform_point3(DVec3::new(c[0], c[1], c[2]));
            if !q.is_finite() {
                return Err(format!(
                    "POSITION of {what} (accessors[{pos}]): vertex {v} is not finite ({:?})",
                    [c[0], c[1], c[2]]
                )
                .into());
            }
            world.push(q);
        }
        let origin = super::obj::local_origin(world[0]);
        let positions: Vec<Vec3> = world.iter().map(|q| (*q - origin).as_vec3()).collect();
        let linear = DMat3::from_mat4(self.world);
        let det = linear.determinant();
        if det < 0.0 {
            // A mirroring transform turns the winding round: the specification reverses it.
            for t in indices.chunks_exact_mut(3) {
                t.swap(1, 2);
            }
        }
        let file_normals = match self.attribute(Semantic::Normals) {
            Some(a) => {
                let what = format!("NORMAL of {what}");
                let r = accessor::read_per_vertex(root, buffers, a, &what, &vec3, n)?;
                let m = if det != 0.0 {
                    linear.inverse().transpose()
                } else {
                    DMat3::ZERO
                };
                let mut out = Vec::with_capacity(n);
                for v in 0..n {
                    let c = r.get(v);
                    let d = DVec3::new(c[0], c[1], c[2]);
                    if !d.is_finite() {
                        return Err(format!(
                            "{what} (accessors[{a}]): vertex {v} is not finite ({:?})",
                            [c[0], c[1], c[2]]
                        )
                        .into());
                    }
                    out.push((m * d).normalize_or_zero().as_vec3());
                }
                Some(out)
            }
            None => None,
        };
        let texcoords = match self.mapped.and_then(|m| m.texcoord) {
            Some((set, uv)) => match self.attribute(Semantic::TexCoords(set)) {
                Some(a) => {
                    let vec2 = Expect {
                        types: &[Type::Vec2],
                        integers: true,
                    };
                    let what = format!("TEXCOORD_{set} of {what}");
                    let r = accessor::read_per_vertex(root, buffers, a, &what, &vec2, n)?;
                    let mut out = Vec::with_capacity(n);
                    for v in 0..n {
                        let c = r.get(v);
                        let t = uv.apply(c[0], c[1]);
                        if !t.is_finite() {
                            return Err(format!(
                                "{what} (accessors[{a}]): vertex {v} is not finite"
                            )
                            .into());
                        }
                        out.push(t);
                    }
                    Some(out)
                }
                None => None,
            },
            None => None,
        };
        let colors = match self.attribute(Semantic::Colors(0)) {
            Some(a) => {
                let colour = Expect {
                    types: &[Type::Vec3, Type::Vec4],
                    integers: true,
                };
                let what = format!("COLOR_0 of {what}");
                let r = accessor::read_per_vertex(root, buffers, a, &what, &colour, n)?;
                // Vertex colours replace the material's diffuse (and ambient) reflectance:
                // they carry the material's factor, as glTF multiplies the two.
                let f = self.mapped.map_or([1.0; 3], |m| m.color_factor);
                let mut out = Vec::with_capacity(n);
                for v in 0..n {
                    let c = r.get(v);
                    let rgb = Vec3::new(
                        (c[0] * f64::from(f[0])) as f32,
                        (c[1] * f64::from(f[1])) as f32,
                        (c[2] * f64::from(f[2])) as f32,
                    );
                    if !rgb.is_finite() {
                        return Err(
                            format!("{what} (accessors[{a}]): vertex {v} is not finite").into()
                        );
                    }
                    out.push(rgb);
                }
                Some(out)
            }
            None => None,
        };
        let has_normals = file_normals.is_some();
        let mut mesh = Mesh {
            normals: file_normals.unwrap_or_else(|| vec![Vec3::ZERO; n]),
            positions,
            texcoords,
            colors,
            indices,
            topology: Topology::Triangles,
        };
        mesh = match normals {
            MeshNormals::Smooth => {
                mesh.smooth_normals_by_position();
                mesh
            }
            MeshNormals::Faceted => mesh.flat_shaded(),
            MeshNormals::Auto | MeshNormals::File if !has_normals => mesh.flat_shaded(),
            MeshNormals::Auto | MeshNormals::File => mesh,
        };
        mesh.validate(path)
            .map_err(|e| Built::Error(e.to_string()))?;
        Ok(Some((mesh, origin)))
    }
}

/// The triangles of `corners` drawn in `mode`, as the specification's section 3.7.2.1
/// lists them: a strip's triangle `i` is `(i, i + 1 + i % 2, i + 2 - i % 2)`, a fan's
/// `(i + 1, i + 2, 0)`; a list's last incomplete triangle is dropped.
fn assemble(mode: Mode, corners: &[u32]) -> Vec<u32> {
    let c = corners;
    match mode {
        Mode::TriangleStrip => (0..c.len().saturating_sub(2))
            .flat_map(|i| [c[i], c[i + 1 + i % 2], c[i + 2 - i % 2]])
            .collect(),
        Mode::TriangleFan => (0..c.len().saturating_sub(2))
            .flat_map(|i| [c[i + 1], c[i + 2], c[0]])
            .collect(),
        _ => c[..c.len() - c.len() % 3].to_vec(),
    }
}

/// The nodes of the default scene that have a mesh, each with its world matrix (f64), in
/// depth-first order; refuses a cycle and a missing node by name.
pub(crate) fn instances(root: &Root) -> std::result::Result<Vec<(usize, DMat4)>, String> {
    let mut all = node_instances(root)?;
    all.retain(|&(n, _)| root.nodes[n].mesh.is_some());
    Ok(all)
}

/// Every node instance of the default scene with its world matrix (f64), in depth-first
/// order (a node reached through several parents once per path); refuses a cycle and a
/// missing node by name.
pub(crate) fn node_instances(root: &Root) -> std::result::Result<Vec<(usize, DMat4)>, String> {
    let scene = root
        .scene
        .map(|s| s.value())
        .or((!root.scenes.is_empty()).then_some(0));
    let tops: Vec<usize> = match scene {
        Some(s) => root
            .scenes
            .get(s)
            .ok_or_else(|| format!("scene: scenes[{s}] does not exist"))?
            .nodes
            .iter()
            .map(|n| n.value())
            .collect(),
        None => {
            let mut child = vec![false; root.nodes.len()];
            for c in root.nodes.iter().flat_map(|n| n.children.iter().flatten()) {
                if let Some(x) = child.get_mut(c.value()) {
                    *x = true;
                }
            }
            (0..root.nodes.len()).filter(|&i| !child[i]).collect()
        }
    };
    enum Step {
        Enter(usize, DMat4),
        Leave(usize),
    }
    let mut on_path = vec![false; root.nodes.len()];
    let mut stack: Vec<Step> = tops
        .iter()
        .rev()
        .map(|&n| Step::Enter(n, DMat4::IDENTITY))
        .collect();
    let mut out = Vec::new();
    let mut visits = 0usize;
    while let Some(step) = stack.pop() {
        let (n, parent) = match step {
            Step::Leave(n) => {
                on_path[n] = false;
                continue;
            }
            Step::Enter(n, parent) => (n, parent),
        };
        let Some(node) = root.nodes.get(n) else {
            return Err(format!("nodes[{n}] does not exist"));
        };
        if on_path[n] {
            return Err(format!(
                "nodes[{n}]: the node hierarchy has a cycle (nodes[{n}] is its own ancestor)"
            ));
        }
        visits += 1;
        if visits > MAX_NODE_INSTANCES {
            return Err(format!(
                "the node hierarchy has more than {MAX_NODE_INSTANCES} node instances"
            ));
        }
        let world = parent * local_matrix(node).map_err(|e| format!("nodes[{n}]: {e}"))?;
        out.push((n, world));
        on_path[n] = true;
        stack.push(Step::Leave(n));
        for c in node.children.iter().flatten().rev() {
            stack.push(Step::Enter(c.value(), world));
        }
    }
    Ok(out)
}

/// A node's own transform: its `matrix` (column-major), else `T * R * S`.
fn local_matrix(node: &::gltf::json::Node) -> std::result::Result<DMat4, String> {
    let m = match node.matrix {
        Some(m) => DMat4::from_cols_array(&m.map(f64::from)),
        None => {
            let t = node.translation.unwrap_or([0.0; 3]).map(f64::from);
            let r = node
                .rotation
                .map_or([0.0, 0.0, 0.0, 1.0], |q| q.0)
                .map(f64::from);
            let s = node.scale.unwrap_or([1.0; 3]).map(f64::from);
            let q = DQuat::from_xyzw(r[0], r[1], r[2], r[3]);
            let len = q.length();
            if len.is_nan() || len <= 0.0 {
                return Err(format!("rotation {r:?} is not a rotation"));
            }
            DMat4::from_scale_rotation_translation(DVec3::from(s), q.normalize(), DVec3::from(t))
        }
    };
    if !m.is_finite() {
        return Err("its transform is not finite".into());
    }
    Ok(m)
}

/// A texcoord transform (`KHR_texture_transform`: `offset`, `rotation`, `scale`) applied
/// in glTF's texture space (origin top-left), then `v` flipped to the OBJ convention.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct UvTransform {
    pub offset: [f64; 2],
    pub rotation: f64,
    pub scale: [f64; 2],
}

impl Default for UvTransform {
    fn default() -> Self {
        UvTransform {
            offset: [0.0; 2],
            rotation: 0.0,
            scale: [1.0; 2],
        }
    }
}

impl UvTransform {
    /// `T * R * S * (u, v)` as the extension defines them (`R` = `[[cos, sin], [-sin,
    /// cos]]`), then `v` flipped: the texcoord as this project draws it.
    pub(crate) fn apply(&self, u: f64, v: f64) -> Vec2 {
        let (x, y) = (u * self.scale[0], v * self.scale[1]);
        let (s, c) = self.rotation.sin_cos();
        let (x, y) = (c * x + s * y, -s * x + c * y);
        let (x, y) = (x + self.offset[0], y + self.offset[1]);
        Vec2::new(x as f32, (1.0 - y) as f32)
    }
}
