//! The hazard cases: [`cases`], their scenes and the properties their defined behaviour
//! implies. The cases are listed by hazard group, one function per group: the specular
//! exponent and the light and view directions ([`lighting`]), normals ([`normals`]),
//! degenerate and extreme triangles ([`geometry`]), transforms, depth ranges and scene
//! scales ([`transforms`]); the helpers they share are here.

mod geometry;
mod lighting;
mod normals;
mod transforms;

use std::path::Path;
use std::sync::Arc;

use glam::{DMat4, DVec3, Vec2, Vec3};

use super::{
    ACCURACY, BACKGROUND, Bound, Case, Combo, Frame, Kind, Property, SIZE, Tutorial, invalid,
};
use crate::error::Result;
use crate::scene::Scene;
use crate::scene::lighting::{Origin, ReflectionModel, ShadingModel};
use crate::scene::load::LoadedScene;
use crate::scene::mesh::Mesh;

pub(super) const MATERIAL: &str = "[object.material]\nambient = [1.0, 1.0, 1.0]\ndiffuse = [0.6, 0.5, 0.4]\nspecular = [0.3, 0.3, 0.3]\n";

/// A scene from its camera, light and object tables (TOML), with the stress size and
/// background; paths resolve against the repository root.
pub(super) fn toml_scene(camera: &str, light: &str, object: &str) -> Result<LoadedScene> {
    let text = format!(
        "[output]\nwidth = {SIZE}\nheight = {SIZE}\nbackground = [{}, {}, {}]\n\
         [camera]\n{camera}\n[[light]]\nambient = [0.1, 0.1, 0.1]\n{light}\n[[object]]\n{object}\n",
        BACKGROUND[0], BACKGROUND[1], BACKGROUND[2]
    );
    let scene = Scene::from_toml_str(
        &text,
        Path::new(env!("CARGO_MANIFEST_DIR")),
        Path::new("<stress scene>"),
    )?;
    LoadedScene::load(scene)
}

/// A lit sphere (32 x 16) of shininess `s`, light at [2, 2, 2], camera at [0, 0, 3].
fn sphere_with_shininess(s: f32) -> Result<LoadedScene> {
    toml_scene(
        "eye = [0.0, 0.0, 3.0]",
        "position = [2.0, 2.0, 2.0]",
        &format!(
            "primitive = \"sphere\"\nsegments = 32\nrings = 16\n{MATERIAL}shininess = {s:?}\n"
        ),
    )
}

/// Replaces object 0's mesh (the scene's other settings stay).
fn with_mesh(mut scene: LoadedScene, mesh: Mesh) -> Result<LoadedScene> {
    mesh.validate(Path::new("stress mesh"))?;
    let object = scene
        .objects
        .first_mut()
        .ok_or_else(|| invalid("no object"))?;
    object.mesh = Arc::new(mesh);
    Ok(scene)
}

/// A scene drawing `mesh` (object space, identity model) with a camera and a light.
///
/// The scene file names a plane, whose mesh is then replaced: the GL renderer takes a
/// primitive's closedness from the scene's shape (for back-face culling, src/scene/skip/), and
/// a plane is never culled, whatever mesh stands in for it.
fn mesh_scene(camera: &str, light: &str, shininess: f32, mesh: Mesh) -> Result<LoadedScene> {
    let scene = toml_scene(
        camera,
        light,
        &format!("primitive = \"plane\"\n{MATERIAL}shininess = {shininess:?}\n"),
    )?;
    with_mesh(scene, mesh)
}

/// The square `[-1, 1]^2` in the plane z = 0 facing +Z, `n x n` quads of two triangles
/// (CCW seen from +Z), every normal `normal`.
pub(crate) fn grid(n: u32, normal: Vec3) -> Mesh {
    height_field(n, |_, _| (0.0, normal.as_dvec3()))
}

/// A grid over `[-1, 1]^2` whose vertex `(x, y)` is at `(x, y, f(x, y).0)` with normal
/// `f(x, y).1`, computed in f64 and stored as f32.
fn height_field(n: u32, f: impl Fn(f64, f64) -> (f64, DVec3)) -> Mesh {
    let n = n.max(1);
    let mut positions = Vec::new();
    let mut normals = Vec::new();
    let mut texcoords = Vec::new();
    for j in 0..=n {
        for i in 0..=n {
            let (u, v) = (f64::from(i) / f64::from(n), f64::from(j) / f64::from(n));
            let (x, y) = (2.0 * u - 1.0, 2.0 * v - 1.0);
            let (z, normal) = f(x, y);
            positions.push(DVec3::new(x, y, z).as_vec3());
            normals.push(normal.as_vec3());
            texcoords.push(Vec2::new(u as f32, v as f32));
        }
    }
    let mut indices = Vec::new();
    let at = |i: u32, j: u32| j * (n + 1) + i;
    for j in 0..n {
        for i in 0..n {
            let (a, b, c, d) = (at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
            indices.extend([a, b, c, a, c, d]);
        }
    }
    Mesh {
        positions,
        normals,
        texcoords: Some(texcoords),
        colors: None,
        indices,
        topology: crate::scene::mesh::Topology::Triangles,
    }
}

/// A UV sphere (32 x 16) whose normals are replaced by `f(position, normal)`.
fn sphere_normals(f: impl Fn(Vec3, Vec3) -> Vec3) -> Result<Mesh> {
    let mut mesh = crate::scene::mesh::sphere(32, 16)?;
    mesh.normals = mesh
        .positions
        .iter()
        .zip(&mesh.normals)
        .map(|(&p, &n)| f(p, n))
        .collect();
    Ok(mesh)
}

/// The default stress sphere scene (light [2, 2, 2], camera [0, 0, 3], shininess 32) with
/// its mesh replaced.
fn sphere_scene_with(mesh: Mesh) -> Result<LoadedScene> {
    mesh_scene(
        "eye = [0.0, 0.0, 3.0]",
        "position = [2.0, 2.0, 2.0]",
        32.0,
        mesh,
    )
}

/// Why the exact-coincidence cases are rendered with `origin = "world"`.
pub(crate) const EXACT_COINCIDENCE_WHY: &str = "n-dot-l-zero and light-at-point need a value that \
    is exactly 0 where the shader computes it: the light in the surface's plane, the light at a \
    vertex. They hold in the frame where the plane passes through the origin (z = 0 \
    interpolates to exactly 0); in the default camera-relative frame the plane is at z = -3, \
    which the per-fragment interpolation reproduces only to within f32 rounding, so N.L is \
    about 1e-7 instead of 0 (diffuse 1e-6, 0 LSB). Those two cases are therefore rendered \
    with origin = world; every other case uses the default, origin = camera";

/// `scene` with `render.origin = "world"` (see [`EXACT_COINCIDENCE_WHY`]).
fn in_world_frame(scene: Result<LoadedScene>) -> Result<LoadedScene> {
    let mut scene = scene?;
    scene.scene.render.origin = Origin::World;
    Ok(scene)
}

/// Sets object 0's model matrix.
fn with_model(mut scene: LoadedScene, model: DMat4) -> Result<LoadedScene> {
    scene
        .objects
        .first_mut()
        .ok_or_else(|| invalid("no object"))?
        .model = model;
    Ok(scene)
}

// --------------------------------------------------------------------- properties ---

/// The ambient-only colour of the stress material under the stress light (0.1 * 1).
const AMBIENT_ONLY: [f64; 3] = [0.1, 0.1, 0.1];

/// `v > max`, or `v` is NaN.
fn above(v: f64, max: f64) -> bool {
    v.is_nan() || v > max
}

/// Every covered pixel is `expect` within `tol` per channel.
fn all_covered_equal(frame: &Frame, expect: [f64; 3], tol: f64) -> std::result::Result<(), String> {
    let mut bad = 0usize;
    let mut first = None;
    for (k, (p, &c)) in frame.pixels.iter().zip(frame.covered).enumerate() {
        if c && (0..3).any(|i| above((p[i] - expect[i]).abs(), tol)) {
            bad += 1;
            first.get_or_insert((k, *p));
        }
    }
    match first {
        None => Ok(()),
        Some((k, p)) => Err(format!(
            "{bad} covered pixels differ from {expect:?} (first: pixel ({}, {}) = {p:?})",
            k as u32 % SIZE,
            k as u32 / SIZE
        )),
    }
}

/// No pixel is covered: every pixel is the background.
fn nothing_drawn(frame: &Frame) -> std::result::Result<(), String> {
    let bg = BACKGROUND.map(f64::from);
    match frame.pixels.iter().position(|p| *p != bg) {
        None => Ok(()),
        Some(k) => Err(format!("pixel {k} is drawn: {:?}", frame.pixels[k])),
    }
}

/// Every pixel is covered (by the reference), and no pixel is the background.
fn everything_drawn(frame: &Frame) -> std::result::Result<(), String> {
    let bg = BACKGROUND.map(f64::from);
    let missing = frame
        .pixels
        .iter()
        .zip(frame.covered)
        .filter(|(p, c)| **p == bg || !**c)
        .count();
    if missing == 0 {
        Ok(())
    } else {
        Err(format!("{missing} pixels are not drawn"))
    }
}

fn ambient_only(frame: &Frame) -> std::result::Result<(), String> {
    all_covered_equal(frame, AMBIENT_ONLY, 1e-6)
}

/// Ambient only, except under flat shading, which lights with the face normal.
fn ambient_only_unless_flat(frame: &Frame) -> std::result::Result<(), String> {
    if frame.combo.shading == ShadingModel::Flat {
        return Ok(());
    }
    ambient_only(frame)
}

/// No specular anywhere: every channel is at most ambient + diffuse of the stress
/// material (red 0.7, green 0.6, blue 0.5).
fn no_specular_above_diffuse(frame: &Frame) -> std::result::Result<(), String> {
    let max = [0.7, 0.6, 0.5];
    for (p, &c) in frame.pixels.iter().zip(frame.covered) {
        if c && (0..3).any(|i| above(p[i], max[i] + 1e-6)) {
            return Err(format!("a pixel is {p:?}, above ambient + diffuse {max:?}"));
        }
    }
    Ok(())
}

/// Shininess 0 defines `x^0 = 1`: every lit pixel (N . L > 0) gets the full specular 0.3,
/// so no pixel brighter than ambient can have less than 0.1 + 0.3 in blue (the diffuse
/// term adds to it). Flat and Phong shading (per triangle, per fragment).
fn full_specular_where_lit(frame: &Frame) -> std::result::Result<(), String> {
    // Gouraud interpolates colours between lit and unlit vertices: the property holds at
    // the vertices only.
    if frame.combo.shading == ShadingModel::Gouraud {
        return Ok(());
    }
    for (p, &c) in frame.pixels.iter().zip(frame.covered) {
        // Blue: ambient 0.1, diffuse 0.4 N.L, specular 0.3 wherever N.L > 0.
        if c && p[0] > AMBIENT_ONLY[0] + 1e-4 && (p[2].is_nan() || p[2] < 0.4 - 1e-5) {
            return Err(format!(
                "a lit pixel {p:?} lacks the full specular term (0^0 = 1)"
            ));
        }
    }
    Ok(())
}

// -------------------------------------------------------------------------- cases ---

fn always(_: Combo) -> bool {
    true
}

fn phong_reflection(c: Combo) -> bool {
    c.reflection == ReflectionModel::Phong
}

fn blinn_phong_reflection(c: Combo) -> bool {
    c.reflection == ReflectionModel::BlinnPhong
}

fn smooth_normals(c: Combo) -> bool {
    c.shading != ShadingModel::Flat
}

const fn render(tutorial: Tutorial) -> Kind {
    Kind::Render {
        bound: ACCURACY,
        wide: None,
        property: None,
        twin: None,
        tutorial,
    }
}

const fn render_with(tutorial: Tutorial, property: Property) -> Kind {
    Kind::Render {
        bound: ACCURACY,
        wide: None,
        property: Some(property),
        twin: None,
        tutorial,
    }
}

/// Every hazard, in the order of STABILITY.md.
pub(crate) fn cases() -> Vec<Case> {
    [
        lighting::exponents(),
        lighting::light_and_view(),
        normals::normals(),
        geometry::degenerate_triangles(),
        transforms::scales_and_mirrors(),
        transforms::depth_ranges(),
        transforms::scene_scales(),
        geometry::triangle_sizes(),
    ]
    .concat()
}
