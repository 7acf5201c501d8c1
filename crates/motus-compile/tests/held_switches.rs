//! Held switches (issue 15 item 4, `TapeBuilder::hold_switches`): with each site's mode set to
//! the sign of its argument at the point, the held tape gives the free tape's bits, in the
//! interpreter and (feature `jit`) in native code.

use motus_compile::{CompileError, Inputs, Tape, TapeBuilder};
use motus_expr::strategy::arb_switched_expr;
use motus_expr::{Expr, Symbol};
use std::sync::atomic::{AtomicUsize, Ordering::Relaxed};

use proptest::prelude::*;
use proptest::test_runner::TestRunner;

/// `x, x', y, z` states, `a` a parameter (the symbols of the random expressions).
fn inputs() -> Inputs {
    let s = Symbol::new;
    Inputs::new(s("t"), vec![s("x"), Symbol::with_order("x", 1), s("y"), s("z")], vec![s("a")])
}

/// A coordinate: uniform, or a small integer, so that arguments are often exactly zero
/// (`step(x - 1)` at `x = 1`: the mode is then 0, the free value's own `step(0) = 1/2`).
fn coordinate() -> impl Strategy<Value = f64> {
    prop_oneof![3 => -3.0f64..3.0, 1 => (-2i32..=2).prop_map(f64::from)]
}

fn point() -> impl Strategy<Value = ([f64; 4], f64)> {
    (prop::array::uniform4(coordinate()), coordinate())
}

/// The free tape, and the held tape with the tape of its switching arguments.
fn tapes(exprs: &[Expr]) -> Result<(Tape, Tape, Tape), CompileError> {
    let free = Tape::compile(exprs, &inputs())?;
    let mut b = TapeBuilder::new(inputs())?;
    b.hold_switches();
    let values = exprs.iter().map(|e| b.expr(e, "a random expression")).collect::<Result<Vec<_>, _>>()?;
    let arguments: Vec<_> = b.switches().iter().map(|s| s.argument).collect();
    Ok((free, b.tape(&values)?, b.tape(&arguments)?))
}

/// The sign of `w` as a mode: 1, -1, or `w` itself (0, NaN).
fn mode_of(w: f64) -> f64 {
    if w > 0.0 {
        1.0
    } else if w < 0.0 {
        -1.0
    } else {
        w
    }
}

/// The parameters `[a, modes…]` with each mode the sign of its argument at `(y, a)`. A site's
/// argument may hold an inner switch, lowered (and numbered) before it: one pass in order.
fn held_parameters(arguments: &Tape, y: &[f64], a: f64) -> Vec<f64> {
    let n = arguments.n_outputs();
    let mut p = vec![1.0; 1 + n];
    p[0] = a;
    let mut w = vec![0.0; n];
    for k in 0..n {
        arguments.eval(0.0, y, &p, &mut w);
        p[1 + k] = mode_of(w[k]);
    }
    p
}

fn same(u: f64, v: f64) -> bool {
    u.to_bits() == v.to_bits() || (u.is_nan() && v.is_nan())
}

#[test]
fn held_evaluation_is_free_evaluation_with_the_modes_at_the_point() {
    let (tapes_compared, values, sites, zero_modes, skipped) = (
        AtomicUsize::new(0),
        AtomicUsize::new(0),
        AtomicUsize::new(0),
        AtomicUsize::new(0),
        AtomicUsize::new(0),
    );
    let config = ProptestConfig { cases: 512, source_file: Some(file!()), ..ProptestConfig::default() };
    let strategy = (prop::collection::vec(arb_switched_expr(4, 32), 1..5), prop::collection::vec(point(), 6));
    let result = TestRunner::new(config).run(&strategy, |(exprs, points)| {
        let (free, held, arguments) = match tapes(&exprs) {
            Ok(t) => t,
            // a constant beyond f64 (a random rational of 300 digits): no tape either way
            Err(CompileError::OutOfRange(_)) => {
                skipped.fetch_add(1, Relaxed);
                return Ok(());
            }
            Err(e) => panic!("{e}"),
        };
        #[cfg(feature = "jit")]
        let native = held.jit().expect("native code");
        let n = exprs.len();
        let (mut f, mut h) = (vec![0.0; n], vec![0.0; n]);
        for (y, a) in points {
            free.eval(0.0, &y, &[a], &mut f);
            let p = held_parameters(&arguments, &y, a);
            zero_modes.fetch_add(p[1..].iter().filter(|m| **m == 0.0).count(), Relaxed);
            held.eval(0.0, &y, &p, &mut h);
            for k in 0..n {
                prop_assert!(
                    same(f[k], h[k]),
                    "{} at {y:?}, a = {a}, modes {:?}: free {}, held {}\n{held}",
                    exprs[k],
                    &p[1..],
                    f[k],
                    h[k]
                );
            }
            #[cfg(feature = "jit")]
            {
                let mut j = vec![0.0; n];
                native.eval(0.0, &y, &p, &mut j);
                for k in 0..n {
                    prop_assert!(same(h[k], j[k]), "{}: interpreter {}, native {}", exprs[k], h[k], j[k]);
                }
            }
            values.fetch_add(n, Relaxed);
        }
        sites.fetch_add(arguments.n_outputs(), Relaxed);
        tapes_compared.fetch_add(1, Relaxed);
        Ok(())
    });
    if let Err(e) = result {
        panic!("{e}");
    }
    let (c, v, s, z, k) = (
        tapes_compared.load(Relaxed),
        values.load(Relaxed),
        sites.load(Relaxed),
        zero_modes.load(Relaxed),
        skipped.load(Relaxed),
    );
    eprintln!(
        "held against free: {c} tapes ({k} skipped), {v} values, {s} held sites, {z} modes 0 (an argument at 0)"
    );
    assert!(c * 10 >= (c + k) * 9, "only {c} of {} tapes compared", c + k);
    assert!(s >= c, "only {s} held sites in {c} tapes");
    assert!(z > 0, "no argument exactly at its switch");
}

/// The sites of a jet's force: one mode per distinct argument, `step(u)` and `sign(u)` sharing
/// it; the held value follows the mode, not the state.
#[test]
fn a_held_step_reads_its_mode() {
    let s = Symbol::new;
    let inputs = Inputs::new(s("t"), vec![s("x")], vec![s("d")]);
    let e = motus_expr::parse("step(d - x)*3 + sign(d - x) + min(x, 2)").unwrap();
    let mut b = TapeBuilder::new(inputs).unwrap();
    b.hold_switches();
    let v = b.expr(&e, "the force").unwrap();
    let texts: Vec<&str> = b.switches().iter().map(|s| s.text.as_str()).collect();
    assert_eq!(texts.len(), 2, "{texts:?}");
    assert_eq!(b.inputs().parameters.len(), 3);
    let tape = b.tape(&[v]).unwrap();
    let min = texts.iter().position(|t| t.starts_with("min")).expect("a min site");
    let held = |step_side: f64, min_side: f64| {
        let mut p = [1.0, step_side, step_side];
        p[1 + min] = min_side;
        let mut out = [0.0];
        tape.eval(0.0, &[0.5], &p, &mut out);
        out[0]
    };
    // x = 0.5 < d = 1 (free: 3 + 1 + 0.5); held on the far side of the step, then of the min
    assert_eq!(held(-1.0, -1.0), 0.0 - 1.0 + 0.5);
    assert_eq!(held(1.0, -1.0), 3.0 + 1.0 + 0.5);
    assert_eq!(held(1.0, 1.0), 3.0 + 1.0 + 2.0);
}

/// Found by fresh seeds (sessions 13, 14): `z/x <= z/x` at `x = 0`, `z < 0` is `-inf <= -inf`,
/// true; its argument `z/x - z/x` is NaN, so a mode read from its sign held it false.
#[test]
fn a_comparison_of_equal_infinities_is_held_as_it_is_free() {
    for (src, free_value) in
        [("if(z/x <= z/x, 2, 3)", 2.0), ("if(z/x < z/x, 2, 3)", 3.0), ("min(z/x, 2*z/x)", f64::NEG_INFINITY)]
    {
        let e = motus_expr::parse(src).unwrap();
        let (free, held, arguments) = tapes(std::slice::from_ref(&e)).unwrap();
        let y = [0.0, 0.0, 0.0, -2.5];
        let (mut f, mut h) = ([0.0], [0.0]);
        free.eval(0.0, &y, &[0.0], &mut f);
        assert_eq!(f[0], free_value, "{src} free");
        let p = held_parameters(&arguments, &y, 0.0);
        assert_eq!(p[1], 0.0, "{src}: the mode of equal infinities");
        held.eval(0.0, &y, &p, &mut h);
        assert!(same(f[0], h[0]), "{src}: free {}, held {}", f[0], h[0]);
    }
}

/// Found by a fresh seed (session 14): `step(y/y - 1)` beside `x/y`. The free tape computes
/// `y/y` as `y*(1/y)` (one reciprocal for the two quotients), which at this `y` is
/// `1 - 2^-53`: the step is 0. The switching arguments' tape, built for its own outputs, kept
/// the plain `y/y = 1`: mode 0, held step 1/2. Every tape of a held builder now takes its
/// rewrites from all the builder's values.
#[test]
fn the_switching_arguments_are_computed_as_the_free_tape_computes_them() {
    let exprs = [motus_expr::parse("step(y/y - 1)").unwrap(), motus_expr::parse("x/y").unwrap()];
    let (free, held, arguments) = tapes(&exprs).unwrap();
    let y = [0.0, 0.0, -1.824_342_197_366_560_1, 0.0];
    let (mut f, mut h) = ([0.0; 2], [0.0; 2]);
    free.eval(0.0, &y, &[0.0], &mut f);
    assert_ne!(y[2] * (1.0 / y[2]), 1.0, "the case: a reciprocal that rounds");
    assert_eq!(f[0], 0.0, "the free tape's step, of y*(1/y) - 1 < 0");
    let p = held_parameters(&arguments, &y, 0.0);
    held.eval(0.0, &y, &p, &mut h);
    assert!(same(f[0], h[0]) && same(f[1], h[1]), "free {f:?}, held {h:?}, modes {:?}", &p[1..]);
}
