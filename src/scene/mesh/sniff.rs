//! Mesh formats this project does not read, recognised by their magic bytes (and, where the
//! bytes alone say too little, the file's extension), so that such a file is refused by
//! name instead of being read as OBJ text and failing on its first binary byte.

use std::path::Path;

/// What a refused file is told it can be instead.
pub(crate) const FORMATS_READ: &str =
    "blinn-phong reads OBJ, STL (binary and ASCII), PLY and glTF 2.0 (.gltf, .glb)";

/// The format of `head` (a file's first bytes) at `path` when it is one this project does
/// not read, as a noun phrase ("a binary FBX file"); `None` for anything else (glTF is
/// read: the caller looks for it first).
pub(crate) fn foreign_format(path: &Path, head: &[u8]) -> Option<&'static str> {
    let ext = path
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase());
    let ext = ext.as_deref();
    if head.starts_with(b"Kaydara FBX Binary") {
        return Some("a binary FBX file");
    }
    if head.starts_with(b"BLENDER") {
        return Some("a Blender (.blend) file");
    }
    if head.starts_with(b"PK\x03\x04") {
        return Some("a ZIP archive (3MF, or a zipped model)");
    }
    if head.starts_with(&[0x4D, 0x4D]) && ext == Some("3ds") {
        return Some("a 3DS file");
    }
    let text = strip_text_start(head);
    if text.starts_with(b"; FBX") {
        return Some("an ASCII FBX file");
    }
    if text.starts_with(b"<?xml") && contains(text, b"<COLLADA") {
        return Some("a COLLADA (.dae) file");
    }
    None
}

/// `head` without a UTF-8 byte order mark and leading blanks.
fn strip_text_start(head: &[u8]) -> &[u8] {
    let b = head.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(head);
    let start = b
        .iter()
        .position(|c| !c.is_ascii_whitespace())
        .unwrap_or(b.len());
    &b[start..]
}

fn contains(hay: &[u8], needle: &[u8]) -> bool {
    hay.windows(needle.len()).any(|w| w == needle)
}

/// The message refusing a file of `format`: what it is and what is read instead.
pub(crate) fn refusal(format: &str) -> String {
    format!("{format}: not read here; {FORMATS_READ}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_magic_names_its_format() {
        let p = Path::new("m.bin");
        let cases: &[(&[u8], &str)] = &[
            (b"Kaydara FBX Binary  \x00\x1a\x00", "binary FBX"),
            (b"BLENDER-v300", "Blender"),
            (b"PK\x03\x04\x14\x00", "ZIP"),
            (b"; FBX 7.4.0 project file\n", "ASCII FBX"),
            (b"<?xml version=\"1.0\"?>\n<COLLADA xmlns=\"x\">", "COLLADA"),
        ];
        for &(bytes, name) in cases {
            let f = foreign_format(p, bytes).unwrap_or_else(|| panic!("{name}: not found"));
            assert!(f.contains(name), "{name}: {f}");
        }
    }

    #[test]
    fn weak_signs_need_the_extension() {
        // "MM" starts many a text file; only a `.3ds` file is taken for 3DS.
        assert_eq!(foreign_format(Path::new("a.obj"), b"MM\x10\x00"), None);
        assert!(foreign_format(Path::new("a.3DS"), b"MM\x10\x00").is_some());
        // glTF is read, not refused (the GLB magic, JSON with "asset").
        assert_eq!(
            foreign_format(Path::new("a.glb"), b"glTF\x02\x00\x00\x00"),
            None
        );
        assert_eq!(
            foreign_format(Path::new("a.gltf"), b"{\"asset\": {}}"),
            None
        );
        // XML that is not COLLADA, and OBJ text, are left to the OBJ reader.
        assert_eq!(foreign_format(Path::new("a.obj"), b"<?xml?><svg/>"), None);
        assert_eq!(foreign_format(Path::new("a.obj"), b"v 0 0 0\n"), None);
    }
}
