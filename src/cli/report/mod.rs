//! `motus report MODEL -o REPORT.html`: one self-contained page (no network, no script) with
//! the model as written, the derivation (`motus derive --trace`), the equations of motion,
//! reactions and `[outputs]` as MathML, the analysis (`motus analyze`) and the plot of
//! `motus simulate --plot` inline. The page is XHTML as well as HTML (it parses as XML), so a
//! browser's XML parser checks it; its bytes depend only on the model.
//!
//! The equations are derived once per form ([`Forms`]) and shared: the trace is derive's text
//! of them, the analysis takes its form from the same forms, the simulation runs on them.

mod page;

use crate::cli::atomic::{AtomicFile, check_outputs};
use crate::derivation::{Derived, Forms};
use anyhow::Context;
use clap::{Args, Parser};
use std::ffi::OsString;
use std::io::Write;
use std::path::{Path, PathBuf};

#[derive(Debug, Args)]
pub struct ReportArgs {
    /// The model file (TOML, see docs/model-format.md).
    #[arg(value_name = "MODEL")]
    model: PathBuf,
    /// The HTML file to write (whole or not at all).
    #[arg(short = 'o', long = "out", value_name = "REPORT.html")]
    out: PathBuf,
}

/// `simulate`'s arguments, parsed as its command line would be (the plot and the rows to
/// temporary files; everything else `[simulate]`'s or the defaults).
#[derive(Debug, Parser)]
struct Sub<T: Args> {
    #[command(flatten)]
    args: T,
}

fn sub_args<T: Args>(args: &[&std::ffi::OsStr]) -> anyhow::Result<T> {
    let argv = std::iter::once(OsString::from("motus")).chain(args.iter().map(|a| a.to_os_string()));
    Ok(Sub::<T>::try_parse_from(argv).map_err(|e| anyhow::anyhow!("{e}"))?.args)
}

/// What the simulation printed on standard error, and its exit code.
pub(crate) struct Captured {
    pub(crate) code: u8,
    pub(crate) err: String,
}

/// `motus simulate MODEL --plot DIR/plot.svg --out DIR/rows.csv` on the equations derived
/// already, and the SVG it wrote.
fn plot(model: &Path, derived: &Derived) -> anyhow::Result<(Captured, Option<String>)> {
    let dir = tempfile::tempdir().context("cannot make a temporary directory for the plot")?;
    let (svg, csv) = (dir.path().join("plot.svg"), dir.path().join("rows.csv"));
    let args: super::simulate::SimulateArgs = sub_args(&[
        model.as_os_str(),
        "--plot".as_ref(),
        svg.as_os_str(),
        "--out".as_ref(),
        csv.as_os_str(),
    ])?;
    let mut err = Vec::new();
    let code = match super::simulate::run_derived(&args, Some(derived), &mut std::io::sink(), &mut err) {
        Ok(code) => code,
        Err(e) => {
            let _ = writeln!(err, "error: {e:#}");
            1
        }
    };
    let text = std::fs::read_to_string(&svg).ok();
    // the temporary paths are the report's business, not the reader's
    let err = String::from_utf8_lossy(&err)
        .replace(&*svg.to_string_lossy(), "plot.svg")
        .replace(&*csv.to_string_lossy(), "rows.csv");
    Ok((Captured { code, err }, text))
}

/// One model's report: the page, and how many derivations it took (each form of the
/// equations at most once, shared by the equations, the trace, the analysis and the plot).
pub struct Report {
    pub html: String,
    pub derivations: usize,
    /// Whether the simulation failed (the page says why).
    pub simulation_failed: bool,
}

/// The report of the model file at `path`; `Ok(Err(diagnostic))` when the model does not read
/// or derive (the diagnostic `motus report` prints).
pub fn report(path: &Path) -> anyhow::Result<Result<Report, String>> {
    let model = match motus_model::load(path) {
        Ok(m) => m,
        Err(e) => return Ok(Err(e.report())),
    };
    let source = std::fs::read_to_string(path).with_context(|| format!("cannot read {}", path.display()))?;
    let mut forms = Forms::new(&model);
    let derived = match forms.auto() {
        Ok(d) => d,
        Err(e) => return Ok(Err(e.report())),
    };
    let trace = super::derive::trace_block(&model, &derived);
    let analysis = crate::analysis::choose_form_in(&mut forms);
    // the form a simulation integrates: auto's, except the explicit solve with [constraints]
    let simulated = match (&derived, model.problem.constraints.is_empty()) {
        (Derived::MassMatrix(form), true) => Derived::MassMatrix(form.clone()),
        (Derived::Explicit(eom), _) => Derived::Explicit(eom.clone()),
        (Derived::MassMatrix(_), false) => match forms.explicit() {
            Ok(eom) => Derived::Explicit(eom.clone()),
            Err(e) => return Ok(Err(e.report())),
        },
    };
    let (simulation, svg) = plot(path, &simulated)?;
    let html = page::html(&page::Parts {
        model: &model,
        source: &source,
        derived: &derived,
        analysis,
        trace: &trace,
        simulation: &simulation,
        svg: svg.as_deref(),
    });
    Ok(Ok(Report { html, derivations: forms.derivations(), simulation_failed: simulation.code != 0 }))
}

pub fn run(args: &ReportArgs, _out: &mut dyn Write, err: &mut dyn Write) -> anyhow::Result<u8> {
    if args.out.extension().and_then(|e| e.to_str()) != Some("html") {
        writeln!(err, "error: -o {}: the report is HTML: the file must end in .html", args.out.display())?;
        return Ok(2);
    }
    check_outputs(&[("-o", &args.out)], &[("model", &args.model)])?;
    let report = match report(&args.model)? {
        Ok(r) => r,
        Err(diagnostic) => {
            write!(err, "{diagnostic}")?;
            return Ok(1);
        }
    };
    let mut file = AtomicFile::create(&args.out)?;
    file.write_all(report.html.as_bytes()).with_context(|| format!("cannot write {}", args.out.display()))?;
    file.commit()?;
    if report.simulation_failed {
        writeln!(
            err,
            "note: the simulation failed; the report says why, and its plot is partial or missing"
        )?;
    }
    Ok(0)
}
