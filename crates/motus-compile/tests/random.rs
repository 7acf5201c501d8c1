//! Random expressions: the interpreter agrees with `motus_expr`'s evaluation of the tree, and
//! (feature `jit`) native code agrees with the interpreter bit for bit.

use motus_compile::{CompileError, Inputs, Tape};
use motus_expr::strategy::arb_expr;
use motus_expr::{Expr, Symbol};
use std::sync::atomic::{AtomicUsize, Ordering::Relaxed};

use proptest::prelude::*;
use proptest::test_runner::TestRunner;

/// The symbols of `arb_expr` (`x`, `y`, `z`, `a`, `x'`) as inputs: `x, x', y, z` states, `a`
/// a parameter.
fn inputs() -> Inputs {
    let s = Symbol::new;
    Inputs::new(s("t"), vec![s("x"), Symbol::with_order("x", 1), s("y"), s("z")], vec![s("a")])
}

fn env(y: [f64; 4], a: f64) -> impl Fn(Symbol) -> Option<f64> {
    move |s: Symbol| match (s.name(), s.order()) {
        ("x", 0) => Some(y[0]),
        ("x", 1) => Some(y[1]),
        ("y", 0) => Some(y[2]),
        ("z", 0) => Some(y[3]),
        ("a", 0) => Some(a),
        ("t", 0) => Some(0.0),
        _ => None,
    }
}

fn point() -> impl Strategy<Value = ([f64; 4], f64)> {
    (prop::array::uniform4(-3.0f64..3.0), -3.0f64..3.0)
}

/// Where the tree evaluates, the tape gives the same value up to a few times the tree's own
/// rounding-error bound (the two evaluate in different but equally exact ways: `a/b` against
/// `a*b^-1`, `x*x*x` against `powi`). Run as `proptest!` would (seeds saved in
/// random.proptest-regressions), counting the values compared and skipped: at least 60% must be
/// compared.
#[test]
fn interpreter_agrees_with_eval() {
    let (compared, skipped) = (AtomicUsize::new(0), AtomicUsize::new(0));
    let config = ProptestConfig { cases: 768, source_file: Some(file!()), ..ProptestConfig::default() };
    let strategy = (prop::collection::vec(arb_expr(), 1..6), prop::collection::vec(point(), 4));
    let result = TestRunner::new(config).run(&strategy, |(exprs, points)| {
        let tape = match Tape::compile(&exprs, &inputs()) {
            Ok(tape) => tape,
            // a constant beyond f64 (a random rational of 300 digits): `eval` has no value for
            // it either, so nothing to compare (random.proptest-regressions keeps one)
            Err(CompileError::OutOfRange(_)) => {
                skipped.fetch_add(exprs.len() * points.len(), Relaxed);
                return Ok(());
            }
            Err(e) => panic!("{e}"),
        };
        let mut out = vec![0.0; exprs.len()];
        for (y, a) in points {
            tape.eval(0.0, &y, &[a], &mut out);
            let env = env(y, a);
            for (e, got) in exprs.iter().zip(&out) {
                // the tree has no value (or no bound) here: nothing to compare the tape with
                let Ok((v, err)) = e.eval_with_error(&env) else {
                    skipped.fetch_add(1, Relaxed);
                    continue;
                };
                let tolerance = 16.0 * err + 8.0 * f64::EPSILON * v.abs() + 1e-300;
                prop_assert!(
                    (got - v).abs() <= tolerance,
                    "{e} at {y:?}, a = {a}: tape {got}, eval {v} ± {err}\n{tape}"
                );
                compared.fetch_add(1, Relaxed);
            }
        }
        Ok(())
    });
    if let Err(e) = result {
        panic!("{e}");
    }
    let (c, s) = (compared.load(Relaxed), skipped.load(Relaxed));
    eprintln!("interpreter against eval: {} values, {c} compared, {s} skipped (undefined)", c + s);
    assert!(c * 10 >= (c + s) * 6, "only {c} of {} values compared", c + s);
}

/// Random expressions on one tape (sharing subexpressions across outputs), at points where
/// they may be undefined too: the same bits, or NaN for NaN. Run as `proptest!` would (seeds
/// saved in random.proptest-regressions), counting the tapes compared and skipped: at least
/// 60% must be compared.
#[cfg(feature = "jit")]
#[test]
fn jit_agrees_with_interpreter() {
    let (compared, skipped) = (AtomicUsize::new(0), AtomicUsize::new(0));
    let config = ProptestConfig { cases: 128, source_file: Some(file!()), ..ProptestConfig::default() };
    let strategy = (prop::collection::vec(arb_expr(), 1..8), prop::collection::vec(point(), 8));
    let result = TestRunner::new(config).run(&strategy, |(exprs, points)| {
        let tape = match Tape::compile(&exprs, &inputs()) {
            Ok(tape) => tape,
            // a constant beyond f64 (a random rational of 300 digits) has no tape to compare
            Err(CompileError::OutOfRange(_)) => {
                skipped.fetch_add(1, Relaxed);
                return Ok(());
            }
            Err(e) => panic!("{e}"),
        };
        let jit = tape.jit().expect("native code");
        // the prelude and the body apart, the prelude run when the parameters change
        let mut bound = tape.jit().expect("native code").bind(&[0.0]).expect("one parameter");
        let n = exprs.len();
        let (mut a, mut b, mut c) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        for (y, p) in points {
            tape.eval(0.0, &y, &[p], &mut a);
            jit.eval(0.0, &y, &[p], &mut b);
            bound.set_parameters(&[p]).expect("one parameter");
            bound.call(0.0, &y, &mut c);
            for k in 0..n {
                for (w, v) in [("jit", b[k]), ("bound jit", c[k])] {
                    let u = a[k];
                    prop_assert!(
                        u.to_bits() == v.to_bits() || (u.is_nan() && v.is_nan()),
                        "{} at {y:?}, a = {p}: interpreter {u}, {w} {v}\n{tape}",
                        exprs[k]
                    );
                }
            }
        }
        compared.fetch_add(1, Relaxed);
        Ok(())
    });
    if let Err(e) = result {
        panic!("{e}");
    }
    let (c, s) = (compared.load(Relaxed), skipped.load(Relaxed));
    eprintln!("jit against interpreter: {} tapes, {c} compared, {s} skipped (out of range)", c + s);
    assert!(c * 10 >= (c + s) * 6, "only {c} of {} tapes compared", c + s);
}

/// The expressions of the random tests, and a point, evaluated three ways.
#[test]
fn every_operation_agrees_on_a_fixed_point() {
    let srcs = [
        "x + y - z*a/x'",
        "sin(x)*cos(y)*tan(z) + asin(x/4) + acos(y/4) + atan(z)",
        "atan2(y, x) + sinh(z) + cosh(a) + tanh(x')",
        "exp(x/2) + log(y^2 + 1) + abs(z) + sign(a) + sign(x - x)",
        "x^7 + y^-3 + z^(3/2) + a^(1/3) + x^(2/3) + x'^(1/5) + x'^(2/5) + y^(1/4) + z^x + x^100",
    ];
    let exprs: Vec<Expr> = srcs.iter().map(|s| motus_expr::parse(s).expect("parses")).collect();
    let tape = Tape::compile(&exprs, &inputs()).expect("compiles");
    let (y, a) = ([1.1, -0.8, 2.3, 0.6], 1.7);
    let mut out = vec![0.0; exprs.len()];
    tape.eval(0.0, &y, &[a], &mut out);
    for (e, got) in exprs.iter().zip(&out) {
        let v = e.eval(&env(y, a)).expect("defined");
        assert!((got - v).abs() <= 1e-13 * v.abs().max(1.0), "{e}: {got} vs {v}");
    }
    #[cfg(feature = "jit")]
    {
        let mut native = vec![0.0; exprs.len()];
        tape.jit().expect("native code").eval(0.0, &y, &[a], &mut native);
        assert_eq!(native, out);
    }
}
