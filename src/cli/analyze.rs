//! `motus analyze MODEL [--format text|json] [--range q=a:b]… [--set name=expr]… [--period]`:
//! relative equilibria, their stability, closed-form solutions, the forced response and the
//! first integral with its period (motus-analysis).

use anyhow::{Context, bail};
use clap::{Args, ValueEnum};
use motus_analysis::{Options, analyze};
use motus_model::derive_model;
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
    let model = match motus_model::load(&args.model).and_then(|m| derive_model(&m).map(|eom| (m, eom))) {
        Ok(pair) => pair,
        Err(e) => {
            write!(err, "{}", e.report())?;
            return Ok(1);
        }
    };
    let (model, eom) = model;
    // The analysis linearises the equations in every free coordinate; with implicit
    // constraints the motion lives on phi = 0, and equilibria and stability off it would be
    // wrong answers: refused with a note until the analysis restricts itself to the constraints.
    if !model.problem.constraints.is_empty() {
        let note = "not analysed: the model has implicit constraints ([constraints]), and the analysis does not yet restrict equilibria and stability to them";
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
        return Ok(0);
    }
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
    let analysis =
        analyze(&model, &eom, &options).map_err(|e| anyhow::anyhow!("{}: {e}", model.file.name()))?;
    match args.format {
        Format::Text => write!(out, "{}", analysis.to_text())?,
        Format::Json => writeln!(out, "{}", serde_json::to_string_pretty(&analysis)?)?,
    }
    Ok(0)
}
