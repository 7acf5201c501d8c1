//! The oracles of the other tests can fail. `assert_equiv` (tests/common) decides the chapter
//! checks of tests/derive.rs and tests/examples.rs by the normal form and by values at random
//! points; these tests run the numeric half alone on pairs the normal form would never be asked
//! to equate, and show that it tells them apart, counts what it compares, and refuses to pass
//! on points where nothing could be compared.

mod common;

use common::{MAX_POINTS, MIN_COMPARED, numeric_agreement, p};
use motus::expr::{Assumptions, Symbol};

fn positive(names: &[&str]) -> Assumptions {
    Assumptions::positive(names.iter().map(|s| Symbol::new(s)))
}

#[test]
fn equal_expressions_agree_at_every_compared_point() {
    // the pendulum's tension (6.67c) with p^2 = g/l, written two ways
    let a = p("m*l*(theta'^2 + (g/l)*cos(theta))");
    let b = p("m*l*theta'^2 + m*g*cos(theta)");
    let n = numeric_agreement(&a, &b, &positive(&["m", "g", "l"])).expect("equal");
    assert_eq!(n.compared, MIN_COMPARED);
    // a quotient with a pole in the range: its points are skipped, and counted
    let n = numeric_agreement(&p("(x^2 - 1)/(x - 1)"), &p("x + 1"), &Assumptions::real()).expect("equal");
    assert_eq!(n.compared, MIN_COMPARED, "{n:?}");
}

#[test]
fn a_wrong_equation_is_caught_by_its_values() {
    let pendulum = positive(&["g", "l"]);
    // a wrong `expected`: a sign, a function, a factor, and a term of relative size 1e-6
    for (got, wrong) in [
        ("-g*sin(phi)/l", "g*sin(phi)/l"),
        ("-g*sin(phi)/l", "-g*cos(phi)/l"),
        ("-g*sin(phi)/l", "-g*sin(phi)/(2*l)"),
        ("2*sin(x)*cos(x)", "sin(2*x) + x^3/1000000"),
        ("(F - c*x' - k*x)/m", "(F - c*x' + k*x)/m"),
    ] {
        let err = numeric_agreement(&p(got), &p(wrong), &pendulum).expect_err(wrong);
        assert!(err.contains(" but "), "{got} vs {wrong}: {err}");
    }
}

#[test]
fn positivity_decides_which_values_are_drawn() {
    // sqrt(l^2) = l only for l > 0: with l real, negative values are drawn and show it
    let (root, l) = (p("sqrt(l^2)"), p("l"));
    assert!(numeric_agreement(&root, &l, &positive(&["l"])).is_ok());
    let err = numeric_agreement(&root, &l, &Assumptions::real()).expect_err("l < 0");
    assert!(err.contains(" but "), "{err}");
}

#[test]
fn nothing_compared_is_a_failure_not_a_pass() {
    // undefined at every real point: every point is skipped
    let e = p("sqrt(-1 - x^2)");
    let err = numeric_agreement(&e, &e, &Assumptions::real()).expect_err("no point");
    assert_eq!(
        err,
        format!("only 0 of {MAX_POINTS} points compared (both sides defined), {MIN_COMPARED} needed")
    );
    // a vector function has no scalar value
    let v = p("norm(x*i)");
    assert!(numeric_agreement(&v, &p("abs(x)"), &Assumptions::real()).is_err());
}

#[test]
fn constants_are_compared_once() {
    let n = numeric_agreement(&p("4*atan(1)"), &p("pi"), &Assumptions::real()).expect("equal");
    assert_eq!((n.compared, n.skipped), (1, 0));
    assert!(numeric_agreement(&p("sqrt(2)"), &p("1.4142135"), &Assumptions::real()).is_err());
}

#[test]
#[should_panic(expected = "(6.67b)")]
fn assert_equiv_fails_on_a_wrong_chapter_equation() {
    common::assert_equiv(&p("-g*sin(phi)/l"), &p("-g*phi/l"), &positive(&["g", "l"]), "(6.67b)");
}
