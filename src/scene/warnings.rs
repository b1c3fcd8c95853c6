//! What a mesh loader skipped or guessed: [`Warnings`], a plain list of [`LoadWarning`]s,
//! one per file and [`WarningKind`], each with how often it happened and where first.
//!
//! The loaders return them beside the meshes; the CLI prints them (one line each, to
//! stderr) and `[import] strict = true` (`--strict`) turns the first into an error.

use std::fmt;
use std::path::{Path, PathBuf};

/// The kinds of thing a loader accepts with a warning, each with its sensible default.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum WarningKind {
    /// Text that is not UTF-8, read as Windows-1252 (Latin-1 with the 0x80..0x9F signs).
    Latin1Text,
    /// UTF-16 text with a byte order mark, decoded.
    Utf16Text,
    /// A `mtllib` file that is missing or unreadable: its materials are the default.
    MissingMaterialLibrary,
    /// A `mtllib` after the first face: its materials apply to the whole file.
    LateMaterialLibrary,
    /// A `usemtl` naming a material no library defines: the default material.
    UnknownMaterial,
    /// A `newmtl` without a name: its statements are ignored.
    UnnamedMaterial,
    /// MTL statements this renderer does not use (`Ni`, `illum`, `map_Bump`...).
    IgnoredStatement,
    /// Texture options (`-s`, `-o`, `-bm`...) before a texture's file name: ignored.
    TextureOptions,
    /// A texture path that was not found as written but was found after guessing
    /// (Windows separators, the file name beside the MTL, another letter case).
    TexturePathGuessed,
    /// A texture that cannot be found: the material is drawn untextured.
    MissingTexture,
    /// Lines (`l`) and points (`p`): not drawn.
    LinesAndPoints,
    /// Free-form geometry (`curv`, `surf`, `cstype`, `vp`...): curves and surfaces are not
    /// tessellated, so not drawn.
    FreeFormGeometry,
    /// A face with an index out of range, a repeated index or fewer than 3 vertices:
    /// skipped.
    InvalidFace,
    /// A face reference with empty fields after the vertex (`1/`, `1//`): the vertex alone.
    EmptyReferenceFields,
    /// A part in which some corners have normals or texcoords and others do not: smooth
    /// normals for the whole part, texcoord (0, 0) where one is missing.
    PartialAttributes,
    /// Vertex colours on some vertices only: white where one is missing.
    PartialColors,
    /// A non-convex polygon too large for ear clipping: triangulated as a fan.
    LargePolygonFan,
    /// An STL facet normal that is zero or not finite: the triangle's own normal is used.
    FacetNormalComputed,
    /// PLY elements and properties this loader does not read: ignored.
    IgnoredProperty,
    /// STL facet normals more than 60 degrees from their triangle's winding (against it,
    /// or at right angles to it): the winding's normal is used; kept with
    /// `[import] normals = "file"`.
    FacetNormalDisagrees,
    /// A PLY magic line in another letter case (`PLY`): read as `ply`.
    PlyMagicCase,
    /// A polygon that uses a vertex more than once: the repeated corners are dropped and
    /// the rest triangulated.
    RepeatedCorner,
    /// A number that writes its exponent's sign before the `e` (`3.1+e2`): read as
    /// `3.1e+2`, as assimp does.
    SignBeforeExponent,
    /// PLY triangle strips (`element tristrips`, `-1` restarting a strip): read as
    /// triangles, every other one's winding flipped to keep the strip's orientation.
    TriangleStrips,
    /// A mesh whose triangles all have zero area: it draws nothing.
    ZeroAreaTriangles,
    /// MTL `d` (dissolve) below 1 or `Tr` above 0: a constant opacity is not drawn (no
    /// blending; many exporters write `d 0` or `Tr 1` on opaque materials), the material
    /// is opaque where its texture's alpha keeps it.
    ConstantDissolveIgnored,
    /// An MTL `map_d` whose size differs from `map_Kd`'s: resampled (bilinear, repeat) to
    /// `map_Kd`'s size to become its alpha channel.
    AlphaMapResampled,
    /// Vertex normals that point into their closed mesh (against the winding made outward
    /// by the enclosed volume's sign): flipped; kept with `[import] normals = "file"`.
    VertexNormalsInward,
    /// A closed mesh wound inside out (its enclosed volume negative): every triangle's
    /// winding reversed, so that back-face culling keeps the outside; kept with
    /// `[import] normals = "file"`.
    InsideOutWinding,
    /// ASCII STL keywords not in lower case (`ENDLOOP`, `FACET NORMAL`): STL keywords are
    /// read in any letter case.
    StlKeywordCase,
    /// An ASCII STL `facet normal` without its three numbers: the winding's normal is used.
    StlFacetNormalMissing,
    /// An ASCII STL facet whose loop has more than 3 vertices: triangulated as a fan.
    StlPolygonFacet,
    /// A PLY header line that starts with no keyword (an exporter's name without
    /// `comment`): read as a comment.
    PlyHeaderLineWithoutKeyword,
    /// ASCII PLY rows that stop before their element's trailing list properties (a
    /// `vertex_indices` list declared on the vertices): the lists read as absent.
    PlyRowsWithoutLists,
    /// A binary PLY whose data ends before the counts its header declares: the complete
    /// elements are read (faces only where every index is present).
    PlyTruncated,
    /// A glTF material of `alphaMode` `BLEND`: drawn opaque (no blending here).
    BlendDrawnOpaque,
    /// glTF material textures this renderer does not draw (normal, occlusion,
    /// metallic-roughness, emissive): ignored, the material's factors drawn.
    IgnoredMaterialTextures,
    /// OBJ vertex colours written from 0 to 255 (some above 1, none above 255): read as
    /// 0-255, divided by 255.
    VertexColors255,
    /// Vertex normals that light triangles of a closed mesh from inside (each of a
    /// triangle's three normals against its outward winding) over more than 1% of its
    /// area: recomputed from the winding; kept with `[import] normals = "file"`.
    VertexNormalsAgainstFaces,
    /// A glTF light's `range` (`--lights file`): not drawn, the light falls off with the
    /// inverse square of the distance past it too.
    LightRangeIgnored,
    /// More lights in the files than the scene takes (`--lights file`): the first
    /// [`crate::scene::MAX_LIGHTS`] are drawn.
    LightsPastLimit,
}

impl WarningKind {
    /// What happened and what was done instead, as one clause.
    fn describe(self) -> &'static str {
        match self {
            WarningKind::Latin1Text => "text is not UTF-8; read as Windows-1252 (Latin-1)",
            WarningKind::Utf16Text => "text is UTF-16 with a byte order mark; decoded",
            WarningKind::MissingMaterialLibrary => {
                "material library missing or unreadable; its materials are the default"
            }
            WarningKind::LateMaterialLibrary => {
                "mtllib after the first face; its materials apply to the whole file"
            }
            WarningKind::UnknownMaterial => {
                "usemtl names a material no library defines; the default material is used"
            }
            WarningKind::UnnamedMaterial => "newmtl without a name; its statements are ignored",
            WarningKind::IgnoredStatement => "statements this renderer does not use, ignored",
            WarningKind::TextureOptions => "texture options ignored",
            WarningKind::TexturePathGuessed => "texture not found as written; found as",
            WarningKind::MissingTexture => "texture not found; the material is drawn untextured",
            WarningKind::LinesAndPoints => "lines and points are not drawn; skipped",
            WarningKind::FreeFormGeometry => "free-form curves and surfaces are not drawn; skipped",
            WarningKind::InvalidFace => "invalid faces skipped",
            WarningKind::EmptyReferenceFields => {
                "face references with empty fields (`1/`) read as the vertex alone"
            }
            WarningKind::PartialAttributes => {
                "some corners lack normals or texcoords; smooth normals / texcoord (0, 0) used"
            }
            WarningKind::PartialColors => "some vertices lack a colour; white used",
            WarningKind::FacetNormalComputed => {
                "facet normal zero or not finite; the triangle's own normal is used"
            }
            WarningKind::IgnoredProperty => "PLY elements or properties not read, ignored",
            WarningKind::LargePolygonFan => {
                "non-convex polygon too large for ear clipping; triangulated as a fan"
            }
            WarningKind::FacetNormalDisagrees => {
                "STL facet normals disagree with their triangles' winding (more than 60 \
                 degrees off: against it or at right angles); recomputed from the winding \
                 (kept as given with [import] normals = \"file\")"
            }
            WarningKind::PlyMagicCase => "PLY magic line not in lower case; read as `ply`",
            WarningKind::RepeatedCorner => {
                "polygons using a vertex twice; the repeated corners dropped"
            }
            WarningKind::SignBeforeExponent => {
                "numbers with the exponent's sign before the e (3.1+e2) read as 3.1e+2"
            }
            WarningKind::TriangleStrips => "triangle strips read as triangles",
            WarningKind::ZeroAreaTriangles => "triangles of zero area (nothing to draw)",
            WarningKind::ConstantDissolveIgnored => {
                "constant dissolve (`d` below 1, `Tr` above 0) ignored; the material is opaque \
                 where its texture's alpha does not cut it out"
            }
            WarningKind::AlphaMapResampled => {
                "map_d's size differs from map_Kd's; resampled to map_Kd's as its alpha"
            }
            WarningKind::VertexNormalsInward => {
                "vertex normals point into the closed mesh; flipped (kept as given with \
                 [import] normals = \"file\")"
            }
            WarningKind::InsideOutWinding => {
                "closed mesh wound inside out; every triangle's winding reversed (kept as \
                 given with [import] normals = \"file\")"
            }
            WarningKind::StlKeywordCase => "STL keywords not in lower case; read in any case",
            WarningKind::StlFacetNormalMissing => {
                "facet normal without numbers; the winding's normal is used"
            }
            WarningKind::StlPolygonFacet => "facets of more than 3 vertices; triangulated as a fan",
            WarningKind::PlyHeaderLineWithoutKeyword => {
                "PLY header lines without a keyword; read as comments"
            }
            WarningKind::PlyRowsWithoutLists => {
                "PLY rows without their trailing list properties; the lists read as absent"
            }
            WarningKind::PlyTruncated => {
                "PLY data ends before the counts its header declares; the complete elements read"
            }
            WarningKind::BlendDrawnOpaque => {
                "glTF alphaMode BLEND drawn opaque (no blending here; MASK is a cut-out)"
            }
            WarningKind::IgnoredMaterialTextures => {
                "glTF material textures not drawn (normal, occlusion, metallic-roughness, \
                 emissive); their factors are"
            }
            WarningKind::VertexColors255 => {
                "vertex colours above 1 (written 0-255); read as 0-255, divided by 255"
            }
            WarningKind::VertexNormalsAgainstFaces => {
                "vertex normals light triangles of the closed mesh from inside; recomputed \
                 from the winding (kept as given with [import] normals = \"file\")"
            }
            WarningKind::LightRangeIgnored => {
                "glTF light range not drawn; the light falls off as 1/d^2 past it too"
            }
            WarningKind::LightsPastLimit => "more lights than the scene takes; the first drawn",
        }
    }
}

/// One kind of thing skipped or guessed in one file.
#[derive(Clone, Debug, PartialEq)]
pub struct LoadWarning {
    /// The file it happened in (an OBJ, its MTL, a PLY...).
    pub file: PathBuf,
    /// What happened.
    pub kind: WarningKind,
    /// How many times (lines, faces, statements).
    pub count: usize,
    /// The line of the first time, where the format has lines.
    pub first_line: Option<usize>,
    /// The first time's particulars (a name, an index, a path).
    pub detail: String,
}

impl fmt::Display for LoadWarning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.file.display(), self.kind.describe())?;
        let times = if self.count == 1 { "time" } else { "times" };
        write!(f, " ({} {times}", self.count)?;
        if let Some(line) = self.first_line {
            write!(f, ", first at line {line}")?;
        }
        if !self.detail.is_empty() {
            write!(f, ": {}", self.detail)?;
        }
        write!(f, ")")
    }
}

/// Everything a load skipped or guessed, in the order first seen; one entry per file and
/// kind. `Display` writes one line per entry.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Warnings(pub Vec<LoadWarning>);

impl Warnings {
    /// Counts one more `kind` in `file`; `detail` is kept only the first time.
    pub(crate) fn add(
        &mut self,
        file: &Path,
        kind: WarningKind,
        line: Option<usize>,
        detail: impl FnOnce() -> String,
    ) {
        match self.0.iter_mut().find(|w| w.kind == kind && w.file == file) {
            Some(w) => w.count += 1,
            None => self.0.push(LoadWarning {
                file: file.to_path_buf(),
                kind,
                count: 1,
                first_line: line,
                detail: detail(),
            }),
        }
    }

    /// Appends `other`'s entries, merging those of the same file and kind.
    pub(crate) fn extend(&mut self, other: Warnings) {
        for w in other.0 {
            match self
                .0
                .iter_mut()
                .find(|x| x.kind == w.kind && x.file == w.file)
            {
                Some(x) => x.count += w.count,
                None => self.0.push(w),
            }
        }
    }

    /// Whether nothing was skipped or guessed.
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }

    /// Whether a warning of `kind` was given.
    pub fn has(&self, kind: WarningKind) -> bool {
        self.0.iter().any(|w| w.kind == kind)
    }
}

impl fmt::Display for Warnings {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for w in &self.0 {
            writeln!(f, "warning: {w}")?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_line_per_kind_with_count_and_first_line() {
        let mut w = Warnings::default();
        let f = Path::new("m.obj");
        w.add(f, WarningKind::UnknownMaterial, Some(4), || {
            "\"red\"".into()
        });
        w.add(f, WarningKind::UnknownMaterial, Some(9), || {
            "\"blue\"".into()
        });
        w.add(f, WarningKind::LinesAndPoints, Some(7), String::new);
        assert_eq!(
            w.to_string(),
            "warning: m.obj: usemtl names a material no library defines; the default \
             material is used (2 times, first at line 4: \"red\")\n\
             warning: m.obj: lines and points are not drawn; skipped (1 time, first at line 7)\n"
        );
    }
}
