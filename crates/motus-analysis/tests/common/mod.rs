//! Helpers of the chapter tests: models, expressions, comparison, and a fixed-step RK4 that
//! checks each closed form against a numerical solution of the same equations.

#![allow(dead_code)]

use std::collections::BTreeMap;

use motus_analysis::{ClosedForm, System};
use motus_expr::{Assumptions, Expr, Symbol};
use motus_mechanics::{Equation, EquationsOfMotion};

pub fn example(name: &str) -> (motus_model::Model, EquationsOfMotion) {
    let path = format!("{}/../../examples/{name}.toml", env!("CARGO_MANIFEST_DIR"));
    let model = motus_model::load(&path).expect("model loads");
    let eom = motus_model::derive_model(&model).expect("model derives");
    (model, eom)
}

/// The system of a model and its derived equations: the model's time, parameter values,
/// assumptions and `[initial]` values (symbolic where the file writes an expression), as
/// `motus::analysis::system` builds it.
pub fn model_system(model: &motus_model::Model, eom: &EquationsOfMotion) -> System {
    let initial = model
        .initial
        .iter()
        .map(|i| match &i.expression {
            Some(e) => (i.coordinate, e.clone()),
            None => (i.coordinate, motus_analysis::number(i.value)),
        })
        .collect();
    System::from_equations(
        eom,
        model.problem.time,
        model.parameter_values(),
        model.problem.assumptions.clone(),
        initial,
    )
    .expect("system")
}

/// The system of a bundled example.
pub fn system(name: &str) -> System {
    let (model, eom) = example(name);
    model_system(&model, &eom)
}

/// The analysis of a model's derived equations (`motus::analysis::analyze`).
pub fn analyze(
    model: &motus_model::Model,
    eom: &EquationsOfMotion,
    options: &motus_analysis::Options,
) -> Result<motus_analysis::Analysis, motus_analysis::AnalysisError> {
    motus_analysis::analyze_system(&model_system(model, eom), options)
}

pub fn e(s: &str) -> Expr {
    motus_expr::parse(s).expect("test expression parses")
}

pub fn sym(s: &str) -> Symbol {
    let x = e(s);
    x.as_sym().expect("a symbol")
}

/// Equations `q'' = rhs` built by hand.
pub fn hand_built(
    equations: &[(&str, &str)],
    parameters: &[(&str, f64)],
    positive: &[&str],
    initial: &[(&str, &str)],
) -> System {
    let eom = EquationsOfMotion {
        free_coordinates: equations.iter().map(|(q, _)| Symbol::new(q)).collect(),
        equations: equations
            .iter()
            .map(|(q, f)| Equation { coordinate: Symbol::new(q), rhs: e(f) })
            .collect(),
        reactions: Vec::new(),
        components: Vec::new(),
    };
    System::from_equations(
        &eom,
        Symbol::new("t"),
        parameters.iter().map(|(s, v)| (Symbol::new(s), *v)).collect(),
        Assumptions::positive(positive.iter().map(|s| Symbol::new(s))),
        initial.iter().map(|(s, v)| (sym(s), e(v))).collect(),
    )
    .expect("system")
}

/// Set a parameter's value.
pub fn with_value(mut sys: System, name: &str, v: f64) -> System {
    let s = Symbol::new(name);
    match sys.parameters.iter_mut().find(|(p, _)| *p == s) {
        Some(p) => p.1 = v,
        None => sys.parameters.push((s, v)),
    }
    sys
}

/// Deterministic pseudo-random numbers in [lo, hi).
pub struct Lcg(u64);

impl Lcg {
    pub fn new(seed: u64) -> Lcg {
        Lcg(seed)
    }
    pub fn next(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        lo + (hi - lo) * ((self.0 >> 11) as f64 / (1u64 << 53) as f64)
    }
}

/// `a = b`: by the normal form, or else numerically at random points (symbols in `fixed`
/// keep their values, the others are drawn from `[0.5, 2)`). Returns how it was decided.
pub fn same(a: &Expr, b: &Expr, assumptions: &Assumptions, fixed: &[(&str, f64)]) -> &'static str {
    if a.equivalent(b, assumptions) {
        return "exact";
    }
    let mut rng = Lcg::new(7);
    let mut symbols = a.symbols();
    symbols.extend(b.symbols());
    symbols.sort();
    symbols.dedup();
    let mut ok = 0;
    for _ in 0..40 {
        let mut env: BTreeMap<Symbol, f64> = BTreeMap::new();
        for s in &symbols {
            let v = fixed
                .iter()
                .find(|(n, _)| Symbol::new(n) == *s)
                .map(|(_, v)| *v)
                .unwrap_or_else(|| rng.next(0.5, 2.0));
            env.insert(*s, v);
        }
        let look = |s: Symbol| env.get(&s).copied();
        let (Ok(x), Ok(y)) = (a.eval(&look), b.eval(&look)) else { continue };
        assert!((x - y).abs() <= 1e-9 * (1.0 + x.abs().max(y.abs())), "{a} = {x} but {b} = {y} at {env:?}");
        ok += 1;
    }
    assert!(ok >= 5, "too few points where both {a} and {b} are defined");
    "numeric"
}

/// The state `[q…, q'…]` after `steps` RK4 steps to `t_end`, from the system's initial values,
/// with `extra` values for symbols that have none (symbolic initial data).
pub fn rk4(sys: &System, extra: &[(&str, f64)], t_end: f64, steps: usize) -> Vec<f64> {
    let n = sys.coordinates.len();
    let mut env: BTreeMap<Symbol, f64> = sys.parameters.iter().copied().collect();
    for (s, v) in extra {
        env.insert(Symbol::new(s), *v);
    }
    let value =
        |x: &Expr, env: &BTreeMap<Symbol, f64>| x.eval(&|s| env.get(&s).copied()).expect("numeric value");
    let mut y: Vec<f64> = sys.coordinates.iter().map(|q| value(&sys.initial_value(*q), &env)).collect();
    y.extend(sys.coordinates.iter().map(|q| value(&sys.initial_value(q.derivative()), &env)));
    let f = |t: f64, y: &[f64], env: &mut BTreeMap<Symbol, f64>| -> Vec<f64> {
        env.insert(sys.time, t);
        for (i, q) in sys.coordinates.iter().enumerate() {
            env.insert(*q, y[i]);
            env.insert(q.derivative(), y[n + i]);
        }
        let mut d = y[n..].to_vec();
        d.extend(sys.rhs.iter().map(|r| value(r, env)));
        d
    };
    let h = t_end / steps as f64;
    let mut t = 0.0;
    for _ in 0..steps {
        let k1 = f(t, &y, &mut env);
        let y2: Vec<f64> = y.iter().zip(&k1).map(|(a, k)| a + 0.5 * h * k).collect();
        let k2 = f(t + 0.5 * h, &y2, &mut env);
        let y3: Vec<f64> = y.iter().zip(&k2).map(|(a, k)| a + 0.5 * h * k).collect();
        let k3 = f(t + 0.5 * h, &y3, &mut env);
        let y4: Vec<f64> = y.iter().zip(&k3).map(|(a, k)| a + h * k).collect();
        let k4 = f(t + h, &y4, &mut env);
        for i in 0..2 * n {
            y[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
        t += h;
    }
    y
}

/// The closed form at `t` (and its rates), with the system's parameter values and `extra`.
pub fn evaluate(sys: &System, cf: &ClosedForm, extra: &[(&str, f64)], t: f64) -> Vec<f64> {
    let mut env: BTreeMap<Symbol, f64> = sys.parameters.iter().copied().collect();
    for (s, v) in extra {
        env.insert(Symbol::new(s), *v);
    }
    env.insert(sys.time, t);
    let look = |s: Symbol| env.get(&s).copied();
    let mut out: Vec<f64> =
        cf.solutions.iter().map(|(_, x)| x.eval(&look).expect("closed form value")).collect();
    for (_, x) in &cf.solutions {
        out.push(x.diff(sys.time).expect("derivative").eval(&look).expect("rate value"));
    }
    out
}

/// The closed form agrees with RK4 on the same equations at `t_end`.
pub fn agrees_with_rk4(sys: &System, cf: &ClosedForm, extra: &[(&str, f64)], t_end: f64, steps: usize) {
    let numeric = rk4(sys, extra, t_end, steps);
    let exact = evaluate(sys, cf, extra, t_end);
    let scale = exact.iter().chain(&numeric).fold(1.0f64, |m, v| m.max(v.abs()));
    for (i, (a, b)) in exact.iter().zip(&numeric).enumerate() {
        assert!((a - b).abs() <= 1e-6 * scale, "state {i}: closed form {a}, RK4 {b}");
    }
}
