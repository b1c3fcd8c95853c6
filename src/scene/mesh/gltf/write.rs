//! A small glTF writer for the tests: accessors over one buffer, written as a `.gltf`
//! (the buffer a base64 `data:` URI or a file beside it) or a `.glb`. The JSON is written
//! by hand, field by field, as the specification spells it, so that the loader is tested
//! against the format rather than against the crate that parses it.

/// Accessors and buffer views over one buffer, and the rest of the JSON.
#[derive(Default)]
pub(crate) struct Writer {
    /// The buffer's bytes.
    pub bin: Vec<u8>,
    views: Vec<String>,
    accessors: Vec<String>,
}

/// `GL_FLOAT` and the integer component types, as glTF numbers them.
pub(crate) const FLOAT: u32 = 5126;
pub(crate) const UNSIGNED_BYTE: u32 = 5121;
pub(crate) const SHORT: u32 = 5122;
pub(crate) const UNSIGNED_SHORT: u32 = 5123;

impl Writer {
    /// A buffer view over `bytes` (appended, 4-byte aligned); its index.
    pub(crate) fn view(&mut self, bytes: &[u8]) -> usize {
        while !self.bin.len().is_multiple_of(4) {
            self.bin.push(0);
        }
        self.views.push(format!(
            "{{\"buffer\": 0, \"byteOffset\": {}, \"byteLength\": {}}}",
            self.bin.len(),
            bytes.len()
        ));
        self.bin.extend_from_slice(bytes);
        self.views.len() - 1
    }

    /// An accessor of `count` elements of `ty` (`"VEC3"`) and `component` over `bytes`;
    /// its index.
    pub(crate) fn raw(
        &mut self,
        bytes: &[u8],
        component: u32,
        ty: &str,
        count: usize,
        normalized: bool,
    ) -> usize {
        let v = self.view(bytes);
        self.accessors.push(format!(
            "{{\"bufferView\": {v}, \"componentType\": {component}, \"type\": \"{ty}\", \
             \"count\": {count}, \"normalized\": {normalized}}}"
        ));
        self.accessors.len() - 1
    }

    /// A float accessor of `ty` with `width` components each.
    pub(crate) fn floats(&mut self, data: &[f32], ty: &str, width: usize) -> usize {
        let bytes: Vec<u8> = data.iter().flat_map(|f| f.to_le_bytes()).collect();
        self.raw(&bytes, FLOAT, ty, data.len() / width, false)
    }

    /// An accessor written as given (for broken ones); its index.
    pub(crate) fn accessor_json(&mut self, json: &str) -> usize {
        self.accessors.push(json.to_owned());
        self.accessors.len() - 1
    }

    /// `u16` indices.
    pub(crate) fn indices_u16(&mut self, data: &[u16]) -> usize {
        let bytes: Vec<u8> = data.iter().flat_map(|i| i.to_le_bytes()).collect();
        self.raw(&bytes, UNSIGNED_SHORT, "SCALAR", data.len(), false)
    }

    /// The JSON of a `.gltf`: the asset, the buffer at `uri` (`None`: a base64 `data:`
    /// URI; `Some("")`: no URI, a GLB's chunk), views, accessors, then `rest` (more
    /// top-level members, each followed by a comma: `"meshes": [...], `).
    pub(crate) fn json(&self, uri: Option<&str>, rest: &str) -> String {
        let uri = match uri {
            None => format!(
                ", \"uri\": \"data:application/octet-stream;base64,{}\"",
                base64(&self.bin)
            ),
            Some("") => String::new(),
            Some(u) => format!(", \"uri\": \"{u}\""),
        };
        format!(
            "{{{rest}\"asset\": {{\"version\": \"2.0\", \"generator\": \"blinn-phong tests\"}}, \
             \"buffers\": [{{\"byteLength\": {}{uri}}}], \"bufferViews\": [{}], \
             \"accessors\": [{}]}}",
            self.bin.len(),
            self.views.join(", "),
            self.accessors.join(", ")
        )
    }

    /// A `.glb`: `json` (written with `uri` `Some("")`) and the buffer as its chunks.
    pub(crate) fn glb(&self, json: &str) -> Vec<u8> {
        glb(json.as_bytes(), &self.bin)
    }
}

/// A GLB container of `json` and `bin`, each chunk padded to 4 bytes (spaces, zeros).
pub(crate) fn glb(json: &[u8], bin: &[u8]) -> Vec<u8> {
    let mut j = json.to_vec();
    while !j.len().is_multiple_of(4) {
        j.push(b' ');
    }
    let mut b = bin.to_vec();
    while !b.len().is_multiple_of(4) {
        b.push(0);
    }
    let total = 12 + 8 + j.len() + if b.is_empty() { 0 } else { 8 + b.len() };
    let mut out = b"glTF".to_vec();
    out.extend(2u32.to_le_bytes());
    out.extend((total as u32).to_le_bytes());
    out.extend((j.len() as u32).to_le_bytes());
    out.extend(b"JSON");
    out.extend(&j);
    if !b.is_empty() {
        out.extend((b.len() as u32).to_le_bytes());
        out.extend(b"BIN\0");
        out.extend(&b);
    }
    out
}

/// Standard base64 with padding (RFC 4648).
pub(crate) fn base64(bytes: &[u8]) -> String {
    const A: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut s = String::new();
    for c in bytes.chunks(3) {
        let n = (u32::from(c[0]) << 16)
            | (u32::from(*c.get(1).unwrap_or(&0)) << 8)
            | u32::from(*c.get(2).unwrap_or(&0));
        for k in 0..4 {
            if k <= c.len() {
                s.push(A[((n >> (18 - 6 * k)) & 63) as usize] as char);
            } else {
                s.push('=');
            }
        }
    }
    s
}

/// A one-mesh scene: node 0 draws mesh 0, whose one primitive is `primitive` (JSON).
pub(crate) fn one_mesh(primitive: &str) -> String {
    format!(
        "\"scene\": 0, \"scenes\": [{{\"nodes\": [0]}}], \"nodes\": [{{\"mesh\": 0}}], \
         \"meshes\": [{{\"primitives\": [{primitive}]}}], "
    )
}
