//! The shader sets. Each set is one module that owns everything about it: what it refuses
//! (naming the key), its typed variant key and the `#define`s that key gives, how a variant
//! is chosen for an object, its uniform table and upload, and (`<set>/cpu.rs`) the f64 twin
//! of its GLSL with the constructor of its CPU program for the reference backend:
//!
//! - [`tutorial`]: the tutorial's shaders as the text means them (one light);
//! - [`corrected`]: per-fragment L and V, several lights, specialised variants;
//! - [`fixed_function`]: OpenGL's fixed-function lighting in GLSL 3.30.
//!
//! This module is the dispatch: [`Variant`] holds one typed key per set, [`check`](fn@check) is the
//! one validation entry point every backend calls, and [`defines`] turns typed defines into
//! `#define` lines, after `#version 330 core`, in one place.

use std::sync::Arc;

use crate::error::{Error, Refusal, Result};
use crate::gl::{Program, ShaderSource, Stage};
use crate::scene::frame::{FrameUniforms, mat3_f32, mat4_f32, normal_matrix};
use crate::scene::lighting::{FlatMethod, ReflectionModel, ShaderSet, ShadingModel};
use crate::scene::load::{LoadedObject, LoadedScene};
use crate::scene::skip::Skips;
use crate::scene::{MAX_LIGHTS, RenderOptions};

pub(crate) use check::{check, check_lights_and_state, check_no_cutout, check_scene};
use check::{check_falloff_and_emission, check_light_model};
use defines::Define;

/// Declares a set's uniform table: an enum of its uniforms with their GLSL names, in slot
/// order, implementing [`crate::gl::Uniform`].
macro_rules! uniform_table {
    ($(#[$doc:meta])* $name:ident { $($(#[$vdoc:meta])* $var:ident => $glsl:literal,)* }) => {
        $(#[$doc])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
        pub(crate) enum $name {
            $($(#[$vdoc])* $var,)*
        }

        impl $name {
            /// Every uniform of the table, in slot order.
            pub(crate) const ALL: &'static [$name] = &[$($name::$var,)*];
        }

        impl crate::gl::Uniform for $name {
            fn name(self) -> &'static str {
                match self {
                    $($name::$var => $glsl,)*
                }
            }

            fn slot(self) -> usize {
                self as usize
            }
        }
    };
}

mod check;
pub(crate) mod corrected;
pub(crate) mod cpu;
pub(crate) mod defines;
pub(crate) mod fixed_function;
pub(crate) mod preprocess;
pub(crate) mod tutorial;

/// Where lighting is evaluated, with the flat method where shading is flat (the tutorial
/// and corrected sets' keys).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub(crate) enum Shading {
    /// Flat shading, its face normal by `FlatMethod`.
    Flat(FlatMethod),
    /// Per-vertex lighting.
    Gouraud,
    /// Per-fragment lighting.
    Phong,
}

impl Shading {
    /// From the scene's options.
    pub(crate) fn new(shading: ShadingModel, flat_method: FlatMethod) -> Self {
        match shading {
            ShadingModel::Flat => Shading::Flat(flat_method),
            ShadingModel::Gouraud => Shading::Gouraud,
            ShadingModel::Phong => Shading::Phong,
        }
    }

    /// From the scene's options, for `mesh`: a point cloud's flat shading is by the
    /// duplicate method's variant (a point has one normal, and the geometry shader takes
    /// triangles), drawn with the point's own vertex.
    pub(crate) fn for_mesh(options: &RenderOptions, mesh: &crate::scene::mesh::Mesh) -> Self {
        match Shading::new(options.shading, options.flat_method) {
            Shading::Flat(FlatMethod::Geometry) if mesh.is_points() => {
                Shading::Flat(FlatMethod::Duplicate)
            }
            s => s,
        }
    }

    /// The shading model.
    pub(crate) fn model(self) -> ShadingModel {
        match self {
            Shading::Flat(_) => ShadingModel::Flat,
            Shading::Gouraud => ShadingModel::Gouraud,
            Shading::Phong => ShadingModel::Phong,
        }
    }

    /// The three shading models, flat by both methods.
    pub(crate) const ALL: [Shading; 4] = [
        Shading::Flat(FlatMethod::Duplicate),
        Shading::Flat(FlatMethod::Geometry),
        Shading::Gouraud,
        Shading::Phong,
    ];

    /// The part of a variant's name: `flat-geometry`, `gouraud`, ... after the reflection.
    fn name(self, set: ShaderSet, reflection: ReflectionModel) -> String {
        let mut n = format!("{set}-{}-{reflection}", self.model());
        if let Shading::Flat(method) = self {
            n += &format!("-{method}");
        }
        n
    }

    /// SHADING_*, REFLECTION_* and FLAT_GEOMETRY, the defines the tutorial and corrected
    /// sets share, in their order.
    fn defines(self, reflection: ReflectionModel) -> Vec<Define> {
        vec![
            shading_define(self.model()),
            Define::Bool("REFLECTION_PHONG", reflection == ReflectionModel::Phong),
            Define::Bool(
                "REFLECTION_BLINN_PHONG",
                reflection == ReflectionModel::BlinnPhong,
            ),
            Define::Bool("FLAT_GEOMETRY", self == Shading::Flat(FlatMethod::Geometry)),
        ]
    }
}

/// SHADING_FLAT, SHADING_GOURAUD or SHADING_PHONG.
fn shading_define(shading: ShadingModel) -> Define {
    Define::Bool(
        match shading {
            ShadingModel::Flat => "SHADING_FLAT",
            ShadingModel::Gouraud => "SHADING_GOURAUD",
            ShadingModel::Phong => "SHADING_PHONG",
        },
        true,
    )
}

/// A number of lights a program is built for: 1 to [`MAX_LIGHTS`], no other value is
/// representable.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub(crate) struct LightCount(u8);

impl LightCount {
    /// One light.
    pub(crate) const ONE: LightCount = LightCount(1);
    /// [`MAX_LIGHTS`] lights.
    pub(crate) const MAX: LightCount = LightCount(MAX_LIGHTS as u8);

    /// `n` lights; refused (key `light`) outside 1 to [`MAX_LIGHTS`].
    pub(crate) fn new(n: usize) -> Result<Self> {
        if (1..=MAX_LIGHTS).contains(&n) {
            Ok(LightCount(n as u8))
        } else {
            Err(Error::refused(
                "light",
                Refusal::LightCount {
                    lights: n,
                    max: MAX_LIGHTS,
                },
            ))
        }
    }

    /// The count.
    pub(crate) fn get(self) -> usize {
        usize::from(self.0)
    }
}

/// Everything that selects a distinct program: the shader set and its typed key. Programs
/// are built once per variant.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub(crate) enum Variant {
    /// The tutorial set.
    Tutorial(tutorial::Key),
    /// The corrected set.
    Corrected(corrected::Key),
    /// The fixed-function set.
    FixedFunction(fixed_function::Key),
}

/// The GLSL files of one set.
struct Family {
    dir: &'static str,
    lighting: &'static str,
    vert: &'static str,
    geom: &'static str,
    frag: &'static str,
}

impl Variant {
    /// The variant that draws `object` of `scene` under `options` with the specialisations
    /// `skips` allows (each set's `Key::for_object`); `closed` is whether the object's
    /// surface is closed ([`crate::scene::skip::closed_objects`]: the corrected set lights
    /// an open one two-sided). Fails for a light count no program of the set is built for
    /// ([`check`](fn@check) refuses those first).
    pub(crate) fn for_object(
        options: &RenderOptions,
        scene: &LoadedScene,
        object: &LoadedObject,
        skips: &Skips,
        closed: bool,
    ) -> Result<Variant> {
        let lights = &scene.scene.lights;
        Ok(match options.shaders {
            ShaderSet::Tutorial => {
                Variant::Tutorial(tutorial::Key::for_object(options, lights, object))
            }
            ShaderSet::Corrected => Variant::Corrected(corrected::Key::for_object(
                options, lights, object, skips, closed,
            )?),
            ShaderSet::FixedFunction => Variant::FixedFunction(fixed_function::Key::for_object(
                options,
                lights,
                &scene.scene.lighting,
                object,
            )?),
        })
    }

    /// The shader set.
    #[cfg(test)]
    pub(crate) fn set(&self) -> ShaderSet {
        match self {
            Variant::Tutorial(_) => ShaderSet::Tutorial,
            Variant::Corrected(_) => ShaderSet::Corrected,
            Variant::FixedFunction(_) => ShaderSet::FixedFunction,
        }
    }

    /// Where lighting is evaluated.
    #[cfg(test)]
    pub(crate) fn shading(&self) -> ShadingModel {
        match self {
            Variant::Tutorial(k) => k.shading.model(),
            Variant::Corrected(k) => k.shading.model(),
            Variant::FixedFunction(k) => k.shading,
        }
    }

    /// Whether the program samples `u_diffuseTexture` (the tutorial set always does).
    pub(crate) fn samples_texture(&self) -> bool {
        match self {
            Variant::Tutorial(_) => true,
            Variant::Corrected(k) => k.textured,
            Variant::FixedFunction(k) => k.textured,
        }
    }

    /// The corrected and fixed-function sets' USE_TEXTURE (false for the tutorial set,
    /// which samples without it).
    #[cfg(test)]
    pub(crate) fn textured(&self) -> bool {
        !matches!(self, Variant::Tutorial(_)) && self.samples_texture()
    }

    /// Whether the program has a specular term (false only for NO_SPECULAR: the corrected
    /// set's specialisation, the tutorial set's steps).
    #[cfg(test)]
    pub(crate) fn specular(&self) -> bool {
        match self {
            Variant::Corrected(k) => k.specular,
            Variant::Tutorial(k) => k.terms.specular(),
            Variant::FixedFunction(_) => true,
        }
    }

    /// Whether the program has a diffuse term (false only for the tutorial set's
    /// NO_DIFFUSE).
    #[cfg(test)]
    pub(crate) fn diffuse(&self) -> bool {
        match self {
            Variant::Tutorial(k) => k.terms.diffuse(),
            Variant::Corrected(_) | Variant::FixedFunction(_) => true,
        }
    }

    /// Whether the program reads the vertex colours (USE_VERTEX_COLOR).
    #[cfg(test)]
    pub(crate) fn colored(&self) -> bool {
        match self {
            Variant::Tutorial(k) => k.colored,
            Variant::Corrected(k) => k.colored,
            Variant::FixedFunction(k) => k.colored,
        }
    }

    /// Whether the program draws unlit points (UNLIT: the corrected set's point clouds
    /// without normals).
    #[cfg(test)]
    pub(crate) fn unlit(&self) -> bool {
        matches!(self, Variant::Corrected(k) if k.unlit)
    }

    /// Whether the program has the corrected set's spot cones and attenuation
    /// (LIGHT_FALLOFF).
    #[cfg(test)]
    pub(crate) fn falloff(&self) -> bool {
        matches!(self, Variant::Corrected(k) if k.falloff)
    }

    /// Whether the program lights both sides (TWO_SIDED: the corrected set's open and
    /// cut-out objects, the fixed-function set's two-sided light model or cut-outs).
    #[cfg(test)]
    pub(crate) fn two_sided(&self) -> bool {
        match self {
            Variant::Tutorial(_) => false,
            Variant::Corrected(k) => k.two_sided,
            Variant::FixedFunction(k) => k.two_sided,
        }
    }

    /// Whether the program has the cut-out test (ALPHA_TEST; never the tutorial set).
    #[cfg(test)]
    pub(crate) fn cutout(&self) -> bool {
        match self {
            Variant::Tutorial(_) => false,
            Variant::Corrected(k) => k.cutout,
            Variant::FixedFunction(k) => k.cutout,
        }
    }

    /// Whether a geometry shader stage is part of the program (never for the
    /// fixed-function set).
    pub(crate) fn uses_geometry_shader(&self) -> bool {
        self.flat_method() == Some(FlatMethod::Geometry)
    }

    /// Whether the mesh must be uploaded with duplicated vertices carrying face normals
    /// (never for the fixed-function set, whose flat shading lights the vertex normals).
    pub(crate) fn needs_face_normals(&self) -> bool {
        self.flat_method() == Some(FlatMethod::Duplicate)
    }

    /// Which specular term (the fixed-function set's is Blinn-Phong's).
    #[cfg(test)]
    pub(crate) fn reflection(&self) -> ReflectionModel {
        match self {
            Variant::Tutorial(k) => k.reflection,
            Variant::Corrected(k) => k.reflection,
            Variant::FixedFunction(_) => ReflectionModel::BlinnPhong,
        }
    }

    /// How flat shading gets its face normal: `None` unless the shading is flat, and for the
    /// fixed-function set (the provoking vertex's colour).
    pub(crate) fn flat_method(&self) -> Option<FlatMethod> {
        let shading = match self {
            Variant::Tutorial(k) => k.shading,
            Variant::Corrected(k) => k.shading,
            Variant::FixedFunction(_) => return None,
        };
        match shading {
            Shading::Flat(method) => Some(method),
            Shading::Gouraud | Shading::Phong => None,
        }
    }

    /// The typed defines of this variant, in a fixed order.
    pub(crate) fn defines(&self) -> Vec<Define> {
        match self {
            Variant::Tutorial(k) => k.defines(),
            Variant::Corrected(k) => k.defines(),
            Variant::FixedFunction(k) => k.defines(),
        }
    }

    /// The key's fields, as Rust writes them: which options select this variant.
    pub(crate) fn options(&self) -> String {
        match self {
            Variant::Tutorial(k) => format!("{k:?}"),
            Variant::Corrected(k) => format!("{k:?}"),
            Variant::FixedFunction(k) => format!("{k:?}"),
        }
    }

    /// [`Variant::sources`] with every `#if` resolved ([`preprocess`]).
    pub(crate) fn preprocessed_sources(&self) -> Result<Vec<ShaderSource>> {
        self.sources()
            .into_iter()
            .map(|s| {
                let source = preprocess::preprocess(&s.source).map_err(|e| {
                    Error::Gl(format!("preprocessing {} of {}: {e}", s.file, self.name()))
                })?;
                Ok(ShaderSource { source, ..s })
            })
            .collect()
    }

    /// The complete source of every stage, ready for the driver or `glslangValidator`.
    pub(crate) fn sources(&self) -> Vec<ShaderSource> {
        let family = match self {
            Variant::Tutorial(_) => &tutorial::FAMILY,
            Variant::Corrected(_) => &corrected::FAMILY,
            Variant::FixedFunction(_) => &fixed_function::FAMILY,
        };
        let header = defines::header(&self.defines());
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
    pub(crate) fn name(&self) -> String {
        match self {
            Variant::Tutorial(k) => k.name(),
            Variant::Corrected(k) => k.name(),
            Variant::FixedFunction(k) => k.name(),
        }
    }

    /// Compiles and links the program, and checks that its active uniforms are exactly those
    /// the set declares for this variant (an [`Error::Uniforms`] otherwise).
    pub(crate) fn build(&self, gl: &Arc<glow::Context>) -> Result<Program> {
        self.build_from(gl, &self.sources())
    }

    /// [`Variant::build`] from these sources (the variant's own, or them preprocessed).
    pub(crate) fn build_from(
        &self,
        gl: &Arc<glow::Context>,
        sources: &[ShaderSource],
    ) -> Result<Program> {
        let mut program = Program::new(gl, sources)?;
        match self {
            Variant::Tutorial(k) => program.resolve(&k.uniform_table())?,
            Variant::Corrected(k) => program.resolve(&k.uniform_table())?,
            Variant::FixedFunction(k) => program.resolve(&k.uniform_table())?,
        }
        Ok(program)
    }

    /// Sets the per-frame uniforms (camera, lights, light model, texture unit) of this
    /// variant's program, which must be bound.
    pub(crate) fn set_frame_uniforms(&self, program: &Program, frame: &SceneUniforms) {
        match self {
            Variant::Tutorial(_) => tutorial::set_frame_uniforms(program, &frame.frame),
            Variant::Corrected(k) => corrected::set_frame_uniforms(program, &frame.frame, k),
            Variant::FixedFunction(_) => fixed_function::set_frame_uniforms(program, &frame.fixed),
        }
    }

    /// Sets the per-object uniforms of this variant's program, which must be bound.
    pub(crate) fn set_object_uniforms(&self, program: &Program, object: &ObjectUniforms) {
        match self {
            Variant::Tutorial(_) => tutorial::set_object_uniforms(program, object),
            Variant::Corrected(_) => corrected::set_object_uniforms(program, object),
            Variant::FixedFunction(_) => fixed_function::set_object_uniforms(program, object),
        }
    }

    /// Every variant the renderer can build: the tutorial and corrected sets with three
    /// shading models (flat by both methods), both reflection models and each set's own
    /// options; then the fixed-function set's three shading models with 1 and 8 lights,
    /// untextured and textured, without and with vertex colours, each with OpenGL's
    /// default state and with every feature on.
    pub(crate) fn all() -> Vec<Variant> {
        let mut out = Vec::new();
        for set in [ShaderSet::Tutorial, ShaderSet::Corrected] {
            for shading in Shading::ALL {
                for reflection in [ReflectionModel::Phong, ReflectionModel::BlinnPhong] {
                    match set {
                        ShaderSet::Tutorial => out
                            .extend(tutorial::Key::all(shading, reflection).map(Variant::Tutorial)),
                        _ => out.extend(
                            corrected::Key::all(shading, reflection).map(Variant::Corrected),
                        ),
                    }
                }
            }
        }
        out.extend(fixed_function::Key::all().map(Variant::FixedFunction));
        out
    }
}

/// A frame's uniforms for every set: the f64 [`FrameUniforms`] and the fixed-function
/// set's eye-space lights and light model.
#[derive(Clone, Debug)]
pub(crate) struct SceneUniforms {
    /// Camera and lights.
    pub frame: FrameUniforms,
    /// The lights and light model in the fixed-function set's form (no lights for the
    /// other sets).
    pub fixed: fixed_function::FrameLights,
}

impl SceneUniforms {
    /// The uniforms of `frame` for `set`.
    pub(crate) fn new(frame: FrameUniforms, set: ShaderSet) -> Self {
        let fixed = fixed_function::FrameLights::new(&frame, set == ShaderSet::FixedFunction);
        SceneUniforms { frame, fixed }
    }
}

/// The per-object uniforms, rounded to f32 once at upload.
#[derive(Clone, Debug)]
pub(crate) struct ObjectUniforms {
    /// `u_modelMat`.
    pub model: [f32; 16],
    /// `u_normalMat`.
    pub normal: [f32; 9],
    /// `u_matAmbientReflectance`.
    pub ambient: [f32; 3],
    /// `u_matDiffuseReflectance`.
    pub diffuse: [f32; 3],
    /// `u_matSpecularReflectance`.
    pub specular: [f32; 3],
    /// `u_matShininess`.
    pub shininess: f32,
    /// `u_alphaCutoff` (set where the variant has ALPHA_TEST; 0 for an opaque object).
    pub alpha_cutoff: f32,
    /// `u_matEmission` (corrected and fixed-function sets).
    pub emission: [f32; 3],
    /// The fixed-function set's extras: transforms and the back material.
    pub fixed: Option<fixed_function::ObjectExtras>,
}

impl ObjectUniforms {
    /// The uniforms of `object` at the model matrix `model` (relative to the frame's origin,
    /// [`FrameUniforms::model`]) for `set`.
    pub(crate) fn new(
        frame: &FrameUniforms,
        object: &LoadedObject,
        model: &glam::DMat4,
        set: ShaderSet,
    ) -> Self {
        let m = &object.material;
        ObjectUniforms {
            model: mat4_f32(model),
            normal: mat3_f32(&normal_matrix(model)),
            ambient: m.ambient,
            diffuse: m.diffuse,
            specular: m.specular,
            shininess: m.shininess,
            alpha_cutoff: object.alpha_cutoff.unwrap_or(0.0),
            emission: m.emission,
            fixed: (set == ShaderSet::FixedFunction)
                .then(|| fixed_function::ObjectExtras::new(frame, m, model)),
        }
    }

    /// Moves the object to `model` (a turntable).
    pub(crate) fn set_model(&mut self, frame: &FrameUniforms, model: &glam::DMat4) {
        self.model = mat4_f32(model);
        self.normal = mat3_f32(&normal_matrix(model));
        if let Some(fixed) = &mut self.fixed {
            fixed.matrices = fixed_function::FixedFunctionMatrices::new(frame, model);
        }
    }
}

#[cfg(test)]
mod tests;
