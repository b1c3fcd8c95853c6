//! The OpenGL renderer: uploads a loaded scene, draws it with the variant its options
//! select, and reads the image back.

pub mod turntable;
pub mod viewer;

use std::collections::HashMap;
use std::collections::hash_map::Entry;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Weak};

use glam::DMat4;

use crate::error::{Error, Result};
use crate::gl::{
    ColorFormat, DeviceSelector, FrameState, Framebuffer, GlInfo, GpuMesh, HeadlessContext,
    Program, Texture,
};
use crate::pipeline::{MAX_LIGHTS, Variant};
use crate::scene::frame::{
    FixedFunctionLight, FixedFunctionMatrices, FixedFunctionModel, FrameUniforms, mat3_f32,
    mat4_f32, normal_matrix, vec3_f32,
};
use crate::scene::lighting::ShaderSet;
use crate::scene::load::{LoadedObject, LoadedScene};
mod tracker;
use crate::scene::skip::{BoundingSphere, Frustum, Skips};
use crate::scene::{FaceMaterial, RenderOptions};
use tracker::Tracker;

/// A headless OpenGL renderer: one context, and every program it has built, by variant.
pub struct Renderer {
    programs: HashMap<Variant, Program>,
    white: Texture,
    skips: Skips,
    tracker: Tracker,
    /// Whether a mesh is closed, by mesh (checked once per mesh).
    closed: HashMap<usize, (Weak<crate::scene::mesh::Mesh>, bool)>,
    gl: Arc<glow::Context>,
    // Dropped last: the GL objects above belong to it.
    headless: Option<HeadlessContext>,
}

/// A scene on the GPU, ready to draw repeatedly (benchmarks, turntables).
pub struct GpuScene {
    objects: Vec<GpuObject>,
    /// Draw order (nearest first with `front_to_back`).
    order: Vec<usize>,
    /// Identifies the upload, for the state tracker.
    id: u64,
    skips: Skips,
    frustum: Frustum,
    frame: FrameUniforms,
    /// The lights and light model in the fixed-function set's form (empty for the others).
    fixed_lights: Vec<FixedFunctionLight>,
    fixed_model: FixedFunctionModel,
    options: RenderOptions,
    state: FrameState,
    /// `None`: draw into the window's default framebuffer (the viewer).
    framebuffer: Option<Framebuffer>,
    size: (u32, u32),
}

struct GpuObject {
    mesh: GpuMesh,
    texture: Option<Texture>,
    variant: Variant,
    uniforms: ObjectUniforms,
    /// Bumped whenever the uniforms change.
    generation: u64,
    closed: bool,
    bounds: BoundingSphere,
    /// Set by `place`: the world bounding sphere, culling, frustum test.
    world: BoundingSphere,
    cull: bool,
    visible: bool,
}

/// The per-object uniforms, rounded to f32 once at upload.
struct ObjectUniforms {
    model: [f32; 16],
    normal: [f32; 9],
    ambient: [f32; 3],
    diffuse: [f32; 3],
    specular: [f32; 3],
    shininess: f32,
    /// The fixed-function set's extras: transforms, emission and the back material.
    fixed: Option<FixedObjectUniforms>,
}

struct FixedObjectUniforms {
    matrices: FixedFunctionMatrices,
    emission: [f32; 3],
    back: FaceMaterial,
}

impl Renderer {
    /// Creates a context on the selected device.
    pub fn new(device: &DeviceSelector) -> Result<Self> {
        let context = HeadlessContext::new(device)?;
        let mut renderer = Self::from_gl(context.gl().clone())?;
        renderer.headless = Some(context);
        Ok(renderer)
    }

    /// A renderer on a context someone else made current (a window's, for the viewer).
    pub fn from_gl(gl: Arc<glow::Context>) -> Result<Self> {
        let white = Texture::white(&gl)?;
        Ok(Renderer {
            programs: HashMap::new(),
            white,
            skips: Skips::default(),
            tracker: Tracker::default(),
            closed: HashMap::new(),
            gl,
            headless: None,
        })
    }

    /// The headless context, when this renderer made one.
    pub fn headless(&self) -> Option<&HeadlessContext> {
        self.headless.as_ref()
    }

    /// The skips later uploads apply (all by default; see [`crate::scene::skip`]).
    pub fn skips(&self) -> Skips {
        self.skips
    }

    /// Sets the skips later uploads apply.
    pub fn set_skips(&mut self, skips: Skips) {
        self.skips = skips;
    }

    /// Whether `mesh` is closed ([`crate::scene::skip::is_closed`]), remembered per mesh.
    fn mesh_closed(&mut self, mesh: &Arc<crate::scene::mesh::Mesh>) -> bool {
        let key = Arc::as_ptr(mesh) as usize;
        if let Some((weak, closed)) = self.closed.get(&key) {
            if weak.upgrade().is_some_and(|m| Arc::ptr_eq(&m, mesh)) {
                return *closed;
            }
        }
        self.closed.retain(|_, (w, _)| w.strong_count() > 0);
        let closed = crate::scene::skip::is_closed(mesh);
        self.closed.insert(key, (Arc::downgrade(mesh), closed));
        closed
    }

    /// The driver's vendor, renderer and version strings.
    pub fn info(&self) -> GlInfo {
        crate::gl::gl_info(&self.gl)
    }

    /// Builds (once) and returns the program of `variant`.
    pub fn program(&mut self, variant: Variant) -> Result<&Program> {
        match self.programs.entry(variant) {
            Entry::Occupied(e) => Ok(e.into_mut()),
            Entry::Vacant(e) => Ok(e.insert(Program::new(&self.gl, &variant.sources())?)),
        }
    }

    /// Renders `scene` to an 8-bit image, top row first.
    pub fn render(&mut self, scene: &LoadedScene) -> Result<image::RgbaImage> {
        let gpu = self.upload(scene, ColorFormat::Rgba8)?;
        self.draw(&gpu)?;
        gpu.framebuffer()?.read_rgba8()
    }

    /// Uploads meshes, textures and uniforms, and creates the framebuffer.
    pub fn upload(&mut self, scene: &LoadedScene, format: ColorFormat) -> Result<GpuScene> {
        let (w, h) = (scene.scene.output.width, scene.scene.output.height);
        let framebuffer = Framebuffer::new(&self.gl, w, h, format)?;
        let mut gpu = self.upload_for_window(scene)?;
        gpu.framebuffer = Some(framebuffer);
        Ok(gpu)
    }

    /// Uploads meshes, textures and uniforms to draw into the current default framebuffer
    /// (a window) of the scene's output size.
    pub fn upload_for_window(&mut self, scene: &LoadedScene) -> Result<GpuScene> {
        let s = &scene.scene;
        let options = s.render;
        check_lights(&options, scene)?;
        s.check_shader_set(options.shaders)?;
        let fixed = options.shaders == ShaderSet::FixedFunction;
        if fixed {
            crate::backend::legacy::check_limits(scene)?;
        }
        // Uploads bind objects of their own: forget what the last frame set.
        self.tracker.invalidate();
        let skips = self.skips;
        let gl = self.gl.clone();
        let frame = FrameUniforms::new(s);
        // The shape, or the mesh (checked once per mesh); the reference asks the same.
        let closed = crate::scene::skip::closed_objects(scene, &skips, |m| self.mesh_closed(m));
        let mut objects = Vec::with_capacity(scene.objects.len());
        for (object, closed) in scene.objects.iter().zip(closed) {
            let variant = variant_with(&options, scene, object, &skips);
            let mesh = if variant.needs_face_normals() {
                GpuMesh::new(&gl, &object.mesh.flat_shaded())?
            } else {
                GpuMesh::new(&gl, &object.mesh)?
            };
            let texture = object
                .texture
                .as_deref()
                .map(|t| Texture::new(&gl, t))
                .transpose()?;
            self.program(variant)?;
            let m = &object.material;
            let model = frame.model(&object.model);
            let bounds = BoundingSphere::of_mesh(&object.mesh);
            objects.push(GpuObject {
                mesh,
                texture,
                variant,
                uniforms: ObjectUniforms {
                    model: mat4_f32(&model),
                    normal: mat3_f32(&normal_matrix(&model)),
                    ambient: m.ambient,
                    diffuse: m.diffuse,
                    specular: m.specular,
                    shininess: m.shininess,
                    fixed: fixed.then(|| FixedObjectUniforms {
                        matrices: FixedFunctionMatrices::new(&frame, &model),
                        emission: m.emission,
                        back: m.back,
                    }),
                },
                generation: 0,
                closed,
                bounds,
                world: bounds,
                cull: false,
                visible: true,
            });
        }
        let state = FrameState {
            clear_color: s.output.background,
            cull_back_faces: false,
        };
        let fixed_lights = if fixed {
            FixedFunctionLight::all(&frame)
        } else {
            Vec::new()
        };
        let fixed_model = FixedFunctionModel::new(&frame.lighting);
        static UPLOADS: AtomicU64 = AtomicU64::new(1);
        let mut gpu = GpuScene {
            order: (0..objects.len()).collect(),
            objects,
            id: UPLOADS.fetch_add(1, Ordering::Relaxed),
            skips,
            frustum: Frustum::new(&(frame.proj * frame.view)),
            frame,
            fixed_lights,
            fixed_model,
            options,
            state,
            framebuffer: None,
            size: (s.output.width, s.output.height),
        };
        for (i, object) in scene.objects.iter().enumerate() {
            let model = gpu.frame.model(&object.model);
            gpu.place(i, &model);
        }
        gpu.sort();
        Ok(gpu)
    }

    /// Draws one frame of an uploaded scene into its framebuffer (no readback, no wait).
    pub fn draw(&mut self, gpu: &GpuScene) -> Result<()> {
        let gl = self.gl.clone();
        match &gpu.framebuffer {
            Some(fb) => fb.bind(),
            None => crate::gl::bind_default_framebuffer(&gl, gpu.size.0, gpu.size.1),
        }
        let track = gpu.skips.redundant_state;
        self.tracker.begin(gpu.id, track);
        if !track {
            gpu.state.begin(&gl);
        } else {
            if self.tracker.fixed_state() {
                gpu.state.set_fixed(&gl);
            }
            crate::gl::clear(&gl);
        }
        let f = &gpu.frame;
        for &i in &gpu.order {
            let object = &gpu.objects[i];
            if !object.visible {
                continue;
            }
            if self.tracker.cull(object.cull) {
                crate::gl::set_back_face_culling(&gl, object.cull);
            }
            let bind = self.tracker.program(object.variant);
            let frame_uniforms = self.tracker.frame_uniforms(object.variant, 0);
            let object_uniforms =
                self.tracker
                    .object_uniforms(object.variant, i, object.generation);
            // The tutorial's fragment shader always samples (white where untextured).
            let samples = object.variant.textured || object.variant.set == ShaderSet::Tutorial;
            let texture = samples
                && self
                    .tracker
                    .texture(object.texture.as_ref().map_or(usize::MAX, |_| i));
            let program = self.program(object.variant)?;
            if bind {
                program.bind();
            }
            if frame_uniforms {
                set_frame_uniforms(program, f, gpu.options.shaders, object.variant.light_count);
                if gpu.options.shaders == ShaderSet::FixedFunction {
                    set_fixed_function_frame_uniforms(program, &gpu.fixed_lights, &gpu.fixed_model);
                }
                program.set_i32("u_diffuseTexture", 0);
            }
            if object_uniforms {
                let u = &object.uniforms;
                program.set_mat4("u_modelMat", &u.model);
                program.set_mat3("u_normalMat", &u.normal);
                program.set_vec3("u_matAmbientReflectance", u.ambient);
                program.set_vec3("u_matDiffuseReflectance", u.diffuse);
                program.set_vec3("u_matSpecularReflectance", u.specular);
                program.set_f32("u_matShininess", u.shininess);
                if let Some(fixed) = &u.fixed {
                    set_fixed_function_object_uniforms(program, fixed);
                }
            }
            if texture {
                object.texture.as_ref().unwrap_or(&self.white).bind(0);
            }
            object.mesh.draw();
        }
        crate::gl::check_error(&gl, "drawing the scene")
    }

    /// Waits for the GPU (`glFinish`).
    pub fn finish(&self) {
        crate::gl::finish(&self.gl);
    }
}

impl GpuScene {
    /// The framebuffer the scene is drawn into.
    pub fn framebuffer(&self) -> Result<&Framebuffer> {
        self.framebuffer
            .as_ref()
            .ok_or_else(|| Error::Gl("this scene draws into a window, not a framebuffer".into()))
    }

    /// Bytes of vertex and index data on the GPU.
    pub fn gpu_bytes(&self) -> usize {
        self.objects.iter().map(|o| o.mesh.gpu_bytes()).sum()
    }

    /// Number of objects.
    pub fn object_count(&self) -> usize {
        self.objects.len()
    }

    /// Objects the last placement left in view (all of them without frustum culling).
    pub fn visible_count(&self) -> usize {
        self.objects.iter().filter(|o| o.visible).count()
    }

    /// Objects drawn with back faces culled.
    pub fn culled_count(&self) -> usize {
        self.objects.iter().filter(|o| o.visible && o.cull).count()
    }

    /// Moves object `index` to the world-space `model` (a turntable): its uniforms, bounds,
    /// culling and the draw order follow.
    pub fn set_model(&mut self, index: usize, model: &DMat4) {
        if index < self.objects.len() {
            let model = &self.frame.model(model);
            let o = &mut self.objects[index];
            o.uniforms.model = mat4_f32(model);
            o.uniforms.normal = mat3_f32(&normal_matrix(model));
            if let Some(fixed) = &mut o.uniforms.fixed {
                fixed.matrices = FixedFunctionMatrices::new(&self.frame, model);
            }
            o.generation += 1;
            self.place(index, model);
            self.sort();
        }
    }

    /// Bounds, culling, visibility and order of object `index` at `model` (relative to the
    /// frame's origin, as the uniforms are).
    fn place(&mut self, index: usize, model: &DMat4) {
        let skips = self.skips;
        let frustum = self.frustum;
        let o = &mut self.objects[index];
        o.world = o.bounds.transformed(model);
        // The one decision the reference takes too (not mirrored, beyond the near plane).
        o.cull = crate::scene::skip::culls_back_faces(&skips, o.closed, model, &o.bounds, &frustum);
        o.visible = !skips.frustum_cull || frustum.intersects(&o.world);
    }

    /// With `front_to_back`, orders the objects by the view depth of their centres,
    /// nearest first, so that early depth rejection skips what they hide.
    fn sort(&mut self) {
        if self.skips.front_to_back && self.objects.len() > 1 {
            let view = self.frame.view;
            let objects = &self.objects;
            crate::scene::skip::sort_front_to_back(&mut self.order, |i| {
                crate::scene::skip::view_depth(&view, &objects[i].world)
            });
        }
    }
}

/// Sets the camera and light uniforms; the corrected set's light arrays are padded to
/// `light_count` with lights of zero intensity (the general, unspecialised variant).
fn set_frame_uniforms(program: &Program, f: &FrameUniforms, set: ShaderSet, light_count: usize) {
    program.set_mat4("u_viewMat", &mat4_f32(&f.view));
    program.set_mat4("u_projMat", &mat4_f32(&f.proj));
    program.set_vec3("u_cameraPosition", vec3_f32(f.camera_position));
    match set {
        ShaderSet::Tutorial => {
            // check_lights guarantees exactly one light.
            let l = &f.lights[0];
            program.set_vec3("u_lightPosition", vec3_f32(l.position.truncate()));
            program.set_vec3("u_lightAmbientIntensity", vec3_f32(l.ambient));
            program.set_vec3("u_lightDiffuseIntensity", vec3_f32(l.diffuse));
            program.set_vec3("u_lightSpecularIntensity", vec3_f32(l.specular));
        }
        // The fixed-function set's lights are in eye space: see set_fixed_function_frame_uniforms.
        ShaderSet::FixedFunction => {}
        ShaderSet::Corrected => {
            let zero = crate::scene::frame::LightUniforms {
                position: glam::DVec4::ZERO,
                ambient: glam::DVec3::ZERO,
                diffuse: glam::DVec3::ZERO,
                specular: glam::DVec3::ZERO,
                ..crate::scene::frame::LightUniforms::from_light(
                    &crate::scene::Light::default(),
                    glam::DVec3::ZERO,
                )
            };
            let mut lights = f.lights.clone();
            lights.resize(light_count.max(lights.len()), zero);
            let f = &FrameUniforms {
                lights,
                ..f.clone()
            };
            let pos: Vec<[f32; 4]> = f
                .lights
                .iter()
                .map(|l| l.position.to_array().map(|x| x as f32))
                .collect();
            let each =
                |g: fn(&crate::scene::frame::LightUniforms) -> glam::DVec3| -> Vec<[f32; 3]> {
                    f.lights.iter().map(|l| vec3_f32(g(l))).collect()
                };
            program.set_vec4_array("u_lightPosition", &pos);
            program.set_vec3_array("u_lightAmbientIntensity", &each(|l| l.ambient));
            program.set_vec3_array("u_lightDiffuseIntensity", &each(|l| l.diffuse));
            program.set_vec3_array("u_lightSpecularIntensity", &each(|l| l.specular));
        }
    }
}

fn set_fixed_function_frame_uniforms(
    program: &Program,
    lights: &[FixedFunctionLight],
    model: &FixedFunctionModel,
) {
    let each3 = |g: fn(&FixedFunctionLight) -> [f32; 3]| -> Vec<[f32; 3]> {
        lights.iter().map(g).collect()
    };
    let each1 = |g: fn(&FixedFunctionLight) -> f32| -> Vec<f32> { lights.iter().map(g).collect() };
    let positions: Vec<[f32; 4]> = lights.iter().map(|l| l.position).collect();
    program.set_vec4_array("u_lightPosition", &positions);
    program.set_vec3_array("u_lightHalfVector", &each3(|l| l.half_vector));
    program.set_vec3_array("u_lightAmbientIntensity", &each3(|l| l.ambient));
    program.set_vec3_array("u_lightDiffuseIntensity", &each3(|l| l.diffuse));
    program.set_vec3_array("u_lightSpecularIntensity", &each3(|l| l.specular));
    program.set_vec3_array("u_lightAttenuation", &each3(|l| l.attenuation));
    program.set_vec3_array("u_lightSpotDirection", &each3(|l| l.spot_direction));
    program.set_f32_array("u_lightSpotExponent", &each1(|l| l.spot_exponent));
    program.set_f32_array("u_lightSpotCutoff", &each1(|l| l.spot_cutoff));
    program.set_f32_array("u_lightSpotCosCutoff", &each1(|l| l.spot_cos_cutoff));
    program.set_vec3("u_globalAmbient", model.global_ambient);
    program.set_i32("u_localViewer", i32::from(model.local_viewer));
    program.set_i32("u_twoSided", i32::from(model.two_sided));
    program.set_i32("u_separateSpecular", i32::from(model.separate_specular));
    program.set_i32("u_normalMode", model.normal_mode());
}

fn set_fixed_function_object_uniforms(program: &Program, fixed: &FixedObjectUniforms) {
    let m = &fixed.matrices;
    program.set_mat4("u_modelViewMat", &m.modelview);
    program.set_mat4("u_mvpMat", &m.mvp);
    program.set_mat3("u_normalMat", &m.normal);
    program.set_f32("u_normalScale", m.normal_scale);
    program.set_vec3("u_matEmission", fixed.emission);
    let b = &fixed.back;
    program.set_vec3("u_backMatEmission", b.emission);
    program.set_vec3("u_backMatAmbientReflectance", b.ambient);
    program.set_vec3("u_backMatDiffuseReflectance", b.diffuse);
    program.set_vec3("u_backMatSpecularReflectance", b.specular);
    program.set_f32("u_backMatShininess", b.shininess);
}

/// The variant that draws `object` under `options`, with every specialisation.
pub fn variant_for(options: &RenderOptions, scene: &LoadedScene, object: &LoadedObject) -> Variant {
    variant_with(options, scene, object, &Skips::ALL)
}

/// The variant that draws `object` under `options` with the specialisations `skips`
/// allows (the corrected set; the tutorial set has one light, and always samples and
/// lights specularly, as the text does).
pub fn variant_with(
    options: &RenderOptions,
    scene: &LoadedScene,
    object: &LoadedObject,
    skips: &Skips,
) -> Variant {
    let lights = &scene.scene.lights;
    if options.shaders == ShaderSet::FixedFunction {
        return Variant::fixed_function(
            options.shading,
            lights.len().clamp(1, MAX_LIGHTS),
            object.texture.is_some(),
        );
    }
    let corrected = options.shaders == ShaderSet::Corrected;
    let all_directional =
        !lights.is_empty() && lights.iter().all(crate::scene::Light::is_directional);
    let no_specular =
        object.material.specular == [0.0; 3] || lights.iter().all(|l| l.specular == [0.0; 3]);
    Variant {
        set: options.shaders,
        shading: options.shading,
        reflection: options.reflection,
        flat_method: options.flat_method,
        light_count: if skips.specialise_light_count || !corrected {
            lights.len().clamp(1, MAX_LIGHTS)
        } else {
            MAX_LIGHTS
        },
        directional: all_directional && (skips.specialise_directional || !corrected),
        textured: object.texture.is_some() || (corrected && !skips.specialise_texture),
        specular: !(corrected && skips.specialise_specular && no_specular),
    }
}

fn check_lights(options: &RenderOptions, scene: &LoadedScene) -> Result<()> {
    crate::scene::check_light_count(options.shaders, scene.scene.lights.len())
}
