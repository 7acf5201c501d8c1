//! The `motus` command line.

use std::process::ExitCode;

fn main() -> ExitCode {
    let args: Vec<std::ffi::OsString> = std::env::args_os().collect();
    let mut stdout = std::io::stdout().lock();
    let mut stderr = std::io::stderr().lock();
    let code = motus::cli::run(args, &mut stdout, &mut stderr);
    ExitCode::from(code)
}
