//! The legacy backend: the scene drawn by OpenGL's own fixed-function pipeline, on a
//! compatibility-profile context, as a program of the OpenGL 1.x/2.x era would draw it.
//!
//! Per frame: `glMatrixMode(GL_PROJECTION)` + `glLoadMatrixf` of the projection;
//! `glMatrixMode(GL_MODELVIEW)` + `glLoadMatrixf` of the view matrix, then every light's
//! position, spot direction, colours, attenuation, spot exponent and cutoff (`glLightfv`,
//! `glLightf`), so that OpenGL carries the positions into eye space; the light model
//! (`glLightModelfv(GL_LIGHT_MODEL_AMBIENT)`, `GL_LIGHT_MODEL_LOCAL_VIEWER`,
//! `GL_LIGHT_MODEL_TWO_SIDE`, `GL_LIGHT_MODEL_COLOR_CONTROL`), `glShadeModel`,
//! `GL_NORMALIZE` / `GL_RESCALE_NORMAL`. Per object: the modelview `view * model`, the front
//! and back materials (`glMaterialfv`), the diffuse texture under `GL_MODULATE`, for a
//! cut-out object `GL_ALPHA_TEST` with `glAlphaFunc(GL_GEQUAL, cutoff)` and two-sided
//! lighting (`GL_LIGHT_MODEL_TWO_SIDE`: the back of a leaf lit as its own side), and the
//! mesh through vertex arrays (`glVertexPointer`, `glNormalPointer`, `glTexCoordPointer`).
//! The image is drawn into a framebuffer object and read back top row first.
//!
//! A thread has one current OpenGL context, and the core-profile renderer keeps its own
//! current on the caller's thread; so the compatibility context lives on a worker thread of
//! its own, and [`LegacyRenderer`] hands it scenes and takes images back.
//!
//! What the pipeline cannot do is refused before anything is drawn, with an error naming
//! the key: per-fragment (Phong) shading, the Phong reflection model, shininess or spot
//! exponents outside `0..=128`, spot cutoffs outside `0..=90` other than 180, more lights
//! than `GL_MAX_LIGHTS`.

use std::sync::mpsc;
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use crate::error::{Error, Refusal, Result};
use crate::gl::{
    ColorFormat, Colour, CompatContext, DeviceSelector, Face, FrameState, Framebuffer, GlInfo,
    LegacyMesh, MatrixMode, NormalHandling, ShadeModel, Texture,
};
use crate::pipeline::fixed_function::{
    FixedFunctionLight, FixedFunctionMatrices, FixedFunctionModel,
};
use crate::scene::frame::FrameUniforms;
use crate::scene::lighting::{ShaderSet, ShadingModel};
use crate::scene::load::LoadedScene;
use crate::scene::{FaceMaterial, NormalMode};

/// Refuses, with an error naming the key, what the legacy backend cannot draw:
/// per-fragment shading, which the pipeline does not have, and what the fixed-function
/// shader set refuses ([`crate::pipeline::check`]).
pub(crate) fn check_scene(scene: &LoadedScene) -> Result<()> {
    if scene.scene.render.shading == ShadingModel::Phong {
        return Err(Error::refused("render.shading", Refusal::PerFragment));
    }
    // Point clouds without normals are drawn unlit here (`GL_LIGHTING` off).
    crate::pipeline::check_lights_and_state(scene, ShaderSet::FixedFunction)
}

/// The fixed-function pipeline on a worker thread with its own compatibility-profile context.
pub(crate) struct LegacyRenderer {
    requests: Option<mpsc::Sender<(Request, mpsc::Sender<Result<Reply>>)>>,
    worker: Option<JoinHandle<()>>,
    info: GlInfo,
}

enum Request {
    Render(Box<LoadedScene>),
    Time {
        scene: Box<LoadedScene>,
        warmup: usize,
        frames: usize,
    },
}

enum Reply {
    Image(image::RgbaImage),
    Times(Vec<Duration>),
}

impl LegacyRenderer {
    /// Starts the worker and creates its compatibility-profile context on the selected
    /// device; fails with [`Error::Context`] when no device has that profile.
    pub(crate) fn new(device: &DeviceSelector) -> Result<Self> {
        let (init_tx, init_rx) = mpsc::channel();
        let (requests, request_rx) = mpsc::channel::<(Request, mpsc::Sender<Result<Reply>>)>();
        let device = device.clone();
        let worker = std::thread::Builder::new()
            .name("legacy-gl".into())
            .spawn(move || {
                let pipeline = match Pipeline::new(&device) {
                    Ok(p) => {
                        let _ = init_tx.send(Ok(p.ctx.info()));
                        p
                    }
                    Err(e) => {
                        let _ = init_tx.send(Err(e));
                        return;
                    }
                };
                for (request, reply) in request_rx {
                    let _ = reply.send(pipeline.serve(request));
                }
            })
            .map_err(|e| Error::Context(format!("starting the legacy backend's thread: {e}")))?;
        let gone = || Error::Context("the legacy backend's thread stopped".into());
        match init_rx.recv() {
            Ok(Ok(info)) => Ok(LegacyRenderer {
                requests: Some(requests),
                worker: Some(worker),
                info,
            }),
            Ok(Err(e)) => {
                let _ = worker.join();
                Err(e)
            }
            Err(_) => {
                let _ = worker.join();
                Err(gone())
            }
        }
    }

    /// The driver's vendor, renderer and version strings (the version names the profile).
    pub(crate) fn info(&self) -> &GlInfo {
        &self.info
    }

    fn ask(&self, request: Request) -> Result<Reply> {
        let gone = || Error::Context("the legacy backend's thread stopped".into());
        let (tx, rx) = mpsc::channel();
        self.requests
            .as_ref()
            .ok_or_else(gone)?
            .send((request, tx))
            .map_err(|_| gone())?;
        rx.recv().map_err(|_| gone())?
    }

    /// Renders `scene` through the fixed-function pipeline to an 8-bit image, top row first.
    pub(crate) fn render(&self, scene: &LoadedScene) -> Result<image::RgbaImage> {
        check_scene(scene)?;
        match self.ask(Request::Render(Box::new(scene.clone())))? {
            Reply::Image(image) => Ok(image),
            Reply::Times(_) => Err(Error::Gl("the legacy backend answered out of turn".into())),
        }
    }

    /// Uploads `scene` once, draws `warmup` frames, then times `frames` frames, each drawn
    /// and waited for with `glFinish` (wall clock: llvmpipe's timer queries are wrong).
    pub(crate) fn time_frames(
        &self,
        scene: &LoadedScene,
        warmup: usize,
        frames: usize,
    ) -> Result<Vec<Duration>> {
        check_scene(scene)?;
        let request = Request::Time {
            scene: Box::new(scene.clone()),
            warmup,
            frames,
        };
        match self.ask(request)? {
            Reply::Times(t) => Ok(t),
            Reply::Image(_) => Err(Error::Gl("the legacy backend answered out of turn".into())),
        }
    }
}

impl Drop for LegacyRenderer {
    fn drop(&mut self) {
        // Closing the channel ends the worker's loop; it drops its context on its own thread.
        self.requests = None;
        if let Some(worker) = self.worker.take() {
            let _ = worker.join();
        }
    }
}

/// The worker's state: the context and a white texture for untextured objects.
struct Pipeline {
    // Dropped before the context: GL objects first.
    ctx: CompatContext,
}

/// A scene uploaded to the compatibility context.
struct Uploaded {
    framebuffer: Framebuffer,
    objects: Vec<UploadedObject>,
    /// Each distinct image once ([`crate::gl::TextureSet`]).
    textures: Vec<Texture>,
    lights: Vec<FixedFunctionLight>,
    model: FixedFunctionModel,
    view: [f32; 16],
    projection: [f32; 16],
    shade: ShadeModel,
    state: FrameState,
}

struct UploadedObject {
    mesh: LegacyMesh,
    /// The object's texture in [`Uploaded::textures`].
    texture: Option<usize>,
    modelview: [f32; 16],
    front: FaceMaterial,
    back: FaceMaterial,
    /// Drawn with back faces culled ([`crate::scene::skip::cull_decisions`]).
    cull: bool,
    /// A point cloud without normals: drawn with `GL_LIGHTING` off, in its vertex
    /// colours or the material's diffuse colour (`glColor`).
    unlit: bool,
    /// The alpha test's cutoff for a cut-out object.
    alpha_cutoff: Option<f32>,
}

impl Pipeline {
    fn new(device: &DeviceSelector) -> Result<Self> {
        Ok(Pipeline {
            ctx: CompatContext::new(device)?,
        })
    }

    fn serve(&self, request: Request) -> Result<Reply> {
        match request {
            Request::Render(scene) => {
                let up = self.upload(&scene)?;
                self.draw(&up)?;
                Ok(Reply::Image(up.framebuffer.read_rgba8()?))
            }
            Request::Time {
                scene,
                warmup,
                frames,
            } => {
                let up = self.upload(&scene)?;
                for _ in 0..warmup {
                    self.draw(&up)?;
                    crate::gl::finish(self.ctx.gl());
                }
                let mut times = Vec::with_capacity(frames);
                for _ in 0..frames {
                    let start = Instant::now();
                    self.draw(&up)?;
                    crate::gl::finish(self.ctx.gl());
                    times.push(start.elapsed());
                }
                Ok(Reply::Times(times))
            }
        }
    }

    fn upload(&self, scene: &LoadedScene) -> Result<Uploaded> {
        let s = &scene.scene;
        let gl = self.ctx.gl();
        let max = self.ctx.fixed().max_lights() as usize;
        if s.lights.len() > max {
            return Err(Error::refused(
                "light",
                Refusal::DriverLightCount {
                    lights: s.lights.len(),
                    max,
                },
            ));
        }
        let frame = FrameUniforms::new(s);
        let framebuffer =
            Framebuffer::new(gl, s.output.width, s.output.height, ColorFormat::Rgba8)?;
        // Back faces culled and objects drawn in the order the other backends take with
        // the default skips (depth ties go to the object drawn first).
        let skips = crate::scene::skip::Skips::default();
        let culled = crate::scene::skip::cull_decisions(scene, &skips, &frame);
        let mut objects = Vec::with_capacity(scene.objects.len());
        let mut textures = crate::gl::TextureSet::default();
        for i in crate::scene::skip::draw_order(scene, &skips, &frame) {
            let (object, cull) = (&scene.objects[i], culled[i]);
            let texture = object
                .texture
                .as_ref()
                .map(|t| textures.index_of(gl, t))
                .transpose()?;
            objects.push(UploadedObject {
                mesh: LegacyMesh::new(gl, &object.mesh)?,
                texture,
                modelview: FixedFunctionMatrices::new(&frame, &frame.model(&object.model))
                    .modelview,
                front: object.material.front(),
                back: object.material.back,
                cull,
                unlit: object.mesh.unlit_points(),
                alpha_cutoff: object.alpha_cutoff,
            });
        }
        let matrices = FixedFunctionMatrices::new(&frame, &glam::DMat4::IDENTITY);
        Ok(Uploaded {
            framebuffer,
            objects,
            textures: textures.into_textures(),
            lights: FixedFunctionLight::all(&frame),
            model: FixedFunctionModel::new(&s.lighting),
            view: matrices.modelview,
            projection: matrices.projection,
            shade: match s.render.shading {
                ShadingModel::Flat => ShadeModel::Flat,
                _ => ShadeModel::Smooth,
            },
            state: FrameState {
                clear_color: s.output.background,
                cull_back_faces: false,
                point_size: s.render.point_size.0,
            },
        })
    }

    fn draw(&self, up: &Uploaded) -> Result<()> {
        let gl = self.ctx.gl();
        let ff = self.ctx.fixed();
        up.framebuffer.bind();
        up.state.begin(gl);
        ff.load_matrix(MatrixMode::Projection, &up.projection);
        // Lights are specified with the view matrix loaded: OpenGL transforms positions by
        // the modelview (and spot directions by its upper 3x3) into eye space.
        ff.load_matrix(MatrixMode::ModelView, &up.view);
        let rgba = |c: [f32; 3]| [c[0], c[1], c[2], 1.0];
        for i in 0..ff.max_lights() {
            match up.lights.get(i as usize) {
                Some(l) => {
                    ff.light_position(i, l.world_position)?;
                    ff.light_colour(i, Colour::Ambient, rgba(l.ambient))?;
                    ff.light_colour(i, Colour::Diffuse, rgba(l.diffuse))?;
                    ff.light_colour(i, Colour::Specular, rgba(l.specular))?;
                    ff.light_attenuation(i, l.attenuation)?;
                    ff.light_spot(i, l.world_spot_direction, l.spot_exponent, l.spot_cutoff)?;
                    ff.enable_light(i, true)?;
                }
                None => ff.enable_light(i, false)?,
            }
        }
        let m = &up.model;
        ff.light_model_ambient(rgba(m.global_ambient));
        ff.light_model_local_viewer(m.local_viewer);
        ff.light_model_two_side(m.two_sided);
        ff.light_model_separate_specular(m.separate_specular);
        ff.shade_model(up.shade);
        ff.point_sprites();
        ff.normals(match m.normals {
            NormalMode::None => NormalHandling::None,
            NormalMode::Rescale => NormalHandling::Rescale,
            NormalMode::Normalize => NormalHandling::Normalize,
        });
        self.ctx.check_error("setting the fixed-function lights")?;
        for object in &up.objects {
            crate::gl::set_back_face_culling(gl, object.cull);
            ff.alpha_test(object.alpha_cutoff);
            ff.light_model_two_side(m.two_sided || object.alpha_cutoff.is_some());
            ff.load_matrix(MatrixMode::ModelView, &object.modelview);
            for (face, mat) in [(Face::Front, &object.front), (Face::Back, &object.back)] {
                ff.material(face, Colour::Ambient, rgba(mat.ambient));
                ff.material(face, Colour::Diffuse, rgba(mat.diffuse));
                ff.material(face, Colour::Specular, rgba(mat.specular));
                ff.material(face, Colour::Emission, rgba(mat.emission));
                ff.material_shininess(face, mat.shininess);
            }
            ff.lighting(!object.unlit);
            ff.color(rgba(object.front.diffuse));
            match object.texture {
                Some(t) => {
                    up.textures[t].bind(0);
                    ff.texture_modulate(true);
                }
                None => ff.texture_modulate(false),
            }
            object.mesh.draw(ff);
        }
        self.ctx
            .check_error("drawing with the fixed-function pipeline")
    }
}
