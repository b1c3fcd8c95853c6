//! `blinn-phong info`: the EGL devices and the context this machine gives.

use crate::Result;
use crate::gl::{DeviceSelector, HeadlessContext, list_devices};

pub(crate) fn run(device: &DeviceSelector) -> Result<()> {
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
