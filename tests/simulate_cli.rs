//! `motus simulate` on the command line (split from tests/simulate.rs): the CSV, JSON and
//! SVG outputs, the mistakes it names, stop conditions that never fire or stop at the edge of
//! the equations' domain, and `--jit`.

mod common;
mod simulate_cases;

use common::{example, motus, stop_note};
use motus::cli::simulate::{json, simulate};
use motus::model::{load, parse_model};
use simulate_cases::settings;

// ----------------------------------------------------------------------------------------
// the command line

use common::temp_dir::TempDir;

#[test]
fn cli_writes_csv_json_and_svg() {
    let dir = TempDir::new("simulate", "outputs");
    let model = example("projectile-stokes.toml");

    // CSV on standard output by default; the same as --out x.csv
    let (code, stdout, stderr) = motus(&["simulate", &model]);
    assert_eq!(code, 0);
    assert!(common::stop_note(&stderr, "y < 0").is_some(), "{stderr}");
    assert!(stdout.starts_with("t,x,x',y,y'\n"), "{stdout}");
    let csv_path = dir.path("x.csv");
    let (code, out, err) = motus(&["simulate", &model, "--out", &csv_path]);
    assert_eq!((code, out.as_str(), stop_note(&err, "y < 0").is_some()), (0, "", true), "{err}");
    let text = std::fs::read_to_string(&csv_path).unwrap();
    assert_eq!(text, stdout);
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("t,x,x',y,y'"));
    let rows: Vec<Vec<f64>> = lines.map(|l| l.split(',').map(|c| c.parse().unwrap()).collect()).collect();
    assert!(rows.iter().all(|r| r.len() == 5));
    assert_eq!(rows[0], vec![0.0, 0.0, 35.35533905932738, 0.0, 35.35533905932738]);

    // JSON: the stop and the solver's statistics
    let json_path = dir.path("x.json");
    let (code, _, err) = motus(&["simulate", &model, "--out", &json_path]);
    assert_eq!((code, stop_note(&err, "y < 0").is_some()), (0, true), "{err}");
    let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&json_path).unwrap()).unwrap();
    assert_eq!(v["model"], "projectile with Stokes resistance (Example 6.12)");
    assert_eq!(v["method"], "dop853");
    assert_eq!(v["rtol"], 1e-10);
    assert_eq!(v["columns"], serde_json::json!(["t", "x", "x'", "y", "y'"]));
    assert_eq!(v["stop"]["condition"], "y < 0");
    let t_stop = v["stop"]["t"].as_f64().unwrap();
    assert_eq!(rows.last().unwrap()[0], t_stop, "the CSV ends at the stop");
    let json_rows = v["rows"].as_array().unwrap();
    assert_eq!(json_rows.len(), rows.len());
    assert_eq!(json_rows.last().unwrap()[0].as_f64(), Some(t_stop));
    for key in ["steps", "rejected", "rhs_evaluations", "jacobian_evaluations"] {
        assert!(v["stats"][key].is_u64(), "stats.{key}: {}", v["stats"]);
    }
    assert!(v["stats"]["steps"].as_u64().unwrap() > 0);
    assert_eq!(v["stats"]["jacobian_evaluations"], 0);
    // the library's JSON is the same text
    let m = load(&model).unwrap();
    let tr = simulate(&m, &settings(10.0, 0.05, 1e-12)).unwrap();
    assert_eq!(json(&m, &tr).unwrap(), std::fs::read_to_string(&json_path).unwrap());

    // --plot: an SVG, coordinates against time or (one coordinate) the phase plane
    let svg = dir.path("x.svg");
    let (code, _, err) = motus(&["simulate", &model, "--out", &csv_path, "--plot", &svg]);
    assert_eq!((code, stop_note(&err, "y < 0").is_some()), (0, true), "{err}");
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.starts_with("<svg"), "{}", &text[..text.len().min(80)]);
    assert!(text.trim_end().ends_with("</svg>"));
    let phase = dir.path("phase.svg");
    let one = example("damped-oscillator.toml");
    let (code, _, err) = motus(&["simulate", &one, "--out", &csv_path, "--plot", &phase, "--phase"]);
    assert_eq!((code, err.as_str()), (0, ""));
    assert!(std::fs::read_to_string(&phase).unwrap().starts_with("<svg"));
    let (code, _, err) = motus(&["simulate", &model, "--out", &csv_path, "--plot", &phase, "--phase"]);
    assert_eq!(code, 1);
    assert_eq!(err, "error: --phase needs a model with one free coordinate; this one has 2\n");

    // --set, --t-end, --dt, --method: no drag (c = 0), the vacuum's time of flight 2 v0 sin(beta)/g
    let (code, out, err) =
        motus(&["simulate", &model, "--set", "c=0", "--t-end", "8", "--dt", "0.5", "--method", "dopri5"]);
    assert_eq!((code, stop_note(&err, "y < 0").is_some()), (0, true), "{err}");
    let last: Vec<f64> = out.lines().last().unwrap().split(',').map(|c| c.parse().unwrap()).collect();
    let flight = 2.0 * 35.35533905932738 / 9.81;
    assert!((last[0] - flight).abs() < 1e-9 * flight, "{} vs {flight}", last[0]);
    assert_eq!(out.lines().count(), 1 + 15 + 1, "header, 0 to 7.0 by 0.5, the stop");
}

#[test]
fn error_missing_initial_value_names_it() {
    let dir = TempDir::new("simulate", "missing");
    // the charged particle with only x and y' given
    let src = std::fs::read_to_string(example("charged-particle.toml")).unwrap();
    let cut = src.find("[initial]").expect("[initial]");
    let path = dir.write("charged.toml", &format!("{}[initial]\nx = 1.0\n\"y'\" = 2.0\n", &src[..cut]));
    let (code, out, err) = motus(&["simulate", &path]);
    assert_eq!((code, out.as_str()), (1, ""));
    assert_eq!(
        err,
        format!(
            "error: {path}: no initial value for x', y, z, z'; add to [initial]: \"x'\" = 0.0, \"y\" = 0.0, \
             \"z\" = 0.0, \"z'\" = 0.0 (or --set)\n"
        )
    );
    // one missing
    let (code, _, err) = motus(&["simulate", &path, "--set", "x'=0", "--set", "y=0", "--set", "z=0"]);
    assert_eq!(code, 1);
    assert_eq!(
        err,
        format!("error: {path}: no initial value for z'; add to [initial]: \"z'\" = 0.0 (or --set)\n")
    );
    // given with --set, it runs
    let (code, out, err) =
        motus(&["simulate", &path, "--set", "x'=0", "--set", "y=0", "--set", "z=0", "--set", "z'=0"]);
    assert_eq!((code, err.as_str()), (0, ""));
    assert!(out.starts_with("t,x,x',y,y',z,z'\n"));
}

#[test]
fn error_set_unknown_name() {
    let model = example("projectile-stokes.toml");
    // a name near a known one gets a did-you-mean
    let (code, out, err) = motus(&["simulate", &model, "--set", "gg=9.8"]);
    assert_eq!((code, out.as_str()), (1, ""));
    assert_eq!(
        err,
        "error: --set gg=9.8: `gg` is neither a parameter nor a free coordinate or its rate; did you mean `g`?\n"
    );
    let (_, _, err) = motus(&["simulate", &model, "--set", "y''=1"]);
    assert!(
        err.contains("`y''` is neither a parameter nor a free coordinate or its rate; did you mean `y'`?"),
        "{err}"
    );
    // a name near none gets the list of names
    let (code, _, err) = motus(&["simulate", &model, "--set", "nope=1"]);
    assert_eq!(code, 1);
    assert_eq!(
        err,
        "error: --set nope=1: `nope` is neither a parameter nor a free coordinate or its rate; \
         the names are m, g, c, x, x', y, y'\n"
    );
    let (code, _, err) = motus(&["simulate", &model, "--set", "g=fast"]);
    assert_eq!(code, 1);
    assert_eq!(err, "error: --set g=fast: `fast` is not a finite number\n");
    let (code, _, err) = motus(&["simulate", &model, "--set", "g"]);
    assert_eq!(code, 1);
    assert_eq!(err, "error: --set g: expected NAME=VALUE, e.g. --set g=9.81\n");
}

#[test]
fn stop_condition_that_never_fires_is_a_note() {
    let (code, out, err) =
        motus(&["simulate", &example("projectile-stokes.toml"), "--t-end", "2", "--dt", "1"]);
    assert_eq!(code, 0);
    assert_eq!(err, "note: no stop condition fired before t = 2 (y < 0)\n");
    let times: Vec<&str> = out.lines().skip(1).map(|l| l.split(',').next().unwrap()).collect();
    assert_eq!(times, ["0.0", "1.0", "2.0"]);
}

/// A model whose right-hand side becomes NaN: `sqrt(y)` once the body falls below y = 0.
#[test]
fn error_non_finite_right_hand_side_names_time_and_equation() {
    let dir = TempDir::new("simulate", "nonfinite");
    let src = r#"name = "a fall onto a lift sqrt(y)"

[parameters]
m = 1.0
g = 9.81

[coordinates]
system = "cartesian"
fixed = { x = "0", z = "0" }                 # free: y

[forces]
weight = "-m*g*j"
lift = "m*sqrt(y)*j"                         # NaN once y < 0

[initial]
y = 1.0
"y'" = 0.0

[simulate]
t_end = 2.0
"#;
    let path = dir.write("sqrt-lift.toml", src);
    let (code, out, err) = motus(&["simulate", &path]);
    assert_eq!((code, out.as_str()), (1, ""));
    let prefix = format!("error: {path}: the right-hand side is not finite at t = ");
    let suffix = ": y'' = NaN (the equation of `y`); check the parameters and initial values\n";
    assert!(err.starts_with(&prefix) && err.ends_with(suffix), "{err}");
    let t: f64 = err[prefix.len()..err.len() - suffix.len()].parse().expect("a time");
    // the steps shrink onto the time the body reaches y = 0 (every stage past it is NaN):
    // that time, from the same motion with sqrt(abs(y)) stopped by `y < 0`
    let defined =
        src.replace("sqrt(y)", "sqrt(abs(y))").replace("t_end = 2.0", "t_end = 2.0\nstop_when = \"y < 0\"");
    let tr = simulate(&parse_model(&path, &defined).unwrap(), &settings(2.0, 0.01, 1e-12)).unwrap();
    let (t_ground, _) = tr.stop.expect("reaches the ground");
    eprintln!("non-finite at t = {t:?}, y = 0 at t = {t_ground:?}");
    assert!((t - t_ground).abs() < 1e-9, "NaN reported at t = {t}, y = 0 at {t_ground}");
}

/// `stop_when = "x < 0"` where the force `-k_s*sqrt(x)` stops being defined: the run stops at
/// the crossing (motus-ode locates it on the extrapolation over the failed steps at the edge)
/// instead of failing with a NaN right-hand side. `x'' = -sqrt(x)` from rest at `x = 1` reaches
/// `x = 0` at `(sqrt(3)/2)(2/3) B(2/3, 1/2)` with `x' = -sqrt(4/3)`.
#[test]
fn cli_stops_at_the_edge_of_the_equations_domain() {
    let dir = TempDir::new("simulate", "domain-edge");
    let model = dir.write(
        "root-force.toml",
        "name = \"a force defined for x >= 0\"\n\n[parameters]\nm = { value = 1.0 }\n\
         k_s = { value = 1.0 }\n\n[coordinates]\nsystem = \"cartesian\"\n\
         fixed = { y = \"0\", z = \"0\" }\n\n[forces]\npush = \"-k_s*sqrt(x)*i\"\n\n\
         [initial]\nx = 1.0\n\"x'\" = 0.0\n\n[simulate]\nt_end = 10.0\nstop_when = \"x < 0\"\n",
    );
    let (code, stdout, stderr) = motus(&["simulate", &model]);
    let last: Vec<f64> = stdout.lines().last().unwrap().split(',').map(|c| c.parse().unwrap()).collect();
    assert_eq!((code, common::stop_note(&stderr, "x < 0")), (0, Some(last[0])), "{stderr}");
    assert!((last[0] - 1.493_668_400_444_373_2).abs() <= 1e-9, "stopped at {}", last[0]);
    assert!(last[1] < 0.0 && last[1] > -1e-12, "x = {}", last[1]);
    assert!((last[2] + (4.0f64 / 3.0).sqrt()).abs() <= 1e-8, "x' = {}", last[2]);
    // beyond the edge the condition cannot become true: the NaN is reported, named
    let beyond =
        dir.write("beyond.toml", &std::fs::read_to_string(&model).unwrap().replace("x < 0", "x < -1"));
    let (code, _, stderr) = motus(&["simulate", &beyond]);
    assert_ne!(code, 0);
    assert!(stderr.contains("not finite") && stderr.contains("x''"), "{stderr}");
}

/// `--jit`: native code for the right-hand side gives the interpreter's bytes (the same
/// operations in the same order), on every example with initial values; without the `jit`
/// feature it is an error that says how to build it, never a silent fallback.
#[test]
fn cli_jit_gives_the_interpreters_output() {
    for model in ["foucault.toml", "projectile-stokes.toml", "two-charges.toml", "damped-oscillator.toml"] {
        let model = example(model);
        let interpreted = motus(&["simulate", &model, "--t-end", "0.5"]);
        assert_eq!(interpreted.0, 0, "{model}: {}", interpreted.2);
        let native = motus(&["simulate", &model, "--t-end", "0.5", "--jit"]);
        if cfg!(feature = "jit") {
            assert_eq!(native, interpreted, "{model}");
        } else {
            assert_eq!(native.0, 1, "{model}");
            assert!(native.2.contains("--features jit"), "{}", native.2);
        }
    }
}
