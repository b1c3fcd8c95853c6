//! A scene with its files loaded: meshes, materials and textures, ready for any backend.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use glam::DMat4;

mod cache;
mod file_view;
pub(crate) mod inspect;
mod material;
pub(crate) mod merge;

pub(crate) use cache::LoadCache;
pub(crate) use material::{FaceMaterial, ResolvedMaterial};

use crate::error::{Error, Result};
use crate::scene::mesh::{self, Mesh, MeshFile, MeshPart, ObjMaterial, primitives};
use crate::scene::warnings::Warnings;
use crate::scene::{MeshNormals, Scene, Shape};

/// The bundled Stanford bunny (see `assets/README.md` for its source and terms).
const BUNNY_OBJ: &str = include_str!("../../../assets/models/bunny.obj");

/// The largest mesh a scene may load, in triangles (guards memory on malformed input).
pub(crate) const DEFAULT_MAX_TRIANGLES: usize = 20_000_000;

/// One drawable: a mesh, its material and texture, and its model matrix.
#[derive(Clone, Debug)]
pub(crate) struct LoadedObject {
    /// The object's label in messages (file and part name, or primitive).
    pub label: String,
    /// The index of the scene object (`scene.objects`) it came from; the parts of one OBJ
    /// share it.
    pub source: usize,
    /// The mesh in object space.
    pub mesh: Arc<Mesh>,
    /// Material after applying scene > MTL > default precedence.
    pub material: ResolvedMaterial,
    /// The diffuse texture, when the material has one (rows top-first as decoded), its
    /// alpha replaced by the material's alpha map (MTL `map_d`) where it has one (a white
    /// texture with that alpha where it has no diffuse texture).
    pub texture: Option<Arc<image::RgbaImage>>,
    /// `u_alphaCutoff` where the object is drawn cut out (the ALPHA_TEST variants, the
    /// legacy pipeline's `GL_ALPHA_TEST`): its texture has a texel with alpha below 255 and
    /// its material's cutoff is above 0. `None`: drawn opaque, as before cut-outs existed.
    pub alpha_cutoff: Option<f32>,
    /// The model matrix, composed in f64.
    pub model: DMat4,
}

/// A scene whose meshes and textures are in memory.
#[derive(Clone, Debug)]
pub struct LoadedScene {
    /// The description the objects came from.
    pub scene: Scene,
    /// Every object (an OBJ with several parts gives several).
    pub(crate) objects: Vec<LoadedObject>,
    /// What the mesh loaders skipped or guessed (empty under `[import] strict`, where a
    /// warning is an error).
    pub warnings: Warnings,
    /// Whether `scene.camera` was fitted to the objects when loading (`[camera] fit`, see
    /// [`crate::scene::fit`]); the scene's camera is then the fitted one.
    pub(crate) fitted: bool,
    /// The up axis decided for the model (`[camera] up = "auto"`, the default with
    /// `--mesh`), and why; `None` when the up axis was given.
    pub(crate) up: Option<crate::scene::up::UpDecision>,
    /// Where loading spent its time (`render --timings` prints it).
    pub(crate) times: LoadTimes,
    /// The file and camera the scene's camera came from (`[import] camera = "file"`,
    /// `--camera file`), e.g. `model.glb: cameras[0] "Main" (nodes[3])`.
    pub(crate) file_camera: Option<String>,
}

/// The time [`LoadedScene::load`] spent in each of its phases.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct LoadTimes {
    /// Reading, parsing and building the meshes (normals included).
    pub meshes: std::time::Duration,
    /// Decoding textures (each file once).
    pub textures: std::time::Duration,
    /// Merging the parts drawn alike ([`merge`]).
    pub merging: std::time::Duration,
    /// Fitting the camera to the objects (`[camera] fit`).
    pub fitting: std::time::Duration,
    /// How many texture files were decoded (each distinct file once; none that a batch's
    /// cache already held).
    pub textures_decoded: usize,
}

impl LoadedScene {
    /// Loads every mesh and texture the scene names, then fits the camera to them when the
    /// scene asks for it (`[camera] fit`: the camera is fitted to the objects).
    ///
    /// All objects together are held to `[limits] max_triangles` (20 million by default,
    /// `DEFAULT_MAX_TRIANGLES`); a primitive's count is known from its parameters and
    /// checked before it is built. What a loader skipped or guessed is kept in
    /// [`LoadedScene::warnings`]; with `[import] strict` the first warning is an
    /// [`Error::Mesh`] instead.
    pub fn load(scene: Scene) -> Result<Self> {
        Self::load_with(scene, None)
    }

    /// [`LoadedScene::load`], taking mesh files, the bundled bunny and textures from `cache`
    /// (loading them into it the first time): a batch loads each file once.
    pub(crate) fn load_cached(scene: Scene, cache: &LoadCache) -> Result<Self> {
        Self::load_with(scene, Some(cache))
    }

    fn load_with(mut scene: Scene, cache: Option<&LoadCache>) -> Result<Self> {
        // Textures are shared within one scene even without a batch's cache: a file whose
        // thousands of parts name one texture decodes it once.
        let own_textures = LoadCache::default();
        let textures = cache.unwrap_or(&own_textures);
        let limit = scene.limits.max_triangles;
        let mut budget = limit;
        let mut objects = Vec::new();
        let mut warnings = Warnings::default();
        let mut times = LoadTimes::default();
        let mut clock = std::time::Instant::now();
        let mut lap = |into: &mut std::time::Duration| {
            let now = std::time::Instant::now();
            *into += now - clock;
            clock = now;
        };
        let mut files = Vec::new();
        for (source, object) in scene.objects.iter().enumerate() {
            let file = shape_parts(&object.shape, budget, limit, scene.import.normals, cache)?;
            lap(&mut times.meshes);
            warnings.extend(file.warnings.clone());
            refuse_if_strict(&scene, &warnings)?;
            let parts = &file.parts;
            // A point counts as a triangle does.
            let triangles: usize = parts.iter().map(|p| p.mesh.primitive_count()).sum();
            let points = parts.iter().any(|p| p.mesh.is_points());
            // Only reachable with a cache (which loads a file against the whole limit).
            if triangles > budget {
                let what = if points {
                    "triangles and points"
                } else {
                    "triangles"
                };
                return Err(Error::invalid(
                    object.shape.describe(),
                    format!(
                        "{triangles} {what} exceed the limit of {budget} left of {limit} for the whole scene \
                         ([limits] max_triangles)"
                    ),
                ));
            }
            budget -= triangles;
            let model = object.model_matrix_f64();
            if let Shape::Mesh(path) = &object.shape {
                files.push((path.clone(), model, file.clone()));
            }
            let first = objects.len();
            for part in parts.iter() {
                // `[import] vertex_colors = false`: the material's colours, on every backend.
                let drawn = match &part.mesh.colors {
                    Some(_) if !scene.import.vertex_colors => Arc::new(Mesh {
                        colors: None,
                        ..(*part.mesh).clone()
                    }),
                    _ => part.mesh.clone(),
                };
                let material = object
                    .material
                    .resolve_over(part.material.as_ref(), object.fallback_material.as_ref());
                material::check_material(&part.name, &material)?;
                objects.push(LoadedObject {
                    label: part.name.clone(),
                    source,
                    mesh: drawn,
                    material,
                    texture: None,
                    alpha_cutoff: None,
                    // The part's positions are relative to its file's local origin.
                    model: model * DMat4::from_translation(part.origin),
                });
            }
            lap(&mut times.meshes);
            times.textures_decoded +=
                attach_textures(&mut objects[first..], textures, &mut warnings)?;
            lap(&mut times.textures);
            merge::merge_alike(&mut objects, first);
            lap(&mut times.merging);
        }
        let placed: Vec<file_view::Placed> = files
            .iter()
            .map(|(path, model, file)| file_view::Placed {
                model: *model,
                view: &file.view,
                path,
            })
            .collect();
        let file_camera = file_view::apply(&mut scene, &placed, &objects, &mut warnings)?;
        refuse_if_strict(&scene, &warnings)?;
        let fitted = scene.camera.fit && file_camera.is_none();
        let up = if fitted {
            crate::scene::fit::fit(&mut scene, &objects)?
        } else {
            None
        };
        lap(&mut times.fitting);
        Ok(LoadedScene {
            scene,
            objects,
            warnings,
            fitted,
            up,
            times,
            file_camera,
        })
    }

    /// The same scene moved by `offset` (see [`Scene::translated`]); meshes and textures are
    /// shared, each model matrix gets `T(offset)` in front, in f64.
    pub fn translated(&self, offset: glam::DVec3) -> Result<Self> {
        let scene = self.scene.translated(offset)?;
        let shift = DMat4::from_translation(offset);
        let objects = self
            .objects
            .iter()
            .map(|o| LoadedObject {
                model: shift * o.model,
                ..o.clone()
            })
            .collect();
        Ok(LoadedScene {
            scene,
            objects,
            warnings: self.warnings.clone(),
            fitted: self.fitted,
            up: self.up.clone(),
            times: self.times,
            file_camera: self.file_camera.clone(),
        })
    }

    /// The same objects under `scene` (a changed copy of this one's scene: another shader
    /// set, a moved light), without loading anything again.
    pub(crate) fn with_scene(&self, scene: Scene) -> Self {
        LoadedScene {
            scene,
            objects: self.objects.clone(),
            warnings: self.warnings.clone(),
            fitted: self.fitted,
            up: self.up.clone(),
            times: self.times,
            file_camera: self.file_camera.clone(),
        }
    }

    /// One comment line per point cloud: its points, their size and how they are lit
    /// (`render --verbose`). Empty when the scene has none.
    pub(crate) fn points_summary(&self) -> String {
        let size = self.scene.render.point_size.0;
        let mut out = String::new();
        for o in self.objects.iter().filter(|o| o.mesh.is_points()) {
            let how = match (o.mesh.unlit_points(), o.mesh.colors.is_some()) {
                (false, _) => "lit with the file's normals",
                (true, true) => "unlit (no normals), in its vertex colours",
                (true, false) => "unlit (no normals), in the material's diffuse colour",
            };
            out += &format!(
                "# {}: a point cloud of {} points, drawn as {size}-pixel squares, {how}\n",
                o.label,
                o.mesh.positions.len()
            );
        }
        out
    }

    /// Total triangles over all objects.
    pub fn triangle_count(&self) -> usize {
        self.objects.iter().map(|o| o.mesh.triangle_count()).sum()
    }
}

/// Gives each of `objects` the texture its material names (or holds, decoded by the mesh
/// loader: [`ResolvedMaterial::image`]): every distinct file decoded once (through `cache`), the files on all cores at once; an alpha map (`map_d`) becomes
/// its texture's alpha channel ([`with_alpha`]), and an object whose texture then has alpha
/// below 255 is drawn cut out ([`LoadedObject::alpha_cutoff`]). A file that fails gives the
/// error of the first object that names it, in the objects' order.
/// Returns how many files it decoded (none that `cache` already held).
fn attach_textures(
    objects: &mut [LoadedObject],
    cache: &LoadCache,
    warnings: &mut Warnings,
) -> Result<usize> {
    use rayon::prelude::*;
    use std::sync::atomic::{AtomicUsize, Ordering};
    // Textures the mesh loader decoded (glTF images) are drawn as they are, each image's
    // alpha looked at once; their materials name no file.
    let mut seen: HashMap<*const image::RgbaImage, bool> = HashMap::new();
    for o in objects.iter_mut() {
        let Some(t) = &o.material.image else {
            continue;
        };
        let translucent = *seen
            .entry(Arc::as_ptr(&t.image))
            .or_insert_with(|| t.image.pixels().any(|p| p.0[3] < 255));
        let cutoff = o.material.alpha_cutoff;
        o.alpha_cutoff = (translucent && cutoff > 0.0).then_some(cutoff);
        o.texture = Some(t.image.clone());
    }
    // Each distinct path, in the order first named, and whether it is an alpha map.
    let mut index: HashMap<(PathBuf, bool), usize> = HashMap::new();
    let mut files: Vec<(PathBuf, bool)> = Vec::new();
    let mut file = |p: &PathBuf, alpha: bool| {
        *index.entry((p.clone(), alpha)).or_insert_with(|| {
            files.push((p.clone(), alpha));
            files.len() - 1
        })
    };
    let which: Vec<(Option<usize>, Option<usize>)> = objects
        .iter()
        .map(|o| {
            let m = &o.material;
            (
                m.texture.as_ref().map(|p| file(p, false)),
                m.alpha_texture.as_ref().map(|p| file(p, true)),
            )
        })
        .collect();
    let decodes = AtomicUsize::new(0);
    let count = || decodes.fetch_add(1, Ordering::Relaxed);
    let decoded: Vec<Result<Decoded>> = files
        .par_iter()
        .map(|(p, alpha)| {
            Ok(if *alpha {
                Decoded::Alpha(cache.alpha_map(p, || {
                    count();
                    mesh::load_alpha_map(p)
                })?)
            } else {
                Decoded::Colour(cache.texture(p, || {
                    count();
                    mesh::load_texture(p)
                })?)
            })
        })
        .collect();
    let mut images = Vec::with_capacity(decoded.len());
    for d in decoded {
        images.push(d?);
    }
    // Each (texture, alpha map) pair combined once, shared by the objects that name it,
    // with whether any texel's alpha is below 255.
    let mut combined: HashMap<(Option<usize>, Option<usize>), Combined> = HashMap::new();
    for (o, (colour, alpha)) in objects.iter_mut().zip(which) {
        if colour.is_none() && alpha.is_none() {
            continue;
        }
        let (image, translucent) = combined
            .entry((colour, alpha))
            .or_insert_with(|| {
                let colour = colour.and_then(|k| images[k].colour());
                let image = match alpha.and_then(|k| images[k].alpha()) {
                    Some(mask) => {
                        let path = o.material.alpha_texture.as_deref().unwrap_or(Path::new(""));
                        Arc::new(with_alpha(colour.as_deref(), mask, path, warnings))
                    }
                    None => colour.unwrap_or_else(|| {
                        Arc::new(image::RgbaImage::from_pixel(1, 1, image::Rgba([255; 4])))
                    }),
                };
                let translucent = image.pixels().any(|p| p.0[3] < 255);
                (image, translucent)
            })
            .clone();
        let cutoff = o.material.alpha_cutoff;
        o.alpha_cutoff = (translucent && cutoff > 0.0).then_some(cutoff);
        o.texture = Some(image);
    }
    Ok(decodes.into_inner())
}

/// A texture as drawn, with whether any texel's alpha is below 255.
type Combined = (Arc<image::RgbaImage>, bool);

/// A decoded texture file: a colour texture or an alpha map.
enum Decoded {
    Colour(Arc<image::RgbaImage>),
    Alpha(Arc<image::GrayImage>),
}

impl Decoded {
    fn colour(&self) -> Option<Arc<image::RgbaImage>> {
        match self {
            Decoded::Colour(c) => Some(c.clone()),
            Decoded::Alpha(_) => None,
        }
    }

    fn alpha(&self) -> Option<&image::GrayImage> {
        match self {
            Decoded::Alpha(a) => Some(a),
            Decoded::Colour(_) => None,
        }
    }
}

/// `colour` (white where there is none: the alpha map's size) with its alpha channel
/// replaced by `mask`, the alpha map at `path`. A mask of another size is resampled to
/// the colour texture's as `GL_LINEAR` and `GL_REPEAT` would sample it at each texel's
/// centre, with a warning.
fn with_alpha(
    colour: Option<&image::RgbaImage>,
    mask: &image::GrayImage,
    path: &Path,
    warnings: &mut Warnings,
) -> image::RgbaImage {
    let mut out = match colour {
        Some(c) => c.clone(),
        None => image::RgbaImage::from_pixel(mask.width(), mask.height(), image::Rgba([255; 4])),
    };
    let (w, h) = out.dimensions();
    let (mw, mh) = mask.dimensions();
    if (w, h) != (mw, mh) {
        let kind = crate::scene::warnings::WarningKind::AlphaMapResampled;
        warnings.add(path, kind, None, || format!("{mw}x{mh} to {w}x{h}"));
    }
    for (x, y, p) in out.enumerate_pixels_mut() {
        p.0[3] = if (w, h) == (mw, mh) {
            mask.get_pixel(x, y).0[0]
        } else {
            resample(
                mask,
                (f64::from(x) + 0.5) / f64::from(w),
                (f64::from(y) + 0.5) / f64::from(h),
            )
        };
    }
    out
}

/// `mask` at `(s, t)` (from its top-left corner, in [0, 1]) filtered bilinearly with
/// repeat wrap, rounded to 8 bits.
fn resample(mask: &image::GrayImage, s: f64, t: f64) -> u8 {
    let (w, h) = (i64::from(mask.width()), i64::from(mask.height()));
    let (u, v) = (s * w as f64 - 0.5, t * h as f64 - 0.5);
    let (fu, fv) = (u.floor(), v.floor());
    let (a, b) = (u - fu, v - fv);
    let at = |i: i64, j: i64| {
        let p = mask.get_pixel(i.rem_euclid(w) as u32, j.rem_euclid(h) as u32);
        f64::from(p.0[0])
    };
    let (i, j) = (fu as i64, fv as i64);
    let value = at(i, j) * (1.0 - a) * (1.0 - b)
        + at(i + 1, j) * a * (1.0 - b)
        + at(i, j + 1) * (1.0 - a) * b
        + at(i + 1, j + 1) * a * b;
    value.round().clamp(0.0, 255.0) as u8
}

/// The triangles a primitive will have (None for meshes: counted while loading).
fn primitive_triangles(shape: &Shape) -> Option<usize> {
    let n = |v: u32| v as usize;
    match *shape {
        Shape::Sphere { segments, rings } => Some(n(segments) * (2 * n(rings)).saturating_sub(2)),
        Shape::Cube => Some(12),
        Shape::Plane { segments } => Some(2 * n(segments) * n(segments)),
        Shape::Torus {
            segments, rings, ..
        } => Some(2 * n(segments) * n(rings)),
        Shape::Mesh(_) | Shape::Bunny => None,
    }
}

/// One part of a loaded shape, its mesh shared (see [`MeshPart`]).
pub(crate) struct SharedPart {
    name: String,
    mesh: Arc<Mesh>,
    material: Option<ObjMaterial>,
    origin: glam::DVec3,
}

/// A loaded shape with its meshes shared: what a [`LoadCache`] keeps (see [`MeshFile`]).
pub(crate) struct SharedFile {
    parts: Vec<SharedPart>,
    warnings: Warnings,
    view: crate::scene::mesh::gltf::view::FileView,
}

/// Under `[import] strict`, the first of `warnings` as the error.
fn refuse_if_strict(scene: &Scene, warnings: &Warnings) -> Result<()> {
    if scene.import.strict
        && let Some(w) = warnings.0.first()
    {
        let text = w.to_string();
        let prefix = format!("{}: ", w.file.display());
        let what = text.strip_prefix(&prefix).unwrap_or(&text);
        return Err(Error::Mesh {
            path: w.file.clone(),
            message: format!(
                "{what} (refused: [import] strict / --strict turns warnings into errors)"
            ),
        });
    }
    Ok(())
}

/// The parts of `shape`: mesh files and the bunny through `cache` when there is one
/// (loaded against the scene's whole `limit`, the caller checks `budget`), anything else
/// built or loaded here against `budget`.
fn shape_parts(
    shape: &Shape,
    budget: usize,
    limit: usize,
    normals: MeshNormals,
    cache: Option<&LoadCache>,
) -> Result<Arc<SharedFile>> {
    let share = |file: MeshFile| -> SharedFile {
        SharedFile {
            parts: file
                .parts
                .into_iter()
                .map(|p| SharedPart {
                    name: p.name,
                    mesh: Arc::new(p.mesh),
                    material: p.material,
                    origin: p.origin,
                })
                .collect(),
            warnings: file.warnings,
            view: file.view,
        }
    };
    let load = |budget| load_shape(shape, budget, limit, normals);
    match (shape, cache) {
        (Shape::Mesh(path), Some(c)) => c.mesh(path, normals, || Ok(share(load(limit)?))),
        (Shape::Bunny, Some(c)) => c.bunny(|| Ok(share(load(limit)?))),
        _ => Ok(Arc::new(share(load(budget)?))),
    }
}

/// Loads or builds `shape`, refusing it when it has more than `budget` triangles (of the
/// scene's `limit`).
fn load_shape(
    shape: &Shape,
    budget: usize,
    limit: usize,
    normals: MeshNormals,
) -> Result<MeshFile> {
    if let Some(t) = primitive_triangles(shape).filter(|t| *t > budget) {
        return Err(Error::invalid(
            shape.describe(),
            format!(
                "{t} triangles exceed the limit of {budget} left of {limit} for the whole scene \
                 ([limits] max_triangles)"
            ),
        ));
    }
    let single = |name: &str, mesh: Mesh| MeshFile {
        parts: vec![MeshPart {
            name: name.to_owned(),
            mesh,
            material: None,
            origin: glam::DVec3::ZERO,
        }],
        warnings: Warnings::default(),
        view: Default::default(),
    };
    Ok(match shape {
        Shape::Mesh(path) => load_mesh_file(path, budget, normals)?,
        Shape::Bunny => mesh::load_obj_str("bunny (bundled)", BUNNY_OBJ, budget)?,
        Shape::Sphere { segments, rings } => {
            single("sphere", primitives::sphere(*segments, *rings)?)
        }
        Shape::Cube => single("cube", primitives::cube()),
        Shape::Plane { segments } => single("plane", primitives::plane(*segments)?),
        Shape::Torus {
            major_radius,
            minor_radius,
            segments,
            rings,
        } => single(
            "torus",
            primitives::torus(*major_radius, *minor_radius, *segments, *rings)?,
        ),
    })
}

fn load_mesh_file(path: &Path, budget: usize, normals: MeshNormals) -> Result<MeshFile> {
    let mut loaded = mesh::load_mesh_file(path, budget, normals)?;
    let file = path.file_name().map(PathBuf::from).unwrap_or_default();
    for p in &mut loaded.parts {
        p.name = format!("{}:{}", file.display(), p.name);
    }
    Ok(loaded)
}
