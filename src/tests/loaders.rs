//! Real exporters' quirks, rendered: each quirky file draws its polygon where the geometry
//! says it is (the coverage of every pixel whose centre is clearly inside or outside the
//! polygon, from a ray through that centre), not only loads.

use glam::{DVec2, DVec3};

use super::common::{Camera, TempDir, coverage, device, ray_plane};
use crate::backend::{Backend, Backends};
use crate::scene::load::LoadedScene;
use crate::scene::{Scene, WarningKind};

const SIZE: u32 = 48;
const BACKGROUND: [u8; 3] = [64, 128, 255];

/// A scene of 48x48 pixels drawing `mesh` (a path in `dir`) in front of the default
/// camera, bright (ambient 1) on a (0.25, 0.5, 1) background.
fn scene(dir: &TempDir, mesh: &str, extra: &str) -> Scene {
    let toml = format!(
        "[output]\nwidth = {SIZE}\nheight = {SIZE}\nbackground = [0.25, 0.5, 1.0]\n{extra}\n\
         [[light]]\nambient = [1.0, 1.0, 1.0]\n\
         [[object]]\nmesh = \"{mesh}\"\n[object.material]\nambient = [1.0, 0.0, 0.0]\n"
    );
    Scene::from_toml_str(&toml, dir.path(), std::path::Path::new("<quirk scene>"))
        .unwrap_or_else(|e| panic!("{e}\n{toml}"))
}

/// Whether `p` is inside the polygon `poly` (even-odd rule), and its distance to the
/// nearest edge.
fn inside(poly: &[DVec2], p: DVec2) -> (bool, f64) {
    let mut inside = false;
    let mut dist = f64::INFINITY;
    for i in 0..poly.len() {
        let (a, b) = (poly[i], poly[(i + 1) % poly.len()]);
        if (a.y > p.y) != (b.y > p.y) && p.x < a.x + (p.y - a.y) / (b.y - a.y) * (b.x - a.x) {
            inside = !inside;
        }
        let t = ((p - a).dot(b - a) / (b - a).length_squared()).clamp(0.0, 1.0);
        dist = dist.min((a + (b - a) * t - p).length());
    }
    (inside, dist)
}

/// Renders `scene` with `backend` and checks that the pixels drawn are those whose
/// centre's ray meets the plane z = 0 inside `poly`, except within 1.5 pixels of an edge.
fn assert_covers(scene: Scene, poly: &[DVec2], backend: Backend, what: &str) {
    let camera = Camera::of(&scene);
    let loaded = LoadedScene::load(scene).unwrap_or_else(|e| panic!("{what}: {e}"));
    let image = Backends::new(device())
        .render(backend, &loaded)
        .unwrap_or_else(|e| panic!("{what}: {e}"));
    let drawn = coverage(&image, BACKGROUND);
    // The size of a pixel on the plane z = 0 (the camera is at distance 3).
    let pixel = 3.0 / camera.focal_px();
    let (mut wrong, mut covered) = (0, 0);
    for j in 0..SIZE {
        for i in 0..SIZE {
            let ray = camera.ray(i, j);
            let hit = ray_plane(camera.eye, ray, DVec3::ZERO, DVec3::Z).expect("the plane");
            let (inn, dist) = inside(poly, hit.truncate());
            let d = drawn[(j * SIZE + i) as usize];
            covered += usize::from(d);
            if dist > 1.5 * pixel && d != inn {
                wrong += 1;
            }
        }
    }
    assert_eq!(
        wrong, 0,
        "{what} ({backend}): {wrong} pixels drawn where the polygon is not or not drawn where it is"
    );
    assert!(covered > 100, "{what}: only {covered} pixels drawn");
}

/// An arrow-head whose reflex corner is second: a fan from the first corner folds over
/// the notch and covers it.
const ARROW: [[f64; 2]; 4] = [[0.8, -0.4], [-0.4, 0.0], [-0.8, 0.8], [-0.8, -0.8]];

fn arrow() -> Vec<DVec2> {
    ARROW.iter().map(|&[x, y]| DVec2::new(x, y)).collect()
}

fn arrow_obj() -> String {
    let mut s: String = ARROW
        .iter()
        .map(|[x, y]| format!("v {x} {y} 0\n"))
        .collect();
    s.push_str("f 1 2 3 4\n");
    s
}

#[test]
fn a_concave_polygon_covers_its_own_area() {
    let dir = TempDir::new("concave");
    dir.write("arrow.obj", arrow_obj());
    for backend in [Backend::Reference, Backend::Gl] {
        assert_covers(scene(&dir, "arrow.obj", ""), &arrow(), backend, "arrow.obj");
    }
}

#[test]
fn quirky_files_draw_their_polygon() {
    let dir = TempDir::new("quirks");
    let clean = arrow_obj();
    let latin1: Vec<u8> = [b"o fl\xe8che\n".as_slice(), clean.as_bytes()].concat();
    let utf16: Vec<u8> = [0xff, 0xfe]
        .into_iter()
        .chain(clean.encode_utf16().flat_map(u16::to_le_bytes))
        .collect();
    dir.write(
        "lib.mtl",
        "newmtl red\nKd 1 0 0\nNi 1.5\nillum 2\nmap_Kd .\\tex\\gone.png\n",
    );
    let cases: Vec<(&str, Vec<u8>, WarningKind)> = vec![
        ("latin1.obj", latin1, WarningKind::Latin1Text),
        ("utf16.obj", utf16, WarningKind::Utf16Text),
        (
            "nolib.obj",
            format!("mtllib missing.mtl\nusemtl red\n{clean}").into_bytes(),
            WarningKind::MissingMaterialLibrary,
        ),
        (
            "unknown.obj",
            format!("usemtl nothing\n{clean}").into_bytes(),
            WarningKind::UnknownMaterial,
        ),
        (
            "late.obj",
            format!("{clean}mtllib lib.mtl\nusemtl red\nf 2 3 4\n").into_bytes(),
            WarningKind::MissingTexture,
        ),
        (
            "lines.obj",
            format!("{clean}l 1 2 3\np 4\n").into_bytes(),
            WarningKind::LinesAndPoints,
        ),
        (
            "bad-faces.obj",
            format!("{clean}f 1 2 9\nf 1 1 2\nf 1 2\n").into_bytes(),
            WarningKind::InvalidFace,
        ),
    ];
    for (name, bytes, kind) in cases {
        dir.write(name, &bytes);
        let s = scene(&dir, name, "");
        let loaded = LoadedScene::load(s.clone()).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert!(
            loaded.warnings.has(kind),
            "{name}: {kind:?} not in {}",
            loaded.warnings
        );
        assert_covers(s, &arrow(), Backend::Reference, name);
        // Strict: the same file is refused, naming the file.
        let strict = scene(&dir, name, "[import]\nstrict = true\n");
        let e = LoadedScene::load(strict).expect_err(name).to_string();
        assert!(e.contains("strict"), "{name}: {e}");
    }
}

#[test]
fn the_import_table_parses_and_names_bad_values() {
    let dir = TempDir::new("import");
    let s = scene(
        &dir,
        "m.obj",
        "[import]\nstrict = true\nnormals = \"smooth\"\n",
    );
    assert!(s.import.strict);
    assert_eq!(s.import.normals, crate::scene::MeshNormals::Smooth);
    let d = scene(&dir, "m.obj", "");
    assert_eq!(d.import, crate::scene::Import::default());
    assert!(!d.import.strict);
    assert_eq!(d.import.normals, crate::scene::MeshNormals::Auto);
    let e = Scene::from_toml_str(
        "[import]\nnormals = \"round\"\n",
        dir.path(),
        std::path::Path::new("s.toml"),
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("round") && e.contains("line 2"), "{e}");
}
