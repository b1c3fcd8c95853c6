//! The triangle hazards: zero-area and sliver triangles, tiny and huge ones.

use super::*;

/// Triangles of zero area and slivers.
pub(super) fn degenerate_triangles() -> Vec<Case> {
    vec![
        Case {
            name: "zero-area-triangles",
            hazard: "degenerate triangles (a repeated vertex, three collinear vertices) mixed \
                     into a mesh whose normals are computed from its faces",
            defined: "they draw nothing and do not change the smooth normals: the image equals \
                      the mesh's without them",
            tutorial_note: "same",
            scene: || sphere_scene_with(degenerate_dome(true)),
            kind: Kind::Render {
                bound: ACCURACY,
                wide: None,
                property: None,
                twin: Some((|| sphere_scene_with(degenerate_dome(false)), EXACT)),
                tutorial: Tutorial::Agrees,
            },
        },
        Case {
            name: "sliver-triangles",
            hazard: "long thin triangles: a tilted square cut into 512 slivers (1/10 pixel wide) \
                     and 64 needles whose apex is 1e-6 off their base",
            defined: "the fill rule covers each pixel once; face normals from nearly parallel \
                      edges stay finite",
            tutorial_note: "same",
            scene: || sphere_scene_with(slivers()),
            kind: render(Tutorial::Agrees),
        },
    ]
}

/// Triangles far below a pixel and far larger than the view.
pub(super) fn triangle_sizes() -> Vec<Case> {
    vec![
        Case {
            name: "tiny-triangles-1e-6",
            hazard: "4096 triangles 2e-6 across (1/20000 pixel), each around a pixel centre",
            defined: "a triangle smaller than the 1/256-pixel grid snaps to zero area and draws \
                      nothing",
            tutorial_note: "same",
            scene: || sphere_scene_with(tiny_triangles(1e-6)),
            kind: render_with(Tutorial::Agrees, nothing_drawn),
        },
        Case {
            name: "small-triangles-0.1px",
            hazard: "4096 triangles 1/10 pixel across, each around a pixel centre",
            defined: "a triangle is drawn where it covers a pixel centre (after snapping to \
                      1/256 pixel): every pixel exactly once",
            tutorial_note: "same",
            scene: || sphere_scene_with(tiny_triangles(0.05 * PIXEL)),
            kind: render_with(Tutorial::Agrees, everything_drawn),
        },
        Case {
            name: "huge-triangles-1e5",
            hazard: "a floor of two triangles 2e5 across, reaching behind the camera (clipped \
                     by the near plane), lit by a point light 1 above it",
            defined: "clipped and lit per fragment from the interpolated world position",
            tutorial_note: "same; 2 LSB on 1.8% of the pixels (its L and V are normalized \
                            per vertex and interpolated across the triangle; 0.22% with \
                            origin = world)",
            scene: || huge_floor(1e5),
            kind: Kind::Render {
                bound: ACCURACY,
                wide: None,
                property: Some(at_most_material_sum),
                twin: None,
                // Measured: 2 LSB on 1.75% of the pixels (Phong shading and reflection;
                // 0.22% with origin = world), from L and V normalized per vertex and
                // interpolated across 2e5, which llvmpipe does in f32.
                tutorial: Tutorial::Bound(Bound {
                    max_lsb: 2,
                    share_over_1: 0.03,
                    coverage_mismatches: 0,
                }),
            },
        },
        Case {
            name: "huge-triangles-1e6",
            hazard: "the same floor 2e6 across",
            defined: "clipped and lit per fragment from the interpolated world position; GL \
                      holds a wider bound (see the note on bounds)",
            tutorial_note: "same, wider bound still (L and V interpolated across the triangle)",
            scene: || huge_floor(1e6),
            kind: Kind::Render {
                bound: Bound {
                    max_lsb: 12,
                    share_over_1: 0.30,
                    coverage_mismatches: 8,
                },
                wide: Some(HUGE_TRIANGLES_WHY),
                property: Some(at_most_material_sum),
                twin: None,
                tutorial: Tutorial::Bound(Bound {
                    max_lsb: 40,
                    share_over_1: 0.60,
                    coverage_mismatches: 8,
                }),
            },
        },
    ]
}

/// Why huge-triangles-1e6 holds a wider bound than the accuracy bound.
pub(crate) const HUGE_TRIANGLES_WHY: &str = "llvmpipe clips and interpolates in f32, the \
    reference in f64. Coordinates of a triangle 2e6 across are resolved to about \
    1e6 * 2^-24 = 0.06 units, which near the camera (near = 0.1) is a large part of a pixel, \
    and the interpolated world position is off enough for per-fragment lighting to differ \
    by up to 6 LSB (Phong shading; flat and Gouraud agree). Measured on llvmpipe (Mesa \
    22.3.6): with the default camera-relative coordinates, coverage agrees exactly; with \
    origin = world, 27 pixels at the image's right edge are left uncovered by GL (the \
    reference covers them) and lighting differs by up to 9 LSB. The floor at 2e5 across: no \
    difference; cut into 16 x 16 quads at 2e6: none. The bound is the measurement plus a \
    margin; meshes with triangles over about 1e6 times the near distance should be \
    tessellated";

/// The floor of huge-triangles: the plane primitive (2 triangles) scaled by `s` in x and z.
fn huge_floor(s: f32) -> Result<LoadedScene> {
    toml_scene(
        "eye = [0.0, 1.0, 3.0]\ntarget = [0.0, 0.0, 0.0]",
        "position = [0.0, 1.0, 0.0]",
        &format!(
            "primitive = \"plane\"\ntranslate = [0.0, -0.5, 0.0]\nscale = [{s:?}, 1.0, {s:?}]\n{MATERIAL}shininess = 32.0\n"
        ),
    )
}

/// Nothing exceeds the material's sum of terms (1.0 in red).
fn at_most_material_sum(frame: &Frame) -> std::result::Result<(), String> {
    for (p, &c) in frame.pixels.iter().zip(frame.covered) {
        if c && (0..3).any(|i| above(p[i], 1.0 + 1e-6)) {
            return Err(format!("a pixel is {p:?}, above the material's sum 1.0"));
        }
    }
    Ok(())
}

/// The two-sided zero-area case's dome: a height field (z = 0.3 (1 - r^2)) with smooth
/// normals computed from its faces, with or without degenerate triangles added.
fn degenerate_dome(degenerate: bool) -> Mesh {
    let mut mesh = height_field(8, |x, y| (0.3 * (1.0 - x * x - y * y), DVec3::Z));
    if degenerate {
        let n = mesh.positions.len() as u32;
        // Triangles with a repeated vertex.
        for k in 0..n.saturating_sub(2) {
            mesh.indices.extend([k, k, k + 1]);
            mesh.indices.extend([k, k + 1, k + 1]);
        }
        // Three distinct collinear vertices (new ones, used by nothing else).
        let base = mesh.positions.len() as u32;
        for k in 0..3 {
            let t = k as f32 * 0.5;
            mesh.positions.push(Vec3::new(-1.0 + t, 0.2, 0.25));
            mesh.normals.push(Vec3::Z);
            if let Some(tc) = mesh.texcoords.as_mut() {
                tc.push(Vec2::ZERO);
            }
        }
        mesh.indices.extend([base, base + 1, base + 2]);
    }
    mesh.compute_smooth_normals();
    mesh
}

/// A tilted square (rotated in object space) cut into 512 vertical slivers, plus 64 needles
/// whose apex is 1e-6 off their base line.
fn slivers() -> Mesh {
    let rot = DMat4::from_rotation_y(0.5) * DMat4::from_rotation_x(-0.4);
    let normal = rot.transform_vector3(DVec3::Z).as_vec3();
    let mut positions = Vec::new();
    let mut indices = Vec::new();
    let n = 512u32;
    for i in 0..=n {
        let x = -1.0 + 2.0 * f64::from(i) / f64::from(n);
        positions.push(rot.transform_point3(DVec3::new(x, -1.0, 0.0)).as_vec3());
        positions.push(rot.transform_point3(DVec3::new(x, 0.4, 0.0)).as_vec3());
    }
    for i in 0..n {
        let (a, b, c, d) = (2 * i, 2 * i + 2, 2 * i + 3, 2 * i + 1);
        indices.extend([a, b, c, a, c, d]);
    }
    for k in 0..64u32 {
        let x0 = -0.9 + 1.8 * f64::from(k) / 64.0;
        let base = positions.len() as u32;
        positions.push(rot.transform_point3(DVec3::new(x0, 0.5, 0.0)).as_vec3());
        positions.push(
            rot.transform_point3(DVec3::new(x0 + 0.02, 0.9, 0.0))
                .as_vec3(),
        );
        positions.push(
            rot.transform_point3(DVec3::new(x0 + 0.01, 0.7 + 1e-6, 0.0))
                .as_vec3(),
        );
        indices.extend([base, base + 2, base + 1]);
    }
    let count = positions.len();
    Mesh {
        positions,
        normals: vec![normal; count],
        texcoords: None,
        colors: None,
        indices,
        topology: crate::scene::mesh::Topology::Triangles,
    }
}

/// The size of a pixel on the plane z = 0 seen by the stress camera (eye [0, 0, 3], fovy
/// 45 degrees).
const PIXEL: f64 = 2.0 * 3.0 * 0.414_213_562_373_095_1 / SIZE as f64;

/// One triangle of size `s` around each pixel centre of the stress camera's view of the
/// plane z = 0 (pixel centre at the middle of its base's height).
fn tiny_triangles(s: f64) -> Mesh {
    // The stress camera: eye [0, 0, 3], fovy 45: the plane z = 0 spans +-3 tan(22.5 deg).
    let half = 3.0 * (22.5f64).to_radians().tan();
    let mut positions = Vec::new();
    let mut indices = Vec::new();
    for j in 0..SIZE {
        for i in 0..SIZE {
            let cx = (f64::from(i) + 0.5) / f64::from(SIZE) * 2.0 - 1.0;
            let cy = 1.0 - (f64::from(j) + 0.5) / f64::from(SIZE) * 2.0;
            let (x, y) = (cx * half, cy * half);
            let base = positions.len() as u32;
            positions.push(Vec3::new((x - s) as f32, (y - s) as f32, 0.0));
            positions.push(Vec3::new((x + s) as f32, (y - s) as f32, 0.0));
            positions.push(Vec3::new(x as f32, (y + s) as f32, 0.0));
            indices.extend([base, base + 1, base + 2]);
        }
    }
    let count = positions.len();
    Mesh {
        positions,
        normals: vec![Vec3::Z; count],
        texcoords: None,
        colors: None,
        indices,
        topology: crate::scene::mesh::Topology::Triangles,
    }
}

/// Identical images (twins that differ only in what draws nothing).
const EXACT: Bound = Bound {
    max_lsb: 0,
    share_over_1: 0.0,
    coverage_mismatches: 0,
};
