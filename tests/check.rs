//! `blinn-phong check` end to end: baselines, verdicts that name the metric, `--update`,
//! malformed baselines, shards, and the JUnit file validated against the schema Jenkins
//! reads (`tests/schema/junit-10.xsd`, with `xmllint` from Debian's `libxml2-utils`).
//!
//! The scenes are small (96x72) so that each run takes well under a second.

mod common;

use std::path::Path;
use std::process::{Command, Output};

use common::{TempDir, describe, run_in};

const BIN: &str = env!("CARGO_BIN_EXE_blinn-phong");

/// A sphere and a cube under one point light, on black.
const SCENE: &str = r#"
[output]
width = 96
height = 72
background = [0.0, 0.0, 0.0]

[camera]
eye = [0.0, 0.5, 4.0]
target = [0.0, 0.0, 0.0]

[[light]]
position = [2.0, 2.5, 3.0]
diffuse = [1.0, 1.0, 1.0]

[[object]]
primitive = "sphere"
segments = 32
rings = 16
translate = [-0.6, 0.0, 0.0]
scale = [0.7, 0.7, 0.7]
[object.material]
diffuse = [0.7, 0.2, 0.2]
shininess = 32.0

[[object]]
primitive = "cube"
translate = [0.8, 0.0, 0.0]
scale = [0.5, 0.5, 0.5]
rotate_deg = [20.0, 30.0, 0.0]
[object.material]
diffuse = [0.2, 0.4, 0.8]
"#;

/// The scene with one change: (name, from, to).
const CHANGES: [(&str, &str, &str); 4] = [
    (
        "light",
        "position = [2.0, 2.5, 3.0]",
        "position = [-2.0, 2.5, 3.0]",
    ),
    (
        "material",
        "diffuse = [0.7, 0.2, 0.2]",
        "diffuse = [0.7, 0.3, 0.2]",
    ),
    ("camera", "eye = [0.0, 0.5, 4.0]", "eye = [0.3, 0.5, 4.0]"),
    (
        "moved",
        "translate = [0.8, 0.0, 0.0]",
        "translate = [0.85, 0.0, 0.0]",
    ),
];

/// `blinn-phong check args...`
fn full<'a>(args: &[&'a str]) -> Vec<&'a str> {
    std::iter::once("check")
        .chain(args.iter().copied())
        .collect()
}

fn run(dir: &Path, args: &[&str]) -> Output {
    run_in(dir, &full(args))
}

/// Runs `check args` in `dir`, asserts the exit code, returns stdout.
fn expect(dir: &Path, args: &[&str], code: i32) -> String {
    let out = run(dir, args);
    assert_eq!(
        out.status.code(),
        Some(code),
        "{}",
        describe(&full(args), &out)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// The line of `stdout` for the scene `name`.
fn line<'a>(stdout: &'a str, name: &str) -> &'a str {
    stdout
        .lines()
        .find(|l| l.split_whitespace().nth(1) == Some(name))
        .unwrap_or_else(|| panic!("no line for {name}:\n{stdout}"))
}

/// `xmllint --schema tests/schema/junit-10.xsd FILE`; fails loudly when xmllint is missing.
fn assert_schema_valid(junit: &Path) {
    let xsd = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/schema/junit-10.xsd");
    let out = Command::new("xmllint")
        .args(["--noout", "--schema"])
        .arg(&xsd)
        .arg(junit)
        .output()
        .expect("xmllint (Debian package libxml2-utils; .ci/install-deps installs it)");
    assert!(
        out.status.success(),
        "{} is not valid against {}:\n{}",
        junit.display(),
        xsd.display(),
        String::from_utf8_lossy(&out.stderr)
    );
}

/// The value of the attribute `name` of the first `<tag ` element in `xml`.
fn attribute(xml: &str, tag: &str, name: &str) -> String {
    let start = xml.find(&format!("<{tag} ")).expect("the element");
    let element = &xml[start..start + xml[start..].find('>').unwrap()];
    let key = format!(" {name}=\"");
    let at = element.find(&key).expect("the attribute") + key.len();
    element[at..at + element[at..].find('"').unwrap()].to_owned()
}

#[test]
fn missing_baselines_then_update_then_pass() {
    let dir = TempDir::new("check-update");
    dir.write("scenes/a.toml", SCENE);
    dir.write("scenes/b.toml", SCENE);
    std::fs::create_dir(dir.join("base")).unwrap();
    let args = ["scenes", "--baseline", "base", "--report", "r/index.html"];
    let out = expect(dir.path(), &args, 1);
    assert!(line(&out, "a").starts_with("MISSING"), "{out}");
    assert!(line(&out, "a").contains("no baseline base/a.png"), "{out}");
    // The actual image is kept in the report, and nothing was written as a baseline.
    assert!(dir.join("r/a.actual.png").is_file());
    assert!(
        std::fs::read_dir(dir.join("base"))
            .unwrap()
            .next()
            .is_none()
    );

    let out = expect(dir.path(), &["scenes", "--baseline", "base", "--update"], 0);
    assert!(line(&out, "b").contains("(baseline updated)"), "{out}");
    let written = std::fs::read(dir.join("base/a.png")).unwrap();
    assert_eq!(
        image::load_from_memory(&written).unwrap().to_rgba8(),
        image::open(dir.join("r/a.actual.png")).unwrap().to_rgba8()
    );
    let out = expect(dir.path(), &["scenes", "--baseline", "base"], 0);
    assert!(line(&out, "a").starts_with("pass"), "{out}");
    assert!(out.contains("check: 2 scenes, 2 passed, 0 failed"), "{out}");

    // --update=failed writes only the failing one.
    dir.write(
        "scenes/b.toml",
        SCENE.replace("0.7, 0.2, 0.2", "0.2, 0.7, 0.2"),
    );
    let before = std::fs::metadata(dir.join("base/a.png"))
        .unwrap()
        .modified()
        .unwrap();
    let out = expect(
        dir.path(),
        &["scenes", "--baseline", "base", "--update=failed"],
        0,
    );
    assert!(line(&out, "b").contains("(baseline updated)"), "{out}");
    assert!(!line(&out, "a").contains("updated"), "{out}");
    let after = std::fs::metadata(dir.join("base/a.png"))
        .unwrap()
        .modified()
        .unwrap();
    assert_eq!(before, after);
    expect(dir.path(), &["scenes", "--baseline", "base"], 0);
}

#[test]
fn each_change_fails_naming_the_metric_and_the_junit_file_is_valid() {
    let dir = TempDir::new("check-changes");
    dir.write("scenes/same.toml", SCENE);
    for (name, _, _) in CHANGES {
        dir.write(&format!("scenes/{name}.toml"), SCENE);
    }
    std::fs::create_dir(dir.join("base")).unwrap();
    expect(dir.path(), &["scenes", "--baseline", "base", "--update"], 0);
    for (name, from, to) in CHANGES {
        assert!(SCENE.contains(from), "{from}");
        dir.write(&format!("scenes/{name}.toml"), SCENE.replace(from, to));
    }
    let args = [
        "scenes",
        "--baseline",
        "base",
        "--junit",
        "out/junit.xml",
        "--report",
        "out/index.html",
    ];
    let out = expect(dir.path(), &args, 1);
    assert!(line(&out, "same").starts_with("pass"), "{out}");
    for (name, _, _) in CHANGES {
        let l = line(&out, name);
        assert!(l.starts_with("FAIL"), "{l}");
        // Each failure is `metric value > limit`; the value is what `compare` measures on
        // the two images the report keeps.
        let metrics = Command::new(BIN)
            .args(["compare", "--json", "--background", "0,0,0"])
            .arg(dir.join(&format!("out/{name}.baseline.png")))
            .arg(dir.join(&format!("out/{name}.actual.png")))
            .output()
            .unwrap();
        let json = String::from_utf8_lossy(&metrics.stdout).into_owned();
        let reason = l.split_once(&format!(" {name}  ")).unwrap().1;
        for failure in reason.split("; ") {
            let words: Vec<&str> = failure.split_whitespace().collect();
            let [metric, value, ">", limit] = words[..] else {
                panic!("not `metric value > limit`: {failure:?} in {l}");
            };
            let value: f64 = value.parse().unwrap();
            let limit: f64 = limit.parse().unwrap();
            assert!(value > limit, "{l}");
            let key = format!("\"{metric}\":");
            let at = json
                .find(&key)
                .unwrap_or_else(|| panic!("{metric} in {json}"))
                + key.len();
            let measured: f64 = json[at..]
                .split([',', '}'])
                .next()
                .unwrap()
                .parse()
                .unwrap();
            assert!(
                (measured - value).abs() <= 1e-4 * measured.max(1.0),
                "{l}\n{json}"
            );
        }
    }
    let junit = dir.join("out/junit.xml");
    assert_schema_valid(&junit);
    let xml = std::fs::read_to_string(&junit).unwrap();
    assert_eq!(attribute(&xml, "testsuite", "tests"), "5");
    assert_eq!(attribute(&xml, "testsuite", "failures"), "4");
    assert_eq!(attribute(&xml, "testsuite", "errors"), "0");
    assert_eq!(xml.matches("<testcase ").count(), 5);
    assert_eq!(xml.matches("<failure ").count(), 4);
    // The report: every scene, worst first (the passing one last), and its images.
    let html = std::fs::read_to_string(dir.join("out/index.html")).unwrap();
    assert!(html.contains("<span id=\"failures\">4</span>"), "{html}");
    let same = html.find("href=\"#scene-same\"").unwrap();
    for (name, _, _) in CHANGES {
        assert!(html.find(&format!("href=\"#scene-{name}\"")).unwrap() < same);
        assert!(dir.join(&format!("out/{name}.diff.png")).is_file());
        assert!(html.contains(&format!("src=\"{name}.diff.png\"")));
    }
    assert!(
        !html.contains("http:") && !html.contains("https:"),
        "offline"
    );
}

#[test]
fn a_malformed_baseline_is_an_error_and_nothing_is_written() {
    let dir = TempDir::new("check-malformed");
    dir.write("scenes/bad.toml", SCENE);
    dir.write("scenes/new.toml", SCENE);
    let garbage = b"\x89PNG\r\n\x1a\nnot really a PNG";
    dir.write("base/bad.png", garbage);
    for update in [&[][..], &["--update"]] {
        let mut args = vec!["scenes", "--baseline", "base", "--junit", "j.xml"];
        args.extend_from_slice(update);
        let out = expect(dir.path(), &args, 2);
        let l = line(&out, "bad");
        assert!(l.starts_with("ERROR") && l.contains("base/bad.png"), "{l}");
        assert!(line(&out, "new").starts_with("MISSING"), "{out}");
        assert_eq!(std::fs::read(dir.join("base/bad.png")).unwrap(), garbage);
        assert!(!dir.join("base/new.png").exists(), "{update:?}");
        let xml = std::fs::read_to_string(dir.join("j.xml")).unwrap();
        assert_eq!(attribute(&xml, "testsuite", "errors"), "1");
        assert_schema_valid(&dir.join("j.xml"));
    }
    assert_eq!(
        dir.listing().iter().filter(|f| f.contains(".tmp")).count(),
        0
    );
}

#[test]
fn limits_from_flags_and_the_manifest() {
    let dir = TempDir::new("check-limits");
    dir.write("scenes/s.toml", SCENE);
    std::fs::create_dir(dir.join("base")).unwrap();
    expect(dir.path(), &["scenes", "--baseline", "base", "--update"], 0);
    // A 0.002 change in one diffuse channel: at most 0.002 * 255 = 0.51 LSB before
    // rounding, so some pixels move by 1 LSB: within the defaults, not within
    // --max-lsb 0.
    let changed = SCENE.replace("0.7, 0.2, 0.2", "0.7, 0.202, 0.2");
    dir.write("scenes/s.toml", &changed);
    expect(dir.path(), &["scenes", "--baseline", "base"], 0);
    let out = expect(
        dir.path(),
        &["scenes", "--baseline", "base", "--max-lsb", "0"],
        1,
    );
    assert!(line(&out, "s").ends_with("max_abs_lsb 1 > 0"), "{out}");
    // The manifest's table for the scene overrides the flag.
    dir.write("base/check.toml", "[scene.s]\nmax_abs_lsb = 255\n");
    expect(
        dir.path(),
        &["scenes", "--baseline", "base", "--max-lsb", "0"],
        0,
    );
    // A table for a scene that is not there, and a bad flag value, are errors (exit 2).
    dir.write("base/check.toml", "[scene.t]\nmax_abs_lsb = 3\n");
    let out = run(dir.path(), &["scenes", "--baseline", "base"]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("[scene.t] names no scene"), "{err}");
    std::fs::remove_file(dir.join("base/check.toml")).unwrap();
    for bad in [
        &["--max-rmse", "nan"][..],
        &["--shard", "3/2"],
        &["--max-flip", "2"],
    ] {
        let mut args = vec!["scenes", "--baseline", "base"];
        args.extend_from_slice(bad);
        let out = run(dir.path(), &args);
        assert_eq!(
            out.status.code(),
            Some(2),
            "{}",
            describe(&full(&args), &out)
        );
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(err.lines().count(), 1, "{err}");
        let flag = bad[0];
        assert!(
            err.starts_with(&format!("blinn-phong: error: {flag}: ")),
            "{err}"
        );
    }
}

#[test]
fn shards_partition_the_scenes() {
    let dir = TempDir::new("check-shard");
    for name in ["a", "b", "c"] {
        dir.write(&format!("scenes/{name}.toml"), SCENE);
    }
    let mut seen = Vec::new();
    for shard in ["1/2", "2/2"] {
        let out = expect(
            dir.path(),
            &["scenes", "--baseline", "base", "--update", "--shard", shard],
            0,
        );
        seen.extend(
            out.lines()
                .filter(|l| !l.starts_with("check:"))
                .map(|l| l.split_whitespace().nth(1).unwrap().to_owned()),
        );
    }
    assert_eq!(seen, ["a", "c", "b"]);
}
