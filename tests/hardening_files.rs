//! No file is lost, and `motus simulate`'s papercuts (issue 11): outputs checked before the run
//! and written atomically, failed runs write their rows marked partial, rows streamed in bounded
//! memory, the grid capped, stop conditions with `<=`/`>=` as documented, clear messages for
//! negative times, overflows and tiny intervals, and an SVG that is well-formed XML whatever the
//! model's name.

mod common;
use common::motus;

use std::path::Path;
use std::process::{Command, Stdio};
use std::time::Duration;

use common::temp_dir::TempDir;

const DRIFT: &str = "tests/data/files/drift.toml";
const OSCILLATOR: &str = "examples/damped-oscillator.toml";

fn read(path: &str) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{path}: {e}"))
}

/// The damped oscillator with `extra` appended (a `[simulate]` table, say).
fn oscillator_with(dir: &TempDir, name: &str, extra: &str) -> String {
    dir.write(name, &format!("{}\n{extra}", read(OSCILLATOR)))
}

// ----------------------------------------------------------------------------------------
// paths checked before the run

#[test]
fn an_output_that_is_the_model_is_refused_and_the_model_kept() {
    let dir = TempDir::new("files", "model-as-output");
    let model = dir.write("m.toml", &read(OSCILLATOR));
    // --plot m.toml: the extension is checked first
    let (code, out, err) = motus(&["simulate", &model, "--plot", &model]);
    assert_eq!((code, out.as_str()), (2, ""));
    assert_eq!(
        err,
        format!("error: --plot {model}: the file must end in .svg (SVG is the only plot format)\n")
    );
    // a model named m.csv simulated --out m.csv, however the path is spelled
    let csv_model = dir.write("m.csv", &read(OSCILLATOR));
    let sub = dir.path("sub");
    std::fs::create_dir(&sub).unwrap();
    let spellings = [csv_model.clone(), format!("{sub}/../m.csv"), format!("{}/./m.csv", dir.0.display())];
    for out_path in &spellings {
        let (code, out, err) = motus(&["simulate", &csv_model, "--out", out_path]);
        assert_eq!((code, out.as_str()), (1, ""), "{out_path}");
        assert_eq!(
            err,
            format!(
                "error: --out {out_path}: this is the model {csv_model}; writing there would destroy it: give another file name\n"
            )
        );
    }
    // a symbolic link to the model
    #[cfg(unix)]
    {
        let link = dir.path("link.csv");
        std::os::unix::fs::symlink(&csv_model, &link).unwrap();
        let (code, _, err) = motus(&["simulate", &csv_model, "--out", &link]);
        assert_eq!(code, 1);
        assert!(err.contains("this is the model"), "{err}");
    }
    assert_eq!(read(&csv_model), read(OSCILLATOR), "the model is untouched");
    assert_eq!(read(&model), read(OSCILLATOR));
}

#[test]
fn two_outputs_that_are_one_file_are_refused() {
    let dir = TempDir::new("files", "same-outputs");
    let out = dir.path("r.csv");
    // --out r.csv --plot r.csv: the plot must be an .svg
    let (code, _, err) = motus(&["simulate", OSCILLATOR, "--out", &out, "--plot", &out]);
    assert_eq!(code, 2);
    assert_eq!(
        err,
        format!("error: --plot {out}: the file must end in .svg (SVG is the only plot format)\n")
    );
    // the same file under two names (a link with the plot's extension)
    #[cfg(unix)]
    {
        std::fs::write(&out, "old\n").unwrap();
        let svg = dir.path("r.svg");
        std::os::unix::fs::symlink(&out, &svg).unwrap();
        let (code, _, err) = motus(&["simulate", OSCILLATOR, "--out", &out, "--plot", &svg]);
        assert_eq!(code, 1);
        assert_eq!(
            err,
            format!(
                "error: --plot {svg} and --out {out} are the same file: one would overwrite the other; give two file names\n"
            )
        );
        assert_eq!(read(&out), "old\n");
    }
}

/// The extension is checked before the run: a run that would fail (an overflow at once) is
/// never started, and nothing is written.
#[test]
fn output_extensions_are_checked_before_the_run() {
    let dir = TempDir::new("files", "extensions");
    for bad in ["r.txt", "r", "r.CSV.bak"] {
        let path = dir.path(bad);
        let (code, out, err) = motus(&["simulate", OSCILLATOR, "--set", "x=1e300", "--out", &path]);
        assert_eq!((code, out.as_str()), (1, ""));
        assert_eq!(err, format!("error: --out {path}: the file must end in .csv or .json\n"));
    }
    let (code, _, err) = motus(&["simulate", OSCILLATOR, "--set", "x=1e300", "--plot", &dir.path("p.png")]);
    assert_eq!(code, 2);
    assert!(err.ends_with("p.png: the file must end in .svg (SVG is the only plot format)\n"), "{err}");
    // a directory that does not exist: also before the run
    let missing = dir.path("no/such/dir/r.csv");
    let (code, _, err) = motus(&["simulate", OSCILLATOR, "--set", "x=1e300", "--out", &missing]);
    assert_eq!(code, 1);
    assert!(err.starts_with(&format!("error: cannot write {missing}: cannot create a file in ")), "{err}");
    assert!(!err.contains("overflow"), "{err}");
    assert!(dir.names().is_empty(), "{:?}", dir.names());
}

// ----------------------------------------------------------------------------------------
// failed runs write what they computed, marked partial

#[test]
fn a_run_that_hits_max_steps_writes_its_rows_marked_partial() {
    let dir = TempDir::new("files", "max-steps");
    let model = oscillator_with(&dir, "m.toml", "[simulate]\nt_end = 100.0\nmax_steps = 60\n");
    let csv = dir.path("r.csv");
    std::fs::write(&csv, "an older run\n").unwrap();
    let (code, out, err) = motus(&["simulate", &model, "--out", &csv]);
    assert_eq!((code, out.as_str()), (1, ""));
    let mut lines = err.lines();
    let first = lines.next().unwrap();
    assert!(first.starts_with(&format!(
        "error: {model}: too many steps: 60 steps attempted before t_end, stopped at t = "
    )));
    assert_eq!(
        lines.next(),
        Some(format!("note: what was computed before the failure is in {csv}, marked partial").as_str())
    );
    let text = read(&csv);
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines[0], "t,x,x',N");
    let marker = lines.last().unwrap();
    assert_eq!(*marker, format!("# partial: {}", &first["error: ".len()..]));
    // the rows: the grid of 0.5 from 0 up to where the 60 steps reached, every row complete
    let rows: Vec<Vec<f64>> = lines[1..lines.len() - 1]
        .iter()
        .map(|l| l.split(',').map(|c| c.parse().unwrap()).collect())
        .collect();
    let stopped: f64 = first.rsplit("t = ").next().unwrap().split(';').next().unwrap().parse().unwrap();
    assert!(rows.len() > 10, "{} rows", rows.len());
    for (k, row) in rows.iter().enumerate() {
        assert_eq!(row.len(), 4);
        assert_eq!(row[0], k as f64 * 0.5);
    }
    assert!(rows.last().unwrap()[0] <= stopped && stopped < rows.last().unwrap()[0] + 0.5);
    assert_eq!(rows[0], vec![0.0, 0.1, 0.0, 9.81]);

    // JSON: the same rows, "partial": true with the reason, the counts until the failure
    let json = dir.path("r.json");
    let (code, _, _) = motus(&["simulate", &model, "--out", &json]);
    assert_eq!(code, 1);
    let v: serde_json::Value = serde_json::from_str(&read(&json)).expect("well-formed JSON");
    assert_eq!(v["partial"], true);
    assert_eq!(v["reason"].as_str(), Some(&first["error: ".len()..]));
    assert_eq!(v["rows"].as_array().unwrap().len(), rows.len());
    assert_eq!(v["stats"]["steps"].as_u64().unwrap() + v["stats"]["rejected"].as_u64().unwrap(), 60);
    assert_eq!(v["stop"], serde_json::Value::Null);

    // on standard output a failed run prints nothing (use --out to keep the rows)
    let (code, out, _) = motus(&["simulate", &model]);
    assert_eq!((code, out.as_str()), (1, ""));
    assert_eq!(dir.names(), ["m.toml", "r.csv", "r.json"], "no temporary file left");
}

#[test]
fn a_successful_run_has_no_partial_marker() {
    let dir = TempDir::new("files", "complete");
    let csv = dir.path("r.csv");
    let json = dir.path("r.json");
    assert_eq!(motus(&["simulate", OSCILLATOR, "--out", &csv]).0, 0);
    assert_eq!(motus(&["simulate", OSCILLATOR, "--out", &json]).0, 0);
    assert!(!read(&csv).contains('#'));
    let v: serde_json::Value = serde_json::from_str(&read(&json)).unwrap();
    assert!(v.get("partial").is_none() && v.get("reason").is_none());
    assert_eq!(v["rows"].as_array().unwrap().len(), 201);
    assert_eq!(dir.names(), ["r.csv", "r.json"]);
}

// ----------------------------------------------------------------------------------------
// interrupted writes, bounded memory: the real binary as a child process

fn binary() -> Command {
    Command::new(env!("CARGO_BIN_EXE_motus"))
}

/// The binary killed (SIGKILL: no chance to clean up, harsher than SIGINT) in the middle of
/// writing 10^7 rows: the previous file is intact, and the only trace is the temporary file,
/// named `.r.csv.motus-XXXXXX.tmp`.
#[test]
fn a_killed_run_leaves_the_previous_file_intact() {
    let dir = TempDir::new("files", "killed");
    let csv = dir.path("r.csv");
    std::fs::write(&csv, "t,x,x'\n0.0,0.0,1.0\n").unwrap();
    let mut child = binary()
        .args(["simulate", DRIFT, "--dt", "1e-6", "--out", &csv])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("run motus");
    // wait until the temporary file holds a few megabytes
    let temp = |d: &TempDir| d.names().into_iter().find(|n| n.starts_with(".r.csv.motus-"));
    let mut seen = 0;
    for _ in 0..6000 {
        if let Some(name) = temp(&dir) {
            seen = std::fs::metadata(dir.0.join(&name)).map(|m| m.len()).unwrap_or(0);
            if seen > 4 << 20 {
                break;
            }
        }
        assert!(child.try_wait().unwrap().is_none(), "motus ended before it was killed");
        std::thread::sleep(Duration::from_millis(10));
    }
    assert!(seen > 4 << 20, "the temporary file never grew: {seen} bytes");
    child.kill().unwrap();
    child.wait().unwrap();
    assert_eq!(read(&csv), "t,x,x'\n0.0,0.0,1.0\n", "the previous file is intact");
    let names = dir.names();
    assert_eq!(names.len(), 2, "{names:?}");
    let left = temp(&dir).expect("the temporary file of the killed run");
    assert!(left.ends_with(".tmp") && left.len() == ".r.csv.motus-".len() + 6 + ".tmp".len(), "{left}");
}

/// The peak resident memory of a child process: polled from /proc/PID/status (VmHWM, the
/// high-water mark, only grows) until it exits. A row store would grow with every row (1.6 GB
/// per 10^7 rows before), so the polls see it long before the end; streaming stays flat.
fn peak_rss_kib(mut child: std::process::Child) -> (u64, usize, std::process::ExitStatus) {
    let status_file = format!("/proc/{}/status", child.id());
    let (mut peak, mut polls) = (0, 0);
    loop {
        if let Ok(text) = std::fs::read_to_string(&status_file)
            && let Some(line) = text.lines().find(|l| l.starts_with("VmHWM:"))
        {
            let kib: u64 = line.split_whitespace().nth(1).unwrap().parse().unwrap();
            peak = peak.max(kib);
            polls += 1;
        }
        if let Some(status) = child.try_wait().unwrap() {
            return (peak, polls, status);
        }
        std::thread::sleep(Duration::from_millis(5));
    }
}

/// 10^7 rows (10 s on a grid of 1e-6) in less than 100 MB: the rows go to the file as they
/// are computed, and the plot keeps a bounded copy.
#[test]
fn ten_million_rows_stream_in_bounded_memory() {
    assert!(Path::new("/proc/self/status").exists(), "this test reads /proc (Linux)");
    let dir = TempDir::new("files", "memory");
    let csv = dir.path("big.csv");
    let svg = dir.path("big.svg");
    let child = binary()
        .args(["simulate", DRIFT, "--dt", "1e-6", "--out", &csv, "--plot", &svg])
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("run motus");
    let (peak, polls, status) = peak_rss_kib(child);
    assert!(status.success(), "{status}");
    eprintln!("peak RSS {peak} KiB over {polls} polls");
    assert!(polls >= 10, "only {polls} readings of the child's memory");
    assert!(peak > 0 && peak < 100 * 1024, "peak RSS {peak} KiB");
    // every row is there: 10^7 intervals, the header, t = 0 and the last row at t_end exactly
    use std::io::{BufRead, BufReader};
    let (mut lines, mut last) = (0usize, String::new());
    for line in BufReader::new(std::fs::File::open(&csv).unwrap()).lines() {
        last = line.unwrap();
        lines += 1;
    }
    assert_eq!(lines, 1 + 10_000_001);
    assert!(last.starts_with("10.0,"), "{last}");
    // the plot: the line from (0, 0) to (10, 10), at most 6 points per interval of 1024
    let text = read(&svg);
    assert!(text.len() < 1 << 20, "{} bytes of SVG", text.len());
}

// ----------------------------------------------------------------------------------------
// the grid cap and the papercuts

#[test]
fn the_grid_is_capped_with_a_hint() {
    let (code, out, err) = motus(&["simulate", DRIFT, "--dt", "1e-8"]);
    assert_eq!((code, out.as_str()), (1, ""));
    assert_eq!(
        err,
        "error: the output interval dt = 1e-8 gives 1000000000 rows over [0, 10], more than the limit of 10^8 \
         (gigabytes of output); use a larger dt, or dt = 0 for the solver's own steps\n"
    );
    // --dt is echoed in its shortest form, never as 300 decimals
    let (code, _, err) = motus(&["simulate", DRIFT, "--dt", "1e-300"]);
    assert_eq!(code, 1);
    assert!(
        err.starts_with("error: the output interval dt = 1e-300 gives 9.999999999999999e300 rows"),
        "{err}"
    );
    let (code, _, err) = motus(&["simulate", DRIFT, "--dt", "-1e-300"]);
    assert_eq!(code, 1);
    assert_eq!(
        err,
        "error: the output interval dt = -1e-300 must be positive (or 0 for the solver's steps)\n"
    );
}

#[test]
fn a_negative_end_time_gets_a_diagnostic() {
    for t_end in ["-5", " -5", "0"] {
        let (code, out, err) = motus(&["simulate", DRIFT, "--t-end", t_end]);
        assert_eq!((code, out.as_str()), (1, ""));
        let shown = t_end.trim();
        assert_eq!(
            err,
            format!(
                "error: the end time t_end = {shown} must be finite and after the start time t0 = 0 (the simulation runs forward in time)\n"
            )
        );
    }
    let (code, _, err) = motus(&["simulate", DRIFT, "--t-end", "soon"]);
    assert_eq!(code, 2);
    assert!(err.contains("`soon` is not a number"), "{err}");
}

/// Numbers too large for f64: named as an overflow, with the time and the coordinate, not as a
/// step-size underflow.
#[test]
fn an_overflow_is_named_with_time_and_coordinate() {
    for (set, coordinate, value) in [("x=1e300", "x'", "-4e300"), ("x'=1e308", "x", "1e308")] {
        let (code, out, err) = motus(&["simulate", OSCILLATOR, "--set", set]);
        assert_eq!((code, out.as_str()), (1, ""));
        assert_eq!(
            err,
            format!(
                "error: {OSCILLATOR}: the numbers overflow at t = 0: `{coordinate}` or its rate reaches {value}, \
                 beyond what f64 and the error control can handle; check the parameters and initial values for huge values\n"
            ),
            "{set}"
        );
    }
}

/// docs/model-format.md: "a condition already true at t0 fires only after it has been false".
/// `y <= 0` is true at y = 0: a body dropped from y = 0 never fires it, one thrown up from y = 0
/// fires it on landing, at 2 v0/g; `y < 0` (false at y = 0) fires at once for the dropped body.
#[test]
fn inclusive_stop_conditions_must_first_be_false() {
    let dir = TempDir::new("files", "inclusive");
    let model = |name: &str, v0: f64, condition: &str| {
        dir.write(
            name,
            &format!(
                "name = \"a throw\"\n[parameters]\nm = 1.0\ng = 9.81\n[coordinates]\nsystem = \"cartesian\"\n\
                 fixed = {{ x = \"0\", z = \"0\" }}\n[forces]\nweight = \"-m*g*j\"\n[initial]\ny = 0.0\n\"y'\" = {v0:?}\n\
                 [simulate]\nt_end = 3.0\ndt = 0.5\nstop_when = \"{condition}\"\n"
            ),
        )
    };
    let last_row = |out: &str| -> Vec<f64> {
        out.lines().last().unwrap().split(',').map(|c| c.parse().unwrap()).collect()
    };
    // dropped from y = 0: `y <= 0` holds at t0 and never becomes false
    let (code, out, err) = motus(&["simulate", &model("drop.toml", 0.0, "y <= 0")]);
    assert_eq!((code, err.as_str()), (0, "note: no stop condition fired before t = 3 (y <= 0)\n"));
    assert_eq!(last_row(&out)[0], 3.0);
    // `y < 0` is false at y = 0 and fires on the way down, at once
    let (code, out, err) = motus(&["simulate", &model("drop-strict.toml", 0.0, "y < 0")]);
    let t = last_row(&out)[0];
    assert_eq!((code, common::stop_note(&err, "y < 0")), (0, Some(t)), "{err}");
    assert!(t > 0.0 && t < 1e-6, "stopped at {t}");
    // thrown up from y = 0: false once in the air, true again on landing at 2 v0 / g
    let (code, out, err) = motus(&["simulate", &model("throw.toml", 10.0, "y <= 0")]);
    let row = last_row(&out);
    assert_eq!((code, common::stop_note(&err, "y <= 0")), (0, Some(row[0])), "{err}");
    let landing = 2.0 * 10.0 / 9.81;
    assert!((row[0] - landing).abs() <= 1e-12 * landing, "{} vs {landing}", row[0]);
    assert!(row[1] <= 0.0 && row[1] > -1e-12, "y = {}", row[1]);
    // `>=` alike: `y >= 0` holds at y = 0; thrown down it becomes false, and never true again
    let (code, _, err) = motus(&["simulate", &model("down.toml", -10.0, "y >= 0")]);
    assert_eq!((code, err.as_str()), (0, "note: no stop condition fired before t = 3 (y >= 0)\n"));
    // and `y' >= 0` (false going up? no: y' = 10 > 0 holds) fires only after y' has been negative:
    // never, since y' only falls
    let (code, _, err) = motus(&["simulate", &model("apex.toml", 10.0, "y' >= 0")]);
    assert_eq!((code, err.as_str()), (0, "note: no stop condition fired before t = 3 (y' >= 0)\n"));
    // `y' <= 0` fires at the apex, v0/g, where y' reaches 0
    let (code, out, _) = motus(&["simulate", &model("apex2.toml", 10.0, "y' <= 0")]);
    assert_eq!(code, 0);
    let row = last_row(&out);
    assert!((row[0] - 10.0 / 9.81).abs() <= 1e-12, "apex at {}", row[0]);
    assert!(row[2] <= 0.0 && row[2] > -1e-12, "y' = {}", row[2]);
}

// ----------------------------------------------------------------------------------------
// the SVG is XML whatever the model's name

/// Characters XML 1.0 allows: tab, newline, carriage return, and from U+0020 on but U+FFFE,
/// U+FFFF (surrogates cannot occur in a Rust string).
fn xml_char(c: char) -> bool {
    matches!(c, '\t' | '\n' | '\r') || (c >= ' ' && c != '\u{FFFE}' && c != '\u{FFFF}')
}

/// A minimal well-formedness check: only XML characters, every `&` starts one of the five
/// entities or a character reference, no `]]>` in text, and the tags balance.
fn assert_well_formed(svg: &str) {
    if let Some(c) = svg.chars().find(|c| !xml_char(*c)) {
        panic!("a character XML forbids: {:?}", c);
    }
    for (i, _) in svg.match_indices('&') {
        let rest = &svg[i..];
        let entity = ["&amp;", "&lt;", "&gt;", "&quot;", "&apos;"].iter().any(|e| rest.starts_with(e))
            || (rest.starts_with("&#")
                && rest[2..].find(';').is_some_and(|end| {
                    let body = &rest[2..2 + end];
                    !body.is_empty()
                        && (body.chars().all(|c| c.is_ascii_digit())
                            || (body.starts_with('x') && body[1..].chars().all(|c| c.is_ascii_hexdigit())))
                }));
        assert!(entity, "a bare `&`: {}", &rest[..rest.len().min(20)]);
    }
    assert!(!svg.contains("]]>"));
    // tags balance: every <name ...> has its </name> (self-closing ones aside)
    let mut stack: Vec<&str> = Vec::new();
    for piece in svg.split('<').skip(1) {
        let tag = &piece[..piece.find('>').expect("a tag ends")];
        if tag.starts_with('?') || tag.starts_with('!') || tag.ends_with('/') {
            continue;
        }
        let name = tag.split_whitespace().next().unwrap();
        if let Some(closing) = name.strip_prefix('/') {
            assert_eq!(stack.pop(), Some(closing), "unbalanced </{closing}>");
        } else {
            stack.push(name);
        }
    }
    assert!(stack.is_empty(), "unclosed: {stack:?}");
}

#[test]
fn a_hostile_model_name_gives_a_well_formed_svg() {
    let dir = TempDir::new("files", "svg");
    // TOML escapes put NUL, ESC and the others into the name
    let hostile =
        r#"evil\u0000\u001b[31m <script>alert('x')</script> ]]> & \"q\" \u0007\u000b\u000c\ufffe\uffff"#;
    let model = dir.write(
        "evil.toml",
        &read(OSCILLATOR)
            .replace("name = \"damped, driven spring-mass system\"", &format!("name = \"{hostile}\"")),
    );
    let svg = dir.path("evil.svg");
    let (code, _, err) = motus(&["simulate", &model, "--plot", &svg]);
    assert_eq!((code, err.as_str()), (0, ""));
    let text = read(&svg);
    assert_well_formed(&text);
    assert!(!text.contains("<script"), "markup from the name");
    // the name is there, escaped: the forbidden characters shown as \u{..}
    assert!(text.contains(r"evil\u{0}\u{1b}[31m &lt;script&gt;alert(&apos;x&apos;)&lt;/script&gt; ]]&gt; &amp; &quot;q&quot; \u{7}\u{b}\u{c}\u{fffe}\u{ffff}"), "{}", &text[..text.len().min(3000)]);
    // the phase plane too
    let (code, _, err) = motus(&["simulate", &model, "--plot", &svg, "--phase"]);
    assert_eq!((code, err.as_str()), (0, ""));
    assert_well_formed(&read(&svg));
    // the JSON output escapes the name for JSON
    let json = dir.path("evil.json");
    assert_eq!(motus(&["simulate", &model, "--out", &json]).0, 0);
    let v: serde_json::Value = serde_json::from_str(&read(&json)).unwrap();
    assert!(v["model"].as_str().unwrap().starts_with("evil\u{0}\u{1b}[31m <script>"));
}

/// The streamed JSON is byte for byte serde's pretty JSON of the trajectory in memory: with and
/// without a stop, with rejected steps counted (DOP853) or not (BDF: `null`).
#[test]
fn streamed_json_is_serdes_json() {
    use motus::cli::simulate::{Settings, json, simulate};
    let dir = TempDir::new("files", "json-bytes");
    let mut compared = 0;
    for (model, method) in [
        (OSCILLATOR, motus_ode::Method::Dop853),
        (OSCILLATOR, motus_ode::Method::Bdf),
        ("examples/projectile-stokes.toml", motus_ode::Method::Dop853),
    ] {
        let path = dir.path("r.json");
        let (code, _, err) = motus(&["simulate", model, "--method", method.name(), "--out", &path]);
        assert_eq!(code, 0, "{model}");
        assert!(err.is_empty() || common::stop_note(&err, "y < 0").is_some(), "{model}: {err}");
        let m = motus::model::load(model).unwrap();
        // the command line's defaults: t_end 10, 200 intervals, rtol 1e-10, atol 1e-12
        let settings = Settings {
            t0: 0.0,
            t_end: 10.0,
            dt: Some(0.05),
            method,
            rtol: 1e-10,
            atol: 1e-12,
            max_steps: 1_000_000,
            max_step: None,
            jit: false,
        };
        let tr = simulate(&m, &settings).unwrap();
        assert_eq!(read(&path), json(&m, &tr).unwrap(), "{model} {method}");
        compared += 1;
    }
    assert_eq!(compared, 3);
}
