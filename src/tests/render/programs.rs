//! Every shader variant compiles and links, with the uniforms its options need.

use std::collections::HashSet;

use crate::pipeline::Variant;
use crate::scene::lighting::{FlatMethod, ReflectionModel, ShaderSet, ShadingModel};

use super::common::renderer;

/// Every shader variant (both sets, flat by both methods, Gouraud, Phong, both reflection
/// models, and each set's own options) compiles and links; a failure shows the driver's
/// log through `ShaderError`. The active uniforms are those the variant's options need.
#[test]
fn test_every_shader_variant_compiles_and_links() {
    let mut r = renderer();
    let info = r.info();
    println!(
        "context: {} / {} / GL {} / GLSL {}",
        info.vendor, info.renderer, info.version, info.glsl_version
    );
    let all = Variant::all();
    let mut failures = Vec::new();
    for v in &all {
        match r.program(*v) {
            // The fixed-function set's uniforms are checked in src/tests/legacy/.
            Ok(_) if v.set() == ShaderSet::FixedFunction => {}
            Ok(p) => {
                let mut missing = Vec::new();
                let mut want = vec![
                    "u_modelMat",
                    "u_viewMat",
                    "u_projMat",
                    "u_normalMat",
                    "u_cameraPosition",
                    "u_lightPosition",
                    "u_lightAmbientIntensity",
                    "u_lightDiffuseIntensity",
                    "u_lightSpecularIntensity",
                    "u_matAmbientReflectance",
                    "u_matDiffuseReflectance",
                    "u_matSpecularReflectance",
                    "u_matShininess",
                ];
                // The tutorial's fragment shader always samples; the corrected one only
                // with USE_TEXTURE.
                let samples = v.set() == ShaderSet::Tutorial || v.textured();
                if samples {
                    want.push("u_diffuseTexture");
                }
                // The corrected set's emission (C10), added to every fragment.
                let corrected = v.set() == ShaderSet::Corrected;
                if corrected {
                    want.push("u_matEmission");
                }
                // LIGHT_FALLOFF (C9): the spot and attenuation parameters.
                let falloff = [
                    "u_lightAttenuation",
                    "u_lightSpotDirection",
                    "u_lightSpotExponent",
                    "u_lightSpotCutoff",
                    "u_lightSpotCosCutoff",
                ];
                if v.falloff() {
                    want.extend(falloff);
                } else if falloff.iter().any(|u| p.has_uniform(u)) {
                    missing.push("(falloff uniforms should be inactive)");
                }
                // UNLIT (C7): the matrices that place the point, the diffuse reflectance
                // (the vertex colour replaces it) and the texture; nothing of the lights.
                if v.unlit() {
                    want = vec!["u_modelMat", "u_viewMat", "u_projMat", "u_matEmission"];
                    if !v.colored() {
                        want.push("u_matDiffuseReflectance");
                    }
                    if samples {
                        want.push("u_diffuseTexture");
                    }
                    for u in want {
                        if !p.has_uniform(u) {
                            missing.push(u);
                        }
                    }
                    let lit = ["u_normalMat", "u_cameraPosition", "u_lightPosition"];
                    if lit.iter().any(|u| p.has_uniform(u)) {
                        missing.push("(lighting uniforms should be inactive)");
                    }
                    if !missing.is_empty() {
                        failures.push(format!(
                            "{}: uniforms not as expected: {missing:?}; active: {:?}",
                            v.name(),
                            p.uniform_names()
                        ));
                    }
                    continue;
                }
                // ALPHA_TEST: the cutoff.
                if v.cutout() {
                    want.push("u_alphaCutoff");
                } else if p.has_uniform("u_alphaCutoff") {
                    missing.push("(u_alphaCutoff should be inactive)");
                }
                // ALPHA_TEST implies TWO_SIDED (the back shows through the holes).
                if v.cutout() && !v.two_sided() {
                    missing.push("(a cut-out variant should be two-sided)");
                }
                // NO_SPECULAR: no specular term, so neither its inputs nor the view vector
                // (which TWO_SIDED still needs, to turn the normal toward the viewer).
                let unspecular: &[&str] = if v.two_sided() {
                    &[
                        "u_lightSpecularIntensity",
                        "u_matSpecularReflectance",
                        "u_matShininess",
                    ]
                } else {
                    &[
                        "u_cameraPosition",
                        "u_lightSpecularIntensity",
                        "u_matSpecularReflectance",
                        "u_matShininess",
                    ]
                };
                if !v.specular() {
                    want.retain(|u| !unspecular.contains(u));
                    missing.extend(
                        unspecular
                            .iter()
                            .filter(|u| p.has_uniform(u))
                            .map(|_| "(specular uniforms should be inactive)"),
                    );
                }
                // NO_DIFFUSE (with NO_SPECULAR): the ambient term alone, so neither the
                // diffuse inputs nor the light's position and the normal matrix.
                let undiffuse = [
                    "u_lightDiffuseIntensity",
                    "u_matDiffuseReflectance",
                    "u_lightPosition",
                    "u_normalMat",
                ];
                if !v.diffuse() {
                    want.retain(|u| !undiffuse.contains(u));
                    missing.extend(
                        undiffuse
                            .iter()
                            .filter(|u| p.has_uniform(u))
                            .map(|_| "(diffuse uniforms should be inactive)"),
                    );
                }
                // USE_VERTEX_COLOR: the colours replace the material's ambient and diffuse
                // reflectance.
                let uncolored = ["u_matAmbientReflectance", "u_matDiffuseReflectance"];
                if v.colored() {
                    want.retain(|u| !uncolored.contains(u));
                    missing.extend(
                        uncolored
                            .iter()
                            .filter(|u| p.has_uniform(u))
                            .map(|_| "(material ambient/diffuse uniforms should be inactive)"),
                    );
                }
                for u in want {
                    if !p.has_uniform(u) {
                        missing.push(u);
                    }
                }
                if !samples && p.has_uniform("u_diffuseTexture") {
                    missing.push("(u_diffuseTexture should be inactive)");
                }
                if !missing.is_empty() {
                    failures.push(format!(
                        "{}: uniforms not as expected: {missing:?}; active: {:?}",
                        v.name(),
                        p.uniform_names()
                    ));
                }
            }
            Err(e) => failures.push(format!("{}: {e}", v.name())),
        }
    }
    assert!(
        failures.is_empty(),
        "{} of {} variants failed:\n{}",
        failures.len(),
        all.len(),
        failures.join("\n\n")
    );

    // The list covers what it claims: 2 sets x (flat duplicate, flat geometry, Gouraud,
    // Phong) x 2 reflection models, times the tutorial's point/directional x 4 terms (all,
    // all without the specular guard, ambient-diffuse, ambient) x without/with vertex
    // colours (16) and the corrected set's light counts {1, 8} x untextured and textured,
    // each one- and two-sided, and cut out x point/directional x with/without specular (40)
    // and its coloured (general) variant, one-sided, two-sided and cut out, and its unlit
    // twins for point clouds without normals, without and with colours, and with
    // LIGHT_FALLOFF the 1 and 8 lights x five surfaces and the 3 coloured (58):
    // 128 + 464; then the fixed-function
    // set's 3 shading models x {1, 8} lights x untextured/textured x without/with vertex
    // colours, each with OpenGL's default state and with every feature on (48), and the 24
    // textured ones cut out: 72.
    let names: HashSet<String> = all.iter().map(Variant::name).collect();
    assert_eq!(names.len(), all.len(), "variant names are not unique");
    assert_eq!(all.len(), 592 + 72, "{names:?}");
    for set in [ShaderSet::Tutorial, ShaderSet::Corrected] {
        for (shading, method) in [
            (ShadingModel::Flat, FlatMethod::Duplicate),
            (ShadingModel::Flat, FlatMethod::Geometry),
            (ShadingModel::Gouraud, FlatMethod::Duplicate),
            (ShadingModel::Phong, FlatMethod::Duplicate),
        ] {
            for reflection in [ReflectionModel::Phong, ReflectionModel::BlinnPhong] {
                let n = all
                    .iter()
                    .filter(|v| {
                        v.set() == set
                            && v.shading() == shading
                            && v.reflection() == reflection
                            && (shading != ShadingModel::Flat || v.flat_method() == Some(method))
                    })
                    .count();
                let want = if set == ShaderSet::Tutorial { 16 } else { 58 };
                assert_eq!(n, want, "{set:?} {shading:?} {method:?} {reflection:?}");
            }
        }
    }
    assert!(all.iter().any(|v| v.uses_geometry_shader()));
}
