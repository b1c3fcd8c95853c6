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
        let other = match axis {
            UpAxis::Y => UpAxis::Z,
            UpAxis::Z => UpAxis::Y,
        };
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
    let [_, my, mz] = evidence.mirror;
    for (axis, alike, differs) in [(UpAxis::Z, my, mz), (UpAxis::Y, mz, my)] {
        if alike >= mirror::SYMMETRIC && differs <= mirror::ASYMMETRIC {
            let other = if axis == UpAxis::Z { 'Y' } else { 'Z' };
            return decision(
                axis,
                format!(
                    "its two ends along {other} are alike and along {} differ: it is {} \
                     symmetric across the middle of {other}, {} across that of {}",
                    axis.letter(),
                    pct(alike),
                    pct(differs),
                    axis.letter()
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
    let (base, area, moment, _, occupancy) = drawn.fold_triangles_along(
        [DVec3::X, DVec3::Y, DVec3::Z],
        || {
            (
                [0.0; 3],
                0.0,
                DVec3::ZERO,
                0usize,
                mirror::Occupancy::new(lo, hi),
            )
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
mod tests {
    use super::*;

    fn v(x: f64, y: f64, z: f64) -> DVec3 {
        DVec3::new(x, y, z)
    }

    /// Evidence of `base` areas for a model that rests with any axis up.
    fn rests(base: [f64; 3]) -> Evidence {
        Evidence {
            base,
            rest: [0.5; 3],
            ground: [[0.0; 2]; 3],
            mirror: [0.0; 3],
        }
    }

    #[test]
    fn a_model_thin_along_one_up_axis_against_both_others_lies_flat() {
        // A printer bed 200 x 200 x 5 (Z-up), a terrain 100 x 3 x 80 (Y-up): flat, whatever
        // the format says.
        let d = decide_from(
            v(0., 0., -5.),
            v(200., 200., 0.),
            || rests([0.; 3]),
            Convention::YUp,
        );
        assert_eq!(d.axis, UpAxis::Z, "{}", d.reason);
        let d = decide_from(
            v(-50., -9., -40.),
            v(50., -6., 40.),
            || rests([0.; 3]),
            Convention::ZUp,
        );
        assert_eq!(d.axis, UpAxis::Y, "{}", d.reason);
        // A standing figure thin along Z (0.5 wide, 2 tall, 0.3 deep): thin against its width
        // only, so not flat; an OBJ is Y-up.
        let d = decide_from(
            v(-0.25, -1., -0.15),
            v(0.25, 1., 0.15),
            || rests([0.; 3]),
            Convention::YUp,
        );
        assert_eq!(d.axis, UpAxis::Y, "{}", d.reason);
        assert!(d.reason.contains("convention"), "{}", d.reason);
    }

    /// Cube parts, each `(scale, centre)` of the bundled cube (side 2), built Y-up and
    /// turned so that +Y goes to +Z where `up` is Z, then moved by `shift`.
    fn parts(
        up: UpAxis,
        shift: DVec3,
        boxes: &[(DVec3, DVec3)],
    ) -> (crate::scene::mesh::Mesh, Vec<glam::DMat4>) {
        use glam::DMat4;
        let turn = match up {
            UpAxis::Y => DMat4::IDENTITY,
            UpAxis::Z => DMat4::from_rotation_x(std::f64::consts::FRAC_PI_2),
        };
        let models = boxes
            .iter()
            .map(|&(scale, centre)| {
                DMat4::from_translation(shift)
                    * turn
                    * DMat4::from_translation(centre)
                    * DMat4::from_scale(scale)
            })
            .collect();
        (crate::scene::mesh::cube(), models)
    }

    /// A pedestal: a 2 x 2 slab 0.1 thick, a 0.2 x 0.2 column 2 tall on it.
    const PEDESTAL: [(DVec3, DVec3); 2] = [
        (DVec3::new(1., 0.05, 1.), DVec3::new(0., 0.05, 0.)),
        (DVec3::new(0.1, 1., 0.1), DVec3::new(0., 1.1, 0.)),
    ];

    /// A three-legged table 2 tall: a 2 x 2 top 0.04 thick on three 0.1 x 0.1 legs, so
    /// that neither its feet nor its top's edge is a base (under 5% of the cross-section).
    const TABLE: [(DVec3, DVec3); 4] = [
        (DVec3::new(1., 0.02, 1.), DVec3::new(0., 1.98, 0.)),
        (DVec3::new(0.05, 0.98, 0.05), DVec3::new(0.8, 0.98, 0.)),
        (DVec3::new(0.05, 0.98, 0.05), DVec3::new(-0.6, 0.98, 0.7)),
        (DVec3::new(0.05, 0.98, 0.05), DVec3::new(-0.6, 0.98, -0.7)),
    ];

    fn decide_parts(
        boxes: &[(DVec3, DVec3)],
        up: UpAxis,
        shift: DVec3,
        convention: Convention,
    ) -> UpDecision {
        let (cube, models) = parts(up, shift, boxes);
        let drawn = Drawn::new(models.into_iter().map(|m| (&cube, m)));
        decide(&drawn, convention).unwrap()
    }

    /// A bottle of two boxes: a body 2 x 3 x 2 and a neck 0.6 x 1 x 0.6 on top of it.
    const BOTTLE: [(DVec3, DVec3); 2] = [
        (DVec3::new(1., 1.5, 1.), DVec3::ZERO),
        (DVec3::new(0.3, 0.5, 0.3), DVec3::new(0., 2., 0.)),
    ];

    #[test]
    fn a_model_alike_at_both_ends_of_one_axis_only_has_the_other_up() {
        // A Z-up bottle in an OBJ (Y-up by convention): its ends along Y are alike, along Z
        // its foot and neck differ. No base decides (its foot is no larger a share of its
        // cross-section than its side), and it rests either way.
        let shift = v(0.3, 0.7, 0.9);
        let d = decide_parts(&BOTTLE, UpAxis::Z, shift, Convention::YUp);
        assert_eq!(d.axis, UpAxis::Z, "{}", d.reason);
        assert!(d.reason.contains("along Y are alike"), "{}", d.reason);
        // A Y-up one in an STL (Z-up by convention): Y.
        let d = decide_parts(&BOTTLE, UpAxis::Y, shift, Convention::ZUp);
        assert_eq!(d.axis, UpAxis::Y, "{}", d.reason);
        assert!(d.reason.contains("along Z are alike"), "{}", d.reason);
        // Counter-example: a box is alike at both ends of both axes; the convention stands.
        let brick = [(DVec3::new(1., 1.5, 1.), DVec3::ZERO)];
        for (convention, axis) in [(Convention::YUp, UpAxis::Y), (Convention::ZUp, UpAxis::Z)] {
            let d = decide_parts(&brick, UpAxis::Z, shift, convention);
            assert_eq!(d.axis, axis, "{}", d.reason);
            assert!(d.reason.contains("convention"), "{}", d.reason);
        }
    }

    #[test]
    fn a_model_that_would_tip_over_rests_the_other_way() {
        // The table standing along Y in an STL (Z-up by convention): with Z up it lies on
        // its top's edge, its centre of mass beside it, and would tip over; with Y up it
        // stands on its three feet.
        let d = decide_parts(&TABLE, UpAxis::Y, v(0., -1., 0.), Convention::ZUp);
        assert_eq!(d.axis, UpAxis::Y, "{}", d.reason);
        assert!(d.reason.contains("rests with Y up, not Z"), "{}", d.reason);
        assert!(d.reason.contains("convention"), "{}", d.reason);
        // Standing along Z in an OBJ (Y-up by convention): Z.
        let d = decide_parts(&TABLE, UpAxis::Z, v(0., 0.3, -1.), Convention::YUp);
        assert_eq!(d.axis, UpAxis::Z, "{}", d.reason);
        // The ground-plane rule gives way too: its top's edge at Y = 0, its feet at Z = -1.
        let d = decide_parts(&TABLE, UpAxis::Z, v(0., 1., -1.), Convention::YUp);
        assert_eq!(d.axis, UpAxis::Z, "{}", d.reason);
        assert!(d.reason.contains("ground plane"), "{}", d.reason);
    }

    #[test]
    fn a_model_that_rests_both_ways_keeps_the_rules_axis() {
        // Counter-examples: standing along the convention's axis, the convention holds; a
        // box rests on any face, so the convention decides either way.
        let d = decide_parts(&TABLE, UpAxis::Z, v(0., 0.3, -1.), Convention::ZUp);
        assert_eq!(d.axis, UpAxis::Z, "{}", d.reason);
        assert!(d.reason.starts_with("STL files"), "{}", d.reason);
        let b = [(v(1.5, 1., 0.5), DVec3::ZERO)];
        for (convention, want) in [(Convention::YUp, UpAxis::Y), (Convention::ZUp, UpAxis::Z)] {
            let d = decide_parts(&b, UpAxis::Y, DVec3::ZERO, convention);
            assert_eq!(d.axis, want, "{}", d.reason);
            assert!(d.reason.contains("by convention"), "{}", d.reason);
        }
        // A model that rests neither way (a knife edge both ways: a thin cross) keeps the
        // convention too.
        let cross = [
            (v(1., 0.01, 0.01), v(0., 0.7, 0.)),
            (v(0.01, 0.5, 0.01), v(0., 0.7, 0.)),
            (v(0.01, 0.01, 1.), v(0., 0.7, 0.)),
        ];
        let d = decide_parts(&cross, UpAxis::Y, DVec3::ZERO, Convention::ZUp);
        assert_eq!(d.axis, UpAxis::Z, "{}", d.reason);
    }

    #[test]
    fn the_centre_of_mass_is_the_surface_s_and_the_margins_measure_the_support() {
        let (cube, models) = parts(UpAxis::Y, DVec3::ZERO, &PEDESTAL);
        let drawn = Drawn::new(models.into_iter().map(|m| (&cube, m)));
        let (lo, hi) = drawn.bounds().unwrap();
        let com = base_and_centre(&drawn, lo, hi).1.unwrap();
        // The slab's 8.8 of area at y = 0.05, the column's 1.68 at y = 1.1.
        let y = (8.8 * 0.05 + 1.68 * 1.1) / 10.48;
        assert!((com - v(0., y, 0.)).length() < 1e-9, "{com}");
        let m = rest::margins(&drawn, lo, hi, com);
        // With Y up: the slab's 2 x 2 bottom, the centre 1 from each side, of width 2.
        assert!((m[1] - 0.5).abs() < 1e-9, "{m:?}");
        // With Z up: the slab's edge (0.1 high), the centre above it: outside, of the
        // width 2.1.
        let out = (y - 0.1) / 2.1;
        assert!((m[2] + out).abs() < 1e-9, "{m:?}");
    }

    #[test]
    fn the_convention_is_the_extension_s_in_any_case() {
        assert_eq!(Convention::of_path(Path::new("m.STL")), Convention::ZUp);
        assert_eq!(Convention::of_path(Path::new("a/m.stl")), Convention::ZUp);
        assert_eq!(Convention::of_path(Path::new("m.obj")), Convention::YUp);
        assert_eq!(Convention::of_path(Path::new("m.ply")), Convention::YUp);
        assert_eq!(Convention::of_path(Path::new("stl")), Convention::YUp);
        assert_eq!(
            Convention::of_path(Path::new("m.GLB")),
            Convention::Specified
        );
        assert_eq!(
            Convention::of_path(Path::new("m.gltf")),
            Convention::Specified
        );
    }

    #[test]
    fn a_gltf_file_is_y_up_whatever_its_shape() {
        // Flat along Z and resting on Z = 0: the rules would say +Z; the specification says +Y.
        let d = decide_from(
            v(-1., -1., 0.),
            v(1., 1., 0.1),
            || panic!("the evidence is not measured for glTF"),
            Convention::Specified,
        );
        assert_eq!(d.axis, UpAxis::Y, "{}", d.reason);
        assert!(d.reason.contains("glTF"), "{}", d.reason);
    }

    #[test]
    fn a_model_resting_on_a_ground_plane_has_it_below() {
        let d = decide_from(
            v(-1., 0., -1.),
            v(1., 3., 1.),
            || rests([0.; 3]),
            Convention::ZUp,
        );
        assert_eq!(d.axis, UpAxis::Y, "{}", d.reason);
        let d = decide_from(
            v(-1., -1., 0.),
            v(1., 1., 3.),
            || rests([0.; 3]),
            Convention::YUp,
        );
        assert_eq!(d.axis, UpAxis::Z, "{}", d.reason);
        // Both at 0 (a part in the positive octant): no evidence; the convention decides.
        let d = decide_from(
            v(0., 0., 0.),
            v(1., 1., 1.),
            || rests([0.; 3]),
            Convention::ZUp,
        );
        assert_eq!(d.axis, UpAxis::Z, "{}", d.reason);
    }

    /// Evidence of a point cloud of ground slab shares `ground` that rests with any axis up.
    fn cloud(ground: [[f64; 2]; 3]) -> Evidence {
        Evidence {
            base: [0.0; 3],
            rest: [0.5; 3],
            ground,
            mirror: [0.0; 3],
        }
    }

    #[test]
    fn a_point_cloud_stands_on_its_ground_against_the_convention() {
        // A Z-up building scan in a PLY (Y-up by convention), 90 x 112 x 24: 36% of its
        // points in the lowest tenth along Z (the ground), none at the top; an even spread
        // (10% at each end) along X and Y.
        let (lo, hi) = (v(-45., -56., -12.), v(45., 56., 12.));
        let even = [0.1, 0.1];
        let d = decide_from(lo, hi, || cloud([even, even, [0.36, 0.0]]), Convention::YUp);
        assert_eq!(d.axis, UpAxis::Z, "{}", d.reason);
        assert!(d.reason.contains("its ground"), "{}", d.reason);
        // Counter-examples: a scan of a ball (its two ends alike), a partial scan of a
        // standing hippo (densest at its highest Z, the side the scanner saw), and a slab
        // at the low end along two axes at once (a corner: which is the ground?) decide
        // nothing: the convention holds.
        for ground in [
            [even, [0.12, 0.12], [0.06, 0.07]],
            [[0.06, 0.06], [0.04, 0.05], [0.02, 0.21]],
            [[0.3, 0.0], even, [0.3, 0.0]],
        ] {
            let d = decide_from(lo, hi, || cloud(ground), Convention::YUp);
            assert_eq!(d.axis, UpAxis::Y, "{ground:?}: {}", d.reason);
            assert!(d.reason.contains("convention"), "{}", d.reason);
        }
        // The ground does not give way to the resting rule: a scan's lowest points are a
        // few in one corner of its rough ground, its centre of mass outside their hull.
        let d = decide_from(
            lo,
            hi,
            || Evidence {
                rest: [0.5, 0.05, -0.28],
                ..cloud([even, even, [0.36, 0.0]])
            },
            Convention::YUp,
        );
        assert_eq!(d.axis, UpAxis::Z, "{}", d.reason);
        // A mesh has no ground evidence ([0, 0]): the rule never speaks for it.
        let d = decide_from(lo, hi, || rests([0.; 3]), Convention::YUp);
        assert!(d.reason.contains("convention"), "{}", d.reason);
    }

    #[test]
    fn a_point_cloud_s_ground_is_measured_from_its_points() {
        use glam::{DMat4, Vec3};
        // A scan: a ground of 900 points at z = 0 over 60 x 60 and a 20 x 20 x 20 block of
        // 600 points above it (its roof and walls, evenly spread over z in 0..20): the
        // ground along Z; the same cloud as drawn, moved up by 7 (so no ground plane at 0),
        // decides Z against the PLY convention.
        let mut p = Vec::new();
        for k in 0..900 {
            p.push(Vec3::new(
                (k % 30) as f32 * 2. - 30.,
                (k / 30) as f32 * 2. - 30.,
                7.,
            ));
        }
        for k in 0..600 {
            let (a, b) = ((k % 20) as f32 - 10., (k / 20) as f32 * 20. / 30.);
            p.push(Vec3::new(a, if k % 2 == 0 { -10. } else { 10. }, 7. + b));
        }
        let mesh = crate::scene::mesh::Mesh::points(p, None, None, None);
        let drawn = Drawn::new([(&mesh, DMat4::IDENTITY)]);
        let d = decide(&drawn, Convention::YUp).unwrap();
        assert_eq!(d.axis, UpAxis::Z, "{}", d.reason);
        assert!(d.reason.contains("its ground"), "{}", d.reason);
    }

    #[test]
    fn a_model_standing_on_a_base_has_it_below_against_the_convention() {
        // A teapot-like STL, Y-up: a round foot covering 30% of its X-Z cross-section, no flat
        // face at its lowest Z.
        let (lo, hi) = (v(-3., -1., -2.), v(3., 2., 2.));
        let d = decide_from(lo, hi, || rests([0., 0.3 * 24., 0.]), Convention::ZUp);
        assert_eq!(d.axis, UpAxis::Y, "{}", d.reason);
        // A base too small, or as large along the other axis (a box), decides nothing.
        let d = decide_from(lo, hi, || rests([0., 0.01 * 24., 0.]), Convention::ZUp);
        assert_eq!(d.axis, UpAxis::Z, "{}", d.reason);
        let d = decide_from(
            lo,
            hi,
            || rests([0., 0.3 * 24., 0.25 * 18.]),
            Convention::ZUp,
        );
        assert_eq!(d.axis, UpAxis::Z, "{}", d.reason);
    }

    #[test]
    fn the_base_is_measured_from_the_triangles_in_the_lowest_plane() {
        use glam::DMat4;
        // The bundled cube moved up along Z: each of its lowest faces (two triangles each) lies
        // in the lowest plane across its axis, and nothing else does.
        let mesh = crate::scene::mesh::cube();
        let drawn = Drawn::new([(&mesh, DMat4::from_translation(DVec3::new(0.0, 0.0, 2.5)))]);
        let (lo, hi) = drawn.bounds().unwrap();
        let (base, _, _) = base_and_centre(&drawn, lo, hi);
        let face = f64::from((mesh.bounds().1 - mesh.bounds().0).x).powi(2);
        for (i, a) in base.iter().enumerate() {
            assert!(
                (a - face).abs() < 1e-9 * face,
                "axis {i}: {a} against {face}"
            );
        }
    }
}
