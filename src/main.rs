//! `blinn-phong`: render the tutorial's scenes headlessly, list devices, dump shaders.
//!
//! The commands live in [`cli`], one file each.

mod cli;

fn main() -> std::process::ExitCode {
    cli::main()
}
