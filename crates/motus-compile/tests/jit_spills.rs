//! Native code runs the tape in its own order with no Cranelift mid-end, loading an input
//! (state, parameter, cached prelude value) at each use (issue 16, item 2: the mid-end moved
//! every pure operation to its first use and kept inputs live, so the 16-link pendulum's body
//! spilled hundreds of values across its helper calls). It must not change a bit: on random
//! tapes of many outputs, each a random expression times a helper call of another (more values
//! live across calls than there are float registers, inputs used before and after calls),
//! native code against the interpreter and against a plain run of the unoptimised tape.
//! (The optimised builder is `TapeBuilder::without_angle_differences`: that rewrite changes
//! bits, within the bound tests/angle_differences.rs checks.)
#![cfg(feature = "jit")]

use std::sync::atomic::{AtomicUsize, Ordering::Relaxed};

use motus_compile::{CompileError, Op, TapeBuilder};
use motus_expr::strategy::arb_expr;
use motus_expr::{Expr, Symbol};
use proptest::prelude::*;
use proptest::test_runner::TestRunner;

mod common;
use common::{build, inputs, plain, same};

/// Counted: at least 60% of the tapes compared, and at least half of those with more than 16
/// outputs and 16 helper calls (more live values than the 16 float registers of x86-64).
#[test]
fn many_live_values_across_calls_keep_the_bits() {
    let (compared, skipped, large) = (AtomicUsize::new(0), AtomicUsize::new(0), AtomicUsize::new(0));
    let config = ProptestConfig { cases: 96, ..ProptestConfig::default() };
    let point = (prop::array::uniform3(-3.0f64..3.0), prop::array::uniform2(-3.0f64..3.0));
    let strategy = (prop::collection::vec(arb_expr(), 17..40), prop::collection::vec(point, 4));
    let result = TestRunner::new(config).run(&strategy, |(args, points)| {
        let exprs: Vec<Expr> = args
            .iter()
            .enumerate()
            .map(|(k, e)| {
                let other = &args[(k + 3) % args.len()];
                let call = if k % 2 == 0 { Expr::sin(other.clone()) } else { Expr::cos(other.clone()) };
                Expr::mul(vec![e.clone(), call, Expr::sym(Symbol::new(["x", "y", "a"][k % 3]))])
            })
            .collect();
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
        let calls = tape.count(Op::Sin) + tape.count(Op::Cos);
        if n > 16 && calls >= 16 {
            large.fetch_add(1, Relaxed);
        }
        compared.fetch_add(1, Relaxed);
        Ok(())
    });
    if let Err(e) = result {
        panic!("{e}");
    }
    let (c, s, l) = (compared.load(Relaxed), skipped.load(Relaxed), large.load(Relaxed));
    eprintln!("native code, many live values: {} tapes, {c} compared ({l} large), {s} skipped", c + s);
    assert!(c * 10 >= (c + s) * 6, "only {c} of {} tapes compared", c + s);
    assert!(l * 2 >= c, "only {l} of {c} compared tapes were large");
}
