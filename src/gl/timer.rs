//! `GL_TIME_ELAPSED` timer queries, for drivers where they measure what they claim.
//!
//! llvmpipe bins the query per tile and reports a few microseconds for frames of
//! milliseconds (see `../shared/REFERENCE.md`), so [`timer_queries_valid`] says no there and
//! callers time by wall clock around `glFinish` instead.

use std::sync::Arc;
use std::time::Duration;

use glow::HasContext;

use crate::error::{Error, Result};

use super::GlInfo;

/// Whether `GL_TIME_ELAPSED` gives the GPU time of the commands it brackets on this driver:
/// not on llvmpipe (wrong by orders of magnitude), yes elsewhere (softpipe, GPUs).
pub(crate) fn timer_queries_valid(info: &GlInfo) -> bool {
    !info.renderer.to_ascii_lowercase().contains("llvmpipe")
}

/// One `GL_TIME_ELAPSED` query object.
pub(crate) struct TimerQuery {
    gl: Arc<glow::Context>,
    raw: glow::Query,
}

impl TimerQuery {
    /// Creates the query object.
    pub(crate) fn new(gl: &Arc<glow::Context>) -> Result<Self> {
        // SAFETY: a plain object creation on the current context.
        let raw = unsafe { gl.create_query() }.map_err(Error::Gl)?;
        super::count_objects(1, true);
        Ok(TimerQuery {
            gl: Arc::clone(gl),
            raw,
        })
    }

    /// Starts timing the commands that follow.
    pub(crate) fn begin(&self) {
        // SAFETY: the query is alive; no other TIME_ELAPSED query is active (callers pair
        // begin and end).
        unsafe { self.gl.begin_query(glow::TIME_ELAPSED, self.raw) }
    }

    /// Stops timing.
    pub(crate) fn end(&self) {
        // SAFETY: ends the query begun by `begin`.
        unsafe { self.gl.end_query(glow::TIME_ELAPSED) }
    }

    /// The GPU time between `begin` and `end`, waiting for it if need be.
    pub(crate) fn elapsed(&self) -> Result<Duration> {
        // SAFETY: the query has been ended; QUERY_RESULT blocks until it is available.
        let ns = unsafe {
            self.gl
                .get_query_parameter_u64(self.raw, glow::QUERY_RESULT)
        };
        super::check_error(&self.gl, "reading a timer query")?;
        Ok(Duration::from_nanos(ns))
    }
}

impl Drop for TimerQuery {
    fn drop(&mut self) {
        // SAFETY: created on this context, deleted once.
        unsafe { self.gl.delete_query(self.raw) }
        super::count_objects(1, false);
    }
}
