//! `motus analyze` output that does not mislead (issue 15, item 6): no steady state of an
//! unstable free motion, a natural frequency only where it is real, the coefficients of
//! (6.102) `x'' + alpha*x' + beta*x = 0` explained and never named as a model's own symbol, a
//! condition printed with the class it belongs to.

mod common;
use common::{example, motus};

fn analyze(args: &[&str]) -> String {
    let mut all = vec!["analyze"];
    all.extend_from_slice(args);
    let (code, out, err) = motus(&all);
    assert_eq!((code, err.as_str()), (0, ""), "{out}");
    out
}

/// `x'' = (k_s*x - c*x' + F0*sin(Omega*t))/m`: beta = -k_s/m < 0, the free motion grows, so the
/// particular solution is no steady state: one line says so, no amplitude or magnification.
#[test]
fn unstable_free_motion_has_no_steady_state() {
    let out = analyze(&["tests/data/integrals/forced-repelled.toml"]);
    assert!(out.contains("forced response of x: not a steady state: the free motion is unstable\n"), "{out}");
    for hidden in ["amplitude H", "magnification", "natural frequency", "  steady state:"] {
        assert!(!out.contains(hidden), "{hidden} shown for an unstable free motion:\n{out}");
    }
    let json = analyze(&["tests/data/integrals/forced-repelled.toml", "--format", "json"]);
    let v: serde_json::Value = serde_json::from_str(&json).unwrap();
    assert_eq!(v["response"]["not_steady"], "not a steady state: the free motion is unstable");
    assert_eq!(v["response"]["class"], "unstable");
    // the stable one has no such mark
    let json = analyze(&[&example("forced-oscillator.toml"), "--format", "json"]);
    let v: serde_json::Value = serde_json::from_str(&json).unwrap();
    assert!(v["response"]["not_steady"].is_null());
}

/// A damper alone, `x'' = (-c*x' + F0*sin(Omega*t))/m`: beta = 0, so `p = sqrt(beta)` is no
/// natural frequency; the steady state is still given (and defined: no `0/0` for the absent
/// constant force): `x = -F0*m*sin(Omega*t)/(Omega^2*m^2 + c^2) - F0*c*cos(Omega*t)/(Omega*(Omega^2*m^2 + c^2))`.
#[test]
fn natural_frequency_only_where_real() {
    let out = analyze(&["tests/data/integrals/forced-damper-only.toml"]);
    assert!(out.contains("  natural frequency: none (the stiffness is not positive)\n"), "{out}");
    for hidden in ["natural frequency p", "damping ratio", "static deflection", "magnification ="] {
        assert!(!out.contains(hidden), "{hidden} shown with beta = 0:\n{out}");
    }
    assert!(!out.contains("undefined"), "{out}");
    let line = out.lines().find(|l| l.starts_with("  steady state:")).unwrap();
    let x = common::p(line.rsplit(" = ").next().unwrap());
    let want =
        common::p("-F0*m*sin(Omega*t)/(Omega^2*m^2 + c^2) - F0*c*cos(Omega*t)/(Omega*(Omega^2*m^2 + c^2))");
    assert!(x.equivalent(
        &want,
        &motus_expr::Assumptions::positive(["m", "c", "Omega", "F0"].map(motus_expr::Symbol::new))
    ));
    for t in [0.3, 1.7, 4.2] {
        let env = |s: motus_expr::Symbol| match s.name() {
            "m" => Some(1.0),
            "c" => Some(0.5),
            "F0" => Some(1.0),
            "Omega" => Some(1.5),
            "t" => Some(t),
            _ => None,
        };
        let (a, b) = (x.eval(&env).unwrap(), want.eval(&env).unwrap());
        assert!((a - b).abs() <= 1e-12, "{a} vs {b}");
    }
}

/// The line that explains alpha, beta; with a model parameter `alpha` the coefficient is
/// `alpha_1` everywhere it is printed.
#[test]
fn alpha_beta_explained_and_not_clashing() {
    let out = analyze(&[&example("slider-spring.toml")]);
    assert!(
        out.contains("  (alpha, beta: the small motion chi = x - x_E about each obeys chi'' + alpha*chi' + beta*chi = 0 (6.102))\n"),
        "{out}"
    );
    let out = analyze(&["tests/data/integrals/spring-named-alpha.toml"]);
    assert!(out.contains("chi'' + alpha_1*chi' + beta*chi = 0 (6.102))\n"), "{out}");
    assert!(out.contains("    alpha_1 = 0, beta = alpha/m\n"), "{out}");
    assert!(!out.contains("    alpha = "), "{out}");
}

/// Each class with its own condition: the slider of §6.14.2 is infinitesimally stable when
/// `k_s/m - omega^2 > 0` and unstable when `< 0`; an equilibrium unstable for every value
/// (beta = -3*k_s/m with omega = 2*sqrt(k_s/m)) has no condition; the forced oscillator's free
/// motion names its condition on the same line.
#[test]
fn condition_printed_with_its_class() {
    let out = analyze(&[&example("slider-spring.toml")]);
    assert!(
        out.contains(
            "    class: infinitesimally stable when k_s/m - omega^2 > 0; unstable when k_s/m - omega^2 < 0\n"
        ),
        "{out}"
    );
    assert!(!out.contains("    when:"), "{out}");
    let out = analyze(&[&example("slider-spring.toml"), "--set", "omega=2*sqrt(k_s/m)"]);
    assert!(out.contains("    class: unstable\n"), "{out}");
    let out = analyze(&[&example("forced-oscillator.toml")]);
    assert!(out.contains("  free motion: infinitesimally stable when c = 0\n"), "{out}");
    // every bundled model: no class printed apart from its condition
    let mut checked = 0;
    for model in common::bundled_models() {
        let (_, out, _) = motus(&["analyze", model.to_str().unwrap()]);
        assert!(
            !out.contains("\n    when:"),
            "{}: a `when:` line apart from its class\n{out}",
            model.display()
        );
        checked += 1;
    }
    assert!(checked >= 20, "{checked}");
}

/// The two blocks on a turning rod: the common mode's root `omega` (> 0 for every value) makes
/// every equilibrium unstable with no condition; the other mode's frequency is real only when
/// `omega^2 - 2*k_s/m < 0`, and says so.
#[test]
fn always_unstable_has_no_condition_and_frequency_says_when_real() {
    let out = analyze(&[&example("two-blocks-rod.toml")]);
    let classes: Vec<&str> = out.lines().filter(|l| l.starts_with("    class:")).collect();
    assert_eq!(classes, ["    class: unstable"; 3], "{out}");
    assert!(
        out.contains("    frequency: sqrt(2*k_s - m*omega^2)/sqrt(m) (real when omega^2 - 2*k_s/m < 0)\n"),
        "{out}"
    );
}
