//! `blinn-phong framing`: where a model lies in rendered PNGs (coverage, bounding box,
//! whether it is framed), measured from the files.

use std::path::PathBuf;

use clap::Args;

use crate::lab::framing::{Framing, contact_sheet};
use crate::{Result, output};

use super::values;

#[derive(Args)]
pub(crate) struct FramingArgs {
    /// The PNG files to measure.
    #[arg(required = true)]
    images: Vec<PathBuf>,
    /// The background colour R,G,B (0-255): the pixels of that colour are uncovered.
    #[arg(long, value_name = "R,G,B", value_parser = values::rgb, default_value = "0,0,0")]
    background: [u8; 3],
    /// Also write the images tiled in one PNG (a contact sheet), in the order given.
    #[arg(long, value_name = "OUT.png")]
    sheet: Option<PathBuf>,
    /// With --sheet: images per row.
    #[arg(long, default_value_t = 5, requires = "sheet")]
    columns: u32,
}

/// Prints one line per image; returns whether every image is framed.
pub(crate) fn run(args: &FramingArgs) -> Result<bool> {
    let mut all = true;
    let mut images = Vec::new();
    for path in &args.images {
        let image = crate::scene::mesh::load_texture(path)?;
        let f = Framing::of(&image, args.background);
        all &= f.is_framed();
        println!("{}: {}", path.display(), f.describe());
        if args.sheet.is_some() {
            images.push(image);
        }
    }
    if let Some(out) = &args.sheet
        && let Some(sheet) = contact_sheet(&images, args.columns)
    {
        output::write_png(out, &sheet)?;
    }
    Ok(all)
}
