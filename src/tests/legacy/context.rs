//! The legacy backend's compatibility-profile context: beside the core renderer, and a
//! clear error where there is none.

use crate::backend::legacy::LegacyRenderer;
use crate::backend::{Backend, Backends};

use super::common::{self, device, load};
use super::support::{matrix, metrics, scene_text, within_bounds};

#[test]
fn the_legacy_backend_leaves_the_core_renderer_current() {
    // The compatibility context lives on its own thread: the core renderer, created on this
    // thread before and used after it, draws the same image.
    let mut gl = common::renderer();
    let scene = load(&scene_text(&matrix()[0]));
    let before = gl.render(&scene).unwrap();
    let mut backends = Backends::new(device());
    let legacy_image = backends.render(Backend::Legacy, &scene).unwrap();
    let gl_image = backends.render(Backend::Gl, &scene).unwrap();
    let again = backends.render(Backend::Legacy, &scene).unwrap();
    let after = gl.render(&scene).unwrap();
    assert_eq!(before, after);
    assert_eq!(before, gl_image);
    assert_eq!(legacy_image, again);
    assert!(within_bounds(&metrics(&legacy_image, &gl_image)));
}

/// Runs the test named `name` of this binary in a child process with `env` set; returns
/// its exit status and output.
fn run_child(name: &str, env: &[(&str, &str)]) -> (bool, String) {
    let exe = std::env::current_exe().expect("the test binary");
    let mut cmd = std::process::Command::new(exe);
    cmd.args(["--exact", name, "--nocapture", "--test-threads=1"])
        .env(CHILD_ENV, "1");
    for (k, v) in env {
        cmd.env(k, v);
    }
    let out = cmd.output().expect("running the test binary");
    let text = format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    (out.status.success(), text)
}

const CHILD_ENV: &str = "BLINN_PHONG_LEGACY_TEST_CHILD";

/// Mesa gives a core-profile context, with no fixed-function pipeline, whatever is asked
/// for when `MESA_GL_VERSION_OVERRIDE` names a forward-compatible core version: the legacy
/// backend must say so, not fail later with a GL error.
#[test]
fn a_missing_compatibility_profile_is_a_clear_error() {
    if std::env::var_os(CHILD_ENV).is_some() {
        match LegacyRenderer::new(&device()) {
            Ok(r) => println!("CHILD: unexpectedly got {}", r.info().version),
            Err(e) => println!("CHILD-ERROR: {e}"),
        }
        return;
    }
    // The test's path in this binary: this module's path below the crate, then its name.
    let module = module_path!().split_once("::").map_or("", |(_, m)| m);
    let (ok, out) = run_child(
        &format!("{module}::a_missing_compatibility_profile_is_a_clear_error"),
        &[("MESA_GL_VERSION_OVERRIDE", "3.3FC")],
    );
    assert!(ok, "{out}");
    let line = out
        .lines()
        .find_map(|l| l.find("CHILD").map(|at| &l[at..]))
        .unwrap_or_else(|| panic!("no result from the child: {out}"));
    assert!(line.starts_with("CHILD-ERROR: "), "{line}");
    assert!(
        line.contains("compatibility-profile")
            && line.contains("core-profile")
            && line.contains("fixed-function"),
        "{line}"
    );
}
