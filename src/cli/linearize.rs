//! `motus linearize MODEL --about "q1=v1,q2=v2"` or `--about equilibrium:N`: the equations of
//! motion linearised about a rest point (Example 6.15's small-motion equations (6.93a)),
//! `q'' = f(q_E, 0, t) + ∂f/∂q (q - q_E) + ∂f/∂q' q'`, printed like `motus derive`.
//!
//! The point must be an equilibrium: `f(q_E, 0, t) = 0` identically (else an error gives the
//! residual). `equilibrium:N` takes the N-th equilibrium of `motus analyze`'s list (1-based;
//! a family `2*pi*n` at `n = 0`). Models with implicit constraints are refused (the
//! linearisation must be taken on the constraint, not done yet).
//!
//! `--model OUT.toml` also writes a model file of the linear equations (`model_file.rs`),
//! atomically, and never over the input.

mod model_file;

use crate::Analyzed;
use crate::analysis::{Options, System, analyze_chosen, linearized};
use crate::cli::atomic::{AtomicFile, check_outputs};
use anyhow::{Context, bail};
use clap::Args;
use motus_expr::{Expr, Symbol};
use motus_model::{Model, derive_model};
use std::io::Write;
use std::path::PathBuf;

use super::analyze::{Form, choose_form};

#[derive(Debug, Args)]
pub struct LinearizeArgs {
    /// The model file (TOML, see docs/model-format.md).
    #[arg(value_name = "MODEL")]
    input: PathBuf,
    /// The rest point: every free coordinate's value (`--about "x=0,y=0"`), or the N-th
    /// equilibrium of `motus analyze` (`--about equilibrium:1`).
    #[arg(long, value_name = "POINT")]
    about: String,
    /// Also write a model file of the linear equations here (read back by every command).
    #[arg(long, value_name = "OUT.toml")]
    model: Option<PathBuf>,
}

pub fn run(args: &LinearizeArgs, out: &mut dyn Write, err: &mut dyn Write) -> anyhow::Result<u8> {
    if let Some(out) = &args.model {
        check_outputs(&[("--model", out)], &[("model", &args.input)])?;
    }
    let model = match motus_model::load(&args.input) {
        Ok(m) => m,
        Err(e) => {
            write!(err, "{}", e.report())?;
            return Ok(1);
        }
    };
    let file = model.file.name().to_string();
    if !model.problem.constraints.is_empty() {
        bail!(
            "{file}: not linearised: the model has implicit constraints ([constraints]); the linearisation must be taken on the constraint, which is not done yet (write the coordinates the constraint leaves free instead)"
        );
    }
    let eom = match derive_model(&model) {
        Ok(eom) => eom,
        Err(e) => {
            write!(err, "{}", e.report())?;
            return Ok(1);
        }
    };
    let system = crate::analysis::system(&model, &eom).map_err(|e| anyhow::anyhow!("{file}: {e}"))?;
    let point = match args.about.trim().strip_prefix("equilibrium:") {
        Some(n) => equilibrium(&model, &eom, n)?,
        None => given_point(&args.about, &system.coordinates)?,
    };
    let residuals = residuals(&model, &system, &point);
    if !residuals.is_empty() {
        let list: Vec<String> = residuals.iter().map(|(q, r)| format!("{q}'' = {r}")).collect();
        bail!(
            "{file}: --about {}: not an equilibrium: at rest there {} (the residual; an equilibrium has every q'' = 0)",
            args.about.trim(),
            list.join(", ")
        );
    }
    let lin = linearized(&system, &point).map_err(|e| anyhow::anyhow!("{file}: {e}"))?;
    writeln!(out, "model: {}", model.name)?;
    let at: Vec<String> = point.iter().map(|(q, v)| format!("{q} = {v}")).collect();
    writeln!(out, "linearised about: {} (at rest)", at.join(", "))?;
    writeln!(out, "equations of motion (linear in the displacements from it):")?;
    for (q, f) in lin.coordinates.iter().zip(&lin.rhs) {
        writeln!(out, "  {q}'' = {f}")?;
    }
    if let Some(path) = &args.model {
        let text = model_file::model_text(&model, &file, &point, &lin.coordinates, &lin.rhs);
        let mut target = AtomicFile::create(path)?;
        target.write_all(text.as_bytes()).with_context(|| format!("cannot write {}", path.display()))?;
        target.commit()?;
        writeln!(out, "model file: {}", path.display())?;
    }
    Ok(0)
}

/// `q1=v1,q2=v2`: a value (an expression of the parameters) for every free coordinate.
fn given_point(text: &str, coordinates: &[Symbol]) -> anyhow::Result<Vec<(Symbol, Expr)>> {
    let what = format!("--about {}", text.trim());
    let mut point: Vec<(Symbol, Expr)> = Vec::new();
    for part in text.split(',') {
        let Some((q, v)) = part.split_once('=') else {
            bail!("{what}: expected Q=VALUE,…, e.g. \"x=0,y=0\", or equilibrium:N")
        };
        let q = motus_expr::parse(q.trim())
            .ok()
            .and_then(|e| e.as_sym())
            .with_context(|| format!("{what}: `{}` is not a name", q.trim()))?;
        if !coordinates.contains(&q) {
            bail!("{what}: `{q}` is not a free coordinate (they are {})", names(coordinates));
        }
        if point.iter().any(|(s, _)| *s == q) {
            bail!("{what}: `{q}` is given twice");
        }
        let v = motus_expr::parse(v.trim())
            .map_err(|_| anyhow::anyhow!("{what}: `{}` is not an expression", v.trim()))?;
        if v.any_symbol(&|s| coordinates.contains(&s.base())) {
            bail!("{what}: the value of `{q}` must not name a coordinate");
        }
        point.push((q, v));
    }
    let missing: Vec<Symbol> =
        coordinates.iter().copied().filter(|q| !point.iter().any(|(s, _)| s == q)).collect();
    if !missing.is_empty() {
        bail!("{what}: give every free coordinate (missing: {})", names(&missing));
    }
    point.sort_by_key(|(q, _)| coordinates.iter().position(|c| c == q));
    Ok(point)
}

/// The N-th equilibrium (1-based) of `motus analyze`'s report.
fn equilibrium(
    model: &Model,
    eom: &motus_model::motus_mechanics::EquationsOfMotion,
    n: &str,
) -> anyhow::Result<Vec<(Symbol, Expr)>> {
    let file = model.file.name().to_string();
    let what = format!("--about equilibrium:{}", n.trim());
    let n: usize =
        n.trim().parse().ok().filter(|n| *n >= 1).with_context(|| format!("{what}: N is 1, 2, …"))?;
    let options = Options::default();
    let form = match choose_form(model).map_err(|e| anyhow::anyhow!("{file}: {e}"))? {
        // the explicit equations the caller derived, not derived again
        Form::Explicit(_) => Form::Explicit(eom.clone()),
        other => other,
    };
    let analysis = match analyze_chosen(model, &form, &options).map_err(|e| anyhow::anyhow!("{file}: {e}"))? {
        Analyzed::Done(a) => a,
        Analyzed::Refused(why) => bail!("{file}: {what}: not analysed: {why}"),
    };
    let count = analysis.equilibria.len();
    let Some(found) = analysis.equilibria.get(n - 1) else {
        bail!(
            "{file}: {what}: `motus analyze` finds {count} equilibri{}",
            if count == 1 { "um" } else { "a" }
        )
    };
    let mut point = Vec::new();
    for (q, v) in &found.values {
        let Some(r) = v.representative() else {
            bail!("{file}: {what}: `{q}` is {} there; give the point with --about \"{q}=…,…\"", v.text())
        };
        point.push((*q, r));
    }
    Ok(point)
}

/// The accelerations at rest at the point that are not identically zero.
fn residuals(model: &Model, system: &System, point: &[(Symbol, Expr)]) -> Vec<(Symbol, Expr)> {
    let mut out = Vec::new();
    for (q, f) in system.coordinates.iter().zip(&system.rhs) {
        let mut at = f.clone();
        for c in &system.coordinates {
            at = at.subs(c.derivative(), &Expr::zero());
        }
        for (c, v) in point {
            at = at.subs(*c, v);
        }
        let r = at.normal(&model.problem.assumptions);
        if !r.is_zero() {
            out.push((*q, r));
        }
    }
    out
}

fn names(symbols: &[Symbol]) -> String {
    symbols.iter().map(|s| s.to_string()).collect::<Vec<_>>().join(", ")
}
