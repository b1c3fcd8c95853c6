//! A headless OpenGL 3.3 port of the Blinn-Phong tutorial: flat, Gouraud and Phong shading
//! with the Phong and Blinn-Phong reflection models.
//!
//! A library user loads a scene, renders it with a backend and compares two images:
//!
//! - the scene file: [`Scene`] (parsed and validated from TOML; [`Scene::bundled_default`]
//!   is the tutorial's bunny) and the types of its fields ([`Output`], [`Camera`],
//!   [`RenderOptions`], [`Light`], [`Object`], [`Material`], ... and the tutorial's models
//!   [`ShadingModel`], [`ReflectionModel`], [`ShaderSet`]); [`LoadedScene`] is a scene with
//!   its meshes, materials and textures loaded;
//! - the backends: [`Backends`] renders a loaded scene with any [`Backend`] (OpenGL 3.3,
//!   the CPU reference in f64, the analytic ray caster, OpenGL's fixed-function pipeline);
//!   the GL [`Renderer`] uploads a scene once and draws it many times; [`DeviceSelector`]
//!   picks the EGL device;
//! - measurement: [`compare`] gives the [`Metrics`] of two images, [`difference_map`] a heat
//!   map of their difference, [`write_png`] writes either to a file;
//! - [`run_cli`] is the `blinn-phong` command.
//!
//! ```
//! use blinn_phong::{Backend, Backends, CompareOptions, DeviceSelector, LoadedScene, Scene};
//!
//! # fn main() -> blinn_phong::Result<()> {
//! let mut scene = Scene::bundled_default();
//! scene.output.width = 64;
//! scene.output.height = 48;
//! let loaded = LoadedScene::load(scene)?;
//!
//! let mut backends = Backends::new(DeviceSelector::Auto);
//! let gl = backends.render(Backend::Gl, &loaded)?;
//! let reference = backends.render(Backend::Reference, &loaded)?;
//! assert_eq!(gl.dimensions(), (64, 48));
//!
//! let metrics = blinn_phong::compare(&gl, &reference, &CompareOptions::default())?;
//! assert!(metrics.max_abs_lsb <= 2, "GL and the reference differ: {}", metrics.to_table());
//! # Ok(())
//! # }
//! ```
//!
//! Inside, the crate is built in layers, each depending only on those below it
//! (ARCHITECTURE.md): `scene` (the scene file, loading, the f64 frame uniforms, the skip
//! decisions every backend takes), `gl` (the only `unsafe`: EGL contexts and GL objects that
//! free themselves), `pipeline` (the shader sets, each one module), `backend` (the four
//! renderers), `lab` (comparison, benchmarks, the stress suite, accuracy and their reports)
//! and `cli` (the commands).
#![deny(missing_docs)]
#![deny(unsafe_code)]

mod backend;
mod bundled;
mod cli;
mod error;
mod files;
mod gl;
mod lab;
mod output;
mod pipeline;
mod priority;
mod progress;
mod scene;
#[cfg(test)]
mod tests;

pub use backend::opengl::{GpuScene, Renderer};
pub use backend::{Backend, Backends};
pub use cli::main as run_cli;
pub use error::{Error, Refusal, Result};
pub use gl::live_objects as live_gl_objects;
pub use gl::terminate_displays as terminate_egl_displays;
pub use gl::{ColorFormat, DEVICE_ENV, DeviceSelector, GlInfo, ShaderError, UniformMismatch};
pub use lab::compare::{CompareOptions, Metrics, compare, difference_map};
pub use output::write_png;
pub use scene::lighting::{FlatMethod, Origin, ReflectionModel, ShaderSet, ShadingModel, Terms};
pub use scene::load::LoadedScene;
pub use scene::{
    BackMaterial, Camera, DEFAULT_GLOBAL_AMBIENT, DEFAULT_SCENE_TOML, Import, Light, LightSource,
    Lighting, Limits, MAX_LIGHTS, Material, NormalMode, Object, Output, RenderOptions, Scene,
    Shape, View,
};
pub use scene::{LoadWarning, MeshNormals, WarningKind, Warnings};
