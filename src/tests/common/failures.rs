//! Failure images under `target/test-output/`, and the checks that write them.

use std::path::{Path, PathBuf};

use image::RgbaImage;

use super::{ROOT, count_over, difference_image, max_abs_diff};

/// `target/test-output/` of this repository (created on demand).
pub fn output_dir() -> PathBuf {
    let dir = Path::new(ROOT).join("target").join("test-output");
    std::fs::create_dir_all(&dir).unwrap_or_else(|e| panic!("creating {}: {e}", dir.display()));
    dir
}

/// Writes `<name>-actual.png` and, with an expected image, `<name>-expected.png` and
/// `<name>-difference.png` under `target/test-output/`; returns a line naming them.
pub fn save_failure_images(name: &str, actual: &RgbaImage, expected: Option<&RgbaImage>) -> String {
    let dir = output_dir();
    let mut written = Vec::new();
    let mut save = |suffix: &str, img: &RgbaImage| {
        let path = dir.join(format!("{name}-{suffix}.png"));
        match img.save(&path) {
            Ok(()) => written.push(path.display().to_string()),
            Err(e) => written.push(format!("(could not write {}: {e})", path.display())),
        }
    };
    save("actual", actual);
    if let Some(e) = expected {
        save("expected", e);
        save("difference", &difference_image(actual, e));
    }
    format!("images written: {}", written.join(", "))
}

/// Panics with `message` after writing the failure images.
pub fn fail(name: &str, actual: &RgbaImage, expected: Option<&RgbaImage>, message: &str) -> ! {
    let files = save_failure_images(name, actual, expected);
    panic!("{name}: {message}\n{files}")
}

/// Asserts `condition`; otherwise writes the images and panics with the message.
pub fn check(
    condition: bool,
    name: &str,
    actual: &RgbaImage,
    expected: Option<&RgbaImage>,
    message: impl FnOnce() -> String,
) {
    if !condition {
        fail(name, actual, expected, &message());
    }
}

/// Asserts that at most `max_count` pixels differ by more than `lsb`; on failure writes
/// the actual, expected and difference images and names them.
pub fn assert_images_close(
    name: &str,
    actual: &RgbaImage,
    expected: &RgbaImage,
    lsb: u8,
    max_count: usize,
) {
    let over = count_over(actual, expected, lsb);
    check(over <= max_count, name, actual, Some(expected), || {
        format!(
            "{over} pixels differ by more than {lsb} LSB (allowed {max_count}); largest \
             difference {} LSB",
            max_abs_diff(actual, expected)
        )
    });
}
