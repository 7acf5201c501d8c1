//! Cancellation of a quotient by a common factor that only a relation of its kernels reveals
//! (`cos(x)^2 = 1 - sin(x)^2`, `sqrt(c)^2 = c`, `abs(x)^2 = x^2`): the free-ring gcd of the
//! reduced numerator and denominator is 1, the factor appears once the denominator is
//! multiplied by its conjugate. Issue 12, item 1: "cancellation by polynomial gcd wherever a
//! quotient is built (normal form, exact solve)". Every expected form is written by hand and
//! checked against the input numerically at points of its domain, as well as by the normal form.

use motus_expr::linsolve::{Row, reduce};
use motus_expr::{Assumptions, Expr, Normalizer, Symbol, parse};

/// Deterministic points: each symbol drawn in `[lo, hi)` by a small linear congruential
/// generator (no dependency, the same points every run).
fn points(n: usize, lo: f64, hi: f64) -> Vec<Vec<f64>> {
    let mut state: u64 = 0x2545_f491_4f6c_dd1d;
    let mut next = move || {
        state = state.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
        lo + (hi - lo) * ((state >> 11) as f64 / (1u64 << 53) as f64)
    };
    (0..n).map(|_| (0..4).map(|_| next()).collect()).collect()
}

/// `a` and `b` agree at 50 points with every symbol (of `names`) in `[lo, hi)`.
fn agree_numerically(a: &Expr, b: &Expr, names: &[&str], lo: f64, hi: f64) {
    let mut compared = 0;
    for p in points(50, lo, hi) {
        let env = |s: Symbol| names.iter().position(|n| *n == s.name()).map(|i| p[i]);
        let (x, y) = (a.eval(&env).expect("defined"), b.eval(&env).expect("defined"));
        assert!((x - y).abs() <= 1e-9 * (1.0 + x.abs()), "{a} = {x} but {b} = {y} at {p:?}");
        compared += 1;
    }
    assert_eq!(compared, 50);
}

/// The normal form of `input` is `expected` (a polynomial: the denominator cancelled
/// entirely), and both agree numerically.
fn cancels_to(input: &str, expected: &str, names: &[&str], lo: f64, hi: f64) {
    let (e, want) = (parse(input).unwrap(), parse(expected).unwrap());
    let real = Assumptions::real();
    let mut nz = Normalizer::new(&real);
    let got = nz.normalize(&e);
    assert!(got.denominator().is_one(), "{input}: denominator {} survives", got.denominator().to_expr());
    assert_eq!(got, nz.normalize(&want), "{input}: {} is not {expected}", got.to_expr());
    agree_numerically(&e, &want, names, lo, hi);
    agree_numerically(&got.to_expr(), &want, names, lo, hi);
}

#[test]
fn a_root_in_the_denominator() {
    cancels_to("(c - a^2)/(sqrt(c) - a)", "sqrt(c) + a", &["a", "c"], 0.1, 0.9);
    cancels_to("(x^2 - y)*z/(x*z - sqrt(y)*z)", "x + sqrt(y)", &["x", "y", "z"], 1.1, 1.9);
    cancels_to("(w^2 - u - 1)/(w + sqrt(u + 1))", "w - sqrt(u + 1)", &["u", "w"], 0.1, 0.9);
}

#[test]
fn a_cosine_in_the_denominator() {
    cancels_to("(1 - sin(x)^2)/cos(x)", "cos(x)", &["x"], 0.1, 1.4);
    cancels_to("g*sin(x)^2/(l*cos(x) + l)", "g*(1 - cos(x))/l", &["g", "l", "x"], 0.1, 1.4);
    cancels_to("(cosh(t)^2 - 1)/sinh(t)", "sinh(t)", &["t"], 0.1, 1.4);
    cancels_to("sinh(t)^2/(cosh(t) - 1)", "cosh(t) + 1", &["t"], 0.1, 1.4);
}

#[test]
fn an_absolute_value_in_the_denominator() {
    cancels_to("(x^2 - 1)/(abs(x) - 1)", "abs(x) + 1", &["x"], 1.5, 3.0);
}

/// Without a common factor the quotient keeps its form: no conjugate is multiplied in.
#[test]
fn no_common_factor_keeps_the_quotient() {
    let real = Assumptions::real();
    let mut nz = Normalizer::new(&real);
    for (input, den) in
        [("sin(x)/cos(x)", "cos(x)"), ("1/(sqrt(c) - a)", "sqrt(c) - a"), ("x/(abs(x) + 1)", "abs(x) + 1")]
    {
        let got = nz.normalize(&parse(input).unwrap());
        let want = nz.normalize(&parse(den).unwrap());
        assert_eq!(got.denominator().to_expr(), want.numerator().to_expr(), "{input}");
    }
}

/// The exact solve builds its quotients with the same arithmetic: a pivot `sqrt(c) - a`
/// against the right side `c - a^2` leaves no denominator.
#[test]
fn the_exact_solve_cancels_through_the_conjugate() {
    let real = Assumptions::real();
    let mut nz = Normalizer::new(&real);
    let mut n = |s: &str| nz.normalize(&parse(s).unwrap());
    // (sqrt(c) - a) X = c - a^2,  cos(x) X + Y = 1 - sin(x)^2
    let rows = vec![
        Row::dense(vec![n("sqrt(c) - a"), n("0")], n("c - a^2")),
        Row::dense(vec![n("cos(x)"), n("1")], n("1 - sin(x)^2")),
    ];
    let (want_x, want_y) = (n("a + sqrt(c)"), n("cos(x)^2 - cos(x)*(a + sqrt(c))"));
    let solution = reduce(&mut nz, rows, 2, |_| (0, 0)).solution().expect("unique");
    assert!(solution[0].denominator().is_one(), "X = {}", solution[0].to_expr());
    assert!(solution[1].denominator().is_one(), "Y = {}", solution[1].to_expr());
    assert_eq!(solution[0], want_x);
    assert_eq!(solution[1], want_y);
    let names = ["a", "c", "x"];
    agree_numerically(&solution[0].to_expr(), &parse("(c - a^2)/(sqrt(c) - a)").unwrap(), &names, 0.1, 0.9);
    agree_numerically(
        &solution[1].to_expr(),
        &parse("1 - sin(x)^2 - cos(x)*(c - a^2)/(sqrt(c) - a)").unwrap(),
        &names,
        0.1,
        0.9,
    );
}
