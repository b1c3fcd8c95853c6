//! The normal hazards: zero, mixed, denormal, tiny, huge and non-finite normals.

use super::*;

/// Normals that are zero, tiny, huge or not finite.
pub(super) fn normals() -> Vec<Case> {
    vec![
        Case {
            name: "zero-normals",
            hazard: "every vertex normal is (0, 0, 0)",
            defined: "a zero normal lights with ambient only (flat shading uses the face normal)",
            tutorial_note: "normalize(0): undefined (the reference: NaN; llvmpipe: ambient \
                            only, its clamp drops the NaN)",
            scene: || sphere_scene_with(sphere_normals(|_, _| Vec3::ZERO)?),
            kind: render_with(
                Tutorial::Undefined(smooth_normals),
                ambient_only_unless_flat,
            ),
        },
        Case {
            name: "zero-normals-mixed",
            hazard: "zero normals on the left half of a sphere, unit normals on the right",
            defined: "ambient only at the zero normals; interpolated normals between a zero and \
                      a unit normal are renormalized (Phong), colours interpolated (Gouraud)",
            tutorial_note: "normalize(0): undefined",
            scene: || {
                sphere_scene_with(sphere_normals(
                    |p, n| if p.x < 0.0 { Vec3::ZERO } else { n },
                )?)
            },
            kind: render(Tutorial::Undefined(smooth_normals)),
        },
        Case {
            name: "denormal-normals",
            hazard: "unit normals scaled by 1e-40 (every component an f32 denormal)",
            defined: "the direction is kept: normals are normalized on the CPU in f64 before \
                      upload (mesh::unit_normal), so the sphere is lit as with unit normals on \
                      every driver (llvmpipe flushes f32 denormals to zero)",
            tutorial_note: "same (every set receives the normalized normals)",
            scene: || sphere_scene_with(sphere_normals(|_, n| n * 1e-40)?),
            kind: render(Tutorial::Agrees),
        },
        Case {
            name: "tiny-normals",
            hazard: "unit normals scaled by 1e-20 (normal floats whose squared length underflows)",
            defined: "the direction is kept (normalized on the CPU in f64), lit as with unit \
                      normals",
            tutorial_note: "same (every set receives the normalized normals)",
            scene: || sphere_scene_with(sphere_normals(|_, n| n * 1e-20)?),
            kind: render(Tutorial::Agrees),
        },
        Case {
            name: "huge-normals",
            hazard: "unit normals scaled by 1e30 (squared length overflows f32)",
            defined: "the direction is kept (normalized on the CPU in f64), lit as with unit \
                      normals",
            tutorial_note: "same (every set receives the normalized normals)",
            scene: || sphere_scene_with(sphere_normals(|_, n| n * 1e30)?),
            kind: render(Tutorial::Agrees),
        },
        Case {
            name: "non-finite-normals",
            hazard: "an OBJ with `vn nan 0 1` (and 1e308, which is inf in f32)",
            defined: "refused at load with an error naming the file and line",
            tutorial_note: "same (the loader refuses it before any shader runs)",
            scene: || {
                // 1e308 parses as an infinite f32: refused too (else the NaN's error below
                // is not returned and the case fails).
                let inf = crate::scene::mesh::load_obj_str(
                    "inf-normal.obj",
                    "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 1e308 0 1\nf 1//1 2//1 3//1\n",
                    1000,
                );
                match inf {
                    Err(e) if e.to_string().contains("is not finite") => {}
                    Err(e) => return Err(invalid(format!("1e308 refused with {e}"))),
                    Ok(_) => return Err(invalid("the OBJ with a 1e308 normal loaded")),
                }
                crate::scene::mesh::load_obj_str(
                    "nan-normal.obj",
                    "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn nan 0 1\nf 1//1 2//1 3//1\n",
                    1000,
                )?;
                Err(invalid("the OBJ with a NaN normal loaded"))
            },
            kind: Kind::Refused("line 4: normal component \"nan\" is not finite"),
        },
    ]
}
