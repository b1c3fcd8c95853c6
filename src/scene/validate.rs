//! Validation: every value of a [`Scene`] in its range, the error naming the key
//! ([`Scene::validate`]). What each shader set can honour is checked by that set
//! (`crate::pipeline::check`), not here.

use glam::{DVec3, Vec3};

use crate::error::{Error, Result};
use crate::scene::{
    Camera, Light, LightSource, MAX_COORDINATE, MAX_FIXED_FUNCTION_EXPONENT, MAX_LIGHTS,
    MAX_SEGMENTS, MAX_SIZE, MAX_TRIANGLE_LIMIT, Object, Output, Scene, Shape,
};

impl Scene {
    /// Checks every value's range; the error names the offending key, such as
    /// `object[0].material.shininess`.
    pub(crate) fn validate(&self) -> Result<()> {
        validate_output(&self.output)?;
        validate_camera(&self.camera)?;
        let t = self.limits.max_triangles;
        if !(1..=MAX_TRIANGLE_LIMIT).contains(&t) {
            return Err(Error::invalid(
                "limits.max_triangles",
                format!("must be in 1..={MAX_TRIANGLE_LIMIT}, got {t}"),
            ));
        }
        let p = self.render.point_size.0;
        if !(crate::scene::PointSize::MIN..=crate::scene::PointSize::MAX).contains(&p) {
            return Err(Error::invalid(
                "render.point_size",
                format!(
                    "must be a number of pixels in {}..={}, got {p}",
                    crate::scene::PointSize::MIN,
                    crate::scene::PointSize::MAX
                ),
            ));
        }
        let n = self.lights.len();
        if n == 0 || n > MAX_LIGHTS {
            return Err(Error::invalid(
                "light",
                format!("1 to {MAX_LIGHTS} lights are supported, got {n}"),
            ));
        }
        for (i, light) in self.lights.iter().enumerate() {
            validate_light(&format!("light[{i}]"), light)?;
        }
        if let Some(a) = self.lighting.global_ambient {
            check_colour("lighting.global_ambient", a)?;
        }
        if self.objects.is_empty() {
            return Err(Error::invalid(
                "object",
                "the scene needs at least one [[object]]",
            ));
        }
        for (i, object) in self.objects.iter().enumerate() {
            validate_object(&format!("object[{i}]"), object)?;
        }
        Ok(())
    }
}

/// The image size and background.
fn validate_output(out: &Output) -> Result<()> {
    for (key, v) in [("output.width", out.width), ("output.height", out.height)] {
        if !(1..=MAX_SIZE).contains(&v) {
            return Err(Error::invalid(
                key,
                format!("must be in 1..={MAX_SIZE}, got {v}"),
            ));
        }
    }
    check_colour("output.background", out.background)?;
    Ok(())
}

/// The camera's positions, field of view, clip planes and orientation.
///
/// A camera still to be fitted (`fit`) has only its field of view and up direction checked:
/// the rest is computed when the scene is loaded, and checked then.
fn validate_camera(cam: &Camera) -> Result<()> {
    check_vec("camera.up", cam.up)?;
    if cam.fit {
        check_fovy(cam.fovy_deg)?;
        if cam.up == [0.0; 3] {
            return Err(Error::invalid("camera.up", "must be nonzero"));
        }
        return Ok(());
    }
    check_position("camera.eye", cam.eye)?;
    check_position("camera.target", cam.target)?;
    check_fovy(cam.fovy_deg)?;
    check_finite("camera.near", cam.near)?;
    check_finite("camera.far", cam.far)?;
    if cam.near <= 0.0 {
        return Err(Error::invalid(
            "camera.near",
            format!("must be > 0, got {}", cam.near),
        ));
    }
    if cam.far <= cam.near {
        return Err(Error::invalid(
            "camera.far",
            format!(
                "must be greater than camera.near ({}), got {}",
                cam.near, cam.far
            ),
        ));
    }
    let view = DVec3::from(cam.target) - DVec3::from(cam.eye);
    if view.length_squared() == 0.0 {
        return Err(Error::invalid(
            "camera.target",
            "must differ from camera.eye",
        ));
    }
    let up = Vec3::from(cam.up).as_dvec3();
    if up.length_squared() == 0.0 {
        return Err(Error::invalid("camera.up", "must be nonzero"));
    }
    if view.normalize().cross(up.normalize()).length() < 1e-6 {
        return Err(Error::invalid(
            "camera.up",
            "must not be parallel to the view direction (camera.target - camera.eye)",
        ));
    }
    Ok(())
}

fn check_fovy(fovy_deg: f32) -> Result<()> {
    check_finite("camera.fovy_deg", fovy_deg)?;
    if !(fovy_deg > 0.0 && fovy_deg < 180.0) {
        return Err(Error::invalid(
            "camera.fovy_deg",
            format!("must be strictly between 0 and 180 degrees, got {fovy_deg}"),
        ));
    }
    Ok(())
}

/// A light's position or direction and its intensities, then its fixed-function
/// parameters; `key` is `light[i]`.
fn validate_light(key: &str, light: &Light) -> Result<()> {
    match light.source {
        LightSource::Point { position } => check_position(&format!("{key}.position"), position)?,
        LightSource::Directional { direction } => {
            let k = format!("{key}.direction");
            check_vec(&k, direction)?;
            if direction == [0.0; 3] {
                return Err(Error::invalid(k, "must be nonzero"));
            }
        }
    }
    check_colour(&format!("{key}.ambient"), light.ambient)?;
    check_colour(&format!("{key}.diffuse"), light.diffuse)?;
    check_colour(&format!("{key}.specular"), light.specular)?;
    validate_light_params(key, light)
}

/// The fixed-function parameters every set checks the range of: attenuation and the spot
/// cone (OpenGL's ranges).
fn validate_light_params(key: &str, p: &Light) -> Result<()> {
    let k = format!("{key}.attenuation");
    check_colour(&k, p.attenuation)?;
    if p.attenuation == [0.0; 3] {
        return Err(Error::invalid(
            k,
            "must not be all zero (the light would be divided by zero)",
        ));
    }
    let k = format!("{key}.spot_direction");
    check_vec(&k, p.spot_direction)?;
    if p.spot_direction == [0.0; 3] {
        return Err(Error::invalid(k, "must be nonzero"));
    }
    let k = format!("{key}.spot_exponent");
    check_finite(&k, p.spot_exponent)?;
    check_fixed_exponent(&k, p.spot_exponent)?;
    let k = format!("{key}.spot_cutoff_deg");
    check_finite(&k, p.spot_cutoff_deg)?;
    if !((0.0..=90.0).contains(&p.spot_cutoff_deg) || p.spot_cutoff_deg == 180.0) {
        return Err(Error::invalid(
            k,
            format!(
                "must be in 0..=90 degrees, or 180 for no cone (OpenGL's range), got {}",
                p.spot_cutoff_deg
            ),
        ));
    }
    Ok(())
}

/// An object's shape parameters, transform and material; `key` is `object[i]`.
fn validate_object(key: &str, object: &Object) -> Result<()> {
    match &object.shape {
        Shape::Mesh(_) | Shape::Cube | Shape::Bunny => {}
        Shape::Sphere { segments, rings } => {
            check_count(&format!("{key}.segments"), *segments, 3)?;
            check_count(&format!("{key}.rings"), *rings, 2)?;
        }
        Shape::Plane { segments } => check_count(&format!("{key}.segments"), *segments, 1)?,
        Shape::Torus {
            major_radius,
            minor_radius,
            segments,
            rings,
        } => {
            check_count(&format!("{key}.segments"), *segments, 3)?;
            check_count(&format!("{key}.rings"), *rings, 3)?;
            check_finite(&format!("{key}.major_radius"), *major_radius)?;
            check_finite(&format!("{key}.minor_radius"), *minor_radius)?;
            if *minor_radius <= 0.0 {
                return Err(Error::invalid(
                    format!("{key}.minor_radius"),
                    format!("must be > 0, got {minor_radius}"),
                ));
            }
            if minor_radius >= major_radius {
                return Err(Error::invalid(
                    format!("{key}.minor_radius"),
                    format!("must be less than major_radius ({major_radius}), got {minor_radius}"),
                ));
            }
        }
    }
    check_position(&format!("{key}.translate"), object.translate)?;
    check_vec(&format!("{key}.rotate_deg"), object.rotate_deg)?;
    check_vec(&format!("{key}.scale"), object.scale)?;
    let m = &object.material;
    let key = format!("{key}.material");
    check_side(
        &key,
        [m.ambient, m.diffuse, m.specular, m.emission],
        m.shininess,
    )?;
    if let Some(b) = &m.back {
        let side = [b.ambient, b.diffuse, b.specular, b.emission];
        check_side(&format!("{key}.back"), side, b.shininess)?;
    }
    if let Some(c) = m.alpha_cutoff {
        let k = format!("{key}.alpha_cutoff");
        check_finite(&k, c)?;
        if !(0.0..=1.0).contains(&c) {
            return Err(Error::invalid(k, format!("must be in [0, 1], got {c}")));
        }
    }
    Ok(())
}

/// The checks a material side takes, `[object.material]` and `[object.material.back]`
/// alike: `colours` (ambient, diffuse, specular, emission) where set, then `shininess`
/// (finite, `>= 0`); `key` names the table.
fn check_side(key: &str, colours: [Option<[f32; 3]>; 4], shininess: Option<f32>) -> Result<()> {
    let names = ["ambient", "diffuse", "specular", "emission"];
    for (name, v) in names.into_iter().zip(colours) {
        if let Some(v) = v {
            check_colour(&format!("{key}.{name}"), v)?;
        }
    }
    if let Some(s) = shininess {
        let k = format!("{key}.shininess");
        check_finite(&k, s)?;
        if s < 0.0 {
            return Err(Error::invalid(k, format!("must be >= 0, got {s}")));
        }
    }
    Ok(())
}

fn check_finite(key: &str, v: f32) -> Result<()> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(Error::invalid(
            key,
            format!("must be a finite number, got {v}"),
        ))
    }
}

fn check_vec(key: &str, v: [f32; 3]) -> Result<()> {
    if v.iter().all(|c| c.is_finite()) {
        Ok(())
    } else {
        Err(Error::invalid(
            key,
            format!("every component must be a finite number, got {v:?}"),
        ))
    }
}

fn check_position(key: &str, v: [f64; 3]) -> Result<()> {
    if v.iter().all(|c| c.is_finite() && c.abs() <= MAX_COORDINATE) {
        Ok(())
    } else {
        Err(Error::invalid(
            key,
            format!(
                "every component must be a finite number within +-{MAX_COORDINATE:e}, got {v:?}"
            ),
        ))
    }
}

fn check_colour(key: &str, v: [f32; 3]) -> Result<()> {
    check_vec(key, v)?;
    if v.iter().all(|c| *c >= 0.0) {
        Ok(())
    } else {
        Err(Error::invalid(
            key,
            format!("every component must be >= 0, got {v:?}"),
        ))
    }
}

fn check_count(key: &str, v: u32, min: u32) -> Result<()> {
    if (min..=MAX_SEGMENTS).contains(&v) {
        Ok(())
    } else {
        Err(Error::invalid(
            key,
            format!("must be in {min}..={MAX_SEGMENTS}, got {v}"),
        ))
    }
}

/// Refuses an exponent outside the fixed-function pipeline's `0..=128`.
fn check_fixed_exponent(key: &str, v: f32) -> Result<()> {
    if (0.0..=MAX_FIXED_FUNCTION_EXPONENT).contains(&v) {
        Ok(())
    } else {
        Err(Error::invalid(
            key,
            format!(
                "the fixed-function pipeline takes 0 to {MAX_FIXED_FUNCTION_EXPONENT} \
                 (GL_MAX_SHININESS, GL_MAX_SPOT_EXPONENT), got {v}"
            ),
        ))
    }
}

#[cfg(test)]
mod tests {
    use crate::scene::tests::{CUBE, error, invalid_what, parse, scene_message};

    #[test]
    fn positions_are_f64_within_max_coordinate() {
        // 1e6 + 0.1 is not an f32 (spacing 0.0625 there): kept exactly as f64 parses it.
        let s = parse(&format!("[camera]\neye = [1000000.1, 0.0, 3.0]\n{CUBE}")).unwrap();
        assert_eq!(s.camera.eye[0], 1000000.1);
        for (text, key) in [
            ("[camera]\neye = [2e9, 0.0, 3.0]\n", "camera.eye"),
            ("[camera]\ntarget = [0.0, -1.5e9, 0.0]\n", "camera.target"),
            (
                "[[light]]\nposition = [1e10, 0.0, 0.0]\n",
                "light[0].position",
            ),
        ] {
            let m = error(&format!("{text}{CUBE}"));
            assert!(m.contains(key) && m.contains("1e9"), "{m}");
        }
        let m = error("[[object]]\nprimitive = \"cube\"\ntranslate = [0.0, 0.0, 1e300]\n");
        assert!(m.contains("object[0].translate"), "{m}");
    }

    #[test]
    fn non_finite_values_are_rejected_naming_the_key() {
        let cases = [
            ("[camera]\nfovy_deg = nan\n", "camera.fovy_deg"),
            ("[camera]\nnear = inf\n", "camera.near"),
            ("[camera]\neye = [0.0, -inf, 3.0]\n", "camera.eye"),
            (
                "[output]\nbackground = [nan, 0.0, 0.0]\n",
                "output.background",
            ),
            (
                "[[light]]\nposition = [inf, 0.0, 0.0]\n",
                "light[0].position",
            ),
            (
                "[[light]]\nspecular = [1.0, nan, 0.0]\n",
                "light[0].specular",
            ),
            // Too large for f32: becomes infinite.
            ("[camera]\nfar = 1e300\n", "camera.far"),
        ];
        for (text, key) in cases {
            let (what, message) = invalid_what(&format!("{text}{CUBE}"));
            assert_eq!(what, key, "{text}");
            assert!(message.contains("finite"), "{message}");
        }
        let object_cases = [
            ("translate = [nan, 0.0, 0.0]\n", "object[0].translate"),
            ("rotate_deg = [0.0, inf, 0.0]\n", "object[0].rotate_deg"),
            ("scale = [1.0, 1.0, -inf]\n", "object[0].scale"),
            (
                "[object.material]\nshininess = nan\n",
                "object[0].material.shininess",
            ),
            (
                "[object.material]\ndiffuse = [nan, 0.0, 0.0]\n",
                "object[0].material.diffuse",
            ),
        ];
        for (text, key) in object_cases {
            let (what, _) = invalid_what(&format!("{CUBE}{text}"));
            assert_eq!(what, key, "{text}");
        }
        let (what, _) = invalid_what("[[object]]\nprimitive = \"torus\"\nmajor_radius = nan\n");
        assert_eq!(what, "object[0].major_radius");
    }

    #[test]
    fn out_of_range_values_are_rejected_naming_the_key() {
        let cases = [
            ("[output]\nwidth = 0\n", "output.width"),
            ("[output]\nheight = 16385\n", "output.height"),
            (
                "[output]\nbackground = [0.0, -0.1, 0.0]\n",
                "output.background",
            ),
            ("[camera]\nnear = 0.0\n", "camera.near"),
            ("[camera]\nnear = -1.0\n", "camera.near"),
            ("[camera]\nnear = 2.0\nfar = 1.0\n", "camera.far"),
            ("[camera]\nnear = 2.0\nfar = 2.0\n", "camera.far"),
            ("[camera]\nfovy_deg = 0.0\n", "camera.fovy_deg"),
            ("[camera]\nfovy_deg = 180.0\n", "camera.fovy_deg"),
            ("[camera]\neye = [0.0, 0.0, 0.0]\n", "camera.target"),
            ("[camera]\nup = [0.0, 0.0, 0.0]\n", "camera.up"),
            ("[camera]\nup = [0.0, 0.0, -2.0]\n", "camera.up"),
            (
                "[[light]]\ntype = \"directional\"\ndirection = [0.0, 0.0, 0.0]\n",
                "light[0].direction",
            ),
            (
                "[[light]]\nambient = [-1.0, 0.0, 0.0]\n",
                "light[0].ambient",
            ),
            (
                "[[light]]\n[[light]]\ndiffuse = [0.0, -1.0, 0.0]\n",
                "light[1].diffuse",
            ),
        ];
        for (text, key) in cases {
            let (what, _) = invalid_what(&format!("{text}{CUBE}"));
            assert_eq!(what, key, "{text}");
        }
        let nine_lights = "[[light]]\n".repeat(9);
        assert_eq!(invalid_what(&format!("{nine_lights}{CUBE}")).0, "light");
        assert!(parse(&format!("{}{CUBE}", "[[light]]\n".repeat(8))).is_ok());

        let (what, message) = invalid_what(&format!("{CUBE}[object.material]\nshininess = -1.0\n"));
        assert_eq!(what, "object[0].material.shininess");
        assert!(message.contains(">= 0"), "{message}");
        assert!(parse(&format!("{CUBE}[object.material]\nshininess = 0.0\n")).is_ok());
        for bad in ["-0.1", "1.5", "nan"] {
            let text = format!("{CUBE}[object.material]\nalpha_cutoff = {bad}\n");
            assert_eq!(
                invalid_what(&text).0,
                "object[0].material.alpha_cutoff",
                "{bad}"
            );
        }
        for good in ["0.0", "0.25", "1.0"] {
            assert!(parse(&format!("{CUBE}[object.material]\nalpha_cutoff = {good}\n")).is_ok());
        }
        let (what, _) = invalid_what(&format!(
            "{CUBE}[[object]]\nprimitive = \"cube\"\n[object.material]\nspecular = [0.0, 0.0, -0.5]\n"
        ));
        assert_eq!(what, "object[1].material.specular");
        // Zero scale is allowed here.
        assert!(parse(&format!("{CUBE}scale = [0.0, 1.0, 1.0]\n")).is_ok());
    }

    #[test]
    fn primitive_parameter_ranges() {
        let check = |body: &str, key: &str| {
            let (what, _) = invalid_what(&format!("[[object]]\n{body}"));
            assert_eq!(what, key, "{body}");
        };
        check(
            "primitive = \"sphere\"\nsegments = 2\n",
            "object[0].segments",
        );
        check("primitive = \"sphere\"\nrings = 1\n", "object[0].rings");
        check(
            "primitive = \"sphere\"\nsegments = 4097\n",
            "object[0].segments",
        );
        check("primitive = \"torus\"\nrings = 2\n", "object[0].rings");
        check(
            "primitive = \"torus\"\nsegments = 2\n",
            "object[0].segments",
        );
        check(
            "primitive = \"torus\"\nminor_radius = 0.0\n",
            "object[0].minor_radius",
        );
        check(
            "primitive = \"torus\"\nminor_radius = 1.0\n",
            "object[0].minor_radius",
        );
        check(
            "primitive = \"torus\"\nmajor_radius = 0.5\nminor_radius = 0.6\n",
            "object[0].minor_radius",
        );
        check(
            "primitive = \"plane\"\nsegments = 0\n",
            "object[0].segments",
        );
        check(
            "primitive = \"plane\"\nsegments = 5000\n",
            "object[0].segments",
        );
        for ok in [
            "primitive = \"sphere\"\nsegments = 3\nrings = 2\n",
            "primitive = \"torus\"\nsegments = 3\nrings = 3\nmajor_radius = 0.5\nminor_radius = 0.1\n",
            "primitive = \"plane\"\nsegments = 4096\n",
        ] {
            assert!(parse(&format!("[[object]]\n{ok}")).is_ok(), "{ok}");
        }
    }

    #[test]
    fn fixed_function_keys_are_checked() {
        let m = scene_message(&format!("[lighting]\nlocalviewer = true\n{CUBE}"));
        assert!(
            m.contains("`localviewer`") && m.contains("`local_viewer`"),
            "{m}"
        );
        let m = scene_message(&format!("[lighting]\nnormals = \"unit\"\n{CUBE}"));
        assert!(m.contains("`normalize`") && m.contains("`rescale`"), "{m}");
        let m = scene_message(&format!(
            "{CUBE}[object.material.back]\ntexture = \"t.png\"\n"
        ));
        assert!(m.contains("unknown field `texture`"), "{m}");
        let cases = [
            (
                "[lighting]\nglobal_ambient = [0.0, -0.1, 0.0]\n",
                "lighting.global_ambient",
            ),
            (
                "[[light]]\nattenuation = [nan, 0.0, 0.0]\n",
                "light[0].attenuation",
            ),
            ("[[light]]\nspot_exponent = inf\n", "light[0].spot_exponent"),
        ];
        for (text, key) in cases {
            assert_eq!(invalid_what(&format!("{text}{CUBE}")).0, key, "{text}");
        }
        let (what, _) = invalid_what(&format!(
            "{CUBE}[object.material]\nemission = [-1.0, 0.0, 0.0]\n"
        ));
        assert_eq!(what, "object[0].material.emission");
        let (what, _) = invalid_what(&format!("{CUBE}[object.material.back]\nshininess = -2.0\n"));
        assert_eq!(what, "object[0].material.back.shininess");
    }

    #[test]
    fn both_material_sides_are_checked_alike() {
        for side in ["", ".back"] {
            for (text, name) in [
                ("ambient = [-1.0, 0.0, 0.0]", "ambient"),
                ("diffuse = [nan, 0.0, 0.0]", "diffuse"),
                ("specular = [0.0, -1.0, 0.0]", "specular"),
                ("emission = [0.0, 0.0, -1.0]", "emission"),
                ("shininess = -1.0", "shininess"),
                ("shininess = nan", "shininess"),
            ] {
                let (what, _) = invalid_what(&format!("{CUBE}[object.material{side}]\n{text}\n"));
                assert_eq!(what, format!("object[0].material{side}.{name}"), "{text}");
            }
        }
    }
}
