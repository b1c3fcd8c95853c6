//! Polygon triangulation: a fan for convex polygons, ear clipping for the others, so that
//! the triangles cover exactly the polygon's area.

use glam::{DVec2, DVec3, Vec3};

/// The most corners a non-convex polygon is ear-clipped with (ear clipping is quadratic
/// in the corners); a larger one is triangulated as a fan and [`Triangulation::fan_fallback`]
/// says so.
pub(crate) const EAR_CLIP_LIMIT: usize = 1024;

/// A polygon's triangles as index triples into its corners, each wound as the polygon.
pub(crate) struct Triangulation {
    pub triangles: Vec<[usize; 3]>,
    /// A non-convex polygon over [`EAR_CLIP_LIMIT`] corners, triangulated as a fan.
    pub fan_fallback: bool,
}

/// Triangulates the polygon with corners `points` (at least 3), in their order.
///
/// The polygon is projected onto the plane of its Newell normal. A convex polygon (or a
/// degenerate one, with no normal) becomes the fan `0 i i+1`, as OBJ importers do; any
/// other one is ear-clipped: a corner whose triangle with its neighbours turns the
/// polygon's way and holds no other corner is cut off, until three remain. A polygon
/// with no ear (self-intersecting) ends with a fan of what is left.
pub(crate) fn triangulate(points: &[Vec3]) -> Triangulation {
    let n = points.len();
    let fan = |from: &[usize]| -> Vec<[usize; 3]> {
        (1..from.len().saturating_sub(1))
            .map(|i| [from[0], from[i], from[i + 1]])
            .collect()
    };
    let all: Vec<usize> = (0..n).collect();
    let done = |triangles, fan_fallback| Triangulation {
        triangles,
        fan_fallback,
    };
    if n <= 3 {
        return done(fan(&all), false);
    }
    let Some(flat) = project(points) else {
        return done(fan(&all), false);
    };
    let turns = |a: DVec2, b: DVec2, c: DVec2| (b - a).perp_dot(c - b);
    let convex = (0..n).all(|i| turns(flat[i], flat[(i + 1) % n], flat[(i + 2) % n]) >= 0.0);
    if convex {
        return done(fan(&all), false);
    }
    if n > EAR_CLIP_LIMIT {
        return done(fan(&all), true);
    }
    let mut left = all;
    let mut triangles = Vec::with_capacity(n - 2);
    while left.len() > 3 {
        let m = left.len();
        let ear = (0..m).find(|&i| {
            let (a, b, c) = (left[(i + m - 1) % m], left[i], left[(i + 1) % m]);
            let (pa, pb, pc) = (flat[a], flat[b], flat[c]);
            turns(pa, pb, pc) > 0.0
                && !left.iter().any(|&k| {
                    k != a && k != b && k != c && {
                        let p = flat[k];
                        p != pa && p != pb && p != pc && inside(p, pa, pb, pc)
                    }
                })
        });
        let Some(i) = ear else {
            triangles.extend(fan(&left));
            return done(triangles, false);
        };
        triangles.push([left[(i + m - 1) % m], left[i], left[(i + 1) % m]]);
        left.remove(i);
    }
    triangles.push([left[0], left[1], left[2]]);
    done(triangles, false)
}

/// Whether `p` is inside or on the edges of the counter-clockwise triangle `a b c`.
fn inside(p: DVec2, a: DVec2, b: DVec2, c: DVec2) -> bool {
    (b - a).perp_dot(p - a) >= 0.0
        && (c - b).perp_dot(p - b) >= 0.0
        && (a - c).perp_dot(p - c) >= 0.0
}

/// The corners in 2D, in the plane across the Newell normal's largest axis, flipped so
/// that the polygon winds counter-clockwise; `None` for a polygon with no area.
fn project(points: &[Vec3]) -> Option<Vec<DVec2>> {
    let p: Vec<DVec3> = points.iter().map(|v| v.as_dvec3()).collect();
    let normal: DVec3 = (0..p.len()).map(|i| p[i].cross(p[(i + 1) % p.len()])).sum();
    let a = normal.abs();
    if !normal.is_finite() || a.max_element() <= 0.0 {
        return None;
    }
    // Dropping axis k keeps the two others in the order that makes (u, v, k) right-handed.
    let (k, u, v) = if a.z >= a.x && a.z >= a.y {
        (2, 0, 1)
    } else if a.x >= a.y {
        (0, 1, 2)
    } else {
        (1, 2, 0)
    };
    let sign = normal[k].signum();
    Some(p.iter().map(|q| DVec2::new(q[u], q[v] * sign)).collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Twice the signed area of the triangles, in the XY plane.
    fn area(points: &[Vec3], tris: &[[usize; 3]]) -> f32 {
        tris.iter()
            .map(|&[a, b, c]| (points[b] - points[a]).cross(points[c] - points[a]).z)
            .sum()
    }

    #[test]
    fn convex_polygons_are_fans() {
        let quad = [Vec3::ZERO, Vec3::X, Vec3::new(1.0, 1.0, 0.0), Vec3::Y];
        assert_eq!(triangulate(&quad).triangles, vec![[0, 1, 2], [0, 2, 3]]);
    }

    #[test]
    fn a_concave_polygon_is_ear_clipped_to_its_own_area() {
        // An arrow-head with its reflex corner (0.5, 1) second: the fan from corner 0
        // would use the diagonal outside the polygon (a triangle wound backwards).
        let p = [
            Vec3::new(2.0, 1.0, 0.0),
            Vec3::new(0.5, 1.0, 0.0),
            Vec3::new(0.0, 2.0, 0.0),
            Vec3::ZERO,
        ];
        let shoelace: f32 = (0..4).map(|i| p[i].cross(p[(i + 1) % 4]).z).sum();
        let t = triangulate(&p);
        assert_eq!(t.triangles.len(), 2);
        assert!((area(&p, &t.triangles) - shoelace).abs() < 1e-6);
        // Every triangle winds as the polygon (counter-clockwise: positive).
        for &[a, b, c] in &t.triangles {
            assert!((p[b] - p[a]).cross(p[c] - p[a]).z > 0.0);
        }
    }

    #[test]
    fn clockwise_and_tilted_polygons_keep_their_winding() {
        // An L shape, clockwise seen from +Z, then turned onto the YZ plane.
        let l = [
            (0.0, 0.0),
            (0.0, 2.0),
            (1.0, 2.0),
            (1.0, 1.0),
            (2.0, 1.0),
            (2.0, 0.0),
        ];
        let flat: Vec<Vec3> = l.iter().map(|&(x, y)| Vec3::new(x, y, 0.0)).collect();
        let t = triangulate(&flat);
        assert_eq!(t.triangles.len(), 4);
        assert!(
            (area(&flat, &t.triangles) + 6.0).abs() < 1e-6,
            "area 3, clockwise"
        );
        let tilted: Vec<Vec3> = l.iter().map(|&(x, y)| Vec3::new(0.0, x, y)).collect();
        let t = triangulate(&tilted);
        let sum: f32 = t
            .triangles
            .iter()
            .map(|&[a, b, c]| (tilted[b] - tilted[a]).cross(tilted[c] - tilted[a]).x)
            .sum();
        assert!((sum + 6.0).abs() < 1e-6, "{sum}");
    }

    #[test]
    fn degenerate_and_huge_non_convex_polygons_fall_back_to_fans() {
        let line = [Vec3::ZERO, Vec3::X, Vec3::X * 2.0, Vec3::X * 3.0];
        assert_eq!(triangulate(&line).triangles.len(), 2);
        // A star of EAR_CLIP_LIMIT + 2 corners.
        let n = EAR_CLIP_LIMIT + 2;
        let star: Vec<Vec3> = (0..n)
            .map(|i| {
                let a = i as f32 * std::f32::consts::TAU / n as f32;
                let r = if i % 2 == 0 { 1.0 } else { 0.5 };
                Vec3::new(r * a.cos(), r * a.sin(), 0.0)
            })
            .collect();
        let t = triangulate(&star);
        assert!(t.fan_fallback);
        assert_eq!(t.triangles.len(), n - 2);
    }
}
