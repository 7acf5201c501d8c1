//! The discriminant of an undamped pair of coordinates, `χ'' = K χ` with `K` 2×2: its roots
//! are `λ² = μ = tr(K)/2 ± sqrt(tr(K)^2/4 - det(K))`, real `μ` exactly when the discriminant
//! is nonnegative. By hand, `tr^2/4 - det = (K11 - K22)^2/4 + K12*K21`, positive when the
//! couplings `K12`, `K21` have one sign, and positive when `det < 0`. Those signs are proved
//! for every positive parameter, so no condition on the discriminant is printed; the signs the
//! class still rests on are checked against the hand formulas at random positive values.

mod common;

use common::{e, hand_built};
use motus_analysis::{Analysis, Class, Options, analyze_system};
use motus_expr::Symbol;

/// The value of `text` at the parameters `(a, b, c, d)`.
fn at(text: &motus_expr::Expr, v: [f64; 4]) -> f64 {
    let names = ["a", "b", "c", "d"];
    text.eval(&|s: Symbol| names.iter().position(|n| Symbol::new(n) == s).map(|i| v[i])).expect("a value")
}

/// Deterministic positive values spread by the golden ratio.
fn values(k: usize) -> [f64; 4] {
    let u = |j: usize| 0.1 + 5.0 * ((4 * k + j + 1) as f64 * 0.618_033_988_749_895).fract();
    [u(0), u(1), u(2), u(3)]
}

/// The analysis of `x'' = fx`, `y'' = fy` with the positive parameters `a, b, c, d` at
/// `values`, asserted to have one equilibrium.
fn analysed_pair(fx: &str, fy: &str, values: [f64; 4]) -> Analysis {
    let params: Vec<(&str, f64)> = ["a", "b", "c", "d"].into_iter().zip(values).collect();
    let sys = hand_built(&[("x", fx), ("y", fy)], &params, &["a", "b", "c", "d"], &[]);
    let an = analyze_system(&sys, &Options::default()).unwrap();
    assert_eq!(an.equilibria.len(), 1, "{}", an.to_text());
    an
}

/// The one equilibrium of `x'' = fx`, `y'' = fy` at the values `a = 1, b = 0.5, c = 0.1,
/// d = 0.07` (all four positive): its class, asserted printed with no condition at all.
fn unconditional_class(fx: &str, fy: &str) -> Class {
    let an = analysed_pair(fx, fy, [1.0, 0.5, 0.1, 0.07]);
    let eq = &an.equilibria[0];
    assert!(eq.condition.is_none() && eq.frequency_condition.is_none(), "{}", an.to_text());
    eq.class.unwrap_or_else(|| panic!("a class: {}", an.to_text()))
}

/// `K = [[-a, b], [c, -d]]`, all positive: the couplings `b`, `c` have one sign, so the modes
/// are real whatever the values; the class rests on `det(K) = a*d - b*c > 0` alone (stable
/// at a = 3, b = 1, c = 1, d = 2). The simplifier alone proves this one (its expanded
/// discriminant is short); the next test's is the twisted double pendulum's, which it did not.
#[test]
fn couplings_of_one_sign_make_the_modes_real() {
    let an = analysed_pair("-a*x + b*y", "c*x - d*y", [3.0, 1.0, 1.0, 2.0]);
    let eq = &an.equilibria[0];
    assert_eq!(eq.class, Some(Class::InfinitesimallyStable), "{}", an.to_text());
    let condition = eq.condition.as_ref().expect("the class rests on det > 0 at the values");
    let disc = e("(a - d)^2/4 + b*c");
    let det = e("a*d - b*c");
    for c in &condition.constraints {
        // det up to a factor of one sign: its sign agrees with det's at every positive point,
        // or disagrees at every one; the discriminant is positive at all of them
        let agree = (0..200)
            .map(values)
            .inspect(|v| assert!(at(&disc, *v) > 0.0))
            .filter(|v| (at(&c.expr, *v) > 0.0) == (at(&det, *v) > 0.0))
            .count();
        assert!(agree == 200 || agree == 0, "{c}: agrees with det at {agree} of 200 points");
    }
    assert_eq!(eq.frequencies.len(), 2, "{}", an.to_text());
}

/// `K = [[a, b], [c, -d]]`, all positive: `det(K) = -a*d - b*c < 0`, so the discriminant is
/// positive and one `μ` is positive: unstable for every positive value, with no condition.
#[test]
fn a_negative_determinant_makes_the_pair_unstable_unconditionally() {
    let an = analysed_pair("a*x + b*y", "c*x - d*y", [3.0, 1.0, 1.0, 2.0]);
    let eq = &an.equilibria[0];
    assert_eq!(eq.class, Some(Class::Unstable), "{}", an.to_text());
    assert!(eq.condition.is_none(), "proved for every positive value: {}", an.to_text());
    for k in 0..200 {
        let [a, b, c, d] = values(k);
        let (tr, det) = (a - d, -a * d - b * c);
        assert!(tr / 2.0 + (tr * tr / 4.0 - det).sqrt() > 0.0, "the oracle: a positive μ");
    }
}

/// The hanging double pendulum with a twist on the lower link (tests/analyze_numeric_equilibria.rs):
/// with `μ = b/a`, `K = [[-(μ + 1)/c, μ/c], [(μ + 1)/d, -(μ + 2)/d]]` (`c`, `d` the lengths over
/// `g`). Its couplings are positive: infinitesimally stable with no condition at all, since
/// `det(K) = (μ + 1)*(μ + 2)/(c*d) - μ*(μ + 1)/(c*d) = 2*(μ + 1)/(c*d) > 0` is proved too.
/// Session 13 printed `… > 0`, the discriminant, as the condition.
#[test]
fn the_twisted_hanging_pendulum_is_stable_unconditionally() {
    let class = unconditional_class("(-(b/a + 1)*x + b/a*y)/c", "((b/a + 1)*x - (b/a + 2)*y)/d");
    assert_eq!(class, Class::InfinitesimallyStable);
    for k in 0..200 {
        let [a, b, c, d] = values(k);
        let mu = b / a;
        let (k11, k12, k21, k22) = (-(mu + 1.0) / c, mu / c, (mu + 1.0) / d, -(mu + 2.0) / d);
        let (tr, det) = (k11 + k22, k11 * k22 - k12 * k21);
        let disc = tr * tr / 4.0 - det;
        assert!(disc > 0.0 && det > 0.0 && tr < 0.0, "the oracle: two negative real μ");
    }
}

/// The same pendulum with its upper link up: `K = [[(μ + 1)/c, -μ/c], [(μ + 1)/d, -(μ + 2)/d]]`.
/// The couplings have opposite signs, but `det(K) = -2*(μ + 1)/(c*d) < 0`: the discriminant is
/// positive (the modes real: no "real when" condition on the frequency) and one `μ` positive.
#[test]
fn one_link_up_has_real_modes_by_its_negative_determinant() {
    let class = unconditional_class("((b/a + 1)*x - b/a*y)/c", "((b/a + 1)*x - (b/a + 2)*y)/d");
    assert_eq!(class, Class::Unstable);
    for k in 0..200 {
        let [a, b, c, d] = values(k);
        let mu = b / a;
        let (k11, k12, k21, k22) = ((mu + 1.0) / c, -mu / c, (mu + 1.0) / d, -(mu + 2.0) / d);
        let det = k11 * k22 - k12 * k21;
        assert!(det < 0.0 && (k11 + k22).powi(2) / 4.0 - det > 0.0, "the oracle");
    }
}
