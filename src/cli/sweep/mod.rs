//! `motus sweep MODEL --grid "phi=0.1:3.0:30" [--grid …] [--random "c=0.1:1:1000" --seed S]
//! [--jobs N] [--shard I/N] [--set k=v]… [simulate's settings] --out FILE.csv|FILE.jsonl`
//!
//! A thin layer over [`crate::sweep::Plan`]: the model compiled once, every run of the shard on
//! `--jobs` threads, the rows written in index order (in chunks, so memory stays bounded) to a
//! temporary file renamed over the target when complete (`cli::atomic`). `--shard I/N` writes
//! the I-th of N contiguous ranges of runs; the CSV header is written by shard 1 only, so the
//! shards' files concatenated in order are the unsharded file, byte for byte. A run that fails
//! is a row with its diagnostic; the sweep goes on.

mod args;

pub use args::SweepArgs;

use crate::cli::atomic::{AtomicFile, check_outputs};
use crate::sweep::{Grid, Plan, Random};
use anyhow::Context;
use indicatif::{ProgressBar, ProgressStyle};
use std::io::{IsTerminal, Write};

/// Runs computed between two writes of the output.
const CHUNK: usize = 4096;

pub fn run(args: &SweepArgs, _out: &mut dyn Write, err: &mut dyn Write) -> anyhow::Result<u8> {
    let jsonl = match args.out.extension().and_then(|e| e.to_str()) {
        Some("csv") => false,
        Some("jsonl") => true,
        _ => {
            writeln!(
                err,
                "error: --out {}: the file must end in .csv or .jsonl (the two formats of a sweep)",
                args.out.display()
            )?;
            return Ok(2);
        }
    };
    check_outputs(&[("--out", &args.out)], &[("model", &args.model)])?;
    let shard = args.shard.as_deref().map(args::shard).transpose();
    let (grids, randoms) = match (
        args.grid.iter().map(|g| Grid::parse(g)).collect::<Result<Vec<_>, _>>(),
        args.random.iter().map(|r| Random::parse(r)).collect::<Result<Vec<_>, _>>(),
        shard,
    ) {
        (Ok(g), Ok(r), Ok(_)) if g.is_empty() && r.is_empty() => {
            writeln!(
                err,
                "error: nothing to sweep: give at least one --grid \"NAME=FROM:TO:COUNT\" or --random"
            )?;
            return Ok(2);
        }
        (Ok(g), Ok(r), Ok(_)) => (g, r),
        (Err(e), _, _) | (_, Err(e), _) => {
            writeln!(err, "error: {e}")?;
            return Ok(1);
        }
        (_, _, Err(e)) => {
            writeln!(err, "error: {e}")?;
            return Ok(1);
        }
    };
    let model = match crate::Model::load(&args.model) {
        Ok(m) => m,
        Err(e) => {
            write!(err, "{}", e.message())?;
            return Ok(1);
        }
    };
    let settings = args::settings_of(args)?;
    let planned =
        model.compile_form(args.form).and_then(|c| Plan::new(&c, settings, grids, randoms, args.seed));
    let plan = match planned {
        Ok(plan) => plan,
        Err(e) => {
            writeln!(err, "error: {}", e.message().trim_end())?;
            return Ok(1);
        }
    };
    let (index, count) = args.shard.as_deref().map(args::shard).transpose()?.unwrap_or((1, 1));
    let range = plan.shard(index, count).map_err(|e| anyhow::anyhow!("{}", e.message()))?;
    let jobs = args.jobs.unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    let bar = if std::io::stderr().is_terminal() {
        let bar = ProgressBar::new(range.len() as u64);
        if let Ok(style) = ProgressStyle::with_template("{bar:40} {pos}/{len} runs, {elapsed} ({eta} left)") {
            bar.set_style(style);
        }
        bar
    } else {
        ProgressBar::hidden()
    };
    let mut file = AtomicFile::create(&args.out)?;
    if !jsonl && index == 1 {
        file.write_all(plan.csv_header().as_bytes())?;
    }
    let mut failed = 0usize;
    let mut start = range.start;
    while start < range.end {
        let end = range.end.min(start + CHUNK);
        let rows =
            plan.run_range_with(start..end, jobs, &|| bar.inc(1)).map_err(|e| anyhow::anyhow!("{e}"))?;
        for row in &rows {
            failed += usize::from(row.outcome.is_err());
            let line = if jsonl { plan.jsonl_row(row) } else { plan.csv_row(row) };
            file.write_all(line.as_bytes())
                .with_context(|| format!("cannot write {}", args.out.display()))?;
        }
        start = end;
    }
    bar.finish_and_clear();
    file.commit()?;
    if failed > 0 {
        writeln!(
            err,
            "note: {failed} of {} runs failed; their rows give the reason (column `error`)",
            range.len()
        )?;
    }
    Ok(0)
}
