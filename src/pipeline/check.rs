//! What a shader set refuses to draw, named by the scene key that asks for it: the one check
//! every backend calls before drawing ([`check`]), and the scene-level part the command line
//! runs right after loading a scene file ([`check_scene`]).

use super::{LightCount, corrected, fixed_function, tutorial};
use crate::error::{Error, Refusal, Result};
use crate::scene::lighting::{ShaderSet, Terms};
use crate::scene::load::{LoadedObject, LoadedScene};
use crate::scene::{NormalMode, Scene};

/// The one check every backend calls before drawing: refuses, naming the key, what `set`
/// cannot draw of `scene` ([`check_scene`]), and the loaded values it cannot take (the
/// fixed-function set's limits on MTL shininess, a cut-out texture on the tutorial set).
pub(crate) fn check(scene: &LoadedScene, set: ShaderSet) -> Result<()> {
    if set != ShaderSet::Corrected
        && let Some(i) = scene.objects.iter().position(|o| o.mesh.unlit_points())
    {
        return Err(Error::refused(
            format!("object[{}]", scene.objects[i].source),
            Refusal::UnlitPoints { set },
        ));
    }
    check_lights_and_state(scene, set)
}

/// [`check`] but for point clouds without normals: what the legacy backend, which draws
/// those unlit itself, asks of the fixed-function set.
pub(crate) fn check_lights_and_state(scene: &LoadedScene, set: ShaderSet) -> Result<()> {
    check_scene(&scene.scene, set)?;
    match set {
        ShaderSet::FixedFunction => fixed_function::check_loaded(scene),
        // Its shaders are the tutorial's, with no alpha test and no emission term.
        ShaderSet::Tutorial => {
            check_no_cutout(scene, "the tutorial shader set")?;
            check_no_emission(scene, set)
        }
        ShaderSet::Corrected => Ok(()),
    }
}

/// Refuses, naming the first such object, a cut-out object ([`LoadedObject::alpha_cutoff`](crate::scene::load::LoadedObject::alpha_cutoff))
/// where `by` has no alpha test.
pub(crate) fn check_no_cutout(scene: &LoadedScene, by: &'static str) -> Result<()> {
    refuse_material(scene, |o| o.alpha_cutoff.is_some(), Refusal::CutOut { by })
}

/// Refuses with `refusal`, naming its material, the first object `drawn_wrongly` holds for.
fn refuse_material(
    scene: &LoadedScene,
    drawn_wrongly: impl Fn(&LoadedObject) -> bool,
    refusal: Refusal,
) -> Result<()> {
    match scene.objects.iter().find(|o| drawn_wrongly(o)) {
        Some(o) => Err(Error::refused(format!("{}: material", o.label), refusal)),
        None => Ok(()),
    }
}

/// Refuses, naming the first such object, a material whose emission comes from the model
/// file (glTF `emissiveFactor`, MTL `Ke`) where `set` has no emission term; the scene
/// file's own `emission` is refused by [`check_scene`], naming its key.
fn check_no_emission(scene: &LoadedScene, set: ShaderSet) -> Result<()> {
    let emissive = |o: &LoadedObject| o.material.emission != [0.0; 3];
    refuse_material(scene, emissive, Refusal::Emission { set })
}

/// Refuses, naming the key, what `set` cannot draw of the scene description: its light
/// count and the fixed-function state it cannot honour, or for the fixed-function set, a
/// value outside the pipeline's limits. The CLI calls it right after loading a scene file
/// so that the message names the file; [`check`] calls it again on what is drawn.
pub(crate) fn check_scene(scene: &Scene, set: ShaderSet) -> Result<()> {
    LightCount::new(scene.lights.len())?;
    let terms = scene.render.terms;
    if terms != Terms::All && set != ShaderSet::Tutorial {
        return Err(Error::refused(
            "render.terms",
            Refusal::Terms { set, terms },
        ));
    }
    if !scene.render.specular_guard && set != ShaderSet::Tutorial {
        return Err(Error::refused(
            "render.specular_guard",
            Refusal::SpecularGuard { set },
        ));
    }
    match set {
        ShaderSet::Tutorial => tutorial::check(scene),
        ShaderSet::Corrected => corrected::check(scene),
        ShaderSet::FixedFunction => fixed_function::check(scene),
    }
}

/// The fixed-function state neither the tutorial nor the corrected set can honour, in the
/// order it is checked (the tutorial set refuses the lights' falloff and emission too,
/// [`check_falloff_and_emission`]); `separate_specular` is the one value of
/// `lighting.separate_specular` the set refuses, with its reason.
pub(super) fn check_light_model(
    scene: &Scene,
    set: ShaderSet,
    separate_specular: (bool, Refusal),
) -> Result<()> {
    let l = &scene.lighting;
    if l.global_ambient.is_some_and(|a| a != [0.0; 3]) {
        return Err(Error::refused(
            "lighting.global_ambient",
            Refusal::GlobalAmbient { set },
        ));
    }
    if l.local_viewer == Some(false) {
        return Err(Error::refused(
            "lighting.local_viewer",
            Refusal::InfiniteViewer { set },
        ));
    }
    if l.two_sided {
        return Err(Error::refused(
            "lighting.two_sided",
            Refusal::TwoSided { set },
        ));
    }
    let (refused, why) = separate_specular;
    if l.separate_specular == Some(refused) {
        return Err(Error::refused("lighting.separate_specular", why));
    }
    if let Some(mode) = l.normals
        && mode != NormalMode::Normalize
    {
        return Err(Error::refused(
            "lighting.normals",
            Refusal::NormalMode {
                set,
                mode: mode.name(),
            },
        ));
    }
    Ok(())
}

/// Refuses a light with distance attenuation or a spot cone, and an emissive material
/// (`[object.material] emission`), which `set` (the tutorial's) does not draw.
pub(super) fn check_falloff_and_emission(scene: &Scene, set: ShaderSet) -> Result<()> {
    for (i, p) in scene.lights.iter().enumerate() {
        if p.is_attenuated() {
            return Err(Error::refused(
                format!("light[{i}].attenuation"),
                Refusal::Attenuation { set },
            ));
        }
        if p.is_spot() {
            return Err(Error::refused(
                format!("light[{i}].spot_cutoff_deg"),
                Refusal::Spot { set },
            ));
        }
    }
    for (i, object) in scene.objects.iter().enumerate() {
        if object.material.emission.is_some_and(|e| e != [0.0; 3]) {
            return Err(Error::refused(
                format!("object[{i}].material.emission"),
                Refusal::Emission { set },
            ));
        }
    }
    Ok(())
}
