//! `motus simulate MODEL [--set k=v]… [--t0 T] [--t-end T] [--dt D] [--method M] [--rtol R]
//! [--atol A] [--max-steps N] [--stop-when C]… [--record-when C]… [--out FILE.csv|FILE.json]
//! [--crossings FILE.csv] [--plot FILE.svg [--plot-vars A,B… | --path X,Y | --phase]
//! [--wrap-angles]] [--quiet]`
//!
//! A thin layer over the library (`crate::simulation`, the engine of `motus::Model::simulate`):
//! the flags become a [`crate::Settings`], the rows are streamed to the outputs as the engine
//! computes them, and the notes of a run go to standard error.
//!
//! Output guarantees (see docs/model-format.md): every path is checked before the run (the
//! extension, not the model, not the other output); the rows are streamed to a temporary file
//! beside the target, renamed over it when complete (`cli::atomic`), so memory stays bounded
//! and an interrupted run never destroys the previous file; a run that fails writes the rows it
//! computed, marked partial, and exits non-zero; the grid is capped at [`MAX_GRID_ROWS`].

mod in_memory;
mod output;
mod plot;
mod plot_svg;
mod plotting;
mod progress;

pub use crate::simulation::{
    Ended, MAX_GRID_ROWS, NATIVE_BY_DEFAULT, Prepared, RowSink, RunSettings as Settings, prepare, run_into,
};
pub use in_memory::{Trajectory, simulate};
pub use output::{csv, json};

use crate::cli::atomic::{AtomicFile, check_outputs};
use crate::simulation::projection;
use anyhow::{Context, bail};
use clap::Args;
use motus_ode::{Method, Num};
use output::{CsvWriter, Ending, JsonHeader, JsonWriter, Target, Writer, out_format};
use plotting::Plot;
use std::io::{Read, Seek, Write};
use std::path::{Path, PathBuf};

/// Standard output is spooled (in memory up to this size, then in a temporary file) and copied
/// out only when the run succeeds, so that a failed run prints nothing there.
const STDOUT_SPOOL: usize = 8 << 20;

/// A number as the command line reads it: surrounding spaces allowed (` -5` is how a negative
/// value reaches clap, see `cli::protect_negative_expressions`).
fn number_arg(s: &str) -> Result<f64, String> {
    s.trim().parse::<f64>().map_err(|_| format!("`{}` is not a number", s.trim()))
}

fn form_arg(s: &str) -> Result<crate::Form, String> {
    s.parse()
}

/// A count of steps: a positive integer.
fn steps_arg(s: &str) -> Result<usize, String> {
    match s.trim().parse::<usize>() {
        Ok(n) if n > 0 => Ok(n),
        _ => Err(format!("`{}` is not a positive integer (a number of steps, e.g. 5000000)", s.trim())),
    }
}

#[derive(Debug, Args)]
pub struct SimulateArgs {
    /// The model file (TOML, see docs/model-format.md).
    #[arg(value_name = "MODEL")]
    model: PathBuf,
    /// Override a parameter or an initial value (`--set g=9.8 --set "phi'=0.1"`).
    #[arg(long = "set", value_name = "NAME=VALUE")]
    set: Vec<String>,
    /// Start time (default: `[simulate] t0`, else 0).
    #[arg(long, value_parser = number_arg, allow_negative_numbers = true)]
    t0: Option<f64>,
    /// End time (default: `[simulate] t_end`, else 10).
    #[arg(long, value_parser = number_arg, allow_negative_numbers = true)]
    t_end: Option<f64>,
    /// Output interval (default: `[simulate] dt`, else (t_end - t0)/200); 0 for the solver's steps.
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
    #[arg(long, value_parser = steps_arg)]
    max_steps: Option<usize>,
    /// A condition that ends the run, as in `[simulate] stop_when` (`--stop-when "y < 0"`);
    /// repeated for several; replaces the model's.
    #[arg(long, value_name = "CONDITION")]
    stop_when: Vec<String>,
    /// A condition whose every crossing is recorded without stopping, as in `[simulate]
    /// record_when` (`--record-when "phi' < 0"`): the condition, the time located as a stop's,
    /// and the row there; in the JSON output (`"crossings"`) and with --crossings. Repeated
    /// for several; replaces the model's.
    #[arg(long, value_name = "CONDITION")]
    record_when: Vec<String>,
    /// Write the recorded crossings to FILE.csv: `condition,` then the trajectory's columns,
    /// one line per crossing in time order (written whole or not at all, as --out).
    #[arg(long, value_name = "FILE")]
    crossings: Option<PathBuf>,
    /// Write the trajectory to FILE.csv or FILE.json (default: CSV on standard output).
    #[arg(long, value_name = "FILE")]
    out: Option<PathBuf>,
    /// Plot to FILE.svg (the only format): the coordinates against time, one panel each (a
    /// prescribed motion: its reactions), drawn from the solver's dense output at the plot's
    /// own resolution, whatever --dt.
    #[arg(long, value_name = "FILE")]
    plot: Option<PathBuf>,
    /// With --plot, the quantities to draw against time, one panel each: coordinates, rates,
    /// reactions, as in the CSV header (`--plot-vars "x,y'"`).
    #[arg(long, value_name = "A,B,…", requires = "plot", conflicts_with_all = ["path", "phase"])]
    plot_vars: Option<String>,
    /// With --plot, the trajectory in a plane: Y against X (`--path x,y`).
    #[arg(long, value_name = "X,Y", requires = "plot", conflicts_with = "phase")]
    path: Option<String>,
    /// With --plot, draw the phase plane (q', q) of a one-coordinate model instead.
    #[arg(long, requires = "plot")]
    phase: bool,
    /// With --plot, angles wrapped to (-pi, pi] (by default as computed, unwinding).
    #[arg(long, requires = "plot")]
    wrap_angles: bool,
    /// The form integrated, as `motus derive --form`: auto (the mass-matrix form where derive
    /// prints it), explicit, or mass-matrix (`M q'' = f`, q'' solved by LU at each step).
    #[arg(long, value_parser = form_arg, default_value = "auto")]
    form: crate::Form,
    /// Native code (Cranelift) for the right-hand side: the default where this motus has it
    /// (feature `jit`, on by default; x86-64 and aarch64 hosts), so the flag only insists on it
    /// (an error in a build without it). Kept for scripts written when it was opt-in.
    #[arg(long, conflicts_with = "interpreter")]
    jit: bool,
    /// Interpret the right-hand side instead of compiling it to native code (the same output
    /// bytes, slower on long solves; for hosts or builds without the JIT, and for comparison).
    #[arg(long)]
    interpreter: bool,
    /// No notes on standard error (why the run stopped, accuracy and drift notes, the
    /// progress indicator); errors are still written. By default a run that a stop condition
    /// ended says so (`note: stopped at t = T: "y < 0" became true`), a failed run says why
    /// (`error: …`, e.g. too many steps), and a run that reached t_end writes nothing there.
    #[arg(long)]
    quiet: bool,
}

/// The library's settings of the command line's flags (over `[simulate]`, as for any caller).
fn settings_of(args: &SimulateArgs) -> anyhow::Result<crate::Settings> {
    let native = if args.interpreter {
        Some(false)
    } else if args.jit {
        Some(true)
    } else {
        None
    };
    settings_of_flags(&RunFlags {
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
        native,
    })
}

/// The run-settings flags `simulate` and `sweep` share, as given.
pub(crate) struct RunFlags<'a> {
    pub(crate) set: &'a [String],
    pub(crate) stop_when: &'a [String],
    pub(crate) record_when: &'a [String],
    pub(crate) t0: Option<f64>,
    pub(crate) t_end: Option<f64>,
    pub(crate) dt: Option<f64>,
    pub(crate) rtol: Option<f64>,
    pub(crate) atol: Option<f64>,
    pub(crate) method: Option<&'a str>,
    pub(crate) max_steps: Option<usize>,
    /// `Some(false)` for `--interpreter`, `Some(true)` for `--jit`, `None` for the default.
    pub(crate) native: Option<bool>,
}

/// The library's settings of the shared run flags (range checks are the library's).
pub(crate) fn settings_of_flags(flags: &RunFlags<'_>) -> anyhow::Result<crate::Settings> {
    let mut s = crate::Settings::default();
    s.from_command_line = true;
    for set in flags.set {
        let Some((name, value)) = set.split_once('=') else {
            bail!("--set {set}: expected NAME=VALUE, e.g. --set g=9.81");
        };
        let (name, value) = (name.trim(), value.trim());
        let Some(v) = value.parse::<f64>().ok().filter(|v| v.is_finite()) else {
            bail!("--set {set}: `{value}` is not a finite number");
        };
        s = s.set_written(name, v, (set.clone(), value.to_owned()));
    }
    for c in flags.stop_when {
        s = s.stop_when(c.as_str());
    }
    for c in flags.record_when {
        s = s.record_when(c.as_str());
    }
    let numbers = [
        (flags.t0, crate::Settings::t0 as fn(crate::Settings, f64) -> crate::Settings),
        (flags.t_end, crate::Settings::t_end),
        (flags.dt, crate::Settings::dt),
        (flags.rtol, crate::Settings::rtol),
        (flags.atol, crate::Settings::atol),
    ];
    for (value, setter) in numbers {
        if let Some(v) = value {
            s = setter(s, v);
        }
    }
    if let Some(name) = flags.method {
        s = s.method_named(name);
    }
    if let Some(n) = flags.max_steps {
        s = s.max_steps(n);
    }
    if let Some(native) = flags.native {
        s = s.native(native);
    }
    Ok(s)
}

/// Passes the rows on and remembers the time of the last: the plot samples the span the run
/// covered (a stop at 1% of `t_end` gets all the plot's points, not 1% of them); and moves
/// the progress indicator.
struct LastTime<'a> {
    inner: &'a mut dyn RowSink,
    t: f64,
    progress: progress::Progress,
}

impl RowSink for LastTime<'_> {
    fn row(&mut self, row: &[f64]) -> anyhow::Result<()> {
        self.t = row[0];
        self.progress.at(self.t);
        self.inner.row(row)
    }
}

pub fn run(args: &SimulateArgs, out: &mut dyn Write, err: &mut dyn Write) -> anyhow::Result<u8> {
    run_derived(args, None, out, err)
}

/// [`run`] on equations derived already (`motus report` derives once for all its parts);
/// `None`: derived here, in `--form`.
pub(crate) fn run_derived(
    args: &SimulateArgs,
    derived: Option<&crate::derivation::Derived>,
    out: &mut dyn Write,
    err: &mut dyn Write,
) -> anyhow::Result<u8> {
    // every path is checked before any work: a mistake found after an hour's run loses it
    let json_out = args.out.as_deref().map(out_format).transpose()?.unwrap_or(false);
    if let Some(path) = &args.plot
        && path.extension().and_then(|e| e.to_str()) != Some("svg")
    {
        // a usage error, as clap's are: no other format is written
        writeln!(
            err,
            "error: --plot {}: the file must end in .svg (SVG is the only plot format)",
            path.display()
        )?;
        return Ok(2);
    }
    if let Some(path) = &args.crossings
        && path.extension().and_then(|e| e.to_str()) != Some("csv")
    {
        writeln!(err, "error: --crossings {}: the file must end in .csv", path.display())?;
        return Ok(2);
    }
    let outputs: Vec<(&str, &Path)> = [
        ("--out", args.out.as_deref()),
        ("--plot", args.plot.as_deref()),
        ("--crossings", args.crossings.as_deref()),
    ]
    .into_iter()
    .filter_map(|(o, p)| Some((o, p?)))
    .collect();
    check_outputs(&outputs, &[("model", &args.model)])?;
    let model = match crate::Model::load(&args.model) {
        Ok(m) => m,
        Err(e) => {
            write!(err, "{}", e.message())?;
            return Ok(1);
        }
    };
    let (model, settings) =
        settings_of(args)?.apply(model.inner()).map_err(|e| anyhow::anyhow!("{}", e.message()))?;
    let prepared = match derived {
        Some(derived) => crate::simulation::prepare_derived(&model, derived, &settings)?,
        None => crate::simulation::prepare_form(&model, args.form, &settings)?,
    };
    let request =
        plot::Request { vars: args.plot_vars.as_deref(), path: args.path.as_deref(), phase: args.phase };
    let plot = match &args.plot {
        Some(path) => Some(Plot::new(path, &request, args.wrap_angles, &model, &prepared)?),
        None => None,
    };
    let target = match &args.out {
        Some(path) => Target::File(AtomicFile::create(path)?),
        None => Target::Stdout(tempfile::spooled_tempfile(STDOUT_SPOOL)),
    };
    let columns = &prepared.columns;
    let mut writer = if json_out {
        let initial = prepared.system.state_names().into_iter().zip(prepared.y0.iter().copied()).collect();
        Writer::Json(JsonWriter::new(target, &JsonHeader::new(&model, &settings, initial, columns))?)
    } else {
        Writer::Csv(CsvWriter::new(target, columns)?)
    };
    let progress = progress::Progress::new(settings.t0, settings.t_end, args.quiet);
    let mut last = LastTime { inner: &mut writer, t: settings.t0, progress };
    let ended = run_into(&model, &settings, &prepared, &mut last);
    last.progress.finish();
    let t_last = last.t;
    if ended.sink_failed {
        // the output itself failed (a full disk): nothing is renamed into place
        return Err(ended.failure.unwrap_or_else(|| anyhow::anyhow!("cannot write the output")));
    }
    let reason = ended.failure.as_ref().map(|e| format!("{e:#}"));
    let ending = Ending {
        stop: ended.stop.as_ref().map(|s| (s.t, s.condition.as_str())),
        crossings: &ended.crossings,
        stats: &ended.stats,
        partial: reason.as_deref(),
        drift: prepared.drift(),
    };
    let written = writer.finish(&ending).context("cannot write the trajectory")?;
    if let Some(path) = &args.crossings {
        // whole or not at all, as --out; a failed run's crossings are those before the failure
        let mut file = AtomicFile::create(path)?;
        crate::simulation::record::write_csv(&mut file, columns, &ended.crossings)
            .with_context(|| format!("cannot write {}", path.display()))?;
        file.commit()?;
    }
    match written {
        Target::File(file) => file.commit()?,
        Target::Stdout(mut spool) => {
            // a failed run prints nothing on standard output (use --out to keep its rows)
            if ended.failure.is_none() {
                spool.rewind()?;
                let mut spool = std::io::BufReader::new(spool);
                std::io::copy(&mut spool.by_ref(), out)?;
            }
        }
    }
    // --quiet: the notes go nowhere (errors still to `err`)
    let mut nowhere = std::io::sink();
    let notes: &mut dyn Write = if args.quiet { &mut nowhere } else { &mut *err };
    if let Some(plot) = &plot {
        let failed = ended.failure.is_some();
        if let Some(reason) =
            plot.write(&model, &settings, &prepared, (ended.stats.accepted, t_last), failed)?
        {
            writeln!(notes, "note: the plot's finer grid stopped short, it is marked partial: {reason}")?;
        }
    }
    if let Some(failure) = &ended.failure {
        // a failure is said whatever --quiet (`notes` is `err` unless it is given)
        let err = if args.quiet { err } else { notes };
        writeln!(err, "error: {failure:#}")?;
        let files: Vec<String> = [&args.out, &args.plot, &args.crossings]
            .into_iter()
            .flatten()
            .map(|p| p.display().to_string())
            .collect();
        if !files.is_empty() {
            writeln!(
                err,
                "note: what was computed before the failure is in {}, marked partial",
                files.join(" and ")
            )?;
        }
        return Ok(1);
    }
    // Radau5's interpolant is of order 3: between its steps (grid rows, stop times) the values
    // are far less accurate than a tight rtol promises (about 1e-6 at rtol = 1e-10 on the
    // projectile), and saying nothing would be a silently inaccurate answer
    if settings.method == Method::Radau5
        && (settings.dt.is_some() || !model.stop_when.is_empty())
        && settings.rtol < 1e-6
    {
        writeln!(
            notes,
            "note: radau5 interpolates between its steps with order 3: grid rows and stop times are accurate to about 1e-6, not rtol = {:e}; use --dt 0 for the steps themselves, or bdf",
            settings.rtol
        )?;
    }
    projection::report(&prepared, &settings, notes)?;
    // why the run ended, when a stop condition ended it (the rule of docs/model-format.md
    // "Why a run stopped": nothing when it reached t_end)
    if let Some(stop) = &ended.stop {
        writeln!(notes, "note: stopped at t = {}: \"{}\" became true", Num(stop.t), stop.condition)?;
    }
    // a stop condition that never fires is reported, not an error
    if !model.stop_when.is_empty() && ended.stop.is_none() {
        let conditions: Vec<&str> = model.stop_when.iter().map(|c| c.text.as_str()).collect();
        writeln!(
            notes,
            "note: no stop condition fired before t = {} ({})",
            Num(settings.t_end),
            conditions.join(", ")
        )?;
    }
    Ok(0)
}
