//! The factoring pass on the normal form (what `motus derive` prints), issue 12 item 1 and
//! the polynomial side of the presentation: a numerator split into the parts that cancel
//! against the denominator, a multiple of a radicand merged with its root, perfect squares.
//!
//! Each case gives the input (the form derive printed before), the form the factoring must
//! now give, and where the chapter prints one, the book's form. Every result is checked
//! equivalent to the input by the normal form AND by evaluation at 40 points of the input's
//! domain (a fixed-seed generator; points where the input has no value are skipped, counted,
//! and at least 30 must be compared), and its cost (`motus_simplify::cost`) is at most the
//! input's and the book form's.

use motus_expr::{Assumptions, Expr, Symbol, parse};
use motus_simplify::cost;
use motus_simplify::factor::factor_assuming;

/// The factored normal form, as derive computes it (`factor` of the normal form).
fn factored(input: &Expr, assumptions: &Assumptions) -> Expr {
    factor_assuming(&input.normal(assumptions), assumptions)
}

/// Symbols drawn in `[1, 2)` whatever the range of the others (a length `l` above `x`, the
/// speed of light `c` above `x'`).
const LARGE: [&str; 2] = ["l", "c"];

/// Values of `a` and `b` at 40 points with every symbol in `[lo, hi)` (those of [`LARGE`] in
/// `[1, 2)`; fixed seed), where `a` is defined; at least 30 compared.
fn agree_numerically(a: &Expr, b: &Expr, lo: f64, hi: f64) {
    let mut state: u64 = 0x9e37_79b9_7f4a_7c15;
    let mut next = move || {
        state = state.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
        lo + (hi - lo) * ((state >> 11) as f64 / (1u64 << 53) as f64)
    };
    let names: Vec<Symbol> = a.symbols();
    let mut compared = 0;
    for _ in 0..40 {
        let values: Vec<f64> = names
            .iter()
            .map(|n| if LARGE.contains(&n.name()) { 1.0 + (next() - lo) / (hi - lo) } else { next() })
            .collect();
        let env = |s: Symbol| names.iter().position(|n| *n == s).map(|i| values[i]);
        let Ok(x) = a.eval(&env) else { continue };
        let y = b.eval(&env).unwrap_or_else(|e| panic!("{b} has no value ({e:?}) where {a} = {x}"));
        assert!((x - y).abs() <= 1e-9 * (1.0 + x.abs()), "{a} = {x} but {b} = {y} at {values:?}");
        compared += 1;
    }
    assert!(compared >= 30, "only {compared} of 40 points compared for {a}");
}

/// `input` factors to `expected` (printed), equivalent to `input` and to `book` (normal form
/// and values), and no costlier than either.
fn factors_to(input: &str, expected: &str, book: Option<&str>, lo: f64, hi: f64) {
    let real = Assumptions::real();
    let e = parse(input).unwrap();
    let got = factored(&e, &real);
    assert_eq!(got.to_string(), expected, "factor({input})");
    assert!(got.equivalent(&e, &real), "{got} is not {input}");
    agree_numerically(&e, &got, lo, hi);
    assert!(cost(&got) <= cost(&e), "{got} ({}) costlier than {input} ({})", cost(&got), cost(&e));
    if let Some(book) = book {
        let b = parse(book).unwrap();
        // the book's forms take lengths and speeds positive (`sqrt(c^2) = c`)
        let physical = Assumptions::positive(LARGE.iter().map(|n| Symbol::new(n)).collect::<Vec<_>>());
        assert!(got.equivalent(&b, &physical), "{got} is not the book's {book}");
        agree_numerically(&b, &got, lo, hi);
        assert!(
            cost(&got) <= cost(&b),
            "{got} ({}) costlier than the book's {book} ({})",
            cost(&got),
            cost(&b)
        );
    }
}

/// The Cartesian pendulum (examples/pendulum-cartesian.toml; (6.67b) with x = l*sin(phi)):
/// `(1 - x^2/l^2)/(x^2 - l^2) = -1/l^2`, so the acceleration is
/// `x'' = -x*(x'^2/(l^2 - x^2) + g*sqrt(l^2 - x^2)/l^2)` and the tension
/// `T = m*(l*x'^2/(l^2 - x^2) + g*sqrt(l^2 - x^2)/l)` (from `T = m*(l*phi'^2 + g*cos(phi))`).
#[test]
fn the_cartesian_pendulum_splits_its_numerator() {
    // points with x < l: x, x' in [0.1, 0.9), l, g, m in [1, 2)
    factors_to(
        "x*(x'^2 + g*sqrt(l^2 - x^2)*(1 - x^2/l^2))/(x^2 - l^2)",
        "x*(x'^2/(x^2 - l^2) - g*sqrt(l^2 - x^2)/l^2)",
        Some("-x*(x'^2/(l^2 - x^2) + g*sqrt(l^2 - x^2)/l^2)"),
        0.1,
        0.9,
    );
    factors_to(
        "m*(g*sqrt(l^2 - x^2)*(x^2/l - l) - l*x'^2)/(x^2 - l^2)",
        "m*(g*sqrt(l^2 - x^2)/l - l*x'^2/(x^2 - l^2))",
        Some("m*(l*x'^2/(l^2 - x^2) + g*sqrt(l^2 - x^2)/l)"),
        0.1,
        0.9,
    );
}

/// A numerator whose parts do not cancel stays over its denominator.
#[test]
fn a_numerator_that_does_not_cancel_stays_whole() {
    let real = Assumptions::real();
    for s in ["(x + y)/(x - y)", "(a*x + b*sin(y))/(x^2 - y^2)"] {
        let e = parse(s).unwrap();
        let got = factored(&e, &real);
        assert_eq!(got.to_string(), e.normal(&real).to_string(), "{s}");
    }
}

/// Example 6.8's relativistic particle under a constant force: (6.10) with
/// `m = m0/sqrt(1 - x'^2/c^2)` gives `x'' = F0*(1 - x'^2/c^2)^(3/2)/m0`, which is
/// `F0*(c^2 - x'^2)^(3/2)/(c^3*m0)`: `sqrt(c^2 - x'^2)*(1 - x'^2/c^2)` merges once the
/// constant `1/c^2` is out of the sum.
#[test]
fn a_multiple_of_the_radicand_joins_its_root() {
    factors_to("F0*sqrt(c^2 - x'^2)*(1 - x'^2/c^2)/(c*m0)", "F0*(c^2 - x'^2)^(3/2)/(c^3*m0)", None, 0.1, 0.9);
    // the chapter's form, equal for c > 0 only (cheaper, but the factoring takes no root of
    // c^2 without the assumption)
    let got = parse("F0*(c^2 - x'^2)^(3/2)/(c^3*m0)").unwrap();
    let book = parse("F0*(1 - x'^2/c^2)^(3/2)/m0").unwrap();
    assert!(got.equivalent(&book, &Assumptions::positive(vec![Symbol::new("c")])));
    agree_numerically(&book, &got, 0.1, 0.9);
    factors_to("sqrt(u + 1)*(u + 1)", "(u + 1)^(3/2)", None, 0.1, 0.9);
    // a negative multiple and a denominator: sqrt(P)/(-P) = -1/sqrt(P)
    factors_to("sqrt(c^2 - v^2)/(v^2 - c^2)", "-1/sqrt(c^2 - v^2)", None, 0.1, 0.9);
}

/// Two charges' Coulomb force (6.13) divides by the norm cubed: one power. (Derive prints the
/// written form, `((x - a)^2 + y^2)^(3/2)`, merged in motus-mechanics; the normal form has
/// the radicand expanded, so the book's form is cheaper than any factoring of it.)
#[test]
fn the_norm_cubed_is_one_power() {
    factors_to("((x - a)^2 + y^2)*sqrt((x - a)^2 + y^2)", "(a^2 + x^2 + y^2 - 2*a*x)^(3/2)", None, -1.0, 1.0);
}

/// Perfect squares: a disk on a turntable, `x*(Omega^2 + omega^2 + 2*Omega*omega)`; a
/// pendulum on a turning table, `l*(phi'^2 + 2*omega*phi' + omega^2)`.
#[test]
fn perfect_squares_come_out_as_squares() {
    factors_to(
        "x*(Omega^2 + omega^2 + 2*Omega*omega)",
        "x*(Omega + omega)^2",
        Some("(omega + Omega)^2*x"),
        -2.0,
        2.0,
    );
    factors_to(
        "l*(phi'^2 + 2*omega*phi' + omega^2)",
        "l*(phi' + omega)^2",
        Some("l*(phi' + omega)^2"),
        -2.0,
        2.0,
    );
    factors_to("-x^2 + 2*x*y - y^2", "-(x - y)^2", None, -2.0, 2.0);
    factors_to("a^2*x^3 + 2*a*b*x^3 + b^2*x^3", "x^3*(a + b)^2", None, -2.0, 2.0);
    factors_to("x^2 + 2 + 1/x^2", "(x + 1/x)^2", None, 0.5, 2.0);
    factors_to("4*a^2 - 12*a*b + 9*b^2", "(2*a - 3*b)^2", None, -2.0, 2.0);
    // (a + b + c)^2, three roots
    factors_to("a^2 + b^2 + c^2 + 2*a*b + 2*a*c + 2*b*c", "(a + b + c)^2", None, -2.0, 2.0);
}

/// Sums that are not squares stay sums.
#[test]
fn sums_that_are_not_squares_stay() {
    let real = Assumptions::real();
    for s in ["x^2 + y^2", "x^2 + 2*x*y - y^2", "x^2 + x*y + y^2", "a^2 + 4*a*b + 4*b^2 + c^2"] {
        let e = parse(s).unwrap();
        let got = factored(&e, &real);
        assert!(!got.to_string().contains(")^2"), "{s} became {got}");
        assert!(got.equivalent(&e, &real));
    }
}
