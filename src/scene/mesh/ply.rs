//! PLY files, ASCII and binary (little and big endian), through `ply-rs-bw`.
//!
//! `ply-rs-bw` (MIT; the maintained fork of `ply-rs`) parses the header and the three
//! encodings into an element type of ours, so only the properties used are kept:
//! `x y z` (float or double: double keeps its precision through the local origin),
//! `nx ny nz`, colours (`red green blue`, as bytes 0..255, shorts or floats 0..1),
//! texcoords (`s t`, `u v`, `texture_u texture_v`) and the face list (`vertex_indices` or
//! `vertex_index`) of any size. Version 3 is used: 4 needs Rust 1.87, this crate's MSRV is
//! 1.85.

use std::io::{BufReader, Cursor};
use std::path::Path;

use glam::{DVec3, Vec2, Vec3};
use ply_rs_bw::parser::Parser;
use ply_rs_bw::ply::{Property, PropertyAccess};

use super::obj::local_origin;
use super::{Mesh, MeshFile, file_error, over_budget, polygon};
use crate::error::Result;
use crate::scene::warnings::{WarningKind, Warnings};

/// Whether `bytes` start with PLY's magic line.
pub(crate) fn is_ply(bytes: &[u8]) -> bool {
    bytes.starts_with(b"ply\n") || bytes.starts_with(b"ply\r\n")
}

/// One element of any kind, with the properties this loader reads.
#[derive(Default)]
struct Element {
    xyz: [Option<f64>; 3],
    normal: [Option<f32>; 3],
    rgb: [Option<f32>; 3],
    uv: [Option<f32>; 2],
    indices: Option<Vec<i64>>,
}

/// A scalar property as f64 (`None` for a list).
fn scalar(p: &Property) -> Option<f64> {
    Some(match *p {
        Property::Char(x) => x.into(),
        Property::UChar(x) => x.into(),
        Property::Short(x) => x.into(),
        Property::UShort(x) => x.into(),
        Property::Int(x) => x.into(),
        Property::UInt(x) => x.into(),
        Property::Float(x) => x.into(),
        Property::Double(x) => x,
        _ => return None,
    })
}

/// A colour channel in 0..1: integers are scaled by their type's maximum.
fn channel(p: &Property) -> Option<f32> {
    Some(match *p {
        Property::UChar(x) => f32::from(x) / 255.0,
        Property::UShort(x) => f32::from(x) / 65535.0,
        Property::Float(x) => x,
        Property::Double(x) => x as f32,
        _ => return None,
    })
}

fn list(p: Property) -> Option<Vec<i64>> {
    Some(match p {
        Property::ListChar(v) => v.into_iter().map(i64::from).collect(),
        Property::ListUChar(v) => v.into_iter().map(i64::from).collect(),
        Property::ListShort(v) => v.into_iter().map(i64::from).collect(),
        Property::ListUShort(v) => v.into_iter().map(i64::from).collect(),
        Property::ListInt(v) => v.into_iter().map(i64::from).collect(),
        Property::ListUInt(v) => v.into_iter().map(i64::from).collect(),
        _ => return None,
    })
}

/// The properties read, by name; every other one is ignored (a warning, from the header).
const KNOWN: &[&str] = &[
    "x",
    "y",
    "z",
    "nx",
    "ny",
    "nz",
    "red",
    "green",
    "blue",
    "alpha",
    "s",
    "t",
    "u",
    "v",
    "texture_u",
    "texture_v",
    "vertex_indices",
    "vertex_index",
];

impl PropertyAccess for Element {
    fn new() -> Self {
        Element::default()
    }

    fn set_property(&mut self, name: &str, p: Property) {
        let f = |p: &Property| scalar(p).map(|x| x as f32);
        match name {
            "x" => self.xyz[0] = scalar(&p),
            "y" => self.xyz[1] = scalar(&p),
            "z" => self.xyz[2] = scalar(&p),
            "nx" => self.normal[0] = f(&p),
            "ny" => self.normal[1] = f(&p),
            "nz" => self.normal[2] = f(&p),
            "red" => self.rgb[0] = channel(&p),
            "green" => self.rgb[1] = channel(&p),
            "blue" => self.rgb[2] = channel(&p),
            "s" | "u" | "texture_u" => self.uv[0] = f(&p),
            "t" | "v" | "texture_v" => self.uv[1] = f(&p),
            "vertex_indices" | "vertex_index" => self.indices = list(p),
            _ => {}
        }
    }
}

/// Loads the PLY in `bytes` (read from `path`) as one part named after the file.
///
/// Faces of any size are triangulated as OBJ polygons are (fan or ear clipping); a face
/// with an index out of range, a repeated index or fewer than 3 corners is skipped with
/// a warning, as are properties and elements this loader does not read. Normals are the
/// file's when every vertex has `nx ny nz`, else smooth; colours and texcoords are kept
/// when every vertex has them. Errors name the file: a malformed header or payload, a
/// vertex without `x y z` or with a non-finite one, no triangles, or more than
/// `max_triangles`.
pub(crate) fn load_ply(path: &Path, bytes: &[u8], max_triangles: usize) -> Result<MeshFile> {
    let parser = Parser::<Element>::new();
    let mut reader = BufReader::new(Cursor::new(bytes));
    let header = parser
        .read_header(&mut reader)
        .map_err(|e| file_error(path, format!("invalid PLY header: {e}")))?;
    let mut warnings = Warnings::default();
    let mut vertices = Vec::new();
    let mut faces = Vec::new();
    for (name, def) in &header.elements {
        let used = matches!(name.as_str(), "vertex" | "face");
        if !used {
            let kind = WarningKind::IgnoredProperty;
            warnings.add(path, kind, None, || format!("element {name}"));
        }
        for p in def.properties.keys() {
            if used && !KNOWN.contains(&p.as_str()) {
                let kind = WarningKind::IgnoredProperty;
                warnings.add(path, kind, None, || format!("{name} property {p}"));
            }
        }
        if name == "face" && def.count > max_triangles {
            return Err(over_budget(
                path,
                format_args!("{} faces", def.count),
                max_triangles,
            ));
        }
        let elements = parser
            .read_payload_for_element(&mut reader, def, &header)
            .map_err(|e| file_error(path, format!("invalid PLY {name} data: {e}")))?;
        match name.as_str() {
            "vertex" => vertices = elements,
            "face" => faces = elements,
            _ => {}
        }
    }
    build(path, &vertices, faces, max_triangles, warnings)
}

/// The part from the vertex and face elements.
fn build(
    path: &Path,
    vertices: &[Element],
    faces: Vec<Element>,
    max_triangles: usize,
    mut warnings: Warnings,
) -> Result<MeshFile> {
    let mut points = Vec::with_capacity(vertices.len());
    for (k, v) in vertices.iter().enumerate() {
        let [Some(x), Some(y), Some(z)] = v.xyz else {
            return Err(file_error(path, format!("vertex {k} has no x y z")));
        };
        let p = DVec3::new(x, y, z);
        if !p.as_vec3().is_finite() {
            return Err(file_error(
                path,
                format!("vertex {k}: a coordinate is not finite"),
            ));
        }
        points.push(p);
    }
    let origin = points.first().map_or(DVec3::ZERO, |&p| local_origin(p));
    let positions: Vec<Vec3> = points.iter().map(|&p| (p - origin).as_vec3()).collect();
    let all = |f: &dyn Fn(&Element) -> bool| !vertices.is_empty() && vertices.iter().all(f);
    let normals = all(&|v| v.normal.iter().all(Option::is_some)).then(|| {
        vertices
            .iter()
            .map(|v| Vec3::from(v.normal.map(|c| c.unwrap_or(0.0))))
            .collect::<Vec<_>>()
    });
    let colors = all(&|v| v.rgb.iter().all(Option::is_some)).then(|| {
        vertices
            .iter()
            .map(|v| Vec3::from(v.rgb.map(|c| c.unwrap_or(1.0))))
            .collect::<Vec<_>>()
    });
    let texcoords = all(&|v| v.uv.iter().all(Option::is_some)).then(|| {
        vertices
            .iter()
            .map(|v| Vec2::from(v.uv.map(|c| c.unwrap_or(0.0))))
            .collect::<Vec<_>>()
    });
    let mut indices = Vec::new();
    let mut triangles = 0usize;
    for (k, face) in faces.into_iter().enumerate() {
        let corners = face.indices.unwrap_or_default();
        let n = positions.len() as i64;
        let why = if corners.len() < 3 {
            Some(format!("face {k} has {} corners", corners.len()))
        } else if let Some(i) = corners.iter().find(|&&i| i < 0 || i >= n) {
            Some(format!(
                "face {k}: index {i} is out of range ({n} vertices)"
            ))
        } else {
            let mut sorted = corners.clone();
            sorted.sort_unstable();
            sorted
                .windows(2)
                .find(|w| w[0] == w[1])
                .map(|w| format!("face {k}: vertex {} is used twice", w[0]))
        };
        if let Some(why) = why {
            warnings.add(path, WarningKind::InvalidFace, None, || why);
            continue;
        }
        triangles = triangles.saturating_add(corners.len() - 2);
        if triangles > max_triangles {
            return Err(over_budget(
                path,
                format_args!("more than {max_triangles} triangles"),
                max_triangles,
            ));
        }
        let pts: Vec<Vec3> = corners.iter().map(|&i| positions[i as usize]).collect();
        let t = polygon::triangulate(&pts);
        if t.fan_fallback {
            let kind = WarningKind::LargePolygonFan;
            warnings.add(path, kind, None, || format!("face {k}"));
        }
        for tri in t.triangles {
            indices.extend(tri.map(|c| corners[c] as u32));
        }
    }
    if indices.is_empty() {
        return Err(file_error(
            path,
            "no triangles (no face with 3 or more valid corners)",
        ));
    }
    let mut mesh = Mesh {
        normals: normals.unwrap_or_default(),
        positions,
        texcoords,
        colors,
        indices,
    };
    if mesh.normals.is_empty() {
        mesh.compute_smooth_normals();
    }
    mesh.validate(path)?;
    Ok(MeshFile::single(path, "ply", mesh, origin, warnings))
}
