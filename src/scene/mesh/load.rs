//! Loading a mesh file: [`load_mesh_file`] reads the file's head, picks the format by
//! content (PLY, STL, glTF, a refused foreign format, else OBJ), refuses a file over the
//! triangle budget early where its header says so, hands the bytes to that format's loader
//! and, for OBJ and PLY, gives every part the normals asked for (the glTF and STL loaders
//! make their own). The OBJ warning for 0-to-255 colours and, after every format, the
//! warning for a mesh whose every triangle has zero area are made here.

use std::path::Path;

use super::{MeshFile, MeshNormals, file_error, gltf, obj, orient, over_budget, ply, sniff, stl};
use crate::error::Result;

/// Loads a mesh file, its format chosen by content: PLY by its `ply` magic line (in any
/// letter case), a binary STL by its size (84 + 50 bytes a triangle), an ASCII STL by
/// `solid` and `facet`, glTF 2.0 by the GLB magic or JSON with an `"asset"` key (or the
/// `.gltf` extension; see [`gltf`]), a format not read here (FBX, 3DS, COLLADA, ZIP/3MF,
/// Blender) by its magic bytes, refused by name, and anything else as OBJ text. `normals` says which normals the
/// meshes get (see [`MeshNormals`]); the triangle budget is `max_triangles`.
///
/// The file's head is read first: a binary STL whose header count, or a PLY whose header's
/// face count, is over the budget is refused before the rest is read.
pub(crate) fn load_mesh_file(
    path: &Path,
    max_triangles: usize,
    normals: MeshNormals,
) -> Result<MeshFile> {
    let mut reader = crate::files::BoundedFile::open(path, crate::files::MAX_MESH_FILE_BYTES)?;
    let len = reader.len();
    let head = reader.head(ply::HEADER_SEARCH)?;
    let label = path.file_name().map_or_else(
        || path.display().to_string(),
        |n| n.to_string_lossy().into_owned(),
    );
    let binary_stl = stl::is_binary_file(&head, len);
    if let Some(n) = stl::binary_count(&head).filter(|&n| binary_stl && n as usize > max_triangles)
    {
        return Err(over_budget(
            path,
            format_args!("{n} triangles"),
            max_triangles,
        ));
    }
    let is_stl = binary_stl || stl::is_ascii(&head);
    let is_gltf = !is_stl && gltf::is_gltf(path, &head);
    if !is_stl
        && !is_gltf
        && !ply::is_ply(&head)
        && let Some(format) = sniff::foreign_format(path, &head)
    {
        return Err(file_error(path, sniff::refusal(format)));
    }
    let mut ply_header = None;
    if !is_stl && !is_gltf && ply::is_ply(&head) {
        match ply::read_header(path, &head) {
            Ok(h) => {
                ply::check_budget(path, &h, max_triangles)?;
                ply_header = Some(h);
            }
            // The header may go on past the head: it is read again from the whole file.
            Err(_) if (head.len() as u64) < len => {}
            Err(e) => return Err(e),
        }
    }
    let bytes = {
        let reading = crate::progress::Progress::bytes(&label, len);
        reading.set(head.len() as u64);
        reader.read_rest(head, &reading)?
    };
    let parsing = crate::progress::Progress::bytes(&label, len);
    if is_gltf {
        let mut file = gltf::load_gltf(path, &bytes, max_triangles, normals)?;
        warn_zero_area(path, &mut file);
        return Ok(file);
    }
    if is_stl {
        // The corners are welded and their normals made as `normals` asks.
        let mut file = stl::load_stl(path, bytes, max_triangles, normals, &parsing)?;
        warn_zero_area(path, &mut file);
        return Ok(file);
    }
    let mut file = if ply::is_ply(&bytes) {
        let header = match ply_header {
            Some(h) => h,
            None => {
                let h = ply::read_header(path, &bytes)?;
                ply::check_budget(path, &h, max_triangles)?;
                h
            }
        };
        ply::load_ply_with(path, &bytes, &header, max_triangles, &parsing)?
    } else {
        let mut file = obj::load_obj_bytes(path, bytes, max_triangles)?;
        colors_from_255(path, &mut file);
        file
    };
    let mut corrections = Vec::new();
    for part in &mut file.parts {
        match normals {
            MeshNormals::Auto => corrections.push(orient::correct(&mut part.mesh)),
            MeshNormals::File => {}
            MeshNormals::Smooth => part.mesh.smooth_normals_by_position(),
            MeshNormals::Faceted => part.mesh = part.mesh.flat_shaded(),
        }
    }
    orient::warn(path, &corrections, &mut file.warnings);
    warn_zero_area(path, &mut file);
    Ok(file)
}

/// OBJ vertex colours (`v x y z r g b`) are 0 to 1; some exporters write 0 to 255. Where a
/// file's colours reach above 1 and none above 255, every colour of the file is divided by
/// 255, with a warning giving the count of vertices (a file with a few colours just above
/// 1 and the rest below is read so too: its maximum, not each value, decides).
fn colors_from_255(path: &Path, file: &mut MeshFile) {
    let all = || {
        file.parts
            .iter()
            .flat_map(|p| p.mesh.colors.iter().flatten())
    };
    let max = all().fold(0.0f32, |m, c| m.max(c.max_element()));
    if !(max > 1.0 && max <= 255.0) {
        return;
    }
    let mut count = 0;
    for colors in file.parts.iter_mut().filter_map(|p| p.mesh.colors.as_mut()) {
        for c in colors.iter_mut() {
            *c /= 255.0;
        }
        count += colors.len();
    }
    file.warnings.0.push(crate::scene::warnings::LoadWarning {
        file: path.to_path_buf(),
        kind: crate::scene::warnings::WarningKind::VertexColors255,
        count,
        first_line: None,
        detail: format!("the largest is {max}"),
    });
}

/// Warns, with their count, when every triangle of `file` has zero area (its cross
/// product, in f64, is zero): such a mesh draws nothing, which would otherwise look like a
/// renderer's fault. A mesh with only some such triangles (common, and harmless) is quiet.
fn warn_zero_area(path: &Path, file: &mut MeshFile) {
    let mut total = 0usize;
    let mut zero = 0usize;
    for part in &file.parts {
        let m = &part.mesh;
        for [a, b, c] in m.triangles() {
            let [p0, p1, p2] = [a, b, c].map(|i| m.positions[i].as_dvec3());
            total += 1;
            if (p1 - p0).cross(p2 - p0) == glam::DVec3::ZERO {
                zero += 1;
            }
        }
    }
    if total > 0 && zero == total {
        file.warnings.0.push(crate::scene::warnings::LoadWarning {
            file: path.to_path_buf(),
            kind: crate::scene::warnings::WarningKind::ZeroAreaTriangles,
            count: zero,
            first_line: None,
            detail: format!("all {zero} of the mesh's triangles"),
        });
    }
}
