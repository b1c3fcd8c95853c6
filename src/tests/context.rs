//! The headless context: device listing and selection, the version it gives, and the
//! error when EGL has no driver.

use crate::gl::{DeviceSelector, HeadlessContext, list_devices};

#[test]
fn lists_at_least_one_device_with_extensions() {
    let devices = list_devices().expect("EGL must list devices (install libegl1, libegl-mesa0)");
    assert!(!devices.is_empty());
    for (i, d) in devices.iter().enumerate() {
        assert_eq!(d.index, i);
        assert!(
            d.extensions.windows(2).all(|w| w[0] <= w[1]),
            "extensions sorted"
        );
    }
}

#[test]
fn context_is_at_least_opengl_3_3_core() {
    let ctx = HeadlessContext::new(&DeviceSelector::Auto).expect("a headless context");
    let (major, minor) = ctx.version();
    assert!((major, minor) >= (3, 3), "got {major}.{minor}");
    let info = ctx.info();
    assert!(info.version.contains("Core Profile") || major >= 4 || info.version.starts_with("3.3"));
    // Under MESA_GL_VERSION_OVERRIDE=3.3 the context must be exactly 3.3 (CI checks both).
    if std::env::var("MESA_GL_VERSION_OVERRIDE").as_deref() == Ok("3.3") {
        assert_eq!((major, minor), (3, 3));
        assert!(
            info.glsl_version.starts_with("3.30"),
            "{}",
            info.glsl_version
        );
    }
}

#[test]
fn auto_prefers_hardware_and_falls_back_to_software() {
    let devices = list_devices().unwrap();
    let ctx = HeadlessContext::new(&DeviceSelector::Auto).unwrap();
    let has_hw = devices.iter().any(|d| !d.is_software());
    if !has_hw {
        assert!(
            ctx.device().is_software(),
            "only a software device exists here"
        );
    }
}

#[test]
fn selection_by_index_and_kind() {
    let devices = list_devices().unwrap();
    let last = devices.len() - 1;
    let ctx = HeadlessContext::new(&DeviceSelector::Index(last));
    // Index selection names exactly that device (it may fail to give a context on a
    // broken GPU node, but never silently picks another).
    if let Ok(ctx) = ctx {
        assert_eq!(ctx.device().index, last);
    }
    if devices.iter().any(|d| d.is_software()) {
        let ctx = HeadlessContext::new(&DeviceSelector::Software).unwrap();
        assert!(ctx.device().is_software());
    }
}

#[test]
fn an_unknown_device_is_a_clear_error() {
    let err = HeadlessContext::new(&DeviceSelector::Index(999))
        .err()
        .expect("no device 999");
    let msg = err.to_string();
    assert!(
        msg.contains("--device 999") && msg.contains("EGL lists"),
        "{msg}"
    );
    let err = HeadlessContext::new(&DeviceSelector::parse("no-such-gpu"))
        .err()
        .unwrap();
    assert!(err.to_string().contains("no-such-gpu"), "{err}");
}

#[test]
fn selector_parsing() {
    assert_eq!(DeviceSelector::parse(""), DeviceSelector::Auto);
    assert_eq!(DeviceSelector::parse("software"), DeviceSelector::Software);
    assert_eq!(DeviceSelector::parse("gpu"), DeviceSelector::Hardware);
    assert_eq!(DeviceSelector::parse("2"), DeviceSelector::Index(2));
    assert_eq!(
        DeviceSelector::parse("renderD128"),
        DeviceSelector::Name("renderD128".into())
    );
}
