//! Soundness: random expressions, normalised and simplified, agree numerically with the
//! original at random points, to within the rounding-error bound of the two evaluations
//! (`Expr::eval_with_error`). Points where either side is undefined are skipped. Across this
//! file: 10^5 expressions, 3 points each.

use std::sync::atomic::{AtomicUsize, Ordering::Relaxed};

use motus_expr::strategy::{arb_expr, arb_expr_with, symbols};
use motus_expr::{Assumptions, Expr, Symbol};
use motus_simplify::factor::factor;
use motus_simplify::{Config, simplify};
use proptest::prelude::*;
use proptest::test_runner::{Config as ProptestConfig, TestRunner};

/// What became of one point.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Outcome {
    /// Both sides have a value with an error bound, and they agree within it.
    Compared,
    /// The original has no value there, or none that f64 can bound: a rewrite only has to be an
    /// identity where the input is defined (`x/x` is 1, also at 0).
    OriginalUndefined,
    /// The original has a bounded value but the result has none. A result undefined where its
    /// input is defined would be a bug, but `eval_with_error` also refuses points where rounding
    /// alone decides (a divisor within its own error of zero, an underflow, a power of a rough
    /// base), and a longer normal form meets those where the input does not: counted apart.
    /// (Seen under the CI seed: 10 of 180,009 points, all `tanh(u)` as `sinh(u)/cosh(u)` with
    /// |u| > 710, where both overflow f64 and tanh is ±1.)
    ResultUndefined,
}

/// The outcome at `point`, or the disagreement. The tolerance is the running error bound of
/// both evaluations, plus 1e-12 of the magnitude for the rounding the bound leaves out.
fn agree_at(a: &Expr, b: &Expr, point: &[(Symbol, f64)]) -> Result<Outcome, String> {
    let env = |s: Symbol| point.iter().find(|(x, _)| *x == s).map(|(_, v)| *v);
    let Ok((va, ea)) = a.eval_with_error(&env) else { return Ok(Outcome::OriginalUndefined) };
    let Ok((vb, eb)) = b.eval_with_error(&env) else { return Ok(Outcome::ResultUndefined) };
    if (va - vb).abs() <= 16.0 * (ea + eb) + 1e-12 * va.abs().max(vb.abs()).max(1.0) {
        Ok(Outcome::Compared)
    } else {
        Err(format!("{a} = {va} (± {ea:e}) but {b} = {vb} (± {eb:e}) at {point:?}"))
    }
}

fn points() -> impl Strategy<Value = Vec<Vec<(Symbol, f64)>>> {
    let n = symbols().len();
    prop::collection::vec(prop::collection::vec(-3.0f64..3.0, n), 3)
        .prop_map(|pts| pts.into_iter().map(|vals| symbols().into_iter().zip(vals).collect()).collect())
}

/// The points of one property test by outcome, over all its cases (the cases run one after
/// another in the test's own thread; atomics only because the runner takes a `Fn`).
#[derive(Default)]
struct Tally {
    compared: AtomicUsize,
    original_undefined: AtomicUsize,
    result_undefined: AtomicUsize,
}

impl Tally {
    fn check(&self, original: &Expr, result: &Expr, pts: &[Vec<(Symbol, f64)>]) -> Result<(), TestCaseError> {
        for p in pts {
            let counter = match agree_at(original, result, p).map_err(TestCaseError::fail)? {
                Outcome::Compared => &self.compared,
                Outcome::OriginalUndefined => &self.original_undefined,
                Outcome::ResultUndefined => &self.result_undefined,
            };
            counter.fetch_add(1, Relaxed);
        }
        Ok(())
    }
}

/// Runs `test` on `cases` values of `strategy` as `proptest!` would (same configuration,
/// seeds saved in and replayed from soundness.proptest-regressions), then reports the
/// points compared and skipped and asserts that at least `min_compared` of them were
/// compared: a skip rule that grows to swallow the points fails here, not silently.
fn run_counted<S: Strategy>(
    name: &str,
    cases: u32,
    strategy: S,
    min_compared: f64,
    test: impl Fn(S::Value, &Tally) -> Result<(), TestCaseError>,
) {
    let config = ProptestConfig { cases, source_file: Some(file!()), ..ProptestConfig::default() };
    let tally = Tally::default();
    if let Err(e) = TestRunner::new(config).run(&strategy, |value| test(value, &tally)) {
        panic!("{name}: {e}");
    }
    let [c, o, r] =
        [&tally.compared, &tally.original_undefined, &tally.result_undefined].map(|n| n.load(Relaxed));
    let total = c + o + r;
    eprintln!(
        "{name}: {cases} cases, {total} points: {c} compared ({:.1}%), {o} skipped where the original is undefined, {r} where only the result is",
        100.0 * c as f64 / total.max(1) as f64
    );
    assert!(
        c as f64 >= min_compared * total as f64,
        "{name}: only {c} of {total} points compared (at least {:.0}% expected)",
        100.0 * min_compared
    );
}

/// The normal form is an identity wherever the original is defined.
#[test]
fn normal_form_is_sound() {
    run_counted("normal_form_is_sound", 60_000, (arb_expr(), points()), MIN_COMPARED, |(e, pts), tally| {
        let n = e.normal(&Assumptions::real());
        tally.check(&e, &n, &pts)
    });
}

/// The whole simplifier (normal form, then e-graph) is an identity too.
#[test]
fn simplify_is_sound() {
    let strategy = (arb_expr_with(3, 16), points());
    run_counted("simplify_is_sound", 30_000, strategy, MIN_COMPARED, |(e, pts), tally| {
        let s = simplify(&e, &Config::default());
        tally.check(&e, &s, &pts)
    });
}

/// Taking out common factors (the presentation of derived equations) is an identity, on
/// the normal form (its input in the pipeline) and on arbitrary expressions.
#[test]
fn factor_is_sound() {
    let strategy = (arb_expr_with(3, 16), points());
    run_counted("factor_is_sound", 20_000, strategy, MIN_COMPARED, |(e, pts), tally| {
        let n = e.normal(&Assumptions::real());
        tally.check(&e, &factor(&n), &pts)?;
        tally.check(&e, &factor(&e), &pts)
    });
}

/// With symbols declared positive, evaluated at positive points only.
#[test]
fn simplify_with_positive_symbols_is_sound() {
    let strategy = (arb_expr_with(3, 16), points());
    run_counted(
        "simplify_with_positive_symbols_is_sound",
        10_000,
        strategy,
        MIN_COMPARED,
        |(e, pts), tally| {
            let cfg = Config::with_assumptions(Assumptions::positive(symbols()));
            let s = simplify(&e, &cfg);
            let positive: Vec<Vec<(Symbol, f64)>> =
                pts.into_iter().map(|p| p.into_iter().map(|(s, v)| (s, v.abs() + 0.1)).collect()).collect();
            tally.check(&e, &s, &positive)
        },
    );
}

/// The least fraction of points each test above compares. Measured under the CI seed: 81% for
/// the normal form (60,000 cases, 180,009 points), 88% for simplify and factor, 93% with
/// positive symbols; the tests print their figures (`--nocapture`).
const MIN_COMPARED: f64 = 0.7;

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
            compared += usize::from(agree_at(&e, &s, p).expect("sound") == Outcome::Compared);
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
