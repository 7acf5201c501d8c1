//! Command-line parsing and dispatch. `run` takes the arguments and the two output streams
//! so that tests drive the real command line without spawning a process.

use clap::{Parser, Subcommand};
use std::ffi::OsString;
use std::io::Write;

mod simplify;

/// motus: equations of motion of a particle, derived, simplified, compiled and solved.
#[derive(Debug, Parser)]
#[command(name = "motus", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Simplify expressions: the simplifier as a calculator.
    Simplify(simplify::SimplifyArgs),
}

/// Run the command line; returns the process exit code (0 success, 1 bad input, 2 usage).
pub fn run(args: Vec<OsString>, out: &mut dyn Write, err: &mut dyn Write) -> u8 {
    let cli = match Cli::try_parse_from(args) {
        Ok(cli) => cli,
        Err(e) => {
            let code = if e.use_stderr() { 2 } else { 0 };
            let text = e.render().to_string();
            let _ = if e.use_stderr() { write!(err, "{text}") } else { write!(out, "{text}") };
            return code;
        }
    };
    let result = match cli.command {
        Command::Simplify(args) => simplify::run(&args, out, err),
    };
    match result {
        Ok(code) => code,
        Err(e) => {
            let _ = writeln!(err, "error: {e:#}");
            1
        }
    }
}
