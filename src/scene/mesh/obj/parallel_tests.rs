//! The chunked parser against the single-threaded one (the oracle): the same parts, the
//! same warnings with their counts and first lines, the same errors, wherever the chunk
//! boundaries fall.

use super::super::test_util::temp_dir;
use super::*;

/// Both parsers on `text`; panics where they differ.
fn same(text: &str, max: usize, dir: Option<&Path>, chunk_bytes: usize) {
    let label = Path::new("t.obj");
    let seq = parse(label, text, max, dir, Warnings::default());
    let progress = Progress::hidden();
    let opt = chunked::Options {
        label,
        max_triangles: max,
        mtl_dir: dir,
        chunk_bytes,
        progress: &progress,
    };
    let par = chunked::parse(text.as_bytes(), &opt, Warnings::default());
    match (seq, par) {
        (Ok(a), Ok(b)) => {
            assert_eq!(a.warnings, b.warnings, "chunks of {chunk_bytes}: {text:?}");
            assert_eq!(a.parts, b.parts, "chunks of {chunk_bytes}: {text:?}");
        }
        (Err(a), Err(b)) => {
            assert_eq!(
                a.to_string(),
                b.to_string(),
                "chunks of {chunk_bytes}: {text:?}"
            );
        }
        (a, b) => panic!(
            "chunks of {chunk_bytes}: {:?} vs {:?} for {text:?}",
            a.map(|f| f.warnings),
            b.map(|f| f.warnings)
        ),
    }
}

/// [`same`] for chunks of every small size and a few larger.
fn same_everywhere(text: &str, max: usize, dir: Option<&Path>) {
    for chunk in [1, 2, 3, 5, 8, 13, 21, 40, 100, 1000, usize::MAX] {
        same(text, max, dir, chunk);
    }
}

/// The lenient inputs of the loader's tests, and the bundled models.
#[test]
fn lenient_files_parse_the_same_in_chunks() {
    let v = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvn 0 0 1\n";
    let texts = [
        "# header\n  v 4 0 0 2 # w = 2\n\tv 0 1 0\nv 0 0 1   # trailing\nvt 0.5\nf -3/-1 -2/-1 -1/-1 # face\nl 1 2 3\np 1\ns off\n".to_owned(),
        "\u{feff}v 0 0 0\r\nv 1 0 0\r\nv 0 1 0\r\nf 1 2 3\r\n".into(),
        "v 0 0 0\nv 1 0 0\nv 0 1 0\n  o first one\nf 1 2 3\ng\nf 3 2 1\no empty\n".into(),
        format!("{v}f 1/ 2/ 3/\nf 2// 4// 3//\n"),
        format!("{v}f 1 2 3\ncstype bezier\ndeg 1 1\nsurf 0 1 0 1 1 2 3 4\nparm u 0 1\nend\n"),
        format!("{v}f 1 2 4\nf 0 1 2\nf 1/2 2/1 3/1\nf 1//-5 2//-5 3//-5\nf 1 2\nf 1 2 1\nf 3 2 1\n"),
        format!("{v}f 1 2 2 3\nf 1 2 3 4 1\nf 1/1 2/1 3/1 1/1 4/1\nf 1//1 2//1 3\n"),
        "f 1 2 3\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n".into(),
        "v -.5 +1 1.\nv 1e-5 0 0\nv 0 1E1 0\nf 1 2 3\n".into(),
        "v 0 0 0 1 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n".into(),
        "v 2 1 0\nv 0.5 1 0\nv 0 2 0\nv 0 0 0\nf 1 2 3 4\n".into(),
        "v 1000000.3 -2000000.7 5.25\nv 1000001.3 -2000000.7 5.25\nv 1000000.3 -1999999.7 5.25\nf 1 2 3\n".into(),
        "v 3.1+e2 0 0\nv 1 2-E1 0\nv 0 1 0\nvt 1+e0 0\nvn 0 0 1-e0\nf 1/1/1 2/1/1 3/1/1\n".into(),
        format!("mtllib a.mtl\n{v}usemtl red\nf 1 2 3\nusemtl\nf 1 3 4\nmtllib late.mtl\n"),
        // Unicode: names, NBSP and ideographic spaces between numbers and keywords.
        format!("o café\n{v}v\u{a0}1 2\u{3000}3\nf 1 2\u{a0}3\n\u{a0}f 1 3 5\nusemtl rouge\u{a0}\nf 5 4 3 # é\n"),
        // Errors: the first in the file wins.
        format!("{v}f 1 2 3\nv 1 2\nf 1 2 x\n"),
        format!("{v}f 1 2 x\nv nan 0 0\n"),
        format!("{v}vt nan 0\n"),
        format!("{v}f 1/2/ 2 3\n"),
        "l 1 2\n".into(),
        String::new(),
        "\n\n# nothing\n".into(),
        format!("{v}f 1 2 3\nf 1 2 3\nf 1 2 3 4\n"),
    ];
    for t in &texts {
        same_everywhere(t, 1_000_000, None);
    }
    // The triangle budget.
    same_everywhere(&texts[6], 3, None);
    same_everywhere(&texts[6], 4, None);
    for name in ["bunny.obj", "crate.obj"] {
        let path = Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("assets/models")
            .join(name);
        if let Ok(text) = std::fs::read_to_string(&path) {
            for chunk in [997, 10_000, 100_000] {
                same(&text, 1_000_000, path.parent(), chunk);
            }
        }
    }
}

#[test]
fn material_libraries_are_replayed_in_file_order() {
    let dir = temp_dir("chunked-mtl");
    std::fs::write(
        dir.join("a.mtl"),
        "newmtl red\nKd 1 0 0\nNi 1\nnewmtl\nKd 1 1 1\n",
    )
    .unwrap();
    std::fs::write(dir.join("bad.mtl"), "newmtl x\nKd 1 1\n").unwrap();
    let v = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n";
    for text in [
        format!(
            "mtllib a.mtl\n{v}usemtl red\nf 1 2 3\nusemtl blue\nl 1 2\nf 1 3 4\nmtllib gone.mtl\n"
        ),
        format!("{v}usemtl red\nf 1 2 3\nmtllib a.mtl\n"),
        format!("{v}f 1 2 3\nmtllib bad.mtl\nv 1 2\n"),
        format!("{v}f 1 2 3\nv 1 2\nmtllib bad.mtl\n"),
    ] {
        same_everywhere(&text, 1_000_000, Some(&dir));
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// A small deterministic generator of OBJ text with every statement kind, quirks and
/// (rarely) errors.
fn generated(seed: u64, lines: usize, errors: bool) -> String {
    let mut s = seed;
    let mut next = move |n: u64| {
        s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (s >> 33) % n
    };
    let mut out = String::new();
    let (mut nv, mut nt, mut nn) = (0i64, 0i64, 0i64);
    for _ in 0..lines {
        let r = next(100);
        let line = match r {
            0..=24 => {
                nv += 1;
                let (x, y, z) = (
                    next(2000) as f64 / 7.0,
                    next(2000) as f64 / 3.0,
                    next(9) as f64,
                );
                match next(12) {
                    0 => format!("v {x} {y} {z} 2"),
                    1 => format!("v {x} {y} {z} 0.5 0.25 1"),
                    2 => format!("v {x}+e1 {y}\t{z}"),
                    3 => format!("  v {x} {y} {z} # c"),
                    4 => format!("v {x} {y}\u{a0}{z}"),
                    5 => format!("v {:e} {y} {z}\r", x + 1e6),
                    _ => format!("v {x} {y} {z}"),
                }
            }
            25..=34 => {
                nt += 1;
                match next(6) {
                    0 => format!("vt {}", next(10) as f32 / 10.0),
                    1 => "vt 0.5 0.25 1".to_owned(),
                    _ => format!("vt {} {}", next(10) as f32 / 10.0, next(10) as f32 / 9.0),
                }
            }
            35..=44 => {
                nn += 1;
                format!("vn {} {} 1", next(3) as f32 - 1.0, next(5) as f32 / 4.0)
            }
            45..=79 => {
                let corners = match next(10) {
                    0..=5 => 3,
                    6..=7 => 4,
                    8 => 5,
                    _ => 2 + next(8),
                };
                let form = next(5);
                let mut f = String::from("f");
                for _ in 0..corners {
                    let pick = |n: i64, k: u64| -> i64 {
                        if n == 0 || k == 0 {
                            (k as i64) - 1
                        } else if k.is_multiple_of(3) {
                            -((k as i64 % n) + 1)
                        } else {
                            (k as i64 % (n + 1)) + 1
                        }
                    };
                    let a = pick(nv, next(1000));
                    let b = pick(nt, next(1000));
                    let c = pick(nn, next(1000));
                    f.push_str(&match form {
                        0 => format!(" {a}"),
                        1 => format!(" {a}/{b}"),
                        2 => format!(" {a}//{c}"),
                        3 => format!(" {a}/{b}/{c}"),
                        _ => [format!(" {a}/"), format!(" {a}//"), format!(" {a}/{b}/{c}")]
                            [next(3) as usize]
                            .clone(),
                    });
                }
                if next(10) == 0 {
                    f.push_str(" # quad?");
                }
                f
            }
            80..=82 => ["o part", "g", "o café", "g  spaced   name "][next(4) as usize].into(),
            83..=85 => ["usemtl red", "usemtl", "usemtl blue"][next(3) as usize].into(),
            86 => "mtllib lib.mtl".into(),
            87..=88 => ["l 1 2", "p 1", "vp 0.5", "curv 0 1 1 2", "end"][next(5) as usize].into(),
            89..=91 => ["s 1", "s off", "# comment", "", "   ", "\t#x", "bevel off"]
                [next(7) as usize]
                .into(),
            _ if errors && next(40) == 0 => {
                ["v 1 2", "f 1 x 2", "vt nan", "f 1/2/3/4 1 1"][next(4) as usize].into()
            }
            _ => "f 1 2 3".into(),
        };
        out.push_str(&line);
        out.push('\n');
    }
    out
}

#[test]
fn generated_files_parse_the_same_in_chunks() {
    for seed in 0..40 {
        let text = generated(seed, 120, seed % 4 == 3);
        same_everywhere(&text, 1_000_000, None);
        same(&text, 25, None, 7);
    }
    // Larger: the fast path with chunks of realistic sizes.
    let text = generated(99, 30_000, false);
    for chunk in [1, 333, 4096, 65_536] {
        same(&text, 10_000_000, None, chunk);
    }
}

#[test]
fn large_texts_take_the_chunked_path() {
    let mut text = String::new();
    for k in 0..60_000 {
        text.push_str(&format!("v {k} {} 0\nvt 0 {}\nvn 0 0 1\n", k % 7, k % 3));
    }
    for k in 1..59_999 {
        let j = k + 1;
        text.push_str(&format!("f {k}/{k}/{k} {j}/{j}/{j} -1/-1/-1\n"));
    }
    assert!(text.len() >= CHUNKED_FROM_BYTES);
    let a = load_obj_str("big.obj", &text, 1_000_000).unwrap();
    let b = parse(
        Path::new("big.obj"),
        &text,
        1_000_000,
        None,
        Warnings::default(),
    )
    .unwrap();
    assert_eq!((a.parts, a.warnings), (b.parts, b.warnings));
}
