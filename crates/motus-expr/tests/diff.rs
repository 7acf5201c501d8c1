//! Differentiation checked against central finite differences at random points, and the
//! chain rule through coordinates.

use motus_expr::strategy::{arb_expr, symbols};
use motus_expr::{Assumptions, Expr, Symbol, TimeDerivative, parse};
use std::sync::atomic::{AtomicUsize, Ordering::Relaxed};

use proptest::prelude::*;
use proptest::test_runner::TestRunner;

fn at(e: &Expr, point: &[(Symbol, f64)]) -> Option<(f64, f64)> {
    e.eval_with_error(&|s| point.iter().find(|(x, _)| *x == s).map(|(_, v)| *v)).ok()
}

/// The cases of the finite-difference test by outcome.
#[derive(Default)]
struct Tally {
    compared: AtomicUsize,
    /// `e` or its derivative has no bounded value at one of the nine points.
    undefined: AtomicUsize,
    /// The step does not resolve the function.
    unresolved: AtomicUsize,
    /// The differences' own error estimate is too large to decide.
    undecided: AtomicUsize,
}

fn skip(counter: &AtomicUsize) -> Result<(), TestCaseError> {
    counter.fetch_add(1, Relaxed);
    Ok(())
}

/// `d e/dx` agrees with `(e(x + h) - e(x - h)) / 2h` wherever e is smooth enough to tell. Run
/// as `proptest!` would (seeds saved in and replayed from diff.proptest-regressions), counting
/// the cases compared and skipped by each rule: at least 60% must be compared.
#[test]
fn partial_derivative_matches_finite_differences() {
    let tally = Tally::default();
    let config = ProptestConfig { source_file: Some(file!()), ..ProptestConfig::with_cases(5_000) };
    let strategy = (arb_expr(), prop::collection::vec(-2.0f64..2.0, 5));
    let result = TestRunner::new(config).run(&strategy, |(e, vals)| {
        let x = Symbol::new("x");
        let d = e.diff(x).expect("scalar expressions differentiate");
        let point: Vec<(Symbol, f64)> = symbols().into_iter().zip(vals).collect();
        let h = 1e-5;
        let shifted = |dx: f64| -> Vec<(Symbol, f64)> {
            point.iter().map(|(s, v)| (*s, if *s == x { v + dx } else { *v })).collect()
        };
        // a difference needs the function (and the derivative) defined around the point: near
        // a pole or a domain edge there is nothing to compare
        let (Some((d0, de)), Some((fp, ep)), Some((fm, em)), Some((f2p, _)), Some((f2m, _))) = (
            at(&d, &point),
            at(&e, &shifted(h)),
            at(&e, &shifted(-h)),
            at(&e, &shifted(2.0 * h)),
            at(&e, &shifted(-2.0 * h)),
        ) else {
            return skip(&tally.undefined);
        };
        // the step must resolve the function: by the derivative it changes over 2h by at most a
        // tenth of its size (or of 1); `cos(1/(x^3*z^3))` with a slope of 6.5e8 does not, and its
        // differences alias at any step of this size
        if 2.0 * h * d0.abs() > 0.1 * (fp.abs() + fm.abs()).max(1.0) {
            return skip(&tally.unresolved);
        }
        // the same difference with a step incommensurate with h (defined there too, as above)
        let g = h * 0.618_033_988_749_895;
        let (Some((gp, _)), Some((gm, _)), Some((g2p, _)), Some((g2m, _))) = (
            at(&e, &shifted(g)),
            at(&e, &shifted(-g)),
            at(&e, &shifted(2.0 * g)),
            at(&e, &shifted(-2.0 * g)),
        ) else {
            return skip(&tally.undefined);
        };
        // fourth-order central difference; its truncation error is estimated by comparing
        // with the second-order one and with the one of the other step (a function that
        // oscillates faster than h, `sin(1/x^3)` near 0, can alias to the same wrong slope at
        // h and h/2 but not at an incommensurate step), and rounding by the evaluation error
        // bounds
        let fd2 = (fp - fm) / (2.0 * h);
        let fd4 = (8.0 * (fp - fm) - (f2p - f2m)) / (12.0 * h);
        let fd4g = (8.0 * (gp - gm) - (g2p - g2m)) / (12.0 * g);
        let tolerance = 10.0 * (fd2 - fd4).abs()
            + 10.0 * (fd4 - fd4g).abs()
            + 10.0 * (ep + em) / h
            + 10.0 * de
            + 1e-6 * d0.abs().max(1.0);
        // an estimate of the differences' error above 1% of the slope decides nothing
        if tolerance >= 1e-2 * d0.abs().max(1.0) {
            return skip(&tally.undecided);
        }
        prop_assert!((d0 - fd4).abs() <= tolerance, "d/dx {e} = {d} = {d0}, finite difference {fd4}");
        tally.compared.fetch_add(1, Relaxed);
        Ok(())
    });
    if let Err(e) = result {
        panic!("{e}");
    }
    let [c, u, r, t] =
        [&tally.compared, &tally.undefined, &tally.unresolved, &tally.undecided].map(|n| n.load(Relaxed));
    let total = c + u + r + t;
    eprintln!(
        "finite differences: {total} cases, {c} compared; skipped: {u} undefined, {r} unresolved, {t} undecided"
    );
    assert!(c * 10 >= total * 6, "only {c} of {total} cases compared");
}

#[test]
fn derivatives_of_each_function() {
    let x = Symbol::new("x");
    let real = Assumptions::real();
    let cases = [
        ("sin(x)", "cos(x)"),
        ("cos(x)", "-sin(x)"),
        ("tan(x)", "1 + tan(x)^2"),
        ("asin(x)", "1/sqrt(1 - x^2)"),
        ("acos(x)", "-1/sqrt(1 - x^2)"),
        ("atan(x)", "1/(1 + x^2)"),
        ("atan2(x, y)", "y/(x^2 + y^2)"),
        ("atan2(y, x)", "-y/(x^2 + y^2)"),
        ("sinh(x)", "cosh(x)"),
        ("cosh(x)", "sinh(x)"),
        ("tanh(x)", "1 - tanh(x)^2"),
        ("exp(2*x)", "2*exp(2*x)"),
        ("log(x)", "1/x"),
        ("abs(x)", "sign(x)"),
        ("sqrt(x)", "1/(2*sqrt(x))"),
        ("x^3", "3*x^2"),
        ("x^(3/2)", "3*sqrt(x)/2"),
        ("a^x", "a^x*log(a)"),
        ("x^x", "x^x*(log(x) + 1)"),
        ("y", "0"),
    ];
    for (e, want) in cases {
        let d = parse(e).unwrap().diff(x).unwrap();
        assert!(d.equivalent(&parse(want).unwrap(), &real), "d/dx {e} = {d}, want {want}");
    }
}

#[test]
fn time_derivative_chain_rule() {
    let coords = [Symbol::new("r"), Symbol::new("phi")];
    let td = TimeDerivative { time: Symbol::new("t"), coordinates: &coords };
    let real = Assumptions::real();
    let cases = [
        ("sin(phi)", "cos(phi)*phi'"),
        ("r^2*phi'", "2*r*r'*phi' + r^2*phi''"),
        ("l*cos(omega*t)", "-l*omega*sin(omega*t)"),
        ("phi''", "phi'''"),
        ("exp(-nu*t)*r", "exp(-nu*t)*(r' - nu*r)"),
        ("l", "0"),
    ];
    for (e, want) in cases {
        let d = parse(e).unwrap().time_derivative(&td).unwrap();
        assert!(d.equivalent(&parse(want).unwrap(), &real), "d/dt {e} = {d}, want {want}");
    }
    assert!(
        parse("dot(a, b)").unwrap().diff(Symbol::new("a")).is_err(),
        "vector functions are the mechanics layer's"
    );
}

#[test]
fn complex_evaluation() {
    use num_complex::Complex64;
    let e = parse("exp(x) + sqrt(x) + x^2").unwrap();
    let z = Complex64::new(0.0, std::f64::consts::PI);
    let v = e.eval_complex(&|_| Some(z)).unwrap();
    let want = z.exp() + z.sqrt() + z * z;
    assert!((v - want).norm() < 1e-12, "{v} vs {want}");
}

/// The finite-difference comparison is not vacuous: most random expressions and their
/// derivatives are defined at a generic point (measured: about 4,000 of the 5,000 property
/// cases are compared, the rest skipped as undefined or too ill-conditioned).
#[test]
fn finite_difference_checks_are_not_vacuous() {
    use proptest::strategy::{Strategy, ValueTree};
    let mut runner = proptest::test_runner::TestRunner::deterministic();
    let x = Symbol::new("x");
    let (mut compared, total) = (0, 500);
    for _ in 0..total {
        let e = arb_expr().new_tree(&mut runner).unwrap().current();
        let point: Vec<(Symbol, f64)> = symbols().into_iter().map(|s| (s, 0.7)).collect();
        if e.diff(x).ok().and_then(|d| at(&d, &point)).is_some() && at(&e, &point).is_some() {
            compared += 1;
        }
    }
    assert!(compared * 2 > total, "only {compared} of {total} derivatives defined at the test point");
}
