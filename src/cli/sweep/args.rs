//! The flags of `motus sweep`: the axes, the shard and threads, and the settings of every run
//! (the flags of `motus simulate` that apply to a run without outputs of its own).

use anyhow::bail;
use clap::Args;
use std::path::PathBuf;

fn number_arg(s: &str) -> Result<f64, String> {
    s.trim().parse::<f64>().map_err(|_| format!("`{}` is not a number", s.trim()))
}

fn positive_arg(s: &str) -> Result<usize, String> {
    match s.trim().parse::<usize>() {
        Ok(n) if n > 0 => Ok(n),
        _ => Err(format!("`{}` is not a positive integer", s.trim())),
    }
}

fn form_arg(s: &str) -> Result<crate::Form, String> {
    s.parse()
}

#[derive(Debug, Args)]
pub struct SweepArgs {
    /// The model file (TOML, see docs/model-format.md).
    #[arg(value_name = "MODEL")]
    pub(super) model: PathBuf,
    /// A grid axis: `NAME=FROM:TO:COUNT` (COUNT values from FROM to TO, both included) or
    /// `NAME=V1,V2,…`, NAME a parameter, a free coordinate or its rate (its initial value);
    /// repeated, every combination is run (the last --grid varies fastest).
    #[arg(long, value_name = "SPEC")]
    pub(super) grid: Vec<String>,
    /// Random draws: `NAME=LOW:HIGH:COUNT`, uniform in [LOW, HIGH) (SplitMix64, --seed); every
    /// --random has the same COUNT (one sample draws each), run at every grid point.
    #[arg(long, value_name = "SPEC")]
    pub(super) random: Vec<String>,
    /// The seed of the random draws.
    #[arg(long, default_value_t = 0)]
    pub(super) seed: u64,
    /// Threads (default: the machine's cores); the output is the same whatever the number.
    #[arg(long, value_parser = positive_arg)]
    pub(super) jobs: Option<usize>,
    /// Run only the I-th of N contiguous parts of the runs (`--shard 2/4`); the files of the N
    /// parts concatenated in order are the whole sweep's (the CSV header is in part 1).
    #[arg(long, value_name = "I/N")]
    pub(super) shard: Option<String>,
    /// Write the rows to FILE.csv or FILE.jsonl (one row per run).
    #[arg(long, value_name = "FILE")]
    pub(super) out: PathBuf,
    /// Override a parameter or an initial value in every run (`--set g=9.8`).
    #[arg(long = "set", value_name = "NAME=VALUE")]
    set: Vec<String>,
    /// Start time (default: `[simulate] t0`, else 0).
    #[arg(long, value_parser = number_arg, allow_negative_numbers = true)]
    t0: Option<f64>,
    /// End time (default: `[simulate] t_end`, else 10).
    #[arg(long, value_parser = number_arg, allow_negative_numbers = true)]
    t_end: Option<f64>,
    /// Output interval of each run, over which the outputs' min/max are taken (default:
    /// `[simulate] dt`, else (t_end - t0)/200); 0 for the solver's steps.
    #[arg(long, value_parser = number_arg, allow_negative_numbers = true)]
    dt: Option<f64>,
    /// Method: dop853 (default), dopri5, radau5 or bdf.
    #[arg(long)]
    method: Option<String>,
    /// Relative tolerance (default 1e-10).
    #[arg(long, value_parser = number_arg, allow_negative_numbers = true)]
    rtol: Option<f64>,
    /// Absolute tolerance (default 1e-12).
    #[arg(long, value_parser = number_arg, allow_negative_numbers = true)]
    atol: Option<f64>,
    /// The solver gives up after so many steps (default: `[simulate] max_steps`, else 1000000).
    #[arg(long, value_parser = positive_arg)]
    max_steps: Option<usize>,
    /// A condition that ends a run (`--stop-when "y < 0"`); repeated for several; replaces the
    /// model's.
    #[arg(long, value_name = "CONDITION")]
    stop_when: Vec<String>,
    /// A condition whose crossings each run records without stopping, as `motus simulate
    /// --record-when` (`--record-when "phi' < 0"`); repeated for several; replaces the model's
    /// `[simulate] record_when`. Each recorded condition K (from 1, in order) adds the columns
    /// `crossings_K` (how many times it became true), `first_crossing_K` and
    /// `last_crossing_K` (their times, empty when none); in JSON Lines, `"crossings"`.
    #[arg(long, value_name = "CONDITION")]
    record_when: Vec<String>,
    /// The form integrated, as `motus simulate --form`: auto, explicit or mass-matrix.
    #[arg(long, value_parser = form_arg, default_value = "auto")]
    pub(super) form: crate::Form,
    /// Interpret the right-hand side instead of compiling it to native code (the same bytes).
    #[arg(long)]
    interpreter: bool,
}

/// `I/N` with `1 <= I <= N`.
pub(super) fn shard(text: &str) -> anyhow::Result<(usize, usize)> {
    let parsed =
        text.split_once('/').and_then(|(i, n)| Some((i.trim().parse().ok()?, n.trim().parse().ok()?)));
    match parsed {
        Some((i, n)) if i >= 1 && i <= n => Ok((i, n)),
        Some((i, n)) => bail!("--shard {text}: part {i} of {n} does not exist (expected 1 <= I <= N)"),
        None => bail!("--shard {text}: expected I/N, e.g. --shard 1/4 (the first of 4 parts)"),
    }
}

/// The settings every run shares.
pub(super) fn settings_of(args: &SweepArgs) -> anyhow::Result<crate::Settings> {
    crate::cli::simulate::settings_of_flags(&crate::cli::simulate::RunFlags {
        set: &args.set,
        stop_when: &args.stop_when,
        record_when: &args.record_when,
        t0: args.t0,
        t_end: args.t_end,
        dt: args.dt,
        rtol: args.rtol,
        atol: args.atol,
        method: args.method.as_deref(),
        max_steps: args.max_steps,
        native: args.interpreter.then_some(false),
    })
}
