//! The numerical stress suite (issue 6): hazardous inputs as a table of named scenes, each
//! rendered by every backend into a float framebuffer and checked.
//!
//! A [`Case`] names one hazard (shininess 0, a zero normal, L = -V, a singular scale...),
//! builds its scene, and states the behaviour the corrected shader set defines for it and
//! what the tutorial set does. [`run_case`] renders the case with a shader set under
//! every shading / reflection combination it has ([`combos`]: the 8 of [`COMBOS`], the
//! fixed-function set's 2), on OpenGL into an `RGBA32F`
//! framebuffer (so values are seen before the 8-bit clamp) and on the f64 reference, and
//! [`Sample::failures`] checks the result:
//!
//! - no NaN or Inf in the float framebuffer (corrected set, every case);
//! - GL against the reference after the same quantization (`round(clamp(c, 0, 1) * 255)`
//!   of the float values) within the case's [`Bound`] (by default the accuracy bound: at
//!   most 0.01% of covered pixels more than 1 LSB off, none more than 2 LSB);
//! - the case's defined behaviour as a property of the float image (e.g. "every pixel is
//!   ambient only"), on GL and on the reference alike;
//! - for some cases a twin scene that must render the same image (a mirrored model of a
//!   symmetric object, a scene scaled by 1e-6).
//!
//! The tutorial set keeps the tutorial's undefined operations (`normalize` of a zero
//! vector, `pow(0, 0)`), so for it each case says in which combinations it reaches one;
//! there the result is recorded (NaN counts, LSB) but not required to agree.
//!
//! [`far`] measures precision far from the origin (the same scene translated by up to 1e7).
//!
//! [`report::stability_report`] renders every case and the far-from-origin study and writes
//! STABILITY.md; [`write_stability`] writes it to a file, for `blinn-phong stress` (and
//! `examples/stability.rs`, which runs that command).

mod cases;
pub(crate) mod far;
mod random;
mod report;

pub(crate) use cases::cases;
#[cfg(test)]
pub(crate) use random::RandomParams;
pub(crate) use random::{check_random, random_params};
pub(crate) use report::write_stability;

use crate::backend::legacy::LegacyRenderer;
use crate::backend::opengl::Renderer;
use crate::backend::reference::{self, LinearImage, to_unorm8};
use crate::error::{Error, Result};
use crate::gl::ColorFormat;
use crate::lab::compare::{CompareOptions, Metrics, compare};
use crate::scene::lighting::{FlatMethod, ReflectionModel, ShaderSet, ShadingModel};
use crate::scene::load::LoadedScene;

/// Width and height of every stress image, in pixels.
pub(crate) const SIZE: u32 = 64;

/// The clear colour of every stress scene: no lit pixel of these scenes takes this value.
/// Whole 8-bit steps (77, 26, 153)/255, so that an RGBA8 framebuffer (the legacy
/// pipeline's) stores exactly what quantizing the float value gives: 0.3 and 0.1 are
/// half-way between two steps, where drivers may round either way.
pub(crate) const BACKGROUND: [f32; 3] = [77.0 / 255.0, 26.0 / 255.0, 153.0 / 255.0];

/// The accuracy bound of the GL-vs-reference comparison (8-bit, after the same clamp and
/// rounding on both sides).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Bound {
    /// No compared pixel may differ by more than this many LSB in any channel.
    pub max_lsb: u8,
    /// At most this share of compared pixels may differ by more than 1 LSB.
    pub share_over_1: f64,
    /// At most this many pixels may be covered in one image and not in the other.
    pub coverage_mismatches: usize,
}

/// The accuracy issue's bound: at most 0.01% of covered pixels > 1 LSB, none > 2 LSB, and
/// the same coverage.
pub(crate) const ACCURACY: Bound = Bound {
    max_lsb: 2,
    share_over_1: 1e-4,
    coverage_mismatches: 0,
};

/// One shading / reflection combination.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Combo {
    /// Where lighting is evaluated.
    pub shading: ShadingModel,
    /// How flat shading gets its face normal (ignored for Gouraud and Phong).
    pub flat_method: FlatMethod,
    /// Which specular term.
    pub reflection: ReflectionModel,
}

impl std::fmt::Display for Combo {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.shading {
            ShadingModel::Flat => write!(f, "flat-{}/{}", self.flat_method, self.reflection),
            s => write!(f, "{s}/{}", self.reflection),
        }
    }
}

const fn combo(
    shading: ShadingModel,
    flat_method: FlatMethod,
    reflection: ReflectionModel,
) -> Combo {
    Combo {
        shading,
        flat_method,
        reflection,
    }
}

/// Every combination a case is rendered with: flat (both methods), Gouraud and Phong
/// shading, each with the Phong and the Blinn-Phong reflection model.
pub(crate) const COMBOS: [Combo; 8] = {
    use FlatMethod::{Duplicate, Geometry};
    use ReflectionModel::{BlinnPhong, Phong as PhongR};
    use ShadingModel::{Flat, Gouraud, Phong};
    [
        combo(Flat, Duplicate, PhongR),
        combo(Flat, Duplicate, BlinnPhong),
        combo(Flat, Geometry, PhongR),
        combo(Flat, Geometry, BlinnPhong),
        combo(Gouraud, Duplicate, PhongR),
        combo(Gouraud, Duplicate, BlinnPhong),
        combo(Phong, Duplicate, PhongR),
        combo(Phong, Duplicate, BlinnPhong),
    ]
};

/// The combinations of the fixed-function set: what the pipeline can draw (flat and
/// Gouraud shading, the Blinn-Phong reflection model).
pub(crate) const FIXED_FUNCTION_COMBOS: [Combo; 2] = [
    combo(
        ShadingModel::Flat,
        FlatMethod::Duplicate,
        ReflectionModel::BlinnPhong,
    ),
    combo(
        ShadingModel::Gouraud,
        FlatMethod::Duplicate,
        ReflectionModel::BlinnPhong,
    ),
];

/// Every shader set the suite checks, in the order of the tables.
pub(crate) const SETS: [ShaderSet; 3] = [
    ShaderSet::Corrected,
    ShaderSet::Tutorial,
    ShaderSet::FixedFunction,
];

/// The combinations `set` is rendered with: [`COMBOS`], or [`FIXED_FUNCTION_COMBOS`].
pub(crate) fn combos(set: ShaderSet) -> &'static [Combo] {
    match set {
        ShaderSet::FixedFunction => &FIXED_FUNCTION_COMBOS,
        _ => &COMBOS,
    }
}

/// What the fixed-function set is held to on every rendered case: its own equations
/// (Mesa's, mirrored in `src/reference/fixed_function.rs`, see LEGACY.md), no NaN/Inf, the
/// case's bound against the reference. Its light model adds the global ambient term and
/// lights in eye space, so the corrected set's properties of the image do not apply.
pub(crate) const FIXED_FUNCTION_NOTE: &str = "the fixed-function equations (Mesa's, mirrored by \
    the reference; LEGACY.md): finite, within the bound";

/// A rendered image as the checks see it: linear RGB in f64 (GL's f32 values widened),
/// and the reference's coverage.
pub(crate) struct Frame<'a> {
    /// `SIZE * SIZE` colours, top row first, before any clamp.
    pub pixels: &'a [[f64; 3]],
    /// Which pixels the reference covered (GL's coverage is compared separately).
    pub covered: &'a [bool],
    /// The combination rendered.
    pub combo: Combo,
}

/// A property of the float image that a case's defined behaviour implies.
pub(crate) type Property = fn(&Frame) -> std::result::Result<(), String>;

/// What the tutorial shader set does on a case.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Tutorial {
    /// Nothing undefined is evaluated: the same requirements as the corrected set.
    Agrees,
    /// In the combinations for which the function returns true the tutorial's shaders
    /// evaluate an operation GLSL leaves undefined (`normalize(vec3(0))`, `pow(0, 0)`):
    /// the result is the driver's, recorded but not required to agree or to be finite.
    Undefined(fn(Combo) -> bool),
    /// Defined everywhere, but held to this wider bound (the case's note says why).
    Bound(Bound),
}

/// Builds a case's scene (or fails, for input that must be refused).
pub(crate) type SceneBuilder = fn() -> Result<LoadedScene>;

/// What a case is about.
#[derive(Clone, Copy)]
pub(crate) enum Kind {
    /// A scene rendered and checked.
    Render {
        /// The GL-vs-reference bound (every set, where the set's result is defined).
        bound: Bound,
        /// Why `bound` is wider than [`ACCURACY`], where it is.
        wide: Option<&'static str>,
        /// The defined behaviour as a property of the float image (corrected set, both
        /// backends).
        property: Option<Property>,
        /// A scene that must render the same (corrected set, both backends, within the
        /// bound given).
        twin: Option<(SceneBuilder, Bound)>,
        /// The tutorial set's behaviour.
        tutorial: Tutorial,
    },
    /// Input that the loaders refuse: building the scene must fail with an error whose
    /// message contains this text.
    Refused(&'static str),
}

/// One named hazard.
#[derive(Clone, Copy)]
pub(crate) struct Case {
    /// A short kebab-case name (`shininess-0`).
    pub name: &'static str,
    /// What the hazard is.
    pub hazard: &'static str,
    /// The behaviour defined for it (the corrected set, on every backend).
    pub defined: &'static str,
    /// What the tutorial set does.
    pub tutorial_note: &'static str,
    /// Builds the scene (with the corrected set; the runner switches sets and combos).
    pub scene: SceneBuilder,
    /// How it is checked.
    pub kind: Kind,
}

/// The result of one case under one shader set and combination.
pub(crate) struct Sample {
    /// The case's name.
    pub case: &'static str,
    /// The shader set.
    pub set: ShaderSet,
    /// The combination.
    pub combo: Combo,
    /// NaN or infinite channels (R, G, B, A) in the GL float framebuffer.
    pub gl_nonfinite: usize,
    /// NaN or infinite channels (R, G, B) in the reference's linear image.
    pub reference_nonfinite: usize,
    /// GL (a) against the reference (b), 8-bit.
    pub metrics: Metrics,
    /// Pixels the reference covers.
    pub covered: usize,
    /// Random scenes: silhouette pixels more than 2 LSB off (see
    /// `RANDOM_SILHOUETTE_TIES`); 0 for the cases, which compare every pixel.
    pub silhouette_ties: usize,
    /// Whether the set's result is defined here (false: the tutorial set reaching an
    /// undefined operation).
    pub defined: bool,
    /// Failed checks, as messages (empty when the sample passes).
    pub failures: Vec<String>,
    /// Whether a check of the reference's own image failed (NaN/Inf, the defined
    /// behaviour's property, the twin); a GL-vs-reference difference counts against GL.
    pub reference_failed: bool,
    /// The set refused the scene with this message (the fixed-function set's limits, e.g.
    /// a shininess over 128): its defined behaviour, nothing rendered.
    pub refused: Option<String>,
}

impl Sample {
    /// A sample with nothing rendered (input refused by the loaders, or by the set with
    /// the message `refused`); a failure in `failures` counts against both backends (they
    /// did not refuse alike, or not as the case requires).
    fn unrendered(
        case: &'static str,
        set: ShaderSet,
        combo: Combo,
        failures: Vec<String>,
        refused: Option<String>,
    ) -> Self {
        Sample {
            case,
            set,
            combo,
            gl_nonfinite: 0,
            reference_nonfinite: 0,
            metrics: empty_metrics(),
            covered: 0,
            silhouette_ties: 0,
            defined: true,
            reference_failed: !failures.is_empty(),
            failures,
            refused,
        }
    }

    /// A scene `who` refused with `error` (the set's limits): its defined behaviour when
    /// the reference refuses it too, a failure when `reference_rendered`.
    fn refused(
        case: &'static str,
        set: ShaderSet,
        combo: Combo,
        who: &str,
        error: &Error,
        reference_rendered: bool,
    ) -> Self {
        let failures = match reference_rendered {
            true => vec![format!(
                "{who} refused ({error}) but the reference rendered"
            )],
            false => Vec::new(),
        };
        Sample::unrendered(case, set, combo, failures, Some(error.to_string()))
    }

    /// Whether every check passed.
    pub(crate) fn passed(&self) -> bool {
        self.failures.is_empty()
    }
}

/// An error for a stress scene that does not build.
pub(crate) fn invalid(message: impl Into<String>) -> Error {
    Error::invalid("stress scene", message)
}

// ------------------------------------------------------------------------ running ---

/// The GL float framebuffer of `scene`, top row first.
pub(crate) fn render_gl_float(
    renderer: &mut Renderer,
    scene: &LoadedScene,
) -> Result<Vec<[f32; 4]>> {
    let gpu = renderer.upload(scene, ColorFormat::Rgba32F)?;
    renderer.draw(&gpu)?;
    gpu.framebuffer()?.read_rgba32f()
}

/// Float RGBA as the 8-bit image an RGBA8 framebuffer would hold (NaN gives 0, as in
/// [`to_unorm8`]).
pub(crate) fn quantize(pixels: &[[f32; 4]], width: u32, height: u32) -> image::RgbaImage {
    let mut out = image::RgbaImage::new(width, height);
    for (px, c) in out.pixels_mut().zip(pixels) {
        *px = image::Rgba([to_unorm8(c[0]), to_unorm8(c[1]), to_unorm8(c[2]), 255]);
    }
    out
}

/// Non-finite channels of a float framebuffer.
pub(crate) fn count_nonfinite(pixels: &[[f32; 4]]) -> usize {
    pixels.iter().flatten().filter(|v| !v.is_finite()).count()
}

fn widen(pixels: &[[f32; 4]]) -> Vec<[f64; 3]> {
    pixels
        .iter()
        .map(|p| [p[0], p[1], p[2]].map(f64::from))
        .collect()
}

pub(crate) fn within(m: &Metrics, b: &Bound) -> std::result::Result<(), String> {
    if m.max_abs_lsb > b.max_lsb
        || m.share_over_1_lsb > b.share_over_1
        || m.coverage_mismatches > b.coverage_mismatches
    {
        return Err(format!(
            "max {} LSB (bound {}), {:.4}% of {} pixels > 1 LSB (bound {:.4}%), {} coverage \
             mismatches (bound {})",
            m.max_abs_lsb,
            b.max_lsb,
            m.share_over_1_lsb * 100.0,
            m.compared_pixels,
            b.share_over_1 * 100.0,
            m.coverage_mismatches,
            b.coverage_mismatches
        ));
    }
    Ok(())
}

pub(crate) fn background8() -> [u8; 3] {
    BACKGROUND.map(to_unorm8)
}

pub(crate) fn set_options(scene: &mut LoadedScene, set: ShaderSet, combo: Combo) {
    let r = &mut scene.scene.render;
    r.shaders = set;
    r.shading = combo.shading;
    r.flat_method = combo.flat_method;
    r.reflection = combo.reflection;
}

/// A case's scene rendered by both backends with one set and combination.
struct Rendered {
    gl: Vec<[f32; 4]>,
    reference: LinearImage,
}

fn render_both(
    renderer: &mut Renderer,
    build: SceneBuilder,
    set: ShaderSet,
    combo: Combo,
) -> Result<Rendered> {
    let mut scene = build()?;
    set_options(&mut scene, set, combo);
    Ok(Rendered {
        gl: render_gl_float(renderer, &scene)?,
        reference: reference::render_linear_with(&scene, &renderer.skips())?,
    })
}

/// `case`'s scene with `set` and `combo` on GL (the float framebuffer) and on the
/// reference, for a closer look (the example's `--dump`).
pub(crate) fn render_case(
    renderer: &mut Renderer,
    case: &Case,
    set: ShaderSet,
    combo: Combo,
) -> Result<(Vec<[f32; 4]>, LinearImage)> {
    let r = render_both(renderer, case.scene, set, combo)?;
    Ok((r.gl, r.reference))
}

/// The sample of a [`Kind::Refused`] case: building its scene must fail with an error
/// whose message contains `needle` (recorded under the set's first combination).
fn refused_as_required(case: &Case, set: ShaderSet, needle: &str) -> Sample {
    let failures = match (case.scene)() {
        Ok(_) => vec!["the input was accepted".to_owned()],
        Err(e) if e.to_string().contains(needle) => Vec::new(),
        Err(e) => vec![format!("refused, but the message {e:?} lacks {needle:?}")],
    };
    Sample::unrendered(case.name, set, combos(set)[0], failures, None)
}

/// Renders `case` with `set` under every combination of [`combos`] and checks each.
///
/// A [`Kind::Refused`] case gives one sample, failing unless the scene is refused with the
/// expected message.
pub(crate) fn run_case(gpu: &mut Renderer, case: &Case, set: ShaderSet) -> Result<Vec<Sample>> {
    let (bound, property, twin, tutorial) = match case.kind {
        Kind::Refused(needle) => return Ok(vec![refused_as_required(case, set, needle)]),
        Kind::Render {
            bound,
            property,
            twin,
            tutorial,
            ..
        } => (bound, property, twin, tutorial),
    };
    let mut samples = Vec::new();
    for &combo in combos(set) {
        let r = match render_both(gpu, case.scene, set, combo) {
            Ok(r) => r,
            // The fixed-function set refuses what the pipeline cannot take: recorded, both
            // backends must refuse alike.
            Err(e @ Error::Refused { .. }) if set == ShaderSet::FixedFunction => {
                let mut scene = (case.scene)()?;
                set_options(&mut scene, set, combo);
                let reference = reference::render_linear_with(&scene, &gpu.skips());
                samples.push(Sample::refused(
                    case.name,
                    set,
                    combo,
                    "GL",
                    &e,
                    reference.is_ok(),
                ));
                continue;
            }
            Err(e) => return Err(e),
        };
        let (w, h) = (r.reference.width, r.reference.height);
        let gl8 = quantize(&r.gl, w, h);
        let ref8 = r.reference.to_rgba8();
        let opts = CompareOptions {
            background: Some(background8()),
            mask: None,
        };
        let metrics = compare(&gl8, &ref8, &opts)?;
        let gl_nonfinite = count_nonfinite(&r.gl);
        let reference_nonfinite = r.reference.nonfinite_count();
        let (defined, bound) = match (set, tutorial) {
            (ShaderSet::Corrected | ShaderSet::FixedFunction, _) | (_, Tutorial::Agrees) => {
                (true, bound)
            }
            (_, Tutorial::Undefined(f)) => (!f(combo), bound),
            (_, Tutorial::Bound(b)) => (true, b),
        };
        let mut failures = Vec::new();
        let mut reference_failed = false;
        if defined {
            if gl_nonfinite > 0 {
                failures.push(format!(
                    "{gl_nonfinite} NaN/Inf channels in the GL framebuffer"
                ));
            }
            if reference_nonfinite > 0 {
                reference_failed = true;
                failures.push(format!(
                    "{reference_nonfinite} NaN/Inf channels in the reference image"
                ));
            }
            if let Err(e) = within(&metrics, &bound) {
                failures.push(format!("GL vs reference: {e}"));
            }
        }
        if set == ShaderSet::Corrected {
            if let Some(p) = property {
                let gl = widen(&r.gl);
                for (name, pixels) in [("GL", &gl), ("reference", &r.reference.pixels)] {
                    let frame = Frame {
                        pixels,
                        covered: &r.reference.covered,
                        combo,
                    };
                    if let Err(e) = p(&frame) {
                        reference_failed |= name == "reference";
                        failures.push(format!("{name}: defined behaviour not met: {e}"));
                    }
                }
            }
            if let Some((build, twin_bound)) = twin {
                let t = render_both(gpu, build, set, combo)?;
                let pairs = [
                    ("GL", gl8.clone(), quantize(&t.gl, w, h)),
                    ("reference", ref8.clone(), t.reference.to_rgba8()),
                ];
                for (name, a, b) in pairs {
                    let m = compare(&a, &b, &opts)?;
                    if let Err(e) = within(&m, &twin_bound) {
                        reference_failed |= name == "reference";
                        failures.push(format!("{name}: differs from its twin scene: {e}"));
                    }
                }
            }
        }
        samples.push(Sample {
            case: case.name,
            set,
            combo,
            gl_nonfinite,
            reference_nonfinite,
            metrics,
            covered: r.reference.covered_count(),
            silhouette_ties: 0,
            defined,
            failures,
            reference_failed,
            refused: None,
        });
    }
    Ok(samples)
}

/// Cases on which Mesa's fixed-function pipeline does not take the behaviour the shader
/// sets and the reference define, with what it does instead: the legacy rows record the
/// difference (`differs`) and do not require agreement.
pub(crate) const LEGACY_DIVERGES: &[(&str, &str)] = &[(
    "singular-scale",
    "Mesa replaces the inverse of a singular modelview with the identity (`matrix_invert` in \
     src/mesa/math/m_matrix.c), so the pipeline lights with the untransformed object-space \
     normals; the shader sets and the reference use the adjugate, which keeps the surviving \
     directions",
)];

/// What Mesa's pipeline does instead on `case`, where it differs ([`LEGACY_DIVERGES`]).
pub(crate) fn legacy_divergence(case: &str) -> Option<&'static str> {
    LEGACY_DIVERGES
        .iter()
        .find(|(name, _)| *name == case)
        .map(|(_, why)| *why)
}

/// Renders `case` on the legacy fixed-function pipeline under [`FIXED_FUNCTION_COMBOS`]
/// and checks each image against the reference's fixed-function set (8-bit: the pipeline's
/// framebuffer is RGBA8, so NaN cannot be seen there and the NaN column is the
/// reference's). A scene the pipeline refuses must be refused by the reference too.
///
/// The samples carry [`ShaderSet::FixedFunction`]; the report labels them `legacy`.
pub(crate) fn run_legacy_case(legacy: &LegacyRenderer, case: &Case) -> Result<Vec<Sample>> {
    let set = ShaderSet::FixedFunction;
    let bound = match case.kind {
        Kind::Refused(needle) => return Ok(vec![refused_as_required(case, set, needle)]),
        Kind::Render { bound, .. } => bound,
    };
    let mut samples = Vec::new();
    for &combo in &FIXED_FUNCTION_COMBOS {
        let mut scene = (case.scene)()?;
        set_options(&mut scene, set, combo);
        let reference = reference::render_linear(&scene);
        let pipeline = match legacy.render(&scene) {
            Ok(image) => image,
            Err(e @ Error::Refused { .. }) => {
                let rendered = reference.is_ok();
                samples.push(Sample::refused(
                    case.name,
                    set,
                    combo,
                    "the pipeline",
                    &e,
                    rendered,
                ));
                continue;
            }
            Err(e) => return Err(e),
        };
        let reference = reference?;
        let opts = CompareOptions {
            background: Some(background8()),
            mask: None,
        };
        let metrics = compare(&pipeline, &reference.to_rgba8(), &opts)?;
        let reference_nonfinite = reference.nonfinite_count();
        let defined = legacy_divergence(case.name).is_none();
        let mut failures = Vec::new();
        if reference_nonfinite > 0 {
            failures.push(format!(
                "{reference_nonfinite} NaN/Inf channels in the reference image"
            ));
        }
        if let (true, Err(e)) = (defined, within(&metrics, &bound)) {
            failures.push(format!("legacy vs reference: {e}"));
        }
        samples.push(Sample {
            case: case.name,
            set,
            combo,
            gl_nonfinite: 0,
            reference_nonfinite,
            metrics,
            covered: reference.covered_count(),
            silhouette_ties: 0,
            defined,
            reference_failed: reference_nonfinite > 0,
            failures,
            refused: None,
        });
    }
    Ok(samples)
}

fn empty_metrics() -> Metrics {
    Metrics {
        max_abs_lsb: 0,
        rmse_lsb: 0.0,
        psnr_db: f64::INFINITY,
        share_over_1_lsb: 0.0,
        share_over_2_lsb: 0.0,
        coverage_mismatches: 0,
        compared_pixels: 0,
        masked_pixels: 0,
        flip_mean: 0.0,
    }
}

/// The case named `name`.
pub(crate) fn case(name: &str) -> Option<Case> {
    cases().into_iter().find(|c| c.name == name)
}
