//! `sin(x - y)` and `cos(x - y)` of many pairs of input angles from the `sin` and `cos` of
//! each angle (lower/angle_differences.rs; issue 13): it changes bits, so the tape is compared
//! with the tape of `TapeBuilder::without_angle_differences` within the bound of the pass's
//! doc, `|new - old| <= 8u + u |x - y|` (`u = 2^-53`: under 5u for the identity, u for the
//! platform's `sin` of the rounded difference, `u |x - y|` for that rounding), and NaN exactly
//! where the old value is (and where an angle is beyond `2^1022`), at random angles: moderate, large, equal, a few ulps apart, NaN,
//! infinite, and finite with an overflowing difference.

use motus_compile::{Inputs, Op, Tape, TapeBuilder};
use motus_expr::{Expr, Symbol, parse};
use proptest::prelude::*;
use proptest::test_runner::TestRunner;

const U: f64 = f64::EPSILON / 2.0;

/// From this magnitude on an angle makes its differences NaN: `4x` overflows.
const HUGE: f64 = f64::from_bits(2045 << 52); // 2^1022

/// States `q1..q4` and their rates, the parameter `p` (an angle too: `sin(q1 - p)`).
fn inputs() -> Inputs {
    let mut states = Vec::new();
    for k in 1..=4 {
        let q = Symbol::new(&format!("q{k}"));
        states.extend([q, q.derivative()]);
    }
    Inputs::new(Symbol::new("t"), states, vec![Symbol::new("p")])
}

/// The `sin` and `cos` of every difference of two of `q1..q4` and of `q1 - p`, some the other
/// way round (`sin(q2 - q1)`), gravity's `sin(q1)`, `sin(q3)` and `sin(p)*cos(p)` (without
/// which `p` would not be worth its calls for its one pair): each output with the two
/// angles it is a function of (as indices into `[q1, q2, q3, q4, p]`).
fn outputs() -> Vec<(Expr, usize, usize)> {
    let mut out = Vec::new();
    for j in 1..=4 {
        for k in j + 1..=4 {
            out.push((parse(&format!("sin(q{j} - q{k})")).unwrap(), j - 1, k - 1));
            out.push((parse(&format!("cos(q{j} - q{k})")).unwrap(), j - 1, k - 1));
            out.push((parse(&format!("sin(q{k} - q{j})")).unwrap(), j - 1, k - 1));
        }
    }
    out.push((parse("sin(q1 - p)").unwrap(), 0, 4));
    out.push((parse("cos(q1 - p)").unwrap(), 0, 4));
    out.push((parse("sin(q1)").unwrap(), 0, 0));
    out.push((parse("sin(q3)").unwrap(), 2, 2));
    out.push((parse("sin(p)*cos(p)").unwrap(), 4, 4));
    out
}

fn build(mut b: TapeBuilder, exprs: &[Expr]) -> Tape {
    let values: Vec<_> = exprs.iter().map(|e| b.expr(e, "output").unwrap()).collect();
    b.tape(&values).unwrap()
}

fn calls(tape: &Tape) -> usize {
    tape.count(Op::Sin) + tape.count(Op::Cos)
}

/// The rewritten and the plain tape at `angles` (`[q1..q4, p]`): within the bound, or both NaN.
fn check(new: &Tape, old: &Tape, cases: &[(Expr, usize, usize)], angles: [f64; 5]) -> Result<(), String> {
    let y: Vec<f64> = angles[..4].iter().flat_map(|q| [*q, 0.25]).collect();
    let p = [angles[4]];
    let n = cases.len();
    let (mut got, mut want) = (vec![0.0; n], vec![0.0; n]);
    old.eval(0.0, &y, &p, &mut want);
    new.eval(0.0, &y, &p, &mut got);
    #[cfg(feature = "jit")]
    let native = {
        let mut out = vec![0.0; n];
        new.jit().expect("native code").eval(0.0, &y, &p, &mut out);
        out
    };
    #[cfg(not(feature = "jit"))]
    let native = got.clone();
    for (k, (e, i, j)) in cases.iter().enumerate() {
        let bound = 8.0 * U + U * (angles[*i] - angles[*j]).abs();
        for (engine, v) in [("interpreter", got[k]), ("jit", native[k])] {
            // NaN where the old value is, and where an angle is beyond 2^1022 (the pass's guard)
            let huge = i != j && (angles[*i].abs() >= HUGE || angles[*j].abs() >= HUGE);
            let fine = if want[k].is_nan() || huge { v.is_nan() } else { (v - want[k]).abs() <= bound };
            if !fine {
                return Err(format!("{e} at {angles:?}: {engine} {v:e}, without the rewrite {:e}", want[k]));
            }
        }
    }
    Ok(())
}

/// One angle: moderate, large, special.
fn angle() -> impl Strategy<Value = f64> {
    prop_oneof![
        4 => -4.0f64..4.0,
        1 => (1e3f64..1e300).prop_flat_map(|m| prop_oneof![Just(m), Just(-m)]),
        1 => prop::sample::select(vec![
            f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 0.0, -0.0, f64::MAX, -f64::MAX, f64::MIN_POSITIVE, 1e-300,
        ]),
    ]
}

/// Fewer calls (nodes and `sincos` calls), and the bound at fixed and random angles.
#[test]
fn the_rewritten_tape_is_within_the_bound_of_the_plain_one() {
    let cases = outputs();
    let exprs: Vec<Expr> = cases.iter().map(|c| c.0.clone()).collect();
    let new = build(TapeBuilder::new(inputs()).unwrap(), &exprs);
    let old = build(TapeBuilder::without_angle_differences(inputs()).unwrap(), &exprs);
    // old: sin and cos of 7 differences, sin(q1), sin(q3), sin(p), cos(p); new: of 5 angles
    assert_eq!((calls(&old), calls(&new)), (18, 10), "{new}");
    #[cfg(feature = "jit")]
    assert_eq!((old.jit().unwrap().sin_cos_calls(), new.jit().unwrap().sin_cos_calls()), (8, 5), "{new}");
    let fixed = [
        [0.3, -1.2, 0.7, 2.9, 0.1],
        [0.5, 0.5, 0.5, 0.5, 0.5],
        [1.0, 1.0 + f64::EPSILON, 1.0 - 1e-12, 1.0 + 3e-16, 1.0],
        [-0.0, 0.0, -0.0, 0.0, -0.0],
        [f64::MAX, -f64::MAX, 1.0, -1.0, -f64::MAX],
        [f64::NAN, 0.2, f64::INFINITY, f64::NEG_INFINITY, 0.0],
        [1e300, -1e300, 1e22, -1e22, 3.0],
    ];
    for angles in fixed {
        if let Err(e) = check(&new, &old, &cases, angles) {
            panic!("{e}\n{new}");
        }
    }
    // the overflowing difference stays NaN, as `sin(inf)`; equal angles give `sin = +0`
    let mut out = vec![0.0; cases.len()];
    let y = [f64::MAX, 0.0, -f64::MAX, 0.0, 0.5, 0.0, 0.5, 0.0];
    new.eval(0.0, &y, &[0.0], &mut out);
    assert!(out[0].is_nan() && out[1].is_nan() && out[2].is_nan(), "{out:?}");
    assert_eq!(out[15].to_bits(), 0.0f64.to_bits(), "sin(q3 - q4) at q3 == q4: {out:?}");
    let config = ProptestConfig { cases: 512, ..ProptestConfig::default() };
    // and pairs made equal or a few ulps apart
    let strategy = (prop::array::uniform5(angle()), 0..4usize, 0..8u64);
    let result = TestRunner::new(config).run(&strategy, |(mut angles, tie, ulps)| {
        match tie {
            1 => angles[1] = angles[0],
            2 => angles[2] = f64::from_bits(angles[0].to_bits().wrapping_add(ulps)),
            3 => angles[4] = angles[0] * (1.0 + 1e-12),
            _ => {}
        }
        check(&new, &old, &cases, angles).map_err(|e| TestCaseError::fail(format!("{e}\n{new}")))
    });
    if let Err(e) = result {
        panic!("{e}");
    }
}

/// Not applied where it would not save a call: one pair, neither angle's `sin` or `cos` on the
/// tape (two `sincos` calls for one); and a difference that is not of two inputs keeps its call.
#[test]
fn no_rewrite_without_a_saving() {
    let exprs: Vec<Expr> = ["sin(q1 - q2)", "cos(q1 - q2)", "sin(q1 - q2 - q3)*cos(q1 - q2 - q3)"]
        .iter()
        .map(|e| parse(e).unwrap())
        .collect();
    let new = build(TapeBuilder::new(inputs()).unwrap(), &exprs);
    let old = build(TapeBuilder::without_angle_differences(inputs()).unwrap(), &exprs);
    assert_eq!(new.to_string(), old.to_string());
    assert_eq!(calls(&new), 4);
    // with cos(q1), sin(q2) and cos(q2) on the tape, the pair's two calls become one
    let mut exprs = exprs;
    exprs.extend(["cos(q1)", "sin(q2)*cos(q2)"].iter().map(|e| parse(e).unwrap()));
    let new = build(TapeBuilder::new(inputs()).unwrap(), &exprs);
    let old = build(TapeBuilder::without_angle_differences(inputs()).unwrap(), &exprs);
    assert_eq!((calls(&old), calls(&new)), (7, 6), "{new}");
}

/// `sin(y - x)` is the negation of `sin(x - y)`'s difference, and a product of it added to a
/// sum takes the sign into the sum: `a*sin(q2 - q1)` costs what `a*sin(q1 - q2)` does, no
/// negation of its own (the n-link's forces: one operation per pair).
#[test]
fn a_negated_difference_costs_no_operation_in_a_sum() {
    // every pair's sin and cos one way round, and two angles' own sines
    let mut exprs: Vec<Expr> = Vec::new();
    for j in 1..=4 {
        for k in j + 1..=4 {
            exprs.extend(
                [format!("sin(q{j} - q{k})"), format!("cos(q{j} - q{k})")].map(|e| parse(&e).unwrap()),
            );
        }
    }
    exprs.extend(["sin(q1)", "sin(q3)"].map(|e| parse(e).unwrap()));
    let base = build(TapeBuilder::new(inputs()).unwrap(), &exprs).instructions().len();
    let with = |extra: &str| {
        let mut exprs = exprs.clone();
        exprs.push(parse(extra).unwrap());
        build(TapeBuilder::new(inputs()).unwrap(), &exprs).instructions().len() - base
    };
    // two squares, two products, one sum, whichever way round the differences are; where both
    // terms are negated one negation of the first (`-u + -v` is not `-(u + v)` at zeros: `-0 +
    // 0` is `+0`) and a subtraction of the second
    let forward = with("q1'^2*sin(q1 - q3) + q3'^2*sin(q1 - q4)");
    let mixed = with("q1'^2*sin(q3 - q1) + q3'^2*sin(q1 - q4)");
    let later = with("q1'^2*sin(q1 - q3) + q3'^2*sin(q4 - q1)");
    let backward = with("q1'^2*sin(q3 - q1) + q3'^2*sin(q4 - q1)");
    assert_eq!((forward, mixed, later, backward), (5, 5, 5, 6));
    // and the values within the bound of the plain tape's
    exprs.push(parse("q1'^2*sin(q3 - q1) + q3'^2*sin(q1 - q4) - q2'*sin(q4 - q2)").unwrap());
    let new = build(TapeBuilder::new(inputs()).unwrap(), &exprs);
    let old = build(TapeBuilder::without_angle_differences(inputs()).unwrap(), &exprs);
    assert!(calls(&new) < calls(&old), "rewritten: {new}");
    let mut rng = 0x9e37_79b9_7f4a_7c15u64;
    let mut next = || {
        rng ^= rng << 13;
        rng ^= rng >> 7;
        rng ^= rng << 17;
        (rng >> 11) as f64 / (1u64 << 53) as f64 * 8.0 - 4.0
    };
    for _ in 0..200 {
        let y: Vec<f64> = (0..8).map(|_| next()).collect();
        let p = [next()];
        let (mut a, mut b) = (vec![0.0; exprs.len()], vec![0.0; exprs.len()]);
        new.eval(0.0, &y, &p, &mut a);
        old.eval(0.0, &y, &p, &mut b);
        let (a, b) = (a[exprs.len() - 1], b[exprs.len() - 1]);
        // three terms of at most 16 each, each factor within 8u + 8u of its own
        assert!((a - b).abs() <= 64.0 * 16.0 * U * 3.0, "{a} vs {b} at {y:?}");
    }
}
