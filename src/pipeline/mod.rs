//! Shader variants: one source file per stage and family under `glsl/`, specialised by
//! `#define` lines that the loader puts after `#version 330 core`.

use crate::gl::{ShaderSource, Stage};
use crate::scene::lighting::{FlatMethod, ReflectionModel, ShaderSet, ShadingModel};

/// The most lights a corrected- or fixed-function-set program takes (the fixed-function
/// pipeline's 8).
pub const MAX_LIGHTS: usize = 8;

/// Everything that selects a distinct program. Programs are built once per variant.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Variant {
    /// Shader family.
    pub set: ShaderSet,
    /// Where lighting is evaluated.
    pub shading: ShadingModel,
    /// Which specular term.
    pub reflection: ReflectionModel,
    /// How flat shading gets its face normal (ignored unless shading is flat).
    pub flat_method: FlatMethod,
    /// Number of lights (corrected and fixed-function sets: 1..=8; tutorial set: always 1).
    pub light_count: usize,
    /// Every light is directional (tutorial set: `LIGHT_DIRECTIONAL`; corrected set:
    /// `LIGHTS_DIRECTIONAL`, no light vector from the position).
    pub directional: bool,
    /// Corrected and fixed-function sets: sample `u_diffuseTexture` (the tutorial set
    /// always samples).
    pub textured: bool,
    /// Corrected set: with specular code; false gives `NO_SPECULAR`, for objects whose
    /// specular term is zero (the tutorial set always has it).
    pub specular: bool,
}

struct Family {
    dir: &'static str,
    lighting: &'static str,
    vert: &'static str,
    geom: &'static str,
    frag: &'static str,
}

const TUTORIAL: Family = Family {
    dir: "glsl/tutorial",
    lighting: include_str!("../../glsl/tutorial/lighting.glsl"),
    vert: include_str!("../../glsl/tutorial/shader.vert"),
    geom: include_str!("../../glsl/tutorial/shader.geom"),
    frag: include_str!("../../glsl/tutorial/shader.frag"),
};

const CORRECTED: Family = Family {
    dir: "glsl/corrected",
    lighting: include_str!("../../glsl/corrected/lighting.glsl"),
    vert: include_str!("../../glsl/corrected/shader.vert"),
    geom: include_str!("../../glsl/corrected/shader.geom"),
    frag: include_str!("../../glsl/corrected/shader.frag"),
};

// The fixed-function set has no geometry stage: its flat shading is the provoking vertex's
// lit colour, a `flat` varying.
const FIXED_FUNCTION: Family = Family {
    dir: "glsl/fixed-function",
    lighting: include_str!("../../glsl/fixed-function/lighting.glsl"),
    vert: include_str!("../../glsl/fixed-function/shader.vert"),
    geom: "",
    frag: include_str!("../../glsl/fixed-function/shader.frag"),
};

impl Variant {
    /// Whether a geometry shader stage is part of the program (never for the
    /// fixed-function set).
    pub fn uses_geometry_shader(&self) -> bool {
        self.set != ShaderSet::FixedFunction
            && self.shading == ShadingModel::Flat
            && self.flat_method == FlatMethod::Geometry
    }

    /// Whether the mesh must be uploaded with duplicated vertices carrying face normals
    /// (never for the fixed-function set, whose flat shading lights the vertex normals).
    pub fn needs_face_normals(&self) -> bool {
        self.set != ShaderSet::FixedFunction
            && self.shading == ShadingModel::Flat
            && self.flat_method == FlatMethod::Duplicate
    }

    /// The `#define` lines of this variant, in a fixed order.
    pub fn defines(&self) -> Vec<String> {
        let mut d = vec![match self.shading {
            ShadingModel::Flat => "SHADING_FLAT".to_owned(),
            ShadingModel::Gouraud => "SHADING_GOURAUD".to_owned(),
            ShadingModel::Phong => "SHADING_PHONG".to_owned(),
        }];
        if self.set != ShaderSet::FixedFunction {
            d.push(match self.reflection {
                ReflectionModel::Phong => "REFLECTION_PHONG".to_owned(),
                ReflectionModel::BlinnPhong => "REFLECTION_BLINN_PHONG".to_owned(),
            });
        }
        if self.uses_geometry_shader() {
            d.push("FLAT_GEOMETRY".to_owned());
        }
        match self.set {
            ShaderSet::Tutorial => {
                if self.directional {
                    d.push("LIGHT_DIRECTIONAL".to_owned());
                }
            }
            ShaderSet::FixedFunction => {
                d.push(format!(
                    "LIGHT_COUNT {}",
                    self.light_count.clamp(1, MAX_LIGHTS)
                ));
                if self.textured {
                    d.push("USE_TEXTURE".to_owned());
                }
            }
            ShaderSet::Corrected => {
                d.push(format!(
                    "LIGHT_COUNT {}",
                    self.light_count.clamp(1, MAX_LIGHTS)
                ));
                if self.textured {
                    d.push("USE_TEXTURE".to_owned());
                }
                if self.directional {
                    d.push("LIGHTS_DIRECTIONAL".to_owned());
                }
                if !self.specular {
                    d.push("NO_SPECULAR".to_owned());
                }
            }
        }
        d
    }

    /// The complete source of every stage, ready for the driver or `glslangValidator`.
    pub fn sources(&self) -> Vec<ShaderSource> {
        let family = match self.set {
            ShaderSet::Tutorial => &TUTORIAL,
            ShaderSet::Corrected => &CORRECTED,
            ShaderSet::FixedFunction => &FIXED_FUNCTION,
        };
        let header: String = std::iter::once("#version 330 core\n".to_owned())
            .chain(self.defines().into_iter().map(|d| format!("#define {d}\n")))
            .collect();
        let mut stages = vec![(Stage::Vertex, "shader.vert", family.vert)];
        if self.uses_geometry_shader() {
            stages.push((Stage::Geometry, "shader.geom", family.geom));
        }
        stages.push((Stage::Fragment, "shader.frag", family.frag));
        stages
            .into_iter()
            .map(|(stage, file, body)| {
                // The fragment stage lights only under Phong shading, but the lighting file
                // holds the uniforms every stage shares, so every stage gets it.
                let source = format!("{header}#line 1 1\n{}\n#line 1 2\n{body}", family.lighting);
                ShaderSource {
                    stage,
                    file: format!("{0}/lighting.glsl (1) + {0}/{file} (2)", family.dir),
                    source,
                }
            })
            .collect()
    }

    /// A short name for files and messages, e.g. `corrected-phong-blinn-phong-l1-tex` or
    /// `fixed-function-gouraud-l8`.
    pub fn name(&self) -> String {
        if self.set == ShaderSet::FixedFunction {
            let mut n = format!("{}-{}-l{}", self.set, self.shading, self.light_count);
            if self.textured {
                n += "-tex";
            }
            return n;
        }
        let mut n = format!("{}-{}-{}", self.set, self.shading, self.reflection);
        if self.shading == ShadingModel::Flat {
            n += &format!("-{}", self.flat_method);
        }
        match self.set {
            ShaderSet::Tutorial if self.directional => n += "-directional",
            ShaderSet::Tutorial | ShaderSet::FixedFunction => {}
            ShaderSet::Corrected => {
                n += &format!("-l{}", self.light_count);
                if self.textured {
                    n += "-tex";
                }
                if self.directional {
                    n += "-dir";
                }
                if !self.specular {
                    n += "-nospec";
                }
            }
        }
        n
    }

    /// The fixed-function set's variant for `shading`, `light_count` lights and a texture
    /// or none. Its other fields are fixed: Blinn-Phong (the pipeline's only specular
    /// term), `flat_method` unused (flat shading is the provoking vertex's colour).
    pub fn fixed_function(shading: ShadingModel, light_count: usize, textured: bool) -> Variant {
        Variant {
            set: ShaderSet::FixedFunction,
            shading,
            reflection: ReflectionModel::BlinnPhong,
            flat_method: FlatMethod::Duplicate,
            light_count,
            directional: false,
            textured,
            specular: true,
        }
    }

    /// Every variant the renderer can build: the tutorial and corrected sets with three
    /// shading models (flat by both methods), both reflection models and each set's own
    /// options; then the fixed-function set's three shading models with 1 and 8 lights,
    /// untextured and textured.
    pub fn all() -> Vec<Variant> {
        let mut out = Vec::new();
        for set in [ShaderSet::Tutorial, ShaderSet::Corrected] {
            for shading in [
                ShadingModel::Flat,
                ShadingModel::Gouraud,
                ShadingModel::Phong,
            ] {
                let methods: &[FlatMethod] = if shading == ShadingModel::Flat {
                    &[FlatMethod::Duplicate, FlatMethod::Geometry]
                } else {
                    &[FlatMethod::Duplicate]
                };
                for &flat_method in methods {
                    for reflection in [ReflectionModel::Phong, ReflectionModel::BlinnPhong] {
                        let base = Variant {
                            set,
                            shading,
                            reflection,
                            flat_method,
                            light_count: 1,
                            directional: false,
                            textured: false,
                            specular: true,
                        };
                        match set {
                            ShaderSet::Tutorial => {
                                out.push(base);
                                out.push(Variant {
                                    directional: true,
                                    ..base
                                });
                            }
                            ShaderSet::Corrected | ShaderSet::FixedFunction => {
                                for light_count in [1, MAX_LIGHTS] {
                                    for textured in [false, true] {
                                        for directional in [false, true] {
                                            for specular in [true, false] {
                                                out.push(Variant {
                                                    light_count,
                                                    textured,
                                                    directional,
                                                    specular,
                                                    ..base
                                                });
                                            }
                                        }
                                    }
                                }
                            }
                        }
                    }
                }
            }
        }
        for shading in [
            ShadingModel::Flat,
            ShadingModel::Gouraud,
            ShadingModel::Phong,
        ] {
            for light_count in [1, MAX_LIGHTS] {
                for textured in [false, true] {
                    out.push(Variant::fixed_function(shading, light_count, textured));
                }
            }
        }
        out
    }
}
