//! Where a point cloud stands: its ground. A point cloud has no faces, so the base rule
//! (the area of the faces in the lowest plane) sees nothing; a scan has a ground of its own
//! instead. A scanner (aerial or terrestrial, or a photogrammetry rig) samples every
//! surface it sees, and the one it sees most of is the ground the scanned thing stands on:
//! its points pile up in a thin slab at the bottom along the up axis, while along a
//! horizontal axis they spread over the extent. [`slabs`] measures, for each axis, the share
//! of the points in the lowest and in the highest [`SLAB`] of the extent along it; a cloud
//! stands on its ground along an axis where the lowest slab holds at least [`GROUND`] of
//! them (twice an even spread's share) and [`super::BASE_RATIO`] times the highest slab's: a
//! slab at one end only. The two ends of a closed shell (a ball, a box scanned all round)
//! are alike, and a partial scan of a figure (one side of it) is densest at no end below.

use glam::DVec3;

use crate::scene::drawn::Drawn;

/// The share of the extent along an axis that its lowest (and highest) slab spans.
pub(crate) const SLAB: f64 = 0.1;

/// The least share of the points in the lowest slab for a cloud to stand on its ground:
/// twice what an even spread puts there.
pub(crate) const GROUND: f64 = 2.0 * SLAB;

/// For each axis (X, Y, Z), the share of the drawn points in the lowest and in the highest
/// [`SLAB`] of the extent `lo..hi` along it (`[0, 0]` along an axis with no extent).
pub(crate) fn slabs(drawn: &Drawn, lo: DVec3, hi: DVec3) -> [[f64; 2]; 3] {
    let e = hi - lo;
    let (low, high) = (lo + SLAB * e, hi - SLAB * e);
    let (n, counts) = drawn.fold_along(
        [DVec3::X, DVec3::Y, DVec3::Z],
        || (0usize, [[0usize; 2]; 3]),
        |acc, p| {
            acc.0 += 1;
            for i in 0..3 {
                if e[i] > 0.0 {
                    acc.1[i][0] += usize::from(p[i] <= low[i]);
                    acc.1[i][1] += usize::from(p[i] >= high[i]);
                }
            }
        },
        |x, y| {
            let c = std::array::from_fn(|i| [x.1[i][0] + y.1[i][0], x.1[i][1] + y.1[i][1]]);
            (x.0 + y.0, c)
        },
    );
    let n = n.max(1) as f64;
    counts.map(|[l, h]| [l as f64 / n, h as f64 / n])
}

/// Whether the slab shares `[low, high]` along an axis ([`slabs`]) are a ground below.
pub(crate) fn is_ground([low, high]: [f64; 2]) -> bool {
    low >= GROUND && low >= super::BASE_RATIO * high
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::mesh::Mesh;
    use glam::{DMat4, Vec3};

    /// A point cloud of `points` (no faces, no normals).
    fn cloud(points: Vec<Vec3>) -> Mesh {
        Mesh::points(points, None, None, None)
    }

    /// A regular grid of `n` x `n` points over `[-w, w]^2` at height `h` (Z).
    fn grid(n: usize, w: f32, h: f32) -> impl Iterator<Item = Vec3> {
        (0..n * n).map(move |k| {
            let (i, j) = ((k % n) as f32, (k / n) as f32);
            let t = |i: f32| -w + 2.0 * w * i / (n - 1) as f32;
            Vec3::new(t(i), t(j), h)
        })
    }

    fn shares(points: Vec<Vec3>) -> [[f64; 2]; 3] {
        let mesh = cloud(points);
        let drawn = Drawn::new([(&mesh, DMat4::IDENTITY)]);
        let (lo, hi) = drawn.bounds().unwrap();
        slabs(&drawn, lo, hi)
    }

    #[test]
    fn a_scan_of_a_building_on_its_ground_has_the_ground_below() {
        // An aerial scan: the ground (a 40 x 40 grid at z = 0, 1600 points) around a block
        // 20 x 20 x 10 whose roof (400 points at z = 10) and walls (4 x 10 x 10 points)
        // were scanned too.
        let mut p: Vec<Vec3> = grid(40, 50.0, 0.0).collect();
        p.extend(grid(20, 10.0, 10.0));
        for k in 0..100 {
            let (s, z) = (-10.0 + 2.0 * (k % 10) as f32, (k / 10) as f32);
            p.extend([
                Vec3::new(s, -10.0, z),
                Vec3::new(s, 10.0, z),
                Vec3::new(-10.0, s, z),
                Vec3::new(10.0, s, z),
            ]);
        }
        let s = shares(p);
        assert!(is_ground(s[2]), "{s:?}");
        // Along X and Y the points spread over the extent.
        assert!(!is_ground(s[0]) && !is_ground(s[1]), "{s:?}");
    }

    #[test]
    fn a_closed_shell_or_a_figure_has_no_ground() {
        // Counter-examples: a box scanned all round (its two ends alike along every axis),
        // and a figure standing along Y thin along Z whose points are densest at its top
        // (a head and shoulders above thin legs): no ground along any axis.
        let mut p = Vec::new();
        for face in 0..6 {
            for k in 0..100 {
                let (a, b) = (
                    (k % 10) as f32 / 9.0 * 2.0 - 1.0,
                    (k / 10) as f32 / 9.0 * 2.0 - 1.0,
                );
                let s = if face % 2 == 0 { -1.0 } else { 1.0 };
                p.push(match face / 2 {
                    0 => Vec3::new(s, a, b),
                    1 => Vec3::new(a, s, b),
                    _ => Vec3::new(a, b, s),
                });
            }
        }
        let s = shares(p);
        assert!(s.iter().all(|&a| !is_ground(a)), "{s:?}");
        let figure: Vec<Vec3> = (0..200)
            .map(|k| {
                let y = 2.0 * (k as f32 / 199.0).sqrt();
                Vec3::new((k % 7) as f32 * 0.1 - 0.3, y, (k % 3) as f32 * 0.05)
            })
            .collect();
        let s = shares(figure);
        assert!(s.iter().all(|&a| !is_ground(a)), "{s:?}");
    }
}
