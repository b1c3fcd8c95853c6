//! An independent camera model in f64, and rays meeting exact shapes.

use crate::scene::Scene;
use glam::{DVec2, DVec3};

/// The scene camera rebuilt in f64 from its written-out definition (right-handed look-at,
/// OpenGL perspective, viewport over the whole image), independently of the crate's
/// matrices. Image coordinates are continuous: x to the right from the left edge, y down
/// from the top edge, in pixels; pixel (i, j) (column i, row j, top row first) covers
/// [i, i+1) x [j, j+1) and its centre is (i + 0.5, j + 0.5).
#[derive(Clone, Copy, Debug)]
pub struct Camera {
    /// Eye position.
    pub eye: DVec3,
    /// Unit view direction (towards the target).
    pub forward: DVec3,
    /// Unit right vector, `forward x up`, normalized.
    pub right: DVec3,
    /// Unit true up, `right x forward`.
    pub up: DVec3,
    /// `tan(fovy / 2)`.
    pub tan_half: f64,
    /// `width / height`.
    pub aspect: f64,
    /// Image width in pixels.
    pub width: f64,
    /// Image height in pixels.
    pub height: f64,
}

fn d3(v: [f32; 3]) -> DVec3 {
    DVec3::new(v[0].into(), v[1].into(), v[2].into())
}

impl Camera {
    /// The camera of `scene`, from the same f32 values the GPU gets.
    pub fn of(scene: &Scene) -> Self {
        let c = &scene.camera;
        let eye = DVec3::from(c.eye);
        let forward = (DVec3::from(c.target) - eye).normalize();
        let right = forward.cross(d3(c.up)).normalize();
        let up = right.cross(forward);
        let (w, h) = (
            f64::from(scene.output.width),
            f64::from(scene.output.height),
        );
        Camera {
            eye,
            forward,
            right,
            up,
            tan_half: (f64::from(c.fovy_deg).to_radians() / 2.0).tan(),
            aspect: w / h,
            width: w,
            height: h,
        }
    }

    /// Pixels per unit on the image plane at distance 1 (the focal length in pixels).
    pub fn focal_px(&self) -> f64 {
        self.height / (2.0 * self.tan_half)
    }

    /// Projects a world point to continuous image coordinates (see the type's doc).
    pub fn project(&self, p: DVec3) -> DVec2 {
        let d = p - self.eye;
        let depth = d.dot(self.forward);
        let x_ndc = d.dot(self.right) / depth / (self.tan_half * self.aspect);
        let y_ndc = d.dot(self.up) / depth / self.tan_half;
        DVec2::new(
            (x_ndc + 1.0) / 2.0 * self.width,
            (1.0 - y_ndc) / 2.0 * self.height,
        )
    }

    /// The pixel (column, row) whose square contains the projection of `p`.
    pub fn pixel_of(&self, p: DVec3) -> (u32, u32) {
        let q = self.project(p);
        (q.x.floor() as u32, q.y.floor() as u32)
    }

    /// The unit direction of the ray through the image point `q` (continuous coordinates).
    pub fn ray_through(&self, q: DVec2) -> DVec3 {
        let x_ndc = 2.0 * q.x / self.width - 1.0;
        let y_ndc = 1.0 - 2.0 * q.y / self.height;
        (self.forward
            + self.right * (x_ndc * self.tan_half * self.aspect)
            + self.up * (y_ndc * self.tan_half))
            .normalize()
    }

    /// The unit direction of the ray through the centre of pixel (i, j).
    pub fn ray(&self, i: u32, j: u32) -> DVec3 {
        self.ray_through(DVec2::new(f64::from(i) + 0.5, f64::from(j) + 0.5))
    }
}

/// Where the ray `eye + t dir` (t > 0) first meets the sphere, if it does.
pub fn ray_sphere(eye: DVec3, dir: DVec3, centre: DVec3, radius: f64) -> Option<DVec3> {
    let oc = eye - centre;
    let b = oc.dot(dir);
    let c = oc.length_squared() - radius * radius;
    let disc = b * b - c;
    if disc < 0.0 {
        return None;
    }
    let t = -b - disc.sqrt();
    (t > 0.0).then(|| eye + dir * t)
}

/// Where the ray meets the plane through `point` with normal `normal` (t > 0).
pub fn ray_plane(eye: DVec3, dir: DVec3, point: DVec3, normal: DVec3) -> Option<DVec3> {
    let denom = dir.dot(normal);
    if denom.abs() < 1e-12 {
        return None;
    }
    let t = (point - eye).dot(normal) / denom;
    (t > 0.0).then(|| eye + dir * t)
}
