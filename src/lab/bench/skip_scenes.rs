//! The scenes of the skips suite ([`super::skips`]), as scene-file text: each has
//! something for one skip to leave out.

use std::fmt::Write as _;

use crate::scene::lighting::ShadingModel;

/// `n x m` objects of `shape` (TOML lines) on a grid in the plane z = 0, `step` apart.
pub(super) fn grid_scene(
    shape: &str,
    (n, m): (usize, usize),
    step: f64,
    scale: f64,
    eye_z: f64,
    size: (u32, u32),
    shading: ShadingModel,
) -> String {
    let mut t = format!(
        "[output]\nwidth = {}\nheight = {}\n[camera]\neye = [0.0, 0.0, {eye_z}]\n\
         [render]\nshading = \"{shading}\"\n[[light]]\nposition = [2.0, 2.0, 12.0]\n",
        size.0, size.1
    );
    for i in 0..n {
        for j in 0..m {
            let x = (i as f64 - (n - 1) as f64 / 2.0) * step;
            let y = (j as f64 - (m - 1) as f64 / 2.0) * step;
            let _ = write!(
                t,
                "[[object]]\n{shape}\ntranslate = [{x:.4}, {y:.4}, 0.0]\nrotate_deg = [20.0, 30.0, 0.0]\nscale = [{scale}, {scale}, {scale}]\n"
            );
        }
    }
    t
}

/// Spheres one behind the other along the view axis, listed farthest first (the worst
/// order for early depth rejection), each covering most of the image.
pub(super) fn depth_stack(count: usize, size: (u32, u32)) -> String {
    let mut t = format!(
        "[output]\nwidth = {}\nheight = {}\n[camera]\neye = [0.0, 0.0, 3.0]\n\
         [render]\nshading = \"phong\"\n[[light]]\nposition = [2.0, 2.0, 4.0]\n",
        size.0, size.1
    );
    for k in 0..count {
        let z = -(count as f64 - 1.0 - k as f64) * 0.6;
        let _ = write!(
            t,
            "[[object]]\nprimitive = \"sphere\"\nsegments = 64\nrings = 32\ntranslate = [{:.2}, 0.0, {z:.2}]\n",
            0.1 * k as f64
        );
    }
    t
}

/// Heavy spheres (`segments` around) on a `cols x rows` grid at z = 0 and a wall (a flat
/// box) covering the view at `wall_z`: in front of them (z > 0: all hidden) or behind
/// them (nothing hidden). Camera at z = 6.
pub(super) fn wall_scene(
    (cols, rows): (usize, usize),
    segments: u32,
    wall_z: f64,
    size: (u32, u32),
) -> String {
    let mut t = grid_scene(
        &format!(
            "primitive = \"sphere\"\nsegments = {segments}\nrings = {}",
            segments / 2
        ),
        (cols, rows),
        0.5,
        0.2,
        6.0,
        size,
        ShadingModel::Phong,
    );
    let _ = write!(
        t,
        "[[object]]\nprimitive = \"cube\"\ntranslate = [0.0, 0.0, {wall_z}]\nscale = [4.0, 3.0, 0.05]\n"
    );
    t
}

/// Spheres of radius 0.5, 0.6, ... about one centre, the smallest listed first
/// (`inside_out`: the centres tie, so the front-to-back order keeps the worst order and
/// each larger shell is shaded over the smaller ones) or last (the best order).
pub(super) fn nested_shells(count: usize, inside_out: bool, size: (u32, u32)) -> String {
    let mut t = format!(
        "[output]\nwidth = {}\nheight = {}\n[camera]\neye = [0.0, 0.0, 4.0]\n\
         [render]\nshading = \"phong\"\n[[light]]\nposition = [2.0, 2.0, 4.0]\n",
        size.0, size.1
    );
    for k in 0..count {
        let r = 0.5 + 0.1 * if inside_out { k } else { count - 1 - k } as f64;
        let _ = write!(
            t,
            "[[object]]\nprimitive = \"sphere\"\nsegments = 64\nrings = 32\nscale = [{r:.2}, {r:.2}, {r:.2}]\n"
        );
    }
    t
}

/// A sphere near the eye and `far` small ones far behind it in a row, all of `segments`
/// segments (level of detail's scene).
pub(crate) fn lod_scene(far: usize, segments: u32, big: (u32, u32)) -> String {
    let mut text = format!(
        "[output]\nwidth = {}\nheight = {}\n[camera]\neye = [0, 0, 4]\n\
         [render]\nshading = \"phong\"\n[[light]]\nposition = [3, 4, 6]\n\
         [[object]]\nprimitive = \"sphere\"\nsegments = {segments}\nrings = {}\n",
        big.0,
        big.1,
        segments / 2
    );
    for k in 0..far {
        let x = -11.0 + 22.0 * k as f64 / (far - 1) as f64;
        text.push_str(&format!(
            "[[object]]\nprimitive = \"sphere\"\nsegments = {segments}\nrings = {}\n\
             translate = [{x:?}, 5.0, -30.0]\nscale = [0.6, 0.6, 0.6]\n",
            segments / 2
        ));
    }
    text
}
