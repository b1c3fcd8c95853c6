//! The error when EGL has no driver (the headless context's other tests are in
//! `src/tests/context.rs`).

/// With no EGL vendor driver (glvnd finds no ICD), the error says so and names the packages.
#[test]
fn missing_egl_driver_names_the_debian_packages() {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_blinn-phong"))
        .args(["render", "-o"])
        .arg(std::env::temp_dir().join(format!("bp-noegl-{}.png", std::process::id())))
        .env(
            "__EGL_VENDOR_LIBRARY_FILENAMES",
            "/nonexistent/egl_vendor.json",
        )
        .env_remove("__EGL_VENDOR_LIBRARY_DIRS")
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    for p in ["libegl1", "libegl-mesa0", "libgl1-mesa-dri"] {
        assert!(stderr.contains(p), "{stderr}");
    }
}
