//! Shared resources within one scene: a texture that many parts use is decoded and uploaded
//! once; parts drawn alike are one draw, and that draw gives the picture of one draw per
//! part (`crate::scene::load::merge`).

use std::fmt::Write as _;
use std::sync::Arc;

use crate::backend::{Backend, Backends};
use crate::scene::Scene;
use crate::scene::load::LoadedScene;
use crate::scene::load::merge::MERGE;

use super::common::{TempDir, device, max_abs_diff, renderer};

/// An OBJ of `groups` small textured boxes on a grid, each its own `g` group, cycling
/// through materials `a`, `b` and `c` of an MTL whose three materials all name the same
/// texture: `a` and `c` by different spellings of its path, `b` with another colour.
/// The boxes stand at different depths and hide one another on screen (depth decides
/// between parts of one material) but do not intersect: where two triangles tie in depth,
/// draw order decides, and that is the one thing merging may change.
fn many_groups(dir: &TempDir, groups: usize) -> std::path::PathBuf {
    let mut png = image::RgbaImage::new(4, 4);
    for (x, y, p) in png.enumerate_pixels_mut() {
        *p = image::Rgba([60 * x as u8 + 40, 60 * y as u8 + 40, 200, 255]);
    }
    png.save(dir.join("wood.png")).unwrap();
    std::fs::create_dir_all(dir.join("sub")).unwrap();
    dir.write(
        "boxes.mtl",
        "newmtl a\nKd 1 1 1\nmap_Kd wood.png\n\
         newmtl b\nKd 0.5 0.8 0.5\nmap_Kd wood.png\n\
         newmtl c\nKd 1 1 1\nmap_Kd sub/../wood.png\n",
    );
    let mut obj = String::from("mtllib boxes.mtl\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n");
    // The six faces of a unit box as corner bit patterns, counter-clockwise from outside.
    let faces = [
        [1, 3, 7, 5],
        [0, 4, 6, 2],
        [2, 6, 7, 3],
        [0, 1, 5, 4],
        [4, 5, 7, 6],
        [0, 2, 3, 1],
    ];
    for g in 0..groups {
        let (gx, gy) = ((g % 8) as f64, (g / 8) as f64);
        let z = 0.3 * ((g * 7) % 5) as f64;
        for c in 0..8 {
            let bit = |b: usize| f64::from(u8::from(c & b != 0));
            let (x, y, zz) = (gx * 1.2 + bit(1), gy * 1.2 + bit(2), z + bit(4));
            writeln!(obj, "v {x} {y} {zz}").unwrap();
        }
        writeln!(obj, "g box{g}\nusemtl {}", ["a", "b", "c"][g % 3]).unwrap();
        for f in faces {
            let v = |k: usize| 8 * g + f[k] + 1;
            writeln!(obj, "f {}/1 {}/2 {}/3 {}/4", v(0), v(1), v(2), v(3)).unwrap();
        }
    }
    dir.write("boxes.obj", obj)
}

/// The boxes under a fixed camera and light (a fitted camera is fitted to the objects,
/// which merging changes: the comparison must not move the camera).
fn scene_of(obj: &std::path::Path) -> Scene {
    super::common::scene(&format!(
        "[output]\nwidth = 160\nheight = 120\n\
         [camera]\neye = [3.0, 2.5, 12.0]\ntarget = [3.0, 2.5, 0.0]\nfovy_deg = 45.0\n\
         [[light]]\nposition = [6.0, 8.0, 10.0]\n\
         [[object]]\nmesh = {:?}\nrotate_deg = [-20.0, 15.0, 0.0]\n",
        obj.display().to_string()
    ))
}

fn load(scene: Scene, merge: bool) -> LoadedScene {
    MERGE.set(merge);
    let loaded = LoadedScene::load(scene);
    MERGE.set(true);
    loaded.unwrap()
}

#[test]
fn a_texture_used_by_many_parts_is_decoded_and_uploaded_once() {
    let dir = TempDir::new("shared-texture");
    let obj = many_groups(&dir, 60);
    let loaded = load(scene_of(&obj), false);
    assert_eq!(
        loaded.times.textures_decoded, 1,
        "60 parts over three materials naming one file decode it once"
    );
    assert_eq!(loaded.objects.len(), 60);
    let first = loaded.objects[0].texture.clone().expect("textured");
    for o in &loaded.objects {
        assert!(
            Arc::ptr_eq(o.texture.as_ref().unwrap(), &first),
            "{}",
            o.label
        );
    }
    let mut gl = renderer();
    let _gpu = gl
        .upload(&loaded, crate::gl::ColorFormat::Rgba8)
        .expect("upload");
    assert_eq!(gl.upload_times().textures_uploaded, 1);
}

#[test]
fn a_batch_decodes_a_texture_once_for_all_its_scenes() {
    let dir = TempDir::new("batch-texture");
    let obj = many_groups(&dir, 12);
    let cache = crate::scene::load::LoadCache::default();
    let first = LoadedScene::load_cached(scene_of(&obj), &cache).unwrap();
    let second = LoadedScene::load_cached(scene_of(&obj), &cache).unwrap();
    assert_eq!(
        (first.times.textures_decoded, second.times.textures_decoded),
        (1, 0)
    );
    let (a, b) = (&first.objects[0], &second.objects[0]);
    assert!(Arc::ptr_eq(
        a.texture.as_ref().unwrap(),
        b.texture.as_ref().unwrap()
    ));
}

#[test]
fn parts_of_one_material_are_one_object() {
    let dir = TempDir::new("merged-parts");
    let obj = many_groups(&dir, 60);
    let loaded = load(scene_of(&obj), true);
    // a and c differ only in how the texture's path is spelled: the material says which
    // file, so they stay apart; every b is one object.
    let labels: Vec<&str> = loaded.objects.iter().map(|o| o.label.as_str()).collect();
    assert_eq!(
        labels,
        [
            "boxes.obj:box0 and 19 more parts",
            "boxes.obj:box1 and 19 more parts",
            "boxes.obj:box2 and 19 more parts",
        ]
    );
    assert_eq!(loaded.triangle_count(), 60 * 12);
}

#[test]
fn the_merged_draw_gives_the_image_of_one_draw_per_part() {
    let dir = TempDir::new("merged-draw");
    let obj = many_groups(&dir, 60);
    let merged = load(scene_of(&obj), true);
    let parts = load(scene_of(&obj), false);
    assert_eq!((merged.objects.len(), parts.objects.len()), (3, 60));
    let mut backends = Backends::new(device());
    // The fixed-function pipeline shades per vertex only.
    let gouraud = |l: &LoadedScene| {
        let mut s = l.scene.clone();
        s.render.shading = crate::ShadingModel::Gouraud;
        l.with_scene(s)
    };
    let runs = [
        (
            Backend::Gl,
            merged.with_scene(merged.scene.clone()),
            parts.with_scene(parts.scene.clone()),
        ),
        (
            Backend::Reference,
            merged.with_scene(merged.scene.clone()),
            parts.with_scene(parts.scene.clone()),
        ),
        (Backend::Legacy, gouraud(&merged), gouraud(&parts)),
    ];
    for (backend, merged, parts) in runs {
        let a = backends.render(backend, &merged).unwrap();
        let b = backends.render(backend, &parts).unwrap();
        let lit = a.pixels().filter(|p| p.0[..3] != [0, 0, 0]).count();
        assert!(lit > 2000, "{backend:?}: the boxes cover only {lit} pixels");
        if max_abs_diff(&a, &b) != 0 {
            super::common::fail(
                &format!("merged-draw-{backend:?}"),
                &a,
                Some(&b),
                &format!(
                    "{backend:?}: merged and per-part draws differ in {} pixels, by up to {}",
                    super::common::count_over(&a, &b, 0),
                    max_abs_diff(&a, &b)
                ),
            );
        }
    }
}
