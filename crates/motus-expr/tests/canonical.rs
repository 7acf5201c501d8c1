//! Canonicity at the source: the normaliser's own arithmetic (`mul`, `add`, `sub`, `div`) on
//! normal forms returns normal forms. For random `a`, `b`, the normal form of the expression
//! of `mul(normal(a), normal(b))` is that product itself (no kernel left unmerged, such as
//! `sqrt(m)^2*m^-1`), and its value is `a*b` at random points (an oracle that does not use
//! the normal form). The same for `add`, `sub` and `div`.
//!
//! Also: an undefined normal form is claimed only for expressions without a value (at every
//! point, evaluation fails), so `undefined` never replaces a value.

use motus_expr::strategy::{arb_expr_with, symbols};
use motus_expr::{Assumptions, Expr, NormalForm, Normalizer, Symbol};
use proptest::prelude::*;
use proptest::test_runner::{Config as ProptestConfig, TestRunner};
use std::cell::Cell;

#[derive(Clone, Copy, Debug)]
enum Op {
    Mul,
    Add,
    Sub,
    Div,
}

fn apply(n: &mut Normalizer, op: Op, a: &NormalForm, b: &NormalForm) -> NormalForm {
    match op {
        Op::Mul => n.mul(a, b),
        Op::Add => n.add(a, b),
        Op::Sub => n.sub(a, b),
        Op::Div => n.div(a, b),
    }
}

fn value(op: Op, a: f64, b: f64) -> f64 {
    match op {
        Op::Mul => a * b,
        Op::Add => a + b,
        Op::Sub => a - b,
        Op::Div => a / b,
    }
}

/// `(value, error bound)` of `e` at `point`, `None` where it has no value (or none that f64
/// tells from undefined).
fn eval_at(e: &Expr, point: &[(Symbol, f64)]) -> Option<(f64, f64)> {
    let env = |s: Symbol| point.iter().find(|(x, _)| *x == s).map(|(_, v)| *v);
    e.eval_with_error(&env).ok()
}

fn points() -> impl Strategy<Value = Vec<Vec<(Symbol, f64)>>> {
    points_in(-3.0..3.0)
}

/// Three points with every symbol in `range`.
fn points_in(range: std::ops::Range<f64>) -> impl Strategy<Value = Vec<Vec<(Symbol, f64)>>> {
    let n = symbols().len();
    prop::collection::vec(prop::collection::vec(range, n), 3)
        .prop_map(|pts| pts.into_iter().map(|vals| symbols().into_iter().zip(vals).collect()).collect())
}

/// Counts of one run: cases where the operands are fixed points (compared), and point
/// evaluations compared numerically.
#[derive(Default)]
struct Counts {
    cases: Cell<u32>,
    compared: Cell<u32>,
    points: Cell<u32>,
    /// Points where the result overflowed f64 but the operands did not.
    overflows: Cell<u32>,
}

fn check_op(op: Op, assumptions: &Assumptions, cases: u32, counts: &Counts) {
    let mut runner =
        TestRunner::new(ProptestConfig { cases, failure_persistence: None, ..ProptestConfig::default() });
    // (points where the symbols are as assumed: positive ones in (0.05, 3))
    let all_positive = symbols().iter().all(|s| assumptions.is_positive(*s));
    let range = if all_positive { 0.05..3.0 } else { -3.0..3.0 };
    let strategy = (arb_expr_with(3, 16), arb_expr_with(3, 16), points_in(range));
    runner
        .run(&strategy, |(a, b, pts)| {
            counts.cases.set(counts.cases.get() + 1);
            let mut n = Normalizer::new(assumptions);
            let (na, nb) = (n.normalize(&a), n.normalize(&b));
            // The operands must be normal forms themselves for the result to be expected to
            // be one: a few normal forms are not fixed points (documented on
            // `Normalizer::is_fixed_point`: kernels kept whole beyond the size limits, roots
            // of constants, nested roots); those cases test nothing here.
            if n.normalize(&na.to_expr()) != na || n.normalize(&nb.to_expr()) != nb {
                return Ok(());
            }
            counts.compared.set(counts.compared.get() + 1);
            let r = apply(&mut n, op, &na, &nb);
            let again = Normalizer::new(assumptions).normalize(&r.to_expr());
            prop_assert_eq!(
                &again,
                &r,
                "{:?} of {} and {}: {} normalises again to {}",
                op,
                na.to_expr(),
                nb.to_expr(),
                r.to_expr(),
                again.to_expr()
            );
            // numerically: the result is the operation on the values
            let re = r.to_expr();
            for p in &pts {
                let (Some((va, ea)), Some((vb, eb))) = (eval_at(&a, p), eval_at(&b, p)) else { continue };
                if matches!(op, Op::Div) && vb.abs() <= 16.0 * eb {
                    continue; // a divisor indistinguishable from 0 at this point
                }
                let Some((vr, er)) = eval_at(&re, p) else {
                    // The result has no f64 value where both operands have one: `tanh(1/x^2)`
                    // becomes `sinh(1/x^2)/cosh(1/x^2)`, which overflows for small x. Counted,
                    // and bounded below (a wrong division would fail at most points).
                    counts.overflows.set(counts.overflows.get() + 1);
                    continue;
                };
                let want = value(op, va, vb);
                let bound = match op {
                    Op::Mul => ea * vb.abs() + eb * va.abs() + ea * eb,
                    Op::Add | Op::Sub => ea + eb,
                    Op::Div => (ea + eb * (va / vb).abs()) / (vb.abs() - eb),
                };
                let tol = 16.0 * (bound + er) + 1e-9 * want.abs().max(vr.abs()).max(1.0);
                prop_assert!((vr - want).abs() <= tol, "{:?}: {} = {} but {} at {:?}", op, re, vr, want, p);
                counts.points.set(counts.points.get() + 1);
            }
            Ok(())
        })
        .unwrap_or_else(|e| panic!("{e}"));
}

fn run_all(assumptions: &Assumptions, cases: u32) {
    for op in [Op::Mul, Op::Add, Op::Sub, Op::Div] {
        let counts = Counts::default();
        check_op(op, assumptions, cases, &counts);
        let (all, compared, points) = (counts.cases.get(), counts.compared.get(), counts.points.get());
        let overflows = counts.overflows.get();
        eprintln!("{op:?}: {compared} of {all} cases compared, {points} points, {overflows} overflowed");
        assert!(overflows * 50 <= points, "{op:?}: {overflows} results without a value of {points} points");
        assert_eq!(all, cases);
        // most random normal forms are fixed points; far fewer compared means the test
        // stopped testing
        assert!(compared * 10 >= cases * 8, "{op:?}: only {compared} of {cases} compared");
        assert!(points >= compared, "{op:?}: only {points} points for {compared} cases");
    }
}

#[test]
fn arithmetic_of_normal_forms_is_canonical_for_real_symbols() {
    run_all(&Assumptions::real(), 1500);
}

#[test]
fn arithmetic_of_normal_forms_is_canonical_for_positive_symbols() {
    run_all(&Assumptions::positive(symbols()), 1500);
}

/// The product that the issue found unmerged: a root of a positive symbol squared, times the
/// symbol's inverse, is 1, and the difference of two such products is 0.
#[test]
fn root_kernel_and_its_symbol_merge() {
    let m = Symbol::new("m");
    let pos = Assumptions::positive([m]);
    let mut n = Normalizer::new(&pos);
    let root = n.normalize(&motus_expr::parse("sqrt(m)").expect("parses"));
    let inv = n.normalize(&motus_expr::parse("1/m").expect("parses"));
    let sq = n.mul(&root, &root);
    let one = n.mul(&sq, &inv);
    assert_eq!(one.to_expr(), Expr::one());
    let k = n.normalize(&motus_expr::parse("sqrt(m*k)").expect("parses"));
    let a = n.mul(&k, &k);
    let b = n.normalize(&motus_expr::parse("m*k").expect("parses"));
    assert!(n.sub(&a, &b).is_zero(), "{}", n.sub(&a, &b).to_expr());
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 3000, ..ProptestConfig::default() })]

    /// `undefined` never replaces a value: when the normal form is undefined, the expression
    /// has no value (in f64, none told from undefined) at any point.
    #[test]
    fn undefined_normal_forms_have_no_value(e in arb_expr_with(4, 40), pts in points()) {
        let n = Normalizer::new(&Assumptions::real()).normalize(&e);
        if n.is_undefined() {
            for p in &pts {
                prop_assert!(eval_at(&e, p).is_none(), "{} has a value at {:?} but an undefined normal form", e, p);
            }
        }
    }
}
