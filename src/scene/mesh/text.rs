//! Text files as real exporters write them: UTF-8 (with or without a byte order mark),
//! UTF-16 with a byte order mark, or Windows-1252 / Latin-1 bytes in names and comments.

use std::path::Path;

use crate::error::{Error, Result};
use crate::scene::warnings::{WarningKind, Warnings};

/// The characters of Windows-1252's 0x80..=0x9F (the rest of the upper half is Latin-1,
/// the same code points as Unicode). Undefined bytes (0x81, 0x8D, 0x8F, 0x90, 0x9D) are
/// the C1 controls, as Windows itself maps them.
const CP1252_HIGH: [char; 32] = [
    '€', '\u{81}', '‚', 'ƒ', '„', '…', '†', '‡', 'ˆ', '‰', 'Š', '‹', 'Œ', '\u{8d}', 'Ž', '\u{8f}',
    '\u{90}', '‘', '’', '“', '”', '•', '–', '—', '˜', '™', 'š', '›', 'œ', '\u{9d}', 'ž', 'Ÿ',
];

/// `bytes` as text: a UTF-8 byte order mark is dropped, UTF-16 with a byte order mark is
/// decoded (a warning), and bytes that are not UTF-8 are read as Windows-1252 (a warning
/// naming the line of the first such byte). A NUL byte outside UTF-16 means the file is
/// binary, not text: an error naming its offset.
pub(crate) fn decode(path: &Path, bytes: Vec<u8>, warnings: &mut Warnings) -> Result<String> {
    let utf16 = match bytes.get(..2) {
        Some([0xff, 0xfe]) => Some(u16::from_le_bytes as fn([u8; 2]) -> u16),
        Some([0xfe, 0xff]) => Some(u16::from_be_bytes as fn([u8; 2]) -> u16),
        _ => None,
    };
    if let Some(unit) = utf16 {
        warnings.add(path, WarningKind::Utf16Text, None, String::new);
        let units = bytes[2..].chunks_exact(2).map(|c| unit([c[0], c[1]]));
        return Ok(char::decode_utf16(units)
            .map(|c| c.unwrap_or(char::REPLACEMENT_CHARACTER))
            .collect());
    }
    if let Some(at) = bytes.iter().position(|&b| b == 0) {
        return Err(Error::Mesh {
            path: path.to_path_buf(),
            message: format!("binary data, not a text file (a NUL byte at offset {at})"),
        });
    }
    let bytes = match bytes.strip_prefix(b"\xef\xbb\xbf") {
        Some(rest) => rest.to_vec(),
        None => bytes,
    };
    match String::from_utf8(bytes) {
        Ok(text) => Ok(text),
        Err(e) => {
            let at = e.utf8_error().valid_up_to();
            let bytes = e.into_bytes();
            let line = 1 + bytes[..at].iter().filter(|&&b| b == b'\n').count();
            warnings.add(path, WarningKind::Latin1Text, Some(line), || {
                format!("byte 0x{:02x}", bytes[at])
            });
            Ok(bytes.iter().map(|&b| windows_1252(b)).collect())
        }
    }
}

/// [`decode`] as bytes that are valid UTF-8, for large files: a file that is UTF-8
/// already (most) is checked on all cores and kept as it is, without its byte order mark;
/// any other goes through [`decode`].
pub(crate) fn decode_bytes(
    path: &Path,
    mut bytes: Vec<u8>,
    warnings: &mut Warnings,
) -> Result<Vec<u8>> {
    use rayon::prelude::*;
    const PIECE: usize = 1 << 20;
    let utf16 = matches!(bytes.get(..2), Some([0xff, 0xfe] | [0xfe, 0xff]));
    // Pieces that start at a character boundary: valid UTF-8 pieces make a valid whole.
    let mut starts = vec![0];
    let mut at = PIECE;
    while at < bytes.len() {
        while at < bytes.len()
            && (0x80..0xc0).contains(&bytes[at])
            && at - starts[starts.len() - 1] < PIECE + 4
        {
            at += 1;
        }
        starts.push(at);
        at += PIECE;
    }
    starts.push(bytes.len());
    let clean = !utf16
        && starts.par_windows(2).all(|w| {
            let piece = &bytes[w[0]..w[1]];
            memchr::memchr(0, piece).is_none() && std::str::from_utf8(piece).is_ok()
        });
    if !clean {
        return decode(path, bytes, warnings).map(String::into_bytes);
    }
    if bytes.starts_with(b"\xef\xbb\xbf") {
        bytes.drain(..3);
    }
    Ok(bytes)
}

fn windows_1252(b: u8) -> char {
    match b {
        0x80..=0x9f => CP1252_HIGH[usize::from(b - 0x80)],
        _ => char::from(b),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn text(bytes: &[u8]) -> (String, Warnings) {
        let mut w = Warnings::default();
        let t = decode(Path::new("t"), bytes.to_vec(), &mut w).unwrap();
        (t, w)
    }

    #[test]
    fn utf8_passes_and_its_bom_is_dropped() {
        assert_eq!(
            text("o café\n".as_bytes()),
            ("o café\n".into(), Warnings::default())
        );
        assert_eq!(text(b"\xef\xbb\xbfv 1 2 3").0, "v 1 2 3");
    }

    #[test]
    fn latin1_and_windows_1252_bytes_are_decoded_with_a_warning() {
        let (t, w) = text(b"# ok\no caf\xe9 \x80 \x93x\x94\n");
        assert_eq!(t, "# ok\no café € “x”\n");
        assert!(w.has(WarningKind::Latin1Text));
        assert_eq!(w.0[0].first_line, Some(2));
    }

    #[test]
    fn utf16_with_a_bom_is_decoded_both_ways() {
        let s = "v 0 0 0\no é\n";
        let le: Vec<u8> = [0xff, 0xfe]
            .into_iter()
            .chain(s.encode_utf16().flat_map(u16::to_le_bytes))
            .collect();
        let be: Vec<u8> = [0xfe, 0xff]
            .into_iter()
            .chain(s.encode_utf16().flat_map(u16::to_be_bytes))
            .collect();
        for bytes in [le, be] {
            let (t, w) = text(&bytes);
            assert_eq!(t, s);
            assert!(w.has(WarningKind::Utf16Text));
        }
    }

    #[test]
    fn binary_is_refused() {
        let mut w = Warnings::default();
        let e = decode(Path::new("b"), b"v 1\0".to_vec(), &mut w).unwrap_err();
        assert!(e.to_string().contains("offset 3"), "{e}");
    }
}
