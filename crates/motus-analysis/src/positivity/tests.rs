use motus_expr::{Assumptions, Expr, Normalizer, Symbol, parse};

use super::{Bound, bound, proved_bound};

fn positive(names: &[&str]) -> Assumptions {
    Assumptions::positive(names.iter().map(|n| Symbol::new(n)))
}

fn bound_of(a: &Assumptions, text: &str) -> Bound {
    let mut nz = Normalizer::new(a);
    bound(a, &parse(text).expect("parses"), &mut |e| nz.normal_expr(e))
}

/// With the normal form as the second try, as `Ctx::decide` does.
fn proved_of(a: &Assumptions, text: &str) -> Bound {
    let mut nz = Normalizer::new(a);
    proved_bound(a, &parse(text).expect("parses"), &mut |e| nz.normal_expr(e))
}

/// The double pendulum's hanging equilibrium (motus analyze examples/double-pendulum.toml,
/// session 12): its three class conditions hold for every positive length, mass and `g`, and
/// were printed as conditions. The first is a square plus positive terms; the second a sum of
/// negative terms and a negative multiple of a root; the third `A + B*sqrt(R)` with `A < 0 <
/// B` and `B^2*R - A^2 = -4*g^2*l1*l2*m1*(m1 + m2)`, by hand, which is negative; the root
/// is a factor of a term only in the normal form (`g*sqrt(…)/(2*l1*l2*m1) - g/(2*l1) - …`),
/// which is the second try.
#[test]
fn the_double_pendulums_hanging_conditions_are_proved() {
    let a = positive(&["g", "l1", "l2", "m1", "m2"]);
    let r = "(m1 + m2)^2 + l1*(2*m2^2 - 2*m1^2 + l1*(m1 + m2)^2/l2)/l2";
    assert_eq!(
        bound_of(&a, "g^2*((1/l1 - 1/l2)^2 + m2*(m2*(1/l1 + 1/l2)^2/m1 + 2/l1^2 + 2/l2^2)/m1)/4"),
        Bound::Positive
    );
    assert_eq!(
        bound_of(&a, &format!("-g*((1 + (m2 + sqrt({r}))/m1)/l1 + (m2/m1 + 1)/l2)/2")),
        Bound::Negative
    );
    assert_eq!(bound_of(&a, &format!("g*(((sqrt({r}) - m2)/m1 - 1)/l1 - (m2/m1 + 1)/l2)/2")), Bound::Unknown);
    assert_eq!(
        proved_of(&a, &format!("g*(((sqrt({r}) - m2)/m1 - 1)/l1 - (m2/m1 + 1)/l2)/2")),
        Bound::Negative
    );
    // with the root's sign flipped, A and B are both negative: no comparison needed
    assert_eq!(
        proved_of(&a, &format!("g*(((-sqrt({r}) - m2)/m1 - 1)/l1 - (m2/m1 + 1)/l2)/2")),
        Bound::Negative
    );
}

/// The comparison of a root with the rest of its sum, each case by hand.
#[test]
fn a_root_is_compared_with_the_rest_of_its_sum() {
    let a = positive(&["p", "q"]);
    // (p + q)^2 - (p^2 + q^2) = 2*p*q > 0
    assert_eq!(bound_of(&a, "p + q - sqrt(p^2 + q^2)"), Bound::Positive);
    // (p + 2*q)^2 - (p^2 + q^2) = 4*p*q + 3*q^2 > 0: the root is the smaller
    assert_eq!(bound_of(&a, "sqrt(p^2 + q^2) - p - 2*q"), Bound::Negative);
    // p^2 - (p^2 + q^2) = -q^2 < 0: the root is the larger
    assert_eq!(bound_of(&a, "sqrt(p^2 + q^2) - p"), Bound::Positive);
    // with x real, -x^2 is only nonpositive: the two may be equal (x = 0), nothing is proved
    assert_eq!(bound_of(&a, "sqrt(p^2 + x^2) - p"), Bound::Unknown);
    // the two sides of one sign: no comparison is needed
    assert_eq!(bound_of(&a, "p + sqrt(x^2 + 1)"), Bound::Positive);
    assert_eq!(bound_of(&a, "-p - q*sqrt(x)"), Bound::Negative);
    // of no proved sign: x - sqrt(p)
    assert_eq!(bound_of(&a, "x - sqrt(p)"), Bound::Unknown);
    // A of no known sign, B^2*R - A^2 = 4*p*q > 0: the sign of B (the larger eigenvalue of a
    // 2x2 matrix of trace p - q and determinant -p*q)
    assert_eq!(bound_of(&a, "(p - q)/2 + sqrt((p - q)^2 + 4*p*q)/2"), Bound::Positive);
    assert_eq!(bound_of(&a, "(p - q)/2 - sqrt((p - q)^2 + 4*p*q)/2"), Bound::Negative);
    // ... and with determinant +p*q, no sign: B^2*R - A^2 = -4*p*q
    assert_eq!(bound_of(&a, "(p - q)/2 + sqrt((p - q)^2 - 4*p*q)/2"), Bound::Unknown);
}

#[test]
fn squares_roots_and_sums() {
    let a = positive(&["p"]);
    assert_eq!(bound_of(&a, "(x - 1)^2"), Bound::Nonnegative);
    assert_eq!(bound_of(&a, "(x - 1)^2 + p"), Bound::Positive);
    assert_eq!(bound_of(&a, "-(x - 1)^2 - p"), Bound::Negative);
    assert_eq!(bound_of(&a, "(x - 1)^2 - p"), Bound::Unknown);
    assert_eq!(bound_of(&a, "sqrt(x)"), Bound::Nonnegative);
    assert_eq!(bound_of(&a, "1/sqrt(x)"), Bound::Positive);
    assert_eq!(bound_of(&a, "x^3"), Bound::Unknown);
    assert_eq!(bound_of(&a, "(-p)^3"), Bound::Negative);
    assert_eq!(bound_of(&a, "abs(x)*p"), Bound::Nonnegative);
    assert_eq!(bound_of(&a, "exp(x) - p"), Bound::Unknown);
    assert_eq!(bound_of(&a, "0*x"), Bound::Zero);
}

/// Soundness against evaluation: on random expressions, every sign proved is the sign of the
/// value at random points where the value is defined (x and a positive, the other symbols
/// any real). Values within 1e-9 of zero are not compared for a strict or weak sign
/// (rounding), a proved zero is within 1e-6; the count of compared values is asserted.
#[test]
fn every_proved_sign_is_the_sign_of_the_value() {
    use proptest::strategy::{Strategy, ValueTree};
    let a = positive(&["x", "a"]);
    let mut runner = proptest::test_runner::TestRunner::deterministic();
    let mut nz = Normalizer::new(&a);
    let (mut claims, mut compared) = (0usize, 0usize);
    let mut state: u64 = 0x9e37_79b9_7f4a_7c15;
    let mut uniform = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    for _ in 0..3000 {
        let e: Expr = motus_expr::strategy::arb_expr().new_tree(&mut runner).expect("a tree").current();
        let b = proved_bound(&a, &e, &mut |x| nz.normal_expr(x));
        if b == Bound::Unknown {
            continue;
        }
        claims += 1;
        for _ in 0..8 {
            let values: Vec<(Symbol, f64)> = motus_expr::strategy::symbols()
                .into_iter()
                .map(|s| {
                    let u = uniform();
                    (s, if a.is_positive(s) { 0.01 + 4.0 * u } else { 8.0 * u - 4.0 })
                })
                .collect();
            let Ok(v) = e.eval(&|s| values.iter().find(|(t, _)| *t == s).map(|(_, v)| *v)) else { continue };
            if !v.is_finite() {
                continue;
            }
            if b == Bound::Zero {
                // (zero in exact arithmetic: `acos(x/x)` rounds to 1.5e-8)
                assert!(v.abs() <= 1e-6, "{e} proved zero, is {v} at {values:?}");
                compared += 1;
                continue;
            }
            if v.abs() < 1e-9 {
                continue;
            }
            compared += 1;
            let holds = match b {
                Bound::Positive | Bound::Nonnegative => v > 0.0,
                Bound::Negative | Bound::Nonpositive => v < 0.0,
                Bound::Zero | Bound::Unknown => unreachable!(),
            };
            assert!(holds, "{e} proved {b:?}, is {v} at {values:?}");
        }
    }
    assert!(claims >= 800 && compared >= 5000, "{claims} signs proved, {compared} values compared");
}
