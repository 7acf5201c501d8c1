//! `motus linearize` (issue 15 item 3, the part without `--model` and constraints): the
//! equations linearised about a rest point, given or from analyze's list, against hand
//! linearisations evaluated at random points; a point that is not an equilibrium is an error
//! with the residual.

mod common;

use common::{example, motus};
use motus::expr::{Symbol, parse};

/// The right side printed for `q''`, as an expression.
fn equation(out: &str, q: &str) -> motus::expr::Expr {
    let prefix = format!("  {q}'' = ");
    let line = out.lines().find_map(|l| l.strip_prefix(&prefix)).unwrap_or_else(|| panic!("{q}'' in {out}"));
    parse(line).unwrap_or_else(|e| panic!("{line}: {e:?}"))
}

/// Deterministic pseudo-random numbers in [lo, hi) (no dependency for a test).
struct Lcg(u64);
impl Lcg {
    fn next(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        lo + (hi - lo) * ((self.0 >> 11) as f64 / (1u64 << 53) as f64)
    }
}

/// `got` and `want(values)` agree at 50 random values of `names`.
fn agrees(got: &motus::expr::Expr, names: &[&str], want: impl Fn(&[f64]) -> f64, what: &str) {
    let mut rng = Lcg(20261221);
    for _ in 0..50 {
        let vals: Vec<f64> = names.iter().map(|_| rng.next(0.3, 2.0)).collect();
        let lookup = |s: Symbol| names.iter().position(|n| Symbol::new(n) == s).map(|i| vals[i]);
        let g = got.eval(&lookup).unwrap_or_else(|e| panic!("{what}: {e:?}"));
        let w = want(&vals);
        assert!((g - w).abs() <= 1e-12 * (1.0 + w.abs()), "{what} at {vals:?}: {g} vs {w}");
    }
}

/// The simple pendulum phi'' = -g*sin(phi)/l about phi = 0 and about analyze's second
/// equilibrium phi = pi: phi'' = -g*phi/l and phi'' = g*(phi - pi)/l.
#[test]
fn pendulum_about_its_equilibria() {
    let (code, out, err) = motus(&["linearize", &example("pendulum-cylindrical.toml"), "--about", "phi=0"]);
    assert_eq!((code, err.as_str()), (0, ""));
    assert!(out.contains("linearised about: phi = 0 (at rest)"), "{out}");
    agrees(&equation(&out, "phi"), &["g", "l", "phi"], |v| -v[0] * v[2] / v[1], "about 0");
    let (code, out, err) =
        motus(&["linearize", &example("pendulum-cylindrical.toml"), "--about", "equilibrium:2"]);
    assert_eq!((code, err.as_str()), (0, ""));
    assert!(out.contains("linearised about: phi = pi (at rest)"), "{out}");
    let pi = std::f64::consts::PI;
    agrees(&equation(&out, "phi"), &["g", "l", "phi"], |v| v[0] * (v[2] - pi) / v[1], "about pi");
}

/// The double pendulum about (0, pi): the textbook equations linearised by hand (c1 = 1,
/// c2 = -1): (m1 + m2)*l1*x1'' - m2*l2*x2'' + (m1 + m2)*g*x1 = 0, -l1*x1'' + l2*x2'' - g*x2 = 0,
/// solved: x1'' = g*(m2*x2 - (m1 + m2)*x1)/(m1*l1), x2'' = g*(m1 + m2)*(x2 - x1)/(m1*l2), with
/// x1 = phi1, x2 = phi2 - pi.
#[test]
fn double_pendulum_about_a_mixed_equilibrium() {
    let (code, out, err) =
        motus(&["linearize", &example("double-pendulum.toml"), "--about", "phi1=0,phi2=pi"]);
    assert_eq!((code, err.as_str()), (0, ""));
    let names = ["m1", "m2", "l1", "l2", "g", "phi1", "phi2"];
    let pi = std::f64::consts::PI;
    agrees(
        &equation(&out, "phi1"),
        &names,
        |v| v[4] * (v[1] * (v[6] - pi) - (v[0] + v[1]) * v[5]) / (v[0] * v[2]),
        "phi1''",
    );
    agrees(
        &equation(&out, "phi2"),
        &names,
        |v| v[4] * (v[0] + v[1]) * ((v[6] - pi) - v[5]) / (v[0] * v[3]),
        "phi2''",
    );
}

/// Errors: a point that is not an equilibrium (the residual -g*sin(1)/l is printed), a name
/// that is not a coordinate, a coordinate left out, an equilibrium number beyond the list, a
/// coordinate that is `any` at the equilibrium, a model with implicit constraints.
#[test]
fn bad_points_are_errors() {
    let pendulum = example("pendulum-cylindrical.toml");
    let cases: [(&str, &[&str], &str); 6] = [
        (&pendulum, &["--about", "phi=1"], "not an equilibrium: at rest there phi'' = -g*sin(1)/l"),
        (&pendulum, &["--about", "theta=0"], "`theta` is not a free coordinate (they are phi)"),
        (
            "examples/double-pendulum.toml",
            &["--about", "phi1=0"],
            "give every free coordinate (missing: phi2)",
        ),
        (&pendulum, &["--about", "equilibrium:3"], "`motus analyze` finds 2 equilibria"),
        ("examples/pendulum-on-cart.toml", &["--about", "equilibrium:1"], "`y` is any there"),
        (
            "examples/foucault-cartesian.toml",
            &["--about", "x=0,y=0,z=0"],
            "not linearised: the model has implicit constraints",
        ),
    ];
    for (model, args, want) in cases {
        let mut all = vec!["linearize", model];
        all.extend(args);
        let (code, out, err) = motus(&all);
        assert_eq!(code, 1, "{all:?}: {out}");
        assert!(err.contains(want), "{all:?}: {err}");
        assert!(out.is_empty(), "{all:?}: {out}");
    }
}
