//! The glTF loader on files the tests write ([`write`]): each rule of the module's docs,
//! and each refusal by name.

use std::path::{Path, PathBuf};

use glam::{Vec2, Vec3};

use super::material::shininess_from_roughness;
use super::write::{self, Writer, one_mesh};
use crate::scene::mesh::test_util::temp_dir;
use crate::scene::mesh::{MeshFile, MeshNormals, load_mesh_file};
use crate::scene::warnings::WarningKind;

/// A unit right triangle in XY (counter-clockwise seen from +Z) and, for 4 vertices, the
/// square it is half of.
const SQUARE: [f32; 12] = [0., 0., 0., 1., 0., 0., 1., 1., 0., 0., 1., 0.];

fn write_file(tag: &str, name: &str, bytes: &[u8]) -> PathBuf {
    let dir = temp_dir(tag);
    let p = dir.join(name);
    std::fs::write(&p, bytes).unwrap();
    p
}

fn load(path: &Path) -> MeshFile {
    load_mesh_file(path, 1000, MeshNormals::Auto).unwrap_or_else(|e| panic!("{e}"))
}

fn refused(tag: &str, name: &str, bytes: &[u8]) -> String {
    let p = write_file(tag, name, bytes);
    let e = load_mesh_file(&p, 1000, MeshNormals::Auto)
        .err()
        .unwrap_or_else(|| panic!("{tag}: loaded"))
        .to_string();
    assert!(e.contains(name), "{tag}: {e} does not name the file");
    assert_eq!(e.lines().count(), 1, "{tag}: {e}");
    e
}

/// The square as a primitive of `mode` with `indices` (u16), normals +Z.
fn square(mode: u32, indices: Option<&[u16]>) -> String {
    let mut w = Writer::default();
    let p = w.floats(&SQUARE, "VEC3", 3);
    let n = w.floats(&[0f32, 0., 1.].repeat(4), "VEC3", 3);
    let idx = indices.map(|i| format!(", \"indices\": {}", w.indices_u16(i)));
    let prim = format!(
        "{{\"attributes\": {{\"POSITION\": {p}, \"NORMAL\": {n}}}, \"mode\": {mode}{}}}",
        idx.unwrap_or_default()
    );
    w.json(None, &one_mesh(&prim))
}

/// The triangles of a file's first part as corner positions.
fn corners(f: &MeshFile) -> Vec<[Vec3; 3]> {
    let m = &f.parts[0].mesh;
    m.indices
        .chunks(3)
        .map(|t| [0, 1, 2].map(|k| m.positions[t[k] as usize] + f.parts[0].origin.as_vec3()))
        .collect()
}

#[test]
fn triangles_strips_and_fans_make_the_specifications_triangles() {
    let v = |i: usize| Vec3::new(SQUARE[3 * i], SQUARE[3 * i + 1], SQUARE[3 * i + 2]);
    // TRIANGLES (4), indexed: (0 1 2) (0 2 3).
    let f = load(&write_file(
        "list",
        "m.gltf",
        square(4, Some(&[0, 1, 2, 0, 2, 3])).as_bytes(),
    ));
    assert_eq!(corners(&f), [[v(0), v(1), v(2)], [v(0), v(2), v(3)]]);
    // TRIANGLE_STRIP (5) over the corners c = (1 0 2 3): i = 0 gives (c0 c1 c2) = (1 0 2),
    // i = 1 gives (c1 c3 c2) = (0 3 2): both wound alike (clockwise from +Z, as written).
    let f = load(&write_file(
        "strip",
        "m.gltf",
        square(5, Some(&[1, 0, 2, 3])).as_bytes(),
    ));
    assert_eq!(corners(&f), [[v(1), v(0), v(2)], [v(0), v(3), v(2)]]);
    // TRIANGLE_FAN (6), not indexed: (1 2 0), (2 3 0).
    let f = load(&write_file("fan", "m.gltf", square(6, None).as_bytes()));
    assert_eq!(corners(&f), [[v(1), v(2), v(0)], [v(2), v(3), v(0)]]);
    // The file's normals are kept.
    assert!(f.parts[0].mesh.normals.iter().all(|&n| n == Vec3::Z));
}

#[test]
fn points_and_lines_are_skipped_with_a_warning_and_alone_refused() {
    let e = refused("points", "p.gltf", square(0, None).as_bytes());
    assert!(e.contains("only points and lines"), "{e}");
    // One triangle primitive beside a lines one: the lines are skipped, warned.
    let mut w = Writer::default();
    let p = w.floats(&SQUARE, "VEC3", 3);
    let prims = format!(
        "{{\"attributes\": {{\"POSITION\": {p}}}, \"mode\": 1}}, \
         {{\"attributes\": {{\"POSITION\": {p}}}, \"mode\": 6}}"
    );
    let f = load(&write_file(
        "lines",
        "l.gltf",
        w.json(None, &one_mesh(&prims)).as_bytes(),
    ));
    assert!(
        f.warnings.has(WarningKind::LinesAndPoints),
        "{}",
        f.warnings
    );
    assert_eq!(f.parts.len(), 1);
    assert_eq!(f.parts[0].mesh.triangle_count(), 2);
}

#[test]
fn missing_normals_are_flat_as_the_specification_says() {
    let mut w = Writer::default();
    // A bent quad: two triangles at right angles, sharing the edge 0-2.
    let pos = w.floats(&[0., 0., 0., 1., 0., 0., 0., 1., 0., 0., 0., 1.], "VEC3", 3);
    let idx = w.indices_u16(&[0, 1, 2, 0, 2, 3]);
    let prim = format!("{{\"attributes\": {{\"POSITION\": {pos}}}, \"indices\": {idx}}}");
    let f = load(&write_file(
        "flat",
        "f.gltf",
        w.json(None, &one_mesh(&prim)).as_bytes(),
    ));
    let m = &f.parts[0].mesh;
    assert_eq!(m.positions.len(), 6, "each triangle its own corners");
    // (0 1 2) lies in z = 0 wound towards +Z; (0 2 3) in x = 0 wound towards +X.
    assert!(
        m.normals[..3].iter().all(|&n| n == Vec3::Z),
        "{:?}",
        m.normals
    );
    assert!(
        m.normals[3..].iter().all(|&n| n == Vec3::X),
        "{:?}",
        m.normals
    );
}

#[test]
fn node_transforms_compose_as_matrix_or_trs_and_mirrors_reverse_the_winding() {
    let mut w = Writer::default();
    let p = w.floats(&SQUARE[..9], "VEC3", 3);
    let n = w.floats(&[0f32, 0., 1.].repeat(3), "VEC3", 3);
    let mesh = format!(
        "\"meshes\": [{{\"primitives\": [{{\"attributes\": {{\"POSITION\": {p}, \"NORMAL\": {n}}}}}]}}], "
    );
    // Node 0 (translation 10 along X) holds node 1 (a quarter turn about +Y, scale 2),
    // and node 2 is the same as one column-major matrix.
    let s = std::f32::consts::FRAC_1_SQRT_2;
    let nodes = format!(
        "\"scene\": 0, \"scenes\": [{{\"nodes\": [0, 2]}}], \"nodes\": [\
         {{\"translation\": [10, 0, 0], \"children\": [1]}}, \
         {{\"rotation\": [0, {s}, 0, {s}], \"scale\": [2, 2, 2], \"mesh\": 0}}, \
         {{\"matrix\": [0, 0, -2, 0,  0, 2, 0, 0,  2, 0, 0, 0,  10, 0, 0, 1], \"mesh\": 0}}], "
    );
    let f = load(&write_file(
        "nodes",
        "n.gltf",
        w.json(None, &(nodes + &mesh)).as_bytes(),
    ));
    assert_eq!(f.parts.len(), 2);
    // A quarter turn about +Y takes +X to -Z: (1, 0, 0) -> 10 + 2 * (0, 0, -1).
    for part in &f.parts {
        let m = &part.mesh;
        let at = |i: usize| m.positions[i] + part.origin.as_vec3();
        assert!(
            (at(0) - Vec3::new(10., 0., 0.)).length() < 1e-5,
            "{}",
            at(0)
        );
        assert!(
            (at(1) - Vec3::new(10., 0., -2.)).length() < 1e-5,
            "{}",
            at(1)
        );
        assert!(
            (at(2) - Vec3::new(10., 2., -2.)).length() < 1e-5,
            "{}",
            at(2)
        );
        // The normal +Z turns to +X.
        assert!((m.normals[0] - Vec3::X).length() < 1e-5, "{}", m.normals[0]);
        assert_eq!(m.indices, [0, 1, 2]);
    }
    // Scale -1 along X mirrors: the winding is reversed so the front stays the front.
    let nodes = "\"scene\": 0, \"scenes\": [{\"nodes\": [0]}], \"nodes\": [\
                 {\"scale\": [-1, 1, 1], \"mesh\": 0}], ";
    let f = load(&write_file(
        "mirror",
        "m.gltf",
        w.json(None, &(nodes.to_owned() + &mesh)).as_bytes(),
    ));
    let m = &f.parts[0].mesh;
    assert_eq!(m.indices, [0, 2, 1]);
    let [a, b, c] = [0, 2, 1].map(|i| m.positions[i]);
    assert!(
        (b - a).cross(c - a).z > 0.0,
        "still wound towards its normal"
    );
    assert_eq!(
        m.normals[0],
        Vec3::Z,
        "a normal along Z is unchanged by a mirror in X"
    );
}

#[test]
fn quantized_and_normalized_attributes_are_read_as_the_specification_says() {
    let mut w = Writer::default();
    // Positions as normalized shorts (KHR_mesh_quantization): 32767 is 1, -32767 is -1.
    let shorts: Vec<i16> = vec![0, 0, 0, 0, 32767, 0, 0, -32767, 0, 0, 0, 0];
    let bytes: Vec<u8> = shorts.iter().flat_map(|s| s.to_le_bytes()).collect();
    // Each element padded to 8 bytes, as the specification asks of attributes.
    let mut padded = Vec::new();
    for e in bytes.chunks(6) {
        padded.extend_from_slice(e);
        padded.extend([0, 0]);
    }
    let pos = w.view(&padded);
    let pos = w.accessor_json(&format!(
        "{{\"bufferView\": {pos}, \"componentType\": {}, \"type\": \"VEC3\", \"count\": 3, \
         \"normalized\": true, \"byteOffset\": 0}}",
        write::SHORT
    ));
    // Colours as normalized bytes with alpha; texcoords as normalized unsigned shorts.
    let col = w.raw(
        &[255, 0, 0, 255, 0, 51, 0, 255, 0, 0, 255, 0],
        write::UNSIGNED_BYTE,
        "VEC4",
        3,
        true,
    );
    let uv: Vec<u8> = [0u16, 0, 65535, 0, 0, 65535]
        .iter()
        .flat_map(|s| s.to_le_bytes())
        .collect();
    let uv = w.raw(&uv, write::UNSIGNED_SHORT, "VEC2", 3, true);
    let png = tiny_png([10, 20, 30, 255]);
    let img = w.view(&png);
    let prim = format!(
        "{{\"attributes\": {{\"POSITION\": {pos}, \"COLOR_0\": {col}, \"TEXCOORD_0\": {uv}}}, \"material\": 0}}"
    );
    let rest = format!(
        "{}\"materials\": [{{\"pbrMetallicRoughness\": {{\"baseColorFactor\": [0.5, 1, 1, 1], \
         \"metallicFactor\": 0, \"baseColorTexture\": {{\"index\": 0}}}}}}], \
         \"textures\": [{{\"source\": 0}}], \"images\": [{{\"bufferView\": {img}, \"mimeType\": \"image/png\"}}], ",
        one_mesh(&prim)
    );
    // The buffer view of shorts has a stride of 8: say so.
    let json = w.json(None, &rest).replacen(
        &format!("\"byteLength\": {}}}", padded.len()),
        &format!("\"byteLength\": {}, \"byteStride\": 8}}", padded.len()),
        1,
    );
    let f = load(&write_file("quant", "q.gltf", json.as_bytes()));
    let m = &f.parts[0].mesh;
    assert_eq!(m.positions[1], Vec3::new(0., 1., 0.), "{:?}", m.positions);
    assert_eq!(m.positions[2], Vec3::new(0., -1., 0.), "{:?}", m.positions);
    // COLOR_0 (1, 0, 0), (0, 0.2, 0) times the diffuse reflectance (0.5, 1, 1).
    let c = m.colors.as_ref().unwrap();
    assert_eq!(c[0], Vec3::new(0.5, 0., 0.));
    assert!((c[1] - Vec3::new(0., 0.2, 0.)).length() < 1e-6, "{}", c[1]);
    // Texcoords: glTF's v down, flipped to the OBJ convention's v up.
    let t = m.texcoords.as_ref().unwrap();
    assert_eq!(t[0], Vec2::new(0., 1.));
    assert_eq!(t[1], Vec2::new(1., 1.));
    assert_eq!(t[2], Vec2::new(0., 0.));
    let mat = f.parts[0].material.as_ref().unwrap();
    let image = mat.image.as_ref().unwrap();
    assert_eq!(image.image.get_pixel(0, 0).0, [10, 20, 30, 255]);
}

/// A 1x1 PNG of `rgba`.
fn tiny_png(rgba: [u8; 4]) -> Vec<u8> {
    let mut out = std::io::Cursor::new(Vec::new());
    image::RgbaImage::from_pixel(1, 1, image::Rgba(rgba))
        .write_to(&mut out, image::ImageFormat::Png)
        .unwrap();
    out.into_inner()
}

#[test]
fn texture_transform_applies_offset_rotation_and_scale_in_that_order() {
    // KHR_texture_transform: uv' = T * R * S * uv, R = [[cos, sin], [-sin, cos]].
    let t = super::UvTransform {
        offset: [0.5, 0.25],
        rotation: std::f64::consts::FRAC_PI_2,
        scale: [2.0, 3.0],
    };
    // (1, 1) scaled (2, 3), rotated a quarter turn: (cos*2 + sin*3, -sin*2 + cos*3) =
    // (3, -2), moved (3.5, -1.75); v flipped: 1 - (-1.75) = 2.75.
    let got = t.apply(1.0, 1.0);
    assert!((got - Vec2::new(3.5, 2.75)).length() < 1e-6, "{got}");
    assert_eq!(
        super::UvTransform::default().apply(0.25, 0.75),
        Vec2::new(0.25, 0.25)
    );
}

#[test]
fn shininess_follows_the_ggx_correspondence_clamped() {
    // roughness 0.5: alpha 0.25, 2 / 0.0625 - 2 = 30.
    assert_eq!(shininess_from_roughness(0.5), 30.0);
    // roughness 0.75: alpha 0.5625, 2 / 0.31640625 - 2 = 4.3209876...
    assert!((shininess_from_roughness(0.75) - 4.320_988).abs() < 1e-4);
    // Smooth surfaces hit the fixed-function maximum; a rough one the floor of 1.
    assert_eq!(shininess_from_roughness(0.2), 128.0);
    assert_eq!(shininess_from_roughness(0.0), 128.0);
    assert_eq!(shininess_from_roughness(1.0), 1.0);
    assert_eq!(shininess_from_roughness(7.0), 1.0);
}

/// A square with texcoords and material `material` (JSON), its texture a 2x1 PNG of
/// `left` and `right` texels embedded as a data URI.
fn textured(material: &str, left: [u8; 4], right: [u8; 4]) -> String {
    let mut w = Writer::default();
    let p = w.floats(&SQUARE, "VEC3", 3);
    let uv = w.floats(&[0., 1., 1., 1., 1., 0., 0., 0.], "VEC2", 2);
    let idx = w.indices_u16(&[0, 1, 2, 0, 2, 3]);
    let mut img = image::RgbaImage::new(2, 1);
    img.put_pixel(0, 0, image::Rgba(left));
    img.put_pixel(1, 0, image::Rgba(right));
    let mut png = std::io::Cursor::new(Vec::new());
    img.write_to(&mut png, image::ImageFormat::Png).unwrap();
    let prim = format!(
        "{{\"attributes\": {{\"POSITION\": {p}, \"TEXCOORD_0\": {uv}}}, \"indices\": {idx}, \"material\": 0}}"
    );
    let rest = format!(
        "{}\"materials\": [{material}], \"textures\": [{{\"source\": 0}}], \
         \"images\": [{{\"uri\": \"data:image/png;base64,{}\"}}], ",
        one_mesh(&prim),
        write::base64(&png.into_inner())
    );
    w.json(None, &rest)
}

#[test]
fn materials_map_by_the_stated_rule() {
    let m = "{\"name\": \"gold\", \"pbrMetallicRoughness\": {\"baseColorFactor\": [1, 0.5, 0.25, 1], \
             \"metallicFactor\": 0.5, \"roughnessFactor\": 0.5, \"baseColorTexture\": {\"index\": 0}}, \
             \"emissiveFactor\": [0.1, 0.2, 0.3], \"doubleSided\": true, \
             \"extensions\": {\"KHR_materials_emissive_strength\": {\"emissiveStrength\": 2}}}";
    let f = load(&write_file(
        "mat",
        "m.gltf",
        textured(m, [255, 0, 0, 100], [0, 255, 0, 255]).as_bytes(),
    ));
    let mat = f.parts[0].material.as_ref().unwrap();
    assert_eq!(mat.name, "gold");
    // Diffuse and ambient: base * (1 - metallic); specular: mix(0.04, base, metallic).
    assert_eq!(mat.diffuse, Some([0.5, 0.25, 0.125]));
    assert_eq!(mat.ambient, mat.diffuse);
    let s = mat.specular.unwrap();
    for (got, want) in s.iter().zip([0.52, 0.27, 0.145]) {
        assert!((got - want).abs() < 1e-6, "{s:?}");
    }
    assert_eq!(mat.shininess, Some(30.0));
    assert_eq!(mat.emission, Some([0.2, 0.4, 0.6]));
    assert!(mat.double_sided);
    // OPAQUE (the default): the texture's alpha is ignored, no cut-out.
    assert_eq!(mat.alpha_cutoff, None);
    let img = &mat.image.as_ref().unwrap().image;
    assert_eq!(img.get_pixel(0, 0).0, [255, 0, 0, 255]);

    // MASK: the texels' alpha times the factor's, the cutoff given (0.5 by default).
    let m = "{\"alphaMode\": \"MASK\", \"alphaCutoff\": 0.3, \"pbrMetallicRoughness\": \
             {\"baseColorFactor\": [1, 1, 1, 0.5], \"baseColorTexture\": {\"index\": 0}}}";
    let f = load(&write_file(
        "mask",
        "m.gltf",
        textured(m, [255, 0, 0, 100], [0, 255, 0, 255]).as_bytes(),
    ));
    let mat = f.parts[0].material.as_ref().unwrap();
    assert_eq!(mat.alpha_cutoff, Some(0.3));
    let img = &mat.image.as_ref().unwrap().image;
    assert_eq!(img.get_pixel(0, 0).0[3], 50);
    assert_eq!(img.get_pixel(1, 0).0[3], 128);
    // The spec's default metallic is 1: white metal, no diffuse.
    assert_eq!(mat.diffuse, Some([0.0; 3]));
    assert_eq!(mat.specular, Some([1.0; 3]));

    // BLEND: drawn opaque, warned.
    let m = "{\"alphaMode\": \"BLEND\", \"normalTexture\": {\"index\": 0}, \
             \"pbrMetallicRoughness\": {\"baseColorTexture\": {\"index\": 0}}}";
    let f = load(&write_file(
        "blend",
        "m.gltf",
        textured(m, [255, 0, 0, 100], [0, 255, 0, 255]).as_bytes(),
    ));
    assert!(
        f.warnings.has(WarningKind::BlendDrawnOpaque),
        "{}",
        f.warnings
    );
    assert!(
        f.warnings.has(WarningKind::IgnoredMaterialTextures),
        "{}",
        f.warnings
    );
    let mat = f.parts[0].material.as_ref().unwrap();
    assert_eq!(mat.image.as_ref().unwrap().image.get_pixel(0, 0).0[3], 255);

    // KHR_materials_pbrSpecularGlossiness: the specular model taken directly.
    let m = "{\"extensions\": {\"KHR_materials_pbrSpecularGlossiness\": {\"diffuseFactor\": \
             [0.25, 0.5, 0.75, 1], \"specularFactor\": [0.1, 0.2, 0.3], \"glossinessFactor\": 0.5}}}";
    let f = load(&write_file(
        "sg",
        "m.gltf",
        textured(m, [255; 4], [255; 4]).as_bytes(),
    ));
    let mat = f.parts[0].material.as_ref().unwrap();
    assert_eq!(mat.diffuse, Some([0.25, 0.5, 0.75]));
    assert_eq!(mat.specular, Some([0.1, 0.2, 0.3]));
    assert_eq!(mat.shininess, Some(30.0));
}

#[test]
fn gltf_and_glb_and_an_external_buffer_give_the_same_mesh() {
    let mut w = Writer::default();
    let p = w.floats(&SQUARE, "VEC3", 3);
    let idx = w.indices_u16(&[0, 1, 2, 0, 2, 3]);
    let prim = format!("{{\"attributes\": {{\"POSITION\": {p}}}, \"indices\": {idx}}}");
    let embedded = load(&write_file(
        "emb",
        "m.gltf",
        w.json(None, &one_mesh(&prim)).as_bytes(),
    ));
    let glb = w.glb(&w.json(Some(""), &one_mesh(&prim)));
    let binary = load(&write_file("glb", "m.glb", &glb));
    let dir = temp_dir("ext");
    std::fs::write(dir.join("the data.bin"), &w.bin).unwrap();
    let path = dir.join("m.gltf");
    std::fs::write(&path, w.json(Some("the%20data.bin"), &one_mesh(&prim))).unwrap();
    let external = load(&path);
    // Found by content, whatever the name says.
    let unnamed = load(&write_file("name", "model.bin", &glb));
    for f in [&binary, &external, &unnamed] {
        assert_eq!(f.parts[0].mesh, embedded.parts[0].mesh);
    }
}

#[test]
fn refusals_name_the_part_of_the_file() {
    let mut w = Writer::default();
    let p = w.floats(&SQUARE, "VEC3", 3);
    let idx = w.indices_u16(&[0, 1, 2, 0, 2, 9]);
    let bad_index = format!("{{\"attributes\": {{\"POSITION\": {p}}}, \"indices\": {idx}}}");
    let nan = w.floats(&[f32::NAN, 0., 0., 1., 0., 0., 0., 1., 0.], "VEC3", 3);
    let past = w.accessor_json(
        "{\"bufferView\": 0, \"componentType\": 5126, \"type\": \"VEC3\", \"count\": 40}",
    );
    let prim = |a: usize| format!("{{\"attributes\": {{\"POSITION\": {a}}}}}");
    let ok = prim(p);
    let past_needle =
        format!("accessors[{past}] (POSITION of meshes[0].primitives[0]): 40 elements");
    let cases: Vec<(&str, String, &str)> = vec![
        (
            "draco",
            w.json(None, &format!("\"extensionsRequired\": [\"KHR_draco_mesh_compression\"], \"extensionsUsed\": [\"KHR_draco_mesh_compression\"], {}", one_mesh(&ok))),
            "Draco-compressed meshes (KHR_draco_mesh_compression",
        ),
        (
            "meshopt",
            w.json(None, &format!("\"extensionsRequired\": [\"EXT_meshopt_compression\"], {}", one_mesh(&ok))),
            "meshopt-compressed buffers (EXT_meshopt_compression",
        ),
        (
            "unknown",
            w.json(None, &format!("\"extensionsRequired\": [\"KHR_texture_basisu\"], {}", one_mesh(&ok))),
            "requires the extension KHR_texture_basisu",
        ),
        ("missing", w.json(Some("gone.bin"), &one_mesh(&ok)), "buffers[0]: "),
        ("index", w.json(None, &one_mesh(&bad_index)), "index 9 (at 5) is out of range for 4 vertices"),
        ("nan", w.json(None, &one_mesh(&prim(nan))), "vertex 0 is not finite"),
        ("past", w.json(None, &one_mesh(&prim(past))), &past_needle),
        ("accessor", w.json(None, &one_mesh(&prim(99))), "accessors[99] (POSITION of meshes[0].primitives[0]) does not exist"),
        (
            "cycle",
            w.json(None, &format!("\"scenes\": [{{\"nodes\": [0]}}], \"nodes\": [{{\"children\": [1]}}, {{\"children\": [0], \"mesh\": 0}}], \"meshes\": [{{\"primitives\": [{ok}]}}], ")),
            "nodes[0]: the node hierarchy has a cycle",
        ),
        ("version", w.json(None, &one_mesh(&ok)).replace("\"2.0\"", "\"1.0\""), "glTF version \"1.0\""),
        ("notjson", "{\"asset\": 3, nonsense".to_owned(), "not a glTF 2.0 file"),
        ("noscene", w.json(None, "\"meshes\": [], "), "no triangles: its default scene draws no mesh"),
    ];
    for (tag, json, needle) in &cases {
        let e = refused(tag, "m.gltf", json.as_bytes());
        assert!(e.contains(needle), "{tag}: {e:?} lacks {needle:?}");
    }
    // A buffer shorter than its byteLength, and a view past the end of its buffer.
    let short = w.json(None, &one_mesh(&ok)).replacen(
        &format!("\"byteLength\": {}", w.bin.len()),
        &format!("\"byteLength\": {}", w.bin.len() + 4),
        1,
    );
    let e = refused("short", "m.gltf", short.as_bytes());
    assert!(e.contains("fewer than its byteLength"), "{e}");
    // A truncated GLB.
    let glb = w.glb(&w.json(Some(""), &one_mesh(&ok)));
    let e = refused("glb", "m.glb", &glb[..glb.len() / 2]);
    assert!(e.contains("binary glTF"), "{e}");
    // A header whose length is shorter than the header (the crate would underflow on it).
    let mut short = glb.clone();
    short[8..12].copy_from_slice(&3u32.to_le_bytes());
    let e = refused("glb-len", "m.glb", &short);
    assert!(e.contains("a length of 3 bytes"), "{e}");
    // Over the triangle budget, before reading the data.
    let p = write_file(
        "budget",
        "m.gltf",
        w.json(None, &one_mesh(&bad_index)).as_bytes(),
    );
    let e = load_mesh_file(&p, 1, MeshNormals::Auto)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("exceed the limit of 1 ([limits] max_triangles)"),
        "{e}"
    );
}
