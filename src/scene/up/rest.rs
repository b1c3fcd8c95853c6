//! Whether a model can rest with an axis up. Set on a table with that axis up, it touches
//! the table at its lowest points along the axis (those within [`PLANE_TOLERANCE`] of the
//! lowest plane, as for the base rule); it stays where its centre of mass lies over the convex hull of those points
//! (its support polygon) and tips over where it lies outside. The margin is the centre's
//! distance inside the polygon (negative outside), as a share of the model's larger extent
//! across the axis.
//!
//! The centre of mass is the drawn surface's: each triangle's centroid weighted by its
//! area (a shell's, which a solid's is near enough for the margin's sign), over at most
//! about [`super::CENTRE_SAMPLE`] triangles, every k-th (it rides on the base rule's pass
//! over the triangles, which it would otherwise slow by half on a 2M-triangle mesh); the
//! mean of the points for a point cloud.

use glam::{DVec2, DVec3};

use super::PLANE_TOLERANCE;
use crate::scene::drawn::Drawn;

/// Above this many points a support set is cut down to its convex hull.
const HULL_EVERY: usize = 1 << 12;

/// The mean of the drawn points: the centre of mass of a point cloud (a mesh's is its
/// surface's, taken with the base areas in their pass over the triangles); `None`
/// without points.
pub(crate) fn point_mean(drawn: &Drawn) -> Option<DVec3> {
    let (n, sum) = drawn.fold_along(
        [DVec3::X, DVec3::Y, DVec3::Z],
        || (0usize, DVec3::ZERO),
        |acc, p| {
            acc.0 += 1;
            acc.1 += DVec3::from_array(p);
        },
        |x, y| (x.0 + y.0, x.1 + y.1),
    );
    (n > 0).then(|| sum / n as f64)
}

/// For each axis (X, Y, Z), the margin of the centre of mass `com` inside the support
/// polygon with that axis up (see the module's docs), for the model of bounds `lo..hi`.
pub(crate) fn margins(drawn: &Drawn, lo: DVec3, hi: DVec3, com: DVec3) -> [f64; 3] {
    let e = hi - lo;
    let touch = lo + DVec3::splat(PLANE_TOLERANCE * e.max_element());
    // Across axis i: the other two coordinates, in order.
    let across = |i: usize, p: DVec3| match i {
        0 => DVec2::new(p.y, p.z),
        1 => DVec2::new(p.z, p.x),
        _ => DVec2::new(p.x, p.y),
    };
    let cut = |set: &mut Vec<DVec2>| {
        if set.len() > HULL_EVERY {
            *set = convex_hull(std::mem::take(set));
        }
    };
    let supports = drawn.fold_along(
        [DVec3::X, DVec3::Y, DVec3::Z],
        || [Vec::new(), Vec::new(), Vec::new()],
        |acc: &mut [Vec<DVec2>; 3], p| {
            let p = DVec3::from_array(p);
            for (i, set) in acc.iter_mut().enumerate() {
                if p[i] <= touch[i] {
                    set.push(across(i, p));
                    cut(set);
                }
            }
        },
        |mut x, y| {
            for (a, b) in x.iter_mut().zip(y) {
                a.extend(b);
                cut(a);
            }
            x
        },
    );
    let mut out = [0.0; 3];
    for (i, set) in supports.into_iter().enumerate() {
        let wide = (0..3)
            .filter(|&j| j != i)
            .map(|j| e[j])
            .fold(0.0, f64::max)
            .max(f64::MIN_POSITIVE);
        out[i] = margin(&convex_hull(set), across(i, com)) / wide;
    }
    out
}

/// The convex hull of `points`, counter-clockwise, without collinear points (Andrew's
/// monotone chain); fewer than three points where they are fewer or on one line.
pub(crate) fn convex_hull(mut points: Vec<DVec2>) -> Vec<DVec2> {
    points.retain(|p| p.is_finite());
    points.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
    points.dedup();
    if points.len() < 3 {
        return points;
    }
    let turn = |o: DVec2, a: DVec2, b: DVec2| (a - o).perp_dot(b - o);
    let mut hull: Vec<DVec2> = Vec::with_capacity(points.len() + 1);
    for pass in 0..2 {
        let start = hull.len();
        let chain: Box<dyn Iterator<Item = &DVec2>> = if pass == 0 {
            Box::new(points.iter())
        } else {
            Box::new(points.iter().rev())
        };
        for &p in chain {
            while hull.len() >= start + 2
                && turn(hull[hull.len() - 2], hull[hull.len() - 1], p) <= 0.0
            {
                hull.pop();
            }
            hull.push(p);
        }
        // The last point of each chain is the first of the other.
        hull.pop();
    }
    if hull.len() < 3 {
        // On one line: its two ends.
        return vec![points[0], points[points.len() - 1]];
    }
    hull
}

/// The signed distance of `c` inside the convex polygon `hull` (counter-clockwise):
/// positive inside, the least distance to an edge; negative outside. A hull of one or two
/// points has no inside: minus the distance to it.
pub(crate) fn margin(hull: &[DVec2], c: DVec2) -> f64 {
    match hull {
        [] => f64::NEG_INFINITY,
        [p] => -(c - *p).length(),
        [a, b] => -segment_distance(c, *a, *b),
        _ => {
            let inside = (0..hull.len())
                .map(|k| {
                    let (a, b) = (hull[k], hull[(k + 1) % hull.len()]);
                    (b - a).perp_dot(c - a) / (b - a).length()
                })
                .fold(f64::INFINITY, f64::min);
            if inside >= 0.0 {
                inside
            } else {
                let outside = (0..hull.len())
                    .map(|k| segment_distance(c, hull[k], hull[(k + 1) % hull.len()]))
                    .fold(f64::INFINITY, f64::min);
                -outside
            }
        }
    }
}

/// The distance from `c` to the segment `a..b`.
fn segment_distance(c: DVec2, a: DVec2, b: DVec2) -> f64 {
    let d = b - a;
    let t = if d.length_squared() > 0.0 {
        ((c - a).dot(d) / d.length_squared()).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (c - (a + d * t)).length()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(x: f64, y: f64) -> DVec2 {
        DVec2::new(x, y)
    }

    #[test]
    fn the_hull_is_counter_clockwise_without_inner_or_collinear_points() {
        let h = convex_hull(vec![
            p(0., 0.),
            p(2., 0.),
            p(1., 0.),
            p(2., 2.),
            p(0., 2.),
            p(1., 1.),
            p(0., 0.),
        ]);
        assert_eq!(h, [p(0., 0.), p(2., 0.), p(2., 2.), p(0., 2.)]);
        assert_eq!(convex_hull(vec![p(0., 0.), p(1., 1.), p(2., 2.)]).len(), 2);
        assert_eq!(convex_hull(vec![p(3., 3.)]), [p(3., 3.)]);
    }

    #[test]
    fn the_margin_is_the_distance_inside_and_minus_the_distance_outside() {
        let square = convex_hull(vec![p(0., 0.), p(2., 0.), p(2., 2.), p(0., 2.)]);
        assert!((margin(&square, p(1., 1.)) - 1.0).abs() < 1e-12);
        assert!((margin(&square, p(0.5, 1.)) - 0.5).abs() < 1e-12);
        assert!((margin(&square, p(3., 1.)) + 1.0).abs() < 1e-12);
        assert!((margin(&square, p(3., 3.)) + 2f64.sqrt()).abs() < 1e-12);
        // A line (a knife edge) and a point have no inside.
        assert!((margin(&[p(0., 0.), p(2., 0.)], p(1., 0.))).abs() < 1e-12);
        assert!((margin(&[p(0., 0.), p(2., 0.)], p(1., 1.)) + 1.0).abs() < 1e-12);
        assert!((margin(&[p(0., 0.)], p(0., 2.)) + 2.0).abs() < 1e-12);
    }
}
