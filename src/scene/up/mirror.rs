//! Whether a model's two ends along an axis are alike: its mirror symmetry across the plane
//! through the middle of its bounds, perpendicular to the axis. Gravity tells a made
//! object's top from its bottom (a bottle's neck from its foot, a loaf's crust from its
//! flat underside, a carton's gable from its base) while its front and back, or its left
//! and right, are often alike. So where a model is mirror-symmetric along one of Y and Z
//! ([`SYMMETRIC`]) and not along the other ([`ASYMMETRIC`]), the symmetric one is not its
//! up axis. A box, a ball or a cylinder is alike along both, and a figure or an animal along
//! neither: the rule says nothing of them.
//!
//! [`Occupancy::scores`] measures the likeness as the overlap of the surface's occupancy of a
//! [`GRID`]³ grid over the bounds with its mirror image: the cells both occupy, over the
//! cells either does (1 for a perfect mirror image, near 0 for none). The surface is sampled
//! on each triangle finely enough to mark every cell it crosses (more coarsely where many
//! long triangles would take more than [`BUDGET`] samples), over the triangles the centre of
//! mass is taken over (every k-th of a mesh larger than about [`super::CENTRE_SAMPLE`]
//! triangles), in the same pass.

use glam::DVec3;

/// The cells along each axis of the occupancy grid.
pub(crate) const GRID: usize = 32;

/// The least likeness of a model's two ends along an axis for them to be alike.
pub(crate) const SYMMETRIC: f64 = 0.9;

/// The most likeness of a model's two ends along the other axis for them to differ.
pub(crate) const ASYMMETRIC: f64 = 0.6;

/// The most samples along a triangle's edge (a triangle spanning the grid needs `GRID`).
const MAX_STEPS: usize = GRID;

/// About the most samples all the marked triangles take together: a mesh of many long
/// triangles (a fan of slivers) is sampled more coarsely, each triangle taking an equal
/// share, so that the grid costs a few milliseconds whatever the mesh.
const BUDGET: usize = 1 << 20;

/// The cells of the grid over a model's bounds that its surface occupies, marked triangle
/// by triangle (see the module's docs), one bit a cell.
#[derive(Clone, Debug)]
pub(crate) struct Occupancy {
    lo: DVec3,
    cell: DVec3,
    /// The most steps along an edge: [`MAX_STEPS`], or fewer where many triangles are
    /// marked ([`BUDGET`]).
    max_steps: usize,
    bits: Vec<u64>,
}

impl Occupancy {
    /// No cell occupied, over the bounds `lo..hi`, for marking about `triangles` triangles.
    pub(crate) fn new(lo: DVec3, hi: DVec3, triangles: usize) -> Self {
        // `s` steps take (s + 1)(s + 2) / 2 samples.
        let share = BUDGET / triangles.max(1);
        let max_steps = (1..=MAX_STEPS)
            .take_while(|s| (s + 1) * (s + 2) / 2 <= share)
            .last()
            .unwrap_or(1);
        Occupancy {
            lo,
            cell: ((hi - lo) / GRID as f64).max(DVec3::splat(f64::MIN_POSITIVE)),
            max_steps,
            bits: vec![0; GRID * GRID * GRID / 64],
        }
    }

    /// The bit of the cell at `[x, y, z]`, each in `0..GRID`.
    fn bit([x, y, z]: [usize; 3]) -> usize {
        (x * GRID + y) * GRID + z
    }

    /// Marks the cell that holds `p` (clamped into the grid).
    fn set(&mut self, p: DVec3) {
        let q = ((p - self.lo) / self.cell).floor();
        let at = |v: f64| (v.max(0.0) as usize).min(GRID - 1);
        let k = Self::bit([at(q.x), at(q.y), at(q.z)]);
        self.bits[k / 64] |= 1 << (k % 64);
    }

    fn occupied(&self, cell: [usize; 3]) -> bool {
        let k = Self::bit(cell);
        self.bits[k / 64] >> (k % 64) & 1 == 1
    }

    /// Marks the cells the triangle `a b c` crosses: points along its edges from `a` at most
    /// a cell apart (at most `max_steps` along an edge), and the rows between them; a
    /// triangle no longer than a cell, its centroid's.
    pub(crate) fn mark(&mut self, [a, b, c]: [DVec3; 3]) {
        if !(a.is_finite() && b.is_finite() && c.is_finite()) {
            return;
        }
        let cells = |d: DVec3| (d / self.cell).abs().max_element();
        let longest = cells(b - a).max(cells(c - a)).max(cells(c - b));
        if longest <= 1.0 {
            // No longer than a cell, as the many triangles of a fine mesh are: its centroid
            // (its neighbours mark the cells around).
            self.set((a + b + c) / 3.0);
            return;
        }
        let steps = (longest.ceil() as usize).clamp(1, self.max_steps);
        for i in 0..=steps {
            for j in 0..=steps - i {
                let (u, v) = (i as f64 / steps as f64, j as f64 / steps as f64);
                self.set(a + (b - a) * u + (c - a) * v);
            }
        }
    }

    /// The cells either occupies.
    pub(crate) fn union(mut self, other: Self) -> Self {
        for (a, b) in self.bits.iter_mut().zip(other.bits) {
            *a |= b;
        }
        self
    }

    /// For each axis (X, Y, Z), the likeness of the marked surface with its mirror image
    /// across the middle of the bounds along the axis: the cells both occupy over those
    /// either does; 0 where none is marked (a point cloud).
    pub(crate) fn scores(&self) -> [f64; 3] {
        std::array::from_fn(|axis| {
            let (mut both, mut either) = (0usize, 0usize);
            for x in 0..GRID {
                for y in 0..GRID {
                    for z in 0..GRID {
                        let mut mirrored = [x, y, z];
                        mirrored[axis] = GRID - 1 - mirrored[axis];
                        let here = self.occupied([x, y, z]);
                        let there = self.occupied(mirrored);
                        both += usize::from(here && there);
                        either += usize::from(here || there);
                    }
                }
            }
            if either > 0 {
                both as f64 / either as f64
            } else {
                0.0
            }
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::drawn::Drawn;
    use crate::scene::mesh::primitives;
    use glam::DMat4;

    /// The scores of what `drawn` holds, as the up rules measure them.
    fn scores(drawn: &Drawn) -> [f64; 3] {
        let (lo, hi) = drawn.bounds().unwrap();
        super::super::base_and_centre(drawn, lo, hi).2.scores()
    }

    /// The scores of the bundled cube (side 2) placed by each of `models`.
    fn scores_of(models: &[DMat4]) -> [f64; 3] {
        let cube = primitives::cube();
        scores(&Drawn::new(models.iter().map(|&m| (&cube, m))))
    }

    /// A bottle along `up`: a body 2 x 3 x 2 and a neck 0.6 x 1 x 0.6 on top of it.
    fn bottle(up: DMat4) -> [DMat4; 2] {
        let t = DMat4::from_translation;
        let s = |x, y, z| DMat4::from_scale(glam::DVec3::new(x, y, z));
        [
            up * s(1., 1.5, 1.),
            up * t(glam::DVec3::new(0., 2., 0.)) * s(0.3, 0.5, 0.3),
        ]
    }

    #[test]
    fn a_box_is_alike_at_both_ends_of_every_axis() {
        let s = scores_of(&[DMat4::from_scale(glam::DVec3::new(1., 3., 0.5))]);
        assert!(s.iter().all(|&v| v > 0.99), "{s:?}");
    }

    #[test]
    fn a_bottle_differs_along_its_axis_only() {
        let s = scores_of(&bottle(DMat4::IDENTITY));
        assert!(s[0] >= SYMMETRIC && s[2] >= SYMMETRIC, "{s:?}");
        assert!(s[1] <= ASYMMETRIC, "{s:?}");
        // Turned so that its axis is Z (+Y to +Z): the other way round.
        let s = scores_of(&bottle(DMat4::from_rotation_x(std::f64::consts::FRAC_PI_2)));
        assert!(s[0] >= SYMMETRIC && s[1] >= SYMMETRIC, "{s:?}");
        assert!(s[2] <= ASYMMETRIC, "{s:?}");
    }

    #[test]
    fn many_triangles_are_sampled_within_the_budget() {
        let (lo, hi) = (glam::DVec3::ZERO, glam::DVec3::ONE);
        // A few triangles may take a cell's steps across the whole grid.
        assert_eq!(Occupancy::new(lo, hi, 12).max_steps, MAX_STEPS);
        // Many: each (s + 1)(s + 2) / 2 samples, all of them within the budget.
        for n in [1000, 50_000, 200_000, 1 << 17, 1 << 20, 1 << 24] {
            let s = Occupancy::new(lo, hi, n).max_steps;
            assert!(s >= 1, "{n}: {s}");
            assert!(
                s == 1 || n * (s + 1) * (s + 2) / 2 <= BUDGET,
                "{n} triangles, {s} steps"
            );
        }
    }

    #[test]
    fn a_point_cloud_has_no_surface_to_compare() {
        let mesh = crate::scene::mesh::Mesh::points(
            vec![glam::Vec3::ZERO, glam::Vec3::ONE],
            None,
            None,
            None,
        );
        assert_eq!(scores(&Drawn::new([(&mesh, DMat4::IDENTITY)])), [0.0; 3]);
    }
}
