//! glTF materials in the tutorial's terms: a physically based material becomes a
//! Blinn-Phong one by one rule, the same on every backend (it is decided here, at load,
//! and the backends draw the [`ObjMaterial`] it gives as they draw an MTL's).
//!
//! | glTF | Blinn-Phong |
//! | --- | --- |
//! | `baseColorFactor` (rgb) x base colour texture | diffuse and ambient reflectance: `base * (1 - metallic)`, the texture multiplied in as `map_Kd` is |
//! | `metallicFactor` | specular reflectance `mix(0.04, base, metallic)` (the Fresnel reflectance at normal incidence: 4% for a dielectric, the base colour for a metal) |
//! | `roughnessFactor` | shininess `2 / alpha^2 - 2` with `alpha = roughness^2`, clamped to `[1, 128]` ([`shininess_from_roughness`]) |
//! | `emissiveFactor` x `KHR_materials_emissive_strength` | emission |
//! | `alphaMode` `MASK`, `alphaCutoff` (0.5) | the cut-out test on the texture's alpha times the factor's |
//! | `alphaMode` `BLEND` | drawn opaque, with a warning (no blending here) |
//! | `OPAQUE` | the texture's alpha ignored (made 255) |
//! | `doubleSided` | never culled as a closed object ([`ObjMaterial::double_sided`]) |
//! | `KHR_materials_pbrSpecularGlossiness` | diffuse = `diffuseFactor` x `diffuseTexture`, specular = `specularFactor`, shininess from `1 - glossinessFactor` as from roughness |
//! | `COLOR_0` | vertex colours times the diffuse reflectance above |
//!
//! Colours are taken as the numbers they are, as MTL colours are: no colour-space
//! conversion (the tutorial's shaders and framebuffer have none). Not drawn, with a
//! warning: normal, occlusion, metallic-roughness and emissive textures. A primitive with
//! no material gets the project's default material, as an OBJ face without `usemtl` does
//! (glTF's default, a rough white metal, draws almost black under one light).

use std::collections::HashMap;
use std::path::Path;
use std::sync::Arc;

use ::gltf::json::Root;
use ::gltf::json::material::AlphaMode;
use ::gltf::json::validation::Checked;

use super::UvTransform;
use super::accessor::{self, Buffers};
use crate::scene::mesh::{DecodedTexture, ObjMaterial};
use crate::scene::warnings::{WarningKind, Warnings};

/// The shininess range the rule clamps to: 1 (at shininess 0, `pow(x, 0)` would light
/// every point of a surface alike) to 128 (the fixed-function pipeline's largest).
pub(crate) const SHININESS_RANGE: (f32, f32) = (1.0, 128.0);

/// The Blinn-Phong exponent that gives the same highlight width as a GGX (Trowbridge-Reitz)
/// lobe of `roughness`: the usual correspondence `s = 2 / alpha^2 - 2` (Walter et al. 2007,
/// Karis 2013) with glTF's `alpha = roughness^2`, clamped to [`SHININESS_RANGE`].
/// `roughness` is clamped to `[0, 1]` first, as glTF says it is.
pub(crate) fn shininess_from_roughness(roughness: f32) -> f32 {
    let r = f64::from(roughness.clamp(0.0, 1.0));
    let alpha = r * r;
    let s = 2.0 / (alpha * alpha) - 2.0;
    (s as f32).clamp(SHININESS_RANGE.0, SHININESS_RANGE.1)
}

/// One glTF material mapped: what its primitives are drawn with.
#[derive(Clone, Debug)]
pub(crate) struct Mapped {
    /// The Blinn-Phong material.
    pub material: ObjMaterial,
    /// The base colour texture's texcoord set and transform, when it has a texture.
    pub texcoord: Option<(u32, UvTransform)>,
    /// What `COLOR_0` is multiplied by: the diffuse reflectance vertex colours replace.
    pub color_factor: [f32; 3],
}

/// The file's materials, each mapped once, and its images, each decoded once per alpha
/// treatment.
pub(super) struct Materials<'a> {
    path: &'a Path,
    root: &'a Root,
    mapped: HashMap<usize, Mapped>,
    /// Per (image, MASK factor alpha bits or `None` for opaque): the texture, `None`
    /// where its file is missing.
    images: HashMap<(usize, Option<u32>), Option<DecodedTexture>>,
}

impl<'a> Materials<'a> {
    pub(super) fn new(path: &'a Path, root: &'a Root) -> Self {
        Materials {
            path,
            root,
            mapped: HashMap::new(),
            images: HashMap::new(),
        }
    }

    /// Material `index`, mapped (see the module's table).
    pub(super) fn get(
        &mut self,
        index: usize,
        buffers: &mut Buffers,
        warnings: &mut Warnings,
    ) -> Result<Mapped, String> {
        if let Some(m) = self.mapped.get(&index) {
            return Ok(m.clone());
        }
        let root = self.root;
        let Some(m) = root.materials.get(index) else {
            return Err(format!("materials[{index}] does not exist"));
        };
        let name = m
            .name
            .clone()
            .unwrap_or_else(|| format!("materials[{index}]"));
        let ext = m.extensions.as_ref();
        let sg = ext.and_then(|e| e.pbr_specular_glossiness.as_ref());
        let pbr = &m.pbr_metallic_roughness;
        let (base, diffuse, specular, shininess, texture) = match sg {
            Some(sg) => {
                let f = sg.diffuse_factor.0;
                let base = [f[0], f[1], f[2], f[3]];
                let rough = 1.0 - sg.glossiness_factor.0;
                (
                    base,
                    [f[0], f[1], f[2]],
                    sg.specular_factor.0,
                    shininess_from_roughness(rough),
                    sg.diffuse_texture.as_ref(),
                )
            }
            None => {
                let b = pbr.base_color_factor.0;
                let metal = pbr.metallic_factor.0.clamp(0.0, 1.0);
                let rgb = [b[0], b[1], b[2]];
                let mix = |c: f32| 0.04 * (1.0 - metal) + c * metal;
                (
                    b,
                    rgb.map(|c| c * (1.0 - metal)),
                    rgb.map(mix),
                    shininess_from_roughness(pbr.roughness_factor.0),
                    pbr.base_color_texture.as_ref(),
                )
            }
        };
        let mode = match m.alpha_mode {
            Checked::Valid(a) => a,
            Checked::Invalid => return Err(format!("materials[{index}].alphaMode is invalid")),
        };
        if mode == AlphaMode::Blend {
            warnings.add(self.path, WarningKind::BlendDrawnOpaque, None, || {
                format!("material {name:?}")
            });
        }
        let ignored: Vec<&str> = [
            (m.normal_texture.is_some(), "normal"),
            (m.occlusion_texture.is_some(), "occlusion"),
            (m.emissive_texture.is_some(), "emissive"),
            (
                sg.is_none() && pbr.metallic_roughness_texture.is_some(),
                "metallic-roughness",
            ),
            (
                sg.is_some_and(|s| s.specular_glossiness_texture.is_some()),
                "specular-glossiness",
            ),
        ]
        .into_iter()
        .filter_map(|(has, what)| has.then_some(what))
        .collect();
        if !ignored.is_empty() {
            warnings.add(
                self.path,
                WarningKind::IgnoredMaterialTextures,
                None,
                || format!("material {name:?}: {}", ignored.join(", ")),
            );
        }
        let strength = ext
            .and_then(|e| e.emissive_strength.as_ref())
            .map_or(1.0, |s| s.emissive_strength.0);
        let emission = m.emissive_factor.0.map(|c| c * strength);
        let mask = mode == AlphaMode::Mask;
        let (image, texcoord) = match texture {
            Some(info) => {
                let transform = info
                    .extensions
                    .as_ref()
                    .and_then(|e| e.texture_transform.as_ref());
                let set = transform
                    .and_then(|t| t.tex_coord)
                    .unwrap_or(info.tex_coord);
                let uv = transform.map_or_else(UvTransform::default, |t| UvTransform {
                    offset: t.offset.0.map(f64::from),
                    rotation: f64::from(t.rotation.0),
                    scale: t.scale.0.map(f64::from),
                });
                let t = info.index.value();
                let Some(tex) = root.textures.get(t) else {
                    return Err(format!(
                        "textures[{t}] (of materials[{index}]) does not exist"
                    ));
                };
                let alpha = mask.then_some(base[3].clamp(0.0, 1.0).to_bits());
                let image = self.image(tex.source.value(), alpha, buffers, warnings)?;
                (image, Some((set, uv)))
            }
            None => (None, None),
        };
        let mapped = Mapped {
            material: ObjMaterial {
                name,
                ambient: Some(diffuse),
                diffuse: Some(diffuse),
                specular: Some(specular),
                shininess: Some(shininess),
                emission: Some(emission),
                alpha_cutoff: mask.then(|| m.alpha_cutoff.map_or(0.5, |c| c.0)),
                double_sided: m.double_sided,
                image: image.clone(),
                ..ObjMaterial::default()
            },
            texcoord: texcoord.filter(|_| image.is_some()),
            color_factor: diffuse,
        };
        self.mapped.insert(index, mapped.clone());
        Ok(mapped)
    }

    /// Image `i` as a texture, decoded once per alpha treatment: `alpha` is a `MASK`
    /// material's factor alpha (its bits), which multiplies the texels' alpha; `None` is an
    /// opaque material's, whose texels' alpha becomes 255. `None` back where the image's
    /// file is missing (with a warning: drawn untextured, as for an MTL's `map_Kd`).
    fn image(
        &mut self,
        i: usize,
        alpha: Option<u32>,
        buffers: &mut Buffers,
        warnings: &mut Warnings,
    ) -> Result<Option<DecodedTexture>, String> {
        if let Some(t) = self.images.get(&(i, alpha)) {
            return Ok(t.clone());
        }
        let root = self.root;
        let Some(img) = root.images.get(i) else {
            return Err(format!("images[{i}] does not exist"));
        };
        let label = format!("images[{i}]");
        let bytes_texture = |bytes: &[u8]| {
            crate::scene::mesh::decode_texture_bytes(Path::new(&label), bytes)
                .map_err(|e| e.to_string())
        };
        let decoded = match (&img.uri, img.buffer_view) {
            (Some(uri), _) if uri.starts_with("data:") => {
                let bytes = accessor::data_uri(uri).map_err(|e| format!("{label}: {e}"))?;
                Some(bytes_texture(&bytes)?)
            }
            (Some(uri), _) => {
                let dir = self.path.parent().unwrap_or(Path::new(""));
                let file = dir.join(accessor::percent_decode(uri));
                if file.is_file() {
                    let t = crate::scene::mesh::load_texture(&file)
                        .map_err(|e| format!("{label}: {e}"))?;
                    Some(t)
                } else {
                    warnings.add(self.path, WarningKind::MissingTexture, None, || {
                        file.display().to_string()
                    });
                    None
                }
            }
            (None, Some(v)) => {
                let bytes = buffers
                    .view(root, v.value())
                    .map_err(|e| format!("{label}: {e}"))?;
                Some(bytes_texture(bytes)?)
            }
            (None, None) => return Err(format!("{label} has neither a uri nor a bufferView")),
        };
        let texture = decoded.map(|mut rgba| {
            match alpha.map(f32::from_bits) {
                None => rgba.pixels_mut().for_each(|p| p.0[3] = 255),
                Some(a) if a < 1.0 => rgba
                    .pixels_mut()
                    .for_each(|p| p.0[3] = (f32::from(p.0[3]) * a).round() as u8),
                Some(_) => {}
            }
            DecodedTexture {
                name: format!("{label} of {}", self.path.display()),
                image: Arc::new(rgba),
            }
        });
        self.images.insert((i, alpha), texture.clone());
        Ok(texture)
    }
}
