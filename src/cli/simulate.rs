//! `motus simulate MODEL [--set k=v]… [--t-end T] [--dt D] [--method M] [--rtol R] [--atol A]
//! [--out FILE.csv|FILE.json] [--plot FILE.svg] [--phase]`
//!
//! The model is derived, its equations compiled to a first-order system
//! `[q1, q1', q2, q2', …]` (motus-compile) and solved (motus-ode), with the reactions evaluated
//! at every output time and the `[simulate] stop_when` conditions located exactly.

use anyhow::{Context, bail};
use clap::Args;
use motus_compile::FirstOrderSystem;
use motus_expr::Symbol;
use motus_model::{Model, derive_model};
use motus_ode::{Direction, Event, Method, Options, Output, Solution, SolveError, solve};
use serde::Serialize;
use std::fmt::Write as _;
use std::io::Write;
use std::path::{Path, PathBuf};

#[derive(Debug, Args)]
pub struct SimulateArgs {
    /// The model file (TOML, see docs/model-format.md).
    #[arg(value_name = "MODEL")]
    model: PathBuf,
    /// Override a parameter or an initial value (`--set g=9.8 --set "phi'=0.1"`).
    #[arg(long = "set", value_name = "NAME=VALUE")]
    set: Vec<String>,
    /// End time (default: `[simulate] t_end`, else 10).
    #[arg(long)]
    t_end: Option<f64>,
    /// Output interval (default: `[simulate] dt`, else (t_end - t0)/200); 0 for the solver's steps.
    #[arg(long)]
    dt: Option<f64>,
    /// Method: dop853 (default), dopri5, radau5 or bdf.
    #[arg(long)]
    method: Option<String>,
    /// Relative tolerance (default 1e-10).
    #[arg(long)]
    rtol: Option<f64>,
    /// Absolute tolerance (default 1e-12).
    #[arg(long)]
    atol: Option<f64>,
    /// Write the trajectory to FILE.csv or FILE.json (default: CSV on standard output).
    #[arg(long, value_name = "FILE")]
    out: Option<PathBuf>,
    /// Plot the coordinates against time to FILE.svg.
    #[arg(long, value_name = "FILE")]
    plot: Option<PathBuf>,
    /// With --plot, draw the phase plane (q', q) of a one-coordinate model instead.
    #[arg(long)]
    phase: bool,
    /// Compile the right-hand side to native code (Cranelift) instead of interpreting it: for
    /// long solves (the results are the same bits). Needs a motus built with `--features jit`.
    #[arg(long)]
    jit: bool,
}

/// The settings of one run: `[simulate]`, then the command line.
#[derive(Clone, Debug)]
pub struct Settings {
    pub t0: f64,
    pub t_end: f64,
    /// `None`: the solver's steps.
    pub dt: Option<f64>,
    pub method: Method,
    pub rtol: f64,
    pub atol: f64,
    pub max_steps: usize,
    pub max_step: Option<f64>,
    /// The right-hand side as native code (the `jit` feature) rather than interpreted.
    pub jit: bool,
}

/// A trajectory: the columns `t, q, q', …, reactions…` and one row per output time.
#[derive(Clone, Debug)]
pub struct Trajectory {
    pub columns: Vec<String>,
    pub rows: Vec<Vec<f64>>,
    pub solution: Solution,
    pub settings: Settings,
    /// The condition that stopped the run, as written, and when.
    pub stop: Option<(f64, String)>,
}

fn number(table: &toml::Table, key: &str) -> Option<f64> {
    match table.get(key)? {
        toml::Value::Float(f) => Some(*f),
        toml::Value::Integer(i) => Some(*i as f64),
        _ => None,
    }
}

/// The settings of `model`'s `[simulate]` with the command line's overrides.
fn settings(model: &Model, args: &SimulateArgs) -> anyhow::Result<Settings> {
    let table = &model.simulate;
    let t0 = number(table, "t0").unwrap_or(0.0);
    let t_end = args.t_end.or_else(|| number(table, "t_end")).unwrap_or(10.0);
    if t_end.partial_cmp(&t0) != Some(std::cmp::Ordering::Greater) || !t_end.is_finite() {
        bail!("the end time {t_end} must be finite and after the start time {t0}");
    }
    let dt = match args.dt.or_else(|| number(table, "dt")) {
        Some(0.0) => None,
        Some(dt) if dt > 0.0 && dt.is_finite() => Some(dt),
        Some(dt) => bail!("the output interval dt = {dt} must be positive (or 0 for the solver's steps)"),
        None => Some((t_end - t0) / 200.0),
    };
    let method = match args.method.as_deref().or_else(|| table.get("method").and_then(|v| v.as_str())) {
        Some(name) => name.parse::<Method>().map_err(|e| anyhow::anyhow!("{e}"))?,
        None => Method::default(),
    };
    let max_steps = match table.get("max_steps") {
        Some(toml::Value::Integer(n)) if *n > 0 => *n as usize,
        Some(_) => bail!("[simulate] max_steps must be a positive integer"),
        None => 1_000_000,
    };
    Ok(Settings {
        t0,
        t_end,
        dt,
        method,
        rtol: args.rtol.or_else(|| number(table, "rtol")).unwrap_or(1e-10),
        atol: args.atol.or_else(|| number(table, "atol")).unwrap_or(1e-12),
        max_steps,
        max_step: number(table, "max_step"),
        jit: args.jit,
    })
}

/// Apply `--set name=value` to the parameters and initial values.
fn apply_sets(model: &mut Model, sets: &[String]) -> anyhow::Result<()> {
    for s in sets {
        let Some((name, value)) = s.split_once('=') else {
            bail!("--set {s}: expected NAME=VALUE, e.g. --set g=9.81");
        };
        let (name, value) = (name.trim(), value.trim());
        let v: f64 = value
            .parse()
            .ok()
            .filter(|v: &f64| v.is_finite())
            .with_context(|| format!("--set {s}: `{value}` is not a finite number"))?;
        let symbol = motus_expr::parse(name).ok().and_then(|e| e.as_sym());
        let Some(symbol) = symbol else { bail!("--set {s}: `{name}` is not a name") };
        if let Some(p) = model.parameters.iter_mut().find(|(p, _)| *p == symbol) {
            p.1 = v;
            continue;
        }
        let free: Vec<Symbol> =
            model.problem.particles.iter().flat_map(|p| p.placement.free_coordinates()).collect();
        if symbol.order() <= 1 && free.contains(&symbol.base()) {
            match model.initial.iter_mut().find(|(q, _)| *q == symbol) {
                Some(q) => q.1 = v,
                None => model.initial.push((symbol, v)),
            }
            continue;
        }
        let mut names: Vec<String> = model.parameters.iter().map(|(p, _)| p.to_string()).collect();
        for q in &free {
            names.push(q.to_string());
            names.push(q.derivative().to_string());
        }
        let hint = motus_expr::suggest::nearest(name, names.clone())
            .map(|n| format!("did you mean `{n}`?"))
            .unwrap_or_else(|| format!("the names are {}", names.join(", ")));
        bail!("--set {s}: `{name}` is neither a parameter nor a free coordinate or its rate; {hint}");
    }
    Ok(())
}

/// Derive, compile and solve `model`.
pub fn simulate(model: &Model, settings: &Settings) -> anyhow::Result<Trajectory> {
    let file = model.file.name().to_owned();
    let eom = derive_model(model).map_err(|e| anyhow::anyhow!("{}", e.report()))?;
    let time = model.problem.time;
    let extras: Vec<(String, motus_expr::Expr)> =
        model.stop_when.iter().map(|c| (c.text.clone(), c.value.clone())).collect();
    let system = FirstOrderSystem::from_equations_with(&eom, time, &model.parameters, &extras)
        .map_err(|e| anyhow::anyhow!("{file}: cannot compile the equations: {e}"))?;
    if system.dimension() == 0 {
        return prescribed(model, &system, settings);
    }
    // the initial state, every value named
    let mut missing = Vec::new();
    let y0: Vec<f64> = system
        .states()
        .iter()
        .map(|s| match model.initial.iter().find(|(q, _)| q == s) {
            Some((_, v)) => *v,
            None => {
                missing.push(format!("\"{s}\" = 0.0"));
                f64::NAN
            }
        })
        .collect();
    if !missing.is_empty() {
        bail!(
            "{file}: no initial value for {}; add to [initial]: {} (or --set)",
            missing
                .iter()
                .map(|m| m.split(" = ").next().unwrap_or("").trim_matches('"'))
                .collect::<Vec<_>>()
                .join(", "),
            missing.join(", ")
        );
    }
    let mut options = Options::new(settings.t0, settings.t_end);
    options.method = settings.method;
    options.rtol = settings.rtol;
    options.atol = settings.atol;
    options.max_steps = settings.max_steps;
    options.max_step = settings.max_step;
    options.output = match settings.dt {
        Some(dt) => Output::Grid(dt),
        None => Output::Steps,
    };
    // the stop conditions: `value < 0` becomes true falling through zero
    let params: Vec<f64> = system.parameter_values().to_vec();
    let extra_tape = std::sync::Arc::new(system.extra_tape().clone());
    let n_extra = model.stop_when.len();
    let events: Vec<Event> = model
        .stop_when
        .iter()
        .enumerate()
        .map(|(i, c)| {
            let (tape, p) = (extra_tape.clone(), params.clone());
            // Evaluated at 8 points of every step and in the root search: no allocation for
            // the usual handful of conditions.
            let g = move |t: f64, y: &[f64]| {
                let (mut small, mut large) = ([0.0; 8], Vec::new());
                let out = if n_extra <= small.len() {
                    &mut small[..n_extra]
                } else {
                    large.resize(n_extra, 0.0);
                    &mut large[..]
                };
                tape.eval(t, y, &p, out);
                out[i]
            };
            let direction = if c.below { Direction::Falling } else { Direction::Rising };
            Event::new(c.text.clone(), direction, g)
        })
        .collect();
    // native code computes the interpreter's bits (motus-compile's tests): only the speed differs
    #[cfg(feature = "jit")]
    let native = settings
        .jit
        .then(|| system.jit_rhs())
        .transpose()
        .map_err(|e| anyhow::anyhow!("{file}: cannot compile to native code: {e}"))?;
    #[cfg(not(feature = "jit"))]
    if settings.jit {
        bail!(
            "--jit: this motus was built without native code; build it with `cargo build --release --features jit`"
        );
    }
    let rhs = |t: f64, y: &[f64], dy: &mut [f64]| {
        #[cfg(feature = "jit")]
        if let Some(native) = &native {
            return native.call(t, y, dy);
        }
        system.rhs(t, y, dy)
    };
    let ode = motus_ode::FnSystem::new(system.dimension(), rhs);
    let names: Vec<String> = system.states().iter().map(|s| s.derivative().to_string()).collect();
    let solution = solve(&ode, &y0, &options, &events).map_err(|e| match e {
        SolveError::NonFiniteRhs { t, component, value } => anyhow::anyhow!(
            "{file}: the right-hand side is not finite at t = {t}: {} = {value} (the equation of `{}`); check the parameters and initial values",
            names.get(component).map(String::as_str).unwrap_or("?"),
            system.states().get(component).map(|s| s.base().to_string()).unwrap_or_default(),
        ),
        other => anyhow::anyhow!("{file}: {other}"),
    })?;
    let mut columns = vec!["t".to_owned()];
    columns.extend(system.state_names());
    columns.extend(system.reaction_names());
    let rows = rows_with_reactions(&file, &system, solution.rows())?;
    let stop = solution.stop.as_ref().map(|s| (s.t, s.name.clone()));
    Ok(Trajectory { columns, rows, solution, settings: settings.clone(), stop })
}

/// The output rows `t, y…, reactions…` at the given times and states; a reaction that is not
/// finite is an error naming it (a silent `inf` column would be a wrong answer).
fn rows_with_reactions<'a>(
    file: &str,
    system: &FirstOrderSystem,
    states: impl Iterator<Item = (f64, &'a [f64])>,
) -> anyhow::Result<Vec<Vec<f64>>> {
    let names = system.reaction_names();
    let mut reactions = vec![0.0; names.len()];
    let mut rows = Vec::new();
    for (t, y) in states {
        system.reactions(t, y, &mut reactions);
        if let Some(i) = reactions.iter().position(|r| !r.is_finite()) {
            bail!(
                "{file}: the reaction `{}` is not finite at t = {t} ({}); check the parameters and initial values",
                names[i],
                reactions[i]
            );
        }
        rows.push(std::iter::once(t).chain(y.iter().copied()).chain(reactions.iter().copied()).collect());
    }
    Ok(rows)
}

/// A prescribed motion (every coordinate fixed: Examples 6.1, 6.6): nothing to integrate, the
/// reactions are functions of `t` alone, tabulated on the grid; a stop condition becomes true
/// at a time located by bisection to adjacent floats.
fn prescribed(model: &Model, system: &FirstOrderSystem, settings: &Settings) -> anyhow::Result<Trajectory> {
    let file = model.file.name();
    let (t0, t_end) = (settings.t0, settings.t_end);
    let dt = settings.dt.unwrap_or((t_end - t0) / 200.0);
    let n = ((t_end - t0) / dt).floor() as usize;
    if n > 10_000_000 {
        bail!("{file}: the output interval dt = {dt} gives more than 10^7 rows");
    }
    let mut times: Vec<f64> = (0..=n).map(|k| t0 + k as f64 * dt).filter(|t| *t < t_end).collect();
    times.push(t_end);
    let extras = system.extra_names().len();
    let mut out = vec![0.0; extras];
    let mut condition = |t: f64| -> Vec<bool> {
        system.extras(t, &[], &mut out);
        model.stop_when.iter().zip(&out).map(|(c, v)| if c.below { *v < 0.0 } else { *v > 0.0 }).collect()
    };
    let mut stop = None;
    let mut before = condition(t0);
    for k in 1..times.len() {
        let now = condition(times[k]);
        if let Some(i) = (0..now.len()).find(|&i| now[i] && !before[i]) {
            // bisect on the transition of condition i: false at lo, true at hi
            let (mut lo, mut hi) = (times[k - 1], times[k]);
            while hi - lo > f64::EPSILON * hi.abs().max(lo.abs()).max(f64::MIN_POSITIVE) {
                let mid = 0.5 * (lo + hi);
                if mid <= lo || mid >= hi {
                    break;
                }
                if condition(mid)[i] { hi = mid } else { lo = mid }
            }
            times.truncate(k);
            times.push(hi);
            stop = Some((hi, model.stop_when[i].text.clone(), i));
            break;
        }
        before = now;
    }
    let mut columns = vec!["t".to_owned()];
    columns.extend(system.reaction_names());
    let rows = rows_with_reactions(file, system, times.iter().map(|&t| (t, &[] as &[f64])))?;
    let solution = Solution {
        dim: 0,
        t: times,
        y: Vec::new(),
        stop: stop.as_ref().map(|(t, c, i)| motus_ode::StopInfo { t: *t, event: *i, name: c.clone() }),
        stats: motus_ode::Stats::default(),
    };
    let stop = stop.map(|(t, c, _)| (t, c));
    Ok(Trajectory { columns, rows, solution, settings: settings.clone(), stop })
}

/// The CSV text: a header and one row per output time (`{:?}` of each number: the shortest
/// text that reads back to the same f64).
pub fn csv(tr: &Trajectory) -> String {
    let mut s = tr.columns.join(",");
    s.push('\n');
    for row in &tr.rows {
        let cells: Vec<String> = row.iter().map(|v| format!("{v:?}")).collect();
        let _ = writeln!(s, "{}", cells.join(","));
    }
    s
}

#[derive(Serialize)]
struct JsonTrajectory<'a> {
    model: &'a str,
    method: &'static str,
    rtol: f64,
    atol: f64,
    columns: &'a [String],
    rows: &'a [Vec<f64>],
    stop: Option<JsonStop>,
    stats: JsonStats,
}

#[derive(Serialize)]
struct JsonStop {
    t: f64,
    condition: String,
}

#[derive(Serialize)]
struct JsonStats {
    steps: usize,
    rejected: Option<usize>,
    rhs_evaluations: usize,
    jacobian_evaluations: usize,
}

pub fn json(model: &Model, tr: &Trajectory) -> anyhow::Result<String> {
    let st = &tr.solution.stats;
    let j = JsonTrajectory {
        model: &model.name,
        method: tr.settings.method.name(),
        rtol: tr.settings.rtol,
        atol: tr.settings.atol,
        columns: &tr.columns,
        rows: &tr.rows,
        stop: tr.stop.as_ref().map(|(t, c)| JsonStop { t: *t, condition: c.clone() }),
        stats: JsonStats {
            steps: st.accepted,
            rejected: st.rejected,
            rhs_evaluations: st.rhs_evaluations,
            jacobian_evaluations: st.jacobian_evaluations,
        },
    };
    Ok(serde_json::to_string_pretty(&j)? + "\n")
}

/// Plot the coordinates against time, or the phase plane of a one-coordinate model.
fn plot(model: &Model, tr: &Trajectory, path: &Path, phase: bool) -> anyhow::Result<()> {
    use plotters::prelude::*;
    let n_states = tr.solution.dim;
    let coordinates: Vec<usize> = (0..n_states).step_by(2).map(|i| i + 1).collect();
    if phase && coordinates.len() != 1 {
        bail!("--phase needs a model with one free coordinate; this one has {}", coordinates.len());
    }
    let series: Vec<(String, Vec<(f64, f64)>)> = if phase {
        vec![(
            format!("{}' against {}", tr.columns[1], tr.columns[1]),
            tr.rows.iter().map(|r| (r[1], r[2])).collect(),
        )]
    } else {
        coordinates
            .iter()
            .map(|&c| (tr.columns[c].clone(), tr.rows.iter().map(|r| (r[0], r[c])).collect()))
            .collect()
    };
    let bounds = |f: &dyn Fn(&(f64, f64)) -> f64| {
        let values = series.iter().flat_map(|(_, s)| s.iter().map(f));
        let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| (lo.min(v), hi.max(v)));
        if !lo.is_finite() || !hi.is_finite() {
            (0.0, 1.0)
        } else if hi - lo < 1e-12 * hi.abs().max(1.0) {
            (lo - 0.5, hi + 0.5)
        } else {
            (lo, hi)
        }
    };
    let (x0, x1) = bounds(&|p| p.0);
    let (y0, y1) = bounds(&|p| p.1);
    let root = SVGBackend::new(path, (800, 500)).into_drawing_area();
    let err = |e: &dyn std::fmt::Display| anyhow::anyhow!("cannot plot to {}: {e}", path.display());
    root.fill(&WHITE).map_err(|e| err(&e))?;
    let mut chart = ChartBuilder::on(&root)
        .caption(&model.name, ("sans-serif", 18))
        .margin(12)
        .x_label_area_size(36)
        .y_label_area_size(56)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(|e| err(&e))?;
    let (xl, yl) =
        if phase { (tr.columns[1].clone(), tr.columns[2].clone()) } else { ("t".to_owned(), String::new()) };
    chart.configure_mesh().x_desc(xl).y_desc(yl).draw().map_err(|e| err(&e))?;
    for (i, (name, points)) in series.into_iter().enumerate() {
        let color = Palette99::pick(i).to_rgba();
        chart
            .draw_series(LineSeries::new(points, color.stroke_width(2)))
            .map_err(|e| err(&e))?
            .label(name)
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], color.stroke_width(2)));
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()
        .map_err(|e| err(&e))?;
    root.present().map_err(|e| err(&e))?;
    Ok(())
}

pub fn run(args: &SimulateArgs, out: &mut dyn Write, err: &mut dyn Write) -> anyhow::Result<u8> {
    let mut model = match motus_model::load(&args.model) {
        Ok(m) => m,
        Err(e) => {
            write!(err, "{}", e.report())?;
            return Ok(1);
        }
    };
    apply_sets(&mut model, &args.set)?;
    let settings = settings(&model, args)?;
    let tr = simulate(&model, &settings)?;
    match &args.out {
        None => write!(out, "{}", csv(&tr))?,
        Some(path) => {
            let text = match path.extension().and_then(|e| e.to_str()) {
                Some("json") => json(&model, &tr)?,
                Some("csv") => csv(&tr),
                _ => bail!("--out {}: the file must end in .csv or .json", path.display()),
            };
            std::fs::write(path, text).with_context(|| format!("cannot write {}", path.display()))?;
        }
    }
    if let Some(path) = &args.plot {
        plot(&model, &tr, path, args.phase)?;
    }
    // Radau5's interpolant is of order 3: between its steps (grid rows, stop times) the values
    // are far less accurate than a tight rtol promises (about 1e-6 at rtol = 1e-10 on the
    // projectile), and saying nothing would be a silently inaccurate answer
    if settings.method == Method::Radau5
        && (settings.dt.is_some() || !model.stop_when.is_empty())
        && settings.rtol < 1e-6
    {
        writeln!(
            err,
            "note: radau5 interpolates between its steps with order 3: grid rows and stop times are accurate to about 1e-6, not rtol = {:e}; use --dt 0 for the steps themselves, or bdf",
            settings.rtol
        )?;
    }
    // a stop condition that never fires is reported, not an error
    if !model.stop_when.is_empty() && tr.stop.is_none() {
        let conditions: Vec<&str> = model.stop_when.iter().map(|c| c.text.as_str()).collect();
        writeln!(
            err,
            "note: no stop condition fired before t = {} ({})",
            settings.t_end,
            conditions.join(", ")
        )?;
    }
    Ok(0)
}
