//! The fixed-function pipeline two ways: OpenGL's own (the legacy backend, on a
//! compatibility-profile context) and the `fixed-function` shader set (GLSL 3.30 on the
//! core-profile context). They must agree; the tutorial and corrected sets must show each
//! documented difference from them; what the pipeline refuses must be refused clearly.
//!
//! Failure images (both renders and the difference map) go to
//! `target/test-output/legacy/`.
//!
//! One module per concern; what they share is in `support` and `src/tests/common/`.

use crate::tests::common;

mod colors;
mod context;
mod differences;
mod parity;
mod programs;
mod refusals;
mod skips;
mod support;
