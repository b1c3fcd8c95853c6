//! `blinn-phong info`: the EGL devices and the context this machine gives; `info MODEL`:
//! what a model file holds, without rendering it.

use std::path::{Path, PathBuf};

use clap::Args;

use crate::Result;
use crate::gl::{DeviceSelector, HeadlessContext, list_devices};
use crate::scene::load::DEFAULT_MAX_TRIANGLES;
use crate::scene::load::inspect::{ModelReport, inspect};

#[derive(Args)]
pub(crate) struct InfoArgs {
    /// A model file (OBJ, STL, PLY, glTF): print what it holds instead of the devices. No GL
    /// is used.
    model: Option<PathBuf>,
}

pub(crate) fn run(args: &InfoArgs, device: &DeviceSelector) -> Result<()> {
    match &args.model {
        Some(path) => {
            print!("{}", describe(path, &inspect(path)?));
            Ok(())
        }
        None => devices(device),
    }
}

fn devices(device: &DeviceSelector) -> Result<()> {
    for d in &list_devices()? {
        println!("{}", d.describe());
        if let Some(v) = &d.vendor {
            println!("  vendor: {v}");
        }
        if let Some(n) = &d.render_node {
            println!("  render node: {n}");
        }
        println!("  extensions: {}", d.extensions.join(" "));
    }
    let ctx = HeadlessContext::new(device)?;
    let gl = ctx.info();
    println!("context on {}", ctx.device().describe());
    println!("  GL_VENDOR: {}", gl.vendor);
    println!("  GL_RENDERER: {}", gl.renderer);
    println!("  GL_VERSION: {}", gl.version);
    println!("  GL_SHADING_LANGUAGE_VERSION: {}", gl.glsl_version);
    Ok(())
}

/// The report as `key: value` lines, the parts indented under `parts`.
fn describe(path: &Path, r: &ModelReport) -> String {
    let v = |p: glam::DVec3| format!("[{}, {}, {}]", p.x, p.y, p.z);
    let mut s = format!("model: {}\nparts: {}\n", path.display(), r.parts.len());
    for p in &r.parts {
        let primitives = if p.points > 0 {
            format!("{} points (a point cloud, drawn as points)", p.points)
        } else {
            format!("{} triangles", p.triangles)
        };
        s += &format!(
            "  {}: {primitives}, {} vertices{}{}\n",
            p.name,
            p.vertices,
            if p.texcoords { ", texcoords" } else { "" },
            p.material
                .as_ref()
                .map(|m| format!(", material {m:?}"))
                .unwrap_or_default()
        );
    }
    if r.points() > 0 {
        s += &format!(
            "points: {} (drawn as squares of [render] point_size pixels; a point counts as a \
             triangle against the limit)\n",
            r.points()
        );
    }
    s += &format!(
        "triangles: {} (a scene takes up to {DEFAULT_MAX_TRIANGLES})\n",
        r.triangles()
    );
    for line in &r.format {
        s += &format!("{line}\n");
    }
    s += &format!("materials: {}", r.materials.len());
    if !r.materials.is_empty() {
        s += &format!(" ({})", r.materials.join(", "));
    }
    let found = r.textures.iter().filter(|t| t.problem.is_none()).count();
    s += &format!(
        "\ntextures: {found} found, {} missing\n",
        r.textures.len() - found
    );
    for t in &r.textures {
        match &t.problem {
            None => s += &format!("  found: {}\n", t.path.display()),
            Some(why) => s += &format!("  missing: {} ({why})\n", t.path.display()),
        }
    }
    let (lo, hi) = r.bounds;
    s += &format!(
        "bounds: min {} max {} (size {}, centre {})\n",
        v(lo),
        v(hi),
        v(hi - lo),
        v((lo + hi) * 0.5)
    );
    s += &format!(
        "up: {} (decided: {}; render --up overrides)\n",
        r.up.axis.name(),
        r.up.reason
    );
    if r.warnings.is_empty() {
        s += "warnings: none\n";
    } else {
        s += &format!("warnings: {}\n", r.warnings.len());
        for w in &r.warnings {
            s += &format!("  {w}\n");
        }
    }
    s
}
