//! The model's up axis, decided per model: `--up auto` (the default with `--mesh`) and
//! `[camera] up = "auto"`. Model files carry no up axis: STL has none, OBJ and PLY have
//! none, and the programs that write them differ (CAD programs and slicers are Z-up, most
//! modelling and scanning tools Y-up). [`decide`] looks at what is drawn
//! ([`Drawn`]) and takes the first rule that holds, strongest evidence first:
//!
//! 1. **It lies flat.** A model much thinner along Y or Z than across both other axes (under
//!    [`FLAT`] of each) is a plate, a bed, a terrain, a sheet: it lies with its thin axis up,
//!    and is seen from above at an angle (see [`crate::scene::fit`]). A figure thin along Z
//!    but tall along Y is not flat by this rule: it is thin against one axis only.
//! 2. **It rests on a ground plane.** The lowest Y is 0 and the lowest Z is not (or the other
//!    way round): the file's author put the floor there.
//! 3. **It stands on a base.** The triangles lying in the model's lowest plane along one
//!    axis cover a real share of its cross-section ([`BASE`]) and at least [`BASE_RATIO`]
//!    times the share along the other: a part's flat bottom, a pedestal, a teapot's foot.
//!    A point cloud has no triangles; it stands on its ground ([`ground`]) along the one
//!    axis whose lowest tenth holds a dense slab of its points: the ground of a scan.
//! 4. **Its ends are alike along one axis only.** A made object's top differs from its
//!    bottom (a bottle's neck from its foot) while its front and back are often alike: where
//!    the model is mirror-symmetric along one of Y and Z and not along the other
//!    ([`mirror`]), the symmetric one is not up.
//! 5. **The format's convention.** STL files come from CAD programs and slicers, which are
//!    Z-up; OBJ and PLY files (and the project's own primitives) are mostly Y-up.
//!
//! Rules 2 to 5 (all but a point cloud's ground, which is rough: its lowest points are a few
//! in one corner of it) give way to **how it can rest** ([`rest`]): a model set on a table
//! with an axis up stays only where its centre of mass lies over its support polygon (the convex
//! hull of its lowest points). When the axis a rule picks is one the model would tip over
//! from ([`REST`]) and the other is one it rests on, the other is up: a Y-up bunny in an
//! STL would lie on its side with Z up, a car on a flat body panel that the base rule takes
//! for a base. Objects not made to stand on a table (a boat on its keel, a torch that
//! hangs) defeat it.
//!
//! The decision and its reason are printed by `info` and `render --verbose`; `--up` (or
//! `[camera] up = [x, y, z]`) overrides it.

mod ground;
mod mirror;
mod rest;

use std::path::Path;

use glam::DVec3;

use crate::scene::drawn::Drawn;

/// The least margin (a share of the model's larger extent across the axis) of the centre
/// of mass inside the support polygon for a model to rest with that axis up.
pub(crate) const REST: f64 = 0.01;

/// About how many triangles the centre of mass is taken over (every k-th of a larger mesh).
pub(crate) const CENTRE_SAMPLE: usize = 1 << 17;

/// A model thinner than this share of both other extents along Y or Z lies flat.
pub(crate) const FLAT: f64 = 0.25;

/// The share of its cross-section a model's base must cover to stand on it.
const BASE: f64 = 0.05;

/// How many times larger than the other axis's base a base must be to decide.
const BASE_RATIO: f64 = 3.0;

/// How close to the lowest plane (a share of the model's largest extent) a triangle's
/// corners must be to lie in it (a base), a vertex to touch the table (the support
/// polygon, [`rest`]), and a lowest coordinate to be 0.
const PLANE_TOLERANCE: f64 = 5e-3;

/// The axes a model is decided to have up.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum UpAxis {
    /// +Y.
    Y,
    /// +Z.
    Z,
}

impl UpAxis {
    /// The axis as `--up` spells it.
    pub(crate) fn name(self) -> &'static str {
        match self {
            UpAxis::Y => "+y",
            UpAxis::Z => "+z",
        }
    }

    /// The unit vector.
    pub(crate) fn vector(self) -> [f32; 3] {
        match self {
            UpAxis::Y => [0.0, 1.0, 0.0],
            UpAxis::Z => [0.0, 0.0, 1.0],
        }
    }

    /// The other of the two.
    fn other(self) -> Self {
        match self {
            UpAxis::Y => UpAxis::Z,
            UpAxis::Z => UpAxis::Y,
        }
    }

    /// The axis's letter, upper case.
    fn letter(self) -> char {
        match self {
            UpAxis::Y => 'Y',
            UpAxis::Z => 'Z',
        }
    }

    fn index(self) -> usize {
        match self {
            UpAxis::Y => 1,
            UpAxis::Z => 2,
        }
    }
}

/// The up axis decided for a model, and the rule that decided it.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct UpDecision {
    /// The axis.
    pub axis: UpAxis,
    /// Why, in words (the rule and what it measured).
    pub reason: String,
}

/// The up axis a format's files have by convention.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Convention {
    /// STL: Z-up (CAD programs, slicers).
    ZUp,
    /// OBJ, PLY and the project's primitives: Y-up.
    YUp,
    /// glTF: +Y up by the format's specification; the rules are not consulted.
    Specified,
}

impl Convention {
    /// The convention of the file at `path`, by its extension.
    pub(crate) fn of_path(path: &Path) -> Self {
        let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("");
        if ext.eq_ignore_ascii_case("stl") {
            Convention::ZUp
        } else if ext.eq_ignore_ascii_case("gltf") || ext.eq_ignore_ascii_case("glb") {
            Convention::Specified
        } else {
            Convention::YUp
        }
    }
}

/// What the rules after the first measure of a model, per axis (X, Y, Z).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Evidence {
    /// The area of the triangles lying in the lowest plane across the axis.
    pub base: [f64; 3],
    /// The margin of the centre of mass inside the support polygon with the axis up
    /// ([`rest::margins`]): negative where the model would tip over.
    pub rest: [f64; 3],
    /// For a point cloud, the shares of its points in the lowest and the highest slab
    /// along the axis ([`ground::slabs`]); `[0, 0]` for a mesh (it has a base instead).
    pub ground: [[f64; 2]; 3],
    /// The likeness of the model's two ends along the axis ([`mirror::Occupancy`]): 1 for a
    /// mirror image, near 0 for none; 0 for a point cloud.
    pub mirror: [f64; 3],
}

/// The up axis of what `drawn` holds (see the module's docs); `None` when nothing is drawn.
pub(crate) fn decide(drawn: &Drawn, convention: Convention) -> Option<UpDecision> {
    let (lo, hi) = drawn.bounds()?;
    Some(decide_from(
        lo,
        hi,
        || {
            let (base, com, occupancy) = base_and_centre(drawn, lo, hi);
            Evidence {
                base,
                rest: com.map_or([0.0; 3], |com| rest::margins(drawn, lo, hi, com)),
                ground: if drawn.triangle_count() == 0 {
                    ground::slabs(drawn, lo, hi)
                } else {
                    [[0.0; 2]; 3]
                },
                mirror: occupancy.scores(),
            }
        },
        convention,
    ))
}

/// The rules over the bounds `lo..hi` and the [`Evidence`] (measured only when the first
/// rule does not decide).
pub(crate) fn decide_from(
    lo: DVec3,
    hi: DVec3,
    evidence: impl FnOnce() -> Evidence,
    convention: Convention,
) -> UpDecision {
    let decision = |axis: UpAxis, reason: String| UpDecision { axis, reason };
    if convention == Convention::Specified {
        return decision(
            UpAxis::Y,
            "glTF files are +Y up by the format's specification".into(),
        );
    }
    let e = hi - lo;
    let size = e.max_element().max(f64::MIN_POSITIVE);
    let pct = |v: f64| format!("{:.0}%", 100.0 * v);
    // 1. Flat along Y or Z: under FLAT of both other extents (at most one can be).
    for axis in [UpAxis::Y, UpAxis::Z] {
        let i = axis.index();
        let across = (0..3)
            .filter(|&j| j != i)
            .map(|j| e[j])
            .fold(f64::INFINITY, f64::min);
        if e[i] < FLAT * across {
            return decision(
                axis,
                format!(
                    "it lies flat: its height along {} is {} of its narrower side across",
                    axis.letter(),
                    pct(e[i] / across)
                ),
            );
        }
    }
    let evidence = evidence();
    // Rules 2 to 5 give way where their axis is one the model would tip over from and the
    // other one it rests on.
    let rests = |axis: UpAxis| evidence.rest[axis.index()] >= REST;
    let decision = |axis: UpAxis, reason: String| {
        let other = axis.other();
        if !rests(axis) && rests(other) {
            let (m, o) = (evidence.rest[axis.index()], evidence.rest[other.index()]);
            return decision(
                other,
                format!(
                    "it rests with {} up, not {} ({reason}): its centre of mass is {} of its \
                     width {} its support polygon with {} up, {} inside with {} up",
                    other.letter(),
                    axis.letter(),
                    pct(m.abs()),
                    if m < 0.0 { "outside" } else { "inside" },
                    axis.letter(),
                    pct(o),
                    other.letter()
                ),
            );
        }
        decision(axis, reason)
    };
    // 2. Resting on a ground plane at 0, along one of the axes only.
    let at_zero = |axis: UpAxis| lo[axis.index()].abs() <= PLANE_TOLERANCE * size;
    for (axis, other) in [(UpAxis::Y, UpAxis::Z), (UpAxis::Z, UpAxis::Y)] {
        if at_zero(axis) && !at_zero(other) {
            return decision(
                axis,
                format!(
                    "it rests on the ground plane: its lowest {} is 0",
                    axis.letter()
                ),
            );
        }
    }
    // 3. Standing on a base; a point cloud, on its ground along one of the three axes only.
    // The ground does not give way to the resting rule: a scan's ground is rough, so its
    // lowest points (the support polygon) are a few in one corner of it.
    let grounded = |i: usize| ground::is_ground(evidence.ground[i]);
    for axis in [UpAxis::Y, UpAxis::Z] {
        let [low, high] = evidence.ground[axis.index()];
        let i = axis.index();
        if grounded(i) && (0..3).all(|j| j == i || !grounded(j)) {
            return UpDecision {
                axis,
                reason: format!(
                    "it stands on its ground: {} of its points lie in the lowest tenth of its \
                     height along {} ({} in the highest)",
                    pct(low),
                    axis.letter(),
                    pct(high)
                ),
            };
        }
    }
    let base = evidence.base;
    let cross = |axis: UpAxis| {
        let i = axis.index();
        let area = (0..3).filter(|&j| j != i).map(|j| e[j]).product::<f64>();
        if area > 0.0 { base[i] / area } else { 0.0 }
    };
    let (y, z) = (cross(UpAxis::Y), cross(UpAxis::Z));
    for (axis, mine, other) in [(UpAxis::Y, y, z), (UpAxis::Z, z, y)] {
        if mine >= BASE && mine >= BASE_RATIO * other {
            return decision(
                axis,
                format!(
                    "it stands on a base: the faces at its lowest {} cover {} of its \
                     cross-section (the other axis's {})",
                    axis.letter(),
                    pct(mine),
                    pct(other)
                ),
            );
        }
    }
    // 4. Alike at both ends along one axis, not along the other: the other is up.
    for axis in [UpAxis::Z, UpAxis::Y] {
        let other = axis.other();
        let (alike, differs) = (
            evidence.mirror[other.index()],
            evidence.mirror[axis.index()],
        );
        if alike >= mirror::SYMMETRIC && differs <= mirror::ASYMMETRIC {
            let (o, a) = (other.letter(), axis.letter());
            return decision(
                axis,
                format!(
                    "its two ends along {o} are alike and along {a} differ: it is {} \
                     symmetric across the middle of {o}, {} across that of {a}",
                    pct(alike),
                    pct(differs),
                ),
            );
        }
    }
    // 5. The format's convention.
    match convention {
        Convention::ZUp => decision(
            UpAxis::Z,
            "STL files are Z-up by convention (CAD programs and slicers)".into(),
        ),
        Convention::YUp | Convention::Specified => decision(
            UpAxis::Y,
            "OBJ and PLY files (and the primitives) are Y-up by convention".into(),
        ),
    }
}

/// In one pass over the drawn triangles: for each axis, the area of those whose three
/// corners lie in the lowest plane across it (within [`PLANE_TOLERANCE`] of the largest
/// extent), and the surface's centre of mass (each triangle's centroid weighted by its
/// area, over every k-th triangle so that about [`CENTRE_SAMPLE`] are taken; the points'
/// mean where there is no area, [`rest::point_mean`]), and the grid cells the same k-th
/// triangles occupy ([`mirror::Occupancy`]). The k-th are counted within each chunk of the
/// pass, so the answer does not depend on the threads.
fn base_and_centre(
    drawn: &Drawn,
    lo: DVec3,
    hi: DVec3,
) -> ([f64; 3], Option<DVec3>, mirror::Occupancy) {
    let tolerance = PLANE_TOLERANCE * (hi - lo).max_element();
    let limit = lo + DVec3::splat(tolerance);
    let stride = (drawn.triangle_count() / CENTRE_SAMPLE).max(1);
    let marked = drawn.triangle_count() / stride;
    let (base, area, moment, _, occupancy) = drawn.fold_triangles_along(
        [DVec3::X, DVec3::Y, DVec3::Z],
        || {
            let grid = mirror::Occupancy::new(lo, hi, marked);
            ([0.0; 3], 0.0, DVec3::ZERO, 0usize, grid)
        },
        |acc, corner, _| {
            acc.3 += 1;
            let sampled = acc.3 % stride == 0;
            let first = corner(0);
            let low = (0..3).any(|i| first[i] <= limit[i]);
            if !sampled && !low {
                return;
            }
            // World coordinates: the corners along the world axes.
            let [a, b, c] = [first, corner(1), corner(2)].map(DVec3::from_array);
            let twice = (b - a).cross(c - a).length();
            if !twice.is_finite() {
                return;
            }
            if sampled {
                acc.1 += twice;
                acc.2 += twice * (a + b + c);
                acc.4.mark([a, b, c]);
            }
            for i in 0..3 {
                if a[i] <= limit[i] && b[i] <= limit[i] && c[i] <= limit[i] {
                    acc.0[i] += 0.5 * twice;
                }
            }
        },
        |x, y| {
            let base = std::array::from_fn(|i| x.0[i] + y.0[i]);
            (base, x.1 + y.1, x.2 + y.2, x.3 + y.3, x.4.union(y.4))
        },
    );
    let centre = if area > 0.0 {
        Some(moment / (3.0 * area))
    } else {
        rest::point_mean(drawn)
    };
    (base, centre, occupancy)
}

#[cfg(test)]
mod tests;
