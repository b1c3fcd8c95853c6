//! Criterion benchmarks of the hot paths, through the public API: a frame of each of the
//! six combinations (clear, draw, glFinish), the f64 reference renderer, loading the bundled
//! scene (the bunny's OBJ), and upload. `BLINN_PHONG_BENCH_QUICK=1` shrinks images and
//! sample counts (CI).

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};

use blinn_phong::{
    Backend, Backends, ColorFormat, DeviceSelector, LoadedScene, ReflectionModel, Renderer, Scene,
    ShadingModel,
};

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

/// The six combinations, in the order of `blinn-phong bench`.
fn six_combinations() -> impl Iterator<Item = (ShadingModel, ReflectionModel)> {
    [ReflectionModel::Phong, ReflectionModel::BlinnPhong]
        .into_iter()
        .flat_map(|r| {
            [
                ShadingModel::Flat,
                ShadingModel::Gouraud,
                ShadingModel::Phong,
            ]
            .map(|s| (s, r))
        })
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
    let mut backends = Backends::new(DeviceSelector::Auto);
    c.bench_function(
        &format!("reference renderer bunny {}x{}", size.0, size.1),
        |b| b.iter(|| black_box(backends.render(Backend::Reference, &loaded).unwrap())),
    );
}

fn load_and_upload(c: &mut Criterion) {
    c.bench_function("scene load (bundled bunny: OBJ, materials)", |b| {
        b.iter(|| black_box(LoadedScene::load(black_box(Scene::bundled_default())).unwrap()))
    });
    let mut r = Renderer::new(&DeviceSelector::Auto).expect("an OpenGL context");
    let loaded = LoadedScene::load(bunny(frame_size())).unwrap();
    c.bench_function("upload (bunny: buffers, framebuffer)", |b| {
        b.iter(|| black_box(r.upload(&loaded, ColorFormat::Rgba8).unwrap()))
    });
}

criterion_group! {
    name = hot_paths;
    config = config();
    targets = frames, reference, load_and_upload
}
criterion_main!(hot_paths);
