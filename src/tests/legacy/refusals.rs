//! Bad input: what the pipeline cannot draw, or a set cannot honour, is refused naming
//! the key.

use std::path::Path;

use crate::Error;
use crate::backend::{Backend, Backends};
use crate::scene::Scene;
use crate::scene::lighting::ShaderSet;

use super::common::{self, device, legacy, load};
use super::support::{OUTPUT, POINT, SPHERE, asset, changed, out_dir};

/// `Error::Invalid`'s key and message.
fn invalid(e: Error) -> (String, String) {
    match e {
        Error::Invalid { what, message } => (what, message),
        Error::Scene { message, .. } => (String::new(), message),
        Error::Refused { key, refusal, .. } => (key, refusal.to_string()),
        other => panic!("expected a refusal naming a key, got {other:?}"),
    }
}

fn parse(toml: &str) -> Result<Scene, Error> {
    let scene = Scene::from_toml_str(toml, Path::new(common::ROOT), Path::new("<test scene>"))?;
    crate::pipeline::check_scene(&scene, scene.render.shaders)?;
    Ok(scene)
}

const CUBE: &str = "[[object]]\nprimitive = \"cube\"\n";

#[test]
fn values_the_pipeline_refuses_are_refused_naming_the_limit() {
    let ff = "[render]\nshaders = \"fixed-function\"\nshading = \"gouraud\"\n";
    let cases = [
        (
            format!("{ff}{CUBE}[object.material]\nshininess = 128.5\n"),
            "object[0].material.shininess",
            "128",
        ),
        (
            format!(
                "{ff}{CUBE}[object.material]\nshininess = 64.0\n[object.material.back]\nshininess = 200.0\n"
            ),
            "object[0].material.back.shininess",
            "128",
        ),
        (
            format!("[[light]]\nspot_exponent = 129.0\n{CUBE}"),
            "light[0].spot_exponent",
            "128",
        ),
        (
            format!("[[light]]\nspot_exponent = -1.0\n{CUBE}"),
            "light[0].spot_exponent",
            "128",
        ),
        (
            format!("[[light]]\nspot_cutoff_deg = 90.5\n{CUBE}"),
            "light[0].spot_cutoff_deg",
            "180",
        ),
        (
            format!("[[light]]\nspot_cutoff_deg = -1.0\n{CUBE}"),
            "light[0].spot_cutoff_deg",
            "0..=90",
        ),
        (
            format!("[[light]]\nspot_cutoff_deg = 179.0\n{CUBE}"),
            "light[0].spot_cutoff_deg",
            "180",
        ),
        (
            format!("[[light]]\nattenuation = [0.0, 0.0, 0.0]\n{CUBE}"),
            "light[0].attenuation",
            "zero",
        ),
        (
            format!("[[light]]\nattenuation = [1.0, -0.1, 0.0]\n{CUBE}"),
            "light[0].attenuation",
            ">= 0",
        ),
        (
            format!("[[light]]\nspot_direction = [0.0, 0.0, 0.0]\n{CUBE}"),
            "light[0].spot_direction",
            "nonzero",
        ),
        (
            format!("{ff}{}{CUBE}", "[[light]]\n".repeat(9)),
            "light",
            "8",
        ),
        (
            format!("{ff}[render]\n{CUBE}")
                .replace("[render]\n[[object]]", "[[object]]")
                .replace(
                    "shading = \"gouraud\"\n",
                    "shading = \"gouraud\"\nreflection = \"phong\"\n",
                ),
            "render.reflection",
            "Blinn-Phong",
        ),
    ];
    for (text, key, limit) in cases {
        let (what, message) = invalid(parse(&text).expect_err(&text));
        assert_eq!(what, key, "{text}");
        assert!(message.contains(limit), "{key}: {message}");
    }
    for ok in [
        "spot_cutoff_deg = 180.0",
        "spot_cutoff_deg = 90.0",
        "spot_cutoff_deg = 0.0",
        "spot_exponent = 128.0",
    ] {
        parse(&format!("{ff}[[light]]\n{ok}\n{CUBE}")).unwrap_or_else(|e| panic!("{ok}: {e}"));
    }
    parse(&format!("{ff}{CUBE}[object.material]\nshininess = 128.0\n")).unwrap();
}

#[test]
fn the_legacy_backend_refuses_what_the_pipeline_cannot_draw() {
    let legacy = legacy();
    let mut gl = common::renderer();
    // A corrected-set scene the pipeline cannot take: shininess 200, Phong shading, the
    // Phong reflection model. The legacy backend names each; the fixed-function set too.
    let base = format!(
        "{OUTPUT}[render]\nshaders = \"corrected\"\nshading = \"gouraud\"\n{POINT}{SPHERE}"
    );
    let cases = [
        (
            base.replace("shininess = 32.0", "shininess = 200.0"),
            "object[0].material.shininess",
            "128",
        ),
        (
            base.replace("shading = \"gouraud\"", "shading = \"phong\""),
            "render.shading",
            "per vertex",
        ),
        (
            base.replace(
                "shading = \"gouraud\"",
                "shading = \"gouraud\"\nreflection = \"phong\"",
            ),
            "render.reflection",
            "Blinn-Phong",
        ),
    ];
    for (text, key, limit) in cases {
        let scene = load(&text);
        let (what, message) = invalid(legacy.render(&scene).expect_err(key));
        assert_eq!(what, key);
        assert!(message.contains(limit), "{message}");
        if key != "render.shading" {
            let ff = changed(&scene, |s| s.render.shaders = ShaderSet::FixedFunction);
            let (what, _) = invalid(gl.render(&ff).expect_err(key));
            assert_eq!(what, key);
        }
    }
    // A shininess from an MTL file is checked where the mesh is loaded, naming the object.
    let dir = out_dir().join("mtl");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(
        dir.join("shiny.mtl"),
        "newmtl shiny\nKd 0.8 0.8 0.8\nNs 500\n",
    )
    .unwrap();
    std::fs::write(
        dir.join("shiny.obj"),
        "mtllib shiny.mtl\nv -1 -1 0\nv 1 -1 0\nv 0 1 0\nvn 0 0 1\nusemtl shiny\nf 1//1 2//1 3//1\n",
    )
    .unwrap();
    let text = format!(
        "{OUTPUT}[render]\nshaders = \"fixed-function\"\nshading = \"gouraud\"\n[[object]]\nmesh = \"{}\"\n",
        dir.join("shiny.obj").display()
    );
    let scene = load(&text);
    for e in [
        gl.render(&scene).unwrap_err(),
        legacy.render(&scene).unwrap_err(),
    ] {
        let (what, message) = invalid(e);
        assert!(
            what.contains("shiny.obj") && what.contains("shininess"),
            "{what}"
        );
        assert!(
            message.contains("128") && message.contains("500"),
            "{message}"
        );
    }
}

#[test]
fn fixed_function_state_a_set_cannot_honour_is_refused_naming_the_key() {
    let cases = [
        ("[lighting]\ntwo_sided = true\n", "lighting.two_sided"),
        (
            "[lighting]\nglobal_ambient = [0.2, 0.2, 0.2]\n",
            "lighting.global_ambient",
        ),
        (
            "[lighting]\nlocal_viewer = false\n",
            "lighting.local_viewer",
        ),
        ("[lighting]\nnormals = \"none\"\n", "lighting.normals"),
        ("[lighting]\nnormals = \"rescale\"\n", "lighting.normals"),
    ];
    for set in [ShaderSet::Tutorial, ShaderSet::Corrected] {
        for (extra, key) in cases {
            let text = format!("[render]\nshaders = \"{set}\"\n{CUBE}{extra}");
            let (what, message) = invalid(parse(&text).expect_err(&text));
            assert_eq!(what, key, "{set}: {text}");
            assert!(
                message.contains(&set.to_string())
                    && message.contains(&ShaderSet::FixedFunction.to_string()),
                "{message}"
            );
        }
    }
    // Falloff and emission: the tutorial set refuses them; the corrected set draws them
    // (C9, C10).
    for (extra, key) in [
        (
            "[[light]]\nattenuation = [1.0, 0.5, 0.0]\n",
            "light[0].attenuation",
        ),
        (
            "[[light]]\nspot_cutoff_deg = 30.0\n",
            "light[0].spot_cutoff_deg",
        ),
        (
            "[[object]]\nprimitive = \"cube\"\n[object.material]\nemission = [0.1, 0.0, 0.0]\n",
            "object[1].material.emission",
        ),
    ] {
        let text = format!("[render]\nshaders = \"tutorial\"\n{CUBE}{extra}");
        let (what, message) = invalid(parse(&text).expect_err(&text));
        assert_eq!(what, key, "{text}");
        assert!(message.contains("--shaders corrected"), "{message}");
        let text = format!("[render]\nshaders = \"corrected\"\n{CUBE}{extra}");
        parse(&text).unwrap_or_else(|e| panic!("{text}: {e}"));
    }
    let (what, _) = invalid(
        parse(&format!(
            "[render]\nshaders = \"tutorial\"\n[lighting]\nseparate_specular = true\n{CUBE}"
        ))
        .unwrap_err(),
    );
    assert_eq!(what, "lighting.separate_specular");
    let (what, _) = invalid(
        parse(&format!(
            "[render]\nshaders = \"corrected\"\n[lighting]\nseparate_specular = false\n{CUBE}"
        ))
        .unwrap_err(),
    );
    assert_eq!(what, "lighting.separate_specular");
    // What the sets compute anyway is accepted.
    for (set, ok) in [
        (
            "corrected",
            "[lighting]\nlocal_viewer = true\nglobal_ambient = [0.0, 0.0, 0.0]\nnormals = \"normalize\"\nseparate_specular = true\n",
        ),
        (
            "tutorial",
            "[lighting]\nlocal_viewer = true\nseparate_specular = false\ntwo_sided = false\n",
        ),
    ] {
        parse(&format!("[render]\nshaders = \"{set}\"\n{CUBE}{ok}"))
            .unwrap_or_else(|e| panic!("{set}: {e}"));
    }

    // A scene changed after validation is refused where it is drawn: by the GL renderer,
    // the reference and the analytic backend.
    let scene = asset("fixed-function-spot.toml");
    let corrected = changed(&scene, |s| s.render.shaders = ShaderSet::Corrected);
    let mut backends = Backends::new(device());
    for backend in [Backend::Gl, Backend::Reference, Backend::Analytic] {
        let (what, message) = invalid(backends.render(backend, &corrected).unwrap_err());
        assert_eq!(what, "lighting.two_sided", "{backend}: {message}");
    }
    let (what, message) = invalid(backends.render(Backend::Analytic, &scene).unwrap_err());
    assert_eq!(what, "render.shaders", "{message}");
}
