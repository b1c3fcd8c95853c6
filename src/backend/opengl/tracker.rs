//! The GL renderer's state tracker: what it last set on its context, so that a frame sets a
//! uniform or a piece of state only when it changes (the `redundant_state` skip,
//! [`crate::scene::skip::Skips`]).

use std::collections::HashMap;

use crate::pipeline::Variant;

/// What the renderer last set on its context: a frame sets a uniform or a piece of state
/// only when it differs. Keys are plain data; a new scene (or an upload, which binds
/// objects of its own) forgets everything.
#[derive(Debug, Default)]
pub(crate) struct Tracker {
    scene: u64,
    fixed_state: bool,
    cull: Option<bool>,
    program: Option<Variant>,
    texture: Option<usize>,
    frame: HashMap<Variant, u64>,
    object: HashMap<Variant, (usize, u64)>,
}

impl Tracker {
    /// Forgets everything.
    pub(crate) fn invalidate(&mut self) {
        *self = Tracker::default();
    }

    /// Forgets the culling state and the bound program (the occlusion queries change
    /// both).
    pub(crate) fn forget_bindings(&mut self) {
        self.cull = None;
        self.program = None;
    }

    /// Starts a frame of scene `id`; with `enabled` false, every question below answers
    /// "set it" (every uniform and state on every draw).
    pub(crate) fn begin(&mut self, id: u64, enabled: bool) {
        if !enabled || id != self.scene {
            self.invalidate();
            self.scene = id;
        }
    }

    /// Whether the fixed state (depth test, front face, clear values) must be set.
    pub(crate) fn fixed_state(&mut self) -> bool {
        !std::mem::replace(&mut self.fixed_state, true)
    }

    /// Whether culling must be switched to `on`.
    pub(crate) fn cull(&mut self, on: bool) -> bool {
        self.cull.replace(on) != Some(on)
    }

    /// Whether the program of `v` must be bound.
    pub(crate) fn program(&mut self, v: Variant) -> bool {
        self.program.replace(v) != Some(v)
    }

    /// Whether texture `key` must be bound to unit 0.
    pub(crate) fn texture(&mut self, key: usize) -> bool {
        self.texture.replace(key) != Some(key)
    }

    /// Whether the frame uniforms (camera, lights) of generation `generation` must be set
    /// on the program of `v`.
    pub(crate) fn frame_uniforms(&mut self, v: Variant, generation: u64) -> bool {
        self.frame.insert(v, generation) != Some(generation)
    }

    /// Whether object `index`'s uniforms of generation `generation` must be set on the
    /// program of `v`.
    pub(crate) fn object_uniforms(&mut self, v: Variant, index: usize, generation: u64) -> bool {
        self.object.insert(v, (index, generation)) != Some((index, generation))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tracker_answers_set_once_per_change() {
        let v = crate::pipeline::Variant::all()[0];
        let mut t = Tracker::default();
        t.begin(1, true);
        assert!(t.fixed_state() && !t.fixed_state());
        assert!(t.cull(true) && !t.cull(true) && t.cull(false));
        assert!(t.program(v) && !t.program(v));
        assert!(t.frame_uniforms(v, 0) && !t.frame_uniforms(v, 0) && t.frame_uniforms(v, 1));
        assert!(t.object_uniforms(v, 0, 0) && !t.object_uniforms(v, 0, 0));
        assert!(t.object_uniforms(v, 1, 0));
        t.begin(1, true);
        assert!(!t.program(v), "same scene: remembered");
        t.begin(2, true);
        assert!(t.program(v), "another scene: forgotten");
        t.begin(2, false);
        assert!(t.program(v), "disabled: always set");
    }
}
