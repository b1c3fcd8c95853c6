//! Ours accepts every file `tobj` accepts (issue 20), with the same triangles where both
//! triangulate alike.

use super::super::test_util::temp_dir;
use super::against_tobj::{our_triangles, time_against_tobj, tobj_triangles};
use super::*;

/// Every `.obj` under `dir`.
fn objs(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for e in entries.flatten() {
        let p = e.path();
        if p.is_dir() {
            objs(&p, out);
        } else if p.extension().is_some_and(|x| x.eq_ignore_ascii_case("obj")) {
            out.push(p);
        }
    }
}

/// Ours reads `path` whenever `tobj` does; with `same_count`, the same triangles.
fn accepts_what_tobj_accepts(path: &Path, same_count: bool) {
    let Ok(theirs) = tobj_triangles(path) else {
        return;
    };
    let ours = our_triangles(path).unwrap_or_else(|e| panic!("tobj reads it, ours refuses: {e}"));
    if same_count {
        assert_eq!(ours, theirs, "{}", path.display());
    }
}

#[test]
fn every_obj_of_the_repository_that_tobj_reads_we_read() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut files = Vec::new();
    for dir in ["assets", "tests", "src/tests", "examples"] {
        objs(&root.join(dir), &mut files);
    }
    assert!(!files.is_empty() || !root.join("assets").exists());
    for f in &files {
        accepts_what_tobj_accepts(f, true);
    }
}

#[test]
fn quirky_files_that_tobj_reads_we_read() {
    let dir = temp_dir("against-tobj");
    let v = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0.5 1.5 0\nvt 0 0\nvt 1 0\nvt 1 1\nvn 0 0 1\n";
    // (file, whether both triangulate it alike)
    let cases: Vec<(&str, String, bool)> = vec![
        ("plain", format!("{v}f 1 2 3\nf 1 3 4\n"), true),
        ("quads", format!("{v}f 1 2 3 4\nf 4 3 5\n"), true),
        ("pentagon", format!("{v}f 1 2 3 5 4\n"), true),
        // tobj keeps the degenerate triangle a repeated corner makes; ours drops the corner.
        ("repeated", format!("{v}f 1 2 2 3 4\nf 1 2 3 1\n"), false),
        (
            "no-mtllib",
            format!("mtllib nowhere.mtl\n{v}usemtl red\nf 1 2 3\n"),
            true,
        ),
        ("vp", format!("{v}vp 0.5 0.5\nf 1 2 3\n"), true),
        // tobj reads `l` as a polygon: its triangles differ from ours (not drawn).
        ("lines", format!("{v}l 1 2\nl 1 2 3\nf 1 2 3\n"), false),
        (
            "negative",
            format!("{v}f -3 -2 -1\nf -5/-3/-1 -4/-2/-1 -3/-1/-1\n"),
            true,
        ),
        (
            "comments",
            format!("# a\n{v}#b\nf 1 2 3\n# f 1 2 3\n"),
            true,
        ),
        (
            "crlf",
            format!("{v}f 1 2 3\nf 1 3 4\n").replace('\n', "\r\n"),
            true,
        ),
        (
            "tabs",
            format!("{v}f\t1\t2\t3\nv\t2\t2\t2\nf 1 2 6\n"),
            true,
        ),
        (
            "refs",
            format!("{v}f 1/1 2/2 3/3\nf 1//1 3//1 4//1\nf 1/1/1 3/3/1 4/1/1\n"),
            true,
        ),
        (
            "groups",
            format!("{v}o a\nf 1 2 3\ng b c\nusemtl x\nf 1 3 4\ns 1\nf 2 3 4\n"),
            true,
        ),
        (
            "w",
            "v 0 0 0 2\nv 2 0 0 2\nv 0 2 0 2\nf 1 2 3\n".into(),
            true,
        ),
        (
            "colours",
            "v 0 0 0 1 0 0\nv 1 0 0 0 1 0\nv 0 1 0 0 0 1\nf 1 2 3\n".into(),
            true,
        ),
        ("continuation", format!("{v}f 1 2 \\\n3\nf 1 2 3\n"), false),
        ("empty-name", format!("{v}o\nf 1 2 3\ng\nf 1 3 4\n"), true),
        ("no-final-newline", format!("{v}f 1 2 3"), true),
        ("blank-lines", format!("\n\n{v}\n\nf 1 2 3\n\n"), true),
    ];
    for (name, text, same_count) in cases {
        let path = dir.join(format!("{name}.obj"));
        std::fs::write(&path, text).unwrap();
        accepts_what_tobj_accepts(&path, same_count);
    }
    // What tobj refuses and ours reads: UTF-16, Latin-1, `3.1+e2`.
    let latin1 = dir.join("latin1.obj");
    std::fs::write(
        &latin1,
        [b"o caf\xe9\n".as_slice(), v.as_bytes(), b"f 1 2 3\n"].concat(),
    )
    .unwrap();
    let quirk = dir.join("quirk.obj");
    std::fs::write(&quirk, format!("{v}v 3.1+e2 0 0\nf 1 2 6\n")).unwrap();
    for p in [&latin1, &quirk] {
        assert_eq!(our_triangles(p).unwrap(), 1, "{}", p.display());
    }
    assert!(tobj_triangles(&quirk).is_err());
    let (ours, theirs, triangles) = time_against_tobj(&dir.join("quads.obj"), 3).unwrap();
    assert_eq!(triangles, 3);
    assert!(ours > std::time::Duration::ZERO && theirs > std::time::Duration::ZERO);
    let _ = std::fs::remove_dir_all(&dir);
}

/// The measure on a large file: `OBJ_BENCH=file.obj cargo test --release --lib
/// time_on_a_large_file -- --ignored --nocapture`.
#[test]
#[ignore = "a measure, on a file given by OBJ_BENCH"]
fn time_on_a_large_file() {
    let Some(path) = std::env::var_os("OBJ_BENCH") else {
        return;
    };
    let runs = std::env::var("OBJ_BENCH_RUNS")
        .ok()
        .and_then(|r| r.parse().ok())
        .unwrap_or(5);
    let (ours, theirs, triangles) = time_against_tobj(Path::new(&path), runs).unwrap();
    println!(
        "{triangles} triangles: ours {:.0} ms, tobj {:.0} ms, tobj/ours {:.2}x",
        ours.as_secs_f64() * 1e3,
        theirs.as_secs_f64() * 1e3,
        theirs.as_secs_f64() / ours.as_secs_f64()
    );
}
