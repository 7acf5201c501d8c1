//! Recorded crossings (issue 15 item 5): `[simulate] record_when`, `--record-when`,
//! `--crossings FILE`, the JSON's `"crossings"` and `Trajectory::crossings`.
//!
//! The oracle is the simple pendulum's period in closed form (§6.7.3, from (6.67b)
//! `phi'' + (g/l)*sin(phi) = 0`): `tau = 4*sqrt(l/g)*K(k)`, `k = sin(phi0/2)`, `K` the complete
//! elliptic integral of the first kind, computed here by the arithmetic–geometric mean
//! (`K(k) = pi / (2*agm(1, sqrt(1 - k^2)))`), independent of motus.

mod common;

use common::motus;
use common::temp_dir::TempDir;
use std::f64::consts::PI;

const MODEL: &str = "tests/data/crossings/pendulum-record.toml";

/// The arithmetic–geometric mean of `a` and `b`.
fn agm(mut a: f64, mut b: f64) -> f64 {
    for _ in 0..64 {
        if (a - b).abs() <= 1e-16 * a {
            break;
        }
        (a, b) = (0.5 * (a + b), (a * b).sqrt());
    }
    0.5 * (a + b)
}

/// The pendulum's period for amplitude `phi0`: `4*sqrt(l/g)*K(sin(phi0/2))`.
fn period(l: f64, g: f64, phi0: f64) -> f64 {
    let k = (phi0 / 2.0).sin();
    4.0 * (l / g).sqrt() * PI / (2.0 * agm(1.0, (1.0 - k * k).sqrt()))
}

fn pendulum(phi0: f64) -> motus::Model {
    motus::Model::from_toml(&format!(
        r#"
        [parameters]
        m = 1.0
        g = 9.81
        l = 2.0
        [coordinates]
        system = "cylindrical"
        fixed = {{ r = "l", z = "0" }}
        [unknowns]
        T = "rod tension"
        [forces]
        weight = "m*g*i"
        tension = "-T*e_r"
        [initial]
        phi = {phi0:?}
        "phi'" = 0.0
        "#
    ))
    .expect("the pendulum reads")
}

#[test]
fn the_period_from_the_crossings_of_one_run_is_the_closed_form() {
    let mut compared = 0;
    for phi0 in [0.1, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 3.1] {
        let tau = period(2.0, 9.81, phi0);
        let settings =
            motus::Settings::default().t_end(3.5 * tau).rtol(1e-13).atol(1e-14).record_when("phi' < 0");
        let run = pendulum(phi0).simulate(&settings).expect("the run");
        // phi' becomes negative at t = 0+ (released from rest), then once a period
        let times: Vec<f64> = run.crossings().iter().map(|c| c.t).collect();
        assert_eq!(times.len(), 4, "phi0 = {phi0}: {times:?}");
        assert!(times[0] < 1e-12, "phi0 = {phi0}: the release at t0: {times:?}");
        for w in times.windows(2) {
            let measured = w[1] - w[0];
            let error = (measured - tau).abs() / tau;
            assert!(error < 1e-9, "phi0 = {phi0}: period {measured} against {tau} (relative {error:e})");
            compared += 1;
        }
        // the row at each crossing is the state there: at the turning point phi = phi0, phi' = 0
        let phi = run.names().iter().position(|n| n == "phi").unwrap();
        let rate = run.names().iter().position(|n| n == "phi'").unwrap();
        for c in &run.crossings()[1..] {
            assert_eq!(c.values[0], c.t);
            assert!((c.values[phi] - phi0).abs() < 1e-8, "phi0 = {phi0}: {:?}", c.values);
            assert!(c.values[rate].abs() < 1e-8, "phi0 = {phi0}: {:?}", c.values);
            assert_eq!((c.condition.as_str(), c.index), ("phi' < 0", 0));
        }
        // recording does not stop the run
        assert!(run.stop.is_none());
        assert_eq!(*run.t().last().unwrap(), 3.5 * tau);
    }
    assert_eq!(compared, 8 * 3);
}

#[test]
fn recording_leaves_the_rows_as_they_are() {
    let model = pendulum(1.0);
    let base = motus::Settings::default().t_end(5.0).dt(0.05);
    let plain = model.simulate(&base).unwrap();
    let recorded = model.simulate(&base.clone().record_when("phi < 0").record_when("phi' > 0")).unwrap();
    assert!(plain.crossings().is_empty());
    assert_eq!(plain.names(), recorded.names());
    assert_eq!(plain.len(), recorded.len());
    for name in plain.names() {
        let (a, b) = (plain.column(name).unwrap(), recorded.column(name).unwrap());
        assert!(a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits()), "column {name}");
    }
    // the same steps; the events are sampled on the dense output, which DOP853 forms with 3
    // more evaluations in a step that has no grid row
    let (p, r) = (plain.stats, recorded.stats);
    assert_eq!((p.accepted, p.rejected), (r.accepted, r.rejected));
    assert!(r.rhs_evaluations <= p.rhs_evaluations + 3 * p.accepted, "{p:?} {r:?}");
    // two conditions, in time order: phi < 0 at the bottom (tau/4), phi' > 0 at the left
    // turning point (tau/2), then phi < 0 again … ; their index says which
    let tau = period(2.0, 9.81, 1.0);
    let got: Vec<(usize, f64)> = recorded.crossings().iter().map(|c| (c.index, c.t)).collect();
    let mut expected: Vec<(usize, f64)> = (0..4)
        .flat_map(|k| [(0, tau / 4.0 + k as f64 * tau), (1, tau / 2.0 + k as f64 * tau)])
        .filter(|(_, t)| *t < 5.0)
        .collect();
    expected.sort_by(|a, b| a.1.total_cmp(&b.1));
    assert_eq!(expected.len(), 4); // tau = 3.19 s
    assert_eq!(got.len(), expected.len(), "{got:?} against {expected:?}");
    for ((i, t), (ei, et)) in got.iter().zip(&expected) {
        assert_eq!(i, ei);
        assert!((t - et).abs() < 1e-7, "{got:?} against {expected:?}");
    }
}

#[test]
fn a_stop_ends_the_recording_too() {
    let tau = period(2.0, 9.81, 0.5);
    let settings = motus::Settings::default()
        .t_end(10.0 * tau)
        .record_when("phi' < 0")
        .stop_when(format!("t > {}", 2.5 * tau));
    let run = pendulum(0.5).simulate(&settings).unwrap();
    let stop = run.stop.as_ref().expect("stopped");
    assert_eq!((stop.condition.as_str(), stop.index), (format!("t > {}", 2.5 * tau).as_str(), 0));
    // at 0+, tau, 2 tau: none after the stop
    assert_eq!(run.crossings().len(), 3);
    assert!(run.crossings().iter().all(|c| c.t <= stop.t));
}

#[test]
fn the_model_file_the_json_and_the_csv_carry_the_crossings() {
    let dir = TempDir::new("crossings", "files");
    let (json, csv) = (dir.path("run.json"), dir.path("crossings.csv"));
    let (code, out, err) = motus(&["simulate", MODEL, "--out", &json, "--crossings", &csv]);
    assert_eq!((code, out.as_str(), err.as_str()), (0, "", ""));
    let doc: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(doc["record_when"], serde_json::json!(["phi' < 0", "phi < 0"]));
    let crossings = doc["crossings"].as_array().expect("crossings in the JSON");
    // t_end = 7 is 2.43 periods of 2.88 s: phi' < 0 at 0+, tau, 2 tau; phi < 0 at
    // tau/4 + k tau, k = 0..2
    let tau = period(2.0, 9.81, 0.5);
    assert_eq!(crossings.len(), 6, "{crossings:?}");
    let mut expected: Vec<(&str, f64)> = (0..3)
        .map(|k| ("phi' < 0", k as f64 * tau))
        .chain((0..3).map(|k| ("phi < 0", tau / 4.0 + k as f64 * tau)))
        .collect();
    expected.sort_by(|a, b| a.1.total_cmp(&b.1));
    for (c, (condition, t)) in crossings.iter().zip(&expected) {
        assert_eq!(c["condition"], *condition);
        let at = c["t"].as_f64().unwrap();
        assert!((at - t).abs() < 1e-9, "{c} against {t}");
        // the full row there: states, the reaction, the [outputs]
        let values = &c["values"];
        assert_eq!(values["t"].as_f64(), Some(at));
        let phi = values["phi"].as_f64().unwrap();
        assert!((values["y_bob"].as_f64().unwrap() - 2.0 * phi.sin()).abs() < 1e-15);
        let rate = values["phi'"].as_f64().unwrap();
        // T = m*(l*phi'^2 + g*cos(phi)) ((6.67c))
        assert!((values["T"].as_f64().unwrap() - (2.0 * rate * rate + 9.81 * phi.cos())).abs() < 1e-9);
    }
    // the CSV: condition, then the trajectory's columns, the same numbers
    let text = std::fs::read_to_string(&csv).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(
        lines[0],
        format!(
            "condition,{}",
            doc["columns"]
                .as_array()
                .unwrap()
                .iter()
                .map(|c| c.as_str().unwrap())
                .collect::<Vec<_>>()
                .join(",")
        )
    );
    assert_eq!(lines.len(), 1 + crossings.len());
    for (line, c) in lines[1..].iter().zip(crossings) {
        let (condition, numbers) =
            line.rsplit_once('"').map(|(a, b)| (a.trim_start_matches('"'), b)).unwrap();
        assert_eq!(condition, c["condition"].as_str().unwrap());
        let numbers: Vec<f64> =
            numbers.trim_start_matches(',').split(',').map(|v| v.parse().unwrap()).collect();
        assert_eq!(numbers[0], c["t"].as_f64().unwrap());
        assert_eq!(numbers.len(), c["values"].as_object().unwrap().len());
    }
    // --record-when replaces the model's; the CSV's crossings then are its only
    let (code, _, err) =
        motus(&["simulate", MODEL, "--out", &json, "--crossings", &csv, "--record-when", "phi > 0.4"]);
    assert_eq!((code, err.as_str()), (0, ""));
    let text = std::fs::read_to_string(&csv).unwrap();
    assert!(text.lines().skip(1).all(|l| l.starts_with("\"phi > 0.4\",")), "{text}");
    // phi > 0.4 becomes true once a period, before each right turning point (not at t0:
    // it holds there)
    assert_eq!(text.lines().count(), 1 + 2, "{text}");
}

#[test]
fn the_streamed_json_is_the_in_memory_json() {
    let model = motus::model::load(std::path::Path::new(MODEL)).unwrap();
    let settings = motus::cli::simulate::Settings {
        t0: 0.0,
        t_end: 7.0,
        dt: Some(0.05),
        method: motus::Method::Dop853,
        rtol: 1e-12,
        atol: 1e-14,
        max_steps: 1_000_000,
        max_step: None,
        jit: false,
    };
    let tr = motus::cli::simulate::simulate(&model, &settings).unwrap();
    assert_eq!(tr.crossings.len(), 6);
    let dir = TempDir::new("crossings", "streamed");
    let json = dir.path("run.json");
    let (code, _, _) = motus(&["simulate", MODEL, "--out", &json, "--dt", "0.05", "--interpreter"]);
    assert_eq!(code, 0);
    assert_eq!(std::fs::read_to_string(&json).unwrap(), motus::cli::simulate::json(&model, &tr).unwrap());
}

#[test]
fn wrong_conditions_and_files_are_diagnosed() {
    // an unknown name in the file: located, with the nearest name
    let dir = TempDir::new("crossings", "errors");
    let text = std::fs::read_to_string(MODEL).unwrap().replace("\"phi < 0\"]", "\"phii < 0\"]");
    let bad = dir.write("bad.toml", &text);
    let (code, _, err) = motus(&["simulate", &bad]);
    assert_eq!(code, 1, "{err}");
    assert!(
        err.contains("phii") && err.contains("recorded condition") && err.contains("did you mean `phi`"),
        "{err}"
    );
    assert!(err.contains("bad.toml:"), "{err}");
    // on the command line: named by the flag
    let (code, _, err) = motus(&["simulate", MODEL, "--record-when", "x' < 0"]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("--record-when") && err.contains("`x'`"), "{err}");
    let (code, _, err) = motus(&["simulate", MODEL, "--record-when", "phi"]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("--record-when \"phi\""), "{err}");
    // not a table of conditions
    let text = std::fs::read_to_string(MODEL)
        .unwrap()
        .replace("record_when = [\"phi' < 0\", \"phi < 0\"]", "record_when = 3");
    let bad = dir.write("bad-type.toml", &text);
    let (code, _, err) = motus(&["simulate", &bad]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("record_when"), "{err}");
    // the file's extension is checked before the run, nothing written
    let (code, _, err) = motus(&["simulate", MODEL, "--crossings", &dir.path("c.txt")]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("--crossings") && err.contains(".csv"), "{err}");
    assert!(!std::path::Path::new(&dir.path("c.txt")).exists());
}
