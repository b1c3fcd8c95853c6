//! The OpenGL renderer: uploads a loaded scene, draws it with the variant its options
//! select, and reads the image back.

mod palette;
pub(crate) mod turntable;
#[cfg(feature = "viewer")]
pub(crate) mod viewer;

use std::collections::HashMap;
use std::collections::hash_map::Entry;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Weak};

use glam::{DMat4, DVec3};

use crate::error::{Error, Result};
use crate::gl::{
    ColorFormat, DeviceSelector, FrameState, Framebuffer, GlInfo, GpuMesh, HeadlessContext,
    Program, ProxyBoxes, Texture,
};
use crate::pipeline::{ObjectUniforms, SceneUniforms, Variant};
use crate::scene::frame::FrameUniforms;
use crate::scene::load::LoadedScene;
use crate::scene::skip::{BoundingSphere, Coverage, Frustum, Skips};
use tracker::Tracker;

mod tracker;

/// A headless OpenGL renderer: one context, and every program it has built, by variant.
pub struct Renderer {
    programs: HashMap<Variant, Program>,
    white: Texture,
    skips: Skips,
    tracker: Tracker,
    /// Whether a mesh is closed, by mesh (checked once per mesh).
    closed: HashMap<usize, (Weak<crate::scene::mesh::Mesh>, bool)>,
    /// The occlusion queries' boxes, made on the first frame that queries.
    proxies: Option<ProxyBoxes>,
    /// Objects the last frame left out because their query failed.
    occluded: usize,
    /// Where the last upload spent its time ([`Renderer::upload_times`]).
    upload_times: UploadTimes,
    gl: Arc<glow::Context>,
    // Dropped last: the GL objects above belong to it.
    headless: Option<HeadlessContext>,
}

/// The time one upload spent in each of its phases (`render --timings` prints them), and
/// what it uploaded.
#[derive(Clone, Debug, Default)]
pub(crate) struct UploadTimes {
    /// Whether each mesh is closed (back-face culling's test, [`crate::scene::skip::is_closed`]).
    pub closed: std::time::Duration,
    /// The flat-shading copies (one vertex per corner) of meshes that need face normals.
    pub flat: std::time::Duration,
    /// Vertex and index buffers.
    pub buffers: std::time::Duration,
    /// Textures (each distinct image once).
    pub textures: std::time::Duration,
    /// Bounding spheres and boxes (frustum and occlusion tests).
    pub bounds: std::time::Duration,
    /// Placing the objects in the frame and sorting them (draw order, culling).
    pub placing: std::time::Duration,
    /// How many textures were uploaded.
    pub textures_uploaded: usize,
}

/// A scene on the GPU, ready to draw repeatedly (benchmarks, turntables).
pub struct GpuScene {
    objects: Vec<GpuObject>,
    /// Each distinct decoded image once, however many objects use it.
    textures: Vec<Texture>,
    /// Draw order (nearest first with `front_to_back`; queried objects last).
    order: Vec<usize>,
    /// Where the queried objects start in `order` (its length: none).
    queried_from: usize,
    /// The queried objects' boxes in clip space, 8 corners each, in draw order.
    boxes: Vec<[f32; 4]>,
    /// Draw depth first ([`crate::scene::skip::depth_prepass`]).
    prepass: bool,
    /// Identifies the upload, for the state tracker.
    id: u64,
    skips: Skips,
    frustum: Frustum,
    uniforms: SceneUniforms,
    state: FrameState,
    /// `None`: draw into the window's default framebuffer (the viewer).
    framebuffer: Option<Framebuffer>,
    size: (u32, u32),
}

struct GpuObject {
    mesh: GpuMesh,
    /// The object's texture in [`GpuScene::textures`].
    texture: Option<usize>,
    variant: Variant,
    uniforms: ObjectUniforms,
    /// Bumped whenever the uniforms change.
    generation: u64,
    closed: bool,
    bounds: BoundingSphere,
    /// The mesh's bounding box (object space) and triangle count, for occlusion queries.
    aabb: (DVec3, DVec3),
    triangles: usize,
    /// Set by `place`: the model matrix relative to the frame's origin, the world
    /// bounding sphere, culling, frustum test.
    model: DMat4,
    world: BoundingSphere,
    cull: bool,
    visible: bool,
}

impl Renderer {
    /// Creates a context on the selected device.
    pub fn new(device: &DeviceSelector) -> Result<Self> {
        let context = HeadlessContext::new(device)?;
        let mut renderer = Self::from_gl(context.gl().clone())?;
        renderer.headless = Some(context);
        Ok(renderer)
    }

    /// Creates a context on the selected device on this thread while `work` (loading the
    /// scene: it needs no context) runs on another, as a cold start would otherwise wait
    /// for the one after the other: EGL spends its time loading and initialising the
    /// driver. `work`'s error is returned first, as if it had run before the context.
    pub fn new_alongside<T: Send>(
        device: &DeviceSelector,
        work: impl FnOnce() -> Result<T> + Send,
    ) -> Result<(Self, T)> {
        let (renderer, done) = std::thread::scope(|s| {
            let worker = s.spawn(work);
            let renderer = Self::new(device);
            let done = worker
                .join()
                .unwrap_or_else(|panic| std::panic::resume_unwind(panic));
            (renderer, done)
        });
        let done = done?;
        Ok((renderer?, done))
    }

    /// A renderer on a context someone else made current (a window's, for the viewer).
    pub(crate) fn from_gl(gl: Arc<glow::Context>) -> Result<Self> {
        let white = Texture::white(&gl)?;
        Ok(Renderer {
            programs: HashMap::new(),
            white,
            skips: Skips::default(),
            tracker: Tracker::default(),
            closed: HashMap::new(),
            proxies: None,
            occluded: 0,
            upload_times: UploadTimes::default(),
            gl,
            headless: None,
        })
    }

    /// The headless context, when this renderer made one.
    pub(crate) fn headless(&self) -> Option<&HeadlessContext> {
        self.headless.as_ref()
    }

    /// The skips later uploads apply (all by default; see [`crate::scene::skip`]).
    pub(crate) fn skips(&self) -> Skips {
        self.skips
    }

    /// Sets the skips later uploads apply.
    pub(crate) fn set_skips(&mut self, skips: Skips) {
        self.skips = skips;
    }

    /// Whether `mesh` is closed ([`crate::scene::skip::is_closed`]), remembered per mesh.
    fn mesh_closed(&mut self, mesh: &Arc<crate::scene::mesh::Mesh>) -> bool {
        let key = Arc::as_ptr(mesh) as usize;
        if let Some((weak, closed)) = self.closed.get(&key)
            && weak.upgrade().is_some_and(|m| Arc::ptr_eq(&m, mesh))
        {
            return *closed;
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
    pub(crate) fn program(&mut self, variant: Variant) -> Result<&Program> {
        match self.programs.entry(variant) {
            Entry::Occupied(e) => Ok(e.into_mut()),
            Entry::Vacant(e) => Ok(e.insert(variant.build(&self.gl)?)),
        }
    }

    /// Builds (once) the programs of the variants `scene`'s objects use, and no others
    /// ([`Renderer::upload`] does it too; this lets a caller time the compilation apart).
    pub(crate) fn build_programs(&mut self, scene: &LoadedScene) -> Result<()> {
        let options = scene.scene.render;
        crate::pipeline::check(scene, options.shaders)?;
        let closed = crate::scene::skip::closed_objects(scene, |m| self.mesh_closed(m));
        for (object, closed) in scene.objects.iter().zip(closed) {
            let variant = Variant::for_object(&options, scene, object, &self.skips, closed)?;
            self.program(variant)?;
        }
        Ok(())
    }

    /// Builds every program from its variant's preprocessed sources instead (the test of
    /// `shaders --preprocessed`: the same images).
    #[cfg(test)]
    pub(crate) fn use_preprocessed(&mut self, variants: &[Variant]) -> Result<()> {
        for v in variants {
            let program = v.build_from(&self.gl, &v.preprocessed_sources()?)?;
            self.programs.insert(*v, program);
        }
        Ok(())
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
    pub(crate) fn upload_for_window(&mut self, scene: &LoadedScene) -> Result<GpuScene> {
        let s = &scene.scene;
        let options = s.render;
        crate::pipeline::check(scene, options.shaders)?;
        // Uploads bind objects of their own: forget what the last frame set.
        self.tracker.invalidate();
        let skips = self.skips;
        let gl = self.gl.clone();
        let frame = FrameUniforms::new(s);
        let mut times = UploadTimes::default();
        let mut clock = std::time::Instant::now();
        let mut lap = |into: &mut std::time::Duration| {
            let now = std::time::Instant::now();
            *into += now - clock;
            clock = now;
        };
        // The shape, or the mesh (checked once per mesh); the reference asks the same. It
        // decides culling (with the skip) and two-sided lighting.
        let closed = crate::scene::skip::closed_objects(scene, |m| self.mesh_closed(m));
        lap(&mut times.closed);
        let mut objects = Vec::with_capacity(scene.objects.len());
        let mut textures = crate::gl::TextureSet::default();
        for (object, closed) in scene.objects.iter().zip(closed) {
            let variant = Variant::for_object(&options, scene, object, &skips, closed)?;
            let mesh = if variant.needs_face_normals() {
                let flat = object.mesh.flat_shaded();
                lap(&mut times.flat);
                GpuMesh::new(&gl, &flat)?
            } else {
                GpuMesh::new(&gl, &object.mesh)?
            };
            lap(&mut times.buffers);
            let texture = object
                .texture
                .as_ref()
                .map(|t| textures.index_of(&gl, t))
                .transpose()?;
            lap(&mut times.textures);
            self.program(variant)?;
            let model = frame.model(&object.model);
            let bounds = BoundingSphere::of_mesh(&object.mesh);
            let (lo, hi) = object.mesh.bounds();
            lap(&mut times.bounds);
            objects.push(GpuObject {
                mesh,
                texture,
                variant,
                uniforms: ObjectUniforms::new(&frame, object, &model, options.shaders),
                generation: 0,
                closed,
                bounds,
                aabb: (lo.as_dvec3(), hi.as_dvec3()),
                triangles: object.mesh.triangle_count(),
                model,
                world: bounds,
                cull: false,
                visible: true,
            });
        }
        let state = FrameState {
            clear_color: s.output.background,
            cull_back_faces: false,
            point_size: options.point_size.0,
        };
        static UPLOADS: AtomicU64 = AtomicU64::new(1);
        let mut gpu = GpuScene {
            textures: textures.into_textures(),
            order: (0..objects.len()).collect(),
            queried_from: objects.len(),
            boxes: Vec::new(),
            prepass: false,
            objects,
            id: UPLOADS.fetch_add(1, Ordering::Relaxed),
            skips,
            frustum: Frustum::new(&(frame.proj * frame.view)),
            uniforms: SceneUniforms::new(frame, options.shaders),
            state,
            framebuffer: None,
            size: (s.output.width, s.output.height),
        };
        for (i, object) in scene.objects.iter().enumerate() {
            let model = gpu.uniforms.frame.model(&object.model);
            gpu.place(i, &model);
        }
        gpu.sort();
        lap(&mut times.placing);
        times.textures_uploaded = gpu.textures.len();
        self.upload_times = times;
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
        self.occluded = 0;
        if !track {
            gpu.state.begin(&gl);
        } else {
            if self.tracker.fixed_state() {
                gpu.state.set_fixed(&gl);
            }
            crate::gl::clear(&gl);
        }
        if gpu.prepass {
            // Depth first; then colour where the depth is the nearest, in reverse order,
            // so that of the objects tied at the nearest depth the first in `order` is
            // drawn last and stays, as with one pass under LESS.
            crate::gl::set_pass(&gl, false, true, false);
            for &i in &gpu.order {
                self.draw_object(gpu, i)?;
            }
            crate::gl::set_pass(&gl, true, false, true);
            for &i in gpu.order.iter().rev() {
                self.draw_object(gpu, i)?;
            }
            crate::gl::set_pass(&gl, true, true, false);
        } else {
            let (drawn, queried) = gpu.order.split_at(gpu.queried_from);
            for &i in drawn {
                self.draw_object(gpu, i)?;
            }
            if !queried.is_empty() {
                let proxies = match &mut self.proxies {
                    Some(p) => p,
                    None => self.proxies.insert(ProxyBoxes::new(&gl)?),
                };
                proxies.set(&gpu.boxes)?;
                proxies.query();
                // All results after all queries: the first waits, the rest are ready.
                let passed: Vec<bool> = (0..queried.len()).map(|k| proxies.passed(k)).collect();
                self.tracker.forget_bindings();
                self.occluded = passed.iter().filter(|p| !**p).count();
                for (&i, passed) in queried.iter().zip(passed) {
                    if passed {
                        self.draw_object(gpu, i)?;
                    }
                }
            }
        }
        crate::gl::check_error(&gl, "drawing the scene")
    }

    /// Draws object `i` of `gpu` (nothing when it is out of view), setting what the
    /// tracker says has changed.
    fn draw_object(&mut self, gpu: &GpuScene, i: usize) -> Result<()> {
        let gl = self.gl.clone();
        let object = &gpu.objects[i];
        if !object.visible {
            return Ok(());
        }
        if self.tracker.cull(object.cull) {
            crate::gl::set_back_face_culling(&gl, object.cull);
        }
        let bind = self.tracker.program(object.variant);
        let frame_uniforms = self.tracker.frame_uniforms(object.variant, 0);
        let object_uniforms = self
            .tracker
            .object_uniforms(object.variant, i, object.generation);
        // The tutorial's fragment shader always samples (white where untextured).
        let texture = object.variant.samples_texture()
            && self.tracker.texture(object.texture.unwrap_or(usize::MAX));
        let program = self.program(object.variant)?;
        if bind {
            program.bind();
        }
        if frame_uniforms {
            object.variant.set_frame_uniforms(program, &gpu.uniforms);
        }
        if object_uniforms {
            object
                .variant
                .set_object_uniforms(program, &object.uniforms);
        }
        if texture {
            object
                .texture
                .map_or(&self.white, |t| &gpu.textures[t])
                .bind(0);
        }
        object.mesh.draw();
        Ok(())
    }

    /// Where the last upload spent its time, phase by phase.
    pub(crate) fn upload_times(&self) -> &UploadTimes {
        &self.upload_times
    }

    /// Objects the last frame left out because their occlusion query failed.
    #[cfg(test)]
    pub(crate) fn occluded_count(&self) -> usize {
        self.occluded
    }

    /// Waits for the GPU (`glFinish`).
    pub fn finish(&self) {
        crate::gl::finish(&self.gl);
    }
}

impl GpuScene {
    /// Reads the last frame [`Renderer::draw`] drew back as an 8-bit image, top row first
    /// (a scene uploaded with [`ColorFormat::Rgba8`]).
    pub fn read_rgba8(&self) -> Result<image::RgbaImage> {
        self.framebuffer()?.read_rgba8()
    }

    /// Reads the last frame back as linear floats, row-major, top row first (a scene
    /// uploaded with [`ColorFormat::Rgba32F`]).
    pub fn read_rgba32f(&self) -> Result<Vec<[f32; 4]>> {
        self.framebuffer()?.read_rgba32f()
    }

    /// The framebuffer the scene is drawn into.
    pub(crate) fn framebuffer(&self) -> Result<&Framebuffer> {
        self.framebuffer
            .as_ref()
            .ok_or_else(|| Error::Gl("this scene draws into a window, not a framebuffer".into()))
    }

    /// Bytes of vertex and index data on the GPU.
    pub(crate) fn gpu_bytes(&self) -> usize {
        self.objects.iter().map(|o| o.mesh.gpu_bytes()).sum()
    }

    /// Number of objects.
    #[cfg(test)]
    pub(crate) fn object_count(&self) -> usize {
        self.objects.len()
    }

    /// Objects the last placement left in view (all of them without frustum culling).
    #[cfg(test)]
    pub(crate) fn visible_count(&self) -> usize {
        self.objects.iter().filter(|o| o.visible).count()
    }

    /// Draws depth first from now on, whatever the rule says (until the next move): what
    /// the benchmarks measure where the rule declines.
    pub(crate) fn force_prepass(&mut self) {
        self.prepass = true;
    }

    /// Objects drawn only where their occlusion query passes, and whether the frame draws
    /// depth first.
    #[cfg(test)]
    pub(crate) fn queried_and_prepass(&self) -> (usize, bool) {
        (self.order.len() - self.queried_from, self.prepass)
    }

    /// Objects drawn with back faces culled.
    #[cfg(test)]
    pub(crate) fn culled_count(&self) -> usize {
        self.objects.iter().filter(|o| o.visible && o.cull).count()
    }

    /// Moves object `index` to the world-space `model` (a turntable): its uniforms, bounds,
    /// culling and the draw order follow.
    pub(crate) fn set_model(&mut self, index: usize, model: &DMat4) {
        if index < self.objects.len() {
            let frame = &self.uniforms.frame;
            let model = &frame.model(model);
            let o = &mut self.objects[index];
            o.uniforms.set_model(frame, model);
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
        o.model = *model;
        o.world = o.bounds.transformed(model);
        // The one decision the reference takes too (not mirrored, beyond the near plane).
        o.cull = crate::scene::skip::culls_back_faces(&skips, o.closed, model, &o.bounds, &frustum);
        o.visible = !skips.frustum_cull || frustum.intersects(&o.world);
    }

    /// With `front_to_back`, orders the objects by the view depth of their centres,
    /// nearest first, so that early depth rejection skips what they hide; with
    /// `occlusion_queries`, moves the queried objects last and computes their boxes; and
    /// decides the depth pre-pass (the decisions of [`crate::scene::skip`], as
    /// [`crate::scene::skip::draw_order`] takes them for the other backends).
    fn sort(&mut self) {
        let skips = self.skips;
        let frame = &self.uniforms.frame;
        let view = frame.view;
        // From scene order every time, as `draw_order` does (the sort is stable).
        self.order = (0..self.objects.len()).collect();
        if skips.front_to_back && self.objects.len() > 1 {
            let objects = &self.objects;
            crate::scene::skip::sort_front_to_back(&mut self.order, |i| {
                crate::scene::skip::view_depth(&view, &objects[i].world)
            });
        }
        let coverage: Vec<Coverage> = self
            .objects
            .iter()
            .map(|o| {
                Coverage::new(
                    &skips,
                    &self.frustum,
                    &view,
                    &frame.proj,
                    &o.world,
                    o.triangles,
                )
            })
            .collect();
        let queried = crate::scene::skip::queried_objects(&skips, &coverage);
        crate::scene::skip::queried_last(&mut self.order, &queried);
        self.prepass = crate::scene::skip::depth_prepass(&skips, &coverage, &self.order);
        self.queried_from = self.order.iter().take_while(|&&i| !queried[i]).count();
        let view_proj = frame.proj * view;
        self.boxes = self.order[self.queried_from..]
            .iter()
            .flat_map(|&i| {
                let o = &self.objects[i];
                crate::scene::skip::box_corners(o.aabb.0, o.aabb.1, &o.model, &view_proj)
                    .map(|c| c.as_vec4().to_array())
            })
            .collect();
    }
}
