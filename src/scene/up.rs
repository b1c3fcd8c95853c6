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
//! 4. **The format's convention.** STL files come from CAD programs and slicers, which are
//!    Z-up; OBJ and PLY files (and the project's own primitives) are mostly Y-up.
//!
//! glTF is the exception: its specification says +Y is up, and exporters convert to it, so
//! a `.gltf` or `.glb` file is +Y up without looking at the geometry ([`Convention::Specified`]).
//!
//! The decision and its reason are printed by `info` and `render --verbose`; `--up` (or
//! `[camera] up = [x, y, z]`) overrides it.

use std::path::Path;

use glam::DVec3;

use crate::scene::drawn::Drawn;

/// A model thinner than this share of both other extents along Y or Z lies flat.
pub(crate) const FLAT: f64 = 0.25;

/// The share of its cross-section a model's base must cover to stand on it.
const BASE: f64 = 0.05;

/// How many times larger than the other axis's base a base must be to decide.
const BASE_RATIO: f64 = 3.0;

/// How close to the lowest plane (a share of the model's largest extent) a triangle's
/// corners must be to lie in it, and a lowest coordinate to be 0.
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

/// The up axis of what `drawn` holds (see the module's docs); `None` when nothing is drawn.
pub(crate) fn decide(drawn: &Drawn, convention: Convention) -> Option<UpDecision> {
    let (lo, hi) = drawn.bounds()?;
    Some(decide_from(
        lo,
        hi,
        || base_areas(drawn, lo, hi),
        convention,
    ))
}

/// The rules over the bounds `lo..hi` and the base areas along each axis (the area of the
/// triangles lying in the lowest plane across it; measured only when the first two rules
/// do not decide).
pub(crate) fn decide_from(
    lo: DVec3,
    hi: DVec3,
    base: impl FnOnce() -> [f64; 3],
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
    // 3. Standing on a base.
    let base = base();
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
    // 4. The format's convention.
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

/// For each axis, the area of the drawn triangles whose three corners lie in the lowest
/// plane across it (within [`PLANE_TOLERANCE`] of the largest extent).
fn base_areas(drawn: &Drawn, lo: DVec3, hi: DVec3) -> [f64; 3] {
    let tolerance = PLANE_TOLERANCE * (hi - lo).max_element();
    let limit = lo + DVec3::splat(tolerance);
    drawn.fold_triangles_along(
        [DVec3::X, DVec3::Y, DVec3::Z],
        || [0.0; 3],
        |acc, corner, world| {
            let first = corner(0);
            if (0..3).all(|i| first[i] > limit[i]) {
                return;
            }
            let corners = [first, corner(1), corner(2)];
            let mut area = None;
            for i in 0..3 {
                if corners.iter().all(|c| c[i] <= limit[i]) {
                    let twice = *area.get_or_insert_with(|| {
                        let [a, b, c] = world();
                        (b - a).cross(c - a).length()
                    });
                    acc[i] += 0.5 * twice;
                }
            }
        },
        |x, y| [x[0] + y[0], x[1] + y[1], x[2] + y[2]],
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn v(x: f64, y: f64, z: f64) -> DVec3 {
        DVec3::new(x, y, z)
    }

    #[test]
    fn a_model_thin_along_one_up_axis_against_both_others_lies_flat() {
        // A printer bed 200 x 200 x 5 (Z-up), a terrain 100 x 3 x 80 (Y-up): flat, whatever
        // the format says.
        let d = decide_from(
            v(0., 0., -5.),
            v(200., 200., 0.),
            || [0.; 3],
            Convention::YUp,
        );
        assert_eq!(d.axis, UpAxis::Z, "{}", d.reason);
        let d = decide_from(
            v(-50., -9., -40.),
            v(50., -6., 40.),
            || [0.; 3],
            Convention::ZUp,
        );
        assert_eq!(d.axis, UpAxis::Y, "{}", d.reason);
        // A standing figure thin along Z (0.5 wide, 2 tall, 0.3 deep): thin against its width
        // only, so not flat; an OBJ is Y-up.
        let d = decide_from(
            v(-0.25, -1., -0.15),
            v(0.25, 1., 0.15),
            || [0.; 3],
            Convention::YUp,
        );
        assert_eq!(d.axis, UpAxis::Y, "{}", d.reason);
        assert!(d.reason.contains("convention"), "{}", d.reason);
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
            || [0.; 3],
            Convention::Specified,
        );
        assert_eq!(d.axis, UpAxis::Y, "{}", d.reason);
        assert!(d.reason.contains("glTF"), "{}", d.reason);
    }

    #[test]
    fn a_model_resting_on_a_ground_plane_has_it_below() {
        let d = decide_from(v(-1., 0., -1.), v(1., 3., 1.), || [0.; 3], Convention::ZUp);
        assert_eq!(d.axis, UpAxis::Y, "{}", d.reason);
        let d = decide_from(v(-1., -1., 0.), v(1., 1., 3.), || [0.; 3], Convention::YUp);
        assert_eq!(d.axis, UpAxis::Z, "{}", d.reason);
        // Both at 0 (a part in the positive octant): no evidence; the convention decides.
        let d = decide_from(v(0., 0., 0.), v(1., 1., 1.), || [0.; 3], Convention::ZUp);
        assert_eq!(d.axis, UpAxis::Z, "{}", d.reason);
    }

    #[test]
    fn a_model_standing_on_a_base_has_it_below_against_the_convention() {
        // A teapot-like STL, Y-up: a round foot covering 30% of its X-Z cross-section, no flat
        // face at its lowest Z.
        let (lo, hi) = (v(-3., -1., -2.), v(3., 2., 2.));
        let d = decide_from(lo, hi, || [0., 0.3 * 24., 0.], Convention::ZUp);
        assert_eq!(d.axis, UpAxis::Y, "{}", d.reason);
        // A base too small, or as large along the other axis (a box), decides nothing.
        let d = decide_from(lo, hi, || [0., 0.01 * 24., 0.], Convention::ZUp);
        assert_eq!(d.axis, UpAxis::Z, "{}", d.reason);
        let d = decide_from(lo, hi, || [0., 0.3 * 24., 0.25 * 18.], Convention::ZUp);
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
        let base = base_areas(&drawn, lo, hi);
        let face = f64::from((mesh.bounds().1 - mesh.bounds().0).x).powi(2);
        for (i, a) in base.iter().enumerate() {
            assert!(
                (a - face).abs() < 1e-9 * face,
                "axis {i}: {a} against {face}"
            );
        }
    }
}
