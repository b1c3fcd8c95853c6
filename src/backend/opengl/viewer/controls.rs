//! What the viewer's keys and mouse change, kept apart from the window: the modes, the
//! orbit, the lights and the window size, and the scene and title they give.

use glam::{DVec3, Quat, Vec3};
use winit::keyboard::{Key, KeyCode, NamedKey, PhysicalKey};

use super::orbit::Orbit;
use crate::scene::lighting::{ReflectionModel, ShaderSet, ShadingModel};
use crate::scene::load::LoadedScene;
use crate::scene::{Light, LightSource, RenderOptions, Scene};

/// The shininess keys stay within this range (each press doubles or halves it).
pub(crate) const SHININESS_RANGE: (f32, f32) = (1.0, 4096.0);

/// The three terms of the Blinn-Phong sum, as the A, D and H keys switch them.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Term {
    /// A: `K_amb M_amb I_amb`.
    Ambient,
    /// D: `K_dif M_dif I_dif`.
    Diffuse,
    /// H: `K_spec M_spec I_spec` (the highlight).
    Specular,
}

impl Term {
    const ALL: [Term; 3] = [Term::Ambient, Term::Diffuse, Term::Specular];

    fn name(self) -> &'static str {
        match self {
            Term::Ambient => "ambient",
            Term::Diffuse => "diffuse",
            Term::Specular => "specular",
        }
    }
}

/// How far one arrow key press moves the light, in radians (10 degrees).
pub(crate) const LIGHT_STEP: f32 = 10.0 * std::f32::consts::PI / 180.0;

/// How fast auto-rotation turns the camera, in radians per second (a turn in 12 s).
pub(crate) const AUTO_ROTATE_SPEED: f32 = std::f32::consts::TAU / 12.0;

/// The light never comes closer than this to the up axis through the target (radians).
const LIGHT_POLE_MARGIN: f32 = 5.0 * std::f32::consts::PI / 180.0;

/// One thing a key asks for.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Action {
    /// 1, 2, 3: flat, Gouraud, Phong shading.
    Shading(ShadingModel),
    /// B: Blinn-Phong <-> Phong reflection.
    ToggleReflection,
    /// T: the next shader set the scene's lights allow.
    CycleShaders,
    /// Arrow keys: turn the lights about the up axis (`yaw`) or raise them (`pitch`).
    MoveLight {
        /// Radians about the camera's up axis through the target.
        yaw: f32,
        /// Radians of elevation, towards up when positive.
        pitch: f32,
    },
    /// A, D, H: the ambient, diffuse or specular term off or on again.
    ToggleTerm(Term),
    /// +/= doubles the shininess, - halves it.
    Shininess {
        /// Doubles when true, halves when false.
        up: bool,
    },
    /// R: auto-rotation on or off.
    ToggleAutoRotate,
    /// S: save a screenshot.
    Screenshot,
    /// Esc: quit.
    Quit,
}

/// The action of a key press, if the key has one. Letters go by the character they type
/// (any layout); digits also by their key position, so 1/2/3 work where they need Shift.
pub(crate) fn action_for_key(logical: &Key, physical: PhysicalKey) -> Option<Action> {
    let by_char = match logical {
        Key::Named(NamedKey::Escape) => Some(Action::Quit),
        Key::Named(NamedKey::ArrowLeft) => Some(Action::MoveLight {
            yaw: -LIGHT_STEP,
            pitch: 0.0,
        }),
        Key::Named(NamedKey::ArrowRight) => Some(Action::MoveLight {
            yaw: LIGHT_STEP,
            pitch: 0.0,
        }),
        Key::Named(NamedKey::ArrowUp) => Some(Action::MoveLight {
            yaw: 0.0,
            pitch: LIGHT_STEP,
        }),
        Key::Named(NamedKey::ArrowDown) => Some(Action::MoveLight {
            yaw: 0.0,
            pitch: -LIGHT_STEP,
        }),
        Key::Character(c) => match c.to_lowercase().as_str() {
            "1" => Some(Action::Shading(ShadingModel::Flat)),
            "2" => Some(Action::Shading(ShadingModel::Gouraud)),
            "3" => Some(Action::Shading(ShadingModel::Phong)),
            "b" => Some(Action::ToggleReflection),
            "t" => Some(Action::CycleShaders),
            "r" => Some(Action::ToggleAutoRotate),
            "s" => Some(Action::Screenshot),
            "a" => Some(Action::ToggleTerm(Term::Ambient)),
            "d" => Some(Action::ToggleTerm(Term::Diffuse)),
            "h" => Some(Action::ToggleTerm(Term::Specular)),
            "+" | "=" => Some(Action::Shininess { up: true }),
            "-" | "_" => Some(Action::Shininess { up: false }),
            _ => None,
        },
        _ => None,
    };
    by_char.or(match physical {
        PhysicalKey::Code(KeyCode::Digit1 | KeyCode::Numpad1) => {
            Some(Action::Shading(ShadingModel::Flat))
        }
        PhysicalKey::Code(KeyCode::Digit2 | KeyCode::Numpad2) => {
            Some(Action::Shading(ShadingModel::Gouraud))
        }
        PhysicalKey::Code(KeyCode::Digit3 | KeyCode::Numpad3) => {
            Some(Action::Shading(ShadingModel::Phong))
        }
        PhysicalKey::Code(KeyCode::NumpadAdd) => Some(Action::Shininess { up: true }),
        PhysicalKey::Code(KeyCode::NumpadSubtract) => Some(Action::Shininess { up: false }),
        _ => None,
    })
}

/// Everything the user can change, on top of the scene it started from.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct ViewState {
    /// Shading, reflection, shader set (and the scene's flat method).
    pub render: RenderOptions,
    /// The scene's lights, as moved by the arrow keys.
    pub lights: Vec<Light>,
    /// The camera's orbit.
    pub orbit: Orbit,
    /// The window's inner size in pixels: the image size.
    pub size: (u32, u32),
    /// Whether the camera orbits by itself.
    pub auto_rotate: bool,
    /// Which of the ambient, diffuse and specular terms are lit. A term is switched off by
    /// zeroing the lights' intensity for it (`K_amb`, `K_dif` or `K_spec`: the sum without
    /// that term), so it works on every shader set.
    pub terms: [bool; 3],
    /// The shininess shown in the title: the first object's until a key changes it.
    pub shininess: f32,
    /// Whether a key changed the shininess: then every object gets it.
    pub shininess_set: bool,
    /// Each loaded object's own shininess (front, back), given back while no key has set
    /// one (a refused change goes back to a state without it).
    pub loaded_shininess: Vec<(f32, f32)>,
    /// A message for the title (why a key did nothing, the last screenshot, an error).
    pub note: Option<String>,
}

impl ViewState {
    /// The state that shows `scene` as it is.
    pub(crate) fn new(scene: &Scene) -> Self {
        ViewState {
            render: scene.render,
            lights: scene.lights.clone(),
            orbit: Orbit::from_camera(&scene.camera),
            size: (scene.output.width, scene.output.height),
            auto_rotate: false,
            terms: [true; 3],
            shininess: crate::scene::load::ResolvedMaterial::default().shininess,
            shininess_set: false,
            loaded_shininess: Vec::new(),
            note: None,
        }
    }

    /// The state that shows the loaded scene as it is: the shown shininess is its first
    /// object's.
    pub(crate) fn for_loaded(loaded: &LoadedScene) -> Self {
        let mut state = ViewState::new(&loaded.scene);
        if let Some(o) = loaded.objects.first() {
            state.shininess = o.material.shininess;
        }
        state.loaded_shininess = loaded
            .objects
            .iter()
            .map(|o| (o.material.shininess, o.material.back.shininess))
            .collect();
        state
    }

    /// Carries out `action` (all but [`Action::Screenshot`] and [`Action::Quit`], which the
    /// window does). Returns whether the image changes.
    pub(crate) fn apply(&mut self, action: Action) -> bool {
        self.note = None;
        match action {
            Action::Shading(s) => {
                let changed = self.render.shading != s;
                self.render.shading = s;
                changed
            }
            Action::ToggleReflection => {
                self.render.reflection = match self.render.reflection {
                    ReflectionModel::Phong => ReflectionModel::BlinnPhong,
                    ReflectionModel::BlinnPhong => ReflectionModel::Phong,
                };
                true
            }
            Action::CycleShaders => self.cycle_shaders(),
            Action::MoveLight { yaw, pitch } => {
                let (target, up) = (self.orbit.target(), self.orbit.up());
                for light in &mut self.lights {
                    rotate_light(light, target, up, yaw, pitch);
                }
                true
            }
            Action::ToggleTerm(term) => {
                let on = &mut self.terms[term as usize];
                *on = !*on;
                true
            }
            Action::Shininess { up } => {
                let (lo, hi) = SHININESS_RANGE;
                let next = if up {
                    self.shininess * 2.0
                } else {
                    self.shininess / 2.0
                };
                let next = next.clamp(lo, hi);
                let changed = next != self.shininess || !self.shininess_set;
                self.shininess = next;
                self.shininess_set = true;
                changed
            }
            Action::ToggleAutoRotate => {
                self.auto_rotate = !self.auto_rotate;
                false
            }
            Action::Screenshot | Action::Quit => false,
        }
    }

    fn cycle_shaders(&mut self) -> bool {
        const ORDER: [ShaderSet; 3] = [
            ShaderSet::Corrected,
            ShaderSet::Tutorial,
            ShaderSet::FixedFunction,
        ];
        let at = ORDER
            .iter()
            .position(|s| *s == self.render.shaders)
            .unwrap_or(0);
        let mut skipped = Vec::new();
        for k in 1..ORDER.len() {
            let next = ORDER[(at + k) % ORDER.len()];
            match self.refusal(next) {
                None => {
                    self.render.shaders = next;
                    self.note = (!skipped.is_empty()).then(|| skipped.join("; "));
                    return true;
                }
                Some(why) => skipped.push(format!("{next} shaders skipped: {why}")),
            }
        }
        self.note = Some(skipped.join("; "));
        false
    }

    /// Why `set` cannot draw this state, where the controls can tell (the renderer's own
    /// refusals, such as a shininess over 128 for the fixed-function set, come back from
    /// the upload and restore the last state that worked).
    fn refusal(&self, set: ShaderSet) -> Option<String> {
        let n = self.lights.len();
        match set {
            ShaderSet::Tutorial if n != 1 => {
                Some(format!("they take exactly one light, the scene has {n}"))
            }
            ShaderSet::FixedFunction if self.render.shading == ShadingModel::Phong => Some(
                "the fixed-function pipeline has no per-fragment shading (press 1 or 2)".into(),
            ),
            ShaderSet::FixedFunction if self.render.reflection == ReflectionModel::Phong => Some(
                "the fixed-function pipeline has the Blinn-Phong reflection model only (press B)"
                    .into(),
            ),
            _ => None,
        }
    }

    /// Advances auto-rotation by `seconds`; returns whether it is on.
    pub(crate) fn advance(&mut self, seconds: f32) -> bool {
        if self.auto_rotate {
            self.orbit.rotate(AUTO_ROTATE_SPEED * seconds, 0.0);
        }
        self.auto_rotate
    }

    /// `base` with this state's options, lights, eye and size.
    #[cfg(test)]
    pub(crate) fn scene(&self, base: &Scene) -> Scene {
        let mut scene = base.clone();
        self.write_into(&mut scene);
        scene
    }

    /// Writes this state's options, lights (without the terms switched off), eye and size
    /// into `scene`.
    pub(crate) fn write_into(&self, scene: &mut Scene) {
        scene.render = self.render;
        scene.lights.clone_from(&self.lights);
        for light in &mut scene.lights {
            let [ambient, diffuse, specular] = self.terms;
            for (on, k) in [
                (ambient, &mut light.ambient),
                (diffuse, &mut light.diffuse),
                (specular, &mut light.specular),
            ] {
                if !on {
                    *k = [0.0; 3];
                }
            }
        }
        self.orbit.apply(&mut scene.camera);
        scene.output.width = self.size.0.max(1);
        scene.output.height = self.size.1.max(1);
    }

    /// [`ViewState::write_into`] the loaded scene, and the shininess into every object
    /// once a key has set it.
    pub(crate) fn write_into_loaded(&self, loaded: &mut LoadedScene) {
        self.write_into(&mut loaded.scene);
        for (o, own) in loaded.objects.iter_mut().zip(&self.loaded_shininess) {
            let (front, back) = if self.shininess_set {
                (self.shininess, self.shininess)
            } else {
                *own
            };
            o.material.shininess = front;
            o.material.back.shininess = back;
        }
    }

    /// The lit terms, e.g. `ambient+specular` (`none` when all are off).
    fn terms_shown(&self) -> String {
        let on: Vec<&str> = Term::ALL
            .iter()
            .filter(|t| self.terms[**t as usize])
            .map(|t| t.name())
            .collect();
        if on.is_empty() {
            "none".to_owned()
        } else {
            on.join("+")
        }
    }

    /// The modes part of the window title.
    pub(crate) fn modes(&self) -> String {
        let mut s = format!(
            "{} shading | {} reflection | {} shaders | shininess {} | terms {}",
            self.render.shading,
            self.render.reflection,
            self.render.shaders,
            self.shininess,
            self.terms_shown()
        );
        if self.auto_rotate {
            s.push_str(" | auto-rotate");
        }
        if let Some(note) = &self.note {
            s.push_str(" | ");
            s.push_str(note);
        }
        s
    }

    /// The window title: program, modes, and the last frame time when there is one.
    pub(crate) fn title(&self, frame_ms: Option<f64>) -> String {
        match frame_ms {
            Some(ms) => format!("blinn-phong | {} | frame {ms:.2} ms", self.modes()),
            None => format!("blinn-phong | {}", self.modes()),
        }
    }
}

/// Turns a light about the up axis through `target` by `yaw`, then raises it by `pitch`
/// (radians), stopping short of the axis. A point light moves on its sphere about the
/// target; a directional light's direction turns the same way (the light "moves" as a
/// point light infinitely far away would).
pub(crate) fn rotate_light(light: &mut Light, target: DVec3, up: Vec3, yaw: f32, pitch: f32) {
    match &mut light.source {
        LightSource::Point { position } => {
            let offset = (DVec3::from(*position) - target).as_vec3();
            let turned = rotate_towards_light(offset, up, yaw, pitch).as_dvec3();
            *position = (target + turned).to_array();
        }
        LightSource::Directional { direction } => {
            // Turn the vector *to* the light, so up always raises the light.
            let to_light = -Vec3::from(*direction);
            *direction = (-rotate_towards_light(to_light, up, yaw, pitch)).to_array();
        }
    }
}

fn rotate_towards_light(v: Vec3, up: Vec3, yaw: f32, pitch: f32) -> Vec3 {
    let v = Quat::from_axis_angle(up, yaw) * v;
    if pitch == 0.0 {
        return v;
    }
    let Some(axis) = v.cross(up).try_normalize() else {
        return v;
    };
    let raised = Quat::from_axis_angle(axis, pitch) * v;
    let max_cos = LIGHT_POLE_MARGIN.cos();
    match raised.try_normalize() {
        Some(dir) if dir.dot(up).abs() <= max_cos => raised,
        _ => v,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use winit::keyboard::SmolStr;

    fn bunny() -> Scene {
        Scene::bundled_default()
    }

    fn key(c: &str) -> Key {
        Key::Character(SmolStr::new(c))
    }

    #[test]
    fn keys_map_to_actions() {
        let none = PhysicalKey::Code(KeyCode::KeyZ);
        assert_eq!(
            action_for_key(&key("1"), none),
            Some(Action::Shading(ShadingModel::Flat))
        );
        assert_eq!(
            action_for_key(&key("&"), PhysicalKey::Code(KeyCode::Digit1)),
            Some(Action::Shading(ShadingModel::Flat)),
            "AZERTY's unshifted 1 key"
        );
        assert_eq!(
            action_for_key(&key("B"), none),
            Some(Action::ToggleReflection)
        );
        assert_eq!(action_for_key(&key("s"), none), Some(Action::Screenshot));
        assert_eq!(
            action_for_key(&Key::Named(NamedKey::Escape), none),
            Some(Action::Quit)
        );
        assert_eq!(action_for_key(&key("x"), none), None);
    }

    #[test]
    fn shading_and_reflection_keys_change_the_scene() {
        let base = bunny();
        let mut state = ViewState::new(&base);
        assert_eq!(state.scene(&base), base, "no change until a key");
        assert!(state.apply(Action::Shading(ShadingModel::Flat)));
        assert!(!state.apply(Action::Shading(ShadingModel::Flat)));
        assert!(state.apply(Action::ToggleReflection));
        let scene = state.scene(&base);
        assert_eq!(scene.render.shading, ShadingModel::Flat);
        assert_eq!(scene.render.reflection, ReflectionModel::Phong);
        assert!(
            state
                .title(Some(1.5))
                .contains("flat shading | phong reflection")
        );
        assert!(state.title(Some(1.5)).ends_with("frame 1.50 ms"));
    }

    #[test]
    fn shader_cycle_reaches_the_fixed_function_set_where_it_can_draw() {
        let base = bunny();
        let mut state = ViewState::new(&base);
        assert!(state.apply(Action::Shading(ShadingModel::Gouraud)));
        let mut seen = Vec::new();
        for _ in 0..3 {
            assert!(state.apply(Action::CycleShaders));
            seen.push(state.render.shaders);
        }
        assert_eq!(
            seen,
            [
                ShaderSet::Tutorial,
                ShaderSet::FixedFunction,
                ShaderSet::Corrected
            ]
        );
        // Under Phong shading it is skipped, and the title says why.
        assert!(state.apply(Action::Shading(ShadingModel::Phong)));
        assert!(state.apply(Action::CycleShaders));
        assert!(state.apply(Action::CycleShaders));
        assert_eq!(state.render.shaders, ShaderSet::Corrected);
        assert!(
            state.title(None).contains("fixed-function shaders skipped"),
            "{}",
            state.title(None)
        );
    }

    #[test]
    fn shader_cycle_skips_the_tutorial_set_with_several_lights() {
        let base = bunny();
        let mut state = ViewState::new(&base);
        assert!(state.apply(Action::CycleShaders));
        assert_eq!(state.render.shaders, ShaderSet::Tutorial);
        assert!(state.apply(Action::CycleShaders));
        assert_eq!(state.render.shaders, ShaderSet::Corrected);

        state.lights.push(Light::default());
        assert!(!state.apply(Action::CycleShaders));
        assert_eq!(state.render.shaders, ShaderSet::Corrected);
        let title = state.title(None);
        assert!(
            title.contains("take exactly one light, the scene has 2"),
            "{title}"
        );
        state.apply(Action::ToggleReflection);
        assert!(
            !state.title(None).contains("skipped"),
            "the note goes with the next key"
        );
    }

    #[test]
    fn arrows_turn_a_point_light_about_the_target() {
        let mut light = Light::default();
        let LightSource::Point { position } = light.source else {
            unreachable!()
        };
        let before = DVec3::from(position).as_vec3();
        rotate_light(&mut light, DVec3::ZERO, Vec3::Y, LIGHT_STEP, 0.0);
        let LightSource::Point { position } = light.source else {
            unreachable!()
        };
        let after = DVec3::from(position).as_vec3();
        assert!((after.length() - before.length()).abs() < 1e-5);
        assert!((after.y - before.y).abs() < 1e-5, "yaw keeps the height");
        let flat = |v: Vec3| glam::Vec2::new(v.x, v.z);
        let turned = flat(after).angle_to(flat(before)).abs();
        assert!((turned - LIGHT_STEP).abs() < 1e-4, "{turned}");

        rotate_light(&mut light, DVec3::ZERO, Vec3::Y, 0.0, LIGHT_STEP);
        let LightSource::Point { position } = light.source else {
            unreachable!()
        };
        assert!(position[1] > f64::from(after.y), "up raises the light");
        for _ in 0..40 {
            rotate_light(&mut light, DVec3::ZERO, Vec3::Y, 0.0, LIGHT_STEP);
        }
        let LightSource::Point { position } = light.source else {
            unreachable!()
        };
        let dir = DVec3::from(position).as_vec3().normalize();
        assert!(
            dir.dot(Vec3::Y) <= LIGHT_POLE_MARGIN.cos() + 1e-5,
            "stops short of the pole"
        );
    }

    #[test]
    fn up_raises_a_directional_light() {
        let mut light = Light::directional([0.0, 0.0, -1.0]);
        rotate_light(&mut light, DVec3::ZERO, Vec3::Y, 0.0, LIGHT_STEP);
        let LightSource::Directional { direction } = light.source else {
            unreachable!()
        };
        assert!(
            direction[1] < 0.0,
            "the light is above: it shines downwards"
        );
    }

    #[test]
    fn term_keys_zero_the_lights_intensity_for_their_term() {
        let none = PhysicalKey::Code(KeyCode::KeyZ);
        assert_eq!(
            action_for_key(&key("a"), none),
            Some(Action::ToggleTerm(Term::Ambient))
        );
        assert_eq!(
            action_for_key(&key("D"), none),
            Some(Action::ToggleTerm(Term::Diffuse))
        );
        assert_eq!(
            action_for_key(&key("h"), none),
            Some(Action::ToggleTerm(Term::Specular))
        );
        let base = bunny();
        let mut state = ViewState::new(&base);
        assert!(state.title(None).contains("terms ambient+diffuse+specular"));
        assert!(state.apply(Action::ToggleTerm(Term::Specular)));
        assert!(state.apply(Action::ToggleTerm(Term::Ambient)));
        let scene = state.scene(&base);
        for (l, b) in scene.lights.iter().zip(&base.lights) {
            assert_eq!((l.ambient, l.specular), ([0.0; 3], [0.0; 3]));
            assert_eq!(l.diffuse, b.diffuse);
        }
        assert!(
            state.title(None).ends_with("| terms diffuse"),
            "{}",
            state.title(None)
        );
        assert!(state.apply(Action::ToggleTerm(Term::Diffuse)));
        assert!(state.title(None).contains("terms none"));
        // Back on: the scene's own intensities again.
        for t in Term::ALL {
            state.apply(Action::ToggleTerm(t));
        }
        assert_eq!(state.scene(&base).lights, base.lights);
    }

    #[test]
    fn shininess_keys_double_and_halve_within_the_range() {
        let none = PhysicalKey::Code(KeyCode::KeyZ);
        assert_eq!(
            action_for_key(&key("+"), none),
            Some(Action::Shininess { up: true })
        );
        assert_eq!(
            action_for_key(&key("="), none),
            Some(Action::Shininess { up: true })
        );
        assert_eq!(
            action_for_key(&key("-"), none),
            Some(Action::Shininess { up: false })
        );
        let loaded = LoadedScene::load(bunny()).unwrap();
        let mut state = ViewState::for_loaded(&loaded);
        let own = loaded.objects[0].material.shininess;
        assert!(state.title(None).contains(&format!("shininess {own} |")));
        assert!(state.apply(Action::Shininess { up: true }));
        assert_eq!(state.shininess, own * 2.0);
        assert!(
            state
                .title(None)
                .contains(&format!("shininess {} |", own * 2.0))
        );
        let mut shown = loaded.with_scene(loaded.scene.clone());
        state.write_into_loaded(&mut shown);
        assert!(
            shown
                .objects
                .iter()
                .all(|o| o.material.shininess == own * 2.0)
        );
        for _ in 0..20 {
            state.apply(Action::Shininess { up: false });
        }
        assert_eq!(state.shininess, SHININESS_RANGE.0);
        assert!(!state.apply(Action::Shininess { up: false }));
        for _ in 0..20 {
            state.apply(Action::Shininess { up: true });
        }
        assert_eq!(state.shininess, SHININESS_RANGE.1);
        // A state without a key's shininess gives the objects theirs back.
        ViewState::for_loaded(&loaded).write_into_loaded(&mut shown);
        assert!(shown.objects.iter().all(|o| o.material.shininess == own));
    }

    #[test]
    fn auto_rotation_moves_the_eye_only_when_on() {
        let base = bunny();
        let mut state = ViewState::new(&base);
        assert!(!state.advance(1.0));
        assert_eq!(state.scene(&base).camera, base.camera);
        state.apply(Action::ToggleAutoRotate);
        assert!(state.advance(1.0));
        assert_ne!(state.scene(&base).camera.eye, base.camera.eye);
        assert!(state.title(None).contains("auto-rotate"));
    }
}
