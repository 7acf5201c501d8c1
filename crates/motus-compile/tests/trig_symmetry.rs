//! `sin(y - x)` as `-sin(x - y)` and `cos(y - x)` as `cos(x - y)` where the other orientation
//! is on the tape, `sin(-u)` as `-sin(u)` and `cos(-u)` as `cos(u)` (issue 16, item 2: the
//! 16-link pendulum called `sin` 136 times more than it needed). It must not change a bit: the
//! platform's `sin` is odd and its `cos` even to the bit, and on random tapes the optimised
//! tape (interpreted, and native with feature `jit`) gives the bits of a plain run of the
//! unoptimised tape, which calls every `sin` and `cos` as written.
//! (The optimised builder is `TapeBuilder::without_angle_differences`: that rewrite changes
//! bits, within the bound tests/angle_differences.rs checks.)

use std::sync::atomic::{AtomicUsize, Ordering::Relaxed};

use motus_compile::{CompileError, Op, Tape, TapeBuilder};
use motus_expr::strategy::arb_expr;
use motus_expr::{Expr, Symbol, parse};
use proptest::prelude::*;
use proptest::test_runner::TestRunner;

mod common;
use common::{build, inputs, plain, same};

/// The property the optimisation rests on, over every binade of `f64` and the special values.
#[test]
fn sin_is_odd_and_cos_even_to_the_bit() {
    let mut x = f64::MIN_POSITIVE / 4.0;
    let mut checked = 0;
    while x.is_finite() {
        for k in 0..16 {
            let v = x * (1.0 + f64::from(k) / 16.0 + 1e-3 * f64::from(k * k));
            assert_eq!((-v).sin().to_bits(), (-v.sin()).to_bits(), "sin at {v:e}");
            assert_eq!((-v).cos().to_bits(), v.cos().to_bits(), "cos at {v:e}");
            checked += 1;
        }
        x *= 1.7;
    }
    for v in [0.0, f64::INFINITY, f64::MAX, 1e22, std::f64::consts::PI, 0.5, 1.0] {
        assert!(same((-v).sin(), -v.sin()) && same((-v).cos(), v.cos()), "at {v:e}");
    }
    assert!(checked > 1000, "{checked}");
}

/// Counted: the two orientations of a difference take one `sin` and one `cos` (one helper
/// call in native code), a negated argument none of its own; the reference takes eight. At
/// `x == y` (both differences `+0`) and at `x = ±0`, `y = ∓0` the signs of zero are kept.
#[test]
fn both_orientations_share_one_call() {
    let exprs: Vec<Expr> = [
        "sin(x - y)*a",
        "sin(y - x) + cos(y - x)",
        "sin(y - x)",
        "cos(x - y)*x'",
        "cos(-x - y) + sin(-x - y)",
        "sin(x + y)",
    ]
    .iter()
    .map(|e| parse(e).expect("parses"))
    .collect();
    let tape = build(&exprs, TapeBuilder::without_angle_differences(inputs()).unwrap()).expect("compiles");
    let reference = build(&exprs, TapeBuilder::unoptimised(inputs()).unwrap()).expect("compiles");
    assert_eq!((tape.count(Op::Sin), tape.count(Op::Cos)), (2, 2), "{tape}");
    assert_eq!((reference.count(Op::Sin), reference.count(Op::Cos)), (5, 3), "{reference}");
    #[cfg(feature = "jit")]
    assert_eq!(tape.jit().expect("native code").sin_cos_calls(), 2, "{tape}");
    for (y, p) in [
        ([0.3, -1.2, 0.7], [0.4, 1.1]),
        ([1e300, 2.5, -7.0], [-0.0, 3.0e-8]),
        ([0.7, 0.0, 0.7], [1.0, 2.0]),
        ([0.0, 1.0, -0.0], [1.0, 2.0]),
        ([-0.0, 1.0, 0.0], [1.0, 2.0]),
    ] {
        let mut out = vec![0.0; exprs.len()];
        tape.eval(0.0, &y, &p, &mut out);
        let want = plain(&reference, 0.0, &y, &p);
        assert!(out.iter().zip(&want).all(|(u, v)| same(*u, *v)), "{out:?} against {want:?}\n{tape}");
    }
}

/// On random `u` and `v`: `sin` and `cos` of `u - v`, `v - u` and `-u`, in either order, keep
/// the bits, interpreted and native. Counted: at least 60% of the tapes compared, and at least
/// a quarter of those with no more `sin` and `cos` than the tape of `u - v` and `u` alone (the
/// other orientations served by their calls; not where `u` or `v` is itself a sum, whose
/// difference the other way round is no single subtraction: 50 of 128 when this was written).
#[test]
fn random_differences_keep_the_bits() {
    let (compared, skipped, fewer) = (AtomicUsize::new(0), AtomicUsize::new(0), AtomicUsize::new(0));
    let config = ProptestConfig { cases: 128, ..ProptestConfig::default() };
    let point = (prop::array::uniform3(-4.0f64..4.0), prop::array::uniform2(-4.0f64..4.0));
    let strategy = (arb_expr(), arb_expr(), any::<bool>(), prop::collection::vec(point, 4));
    let result = TestRunner::new(config).run(&strategy, |(u, v, cos_first, points)| {
        let minus = |e: &Expr| Expr::mul(vec![Expr::int(-1), e.clone()]);
        let (d, r) = (Expr::add(vec![u.clone(), minus(&v)]), Expr::add(vec![v.clone(), minus(&u)]));
        let one_way =
            [Expr::sin(d.clone()), Expr::cos(d.clone()), Expr::sin(u.clone()), Expr::cos(u.clone())];
        let mut exprs = vec![
            Expr::sin(d.clone()),
            Expr::mul(vec![Expr::sin(r.clone()), Expr::sym(Symbol::new("x"))]),
            Expr::cos(r),
            Expr::cos(d),
            Expr::add(vec![Expr::sin(minus(&u)), Expr::cos(minus(&u))]),
            Expr::sin(u.clone()),
        ];
        if cos_first {
            exprs.swap(0, 3);
        }
        let (tape, reference, one_way) = match (
            build(&exprs, TapeBuilder::without_angle_differences(inputs()).unwrap()),
            build(&exprs, TapeBuilder::unoptimised(inputs()).unwrap()),
            build(&one_way, TapeBuilder::without_angle_differences(inputs()).unwrap()),
        ) {
            (Ok(t), Ok(r), Ok(o)) => (t, r, o),
            // a constant beyond f64 (a random rational of 300 digits) has no tape
            (Err(CompileError::OutOfRange(_)), Err(CompileError::OutOfRange(_)), _) => {
                skipped.fetch_add(1, Relaxed);
                return Ok(());
            }
            (a, b, _) => panic!("the builders disagree: {:?} against {:?}", a.err(), b.err()),
        };
        #[cfg(feature = "jit")]
        let jit = tape.jit().expect("native code");
        let n = exprs.len();
        for (y, p) in points {
            let want = plain(&reference, 0.0, &y, &p);
            let mut interp = vec![0.0; n];
            tape.eval(0.0, &y, &p, &mut interp);
            #[cfg(feature = "jit")]
            let native = {
                let mut out = vec![0.0; n];
                jit.eval(0.0, &y, &p, &mut out);
                out
            };
            #[cfg(not(feature = "jit"))]
            let native = interp.clone();
            for k in 0..n {
                for (w, got) in [("interpreter", interp[k]), ("jit", native[k])] {
                    prop_assert!(
                        same(want[k], got),
                        "{} at {y:?}, {p:?}: unoptimised {}, {w} {got}\n{tape}",
                        exprs[k],
                        want[k]
                    );
                }
            }
        }
        let calls = |t: &Tape| t.count(Op::Sin) + t.count(Op::Cos);
        if calls(&tape) <= calls(&one_way) {
            fewer.fetch_add(1, Relaxed);
        }
        compared.fetch_add(1, Relaxed);
        Ok(())
    });
    if let Err(e) = result {
        panic!("{e}");
    }
    let (c, s, f) = (compared.load(Relaxed), skipped.load(Relaxed), fewer.load(Relaxed));
    eprintln!(
        "sin and cos of negations: {} tapes, {c} compared ({f} with the calls of one orientation), {s} skipped",
        c + s
    );
    assert!(c * 10 >= (c + s) * 6, "only {c} of {} tapes compared", c + s);
    assert!(f * 4 >= c, "only {f} of {c} compared tapes had the calls of one orientation");
}
