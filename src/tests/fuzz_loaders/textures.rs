//! Hand-made bad textures, and the bounds on what their headers claim.

use crate::scene::mesh::load_texture;

use super::common::TempDir;
use super::inputs::{asset, fix_png_crcs, garbage, texture_seeds, utf16le};
use super::watch::{TEXTURE_ALLOC_LIMIT, bounded, must_return};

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
    assert!(load_texture(&dir.join("missing.png")).is_err());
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
        if refused_early {
            // The refusal names the numbers.
            let m = outcome.value.unwrap_err().to_string();
            assert!(
                m.contains(&format!("{w}x{h} pixels")) && m.contains("limit"),
                "{m}"
            );
        }
    }
}
