//! The command line's rough edges (issue 17, item 3): `--t0`, `--max-steps`, `--stop-when`,
//! `--rtol`, `--atol` override `[simulate]`, bad values are diagnostics; a run that fails writes
//! the rows it computed, says so and hints at `--max-steps`; the JSON trajectory records the
//! parameter values, the initial state and the settings the run used.

mod common;
use common::temp_dir::TempDir;
use common::{example, motus};

fn read(path: &str) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{path}: {e}"))
}

/// The rows of a CSV text (the header and a `# partial` line left out).
fn rows(text: &str) -> Vec<Vec<f64>> {
    text.lines()
        .skip(1)
        .filter(|l| !l.starts_with('#'))
        .map(|l| l.split(',').map(|c| c.parse().unwrap()).collect())
        .collect()
}

/// `--stop-when` replaces the model's conditions: the projectile (6.35) stopped at x = 20
/// instead of at the ground, the last row on x = 20 (located to adjacent floats), y > 0 there.
#[test]
fn stop_when_on_the_command_line_replaces_the_models() {
    let model = example("projectile-drag.toml");
    let (code, out, err) = motus(&["simulate", &model, "--stop-when", "x > 20", "--dt", "0.1"]);
    assert_eq!(code, 0);
    assert!(common::stop_note(&err, "x > 20").is_some(), "{err}");
    let table = rows(&out);
    let last = table.last().unwrap();
    assert!((last[1] - 20.0).abs() < 1e-9, "{last:?}");
    assert!(last[3] > 10.0, "still in the air: {last:?}");
    assert!(table[..table.len() - 1].iter().all(|r| r[1] < 20.0));
    // two conditions: the first to fire stops the run
    let (code, out, _) = motus(&["simulate", &model, "--stop-when", "x > 20", "--stop-when", "t > 0.5"]);
    assert_eq!(code, 0);
    let t_stop = rows(&out).last().unwrap()[0];
    assert!(t_stop > 0.5 && t_stop - 0.5 < 1e-15, "{t_stop}");
    // a misspelt name, no comparison: diagnostics naming the flag, exit 1, nothing printed
    let (code, out, err) = motus(&["simulate", &model, "--stop-when", "xx > 20"]);
    assert_eq!((code, out.as_str()), (1, ""));
    assert_eq!(err, "error: --stop-when \"xx > 20\": `xx` is not a name of this model; did you mean `x`?\n");
    let (code, _, err) = motus(&["simulate", &model, "--stop-when", "x = 20"]);
    assert_eq!(code, 1);
    assert!(err.contains("expected a comparison (`<`, `<=`, `>`, `>=`), found `=` (at `=`)"), "{err}");
    let (code, _, err) = motus(&["simulate", &model, "--stop-when", "1/(x - x) > 0"]);
    assert_eq!(code, 1, "{err}");
}

/// `--t0` starts the grid there (the initial values are taken at t0); `--t-end` must be after it.
#[test]
fn t0_moves_the_start() {
    let model = example("pendulum-cylindrical.toml");
    let (code, out, err) = motus(&["simulate", &model, "--t0", "2", "--t-end", "3", "--dt", "0.25"]);
    assert_eq!((code, err.as_str()), (0, ""));
    let times: Vec<f64> = rows(&out).iter().map(|r| r[0]).collect();
    assert_eq!(times, [2.0, 2.25, 2.5, 2.75, 3.0]);
    assert_eq!(rows(&out)[0][1..3], [0.5, 0.0], "[initial] at t0");
    let (code, _, err) = motus(&["simulate", &model, "--t0", "20"]);
    assert_eq!(code, 1);
    assert!(err.contains("must be finite and after the start time t0 = 20"), "{err}");
}

/// Tolerances and step counts outside the solver's bounds are refused before the run, naming
/// the flag or the key.
#[test]
fn bad_settings_are_diagnostics() {
    let model = example("pendulum-cylindrical.toml");
    for (flag, value, want) in [
        (
            "--rtol",
            "0",
            "error: --rtol = 0: a relative tolerance must be between 2.2e-15 (10 machine epsilons) and 1, e.g. 1e-8\n",
        ),
        (
            "--rtol",
            "2",
            "error: --rtol = 2: a relative tolerance must be between 2.2e-15 (10 machine epsilons) and 1, e.g. 1e-8\n",
        ),
        (
            "--atol",
            "-1",
            "error: --atol = -1: an absolute tolerance must be positive and finite, e.g. 1e-10\n",
        ),
        ("--t0", "inf", "error: the start time t0 = inf must be finite\n"),
    ] {
        let (code, out, err) = motus(&["simulate", &model, flag, value]);
        assert_eq!((code, out.as_str(), err.as_str()), (1, "", want), "{flag} {value}");
    }
    // not a count: a usage error from the parser
    for value in ["0", "-3", "1.5", "many"] {
        let (code, _, err) = motus(&["simulate", &model, "--max-steps", value]);
        assert_eq!(code, 2, "--max-steps {value}: {err}");
        assert!(err.contains("is not a positive integer"), "{err}");
    }
    // the file's values are checked the same way
    let dir = TempDir::new("flags", "file-tolerance");
    let source = read(&model).replace("t_end = 10.0", "t_end = 10.0\nrtol = 1e-20");
    let bad = dir.write("bad.toml", &source);
    let (code, _, err) = motus(&["simulate", &bad]);
    assert_eq!(code, 1);
    assert!(err.starts_with("error: [simulate] rtol = 1e-20: a relative tolerance"), "{err}");
}

/// A run that reaches `--max-steps` writes the rows it computed, each the same bits as the
/// complete run's, then `# partial: REASON` with the hint; it exits 1 and says where they are.
#[test]
fn a_run_out_of_steps_writes_its_rows_and_hints_at_max_steps() {
    let dir = TempDir::new("flags", "max-steps");
    let model = example("foucault-small.toml");
    let (full, partial) = (dir.path("full.csv"), dir.path("partial.csv"));
    let (code, _, err) = motus(&["simulate", &model, "--out", &full]);
    assert_eq!((code, err.as_str()), (0, ""));
    let (code, out, err) = motus(&["simulate", &model, "--max-steps", "1000", "--out", &partial]);
    assert_eq!((code, out.as_str()), (1, ""));
    assert!(err.contains("too many steps: 1000 steps attempted before t_end"), "{err}");
    assert!(err.contains("raise --max-steps (or [simulate] max_steps), or loosen --rtol"), "{err}");
    assert!(
        err.contains(&format!("note: what was computed before the failure is in {partial}, marked partial")),
        "{err}"
    );
    let text = read(&partial);
    assert!(text.lines().last().unwrap().starts_with("# partial: "), "{}", text.lines().last().unwrap());
    let (got, want) = (rows(&text), rows(&read(&full)));
    // about a quarter of the 4225 steps the whole hour takes: a quarter of the rows, give or take
    assert!(got.len() > 20 && got.len() < want.len(), "{} of {} rows", got.len(), want.len());
    assert_eq!(got[..], want[..got.len()], "the partial rows are the complete run's");
    // with more steps the run completes
    let (code, _, err) = motus(&["simulate", &model, "--max-steps", "100000", "--out", &partial]);
    assert_eq!((code, err.as_str()), (0, ""));
    assert_eq!(read(&partial), read(&full));
}

/// The JSON trajectory says what was run: the parameter values after `--set`, the initial state
/// (recomputed from `[initial]` expressions), and every setting, flags over `[simulate]`.
#[test]
fn the_json_trajectory_records_what_was_run() {
    let dir = TempDir::new("flags", "json");
    let json = dir.path("r.json");
    let model = example("foucault-small.toml");
    let args = [
        "simulate",
        &model,
        "--set",
        "x0=0.5",
        "--set",
        "l=10",
        "--t-end",
        "30",
        "--dt",
        "0",
        "--rtol",
        "1e-9",
        "--atol",
        "1e-11",
        "--max-steps",
        "5000",
        "--stop-when",
        "y > 0.01",
        "--out",
        &json,
    ];
    let (code, _, err) = motus(&args);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&read(&json)).unwrap();
    assert_eq!(
        v["parameters"],
        serde_json::json!({"m": 28.0, "g": 9.81, "l": 10.0, "Omega": 7.292e-5, "lambda": 0.8527, "x0": 0.5})
    );
    // x = "x0" in [initial] follows --set x0
    assert_eq!(v["initial"], serde_json::json!({"x": 0.5, "x'": 0.0, "y": 0.0, "y'": 0.0}));
    assert_eq!(v["t0"], 0.0);
    assert_eq!(v["t_end"], 30.0);
    assert_eq!(v["dt"], serde_json::Value::Null, "the solver's steps");
    assert_eq!((v["rtol"].as_f64(), v["atol"].as_f64()), (Some(1e-9), Some(1e-11)));
    assert_eq!(v["max_steps"], 5000);
    assert_eq!(v["stop_when"], serde_json::json!(["y > 0.01"]));
    assert_eq!(v["method"], "dop853");
    // and the first row is the initial state
    let first: Vec<f64> = v["rows"][0].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect();
    let columns: Vec<&str> = v["columns"].as_array().unwrap().iter().map(|c| c.as_str().unwrap()).collect();
    for (name, value) in v["initial"].as_object().unwrap() {
        let i = columns.iter().position(|c| c == name).unwrap();
        assert_eq!(first[i], value.as_f64().unwrap(), "{name}");
    }
}
