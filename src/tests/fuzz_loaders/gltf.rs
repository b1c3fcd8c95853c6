//! glTF under byte mutation (`.gltf` text with data URIs, `.glb`), and hand-made bad
//! containers: every input returns (`Ok` or `Err`) without a panic, in time, without a
//! huge allocation.

use proptest::prelude::*;

use crate::scene::mesh::gltf::write::{self, Writer};
use crate::scene::mesh::{MeshNormals, load_mesh_file};

use super::common::TempDir;
use super::inputs::{BINARY_TOKENS, apply, fuzz_config, garbage, mutation};
use super::watch::{TEXTURE_ALLOC_LIMIT, describe, must_return_within};

/// Tokens that reach the interesting paths of glTF JSON: structure, numbers at the
/// limits, and the members whose values index or size things.
const GLTF_TOKENS: &[&[u8]] = &[
    b"\"",
    b"{",
    b"}",
    b"[",
    b"]",
    b",",
    b":",
    b"null",
    b"-1",
    b"0",
    b"4294967295",
    b"18446744073709551615",
    b"1e39",
    b"-0.0",
    b"\"children\": [0], ",
    b"\"mode\": 5, ",
    b"\"mode\": 0, ",
    b"\"byteStride\": 4, ",
    b"\"byteOffset\": 65536, ",
    b"\"normalized\": true, ",
    b"\"componentType\": 5121, ",
    b"\"type\": \"MAT4\", ",
    b"\"matrix\": [0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0], ",
    b"\"sparse\": {\"count\": 2, \"indices\": {\"bufferView\": 0, \"componentType\": 5125}, \"values\": {\"bufferView\": 0}}, ",
    b"\"extensionsRequired\": [\"KHR_draco_mesh_compression\"], ",
    b"\"alphaMode\": \"MASK\", ",
    b"data:application/octet-stream;base64,",
    b"\"camera\": 0, ",
    b"\"yfov\": 1e39, ",
    b"\"znear\": -1, ",
    b"\"outerConeAngle\": 7, ",
    b"\"light\": 4294967295",
    b"\"type\": \"orthographic\", ",
];

/// Seeds: a two-node textured, indexed model with a sparse accessor, a camera and a spot
/// light, as `.gltf` text, and the same as `.glb`.
fn seeds() -> Vec<(Vec<u8>, &'static str)> {
    let mut w = Writer::default();
    let p = w.floats(&[0., 0., 0., 1., 0., 0., 1., 1., 0., 0., 1., 0.], "VEC3", 3);
    let n = w.floats(&[0f32, 0., 1.].repeat(4), "VEC3", 3);
    let t = w.floats(&[0., 0., 1., 0., 1., 1., 0., 1.], "VEC2", 2);
    let c = w.raw(
        &[255, 0, 0, 255, 0, 255, 0, 255, 0, 0, 255, 255, 9, 9, 9, 9],
        write::UNSIGNED_BYTE,
        "VEC4",
        4,
        true,
    );
    let i = w.indices_u16(&[0, 1, 2, 0, 2, 3]);
    let sparse_idx = w.view(&[1, 0, 0, 0]);
    let sparse_val = w.view(&[0, 0, 0, 0, 0, 0, 0, 64, 0, 0, 0, 0]);
    let s = w.accessor_json(&format!(
        "{{\"bufferView\": 0, \"componentType\": 5126, \"type\": \"VEC3\", \"count\": 4, \
         \"sparse\": {{\"count\": 1, \"indices\": {{\"bufferView\": {sparse_idx}, \
         \"componentType\": 5125}}, \"values\": {{\"bufferView\": {sparse_val}}}}}}}"
    ));
    let mut img = std::io::Cursor::new(Vec::new());
    image::RgbaImage::from_pixel(2, 2, image::Rgba([200, 100, 50, 128]))
        .write_to(&mut img, image::ImageFormat::Png)
        .unwrap();
    let img = w.view(&img.into_inner());
    let rest = format!(
        "\"scene\": 0, \"scenes\": [{{\"nodes\": [0, 2]}}], \"nodes\": [\
         {{\"children\": [1], \"mesh\": 0, \"translation\": [1, 2, 3]}}, \
         {{\"mesh\": 1, \"rotation\": [0, 0, 0.7071068, 0.7071068], \"scale\": [1, 2, 1]}}, \
         {{\"camera\": 0, \"translation\": [0, 0, 5], \"extensions\": \
         {{\"KHR_lights_punctual\": {{\"light\": 0}}}}}}], \
         \"cameras\": [{{\"type\": \"perspective\", \"perspective\": {{\"yfov\": 0.8, \
         \"znear\": 0.1}}}}], \"extensionsUsed\": [\"KHR_lights_punctual\"], \"extensions\": \
         {{\"KHR_lights_punctual\": {{\"lights\": [{{\"type\": \"spot\", \"intensity\": 5, \
         \"range\": 9, \"spot\": {{\"innerConeAngle\": 0.2, \"outerConeAngle\": 0.6}}}}]}}}}, \
         \"meshes\": [{{\"primitives\": [{{\"attributes\": {{\"POSITION\": {p}, \"NORMAL\": {n}, \
         \"TEXCOORD_0\": {t}, \"COLOR_0\": {c}}}, \"indices\": {i}, \"material\": 0}}]}}, \
         {{\"primitives\": [{{\"attributes\": {{\"POSITION\": {s}}}, \"mode\": 5}}]}}], \
         \"materials\": [{{\"alphaMode\": \"MASK\", \"pbrMetallicRoughness\": \
         {{\"baseColorTexture\": {{\"index\": 0, \"extensions\": {{\"KHR_texture_transform\": \
         {{\"offset\": [0.5, 0], \"rotation\": 1, \"scale\": [2, 2]}}}}}}}}}}], \
         \"textures\": [{{\"source\": 0}}], \"images\": [{{\"bufferView\": {img}, \
         \"mimeType\": \"image/png\"}}], "
    );
    vec![
        (w.json(None, &rest).into_bytes(), "f.gltf"),
        (w.glb(&w.json(Some(""), &rest)), "f.glb"),
    ]
}

#[test]
fn the_seeds_load() {
    for (bytes, name) in seeds() {
        let dir = TempDir::new("gltf-seed");
        let path = dir.write(name, &bytes);
        let f = load_mesh_file(&path, 1000, MeshNormals::Auto).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(f.parts.len(), 2, "{name}");
        assert!(f.view.broken.is_none(), "{name}: {:?}", f.view.broken);
        assert!(
            f.view.camera.is_some() && f.view.lights.len() == 1,
            "{name}"
        );
        assert!(
            f.parts[0].material.as_ref().unwrap().image.is_some(),
            "{name}"
        );
    }
}

/// `bytes` as a file named `name` must be refused (not loaded, not a panic).
fn refused(name: &str, bytes: &[u8]) -> String {
    let dir = TempDir::new("gltf-bad");
    let path = dir.write(name, bytes);
    let r = must_return_within(describe(bytes), TEXTURE_ALLOC_LIMIT, move || {
        load_mesh_file(&path, 1000, MeshNormals::Auto).map(|f| f.parts.len())
    })
    .unwrap_or_else(|e| panic!("{e}"));
    match r {
        Ok(n) => panic!("{name}: accepted ({n} parts)"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn bad_containers_are_refused() {
    let mut huge_chunk = write::glb(b"{}", b"");
    huge_chunk[12..16].copy_from_slice(&u32::MAX.to_le_bytes());
    let deep = format!(
        "{{\"asset\": {}{}",
        "[".repeat(100_000),
        "]".repeat(100_000)
    );
    let cases: Vec<(&str, Vec<u8>, &str)> = vec![
        ("empty.glb", b"glTF".to_vec(), "binary glTF"),
        ("huge.glb", huge_chunk, "binary glTF"),
        ("empty.gltf", Vec::new(), "not a glTF 2.0 file"),
        ("object.gltf", b"{}".to_vec(), "not a glTF 2.0 file"),
        ("garbage.gltf", garbage(500), "not a glTF 2.0 file"),
        ("deep.gltf", deep.into_bytes(), "not a glTF 2.0 file"),
    ];
    for (name, bytes, needle) in cases {
        let e = refused(name, &bytes);
        assert!(e.contains(needle), "{name}: {e}");
    }
}

proptest! {
    #![proptest_config(fuzz_config(1500))]

    /// `.gltf` text and `.glb` files under byte mutation, read from disk.
    #[test]
    fn fuzz_gltf_files(seed in 0usize..2, json in any::<bool>(), text in prop::collection::vec(mutation(GLTF_TOKENS), 1..12), binary in prop::collection::vec(mutation(BINARY_TOKENS), 1..12)) {
        let (bytes, name) = &seeds()[seed];
        let bytes = apply(bytes, if json { &text } else { &binary });
        let dir = TempDir::new("gltf");
        let path = dir.write(name, &bytes);
        let r = must_return_within(describe(&bytes), TEXTURE_ALLOC_LIMIT, move || {
            load_mesh_file(&path, 100_000, MeshNormals::Auto).map(|f| f.parts.len())
        });
        prop_assert!(r.is_ok(), "{}", r.err().unwrap_or_default());
    }
}

proptest! {
    #![proptest_config(fuzz_config(500))]

    /// The same mutated files as a scene's object with the file's camera and lights asked
    /// for (`--camera file --lights file`): loading returns without a panic.
    #[test]
    fn fuzz_gltf_cameras_and_lights(seed in 0usize..2, text in prop::collection::vec(mutation(GLTF_TOKENS), 1..12)) {
        let (bytes, name) = &seeds()[seed];
        let bytes = apply(bytes, &text);
        let dir = TempDir::new("gltf-view");
        dir.write(name, &bytes);
        let toml = format!(
            "[import]\ncamera = \"file\"\nlights = \"file\"\n[[object]]\nmesh = \"{name}\"\n"
        );
        let scene = crate::scene::Scene::from_toml_str(
            &toml,
            dir.path(),
            std::path::Path::new("<fuzz>"),
        )
        .unwrap();
        let r = must_return_within(describe(&bytes), TEXTURE_ALLOC_LIMIT, move || {
            crate::scene::load::LoadedScene::load(scene).map(|l| l.scene.lights.len())
        });
        prop_assert!(r.is_ok(), "{}", r.err().unwrap_or_default());
    }
}
