//! A glTF file's camera and lights (`[import] camera = "file"`, `lights = "file"`; the
//! command line's `--camera file`, `--lights file`): placed by their nodes and by the
//! object's transform, drawn by GL as the equations say, and refused or warned by name.
//!
//! Expected values come from the glTF specification's meaning, worked here: a camera looks
//! down its node's -Z; a surface of albedo `a` under a light of `I` candela at distance `d`
//! and incidence `t` reflects `a I cos t / (pi d^2)` (Lambert: `a / pi` of the irradiance).

use std::f64::consts::PI;

use glam::DVec3;

use super::common::{self, Camera, TempDir};
use crate::scene::load::LoadedScene;
use crate::scene::mesh::gltf::write::Writer;
use crate::scene::warnings::WarningKind;
use crate::scene::{LightSource, Scene};

const SIZE: u32 = 96;

/// The glTF of the square [-1, 1]^2 at z = 0 facing +Z (node 0), with `nodes` (JSON
/// objects, each followed by a comma) after it in the scene and `rest` (top-level members).
fn square(nodes: &[&str], rest: &str) -> Vec<u8> {
    let mut w = Writer::default();
    let p = w.floats(
        &[-1., -1., 0., 1., -1., 0., 1., 1., 0., -1., 1., 0.],
        "VEC3",
        3,
    );
    let n = w.floats(&[0., 0., 1., 0., 0., 1., 0., 0., 1., 0., 0., 1.], "VEC3", 3);
    let i = w.indices_u16(&[0, 1, 2, 0, 2, 3]);
    let list: Vec<String> = (0..=nodes.len()).map(|k| k.to_string()).collect();
    let json = format!(
        "\"scene\": 0, \"scenes\": [{{\"nodes\": [{}]}}], \"nodes\": [{{\"mesh\": 0}}{}], \
         \"meshes\": [{{\"primitives\": [{{\"attributes\": {{\"POSITION\": {p}, \"NORMAL\": \
         {n}}}, \"indices\": {i}}}]}}], {rest}",
        list.join(", "),
        nodes.iter().map(|n| format!(", {n}")).collect::<String>(),
    );
    w.json(None, &json).into_bytes()
}

/// `KHR_lights_punctual` with `lights` (JSON objects).
fn lights_ext(lights: &[&str]) -> String {
    format!(
        "\"extensionsUsed\": [\"KHR_lights_punctual\"], \"extensions\": {{\
         \"KHR_lights_punctual\": {{\"lights\": [{}]}}}}, ",
        lights.join(", ")
    )
}

/// A node placing light `i` at `translation`, rotated by `rotation` (a quaternion).
fn light_node(i: usize, translation: [f64; 3], rotation: [f64; 4]) -> String {
    format!(
        "{{\"translation\": {translation:?}, \"rotation\": {rotation:?}, \"extensions\": \
         {{\"KHR_lights_punctual\": {{\"light\": {i}}}}}}}"
    )
}

/// A scene drawing `mesh` in `dir` with a white, unspecular material (over the file's) and
/// `extra` TOML (`[import]` keys, an object transform).
fn scene(dir: &TempDir, mesh: &str, import: &str, object: &str) -> Scene {
    let toml = format!(
        "[output]\nwidth = {SIZE}\nheight = {SIZE}\nbackground = [0.0, 1.0, 0.0]\n\
         [import]\n{import}\n[[object]]\nmesh = \"{mesh}\"\n{object}\
         [object.material]\nambient = [1.0, 1.0, 1.0]\ndiffuse = [1.0, 1.0, 1.0]\n\
         specular = [0.0, 0.0, 0.0]\n"
    );
    Scene::from_toml_str(&toml, dir.path(), std::path::Path::new("<view scene>")).unwrap()
}

fn load(s: Scene) -> LoadedScene {
    LoadedScene::load(s).unwrap_or_else(|e| panic!("{e}"))
}

fn load_err(s: Scene) -> String {
    LoadedScene::load(s).unwrap_err().to_string()
}

fn close(a: [f64; 3], b: DVec3, what: &str) {
    assert!(
        (DVec3::from(a) - b).length() < 1e-6,
        "{what}: {a:?}, want {b}"
    );
}

/// A camera node at (0, 0.5, 4) turned 90 degrees about +Y: it looks along -X.
const TURNED: [f64; 4] = [
    0.0,
    std::f64::consts::FRAC_1_SQRT_2,
    0.0,
    std::f64::consts::FRAC_1_SQRT_2,
];

#[test]
fn the_first_camera_a_node_places_is_the_scenes_camera() {
    let dir = TempDir::new("gltf-camera");
    let cameras = "\"cameras\": [{\"type\": \"orthographic\", \"orthographic\": {\"xmag\": 1, \
                   \"ymag\": 1, \"znear\": 0.1, \"zfar\": 10}}, {\"type\": \"perspective\", \
                   \"name\": \"Main\", \"perspective\": {\"yfov\": 0.8, \"znear\": 0.25, \
                   \"zfar\": 40}}], ";
    // Node 1 places camera 1 (perspective), node 2 camera 0 (orthographic): the first in
    // the node order is the perspective one.
    let nodes = [
        &format!("{{\"camera\": 1, \"translation\": [0, 0.5, 4], \"rotation\": {TURNED:?}}}")[..],
        "{\"camera\": 0}",
    ];
    dir.write("c.gltf", square(&nodes, cameras));
    let loaded = load(scene(&dir, "c.gltf", "camera = \"file\"", ""));
    let c = &loaded.scene.camera;
    close(c.eye, DVec3::new(0.0, 0.5, 4.0), "eye");
    let forward = (DVec3::from(c.target) - DVec3::from(c.eye)).normalize();
    assert!(
        (forward - DVec3::NEG_X).length() < 1e-6,
        "forward {forward}"
    );
    assert!((c.up[1] - 1.0).abs() < 1e-6, "up {:?}", c.up);
    assert!((f64::from(c.fovy_deg) - 0.8f64.to_degrees()).abs() < 1e-4);
    assert_eq!((c.near, c.far), (0.25, 40.0));
    assert!(!loaded.fitted, "the file's camera is not fitted");
    let from = loaded.file_camera.as_deref().unwrap_or_default();
    assert!(from.contains("cameras[1] \"Main\" (nodes[1])"), "{from}");
    // `info` names it.
    let r = crate::scene::load::inspect::inspect(&dir.join("c.gltf")).unwrap();
    let text = r.format.join("\n");
    assert!(
        text.contains(
            "first camera: cameras[1] \"Main\" (nodes[1]), perspective, yfov 45.8 \
                       degrees, at [0, 0.5, 4]"
        ),
        "{text}"
    );

    // The object's transform moves it: scale 2 then a translation; near and far scale.
    let moved = load(scene(
        &dir,
        "c.gltf",
        "camera = \"file\"",
        "translate = [1.0, 0.0, 0.0]\nscale = [2.0, 2.0, 2.0]\n",
    ));
    let c = &moved.scene.camera;
    close(c.eye, DVec3::new(1.0, 1.0, 8.0), "moved eye");
    assert_eq!((c.near, c.far), (0.5, 80.0));
}

#[test]
fn gl_draws_through_the_files_camera() {
    let dir = TempDir::new("gltf-camera-gl");
    // Straight down -Z from (0, 0, 3): the square's half side 1 over 3 tan(0.4) = 1.268.
    let cameras = "\"cameras\": [{\"type\": \"perspective\", \"perspective\": {\"yfov\": 0.8, \
                   \"znear\": 0.1}}], ";
    dir.write(
        "g.gltf",
        square(&["{\"camera\": 0, \"translation\": [0, 0, 3]}"], cameras),
    );
    let loaded = load(scene(&dir, "g.gltf", "camera = \"file\"", ""));
    let c = &loaded.scene.camera;
    // No zfar: just beyond the farthest corner of the square, sqrt(11) from the eye.
    let corner = 11f64.sqrt();
    assert!(
        f64::from(c.far) > corner && f64::from(c.far) < 1.1 * corner,
        "far {}",
        c.far
    );
    let img = common::renderer().render(&loaded).expect("GL render");
    let camera = Camera::of(&loaded.scene);
    let share = 1.0 / (3.0 * 0.4f64.tan());
    let (mut wrong, mut checked) = (0, 0);
    for (x, y, p) in img.enumerate_pixels() {
        let Some(hit) = common::ray_plane(camera.eye, camera.ray(x, y), DVec3::ZERO, DVec3::Z)
        else {
            continue;
        };
        let inside = hit.x.abs().max(hit.y.abs());
        if (inside - 1.0).abs() < 0.04 {
            continue;
        }
        checked += 1;
        let background = p[0] == 0 && p[1] == 255 && p[2] == 0;
        if background == (inside < 1.0) {
            wrong += 1;
        }
    }
    assert!(checked > 8000, "{checked}");
    assert_eq!(wrong, 0, "pixels on the wrong side of the square's edge");
    // The square covers its share of the image's height, as the projection says.
    let column: Vec<bool> = (0..SIZE)
        .map(|y| common::rgb(&img, SIZE / 2, y) != [0, 255, 0])
        .collect();
    let covered = column.iter().filter(|&&c| c).count() as f64 / f64::from(SIZE);
    assert!((covered - share).abs() < 0.03, "{covered} against {share}");
}

#[test]
fn point_directional_and_spot_lights_light_as_the_specification_says() {
    let dir = TempDir::new("gltf-lights");
    let cameras = "\"cameras\": [{\"type\": \"perspective\", \"perspective\": {\"yfov\": 0.8, \
                   \"znear\": 0.1, \"zfar\": 10}}], ";
    let camera = "{\"camera\": 0, \"translation\": [0, 0, 3]}";
    // Point: I candela at height 2 over the centre: 0.8 there means I = 0.8 pi 4.
    let point = format!(
        "{{\"type\": \"point\", \"intensity\": {}, \"color\": [1, 0.5, 0.25]}}",
        0.8 * PI * 4.0
    );
    // Directional along -Z: E lux, 0.5 means E = 0.5 pi.
    let sun = format!("{{\"type\": \"directional\", \"intensity\": {}}}", 0.5 * PI);
    // Spot at height 1, down, outer cone 30 degrees.
    let spot = format!(
        "{{\"type\": \"spot\", \"intensity\": {}, \"spot\": {{\"innerConeAngle\": 0.1, \
         \"outerConeAngle\": {}}}}}",
        0.8 * PI,
        30f64.to_radians()
    );
    let none = [0.0, 0.0, 0.0, 1.0];
    let cases: [(&str, String, [f64; 3]); 3] = [
        ("point", point, [0.0, 0.0, 2.0]),
        ("directional", sun, [5.0, 5.0, 5.0]),
        ("spot", spot, [0.0, 0.0, 1.0]),
    ];
    for (name, light, at) in cases {
        let file = format!("{name}.gltf");
        let nodes = [camera, &light_node(0, at, none)[..]];
        dir.write(
            &file,
            square(&nodes, &(cameras.to_owned() + &lights_ext(&[&light]))),
        );
        let loaded = load(scene(
            &dir,
            &file,
            "camera = \"file\"\nlights = \"file\"",
            "",
        ));
        assert_eq!(loaded.scene.lights.len(), 1, "{name}");
        let l = &loaded.scene.lights[0];
        assert_eq!(l.ambient, [0.0; 3], "{name}: glTF lights have no ambient");
        let img = common::renderer().render(&loaded).expect("GL render");
        let cam = Camera::of(&loaded.scene);
        let centre = cam.pixel_of(DVec3::ZERO);
        let got = common::rgb(&img, centre.0, centre.1);
        match name {
            "point" => {
                // Red 0.8, green 0.4, blue 0.2 at the centre.
                let want = [0.8, 0.4, 0.2].map(common::to_u8);
                assert!(
                    common::channel_diff(got, want) <= 2,
                    "{name}: {got:?} {want:?}"
                );
                assert_eq!(l.attenuation, [0.0, 0.0, 1.0]);
                // Off centre at (0.75, 0, 0): cos t = 2 / d, d^2 = 4.5625.
                let p = DVec3::new(0.75, 0.0, 0.0);
                let d2 = 4.5625f64;
                let lit = 0.8 * PI * 4.0 * (2.0 / d2.sqrt()) / (PI * d2);
                let (x, y) = cam.pixel_of(p);
                let got = common::rgb(&img, x, y)[0];
                let want = common::to_u8(lit);
                assert!(got.abs_diff(want) <= 2, "{name} off centre: {got} {want}");
            }
            "directional" => {
                assert!(matches!(l.source, LightSource::Directional { .. }));
                let want = [common::to_u8(0.5); 3];
                assert!(common::channel_diff(got, want) <= 2, "{name}: {got:?}");
            }
            _ => {
                // Full inside the inner cone: 0.8 at the centre (distance 1).
                let want = [common::to_u8(0.8); 3];
                assert!(common::channel_diff(got, want) <= 2, "{name}: {got:?}");
                assert!((l.spot_cutoff_deg - 30.0).abs() < 1e-4);
                // Outside the outer cone (45 degrees off the axis): dark.
                let (x, y) = cam.pixel_of(DVec3::new(1.0 * 0.95, 0.0, 0.0));
                assert_eq!(
                    common::rgb(&img, x, y),
                    [0, 0, 0],
                    "{name}: outside the cone"
                );
            }
        }
    }
}

#[test]
fn lights_past_eight_and_ranges_are_warned_and_missing_ones_refused() {
    let dir = TempDir::new("gltf-lights-limit");
    let light = "{\"type\": \"point\", \"intensity\": 10, \"range\": 5}";
    let lights: Vec<&str> = vec![light; 10];
    let nodes: Vec<String> = (0..10)
        .map(|i| light_node(i, [0.0, 0.0, 1.0 + i as f64], [0.0, 0.0, 0.0, 1.0]))
        .collect();
    let refs: Vec<&str> = nodes.iter().map(String::as_str).collect();
    dir.write("many.gltf", square(&refs, &lights_ext(&lights)));
    let loaded = load(scene(&dir, "many.gltf", "lights = \"file\"", ""));
    assert_eq!(loaded.scene.lights.len(), 8);
    let r = crate::scene::load::inspect::inspect(&dir.join("many.gltf")).unwrap();
    let text = r.format.join("\n");
    assert!(
        text.contains("lights the default scene places: 10 point"),
        "{text}"
    );
    assert!(
        loaded.warnings.has(WarningKind::LightsPastLimit),
        "{}",
        loaded.warnings
    );
    assert!(
        loaded.warnings.has(WarningKind::LightRangeIgnored),
        "{}",
        loaded.warnings
    );
    // The first eight, in node order: the nearest one first.
    let LightSource::Point { position } = loaded.scene.lights[0].source else {
        panic!("a point light")
    };
    assert_eq!(position, [0.0, 0.0, 1.0]);
    let mut strict = scene(&dir, "many.gltf", "lights = \"file\"\nstrict = true", "");
    strict.import.strict = true;
    let e = load_err(strict);
    assert!(e.contains("range") && e.contains("strict"), "{e}");

    // Asked for and not there: one line naming the key and the file.
    dir.write("bare.gltf", square(&[], ""));
    for (import, want) in [
        ("lights = \"file\"", "has no lights"),
        ("camera = \"file\"", "has no camera"),
    ] {
        let e = load_err(scene(&dir, "bare.gltf", import, ""));
        assert!(
            e.contains(want) && e.contains("bare.gltf") && e.contains("import."),
            "{e}"
        );
        assert!(!e.contains('\n'), "{e}");
    }
    // A scene of primitives has no file to take them from.
    let primitives = Scene::from_toml_str(
        "[import]\ncamera = \"file\"\n[[object]]\nprimitive = \"cube\"\n",
        dir.path(),
        std::path::Path::new("<cube>"),
    )
    .unwrap();
    let e = load_err(primitives);
    assert!(e.contains("the scene draws no mesh file"), "{e}");
    // An OBJ has neither.
    dir.write("t.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    let e = load_err(scene(&dir, "t.obj", "camera = \"file\"", ""));
    assert!(e.contains("t.obj has no camera"), "{e}");
    // An orthographic first camera is refused by name.
    let ortho = "\"cameras\": [{\"type\": \"orthographic\", \"name\": \"Top\", \
                 \"orthographic\": {\"xmag\": 1, \"ymag\": 1, \"znear\": 0.1, \"zfar\": 10}}], ";
    dir.write("o.gltf", square(&["{\"camera\": 0}"], ortho));
    let e = load_err(scene(&dir, "o.gltf", "camera = \"file\"", ""));
    assert!(
        e.contains("cameras[0] \"Top\" (nodes[1]) is orthographic"),
        "{e}"
    );
    // A node naming a light that does not exist.
    dir.write(
        "dangling.gltf",
        square(
            &[&light_node(3, [0.0; 3], [0.0, 0.0, 0.0, 1.0])],
            &lights_ext(&[light]),
        ),
    );
    // It draws as long as its lights are not asked for.
    load(scene(&dir, "dangling.gltf", "", ""));
    let e = load_err(scene(&dir, "dangling.gltf", "lights = \"file\"", ""));
    assert!(
        e.contains("nodes[1].extensions.KHR_lights_punctual: lights[3] does not exist"),
        "{e}"
    );
}

#[test]
fn a_batch_loads_a_gltf_file_once_with_its_camera_and_lights() {
    let dir = TempDir::new("gltf-view-cache");
    let cameras = "\"cameras\": [{\"type\": \"perspective\", \"perspective\": {\"yfov\": 0.8, \
                   \"znear\": 0.1, \"zfar\": 10}}], ";
    let light = "{\"type\": \"directional\", \"intensity\": 2}";
    let nodes = [
        "{\"camera\": 0, \"translation\": [0, 0, 3]}",
        &light_node(0, [0.0; 3], [0.0, 0.0, 0.0, 1.0])[..],
    ];
    dir.write(
        "b.glb.gltf",
        square(&nodes, &(cameras.to_owned() + &lights_ext(&[light]))),
    );
    let asked = "camera = \"file\"\nlights = \"file\"";
    let cache = crate::scene::load::LoadCache::default();
    let cached = |object: &str| {
        LoadedScene::load_cached(scene(&dir, "b.glb.gltf", asked, object), &cache)
            .unwrap_or_else(|e| panic!("{e}"))
    };
    let (a, b) = (cached(""), cached("translate = [0.0, 1.0, 0.0]\n"));
    assert!(std::sync::Arc::ptr_eq(
        &a.objects[0].mesh,
        &b.objects[0].mesh
    ));
    assert_eq!(cache.counts(), (1, 0), "one file loaded, no texture");
    // The cached file's camera and lights are the uncached ones, placed by each object.
    let plain = load(scene(&dir, "b.glb.gltf", asked, ""));
    assert_eq!(a.scene.camera, plain.scene.camera);
    assert_eq!(a.scene.lights, plain.scene.lights);
    close(b.scene.camera.eye, DVec3::new(0.0, 1.0, 3.0), "moved eye");
    assert_eq!(b.scene.lights.len(), 1);
}
