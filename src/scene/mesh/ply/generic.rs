//! The generic PLY path: every element read through `ply-rs-bw` into an [`Element`] of
//! ours (only the properties used are kept), any encoding and property type, then the
//! vertices checked and the faces and strips triangulated. The fast path
//! ([`super::super::ply_fast`]) falls back to it for whatever it does not take.

use std::path::Path;

use glam::{DVec3, Vec2, Vec3};
use ply_rs_bw::parser::Parser;
use ply_rs_bw::ply::{ElementDef, Encoding, Header, Property, PropertyAccess, PropertyType};

use super::super::obj::local_origin;
use super::super::{MeshFile, file_error};
use super::{Columns, Faces, finish};
use crate::error::Result;
use crate::scene::warnings::{WarningKind, Warnings};

/// One element of any kind, with the properties this loader reads.
#[derive(Default)]
pub(super) struct Element {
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

/// The generic path: every element through `ply-rs-bw`.
pub(crate) fn load_generic(
    path: &Path,
    header: &Header,
    data: &[u8],
    max_triangles: usize,
    warnings: Warnings,
) -> Result<MeshFile> {
    let parser = Parser::<Element>::new();
    let mut reader = data;
    let mut vertices = Vec::new();
    let mut faces = Vec::new();
    let mut strips = Vec::new();
    let mut warnings = warnings;
    // Where a binary file's data ends early: each element's count read and declared.
    let mut truncated: Option<Vec<String>> = None;
    let mut faces_declared = 0;
    for (name, def) in &header.elements {
        if matches!(name.as_str(), "face" | "tristrips") {
            faces_declared += def.count;
        }
        if let Some(counts) = &mut truncated {
            if def.count > 0 {
                counts.push(format!("{name} 0 of {}", def.count));
            }
            continue;
        }
        if def.properties.is_empty() {
            // Rows of nothing: no data to read, and reading a count of them (which the
            // header may put in the billions) would loop that often for nothing.
            if name == "vertex" && def.count > 0 {
                return Err(file_error(
                    path,
                    format!(
                        "invalid PLY: its {} vertices have no properties (no x, y, z)",
                        def.count
                    ),
                ));
            }
            continue;
        }
        let start = reader;
        let elements = match parser.read_payload_for_element(&mut reader, def, header) {
            Ok(elements) => elements,
            Err(_) if header.encoding != Encoding::Ascii => {
                // Binary data ends only by running out: keep the complete elements.
                reader = start;
                let mut one = def.clone();
                one.count = 1;
                let mut read = Vec::new();
                while read.len() < def.count {
                    match parser.read_payload_for_element(&mut reader, &one, header) {
                        Ok(mut e) => read.append(&mut e),
                        Err(_) => break,
                    }
                }
                truncated = Some(vec![format!("{name} {} of {}", read.len(), def.count)]);
                read
            }
            Err(e) => match without_trailing_lists(def) {
                // ASCII rows that stop before their element's trailing lists.
                Some((trimmed, lists)) => {
                    reader = start;
                    let elements = parser
                        .read_payload_for_element(&mut reader, &trimmed, header)
                        .map_err(|_| file_error(path, format!("invalid PLY {name} data: {e}")))?;
                    let kind = WarningKind::PlyRowsWithoutLists;
                    warnings.add(path, kind, None, || format!("{name} rows lack {lists}"));
                    elements
                }
                None => return Err(file_error(path, format!("invalid PLY {name} data: {e}"))),
            },
        };
        match name.as_str() {
            "vertex" => vertices = elements,
            "face" => faces = elements,
            "tristrips" => strips = elements,
            _ => {}
        }
    }
    if let Some(counts) = truncated {
        if faces_declared > 0 && faces.is_empty() && strips.is_empty() {
            return Err(file_error(
                path,
                format!(
                    "invalid PLY: the data ends early ({}), before any face",
                    counts.join(", ")
                ),
            ));
        }
        let kind = WarningKind::PlyTruncated;
        warnings.add(path, kind, None, || counts.join(", "));
    }
    build(path, &vertices, faces, strips, max_triangles, warnings)
}

/// `def` without its trailing list properties, and their names, where it ends in lists
/// after at least one scalar.
fn without_trailing_lists(def: &ElementDef) -> Option<(ElementDef, String)> {
    let mut trimmed = def.clone();
    let mut names = Vec::new();
    while let Some((_, p)) = trimmed.properties.last()
        && matches!(p.data_type, PropertyType::List(..))
    {
        names.push(trimmed.properties.pop().map(|(n, _)| n).unwrap_or_default());
    }
    (!names.is_empty() && !trimmed.properties.is_empty()).then(|| (trimmed, names.join(", ")))
}

/// The part from the vertex and face elements.
fn build(
    path: &Path,
    vertices: &[Element],
    faces: Vec<Element>,
    strips: Vec<Element>,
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
    let columns = Columns {
        positions,
        origin,
        normals,
        colors,
        texcoords,
    };
    let mut sink = Faces::new(path, &columns.positions, max_triangles, 0);
    for face in faces {
        sink.polygon(&face.indices.unwrap_or_default(), &mut warnings)?;
    }
    for (k, strip) in strips.into_iter().enumerate() {
        let kind = WarningKind::TriangleStrips;
        warnings.add(path, kind, None, || format!("tristrips element {k}"));
        sink.strip(k, &strip.indices.unwrap_or_default(), &mut warnings)?;
    }
    let indices = sink.indices;
    finish(path, columns, indices, max_triangles, warnings)
}
