//! The tests that reach inside the crate, by topic (they were integration tests under
//! `tests/` while the crate exported its internals). Helpers shared by every topic are in
//! [`common`]; a topic that is a folder has its own `support`.
//!
//! Every expected value comes from geometry and the lighting equations evaluated here in
//! f64, never from the renderer's own output. Tests that render need an EGL OpenGL 3.3
//! context and fail (do not skip) without one. What runs the `blinn-phong` binary, and the
//! soak test (it counts GL objects over its whole process), stays in `tests/`.

mod analytic;
mod batch;
mod bench;
pub(crate) mod common;
mod context;
mod cutout;
mod falloff;
pub(crate) mod formats;
mod framing;
mod fuzz_loaders;
mod gltf;
mod gltf_view;
mod legacy;
mod loaders;
mod normals;
mod pipeline;
mod points;
mod quality;
mod quirks;
mod reference;
mod render;
mod scenes;
mod sharing;
mod skips;
mod snapshots;
mod stress;
mod tutorial;
mod two_sided;
