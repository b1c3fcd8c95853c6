//! `blinn-phong`: render the tutorial's scenes headlessly, list devices, dump shaders.
//!
//! The commands live in the library ([`blinn_phong::run_cli`]), one file each.

fn main() -> std::process::ExitCode {
    blinn_phong::run_cli(std::env::args_os())
}
