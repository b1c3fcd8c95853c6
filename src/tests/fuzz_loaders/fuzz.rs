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

/// Found by `fuzz_stl_and_ply_files`: a binary PLY whose header gives an element a count in
/// the billions and no properties read that many rows of nothing, growing a vector until
/// the machine ran out of memory (a 150-byte file took 24 GB). Each now returns at once.
#[test]
fn ply_elements_without_properties_are_not_read_row_by_row() {
    let dir = TempDir::new("ply-empty-rows");
    let data: Vec<u8> = [0.0f32, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0]
        .iter()
        .flat_map(|f| f.to_le_bytes())
        .chain([3u8])
        .chain([0i32, 1, 2].iter().flat_map(|i| i.to_le_bytes()))
        .collect();
    let xyz = "property float x\nproperty float y\nproperty float z\n";
    let face = "element face 1\nproperty list uchar int vertex_indices\n";
    for (name, elements, expect) in [
        (
            "vertex.ply",
            format!("element vertex 1000000000\n{face}"),
            Err("1000000000 vertices have no properties"),
        ),
        (
            "junk.ply",
            format!("element vertex 3\n{xyz}element junk 4000000000\n{face}"),
            Ok(1),
        ),
        (
            "junk-ascii.ply",
            format!("element vertex 3\n{xyz}element junk 4000000000\n{face}"),
            Ok(1),
        ),
    ] {
        let ascii = name.contains("ascii");
        let mut bytes = format!(
            "ply\nformat {} 1.0\n{elements}end_header\n",
            if ascii {
                "ascii"
            } else {
                "binary_little_endian"
            }
        )
        .into_bytes();
        if ascii {
            bytes.extend_from_slice(b"0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
        } else {
            bytes.extend_from_slice(&data);
        }
        let path = dir.write(name, &bytes);
        let r = must_return(describe(&bytes), move || {
            load_mesh_file(&path, 100, MeshNormals::File)
                .map(|f| f.parts[0].mesh.triangle_count())
                .map_err(|e| e.to_string())
        });
        match (r, expect) {
            (Ok(Ok(n)), Ok(want)) => assert_eq!(n, want, "{name}"),
            (Ok(Err(e)), Err(want)) => assert!(e.contains(want), "{name}: {e}"),
            (r, _) => panic!("{name}: {r:?}"),
        }
    }
}
