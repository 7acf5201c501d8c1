//! Why a run stopped, on standard error (issue 15 item 5, the rule of docs/model-format.md
//! "Why a run stopped"): a stop condition that ends the run is named with its time (the same
//! time as the JSON's `"stop"`); a failure is an error (too many steps, with the hint); a run
//! that reaches t_end writes nothing there; `--quiet` leaves out the notes, never the errors.
//! The stop's index is the condition's place (the solver's event index), and the progress
//! indicator stays quiet when standard error is not a terminal (issue 17 item 3).

mod common;

use common::temp_dir::TempDir;
use common::{example, motus, stop_note};

#[test]
fn a_stop_condition_is_named_with_its_time() {
    let dir = TempDir::new("stop-reason", "named");
    let json = dir.path("run.json");
    let (code, _, err) = motus(&["simulate", &example("projectile-drag.toml"), "--out", &json]);
    assert_eq!(code, 0, "{err}");
    let doc: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let t = doc["stop"]["t"].as_f64().expect("the JSON's stop");
    assert_eq!(doc["stop"]["condition"], "y < 0");
    assert_eq!(stop_note(&err, "y < 0"), Some(t), "{err}");
    // two conditions: the one that fired is named
    let (code, _, err) = motus(&[
        "simulate",
        &example("projectile-drag.toml"),
        "--stop-when",
        "y < 0",
        "--stop-when",
        "x > 20",
        "--out",
        &json,
    ]);
    assert_eq!(code, 0, "{err}");
    let doc: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(doc["stop"]["condition"], "x > 20");
    assert_eq!(stop_note(&err, "x > 20"), doc["stop"]["t"].as_f64(), "{err}");
}

#[test]
fn a_run_to_t_end_writes_nothing_and_quiet_leaves_out_the_notes() {
    // no stop condition: nothing to explain
    let (code, out, err) = motus(&["simulate", &example("pendulum-cylindrical.toml")]);
    assert_eq!((code, err.as_str()), (0, ""));
    assert!(out.lines().last().unwrap().starts_with("10.0,"), "reached t_end");
    // --quiet: the stop is in the output (the last row), not on standard error
    let (code, _, err) = motus(&["simulate", &example("projectile-drag.toml"), "--quiet"]);
    assert_eq!((code, err.as_str()), (0, ""));
    // a stop condition that never fires is a note, left out by --quiet too
    let args = ["simulate", &example("pendulum-cylindrical.toml"), "--stop-when", "phi > 1"];
    let (code, _, err) = motus(&args);
    assert_eq!((code, err.as_str()), (0, "note: no stop condition fired before t = 10 (phi > 1)\n"));
    let (code, _, err) = motus(&[&args[..], &["--quiet"]].concat());
    assert_eq!((code, err.as_str()), (0, ""));
}

#[test]
fn too_many_steps_is_an_error_quiet_or_not() {
    for quiet in [false, true] {
        let mut args = vec!["simulate", "examples/pendulum-cylindrical.toml", "--max-steps", "5"];
        if quiet {
            args.push("--quiet");
        }
        let (code, out, err) = motus(&args);
        assert_eq!((code, out.as_str()), (1, ""), "{err}");
        assert!(err.starts_with("error: ") && err.contains("--max-steps"), "{err}");
        assert!(!err.contains("note: stopped"), "{err}");
    }
}

#[test]
fn the_stop_index_is_the_conditions_place() {
    let model = motus::Model::load("examples/projectile-drag.toml").unwrap();
    for (conditions, fired, index) in [
        (&["y < 0", "x > 20"][..], "x > 20", 1),
        (&["x > 20", "y < 0"][..], "x > 20", 0),
        (&["x > 1e9", "t > 1e9", "y < 0"][..], "y < 0", 2),
    ] {
        let settings = conditions.iter().fold(motus::Settings::default(), |s, c| s.stop_when(*c));
        let run = model.simulate(&settings).unwrap();
        let stop = run.stop.expect("a stop");
        assert_eq!((stop.condition.as_str(), stop.index), (fired, index), "{conditions:?}");
        assert_eq!(conditions[stop.index], stop.condition);
    }
}

#[test]
fn the_progress_indicator_is_quiet_when_stderr_is_piped() {
    // the binary itself, its standard error a pipe: a run of about a second or more (35,000 pendulum
    // periods' worth of steps) gets no indicator there, only its output
    let dir = TempDir::new("stop-reason", "progress");
    let csv = dir.path("run.csv");
    let output = std::process::Command::new(env!("CARGO_BIN_EXE_motus"))
        .args(["simulate", "examples/pendulum-cylindrical.toml", "--t-end", "1e5", "--out", &csv])
        .stderr(std::process::Stdio::piped())
        .stdout(std::process::Stdio::piped())
        .output()
        .expect("motus runs");
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    assert_eq!(String::from_utf8_lossy(&output.stderr), "");
    assert_eq!(output.stdout, b"");
    // the run went to t_end: 201 rows and the header
    assert_eq!(std::fs::read_to_string(&csv).unwrap().lines().count(), 202);
}

#[test]
fn a_condition_is_read_by_the_expression_parser() {
    let model = motus::Model::load("examples/projectile-drag.toml").unwrap();
    let stop = |condition: &str| {
        let run = model.simulate(&motus::Settings::default().stop_when(condition)).unwrap();
        run.stop.map(|s| s.t)
    };
    // `if(…)` and `step(…)` inside a condition: the same set as the plain comparisons
    let landing = stop("y < 0").expect("it lands");
    let far = stop("if(x > 20, y, 1) < 0").expect("it lands beyond x = 20");
    assert_eq!(Some(far), stop("y < 0 and x > 20"));
    assert!((far - landing).abs() < 1e-12, "{far} vs {landing}");
    let at_20 = stop("x > 20").expect("it passes x = 20");
    let stepped = stop("step(x - 20) > 1/2").expect("the step says x > 20");
    assert!((stepped - at_20).abs() < 1e-12 * at_20, "{stepped} vs {at_20}");
    // mistakes located in the condition's text, with the flag's name
    for (condition, expected) in [
        ("y <", "expected an expression, found end of input"),
        ("if(x > 20, y) < 0", "if"),
        ("y < 0 and", "--stop-when \"y < 0 and\""),
        ("sin(y < 0) > 1", "--stop-when"),
    ] {
        let (code, _, err) = motus(&["simulate", "examples/projectile-drag.toml", "--stop-when", condition]);
        assert_eq!(code, 1, "{condition}: {err}");
        assert!(err.contains(expected) && err.contains(condition), "{condition}: {err}");
        assert!(!err.contains("if(if("), "{condition}: {err}");
    }
}
