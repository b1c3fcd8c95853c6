//! The orbit camera: yaw and pitch about the scene camera's target, distance by zoom.

use glam::{DVec3, Vec3};

use crate::scene::Camera;

/// The largest elevation above or below the target, in radians (short of the poles, where
/// the look-at basis would flip).
const MAX_PITCH: f32 = 89.0 * std::f32::consts::PI / 180.0;

/// How far zoom goes from the scene's distance, in and out (a factor of 20 each way).
const ZOOM_RANGE: f32 = 20.0;

/// The scene's eye distance and clip planes.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Planes {
    distance: f32,
    near: f32,
    far: f32,
}

/// An eye orbiting a fixed target on a sphere, measured in the scene camera's frame.
///
/// Yaw turns about the camera's `up` (0 is where the scene puts the eye), pitch is the
/// elevation above the plane perpendicular to `up`, and `distance` the sphere's radius.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Orbit {
    /// World space, f64 like the scene's positions (the offsets about it are f32).
    target: DVec3,
    up: Vec3,
    /// Horizontal direction of yaw 0, perpendicular to `up`.
    forward: Vec3,
    /// Horizontal direction of yaw +90 degrees.
    side: Vec3,
    yaw: f32,
    pitch: f32,
    distance: f32,
    min_distance: f32,
    max_distance: f32,
    /// The scene's distance and clip planes, which the planes follow as the eye zooms.
    start: Planes,
    /// The scene's own eye, returned exactly until the orbit first moves (so the first frame
    /// is the image `blinn-phong render` makes).
    initial_eye: Option<DVec3>,
}

impl Orbit {
    /// The orbit through `camera`'s eye about its target.
    pub(crate) fn from_camera(camera: &Camera) -> Self {
        let target = DVec3::from(camera.target);
        let eye = DVec3::from(camera.eye);
        let up = Vec3::from(camera.up).normalize_or(Vec3::Y);
        let offset = (eye - target).as_vec3();
        let distance = offset.length().max(f32::MIN_POSITIVE);
        let dir = offset / distance;
        let pitch = dir.dot(up).clamp(-1.0, 1.0).asin();
        let horizontal = dir - dir.dot(up) * up;
        let forward = horizontal
            .try_normalize()
            .unwrap_or_else(|| up.any_orthonormal_vector());
        let side = up.cross(forward);
        let min_distance = distance / ZOOM_RANGE;
        let max_distance = distance * ZOOM_RANGE;
        Orbit {
            target,
            up,
            forward,
            side,
            yaw: 0.0,
            pitch,
            distance,
            min_distance,
            max_distance,
            start: Planes {
                distance,
                near: camera.near,
                far: camera.far,
            },
            initial_eye: Some(eye),
        }
    }

    /// The eye position now.
    pub(crate) fn eye(&self) -> DVec3 {
        if let Some(eye) = self.initial_eye {
            return eye;
        }
        let (sy, cy) = self.yaw.sin_cos();
        let (sp, cp) = self.pitch.sin_cos();
        let dir = cp * (cy * self.forward + sy * self.side) + sp * self.up;
        self.target + (self.distance * dir).as_dvec3()
    }

    /// The target the eye looks at.
    pub(crate) fn target(&self) -> DVec3 {
        self.target
    }

    /// The camera's (normalized) up direction.
    pub(crate) fn up(&self) -> Vec3 {
        self.up
    }

    /// The distance from the eye to the target.
    #[cfg(test)]
    pub(crate) fn distance(&self) -> f32 {
        self.distance
    }

    /// The elevation in radians.
    #[cfg(test)]
    pub(crate) fn pitch(&self) -> f32 {
        self.pitch
    }

    /// Turns by `yaw` about `up` and tilts by `pitch` (radians); pitch stops short of the poles.
    pub(crate) fn rotate(&mut self, yaw: f32, pitch: f32) {
        if yaw == 0.0 && pitch == 0.0 {
            return;
        }
        self.initial_eye = None;
        self.yaw = (self.yaw + yaw).rem_euclid(std::f32::consts::TAU);
        self.pitch = (self.pitch + pitch).clamp(-MAX_PITCH, MAX_PITCH);
    }

    /// Moves the eye `steps` wheel notches closer (positive) or farther (negative), 10% each,
    /// up to 20 times closer or farther than the scene's eye.
    pub(crate) fn zoom(&mut self, steps: f32) {
        if steps == 0.0 || !steps.is_finite() {
            return;
        }
        self.initial_eye = None;
        self.distance =
            (self.distance * 0.9f32.powf(steps)).clamp(self.min_distance, self.max_distance);
    }

    /// `camera` with the eye on the orbit, and the clip planes moved with the eye: what lay
    /// between them still does, so a fitted camera's tight planes do not clip the model when
    /// the eye zooms. Where the near plane would come closer than 1% of the distance (the eye
    /// inside what was drawn), it stays there, or at the scene's own near plane if that is
    /// closer.
    pub(crate) fn apply(&self, camera: &mut Camera) {
        camera.eye = self.eye().to_array();
        if self.initial_eye.is_some() {
            return;
        }
        let Planes {
            distance,
            near,
            far,
        } = self.start;
        let shift = self.distance - distance;
        camera.near = (near + shift).max((self.distance / 100.0).min(near));
        camera.far = far + shift;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn camera(eye: [f64; 3]) -> Camera {
        Camera {
            eye,
            ..Camera::default()
        }
    }

    fn close(a: DVec3, b: DVec3) -> bool {
        (a - b).length() < 1e-4
    }

    #[test]
    fn starts_exactly_at_the_scene_eye() {
        let cam = camera([0.3, 1.1, 2.7]);
        let orbit = Orbit::from_camera(&cam);
        assert_eq!(orbit.eye().to_array(), cam.eye);
    }

    #[test]
    fn a_full_turn_comes_back_and_keeps_the_distance() {
        let cam = camera([0.3, 1.1, 2.7]);
        let mut orbit = Orbit::from_camera(&cam);
        let d = f64::from(orbit.distance());
        orbit.rotate(std::f32::consts::FRAC_PI_2, 0.0);
        assert!(((orbit.eye() - orbit.target()).length() - d).abs() < 1e-4);
        assert!(!close(orbit.eye(), DVec3::from(cam.eye)));
        for _ in 0..3 {
            orbit.rotate(std::f32::consts::FRAC_PI_2, 0.0);
        }
        assert!(close(orbit.eye(), DVec3::from(cam.eye)), "{}", orbit.eye());
    }

    #[test]
    fn yaw_turns_about_up_and_pitch_stops_short_of_the_pole() {
        let mut orbit = Orbit::from_camera(&camera([0.0, 0.0, 3.0]));
        orbit.rotate(std::f32::consts::FRAC_PI_2, 0.0);
        // Seen with +Y up from +Z, a quarter turn puts the eye on +X.
        assert!(
            close(orbit.eye(), DVec3::new(3.0, 0.0, 0.0)),
            "{}",
            orbit.eye()
        );
        orbit.rotate(0.0, 10.0);
        assert!((orbit.pitch() - MAX_PITCH).abs() < 1e-6);
        let dir = (orbit.eye() - orbit.target()).normalize();
        assert!(dir.dot(DVec3::Y) < 1.0 - 1e-5);
    }

    #[test]
    fn zoom_scales_the_distance_up_to_twenty_times_either_way() {
        let mut orbit = Orbit::from_camera(&camera([0.0, 0.0, 3.0]));
        orbit.zoom(1.0);
        assert!((orbit.distance() - 2.7).abs() < 1e-5);
        orbit.zoom(1000.0);
        assert!((orbit.distance() - 0.15).abs() < 1e-5, "3 / 20");
        orbit.zoom(-1000.0);
        assert!((orbit.distance() - 60.0).abs() < 1e-3, "3 x 20");
        assert!(close(orbit.eye(), DVec3::new(0.0, 0.0, 60.0)));
    }

    /// A fitted camera: a unit sphere at the origin seen from 3 with planes tight about it.
    fn fitted() -> Camera {
        Camera {
            eye: [0.0, 0.0, 3.0],
            near: 1.9,
            far: 4.1,
            ..Camera::default()
        }
    }

    #[test]
    fn a_fitted_camera_zooms_and_its_planes_follow_the_eye() {
        let base = fitted();
        let mut orbit = Orbit::from_camera(&base);
        let mut cam = base.clone();
        orbit.apply(&mut cam);
        assert_eq!(cam, base, "unmoved, the scene's camera exactly");
        for steps in [3.0, -10.0, -20.0] {
            orbit.zoom(steps);
            let mut cam = base.clone();
            orbit.apply(&mut cam);
            let d = orbit.distance();
            assert!((d - 3.0).abs() > 0.5, "zoom moved the eye: {d}");
            // The sphere, from d - 1 to d + 1 along the view, stays between the planes.
            assert!(cam.near > 0.0 && cam.near <= d - 1.0, "{} at {d}", cam.near);
            assert!(cam.far >= d + 1.0, "{} at {d}", cam.far);
        }
        orbit.zoom(1000.0);
        let mut cam = base.clone();
        orbit.apply(&mut cam);
        assert!(cam.near > 0.0 && cam.near < orbit.distance() && cam.far > cam.near);
    }
}
