//! `motus derive MODEL… [--format text|json|latex|sympy] [--trace] [--route newton-euler|moment]
//! [--form auto|explicit|mass-matrix]`

mod frame_terms;
pub(crate) mod mass_matrix;
mod sympy_script;

use crate::derivation::DerivedJson;
pub(crate) use crate::derivation::derive_auto;
use clap::{Args, ValueEnum};
use mass_matrix::Derived;
use motus_expr::print::escape::{latex_text, visible};
use motus_expr::{Expr, Symbol, to_latex};
use motus_model::motus_mechanics::{Component, Coordinate};
use motus_model::{Model, ModelError, derive_model, derive_model_by_moment, derive_model_mass_matrix};
use motus_simplify::{Config, cost, simplify};
use std::fmt::Write as _;
use std::io::Write;
use std::path::PathBuf;

#[derive(Debug, Args)]
pub struct DeriveArgs {
    /// Model files (TOML, see docs/model-format.md).
    #[arg(value_name = "MODEL", required = true)]
    models: Vec<PathBuf>,
    /// Output format: text to read and diff, json for programs, latex for documents, sympy
    /// for a Python script that builds the equations in SymPy.
    #[arg(long, value_enum, default_value_t = Format::Text)]
    format: Format,
    /// With text output, show each step: the forces on the basis, the acceleration
    /// components and the component equations before the solve.
    #[arg(long)]
    trace: bool,
    /// How the equations are derived: Newton–Euler components with the reactions (the
    /// default), or the moment of momentum about the frame's origin, (6.79) and (6.80), for
    /// one particle whose unknown reactions pass through the origin (a pendulum's rod).
    #[arg(long, value_enum, default_value_t = Route::NewtonEuler)]
    route: Route,
    /// The form of the equations: explicit `q'' = …`, the mass-matrix form `M*q'' = f` with
    /// the reactions in terms of `q''`, or auto (the default): the mass-matrix form when `M`
    /// couples 3 or more accelerations, whose explicit solution grows steeply.
    #[arg(long, value_enum, default_value_t = Form::Auto)]
    form: Form,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
enum Form {
    Auto,
    Explicit,
    MassMatrix,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
enum Route {
    NewtonEuler,
    Moment,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
enum Format {
    Text,
    Json,
    Latex,
    Sympy,
}

pub fn run(args: &DeriveArgs, out: &mut dyn Write, err: &mut dyn Write) -> anyhow::Result<u8> {
    let mut failed = false;
    let mut done: Vec<(Model, Derived)> = Vec::new();
    if args.trace && args.route == Route::Moment {
        anyhow::bail!("--trace shows the Newton–Euler steps; it is not available with --route moment");
    }
    if args.form == Form::MassMatrix && args.route == Route::Moment {
        anyhow::bail!(
            "--form mass-matrix eliminates the Newton–Euler reactions; it is not available with --route moment"
        );
    }
    let derive = |m: &Model| -> Result<Derived, ModelError> {
        match (args.route, args.form) {
            (Route::Moment, _) => derive_model_by_moment(m).map(Derived::Explicit),
            (_, Form::Explicit) => derive_model(m).map(Derived::Explicit),
            (_, Form::MassMatrix) => derive_model_mass_matrix(m).map(Derived::MassMatrix),
            (_, Form::Auto) => derive_auto(m),
        }
    };
    for path in &args.models {
        match motus_model::load(path).and_then(|m| derive(&m).map(|eom| (m, eom))) {
            Ok(pair) => done.push(pair),
            Err(e) => {
                failed = true;
                write!(err, "{}", e.report())?;
            }
        }
    }
    match args.format {
        Format::Text => {
            let blocks: Vec<String> =
                done.iter().map(|(m, eom)| text(m, eom, args.trace, args.route)).collect();
            write!(out, "{}", blocks.join("\n"))?;
        }
        Format::Latex => {
            let blocks: Vec<String> = done.iter().map(|(m, eom)| latex(m, eom)).collect();
            write!(out, "{}", blocks.join("\n"))?;
        }
        Format::Sympy => {
            let blocks = done
                .iter()
                .map(|(m, eom)| {
                    sympy_script::script(m, eom).map_err(|e| anyhow::anyhow!("{}: {e}", m.file.name()))
                })
                .collect::<anyhow::Result<Vec<String>>>()?;
            write!(out, "{}", blocks.join("\n"))?;
        }
        Format::Json => {
            let models: Vec<DerivedJson> = done.iter().map(|(m, eom)| DerivedJson::new(m, eom)).collect();
            let text = if args.models.len() == 1 {
                match models.first() {
                    Some(one) => serde_json::to_string_pretty(one)?,
                    None => String::new(),
                }
            } else {
                serde_json::to_string_pretty(&models)?
            };
            if !text.is_empty() {
                writeln!(out, "{text}")?;
            }
        }
    }
    Ok(u8::from(failed))
}

fn title(m: &Model) -> String {
    if m.source.is_empty() { m.name.clone() } else { format!("{} {}", m.name, m.source) }
}

fn names(symbols: &[Symbol]) -> String {
    symbols.iter().map(|s| s.to_string()).collect::<Vec<_>>().join(", ")
}

/// `motus derive --trace`'s text of one model derived in `derived` (`motus report` shows it).
pub(crate) fn trace_block(m: &Model, derived: &Derived) -> String {
    text(m, derived, true, Route::NewtonEuler)
}

/// The text form: the model, its coordinates, (the trace,) the equations and the reactions.
fn text(m: &Model, derived: &Derived, trace: bool, route: Route) -> String {
    let mut s = String::new();
    // model text (name, source, force names) is shown with its hidden characters escaped:
    // one line each, nothing a terminal acts on
    let _ = writeln!(s, "model: {}", visible(&m.name));
    if !m.source.is_empty() {
        let _ = writeln!(s, "source: {}", visible(&m.source));
    }
    let named = m.has_named_particles();
    for particle in &m.problem.particles {
        let fixed: Vec<String> = particle
            .placement
            .coordinates
            .iter()
            .filter_map(|(c, v)| match v {
                Coordinate::Fixed(e) => Some(format!("{c} = {e}")),
                Coordinate::Free => None,
            })
            .collect();
        if named {
            let names: Vec<Symbol> = particle.placement.coordinates.iter().map(|(c, _)| *c).collect();
            let _ = write!(
                s,
                "particle {}: mass {}; {} ({})",
                particle.name,
                particle.mass,
                particle.placement.system.name(),
                self::names(&names)
            );
        } else {
            let _ = write!(s, "coordinates: {}", particle.placement.system.name());
        }
        if !fixed.is_empty() {
            let _ = write!(s, "; fixed {}", fixed.join(", "));
        }
        let _ = writeln!(s);
    }
    let free_coordinates = derived.free_coordinates();
    let free = if free_coordinates.is_empty() { "none".to_owned() } else { names(free_coordinates) };
    let _ = writeln!(s, "free coordinates: {free}");
    if route == Route::Moment {
        let _ = writeln!(s, "route: moment of momentum about the frame's origin, (6.79) / (6.80)");
    }
    if trace {
        s.push_str(&trace_text(m, derived.components()));
    }
    let eom = match derived {
        Derived::Explicit(eom) => eom,
        Derived::MassMatrix(form) => {
            s.push_str(&mass_matrix::text(form));
            s.push_str(&outputs_text(m));
            return s;
        }
    };
    if eom.equations.is_empty() {
        let _ = writeln!(s, "equations of motion: none (every coordinate is fixed)");
    } else {
        let _ = writeln!(s, "equations of motion:");
    }
    for e in &eom.equations {
        let _ = writeln!(s, "  {} = {}", e.coordinate.derivative().derivative(), e.rhs);
    }
    if !eom.reactions.is_empty() {
        let _ = writeln!(s, "reactions:");
        for r in &eom.reactions {
            let _ = writeln!(s, "  {} = {}", r.name, r.expr);
        }
    }
    s.push_str(&outputs_text(m));
    s
}

/// The `outputs:` block (empty without `[outputs]`).
fn outputs_text(m: &Model) -> String {
    let mut s = String::new();
    let outputs = crate::derivation::outputs(m);
    if !outputs.is_empty() {
        let _ = writeln!(s, "outputs:");
        for (name, e) in &outputs {
            let _ = writeln!(s, "  {name} = {e}");
        }
    }
    s
}

/// The steps before the solve, simplified for reading: particle by particle, the forces on
/// the basis, the acceleration and the component equations.
fn trace_text(m: &Model, all_components: &[Component]) -> String {
    let config = Config::with_assumptions(m.problem.assumptions.clone());
    let show = |e: &Expr| simplify(e, &config).to_string();
    // the shorter of a simplified normal form and the same expression as written
    let shorter = |normal: &Expr, written: &Expr| {
        let (normal, written) = (simplify(normal, &config), simplify(written, &config));
        if cost(&written) < cost(&normal) { written } else { normal }.to_string()
    };
    let mut s = String::new();
    let named = m.has_named_particles();
    for p in &m.problem.particles {
        let components: Vec<_> = all_components.iter().filter(|c| c.particle == p.name).collect();
        let of = if named { format!(" of {}", p.name) } else { String::new() };
        let basis: Vec<&str> = components.iter().map(|c| c.basis).collect();
        let _ = writeln!(s, "forces{of} on {}:", basis.join(", "));
        let force_names: Vec<&String> =
            components.first().map(|c| c.forces.iter().map(|(n, _)| n).collect()).unwrap_or_default();
        if force_names.is_empty() {
            let _ = writeln!(s, "  (no forces)");
        }
        for (i, name) in force_names.iter().enumerate() {
            // the shorter of the simplified normal form and the force as written
            let parts: Vec<String> =
                components.iter().map(|c| shorter(&c.forces[i].1, &c.forces_as_written[i].1)).collect();
            let _ = writeln!(s, "  {} = ({})", visible(name), parts.join(", "));
        }
        let acc: Vec<String> = components.iter().map(|c| show(&c.acceleration)).collect();
        let _ = writeln!(s, "acceleration{of} on {}:", basis.join(", "));
        let _ = writeln!(s, "  a = ({})", acc.join(", "));
        // frames within frames: each frame's own terms (derive/frame_terms.rs)
        s.push_str(&frame_terms::frame_terms_text(m, &p.name, &of, &basis, &show));
        let varies = components.first().is_some_and(|c| c.varying_mass);
        let law = if varies { "d(m*v)/dt . e_i = F_i" } else { "m*a_i = F_i" };
        let _ = writeln!(s, "component equations{of} ({law}):");
        let width = basis.iter().map(|b| b.len()).max().unwrap_or(0);
        for c in &components {
            let _ = writeln!(
                s,
                "  {:<width$}  {} = {}",
                format!("{}:", c.basis),
                show(&c.lhs),
                shorter(c.rhs(), &c.rhs_as_written),
                width = width + 1
            );
        }
    }
    s
}

/// The LaTeX form: a `%` comment naming the model, then its equations and reactions in one
/// display of amsmath's `aligned` (aligned on `=`, one `\\` between rows), which compiles as
/// it is in a LaTeX document with `amsmath` and renders in KaTeX and MathJax:
///
/// ```text
/// % simple pendulum (cylindrical coordinates) (6.67b)
/// \[
/// \begin{aligned}
/// \ddot{\phi} &= -\frac{g}{l}\sin\phi \\
/// T &= m \left(l \dot{\phi}^{2} + g\cos\phi\right)
/// \end{aligned}
/// \]
/// ```
///
/// A model with neither equations nor reactions gets a comment saying so instead of an
/// empty display.
fn latex(m: &Model, derived: &Derived) -> String {
    let mut s = String::new();
    // the title is model text: escaped, so that it cannot end the comment or be a command
    let _ = writeln!(s, "% {}", latex_text(&title(m)));
    let rows: Vec<String> = match derived {
        Derived::Explicit(eom) => {
            let equations = eom.equations.iter().map(|e| (e.coordinate.derivative().derivative(), &e.rhs));
            let reactions = eom.reactions.iter().map(|r| (r.name, &r.expr));
            equations
                .chain(reactions)
                .map(|(lhs, rhs)| format!("{} &= {}", to_latex(&Expr::sym(lhs)), to_latex(rhs)))
                .collect()
        }
        Derived::MassMatrix(form) => mass_matrix::latex_rows(form),
    }
    .into_iter()
    .chain(
        crate::derivation::outputs(m)
            .iter()
            .map(|(name, e)| format!("{} &= {}", to_latex(&Expr::sym(*name)), to_latex(e))),
    )
    .collect();
    if rows.is_empty() {
        let _ = writeln!(s, "% no equations of motion (every coordinate is fixed) and no reactions");
        return s;
    }
    let _ = writeln!(s, "\\[\n\\begin{{aligned}}");
    let _ = writeln!(s, "{}", rows.join(" \\\\\n"));
    let _ = writeln!(s, "\\end{{aligned}}\n\\]");
    s
}
