//! Native code computes a `sin` and a `cos` of one value by one helper call (issue 16, item 2:
//! the spherical pendulum and Foucault call `sin` and `cos` of one angle; the hand-written
//! closures call `sin_cos` once). It must not change a bit: on random tapes, native code
//! against the interpreter and against a plain run of the unoptimised tape (every instruction
//! by `Op::apply`, in order, no pairing, no hoisting, no sharing).
//! (The optimised builder is `TapeBuilder::without_angle_differences`: that rewrite changes
//! bits, within the bound tests/angle_differences.rs checks.)
#![cfg(feature = "jit")]

use std::sync::atomic::{AtomicUsize, Ordering::Relaxed};

use motus_compile::{CompileError, TapeBuilder};
use motus_expr::strategy::arb_expr;
use motus_expr::{Expr, parse};
use proptest::prelude::*;
use proptest::test_runner::TestRunner;

mod common;
use common::{build, inputs, plain, same};

fn srcs(srcs: &[&str]) -> Vec<Expr> {
    srcs.iter().map(|e| parse(e).expect("parses")).collect()
}

/// The calls counted: one per value whose `sin` and `cos` are both taken, in the per-call code
/// (`x`, `x + y`) and in the prelude (`a`); `sin(y)` and `cos(x')` alone are not paired.
#[test]
fn one_call_per_value_with_both() {
    let exprs = srcs(&[
        "sin(x)*cos(x) + sin(y)",
        "cos(x + y) - sin(x + y)*cos(x') + cos(x)^2",
        "sin(a)*x' + cos(a)*y",
    ]);
    let tape = build(&exprs, TapeBuilder::without_angle_differences(inputs()).unwrap()).expect("compiles");
    let jit = tape.jit().expect("native code");
    assert_eq!(jit.sin_cos_calls(), 3, "{tape}");
    let reference = build(&exprs, TapeBuilder::unoptimised(inputs()).unwrap()).expect("compiles");
    for (y, p) in [([0.3, -1.2, 0.7], [0.4, 1.1]), ([1e300, 2.5, -7.0], [-0.0, 3.0e-8])] {
        let mut out = vec![0.0; exprs.len()];
        jit.eval(0.0, &y, &p, &mut out);
        let want = plain(&reference, 0.0, &y, &p);
        assert!(out.iter().zip(&want).all(|(u, v)| same(*u, *v)), "{out:?} against {want:?}\n{tape}");
    }
}

/// Random expressions with `sin` and `cos` of the same random subexpressions (and of their
/// parameter-only parts, hoisted into the prelude), at random points: native code (called
/// directly and bound), the interpreter and the plain run of the unoptimised tape give the
/// same bits, or NaN for NaN. Counted: at least 60% of the cases compared, and a paired call in
/// at least 60% of those compared.
#[test]
fn paired_sin_cos_keep_the_bits() {
    let (compared, skipped, paired) = (AtomicUsize::new(0), AtomicUsize::new(0), AtomicUsize::new(0));
    let config = ProptestConfig { cases: 256, ..ProptestConfig::default() };
    let point = (prop::array::uniform3(-3.0f64..3.0), prop::array::uniform2(-3.0f64..3.0));
    let strategy = (prop::collection::vec(arb_expr(), 1..4), prop::collection::vec(point, 6));
    let result = TestRunner::new(config).run(&strategy, |(args, points)| {
        let mut exprs = Vec::new();
        for (k, e) in args.iter().enumerate() {
            let other = &args[(k + 1) % args.len()];
            exprs.push(Expr::add(vec![
                Expr::mul(vec![Expr::sin(e.clone()), other.clone()]),
                Expr::cos(e.clone()),
            ]));
            exprs.push(Expr::sub(Expr::cos(other.clone()), Expr::sin(e.clone())));
        }
        let (tape, reference) = match (
            build(&exprs, TapeBuilder::without_angle_differences(inputs()).unwrap()),
            build(&exprs, TapeBuilder::unoptimised(inputs()).unwrap()),
        ) {
            (Ok(t), Ok(r)) => (t, r),
            // a constant beyond f64 (a random rational of 300 digits) has no tape
            (Err(CompileError::OutOfRange(_)), Err(CompileError::OutOfRange(_))) => {
                skipped.fetch_add(1, Relaxed);
                return Ok(());
            }
            (a, b) => panic!("the builders disagree: {:?} against {:?}", a.err(), b.err()),
        };
        let jit = tape.jit().expect("native code");
        let mut bound = tape.jit().expect("native code").bind(&[0.0, 0.0]).expect("two parameters");
        let n = exprs.len();
        let (mut native, mut interp, mut called) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        for (y, p) in points {
            jit.eval(0.0, &y, &p, &mut native);
            tape.eval(0.0, &y, &p, &mut interp);
            bound.set_parameters(&p).expect("two parameters");
            bound.call(0.0, &y, &mut called);
            let want = plain(&reference, 0.0, &y, &p);
            for k in 0..n {
                for (w, v) in [("jit", native[k]), ("bound jit", called[k]), ("interpreter", interp[k])] {
                    prop_assert!(
                        same(want[k], v),
                        "{} at {y:?}, {p:?}: unoptimised {}, {w} {v}\n{tape}",
                        exprs[k],
                        want[k]
                    );
                }
            }
        }
        if jit.sin_cos_calls() > 0 {
            paired.fetch_add(1, Relaxed);
        }
        compared.fetch_add(1, Relaxed);
        Ok(())
    });
    if let Err(e) = result {
        panic!("{e}");
    }
    let (c, s, p) = (compared.load(Relaxed), skipped.load(Relaxed), paired.load(Relaxed));
    eprintln!(
        "sin and cos in native code: {} tapes, {c} compared ({p} with a paired call), {s} skipped",
        c + s
    );
    assert!(c * 10 >= (c + s) * 6, "only {c} of {} tapes compared", c + s);
    assert!(p * 10 >= c * 6, "only {p} of {c} compared tapes had a paired call");
}
