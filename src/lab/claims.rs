//! `blinn-phong tutorial claims`: the figure behind each step's claim in TUTORIAL.md,
//! measured on the pictures the step scenes (`assets/scenes/tutorial/`, bundled) render
//! on the GL backend.
//!
//! Each claim compares two pictures of one scene that differ in one thing: a term lit or
//! not, the shading model, the reflection model and its exponent, the rule `N . L > 0`.
//! What the one thing adds is measured pixel by pixel: the share of the object's pixels it
//! brightens by more than [`VISIBLE`] levels (in any channel), and the most it adds.

use std::path::Path;

use image::RgbaImage;

use crate::Result;
use crate::backend::opengl::Renderer;
use crate::bundled::Bundled;
use crate::lab::markdown::{Align, Table};
use crate::scene::Scene;
use crate::scene::lighting::{ReflectionModel, Terms};
use crate::scene::load::LoadedScene;

/// A change of more than this many levels (of 255) counts as visible.
pub(crate) const VISIBLE: u8 = 16;

/// The factors of the Phong exponent that the Blinn-Phong exponent is tried at.
pub(crate) const FACTORS: [f32; 6] = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0];

/// What changes between two pictures of one scene, over the pixels the object covers in
/// either (those other than the background).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Change {
    /// Pixels the object covers.
    pub covered: usize,
    /// Of those, the pixels `after` is brighter than `before` by more than [`VISIBLE`]
    /// levels in some channel.
    pub brighter: usize,
    /// Of those, the pixels that differ by more than [`VISIBLE`] levels either way.
    pub differing: usize,
    /// The most `after` adds to a channel of a pixel.
    pub max_added: u8,
    /// The largest difference of a channel either way.
    pub max_abs: u8,
}

impl Change {
    /// The change from `before` to `after` (the same size), the background being the
    /// colour of `before`'s top-left pixel.
    pub(crate) fn between(before: &RgbaImage, after: &RgbaImage) -> Change {
        assert_eq!(before.dimensions(), after.dimensions());
        let bg = before.get_pixel(0, 0).0;
        let mut c = Change {
            covered: 0,
            brighter: 0,
            differing: 0,
            max_added: 0,
            max_abs: 0,
        };
        for (b, a) in before.pixels().zip(after.pixels()) {
            if b.0[..3] == bg[..3] && a.0[..3] == bg[..3] {
                continue;
            }
            c.covered += 1;
            let added = (0..3).map(|i| a[i].saturating_sub(b[i])).max().unwrap_or(0);
            let abs = (0..3).map(|i| a[i].abs_diff(b[i])).max().unwrap_or(0);
            c.max_added = c.max_added.max(added);
            c.max_abs = c.max_abs.max(abs);
            c.brighter += usize::from(added > VISIBLE);
            c.differing += usize::from(abs > VISIBLE);
        }
        c
    }

    /// The share of the covered pixels brightened visibly, in percent.
    pub(crate) fn brighter_percent(&self) -> f64 {
        percent(self.brighter, self.covered)
    }

    /// The share of the covered pixels that differ visibly, in percent.
    pub(crate) fn differing_percent(&self) -> f64 {
        percent(self.differing, self.covered)
    }
}

fn percent(n: usize, of: usize) -> f64 {
    if of == 0 {
        0.0
    } else {
        100.0 * n as f64 / of as f64
    }
}

/// Every claim's figures.
#[derive(Clone, Debug)]
pub(crate) struct Claims {
    /// Step 03 (Phong specular) against step 02 (ambient and diffuse).
    pub phong_specular: Change,
    /// Step 04 (Blinn-Phong specular) against step 02.
    pub blinn_phong_specular: Change,
    /// The specular term under Gouraud shading: step 08 against itself without it.
    pub gouraud_specular: Change,
    /// The specular term under Phong shading: step 09 against itself without it.
    pub phong_shading_specular: Change,
    /// Step 03 (Phong reflection, exponent s) against step 04 with the exponent at each of
    /// [`FACTORS`] times s.
    pub blinn_phong_at: Vec<(f32, Change)>,
    /// Step 03's exponent.
    pub phong_exponent: f32,
    /// Step 04-specular-guard with the rule against without it.
    pub without_guard: Change,
    /// Of the pixels the rule's absence changes visibly, those where the picture with the
    /// rule is not the ambient term alone (N . L > 0 there): 0 when every change is on the
    /// side turned away from the light.
    pub without_guard_on_lit_side: usize,
}

/// A step scene of the bundle, by file stem.
fn step(bundled: &Bundled, name: &str) -> Result<Scene> {
    let path = format!("assets/scenes/tutorial/{name}.toml");
    Scene::load(&bundled.path(&path))
}

fn draw(renderer: &mut Renderer, scene: Scene, label: &str) -> Result<RgbaImage> {
    let loaded = LoadedScene::load(scene).map_err(|e| e.in_file(Path::new(label)))?;
    renderer.render(&loaded)
}

/// `scene` with every object's shininess set to `s`.
fn with_shininess(mut scene: Scene, s: f32) -> Scene {
    for o in &mut scene.objects {
        o.material.shininess = Some(s);
    }
    scene
}

/// `scene` with its terms set to `terms`.
fn with_terms(mut scene: Scene, terms: Terms) -> Scene {
    scene.render.terms = terms;
    scene
}

/// Renders the step scenes and measures every claim.
pub(crate) fn measure(renderer: &mut Renderer) -> Result<Claims> {
    let bundled = Bundled::extract()?;
    let s = |name: &str| step(&bundled, name);
    let mut r = |scene: Scene, label: &str| draw(renderer, scene, label);

    let diffuse = r(s("02-diffuse")?, "02-diffuse")?;
    let phong = r(s("03-phong-specular")?, "03-phong-specular")?;
    let blinn_scene = s("04-blinn-phong")?;
    let blinn = r(blinn_scene.clone(), "04-blinn-phong")?;

    let phong_scene = s("03-phong-specular")?;
    let phong_exponent = phong_scene.objects[0].material.shininess.unwrap_or(64.0);
    let mut blinn_phong_at = Vec::new();
    for f in FACTORS {
        let mut scene = with_shininess(blinn_scene.clone(), phong_exponent * f);
        scene.render.reflection = ReflectionModel::BlinnPhong;
        let image = r(scene, "04-blinn-phong")?;
        blinn_phong_at.push((f, Change::between(&phong, &image)));
    }

    let mut pair = |name: &str| -> Result<Change> {
        let with = r(s(name)?, name)?;
        let without = r(with_terms(s(name)?, Terms::AmbientDiffuse), name)?;
        Ok(Change::between(&without, &with))
    };
    let gouraud_specular = pair("08-gouraud")?;
    let phong_shading_specular = pair("09-phong-shading")?;

    let guard = "04-specular-guard";
    let guarded = r(s(guard)?, guard)?;
    let mut unguarded_scene = s(guard)?;
    unguarded_scene.render.specular_guard = false;
    let unguarded = r(unguarded_scene, guard)?;
    let ambient = r(with_terms(s(guard)?, Terms::Ambient), guard)?;
    let without_guard_on_lit_side = guarded
        .pixels()
        .zip(unguarded.pixels())
        .zip(ambient.pixels())
        .filter(|((g, u), a)| {
            let changed = (0..3).any(|i| g[i].abs_diff(u[i]) > VISIBLE);
            let lit = (0..3).any(|i| g[i].abs_diff(a[i]) > 1);
            changed && lit
        })
        .count();

    Ok(Claims {
        phong_specular: Change::between(&diffuse, &phong),
        blinn_phong_specular: Change::between(&diffuse, &blinn),
        gouraud_specular,
        phong_shading_specular,
        blinn_phong_at,
        phong_exponent,
        without_guard: Change::between(&guarded, &unguarded),
        without_guard_on_lit_side,
    })
}

/// The claims as Markdown, one section per claim, each headed by a line
/// `<!-- claim NAME -->` (scripts/tutorial.sh splices each into TUTORIAL.md beside its
/// step): `highlight`, `match`, `rule`, `gouraud`.
pub(crate) fn report(c: &Claims) -> String {
    let mut out = String::new();
    let percent = |ch: &Change| format!("{:.1}%", ch.brighter_percent());
    out += "<!-- claim highlight -->\n";
    out += &format!(
        "Measured on the pictures (`blinn-phong tutorial claims`): against step 2, the \
         Phong highlight brightens {} of the sphere's pixels by more than {VISIBLE} levels, \
         by at most +{}; the Blinn-Phong highlight {}, by at most +{}.\n",
        percent(&c.phong_specular),
        c.phong_specular.max_added,
        percent(&c.blinn_phong_specular),
        c.blinn_phong_specular.max_added,
    );
    out += "<!-- claim match -->\n";
    let mut m = Table::new([
        ("Blinn-Phong shininess".to_owned(), Align::Right),
        ("x Phong's".to_owned(), Align::Right),
        (
            format!("sphere pixels differing by > {VISIBLE}"),
            Align::Right,
        ),
        ("largest difference".to_owned(), Align::Right),
    ]);
    for (f, ch) in &c.blinn_phong_at {
        m.row([
            format!("{}", c.phong_exponent * f),
            format!("{f}"),
            format!("{:.1}%", ch.differing_percent()),
            ch.max_abs.to_string(),
        ]);
    }
    out += &format!(
        "Step 3's picture (Phong reflection, shininess {}) against step 4's scene at each \
         shininess (`blinn-phong tutorial claims`):\n\n",
        c.phong_exponent
    );
    out += &m.render();
    out += "<!-- claim rule -->\n";
    out += &format!(
        "Measured (`blinn-phong tutorial claims`): without the rule, {} of the sphere's \
         pixels brighten by more than {VISIBLE} levels, by at most +{}; of the {} pixels \
         it changes that much, {} are lit by the diffuse term in the picture with the rule \
         (N . L > 0): every other one shows the ambient term alone there, the side turned \
         away from the light.\n",
        percent(&c.without_guard),
        c.without_guard.max_added,
        c.without_guard.differing,
        c.without_guard_on_lit_side,
    );
    out += "<!-- claim gouraud -->\n";
    out += &format!(
        "Measured (`blinn-phong tutorial claims`, each step against itself with `--terms \
         ambient-diffuse`): the specular term adds at most +{} levels under Gouraud shading \
         ({} of the plane's pixels by more than {VISIBLE}), and up to +{} under Phong \
         shading ({} of them).\n",
        c.gouraud_specular.max_added,
        percent(&c.gouraud_specular),
        c.phong_shading_specular.max_added,
        percent(&c.phong_shading_specular),
    );
    out
}
