//! Hand-made bad MTL inputs.

use std::path::Path;

use crate::scene::Scene;
use crate::scene::load::LoadedScene;
use crate::scene::mesh::load_obj;

use super::common::TempDir;
use super::inputs::{garbage, utf16le};

/// Loads an OBJ naming `m.mtl` with `mtl` as its contents; the error must contain `needle`.
fn mtl_error(mtl: &[u8], needle: &str) {
    let dir = TempDir::new("mtlbad");
    dir.write("m.mtl", mtl);
    let obj = dir.write(
        "m.obj",
        b"mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl crate\nf 1 2 3\n",
    );
    let e = load_obj(&obj, 100).unwrap_err().to_string();
    assert!(
        e.contains(needle),
        "{:?}: {e}",
        String::from_utf8_lossy(mtl)
    );
}

#[test]
fn mtl_bad_inputs_are_clear_errors() {
    mtl_error(b"", "no mtllib before this line defines that material");
    mtl_error(b"newmtl crate\nKd 1 1", "Kd needs r g b");
    mtl_error(b"newmtl crate\nKd", "Kd needs r g b");
    mtl_error(b"newmtl crate\nNs nan\n", "not finite");
    mtl_error(b"newmtl crate\nKs 1e308 0 0\n", "not finite");
    mtl_error(b"newmtl crate\nNs 1 2\n", "Ns needs one number");
    mtl_error(b"Kd 1 1 1\nnewmtl crate\n", "before any newmtl");
    mtl_error(&garbage(2000), "not UTF-8");
    mtl_error(&utf16le("newmtl crate\nKd 1 1 1\n"), "not UTF-8");
    mtl_error(b"newmtl crate\nmap_Kd -s 2 2 2 t.png\n", "not supported");
}

#[test]
fn mtl_values_out_of_range_and_missing_textures_fail_at_scene_load() {
    let dir = TempDir::new("mtlscene");
    let obj = b"mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl m\nf 1 2 3\n";
    for (mtl, needle) in [
        (&b"newmtl m\nKd -1 0 0\n"[..], "Kd must be finite and >= 0"),
        (b"newmtl m\nNs -5\n", "shininess"),
        (b"newmtl m\nmap_Kd missing.png\n", "missing.png"),
    ] {
        dir.write("m.mtl", mtl);
        dir.write("m.obj", obj);
        let scene = Scene::from_toml_str(
            "[[object]]\nmesh = \"m.obj\"\n",
            dir.path(),
            Path::new("mtl scene"),
        )
        .unwrap();
        let e = LoadedScene::load(scene).unwrap_err().to_string();
        assert!(
            e.contains(needle),
            "{:?}: {e}",
            String::from_utf8_lossy(mtl)
        );
    }
}
