//! Soundness: random expressions, normalised and simplified, agree numerically with the
//! original at random points, to within the rounding-error bound of the two evaluations
//! (`Expr::eval_with_error`). Points where either side is undefined are skipped. Across this
//! file: 10^5 expressions, 3 points each.

use motus_expr::strategy::{arb_expr, arb_expr_with, symbols};
use motus_expr::{Assumptions, Expr, Symbol};
use motus_simplify::factor::factor;
use motus_simplify::{Config, simplify};
use proptest::prelude::*;
use proptest::test_runner::Config as ProptestConfig;

/// `Ok(true)` if `a` and `b` agree at `point`, `Ok(false)` if the point is skipped because a
/// side is undefined there (or not distinguishable from undefined in f64: a divisor within its
/// own rounding error of zero). The tolerance is the running error bound of both evaluations.
fn agree_at(a: &Expr, b: &Expr, point: &[(Symbol, f64)]) -> Result<bool, String> {
    let env = |s: Symbol| point.iter().find(|(x, _)| *x == s).map(|(_, v)| *v);
    let (Ok((va, ea)), Ok((vb, eb))) = (a.eval_with_error(&env), b.eval_with_error(&env)) else {
        return Ok(false);
    };
    if (va - vb).abs() <= 16.0 * (ea + eb) + 1e-12 * va.abs().max(vb.abs()).max(1.0) {
        Ok(true)
    } else {
        Err(format!("{a} = {va} (± {ea:e}) but {b} = {vb} (± {eb:e}) at {point:?}"))
    }
}

fn points() -> impl Strategy<Value = Vec<Vec<(Symbol, f64)>>> {
    let n = symbols().len();
    prop::collection::vec(prop::collection::vec(-3.0f64..3.0, n), 3)
        .prop_map(|pts| pts.into_iter().map(|vals| symbols().into_iter().zip(vals).collect()).collect())
}

fn check(original: &Expr, result: &Expr, pts: &[Vec<(Symbol, f64)>]) -> Result<(), TestCaseError> {
    for p in pts {
        agree_at(original, result, p).map_err(TestCaseError::fail)?;
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 60_000, ..ProptestConfig::default() })]

    /// The normal form is an identity wherever the original is defined.
    #[test]
    fn normal_form_is_sound(e in arb_expr(), pts in points()) {
        let n = e.normal(&Assumptions::real());
        check(&e, &n, &pts)?;
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 30_000, ..ProptestConfig::default() })]

    /// The whole simplifier (normal form, then e-graph) is an identity too.
    #[test]
    fn simplify_is_sound(e in arb_expr_with(3, 16), pts in points()) {
        let s = simplify(&e, &Config::default());
        check(&e, &s, &pts)?;
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 20_000, ..ProptestConfig::default() })]

    /// Taking out common factors (the presentation of derived equations) is an identity, on
    /// the normal form (its input in the pipeline) and on arbitrary expressions.
    #[test]
    fn factor_is_sound(e in arb_expr_with(3, 16), pts in points()) {
        let n = e.normal(&Assumptions::real());
        check(&e, &factor(&n), &pts)?;
        check(&e, &factor(&e), &pts)?;
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 10_000, ..ProptestConfig::default() })]

    /// With symbols declared positive, evaluated at positive points only.
    #[test]
    fn simplify_with_positive_symbols_is_sound(e in arb_expr_with(3, 16), pts in points()) {
        let cfg = Config::with_assumptions(Assumptions::positive(symbols()));
        let s = simplify(&e, &cfg);
        let positive: Vec<Vec<(Symbol, f64)>> =
            pts.into_iter().map(|p| p.into_iter().map(|(s, v)| (s, v.abs() + 0.1)).collect()).collect();
        check(&e, &s, &positive)?;
    }
}

/// The comparisons above are not vacuous: most random points are points where both sides are
/// defined and compared.
#[test]
fn most_points_are_compared() {
    use proptest::strategy::ValueTree;
    let mut runner = proptest::test_runner::TestRunner::deterministic();
    let (mut compared, mut total) = (0usize, 0usize);
    for _ in 0..2000 {
        let e = arb_expr_with(3, 16).new_tree(&mut runner).expect("tree").current();
        let pts = points().new_tree(&mut runner).expect("tree").current();
        let s = simplify(&e, &Config::default());
        for p in &pts {
            total += 1;
            compared += usize::from(agree_at(&e, &s, p).expect("sound"));
        }
    }
    assert!(compared * 10 >= total * 6, "only {compared} of {total} points compared");
    eprintln!("{compared} of {total} points compared");
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 3_000, ..ProptestConfig::default() })]

    /// Robustness: any string the parser accepts simplifies (and prints) without a panic.
    #[test]
    fn parsed_strings_simplify_without_panic(src in "[-+*/^() xyz0-9.',]{0,30}|(sin|cos|sqrt|exp|log|abs|atan2|tanh)\\(([xy+*/^0-9 -]|pi){0,16}\\)") {
        if let Ok(e) = motus_expr::parse(&src) {
            let s = simplify(&e, &Config::default());
            let _ = s.to_string();
            let _ = motus_expr::to_latex(&s);
        }
    }
}
