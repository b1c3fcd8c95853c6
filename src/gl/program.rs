//! Shader programs: compile, link, check the active uniforms against the table the shader
//! set declares, and set uniforms through that table's slots (locations resolved once).

use std::collections::HashMap;
use std::fmt;
use std::sync::Arc;

use glow::HasContext;

/// A programmable stage.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub(crate) enum Stage {
    /// Vertex shader.
    Vertex,
    /// Geometry shader.
    Geometry,
    /// Fragment shader.
    Fragment,
}

impl Stage {
    fn gl_enum(self) -> u32 {
        match self {
            Stage::Vertex => glow::VERTEX_SHADER,
            Stage::Geometry => glow::GEOMETRY_SHADER,
            Stage::Fragment => glow::FRAGMENT_SHADER,
        }
    }

    /// The stage's name in messages and the file extension `glslangValidator` expects.
    pub(crate) fn extension(self) -> &'static str {
        match self {
            Stage::Vertex => "vert",
            Stage::Geometry => "geom",
            Stage::Fragment => "frag",
        }
    }
}

impl fmt::Display for Stage {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Stage::Vertex => "vertex",
            Stage::Geometry => "geometry",
            Stage::Fragment => "fragment",
        })
    }
}

/// One stage's complete source, as handed to the driver.
#[derive(Clone, Debug)]
pub(crate) struct ShaderSource {
    /// The stage.
    pub stage: Stage,
    /// The file(s) the source was assembled from, for messages.
    pub file: String,
    /// The full source, `#version` line first.
    pub source: String,
}

/// A compile or link failure, with everything needed to find the line.
#[derive(Debug)]
pub struct ShaderError {
    /// The failing stage; `None` for a link failure.
    pub(crate) stage: Option<Stage>,
    /// The source file(s).
    pub file: String,
    /// The source with line numbers.
    pub numbered_source: String,
    /// The driver's info log.
    pub log: String,
}

impl fmt::Display for ShaderError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.stage {
            Some(stage) => write!(f, "{} ({stage} shader) failed to compile:", self.file)?,
            None => write!(f, "{} failed to link:", self.file)?,
        }
        write!(
            f,
            " {}\n{}\n{}",
            self.log.trim(),
            self.numbered_source,
            self.log.trim()
        )
    }
}

impl std::error::Error for ShaderError {}

fn numbered(source: &str) -> String {
    source
        .lines()
        .enumerate()
        .map(|(i, l)| format!("{:4} | {l}\n", i + 1))
        .collect()
}

/// One entry of a shader set's uniform table: its GLSL name and its slot, the index of its
/// location in the program (resolved once, at link time).
pub(crate) trait Uniform: Copy {
    /// The uniform's name in the GLSL (arrays by their bare name).
    fn name(self) -> &'static str;
    /// The uniform's index in its table.
    fn slot(self) -> usize;
}

/// The active uniforms of a linked program differ from what its shader set declares.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct UniformMismatch {
    /// The program's source file(s).
    pub file: String,
    /// Uniforms the set declares as used that the program does not have (the compiler
    /// dropped them, or the name is wrong).
    pub missing: Vec<String>,
    /// Active uniforms the set does not declare as used (nothing would set them).
    pub unexpected: Vec<String>,
}

impl fmt::Display for UniformMismatch {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{}: the active uniforms are not those the shader set declares: missing {:?}, \
             undeclared {:?}",
            self.file, self.missing, self.unexpected
        )
    }
}

impl std::error::Error for UniformMismatch {}

/// A linked program and the locations of its active uniforms.
pub(crate) struct Program {
    gl: Arc<glow::Context>,
    raw: glow::Program,
    files: String,
    uniforms: HashMap<String, glow::UniformLocation>,
    /// Locations by slot of the table given to [`Program::resolve`]; `None` for a uniform
    /// the variant does not use.
    slots: Vec<Option<glow::UniformLocation>>,
}

impl Program {
    /// Compiles every stage and links them.
    pub(crate) fn new(
        gl: &Arc<glow::Context>,
        sources: &[ShaderSource],
    ) -> Result<Self, ShaderError> {
        let files = sources
            .iter()
            .map(|s| s.file.as_str())
            .collect::<Vec<_>>()
            .join(" + ");
        // SAFETY: every handle created here is deleted on every path out of this block.
        unsafe {
            let raw = gl.create_program().map_err(|log| ShaderError {
                stage: None,
                file: files.clone(),
                numbered_source: String::new(),
                log,
            })?;
            let mut shaders = Vec::new();
            let cleanup = |shaders: &[glow::Shader]| {
                for &s in shaders {
                    gl.delete_shader(s);
                }
                gl.delete_program(raw);
            };
            for s in sources {
                let shader = match gl.create_shader(s.stage.gl_enum()) {
                    Ok(sh) => sh,
                    Err(log) => {
                        cleanup(&shaders);
                        return Err(ShaderError {
                            stage: Some(s.stage),
                            file: s.file.clone(),
                            numbered_source: String::new(),
                            log,
                        });
                    }
                };
                shaders.push(shader);
                gl.shader_source(shader, &s.source);
                gl.compile_shader(shader);
                if !gl.get_shader_compile_status(shader) {
                    let log = gl.get_shader_info_log(shader);
                    cleanup(&shaders);
                    return Err(ShaderError {
                        stage: Some(s.stage),
                        file: s.file.clone(),
                        numbered_source: numbered(&s.source),
                        log,
                    });
                }
                gl.attach_shader(raw, shader);
            }
            gl.link_program(raw);
            let linked = gl.get_program_link_status(raw);
            let log = gl.get_program_info_log(raw);
            for &s in &shaders {
                gl.detach_shader(raw, s);
                gl.delete_shader(s);
            }
            if !linked {
                gl.delete_program(raw);
                let numbered_source = sources
                    .iter()
                    .map(|s| format!("// {} ({})\n{}", s.file, s.stage, numbered(&s.source)))
                    .collect();
                return Err(ShaderError {
                    stage: None,
                    file: files,
                    numbered_source,
                    log,
                });
            }
            let mut uniforms = HashMap::new();
            for i in 0..gl.get_active_uniforms(raw) {
                if let Some(u) = gl.get_active_uniform(raw, i)
                    && let Some(loc) = gl.get_uniform_location(raw, &u.name)
                {
                    // Arrays are reported as `name[0]`; set them through the bare name.
                    let base = u.name.strip_suffix("[0]").unwrap_or(&u.name).to_owned();
                    uniforms.insert(base, loc);
                }
            }
            super::count_objects(1, true);
            Ok(Program {
                gl: Arc::clone(gl),
                raw,
                files,
                uniforms,
                slots: Vec::new(),
            })
        }
    }

    /// Resolves the locations of a shader set's uniform table once: `table` lists every
    /// uniform of the set in slot order, with whether this variant uses it. Fails unless the
    /// program's active uniforms are exactly the used ones.
    pub(crate) fn resolve<U: Uniform>(
        &mut self,
        table: &[(U, bool)],
    ) -> Result<(), UniformMismatch> {
        let mut missing = Vec::new();
        let mut slots = vec![None; table.len()];
        for &(u, used) in table {
            match (used, self.uniforms.get(u.name())) {
                (true, Some(l)) => match slots.get_mut(u.slot()) {
                    Some(slot) => *slot = Some(*l),
                    // A table whose slots are not its indices: the uniform cannot be set.
                    None => missing.push(u.name().to_owned()),
                },
                (true, None) => missing.push(u.name().to_owned()),
                (false, _) => {}
            }
        }
        let mut unexpected: Vec<String> = self
            .uniforms
            .keys()
            .filter(|name| {
                !table
                    .iter()
                    .any(|&(u, used)| used && u.name() == name.as_str())
            })
            .cloned()
            .collect();
        unexpected.sort_unstable();
        if !missing.is_empty() || !unexpected.is_empty() {
            return Err(UniformMismatch {
                file: self.files.clone(),
                missing,
                unexpected,
            });
        }
        self.slots = slots;
        Ok(())
    }

    /// Whether the program has an active uniform of this name (arrays by their bare name).
    #[cfg(test)]
    pub(crate) fn has_uniform(&self, name: &str) -> bool {
        self.uniforms.contains_key(name)
    }

    /// Names of the active uniforms, sorted.
    #[cfg(test)]
    pub(crate) fn uniform_names(&self) -> Vec<&str> {
        let mut v: Vec<&str> = self.uniforms.keys().map(String::as_str).collect();
        v.sort_unstable();
        v
    }

    /// Makes this the current program.
    pub(crate) fn bind(&self) {
        // SAFETY: the program is alive and belongs to this context.
        unsafe { self.gl.use_program(Some(self.raw)) }
    }

    // Uniform setters, by the slot of the table given to `resolve`: the program must be
    // bound. A uniform the variant does not use (declared so) has no location and is not
    // set; `resolve` has checked that the program does not have it.

    fn location(&self, u: impl Uniform) -> Option<&glow::UniformLocation> {
        self.slots.get(u.slot()).and_then(Option::as_ref)
    }

    /// Sets an `int`, `bool` or `sampler2D`.
    pub(crate) fn set_i32(&self, u: impl Uniform, v: i32) {
        if let Some(l) = self.location(u) {
            // SAFETY: the location belongs to this (bound) program.
            unsafe { self.gl.uniform_1_i32(Some(l), v) }
        }
    }

    /// Sets a `float`.
    pub(crate) fn set_f32(&self, u: impl Uniform, v: f32) {
        self.set_f32_array(u, &[v]);
    }

    /// Sets a `float[]`.
    pub(crate) fn set_f32_array(&self, u: impl Uniform, v: &[f32]) {
        if let Some(l) = self.location(u) {
            // SAFETY: as above.
            unsafe { self.gl.uniform_1_f32_slice(Some(l), v) }
        }
    }

    /// Sets a `vec3[]` (one or more vectors, flattened).
    pub(crate) fn set_vec3_array(&self, u: impl Uniform, v: &[[f32; 3]]) {
        if let Some(l) = self.location(u) {
            // SAFETY: as above.
            unsafe { self.gl.uniform_3_f32_slice(Some(l), v.as_flattened()) }
        }
    }

    /// Sets a `vec3`.
    pub(crate) fn set_vec3(&self, u: impl Uniform, v: [f32; 3]) {
        self.set_vec3_array(u, &[v]);
    }

    /// Sets a `vec4[]`.
    pub(crate) fn set_vec4_array(&self, u: impl Uniform, v: &[[f32; 4]]) {
        if let Some(l) = self.location(u) {
            // SAFETY: as above.
            unsafe { self.gl.uniform_4_f32_slice(Some(l), v.as_flattened()) }
        }
    }

    /// Sets a `mat3` from 9 column-major values.
    pub(crate) fn set_mat3(&self, u: impl Uniform, m: &[f32; 9]) {
        if let Some(l) = self.location(u) {
            // SAFETY: as above.
            unsafe { self.gl.uniform_matrix_3_f32_slice(Some(l), false, m) }
        }
    }

    /// Sets a `mat4` from 16 column-major values.
    pub(crate) fn set_mat4(&self, u: impl Uniform, m: &[f32; 16]) {
        if let Some(l) = self.location(u) {
            // SAFETY: as above.
            unsafe { self.gl.uniform_matrix_4_f32_slice(Some(l), false, m) }
        }
    }
}

impl Drop for Program {
    fn drop(&mut self) {
        // SAFETY: the program was created on this context and is deleted once.
        unsafe { self.gl.delete_program(self.raw) }
        super::count_objects(1, false);
    }
}
