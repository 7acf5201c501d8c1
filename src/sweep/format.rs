//! A sweep's rows as CSV (a header line, then one line per run) or JSON Lines (one object per
//! run, no header), numbers in Rust's shortest round-trip form (as `motus simulate` writes).

use super::{Plan, Row};
use std::fmt::Write;

/// A CSV field, quoted when it holds a comma, a quote or a line break.
fn csv_field(text: &str) -> String {
    if text.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", text.replace('"', "\"\""))
    } else {
        text.to_owned()
    }
}

/// A number of JSON: `null` when not finite.
fn json_number(v: f64) -> String {
    if v.is_finite() { format!("{v:?}") } else { "null".to_owned() }
}

fn json_string(text: &str) -> String {
    serde_json::to_string(text).unwrap_or_else(|_| "\"\"".to_owned())
}

impl Plan {
    /// The CSV header: `run`, the swept names, `stop`, `t`, `final_STATE` per state, `NAME_min` and
    /// `NAME_max` per output, `crossings_K`, `first_crossing_K`, `last_crossing_K` per recorded
    /// condition (K from 1, in the order given), `steps`, `error`.
    pub fn csv_header(&self) -> String {
        let mut columns: Vec<String> = vec!["run".into()];
        columns.extend(self.names().iter().map(|n| n.to_string()));
        columns.extend(["stop".into(), "t".into()]);
        // `final_phi`: `phi` may be swept too (its initial value)
        columns.extend(self.states.iter().map(|s| format!("final_{s}")));
        for o in &self.outputs {
            columns.extend([format!("{o}_min"), format!("{o}_max")]);
        }
        // numbered, not named by the condition (a column name cannot hold `'` and `<` well)
        for k in 1..=self.recorded.len() {
            columns.extend([
                format!("crossings_{k}"),
                format!("first_crossing_{k}"),
                format!("last_crossing_{k}"),
            ]);
        }
        columns.extend(["steps".into(), "error".into()]);
        let fields: Vec<String> = columns.iter().map(|c| csv_field(c)).collect();
        fields.join(",") + "\n"
    }

    /// One CSV line (with its newline): the stop condition as written, `t_end` when the run
    /// reached it, `failed` with the diagnostic in `error` (the other cells empty).
    pub fn csv_row(&self, row: &Row) -> String {
        let mut line = row.index.to_string();
        for v in &row.values {
            let _ = write!(line, ",{v:?}");
        }
        match &row.outcome {
            Ok(o) => {
                let stop = o.stop.as_ref().map_or("t_end", |s| s.condition.as_str());
                let _ = write!(line, ",{},{:?}", csv_field(stop), o.t);
                for v in &o.state {
                    let _ = write!(line, ",{v:?}");
                }
                for (lo, hi) in o.min.iter().zip(&o.max) {
                    let _ = write!(line, ",{lo:?},{hi:?}");
                }
                // a condition that never became true: count 0, the times empty
                for c in &o.crossings {
                    let time = |t: Option<f64>| t.map(|t| format!("{t:?}")).unwrap_or_default();
                    let _ = write!(line, ",{},{},{}", c.count, time(c.first), time(c.last));
                }
                let _ = write!(line, ",{},", o.steps);
            }
            Err(reason) => {
                line.push_str(",failed,");
                line.push_str(
                    &",".repeat(self.states.len() + 2 * self.outputs.len() + 3 * self.recorded.len() + 1),
                );
                let _ = write!(line, ",{}", csv_field(reason));
            }
        }
        line.push('\n');
        line
    }

    /// One JSON Lines object (with its newline): `run`, `values`, `stop` (the condition, or
    /// null at `t_end`), `t`, `state`, `min`, `max`, `crossings` (per recorded condition, in
    /// order: `{"condition", "count", "first", "last"}`, the times null when it never became
    /// true), `steps`, `error` (null, or the diagnostic of a failed run, whose other fields are
    /// then null).
    pub fn jsonl_row(&self, row: &Row) -> String {
        let object = |names: &[String], values: &[f64]| {
            let fields: Vec<String> = names
                .iter()
                .zip(values)
                .map(|(n, v)| format!("{}:{}", json_string(n), json_number(*v)))
                .collect();
            format!("{{{}}}", fields.join(","))
        };
        let names: Vec<String> = self.names().iter().map(|n| n.to_string()).collect();
        let mut line = format!("{{\"run\":{},\"values\":{}", row.index, object(&names, &row.values));
        match &row.outcome {
            Ok(o) => {
                let stop = o.stop.as_ref().map_or("null".to_owned(), |s| json_string(&s.condition));
                let time = |t: Option<f64>| t.map_or("null".to_owned(), json_number);
                let crossings: Vec<String> = self
                    .recorded
                    .iter()
                    .zip(&o.crossings)
                    .map(|(text, c)| {
                        format!(
                            "{{\"condition\":{},\"count\":{},\"first\":{},\"last\":{}}}",
                            json_string(text),
                            c.count,
                            time(c.first),
                            time(c.last)
                        )
                    })
                    .collect();
                let _ = write!(
                    line,
                    ",\"stop\":{stop},\"t\":{},\"state\":{},\"min\":{},\"max\":{},\"crossings\":[{}],\"steps\":{},\"error\":null}}",
                    json_number(o.t),
                    object(&self.states, &o.state),
                    object(&self.outputs, &o.min),
                    object(&self.outputs, &o.max),
                    crossings.join(","),
                    o.steps
                );
            }
            Err(reason) => {
                let _ = write!(
                    line,
                    ",\"stop\":null,\"t\":null,\"state\":null,\"min\":null,\"max\":null,\"crossings\":null,\"steps\":null,\"error\":{}}}",
                    json_string(reason)
                );
            }
        }
        line.push('\n');
        line
    }
}
