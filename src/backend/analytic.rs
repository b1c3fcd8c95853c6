//! The analytic backend: ray-casts the exact primitives (sphere, plane, cube, torus) with
//! exact per-pixel positions, normals and texcoords, and lights every pixel with the
//! corrected equations. It is the ground truth a tessellated primitive approaches.
//!
//! One ray per pixel, through the pixel centre (x + 0.5, y + 0.5), from the camera through
//! the inverse of `proj * view`; the nearest hit in front of the near plane wins. The
//! texcoords follow each primitive's mesh parametrization (src/scene/mesh/primitives.rs), so a
//! texture lands where it lands on the mesh.

use glam::{DMat4, DVec2, DVec3, DVec4};
use rayon::prelude::*;

use crate::error::{Error, Refusal, Result};
use crate::scene::Shape;
use crate::scene::frame::{FrameUniforms, normal_matrix};
use crate::scene::lighting::ShaderSet;
use crate::scene::load::LoadedScene;

/// What a pixel's ray hit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Hit {
    /// Index into the scene's objects.
    pub object: usize,
    /// Distance along the (unit) ray.
    pub t: f64,
    /// World-space position, relative to the frame's origin ([`FrameUniforms::origin`]).
    pub position: DVec3,
    /// World-space normal (not normalized: the lighting normalizes it).
    pub normal: DVec3,
    /// Texture coordinates, in the primitive's mesh parametrization.
    pub texcoord: DVec2,
    /// Which smooth patch of the object's surface was hit: the normal is continuous
    /// within a patch and jumps between two (a crease). The cube's face, 0..6 in the mesh's
    /// face order (+X, -X, +Y, -Y, +Z, -Z); 0 for the sphere, plane and torus, which are
    /// one patch each.
    pub patch: u32,
}

/// One primitive's hit in its object space, before the model matrix places it.
#[derive(Clone, Copy, Debug)]
struct LocalHit {
    /// Distance along the ray (the world distance: the ray is not renormalized).
    t: f64,
    /// Object-space position.
    position: DVec3,
    /// Object-space normal.
    normal: DVec3,
    /// Texture coordinates.
    texcoord: DVec2,
    /// The surface patch, as [`Hit::patch`].
    patch: u32,
}

/// The exact surface of one primitive, in object space.
#[derive(Clone, Copy, Debug)]
enum Surface {
    Sphere,
    Plane,
    Cube,
    Torus { major: f64, minor: f64 },
}

impl Surface {
    fn of(shape: &Shape) -> Option<Surface> {
        match *shape {
            Shape::Sphere { .. } => Some(Surface::Sphere),
            Shape::Plane { .. } => Some(Surface::Plane),
            Shape::Cube => Some(Surface::Cube),
            Shape::Torus {
                major_radius,
                minor_radius,
                ..
            } => Some(Surface::Torus {
                major: f64::from(major_radius),
                minor: f64::from(minor_radius),
            }),
            Shape::Mesh(_) | Shape::Bunny => None,
        }
    }

    /// The nearest hit with t in (t_min, t_max).
    fn intersect(self, o: DVec3, d: DVec3, t_min: f64, t_max: f64) -> Option<LocalHit> {
        match self {
            Surface::Sphere => {
                // |o + t d|^2 = 1, solved with the numerically stable quadratic.
                let (a, b, c) = (d.dot(d), o.dot(d), o.dot(o) - 1.0);
                let disc = b * b - a * c;
                if disc < 0.0 {
                    return None;
                }
                let q = -(b + b.signum() * disc.sqrt());
                let (t0, t1) = (q / a, c / q);
                let t = [t0.min(t1), t0.max(t1)]
                    .into_iter()
                    .find(|t| *t > t_min && *t < t_max)?;
                let p = o + d * t;
                Some(LocalHit {
                    t,
                    position: p,
                    normal: p,
                    texcoord: sphere_texcoord(p),
                    patch: 0,
                })
            }
            Surface::Plane => {
                if d.y == 0.0 {
                    return None;
                }
                let t = -o.y / d.y;
                let p = o + d * t;
                (t > t_min && t < t_max && p.x.abs() <= 1.0 && p.z.abs() <= 1.0).then(|| LocalHit {
                    t,
                    position: p,
                    normal: DVec3::Y,
                    texcoord: DVec2::new((p.x + 1.0) / 2.0, (1.0 - p.z) / 2.0),
                    patch: 0,
                })
            }
            Surface::Cube => {
                // Slabs: entry is the largest of the per-axis near distances.
                let inv = d.recip();
                let (ta, tb) = ((-DVec3::ONE - o) * inv, (DVec3::ONE - o) * inv);
                let (near, far) = (ta.min(tb), ta.max(tb));
                let (t0, t1) = (near.max_element(), far.min_element());
                if t0 > t1 {
                    return None;
                }
                let t = [t0, t1].into_iter().find(|t| *t > t_min && *t < t_max)?;
                let p = o + d * t;
                let (face, [n, u, v]) = cube_face(p);
                Some(LocalHit {
                    t,
                    position: p,
                    normal: n,
                    texcoord: DVec2::new((p.dot(u) + 1.0) / 2.0, (p.dot(v) + 1.0) / 2.0),
                    patch: face,
                })
            }
            Surface::Torus { major, minor } => torus_hit(major, minor, o, d, t_min, t_max),
        }
    }
}

/// Texcoord of a point on the unit sphere: (phi / 2pi, 1 - theta / pi), phi measured from +X
/// towards -Z about +Y, theta from +Y, as the mesh's vertices are placed.
fn sphere_texcoord(p: DVec3) -> DVec2 {
    let theta = p.y.clamp(-1.0, 1.0).acos();
    let phi = (-p.z).atan2(p.x).rem_euclid(std::f64::consts::TAU);
    DVec2::new(
        phi / std::f64::consts::TAU,
        1.0 - theta / std::f64::consts::PI,
    )
}

/// The cube's faces, (normal, u, v) each, in the mesh's own order (src/scene/mesh/primitives.rs).
const CUBE_FACES: [[DVec3; 3]; 6] = [
    [DVec3::X, DVec3::NEG_Z, DVec3::Y],
    [DVec3::NEG_X, DVec3::Z, DVec3::Y],
    [DVec3::Y, DVec3::X, DVec3::NEG_Z],
    [DVec3::NEG_Y, DVec3::X, DVec3::Z],
    [DVec3::Z, DVec3::X, DVec3::Y],
    [DVec3::NEG_Z, DVec3::NEG_X, DVec3::Y],
];

/// The cube face a surface point lies on: its index into [`CUBE_FACES`] and its entry.
fn cube_face(p: DVec3) -> (u32, [DVec3; 3]) {
    let a = p.abs();
    let face = if a.x >= a.y && a.x >= a.z {
        if p.x > 0.0 { 0 } else { 1 }
    } else if a.y >= a.z {
        if p.y > 0.0 { 2 } else { 3 }
    } else if p.z > 0.0 {
        4
    } else {
        5
    };
    (face, CUBE_FACES[face as usize])
}

/// Ray-torus intersection: the implicit f(p) = (|p.xz| - R)^2 + p.y^2 - r^2 is sampled
/// along the ray inside the bounding sphere in steps of r/64 (fine enough that no crossing
/// is missed except grazing ones narrower than that), the first sign change is bisected
/// to f64 precision, and the normal is the exact one: from the tube's centre circle.
fn torus_hit(
    major: f64,
    minor: f64,
    o: DVec3,
    d: DVec3,
    t_min: f64,
    t_max: f64,
) -> Option<LocalHit> {
    let f = |t: f64| {
        let p = o + d * t;
        let q = DVec2::new(p.x, p.z).length() - major;
        q * q + p.y * p.y - minor * minor
    };
    // Clip the search to the bounding sphere of radius R + r.
    let bound = major + minor;
    let (b, c) = (o.dot(d), o.dot(o) - bound * bound);
    let disc = b * b - c;
    if disc < 0.0 {
        return None;
    }
    let (mut lo, end) = ((-b - disc.sqrt()).max(t_min), (-b + disc.sqrt()).min(t_max));
    if lo >= end {
        return None;
    }
    let step = minor / 64.0;
    let mut f_lo = f(lo);
    while lo < end {
        let hi = (lo + step).min(end);
        let f_hi = f(hi);
        if f_lo > 0.0 && f_hi <= 0.0 {
            let (mut a, mut b) = (lo, hi);
            for _ in 0..60 {
                let m = 0.5 * (a + b);
                if f(m) > 0.0 { a = m } else { b = m }
            }
            let t = 0.5 * (a + b);
            let p = o + d * t;
            let radial = DVec2::new(p.x, p.z);
            let dir = radial.normalize_or(DVec2::X);
            let centre = DVec3::new(dir.x, 0.0, dir.y) * major;
            let n = (p - centre).normalize();
            let tau = std::f64::consts::TAU;
            let phi = (-p.z).atan2(p.x).rem_euclid(tau);
            let psi = p.y.atan2(radial.length() - major).rem_euclid(tau);
            return Some(LocalHit {
                t,
                position: p,
                normal: n,
                texcoord: DVec2::new(phi / tau, psi / tau),
                patch: 0,
            });
        }
        lo = hi;
        f_lo = f_hi;
    }
    None
}

/// Every pixel's nearest hit, row-major with the top row first.
pub(crate) fn trace(scene: &LoadedScene) -> Result<Vec<Option<Hit>>> {
    let s = &scene.scene;
    let surfaces = s
        .objects
        .iter()
        .map(|o| {
            Surface::of(&o.shape).ok_or_else(|| {
                Error::invalid(
                    "backend",
                    format!("the analytic backend renders primitives only (sphere, plane, cube, torus), not {}", o.shape.describe()),
                )
            })
        })
        .collect::<Result<Vec<_>>>()?;
    // Positions relative to the frame's origin, as every backend takes them.
    let frame = FrameUniforms::new(s);
    let models: Vec<DMat4> = s
        .objects
        .iter()
        .map(|o| frame.model(&o.model_matrix_f64()))
        .collect();
    let inverses: Vec<DMat4> = models.iter().map(|m| m.inverse()).collect();
    let normals: Vec<_> = models.iter().map(normal_matrix).collect();
    if models
        .iter()
        .any(|m| m.determinant() == 0.0 || !m.is_finite())
    {
        return Err(Error::invalid(
            "object",
            "the analytic backend needs invertible model matrices",
        ));
    }
    let inv_vp = (frame.proj * frame.view).inverse();
    let (w, h) = (s.output.width as usize, s.output.height as usize);
    let eye = frame.camera_position;
    let near = f64::from(s.camera.near);
    Ok((0..w * h)
        .into_par_iter()
        .map(|i| {
            let (x, y) = (i % w, i / w);
            // Window coordinates have y up; image row 0 is the top.
            let ndc = DVec2::new(
                (x as f64 + 0.5) / w as f64 * 2.0 - 1.0,
                1.0 - (y as f64 + 0.5) / h as f64 * 2.0,
            );
            let far_point = inv_vp * DVec4::new(ndc.x, ndc.y, 1.0, 1.0);
            let dir = (far_point.truncate() / far_point.w - eye).normalize();
            let mut best: Option<Hit> = None;
            for (k, surface) in surfaces.iter().enumerate() {
                // Object space: the ray is not renormalized, so t stays the world distance.
                let o = inverses[k].transform_point3(eye);
                let d = inverses[k].transform_vector3(dir);
                let t_max = best.map_or(f64::INFINITY, |b| b.t);
                if let Some(local) = surface.intersect(o, d, near, t_max) {
                    best = Some(Hit {
                        object: k,
                        t: local.t,
                        position: models[k].transform_point3(local.position),
                        normal: normals[k] * local.normal,
                        texcoord: local.texcoord,
                        patch: local.patch,
                    });
                }
            }
            best
        })
        .collect())
}

/// Pixels on or next to an analytic silhouette or crease: a pixel whose 3x3 neighbourhood
/// holds a different object, background, or another [`Hit::patch`] of the same object (a
/// cube's edge, where the normal jumps). Tessellation and rasterization move silhouettes
/// and edges by a fraction of a pixel, so a pixel there can take the other side's colour;
/// comparisons of shading error leave these pixels out and count them apart.
///
/// `hits` is [`trace`]'s output for a `width x height` image (row-major, top row first).
///
/// # Panics
///
/// When `hits.len()` is not `width * height`.
pub(crate) fn silhouette_mask(hits: &[Option<Hit>], width: usize, height: usize) -> Vec<bool> {
    assert_eq!(
        hits.len(),
        width * height,
        "silhouette_mask: {} hits for a {width}x{height} image",
        hits.len()
    );
    let id = |x: usize, y: usize| hits[y * width + x].map(|h| (h.object, h.patch));
    (0..width * height)
        .map(|i| {
            let (x, y) = (i % width, i / width);
            let me = id(x, y);
            (y.saturating_sub(1)..(y + 2).min(height))
                .any(|yy| (x.saturating_sub(1)..(x + 2).min(width)).any(|xx| id(xx, yy) != me))
        })
        .collect()
}

/// What the analytic backend refuses: it lights with the corrected set's equations whatever
/// `shaders` says, so the fixed-function set, cut-out textures (it has no alpha test), and
/// what the corrected set refuses ([`crate::pipeline::check`]).
pub(crate) fn check(scene: &LoadedScene) -> Result<()> {
    if scene.scene.render.shaders == ShaderSet::FixedFunction {
        return Err(Error::refused(
            "render.shaders",
            Refusal::NoFixedFunction {
                backend: "analytic",
            },
        ));
    }
    // A ray that passes a cut-out's hole would have to go on to what is behind it.
    crate::pipeline::check_no_cutout(scene, "the analytic backend")?;
    crate::pipeline::check(scene, ShaderSet::Corrected).map_err(|e| e.by_backend("analytic"))
}

/// Lights every hit with the corrected set's equations (Phong shading: exact per pixel)
/// and writes the image as the framebuffer would: `round(clamp(c, 0, 1) * 255)`.
pub(crate) fn shade(scene: &LoadedScene, hits: &[Option<Hit>]) -> Result<image::RgbaImage> {
    let s = &scene.scene;
    // One loaded object per scene object, in order: a hit's object indexes both.
    if !scene
        .objects
        .iter()
        .map(|o| o.source)
        .eq(0..s.objects.len())
    {
        return Err(Error::invalid(
            "backend",
            "the analytic backend renders primitives only",
        ));
    }
    let frame = FrameUniforms::new(s);
    // Open primitives (the plane) are lit two-sided, as the corrected set lights them.
    let closed = crate::scene::skip::closed_objects(scene, |m| crate::scene::skip::is_closed(m));
    let shaders: Vec<_> = scene
        .objects
        .iter()
        .zip(closed)
        .map(|(o, closed)| {
            crate::pipeline::cpu::ExactShader::new(&frame, o, s.render.reflection, closed)
        })
        .collect();
    let background = s.output.background.map(f64::from);
    let (w, h) = (s.output.width, s.output.height);
    let pixels: Vec<[u8; 4]> = hits
        .par_iter()
        .map(|hit| {
            let c = match hit {
                Some(hit) => shaders[hit.object]
                    .shade(hit.position, hit.normal, hit.texcoord)
                    .to_array(),
                None => background,
            };
            let [r, g, b] = c.map(crate::pipeline::cpu::to_unorm8);
            [r, g, b, 255]
        })
        .collect();
    image::RgbaImage::from_raw(w, h, pixels.into_flattened())
        .ok_or_else(|| Error::invalid("output", "image size overflow"))
}

/// Ray-casts and shades `scene`.
pub(crate) fn render(scene: &LoadedScene) -> Result<image::RgbaImage> {
    check(scene)?;
    let hits = trace(scene)?;
    shade(scene, &hits)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn hit(object: usize, patch: u32) -> Option<Hit> {
        Some(Hit {
            object,
            t: 1.0,
            position: DVec3::ZERO,
            normal: DVec3::Z,
            texcoord: DVec2::ZERO,
            patch,
        })
    }

    #[test]
    fn the_mask_marks_creases_within_an_object_as_well_as_silhouettes() {
        // 8 x 3: object 0's patch 0 | object 0's patch 1 | object 1 | background, 2 columns
        // each. Every column next to a change is masked, in every row.
        let row = [
            hit(0, 0),
            hit(0, 0),
            hit(0, 1),
            hit(0, 1),
            hit(1, 0),
            hit(1, 0),
            None,
            None,
        ];
        let hits: Vec<_> = (0..3).flat_map(|_| row).collect();
        let mask = silhouette_mask(&hits, 8, 3);
        let expected = [false, true, true, true, true, true, true, false];
        for y in 0..3 {
            assert_eq!(mask[8 * y..8 * y + 8], expected, "row {y}");
        }
    }

    #[test]
    fn cube_faces_follow_the_mesh_order() {
        let points = [
            DVec3::X,
            DVec3::NEG_X,
            DVec3::Y,
            DVec3::NEG_Y,
            DVec3::Z,
            DVec3::NEG_Z,
        ];
        for (i, p) in points.into_iter().enumerate() {
            let (face, [n, _, _]) = cube_face(p * 0.5 + DVec3::new(p.z, p.x, p.y).abs() * 0.1);
            assert_eq!((face as usize, n), (i, p));
        }
    }
}
