//! Equilibria beyond the chapter's examples: the existence condition of `cos q = r`, the
//! numeric fallback, polynomial roots, bad options, the JSON shape and determinism.

mod common;

use common::{e, hand_built, same, sym, system};
use motus_analysis::{AnalysisError, Class, Options, Relation, Value, analyze_system};
use motus_expr::Expr;

fn numbers(values: &[(motus_expr::Symbol, Value)]) -> f64 {
    match &values[0].1 {
        Value::Number(v) => *v,
        other => panic!("expected a number, got {other:?}"),
    }
}

/// A bead on a hoop of radius `a` turning at `Omega` about its vertical diameter:
/// `θ'' = sin θ (Omega² cos θ - g/a)`. Families `2nπ`, `π + 2nπ` from the factor `sin θ`, and
/// `±acos(g/(a Omega²)) + 2nπ` when `1 - (g/(a Omega²))² >= 0` — stable where they exist.
#[test]
fn cos_equal_to_a_ratio_with_its_existence_condition() {
    let sys = hand_built(
        &[("theta", "sin(theta)*(Omega^2*cos(theta) - g/a)")],
        &[("Omega", 5.0), ("g", 9.81), ("a", 1.0)],
        &["Omega", "g", "a"],
        &[],
    );
    let an = analyze_system(&sys, &Options::default()).unwrap();
    assert_eq!(an.equilibria.len(), 4, "{}", an.to_text());
    let text = |i: usize| an.equilibria[i].values[0].1.text();
    assert_eq!(text(0), "2*pi*n");
    assert_eq!(an.equilibria[0].class, Some(Class::Unstable));
    let c = &an.equilibria[0].condition.as_ref().unwrap().constraints[0];
    same(&c.expr, &e("g/a - Omega^2"), &sys.assumptions, &[]); // β < 0
    assert_eq!(c.relation, Relation::Less);
    assert_eq!(an.equilibria[1].class, Some(Class::Unstable));
    assert!(an.equilibria[1].condition.is_none(), "proved: β = -(Omega² + g/a)");
    for eq in &an.equilibria[2..] {
        let Value::Family { at, .. } = &eq.values[0].1 else { panic!() };
        same(&Expr::cos(at.clone()), &e("g/(a*Omega^2)"), &sys.assumptions, &[]);
        let exists = &eq.exists_if.as_ref().unwrap().constraints[0];
        same(&exists.expr, &e("1 - g^2/(a^2*Omega^4)"), &sys.assumptions, &[]);
        assert_eq!(eq.class, Some(Class::InfinitesimallyStable));
    }
    // slower than sqrt(g/a): only the poles remain
    let slow = common::with_value(sys, "Omega", 2.0);
    let an = analyze_system(&slow, &Options::default()).unwrap();
    assert_eq!(an.equilibria.len(), 2);
    assert_eq!(an.equilibria[0].class, Some(Class::InfinitesimallyStable));
}

/// `x'' = cos(x) - x` has no formula: its one root, found numerically in the default range.
#[test]
fn transcendental_equilibrium_numerically() {
    let sys = hand_built(&[("x", "cos(x) - x")], &[], &[], &[]);
    let an = analyze_system(&sys, &Options::default()).unwrap();
    assert_eq!(an.equilibria.len(), 1);
    assert!((numbers(&an.equilibria[0].values) - 0.739_085_133_215_160_6).abs() < 1e-12);
    assert_eq!(an.equilibria[0].class, Some(Class::InfinitesimallyStable));
    assert!(an.notes.iter().any(|n| n.contains("numerically")));
    // linearised in floating point: β = -d(cos x - x)/dx = sin x + 1 at the root, α = 0
    let (x, eq) = (0.739_085_133_215_160_6f64, &an.equilibria[0]);
    assert!(eq.numeric);
    let number = |e: &Expr| e.eval(&|_| None).expect("a number");
    assert_eq!(number(eq.alpha.as_ref().unwrap()), 0.0);
    assert!((number(eq.beta.as_ref().unwrap()) - (x.sin() + 1.0)).abs() < 1e-9);
    assert!((number(&eq.frequencies[0]) - (x.sin() + 1.0).sqrt()).abs() < 1e-9);
}

/// Two numeric roots, uncoupled: `x'' = cos(x) - x`, `y'' = cos(y) - 2*y - x`. The stiffness
/// at the root is lower triangular, `[[-sin x - 1, 0], [-1, -sin y - 2]]`: its eigenvalues are
/// the diagonal, both negative and distinct, so small oscillations at `sqrt(sin x + 1)` and
/// `sqrt(sin y + 2)`. With `y'' = cos(y) - y` the two are equal: not decided (a repeated root
/// on the axis needs its eigenvectors).
#[test]
fn numeric_equilibria_of_two_coordinates_are_linearised_numerically() {
    let sys = hand_built(&[("x", "cos(x) - x"), ("y", "cos(y) - 2*y - x")], &[], &[], &[]);
    let options =
        Options { ranges: vec![(sym("x"), -2.0, 2.0), (sym("y"), -2.0, 2.0)], ..Options::default() };
    let an = analyze_system(&sys, &options).unwrap();
    assert_eq!(an.equilibria.len(), 1, "{}", an.to_text());
    let eq = &an.equilibria[0];
    let value = |i: usize| match &eq.values[i].1 {
        Value::Number(v) => *v,
        other => panic!("expected a number, got {other:?}"),
    };
    let (x, y) = (value(0), value(1));
    assert!((x.cos() - x).abs() < 1e-12 && (y.cos() - 2.0 * y - x).abs() < 1e-12, "({x}, {y})");
    assert!(eq.numeric, "{}", an.to_text());
    let number = |e: &Expr| e.eval(&|_| None).expect("a number");
    let want = [[-x.sin() - 1.0, 0.0], [-1.0, -y.sin() - 2.0]];
    for (i, row) in want.iter().enumerate() {
        for (j, w) in row.iter().enumerate() {
            assert!((number(&eq.stiffness[i][j]) - w).abs() < 1e-9, "K[{i}][{j}]: {}", an.to_text());
            assert_eq!(number(&eq.damping[i][j]), 0.0, "no damping, exactly");
        }
    }
    assert_eq!(eq.class, Some(Class::InfinitesimallyStable), "{}", an.to_text());
    let mut w: Vec<f64> = eq.frequencies.iter().map(number).collect();
    w.sort_by(f64::total_cmp);
    let mut want_w = [(x.sin() + 1.0).sqrt(), (y.sin() + 2.0).sqrt()];
    want_w.sort_by(f64::total_cmp);
    assert!(w.len() == 2 && w.iter().zip(want_w).all(|(a, b)| (a - b).abs() < 1e-9), "{w:?}");
    let text = an.to_text();
    assert!(text.contains("linearised numerically"), "{text}");
    assert!(!text.contains("/1000"), "numbers print as decimals: {text}");

    let repeated = hand_built(&[("x", "cos(x) - x"), ("y", "cos(y) - y")], &[], &[], &[]);
    let an = analyze_system(&repeated, &options).unwrap();
    assert_eq!(an.equilibria.len(), 1, "{}", an.to_text());
    assert_eq!(an.equilibria[0].class, None, "{}", an.to_text());
}

/// Damped, one numeric root: `x'' = cos(x) - x - c*x'`: asymptotically stable (`α = c > 0`,
/// `β = sin x + 1 > 0`); with `c < 0` unstable. The class comes from the eigenvalues.
#[test]
fn a_damped_numeric_equilibrium_is_classified_by_its_eigenvalues() {
    for (c, class) in [(0.5, Class::AsymptoticallyStable), (-0.5, Class::Unstable)] {
        let sys = hand_built(&[("x", "cos(x) - x - c*x'")], &[("c", c)], &[], &[]);
        let an = analyze_system(&sys, &Options::default()).unwrap();
        assert_eq!(an.equilibria.len(), 1, "{}", an.to_text());
        let eq = &an.equilibria[0];
        assert!(eq.numeric);
        assert_eq!(eq.class, Some(class), "c = {c}: {}", an.to_text());
        let alpha = eq.alpha.as_ref().unwrap().eval(&|_| None).unwrap();
        assert!((alpha - c).abs() < 1e-12, "α = {alpha}");
    }
}

/// A cubic (no formula here): all three roots, numerically, in a given range.
#[test]
fn cubic_roots_numerically_in_a_range() {
    let sys = hand_built(&[("x", "x^3 - 2*x - 1")], &[], &[], &[]);
    let options = Options { ranges: vec![(sym("x"), -3.0, 3.0)], ..Options::default() };
    let an = analyze_system(&sys, &options).unwrap();
    let roots: Vec<f64> = an.equilibria.iter().map(|q| numbers(&q.values)).collect();
    let want = [-1.0, (1.0 - 5f64.sqrt()) / 2.0, (1.0 + 5f64.sqrt()) / 2.0];
    let mut want = want.to_vec();
    want.sort_by(f64::total_cmp);
    assert_eq!(roots.len(), 3);
    for (r, w) in roots.iter().zip(&want) {
        assert!((r - w).abs() < 1e-10, "{roots:?}");
    }
}

/// A factor of the coordinate and a biquadratic rest: `x'' = -x (x² - a)`: `0`, `±sqrt(a)`.
#[test]
fn polynomial_roots_symbolically() {
    let sys = hand_built(&[("x", "-x*(x^2 - a)")], &[("a", 2.0)], &["a"], &[]);
    let an = analyze_system(&sys, &Options::default()).unwrap();
    let values: Vec<Expr> = an
        .equilibria
        .iter()
        .map(|q| match &q.values[0].1 {
            Value::Exact(x) => x.clone(),
            other => panic!("{other:?}"),
        })
        .collect();
    assert_eq!(values.len(), 3);
    assert!(values[0].is_zero());
    assert_eq!(an.equilibria[0].class, Some(Class::Unstable)); // β = -a
    for (v, want) in values[1..].iter().zip(["-sqrt(a)", "sqrt(a)"]) {
        assert!(v.equivalent(&e(want), &sys.assumptions), "{v}");
    }
    assert_eq!(an.equilibria[1].class, Some(Class::InfinitesimallyStable)); // β = 2a
}

/// The spherical pendulum's poles are singular points of its coordinates: not classified.
#[test]
fn singular_coordinates_are_not_classified() {
    let an = analyze_system(&system("spherical-pendulum"), &Options::default()).unwrap();
    assert_eq!(an.equilibria.len(), 2);
    for eq in &an.equilibria {
        assert_eq!(eq.class, None);
        assert!(eq.notes.iter().any(|n| n.contains("singular")));
        assert!(matches!(eq.values[1].1, Value::Any));
    }
}

#[test]
fn bad_options_are_errors() {
    let sys = system("slider-spring");
    let range = |q: &str, lo: f64, hi: f64| Options { ranges: vec![(sym(q), lo, hi)], ..Options::default() };
    assert!(matches!(
        analyze_system(&sys, &range("omega", 0.0, 1.0)),
        Err(AnalysisError::RangeNotCoordinate(_))
    ));
    assert!(matches!(analyze_system(&sys, &range("x", 1.0, 0.0)), Err(AnalysisError::BadRange { .. })));
    assert!(matches!(analyze_system(&sys, &range("x", f64::NAN, 1.0)), Err(AnalysisError::BadRange { .. })));
    let set = Options { set: vec![(sym("x"), Expr::zero())], ..Options::default() };
    assert!(matches!(analyze_system(&sys, &set), Err(AnalysisError::SetNotParameter(_))));
}

/// Odd equations give answers or notes, never panics.
#[test]
fn odd_equations_do_not_panic() {
    for f in [
        "1/x",
        "sqrt(x)",
        "log(x) - x'",
        "x*t",
        "exp(x') - 1",
        "atan2(x, 1)",
        "abs(x) - 1",
        "sign(x)",
        "tan(x)",
    ] {
        let sys = hand_built(&[("x", f)], &[], &[], &[]);
        let an = analyze_system(&sys, &Options::default()).unwrap();
        let _ = an.to_text();
        let _ = serde_json::to_string(&an).unwrap();
    }
}

/// The JSON has the shape, and text and JSON are the same bytes on every run.
#[test]
fn json_shape_and_determinism() {
    let sys = system("pendulum-cylindrical");
    let a = analyze_system(&sys, &Options::default()).unwrap();
    let json = serde_json::to_value(&a).unwrap();
    let keys = |v: &serde_json::Value| v.as_object().unwrap().keys().cloned().collect::<Vec<_>>();
    assert_eq!(keys(&json), ["closed_form", "equilibria", "first_integral", "named", "notes", "response"]);
    assert_eq!(
        keys(&json["equilibria"][0]),
        [
            "alpha",
            "alpha_beta_names",
            "beta",
            "class",
            "class_notes",
            "condition",
            "damping",
            "eigenvalues",
            "frequency",
            "frequency_condition",
            "otherwise",
            "stiffness",
            "values"
        ]
    );
    assert!(json["closed_form"].is_null());
    let again = analyze_system(&sys, &Options::default()).unwrap();
    assert_eq!(a.to_text(), again.to_text());
    assert_eq!(serde_json::to_string(&a).unwrap(), serde_json::to_string(&again).unwrap());
    let driven = analyze_system(&system("damped-oscillator"), &Options::default()).unwrap();
    let json = serde_json::to_value(&driven).unwrap();
    assert!(json["closed_form"]["x"].is_string());
    assert_eq!(json["response"]["class"], "asymptotically stable");
}

/// §6.14.1 in intrinsic coordinates (6.67b): the arc length `s` enters only as `sin(s/l)`, so
/// the families are those of `θ = s/l` scaled by `l`: `s = 2 n π l` infinitesimally stable
/// (frequency `sqrt(g/l)`), `s = π l + 2 n π l` unstable — not a list of numeric roots.
#[test]
fn intrinsic_pendulum_families_in_the_arc_length() {
    let sys = system("pendulum-intrinsic");
    let an = analyze_system(&sys, &Options::default()).unwrap();
    assert_eq!(an.equilibria.len(), 2, "{}", an.to_text());
    let texts: Vec<String> = an.equilibria.iter().map(|q| q.values[0].1.text()).collect();
    assert_eq!(texts, ["2*pi*l*n", "pi*l + 2*pi*l*n"]);
    assert_eq!(an.equilibria[0].class, Some(Class::InfinitesimallyStable));
    assert_eq!(an.equilibria[1].class, Some(Class::Unstable));
    assert_eq!(an.equilibria[0].frequencies.len(), 1);
    same(&an.equilibria[0].frequencies[0], &e("sqrt(g/l)"), &sys.assumptions, &[]);
    assert!(an.notes.iter().all(|n| !n.contains("numerically")), "{:?}", an.notes);
}

/// A scaled angle the normal form rewrites: `x'' = -k*cos(2*x/a)` becomes
/// `-k*(1 - 2*sin(x/a)^2)`, so `x` enters through `u = x/a` and the roots are `sin(u) = ±1/√2`:
/// four families `x = a*u0 + 2 n π a`, each with `cos(2 x/a) = 0`; `β = -(2k/a) sin(2x/a)`
/// decides the class. (A phase shift, `cos(2x/a + c)`, expands to a form in `sin(u)`,
/// `cos(u)` with no formula here and is solved numerically.)
#[test]
fn scaled_angle_families() {
    let vals = [("k", 1.0), ("a", 3.0)];
    let sys = hand_built(&[("x", "-k*cos(2*x/a)")], &vals, &["k", "a"], &[]);
    let an = analyze_system(&sys, &Options::default()).unwrap();
    assert_eq!(an.equilibria.len(), 4, "{}", an.to_text());
    let num = |x: &Expr| {
        x.eval(&|s: motus_expr::Symbol| vals.iter().find(|(n, _)| sym(n) == s).map(|(_, v)| *v)).unwrap()
    };
    let mut us = Vec::new();
    for eq in &an.equilibria {
        let Value::Family { at, period } = &eq.values[0].1 else { panic!("{:?}", eq.values) };
        let u = (2.0 * num(at) / 3.0).rem_euclid(2.0 * std::f64::consts::PI);
        assert!(u.cos().abs() < 1e-12, "{at}: cos(2x/a) = {}", u.cos());
        assert!((num(period) - 2.0 * std::f64::consts::PI * 3.0).abs() < 1e-12, "{period}");
        let class = if u.sin() > 0.0 { Class::Unstable } else { Class::InfinitesimallyStable };
        assert_eq!(eq.class, Some(class), "{at}");
        us.push((num(at) / 3.0).rem_euclid(2.0 * std::f64::consts::PI));
    }
    us.sort_by(f64::total_cmp);
    us.dedup_by(|a, b| (*a - *b).abs() < 1e-9);
    assert_eq!(us.len(), 4, "four different families: {us:?}");
}
