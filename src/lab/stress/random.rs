//! Randomised scenes within documented ranges: [`random_scene`], a deterministic stream
//! of them for the report ([`random_params`]), and their check ([`check_random`]).

use glam::DVec3;

use super::cases::{MATERIAL, toml_scene};
use super::{
    ACCURACY, BACKGROUND, COMBOS, Sample, background8, count_nonfinite, quantize, render_gl_float,
    set_options, within,
};
use crate::backend::opengl::Renderer;
use crate::backend::reference::{self, LinearImage};
use crate::error::Result;
use crate::lab::compare::{CompareOptions, compare};
use crate::scene::lighting::ShaderSet;
use crate::scene::load::LoadedScene;

/// The parameters of one randomised scene; [`random_scene`] documents the ranges.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct RandomParams {
    /// 0 sphere, 1 cube, 2 torus, 3 bunny.
    pub shape: u8,
    /// Per-axis scale, each in `[1e-3, 1e3]`, applied to a unit object; [`random_scene`]
    /// raises the smaller ones to at least 1/100 of the largest (see [`MAX_ANISOTROPY`]).
    /// The camera is placed to see the result.
    pub scale: [f32; 3],
    /// Rotation in degrees, each in `[-180, 180]`.
    pub rotate_deg: [f32; 3],
    /// Light position on a sphere of radius `light_distance` around the object: azimuth
    /// and elevation in degrees.
    pub light_dir_deg: [f32; 2],
    /// Light distance in object radii, in `[1.5, 100]`; `None` for a directional light.
    pub light_distance: Option<f32>,
    /// Camera direction: azimuth and elevation in degrees (elevation in `[-80, 80]`).
    pub camera_dir_deg: [f32; 2],
    /// Camera distance in units of the object's bounding radius, in `[2, 20]`.
    pub camera_distance: f32,
    /// Shininess in `[0, 1e4]`.
    pub shininess: f32,
    /// Shading / reflection combination, an index into [`COMBOS`].
    pub combo: u8,
}

/// The largest ratio of a random scene's largest to smallest scale. A closed surface
/// flattened further has its two sides within a few steps of the 24-bit depth buffer
/// (near = distance / 100): they z-fight, and GL (f32 depth) and the reference (f64) break
/// the ties differently, by up to the full contrast of the two sides (measured: 193 LSB on
/// 18 pixels of a torus scaled [243, 0.008, 3]). That is depth precision, not lighting,
/// and is left out of the random scenes.
pub(crate) const MAX_ANISOTROPY: f32 = 100.0;

/// The ranges the randomised scenes are drawn from, as documented in STABILITY.md.
pub(crate) const RANDOM_RANGES: &str = "shape sphere / cube / torus / bunny; per-axis scale \
    log-uniform in [1e-3, 1e3], the smaller ones raised to 1/100 of the largest (flatter \
    closed surfaces z-fight); rotation in [-180, 180] degrees per axis; a point light at \
    1.5 to 100 bounding radii in any direction, or a directional light; camera at 2 to 20 \
    bounding radii, elevation within 80 degrees, near = distance / 100, far = distance * 10; \
    shininess in [0, 1e4]; any of the 8 shading / reflection combinations";

/// Builds a randomised scene: the object at the origin, its bounding radius `R` (the
/// largest scaled extent), the camera at `camera_distance * R` from the origin looking at
/// it, the light at `light_distance * R`.
pub(crate) fn random_scene(p: &RandomParams) -> Result<LoadedScene> {
    let object = match p.shape % 4 {
        0 => "primitive = \"sphere\"\nsegments = 24\nrings = 12",
        1 => "primitive = \"cube\"",
        2 => "primitive = \"torus\"\nsegments = 24\nrings = 12",
        _ => "primitive = \"bunny\"",
    };
    let extent = match p.shape % 4 {
        1 => 3f64.sqrt(),
        2 => 1.35,
        _ => 1.0,
    };
    let largest = p.scale.iter().copied().fold(0.0f32, f32::max);
    let scale = p.scale.map(|s| s.max(largest / MAX_ANISOTROPY));
    let radius = f64::from(largest) * extent;
    let dir = |[az, el]: [f32; 2]| {
        let (az, el) = (f64::from(az).to_radians(), f64::from(el).to_radians());
        DVec3::new(el.cos() * az.sin(), el.sin(), el.cos() * az.cos())
    };
    let eye = dir(p.camera_dir_deg) * f64::from(p.camera_distance) * radius;
    let distance = eye.length();
    let light = match p.light_distance {
        Some(d) => {
            let pos = dir(p.light_dir_deg) * f64::from(d) * radius;
            format!(
                "position = [{:?}, {:?}, {:?}]",
                pos.x as f32, pos.y as f32, pos.z as f32
            )
        }
        None => {
            let d = -dir(p.light_dir_deg);
            format!(
                "type = \"directional\"\ndirection = [{:?}, {:?}, {:?}]",
                d.x as f32, d.y as f32, d.z as f32
            )
        }
    };
    let camera = format!(
        "eye = [{:?}, {:?}, {:?}]\nnear = {:?}\nfar = {:?}",
        eye.x as f32,
        eye.y as f32,
        eye.z as f32,
        (distance / 100.0) as f32,
        (distance * 10.0) as f32
    );
    let [sx, sy, sz] = scale;
    let [rx, ry, rz] = p.rotate_deg;
    let mut scene = toml_scene(
        &camera,
        &light,
        &format!(
            "{object}\nscale = [{sx:?}, {sy:?}, {sz:?}]\nrotate_deg = [{rx:?}, {ry:?}, {rz:?}]\n\
             {MATERIAL}shininess = {:?}\n",
            p.shininess
        ),
    )?;
    set_options(
        &mut scene,
        ShaderSet::Corrected,
        COMBOS[usize::from(p.combo) % COMBOS.len()],
    );
    Ok(scene)
}

/// A deterministic stream of [`RandomParams`] (xorshift64*), for the report.
pub(crate) fn random_params(seed: u64, count: usize) -> Vec<RandomParams> {
    let mut state = seed.max(1);
    let mut next = move || {
        state ^= state >> 12;
        state ^= state << 25;
        state ^= state >> 27;
        (state.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64
    };
    (0..count)
        .map(|_| {
            let mut uniform = |lo: f64, hi: f64| (lo + (hi - lo) * next()) as f32;
            let shape = (uniform(0.0, 4.0) as u8).min(3);
            let scale = [0; 3].map(|_| 10f32.powf(uniform(-3.0, 3.0)));
            let rotate_deg = [0; 3].map(|_| uniform(-180.0, 180.0));
            let light_dir_deg = [uniform(-180.0, 180.0), uniform(-90.0, 90.0)];
            let directional = uniform(0.0, 1.0) < 0.25;
            let light_distance = uniform(1.5, 100.0);
            let camera_dir_deg = [uniform(-180.0, 180.0), uniform(-80.0, 80.0)];
            let camera_distance = uniform(2.0, 20.0);
            let shininess = if uniform(0.0, 1.0) < 0.2 {
                0.0
            } else {
                10f32.powf(uniform(-3.0, 4.0))
            };
            let combo = (uniform(0.0, 8.0) as u8).min(7);
            RandomParams {
                shape,
                scale,
                rotate_deg,
                light_dir_deg,
                light_distance: (!directional).then_some(light_distance),
                camera_dir_deg,
                camera_distance,
                shininess,
                combo,
            }
        })
        .collect()
}

/// At most this many silhouette pixels of a random scene may differ by more than 2 LSB.
///
/// With culling off (the renderer draws both sides), a closed mesh's front and back
/// triangles meet at its silhouette with equal depth: a pixel centre within a depth step of
/// the edge goes to whichever triangle the depth rounding favours, and GL's f32 depth and
/// the reference's f64 depth round differently. Measured: 8 of 6000 random scenes, one
/// pixel each, up to 183 LSB (a lit front face against an unlit back face); everywhere
/// else the accuracy bound held (at most 1 LSB).
pub(crate) const RANDOM_SILHOUETTE_TIES: usize = 2;

/// Pixels covered by both images with an uncovered 4-neighbour in the reference (the
/// silhouette), row-major.
pub(crate) fn silhouette_mask(reference: &LinearImage, gl: &[[f32; 4]]) -> Vec<bool> {
    let (w, h) = (reference.width as i64, reference.height as i64);
    let bg = BACKGROUND;
    (0..w * h)
        .map(|k| {
            let (x, y) = (k % w, k / w);
            let gl_covered = gl.get(k as usize).is_some_and(|p| [p[0], p[1], p[2]] != bg);
            let edge = [(0, 1), (0, -1), (1, 0), (-1, 0)].iter().any(|(dx, dy)| {
                let (nx, ny) = (x + dx, y + dy);
                (0..w).contains(&nx)
                    && (0..h).contains(&ny)
                    && !reference.covered[(ny * w + nx) as usize]
            });
            reference.covered[k as usize] && gl_covered && edge
        })
        .collect()
}

/// Renders one randomised scene (corrected set) on both backends and checks it: no NaN or
/// Inf, GL within [`ACCURACY`] of the reference off the silhouette, and at most
/// [`RANDOM_SILHOUETTE_TIES`] silhouette pixels more than 2 LSB off.
///
/// Both backends render with the renderer's current skips: the reference culls the back
/// faces GL culls ([`crate::scene::skip::culls_back_faces`]), and with
/// [`crate::scene::skip::Skips::NONE`] both draw every triangle on both sides.
pub(crate) fn check_random(renderer: &mut Renderer, p: &RandomParams) -> Result<Sample> {
    let scene = random_scene(p)?;
    let gl = render_gl_float(renderer, &scene)?;
    let reference = reference::render_linear_with(&scene, &renderer.skips())?;
    let (w, h) = (reference.width, reference.height);
    let mask = silhouette_mask(&reference, &gl);
    let (gl8, ref8) = (quantize(&gl, w, h), reference.to_rgba8());
    let metrics = compare(
        &gl8,
        &ref8,
        &CompareOptions {
            background: Some(background8()),
            mask: Some(&mask),
        },
    )?;
    let ties = gl8
        .pixels()
        .zip(ref8.pixels())
        .zip(&mask)
        .filter(|((a, b), m)| **m && (0..3).any(|c| a[c].abs_diff(b[c]) > 2))
        .count();
    let gl_nonfinite = count_nonfinite(&gl);
    let reference_nonfinite = reference.nonfinite_count();
    let mut failures = Vec::new();
    let reference_failed = reference_nonfinite > 0;
    if gl_nonfinite > 0 {
        failures.push(format!(
            "{gl_nonfinite} NaN/Inf channels in the GL framebuffer"
        ));
    }
    if reference_nonfinite > 0 {
        failures.push(format!(
            "{reference_nonfinite} NaN/Inf channels in the reference"
        ));
    }
    if let Err(e) = within(&metrics, &ACCURACY) {
        failures.push(format!("GL vs reference off the silhouette: {e}"));
    }
    if ties > RANDOM_SILHOUETTE_TIES {
        failures.push(format!(
            "{ties} silhouette pixels more than 2 LSB off (bound {RANDOM_SILHOUETTE_TIES})"
        ));
    }
    Ok(Sample {
        case: "random",
        set: ShaderSet::Corrected,
        combo: COMBOS[usize::from(p.combo) % COMBOS.len()],
        gl_nonfinite,
        reference_nonfinite,
        metrics,
        covered: reference.covered_count(),
        silhouette_ties: ties,
        defined: true,
        failures,
        reference_failed,
        refused: None,
    })
}
