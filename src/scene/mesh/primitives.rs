//! Procedural meshes: [`sphere`], [`cube`], [`plane`] and [`torus`].
//!
//! All are built in `f64` and stored as `f32`, wind counter-clockwise seen from outside
//! (OpenGL's default front face), have exact analytic normals and texcoords in `[0, 1]`
//! with v up (the OBJ convention). Where a surface wraps around, the seam vertices are
//! duplicated so that texcoords can run from 0 to 1.

use std::f64::consts::PI;

use glam::{Vec2, Vec3};

use super::Mesh;
use crate::error::{Error, Result};

/// The most vertices a primitive may have (2^24).
pub(crate) const MAX_VERTICES: u64 = 1 << 24;

/// `(a + 1) * (b + 1)` grid vertices, refused above [`MAX_VERTICES`].
fn grid_vertices(what: &str, a: u32, b: u32) -> Result<usize> {
    // Each factor is at most 2^32, so only u32::MAX x u32::MAX overflows u64: saturate.
    let n = (u64::from(a) + 1).saturating_mul(u64::from(b) + 1);
    if n > MAX_VERTICES {
        return Err(Error::invalid(
            what,
            format!("{n} vertices exceed the limit of {MAX_VERTICES}"),
        ));
    }
    // n <= 2^24 fits any usize this crate builds for, and u32 indices.
    Ok(n as usize)
}

fn at_least(what: &str, value: u32, min: u32) -> Result<()> {
    if value < min {
        return Err(Error::invalid(
            what,
            format!("must be at least {min}, got {value}"),
        ));
    }
    Ok(())
}

fn v3(x: f64, y: f64, z: f64) -> Vec3 {
    Vec3::new(x as f32, y as f32, z as f32)
}

/// `(sin, cos)` of `2 * pi * k / n`, exact at multiples of a quarter turn and with `k = n`
/// giving exactly the values of `k = 0` (so duplicated seam vertices coincide).
fn turn(k: u32, n: u32) -> (f64, f64) {
    let k = k % n;
    if 4 * u64::from(k) % u64::from(n) == 0 {
        match 4 * u64::from(k) / u64::from(n) {
            0 => (0.0, 1.0),
            1 => (1.0, 0.0),
            2 => (0.0, -1.0),
            _ => (-1.0, 0.0),
        }
    } else {
        (2.0 * PI * f64::from(k) / f64::from(n)).sin_cos()
    }
}

/// A UV sphere of radius 1 centred at the origin, with the poles on the Y axis.
///
/// Vertex `(i, j)` for ring `i` in `0..=rings` and column `j` in `0..=segments`:
/// `theta = pi * i / rings` (the angle from +Y), `phi = 2 * pi * j / segments` (a
/// counter-clockwise turn about +Y seen from above, starting at +X and going towards -Z),
/// position `(sin theta cos phi, cos theta, -sin theta sin phi)`, normal equal to the
/// position, texcoord `(j / segments, 1 - i / rings)` (u grows eastwards, v = 1 at the north
/// pole). Column `j = segments` duplicates column 0 with u = 1, and each pole is
/// `segments + 1` coincident vertices with their own u. Each grid quad gives two
/// triangles, except in the two pole rows where only the non-degenerate one is kept:
/// `segments * (2 * rings - 2)` triangles in all.
///
/// Requires `segments >= 3`, `rings >= 2` and at most 2^24 vertices
/// (`(segments + 1) * (rings + 1)`); otherwise [`Error::Invalid`].
pub(crate) fn sphere(segments: u32, rings: u32) -> Result<Mesh> {
    at_least("sphere segments", segments, 3)?;
    at_least("sphere rings", rings, 2)?;
    let n = grid_vertices("sphere", segments, rings)?;
    let mut positions = Vec::with_capacity(n);
    let mut texcoords = Vec::with_capacity(n);
    for i in 0..=rings {
        // theta = pi * i / rings is half a turn of i / (2 * rings).
        let (st, ct) = turn(i, 2 * rings);
        for j in 0..=segments {
            let (sp, cp) = turn(j, segments);
            positions.push(v3(st * cp, ct, -st * sp));
            texcoords.push(Vec2::new(
                (f64::from(j) / f64::from(segments)) as f32,
                (1.0 - f64::from(i) / f64::from(rings)) as f32,
            ));
        }
    }
    let idx = |i: u32, j: u32| i * (segments + 1) + j;
    let mut indices = Vec::with_capacity(segments as usize * (2 * rings as usize - 2) * 3);
    for i in 0..rings {
        for j in 0..segments {
            let (a, b, c, d) = (idx(i, j), idx(i + 1, j), idx(i + 1, j + 1), idx(i, j + 1));
            if i + 1 != rings {
                indices.extend([a, b, c]); // b and c are the south pole in the last row
            }
            if i != 0 {
                indices.extend([a, c, d]); // a and d are the north pole in the first row
            }
        }
    }
    Ok(Mesh {
        normals: positions.clone(),
        positions,
        texcoords: Some(texcoords),
        colors: None,
        indices,
        topology: crate::scene::mesh::Topology::Triangles,
    })
}

/// A cube of side 2 (`[-1, 1]^3`) centred at the origin: 6 faces of 4 vertices each (24
/// vertices, 12 triangles) with the face's outward normal.
///
/// On each face, texcoord (0, 0) is the corner at `n - u - v` and (1, 1) the one at
/// `n + u + v`, where `n` is the face normal and `u`, `v` the directions in which the
/// texcoords grow, chosen so that `u x v = n` (so the texture is upright and unmirrored seen
/// from outside): on the four sides v is +Y and u points to the viewer's right (+X face: u =
/// -Z; -X: +Z; +Z: +X; -Z: -X); on the top (+Y) u = +X, v = -Z; on the bottom (-Y) u = +X,
/// v = +Z. The face's corners are in the order (0,0), (1,0), (1,1), (0,1), split into the
/// triangles (0, 1, 2) and (0, 2, 3).
pub(crate) fn cube() -> Mesh {
    // (normal, u, v) per face.
    const FACES: [[Vec3; 3]; 6] = [
        [Vec3::X, Vec3::NEG_Z, Vec3::Y],
        [Vec3::NEG_X, Vec3::Z, Vec3::Y],
        [Vec3::Y, Vec3::X, Vec3::NEG_Z],
        [Vec3::NEG_Y, Vec3::X, Vec3::Z],
        [Vec3::Z, Vec3::X, Vec3::Y],
        [Vec3::NEG_Z, Vec3::NEG_X, Vec3::Y],
    ];
    const CORNERS: [Vec2; 4] = [
        Vec2::new(0.0, 0.0),
        Vec2::new(1.0, 0.0),
        Vec2::new(1.0, 1.0),
        Vec2::new(0.0, 1.0),
    ];
    let mut mesh = Mesh {
        positions: Vec::with_capacity(24),
        normals: Vec::with_capacity(24),
        texcoords: Some(Vec::with_capacity(24)),
        colors: None,
        indices: Vec::with_capacity(36),
        topology: crate::scene::mesh::Topology::Triangles,
    };
    for (f, [n, u, v]) in FACES.into_iter().enumerate() {
        for t in CORNERS {
            mesh.positions
                .push(n + u * (2.0 * t.x - 1.0) + v * (2.0 * t.y - 1.0));
            mesh.normals.push(n);
            if let Some(tc) = mesh.texcoords.as_mut() {
                tc.push(t);
            }
        }
        let base = 4 * f as u32;
        mesh.indices
            .extend([0, 1, 2, 0, 2, 3].map(|k: u32| base + k));
    }
    mesh
}

/// The square `[-1, 1] x [-1, 1]` in the XZ plane at y = 0, facing +Y (normal +Y, front face
/// seen from above), as a grid of `segments x segments` quads, two triangles each.
///
/// Vertex `(i, k)` for `i, k` in `0..=segments`: position
/// `(-1 + 2 i / segments, 0, 1 - 2 k / segments)`, texcoord `(i / segments, k / segments)`:
/// u grows along +X and v along -Z, so seen from above with -Z up the texture is upright.
///
/// Requires `segments >= 1` and at most 2^24 vertices (`(segments + 1)^2`); otherwise
/// [`Error::Invalid`].
pub(crate) fn plane(segments: u32) -> Result<Mesh> {
    at_least("plane segments", segments, 1)?;
    let n = grid_vertices("plane", segments, segments)?;
    let s = f64::from(segments);
    let mut positions = Vec::with_capacity(n);
    let mut texcoords = Vec::with_capacity(n);
    for k in 0..=segments {
        for i in 0..=segments {
            let (fi, fk) = (f64::from(i) / s, f64::from(k) / s);
            positions.push(v3(-1.0 + 2.0 * fi, 0.0, 1.0 - 2.0 * fk));
            texcoords.push(Vec2::new(fi as f32, fk as f32));
        }
    }
    let idx = |i: u32, k: u32| k * (segments + 1) + i;
    let mut indices = Vec::with_capacity(segments as usize * segments as usize * 6);
    for k in 0..segments {
        for i in 0..segments {
            let (a, b, c, d) = (idx(i, k), idx(i + 1, k), idx(i + 1, k + 1), idx(i, k + 1));
            indices.extend([a, b, c, a, c, d]);
        }
    }
    Ok(Mesh {
        normals: vec![Vec3::Y; n],
        positions,
        texcoords: Some(texcoords),
        colors: None,
        indices,
        topology: crate::scene::mesh::Topology::Triangles,
    })
}

/// A torus centred at the origin around the Y axis: a tube of radius `minor_radius` whose
/// centre follows the circle of radius `major_radius` in the XZ plane.
///
/// Vertex `(i, j)` for `i` in `0..=rings` (around the tube) and `j` in `0..=segments`
/// (around the Y axis): `phi = 2 pi j / segments`, `psi = 2 pi i / rings`, the centre-circle
/// direction `d = (cos phi, 0, -sin phi)` (a counter-clockwise turn about +Y seen from above,
/// from +X towards -Z), normal `cos psi * d + sin psi * Y` (psi = 0 on the outer equator,
/// pi/2 on top), position `major_radius * d + minor_radius * normal`, texcoord
/// `(j / segments, i / rings)`. Row `rings` and column `segments` duplicate row and column
/// 0. `2 * segments * rings` triangles.
///
/// Requires finite radii with `0 < minor_radius < major_radius`, `segments >= 3`,
/// `rings >= 3` and at most 2^24 vertices (`(segments + 1) * (rings + 1)`); otherwise
/// [`Error::Invalid`].
pub(crate) fn torus(
    major_radius: f32,
    minor_radius: f32,
    segments: u32,
    rings: u32,
) -> Result<Mesh> {
    if !(major_radius.is_finite()
        && minor_radius.is_finite()
        && 0.0 < minor_radius
        && minor_radius < major_radius)
    {
        return Err(Error::invalid(
            "torus radii",
            format!(
                "need finite radii with 0 < minor < major, got major {major_radius}, \
                 minor {minor_radius}"
            ),
        ));
    }
    at_least("torus segments", segments, 3)?;
    at_least("torus rings", rings, 3)?;
    let n = grid_vertices("torus", segments, rings)?;
    let (big, small) = (f64::from(major_radius), f64::from(minor_radius));
    let mut positions = Vec::with_capacity(n);
    let mut normals = Vec::with_capacity(n);
    let mut texcoords = Vec::with_capacity(n);
    for i in 0..=rings {
        let (sq, cq) = turn(i, rings);
        for j in 0..=segments {
            let (sp, cp) = turn(j, segments);
            let (dx, dz) = (cp, -sp);
            let (nx, ny, nz) = (cq * dx, sq, cq * dz);
            normals.push(v3(nx, ny, nz));
            positions.push(v3(big * dx + small * nx, small * ny, big * dz + small * nz));
            texcoords.push(Vec2::new(
                (f64::from(j) / f64::from(segments)) as f32,
                (f64::from(i) / f64::from(rings)) as f32,
            ));
        }
    }
    let idx = |i: u32, j: u32| i * (segments + 1) + j;
    let mut indices = Vec::with_capacity(segments as usize * rings as usize * 6);
    for i in 0..rings {
        for j in 0..segments {
            let (a, b, c, d) = (idx(i, j), idx(i, j + 1), idx(i + 1, j + 1), idx(i + 1, j));
            indices.extend([a, b, c, a, c, d]);
        }
    }
    Ok(Mesh {
        positions,
        normals,
        texcoords: Some(texcoords),
        colors: None,
        indices,
        topology: crate::scene::mesh::Topology::Triangles,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    /// (p0, p1, p2) of every triangle.
    fn tris(m: &Mesh) -> Vec<[Vec3; 3]> {
        m.indices
            .chunks(3)
            .map(|t| [0, 1, 2].map(|k| m.positions[t[k] as usize]))
            .collect()
    }

    fn face_cross([p0, p1, p2]: [Vec3; 3]) -> Vec3 {
        (p1 - p0).cross(p2 - p0)
    }

    fn centroid([p0, p1, p2]: [Vec3; 3]) -> Vec3 {
        (p0 + p1 + p2) / 3.0
    }

    #[test]
    fn triangle_and_vertex_counts() {
        for (s, r) in [(3, 2), (8, 4), (32, 16), (5, 7)] {
            let m = sphere(s, r).unwrap();
            assert_eq!(
                m.triangle_count() as u32,
                s * (2 * r - 2),
                "sphere({s}, {r})"
            );
            assert_eq!(m.positions.len() as u32, (s + 1) * (r + 1));
            m.validate(Path::new("sphere")).unwrap();
        }
        let c = cube();
        assert_eq!((c.triangle_count(), c.positions.len()), (12, 24));
        c.validate(Path::new("cube")).unwrap();
        for s in [1, 2, 5] {
            let m = plane(s).unwrap();
            assert_eq!(m.triangle_count() as u32, 2 * s * s);
            assert_eq!(m.positions.len() as u32, (s + 1) * (s + 1));
            m.validate(Path::new("plane")).unwrap();
        }
        for (s, r) in [(3, 3), (24, 12)] {
            let m = torus(1.0, 0.25, s, r).unwrap();
            assert_eq!(m.triangle_count() as u32, 2 * s * r);
            assert_eq!(m.positions.len() as u32, (s + 1) * (r + 1));
            m.validate(Path::new("torus")).unwrap();
        }
    }

    #[test]
    fn sphere_normals_are_the_unit_positions() {
        let m = sphere(24, 12).unwrap();
        assert_eq!(m.normals, m.positions);
        for p in &m.positions {
            assert!((p.length() - 1.0).abs() < 1e-6, "{p}");
        }
        // The poles are exact.
        assert_eq!(m.positions[0], Vec3::Y);
        assert_eq!(*m.positions.last().unwrap(), Vec3::NEG_Y);
    }

    #[test]
    fn sphere_winding_is_outward_and_no_triangle_is_degenerate() {
        for (s, r) in [(3, 2), (4, 3), (17, 9)] {
            for t in tris(&sphere(s, r).unwrap()) {
                let n = face_cross(t);
                assert!(n.length() > 1e-6, "degenerate triangle {t:?}");
                assert!(n.dot(centroid(t)) > 0.0, "sphere({s}, {r}): inward {t:?}");
            }
        }
    }

    #[test]
    fn sphere_texcoords_follow_latitude_and_longitude() {
        let m = sphere(16, 8).unwrap();
        let tc = m.texcoords.as_ref().unwrap();
        for (p, t) in m.positions.iter().zip(tc) {
            // v = 1 - theta / pi with theta the angle from +Y.
            let theta = p.y.clamp(-1.0, 1.0).acos();
            assert!((t.y - (1.0 - theta / std::f32::consts::PI)).abs() < 1e-5);
            // u = phi / 2 pi, phi measured from +X towards -Z (0 and 1 both on the seam).
            if p.x.hypot(p.z) > 1e-3 {
                let phi = (-p.z).atan2(p.x).rem_euclid(std::f32::consts::TAU);
                let u = phi / std::f32::consts::TAU;
                let d = (t.x - u).abs();
                assert!(d < 1e-5 || (d - 1.0).abs() < 1e-5, "{p} {t}");
            }
        }
    }

    #[test]
    fn sphere_area_approaches_four_pi_from_below() {
        let four_pi = 4.0 * std::f64::consts::PI;
        let mut last_err = f64::INFINITY;
        for (s, r) in [(8, 4), (32, 16), (128, 64), (512, 256)] {
            let area: f64 = tris(&sphere(s, r).unwrap())
                .into_iter()
                .map(|t| 0.5 * f64::from(face_cross(t).length()))
                .sum();
            // An inscribed convex polyhedron has less area than the sphere.
            let err = four_pi - area;
            assert!(err > 0.0 && err < last_err, "sphere({s}, {r}) area {area}");
            last_err = err;
        }
        assert!(
            last_err / four_pi < 1e-4,
            "relative error {}",
            last_err / four_pi
        );
    }

    #[test]
    fn cube_faces_are_outward_with_face_normals_and_full_texcoords() {
        let c = cube();
        let tc = c.texcoords.as_ref().unwrap();
        for p in &c.positions {
            assert_eq!(p.abs(), Vec3::ONE, "corner {p} not on [-1, 1]^3");
        }
        for t in c.indices.chunks(3) {
            let tri = [0, 1, 2].map(|k| c.positions[t[k] as usize]);
            let n = face_cross(tri);
            assert!(n.dot(centroid(tri)) > 0.0, "inward {tri:?}");
            for &i in t {
                // The stored normal is the unit face normal.
                assert_eq!(c.normals[i as usize], n.normalize());
            }
        }
        for face in 0..6 {
            let mut corners: Vec<[u32; 2]> = (0..4)
                .map(|k| tc[4 * face + k].to_array().map(|x| x as u32))
                .collect();
            corners.sort();
            assert_eq!(corners, [[0, 0], [0, 1], [1, 0], [1, 1]]);
        }
    }

    #[test]
    fn cube_texture_is_upright_from_outside() {
        // On the +Z face seen from +Z (x right, y up), texcoord (u, v) = ((x+1)/2, (y+1)/2).
        let c = cube();
        let tc = c.texcoords.as_ref().unwrap();
        for (k, p) in c.positions.iter().enumerate() {
            if c.normals[k] == Vec3::Z {
                assert_eq!(tc[k], Vec2::new((p.x + 1.0) / 2.0, (p.y + 1.0) / 2.0));
            }
            if c.normals[k] == Vec3::Y {
                // Seen from above with -Z up: u along +X, v along -Z.
                assert_eq!(tc[k], Vec2::new((p.x + 1.0) / 2.0, (1.0 - p.z) / 2.0));
            }
        }
    }

    #[test]
    fn plane_faces_up_and_maps_texcoords() {
        let m = plane(3).unwrap();
        for t in tris(&m) {
            let n = face_cross(t);
            assert!(n.y > 0.0 && n.x == 0.0 && n.z == 0.0, "{t:?}");
        }
        assert!(m.normals.iter().all(|&n| n == Vec3::Y));
        assert_eq!(
            m.bounds(),
            (Vec3::new(-1.0, 0.0, -1.0), Vec3::new(1.0, 0.0, 1.0))
        );
        let tc = m.texcoords.as_ref().unwrap();
        for (p, t) in m.positions.iter().zip(tc) {
            assert!((t.x - (p.x + 1.0) / 2.0).abs() < 1e-6);
            assert!((t.y - (1.0 - p.z) / 2.0).abs() < 1e-6);
        }
    }

    /// The outward normal of a torus (axis Y, centre circle radius `big`) at `p`.
    fn torus_normal(p: Vec3, big: f32) -> Vec3 {
        let on_circle = Vec3::new(p.x, 0.0, p.z).normalize() * big;
        (p - on_circle).normalize()
    }

    #[test]
    fn torus_normals_and_winding_match_the_analytic_surface() {
        let (big, small) = (1.5f32, 0.5f32);
        let m = torus(big, small, 20, 12).unwrap();
        for (p, n) in m.positions.iter().zip(&m.normals) {
            let on_circle = Vec3::new(p.x, 0.0, p.z).normalize() * big;
            assert!(((*p - on_circle).length() - small).abs() < 1e-5, "{p}");
            assert!((*n - torus_normal(*p, big)).length() < 1e-5, "{p}: {n}");
        }
        for t in tris(&m) {
            let n = face_cross(t);
            assert!(n.length() > 1e-6);
            assert!(n.dot(torus_normal(centroid(t), big)) > 0.0, "inward {t:?}");
        }
        let (lo, hi) = m.bounds();
        let r = big + small;
        assert!((lo - Vec3::new(-r, -small, -r)).abs().max_element() < 1e-5);
        assert!((hi - Vec3::new(r, small, r)).abs().max_element() < 1e-5);
    }

    #[test]
    fn bad_parameters_are_refused() {
        let invalid = |r: Result<Mesh>| matches!(r, Err(Error::Invalid { .. }));
        assert!(invalid(sphere(2, 4)));
        assert!(invalid(sphere(8, 1)));
        assert!(invalid(sphere(5000, 5000)));
        assert!(invalid(sphere(u32::MAX, u32::MAX)));
        assert!(invalid(plane(0)));
        assert!(invalid(plane(4096))); // 4097^2 > 2^24
        assert!(invalid(torus(1.0, 0.5, 2, 8)));
        assert!(invalid(torus(1.0, 0.5, 8, 2)));
        assert!(invalid(torus(1.0, 1.0, 8, 8)));
        assert!(invalid(torus(0.5, 1.0, 8, 8)));
        assert!(invalid(torus(1.0, 0.0, 8, 8)));
        assert!(invalid(torus(-1.0, -0.5, 8, 8)));
        assert!(invalid(torus(f32::INFINITY, 0.5, 8, 8)));
        assert!(invalid(torus(1.0, f32::NAN, 8, 8)));
        assert!(invalid(torus(u32::MAX as f32, 0.5, u32::MAX, 3)));
    }
}
