//! The closed-form cases of the simulation tests (tests/simulate.rs, tests/simulate_cli.rs):
//! each bundled model with its parameters, initial values and solver settings, and the
//! helpers that compare a run's rows with a closed form (the bound and the error of a row are
//! in tests/simulate.rs's module comment).

// each test crate uses its own subset
#![allow(dead_code)]

use crate::common::example;
use motus::cli::simulate::{Settings, Trajectory, simulate};
use motus::model::{Initial, Model, load, parse_model};
use motus_ode::Method;

pub const RTOL: f64 = 1e-10;
/// The bound on the error of every row.
pub const TOL: f64 = 1e-8;

// ----------------------------------------------------------------------------------------
// helpers

pub fn sym(name: &str) -> motus::expr::Symbol {
    motus::expr::parse(name).ok().and_then(|e| e.as_sym()).unwrap_or_else(|| panic!("`{name}` is not a name"))
}

pub fn load_model(name: &str) -> Model {
    load(example(name)).unwrap_or_else(|e| panic!("{}", e.report()))
}

/// Set a parameter, or else an initial value (`x`, `x'`), as `--set` does.
pub fn set(model: &mut Model, name: &str, value: f64) {
    let s = sym(name);
    if let Some(p) = model.parameters.iter_mut().find(|p| p.symbol == s) {
        p.value = value;
        return;
    }
    match model.initial.iter_mut().find(|q| q.coordinate == s) {
        Some(q) => q.value = value,
        None => model.initial.push(Initial { coordinate: s, value, expression: None, span: None }),
    }
}

/// A parameter's value, or else an initial value.
pub fn get(model: &Model, name: &str) -> f64 {
    let s = sym(name);
    model
        .parameter(s)
        .map(|p| p.value)
        .or_else(|| model.initial_value(s))
        .unwrap_or_else(|| panic!("no parameter or initial value `{name}`"))
}

pub fn settings(t_end: f64, dt: f64, atol: f64) -> Settings {
    Settings {
        t0: 0.0,
        t_end,
        dt: Some(dt),
        method: Method::Dop853,
        rtol: RTOL,
        atol,
        max_steps: 1_000_000,
        max_step: None,
        jit: false,
    }
}

pub fn run((model, settings): &(Model, Settings)) -> Trajectory {
    simulate(model, settings).unwrap_or_else(|e| panic!("{}: {e:#}", model.name))
}

/// The worst error of `column` over every row against `exact(t)` (see the module's comment),
/// asserted to be at most [`TOL`].
pub fn check(tr: &Trajectory, case: &str, column: &str, scale: f64, exact: impl Fn(f64) -> f64) -> f64 {
    let c =
        tr.columns.iter().position(|n| n == column).unwrap_or_else(|| panic!("{case}: no column {column}"));
    let (mut worst, mut at) = (0.0_f64, 0.0);
    for row in &tr.rows {
        let (t, got, want) = (row[0], row[c], exact(row[0]));
        let err = if got == want { 0.0 } else { (got - want).abs() / want.abs().max(scale) };
        // a NaN error counts as the worst
        if err.is_nan() || err > worst {
            (worst, at) = (err, t);
        }
    }
    eprintln!("{case}: {column}: max error {worst:.2e} (at t = {at})");
    assert!(worst <= TOL, "{case}: {column}: error {worst:e} at t = {at} (rows: {})", tr.rows.len());
    worst
}

/// The run reached `t_end` on its grid: `n` intervals, no stop.
pub fn assert_grid(tr: &Trajectory, n: usize) {
    assert_eq!(tr.rows.len(), n + 1, "rows");
    assert_eq!(tr.rows.last().unwrap()[0], tr.settings.t_end);
    assert!(tr.stop.is_none());
}

/// `u - sin(u)` without cancellation (its series for small `u`).
pub fn u_minus_sin(u: f64) -> f64 {
    if u.abs() > 0.5 {
        return u - u.sin();
    }
    // u^3/3! - u^5/5! + ...
    let (mut term, mut sum, mut n) = (u * u * u / 6.0, 0.0_f64, 3.0);
    while term.abs() > 1e-18 * sum.abs().max(f64::MIN_POSITIVE) {
        sum += term;
        term *= -u * u / ((n + 1.0) * (n + 2.0));
        n += 2.0;
    }
    sum
}

/// The root of `f` near `t` by Newton's method, to full f64 precision.
pub fn newton(f: impl Fn(f64) -> f64, df: impl Fn(f64) -> f64, mut t: f64) -> f64 {
    for _ in 0..100 {
        let step = f(t) / df(t);
        t -= step;
        if step.abs() <= 1e-16 * t.abs() {
            break;
        }
    }
    // polish: the float nearest the root (|f| smallest among the neighbours)
    let mut best = t;
    for cand in [t - t.abs() * f64::EPSILON, t + t.abs() * f64::EPSILON] {
        if f(cand).abs() < f(best).abs() {
            best = cand;
        }
    }
    best
}

// ----------------------------------------------------------------------------------------
// the cases: a model with its parameters and initial values, and the solver's settings

/// Example 6.11, falling from rest with Stokes's resistance (nu = c/m = 1/s).
pub fn falling_stokes() -> (Model, Settings) {
    (load_model("falling-stokes.toml"), settings(5.0, 0.025, 1e-12))
}

/// Example 6.12, fired at 50 m/s and 45 degrees, nu = 0.1/s; stopped by `y < 0`.
pub fn projectile_stokes() -> (Model, Settings) {
    (load_model("projectile-stokes.toml"), settings(10.0, 0.05, 1e-12))
}

/// §6.8 with the initial data of (6.75b)-(6.75c): x(0) = R i, x'(0) = v j. R = 1.5 m (the
/// example's R = v/omega = 1 puts the axis on the origin, a = 0; here a = 0.5 m).
pub fn charged_particle() -> (Model, Settings) {
    let mut m = load_model("charged-particle.toml");
    set(&mut m, "R", 1.5);
    let (r, v) = (get(&m, "R"), get(&m, "v"));
    for (name, value) in [("x", r), ("y", 0.0), ("z", 0.0), ("x'", 0.0), ("y'", v), ("z'", 0.0)] {
        set(&mut m, name, value);
    }
    (m, settings(10.0, 0.05, 1e-12))
}

/// §6.9.1, at rest at x = a, omega = 200 rpm; 0.5 s (omega t = 10.5, x/a = 1.8e4).
pub fn slider_rotating() -> (Model, Settings) {
    let m = load_model("slider-rotating.toml");
    assert_eq!((get(&m, "x"), get(&m, "x'")), (get(&m, "a"), 0.0), "(6.76e) starts at rest at x = a");
    (m, settings(0.5, 0.0025, 1e-12))
}

/// §6.9.2 with p = sqrt(k_s/m) = 10/s: eta = omega/p = 0.5, 1 or 2 (omega = 5, 10, 20).
pub fn slider_spring(omega: f64) -> (Model, Settings) {
    let mut m = load_model("slider-spring.toml");
    set(&mut m, "omega", omega);
    assert_eq!((get(&m, "x"), get(&m, "x'")), (get(&m, "a"), 0.0), "(6.77e)");
    let t_end = if omega < 10.0 {
        10.0
    } else if omega == 10.0 {
        2.0
    } else {
        1.0
    };
    (m, settings(t_end, t_end / 200.0, 1e-12))
}

/// §6.11: the free (F0 = 0) damped oscillator, p = 2/s, with damping `c`, from the example's
/// x(0) = 0.1, x'(0) = 0 (curve 2 of Fig. 6.22).
///
/// With zeta = 2.5 the two decay rates are nu -+ q = 0.42/s and 9.6/s: the steps that
/// the slow one allows at rtol = 1e-10 (about 0.7 s) put the fast one at the edge of DOP853's
/// stability region (h lambda = -6.7), where the error estimate no longer bounds the error
/// (measured: 1.1e-9 at the steps, 2.8e-8 in the dense output between them). `max_step`
/// bounds the step for that case (then 2.5e-12).
pub fn damped_free(c: f64, max_step: Option<f64>) -> (Model, Settings) {
    let mut m = load_model("damped-oscillator.toml");
    set(&mut m, "F0", 0.0);
    set(&mut m, "c", c);
    // the critically damped z = (A + B t) e^{-2t} is 4e-9 at t = 10: atol below rtol times that
    let s = Settings { max_step, ..settings(10.0, 0.05, 1e-22) };
    (m, s)
}

/// The heavily damped oscillator pushed through its equilibrium, stopped when it crosses it.
pub fn damped_crossing() -> (Model, Settings) {
    let path = example("damped-oscillator.toml");
    let src = std::fs::read_to_string(&path).unwrap() + "\n[simulate]\nstop_when = \"x < 0\"\n";
    let mut m = parse_model(&path, &src).unwrap_or_else(|e| panic!("{}", e.report()));
    set(&mut m, "F0", 0.0);
    set(&mut m, "c", 10.0);
    set(&mut m, "x", 0.1);
    set(&mut m, "x'", -2.0);
    (m, settings(2.0, 0.01, 1e-12))
}

/// §6.12 (examples/forced-oscillator.toml): x(0) = 0.1, x'(0) = 0.2, p = 2/s, F0 = 1 N,
/// damping `c`, forcing frequency `omega` (xi = 0.75 for 1.5 rad/s).
pub fn forced(c: f64, omega: f64) -> (Model, Settings) {
    let mut m = load_model("forced-oscillator.toml");
    set(&mut m, "c", c);
    set(&mut m, "Omega", omega);
    (m, settings(20.0, 0.1, 1e-12))
}

/// §6.16: free fall from rest at the origin, (Q, R, S) = 0, at the Earth's rate or another.
pub fn earth_fall(omega: f64, t_end: f64) -> (Model, Settings) {
    let mut m = load_model("earth-relative.toml");
    set(&mut m, "Omega", omega);
    for name in ["Q", "R", "S", "x", "y", "z", "x'", "y'", "z'"] {
        set(&mut m, name, 0.0);
    }
    (m, settings(t_end, t_end / 200.0, 1e-30))
}

/// §6.17.3 (examples/foucault-small.toml): released from rest at x0 = 1 m, y = 0.
pub fn foucault_small(omega: f64, t_end: f64, dt: f64) -> (Model, Settings) {
    let mut m = load_model("foucault-small.toml");
    set(&mut m, "Omega", omega);
    (m, settings(t_end, dt, 1e-12))
}

/// Example 6.8 with k = F0/(m0 c) = 1/s, from rest at the origin.
pub fn relativistic() -> (Model, Settings) {
    (load_model("relativistic-constant-force.toml"), settings(5.0, 0.025, 1e-12))
}
