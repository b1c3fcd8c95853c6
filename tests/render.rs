//! Rendering tests through the public API. Every expected value comes from geometry and
//! the lighting equations evaluated here in f64, never from the renderer's output.
//!
//! Each test needs an EGL OpenGL 3.3 context and fails (does not skip) without one.

mod common;

use std::collections::HashSet;

use blinn_phong::pipeline::Variant;
use blinn_phong::scene::Scene;
use blinn_phong::scene::lighting::{FlatMethod, ReflectionModel, ShaderSet, ShadingModel};
use common::{
    Camera, check, count_over, coverage, mask_image, ray_plane, ray_sphere, render_scene, renderer,
    rgb, rgb_u8, scene, to_u8,
};
use glam::{DMat3, DVec2, DVec3, DVec4};
use image::{Rgba, RgbaImage};

/// A non-black background of exact 8-bit values (k / 255), so that coverage can be read
/// from the image: 0.2, 0.4, 0.6 are 51, 102, 153.
const BACKGROUND: [f64; 3] = [0.2, 0.4, 0.6];
const BACKGROUND_U8: [u8; 3] = [51, 102, 153];

fn shading_name(s: ShadingModel) -> &'static str {
    match s {
        ShadingModel::Flat => "flat",
        ShadingModel::Gouraud => "gouraud",
        ShadingModel::Phong => "phong",
    }
}

fn reflection_name(r: ReflectionModel) -> &'static str {
    match r {
        ReflectionModel::Phong => "phong",
        ReflectionModel::BlinnPhong => "blinn-phong",
    }
}

fn set_name(s: ShaderSet) -> &'static str {
    match s {
        ShaderSet::Tutorial => "tutorial",
        ShaderSet::Corrected => "corrected",
        ShaderSet::FixedFunction => "fixed-function",
    }
}

fn method_name(m: FlatMethod) -> &'static str {
    match m {
        FlatMethod::Duplicate => "duplicate",
        FlatMethod::Geometry => "geometry",
    }
}

/// The `[render]` table.
fn render_table(
    shading: ShadingModel,
    reflection: ReflectionModel,
    set: ShaderSet,
    method: FlatMethod,
) -> String {
    format!(
        "[render]\nshading = \"{}\"\nreflection = \"{}\"\nshaders = \"{}\"\nflat_method = \"{}\"\n",
        shading_name(shading),
        reflection_name(reflection),
        set_name(set),
        method_name(method)
    )
}

fn v3(v: DVec3) -> String {
    format!("[{:?}, {:?}, {:?}]", v.x, v.y, v.z)
}

/// `R_z R_y R_x` of `rotate_deg`, the rotation part of the documented model matrix
/// `T * Rz * Ry * Rx * S`, written out from the rotation matrices' definitions.
fn rotation(deg: [f64; 3]) -> DMat3 {
    let [x, y, z] = deg.map(f64::to_radians);
    let rx = DMat3::from_cols(
        DVec3::new(1.0, 0.0, 0.0),
        DVec3::new(0.0, x.cos(), x.sin()),
        DVec3::new(0.0, -x.sin(), x.cos()),
    );
    let ry = DMat3::from_cols(
        DVec3::new(y.cos(), 0.0, -y.sin()),
        DVec3::new(0.0, 1.0, 0.0),
        DVec3::new(y.sin(), 0.0, y.cos()),
    );
    let rz = DMat3::from_cols(
        DVec3::new(z.cos(), z.sin(), 0.0),
        DVec3::new(-z.sin(), z.cos(), 0.0),
        DVec3::new(0.0, 0.0, 1.0),
    );
    rz * ry * rx
}

/// `reflect(I, N)` as GLSL defines it: `I - 2 (N . I) N`.
fn reflect(i: DVec3, n: DVec3) -> DVec3 {
    i - 2.0 * n.dot(i) * n
}

/// Material and light of the lighting equation, one colour per term.
#[derive(Clone, Copy, Debug)]
struct Lighting {
    mat_ambient: DVec3,
    mat_diffuse: DVec3,
    mat_specular: DVec3,
    shininess: f64,
    light_ambient: DVec3,
    light_diffuse: DVec3,
    light_specular: DVec3,
}

impl Lighting {
    fn grey(mat: [f64; 3], shininess: f64, light: [f64; 3]) -> Self {
        Lighting {
            mat_ambient: DVec3::splat(mat[0]),
            mat_diffuse: DVec3::splat(mat[1]),
            mat_specular: DVec3::splat(mat[2]),
            shininess,
            light_ambient: DVec3::splat(light[0]),
            light_diffuse: DVec3::splat(light[1]),
            light_specular: DVec3::splat(light[2]),
        }
    }

    fn material_toml(&self) -> String {
        format!(
            "[object.material]\nambient = {}\ndiffuse = {}\nspecular = {}\nshininess = {:?}\n",
            v3(self.mat_ambient),
            v3(self.mat_diffuse),
            v3(self.mat_specular),
            self.shininess
        )
    }

    fn light_intensities_toml(&self) -> String {
        format!(
            "ambient = {}\ndiffuse = {}\nspecular = {}\n",
            v3(self.light_ambient),
            v3(self.light_diffuse),
            v3(self.light_specular)
        )
    }

    /// The specular factor `clamp(N.H, 0, 1)^s` or `clamp(V.R, 0, 1)^s`, zero where
    /// `N . L <= 0`.
    fn specular_term(&self, reflection: ReflectionModel, n: DVec3, l: DVec3, v: DVec3) -> f64 {
        if n.dot(l) <= 0.0 {
            return 0.0;
        }
        let x = match reflection {
            ReflectionModel::BlinnPhong => n.dot((l + v).normalize()),
            ReflectionModel::Phong => v.dot(reflect(-l, n)),
        };
        x.clamp(0.0, 1.0).powf(self.shininess)
    }

    /// The tutorial's equation at one point, untextured (both sets agree there):
    /// `C = M_amb I_amb + M_dif I_dif clamp(N.L, 0, 1) + M_spec I_spec spec`, with unit
    /// `n`, `l` (towards the light) and `v` (towards the eye).
    fn colour(&self, reflection: ReflectionModel, n: DVec3, l: DVec3, v: DVec3) -> DVec3 {
        self.mat_ambient * self.light_ambient
            + self.mat_diffuse * self.light_diffuse * n.dot(l).clamp(0.0, 1.0)
            + self.mat_specular * self.light_specular * self.specular_term(reflection, n, l, v)
    }
}

/// Continuous image coordinates of the centre of pixel (i, j).
fn centre(i: u32, j: u32) -> DVec2 {
    DVec2::new(f64::from(i) + 0.5, f64::from(j) + 0.5)
}

// ------------------------------------------------------------------ 0. the camera ---

/// The tests' own camera model (look-at, GL perspective, viewport, top row first) agrees
/// with the documented matrices of `Scene` (`look_at_rh`, `perspective_rh_gl`), so the
/// analytic positions below are in the same image the GPU draws.
#[test]
fn test_camera_model_matches_the_documented_matrices() {
    let s = scene(
        "[output]\nwidth = 320\nheight = 200\n[camera]\neye = [1.0, 2.0, 5.0]\n\
         target = [0.2, -0.1, 0.3]\nup = [0.1, 1.0, 0.0]\nfovy_deg = 50.0\n\
         [[object]]\nprimitive = \"cube\"\n",
    );
    let cam = Camera::of(&s);
    let clip = s.camera.projection_matrix_f64(s.output.aspect_f64()) * s.camera.view_matrix_f64();
    let mut worst: f64 = 0.0;
    for p in [
        DVec3::new(0.0, 0.0, 0.0),
        DVec3::new(1.0, -1.0, 0.5),
        DVec3::new(-0.7, 0.9, -1.2),
    ] {
        let c = clip * DVec4::new(p.x, p.y, p.z, 1.0);
        let ndc = c.truncate() / c.w;
        // Viewport over the whole image, then rows counted from the top.
        let gl = DVec2::new(
            (ndc.x + 1.0) / 2.0 * 320.0,
            200.0 - (ndc.y + 1.0) / 2.0 * 200.0,
        );
        worst = worst.max((gl - cam.project(p)).length());
        // The ray through the projection passes through the point.
        let d = cam.ray_through(cam.project(p));
        let off = (p - cam.eye) - d * (p - cam.eye).dot(d);
        assert!(off.length() < 1e-9, "ray misses {p}: {off}");
    }
    assert!(worst < 1e-9, "camera models disagree by {worst} px");
}

// ------------------------------------------------------------ 1. every variant ---

/// Every shader variant (both sets, flat by both methods, Gouraud, Phong, both reflection
/// models, and each set's own options) compiles and links; a failure shows the driver's
/// log through `ShaderError`. The active uniforms are those the variant's options need.
#[test]
fn test_every_shader_variant_compiles_and_links() {
    let mut r = renderer();
    let info = r.info();
    println!(
        "context: {} / {} / GL {} / GLSL {}",
        info.vendor, info.renderer, info.version, info.glsl_version
    );
    let all = Variant::all();
    let mut failures = Vec::new();
    for v in &all {
        match r.program(*v) {
            // The fixed-function set's uniforms are checked in tests/legacy.rs.
            Ok(_) if v.set() == ShaderSet::FixedFunction => {}
            Ok(p) => {
                let mut missing = Vec::new();
                let mut want = vec![
                    "u_modelMat",
                    "u_viewMat",
                    "u_projMat",
                    "u_normalMat",
                    "u_cameraPosition",
                    "u_lightPosition",
                    "u_lightAmbientIntensity",
                    "u_lightDiffuseIntensity",
                    "u_lightSpecularIntensity",
                    "u_matAmbientReflectance",
                    "u_matDiffuseReflectance",
                    "u_matSpecularReflectance",
                    "u_matShininess",
                ];
                // The tutorial's fragment shader always samples; the corrected one only
                // with USE_TEXTURE.
                let samples = v.set() == ShaderSet::Tutorial || v.textured();
                if samples {
                    want.push("u_diffuseTexture");
                }
                // NO_SPECULAR: no specular term, so neither its inputs nor the view vector.
                let unspecular = [
                    "u_cameraPosition",
                    "u_lightSpecularIntensity",
                    "u_matSpecularReflectance",
                    "u_matShininess",
                ];
                if !v.specular() {
                    want.retain(|u| !unspecular.contains(u));
                    missing.extend(
                        unspecular
                            .iter()
                            .filter(|u| p.has_uniform(u))
                            .map(|_| "(specular uniforms should be inactive)"),
                    );
                }
                for u in want {
                    if !p.has_uniform(u) {
                        missing.push(u);
                    }
                }
                if !samples && p.has_uniform("u_diffuseTexture") {
                    missing.push("(u_diffuseTexture should be inactive)");
                }
                if !missing.is_empty() {
                    failures.push(format!(
                        "{}: uniforms not as expected: {missing:?}; active: {:?}",
                        v.name(),
                        p.uniform_names()
                    ));
                }
            }
            Err(e) => failures.push(format!("{}: {e}", v.name())),
        }
    }
    assert!(
        failures.is_empty(),
        "{} of {} variants failed:\n{}",
        failures.len(),
        all.len(),
        failures.join("\n\n")
    );

    // The list covers what it claims: 2 sets x (flat duplicate, flat geometry, Gouraud,
    // Phong) x 2 reflection models, times the tutorial's point/directional (2) and the
    // corrected set's light counts {1, 8} x untextured/textured x point/directional x
    // with/without specular (16): 16 + 128; then the fixed-function set's 3 shading
    // models x {1, 8} lights x untextured/textured: 12.
    let names: HashSet<String> = all.iter().map(Variant::name).collect();
    assert_eq!(names.len(), all.len(), "variant names are not unique");
    assert_eq!(all.len(), 144 + 12, "{names:?}");
    for set in [ShaderSet::Tutorial, ShaderSet::Corrected] {
        for (shading, method) in [
            (ShadingModel::Flat, FlatMethod::Duplicate),
            (ShadingModel::Flat, FlatMethod::Geometry),
            (ShadingModel::Gouraud, FlatMethod::Duplicate),
            (ShadingModel::Phong, FlatMethod::Duplicate),
        ] {
            for reflection in [ReflectionModel::Phong, ReflectionModel::BlinnPhong] {
                let n = all
                    .iter()
                    .filter(|v| {
                        v.set() == set
                            && v.shading() == shading
                            && v.reflection() == reflection
                            && (shading != ShadingModel::Flat || v.flat_method() == Some(method))
                    })
                    .count();
                let want = if set == ShaderSet::Tutorial { 2 } else { 16 };
                assert_eq!(n, want, "{set:?} {shading:?} {method:?} {reflection:?}");
            }
        }
    }
    assert!(all.iter().any(|v| v.uses_geometry_shader()));
}

// ---------------------------------------------------------- 2. sphere highlight ---

/// The sphere scene of test 2, with everything the analytic side needs.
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
            let name = format!(
                "sphere-highlight-{}-{}",
                set_name(set),
                reflection_name(reflection)
            );
            let sc = scene(&sphere_toml(set, reflection));
            let cam = Camera::of(&sc);
            let img = render_scene(&mut r, sc);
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
    let sc = scene(&toml);
    let cam = Camera::of(&sc);
    let img = render_scene(&mut renderer(), sc);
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

// --------------------------------------------------------------- 3. flat cube ---

/// The documented faces of `primitive = "cube"`: (outward normal n, u, v); corner (s, t)
/// of the face is at `n + u (2s - 1) + v (2t - 1)`, corners in the order (0,0), (1,0),
/// (1,1), (0,1), triangles (0, 1, 2) and (0, 2, 3).
const CUBE_FACES: [[DVec3; 3]; 6] = [
    [DVec3::X, DVec3::NEG_Z, DVec3::Y],
    [DVec3::NEG_X, DVec3::Z, DVec3::Y],
    [DVec3::Y, DVec3::X, DVec3::NEG_Z],
    [DVec3::NEG_Y, DVec3::X, DVec3::Z],
    [DVec3::Z, DVec3::X, DVec3::Y],
    [DVec3::NEG_Z, DVec3::NEG_X, DVec3::Y],
];
const CUBE_CORNERS: [[f64; 2]; 4] = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
const CUBE_ROTATE: [f64; 3] = [30.0, -40.0, 0.0];
/// The direction the light travels; the direction to it is the opposite, normalized.
const CUBE_LIGHT_TRAVELS: [f64; 3] = [1.0, -0.8, -0.5];

fn cube_lighting(specular: f64, shininess: f64) -> Lighting {
    Lighting {
        mat_ambient: DVec3::new(0.4, 0.5, 0.6),
        mat_diffuse: DVec3::new(0.8, 0.6, 0.4),
        mat_specular: DVec3::splat(specular),
        shininess,
        light_ambient: DVec3::splat(0.2),
        light_diffuse: DVec3::new(1.0, 0.9, 0.8),
        light_specular: DVec3::splat(1.0),
    }
}

fn cube_toml(lighting: &Lighting, set: ShaderSet, method: FlatMethod) -> String {
    format!(
        "[output]\nwidth = 256\nheight = 256\nbackground = {bg}\n\
         [camera]\neye = [0.0, 0.0, 6.0]\nfovy_deg = 40.0\n{render}\
         [[light]]\ntype = \"directional\"\ndirection = {dir}\n{intensities}\
         [[object]]\nprimitive = \"cube\"\nrotate_deg = {rot}\n{material}",
        bg = v3(DVec3::from(BACKGROUND)),
        render = render_table(ShadingModel::Flat, ReflectionModel::BlinnPhong, set, method),
        dir = v3(DVec3::from(CUBE_LIGHT_TRAVELS)),
        intensities = lighting.light_intensities_toml(),
        rot = v3(DVec3::from(CUBE_ROTATE)),
        material = lighting.material_toml(),
    )
}

/// Signed distance in pixels from `q` to the inside of the convex polygon `poly` (positive
/// inside), whatever its orientation.
fn inside_margin(q: DVec2, poly: &[DVec2]) -> f64 {
    let area: f64 = (0..poly.len())
        .map(|k| poly[k].perp_dot(poly[(k + 1) % poly.len()]))
        .sum();
    let sign = area.signum();
    (0..poly.len())
        .map(|k| {
            let (a, b) = (poly[k], poly[(k + 1) % poly.len()]);
            sign * (b - a).perp_dot(q - a) / (b - a).length()
        })
        .fold(f64::INFINITY, f64::min)
}

/// A face of the rotated cube in world space.
struct WorldFace {
    name: String,
    normal: DVec3,
    corners: [DVec3; 4],
}

fn cube_world_faces() -> Vec<WorldFace> {
    let rot = rotation(CUBE_ROTATE);
    CUBE_FACES
        .iter()
        .map(|[n, u, v]| WorldFace {
            name: format!("{n}"),
            normal: rot * *n,
            corners: CUBE_CORNERS
                .map(|[s, t]| rot * (*n + *u * (2.0 * s - 1.0) + *v * (2.0 * t - 1.0))),
        })
        .collect()
}

/// The colours of the interior pixels of `poly` (at least `margin` px inside every edge).
fn interior_pixels(img: &RgbaImage, poly: &[DVec2], margin: f64) -> Vec<(u32, u32, [u8; 3])> {
    let mut out = Vec::new();
    for (x, y, p) in img.enumerate_pixels() {
        if inside_margin(centre(x, y), poly) >= margin {
            out.push((x, y, [p[0], p[1], p[2]]));
        }
    }
    out
}

/// Flat-shaded cube under a directional light, specular 0: every visible face is one
/// colour, equal within 1 LSB to C = K_amb M_amb + K_dif M_dif max(N.L, 0) with the
/// world-space face normal, in both sets and by both flat methods.
#[test]
fn test_flat_cube_faces_match_the_lighting_equation() {
    let mut r = renderer();
    let lighting = cube_lighting(0.0, 16.0);
    let l = -DVec3::from(CUBE_LIGHT_TRAVELS).normalize();
    for set in [ShaderSet::Corrected, ShaderSet::Tutorial] {
        for method in [FlatMethod::Duplicate, FlatMethod::Geometry] {
            let name = format!("flat-cube-{}-{}", set_name(set), method_name(method));
            let sc = scene(&cube_toml(&lighting, set, method));
            let cam = Camera::of(&sc);
            let img = render_scene(&mut r, sc);
            let mut visible = 0;
            let mut unlit = 0;
            for face in cube_world_faces() {
                let centre_w = face.corners.iter().sum::<DVec3>() / 4.0;
                if (cam.eye - centre_w).dot(face.normal) <= 0.0 {
                    continue;
                }
                visible += 1;
                if face.normal.dot(l) <= 0.0 {
                    unlit += 1;
                }
                // V does not matter: the specular reflectance is 0.
                let c = lighting.colour(ReflectionModel::BlinnPhong, face.normal, l, DVec3::Z);
                let want = rgb_u8(c);
                let poly = face.corners.map(|p| cam.project(p));
                let px = interior_pixels(&img, &poly, 2.0);
                let distinct: HashSet<[u8; 3]> = px.iter().map(|p| p.2).collect();
                let worst = px
                    .iter()
                    .map(|p| common::channel_diff(p.2, want))
                    .max()
                    .unwrap_or(255);
                println!(
                    "{name}: face {} N.L = {:.4}: {} interior px, {} distinct colour(s) {:?}, \
                     hand value {want:?} ({:.2}, {:.2}, {:.2} x 255), error {worst} LSB",
                    face.name,
                    face.normal.dot(l),
                    px.len(),
                    distinct.len(),
                    distinct.iter().next(),
                    c.x * 255.0,
                    c.y * 255.0,
                    c.z * 255.0,
                );
                check(px.len() > 1000, &name, &img, None, || {
                    format!("face {} has only {} interior pixels", face.name, px.len())
                });
                check(distinct.len() == 1, &name, &img, None, || {
                    format!(
                        "face {} is not uniform: {} colours {:?}",
                        face.name,
                        distinct.len(),
                        distinct
                    )
                });
                check(worst <= 1, &name, &img, None, || {
                    format!(
                        "face {} colour {:?} differs from the hand value {want:?} by {worst} LSB",
                        face.name, px[0].2
                    )
                });
            }
            assert_eq!(visible, 3, "{name}: the rotation should show three faces");
            assert_eq!(
                unlit, 1,
                "{name}: one visible face should face away from the light"
            );
        }
    }
}

/// Flat shading lights each triangle once, at its provoking (last) vertex: with a
/// specular term, the two triangles of a cube face differ (V differs between their last
/// vertices), and each is uniform and equal to the equation at its last vertex.
#[test]
fn test_flat_cube_lights_each_triangle_at_its_last_vertex() {
    let mut r = renderer();
    let lighting = cube_lighting(0.6, 4.0);
    let l = -DVec3::from(CUBE_LIGHT_TRAVELS).normalize();
    for set in [ShaderSet::Corrected, ShaderSet::Tutorial] {
        for method in [FlatMethod::Duplicate, FlatMethod::Geometry] {
            let name = format!(
                "flat-cube-provoking-{}-{}",
                set_name(set),
                method_name(method)
            );
            let sc = scene(&cube_toml(&lighting, set, method));
            let cam = Camera::of(&sc);
            let img = render_scene(&mut r, sc);
            let mut differing_faces = 0;
            for face in cube_world_faces() {
                let centre_w = face.corners.iter().sum::<DVec3>() / 4.0;
                if (cam.eye - centre_w).dot(face.normal) <= 0.0 || face.normal.dot(l) <= 0.0 {
                    continue;
                }
                let mut values = Vec::new();
                for tri in [[0, 1, 2], [0, 2, 3]] {
                    let last = face.corners[tri[2]];
                    let v = (cam.eye - last).normalize();
                    let c = lighting.colour(ReflectionModel::BlinnPhong, face.normal, l, v);
                    let want = rgb_u8(c);
                    let poly = tri.map(|k| cam.project(face.corners[k]));
                    let px = interior_pixels(&img, &poly, 2.0);
                    let distinct: HashSet<[u8; 3]> = px.iter().map(|p| p.2).collect();
                    let worst = px
                        .iter()
                        .map(|p| common::channel_diff(p.2, want))
                        .max()
                        .unwrap_or(255);
                    println!(
                        "{name}: face {} triangle {tri:?}: {} px, colours {distinct:?}, hand \
                         value at the last vertex {want:?}, error {worst} LSB",
                        face.name,
                        px.len()
                    );
                    check(
                        px.len() > 300 && distinct.len() == 1 && worst <= 1,
                        &name,
                        &img,
                        None,
                        || {
                            format!(
                                "face {} triangle {tri:?}: {} px, colours {distinct:?}, want \
                                 {want:?} (error {worst} LSB)",
                                face.name,
                                px.len()
                            )
                        },
                    );
                    values.push(want);
                }
                if common::channel_diff(values[0], values[1]) > 2 {
                    differing_faces += 1;
                }
            }
            // The scene is chosen so that the two triangles' colours differ visibly on at
            // least one face; otherwise this test would not tell the vertices apart.
            assert!(
                differing_faces >= 1,
                "{name}: scene does not separate the vertices"
            );
        }
    }
}

// ---------------------------------------------- 4. Phong shading vs Gouraud shading ---

/// The tutorial's claim: a highlight in the middle of a large triangle, far from its
/// vertices, appears under Phong shading and is missed by Gouraud shading.
#[test]
fn test_phong_shading_keeps_a_mid_triangle_highlight_that_gouraud_misses() {
    let mut r = renderer();
    // Plane [-1, 1]^2 (segments = 1) scaled to [-2, 2]^2 in XZ, normal +Y. Its triangles
    // are (documented vertex order) a(-2, 2) b(2, 2) c(2, -2) and a c d(-2, -2) in (x, z).
    let tri = [
        DVec3::new(-2.0, 0.0, 2.0),
        DVec3::new(2.0, 0.0, 2.0),
        DVec3::new(2.0, 0.0, -2.0),
    ];
    let highlight = (tri[0] + tri[1] + tri[2]) / 3.0; // the centroid, (2/3, 0, 2/3)
    let eye = DVec3::new(0.0, 3.5, 4.5);
    // Mirror the view direction about the normal: the light then sits on the reflected
    // ray, so N = H (and R = V) exactly at the centroid.
    let v = (eye - highlight).normalize();
    let light = highlight + 1.5 * DVec3::new(-v.x, v.y, -v.z);
    let lighting = Lighting::grey([1.0, 0.2, 0.7], 64.0, [0.1, 1.0, 1.0]);
    let n = DVec3::Y;
    let colour = |reflection: ReflectionModel, p: DVec3| {
        lighting.colour(
            reflection,
            n,
            (light - p).normalize(),
            (eye - p).normalize(),
        )
    };
    for reflection in [ReflectionModel::BlinnPhong, ReflectionModel::Phong] {
        for set in [ShaderSet::Corrected, ShaderSet::Tutorial] {
            let mut values = Vec::new();
            for shading in [ShadingModel::Phong, ShadingModel::Gouraud] {
                let name = format!(
                    "mid-triangle-highlight-{}-{}-{}",
                    set_name(set),
                    shading_name(shading),
                    reflection_name(reflection)
                );
                let toml = format!(
                    "[output]\nwidth = 256\nheight = 256\nbackground = {bg}\n\
                     [camera]\neye = {eye}\nfovy_deg = 50.0\n{render}\
                     [[light]]\ntype = \"point\"\nposition = {light}\n{intensities}\
                     [[object]]\nprimitive = \"plane\"\nsegments = 1\nscale = [2.0, 1.0, 2.0]\n\
                     {material}",
                    bg = v3(DVec3::from(BACKGROUND)),
                    eye = v3(eye),
                    render = render_table(shading, reflection, set, FlatMethod::Duplicate),
                    light = v3(light),
                    intensities = lighting.light_intensities_toml(),
                    material = lighting.material_toml(),
                );
                let sc = scene(&toml);
                let cam = Camera::of(&sc);
                let img = render_scene(&mut r, sc);
                let (x, y) = cam.pixel_of(highlight);
                // The surface point seen through that pixel's centre, and its barycentric
                // coordinates in the triangle (perspective-correct interpolation is linear
                // in world space).
                let q = ray_plane(eye, cam.ray(x, y), DVec3::ZERO, n).expect("hits the plane");
                let area = |a: DVec3, b: DVec3, c: DVec3| (b - a).cross(c - a).y;
                let total = area(tri[0], tri[1], tri[2]);
                let w = [
                    area(q, tri[1], tri[2]) / total,
                    area(tri[0], q, tri[2]) / total,
                    area(tri[0], tri[1], q) / total,
                ];
                let lerp = |f: &dyn Fn(DVec3) -> DVec3| -> DVec3 {
                    (0..3).map(|i| f(tri[i]) * w[i]).sum()
                };
                let want = match (shading, set) {
                    // Per-fragment lighting of the exact plane (C1).
                    (ShadingModel::Phong, ShaderSet::Corrected) => colour(reflection, q),
                    // The tutorial's Phong shading: L and V normalized per vertex,
                    // interpolated, normalized again.
                    (ShadingModel::Phong, ShaderSet::Tutorial) => lighting.colour(
                        reflection,
                        n,
                        lerp(&|p| (light - p).normalize()).normalize(),
                        lerp(&|p| (eye - p).normalize()).normalize(),
                    ),
                    // Gouraud: the vertex colours, interpolated.
                    _ => lerp(&|p| colour(reflection, p)),
                };
                let got = rgb(&img, x, y);
                println!(
                    "{name}: pixel ({x}, {y}) = {got:?}, hand value {:?} ({:.2} LSB)",
                    rgb_u8(want),
                    want.x * 255.0
                );
                check(
                    common::channel_diff(got, rgb_u8(want)) <= 2,
                    &name,
                    &img,
                    None,
                    || format!("pixel ({x}, {y}) is {got:?}, hand value {:?}", rgb_u8(want)),
                );
                values.push(i32::from(got[0]));
            }
            let drop = values[0] - values[1];
            let peak = i32::from(to_u8(colour(reflection, highlight).x));
            println!(
                "mid-triangle highlight ({}, {}): Phong shading {} vs Gouraud {}: {drop} LSB \
                 darker; the equation with specular factor 1 gives {peak}",
                set_name(set),
                reflection_name(reflection),
                values[0],
                values[1]
            );
            if set == ShaderSet::Corrected {
                // Near-max specular: within 2 LSB of the equation with a specular factor 1.
                assert!(
                    values[0] >= peak - 2,
                    "Phong shading lost the highlight: {values:?}, peak {peak}"
                );
                assert!(drop > 100, "Gouraud is only {drop} LSB darker: {values:?}");
            } else {
                // The tutorial's own Phong shading (L and V normalized per vertex and
                // interpolated) misses most of this highlight with the light this close
                // (the reason for correction C1); the value above matched the evaluation
                // of its method. Measured: 131 (Blinn-Phong) and 78 (Phong) against 238.
                assert!(
                    values[0] < peak - 50,
                    "the tutorial set unexpectedly keeps the highlight: {values:?}, peak {peak}"
                );
            }
        }
    }
}

// ------------------------------------------------ 5. flat methods give one image ---

/// The two flat methods (duplicated vertices with CPU face normals, or a geometry shader)
/// give the same image: same coverage, and within 1 LSB on all but a tiny fraction.
///
/// Measured on llvmpipe (Mesa 22.3.6, LLVM 15, 256x256): the images are identical (0
/// pixels differ at all; 27915 covered pixels on the bunny, 36936 on the sphere, both
/// sets), and the coverage is identical. The test allows 0.1% of the covered pixels to
/// differ by more than 1 LSB, for drivers that round the GPU's cross product differently.
#[test]
fn test_flat_methods_give_the_same_image() {
    let mut r = renderer();
    let shapes = [
        (
            "bunny",
            "primitive = \"bunny\"\nrotate_deg = [0.0, 30.0, 0.0]\n",
        ),
        (
            "sphere",
            "primitive = \"sphere\"\nsegments = 48\nrings = 24\n",
        ),
    ];
    for (shape, object) in shapes {
        for set in [ShaderSet::Corrected, ShaderSet::Tutorial] {
            let images: Vec<RgbaImage> = [FlatMethod::Duplicate, FlatMethod::Geometry]
                .into_iter()
                .map(|method| {
                    let toml = format!(
                        "[output]\nwidth = 256\nheight = 256\nbackground = {bg}\n\
                         [camera]\neye = [0.0, 0.3, 3.0]\n{render}\
                         [[light]]\ntype = \"point\"\nposition = [2.0, 2.0, 2.0]\n\
                         [[object]]\n{object}[object.material]\ndiffuse = [0.7, 0.6, 0.5]\n\
                         specular = [0.5, 0.5, 0.5]\nshininess = 32.0\n",
                        bg = v3(DVec3::from(BACKGROUND)),
                        render = render_table(
                            ShadingModel::Flat,
                            ReflectionModel::BlinnPhong,
                            set,
                            method
                        ),
                    );
                    render_scene(&mut r, scene(&toml))
                })
                .collect();
            let name = format!("flat-methods-{shape}-{}", set_name(set));
            let (a, b) = (&images[0], &images[1]);
            let cov_a = coverage(a, BACKGROUND_U8);
            let cov_b = coverage(b, BACKGROUND_U8);
            let cov_diff = cov_a.iter().zip(&cov_b).filter(|(p, q)| p != q).count();
            let covered = cov_a.iter().filter(|&&c| c).count();
            let over1 = count_over(a, b, 1);
            let max = common::max_abs_diff(a, b);
            println!(
                "{name}: {covered} px covered, coverage differs on {cov_diff} px; {over1} px \
                 differ by > 1 LSB, largest difference {max} LSB"
            );
            check(covered > 10_000, &name, b, Some(a), || {
                format!("only {covered} pixels covered")
            });
            check(cov_diff == 0, &name, b, Some(a), || {
                format!("coverage differs on {cov_diff} pixels")
            });
            // 0.1% of the covered pixels may differ by more than 1 LSB (f32 rounding of
            // the face normal on the CPU vs in the geometry shader).
            check(over1 * 1000 <= covered, &name, b, Some(a), || {
                format!("{over1} pixels differ by more than 1 LSB (largest {max})")
            });
        }
    }
}

// ------------------------------------------------- 6. tutorial vs corrected set ---

/// Untextured, a directional light and no specular term: nothing the corrections change
/// is exercised, so both sets draw the same image within 1 LSB in all three shading
/// models. Measured on llvmpipe: flat identical; Gouraud and Phong largest difference
/// 1 LSB; no pixel differs by more than 1 LSB (29694 covered pixels).
#[test]
fn test_sets_agree_without_specular_under_a_directional_light() {
    let mut r = renderer();
    for shading in [
        ShadingModel::Flat,
        ShadingModel::Gouraud,
        ShadingModel::Phong,
    ] {
        let images: Vec<RgbaImage> = [ShaderSet::Tutorial, ShaderSet::Corrected]
            .into_iter()
            .map(|set| {
                let toml = format!(
                    "[output]\nwidth = 256\nheight = 256\nbackground = {bg}\n{render}\
                     [[light]]\ntype = \"directional\"\ndirection = [-0.5, -0.7, -1.0]\n\
                     ambient = [0.15, 0.15, 0.15]\n\
                     [[object]]\nprimitive = \"bunny\"\nrotate_deg = [0.0, 20.0, 0.0]\n\
                     [object.material]\ndiffuse = [0.8, 0.7, 0.6]\nspecular = [0.0, 0.0, 0.0]\n",
                    bg = v3(DVec3::from(BACKGROUND)),
                    render = render_table(
                        shading,
                        ReflectionModel::BlinnPhong,
                        set,
                        FlatMethod::Duplicate
                    ),
                );
                render_scene(&mut r, scene(&toml))
            })
            .collect();
        let name = format!("sets-agree-{}", shading_name(shading));
        let over = count_over(&images[1], &images[0], 1);
        let max = common::max_abs_diff(&images[1], &images[0]);
        let covered = coverage(&images[0], BACKGROUND_U8)
            .iter()
            .filter(|&&c| c)
            .count();
        println!("{name}: {covered} px covered; {over} px differ by > 1 LSB, largest {max} LSB");
        assert!(covered > 10_000, "{name}: only {covered} px covered");
        common::assert_images_close(&name, &images[1], &images[0], 1, 0);
    }
}

/// A triangle of the test's own copy of a mesh, world space.
#[derive(Clone, Copy)]
struct Tri {
    p: [DVec3; 3],
    n: [DVec3; 3],
}

/// `primitive = "sphere"` built here from its documented definition: vertex (i, j) at
/// theta = pi i / rings, phi = 2 pi j / segments, position = normal =
/// (sin theta cos phi, cos theta, -sin theta sin phi); quads (a, b, c, d) =
/// ((i, j), (i+1, j), (i+1, j+1), (i, j+1)) give (a, b, c) except in the last row and
/// (a, c, d) except in the first.
fn sphere_triangles(segments: u32, rings: u32) -> Vec<Tri> {
    let vertex = |i: u32, j: u32| {
        let theta = std::f64::consts::PI * f64::from(i) / f64::from(rings);
        let phi = std::f64::consts::TAU * f64::from(j) / f64::from(segments);
        DVec3::new(
            theta.sin() * phi.cos(),
            theta.cos(),
            -theta.sin() * phi.sin(),
        )
    };
    let mut out = Vec::new();
    for i in 0..rings {
        for j in 0..segments {
            let (a, b, c, d) = (
                vertex(i, j),
                vertex(i + 1, j),
                vertex(i + 1, j + 1),
                vertex(i, j + 1),
            );
            if i + 1 != rings {
                out.push(Tri {
                    p: [a, b, c],
                    n: [a, b, c],
                });
            }
            if i != 0 {
                out.push(Tri {
                    p: [a, c, d],
                    n: [a, c, d],
                });
            }
        }
    }
    out
}

/// The nearest triangle the ray meets, with the hit's barycentric coordinates (world
/// space, which is what perspective-correct interpolation gives).
fn ray_mesh(eye: DVec3, dir: DVec3, tris: &[Tri]) -> Option<(usize, [f64; 3])> {
    let mut best: Option<(f64, usize, [f64; 3])> = None;
    for (k, t) in tris.iter().enumerate() {
        // Moller-Trumbore.
        let (e1, e2) = (t.p[1] - t.p[0], t.p[2] - t.p[0]);
        let pv = dir.cross(e2);
        let det = e1.dot(pv);
        if det.abs() < 1e-15 {
            continue;
        }
        let tv = eye - t.p[0];
        let u = tv.dot(pv) / det;
        let qv = tv.cross(e1);
        let v = dir.dot(qv) / det;
        let dist = e2.dot(qv) / det;
        if u < 0.0 || v < 0.0 || u + v > 1.0 || dist <= 0.0 {
            continue;
        }
        if best.is_none_or(|b| dist < b.0) {
            best = Some((dist, k, [1.0 - u - v, u, v]));
        }
    }
    best.map(|(_, k, b)| (k, b))
}

/// A CPU image of a mesh under one point light with Phong shading, as the corrected set
/// computes it (N interpolated, L and V from the interpolated position per pixel) or as
/// the tutorial's shaders do (N, L and V normalized per vertex, interpolated, normalized
/// again). `None` where the pixel is not strictly inside the mesh's image (it or one of
/// its neighbours misses the mesh).
fn reference_phong(
    cam: &Camera,
    tris: &[Tri],
    light: DVec3,
    lighting: &Lighting,
    reflection: ReflectionModel,
    tutorial: bool,
) -> Vec<Option<DVec3>> {
    let (w, h) = (cam.width as u32, cam.height as u32);
    let hits: Vec<Option<(usize, [f64; 3])>> = (0..h)
        .flat_map(|y| (0..w).map(move |x| (x, y)))
        .map(|(x, y)| ray_mesh(cam.eye, cam.ray(x, y), tris))
        .collect();
    let mut out = vec![None; (w * h) as usize];
    for y in 1..h - 1 {
        for x in 1..w - 1 {
            let all_hit = (-1i32..=1).all(|dy| {
                (-1i32..=1).all(|dx| {
                    hits[((y as i32 + dy) as u32 * w + (x as i32 + dx) as u32) as usize].is_some()
                })
            });
            let Some((k, b)) = hits[(y * w + x) as usize] else {
                continue;
            };
            if !all_hit {
                continue;
            }
            let t = &tris[k];
            let lerp = |f: &dyn Fn(usize) -> DVec3| f(0) * b[0] + f(1) * b[1] + f(2) * b[2];
            let (n, l, v) = if tutorial {
                (
                    lerp(&|i| t.n[i].normalize()).normalize(),
                    lerp(&|i| (light - t.p[i]).normalize()).normalize(),
                    lerp(&|i| (cam.eye - t.p[i]).normalize()).normalize(),
                )
            } else {
                let p = lerp(&|i| t.p[i]);
                (
                    lerp(&|i| t.n[i].normalize()).normalize(),
                    (light - p).normalize(),
                    (cam.eye - p).normalize(),
                )
            };
            out[(y * w + x) as usize] = Some(lighting.colour(reflection, n, l, v));
        }
    }
    out
}

fn reference_image(w: u32, h: u32, reference: &[Option<DVec3>]) -> RgbaImage {
    RgbaImage::from_fn(w, h, |x, y| match reference[(y * w + x) as usize] {
        Some(c) => {
            let [r, g, b] = rgb_u8(c);
            Rgba([r, g, b, 255])
        }
        None => Rgba([255, 0, 255, 255]),
    })
}

/// A light close to a coarse sphere (8x4), Phong shading: the tutorial interpolates L and
/// V normalized per vertex, the corrected set computes them per fragment (C1), so the
/// images differ substantially. Each image matches its own CPU evaluation, and where the
/// two evaluations differ the images differ the same way.
#[test]
fn test_sets_differ_for_a_near_point_light_on_a_coarse_mesh() {
    let mut r = renderer();
    let light = DVec3::new(0.35, 0.55, 1.05);
    let lighting = Lighting::grey([1.0, 0.6, 0.5], 32.0, [0.1, 1.0, 1.0]);
    let tris = sphere_triangles(8, 4);
    let reflection = ReflectionModel::BlinnPhong;
    let mut renders = Vec::new();
    let mut references = Vec::new();
    for set in [ShaderSet::Corrected, ShaderSet::Tutorial] {
        let name = format!("near-light-{}", set_name(set));
        let toml = format!(
            "[output]\nwidth = 256\nheight = 256\nbackground = {bg}\n\
             [camera]\neye = [0.0, 0.4, 3.2]\n{render}\
             [[light]]\ntype = \"point\"\nposition = {light}\n{intensities}\
             [[object]]\nprimitive = \"sphere\"\nsegments = 8\nrings = 4\n{material}",
            bg = v3(DVec3::from(BACKGROUND)),
            render = render_table(ShadingModel::Phong, reflection, set, FlatMethod::Duplicate),
            light = v3(light),
            intensities = lighting.light_intensities_toml(),
            material = lighting.material_toml(),
        );
        let sc = scene(&toml);
        let cam = Camera::of(&sc);
        let img = render_scene(&mut r, sc);
        let reference = reference_phong(
            &cam,
            &tris,
            light,
            &lighting,
            reflection,
            set == ShaderSet::Tutorial,
        );
        let (w, h) = img.dimensions();
        let ref_img = reference_image(w, h, &reference);
        // Each image against its own CPU evaluation, inside the mesh's image.
        let mut n = 0usize;
        let mut over2 = 0usize;
        let mut worst = 0u8;
        for (k, c) in reference.iter().enumerate() {
            if let Some(c) = c {
                let (x, y) = (k as u32 % w, k as u32 / w);
                let d = common::channel_diff(rgb(&img, x, y), rgb_u8(*c));
                n += 1;
                worst = worst.max(d);
                if d > 2 {
                    over2 += 1;
                }
            }
        }
        println!(
            "{name}: against the CPU evaluation of its own method: {n} interior px, {over2} \
             differ by > 2 LSB, largest {worst} LSB"
        );
        check(
            n > 10_000 && over2 * 200 <= n,
            &name,
            &img,
            Some(&ref_img),
            || {
                format!(
                    "{over2} of {n} pixels differ from the CPU evaluation by > 2 LSB (largest {worst})"
                )
            },
        );
        renders.push(img);
        references.push(reference);
    }
    let (w, _) = renders[0].dimensions();
    let mut region = 0usize;
    let mut agree = 0usize;
    let mut largest = 0i32;
    for (k, (a, b)) in references[0].iter().zip(&references[1]).enumerate() {
        let (Some(a), Some(b)) = (a, b) else { continue };
        let expect = i32::from(to_u8(a.x)) - i32::from(to_u8(b.x));
        if expect.abs() <= 8 {
            continue;
        }
        region += 1;
        let (x, y) = (k as u32 % w, k as u32 / w);
        let got = i32::from(rgb(&renders[0], x, y)[0]) - i32::from(rgb(&renders[1], x, y)[0]);
        largest = largest.max(got.abs());
        if got.signum() == expect.signum() && (got - expect).abs() <= 4 {
            agree += 1;
        }
    }
    println!(
        "near light: the CPU evaluations differ by > 8 LSB on {region} px; the renders differ \
         the same way (sign, within 4 LSB) on {agree} of them; largest render difference \
         {largest} LSB; {} px differ by > 8 LSB in the renders",
        count_over(&renders[0], &renders[1], 8)
    );
    let name = "near-light-corrected-vs-tutorial";
    check(region >= 500, name, &renders[0], Some(&renders[1]), || {
        format!("the scene separates the sets on only {region} px")
    });
    check(
        agree * 100 >= region * 99,
        name,
        &renders[0],
        Some(&renders[1]),
        || format!("only {agree} of {region} px differ in the expected direction"),
    );
}

// ---------------------------------------------------------- 7. texture orientation ---

/// Samples an 8-bit image as GL does with GL_LINEAR and GL_REPEAT, with the image uploaded
/// so that texcoord (0, 0) is its bottom-left (texel row t counts from the bottom).
fn sample_bilinear(img: &RgbaImage, uv: DVec2) -> DVec3 {
    let (w, h) = (i64::from(img.width()), i64::from(img.height()));
    let s = uv.x * w as f64 - 0.5;
    let t = uv.y * h as f64 - 0.5;
    let (i0, j0) = (s.floor(), t.floor());
    let (a, b) = (s - i0, t - j0);
    let texel = |i: i64, j: i64| {
        let (i, j) = (i.rem_euclid(w) as u32, j.rem_euclid(h) as u32);
        let p = img.get_pixel(i, img.height() - 1 - j);
        DVec3::new(p[0].into(), p[1].into(), p[2].into()) / 255.0
    };
    let (i0, j0) = (i0 as i64, j0 as i64);
    (texel(i0, j0) * (1.0 - a) + texel(i0 + 1, j0) * a) * (1.0 - b)
        + (texel(i0, j0 + 1) * (1.0 - a) + texel(i0 + 1, j0 + 1) * a) * b
}

/// Ambient light only (ambient 1, material ambient 1, no diffuse, no specular), so that
/// the image is the texture itself.
const AMBIENT_ONLY: &str = "[[light]]\ntype = \"point\"\nposition = [0.0, 0.0, 5.0]\n\
    ambient = [1.0, 1.0, 1.0]\ndiffuse = [0.0, 0.0, 0.0]\nspecular = [0.0, 0.0, 0.0]\n";

/// Compares a textured render of the plane z = `face_z` facing +Z, whose texcoords are
/// (u, v) = ((x + 1) / 2, (y + 1) / 2), against GL_LINEAR sampling done here.
fn check_textured_face(
    name: &str,
    img: &RgbaImage,
    cam: &Camera,
    texture: &RgbaImage,
    face_z: f64,
) {
    let (w, h) = img.dimensions();
    let mut expected = RgbaImage::from_pixel(w, h, Rgba([255, 0, 255, 255]));
    let (mut n, mut over2, mut worst) = (0usize, 0usize, 0u8);
    let square = [
        DVec3::new(-1.0, -1.0, face_z),
        DVec3::new(1.0, -1.0, face_z),
        DVec3::new(1.0, 1.0, face_z),
        DVec3::new(-1.0, 1.0, face_z),
    ]
    .map(|p| cam.project(p));
    for y in 0..h {
        for x in 0..w {
            if inside_margin(centre(x, y), &square) < 1.5 {
                continue;
            }
            let q = ray_plane(
                cam.eye,
                cam.ray(x, y),
                DVec3::new(0.0, 0.0, face_z),
                DVec3::Z,
            )
            .expect("the face is in front of the camera");
            let uv = DVec2::new((q.x + 1.0) / 2.0, (q.y + 1.0) / 2.0);
            let [r, g, b] = rgb_u8(sample_bilinear(texture, uv));
            expected.put_pixel(x, y, Rgba([r, g, b, 255]));
            let d = common::channel_diff(rgb(img, x, y), [r, g, b]);
            n += 1;
            worst = worst.max(d);
            if d > 2 {
                over2 += 1;
            }
        }
    }
    println!(
        "{name}: {n} px of the face against GL_LINEAR sampling in f64: {over2} differ by > 2 \
         LSB, largest {worst} LSB"
    );
    // 0.5% may differ by more than 2 LSB (the rasterizer's fixed-point texcoords and
    // filter weights at sharp texel edges); measured on llvmpipe: none, largest 1 LSB.
    check(
        n > 20_000 && over2 * 200 <= n,
        name,
        img,
        Some(&expected),
        || {
            format!(
                "{over2} of {n} face pixels differ from the sampled texture by > 2 LSB \
                 (largest {worst})"
            )
        },
    );
}

/// The checker plane: texcoord (0, 1), the image's top-left (red) cell, lands at the
/// top-left of the quad on screen and (1, 0), the bottom-right (blue) cell, at its
/// bottom-right; the whole face matches the texture sampled here.
#[test]
fn test_texture_orientation_on_the_checker_plane() {
    let mut r = renderer();
    let texture = image::open(format!("{}/assets/textures/checker.png", common::ROOT))
        .expect("checker.png")
        .to_rgba8();
    assert_eq!(
        texture.get_pixel(0, 0).0,
        [255, 0, 0, 255],
        "asset: red top-left"
    );
    assert_eq!(
        texture.get_pixel(255, 255).0,
        [0, 0, 255, 255],
        "asset: blue bottom-right"
    );
    for set in [ShaderSet::Corrected, ShaderSet::Tutorial] {
        let name = format!("texture-checker-{}", set_name(set));
        // The plane (XZ, facing +Y, u along +X, v along -Z) turned by Rx(90) into the XY
        // plane facing +Z, with v along +Y: (u, v) = ((x + 1) / 2, (y + 1) / 2).
        let toml = format!(
            "[output]\nwidth = 256\nheight = 256\nbackground = {bg}\n{render}{AMBIENT_ONLY}\
             [[object]]\nprimitive = \"plane\"\nrotate_deg = [90.0, 0.0, 0.0]\n\
             [object.material]\nambient = [1.0, 1.0, 1.0]\ndiffuse = [0.0, 0.0, 0.0]\n\
             specular = [0.0, 0.0, 0.0]\ntexture = \"assets/textures/checker.png\"\n",
            bg = v3(DVec3::from(BACKGROUND)),
            render = render_table(
                ShadingModel::Phong,
                ReflectionModel::BlinnPhong,
                set,
                FlatMethod::Duplicate
            ),
        );
        let sc = scene(&toml);
        let cam = Camera::of(&sc);
        let img = render_scene(&mut r, sc);
        // Cell centres: top-left cell at uv (1/16, 15/16) -> world (-7/8, 7/8).
        let probe = |x: f64, y: f64| {
            let (i, j) = cam.pixel_of(DVec3::new(x, y, 0.0));
            (i, j, rgb(&img, i, j))
        };
        let (i, j, top_left) = probe(-0.875, 0.875);
        let (_, _, bottom_right) = probe(0.875, -0.875);
        let (_, _, top_right) = probe(0.875, 0.875);
        let (_, _, bottom_left) = probe(-0.875, -0.875);
        println!(
            "{name}: top-left cell at ({i}, {j}) {top_left:?}, bottom-right {bottom_right:?}, \
             top-right {top_right:?}, bottom-left {bottom_left:?}"
        );
        check(
            i < 128 && j < 128 && top_left == [255, 0, 0],
            &name,
            &img,
            None,
            || format!("the image's top-left of the quad is {top_left:?}, not red"),
        );
        check(bottom_right == [0, 0, 255], &name, &img, None, || {
            format!("the bottom-right of the quad is {bottom_right:?}, not blue")
        });
        // The other two corner cells are grey (light or dark), not red or blue.
        for (corner, c) in [("top-right", top_right), ("bottom-left", bottom_left)] {
            check(c[0] == c[1] && c[1] == c[2], &name, &img, None, || {
                format!("the {corner} cell is {c:?}, not grey")
            });
        }
        check_textured_face(&name, &img, &cam, &texture, 0.0);
    }
}

/// The textured crate (its MTL's map_Kd): the front face (+Z) seen head-on shows the
/// texture upright and unmirrored, the red F in its upper-left.
#[test]
fn test_texture_orientation_on_the_crate() {
    let mut r = renderer();
    let texture = image::open(format!("{}/assets/textures/crate.png", common::ROOT))
        .expect("crate.png")
        .to_rgba8();
    // The F's stem, image pixels x in [40, 54), y in [36, 108) (assets/tools/
    // make_textured.py); its middle, well inside.
    assert_eq!(rgb(&texture, 47, 70), [205, 28, 24], "asset: F stem");
    for set in [ShaderSet::Corrected, ShaderSet::Tutorial] {
        let name = format!("texture-crate-{}", set_name(set));
        let toml = format!(
            "[output]\nwidth = 256\nheight = 256\nbackground = {bg}\n\
             [camera]\neye = [0.0, 0.0, 3.6]\n{render}{AMBIENT_ONLY}\
             [[object]]\nmesh = \"assets/models/crate.obj\"\n\
             [object.material]\nambient = [1.0, 1.0, 1.0]\ndiffuse = [0.0, 0.0, 0.0]\n\
             specular = [0.0, 0.0, 0.0]\n",
            bg = v3(DVec3::from(BACKGROUND)),
            render = render_table(
                ShadingModel::Gouraud,
                ReflectionModel::BlinnPhong,
                set,
                FlatMethod::Duplicate
            ),
        );
        let sc = scene(&toml);
        let cam = Camera::of(&sc);
        let img = render_scene(&mut r, sc);
        // Texel (47, 70) is at uv ((47.5) / 256, 1 - 70.5 / 256), i.e. x = 2u - 1,
        // y = 2v - 1 on the face z = 1: upper-left on screen.
        let (u, v) = (47.5 / 256.0, 1.0 - 70.5 / 256.0);
        let (i, j) = cam.pixel_of(DVec3::new(2.0 * u - 1.0, 2.0 * v - 1.0, 1.0));
        let stem = rgb(&img, i, j);
        // Where a vertically flipped texture would put it.
        let (fi, fj) = cam.pixel_of(DVec3::new(2.0 * u - 1.0, 1.0 - 2.0 * v, 1.0));
        let flipped = rgb(&img, fi, fj);
        println!(
            "{name}: F stem at ({i}, {j}) = {stem:?}; flipped place ({fi}, {fj}) = {flipped:?}"
        );
        check(
            i < 128 && j < 128 && common::channel_diff(stem, [205, 28, 24]) <= 2,
            &name,
            &img,
            None,
            || format!("the F's stem should be red (205, 28, 24) at ({i}, {j}), got {stem:?}"),
        );
        check(
            common::channel_diff(flipped, [205, 28, 24]) > 50,
            &name,
            &img,
            None,
            || format!("the flipped place ({fi}, {fj}) is red too: {flipped:?}"),
        );
        check_textured_face(&name, &img, &cam, &texture, 1.0);

        // Magnified (about 4 screen pixels per texel) on the F's corner: GL_LINEAR
        // magnification, not only minification, matches the sampling done here.
        let close = toml.replace(
            "eye = [0.0, 0.0, 3.6]",
            "eye = [-0.45, 0.45, 1.6]\ntarget = [-0.45, 0.45, 1.0]",
        );
        let sc = scene(&close);
        let cam = Camera::of(&sc);
        let img = render_scene(&mut r, sc);
        check_textured_face(&format!("{name}-magnified"), &img, &cam, &texture, 1.0);
    }
}

/// How each set combines the texture with the lighting, on the checker plane under flat
/// shading and a directional light (so that every term is constant per triangle and
/// known): the corrected set modulates ambient + diffuse and adds specular on top (C4),
/// `C = T (A + D) + S`; the tutorial's shaders multiply all three, `C = T (A + D + S)`.
/// S is evaluated at each triangle's last vertex.
#[test]
fn test_texture_modulates_as_each_set_says() {
    let mut r = renderer();
    let texture = image::open(format!("{}/assets/textures/checker.png", common::ROOT))
        .expect("checker.png")
        .to_rgba8();
    let lighting = Lighting::grey([0.3, 0.5, 0.35], 2.0, [1.0, 1.0, 1.0]);
    let travels = DVec3::new(0.3, -0.2, -1.0);
    let l = -travels.normalize();
    let n = DVec3::Z;
    // The plane turned by Rx(90): corners a(-1,-1) b(1,-1) c(1,1) d(-1,1) at z = 0;
    // triangles (a, b, c) below the diagonal y = x, last vertex c, and (a, c, d) above it,
    // last vertex d.
    let last = [DVec3::new(1.0, 1.0, 0.0), DVec3::new(-1.0, 1.0, 0.0)];
    for (set, method) in [
        (ShaderSet::Corrected, FlatMethod::Duplicate),
        (ShaderSet::Corrected, FlatMethod::Geometry),
        (ShaderSet::Tutorial, FlatMethod::Duplicate),
        (ShaderSet::Tutorial, FlatMethod::Geometry),
    ] {
        let name = format!(
            "texture-modulation-{}-{}",
            set_name(set),
            method_name(method)
        );
        let toml = format!(
            "[output]\nwidth = 256\nheight = 256\nbackground = {bg}\n{render}\
             [[light]]\ntype = \"directional\"\ndirection = {dir}\n{intensities}\
             [[object]]\nprimitive = \"plane\"\nrotate_deg = [90.0, 0.0, 0.0]\n{material}\
             texture = \"assets/textures/checker.png\"\n",
            bg = v3(DVec3::from(BACKGROUND)),
            render = render_table(ShadingModel::Flat, ReflectionModel::BlinnPhong, set, method),
            dir = v3(travels),
            intensities = lighting.light_intensities_toml(),
            material = lighting.material_toml(),
        );
        let sc = scene(&toml);
        let cam = Camera::of(&sc);
        let img = render_scene(&mut r, sc);
        let (w, h) = img.dimensions();
        let ambient_diffuse =
            lighting.mat_ambient * lighting.light_ambient + lighting.mat_diffuse * n.dot(l);
        let specular: Vec<DVec3> = last
            .iter()
            .map(|p| {
                lighting.mat_specular
                    * lighting.specular_term(
                        ReflectionModel::BlinnPhong,
                        n,
                        l,
                        (cam.eye - *p).normalize(),
                    )
            })
            .collect();
        let square = [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)]
            .map(|(x, y)| cam.project(DVec3::new(x, y, 0.0)));
        let diagonal =
            [DVec3::new(-1.0, -1.0, 0.0), DVec3::new(1.0, 1.0, 0.0)].map(|p| cam.project(p));
        let mut expected = RgbaImage::from_pixel(w, h, Rgba([255, 0, 255, 255]));
        let (mut count, mut over, mut worst, mut other_set_off) = (0usize, 0usize, 0u8, 0usize);
        for y in 0..h {
            for x in 0..w {
                let q2 = centre(x, y);
                let off_diagonal = (diagonal[1] - diagonal[0]).perp_dot(q2 - diagonal[0])
                    / (diagonal[1] - diagonal[0]).length();
                if inside_margin(q2, &square) < 1.5 || off_diagonal.abs() < 1.5 {
                    continue;
                }
                let q = ray_plane(cam.eye, cam.ray(x, y), DVec3::ZERO, n).expect("hits");
                let t = sample_bilinear(&texture, DVec2::new((q.x + 1.0) / 2.0, (q.y + 1.0) / 2.0));
                let s = if q.y < q.x { specular[0] } else { specular[1] };
                let corrected = t * ambient_diffuse + s;
                let tutorial = t * (ambient_diffuse + s);
                let (want, other) = match set {
                    ShaderSet::Corrected => (corrected, tutorial),
                    ShaderSet::Tutorial | ShaderSet::FixedFunction => (tutorial, corrected),
                };
                let [er, eg, eb] = rgb_u8(want);
                expected.put_pixel(x, y, Rgba([er, eg, eb, 255]));
                let got = rgb(&img, x, y);
                let d = common::channel_diff(got, [er, eg, eb]);
                count += 1;
                worst = worst.max(d);
                if d > 2 {
                    over += 1;
                }
                if common::channel_diff(got, rgb_u8(other)) > 8 {
                    other_set_off += 1;
                }
            }
        }
        println!(
            "{name}: specular at the last vertices {:.4} / {:.4}; {count} px: {over} differ by \
             > 2 LSB from the set's formula (largest {worst} LSB); {other_set_off} px are > 8 \
             LSB from the other set's formula",
            specular[0].x, specular[1].x
        );
        check(
            count > 20_000 && over * 200 <= count,
            &name,
            &img,
            Some(&expected),
            || format!("{over} of {count} px differ from the formula by > 2 LSB (largest {worst})"),
        );
        // The scene tells the two formulas apart on a large part of the plane.
        assert!(other_set_off * 4 >= count, "{name}: formulas not separated");
    }
}

/// Several lights add up (C5): a directional and a point light on the flat cube; each
/// triangle's colour is the sum over the lights of ambient + diffuse at its last vertex.
#[test]
fn test_corrected_set_sums_several_lights() {
    let mut r = renderer();
    let mat = (DVec3::new(0.4, 0.5, 0.6), DVec3::new(0.8, 0.6, 0.4));
    let point = DVec3::new(-2.5, 1.5, 3.0);
    // (ambient, diffuse) of each light.
    let lights = [
        (DVec3::new(0.1, 0.05, 0.0), DVec3::new(0.6, 0.5, 0.4)),
        (DVec3::new(0.05, 0.1, 0.15), DVec3::new(0.2, 0.4, 0.6)),
    ];
    let l_dir = -DVec3::from(CUBE_LIGHT_TRAVELS).normalize();
    for method in [FlatMethod::Duplicate, FlatMethod::Geometry] {
        let name = format!("two-lights-{}", method_name(method));
        let toml = format!(
            "[output]\nwidth = 256\nheight = 256\nbackground = {bg}\n\
             [camera]\neye = [0.0, 0.0, 6.0]\nfovy_deg = 40.0\n{render}\
             [[light]]\ntype = \"directional\"\ndirection = {dir}\nambient = {a0}\n\
             diffuse = {d0}\nspecular = [0.0, 0.0, 0.0]\n\
             [[light]]\ntype = \"point\"\nposition = {point}\nambient = {a1}\ndiffuse = {d1}\n\
             specular = [0.0, 0.0, 0.0]\n\
             [[object]]\nprimitive = \"cube\"\nrotate_deg = {rot}\n\
             [object.material]\nambient = {ma}\ndiffuse = {md}\n",
            bg = v3(DVec3::from(BACKGROUND)),
            render = render_table(
                ShadingModel::Flat,
                ReflectionModel::BlinnPhong,
                ShaderSet::Corrected,
                method
            ),
            dir = v3(DVec3::from(CUBE_LIGHT_TRAVELS)),
            a0 = v3(lights[0].0),
            d0 = v3(lights[0].1),
            point = v3(point),
            a1 = v3(lights[1].0),
            d1 = v3(lights[1].1),
            rot = v3(DVec3::from(CUBE_ROTATE)),
            ma = v3(mat.0),
            md = v3(mat.1),
        );
        let sc = scene(&toml);
        let cam = Camera::of(&sc);
        let img = render_scene(&mut r, sc);
        let mut checked = 0;
        for face in cube_world_faces() {
            let centre_w = face.corners.iter().sum::<DVec3>() / 4.0;
            if (cam.eye - centre_w).dot(face.normal) <= 0.0 {
                continue;
            }
            for tri in [[0, 1, 2], [0, 2, 3]] {
                let last = face.corners[tri[2]];
                let nl = [
                    face.normal.dot(l_dir),
                    face.normal.dot((point - last).normalize()),
                ];
                let c: DVec3 = (0..2)
                    .map(|i| mat.0 * lights[i].0 + mat.1 * lights[i].1 * nl[i].clamp(0.0, 1.0))
                    .sum();
                let want = rgb_u8(c);
                let poly = tri.map(|k| cam.project(face.corners[k]));
                let px = interior_pixels(&img, &poly, 2.0);
                let worst = px
                    .iter()
                    .map(|p| common::channel_diff(p.2, want))
                    .max()
                    .unwrap_or(255);
                println!(
                    "{name}: face {} triangle {tri:?}: {} px, N.L = {:.3} / {:.3}, hand value \
                     {want:?}, error {worst} LSB",
                    face.name,
                    px.len(),
                    nl[0],
                    nl[1]
                );
                check(px.len() > 300 && worst <= 1, &name, &img, None, || {
                    format!(
                        "face {} triangle {tri:?}: want {want:?}, error {worst} LSB",
                        face.name
                    )
                });
                checked += 1;
            }
        }
        assert_eq!(checked, 6, "{name}");
    }
}

// ------------------------------------------------------ 8. readback orientation ---

/// The image's top rows show the top of the world and its left columns the left: a red
/// sphere above the centre and a green one to the lower right land where pixel-centre
/// rays meet them.
#[test]
fn test_readback_orientation() {
    let red = (DVec3::new(0.0, 0.8, 0.0), 0.25);
    let green = (DVec3::new(0.8, -0.6, 0.0), 0.25);
    let object = |(c, r): (DVec3, f64), colour: &str| {
        format!(
            "[[object]]\nprimitive = \"sphere\"\nsegments = 64\nrings = 32\ntranslate = {}\n\
             scale = [{r:?}, {r:?}, {r:?}]\n[object.material]\nambient = {colour}\n\
             diffuse = [0.0, 0.0, 0.0]\nspecular = [0.0, 0.0, 0.0]\n",
            v3(c)
        )
    };
    let toml = format!(
        "[output]\nwidth = 256\nheight = 192\nbackground = [0.0, 0.0, 0.0]\n\
         [render]\nshading = \"flat\"\n{AMBIENT_ONLY}{}{}",
        object(red, "[1.0, 0.0, 0.0]"),
        object(green, "[0.0, 1.0, 0.0]"),
    );
    let sc = scene(&toml);
    let cam = Camera::of(&sc);
    let img = render_scene(&mut renderer(), sc);
    let (w, h) = img.dimensions();
    for ((c, radius), channel, label) in [(red, 0, "red"), (green, 1, "green")] {
        let (mut got, mut n_got) = (DVec2::ZERO, 0.0);
        let (mut want, mut n_want) = (DVec2::ZERO, 0.0);
        for y in 0..h {
            for x in 0..w {
                if rgb(&img, x, y)[channel] > 128 {
                    got += centre(x, y);
                    n_got += 1.0;
                }
                if ray_sphere(cam.eye, cam.ray(x, y), c, radius).is_some() {
                    want += centre(x, y);
                    n_want += 1.0;
                }
            }
        }
        let (got, want) = (got / n_got, want / n_want);
        println!(
            "readback: {label} sphere centroid {got:.2} ({n_got} px), rays {want:.2} ({n_want} px)"
        );
        check(
            n_got > 100.0 && (got - want).length() < 1.0,
            "readback-orientation",
            &img,
            None,
            || format!("the {label} sphere is at {got} in the image, expected {want}"),
        );
    }
    // Top half of the world, top rows of the image.
    let (_, red_row) = cam.pixel_of(red.0);
    assert!(red_row < h / 2, "red sphere row {red_row}");
}

/// The tests' scene helper parses what they write (guards the helpers themselves).
#[test]
fn test_helpers_build_the_scenes_they_describe() {
    let s: Scene = scene(&cube_toml(
        &cube_lighting(0.0, 16.0),
        ShaderSet::Corrected,
        FlatMethod::Geometry,
    ));
    assert_eq!(s.render.flat_method, FlatMethod::Geometry);
    assert_eq!(s.objects[0].rotate_deg, [30.0, -40.0, 0.0]);
    // The rotation written out here is the model matrix's.
    let m = s.objects[0].model_matrix_f64();
    let rot = rotation(CUBE_ROTATE);
    for v in [DVec3::X, DVec3::Y, DVec3::Z] {
        assert!((m.transform_vector3(v) - rot * v).length() < 1e-6);
    }
}
