//! Every variant of the fixed-function set compiles, with its uniforms.

use crate::pipeline::Variant;
use crate::scene::NormalMode;
use crate::scene::lighting::ShaderSet;

use super::common;

#[test]
fn every_fixed_function_variant_compiles_with_its_uniforms() {
    let mut gl = common::renderer();
    let variants: Vec<Variant> = Variant::all()
        .into_iter()
        .filter(|v| v.set() == ShaderSet::FixedFunction)
        .collect();
    // 3 shading models x 1 and 8 lights x texture x vertex colours, each with OpenGL's
    // default state and with every feature on; then the 24 textured ones cut out.
    assert_eq!(variants.len(), 72);
    let mut failures = Vec::new();
    for v in &variants {
        assert!(!v.uses_geometry_shader() && !v.needs_face_normals());
        let Variant::FixedFunction(key) = v else {
            unreachable!("filtered to the fixed-function set")
        };
        let p = match gl.program(*v) {
            Ok(p) => p,
            Err(e) => {
                failures.push(format!("{}: {e}", v.name()));
                continue;
            }
        };
        // Each uniform with whether the variant's state needs it.
        let back = [
            "u_backMatEmission",
            "u_backMatAmbientReflectance",
            "u_backMatDiffuseReflectance",
            "u_backMatSpecularReflectance",
            "u_backMatShininess",
        ];
        let spot = [
            "u_lightSpotDirection",
            "u_lightSpotExponent",
            "u_lightSpotCutoff",
            "u_lightSpotCosCutoff",
        ];
        let mut table: Vec<(&str, bool)> = [
            "u_modelViewMat",
            "u_mvpMat",
            "u_normalMat",
            "u_lightPosition",
            "u_lightAmbientIntensity",
            "u_lightDiffuseIntensity",
            "u_lightSpecularIntensity",
            "u_globalAmbient",
            "u_matEmission",
            "u_matAmbientReflectance",
            "u_matDiffuseReflectance",
            "u_matSpecularReflectance",
            "u_matShininess",
        ]
        .into_iter()
        .map(|u| (u, true))
        .chain(back.map(|u| (u, key.two_sided)))
        .chain(spot.map(|u| (u, key.spot)))
        .chain([
            ("u_lightAttenuation", key.attenuation),
            // Directional lights' half vector: an infinite viewer's only.
            ("u_lightHalfVector", !key.local_viewer),
            ("u_normalScale", key.normals == NormalMode::Rescale),
            ("u_diffuseTexture", v.textured()),
            ("u_alphaCutoff", key.cutout),
            // The light model and normal mode are defines, not uniforms.
            ("u_localViewer", false),
            ("u_twoSided", false),
            ("u_separateSpecular", false),
            ("u_normalMode", false),
        ])
        .collect();
        // USE_VERTEX_COLOR: the colour is both faces' ambient and diffuse reflectance.
        let material = [
            "u_matAmbientReflectance",
            "u_matDiffuseReflectance",
            "u_backMatAmbientReflectance",
            "u_backMatDiffuseReflectance",
        ];
        if key.colored {
            for (u, used) in &mut table {
                if material.contains(u) {
                    *used = false;
                }
            }
        }
        let missing: Vec<&str> = table
            .iter()
            .filter(|(u, used)| *used && !p.has_uniform(u))
            .map(|(u, _)| *u)
            .collect();
        let unwanted = table.iter().any(|(u, used)| !used && p.has_uniform(u));
        if !missing.is_empty() || unwanted {
            failures.push(format!(
                "{}: missing {missing:?}; active {:?}",
                v.name(),
                p.uniform_names()
            ));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
