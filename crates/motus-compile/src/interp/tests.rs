//! The interpreter against a plain run of the tape.

use motus_expr::strategy::arb_expr;
use motus_expr::{Expr, Symbol, parse};
use proptest::prelude::*;

use super::code::K;
use super::*;
use crate::Inputs;
use crate::tape::{Instr, Op};

fn inputs() -> Inputs {
    let s = Symbol::new;
    Inputs::new(s("t"), vec![s("x"), Symbol::with_order("x", 1), s("y"), s("z")], vec![s("a")])
}

fn tape(srcs: &[&str]) -> Tape {
    let exprs: Vec<Expr> = srcs.iter().map(|e| parse(e).expect("parses")).collect();
    Tape::compile(&exprs, &inputs()).expect("compiles")
}

/// The tape run the plain way: every instruction of the tape, in order, by `Op::apply`
/// over a buffer of its exact size, no accumulator, no pairs.
fn reference(tape: &Tape, t: f64, y: &[f64], p: &[f64]) -> Vec<f64> {
    let mut s = vec![0.0; tape.slot_count()];
    s[0] = t;
    s[1..1 + y.len()].copy_from_slice(y);
    s[1 + y.len()..1 + y.len() + p.len()].copy_from_slice(p);
    let first = tape.first_const();
    s[first..first + tape.consts.len()].copy_from_slice(&tape.consts);
    for i in tape.all_instructions() {
        s[i.dst as usize] = i.op.apply(s[i.a as usize], s[i.b as usize]);
    }
    tape.outputs.iter().map(|o| s[*o as usize]).collect()
}

fn same(a: &[f64], b: &[f64]) -> bool {
    a.len() == b.len()
        && a.iter().zip(b).all(|(u, v)| u.to_bits() == v.to_bits() || (u.is_nan() && v.is_nan()))
}

fn kinds(tape: &Tape) -> Vec<K> {
    tape.code.prelude.iter().chain(&tape.code.body).map(|i| i.k).collect()
}

#[test]
fn chains_run_through_the_accumulator_and_pairs() {
    // x*y, then z*(x*y), its sine, its square, minus x/(x*y*z); x'*y - z, over x
    let t = tape(&["sin(x*y*z)^2 - x/(x*y*z)", "(x'*y - z)/x"]);
    let k = kinds(&t);
    let expected = [
        K::MulSSMulSA { a: 1, b: 3, h: 6, c: 4 },
        K::SinA,
        K::MulAA,
        K::DivSSSubSA { a: 1, b: 6, h: 6, c: 7 },
        K::MulSSSubAS { a: 2, b: 3, h: 7, c: 4 },
        K::DivAS { b: 1 },
    ];
    assert_eq!(k, expected, "{t}");
    let (y, p) = ([0.3, -1.2, 0.7, 2.5], [0.9]);
    let mut out = [0.0; 2];
    t.eval(0.5, &y, &p, &mut out);
    assert!(same(&out, &reference(&t, 0.5, &y, &p)));
}

#[test]
fn unary_heads_and_tails_are_paired() {
    let t = tape(&["sqrt(x - y)", "sqrt(x'*z + y)*x"]);
    let k = kinds(&t);
    assert!(k.contains(&K::SubSSSqrt { a: 1, b: 3, h: 6, c: 0 }), "{k:?}\n{t}");
    assert!(k.iter().any(|k| matches!(k, K::SqrtMulSA { .. } | K::SqrtMulAS { .. })), "{k:?}\n{t}");
    let (y, p) = ([2.3, -1.2, 0.7, 2.5], [0.9]);
    let mut out = [0.0; 2];
    t.eval(0.5, &y, &p, &mut out);
    assert!(same(&out, &reference(&t, 0.5, &y, &p)));
}

#[test]
fn sin_and_cos_of_one_value_are_paired() {
    let t = tape(&["cos(x)*y + sin(x)", "sin(y)", "z*cos(y)", "sin(a)*cos(a)", "sin(x')"]);
    let k = kinds(&t);
    let pairs = k.iter().filter(|k| matches!(k, K::SinCos { .. } | K::CosSin { .. })).count();
    assert_eq!(pairs, 3, "{k:?}\n{t}");
    assert_eq!(t.count(Op::Sin) + t.count(Op::Cos), 7);
    let (y, p) = ([0.3, -1.2, 0.7, 2.5], [0.9]);
    let mut out = [0.0; 5];
    t.eval(0.5, &y, &p, &mut out);
    assert!(same(&out, &reference(&t, 0.5, &y, &p)));
}

/// Pairs respect the slots: no pair when the value is overwritten in between, nor when the
/// later result's slot is read in between (it holds a live value until then).
#[test]
fn pairs_respect_slot_reuse() {
    let i = |op, dst, a, b| Instr { op, dst, a, b };
    let prog = [
        i(Op::Mul, 6, 1, 2),
        i(Op::Sin, 7, 6, 0),
        i(Op::Add, 6, 7, 1), // s6 is another value: cos(s6) below is not sin(s6)'s partner
        i(Op::Cos, 8, 6, 0),
        i(Op::Cos, 9, 7, 0),
        i(Op::Mul, 5, 10, 9), // reads s10 before sin(s7) writes it: no pair for s7
        i(Op::Sin, 10, 7, 0),
        i(Op::Cos, 4, 1, 0),
        i(Op::Mul, 3, 4, 4),
        i(Op::Sin, 0, 1, 0), // pairs with cos(s1)
    ];
    let code = Code::new(&[], &prog, 11);
    let k: Vec<K> = code.body.iter().map(|i| i.k).collect();
    let paired = |x: u32| k.iter().any(|k| matches!(k, K::SinCos { a, .. } | K::CosSin { a, .. } if *a == x));
    assert!(!paired(6) && !paired(7), "{k:?}");
    assert!(k.contains(&K::CosSin { a: 1, o: 0 }), "{k:?}");
    let mut s = vec![0.0; code.len];
    let mut r = vec![0.0; 11];
    for (k, v) in [0.3, 0.4, -1.3, 2.2, 0.1, 0.0, 0.0, 0.0, 0.0, 0.0, 0.7].iter().enumerate() {
        s[k] = *v;
        r[k] = *v;
    }
    run(&code.body, &mut s);
    for i in &prog {
        r[i.dst as usize] = i.op.apply(r[i.a as usize], r[i.b as usize]);
    }
    assert!(same(&s[..11], &r), "{s:?} vs {r:?}");
}

/// `sin` and `cos` computed together (one `sincos` call where the compiler makes one) give
/// the bits of `f64::sin` and `f64::cos` apart, on small, large, huge and special values.
#[test]
fn sin_cos_pairs_are_bit_identical() {
    let t = tape(&["sin(x)", "cos(x)"]);
    assert!(kinds(&t).iter().any(|k| matches!(k, K::SinCos { .. })));
    let mut xs = vec![0.0, -0.0, 1e-300, 1e-10, 0.5, 0.85, 2.4, std::f64::consts::PI, 1e5, 1e8, 1e22, 1e300];
    xs.extend([f64::INFINITY, f64::NEG_INFINITY, f64::NAN, f64::MIN_POSITIVE, f64::MAX]);
    // a deterministic spread over many magnitudes
    let mut u = 0x9e37_79b9_7f4a_7c15u64;
    for _ in 0..20000 {
        u ^= u << 13;
        u ^= u >> 7;
        u ^= u << 17;
        let m = (u >> 11) as f64 / (1u64 << 53) as f64;
        let e = ((u & 0x3f) as i32) - 20;
        xs.push((m - 0.5) * 2f64.powi(e));
    }
    let mut out = [0.0; 2];
    for x in xs.iter().flat_map(|x| [*x, -*x]) {
        t.eval(0.0, &[x, 0.0, 0.0, 0.0], &[0.0], &mut out);
        assert!(same(&out, &[x.sin(), x.cos()]), "{x:e}: {out:?} vs {:?}", [x.sin(), x.cos()]);
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 512, ..ProptestConfig::default() })]

    /// Random tapes: the interpreter (accumulator forms, sin-cos pairs, size classes), bound
    /// or not, gives the bits of the plain run of the tape's instructions.
    #[test]
    fn code_agrees_with_the_plain_run(
        exprs in prop::collection::vec(arb_expr(), 1..8),
        points in prop::collection::vec((prop::array::uniform4(-3.0f64..3.0), -3.0f64..3.0), 4),
    ) {
        let tape = Tape::compile(&exprs, &inputs()).expect("compiles");
        let n = exprs.len();
        let mut bound = tape.bind(&[0.0]).expect("one parameter");
        let (mut a, mut b) = (vec![0.0; n], vec![0.0; n]);
        for (y, p) in points {
            let r = reference(&tape, 0.25, &y, &[p]);
            tape.eval(0.25, &y, &[p], &mut a);
            bound.set_parameters(&[p]).expect("one parameter");
            bound.call(0.25, &y, &mut b);
            prop_assert!(same(&a, &r), "eval {a:?} vs {r:?}\n{tape}");
            prop_assert!(same(&b, &r), "bound {b:?} vs {r:?}\n{tape}");
        }
    }
}
