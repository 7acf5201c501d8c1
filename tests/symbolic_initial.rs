//! Symbolic initial values (issue 12, item 5): `[initial] x = "a"`, an expression of the
//! parameters (numbers still accepted). `analyze` keeps it symbolic, so the slider in a
//! rotating slot, (6.76c) `x'' - omega^2*x = 0` started at rest at `x = a`, has the chapter's
//! `x(t) = a*cosh(omega*t)`; `simulate` uses its value at the parameter values, and follows
//! `--set` of a parameter. Bad expressions are diagnostics with file, line, column and hint.

mod common;

use common::temp_dir::TempDir;
use common::{example, motus, p};
use motus::analysis::{Options, analyze};
use motus::cli::simulate::{Settings, simulate};
use motus::expr::{Assumptions, Expr, Symbol};
use motus::model::{Model, derive_model, load, parse_model};
use motus_ode::Method;

fn sym(name: &str) -> Symbol {
    p(name).as_sym().unwrap_or_else(|| panic!("`{name}` is not a name"))
}

/// The slider of examples/slider-rotating.toml with `[initial]` replaced by `initial`.
fn slider(initial: &str) -> String {
    let text = std::fs::read_to_string(example("slider-rotating.toml")).expect("example");
    let head = &text[..text.find("[initial]").expect("[initial]")];
    format!("{head}[initial]\n{initial}\n")
}

/// The initial values given as expressions, by coordinate (numbers left out).
fn initial_expressions(model: &Model) -> Vec<(Symbol, Expr)> {
    model.initial.iter().filter_map(|i| i.expression.clone().map(|e| (i.coordinate, e))).collect()
}

fn settings(t_end: f64) -> Settings {
    Settings {
        t0: 0.0,
        t_end,
        dt: Some(t_end / 100.0),
        method: Method::Dop853,
        rtol: 1e-11,
        atol: 1e-20,
        max_steps: 1_000_000,
        max_step: None,
        jit: false,
    }
}

/// (6.76c) from rest at x = a: `x(t) = a*cosh(omega*t)`, on the command line and in the
/// library (equal by the normal form, and numerically at random points).
#[test]
fn slider_from_x_equal_a_is_a_cosh() {
    let (code, out, err) = motus(&["analyze", &example("slider-rotating.toml")]);
    assert_eq!((code, err.as_str()), (0, ""));
    assert!(out.contains("  x(t) = a*cosh(omega*t)\n"), "{out}");
    let model = load(example("slider-rotating.toml")).unwrap_or_else(|e| panic!("{}", e.report()));
    assert_eq!(initial_expressions(&model), vec![(sym("x"), p("a"))]);
    let eom = derive_model(&model).unwrap_or_else(|e| panic!("{}", e.report()));
    let cf = analyze(&model, &eom, &Options::default()).expect("analysis").closed_form.expect("closed form");
    let got = &cf.solutions[0].1;
    let want = p("a*cosh(omega*t)");
    let positive = Assumptions::positive(["a", "omega"].map(sym));
    assert!(got.equivalent(&want, &positive), "{got}");
    let mut compared = 0;
    for i in 0..20 {
        let (a, w, t) = (0.1 + 0.37 * f64::from(i), 0.3 + 0.53 * f64::from(i % 7), 0.05 * f64::from(i));
        let env = |s: Symbol| match s.name() {
            "a" => Some(a),
            "omega" => Some(w),
            "t" => Some(t),
            _ => None,
        };
        let (g, x) = (got.eval(&env).expect("value"), want.eval(&env).expect("value"));
        assert!((g - x).abs() <= 1e-12 * x.abs().max(1.0), "a = {a}, omega = {w}, t = {t}: {g} vs {x}");
        compared += 1;
    }
    assert_eq!(compared, 20);
}

/// `simulate` starts at the value of `a`, and at the new value when `--set a=…` changes it;
/// the trajectory is `a*cosh(omega*t)` to 1e-8. A `--set x=…` replaces the expression.
#[test]
fn simulate_uses_the_parameter_values() {
    let mut model = load(example("slider-rotating.toml")).unwrap_or_else(|e| panic!("{}", e.report()));
    assert_eq!(model.initial_value(sym("x")), Some(0.17678));
    model.parameters.iter_mut().filter(|q| q.symbol == sym("a")).for_each(|q| q.value = 0.3);
    model.evaluate_initial().expect("finite");
    let tr = simulate(&model, &settings(0.1)).unwrap_or_else(|e| panic!("{e:#}"));
    let x = tr.columns.iter().position(|c| c == "x").expect("x");
    for row in &tr.rows {
        let want = 0.3 * (20.944 * row[0]).cosh();
        assert!((row[x] - want).abs() <= 1e-8 * want, "t = {}: {} vs {want}", row[0], row[x]);
    }
    assert_eq!(tr.rows.len(), 101);
    // the command line: the first row
    let path = example("slider-rotating.toml");
    let first = |args: &[&str]| -> f64 {
        let mut argv = vec!["simulate", path.as_str(), "--t-end", "0.01", "--dt", "0.01"];
        argv.extend(args);
        let (code, csv, err) = motus(&argv);
        assert_eq!(code, 0, "{err}");
        let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
        let col = header.iter().position(|c| *c == "x").unwrap();
        csv.lines().nth(1).unwrap().split(',').nth(col).unwrap().parse().unwrap()
    };
    assert_eq!(first(&[]), 0.17678);
    assert_eq!(first(&["--set", "a=0.25"]), 0.25);
    assert_eq!(first(&["--set", "x=0.5", "--set", "a=0.25"]), 0.5);
    assert_eq!(first(&["--set", "a=0.25", "--set", "x=0.5"]), 0.5);
}

/// Numbers are still numbers; an expression of several parameters is kept as written.
#[test]
fn numbers_and_expressions_together() {
    let model = parse_model("m.toml", &slider("x = 0.25\n\"x'\" = \"a*omega/2\""))
        .unwrap_or_else(|e| panic!("{}", e.report()));
    assert_eq!(initial_expressions(&model), vec![(sym("x'"), p("a*omega/2"))]);
    let v = model.initial_value(sym("x'")).unwrap();
    assert!((v - 0.17678 * 20.944 / 2.0).abs() < 1e-12);
    let eom = derive_model(&model).unwrap_or_else(|e| panic!("{}", e.report()));
    let cf = analyze(&model, &eom, &Options::default()).expect("analysis").closed_form.expect("closed form");
    // x = x0*cosh(omega*t) + (v0/omega)*sinh(omega*t)
    let want = p("1/4*cosh(omega*t) + a/2*sinh(omega*t)");
    assert!(
        cf.solutions[0].1.equivalent(&want, &Assumptions::positive(["a", "omega"].map(sym))),
        "{}",
        cf.solutions[0].1
    );
}

/// Every mistake in an initial expression is a diagnostic at its place in the file, with a
/// hint, and exit code 1; never a panic or a silent value.
#[test]
fn bad_initial_expressions_are_diagnostics() {
    let dir = TempDir::new("symbolic-initial", "diagnostics");
    let cases: [(&str, &[&str]); 7] = [
        (
            "x = \"b\"",
            &["unknown symbol `b` in the initial value of `x`", "m.toml:L1:6", "not declared", "Help:"],
        ),
        (
            "x = \"x + a\"",
            &[
                "unknown symbol `x`",
                "m.toml:L1:6",
                "an expression of the parameters only; `x` is not a parameter",
            ],
        ),
        ("x = \"a\"\n\"x'\" = \"x'*a\"", &["unknown symbol `x'`", "m.toml:L2:9"]),
        ("x = \"t*a\"", &["unknown symbol `t`", "`t` is not a parameter"]),
        (
            "x = \"omega\"",
            &[
                "wrong dimension in the initial value of `x`",
                "is 1/s",
                "the dimension of the coordinate is m",
            ],
        ),
        (
            "x = \"sqrt(-a)\"",
            &["the initial value of `x` has no finite value at the parameter values", "m.toml:L1:5"],
        ),
        ("x = \"a/(a - a)\"", &["division by zero", "m.toml:L1:9"]),
    ];
    for (initial, messages) in cases {
        let path = dir.write("m.toml", &slider(initial));
        // the lines of the first and second initial values (`slider("")` ends in the empty
        // line where the first goes)
        let line = slider("").lines().count();
        for command in ["analyze", "simulate", "derive"] {
            let (code, out, err) = motus(&[command, &path]);
            assert_eq!(code, 1, "{command} {initial}: {out}");
            for m in messages {
                let m = m.replace("L1", &line.to_string()).replace("L2", &(line + 1).to_string());
                let m = m.as_str();
                assert!(err.contains(m), "{command} {initial}: `{m}` missing in\n{err}");
            }
        }
    }
    // a rate's dimension is that of the coordinate over time
    let path = dir.write("m.toml", &slider("x = \"a\"\n\"x'\" = \"a\""));
    let (code, _, err) = motus(&["analyze", &path]);
    assert_eq!(code, 1);
    assert!(err.contains("the dimension of the rate is m/s"), "{err}");
    // `--set` of a parameter that leaves the expression without a value
    let path = dir.write("m.toml", &slider("x = \"a*sqrt(1/2 - W/(m*omega^2*a))\"\n\"x'\" = 0.0"));
    let (code, _, err) = motus(&["simulate", &path, "--t-end", "0.01"]);
    assert_eq!(code, 0, "{err}");
    let (code, _, err) = motus(&["simulate", &path, "--set", "W=1000"]);
    assert_eq!(code, 1);
    assert!(err.contains("the initial value of `x` has no finite value with W = 1000"), "{err}");
}

/// The analysis uses the expression, the simulation its value: the closed form evaluated at
/// the parameter values matches the trajectory (a second model: the damped oscillator from
/// `x = "F0/k_s"`, `x' = "-c*F0/(k_s*m)"`).
#[test]
fn analysis_and_simulation_agree_on_a_symbolic_start() {
    let text = std::fs::read_to_string(example("damped-oscillator.toml")).expect("example");
    let head = &text[..text.find("[initial]").expect("[initial]")];
    let model =
        parse_model("d.toml", &format!("{head}[initial]\nx = \"F0/k_s\"\n\"x'\" = \"-c*F0/(k_s*m)\"\n"))
            .unwrap_or_else(|e| panic!("{}", e.report()));
    let eom = derive_model(&model).unwrap_or_else(|e| panic!("{}", e.report()));
    let cf = analyze(&model, &eom, &Options::default()).expect("analysis").closed_form.expect("closed form");
    let named = cf.named.expect("named form");
    let a = named.definitions.iter().find(|d| d.name == sym("A")).expect("A");
    assert!(a.value.contains(sym("F0")) && a.value.contains(sym("k_s")), "A = {}", a.value);
    let tr = simulate(&model, &settings(10.0)).unwrap_or_else(|e| panic!("{e:#}"));
    let x = tr.columns.iter().position(|c| c == "x").expect("x");
    let form: Expr = cf.solutions[0].1.clone();
    let values = |s: Symbol| {
        if s == sym("t") { None } else { model.parameter(s).map(|p| p.value) }
    };
    for row in &tr.rows {
        let want = form.eval(&|s| if s == sym("t") { Some(row[0]) } else { values(s) }).expect("value");
        assert!((row[x] - want).abs() <= 1e-8, "t = {}: {} vs {want}", row[0], row[x]);
    }
    assert_eq!(tr.rows.len(), 101);
}
