//! The printer and the parser agree: `parse(&e.to_string()) == Ok(e)` on hand-picked
//! expressions, including every disagreement the property test
//! (`src/parse/tests.rs`, over `strategy::arb_expr`) has found.

use motus_expr::{Expr, Func, Symbol, parse};

fn v(name: &str) -> Expr {
    Expr::var(name)
}

fn q(n: i64, d: i64) -> Expr {
    Expr::rational(n, d)
}

#[track_caller]
fn round_trip(e: Expr) {
    let printed = e.to_string();
    assert_eq!(parse(&printed), Ok(e), "printed as {printed:?}");
}

#[test]
fn signs_quotients_and_powers() {
    let (x, y, z) = (v("x"), v("y"), v("z"));
    let cases = [
        Expr::neg(x.clone()),
        Expr::sub(x.clone(), y.clone()),
        Expr::neg(&x + &y),
        Expr::mul(vec![Expr::neg(&x + &y), z.clone()]),
        Expr::div(x.clone(), Expr::int(2) * y.clone()),
        Expr::div(Expr::int(-1), Expr::int(2) * x.clone()),
        q(3, 2) * x.clone(),
        q(-1, 2) * x.clone(),
        &x + &q(-1, 2),
        Expr::powi(x.clone(), -2),
        Expr::pow(x.clone(), q(-3, 2)),
        Expr::pow(Expr::int(2), q(-1, 2)),
        Expr::pow(Expr::int(-2), q(1, 3)),
        Expr::pow(q(3, 2), x.clone()),
        Expr::pow(Expr::int(-1), y.clone()),
        Expr::pow(Expr::neg(x.clone()), y.clone()),
        Expr::pow(Expr::pow(x.clone(), y.clone()), Expr::int(2)),
        Expr::pow(Expr::pow(x.clone(), y.clone()), Expr::int(-1)),
        Expr::pow(x.clone(), Expr::pow(y.clone(), z.clone())),
        Expr::pow(x.clone(), Expr::powi(y.clone(), -1)),
        Expr::pow(Expr::sqrt(x.clone()), y.clone()),
        Expr::pow(Expr::powi(x.clone(), 2), q(-1, 2)),
        Expr::pow(Expr::int(2) * x.clone(), q(-1, 3)),
        Expr::sqrt(Expr::int(-1)),
        Expr::div(Expr::one(), Expr::sqrt(Expr::int(2)) * Expr::sqrt(Expr::int(3))),
        Expr::powi(Expr::int(2), -5000),
        Expr::pi() * q(1, 2),
        Expr::call(Func::Atan2, vec![y.clone(), -&x]),
        Expr::sym(Symbol::with_order("x", 3)) - Expr::sym(Symbol::with_order("x", 1)),
    ];
    for e in cases {
        round_trip(e);
    }
}

/// Found by the property test: a product with a coefficient and a power of zero,
/// `Mul[1/2, x, Pow[0, -1]]`, printed as `x/(2*0)`, which reads back as `x/0` (the `2*0`
/// folds to `0`). Powers of zero with negative exponents are now printed as powers.
#[test]
fn negative_powers_of_zero() {
    let x = v("x");
    let zero = Expr::zero();
    round_trip(Expr::mul(vec![q(1, 2), x.clone(), Expr::powi(zero.clone(), -1)]));
    round_trip(Expr::powi(zero.clone(), -1));
    round_trip(Expr::powi(zero.clone(), -2));
    round_trip(Expr::pow(zero.clone(), q(-1, 2)));
    round_trip(Expr::pow(x.clone(), Expr::div(x.clone(), Expr::int(2) * zero.clone())));
    round_trip(Expr::mul(vec![Expr::powi(zero.clone(), -1), Expr::powi(zero.clone(), -1)]));
    round_trip(Expr::mul(vec![Expr::powi(zero.clone(), -1), Expr::powi(x, -1)]));
}

/// Constants are printed in full, however large, and read back.
#[test]
fn large_constants() {
    let big = parse("2^4096").unwrap();
    round_trip(big.clone());
    round_trip(Expr::powi(big.clone(), 4096));
    round_trip(Expr::div(v("x"), big));
}
