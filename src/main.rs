//! `blinn-phong`: render the tutorial's scenes headlessly, list devices, dump shaders.
//!
//! The commands live in the library ([`blinn_phong::run_cli`]), one file each.

use std::io::Write;
use std::process::ExitCode;

fn main() -> ExitCode {
    let code = blinn_phong::run_cli(std::env::args_os());
    if code == ExitCode::SUCCESS {
        // The driver's shader cache is written by a thread that `_exit` would cut short.
        blinn_phong::terminate_egl_displays();
        exit_at_once();
    }
    code
}

/// Ends the process with status 0, skipping the rest of a normal exit. When the command
/// returns, its outputs are written (atomically, see `output.rs`) and every value of it
/// is dropped; what an `exit` would still run are the C libraries' exit handlers, Mesa's
/// and LLVM's teardown of the GL driver (static destructors), work for memory the kernel
/// takes back anyway; the shader-cache thread was waited for by terminating the EGL
/// displays. A failure exits normally.
#[allow(unsafe_code)]
fn exit_at_once() -> ! {
    let _ = std::io::stdout().flush();
    // SAFETY: `_exit` ends the process at once; stdout is flushed above and stderr is
    // unbuffered, so nothing the command printed is lost.
    unsafe { libc::_exit(0) }
}
