//! The transform hazards: extreme and singular scales, mirrors, depth ranges and scene
//! scales.

use super::*;

/// Anisotropic, mirroring and singular model scales.
pub(super) fn scales_and_mirrors() -> Vec<Case> {
    vec![
        Case {
            name: "scale-1e-3-1-1e3",
            hazard: "non-uniform scale [1e3, 1, 1e-3]: a flattened sphere, normal matrix \
                     diag(1e-3, 1, 1e3)",
            defined: "normals by the inverse-transpose, renormalized",
            tutorial_note: "same",
            scene: || {
                toml_scene(
                    "eye = [0.0, 0.0, 3.0]",
                    "position = [2.0, 2.0, 2.0]",
                    &format!(
                        "primitive = \"sphere\"\nsegments = 32\nrings = 16\nscale = [1000.0, 1.0, 0.001]\n{MATERIAL}shininess = 32.0\n"
                    ),
                )
            },
            kind: render(Tutorial::Agrees),
        },
        Case {
            name: "scale-1e-3-1e3-1",
            hazard: "non-uniform scale [1e-3, 1e3, 1] seen from the side: a needle 2000 high",
            defined: "normals by the inverse-transpose, renormalized",
            tutorial_note: "same",
            scene: || {
                toml_scene(
                    "eye = [3.0, 0.0, 0.0]\nfar = 10000.0",
                    "position = [2.0, 2.0, 2.0]",
                    &format!(
                        "primitive = \"sphere\"\nsegments = 32\nrings = 16\nscale = [0.001, 1000.0, 1.0]\n{MATERIAL}shininess = 32.0\n"
                    ),
                )
            },
            kind: render(Tutorial::Agrees),
        },
        Case {
            name: "mirror",
            hazard: "a mirroring model matrix (scale [-1, 1, 1], negative determinant) on a \
                     sphere, which is symmetric under the mirror",
            defined: "normals by the inverse-transpose stay outward: the image equals that of \
                      the same sphere mirrored on the CPU (identity model matrix)",
            tutorial_note: "same",
            scene: || mirror_scene(true),
            kind: Kind::Render {
                bound: ACCURACY,
                wide: None,
                property: None,
                twin: Some((|| mirror_scene(false), ACCURACY)),
                tutorial: Tutorial::Agrees,
            },
        },
        Case {
            name: "singular-scale",
            hazard: "scale [1, 1, 0]: a dome flattened into the plane z = 0; the normal \
                     matrix's inverse does not exist",
            defined: "the adjugate (cofactor) matrix is used: normals collapse onto +Z, so the \
                      image equals a flat square's with normals +Z",
            tutorial_note: "same (the normal matrix is computed on the CPU)",
            scene: || {
                let scene = sphere_scene_with(dome())?;
                with_model(scene, DMat4::from_scale(DVec3::new(1.0, 1.0, 0.0)))
            },
            kind: Kind::Render {
                bound: ACCURACY,
                wide: None,
                property: None,
                twin: Some((|| sphere_scene_with(grid(12, Vec3::Z)), ACCURACY)),
                tutorial: Tutorial::Agrees,
            },
        },
    ]
}

/// Near and far planes 1e3 to 1e7 apart.
pub(super) fn depth_ranges() -> Vec<Case> {
    vec![
        Case {
            name: "near-far-1e3",
            hazard: "near 0.01, far 10 (ratio 1e3): a sphere in front of a wall",
            defined: "depth resolves the two surfaces (24-bit depth, GL_LESS)",
            tutorial_note: "same",
            scene: || depth_scene(0.01, 10.0),
            kind: render(Tutorial::Agrees),
        },
        Case {
            name: "near-far-1e5",
            hazard: "near 1e-4, far 10 (ratio 1e5)",
            defined: "depth resolves the two surfaces",
            tutorial_note: "same",
            scene: || depth_scene(1e-4, 10.0),
            kind: render(Tutorial::Agrees),
        },
        Case {
            name: "near-far-1e7",
            hazard: "near 1e-4, far 1e3 (ratio 1e7)",
            defined: "depth resolves the two surfaces (0.5 apart at distance 3)",
            tutorial_note: "same",
            scene: || depth_scene(1e-4, 1e3),
            kind: render(Tutorial::Agrees),
        },
        Case {
            name: "near-far-1e7-far",
            hazard: "near 0.1, far 1e6 (ratio 1e7)",
            defined: "depth resolves the two surfaces",
            tutorial_note: "same",
            scene: || depth_scene(0.1, 1e6),
            kind: render(Tutorial::Agrees),
        },
    ]
}

/// The whole scene scaled by 1e-6 and 1e6.
pub(super) fn scene_scales() -> Vec<Case> {
    vec![
        Case {
            name: "scene-scale-1e-6",
            hazard: "the whole scene (sphere, camera, light, near, far) scaled by 1e-6: \
                     triangles of about 1e-7",
            defined: "floating point is scale-invariant here: the image equals the unit scene's",
            tutorial_note: "same",
            scene: || scaled_scene(1e-6),
            kind: Kind::Render {
                bound: ACCURACY,
                wide: None,
                property: None,
                twin: Some((|| scaled_scene(1.0), ACCURACY)),
                tutorial: Tutorial::Agrees,
            },
        },
        Case {
            name: "scene-scale-1e6",
            hazard: "the whole scene scaled by 1e6: triangles of about 1e5",
            defined: "the image equals the unit scene's",
            tutorial_note: "same",
            scene: || scaled_scene(1e6),
            kind: Kind::Render {
                bound: ACCURACY,
                wide: None,
                property: None,
                twin: Some((|| scaled_scene(1.0), ACCURACY)),
                tutorial: Tutorial::Agrees,
            },
        },
    ]
}

/// A shallow dome (z = 0.3 (1 - r^2)) with exact normals (all with z > 0).
fn dome() -> Mesh {
    height_field(12, |x, y| {
        let h = 0.3;
        (
            h * (1.0 - x * x - y * y),
            DVec3::new(2.0 * h * x, 2.0 * h * y, 1.0).normalize(),
        )
    })
}

/// A sphere mirrored in x, by the model matrix (scale `[-1, 1, 1]`) or, for the twin, on the
/// CPU: positions and normals negated in x, each triangle `(a, b, c)` written `(b, a, c)` so
/// that it winds counter-clockwise again and keeps its last (provoking) vertex.
fn mirror_scene(by_model: bool) -> Result<LoadedScene> {
    let scene = toml_scene(
        "eye = [0.3, 0.5, 3.0]",
        "position = [1.0, 2.0, 2.0]",
        &format!("primitive = \"sphere\"\nsegments = 32\nrings = 16\n{MATERIAL}shininess = 32.0\n"),
    )?;
    if by_model {
        return with_model(scene, DMat4::from_scale(DVec3::new(-1.0, 1.0, 1.0)));
    }
    let mut mesh = crate::scene::mesh::sphere(32, 16)?;
    let flip = |v: &mut Vec3| v.x = -v.x;
    mesh.positions.iter_mut().for_each(flip);
    mesh.normals.iter_mut().for_each(flip);
    for t in mesh.indices.chunks_exact_mut(3) {
        t.swap(0, 1);
    }
    with_mesh(scene, mesh)
}

/// A sphere 0.5 in front of a wall (a scaled cube) with the given near and far planes.
fn depth_scene(near: f32, far: f32) -> Result<LoadedScene> {
    let mut scene = toml_scene(
        &format!("eye = [0.0, 0.0, 3.0]\nnear = {near:?}\nfar = {far:?}"),
        "position = [1.0, 2.0, 3.0]",
        &format!(
            "primitive = \"sphere\"\nsegments = 32\nrings = 16\nscale = [0.8, 0.8, 0.8]\n{MATERIAL}shininess = 32.0\n"
        ),
    )?;
    let wall = crate::scene::load::LoadedObject {
        label: "wall".into(),
        // No scene object of its own: judged by its mesh.
        source: scene.scene.objects.len(),
        mesh: Arc::new(crate::scene::mesh::cube()),
        material: scene.objects[0].material.clone(),
        texture: None,
        alpha_cutoff: None,
        model: DMat4::from_translation(DVec3::new(0.0, 0.0, -1.3))
            * DMat4::from_scale(DVec3::new(3.0, 3.0, 0.1)),
    };
    scene.objects.push(wall);
    Ok(scene)
}

/// The sphere scene with every length (model, camera, light, near, far) scaled by `s`.
fn scaled_scene(s: f32) -> Result<LoadedScene> {
    toml_scene(
        &format!(
            "eye = [{:?}, {:?}, {:?}]\nnear = {:?}\nfar = {:?}",
            0.2 * s,
            0.3 * s,
            3.0 * s,
            0.1 * s,
            100.0 * s
        ),
        &format!("position = [{:?}, {:?}, {:?}]", 2.0 * s, 2.0 * s, 2.0 * s),
        &format!(
            "primitive = \"sphere\"\nsegments = 32\nrings = 16\nscale = [{s:?}, {s:?}, {s:?}]\n{MATERIAL}shininess = 32.0\n"
        ),
    )
}
