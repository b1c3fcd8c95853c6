//! The up-axis rules' tests: each rule, its counter-examples and its measures.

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
