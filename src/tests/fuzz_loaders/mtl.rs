//! Hand-made bad MTL inputs.

use std::path::Path;

use crate::scene::load::LoadedScene;
use crate::scene::mesh::load_obj;
use crate::scene::{Scene, WarningKind};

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

/// Loads an OBJ naming `m.mtl` with `mtl` as its contents: it loads, with a warning of
/// `kind`.
fn mtl_warning(mtl: &[u8], kind: WarningKind) {
    let dir = TempDir::new("mtlwarn");
    dir.write("m.mtl", mtl);
    let obj = dir.write(
        "m.obj",
        b"mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl crate\nf 1 2 3\n",
    );
    let file = load_obj(&obj, 100).unwrap();
    assert!(
        file.warnings.has(kind),
        "{:?}: {kind:?} not in {}",
        String::from_utf8_lossy(mtl),
        file.warnings
    );
}

#[test]
fn mtl_quirks_are_warnings() {
    mtl_warning(b"", WarningKind::UnknownMaterial);
    mtl_warning(&utf16le("newmtl crate\nKd 1 1 1\n"), WarningKind::Utf16Text);
    mtl_warning(
        b"newmtl crate\nmap_Kd -s 2 2 2 t.png\n",
        WarningKind::TextureOptions,
    );
    mtl_warning(b"newmtl crate\nmap_Kd t.png\n", WarningKind::MissingTexture);
    mtl_warning(
        b"newmtl crate\nillum 2\nd 1\n",
        WarningKind::IgnoredStatement,
    );
    mtl_warning(b"newmtl crate\nd 0\n", WarningKind::ConstantDissolveIgnored);
    mtl_warning(
        b"newmtl crate\nTr 1\n",
        WarningKind::ConstantDissolveIgnored,
    );
    mtl_warning(
        b"newmtl\nKd 1 0 0\nnewmtl crate\n",
        WarningKind::UnnamedMaterial,
    );
}

#[test]
fn mtl_bad_inputs_are_clear_errors() {
    mtl_error(b"newmtl crate\nKd 1 1", "Kd needs r g b");
    mtl_error(b"newmtl crate\nKd", "Kd needs r g b");
    mtl_error(b"newmtl crate\nNs nan\n", "not finite");
    mtl_error(b"newmtl crate\nKs 1e308 0 0\n", "not finite");
    mtl_error(b"newmtl crate\nNs 1 2\n", "Ns needs one number");
    mtl_error(b"newmtl crate\nd 1 2\n", "d needs one number");
    mtl_error(b"newmtl crate\nTr nan\n", "not finite");
    mtl_error(b"Kd 1 1 1\nnewmtl crate\n", "before any newmtl");
    mtl_error(&garbage(2000), "binary data");
}

#[test]
fn mtl_values_out_of_range_and_missing_textures_fail_at_scene_load() {
    let dir = TempDir::new("mtlscene");
    let obj = b"mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl m\nf 1 2 3\n";
    for (mtl, needle) in [
        (&b"newmtl m\nKd -1 0 0\n"[..], "Kd must be finite and >= 0"),
        (b"newmtl m\nNs -5\n", "shininess"),
        (b"newmtl m\nmap_Kd broken.png\n", "broken.png"),
    ] {
        dir.write("broken.png", b"\x89PNG\r\n\x1a\nnot really");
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
