//! Turntables: the pipelined and the plain one write the same frames (the commands' end to
//! end tests are in `tests/bench.rs`).

use std::path::PathBuf;

use crate::backend::opengl::Renderer;
use crate::backend::opengl::turntable::{Sink, Turntable, frame_path};
use crate::gl::DeviceSelector;
use crate::scene::Scene;
use crate::scene::load::LoadedScene;

fn temp_dir(tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("blinn-phong-bench-{}-{tag}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn pipelined_and_plain_turntables_write_the_same_frames() {
    let dir = temp_dir("same");
    let mut scene = Scene::bundled_default();
    scene.output.width = 96;
    scene.output.height = 72;
    let loaded = LoadedScene::load(scene).unwrap();
    let mut r = Renderer::new(&DeviceSelector::Auto).unwrap();
    let frames = 5;
    let a = Sink::Pngs(dir.join("a.png"));
    let b = Sink::Pngs(dir.join("b.png"));
    let mut piped = Turntable::pipelined(frames);
    piped.in_flight = 2;
    crate::backend::opengl::turntable::run(&mut r, &loaded, &a, &piped).unwrap();
    crate::backend::opengl::turntable::run(&mut r, &loaded, &b, &Turntable::plain(frames)).unwrap();
    let mut distinct = std::collections::HashSet::new();
    for i in 0..frames {
        let x = std::fs::read(frame_path(&dir.join("a.png"), i)).unwrap();
        let y = std::fs::read(frame_path(&dir.join("b.png"), i)).unwrap();
        assert_eq!(x, y, "frame {i}");
        distinct.insert(x);
    }
    assert_eq!(distinct.len(), frames, "every frame turned");
    let _ = std::fs::remove_dir_all(&dir);
}
