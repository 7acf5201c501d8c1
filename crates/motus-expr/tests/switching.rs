//! The switching functions (issue 15 item 4): `step`, `min`, `max`, `if` with comparisons and
//! `and`/`or`. Their values (an oracle written out here, by cases), the parser's located
//! errors, the printers' round trip, the derivative away from a switch, and the normal form
//! against evaluation at random points (property test, counted).

use motus_expr::print::mathml::to_mathml;
use motus_expr::strategy::{arb_switched_expr, symbols};
use motus_expr::{
    Assumptions, Expr, Func, ParseErrorKind, Symbol, TimeDerivative, parse, parse_ast, to_c, to_latex,
    to_rust,
};
use proptest::prelude::*;
use proptest::test_runner::{Config as ProptestConfig, TestRunner};
use std::cell::Cell;

fn e(src: &str) -> Expr {
    parse(src).unwrap_or_else(|errs| panic!("{src}: {errs:?}"))
}

fn at(expr: &Expr, values: &[(&str, f64)]) -> Option<f64> {
    let env = |s: Symbol| values.iter().find(|(n, _)| Symbol::new(n) == s).map(|(_, v)| *v);
    expr.eval(&env).ok()
}

#[test]
fn values_by_cases() {
    let step = e("step(x - 1)");
    assert_eq!(at(&step, &[("x", 0.5)]), Some(0.0));
    assert_eq!(at(&step, &[("x", 2.0)]), Some(1.0));
    // at the switch: 1/2, so step(u) + step(-u) = 1 and step(u) = (1 + sign(u))/2 everywhere
    assert_eq!(at(&step, &[("x", 1.0)]), Some(0.5));
    assert_eq!(e("step(0)"), Expr::rational(1, 2));
    assert_eq!(e("min(3, -2)"), Expr::int(-2));
    assert_eq!(e("max(3, -2)"), Expr::int(3));
    let m = e("min(x, 2*x)");
    assert_eq!(at(&m, &[("x", 3.0)]), Some(3.0));
    assert_eq!(at(&m, &[("x", -3.0)]), Some(-6.0));
    let m = e("max(x, 2*x)");
    assert_eq!(at(&m, &[("x", -3.0)]), Some(-3.0));
    // only the chosen branch is evaluated: 0 at x = 0, where 1/x has no value
    let lazy = e("if(x > 0, 1/x, 0)");
    assert_eq!(at(&lazy, &[("x", 0.0)]), Some(0.0));
    assert_eq!(at(&lazy, &[("x", 4.0)]), Some(0.25));
    let window = e("if(t >= 1 and t < 2 or t > 5, F, 0)");
    for (t, v) in [(0.5, 0.0), (1.0, 7.0), (1.5, 7.0), (2.0, 0.0), (5.0, 0.0), (6.0, 7.0)] {
        assert_eq!(at(&window, &[("t", t), ("F", 7.0)]), Some(v), "t = {t}");
    }
    let grouped = e("if(t >= 1 and (t < 2 or t > 5), F, 0)");
    for (t, v) in [(0.5, 0.0), (1.5, 7.0), (3.0, 0.0), (6.0, 7.0)] {
        assert_eq!(at(&grouped, &[("t", t), ("F", 7.0)]), Some(v), "t = {t}");
    }
    // `a > b` is `b < a`, `a >= b` is `b <= a`
    assert_eq!(e("if(x > 1, a, b)"), e("if(1 < x, a, b)"));
    assert_eq!(e("if(x >= 1, a, b)"), e("if(1 <= x, a, b)"));
    // constant conditions choose their branch
    assert_eq!(e("if(1 < 2, a, b)"), e("a"));
    assert_eq!(e("if(2 <= 1 or 3 < 2, a, b)"), e("b"));
    assert_eq!(e("if(x < 1, a, a)"), e("a"));
}

#[test]
fn round_trip_through_the_text_printer() {
    for src in [
        "step(x - a)",
        "min(x, y) + max(x^2, 1)",
        "if(x < 1, a, b)",
        "if(x <= 1 and y < 2, a, b)",
        "if(x < 1 or y < 2 and z <= 3, a, b)",
        "if((x < 1 or y < 2) and z <= 3, a, b)",
        "if(x < 1 and (y < 2 and z < 3), a, b)",
        "if(x < 1 or (y < 2 or z < 3), a, b)",
        "2*if(if(x < 0, -x, x) < 1, a*step(y), min(a, b))",
    ] {
        let expr = e(src);
        let printed = expr.to_string();
        assert_eq!(parse(&printed), Ok(expr.clone()), "{src} printed as {printed}");
    }
    assert_eq!(e("if(x < 1 or (y < 2 or z < 3), a, b)").to_string(), "if(x < 1 or (y < 2 or z < 3), a, b)");
    assert_eq!(
        e("if((x < 1 or y < 2) and z <= 3, a, b)").to_string(),
        "if((x < 1 or y < 2) and z <= 3, a, b)"
    );
}

#[test]
fn other_printers() {
    let expr = e("if(x < 1 and y <= 2, step(x), max(x, y))");
    assert_eq!(
        to_latex(&expr),
        "\\begin{cases} \\operatorname{step}\\left(x\\right) & \\text{if } x < 1 \\text{ and } y \\le 2 \\\\ \\max\\left(x, y\\right) & \\text{otherwise} \\end{cases}"
    );
    let mathml = to_mathml(&expr);
    assert!(mathml.contains("<mo>&lt;</mo>") && mathml.contains("<mo>≤</mo>"), "{mathml}");
    assert!(mathml.contains("<mtext>otherwise</mtext>"), "{mathml}");
    let name = |s: Symbol| s.to_string();
    let rust = to_rust(&expr, &name).expect("rust");
    assert_eq!(
        rust,
        "(if ((x < 1.0) && (y <= 2.0)) { (match x { v if v > 0.0 => 1.0_f64, v if v < 0.0 => 0.0, _ => 0.5 }) } else { x.max(y) })"
    );
    let c = to_c(&expr, &name).expect("c");
    assert_eq!(c, "(((x < 1.0) && (y <= 2.0)) ? ((x > 0.0) ? 1.0 : ((x < 0.0) ? 0.0 : 0.5)) : fmax(x, y))");
}

#[test]
fn located_errors() {
    let expect = |src: &str, kind: fn(&ParseErrorKind) -> bool, span: &str| {
        let errs = parse_ast(src).expect_err(src);
        let err = errs.iter().find(|er| kind(&er.kind)).unwrap_or_else(|| panic!("{src}: {errs:?}"));
        assert_eq!(err.span.text(src), span, "{src}");
        err.clone()
    };
    let outside = |k: &ParseErrorKind| matches!(k, ParseErrorKind::ComparisonOutsideIf { .. });
    let err = expect("2*step(x < 1)", outside, "x < 1");
    assert!(err.hint().is_some_and(|h| h.contains("if(") && h.contains("step(")), "{:?}", err.hint());
    expect("x >= 1", outside, "x >= 1");
    expect("if(x < 1, y > 2, 0)", outside, "y > 2");
    let token = |k: &ParseErrorKind| matches!(k, ParseErrorKind::UnexpectedToken { .. });
    // a condition that compares nothing, a chained comparison
    let err = expect("if(x, a, b)", token, ",");
    assert!(err.message().contains("a comparison"), "{}", err.message());
    let err = expect("if(x < y < z, a, b)", token, "<");
    assert!(err.message().contains("`and`"), "{}", err.message());
    let arity = |k: &ParseErrorKind| matches!(k, ParseErrorKind::WrongArity { .. });
    let err = expect("if(x < 1, a)", arity, "if(x < 1, a)");
    assert_eq!(err.hint().as_deref(), Some("write `if(x < a, then, else)`"));
    expect("step(x, y)", arity, "step(x, y)");
    expect("min(x)", arity, "min(x)");
    // conditions are not functions
    assert!(parse("and(x, y)").is_err());
}

#[test]
fn derivatives_away_from_the_switch() {
    let (t, x) = (Symbol::new("t"), Symbol::new("x"));
    let td = TimeDerivative { time: t, coordinates: &[x] };
    let d = |src: &str| e(src).time_derivative(&td).expect("derivative");
    assert_eq!(d("F*step(x - a)"), Expr::zero());
    assert_eq!(d("if(x < a, x^2, t)"), e("if(x < a, 2*x*x', 1)"));
    assert_eq!(d("min(x, t)"), e("if(x <= t, x', 1)"));
    assert_eq!(d("max(x, t)"), e("if(t <= x, x', 1)"));
}

#[test]
fn normal_form_keeps_switching_atoms_canonical() {
    let same = |a: &str, b: &str| {
        assert_eq!(e(a).normal(&Assumptions::default()), e(b).normal(&Assumptions::default()), "{a} vs {b}")
    };
    same("step(x) + step(-x)", "1");
    same("step(2 - x)", "1 - step(x - 2)");
    same("min(y, x)", "min(x, y)");
    same("max(y + x, x*x)", "max(x^2, x + y)");
    same("if(x < (a^2 - 1)/(a + 1), sin(x)^2 + cos(x)^2, b)", "if(x < a - 1, 1, b)");
    // not exact at the switch (1/4 there): kept as a product
    assert_ne!(e("step(x)*step(-x)").normal(&Assumptions::default()), Expr::zero());
}

/// `(value, error bound)`, `None` where there is none (or none f64 can decide: a comparison
/// of two sides closer than their rounding errors).
fn value_at(expr: &Expr, point: &[(Symbol, f64)]) -> Option<(f64, f64)> {
    let env = |s: Symbol| point.iter().find(|(x, _)| *x == s).map(|(_, v)| *v);
    expr.eval_with_error(&env).ok()
}

/// The normal form and the input agree at random points: wherever the input has a decided
/// value, the normal form has one within the rounding bounds (never undefined there).
#[test]
fn normal_form_agrees_with_evaluation() {
    let cases = 400;
    let (compared, skipped, with_switch) = (Cell::new(0u32), Cell::new(0u32), Cell::new(0u32));
    let mut runner =
        TestRunner::new(ProptestConfig { cases, failure_persistence: None, ..ProptestConfig::default() });
    let n = symbols().len();
    let points = prop::collection::vec(prop::collection::vec(-3.0f64..3.0, n), 3);
    runner
        .run(&(arb_switched_expr(4, 32), points), |(expr, pts)| {
            let normal = expr.normal(&Assumptions::default());
            let switching = {
                let mut found = false;
                expr.visit(&mut |x| {
                    found |= matches!(x.kind(), motus_expr::Kind::Call(f, _) if f.is_switching());
                });
                found
            };
            for vals in pts {
                let point: Vec<(Symbol, f64)> = symbols().into_iter().zip(vals).collect();
                let Some((v, ev)) = value_at(&expr, &point) else {
                    skipped.set(skipped.get() + 1);
                    continue;
                };
                if v.abs() > 1e8 {
                    skipped.set(skipped.get() + 1);
                    continue;
                }
                let Some((w, ew)) = value_at(&normal, &point) else {
                    // undecided in the normal form (its rounding bound is wider) but a value:
                    // then the plain value must agree
                    let env = |s: Symbol| point.iter().find(|(x, _)| *x == s).map(|(_, v)| *v);
                    prop_assert!(normal.eval(&env).is_ok(), "{expr} -> {normal} undefined at {point:?}");
                    skipped.set(skipped.get() + 1);
                    continue;
                };
                let tolerance = 1e-9 * (1.0 + v.abs()) + 16.0 * (ev + ew);
                prop_assert!((v - w).abs() <= tolerance, "{expr} = {v} but {normal} = {w} at {point:?}");
                compared.set(compared.get() + 1);
                if switching {
                    with_switch.set(with_switch.get() + 1);
                }
            }
            Ok(())
        })
        .unwrap();
    let (compared, skipped, with_switch) = (compared.get(), skipped.get(), with_switch.get());
    eprintln!("compared {compared} points ({with_switch} with a switching function), skipped {skipped}");
    assert!(compared >= 400, "only {compared} points compared ({skipped} skipped)");
    assert!(with_switch >= 200, "only {with_switch} points with a switching function");
}

/// A condition group that starts with a value group and holds another group later at the same
/// depth (`sqrt(x)`) reads back: the random round trip below found
/// `if(x < x and ((x + x)/pi < x and x < sqrt(x)), x, y)` refused with "a condition, not a
/// value" (the parser took `(x + x)` for the group that wraps the condition).
#[test]
fn a_condition_group_with_value_groups_reads_back() {
    for text in [
        "if(x < x and ((x + x)/pi < x and x < sqrt(x)), x, y)",
        "if(x < 1 and ((x + 1)*(y + 1) < 2 or (x - 1)/y < abs(y)), x, y)",
        "if(((x < 1)), x, y)",
        "if(y < 0 and ((x + 1) < 2), x, y)",
    ] {
        let e = parse(text).unwrap_or_else(|err| panic!("{text}: {err:?}"));
        assert_eq!(parse(&e.to_string()), Ok(e.clone()), "{text} printed as {e}");
    }
    // and a value group that starts the same way is still a value
    assert_eq!(parse("((x + 1)/2 + sqrt(x))").map(|e| e.to_string()), Ok("sqrt(x) + (x + 1)/2".to_owned()));
}

/// The text printer and the parser agree on random expressions with switching functions.
#[test]
fn random_round_trip() {
    let count = Cell::new(0u32);
    let mut runner = TestRunner::new(ProptestConfig {
        cases: 300,
        failure_persistence: None,
        ..ProptestConfig::default()
    });
    runner
        .run(&arb_switched_expr(4, 32), |expr| {
            let printed = expr.to_string();
            prop_assert_eq!(parse(&printed), Ok(expr.clone()), "printed as {}", printed);
            count.set(count.get() + 1);
            Ok(())
        })
        .unwrap();
    assert_eq!(count.get(), 300);
    let _ = Func::Step;
}
