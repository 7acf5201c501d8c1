//! Faster lowering (issue 16, item 2): a divisor that varies and divides several values is
//! inverted once (`n / d` as `n * (1/d)`), the base of an even power is taken in one
//! orientation (`(x2 - x1)^2` as `(x1 - x2)^2`, so both ends of a spring share its length), and
//! the sign of a negative sum joins a product's hoisted factor. Oracles: the unoptimised tape
//! (`TapeBuilder::unoptimised`, which rewrites the same quotients by value numbering and
//! shares nothing: the same bits), `motus_expr`'s own evaluation of the tree within its error
//! bound, native code bit for bit, and the operation counts of the 16-particle chain.
//! (The optimised builder is `TapeBuilder::without_angle_differences`: that rewrite changes
//! bits, within the bound tests/angle_differences.rs checks.)

use std::sync::atomic::{AtomicUsize, Ordering::Relaxed};

use motus_compile::{CompileError, FirstOrderSystem, Inputs, Op, Tape, TapeBuilder};
use motus_expr::strategy::arb_expr;
use motus_expr::{Expr, Symbol, parse};
use proptest::prelude::*;
use proptest::test_runner::TestRunner;

#[path = "../../../tests/common/chain.rs"]
mod chain_file;

/// The symbols of `arb_expr`: `x, x', y, z` states, `a` a parameter.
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

/// Outputs that share a divisor `d` and square a difference both ways round:
/// `e_k / d`, `e_0 * (x - y)^2 / d`, `(y - x)^2 - e_1`, `-(e_0 + x)/a`.
fn sharing(exprs: &[Expr], d: &Expr) -> Vec<Expr> {
    let recip = Expr::powi(d.clone(), -1);
    let mut out: Vec<Expr> = exprs.iter().map(|e| Expr::mul(vec![e.clone(), recip.clone()])).collect();
    let xy = parse("(x - y)^2").expect("parses");
    let yx = parse("(y - x)^2").expect("parses");
    out.push(Expr::mul(vec![exprs[0].clone(), xy, recip]));
    out.push(Expr::add(vec![yx, Expr::mul(vec![Expr::int(-1), exprs[1].clone()])]));
    let neg_sum =
        Expr::mul(vec![Expr::int(-1), Expr::add(vec![exprs[0].clone(), parse("x").expect("parses")])]);
    out.push(Expr::mul(vec![neg_sum, parse("1/a").expect("parses")]));
    out
}

/// Both tapes, or `None` for a constant beyond `f64`.
fn tapes(exprs: &[Expr]) -> Option<(Tape, Tape)> {
    let build = |mut b: TapeBuilder| -> Result<Tape, CompileError> {
        let values = exprs.iter().map(|e| b.expr(e, "output")).collect::<Result<Vec<_>, CompileError>>()?;
        b.tape(&values)
    };
    match (
        build(TapeBuilder::without_angle_differences(inputs()).unwrap()),
        build(TapeBuilder::unoptimised(inputs()).unwrap()),
    ) {
        (Ok(optimised), Ok(reference)) => Some((optimised, reference)),
        (Err(CompileError::OutOfRange(_)), Err(CompileError::OutOfRange(_))) => None,
        (a, b) => panic!("the builders disagree: {:?} against {:?}", a.err(), b.err()),
    }
}

fn point() -> impl Strategy<Value = ([f64; 4], f64)> {
    (prop::array::uniform4(-3.0f64..3.0), prop::sample::select(vec![-2.5, -0.5, 0.75, 3.0]))
}

fn same(u: f64, v: f64) -> bool {
    u.to_bits() == v.to_bits() || (u.is_nan() && v.is_nan())
}

fn count(tape: &Tape, op: Op) -> usize {
    tape.instructions().iter().filter(|i| i.op == op).count()
}

/// The rewritten quotients give the unoptimised tape's bits (interpreter, bound, and native
/// code with feature `jit`) and `motus_expr`'s value within its error bound; the optimised
/// tape divides less often than the unoptimised one in at least a third of the cases (it
/// inverts a shared divisor once). Counted: at least 60% of the tapes and of the values compared.
#[test]
fn shared_divisors_give_the_unoptimised_bits_and_the_trees_values() {
    let (compared, skipped, shared) = (AtomicUsize::new(0), AtomicUsize::new(0), AtomicUsize::new(0));
    let (values, no_value) = (AtomicUsize::new(0), AtomicUsize::new(0));
    let config = ProptestConfig { cases: 256, failure_persistence: None, ..ProptestConfig::default() };
    let strategy = (prop::collection::vec(arb_expr(), 2..5), arb_expr(), prop::collection::vec(point(), 5));
    let result = TestRunner::new(config).run(&strategy, |(exprs, d, points)| {
        let outputs = sharing(&exprs, &d);
        let Some((optimised, reference)) = tapes(&outputs) else {
            skipped.fetch_add(1, Relaxed);
            return Ok(());
        };
        if count(&optimised, Op::Div) < count(&reference, Op::Div) {
            shared.fetch_add(1, Relaxed);
        }
        #[cfg(feature = "jit")]
        let native = optimised.jit().expect("native code");
        let n = outputs.len();
        let (mut a, mut b, mut c) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        let mut bound = optimised.bind(&[0.0]).expect("one parameter");
        for (y, p) in points {
            reference.eval(0.0, &y, &[p], &mut a);
            optimised.eval(0.0, &y, &[p], &mut b);
            bound.set_parameters(&[p]).expect("one parameter");
            bound.call(0.0, &y, &mut c);
            #[cfg(feature = "jit")]
            {
                let mut j = vec![0.0; n];
                native.eval(0.0, &y, &[p], &mut j);
                for k in 0..n {
                    prop_assert!(same(a[k], j[k]), "{}: native {} against {}", outputs[k], j[k], a[k]);
                }
            }
            let env = env(y, p);
            for k in 0..n {
                prop_assert!(
                    same(a[k], b[k]) && same(a[k], c[k]),
                    "{} at {y:?}, a = {p}: unoptimised {}, optimised {}, bound {}\n{optimised}",
                    outputs[k],
                    a[k],
                    b[k],
                    c[k]
                );
                let Ok((v, err)) = outputs[k].eval_with_error(&env) else {
                    no_value.fetch_add(1, Relaxed);
                    continue;
                };
                if !v.is_finite() || !err.is_finite() {
                    no_value.fetch_add(1, Relaxed);
                    continue;
                }
                // `n * (1/d)` rounds once more than `n / d`: one more ulp of the value
                let tolerance = 16.0 * err + 10.0 * f64::EPSILON * v.abs() + 1e-300;
                prop_assert!(
                    (b[k] - v).abs() <= tolerance,
                    "{} at {y:?}, a = {p}: tape {}, eval {v} ± {err}\n{optimised}",
                    outputs[k],
                    b[k]
                );
                values.fetch_add(1, Relaxed);
            }
        }
        compared.fetch_add(1, Relaxed);
        Ok(())
    });
    if let Err(e) = result {
        panic!("{e}");
    }
    let (c, s, h) = (compared.load(Relaxed), skipped.load(Relaxed), shared.load(Relaxed));
    let (v, nv) = (values.load(Relaxed), no_value.load(Relaxed));
    eprintln!(
        "shared divisors: {} tapes, {c} compared ({h} with fewer divisions), {s} skipped; {v} values against eval, {nv} without one",
        c + s
    );
    assert!(c * 10 >= (c + s) * 6, "only {c} of {} tapes compared", c + s);
    assert!(v * 10 >= (v + nv) * 6, "only {v} of {} values compared with eval", v + nv);
    assert!(h * 3 >= c, "only {h} of {c} tapes divided less often");
}

/// The premise of the orientation: `(a - b)^2` and `(b - a)^2` have the same bits for every
/// pair, signed zeros, infinities and subnormals included.
#[test]
fn a_square_of_a_difference_does_not_depend_on_its_orientation() {
    let specials =
        [0.0, -0.0, 1e-310, -1e-310, f64::MAX, -f64::MAX, f64::INFINITY, f64::NEG_INFINITY, 1.0, 3.0];
    for a in specials {
        for b in specials {
            assert!(same((a - b) * (a - b), (b - a) * (b - a)), "{a}, {b}");
        }
    }
    let config = ProptestConfig { cases: 4096, failure_persistence: None, ..ProptestConfig::default() };
    let result = TestRunner::new(config).run(&(any::<f64>(), any::<f64>()), |(a, b)| {
        prop_assert!(same((a - b) * (a - b), (b - a) * (b - a)), "{a}, {b}");
        Ok(())
    });
    if let Err(e) = result {
        panic!("{e}");
    }
}

/// The 16-particle chain: one square root and one division per spring (16 springs: the
/// origin to P1 and 15 between neighbours) in the per-call code, where the derived equations
/// write each spring's length and quotient six times (three coordinates at both ends):
/// before this lowering the tape took 31 square roots and 96 divisions, 739 instructions.
/// At random states, the tape agrees with the equations' tree evaluation within its error
/// bound and (feature `jit`) native code gives the interpreter's bits.
#[test]
fn the_chain_takes_one_square_root_and_one_division_per_spring() {
    let model = motus_model::parse_model("chain", &chain_file::chain_model(16)).expect("model");
    let eom = motus_model::derive_model(&model).expect("derives");
    let sys = FirstOrderSystem::from_equations(&eom, model.problem.time, &model.parameter_values())
        .expect("compiles");
    let tape = sys.tape();
    assert_eq!(count(tape, Op::Sqrt), 16, "{tape}");
    assert_eq!(count(tape, Op::Div), 16, "{tape}");
    assert!(tape.instructions().len() <= 610, "{} instructions", tape.instructions().len());
    #[cfg(feature = "jit")]
    let native = sys.jit_rhs().expect("native code");
    let names: Vec<Symbol> = sys.states().to_vec();
    let params: Vec<(Symbol, f64)> = model.parameter_values().iter().map(|(p, v)| (*p, *v)).collect();
    let mut rng = 0x9e37_79b9_7f4a_7c15u64;
    let mut next = || {
        rng ^= rng << 13;
        rng ^= rng >> 7;
        rng ^= rng << 17;
        (rng >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut compared = 0;
    for _ in 0..20 {
        let y: Vec<f64> = (0..names.len()).map(|_| 4.0 * next() - 2.0).collect();
        let mut out = vec![0.0; y.len()];
        sys.rhs(0.0, &y, &mut out);
        #[cfg(feature = "jit")]
        {
            let mut j = vec![0.0; y.len()];
            native.call(0.0, &y, &mut j);
            assert!(out.iter().zip(&j).all(|(u, v)| same(*u, *v)), "native {j:?} against {out:?}");
        }
        let env = |s: Symbol| {
            names
                .iter()
                .position(|n| *n == s)
                .map(|k| y[k])
                .or_else(|| params.iter().find(|(p, _)| *p == s).map(|(_, v)| *v))
        };
        for eq in &eom.equations {
            let k = names.iter().position(|n| *n == eq.coordinate).expect("a state") + 1;
            let (v, err) = eq.rhs.eval_with_error(&env).expect("a value");
            let tolerance = 16.0 * err + 10.0 * f64::EPSILON * v.abs();
            assert!(
                (out[k] - v).abs() <= tolerance,
                "{}'': tape {}, eval {v} ± {err}",
                eq.coordinate,
                out[k]
            );
            compared += 1;
        }
    }
    assert_eq!(compared, 20 * 48);
}

/// A case the property test found: `(x + x - 1)^2` written twice. The builder that does not
/// share made a new `x + x` for the second, and orienting a difference by node (not by value
/// number) squared `1 - (x + x)` there: a divisor the value numbering did not recognise, so
/// one quotient stayed a division and its bits differed by an ulp.
#[test]
fn a_repeated_divisor_is_oriented_alike_in_both_builders() {
    let x = parse("x").expect("parses");
    let outputs = sharing(&[x.clone(), x], &parse("(x + x - 1)^2").expect("parses"));
    let (optimised, reference) = tapes(&outputs).expect("tapes");
    assert_eq!(count(&optimised, Op::Div), 1, "{optimised}");
    assert!(reference.to_string().lines().all(|l| !l.contains("div x")), "{reference}");
    let (mut a, mut b) = (vec![0.0; outputs.len()], vec![0.0; outputs.len()]);
    let y = [0.5400899063546976, 0.0, 0.0, 0.0];
    reference.eval(0.0, &y, &[-2.5], &mut a);
    optimised.eval(0.0, &y, &[-2.5], &mut b);
    assert!(a.iter().zip(&b).all(|(u, v)| same(*u, *v)), "{a:?} against {b:?}");
}
