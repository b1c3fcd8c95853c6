//! What the integration tests (those that run the `blinn-phong` binary or need a process of
//! their own) share: temporary folders. The helpers of the tests inside the crate are in
//! `src/tests/common/`.
#![allow(dead_code)]

mod tempdir;

pub use tempdir::*;
