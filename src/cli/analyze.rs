//! `motus analyze MODEL [--format text|json] [--range q=a:b]… [--set name=expr]… [--period]`:
//! relative equilibria, their stability, closed-form solutions, the forced response and the
//! first integral with its period (motus-analysis).

use super::derive::mass_matrix::largest_coupled_block;
use anyhow::{Context, bail};
use clap::{Args, ValueEnum};
use motus_analysis::{Options, analyze, analyze_mass_matrix};
use motus_expr::Expr;
use motus_model::motus_mechanics::{Coordinate, EquationsOfMotion, MassMatrixForm};
use motus_model::{Model, ModelError, derive_model, derive_model_mass_matrix};
use std::io::Write;
use std::path::PathBuf;

#[derive(Debug, Args)]
pub struct AnalyzeArgs {
    /// The model file (TOML, see docs/model-format.md).
    #[arg(value_name = "MODEL")]
    model: PathBuf,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Text)]
    format: Format,
    /// Search range of a coordinate for equilibria found numerically (`--range theta=-3.2:3.2`).
    #[arg(long = "range", value_name = "Q=A:B")]
    ranges: Vec<String>,
    /// Replace a parameter by an expression before the analysis (`--set "F0=0"`, `--set "omega=sqrt(k_s/m)"`).
    #[arg(long = "set", value_name = "NAME=EXPR")]
    set: Vec<String>,
    /// The first integral, turning points and period of one autonomous coordinate (§6.13),
    /// or why there is none (they are in the report whenever there is one).
    #[arg(long)]
    period: bool,
}

/// The largest mass-matrix form (operations of `M` and `f`, `MassMatrixForm::operation_count`
/// without the reactions) that is analysed: above it the report says so instead of working
/// for minutes.
pub const MAX_ANALYSED_OPERATIONS: usize = 2000;

/// The equations an analysis works on, or why there is none.
pub(crate) enum Form {
    /// `q'' = f(q, q', t)`, one row per coordinate.
    Explicit(EquationsOfMotion),
    /// `M q'' = f` when the mass matrix couples two or more accelerations: the explicit solve
    /// of a chain grows steeply, and its linearisation is `M(q_E)^-1` times `f`'s.
    MassMatrix(MassMatrixForm),
    /// Not analysed, and why (the text after "not analysed: ").
    Refused(String),
}

/// The form analysed: refused with implicit constraints (equilibria and stability must be
/// taken on the constraint, which the analysis does not yet do) and above
/// [`MAX_ANALYSED_OPERATIONS`]; the mass-matrix form where `M` couples accelerations;
/// else the explicit solve.
pub(crate) fn choose_form(model: &Model) -> Result<Form, ModelError> {
    if !model.problem.constraints.is_empty() {
        return Ok(Form::Refused(
            "the model has implicit constraints ([constraints]); equilibria and stability must be taken on the constraint, and the analysis does not yet restrict itself to it (write the coordinates the constraint leaves free instead)"
                .to_owned(),
        ));
    }
    let free: usize = model
        .problem
        .particles
        .iter()
        .map(|p| p.placement.coordinates.iter().filter(|(_, c)| matches!(c, Coordinate::Free)).count())
        .sum();
    // (one coordinate has nothing to couple: no mass-matrix derivation; one that fails falls
    // back to the explicit solve, whose error is the one reported)
    if free >= 2
        && let Ok(form) = derive_model_mass_matrix(model)
        && largest_coupled_block(&form) >= 2
    {
        let size: usize =
            form.mass_matrix.iter().flatten().chain(&form.forcing).map(Expr::operation_count).sum();
        if size > MAX_ANALYSED_OPERATIONS {
            return Ok(Form::Refused(format!(
                "the equations are too large to analyse ({size} operations in M and f, more than {MAX_ANALYSED_OPERATIONS})"
            )));
        }
        return Ok(Form::MassMatrix(form));
    }
    derive_model(model).map(Form::Explicit)
}

fn not_analysed(args: &AnalyzeArgs, out: &mut dyn Write, why: &str) -> anyhow::Result<()> {
    let note = format!("not analysed: {why}");
    match args.format {
        Format::Text => writeln!(out, "equilibria: {note}")?,
        Format::Json => writeln!(
            out,
            "{}",
            serde_json::to_string_pretty(
                &serde_json::json!({"equilibria": [], "closed_form": null, "notes": [note]})
            )?
        )?,
    }
    Ok(())
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
enum Format {
    Text,
    Json,
}

fn name(text: &str, what: &str) -> anyhow::Result<motus_expr::Symbol> {
    motus_expr::parse(text.trim())
        .ok()
        .and_then(|e| e.as_sym())
        .with_context(|| format!("{what}: `{}` is not a name", text.trim()))
}

pub fn run(args: &AnalyzeArgs, out: &mut dyn Write, err: &mut dyn Write) -> anyhow::Result<u8> {
    let model = match motus_model::load(&args.model) {
        Ok(m) => m,
        Err(e) => {
            write!(err, "{}", e.report())?;
            return Ok(1);
        }
    };
    let derived = match choose_form(&model) {
        Ok(d) => d,
        Err(e) => {
            write!(err, "{}", e.report())?;
            return Ok(1);
        }
    };
    let eom = match &derived {
        Form::Refused(note) => {
            not_analysed(args, out, note)?;
            return Ok(0);
        }
        Form::Explicit(eom) => eom,
        Form::MassMatrix(form) => &EquationsOfMotion {
            free_coordinates: form.free_coordinates.clone(),
            equations: Vec::new(),
            reactions: Vec::new(),
            components: Vec::new(),
        },
    };
    let mut options = Options { period: args.period, ..Options::default() };
    for r in &args.ranges {
        let what = format!("--range {r}");
        let Some((q, range)) = r.split_once('=') else {
            bail!("{what}: expected Q=A:B, e.g. theta=-3.2:3.2")
        };
        let Some((a, b)) = range.split_once(':') else {
            bail!("{what}: expected Q=A:B, e.g. theta=-3.2:3.2")
        };
        let (a, b): (f64, f64) = (
            a.trim().parse().with_context(|| format!("{what}: `{a}` is not a number"))?,
            b.trim().parse().with_context(|| format!("{what}: `{b}` is not a number"))?,
        );
        if a.partial_cmp(&b) != Some(std::cmp::Ordering::Less) || !a.is_finite() || !b.is_finite() {
            bail!("{what}: the range must be finite with A < B");
        }
        let q = name(q, &what)?;
        if !eom.free_coordinates.contains(&q) {
            let free: Vec<String> = eom.free_coordinates.iter().map(|s| s.to_string()).collect();
            bail!("{what}: `{q}` is not a free coordinate (they are {})", free.join(", "));
        }
        options.ranges.push((q, a, b));
    }
    for s in &args.set {
        let what = format!("--set {s}");
        let Some((p, e)) = s.split_once('=') else { bail!("{what}: expected NAME=EXPR, e.g. F0=0") };
        let p = name(p, &what)?;
        if !model.parameters.iter().any(|(q, _)| *q == p) {
            bail!("{what}: `{p}` is not a parameter of the model");
        }
        let e = motus_expr::parse(e.trim())
            .map_err(|_| anyhow::anyhow!("{what}: `{}` is not an expression", e.trim()))?;
        options.set.push((p, e));
    }
    let analysis = match &derived {
        Form::MassMatrix(form) => analyze_mass_matrix(&model, form, &options),
        _ => analyze(&model, eom, &options),
    }
    .map_err(|e| anyhow::anyhow!("{}: {e}", model.file.name()))?;
    match args.format {
        Format::Text => write!(out, "{}", analysis.to_text())?,
        Format::Json => writeln!(out, "{}", serde_json::to_string_pretty(&analysis)?)?,
    }
    Ok(0)
}
