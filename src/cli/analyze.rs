//! `motus analyze MODEL [--format text|json] [--range q=a:b]… [--set name=expr]… [--period]`:
//! relative equilibria, their stability, closed-form solutions, the forced response and the
//! first integral with its period (motus-analysis).

use crate::Analyzed;
use crate::analysis::{Options, analyze_chosen};
use anyhow::{Context, bail};
use clap::{Args, ValueEnum};
use motus_model::motus_mechanics::EquationsOfMotion;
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

/// The form analysed and its bound are the library's (`motus::analysis`), shared with
/// `linearize`, `report` and `Model::analyze`.
pub(crate) use crate::analysis::{AnalysedForm as Form, choose_form};

/// A refusal is a normal answer (exit status 0), printed as `Model::analyze`'s `Analyzed`.
fn not_analysed(args: &AnalyzeArgs, out: &mut dyn Write, why: &str) -> anyhow::Result<()> {
    let refused = Analyzed::Refused(why.to_owned());
    match args.format {
        Format::Text => write!(out, "{}", refused.to_text())?,
        Format::Json => writeln!(out, "{}", serde_json::to_string_pretty(&refused)?)?,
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
        if !model.parameters.iter().any(|q| q.symbol == p) {
            bail!("{what}: `{p}` is not a parameter of the model");
        }
        let e = motus_expr::parse(e.trim())
            .map_err(|_| anyhow::anyhow!("{what}: `{}` is not an expression", e.trim()))?;
        options.set.push((p, e));
    }
    let analysis = match analyze_chosen(&model, &derived, &options)
        .map_err(|e| anyhow::anyhow!("{}: {e}", model.file.name()))?
    {
        Analyzed::Done(a) => a,
        Analyzed::Refused(note) => {
            not_analysed(args, out, &note)?;
            return Ok(0);
        }
    };
    match args.format {
        Format::Text => write!(out, "{}", analysis.to_text())?,
        Format::Json => writeln!(out, "{}", serde_json::to_string_pretty(&analysis)?)?,
    }
    Ok(0)
}
