//! Command-line parsing and dispatch. `run` takes the arguments and the two output streams
//! so that tests drive the real command line without spawning a process.

use clap::{Parser, Subcommand};
use std::ffi::OsString;
use std::io::Write;

mod analyze;
mod linearize;
// Output files written whole or not at all (simulate; codegen and derive may use it too).
pub(crate) mod atomic;
mod codegen;
// `motus completions`, `motus man`: generated from the clap definition.
mod completions;
mod derive;
// `motus new`: a commented template model.
mod new;
// `motus report`: one self-contained HTML page of a model.
pub mod report;
// `motus schema`: the JSON Schema of the model format.
mod schema;
mod simplify;
pub mod simulate;
// `motus sweep`: many runs of one compiled model (crate::sweep).
mod sweep;
mod terminal;

/// motus: equations of motion of a particle, derived, simplified, compiled and solved.
#[derive(Debug, Parser)]
#[command(name = "motus", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Derive the equations of motion and reactions of model files.
    Derive(derive::DeriveArgs),
    /// Simplify expressions: the simplifier as a calculator.
    Simplify(simplify::SimplifyArgs),
    /// Solve a model's equations of motion: trajectory, reactions, stop conditions.
    // boxed: its many flags make it by far the largest variant
    Simulate(Box<simulate::SimulateArgs>),
    /// Simulate a model at every point of grids and random draws of its parameters and initial values.
    Sweep(Box<sweep::SweepArgs>),
    /// Export a model's right-hand side (and reactions) as Rust or C source.
    Codegen(codegen::CodegenArgs),
    /// Equilibria, stability, closed-form solutions and forced response of a model.
    Analyze(analyze::AnalyzeArgs),
    /// The linear equations of a model about an equilibrium (given, or one of analyze's).
    Linearize(linearize::LinearizeArgs),
    /// One self-contained HTML page of a model: equations (MathML), analysis, plot, derivation.
    Report(report::ReportArgs),
    /// Write a commented template model (NAME.toml) that derives and simulates as it is.
    New(new::NewArgs),
    /// Print a JSON Schema of the model format, for editors that complete and check TOML.
    Schema(schema::SchemaArgs),
    /// Print a shell completion script (bash, zsh or fish).
    Completions(completions::CompletionsArgs),
    /// Print the man page (roff) of motus and its subcommands.
    Man(completions::ManArgs),
}

/// motus has no short flags but `-h`, `-V` and `-o` (`motus report`), so an argument such as `-g*sin(phi)/l` is an
/// expression, not a flag: it gets a leading space (which the expression reader removes), so
/// that clap takes it as a value.
fn protect_negative_expressions(args: Vec<OsString>) -> Vec<OsString> {
    args.into_iter()
        .map(|a| match a.to_str() {
            Some(s)
                if s.starts_with('-')
                    && !s.starts_with("--")
                    && !["-h", "-V", "-o"].contains(&s)
                    && s.len() > 1 =>
            {
                OsString::from(format!(" {s}"))
            }
            _ => a,
        })
        .collect()
}

/// Run the command line; returns the process exit code (0 success, 1 bad input, 2 usage).
/// Both streams go through [`terminal::TerminalSafe`]: no control character from a model
/// (or anywhere) reaches them raw.
pub fn run(args: Vec<OsString>, out: &mut dyn Write, err: &mut dyn Write) -> u8 {
    let (mut out, mut err) = (terminal::TerminalSafe::new(out), terminal::TerminalSafe::new(err));
    let code = run_unfiltered(args, &mut out, &mut err);
    // a write error here is one on the stream itself, which has nowhere to be reported
    let _ = out.finish();
    let _ = err.finish();
    code
}

fn run_unfiltered(args: Vec<OsString>, out: &mut dyn Write, err: &mut dyn Write) -> u8 {
    let cli = match Cli::try_parse_from(protect_negative_expressions(args)) {
        Ok(cli) => cli,
        Err(e) => {
            let code = if e.use_stderr() { 2 } else { 0 };
            let text = e.render().to_string();
            let _ = if e.use_stderr() { write!(err, "{text}") } else { write!(out, "{text}") };
            return code;
        }
    };
    let result = match cli.command {
        Command::Derive(args) => derive::run(&args, out, err),
        Command::Simplify(args) => simplify::run(&args, out, err),
        Command::Simulate(args) => simulate::run(&args, out, err),
        Command::Sweep(args) => sweep::run(&args, out, err),
        Command::Codegen(args) => codegen::run(&args, out, err),
        Command::Analyze(args) => analyze::run(&args, out, err),
        Command::Linearize(args) => linearize::run(&args, out, err),
        Command::Report(args) => report::run(&args, out, err),
        Command::New(args) => new::run(&args, out, err),
        Command::Schema(args) => schema::run(&args, out),
        Command::Completions(args) => completions::completions(&args, out),
        Command::Man(args) => completions::man(&args, out),
    };
    match result {
        Ok(code) => code,
        Err(e) => {
            let _ = writeln!(err, "error: {e:#}");
            1
        }
    }
}
