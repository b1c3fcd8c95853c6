//! The hazard cases: [`cases`], their scenes and the properties their defined behaviour
//! implies.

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
/// primitive's closedness from the scene's shape (for back-face culling, src/skip.rs), and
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
pub fn grid(n: u32, normal: Vec3) -> Mesh {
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
        indices,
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
pub const EXACT_COINCIDENCE_WHY: &str = "n-dot-l-zero and light-at-point need a value that \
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
pub fn cases() -> Vec<Case> {
    vec![
        Case {
            name: "shininess-0",
            hazard: "specular exponent 0: pow(0, 0) where the specular dot is 0",
            defined: "0^0 = 1: full specular wherever N.L > 0 (as Mesa's fixed-function path)",
            tutorial_note: "pow(clamp(x), 0) left to the driver: reached where V.R <= 0 (Phong reflection)",
            scene: || sphere_with_shininess(0.0),
            kind: render_with(
                Tutorial::Undefined(phong_reflection),
                full_specular_where_lit,
            ),
        },
        Case {
            name: "shininess-1e-6",
            hazard: "a tiny exponent: x^1e-6 jumps from 0 to ~1 at x = 0",
            defined: "x^s for x in [0, 1]; 0 at x = 0 (s > 0)",
            tutorial_note: "same formula (pow(0, s) = 0 for s > 0)",
            scene: || sphere_with_shininess(1e-6),
            kind: render(Tutorial::Agrees),
        },
        Case {
            name: "shininess-0.5",
            hazard: "exponent below 1: infinite slope at x = 0",
            defined: "x^s for x in [0, 1]",
            tutorial_note: "same formula",
            scene: || sphere_with_shininess(0.5),
            kind: render(Tutorial::Agrees),
        },
        Case {
            name: "shininess-1",
            hazard: "exponent 1",
            defined: "x^1 = x",
            tutorial_note: "same formula",
            scene: || sphere_with_shininess(1.0),
            kind: render(Tutorial::Agrees),
        },
        Case {
            name: "shininess-128",
            hazard: "the fixed-function maximum exponent",
            defined: "x^128",
            tutorial_note: "same formula",
            scene: || sphere_with_shininess(128.0),
            kind: render(Tutorial::Agrees),
        },
        Case {
            name: "shininess-1e4",
            hazard: "a huge exponent: pow underflows to 0 except at the highlight's centre",
            defined: "x^1e4 (0 below about x = 0.99)",
            tutorial_note: "same formula",
            scene: || sphere_with_shininess(1e4),
            kind: render(Tutorial::Agrees),
        },
        Case {
            name: "light-behind",
            hazard: "a point light exactly behind the surface (on its axis, N.L = -1 at the centre)",
            defined: "ambient only: diffuse clamped to 0, no specular (N.L <= 0)",
            tutorial_note: "same (clamp and the N.L > 0 test)",
            scene: || {
                mesh_scene(
                    "eye = [0.0, 0.0, 3.0]",
                    "position = [0.0, 0.0, -2.0]",
                    32.0,
                    grid(4, Vec3::Z),
                )
            },
            kind: render_with(Tutorial::Agrees, ambient_only),
        },
        Case {
            name: "n-dot-l-zero",
            hazard: "N.L exactly 0: a point light in the surface's plane",
            defined: "ambient only: diffuse 0 and no specular (the test is N.L > 0, strictly); \
                      rendered with origin = world (see the note on exact coincidences)",
            tutorial_note: "same",
            scene: || {
                in_world_frame(mesh_scene(
                    "eye = [0.0, 0.0, 3.0]",
                    "position = [3.0, 0.0, 0.0]",
                    32.0,
                    grid(4, Vec3::Z),
                ))
            },
            kind: render_with(Tutorial::Agrees, ambient_only),
        },
        Case {
            name: "l-equals-minus-v",
            hazard: "L = -V: the camera sees the back of a surface lit from the front, \
                     light direction exactly opposite to the view direction at the centre vertex",
            defined: "H = safeNormalize(0) = 0, so N.H = 0 and the Blinn-Phong specular is 0^s \
                      (0 for s > 0); Phong's R.V = -1 clamps to 0",
            tutorial_note: "normalize(L + V) of a zero vector (Blinn-Phong): undefined",
            scene: || {
                mesh_scene(
                    "eye = [0.0, 0.0, -3.0]",
                    "type = \"directional\"\ndirection = [0.0, 0.0, -1.0]",
                    32.0,
                    grid(4, Vec3::Z),
                )
            },
            kind: render_with(
                Tutorial::Undefined(blinn_phong_reflection),
                no_specular_above_diffuse,
            ),
        },
        Case {
            name: "light-at-point",
            hazard: "a point light exactly at a shaded vertex (L = 0)",
            defined: "L = safeNormalize(0) = 0: that point is lit by ambient only; rendered \
                      with origin = world (see the note on exact coincidences)",
            tutorial_note: "normalize(0) at the vertex: undefined; the reference's NaN \
                            spreads over its triangles, llvmpipe gives ambient only",
            scene: || {
                // The light is at the grid's centre vertex; the rest of the grid has
                // N.L = 0 (the light is in its plane), so the whole image is ambient only.
                in_world_frame(mesh_scene(
                    "eye = [0.0, 0.0, 3.0]",
                    "position = [0.0, 0.0, 0.0]",
                    32.0,
                    grid(4, Vec3::Z),
                ))
            },
            kind: render_with(Tutorial::Undefined(always), ambient_only),
        },
        Case {
            name: "camera-tangent",
            hazard: "the camera in the shaded points' tangent planes (N.V = 0 at the silhouette), \
                     backlit so that the rim has N.L > 0 with L nearly -V",
            defined: "the same equations; no special case (the terms are continuous there)",
            tutorial_note: "same",
            scene: || {
                toml_scene(
                    "eye = [0.0, 0.0, 3.0]",
                    "position = [0.5, 0.5, -3.0]",
                    &format!(
                        "primitive = \"sphere\"\nsegments = 32\nrings = 16\n{MATERIAL}shininess = 8.0\n"
                    ),
                )
            },
            kind: render(Tutorial::Agrees),
        },
        Case {
            name: "camera-at-vertex",
            hazard: "the camera exactly at a vertex of a bowl (V = 0 there; the near plane clips \
                     the triangles around it)",
            defined: "V = safeNormalize(0) = 0 at that vertex: no specular from it, finite everywhere",
            tutorial_note: "normalize(0) at that vertex, but every triangle through the eye \
                            is seen edge-on and draws nothing: not observable",
            scene: || {
                // The bowl's centre vertex (0, 0, 0) is the eye, looking into the bowl.
                mesh_scene(
                    "eye = [0.0, 0.0, 0.0]\ntarget = [1.0, 0.0, 0.1]\nup = [0.0, 0.0, 1.0]\nnear = 0.01",
                    "position = [0.0, 0.5, 2.0]",
                    32.0,
                    bowl(),
                )
            },
            kind: render(Tutorial::Agrees),
        },
        Case {
            name: "zero-normals",
            hazard: "every vertex normal is (0, 0, 0)",
            defined: "a zero normal lights with ambient only (flat shading uses the face normal)",
            tutorial_note: "normalize(0): undefined (the reference: NaN; llvmpipe: ambient \
                            only, its clamp drops the NaN)",
            scene: || sphere_scene_with(sphere_normals(|_, _| Vec3::ZERO)?),
            kind: render_with(
                Tutorial::Undefined(smooth_normals),
                ambient_only_unless_flat,
            ),
        },
        Case {
            name: "zero-normals-mixed",
            hazard: "zero normals on the left half of a sphere, unit normals on the right",
            defined: "ambient only at the zero normals; interpolated normals between a zero and \
                      a unit normal are renormalized (Phong), colours interpolated (Gouraud)",
            tutorial_note: "normalize(0): undefined",
            scene: || {
                sphere_scene_with(sphere_normals(
                    |p, n| if p.x < 0.0 { Vec3::ZERO } else { n },
                )?)
            },
            kind: render(Tutorial::Undefined(smooth_normals)),
        },
        Case {
            name: "denormal-normals",
            hazard: "unit normals scaled by 1e-40 (every component an f32 denormal)",
            defined: "the direction is kept: normals are normalized on the CPU in f64 before \
                      upload (mesh::unit_normal), so the sphere is lit as with unit normals on \
                      every driver (llvmpipe flushes f32 denormals to zero)",
            tutorial_note: "same (every set receives the normalized normals)",
            scene: || sphere_scene_with(sphere_normals(|_, n| n * 1e-40)?),
            kind: render(Tutorial::Agrees),
        },
        Case {
            name: "tiny-normals",
            hazard: "unit normals scaled by 1e-20 (normal floats whose squared length underflows)",
            defined: "the direction is kept (normalized on the CPU in f64), lit as with unit \
                      normals",
            tutorial_note: "same (every set receives the normalized normals)",
            scene: || sphere_scene_with(sphere_normals(|_, n| n * 1e-20)?),
            kind: render(Tutorial::Agrees),
        },
        Case {
            name: "huge-normals",
            hazard: "unit normals scaled by 1e30 (squared length overflows f32)",
            defined: "the direction is kept (normalized on the CPU in f64), lit as with unit \
                      normals",
            tutorial_note: "same (every set receives the normalized normals)",
            scene: || sphere_scene_with(sphere_normals(|_, n| n * 1e30)?),
            kind: render(Tutorial::Agrees),
        },
        Case {
            name: "non-finite-normals",
            hazard: "an OBJ with `vn nan 0 1` (and 1e308, which is inf in f32)",
            defined: "refused at load with an error naming the file and line",
            tutorial_note: "same (the loader refuses it before any shader runs)",
            scene: || {
                // 1e308 parses as an infinite f32: refused too (else the NaN's error below
                // is not returned and the case fails).
                let inf = crate::scene::mesh::load_obj_str(
                    "inf-normal.obj",
                    "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 1e308 0 1\nf 1//1 2//1 3//1\n",
                    1000,
                );
                match inf {
                    Err(e) if e.to_string().contains("is not finite") => {}
                    Err(e) => return Err(invalid(format!("1e308 refused with {e}"))),
                    Ok(_) => return Err(invalid("the OBJ with a 1e308 normal loaded")),
                }
                crate::scene::mesh::load_obj_str(
                    "nan-normal.obj",
                    "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn nan 0 1\nf 1//1 2//1 3//1\n",
                    1000,
                )?;
                Err(invalid("the OBJ with a NaN normal loaded"))
            },
            kind: Kind::Refused("line 4: normal component \"nan\" is not finite"),
        },
        Case {
            name: "zero-area-triangles",
            hazard: "degenerate triangles (a repeated vertex, three collinear vertices) mixed \
                     into a mesh whose normals are computed from its faces",
            defined: "they draw nothing and do not change the smooth normals: the image equals \
                      the mesh's without them",
            tutorial_note: "same",
            scene: || sphere_scene_with(degenerate_dome(true)),
            kind: Kind::Render {
                bound: ACCURACY,
                wide: None,
                property: None,
                twin: Some((|| sphere_scene_with(degenerate_dome(false)), EXACT)),
                tutorial: Tutorial::Agrees,
            },
        },
        Case {
            name: "sliver-triangles",
            hazard: "long thin triangles: a tilted square cut into 512 slivers (1/10 pixel wide) \
                     and 64 needles whose apex is 1e-6 off their base",
            defined: "the fill rule covers each pixel once; face normals from nearly parallel \
                      edges stay finite",
            tutorial_note: "same",
            scene: || sphere_scene_with(slivers()),
            kind: render(Tutorial::Agrees),
        },
        Case {
            name: "scale-1e-3-1-1e3",
            hazard: "non-uniform scale [1e3, 1, 1e-3]: a flattened sphere, normal matrix \
                     diag(1e-3, 1, 1e3)",
            defined: "normals by the inverse-transpose, renormalized",
            tutorial_note: "same",
            scene: || {
                toml_scene(
                    "eye = [0.0, 0.0, 3.0]",
                    "position = [2.0, 2.0, 2.0]",
                    &format!(
                        "primitive = \"sphere\"\nsegments = 32\nrings = 16\nscale = [1000.0, 1.0, 0.001]\n{MATERIAL}shininess = 32.0\n"
                    ),
                )
            },
            kind: render(Tutorial::Agrees),
        },
        Case {
            name: "scale-1e-3-1e3-1",
            hazard: "non-uniform scale [1e-3, 1e3, 1] seen from the side: a needle 2000 high",
            defined: "normals by the inverse-transpose, renormalized",
            tutorial_note: "same",
            scene: || {
                toml_scene(
                    "eye = [3.0, 0.0, 0.0]\nfar = 10000.0",
                    "position = [2.0, 2.0, 2.0]",
                    &format!(
                        "primitive = \"sphere\"\nsegments = 32\nrings = 16\nscale = [0.001, 1000.0, 1.0]\n{MATERIAL}shininess = 32.0\n"
                    ),
                )
            },
            kind: render(Tutorial::Agrees),
        },
        Case {
            name: "mirror",
            hazard: "a mirroring model matrix (scale [-1, 1, 1], negative determinant) on a \
                     sphere, which is symmetric under the mirror",
            defined: "normals by the inverse-transpose stay outward: the image equals that of \
                      the same sphere mirrored on the CPU (identity model matrix)",
            tutorial_note: "same",
            scene: || mirror_scene(true),
            kind: Kind::Render {
                bound: ACCURACY,
                wide: None,
                property: None,
                twin: Some((|| mirror_scene(false), ACCURACY)),
                tutorial: Tutorial::Agrees,
            },
        },
        Case {
            name: "singular-scale",
            hazard: "scale [1, 1, 0]: a dome flattened into the plane z = 0; the normal \
                     matrix's inverse does not exist",
            defined: "the adjugate (cofactor) matrix is used: normals collapse onto +Z, so the \
                      image equals a flat square's with normals +Z",
            tutorial_note: "same (the normal matrix is computed on the CPU)",
            scene: || {
                let scene = sphere_scene_with(dome())?;
                with_model(scene, DMat4::from_scale(DVec3::new(1.0, 1.0, 0.0)))
            },
            kind: Kind::Render {
                bound: ACCURACY,
                wide: None,
                property: None,
                twin: Some((|| sphere_scene_with(grid(12, Vec3::Z)), ACCURACY)),
                tutorial: Tutorial::Agrees,
            },
        },
        Case {
            name: "near-far-1e3",
            hazard: "near 0.01, far 10 (ratio 1e3): a sphere in front of a wall",
            defined: "depth resolves the two surfaces (24-bit depth, GL_LESS)",
            tutorial_note: "same",
            scene: || depth_scene(0.01, 10.0),
            kind: render(Tutorial::Agrees),
        },
        Case {
            name: "near-far-1e5",
            hazard: "near 1e-4, far 10 (ratio 1e5)",
            defined: "depth resolves the two surfaces",
            tutorial_note: "same",
            scene: || depth_scene(1e-4, 10.0),
            kind: render(Tutorial::Agrees),
        },
        Case {
            name: "near-far-1e7",
            hazard: "near 1e-4, far 1e3 (ratio 1e7)",
            defined: "depth resolves the two surfaces (0.5 apart at distance 3)",
            tutorial_note: "same",
            scene: || depth_scene(1e-4, 1e3),
            kind: render(Tutorial::Agrees),
        },
        Case {
            name: "near-far-1e7-far",
            hazard: "near 0.1, far 1e6 (ratio 1e7)",
            defined: "depth resolves the two surfaces",
            tutorial_note: "same",
            scene: || depth_scene(0.1, 1e6),
            kind: render(Tutorial::Agrees),
        },
        Case {
            name: "scene-scale-1e-6",
            hazard: "the whole scene (sphere, camera, light, near, far) scaled by 1e-6: \
                     triangles of about 1e-7",
            defined: "floating point is scale-invariant here: the image equals the unit scene's",
            tutorial_note: "same",
            scene: || scaled_scene(1e-6),
            kind: Kind::Render {
                bound: ACCURACY,
                wide: None,
                property: None,
                twin: Some((|| scaled_scene(1.0), ACCURACY)),
                tutorial: Tutorial::Agrees,
            },
        },
        Case {
            name: "scene-scale-1e6",
            hazard: "the whole scene scaled by 1e6: triangles of about 1e5",
            defined: "the image equals the unit scene's",
            tutorial_note: "same",
            scene: || scaled_scene(1e6),
            kind: Kind::Render {
                bound: ACCURACY,
                wide: None,
                property: None,
                twin: Some((|| scaled_scene(1.0), ACCURACY)),
                tutorial: Tutorial::Agrees,
            },
        },
        Case {
            name: "tiny-triangles-1e-6",
            hazard: "4096 triangles 2e-6 across (1/20000 pixel), each around a pixel centre",
            defined: "a triangle smaller than the 1/256-pixel grid snaps to zero area and draws \
                      nothing",
            tutorial_note: "same",
            scene: || sphere_scene_with(tiny_triangles(1e-6)),
            kind: render_with(Tutorial::Agrees, nothing_drawn),
        },
        Case {
            name: "small-triangles-0.1px",
            hazard: "4096 triangles 1/10 pixel across, each around a pixel centre",
            defined: "a triangle is drawn where it covers a pixel centre (after snapping to \
                      1/256 pixel): every pixel exactly once",
            tutorial_note: "same",
            scene: || sphere_scene_with(tiny_triangles(0.05 * PIXEL)),
            kind: render_with(Tutorial::Agrees, everything_drawn),
        },
        Case {
            name: "huge-triangles-1e5",
            hazard: "a floor of two triangles 2e5 across, reaching behind the camera (clipped \
                     by the near plane), lit by a point light 1 above it",
            defined: "clipped and lit per fragment from the interpolated world position",
            tutorial_note: "same; 2 LSB on 1.8% of the pixels (its L and V are normalized \
                            per vertex and interpolated across the triangle; 0.22% with \
                            origin = world)",
            scene: || huge_floor(1e5),
            kind: Kind::Render {
                bound: ACCURACY,
                wide: None,
                property: Some(at_most_material_sum),
                twin: None,
                // Measured: 2 LSB on 1.75% of the pixels (Phong shading and reflection;
                // 0.22% with origin = world), from L and V normalized per vertex and
                // interpolated across 2e5, which llvmpipe does in f32.
                tutorial: Tutorial::Bound(Bound {
                    max_lsb: 2,
                    share_over_1: 0.03,
                    coverage_mismatches: 0,
                }),
            },
        },
        Case {
            name: "huge-triangles-1e6",
            hazard: "the same floor 2e6 across",
            defined: "clipped and lit per fragment from the interpolated world position; GL \
                      holds a wider bound (see the note on bounds)",
            tutorial_note: "same, wider bound still (L and V interpolated across the triangle)",
            scene: || huge_floor(1e6),
            kind: Kind::Render {
                bound: Bound {
                    max_lsb: 12,
                    share_over_1: 0.30,
                    coverage_mismatches: 8,
                },
                wide: Some(HUGE_TRIANGLES_WHY),
                property: Some(at_most_material_sum),
                twin: None,
                tutorial: Tutorial::Bound(Bound {
                    max_lsb: 40,
                    share_over_1: 0.60,
                    coverage_mismatches: 8,
                }),
            },
        },
    ]
}

/// Why huge-triangles-1e6 holds a wider bound than the accuracy bound.
pub const HUGE_TRIANGLES_WHY: &str = "llvmpipe clips and interpolates in f32, the \
    reference in f64. Coordinates of a triangle 2e6 across are resolved to about \
    1e6 * 2^-24 = 0.06 units, which near the camera (near = 0.1) is a large part of a pixel, \
    and the interpolated world position is off enough for per-fragment lighting to differ \
    by up to 6 LSB (Phong shading; flat and Gouraud agree). Measured on llvmpipe (Mesa \
    22.3.6): with the default camera-relative coordinates, coverage agrees exactly; with \
    origin = world, 27 pixels at the image's right edge are left uncovered by GL (the \
    reference covers them) and lighting differs by up to 9 LSB. The floor at 2e5 across: no \
    difference; cut into 16 x 16 quads at 2e6: none. The bound is the measurement plus a \
    margin; meshes with triangles over about 1e6 times the near distance should be \
    tessellated";

/// The floor of huge-triangles: the plane primitive (2 triangles) scaled by `s` in x and z.
fn huge_floor(s: f32) -> Result<LoadedScene> {
    toml_scene(
        "eye = [0.0, 1.0, 3.0]\ntarget = [0.0, 0.0, 0.0]",
        "position = [0.0, 1.0, 0.0]",
        &format!(
            "primitive = \"plane\"\ntranslate = [0.0, -0.5, 0.0]\nscale = [{s:?}, 1.0, {s:?}]\n{MATERIAL}shininess = 32.0\n"
        ),
    )
}

/// Nothing exceeds the material's sum of terms (1.0 in red).
fn at_most_material_sum(frame: &Frame) -> std::result::Result<(), String> {
    for (p, &c) in frame.pixels.iter().zip(frame.covered) {
        if c && (0..3).any(|i| above(p[i], 1.0 + 1e-6)) {
            return Err(format!("a pixel is {p:?}, above the material's sum 1.0"));
        }
    }
    Ok(())
}

/// The two-sided zero-area case's dome: a height field (z = 0.3 (1 - r^2)) with smooth
/// normals computed from its faces, with or without degenerate triangles added.
fn degenerate_dome(degenerate: bool) -> Mesh {
    let mut mesh = height_field(8, |x, y| (0.3 * (1.0 - x * x - y * y), DVec3::Z));
    if degenerate {
        let n = mesh.positions.len() as u32;
        // Triangles with a repeated vertex.
        for k in 0..n.saturating_sub(2) {
            mesh.indices.extend([k, k, k + 1]);
            mesh.indices.extend([k, k + 1, k + 1]);
        }
        // Three distinct collinear vertices (new ones, used by nothing else).
        let base = mesh.positions.len() as u32;
        for k in 0..3 {
            let t = k as f32 * 0.5;
            mesh.positions.push(Vec3::new(-1.0 + t, 0.2, 0.25));
            mesh.normals.push(Vec3::Z);
            if let Some(tc) = mesh.texcoords.as_mut() {
                tc.push(Vec2::ZERO);
            }
        }
        mesh.indices.extend([base, base + 1, base + 2]);
    }
    mesh.compute_smooth_normals();
    mesh
}

/// A bowl (z = 0.3 r^2) with exact normals, its centre vertex at the origin.
fn bowl() -> Mesh {
    height_field(12, |x, y| {
        let h = 0.3;
        (
            h * (x * x + y * y),
            DVec3::new(-2.0 * h * x, -2.0 * h * y, 1.0).normalize(),
        )
    })
}

/// A shallow dome (z = 0.3 (1 - r^2)) with exact normals (all with z > 0).
fn dome() -> Mesh {
    height_field(12, |x, y| {
        let h = 0.3;
        (
            h * (1.0 - x * x - y * y),
            DVec3::new(2.0 * h * x, 2.0 * h * y, 1.0).normalize(),
        )
    })
}

/// A tilted square (rotated in object space) cut into 512 vertical slivers, plus 64 needles
/// whose apex is 1e-6 off their base line.
fn slivers() -> Mesh {
    let rot = DMat4::from_rotation_y(0.5) * DMat4::from_rotation_x(-0.4);
    let normal = rot.transform_vector3(DVec3::Z).as_vec3();
    let mut positions = Vec::new();
    let mut indices = Vec::new();
    let n = 512u32;
    for i in 0..=n {
        let x = -1.0 + 2.0 * f64::from(i) / f64::from(n);
        positions.push(rot.transform_point3(DVec3::new(x, -1.0, 0.0)).as_vec3());
        positions.push(rot.transform_point3(DVec3::new(x, 0.4, 0.0)).as_vec3());
    }
    for i in 0..n {
        let (a, b, c, d) = (2 * i, 2 * i + 2, 2 * i + 3, 2 * i + 1);
        indices.extend([a, b, c, a, c, d]);
    }
    for k in 0..64u32 {
        let x0 = -0.9 + 1.8 * f64::from(k) / 64.0;
        let base = positions.len() as u32;
        positions.push(rot.transform_point3(DVec3::new(x0, 0.5, 0.0)).as_vec3());
        positions.push(
            rot.transform_point3(DVec3::new(x0 + 0.02, 0.9, 0.0))
                .as_vec3(),
        );
        positions.push(
            rot.transform_point3(DVec3::new(x0 + 0.01, 0.7 + 1e-6, 0.0))
                .as_vec3(),
        );
        indices.extend([base, base + 2, base + 1]);
    }
    let count = positions.len();
    Mesh {
        positions,
        normals: vec![normal; count],
        texcoords: None,
        indices,
    }
}

/// The size of a pixel on the plane z = 0 seen by the stress camera (eye [0, 0, 3], fovy
/// 45 degrees).
const PIXEL: f64 = 2.0 * 3.0 * 0.414_213_562_373_095_1 / SIZE as f64;

/// One triangle of size `s` around each pixel centre of the stress camera's view of the
/// plane z = 0 (pixel centre at the middle of its base's height).
fn tiny_triangles(s: f64) -> Mesh {
    // The stress camera: eye [0, 0, 3], fovy 45: the plane z = 0 spans +-3 tan(22.5 deg).
    let half = 3.0 * (22.5f64).to_radians().tan();
    let mut positions = Vec::new();
    let mut indices = Vec::new();
    for j in 0..SIZE {
        for i in 0..SIZE {
            let cx = (f64::from(i) + 0.5) / f64::from(SIZE) * 2.0 - 1.0;
            let cy = 1.0 - (f64::from(j) + 0.5) / f64::from(SIZE) * 2.0;
            let (x, y) = (cx * half, cy * half);
            let base = positions.len() as u32;
            positions.push(Vec3::new((x - s) as f32, (y - s) as f32, 0.0));
            positions.push(Vec3::new((x + s) as f32, (y - s) as f32, 0.0));
            positions.push(Vec3::new(x as f32, (y + s) as f32, 0.0));
            indices.extend([base, base + 1, base + 2]);
        }
    }
    let count = positions.len();
    Mesh {
        positions,
        normals: vec![Vec3::Z; count],
        texcoords: None,
        indices,
    }
}

/// A sphere mirrored in x, by the model matrix (scale `[-1, 1, 1]`) or, for the twin, on the
/// CPU: positions and normals negated in x, each triangle `(a, b, c)` written `(b, a, c)` so
/// that it winds counter-clockwise again and keeps its last (provoking) vertex.
fn mirror_scene(by_model: bool) -> Result<LoadedScene> {
    let scene = toml_scene(
        "eye = [0.3, 0.5, 3.0]",
        "position = [1.0, 2.0, 2.0]",
        &format!("primitive = \"sphere\"\nsegments = 32\nrings = 16\n{MATERIAL}shininess = 32.0\n"),
    )?;
    if by_model {
        return with_model(scene, DMat4::from_scale(DVec3::new(-1.0, 1.0, 1.0)));
    }
    let mut mesh = crate::scene::mesh::sphere(32, 16)?;
    let flip = |v: &mut Vec3| v.x = -v.x;
    mesh.positions.iter_mut().for_each(flip);
    mesh.normals.iter_mut().for_each(flip);
    for t in mesh.indices.chunks_exact_mut(3) {
        t.swap(0, 1);
    }
    with_mesh(scene, mesh)
}

/// A sphere 0.5 in front of a wall (a scaled cube) with the given near and far planes.
fn depth_scene(near: f32, far: f32) -> Result<LoadedScene> {
    let mut scene = toml_scene(
        &format!("eye = [0.0, 0.0, 3.0]\nnear = {near:?}\nfar = {far:?}"),
        "position = [1.0, 2.0, 3.0]",
        &format!(
            "primitive = \"sphere\"\nsegments = 32\nrings = 16\nscale = [0.8, 0.8, 0.8]\n{MATERIAL}shininess = 32.0\n"
        ),
    )?;
    let wall = crate::scene::load::LoadedObject {
        label: "wall".into(),
        // No scene object of its own: judged by its mesh.
        source: scene.scene.objects.len(),
        mesh: Arc::new(crate::scene::mesh::cube()),
        material: scene.objects[0].material.clone(),
        texture: None,
        model: DMat4::from_translation(DVec3::new(0.0, 0.0, -1.3))
            * DMat4::from_scale(DVec3::new(3.0, 3.0, 0.1)),
    };
    scene.objects.push(wall);
    Ok(scene)
}

/// The sphere scene with every length (model, camera, light, near, far) scaled by `s`.
fn scaled_scene(s: f32) -> Result<LoadedScene> {
    toml_scene(
        &format!(
            "eye = [{:?}, {:?}, {:?}]\nnear = {:?}\nfar = {:?}",
            0.2 * s,
            0.3 * s,
            3.0 * s,
            0.1 * s,
            100.0 * s
        ),
        &format!("position = [{:?}, {:?}, {:?}]", 2.0 * s, 2.0 * s, 2.0 * s),
        &format!(
            "primitive = \"sphere\"\nsegments = 32\nrings = 16\nscale = [{s:?}, {s:?}, {s:?}]\n{MATERIAL}shininess = 32.0\n"
        ),
    )
}

/// Identical images (twins that differ only in what draws nothing).
const EXACT: Bound = Bound {
    max_lsb: 0,
    share_over_1: 0.0,
    coverage_mismatches: 0,
};
