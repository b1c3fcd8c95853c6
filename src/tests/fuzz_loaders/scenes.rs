//! Hand-made bad scene files, and the triangle limit on primitives.

use std::path::Path;

use crate::scene::Scene;
use crate::scene::load::{DEFAULT_MAX_TRIANGLES, LoadedScene};

use super::common::{ROOT, TempDir};
use super::inputs::{garbage, utf16le};

/// `Scene::load` of `bytes` must fail with an error containing `needle`.
fn scene_error(bytes: &[u8], needle: &str) {
    let dir = TempDir::new("scenebad");
    let path = dir.write("s.toml", bytes);
    let e = Scene::load(&path).unwrap_err().to_string();
    assert!(
        e.contains("s.toml") && e.contains(needle),
        "{:?}: {e}",
        String::from_utf8_lossy(&bytes[..bytes.len().min(200)])
    );
}

#[test]
fn scene_bad_inputs_are_clear_errors() {
    scene_error(b"", "at least one [[object]]");
    scene_error(b"[[object]]\nprimitive = \"sph", "line 2");
    scene_error(&garbage(3000), "not valid UTF-8");
    scene_error(
        &utf16le("[[object]]\nprimitive = \"cube\"\n"),
        "not valid UTF-8",
    );
    let cube = "[[object]]\nprimitive = \"cube\"\n";
    scene_error(
        format!("[camera]\neye = [nan, 0.0, 3.0]\n{cube}").as_bytes(),
        "camera.eye",
    );
    scene_error(
        format!("[camera]\neye = [1e308, 0.0, 3.0]\n{cube}").as_bytes(),
        "camera.eye",
    );
    scene_error(
        format!("[camera]\nfar = inf\n{cube}").as_bytes(),
        "camera.far",
    );
    scene_error(
        b"[[object]]\nprimitive = \"sphere\"\nsegments = 4294967296\n",
        "expected u32",
    );
    scene_error(
        b"[[object]]\nprimitive = \"sphere\"\nsegments = 4097\n",
        "segments",
    );
    scene_error(
        format!("[output]\nwidth = 16385\n{cube}").as_bytes(),
        "output.width",
    );
    let mut lights = String::new();
    for _ in 0..9 {
        lights.push_str("[[light]]\n");
    }
    scene_error(format!("{lights}{cube}").as_bytes(), "1 to 8 lights");
    // Deeply nested arrays: an error, not a stack overflow.
    let deep = format!("x = {}{}\n", "[".repeat(100_000), "]".repeat(100_000));
    scene_error(deep.as_bytes(), "line 1");
    // Over the 16 MiB limit for text files: refused without being read.
    let dir = TempDir::new("scenehuge");
    let path = dir.join("huge.toml");
    std::fs::File::create(&path)
        .unwrap()
        .set_len(crate::files::MAX_TEXT_FILE_BYTES + 1)
        .unwrap();
    let e = Scene::load(&path).unwrap_err().to_string();
    assert!(e.contains("exceed the limit"), "{e}");
}

/// A scene file of a few lines must not make the loader build more triangles than the
/// limit OBJ files are held to ([`DEFAULT_MAX_TRIANGLES`]): three spheres of 2048 x 2046
/// are 25 million triangles (about 700 MB).
///
/// (src/scene/load/ counts every object against one budget, and checks a primitive's count
/// from its parameters before building it.)
#[test]
fn scene_primitives_are_held_to_the_triangle_limit() {
    let object = "[[object]]\nprimitive = \"sphere\"\nsegments = 2048\nrings = 2046\n";
    let text = object.repeat(3);
    let scene = match Scene::from_toml_str(&text, Path::new(ROOT), Path::new("many spheres")) {
        Ok(scene) => scene,
        Err(_) => return, // refused by validation: fine
    };
    let expected = 3 * 2048 * (2 * 2046 - 2);
    assert!(expected > DEFAULT_MAX_TRIANGLES);
    match LoadedScene::load(scene) {
        Err(e) => assert!(e.to_string().contains("limit"), "{e}"),
        Ok(loaded) => panic!(
            "a 3-object scene file loaded {} triangles, over the limit of {DEFAULT_MAX_TRIANGLES}",
            loaded.triangle_count()
        ),
    }
}

/// `[limits] max_triangles` lowers or raises the budget; a refusal names both numbers, for
/// a primitive and for a mesh file.
#[test]
fn the_triangle_limit_is_a_scene_key() {
    let sphere = "[[object]]\nprimitive = \"sphere\"\nsegments = 64\nrings = 32\n";
    let load = |text: &str| {
        let scene = Scene::from_toml_str(text, Path::new(ROOT), Path::new("limits")).unwrap();
        LoadedScene::load(scene).map(|l| l.triangle_count())
    };
    let e = load(&format!("[limits]\nmax_triangles = 1000\n{sphere}"))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("3968 triangles exceed the limit of 1000") && e.contains("max_triangles"),
        "{e}"
    );
    assert_eq!(
        load(&format!("[limits]\nmax_triangles = 3968\n{sphere}")).unwrap(),
        3968
    );
    let dir = TempDir::new("limits");
    let obj = dir.write("two.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n");
    let mesh = format!(
        "[limits]\nmax_triangles = 1\n[[object]]\nmesh = {:?}\n",
        obj.display().to_string()
    );
    let e = load(&mesh).unwrap_err().to_string();
    assert!(e.contains("2 triangles exceed the limit of 1"), "{e}");
    for bad in ["0", "200000001"] {
        let text = format!("[limits]\nmax_triangles = {bad}\n{sphere}");
        let e = Scene::from_toml_str(&text, Path::new(ROOT), Path::new("limits")).unwrap_err();
        assert!(e.to_string().contains("limits.max_triangles"), "{e}");
    }
}
