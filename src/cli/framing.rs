//! `blinn-phong framing`: where a model lies in rendered PNGs (coverage, bounding box,
//! whether it is framed), measured from the files.

use std::path::PathBuf;

use clap::Args;

use crate::lab::framing::{Framing, contact_sheet, corner_background};
use crate::{Result, output};

use super::values;

#[derive(Args)]
pub(crate) struct FramingArgs {
    /// The PNG files to measure.
    #[arg(required = true)]
    images: Vec<PathBuf>,
    /// The background colour R,G,B (0-255): the pixels of that colour are uncovered
    /// (default: read from each image's corners, the colour of at least three of the four;
    /// an image whose corners do not agree needs this flag).
    #[arg(long, value_name = "R,G,B", value_parser = values::rgb)]
    background: Option<[u8; 3]>,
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
        let background = match args.background {
            Some(b) => Some(b),
            None => {
                let b = corner_background(&image);
                // Black was the default before the corners were read: say when they differ.
                if let Some(c @ [r, g, b]) = b
                    && c != [0, 0, 0]
                {
                    eprintln!(
                        "framing: {}: background {r},{g},{b}, read from the image's corners",
                        path.display()
                    );
                }
                b
            }
        };
        match background {
            Some(background) => {
                let f = Framing::of(&image, background);
                all &= f.is_framed();
                println!("{}: {}", path.display(), f.describe());
            }
            None => {
                all = false;
                println!(
                    "{}: background unknown (no three corners have one colour): give --background R,G,B",
                    path.display()
                );
            }
        }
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
