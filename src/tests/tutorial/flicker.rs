//! The tutorial's flicker, measured on the turntables of assets/scenes/tutorial/: under
//! Gouraud shading the highlight's peak comes and goes as vertices pass through it; under
//! Phong shading it stays; with 16 times the triangles Gouraud's flicker shrinks but does
//! not vanish.

use crate::lab::flicker::{Row, peaks};
use crate::scene::lighting::ShadingModel;
use crate::scene::load::LoadedScene;
use crate::tests::common::{example, renderer};

fn spread(name: &str, shading: ShadingModel) -> (u8, Row) {
    let mut s = example(&format!("tutorial/{name}.toml"));
    s.render.shading = shading;
    let scene = LoadedScene::load(s).unwrap();
    let row = Row {
        scene: name.into(),
        shading,
        peaks: peaks(&mut renderer(), &scene, 36).unwrap(),
    };
    let (min, max) = row.range();
    (max - min, row)
}

#[test]
fn gouraud_highlight_flickers_phong_highlight_stays() {
    let (coarse, c) = spread("flicker-coarse", ShadingModel::Gouraud);
    let (fine, f) = spread("flicker-fine", ShadingModel::Gouraud);
    let (phong, p) = spread("flicker-coarse", ShadingModel::Phong);
    let (phong_fine, pf) = spread("flicker-fine", ShadingModel::Phong);
    let rows = format!("{c:?}\n{f:?}\n{p:?}\n{pf:?}");
    // Gouraud: the peak goes from the diffuse base to a highlight and back.
    assert!(coarse >= 100, "{rows}");
    // Phong shading: a steady highlight, and a bright one.
    assert!(phong <= 4 && phong_fine <= 4, "{rows}");
    assert!(p.range().0 >= 180, "{rows}");
    // Below the 8-bit ceiling: a steady peak is measured, not a clipped one.
    assert!(p.range().1 < 250 && pf.range().1 < 250, "{rows}");
    // More triangles: the flicker shrinks but does not vanish.
    assert!(fine < coarse && fine >= 40, "{rows}");
}
