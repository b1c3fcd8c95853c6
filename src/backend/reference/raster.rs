//! The fixed-function part of the pipeline between the vertex (or geometry) stage and the
//! fragment stage, as OpenGL 3.3 (core) defines it and as the GL renderer sets it up:
//! clipping, perspective divide, viewport transform, rasterization with the fill rule of
//! llvmpipe's framebuffer objects (left and bottom edges, y up), perspective-correct
//! interpolation, and the depth test (`GL_LESS`, 24-bit buffer).
//!
//! Coordinates here are GL's window coordinates: x to the right, **y up**, pixel (i, j) has
//! its centre at (i + 0.5, j + 0.5), row j = 0 is the bottom of the image.

use std::ops::Range;

use glam::{DVec3, DVec4};
use rayon::prelude::*;

use crate::pipeline::cpu::{ClipVertex, FlatVaryings, Varyings};

/// Sub-pixel precision of the rasterizer: window positions are snapped to 1/256 pixel.
///
/// OpenGL leaves the sub-pixel precision to the implementation (it only has to be "at
/// least" some bits). llvmpipe (Mesa's `lp_setup_tri.c`, `FIXED_ORDER = 8`) converts each
/// vertex's window x and y to fixed point with 8 fractional bits, rounding to nearest, and
/// evaluates the three edge functions exactly in integers at the pixel centres. Whether a
/// pixel centre very close to an edge is inside is decided by that snapped edge, not by
/// the exact one, so the reference snaps the same way. Measured without the snapping
/// (16 sub-pixel bits instead of 8) on src/tests/reference.rs's 256x256 scenes: under flat
/// shading 8 pixels of the bunny, 6 of the sphere and 2 of the floor go to the triangle on
/// the other side of an edge (a facet of another colour: up to 63 LSB off), and one
/// silhouette pixel of the crate and of the sphere changes coverage; with it, none. The
/// snapped positions only decide coverage; attributes and depth are interpolated from the
/// unsnapped positions (as llvmpipe's setup does, from its float vertices).
pub(crate) const SUBPIXEL_BITS: u32 = 8;
const SUBPIXEL: f64 = (1u32 << SUBPIXEL_BITS) as f64;
/// A pixel centre (`+ 0.5`) in fixed point.
const HALF: i64 = 1 << (SUBPIXEL_BITS - 1);

/// The depth buffer's largest value: `GL_DEPTH_COMPONENT24`, cleared to 1.0.
pub(crate) const DEPTH_MAX: u32 = (1 << 24) - 1;

/// Rows the image is cut into for the parallel loop: each band runs every triangle that
/// touches it, in drawing order, so the result does not depend on the thread count.
const BAND_ROWS: u32 = 8;

/// The six clip planes of the view volume, `-w <= x, y, z <= w`, as signed distances (a
/// vertex is inside a plane where its distance is `>= 0`).
const PLANES: [fn(DVec4) -> f64; 6] = [
    |p| p.w + p.x,
    |p| p.w - p.x,
    |p| p.w + p.y,
    |p| p.w - p.y,
    |p| p.w + p.z,
    |p| p.w - p.z,
];

/// Clips a triangle against the view volume (all six planes, Sutherland-Hodgman), giving
/// a convex polygon of 0 or 3 to 9 vertices in the triangle's winding order.
///
/// Each new vertex is found from the edge's inside vertex towards its outside vertex, so a
/// shared edge is cut at the same point whichever triangle it belongs to. A triangle with
/// every vertex inside is returned unchanged (GL's trivial accept).
pub(crate) fn clip_triangle(tri: &[ClipVertex; 3]) -> Vec<ClipVertex> {
    let mut poly: Vec<ClipVertex> = tri.to_vec();
    if poly.iter().any(|v| !v.position.is_finite()) {
        // A NaN or infinite position has no place in the view volume.
        return Vec::new();
    }
    let inside_all = |v: &ClipVertex| PLANES.iter().all(|d| d(v.position) >= 0.0);
    if poly.iter().all(inside_all) {
        return poly;
    }
    for plane in PLANES {
        if poly.is_empty() {
            break;
        }
        let dist: Vec<f64> = poly.iter().map(|v| plane(v.position)).collect();
        if dist.iter().all(|&d| d >= 0.0) {
            continue;
        }
        let mut out = Vec::with_capacity(poly.len() + 1);
        for i in 0..poly.len() {
            let j = (i + 1) % poly.len();
            let (a, b) = (&poly[i], &poly[j]);
            let (da, db) = (dist[i], dist[j]);
            if da >= 0.0 {
                out.push(*a);
            }
            if (da >= 0.0) != (db >= 0.0) {
                out.push(if da >= 0.0 {
                    a.lerp(b, da / (da - db))
                } else {
                    b.lerp(a, db / (db - da))
                });
            }
        }
        poly = out;
    }
    if poly.len() < 3 { Vec::new() } else { poly }
}

/// One edge of a counter-clockwise (in window coordinates, y up) triangle in fixed point.
#[derive(Clone, Copy, Debug)]
struct Edge {
    /// Start of the edge.
    x0: i64,
    y0: i64,
    /// End minus start.
    dx: i64,
    dy: i64,
    /// A pixel centre exactly on the edge is inside: the edge is a left or a bottom edge.
    inclusive: bool,
}

impl Edge {
    /// The edge from `a` to `b` of a counter-clockwise triangle.
    ///
    /// The fill rule: a pixel centre exactly on an edge belongs to the triangle when the
    /// edge is a *left* edge (the interior is to its right: walking counter-clockwise, a
    /// left edge goes down, `dy < 0`) or a *bottom* edge (horizontal with the interior
    /// above it: walking counter-clockwise it goes right, `dy == 0 && dx > 0`), in GL's
    /// window coordinates where y points up. Two triangles sharing an edge see it in
    /// opposite directions, so exactly one of them owns a centre on it: no pixel is drawn
    /// twice or left out.
    ///
    /// OpenGL requires only that property and leaves the rule itself to the
    /// implementation. "Left and bottom" (y up) is what llvmpipe (Mesa 22.3.6) does when
    /// drawing into a framebuffer object, as the GL renderer does — consistent with
    /// Gallium's top-left rule in its own y-down convention applied without a y flip, so
    /// that Gallium's "top" is GL's bottom (a window's framebuffer, which Mesa flips, may
    /// well get top-left in GL's coordinates instead). Read on the image as stored (row 0
    /// at the top), it is the familiar top-left rule. `fill_rule_matches_gl` in
    /// src/tests/reference.rs measures it on edges through pixel centres: with "left and top"
    /// every centre on a horizontal edge goes to the other triangle.
    fn new(a: [i64; 2], b: [i64; 2]) -> Self {
        let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
        Edge {
            x0: a[0],
            y0: a[1],
            dx,
            dy,
            inclusive: dy < 0 || (dy == 0 && dx > 0),
        }
    }

    /// Whether the fixed-point point (x, y) is inside this edge's half plane (or on the
    /// edge, for an inclusive edge). Exact: the products stay far below 2^63.
    fn contains(&self, x: i64, y: i64) -> bool {
        let e = self.dx * (y - self.y0) - self.dy * (x - self.x0);
        e > 0 || (e == 0 && self.inclusive)
    }
}

/// A triangle ready for rasterization: window positions, fixed-point edges, and what the
/// fragment stage interpolates.
#[derive(Clone, Debug)]
pub(crate) struct Setup {
    /// Which object (index into the loaded scene's objects) it belongs to.
    pub object: usize,
    /// The triangle's `flat` varyings: its provoking vertex's.
    pub flat: FlatVaryings,
    /// The smooth varyings of its three vertices.
    smooth: [Varyings; 3],
    /// `1 / w_clip` of each vertex, for perspective-correct interpolation.
    inv_w: [f64; 3],
    /// Window-space z (depth range [0, 1]) of each vertex.
    z: [f64; 3],
    /// The screen-space barycentric coordinate of vertex k at (x, y) is
    /// `lambda[k][0] + lambda[k][1] * x + lambda[k][2] * y` (from unsnapped positions).
    lambda: [[f64; 3]; 3],
    /// Which pixel centres it covers: its three edges, oriented counter-clockwise, or a
    /// point's square.
    cover: Cover,
    /// Pixels whose centre may be inside: columns `x.start..x.end`, rows `y.start..y.end`.
    x: Range<u32>,
    y: Range<u32>,
}

/// Window coordinates of a clip-space position: perspective divide, then the viewport
/// transform of a viewport covering the whole `width x height` image and the default depth
/// range [0, 1] (GL 3.3 section 2.13.1): `x_w = (x_d + 1) width / 2`,
/// `y_w = (y_d + 1) height / 2`, `z_w = (z_d + 1) / 2`.
///
/// x and y are computed as llvmpipe's draw module computes them (`draw_llvm.c`,
/// `generate_viewport`), in f32: `r = 1 / w`, then `(x r) s + s` with `s = width / 2` as a
/// fused multiply-add (`lp_build_fmuladd`). They decide, after snapping, which triangle
/// covers a pixel centre next to an edge, and a pixel centre within the f32 rounding of an
/// edge is decided by that rounding. Measured on src/tests/legacy/'s 256x256 bunny (flat
/// shading, one point light, default camera), for the corrected set (both flat methods)
/// and the fixed-function set: in f64, one pixel goes to the neighbouring facet (65-67 LSB
/// off), and one of the fixed-function set's torus; in f32, none. Depth stays in f64.
fn window(p: DVec4, width: u32, height: u32) -> DVec3 {
    let r = 1.0f32 / p.w as f32;
    let xy = |c: f64, half: f32| f64::from((c as f32 * r).mul_add(half, half));
    DVec3::new(
        xy(p.x, width as f32 * 0.5),
        xy(p.y, height as f32 * 0.5),
        (p.z / p.w + 1.0) * 0.5,
    )
}

/// Snaps a window coordinate to the rasterizer's fixed-point grid (see [`SUBPIXEL_BITS`]),
/// rounding to nearest with ties to even, as a float-to-integer conversion in the default
/// rounding mode does (llvmpipe's `subpixel_snap`).
fn snap(c: f64) -> i64 {
    // Window coordinates of clipped vertices lie in [0, 16384]; the clamp only keeps a
    // pathological value from saturating the conversion.
    (c * SUBPIXEL)
        .round_ties_even()
        .clamp(-(1i64 << 40) as f64, (1i64 << 40) as f64) as i64
}

/// Triangulates a clipped polygon as a fan around its first vertex and appends the
/// triangles that cover any area to `out`. `flat` is the original triangle's provoking
/// vertex's flat varyings (GL keeps them for every piece of a clipped primitive). With
/// `cull_back`, back faces are dropped (see [`setup_triangle`]).
pub(crate) fn setup_polygon(
    poly: &[ClipVertex],
    flat: FlatVaryings,
    object: usize,
    cull_back: bool,
    width: u32,
    height: u32,
    out: &mut Vec<Setup>,
) {
    if !poly.iter().all(|v| v.position.w > 0.0) {
        // Only a polygon degenerated to the eye point (x = y = z = w = 0) gets here.
        return;
    }
    for k in 1..poly.len().saturating_sub(1) {
        let tri = [&poly[0], &poly[k], &poly[k + 1]];
        if let Some(s) = setup_triangle(tri, flat, object, cull_back, width, height) {
            out.push(s);
        }
    }
}

/// One triangle's setup; `None` where it draws nothing: zero area on the fixed-point grid,
/// or, with `cull_back`, a back face.
///
/// Back faces are those clockwise in GL's window coordinates (y up), the winding given by
/// the sign of the fixed-point area: the GL renderer sets `glFrontFace(GL_CCW)` and
/// `glCullFace(GL_BACK)`, and llvmpipe culls each triangle by the sign of the same area on
/// the same snapped positions (`lp_setup_tri.c`; its `area` is this one negated, as its
/// edge vectors run the other way). The pieces of a triangle the view volume clips are
/// culled one by one, as here; Mesa's draw module tests them first on their unsnapped
/// positions, which can only disagree for a sliver thinner than the 1/256 pixel grid.
fn setup_triangle(
    v: [&ClipVertex; 3],
    flat: FlatVaryings,
    object: usize,
    cull_back: bool,
    width: u32,
    height: u32,
) -> Option<Setup> {
    let win = v.map(|v| window(v.position, width, height));
    if win.iter().any(|p| !p.is_finite()) {
        return None;
    }
    let fixed = win.map(|p| [snap(p.x), snap(p.y)]);
    let area = (fixed[1][0] - fixed[0][0]) * (fixed[2][1] - fixed[0][1])
        - (fixed[2][0] - fixed[0][0]) * (fixed[1][1] - fixed[0][1]);
    if area == 0 {
        // Zero area on the fixed-point grid: no pixel centre is strictly inside, and GL
        // (llvmpipe too) draws nothing.
        return None;
    }
    if cull_back && area < 0 {
        return None;
    }
    // Without culling both windings are drawn: edges are built on the counter-clockwise
    // order of the vertices, which for a clockwise triangle swaps vertices 1 and 2. The
    // varyings keep the original order (interpolation does not depend on the winding).
    let order = if area > 0 { [0, 1, 2] } else { [0, 2, 1] };
    let edges = [0, 1, 2].map(|k| Edge::new(fixed[order[k]], fixed[order[(k + 1) % 3]]));

    // Pixels whose centre i * 256 + 128 lies within [min, max] of the fixed positions.
    let range = |lo: i64, hi: i64, size: u32| -> Range<u32> {
        let first = (lo - HALF + (1 << SUBPIXEL_BITS) - 1).div_euclid(1 << SUBPIXEL_BITS);
        let last = (hi - HALF).div_euclid(1 << SUBPIXEL_BITS);
        let first = first.clamp(0, i64::from(size));
        let end = (last + 1).clamp(0, i64::from(size));
        first as u32..end.max(first) as u32
    };
    let xs = fixed.map(|p| p[0]);
    let ys = fixed.map(|p| p[1]);
    let x = range(*xs.iter().min()?, *xs.iter().max()?, width);
    let y = range(*ys.iter().min()?, *ys.iter().max()?, height);
    if x.is_empty() || y.is_empty() {
        return None;
    }

    // Screen-space barycentrics as planes in (x, y), from the unsnapped positions. Should
    // those be collinear while the snapped ones are not (a sliver thinner than the grid),
    // the snapped positions stand in so that the planes stay finite.
    let mut pos = win.map(|p| (p.x, p.y));
    let mut twice = (pos[1].0 - pos[0].0) * (pos[2].1 - pos[0].1)
        - (pos[2].0 - pos[0].0) * (pos[1].1 - pos[0].1);
    if twice == 0.0 || !twice.is_finite() {
        pos = fixed.map(|p| (p[0] as f64 / SUBPIXEL, p[1] as f64 / SUBPIXEL));
        twice = area as f64 / (SUBPIXEL * SUBPIXEL);
    }
    let lambda = [0, 1, 2].map(|k| {
        // lambda_k is the area of the triangle (p, v_{k+1}, v_{k+2}) over the whole area.
        let (a, b) = (pos[(k + 1) % 3], pos[(k + 2) % 3]);
        [
            (a.0 * b.1 - b.0 * a.1) / twice,
            (a.1 - b.1) / twice,
            (b.0 - a.0) / twice,
        ]
    });

    Some(Setup {
        object,
        flat,
        smooth: v.map(|v| v.smooth),
        inv_w: v.map(|v| 1.0 / v.position.w),
        z: win.map(|p| p.z),
        lambda,
        cover: Cover::Triangle(edges),
        x,
        y,
    })
}

/// Which pixel centres a primitive covers, in fixed point.
#[derive(Clone, Copy, Debug)]
enum Cover {
    /// Inside all three edges (with the fill rule).
    Triangle([Edge; 3]),
    /// Inside the square `x0 <= x < x1`, `y0 <= y < y1`: a point. A centre on its left or
    /// bottom side is in, on its right or top side out, as the triangles' fill rule has it
    /// in GL's y-up window coordinates.
    Square { x0: i64, x1: i64, y0: i64, y1: i64 },
}

/// Sets up the point `v` (a vertex after the vertex stage) of `object`, drawn as a square
/// of `size` pixels, as OpenGL 3.3 rasterizes a point (section 3.4, points are squares
/// without multisampling): the point is discarded when its centre is outside the view
/// volume (section 2.20: clipping passes a point unchanged if it is inside, else discards
/// it); else it covers the pixels whose centres lie inside the square of side `size`
/// centred on its window position, within the framebuffer. As llvmpipe (`lp_setup_point.c`)
/// does, the centre and the side are snapped to 1/256 pixel (the side at least a pixel).
/// Every fragment takes the vertex's varyings and depth: the barycentrics are `(1, 0, 0)`.
pub(crate) fn setup_point(
    v: &ClipVertex,
    object: usize,
    size: f64,
    width: u32,
    height: u32,
) -> Option<Setup> {
    let p = v.position;
    if !p.is_finite() || !PLANES.iter().all(|d| d(p) >= 0.0) || p.w <= 0.0 {
        return None;
    }
    let win = window(p, width, height);
    if !win.is_finite() {
        return None;
    }
    let side = snap(size).max(1 << SUBPIXEL_BITS);
    let (x0, y0) = (snap(win.x) - side / 2, snap(win.y) - side / 2);
    let (x1, y1) = (x0 + side, y0 + side);
    // The pixels whose centres `(i << 8) + HALF` lie in `lo..hi`.
    let range = |lo: i64, hi: i64, n: u32| -> Range<u32> {
        let one = 1i64 << SUBPIXEL_BITS;
        let first = (lo - HALF + one - 1).div_euclid(one).clamp(0, i64::from(n));
        let end = (hi - HALF + one - 1).div_euclid(one).clamp(0, i64::from(n));
        first as u32..end.max(first) as u32
    };
    let (x, y) = (range(x0, x1, width), range(y0, y1, height));
    if x.is_empty() || y.is_empty() {
        return None;
    }
    Some(Setup {
        object,
        flat: v.flat,
        smooth: [v.smooth; 3],
        inv_w: [1.0 / p.w; 3],
        z: [win.z; 3],
        lambda: [[1.0, 0.0, 0.0], [0.0; 3], [0.0; 3]],
        cover: Cover::Square { x0, x1, y0, y1 },
        x,
        y,
    })
}

impl Setup {
    /// Whether the centre of pixel (i, j) is covered (fixed-point edges, fill rule).
    fn covers(&self, i: u32, j: u32) -> bool {
        let cx = (i64::from(i) << SUBPIXEL_BITS) + HALF;
        let cy = (i64::from(j) << SUBPIXEL_BITS) + HALF;
        match &self.cover {
            Cover::Triangle(edges) => edges.iter().all(|e| e.contains(cx, cy)),
            Cover::Square { x0, x1, y0, y1 } => {
                (*x0..*x1).contains(&cx) && (*y0..*y1).contains(&cy)
            }
        }
    }

    /// Screen-space (linear) barycentric coordinates at the centre of pixel (i, j).
    fn screen_barycentrics(&self, i: u32, j: u32) -> [f64; 3] {
        let (x, y) = (f64::from(i) + 0.5, f64::from(j) + 0.5);
        self.lambda.map(|l| l[0] + l[1] * x + l[2] * y)
    }

    /// The window depth at the centre of pixel (i, j), quantized to the 24-bit buffer.
    ///
    /// Depth is interpolated linearly in window space (GL 3.3 section 3.6.1, equation
    /// 3.10: no perspective correction), clamped to [0, 1] and converted to a 24-bit
    /// unsigned normalized value by rounding (section 2.1.6). Comparing the quantized
    /// values, as the depth buffer does, makes two surfaces closer than 2^-24 tie, and
    /// `GL_LESS` then keeps the one drawn first — what the GL renderer's buffer does,
    /// where an f64 comparison would pick by differences the buffer cannot hold. (On the
    /// test scenes it changes no pixel either way: measured against a 32-bit buffer.)
    fn depth(&self, i: u32, j: u32) -> u32 {
        let l = self.screen_barycentrics(i, j);
        let z = l[0] * self.z[0] + l[1] * self.z[1] + l[2] * self.z[2];
        if z.is_nan() {
            return DEPTH_MAX;
        }
        (z.clamp(0.0, 1.0) * f64::from(DEPTH_MAX)).round() as u32
    }

    /// The smooth varyings at the centre of pixel (i, j), perspective-correct (GL 3.3
    /// section 3.6.1, equation 3.9): each vertex's screen-space barycentric is divided by
    /// its clip w, and the three are renormalized to sum to 1.
    pub(crate) fn interpolate(&self, i: u32, j: u32) -> Varyings {
        let l = self.screen_barycentrics(i, j);
        let b = [0, 1, 2].map(|k| l[k] * self.inv_w[k]);
        let sum = b[0] + b[1] + b[2];
        let b = b.map(|x| x / sum);
        std::array::from_fn(|n| {
            b[0] * self.smooth[0][n] + b[1] * self.smooth[1][n] + b[2] * self.smooth[2][n]
        })
    }
}

/// Rasterizes `setups` in order into a `width x height` image with the depth test
/// (`GL_LESS` against a buffer cleared to 1.0) and runs `shade` once per pixel on the
/// triangle that wins it. Returns the pixels in GL's order (row 0 at the bottom), `None`
/// where no fragment was written.
///
/// Shading only the winner is the same as shading every fragment and letting the depth
/// test discard the losers: the fragment shaders have no side effects and do not write
/// depth. A fragment that `kept` rejects (the fragment shader's `discard`) neither wins nor
/// writes depth, as in GL. The image is cut into bands of rows that are drawn in parallel; each band draws
/// every triangle touching it in the order given, so the depth test sees the same
/// sequence as GL's.
pub(crate) fn draw<F, K>(
    setups: &[Setup],
    width: u32,
    height: u32,
    shade: F,
    kept: K,
) -> Vec<Option<DVec3>>
where
    F: Fn(&Setup, u32, u32) -> DVec3 + Sync,
    K: Fn(&Setup, u32, u32) -> bool + Sync,
{
    let w = width as usize;
    let mut out = vec![None; w * height as usize];
    // Each band's triangles, in drawing order (every setup has at least one row).
    let mut bins: Vec<Vec<usize>> = vec![Vec::new(); height.div_ceil(BAND_ROWS) as usize];
    for (n, s) in setups.iter().enumerate() {
        for bin in
            &mut bins[(s.y.start / BAND_ROWS) as usize..=((s.y.end - 1) / BAND_ROWS) as usize]
        {
            bin.push(n);
        }
    }
    for_each_band(&mut out, w, |first_row, band| {
        let rows = band.len() / w;
        let band_y = first_row..first_row + rows as u32;
        let mut depth = vec![DEPTH_MAX; band.len()];
        let mut winner = vec![usize::MAX; band.len()];
        for &n in &bins[(first_row / BAND_ROWS) as usize] {
            let s = &setups[n];
            let y0 = s.y.start.max(band_y.start);
            let y1 = s.y.end.min(band_y.end);
            for j in y0..y1 {
                let row = (j - band_y.start) as usize * w;
                for i in s.x.clone() {
                    if !s.covers(i, j) {
                        continue;
                    }
                    let d = s.depth(i, j);
                    let k = row + i as usize;
                    if d < depth[k] && kept(s, i, j) {
                        depth[k] = d;
                        winner[k] = n;
                    }
                }
            }
        }
        for (k, px) in band.iter_mut().enumerate() {
            if let Some(s) = setups.get(winner[k]) {
                let (i, j) = ((k % w) as u32, band_y.start + (k / w) as u32);
                *px = Some(shade(s, i, j));
            }
        }
    });
    out
}

/// Runs `f(first_row, rows)` on bands of [`BAND_ROWS`] rows of `pixels` (rows of
/// `row_len`), in parallel. The only place that names the thread pool.
fn for_each_band<T, F>(pixels: &mut [T], row_len: usize, f: F)
where
    T: Send,
    F: Fn(u32, &mut [T]) + Sync,
{
    let band = (BAND_ROWS as usize * row_len).max(1);
    pixels
        .par_chunks_mut(band)
        .enumerate()
        .for_each(|(b, rows)| f(b as u32 * BAND_ROWS, rows));
}

#[cfg(test)]
mod tests {
    use super::*;

    fn vertex(x: f64, y: f64) -> ClipVertex {
        ClipVertex::at(DVec4::new(x, y, 0.0, 1.0))
    }

    /// Which setups cover each pixel of a `w x h` image.
    fn coverage(setups: &[Setup], w: u32, h: u32) -> Vec<Vec<usize>> {
        let mut c = vec![Vec::new(); (w * h) as usize];
        for (n, s) in setups.iter().enumerate() {
            for j in s.y.clone() {
                for i in s.x.clone() {
                    if s.covers(i, j) {
                        c[(j * w + i) as usize].push(n);
                    }
                }
            }
        }
        c
    }

    fn setups_of(tris: &[[ClipVertex; 3]], w: u32, h: u32) -> Vec<Setup> {
        let mut out = Vec::new();
        for t in tris {
            setup_polygon(&clip_triangle(t), [0.0; 6], 0, false, w, h, &mut out);
        }
        out
    }

    #[test]
    fn shared_edges_through_pixel_centres_are_drawn_once() {
        // An 8x8 image; NDC step 0.25 per pixel. Both diagonals of the square pass through
        // pixel centres, and so do its horizontal and vertical middle lines: a fan of four
        // triangles around the centre, in both windings.
        let (w, h) = (8, 8);
        // Centres of pixels 1 and 6 on both axes: (1.5 / 4 - 1) = -0.625, 0.625.
        let (a, b) = (-0.625, 0.625);
        let c = vertex(0.125, 0.125); // the centre of pixel (4, 4)
        let corners = [vertex(a, a), vertex(b, a), vertex(b, b), vertex(a, b)];
        let mut tris = Vec::new();
        for k in 0..4 {
            let (p, q) = (corners[k], corners[(k + 1) % 4]);
            // Alternate windings: culling is off, both must obey the same rule.
            tris.push(if k % 2 == 0 { [c, p, q] } else { [q, p, c] });
        }
        let cov = coverage(&setups_of(&tris, w, h), w, h);
        for j in 0..h {
            for i in 0..w {
                let n = cov[(j * w + i) as usize].len();
                // The square [1.5, 6.5]^2: its left and bottom sides are in, right and top
                // out; inside, every pixel belongs to exactly one of the four triangles.
                let expect = usize::from((1..6).contains(&i) && (1..6).contains(&j));
                assert_eq!(n, expect, "pixel ({i}, {j})");
            }
        }
    }

    #[test]
    fn left_and_bottom_edges_are_in() {
        // A square whose border passes through pixel centres 1 and 5 on both axes, as two
        // triangles: the left edge (x = 1.5) and bottom edge (y = 1.5) are in, the right and
        // top edges are out, so pixels 1..5 on both axes are covered.
        let (w, h) = (8, 8);
        let (a, b) = (1.5 / 4.0 - 1.0, 5.5 / 4.0 - 1.0);
        let tris = [
            [vertex(a, a), vertex(b, a), vertex(b, b)],
            [vertex(a, a), vertex(b, b), vertex(a, b)],
        ];
        let cov = coverage(&setups_of(&tris, w, h), w, h);
        for j in 0..h {
            for i in 0..w {
                let n = cov[(j * w + i) as usize].len();
                let expect = usize::from((1..5).contains(&i) && (1..5).contains(&j));
                assert_eq!(n, expect, "pixel ({i}, {j})");
            }
        }
    }

    #[test]
    fn clipping_keeps_the_inside_and_interpolates_in_clip_space() {
        // A triangle crossing the near plane (z = -w): the part in front is cut off.
        let mut p = ClipVertex::at(DVec4::new(0.0, 0.0, -2.0, 1.0));
        p.smooth[0] = 10.0;
        let mut q = ClipVertex::at(DVec4::new(0.5, 0.0, 0.0, 1.0));
        q.smooth[0] = 20.0;
        let mut r = ClipVertex::at(DVec4::new(0.0, 0.5, 0.0, 1.0));
        r.smooth[0] = 30.0;
        let poly = clip_triangle(&[p, q, r]);
        assert_eq!(poly.len(), 4);
        for v in &poly {
            assert!(v.position.z >= -v.position.w - 1e-12);
        }
        // The cut on p-q is halfway (z from -2 to 0 crosses -1 at t = 0.5).
        assert!(
            poly.iter()
                .any(|v| (v.position.x - 0.25).abs() < 1e-12 && (v.smooth[0] - 15.0).abs() < 1e-12)
        );
        // Everything outside one plane: nothing.
        let far = |x| ClipVertex::at(DVec4::new(x, 3.0, 0.0, 1.0));
        assert!(clip_triangle(&[far(0.0), far(1.0), far(2.0)]).is_empty());
        // Everything inside: unchanged.
        let t = [vertex(0.0, 0.0), vertex(0.5, 0.0), vertex(0.0, 0.5)];
        assert_eq!(clip_triangle(&t), t.to_vec());
    }

    #[test]
    fn interpolation_is_perspective_correct() {
        // Two vertices at w = 1, one at w = 3 (with x, y scaled so it projects the same):
        // a varying that is 0, 0, 1 at the vertices is, at a screen point with screen
        // barycentric l2 for the far vertex, (l2 / 3) / (l0 + l1 + l2 / 3).
        let mut v = [vertex(-1.0, -1.0), vertex(1.0, -1.0), vertex(-1.0, 1.0)];
        v[2].position *= 3.0;
        v[2].smooth[0] = 1.0;
        let s = setups_of(&[v], 4, 4).pop().unwrap();
        let l = s.screen_barycentrics(0, 2);
        let got = s.interpolate(0, 2)[0];
        let expect = (l[2] / 3.0) / (l[0] + l[1] + l[2] / 3.0);
        assert!((got - expect).abs() < 1e-15, "{got} {expect}");
        assert!((l[0] + l[1] + l[2] - 1.0).abs() < 1e-15);
    }

    #[test]
    fn culling_drops_clockwise_triangles_only() {
        // Counter-clockwise in window coordinates (y up): a front face.
        let ccw = [vertex(-0.5, -0.5), vertex(0.5, -0.5), vertex(0.0, 0.5)];
        let cw = [ccw[0], ccw[2], ccw[1]];
        let count = |t: &[ClipVertex; 3], cull: bool| {
            let mut out = Vec::new();
            setup_polygon(&clip_triangle(t), [0.0; 6], 0, cull, 8, 8, &mut out);
            out.len()
        };
        assert_eq!((count(&ccw, false), count(&cw, false)), (1, 1));
        assert_eq!((count(&ccw, true), count(&cw, true)), (1, 0));
        // The pieces of a clipped triangle keep its winding: all kept, or all culled.
        let front = [vertex(-4.0, -4.0), vertex(4.0, -4.0), vertex(0.0, 4.0)];
        let back = [front[0], front[2], front[1]];
        let mut out = Vec::new();
        setup_polygon(&clip_triangle(&front), [0.0; 6], 0, true, 8, 8, &mut out);
        assert!(out.len() > 1, "clipped into several pieces");
        assert_eq!(count(&back, true), 0);
    }

    #[test]
    fn depth_test_keeps_the_nearest_and_the_first_of_equals() {
        let tri = |z: f64| {
            [
                ClipVertex::at(DVec4::new(-1.0, -1.0, z, 1.0)),
                ClipVertex::at(DVec4::new(3.0, -1.0, z, 1.0)),
                ClipVertex::at(DVec4::new(-1.0, 3.0, z, 1.0)),
            ]
        };
        // Drawn: z = 0.5, then 0.25 (nearer, wins), then 0.25 again (equal: LESS fails).
        let mut setups = Vec::new();
        for (n, z) in [0.5, 0.25, 0.25].into_iter().enumerate() {
            let poly = clip_triangle(&tri(z));
            setup_polygon(&poly, [0.0; 6], n, false, 4, 4, &mut setups);
        }
        let img = draw(
            &setups,
            4,
            4,
            |s, _, _| DVec3::splat(s.object as f64),
            |_, _, _| true,
        );
        assert!(img.iter().all(|p| *p == Some(DVec3::ONE)));
        // The nearer triangle discarded: it writes no depth, so the third (as near) wins.
        let shade = |s: &Setup, _, _| DVec3::splat(s.object as f64);
        let img = draw(&setups, 4, 4, shade, |s, _, _| s.object != 1);
        assert!(img.iter().all(|p| *p == Some(DVec3::splat(2.0))));
        // All discarded: nothing written.
        let img = draw(&setups, 4, 4, shade, |_, _, _| false);
        assert!(img.iter().all(Option::is_none));
    }
}
