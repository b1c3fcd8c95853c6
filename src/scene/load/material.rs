//! A material with every value decided, as the backends receive it: the scene's
//! `[object.material]` over the values of the mesh's MTL file over the defaults
//! (`Material::resolve`), and the range check that MTL values, which skip the scene's
//! validation, get here ([`check_material`]).

use std::path::PathBuf;

use crate::error::{Error, Result};
use crate::scene::Material;
use crate::scene::mesh::ObjMaterial;

/// The reflectances of one side of a surface, as the fixed-function pipeline keeps them
/// per face.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct FaceMaterial {
    /// `GL_AMBIENT`.
    pub ambient: [f32; 3],
    /// `GL_DIFFUSE`.
    pub diffuse: [f32; 3],
    /// `GL_SPECULAR`.
    pub specular: [f32; 3],
    /// `GL_EMISSION`.
    pub emission: [f32; 3],
    /// `GL_SHININESS`.
    pub shininess: f32,
}

/// The cut-out test's default threshold, glTF's `alphaCutoff` default.
pub(crate) const DEFAULT_ALPHA_CUTOFF: f32 = 0.5;

/// A material with every value decided: what the shaders receive.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct ResolvedMaterial {
    /// `u_matAmbientReflectance`.
    pub ambient: [f32; 3],
    /// `u_matDiffuseReflectance`.
    pub diffuse: [f32; 3],
    /// `u_matSpecularReflectance`.
    pub specular: [f32; 3],
    /// `u_matShininess`.
    pub shininess: f32,
    /// `u_diffuseTexture`, if any.
    pub texture: Option<PathBuf>,
    /// `u_matEmission`.
    pub emission: [f32; 3],
    /// The back faces' material under two-sided lighting (the front's where unset).
    pub back: FaceMaterial,
    /// The alpha texture (MTL `map_d`): its alpha, or luminance, replaces the diffuse
    /// texture's alpha.
    pub alpha_texture: Option<PathBuf>,
    /// `u_alphaCutoff`: the cut-out test's threshold, used where the texture has alpha.
    pub alpha_cutoff: f32,
    /// The diffuse texture as the mesh loader decoded it (a glTF image), where `texture`
    /// is unset: drawn as `texture`'s file would be.
    pub image: Option<crate::scene::mesh::DecodedTexture>,
    /// Seen from both sides (glTF `doubleSided`): never culled as a closed object's back
    /// faces are ([`crate::scene::skip`]).
    pub double_sided: bool,
}

impl Default for ResolvedMaterial {
    /// White ambient, diffuse and specular reflectance, shininess 64, no texture, no
    /// emission, the same material on the back, alpha cutoff 0.5.
    fn default() -> Self {
        let mut m = ResolvedMaterial {
            ambient: [1.0; 3],
            diffuse: [1.0; 3],
            specular: [1.0; 3],
            shininess: 64.0,
            texture: None,
            emission: [0.0; 3],
            back: FaceMaterial {
                ambient: [0.0; 3],
                diffuse: [0.0; 3],
                specular: [0.0; 3],
                emission: [0.0; 3],
                shininess: 0.0,
            },
            alpha_texture: None,
            alpha_cutoff: DEFAULT_ALPHA_CUTOFF,
            image: None,
            double_sided: false,
        };
        m.back = m.front();
        m
    }
}

impl ResolvedMaterial {
    /// The front face's values.
    pub(crate) fn front(&self) -> FaceMaterial {
        FaceMaterial {
            ambient: self.ambient,
            diffuse: self.diffuse,
            specular: self.specular,
            emission: self.emission,
            shininess: self.shininess,
        }
    }
}

impl Material {
    /// Decides every value: the scene's value where set, else the MTL file's (`mtl`, the
    /// material of the mesh part), else the
    /// default (ambient, diffuse and specular `[1, 1, 1]`, shininess 64, no texture).
    ///
    /// MTL values are taken as they are; checking their range is the caller's business.
    /// Emission and the cut-out threshold come from the scene, else the file's (glTF
    /// `emissiveFactor`, `alphaCutoff`), else none and 0.5; the scene's `texture` replaces
    /// the file's texture, a file or one the loader decoded ([`ObjMaterial::image`]). The
    /// back material's unset values are the front's resolved ones.
    #[cfg(test)]
    pub(crate) fn resolve(&self, mtl: Option<&ObjMaterial>) -> ResolvedMaterial {
        self.resolve_over(mtl, None)
    }

    /// `Material::resolve` with `fallback` ([`Object::fallback_material`]) between the
    /// file's values and the defaults: scene, then file, then fallback, then default.
    ///
    /// [`Object::fallback_material`]: crate::scene::Object::fallback_material
    pub(crate) fn resolve_over(
        &self,
        mtl: Option<&ObjMaterial>,
        fallback: Option<&Material>,
    ) -> ResolvedMaterial {
        let d = ResolvedMaterial::default();
        let none = ObjMaterial::default();
        let m = mtl.unwrap_or(&none);
        let unset = Material::default();
        let f = fallback.unwrap_or(&unset);
        let mut r = ResolvedMaterial {
            ambient: self
                .ambient
                .or(m.ambient)
                .or(f.ambient)
                .unwrap_or(d.ambient),
            diffuse: self
                .diffuse
                .or(m.diffuse)
                .or(f.diffuse)
                .unwrap_or(d.diffuse),
            specular: self
                .specular
                .or(m.specular)
                .or(f.specular)
                .unwrap_or(d.specular),
            shininess: self
                .shininess
                .or(m.shininess)
                .or(f.shininess)
                .unwrap_or(d.shininess),
            texture: self
                .texture
                .clone()
                .or_else(|| m.diffuse_texture.clone())
                .or_else(|| f.texture.clone()),
            emission: self
                .emission
                .or(m.emission)
                .or(f.emission)
                .unwrap_or(d.emission),
            back: d.back,
            alpha_texture: m.alpha_texture.clone(),
            alpha_cutoff: self
                .alpha_cutoff
                .or(m.alpha_cutoff)
                .unwrap_or(d.alpha_cutoff),
            image: m.image.clone().filter(|_| self.texture.is_none()),
            double_sided: m.double_sided,
        };
        let front = r.front();
        let b = self.back.clone().unwrap_or_default();
        r.back = FaceMaterial {
            ambient: b.ambient.unwrap_or(front.ambient),
            diffuse: b.diffuse.unwrap_or(front.diffuse),
            specular: b.specular.unwrap_or(front.specular),
            emission: b.emission.unwrap_or(front.emission),
            shininess: b.shininess.unwrap_or(front.shininess),
        };
        r
    }
}

/// MTL values skip the scene's validation: hold them to the same ranges.
pub(super) fn check_material(label: &str, m: &ResolvedMaterial) -> Result<()> {
    let colours = [
        ("Ka", m.ambient),
        ("Kd", m.diffuse),
        ("Ks", m.specular),
        ("emission", m.emission),
    ];
    for (key, c) in colours {
        if c.iter().any(|v| !v.is_finite() || *v < 0.0) {
            return Err(Error::Mesh {
                path: label.into(),
                message: format!("material {key} must be finite and >= 0, got {c:?}"),
            });
        }
    }
    if !m.shininess.is_finite() || m.shininess < 0.0 {
        return Err(Error::Mesh {
            path: label.into(),
            message: format!(
                "material Ns (shininess) must be finite and >= 0, got {}",
                m.shininess
            ),
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn material_precedence_is_scene_then_mtl_then_default() {
        let scene = Material {
            ambient: Some([0.1; 3]),
            diffuse: None,
            specular: None,
            shininess: Some(8.0),
            texture: None,
            emission: None,
            back: None,
            alpha_cutoff: None,
        };
        let mtl = ObjMaterial {
            name: "m".into(),
            ambient: Some([0.9; 3]),
            diffuse: Some([0.5; 3]),
            specular: None,
            shininess: Some(100.0),
            diffuse_texture: Some(PathBuf::from("/m/kd.png")),
            ..ObjMaterial::default()
        };
        let r = scene.resolve(Some(&mtl));
        assert_eq!(r.ambient, [0.1; 3]); // scene
        assert_eq!(r.diffuse, [0.5; 3]); // mtl
        assert_eq!(r.specular, [1.0; 3]); // default
        assert_eq!(r.shininess, 8.0); // scene
        assert_eq!(r.texture, Some(PathBuf::from("/m/kd.png"))); // mtl

        let r = scene.resolve(None);
        assert_eq!(
            (r.ambient, r.diffuse, r.specular, r.shininess),
            ([0.1; 3], [1.0; 3], [1.0; 3], 8.0)
        );
        assert_eq!(r.texture, None);

        let with_tex = Material {
            texture: Some(PathBuf::from("/s/t.png")),
            ..Material::default()
        };
        let r = with_tex.resolve(Some(&mtl));
        assert_eq!(r.texture, Some(PathBuf::from("/s/t.png")));
        assert_eq!(r.shininess, 100.0);

        assert_eq!(
            Material::default().resolve(None),
            ResolvedMaterial {
                ambient: [1.0; 3],
                diffuse: [1.0; 3],
                specular: [1.0; 3],
                shininess: 64.0,
                texture: None,
                emission: [0.0; 3],
                back: FaceMaterial {
                    ambient: [1.0; 3],
                    diffuse: [1.0; 3],
                    specular: [1.0; 3],
                    emission: [0.0; 3],
                    shininess: 64.0,
                },
                alpha_texture: None,
                alpha_cutoff: 0.5,
                image: None,
                double_sided: false,
            }
        );
    }
}
