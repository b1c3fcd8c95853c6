//! Rendering tests. Every expected value comes from geometry and the lighting equations
//! evaluated here in f64, never from the renderer's output.
//!
//! Each test needs an EGL OpenGL 3.3 context and fails (does not skip) without one.
//!
//! One module per concern; what they share is in `support` (this topic's scenes and the
//! lighting equation) and `src/tests/common/` (what every topic shares: the renderer,
//! the camera model, image comparison, failure images).

use crate::tests::common;

mod camera;
mod flat;
mod highlights;
mod lights;
mod programs;
mod sets;
mod shading;
mod support;
mod textures;
