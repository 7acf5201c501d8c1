//! First integrals, turning points and periods of §6.13 ((6.98a)–(6.98e), (6.99a)–(6.99g)):
//! each first integral against the chapter's (or a hand derivation), by the normal form AND
//! numerically at random points; each period against an independent closed form.

mod common;

use std::collections::BTreeMap;

use common::{Lcg, e, hand_built, sym};
use motus_analysis::{FirstIntegral, System, antiderivative, first_integral};
use motus_expr::{Assumptions, Expr, Normalizer, Symbol};

/// `a = b` exactly by the normal form and numerically at random points (`fixed` values kept,
/// the other symbols drawn from `[lo, hi)`); at least 20 points must compare.
fn equal(a: &Expr, b: &Expr, assumptions: &Assumptions, fixed: &[(&str, f64)], lo: f64, hi: f64) {
    assert!(a.equivalent(b, assumptions), "not equivalent by the normal form: {a} and {b}");
    let mut rng = Lcg::new(11);
    let mut symbols = a.symbols();
    symbols.extend(b.symbols());
    symbols.sort();
    symbols.dedup();
    let mut compared = 0;
    for _ in 0..40 {
        let env: BTreeMap<Symbol, f64> = symbols
            .iter()
            .map(|s| {
                let v = fixed.iter().find(|(n, _)| Symbol::new(n) == *s).map(|(_, v)| *v);
                (*s, v.unwrap_or_else(|| rng.next(lo, hi)))
            })
            .collect();
        let look = |s: Symbol| env.get(&s).copied();
        let (Ok(x), Ok(y)) = (a.eval(&look), b.eval(&look)) else { continue };
        assert!((x - y).abs() <= 1e-10 * (1.0 + x.abs().max(y.abs())), "{a} = {x} but {b} = {y} at {env:?}");
        compared += 1;
    }
    assert!(compared >= 20, "only {compared} points compared for {a} = {b}");
}

fn fi(sys: &System) -> FirstIntegral {
    first_integral(sys).unwrap_or_else(|why| panic!("no first integral: {why}"))
}

fn positive(names: &[&str]) -> Assumptions {
    Assumptions::positive(names.iter().map(|s| Symbol::new(s)))
}

/// The arithmetic–geometric mean.
fn agm(mut a: f64, mut b: f64) -> f64 {
    for _ in 0..64 {
        let (a1, b1) = (0.5 * (a + b), (a * b).sqrt());
        if a1 == a && b1 == b {
            break;
        }
        (a, b) = (a1, b1);
    }
    a
}

/// The complete elliptic integral of the first kind, `K(k) = π/(2*AGM(1, sqrt(1 - k²)))`.
fn elliptic_k(k: f64) -> f64 {
    std::f64::consts::PI / (2.0 * agm(1.0, (1.0 - k * k).sqrt()))
}

fn pendulum(theta0: &str, g: f64, l: f64) -> System {
    hand_built(
        &[("theta", "-g/l*sin(theta)")],
        &[("g", g), ("l", l), ("theta0", 0.7)],
        &["g", "l"],
        &[("theta", theta0), ("theta'", "0")],
    )
}

/// The simple pendulum `theta'' = -p^2*sin(theta)`, `p^2 = g/l` (6.67b), released from rest at
/// `theta0`: the first integral (6.98c) is `theta'^2 = 2*p^2*(cos(theta) - cos(theta0))`.
#[test]
fn pendulum_first_integral() {
    let sys = pendulum("theta0", 9.81, 2.0);
    let fi = fi(&sys);
    assert!(fi.factor.is_one(), "no theta'^2 term: q = 1, got {}", fi.factor);
    let want = e("2*(g/l)*(cos(theta) - cos(theta0))");
    equal(&fi.v_squared, &want, &positive(&["g", "l"]), &[], 0.2, 3.0);
}

/// The pendulum's period for amplitudes 0.1 … 3.1 rad: `tau = 4*sqrt(l/g)*K(sin(theta0/2))`,
/// to 1e-12 relative; the turning points are `±theta0` to 1e-14.
#[test]
fn pendulum_period_is_the_elliptic_integral() {
    let (g, l) = (9.81, 2.0);
    let mut compared = 0;
    for i in 1..=31 {
        let theta0 = 0.1 * i as f64;
        let fi = fi(&pendulum(&format!("{theta0}"), g, l));
        let motion = fi.motion.unwrap_or_else(|why| panic!("theta0 = {theta0}: {why}"));
        let (a, b) = motion.turning_points;
        assert!((a + theta0).abs() <= 1e-14 * theta0.max(1.0), "a = {a}, theta0 = {theta0}");
        assert!((b - theta0).abs() <= 1e-14 * theta0.max(1.0), "b = {b}, theta0 = {theta0}");
        let want = 4.0 * (l / g).sqrt() * elliptic_k((theta0 / 2.0).sin());
        let rel = (motion.period - want).abs() / want;
        assert!(
            rel <= 1e-12,
            "theta0 = {theta0}: tau = {} but 4*sqrt(l/g)*K = {want} ({rel:e})",
            motion.period
        );
        compared += 1;
    }
    assert_eq!(compared, 31);
}

/// The spring `x'' = -(k/m)*x` from `x0`, `v0`: `x'^2 = v0^2 + (k/m)*(x0^2 - x^2)`, turning
/// points `±sqrt(x0^2 + v0^2*m/k)`, period `2*pi/omega`, `omega = sqrt(k/m)` (6.65).
#[test]
fn spring_first_integral_and_period() {
    let (k, m, x0, v0) = (40.0, 2.5, 0.3, -0.7);
    let sys = hand_built(
        &[("x", "-k/m*x")],
        &[("k", k), ("m", m)],
        &["k", "m"],
        &[("x", &format!("{x0}")), ("x'", &format!("{v0}"))],
    );
    let fi = fi(&sys);
    equal(
        &fi.v_squared,
        &e(&format!("({v0})^2 + k/m*(({x0})^2 - x^2)")),
        &positive(&["k", "m"]),
        &[],
        0.5,
        3.0,
    );
    let motion = fi.motion.unwrap();
    let amplitude = (x0 * x0 + v0 * v0 * m / k).sqrt();
    assert!((motion.turning_points.0 + amplitude).abs() <= 1e-14);
    assert!((motion.turning_points.1 - amplitude).abs() <= 1e-14);
    let want = 2.0 * std::f64::consts::PI / (k / m).sqrt();
    assert!((motion.period - want).abs() <= 1e-12 * want, "{} vs {want}", motion.period);
}

/// Exercise 6.6, the smooth parabolic wire: `(1 + k^2*x^2)*x'' + Omega*x + k^2*x*x'^2 = 0`.
/// Here `q = 1 + k^2*x^2` and `g = -Omega*x` in (6.98a), so (6.98c) is
/// `(1 + k^2*x^2)*x'^2 = Omega*(x0^2 - x^2) + (1 + k^2*x0^2)*v0^2`.
#[test]
fn parabolic_wire_exercise_6_6() {
    let sys = hand_built(
        &[("x", "-(Omega*x + k^2*x*x'^2)/(1 + k^2*x^2)")],
        &[("k", 2.0), ("Omega", 3.0), ("x0", 0.4), ("v0", 0.5)],
        &["k", "Omega"],
        &[("x", "x0"), ("x'", "v0")],
    );
    let fi = fi(&sys);
    let pos = positive(&["k", "Omega"]);
    equal(&fi.factor, &e("1 + k^2*x^2"), &pos, &[], 0.2, 2.0);
    equal(&fi.p, &e("Omega*(x0^2 - x^2) + (1 + k^2*x0^2)*v0^2"), &pos, &[], 0.2, 2.0);
    equal(&fi.v_squared, &e("(Omega*(x0^2 - x^2) + (1 + k^2*x0^2)*v0^2)/(1 + k^2*x^2)"), &pos, &[], 0.2, 2.0);
    // symmetric turning points: p(x) = 0 at x^2 = x0^2 + (1 + k^2*x0^2)*v0^2/Omega
    let motion = fi.motion.unwrap();
    let amplitude = (0.16f64 + (1.0 + 4.0 * 0.16) * 0.25 / 3.0).sqrt();
    assert!((motion.turning_points.1 - amplitude).abs() <= 1e-14);
    assert!((motion.turning_points.0 + amplitude).abs() <= 1e-14);
    // the period (6.99g) against the same integral by the substitution x = A*sin(u), which
    // takes both singularities away: tau = 4*int_0^(pi/2) sqrt((1 + k^2 A^2 sin^2 u)/Omega) du
    let n = 20000;
    let du = std::f64::consts::FRAC_PI_2 / n as f64;
    let simpson: f64 = (0..=n)
        .map(|i| {
            let u = i as f64 * du;
            let w = if i == 0 || i == n {
                1.0
            } else if i % 2 == 1 {
                4.0
            } else {
                2.0
            };
            w * ((1.0 + 4.0 * amplitude * amplitude * u.sin().powi(2)) / 3.0).sqrt()
        })
        .sum::<f64>()
        * du
        / 3.0;
    let want = 4.0 * simpson;
    assert!((motion.period - want).abs() <= 1e-12 * want, "{} vs {want}", motion.period);
}

/// The rubber tube (6.99b): `x*L*x'' + (L - mu/(mu + x^2))*x'^2 + h = 0`, `L = log(1 + mu/x^2)`,
/// with the given `h(x, mu) = x - 1/x^3` (at rest at `x = 1`). (6.99c)–(6.99d):
/// `x^2*x'^2*L = -2*int x*h dx + C = p(x)`, here `p = -2*(x^3/3 + 1/x) + 2*(x0^3/3 + 1/x0)` from
/// rest at `x0`.
#[test]
fn rubber_tube_6_99d() {
    let sys = hand_built(
        &[("x", "-((log(1 + mu/x^2) - mu/(mu + x^2))*x'^2 + x - 1/x^3)/(x*log(1 + mu/x^2))")],
        &[("mu", 0.8), ("x0", 1.5)],
        &["mu", "x", "x0"],
        &[("x", "x0"), ("x'", "0")],
    );
    let fi = fi(&sys);
    let pos = positive(&["mu", "x", "x0"]);
    let p = e("-2*(x^3/3 + 1/x) + 2*(x0^3/3 + 1/x0)");
    equal(&fi.factor, &e("x^2*log(1 + mu/x^2)"), &pos, &[], 0.3, 2.5);
    equal(&fi.v_squared, &(&p / &e("x^2*log(1 + mu/x^2)")), &pos, &[], 0.3, 2.5);
    let motion = fi.motion.unwrap();
    let (a, b) = motion.turning_points;
    assert_eq!(b, 1.5, "released from rest at x0 = 1.5: x0 is the upper turning point");
    // the lower one solves x^3/3 + 1/x = x0^3/3 + 1/x0 below the rest point x = 1
    let residual = a.powi(3) / 3.0 + 1.0 / a - (1.5f64.powi(3) / 3.0 + 1.0 / 1.5);
    assert!(a < 1.0 && residual.abs() <= 1e-14, "a = {a}, residual {residual}");
    assert!(motion.period.is_finite() && motion.period > 0.0);
}

/// Where (6.98a) does not apply, one line says why.
#[test]
fn no_first_integral_says_why() {
    let damped = hand_built(&[("x", "-k*x - c*x'")], &[("k", 1.0), ("c", 0.1)], &["k", "c"], &[("x", "1")]);
    assert!(first_integral(&damped).unwrap_err().contains("damping"));
    let forced = hand_built(&[("x", "-k*x + cos(t)")], &[("k", 1.0)], &["k"], &[("x", "1")]);
    assert!(first_integral(&forced).unwrap_err().contains("depends on `t`"));
    let two = hand_built(&[("x", "-x"), ("y", "-y")], &[], &[], &[("x", "1")]);
    assert!(first_integral(&two).unwrap_err().contains("this model has 2"));
    let over_the_top = pendulum("0", 9.81, 2.0);
    let mut over_the_top = over_the_top;
    over_the_top.initial = vec![(sym("theta"), Expr::zero()), (sym("theta'"), e("10"))];
    let why = fi(&over_the_top).motion.unwrap_err();
    assert!(why.contains("not an oscillation"), "{why}");
    let at_rest = pendulum("0", 9.81, 2.0);
    assert!(fi(&at_rest).motion.unwrap_err().contains("at rest"));
}

/// The integrator's forms, each checked by differentiation inside; forms outside say so.
#[test]
fn integrator_forms() {
    let x = Symbol::new("x");
    let assumptions = Assumptions::positive([Symbol::new("a")]);
    let mut norm = Normalizer::new(&assumptions);
    let values = BTreeMap::from([(Symbol::new("a"), 1.3)]);
    let points = [0.3, 0.7, 1.1, 1.9];
    for (f, want) in [
        ("x^2*sin(a*x)", "-x^2*cos(a*x)/a + 2*x*sin(a*x)/a^2 + 2*cos(a*x)/a^3"),
        ("x*exp(2*x)", "x*exp(2*x)/2 - exp(2*x)/4"),
        ("3*x^4 - 2/x", "3*x^5/5 - 2*log(x)"),
        ("x/(1 + a^2*x^2)", "log(1 + a^2*x^2)/(2*a^2)"),
        ("cos(x)*sin(x)^3", "sin(x)^4/4"),
        ("(2*x + 1)^3", "(2*x + 1)^4/8"),
        ("(2*x + 1)^(-1/2)", "sqrt(2*x + 1)"),
        ("x/sqrt(a^2 - x^2)", "-sqrt(a^2 - x^2)"),
    ] {
        let got = antiderivative(&mut norm, &e(f), x, &values, &points).unwrap_or_else(|| panic!("∫ {f}"));
        // up to a constant: the difference at x = 1
        let diff = &got - &e(want);
        let shift = diff.subs(x, &Expr::one());
        equal(&got, &(&e(want) + &shift), &assumptions, &[], 0.2, 2.0);
    }
    for f in ["exp(x^2)", "sin(x)/x", "1/log(x)"] {
        assert!(antiderivative(&mut norm, &e(f), x, &values, &points).is_none(), "∫ {f} is not elementary");
    }
}
