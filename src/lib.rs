//! A headless OpenGL 3.3 port of the Blinn-Phong tutorial: flat, Gouraud and Phong shading
//! with the Phong and Blinn-Phong reflection models.
//!
//! The crate is built in layers, each depending only on those below it (ARCHITECTURE.md):
//!
//! - [`scene`]: the scene file (schema, TOML layer, validation), loading of meshes,
//!   materials and textures, the f64 frame uniforms, the skip decisions every backend takes;
//! - [`gl`]: the only `unsafe`: EGL contexts and GL objects that free themselves;
//! - [`pipeline`]: the shader sets (tutorial, corrected, fixed-function), each one module;
//! - [`backend`]: the OpenGL renderer (with turntable and viewer), the CPU reference, the
//!   analytic ray caster and OpenGL's own fixed-function pipeline;
//! - [`lab`]: measurement: image comparison, benchmarks, the stress suite, accuracy and
//!   their reports.
#![deny(missing_docs)]
#![deny(unsafe_code)]

pub mod backend;
pub mod error;
pub mod files;
pub mod gl;
pub mod lab;
pub mod output;
pub mod pipeline;
pub mod scene;

pub use error::{Error, Result};
