//! Bad bytes: assets read as bytes, UTF-16 and garbage, and the byte mutations the fuzz
//! tests apply (with the proptest configuration).

use std::path::Path;

use proptest::prelude::*;
use proptest::sample::Index;

use super::common::ROOT;

pub(crate) fn asset(path: &str) -> Vec<u8> {
    std::fs::read(Path::new(ROOT).join(path)).unwrap()
}

pub(crate) fn utf16le(text: &str) -> Vec<u8> {
    let mut out = vec![0xFF, 0xFE];
    for u in text.encode_utf16() {
        out.extend(u.to_le_bytes());
    }
    out
}

/// Bytes that are neither text nor any image format.
pub(crate) fn garbage(n: usize) -> Vec<u8> {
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

#[derive(Clone, Debug)]
pub(crate) enum Mutation {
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
pub(crate) const TEXT_TOKENS: &[&[u8]] = &[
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

/// Tokens that reach the interesting paths of STL and PLY (headers, counts, keywords).
pub(crate) const MESH_TOKENS: &[&[u8]] = &[
    b"solid ",
    b"solid",
    b"facet normal ",
    b"outer loop\n",
    b"vertex ",
    b"endloop\n",
    b"endfacet\n",
    b"endsolid",
    b"ply\n",
    b"format ascii 1.0\n",
    b"format binary_little_endian 1.0\n",
    b"format binary_big_endian 1.0\n",
    b"element vertex 4294967295\n",
    b"element face 2147483647\n",
    b"element edge 3\n",
    b"property float x\n",
    b"property double nx\n",
    b"property uchar red\n",
    b"property list uchar int vertex_indices\n",
    b"property list uint uint vertex_indices\n",
    b"end_header\n",
    b"255 ",
    b"-1 ",
    b"nan ",
    b"1e39 ",
    b"\n",
    b"\x00",
    b"\xff\xff\xff\xff",
    b"\x00\x00\x80\x7f",
    b"\x00\x00\xc0\x7f",
];

/// Tokens for binary formats (PNG chunk names, big-endian sizes).
pub(crate) const BINARY_TOKENS: &[&[u8]] = &[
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

pub(crate) fn mutation(tokens: &'static [&'static [u8]]) -> impl Strategy<Value = Mutation> {
    prop_oneof![
        3 => (any::<Index>(), any::<u8>()).prop_map(|(i, b)| Mutation::Set(i, b)),
        3 => (any::<Index>(), prop::sample::select(tokens)).prop_map(|(i, t)| Mutation::Insert(i, t)),
        2 => (any::<Index>(), 1usize..64).prop_map(|(i, n)| Mutation::Delete(i, n)),
        1 => (any::<Index>(), 1usize..64, 1usize..64).prop_map(|(i, n, t)| Mutation::Repeat(i, n, t)),
        1 => any::<Index>().prop_map(Mutation::Truncate),
    ]
}

pub(crate) fn apply(seed: &[u8], mutations: &[Mutation]) -> Vec<u8> {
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
pub(crate) fn fix_png_crcs(b: &mut [u8]) {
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
pub(crate) fn fuzz_config(cases: u32) -> ProptestConfig {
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

pub(crate) fn obj_seeds() -> Vec<Vec<u8>> {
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

pub(crate) fn texture_seeds() -> Vec<Vec<u8>> {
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

pub(crate) fn scene_seeds() -> Vec<Vec<u8>> {
    let mut seeds: Vec<Vec<u8>> = std::fs::read_dir(Path::new(ROOT).join("assets/scenes"))
        .unwrap()
        .filter_map(|e| e.ok())
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .map(|p| std::fs::read(p).unwrap())
        .collect();
    seeds.sort();
    seeds.push(crate::scene::DEFAULT_SCENE_TOML.as_bytes().to_vec());
    seeds
}
