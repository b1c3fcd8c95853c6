//! Helpers shared by the tests in `src/tests/`, one file per job: the renderers (fail loudly
//! without EGL), scenes from TOML text, an independent camera model in f64, pixels and
//! image comparison, failure images under `target/test-output/`, and temporary folders.
//!
#![allow(dead_code)]

mod camera;
mod context;
mod failures;
mod images;
mod scenes;
// One source for both test builds: the integration tests of tests/ use it too.
#[path = "../../../tests/common/tempdir.rs"]
mod tempdir;

// Each crate uses some of these.
#[allow(unused_imports)]
pub use self::{camera::*, context::*, failures::*, images::*, scenes::*, tempdir::*};

/// The repository root: scene paths in the tests' TOML are relative to it.
pub const ROOT: &str = env!("CARGO_MANIFEST_DIR");
