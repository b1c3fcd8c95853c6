//! The lighting hazards: the specular exponent, and the light and view directions.

use super::*;

/// The specular exponent: 0, tiny, below 1, 1, the fixed-function maximum, huge.
pub(super) fn exponents() -> Vec<Case> {
    vec![
        Case {
            name: "shininess-0",
            hazard: "specular exponent 0: pow(0, 0) where the specular dot is 0",
            defined: "0^0 = 1: full specular wherever N.L > 0 (as Mesa's fixed-function path)",
            tutorial_note: "pow(clamp(x), 0) left to the driver: reached where V.R <= 0 (Phong reflection)",
            scene: || sphere_with_shininess(0.0),
            kind: render_with(
                Tutorial::Undefined(phong_reflection),
                full_specular_where_lit,
            ),
        },
        Case {
            name: "shininess-1e-6",
            hazard: "a tiny exponent: x^1e-6 jumps from 0 to ~1 at x = 0",
            defined: "x^s for x in [0, 1]; 0 at x = 0 (s > 0)",
            tutorial_note: "same formula (pow(0, s) = 0 for s > 0)",
            scene: || sphere_with_shininess(1e-6),
            kind: render(Tutorial::Agrees),
        },
        Case {
            name: "shininess-0.5",
            hazard: "exponent below 1: infinite slope at x = 0",
            defined: "x^s for x in [0, 1]",
            tutorial_note: "same formula",
            scene: || sphere_with_shininess(0.5),
            kind: render(Tutorial::Agrees),
        },
        Case {
            name: "shininess-1",
            hazard: "exponent 1",
            defined: "x^1 = x",
            tutorial_note: "same formula",
            scene: || sphere_with_shininess(1.0),
            kind: render(Tutorial::Agrees),
        },
        Case {
            name: "shininess-128",
            hazard: "the fixed-function maximum exponent",
            defined: "x^128",
            tutorial_note: "same formula",
            scene: || sphere_with_shininess(128.0),
            kind: render(Tutorial::Agrees),
        },
        Case {
            name: "shininess-1e4",
            hazard: "a huge exponent: pow underflows to 0 except at the highlight's centre",
            defined: "x^1e4 (0 below about x = 0.99)",
            tutorial_note: "same formula",
            scene: || sphere_with_shininess(1e4),
            kind: render(Tutorial::Agrees),
        },
    ]
}

/// The light and the camera in degenerate places: behind, in the plane, opposite the view, at a vertex.
pub(super) fn light_and_view() -> Vec<Case> {
    vec![
        Case {
            name: "light-behind",
            hazard: "a point light exactly behind the surface (on its axis, N.L = -1 at the centre)",
            defined: "ambient only: diffuse clamped to 0, no specular (N.L <= 0)",
            tutorial_note: "same (clamp and the N.L > 0 test)",
            scene: || {
                mesh_scene(
                    "eye = [0.0, 0.0, 3.0]",
                    "position = [0.0, 0.0, -2.0]",
                    32.0,
                    grid(4, Vec3::Z),
                )
            },
            kind: render_with(Tutorial::Agrees, ambient_only),
        },
        Case {
            name: "n-dot-l-zero",
            hazard: "N.L exactly 0: a point light in the surface's plane",
            defined: "ambient only: diffuse 0 and no specular (the test is N.L > 0, strictly); \
                      rendered with origin = world (see the note on exact coincidences)",
            tutorial_note: "same",
            scene: || {
                in_world_frame(mesh_scene(
                    "eye = [0.0, 0.0, 3.0]",
                    "position = [3.0, 0.0, 0.0]",
                    32.0,
                    grid(4, Vec3::Z),
                ))
            },
            kind: render_with(Tutorial::Agrees, ambient_only),
        },
        Case {
            name: "l-equals-minus-v",
            hazard: "L = -V: the camera sees the back of a surface lit from the front, \
                     light direction exactly opposite to the view direction at the centre vertex",
            defined: "H = safeNormalize(0) = 0, so N.H = 0 and the Blinn-Phong specular is 0^s \
                      (0 for s > 0); Phong's R.V = -1 clamps to 0",
            tutorial_note: "normalize(L + V) of a zero vector (Blinn-Phong): undefined",
            scene: || {
                mesh_scene(
                    "eye = [0.0, 0.0, -3.0]",
                    "type = \"directional\"\ndirection = [0.0, 0.0, -1.0]",
                    32.0,
                    grid(4, Vec3::Z),
                )
            },
            kind: render_with(
                Tutorial::Undefined(blinn_phong_reflection),
                no_specular_above_diffuse,
            ),
        },
        Case {
            name: "light-at-point",
            hazard: "a point light exactly at a shaded vertex (L = 0)",
            defined: "L = safeNormalize(0) = 0: that point is lit by ambient only; rendered \
                      with origin = world (see the note on exact coincidences)",
            tutorial_note: "normalize(0) at the vertex: undefined; the reference's NaN \
                            spreads over its triangles, llvmpipe gives ambient only",
            scene: || {
                // The light is at the grid's centre vertex; the rest of the grid has
                // N.L = 0 (the light is in its plane), so the whole image is ambient only.
                in_world_frame(mesh_scene(
                    "eye = [0.0, 0.0, 3.0]",
                    "position = [0.0, 0.0, 0.0]",
                    32.0,
                    grid(4, Vec3::Z),
                ))
            },
            kind: render_with(Tutorial::Undefined(always), ambient_only),
        },
        Case {
            name: "camera-tangent",
            hazard: "the camera in the shaded points' tangent planes (N.V = 0 at the silhouette), \
                     backlit so that the rim has N.L > 0 with L nearly -V",
            defined: "the same equations; no special case (the terms are continuous there)",
            tutorial_note: "same",
            scene: || {
                toml_scene(
                    "eye = [0.0, 0.0, 3.0]",
                    "position = [0.5, 0.5, -3.0]",
                    &format!(
                        "primitive = \"sphere\"\nsegments = 32\nrings = 16\n{MATERIAL}shininess = 8.0\n"
                    ),
                )
            },
            kind: render(Tutorial::Agrees),
        },
        Case {
            name: "camera-at-vertex",
            hazard: "the camera exactly at a vertex of a bowl (V = 0 there; the near plane clips \
                     the triangles around it)",
            defined: "V = safeNormalize(0) = 0 at that vertex: no specular from it, finite everywhere",
            tutorial_note: "normalize(0) at that vertex, but every triangle through the eye \
                            is seen edge-on and draws nothing: not observable",
            scene: || {
                // The bowl's centre vertex (0, 0, 0) is the eye, looking into the bowl.
                mesh_scene(
                    "eye = [0.0, 0.0, 0.0]\ntarget = [1.0, 0.0, 0.1]\nup = [0.0, 0.0, 1.0]\nnear = 0.01",
                    "position = [0.0, 0.5, 2.0]",
                    32.0,
                    bowl(),
                )
            },
            kind: render(Tutorial::Agrees),
        },
    ]
}

/// A bowl (z = 0.3 r^2) with exact normals, its centre vertex at the origin.
fn bowl() -> Mesh {
    height_field(12, |x, y| {
        let h = 0.3;
        (
            h * (x * x + y * y),
            DVec3::new(-2.0 * h * x, -2.0 * h * y, 1.0).normalize(),
        )
    })
}
