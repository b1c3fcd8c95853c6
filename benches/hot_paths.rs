//! Criterion benchmarks of the hot paths: a frame of each of the six combinations (clear,
//! draw, glFinish), the f64 reference renderer, OBJ loading, upload, and the CPU-side
//! normal matrix. `BLINN_PHONG_BENCH_QUICK=1` shrinks images and sample counts (CI).

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};

use blinn_phong::backend::opengl::Renderer;
use blinn_phong::gl::{ColorFormat, DeviceSelector};
use blinn_phong::lab::bench::six_combinations;
use blinn_phong::scene::Scene;
use blinn_phong::scene::load::LoadedScene;

const BUNNY_OBJ: &str = include_str!("../assets/models/bunny.obj");

fn quick() -> bool {
    std::env::var_os("BLINN_PHONG_BENCH_QUICK").is_some_and(|v| v != "0")
}

fn config() -> Criterion {
    let c = Criterion::default();
    if quick() {
        c.sample_size(10)
            .warm_up_time(Duration::from_millis(50))
            .measurement_time(Duration::from_millis(200))
    } else {
        c.sample_size(30).measurement_time(Duration::from_secs(2))
    }
}

fn bunny(size: (u32, u32)) -> Scene {
    let mut s = Scene::bundled_default();
    s.output.width = size.0;
    s.output.height = size.1;
    s
}

fn frame_size() -> (u32, u32) {
    if quick() { (128, 96) } else { (1024, 768) }
}

fn frames(c: &mut Criterion) {
    let mut r = Renderer::new(&DeviceSelector::Auto).expect("an OpenGL context");
    let (w, h) = frame_size();
    let mut group = c.benchmark_group(format!("frame bunny {w}x{h}"));
    for (shading, reflection) in six_combinations() {
        let mut s = bunny((w, h));
        s.render.shading = shading;
        s.render.reflection = reflection;
        let loaded = LoadedScene::load(s).unwrap();
        let gpu = r.upload(&loaded, ColorFormat::Rgba8).unwrap();
        group.bench_function(format!("{shading} {reflection}"), |b| {
            b.iter(|| {
                r.draw(&gpu).unwrap();
                r.finish();
            })
        });
    }
    group.finish();
}

fn reference(c: &mut Criterion) {
    let size = if quick() { (64, 48) } else { (256, 192) };
    let loaded = LoadedScene::load(bunny(size)).unwrap();
    c.bench_function(
        &format!("reference renderer bunny {}x{}", size.0, size.1),
        |b| b.iter(|| black_box(blinn_phong::backend::reference::render(&loaded).unwrap())),
    );
}

fn load_and_upload(c: &mut Criterion) {
    c.bench_function("OBJ load (bundled bunny)", |b| {
        b.iter(|| {
            black_box(
                blinn_phong::scene::mesh::load_obj_str("bunny", black_box(BUNNY_OBJ), 20_000_000)
                    .unwrap(),
            )
        })
    });
    let mut r = Renderer::new(&DeviceSelector::Auto).expect("an OpenGL context");
    let loaded = LoadedScene::load(bunny(frame_size())).unwrap();
    c.bench_function("upload (bunny: buffers, framebuffer)", |b| {
        b.iter(|| black_box(r.upload(&loaded, ColorFormat::Rgba8).unwrap()))
    });
}

fn normal_matrix(c: &mut Criterion) {
    let m = glam::DMat4::from_scale_rotation_translation(
        glam::DVec3::splat(1.5),
        glam::DQuat::from_euler(glam::EulerRot::XYZ, 0.3, 0.5, 0.7),
        glam::DVec3::ONE,
    );
    c.bench_function("normal_matrix (rotation x uniform scale)", |b| {
        b.iter(|| black_box(blinn_phong::scene::frame::normal_matrix(black_box(&m))))
    });
    c.bench_function("uniform-scale test + M / s^2 (the skip not taken)", |b| {
        b.iter(|| {
            let m3 = glam::DMat3::from_mat4(*black_box(&m));
            black_box(blinn_phong::scene::skip::uniform_scale(&m3).map(|s| m3 * (1.0 / (s * s))))
        })
    });
}

criterion_group! {
    name = hot_paths;
    config = config();
    targets = frames, reference, load_and_upload, normal_matrix
}
criterion_main!(hot_paths);
