//! `motus report MODEL -o REPORT.html`: one self-contained page (no network, no script) with
//! the model as written, the derivation (`motus derive --trace`), the equations of motion and
//! reactions as MathML, the analysis (`motus analyze`) and the plot of `motus simulate --plot`
//! inline. The page is XHTML as well as HTML (it parses as XML), so a browser's XML parser
//! checks it; its bytes depend only on the model.

mod page;

use crate::cli::atomic::{AtomicFile, check_outputs};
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

/// Another subcommand's arguments, parsed as its command line would be: the report runs
/// `derive --trace` and `simulate --plot` through their public entry points.
#[derive(Debug, Parser)]
struct Sub<T: Args> {
    #[command(flatten)]
    args: T,
}

fn sub_args<T: Args>(args: &[&std::ffi::OsStr]) -> anyhow::Result<T> {
    let argv = std::iter::once(OsString::from("motus")).chain(args.iter().map(|a| a.to_os_string()));
    Ok(Sub::<T>::try_parse_from(argv).map_err(|e| anyhow::anyhow!("{e}"))?.args)
}

/// What one run of another subcommand printed.
pub(crate) struct Captured {
    pub(crate) code: u8,
    pub(crate) out: String,
    pub(crate) err: String,
}

fn captured(run: impl FnOnce(&mut dyn Write, &mut dyn Write) -> anyhow::Result<u8>) -> Captured {
    let (mut out, mut err) = (Vec::new(), Vec::new());
    let code = match run(&mut out, &mut err) {
        Ok(code) => code,
        Err(e) => {
            let _ = writeln!(err, "error: {e:#}");
            1
        }
    };
    Captured {
        code,
        out: String::from_utf8_lossy(&out).into_owned(),
        err: String::from_utf8_lossy(&err).into_owned(),
    }
}

/// `motus derive --trace MODEL`.
fn trace(model: &Path) -> anyhow::Result<Captured> {
    let args: super::derive::DeriveArgs = sub_args(&["--trace".as_ref(), model.as_os_str()])?;
    Ok(captured(|out, err| super::derive::run(&args, out, err)))
}

/// `motus simulate MODEL --plot DIR/plot.svg --out DIR/rows.csv`, and the SVG it wrote.
fn plot(model: &Path) -> anyhow::Result<(Captured, Option<String>)> {
    let dir = tempfile::tempdir().context("cannot make a temporary directory for the plot")?;
    let (svg, csv) = (dir.path().join("plot.svg"), dir.path().join("rows.csv"));
    let args: super::simulate::SimulateArgs = sub_args(&[
        model.as_os_str(),
        "--plot".as_ref(),
        svg.as_os_str(),
        "--out".as_ref(),
        csv.as_os_str(),
    ])?;
    let run = captured(|out, err| super::simulate::run(&args, out, err));
    let text = std::fs::read_to_string(&svg).ok();
    // the temporary paths are the report's business, not the reader's
    let hide = |s: String| {
        s.replace(&*svg.to_string_lossy(), "plot.svg").replace(&*csv.to_string_lossy(), "rows.csv")
    };
    Ok((Captured { code: run.code, out: String::new(), err: hide(run.err) }, text))
}

pub fn run(args: &ReportArgs, _out: &mut dyn Write, err: &mut dyn Write) -> anyhow::Result<u8> {
    if args.out.extension().and_then(|e| e.to_str()) != Some("html") {
        writeln!(err, "error: -o {}: the report is HTML: the file must end in .html", args.out.display())?;
        return Ok(2);
    }
    check_outputs(&[("-o", &args.out)], &[("model", &args.model)])?;
    let model = match motus_model::load(&args.model) {
        Ok(m) => m,
        Err(e) => {
            write!(err, "{}", e.report())?;
            return Ok(1);
        }
    };
    let source = std::fs::read_to_string(&args.model)
        .with_context(|| format!("cannot read {}", args.model.display()))?;
    let derived = match super::derive::derive_auto(&model) {
        Ok(d) => d,
        Err(e) => {
            write!(err, "{}", e.report())?;
            return Ok(1);
        }
    };
    let trace = trace(&args.model)?;
    let (simulation, svg) = plot(&args.model)?;
    let html = page::html(&page::Parts {
        model: &model,
        source: &source,
        derived: &derived,
        trace: &trace,
        simulation: &simulation,
        svg: svg.as_deref(),
    });
    let mut file = AtomicFile::create(&args.out)?;
    file.write_all(html.as_bytes()).with_context(|| format!("cannot write {}", args.out.display()))?;
    file.commit()?;
    if simulation.code != 0 {
        writeln!(
            err,
            "note: the simulation failed; the report says why, and its plot is partial or missing"
        )?;
    }
    Ok(0)
}
