//! Bounds: the bounding sphere of a mesh, the planes of the view frustum, and the test of a
//! rotation times a uniform scale.

use glam::{DMat3, DMat4, DVec3, DVec4};

use crate::scene::mesh::Mesh;

/// A sphere that contains a mesh.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct BoundingSphere {
    /// Centre.
    pub centre: DVec3,
    /// Radius.
    pub radius: f64,
}

impl BoundingSphere {
    /// The sphere about the centre of the mesh's bounding box through its farthest vertex.
    pub(crate) fn of_mesh(mesh: &Mesh) -> Self {
        let (lo, hi) = mesh.bounds();
        let centre = (lo.as_dvec3() + hi.as_dvec3()) * 0.5;
        let radius = mesh
            .positions
            .iter()
            .map(|p| (p.as_dvec3() - centre).length())
            .fold(0.0, f64::max);
        BoundingSphere { centre, radius }
    }

    /// The sphere transformed by `model` (the radius grows by the largest axis scale, so it
    /// still contains the transformed mesh).
    pub(crate) fn transformed(&self, model: &DMat4) -> Self {
        let m = DMat3::from_mat4(*model);
        let scale = [m.x_axis, m.y_axis, m.z_axis]
            .iter()
            .map(|a| a.length())
            .fold(0.0, f64::max);
        BoundingSphere {
            centre: model.transform_point3(self.centre),
            radius: self.radius * scale,
        }
    }
}

/// The six planes of a view frustum, each `n . p + d >= 0` inside (n not normalized).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Frustum {
    planes: [DVec4; 6],
}

impl Frustum {
    /// The frustum of `proj * view` (Gribb and Hartmann: rows of the clip matrix).
    pub(crate) fn new(view_proj: &DMat4) -> Self {
        let r = |i: usize| view_proj.row(i);
        let (x, y, z, w) = (r(0), r(1), r(2), r(3));
        Frustum {
            planes: [w + x, w - x, w + y, w - y, w + z, w - z],
        }
    }

    /// Whether any part of `s` may be inside (conservative: true near the corners).
    pub(crate) fn intersects(&self, s: &BoundingSphere) -> bool {
        self.planes.iter().all(|p| {
            let n = p.truncate();
            let len = n.length();
            len == 0.0 || (n.dot(s.centre) + p.w) / len >= -s.radius
        })
    }

    /// Whether `s` lies entirely on the inner side of the near plane (so clipping never
    /// opens a closed mesh inside it).
    pub(crate) fn beyond_near(&self, s: &BoundingSphere) -> bool {
        let p = self.planes[4];
        let n = p.truncate();
        let len = n.length();
        len > 0.0 && (n.dot(s.centre) + p.w) / len > s.radius
    }
}

/// Whether the 3x3 part of `model` is a rotation times a uniform scale (columns
/// orthogonal and of one length, no mirror), to a relative tolerance of 1e-12: then its
/// inverse-transpose is the matrix itself divided by the scale squared. The renderer does
/// not take this skip: the test costs more than the 3x3 inverse it would save (measured by
/// `bench --suite skips`), and it runs once per object per upload, not per frame.
pub(crate) fn uniform_scale(m: &DMat3) -> Option<f64> {
    let cols = [m.x_axis, m.y_axis, m.z_axis];
    let s2 = cols[0].length_squared();
    let tol = 1e-12 * s2;
    let orthogonal = cols[0].dot(cols[1]).abs() <= tol
        && cols[1].dot(cols[2]).abs() <= tol
        && cols[0].dot(cols[2]).abs() <= tol;
    let equal = cols.iter().all(|c| (c.length_squared() - s2).abs() <= tol);
    (s2 > 0.0 && s2.is_finite() && orthogonal && equal && m.determinant() > 0.0).then(|| s2.sqrt())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::mesh::cube;

    #[test]
    fn frustum_keeps_visible_spheres_only() {
        let view =
            glam::dcamera::rh::view::look_at_mat4(DVec3::new(0.0, 0.0, 3.0), DVec3::ZERO, DVec3::Y);
        let proj =
            glam::dcamera::rh::proj::opengl::perspective(45f64.to_radians(), 1.0, 0.1, 100.0);
        let f = Frustum::new(&(proj * view));
        let at = |x: f64, y: f64, z: f64, r: f64| BoundingSphere {
            centre: DVec3::new(x, y, z),
            radius: r,
        };
        assert!(f.intersects(&at(0.0, 0.0, 0.0, 1.0)));
        assert!(!f.intersects(&at(10.0, 0.0, 0.0, 1.0)));
        assert!(f.intersects(&at(2.0, 0.0, 0.0, 1.0)), "straddles the edge");
        assert!(!f.intersects(&at(0.0, 0.0, 5.0, 1.0)), "behind the camera");
        assert!(!f.intersects(&at(0.0, 0.0, -200.0, 1.0)), "beyond far");
        assert!(f.beyond_near(&at(0.0, 0.0, 0.0, 1.0)));
        assert!(
            !f.beyond_near(&at(0.0, 0.0, 2.5, 1.0)),
            "cut by the near plane"
        );
    }

    #[test]
    fn bounding_sphere_follows_the_model() {
        let s = BoundingSphere::of_mesh(&cube());
        assert!((s.radius - 3f64.sqrt()).abs() < 1e-6 && s.centre.length() < 1e-9);
        let m = DMat4::from_scale_rotation_translation(
            DVec3::new(1.0, 3.0, 2.0),
            glam::DQuat::from_rotation_y(1.0),
            DVec3::X,
        );
        let t = s.transformed(&m);
        assert!((t.radius - 3.0 * 3f64.sqrt()).abs() < 1e-6);
        assert!((t.centre - DVec3::X).length() < 1e-12);
    }

    #[test]
    fn uniform_scale_only_for_rotations_times_a_scale() {
        let r = DMat3::from_rotation_y(0.7) * DMat3::from_rotation_x(0.2);
        assert_eq!(
            uniform_scale(&(r * 2.0)).map(|s| (s * 1e9).round()),
            Some(2e9)
        );
        assert_eq!(
            uniform_scale(&DMat3::from_diagonal(DVec3::new(1.0, 2.0, 1.0))),
            None
        );
        assert_eq!(
            uniform_scale(&DMat3::from_diagonal(DVec3::new(-1.0, 1.0, 1.0))),
            None
        );
        assert_eq!(uniform_scale(&DMat3::ZERO), None);
    }
}
