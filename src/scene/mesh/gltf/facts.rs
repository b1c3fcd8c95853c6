//! What `info` says of a glTF file beyond its parts: its nodes, primitives by mode,
//! materials, images, cameras and lights, and the extensions it uses, read or ignored.

use std::collections::BTreeMap;

use ::gltf::json::material::AlphaMode;
use ::gltf::json::validation::Checked;

use super::{READ_EXTENSIONS, instances, parse};

/// `key: value` lines about the glTF file `bytes`; an unreadable file is the loader's
/// refusal.
pub(crate) fn describe(bytes: &[u8]) -> Result<Vec<String>, String> {
    let p = parse(bytes)?;
    let root = &p.root;
    let drawn = instances(root)?;
    let mut lines = Vec::new();
    let generator = root.asset.generator.as_deref().unwrap_or("not named");
    lines.push(format!(
        "glTF: version {}, generator {generator}{}",
        root.asset.version,
        if p.blob.is_some() {
            ", binary (.glb)"
        } else {
            ""
        }
    ));
    lines.push(format!(
        "nodes: {} ({} instances with a mesh in the default scene)",
        root.nodes.len(),
        drawn.len()
    ));
    let mut modes: BTreeMap<String, usize> = BTreeMap::new();
    for (n, _) in &drawn {
        let Some(mesh) = root.nodes[*n].mesh.and_then(|m| root.meshes.get(m.value())) else {
            continue;
        };
        for prim in &mesh.primitives {
            let mode = match prim.mode {
                Checked::Valid(m) => format!("{m:?}"),
                Checked::Invalid => "invalid".into(),
            };
            *modes.entry(mode).or_default() += 1;
        }
    }
    let modes: Vec<String> = modes.iter().map(|(m, k)| format!("{k} {m}")).collect();
    lines.push(format!(
        "primitives in the default scene: {} (Points, Lines, LineLoop, LineStrip skipped)",
        if modes.is_empty() {
            "none".to_owned()
        } else {
            modes.join(", ")
        }
    ));
    let count = |mode: AlphaMode| {
        root.materials
            .iter()
            .filter(|m| m.alpha_mode == Checked::Valid(mode))
            .count()
    };
    lines.push(format!(
        "glTF materials: {} ({} OPAQUE, {} MASK as cut-outs, {} BLEND drawn opaque; {} \
         double-sided)",
        root.materials.len(),
        count(AlphaMode::Opaque),
        count(AlphaMode::Mask),
        count(AlphaMode::Blend),
        root.materials.iter().filter(|m| m.double_sided).count()
    ));
    let embedded = root
        .images
        .iter()
        .filter(|i| {
            i.buffer_view.is_some() || i.uri.as_deref().is_some_and(|u| u.starts_with("data:"))
        })
        .count();
    lines.push(format!(
        "images: {} ({embedded} embedded, {} files); textures: {}",
        root.images.len(),
        root.images.len() - embedded,
        root.textures.len()
    ));
    let lights = root
        .extensions
        .as_ref()
        .and_then(|e| e.khr_lights_punctual.as_ref())
        .map_or(0, |l| l.lights.len());
    lines.push(format!(
        "cameras: {} (the first drawn with --camera file); lights (KHR_lights_punctual): \
         {lights} (drawn with --lights file)",
        root.cameras.len()
    ));
    let all = super::node_instances(root)?;
    match super::view::read(root, &all) {
        Ok(v) => {
            if let Some(c) = &v.camera {
                let kind = match c.projection {
                    super::view::Projection::Perspective { yfov, .. } => {
                        format!("perspective, yfov {:.1} degrees", yfov.to_degrees())
                    }
                    super::view::Projection::Orthographic => {
                        "orthographic (--camera file refuses it)".to_owned()
                    }
                };
                let e = c.eye;
                lines.push(format!(
                    "first camera: {}, {kind}, at [{}, {}, {}]",
                    c.what, e.x, e.y, e.z
                ));
            }
            if !v.lights.is_empty() {
                let mut kinds: BTreeMap<&str, usize> = BTreeMap::new();
                for l in &v.lights {
                    let k = match l.kind {
                        super::view::LightKind::Directional => "directional",
                        super::view::LightKind::Point => "point",
                        super::view::LightKind::Spot { .. } => "spot",
                    };
                    *kinds.entry(k).or_default() += 1;
                }
                let kinds: Vec<String> = kinds.iter().map(|(k, n)| format!("{n} {k}")).collect();
                lines.push(format!(
                    "lights the default scene places: {}",
                    kinds.join(", ")
                ));
            }
        }
        Err(e) => lines.push(format!("cameras and lights: not drawable ({e})")),
    }
    lines.push(format!(
        "not drawn: {} animations, {} skins (drawn in the pose stored), {} meshes with morph \
         targets (drawn without them)",
        root.animations.len(),
        root.skins.len(),
        root.meshes
            .iter()
            .filter(|m| m.primitives.iter().any(|p| p.targets.is_some()))
            .count()
    ));
    let (read, ignored): (Vec<&String>, Vec<&String>) = root
        .extensions_used
        .iter()
        .partition(|e| READ_EXTENSIONS.contains(&e.as_str()));
    let list = |v: &[&String]| {
        if v.is_empty() {
            "none".to_owned()
        } else {
            v.iter().map(|s| s.as_str()).collect::<Vec<_>>().join(", ")
        }
    };
    lines.push(format!(
        "extensions used: read {}; ignored {}",
        list(&read),
        list(&ignored)
    ));
    Ok(lines)
}
