//! The renderers the tests draw with: they fail loudly without EGL, never skip.

use crate::backend::legacy::LegacyRenderer;
use crate::backend::opengl::Renderer;
use crate::gl::DeviceSelector;

/// The device `BLINN_PHONG_DEVICE` names (auto when unset).
pub fn device() -> DeviceSelector {
    DeviceSelector::from_flag_or_env(None)
}

/// A renderer on the device `BLINN_PHONG_DEVICE` names (auto when unset). Panics, naming
/// the reason, when no EGL / OpenGL 3.3 context can be created: these tests never skip.
pub fn renderer() -> Renderer {
    renderer_on(&device())
}

/// The legacy fixed-function pipeline on the device `BLINN_PHONG_DEVICE` names; panics,
/// naming the reason, when no compatibility-profile context can be created.
pub fn legacy() -> LegacyRenderer {
    LegacyRenderer::new(&device()).unwrap_or_else(|e| {
        panic!(
            "could not create a compatibility-profile context for the legacy backend: \
                 {e}\nThese tests need EGL and Mesa (Debian: libegl1 libegl-mesa0 \
                 libgl1-mesa-dri); they do not skip."
        )
    })
}

/// A renderer on `device`; panics loudly when the context cannot be created.
pub fn renderer_on(device: &DeviceSelector) -> Renderer {
    match Renderer::new(device) {
        Ok(r) => r,
        Err(e) => panic!(
            "could not create a headless EGL OpenGL 3.3 context on {device:?}: {e}\n\
             These tests need EGL (Debian: libegl1 libegl-mesa0 libgl1-mesa-dri); they do \
             not skip."
        ),
    }
}
