//! Bad input never crashes the loaders: OBJ, MTL, textures and scene files.
//!
//! Two halves:
//!
//! - a table of hand-made bad inputs per loader (empty, truncated, binary, UTF-16, indices
//!   out of range, NaN and 1e308, faces of more than 3 vertices, lines and points only,
//!   huge counts, files over the size limits), each of which must give a clear error (or
//!   the documented result);
//! - proptest-driven byte mutation of real inputs (the bundled assets and small seeds), a
//!   few seconds per loader, where every input must return (`Ok` or `Err`) without a panic,
//!   within [`watch::TIME_LIMIT`], and without a single allocation above
//!   [`watch::ALLOC_LIMIT`].
//!
//! Each loader call runs on its own thread ([`watch::bounded`]); `catch_unwind` there only
//! turns a panic into a test failure that names the input.
//!
//! One module per loader for the hand-made inputs, `fuzz` for the mutations; what they
//! share is in `watch` (the three properties), `inputs` (bad bytes and mutations) and
//! `src/tests/common/` (temporary folders).

use crate::tests::common;

mod fuzz;
mod gltf;
mod inputs;
mod mtl;
mod obj;
mod scenes;
mod textures;
// The allocator that watches allocations (a `#[global_allocator]` of the test binary,
// per thread) is the only `unsafe` outside `gl`.
#[allow(unsafe_code)]
mod watch;
