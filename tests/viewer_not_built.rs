//! A build without the cargo feature `viewer` (the default): `view` reads the scene and
//! then says, in one line with exit 1, how to build the viewer. With the feature,
//! tests/viewer.rs runs the viewer itself.
#![cfg(not(feature = "viewer"))]

use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_blinn-phong");

#[test]
fn view_without_the_feature_says_how_to_build_it() {
    let out = Command::new(BIN).arg("view").output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert_eq!(err.trim_end().lines().count(), 1, "one line: {err}");
    assert!(
        err.contains("--features viewer") && err.contains("built without the viewer"),
        "{err}"
    );
    // A bad scene is named first, as with the viewer.
    let out = Command::new(BIN)
        .args(["view", "no-such-scene.toml"])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(err.contains("no-such-scene.toml"), "{err}");
}
