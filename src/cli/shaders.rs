//! `blinn-phong shaders --dump DIR [--preprocessed]`: every shader variant's complete
//! source, or each with its `#if` branches resolved and an index of the options that
//! select it.

use std::path::PathBuf;

use clap::Args;

use crate::lab::markdown::{Align, Doc, Table};
use crate::pipeline::Variant;
use crate::{Error, Result};

#[derive(Args)]
pub(crate) struct ShadersArgs {
    /// Directory to write `<variant>.<stage>` files into.
    #[arg(long, value_name = "DIR")]
    dump: PathBuf,
    /// Resolve each variant's `#if` branches (the defines applied, the untaken branches
    /// gone), and write `index.md`: which options select each variant.
    #[arg(long)]
    preprocessed: bool,
}

pub(crate) fn run(args: &ShadersArgs) -> Result<()> {
    let dir = &args.dump;
    std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
    let mut index = Table::new([
        ("variant", Align::Left),
        ("files", Align::Left),
        ("defines", Align::Left),
        ("selected by", Align::Left),
    ]);
    for variant in Variant::all() {
        let sources = if args.preprocessed {
            variant.preprocessed_sources()?
        } else {
            variant.sources()
        };
        let mut files = Vec::new();
        for s in sources {
            let name = format!("{}.{}", variant.name(), s.stage.extension());
            let path = dir.join(&name);
            std::fs::write(&path, &s.source).map_err(|e| Error::io(&path, e))?;
            files.push(format!("[{name}]({name})"));
        }
        let defines: Vec<String> = variant
            .defines()
            .iter()
            .filter(|d| d.is_defined())
            .map(|d| format!("`{d}`"))
            .collect();
        index.row([
            variant.name(),
            files.join(" "),
            defines.join(" "),
            format!("`{}`", variant.options()),
        ]);
    }
    if args.preprocessed {
        let mut doc = Doc::new();
        doc.heading(1, "Shader variants, preprocessed")
            .paragraph(
                "Written by `blinn-phong shaders --dump DIR --preprocessed`: each variant's \
                 stages with the `#define`s applied and every `#if` resolved. The renderer picks \
                 a variant from the scene's options (`[render]`, the lights, the object's \
                 material and texture); \"selected by\" is the variant's key.",
            )
            .table(&index);
        let path = dir.join("index.md");
        std::fs::write(&path, doc.render()).map_err(|e| Error::io(&path, e))?;
    }
    Ok(())
}
