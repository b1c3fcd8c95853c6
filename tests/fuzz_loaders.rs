//! Bad input never crashes the loaders: OBJ, MTL, textures and scene files.
//!
//! Two halves:
//!
//! - a table of hand-made bad inputs per loader (empty, truncated, binary, UTF-16, indices
//!   out of range, NaN and 1e308, faces of more than 3 vertices, lines and points only,
//!   huge counts, files over the size limits), each of which must give a clear error (or
//!   the documented result);
//! - proptest-driven byte mutation of real inputs (the bundled assets and small seeds), a
//!   few seconds per loader, where every input must return (`Ok` or `Err`) without a panic,
//!   within [`TIME_LIMIT`], and without a single allocation above [`ALLOC_LIMIT`].
//!
//! Each loader call runs on its own thread ([`bounded`]); `catch_unwind` there only turns
//! a panic into a test failure that names the input.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU32, Ordering};
use std::time::Duration;

use blinn_phong::scene::Scene;
use blinn_phong::scene::load::{DEFAULT_MAX_TRIANGLES, LoadedScene};
use blinn_phong::scene::mesh::{load_obj, load_obj_str, load_texture};
use proptest::prelude::*;
use proptest::sample::Index;

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

/// A loader call taking longer than this is a hang.
const TIME_LIMIT: Duration = Duration::from_secs(10);

/// No single allocation while loading a text input (OBJ, MTL, scene) of a few kilobytes
/// may exceed this.
const ALLOC_LIMIT: usize = 64 << 20;

/// Textures: an image format stores its size in a header, and decoders allocate the image
/// before reading its data, so a small (or truncated) file may cost up to the texture
/// loader's limit, and no more.
const TEXTURE_ALLOC_LIMIT: usize = blinn_phong::scene::mesh::MAX_TEXTURE_BYTES as usize;

// ------------------------------------------------------------ allocation watch ---

/// The system allocator, recording the largest single allocation of each thread.
struct Watched;

thread_local! {
    static LARGEST: Cell<usize> = const { Cell::new(0) };
}

fn note(size: usize) {
    let _ = LARGEST.try_with(|l| l.set(l.get().max(size)));
}

// SAFETY: forwards to the system allocator unchanged; `note` does not allocate.
unsafe impl GlobalAlloc for Watched {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        note(layout.size());
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc(layout) }
    }

    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        note(layout.size());
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc_zeroed(layout) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: same contract as the caller's.
        unsafe { System.dealloc(ptr, layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        note(new_size);
        // SAFETY: same contract as the caller's.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static ALLOCATOR: Watched = Watched;

/// What one bounded loader call gave.
struct Outcome<T> {
    value: T,
    /// The largest single allocation made while it ran.
    largest_alloc: usize,
}

/// Runs `f` on a fresh thread; a panic or a run longer than [`TIME_LIMIT`] is an `Err`
/// describing `what` (the input).
fn bounded<T: Send + 'static>(
    what: &str,
    f: impl FnOnce() -> T + Send + 'static,
) -> Result<Outcome<T>, String> {
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        LARGEST.with(|l| l.set(0));
        let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(f));
        let largest_alloc = LARGEST.with(Cell::get);
        let _ = tx.send(result.map(|value| Outcome {
            value,
            largest_alloc,
        }));
    });
    match rx.recv_timeout(TIME_LIMIT) {
        Ok(Ok(outcome)) => Ok(outcome),
        Ok(Err(panic)) => {
            let message = panic
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| panic.downcast_ref::<&str>().map(|s| (*s).to_owned()))
                .unwrap_or_default();
            Err(format!("panicked ({message}) on {what}"))
        }
        Err(_) => Err(format!("no answer within {TIME_LIMIT:?} on {what}")),
    }
}

/// Runs a loader on `input` (described for messages) and checks the three properties.
fn must_return<T: Send + 'static>(
    what: String,
    f: impl FnOnce() -> T + Send + 'static,
) -> Result<T, String> {
    must_return_within(what, ALLOC_LIMIT, f)
}

/// [`must_return`] with another bound on the largest allocation.
fn must_return_within<T: Send + 'static>(
    what: String,
    alloc_limit: usize,
    f: impl FnOnce() -> T + Send + 'static,
) -> Result<T, String> {
    let outcome = bounded(&what, f)?;
    if outcome.largest_alloc > alloc_limit {
        return Err(format!(
            "allocated {} bytes at once on {what}",
            outcome.largest_alloc
        ));
    }
    Ok(outcome.value)
}

fn describe(bytes: &[u8]) -> String {
    let shown = &bytes[..bytes.len().min(300)];
    format!(
        "{} bytes: {:?}{}",
        bytes.len(),
        String::from_utf8_lossy(shown),
        if bytes.len() > shown.len() { "..." } else { "" }
    )
}

// -------------------------------------------------------------------- files ---

/// A fresh directory under target/, removed on drop.
struct TempDir(PathBuf);

impl TempDir {
    fn new(tag: &str) -> Self {
        static N: AtomicU32 = AtomicU32::new(0);
        let n = N.fetch_add(1, Ordering::Relaxed);
        let dir =
            std::env::temp_dir().join(format!("blinn-phong-fuzz-{tag}-{}-{n}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        TempDir(dir)
    }

    fn write(&self, name: &str, bytes: &[u8]) -> PathBuf {
        let p = self.0.join(name);
        std::fs::write(&p, bytes).unwrap();
        p
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

fn asset(path: &str) -> Vec<u8> {
    std::fs::read(Path::new(ROOT).join(path)).unwrap()
}

fn utf16le(text: &str) -> Vec<u8> {
    let mut out = vec![0xFF, 0xFE];
    for u in text.encode_utf16() {
        out.extend(u.to_le_bytes());
    }
    out
}

/// Bytes that are neither text nor any image format.
fn garbage(n: usize) -> Vec<u8> {
    let mut x = 0x9E37_79B9u32;
    (0..n)
        .map(|_| {
            x ^= x << 13;
            x ^= x >> 17;
            x ^= x << 5;
            (x >> 24) as u8
        })
        .collect()
}

// ------------------------------------------------------------------ mutation ---

#[derive(Clone, Debug)]
enum Mutation {
    /// Overwrite one byte.
    Set(Index, u8),
    /// Insert a token.
    Insert(Index, &'static [u8]),
    /// Remove up to `len` bytes.
    Delete(Index, usize),
    /// Repeat a range `times` times.
    Repeat(Index, usize, usize),
    /// Cut the input short.
    Truncate(Index),
}

/// Tokens that reach the interesting paths of text formats.
const TEXT_TOKENS: &[&[u8]] = &[
    b"nan",
    b"NaN",
    b"inf",
    b"-inf",
    b"1e308",
    b"-1e308",
    b"1e-45",
    b"0",
    b"-1",
    b"-0",
    b"4294967296",
    b"18446744073709551616",
    b"-9223372036854775808",
    b"99999999999999999999",
    b"/",
    b"//",
    b" ",
    b"\t",
    b"\n",
    b"\r\n",
    b"\r",
    b"#",
    b"\\",
    b"\"",
    b"'",
    b"=",
    b"[",
    b"]",
    b"[[",
    b"]]",
    b"{",
    b"}",
    b",",
    b".",
    b"e",
    b"\x00",
    b"\xff\xfe",
    b"\xef\xbb\xbf",
    b"\xc3\xa9",
    b"\xe2\x80",
    b"v ",
    b"vt ",
    b"vn ",
    b"f ",
    b"l ",
    b"p ",
    b"o ",
    b"g ",
    b"s 1",
    b"usemtl ",
    b"mtllib ",
    b"newmtl ",
    b"Kd ",
    b"Ka ",
    b"Ks ",
    b"Ns ",
    b"map_Kd ",
    b"-o 1 1",
    b"f 1 2 3",
    b"f 1/1/1 2/2/2 3/3/3",
    b"f -1 -2 -3",
    b"v 1 2 3 0",
    b"[[object]]",
    b"[[light]]",
    b"[camera]",
    b"[output]",
    b"[render]",
    b"primitive = \"sphere\"",
    b"primitive = \"torus\"",
    b"mesh = \"x.obj\"",
    b"segments = ",
    b"rings = ",
    b"4096",
    b"4097",
    b"16384",
    b"type = \"directional\"",
    b"direction = [0, 0, 0]",
    b"scale = [0, 0, 0]",
    b"near = 0",
    b"far = 0",
    b"shininess = -1",
    b"width = 0",
];

/// Tokens for binary formats (PNG chunk names, big-endian sizes).
const BINARY_TOKENS: &[&[u8]] = &[
    b"IHDR",
    b"IDAT",
    b"IEND",
    b"PLTE",
    b"tRNS",
    b"acTL",
    b"fcTL",
    b"\x00\x00\x00\x00",
    b"\xff\xff\xff\xff",
    b"\x7f\xff\xff\xff",
    b"\x00\x00\x40\x00",
    b"\x00\x00\x40\x01",
    b"\x00\x01\x00\x00",
    b"\x00\x00\x00\x01",
    b"\x08\x06\x00\x00\x00",
    b"\x10\x02\x00\x00\x00",
    b"\x01\x03\x00\x00\x00",
    b"\xff\xd8",
    b"\xff\xd9",
    b"\xff\xc0",
    b"\xff\xc4",
    b"\xff\xda",
    b"\xff\xdb",
    b"\x78\x9c",
    b"\x00",
    b"\xff",
];

fn mutation(tokens: &'static [&'static [u8]]) -> impl Strategy<Value = Mutation> {
    prop_oneof![
        3 => (any::<Index>(), any::<u8>()).prop_map(|(i, b)| Mutation::Set(i, b)),
        3 => (any::<Index>(), prop::sample::select(tokens)).prop_map(|(i, t)| Mutation::Insert(i, t)),
        2 => (any::<Index>(), 1usize..64).prop_map(|(i, n)| Mutation::Delete(i, n)),
        1 => (any::<Index>(), 1usize..64, 1usize..64).prop_map(|(i, n, t)| Mutation::Repeat(i, n, t)),
        1 => any::<Index>().prop_map(Mutation::Truncate),
    ]
}

fn apply(seed: &[u8], mutations: &[Mutation]) -> Vec<u8> {
    let mut b = seed.to_vec();
    for m in mutations {
        let at = |i: &Index, len: usize| i.index(len + 1);
        match m {
            Mutation::Set(i, v) if !b.is_empty() => {
                let k = i.index(b.len());
                b[k] = *v;
            }
            Mutation::Set(..) => {}
            Mutation::Insert(i, t) => {
                let k = at(i, b.len());
                b.splice(k..k, t.iter().copied());
            }
            Mutation::Delete(i, n) => {
                let k = at(i, b.len());
                let end = (k + n).min(b.len());
                b.drain(k..end);
            }
            Mutation::Repeat(i, n, times) => {
                let k = at(i, b.len());
                let end = (k + n).min(b.len());
                let piece = b[k..end].to_vec();
                for _ in 0..*times {
                    b.splice(end..end, piece.iter().copied());
                }
            }
            Mutation::Truncate(i) => {
                let k = at(i, b.len());
                b.truncate(k);
            }
        }
    }
    b
}

/// Recomputes every PNG chunk's CRC so that mutations reach the decoder past the checksum
/// (a no-op on bytes that do not parse as chunks).
fn fix_png_crcs(b: &mut [u8]) {
    fn crc32(bytes: &[u8]) -> u32 {
        let mut c = 0xFFFF_FFFFu32;
        for &byte in bytes {
            c ^= u32::from(byte);
            for _ in 0..8 {
                c = if c & 1 != 0 {
                    (c >> 1) ^ 0xEDB8_8320
                } else {
                    c >> 1
                };
            }
        }
        !c
    }
    let mut at = 8;
    while at + 12 <= b.len() {
        let len = u32::from_be_bytes([b[at], b[at + 1], b[at + 2], b[at + 3]]) as usize;
        let Some(end) = (at + 8).checked_add(len).filter(|&e| e + 4 <= b.len()) else {
            return;
        };
        let crc = crc32(&b[at + 4..end]).to_be_bytes();
        b[end..end + 4].copy_from_slice(&crc);
        at = end + 4;
    }
}

/// `cases`, times `FUZZ_SCALE` when set (`FUZZ_SCALE=50 cargo test --release --test
/// fuzz_loaders` for a longer campaign; the counts here take a few seconds each in CI).
fn fuzz_config(cases: u32) -> ProptestConfig {
    let scale = std::env::var("FUZZ_SCALE")
        .ok()
        .and_then(|s| s.parse::<u32>().ok())
        .unwrap_or(1);
    ProptestConfig {
        cases: cases.saturating_mul(scale.max(1)),
        failure_persistence: None,
        // Shrinking re-runs the loader many times; a failing input is reported as found.
        max_shrink_iters: 64,
        ..ProptestConfig::default()
    }
}

// ------------------------------------------------------------------- seeds ---

fn obj_seeds() -> Vec<Vec<u8>> {
    let bunny = asset("assets/models/bunny.obj");
    // The first 4 KB of the bunny (a truncated file) and the whole crate (with mtllib).
    vec![
        b"v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nvn 0 0 1\n\
          o a\nf 1/1/1 2/2/1 3/3/1\ng b\nf -1 -3 -2\ns 1\nf 1 2 4 3\nl 1 2\np 3\n"
            .to_vec(),
        b"# quad and a pentagon\nv -1 -1 0 1\nv 1 -1 0 2\nv 1 1 0\nv -1 1 0\nv 0 2 0 0.5\n\
          f 1 2 3 4\nf 4 3 5 2 1 # comment\n"
            .to_vec(),
        bunny[..4096.min(bunny.len())].to_vec(),
        asset("assets/models/crate.obj"),
    ]
}

fn texture_seeds() -> Vec<Vec<u8>> {
    let mut jpeg = Vec::new();
    let img = image::RgbImage::from_fn(8, 8, |x, y| image::Rgb([x as u8 * 30, y as u8 * 30, 99]));
    image::DynamicImage::ImageRgb8(img)
        .write_to(
            &mut std::io::Cursor::new(&mut jpeg),
            image::ImageFormat::Jpeg,
        )
        .unwrap();
    vec![asset("assets/textures/checker.png"), jpeg]
}

fn scene_seeds() -> Vec<Vec<u8>> {
    let mut seeds: Vec<Vec<u8>> = std::fs::read_dir(Path::new(ROOT).join("assets/scenes"))
        .unwrap()
        .filter_map(|e| e.ok())
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .map(|p| std::fs::read(p).unwrap())
        .collect();
    seeds.sort();
    seeds.push(blinn_phong::scene::DEFAULT_SCENE_TOML.as_bytes().to_vec());
    seeds
}

// ---------------------------------------------------------- fuzz: byte mutation ---

proptest! {
    #![proptest_config(fuzz_config(5000))]

    /// OBJ text (in memory) under byte mutation.
    #[test]
    fn fuzz_obj_text(seed in 0usize..4, mutations in prop::collection::vec(mutation(TEXT_TOKENS), 1..12)) {
        let bytes = apply(&obj_seeds()[seed], &mutations);
        let text = String::from_utf8_lossy(&bytes).into_owned();
        let r = must_return(describe(&bytes), move || {
            load_obj_str("fuzz.obj", &text, 100_000).map(|parts| parts.len())
        });
        prop_assert!(r.is_ok(), "{}", r.err().unwrap_or_default());
    }
}

proptest! {
    #![proptest_config(fuzz_config(1500))]

    /// An OBJ file naming a mutated MTL file (the crate's), loaded from disk.
    #[test]
    fn fuzz_mtl_file(mutations in prop::collection::vec(mutation(TEXT_TOKENS), 1..12)) {
        let mtl = apply(&asset("assets/models/crate.mtl"), &mutations);
        let dir = TempDir::new("mtl");
        dir.write("m.mtl", &mtl);
        let obj = dir.write("m.obj", b"mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl crate\nf 1 2 3\n");
        let r = must_return(describe(&mtl), move || load_obj(&obj, 1000).map(|p| p.len()));
        prop_assert!(r.is_ok(), "{}", r.err().unwrap_or_default());
    }

    /// OBJ files under byte mutation, read from disk (invalid UTF-8 included).
    #[test]
    fn fuzz_obj_file(seed in 0usize..4, mutations in prop::collection::vec(mutation(TEXT_TOKENS), 1..12)) {
        let bytes = apply(&obj_seeds()[seed], &mutations);
        let dir = TempDir::new("obj");
        let path = dir.write("f.obj", &bytes);
        let r = must_return(describe(&bytes), move || load_obj(&path, 100_000).map(|p| p.len()));
        prop_assert!(r.is_ok(), "{}", r.err().unwrap_or_default());
    }
}

proptest! {
    #![proptest_config(fuzz_config(2000))]

    /// PNG and JPEG textures under byte mutation; half of the PNGs get their chunk CRCs
    /// fixed so that the mutation reaches the decoder.
    #[test]
    fn fuzz_texture(
        seed in 0usize..2,
        fix_crc in any::<bool>(),
        mutations in prop::collection::vec(mutation(BINARY_TOKENS), 1..8),
    ) {
        let mut bytes = apply(&texture_seeds()[seed], &mutations);
        if fix_crc {
            fix_png_crcs(&mut bytes);
        }
        let dir = TempDir::new("tex");
        let path = dir.write(if seed == 0 { "t.png" } else { "t.jpg" }, &bytes);
        let r = must_return_within(format!("{} bytes of image", bytes.len()), TEXTURE_ALLOC_LIMIT, move || {
            load_texture(&path).map(|t| t.dimensions())
        });
        prop_assert!(r.is_ok(), "{}: {:?}", r.err().unwrap_or_default(), &bytes[..bytes.len().min(64)]);
    }
}

proptest! {
    #![proptest_config(fuzz_config(3000))]

    /// Scene files (TOML) under byte mutation, read from disk (parse and validation; the
    /// files they name are the other loaders' business).
    #[test]
    fn fuzz_scene_file(seed in 0usize..13, mutations in prop::collection::vec(mutation(TEXT_TOKENS), 1..12)) {
        let seeds = scene_seeds();
        let bytes = apply(&seeds[seed % seeds.len()], &mutations);
        let dir = TempDir::new("scene");
        let path = dir.write("s.toml", &bytes);
        let r = must_return(describe(&bytes), move || Scene::load(&path).map(|s| s.objects.len()));
        prop_assert!(r.is_ok(), "{}", r.err().unwrap_or_default());
    }
}

// ------------------------------------------------------- hand-made bad inputs ---

/// `load_obj_str` on `text` must fail with a message containing `needle`.
fn obj_error(text: &str, needle: &str) {
    let owned = text.to_owned();
    let r = must_return(describe(text.as_bytes()), move || {
        load_obj_str("bad.obj", &owned, 1_000_000).map(|p| p.len())
    })
    .unwrap_or_else(|e| panic!("{e}"));
    match r {
        Ok(n) => panic!("accepted ({n} parts): {text:?}"),
        Err(e) => assert!(
            e.to_string().contains(needle),
            "{text:?}: the error {e:?} lacks {needle:?}"
        ),
    }
}

fn obj_triangles(text: &str) -> usize {
    let owned = text.to_owned();
    must_return(describe(text.as_bytes()), move || {
        load_obj_str("ok.obj", &owned, 1_000_000)
    })
    .unwrap_or_else(|e| panic!("{e}"))
    .unwrap_or_else(|e| panic!("refused: {e}"))
    .iter()
    .map(|p| p.mesh.triangle_count())
    .sum()
}

const TRI: &str = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";

#[test]
fn obj_bad_inputs_are_clear_errors() {
    obj_error("", "no triangles");
    obj_error("# only a comment\n\n   \n", "no triangles");
    // Truncated: in a number, in a face, after the vertices.
    obj_error("v 0 0 0\nv 1 0 0\nv 0 1", "a vertex needs x y z");
    obj_error(&format!("{TRI}f 1 2"), "at least 3 vertices");
    obj_error(TRI, "no triangles");
    // Indices out of range, zero, relative past the start, overflowing.
    obj_error(&format!("{TRI}f 1 2 4\n"), "out of range");
    obj_error(&format!("{TRI}f 0 1 2\n"), "index 0 is invalid");
    obj_error(&format!("{TRI}f -1 -2 -4\n"), "out of range");
    obj_error(
        &format!("{TRI}f 1 2 99999999999999999999\n"),
        "not an integer",
    );
    obj_error(&format!("{TRI}vt 0 0\nf 1/2 2/1 3/1\n"), "out of range");
    obj_error(
        &format!("{TRI}vn 0 0 1\nf 1//1 2//1 3//-2\n"),
        "out of range",
    );
    obj_error(&format!("{TRI}f 1/ 2 3\n"), "is not v, v/vt");
    // Non-finite numbers: NaN, infinity, 1e308 (infinite in f32), w = 0.
    obj_error("v nan 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "not finite");
    obj_error("v 1e308 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "not finite");
    obj_error("v -inf 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "not finite");
    obj_error("v 1 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "w is zero");
    obj_error(
        &format!("{TRI}vn nan 0 1\nf 1//1 2//1 3//1\n"),
        "not finite",
    );
    obj_error(&format!("{TRI}vt 1e308 0\nf 1/1 2/1 3/1\n"), "not finite");
    // Lines and points only.
    obj_error(&format!("{TRI}l 1 2 3\np 1 2\n"), "no triangles");
    // Mixed presence of normals within a part.
    obj_error(&format!("{TRI}vn 0 0 1\nf 1//1 2//1 3\n"), "normals");
}

#[test]
fn obj_polygons_and_huge_faces_are_triangulated() {
    assert_eq!(obj_triangles(&format!("{TRI}v 1 1 0\nf 1 2 4 3\n")), 2);
    let mut ngon = String::new();
    for k in 0..100 {
        let a = f64::from(k) * std::f64::consts::TAU / 100.0;
        ngon.push_str(&format!("v {} {} 0\n", a.cos(), a.sin()));
    }
    ngon.push('f');
    for k in 1..=100 {
        ngon.push_str(&format!(" {k}"));
    }
    assert_eq!(obj_triangles(&ngon), 98);
    // One face of 200 000 corners (all the same three vertices): 199 998 triangles.
    let mut huge = format!("{TRI}f");
    for k in 0..200_000 {
        huge.push_str([" 1", " 2", " 3"][k % 3]);
    }
    assert_eq!(obj_triangles(&huge), 199_998);
}

#[test]
fn meshes_above_the_size_limit_are_refused_with_a_message() {
    let mut text = String::from(TRI);
    for _ in 0..11 {
        text.push_str("f 1 2 3\n");
    }
    let e = load_obj_str("big.obj", &text, 10).unwrap_err().to_string();
    assert!(e.contains("11 triangles exceed the limit of 10"), "{e}");
    // A face of 30 corners is 28 triangles.
    let mut face = String::from(TRI) + "f";
    for k in 0..30 {
        face.push_str([" 1", " 2", " 3"][k % 3]);
    }
    let e = load_obj_str("big.obj", &face, 27).unwrap_err().to_string();
    assert!(e.contains("28 triangles exceed the limit of 27"), "{e}");
}

#[test]
fn obj_files_binary_utf16_and_oversized_are_refused() {
    let dir = TempDir::new("objfiles");
    let cases: Vec<(&str, Vec<u8>, &str)> = vec![
        ("binary.obj", garbage(4096), "not UTF-8"),
        ("png.obj", asset("assets/textures/checker.png"), "not UTF-8"),
        (
            "utf16.obj",
            utf16le(&format!("{TRI}f 1 2 3\n")),
            "not UTF-8",
        ),
        ("empty.obj", Vec::new(), "no triangles"),
    ];
    for (name, bytes, needle) in cases {
        let path = dir.write(name, &bytes);
        let e = load_obj(&path, 1000).unwrap_err().to_string();
        assert!(e.contains(name) && e.contains(needle), "{name}: {e}");
    }
    // UTF-16 without a byte order mark is valid UTF-8 (NULs and ASCII): no statement
    // parses, so there are no triangles.
    let no_bom = &utf16le(&format!("{TRI}f 1 2 3\n"))[2..];
    let path = dir.write("utf16-nobom.obj", no_bom);
    let e = load_obj(&path, 1000).unwrap_err().to_string();
    assert!(e.contains("no triangles"), "{e}");
    // A sparse file just over the 2 GiB limit is refused without being read.
    let path = dir.0.join("huge.obj");
    let f = std::fs::File::create(&path).unwrap();
    f.set_len(blinn_phong::files::MAX_MESH_FILE_BYTES + 1)
        .unwrap();
    let e = load_obj(&path, 1000).unwrap_err().to_string();
    assert!(e.contains("exceed the limit"), "{e}");
    // A directory and a device are not files.
    assert!(load_obj(&dir.0, 1000).is_err());
    assert!(load_obj(Path::new("/dev/zero"), 1000).is_err());
}

/// Loads an OBJ naming `m.mtl` with `mtl` as its contents; the error must contain `needle`.
fn mtl_error(mtl: &[u8], needle: &str) {
    let dir = TempDir::new("mtlbad");
    dir.write("m.mtl", mtl);
    let obj = dir.write(
        "m.obj",
        b"mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl crate\nf 1 2 3\n",
    );
    let e = load_obj(&obj, 100).unwrap_err().to_string();
    assert!(
        e.contains(needle),
        "{:?}: {e}",
        String::from_utf8_lossy(mtl)
    );
}

#[test]
fn mtl_bad_inputs_are_clear_errors() {
    mtl_error(b"", "no mtllib before this line defines that material");
    mtl_error(b"newmtl crate\nKd 1 1", "Kd needs r g b");
    mtl_error(b"newmtl crate\nKd", "Kd needs r g b");
    mtl_error(b"newmtl crate\nNs nan\n", "not finite");
    mtl_error(b"newmtl crate\nKs 1e308 0 0\n", "not finite");
    mtl_error(b"newmtl crate\nNs 1 2\n", "Ns needs one number");
    mtl_error(b"Kd 1 1 1\nnewmtl crate\n", "before any newmtl");
    mtl_error(&garbage(2000), "not UTF-8");
    mtl_error(&utf16le("newmtl crate\nKd 1 1 1\n"), "not UTF-8");
    mtl_error(b"newmtl crate\nmap_Kd -s 2 2 2 t.png\n", "not supported");
}

#[test]
fn mtl_values_out_of_range_and_missing_textures_fail_at_scene_load() {
    let dir = TempDir::new("mtlscene");
    let obj = b"mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl m\nf 1 2 3\n";
    for (mtl, needle) in [
        (&b"newmtl m\nKd -1 0 0\n"[..], "Kd must be finite and >= 0"),
        (b"newmtl m\nNs -5\n", "shininess"),
        (b"newmtl m\nmap_Kd missing.png\n", "missing.png"),
    ] {
        dir.write("m.mtl", mtl);
        dir.write("m.obj", obj);
        let scene = Scene::from_toml_str(
            "[[object]]\nmesh = \"m.obj\"\n",
            &dir.0,
            Path::new("mtl scene"),
        )
        .unwrap();
        let e = LoadedScene::load(scene).unwrap_err().to_string();
        assert!(
            e.contains(needle),
            "{:?}: {e}",
            String::from_utf8_lossy(mtl)
        );
    }
}

/// A PNG of `width x height` RGBA8 whose image data is a few bytes of nothing.
fn png_header(width: u32, height: u32) -> Vec<u8> {
    let mut b = b"\x89PNG\r\n\x1a\n".to_vec();
    let mut chunk = |kind: &[u8], data: &[u8]| {
        b.extend((data.len() as u32).to_be_bytes());
        b.extend(kind);
        b.extend(data);
        b.extend([0; 4]);
    };
    let mut ihdr = Vec::new();
    ihdr.extend(width.to_be_bytes());
    ihdr.extend(height.to_be_bytes());
    ihdr.extend([8, 6, 0, 0, 0]);
    chunk(b"IHDR", &ihdr);
    chunk(b"IDAT", b"\x78\x9c\x03\x00\x00\x00\x00\x01");
    chunk(b"IEND", b"");
    fix_png_crcs(&mut b);
    b
}

#[test]
fn texture_bad_inputs_are_clear_errors() {
    let dir = TempDir::new("texbad");
    let checker = asset("assets/textures/checker.png");
    let cases: Vec<(&str, Vec<u8>)> = vec![
        ("empty.png", Vec::new()),
        ("truncated.png", checker[..checker.len() / 2].to_vec()),
        ("header-only.png", checker[..33].to_vec()),
        ("binary.png", garbage(4096)),
        ("utf16.png", utf16le("not an image")),
        ("zero.png", png_header(0, 0)),
        ("huge.png", png_header(1_000_000, 1_000_000)),
        ("wide.png", png_header(u32::MAX >> 1, 1)),
        ("truncated.jpg", texture_seeds()[1][..100].to_vec()),
    ];
    for (name, bytes) in cases {
        let path = dir.write(name, &bytes);
        let r = must_return(name.to_owned(), move || {
            load_texture(&path).map(|t| t.dimensions())
        })
        .unwrap_or_else(|e| panic!("{e}"));
        let e = r.expect_err(name).to_string();
        assert!(e.contains(name), "{name}: {e}");
    }
    assert!(load_texture(&dir.0.join("missing.png")).is_err());
}

/// A 70-byte PNG whose header claims a huge image, with no image data: refused from the
/// header when over the texture limits, before anything is allocated; within them, the
/// decoder allocates the image it was promised (at most the limit) and then finds the
/// data missing.
///
/// Found by `fuzz_texture` before the limits: a 1041-byte PNG claiming 64512 x 2048 RGB
/// made the decoder allocate 396 MB at once (the image crate's default limit was 512 MiB,
/// with no limit on the size).
#[test]
fn texture_header_claims_are_bounded() {
    let dir = TempDir::new("texclaim");
    for (w, h, refused_early) in [
        (64_512, 2048, true),
        (11_000, 11_000, true),
        (16_385, 16, true),
        (8000, 8000, false),
    ] {
        let bytes = png_header(w, h);
        let path = dir.write("claim.png", &bytes);
        let outcome = bounded(&format!("a {w}x{h} PNG header"), move || {
            load_texture(&path).map(|t| t.dimensions())
        })
        .unwrap_or_else(|e| panic!("{e}"));
        assert!(outcome.value.is_err(), "{w}x{h}: accepted");
        let limit = if refused_early {
            1 << 20
        } else {
            TEXTURE_ALLOC_LIMIT
        };
        assert!(
            outcome.largest_alloc <= limit,
            "{w}x{h}: allocated {} bytes for a {}-byte file (limit {limit})",
            outcome.largest_alloc,
            bytes.len()
        );
    }
}

/// `Scene::load` of `bytes` must fail with an error containing `needle`.
fn scene_error(bytes: &[u8], needle: &str) {
    let dir = TempDir::new("scenebad");
    let path = dir.write("s.toml", bytes);
    let e = Scene::load(&path).unwrap_err().to_string();
    assert!(
        e.contains("s.toml") && e.contains(needle),
        "{:?}: {e}",
        String::from_utf8_lossy(&bytes[..bytes.len().min(200)])
    );
}

#[test]
fn scene_bad_inputs_are_clear_errors() {
    scene_error(b"", "at least one [[object]]");
    scene_error(b"[[object]]\nprimitive = \"sph", "line 2");
    scene_error(&garbage(3000), "not valid UTF-8");
    scene_error(
        &utf16le("[[object]]\nprimitive = \"cube\"\n"),
        "not valid UTF-8",
    );
    let cube = "[[object]]\nprimitive = \"cube\"\n";
    scene_error(
        format!("[camera]\neye = [nan, 0.0, 3.0]\n{cube}").as_bytes(),
        "camera.eye",
    );
    scene_error(
        format!("[camera]\neye = [1e308, 0.0, 3.0]\n{cube}").as_bytes(),
        "camera.eye",
    );
    scene_error(
        format!("[camera]\nfar = inf\n{cube}").as_bytes(),
        "camera.far",
    );
    scene_error(
        b"[[object]]\nprimitive = \"sphere\"\nsegments = 4294967296\n",
        "expected u32",
    );
    scene_error(
        b"[[object]]\nprimitive = \"sphere\"\nsegments = 4097\n",
        "segments",
    );
    scene_error(
        format!("[output]\nwidth = 16385\n{cube}").as_bytes(),
        "output.width",
    );
    let mut lights = String::new();
    for _ in 0..9 {
        lights.push_str("[[light]]\n");
    }
    scene_error(format!("{lights}{cube}").as_bytes(), "1 to 8 lights");
    // Deeply nested arrays: an error, not a stack overflow.
    let deep = format!("x = {}{}\n", "[".repeat(100_000), "]".repeat(100_000));
    scene_error(deep.as_bytes(), "line 1");
    // Over the 16 MiB limit for text files: refused without being read.
    let dir = TempDir::new("scenehuge");
    let path = dir.0.join("huge.toml");
    std::fs::File::create(&path)
        .unwrap()
        .set_len(blinn_phong::files::MAX_TEXT_FILE_BYTES + 1)
        .unwrap();
    let e = Scene::load(&path).unwrap_err().to_string();
    assert!(e.contains("exceed the limit"), "{e}");
}

/// A scene file of a few lines must not make the loader build more triangles than the
/// limit OBJ files are held to ([`DEFAULT_MAX_TRIANGLES`]): three spheres of 2048 x 2046
/// are 25 million triangles (about 700 MB).
///
/// (src/world.rs counts every object against one budget, and checks a primitive's count
/// from its parameters before building it.)
#[test]
fn scene_primitives_are_held_to_the_triangle_limit() {
    let object = "[[object]]\nprimitive = \"sphere\"\nsegments = 2048\nrings = 2046\n";
    let text = object.repeat(3);
    let scene = match Scene::from_toml_str(&text, Path::new(ROOT), Path::new("many spheres")) {
        Ok(scene) => scene,
        Err(_) => return, // refused by validation: fine
    };
    let expected = 3 * 2048 * (2 * 2046 - 2);
    assert!(expected > DEFAULT_MAX_TRIANGLES);
    match LoadedScene::load(scene) {
        Err(e) => assert!(e.to_string().contains("limit"), "{e}"),
        Ok(loaded) => panic!(
            "a 3-object scene file loaded {} triangles, over the limit of {DEFAULT_MAX_TRIANGLES}",
            loaded.triangle_count()
        ),
    }
}

/// The OBJ loader's normalized copy of the text stays proportionate to the file: numbers
/// are rewritten in their shortest form. Before, they were written with `{}`, which spells
/// `1e38` as 39 digits and `1e-45` as 47 characters: a file of such coordinates grew
/// tenfold in the copy (a 2 GiB OBJ, the size limit, to about 20 GB).
#[test]
fn obj_normalized_copy_is_proportionate() {
    let mut text = String::new();
    for _ in 0..50_000 {
        text.push_str("v 1e38 -1e-45 3e-39\n");
    }
    text.push_str("f 1 2 3\n");
    let len = text.len();
    let outcome = bounded("50 000 vertices of extreme exponents", move || {
        load_obj_str("exponents.obj", &text, 10).map(|p| p.len())
    })
    .unwrap_or_else(|e| panic!("{e}"));
    assert!(outcome.value.is_ok());
    assert!(
        outcome.largest_alloc <= 4 * len,
        "a {len}-byte OBJ made a {}-byte allocation",
        outcome.largest_alloc
    );
}
