//! glTF buffers and accessors, read here rather than through the `gltf` crate's reader
//! (which panics on some malformed files): every byte range is checked against what holds
//! it before anything is allocated, so a file claiming more than it has is refused by name.
//!
//! An accessor's elements come out as `f64` components (`width` per element), integers
//! normalized as the glTF 2.0 specification's section 3.11 says where `normalized` is set
//! (`max(c / 127, -1)` for a byte, `c / 255` for an unsigned byte, and so on); sparse
//! accessors have their substitutions applied.

use std::path::{Path, PathBuf};

use ::gltf::json::accessor::{ComponentType, Type};
use ::gltf::json::validation::Checked;
use ::gltf::json::{Accessor, Root};

/// The most elements an accessor without a buffer view (zeros plus sparse values) may
/// have: such an accessor's size is not bounded by any bytes in the file.
pub(super) const MAX_VIEWLESS_ELEMENTS: u64 = 1 << 20;

/// Where a buffer's bytes come from.
enum Source {
    /// The GLB file's binary chunk.
    Blob,
    /// A `data:` URI's base64 payload.
    Data(String),
    /// A file, relative to the glTF file's folder (the URI percent-decoded).
    File(PathBuf),
    /// Nothing: no URI and no binary chunk to stand for it.
    Missing,
}

/// The file's buffers, each read when first needed (a buffer only animations use is never
/// read), each checked to hold at least its `byteLength`.
pub(super) struct Buffers {
    sources: Vec<(Source, u64)>,
    loaded: Vec<Option<Vec<u8>>>,
    blob: Option<Vec<u8>>,
}

impl Buffers {
    /// The buffers of `root`, external ones found beside `path`; `blob` is a GLB's binary
    /// chunk.
    pub(super) fn new(root: &Root, path: &Path, blob: Option<Vec<u8>>) -> Self {
        let dir = path.parent().unwrap_or(Path::new(""));
        let sources = root
            .buffers
            .iter()
            .enumerate()
            .map(|(i, b)| {
                let source = match &b.uri {
                    Some(uri) if uri.starts_with("data:") => Source::Data(uri.clone()),
                    Some(uri) => Source::File(dir.join(percent_decode(uri))),
                    // The GLB chunk stands for the first buffer without a URI.
                    None if i == 0 && blob.is_some() => Source::Blob,
                    None => Source::Missing,
                };
                (source, b.byte_length.0)
            })
            .collect();
        Buffers {
            loaded: (0..root.buffers.len()).map(|_| None).collect(),
            sources,
            blob,
        }
    }

    /// The bytes of buffer `i`, read the first time.
    pub(super) fn get(&mut self, i: usize) -> Result<&[u8], String> {
        let Some((source, length)) = self.sources.get(i) else {
            return Err(format!(
                "buffers[{i}] does not exist (the file has {})",
                self.sources.len()
            ));
        };
        if self.loaded[i].is_none() {
            let bytes = match source {
                Source::Blob => self.blob.take().unwrap_or_default(),
                Source::Data(uri) => data_uri(uri).map_err(|e| format!("buffers[{i}]: {e}"))?,
                Source::File(p) => crate::files::read_bounded(p, crate::files::MAX_MESH_FILE_BYTES)
                    .map_err(|e| format!("buffers[{i}]: {e}"))?,
                Source::Missing => {
                    return Err(format!(
                        "buffers[{i}] has no uri and the file no binary chunk for it"
                    ));
                }
            };
            if (bytes.len() as u64) < *length {
                return Err(format!(
                    "buffers[{i}] holds {} bytes, fewer than its byteLength {length}",
                    bytes.len()
                ));
            }
            self.loaded[i] = Some(bytes);
        }
        Ok(self.loaded[i].as_deref().unwrap_or_default())
    }

    /// The bytes of buffer view `v`, range-checked against its buffer.
    pub(super) fn view(&mut self, root: &Root, v: usize) -> Result<&[u8], String> {
        let Some(view) = root.buffer_views.get(v) else {
            return Err(format!("bufferViews[{v}] does not exist"));
        };
        let start = view.byte_offset.map_or(0, |o| o.0);
        let len = view.byte_length.0;
        let b = view.buffer.value();
        let data = self.get(b)?;
        let end = start.saturating_add(len);
        if end > data.len() as u64 {
            return Err(format!(
                "bufferViews[{v}]: bytes {start}..{end} are past the end of buffers[{b}] ({} \
                 bytes)",
                data.len()
            ));
        }
        Ok(&data[start as usize..end as usize])
    }
}

/// `%XX` escapes in a relative URI decoded (invalid ones kept as written).
pub(super) fn percent_decode(uri: &str) -> String {
    let b = uri.as_bytes();
    let mut out = Vec::with_capacity(b.len());
    let mut i = 0;
    while i < b.len() {
        let hex = |c: u8| (c as char).to_digit(16);
        if b[i] == b'%'
            && i + 2 < b.len()
            && let (Some(h), Some(l)) = (hex(b[i + 1]), hex(b[i + 2]))
        {
            out.push((h * 16 + l) as u8);
            i += 3;
        } else {
            out.push(b[i]);
            i += 1;
        }
    }
    String::from_utf8_lossy(&out).into_owned()
}

/// The bytes of a `data:` URI (`data:[type][;base64],payload`); only base64 payloads are
/// binary, as glTF writes them.
pub(super) fn data_uri(uri: &str) -> Result<Vec<u8>, String> {
    let rest = uri.strip_prefix("data:").unwrap_or(uri);
    let Some((head, payload)) = rest.split_once(',') else {
        return Err("a data URI without a comma".into());
    };
    if !head.ends_with(";base64") {
        return Err(format!(
            "a data URI that is not base64 (\"data:{head},...\")"
        ));
    }
    base64(payload)
}

/// Standard base64 (RFC 4648, `+/`, padding optional; the URL-safe `-_` accepted too).
fn base64(text: &str) -> Result<Vec<u8>, String> {
    let mut out = Vec::with_capacity(text.len() / 4 * 3);
    let mut acc = 0u32;
    let mut bits = 0;
    for (i, c) in text.bytes().enumerate() {
        let v = match c {
            b'A'..=b'Z' => c - b'A',
            b'a'..=b'z' => c - b'a' + 26,
            b'0'..=b'9' => c - b'0' + 52,
            b'+' | b'-' => 62,
            b'/' | b'_' => 63,
            b'=' => break,
            b' ' | b'\n' | b'\r' | b'\t' => continue,
            _ => {
                return Err(format!(
                    "base64 payload has {:?} at character {i}",
                    c as char
                ));
            }
        };
        acc = (acc << 6) | u32::from(v);
        bits += 6;
        if bits >= 8 {
            bits -= 8;
            out.push((acc >> bits) as u8);
            acc &= (1 << bits) - 1;
        }
    }
    Ok(out)
}

/// An accessor read: `values.len() == count * width`.
pub(super) struct Read {
    /// The components, element after element.
    pub values: Vec<f64>,
    /// Components per element.
    pub width: usize,
}

impl Read {
    /// The number of elements.
    pub(super) fn count(&self) -> usize {
        self.values.len().checked_div(self.width).unwrap_or(0)
    }

    /// Element `i`'s components.
    pub(super) fn get(&self, i: usize) -> &[f64] {
        &self.values[i * self.width..(i + 1) * self.width]
    }
}

/// The element types an attribute may have: `types` (e.g. `VEC3`), and whether integer
/// components are allowed.
pub(super) struct Expect {
    pub types: &'static [Type],
    pub integers: bool,
}

/// Reads accessor `index` as `what` (`"POSITION of meshes[0].primitives[1]"`, for
/// messages), checking its element type against `expect`.
/// [`read`] of a vertex attribute: it must have one element per position (`n`).
pub(super) fn read_per_vertex(
    root: &Root,
    buffers: &mut Buffers,
    index: usize,
    what: &str,
    expect: &Expect,
    n: usize,
) -> Result<Read, String> {
    let r = read(root, buffers, index, what, expect)?;
    if r.count() != n {
        return Err(format!(
            "{what} (accessors[{index}]) has {} elements for {n} positions",
            r.count()
        ));
    }
    Ok(r)
}

/// Refuses `n` items of `size` bytes from byte `offset` that do not fit in `bufferViews[view]`
/// (`len` bytes); `what` names them ("sparse indices").
fn check_span(
    name: &str,
    what: &str,
    n: u64,
    size: u64,
    offset: u64,
    view: usize,
    len: usize,
) -> Result<(), String> {
    if n.checked_mul(size)
        .and_then(|b| b.checked_add(offset))
        .is_none_or(|end| end > len as u64)
    {
        return Err(format!(
            "{name}: {n} {what} from byte {offset} go past the end of bufferViews[{view}] ({len} bytes)"
        ));
    }
    Ok(())
}

pub(super) fn read(
    root: &Root,
    buffers: &mut Buffers,
    index: usize,
    what: &str,
    expect: &Expect,
) -> Result<Read, String> {
    let name = format!("accessors[{index}] ({what})");
    let Some(acc) = root.accessors.get(index) else {
        return Err(format!("{name} does not exist"));
    };
    let (ctype, ty) = kinds(acc).ok_or_else(|| format!("{name}: invalid type"))?;
    if !expect.types.contains(&ty) {
        return Err(format!("{name}: {ty:?} where {:?} is read", expect.types));
    }
    if !expect.integers && ctype != ComponentType::F32 {
        return Err(format!("{name}: {ctype:?} components where FLOAT is read"));
    }
    let width = ty.multiplicity();
    let csize = ctype.size();
    let elem = csize * width;
    let count = acc.count.0;
    let normalized = acc.normalized;
    let mut values;
    match acc.buffer_view {
        Some(v) => {
            let v = v.value();
            let stride = root
                .buffer_views
                .get(v)
                .and_then(|view| view.byte_stride)
                .map_or(elem, |s| s.0);
            let data = buffers.view(root, v).map_err(|e| format!("{name}: {e}"))?;
            if stride < elem {
                return Err(format!(
                    "{name}: bufferViews[{v}]'s byteStride {stride} is less than an element's \
                     {elem} bytes"
                ));
            }
            let offset = acc.byte_offset.map_or(0, |o| o.0);
            let needed = match count {
                0 => Some(0),
                n => (n - 1)
                    .checked_mul(stride as u64)
                    .and_then(|b| b.checked_add(offset))
                    .and_then(|b| b.checked_add(elem as u64)),
            };
            if needed.is_none_or(|n| n > data.len() as u64) {
                return Err(format!(
                    "{name}: {count} elements of {elem} bytes from byte {offset} (stride \
                     {stride}) go past the end of bufferViews[{v}] ({} bytes)",
                    data.len()
                ));
            }
            values = Vec::with_capacity(count as usize * width);
            for k in 0..count as usize {
                let at = offset as usize + k * stride;
                for c in 0..width {
                    let b = &data[at + c * csize..at + (c + 1) * csize];
                    values.push(component(b, ctype, normalized));
                }
            }
        }
        None => {
            if count > MAX_VIEWLESS_ELEMENTS {
                return Err(format!(
                    "{name}: {count} elements without a bufferView, more than the \
                     {MAX_VIEWLESS_ELEMENTS} read"
                ));
            }
            values = vec![0.0; count as usize * width];
        }
    }
    if let Some(sparse) = &acc.sparse {
        let n = sparse.count.0;
        let Checked::Valid(itype) = sparse.indices.component_type else {
            return Err(format!("{name}: sparse indices of an invalid type"));
        };
        let itype = itype.0;
        let isz = itype.size();
        let iv = sparse.indices.buffer_view.value();
        let ioff = sparse.indices.byte_offset.0;
        let indices = buffers.view(root, iv).map_err(|e| format!("{name}: {e}"))?;
        check_span(
            &name,
            "sparse indices",
            n,
            isz as u64,
            ioff,
            iv,
            indices.len(),
        )?;
        let slots: Vec<u64> = (0..n as usize)
            .map(|k| {
                let at = ioff as usize + k * isz;
                component(&indices[at..at + isz], itype, false) as u64
            })
            .collect();
        if let Some((k, &s)) = slots.iter().enumerate().find(|&(_, &s)| s >= count) {
            return Err(format!(
                "{name}: sparse index {s} (entry {k}) is out of range for {count} elements"
            ));
        }
        let vv = sparse.values.buffer_view.value();
        let voff = sparse.values.byte_offset.0;
        let vals = buffers.view(root, vv).map_err(|e| format!("{name}: {e}"))?;
        check_span(&name, "sparse values", n, elem as u64, voff, vv, vals.len())?;
        for (k, &s) in slots.iter().enumerate() {
            for c in 0..width {
                let at = voff as usize + k * elem + c * csize;
                values[s as usize * width + c] =
                    component(&vals[at..at + csize], ctype, normalized);
            }
        }
    }
    Ok(Read { values, width })
}

/// The component and element types of `acc`, when both are valid.
pub(super) fn kinds(acc: &Accessor) -> Option<(ComponentType, Type)> {
    match (acc.component_type, acc.type_) {
        (Checked::Valid(c), Checked::Valid(t)) => Some((c.0, t)),
        _ => None,
    }
}

/// One little-endian component of `ty` from `b` (exactly its size), normalized where
/// `normalized` says so.
fn component(b: &[u8], ty: ComponentType, normalized: bool) -> f64 {
    let (v, max) = match ty {
        ComponentType::I8 => (f64::from(b[0] as i8), 127.0),
        ComponentType::U8 => (f64::from(b[0]), 255.0),
        ComponentType::I16 => (f64::from(i16::from_le_bytes([b[0], b[1]])), 32767.0),
        ComponentType::U16 => (f64::from(u16::from_le_bytes([b[0], b[1]])), 65535.0),
        ComponentType::U32 => (
            f64::from(u32::from_le_bytes([b[0], b[1], b[2], b[3]])),
            f64::from(u32::MAX),
        ),
        ComponentType::F32 => {
            return f64::from(f32::from_le_bytes([b[0], b[1], b[2], b[3]]));
        }
    };
    if normalized { (v / max).max(-1.0) } else { v }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn base64_decodes_rfc4648_examples() {
        // RFC 4648 section 10's test vectors.
        for (text, plain) in [
            ("", ""),
            ("Zg==", "f"),
            ("Zm8=", "fo"),
            ("Zm9v", "foo"),
            ("Zm9vYg==", "foob"),
            ("Zm9vYmE=", "fooba"),
            ("Zm9vYmFy", "foobar"),
        ] {
            assert_eq!(base64(text).unwrap(), plain.as_bytes(), "{text}");
        }
        assert!(base64("Zm9v!").unwrap_err().contains("'!'"));
        assert!(
            data_uri("data:text/plain,hello")
                .unwrap_err()
                .contains("not base64")
        );
        assert_eq!(
            data_uri("data:application/octet-stream;base64,Zm9v").unwrap(),
            b"foo"
        );
    }

    #[test]
    fn normalized_components_follow_the_specification() {
        assert_eq!(component(&[127], ComponentType::I8, true), 1.0);
        assert_eq!(component(&[0x80], ComponentType::I8, true), -1.0);
        assert_eq!(component(&[0x81], ComponentType::I8, true), -1.0);
        assert_eq!(component(&[255], ComponentType::U8, true), 1.0);
        assert_eq!(component(&[0xff, 0xff], ComponentType::U16, true), 1.0);
        assert_eq!(component(&[0x00, 0x80], ComponentType::I16, true), -1.0);
        assert_eq!(component(&[0xff, 0x7f], ComponentType::I16, true), 1.0);
        assert_eq!(
            component(&[0x00, 0x80], ComponentType::I16, false),
            -32768.0
        );
        assert_eq!(
            component(&1.5f32.to_le_bytes(), ComponentType::F32, true),
            1.5
        );
    }

    #[test]
    fn percent_escapes_are_decoded() {
        assert_eq!(percent_decode("a%20b.bin"), "a b.bin");
        assert_eq!(percent_decode("100%"), "100%");
        assert_eq!(percent_decode("%zz"), "%zz");
    }
}
