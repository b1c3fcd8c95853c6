//! The fast path against the generic one (`ply-rs-bw`): every layout, truncated, garbled,
//! non-finite and odd files give the same mesh, warnings or error either way.

use glam::{Vec2, Vec3};

use super::super::ply::{check_budget, header_warnings, load_generic, load_ply, read_header};
use super::*;
use crate::tests::formats::{ply as sphere_ply, triangles};

/// A PLY file: `vertex` properties `(type, name)` with a row of values per vertex,
/// `face` properties `(type, name)` where a type `list C I` takes its values from the
/// face's corners (the index list) or writes `[1.5, 2.5]` (any other list), and an
/// `edge` element of two ints after them.
fn write(
    format: &str,
    vprops: &[(&str, &str)],
    rows: &[Vec<f64>],
    fprops: &[(&str, &str)],
    faces: &[Vec<i64>],
) -> Vec<u8> {
    let mut h = format!(
        "ply\nformat {format} 1.0\ncomment by the test\nelement vertex {}\n",
        rows.len()
    );
    for (t, n) in vprops {
        h += &format!("property {t} {n}\n");
    }
    h += &format!("element face {}\n", faces.len());
    for (t, n) in fprops {
        h += &format!("property {t} {n}\n");
    }
    h += "element edge 2\nproperty int vertex1\nproperty int vertex2\nend_header\n";
    let mut b = h.into_bytes();
    let big = format.contains("big");
    let ascii = format == "ascii";
    let put = |b: &mut Vec<u8>, t: &str, x: f64| {
        if ascii {
            b.extend(format!("{x} ").bytes());
            return;
        }
        macro_rules! e {
            ($v:expr) => {
                b.extend(if big {
                    $v.to_be_bytes().to_vec()
                } else {
                    $v.to_le_bytes().to_vec()
                })
            };
        }
        match t {
            "char" | "int8" => e!(x as i8),
            "uchar" | "uint8" => e!(x as u8),
            "short" => e!(x as i16),
            "ushort" => e!(x as u16),
            "int" => e!(x as i32),
            "uint" => e!(x as u32),
            "float" => e!(x as f32),
            "double" => e!(x),
            _ => panic!("{t}"),
        }
    };
    for r in rows {
        for ((t, _), &x) in vprops.iter().zip(r) {
            put(&mut b, t, x);
        }
        if ascii {
            b.push(b'\n');
        }
    }
    for f in faces {
        for (t, n) in fprops {
            let parts: Vec<&str> = t.split(' ').collect();
            if parts[0] == "list" {
                let items: Vec<f64> = if n.starts_with("vertex_ind") {
                    f.iter().map(|&i| i as f64).collect()
                } else {
                    vec![1.5, 2.5]
                };
                put(&mut b, parts[1], items.len() as f64);
                for x in items {
                    put(&mut b, parts[2], x);
                }
            } else {
                put(&mut b, t, 7.0);
            }
        }
        if ascii {
            b.push(b'\n');
        }
    }
    for e in [[0.0, 1.0], [1.0, 2.0]] {
        for x in e {
            put(&mut b, "int", x);
        }
        if ascii {
            b.push(b'\n');
        }
    }
    b
}

/// The fast path's result (which must take the file) and the generic path's.
fn both(bytes: &[u8], what: &str) -> (Result<MeshFile>, Result<MeshFile>) {
    let path = Path::new("t.ply");
    let h = read_header(path, bytes).unwrap();
    let data = &bytes[h.data_start..];
    let w = header_warnings(path, &h);
    let fast =
        load(path, &h.header, data, 1000, w.clone(), &Progress::hidden()).unwrap_or_else(|| {
            let e = load_generic(path, &h.header, data, 1000, Warnings::default());
            panic!("the fast path does not take {what}: {:?}", e.err())
        });
    (fast, load_generic(path, &h.header, data, 1000, w))
}

/// What `load_ply` (fast path, then fallback) gives, against the generic path alone,
/// as comparable text.
fn same_as_generic(bytes: &[u8]) -> (String, String) {
    let path = Path::new("t.ply");
    let show = |r: Result<MeshFile>| match r {
        Ok(f) => format!(
            "{:?} {:?} {}",
            f.parts[0].mesh, f.parts[0].origin, f.warnings
        ),
        Err(e) => e.to_string(),
    };
    let generic = read_header(path, bytes).and_then(|h| {
        check_budget(path, &h, 1000)?;
        let w = header_warnings(path, &h);
        load_generic(
            path,
            &h.header,
            bytes.get(h.data_start..).unwrap_or_default(),
            1000,
            w,
        )
    });
    (show(load_ply(path, bytes, 1000)), show(generic))
}

fn assert_same(bytes: &[u8], what: &str) {
    let (fast, generic) = both(bytes, what);
    let (fast, generic) = (fast.unwrap(), generic.unwrap());
    assert_eq!(fast.parts[0].mesh, generic.parts[0].mesh, "{what}");
    assert_eq!(fast.parts[0].origin, generic.parts[0].origin, "{what}");
    assert_eq!(fast.warnings, generic.warnings, "{what}");
}

/// Properties as `(type, name)`.
type Props<'a> = Vec<(&'a str, &'a str)>;

const FORMATS: [&str; 3] = ["ascii", "binary_little_endian", "binary_big_endian"];

/// Five vertices far from the origin (a pentagon, concave), faces of every kind.
fn rows(n: usize) -> Vec<Vec<f64>> {
    let pts = [[2.0, 1.0], [0.5, 1.0], [0.0, 2.0], [0.0, 0.0], [1.0, 0.0]];
    pts.iter()
        .enumerate()
        .map(|(k, p)| {
            let mut r = vec![1000.0 + p[0] + 1e-9, 2e6 + p[1], -3.25, 0.0, 0.0, 1.0];
            r.extend([k as f64 * 50.0, 255.0, 0.0, 0.25 * k as f64, 0.5, 9.0]);
            r.truncate(n);
            r
        })
        .collect()
}

fn faces() -> Vec<Vec<i64>> {
    vec![
        vec![0, 1, 2, 3],    // concave quad, ear-clipped
        vec![3, 4, 0],       // a triangle
        vec![0, 3, 9],       // out of range
        vec![1, 1, 2],       // a vertex twice
        vec![0, 1],          // too few
        vec![0, 1, 2, 3, 4], // pentagon
        vec![4, 2, 4, 1],    // a vertex twice, in a quad
        vec![-1, 0, 1],      // negative
    ]
}

#[test]
fn the_fast_path_gives_the_generic_mesh_for_every_layout() {
    let full: [(&str, &str); 12] = [
        ("double", "x"),
        ("double", "y"),
        ("float", "z"),
        ("float", "nx"),
        ("float", "ny"),
        ("float", "nz"),
        ("uchar", "red"),
        ("uchar", "green"),
        ("uchar", "blue"),
        ("float", "s"),
        ("float", "t"),
        ("float", "quality"),
    ];
    let layouts: Vec<(Props, Props)> = vec![
        (full.to_vec(), vec![("list uchar int", "vertex_indices")]),
        (
            full[..9].to_vec(),
            vec![
                ("uchar", "flags"),
                ("list ushort uint", "vertex_index"),
                ("list uchar float", "texcoord"),
            ],
        ),
        (
            vec![
                ("float", "x"),
                ("float", "y"),
                ("float", "z"),
                ("float", "red"),
                ("float", "green"),
                ("float", "blue"),
            ],
            vec![("list char short", "vertex_indices"), ("int", "material")],
        ),
        (
            vec![
                ("int", "x"),
                ("short", "y"),
                ("uint", "z"),
                ("ushort", "red"),
                ("ushort", "green"),
                ("ushort", "blue"),
                ("double", "u"),
                ("double", "v"),
            ],
            vec![("list int uchar", "vertex_indices")],
        ),
        (
            // Colours of a type that is no colour: none; texcoords missing one half.
            vec![
                ("float", "x"),
                ("float", "y"),
                ("float", "z"),
                ("int", "red"),
                ("int", "green"),
                ("int", "blue"),
                ("float", "u"),
            ],
            vec![("list uchar uint", "vertex_indices")],
        ),
    ];
    for (k, (vprops, fprops)) in layouts.iter().enumerate() {
        let rows: Vec<Vec<f64>> = rows(12)
            .into_iter()
            .map(|r| match k {
                2 => vec![r[0], r[1], r[2], 0.25, 0.5, 1.0],
                3 => vec![
                    r[0].round(),
                    -(r[1] - 2e6).round(),
                    3.0,
                    0.0,
                    65535.0,
                    1000.0,
                    0.125,
                    0.75,
                ],
                4 => vec![r[0], r[1], r[2], 1.0, 2.0, 3.0, 0.5],
                _ => r[..vprops.len()].to_vec(),
            })
            .collect();
        // Negative indices do not fit an unsigned list (nor parse as one in ASCII).
        let unsigned = fprops.iter().any(|(t, n)| {
            n.starts_with("vertex_ind") && t.split(' ').nth(2).is_some_and(|i| i.starts_with('u'))
        });
        let faces: Vec<Vec<i64>> = faces()
            .into_iter()
            .filter(|f| !unsigned || f.iter().all(|&i| i >= 0))
            .collect();
        for format in FORMATS {
            let bytes = write(format, vprops, &rows, fprops, &faces);
            assert_same(&bytes, &format!("layout {k}, {format}"));
        }
    }
    for format in FORMATS {
        assert_same(
            &sphere_ply(&triangles(), format),
            &format!("sphere, {format}"),
        );
    }
    // The layouts read as meant (guards the writer): colours, texcoords, warnings.
    let bytes = write(
        "binary_little_endian",
        &full,
        &rows(12),
        &layouts[0].1,
        &faces(),
    );
    let f = load_ply(Path::new("t.ply"), &bytes, 1000).unwrap();
    let m = &f.parts[0].mesh;
    assert_eq!(
        m.colors.as_ref().unwrap()[1],
        Vec3::new(50.0 / 255.0, 1.0, 0.0)
    );
    assert_eq!(m.texcoords.as_ref().unwrap()[2], Vec2::new(0.5, 0.5));
    assert_eq!(m.triangle_count(), 2 + 1 + 3);
    let invalid = f
        .warnings
        .0
        .iter()
        .find(|w| w.kind == crate::scene::WarningKind::InvalidFace)
        .unwrap();
    assert_eq!(invalid.count, 5, "{}", f.warnings);
}

#[test]
fn truncated_and_garbled_files_give_what_the_generic_path_gives() {
    let mut seeds: Vec<Vec<u8>> = FORMATS
        .iter()
        .map(|f| sphere_ply(&triangles()[..4], f))
        .collect();
    let props = [
        ("float", "x"),
        ("float", "y"),
        ("float", "z"),
        ("uchar", "red"),
        ("uchar", "green"),
        ("uchar", "blue"),
    ];
    let rows: Vec<Vec<f64>> = rows(12)
        .into_iter()
        .map(|r| vec![r[0], r[1], r[2], r[6], r[7], r[8]])
        .collect();
    for format in FORMATS {
        seeds.push(write(
            format,
            &props,
            &rows,
            &[("list uchar int", "vertex_indices")],
            &faces(),
        ));
    }
    let mut state = 0x2545_F491_4F6C_DD1Du64;
    let mut rand = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        state
    };
    for seed in &seeds {
        let start = read_header(Path::new("t.ply"), seed).unwrap().data_start;
        for len in start..seed.len() {
            let (a, b) = same_as_generic(&seed[..len]);
            assert_eq!(a, b, "cut at {len}");
        }
        for _ in 0..300 {
            let mut bytes = seed.clone();
            for _ in 0..1 + rand() % 4 {
                let at = start + (rand() as usize) % (bytes.len() - start);
                bytes[at] = match rand() % 4 {
                    0 => b" 0123456789-.e\n\r\t"[(rand() % 17) as usize],
                    1 => 0xFF,
                    2 => 0x80,
                    _ => rand() as u8,
                };
            }
            let (a, b) = same_as_generic(&bytes);
            assert_eq!(a, b, "{:?}", String::from_utf8_lossy(&bytes[start..]));
        }
    }
}

#[test]
fn non_finite_and_odd_files_fall_back_to_the_generic_path() {
    let path = Path::new("t.ply");
    let props = [("float", "x"), ("float", "y"), ("float", "z")];
    let mut r = rows(3);
    r[2][1] = f64::NAN;
    let nan = write(
        "binary_little_endian",
        &props,
        &r,
        &[("list uchar int", "vertex_indices")],
        &faces(),
    );
    let e = load_ply(path, &nan, 1000).unwrap_err().to_string();
    assert!(e.contains("vertex 2: a coordinate is not finite"), "{e}");
    // A list as a coordinate, and a face element before the vertices: the generic path.
    let odd = b"ply\nformat ascii 1.0\nelement face 1\nproperty list uchar int vertex_indices\n\
                element vertex 3\nproperty float x\nproperty float y\nproperty float z\nend_header\n\
                3 0 1 2\n0 0 0\n1 0 0\n0 1 0\n";
    let h = read_header(path, odd).unwrap();
    assert!(
        load(
            path,
            &h.header,
            &odd[h.data_start..],
            10,
            Warnings::default(),
            &Progress::hidden()
        )
        .is_none()
    );
    assert_eq!(
        load_ply(path, odd, 10).unwrap().parts[0]
            .mesh
            .triangle_count(),
        1
    );
}

#[test]
fn a_header_over_the_budget_is_refused_before_the_data_is_read() {
    let dir = super::super::test_util::temp_dir("ply-budget");
    for (name, magic, count) in [
        ("big.ply", "ply", "1000000000"),
        ("upper.ply", "PLY", "5000"),
    ] {
        let path = dir.join(name);
        let header = format!(
            "{magic}\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n\
             property float y\nproperty float z\nelement face {count}\n\
             property list uchar int vertex_indices\nend_header\n"
        );
        std::fs::write(&path, header).unwrap();
        // A huge tail (sparse on disk): reading it would take a second and 1.5 GB.
        let f = std::fs::OpenOptions::new().write(true).open(&path).unwrap();
        f.set_len(1_500_000_000).unwrap();
        drop(f);
        let before = crate::files::counter::bytes_read();
        let e = super::super::load_mesh_file(&path, 1000, crate::scene::MeshNormals::File)
            .unwrap_err()
            .to_string();
        let read = crate::files::counter::bytes_read() - before;
        assert!(
            e.contains(name) && e.contains(&format!("{count} faces exceed the limit of 1000")),
            "{e}"
        );
        assert!(
            read <= super::super::ply::HEADER_SEARCH as u64,
            "{read} bytes read"
        );
    }
    // The count alone, with no data after the header: the budget, not a truncation.
    let path = dir.join("empty.ply");
    std::fs::write(&path, "ply\nformat ascii 1.0\nelement face 1000000000\nproperty list uchar int vertex_indices\nend_header\n").unwrap();
    let e = super::super::load_mesh_file(&path, 1000, crate::scene::MeshNormals::File)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("1000000000 faces exceed the limit of 1000"),
        "{e}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn an_upper_case_magic_line_is_read_with_a_warning() {
    let lower = sphere_ply(&triangles(), "binary_little_endian");
    let mut upper = lower.clone();
    upper[..3].copy_from_slice(b"PLY");
    let path = Path::new("t.ply");
    let (a, b) = (
        load_ply(path, &lower, 1000).unwrap(),
        load_ply(path, &upper, 1000).unwrap(),
    );
    assert_eq!(a.parts[0].mesh, b.parts[0].mesh);
    assert!(a.warnings.is_empty(), "{}", a.warnings);
    assert_eq!(b.warnings.0.len(), 1);
    assert_eq!(
        b.warnings.0[0].kind,
        crate::scene::WarningKind::PlyMagicCase
    );
    assert!(super::super::ply::is_ply(b"Ply\r\nformat"));
    assert!(!super::super::ply::is_ply(b"plyx\n"));
}
