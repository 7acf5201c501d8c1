//! `motus analyze`: the command line over motus-analysis (whose own tests reproduce the
//! chapter's §6.9.2, §6.11, §6.12, §6.14, §6.16, §6.17 results in detail).

mod common;
use common::{bundled_models, example, motus, p};

/// §6.14.1: the pendulum rests at phi = 2*n*pi (infinitesimally stable) and pi + 2*n*pi
/// (unstable); the JSON has the keys.
#[test]
fn pendulum_equilibria_json() {
    let (code, out, err) = motus(&["analyze", &example("pendulum-cylindrical.toml"), "--format", "json"]);
    assert_eq!((code, err.as_str()), (0, ""));
    let v: serde_json::Value = serde_json::from_str(&out).expect("json");
    let mut keys: Vec<&str> = v.as_object().unwrap().keys().map(String::as_str).collect();
    keys.sort_by_key(|k| out.find(&format!("\"{k}\"")));
    assert_eq!(
        keys,
        ["equilibria", "closed_form", "named", "response", "first_integral", "notes"],
        "the keys, in this order"
    );
    let eq = v["equilibria"].as_array().unwrap();
    let classes: Vec<(&str, &str)> =
        eq.iter().map(|e| (e["values"]["phi"].as_str().unwrap(), e["class"].as_str().unwrap())).collect();
    assert_eq!(classes, [("2*pi*n", "infinitesimally stable"), ("pi + 2*pi*n", "unstable")]);
    assert_eq!(eq[0]["beta"].as_str(), Some("g/l"));
    assert!(v["closed_form"].is_null());
}

/// §6.14.2: the spring-held slider is stable iff omega < p, p^2 = k/m; the text output says so.
#[test]
fn slider_stability_condition_text() {
    let (code, out, err) = motus(&["analyze", &example("slider-spring.toml")]);
    assert_eq!((code, err.as_str()), (0, ""));
    assert!(
        out.contains(
            "class: infinitesimally stable when k_s/m - omega^2 > 0; unstable when k_s/m - omega^2 < 0"
        ),
        "{out}"
    );
    // with the table turning faster than p the same equilibrium is unstable
    let (code, out, _) = motus(&["analyze", &example("slider-spring.toml"), "--set", "omega=2*sqrt(k_s/m)"]);
    assert_eq!(code, 0);
    assert!(out.contains("class: unstable"), "{out}");
}

#[test]
fn bad_arguments_are_reported() {
    let model = example("pendulum-cylindrical.toml");
    for (args, message) in [
        (vec!["--range", "phi=3:1"], "the range must be finite with A < B"),
        (vec!["--range", "psi=0:1"], "`psi` is not a free coordinate (they are phi)"),
        (vec!["--range", "phi"], "expected Q=A:B"),
        (vec!["--set", "gg=1"], "`gg` is not a parameter of the model"),
    ] {
        let mut argv = vec!["analyze", model.as_str()];
        argv.extend(args);
        let (code, _, err) = motus(&argv);
        assert_eq!(code, 1, "{argv:?}");
        assert!(err.contains(message), "{argv:?}: {err}");
    }
}

/// Every bundled model is analysed without a panic: prescribed motion (no free coordinate),
/// time-dependent, nonlinear and four-coordinate models included.
#[test]
fn every_model_is_analysed() {
    for path in bundled_models() {
        let path = path.display().to_string();
        let (code, out, err) = motus(&["analyze", &path]);
        assert_eq!((code, err.as_str()), (0, ""), "{path}");
        assert!(out.starts_with("equilibria:"), "{path}: {out}");
    }
    let (_, out, _) = motus(&["analyze", &example("rocket-sled.toml")]);
    assert!(out.contains("no free coordinate: the motion is prescribed"), "{out}");
}

// ----------------------------------------------------------------------------------------
// closed forms against the numerical solution of the same model

/// `motus analyze`'s closed form of every coordinate against `motus simulate` of the same
/// model with the same `--set` values, at every output row: the error
/// `|numerical - closed form| / max over the run of |closed form|` is at most 1e-8 (DOP853 at
/// rtol 1e-11). Returns the closed forms for further checks.
fn closed_form_agrees_with_simulation(
    model: &str,
    sets: &[(&str, f64)],
    t_end: f64,
) -> Vec<(String, String)> {
    let path = example(model);
    let set_args: Vec<String> = sets.iter().map(|(k, v)| format!("{k}={v}")).collect();
    let mut analyze = vec!["analyze", path.as_str(), "--format", "json"];
    for s in &set_args {
        analyze.extend(["--set", s.as_str()]);
    }
    let (code, out, err) = motus(&analyze);
    assert_eq!((code, err.as_str()), (0, ""), "{model} {sets:?}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("json");
    let closed = v["closed_form"].as_object().unwrap_or_else(|| panic!("{model} {sets:?}: no closed form"));
    let forms: Vec<(String, String)> =
        closed.iter().map(|(q, e)| (q.clone(), e.as_str().expect("an expression").to_owned())).collect();
    let t_end = t_end.to_string();
    let dt = (t_end.parse::<f64>().unwrap() / 100.0).to_string();
    let mut simulate =
        vec!["simulate", path.as_str(), "--t-end", &t_end, "--dt", &dt, "--rtol", "1e-11", "--atol", "1e-20"];
    for s in &set_args {
        simulate.extend(["--set", s.as_str()]);
    }
    let (code, csv, err) = motus(&simulate);
    assert_eq!(code, 0, "{model} {sets:?}: {err}");
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().expect("a header").split(',').collect();
    let rows: Vec<Vec<f64>> =
        lines.map(|l| l.split(',').map(|x| x.parse().expect("a number")).collect()).collect();
    assert_eq!(rows.len(), 101, "{model}: the whole run, no stop");
    let mut values: Vec<(motus::expr::Symbol, f64)> =
        motus::model::load(&path).unwrap_or_else(|e| panic!("{}", e.report())).parameter_values();
    for (k, x) in sets {
        let s = p(k).as_sym().unwrap();
        values.iter_mut().filter(|(q, _)| *q == s).for_each(|(_, v)| *v = *x);
    }
    let t = p("t").as_sym().unwrap();
    for (q, text) in &forms {
        let column = header.iter().position(|c| c == q).unwrap_or_else(|| panic!("no column {q}"));
        let form = p(text);
        let at = |time: f64| {
            form.eval(&|s| {
                if s == t { Some(time) } else { values.iter().find(|(n, _)| *n == s).map(|(_, v)| *v) }
            })
            .unwrap_or_else(|e| panic!("{model}: {q}(t) = {text}: {e:?}"))
        };
        let exact: Vec<f64> = rows.iter().map(|r| at(r[0])).collect();
        let scale = exact.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        assert!(scale > 0.0 || exact.iter().all(|x| *x == 0.0));
        for (row, x) in rows.iter().zip(&exact) {
            let err = (row[column] - x).abs() / scale.max(f64::MIN_POSITIVE);
            assert!(
                err <= 1e-8,
                "{model} {sets:?}: {q}({}) = {} numerically, {x} by {text}: error {err:.2e}",
                row[0],
                row[column]
            );
        }
    }
    forms
}

/// Every bundled model with a closed form, at its own parameter values. Earth-relative motion
/// is checked with a faster turning (Omega = 0.05): at the Earth's 7.3e-5 rad/s its closed
/// form's terms of size g/Omega^2 cancel to the centimetre deflections, beyond f64 to
/// evaluate (tests/simulate.rs checks (6.112g–i) in a cancellation-free form).
#[test]
fn every_closed_form_agrees_with_the_simulation() {
    let mut with_closed_form = Vec::new();
    for path in bundled_models() {
        let path = path.display().to_string();
        let (_, out, _) = motus(&["analyze", &path, "--format", "json"]);
        let v: serde_json::Value = serde_json::from_str(&out).expect("json");
        if v["closed_form"].is_null() {
            continue;
        }
        let name = path.trim_start_matches("examples/").to_owned();
        let sets: &[(&str, f64)] = if name == "earth-relative.toml" { &[("Omega", 0.05)] } else { &[] };
        closed_form_agrees_with_simulation(&name, sets, 2.0);
        with_closed_form.push(name);
    }
    assert_eq!(
        with_closed_form,
        [
            "charged-particle.toml",
            "damped-oscillator.toml",
            "earth-relative.toml",
            "falling-stokes.toml",
            "forced-oscillator.toml",
            "foucault-small.toml",
            "projectile-stokes.toml",
            "relativistic-tube.toml",
            "ship-gun.toml",
            "slider-rotating.toml",
            "slider-spring.toml",
            "time-force.toml"
        ]
    );
}

/// §6.9.2's three cases, (6.77j) η < 1 (oscillation about x_E), (6.77k) η = 1 (x grows like
/// t²), (6.77m) η > 1 (hyperbolic), and §6.11's three damping cases of the free oscillator
/// (under-, critically, over-damped: a decaying oscillation, (A + B t) e^(-pt), two decaying
/// exponentials; p = 2, ζ = c/4), and the undamped resonance Ω = p with
/// its secular term: each closed form against the simulation of the same model.
#[test]
fn closed_form_cases_agree_with_the_simulation() {
    // slider: p = sqrt(k_s/m) = 10 rad/s, eta = omega/p
    for (omega, shape) in [(5.0, "cos("), (10.0, "t^2"), (15.0, "cosh(")] {
        let forms = closed_form_agrees_with_simulation("slider-spring.toml", &[("omega", omega)], 1.0);
        assert!(forms[0].1.contains(shape), "omega = {omega}: {}", forms[0].1);
    }
    // free oscillator (F0 = 0): zeta = c/(2*sqrt(k_s*m)) = 0.1, 1, 1.5
    for (c, shape) in [(0.4, "cos("), (4.0, "(t/"), (6.0, "exp(t*(sqrt(")] {
        let forms =
            closed_form_agrees_with_simulation("damped-oscillator.toml", &[("F0", 0.0), ("c", c)], 5.0);
        assert!(forms[0].1.contains(shape) && forms[0].1.contains("exp("), "c = {c}: {}", forms[0].1);
    }
    // resonance of the undamped forced oscillator: Omega = p = 2, the amplitude grows like t
    let forms = closed_form_agrees_with_simulation("forced-oscillator.toml", &[("Omega", 2.0)], 20.0);
    assert!(forms[0].1.contains("t*cos(") || forms[0].1.contains("t*sin("), "{}", forms[0].1);
}
