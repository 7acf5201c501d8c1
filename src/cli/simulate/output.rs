//! The trajectory written as it is computed: CSV or JSON row by row into any writer (no
//! allocation per row), a marker when the run failed, and the in-memory texts of a
//! [`Trajectory`] (the same bytes).

use super::Trajectory;
use crate::cli::atomic::AtomicFile;
use anyhow::bail;
use motus_model::Model;
use motus_ode::Stats;
use serde::Serialize;
use std::io::{self, Write};
use std::path::Path;

pub use crate::simulation::RowSink;

/// How a run ended, for the trailer of its output.
pub(crate) struct Ending<'a> {
    pub(crate) stop: Option<(f64, &'a str)>,
    /// The recorded crossings (`"crossings"`, left out when there are none).
    pub(crate) crossings: &'a [crate::Crossing],
    pub(crate) stats: &'a Stats,
    /// Why the run failed, when it did: the rows written are those computed before.
    pub(crate) partial: Option<&'a str>,
    /// With `[constraints]`: the largest `|phi|` at the rows (`"constraint_drift"`).
    pub(crate) drift: Option<f64>,
}

/// The reason of a partial output on one line.
fn one_line(reason: &str) -> String {
    reason.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// The CSV format: a header, one line per row (`{:?}` of each number: the shortest text that
/// reads back to the same f64), and for a failed run a last line `# partial: REASON`.
pub(crate) struct CsvWriter<W> {
    out: W,
}

impl<W: Write> CsvWriter<W> {
    pub(crate) fn new(mut out: W, columns: &[String]) -> io::Result<Self> {
        writeln!(out, "{}", columns.join(","))?;
        Ok(Self { out })
    }

    pub(crate) fn finish(mut self, ending: &Ending) -> io::Result<W> {
        if let Some(reason) = ending.partial {
            writeln!(self.out, "# partial: {}", one_line(reason))?;
        }
        Ok(self.out)
    }
}

impl<W: Write> RowSink for CsvWriter<W> {
    fn row(&mut self, row: &[f64]) -> anyhow::Result<()> {
        for (i, v) in row.iter().enumerate() {
            if i > 0 {
                self.out.write_all(b",")?;
            }
            write!(self.out, "{v:?}")?;
        }
        self.out.write_all(b"\n")?;
        Ok(())
    }
}

/// The JSON format, byte for byte `serde_json::to_string_pretty` of the trajectory (see
/// [`json`]), written a row at a time; a failed run has two more fields at the end,
/// `"partial": true` and `"reason"`.
pub(crate) struct JsonWriter<W> {
    out: W,
    rows: usize,
    /// The column names, for the crossings' values.
    columns: Vec<String>,
}

impl<W: Write> JsonWriter<W> {
    /// The header (everything before the rows) is serde's text of [`JsonHeader`] with its
    /// closing brace left off, so the streamed file and [`json`] cannot drift apart.
    pub(crate) fn new(mut out: W, header: &JsonHeader) -> io::Result<Self> {
        let text = serde_json::to_string_pretty(header)?;
        let open = text.strip_suffix("\n}").unwrap_or(&text);
        out.write_all(open.as_bytes())?;
        out.write_all(b",\n  \"rows\": [")?;
        Ok(Self { out, rows: 0, columns: header.columns.to_vec() })
    }

    pub(crate) fn finish(mut self, ending: &Ending) -> io::Result<W> {
        let out = &mut self.out;
        out.write_all(if self.rows == 0 { b"]" } else { b"\n  ]" })?;
        out.write_all(b",\n  \"stop\": ")?;
        match ending.stop {
            None => out.write_all(b"null")?,
            Some((t, condition)) => {
                out.write_all(b"{\n    \"t\": ")?;
                serde_json::to_writer(&mut *out, &t)?;
                out.write_all(b",\n    \"condition\": ")?;
                serde_json::to_writer(&mut *out, condition)?;
                out.write_all(b"\n  }")?;
            }
        }
        if !ending.crossings.is_empty() {
            // serde's text of the one field, so the streamed file and [`json`] cannot differ
            let field = JsonCrossings { crossings: json_crossings(&self.columns, ending.crossings) };
            let text = serde_json::to_string_pretty(&field)?;
            let inner = text.strip_prefix("{\n").and_then(|t| t.strip_suffix("\n}")).unwrap_or(&text);
            out.write_all(b",\n")?;
            out.write_all(inner.as_bytes())?;
        }
        let st = ending.stats;
        write!(out, ",\n  \"stats\": {{\n    \"steps\": {},\n    \"rejected\": ", st.accepted)?;
        match st.rejected {
            Some(r) => write!(out, "{r}")?,
            None => out.write_all(b"null")?,
        }
        write!(
            out,
            ",\n    \"rhs_evaluations\": {},\n    \"jacobian_evaluations\": {}\n  }}",
            st.rhs_evaluations, st.jacobian_evaluations
        )?;
        if let Some(drift) = ending.drift {
            out.write_all(b",\n  \"constraint_drift\": ")?;
            serde_json::to_writer(&mut *out, &drift)?;
        }
        if let Some(reason) = ending.partial {
            out.write_all(b",\n  \"partial\": true,\n  \"reason\": ")?;
            serde_json::to_writer(&mut *out, &one_line(reason))?;
        }
        out.write_all(b"\n}\n")?;
        Ok(self.out)
    }
}

impl<W: Write> RowSink for JsonWriter<W> {
    fn row(&mut self, row: &[f64]) -> anyhow::Result<()> {
        let out = &mut self.out;
        out.write_all(if self.rows == 0 { b"\n    [" } else { b",\n    [" })?;
        for (i, v) in row.iter().enumerate() {
            out.write_all(if i == 0 { b"\n      " } else { b",\n      " })?;
            serde_json::to_writer(&mut *out, v)?;
        }
        out.write_all(if row.is_empty() { b"]" } else { b"\n    ]" })?;
        self.rows += 1;
        Ok(())
    }
}

/// Where `motus simulate` writes the trajectory.
pub(crate) enum Target {
    /// `--out FILE`: renamed into place when complete.
    File(AtomicFile),
    /// Standard output, spooled until the run succeeds.
    Stdout(tempfile::SpooledTempFile),
}

impl Write for Target {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        match self {
            Target::File(f) => f.write(buf),
            Target::Stdout(s) => s.write(buf),
        }
    }

    fn write_all(&mut self, buf: &[u8]) -> std::io::Result<()> {
        match self {
            Target::File(f) => f.write_all(buf),
            Target::Stdout(s) => s.write_all(buf),
        }
    }

    fn flush(&mut self) -> std::io::Result<()> {
        match self {
            Target::File(f) => f.flush(),
            Target::Stdout(s) => s.flush(),
        }
    }
}

/// The trajectory's format.
pub(crate) enum Writer {
    Csv(CsvWriter<Target>),
    Json(JsonWriter<Target>),
}

impl RowSink for Writer {
    fn row(&mut self, row: &[f64]) -> anyhow::Result<()> {
        match self {
            Writer::Csv(w) => w.row(row),
            Writer::Json(w) => w.row(row),
        }
    }
}

impl Writer {
    pub(crate) fn finish(self, ending: &Ending) -> std::io::Result<Target> {
        match self {
            Writer::Csv(w) => w.finish(ending),
            Writer::Json(w) => w.finish(ending),
        }
    }
}

/// `--out`'s format from its extension, checked before anything runs.
pub(crate) fn out_format(path: &Path) -> anyhow::Result<bool> {
    match path.extension().and_then(|e| e.to_str()) {
        Some("json") => Ok(true),
        Some("csv") => Ok(false),
        _ => bail!("--out {}: the file must end in .csv or .json", path.display()),
    }
}

/// The CSV text of a trajectory (as `motus simulate` writes it).
pub fn csv(tr: &Trajectory) -> String {
    let mut out = Vec::new();
    let written = (|| -> anyhow::Result<()> {
        let mut w = CsvWriter::new(&mut out, &tr.columns)?;
        for row in &tr.rows {
            w.row(row)?;
        }
        Ok(())
    })();
    debug_assert!(written.is_ok(), "writing to memory");
    String::from_utf8(out).unwrap_or_default()
}

/// Values by name, in the order given, as a JSON object.
pub(crate) struct Named(pub(crate) Vec<(String, f64)>);

impl Serialize for Named {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let mut map = serializer.serialize_map(Some(self.0.len()))?;
        for (name, value) in &self.0 {
            map.serialize_entry(name, value)?;
        }
        map.end()
    }
}

/// What a JSON trajectory records before its rows: the model, the settings the run used, the
/// parameter values (after `--set`) and the initial state, and the columns.
#[derive(Serialize)]
pub(crate) struct JsonHeader<'a> {
    pub(crate) model: &'a str,
    pub(crate) method: &'static str,
    pub(crate) rtol: f64,
    pub(crate) atol: f64,
    pub(crate) t0: f64,
    pub(crate) t_end: f64,
    /// `null`: the solver's steps.
    pub(crate) dt: Option<f64>,
    pub(crate) max_steps: usize,
    pub(crate) max_step: Option<f64>,
    pub(crate) stop_when: Vec<&'a str>,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub(crate) record_when: Vec<&'a str>,
    pub(crate) parameters: Named,
    pub(crate) initial: Named,
    pub(crate) columns: &'a [String],
}

impl<'a> JsonHeader<'a> {
    /// The header of a run of `model` with `settings` from `initial` (the states by name).
    pub(crate) fn new(
        model: &'a Model,
        settings: &super::Settings,
        initial: Vec<(String, f64)>,
        columns: &'a [String],
    ) -> Self {
        Self {
            model: &model.name,
            method: settings.method.name(),
            rtol: settings.rtol,
            atol: settings.atol,
            t0: settings.t0,
            t_end: settings.t_end,
            dt: settings.dt,
            max_steps: settings.max_steps,
            max_step: settings.max_step,
            stop_when: model.stop_when.iter().map(|c| c.text.as_str()).collect(),
            record_when: model.record_when.iter().map(|c| c.text.as_str()).collect(),
            parameters: Named(model.parameters.iter().map(|p| (p.symbol.to_string(), p.value)).collect()),
            initial: Named(initial),
            columns,
        }
    }
}

#[derive(Serialize)]
struct JsonTrajectory<'a> {
    #[serde(flatten)]
    header: JsonHeader<'a>,
    rows: &'a [Vec<f64>],
    stop: Option<JsonStop>,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    crossings: Vec<JsonCrossing>,
    stats: JsonStats,
    #[serde(skip_serializing_if = "Option::is_none")]
    constraint_drift: Option<f64>,
}

#[derive(Serialize)]
struct JsonStop {
    t: f64,
    condition: String,
}

/// A recorded crossing in the JSON output: the condition, its index among the recorded
/// conditions, the located time, and the row there by column name.
#[derive(Serialize)]
struct JsonCrossing {
    condition: String,
    index: usize,
    t: f64,
    values: Named,
}

#[derive(Serialize)]
struct JsonCrossings {
    crossings: Vec<JsonCrossing>,
}

fn json_crossings(columns: &[String], crossings: &[crate::Crossing]) -> Vec<JsonCrossing> {
    crossings
        .iter()
        .map(|c| JsonCrossing {
            condition: c.condition.clone(),
            index: c.index,
            t: c.t,
            values: Named(columns.iter().cloned().zip(c.values.iter().copied()).collect()),
        })
        .collect()
}

#[derive(Serialize)]
struct JsonStats {
    steps: usize,
    rejected: Option<usize>,
    rhs_evaluations: usize,
    jacobian_evaluations: usize,
}

/// The JSON text of a trajectory (as `motus simulate --out FILE.json` writes it), by serde: the
/// streamed [`JsonWriter`] is tested against it.
pub fn json(model: &Model, tr: &Trajectory) -> anyhow::Result<String> {
    let st = &tr.solution.stats;
    // the initial state is the first row's
    let dim = tr.solution.dim;
    let initial = match tr.rows.first() {
        Some(row) => tr.columns[1..=dim].iter().cloned().zip(row[1..=dim].iter().copied()).collect(),
        None => Vec::new(),
    };
    let j = JsonTrajectory {
        header: JsonHeader::new(model, &tr.settings, initial, &tr.columns),
        rows: &tr.rows,
        stop: tr.stop.as_ref().map(|(t, c)| JsonStop { t: *t, condition: c.clone() }),
        crossings: json_crossings(&tr.columns, &tr.crossings),
        stats: JsonStats {
            steps: st.accepted,
            rejected: st.rejected,
            rhs_evaluations: st.rhs_evaluations,
            jacobian_evaluations: st.jacobian_evaluations,
        },
        constraint_drift: tr.drift,
    };
    Ok(serde_json::to_string_pretty(&j)? + "\n")
}
