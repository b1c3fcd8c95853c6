//! glTF against OBJ: one model written by the tests as glTF (`.gltf` with a data URI,
//! `.glb`) and as OBJ renders within 1 LSB on the GL and reference backends, with each
//! `--normals`, untextured with no material (both get the project's default), and with a
//! glTF material next to the MTL the documented mapping gives for it (numbers written here
//! by hand from the rule: base colour (0.8, 0.6, 0.4), metallic 0, roughness 0.5 is Kd = Ka
//! = (0.8, 0.6, 0.4), Ks = 0.04, Ns = 2 / 0.25^2 - 2 = 30), its texture cut out (`MASK`)
//! as the OBJ's `map_Kd` with the same alpha is. Then `doubleSided` keeps a closed mesh
//! from being culled as one.

use glam::Vec3;

use super::common::{TempDir, count_over, coverage, device};
use super::formats::{obj, triangles};
use crate::backend::{Backend, Backends};
use crate::scene::Scene;
use crate::scene::load::LoadedScene;
use crate::scene::mesh::gltf::write::{self, Writer};

/// A texcoord per corner: longitude and height, the same for both formats.
fn uv(p: Vec3) -> [f32; 2] {
    let u = 0.5 + p.z.atan2(p.x) / std::f32::consts::TAU;
    [u, 0.5 + 0.5 * p.y]
}

fn facet(t: &[Vec3; 3]) -> Vec3 {
    (t[1] - t[0]).cross(t[2] - t[0]).normalize_or_zero()
}

/// The triangles as one glTF primitive, a vertex per corner with the facet normal (as
/// `obj` writes them), texcoords (glTF's v down: 1 - the OBJ's) and `material` (JSON; the
/// texture `png`, embedded) when given. With `glb`, a binary file.
fn gltf(tris: &[[Vec3; 3]], material: Option<(&str, &[u8])>, glb: bool) -> Vec<u8> {
    let mut w = Writer::default();
    let corners: Vec<Vec3> = tris.iter().flatten().copied().collect();
    let pos: Vec<f32> = corners.iter().flat_map(|p| p.to_array()).collect();
    let nrm: Vec<f32> = tris
        .iter()
        .flat_map(|t| [facet(t); 3])
        .flat_map(|n| n.to_array())
        .collect();
    let p = w.floats(&pos, "VEC3", 3);
    let n = w.floats(&nrm, "VEC3", 3);
    let mut prim = format!("\"POSITION\": {p}, \"NORMAL\": {n}");
    let mut rest = String::new();
    if let Some((m, png)) = material {
        let tc: Vec<f32> = corners
            .iter()
            .flat_map(|&c| {
                let [u, v] = uv(c);
                [u, 1.0 - v]
            })
            .collect();
        let t = w.floats(&tc, "VEC2", 2);
        prim += &format!(", \"TEXCOORD_0\": {t}");
        let img = w.view(png);
        rest = format!(
            "\"materials\": [{m}], \"textures\": [{{\"source\": 0}}], \"images\": \
             [{{\"bufferView\": {img}, \"mimeType\": \"image/png\"}}], "
        );
    }
    let material = if material.is_some() {
        ", \"material\": 0"
    } else {
        ""
    };
    let rest = write::one_mesh(&format!("{{\"attributes\": {{{prim}}}{material}}}")) + &rest;
    if glb {
        w.glb(&w.json(Some(""), &rest))
    } else {
        w.json(None, &rest).into_bytes()
    }
}

/// The OBJ of `obj` with texcoords and `usemtl m` from `m.mtl`.
fn textured_obj(tris: &[[Vec3; 3]]) -> Vec<u8> {
    let mut s = String::from("mtllib m.mtl\nusemtl m\n");
    for (k, t) in tris.iter().enumerate() {
        let n = facet(t);
        for p in t {
            let [u, v] = uv(*p);
            s += &format!(
                "v {} {} {}\nvn {} {} {}\nvt {u} {v}\n",
                p.x, p.y, p.z, n.x, n.y, n.z
            );
        }
        let i = 3 * k + 1;
        s += &format!("f {i}/{i}/{i} {0}/{0}/{0} {1}/{1}/{1}\n", i + 1, i + 2);
    }
    s.into_bytes()
}

fn scene(dir: &TempDir, mesh: &str, normals: &str) -> Scene {
    let toml = format!(
        "[output]\nwidth = 48\nheight = 48\n[import]\nnormals = \"{normals}\"\n\
         [[object]]\nmesh = \"{mesh}\"\n"
    );
    Scene::from_toml_str(&toml, dir.path(), std::path::Path::new("<gltf scene>")).unwrap()
}

fn render(backends: &mut Backends, backend: Backend, s: Scene) -> image::RgbaImage {
    let loaded = LoadedScene::load(s).unwrap_or_else(|e| panic!("{e}"));
    backends.render(backend, &loaded).unwrap()
}

/// A 16x8 texture: colour bands, and alpha 0 in its left quarter (cut out).
fn texture_png() -> Vec<u8> {
    let img = image::RgbaImage::from_fn(16, 8, |x, y| {
        let a = if x < 4 { 0 } else { 255 };
        image::Rgba([(40 + 13 * x) as u8, (200 - 20 * y) as u8, 90, a])
    });
    let mut out = std::io::Cursor::new(Vec::new());
    img.write_to(&mut out, image::ImageFormat::Png).unwrap();
    out.into_inner()
}

#[test]
fn one_model_as_gltf_glb_and_obj_renders_the_same() {
    let dir = TempDir::new("gltf-formats");
    let tris = triangles();
    dir.write("obj.mesh", obj(&tris));
    dir.write("m.gltf", gltf(&tris, None, false));
    dir.write("m.glb", gltf(&tris, None, true));
    let png = texture_png();
    let material = "{\"alphaMode\": \"MASK\", \"pbrMetallicRoughness\": {\"baseColorFactor\": \
                    [0.8, 0.6, 0.4, 1], \"metallicFactor\": 0, \"roughnessFactor\": 0.5, \
                    \"baseColorTexture\": {\"index\": 0}}}";
    dir.write("t.gltf", gltf(&tris, Some((material, &png)), false));
    dir.write("t.glb", gltf(&tris, Some((material, &png)), true));
    dir.write("t.png", &png);
    dir.write(
        "m.mtl",
        "newmtl m\nKa 0.8 0.6 0.4\nKd 0.8 0.6 0.4\nKs 0.04 0.04 0.04\nNs 30\nmap_Kd t.png\n",
    );
    dir.write("t.obj", textured_obj(&tris));
    let mut backends = Backends::new(device());
    for backend in [Backend::Gl, Backend::Reference] {
        for normals in ["auto", "file", "smooth", "faceted"] {
            for (obj, others) in [
                ("obj.mesh", ["m.gltf", "m.glb"]),
                ("t.obj", ["t.gltf", "t.glb"]),
            ] {
                let expect = render(&mut backends, backend, scene(&dir, obj, normals));
                let drawn = coverage(&expect, [0, 0, 0]).iter().filter(|&&c| c).count();
                assert!(drawn > 300, "{obj}: {drawn} pixels drawn");
                for name in others {
                    let got = render(&mut backends, backend, scene(&dir, name, normals));
                    let over = count_over(&expect, &got, 1);
                    assert_eq!(
                        over, 0,
                        "{name} against {obj}, {normals} normals, {backend}: {over} pixels over 1 LSB"
                    );
                }
            }
        }
    }
    // Guards the comparison: the textured, cut-out model differs from the plain one.
    let plain = render(
        &mut backends,
        Backend::Reference,
        scene(&dir, "m.gltf", "auto"),
    );
    let cut = render(
        &mut backends,
        Backend::Reference,
        scene(&dir, "t.gltf", "auto"),
    );
    assert!(count_over(&plain, &cut, 8) > 100);
}

#[test]
fn double_sided_objects_are_never_culled_as_closed() {
    use crate::scene::skip::{closed_objects, is_closed};
    let dir = TempDir::new("gltf-sides");
    let tris = triangles();
    let png = texture_png();
    let opaque = |sides: bool| {
        format!(
            "{{\"doubleSided\": {sides}, \"pbrMetallicRoughness\": {{\"baseColorTexture\": \
             {{\"index\": 0}}}}}}"
        )
    };
    dir.write("one.gltf", gltf(&tris, Some((&opaque(false), &png)), false));
    dir.write("two.gltf", gltf(&tris, Some((&opaque(true), &png)), false));
    let closed = |name: &str| {
        let loaded = LoadedScene::load(scene(&dir, name, "auto")).unwrap();
        closed_objects(&loaded, |m| is_closed(m))
    };
    // The sphere is closed; OPAQUE makes its texture's alpha 255, so only doubleSided opens it.
    assert_eq!(closed("one.gltf"), [true]);
    assert_eq!(closed("two.gltf"), [false]);
}

/// A square as triangles beside a lines primitive, with `rest` (JSON) at the top level.
fn square_and_lines(rest: &str) -> Vec<u8> {
    let mut w = Writer::default();
    let p = w.floats(&[0., 0., 0., 1., 0., 0., 1., 1., 0., 0., 1., 0.], "VEC3", 3);
    let prims = format!(
        "{{\"attributes\": {{\"POSITION\": {p}}}, \"mode\": 6}}, \
         {{\"attributes\": {{\"POSITION\": {p}}}, \"mode\": 1}}"
    );
    w.json(None, &(write::one_mesh(&prims) + rest)).into_bytes()
}

#[test]
fn strict_turns_a_gltf_warning_into_an_error() {
    let dir = TempDir::new("gltf-strict");
    dir.write("l.gltf", square_and_lines(""));
    let lenient = LoadedScene::load(scene(&dir, "l.gltf", "auto")).unwrap();
    assert_eq!(lenient.warnings.0.len(), 1, "{}", lenient.warnings);
    let mut strict = scene(&dir, "l.gltf", "auto");
    strict.import.strict = true;
    let e = LoadedScene::load(strict).unwrap_err().to_string();
    assert!(
        e.contains("lines and points are not drawn") && e.contains("strict"),
        "{e}"
    );
}

#[test]
fn info_tells_nodes_extensions_cameras_and_the_up_axis() {
    let dir = TempDir::new("gltf-info");
    let rest = "\"extensionsUsed\": [\"KHR_texture_transform\", \"EXT_made_up\", \
                \"KHR_lights_punctual\"], \"cameras\": [{\"type\": \"perspective\", \
                \"perspective\": {\"yfov\": 0.8, \"znear\": 0.1}}], ";
    let path = dir.write("i.gltf", square_and_lines(rest));
    let r = crate::scene::load::inspect::inspect(&path).unwrap();
    let text = r.format.join("\n");
    for needle in [
        "nodes: 1 (1 instances with a mesh in the default scene)",
        "primitives in the default scene: 1 Lines, 1 TriangleFan",
        "cameras: 1 (the first drawn with --camera file); lights (KHR_lights_punctual): 0 \
         (drawn with --lights file)",
        "extensions used: read KHR_texture_transform, KHR_lights_punctual; ignored EXT_made_up",
    ] {
        assert!(text.contains(needle), "{needle:?} not in:\n{text}");
    }
    assert_eq!(r.up.axis, crate::scene::up::UpAxis::Y);
    assert!(r.up.reason.contains("specification"), "{}", r.up.reason);
    assert_eq!(r.triangles(), 2);
}
