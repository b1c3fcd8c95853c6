//! Every variant of the fixed-function set compiles, with its uniforms.

use crate::pipeline::Variant;
use crate::scene::lighting::ShaderSet;

use super::common;

#[test]
fn every_fixed_function_variant_compiles_with_its_uniforms() {
    let mut gl = common::renderer();
    let variants: Vec<Variant> = Variant::all()
        .into_iter()
        .filter(|v| v.set() == ShaderSet::FixedFunction)
        .collect();
    assert_eq!(variants.len(), 24);
    let mut failures = Vec::new();
    for v in &variants {
        assert!(!v.uses_geometry_shader() && !v.needs_face_normals());
        let p = match gl.program(*v) {
            Ok(p) => p,
            Err(e) => {
                failures.push(format!("{}: {e}", v.name()));
                continue;
            }
        };
        let mut want = vec![
            "u_modelViewMat",
            "u_mvpMat",
            "u_normalMat",
            "u_normalMode",
            "u_normalScale",
            "u_lightPosition",
            "u_lightHalfVector",
            "u_lightAmbientIntensity",
            "u_lightDiffuseIntensity",
            "u_lightSpecularIntensity",
            "u_lightAttenuation",
            "u_lightSpotDirection",
            "u_lightSpotExponent",
            "u_lightSpotCutoff",
            "u_lightSpotCosCutoff",
            "u_globalAmbient",
            "u_localViewer",
            "u_twoSided",
            "u_separateSpecular",
            "u_matEmission",
            "u_matAmbientReflectance",
            "u_matDiffuseReflectance",
            "u_matSpecularReflectance",
            "u_matShininess",
            "u_backMatEmission",
            "u_backMatAmbientReflectance",
            "u_backMatDiffuseReflectance",
            "u_backMatSpecularReflectance",
            "u_backMatShininess",
        ];
        if v.textured() {
            want.push("u_diffuseTexture");
        }
        // USE_VERTEX_COLOR: the colour is both faces' ambient and diffuse reflectance.
        let material = [
            "u_matAmbientReflectance",
            "u_matDiffuseReflectance",
            "u_backMatAmbientReflectance",
            "u_backMatDiffuseReflectance",
        ];
        let colored = v.name().ends_with("-col");
        if colored {
            want.retain(|u| !material.contains(u));
        }
        let unwanted = (!v.textured() && p.has_uniform("u_diffuseTexture"))
            || (colored && material.iter().any(|u| p.has_uniform(u)));
        let missing: Vec<&str> = want.into_iter().filter(|u| !p.has_uniform(u)).collect();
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
