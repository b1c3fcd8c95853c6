//! MTL material libraries, and finding the textures they name.
//!
//! Read: `newmtl`, `Ka`, `Kd`, `Ks`, `Ke` (`r g b`, or one value for grey), `Ns`, `map_Kd`,
//! `map_d` (the alpha of a cut-out texture). Accepted with a warning: a `newmtl` without a
//! name (its statements ignored), `d` below 1 and `Tr` above 0 (a constant opacity, which a
//! cut-out test cannot draw and exporters often write wrongly; drawn opaque), every other
//! statement (`Ni`, `illum`, `map_Bump`, PBR extensions...; ignored), texture
//! options before a file name (`-s 1 1 1`, ignored), and texture paths that need a guess:
//! Windows separators (`.\tex\a.jpg`), an absolute path from another machine (the file
//! name beside the MTL is used), another letter case. A texture found nowhere is a warning
//! and the material is untextured. Malformed values (`Kd 1 1`, `Ns nan`, spectral
//! colours) and statements before the first `newmtl` are errors naming the line.

use std::path::{Path, PathBuf};

use super::{line_error, numbers, statement};
use crate::error::Result;
use crate::scene::warnings::{WarningKind, Warnings};

/// Material values read from an MTL file, each optional (`None` when the file does not set it).
#[derive(Debug, Clone, PartialEq, Default)]
pub(crate) struct ObjMaterial {
    /// The name given by `newmtl`.
    pub name: String,
    /// Ambient reflectance (`Ka`).
    pub ambient: Option<[f32; 3]>,
    /// Diffuse reflectance (`Kd`).
    pub diffuse: Option<[f32; 3]>,
    /// Specular reflectance (`Ks`).
    pub specular: Option<[f32; 3]>,
    /// Specular exponent (`Ns`).
    pub shininess: Option<f32>,
    /// Diffuse texture (`map_Kd`), found relative to the MTL file's directory.
    pub diffuse_texture: Option<PathBuf>,
    /// Alpha texture (`map_d`), found like `map_Kd`: its alpha channel, or its luminance
    /// where it has none, replaces the diffuse texture's alpha.
    pub alpha_texture: Option<PathBuf>,
    /// Emission (glTF `emissiveFactor`, MTL `Ke`: the emissive colour Blender, 3ds Max and
    /// others write, not in Wavefront's original MTL).
    pub emission: Option<[f32; 3]>,
    /// The cut-out threshold (glTF `alphaCutoff` of a `MASK` material; MTL files set none).
    pub alpha_cutoff: Option<f32>,
    /// Whether the surface is seen from both sides (glTF `doubleSided`): the object is
    /// never taken for a closed one, so its back faces are not culled.
    pub double_sided: bool,
    /// A diffuse texture the loader decoded itself (a glTF image: embedded in the file,
    /// or with its alpha made opaque by the material's alpha mode), used where
    /// `diffuse_texture` would be.
    pub image: Option<crate::scene::mesh::DecodedTexture>,
}

/// The materials of every library an OBJ names, in the order read.
#[derive(Default)]
pub(super) struct Libraries {
    materials: Vec<ObjMaterial>,
}

impl Libraries {
    /// `mtllib rest` on `line` of `obj`: loads the library (or libraries: a name that is
    /// no file is split at spaces) from `dir`. A missing or unreadable one is a warning.
    pub(super) fn load(
        &mut self,
        rest: &str,
        dir: Option<&Path>,
        obj: &Path,
        line: usize,
        warnings: &mut Warnings,
    ) -> Result<()> {
        let missing = |warnings: &mut Warnings, why: String| {
            let kind = WarningKind::MissingMaterialLibrary;
            warnings.add(obj, kind, Some(line), || why);
        };
        let Some(dir) = dir else {
            missing(
                warnings,
                format!("{rest:?}: an in-memory OBJ has no directory"),
            );
            return Ok(());
        };
        if rest.is_empty() {
            missing(warnings, "mtllib without a file name".into());
            return Ok(());
        }
        let whole = dir.join(super::portable_path(rest));
        let names: Vec<&str> = if whole.is_file() {
            vec![rest]
        } else {
            rest.split_whitespace().collect()
        };
        for name in names {
            let path = dir.join(super::portable_path(name));
            let bytes = match crate::files::read_bounded(&path, crate::files::MAX_TEXT_FILE_BYTES) {
                Ok(b) => b,
                Err(e) => {
                    missing(warnings, e.to_string());
                    continue;
                }
            };
            let text = crate::scene::mesh::text::decode(&path, bytes, warnings)?;
            let mtl_dir = path.parent().unwrap_or(Path::new(""));
            let mats = parse(&path, &text, mtl_dir, warnings)?;
            self.materials.extend(mats);
        }
        Ok(())
    }

    /// The first material named `name`.
    pub(super) fn find(&self, name: &str) -> Option<ObjMaterial> {
        self.materials.iter().find(|m| m.name == name).cloned()
    }
}

/// The materials of the MTL text of `path`, textures found from `dir`.
fn parse(path: &Path, text: &str, dir: &Path, warnings: &mut Warnings) -> Result<Vec<ObjMaterial>> {
    let mut out: Vec<ObjMaterial> = Vec::new();
    // Whether statements go to `out.last_mut()` (false before any newmtl).
    let mut in_material = false;
    let mut unnamed = false;
    for (n, raw) in text.lines().enumerate() {
        let line = n + 1;
        let err = |m: String| line_error(path, line, m);
        let (kw, rest) = statement(raw);
        if kw.is_empty() {
            continue;
        }
        if kw == "newmtl" {
            unnamed = rest.is_empty();
            if unnamed {
                warnings.add(path, WarningKind::UnnamedMaterial, Some(line), String::new);
            } else {
                out.push(ObjMaterial {
                    name: rest.to_owned(),
                    ..ObjMaterial::default()
                });
            }
            in_material = true;
            continue;
        }
        // Read since cut-out textures; before any newmtl still ignored, as they were.
        let alpha = matches!(kw, "map_d" | "d" | "Tr");
        let used =
            matches!(kw, "Ka" | "Kd" | "Ks" | "Ke" | "Ns" | "map_Kd") || (alpha && in_material);
        if !used {
            warnings.add(path, WarningKind::IgnoredStatement, Some(line), || {
                kw.to_owned()
            });
            continue;
        }
        if !in_material {
            return Err(err(format!("{kw} before any newmtl")));
        }
        if unnamed {
            continue;
        }
        let Some(m) = out.last_mut() else { continue };
        match kw {
            "Ka" | "Kd" | "Ks" | "Ke" => {
                let rgb = Some(colour(kw, rest).map_err(err)?);
                match kw {
                    "Ka" => m.ambient = rgb,
                    "Kd" => m.diffuse = rgb,
                    "Ks" => m.specular = rgb,
                    _ => m.emission = rgb,
                }
            }
            "Ns" => {
                let v = numbers(rest, kw).map_err(err)?;
                let [ns] = v[..] else {
                    return Err(err(format!("Ns needs one number ({} given)", v.len())));
                };
                m.shininess = Some(ns);
            }
            "d" | "Tr" => {
                // `d -halo 0.5`: the halo form is a dissolve too.
                let value = rest.strip_prefix("-halo").unwrap_or(rest);
                let v = numbers(value, kw).map_err(err)?;
                let [x] = v[..] else {
                    return Err(err(format!("{kw} needs one number ({} given)", v.len())));
                };
                let opacity = if kw == "d" { x } else { 1.0 - x };
                if opacity != 1.0 {
                    let kind = WarningKind::ConstantDissolveIgnored;
                    warnings.add(path, kind, Some(line), || format!("{kw} {x}"));
                }
            }
            _ => {
                let file = texture_file(kw, rest, path, line, warnings).map_err(err)?;
                let found = find_texture(dir, &file, path, line, warnings);
                if kw == "map_d" {
                    m.alpha_texture = found;
                } else {
                    m.diffuse_texture = found;
                }
            }
        }
    }
    Ok(out)
}

/// `Ka`/`Kd`/`Ks`: `r g b`, or one value meaning grey.
fn colour(kw: &str, rest: &str) -> std::result::Result<[f32; 3], String> {
    if matches!(rest.split_whitespace().next(), Some("spectral" | "xyz")) {
        return Err(format!(
            "{kw}: only r g b colours are supported, not spectral or xyz"
        ));
    }
    let c = numbers(rest, kw)?;
    match c[..] {
        [r] => Ok([r, r, r]),
        [r, g, b] => Ok([r, g, b]),
        _ => Err(format!(
            "{kw} needs r g b or a single value ({} numbers given)",
            c.len()
        )),
    }
}

/// The file name of `kw rest` (`map_Kd`, `map_d`), after any options (`-o 0 0 0`,
/// `-clamp on`, ...), which are skipped with a warning. The name may contain spaces.
fn texture_file(
    kw: &str,
    rest: &str,
    mtl: &Path,
    line: usize,
    warnings: &mut Warnings,
) -> std::result::Result<String, String> {
    let tokens: Vec<&str> = rest.split_whitespace().collect();
    let mut i = 0;
    let is_option = |t: &str| t.starts_with('-') && t[1..].starts_with(char::is_alphabetic);
    while i + 1 < tokens.len() && is_option(tokens[i]) {
        // The option's arguments: numbers, `on`/`off`, or one word (`-imfchan r`, `-type`).
        let takes_word = matches!(tokens[i], "-imfchan" | "-type");
        i += 1;
        let start = i;
        while i + 1 < tokens.len() {
            let t = tokens[i];
            let argument =
                t.parse::<f64>().is_ok() || matches!(t, "on" | "off") || (takes_word && i == start);
            if !argument {
                break;
            }
            i += 1;
        }
    }
    if i > 0 {
        warnings.add(mtl, WarningKind::TextureOptions, Some(line), || {
            rest.to_owned()
        });
    }
    if i >= tokens.len() {
        return Err(format!("{kw} without a file name"));
    }
    Ok(tokens[i..].join(" "))
}

/// Where the texture `file`, named on `line` of `mtl`, is: as written relative to `dir`
/// (Windows separators made `/`), else its file name beside the MTL, each also in another
/// letter case. A guess is a warning, and so is no file at all (`None`: untextured).
fn find_texture(
    dir: &Path,
    file: &str,
    mtl: &Path,
    line: usize,
    warnings: &mut Warnings,
) -> Option<PathBuf> {
    let written = dir.join(file);
    if written.is_file() {
        return Some(written);
    }
    let portable = dir.join(super::portable_path(file));
    let beside = portable.file_name().map(|n| dir.join(n));
    let found = [Some(portable), beside]
        .into_iter()
        .flatten()
        .find_map(|p| if p.is_file() { Some(p) } else { other_case(&p) });
    match found {
        Some(p) => {
            let kind = WarningKind::TexturePathGuessed;
            warnings.add(mtl, kind, Some(line), || {
                format!("{file:?} as {}", p.display())
            });
            Some(p)
        }
        None => {
            let kind = WarningKind::MissingTexture;
            warnings.add(mtl, kind, Some(line), || written.display().to_string());
            None
        }
    }
}

/// A file in `path`'s directory whose name equals `path`'s but for letter case.
fn other_case(path: &Path) -> Option<PathBuf> {
    let name = path.file_name()?.to_str()?;
    let entries = std::fs::read_dir(path.parent()?).ok()?;
    entries.filter_map(|e| e.ok()).map(|e| e.path()).find(|p| {
        p.is_file()
            && p.file_name()
                .and_then(|n| n.to_str())
                .is_some_and(|n| n.eq_ignore_ascii_case(name))
    })
}
