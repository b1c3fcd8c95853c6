//! The specular highlight of a sphere and of an ellipsoid, against the analytic point,
//! with the coverage and the background.

use crate::scene::lighting::{FlatMethod, ReflectionModel, ShaderSet, ShadingModel};
use glam::{DMat3, DVec2, DVec3};
use image::{Rgba, RgbaImage};

use super::common::{
    self, Camera, check, coverage, mask_image, ray_sphere, render_with_camera, renderer, rgb,
    rgb_u8,
};
use super::support::{
    BACKGROUND, BACKGROUND_U8, Lighting, centre, reflect, render_table, rotation, v3,
};

/// The sphere scene of the highlight test, with everything the analytic side needs.
struct SphereScene {
    centre: DVec3,
    radius: f64,
    light: DVec3,
    lighting: Lighting,
}

const SPHERE: SphereScene = SphereScene {
    centre: DVec3::new(0.15, -0.1, 0.0),
    radius: 1.0,
    light: DVec3::new(2.5, 2.0, 3.0),
    // Highlight-dominated: ambient 0.01, diffuse 0.1, specular 0.85; the peak is
    // 0.01 + 0.1 (N.L) + 0.85 < 1, so it is not clipped.
    lighting: Lighting {
        mat_ambient: DVec3::splat(0.1),
        mat_diffuse: DVec3::splat(0.1),
        mat_specular: DVec3::splat(0.85),
        shininess: 128.0,
        light_ambient: DVec3::splat(0.1),
        light_diffuse: DVec3::splat(1.0),
        light_specular: DVec3::splat(1.0),
    },
};

fn sphere_toml(set: ShaderSet, reflection: ReflectionModel) -> String {
    let s = &SPHERE;
    format!(
        "[output]\nwidth = 320\nheight = 240\nbackground = {bg}\n\
         [camera]\neye = [0.0, 0.6, 3.4]\ntarget = [0.0, 0.0, 0.0]\nup = [0.0, 1.0, 0.0]\n\
         fovy_deg = 40.0\n{render}\
         [[light]]\ntype = \"point\"\nposition = {light}\n{intensities}\
         [[object]]\nprimitive = \"sphere\"\nsegments = 256\nrings = 128\n\
         translate = {centre}\nscale = [{r:?}, {r:?}, {r:?}]\n{material}",
        bg = v3(DVec3::from(BACKGROUND)),
        render = render_table(ShadingModel::Phong, reflection, set, FlatMethod::Duplicate),
        light = v3(s.light),
        intensities = s.lighting.light_intensities_toml(),
        centre = v3(s.centre),
        r = s.radius,
        material = s.lighting.material_toml(),
    )
}

/// An orthonormal tangent basis at the unit vector `n`.
fn tangents(n: DVec3) -> (DVec3, DVec3) {
    let a = if n.x.abs() < 0.9 { DVec3::X } else { DVec3::Y };
    let t1 = n.cross(a).normalize();
    (t1, n.cross(t1))
}

/// Maximizes `f` over unit vectors by Newton's method in the tangent plane (gradient and
/// Hessian by central differences), starting at `start`.
fn maximize_on_sphere(f: &dyn Fn(DVec3) -> f64, start: DVec3) -> DVec3 {
    let mut n = start.normalize();
    for _ in 0..100 {
        let (t1, t2) = tangents(n);
        let g = |a: f64, b: f64| f((n + a * t1 + b * t2).normalize());
        let h = 1e-4;
        let g0 = g(0.0, 0.0);
        let ga = (g(h, 0.0) - g(-h, 0.0)) / (2.0 * h);
        let gb = (g(0.0, h) - g(0.0, -h)) / (2.0 * h);
        let haa = (g(h, 0.0) - 2.0 * g0 + g(-h, 0.0)) / (h * h);
        let hbb = (g(0.0, h) - 2.0 * g0 + g(0.0, -h)) / (h * h);
        let hab = (g(h, h) - g(h, -h) - g(-h, h) + g(-h, -h)) / (4.0 * h * h);
        let det = haa * hbb - hab * hab;
        let (mut da, mut db) = if det > 0.0 && haa < 0.0 {
            // Newton step to the stationary point of the local quadratic (a maximum).
            (-(hbb * ga - hab * gb) / det, -(haa * gb - hab * ga) / det)
        } else {
            // Not concave here: a plain gradient step.
            (0.05 * ga, 0.05 * gb)
        };
        let len = da.hypot(db);
        if len > 0.05 {
            da *= 0.05 / len;
            db *= 0.05 / len;
        }
        n = (n + da * t1 + db * t2).normalize();
        if len < 1e-12 {
            break;
        }
    }
    n
}

/// The luminance-weighted centre (continuous image coordinates) of the pixels within
/// `band` LSB of the brightest, each weighted by its height above `max - band`; with the
/// number of those pixels and the maximum luminance. Background pixels are ignored.
fn highlight_centre(img: &RgbaImage, band: f64) -> (DVec2, usize, f64) {
    let lum = |p: &Rgba<u8>| {
        if [p[0], p[1], p[2]] == BACKGROUND_U8 {
            0.0
        } else {
            common::luminance(p)
        }
    };
    let max = img.pixels().map(lum).fold(0.0, f64::max);
    let (mut sum, mut weight, mut count) = (DVec2::ZERO, 0.0, 0);
    for (x, y, p) in img.enumerate_pixels() {
        let w = lum(p) - (max - band);
        if w >= 0.0 {
            sum += centre(x, y) * w;
            weight += w;
            count += 1;
        }
    }
    (sum / weight, count, max)
}

/// The analytic highlight: the point of the exact sphere where the specular factor is 1.
/// Blinn-Phong: N parallel to H = normalize(L + V); Phong: R = reflect(-L, N) parallel to
/// V. Each is found by its own search; geometrically they are the same point (a mirror
/// reflects L into V exactly where N bisects L and V), which the test also checks.
fn analytic_highlight(reflection: ReflectionModel, cam: &Camera) -> DVec3 {
    let s = &SPHERE;
    let at = |n: DVec3| {
        let p = s.centre + s.radius * n;
        ((s.light - p).normalize(), (cam.eye - p).normalize())
    };
    let f = |n: DVec3| {
        let (l, v) = at(n);
        match reflection {
            ReflectionModel::BlinnPhong => n.dot((l + v).normalize()),
            ReflectionModel::Phong => reflect(-l, n).dot(v),
        }
    };
    let start = ((s.light - s.centre).normalize() + (cam.eye - s.centre).normalize()).normalize();
    let n = maximize_on_sphere(&f, start);
    // Converged to the exact condition, not just to a local maximum of the search.
    let (l, v) = at(n);
    let residual = match reflection {
        ReflectionModel::BlinnPhong => n.cross((l + v).normalize()).length(),
        ReflectionModel::Phong => reflect(-l, n).cross(v).length(),
    };
    assert!(
        residual < 1e-7,
        "highlight search did not converge: {residual}"
    );
    s.centre + s.radius * n
}

/// The analytic area in pixels of the perspective image of a sphere: the silhouette is
/// the cone from the eye tangent to the sphere (half-angle asin(r / d)); its section by
/// the image plane at distance 1 is the conic x^T M x = 0 with M = cos^2(b) I - a a^T in
/// camera coordinates (a the unit direction to the centre), of area pi |det M| /
/// (M00 M11 - M01^2)^(3/2).
fn sphere_image_area(cam: &Camera, centre: DVec3, radius: f64) -> f64 {
    let d = centre - cam.eye;
    let a = DVec3::new(d.dot(cam.right), d.dot(cam.up), d.dot(cam.forward)).normalize();
    let cos2 = 1.0 - (radius / d.length()).powi(2);
    let m = DMat3::from_diagonal(DVec3::splat(cos2)) - DMat3::from_cols(a * a.x, a * a.y, a * a.z);
    let minor = m.x_axis.x * m.y_axis.y - m.y_axis.x * m.y_axis.x;
    let plane_area = std::f64::consts::PI * m.determinant().abs() / minor.powf(1.5);
    plane_area * cam.focal_px().powi(2)
}

#[test]
fn test_sphere_highlight_position_coverage_and_background() {
    let mut r = renderer();
    let s = &SPHERE;
    for set in [ShaderSet::Corrected, ShaderSet::Tutorial] {
        let mut highlights = Vec::new();
        for reflection in [ReflectionModel::BlinnPhong, ReflectionModel::Phong] {
            let name = format!("sphere-highlight-{set}-{reflection}");
            let (cam, img) = render_with_camera(&mut r, &sphere_toml(set, reflection));
            let (w, h) = img.dimensions();

            // The exact sphere, lit per pixel in f64: the image to compare with, and the
            // one written next to the render on failure.
            let mut exact = RgbaImage::from_fn(w, h, |_, _| {
                let [r, g, b] = BACKGROUND_U8;
                Rgba([r, g, b, 255])
            });
            let (mut inside, mut off2, mut worst) = (0usize, 0usize, 0u8);
            for y in 0..h {
                for x in 0..w {
                    let d = cam.ray(x, y);
                    let Some(p) = ray_sphere(cam.eye, d, s.centre, s.radius) else {
                        continue;
                    };
                    let n = (p - s.centre) / s.radius;
                    let c = s.lighting.colour(
                        reflection,
                        n,
                        (s.light - p).normalize(),
                        (cam.eye - p).normalize(),
                    );
                    let [r, g, b] = rgb_u8(c);
                    exact.put_pixel(x, y, Rgba([r, g, b, 255]));
                    // Away from the silhouette (the normal faces the eye by > 0.1).
                    if n.dot(-d) > 0.1 {
                        let e = common::channel_diff(rgb(&img, x, y), [r, g, b]);
                        inside += 1;
                        worst = worst.max(e);
                        if e > 2 {
                            off2 += 1;
                        }
                    }
                }
            }
            println!(
                "{name}: against the exact sphere lit in f64: {inside} px, {off2} differ by > 2 \
                 LSB, largest {worst} LSB"
            );
            // The mesh has 256 x 128 facets: its interpolated normals and positions are
            // within about 1e-4 of the sphere's, so 0.5% of the pixels may be off by more
            // than 2 LSB.
            check(off2 * 200 <= inside, &name, &img, Some(&exact), || {
                format!(
                    "{off2} of {inside} px differ from the exact sphere by > 2 LSB (largest {worst})"
                )
            });

            // The highlight: the centre of mass of the highlight's cap (the pixels within
            // 8 LSB of the brightest, weighted by their height above that level), against
            // the projected analytic highlight.
            let (measured, count, max) = highlight_centre(&img, 8.0);
            let point = analytic_highlight(reflection, &cam);
            highlights.push(point);
            let expected = cam.project(point);
            let offset = (measured - expected).length();
            // Expected peak value: ambient + diffuse (N.L) + specular (factor 1).
            let n = (point - s.centre).normalize();
            let peak = s.lighting.colour(
                reflection,
                n,
                (s.light - point).normalize(),
                (cam.eye - point).normalize(),
            );
            println!(
                "{name}: highlight at {measured:.3} px (cap of {count} px within 8 LSB of max \
                 {max:.1}), analytic {expected:.3} px, offset {offset:.3} px; analytic peak \
                 {:.1} LSB",
                peak.x * 255.0
            );
            check(offset <= 1.0, &name, &img, Some(&exact), || {
                format!(
                    "highlight centre of mass {measured} is {offset:.3} px from the analytic \
                     {expected}"
                )
            });
            check(
                (max - peak.x * 255.0).abs() <= 3.0,
                &name,
                &img,
                Some(&exact),
                || format!("peak luminance {max:.1}, analytic {:.1}", peak.x * 255.0),
            );

            // Coverage: the exact sphere, pixel-centre rays (independent of the
            // rasterizer), and the analytic area of its elliptical image.
            let covered = coverage(&img, BACKGROUND_U8);
            let n_covered = covered.iter().filter(|&&c| c).count() as f64;
            let mut n_rays = 0.0;
            let beta = (s.radius / (s.centre - cam.eye).length()).asin();
            let axis = (s.centre - cam.eye).normalize();
            let mut bad_background = Vec::new();
            let mut bad_inside = Vec::new();
            for y in 0..h {
                for x in 0..w {
                    let d = cam.ray(x, y);
                    if ray_sphere(cam.eye, d, s.centre, s.radius).is_some() {
                        n_rays += 1.0;
                    }
                    // Angular distance to the silhouette cone, in pixels (a lower bound:
                    // pixels per radian are at least the focal length).
                    let margin = (d.dot(axis).clamp(-1.0, 1.0).acos() - beta) * cam.focal_px();
                    let px = rgb(&img, x, y);
                    if margin > 2.0 && px != BACKGROUND_U8 {
                        bad_background.push((x, y, px));
                    }
                    if margin < -2.0 && px == BACKGROUND_U8 {
                        bad_inside.push((x, y));
                    }
                }
            }
            let ellipse = sphere_image_area(&cam, s.centre, s.radius);
            let err_ellipse = (n_covered - ellipse) / ellipse * 100.0;
            let err_rays = (n_covered - n_rays) / n_rays * 100.0;
            println!(
                "{name}: covered {n_covered} px; analytic ellipse {ellipse:.1} px \
                 ({err_ellipse:+.3}%); pixel-centre rays {n_rays} ({err_rays:+.3}%)"
            );
            let cov_img = mask_image(w, h, &covered);
            check(
                bad_background.is_empty(),
                &name,
                &img,
                Some(&cov_img),
                || {
                    format!(
                        "{} pixels away from the sphere are not the clear colour {BACKGROUND_U8:?}, \
                         e.g. {:?}",
                        bad_background.len(),
                        &bad_background[..bad_background.len().min(5)]
                    )
                },
            );
            check(bad_inside.is_empty(), &name, &img, Some(&cov_img), || {
                format!(
                    "{} pixels inside the sphere show the background, e.g. {:?}",
                    bad_inside.len(),
                    &bad_inside[..bad_inside.len().min(5)]
                )
            });
            check(
                err_ellipse.abs() < 1.0 && err_rays.abs() < 1.0,
                &name,
                &img,
                Some(&cov_img),
                || {
                    format!(
                        "covered area {n_covered} px vs analytic {ellipse:.1} \
                         ({err_ellipse:+.3}%) and ray count {n_rays} ({err_rays:+.3}%)"
                    )
                },
            );
        }
        // The two searches agree: both models peak at the same point.
        let gap = (highlights[0] - highlights[1]).length();
        assert!(
            gap < 1e-6,
            "Phong and Blinn-Phong highlights differ by {gap}"
        );
    }
}

/// A scaled and rotated sphere (an ellipsoid): its normals must go through the inverse
/// transpose of the model matrix. The highlight is where the exact ellipsoid's normal,
/// R S^-1 n at the point C + R S n (n on the unit sphere), is parallel to H; the one the
/// model matrix itself would give (R S n) is several pixels away, so the test tells them
/// apart. Coverage is checked against pixel-centre rays meeting the exact ellipsoid,
/// which also checks the documented order T * Rz * Ry * Rx * S.
#[test]
fn test_scaled_sphere_highlight_uses_the_inverse_transpose_normal_matrix() {
    let middle = DVec3::new(0.1, 0.05, 0.0);
    let rotate = [0.0, 0.0, 30.0];
    let scale = DVec3::new(1.4, 0.7, 1.0);
    let light = DVec3::new(-2.0, 2.5, 3.0);
    let lighting = SPHERE.lighting;
    let rot = rotation(rotate);
    let toml = format!(
        "[output]\nwidth = 256\nheight = 256\nbackground = {bg}\n\
         [camera]\neye = [0.0, 0.6, 3.6]\nfovy_deg = 45.0\n{render}\
         [[light]]\ntype = \"point\"\nposition = {light}\n{intensities}\
         [[object]]\nprimitive = \"sphere\"\nsegments = 256\nrings = 128\n\
         translate = {centre}\nrotate_deg = {rot}\nscale = {scale}\n{material}",
        bg = v3(DVec3::from(BACKGROUND)),
        render = render_table(
            ShadingModel::Phong,
            ReflectionModel::BlinnPhong,
            ShaderSet::Corrected,
            FlatMethod::Duplicate
        ),
        light = v3(light),
        intensities = lighting.light_intensities_toml(),
        centre = v3(middle),
        rot = v3(DVec3::from(rotate)),
        scale = v3(scale),
        material = lighting.material_toml(),
    );
    let (cam, img) = render_with_camera(&mut renderer(), &toml);
    let (w, h) = img.dimensions();
    let point = |n: DVec3| middle + rot * (scale * n);
    let highlight = |normal: &dyn Fn(DVec3) -> DVec3| {
        let f = |n: DVec3| {
            let p = point(n);
            let hv = ((light - p).normalize() + (cam.eye - p).normalize()).normalize();
            normal(n).dot(hv)
        };
        let n = maximize_on_sphere(&f, (cam.eye - middle).normalize());
        assert!(f(n) > 1.0 - 1e-10, "no exact highlight: {}", f(n));
        point(n)
    };
    let right = highlight(&|n: DVec3| (rot * (n / scale)).normalize());
    let wrong = highlight(&|n: DVec3| (rot * (n * scale)).normalize());
    let (right_px, wrong_px) = (cam.project(right), cam.project(wrong));

    let (measured, count, max) = highlight_centre(&img, 8.0);
    let mut n_rays = 0usize;
    let inv = DMat3::from_diagonal(1.0 / scale) * rot.transpose();
    for (x, y) in (0..h).flat_map(|y| (0..w).map(move |x| (x, y))) {
        // The ray in the unit sphere's space.
        let (o, d) = (inv * (cam.eye - middle), inv * cam.ray(x, y));
        let (a, b, c) = (d.dot(d), o.dot(d), o.dot(o) - 1.0);
        if b * b - a * c >= 0.0 && b < 0.0 {
            n_rays += 1;
        }
    }
    let covered = coverage(&img, BACKGROUND_U8).iter().filter(|&&c| c).count();
    let area_err = (covered as f64 - n_rays as f64) / n_rays as f64 * 100.0;
    let name = "ellipsoid-highlight";
    println!(
        "{name}: highlight at {measured:.3} px (cap of {count} px within 8 LSB of {max:.1}); analytic \
         {right_px:.3} (offset {:.3} px); with model-matrix normals it would be at \
         {wrong_px:.3} ({:.1} px away); covered {covered} px vs {n_rays} rays ({area_err:+.3}%)",
        (measured - right_px).length(),
        (right_px - wrong_px).length()
    );
    assert!(
        (right_px - wrong_px).length() > 4.0,
        "the scene does not separate the normal matrices"
    );
    assert!(
        (0.0..w as f64).contains(&right_px.x) && (0.0..h as f64).contains(&right_px.y),
        "highlight off screen"
    );
    check(
        (measured - right_px).length() <= 1.0,
        name,
        &img,
        None,
        || {
            format!(
                "highlight at {measured}, analytic {right_px} (model-matrix normals: {wrong_px})"
            )
        },
    );
    check(area_err.abs() < 1.0, name, &img, None, || {
        format!("covered {covered} px, rays meeting the ellipsoid {n_rays} ({area_err:+.3}%)")
    });
}
