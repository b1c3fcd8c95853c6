//! The command line: the parser, the flags every rendering command shares, and how an error
//! becomes one line on stderr and an exit status. Each command is one file.

mod accuracy;
mod bench;
mod check;
mod compare;
mod framing;
mod grid;
mod info;
mod legacy_report;
mod render;
mod render_batch;
mod shaders;
mod stress;
mod tutorial;
pub(crate) mod values;
mod view;

use std::error::Error as _;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Args, CommandFactory, Parser, Subcommand};

use crate::gl::{DEVICE_ENV, DeviceSelector};
use crate::scene::lighting::{FlatMethod, Origin, ReflectionModel, ShaderSet, ShadingModel, Terms};
use crate::scene::{MeshNormals, Object, PointSize, Scene, Shape, View};
use crate::{Error, Result};

#[derive(Parser)]
#[command(
    name = "blinn-phong",
    version,
    about = "Headless OpenGL 3.3 port of the Blinn-Phong tutorial"
)]
struct Cli {
    /// Device: auto, software, hardware, an index, or part of a name (`view` and `shaders`
    /// use none).
    #[arg(
        long,
        global = true,
        env = DEVICE_ENV,
        default_value = "auto",
        value_parser = values::device,
    )]
    device: DeviceSelector,
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Render a scene file (or the bundled bunny) to a PNG.
    Render(render::RenderArgs),
    /// Print the EGL devices and the OpenGL context this machine gives; with a MODEL, what
    /// the model file holds (parts, triangles, materials, textures, bounds, up axis),
    /// without rendering it.
    Info(info::InfoArgs),
    /// Compare two backends on a scene, or two PNGs: metrics, difference map, exit code.
    ///
    /// Exit code 0 when within --max-rmse / --max-lsb (or when no bound is given), 1 when
    /// not, 2 on an error (as diff(1) does).
    Compare(compare::CompareArgs),
    /// Regenerate the accuracy report: GL against the reference for every combination, and
    /// the shading models on spheres of 8 to 1024 segments against the exact sphere.
    Accuracy(accuracy::AccuracyArgs),
    /// Run the numerical stress suite (src/lab/stress) and write STABILITY.md.
    ///
    /// With --case, --random or --far, run that study alone (the report's notes quote
    /// them). Exit code 0 when every check holds, 1 when one fails (the report lists them).
    Stress(stress::StressArgs),
    /// Regenerate LEGACY.md and its images (docs/legacy/): the shader sets against OpenGL's
    /// fixed-function pipeline.
    LegacyReport(legacy_report::LegacyReportArgs),
    /// Show a scene in a window: drag to orbit, wheel to zoom, keys 1/2/3 B T arrows A D H
    /// +/- R S Esc (in a build with the cargo feature `viewer`).
    View(view::ViewArgs),
    /// Time the six combinations on a scene (median frame time, wall clock around glFinish).
    Bench(bench::BenchArgs),
    /// Render the six combinations of a scene and tile them: columns flat, Gouraud, Phong;
    /// rows Phong, Blinn-Phong, each labelled.
    Grid(grid::GridArgs),
    /// Write every shader variant's complete source (for glslangValidator).
    Shaders(shaders::ShadersArgs),
    /// Render scenes and compare each with its baseline: one line per scene, JUnit XML and
    /// an HTML report on request, --update to write the baselines.
    ///
    /// Exit code 0 when every scene passes, 1 when one fails, 2 on an error (as compare).
    Check(check::CheckArgs),
    /// Measure where the model lies in rendered PNGs: coverage, bounding box, framed or not.
    ///
    /// Framed: pixels other than the background cover 10% to 80% of the image and none is
    /// on its border. Exit code 0 when every image is framed, 1 when one is not.
    Framing(framing::FramingArgs),
    /// Follow the tutorial: its shaders as printed and how each error is corrected.
    Tutorial(tutorial::TutorialArgs),
}

/// The flags that override a scene's settings (shared by every command that renders).
#[derive(Args, Debug, Default, PartialEq)]
struct OverrideArgs {
    /// Where lighting is evaluated.
    #[arg(long, value_enum)]
    shading: Option<ShadingModel>,
    /// Which specular term.
    #[arg(long, value_enum)]
    reflection: Option<ReflectionModel>,
    /// Shader family.
    #[arg(long, value_enum)]
    shaders: Option<ShaderSet>,
    /// How flat shading gets its face normal.
    #[arg(long, value_enum)]
    flat_method: Option<FlatMethod>,
    /// What the coordinates sent to the shaders are relative to: the camera (precise far
    /// from the world origin) or the world origin (the tutorial's way).
    #[arg(long, value_enum)]
    origin: Option<Origin>,
    /// Which terms are lit (the tutorial set's steps: ambient, ambient-diffuse, all).
    #[arg(long, value_enum)]
    terms: Option<Terms>,
    /// Light the specular term on the side turned away from the light too: the tutorial's
    /// rule "specular only where N . L > 0" dropped, to show what it prevents (the tutorial
    /// set only; `[render] specular_guard = false`).
    #[arg(long)]
    no_specular_guard: bool,
    /// Every object's shininess (the specular exponent, front and back), over the scene's
    /// and the MTL file's.
    #[arg(long, value_name = "EXPONENT", value_parser = values::shininess, allow_hyphen_values = true)]
    shininess: Option<f32>,
    /// Image size, WIDTHxHEIGHT.
    #[arg(long, value_name = "WxH", value_parser = values::size)]
    size: Option<(u32, u32)>,
    /// The side of a point cloud's squares, in pixels, 1 to 64 (`[render] point_size`;
    /// 3 by default).
    #[arg(long, value_name = "PIXELS", value_parser = values::point_size)]
    point_size: Option<f32>,
    /// Render this model instead of the scene's objects (keeping the first object's
    /// material; without a scene file, the model's own materials, the bundled bunny's
    /// where it has none), with the camera fitted to it.
    #[arg(long, value_name = "PATH")]
    mesh: Option<PathBuf>,
    /// Refuse a mesh file when its loader skips or guesses anything (`[import] strict`).
    #[arg(long)]
    strict: bool,
    /// Which normals mesh files get: the file's checked against the winding and corrected
    /// (auto, the default), the file's as given, smooth or faceted (`[import] normals`).
    #[arg(long, value_enum)]
    normals: Option<MeshNormals>,
    /// Fit the camera to the model, seen from this side (implied by --mesh: three-quarter).
    #[arg(long, value_enum)]
    view: Option<View>,
    /// The model's up axis, when the camera is fitted: auto (the default with --mesh)
    /// decides it per model and says why under --verbose and in `info`.
    /// [possible values: auto, +y, -y, +z, -z, +x, -x]
    #[arg(long, value_name = "AXIS", value_parser = values::up_axis, allow_hyphen_values = true)]
    up: Option<values::UpArg>,
    /// Where the camera comes from: the scene's (fitted with --mesh; the default) or the
    /// model file's (`file`: a glTF file's first camera; `[import] camera`).
    #[arg(long, value_enum, value_name = "FROM")]
    camera: Option<crate::scene::Source>,
    /// Where the lights come from: the scene's (the key light with --mesh; the default) or
    /// the model file's (`file`: a glTF file's KHR_lights_punctual lights, at most 8;
    /// `[import] lights`).
    #[arg(long, value_enum, value_name = "FROM")]
    lights: Option<crate::scene::Source>,
}

impl OverrideArgs {
    /// Whether any override is given.
    fn any(&self) -> bool {
        *self != OverrideArgs::default()
    }

    /// Sets what the flags give, then validates the scene.
    ///
    /// `--mesh` replaces all objects with a single object drawing that mesh, with the
    /// identity transform and the first object's material (its texture included), and fits
    /// the camera to it (`[camera] fit`); so does `--view`, to the scene's objects. The path
    /// is used as given (relative to the working directory, not to the scene file).
    fn apply(&self, scene: &mut Scene) -> Result<()> {
        let render = &mut scene.render;
        set(&mut render.shading, self.shading);
        set(&mut render.reflection, self.reflection);
        set(&mut render.shaders, self.shaders);
        set(&mut render.flat_method, self.flat_method);
        set(&mut render.origin, self.origin);
        scene.import.strict |= self.strict;
        set(&mut scene.import.normals, self.normals);
        set(&mut render.terms, self.terms);
        render.specular_guard &= !self.no_specular_guard;
        set(&mut render.point_size, self.point_size.map(PointSize));
        if let Some((width, height)) = self.size {
            scene.output.width = width;
            scene.output.height = height;
        }
        if let Some(mesh) = &self.mesh {
            if mesh.as_os_str().is_empty() {
                return Err(Error::invalid("mesh", "the path is empty"));
            }
            let (material, fallback) = scene
                .objects
                .first()
                .map(|o| (o.material.clone(), o.fallback_material.clone()))
                .unwrap_or_default();
            let mut object = Object::with_shape(Shape::Mesh(mesh.clone()));
            object.material = material;
            object.fallback_material = fallback;
            scene.objects = vec![object];
            scene.camera.fit = true;
            // A model file says nothing of its up axis: decide it, unless --up gives it.
            scene.camera.auto_up = true;
        }
        if let Some(shininess) = self.shininess {
            for object in &mut scene.objects {
                object.material.shininess = Some(shininess);
                if let Some(back) = &mut object.material.back {
                    back.shininess = Some(shininess);
                }
            }
        }
        match self.up {
            Some(values::UpArg::Auto) => scene.camera.auto_up = true,
            Some(values::UpArg::Axis(v)) => {
                scene.camera.up = v;
                scene.camera.auto_up = false;
            }
            None => {}
        }
        if let Some(view) = self.view {
            scene.camera.view = view;
            scene.camera.fit = true;
        }
        set(&mut scene.import.camera, self.camera);
        set(&mut scene.import.lights, self.lights);
        if scene.import.camera == crate::scene::Source::File {
            let framing = [("--view", self.view.is_some()), ("--up", self.up.is_some())];
            if let Some((flag, _)) = framing.iter().find(|(_, given)| *given) {
                return Err(Error::invalid(
                    *flag,
                    "frames a fitted camera; --camera file takes the file's camera as it is",
                ));
            }
        }
        if scene.camera.auto_up && !scene.camera.fit {
            return Err(Error::invalid(
                "--up",
                "auto decides the up axis of a fitted camera: add --mesh or --view",
            ));
        }
        scene.validate()?;
        // What the scene's shader set refuses, as any backend's check would.
        crate::pipeline::check_scene(scene, scene.render.shaders)
    }
}

fn set<T>(field: &mut T, value: Option<T>) {
    if let Some(v) = value {
        *field = v;
    }
}

/// Loads `scene`'s meshes and textures, printing what the mesh loaders skipped or guessed
/// to stderr (one line per kind; under `--strict` the first is the error instead).
fn load_objects(scene: Scene) -> Result<crate::scene::load::LoadedScene> {
    let loaded = crate::scene::load::LoadedScene::load(scene)?;
    eprint!("{}", loaded.warnings);
    Ok(loaded)
}

/// The scene file at `path` (the bundled default when `None`) with the overrides applied;
/// an override the scene refuses names the file.
fn load_scene(path: Option<&Path>, overrides: &OverrideArgs) -> Result<Scene> {
    let mut scene = match path {
        Some(p) => Scene::load(p)?,
        // The bundled scene's light is the default look: a fitted camera places it.
        None => Scene {
            default_lights: true,
            ..Scene::bundled_default()
        },
    };
    if path.is_none() && overrides.mesh.is_some() {
        // No scene was asked for: the bunny's material is only the look of a model file
        // that has none of its own (no MTL, no glTF material), not an override of it.
        for o in &mut scene.objects {
            o.fallback_material = Some(std::mem::take(&mut o.material));
        }
    }
    overrides.apply(&mut scene).map_err(|e| match path {
        Some(p) => e.in_file(p),
        None => e,
    })?;
    if let Some(mesh) = &overrides.mesh {
        // The flag, not only the path: the loader's error would not say where it came from.
        std::fs::metadata(mesh)
            .map_err(|e| Error::invalid(format!("--mesh {}", mesh.display()), e.to_string()))?;
    }
    Ok(scene)
}

/// 0 when `ok`, else 1: a check that ran and did not hold.
fn status(ok: bool) -> ExitCode {
    if ok {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    }
}

fn run(cli: &Cli) -> Result<ExitCode> {
    let device = &cli.device;
    let done = |r: Result<()>| r.map(|()| ExitCode::SUCCESS);
    match &cli.command {
        Command::Render(args) => done(render::run(args, device)),
        Command::Compare(args) => compare::run(args, device).map(status),
        Command::Bench(args) => done(bench::run(args, device)),
        Command::View(args) => done(view::run(args)),
        Command::Stress(args) => stress::run(args, device).map(status),
        Command::Accuracy(args) => done(accuracy::run(args, device)),
        Command::LegacyReport(args) => done(legacy_report::run(args, device)),
        Command::Grid(args) => done(grid::run(args, device)),
        Command::Info(args) => done(info::run(args, device)),
        Command::Shaders(args) => done(shaders::run(args)),
        Command::Check(args) => check::run(args, device),
        Command::Framing(args) => framing::run(args).map(status),
        Command::Tutorial(args) => tutorial::run(args, device),
    }
}

/// The `blinn-phong` command: parses `args` (the program's name first, as
/// [`std::env::args_os`] gives them), runs the command and turns an error into one line on
/// stderr. The exit status is 0 on success, 1 on a failure or bad input, a command line
/// refused included (2 for `compare` and `check` errors, as diff(1) does).
///
/// `blinn-phong --help` lists the commands: `render`, `info`, `compare`, `accuracy`,
/// `stress`, `legacy-report`, `view`, `bench`, `grid`, `shaders` and `check`.
pub fn main<I, T>(args: I) -> ExitCode
where
    I: IntoIterator<Item = T>,
    T: Into<std::ffi::OsString> + Clone,
{
    let args: Vec<std::ffi::OsString> = args.into_iter().map(Into::into).collect();
    let cli = match Cli::try_parse_from(&args) {
        Ok(cli) => cli,
        Err(e) => return refused_value(e, &args),
    };
    let compare = matches!(cli.command, Command::Compare(_) | Command::Check(_));
    run(&cli).unwrap_or_else(|e| fail(&e, compare))
}

/// Prints `error` as the one line every failure gives; the exit status is 1, or 2 for
/// `compare` (which keeps 1 for "outside the bounds", as diff(1) does).
fn fail(error: &Error, compare: bool) -> ExitCode {
    eprintln!("blinn-phong: error: {error}");
    ExitCode::from(if compare { 2 } else { 1 })
}

/// A command line clap refuses. Help and the version are printed as clap prints them
/// (stdout, exit status 0; the help that a bare `blinn-phong` gives, on stderr, 2). Anything
/// else ends as any other error does ([`fail`]: one line, exit status 1, or 2 for `compare`
/// and `check`): a value that one of [`values`]' parsers refuses (`--size 0x0`,
/// `--background 1,2`) is this crate's [`Error`]; clap's own refusals (a mistyped flag, a
/// value not among the possible ones) become [`usage_line`].
fn refused_value(e: clap::Error, args: &[std::ffi::OsString]) -> ExitCode {
    use clap::error::ErrorKind;
    if matches!(
        e.kind(),
        ErrorKind::DisplayHelp
            | ErrorKind::DisplayVersion
            | ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand
    ) {
        e.exit();
    }
    // The parse stopped at the refusal; again, leniently, for the command's name.
    let command = Cli::command()
        .ignore_errors(true)
        .try_get_matches_from(args)
        .ok()
        .and_then(|m| m.subcommand_name().map(str::to_owned));
    let compare = matches!(command.as_deref(), Some("compare" | "check"));
    match e.source().and_then(|s| s.downcast_ref::<Error>()) {
        Some(error) => fail(error, compare),
        None => {
            eprintln!("blinn-phong: error: {}", usage_line(&e, command.as_deref()));
            ExitCode::from(if compare { 2 } else { 1 })
        }
    }
}

/// clap's refusal as one line: its first line, clap's suggestion in brackets, and the
/// command's `--help`: `unexpected argument '--sise' (did you mean --size?); see
/// blinn-phong render --help`.
fn usage_line(e: &clap::Error, command: Option<&str>) -> String {
    use clap::error::{ContextKind, ContextValue};
    let rendered = e.render().to_string();
    let first = rendered.lines().next().unwrap_or_default();
    let first = first.strip_prefix("error: ").unwrap_or(first);
    let mut line = first.strip_suffix(" found").unwrap_or(first).to_owned();
    let one = |kind| match e.get(kind) {
        Some(ContextValue::String(s)) => Some(s.clone()),
        Some(ContextValue::Strings(v)) => v.first().cloned(),
        _ => None,
    };
    let suggested = one(ContextKind::SuggestedArg)
        .or_else(|| one(ContextKind::SuggestedValue))
        .or_else(|| one(ContextKind::SuggestedSubcommand));
    if let Some(s) = suggested {
        line.push_str(&format!(" (did you mean {s}?)"));
    } else if let Some(ContextValue::Strings(values)) = e.get(ContextKind::ValidValue)
        && !values.is_empty()
    {
        line.push_str(&format!(" (possible values: {})", values.join(", ")));
    }
    match command {
        Some(c) => line.push_str(&format!("; see blinn-phong {c} --help")),
        None => line.push_str("; see blinn-phong --help"),
    }
    line
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(args: &[&str]) -> std::result::Result<Cli, clap::Error> {
        Cli::try_parse_from(std::iter::once("blinn-phong").chain(args.iter().copied()))
    }

    fn overrides(args: &[&str]) -> OverrideArgs {
        let mut full = vec!["render"];
        full.extend_from_slice(args);
        match parse(&full).unwrap().command {
            Command::Render(r) => r.overrides,
            _ => unreachable!(),
        }
    }

    #[test]
    fn the_parser_is_consistent() {
        Cli::command().debug_assert();
    }

    #[test]
    fn device_is_global_before_or_after_the_command() {
        for args in [
            &["--device", "software", "render"][..],
            &["render", "--device", "software"],
            &["compare", "a.png", "b.png", "--device=sw"],
            &["info", "--device", "software"],
        ] {
            assert_eq!(
                parse(args).unwrap().device,
                DeviceSelector::Software,
                "{args:?}"
            );
        }
        assert_eq!(
            parse(&["bench", "--device", "2"]).unwrap().device,
            DeviceSelector::Index(2)
        );
        assert_eq!(
            parse(&["grid", "--device", "llvm"]).unwrap().device,
            DeviceSelector::Name("llvm".into())
        );
    }

    #[test]
    fn a_refused_size_is_this_crates_error() {
        let e = parse(&["render", "--size", "0x0"]).err().unwrap();
        assert_eq!(e.kind(), clap::error::ErrorKind::ValueValidation);
        let ours = e.source().and_then(|s| s.downcast_ref::<Error>()).unwrap();
        assert!(ours.to_string().contains("width is 0"), "{ours}");
        // clap's own refusals are not.
        let e = parse(&["render", "--origin", "eye"]).err().unwrap();
        assert!(e.source().and_then(|s| s.downcast_ref::<Error>()).is_none());
    }

    const TWO_OBJECTS: &str = r#"
        [render]
        reflection = "phong"
        [[object]]
        primitive = "cube"
        translate = [1.0, 2.0, 3.0]
        [object.material]
        shininess = 7.0
        [[object]]
        primitive = "sphere"
    "#;

    fn two_objects() -> Scene {
        Scene::from_toml_str(TWO_OBJECTS, Path::new("/"), Path::new("two.toml")).unwrap()
    }

    #[test]
    fn overrides_apply_and_revalidate() {
        let mut s = two_objects();
        let material = s.objects[0].material.clone();
        let o = overrides(&[
            "--shading",
            "flat",
            "--flat-method",
            "duplicate",
            "--size",
            "32x16",
            "--mesh",
            "other.obj",
        ]);
        assert!(o.any());
        o.apply(&mut s).unwrap();
        assert_eq!(s.render.shading, ShadingModel::Flat);
        assert_eq!(s.render.reflection, ReflectionModel::Phong); // untouched
        assert_eq!(s.render.shaders, ShaderSet::Corrected); // untouched
        assert_eq!(s.render.flat_method, FlatMethod::Duplicate);
        assert_eq!((s.output.width, s.output.height), (32, 16));
        assert_eq!(s.objects.len(), 1);
        assert_eq!(s.objects[0].shape, Shape::Mesh(PathBuf::from("other.obj")));
        assert_eq!(s.objects[0].material, material);
        assert_eq!(s.objects[0].translate, [0.0; 3]);
        assert_eq!(s.objects[0].scale, [1.0; 3]);
        assert!(!overrides(&[]).any());
    }

    #[test]
    fn an_override_the_scene_refuses_names_the_key() {
        let mut s = two_objects();
        s.lights = vec![s.lights[0]; 2];
        // `apply` ends with the shader set's check.
        let e = overrides(&["--shaders", "tutorial"])
            .apply(&mut s)
            .unwrap_err();
        assert!(e.to_string().contains("one light"), "{e}");
        // (clap refuses `--mesh ""` itself.)
        let empty = OverrideArgs {
            mesh: Some(PathBuf::new()),
            ..OverrideArgs::default()
        };
        let e = empty.apply(&mut two_objects()).unwrap_err();
        assert!(
            matches!(e, Error::Invalid { ref what, .. } if what == "mesh"),
            "{e}"
        );
    }
}
