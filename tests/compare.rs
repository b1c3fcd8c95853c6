//! `compare`'s exit codes and outputs, through the binary (the shading models against the
//! exact surface are in `src/tests/analytic.rs`).

fn run(args: &[&str]) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_blinn-phong"))
        .args(args)
        .output()
        .unwrap()
}

#[test]
fn compare_exit_codes_follow_the_bounds() {
    let scene = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/assets/scenes/sphere-highlight.toml"
    );
    let base = [
        "compare",
        scene,
        "--size",
        "96x72",
        "--backend",
        "gl",
        "--against",
        "reference",
    ];
    let ok = run(&[&base[..], &["--max-lsb", "2", "--json"]].concat());
    assert_eq!(
        ok.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&ok.stderr)
    );
    let json = String::from_utf8_lossy(&ok.stdout);
    assert!(
        json.trim_start().starts_with('{') && json.contains("\"rmse_lsb\""),
        "{json}"
    );
    // Flat against the exact sphere is far off: a bound of 0 LSB fails with exit code 1.
    let far = run(&[
        &base[..7],
        &["analytic", "--shading", "flat", "--max-lsb", "0"],
    ]
    .concat());
    assert_eq!(
        far.status.code(),
        Some(1),
        "{}",
        String::from_utf8_lossy(&far.stderr)
    );
    // An error (a missing scene) is exit code 2, distinct from "outside the bounds".
    let err = run(&["compare", "/nonexistent/scene.toml"]);
    assert_eq!(err.status.code(), Some(2));
}

#[test]
fn compare_can_leave_out_the_exact_silhouettes_and_creases() {
    // The flat cube against the exact cube at 256x192: a pixel on an edge goes to the other
    // face (far off); with --mask-silhouette the edges are left out and counted apart.
    let scene = concat!(env!("CARGO_MANIFEST_DIR"), "/assets/scenes/flat-cube.toml");
    let base = [
        "compare",
        scene,
        "--size",
        "256x192",
        "--backend",
        "gl",
        "--against",
        "analytic",
        "--max-lsb",
        "2",
        "--json",
    ];
    let raw = run(&base);
    assert_eq!(raw.status.code(), Some(1), "an edge pixel is over 2 LSB");
    let masked = run(&[&base[..], &["--mask-silhouette"]].concat());
    let json = String::from_utf8_lossy(&masked.stdout);
    assert_eq!(masked.status.code(), Some(0), "{json}");
    let masked_pixels = json
        .split("\"masked_pixels\":")
        .nth(1)
        .and_then(|t| t.split([',', '}']).next())
        .and_then(|t| t.trim().parse::<usize>().ok())
        .unwrap_or_else(|| panic!("no masked_pixels in {json}"));
    assert!(masked_pixels > 100, "{json}");
    // A mesh has no exact silhouette, and two images none at all: exit 2, one line.
    let dir = std::env::temp_dir().join(format!("bp-mask-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let png = dir.join("a.png");
    image::RgbaImage::new(4, 4).save(&png).unwrap();
    let png = png.to_str().unwrap();
    for args in [
        vec!["compare", "--mask-silhouette", "--size", "32x24"],
        vec!["compare", png, png, "--mask-silhouette"],
    ] {
        let out = run(&args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert_eq!(err.trim().lines().count(), 1, "{err}");
        assert!(err.contains("--mask-silhouette"), "{err}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn compare_two_pngs_writes_a_difference_map() {
    let dir = std::env::temp_dir().join(format!("bp-cmp-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (a, b, d) = (dir.join("a.png"), dir.join("b.png"), dir.join("d.png"));
    let mut img = image::RgbaImage::from_pixel(8, 8, image::Rgba([10, 10, 10, 255]));
    img.save(&a).unwrap();
    img.put_pixel(3, 3, image::Rgba([13, 10, 10, 255]));
    img.save(&b).unwrap();
    let out = run(&[
        "compare",
        a.to_str().unwrap(),
        b.to_str().unwrap(),
        "--diff",
        d.to_str().unwrap(),
        "--max-lsb",
        "2",
    ]);
    assert_eq!(
        out.status.code(),
        Some(1),
        "3 LSB > 2: {}",
        String::from_utf8_lossy(&out.stdout)
    );
    let table = String::from_utf8_lossy(&out.stdout);
    assert!(
        table.contains("max_abs_lsb") && table.contains('3'),
        "{table}"
    );
    let diff = image::open(&d).unwrap();
    assert_eq!(diff.width(), 8);
    assert!(diff.height() > 8, "the scale bar sits below the map");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `compare`'s bad input: one line on stderr, exit code 2.
#[test]
fn compare_bad_input_is_one_line_and_exit_2() {
    let dir = std::env::temp_dir().join(format!("bp-cmp-bad-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (a, b) = (dir.join("a.png"), dir.join("b.png"));
    image::RgbaImage::new(4, 4).save(&a).unwrap();
    image::RgbaImage::new(5, 4).save(&b).unwrap();
    let (a, b) = (a.to_str().unwrap(), b.to_str().unwrap());
    let missing = dir.join("missing.png");
    let cases: Vec<Vec<&str>> = vec![
        vec!["compare", a, b],
        vec!["compare", a, missing.to_str().unwrap()],
        vec![
            "compare",
            concat!(env!("CARGO_MANIFEST_DIR"), "/assets/scenes/default.toml"),
            "--backend",
            "analytic",
            "--size",
            "32x32",
        ],
    ];
    for args in cases {
        let out = run(&args);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
        assert_eq!(stderr.lines().count(), 1, "{args:?}: {stderr}");
        assert!(stderr.starts_with("blinn-phong: error:"), "{stderr}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
