//! Roots of perfect squares and inverse compositions in the normal form (issue 12, item 2):
//! `sqrt(w^2*v) = abs(w)*sqrt(v)`, `abs(u)/u = sign(u)`, `cos(acos(u)) = u`, … Each identity
//! is checked twice: by the normal form (both sides get the same one) and numerically at
//! pseudo-random points, among them points where the sign of `u` changes (`u = 0`), where the
//! rewritten side must have a value wherever the written side has one (never fewer points).

use motus_expr::{Assumptions, Expr, Symbol, parse};

fn e(src: &str) -> Expr {
    parse(src).unwrap_or_else(|err| panic!("{src}: {err:?}"))
}

/// A small deterministic generator (numbers in [-3, 3)), so every run checks the same points.
struct Points(u64);

impl Points {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
        ((self.0 >> 11) as f64 / (1u64 << 53) as f64) * 6.0 - 3.0
    }
}

/// Values of `x`, `y`, `z` (positive ones made positive): random points, and points on
/// `x + y = 0`, `x = 0`, `x = ±1` (where the identities change sign or meet a domain's edge).
fn points(positive: &[&str]) -> Vec<[(Symbol, f64); 3]> {
    let mut g = Points(0x5eed_0012);
    let mut out = Vec::new();
    for i in 0..60 {
        let (mut x, mut y, z) = (g.next(), g.next(), g.next());
        match i % 6 {
            0 => y = -x,
            1 => x = 0.0,
            2 => x = if g.next() > 0.0 { 1.0 } else { -1.0 },
            3 => x /= 3.0, // inside [-1, 1] for asin, acos
            _ => {}
        }
        let fix = |name: &str, v: f64| if positive.contains(&name) { v.abs() + 0.05 } else { v };
        out.push([
            (Symbol::new("x"), fix("x", x)),
            (Symbol::new("y"), fix("y", y)),
            (Symbol::new("z"), fix("z", z)),
        ]);
    }
    out
}

fn eval(ex: &Expr, p: &[(Symbol, f64); 3]) -> Option<f64> {
    ex.eval(&|s| p.iter().find(|(q, _)| *q == s).map(|(_, v)| *v)).ok()
}

/// `input` and `want` have the same normal form; the normal form of `input` has a value
/// wherever `input` has one, equal to it; returns how many points were compared.
fn check(input: &str, want: &str, positive: &[&str]) -> usize {
    let assumptions = Assumptions::positive(positive.iter().map(|s| Symbol::new(s)));
    let (a, b) = (e(input), e(want));
    let (na, nb) = (a.normal(&assumptions), b.normal(&assumptions));
    assert_eq!(na, nb, "{input}: normal form {na}, expected that of {want} ({nb})");
    assert!(a.equivalent(&b, &assumptions), "{input} and {want} not equivalent");
    let mut compared = 0;
    for p in points(positive) {
        let Some(v) = eval(&a, &p) else { continue };
        let got = eval(&na, &p)
            .unwrap_or_else(|| panic!("{input} = {v} at {p:?}, but its normal form {na} has no value"));
        let w = eval(&b, &p).expect("the expected form has a value where the input has one");
        let tol = 1e-9 * v.abs().max(1.0);
        assert!(
            (got - v).abs() <= tol && (w - v).abs() <= tol,
            "{input} = {v}, normal form {got}, {want} = {w} at {p:?}"
        );
        compared += 1;
    }
    assert!(compared >= 20, "{input}: only {compared} points compared");
    compared
}

#[test]
fn square_roots_of_perfect_squares_are_absolute_values() {
    check("sqrt(x^2 + 2*x*y + y^2)", "abs(x + y)", &[]);
    check("sqrt(x^2 - 2*x*y + y^2)", "abs(x - y)", &[]);
    check("sqrt(4*x^2 + 12*x*y + 9*y^2)", "abs(2*x + 3*y)", &[]);
    check("sqrt(x^4 + 2*x^2*y + y^2)", "abs(x^2 + y)", &[]);
    check("sqrt(x^2/4 + x*y + y^2)", "abs(x/2 + y)", &[]);
    // kernels are variables: the square of a sum of a sine and a symbol
    check("sqrt(sin(z)^2 + 2*sin(z)*x + x^2)", "abs(sin(z) + x)", &[]);
    // odd powers of the root
    check("(x^2 + 2*x*y + y^2)^(3/2)", "abs(x + y)^3", &[]);
    check("(x^2 + 2*x*y + y^2)^(-1/2)", "1/abs(x + y)", &[]);
}

#[test]
fn square_factors_come_out_of_roots_where_the_rest_is_nonnegative() {
    check("sqrt((x + y)^2*(1 + z^2))", "abs(x + y)*sqrt(1 + z^2)", &[]);
    check("sqrt((x + y)^2*z)", "abs(x + y)*sqrt(z)", &["z"]);
    check("sqrt(x^3 + 2*x^2*y + x*y^2)", "abs(x + y)*sqrt(x)", &["x"]);
    check("sqrt((x - y)^4*(x + z))", "(x - y)^2*sqrt(x + z)", &["x", "z"]);
    // with z of either sign the root keeps its value 0 on x + y = 0, z < 0: not split
    let real = Assumptions::real();
    let n = e("sqrt((x + y)^2*z)").normal(&real);
    let at = [(Symbol::new("x"), 1.0), (Symbol::new("y"), -1.0), (Symbol::new("z"), -2.0)];
    assert_eq!(eval(&n, &at), Some(0.0), "{n}");
}

#[test]
fn roots_of_squares_of_provably_nonnegative_sums_are_the_sums() {
    check("sqrt(x^2 + 2*x*y + y^2)", "x + y", &["x", "y"]);
    check("sqrt(x^2 + 2*x*y + y^2)*z", "(x + y)*z", &["x", "y"]);
    // a nonnegative sum of positive symbols, and one that is not known to be
    check("sqrt(x^2 - 2*x*y + y^2)", "abs(x - y)", &["x", "y"]);
}

#[test]
fn absolute_value_over_its_argument_is_the_sign() {
    check("abs(x + y)/(x + y)", "sign(x + y)", &[]);
    check("(x + y)/abs(x + y)", "sign(x + y)", &[]);
    check("abs(x)/x", "sign(x)", &[]);
    check("x/abs(x)", "sign(x)", &[]);
    check("z*abs(x - y)/(x - y) + 1", "z*sign(x - y) + 1", &[]);
    check("abs(x + y)/((x + y)*(z^2 + 1))", "sign(x + y)/(z^2 + 1)", &[]);
    check("sqrt(x^2 + 2*x*y + y^2)/(x + y)", "sign(x + y)", &[]);
    check("(x + y)/sqrt(x^2 + 2*x*y + y^2)", "sign(x + y)", &[]);
    // (abs(u)/u)^2 = abs(u)^2/u^2 = 1 is still decided (abs(u)^2 = u^2 first)
    check("abs(x + y)^2/(x + y)^2", "1", &[]);
}

#[test]
fn the_sign_is_defined_where_the_quotient_is_not() {
    // at u = 0 the quotient abs(u)/u has no value and its normal form sign(u) is 0: defined
    // at more points, never fewer
    let real = Assumptions::real();
    let q = e("abs(x + y)/(x + y)");
    let n = q.normal(&real);
    let at = [(Symbol::new("x"), 1.5), (Symbol::new("y"), -1.5), (Symbol::new("z"), 0.0)];
    assert_eq!(eval(&q, &at), None);
    assert_eq!(eval(&n, &at), Some(0.0));
}

#[test]
fn inverse_compositions_are_exact() {
    check("cos(acos(x))", "x", &[]);
    check("sin(asin(x))", "x", &[]);
    check("sin(acos(x))", "sqrt(1 - x^2)", &[]);
    check("cos(asin(x))", "sqrt(1 - x^2)", &[]);
    check("tan(atan(x))", "x", &[]);
    check("sin(atan(x))", "x/sqrt(1 + x^2)", &[]);
    check("cos(atan(x))", "1/sqrt(1 + x^2)", &[]);
    check("exp(log(x))", "x", &["x"]);
    check("exp(log(x + y))", "x + y", &["x", "y"]);
    // odd functions: the sign comes out first
    check("sin(asin(-x))", "-x", &[]);
    check("sin(atan(-x))", "-x/sqrt(1 + x^2)", &[]);
    // multiple angles through the addition theorems: cos(2*acos(x)) = 2*x^2 - 1 (Chebyshev)
    check("cos(2*acos(x))", "2*x^2 - 1", &[]);
    check("sin(2*atan(x))", "2*x/(1 + x^2)", &[]);
    // of a quotient (the bead in a tube: cos(theta) = g/(Omega^2*a))
    check("sin(acos(x/(y^2*z)))^2", "1 - x^2/(y^4*z^2)", &["y", "z"]);
    check("cos(acos(x/(y^2*z)))", "x/(y^2*z)", &["y", "z"]);
}

#[test]
fn undefined_stays_undefined() {
    let real = Assumptions::real();
    for src in [
        "sin(acos(2))",
        "cos(asin(-3))",
        "abs(x - x)/(x - x)",
        "sqrt(x^2 + 2*x*y + y^2)/(x + y - x - y)",
        "exp(log(x - x))",
    ] {
        assert!(e(src).is_undefined_under(&real), "{src} has a value: {}", e(src).normal(&real));
    }
    // a root with no value off u = 0 is not turned into one with no value anywhere:
    // sqrt(-(x + y)^2) is 0 on x + y = 0, and abs(x + y)*sqrt(-1) would be nowhere real
    let n = e("sqrt(-(x^2 + 2*x*y + y^2))").normal(&real);
    let at = [(Symbol::new("x"), 1.0), (Symbol::new("y"), -1.0), (Symbol::new("z"), 0.0)];
    assert_eq!(eval(&n, &at), Some(0.0), "{n}");
}

#[test]
fn sums_that_are_not_squares_keep_their_roots() {
    let real = Assumptions::real();
    for src in ["sqrt(x^2 + y^2)", "sqrt(x^2 + 2*x*y + 2*y^2)", "sqrt(1 - x^2)", "sqrt(x^2*y + 1)"] {
        let n = e(src).normal(&real);
        assert!(!n.to_string().contains("abs"), "{src}: {n}");
        assert!(n.equivalent(&e(src), &real));
    }
}

#[test]
fn products_of_a_sign_and_an_absolute_value_reduce() {
    // identities at every real point, u = 0 included
    check("abs(x + y)*sign(x + y)", "x + y", &[]);
    check("abs(x)*sign(x)", "x", &[]);
    check("sign(x - y)^3", "sign(x - y)", &[]);
    check("1/abs(x + y)", "sign(x + y)/(x + y)", &[]);
    // the spring between two blocks: -k*(|d| - L)*d/|d| with d = x + y
    check("-z*(abs(x + y) - 2)*(x + y)/abs(x + y)", "z*(2*sign(x + y) - x - y)", &[]);
    check("-z*(sqrt((x + y)^2) - 2)*(x + y)/sqrt((x + y)^2)", "z*(2*sign(x + y) - x - y)", &[]);
}

#[test]
fn powers_of_signs_reduce_in_quotients_too() {
    // a settled quotient times a sign: the product of signs is still reduced
    check("sign(x)^2/(y^2 + 1)*sign(x)", "sign(x)/(y^2 + 1)", &[]);
    check("abs(x)/(y^2 + 1)*sign(x)", "x/(y^2 + 1)", &[]);
}
