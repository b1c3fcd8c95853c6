//! Byte mutation of real inputs (the bundled assets and small seeds), per loader: every
//! input returns, in time, without a large allocation.

use crate::scene::Scene;
use crate::scene::mesh::{MeshNormals, load_mesh_file, load_obj, load_obj_str, load_texture};
use proptest::prelude::*;

use super::common::TempDir;
use super::inputs::{
    BINARY_TOKENS, MESH_TOKENS, TEXT_TOKENS, apply, asset, fix_png_crcs, fuzz_config, mutation,
    obj_seeds, scene_seeds, texture_seeds,
};
use super::watch::{TEXTURE_ALLOC_LIMIT, describe, must_return, must_return_within};

proptest! {
    #![proptest_config(fuzz_config(5000))]

    /// OBJ text (in memory) under byte mutation.
    #[test]
    fn fuzz_obj_text(seed in 0usize..4, mutations in prop::collection::vec(mutation(TEXT_TOKENS), 1..12)) {
        let bytes = apply(&obj_seeds()[seed], &mutations);
        let text = String::from_utf8_lossy(&bytes).into_owned();
        let r = must_return(describe(&bytes), move || {
            load_obj_str("fuzz.obj", &text, 100_000).map(|f| f.parts.len())
        });
        prop_assert!(r.is_ok(), "{}", r.err().unwrap_or_default());
    }
}

proptest! {
    #![proptest_config(fuzz_config(1500))]

    /// An OBJ file naming a mutated MTL file (the crate's), loaded from disk.
    #[test]
    fn fuzz_mtl_file(mutations in prop::collection::vec(mutation(TEXT_TOKENS), 1..12)) {
        let mtl = apply(&asset("assets/models/crate.mtl"), &mutations);
        let dir = TempDir::new("mtl");
        dir.write("m.mtl", &mtl);
        let obj = dir.write("m.obj", b"mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl crate\nf 1 2 3\n");
        let r = must_return(describe(&mtl), move || load_obj(&obj, 1000).map(|f| f.parts.len()));
        prop_assert!(r.is_ok(), "{}", r.err().unwrap_or_default());
    }

    /// OBJ files under byte mutation, read from disk (invalid UTF-8 included).
    #[test]
    fn fuzz_obj_file(seed in 0usize..4, mutations in prop::collection::vec(mutation(TEXT_TOKENS), 1..12)) {
        let bytes = apply(&obj_seeds()[seed], &mutations);
        let dir = TempDir::new("obj");
        let path = dir.write("f.obj", &bytes);
        let r = must_return(describe(&bytes), move || load_obj(&path, 100_000).map(|f| f.parts.len()));
        prop_assert!(r.is_ok(), "{}", r.err().unwrap_or_default());
    }
}

/// The STL and PLY seeds: a few triangles of the formats test's sphere in each encoding.
fn mesh_seeds() -> Vec<Vec<u8>> {
    use crate::tests::formats::{ply, stl_ascii, stl_binary, triangles};
    let tris = &triangles()[..6];
    vec![
        stl_binary(tris),
        stl_ascii(tris),
        ply(tris, "ascii"),
        ply(tris, "binary_little_endian"),
        ply(tris, "binary_big_endian"),
    ]
}

proptest! {
    #![proptest_config(fuzz_config(1500))]

    /// STL (binary, ASCII) and PLY (ASCII, binary LE and BE) files under byte mutation,
    /// read from disk with the format found from the content.
    #[test]
    fn fuzz_stl_and_ply_files(seed in 0usize..5, text in any::<bool>(), mutations in prop::collection::vec(mutation(MESH_TOKENS), 1..12), binary in prop::collection::vec(mutation(BINARY_TOKENS), 1..12)) {
        let bytes = apply(&mesh_seeds()[seed], if text { &mutations } else { &binary });
        let dir = TempDir::new("mesh");
        let path = dir.write("f.mesh", &bytes);
        let r = must_return(describe(&bytes), move || {
            load_mesh_file(&path, 100_000, MeshNormals::File).map(|f| f.parts.len())
        });
        prop_assert!(r.is_ok(), "{}", r.err().unwrap_or_default());
    }
}

proptest! {
    #![proptest_config(fuzz_config(2000))]

    /// PNG and JPEG textures under byte mutation; half of the PNGs get their chunk CRCs
    /// fixed so that the mutation reaches the decoder.
    #[test]
    fn fuzz_texture(
        seed in 0usize..2,
        fix_crc in any::<bool>(),
        mutations in prop::collection::vec(mutation(BINARY_TOKENS), 1..8),
    ) {
        let mut bytes = apply(&texture_seeds()[seed], &mutations);
        if fix_crc {
            fix_png_crcs(&mut bytes);
        }
        let dir = TempDir::new("tex");
        let path = dir.write(if seed == 0 { "t.png" } else { "t.jpg" }, &bytes);
        let r = must_return_within(format!("{} bytes of image", bytes.len()), TEXTURE_ALLOC_LIMIT, move || {
            load_texture(&path).map(|t| t.dimensions())
        });
        prop_assert!(r.is_ok(), "{}: {:?}", r.err().unwrap_or_default(), &bytes[..bytes.len().min(64)]);
    }
}

proptest! {
    #![proptest_config(fuzz_config(3000))]

    /// Scene files (TOML) under byte mutation, read from disk (parse and validation; the
    /// files they name are the other loaders' business).
    #[test]
    fn fuzz_scene_file(seed in 0usize..13, mutations in prop::collection::vec(mutation(TEXT_TOKENS), 1..12)) {
        let seeds = scene_seeds();
        let bytes = apply(&seeds[seed % seeds.len()], &mutations);
        let dir = TempDir::new("scene");
        let path = dir.write("s.toml", &bytes);
        let r = must_return(describe(&bytes), move || Scene::load(&path).map(|s| s.objects.len()));
        prop_assert!(r.is_ok(), "{}", r.err().unwrap_or_default());
    }
}
