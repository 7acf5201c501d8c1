//! Closed forms in the chapter's named quantities (issue 12, item 4): `motus analyze` writes
//! the damped oscillator as (6.86f) `x = exp(-zeta*p*t)*(A*cos(p_d*t) + B*sin(p_d*t))`
//! (critically damped (6.86n) `(A + B*t)*exp(-p*t)`, heavily damped (6.86l)
//! `exp(-zeta*p*t)*(A*exp(q*t) + B*exp(-q*t))`, undamped (6.92a) `A*cos(p*t) + B*sin(p*t)`),
//! the forced one with the steady state (6.95a) `H*sin(Omega*t - lambda)`, and Foucault's
//! small oscillations (6.113o) with `omega = Omega*sin(lambda)` (6.113f) and `omega_s`, the
//! chapter's `omega* = sqrt(omega^2 + p^2)` (6.113j), each with a `where:` list. A name the
//! model already uses gets a suffix (`p_1`).
//!
//! The oracle of every form is independent of the analysis: the named form with its
//! where-list substituted, evaluated at the grid times, against a numeric solve of the same
//! model by the simulator's library path (DOP853, rtol 1e-11), to 1e-8 of the largest value.

mod common;

use common::{example, motus, p};
use motus::analysis::{Options, analyze};
use motus::cli::simulate::{Settings, simulate};
use motus::expr::{Expr, Symbol};
use motus::model::{Model, derive_model, load};
use motus_ode::Method;

fn sym(name: &str) -> Symbol {
    p(name).as_sym().unwrap_or_else(|| panic!("`{name}` is not a name"))
}

fn load_with(path: &str, sets: &[(&str, f64)]) -> Model {
    let mut model = load(path).unwrap_or_else(|e| panic!("{}", e.report()));
    for (name, v) in sets {
        let s = sym(name);
        let slot = model.parameters.iter_mut().find(|q| q.symbol == s).unwrap_or_else(|| panic!("no {name}"));
        slot.value = *v;
    }
    model.evaluate_initial().unwrap_or_else(|q| panic!("no initial value of {q}"));
    model
}

/// A named form: the solutions as printed, the where-list's names, the solutions expanded.
type NamedForm = (Vec<(Symbol, String)>, Vec<String>, Vec<(Symbol, Expr)>);

/// The named form of `model`'s analysis.
fn named(model: &Model) -> NamedForm {
    named_with(model, &[])
}

/// The same, with parameters replaced by expressions before the analysis (`--set`).
fn named_with(model: &Model, set: &[(&str, &str)]) -> NamedForm {
    let eom = derive_model(model).unwrap_or_else(|e| panic!("{}", e.report()));
    let options = Options { set: set.iter().map(|(s, e)| (sym(s), p(e))).collect(), ..Options::default() };
    let analysis = analyze(model, &eom, &options).expect("analysis");
    let cf = analysis.closed_form.unwrap_or_else(|| panic!("{}: no closed form", model.name));
    let named = cf.named.unwrap_or_else(|| panic!("{}: no named form", model.name));
    let names = named.definitions.iter().map(|d| d.name.to_string()).collect();
    (named.solutions.clone(), names, named.expanded())
}

/// The expanded named form against the numeric solution, every grid point; returns the
/// number of points compared.
fn agrees_with_simulation(model: &Model, forms: &[(Symbol, Expr)], t_end: f64) -> usize {
    let settings = Settings {
        t0: 0.0,
        t_end,
        dt: Some(t_end / 200.0),
        method: Method::Dop853,
        rtol: 1e-11,
        atol: 1e-20,
        max_steps: 1_000_000,
        max_step: None,
        jit: false,
    };
    let tr = simulate(model, &settings).unwrap_or_else(|e| panic!("{}: {e:#}", model.name));
    let t = sym("t");
    let mut compared = 0;
    for (q, form) in forms {
        assert!(!form.symbols().iter().any(|s| model.initial.iter().any(|i| i.coordinate == *s)));
        let column = tr.columns.iter().position(|c| *c == q.to_string()).expect("column");
        let at = |time: f64| {
            form.eval(&|s| {
                if s == t { Some(time) } else { model.parameter(s).map(|p| p.value) }
            })
            .unwrap_or_else(|e| panic!("{}: {q}(t) = {form}: {e:?}", model.name))
        };
        let exact: Vec<f64> = tr.rows.iter().map(|r| at(r[0])).collect();
        let scale = exact.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        assert!(scale > 0.0, "{}: {q} is identically zero", model.name);
        for (row, x) in tr.rows.iter().zip(&exact) {
            let err = (row[column] - x).abs() / scale;
            assert!(
                err <= 1e-8,
                "{}: {q}({}) = {} numerically, {x} named: {err:.2e}",
                model.name,
                row[0],
                row[column]
            );
            compared += 1;
        }
    }
    compared
}

fn names(list: &[&str]) -> Vec<String> {
    list.iter().map(|s| (*s).to_owned()).collect()
}

/// (6.86f) with the steady state of a cosine forcing: the text output, and its numbers.
#[test]
fn damped_oscillator_is_written_with_p_zeta_p_d_a_b() {
    let (code, out, err) = motus(&["analyze", &example("damped-oscillator.toml")]);
    assert_eq!((code, err.as_str()), (0, ""));
    assert!(
        out.contains(
            "  x(t) = exp(-zeta*p*t)*(A*cos(p_d*t) + B*sin(p_d*t)) + H*cos(w*t - lambda)\n  where:\n"
        ),
        "{out}"
    );
    for line in [
        "    p = sqrt(k_s)/sqrt(m)    # natural circular frequency, (6.84)",
        "    zeta = c/(2*m*p)    # viscous damping ratio, (6.85)",
        "    p_d = p*sqrt(1 - zeta^2)    # damped circular frequency, (6.86e)",
        "    lambda = atan2(2*p*w*zeta, p^2 - w^2)    # phase lag of the steady state, (6.95b)",
    ] {
        assert!(out.contains(line), "{line}\n{out}");
    }
    let model = load_with(&example("damped-oscillator.toml"), &[]);
    let (_, list, forms) = named(&model);
    assert_eq!(list, names(&["p", "zeta", "p_d", "H", "lambda", "A", "B"]));
    assert_eq!(agrees_with_simulation(&model, &forms, 20.0), 201);
}

/// (6.88) with a sine forcing: the steady state (6.95a) `H*sin(Omega*t - lambda)`; undamped
/// (c = 0) by value, so with the damped form's names.
#[test]
fn forced_oscillator_has_h_and_lambda() {
    let model = load_with(&example("forced-oscillator.toml"), &[]);
    let (solutions, list, forms) = named(&model);
    assert_eq!(solutions[0].1, "exp(-zeta*p*t)*(A*cos(p_d*t) + B*sin(p_d*t)) + H*sin(Omega*t - lambda)");
    assert_eq!(list, names(&["p", "zeta", "p_d", "H", "lambda", "A", "B"]));
    assert_eq!(agrees_with_simulation(&model, &forms, 20.0), 201);
    // lightly damped
    let model = load_with(&example("forced-oscillator.toml"), &[("c", 0.7)]);
    let (_, _, forms) = named(&model);
    assert_eq!(agrees_with_simulation(&model, &forms, 20.0), 201);
}

/// The three cases of (6.86c) by the values of `c` (k_s = 4, m = 1: critical at c = 4), and
/// the undamped one (`c` set to 0 before the analysis): the forms, and each against the
/// simulation.
#[test]
fn every_damping_case_has_its_named_form() {
    let cases: [(f64, &str, &[&str]); 4] = [
        (
            0.4,
            "exp(-zeta*p*t)*(A*cos(p_d*t) + B*sin(p_d*t)) + H*cos(w*t - lambda)",
            &["p", "zeta", "p_d", "H", "lambda", "A", "B"],
        ),
        (4.0, "(A + B*t)*exp(-p*t) + H*cos(w*t - lambda)", &["p", "zeta", "H", "lambda", "A", "B"]),
        (
            7.0,
            "exp(-zeta*p*t)*(A*exp(q*t) + B*exp(-q*t)) + H*cos(w*t - lambda)",
            &["p", "zeta", "q", "H", "lambda", "A", "B"],
        ),
        // x'(0) = 0 and no sine in the steady state: B = 0, and the term is left out
        (0.0, "A*cos(p*t) + H*cos(w*t)", &["p", "H", "A"]),
    ];
    let mut compared = 0;
    for (c, form, list) in cases {
        let model = load_with(&example("damped-oscillator.toml"), &[("c", c)]);
        let set: &[(&str, &str)] = if c == 0.0 { &[("c", "0")] } else { &[] };
        let (solutions, got, forms) = named_with(&model, set);
        assert_eq!(solutions[0].1, form, "c = {c}");
        assert_eq!(got, names(list), "c = {c}");
        compared += agrees_with_simulation(&model, &forms, 10.0);
    }
    assert_eq!(compared, 4 * 201);
}

/// (6.113o): Foucault's pendulum released from rest at `x = x0` (a symbolic initial value),
/// `x0*(cos(omega*t)*cos(omega_s*t) + (omega/omega_s)*sin(omega*t)*sin(omega_s*t))`, in
/// `omega`, `omega_s` and `p`.
#[test]
fn foucault_small_oscillations_are_written_with_omega_and_omega_star() {
    let (code, out, err) = motus(&["analyze", &example("foucault-small.toml")]);
    assert_eq!((code, err.as_str()), (0, ""));
    for line in [
        "  x(t) = x0*cos(omega*t)*cos(omega_s*t) + (omega*x0/omega_s)*sin(omega*t)*sin(omega_s*t)",
        "  y(t) = (omega*x0/omega_s)*cos(omega*t)*sin(omega_s*t) - x0*sin(omega*t)*cos(omega_s*t)",
        "    p = sqrt(g)/sqrt(l)    # circular frequency of the pendulum, (6.113f)",
        "    omega = Omega*sin(lambda)",
        "    omega_s = sqrt(omega^2 + p^2)    # omega*, (6.113j)",
    ] {
        assert!(out.contains(line), "{line}\n{out}");
    }
    let model = load_with(&example("foucault-small.toml"), &[]);
    let (_, _, forms) = named(&model);
    assert_eq!(agrees_with_simulation(&model, &forms, 60.0), 2 * 201);
    // a larger rotation rate and latitude, so that omega matters over the run
    let model = load_with(&example("foucault-small.toml"), &[("Omega", 0.05), ("lambda", -0.6)]);
    let (_, _, forms) = named(&model);
    assert_eq!(agrees_with_simulation(&model, &forms, 60.0), 2 * 201);
}

/// A model whose parameters are called `p`, `zeta`, `H`, `lambda`, `A`, `Omega`: motus's names
/// get the suffix `_1`, the model's keep their meaning (and its initial values are
/// expressions of them).
#[test]
fn names_never_clash_with_the_models_parameters() {
    let path = "tests/data/named/clashing-oscillator.toml";
    let model = load_with(path, &[]);
    let (solutions, list, forms) = named(&model);
    assert_eq!(
        solutions[0].1,
        "exp(-zeta_1*p_1*t)*(A_1*cos(p_d*t) + B*sin(p_d*t)) + H_1*sin(Omega*t - lambda_1)"
    );
    assert_eq!(list, names(&["p_1", "zeta_1", "p_d", "H_1", "lambda_1", "A_1", "B"]));
    for n in &list {
        assert!(!model.parameter_values().iter().any(|(q, _)| q.to_string() == *n), "{n} is a parameter");
    }
    assert_eq!(agrees_with_simulation(&model, &forms, 10.0), 201);
}

/// `--format json` carries the named form and its where-list, in order.
#[test]
fn json_has_the_where_list() {
    let (code, out, err) = motus(&["analyze", &example("damped-oscillator.toml"), "--format", "json"]);
    assert_eq!((code, err.as_str()), (0, ""));
    let v: serde_json::Value = serde_json::from_str(&out).expect("json");
    let named = &v["named"];
    assert_eq!(
        named["solutions"]["x"].as_str(),
        Some("exp(-zeta*p*t)*(A*cos(p_d*t) + B*sin(p_d*t)) + H*cos(w*t - lambda)")
    );
    let list = named["where"].as_array().expect("where");
    let got: Vec<(&str, &str)> =
        list.iter().map(|d| (d["name"].as_str().unwrap(), d["value"].as_str().unwrap())).collect();
    assert_eq!(got[0], ("p", "sqrt(k_s)/sqrt(m)"));
    assert_eq!(got[1], ("zeta", "c/(2*m*p)"));
    assert_eq!(got[2], ("p_d", "p*sqrt(1 - zeta^2)"));
    assert_eq!(got.len(), 7);
    assert!(list.iter().all(|d| !d["about"].as_str().unwrap().is_empty()));
    // a model with no such form has none
    let (_, out, _) = motus(&["analyze", &example("slider-rotating.toml"), "--format", "json"]);
    let v: serde_json::Value = serde_json::from_str(&out).expect("json");
    assert!(v["named"].is_null());
}

/// A sine, a cosine and a constant force: `H*cos(w*t - lambda - phi)` with the phase `phi` of
/// the forcing, and the static offset `F2/k_s`; against the simulation.
#[test]
fn mixed_forcing_has_a_phase_and_an_offset() {
    let model = load_with("tests/data/named/mixed-forcing.toml", &[]);
    let (solutions, list, forms) = named(&model);
    assert_eq!(
        solutions[0].1,
        "exp(-zeta*p*t)*(A*cos(p_d*t) + B*sin(p_d*t)) + H*cos(w*t - lambda - phi) + F2/k_s"
    );
    assert_eq!(list, names(&["p", "zeta", "p_d", "H", "lambda", "phi", "A", "B"]));
    assert_eq!(agrees_with_simulation(&model, &forms, 15.0), 201);
}

/// The forced response (§6.12) is written in the same names as the closed form: the
/// chapter's, suffixed where the model uses them, and its steady state (6.95a) in them.
#[test]
fn forced_response_uses_the_same_names() {
    let (code, out, err) = motus(&["analyze", &example("forced-oscillator.toml")]);
    assert_eq!((code, err.as_str()), (0, ""));
    assert!(out.contains("  forcing frequency Omega, amplitude Q = F0/m\n"), "{out}");
    assert!(out.contains("  steady state: H*sin(Omega*t - lambda) = "), "{out}");
    let (code, out, err) = motus(&["analyze", "tests/data/named/clashing-oscillator.toml"]);
    assert_eq!((code, err.as_str()), (0, ""));
    for line in [
        "  natural frequency p_1 = sqrt(p)/sqrt(m)\n",
        "  damping ratio zeta_1 = zeta/(2*sqrt(m*p))\n",
        "  amplitude H_1 = H/sqrt(",
        "  phase lag lambda_1 = atan2(Omega*zeta/m, p/m - Omega^2)\n",
        "  steady state: H_1*sin(Omega*t - lambda_1) = ",
    ] {
        assert!(out.contains(line), "{line}\n{out}");
    }
    // the JSON's steady state in names
    let (_, out, _) = motus(&["analyze", &example("damped-oscillator.toml"), "--format", "json"]);
    let v: serde_json::Value = serde_json::from_str(&out).expect("json");
    assert_eq!(v["response"]["steady_state_named"].as_str(), Some("H*cos(w*t - lambda)"));
}

/// A model with parameters `alpha` and `beta`: the linearisation's alpha, beta of (6.102)
/// are printed `alpha_1`, `beta_1`; the free motion (6.86f) from x = x0 at rest.
#[test]
fn alpha_and_beta_of_the_linearisation_do_not_clash() {
    let path = "tests/data/named/alpha-beta.toml";
    let (code, out, err) = motus(&["analyze", path]);
    assert_eq!((code, err.as_str()), (0, ""));
    assert!(out.contains("    alpha_1 = alpha/m, beta_1 = beta/m\n"), "{out}");
    assert!(out.contains("  x(t) = exp(-zeta*p*t)*(A*cos(p_d*t) + B*sin(p_d*t))\n"), "{out}");
    assert!(out.contains("    A = x0    #"), "{out}");
    assert!(out.contains("    B = A*p*zeta/p_d    #"), "{out}");
    let model = load_with(path, &[]);
    let (_, _, forms) = named(&model);
    assert_eq!(agrees_with_simulation(&model, &forms, 10.0), 201);
}
